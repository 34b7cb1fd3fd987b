//! The named presets of [`PipelineDesc`]: the fixed state of each technique (depth test,
//! stencil ops, blending), one function each, named after what it draws.

use super::{PipelineDesc, StencilFaces, VertexInput};
use crate::config::{STENCIL_MIRROR_BIT, STENCIL_PLANAR_RECEIVER_BIT, STENCIL_VOLUME_COUNT_MASK};
use ash::vk;

impl PipelineDesc {
    /// Depth + ambient/emissive pass of opaque geometry: LESS, writes depth and colour.
    pub fn opaque() -> PipelineDesc {
        PipelineDesc {
            depth_test: Some(vk::CompareOp::LESS),
            depth_write: true,
            ..Self::base("opaque")
        }
    }

    /// One light (or a loop of lights) added onto the opaque pass: depth EQUAL so only the
    /// visible surface is shaded, no depth writes, additive blending.
    pub fn additive_light() -> PipelineDesc {
        PipelineDesc {
            depth_test: Some(vk::CompareOp::EQUAL),
            ..Self::base("additive light")
        }
    }

    /// `additive_light` where the stencil says the pixel is lit: the volume count bits
    /// must be 0 (D3 pass 3). Other stencil bits are ignored by the compare mask.
    pub fn additive_light_stencilled() -> PipelineDesc {
        let lit = vk::StencilOpState {
            fail_op: vk::StencilOp::KEEP,
            pass_op: vk::StencilOp::KEEP,
            depth_fail_op: vk::StencilOp::KEEP,
            compare_op: vk::CompareOp::EQUAL,
            compare_mask: STENCIL_VOLUME_COUNT_MASK,
            write_mask: 0,
            reference: 0,
        };
        PipelineDesc {
            stencil: Some(StencilFaces {
                front: lit,
                back: lit,
            }),
            ..Self::additive_light()
        }
    }

    /// T2-T4: a transparent surface over the lit opaque scene, depth-tested LESS against
    /// it (a surface behind an opaque one adds nothing) and writing no depth, so every
    /// transparent surface in front is blended. `peeled`: EQUAL to the depth the peeling
    /// step stored for the layer, instead.
    pub fn transparent(peeled: bool) -> PipelineDesc {
        PipelineDesc {
            depth_test: Some(match peeled {
                true => vk::CompareOp::EQUAL,
                false => vk::CompareOp::LESS,
            }),
            ..Self::base("transparent")
        }
    }

    /// T4 `exact` step 1: transparent surfaces nearer than the scene's depth (LESS, no
    /// writes), their depth into the peel layer with `Blend::Max`.
    pub fn peel_depth() -> PipelineDesc {
        PipelineDesc {
            depth_test: Some(vk::CompareOp::LESS),
            ..Self::base("peel depth")
        }
    }

    /// T4 `exact` step 2: a full-screen triangle that writes the peel layer's depth as the
    /// scene's (peel_store.frag), whatever was there.
    pub fn peel_store() -> PipelineDesc {
        PipelineDesc {
            vertex_input: VertexInput::None,
            depth_test: Some(vk::CompareOp::ALWAYS),
            depth_write: true,
            ..Self::base("peel store")
        }
    }

    /// The depth pass from a light (D2): depth only, clamped so casters in front of the
    /// light's near plane still land in the map, with slope-scaled bias against acne.
    pub fn shadow_depth(constant_bias: f32, slope_bias: f32) -> PipelineDesc {
        PipelineDesc {
            depth_test: Some(vk::CompareOp::LESS),
            depth_write: true,
            depth_clamp: true,
            depth_bias: Some((constant_bias, slope_bias)),
            ..Self::base("shadow depth")
        }
    }

