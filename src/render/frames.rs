//! Frames in flight. Each [`FrameSlot`] owns what one frame writes from the CPU or reads
//! back (its uniform and storage rings, its volume index list, its readback buffers, its
//! command buffer, fence and timestamps, its descriptor set 1) and keeps the shared
//! resources the frame used alive until its fence has signalled: the deletion queue by
//! ownership. A slot is reused only after waiting for its previous frame.

use super::layout::Layouts;
use crate::config::MAX_LIGHTS;
use crate::plan::{FramePacket, GpuLight};
use crate::vk::{Buffer, BufferDesc, Context, DescriptorSet, Image, Recorder, Timestamps};
use crate::Result;
use std::any::Any;
use std::sync::Arc;

/// What one frame's CPU writes (set 1) and reads back.
pub struct FrameSlot {
    pub recorder: Recorder,
    pub timestamps: Timestamps,
    pub set: DescriptorSet,
    frame_block: Buffer,
    views: Buffer,
    lights: Buffer,
    objects: Buffer,
    shadow_layers: Buffer,
    pub volume_indices: Buffer,
    pub readback: Option<Buffer>,
    pub stencil_readback: Option<Buffer>,
    /// Shared resources the frame in this slot uses: dropped after its fence.
    keep_alive: Vec<Arc<dyn Any + Send + Sync>>,
}

/// Timestamps one frame can take: a mark per step.
const TIMESTAMPS: u32 = 512;

impl FrameSlot {
    pub fn new(ctx: &Context, layouts: &Layouts, index: usize) -> Result<FrameSlot> {
        let name = |what: &str| format!("frame {index} {what}");
        let storage = |what: &str| Buffer::new(ctx, BufferDesc::frame_storage(256), &name(what));
        Ok(FrameSlot {
            recorder: Recorder::new(ctx, &name("commands"))?,
            timestamps: Timestamps::new(ctx, TIMESTAMPS)?,
            set: DescriptorSet::new(ctx, &layouts.pool, &layouts.frame, &name("set"))?,
            frame_block: Buffer::new(
                ctx,
                BufferDesc::frame_uniform(std::mem::size_of::<crate::plan::GpuFrame>() as u64),
                &name("block"),
            )?,
            views: storage("views")?,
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
            readback: None,
            stencil_readback: None,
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
    /// has finished (`wait`), so nothing the GPU reads is overwritten.
    pub fn upload(
        &mut self,
        ctx: &Context,
        layouts: &Layouts,
        packet: &FramePacket,
        clip: glam::Mat4,
        atlas: &Image,
    ) -> Result<()> {
        let frame = [packet.frame.expect("a built packet")];
        self.frame_block.write(0, &frame);
        let views: Vec<_> = packet.gpu_views(clip).collect();
        write_grown(
            ctx,
            &mut self.views,
            &views,
            BufferDesc::frame_storage,
            "views",
        )?;
        assert!(packet.lights.len() <= MAX_LIGHTS as usize);
        self.lights.write(0, &packet.lights);
        write_grown(
            ctx,
            &mut self.objects,
            &packet.objects,
            BufferDesc::frame_storage,
            "objects",
        )?;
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
        let set = &self.set;
        set.write_buffer(0, &self.frame_block);
        set.write_buffer(1, &self.views);
        set.write_buffer(2, &self.lights);
        set.write_buffer(3, &self.objects);
        set.write_buffer(4, &self.shadow_layers);
        set.write_texture(5, atlas);
        set.write_sampler(6, &layouts.shadow_nearest);
        set.write_sampler(7, &layouts.shadow_linear);
        Ok(())
    }

    /// A readback buffer of at least `bytes` (`stencil`: the stencil view's).
    pub fn readback_buffer(&mut self, ctx: &Context, bytes: u64, stencil: bool) -> Result<()> {
        let slot = if stencil {
            &mut self.stencil_readback
        } else {
            &mut self.readback
        };
        if slot.as_ref().is_none_or(|b| b.size != bytes) {
            *slot = Some(Buffer::new(
                ctx,
                BufferDesc::readback(bytes),
                if stencil {
                    "stencil readback"
                } else {
                    "readback"
                },
            )?);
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
