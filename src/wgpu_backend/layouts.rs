//! The five bind group layouts of shaders-glsl/include/scene.glsl, as the ash backend's
//! descriptor sets (src/render/layout.rs): 0 the scene, 1 the frame, 2 the targets (the
//! HDR target, the G-buffer, the reflection target and the peel layer, bindings 0-4; one
//! layout per sample count, so two pipeline layouts), 3 the draw's records at dynamic
//! offsets, 4 the kd texture; the pipeline layout over them with the `Push` block as
//! immediates, the shadow samplers, and what a frame without a shadow map or a texture
//! binds in their place.

use crate::plan::{GpuDraw, GpuView, VolumePush};
use wgpu::{BindGroupLayoutEntry as Entry, BindingType, ShaderStages};

pub struct Layouts {
    pub scene: wgpu::BindGroupLayout,
    pub frame: wgpu::BindGroupLayout,
    pub targets: wgpu::BindGroupLayout,
    /// Set 2 of 4-sample frames: the HDR target multisampled.
    pub targets_ms: wgpu::BindGroupLayout,
    pub draw: wgpu::BindGroupLayout,
    /// Set 4: a kd texture and its sampler.
    pub texture: wgpu::BindGroupLayout,
    /// Trilinear, repeating (as `SamplerDesc::texture`).
    pub texture_sampler: wgpu::Sampler,
    pub pipeline: wgpu::PipelineLayout,
    /// Over `targets_ms`.
    pub pipeline_ms: wgpu::PipelineLayout,
    pub shadow_nearest: wgpu::Sampler,
    pub shadow_linear: wgpu::Sampler,
    /// A shadow map's depths as values (as `SamplerDesc::depth_nearest`): binding 9.
    pub depth_nearest: wgpu::Sampler,
    /// Set 4 of untextured draws (whose shaders never sample it, but it must be bound).
    pub no_texture: wgpu::BindGroup,
}

fn entry(binding: u32, ty: BindingType) -> Entry {
    Entry {
        binding,
        visibility: ShaderStages::VERTEX_FRAGMENT,
        ty,
        count: None,
    }
}

fn storage() -> BindingType {
    BindingType::Buffer {
        ty: wgpu::BufferBindingType::Storage { read_only: true },
        has_dynamic_offset: false,
        min_binding_size: None,
    }
}

fn uniform(dynamic_size: Option<usize>) -> BindingType {
    BindingType::Buffer {
        ty: wgpu::BufferBindingType::Uniform,
        has_dynamic_offset: dynamic_size.is_some(),
        min_binding_size: dynamic_size.and_then(|s| wgpu::BufferSize::new(s as u64)),
    }
}

fn texture(sample_type: wgpu::TextureSampleType, dim: wgpu::TextureViewDimension) -> BindingType {
    BindingType::Texture {
        sample_type,
        view_dimension: dim,
        multisampled: false,
    }
}

/// Set 2 (render/layout.rs `TARGET_BINDINGS`, so far 0-4): the HDR target (`multisampled`
/// at 4 samples), the two G-buffer images (1 sample: deferred frames have 1), the
/// reflection target (L1, as the HDR target) and the peel layer (T4, 1 sample).
fn target_entries(multisampled: bool) -> [Entry; 5] {
    let gbuffer = |binding| {
        entry(
            binding,
            texture(
                wgpu::TextureSampleType::Uint,
                wgpu::TextureViewDimension::D2,
            ),
        )
    };
    let float = |binding, multisampled| {
        entry(
            binding,
            BindingType::Texture {
                sample_type: wgpu::TextureSampleType::Float { filterable: false },
                view_dimension: wgpu::TextureViewDimension::D2,
                multisampled,
            },
        )
    };
    [
        float(0, multisampled),
        gbuffer(1),
        gbuffer(2),
        float(3, multisampled),
        float(4, false),
    ]
}

