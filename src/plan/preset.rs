//! The fixed-function state of every pipeline, as values: one named preset per technique
//! (depth test and write, stencil ops, masks and reference, blending, culling, depth bias and
//! clamp), each with its reason. Both backends translate a [`FixedFunction`] as it is (ash
//! into `VkPipeline*StateCreateInfo`, wgpu into its `DepthStencilState`, `BlendState` and
//! `PrimitiveState`), so the stencil bits of `config.rs` are laid out here alone.
//!
//! What is not here: the front face, which follows from the draw (a mirrored model) and the
//! view (a mirror's reflected one), and the sample count, which is the pass's attachments'.
//! Clip distances are the vertex shaders' (scene.vert, planar.vert): no state selects them.

use crate::config::{
    PLANAR_LIFT_DEPTH_BIAS_CONSTANT, PLANAR_LIFT_DEPTH_BIAS_SLOPE, SHADOW_MAP_DEPTH_BIAS_CONSTANT,
    SHADOW_MAP_DEPTH_BIAS_SLOPE, STENCIL_MIRROR_BIT, STENCIL_PLANAR_RECEIVER_BIT,
    STENCIL_VOLUME_COUNT_MASK,
};
use crate::scene::Transparency;

/// A depth or stencil comparison: the new value `op` the stored one.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Compare {
    Less,
    Equal,
    Greater,
    NotEqual,
    Always,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum StencilOp {
    Keep,
    Zero,
    Replace,
    IncrementWrap,
    DecrementWrap,
}

/// What the stencil does on one face: the test, and the op when it fails, when the depth
/// test fails, when both pass.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct StencilFace {
    pub compare: Compare,
    pub fail: StencilOp,
    pub depth_fail: StencilOp,
    pub pass: StencilOp,
}

impl StencilFace {
    /// Tests `compare`, writes nothing.
    const fn test(compare: Compare) -> StencilFace {
        StencilFace {
            compare,
            fail: StencilOp::Keep,
            depth_fail: StencilOp::Keep,
            pass: StencilOp::Keep,
        }
    }
}

/// The stencil state: each face's ops, and one compare mask, write mask and reference for
/// both (wgpu has no other; the reference is set on the pass there).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Stencil {
    pub front: StencilFace,
    pub back: StencilFace,
    pub compare_mask: u32,
    pub write_mask: u32,
    pub reference: u32,
}

impl Stencil {
    const fn both(
        face: StencilFace,
        compare_mask: u32,
        write_mask: u32,
        reference: u32,
    ) -> Stencil {
        Stencil {
            front: face,
            back: face,
            compare_mask,
            write_mask,
            reference,
        }
    }
}

/// How a pipeline's colour output meets what its first colour attachment holds (the others,
/// the G-buffer's, are overwritten). Blends change the colour alone; alpha is kept.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Blend {
    /// Overwrite.
    None,
    /// dst + src: every light adds its term onto what the steps before wrote.
    Additive,
    /// dst * src: D1's darken step scales what every light wrote.
    Multiply,
    /// T2 with the blend constant C = k_t: src (1 - C) + dst C.
    Interpolated,
    /// T2 with k_t per pixel, the shader's alpha a = 1 - k_t: src a + dst (1 - a).
    InterpolatedAlpha,
    /// T3 with the blend constant C = k_t O_t: src + dst C.
    Filtered,
    /// max(src, dst): T4's depth peeling keeps the farthest depth of a layer.
    Max,
}

impl Blend {
    /// Whether it reads the blend constant (set per draw: the material's).
    pub fn uses_constant(self) -> bool {
        matches!(self, Blend::Interpolated | Blend::Filtered)
    }
}

/// Which faces are culled.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Culling {
    /// The back faces of one-sided surfaces (a two-sided material culls none).
    BackFaces,
    /// Neither: casters into shadow maps and onto planar receivers (each triangle blocks
    /// light either way), volumes (both faces count), full-screen triangles.
    None,
}

