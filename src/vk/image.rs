//! Images, their views and samplers, described as values and freed by ownership.

use super::{
    check, context::Shared, live::Kind, memory::allocate, memory::explain_oom, Context, ImageUse,
};
use crate::Result;
use ash::vk;
use gpu_allocator::vulkan::Allocation;
use gpu_allocator::MemoryLocation;
use std::sync::atomic::{AtomicU8, Ordering};
use std::sync::Arc;

pub use vk::Format;

/// The formats senka renders into, by role.
pub mod formats {
    use super::Format;
    /// The linear HDR target every lighting step adds into. 32-bit float: llvmpipe rounds
    /// each blend into a 16-bit target to half precision, and 128 volume lights (one
    /// additive step each) came out up to 7/255 darker than the reference at every pixel;
    /// at 32 bits 0/255 (tests/fidelity.rs). The extra 8 bytes a pixel were lost in the noise
    /// of a shared machine on the default scene (33-39 ms GPU a frame at either width).
    pub const HDR: Format = Format::R32G32B32A32_SFLOAT;
    /// The G-buffer's two targets: 32-bit words holding f32 bits and integers
    /// (shaders-glsl/include/gbuffer.glsl).
    pub const GBUFFER: Format = Format::R32G32B32A32_UINT;
    /// The finished 8-bit image: the encode step writes exact integers (a UINT format, so
    /// no float-to-unorm rounding rule of the driver stands between the formula and the PNG).
    pub const ENCODED: Format = Format::R8G8B8A8_UINT;
    /// Shadow maps (D2).
    pub const SHADOW_DEPTH: Format = Format::D32_SFLOAT;
    /// Scene depth of frames that need no stencil: half the bytes a pixel of depth-stencil
    /// takes (llvmpipe keeps D32_S8 in 64 bits), which a one-pass frame pays on every pixel.
    pub const SCENE_DEPTH: Format = Format::D32_SFLOAT;
    /// T4 `exact`: one depth-peeling layer's depth per pixel, as the fragment stage saw it
    /// (32-bit float: the scene's depth takes it back bit for bit).
    pub const PEEL: Format = Format::R32_SFLOAT;
    /// Shadows on glass: a stencilled light's lit mask, 0 or 1 per pixel.
    pub const MASK: Format = Format::R8_UNORM;
    /// Colour textures: the sRGB bytes of `scene::texture`'s levels as they are.
    pub const TEXTURE: Format = Format::R8G8B8A8_SRGB;
}

#[derive(Clone, Copy, Debug)]
pub struct ImageDesc {
    pub format: vk::Format,
    pub width: u32,
    pub height: u32,
    pub layers: u32,
    /// Mip levels (1 but for textures).
    pub levels: u32,
    pub samples: u32,
    pub usage: vk::ImageUsageFlags,
    pub aspect: vk::ImageAspectFlags,
    /// View all layers as a 2D array (also when there is one), plus one 2D view per layer.
    pub array: bool,
}

impl ImageDesc {
    /// The linear HDR target every lighting step adds into ([`formats::HDR`]).
    pub fn hdr_color(width: u32, height: u32, samples: u32) -> ImageDesc {
        ImageDesc {
            format: formats::HDR,
            width,
            height,
            layers: 1,
            levels: 1,
            samples,
            // TRANSFER_SRC: the linear image is copied out (`--out FILE.pfm`).
            usage: vk::ImageUsageFlags::COLOR_ATTACHMENT
                | vk::ImageUsageFlags::SAMPLED
                | vk::ImageUsageFlags::TRANSFER_SRC,
            aspect: vk::ImageAspectFlags::COLOR,
            array: false,
        }
    }

    /// Scene depth plus the stencil that shadow volumes count in. TRANSFER_SRC so the
    /// stencil debug view can read the counts back.
    pub fn depth_stencil(width: u32, height: u32, samples: u32, format: vk::Format) -> ImageDesc {
        ImageDesc {
            format,
            width,
            height,
            layers: 1,
            levels: 1,
            samples,
            usage: vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT
                | vk::ImageUsageFlags::TRANSFER_SRC,
            aspect: vk::ImageAspectFlags::DEPTH | vk::ImageAspectFlags::STENCIL,
            array: false,
        }
    }

