//! One primary ray: the nearest opaque surface, its colour by docs/interface.md "Lighting,
//! exactly", the hard visibility of every light at the hit point and the ray's mask key. On a
//! planar mirror the colour also gets ks times what the reflected ray sees (`mirror.rs`, L1),
//! which is shaded by `Reference::shade` too, with the reflected eye in place of the camera.
//! The transparent surfaces in front are then composited over that colour, far to near
//! (`transparency.rs`, T2-T4), or with `render.refraction` over what the ray sees once they
//! bend it (`refraction.rs`, T1).
//!
//! I = emissive + I_a k_a + sum over lights of unshadowed(light, P_s, N_s, V_s) * visibility(P)
//! - `eye` is the camera's position for primary rays and its mirror image e' for a ray a
//!   mirror reflected.
//! - S3 Phong: P_s = P, N_s = the vertex normals interpolated with the hit's barycentrics
//!   and renormalised, V_s = normalize(eye - P).
//! - S2 Gouraud: `unshadowed` at each vertex (its position, normal and direction to the
//!   eye), interpolated with the barycentrics, per light, so visibility stays per pixel.
//! - S1 flat: `unshadowed` once per polygon (the mesh's face before triangulation) at its
//!   centroid (the average of its vertices), with its Newell normal, V from the centroid.
//! - Two-sided back faces flip every normal (vertex, interpolated, polygon) toward the viewer.
//! - D1 `planar_style = "darken"`: a planar light whose shadow falls on a receiver point
//!   adds its term anyway, and the point's whole I is multiplied by `planar_darken` once
//!   per such light (planar_darken^k); visibility below stays the shadow test itself.
//! - visibility(P) is always evaluated at the hit point itself: 1 for lights without
//!   shadows (and for a planar light on a surface that is no planar receiver); 0 on a
//!   caster's polygon whose plane, on the side seen, faces away from the light (the
//!   self-shadowing rule of docs/interface.md, as the GPU applies it); otherwise a shadow
//!   ray toward the light, blocked by any caster triangle (no culling), leaving from P
//!   offset by the shadow-ray epsilon along the geometric normal, on the light's side; for
//!   a `pcss` light of size, the fraction of its disc such rays reach (`visibility.rs`).
//! - A transparent surface (k_t > 0) takes the visibility of `volume` and `planar` lights
//!   where their stencil counts are taken for it (docs/interface.md, "Shadows on glass"):
//!   at itself in `exact` order (past the last peeled layer, at that layer), at its
//!   object's nearest surface along the ray in `sorted` order; the facing-away rule stays
//!   its own polygon's. `map` and `pcf` lights cast their shadow ray as anywhere else.

use super::bvh::{Hit, Ray, Tri, CULL_BACK, TRANSPARENT};
use super::texture::Footprint;
use super::transparency::Layers;
use super::visibility::{self_shadow_fragile, self_shadowed};
use super::{mask, Reference};
use crate::config::{REFERENCE_FRAGILE_JUMP, REFERENCE_FRAGILE_TOLERANCE, REFERENCE_LIT_SIDE};
use crate::lighting::{
    self,
    light::{attenuation, spot_factor},
};
use crate::scene::{Light, LightKind, Material, PlanarStyle, Shading, ShadowTechnique};
use glam::{Vec2, Vec3};

/// Per-ray results that depend on the number of lights, reused between rays.
#[derive(Clone, Debug)]
pub(super) struct Scratch {
    pub color: Vec3,
    pub visibility: Vec<f32>,
    pub n_dot_l: Vec<f32>,
    pub key: Vec<u32>,
    /// A per-polygon (flat) or per-vertex (Gouraud) decision lies within
    /// [`REFERENCE_FRAGILE_TOLERANCE`] of its threshold: the GPU may decide the other way for the
    /// whole facet, so the pixel is masked whatever its neighbours show.
    pub fragile: bool,
    /// The hit lies in a pcss light's penumbra or its margin (`visibility.rs`): masked, and
    /// so are its neighbours, where the GPU's penumbra may run a pixel wider.
    pub penumbra: bool,
    /// The scratch of the ray a mirror reflects, made on the first mirror hit.
    pub reflected: Option<Box<Scratch>>,
    /// The transparent surfaces along the pixel's rays; `None` in a scene without any.
    pub layers: Option<Box<Layers>>,
}

