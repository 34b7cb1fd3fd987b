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
    /// Winding number of the closed-rule components around the point minus the one
    /// around the light: crossed light-facing minus crossed away-facing closed-rule
    /// triangles (each closed component is a 2-cycle, so this does not depend on the
    /// path). With the light outside every solid (checked by `check`), not 0 exactly
    /// when the point is inside a closed solid; parity would miss nested or
    /// overlapping parts (winding 2), whose shadow rays can cross light-facing
    /// triangles only.
    pub(super) winding: i32,
}

impl Truth {
    pub(super) fn inside_closed(&self) -> bool {
        self.winding != 0
    }
}

pub(super) struct Oracle {
    bvh: Bvh,
    closed: Vec<bool>,
}

impl Oracle {
    /// The expected rule per triangle comes from the adjacency alone, not from the
    /// volume mesh under test: `Adjacency::closed_components` (every edge of the
    /// component balanced), itself checked against a separate count of directed edges
    /// in the adjacency tests.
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

    /// Calls `f(k, dot(n, d))` for every triangle `k` the segment `p + t d`,
    /// `0 <= t <= tmax`, crosses. False when the answer depends on rounding (through an
    /// edge, grazing, or an end point on a triangle).
    fn crossings(&self, p: DVec3, d: DVec3, tmax: f64, mut f: impl FnMut(usize, f64)) -> bool {
        let len = d.length();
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
            f(k, n.dot(d));
        });
        !ambiguous
    }

    /// None when the answer depends on rounding.
    pub(super) fn truth(&self, p: DVec3, light: TestLight) -> Option<Truth> {
        let (d, tmax) = match light {
            TestLight::Point(l) => (l - p, 1.0),
            TestLight::Dir(dir) => (-dir, f64::INFINITY),
        };
        let mut out = Truth {
            count: 0,
            blocked: false,
            winding: 0,
        };
        let exact = self.crossings(p, d, tmax, |k, n_dot_d| {
            out.blocked = true;
            if self.closed[k] {
                // The shadow ray runs from P toward the light, so a triangle whose
                // normal points along it faces the light.
                let away = n_dot_d < 0.0;
                out.winding += if away { -1 } else { 1 };
                out.count += away as i32;
            } else {
                out.count += 1;
            }
        });
        exact.then_some(out)
    }

    /// Winding number of the closed-rule components around `p`, from rays to infinity
    /// (the first of `tries` random directions whose answer does not depend on rounding).
    pub(super) fn closed_winding_at(&self, p: DVec3, rng: &mut Rng, tries: usize) -> Option<i32> {
        (0..tries).find_map(|_| {
            let d = rng.dir();
            let mut w = 0;
            let exact = self.crossings(p, d, f64::INFINITY, |k, n_dot_d| {
                if self.closed[k] {
                    // Going outward, a crossing toward a triangle's front (normal
                    // along the ray) leaves its solid: w(p) = exits - entries.
                    w += if n_dot_d > 0.0 { 1 } else { -1 };
                }
            });
            exact.then_some(w)
        })
    }
}
