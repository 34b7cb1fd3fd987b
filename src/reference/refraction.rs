//! Refraction (T1), `render.refraction = true`, in the reference backend only; the ash
//! backend draws the lecture's refraction-free model (T2/T3 straight through) and warns.
//!
//! T1 on the slide reads sin(theta_1) / sin(theta_2) = nu_1 / nu_2, which is upside down:
//! Snell's law is n_1 sin(theta_1) = n_2 sin(theta_2), so that ratio is n_2 / n_1, and that
//! is what [`refract`] computes.
//!
//! Along a ray (the camera's, a mirror's reflected one, or one already bent), the
//! transparent surfaces in front of its opaque hit are visited near to far
//! (`transparency.rs`'s order reversed). The first whose refraction changes the direction
//! ends the straight run at its point P:
//!
//! - The normal is the surface's shading normal at P (the polygon's Newell normal for
//!   flat, the interpolated vertex normals otherwise: `Reference::shading_normal`), turned
//!   against the ray. n_1 / n_2 is 1 / `ior` where the ray meets the front side (the one the
//!   geometric normal faces, by winding) and `ior` / 1 where it meets the back side, so a
//!   closed two-sided mesh (a glass sphere, a slab) bends a ray in and back out. A lone
//!   surface is an interface into glass, not a pane: a ray that enters stays bent.
//! - Beyond the critical angle (sin(theta_2) > 1, only where n_1 > n_2) the ray is totally
//!   reflected: it continues along the mirror direction about that normal instead.
//! - Other surfaces within the shadow-ray epsilon beyond P along the run are at P too: they
//!   bend the ray there in turn and are composited with it.
//! - The bent ray leaves P (that surface's triangle and everything within the epsilon left
//!   out) and sees its nearest surface of any kind, with no far plane: the far plane clips
//!   the camera's straight run (and the straight reflected ray of a mirror it sees) only.
//!   An opaque hit is shaded as usual, from a virtual eye on the bent ray's line as far
//!   behind P as the path travelled so far (so V points back along the ray, as the mirrored
//!   eye does for a reflection); a mirror there adds ks times its reflection if the ray
//!   has not been reflected yet (one bounce, L1). A miss is the background. The transparent
//!   surfaces in front of that hit composite over it and may bend the ray again.
//! - That colour is C for the surfaces of the run from P to the eye, laid over it by T2/T3
//!   as without refraction; surfaces of the run beyond P are not reached.
//! - At most [`MAX_BENDS`] bends (a refraction or a total reflection at one surface) per
//!   camera ray, counted along its whole path, through a mirror too; past them the ray goes
//!   straight on and composites the rest as without refraction.
//!
//! The pixel's hit, visibility and N.L stay the camera ray's straight opaque hit, as without
//! refraction (`--debug` views and the GPU comparisons see the same surfaces); only the
//! colour follows the bent rays. Every surface a bent ray hits, opaque, transparent or seen
//! in a mirror, feeds its key into the pixel's transparency hash word (`mask.rs`), together
//! with one word per turn telling refractions from total reflections, so edges seen through
//! glass are masked; its `fragile` flag is the pixel's too.

use super::bvh::{Hit, Ray};
use super::mirror::Mirror;
use super::shade::{facing, opaque, Surface};
use super::transparency::{Layers, Span};
use super::{mask, Reference};
use glam::Vec3;

/// The most bends (refractions and total internal reflections, one per surface) one camera
/// ray takes, counted along its path through mirror reflections; past them it goes
/// straight. Eight is
/// two two-sided closed shapes seen through each other twice over (each bends a ray in and
/// out), and bounds the work a ray trapped by total internal reflection does.
pub const MAX_BENDS: u32 = 8;

/// A bend that refracts, as the mask's layer hash records it (two bits per bend)...
const REFRACTED: u32 = 1;
/// ...and one that reflects totally.
const REFLECTED: u32 = 2;

/// What a surface does to a ray (T1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Bend {
    /// n_1 = n_2: the ray goes on unchanged.
    Straight,
    /// The refracted unit direction.
    Refracted(Vec3),
    /// Total internal reflection: the unit mirror direction.
    Reflected(Vec3),
}

