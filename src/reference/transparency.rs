//! Transparent surfaces (T2-T4), as both backends composite them: over the colour C of a
//! ray's opaque hit (with its mirror's reflection; the background on a miss), every
//! transparent triangle the ray meets strictly in front of that hit, or up to the far plane
//! on a miss, is laid one by one, farthest first (T4):
//!
//! - `interpolated` (T2): C = (1 - k_t) I' + k_t C;
//! - `filtered` (T3): C = I' + k_t O_t C, per channel;
//!
//! with I' the surface's own lit value (`Reference::shade`; `volume` and `planar` lights
//! shadow it by their counts where the order takes them: [`Reference::counts_at`]). Culling is the primary rays': one-sided back faces are skipped,
//! two-sided surfaces count on both sides. With `render.refraction` off (the default, the
//! lecture's model) refraction is ignored: the ray goes straight through every surface. On,
//! the nearest surface that bends the ray (T1) ends the straight run: C below it is the
//! colour seen along the bent ray instead of the opaque hit's (`refraction.rs`).
//!
//! - Order: t descending; exact ties by object, then triangle index, ascending, so the
//!   later object ends on top, as the later draw does on the GPU.
//! - A ray through the shared edge of two triangles of one polygon may meet both: of hits
//!   on the same object and polygon within [`SAME_POINT`] (relative) of each other only the
//!   first in that order counts, as the rasteriser draws the edge once.
//! - Along a ray a planar mirror reflects, the same between the mirror point and the
//!   reflected opaque hit, the mirror itself excluded (`mirror.rs`).
//! - Only the colour changes: hits, visibility and N.L stay the opaque hit's (the straight
//!   ray's, with refraction too). Each surface's mask key goes into the pixel key's last
//!   word, its `fragile` flag into the pixel's (`mask.rs`); with refraction, those of every
//!   surface a bent ray meets as well.

use super::bvh::{Hit, Ray, Tri};
use super::shade::{facing, opaque, Scratch};
use super::{mask, Reference};
use crate::scene::{Material, Transparency};
use glam::Vec3;
use std::cmp::Ordering;

/// Two hits of one polygon whose ray parameters differ by at most this fraction are the
/// same point on its shared edge (the watertight test found it in both triangles).
const SAME_POINT: f32 = 1e-5;

/// The transparent surfaces along one pixel's rays, and the buffers to find and shade them.
#[derive(Clone, Debug)]
pub(super) struct Layers {
    /// Hit buffers, one taken per ray being composited (refracted rays composite inside
    /// their parent's compositing) and given back when it is done.
    pool: Vec<Vec<Hit>>,
    /// Each surface's own shading I' and its key (a refracted ray's opaque hit's too).
    pub(super) shading: Scratch,
    /// FNV-1a over the keys of every surface composited so far; `None` before the first.
    pub hash: Option<u32>,
    /// One of those surfaces is fragile (`shade::fragile`).
    pub fragile: bool,
}

impl Layers {
    pub fn new(lights: usize) -> Layers {
        Layers {
            pool: vec![],
            shading: Scratch::new(lights, false, false),
            hash: None,
            fragile: false,
        }
    }

    /// Forgets the previous pixel's surfaces.
    pub fn begin(&mut self) {
        self.hash = None;
        self.fragile = false;
    }
}

/// A stretch of one ray along which transparent surfaces are composited.
pub(super) struct Span<'r> {
    pub ray: &'r Ray,
    /// The open range of ray parameters: the opaque hit (or the far plane) ends it.
    pub t: (f32, f32),
    /// Where the surfaces are seen from: the camera, or its mirror image for a reflected ray.
    pub eye: Vec3,
    /// Turns a ray parameter into view depth.
    pub cos_forward: f32,
    /// The mirror a reflected ray leaves, which it never meets.
    pub exclude: Option<u32>,
    /// A mirror met along this span's refracted continuation adds its reflection (L1): a
    /// camera ray that has not been reflected yet (one bounce).
    pub reflect: bool,
    /// The triangle (object, triangle) a refracted ray leaves, which it never meets again.
    pub skip: Option<(u32, u32)>,
}

