//! Copies between buffers and images, checked as every command of [`Cmd`] is: sizes inside
//! both sides, images in the transfer layouts, outside a rendering.

use super::uses::color_texel_bytes;
use super::{Buffer, Cmd, Image, ImageUse};
use ash::vk;

impl Cmd<'_> {
    pub fn copy_buffer(&self, src: &Buffer, dst: &Buffer, size: u64) {
        assert!(
            size <= src.size && size <= dst.size,
            "a copy of {size} bytes from {} into {} bytes",
            src.size,
            dst.size
        );
        self.assert_outside_rendering("a copy");
        let region = [vk::BufferCopy {
            src_offset: 0,
            dst_offset: 0,
            size,
        }];
        // SAFETY: both buffers are at least `size` long and no rendering is open (asserted);
        // their lifetime is the duty of the `submit` this Cmd is from.
        unsafe {
            self.device
                .cmd_copy_buffer(self.raw, src.raw, dst.raw, &region)
        };
    }

    /// Copies `levels` of tightly packed texels, one after another in `src` from offset 0,
    /// into mip levels 0, 1, ... of `image` (in [`ImageUse::TransferDst`]), each level half
    /// the one above it (rounded down, at least 1).
    pub fn copy_buffer_to_levels(&self, src: &Buffer, image: &Image, levels: u32) {
        assert_eq!(self.image_use(image), ImageUse::TransferDst);
        assert!(levels <= image.desc.levels && image.desc.layers == 1);
        let texel = color_texel_bytes(image.desc.format);
        let mut offset = 0;
        let regions: Vec<vk::BufferImageCopy> = (0..levels)
            .map(|level| {
                let (w, h) = (
                    (image.desc.width >> level).max(1),
                    (image.desc.height >> level).max(1),
                );
                let region = vk::BufferImageCopy {
                    buffer_offset: offset,
                    buffer_row_length: 0,
                    buffer_image_height: 0,
                    image_subresource: vk::ImageSubresourceLayers {
                        aspect_mask: vk::ImageAspectFlags::COLOR,
                        mip_level: level,
                        base_array_layer: 0,
                        layer_count: 1,
                    },
                    image_offset: vk::Offset3D::default(),
                    image_extent: vk::Extent3D {
                        width: w,
                        height: h,
                        depth: 1,
                    },
                };
                offset += texel * w as u64 * h as u64;
                region
            })
            .collect();
        assert!(
            src.size >= offset,
            "{offset} bytes of levels from {}",
            src.size
        );
        self.assert_outside_rendering("a copy");
        // SAFETY: every region lies inside its level (sizes as Vulkan halves them) and inside
        // `src` (asserted), the image is in TRANSFER_DST_OPTIMAL (asserted); their lifetime
        // is the duty of the `submit` this Cmd is from.
        unsafe {
            self.device.cmd_copy_buffer_to_image(
                self.raw,
                src.raw,
                image.raw,
                vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                &regions,
            )
        };
    }

    /// Copies layer 0 of `image` (colour, or the stencil of a depth-stencil image) into a
    /// tightly packed buffer; the image must be in [`ImageUse::TransferSrc`].
    pub fn copy_image_to_buffer(&self, image: &Image, stencil: bool, dst: &Buffer) {
        assert_eq!(self.image_use(image), ImageUse::TransferSrc);
        let aspect = if stencil {
            vk::ImageAspectFlags::STENCIL
        } else {
            vk::ImageAspectFlags::COLOR
        };
        let region = [vk::BufferImageCopy {
            buffer_offset: 0,
            buffer_row_length: 0,
            buffer_image_height: 0,
            image_subresource: vk::ImageSubresourceLayers {
                aspect_mask: aspect,
                mip_level: 0,
                base_array_layer: 0,
                layer_count: 1,
            },
            image_offset: vk::Offset3D::default(),
            image_extent: vk::Extent3D {
                width: image.desc.width,
                height: image.desc.height,
                depth: 1,
            },
        }];
        let texel = if stencil {
            1
        } else {
            color_texel_bytes(image.desc.format)
        };
        let bytes = texel * image.desc.width as u64 * image.desc.height as u64;
        assert!(
            dst.size >= bytes,
            "a copy of {bytes} bytes into {}",
            dst.size
        );
        assert!(stencil || image.desc.aspect == vk::ImageAspectFlags::COLOR);
        assert!(
            image.desc.samples == 1,
            "a multisampled image cannot be copied"
        );
        self.assert_outside_rendering("a copy");
        // SAFETY: the image is single-sampled, in TRANSFER_SRC_OPTIMAL and of the aspect
        // copied, dst holds the tightly packed texels (all asserted); their lifetime is the
        // duty of the `submit` this Cmd is from.
        unsafe {
            self.device.cmd_copy_image_to_buffer(
                self.raw,
                image.raw,
                vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                dst.raw,
                &region,
            )
        };
    }
}