    /// Scene depth without stencil ([`formats::SCENE_DEPTH`]).
    pub fn depth(width: u32, height: u32, samples: u32) -> ImageDesc {
        ImageDesc {
            format: formats::SCENE_DEPTH,
            usage: vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT,
            aspect: vk::ImageAspectFlags::DEPTH,
            ..Self::depth_stencil(width, height, samples, formats::SCENE_DEPTH)
        }
    }

    /// One G-buffer target of the depth step, read back by deferred lighting steps.
    pub fn gbuffer(width: u32, height: u32, format: Format) -> ImageDesc {
        ImageDesc {
            format,
            width,
            height,
            layers: 1,
            levels: 1,
            samples: 1,
            usage: vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::SAMPLED,
            aspect: vk::ImageAspectFlags::COLOR,
            array: false,
        }
    }

    /// T4 `exact`: one peeled layer's depth ([`formats::PEEL`]), one sample.
    pub fn peel_layer(width: u32, height: u32) -> ImageDesc {
        ImageDesc::gbuffer(width, height, formats::PEEL)
    }

    /// T4 `exact`: the layer counts ([`formats::MASK`], a code a fragment), copied to the
    /// host.
    pub fn layer_counts(width: u32, height: u32) -> ImageDesc {
        ImageDesc {
            usage: vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSFER_SRC,
            ..ImageDesc::gbuffer(width, height, formats::MASK)
        }
    }

    /// Shadows on glass: one lit mask ([`formats::MASK`]) per stencilled light, a layer
    /// each, one sample.
    pub fn glass_lit(width: u32, height: u32, layers: u32) -> ImageDesc {
        ImageDesc {
            layers,
            array: true,
            ..ImageDesc::gbuffer(width, height, formats::MASK)
        }
    }

    /// The finished 8-bit image ([`formats::ENCODED`]), copied to the host or (a window's)
    /// read by the present pass.
    pub fn encoded_color(width: u32, height: u32) -> ImageDesc {
        ImageDesc {
            format: formats::ENCODED,
            width,
            height,
            layers: 1,
            levels: 1,
            samples: 1,
            usage: vk::ImageUsageFlags::COLOR_ATTACHMENT
                | vk::ImageUsageFlags::TRANSFER_SRC
                | vk::ImageUsageFlags::SAMPLED,
            aspect: vk::ImageAspectFlags::COLOR,
            array: false,
        }
    }

    /// A swapchain's image: the surface's format, the usage it was made with.
    pub fn swapchain(
        width: u32,
        height: u32,
        format: Format,
        usage: vk::ImageUsageFlags,
    ) -> ImageDesc {
        ImageDesc {
            format,
            width,
            height,
            layers: 1,
            levels: 1,
            samples: 1,
            usage,
            aspect: vk::ImageAspectFlags::COLOR,
            array: false,
        }
    }

    /// A colour texture (`map_Kd`): 8-bit sRGB, decoded to linear light by the sampler
    /// before it filters; `levels` mips, uploaded by copies.
    pub fn texture(width: u32, height: u32, levels: u32) -> ImageDesc {
        ImageDesc {
            format: formats::TEXTURE,
            width,
            height,
            layers: 1,
            levels,
            samples: 1,
            usage: vk::ImageUsageFlags::SAMPLED | vk::ImageUsageFlags::TRANSFER_DST,
            aspect: vk::ImageAspectFlags::COLOR,
            array: false,
        }
    }

    /// Shadow maps (D2): one layer per 2D map, six per cube map.
    pub fn shadow_atlas(size: u32, layers: u32) -> ImageDesc {
        ImageDesc {
            format: formats::SHADOW_DEPTH,
            width: size,
            height: size,
            layers,
            levels: 1,
            samples: 1,
            usage: vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT | vk::ImageUsageFlags::SAMPLED,
            aspect: vk::ImageAspectFlags::DEPTH,
            array: true,
        }
    }
}

