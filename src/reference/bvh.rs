//! A bounding volume hierarchy over world-space triangles and the watertight ray-triangle
//! test it is traversed with.
//!
//! - Build: binned surface-area heuristic, [`BINS`] bins per axis over the triangle
//!   centroids, top-down with an explicit stack. Traversal and intersection both cost
//!   one unit; a node becomes a leaf when no split is cheaper than intersecting all its
//!   triangles and it holds at most [`MAX_LEAF`] of them. Larger nodes always split: at
//!   the best SAH plane, or at the median centroid along the widest axis where SAH finds
//!   no plane or the tree is deeper than [`SAH_MAX_DEPTH`] (so the depth stays below the
//!   traversal stack, [`STACK`]); triangles whose centroids all coincide are halved by index.
//! - Traversal: closest hit visits the nearer child first and shrinks `t_max` as it finds
//!   hits; any hit (shadow rays) stops at the first accepted triangle. Both take a filter,
//!   which is how primary rays cull back faces and shadow rays skip non-casters.
//! - Ray-triangle: Woop, Benthin and Wald, "Watertight Ray/Triangle Intersection" (JCGT
//!   2013): the triangle is sheared into ray space and the three edge functions are
//!   evaluated there (recomputed in f64 when one is exactly 0), so a ray through a shared
//!   edge or vertex hits at least one of the triangles around it: nothing leaks through a
//!   closed mesh. Box tests scale their exit distance by 1 + 2 gamma(3) (Ize, "Robust BVH
//!   Ray Traversal", JCGT 2013) so rounding never culls a box the ray touches.

use glam::Vec3;

/// Bins per axis of the SAH sweep.
pub const BINS: usize = 16;
/// Most triangles a leaf holds unless its centroids cannot be told apart.
pub const MAX_LEAF: usize = 8;
/// Below this depth SAH chooses the splits; deeper nodes split at the median.
pub const SAH_MAX_DEPTH: usize = 48;
/// Traversal stack size: SAH_MAX_DEPTH plus at most 32 median levels (2^32 triangles).
const STACK: usize = 96;

/// One world-space triangle as the BVH stores it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tri {
    pub v: [Vec3; 3],
    /// Unit geometric normal of the front side (winding, flipped when det(model) < 0).
    pub ng: Vec3,
    /// Index into `Scene::objects`.
    pub object: u32,
    /// Triangle index within the object's mesh.
    pub triangle: u32,
    /// [`CULL_BACK`] | [`CASTS_SHADOWS`].
    pub flags: u32,
}

/// Primary rays skip this triangle's back face (one-sided material).
pub const CULL_BACK: u32 = 1;
/// Shadow rays are blocked by this triangle.
pub const CASTS_SHADOWS: u32 = 2;

/// A ray prepared for the watertight test: the axis of the largest direction component
/// becomes z, and the shear that maps the direction onto +z is precomputed.
#[derive(Clone, Copy, Debug)]
pub struct Ray {
    pub origin: Vec3,
    /// Need not be unit length; hit distances are in units of its length.
    pub dir: Vec3,
    inv_dir: Vec3,
    k: [usize; 3],
    shear: Vec3,
}

impl Ray {
    pub fn new(origin: Vec3, dir: Vec3) -> Ray {
        let a = dir.abs();
        let kz = if a.x > a.y {
            if a.x > a.z {
                0
            } else {
                2
            }
        } else if a.y > a.z {
            1
        } else {
            2
        };
        let (mut kx, mut ky) = ((kz + 1) % 3, (kz + 2) % 3);
        if dir[kz] < 0.0 {
            std::mem::swap(&mut kx, &mut ky); // keep the winding of the sheared triangle
        }
        let shear = Vec3::new(dir[kx] / dir[kz], dir[ky] / dir[kz], 1.0 / dir[kz]);
        Ray {
            origin,
            dir,
            inv_dir: dir.recip(),
            k: [kx, ky, kz],
            shear,
        }
    }

