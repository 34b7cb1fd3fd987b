//! [`Recorder`]: a command buffer with its own fence, recorded through [`Cmd`], submitted,
//! and waited for only when its results are needed or it is to be recorded again.

use super::Cmd;
use crate::vk::{check, live::Kind, Context, Semaphore};
use crate::Result;
use ash::vk;

/// A command pool and buffer with their fence: recorded, submitted, and waited for when
/// its results are needed or it is to be recorded again.
pub struct Recorder {
    ctx: Context,
    pool: vk::CommandPool,
    buffer: vk::CommandBuffer,
    fence: vk::Fence,
    /// A submission not yet waited for.
    pending: bool,
    /// The buffer holds a recording: the pool is reset before the next one.
    recorded: bool,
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
            ctx.shared.created(Kind::CommandPool);
            let alloc = vk::CommandBufferAllocateInfo::default()
                .command_pool(pool)
                .level(vk::CommandBufferLevel::PRIMARY)
                .command_buffer_count(1);
            let buffer = match device.allocate_command_buffers(&alloc) {
                Ok(b) => b[0],
                Err(e) => {
                    device.destroy_command_pool(pool, None);
                    ctx.shared.destroyed(Kind::CommandPool);
                    return check("vkAllocateCommandBuffers", Err(e));
                }
            };
            let fence = match device.create_fence(&vk::FenceCreateInfo::default(), None) {
                Ok(f) => f,
                Err(e) => {
                    device.destroy_command_pool(pool, None);
                    ctx.shared.destroyed(Kind::CommandPool);
                    return check("vkCreateFence", Err(e));
                }
            };
            ctx.shared.created(Kind::Fence);
            ctx.name(pool, &format!("{name} pool"));
            ctx.name(buffer, name);
            ctx.name(fence, &format!("{name} fence"));
            Ok(Recorder {
                ctx: ctx.clone(),
                pool,
                buffer,
                fence,
                pending: false,
                recorded: false,
            })
        }
    }

    /// Waits for the last submission, if any is pending, and resets the pool: what the
    /// recording holds is released as soon as the GPU is done with it, with the rest of the
    /// frame's resources (a driver that allocates each recorded command, as lavapipe does,
    /// frees them all here), and the next recording starts on an empty buffer.
    pub fn wait(&mut self) -> Result<()> {
        let device = self.ctx.device();
        if self.pending {
            // SAFETY: the fence belongs to this device and was submitted with the buffer.
            unsafe {
                check(
                    "vkWaitForFences",
                    device.wait_for_fences(&[self.fence], true, u64::MAX),
                )?;
                check("vkResetFences", device.reset_fences(&[self.fence]))?;
            }
            self.pending = false;
        }
        if self.recorded {
            // SAFETY: nothing is pending (waited for above, or never submitted: a recording
            // that failed), so the pool is idle.
            check("vkResetCommandPool", unsafe {
                device.reset_command_pool(self.pool, vk::CommandPoolResetFlags::empty())
            })?;
            self.recorded = false;
        }
        Ok(())
    }

    /// Whether a submission is pending (not yet waited for).
    pub fn is_pending(&self) -> bool {
        self.pending
    }

    /// Records with `f` and submits, without waiting. Waits first for the previous
    /// submission, whose command buffer this one reuses.
    ///
    /// # Safety
    ///
    /// Every object `f` records (images, buffers, pipelines, layouts, descriptor sets and
    /// what those sets point at) stays alive, and is not written by the CPU where the GPU
    /// reads it, until this recorder's submission has finished: until [`Recorder::wait`]
    /// returns, the next `submit` on this recorder waits for it, or the recorder is
    /// dropped (which waits). Nothing in a `&Image` or `&Buffer` ties the object to the
    /// fence, so the caller must: the renderer keeps an `Arc` of every shared resource in
    /// the frame slot, released only after the slot's wait (`render/frames.rs`).
    pub unsafe fn submit<R>(&mut self, f: impl FnOnce(&Cmd) -> R) -> Result<R> {
        // SAFETY: the caller's duty is this call's.
        unsafe { self.submit_synced(None, |cmd| Ok(f(cmd))) }
    }

    /// [`Recorder::submit`], the commands waiting for `sync.wait` before they write colour
    /// attachments and signalling `sync.signal` when done (a swapchain image's acquire and
    /// present). A recording `f` fails (an error, with a rendering left open or not) is
    /// ended and not submitted. Only a submission that succeeds moves the uses of the
    /// images it recorded ([`Cmd::image_use`]): after a failure each still holds what the
    /// device last did.
    ///
    /// # Safety
    ///
    /// As [`Recorder::submit`]; the semaphores too stay alive until the submission is done.
    pub unsafe fn submit_synced<R>(
        &mut self,
        sync: Option<(&Semaphore, &Semaphore)>,
        f: impl FnOnce(&Cmd) -> Result<R>,
    ) -> Result<R> {
        self.wait()?;
        let device = self.ctx.device();
        // SAFETY: the previous submission was waited for and the pool reset (`wait`), so
        // the buffer is in the initial state.
        unsafe {
            let begin = vk::CommandBufferBeginInfo::default()
                .flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT);
            check(
                "vkBeginCommandBuffer",
                device.begin_command_buffer(self.buffer, &begin),
            )?;
        }
        self.recorded = true;
        let cmd = Cmd::new(device, self.buffer);
        let out = match f(&cmd) {
            Ok(out) => out,
            Err(e) => {
                if cmd.rendering.borrow().is_some() {
                    cmd.end_rendering();
                }
                // SAFETY: the buffer is recording; it is not submitted, and the next
                // `wait` resets its pool.
                let _ = unsafe { device.end_command_buffer(self.buffer) };
                return Err(e);
            }
        };
        assert!(
            cmd.rendering.borrow().is_none(),
            "a recording ended inside a rendering"
        );
        // SAFETY: recording ends here; the fence is unsignalled (reset after each wait).
        unsafe {
            check("vkEndCommandBuffer", device.end_command_buffer(self.buffer))?;
            injected_submission_fault()?;
            let buffers = [vk::CommandBufferSubmitInfo::default().command_buffer(self.buffer)];
            let waits: Vec<_> = sync
                .iter()
                .map(|(w, _)| {
                    vk::SemaphoreSubmitInfo::default()
                        .semaphore(w.raw)
                        .stage_mask(vk::PipelineStageFlags2::COLOR_ATTACHMENT_OUTPUT)
                })
                .collect();
            let signals: Vec<_> = sync
                .iter()
                .map(|(_, s)| {
                    vk::SemaphoreSubmitInfo::default()
                        .semaphore(s.raw)
                        .stage_mask(vk::PipelineStageFlags2::ALL_COMMANDS)
                })
                .collect();
            let submit = vk::SubmitInfo2::default()
                .command_buffer_infos(&buffers)
                .wait_semaphore_infos(&waits)
                .signal_semaphore_infos(&signals);
            check(
                "vkQueueSubmit2",
                device.queue_submit2(self.ctx.shared.queue, &[submit], self.fence),
            )?;
        }
        self.pending = true;
        cmd.commit();
        Ok(out)
    }

    /// Records with `f`, submits, and waits for the GPU to finish.
    ///
    /// # Safety
    ///
    /// Every object `f` records stays alive until this call returns: in particular none
    /// is created and dropped inside `f` (borrowing it from outside `f` is enough).
    pub unsafe fn submit_and_wait<R>(&mut self, f: impl FnOnce(&Cmd) -> R) -> Result<R> {
        // SAFETY: this call waits before it returns, so the caller's duty covers submit's.
        let out = unsafe { self.submit(f) }?;
        self.wait()?;
        Ok(out)
    }
}

