//! A window's Vulkan surface, made from raw-window-handle's display and window handles
//! (written out for Xlib, XCB and Wayland rather than through ash-window: three calls).
//! The context must have been made with `ContextOptions::presentation`.

use super::context::Shared;
use super::{check, Context};
use crate::{Error, Result};
use ash::vk;
use raw_window_handle::{RawDisplayHandle, RawWindowHandle};
use std::sync::Arc;

/// The instance extensions a surface of some window system needs, besides VK_KHR_surface:
/// every one the loader offers is enabled, so any of these windows can be presented to.
pub(crate) const PLATFORM_SURFACE_EXTENSIONS: [&std::ffi::CStr; 3] = [
    ash::khr::xlib_surface::NAME,
    ash::khr::xcb_surface::NAME,
    ash::khr::wayland_surface::NAME,
];

pub struct Surface {
    /// Keeps the instance alive until the surface is destroyed.
    _shared: Arc<Shared>,
    pub(crate) loader: ash::khr::surface::Instance,
    pub(crate) raw: vk::SurfaceKHR,
}

impl Surface {
    /// # Safety
    ///
    /// `display` and `window` are valid handles of a live window that outlives the surface
    /// (and every swapchain made on it).
    pub unsafe fn new(
        ctx: &Context,
        display: RawDisplayHandle,
        window: RawWindowHandle,
    ) -> Result<Surface> {
        let s = &ctx.shared;
        if !s.presentation {
            return Err(Error::Unsupported(
                "the Vulkan context was made without presentation (ContextOptions::presentation)"
                    .into(),
            ));
        }
        let unsupported = |what: &str| {
            Err(Error::Unsupported(format!(
                "cannot make a Vulkan surface for this window: {what}"
            )))
        };
        // SAFETY: the handles are valid (the caller's duty) and the extension of each
        // window system was enabled when the loader offered it; a missing one fails the
        // create call, which is reported.
        let raw = unsafe {
            match (display, window) {
                (RawDisplayHandle::Xlib(d), RawWindowHandle::Xlib(w)) => {
                    let Some(dpy) = d.display else {
                        return unsupported("an Xlib display without a connection");
                    };
                    let info = vk::XlibSurfaceCreateInfoKHR::default()
                        .dpy(dpy.as_ptr().cast())
                        .window(w.window);
                    ash::khr::xlib_surface::Instance::new(&s.entry, &s.instance)
                        .create_xlib_surface(&info, None)
                }
                (RawDisplayHandle::Xcb(d), RawWindowHandle::Xcb(w)) => {
                    let Some(connection) = d.connection else {
                        return unsupported("an XCB display without a connection");
                    };
                    let info = vk::XcbSurfaceCreateInfoKHR::default()
                        .connection(connection.as_ptr())
                        .window(w.window.get());
                    ash::khr::xcb_surface::Instance::new(&s.entry, &s.instance)
                        .create_xcb_surface(&info, None)
                }
                (RawDisplayHandle::Wayland(d), RawWindowHandle::Wayland(w)) => {
                    let info = vk::WaylandSurfaceCreateInfoKHR::default()
                        .display(d.display.as_ptr())
                        .surface(w.surface.as_ptr());
                    ash::khr::wayland_surface::Instance::new(&s.entry, &s.instance)
                        .create_wayland_surface(&info, None)
                }
                (d, w) => return unsupported(&format!("{d:?} / {w:?} (X11 and Wayland only)")),
            }
        };
        let raw = check("vkCreate*SurfaceKHR", raw)?;
        let loader = ash::khr::surface::Instance::new(&s.entry, &s.instance);
        let surface = Surface {
            _shared: s.clone(),
            loader,
            raw,
        };
        // SAFETY: a query on the live physical device and surface.
        let supported = unsafe {
            surface
                .loader
                .get_physical_device_surface_support(s.physical, s.queue_family, raw)
        };
        match check("vkGetPhysicalDeviceSurfaceSupportKHR", supported)? {
            true => Ok(surface),
            false => Err(Error::Unsupported(
                "the device's queue cannot present to this window".into(),
            )),
        }
    }
}

impl Drop for Surface {
    fn drop(&mut self) {
        // SAFETY: every swapchain on it is gone (they hold an Arc of the surface).
        unsafe { self.loader.destroy_surface(self.raw, None) };
    }
}
