//! What a frame draws with, kept from frame to frame: the frame's records and blocks (the
//! packet's, as the ash backend's frame slot writes them, `render/frames.rs`), written each
//! frame with `Queue::write_buffer`; the targets, the shadow atlas and the readback buffer;
//! and the bind groups over them. A buffer too small for a frame's data is made again,
//! larger; the targets are made again when the output's size, samples or depth format
//! change, the atlas when its size does; the bind groups only when something under them
//! was made again.

use super::layouts::Layouts;
use super::pipelines::formats;
pub use super::scene_buffers::SceneBuffers;
use super::scene_buffers::{bind, MIN_BUFFER_BYTES};
use crate::codes::DebugView;
use crate::config::MAX_LIGHTS;
use crate::plan::{FramePacket, FramePlan, GpuDraw, GpuLight, GpuView};
use bytemuck::Zeroable;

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

/// What the targets are made for: they are made again when it changes.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
struct TargetSize {
    width: u32,
    height: u32,
    samples: u32,
    /// The multi-step frames: a depth-stencil target and the HDR target.
    stencil: bool,
}

impl TargetSize {
    fn of(packet: &FramePacket, plan: &FramePlan) -> TargetSize {
        let output = packet.output();
        TargetSize {
            width: output.width,
            height: output.height,
            samples: output.samples,
            stencil: plan.needs_stencil(),
        }
    }
}

/// The frame's uniform and storage buffers (sets 1 and 3).
struct Buffers {
    frame_block: wgpu::Buffer,
    lights: wgpu::Buffer,
    objects: wgpu::Buffer,
    layers: wgpu::Buffer,
    sorted: wgpu::Buffer,
    draws: wgpu::Buffer,
    views: wgpu::Buffer,
}

/// A frame's data, as bytes per buffer of [`Buffers`] (in its order).
struct Data {
    bytes: [Vec<u8>; 7],
}

const BUFFERS: [(&str, wgpu::BufferUsages); 7] = {
    use wgpu::BufferUsages as U;
    [
        ("frame block", U::UNIFORM),
        ("lights", U::UNIFORM),
        ("objects", U::STORAGE),
        ("shadow layers", U::STORAGE),
        ("sorted triangles", U::STORAGE),
        ("draw records", U::UNIFORM),
        ("view records", U::UNIFORM),
    ]
};

/// Each of `records` at a multiple of the device's uniform offset alignment.
fn records<T: bytemuck::Pod>(records: &[T], stride: u32) -> Vec<u8> {
    let size = std::mem::size_of::<T>();
    let mut bytes = vec![0u8; (stride as usize * records.len()).max(stride as usize)];
    for (i, r) in records.iter().enumerate() {
        let at = i * stride as usize;
        bytes[at..at + size].copy_from_slice(bytemuck::bytes_of(r));
    }
    bytes
}

/// `size` rounded up to a multiple of the uniform offset alignment `align`.
fn stride_of(size: usize, align: u32) -> u32 {
    (size as u32).div_ceil(align) * align
}

impl Data {
    fn new(packet: &FramePacket, draw_stride: u32, view_stride: u32) -> Data {
        let output = packet.output();
        // output.glsl's WGPU build reads what a frame outputs from the frame block's z, w.
        let mut block = packet.frame.expect("a built packet");
        block.info[2] = DebugView::code_of(output.debug);
        block.info[3] = output.tonemap.gpu_code() | output.encoding.gpu_code() << 16;
        let mut lights = vec![GpuLight::zeroed(); MAX_LIGHTS as usize];
        lights[..packet.lights.len()].copy_from_slice(&packet.lights);
        // Views in wgpu's clip space, y up as the plan's own (no correction): see mod.rs.
        let views: Vec<GpuView> = packet.gpu_views(glam::Mat4::IDENTITY).collect();
        Data {
            bytes: [
                bytemuck::bytes_of(&block).to_vec(),
                bytemuck::cast_slice(&lights).to_vec(),
                bytemuck::cast_slice(&packet.objects).to_vec(),
                bytemuck::cast_slice(&packet.shadow_layers).to_vec(),
                bytemuck::cast_slice(&packet.sorted.triangles).to_vec(),
                records(&packet.draw_records, draw_stride),
                records(&views, view_stride),
            ],
        }
    }

