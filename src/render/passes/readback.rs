//! Copies to the host: the encoded image (4 bytes a pixel), or the debug light's stencil
//! counts (1 byte a pixel), each followed by the barrier that makes them visible to the
//! host once the frame's fence has signalled.

use crate::vk::{Buffer, Cmd, Contents, Image, ImageUse};

pub fn encoded(cmd: &Cmd, encoded: &Image, buffer: &Buffer) {
    cmd.use_image(encoded, ImageUse::TransferSrc, Contents::Keep);
    cmd.copy_image_to_buffer(encoded, false, buffer);
    cmd.host_read_barrier();
}

pub fn stencil(cmd: &Cmd, depth: &Image, buffer: &Buffer) {
    cmd.use_image(depth, ImageUse::TransferSrc, Contents::Keep);
    cmd.copy_image_to_buffer(depth, true, buffer);
    cmd.host_read_barrier();
}
