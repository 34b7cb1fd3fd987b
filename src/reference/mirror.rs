//! Planar mirrors (L1; docs/interface.md: a mirror "shows its own lit intensity plus ks
//! times the reflected image"), as the ash backend draws them: the scene seen from the
//! camera reflected in the mirror plane, the mirror itself left out, one bounce.
//!
//! A primary ray that hits a mirror object at P (either side of a two-sided one) gets its
//! ordinary shading plus ks * R, where R is the colour of the reflected ray: from P along
//! reflect(d, n), the primary direction mirrored in the plane (the line from the reflected
//! eye e' through P, continued beyond the plane). Its nearest hit, t > 0, on any object but
//! that mirror, with the primary rays' culling by its own direction, is shaded with the eye
//! e' and the usual shadow rays; a mirror it meets is a plain surface there. With a far
//! plane the unfolded ray's view depth (t_primary + t_reflected) * dot(d, forward) must not
//! exceed it; there is no near limit. A miss shows the background. Transparent triangles are
//! never that hit: those the reflected ray meets before it (or before the far plane) are
//! composited over R, far to near, as along a primary ray (`transparency.rs`, T2-T4), and
//! with `render.refraction` bend it as they bend a primary ray (`refraction.rs`, T1). A
//! camera ray bent by glass that meets a mirror is reflected the same way, from the bent
//! ray's virtual eye and with no far plane (`refraction.rs`).
//!
//! Only the primary hit goes into the frame's hits, visibility and N.L; the reflected
//! ray's mask key fills the second half of the pixel's key (`mask.rs`) and its `fragile`
//! flag is the pixel's too.

use super::bvh::{Hit, Ray};
use super::shade::{facing, opaque, Scratch, Surface};
use super::transparency::Span;
use super::{mask, Reference};
use crate::geometry::planar::reflect_point;
use crate::scene::Scene;
use glam::{Vec3, Vec4};

/// An object drawn as a planar mirror.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Mirror {
    /// The world plane (n, d), |n| = 1.
    pub plane: Vec4,
    /// The mirror material's `ks`: the weight of the reflected image, per channel.
    pub ks: Vec3,
}

/// Per object, its mirror if it is drawn as one; empty when the scene has no mirror, so
/// that other scenes pay one bounds check per primary hit.
pub(super) fn mirrors(scene: &Scene) -> Vec<Option<Mirror>> {
    let mut per_object = vec![];
    for (object, plane) in scene.mirrors() {
        per_object.resize(scene.objects.len(), None);
        let ks = scene.material_of(&scene.objects[object]).ks;
        per_object[object] = Some(Mirror { plane, ks });
    }
    per_object
}

impl Reference<'_> {
    /// The mirror that object `object` is drawn as, if any.
    pub(super) fn mirror(&self, object: usize) -> Option<&Mirror> {
        self.mirrors.get(object)?.as_ref()
    }

    /// Adds ks times the reflected image to the primary ray `ray`'s shading of its hit `hit`
    /// (`surface`) on `mirror`, and records the reflected ray's key and fragility in `s`.
    pub(super) fn add_reflection(
        &self,
        mirror: &Mirror,
        ray: &Ray,
        hit: &Hit,
        surface: &Surface,
        cos_forward: f32,
        s: &mut Scratch,
    ) {
        let camera = &self.scene.camera;
        let t_max = camera
            .far
            .map_or(f32::INFINITY, |f| f / cos_forward - hit.t);
        let own = surface.object as u32;
        let lights = self.scene.lights.len();
        let r = s
            .reflected
            .get_or_insert_with(|| Box::new(Scratch::new(lights, false, false)));
        let (reflected, eye, found) =
            self.reflected_ray(mirror, surface, ray, camera.position, t_max);
        match found {
            Some(h) => {
                self.shade(&reflected, &h, None, eye, cos_forward, r);
            }
            None => r.miss(self.background(reflected.dir)),
        }
        if let Some(layers) = s.layers.as_deref_mut() {
            let span = Span {
                ray: &reflected,
                t: (0.0, found.map_or(t_max, |h| h.t)),
                eye,
                cos_forward,
                exclude: Some(own),
                reflect: false,
                skip: None,
            };
            let opaque = r.color;
            r.color = self.composite(&span, layers, 0, |_| opaque);
        }
        s.color += mirror.ks * r.color;
        mask::set_reflected(&mut s.key, &r.key);
        s.fragile |= r.fragile;
        s.penumbra |= r.penumbra;
    }

    /// The ray `ray` reflected at `surface` on `mirror`, the mirror image of `eye`
    /// it is seen from, and its nearest opaque hit before `t_max`, the mirror left out.
    pub(super) fn reflected_ray(
        &self,
        mirror: &Mirror,
        surface: &Surface,
        ray: &Ray,
        eye: Vec3,
        t_max: f32,
    ) -> (Ray, Vec3, Option<Hit>) {
        let dir = ray.dir;
        let n = mirror.plane.truncate();
        // L1: the eye and the ray direction mirrored in the plane; the ray leaves P into the
        // eye's side, where everything the reflected view shows lies.
        let eye = reflect_point(mirror.plane, eye);
        let dir = dir - 2.0 * dir.dot(n) * n;
        let footprint = ray.footprint.map(|f| f.reflected(mirror.plane));
        let reflected = Ray::new(surface.position, dir).with_footprint(footprint);
        let own = surface.object as u32;
        let found = self.world.bvh.closest_covered(
            &reflected,
            0.0,
            t_max,
            |t| t.object != own && opaque(t) && facing(t, dir),
            |t, b| self.covers(&reflected, t, b),
        );
        (reflected, eye, found)
    }
}
