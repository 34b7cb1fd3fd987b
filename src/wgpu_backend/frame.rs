//! What a frame draws with, kept from frame to frame: the frame's records and blocks (the
//! packet's, as the ash backend's frame slot writes them, `render/frames.rs`), written each
//! frame with `Queue::write_buffer`; the targets, the shadow atlas and the readback buffer;
//! and the bind groups over them. A buffer too small for a frame's data is made again,
//! larger; the targets are made again when the output's size, samples or depth format
//! change, the atlas when its size does; the bind groups only when something under them
//! was made again.

use super::frame_data::{stride_of, Buffers, Data};
use super::frame_sets::{SetImages, Sets};
use super::layouts::Layouts;
use super::pipelines::formats;
pub use super::scene_buffers::SceneBuffers;
use crate::plan::{FramePacket, GpuDraw, GpuView, TargetSize};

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
    /// Sets 1, 2 (one per way a step reads the targets) and 3.
    pub sets: Sets,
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
    /// T4 `exact`: the layer counts, and where they are copied (a byte a pixel, rows of
    /// `count_row` bytes, 256-byte aligned; made by the first frame that peels).
    pub layer_counts: Option<wgpu::Texture>,
    pub count_readback: Option<wgpu::Buffer>,
    pub count_row: u32,
    /// The linear readback at 4 samples: the HDR target's samples averaged.
    pub linear: Option<wgpu::Texture>,
    /// Shadows on glass: a stencilled light's lit mask per layer (1x1 in a frame without).
    pub glass_lit: wgpu::Texture,
    /// Shadows on glass in `sorted` order: one object's nearest depth and its counts.
    pub glass_depth: Option<wgpu::Texture>,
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
    /// rows of `stencil_row` bytes (256-byte aligned); made by the first frame that asks.
    pub stencil_readback: Option<wgpu::Buffer>,
    pub stencil_row: u32,
    /// `--out FILE.pfm`: where the linear image is copied, RGBA in 32-bit floats, rows of
    /// `linear_row` bytes (256-byte aligned); made by the first frame that asks.
    pub linear_readback: Option<wgpu::Buffer>,
    pub linear_row: u32,
    size: TargetSize,
    buffers: Buffers,
    /// The steps that draw into the HDR target cannot hold it in a bind group: they bind
    /// set 2 over a 1x1 stand-in of the same sample count (never read there).
    no_hdr: wgpu::Texture,
    /// What set 2 binds where the frame has no G-buffer.
    no_gbuffer: wgpu::Texture,
    /// What set 2 binds where the frame peels no layer.
    no_peel: wgpu::Texture,
    /// What set 2 binds but while the transparent surfaces are shaded.
    no_glass_lit: wgpu::Texture,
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
    gbuffer: Option<[wgpu::Texture; 2]>,
    reflection: Option<wgpu::Texture>,
    peel: Option<wgpu::Texture>,
    layer_counts: Option<wgpu::Texture>,
    linear: Option<wgpu::Texture>,
    glass_lit: wgpu::Texture,
    glass_depth: Option<wgpu::Texture>,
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
            gbuffer,
            ..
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
            // COPY_SRC: `--debug stencil` copies the counts out.
            T::RENDER_ATTACHMENT | T::COPY_SRC,
            samples,
        );
        // COPY_SRC: the linear image is copied out (`--out FILE.pfm`).
        let hdr_usage = T::RENDER_ATTACHMENT | T::TEXTURE_BINDING | T::COPY_SRC;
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
        // The G-buffer (1 sample: only 1-sample frames are deferred).
        let gbuffer = gbuffer.then(|| {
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
        let reflection = size.reflection.then(|| {
            multisampled(
                device,
                "reflection target",
                (w, h, 1),
                formats::HDR,
                T::RENDER_ATTACHMENT | T::TEXTURE_BINDING,
                samples,
            )
        });
        // T4 `exact`: one layer's depth (1 sample: peeling frames have 1).
        let peel = size.peel.then(|| {
            texture(
                device,
                "peel layer",
                (w, h, 1),
                formats::PEEL,
                T::RENDER_ATTACHMENT | T::TEXTURE_BINDING,
            )
        });
        // T4 `exact`: the layer counts, copied to the host.
        let layer_counts = size.peel.then(|| {
            texture(
                device,
                "layer counts",
                (w, h, 1),
                formats::MASK,
                T::RENDER_ATTACHMENT | T::COPY_SRC,
            )
        });
        let linear = size.linear.then(|| {
            texture(
                device,
                "linear target",
                (w, h, 1),
                formats::HDR,
                T::RENDER_ATTACHMENT | T::COPY_SRC,
            )
        });
        // Shadows on glass (1 sample: a transparent fragment is shaded at its centre).
        let (extent, name) = size.glass_lit();
        let glass_lit = texture(
            device,
            name,
            extent,
            formats::MASK,
            T::RENDER_ATTACHMENT | T::TEXTURE_BINDING,
        );
        let glass_depth = size.glass_depth.then(|| {
            texture(
                device,
                "glass depth-stencil",
                (w, h, 1),
                formats::DEPTH_STENCIL,
                T::RENDER_ATTACHMENT,
            )
        });
        let padded_row = (4 * w).next_multiple_of(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT);
        let readback = readback_buffer(device, "readback", padded_row as u64 * h as u64);
        Targets {
            encoded,
            depth,
            hdr,
            no_hdr,
            gbuffer,
            reflection,
            peel,
            layer_counts,
            linear,
            glass_lit,
            glass_depth,
            readback,
            padded_row,
        }
    }
}

