//! The validation layer's messenger and debug names for every GPU object.

use super::Context;
use crate::Result;
use ash::vk;
use std::ffi::{c_void, CStr, CString};
use std::sync::{Arc, Mutex};

/// Collects validation warnings and errors; tests fail when any arrived.
pub(crate) struct Messenger {
    loader: ash::ext::debug_utils::Instance,
    raw: vk::DebugUtilsMessengerEXT,
    // In an Arc so the pointer handed to the layer stays put, and so that a
    // [`ValidationLog`] can read what the layer says while the device is destroyed (its
    // report of objects still alive), after the context is gone.
    messages: Arc<Mutex<Vec<String>>>,
}

/// The validation messages of one context, readable after the context was dropped.
#[derive(Clone)]
pub struct ValidationLog {
    messages: Arc<Mutex<Vec<String>>>,
}

impl ValidationLog {
    /// The messages collected since the last call.
    pub fn take(&self) -> Vec<String> {
        std::mem::take(&mut *self.messages.lock().unwrap_or_else(|p| p.into_inner()))
    }
}

impl Messenger {
    pub fn new(entry: &ash::Entry, instance: &ash::Instance) -> Result<Messenger> {
        let loader = ash::ext::debug_utils::Instance::new(entry, instance);
        let messages: Arc<Mutex<Vec<String>>> = Arc::default();
        let info = vk::DebugUtilsMessengerCreateInfoEXT::default()
            .message_severity(
                vk::DebugUtilsMessageSeverityFlagsEXT::WARNING
                    | vk::DebugUtilsMessageSeverityFlagsEXT::ERROR,
            )
            .message_type(
                vk::DebugUtilsMessageTypeFlagsEXT::VALIDATION
                    | vk::DebugUtilsMessageTypeFlagsEXT::GENERAL,
            )
            .pfn_user_callback(Some(callback))
            .user_data(Arc::as_ptr(&messages) as *mut c_void);
        // SAFETY: `messages` lives in an Arc held by the returned Messenger, which destroys
        // the messenger before its reference goes.
        let raw = super::check("vkCreateDebugUtilsMessengerEXT", unsafe {
            loader.create_debug_utils_messenger(&info, None)
        })?;
        Ok(Messenger {
            loader,
            raw,
            messages,
        })
    }

    pub fn take(&self) -> Vec<String> {
        self.log().take()
    }

    pub fn log(&self) -> ValidationLog {
        ValidationLog {
            messages: self.messages.clone(),
        }
    }
}

impl Drop for Messenger {
    fn drop(&mut self) {
        // SAFETY: created from this loader; no callback can run after destruction.
        unsafe { self.loader.destroy_debug_utils_messenger(self.raw, None) };
    }
}

unsafe extern "system" fn callback(
    severity: vk::DebugUtilsMessageSeverityFlagsEXT,
    types: vk::DebugUtilsMessageTypeFlagsEXT,
    data: *const vk::DebugUtilsMessengerCallbackDataEXT<'_>,
    user: *mut c_void,
) -> vk::Bool32 {
    // SAFETY: the layer passes valid callback data; `user` is the Mutex of Messenger::new's
    // Arc, alive until the messenger is destroyed.
    let (data, messages) = unsafe { (&*data, &*(user as *const Mutex<Vec<String>>)) };
    let text = if data.p_message.is_null() {
        String::from("(no message)")
    } else {
        // SAFETY: a NUL-terminated string owned by the layer for the duration of the call.
        unsafe { CStr::from_ptr(data.p_message) }
            .to_string_lossy()
            .into_owned()
    };
    if types == vk::DebugUtilsMessageTypeFlagsEXT::GENERAL && crate::driver_notes::is_known(&text) {
        log::debug!("driver note: {text}");
        return vk::FALSE;
    }
    log::warn!("vulkan {severity:?}: {text}");
    if let Ok(mut m) = messages.lock() {
        m.push(format!("{severity:?} {types:?}: {text}"));
    }
    vk::FALSE
}

impl Context {
    /// Gives a GPU object a name that validation messages and GPU debuggers show.
    pub(crate) fn name<H: vk::Handle>(&self, handle: H, name: &str) {
        if let Some(utils) = &self.shared.debug_utils {
            let name = CString::new(name).unwrap_or_default();
            let info = vk::DebugUtilsObjectNameInfoEXT::default()
                .object_handle(handle)
                .object_name(&name);
            // SAFETY: the handle belongs to this device; naming is best effort.
            let _ = unsafe { utils.set_debug_utils_object_name(&info) };
        }
    }
}