    /// D3, depth-fail ("Carmack's reverse"): draw the volumes with depth test LESS and no
    /// depth or colour writes; where a volume face is *behind* the visible surface (the
    /// depth test fails) back faces increment and front faces decrement, wrapping. A pixel
    /// is in shadow iff its count ends non-zero. Cull none: both faces count.
    pub fn stencil_volume_depth_fail() -> PipelineDesc {
        let count = |depth_fail_op| vk::StencilOpState {
            fail_op: vk::StencilOp::KEEP,
            pass_op: vk::StencilOp::KEEP,
            depth_fail_op,
            compare_op: vk::CompareOp::ALWAYS,
            compare_mask: STENCIL_VOLUME_COUNT_MASK,
            write_mask: STENCIL_VOLUME_COUNT_MASK,
            reference: 0,
        };
        PipelineDesc {
            vertex_input: VertexInput::Homogeneous,
            depth_test: Some(vk::CompareOp::LESS),
            depth_clamp: true,
            stencil: Some(StencilFaces {
                front: count(vk::StencilOp::DECREMENT_AND_WRAP),
                back: count(vk::StencilOp::INCREMENT_AND_WRAP),
            }),
            ..Self::base("stencil volume depth-fail")
        }
    }

    /// D3, depth-pass: count the volume faces *in front of* the visible surface, front
    /// faces +1 and back faces -1. Cheaper to reason about, but wrong when the camera
    /// sits inside a volume (the near plane cuts it open); `auto` only picks it when that
    /// cannot happen.
    pub fn stencil_volume_depth_pass() -> PipelineDesc {
        let count = |pass_op| vk::StencilOpState {
            fail_op: vk::StencilOp::KEEP,
            pass_op,
            depth_fail_op: vk::StencilOp::KEEP,
            compare_op: vk::CompareOp::ALWAYS,
            compare_mask: STENCIL_VOLUME_COUNT_MASK,
            write_mask: STENCIL_VOLUME_COUNT_MASK,
            reference: 0,
        };
        PipelineDesc {
            stencil: Some(StencilFaces {
                front: count(vk::StencilOp::INCREMENT_AND_WRAP),
                back: count(vk::StencilOp::DECREMENT_AND_WRAP),
            }),
            ..Self::stencil_volume_depth_fail()
        }
        .named("stencil volume depth-pass")
    }

    /// Zeroes the volume-count bits and nothing else: vkCmdClearAttachments ignores the
    /// stencil write mask, so a full-screen draw with op ZERO under the count mask clears
    /// between lights while planar and mirror bits survive.
    pub fn stencil_clear_counts() -> PipelineDesc {
        let zero = vk::StencilOpState {
            fail_op: vk::StencilOp::ZERO,
            pass_op: vk::StencilOp::ZERO,
            depth_fail_op: vk::StencilOp::ZERO,
            compare_op: vk::CompareOp::ALWAYS,
            compare_mask: 0,
            write_mask: STENCIL_VOLUME_COUNT_MASK,
            reference: 0,
        };
        PipelineDesc {
            vertex_input: VertexInput::None,
            depth_test: Some(vk::CompareOp::ALWAYS),
            stencil: Some(StencilFaces {
                front: zero,
                back: zero,
            }),
            ..Self::base("stencil clear counts")
        }
    }

    /// D1, per receiver: sets (`mark`) or clears the planar bit on the receiver's visible
    /// pixels (`set_bit_where_visible`).
    pub fn stencil_planar_receiver(mark: bool) -> PipelineDesc {
        Self::set_bit_where_visible(
            STENCIL_PLANAR_RECEIVER_BIT,
            mark,
            if mark {
                "stencil planar mark receiver"
            } else {
                "stencil planar unmark receiver"
            },
        )
    }

    /// Sets (`value`) or clears stencil bit `bit` on the pixels where the object drawn is the
    /// visible surface: depth EQUAL against the depth step's depth (the same position
    /// function, so exactly those pixels pass). No colour, no depth writes, other stencil
    /// bits untouched.
    fn set_bit_where_visible(bit: u32, value: bool, name: &str) -> PipelineDesc {
        let set = vk::StencilOpState {
            fail_op: vk::StencilOp::KEEP,
            pass_op: vk::StencilOp::REPLACE,
            depth_fail_op: vk::StencilOp::KEEP,
            compare_op: vk::CompareOp::ALWAYS,
            compare_mask: 0,
            write_mask: bit,
            reference: if value { bit } else { 0 },
        };
        PipelineDesc {
            depth_test: Some(vk::CompareOp::EQUAL),
            stencil: Some(StencilFaces {
                front: set,
                back: set,
            }),
            ..Self::base(name)
        }
    }