/// A buffer the host reads a copy from.
fn readback_buffer(device: &wgpu::Device, label: &str, size: u64) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size,
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    })
}

/// The size of `packet`'s shadow atlas: width, height, layers (1x1 when it has none).
fn atlas_size(packet: &FramePacket) -> (u32, u32, u32) {
    packet
        .atlas
        .map_or((1, 1, 1), |a| (a.size, a.size, a.layers))
}

/// The atlas of `packet`'s shadow maps.
fn atlas(device: &wgpu::Device, packet: &FramePacket) -> wgpu::Texture {
    texture(
        device,
        "shadow atlas",
        atlas_size(packet),
        formats::SHADOW_DEPTH,
        wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
    )
}

/// A 1x1 texture a bind group holds where a frame has no such image.
fn stand_in(device: &wgpu::Device, label: &str, format: wgpu::TextureFormat) -> wgpu::Texture {
    texture(
        device,
        label,
        (1, 1, 1),
        format,
        wgpu::TextureUsages::TEXTURE_BINDING,
    )
}

impl Frame {
    /// A frame made for `packet` and `plan`, its data written.
    pub fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        layouts: &Layouts,
        packet: &FramePacket,
        size: TargetSize,
    ) -> Frame {
        let align = device.limits().min_uniform_buffer_offset_alignment;
        let draw_stride = stride_of(std::mem::size_of::<GpuDraw>(), align);
        let view_stride = stride_of(std::mem::size_of::<GpuView>(), align);
        let data = Data::new(packet, draw_stride, view_stride);
        let buffers = Buffers::new(device, &data);
        buffers.write(queue, &data);
        let t = Targets::new(device, size);
        let atlas = atlas(device, packet);
        let no_atlas = stand_in(device, "no shadow atlas", formats::SHADOW_DEPTH);
        let no_gbuffer = stand_in(device, "no G-buffer", formats::GBUFFER);
        let no_peel = stand_in(device, "no peel layer", formats::PEEL);
        let no_glass_lit = stand_in(device, "no glass-lit mask", formats::MASK);
        let sets = Sets::new(
            device,
            layouts,
            &buffers,
            SetImages {
                atlas: &atlas,
                no_atlas: &no_atlas,
                hdr: t.hdr.as_ref(),
                no_hdr: &t.no_hdr,
                gbuffer: t.gbuffer.as_ref(),
                no_gbuffer: &no_gbuffer,
                reflection: t.reflection.as_ref(),
                peel: t.peel.as_ref(),
                no_peel: &no_peel,
                glass_lit: &t.glass_lit,
                no_glass_lit: &no_glass_lit,
                samples: size.samples,
            },
        );
        Frame {
            sets,
            draw_stride,
            view_stride,
            encoded: t.encoded,
            depth: t.depth,
            hdr: t.hdr,
            gbuffer: t.gbuffer,
            reflection: t.reflection,
            peel: t.peel,
            layer_counts: t.layer_counts,
            count_readback: None,
            count_row: 0,
            linear: t.linear,
            glass_lit: t.glass_lit,
            glass_depth: t.glass_depth,
            sorted_indices: buffers.sorted_indices.clone(),
            atlas,
            readback: t.readback,
            padded_row: t.padded_row,
            volume_indices: buffers.volume_indices.clone(),
            stencil_readback: None,
            stencil_row: 0,
            linear_readback: None,
            linear_row: 0,
            size,
            buffers,
            no_hdr: t.no_hdr,
            no_gbuffer,
            no_peel,
            no_glass_lit,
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
        size: TargetSize,
    ) -> bool {
        let data = Data::new(packet, self.draw_stride, self.view_stride);
        let mut made = false;
        if !self.buffers.fits(&data) {
            self.buffers = Buffers::new(device, &data);
            self.volume_indices = self.buffers.volume_indices.clone();
            self.sorted_indices = self.buffers.sorted_indices.clone();
            made = true;
        }
        self.buffers.write(queue, &data);
        if !self.size.holds(&size) {
            let t = Targets::new(device, size);
            (self.encoded, self.depth, self.hdr) = (t.encoded, t.depth, t.hdr);
            (self.no_hdr, self.gbuffer, self.reflection) = (t.no_hdr, t.gbuffer, t.reflection);
            (self.peel, self.layer_counts, self.linear) = (t.peel, t.layer_counts, t.linear);
            (self.glass_lit, self.glass_depth) = (t.glass_lit, t.glass_depth);
            (self.readback, self.padded_row) = (t.readback, t.padded_row);
            (self.stencil_readback, self.linear_readback) = (None, None);
            self.count_readback = None;
            self.size = size;
            made = true;
        }
        let extent = self.atlas.size();
        if atlas_size(packet) != (extent.width, extent.height, extent.depth_or_array_layers) {
            self.atlas = self::atlas(device, packet);
            made = true;
        }
        if made {
            let sets = Sets::new(
                device,
                layouts,
                &self.buffers,
                SetImages {
                    atlas: &self.atlas,
                    no_atlas: &self.no_atlas,
                    hdr: self.hdr.as_ref(),
                    no_hdr: &self.no_hdr,
                    gbuffer: self.gbuffer.as_ref(),
                    no_gbuffer: &self.no_gbuffer,
                    reflection: self.reflection.as_ref(),
                    peel: self.peel.as_ref(),
                    no_peel: &self.no_peel,
                    glass_lit: &self.glass_lit,
                    no_glass_lit: &self.no_glass_lit,
                    samples: self.size.samples,
                },
            );
            self.sets = sets;
        }
        made
    }
}