    /// A buffer's size for `bytes`: at least [`MIN_BUFFER_BYTES`] (a binding must hold one
    /// element of its array, an empty list is bound too; the shaders never read the
    /// padding), with room to grow (a power of two) so that a frame with a few more
    /// objects does not make it again.
    fn capacity(bytes: &[u8]) -> u64 {
        (bytes.len().max(MIN_BUFFER_BYTES) as u64).next_power_of_two()
    }
}

impl Buffers {
    fn new(device: &wgpu::Device, data: &Data) -> Buffers {
        let [frame_block, lights, objects, layers, sorted, draws, views] =
            std::array::from_fn(|i| {
                let (label, usage) = BUFFERS[i];
                device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some(label),
                    size: Data::capacity(&data.bytes[i]),
                    usage: usage | wgpu::BufferUsages::COPY_DST,
                    mapped_at_creation: false,
                })
            });
        Buffers {
            frame_block,
            lights,
            objects,
            layers,
            sorted,
            draws,
            views,
        }
    }

    fn all(&self) -> [&wgpu::Buffer; 7] {
        [
            &self.frame_block,
            &self.lights,
            &self.objects,
            &self.layers,
            &self.sorted,
            &self.draws,
            &self.views,
        ]
    }

    fn fits(&self, data: &Data) -> bool {
        self.all()
            .iter()
            .zip(&data.bytes)
            .all(|(b, bytes)| b.size() >= bytes.len() as u64)
    }

    fn write(&self, queue: &wgpu::Queue, data: &Data) {
        for (b, bytes) in self.all().into_iter().zip(&data.bytes) {
            if !bytes.is_empty() {
                queue.write_buffer(b, 0, bytes);
            }
        }
    }
}

/// The frame's images and bind groups (sets 1, 2 and 3).
pub struct Frame {
    pub frame_set: wgpu::BindGroup,
    /// Set 1 without the atlas, for the steps that write it.
    pub shadow_frame_set: wgpu::BindGroup,
    /// Set 2 of the encode step, which reads the HDR target.
    pub targets_set: wgpu::BindGroup,
    /// Set 2 of the steps that draw into it.
    pub scene_targets_set: wgpu::BindGroup,
    pub draw_set: wgpu::BindGroup,
    pub draw_stride: u32,
    pub view_stride: u32,
    pub encoded: wgpu::Texture,
    pub depth: wgpu::Texture,
    pub hdr: Option<wgpu::Texture>,
    /// The shadow atlas (a 1x1 layer the shaders never read when the frame has no map).
    pub atlas: wgpu::Texture,
    /// Where the encoded image is copied, rows padded to 256 bytes.
    pub readback: wgpu::Buffer,
    pub padded_row: u32,
    size: TargetSize,
    buffers: Buffers,
    /// The steps that draw into the HDR target cannot hold it in a bind group: they bind
    /// set 2 over a 1x1 stand-in of the same sample count (never read there).
    no_hdr: wgpu::Texture,
    /// The shadow-map steps write the atlas, which no bind group of their pass may hold:
    /// they bind set 1 over a 1x1 stand-in.
    no_atlas: wgpu::Texture,
}

/// The frame's targets for `size`.
struct Targets {
    encoded: wgpu::Texture,
    depth: wgpu::Texture,
    hdr: Option<wgpu::Texture>,
    no_hdr: wgpu::Texture,
    readback: wgpu::Buffer,
    padded_row: u32,
}

