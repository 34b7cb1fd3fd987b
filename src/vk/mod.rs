//! The Vulkan layer: the only module whose signatures name `ash` types. Everything
//! else in senka asks it for resources described as values (`ImageDesc`, `BufferDesc`,
//! `PipelineDesc`) and records commands through [`Cmd`].
//!
//! Ownership frees: every resource holds an `Arc` of the device it came from and
//! destroys itself on drop; the device outlives them all.

mod commands;
mod context;
mod debug;
mod descriptor;
mod image;
mod live;
mod memory;
mod pipeline;
mod pipeline_cache;
mod query;
mod surface;
mod swapchain;

pub use ash::vk as raw;

/// The stages every descriptor binding and push constant is visible to: the geometry stage
/// reads lights and materials for flat shading's per-triangle terms.
const SHADER_STAGES: ash::vk::ShaderStageFlags = ash::vk::ShaderStageFlags::from_raw(
    ash::vk::ShaderStageFlags::VERTEX.as_raw()
        | ash::vk::ShaderStageFlags::GEOMETRY.as_raw()
        | ash::vk::ShaderStageFlags::FRAGMENT.as_raw(),
);
pub use crate::plan::Blend;
#[cfg(feature = "fault-injection")]
pub use commands::{fail_next_submission, strip_barriers_for_negative_control};
pub use commands::{Attachment, Cmd, Contents, ImageUse, Load, Recorder, Rendering};
pub use context::{Context, ContextOptions, DeviceInfo};
pub use debug::ValidationLog;
pub use descriptor::{Binding, DescriptorPool, DescriptorSet, DescriptorSetLayout};
pub use image::{formats, Format, Image, ImageDesc, Sampler, SamplerDesc};
pub use live::Live;
pub use memory::{Buffer, BufferDesc};
pub use pipeline::{ColorTarget, Pipeline, PipelineDesc, PipelineLayout, PUSH_CONSTANT_BYTES};
pub use pipeline_cache::{
    check_header, CacheIdentity, PipelineCacheDir, HEADER_BYTES, PIPELINE_CACHE_ENV,
};
pub use query::Timestamps;
pub use surface::Surface;
pub use swapchain::{Acquired, PresentMode, Semaphore, Swapchain};

use crate::Error;

/// Maps a Vulkan result to senka's error, naming the call that failed.
pub(crate) fn check<T>(call: &'static str, r: Result<T, raw::Result>) -> crate::Result<T> {
    r.map_err(|code| match code {
        raw::Result::ERROR_DEVICE_LOST => Error::DeviceLost,
        raw::Result::ERROR_OUT_OF_DEVICE_MEMORY | raw::Result::ERROR_OUT_OF_HOST_MEMORY => {
            Error::OutOfMemory(call.to_string())
        }
        code => Error::Vulkan {
            call,
            code: format!("{code:?}"),
        },
    })
}
