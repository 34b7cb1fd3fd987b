//! Instance, debug messenger, physical-device choice, logical device, queue and memory
//! allocator: everything a frame needs once.

use super::live::{Counts, Kind, Live};
use super::pipeline_cache::{DiskCache, PipelineCacheDir};
use super::{check, debug::Messenger, ValidationLog};
use crate::{Error, Result};
use ash::vk;
use gpu_allocator::vulkan::{Allocator, AllocatorCreateDesc};
use std::ffi::CStr;
use std::mem::ManuallyDrop;
use std::sync::{Arc, Mutex};

#[derive(Clone, Debug, Default)]
pub struct ContextOptions {
    /// Enable VK_LAYER_KHRONOS_validation and collect its messages. Also enabled by
    /// the environment variable SENKA_VALIDATION=1.
    pub validation: bool,
    /// The device to use: an index in the loader's order (`senka info` lists them) or a
    /// name, matched case-insensitively against part of the device name (the first match
    /// wins). `None` takes the environment variable SENKA_DEVICE, and without it the best
    /// device (a discrete GPU first, lavapipe last).
    pub device: Option<String>,
    /// Window presentation: VK_KHR_surface with every window system's surface extension
    /// the loader offers, and VK_KHR_swapchain on the device (`senka view`).
    pub presentation: bool,
    /// Where the pipeline cache is kept between runs (`pipeline_cache.rs`); off by default.
    pub pipeline_cache: PipelineCacheDir,
}

/// The environment variable that picks the device when [`ContextOptions::device`] is `None`.
pub const DEVICE_ENV: &str = "SENKA_DEVICE";

/// What `senka info` prints.
#[derive(Clone, Debug)]
pub struct DeviceInfo {
    pub name: String,
    pub kind: String,
    /// The driver's name (`VkPhysicalDeviceDriverProperties::driverName`: "llvmpipe",
    /// "NVIDIA"); empty where the driver gives none.
    pub driver_name: String,
    /// The driver's version as the driver writes it (`driverInfo`: "Mesa 22.3.6 (LLVM
    /// 15.0.6)"); the raw `driverVersion` number in hex where the driver gives no text.
    pub driver: String,
    pub api_version: String,
    pub depth_stencil_format: String,
    pub timestamp_period_ns: f32,
    pub validation: bool,
    /// Every device the loader offers, `"INDEX: NAME [KIND]"`, and the index of this one.
    pub devices: Vec<String>,
    pub index: usize,
}

/// The device and what hangs off it. Dropped last: the allocator, then the device,
/// the messenger and the instance, in that order.
pub(crate) struct Shared {
    /// Keeps libvulkan loaded for as long as any handle lives.
    #[allow(dead_code)]
    pub entry: ash::Entry,
    pub instance: ash::Instance,
    pub messenger: Option<Messenger>,
    pub physical: vk::PhysicalDevice,
    pub device: ash::Device,
    pub queue: vk::Queue,
    pub queue_family: u32,
    pub allocator: ManuallyDrop<Mutex<Allocator>>,
    pub debug_utils: Option<ash::ext::debug_utils::Device>,
    pub depth_stencil_format: vk::Format,
    pub timestamp_period_ns: f32,
    pub properties: vk::PhysicalDeviceProperties,
    /// The heaps and memory types, to refuse allocations no heap can hold.
    pub memory_properties: vk::PhysicalDeviceMemoryProperties,
    /// What [`DeviceInfo::devices`] and [`DeviceInfo::index`] report.
    pub devices: Vec<String>,
    pub index: usize,
    /// Objects created through vk/ and not yet destroyed ([`Context::live`]).
    pub live: Counts,
    /// Made with `ContextOptions::presentation`: surfaces and swapchains can be made.
    pub presentation: bool,
    /// Handed to every pipeline creation; written back when the renderer or device goes.
    pub pipeline_cache: DiskCache,
}

impl Shared {
    pub fn created(&self, kind: Kind) {
        self.live.created(kind);
    }

    pub fn destroyed(&self, kind: Kind) {
        self.live.destroyed(kind);
    }
}

