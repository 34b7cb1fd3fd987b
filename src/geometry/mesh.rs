mod crease;

use super::Aabb;
#[cfg(doc)]
use crate::config::CREASE_ANGLE_DEG;
use glam::{Vec2, Vec3};
use std::collections::HashSet;

/// An indexed triangle mesh with one normal per vertex, in object space.
/// Triangles are wound counter-clockwise seen from their front side.
///
/// The polygons the mesh was modelled with (an OBJ face, a primitive's quad) survive
/// triangulation as `triangle_polygon`: flat shading (S1) is evaluated once per polygon,
/// not per triangle of its triangulation.
#[derive(Clone, Debug, Default)]
pub struct Mesh {
    pub positions: Vec<Vec3>,
    pub normals: Vec<Vec3>,
    pub indices: Vec<u32>,
    /// The polygon each triangle belongs to (polygons numbered from 0; a polygon's
    /// triangles tile it with its winding). Empty when every triangle is its own polygon,
    /// so a triangle-only mesh pays nothing for it.
    pub triangle_polygon: Vec<u32>,
    /// Texture coordinates, one per position, or empty when the mesh has none. (0, 0) is
    /// the image's bottom-left corner, v runs up (the OBJ `vt` convention), repeating.
    pub uvs: Vec<Vec2>,
}

/// Where flat shading evaluates a triangle's polygon (S1): the polygon's centroid (the
/// average of its distinct vertices) and its plane's unit normal (Newell's).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlatPlane {
    pub centroid: Vec3,
    pub normal: Vec3,
}

impl Mesh {
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    pub fn triangle(&self, t: usize) -> [u32; 3] {
        [
            self.indices[3 * t],
            self.indices[3 * t + 1],
            self.indices[3 * t + 2],
        ]
    }

    pub fn triangle_positions(&self, t: usize) -> [Vec3; 3] {
        self.triangle(t).map(|i| self.positions[i as usize])
    }

    /// Unit normal of triangle `t` by its winding (zero for a degenerate triangle).
    pub fn face_normal(&self, t: usize) -> Vec3 {
        let [a, b, c] = self.triangle_positions(t);
        (b - a).cross(c - a).normalize_or_zero()
    }

    /// The polygon triangle `t` belongs to.
    pub fn polygon(&self, t: usize) -> u32 {
        self.triangle_polygon.get(t).copied().unwrap_or(t as u32)
    }

    /// Number of polygons (the triangles when the mesh records none).
    pub fn polygon_count(&self) -> usize {
        match self.triangle_polygon.iter().max() {
            Some(&m) => m as usize + 1,
            None => self.triangle_count(),
        }
    }

    /// Per triangle, its polygon's [`FlatPlane`] with the mesh's triangles placed at
    /// `positions` (indexed like `self.positions`: object or world space).
    ///
    /// Newell's normal is the polygon's vector area, sum over its edges of
    /// (y_i - y_j)(z_i + z_j), ...; for any triangulation that tiles the polygon with its
    /// winding it equals the sum of the triangles' (b - a) x (c - a) / 2, planar or not, so
    /// it is summed from the triangles. A polygon whose vector area vanishes (a figure of
    /// eight) falls back to each triangle's own normal.
    pub fn flat_planes(&self, positions: &[Vec3]) -> Vec<FlatPlane> {
        let count = self.triangle_count();
        let corners = |t: usize| self.triangle(t).map(|i| positions[i as usize]);
        if self.triangle_polygon.is_empty() {
            return (0..count)
                .map(|t| {
                    let [a, b, c] = corners(t);
                    FlatPlane {
                        centroid: (a + b + c) / 3.0,
                        normal: (b - a).cross(c - a).normalize_or_zero(),
                    }
                })
                .collect();
        }
        let polygons = self.polygon_count();
        let mut area = vec![Vec3::ZERO; polygons];
        let mut sum = vec![Vec3::ZERO; polygons];
        let mut vertices = vec![0u32; polygons];
        // A polygon's distinct vertices: its triangles share corners (by index, or by
        // position where normals split them), each counted once.
        let mut seen: HashSet<(u32, [u32; 3])> = HashSet::new();
        for t in 0..count {
            let poly = self.polygon(t);
            let [a, b, c] = corners(t);
            area[poly as usize] += (b - a).cross(c - a);
            for p in [a, b, c] {
                if seen.insert((poly, p.to_array().map(f32::to_bits))) {
                    sum[poly as usize] += p;
                    vertices[poly as usize] += 1;
                }
            }
        }
        (0..count)
            .map(|t| {
                let poly = self.polygon(t) as usize;
                let [a, b, c] = corners(t);
                FlatPlane {
                    centroid: sum[poly] / vertices[poly] as f32,
                    normal: area[poly].normalize_or((b - a).cross(c - a).normalize_or_zero()),
                }
            })
            .collect()
    }

    pub fn bounds(&self) -> Aabb {
        Aabb::from_points(self.positions.iter().copied())
    }

