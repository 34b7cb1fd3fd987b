//! libwayland-client's own messages, through senka's logger instead of straight to stderr.
//!
//! Mesa's device-selection layer (`VK_LAYER_MESA_device_select`, an implicit Vulkan layer)
//! asks the Wayland compositor which GPU it uses whenever an instance enables
//! `VK_KHR_wayland_surface`: wgpu's instance always does, and so does the viewer's. Without
//! a compositor, libwayland-client prints `error: XDG_RUNTIME_DIR is invalid or not set in
//! the environment.` on every such run, twice, although nothing is wrong: the layer goes
//! on to pick the device as it would have anyway, and the render exits 0 (issue 29, item 22).
//!
//! [`route`] gives libwayland-client a log handler (`wl_log_set_handler_client`, its own
//! hook for exactly this) that hands each line to the `log` crate: the missing runtime
//! directory at debug level (seen with `RUST_LOG=debug`), anything else it says as a
//! warning. The library is looked up by name and only where it is installed; nothing is
//! set in the environment.

/// Routes libwayland-client's messages into `log`, once per process; a no-op where the
/// library is not installed, or on targets whose `va_list` is not passed as a pointer.
pub fn route() {
    #[cfg(all(
        target_os = "linux",
        any(target_arch = "x86_64", target_arch = "aarch64")
    ))]
    {
        static ONCE: std::sync::Once = std::sync::Once::new();
        ONCE.call_once(imp::install);
    }
}

#[cfg(all(
    target_os = "linux",
    any(target_arch = "x86_64", target_arch = "aarch64")
))]
mod imp {
    use std::ffi::{c_char, c_int, c_void, CStr};

    /// libwayland's `wl_log_func_t`: `void (*)(const char *fmt, va_list args)`. On x86-64
    /// (an array type) and AArch64 (a 32-byte struct, passed by reference) a `va_list`
    /// argument arrives as a pointer, which is what `vsnprintf` takes in its place too.
    type Handler = unsafe extern "C" fn(*const c_char, *mut c_void);

    extern "C" {
        fn vsnprintf(buf: *mut c_char, size: usize, fmt: *const c_char, args: *mut c_void)
            -> c_int;
    }

    /// # Safety
    /// Called by libwayland-client with a printf format and its arguments.
    unsafe extern "C" fn handler(fmt: *const c_char, args: *mut c_void) {
        let mut buf = [0 as c_char; 1024];
        // SAFETY: `buf` holds `buf.len()` bytes and vsnprintf writes at most that many,
        // NUL included; `fmt` and `args` are libwayland's, used once, as it passes them.
        let n = unsafe { vsnprintf(buf.as_mut_ptr(), buf.len(), fmt, args) };
        if n < 0 {
            return;
        }
        // SAFETY: vsnprintf NUL-terminated `buf`.
        let text = unsafe { CStr::from_ptr(buf.as_ptr()) }.to_string_lossy();
        let line = text.trim_end();
        if line.contains("XDG_RUNTIME_DIR") {
            log::debug!("libwayland-client: {line} (no Wayland compositor; nothing is wrong)");
        } else {
            log::warn!("libwayland-client: {line}");
        }
    }

    pub(super) fn install() {
        // SAFETY: dlopen and dlsym with NUL-terminated names; the library stays loaded for
        // the life of the process (its handle is never closed), so the handler it keeps is
        // never called after it is unloaded. `wl_log_set_handler_client` has the type
        // `void (*)(wl_log_func_t)` in every libwayland-client since 1.0.
        unsafe {
            let lib = libc::dlopen(
                c"libwayland-client.so.0".as_ptr(),
                libc::RTLD_NOW | libc::RTLD_LOCAL,
            );
            if lib.is_null() {
                return;
            }
            let set = libc::dlsym(lib, c"wl_log_set_handler_client".as_ptr());
            if set.is_null() {
                return;
            }
            let set: unsafe extern "C" fn(Handler) = std::mem::transmute(set);
            set(handler);
        }
    }
}
