//! The CPU half of D3: per caster mesh a static vertex buffer (welded positions at w = 1
//! and again at w = 0), per frame the index lists of every (volume light, caster) pair,
//! extracted on the CPU from mesh adjacency (`geometry::volume`) and written into one
//! host-visible index buffer.

use super::gpu_scene::GpuScene;
use crate::geometry::volume::{camera_may_be_in_volume, VolumeLight, VolumeMesh};
use crate::scene::{LightKind, Scene, ShadowTechnique, VolumeMethod};
use crate::vk::{raw, Buffer, BufferDesc, Context};
use crate::Result;
use std::time::Instant;

/// One caster's volume for one light.
#[derive(Clone, Copy, Debug)]
pub struct VolumeDraw {
    pub object: u32,
    pub first_index: u32,
    pub index_count: u32,
    pub base_vertex: i32,
    pub mirrored: bool,
}

/// Everything one volume light draws into the stencil, and what it cost.
#[derive(Clone, Debug)]
pub struct LightVolumes {
    pub scene_light: usize,
    pub draws: Vec<VolumeDraw>,
    /// Depth-pass counting is exact here (`auto` proved the camera outside every volume).
    pub depth_pass: bool,
    /// The light's screen bounds (x, y, width, height) when it has a `range`: its stencil
    /// clear, volumes and lighting pass are scissored to them.
    pub scissor: Option<[u32; 4]>,
    pub silhouette_edges: usize,
    pub volume_triangles: usize,
    pub baseline_triangles: usize,
    pub extract_ms: f64,
}

pub struct Volumes {
    /// Per unique mesh of the scene (GpuScene::meshes order), when some object of it casts.
    meshes: Vec<Option<(VolumeMesh, i32)>>,
    pub vertices: Buffer,
    pub indices: Buffer,
    scratch: Vec<u32>,
    /// For each object, its mesh's index in `meshes`.
    object_mesh: Vec<usize>,
    pub lights: Vec<LightVolumes>,
}

impl Volumes {
    /// Builds the per-mesh data once; `None` when no light uses volumes.
    pub fn new(ctx: &Context, scene: &Scene, gpu: &GpuScene) -> Result<Option<Volumes>> {
        let volume_lights = scene
            .lights
            .iter()
            .filter(|l| l.shadow == ShadowTechnique::Volume)
            .count();
        if volume_lights == 0 {
            return Ok(None);
        }
        let casting: Vec<bool> = (0..gpu.meshes.len())
            .map(|m| {
                scene
                    .objects
                    .iter()
                    .enumerate()
                    .any(|(i, o)| o.casts_shadows && gpu.object_mesh[i] == m)
            })
            .collect();
        let mut vertex_data: Vec<[f32; 4]> = vec![];
        let mut max_indices = 0;
        let mut meshes = vec![];
        for (m, mesh) in gpu.meshes.iter().enumerate() {
            if !casting[m] {
                meshes.push(None);
                continue;
            }
            let vm = VolumeMesh::new(mesh);
            let base = vertex_data.len() as i32;
            vertex_data.extend_from_slice(vm.vertices());
            let users = scene
                .objects
                .iter()
                .enumerate()
                .filter(|(i, o)| o.casts_shadows && gpu.object_mesh[*i] == m)
                .count();
            max_indices += vm.max_indices() * users * volume_lights;
            meshes.push(Some((vm, base)));
        }
        let vertices = Buffer::with_data(
            ctx,
            raw::BufferUsageFlags::VERTEX_BUFFER,
            &vertex_data,
            "shadow volume vertices",
        )?;
        let indices = Buffer::new(
            ctx,
            BufferDesc::host_to_gpu(4 * max_indices as u64, raw::BufferUsageFlags::INDEX_BUFFER),
            "shadow volume indices",
        )?;
        Ok(Some(Volumes {
            meshes,
            vertices,
            indices,
            scratch: vec![],
            object_mesh: gpu.object_mesh.clone(),
            lights: vec![],
        }))
    }

