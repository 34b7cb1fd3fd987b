//! Frames in flight. Each [`FrameSlot`] owns what one frame writes from the CPU or reads
//! back (its uniform and storage rings, its draw and view records, its volume index list,
//! its readback buffers, its command buffer, fence and timestamps, its descriptor sets 1
//! and 3) and keeps the shared resources the frame used alive until its fence has
//! signalled: the deletion queue by ownership. A slot is reused only after waiting for its
//! previous frame.

use super::layout::Layouts;
use crate::config::MAX_LIGHTS;
use crate::plan::{FramePacket, GpuDraw, GpuLight, GpuView, Readback};
use crate::vk::{Buffer, BufferDesc, Context, DescriptorSet, Image, Recorder, Timestamps};
use crate::Result;
use std::any::Any;
use std::sync::Arc;

/// What one frame's CPU writes (set 1) and reads back.
pub struct FrameSlot {
    pub recorder: Recorder,
    pub timestamps: Timestamps,
    pub set: DescriptorSet,
    /// Set 3: one draw record and one view record, at offsets chosen per draw.
    pub draw_set: DescriptorSet,
    frame_block: Buffer,
    draws: Records,
    views: Records,
    lights: Buffer,
    objects: Buffer,
    shadow_layers: Buffer,
    pub volume_indices: Buffer,
    /// T4 `sort = "triangles"`: the frame's sorted index list, and each triangle's mesh index.
    pub sorted_indices: Buffer,
    sorted_triangles: Buffer,
    pub readback: Option<Buffer>,
    pub stencil_readback: Option<Buffer>,
    /// T4 `exact`: a layer-count step's counts, a byte a pixel.
    pub count_readback: Option<Buffer>,
    /// Shared resources the frame in this slot uses: dropped after its fence.
    keep_alive: Vec<Arc<dyn Any + Send + Sync>>,
}

/// Timestamps one frame can take: a mark per step.
const TIMESTAMPS: u32 = 512;

/// A uniform buffer of equal records, each padded to the device's dynamic-offset alignment.
struct Records {
    buffer: Buffer,
    stride: u64,
    /// The record's own size: the range a dynamic binding covers.
    size: u64,
}

impl Records {
    fn new<T>(ctx: &Context, name: &str) -> Result<Records> {
        let size = std::mem::size_of::<T>() as u64;
        let align = ctx.uniform_offset_alignment().max(1);
        let stride = size.div_ceil(align) * align;
        Ok(Records {
            buffer: Buffer::new(ctx, BufferDesc::frame_uniform(stride * 4), name)?,
            stride,
            size,
        })
    }

    /// Writes `records`, growing the buffer (twice the size) when they do not fit.
    fn write<T: bytemuck::Pod>(&mut self, ctx: &Context, records: &[T], name: &str) -> Result<()> {
        let bytes = self.stride * records.len() as u64;
        if bytes > self.buffer.size {
            self.buffer = Buffer::new(
                ctx,
                BufferDesc::frame_uniform(bytes.next_power_of_two()),
                name,
            )?;
        }
        for (i, r) in records.iter().enumerate() {
            self.buffer
                .write(i * self.stride as usize, std::slice::from_ref(r));
        }
        Ok(())
    }
}

/// Where record `i` of each kind is: the dynamic offsets a draw binds set 3 with.
#[derive(Clone, Copy, Debug)]
pub struct RecordStrides {
    pub draw: u32,
    pub view: u32,
}

impl FrameSlot {
    pub fn new(ctx: &Context, layouts: &Layouts, index: usize) -> Result<FrameSlot> {
        let name = |what: &str| format!("frame {index} {what}");
        let storage = |what: &str| Buffer::new(ctx, BufferDesc::frame_storage(256), &name(what));
        Ok(FrameSlot {
            recorder: Recorder::new(ctx, &name("commands"))?,
            timestamps: Timestamps::new(ctx, TIMESTAMPS)?,
            set: DescriptorSet::new(ctx, &layouts.pool, &layouts.frame, &name("set"))?,
            draw_set: DescriptorSet::new(ctx, &layouts.pool, &layouts.draw, &name("draw set"))?,
            draws: Records::new::<GpuDraw>(ctx, &name("draw records"))?,
            views: Records::new::<GpuView>(ctx, &name("view records"))?,
            frame_block: Buffer::new(
                ctx,
                BufferDesc::frame_uniform(std::mem::size_of::<crate::plan::GpuFrame>() as u64),
                &name("block"),
            )?,
            lights: Buffer::new(
                ctx,
                BufferDesc::frame_uniform(
                    MAX_LIGHTS as u64 * std::mem::size_of::<GpuLight>() as u64,
                ),
                &name("lights"),
            )?,
            objects: storage("objects")?,
            shadow_layers: storage("shadow layers")?,
            volume_indices: Buffer::new(
                ctx,
                BufferDesc::frame_indices(256),
                &name("volume indices"),
            )?,
            sorted_indices: Buffer::new(
                ctx,
                BufferDesc::frame_indices(256),
                &name("sorted indices"),
            )?,
            sorted_triangles: storage("sorted triangles")?,
            readback: None,
            stencil_readback: None,
            count_readback: None,
            keep_alive: vec![],
        })
    }

