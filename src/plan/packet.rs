//! The frame packet: everything one frame draws, as plain data in GPU layout. Built from a
//! `Scene` each frame (the lights and the camera may move), read by the planner and by any
//! backend; no backend type appears here. The only backend fact it takes is the clip-space
//! convention, as a matrix applied to every view.

use super::draw::{Draw, DrawClass, DrawGroup, FrontFace, SortKey, View, CAMERA_VIEW};
use super::gpu_layout::{GpuDraw, GpuFrame, GpuLight, GpuObject, GpuShadowLayer, GpuView};
use super::mirror::{self, MirrorDraws};
use super::peel::PeelCounts;
use super::planar::{self, PlanarLightDraws};
use super::request::Request;
use super::scene_data::{SceneData, VolumeGeometry};
use super::transparency::{self, SortedTriangles, TransparentDraw};
use super::volumes::{self, VolumeLightDraws};
use crate::codes::{DebugView, Encoding, Tonemap};
use crate::config::SHADOW_MAP_SPOT_MAX_CUTOFF_DEG;
use crate::geometry::cascades;
use crate::geometry::light_space::{self, ShadowView};
use crate::scene::{LightKind, PlanarStyle, Scene, ShadowTechnique, TransparencyOrder};
use glam::{Mat4, Vec3, Vec4};

/// A shadow-map layer to render.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ShadowLayerJob {
    pub scene_light: usize,
    pub size: u32,
    /// Index into `FramePacket::views`.
    pub view: u32,
}

/// The atlas every shadow-map layer lives in: `layers` square layers of `size` texels.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct AtlasDesc {
    pub size: u32,
    pub layers: u32,
}

/// The output image and what it is encoded with.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Output {
    pub debug: Option<DebugView>,
    pub width: u32,
    pub height: u32,
    pub samples: u32,
    /// Diagnostic images are plain values: clamp and linear.
    pub tonemap: Tonemap,
    pub encoding: Encoding,
    /// The background's linear value (black under a debug view).
    pub background: Vec3,
    /// An `[environment]` lights the surfaces (not under a debug view but the environment's).
    pub environment: bool,
    /// `background = "environment"`: the environment is drawn where no surface is (not
    /// under a debug view, whose background is black).
    pub background_environment: bool,
}

#[derive(Default)]
pub struct FramePacket {
    pub output: Option<Output>,
    pub frame: Option<GpuFrame>,
    pub views: Vec<View>,
    /// The lights in GPU order: those that need no stencil first, so one step loops over
    /// `0..plain_lights`; each stencilled light follows.
    pub lights: Vec<GpuLight>,
    /// GPU index of each scene light.
    pub gpu_light: Vec<u32>,
    pub plain_lights: u32,
    pub objects: Vec<GpuObject>,
    /// Per object, in object order: what a draw of it binds (the object and its material).
    pub draw_records: Vec<GpuDraw>,
    /// The opaque draws (every draw under a debug view, which shows transparent surfaces
    /// as opaque ones), in `SortKey` order.
    pub draws: Vec<Draw>,
    /// Every object's draw, opaque or not, in object order: what shadow maps and planar
    /// shadows draw their casters from (keeping those that cast shadows).
    pub casters: Vec<Draw>,
    /// T4: the camera view's transparent draws, far to near (a mirror's are its own).
    pub transparent: Vec<TransparentDraw>,
    /// The triangles of every `sort = "triangles"` transparent draw of every view.
    pub sorted: SortedTriangles,
    /// `transparency_order = "exact"`: how many layers are peeled per pixel before the rest
    /// is composited in sorted order (0: `sorted`, or nothing transparent).
    pub peel_layers: u32,
    /// T4 `exact`, per scene view: what its layer-count step measured, once the frame has
    /// read it back ([`Self::set_peel_counts`]); until then the plan peels to the cap.
    pub peel_counts: Vec<(u32, PeelCounts)>,
    /// The distinct groups of the opaque draws, in draw order.
    pub draw_groups: Vec<DrawGroup>,
    pub shadow_layers: Vec<GpuShadowLayer>,
    pub layer_jobs: Vec<ShadowLayerJob>,
    pub atlas: Option<AtlasDesc>,
    pub volume_lights: Vec<VolumeLightDraws>,
    /// D1: each planar light's receivers, with their flattened views in `views`.
    pub planar_lights: Vec<PlanarLightDraws>,
    /// L1: the mirrors the camera sees reflect (none under a debug view, which shows the
    /// surfaces the camera's rays hit).
    pub mirrors: Vec<MirrorDraws>,
    /// D1 `planar_style = "darken"` outside the debug views (which show the shadow test
    /// itself, as in `mask`): `planar_darken`, the factor a shadowed receiver pixel is
    /// multiplied by per planar light.
    pub planar_darken: Option<f32>,
    /// D1's `planar_clip` and `planar_lift` (docs/interface.md): off, the lecture's two
    /// failures are drawn on purpose.
    pub planar_clip: bool,
    pub planar_lift: bool,
    pub volume_indices: Vec<u32>,
    volume_scratch: Vec<u32>,
}

