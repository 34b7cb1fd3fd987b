//! Command recording: [`Cmd`] wraps a command buffer with the calls the passes make;
//! [`ImageUse`] names what an image is used for next and [`Cmd::use_image`] records the
//! synchronization2 barrier from its previous use; [`Rendering`] describes a dynamic
//! rendering as values; [`Recorder`] submits a command buffer with its own fence.

use super::pipeline::RenderTarget;
use super::ImageUse as Use;
use super::{Buffer, DescriptorSet, Image, Pipeline, PipelineLayout};
use ash::vk;
use std::cell::{Cell, RefCell};
#[cfg(feature = "fault-injection")]
use std::sync::atomic::AtomicU32;
use std::sync::atomic::AtomicU8;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;

mod copy;
mod recorder;
mod uses;
#[cfg(feature = "fault-injection")]
pub use recorder::fail_next_submission;
pub use recorder::Recorder;
pub use uses::{Attachment, Contents, ImageUse, Load, Rendering};

/// A command buffer being recorded. Only [`Recorder`] makes one, inside the unsafe
/// `submit` calls that carry the duty every recording has: whatever is recorded stays
/// alive until the GPU is done with it. The other rules of Vulkan that a recording can
/// break are checked here, as they are cheap to check: a copy's sizes, a rendering begun
/// once and ended, attachments in attachment layouts, a pipeline built for the rendering
/// it draws in, sets of the layout they are bound to, dynamic offsets inside their
/// buffers, indices inside the bound index buffer. A broken rule panics (a bug in the
/// caller), before the command reaches the driver.
pub struct Cmd<'a> {
    pub(crate) device: &'a ash::Device,
    pub(crate) raw: vk::CommandBuffer,
    /// The attachments of the rendering begun and not yet ended.
    rendering: RefCell<Option<RenderTarget>>,
    /// The attachments the bound pipeline was built for.
    pipeline: RefCell<Option<RenderTarget>>,
    /// Bytes of the bound index buffer.
    index_bytes: Cell<u64>,
    /// The (two_sided, clockwise) last set by `set_faces`.
    faces: Cell<Option<(bool, bool)>>,
    /// Unique per recording (command buffers are reused, their handles are not unique).
    pub(crate) recording: u64,
    /// The use each image this recording touched is left in, by the image's shared state:
    /// written to the images only when the submission succeeds ([`Cmd::commit`]), so a
    /// recording or a submission that fails leaves every image claiming what the device
    /// last did.
    uses: RefCell<Vec<(Arc<AtomicU8>, Use)>>,
}

static RECORDINGS: AtomicU64 = AtomicU64::new(1);

