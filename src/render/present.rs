//! A frame's last pass in a window: the encoded image drawn onto the acquired swapchain
//! image (present.frag, code for code into a UNORM format), optionally copied to the host
//! as the screenshot of what is presented, then handed to the presentation engine.

use crate::vk::{Attachment, Buffer, Cmd, Contents, Image, ImageUse, Load, Pipeline, Rendering};

pub fn record(
    cmd: &Cmd,
    pipeline: &Pipeline,
    encoded: &Image,
    swapchain_image: &Image,
    screenshot: Option<&Buffer>,
) {
    cmd.use_image(encoded, ImageUse::FragmentRead, Contents::Keep);
    cmd.use_image(
        swapchain_image,
        ImageUse::ColorAttachment,
        Contents::Discard,
    );
    cmd.begin_rendering(&Rendering {
        colors: &[Attachment::new(swapchain_image, Load::Keep)],
        depth: None,
        size: None,
    });
    cmd.bind_pipeline(pipeline);
    cmd.set_faces(true, false);
    cmd.draw(3);
    cmd.end_rendering();
    if let Some(buffer) = screenshot {
        cmd.use_image(swapchain_image, ImageUse::TransferSrc, Contents::Keep);
        cmd.copy_image_to_buffer(swapchain_image, false, buffer);
        cmd.host_read_barrier();
    }
    cmd.use_image(swapchain_image, ImageUse::Present, Contents::Keep);
}
