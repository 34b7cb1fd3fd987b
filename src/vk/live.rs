//! Live-object and memory accounting: every Vulkan object vk/ creates is counted when it is
//! created and uncounted when its owner destroys it, so a snapshot taken at two moments
//! shows exactly what was made and not destroyed in between (tests/soak.rs compares frame
//! 50 with frame 2,000, and a dropped renderer with a bare context).

use std::sync::atomic::{AtomicI64, Ordering};

/// The kinds of object vk/ creates, in the order [`Live::kinds`] lists them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Kind {
    Image,
    ImageView,
    Buffer,
    Sampler,
    DescriptorSetLayout,
    DescriptorPool,
    DescriptorSet,
    PipelineLayout,
    Pipeline,
    ShaderModule,
    CommandPool,
    Fence,
    QueryPool,
}

const KINDS: [(Kind, &str); 13] = [
    (Kind::Image, "images"),
    (Kind::ImageView, "image views"),
    (Kind::Buffer, "buffers"),
    (Kind::Sampler, "samplers"),
    (Kind::DescriptorSetLayout, "set layouts"),
    (Kind::DescriptorPool, "descriptor pools"),
    (Kind::DescriptorSet, "descriptor sets"),
    (Kind::PipelineLayout, "pipeline layouts"),
    (Kind::Pipeline, "pipelines"),
    (Kind::ShaderModule, "shader modules"),
    (Kind::CommandPool, "command pools"),
    (Kind::Fence, "fences"),
    (Kind::QueryPool, "query pools"),
];

/// The counters of one device. Signed, so that a destroy without a create (a bug in the
/// accounting itself) shows as a negative count instead of wrapping.
#[derive(Default)]
pub(crate) struct Counts {
    live: [AtomicI64; KINDS.len()],
}

impl Counts {
    pub fn created(&self, kind: Kind) {
        self.live[kind as usize].fetch_add(1, Ordering::Relaxed);
    }

    pub fn destroyed(&self, kind: Kind) {
        self.live[kind as usize].fetch_sub(1, Ordering::Relaxed);
    }

    pub fn snapshot(&self, allocated_bytes: u64, reserved_bytes: u64) -> Live {
        let kinds: Vec<(&'static str, i64)> = KINDS
            .iter()
            .map(|(k, name)| (*name, self.live[*k as usize].load(Ordering::Relaxed)))
            .collect();
        Live {
            objects: kinds.iter().map(|(_, n)| *n).sum::<i64>().max(0) as u64,
            allocated_bytes,
            reserved_bytes,
            kinds,
        }
    }
}

/// What a device holds at one moment: Vulkan objects created through vk/ and not yet
/// destroyed, and device memory taken through gpu-allocator.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Live {
    /// All live objects, every kind together.
    pub objects: u64,
    /// Bytes of the live allocations (the sum of their sizes).
    pub allocated_bytes: u64,
    /// Bytes of the memory blocks gpu-allocator holds from the driver (allocations are
    /// carved out of them; an empty block may be kept for reuse).
    pub reserved_bytes: u64,
    /// Live objects per kind ("buffers", "pipelines", ...).
    pub kinds: Vec<(&'static str, i64)>,
}

impl std::fmt::Display for Live {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} objects, {} bytes allocated ({} reserved) [",
            self.objects, self.allocated_bytes, self.reserved_bytes
        )?;
        let mut first = true;
        for (name, n) in self.kinds.iter().filter(|(_, n)| *n != 0) {
            if !first {
                write!(f, ", ")?;
            }
            first = false;
            write!(f, "{name} {n}")?;
        }
        write!(f, "]")
    }
}
