//! The swapchain of a window's [`Surface`]: its images as [`Image`]s (views owned, images
//! the swapchain's), acquire and present, and the semaphores that order them with the
//! frame's commands. Recreated on resize or when the driver reports it out of date; a
//! minimised window (zero extent) has none.

use super::context::Shared;
use super::image::ImageDesc;
use super::{check, Context, Image, ImageUse, Surface};
use crate::{Error, Result};
use ash::vk;
use std::sync::Arc;

/// How presented images are queued (VkPresentModeKHR).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum PresentMode {
    /// Wait for the display's refresh: no tearing, always supported.
    #[default]
    Fifo,
    /// The newest image replaces a queued one: no tearing, no waiting.
    Mailbox,
    /// At once, tearing allowed.
    Immediate,
}

impl PresentMode {
    fn raw(self) -> vk::PresentModeKHR {
        match self {
            PresentMode::Fifo => vk::PresentModeKHR::FIFO,
            PresentMode::Mailbox => vk::PresentModeKHR::MAILBOX,
            PresentMode::Immediate => vk::PresentModeKHR::IMMEDIATE,
        }
    }
}

/// A binary semaphore, destroyed on drop.
pub struct Semaphore {
    shared: Arc<Shared>,
    pub(crate) raw: vk::Semaphore,
}

impl Semaphore {
    pub fn new(ctx: &Context, name: &str) -> Result<Semaphore> {
        // SAFETY: a plain create on a live device.
        let raw = check("vkCreateSemaphore", unsafe {
            ctx.device()
                .create_semaphore(&vk::SemaphoreCreateInfo::default(), None)
        })?;
        ctx.name(raw, name);
        Ok(Semaphore {
            shared: ctx.shared.clone(),
            raw,
        })
    }
}

impl Drop for Semaphore {
    fn drop(&mut self) {
        // SAFETY: the owner waited for every submission that used it.
        unsafe { self.shared.device.destroy_semaphore(self.raw, None) };
    }
}

/// What an acquire gave.
pub enum Acquired {
    /// Image `index` is ready once the acquire's semaphore signals; `suboptimal`: it still
    /// presents, but the swapchain should be recreated.
    Image { index: u32, suboptimal: bool },
    /// The surface changed (resized): recreate before drawing.
    OutOfDate,
}

pub struct Swapchain {
    shared: Arc<Shared>,
    /// The surface outlives its swapchain.
    _surface: Arc<Surface>,
    loader: ash::khr::swapchain::Device,
    raw: vk::SwapchainKHR,
    pub images: Vec<Image>,
    /// Per image: signalled by the frame that draws it, waited for by its present (one per
    /// image, so a semaphore is reused only once its image is acquired again).
    pub rendered: Vec<Semaphore>,
    pub format: vk::Format,
    pub width: u32,
    pub height: u32,
    pub mode: PresentMode,
}

