use super::Aabb;
use crate::config::CREASE_ANGLE_DEG;
use glam::Vec3;
use std::collections::HashMap;

/// An indexed triangle mesh with one normal per vertex, in object space.
/// Triangles are wound counter-clockwise seen from their front side.
#[derive(Clone, Debug, Default)]
pub struct Mesh {
    pub positions: Vec<Vec3>,
    pub normals: Vec<Vec3>,
    pub indices: Vec<u32>,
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

    pub fn bounds(&self) -> Aabb {
        Aabb::from_points(self.positions.iter().copied())
    }

    /// Appends `other`, re-basing its indices.
    pub fn append(&mut self, other: &Mesh) {
        let base = self.positions.len() as u32;
        self.positions.extend_from_slice(&other.positions);
        self.normals.extend_from_slice(&other.normals);
        self.indices.extend(other.indices.iter().map(|i| i + base));
    }

    /// Builds per-corner normals for a mesh that has none: triangles sharing a position
    /// are smoothed together when their face normals differ by less than
    /// [`CREASE_ANGLE_DEG`], so a box keeps flat faces and a scanned model is smooth.
    /// Every corner gets its own vertex; positions are repeated as needed.
    pub fn with_crease_normals(positions: &[Vec3], triangles: &[[u32; 3]]) -> Mesh {
        let cos_crease = CREASE_ANGLE_DEG.to_radians().cos();
        let face: Vec<Vec3> = triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| positions[i as usize]);
                (b - a).cross(c - a) // area-weighted
            })
            .collect();
        let mut around: HashMap<u32, Vec<usize>> = HashMap::new();
        for (t, tri) in triangles.iter().enumerate() {
            for &i in tri {
                around.entry(i).or_default().push(t);
            }
        }
        let mut mesh = Mesh::default();
        // Corners with the same position and the same smoothed normal share a vertex.
        let mut shared: HashMap<(u32, [u32; 3]), u32> = HashMap::new();
        for (t, tri) in triangles.iter().enumerate() {
            let nt = face[t].normalize_or_zero();
            for &i in tri {
                let n = around[&i]
                    .iter()
                    .filter(|&&u| face[u].normalize_or_zero().dot(nt) >= cos_crease)
                    .map(|&u| face[u])
                    .sum::<Vec3>()
                    .normalize_or(nt);
                let key = (i, n.to_array().map(f32::to_bits));
                let v = *shared.entry(key).or_insert_with(|| {
                    mesh.positions.push(positions[i as usize]);
                    mesh.normals.push(n);
                    mesh.positions.len() as u32 - 1
                });
                mesh.indices.push(v);
            }
        }
        mesh
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
        let m = Mesh::with_crease_normals(&p, &tris);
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
        let m = Mesh::with_crease_normals(&p, &[[0, 1, 2], [0, 2, 3]]);
        let n0 = m.normals[m.triangle(0)[0] as usize];
        let n1 = m.normals[m.triangle(1)[0] as usize];
        assert_eq!(n0, n1);
        assert!(n0.y > 0.99);
    }
}
