//! wgpu's instance, adapter and device: Vulkan only, pinned to a device by name, with the
//! features the shared GLSL needs (and which of them the adapter lacks, said by name).

use crate::{Error, Result};

/// What the GLSL needs beyond WebGPU: gl_PrimitiveID (flat and Gouraud read their
/// triangle), unclipped depth (shadow maps clamp casters nearer than the light's near
/// plane), gl_ClipDistance (scene.vert), push constants (the `Push` block), blending into
/// the RGBA32F HDR target (the additive lighting steps), the ash backend's depth-stencil
/// format (D32_SFLOAT_S8_UINT) for the multi-step frames, and the adapter's own format
/// capabilities (WebGPU's have no 4-sample RGBA32F).
const REQUIRED: [(wgpu::Features, &str); 7] = [
    (wgpu::Features::PRIMITIVE_INDEX, "PRIMITIVE_INDEX"),
    (wgpu::Features::DEPTH_CLIP_CONTROL, "DEPTH_CLIP_CONTROL"),
    (wgpu::Features::CLIP_DISTANCES, "CLIP_DISTANCES"),
    (wgpu::Features::IMMEDIATES, "IMMEDIATES"),
    (wgpu::Features::FLOAT32_BLENDABLE, "FLOAT32_BLENDABLE"),
    (
        wgpu::Features::DEPTH32FLOAT_STENCIL8,
        "DEPTH32FLOAT_STENCIL8",
    ),
    (
        wgpu::Features::TEXTURE_ADAPTER_SPECIFIC_FORMAT_FEATURES,
        "TEXTURE_ADAPTER_SPECIFIC_FORMAT_FEATURES",
    ),
];

/// Per-step GPU times (timestamps.rs): asked for when the adapter has them, else reported
/// by name (`WgpuRenderer::missing_features`) and the frame has no `gpu_ms`. Timestamps go
/// between the passes, on the command encoder, as the ash backend writes them between its
/// steps; an earlier version asked for them unused and then stopped asking.
const OPTIONAL: [(wgpu::Features, &str); 2] = [
    (wgpu::Features::TIMESTAMP_QUERY, "TIMESTAMP_QUERY"),
    (
        wgpu::Features::TIMESTAMP_QUERY_INSIDE_ENCODERS,
        "TIMESTAMP_QUERY_INSIDE_ENCODERS",
    ),
];

pub struct Gpu {
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    pub name: String,
    /// The optional features (timestamps) the adapter lacks, by name.
    pub missing_optional: Vec<&'static str>,
    /// Whether the device takes timestamps (every optional feature was there).
    pub timestamps: bool,
}

/// `passthrough`: `Features::PASSTHROUGH_SHADERS` too (`ShaderPath::Passthrough`), a
/// missing feature by name when the adapter lacks it.
/// `device`: part of an adapter's name (`llvmpipe`, any case), or the first Vulkan adapter.
/// `validation`: the Vulkan validation layer on, and `InstanceFlags::DEBUG` with it:
/// wgpu-hal installs its debug messenger (which logs the layer's messages through `log`,
/// where the tests collect them: tests/common/wgpu_log.rs) only with DEBUG; with
/// VALIDATION alone the layer prints to stdout and nothing can fail a test.
pub fn open(device: Option<&str>, validation: bool, passthrough: bool) -> Result<Gpu> {
    // The instance enables VK_KHR_wayland_surface: libwayland's complaint about a missing
    // compositor goes to the log, not stderr (wayland_log.rs).
    crate::wayland_log::route();
    let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
    desc.backends = wgpu::Backends::VULKAN;
    desc.flags = match validation {
        true => wgpu::InstanceFlags::VALIDATION | wgpu::InstanceFlags::DEBUG,
        false => wgpu::InstanceFlags::empty(),
    };
    let instance = wgpu::Instance::new(desc);
    let adapters = pollster::block_on(instance.enumerate_adapters(wgpu::Backends::VULKAN));
    let names: Vec<String> = adapters.iter().map(|a| a.get_info().name).collect();
    let adapter = adapters
        .into_iter()
        .find(|a| {
            device.is_none_or(|d| a.get_info().name.to_lowercase().contains(&d.to_lowercase()))
        })
        .ok_or_else(|| match device {
            Some(d) => Error::DeviceNotFound {
                wanted: d.into(),
                available: names.clone(),
            },
            None => Error::NoDevice("wgpu found no Vulkan adapter".into()),
        })?;
    let has = adapter.features();
    let passthrough =
        passthrough.then_some((wgpu::Features::PASSTHROUGH_SHADERS, "PASSTHROUGH_SHADERS"));
    let missing: Vec<&str> = REQUIRED
        .iter()
        .chain(passthrough.iter())
        .filter(|(f, _)| !has.contains(*f))
        .map(|(_, n)| *n)
        .collect();
    if !missing.is_empty() {
        return Err(Error::MissingFeature(format!(
            "the wgpu features {} (the wgpu backend's shaders need them)",
            missing.join(", ")
        )));
    }
    let missing_optional: Vec<&str> = OPTIONAL
        .iter()
        .filter(|(f, _)| !has.contains(*f))
        .map(|(_, n)| *n)
        .collect();
    let timestamps = missing_optional.is_empty();
    let optional = match timestamps {
        true => OPTIONAL
            .iter()
            .fold(wgpu::Features::empty(), |a, (f, _)| a | *f),
        false => wgpu::Features::empty(),
    };
    let required = REQUIRED
        .iter()
        .chain(passthrough.iter())
        .fold(wgpu::Features::empty(), |a, (f, _)| a | *f);
    let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
        label: Some("senka wgpu device"),
        required_features: required | optional,
        // The adapter's own limits: the Push block needs immediates, the lights' block 12 KiB.
        required_limits: adapter.limits(),
        experimental_features: wgpu::ExperimentalFeatures::disabled(),
        memory_hints: wgpu::MemoryHints::Performance,
        trace: wgpu::Trace::Off,
    }))
    .map_err(|e| Error::NoDevice(format!("wgpu: {e}")))?;
    Ok(Gpu {
        device,
        queue,
        name: adapter.get_info().name,
        missing_optional,
        timestamps,
    })
}