    #[cfg(test)]
    pub fn at(&self, t: f32) -> Vec3 {
        self.origin + self.dir * t
    }
}

/// Where a ray meets a triangle: t in ray units and the barycentric weights of v0, v1, v2.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    pub t: f32,
    pub bary: [f32; 3],
    /// Index into [`Bvh::tris`].
    pub index: usize,
}

/// The watertight test, both sides, for t in (t_min, t_max).
#[inline]
pub fn intersect(ray: &Ray, v: &[Vec3; 3], t_min: f32, t_max: f32) -> Option<(f32, [f32; 3])> {
    let [kx, ky, kz] = ray.k;
    let s = ray.shear;
    let (a, b, c) = (v[0] - ray.origin, v[1] - ray.origin, v[2] - ray.origin);
    let (ax, ay) = (a[kx] - s.x * a[kz], a[ky] - s.y * a[kz]);
    let (bx, by) = (b[kx] - s.x * b[kz], b[ky] - s.y * b[kz]);
    let (cx, cy) = (c[kx] - s.x * c[kz], c[ky] - s.y * c[kz]);
    let (mut u, mut v, mut w) = (cx * by - cy * bx, ax * cy - ay * cx, bx * ay - by * ax);
    if u == 0.0 || v == 0.0 || w == 0.0 {
        // On an edge in f32: decide in f64 so both triangles of the edge agree.
        let f = |x: f32| x as f64;
        u = (f(cx) * f(by) - f(cy) * f(bx)) as f32;
        v = (f(ax) * f(cy) - f(ay) * f(cx)) as f32;
        w = (f(bx) * f(ay) - f(by) * f(ax)) as f32;
    }
    if (u < 0.0 || v < 0.0 || w < 0.0) && (u > 0.0 || v > 0.0 || w > 0.0) {
        return None;
    }
    let det = u + v + w;
    if det == 0.0 {
        return None;
    }
    let t = (u * s.z * a[kz] + v * s.z * b[kz] + w * s.z * c[kz]) / det;
    if !(t > t_min && t < t_max) {
        return None; // also rejects NaN
    }
    let inv = 1.0 / det;
    Some((t, [u * inv, v * inv, w * inv]))
}

#[derive(Clone, Copy, Debug)]
struct Node {
    min: Vec3,
    max: Vec3,
    /// Leaf: first triangle. Interior: left child (the right one follows it).
    start: u32,
    /// Triangles in a leaf; 0 for an interior node.
    count: u32,
}

/// Entry distance of the ray into the box, if it meets it within [t_min, t_max].
#[inline]
fn enter(min: Vec3, max: Vec3, ray: &Ray, t_min: f32, t_max: f32) -> Option<f32> {
    // 1 + 2 gamma(3) (Ize 2013): the exit distance is never rounded below the true one.
    const ROBUST: f32 = 1.0 + 2.0 * (3.0 * f32::EPSILON * 0.5) / (1.0 - 3.0 * f32::EPSILON * 0.5);
    let t0 = (min - ray.origin) * ray.inv_dir;
    let t1 = (max - ray.origin) * ray.inv_dir;
    // f32::min/max drop a NaN (0 * inf at a slab the ray lies in), keeping the other bound.
    let near = t0.min(t1).max_element().max(t_min);
    let far = (t0.max(t1).min_element() * ROBUST).min(t_max);
    (near <= far).then_some(near)
}

#[derive(Clone, Copy)]
struct PrimRef {
    min: Vec3,
    max: Vec3,
    centroid: Vec3,
    index: u32,
}

fn half_area(min: Vec3, max: Vec3) -> f32 {
    let d = (max - min).max(Vec3::ZERO);
    d.x * d.y + d.y * d.z + d.z * d.x
}

/// The BVH and its triangles, in leaf order.
#[derive(Clone, Debug, Default)]
pub struct Bvh {
    nodes: Vec<Node>,
    pub tris: Vec<Tri>,
}

