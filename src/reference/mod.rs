//! The CPU reference backend: a ray caster that evaluates the same lighting code as the
//! GPU (`crate::lighting`, which the GLSL mirrors line for line) with real ray casts for
//! visibility. GPU tests compare their pixels against a [`Frame`] outside its
//! [`Frame::discontinuity`] mask; `--backend reference` encodes one to a PNG.
//!
//! ```no_run
//! # fn f(scene: &senka::scene::Scene) {
//! let frame = senka::reference::render(scene);
//! let rgb = frame.encode(scene.render.tonemap, scene.render.encoding);
//! # }
//! ```
//!
//! - Primary rays leave `camera.position` through pixel centres (`Camera::ray_direction`)
//!   and keep the nearest opaque hit whose view depth t * dot(dir, forward) lies in
//!   [near, far]. Back faces (by winding; a mirroring model flips it) of one-sided
//!   materials are culled, as the rasteriser culls them.
//! - A primary ray that hits a planar mirror (a `mirror` material on a plane, L1) adds
//!   ks times the colour of its reflected ray, shaded from the reflected eye, one bounce;
//!   the pixel's mask key gets the reflected ray's key too: see `mirror.rs`.
//! - With `render.msaa == 4` a pixel's colour is the average of four fully shaded rays
//!   at `spec::MSAA4_POSITIONS`, each compositing its own transparent surfaces; hits,
//!   visibility, normals and n_dot_l come from the pixel-centre ray. Any other value
//!   renders one ray per pixel.
//! - Shading, shadows and the shadow-ray epsilon: see `shade.rs`; the epsilon is
//!   `config::REFERENCE_RAY_EPSILON` times the diagonal of the scene's bounding box.
//! - The BVH (binned SAH) and the watertight triangle test: see `bvh.rs`.
//! - The discontinuity mask: see `mask.rs`.
//! - Rows are shared out to `std::thread::available_parallelism` threads.
//! - Transparent surfaces (transmission k_t > 0) are never a ray's hit: every one the ray
//!   meets in front of its opaque hit (or up to the far plane on a miss), along primary and
//!   mirror-reflected rays alike, is composited over that hit's colour far to near (T2-T4),
//!   lit unshadowed by `volume` and `planar` lights; they change `color` alone, while
//!   `hits`, `light_visibility` and `n_dot_l` stay the opaque hit's; their mask keys go into
//!   the pixel's: see `transparency.rs`. Refraction is ignored unless `render.refraction`:
//!   then a ray bends at each transparent surface by Snell's law (T1) and what lies behind
//!   it is what the bent ray sees, while the pixel's hit stays the straight ray's opaque
//!   hit: see `refraction.rs`.

mod bvh;
pub mod debug_environment;
pub mod environment;
pub mod mask;
mod mirror;
mod refraction;
mod shade;
#[cfg(test)]
mod tests;
mod texture;
mod transparency;
mod visibility;
mod world;

use crate::config::REFERENCE_RAY_EPSILON;
use crate::lighting::encode::encode_pixel;
use crate::scene::{Encoding, Scene, Tonemap, TransparencyOrder};
use crate::spec::MSAA4_POSITIONS;
use glam::{Vec2, Vec3};
use mirror::Mirror;
use shade::{Scratch, Surface};
use world::World;

/// Renders the whole frame of `scene` at `render.width` x `render.height`.
pub fn render(scene: &Scene) -> Frame {
    Reference::new(scene).render()
}

/// A scene prepared for ray casting: world-space triangles and their BVH. Build once to
/// render or to probe single rays ([`Reference::sample`]).
pub struct Reference<'a> {
    scene: &'a Scene,
    world: World,
    /// Shadow-ray origin offset (world units).
    epsilon: f32,
    /// Unit view axis of the camera.
    forward: Vec3,
    /// Per object, the mirror it is drawn as; empty when the scene has none.
    mirrors: Vec<Option<Mirror>>,
    /// The scene's environment, ready to be integrated (`environment.rs`).
    environment: Option<environment::Integrator<'a>>,
    /// T4 `exact`: how many layers the GPU peels (`FramePacket::peel_layers`); `None`:
    /// `sorted`.
    peel_layers: Option<u32>,
}

/// What the primary ray through one point of the image sees.
#[derive(Clone, Debug, PartialEq)]
pub struct Sample {
    /// Linear intensity (the background for a miss), with ks times the reflection on a
    /// mirror, under the transparent surfaces in front.
    pub color: Vec3,
    /// The opaque surface the ray hit.
    pub hit: Option<PixelHit>,
    /// Visibility per light, in scene order: 1 lit, 0 shadowed (a pcss light of size: the
    /// unoccluded fraction of its disc), 1 for a miss.
    pub visibility: Vec<f32>,
}