impl Drop for Shared {
    fn drop(&mut self) {
        // SAFETY: every resource holds an Arc<Shared>, so none is alive here and no pipeline
        // is being made through the cache; the device is idle after wait; the cache and the
        // allocator's memory belong to this device and go first.
        unsafe {
            let _ = self.device.device_wait_idle();
            self.pipeline_cache.save(&self.device);
            self.pipeline_cache.destroy(&self.device);
            ManuallyDrop::drop(&mut self.allocator);
            self.device.destroy_device(None);
            self.messenger.take();
            self.instance.destroy_instance(None);
        }
    }
}

/// A Vulkan device ready to render: cheap to clone (an `Arc`).
#[derive(Clone)]
pub struct Context {
    pub(crate) shared: Arc<Shared>,
}

const VALIDATION_LAYER: &CStr = c"VK_LAYER_KHRONOS_validation";

impl Context {
    pub fn new(options: &ContextOptions) -> Result<Context> {
        let validation =
            options.validation || std::env::var("SENKA_VALIDATION").is_ok_and(|v| v == "1");
        // SAFETY: loading the system Vulkan loader; failure is reported, not assumed.
        let entry = unsafe { ash::Entry::load() }
            .map_err(|e| Error::NoDevice(format!("cannot load libvulkan: {e}")))?;
        let (instance, names) = create_instance(&entry, validation, options.presentation)?;
        let messenger = if validation {
            Some(Messenger::new(&entry, &instance)?)
        } else {
            None
        };
        let wanted = options
            .device
            .clone()
            .or_else(|| std::env::var(DEVICE_ENV).ok())
            .filter(|w| !w.trim().is_empty());
        let chosen = choose_physical_device(&instance, wanted.as_deref()).and_then(|c| {
            let format = choose_depth_stencil_format(&instance, c.physical)?;
            let device = create_device(&instance, c.physical, c.family, options.presentation)?;
            Ok((c, format, device))
        });
        let (chosen, depth_stencil_format, device) = match chosen {
            Ok(c) => c,
            Err(e) => {
                drop(messenger);
                // SAFETY: nothing else was created from this instance.
                unsafe { instance.destroy_instance(None) };
                return Err(e);
            }
        };
        let Chosen {
            physical,
            family: queue_family,
            properties,
            devices,
            index,
        } = chosen;
        // SAFETY: queue 0 of the family was requested at device creation.
        let queue = unsafe { device.get_device_queue(queue_family, 0) };
        let allocator = Allocator::new(&AllocatorCreateDesc {
            instance: instance.clone(),
            device: device.clone(),
            physical_device: physical,
            debug_settings: Default::default(),
            buffer_device_address: false,
            allocation_sizes: Default::default(),
        })
        .map_err(|e| Error::OutOfMemory(format!("allocator: {e}")))?;
        // SAFETY: a property query on a live physical device.
        let memory_properties = unsafe { instance.get_physical_device_memory_properties(physical) };
        let debug_utils = names.then(|| ash::ext::debug_utils::Device::new(&instance, &device));
        let pipeline_cache = DiskCache::open(&device, &properties, &options.pipeline_cache);
        let ctx = Context {
            shared: Arc::new(Shared {
                entry,
                instance,
                messenger,
                physical,
                device,
                queue,
                queue_family,
                allocator: ManuallyDrop::new(Mutex::new(allocator)),
                debug_utils,
                depth_stencil_format,
                timestamp_period_ns: properties.limits.timestamp_period,
                properties,
                memory_properties,
                devices,
                index,
                live: Counts::default(),
                presentation: options.presentation,
                pipeline_cache,
            }),
        };
        ctx.name(ctx.shared.queue, "senka queue");
        Ok(ctx)
    }

    pub(crate) fn device(&self) -> &ash::Device {
        &self.shared.device
    }

    /// The alignment of a dynamic uniform buffer offset (records are padded to it).
    pub fn uniform_offset_alignment(&self) -> u64 {
        self.shared
            .properties
            .limits
            .min_uniform_buffer_offset_alignment
    }

    /// The most bytes one storage-buffer binding may span (`maxStorageBufferRange`).
    pub fn max_storage_buffer_bytes(&self) -> u64 {
        self.shared.properties.limits.max_storage_buffer_range as u64
    }

    pub fn depth_stencil_format(&self) -> vk::Format {
        self.shared.depth_stencil_format
    }

    /// Validation messages (warnings and errors) collected since the last call.
    pub fn take_validation_messages(&self) -> Vec<String> {
        self.shared
            .messenger
            .as_ref()
            .map(|m| m.take())
            .unwrap_or_default()
    }