impl Frame {
    /// Makes the stencil's readback buffer when the frame has none (`--debug stencil`).
    pub fn stencil_readback(&mut self, device: &wgpu::Device) {
        let size = (self.size.width, self.size.height);
        let (slot, row) = (&mut self.stencil_readback, &mut self.stencil_row);
        rows_readback(device, "stencil readback", size, 1, slot, row);
    }

    /// Makes the layer counts' readback buffer when the frame has none (T4 `exact`).
    pub fn count_readback(&mut self, device: &wgpu::Device) {
        let size = (self.size.width, self.size.height);
        let (slot, row) = (&mut self.count_readback, &mut self.count_row);
        rows_readback(device, "layer-count readback", size, 1, slot, row);
    }

    /// Makes the linear image's readback buffer when the frame has none (RGBA in floats).
    pub fn linear_readback(&mut self, device: &wgpu::Device) {
        let size = (self.size.width, self.size.height);
        let (slot, row) = (&mut self.linear_readback, &mut self.linear_row);
        rows_readback(device, "linear readback", size, 16, slot, row);
    }
}

/// Fills `slot`, when empty, with a buffer a copy of `width` x `height` texels of `texel`
/// bytes lands in, rows padded to wgpu's copy alignment (`row` their stride).
fn rows_readback(
    device: &wgpu::Device,
    label: &str,
    (width, height): (u32, u32),
    texel: u32,
    slot: &mut Option<wgpu::Buffer>,
    row: &mut u32,
) {
    if slot.is_none() {
        *row = (texel * width).next_multiple_of(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT);
        *slot = Some(readback_buffer(device, label, *row as u64 * height as u64));
    }
}
