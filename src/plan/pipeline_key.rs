//! What a pipeline is, as the plan decides it ([`PipelineKey`]): its program (which
//! shaders, with the vertex format they read), its fixed-function preset (`preset.rs`), its
//! specialisation, and the formats of the pass it draws in. Both backends build their
//! pipelines from these keys and look them up by the same keys (`pass.rs` makes them).

use super::preset::Fixed;
use super::targets::Format;
use super::variant::{OutputVariant, Variant};

/// What the shaders run by a draw call are.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Program {
    /// D2: shadow_depth.vert, no fragment stage.
    ShadowDepth,
    /// scene.vert + depth_ambient.frag: emissive + I_a k_a (L3).
    DepthAmbient,
    /// scene.vert + gbuffer.frag: ambient and each pixel's surface.
    GBuffer,
    /// forward_encoded.frag: the whole frame in one pass, encoded.
    ForwardEncoded,
    /// forward_lighting.frag: the scene again, its lights added.
    ForwardLighting,
    /// fullscreen.vert + deferred_lighting.frag: lights from the G-buffer.
    DeferredLighting,
    /// fullscreen.vert + deferred_encode.frag: lights from the G-buffer, then encode.
    DeferredEncode,
    /// fullscreen.vert + encode.frag (encode_ms.frag at 4 samples).
    Encode,
    /// scene.vert alone: a draw that writes only depth or stencil (D1's receiver marks,
    /// L1's mirror mark and its depth restored).
    SurfaceDepthStencil,
    /// fullscreen.vert alone: the count bits' clear, L1's depth reset.
    FullScreenDepthStencil,
    /// D3: volume.vert's volumes.
    Volume,
    /// D1: planar.vert's flattened casters.
    PlanarShadow,
    /// fullscreen.vert + darken.frag.
    Darken,
    /// fullscreen.vert + composite_mirror.frag (its multisample build at 4 samples).
    CompositeMirror,
    /// transparent.frag: T2/T3.
    Transparent,
    /// scene.vert + peel_depth.frag: T4 `exact`'s layer depth.
    PeelDepth,
    /// fullscreen.vert + peel_store.frag.
    PeelStore,
    /// scene.vert + layer_count.frag: T4 `exact`'s transparent fragments counted per pixel.
    LayerCount,
    /// fullscreen.vert + resolve.frag: the HDR target's 4 samples averaged.
    Resolve,
    /// fullscreen.vert + glass_lit.frag: 1 into a light's layer of the glass-lit mask.
    GlassLit,
    /// background.vert + background.frag: the environment a view's rays see.
    Background,
}

/// A mesh's vertex layout as the vertex stage reads it: the one format of the packed
/// lists (`SceneData::vertices`, `VolumeGeometry::vertices`), whose strides both backends
/// take from here.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum VertexFormat {
    /// No vertex buffer (full-screen triangles from gl_VertexIndex).
    None,
    /// Scene meshes: vec3 position, vec3 normal.
    PositionNormal,
    /// Shadow volumes: vec4 (xyz, w = 1 on the mesh, 0 extruded).
    Homogeneous,
}

/// One attribute of a vertex format: `components` 32-bit floats at `offset` bytes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct VertexAttribute {
    pub location: u32,
    pub components: u32,
    pub offset: u32,
}

impl VertexFormat {
    /// Its attributes, by shader location.
    pub const fn attributes(self) -> &'static [VertexAttribute] {
        const fn floats(location: u32, components: u32, first: u32) -> VertexAttribute {
            VertexAttribute {
                location,
                components,
                offset: 4 * first,
            }
        }
        const POSITION_NORMAL: [VertexAttribute; 2] = [floats(0, 3, 0), floats(1, 3, 3)];
        const HOMOGENEOUS: [VertexAttribute; 1] = [floats(0, 4, 0)];
        match self {
            VertexFormat::None => &[],
            VertexFormat::PositionNormal => &POSITION_NORMAL,
            VertexFormat::Homogeneous => &HOMOGENEOUS,
        }
    }

    /// Bytes from one vertex to the next.
    pub const fn stride(self) -> u32 {
        match self {
            VertexFormat::None => 0,
            VertexFormat::PositionNormal => (super::FLOATS_PER_VERTEX * 4) as u32,
            VertexFormat::Homogeneous => std::mem::size_of::<[f32; 4]>() as u32,
        }
    }
}