    /// A handle on this context's validation messages that outlives it: what the layer
    /// reports while the device is destroyed (objects never destroyed) arrives there.
    /// `None` without validation.
    pub fn validation_log(&self) -> Option<ValidationLog> {
        self.shared.messenger.as_ref().map(|m| m.log())
    }

    /// The Vulkan objects created through this device and not destroyed, and the device
    /// memory allocated through it, now.
    pub fn live(&self) -> Live {
        let report = self
            .shared
            .allocator
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .generate_report();
        self.shared
            .live
            .snapshot(report.total_allocated_bytes, report.total_capacity_bytes)
    }

    /// Destroys the device now if this is the last handle on it; otherwise gives the
    /// context back (something still holds it: a renderer, a resource).
    pub fn destroy(self) -> std::result::Result<(), Context> {
        match Arc::try_unwrap(self.shared) {
            Ok(shared) => {
                drop(shared);
                Ok(())
            }
            Err(shared) => Err(Context { shared }),
        }
    }

    pub fn validation_enabled(&self) -> bool {
        self.shared.messenger.is_some()
    }

    pub fn info(&self) -> DeviceInfo {
        let p = &self.shared.properties;
        let v = p.api_version;
        // Core in Vulkan 1.2; the device is 1.3 (checked when it was chosen).
        let mut driver = vk::PhysicalDeviceDriverProperties::default();
        {
            let mut p2 = vk::PhysicalDeviceProperties2::default().push_next(&mut driver);
            // SAFETY: the physical device belongs to this instance; `p2` and the struct it
            // chains outlive the call.
            unsafe {
                self.shared
                    .instance
                    .get_physical_device_properties2(self.shared.physical, &mut p2)
            };
        }
        let text = |c: std::result::Result<&std::ffi::CStr, _>| {
            c.map(|s| s.to_string_lossy().trim().to_string())
                .unwrap_or_default()
        };
        let driver_name = text(driver.driver_name_as_c_str());
        let driver_info = text(driver.driver_info_as_c_str());
        DeviceInfo {
            name: p
                .device_name_as_c_str()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default(),
            kind: format!("{:?}", p.device_type),
            driver_name,
            driver: if driver_info.is_empty() {
                format!("{:#x}", p.driver_version)
            } else {
                driver_info
            },
            api_version: format!(
                "{}.{}.{}",
                vk::api_version_major(v),
                vk::api_version_minor(v),
                vk::api_version_patch(v)
            ),
            depth_stencil_format: format!("{:?}", self.shared.depth_stencil_format),
            timestamp_period_ns: self.shared.timestamp_period_ns,
            validation: self.validation_enabled(),
            devices: self.shared.devices.clone(),
            index: self.shared.index,
        }
    }

    /// Waits until the GPU has finished everything submitted, presentation included
    /// (before a swapchain and its semaphores go).
    pub fn wait_idle(&self) -> Result<()> {
        // SAFETY: the device is alive for as long as self.
        check("vkDeviceWaitIdle", unsafe {
            self.device().device_wait_idle()
        })
    }
}

