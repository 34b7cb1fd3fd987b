//! Stencil emulation: the volume as the GPU sees it, in homogeneous coordinates, and
//! where a camera ray crosses each of its triangles (+1 back face, -1 front face).

use super::*;
use glam::DVec4;

/// A homogeneous vertex of the volume as the vertex shader makes it.
fn homogeneous(vm: &VolumeMesh, frame: &Frame, light: TestLight, i: u32) -> DVec4 {
    let p = frame.vertex(vm, i);
    if i < vm.welded_vertex_count() {
        p.extend(1.0)
    } else {
        match light {
            TestLight::Point(l) => (p - l).normalize().extend(0.0),
            TestLight::Dir(d) => d.extend(0.0),
        }
    }
}

/// The bivector `p ^ q` (Plücker coordinates of the line through two homogeneous
/// points), components 01, 02, 03, 12, 13, 23.
pub(super) fn wedge(p: DVec4, q: DVec4) -> [f64; 6] {
    [
        p.x * q.y - p.y * q.x,
        p.x * q.z - p.z * q.x,
        p.x * q.w - p.w * q.x,
        p.y * q.z - p.z * q.y,
        p.y * q.w - p.w * q.y,
        p.z * q.w - p.w * q.z,
    ]
}

/// `det[p, q, x, y]` (rows) from `p ^ q` and `x ^ y` (Laplace along the first two rows).
fn meet(a: &[f64; 6], b: &[f64; 6]) -> f64 {
    a[0] * b[5] - a[1] * b[4] + a[2] * b[3] + a[3] * b[2] - a[4] * b[1] + a[5] * b[0]
}

/// Volume triangle prepared for many rays: the bivectors of its edges `(h1, h2)`,
/// `(h2, h0)`, `(h0, h1)`, and which corners are points (w = 1).
pub(super) struct PreparedTriangle {
    edges: [[f64; 6]; 3],
    finite: [bool; 3],
    /// For triangles of directions only: `det[d0, d1, d2]`.
    cone_det: f64,
    h: [DVec4; 3],
}

pub(super) fn prepare(
    vm: &VolumeMesh,
    frame: &Frame,
    light: TestLight,
    indices: &[u32],
) -> Vec<PreparedTriangle> {
    indices
        .chunks_exact(3)
        .map(|c| {
            let h = [0, 1, 2].map(|k| homogeneous(vm, frame, light, c[k]));
            let finite = h.map(|v| v.w != 0.0);
            let (d0, d1, d2) = (h[0].truncate(), h[1].truncate(), h[2].truncate());
            PreparedTriangle {
                edges: [wedge(h[1], h[2]), wedge(h[2], h[0]), wedge(h[0], h[1])],
                finite,
                cone_det: d0.dot(d1.cross(d2)),
                h,
            }
        })
        .collect()
}

pub(super) enum Crossing {
    Miss,
    /// At ray parameter `t` (infinite for far caps), +1 back face, -1 front face.
    Hit(f64, i32),
    Ambiguous,
}

/// Where the ray `c + t r` (t > 0) crosses the triangle. `ray = (c, 1) ^ (r, 0)`.
pub(super) fn cross(tri: &PreparedTriangle, ray: &[f64; 6], c: DVec4) -> Crossing {
    // a_i * G = det[h_j, h_k, X0, R], G = det[h0, h1, h2, R] = -dot(n, r).
    let a = tri.edges.map(|e| meet(&e, ray));
    if !tri.finite.iter().any(|&f| f) {
        // All directions: crossed at infinity when r = sum b_i d_i with b_i >= 0, and
        // det[d_j, d_k, X0, R] = -b_i * det[d0, d1, d2]; back face when det > 0.
        let s = -tri.cone_det;
        if s == 0.0 {
            return Crossing::Miss;
        }
        let b = a.map(|x| x / s);
        return classify_barycentric(b, || {
            Crossing::Hit(f64::INFINITY, if tri.cone_det > 0.0 { 1 } else { -1 })
        });
    }
    let g: f64 = (0..3).filter(|&i| tri.finite[i]).map(|i| a[i]).sum();
    if g == 0.0 {
        return Crossing::Miss;
    }
    let b = a.map(|x| x / g);
    classify_barycentric(b, || {
        // t = -det[h0, h1, h2, X0] / G.
        let t = -meet(&tri.edges[2], &wedge(tri.h[2], c)) / g;
        if t <= 0.0 {
            Crossing::Miss
        } else {
            Crossing::Hit(t, if g < 0.0 { 1 } else { -1 })
        }
    })
}

fn classify_barycentric(b: [f64; 3], hit: impl FnOnce() -> Crossing) -> Crossing {
    if b.iter().any(|&x| x < -EDGE_TOL) {
        Crossing::Miss
    } else if b.iter().any(|&x| x < EDGE_TOL) {
        Crossing::Ambiguous
    } else {
        hit()
    }
}
