//! The stencil state of each stencil-using pipeline, as the ash backend's presets
//! (src/vk/pipeline/presets.rs) with the bit layout of src/config.rs `STENCIL_*`. In wgpu
//! the compare and write masks are one pair for both faces and the reference is set on the
//! pass (`set_stencil_reference`), so each preset here is the masks and both faces' ops,
//! and [`reference`] the value its pass sets.

use super::pipelines::Pass;
use crate::config::{STENCIL_MIRROR_BIT, STENCIL_PLANAR_RECEIVER_BIT, STENCIL_VOLUME_COUNT_MASK};
use wgpu::{CompareFunction as C, StencilFaceState, StencilOperation as Op, StencilState};

fn face(compare: C, fail_op: Op, depth_fail_op: Op, pass_op: Op) -> StencilFaceState {
    StencilFaceState {
        compare,
        fail_op,
        depth_fail_op,
        pass_op,
    }
}

fn both(f: StencilFaceState, read_mask: u32, write_mask: u32) -> StencilState {
    StencilState {
        front: f,
        back: f,
        read_mask,
        write_mask,
    }
}

/// The stencil state of `pass`'s pipelines; `in_mirror`: restricted to the pixels the mirror
/// bit marks (ash: `PipelineDesc::in_mirror`): the bit joins an EQUAL test's compare, or
/// makes the only test of a pass without one.
pub fn state(pass: Pass, in_mirror: bool) -> StencilState {
    let s = own_state(pass);
    match in_mirror {
        false => s,
        true if s == StencilState::default() => both(
            face(C::Equal, Op::Keep, Op::Keep, Op::Keep),
            STENCIL_MIRROR_BIT,
            0,
        ),
        true => {
            debug_assert!(s.front.compare == C::Equal && s.back.compare == C::Equal);
            StencilState {
                read_mask: s.read_mask | STENCIL_MIRROR_BIT,
                ..s
            }
        }
    }
}

/// The stencil state of `pass`'s pipelines outside a mirror (the default, no test, for
/// passes without one).
fn own_state(pass: Pass) -> StencilState {
    match pass {
        // D3 pass 3 (`additive_light_stencilled`): lit where the count bits are 0.
        Pass::ForwardLighting { stencilled: true }
        | Pass::DeferredLighting { stencilled: true } => both(
            face(C::Equal, Op::Keep, Op::Keep, Op::Keep),
            STENCIL_VOLUME_COUNT_MASK,
            0,
        ),
        // `stencil_clear_counts`: the count bits zeroed, the planar and mirror bits kept
        // (a clear of the attachment would take them too).
        Pass::StencilClear => both(
            face(C::Always, Op::Zero, Op::Zero, Op::Zero),
            0,
            STENCIL_VOLUME_COUNT_MASK,
        ),
        // D3 depth-fail ("Carmack's reverse"): where a volume face lies behind the visible
        // surface, back faces +1 and front faces -1, wrapping within the count bits.
        Pass::Volume { depth_pass: false } => StencilState {
            front: face(C::Always, Op::Keep, Op::DecrementWrap, Op::Keep),
            back: face(C::Always, Op::Keep, Op::IncrementWrap, Op::Keep),
            read_mask: STENCIL_VOLUME_COUNT_MASK,
            write_mask: STENCIL_VOLUME_COUNT_MASK,
        },
        // D3 depth-pass: the faces in front of the visible surface, front +1, back -1.
        Pass::Volume { depth_pass: true } => StencilState {
            front: face(C::Always, Op::Keep, Op::Keep, Op::IncrementWrap),
            back: face(C::Always, Op::Keep, Op::Keep, Op::DecrementWrap),
            read_mask: STENCIL_VOLUME_COUNT_MASK,
            write_mask: STENCIL_VOLUME_COUNT_MASK,
        },
        // D1 (`set_bit_where_visible`): the planar bit set or cleared where the receiver is
        // the visible surface, the other bits kept.
        Pass::PlanarMark { .. } => both(
            face(C::Always, Op::Keep, Op::Keep, Op::Replace),
            0,
            STENCIL_PLANAR_RECEIVER_BIT,
        ),
        // D1 (`stencil_planar_shadow`): the count set to 1 where the planar bit marks the
        // receiver (clipped), or wherever the flattened caster passes (unclipped); once
        // however many flattened triangles cover the pixel.
        Pass::PlanarShadow { clip, .. } => both(
            face(
                if clip { C::Equal } else { C::Always },
                Op::Keep,
                Op::Keep,
                Op::Replace,
            ),
            STENCIL_PLANAR_RECEIVER_BIT,
            STENCIL_VOLUME_COUNT_MASK,
        ),
        // D1 darken: drawn where the count bits are not 0, nothing written.
        Pass::Darken => both(
            face(C::NotEqual, Op::Keep, Op::Keep, Op::Keep),
            STENCIL_VOLUME_COUNT_MASK,
            0,
        ),
        // L1 (`stencil_mark_mirror`): the mirror bit set where the mirror is visible.
        Pass::MirrorMark => both(
            face(C::Always, Op::Keep, Op::Keep, Op::Replace),
            0,
            STENCIL_MIRROR_BIT,
        ),
        // L1 (`composite_mirror`): drawn where the mirror bit is set, which it clears.
        Pass::MirrorComposite => both(
            face(C::Equal, Op::Keep, Op::Keep, Op::Zero),
            STENCIL_MIRROR_BIT,
            STENCIL_MIRROR_BIT,
        ),
        _ => StencilState::default(),
    }
}

/// The reference `pass`'s pass sets before its draws (`set_stencil_reference`), with the
/// mirror bit `in_mirror` (see [`state`]).
pub fn reference(pass: Pass, in_mirror: bool) -> u32 {
    let own = match pass {
        Pass::PlanarMark { mark: true } => STENCIL_PLANAR_RECEIVER_BIT,
        // The planar bit for the compare, a count of 1 for the write.
        Pass::PlanarShadow { .. } => STENCIL_PLANAR_RECEIVER_BIT | 1,
        Pass::MirrorMark | Pass::MirrorComposite => STENCIL_MIRROR_BIT,
        _ => 0,
    };
    match in_mirror {
        true => own | STENCIL_MIRROR_BIT,
        false => own,
    }
}