/// The instance, with VK_EXT_debug_utils whenever the loader offers it (object names for
/// debuggers and validation messages) and the validation layer when asked for.
/// Returns whether debug_utils is enabled.
fn create_instance(
    entry: &ash::Entry,
    validation: bool,
    presentation: bool,
) -> Result<(ash::Instance, bool)> {
    let app = vk::ApplicationInfo::default()
        .application_name(c"senka")
        .engine_name(c"senka")
        .api_version(vk::API_VERSION_1_3);
    let mut layers = vec![];
    let mut extensions = vec![];
    if validation {
        // SAFETY: plain enumeration through a loaded entry.
        let available = unsafe { entry.enumerate_instance_layer_properties() }.unwrap_or_default();
        if !available
            .iter()
            .any(|l| l.layer_name_as_c_str() == Ok(VALIDATION_LAYER))
        {
            return Err(Error::MissingInstanceSupport(
                "validation was requested (SENKA_VALIDATION=1 or a test) but VK_LAYER_KHRONOS_validation is not installed: `apt-get install vulkan-validationlayers`".into(),
            ));
        }
        layers.push(VALIDATION_LAYER.as_ptr());
    }
    // SAFETY: plain enumeration through a loaded entry.
    let offered =
        unsafe { entry.enumerate_instance_extension_properties(None) }.unwrap_or_default();
    let debug_utils = offered
        .iter()
        .any(|e| e.extension_name_as_c_str() == Ok(ash::ext::debug_utils::NAME));
    if debug_utils {
        extensions.push(ash::ext::debug_utils::NAME.as_ptr());
    } else if validation {
        return Err(Error::MissingInstanceSupport(
            "validation was requested but the Vulkan loader lacks VK_EXT_debug_utils (for its messages): update libvulkan1".into(),
        ));
    }
    if presentation {
        let offers = |name: &std::ffi::CStr| {
            offered
                .iter()
                .any(|e| e.extension_name_as_c_str() == Ok(name))
        };
        if !offers(ash::khr::surface::NAME) {
            return Err(Error::MissingInstanceSupport(
                "a window needs VK_KHR_surface, which the Vulkan loader lacks".into(),
            ));
        }
        extensions.push(ash::khr::surface::NAME.as_ptr());
        for name in super::surface::PLATFORM_SURFACE_EXTENSIONS {
            if offers(name) {
                extensions.push(name.as_ptr());
            }
        }
    }
    let info = vk::InstanceCreateInfo::default()
        .application_info(&app)
        .enabled_layer_names(&layers)
        .enabled_extension_names(&extensions);
    // SAFETY: every pointer in `info` outlives the call.
    let instance = unsafe { entry.create_instance(&info, None) }.map_err(|e| match e {
        vk::Result::ERROR_INCOMPATIBLE_DRIVER => Error::NoDevice("no Vulkan 1.3 driver".into()),
        e => Error::Vulkan {
            call: "vkCreateInstance",
            code: format!("{e:?}"),
        },
    })?;
    Ok((instance, debug_utils))
}

/// The physical device chosen, its graphics queue family and what `senka info` lists.
struct Chosen {
    physical: vk::PhysicalDevice,
    family: u32,
    properties: vk::PhysicalDeviceProperties,
    devices: Vec<String>,
    index: usize,
}

/// The device `wanted` names (an index, or part of a name, case-insensitive), or else the
/// best one: discrete GPU first, then integrated, virtual, CPU (lavapipe). Vulkan 1.3 and
/// a graphics queue with timestamps are required.
fn choose_physical_device(instance: &ash::Instance, wanted: Option<&str>) -> Result<Chosen> {
    // SAFETY: enumeration on a live instance.
    let devices = unsafe { instance.enumerate_physical_devices() }.unwrap_or_default();
    let rank = |t: vk::PhysicalDeviceType| match t {
        vk::PhysicalDeviceType::DISCRETE_GPU => 0,
        vk::PhysicalDeviceType::INTEGRATED_GPU => 1,
        vk::PhysicalDeviceType::VIRTUAL_GPU => 2,
        vk::PhysicalDeviceType::CPU => 3,
        _ => 4,
    };
    struct Candidate {
        pd: vk::PhysicalDevice,
        props: vk::PhysicalDeviceProperties,
        name: String,
        /// The graphics queue family, or why the device cannot be used.
        family: std::result::Result<u32, String>,
    }
    let candidates: Vec<Candidate> = devices
        .into_iter()
        .map(|pd| {
            // SAFETY: pd comes from this instance.
            let props = unsafe { instance.get_physical_device_properties(pd) };
            // SAFETY: as above.
            let families = unsafe { instance.get_physical_device_queue_family_properties(pd) };
            let name = props
                .device_name_as_c_str()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default();
            let family = if props.api_version < vk::API_VERSION_1_3 {
                Err(format!(
                    "Vulkan 1.3 (it offers {}.{}; update its driver)",
                    vk::api_version_major(props.api_version),
                    vk::api_version_minor(props.api_version)
                ))
            } else {
                families
                    .iter()
                    .position(|f| {
                        f.queue_flags.contains(vk::QueueFlags::GRAPHICS)
                            && f.timestamp_valid_bits > 0
                    })
                    .map(|f| f as u32)
                    .ok_or_else(|| "a graphics queue with timestamps".to_string())
            };
            Candidate {
                pd,
                props,
                name,
                family,
            }
        })
        .collect();
    let listed: Vec<String> = candidates
        .iter()
        .enumerate()
        .map(|(i, c)| format!("{i}: {} [{:?}]", c.name, c.props.device_type))
        .collect();
    let index = match wanted.map(str::trim) {
        Some(w) => {
            let lower = w.to_lowercase();
            let found = match w.parse::<usize>() {
                Ok(i) => (i < candidates.len()).then_some(i),
                Err(_) => candidates
                    .iter()
                    .position(|c| c.name.to_lowercase().contains(&lower)),
            };
            let Some(i) = found else {
                return Err(Error::DeviceNotFound {
                    wanted: w.to_string(),
                    available: listed,
                });
            };
            if let Err(why) = &candidates[i].family {
                return Err(Error::MissingFeature(format!(
                    "{why} (device {})",
                    listed[i]
                )));
            }
            i
        }
        None => candidates
            .iter()
            .enumerate()
            .filter(|(_, c)| c.family.is_ok())
            .min_by_key(|(i, c)| (rank(c.props.device_type), *i))
            .map(|(i, _)| i)
            .ok_or_else(|| {
                Error::NoDevice(if candidates.is_empty() {
                    "the Vulkan loader lists no device".into()
                } else {
                    format!(
                        "no device with Vulkan 1.3 and a graphics queue among {}",
                        listed.join("; ")
                    )
                })
            })?,
    };
    let c = &candidates[index];
    Ok(Chosen {
        physical: c.pd,
        family: *c.family.as_ref().expect("checked above"),
        properties: c.props,
        devices: listed,
        index,
    })
}

