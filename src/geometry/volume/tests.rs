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
//! closed-rule triangles, and for points outside closed solids "count != 0" must equal
//! "the segment is blocked".
//!
//! Samples whose answer depends on rounding (a ray through a volume edge, a point on a
//! volume face, a shadow ray grazing a triangle or through its edge) are skipped and
//! counted; everything else must match exactly.

use super::*;
use crate::geometry::adjacency::test_meshes::load;
use crate::geometry::primitives;
use glam::{DVec3, DVec4, Vec2};
use std::collections::HashMap;

// ---------------------------------------------------------------------------------
// Small helpers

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
fn wedge(p: DVec4, q: DVec4) -> [f64; 6] {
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

// ---------------------------------------------------------------------------------
// Stencil emulation

/// Volume triangle prepared for many rays: the bivectors of its edges `(h1, h2)`,
/// `(h2, h0)`, `(h0, h1)`, and which corners are points (w = 1).
struct PreparedTriangle {
    edges: [[f64; 6]; 3],
    finite: [bool; 3],
    /// For triangles of directions only: `det[d0, d1, d2]`.
    cone_det: f64,
    h: [DVec4; 3],
}

fn prepare(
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

enum Crossing {
    Miss,
    /// At ray parameter `t` (infinite for far caps), +1 back face, -1 front face.
    Hit(f64, i32),
    Ambiguous,
}

const EDGE_TOL: f64 = 1e-9;

/// Where the ray `c + t r` (t > 0) crosses the triangle. `ray = (c, 1) ^ (r, 0)`.
fn cross(tri: &PreparedTriangle, ray: &[f64; 6], c: DVec4) -> Crossing {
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

// ---------------------------------------------------------------------------------
// Brute-force truth

struct Bvh {
    nodes: Vec<BvhNode>,
    tris: Vec<[DVec3; 3]>,
    order: Vec<u32>,
}

#[derive(Clone, Copy, Default)]
struct BvhNode {
    lo: DVec3,
    hi: DVec3,
    /// Leaf: first index into `order`; inner: index of the left child (right = left + 1).
    first: u32,
    /// Triangles of a leaf, 0 for an inner node.
    count: u32,
}

impl Bvh {
    fn new(tris: Vec<[DVec3; 3]>) -> Bvh {
        let centroid: Vec<DVec3> = tris.iter().map(|t| (t[0] + t[1] + t[2]) / 3.0).collect();
        let mut order: Vec<u32> = (0..tris.len() as u32).collect();
        let mut nodes = vec![BvhNode::default()];
        let mut stack = vec![(0usize, 0usize, tris.len())];
        while let Some((node, start, end)) = stack.pop() {
            let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
            let (mut clo, mut chi) = (lo, hi);
            for &t in &order[start..end] {
                for v in tris[t as usize] {
                    lo = lo.min(v);
                    hi = hi.max(v);
                }
                clo = clo.min(centroid[t as usize]);
                chi = chi.max(centroid[t as usize]);
            }
            let pad = DVec3::splat(1e-9);
            nodes[node].lo = lo - pad;
            nodes[node].hi = hi + pad;
            if end - start <= 4 {
                nodes[node].first = start as u32;
                nodes[node].count = (end - start) as u32;
                continue;
            }
            let ext = chi - clo;
            let axis = if ext.x >= ext.y && ext.x >= ext.z {
                0
            } else if ext.y >= ext.z {
                1
            } else {
                2
            };
            let mid = (start + end) / 2;
            order[start..end].select_nth_unstable_by(mid - start, |&a, &b| {
                centroid[a as usize][axis].total_cmp(&centroid[b as usize][axis])
            });
            let left = nodes.len();
            nodes.push(BvhNode::default());
            nodes.push(BvhNode::default());
            nodes[node].first = left as u32;
            stack.push((left, start, mid));
            stack.push((left + 1, mid, end));
        }
        Bvh { nodes, tris, order }
    }

    /// Calls `f` with every triangle whose box the segment `o + t d`, `0 <= t <= tmax` touches.
    fn visit(&self, o: DVec3, d: DVec3, tmax: f64, mut f: impl FnMut(usize)) {
        let inv = DVec3::ONE / d;
        let mut stack = vec![0u32];
        while let Some(i) = stack.pop() {
            let n = self.nodes[i as usize];
            let t1 = (n.lo - o) * inv;
            let t2 = (n.hi - o) * inv;
            let near = t1.min(t2).max_element().max(0.0);
            let far = t1.max(t2).min_element().min(tmax);
            if near > far {
                continue;
            }
            if n.count > 0 {
                for k in n.first..n.first + n.count {
                    f(self.order[k as usize] as usize);
                }
            } else {
                stack.push(n.first);
                stack.push(n.first + 1);
            }
        }
    }
}

struct Truth {
    /// Expected stencil count: crossed general-rule triangles + crossed away-facing
    /// closed-rule triangles.
    count: i32,
    blocked: bool,
    /// Odd number of closed-rule crossings: the point is inside a closed solid.
    inside_closed: bool,
}

struct Oracle {
    bvh: Bvh,
    closed: Vec<bool>,
}

impl Oracle {
    /// The expected rule per triangle comes from the adjacency alone, not from the
    /// volume mesh under test.
    fn new(mesh: &Mesh, frame: &Frame) -> Oracle {
        let adj = crate::geometry::adjacency::Adjacency::new(mesh);
        let closed_component = adj.closed_components();
        let mut tris = Vec::new();
        let mut closed = Vec::new();
        for (t, tri) in adj.triangles().iter().enumerate() {
            if adj.is_degenerate(t) {
                continue;
            }
            let corners = tri.map(|i| frame.p(adj.positions()[i as usize]));
            let [a, b, c] = corners;
            if (b - a).cross(c - a) == DVec3::ZERO {
                continue; // casts nothing
            }
            tris.push(corners);
            closed.push(closed_component[t]);
        }
        Oracle {
            bvh: Bvh::new(tris),
            closed,
        }
    }

    /// None when the answer depends on rounding.
    fn truth(&self, p: DVec3, light: TestLight) -> Option<Truth> {
        let (d, tmax) = match light {
            TestLight::Point(l) => (l - p, 1.0),
            TestLight::Dir(dir) => (-dir, f64::INFINITY),
        };
        let len = d.length();
        let mut out = Truth {
            count: 0,
            blocked: false,
            inside_closed: false,
        };
        let mut ambiguous = false;
        self.bvh.visit(p, d, tmax, |k| {
            let [a, b, c] = self.bvh.tris[k];
            let (e1, e2) = (b - a, c - a);
            let n = e1.cross(e2);
            let pv = d.cross(e2);
            let det = e1.dot(pv);
            if det == 0.0 {
                return;
            }
            let s = p - a;
            let u = s.dot(pv) / det;
            let q = s.cross(e1);
            let v = d.dot(q) / det;
            let t = e2.dot(q) / det;
            let bary = [u, v, 1.0 - u - v];
            if bary.iter().any(|&x| x < -EDGE_TOL) || t * len < -1e-7 || (t - tmax) * len > 1e-7 {
                return;
            }
            if bary.iter().any(|&x| x < EDGE_TOL)
                || t * len < 1e-7
                || (tmax - t) * len < 1e-7
                || (det / (n.length() * len)).abs() < 1e-6
            {
                ambiguous = true;
                return;
            }
            out.blocked = true;
            if self.closed[k] {
                out.inside_closed = !out.inside_closed;
                let away = match light {
                    TestLight::Point(l) => n.dot(l - (a + b + c) / 3.0) < 0.0,
                    TestLight::Dir(dir) => n.dot(dir) > 0.0,
                };
                out.count += away as i32;
            } else {
                out.count += 1;
            }
        });
        (!ambiguous).then_some(out)
    }
}

// ---------------------------------------------------------------------------------
// The checks

/// Combinatorial closedness (every directed edge as often as its reverse; for a
/// directional light all w = 0 vertices are one point) and outward orientation: with a
/// finite extrusion the signed volume of the emitted surface must equal the sum of the
/// (positive) volumes of the prisms of the participating triangles.
fn assert_closed_and_outward(
    vm: &VolumeMesh,
    frame: &Frame,
    light: TestLight,
    vl: VolumeLight,
    indices: &[u32],
    what: &str,
) {
    let n = vm.welded_vertex_count();
    let directional = matches!(light, TestLight::Dir(_));
    let id = |i: u32| if directional && i >= n { n } else { i };
    let mut balance: HashMap<(u32, u32), i64> = HashMap::new();
    for c in indices.chunks_exact(3) {
        let v = [id(c[0]), id(c[1]), id(c[2])];
        assert!(
            v[0] != v[1] && v[1] != v[2] && v[2] != v[0],
            "{what}: emitted a degenerate triangle {c:?}"
        );
        for k in 0..3 {
            let (a, b) = (v[k], v[(k + 1) % 3]);
            *balance.entry((a.min(b), a.max(b))).or_default() += if a < b { 1 } else { -1 };
        }
    }
    let open = balance.values().filter(|&&b| b != 0).count();
    assert_eq!(open, 0, "{what}: {open} edges of the volume are not closed");

    const K: f64 = 100.0;
    let apex = match light {
        TestLight::Dir(d) => d * K,
        TestLight::Point(_) => DVec3::ZERO,
    };
    let finite = |i: u32| -> DVec3 {
        let p = frame.vertex(vm, i);
        match light {
            _ if i < n => p,
            TestLight::Point(l) => l + (p - l) * K,
            TestLight::Dir(_) => apex,
        }
    };
    let signed: f64 = indices
        .chunks_exact(3)
        .map(|c| {
            let [a, b, c] = [finite(c[0]), finite(c[1]), finite(c[2])];
            a.dot(b.cross(c)) / 6.0
        })
        .sum();
    let mut facing = Vec::new();
    vm.classify(vl, &mut facing);
    // Each participating triangle wound toward the light (t'), and its prism's signed
    // volume: for a point light the exact frustum between scale 1 and K around the
    // light, which must be positive (t' faces the light); for a directional light the
    // pyramid to the apex (whose sign only approximates the parallel prism's for
    // triangles within about 1/K of edge-on, so only the sum is compared).
    let mut expected = 0.0;
    for (t, &f) in vm.tris.iter().zip(&facing).filter(|(_, &f)| f != 0) {
        let [a, mut b, mut c] = t.map(|i| frame.vertex(vm, i));
        if f < 0 {
            std::mem::swap(&mut b, &mut c);
        }
        expected += match light {
            TestLight::Point(l) => {
                let v = (K * K * K - 1.0) * (a - l).dot((c - l).cross(b - l)) / 6.0;
                assert!(
                    v > 0.0,
                    "{what}: a participating triangle does not face the light"
                );
                v
            }
            TestLight::Dir(_) => (a - apex).dot((b - apex).cross(c - apex)) / 6.0,
        };
    }
    assert!(
        signed > 0.0 || indices.is_empty(),
        "{what}: signed volume {signed}"
    );
    assert!(
        (signed - expected).abs() <= 1e-9 * expected.abs().max(1e-30),
        "{what}: signed volume {signed}, prisms {expected}"
    );
}

#[derive(Default, Debug)]
struct Summary {
    samples: usize,
    shadowed: usize,
    inside_solid: usize,
    max_count: i32,
    skipped_points: usize,
    ambiguous_rays: usize,
}

/// Emulates the stencil for `rays` random camera rays per light and `per_ray` sample
/// points on each, and checks every sample against the truth.
fn check_mesh(
    name: &str,
    mesh: &Mesh,
    lights: &[TestLight],
    rays: usize,
    per_ray: usize,
) -> VolumeMesh {
    let vm = VolumeMesh::new(mesh);
    let frame = Frame::of(&vm);
    let oracle = Oracle::new(mesh, &frame);
    let b = vm.bounds();
    let mut indices = Vec::new();
    let mut rng = Rng::new(name.len() as u64 * 7919 + 17);
    for &light in lights {
        let (vl, light) = frame.light(light);
        // Samples in the box around the mesh, stretched on the shadow side.
        let away = match light {
            TestLight::Point(l) => (-l).normalize() * 0.6,
            TestLight::Dir(d) => d * 0.6,
        };
        let lo = frame.p(b.min) - 0.3 + away.min(DVec3::ZERO);
        let hi = frame.p(b.max) + 0.3 + away.max(DVec3::ZERO);
        let stats = vm.extract(vl, &mut indices);
        let what = format!("{name} {light:?}");
        assert_eq!(stats.volume_triangles * 3, indices.len());
        assert!(indices.len() <= vm.max_indices());
        assert_closed_and_outward(&vm, &frame, light, vl, &indices, &what);
        let prepared = prepare(&vm, &frame, light, &indices);
        let mut s = Summary::default();
        let mut done = 0;
        let mut crossings: Vec<(f64, i32)> = Vec::new();
        while done < rays {
            let camera = rng.dir() * 2.5;
            let target = DVec3::new(
                rng.range(lo.x, hi.x),
                rng.range(lo.y, hi.y),
                rng.range(lo.z, hi.z),
            );
            let r = (target - camera).normalize();
            let c = camera.extend(1.0);
            let ray = wedge(c, r.extend(0.0));
            crossings.clear();
            let mut ambiguous = false;
            for tri in &prepared {
                match cross(tri, &ray, c) {
                    Crossing::Miss => {}
                    Crossing::Hit(t, sign) => crossings.push((t, sign)),
                    Crossing::Ambiguous => {
                        ambiguous = true;
                        break;
                    }
                }
            }
            if ambiguous {
                s.ambiguous_rays += 1;
                assert!(s.ambiguous_rays < rays, "{what}: too many ambiguous rays");
                continue;
            }
            done += 1;
            crossings.sort_by(|a, b| a.0.total_cmp(&b.0));
            // Where the ray is inside the sample box.
            let inv = DVec3::ONE / r;
            let (t1, t2) = ((lo - camera) * inv, (hi - camera) * inv);
            let (t_in, t_out) = (t1.min(t2).max_element(), t1.max(t2).min_element());
            for _ in 0..per_ray {
                let tp = rng.range(t_in, t_out);
                let p = camera + r * tp;
                if crossings.iter().any(|&(t, _)| (t - tp).abs() < 1e-6) {
                    s.skipped_points += 1;
                    continue;
                }
                let Some(truth) = oracle.truth(p, light) else {
                    s.skipped_points += 1;
                    continue;
                };
                let count: i32 = crossings
                    .iter()
                    .filter(|&&(t, _)| t > tp)
                    .map(|&(_, sign)| sign)
                    .sum();
                assert_eq!(count, truth.count, "{what}: stencil count at {p} (camera {camera}) is {count}, {} surfaces toward the light", truth.count);
                if truth.inside_closed {
                    s.inside_solid += 1;
                } else {
                    assert_eq!(
                        count != 0,
                        truth.blocked,
                        "{what}: shadowed-iff-count at {p}"
                    );
                }
                s.samples += 1;
                s.shadowed += (count != 0) as usize;
                s.max_count = s.max_count.max(count);
            }
        }
        println!("{what}: rule {}, {stats:?}, {s:?}", vm.rule());
        let total = s.samples + s.skipped_points;
        assert!(
            s.skipped_points * 50 <= total,
            "{what}: too many skipped samples: {s:?}"
        );
        assert!(
            s.shadowed * 40 >= s.samples && (s.samples - s.shadowed) * 40 >= s.samples,
            "{what}: samples not mixed: {s:?}"
        );
    }
    vm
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

// ---------------------------------------------------------------------------------
// Closed meshes

#[test]
fn cube_closed_rule_counts_one_in_shadow() {
    let vm = check_mesh("cube", &primitives::cube(), &standard_lights(), 40, 40);
    assert_eq!(vm.rule(), VolumeRule::Closed);
    // Light straight above: the bottom face (2 triangles) and the 4 side faces (8) face
    // away; caps both ways from 10 triangles, walls on the 4 top edges.
    let mut out = Vec::new();
    let s = vm.extract(VolumeLight::Point(Vec3::new(0.0, 5.0, 0.0)), &mut out);
    assert_eq!(
        (
            s.silhouette_edges,
            s.wall_quads,
            s.cap_triangles,
            s.volume_triangles
        ),
        (4, 4, 20, 28)
    );
    let s = vm.extract(
        VolumeLight::Directional(Vec3::new(0.0, -1.0, 0.0)),
        &mut out,
    );
    // Side faces are edge-on: only the bottom faces away. One cap, 4 one-triangle walls.
    assert_eq!(
        (
            s.silhouette_edges,
            s.wall_quads,
            s.cap_triangles,
            s.volume_triangles
        ),
        (4, 4, 2, 6)
    );
}

#[test]
fn sphere_closed_rule() {
    let vm = check_mesh(
        "uv_sphere",
        load("uv_sphere.obj"),
        &standard_lights(),
        40,
        50,
    );
    assert_eq!(vm.rule(), VolumeRule::Closed);
}

#[test]
fn torus_closed_rule_counts_both_tubes() {
    let mut lights = standard_lights();
    lights.push(point(0.0, 0.02, 0.0)); // in the hole, surrounded by the tube
    let vm = check_mesh("torus", load("torus.obj"), &lights, 40, 50);
    assert_eq!(vm.rule(), VolumeRule::Closed);
}

#[test]
fn two_sided_triangle_is_closed_and_counts_one() {
    let mut m = Mesh {
        positions: vec![
            Vec3::new(-1.0, 0.0, -1.0),
            Vec3::new(1.0, 0.0, -1.0),
            Vec3::new(0.0, 0.0, 1.0),
        ],
        normals: vec![],
        indices: vec![0, 2, 1],
    };
    m.indices.extend([0, 1, 2]);
    let vm = check_mesh("two-sided triangle", &m, &standard_lights()[..2], 30, 40);
    assert_eq!(vm.rule(), VolumeRule::Closed);
}

// ---------------------------------------------------------------------------------
// Open, inconsistent and non-manifold meshes

#[test]
fn single_triangle_general_rule() {
    let m = Mesh {
        positions: vec![
            Vec3::new(-1.0, 0.0, -1.0),
            Vec3::new(1.0, 0.0, -1.0),
            Vec3::new(0.0, 0.0, 1.0),
        ],
        normals: vec![],
        indices: vec![0, 2, 1],
    };
    let vm = check_mesh("triangle", &m, &standard_lights(), 30, 40);
    assert_eq!(vm.rule(), VolumeRule::General);
    let mut out = Vec::new();
    for l in [
        VolumeLight::Point(Vec3::new(0.0, 3.0, 0.0)),
        VolumeLight::Point(Vec3::new(0.0, -3.0, 0.0)),
    ] {
        let s = vm.extract(l, &mut out);
        assert_eq!(
            (
                s.silhouette_edges,
                s.wall_quads,
                s.cap_triangles,
                s.volume_triangles
            ),
            (3, 3, 2, 8)
        );
    }
}

fn open_box() -> Mesh {
    // The unit cube without its +y face (face 3 of primitives::cube: axis 1, sign +).
    let mut m = primitives::cube();
    m.indices.drain(18..24);
    m
}

#[test]
fn open_box_counts_surfaces_crossed() {
    let mut lights = standard_lights();
    lights.push(point(0.0, 0.2, 0.0)); // inside the box
    let vm = check_mesh("open box", &open_box(), &lights, 40, 40);
    assert_eq!(vm.rule(), VolumeRule::General);
    assert_eq!(vm.edge_stats().boundary_edges, 4);
}

#[test]
fn cube_with_a_flipped_triangle_uses_the_general_rule() {
    let mut m = primitives::cube();
    m.indices.swap(0, 1);
    let vm = check_mesh("cube, one triangle flipped", &m, &standard_lights(), 30, 40);
    assert_eq!(vm.rule(), VolumeRule::General);
}

#[test]
fn two_sided_plane_is_non_manifold_and_counts_two() {
    let mut m = primitives::plane(Vec2::splat(1.0));
    let back: Vec<u32> = m
        .indices
        .chunks_exact(3)
        .flat_map(|c| [c[0], c[2], c[1]])
        .collect();
    m.indices.extend(back);
    let vm = check_mesh("two-sided plane", &m, &standard_lights()[..3], 30, 40);
    assert_eq!(vm.rule(), VolumeRule::General);
    assert_eq!(vm.edge_stats().non_manifold_edges, 1);
}

#[test]
fn closed_and_open_parts_use_their_own_rules() {
    let mut m = primitives::cube();
    let mut plane = primitives::plane(Vec2::splat(1.0));
    for p in &mut plane.positions {
        *p = *p * 1.5 + Vec3::new(0.3, -1.0, 0.0);
    }
    m.append(&plane);
    let vm = check_mesh("cube above a plane", &m, &standard_lights(), 40, 40);
    assert_eq!(vm.rule(), VolumeRule::Mixed);
}

#[test]
fn teapot_general_rule() {
    let mut lights = standard_lights();
    lights.push(directional(-0.2, 0.3, -1.0));
    let vm = check_mesh("teapot", load("utah_teapot_bezier.obj"), &lights, 40, 50);
    assert_ne!(vm.rule(), VolumeRule::Closed);
}

#[test]
fn bunny_general_rule() {
    let lights = [
        point(0.05, 1.2, 0.1),
        point(-0.55, 0.1, 0.45),
        directional(0.6, -1.0, 0.35),
    ];
    let vm = check_mesh("bunny", load("stanford_bunny.obj"), &lights, 30, 60);
    assert_ne!(vm.rule(), VolumeRule::Closed);
}

#[test]
fn dragon_res2_non_manifold() {
    let lights = [
        point(0.05, 1.2, 0.1),
        point(0.9, 0.5, -0.6),
        directional(0.6, -1.0, 0.35),
    ];
    let vm = check_mesh(
        "dragon res2",
        load("stanford_dragon_vrip_res2.obj"),
        &lights,
        30,
        60,
    );
    assert_ne!(vm.rule(), VolumeRule::Closed);
}

// ---------------------------------------------------------------------------------
// Edge cases and the buffer contract

#[test]
fn edge_on_and_degenerate_triangles_add_nothing() {
    let m = Mesh {
        positions: vec![
            Vec3::new(-1.0, 0.0, -1.0),
            Vec3::new(1.0, 0.0, -1.0),
            Vec3::new(0.0, 0.0, 1.0),
        ],
        normals: vec![],
        indices: vec![0, 2, 1],
    };
    let vm = VolumeMesh::new(&m);
    let mut out = vec![7; 5];
    let s = vm.extract(VolumeLight::Point(Vec3::new(3.0, 0.0, 0.5)), &mut out);
    assert_eq!((s, out.len()), (ExtractStats::default(), 0));
    let s = vm.extract(VolumeLight::Directional(Vec3::X), &mut out);
    assert_eq!((s, out.len()), (ExtractStats::default(), 0));

    // Degenerate and zero-area triangles appended to a cube change nothing.
    let cube = primitives::cube();
    let mut dirty = cube.clone();
    dirty.indices.extend([0, 1, 0, 2, 2, 2]);
    dirty.positions.push(Vec3::new(0.5, 0.5, 0.5) * 3.0);
    dirty.positions.push(Vec3::new(0.5, 0.5, 0.5) * 5.0);
    let (p, q) = (
        dirty.positions.len() as u32 - 2,
        dirty.positions.len() as u32 - 1,
    );
    let corner = (0..24)
        .find(|&i| dirty.positions[i as usize] == Vec3::splat(0.5))
        .unwrap();
    dirty.indices.extend([corner, p, q]); // collinear with the corner: zero area, one sheet
    let (clean, dirty) = (VolumeMesh::new(&cube), VolumeMesh::new(&dirty));
    assert_eq!(dirty.edge_stats().degenerate_triangles, 2);
    assert_eq!(dirty.edge_stats().zero_area_triangles, 1);
    assert_eq!(dirty.caster_triangles(), 12);
    let mut a = Vec::new();
    for l in [
        VolumeLight::Point(Vec3::new(2.0, 3.0, 1.0)),
        VolumeLight::Directional(Vec3::new(-1.0, -2.0, 0.5)),
    ] {
        let sa = clean.extract(l, &mut a);
        let sb = dirty.extract(l, &mut out);
        assert_eq!(sa, sb);
        // Same triangles up to the index of the w = 0 copies (the zero-area triangle adds
        // two welded vertices).
        let (na, nb) = (clean.welded_vertex_count(), dirty.welded_vertex_count());
        let canon = |v: &[u32], n: u32| {
            v.iter()
                .map(|&i| if i >= n { i - n + 1000 } else { i })
                .collect::<Vec<_>>()
        };
        assert_eq!(canon(&a, na), canon(&out, nb));
    }
}

#[test]
fn index_buffer_is_reused_without_allocation() {
    let vm = VolumeMesh::new(load("torus.obj"));
    let mut out = Vec::new();
    let light = VolumeLight::Point(Vec3::new(0.3, 4.0, 0.2));
    vm.extract(light, &mut out);
    let (ptr, cap) = (out.as_ptr(), out.capacity());
    for _ in 0..3 {
        vm.extract(light, &mut out);
        vm.extract(VolumeLight::Directional(Vec3::NEG_Y), &mut out); // smaller
        assert_eq!((out.as_ptr(), out.capacity()), (ptr, cap));
    }
    assert!(out.len() <= vm.max_indices());
}

#[test]
fn vertex_buffer_layout() {
    let cube = primitives::cube();
    let vm = VolumeMesh::new(&cube);
    let n = vm.welded_vertex_count() as usize;
    assert_eq!((n, vm.vertices().len()), (8, 16));
    for i in 0..n {
        let (a, b) = (vm.vertices()[i], vm.vertices()[n + i]);
        assert_eq!((a[3], b[3]), (1.0, 0.0));
        assert_eq!(a[..3], b[..3]);
    }
    assert_eq!(vm.baseline_triangles(), 96);
}

#[test]
fn extract_is_usable_from_several_threads() {
    let vm = VolumeMesh::new(load("uv_sphere.obj"));
    let reference: Vec<Vec<u32>> = (0..4)
        .map(|k| {
            let mut out = Vec::new();
            vm.extract(VolumeLight::Point(Vec3::new(k as f32, 3.0, 1.0)), &mut out);
            out
        })
        .collect();
    std::thread::scope(|s| {
        for (k, want) in reference.iter().enumerate() {
            let vm = &vm;
            s.spawn(move || {
                let mut out = Vec::new();
                for _ in 0..20 {
                    vm.extract(VolumeLight::Point(Vec3::new(k as f32, 3.0, 1.0)), &mut out);
                    assert_eq!(&out, want);
                }
            });
        }
    });
}

#[test]
fn volume_mesh_is_send_and_sync() {
    fn assert_send_sync<T: Send + Sync>() {}
    assert_send_sync::<VolumeMesh>();
}