impl Program {
    pub fn vertex_format(self) -> VertexFormat {
        match self {
            Program::Volume => VertexFormat::Homogeneous,
            Program::DeferredLighting
            | Program::DeferredEncode
            | Program::Encode
            | Program::FullScreenDepthStencil
            | Program::Darken
            | Program::CompositeMirror
            | Program::PeelStore
            | Program::Resolve
            | Program::GlassLit
            | Program::Background => VertexFormat::None,
            _ => VertexFormat::PositionNormal,
        }
    }

    /// Whether a draw of a masked surface (glTF MASK) through it takes its cut-off: every
    /// program that draws the scene's surfaces. D3's volumes cannot (a caster's volume
    /// is built from its silhouette, docs/interface.md "glTF materials").
    pub fn maskable(self) -> bool {
        matches!(
            self,
            Program::ShadowDepth
                | Program::DepthAmbient
                | Program::GBuffer
                | Program::ForwardEncoded
                | Program::ForwardLighting
                | Program::SurfaceDepthStencil
                | Program::PlanarShadow
                | Program::Transparent
                | Program::PeelDepth
                | Program::LayerCount
        )
    }

    /// Whether it has a build that reads gl_PrimitiveID, which flat and Gouraud surfaces
    /// (their triangle's corners, include/primitive.glsl) and textured ones (their
    /// triangle's texture coordinates) take.
    pub fn has_triangle_build(self) -> bool {
        matches!(
            self,
            Program::GBuffer
                | Program::ForwardEncoded
                | Program::ForwardLighting
                | Program::Transparent
        )
    }
}

/// The constants a program is specialised to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Specialization {
    /// What the frame outputs alone: the shaders that evaluate no light.
    Output(OutputVariant),
    /// The lights and surface models of what a lit program draws.
    Lit(Variant),
}

impl Specialization {
    /// The constants in constant_id order (variant.glsl, output.glsl).
    pub fn constants(&self) -> Vec<u32> {
        match self {
            Specialization::Output(o) => o.constants().to_vec(),
            Specialization::Lit(v) => v.constants().to_vec(),
        }
    }
}

/// The formats and sample count of a pass's attachments: what a pipeline is built for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Attachments {
    pub colors: [Option<Format>; 3],
    pub depth: Option<Format>,
    pub samples: u32,
}

impl Attachments {
    pub fn colors(&self) -> impl Iterator<Item = Format> + '_ {
        self.colors.iter().flatten().copied()
    }
}

/// Everything a pipeline is, as the plan decides it: both backends build one per key and
/// look it up by the same key.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct PipelineKey {
    pub program: Program,
    pub fixed: Fixed,
    pub specialization: Specialization,
    /// The program's build that reads gl_PrimitiveID (`Program::has_triangle_build`).
    pub triangles: bool,
    pub attachments: Attachments,
    /// The frame's samples: its HDR and reflection targets' (set 2 reads them so).
    pub frame_samples: u32,
    /// It draws surfaces with an alpha cut-off (glTF MASK, `DrawGroup::masked`): its
    /// fragment stage discards what is cut off (a program without a fragment stage of
    /// its own takes alpha_mask.frag's), so every other pipeline keeps its fast path.
    pub masked: bool,
}

impl PipelineKey {
    /// kd_texture.glsl's `ALPHA_MODES`: bit 0 the cut-off, bit 1 T2's k_t per pixel.
    pub fn alpha_modes(&self) -> u32 {
        let per_pixel = self.fixed.state().blend == super::preset::Blend::InterpolatedAlpha;
        self.masked as u32 | (per_pixel as u32) << 1
    }

    /// Its specialisation constants in constant_id order: the specialisation's (0-15),
    /// then `ALPHA_MODES` (16).
    pub fn constants(&self) -> Vec<u32> {
        let mut c = self.specialization.constants();
        c.push(self.alpha_modes());
        c
    }
}
