//! The scene file's `primitive` shapes (docs/interface.md), in object space, CCW outward.
//! Each records its polygons (`Mesh::triangle_polygon`): the plane's and the cube faces'
//! quads, the sphere's and the torus's quads, a sphere's pole caps as triangles.

use super::Mesh;
use glam::{Vec2, Vec3};
use std::f32::consts::{PI, TAU};

/// A `size.x` by `size.y` rectangle in the xz plane, centred, facing +y.
pub fn plane(size: Vec2) -> Mesh {
    let (hx, hz) = (size.x * 0.5, size.y * 0.5);
    Mesh {
        positions: vec![
            Vec3::new(-hx, 0.0, -hz),
            Vec3::new(-hx, 0.0, hz),
            Vec3::new(hx, 0.0, hz),
            Vec3::new(hx, 0.0, -hz),
        ],
        normals: vec![Vec3::Y; 4],
        indices: vec![0, 1, 2, 0, 2, 3],
        triangle_polygon: vec![0, 0],
        // u along +x, v along -z: seen from above with -z up, the image stands upright.
        uvs: vec![
            Vec2::new(0.0, 1.0),
            Vec2::new(0.0, 0.0),
            Vec2::new(1.0, 0.0),
            Vec2::new(1.0, 1.0),
        ],
    }
}

/// The unit cube [-0.5, 0.5]^3 with flat face normals (four vertices per face).
pub fn cube() -> Mesh {
    let mut m = Mesh::default();
    for axis in 0..3 {
        for sign in [-1.0f32, 1.0] {
            let n = Vec3::from_array(std::array::from_fn(|i| if i == axis { sign } else { 0.0 }));
            // u x v = n, so the corners below run counter-clockwise seen from outside.
            let u = Vec3::from_array(std::array::from_fn(|i| {
                if i == (axis + 1) % 3 {
                    1.0
                } else {
                    0.0
                }
            })) * sign;
            let v = n.cross(u);
            let base = m.positions.len() as u32;
            for (a, b) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                m.positions.push(0.5 * (n + a * u + b * v));
                m.normals.push(n);
                // The whole image on each face, u along `u`, v along `v`.
                m.uvs.push(Vec2::new(0.5 * (a + 1.0), 0.5 * (b + 1.0)));
            }
            m.indices
                .extend([base, base + 1, base + 2, base, base + 2, base + 3]);
            let face = m.triangle_polygon.len() as u32 / 2;
            m.triangle_polygon.extend([face, face]);
        }
    }
    m
}

/// The unit sphere, `segments` around the y axis and `rings` from pole to pole.
/// Poles are single vertices, so no triangle is degenerate and the mesh is closed.
pub fn sphere(segments: u32, rings: u32) -> Mesh {
    let mut m = Mesh::default();
    let at = |ring: u32, seg: u32| {
        let theta = PI * ring as f32 / rings as f32;
        let phi = TAU * (seg % segments) as f32 / segments as f32;
        Vec3::new(
            theta.sin() * phi.cos(),
            theta.cos(),
            -theta.sin() * phi.sin(),
        )
    };
    m.positions.push(Vec3::Y);
    for ring in 1..rings {
        for seg in 0..segments {
            m.positions.push(at(ring, seg));
        }
    }
    m.positions.push(Vec3::NEG_Y);
    m.normals = m.positions.clone();
    let south = m.positions.len() as u32 - 1;
    let idx = |ring: u32, seg: u32| 1 + (ring - 1) * segments + seg % segments;
    for seg in 0..segments {
        m.indices.extend([0, idx(1, seg), idx(1, seg + 1)]);
        m.indices
            .extend([south, idx(rings - 1, seg + 1), idx(rings - 1, seg)]);
    }
    // The caps' triangles are polygons of their own, each quad one polygon.
    m.triangle_polygon = (0..2 * segments).collect();
    for ring in 1..rings - 1 {
        for seg in 0..segments {
            let (a, b, c, d) = (
                idx(ring, seg),
                idx(ring + 1, seg),
                idx(ring + 1, seg + 1),
                idx(ring, seg + 1),
            );
            m.indices.extend([a, b, c, a, c, d]);
            let quad = m.triangle_polygon.len() as u32 / 2 + segments;
            m.triangle_polygon.extend([quad, quad]);
        }
    }
    m
}

/// A torus around the y axis: tube of `minor` radius on a circle of `major` radius.
pub fn torus(major: f32, minor: f32, segments: u32, rings: u32) -> Mesh {
    let mut m = Mesh::default();
    for seg in 0..segments {
        let phi = TAU * seg as f32 / segments as f32;
        let radial = Vec3::new(phi.cos(), 0.0, -phi.sin());
        for ring in 0..rings {
            let theta = TAU * ring as f32 / rings as f32;
            let n = radial * theta.cos() + Vec3::Y * theta.sin();
            m.positions.push(radial * major + n * minor);
            m.normals.push(n);
        }
    }
    let idx = |seg: u32, ring: u32| (seg % segments) * rings + ring % rings;
    for seg in 0..segments {
        for ring in 0..rings {
            let (a, b, c, d) = (
                idx(seg, ring),
                idx(seg + 1, ring),
                idx(seg + 1, ring + 1),
                idx(seg, ring + 1),
            );
            m.indices.extend([a, b, c, a, c, d]);
            let quad = m.triangle_polygon.len() as u32 / 2;
            m.triangle_polygon.extend([quad, quad]);
        }
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every triangle's winding agrees with its vertex normals: CCW seen from outside.
    fn assert_outward(m: &Mesh) {
        for t in 0..m.triangle_count() {
            let n = m.face_normal(t);
            assert!(n.length() > 0.5, "degenerate triangle {t}");
            for v in m.triangle(t) {
                assert!(
                    n.dot(m.normals[v as usize]) > 0.0,
                    "triangle {t} wound inward"
                );
            }
        }
    }

    #[test]
    fn primitives_are_wound_outward() {
        assert_outward(&plane(Vec2::new(2.0, 3.0)));
        assert_outward(&cube());
        assert_outward(&sphere(16, 8));
        assert_outward(&torus(1.0, 0.25, 16, 8));
    }

    #[test]
    fn sphere_and_cube_have_the_stated_size() {
        assert!(sphere(64, 32)
            .positions
            .iter()
            .all(|p| (p.length() - 1.0).abs() < 1e-6));
        let b = cube().bounds();
        assert_eq!((b.min, b.max), (Vec3::splat(-0.5), Vec3::splat(0.5)));
        assert_eq!(sphere(64, 32).triangle_count(), 2 * 64 * 31);
    }
}