pub struct Image {
    shared: Arc<Shared>,
    pub(crate) raw: vk::Image,
    /// All layers (2D, or 2D array when layers > 1).
    pub(crate) view: vk::ImageView,
    /// One 2D view per layer of an array image, for rendering into a single layer.
    pub(crate) layer_views: Vec<vk::ImageView>,
    allocation: Option<Allocation>,
    /// Made by someone else (a swapchain's): only its view is destroyed here.
    external: bool,
    pub desc: ImageDesc,
    /// The use the last successful submission left it in ([`ImageUse`] as u8), for the
    /// next recording's first barrier. Shared with the recordings that use it, which set
    /// it only once their submission has succeeded (`Recorder`).
    pub(crate) last_use: Arc<AtomicU8>,
}

impl Image {
    pub fn new(ctx: &Context, desc: ImageDesc, name: &str) -> Result<Image> {
        let device = ctx.device();
        let info = vk::ImageCreateInfo::default()
            .image_type(vk::ImageType::TYPE_2D)
            .format(desc.format)
            .extent(vk::Extent3D {
                width: desc.width,
                height: desc.height,
                depth: 1,
            })
            .mip_levels(desc.levels)
            .array_layers(desc.layers)
            .samples(sample_count(desc.samples))
            .tiling(vk::ImageTiling::OPTIMAL)
            .usage(desc.usage)
            .initial_layout(vk::ImageLayout::UNDEFINED);
        let explain = || {
            let layers = if desc.layers == 1 {
                "1 layer".to_string()
            } else {
                format!("{} layers", desc.layers)
            };
            let lower = if desc.array {
                "lower shadow_map_size or the number of lights with map/pcf shadows (a point light takes 6 layers)"
            } else {
                "lower the render width/height (or msaa)"
            };
            format!(
                "{layers} of {}x{} {:?}{}; {lower}",
                desc.width,
                desc.height,
                desc.format,
                if desc.samples > 1 {
                    format!(" at {}x MSAA", desc.samples)
                } else {
                    String::new()
                }
            )
        };
        // SAFETY: valid create info on a live device.
        let raw = check("vkCreateImage", unsafe { device.create_image(&info, None) })
            .map_err(|e| explain_oom(e, || format!("image \"{name}\": {}", explain())))?;
        ctx.shared.created(Kind::Image);
        // SAFETY: raw was just created on this device.
        let requirements = unsafe { device.get_image_memory_requirements(raw) };
        let allocation = match allocate(ctx, requirements, MemoryLocation::GpuOnly, false, name) {
            Ok(a) => a,
            Err(e) => {
                // SAFETY: not bound, not in use.
                unsafe { device.destroy_image(raw, None) };
                ctx.shared.destroyed(Kind::Image);
                return Err(explain_oom(e, explain));
            }
        };
        let view_type = if desc.array {
            vk::ImageViewType::TYPE_2D_ARRAY
        } else {
            vk::ImageViewType::TYPE_2D
        };
        let mut image = Image {
            shared: ctx.shared.clone(),
            raw,
            view: vk::ImageView::null(),
            layer_views: vec![],
            allocation: Some(allocation),
            external: false,
            desc,
            last_use: Arc::new(AtomicU8::new(ImageUse::Undefined as u8)),
        };
        // Owned from here, so a failed bind or view frees what was made in Drop.
        let a = image.allocation.as_ref().expect("just set");
        // SAFETY: the allocation satisfies the image's requirements.
        check("vkBindImageMemory", unsafe {
            device.bind_image_memory(raw, a.memory(), a.offset())
        })?;
        ctx.name(raw, name);
        image.view = image.create_view(ctx, view_type, 0, desc.layers, &format!("{name} view"))?;
        if desc.array {
            for layer in 0..desc.layers {
                let v = image.create_view(
                    ctx,
                    vk::ImageViewType::TYPE_2D,
                    layer,
                    1,
                    &format!("{name} layer {layer}"),
                )?;
                image.layer_views.push(v);
            }
        }
        Ok(image)
    }

