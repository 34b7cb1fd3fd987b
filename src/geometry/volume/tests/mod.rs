//! Correctness of the extracted volumes, by emulating the depth-fail stencil on the CPU
//! and comparing against brute-force shadow rays.
//!
//! Emulation. The volume is taken exactly as the GPU sees it, in homogeneous
//! coordinates: w = 1 vertices are points, w = 0 vertices the directions the vertex
//! shader makes of them (`p - light` or the travel direction). No finite extrusion is
//! needed: a ray `C + t r` crosses the projective triangle `h0 h1 h2` where
//! `(C, 1) + t (r, 0) = sum a_i h_i` with all `a_i >= 0`, and a triangle made only of
//! directions (a far cap) is crossed at infinity when `r` lies in the cone of its
//! directions. For sample points `P = C + t_P r`, the depth-fail count is the sum over
//! crossings beyond `P` of +1 for back faces (normal by winding pointing away from the
//! camera) and -1 for front faces, exactly what INCREMENT/DECREMENT_AND_WRAP on depth
//! fail accumulate.
//!
//! Truth. For the same `P`, the triangles crossed by the segment from `P` to the light
//! (directional: the ray toward the light) are found with a BVH: the count must equal
//! their number for general-rule triangles and the number of away-facing ones for
//! closed-rule triangles (the rule per triangle comes from the adjacency: closed when
//! every edge of its component is balanced, manifold or not), and for points outside
//! closed solids "count != 0" must equal "the segment is blocked". Outside means the
//! winding number of the closed components is the light's (light-facing and
//! away-facing closed-rule triangles crossed equally often), and every test's point
//! light is checked to be outside, so this is the closed rule's own claim, nested and
//! non-manifold parts included.
//!
//! Samples whose answer depends on rounding (a ray through a volume edge, a point on a
//! volume face, a shadow ray grazing a triangle or through its edge) are skipped and
//! counted; everything else must match exactly.
//!
//! Here: the random numbers, the mesh-sized frame and the test lights shared by the
//! files below. `emulation` counts what the stencil would, `truth` finds what blocks
//! each shadow ray, and `check` compares them; the tests are `closed` (closed meshes,
//! manifold or balanced non-manifold: two-sided sheets, a fin, the dragons), `open`
//! (open, inconsistent and unbalanced meshes) and `contract` (edge cases and the buffer
//! contract).

mod check;
mod closed;
mod contract;
mod emulation;
mod open;
mod truth;

use super::*;
use glam::DVec3;

/// Barycentric tolerance: a ray this close to a triangle's edge is ambiguous.
const EDGE_TOL: f64 = 1e-9;

struct Rng(u64);

impl Rng {
    fn new(seed: u64) -> Rng {
        Rng(seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1)
    }
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.unit()
    }
    fn dir(&mut self) -> DVec3 {
        loop {
            let v = DVec3::new(
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
            );
            if (0.01..=1.0).contains(&v.length_squared()) {
                return v.normalize();
            }
        }
    }
}

/// Maps object space to a frame centred on the mesh with a bounding-box diagonal of 1,
/// so every tolerance below is relative to the mesh size.
#[derive(Clone, Copy)]
struct Frame {
    center: DVec3,
    scale: f64,
}

impl Frame {
    fn of(vm: &VolumeMesh) -> Frame {
        let b = vm.bounds();
        Frame {
            center: b.center().as_dvec3(),
            scale: b.diagonal() as f64,
        }
    }
    fn p(&self, v: Vec3) -> DVec3 {
        (v.as_dvec3() - self.center) / self.scale
    }
    fn vertex(&self, vm: &VolumeMesh, i: u32) -> DVec3 {
        let v = vm.vertices()[i as usize];
        self.p(Vec3::new(v[0], v[1], v[2]))
    }
    /// A light given in this frame, as the object-space light handed to `extract`, and
    /// back in this frame from the f32 values (so both sides see the same light).
    fn light(&self, l: TestLight) -> (VolumeLight, TestLight) {
        match l {
            TestLight::Point(p) => {
                let obj = (self.center + p * self.scale).as_vec3();
                (VolumeLight::Point(obj), TestLight::Point(self.p(obj)))
            }
            TestLight::Dir(d) => {
                let obj = d.as_vec3();
                (
                    VolumeLight::Directional(obj),
                    TestLight::Dir(obj.as_dvec3().normalize()),
                )
            }
        }
    }
}

#[derive(Clone, Copy, Debug)]
enum TestLight {
    Point(DVec3),
    /// Travel direction (unit).
    Dir(DVec3),
}

fn point(x: f64, y: f64, z: f64) -> TestLight {
    TestLight::Point(DVec3::new(x, y, z))
}

fn directional(x: f64, y: f64, z: f64) -> TestLight {
    TestLight::Dir(DVec3::new(x, y, z).normalize())
}

fn standard_lights() -> Vec<TestLight> {
    vec![
        point(0.05, 1.2, 0.1),
        point(0.9, 0.5, -0.6),
        point(-0.55, 0.1, 0.45),
        directional(0.0, -1.0, 0.0),
        directional(0.6, -1.0, 0.35),
    ]
}
