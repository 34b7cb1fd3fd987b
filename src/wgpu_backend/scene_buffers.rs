//! The scene's buffers: made once per scene and kept while its meshes and materials stay
//! (set 0, the meshes bound for indexed draws, and set 4 per kd texture).

use super::layouts::Layouts;
use crate::plan::SceneData;
use wgpu::util::DeviceExt;

/// More than the largest element a storage binding holds (an object's 160 bytes).
pub const MIN_BUFFER_BYTES: usize = 256;

/// Wraps wgpu's `Buffer` creation: contents padded to a multiple of 16 bytes and to at
/// least [`MIN_BUFFER_BYTES`] (a binding must hold one element of its array: an empty
/// list is bound too; the shaders never read the padding).
pub fn buffer(
    device: &wgpu::Device,
    label: &str,
    bytes: &[u8],
    usage: wgpu::BufferUsages,
) -> wgpu::Buffer {
    let mut contents = bytes.to_vec();
    contents.resize(bytes.len().max(MIN_BUFFER_BYTES).next_multiple_of(16), 0);
    device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some(label),
        contents: &contents,
        usage,
    })
}

pub fn bind(binding: u32, resource: wgpu::BindingResource) -> wgpu::BindGroupEntry {
    wgpu::BindGroupEntry { binding, resource }
}

/// Set 0 and the meshes bound for indexed draws, and set 4 per kd texture.
pub struct SceneBuffers {
    pub vertices: wgpu::Buffer,
    pub indices: wgpu::Buffer,
    pub set: wgpu::BindGroup,
    /// Set 4 by `Draw::texture`: [0] the untextured stand-in, then one per
    /// `SceneData::textures`.
    pub texture_sets: Vec<wgpu::BindGroup>,
}

impl SceneBuffers {
    pub fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        layouts: &Layouts,
        data: &SceneData,
    ) -> SceneBuffers {
        use wgpu::BufferUsages as U;
        let vertices = buffer(
            device,
            "scene vertices",
            bytemuck::cast_slice(&data.vertices),
            U::VERTEX | U::STORAGE,
        );
        let indices = buffer(
            device,
            "scene indices",
            bytemuck::cast_slice(&data.indices),
            U::INDEX | U::STORAGE,
        );
        let materials = buffer(
            device,
            "scene materials",
            bytemuck::cast_slice(&data.materials),
            U::STORAGE,
        );
        let planes = buffer(
            device,
            "scene flat planes",
            bytemuck::cast_slice(&data.flat_planes),
            U::STORAGE,
        );
        let uvs = buffer(
            device,
            "scene uvs",
            bytemuck::cast_slice(&data.uvs),
            U::STORAGE,
        );
        let environment = buffer(
            device,
            "scene environment",
            bytemuck::cast_slice(&data.environment),
            U::STORAGE,
        );
        let set = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("scene set"),
            layout: &layouts.scene,
            entries: &[&vertices, &indices, &materials, &planes, &uvs, &environment]
                .iter()
                .enumerate()
                .map(|(i, b)| bind(i as u32, b.as_entire_binding()))
                .collect::<Vec<_>>(),
        });
        let mut texture_sets = vec![layouts.no_texture.clone()];
        for t in &data.textures {
            // The sRGB bytes of every level as they are (formats::TEXTURE in vk/image.rs).
            let bytes: Vec<u8> = t
                .levels
                .iter()
                .flat_map(|l| l.srgb.iter().copied())
                .collect();
            let label = format!("texture {}", t.path.display());
            let image = device.create_texture_with_data(
                queue,
                &wgpu::TextureDescriptor {
                    label: Some(&label),
                    size: wgpu::Extent3d {
                        width: t.width(),
                        height: t.height(),
                        depth_or_array_layers: 1,
                    },
                    mip_level_count: t.levels.len() as u32,
                    sample_count: 1,
                    dimension: wgpu::TextureDimension::D2,
                    format: wgpu::TextureFormat::Rgba8UnormSrgb,
                    usage: wgpu::TextureUsages::TEXTURE_BINDING,
                    view_formats: &[],
                },
                wgpu::util::TextureDataOrder::MipMajor,
                &bytes,
            );
            texture_sets.push(device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some(&label),
                layout: &layouts.texture,
                entries: &[
                    bind(
                        0,
                        wgpu::BindingResource::TextureView(&image.create_view(&Default::default())),
                    ),
                    bind(1, wgpu::BindingResource::Sampler(&layouts.texture_sampler)),
                ],
            }));
        }
        SceneBuffers {
            vertices,
            indices,
            set,
            texture_sets,
        }
    }
}