impl Bvh {
    pub fn build(tris: Vec<Tri>) -> Bvh {
        if tris.is_empty() {
            return Bvh::default();
        }
        let mut refs: Vec<PrimRef> = tris
            .iter()
            .enumerate()
            .map(|(i, t)| {
                let (min, max) = (
                    t.v[0].min(t.v[1]).min(t.v[2]),
                    t.v[0].max(t.v[1]).max(t.v[2]),
                );
                PrimRef {
                    min,
                    max,
                    centroid: (min + max) * 0.5,
                    index: i as u32,
                }
            })
            .collect();
        let mut nodes = Vec::with_capacity(tris.len());
        nodes.push(Node {
            min: Vec3::ZERO,
            max: Vec3::ZERO,
            start: 0,
            count: 0,
        });
        // (node, first prim, end prim, depth)
        let mut stack = vec![(0usize, 0usize, refs.len(), 0usize)];
        while let Some((node, start, end, depth)) = stack.pop() {
            let prims = &mut refs[start..end];
            let (mut min, mut max) = (Vec3::INFINITY, Vec3::NEG_INFINITY);
            let (mut cmin, mut cmax) = (Vec3::INFINITY, Vec3::NEG_INFINITY);
            for p in prims.iter() {
                (min, max) = (min.min(p.min), max.max(p.max));
                (cmin, cmax) = (cmin.min(p.centroid), cmax.max(p.centroid));
            }
            let split = split(prims, min, max, cmin, cmax, depth);
            nodes[node].min = min;
            nodes[node].max = max;
            match split {
                Some(mid) => {
                    let left = nodes.len();
                    nodes.push(nodes[node]);
                    nodes.push(nodes[node]);
                    nodes[node].start = left as u32;
                    nodes[node].count = 0;
                    stack.push((left, start, start + mid, depth + 1));
                    stack.push((left + 1, start + mid, end, depth + 1));
                }
                None => {
                    nodes[node].start = start as u32;
                    nodes[node].count = (end - start) as u32;
                }
            }
        }
        let tris = refs.iter().map(|r| tris[r.index as usize]).collect();
        Bvh { nodes, tris }
    }

    /// The nearest triangle with t in (t_min, t_max) that `accept` lets through.
    pub fn closest(
        &self,
        ray: &Ray,
        t_min: f32,
        mut t_max: f32,
        accept: impl Fn(&Tri) -> bool,
    ) -> Option<Hit> {
        let root = self.nodes.first()?;
        enter(root.min, root.max, ray, t_min, t_max)?;
        let mut best = None;
        let (mut stack, mut sp, mut node) = ([0u32; STACK], 0, 0usize);
        loop {
            let n = &self.nodes[node];
            if n.count > 0 {
                for i in n.start as usize..(n.start + n.count) as usize {
                    let tri = &self.tris[i];
                    if !accept(tri) {
                        continue;
                    }
                    if let Some((t, bary)) = intersect(ray, &tri.v, t_min, t_max) {
                        t_max = t;
                        best = Some(Hit { t, bary, index: i });
                    }
                }
            } else {
                let (l, r) = (n.start as usize, n.start as usize + 1);
                let tl = enter(self.nodes[l].min, self.nodes[l].max, ray, t_min, t_max);
                let tr = enter(self.nodes[r].min, self.nodes[r].max, ray, t_min, t_max);
                match (tl, tr) {
                    (Some(a), Some(b)) => {
                        let (near, far) = if a <= b { (l, r) } else { (r, l) };
                        stack[sp] = far as u32;
                        sp += 1;
                        node = near;
                        continue;
                    }
                    (Some(_), None) => {
                        node = l;
                        continue;
                    }
                    (None, Some(_)) => {
                        node = r;
                        continue;
                    }
                    (None, None) => {}
                }
            }
            if sp == 0 {
                return best;
            }
            sp -= 1;
            node = stack[sp] as usize;
        }
    }