impl<'a> Cmd<'a> {
    fn new(device: &'a ash::Device, raw: vk::CommandBuffer) -> Cmd<'a> {
        Cmd {
            device,
            raw,
            rendering: RefCell::new(None),
            pipeline: RefCell::new(None),
            index_bytes: Cell::new(0),
            faces: Cell::new(None),
            recording: RECORDINGS.fetch_add(1, Ordering::Relaxed),
            uses: RefCell::new(vec![]),
        }
    }

    /// The use `image` is in at this point of the recording: its last use here, or what
    /// the last successful submission left it in.
    pub fn image_use(&self, image: &Image) -> Use {
        self.uses
            .borrow()
            .iter()
            .find(|(state, _)| Arc::ptr_eq(state, &image.last_use))
            .map_or_else(|| image.current_use(), |&(_, u)| u)
    }

    fn set_use(&self, image: &Image, next: Use) {
        let mut uses = self.uses.borrow_mut();
        match uses
            .iter_mut()
            .find(|(s, _)| Arc::ptr_eq(s, &image.last_use))
        {
            Some((_, u)) => *u = next,
            None => uses.push((image.last_use.clone(), next)),
        }
    }

    /// The images' uses, once the recording's submission has succeeded.
    pub(crate) fn commit(self) {
        for (state, u) in self.uses.into_inner() {
            state.store(u as u8, Ordering::Relaxed);
        }
    }

    pub(crate) fn assert_outside_rendering(&self, what: &str) {
        assert!(
            self.rendering.borrow().is_none(),
            "{what} inside a rendering"
        );
    }

    /// A draw's rules: inside a rendering, with a pipeline built for its attachments.
    fn assert_can_draw(&self) {
        let rendering = self.rendering.borrow();
        let rendering = rendering.as_ref().expect("a draw outside a rendering");
        let pipeline = self.pipeline.borrow();
        let pipeline = pipeline.as_ref().expect("a draw without a bound pipeline");
        assert_eq!(
            pipeline, rendering,
            "the bound pipeline was built for other attachments than the rendering's"
        );
    }
}

/// A fault injected on purpose, for the negative control of synchronisation validation
/// (tests/sync_negative_control.rs): barriers from one use to another keep their layout
/// transition but order nothing (no stages, no accesses). Packed as `from << 8 | to`, or
/// `NO_FAULT`. Only in builds with the `fault-injection` feature (the README's test
/// command's): a release build checks nothing per barrier.
#[cfg(feature = "fault-injection")]
static SKIPPED_BARRIER: AtomicU32 = AtomicU32::new(NO_FAULT);
#[cfg(feature = "fault-injection")]
const NO_FAULT: u32 = u32::MAX;

/// Strips the synchronisation from every barrier from `from` to `to` recorded from now on
/// (`None`: none). A test's negative control only: a frame recorded with it has a hazard.
#[cfg(feature = "fault-injection")]
pub fn strip_barriers_for_negative_control(skip: Option<(ImageUse, ImageUse)>) {
    let packed = skip.map_or(NO_FAULT, |(a, b)| (a as u32) << 8 | b as u32);
    SKIPPED_BARRIER.store(packed, Ordering::SeqCst);
}

/// Whether the barrier from `prev` to `next` is the one `strip_barriers_for_negative_control`
/// strips.
#[cfg(feature = "fault-injection")]
fn stripped(prev: ImageUse, next: ImageUse) -> bool {
    SKIPPED_BARRIER.load(Ordering::Relaxed) == (prev as u32) << 8 | next as u32
}

/// No barrier is stripped without the `fault-injection` feature.
#[cfg(not(feature = "fault-injection"))]
fn stripped(_: ImageUse, _: ImageUse) -> bool {
    false
}

impl Cmd<'_> {
    /// Makes `image` ready for `next`, ordering it after its previous recorded use (a
    /// barrier is recorded unless both are reads in the same layout).
    pub fn use_image(&self, image: &Image, next: ImageUse, contents: Contents) {
        let prev = self.image_use(image);
        let (a, b) = (prev.info(), next.info());
        if prev == next && a.writes == vk::AccessFlags2::NONE {
            return;
        }
        self.assert_outside_rendering("an image barrier");
        let (src_stages, src_writes, dst_stages, dst_access) = match stripped(prev, next) {
            false => (a.stages, a.writes, b.stages, b.reads | b.writes),
            true => Default::default(),
        };
        let old_layout = match contents {
            Contents::Keep => a.layout,
            Contents::Discard => vk::ImageLayout::UNDEFINED,
        };
        let barrier = vk::ImageMemoryBarrier2::default()
            .image(image.raw)
            .subresource_range(image.full_range())
            .src_stage_mask(src_stages)
            .src_access_mask(src_writes)
            .dst_stage_mask(dst_stages)
            .dst_access_mask(dst_access)
            .old_layout(old_layout)
            .new_layout(b.layout);
        let barriers = [barrier];
        let dep = vk::DependencyInfo::default().image_memory_barriers(&barriers);
        // SAFETY: recording state, outside a rendering (asserted); the barrier covers the
        // image's whole range; its lifetime is the duty of the `submit` this Cmd is from.
        unsafe { self.device.cmd_pipeline_barrier2(self.raw, &dep) };
        self.set_use(image, next);
    }

