//! Command recording: [`Cmd`] wraps a command buffer with the calls the passes make,
//! barriers are synchronization2 image barriers written out in full, and
//! [`Context::one_shot`] submits setup work and waits for it.

use super::{check, Buffer, Context, DescriptorSet, Image, Pipeline};
use crate::Result;
use ash::vk;

/// A command buffer being recorded.
pub struct Cmd<'a> {
    pub(crate) device: &'a ash::Device,
    pub(crate) raw: vk::CommandBuffer,
}

/// One image layout transition with the stages and accesses it orders.
#[derive(Clone, Copy)]
pub struct ImageBarrier<'a> {
    pub image: &'a Image,
    pub src_stage: vk::PipelineStageFlags2,
    pub src_access: vk::AccessFlags2,
    pub dst_stage: vk::PipelineStageFlags2,
    pub dst_access: vk::AccessFlags2,
    pub old_layout: vk::ImageLayout,
    pub new_layout: vk::ImageLayout,
}

impl Cmd<'_> {
    pub fn barriers(&self, images: &[ImageBarrier]) {
        let raw: Vec<_> = images
            .iter()
            .map(|b| {
                vk::ImageMemoryBarrier2::default()
                    .image(b.image.raw)
                    .subresource_range(b.image.full_range())
                    .src_stage_mask(b.src_stage)
                    .src_access_mask(b.src_access)
                    .dst_stage_mask(b.dst_stage)
                    .dst_access_mask(b.dst_access)
                    .old_layout(b.old_layout)
                    .new_layout(b.new_layout)
            })
            .collect();
        let dep = vk::DependencyInfo::default().image_memory_barriers(&raw);
        // SAFETY: recording state; images are alive for the recording's duration.
        unsafe { self.device.cmd_pipeline_barrier2(self.raw, &dep) };
    }

    /// Makes transfer writes to `buffer` visible to the host (before mapping it).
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

    pub fn copy_buffer(&self, src: &Buffer, dst: &Buffer, size: u64) {
        let region = [vk::BufferCopy {
            src_offset: 0,
            dst_offset: 0,
            size,
        }];
        // SAFETY: both buffers are alive and at least `size` long.
        unsafe {
            self.device
                .cmd_copy_buffer(self.raw, src.raw, dst.raw, &region)
        };
    }

    /// Copies one aspect of layer 0 (in TRANSFER_SRC_OPTIMAL) into a tightly packed buffer.
    pub fn copy_image_to_buffer(&self, image: &Image, aspect: vk::ImageAspectFlags, dst: &Buffer) {
        let region = [vk::BufferImageCopy {
            buffer_offset: 0,
            buffer_row_length: 0,
            buffer_image_height: 0,
            image_subresource: vk::ImageSubresourceLayers {
                aspect_mask: aspect,
                mip_level: 0,
                base_array_layer: 0,
                layer_count: 1,
            },
            image_offset: vk::Offset3D::default(),
            image_extent: vk::Extent3D {
                width: image.desc.width,
                height: image.desc.height,
                depth: 1,
            },
        }];
        // SAFETY: the image is in TRANSFER_SRC_OPTIMAL (the caller's barrier) and dst is large enough.
        unsafe {
            self.device.cmd_copy_image_to_buffer(
                self.raw,
                image.raw,
                vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                dst.raw,
                &region,
            )
        };
    }

    /// Begins dynamic rendering over the whole `extent`; viewport and scissor are set to it.
    pub fn begin_rendering(
        &self,
        extent: vk::Extent2D,
        color: Option<vk::RenderingAttachmentInfo>,
        depth_stencil: Option<vk::RenderingAttachmentInfo>,
        stencil: bool,
    ) {
        let colors: Vec<_> = color.into_iter().collect();
        let mut info = vk::RenderingInfo::default()
            .render_area(vk::Rect2D {
                offset: Default::default(),
                extent,
            })
            .layer_count(1)
            .color_attachments(&colors);
        if let Some(ds) = depth_stencil.as_ref() {
            info = info.depth_attachment(ds);
            if stencil {
                info = info.stencil_attachment(ds);
            }
        }
        // SAFETY: attachments are in the layouts named in their infos (the caller's barriers).
        unsafe { self.device.cmd_begin_rendering(self.raw, &info) };
        self.set_viewport(extent);
    }

    pub fn end_rendering(&self) {
        // SAFETY: matches a begin_rendering.
        unsafe { self.device.cmd_end_rendering(self.raw) };
    }

    pub fn set_viewport(&self, extent: vk::Extent2D) {
        let viewport = vk::Viewport {
            x: 0.0,
            y: 0.0,
            width: extent.width as f32,
            height: extent.height as f32,
            min_depth: 0.0,
            max_depth: 1.0,
        };
        // SAFETY: recording state; viewport and scissor are dynamic in every pipeline.
        unsafe {
            self.device.cmd_set_viewport(self.raw, 0, &[viewport]);
            self.device.cmd_set_scissor(
                self.raw,
                0,
                &[vk::Rect2D {
                    offset: Default::default(),
                    extent,
                }],
            );
        }
    }

    /// Restricts the following draws to a rectangle of the render area (in pixels).
    pub fn set_scissor(&self, x: i32, y: i32, width: u32, height: u32) {
        let rect = vk::Rect2D {
            offset: vk::Offset2D { x, y },
            extent: vk::Extent2D { width, height },
        };
        // SAFETY: recording state; scissor is dynamic in every pipeline.
        unsafe { self.device.cmd_set_scissor(self.raw, 0, &[rect]) };
    }

    pub fn bind_pipeline(&self, p: &Pipeline) {
        // SAFETY: recording state; the pipeline outlives the submission.
        unsafe {
            self.device
                .cmd_bind_pipeline(self.raw, vk::PipelineBindPoint::GRAPHICS, p.raw)
        };
    }

    pub fn bind_set(&self, p: &Pipeline, index: u32, set: &DescriptorSet) {
        // SAFETY: the set matches the pipeline layout's set `index`.
        unsafe {
            self.device.cmd_bind_descriptor_sets(
                self.raw,
                vk::PipelineBindPoint::GRAPHICS,
                p.layout,
                index,
                &[set.raw],
                &[],
            )
        };
    }

    pub fn push<T: bytemuck::Pod>(&self, p: &Pipeline, data: &T) {
        // SAFETY: every layout declares PUSH_CONSTANT_BYTES for vertex + fragment.
        unsafe {
            self.device.cmd_push_constants(
                self.raw,
                p.layout,
                vk::ShaderStageFlags::VERTEX | vk::ShaderStageFlags::FRAGMENT,
                0,
                bytemuck::bytes_of(data),
            )
        };
    }

    /// Back faces are culled unless `two_sided`; `mirrored` transforms (det < 0) flip
    /// which winding is front.
    pub fn set_faces(&self, two_sided: bool, mirrored: bool) {
        let cull = if two_sided {
            vk::CullModeFlags::NONE
        } else {
            vk::CullModeFlags::BACK
        };
        let front = if mirrored {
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

    pub fn bind_vertex_buffer(&self, buffer: &Buffer) {
        // SAFETY: recording state; the buffer outlives the submission.
        unsafe {
            self.device
                .cmd_bind_vertex_buffers(self.raw, 0, &[buffer.raw], &[0])
        };
    }

    pub fn bind_index_buffer(&self, buffer: &Buffer, offset: u64) {
        // SAFETY: recording state; u32 indices.
        unsafe {
            self.device
                .cmd_bind_index_buffer(self.raw, buffer.raw, offset, vk::IndexType::UINT32)
        };
    }

    pub fn draw(&self, vertices: u32) {
        // SAFETY: recording state inside a rendering.
        unsafe { self.device.cmd_draw(self.raw, vertices, 1, 0, 0) };
    }

    /// An indexed draw; `instance` becomes gl_InstanceIndex (the object's index).
    pub fn draw_indexed(&self, count: u32, first: u32, vertex_offset: i32, instance: u32) {
        // SAFETY: recording state inside a rendering; indices lie within the bound buffers.
        unsafe {
            self.device
                .cmd_draw_indexed(self.raw, count, 1, first, vertex_offset, instance)
        };
    }
}

/// A command pool + buffer + fence, reused frame after frame.
pub struct Recorder {
    ctx: Context,
    pool: vk::CommandPool,
    buffer: vk::CommandBuffer,
    fence: vk::Fence,
}

impl Recorder {
    pub fn new(ctx: &Context, name: &str) -> Result<Recorder> {
        let device = ctx.device();
        let info = vk::CommandPoolCreateInfo::default()
            .queue_family_index(ctx.shared.queue_family)
            .flags(vk::CommandPoolCreateFlags::TRANSIENT);
        // SAFETY: valid create infos on a live device; destroyed in Drop.
        unsafe {
            let pool = check(
                "vkCreateCommandPool",
                device.create_command_pool(&info, None),
            )?;
            let alloc = vk::CommandBufferAllocateInfo::default()
                .command_pool(pool)
                .level(vk::CommandBufferLevel::PRIMARY)
                .command_buffer_count(1);
            let buffer = match device.allocate_command_buffers(&alloc) {
                Ok(b) => b[0],
                Err(e) => {
                    device.destroy_command_pool(pool, None);
                    return check("vkAllocateCommandBuffers", Err(e));
                }
            };
            let fence = match device.create_fence(&vk::FenceCreateInfo::default(), None) {
                Ok(f) => f,
                Err(e) => {
                    device.destroy_command_pool(pool, None);
                    return check("vkCreateFence", Err(e));
                }
            };
            ctx.name(pool, &format!("{name} pool"));
            ctx.name(buffer, name);
            ctx.name(fence, &format!("{name} fence"));
            Ok(Recorder {
                ctx: ctx.clone(),
                pool,
                buffer,
                fence,
            })
        }
    }

    /// Records with `f`, submits, and waits for the GPU to finish.
    pub fn submit_and_wait<R>(&mut self, f: impl FnOnce(&Cmd) -> R) -> Result<R> {
        let device = self.ctx.device();
        // SAFETY: the previous submission was waited for, so the pool is idle.
        unsafe {
            check(
                "vkResetCommandPool",
                device.reset_command_pool(self.pool, vk::CommandPoolResetFlags::empty()),
            )?;
            let begin = vk::CommandBufferBeginInfo::default()
                .flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT);
            check(
                "vkBeginCommandBuffer",
                device.begin_command_buffer(self.buffer, &begin),
            )?;
        }
        let out = f(&Cmd {
            device,
            raw: self.buffer,
        });
        // SAFETY: recording ends here; the fence is unsignalled (reset after each wait).
        unsafe {
            check("vkEndCommandBuffer", device.end_command_buffer(self.buffer))?;
            let buffers = [vk::CommandBufferSubmitInfo::default().command_buffer(self.buffer)];
            let submit = vk::SubmitInfo2::default().command_buffer_infos(&buffers);
            check(
                "vkQueueSubmit2",
                device.queue_submit2(self.ctx.shared.queue, &[submit], self.fence),
            )?;
            check(
                "vkWaitForFences",
                device.wait_for_fences(&[self.fence], true, u64::MAX),
            )?;
            check("vkResetFences", device.reset_fences(&[self.fence]))?;
        }
        Ok(out)
    }
}

impl Drop for Recorder {
    fn drop(&mut self) {
        // SAFETY: submit_and_wait always waits, so nothing is pending.
        unsafe {
            self.ctx.device().destroy_fence(self.fence, None);
            self.ctx.device().destroy_command_pool(self.pool, None);
        }
    }
}

impl Context {
    /// Records setup work, submits it and waits.
    pub fn one_shot<R>(&self, f: impl FnOnce(&Cmd) -> R) -> Result<R> {
        Recorder::new(self, "one-shot")?.submit_and_wait(f)
    }
}

/// A rendering attachment; `clear` is used when `load` is CLEAR.
pub fn attachment(
    view: vk::ImageView,
    layout: vk::ImageLayout,
    load: vk::AttachmentLoadOp,
    store: vk::AttachmentStoreOp,
    clear: vk::ClearValue,
) -> vk::RenderingAttachmentInfo<'static> {
    vk::RenderingAttachmentInfo::default()
        .image_view(view)
        .image_layout(layout)
        .load_op(load)
        .store_op(store)
        .clear_value(clear)
}
