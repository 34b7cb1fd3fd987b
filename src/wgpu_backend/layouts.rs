//! The five bind group layouts of `plan/bindings.rs` (set 2 once per sample count, its
//! HDR and reflection targets multisampled in 4-sample frames, so two pipeline layouts),
//! the pipeline layout over them with the `Push` block as immediates, the shadow samplers,
//! and what a frame without a shadow map or a texture binds in their place.

use crate::plan::bindings::{
    Binding, Sampler, SetLayout, Texture, PRESENT_BINDING, SETS, TARGET_SET,
};
use crate::plan::VolumePush;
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

/// A binding of the description (`plan/bindings.rs`) as wgpu's; `multisampled`: the
/// frame's float targets have 4 samples.
fn binding_type(b: Binding, multisampled: bool) -> BindingType {
    let buffer = |ty, dynamic: Option<usize>| BindingType::Buffer {
        ty,
        has_dynamic_offset: dynamic.is_some(),
        min_binding_size: dynamic.and_then(|s| wgpu::BufferSize::new(s as u64)),
    };
    let texture = |sample_type, view_dimension, multisampled| BindingType::Texture {
        sample_type,
        view_dimension,
        multisampled,
    };
    let fetched = wgpu::TextureSampleType::Float { filterable: false };
    use wgpu::TextureViewDimension as D;
    match b {
        Binding::Storage => buffer(wgpu::BufferBindingType::Storage { read_only: true }, None),
        Binding::Uniform => buffer(wgpu::BufferBindingType::Uniform, None),
        Binding::Record { size } => buffer(wgpu::BufferBindingType::Uniform, Some(size)),
        Binding::Texture(t) => match t {
            Texture::DepthArray => texture(wgpu::TextureSampleType::Depth, D::D2Array, false),
            Texture::DepthValuesArray => texture(fetched, D::D2Array, false),
            Texture::FrameFloat => texture(fetched, D::D2, multisampled),
            Texture::Float => texture(fetched, D::D2, false),
            Texture::FloatArray => texture(fetched, D::D2Array, false),
            Texture::Uint => texture(wgpu::TextureSampleType::Uint, D::D2, false),
            Texture::Filtered => texture(
                wgpu::TextureSampleType::Float { filterable: true },
                D::D2,
                false,
            ),
        },
        Binding::Sampler(s) => BindingType::Sampler(match s {
            Sampler::Compare => wgpu::SamplerBindingType::Comparison,
            Sampler::Nearest => wgpu::SamplerBindingType::NonFiltering,
            Sampler::Filtering => wgpu::SamplerBindingType::Filtering,
        }),
    }
}

/// `set`'s bindings as layout entries (set 2 without the present pass's binding: this
/// backend draws no window).
fn entries(set: &SetLayout, multisampled: bool) -> Vec<Entry> {
    let bindings = match set.name == TARGET_SET.name {
        true => &set.bindings[..PRESENT_BINDING],
        false => set.bindings,
    };
    bindings
        .iter()
        .enumerate()
        .map(|(i, &b)| entry(i as u32, binding_type(b, multisampled)))
        .collect()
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
        let layout = |set: &SetLayout, multisampled: bool| {
            let label = match multisampled {
                true => format!("4-sample {} set layout", set.name),
                false => format!("{} set layout", set.name),
            };
            device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some(&label),
                entries: &entries(set, multisampled),
            })
        };
        let [scene, frame, targets, draw, texture_layout] =
            SETS.each_ref().map(|s| layout(s, false));
        let targets_ms = layout(&TARGET_SET, true);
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