    /// Makes transfer writes to host-visible buffers visible to the host (before mapping).
    pub fn host_read_barrier(&self) {
        let mem = [vk::MemoryBarrier2::default()
            .src_stage_mask(vk::PipelineStageFlags2::COPY)
            .src_access_mask(vk::AccessFlags2::TRANSFER_WRITE)
            .dst_stage_mask(vk::PipelineStageFlags2::HOST)
            .dst_access_mask(vk::AccessFlags2::HOST_READ)];
        let dep = vk::DependencyInfo::default().memory_barriers(&mem);
        // SAFETY: recording state.
        unsafe { self.device.cmd_pipeline_barrier2(self.raw, &dep) };
    }

    /// Begins a dynamic rendering; viewport and scissor are set to its whole area.
    pub fn begin_rendering(&self, r: &Rendering) {
        self.assert_outside_rendering("a rendering");
        for c in r.colors {
            assert_eq!(self.image_use(c.image), ImageUse::ColorAttachment);
        }
        if let Some(d) = &r.depth {
            assert!(matches!(
                self.image_use(d.image),
                ImageUse::DepthStencilAttachment | ImageUse::DepthAttachment
            ));
        }
        let raw = |a: &Attachment| a.raw(self.image_use(a.image).layout());
        let colors: Vec<_> = r.colors.iter().map(raw).collect();
        let depth = r.depth.as_ref().map(raw);
        let (width, height) = r.size.unwrap_or_else(|| {
            let first = r
                .colors
                .first()
                .or(r.depth.as_ref())
                .expect("an attachment");
            (first.image.desc.width, first.image.desc.height)
        });
        let mut info = vk::RenderingInfo::default()
            .render_area(vk::Rect2D {
                offset: Default::default(),
                extent: vk::Extent2D { width, height },
            })
            .layer_count(1)
            .color_attachments(&colors);
        if let (Some(d), Some(a)) = (depth.as_ref(), r.depth.as_ref()) {
            info = info.depth_attachment(d);
            if super::pipeline::has_stencil(a.image.desc.format) {
                info = info.stencil_attachment(d);
            }
        }
        let depth_format = r
            .depth
            .map_or(vk::Format::UNDEFINED, |d| d.image.desc.format);
        let first = r.colors.first().or(r.depth.as_ref());
        *self.rendering.borrow_mut() = Some(RenderTarget {
            colors: r.colors.iter().map(|c| c.image.desc.format).collect(),
            depth: depth_format,
            stencil: if super::pipeline::has_stencil(depth_format) {
                depth_format
            } else {
                vk::Format::UNDEFINED
            },
            samples: first.map_or(1, |a| a.image.desc.samples),
        });
        // SAFETY: no rendering is open and every attachment is in an attachment use
        // (asserted), whose layout `Attachment::raw` names; their lifetime is the duty of
        // the `submit` this Cmd is from.
        unsafe { self.device.cmd_begin_rendering(self.raw, &info) };
        self.set_viewport(width, height);
    }

    pub fn end_rendering(&self) {
        assert!(
            self.rendering.take().is_some(),
            "end_rendering without begin_rendering"
        );
        // SAFETY: a rendering is open (asserted).
        unsafe { self.device.cmd_end_rendering(self.raw) };
    }

    /// Viewport and scissor over `width` x `height` pixels from the top-left.
    pub fn set_viewport(&self, width: u32, height: u32) {
        let viewport = vk::Viewport {
            x: 0.0,
            y: 0.0,
            width: width as f32,
            height: height as f32,
            min_depth: 0.0,
            max_depth: 1.0,
        };
        // SAFETY: recording state; viewport and scissor are dynamic in every pipeline
        // (`pipeline::build` declares them for all).
        unsafe {
            self.device.cmd_set_viewport(self.raw, 0, &[viewport]);
        }
        self.set_scissor([0, 0, width, height]);
    }