/// Slope-scaled depth bias: `constant` depth steps plus `slope` times the depth slope.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DepthBias {
    pub constant: f32,
    pub slope: f32,
}

/// A pipeline's fixed-function state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FixedFunction {
    /// `None`: no depth test (nor write).
    pub depth_test: Option<Compare>,
    pub depth_write: bool,
    /// Clamp depth instead of clipping at the near and far planes.
    pub depth_clamp: bool,
    pub depth_bias: Option<DepthBias>,
    pub stencil: Option<Stencil>,
    pub blend: Blend,
    pub culling: Culling,
}

const BASE: FixedFunction = FixedFunction {
    depth_test: None,
    depth_write: false,
    depth_clamp: false,
    depth_bias: None,
    stencil: None,
    blend: Blend::None,
    culling: Culling::None,
};

/// D3 pass 3: lit where the count bits are 0; the other bits are ignored by the mask.
const COUNT_ZERO: Stencil = Stencil::both(
    StencilFace::test(Compare::Equal),
    STENCIL_VOLUME_COUNT_MASK,
    0,
    0,
);

/// The named presets. Each `Preset` is one technique's state; a pipeline key pairs it with
/// whether the draw is a mirror's reflected view's ([`Fixed::in_mirror`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Preset {
    /// The depth step (depth + ambient, the G-buffer) and the one-pass frame: depth LESS
    /// and written, back faces of one-sided surfaces culled.
    Opaque,
    /// One light (or a loop of lights) added onto the depth step's: depth EQUAL so only the
    /// visible surface is shaded, no depth writes, additive blending.
    AdditiveLight,
    /// `AdditiveLight` where the stencil says the pixel is lit: the count bits are 0.
    AdditiveLightStencilled,
    /// A deferred lighting step: a full-screen triangle at depth 1 (fullscreen.vert) tested
    /// GREATER against the scene's depth shades exactly the pixels some surface covers (the
    /// background keeps its cleared 1.0 and fails), additively.
    LightOverSurfaces,
    /// `LightOverSurfaces` where the count bits are 0.
    LightOverSurfacesStencilled,
    /// The fused last step of a deferred frame: over the surfaces, overwriting the
    /// target cleared to the background's code.
    EncodeOverSurfaces,
    /// A full-screen triangle with no depth and no blending: encode, resolve, present.
    FullScreen,
    /// `background = "environment"`: a full-screen triangle at depth 1 tested EQUAL
    /// against the scene's depth, so exactly the pixels no surface covers (still at the
    /// cleared, or in a mirror reset, 1.0) are overwritten; no depth writes.
    Background,
    /// T2-T4: a transparent surface over the lit opaque scene, depth-tested LESS against it
    /// (a surface behind an opaque one adds nothing) and writing no depth, so every
    /// transparent surface in front is blended with its material's constant; `peeled`:
    /// EQUAL to the depth the peeling step stored for the layer instead; `per_pixel`: T2
    /// with the shader's alpha for 1 - k_t (`Blend::InterpolatedAlpha`) instead of the
    /// constant.
    Transparent {
        equation: Transparency,
        peeled: bool,
        per_pixel: bool,
    },
    /// T4 `exact` step 1: transparent surfaces nearer than the scene's depth (LESS, no
    /// writes) keep their farthest depth in the peel layer (MAX).
    PeelDepth,
    /// T4 `exact`, before the first layer: the transparent surfaces as step 1 draws them
    /// (LESS, no writes, culled alike), each fragment adding one to its pixel's count, so
    /// the count is how many fragments the peeling can find there (`plan/peel.rs`).
    LayerCount,
    /// T4 `exact` step 2: a full-screen triangle writing the peel layer's depth as the
    /// scene's (depth ALWAYS, written), whatever was there.
    PeelStore,
    /// Shadows on glass, `sorted`: one transparent object's nearest depth into the glass
    /// depth (LESS, written), culled as it is shaded; no colour, no stencil.
    GlassNearestDepth,
    /// Shadows on glass: a full-screen triangle, no depth test, writing 1 into the light's
    /// layer of the glass-lit mask (cleared to 0) where the count bits are 0.
    GlassLit,
    /// D2: the casters' depth from a light, clamped so casters in front of the light's near
    /// plane still land in the map, with slope-scaled bias against acne; no culling.
    ShadowDepth,
    /// D3 depth-fail ("Carmack's reverse"): the volumes with depth LESS and no writes;
    /// where a volume face lies behind the visible surface (the depth test fails) back
    /// faces increment and front faces decrement the count bits, wrapping. A pixel is in
    /// shadow iff its count ends non-zero. Both faces count; depth clamped (far caps).
    VolumeDepthFail,
    /// D3 depth-pass: the faces in front of the visible surface, front +1 and back -1.
    /// Wrong when the camera sits inside a volume; `auto` picks it only when it cannot.
    VolumeDepthPass,
    /// Zeroes the count bits and nothing else: a clear of the attachment ignores the write
    /// mask, so a full-screen draw with op ZERO under the count mask clears between lights
    /// while the planar and mirror bits survive.
    StencilClearCounts,
    /// D1, per receiver: sets (`PlanarMarkReceiver`) or clears the planar bit on the
    /// receiver's visible pixels: depth EQUAL against the depth step's depth (the same
    /// position function, so exactly those pixels pass); no colour, no depth writes, the
    /// other bits untouched.
    PlanarMarkReceiver,
    PlanarUnmarkReceiver,
    /// D1: the casters flattened onto a receiver's plane set the count to 1 where the
    /// planar bit marks the receiver (`clip`): the lecture's stencil clip, counted once
    /// however many flattened triangles cover a pixel (REPLACE). Clipped and lifted, no
    /// depth test: the mark holds the receiver's visible pixels, so nothing fights their
    /// depth. Unclipped, the count is set wherever a flattened caster is in front of the
    /// scene (depth LESS, lifted toward the camera by `lift`'s bias), past the receiver's
    /// edge too; unlifted, the shadow is tested LESS against its receiver's very depth and
    /// fights it pixel by pixel: the lecture's two failures, drawn on purpose. Cull none.
    PlanarShadow {
        clip: bool,
        lift: bool,
    },
    /// D1 darken: a full-screen triangle, no depth test, drawn where the count bits are not
    /// 0, each sample by its own stencil, multiplying what the HDR target holds.
    DarkenPlanarShadows,
    /// L1: the mirror drawn against the camera's depth sets the mirror bit on exactly its
    /// visible pixels (as `PlanarMarkReceiver` does the planar bit).
    MarkMirror,
    /// L1: a full-screen triangle at depth 1 written with depth ALWAYS where the mirror bit
    /// is set: the marked pixels' depth back at the far plane, so the reflected scene is
    /// depth-tested there as if nothing had been drawn.
    ResetDepthInMirror,
    /// L1 with transparency: the mirror drawn again with depth ALWAYS where the mirror bit
    /// is set, its own depth written back over the reflected scene's, so the camera's
    /// transparent surfaces are tested against the mirror (before the composite).
    RestoreDepthInMirror,
    /// L1: a full-screen triangle where the mirror bit is set, the bit zeroed as it passes
    /// (the next mirror starts from a clear bit), ks times the reflection added.
    CompositeMirror,
}