impl Scratch {
    /// For primary rays of a scene with `lights` lights and, if `mirrors`, planar mirrors
    /// and, if `transparent`, transparent objects; `Scratch::new(lights, false, false)` is
    /// one ray's.
    pub fn new(lights: usize, mirrors: bool, transparent: bool) -> Scratch {
        Scratch {
            color: Vec3::ZERO,
            visibility: vec![1.0; lights],
            n_dot_l: vec![0.0; lights],
            key: vec![0; mask::pixel_stride(lights, mirrors, transparent)],
            fragile: false,
            penumbra: false,
            reflected: None,
            layers: transparent.then(|| Box::new(Layers::new(lights))),
        }
    }

    /// A ray that hit nothing: the background, every light visible, an empty key.
    pub fn miss(&mut self, background: Vec3) {
        self.color = background;
        self.visibility.fill(1.0);
        self.n_dot_l.fill(0.0);
        mask::begin(&mut self.key, None, None);
        self.fragile = false;
        self.penumbra = false;
    }
}

/// What a primary ray hit, without the per-light values (those are in [`Scratch`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Surface {
    pub object: usize,
    pub triangle: usize,
    pub position: Vec3,
    pub normal: Vec3,
    pub geometric_normal: Vec3,
    pub barycentrics: [f32; 3],
    pub distance: f32,
    pub view_depth: f32,
    pub back_face: bool,
}