    /// A texture holding `levels` (level 0 first, each tightly packed), uploaded through a
    /// staging buffer and left ready for fragment shaders to sample.
    pub fn with_levels(
        ctx: &Context,
        desc: ImageDesc,
        levels: &[&[u8]],
        name: &str,
    ) -> Result<Image> {
        assert_eq!(levels.len() as u32, desc.levels);
        let image = Image::new(ctx, desc, name)?;
        // Each level straight into the staging buffer (a concatenated copy first held an
        // 8192^2 texture a third time: 341 MiB).
        let total: usize = levels.iter().map(|l| l.len()).sum();
        let mut staging = super::Buffer::new(
            ctx,
            super::BufferDesc::staging(total as u64),
            &format!("{name} staging"),
        )?;
        let mut offset = 0;
        for level in levels {
            staging.write(offset, level);
            offset += level.len();
        }
        // SAFETY: the image and the staging buffer are locals that outlive the call, which
        // waits for the copy.
        unsafe {
            ctx.one_shot(|cmd| {
                cmd.use_image(&image, ImageUse::TransferDst, super::Contents::Discard);
                cmd.copy_buffer_to_levels(&staging, &image, desc.levels);
                cmd.use_image(&image, ImageUse::FragmentRead, super::Contents::Keep);
            })?
        };
        Ok(image)
    }

    /// An image someone else owns (a swapchain's), with a view of its own.
    pub(crate) fn external(
        ctx: &Context,
        raw: vk::Image,
        desc: ImageDesc,
        name: &str,
    ) -> Result<Image> {
        let mut image = Image {
            shared: ctx.shared.clone(),
            raw,
            view: vk::ImageView::null(),
            layer_views: vec![],
            allocation: None,
            external: true,
            desc,
            last_use: Arc::new(AtomicU8::new(ImageUse::Undefined as u8)),
        };
        ctx.name(raw, name);
        image.view = image.create_view(
            ctx,
            vk::ImageViewType::TYPE_2D,
            0,
            1,
            &format!("{name} view"),
        )?;
        Ok(image)
    }

    fn create_view(
        &self,
        ctx: &Context,
        ty: vk::ImageViewType,
        layer: u32,
        count: u32,
        name: &str,
    ) -> Result<vk::ImageView> {
        let info = vk::ImageViewCreateInfo::default()
            .image(self.raw)
            .view_type(ty)
            .format(self.desc.format)
            .subresource_range(self.range_of(layer, count));
        // SAFETY: a view of a live image with a subresource range inside it.
        let view = check("vkCreateImageView", unsafe {
            ctx.device().create_image_view(&info, None)
        })?;
        ctx.shared.created(Kind::ImageView);
        ctx.name(view, name);
        Ok(view)
    }

    pub(crate) fn range_of(&self, layer: u32, count: u32) -> vk::ImageSubresourceRange {
        vk::ImageSubresourceRange {
            aspect_mask: self.desc.aspect,
            base_mip_level: 0,
            level_count: self.desc.levels,
            base_array_layer: layer,
            layer_count: count,
        }
    }

    pub(crate) fn full_range(&self) -> vk::ImageSubresourceRange {
        self.range_of(0, self.desc.layers)
    }

    /// The use the last successful submission left it in (a recording in progress knows
    /// its own: [`Cmd::image_use`](super::Cmd::image_use)).
    pub fn current_use(&self) -> ImageUse {
        ImageUse::from_u8(self.last_use.load(Ordering::Relaxed))
    }

    pub(crate) fn set_use(&self, next: ImageUse) {
        self.last_use.store(next as u8, Ordering::Relaxed);
    }
}

impl Drop for Image {
    fn drop(&mut self) {
        // SAFETY: the owner guarantees the GPU is done with this image and its views.
        unsafe {
            let views = self.layer_views.drain(..).chain([self.view]);
            for v in views.filter(|v| *v != vk::ImageView::null()) {
                self.shared.device.destroy_image_view(v, None);
                self.shared.destroyed(Kind::ImageView);
            }
        }
        if self.external {
            return;
        }
        if let Some(a) = self.allocation.take() {
            let _ = self.shared.allocator.lock().unwrap().free(a);
        }
        // SAFETY: as above; memory is freed and the image is unused.
        unsafe { self.shared.device.destroy_image(self.raw, None) };
        self.shared.destroyed(Kind::Image);
    }
}

