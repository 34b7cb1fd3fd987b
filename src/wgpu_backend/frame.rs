//! What one frame draws with: the scene's buffers (made once per scene and kept while its
//! meshes and materials stay), the frame's records and blocks (the packet's, as the ash
//! backend's frame slot writes them, `render/frames.rs`), the targets and the shadow atlas,
//! and the bind groups over them.

use super::layouts::Layouts;
use super::pipelines::formats;
use crate::codes::DebugView;
use crate::config::MAX_LIGHTS;
use crate::plan::{FramePacket, FramePlan, GpuDraw, GpuLight, GpuView, SceneData, Step};
use wgpu::util::DeviceExt;

/// More than the largest element a storage binding holds (an object's 160 bytes).
const MIN_BUFFER_BYTES: usize = 256;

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

fn bind(binding: u32, resource: wgpu::BindingResource) -> wgpu::BindGroupEntry {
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
        let set = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("scene set"),
            layout: &layouts.scene,
            entries: &[&vertices, &indices, &materials, &planes, &uvs]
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

/// A 2D texture of one level and one sample.
pub fn texture(
    device: &wgpu::Device,
    label: &str,
    size: (u32, u32, u32),
    format: wgpu::TextureFormat,
    usage: wgpu::TextureUsages,
) -> wgpu::Texture {
    multisampled(device, label, size, format, usage, 1)
}

/// A 2D texture of one level and `samples` samples.
fn multisampled(
    device: &wgpu::Device,
    label: &str,
    (width, height, layers): (u32, u32, u32),
    format: wgpu::TextureFormat,
    usage: wgpu::TextureUsages,
    samples: u32,
) -> wgpu::Texture {
    device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size: wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: layers,
        },
        mip_level_count: 1,
        sample_count: samples,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage,
        view_formats: &[],
    })
}

/// The frame's images and bind groups (sets 1, 2 and 3).
pub struct Frame {
    pub frame_set: wgpu::BindGroup,
    /// Set 1 without the atlas, for the steps that write it.
    pub shadow_frame_set: wgpu::BindGroup,
    /// Set 2 of the encode step, which reads the HDR target (and the G-buffer, fused).
    pub targets_set: wgpu::BindGroup,
    /// Set 2 of the steps that draw into the HDR target or the G-buffer: stand-ins only.
    pub scene_targets_set: wgpu::BindGroup,
    /// Set 2 of the deferred lighting steps: the G-buffer, the HDR target's stand-in.
    pub gbuffer_targets_set: wgpu::BindGroup,
    /// Set 2 of a mirror's composite: the reflection target, stand-ins for the rest.
    pub reflection_targets_set: wgpu::BindGroup,
    /// Set 2 of T4's peel store: the peel layer, stand-ins for the rest.
    pub peel_targets_set: wgpu::BindGroup,
    pub draw_set: wgpu::BindGroup,
    pub draw_stride: u32,
    pub view_stride: u32,
    pub encoded: wgpu::Texture,
    pub depth: wgpu::Texture,
    pub hdr: Option<wgpu::Texture>,
    /// Deferred frames: the surfaces a and b (include/gbuffer.glsl).
    pub gbuffer: Option<[wgpu::Texture; 2]>,
    /// L1: what a mirror's reflected view draws, before the mirror adds ks times it.
    pub reflection: Option<wgpu::Texture>,
    /// T4 `exact`: the depth of the layer being peeled.
    pub peel: Option<wgpu::Texture>,
    /// T4 `sort = "triangles"`: the frame's sorted index list (`SortedTriangles::indices`).
    pub sorted_indices: wgpu::Buffer,
    /// The shadow atlas (a 1x1 layer the shaders never read when the frame has no map).
    pub atlas: wgpu::Texture,
    /// Where the encoded image is copied, rows padded to 256 bytes.
    pub readback: wgpu::Buffer,
    pub padded_row: u32,
    /// D3: this frame's volume index list (`FramePacket::volume_indices`).
    pub volume_indices: wgpu::Buffer,
    /// `--debug stencil` (`Step::ReadStencil`): where the stencil is copied, a byte a pixel,
    /// rows of `stencil_row` bytes (256-byte aligned).
    pub stencil_readback: Option<wgpu::Buffer>,
    pub stencil_row: u32,
}

/// Each of `records` at a multiple of the device's uniform offset alignment.
fn records<T: bytemuck::Pod>(records: &[T], align: u32) -> (Vec<u8>, u32) {
    let size = std::mem::size_of::<T>() as u32;
    let stride = size.div_ceil(align) * align;
    let mut bytes = vec![0u8; (stride as usize * records.len()).max(stride as usize)];
    for (i, r) in records.iter().enumerate() {
        let at = i * stride as usize;
        bytes[at..at + size as usize].copy_from_slice(bytemuck::bytes_of(r));
    }
    (bytes, stride)
}

