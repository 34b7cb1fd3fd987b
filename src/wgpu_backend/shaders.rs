//! The SPIR-V the wgpu backend draws with: build.rs's `.wgpu.spv` builds of the same GLSL
//! the ash backend takes (`WGPU` defined: no specialisation constants, SPIR-V 1.3, no debug
//! info, which naga's SPIR-V reader needs).

macro_rules! wgpu_spirv {
    ($file:literal) => {
        (
            $file,
            include_bytes!(concat!(env!("OUT_DIR"), "/", $file, ".wgpu.spv")).as_slice(),
        )
    };
}

/// Whether naga puts bounds checks into the shaders it translates: wgpu's default
/// (`create_shader_module`), kept so that the comparison is with wgpu as its users run it
/// (`senka bench` reports it in its machine block).
pub const NAGA_BOUNDS_CHECKS: bool = true;

/// A module's name (its file and build variant) and its SPIR-V words as bytes.
pub type Module = (&'static str, &'static [u8]);

pub const SCENE_VERT: Module = wgpu_spirv!("scene.vert");
pub const SHADOW_DEPTH_VERT: Module = wgpu_spirv!("shadow_depth.vert");
pub const FULLSCREEN_VERT: Module = wgpu_spirv!("fullscreen.vert");
pub const DEPTH_AMBIENT_FRAG: Module = wgpu_spirv!("depth_ambient.frag");
pub const FORWARD_ENCODED_FRAG: Module = wgpu_spirv!("forward_encoded.frag");
// The builds that read gl_PrimitiveID, for flat and Gouraud shading (include/primitive.glsl):
// naga takes no geometry stage, so flat shading is evaluated per pixel here, never flat.geom.
pub const FORWARD_ENCODED_TRIANGLES_FRAG: Module = wgpu_spirv!("forward_encoded.frag.TRIANGLES");
pub const FORWARD_LIGHTING_FRAG: Module = wgpu_spirv!("forward_lighting.frag");
pub const FORWARD_LIGHTING_TRIANGLES_FRAG: Module = wgpu_spirv!("forward_lighting.frag.TRIANGLES");
pub const ENCODE_FRAG: Module = wgpu_spirv!("encode.frag");
/// 4 samples: the HDR target's samples averaged, then encoded.
pub const ENCODE_MS_FRAG: Module = wgpu_spirv!("encode_ms.frag");
/// D3's volumes (its `Push` block is `VolumePush`).
pub const VOLUME_VERT: Module = wgpu_spirv!("volume.vert");
/// The deferred frames' depth step, for Phong-shaded draws and (TRIANGLES) flat or Gouraud.
pub const GBUFFER_FRAG: Module = wgpu_spirv!("gbuffer.frag");
pub const GBUFFER_TRIANGLES_FRAG: Module = wgpu_spirv!("gbuffer.frag.TRIANGLES");
pub const DEFERRED_LIGHTING_FRAG: Module = wgpu_spirv!("deferred_lighting.frag");
pub const DEFERRED_ENCODE_FRAG: Module = wgpu_spirv!("deferred_encode.frag");
/// D1: the flattened casters, and the darken style's factor.
pub const PLANAR_VERT: Module = wgpu_spirv!("planar.vert");
pub const DARKEN_FRAG: Module = wgpu_spirv!("darken.frag");
/// L1: ks times the reflection; 4 samples: each sample its own.
pub const COMPOSITE_MIRROR_FRAG: Module = wgpu_spirv!("composite_mirror.frag");
pub const COMPOSITE_MIRROR_MS_FRAG: Module = wgpu_spirv!("composite_mirror.frag.MULTISAMPLE");
/// T2-T4: a transparent surface's own lit value (TRIANGLES: flat and Gouraud per pixel).
pub const TRANSPARENT_FRAG: Module = wgpu_spirv!("transparent.frag");
pub const TRANSPARENT_TRIANGLES_FRAG: Module = wgpu_spirv!("transparent.frag.TRIANGLES");
/// T4 `exact`: a layer's depth, and the layer's depth as the scene's.
pub const PEEL_DEPTH_FRAG: Module = wgpu_spirv!("peel_depth.frag");
pub const PEEL_STORE_FRAG: Module = wgpu_spirv!("peel_store.frag");

/// Every module, for the CPU test that runs each through naga (tests/wgpu_naga.rs).
pub const ALL: [Module; 23] = [
    SCENE_VERT,
    SHADOW_DEPTH_VERT,
    FULLSCREEN_VERT,
    DEPTH_AMBIENT_FRAG,
    FORWARD_ENCODED_FRAG,
    FORWARD_ENCODED_TRIANGLES_FRAG,
    FORWARD_LIGHTING_FRAG,
    FORWARD_LIGHTING_TRIANGLES_FRAG,
    ENCODE_FRAG,
    ENCODE_MS_FRAG,
    VOLUME_VERT,
    GBUFFER_FRAG,
    GBUFFER_TRIANGLES_FRAG,
    DEFERRED_LIGHTING_FRAG,
    DEFERRED_ENCODE_FRAG,
    PLANAR_VERT,
    DARKEN_FRAG,
    COMPOSITE_MIRROR_FRAG,
    COMPOSITE_MIRROR_MS_FRAG,
    TRANSPARENT_FRAG,
    TRANSPARENT_TRIANGLES_FRAG,
    PEEL_DEPTH_FRAG,
    PEEL_STORE_FRAG,
];

/// The module's SPIR-V as naga reads it, then validates it (what wgpu does when a module is
/// made, without a device): the error names the module.
pub fn check(module: Module) -> Result<(), String> {
    let (name, bytes) = module;
    let parsed = naga::front::spv::parse_u8_slice(bytes, &naga::front::spv::Options::default())
        .map_err(|e| format!("{name}: naga's SPIR-V reader: {e}"))?;
    naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::all(),
    )
    .validate(&parsed)
    .map_err(|e| format!("{name}: naga's validator: {e:?}"))?;
    Ok(())
}
