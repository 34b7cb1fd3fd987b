//! A scene uploaded to the GPU: meshes, objects, materials, lights, shadow-map layers,
//! the frame's targets and the one descriptor set every pass binds.

use super::gpu::{GpuFrame, GpuLight, GpuMaterial, GpuObject, GpuShadowLayer};
use super::passes::lighting::LightSet;
use crate::config::code;
use crate::config::SHADOW_MAP_SPOT_MAX_CUTOFF_DEG;
use crate::geometry::{light_space, Mesh};
use crate::scene::{LightKind, Scene, ShadowTechnique};
use crate::vk::{
    self, raw, Binding, Buffer, BufferDesc, Context, DescriptorSet, DescriptorSetLayout, Image,
    ImageDesc, Sampler,
};
use crate::Result;
use glam::Vec4;
use std::collections::HashMap;
use std::sync::Arc;

/// The descriptor set layout of set 0, binding by binding (shaders-glsl/include/scene.glsl).
pub const SCENE_BINDINGS: [Binding; 11] = [
    Binding::Uniform, // 0 frame
    Binding::Storage, // 1 objects
    Binding::Storage, // 2 materials
    Binding::Uniform, // 3 lights (MAX_LIGHTS of them)
    Binding::Storage, // 4 vertices
    Binding::Storage, // 5 indices
    Binding::Storage, // 6 shadow layers
    Binding::Texture, // 7 shadow atlas
    Binding::Sampler, // 8 compare, nearest
    Binding::Sampler, // 9 compare, linear
    Binding::Texture, // 10 HDR target (encode pass)
];

/// One object's draw.
#[derive(Clone, Copy, Debug)]
pub struct Draw {
    pub object: u32,
    pub index_count: u32,
    pub first_index: u32,
    pub base_vertex: i32,
    pub two_sided: bool,
    pub mirrored: bool,
    pub casts_shadows: bool,
    /// The material's BRDF code and the object's shading code: the lighting pass draws
    /// objects grouped by them, each group with its own shader variant.
    pub brdf: u32,
    pub shading: u32,
}

/// A shadow-map layer to render: which light, at what size.
#[derive(Clone, Copy, Debug)]
pub struct ShadowLayerJob {
    pub scene_light: usize,
    pub size: u32,
}

/// The frame's attachments, sized to the scene's render settings.
pub struct Targets {
    pub hdr: Image,
    pub depth: Image,
    pub encoded: Image,
    pub readback: Buffer,
    pub samples: u32,
}

pub struct GpuScene {
    pub width: u32,
    pub height: u32,
    pub frame: Buffer,
    pub frame_data: GpuFrame,
    pub vertices: Buffer,
    pub indices: Buffer,
    pub objects: Buffer,
    pub materials: Buffer,
    pub lights: Buffer,
    pub shadow_layers: Buffer,
    pub atlas: Image,
    pub layer_jobs: Vec<ShadowLayerJob>,
    pub draws: Vec<Draw>,
    /// The distinct (BRDF, shading) pairs of `draws`: the lighting pass's shader variants.
    pub draw_groups: Vec<(u32, u32)>,
    /// The lights in GPU order, as uploaded.
    pub light_data: Vec<GpuLight>,
    /// GPU light index of each scene light: lights that need no stencil come first, so one
    /// pass loops over `0..plain_lights`; each stencilled light follows with a pass of its own.
    pub gpu_light: Vec<u32>,
    pub plain_lights: u32,
    pub targets: Targets,
    pub set: DescriptorSet,
    /// Unique meshes in upload order, for passes that build per-mesh data (volumes).
    pub meshes: Vec<Arc<Mesh>>,
    /// For each object, its index in `meshes`.
    pub object_mesh: Vec<usize>,
    /// Shadow-volume geometry, when a light uses volumes.
    pub volumes: Option<super::volumes::Volumes>,
}

/// Whether a light's shadows are resolved by the stencil, in a pass of its own.
pub fn needs_stencil(t: ShadowTechnique) -> bool {
    matches!(t, ShadowTechnique::Volume | ShadowTechnique::Planar)
}

