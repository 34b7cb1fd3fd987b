//! What a command does with an image: [`ImageUse`] (the stages, accesses and layout of a
//! use, from which [`super::Cmd::use_image`] derives a barrier), and the attachments of a
//! dynamic [`Rendering`].

use super::Image;
use ash::vk;

/// What an image is used for: each use has the stages and accesses it happens in and the
/// layout it needs. A recording knows each image's use at each point (from the last
/// successful submission's, commands being recorded in submission order), so a barrier
/// states only the use it needs next.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum ImageUse {
    /// Not used yet: a new image.
    Undefined,
    /// Written and blended as a colour attachment.
    ColorAttachment,
    /// Depth and stencil tested and written (scene depth-stencil).
    DepthStencilAttachment,
    /// Depth only tested and written (shadow maps).
    DepthAttachment,
    /// Sampled or fetched by fragment shaders.
    FragmentRead,
    /// Copied from.
    TransferSrc,
    /// Copied into (a texture's upload).
    TransferDst,
    /// Handed to the presentation engine (a swapchain image). Its stage is the colour
    /// output's, where the acquire's semaphore is waited for: the next use's barrier then
    /// chains after that wait.
    Present,
}

/// Bytes per texel of a colour format a copy to a buffer reads (the formats of
/// [`super::formats`]).
pub(super) fn color_texel_bytes(format: vk::Format) -> u64 {
    match format {
        vk::Format::R8G8B8A8_UINT
        | vk::Format::R8G8B8A8_UNORM
        | vk::Format::R8G8B8A8_SRGB
        | vk::Format::B8G8R8A8_UNORM
        | vk::Format::B8G8R8A8_SRGB
        | vk::Format::R32_SFLOAT => 4,
        vk::Format::R8_UNORM => 1,
        vk::Format::R16G16B16A16_SFLOAT => 8,
        vk::Format::R32G32B32A32_UINT | vk::Format::R32G32B32A32_SFLOAT => 16,
        f => panic!("no texel size for {f:?}: add it"),
    }
}

/// Whether the contents of an image must survive into its next use.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Contents {
    Keep,
    /// The next use overwrites everything (or clears it): the old layout may be dropped.
    Discard,
}

/// The stages, accesses and layout of one [`ImageUse`]: a barrier's two halves.
pub(super) struct UseInfo {
    pub stages: vk::PipelineStageFlags2,
    pub reads: vk::AccessFlags2,
    pub writes: vk::AccessFlags2,
    pub layout: vk::ImageLayout,
}

impl ImageUse {
    pub(super) fn info(self) -> UseInfo {
        use vk::AccessFlags2 as A;
        use vk::PipelineStageFlags2 as S;
        let tests = S::EARLY_FRAGMENT_TESTS | S::LATE_FRAGMENT_TESTS;
        let (stages, reads, writes, layout) = match self {
            ImageUse::Undefined => (S::NONE, A::NONE, A::NONE, vk::ImageLayout::UNDEFINED),
            ImageUse::ColorAttachment => (
                S::COLOR_ATTACHMENT_OUTPUT,
                A::COLOR_ATTACHMENT_READ,
                A::COLOR_ATTACHMENT_WRITE,
                vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL,
            ),
            ImageUse::DepthStencilAttachment => (
                tests,
                A::DEPTH_STENCIL_ATTACHMENT_READ,
                A::DEPTH_STENCIL_ATTACHMENT_WRITE,
                vk::ImageLayout::DEPTH_STENCIL_ATTACHMENT_OPTIMAL,
            ),
            ImageUse::DepthAttachment => (
                tests,
                A::DEPTH_STENCIL_ATTACHMENT_READ,
                A::DEPTH_STENCIL_ATTACHMENT_WRITE,
                vk::ImageLayout::DEPTH_ATTACHMENT_OPTIMAL,
            ),
            ImageUse::FragmentRead => (
                S::FRAGMENT_SHADER,
                A::SHADER_SAMPLED_READ,
                A::NONE,
                vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
            ),
            ImageUse::TransferSrc => (
                S::COPY,
                A::TRANSFER_READ,
                A::NONE,
                vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
            ),
            ImageUse::TransferDst => (
                S::COPY,
                A::NONE,
                A::TRANSFER_WRITE,
                vk::ImageLayout::TRANSFER_DST_OPTIMAL,
            ),
            ImageUse::Present => (
                S::COLOR_ATTACHMENT_OUTPUT,
                A::NONE,
                A::NONE,
                vk::ImageLayout::PRESENT_SRC_KHR,
            ),
        };
        UseInfo {
            stages,
            reads,
            writes,
            layout,
        }
    }