impl Targets {
    fn new(device: &wgpu::Device, size: TargetSize) -> Targets {
        use wgpu::TextureUsages as T;
        let TargetSize {
            width: w,
            height: h,
            samples,
            stencil,
        } = size;
        let encoded = texture(
            device,
            "encoded",
            (w, h, 1),
            formats::ENCODED,
            T::RENDER_ATTACHMENT | T::COPY_SRC,
        );
        let depth_format = match stencil {
            true => formats::DEPTH_STENCIL,
            false => formats::SCENE_DEPTH,
        };
        let depth = multisampled(
            device,
            "scene depth",
            (w, h, 1),
            depth_format,
            T::RENDER_ATTACHMENT,
            samples,
        );
        let hdr_usage = T::RENDER_ATTACHMENT | T::TEXTURE_BINDING;
        let hdr = stencil.then(|| {
            multisampled(
                device,
                "HDR target",
                (w, h, 1),
                formats::HDR,
                hdr_usage,
                samples,
            )
        });
        let no_hdr = multisampled(
            device,
            "no HDR target",
            (1, 1, 1),
            formats::HDR,
            hdr_usage,
            samples,
        );
        let padded_row = (4 * w).next_multiple_of(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT);
        let readback = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size: padded_row as u64 * h as u64,
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        Targets {
            encoded,
            depth,
            hdr,
            no_hdr,
            readback,
            padded_row,
        }
    }
}

/// The atlas of `packet`'s shadow maps (1x1 when it has none).
fn atlas(device: &wgpu::Device, packet: &FramePacket) -> wgpu::Texture {
    let size = packet
        .atlas
        .map_or((1, 1, 1), |a| (a.size, a.size, a.layers));
    texture(
        device,
        "shadow atlas",
        size,
        formats::SHADOW_DEPTH,
        wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
    )
}

/// The frame's bind groups, over its current buffers and targets.
struct Sets {
    frame_set: wgpu::BindGroup,
    shadow_frame_set: wgpu::BindGroup,
    targets_set: wgpu::BindGroup,
    scene_targets_set: wgpu::BindGroup,
    draw_set: wgpu::BindGroup,
}

impl Sets {
    #[allow(clippy::too_many_arguments)]
    fn new(
        device: &wgpu::Device,
        layouts: &Layouts,
        b: &Buffers,
        atlas: &wgpu::Texture,
        no_atlas: &wgpu::Texture,
        hdr: Option<&wgpu::Texture>,
        no_hdr: &wgpu::Texture,
        samples: u32,
    ) -> Sets {
        let array = wgpu::TextureViewDescriptor {
            dimension: Some(wgpu::TextureViewDimension::D2Array),
            ..Default::default()
        };
        let atlas_view = atlas.create_view(&array);
        let no_atlas_view = no_atlas.create_view(&array);
        let frame_set = |label, atlas| {
            device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some(label),
                layout: &layouts.frame,
                entries: &[
                    bind(0, b.frame_block.as_entire_binding()),
                    bind(1, b.lights.as_entire_binding()),
                    bind(2, b.objects.as_entire_binding()),
                    bind(3, b.layers.as_entire_binding()),
                    bind(4, wgpu::BindingResource::TextureView(atlas)),
                    bind(5, wgpu::BindingResource::Sampler(&layouts.shadow_nearest)),
                    bind(6, wgpu::BindingResource::Sampler(&layouts.shadow_linear)),
                    bind(7, b.sorted.as_entire_binding()),
                ],
            })
        };
        let targets_set = |label, hdr: &wgpu::Texture| {
            device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some(label),
                layout: match samples {
                    4 => &layouts.targets_ms,
                    _ => &layouts.targets,
                },
                entries: &[bind(
                    0,
                    wgpu::BindingResource::TextureView(&hdr.create_view(&Default::default())),
                )],
            })
        };
        fn range(b: &wgpu::Buffer, size: usize) -> wgpu::BindingResource<'_> {
            wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                buffer: b,
                offset: 0,
                size: wgpu::BufferSize::new(size as u64),
            })
        }
        Sets {
            frame_set: frame_set("frame set", &atlas_view),
            shadow_frame_set: frame_set("frame set of the shadow-map steps", &no_atlas_view),
            targets_set: targets_set("target set", hdr.unwrap_or(no_hdr)),
            scene_targets_set: targets_set("target set of the scene steps", no_hdr),
            draw_set: device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("draw set"),
                layout: &layouts.draw,
                entries: &[
                    bind(0, range(&b.draws, std::mem::size_of::<GpuDraw>())),
                    bind(1, range(&b.views, std::mem::size_of::<GpuView>())),
                ],
            }),
        }
    }
}