    /// Restricts the following draws to a rectangle (x, y, width, height) in pixels.
    pub fn set_scissor(&self, [x, y, width, height]: [u32; 4]) {
        let rect = vk::Rect2D {
            offset: vk::Offset2D {
                x: x as i32,
                y: y as i32,
            },
            extent: vk::Extent2D { width, height },
        };
        // SAFETY: recording state; scissor is dynamic in every pipeline (`pipeline::build`).
        unsafe { self.device.cmd_set_scissor(self.raw, 0, &[rect]) };
    }

    /// Binds `p` for the following draws, each of which checks that `p` was built for the
    /// attachments of the rendering it draws in.
    pub fn bind_pipeline(&self, p: &Pipeline) {
        *self.pipeline.borrow_mut() = Some(p.target.clone());
        // SAFETY: recording state; the match with the rendering is checked per draw; the
        // pipeline's lifetime is the duty of the `submit` this Cmd is from.
        unsafe {
            self.device
                .cmd_bind_pipeline(self.raw, vk::PipelineBindPoint::GRAPHICS, p.raw)
        };
    }

    /// Binds `sets` as sets 0, 1, ... of `layout`; they stay bound across pipelines of
    /// that layout.
    pub fn bind_sets(&self, layout: &PipelineLayout, sets: &[&DescriptorSet]) {
        assert!(sets.len() <= layout.sets.len());
        for (i, s) in sets.iter().enumerate() {
            assert_eq!(s.layout, layout.sets[i], "set {i} is of another layout");
            s.check_dynamic_offsets(&[]);
        }
        let raw: Vec<_> = sets.iter().map(|s| s.raw).collect();
        // SAFETY: the sets match the layout's set layouts in order and have no dynamic
        // bindings (asserted); their lifetime is the duty of the `submit` this Cmd is from.
        unsafe {
            self.device.cmd_bind_descriptor_sets(
                self.raw,
                vk::PipelineBindPoint::GRAPHICS,
                layout.raw,
                0,
                &raw,
                &[],
            )
        };
    }

    /// Binds `set` as set `index` of `layout` with the offsets of its dynamic bindings.
    pub fn bind_set_dynamic(
        &self,
        layout: &PipelineLayout,
        index: u32,
        set: &DescriptorSet,
        offsets: &[u32],
    ) {
        assert_eq!(
            Some(&set.layout),
            layout.sets.get(index as usize),
            "set {index} is of another layout"
        );
        set.check_dynamic_offsets(offsets);
        // SAFETY: the set matches the layout's set `index`, with one offset per dynamic
        // binding, each keeping its range inside its buffer (asserted); its lifetime is the
        // duty of the `submit` this Cmd is from.
        unsafe {
            self.device.cmd_bind_descriptor_sets(
                self.raw,
                vk::PipelineBindPoint::GRAPHICS,
                layout.raw,
                index,
                &[set.raw],
                offsets,
            )
        };
    }

    /// Push constants for the draws of `pipeline` (and of every pipeline of its layout).
    pub fn push<T: bytemuck::Pod>(&self, pipeline: &Pipeline, data: &T) {
        assert!(std::mem::size_of::<T>() <= super::PUSH_CONSTANT_BYTES as usize);
        // SAFETY: every layout declares PUSH_CONSTANT_BYTES for vertex + fragment
        // (`PipelineLayout::new`), and the data fits in them (asserted).
        unsafe {
            self.device.cmd_push_constants(
                self.raw,
                pipeline.layout,
                super::SHADER_STAGES,
                0,
                bytemuck::bytes_of(data),
            )
        };
    }