pub(crate) fn sample_count(samples: u32) -> vk::SampleCountFlags {
    match samples {
        4 => vk::SampleCountFlags::TYPE_4,
        _ => vk::SampleCountFlags::TYPE_1,
    }
}

#[derive(Clone, Copy, Debug)]
pub struct SamplerDesc {
    pub filter: vk::Filter,
    pub compare: Option<vk::CompareOp>,
    /// Trilinear over every mip level, coordinates repeating (textures); else one level,
    /// clamped to the edge (shadow maps).
    pub mipmapped_repeat: bool,
}

impl SamplerDesc {
    /// D2's depth comparison: result 1 where the reference depth is <= the stored one.
    /// NEAREST is one binary test; LINEAR is already a 2x2 PCF (bilinear of four tests).
    pub fn shadow_compare(filter: vk::Filter) -> SamplerDesc {
        SamplerDesc {
            filter,
            compare: Some(vk::CompareOp::LESS_OR_EQUAL),
            mipmapped_repeat: false,
        }
    }

    /// Colour textures: trilinear (LINEAR min, mag and mipmap modes), repeating, as
    /// `scene::texture::Texture::sample` filters.
    pub fn texture() -> SamplerDesc {
        SamplerDesc {
            filter: vk::Filter::LINEAR,
            compare: None,
            mipmapped_repeat: true,
        }
    }

    /// `map`: one binary test.
    pub fn shadow_nearest() -> SamplerDesc {
        Self::shadow_compare(vk::Filter::NEAREST)
    }

    /// `pcf`'s taps: each a bilinear of four tests.
    pub fn shadow_linear() -> SamplerDesc {
        Self::shadow_compare(vk::Filter::LINEAR)
    }

    /// A shadow map's stored depths as values (`pcss`'s blocker search): no comparison.
    pub fn depth_nearest() -> SamplerDesc {
        SamplerDesc {
            filter: vk::Filter::NEAREST,
            compare: None,
            mipmapped_repeat: false,
        }
    }
}

pub struct Sampler {
    shared: Arc<Shared>,
    pub(crate) raw: vk::Sampler,
}

impl Sampler {
    pub fn new(ctx: &Context, desc: SamplerDesc, name: &str) -> Result<Sampler> {
        let (mipmap, address, max_lod) = match desc.mipmapped_repeat {
            true => (
                vk::SamplerMipmapMode::LINEAR,
                vk::SamplerAddressMode::REPEAT,
                vk::LOD_CLAMP_NONE,
            ),
            false => (
                vk::SamplerMipmapMode::NEAREST,
                vk::SamplerAddressMode::CLAMP_TO_EDGE,
                0.0,
            ),
        };
        let info = vk::SamplerCreateInfo::default()
            .mag_filter(desc.filter)
            .min_filter(desc.filter)
            .mipmap_mode(mipmap)
            .address_mode_u(address)
            .address_mode_v(address)
            .address_mode_w(address)
            .compare_enable(desc.compare.is_some())
            .compare_op(desc.compare.unwrap_or(vk::CompareOp::ALWAYS))
            .max_lod(max_lod);
        // SAFETY: valid create info on a live device.
        let raw = check("vkCreateSampler", unsafe {
            ctx.device().create_sampler(&info, None)
        })?;
        ctx.shared.created(Kind::Sampler);
        ctx.name(raw, name);
        Ok(Sampler {
            shared: ctx.shared.clone(),
            raw,
        })
    }
}

impl Drop for Sampler {
    fn drop(&mut self) {
        // SAFETY: owners drop samplers only after the GPU is done with them.
        unsafe { self.shared.device.destroy_sampler(self.raw, None) };
        self.shared.destroyed(Kind::Sampler);
    }
}