impl Frame {
    /// A frame made for `packet` and `plan`, its data written.
    pub fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        layouts: &Layouts,
        packet: &FramePacket,
        plan: &FramePlan,
    ) -> Frame {
        let align = device.limits().min_uniform_buffer_offset_alignment;
        let draw_stride = stride_of(std::mem::size_of::<GpuDraw>(), align);
        let view_stride = stride_of(std::mem::size_of::<GpuView>(), align);
        let data = Data::new(packet, draw_stride, view_stride);
        let buffers = Buffers::new(device, &data);
        buffers.write(queue, &data);
        let size = TargetSize::of(packet, plan);
        let t = Targets::new(device, size);
        let atlas = atlas(device, packet);
        let no_atlas = texture(
            device,
            "no shadow atlas",
            (1, 1, 1),
            formats::SHADOW_DEPTH,
            wgpu::TextureUsages::TEXTURE_BINDING,
        );
        let sets = Sets::new(
            device,
            layouts,
            &buffers,
            &atlas,
            &no_atlas,
            t.hdr.as_ref(),
            &t.no_hdr,
            size.samples,
        );
        Frame {
            frame_set: sets.frame_set,
            shadow_frame_set: sets.shadow_frame_set,
            targets_set: sets.targets_set,
            scene_targets_set: sets.scene_targets_set,
            draw_set: sets.draw_set,
            draw_stride,
            view_stride,
            encoded: t.encoded,
            depth: t.depth,
            hdr: t.hdr,
            atlas,
            readback: t.readback,
            padded_row: t.padded_row,
            size,
            buffers,
            no_hdr: t.no_hdr,
            no_atlas,
        }
    }

    /// Writes `packet`'s data for the next frame, making again only what no longer fits
    /// (and the bind groups over it). Whether anything was made.
    pub fn update(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        layouts: &Layouts,
        packet: &FramePacket,
        plan: &FramePlan,
    ) -> bool {
        let data = Data::new(packet, self.draw_stride, self.view_stride);
        let mut made = false;
        if !self.buffers.fits(&data) {
            self.buffers = Buffers::new(device, &data);
            made = true;
        }
        self.buffers.write(queue, &data);
        let size = TargetSize::of(packet, plan);
        if size != self.size {
            let t = Targets::new(device, size);
            (self.encoded, self.depth, self.hdr) = (t.encoded, t.depth, t.hdr);
            (self.no_hdr, self.readback, self.padded_row) = (t.no_hdr, t.readback, t.padded_row);
            self.size = size;
            made = true;
        }
        let atlas = packet
            .atlas
            .map_or((1, 1, 1), |a| (a.size, a.size, a.layers));
        let extent = self.atlas.size();
        if atlas != (extent.width, extent.height, extent.depth_or_array_layers) {
            self.atlas = self::atlas(device, packet);
            made = true;
        }
        if made {
            let sets = Sets::new(
                device,
                layouts,
                &self.buffers,
                &self.atlas,
                &self.no_atlas,
                self.hdr.as_ref(),
                &self.no_hdr,
                self.size.samples,
            );
            self.frame_set = sets.frame_set;
            self.shadow_frame_set = sets.shadow_frame_set;
            self.targets_set = sets.targets_set;
            self.scene_targets_set = sets.scene_targets_set;
            self.draw_set = sets.draw_set;
        }
        made
    }
}