    /// Extracts every volume light's volumes for this frame into the index buffer. Last
    /// frame's per-light lists are reused, so a steady scene allocates nothing here.
    pub fn update(&mut self, scene: &Scene) {
        let mut kept = 0;
        let mut written = 0usize;
        let caster_bounds = scene.caster_bounds();
        let near_plane = near_plane_corners(scene);
        for (li, light) in scene
            .lights
            .iter()
            .enumerate()
            .filter(|(_, l)| l.shadow == ShadowTechnique::Volume)
        {
            let started = Instant::now();
            let mut draws = self
                .lights
                .get_mut(kept)
                .map(|l| std::mem::take(&mut l.draws))
                .unwrap_or_default();
            draws.clear();
            let mut lv = LightVolumes {
                scene_light: li,
                draws,
                depth_pass: false,
                scissor: light_screen_bounds(scene, light),
                silhouette_edges: 0,
                volume_triangles: 0,
                baseline_triangles: 0,
                extract_ms: 0.0,
            };
            let world_light = match light.kind {
                LightKind::Directional { direction } => VolumeLight::Directional(direction),
                LightKind::Point { position } | LightKind::Spot { position, .. } => {
                    VolumeLight::Point(position)
                }
            };
            lv.depth_pass = match scene.render.shadow_volume_method {
                VolumeMethod::ZPass => true,
                VolumeMethod::ZFail => false,
                VolumeMethod::Auto => {
                    !camera_may_be_in_volume(near_plane, world_light, caster_bounds)
                }
            };
            for (oi, o) in scene
                .objects
                .iter()
                .enumerate()
                .filter(|(_, o)| o.casts_shadows)
            {
                let Some((vm, base)) = &self.meshes[self.object_mesh[oi]] else {
                    continue;
                };
                // The light in the caster's object space: volumes are built there and placed
                // by the same model matrix as the caster itself.
                let inverse = o.model.inverse();
                let local = match world_light {
                    VolumeLight::Point(p) => VolumeLight::Point(inverse.transform_point3(p)),
                    VolumeLight::Directional(d) => {
                        VolumeLight::Directional(inverse.transform_vector3(d))
                    }
                };
                let stats = vm.extract(local, &mut self.scratch);
                lv.silhouette_edges += stats.silhouette_edges;
                lv.volume_triangles += stats.volume_triangles;
                lv.baseline_triangles += vm.baseline_triangles();
                self.indices.write(4 * written, &self.scratch);
                lv.draws.push(VolumeDraw {
                    object: oi as u32,
                    first_index: written as u32,
                    index_count: self.scratch.len() as u32,
                    base_vertex: *base,
                    mirrored: o.model.determinant() < 0.0,
                });
                written += self.scratch.len();
            }
            lv.extract_ms = started.elapsed().as_secs_f64() * 1e3;
            match self.lights.get_mut(kept) {
                Some(slot) => *slot = lv,
                None => self.lights.push(lv),
            }
            kept += 1;
        }
        self.lights.truncate(kept);
    }
}

/// Pixels a light with a `range` can reach: the screen rectangle of its sphere's bounding
/// box in view space, or `None` (the whole screen) when that box reaches behind the near
/// plane. Only where every object is Phong-shaded: flat and Gouraud evaluate the range at
/// centroids and vertices, so their light can reach pixels outside the sphere.
fn light_screen_bounds(scene: &Scene, light: &crate::scene::Light) -> Option<[u32; 4]> {
    let (centre, range) = (light.position()?, light.range?);
    if scene
        .objects
        .iter()
        .any(|o| scene.shading_of(o) != crate::scene::Shading::Phong)
    {
        return None;
    }
    let view = scene.camera.view();
    let proj = scene.camera.projection(scene.aspect());
    let c = view.transform_point3(centre);
    // View space looks down -z: the box's nearest face is at c.z + range.
    if c.z + range > -scene.camera.near {
        return None;
    }
    let (w, h) = (scene.render.width as f32, scene.render.height as f32);
    let (mut lo, mut hi) = (
        glam::Vec2::splat(f32::INFINITY),
        glam::Vec2::splat(f32::NEG_INFINITY),
    );
    for corner in (crate::geometry::Aabb {
        min: c - range,
        max: c + range,
    })
    .corners()
    {
        let clip = proj * corner.extend(1.0);
        let px = glam::Vec2::new(
            (clip.x / clip.w + 1.0) * 0.5 * w,
            (clip.y / clip.w + 1.0) * 0.5 * h,
        );
        lo = lo.min(px);
        hi = hi.max(px);
    }
    let x0 = lo.x.floor().clamp(0.0, w) as u32;
    let y0 = lo.y.floor().clamp(0.0, h) as u32;
    let x1 = hi.x.ceil().clamp(0.0, w) as u32;
    let y1 = hi.y.ceil().clamp(0.0, h) as u32;
    Some([x0, y0, x1.saturating_sub(x0), y1.saturating_sub(y0)])
}

/// The camera's near-plane rectangle in the world.
fn near_plane_corners(scene: &Scene) -> [glam::Vec3; 4] {
    let inv = scene.camera.view_projection(scene.aspect()).inverse();
    [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
        .map(|(x, y)| inv.project_point3(glam::Vec3::new(x, y, 0.0)))
}