impl Reference<'_> {
    /// Composites the transparent surfaces along the primary ray `ray` in (t_min, t_max)
    /// over `s.color` and records them in `s`'s key and fragility; nothing in a scene
    /// without transparency.
    pub(super) fn composite_primary(
        &self,
        ray: &Ray,
        t_min: f32,
        t_max: f32,
        cos_forward: f32,
        s: &mut Scratch,
    ) {
        let Some(layers) = s.layers.as_deref_mut() else {
            return;
        };
        let span = Span {
            ray,
            t: (t_min, t_max),
            eye: self.scene.camera.position,
            cos_forward,
            exclude: None,
            reflect: true,
            skip: None,
        };
        let opaque = s.color;
        s.color = self.composite(&span, layers, 0, |_| opaque);
        s.fragile |= layers.fragile;
        mask::set_layers(&mut s.key, layers.hash);
    }

    /// T4: the colour along `span`: `behind(layers)`, what lies behind its transparent
    /// surfaces (the opaque hit's colour), with every one of them laid over it, farthest
    /// first, each one's key and fragility fed into `layers`. With refraction, while the ray
    /// has turned fewer than [`MAX_BENDS`](super::refraction::MAX_BENDS) times (`bends`), the surfaces from the nearest one
    /// that bends it on are laid over what the bent ray sees instead; `behind` is not asked
    /// for, and the surfaces beyond them are left out: the ray no longer reaches them.
    pub(super) fn composite(
        &self,
        span: &Span,
        layers: &mut Layers,
        bends: u32,
        behind: impl FnOnce(&mut Layers) -> Vec3,
    ) -> Vec3 {
        let mut hits = layers.pool.pop().unwrap_or_default();
        self.transparent_hits(span, &mut hits);
        let (mut color, first) = match self.first_turn(span, &hits, bends) {
            Some(turn) => (self.behind_turn(span, &turn, layers, bends), turn.index),
            None => (behind(layers), 0),
        };
        for (k, hit) in hits.iter().enumerate().skip(first) {
            let own = &mut layers.shading;
            let counts_at = self.counts_at(&hits[first..], k - first);
            self.shade(
                span.ray,
                hit,
                Some(counts_at),
                span.eye,
                span.cos_forward,
                own,
            );
            let tri = &self.world.bvh.tris[hit.index];
            let object = &self.scene.objects[tri.object as usize];
            let material = self.scene.material_of(object);
            // glTF BLEND with a texture: k_t = 1 - coverage at the hit.
            let k_t = match material.alpha_blend {
                true => 1.0 - self.coverage(span.ray, tri, hit.bary),
                false => material.transmission,
            };
            color = over(material, k_t, own.color, color);
            layers.hash = Some(mask::hash_layer(layers.hash, &own.key));
            layers.fragile |= own.fragile;
        }
        layers.pool.push(hits);
        color
    }

    /// Shadows on glass: where the stencil counts of `hits[k]` (far to near) are taken, as
    /// the GPU takes them. `exact`: at each peeled layer itself, and for what lies nearer
    /// than the last layer peeled, at that layer. `sorted`: at the nearest surface of the
    /// same object along the ray (a two-sided bubble's back takes its front's).
    fn counts_at<'h>(&self, hits: &'h [Hit], k: usize) -> &'h Hit {
        match self.peel_layers {
            Some(layers) => &hits[k.min(layers.max(1) as usize - 1)],
            None => {
                let object = |h: &Hit| self.world.bvh.tris[h.index].object;
                let own = object(&hits[k]);
                hits[k..]
                    .iter()
                    .rev()
                    .find(|h| object(h) == own)
                    .unwrap_or(&hits[k])
            }
        }
    }

    /// The transparent triangles `span` meets, far to near, one per polygon and point.
    fn transparent_hits(&self, span: &Span, hits: &mut Vec<Hit>) {
        hits.clear();
        let dir = span.ray.dir;
        let accept = |t: &Tri| {
            !opaque(t)
                && facing(t, dir)
                && Some(t.object) != span.exclude
                && Some((t.object, t.triangle)) != span.skip
        };
        let (t_min, t_max) = span.t;
        let covers = |t: &Tri, b| self.covers(span.ray, t, b);
        self.world
            .bvh
            .all_hits_covered(span.ray, t_min, t_max, accept, covers, hits);
        if hits.len() < 2 {
            return;
        }
        hits.sort_unstable_by(|a, b| self.far_to_near(a, b));
        hits.dedup_by(|later, kept| self.same_point(later, kept));
    }

    /// T4's order: farther first; exact ties by object, then triangle, ascending.
    fn far_to_near(&self, a: &Hit, b: &Hit) -> Ordering {
        let id = |h: &Hit| {
            let t = &self.world.bvh.tris[h.index];
            (t.object, t.triangle)
        };
        b.t.total_cmp(&a.t).then_with(|| id(a).cmp(&id(b)))
    }

    /// Whether two hits are one point of one polygon, found in both triangles of its edge.
    fn same_point(&self, a: &Hit, b: &Hit) -> bool {
        let (ta, tb) = (&self.world.bvh.tris[a.index], &self.world.bvh.tris[b.index]);
        if ta.object != tb.object || (a.t - b.t).abs() > SAME_POINT * a.t.abs().max(b.t.abs()) {
            return false;
        }
        let mesh = &self.scene.objects[ta.object as usize].mesh;
        mesh.polygon(ta.triangle as usize) == mesh.polygon(tb.triangle as usize)
    }
}

/// One transparent surface of `material` with transmission `k_t`, lit value `own`, over
/// the colour `behind`.
fn over(material: &Material, k_t: f32, own: Vec3, behind: Vec3) -> Vec3 {
    match material.transparency {
        // T2
        Transparency::Interpolated => (1.0 - k_t) * own + k_t * behind,
        // T3, per channel
        Transparency::Filtered => own + k_t * material.filter * behind,
    }
}