/// Whether a light's shadows are resolved by the stencil, in steps of its own.
pub fn needs_stencil(t: ShadowTechnique) -> bool {
    matches!(t, ShadowTechnique::Volume | ShadowTechnique::Planar)
}

pub fn uses_map(t: ShadowTechnique) -> bool {
    matches!(
        t,
        ShadowTechnique::Map | ShadowTechnique::Pcf | ShadowTechnique::Pcss
    )
}

impl FramePacket {
    /// Fills the packet for one frame of `scene`, reusing last frame's allocations.
    /// `clip` is the backend's clip-space correction, applied to every view and layer.
    /// `volumes` must be given when a light uses shadow volumes.
    pub fn build(
        &mut self,
        scene: &Scene,
        data: &SceneData,
        volumes: Option<&VolumeGeometry>,
        options: &Request,
        clip: Mat4,
    ) {
        let debug = options.debug.is_some();
        let (tonemap, encoding) = if debug {
            (Tonemap::Clamp, Encoding::Linear)
        } else {
            (scene.render.tonemap, scene.render.encoding)
        };
        self.output = Some(Output {
            debug: options.debug,
            width: scene.render.width,
            height: scene.render.height,
            samples: scene.render.msaa,
            tonemap,
            encoding,
            background: if debug {
                Vec3::ZERO
            } else {
                scene.render.background
            },
            environment: scene.environment.is_some()
                && matches!(options.debug, None | Some(DebugView::Environment)),
            background_environment: scene.environment.is_some()
                && scene.render.background_environment
                && !debug,
        });
        self.views.clear();
        self.views.push(View {
            view_proj: scene.camera.view_projection(scene.aspect()),
            eye: scene.camera.position,
            front_face: FrontFace::CounterClockwise,
            clip_plane: View::NO_CLIP,
            clip_plane_2: View::NO_CLIP,
            in_mirror: false,
        });
        self.pack_shadow_layers(scene, clip);
        self.pack_lights(scene);
        self.pack_objects(scene, data);
        let camera = self.views[CAMERA_VIEW as usize];
        self.mirrors = match debug {
            false => mirror::extract(scene, &camera, &self.draws, &mut self.views),
            true => vec![],
        };
        self.sort_transparent(scene);
        let scene_views: Vec<View> = self.scene_views().map(|v| self.views[v as usize]).collect();
        self.planar_lights = planar::extract(scene, &scene_views, &mut self.views);
        self.planar_darken = (scene.render.planar_style == PlanarStyle::Darken && !debug)
            .then_some(scene.render.planar_darken);
        self.planar_clip = scene.render.planar_clip;
        self.planar_lift = scene.render.planar_lift;
        self.frame = Some(GpuFrame {
            // A debug view shows its values as they are, unexposed.
            ambient: scene.ambient.extend(if debug {
                1.0
            } else {
                scene.render.exposure_scale()
            }),
            info: [
                scene.lights.len() as u32,
                self.planar_darken.unwrap_or(-1.0).to_bits(),
                0,
                0,
            ],
        });
        match volumes {
            Some(geometry) => volumes::extract(
                scene,
                options.infinite_extrusion,
                data,
                geometry,
                &self.mirrors,
                &mut self.volume_lights,
                &mut self.volume_indices,
                &mut self.volume_scratch,
            ),
            None => {
                self.volume_lights.clear();
                self.volume_indices.clear();
            }
        }
    }

    /// Whether drawing the scene again for each stencilled light would cost more than
    /// writing a G-buffer once and reading it per light: by the triangles drawn per pixel
    /// of the output (config.rs `DEFERRED_MIN_TRIANGLES_PER_PIXEL`).
    pub fn rasterising_costs_more_than_a_gbuffer(&self) -> bool {
        // The G-buffer holds no texture coordinates: a textured frame is drawn forward.
        if self.draw_groups.iter().any(|g| g.textured) {
            return false;
        }
        let o = self.output();
        let triangles: u64 = self.draws.iter().map(|d| d.index_count as u64 / 3).sum();
        triangles as f64
            >= crate::config::DEFERRED_MIN_TRIANGLES_PER_PIXEL * (o.width as f64 * o.height as f64)
    }