    pub(crate) fn layout(self) -> vk::ImageLayout {
        self.info().layout
    }

    pub(crate) fn from_u8(v: u8) -> ImageUse {
        [
            ImageUse::Undefined,
            ImageUse::ColorAttachment,
            ImageUse::DepthStencilAttachment,
            ImageUse::DepthAttachment,
            ImageUse::FragmentRead,
            ImageUse::TransferSrc,
            ImageUse::TransferDst,
            ImageUse::Present,
        ][v as usize]
    }
}

/// How an attachment starts a rendering: the plan's (`plan/pass.rs`).
pub use crate::plan::Load;

/// One attachment of a rendering: an image (or one layer of an array image) in the use
/// the caller made it ready for with [`Cmd::use_image`].
#[derive(Clone, Copy)]
pub struct Attachment<'a> {
    pub image: &'a Image,
    pub layer: Option<u32>,
    pub load: Load,
    /// False: the contents are not needed after the rendering.
    pub store: bool,
}

impl<'a> Attachment<'a> {
    pub fn new(image: &'a Image, load: Load) -> Attachment<'a> {
        Attachment {
            image,
            layer: None,
            load,
            store: true,
        }
    }

    pub fn layer(mut self, layer: u32) -> Attachment<'a> {
        self.layer = Some(layer);
        self
    }

    pub fn discard_after(mut self) -> Attachment<'a> {
        self.store = false;
        self
    }

    /// As Vulkan takes it, the image in `layout` (its use at this point of the recording).
    pub(super) fn raw(&self, layout: vk::ImageLayout) -> vk::RenderingAttachmentInfo<'static> {
        let view = match self.layer {
            Some(l) => self.image.layer_views[l as usize],
            None => self.image.view,
        };
        let (load, clear) = match self.load {
            Load::Keep => (vk::AttachmentLoadOp::LOAD, vk::ClearValue::default()),
            Load::DontCare => (vk::AttachmentLoadOp::DONT_CARE, vk::ClearValue::default()),
            Load::Color(float32) => (
                vk::AttachmentLoadOp::CLEAR,
                vk::ClearValue {
                    color: vk::ClearColorValue { float32 },
                },
            ),
            Load::Uint(uint32) => (
                vk::AttachmentLoadOp::CLEAR,
                vk::ClearValue {
                    color: vk::ClearColorValue { uint32 },
                },
            ),
            Load::DepthStencil { depth, stencil } => (
                vk::AttachmentLoadOp::CLEAR,
                vk::ClearValue {
                    depth_stencil: vk::ClearDepthStencilValue { depth, stencil },
                },
            ),
        };
        vk::RenderingAttachmentInfo::default()
            .image_view(view)
            .image_layout(layout)
            .load_op(load)
            .store_op(if self.store {
                vk::AttachmentStoreOp::STORE
            } else {
                vk::AttachmentStoreOp::DONT_CARE
            })
            .clear_value(clear)
    }
}

/// A dynamic rendering: its colour attachments, its depth (and stencil, when the format has
/// one) attachment, and the area drawn (the whole first attachment unless given).
#[derive(Clone, Copy)]
pub struct Rendering<'a> {
    pub colors: &'a [Attachment<'a>],
    pub depth: Option<Attachment<'a>>,
    pub size: Option<(u32, u32)>,
}