/// D2's depth comparison (as `SamplerDesc::shadow_compare`): 1 where the reference depth is
/// <= the stored one, clamped to the edge, one level.
fn shadow_sampler(device: &wgpu::Device, filter: wgpu::FilterMode, label: &str) -> wgpu::Sampler {
    device.create_sampler(&wgpu::SamplerDescriptor {
        label: Some(label),
        mag_filter: filter,
        min_filter: filter,
        compare: Some(wgpu::CompareFunction::LessEqual),
        ..Default::default()
    })
}

impl Layouts {
    pub fn new(device: &wgpu::Device) -> Layouts {
        use wgpu::TextureSampleType as T;
        use wgpu::TextureViewDimension as D;
        let layout = |label: &str, entries: &[Entry]| {
            device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some(label),
                entries,
            })
        };
        let scene = layout(
            "scene set layout",
            &(0..5).map(|b| entry(b, storage())).collect::<Vec<_>>(),
        );
        let frame = layout(
            "frame set layout",
            &[
                entry(0, uniform(None)),
                entry(1, uniform(None)),
                entry(2, storage()),
                entry(3, storage()),
                entry(4, texture(T::Depth, D::D2Array)),
                entry(
                    5,
                    BindingType::Sampler(wgpu::SamplerBindingType::Comparison),
                ),
                entry(
                    6,
                    BindingType::Sampler(wgpu::SamplerBindingType::Comparison),
                ),
                entry(7, storage()),
                // pcss's blocker search reads the atlas's depths as values, through a
                // binding of its own: naga takes no image sampled both ways.
                entry(8, texture(T::Float { filterable: false }, D::D2Array)),
                entry(
                    9,
                    BindingType::Sampler(wgpu::SamplerBindingType::NonFiltering),
                ),
            ],
        );
        let targets = layout("target set layout", &target_entries(false));
        let targets_ms = layout("4-sample target set layout", &target_entries(true));
        let draw = layout(
            "draw set layout",
            &[
                entry(0, uniform(Some(std::mem::size_of::<GpuDraw>()))),
                entry(1, uniform(Some(std::mem::size_of::<GpuView>()))),
            ],
        );
        let texture_layout = layout(
            "texture set layout",
            &[
                entry(0, texture(T::Float { filterable: true }, D::D2)),
                entry(1, BindingType::Sampler(wgpu::SamplerBindingType::Filtering)),
            ],
        );
        let pipeline_layout = |label, targets| {
            device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some(label),
                bind_group_layouts: &[
                    Some(&scene),
                    Some(&frame),
                    Some(targets),
                    Some(&draw),
                    Some(&texture_layout),
                ],
                // The largest block: volume.vert's (`Push` and D3's far plane).
                immediate_size: std::mem::size_of::<VolumePush>() as u32,
            })
        };
        let pipeline = pipeline_layout("pipeline layout", &targets);
        let pipeline_ms = pipeline_layout("4-sample pipeline layout", &targets_ms);
        let white = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("no texture"),
            size: wgpu::Extent3d {
                width: 1,
                height: 1,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: wgpu::TextureFormat::Rgba8UnormSrgb,
            usage: wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: &[],
        });
        let texture_sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("texture sampler"),
            address_mode_u: wgpu::AddressMode::Repeat,
            address_mode_v: wgpu::AddressMode::Repeat,
            address_mode_w: wgpu::AddressMode::Repeat,
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            mipmap_filter: wgpu::MipmapFilterMode::Linear,
            ..Default::default()
        });
        let no_texture = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("no texture set"),
            layout: &texture_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::TextureView(
                        &white.create_view(&Default::default()),
                    ),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::Sampler(&texture_sampler),
                },
            ],
        });
        Layouts {
            scene,
            frame,
            targets,
            targets_ms,
            draw,
            texture: texture_layout,
            texture_sampler,
            pipeline,
            pipeline_ms,
            shadow_nearest: shadow_sampler(device, wgpu::FilterMode::Nearest, "shadow nearest"),
            shadow_linear: shadow_sampler(device, wgpu::FilterMode::Linear, "shadow linear"),
            depth_nearest: device.create_sampler(&wgpu::SamplerDescriptor {
                label: Some("depth nearest"),
                ..Default::default()
            }),
            no_texture,
        }
    }
}