    /// Whether any triangle that `accept` lets through meets the ray in (t_min, t_max).
    pub fn any(&self, ray: &Ray, t_min: f32, t_max: f32, accept: impl Fn(&Tri) -> bool) -> bool {
        let Some(root) = self.nodes.first() else {
            return false;
        };
        if enter(root.min, root.max, ray, t_min, t_max).is_none() {
            return false;
        }
        let (mut stack, mut sp) = ([0u32; STACK], 1);
        while sp > 0 {
            sp -= 1;
            let n = &self.nodes[stack[sp] as usize];
            if n.count > 0 {
                let tris = &self.tris[n.start as usize..(n.start + n.count) as usize];
                if tris
                    .iter()
                    .any(|tri| accept(tri) && intersect(ray, &tri.v, t_min, t_max).is_some())
                {
                    return true;
                }
            } else {
                for child in [n.start, n.start + 1] {
                    let c = &self.nodes[child as usize];
                    if enter(c.min, c.max, ray, t_min, t_max).is_some() {
                        stack[sp] = child;
                        sp += 1;
                    }
                }
            }
        }
        false
    }

    /// Depth of the deepest leaf (the root is depth 0).
    #[cfg(test)]
    pub fn depth(&self) -> usize {
        fn walk(nodes: &[Node], i: usize) -> usize {
            let n = &nodes[i];
            if n.count > 0 {
                0
            } else {
                1 + walk(nodes, n.start as usize).max(walk(nodes, n.start as usize + 1))
            }
        }
        if self.nodes.is_empty() {
            0
        } else {
            walk(&self.nodes, 0)
        }
    }
}

/// Where to split `prims` (an index into it, 0 < mid < len), or `None` for a leaf.
/// Reorders `prims` so that [..mid] is the left child.
fn split(
    prims: &mut [PrimRef],
    min: Vec3,
    max: Vec3,
    cmin: Vec3,
    cmax: Vec3,
    depth: usize,
) -> Option<usize> {
    let count = prims.len();
    if count <= 2 {
        return None;
    }
    let extent = cmax - cmin;
    let axis = extent.max_position();
    if extent[axis] <= 0.0 {
        // Every centroid coincides: no plane separates them; halve only to bound leaf size.
        return (count > MAX_LEAF).then_some(count / 2);
    }
    if depth < SAH_MAX_DEPTH {
        if let Some((axis, bin)) = best_sah_split(prims, min, max, cmin, extent, count) {
            let scale = BINS as f32 / extent[axis];
            let left = |p: &PrimRef| bin_of(p.centroid[axis], cmin[axis], scale) <= bin;
            let mid = partition(prims, left);
            if mid > 0 && mid < count {
                return Some(mid);
            }
        } else if count <= MAX_LEAF {
            return None;
        }
    }
    // Median along the widest centroid axis.
    let mid = count / 2;
    prims.select_nth_unstable_by(mid, |a, b| a.centroid[axis].total_cmp(&b.centroid[axis]));
    Some(mid)
}

#[inline]
fn bin_of(c: f32, cmin: f32, scale: f32) -> usize {
    (((c - cmin) * scale) as usize).min(BINS - 1)
}

