//! The SPIR-V the wgpu backend draws with: build.rs's `.wgpu.spv` builds of the same GLSL
//! the ash backend takes (`WGPU` defined: SPIR-V 1.0, no debug info, which naga's SPIR-V
//! reader needs; the specialisation constants are set before naga reads a module,
//! specialize.rs), and the `.wgpu_instanced.spv` builds of those
//! that read the draw's records (`DRAW_BY_INSTANCE` also defined: the records come from the
//! storage buffers by instance, include/scene.glsl).

macro_rules! wgpu_spirv {
    ($file:literal) => {
        (
            $file,
            include_bytes!(concat!(env!("OUT_DIR"), "/", $file, ".wgpu.spv")).as_slice(),
        )
    };
}

macro_rules! wgpu_instanced_spirv {
    ($file:literal) => {
        (
            concat!($file, " (instanced)"),
            include_bytes!(concat!(env!("OUT_DIR"), "/", $file, ".wgpu_instanced.spv")).as_slice(),
        )
    };
}

/// Whether naga puts bounds checks into the shaders it translates: wgpu's default
/// (`create_shader_module`), kept so that the comparison is with wgpu as its users run it
/// (`senka bench` reports it in its machine block).
pub const NAGA_BOUNDS_CHECKS: bool = true;

/// How the backend hands wgpu its SPIR-V (`senka bench`'s `wgpu` and `wgpu-passthrough`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum ShaderPath {
    /// `create_shader_module`: naga reads each specialised module, validates it and writes
    /// the SPIR-V the driver gets (with its bounds checks): wgpu as its users run it.
    #[default]
    Naga,
    /// `create_shader_module_passthrough` (`Features::PASSTHROUGH_SHADERS`): the driver
    /// gets the specialised module itself, as the ash backend gives the driver its own, so
    /// ash against this is the API's cost alone and this against `Naga` naga's. (naga
    /// reads SPIR-V without adjusting its coordinate space: the frame's views are already
    /// in wgpu's clip space, so the same modules serve both paths.)
    Passthrough,
}

/// A module's name (its file, build variant and set) and its SPIR-V words as bytes.
pub type Module = (&'static str, &'static [u8]);

/// The modules of the steps that draw the scene, in one of the two ways a draw finds its
/// object and material (`DrawData`).
pub struct SceneModules {
    pub scene_vert: Module,
    pub shadow_depth_vert: Module,
    pub depth_ambient_frag: Module,
    /// With an environment light, for flat or Gouraud draws.
    pub depth_ambient_triangles_frag: Module,
    pub forward_encoded_frag: Module,
    // The builds that read gl_PrimitiveID, for flat and Gouraud shading (include/primitive.glsl):
    // naga takes no geometry stage, so flat shading is evaluated per pixel here, never flat.geom.
    pub forward_encoded_triangles_frag: Module,
    pub forward_lighting_frag: Module,
    pub forward_lighting_triangles_frag: Module,
    /// D3's volumes (its `Push` block is `VolumePush`).
    pub volume_vert: Module,
    /// The deferred frames' depth step, for Phong-shaded draws and (TRIANGLES) flat or
    /// Gouraud.
    pub gbuffer_frag: Module,
    pub gbuffer_triangles_frag: Module,
    /// D1: the flattened casters.
    pub planar_vert: Module,
    /// glTF MASK where a program has no fragment stage of its own: the camera's surfaces,
    /// and casters (level 0).
    pub alpha_mask_frag: Module,
    pub alpha_mask_caster_frag: Module,
}

/// Each draw binds its record at a dynamic offset of set 3 (`DrawData::DynamicOffsets`).
pub const DYNAMIC_OFFSETS: SceneModules = SceneModules {
    scene_vert: wgpu_spirv!("scene.vert"),
    shadow_depth_vert: wgpu_spirv!("shadow_depth.vert"),
    depth_ambient_frag: wgpu_spirv!("depth_ambient.frag"),
    depth_ambient_triangles_frag: wgpu_spirv!("depth_ambient.frag.TRIANGLES"),
    forward_encoded_frag: wgpu_spirv!("forward_encoded.frag"),
    forward_encoded_triangles_frag: wgpu_spirv!("forward_encoded.frag.TRIANGLES"),
    forward_lighting_frag: wgpu_spirv!("forward_lighting.frag"),
    forward_lighting_triangles_frag: wgpu_spirv!("forward_lighting.frag.TRIANGLES"),
    volume_vert: wgpu_spirv!("volume.vert"),
    gbuffer_frag: wgpu_spirv!("gbuffer.frag"),
    gbuffer_triangles_frag: wgpu_spirv!("gbuffer.frag.TRIANGLES"),
    planar_vert: wgpu_spirv!("planar.vert"),
    alpha_mask_frag: wgpu_spirv!("alpha_mask.frag"),
    alpha_mask_caster_frag: wgpu_spirv!("alpha_mask.frag.CASTER"),
};

