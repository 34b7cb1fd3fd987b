//! The SPIR-V that build.rs compiled from shaders-glsl/, and the formats the shaders write.

use crate::vk::raw;

macro_rules! spirv {
    ($file:literal) => {
        include_bytes!(concat!(env!("OUT_DIR"), "/", $file, ".spv"))
    };
}

pub const SCENE_VERT: &[u8] = spirv!("scene.vert");
pub const OPAQUE_FRAG: &[u8] = spirv!("opaque.frag");
pub const LIGHTING_FRAG: &[u8] = spirv!("lighting.frag");
pub const SHADOW_DEPTH_VERT: &[u8] = spirv!("shadow_depth.vert");
pub const VOLUME_VERT: &[u8] = spirv!("volume.vert");
pub const FULLSCREEN_VERT: &[u8] = spirv!("fullscreen.vert");
pub const ENCODE_FRAG: &[u8] = spirv!("encode.frag");
pub const ENCODE_MS_FRAG: &[u8] = spirv!("encode_ms.frag");

pub const HDR_FORMAT: raw::Format = raw::Format::R16G16B16A16_SFLOAT;
pub const ENCODED_FORMAT: raw::Format = raw::Format::R8G8B8A8_UINT;
pub const SHADOW_FORMAT: raw::Format = raw::Format::D32_SFLOAT;