impl Reference<'_> {
    /// Traces the primary ray through `pixel` (pixel units, y down; centres at +0.5) and
    /// fills `s`; returns the opaque surface it hit.
    pub(super) fn trace(&self, pixel: Vec2, s: &mut Scratch) -> Option<Surface> {
        let Some((ray, t_min, t_max, cos)) = self.primary_ray(pixel) else {
            let (w, h) = (self.scene.render.width, self.scene.render.height);
            s.miss(self.background(self.scene.camera.ray_direction(pixel, w, h)));
            return None;
        };
        let dir = ray.dir;
        let hit = self.world.bvh.closest_covered(
            &ray,
            t_min,
            t_max,
            |t| opaque(t) && facing(t, dir),
            |t, b| self.covers(&ray, t, b),
        );
        // Before the mirror's reflected ray, whose transparent surfaces count for the pixel.
        if let Some(layers) = s.layers.as_deref_mut() {
            layers.begin();
        }
        let surface = match hit {
            Some(h) => {
                let surface = self.shade(&ray, &h, None, self.scene.camera.position, cos, s);
                if let Some(mirror) = self.mirror(surface.object) {
                    self.add_reflection(mirror, &ray, &h, &surface, cos, s);
                }
                Some(surface)
            }
            None => {
                s.miss(self.background(dir));
                None
            }
        };
        let t_opaque = hit.map_or(t_max, |h| h.t);
        self.composite_primary(&ray, t_min, t_opaque, cos, s);
        surface
    }

    /// The camera's ray through `pixel`, its parameter range and dot(dir, forward); `None`
    /// where it leaves no further than the camera plane.
    fn primary_ray(&self, pixel: Vec2) -> Option<(Ray, f32, f32, f32)> {
        let camera = &self.scene.camera;
        let dir = camera.ray_direction(pixel, self.scene.render.width, self.scene.render.height);
        // Near and far planes clip view depth t * cos, as the GPU's clip planes do.
        let cos = dir.dot(self.forward);
        (cos > 0.0).then(|| {
            let t_min = camera.near / cos;
            let t_max = camera.far.map_or(f32::INFINITY, |f| f / cos);
            let footprint = self
                .world
                .textured
                .then(|| Footprint::of_pixel(self, pixel));
            let ray = Ray::new(camera.position, dir).with_footprint(footprint);
            (ray, t_min, t_max, cos)
        })
    }

    /// Shades the hit `hit` of `ray` as seen from `eye` into `s` (its key's first
    /// [`mask::stride`] words; the rest are cleared); `cos_forward` turns the hit's ray
    /// parameter into view depth. A transparent `hit` takes its volume and planar lights'
    /// visibility at `counts_at` where given (shadows on glass: `transparency.rs`).
    pub(super) fn shade(
        &self,
        ray: &Ray,
        hit: &Hit,
        counts_at: Option<&Hit>,
        eye: Vec3,
        cos_forward: f32,
        s: &mut Scratch,
    ) -> Surface {
        let scene = self.scene;
        let tri = &self.world.bvh.tris[hit.index];
        let object = &scene.objects[tri.object as usize];
        let world = &self.world.objects[tri.object as usize];
        let b = hit.bary;
        let material = scene.material_of(object);
        // A kd texture scales kd at the hit; every model then evaluates with that kd.
        let textured;
        let material = match &material.kd_texture {
            Some(t) => {
                textured = Material {
                    kd: material.kd * self.texel(t, ray, tri, b),
                    ..material.clone()
                };
                &textured
            }
            None => material,
        };
        let transparent = material.is_transparent();
        let model = scene.shading_of(object);
        let position = tri.v[0] * b[0] + tri.v[1] * b[1] + tri.v[2] * b[2];
        // One-sided back faces were culled; a back face here is two-sided: face the viewer.
        let back_face = tri.ng.dot(ray.dir) > 0.0;
        let side = if back_face { -1.0 } else { 1.0 };
        let vertex_normals = self.vertex_normals(tri, side);
        let interpolated = interpolate(&vertex_normals, b, tri.ng * side);
        // The point and normal the lighting is evaluated with (Gouraud's only for the mask).
        let (p, n) = match model {
            Shading::Flat => {
                let plane = world.flat[tri.triangle as usize];
                (plane.centroid, plane.normal * side)
            }
            Shading::Gouraud | Shading::Phong => (position, interpolated),
        };
        let v = (eye - p).normalize_or_zero();

        let mut color = lighting::ambient_and_emissive(scene.ambient, material);
        // The environment (docs/interface.md section 7), unshadowed, where the model places
        // the other lights: per vertex for Gouraud, at the centroid for flat.
        if let Some(env) = &self.environment {
            color += match model {
                Shading::Gouraud => (0..3)
                    .map(|k| {
                        let vk = (eye - tri.v[k]).normalize_or_zero();
                        b[k] * env.term(material, vertex_normals[k], vk)
                    })
                    .sum(),
                Shading::Flat | Shading::Phong => env.term(material, n, v),
            };
        }
        mask::begin(
            &mut s.key,
            Some(tri.object),
            (model == Shading::Flat).then(|| object.mesh.polygon(tri.triangle as usize)),
        );
        s.fragile = false;
        s.penumbra = false;
        let darken = scene.render.planar_style == PlanarStyle::Darken;
        // D1 `darken`: how many planar lights shadow this receiver point; the lit value is
        // multiplied by planar_darken once per such light (docs/interface.md).
        let mut darkened = 0;
        for (i, light) in scene.lights.iter().enumerate() {
            // D1 shadows only receivers: on any other surface a planar light is unshadowed,
            // as the ash backend draws it (docs/interface.md, `receives_planar_shadows`).
            let planar = light.shadow == ShadowTechnique::Planar;
            let stencil = planar || light.shadow == ShadowTechnique::Volume;
            let unshadowed = light.shadow == ShadowTechnique::None
                || (planar && !object.receives_planar_shadows);
            // Shadows on glass: a transparent surface's stencil counts are taken where its
            // order says (`counts_at`), the shadow ray leaving from there.
            let (from, from_ng) = match counts_at {
                Some(c) if transparent && stencil => self.hit_point(c),
                _ => (position, tri.ng),
            };
            // 0 or 1, or for a pcss light of size the fraction of its disc the point sees
            // (visibility.rs); its penumbra is masked, where the GPU approximates it.
            // The facing-away rule decides before any ray (visibility.rs).
            let plane = tri.ng * side;
            let (visibility, penumbra) = if unshadowed {
                (1.0, false)
            } else if self_shadowed(light, position, plane, object.casts_shadows) {
                (0.0, false)
            } else {
                self.light_visibility(from, from_ng, light)
            };
            let visible = visibility > 0.0;
            // In the darken style a planar shadow keeps the light and darkens the whole
            // pixel instead (below); `visible` stays the shadow test, for the mask key.
            let darkens = darken && planar && !visible;
            darkened += darkens as i32;
            if visible || darkens {
                let weight = if darkens { 1.0 } else { visibility };
                color += weight
                    * match model {
                        Shading::Gouraud => (0..3)
                            .map(|k| {
                                let vk = (eye - tri.v[k]).normalize_or_zero();
                                b[k] * lighting::unshadowed(
                                    light,
                                    material,
                                    tri.v[k],
                                    vertex_normals[k],
                                    vk,
                                )
                            })
                            .sum(),
                        Shading::Flat | Shading::Phong => {
                            lighting::unshadowed(light, material, p, n, v)
                        }
                    };
            }
            s.visibility[i] = visibility;
            s.n_dot_l[i] = lighting::incidence(light, p).map_or(0.0, |inc| n.dot(inc.l));
            // Fully visible: a penumbra's rim is an edge of the key too.
            let bits = light_bits(light, p, n) | if visibility == 1.0 { mask::VISIBLE } else { 0 };
            mask::set_light(&mut s.key, i, bits);
            s.fragile |= penumbra;
            s.penumbra |= penumbra;
            s.fragile |=
                !unshadowed && object.casts_shadows && self_shadow_fragile(light, position, plane);
            s.fragile |= match model {
                Shading::Flat => fragile(light, material, p, n, v),
                Shading::Gouraud => (0..3).any(|k| {
                    let vk = (eye - tri.v[k]).normalize_or_zero();
                    fragile(light, material, tri.v[k], vertex_normals[k], vk)
                }),
                Shading::Phong => false,
            };
        }
        s.color = color * scene.render.planar_darken.powi(darkened);
        Surface {
            object: tri.object as usize,
            triangle: tri.triangle as usize,
            position,
            normal: n,
            geometric_normal: tri.ng,
            barycentrics: b,
            distance: hit.t * ray.dir.length(),
            view_depth: hit.t * cos_forward,
            back_face,
        }
    }

    /// The world position of `hit` and its triangle's front face normal.
    pub(super) fn hit_point(&self, hit: &Hit) -> (Vec3, Vec3) {
        let tri = &self.world.bvh.tris[hit.index];
        let b = hit.bary;
        (tri.v[0] * b[0] + tri.v[1] * b[1] + tri.v[2] * b[2], tri.ng)
    }

    /// What a ray along `dir` that leaves the scene shows: the background colour, or with
    /// `background = "environment"` the environment seen that way (sun disc included).
    pub(super) fn background(&self, dir: Vec3) -> Vec3 {
        match &self.scene.environment {
            Some(env) if self.scene.render.background_environment => {
                env.seen(dir.normalize_or_zero())
            }
            _ => self.scene.render.background,
        }
    }

    /// The unit vertex normals of `tri` on its side `side` (1 front, -1 back); the face
    /// normal where the mesh has none.
    fn vertex_normals(&self, tri: &Tri, side: f32) -> [Vec3; 3] {
        let object = &self.scene.objects[tri.object as usize];
        let world = &self.world.objects[tri.object as usize];
        object
            .mesh
            .triangle(tri.triangle as usize)
            .map(|i| world.normals[i as usize].normalize_or(tri.ng) * side)
    }

    /// The normal `shade` evaluates the lighting with at barycentrics `b` of `tri`, on its
    /// side `side` (1 front, -1 back): the polygon's Newell normal for flat (S1), the
    /// interpolated vertex normals renormalised otherwise (S2, S3).
    pub(super) fn shading_normal(&self, tri: &Tri, b: [f32; 3], side: f32) -> Vec3 {
        let object = &self.scene.objects[tri.object as usize];
        match self.scene.shading_of(object) {
            Shading::Flat => {
                self.world.objects[tri.object as usize].flat[tri.triangle as usize].normal * side
            }
            Shading::Gouraud | Shading::Phong => {
                interpolate(&self.vertex_normals(tri, side), b, tri.ng * side)
            }
        }
    }
}

