//! The SPIR-V that build.rs compiled from shaders-glsl/.

macro_rules! spirv {
    ($file:literal) => {
        include_bytes!(concat!(env!("OUT_DIR"), "/", $file, ".spv"))
    };
}

pub const SCENE_VERT: &[u8] = spirv!("scene.vert");
/// D2's casters read by instance (shadow_depth.vert says why).
pub const SHADOW_DEPTH_VERT: &[u8] = spirv!("shadow_depth.vert.DRAW_BY_INSTANCE");
pub const VOLUME_VERT: &[u8] = spirv!("volume.vert");
pub const PLANAR_VERT: &[u8] = spirv!("planar.vert");
pub const FULLSCREEN_VERT: &[u8] = spirv!("fullscreen.vert");
pub const DEPTH_AMBIENT_FRAG: &[u8] = spirv!("depth_ambient.frag");
pub const GBUFFER_FRAG: &[u8] = spirv!("gbuffer.frag");
pub const FORWARD_LIGHTING_FRAG: &[u8] = spirv!("forward_lighting.frag");
pub const FORWARD_ENCODED_FRAG: &[u8] = spirv!("forward_encoded.frag");
// The builds that read gl_PrimitiveID, for flat and Gouraud shading (include/primitive.glsl).
pub const GBUFFER_TRIANGLES_FRAG: &[u8] = spirv!("gbuffer.frag.TRIANGLES");
// The depth step with an environment light, evaluated per surface model.
pub const DEPTH_AMBIENT_TRIANGLES_FRAG: &[u8] = spirv!("depth_ambient.frag.TRIANGLES");
pub const FORWARD_LIGHTING_TRIANGLES_FRAG: &[u8] = spirv!("forward_lighting.frag.TRIANGLES");
pub const FORWARD_ENCODED_TRIANGLES_FRAG: &[u8] = spirv!("forward_encoded.frag.TRIANGLES");
// Flat and Gouraud forward steps whose terms come from before the fragment stage
// (include/vertex_terms.glsl): the vertex stage for Gouraud, the geometry stage for flat.
pub const GOURAUD_VERT: &[u8] = spirv!("gouraud.vert");
pub const FLAT_GEOM: &[u8] = spirv!("flat.geom");
pub const FORWARD_LIGHTING_PER_VERTEX_FRAG: &[u8] = spirv!("forward_lighting.frag.PER_VERTEX");
pub const FORWARD_ENCODED_PER_VERTEX_FRAG: &[u8] = spirv!("forward_encoded.frag.PER_VERTEX");
// T2/T3: a transparent surface's own lit value, blended over what lies behind it.
pub const TRANSPARENT_FRAG: &[u8] = spirv!("transparent.frag");
pub const TRANSPARENT_TRIANGLES_FRAG: &[u8] = spirv!("transparent.frag.TRIANGLES");
pub const TRANSPARENT_PER_VERTEX_FRAG: &[u8] = spirv!("transparent.frag.PER_VERTEX");
// T4 `exact`: a layer's farthest depth, and that depth stored as the scene's.
pub const PEEL_DEPTH_FRAG: &[u8] = spirv!("peel_depth.frag");
pub const PEEL_STORE_FRAG: &[u8] = spirv!("peel_store.frag");
// T4 `exact`: one code a transparent fragment, into the layer counts.
pub const LAYER_COUNT_FRAG: &[u8] = spirv!("layer_count.frag");
// glTF MASK (include/kd_texture.glsl): the cut-off where a program has no fragment stage of
// its own (the camera's derivatives, or level 0 for casters), and T4's masked surfaces.
pub const ALPHA_MASK_FRAG: &[u8] = spirv!("alpha_mask.frag");
pub const ALPHA_MASK_CASTER_FRAG: &[u8] = spirv!("alpha_mask.frag.CASTER");
pub const PEEL_DEPTH_MASKED_FRAG: &[u8] = spirv!("peel_depth.frag.MASKED");
pub const LAYER_COUNT_MASKED_FRAG: &[u8] = spirv!("layer_count.frag.MASKED");
// `background = "environment"`: the environment each pixel's ray sees.
pub const BACKGROUND_VERT: &[u8] = spirv!("background.vert");
pub const BACKGROUND_FRAG: &[u8] = spirv!("background.frag");
// Shadows on glass: 1 where a stencilled light's count is 0.
pub const GLASS_LIT_FRAG: &[u8] = spirv!("glass_lit.frag");
// A window's present pass: the encoded codes onto a UNORM swapchain image.
pub const PRESENT_FRAG: &[u8] = spirv!("present.frag");
pub const DEFERRED_LIGHTING_FRAG: &[u8] = spirv!("deferred_lighting.frag");
pub const DEFERRED_ENCODE_FRAG: &[u8] = spirv!("deferred_encode.frag");
pub const ENCODE_FRAG: &[u8] = spirv!("encode.frag");
pub const DARKEN_FRAG: &[u8] = spirv!("darken.frag");
pub const ENCODE_MS_FRAG: &[u8] = spirv!("encode_ms.frag");
pub const COMPOSITE_MIRROR_FRAG: &[u8] = spirv!("composite_mirror.frag");
pub const COMPOSITE_MIRROR_MULTISAMPLE_FRAG: &[u8] = spirv!("composite_mirror.frag.MULTISAMPLE");
// The linear readback at 4 samples: their average.
pub const RESOLVE_FRAG: &[u8] = spirv!("resolve.frag");