/// A failed submission injected on purpose (tests/failed_submission.rs): the next
/// submission fails after its recording has ended, as a `vkQueueSubmit2` error would.
#[cfg(feature = "fault-injection")]
static FAIL_NEXT_SUBMISSION: std::sync::atomic::AtomicBool =
    std::sync::atomic::AtomicBool::new(false);

/// Makes the next submission of any recorder fail (a test's negative control only).
#[cfg(feature = "fault-injection")]
#[doc(hidden)]
pub fn fail_next_submission() {
    FAIL_NEXT_SUBMISSION.store(true, std::sync::atomic::Ordering::SeqCst);
}

#[cfg(feature = "fault-injection")]
fn injected_submission_fault() -> Result<()> {
    match FAIL_NEXT_SUBMISSION.swap(false, std::sync::atomic::Ordering::SeqCst) {
        true => Err(crate::Error::Vulkan {
            call: "vkQueueSubmit2",
            code: "a fault injected by fail_next_submission".into(),
        }),
        false => Ok(()),
    }
}

/// Nothing is injected without the `fault-injection` feature.
#[cfg(not(feature = "fault-injection"))]
fn injected_submission_fault() -> Result<()> {
    Ok(())
}

impl Drop for Recorder {
    fn drop(&mut self) {
        // A pending submission still reads the buffer: wait for it (errors mean the device
        // is lost, when nothing runs any more).
        let _ = self.wait();
        // SAFETY: nothing is pending, so the pool and fence are idle.
        unsafe {
            self.ctx.device().destroy_fence(self.fence, None);
            self.ctx.device().destroy_command_pool(self.pool, None);
        }
        self.ctx.shared.destroyed(Kind::Fence);
        self.ctx.shared.destroyed(Kind::CommandPool);
    }
}

impl Context {
    /// Records setup work, submits it and waits.
    ///
    /// # Safety
    ///
    /// As [`Recorder::submit_and_wait`]: what `f` records stays alive until this returns.
    pub unsafe fn one_shot<R>(&self, f: impl FnOnce(&Cmd) -> R) -> Result<R> {
        // SAFETY: the caller's duty is submit_and_wait's.
        unsafe { Recorder::new(self, "one-shot")?.submit_and_wait(f) }
    }
}
