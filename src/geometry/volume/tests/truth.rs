//! Brute-force truth: a BVH over the mesh's triangles, and for a sample point the
//! triangles its shadow ray crosses, counted by the rule the adjacency gives them.

use super::*;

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

pub(super) struct Truth {
    /// Expected stencil count: crossed general-rule triangles + crossed away-facing
    /// closed-rule triangles.
    pub(super) count: i32,
    pub(super) blocked: bool,
    /// Odd number of closed-rule crossings: the point is inside a closed solid.
    pub(super) inside_closed: bool,
}

pub(super) struct Oracle {
    bvh: Bvh,
    closed: Vec<bool>,
}

impl Oracle {
    /// The expected rule per triangle comes from the adjacency alone, not from the
    /// volume mesh under test.
    pub(super) fn new(mesh: &Mesh, frame: &Frame) -> Oracle {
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
    pub(super) fn truth(&self, p: DVec3, light: TestLight) -> Option<Truth> {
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