fn choose_depth_stencil_format(
    instance: &ash::Instance,
    pd: vk::PhysicalDevice,
) -> Result<vk::Format> {
    let needed =
        vk::FormatFeatureFlags::DEPTH_STENCIL_ATTACHMENT | vk::FormatFeatureFlags::TRANSFER_SRC;
    [
        vk::Format::D32_SFLOAT_S8_UINT,
        vk::Format::D24_UNORM_S8_UINT,
    ]
    .into_iter()
    // SAFETY: a property query on a live physical device.
    .find(|&f| {
        unsafe { instance.get_physical_device_format_properties(pd, f) }
            .optimal_tiling_features
            .contains(needed)
    })
    .ok_or_else(|| {
        Error::MissingFeature(
            "a depth-stencil format (D32_SFLOAT_S8_UINT or D24_UNORM_S8_UINT)".into(),
        )
    })
}

fn create_device(
    instance: &ash::Instance,
    pd: vk::PhysicalDevice,
    family: u32,
    presentation: bool,
) -> Result<ash::Device> {
    // SAFETY: a feature query on a live physical device.
    let supported = unsafe { instance.get_physical_device_features(pd) };
    // depthClamp: shadow-map passes and finite-far volumes; geometryShader: gl_PrimitiveID
    // in fragment shaders (flat and Gouraud shading read their triangle by it);
    // shaderClipDistance: a view's clip plane (a mirror's reflected view); sampleRateShading:
    // a mirror's composite reads each sample's own reflection (gl_SampleID).
    for (ok, name) in [
        (supported.depth_clamp, "depthClamp"),
        (
            supported.geometry_shader,
            "geometryShader (for gl_PrimitiveID)",
        ),
        (
            supported.shader_clip_distance,
            "shaderClipDistance (a view's clip plane)",
        ),
        (
            supported.sample_rate_shading,
            "sampleRateShading (a mirror's multisampled composite)",
        ),
    ] {
        if ok == vk::FALSE {
            return Err(Error::MissingFeature(name.into()));
        }
    }
    let features = vk::PhysicalDeviceFeatures::default()
        .depth_clamp(true)
        .geometry_shader(true)
        .sampler_anisotropy(supported.sampler_anisotropy == vk::TRUE)
        .shader_clip_distance(true)
        .sample_rate_shading(true);
    let mut v13 = vk::PhysicalDeviceVulkan13Features::default()
        .dynamic_rendering(true)
        .synchronization2(true);
    let priorities = [1.0];
    let queues = [vk::DeviceQueueCreateInfo::default()
        .queue_family_index(family)
        .queue_priorities(&priorities)];
    let extensions: Vec<_> = match presentation {
        true => vec![ash::khr::swapchain::NAME.as_ptr()],
        false => vec![],
    };
    let info = vk::DeviceCreateInfo::default()
        .queue_create_infos(&queues)
        .enabled_features(&features)
        .enabled_extension_names(&extensions)
        .push_next(&mut v13);
    // SAFETY: every pointer in `info` outlives the call.
    check("vkCreateDevice", unsafe {
        instance.create_device(pd, &info, None)
    })
}