    /// Waits for the slot's previous frame and releases what it kept alive.
    pub fn wait(&mut self) -> Result<()> {
        self.recorder.wait()?;
        self.keep_alive.clear();
        Ok(())
    }

    pub fn keep(&mut self, resource: Arc<dyn Any + Send + Sync>) {
        self.keep_alive.push(resource);
    }

    /// Writes the packet's per-frame data into this slot's buffers (growing them when the
    /// frame needs more) and points set 1 at them and at `atlas`. The slot's previous frame
    /// has finished (`wait`), so nothing the GPU reads is overwritten. `objects`: the frame
    /// reads the objects' storage buffer, which only the deferred steps (a G-buffer pixel
    /// names its object) and the shadow-map casters (by instance) do; a forward draw reads
    /// its object from its draw record, so another frame leaves that buffer as it was.
    pub fn upload(
        &mut self,
        ctx: &Context,
        layouts: &Layouts,
        packet: &FramePacket,
        clip: glam::Mat4,
        atlas: &Image,
        objects: bool,
    ) -> Result<()> {
        let frame = [packet.gpu_frame()];
        self.frame_block.write(0, &frame);
        let views: Vec<_> = packet.gpu_views(clip).collect();
        self.views.write(ctx, &views, "view records")?;
        self.draws
            .write(ctx, &packet.draw_records, "draw records")?;
        assert!(packet.lights.len() <= MAX_LIGHTS as usize);
        self.lights.write(0, &packet.lights);
        if objects {
            write_grown(
                ctx,
                &mut self.objects,
                &packet.objects,
                BufferDesc::frame_storage,
                "objects",
            )?;
        }
        write_grown(
            ctx,
            &mut self.shadow_layers,
            &packet.shadow_layers,
            BufferDesc::frame_storage,
            "shadow layers",
        )?;
        write_grown(
            ctx,
            &mut self.volume_indices,
            &packet.volume_indices,
            BufferDesc::frame_indices,
            "volume indices",
        )?;
        write_grown(
            ctx,
            &mut self.sorted_indices,
            &packet.sorted.indices,
            BufferDesc::frame_indices,
            "sorted indices",
        )?;
        write_grown(
            ctx,
            &mut self.sorted_triangles,
            &packet.sorted.triangles,
            BufferDesc::frame_storage,
            "sorted triangles",
        )?;
        let set = &mut self.set;
        set.write_buffer(0, &self.frame_block);
        set.write_buffer(1, &self.lights);
        set.write_buffer(2, &self.objects);
        set.write_buffer(3, &self.shadow_layers);
        set.write_texture(4, atlas);
        set.write_sampler(5, &layouts.shadow_nearest);
        set.write_sampler(6, &layouts.shadow_linear);
        set.write_buffer(7, &self.sorted_triangles);
        set.write_texture(8, atlas);
        set.write_sampler(9, &layouts.depth_nearest);
        self.draw_set
            .write_buffer_range(0, &self.draws.buffer, self.draws.size);
        self.draw_set
            .write_buffer_range(1, &self.views.buffer, self.views.size);
        Ok(())
    }

    pub fn strides(&self) -> RecordStrides {
        RecordStrides {
            draw: self.draws.stride as u32,
            view: self.views.stride as u32,
        }
    }

    /// A readback buffer of `bytes` for what `to` copies (the encoded and the linear image
    /// share one).
    pub fn readback_buffer(&mut self, ctx: &Context, bytes: u64, to: Readback) -> Result<()> {
        let (slot, name) = match to {
            Readback::Encoded | Readback::Linear => (&mut self.readback, "readback"),
            Readback::Stencil => (&mut self.stencil_readback, "stencil readback"),
            Readback::LayerCounts => (&mut self.count_readback, "layer-count readback"),
        };
        if slot.as_ref().is_none_or(|b| b.size != bytes) {
            *slot = Some(Buffer::new(ctx, BufferDesc::readback(bytes), name)?);
        }
        Ok(())
    }
}

/// Writes `data` at the start of `buffer`, replacing it with one twice as large first when
/// it is too small (the slot's frame has finished, so the old one can go at once).
fn write_grown<T: bytemuck::Pod>(
    ctx: &Context,
    buffer: &mut Buffer,
    data: &[T],
    desc: fn(u64) -> BufferDesc,
    name: &str,
) -> Result<()> {
    let bytes = std::mem::size_of_val(data) as u64;
    if bytes > buffer.size {
        *buffer = Buffer::new(ctx, desc(bytes.next_power_of_two()), name)?;
    }
    buffer.write(0, data);
    Ok(())
}