/// Snell's law (T1, as physics writes it: n_1 sin(theta_1) = n_2 sin(theta_2); the slide's
/// sin(theta_1) / sin(theta_2) = nu_1 / nu_2 is inverted) for the unit direction `d` meeting
/// a surface with unit normal `n` turned against it (n . d <= 0), `eta` = n_1 / n_2.
///
/// The refracted direction keeps d's tangential part scaled by eta, so sin(theta_2) =
/// eta sin(theta_1): t = eta d + (eta cos(theta_1) - cos(theta_2)) n. Where
/// eta^2 sin^2(theta_1) > 1 no such direction exists (beyond the critical angle
/// asin(n_2 / n_1)): the mirror direction d + 2 cos(theta_1) n.
pub fn refract(d: Vec3, n: Vec3, eta: f32) -> Bend {
    // Equal indices: exactly straight, so that ior = 1 draws the refraction-free image.
    if eta == 1.0 {
        return Bend::Straight;
    }
    let cos_i = -n.dot(d);
    let sin2_t = eta * eta * (1.0 - cos_i * cos_i).max(0.0);
    if sin2_t > 1.0 {
        return Bend::Reflected((d + 2.0 * cos_i * n).normalize_or(d));
    }
    let cos_t = (1.0 - sin2_t).sqrt();
    Bend::Refracted((eta * d + (eta * cos_i - cos_t) * n).normalize_or(d))
}

/// Where a straight run of a ray ends: the surfaces at one point, one or more of which
/// bend it.
#[derive(Clone, Copy, Debug)]
pub(super) struct Turn {
    /// Into the run's hits (far to near): the farthest surface at the point; it and every
    /// nearer one are composited over what the bent ray sees.
    pub index: usize,
    /// The run's ray parameter at the point.
    pub t: f32,
    /// The point, on the nearest of those surfaces.
    pub point: Vec3,
    /// The unit direction the ray leaves in.
    pub dir: Vec3,
    /// That nearest surface's triangle (object, triangle).
    pub skip: (u32, u32),
    /// [`REFRACTED`] or [`REFLECTED`] per bend at the point, two bits each, for the mask.
    pub events: u32,
    /// How many of the surfaces at the point bent the ray.
    pub bends: u32,
}