/// The SAH-cheapest (axis, last left bin), if splitting beats a leaf or the node is too big for one.
fn best_sah_split(
    prims: &[PrimRef],
    min: Vec3,
    max: Vec3,
    cmin: Vec3,
    extent: Vec3,
    count: usize,
) -> Option<(usize, usize)> {
    let parent = half_area(min, max).max(f32::MIN_POSITIVE);
    let mut best: Option<(f32, usize, usize)> = None;
    for axis in 0..3 {
        if extent[axis] <= 0.0 {
            continue;
        }
        let scale = BINS as f32 / extent[axis];
        let mut bins = [(Vec3::INFINITY, Vec3::NEG_INFINITY, 0usize); BINS];
        for p in prims {
            let b = &mut bins[bin_of(p.centroid[axis], cmin[axis], scale)];
            *b = (b.0.min(p.min), b.1.max(p.max), b.2 + 1);
        }
        // right[i]: area and count of bins i+1.. (the right side of a split after bin i).
        let mut right = [(0.0f32, 0usize); BINS];
        let (mut rmin, mut rmax, mut rc) = (Vec3::INFINITY, Vec3::NEG_INFINITY, 0);
        for i in (1..BINS).rev() {
            (rmin, rmax, rc) = (rmin.min(bins[i].0), rmax.max(bins[i].1), rc + bins[i].2);
            right[i - 1] = (half_area(rmin, rmax), rc);
        }
        let (mut lmin, mut lmax, mut lc) = (Vec3::INFINITY, Vec3::NEG_INFINITY, 0);
        for i in 0..BINS - 1 {
            (lmin, lmax, lc) = (lmin.min(bins[i].0), lmax.max(bins[i].1), lc + bins[i].2);
            let (ra, rc) = right[i];
            if lc == 0 || rc == 0 {
                continue;
            }
            let cost = 1.0 + (half_area(lmin, lmax) * lc as f32 + ra * rc as f32) / parent;
            if best.is_none_or(|b| cost < b.0) {
                best = Some((cost, axis, i));
            }
        }
    }
    let (cost, axis, bin) = best?;
    (cost < count as f32 || count > MAX_LEAF).then_some((axis, bin))
}

