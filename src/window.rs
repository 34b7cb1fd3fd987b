//! Frames in a window: any window that gives raw-window-handle's display and window
//! handles (winit's, SDL's, a toolkit's) gets a surface and a swapchain, and each
//! [`WindowFrames::draw`] renders one frame of a scene into it and presents it. Resizes,
//! minimising (no area: nothing drawn), out-of-date and suboptimal swapchains are handled
//! here; frames in flight are the renderer's (`render::FRAMES_IN_FLIGHT`), each with its
//! own acquire semaphore.
//!
//! ```no_run
//! # fn f(window: &impl raw_window_handle::HasWindowHandle, display: &impl raw_window_handle::HasDisplayHandle,
//! #      scene: &senka::scene::Scene) -> senka::Result<()> {
//! use senka::render::{Renderer, RenderOptions};
//! use senka::vk::{Context, ContextOptions, PresentMode};
//! let ctx = Context::new(&ContextOptions { presentation: true, ..Default::default() })?;
//! let mut renderer = Renderer::new(&ctx)?;
//! let mut prepared = renderer.prepare(scene)?;
//! let (d, w) = (display.display_handle().unwrap().as_raw(), window.window_handle().unwrap().as_raw());
//! // SAFETY: the window outlives `frames`.
//! let mut frames = unsafe { senka::window::WindowFrames::new(&ctx, d, w, (640, 480), PresentMode::Fifo)? };
//! frames.draw(&mut renderer, &mut prepared, scene, &RenderOptions::default(), false)?;
//! # Ok(()) }
//! ```

use crate::render::FRAMES_IN_FLIGHT;
use crate::render::{FrameTicket, PreparedScene, Presentation, RenderOptions, Renderer};
use crate::scene::Scene;
use crate::vk::{Acquired, Context, PresentMode, Semaphore, Surface, Swapchain};
use crate::Result;
use raw_window_handle::{RawDisplayHandle, RawWindowHandle};
use std::sync::Arc;

/// A window's surface, swapchain and acquire semaphores. Dropping it waits for the device
/// (frames in flight draw into its images, presents wait on its semaphores).
pub struct WindowFrames {
    ctx: Context,
    // Before the surface: a swapchain goes first.
    swapchain: Option<Swapchain>,
    surface: Arc<Surface>,
    /// Per renderer slot: signalled when the slot's acquired image may be drawn.
    acquired: Vec<Semaphore>,
    mode: PresentMode,
    /// The window's inner size, as last told.
    size: (u32, u32),
    /// The swapchain no longer matches the window (resized, out of date, suboptimal).
    stale: bool,
    /// Swapchains made so far (the first one included).
    pub swapchain_builds: u64,
}

impl Drop for WindowFrames {
    fn drop(&mut self) {
        // Errors mean the device is lost, when nothing runs any more.
        let _ = self.ctx.wait_idle();
    }
}

impl WindowFrames {
    /// # Safety
    ///
    /// `display` and `window` are valid handles of a window that outlives the result.
    pub unsafe fn new(
        ctx: &Context,
        display: RawDisplayHandle,
        window: RawWindowHandle,
        size: (u32, u32),
        mode: PresentMode,
    ) -> Result<WindowFrames> {
        // SAFETY: the caller's duty.
        let surface = Arc::new(unsafe { Surface::new(ctx, display, window) }?);
        let acquired = (0..FRAMES_IN_FLIGHT)
            .map(|i| Semaphore::new(ctx, &format!("slot {i} image acquired")))
            .collect::<Result<_>>()?;
        Ok(WindowFrames {
            ctx: ctx.clone(),
            swapchain: None,
            surface,
            acquired,
            mode,
            size,
            stale: true,
            swapchain_builds: 0,
        })
    }

    /// The window's new inner size: the swapchain is rebuilt before the next frame.
    pub fn resize(&mut self, width: u32, height: u32) {
        if (width, height) != self.size {
            self.size = (width, height);
            self.stale = true;
        }
    }

    /// The swapchain's current size, format and present mode, once one exists.
    pub fn swapchain(&self) -> Option<&Swapchain> {
        self.swapchain.as_ref()
    }

    /// Renders one frame of `scene` at the swapchain's size and presents it; `None` when
    /// nothing could be drawn (the window has no area, or its swapchain just went out of
    /// date: the next call rebuilds it). With `screenshot` the presented image is read back
    /// (`Renderer::finish` of the ticket gives its pixels).
    pub fn draw(
        &mut self,
        renderer: &mut Renderer,
        prepared: &mut PreparedScene,
        scene: &Scene,
        options: &RenderOptions,
        screenshot: bool,
    ) -> Result<Option<FrameTicket>> {
        if self.stale || self.swapchain.is_none() {
            // Frames in flight may still draw into the old images, and their presents
            // still wait on the old semaphores.
            renderer.wait_idle()?;
            self.ctx.wait_idle()?;
            let old = self.swapchain.take();
            self.swapchain =
                Swapchain::new(&self.ctx, &self.surface, self.size, self.mode, old.as_ref())?;
            drop(old);
            self.swapchain_builds += self.swapchain.is_some() as u64;
            self.stale = false;
        }
        let Some(swapchain) = &self.swapchain else {
            return Ok(None);
        };
        if screenshot && !swapchain.readable() {
            log::warn!("this surface's images cannot be copied: no screenshot");
        }
        let mut sized = scene.clone();
        sized.render.width = swapchain.width;
        sized.render.height = swapchain.height;
        let slot = renderer.next_slot();
        renderer.wait_for_next_slot()?;
        let acquired = &self.acquired[slot];
        let index = match swapchain.acquire(acquired)? {
            Acquired::Image { index, suboptimal } => {
                self.stale |= suboptimal;
                index
            }
            Acquired::OutOfDate => {
                self.stale = true;
                return Ok(None);
            }
        };
        let ticket = renderer.submit_presenting(
            prepared,
            &sized,
            options,
            Presentation {
                swapchain,
                index,
                acquired,
                screenshot: screenshot && swapchain.readable(),
            },
        )?;
        self.stale |= !swapchain.present(index)?;
        Ok(Some(ticket))
    }
}