    /// D1: the casters flattened onto a receiver's plane set the count bits to 1 where
    /// the planar bit marks the receiver: the stencil clip of the lecture, which also
    /// counts a pixel once however many flattened triangles cover it (REPLACE, not
    /// INCREMENT). No depth test at all: the mark already holds the receiver's visible
    /// pixels, so the flattened shadow has no depth to fight the receiver for (no
    /// z-fighting, no lift). Cull none: either winding of a flattened triangle shadows.
    ///
    /// What goes wrong without the clip or the lift (`planar_clip`, `planar_lift` false):
    /// unclipped, the count is set wherever a flattened caster is in front of the scene
    /// (depth LESS, lifted toward the camera by `lift`'s depth bias), also past the
    /// receiver's edge; unlifted, the clipped shadow is depth-tested LESS against the very
    /// depth of its receiver and fights it pixel by pixel.
    pub fn stencil_planar_shadow(clip: bool, lift: Option<(f32, f32)>) -> PipelineDesc {
        let count = vk::StencilOpState {
            fail_op: vk::StencilOp::KEEP,
            pass_op: vk::StencilOp::REPLACE,
            depth_fail_op: vk::StencilOp::KEEP,
            compare_op: if clip {
                vk::CompareOp::EQUAL
            } else {
                vk::CompareOp::ALWAYS
            },
            compare_mask: STENCIL_PLANAR_RECEIVER_BIT,
            write_mask: STENCIL_VOLUME_COUNT_MASK,
            // The planar bit for the compare, a count of 1 for the write.
            reference: STENCIL_PLANAR_RECEIVER_BIT | 1,
        };
        let depth_tested = !clip || lift.is_none();
        PipelineDesc {
            stencil: Some(StencilFaces {
                front: count,
                back: count,
            }),
            depth_test: depth_tested.then_some(vk::CompareOp::LESS),
            depth_bias: lift.filter(|_| !clip),
            ..Self::base(match (clip, lift.is_some()) {
                (true, true) => "stencil planar shadow",
                (true, false) => "stencil planar shadow, unlifted",
                (false, true) => "stencil planar shadow, unclipped",
                (false, false) => "stencil planar shadow, unclipped and unlifted",
            })
        }
    }

    /// D1 darken: a full-screen triangle, no depth test, drawn where the count bits are not
    /// 0 (a planar light's shadow on a receiver, `stencil_planar_shadow`), each sample by
    /// its own stencil; the stencil is left as it is. Colour: `Blend::Multiply`.
    pub fn darken_planar_shadows() -> PipelineDesc {
        let shadowed = vk::StencilOpState {
            fail_op: vk::StencilOp::KEEP,
            pass_op: vk::StencilOp::KEEP,
            depth_fail_op: vk::StencilOp::KEEP,
            compare_op: vk::CompareOp::NOT_EQUAL,
            compare_mask: STENCIL_VOLUME_COUNT_MASK,
            write_mask: 0,
            reference: 0,
        };
        PipelineDesc {
            vertex_input: VertexInput::None,
            stencil: Some(StencilFaces {
                front: shadowed,
                back: shadowed,
            }),
            ..Self::base("darken planar shadows")
        }
    }

    /// A full-screen triangle with no depth: resolve, tone map, encode.
    pub fn fullscreen() -> PipelineDesc {
        PipelineDesc {
            vertex_input: VertexInput::None,
            ..Self::base("fullscreen")
        }
    }

    /// A full-screen triangle at depth 1 (fullscreen.vert) tested GREATER against the scene's
    /// depth: it shades exactly the pixels some surface covers (the background keeps its
    /// cleared 1.0 and fails), with no geometry drawn again. Deferred lighting steps.
    pub fn fullscreen_over_surfaces() -> PipelineDesc {
        PipelineDesc {
            vertex_input: VertexInput::None,
            depth_test: Some(vk::CompareOp::GREATER),
            ..Self::base("fullscreen over surfaces")
        }
    }