/// Moves the prims `left` accepts to the front; returns how many there are.
fn partition(prims: &mut [PrimRef], left: impl Fn(&PrimRef) -> bool) -> usize {
    let mut mid = 0;
    for i in 0..prims.len() {
        if left(&prims[i]) {
            prims.swap(i, mid);
            mid += 1;
        }
    }
    mid
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{primitives, Mesh};
    use glam::Mat4;

    /// xorshift64*: deterministic, no dependency.
    struct Rng(u64);
    impl Rng {
        fn new(seed: u64) -> Rng {
            Rng(seed.max(1))
        }
        fn f32(&mut self) -> f32 {
            self.0 ^= self.0 >> 12;
            self.0 ^= self.0 << 25;
            self.0 ^= self.0 >> 27;
            (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 40) as f32 / (1u64 << 24) as f32
        }
        fn signed(&mut self) -> Vec3 {
            Vec3::new(self.f32(), self.f32(), self.f32()) * 2.0 - 1.0
        }
    }

    fn tris_of(mesh: &Mesh, model: Mat4) -> Vec<Tri> {
        (0..mesh.triangle_count())
            .map(|t| {
                let v = mesh
                    .triangle_positions(t)
                    .map(|p| model.transform_point3(p));
                let ng = (v[1] - v[0]).cross(v[2] - v[0]).normalize_or_zero();
                Tri {
                    v,
                    ng,
                    object: 0,
                    triangle: t as u32,
                    flags: CASTS_SHADOWS,
                }
            })
            .collect()
    }

    fn brute_force(tris: &[Tri], ray: &Ray) -> Option<(f32, u32)> {
        let mut best: Option<(f32, u32)> = None;
        for tri in tris {
            let t_max = best.map_or(f32::INFINITY, |b| b.0);
            if let Some((t, _)) = intersect(ray, &tri.v, 0.0, t_max) {
                best = Some((t, tri.triangle));
            }
        }
        best
    }

    #[test]
    fn bvh_agrees_with_brute_force_on_random_rays() {
        let meshes = [
            (
                primitives::sphere(48, 24),
                Mat4::from_translation(Vec3::new(0.1, -0.2, 0.3)),
            ),
            (
                primitives::torus(1.0, 0.25, 64, 32),
                Mat4::from_rotation_x(0.7),
            ),
        ];
        let mut rng = Rng::new(7);
        for (mesh, model) in &meshes {
            let tris = tris_of(mesh, *model);
            let bvh = Bvh::build(tris.clone());
            assert_eq!(bvh.tris.len(), tris.len());
            assert!(bvh.depth() < STACK);
            let mut hits = 0;
            for _ in 0..3000 {
                let origin = rng.signed() * 2.5;
                // Half aimed at the mesh, half anywhere.
                let dir = if rng.f32() < 0.5 {
                    rng.signed() * 0.5 - origin
                } else {
                    rng.signed()
                };
                let ray = Ray::new(origin, dir);
                let want = brute_force(&tris, &ray);
                let got = bvh.closest(&ray, 0.0, f32::INFINITY, |_| true);
                match (want, got) {
                    (None, None) => {}
                    (Some((t, tri)), Some(h)) => {
                        hits += 1;
                        assert_eq!(h.t, t, "ray {ray:?}");
                        // Ties at shared edges may pick either triangle, at the same t.
                        if bvh.tris[h.index].triangle != tri {
                            assert!(
                                intersect(&ray, &bvh.tris[h.index].v, 0.0, f32::INFINITY).is_some()
                            );
                        }
                    }
                    _ => panic!("bvh {got:?} vs brute force {want:?} for {ray:?}"),
                }
                assert_eq!(bvh.any(&ray, 0.0, f32::INFINITY, |_| true), want.is_some());
                if let Some((t, _)) = want {
                    assert!(
                        !bvh.any(&ray, 0.0, t * 0.999, |_| true)
                            || brute_force_any(&tris, &ray, t * 0.999)
                    );
                }
            }
            assert!(hits > 600, "too few rays hit: {hits}");
        }
    }

    fn brute_force_any(tris: &[Tri], ray: &Ray, t_max: f32) -> bool {
        tris.iter()
            .any(|t| intersect(ray, &t.v, 0.0, t_max).is_some())
    }

    #[test]
    fn rays_through_shared_edges_and_vertices_never_leak() {
        // From inside a closed sphere, aim exactly at every vertex and edge midpoint:
        // each ray must hit the mesh (Möller-Trumbore with a strict test can miss these).
        let mesh = primitives::sphere(64, 32);
        let model = Mat4::from_scale_rotation_translation(
            Vec3::new(1.3, 0.7, 1.1),
            glam::Quat::from_rotation_y(0.3),
            Vec3::new(0.2, 0.1, -0.4),
        );
        let tris = tris_of(&mesh, model);
        let bvh = Bvh::build(tris.clone());
        let centre = model.transform_point3(Vec3::ZERO);
        let mut targets = vec![];
        for t in &tris {
            targets.extend(t.v);
            targets.extend([
                (t.v[0] + t.v[1]) * 0.5,
                (t.v[1] + t.v[2]) * 0.5,
                (t.v[2] + t.v[0]) * 0.5,
            ]);
        }
        for target in targets {
            let ray = Ray::new(centre, target - centre);
            assert!(
                bvh.closest(&ray, 0.0, f32::INFINITY, |_| true).is_some(),
                "leak toward {target}"
            );
            // And from outside, through the same point.
            let outside = centre + (target - centre) * 3.0;
            let ray = Ray::new(outside, centre - outside);
            assert!(
                bvh.closest(&ray, 0.0, f32::INFINITY, |_| true).is_some(),
                "leak from {outside}"
            );
        }
    }

    #[test]
    fn filter_and_interval_are_respected() {
        let tris = tris_of(&primitives::plane(glam::Vec2::splat(2.0)), Mat4::IDENTITY);
        let bvh = Bvh::build(tris);
        let down = Ray::new(Vec3::new(0.1, 1.0, 0.2), Vec3::NEG_Y);
        let h = bvh.closest(&down, 0.0, f32::INFINITY, |_| true).unwrap();
        assert!((h.t - 1.0).abs() < 1e-6);
        assert!((h.bary.iter().sum::<f32>() - 1.0).abs() < 1e-6);
        assert!((down.at(h.t) - Vec3::new(0.1, 0.0, 0.2)).length() < 1e-6);
        assert!(bvh.closest(&down, 0.0, 0.99, |_| true).is_none());
        assert!(bvh.closest(&down, 0.0, f32::INFINITY, |_| false).is_none());
        assert!(!bvh.any(&down, 1.01, f32::INFINITY, |_| true));
        assert!(Bvh::build(vec![])
            .closest(&down, 0.0, f32::INFINITY, |_| true)
            .is_none());
    }
}