impl GpuScene {
    pub fn new(
        ctx: &Context,
        layout: &DescriptorSetLayout,
        samplers: &[Sampler; 2],
        scene: &Scene,
    ) -> Result<GpuScene> {
        let usage = raw::BufferUsageFlags::STORAGE_BUFFER;
        // Meshes: one interleaved vertex buffer and one index buffer for all, deduplicated.
        let mut vertex_data: Vec<f32> = vec![];
        let mut index_data: Vec<u32> = vec![];
        let mut meshes: Vec<Arc<Mesh>> = vec![];
        let mut where_mesh: HashMap<*const Mesh, (usize, u32, u32)> = HashMap::new();
        let mut objects = vec![];
        let mut draws = vec![];
        let mut object_mesh = vec![];
        for (i, o) in scene.objects.iter().enumerate() {
            let (mesh_index, first_index, base_vertex) =
                *where_mesh.entry(Arc::as_ptr(&o.mesh)).or_insert_with(|| {
                    let placed = (
                        meshes.len(),
                        index_data.len() as u32,
                        (vertex_data.len() / 6) as u32,
                    );
                    for (p, n) in o.mesh.positions.iter().zip(&o.mesh.normals) {
                        vertex_data.extend_from_slice(&[p.x, p.y, p.z, n.x, n.y, n.z]);
                    }
                    index_data.extend_from_slice(&o.mesh.indices);
                    meshes.push(o.mesh.clone());
                    placed
                });
            object_mesh.push(mesh_index);
            objects.push(GpuObject::new(scene, o, first_index, base_vertex));
            draws.push(Draw {
                object: i as u32,
                index_count: o.mesh.indices.len() as u32,
                first_index,
                base_vertex: base_vertex as i32,
                two_sided: scene.material_of(o).two_sided,
                mirrored: o.model.determinant() < 0.0,
                casts_shadows: o.casts_shadows,
                brdf: super::gpu::brdf_code(scene.material_of(o).brdf),
                shading: super::gpu::shading_code(scene.shading_of(o)),
            });
        }
        let mut draw_groups: Vec<(u32, u32)> = draws.iter().map(|d| (d.brdf, d.shading)).collect();
        draw_groups.sort_unstable();
        draw_groups.dedup();
        let vertices = Buffer::with_data(
            ctx,
            usage | raw::BufferUsageFlags::VERTEX_BUFFER,
            &vertex_data,
            "scene vertices",
        )?;
        let indices = Buffer::with_data(
            ctx,
            usage | raw::BufferUsageFlags::INDEX_BUFFER,
            &index_data,
            "scene indices",
        )?;
        let objects = Buffer::with_data(ctx, usage, &objects, "scene objects")?;
        let materials: Vec<_> = scene.materials.iter().map(GpuMaterial::new).collect();
        let materials = Buffer::with_data(ctx, usage, &materials, "scene materials")?;

        // Shadow-map layers, then the lights in GPU order (plain first, stencilled after).
        let bounds = scene.bounds();
        let mut layers: Vec<GpuShadowLayer> = vec![];
        let mut layer_jobs = vec![];
        let mut light_layers = vec![(0u32, 0u32); scene.lights.len()];
        let atlas_size = scene
            .lights
            .iter()
            .filter(|l| uses_map(l.shadow))
            .map(|l| l.shadow_map_size)
            .max()
            .unwrap_or(1);
        for (i, l) in scene
            .lights
            .iter()
            .enumerate()
            .filter(|(_, l)| uses_map(l.shadow))
        {
            let size = l.shadow_map_size;
            let views = match l.kind {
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
            light_layers[i] = (layers.len() as u32, views.len() as u32);
            for v in views {
                let uv_scale = size as f32 / atlas_size as f32;
                layers.push(GpuShadowLayer {
                    view_proj: v.view_proj,
                    params: Vec4::new(
                        uv_scale,
                        size as f32,
                        v.texel_scale,
                        v.perspective as u32 as f32,
                    ),
                });
                layer_jobs.push(ShadowLayerJob {
                    scene_light: i,
                    size,
                });
            }
        }
        let mut order: Vec<usize> = (0..scene.lights.len())
            .filter(|&i| !needs_stencil(scene.lights[i].shadow))
            .collect();
        let plain_lights = order.len() as u32;
        order.extend((0..scene.lights.len()).filter(|&i| needs_stencil(scene.lights[i].shadow)));
        let mut gpu_light = vec![0; scene.lights.len()];
        for (g, &i) in order.iter().enumerate() {
            gpu_light[i] = g as u32;
        }
        let gpu_lights: Vec<_> = order
            .iter()
            .map(|&i| GpuLight::new(&scene.lights[i], light_layers[i].0, light_layers[i].1))
            .collect();
        let light_data = gpu_lights.clone();
        let mut gpu_lights = gpu_lights;
        gpu_lights.resize(
            crate::config::MAX_LIGHTS as usize,
            bytemuck::Zeroable::zeroed(),
        );
        let lights = Buffer::with_data(
            ctx,
            raw::BufferUsageFlags::UNIFORM_BUFFER,
            &gpu_lights,
            "scene lights",
        )?;
        let shadow_layers = Buffer::with_data(ctx, usage, &layers, "shadow layers")?;
        let atlas = Image::new(
            ctx,
            ImageDesc::shadow_atlas(atlas_size, layers.len().max(1) as u32),
            "shadow atlas",
        )?;
        if layers.is_empty() {
            // Nothing renders into the placeholder; it only has to be in the layout the set names.
            ctx.one_shot(|cmd| {
                cmd.barriers(&[vk::ImageBarrier {
                    image: &atlas,
                    src_stage: raw::PipelineStageFlags2::NONE,
                    src_access: raw::AccessFlags2::NONE,
                    dst_stage: raw::PipelineStageFlags2::FRAGMENT_SHADER,
                    dst_access: raw::AccessFlags2::SHADER_SAMPLED_READ,
                    old_layout: raw::ImageLayout::UNDEFINED,
                    new_layout: raw::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
                }])
            })?;
        }

        let (width, height) = (scene.render.width, scene.render.height);
        let camera = &scene.camera;
        let frame_data = GpuFrame {
            view_proj: camera.view_projection(scene.aspect()),
            camera_position: camera.position.extend(1.0),
            ambient: scene.ambient.extend(0.0),
            counts: [scene.lights.len() as u32, 0, 0, 0],
        };
        let mut frame = Buffer::new(
            ctx,
            BufferDesc::host_to_gpu(
                std::mem::size_of::<GpuFrame>() as u64,
                raw::BufferUsageFlags::UNIFORM_BUFFER,
            ),
            "frame",
        )?;
        frame.write(0, &[frame_data]);
        let targets = Targets::new(ctx, width, height, scene.render.msaa)?;

        let set = DescriptorSet::new(ctx, layout, "scene set")?;
        for (binding, buffer) in [
            (0, &frame),
            (1, &objects),
            (2, &materials),
            (3, &lights),
            (4, &vertices),
            (5, &indices),
            (6, &shadow_layers),
        ] {
            set.write_buffer(binding, buffer);
        }
        set.write_texture(7, &atlas);
        set.write_sampler(8, &samplers[0]);
        set.write_sampler(9, &samplers[1]);
        set.write_texture(10, &targets.hdr);
        Ok(GpuScene {
            width,
            height,
            frame,
            frame_data,
            vertices,
            indices,
            objects,
            materials,
            lights,
            shadow_layers,
            atlas,
            layer_jobs,
            draw_groups,
            draws,
            light_data,
            gpu_light,
            plain_lights,
            targets,
            set,
            meshes,
            object_mesh,
            volumes: None,
        })
    }

    /// The set of GPU lights `first..first + count` for a lighting pass.
    pub fn light_set(&self, first: u32, count: u32, stencilled: bool) -> LightSet {
        let lights = &self.light_data[first as usize..(first + count) as usize];
        let technique = |l: &GpuLight| l.info[1];
        LightSet {
            first,
            count,
            kinds: lights.iter().fold(0, |k, l| k | 1 << l.info[0]),
            // "none" is stored as 1 / (1 + 0 d + 0 d^2), clamped (gpu.rs).
            attenuation: lights
                .iter()
                .any(|l| l.attenuation != glam::Vec4::new(1.0, 0.0, 0.0, 1.0)),
            shadow_maps: lights
                .iter()
                .any(|l| matches!(technique(l), code::SHADOW_MAP | code::SHADOW_PCF)),
            shadows: lights.iter().any(|l| technique(l) != code::SHADOW_NONE),
            stencilled,
        }
    }

    /// Rewrites the frame block (debug mode and light).
    pub fn set_debug(&mut self, mode: u32, light: u32) {
        self.frame_data.counts[1] = mode;
        self.frame_data.counts[2] = light;
        self.frame.write(0, &[self.frame_data]);
    }
}

pub fn uses_map(t: ShadowTechnique) -> bool {
    matches!(t, ShadowTechnique::Map | ShadowTechnique::Pcf)
}

impl Targets {
    pub fn new(ctx: &Context, width: u32, height: u32, samples: u32) -> Result<Targets> {
        Ok(Targets {
            hdr: Image::new(
                ctx,
                ImageDesc::hdr_color(width, height, samples),
                "hdr target",
            )?,
            depth: Image::new(
                ctx,
                ImageDesc::depth_stencil(width, height, samples, ctx.depth_stencil_format()),
                "depth-stencil target",
            )?,
            encoded: Image::new(
                ctx,
                ImageDesc::encoded_color(width, height),
                "encoded target",
            )?,
            readback: Buffer::new(
                ctx,
                BufferDesc::readback(width as u64 * height as u64 * 4),
                "readback",
            )?,
            samples,
        })
    }
}
