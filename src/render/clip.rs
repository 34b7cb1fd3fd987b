//! Vulkan's clip-space convention, applied on top of the backend-neutral views of
//! `plan/` (y up, depth in [0, 1]): Vulkan's y axis points down the framebuffer, so every
//! view's y is negated. Negation is exact, so a matrix and its corrected form describe
//! the same pixels bit for bit.

use glam::{Mat4, Vec4};

pub const VULKAN_CLIP: Mat4 = Mat4::from_cols(
    Vec4::new(1.0, 0.0, 0.0, 0.0),
    Vec4::new(0.0, -1.0, 0.0, 0.0),
    Vec4::new(0.0, 0.0, 1.0, 0.0),
    Vec4::new(0.0, 0.0, 0.0, 1.0),
);
