//! A bounding volume hierarchy over world-space triangles and the watertight ray-triangle
//! test it is traversed with.
//!
//! - Build: binned surface-area heuristic, [`BVH_BINS`] bins per axis over the triangle
//!   centroids, top-down with an explicit stack. Traversal and intersection both cost
//!   one unit; a node becomes a leaf when no split is cheaper than intersecting all its
//!   triangles and it holds at most [`BVH_MAX_LEAF`] of them. Larger nodes always split: at
//!   the best SAH plane, or at the median centroid along the widest axis where SAH finds
//!   no plane or the tree is deeper than [`BVH_SAH_MAX_DEPTH`] (so the depth stays below the
//!   traversal stack, [`BVH_STACK`]); triangles whose centroids all coincide are halved by index.
//! - Traversal: closest hit visits the nearer child first and shrinks `t_max` as it finds
//!   hits; any hit (shadow rays) stops at the first accepted triangle; all hits
//!   (transparent surfaces, T4) visits every box the ray meets in its range and collects
//!   every accepted triangle, unordered. All three take a filter, which is how primary rays
//!   cull back faces and skip transparent triangles and shadow rays skip non-casters.
//! - Ray-triangle: Woop, Benthin and Wald, "Watertight Ray/Triangle Intersection" (JCGT
//!   2013): the triangle is sheared into ray space and the three edge functions are
//!   evaluated there (recomputed in f64 when one is exactly 0), so a ray through a shared
//!   edge or vertex hits at least one of the triangles around it: nothing leaks through a
//!   closed mesh. Box tests scale their exit distance by 1 + 2 gamma(3) (Ize, "Robust BVH
//!   Ray Traversal", JCGT 2013) so rounding never culls a box the ray touches.

use crate::config::{BVH_BINS, BVH_MAX_LEAF, BVH_SAH_MAX_DEPTH, BVH_STACK};
use glam::Vec3;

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
    /// [`CULL_BACK`] | [`CASTS_SHADOWS`] | [`TRANSPARENT`] | [`MASKED`].
    pub flags: u32,
}

/// Primary rays skip this triangle's back face (one-sided material).
pub const CULL_BACK: u32 = 1;
/// Shadow rays are blocked by this triangle.
pub const CASTS_SHADOWS: u32 = 2;
/// The material is transparent (T2, T3): composited over the opaque hit, never the hit.
pub const TRANSPARENT: u32 = 4;
/// The material has an alpha cut-off (glTF MASK): a hit counts only where the surface
/// covers it (the `covers` filter of the `_covered` traversals).
pub const MASKED: u32 = 8;