    /// The views the scene is seen from (the camera's, then each mirror's reflected one),
    /// as indices into `views`.
    pub fn scene_views(&self) -> impl Iterator<Item = u32> + '_ {
        std::iter::once(CAMERA_VIEW).chain(self.mirrors.iter().map(|m| m.view))
    }

    /// The position of scene view `view` in [`Self::scene_views`].
    pub fn scene_view_ordinal(&self, view: u32) -> usize {
        self.scene_views()
            .position(|v| v == view)
            .expect("a scene view")
    }

    /// T4: the transparent draws of every scene view, far to near in each, and how many
    /// layers `exact` peels. Under a debug view there are none (they are in `draws`).
    fn sort_transparent(&mut self, scene: &Scene) {
        self.sorted.clear();
        let camera = self.views[CAMERA_VIEW as usize];
        let debug = self.output().debug.is_some();
        self.transparent = match debug {
            false => transparency::sort(scene, &camera, &self.casters, &mut self.sorted),
            true => vec![],
        };
        for m in &mut self.mirrors {
            let view = self.views[m.view as usize];
            m.transparent = transparency::sort(scene, &view, &self.casters, &mut self.sorted);
        }
        self.peel_layers = match scene.render.transparency_order {
            TransparencyOrder::Exact if !debug => scene.peel_layers(),
            _ => 0,
        };
        self.peel_counts.clear();
    }

    /// What `view`'s layer-count step measured, once it has been read back.
    pub fn peel_counts(&self, view: u32) -> Option<&PeelCounts> {
        self.peel_counts
            .iter()
            .find(|(v, _)| *v == view)
            .map(|(_, c)| c)
    }

    /// T4: how many layers `view` peels (the cap until its counts are read; 0 when
    /// `sorted`) and whether anything is left nearer than the last of them to composite in
    /// sorted order (all of it when `sorted`).
    pub fn peeling(&self, view: u32) -> (u32, bool) {
        match self.peel_counts(view) {
            Some(m) => (m.layers.len() as u32, m.nearer.is_some()),
            None => (self.peel_layers, true),
        }
    }

    /// Records what `view`'s layer-count step measured: the frame's plan, made again,
    /// peels as many layers as it found ([`crate::plan::FramePlan::new`]).
    pub fn set_peel_counts(&mut self, view: u32, counts: PeelCounts) {
        self.peel_counts.retain(|(v, _)| *v != view);
        self.peel_counts.push((view, counts));
    }

    /// Whether any scene view composites transparent surfaces.
    pub fn has_transparency(&self) -> bool {
        !self.transparent.is_empty()
    }

    /// The transparent draws of scene view `view`, far to near.
    pub fn transparent_of(&self, view: u32) -> &[TransparentDraw] {
        match self.mirrors.iter().find(|m| m.view == view) {
            Some(m) => &m.transparent,
            None => &self.transparent,
        }
    }

    /// What scene view `view` draws: every draw, or a mirror's without the mirror.
    pub fn draws_of(&self, view: u32) -> &[Draw] {
        match self.mirrors.iter().find(|m| m.view == view) {
            Some(m) => &m.draws,
            None => &self.draws,
        }
    }

    /// The packed views with the backend's clip correction.
    pub fn gpu_views(&self, clip: Mat4) -> impl Iterator<Item = GpuView> + '_ {
        self.views.iter().map(move |v| v.gpu(clip))
    }

    pub fn output(&self) -> Output {
        self.output.expect("a built packet")
    }

    /// The `FrameBlock` of a built packet.
    pub fn gpu_frame(&self) -> GpuFrame {
        self.frame.expect("a built packet")
    }

    /// D2: one layer per spot or directional map, six per point light (or wide spot), in one
    /// atlas as large as the largest map; each layer is also a view the casters are drawn from.
    fn pack_shadow_layers(&mut self, scene: &Scene, clip: Mat4) {
        self.shadow_layers.clear();
        self.layer_jobs.clear();
        let mapped = || {
            scene
                .lights
                .iter()
                .enumerate()
                .filter(|(_, l)| uses_map(l.shadow))
        };
        let Some(atlas_size) = mapped().map(|(_, l)| l.shadow_map_size).max() else {
            self.atlas = None;
            return;
        };
        let bounds = scene.bounds();
        let c = &scene.camera;
        let eye = cascades::Eye {
            position: c.position,
            forward: (c.target - c.position).normalize(),
            near: c.near,
            fov_y_deg: c.fov_y_deg,
        };
        for (i, l) in mapped() {
            let size = l.shadow_map_size;
            let layer_views: Vec<ShadowView> = match l.kind {
                LightKind::Directional { direction } if l.cascades.count > 1 => {
                    cascades::cascades(direction, &eye, scene.aspect(), &bounds, size, l.cascades)
                }
                LightKind::Directional { direction } => {
                    vec![light_space::directional(direction, &bounds, size)]
                }
                LightKind::Spot {
                    position,
                    direction,
                    cutoff_deg,
                    ..
                } if cutoff_deg <= SHADOW_MAP_SPOT_MAX_CUTOFF_DEG => {
                    vec![light_space::spot(
                        position, direction, cutoff_deg, &bounds, size,
                    )]
                }
                LightKind::Spot { position, .. } | LightKind::Point { position } => {
                    light_space::cube(position, &bounds, size).to_vec()
                }
            };
            for v in layer_views {
                self.shadow_layers.push(GpuShadowLayer {
                    view_proj: clip * v.view_proj,
                    params: Vec4::new(
                        size as f32 / atlas_size as f32,
                        size as f32,
                        v.texel_scale,
                        v.perspective as u32 as f32,
                    ),
                });
                self.layer_jobs.push(ShadowLayerJob {
                    scene_light: i,
                    size,
                    view: self.views.len() as u32,
                });
                self.views.push(View {
                    view_proj: v.view_proj,
                    eye: l.position().unwrap_or(Vec3::ZERO),
                    front_face: FrontFace::CounterClockwise,
                    clip_plane: View::NO_CLIP,
                    clip_plane_2: View::NO_CLIP,
                    in_mirror: false,
                });
            }
        }
        self.atlas = Some(AtlasDesc {
            size: atlas_size,
            layers: self.layer_jobs.len() as u32,
        });
    }

    fn pack_lights(&mut self, scene: &Scene) {
        let order = (0..scene.lights.len())
            .filter(|&i| !needs_stencil(scene.lights[i].shadow))
            .chain((0..scene.lights.len()).filter(|&i| needs_stencil(scene.lights[i].shadow)));
        self.lights.clear();
        self.gpu_light.clear();
        self.gpu_light.resize(scene.lights.len(), 0);
        self.plain_lights = 0;
        for i in order {
            let l = &scene.lights[i];
            let first = self.layer_jobs.iter().position(|j| j.scene_light == i);
            let layers = self
                .layer_jobs
                .iter()
                .filter(|j| j.scene_light == i)
                .count();
            self.gpu_light[i] = self.lights.len() as u32;
            // A stencilled light's first layer is its glass-lit mask's (`Stencilled::
            // glass_layer`): the plain lights come first.
            let first = match needs_stencil(l.shadow) {
                true => self.lights.len() as u32 - self.plain_lights,
                false => first.unwrap_or(0) as u32,
            };
            self.lights.push(GpuLight::new(l, first, layers as u32));
            self.plain_lights += !needs_stencil(l.shadow) as u32;
        }
    }

    fn pack_objects(&mut self, scene: &Scene, data: &SceneData) {
        self.objects.clear();
        self.draw_records.clear();
        self.draws.clear();
        self.casters.clear();
        let debug = self.output().debug.is_some();
        let view = scene.camera.view();
        for (i, (o, p)) in scene.objects.iter().zip(&data.placements).enumerate() {
            let object = GpuObject::new(scene, i, p.first_index, p.base_vertex);
            self.objects.push(object);
            self.draw_records.push(GpuDraw {
                object,
                material: data.materials[o.material].material,
            });
            let material = scene.material_of(o);
            let group = DrawGroup {
                brdf: material.brdf,
                shading: scene.shading_of(o),
                two_sided: material.two_sided,
                textured: material.kd_texture.is_some(),
                masked: material.alpha_cutoff.is_some(),
            };
            // The view depth of the object's centre: enough to order whole objects.
            let centre = o.mesh.bounds().transformed(&o.model).center();
            let depth = -view.transform_point3(centre).z;
            let draw = Draw {
                key: SortKey::new(DrawClass::Opaque, group, depth),
                object: i as u32,
                index_count: p.index_count,
                first_index: p.first_index,
                base_vertex: p.base_vertex as i32,
                mirrored: o.model.determinant() < 0.0,
                casts_shadows: o.casts_shadows,
                group,
                texture: data.texture_of(material),
            };
            self.casters.push(draw);
            if debug || !material.is_transparent() {
                self.draws.push(draw);
            }
        }
        self.draws.sort_by_key(|d| d.key);
        self.draw_groups.clear();
        for d in &self.draws {
            if self.draw_groups.last() != Some(&d.group) {
                self.draw_groups.push(d.group);
            }
        }
    }
}