    /// Back faces are culled unless `two_sided`; `clockwise` makes clockwise windings (in
    /// framebuffer space) the front ones, for mirroring transforms and views.
    ///
    /// Recorded only when they change: dynamic state stays set across pipelines (every
    /// pipeline declares it dynamic, `pipeline::build`) and renderings until the recording
    /// ends, and a driver that records each command as its own allocation (lavapipe) pays
    /// for each one, twice per draw here.
    pub fn set_faces(&self, two_sided: bool, clockwise: bool) {
        if self.faces.replace(Some((two_sided, clockwise))) == Some((two_sided, clockwise)) {
            return;
        }
        let cull = if two_sided {
            vk::CullModeFlags::NONE
        } else {
            vk::CullModeFlags::BACK
        };
        let front = if clockwise {
            vk::FrontFace::CLOCKWISE
        } else {
            vk::FrontFace::COUNTER_CLOCKWISE
        };
        // SAFETY: cull mode and front face are dynamic in every pipeline (Vulkan 1.3 core).
        unsafe {
            self.device.cmd_set_cull_mode(self.raw, cull);
            self.device.cmd_set_front_face(self.raw, front);
        }
    }

    /// The constant C of the pipelines that blend with it (`Blend::Interpolated`,
    /// `Blend::Filtered`).
    pub fn set_blend_constants(&self, c: [f32; 4]) {
        // SAFETY: recording; a pipeline that reads blend constants declares them dynamic.
        unsafe { self.device.cmd_set_blend_constants(self.raw, &c) };
    }

    pub fn bind_vertex_buffer(&self, buffer: &Buffer) {
        // SAFETY: recording state; the buffer's lifetime is the duty of the `submit` this
        // Cmd is from; what a draw reads from it is the duty of `draw_indexed`.
        unsafe {
            self.device
                .cmd_bind_vertex_buffers(self.raw, 0, &[buffer.raw], &[0])
        };
    }

    pub fn bind_index_buffer(&self, buffer: &Buffer) {
        self.index_bytes.set(buffer.size);
        // SAFETY: recording state; u32 indices from offset 0, the range of each draw
        // checked in `draw_indexed`; the buffer's lifetime is the duty of the `submit` this
        // Cmd is from.
        unsafe {
            self.device
                .cmd_bind_index_buffer(self.raw, buffer.raw, 0, vk::IndexType::UINT32)
        };
    }

    /// A non-indexed draw of `vertices` vertices (full-screen triangles: 3).
    pub fn draw(&self, vertices: u32) {
        self.assert_can_draw();
        // SAFETY: inside a rendering whose attachments the bound pipeline was built for
        // (asserted); the draws this is for have no vertex input.
        unsafe { self.device.cmd_draw(self.raw, vertices, 1, 0, 0) };
    }

    /// An indexed draw; `instance` becomes gl_InstanceIndex (the object's index).
    ///
    /// # Safety
    ///
    /// Every index in `first..first + count` of the bound index buffer, plus
    /// `vertex_offset`, names a vertex inside the bound vertex buffer, and every record the
    /// shaders fetch for it (by `instance` and gl_PrimitiveID) lies inside the storage
    /// buffers bound: the index *values* are data the GPU reads, which the CPU cannot check
    /// at recording time without reading them all. (That the index range lies inside the
    /// index buffer, and the draw inside a matching rendering, is checked here.)
    pub unsafe fn draw_indexed(&self, count: u32, first: u32, vertex_offset: i32, instance: u32) {
        self.assert_can_draw();
        let end = (first as u64 + count as u64) * 4;
        assert!(
            end <= self.index_bytes.get(),
            "indices {first}..{} beyond the bound index buffer's {} bytes",
            first as u64 + count as u64,
            self.index_bytes.get()
        );
        // SAFETY: inside a matching rendering and within the index buffer (asserted); the
        // index values are the caller's duty (above).
        unsafe {
            self.device
                .cmd_draw_indexed(self.raw, count, 1, first, vertex_offset, instance)
        };
    }
}