    /// Appends `other`, re-basing its indices and polygons.
    pub fn append(&mut self, other: &Mesh) {
        if !(self.triangle_polygon.is_empty() && other.triangle_polygon.is_empty()) {
            let first = self.polygon_count() as u32;
            let polygons: Vec<u32> = (0..self.triangle_count())
                .map(|t| self.polygon(t))
                .chain((0..other.triangle_count()).map(|t| first + other.polygon(t)))
                .collect();
            self.triangle_polygon = polygons;
        }
        // One side without texture coordinates gets (0, 0) everywhere: a texture then
        // shows its corner texel there, and an untextured material ignores them.
        if !(self.uvs.is_empty() && other.uvs.is_empty()) {
            self.uvs.resize(self.positions.len(), Vec2::ZERO);
            match other.uvs.is_empty() {
                true => self
                    .uvs
                    .resize(self.positions.len() + other.positions.len(), Vec2::ZERO),
                false => self.uvs.extend_from_slice(&other.uvs),
            }
        }
        let base = self.positions.len() as u32;
        self.positions.extend_from_slice(&other.positions);
        self.normals.extend_from_slice(&other.normals);
        self.indices.extend(other.indices.iter().map(|i| i + base));
    }

    /// Builds per-corner normals for a mesh that has none: triangles sharing a position
    /// are smoothed together when their face normals differ by less than
    /// [`CREASE_ANGLE_DEG`], so a box keeps flat faces and a scanned model is smooth.
    /// Corners share a vertex where position, smoothed normal and texture coordinates
    /// agree; positions are repeated as needed. `uvs` is empty or one per corner (corner
    /// `k` of triangle `t` at `3 t + k`). Linear time and memory (`crease`).
    pub fn with_crease_normals(positions: &[Vec3], triangles: &[[u32; 3]], uvs: &[Vec2]) -> Mesh {
        crease::with_crease_normals(positions, triangles, uvs)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flat_planes_are_per_polygon() {
        // Every cube face: its centre and its axis, on both of its triangles.
        let cube = super::super::primitives::cube();
        let planes = cube.flat_planes(&cube.positions);
        for (t, plane) in planes.iter().enumerate() {
            let n = cube.face_normal(t);
            assert_eq!(plane.normal, n, "triangle {t}");
            assert!((plane.centroid - 0.5 * n).length() < 1e-6, "triangle {t}");
        }
        // A non-planar quad (one corner lifted) fanned from corner 0: Newell's normal,
        // n_x = sum (y_i - y_j)(z_i + z_j), ... = (-h, -h, 2) for the unit square.
        let h = 0.5;
        let quad = Mesh {
            positions: vec![Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, h), Vec3::Y],
            normals: vec![Vec3::Z; 4],
            indices: vec![0, 1, 2, 0, 2, 3],
            triangle_polygon: vec![0, 0],
            uvs: vec![],
        };
        let planes = quad.flat_planes(&quad.positions);
        let want = Vec3::new(-h, -h, 2.0).normalize();
        for p in planes {
            assert!((p.normal - want).length() < 1e-6, "{}", p.normal);
            assert!((p.centroid - Vec3::new(0.5, 0.5, h / 4.0)).length() < 1e-6);
        }
    }

    #[test]
    fn crease_normals_keep_a_box_corner_flat() {
        // Two faces of a cube meeting at 90 degrees: no smoothing across the crease.
        let p = [
            Vec3::ZERO,
            Vec3::X,
            Vec3::new(1.0, 1.0, 0.0),
            Vec3::Y,
            Vec3::new(0.0, 0.0, -1.0),
            Vec3::new(1.0, 0.0, -1.0),
        ];
        let tris = [[0, 1, 2], [0, 2, 3], [0, 4, 5], [0, 5, 1]];
        let m = Mesh::with_crease_normals(&p, &tris, &[]);
        for (t, want) in [
            (0, Vec3::Z),
            (1, Vec3::Z),
            (2, Vec3::NEG_Y),
            (3, Vec3::NEG_Y),
        ] {
            for v in m.triangle(t) {
                assert!(
                    (m.normals[v as usize] - want).length() < 1e-6,
                    "triangle {t}"
                );
            }
        }
    }

    #[test]
    fn crease_normals_smooth_a_shallow_fold() {
        // Two triangles at 10 degrees: the shared corners get the average normal.
        let a = 10f32.to_radians();
        let p = [
            Vec3::ZERO,
            Vec3::X,
            Vec3::new(0.0, 0.0, -1.0),
            Vec3::new(-a.cos(), -a.sin(), 0.0),
        ];
        let m = Mesh::with_crease_normals(&p, &[[0, 1, 2], [0, 2, 3]], &[]);
        let n0 = m.normals[m.triangle(0)[0] as usize];
        let n1 = m.normals[m.triangle(1)[0] as usize];
        assert_eq!(n0, n1);
        assert!(n0.y > 0.99);
    }
}