/// The surface a primary ray hit.
#[derive(Clone, Debug, PartialEq)]
pub struct PixelHit {
    /// Index into `Scene::objects`.
    pub object: usize,
    /// Triangle index within that object's mesh.
    pub triangle: usize,
    /// World-space hit point.
    pub position: Vec3,
    /// The shading normal, unit: interpolated (Phong, Gouraud) or the polygon's Newell normal (flat),
    /// flipped toward the viewer on two-sided back faces.
    pub normal: Vec3,
    /// Unit face normal of the front side by winding, never flipped.
    pub geometric_normal: Vec3,
    /// Weights of the triangle's three vertices at the hit.
    pub barycentrics: [f32; 3],
    /// Distance from the camera along the ray.
    pub distance: f32,
    /// Depth along the camera's view axis (what the depth buffer orders by).
    pub view_depth: f32,
    /// The ray met the back side (only two-sided materials show it).
    pub back_face: bool,
    /// Per light, N.L at the shading point (the polygon's centroid and normal for flat,
    /// the hit point with the interpolated normal otherwise), signed; 0 where the light
    /// does not reach that point (outside the cone or the range).
    pub n_dot_l: Vec<f32>,
}

/// A rendered frame: every per-pixel vector is row-major from the top-left.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    pub width: u32,
    pub height: u32,
    /// Linear intensity, MSAA-averaged, before tone mapping.
    pub color: Vec<Vec3>,
    /// Pixels where the GPU may legitimately differ (silhouettes, facets, cone, range
    /// and terminator edges, shadow edges, a pcss light's penumbra): compare only where
    /// this is false.
    pub discontinuity: Vec<bool>,
    /// The opaque surface the ray through each pixel centre hit.
    pub hits: Vec<Option<PixelHit>>,
    /// `light_visibility[light][pixel]`: visibility at the pixel centre's hit, 1 lit,
    /// 0 shadowed (between: the disc fraction of a pcss light of size, `visibility.rs`),
    /// 1 for misses and for lights without shadows. Evaluated wherever the
    /// ray hit, also where the light does not reach; look where `n_dot_l > 0`.
    pub light_visibility: Vec<Vec<f32>>,
}