/// The vertex normals `vertex` weighted by `b`, renormalised; `fallback` where they cancel.
fn interpolate(vertex: &[Vec3; 3], b: [f32; 3], fallback: Vec3) -> Vec3 {
    (vertex[0] * b[0] + vertex[1] * b[1] + vertex[2] * b[2]).normalize_or(fallback)
}

/// Whether `t` can be a ray's opaque hit: transparent triangles are composited over it.
pub(super) fn opaque(t: &Tri) -> bool {
    t.flags & TRANSPARENT == 0
}

/// Whether a ray along `dir` may hit `t`: one-sided back faces are culled, as the
/// rasteriser culls them.
pub(super) fn facing(t: &Tri, dir: Vec3) -> bool {
    t.flags & CULL_BACK == 0 || t.ng.dot(dir) < 0.0
}

/// Whether a flat or Gouraud evaluation of `light` at `p` (normal `n`, viewer `v`) could
/// land on the other side of a hard threshold on the GPU and visibly change the facet:
/// the cone edge (hard spots only), the range, or the sign of N.L lies within
/// [`REFERENCE_FRAGILE_TOLERANCE`], and what the light adds just on the lit side of that threshold
/// exceeds [`REFERENCE_FRAGILE_JUMP`].
pub(super) fn fragile(light: &Light, material: &Material, p: Vec3, n: Vec3, v: Vec3) -> bool {
    let near = |a: f32, b: f32| (a - b).abs() <= REFERENCE_FRAGILE_TOLERANCE * b.abs().max(1.0);
    let (l, distance) = match light.kind {
        LightKind::Directional { direction } => (-direction, f32::INFINITY),
        LightKind::Point { position } | LightKind::Spot { position, .. } => {
            ((position - p).normalize_or_zero(), (position - p).length())
        }
    };
    let n_dot_l = n.dot(l);
    let near_facing = near(n_dot_l, 0.0);
    let (near_range, in_range) = match light.range {
        Some(r) => (near(distance, r), distance <= r),
        None => (false, true),
    };
    let (near_cone, spot) = match light.kind {
        LightKind::Spot {
            direction,
            cutoff_deg,
            inner_deg,
            ..
        } => {
            let (cos, cos_cutoff) = (direction.dot(-l), cutoff_deg.to_radians().cos());
            let near_cone = near(cos, cos_cutoff);
            // Just inside the cut-off: 1 for a hard edge, about 0 for a smoothstep one.
            let cos = if near_cone {
                cos_cutoff + REFERENCE_LIT_SIDE
            } else {
                cos
            };
            (near_cone, spot_factor(cos, cutoff_deg, inner_deg))
        }
        _ => (false, 1.0),
    };
    if !(near_facing || near_range || near_cone) || !(in_range || near_range) {
        return false;
    }
    // The same equations, evaluated on the lit side of every threshold that is close.
    let n_lit = if near_facing {
        (n + l * (REFERENCE_LIT_SIDE - n_dot_l)).normalize()
    } else {
        n
    };
    let f_att = if distance.is_finite() {
        attenuation(light.attenuation, distance)
    } else {
        1.0
    };
    let lit_side =
        light.intensity * f_att * spot * lighting::reflectance_term(material, n_lit, l, v);
    lit_side.max_element() > REFERENCE_FRAGILE_JUMP
}

/// The mask bits of a light at the shading point `p` with normal `n` (all but visibility).
fn light_bits(light: &Light, p: Vec3, n: Vec3) -> u32 {
    let (l, distance, in_cone) = match light.kind {
        LightKind::Directional { direction } => (-direction, f32::INFINITY, true),
        LightKind::Point { position } => (
            (position - p).normalize_or_zero(),
            (position - p).length(),
            true,
        ),
        LightKind::Spot {
            position,
            direction,
            cutoff_deg,
            inner_deg,
        } => {
            let l = (position - p).normalize_or_zero();
            (
                l,
                (position - p).length(),
                spot_factor(direction.dot(-l), cutoff_deg, inner_deg) > 0.0,
            )
        }
    };
    let in_range = light.range.is_none_or(|r| distance <= r);
    let mut bits = 0;
    if in_cone {
        bits |= mask::IN_CONE;
    }
    if in_range {
        bits |= mask::IN_RANGE;
    }
    if n.dot(l) > 0.0 {
        bits |= mask::FACING;
    }
    bits
}