impl Reference<'_> {
    /// With refraction on and fewer than [`MAX_BENDS`] bends taken (`bends`), the first
    /// turn along `span`, whose transparent surfaces are `hits` (far to near), bending no
    /// more than the bends left; `None` otherwise, and where no surface changes the
    /// direction.
    pub(super) fn first_turn(&self, span: &Span, hits: &[Hit], bends: u32) -> Option<Turn> {
        if !self.scene.render.refraction || bends >= MAX_BENDS {
            return None;
        }
        let budget = MAX_BENDS - bends;
        let mut dir = span.ray.dir;
        let mut turn: Option<Turn> = None;
        for (i, hit) in hits.iter().enumerate().rev() {
            if let Some(turn) = turn.as_mut() {
                if (hit.t - turn.t) * span.ray.dir.length() > self.epsilon {
                    break;
                }
                // At the turn's point: composited with it, and bends it there too.
                turn.index = i;
                if turn.bends == budget {
                    continue;
                }
            }
            let (new, event) = match self.bend_at(hit, dir) {
                Bend::Straight => continue,
                Bend::Refracted(d) => (d, REFRACTED),
                Bend::Reflected(d) => (d, REFLECTED),
            };
            dir = new;
            let t = turn.get_or_insert_with(|| {
                let tri = &self.world.bvh.tris[hit.index];
                let b = hit.bary;
                Turn {
                    index: i,
                    t: hit.t,
                    point: tri.v[0] * b[0] + tri.v[1] * b[1] + tri.v[2] * b[2],
                    dir,
                    skip: (tri.object, tri.triangle),
                    events: 0,
                    bends: 0,
                }
            });
            t.dir = dir;
            t.events = t.events << 2 | event;
            t.bends += 1;
        }
        turn
    }

    /// T1 at the transparent hit `hit` for a ray arriving along `dir`.
    fn bend_at(&self, hit: &Hit, dir: Vec3) -> Bend {
        let tri = &self.world.bvh.tris[hit.index];
        let ior = self
            .scene
            .material_of(&self.scene.objects[tri.object as usize])
            .ior;
        // Into the front side (the one the winding's normal faces) the ray enters the
        // material: n_1 / n_2 = 1 / ior; through the back it leaves: ior / 1.
        let eta = if tri.ng.dot(dir) < 0.0 {
            1.0 / ior
        } else {
            ior
        };
        let n = self.shading_normal(tri, hit.bary, 1.0);
        let n = if n.dot(dir) > 0.0 { -n } else { n };
        refract(dir, n, eta)
    }

    /// The colour the ray of `span` sees once bent at `turn`, after `bends` earlier bends:
    /// its nearest surface along the new direction, shaded, with its mirror's reflection
    /// and under its own transparent surfaces (each of which may bend it again).
    pub(super) fn behind_turn(
        &self,
        span: &Span,
        turn: &Turn,
        layers: &mut Layers,
        bends: u32,
    ) -> Vec3 {
        let bends = bends + turn.bends;
        layers.hash = Some(mask::hash_layer(layers.hash, &[turn.events]));
        let (p, dir) = (turn.point, turn.dir);
        let ray = Ray::new(p, dir);
        // The surfaces at P were composited with the turn: leave them behind.
        let t_min = self.epsilon;
        let found = self.world.bvh.closest_covered(
            &ray,
            t_min,
            f32::INFINITY,
            |t| opaque(t) && facing(t, dir) && Some(t.object) != span.exclude,
            |t, b| self.covers(&ray, t, b),
        );
        let behind = Span {
            ray: &ray,
            t: (t_min, found.map_or(f32::INFINITY, |h| h.t)),
            // The bent ray's line, continued back by the length of the path up to P.
            eye: p - dir * span.eye.distance(p),
            cos_forward: span.cos_forward,
            exclude: span.exclude,
            reflect: span.reflect,
            skip: Some(turn.skip),
        };
        self.composite(&behind, layers, bends, |layers| {
            self.seen(&behind, found, layers, bends)
        })
    }

    /// The colour of `found`, the opaque hit of the bent ray of `span` (the background for
    /// `None`), with its mirror's reflection where `span.reflect`; its key goes into the
    /// layer hash.
    fn seen(&self, span: &Span, found: Option<Hit>, layers: &mut Layers, bends: u32) -> Vec3 {
        let own = &mut layers.shading;
        let surface = match found {
            Some(h) => Some(self.shade(span.ray, &h, None, span.eye, span.cos_forward, own)),
            None => {
                own.miss(self.background(span.ray.dir));
                None
            }
        };
        let mut color = own.color;
        layers.hash = Some(mask::hash_layer(layers.hash, &own.key));
        layers.fragile |= own.fragile;
        let mirror = surface
            .filter(|_| span.reflect)
            .and_then(|surface| Some((surface, self.mirror(surface.object)?)));
        if let Some((surface, mirror)) = mirror {
            color += mirror.ks * self.bent_reflection(mirror, &surface, span, layers, bends);
        }
        color
    }

    /// What the bent camera ray of `span` sees reflected in `mirror` at `surface` (L1, as
    /// `add_reflection` for a straight one, with no far plane), its surfaces' keys fed into
    /// the layer hash.
    fn bent_reflection(
        &self,
        mirror: &Mirror,
        surface: &Surface,
        span: &Span,
        layers: &mut Layers,
        bends: u32,
    ) -> Vec3 {
        let (ray, eye, found) =
            self.reflected_ray(mirror, surface, span.ray, span.eye, f32::INFINITY);
        let reflected = Span {
            ray: &ray,
            t: (0.0, found.map_or(f32::INFINITY, |h| h.t)),
            eye,
            cos_forward: span.cos_forward,
            exclude: Some(surface.object as u32),
            reflect: false,
            skip: None,
        };
        self.composite(&reflected, layers, bends, |layers| {
            self.seen(&reflected, found, layers, bends)
        })
    }
}