impl Preset {
    pub fn state(self) -> FixedFunction {
        use Compare as C;
        use StencilOp as Op;
        let opaque = FixedFunction {
            depth_test: Some(C::Less),
            depth_write: true,
            culling: Culling::BackFaces,
            ..BASE
        };
        let additive = FixedFunction {
            depth_test: Some(C::Equal),
            blend: Blend::Additive,
            culling: Culling::BackFaces,
            ..BASE
        };
        let over_surfaces = FixedFunction {
            depth_test: Some(C::Greater),
            ..BASE
        };
        // Sets or clears `bit` where the surface drawn is the visible one (depth EQUAL).
        let bit_where_visible = |bit: u32, set: bool| FixedFunction {
            depth_test: Some(C::Equal),
            stencil: Some(Stencil::both(
                StencilFace {
                    pass: Op::Replace,
                    ..StencilFace::test(C::Always)
                },
                0,
                bit,
                if set { bit } else { 0 },
            )),
            culling: Culling::BackFaces,
            ..BASE
        };
        // D3: both faces' ops on the count bits.
        let volume = |front: StencilFace, back: StencilFace| FixedFunction {
            depth_test: Some(C::Less),
            depth_clamp: true,
            stencil: Some(Stencil {
                front,
                back,
                compare_mask: STENCIL_VOLUME_COUNT_MASK,
                write_mask: STENCIL_VOLUME_COUNT_MASK,
                reference: 0,
            }),
            ..BASE
        };
        let count = |depth_fail, pass| StencilFace {
            depth_fail,
            pass,
            ..StencilFace::test(C::Always)
        };
        let depth_always = FixedFunction {
            depth_test: Some(C::Always),
            depth_write: true,
            ..BASE
        };
        match self {
            Preset::Opaque => opaque,
            Preset::AdditiveLight => additive,
            Preset::AdditiveLightStencilled => FixedFunction {
                stencil: Some(COUNT_ZERO),
                ..additive
            },
            Preset::LightOverSurfaces => FixedFunction {
                blend: Blend::Additive,
                ..over_surfaces
            },
            Preset::LightOverSurfacesStencilled => FixedFunction {
                blend: Blend::Additive,
                stencil: Some(COUNT_ZERO),
                ..over_surfaces
            },
            Preset::EncodeOverSurfaces => over_surfaces,
            Preset::FullScreen => BASE,
            Preset::Background => FixedFunction {
                depth_test: Some(C::Equal),
                ..BASE
            },
            Preset::Transparent {
                equation,
                peeled,
                per_pixel,
            } => FixedFunction {
                depth_test: Some(if peeled { C::Equal } else { C::Less }),
                blend: match equation {
                    Transparency::Interpolated if per_pixel => Blend::InterpolatedAlpha,
                    Transparency::Interpolated => Blend::Interpolated,
                    Transparency::Filtered => Blend::Filtered,
                },
                culling: Culling::BackFaces,
                ..BASE
            },
            Preset::PeelDepth => FixedFunction {
                depth_test: Some(C::Less),
                blend: Blend::Max,
                culling: Culling::BackFaces,
                ..BASE
            },
            Preset::LayerCount => FixedFunction {
                blend: Blend::Additive,
                ..Preset::PeelDepth.state()
            },
            Preset::PeelStore => depth_always,
            Preset::GlassNearestDepth => FixedFunction {
                depth_test: Some(C::Less),
                depth_write: true,
                culling: Culling::BackFaces,
                ..BASE
            },
            Preset::GlassLit => FixedFunction {
                stencil: Some(COUNT_ZERO),
                ..BASE
            },
            Preset::ShadowDepth => FixedFunction {
                depth_test: Some(C::Less),
                depth_write: true,
                depth_clamp: true,
                depth_bias: Some(DepthBias {
                    constant: SHADOW_MAP_DEPTH_BIAS_CONSTANT,
                    slope: SHADOW_MAP_DEPTH_BIAS_SLOPE,
                }),
                ..BASE
            },
            Preset::VolumeDepthFail => volume(
                count(Op::DecrementWrap, Op::Keep),
                count(Op::IncrementWrap, Op::Keep),
            ),
            Preset::VolumeDepthPass => volume(
                count(Op::Keep, Op::IncrementWrap),
                count(Op::Keep, Op::DecrementWrap),
            ),
            Preset::StencilClearCounts => FixedFunction {
                depth_test: Some(C::Always),
                stencil: Some(Stencil::both(
                    StencilFace {
                        compare: C::Always,
                        fail: Op::Zero,
                        depth_fail: Op::Zero,
                        pass: Op::Zero,
                    },
                    0,
                    STENCIL_VOLUME_COUNT_MASK,
                    0,
                )),
                ..BASE
            },
            Preset::PlanarMarkReceiver => bit_where_visible(STENCIL_PLANAR_RECEIVER_BIT, true),
            Preset::PlanarUnmarkReceiver => bit_where_visible(STENCIL_PLANAR_RECEIVER_BIT, false),
            Preset::PlanarShadow { clip, lift } => FixedFunction {
                stencil: Some(Stencil::both(
                    StencilFace {
                        pass: Op::Replace,
                        ..StencilFace::test(if clip { C::Equal } else { C::Always })
                    },
                    STENCIL_PLANAR_RECEIVER_BIT,
                    STENCIL_VOLUME_COUNT_MASK,
                    // The planar bit for the compare, a count of 1 for the write.
                    STENCIL_PLANAR_RECEIVER_BIT | 1,
                )),
                depth_test: (!clip || !lift).then_some(C::Less),
                depth_bias: (lift && !clip).then_some(DepthBias {
                    constant: PLANAR_LIFT_DEPTH_BIAS_CONSTANT,
                    slope: PLANAR_LIFT_DEPTH_BIAS_SLOPE,
                }),
                ..BASE
            },
            Preset::DarkenPlanarShadows => FixedFunction {
                stencil: Some(Stencil::both(
                    StencilFace::test(C::NotEqual),
                    STENCIL_VOLUME_COUNT_MASK,
                    0,
                    0,
                )),
                blend: Blend::Multiply,
                ..BASE
            },
            Preset::MarkMirror => bit_where_visible(STENCIL_MIRROR_BIT, true),
            Preset::ResetDepthInMirror => Fixed::in_mirror(depth_always),
            Preset::RestoreDepthInMirror => Fixed::in_mirror(FixedFunction {
                culling: Culling::BackFaces,
                ..depth_always
            }),
            Preset::CompositeMirror => FixedFunction {
                stencil: Some(Stencil::both(
                    StencilFace {
                        pass: Op::Zero,
                        ..StencilFace::test(C::Equal)
                    },
                    STENCIL_MIRROR_BIT,
                    STENCIL_MIRROR_BIT,
                    STENCIL_MIRROR_BIT,
                )),
                blend: Blend::Additive,
                ..BASE
            },
        }
    }
}