impl Swapchain {
    /// A swapchain of about `width` x `height` (the surface's own extent where it has one)
    /// in `mode` (FIFO where the surface lacks it), replacing `old`; `None` while the window
    /// has no area (minimised).
    pub fn new(
        ctx: &Context,
        surface: &Arc<Surface>,
        (width, height): (u32, u32),
        mode: PresentMode,
        old: Option<&Swapchain>,
    ) -> Result<Option<Swapchain>> {
        let s = &ctx.shared;
        let (pd, sf) = (s.physical, surface.raw);
        // SAFETY: queries on the live physical device and surface.
        let (caps, formats, modes) = unsafe {
            let l = &surface.loader;
            (
                check(
                    "vkGetPhysicalDeviceSurfaceCapabilitiesKHR",
                    l.get_physical_device_surface_capabilities(pd, sf),
                )?,
                check(
                    "vkGetPhysicalDeviceSurfaceFormatsKHR",
                    l.get_physical_device_surface_formats(pd, sf),
                )?,
                check(
                    "vkGetPhysicalDeviceSurfacePresentModesKHR",
                    l.get_physical_device_surface_present_modes(pd, sf),
                )?,
            )
        };
        let extent = match caps.current_extent.width {
            u32::MAX => vk::Extent2D {
                width: width.clamp(caps.min_image_extent.width, caps.max_image_extent.width),
                height: height.clamp(caps.min_image_extent.height, caps.max_image_extent.height),
            },
            _ => caps.current_extent,
        };
        if extent.width == 0 || extent.height == 0 {
            return Ok(None);
        }
        // UNORM, so the encode step's 8-bit codes reach the screen unchanged.
        let format = [vk::Format::B8G8R8A8_UNORM, vk::Format::R8G8B8A8_UNORM]
            .into_iter()
            .find_map(|f| formats.iter().find(|x| x.format == f))
            .or(formats.first())
            .copied()
            .ok_or_else(|| Error::Unsupported("the surface offers no format".into()))?;
        let mode = match modes.contains(&mode.raw()) {
            true => mode,
            false => {
                log::warn!("present mode {mode:?} is not offered by this surface: FIFO instead");
                PresentMode::Fifo
            }
        };
        let count = match caps.max_image_count {
            0 => caps.min_image_count + 1,
            max => (caps.min_image_count + 1).min(max),
        };
        // TRANSFER_SRC where offered: a screenshot reads the presented image itself.
        let usage = vk::ImageUsageFlags::COLOR_ATTACHMENT
            | (caps.supported_usage_flags & vk::ImageUsageFlags::TRANSFER_SRC);
        let info = vk::SwapchainCreateInfoKHR::default()
            .surface(sf)
            .min_image_count(count)
            .image_format(format.format)
            .image_color_space(format.color_space)
            .image_extent(extent)
            .image_array_layers(1)
            .image_usage(usage)
            .image_sharing_mode(vk::SharingMode::EXCLUSIVE)
            .pre_transform(caps.current_transform)
            .composite_alpha(vk::CompositeAlphaFlagsKHR::OPAQUE)
            .present_mode(mode.raw())
            .clipped(true)
            .old_swapchain(old.map_or(vk::SwapchainKHR::null(), |o| o.raw));
        let loader = ash::khr::swapchain::Device::new(&s.instance, &s.device);
        // SAFETY: valid create info; `old` (if any) is retired by this call and destroyed
        // by its owner after the GPU is done with it.
        let raw = check("vkCreateSwapchainKHR", unsafe {
            loader.create_swapchain(&info, None)
        })?;
        let mut chain = Swapchain {
            shared: s.clone(),
            _surface: surface.clone(),
            loader,
            raw,
            images: vec![],
            rendered: vec![],
            format: format.format,
            width: extent.width,
            height: extent.height,
            mode,
        };
        // SAFETY: the swapchain was just made.
        let raws = check("vkGetSwapchainImagesKHR", unsafe {
            chain.loader.get_swapchain_images(raw)
        })?;
        for (i, image) in raws.into_iter().enumerate() {
            let desc = ImageDesc::swapchain(extent.width, extent.height, format.format, usage);
            let image = Image::external(ctx, image, desc, &format!("swapchain image {i}"))?;
            // Presented, as far as the next barrier knows: its first use chains after the
            // acquire's semaphore wait (ImageUse::Present's stage).
            image.set_use(ImageUse::Present);
            chain.images.push(image);
            chain.rendered.push(Semaphore::new(
                ctx,
                &format!("swapchain image {i} rendered"),
            )?);
        }
        Ok(Some(chain))
    }

    /// Whether its images can be copied to a buffer (screenshots).
    pub fn readable(&self) -> bool {
        self.images
            .first()
            .is_some_and(|i| i.desc.usage.contains(vk::ImageUsageFlags::TRANSFER_SRC))
    }

    /// Asks for the next image; `signal` is signalled when it may be drawn into.
    pub fn acquire(&self, signal: &Semaphore) -> Result<Acquired> {
        // SAFETY: `signal` is unsignalled with no wait pending (the caller waited for the
        // frame that last waited on it).
        let r = unsafe {
            self.loader
                .acquire_next_image(self.raw, u64::MAX, signal.raw, vk::Fence::null())
        };
        match r {
            Ok((index, suboptimal)) => Ok(Acquired::Image { index, suboptimal }),
            Err(vk::Result::ERROR_OUT_OF_DATE_KHR) => Ok(Acquired::OutOfDate),
            Err(e) => check("vkAcquireNextImageKHR", Err(e)),
        }
    }

    /// Presents image `index` once its `rendered` semaphore signals; `false`: the surface
    /// changed (suboptimal or out of date) and the swapchain should be recreated.
    pub fn present(&self, index: u32) -> Result<bool> {
        let waits = [self.rendered[index as usize].raw];
        let chains = [self.raw];
        let indices = [index];
        let info = vk::PresentInfoKHR::default()
            .wait_semaphores(&waits)
            .swapchains(&chains)
            .image_indices(&indices);
        // SAFETY: the image was acquired and a submission signalling `waits` was made.
        match unsafe { self.loader.queue_present(self.shared.queue, &info) } {
            Ok(false) => Ok(true),
            Ok(true) | Err(vk::Result::ERROR_OUT_OF_DATE_KHR) => Ok(false),
            Err(e) => check("vkQueuePresentKHR", Err(e)),
        }
    }
}

impl Drop for Swapchain {
    fn drop(&mut self) {
        // The views go first (Image's drop), then the swapchain and its images.
        self.images.clear();
        // SAFETY: the owner waited for the device to finish with its images.
        unsafe { self.loader.destroy_swapchain(self.raw, None) };
    }
}