impl<'a> Reference<'a> {
    pub fn new(scene: &'a Scene) -> Reference<'a> {
        let diagonal = scene.bounds().diagonal();
        let epsilon = if diagonal.is_finite() {
            REFERENCE_RAY_EPSILON * diagonal
        } else {
            0.0
        };
        let forward = (scene.camera.target - scene.camera.position).normalize_or_zero();
        Reference {
            scene,
            world: World::new(scene),
            epsilon,
            forward,
            mirrors: mirror::mirrors(scene),
            environment: scene.environment.as_ref().map(environment::Integrator::new),
            peel_layers: match scene.render.transparency_order {
                TransparencyOrder::Exact => Some(scene.peel_layers()),
                TransparencyOrder::Sorted => None,
            },
        }
    }

    /// Per-ray buffers for this scene's primary rays.
    fn scratch(&self) -> Scratch {
        let lights = self.scene.lights.len();
        Scratch::new(lights, !self.mirrors.is_empty(), self.world.transparent)
    }

    pub fn scene(&self) -> &Scene {
        self.scene
    }

    /// The shadow-ray origin offset in world units.
    pub fn epsilon(&self) -> f32 {
        self.epsilon
    }

    /// The fully shaded primary ray through `pixel` (pixel units, x right, y down from
    /// the top-left; the centre of pixel (x, y) is (x + 0.5, y + 0.5)).
    pub fn sample(&self, pixel: Vec2) -> Sample {
        let mut s = self.scratch();
        let hit = self.trace(pixel, &mut s).map(|h| pixel_hit(h, &s));
        Sample {
            color: s.color * self.scene.render.exposure_scale(),
            hit,
            visibility: s.visibility,
        }
    }

    pub fn render(&self) -> Frame {
        let (width, height) = (self.scene.render.width, self.scene.render.height);
        let lights = self.scene.lights.len();
        let stride = mask::pixel_stride(lights, !self.mirrors.is_empty(), self.world.transparent);
        let msaa4 = self.scene.render.msaa == 4;
        // Every linear value, the background's too, before tone mapping (`[render] exposure`).
        let exposure = self.scene.render.exposure_scale();
        let rows = crate::parallel::each(height, |y| {
            let mut row = Row::default();
            let (mut centre, mut sub) = (self.scratch(), self.scratch());
            for x in 0..width {
                let (fx, fy) = (x as f32, y as f32);
                let hit = self.trace(Vec2::new(fx + 0.5, fy + 0.5), &mut centre);
                let (mut color, mut disagree) = (centre.color, centre.fragile);
                let mut penumbra = centre.penumbra;
                if msaa4 {
                    color = Vec3::ZERO;
                    for [dx, dy] in MSAA4_POSITIONS {
                        self.trace(Vec2::new(fx + dx, fy + dy), &mut sub);
                        color += sub.color;
                        disagree |= sub.key != centre.key || sub.fragile;
                        penumbra |= sub.penumbra;
                    }
                    color *= 0.25;
                }
                row.color.push(color * exposure);
                row.hits.push(hit.map(|h| pixel_hit(h, &centre)));
                row.visibility.extend_from_slice(&centre.visibility);
                row.keys.extend_from_slice(&centre.key);
                row.disagree.push(disagree);
                row.penumbra.push(penumbra);
            }
            row
        });
        let pixels = width as usize * height as usize;
        let mut frame = Frame {
            width,
            height,
            color: Vec::with_capacity(pixels),
            discontinuity: vec![],
            hits: Vec::with_capacity(pixels),
            light_visibility: vec![Vec::with_capacity(pixels); lights],
        };
        let (mut keys, mut disagree, mut penumbra) = (
            Vec::with_capacity(pixels * stride),
            Vec::with_capacity(pixels),
            Vec::with_capacity(pixels),
        );
        for row in rows {
            frame.color.extend(row.color);
            frame.hits.extend(row.hits);
            if lights > 0 {
                for per_pixel in row.visibility.chunks_exact(lights) {
                    for (l, &v) in per_pixel.iter().enumerate() {
                        frame.light_visibility[l].push(v);
                    }
                }
            }
            keys.extend(row.keys);
            disagree.extend(row.disagree);
            penumbra.extend(row.penumbra);
        }
        frame.discontinuity = mask::discontinuity(width, height, &keys, stride, &disagree);
        mask::around(&mut frame.discontinuity, width, &penumbra);
        frame
    }
}

fn pixel_hit(h: Surface, s: &Scratch) -> PixelHit {
    PixelHit {
        object: h.object,
        triangle: h.triangle,
        position: h.position,
        normal: h.normal,
        geometric_normal: h.geometric_normal,
        barycentrics: h.barycentrics,
        distance: h.distance,
        view_depth: h.view_depth,
        back_face: h.back_face,
        n_dot_l: s.n_dot_l.clone(),
    }
}

/// One row's results, per pixel in order.
#[derive(Default)]
struct Row {
    color: Vec<Vec3>,
    hits: Vec<Option<PixelHit>>,
    /// Pixel-major, `lights` values per pixel.
    visibility: Vec<f32>,
    keys: Vec<u32>,
    disagree: Vec<bool>,
    penumbra: Vec<bool>,
}

impl Frame {
    /// Row-major index of pixel (x, y).
    pub fn index(&self, x: u32, y: u32) -> usize {
        y as usize * self.width as usize + x as usize
    }

    /// Visibility of `light` at pixel (x, y): 1 lit, 0 shadowed, between in a pcss light's
    /// penumbra (1 for a miss).
    pub fn visibility(&self, light: usize, x: u32, y: u32) -> f32 {
        self.light_visibility[light][self.index(x, y)]
    }

    /// The 8-bit RGB image: tone map, then encode (`lighting::encode::encode_pixel`).
    pub fn encode(&self, tonemap: Tonemap, encoding: Encoding) -> Vec<[u8; 3]> {
        self.color
            .iter()
            .map(|&c| encode_pixel(c, tonemap, encoding))
            .collect()
    }

    /// `--debug normals`: round(255 (n * 0.5 + 0.5)) of the shading normal; 0 for misses.
    pub fn debug_normals(&self) -> Vec<[u8; 3]> {
        let code = |v: f32| (255.0 * (v * 0.5 + 0.5)).round().clamp(0.0, 255.0) as u8;
        self.hits
            .iter()
            .map(|h| h.as_ref().map_or([0; 3], |h| h.normal.to_array().map(code)))
            .collect()
    }

    /// `--debug shadow-mask`: grey round(255 * visibility) of `light`: 255 visible, 0 shadowed.
    pub fn debug_shadow_mask(&self, light: usize) -> Vec<[u8; 3]> {
        // Background (no surface) is 0, as on the GPU, whose debug target is cleared to 0.
        self.light_visibility[light]
            .iter()
            .zip(&self.hits)
            .map(|(&v, hit)| match hit {
                Some(_) => [(255.0 * v.clamp(0.0, 1.0)).round() as u8; 3],
                None => [0; 3],
            })
            .collect()
    }
}