impl Frame {
    pub fn new(
        device: &wgpu::Device,
        layouts: &Layouts,
        packet: &FramePacket,
        plan: &FramePlan,
    ) -> Frame {
        use wgpu::BufferUsages as U;
        use wgpu::TextureUsages as T;
        let output = packet.output();
        // output.glsl's WGPU build reads what a frame outputs from the frame block's z, w.
        let mut block = packet.frame.expect("a built packet");
        block.info[2] = DebugView::code_of(output.debug);
        block.info[3] = output.tonemap.gpu_code() | output.encoding.gpu_code() << 16;
        let frame_block = buffer(
            device,
            "frame block",
            bytemuck::bytes_of(&block),
            U::UNIFORM,
        );
        let mut lights = vec![GpuLight::zeroed(); MAX_LIGHTS as usize];
        lights[..packet.lights.len()].copy_from_slice(&packet.lights);
        let lights = buffer(device, "lights", bytemuck::cast_slice(&lights), U::UNIFORM);
        let objects = buffer(
            device,
            "objects",
            bytemuck::cast_slice(&packet.objects),
            U::STORAGE,
        );
        let layers = buffer(
            device,
            "shadow layers",
            bytemuck::cast_slice(&packet.shadow_layers),
            U::STORAGE,
        );
        let sorted = buffer(
            device,
            "sorted triangles",
            bytemuck::cast_slice(&packet.sorted.triangles),
            U::STORAGE,
        );
        let align = device.limits().min_uniform_buffer_offset_alignment;
        let (draw_bytes, draw_stride) = records(&packet.draw_records, align);
        // Views in wgpu's clip space, y up as the plan's own (no correction): see mod.rs.
        let views: Vec<GpuView> = packet.gpu_views(glam::Mat4::IDENTITY).collect();
        let (view_bytes, view_stride) = records(&views, align);
        let draws = buffer(device, "draw records", &draw_bytes, U::UNIFORM);
        let views = buffer(device, "view records", &view_bytes, U::UNIFORM);

        let (w, h) = (output.width, output.height);
        let encoded = texture(
            device,
            "encoded",
            (w, h, 1),
            formats::ENCODED,
            T::RENDER_ATTACHMENT | T::COPY_SRC,
        );
        let depth_format = match plan.needs_stencil() {
            true => formats::DEPTH_STENCIL,
            false => formats::SCENE_DEPTH,
        };
        let samples = output.samples;
        let read_stencil = plan.steps.iter().any(|s| matches!(s, Step::ReadStencil));
        let depth = multisampled(
            device,
            "scene depth",
            (w, h, 1),
            depth_format,
            match read_stencil {
                true => T::RENDER_ATTACHMENT | T::COPY_SRC,
                false => T::RENDER_ATTACHMENT,
            },
            samples,
        );
        let needs_hdr = plan.needs_stencil();
        let hdr = needs_hdr.then(|| {
            multisampled(
                device,
                "HDR target",
                (w, h, 1),
                formats::HDR,
                T::RENDER_ATTACHMENT | T::TEXTURE_BINDING,
                samples,
            )
        });
        // The steps that draw into the HDR target cannot hold it in a bind group: they bind
        // set 2 over a 1x1 stand-in of the same sample count (never read there).
        let no_hdr = multisampled(
            device,
            "no HDR target",
            (1, 1, 1),
            formats::HDR,
            T::TEXTURE_BINDING | T::RENDER_ATTACHMENT,
            samples,
        );
        let atlas_size = packet
            .atlas
            .map_or((1, 1, 1), |a| (a.size, a.size, a.layers));
        let atlas = texture(
            device,
            "shadow atlas",
            atlas_size,
            formats::SHADOW_DEPTH,
            T::RENDER_ATTACHMENT | T::TEXTURE_BINDING,
        );
        let atlas_view = atlas.create_view(&wgpu::TextureViewDescriptor {
            label: Some("shadow atlas view"),
            dimension: Some(wgpu::TextureViewDimension::D2Array),
            ..Default::default()
        });
        // The shadow-map steps write the atlas, which no bind group of their pass may hold:
        // they bind set 1 over a 1x1 stand-in.
        let no_atlas = texture(
            device,
            "no shadow atlas",
            (1, 1, 1),
            formats::SHADOW_DEPTH,
            T::TEXTURE_BINDING,
        );
        let no_atlas_view = no_atlas.create_view(&wgpu::TextureViewDescriptor {
            dimension: Some(wgpu::TextureViewDimension::D2Array),
            ..Default::default()
        });
        let frame_set = |label, atlas| {
            device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some(label),
                layout: &layouts.frame,
                entries: &[
                    bind(0, frame_block.as_entire_binding()),
                    bind(1, lights.as_entire_binding()),
                    bind(2, objects.as_entire_binding()),
                    bind(3, layers.as_entire_binding()),
                    bind(4, wgpu::BindingResource::TextureView(atlas)),
                    bind(5, wgpu::BindingResource::Sampler(&layouts.shadow_nearest)),
                    bind(6, wgpu::BindingResource::Sampler(&layouts.shadow_linear)),
                    bind(7, sorted.as_entire_binding()),
                ],
            })
        };
        let shadow_frame_set = frame_set("frame set of the shadow-map steps", &no_atlas_view);
        let frame_set = frame_set("frame set", &atlas_view);
        // Sets drawn while the reflection target is an attachment hold its stand-in.
        // Set 2 by binding (hdr, G-buffer a, b, reflection, peel layer): a set drawn while
        // one of them is an attachment holds its stand-in instead.
        let targets_set = |label, [hdr, a, b, r]: [&wgpu::Texture; 4], peel| {
            let views =
                [hdr, a, b, r, peel].map(|t: &wgpu::Texture| t.create_view(&Default::default()));
            device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some(label),
                layout: match samples {
                    4 => &layouts.targets_ms,
                    _ => &layouts.targets,
                },
                entries: &views
                    .iter()
                    .enumerate()
                    .map(|(i, v)| bind(i as u32, wgpu::BindingResource::TextureView(v)))
                    .collect::<Vec<_>>(),
            })
        };
        // The G-buffer (1 sample: only 1-sample frames are deferred) and its stand-in.
        let gbuffer = plan.needs_gbuffer().then(|| {
            [
                "G-buffer a (position, object)",
                "G-buffer b (normals, primitive)",
            ]
            .map(|label| {
                texture(
                    device,
                    label,
                    (w, h, 1),
                    formats::GBUFFER,
                    T::RENDER_ATTACHMENT | T::TEXTURE_BINDING,
                )
            })
        });
        let no_gbuffer = texture(
            device,
            "no G-buffer",
            (1, 1, 1),
            formats::GBUFFER,
            T::TEXTURE_BINDING,
        );
        let no_gbuffer = [&no_gbuffer, &no_gbuffer];
        let gbuffer_or_none = gbuffer.as_ref().map_or(no_gbuffer, |[a, b]| [a, b]);
        let reflection = plan.needs_reflection().then(|| {
            multisampled(
                device,
                "reflection target",
                (w, h, 1),
                formats::HDR,
                T::RENDER_ATTACHMENT | T::TEXTURE_BINDING,
                samples,
            )
        });
        // T4 `exact`: one layer's depth (1 sample: peeling frames have 1), and its stand-in.
        let peel = plan.needs_peel_layer().then(|| {
            texture(
                device,
                "peel layer",
                (w, h, 1),
                formats::PEEL,
                T::RENDER_ATTACHMENT | T::TEXTURE_BINDING,
            )
        });
        let no_peel = texture(
            device,
            "no peel layer",
            (1, 1, 1),
            formats::PEEL,
            T::TEXTURE_BINDING,
        );
        let [ga, gb] = gbuffer_or_none;
        let [na, nb] = no_gbuffer;
        let scene_targets_set = targets_set(
            "target set of the scene steps",
            [&no_hdr, na, nb, &no_hdr],
            &no_peel,
        );
        let gbuffer_targets_set = targets_set(
            "target set of the deferred steps",
            [&no_hdr, ga, gb, &no_hdr],
            &no_peel,
        );
        let reflection_targets_set = targets_set(
            "target set of the mirror composites",
            [&no_hdr, na, nb, reflection.as_ref().unwrap_or(&no_hdr)],
            &no_peel,
        );
        let peel_targets_set = targets_set(
            "target set of the peel steps",
            [&no_hdr, na, nb, &no_hdr],
            peel.as_ref().unwrap_or(&no_peel),
        );
        let targets_set = targets_set(
            "target set",
            [hdr.as_ref().unwrap_or(&no_hdr), ga, gb, &no_hdr],
            &no_peel,
        );
        let sorted_indices = buffer(
            device,
            "sorted indices",
            bytemuck::cast_slice(&packet.sorted.indices),
            U::INDEX,
        );
        fn range(b: &wgpu::Buffer, size: usize) -> wgpu::BindingResource<'_> {
            wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                buffer: b,
                offset: 0,
                size: wgpu::BufferSize::new(size as u64),
            })
        }
        let draw_set = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("draw set"),
            layout: &layouts.draw,
            entries: &[
                bind(0, range(&draws, std::mem::size_of::<GpuDraw>())),
                bind(1, range(&views, std::mem::size_of::<GpuView>())),
            ],
        });
        let padded_row = (4 * w).next_multiple_of(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT);
        let readback = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size: padded_row as u64 * h as u64,
            usage: U::COPY_DST | U::MAP_READ,
            mapped_at_creation: false,
        });
        let volume_indices = buffer(
            device,
            "volume indices",
            bytemuck::cast_slice(&packet.volume_indices),
            U::INDEX,
        );
        let stencil_row = w.next_multiple_of(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT);
        let stencil_readback = read_stencil.then(|| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("stencil readback"),
                size: stencil_row as u64 * h as u64,
                usage: U::COPY_DST | U::MAP_READ,
                mapped_at_creation: false,
            })
        });
        Frame {
            frame_set,
            shadow_frame_set,
            targets_set,
            scene_targets_set,
            gbuffer_targets_set,
            reflection_targets_set,
            peel_targets_set,
            draw_set,
            draw_stride,
            view_stride,
            encoded,
            depth,
            hdr,
            gbuffer,
            reflection,
            peel,
            sorted_indices,
            atlas,
            readback,
            padded_row,
            volume_indices,
            stencil_readback,
            stencil_row,
        }
    }
}

use bytemuck::Zeroable;