/// Whether a hit at barycentrics `b` of `tri` counts: always, but on a [`MASKED`] triangle
/// only where `covers` says its alpha passes the cut-off.
fn covered(tri: &Tri, b: [f32; 3], covers: &impl Fn(&Tri, [f32; 3]) -> bool) -> bool {
    tri.flags & MASKED == 0 || covers(tri, b)
}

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
    /// The pixel quad it stands for, where a texture's level of detail needs it (camera
    /// rays and their mirror reflections).
    pub footprint: Option<super::texture::Footprint>,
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
            footprint: None,
        }
    }

    pub fn with_footprint(self, footprint: Option<super::texture::Footprint>) -> Ray {
        Ray { footprint, ..self }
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
    #[cfg(test)]
    pub fn closest(
        &self,
        ray: &Ray,
        t_min: f32,
        t_max: f32,
        accept: impl Fn(&Tri) -> bool,
    ) -> Option<Hit> {
        self.closest_covered(ray, t_min, t_max, accept, |_, _| true)
    }

    /// [`Self::closest`] where a [`MASKED`] triangle's hit counts only if
    /// `covers(triangle, barycentrics)` (an alpha cut-off's holes let the ray on).
    pub fn closest_covered(
        &self,
        ray: &Ray,
        t_min: f32,
        mut t_max: f32,
        accept: impl Fn(&Tri) -> bool,
        covers: impl Fn(&Tri, [f32; 3]) -> bool,
    ) -> Option<Hit> {
        let root = self.nodes.first()?;
        enter(root.min, root.max, ray, t_min, t_max)?;
        let mut best = None;
        let (mut stack, mut sp, mut node) = ([0u32; BVH_STACK], 0, 0usize);
        loop {
            let n = &self.nodes[node];
            if n.count > 0 {
                for i in n.start as usize..(n.start + n.count) as usize {
                    let tri = &self.tris[i];
                    if !accept(tri) {
                        continue;
                    }
                    if let Some((t, bary)) = intersect(ray, &tri.v, t_min, t_max) {
                        if !covered(tri, bary, &covers) {
                            continue;
                        }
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
    #[cfg(test)]
    pub fn any(&self, ray: &Ray, t_min: f32, t_max: f32, accept: impl Fn(&Tri) -> bool) -> bool {
        self.any_covered(ray, t_min, t_max, accept, |_, _| true)
    }

    /// [`Self::any`] with [`Self::closest_covered`]'s `covers`.
    pub fn any_covered(
        &self,
        ray: &Ray,
        t_min: f32,
        t_max: f32,
        accept: impl Fn(&Tri) -> bool,
        covers: impl Fn(&Tri, [f32; 3]) -> bool,
    ) -> bool {
        self.leaves(ray, t_min, t_max, |_, tris| {
            tris.iter().any(|tri| {
                accept(tri)
                    && intersect(ray, &tri.v, t_min, t_max)
                        .is_some_and(|(_, b)| covered(tri, b, &covers))
            })
        })
    }

    /// Appends to `out` every triangle that `accept` lets through and the ray meets in
    /// (t_min, t_max), in no particular order.
    #[cfg(test)]
    pub fn all_hits(
        &self,
        ray: &Ray,
        t_min: f32,
        t_max: f32,
        accept: impl Fn(&Tri) -> bool,
        out: &mut Vec<Hit>,
    ) {
        self.all_hits_covered(ray, t_min, t_max, accept, |_, _| true, out)
    }

    /// [`Self::all_hits`] with [`Self::closest_covered`]'s `covers`.
    pub fn all_hits_covered(
        &self,
        ray: &Ray,
        t_min: f32,
        t_max: f32,
        accept: impl Fn(&Tri) -> bool,
        covers: impl Fn(&Tri, [f32; 3]) -> bool,
        out: &mut Vec<Hit>,
    ) {
        self.leaves(ray, t_min, t_max, |start, tris| {
            for (i, tri) in tris.iter().enumerate() {
                if !accept(tri) {
                    continue;
                }
                if let Some((t, bary)) = intersect(ray, &tri.v, t_min, t_max) {
                    if !covered(tri, bary, &covers) {
                        continue;
                    }
                    out.push(Hit {
                        t,
                        bary,
                        index: start + i,
                    });
                }
            }
            false
        });
    }

    /// Calls `leaf(first index, triangles)` for every leaf whose box the ray meets in
    /// [t_min, t_max], in no particular order, until it returns true; returns whether it did.
    fn leaves(
        &self,
        ray: &Ray,
        t_min: f32,
        t_max: f32,
        mut leaf: impl FnMut(usize, &[Tri]) -> bool,
    ) -> bool {
        let Some(root) = self.nodes.first() else {
            return false;
        };
        if enter(root.min, root.max, ray, t_min, t_max).is_none() {
            return false;
        }
        let (mut stack, mut sp) = ([0u32; BVH_STACK], 1);
        while sp > 0 {
            sp -= 1;
            let n = &self.nodes[stack[sp] as usize];
            if n.count > 0 {
                let start = n.start as usize;
                if leaf(start, &self.tris[start..start + n.count as usize]) {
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
        return (count > BVH_MAX_LEAF).then_some(count / 2);
    }
    if depth < BVH_SAH_MAX_DEPTH {
        if let Some((axis, bin)) = best_sah_split(prims, min, max, cmin, extent, count) {
            let scale = BVH_BINS as f32 / extent[axis];
            let left = |p: &PrimRef| bin_of(p.centroid[axis], cmin[axis], scale) <= bin;
            let mid = partition(prims, left);
            if mid > 0 && mid < count {
                return Some(mid);
            }
        } else if count <= BVH_MAX_LEAF {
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
    (((c - cmin) * scale) as usize).min(BVH_BINS - 1)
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
        let scale = BVH_BINS as f32 / extent[axis];
        let mut bins = [(Vec3::INFINITY, Vec3::NEG_INFINITY, 0usize); BVH_BINS];
        for p in prims {
            let b = &mut bins[bin_of(p.centroid[axis], cmin[axis], scale)];
            *b = (b.0.min(p.min), b.1.max(p.max), b.2 + 1);
        }
        // right[i]: area and count of bins i+1.. (the right side of a split after bin i).
        let mut right = [(0.0f32, 0usize); BVH_BINS];
        let (mut rmin, mut rmax, mut rc) = (Vec3::INFINITY, Vec3::NEG_INFINITY, 0);
        for i in (1..BVH_BINS).rev() {
            (rmin, rmax, rc) = (rmin.min(bins[i].0), rmax.max(bins[i].1), rc + bins[i].2);
            right[i - 1] = (half_area(rmin, rmax), rc);
        }
        let (mut lmin, mut lmax, mut lc) = (Vec3::INFINITY, Vec3::NEG_INFINITY, 0);
        for i in 0..BVH_BINS - 1 {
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
    (cost < count as f32 || count > BVH_MAX_LEAF).then_some((axis, bin))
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