/// Each draw's record read from the storage buffers by its instance (`DrawData::Instanced`).
pub const INSTANCED: SceneModules = SceneModules {
    scene_vert: wgpu_instanced_spirv!("scene.vert"),
    shadow_depth_vert: wgpu_instanced_spirv!("shadow_depth.vert"),
    depth_ambient_frag: wgpu_instanced_spirv!("depth_ambient.frag"),
    depth_ambient_triangles_frag: wgpu_instanced_spirv!("depth_ambient.frag.TRIANGLES"),
    forward_encoded_frag: wgpu_instanced_spirv!("forward_encoded.frag"),
    forward_encoded_triangles_frag: wgpu_instanced_spirv!("forward_encoded.frag.TRIANGLES"),
    forward_lighting_frag: wgpu_instanced_spirv!("forward_lighting.frag"),
    forward_lighting_triangles_frag: wgpu_instanced_spirv!("forward_lighting.frag.TRIANGLES"),
    volume_vert: wgpu_instanced_spirv!("volume.vert"),
    gbuffer_frag: wgpu_instanced_spirv!("gbuffer.frag"),
    gbuffer_triangles_frag: wgpu_instanced_spirv!("gbuffer.frag.TRIANGLES"),
    planar_vert: wgpu_instanced_spirv!("planar.vert"),
    alpha_mask_frag: wgpu_instanced_spirv!("alpha_mask.frag"),
    alpha_mask_caster_frag: wgpu_instanced_spirv!("alpha_mask.frag.CASTER"),
};

impl SceneModules {
    pub const fn all(&self) -> [Module; 14] {
        [
            self.scene_vert,
            self.shadow_depth_vert,
            self.depth_ambient_frag,
            self.depth_ambient_triangles_frag,
            self.forward_encoded_frag,
            self.forward_encoded_triangles_frag,
            self.forward_lighting_frag,
            self.forward_lighting_triangles_frag,
            self.volume_vert,
            self.gbuffer_frag,
            self.gbuffer_triangles_frag,
            self.planar_vert,
            self.alpha_mask_frag,
            self.alpha_mask_caster_frag,
        ]
    }
}

/// The full-screen steps' modules, which read no draw: one build for both ways.
pub const FULLSCREEN_VERT: Module = wgpu_spirv!("fullscreen.vert");
pub const ENCODE_FRAG: Module = wgpu_spirv!("encode.frag");
/// 4 samples: the HDR target's samples averaged, then encoded.
pub const ENCODE_MS_FRAG: Module = wgpu_spirv!("encode_ms.frag");
pub const DEFERRED_LIGHTING_FRAG: Module = wgpu_spirv!("deferred_lighting.frag");
pub const DEFERRED_ENCODE_FRAG: Module = wgpu_spirv!("deferred_encode.frag");
/// D1 darken's factor.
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
/// T4 `exact`: one code a transparent fragment, into the layer counts.
pub const LAYER_COUNT_FRAG: Module = wgpu_spirv!("layer_count.frag");
/// The two with glTF MASK's cut-off.
pub const PEEL_DEPTH_MASKED_FRAG: Module = wgpu_spirv!("peel_depth.frag.MASKED");
pub const LAYER_COUNT_MASKED_FRAG: Module = wgpu_spirv!("layer_count.frag.MASKED");
pub const GLASS_LIT_FRAG: Module = wgpu_spirv!("glass_lit.frag");
/// `background = "environment"`: the environment each pixel's ray sees.
pub const BACKGROUND_VERT: Module = wgpu_spirv!("background.vert");
pub const BACKGROUND_FRAG: Module = wgpu_spirv!("background.frag");
/// The linear readback at 4 samples: their average.
pub const RESOLVE_FRAG: Module = wgpu_spirv!("resolve.frag");

/// The modules shared by both sets: the full-screen steps', and the transparent steps'
/// fragment stages, which read the draw's record at its dynamic offset in both.
pub const FULL_SCREEN: [Module; 19] = [
    FULLSCREEN_VERT,
    ENCODE_FRAG,
    ENCODE_MS_FRAG,
    DEFERRED_LIGHTING_FRAG,
    DEFERRED_ENCODE_FRAG,
    DARKEN_FRAG,
    COMPOSITE_MIRROR_FRAG,
    COMPOSITE_MIRROR_MS_FRAG,
    TRANSPARENT_FRAG,
    TRANSPARENT_TRIANGLES_FRAG,
    PEEL_DEPTH_FRAG,
    PEEL_STORE_FRAG,
    LAYER_COUNT_FRAG,
    PEEL_DEPTH_MASKED_FRAG,
    LAYER_COUNT_MASKED_FRAG,
    GLASS_LIT_FRAG,
    RESOLVE_FRAG,
    BACKGROUND_VERT,
    BACKGROUND_FRAG,
];

/// Every module of both sets, for the CPU test that runs each through naga
/// (tests/wgpu_naga.rs).
pub fn all() -> Vec<Module> {
    let mut all = FULL_SCREEN.to_vec();
    all.extend(DYNAMIC_OFFSETS.all());
    all.extend(INSTANCED.all());
    all
}

/// The module specialised to `constants` (by constant_id; see specialize.rs) as naga reads
/// it.
pub fn parse(module: Module, constants: &[u32]) -> Result<naga::Module, String> {
    let (name, bytes) = module;
    let words = super::specialize::specialize(&bytemuck::pod_collect_to_vec(bytes), constants)
        .map_err(|e| format!("{name}: specialising: {e}"))?;
    naga::front::spv::Frontend::new(words.into_iter(), &naga::front::spv::Options::default())
        .parse()
        .map_err(|e| format!("{name}: naga's SPIR-V reader: {e}"))
}

/// The module specialised to `constants` as naga reads it, then validates it (what wgpu
/// does when a module is made, without a device): the error names the module.
pub fn check(module: Module, constants: &[u32]) -> Result<(), String> {
    let (name, _) = module;
    let parsed = parse(module, constants)?;
    naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::all(),
    )
    .validate(&parsed)
    .map_err(|e| format!("{name}: naga's validator: {e:?}"))?;
    Ok(())
}
