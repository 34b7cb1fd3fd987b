//! The stencil state of each stencil-using pipeline, as the ash backend's presets
//! (src/vk/pipeline/presets.rs) with the bit layout of src/config.rs `STENCIL_*`. In wgpu
//! the compare and write masks are one pair for both faces and the reference is set on the
//! pass (`set_stencil_reference`, 0 unless set), so each preset here is the masks and both
//! faces' ops.

use super::pipelines::Pass;
use crate::config::STENCIL_VOLUME_COUNT_MASK;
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

/// The stencil state of `pass`'s pipelines (the default, no test, for passes without one).
pub fn state(pass: Pass) -> StencilState {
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
        _ => StencilState::default(),
    }
}