    /// `fullscreen_over_surfaces` where the stencil says the pixel is lit (D3 pass 3).
    pub fn fullscreen_over_surfaces_stencilled() -> PipelineDesc {
        PipelineDesc {
            stencil: Self::additive_light_stencilled().stencil,
            ..Self::fullscreen_over_surfaces()
        }
        .named("fullscreen over surfaces, stencil = 0")
    }

    /// L1: the mirror drawn against the camera's depth sets the mirror bit on exactly its
    /// visible pixels (`set_bit_where_visible`).
    pub fn stencil_mark_mirror() -> PipelineDesc {
        Self::set_bit_where_visible(STENCIL_MIRROR_BIT, true, "stencil mark mirror")
    }

    /// L1: a full-screen triangle at depth 1 (fullscreen.vert) written with depth ALWAYS
    /// where the mirror bit is set: the marked pixels' depth back at the far plane, so the
    /// reflected scene is depth-tested there as if nothing had been drawn.
    pub fn reset_depth_in_mirror() -> PipelineDesc {
        PipelineDesc {
            vertex_input: VertexInput::None,
            depth_test: Some(vk::CompareOp::ALWAYS),
            depth_write: true,
            ..Self::base("reset depth")
        }
        .in_mirror()
    }

    /// L1 with transparency: the mirror drawn again with depth ALWAYS where the mirror bit
    /// is set, its own depth written back over the reflected scene's, so the camera's
    /// transparent surfaces are depth-tested against the mirror (before the composite).
    pub fn restore_depth_in_mirror() -> PipelineDesc {
        PipelineDesc {
            depth_test: Some(vk::CompareOp::ALWAYS),
            depth_write: true,
            ..Self::base("restore mirror depth")
        }
        .in_mirror()
    }

    /// L1: a full-screen triangle where the mirror bit is set, the bit zeroed as it passes
    /// (the next mirror starts from a clear bit). Colour: `Blend::Additive` of ks times the
    /// reflection (composite_mirror.frag).
    pub fn composite_mirror() -> PipelineDesc {
        let composite = vk::StencilOpState {
            fail_op: vk::StencilOp::KEEP,
            pass_op: vk::StencilOp::ZERO,
            depth_fail_op: vk::StencilOp::KEEP,
            compare_op: vk::CompareOp::EQUAL,
            compare_mask: STENCIL_MIRROR_BIT,
            write_mask: STENCIL_MIRROR_BIT,
            reference: STENCIL_MIRROR_BIT,
        };
        PipelineDesc {
            vertex_input: VertexInput::None,
            stencil: Some(StencilFaces {
                front: composite,
                back: composite,
            }),
            ..Self::base("composite mirror")
        }
    }

    /// The same draw restricted to the pixels the mirror bit marks: a reflected view's
    /// steps. The bit joins the compare of an EQUAL stencil test (a stencilled light's
    /// count = 0 becomes count = 0 and mirror set) or makes the only test.
    pub fn in_mirror(self) -> PipelineDesc {
        let marked = |s: vk::StencilOpState| {
            debug_assert_eq!(s.compare_op, vk::CompareOp::EQUAL, "{}", self.name);
            vk::StencilOpState {
                compare_mask: s.compare_mask | STENCIL_MIRROR_BIT,
                reference: s.reference | STENCIL_MIRROR_BIT,
                ..s
            }
        };
        let only = vk::StencilOpState {
            fail_op: vk::StencilOp::KEEP,
            pass_op: vk::StencilOp::KEEP,
            depth_fail_op: vk::StencilOp::KEEP,
            compare_op: vk::CompareOp::EQUAL,
            compare_mask: STENCIL_MIRROR_BIT,
            write_mask: 0,
            reference: STENCIL_MIRROR_BIT,
        };
        let stencil = match self.stencil {
            Some(f) => StencilFaces {
                front: marked(f.front),
                back: marked(f.back),
            },
            None => StencilFaces {
                front: only,
                back: only,
            },
        };
        let name = format!("{} in mirror", self.name);
        PipelineDesc {
            stencil: Some(stencil),
            ..self
        }
        .named(name)
    }
}