/// A preset as a draw uses it: in a mirror's reflected view, restricted to the pixels the
/// mirror bit marks.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Fixed {
    pub preset: Preset,
    pub in_mirror: bool,
}

impl Fixed {
    pub fn new(preset: Preset, in_mirror: bool) -> Fixed {
        Fixed { preset, in_mirror }
    }

    pub fn state(self) -> FixedFunction {
        let s = self.preset.state();
        match self.in_mirror {
            true => Fixed::in_mirror(s),
            false => s,
        }
    }

    /// `s` restricted to the pixels the mirror bit marks: the bit joins the compare of an
    /// EQUAL stencil test (a stencilled light's count = 0 becomes count = 0 and mirror
    /// set), or makes the only test.
    fn in_mirror(s: FixedFunction) -> FixedFunction {
        let stencil = match s.stencil {
            Some(st) => {
                debug_assert!(
                    st.front.compare == Compare::Equal && st.back.compare == Compare::Equal
                );
                Stencil {
                    compare_mask: st.compare_mask | STENCIL_MIRROR_BIT,
                    reference: st.reference | STENCIL_MIRROR_BIT,
                    ..st
                }
            }
            None => Stencil::both(
                StencilFace::test(Compare::Equal),
                STENCIL_MIRROR_BIT,
                0,
                STENCIL_MIRROR_BIT,
            ),
        };
        FixedFunction {
            stencil: Some(stencil),
            ..s
        }
    }
}
