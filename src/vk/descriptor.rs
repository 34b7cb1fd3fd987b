//! Descriptor sets: a layout is a list of bindings, sets come from shared pools, writes
//! name the resource. All bindings are visible to the vertex and fragment stages.

use super::{check, context::Shared, live::Kind, Buffer, Context, Image, Sampler};
use crate::Result;
use ash::vk;
use std::sync::{Arc, Mutex};

/// What binding `i` of a set holds (binding numbers are list positions).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Binding {
    Uniform,
    /// A uniform buffer bound at an offset given when the set is bound (one record of a
    /// buffer of records: per-draw and per-view data).
    UniformDynamic,
    Storage,
    /// A sampled image without a sampler (`texture2D`, naga-friendly).
    Texture,
    /// A sampler (`sampler` or `samplerShadow`).
    Sampler,
}

impl From<crate::plan::bindings::Binding> for Binding {
    /// The description's binding (`plan/bindings.rs`) as a descriptor type.
    fn from(b: crate::plan::bindings::Binding) -> Binding {
        use crate::plan::bindings::Binding as B;
        match b {
            B::Storage => Binding::Storage,
            B::Uniform => Binding::Uniform,
            B::Record { .. } => Binding::UniformDynamic,
            B::Texture(_) => Binding::Texture,
            B::Sampler(_) => Binding::Sampler,
        }
    }
}

impl Binding {
    fn raw(self) -> vk::DescriptorType {
        match self {
            Binding::Uniform => vk::DescriptorType::UNIFORM_BUFFER,
            Binding::UniformDynamic => vk::DescriptorType::UNIFORM_BUFFER_DYNAMIC,
            Binding::Storage => vk::DescriptorType::STORAGE_BUFFER,
            Binding::Texture => vk::DescriptorType::SAMPLED_IMAGE,
            Binding::Sampler => vk::DescriptorType::SAMPLER,
        }
    }
}

pub struct DescriptorSetLayout {
    shared: Arc<Shared>,
    pub(crate) raw: vk::DescriptorSetLayout,
    bindings: Vec<Binding>,
}

impl DescriptorSetLayout {
    pub fn new(ctx: &Context, bindings: &[Binding], name: &str) -> Result<DescriptorSetLayout> {
        let raw_bindings: Vec<_> = bindings
            .iter()
            .enumerate()
            .map(|(i, b)| {
                vk::DescriptorSetLayoutBinding::default()
                    .binding(i as u32)
                    .descriptor_type(b.raw())
                    .descriptor_count(1)
                    .stage_flags(super::SHADER_STAGES)
            })
            .collect();
        let info = vk::DescriptorSetLayoutCreateInfo::default().bindings(&raw_bindings);
        // SAFETY: valid create info on a live device.
        let raw = check("vkCreateDescriptorSetLayout", unsafe {
            ctx.device().create_descriptor_set_layout(&info, None)
        })?;
        ctx.shared.created(Kind::DescriptorSetLayout);
        ctx.name(raw, name);
        Ok(DescriptorSetLayout {
            shared: ctx.shared.clone(),
            raw,
            bindings: bindings.to_vec(),
        })
    }
}

impl Drop for DescriptorSetLayout {
    fn drop(&mut self) {
        // SAFETY: layouts are only used at creation of sets and pipelines, which keep no reference.
        unsafe {
            self.shared
                .device
                .destroy_descriptor_set_layout(self.raw, None)
        };
        self.shared.destroyed(Kind::DescriptorSetLayout);
    }
}

/// Descriptor pools shared by every set: sets are allocated from the newest pool, a new
/// pool is made when it runs out, and a dropped set returns to the pool it came from.
#[derive(Clone)]
pub struct DescriptorPool {
    inner: Arc<Mutex<Pools>>,
}

struct Pools {
    shared: Arc<Shared>,
    pools: Vec<vk::DescriptorPool>,
}

/// Sets per pool, and descriptors of each type per pool: a frame holds a handful of sets,
/// so one pool serves many scenes before a second is made.
const SETS_PER_POOL: u32 = 64;
const DESCRIPTORS_PER_TYPE: u32 = 512;

impl Pools {
    fn grow(&mut self, ctx_name: &dyn Fn(vk::DescriptorPool, &str)) -> Result<vk::DescriptorPool> {
        let sizes = [
            vk::DescriptorType::UNIFORM_BUFFER,
            vk::DescriptorType::UNIFORM_BUFFER_DYNAMIC,
            vk::DescriptorType::STORAGE_BUFFER,
            vk::DescriptorType::SAMPLED_IMAGE,
            vk::DescriptorType::SAMPLER,
        ]
        .map(|ty| vk::DescriptorPoolSize {
            ty,
            descriptor_count: DESCRIPTORS_PER_TYPE,
        });
        let info = vk::DescriptorPoolCreateInfo::default()
            .flags(vk::DescriptorPoolCreateFlags::FREE_DESCRIPTOR_SET)
            .max_sets(SETS_PER_POOL)
            .pool_sizes(&sizes);
        // SAFETY: valid create info on a live device; destroyed in Drop.
        let pool = check("vkCreateDescriptorPool", unsafe {
            self.shared.device.create_descriptor_pool(&info, None)
        })?;
        self.shared.created(Kind::DescriptorPool);
        ctx_name(pool, &format!("descriptor pool {}", self.pools.len()));
        self.pools.push(pool);
        Ok(pool)
    }
}

impl Drop for Pools {
    fn drop(&mut self) {
        // SAFETY: every set holds an Arc of these pools, so none is alive (or in use) here.
        unsafe {
            for p in self.pools.drain(..) {
                self.shared.device.destroy_descriptor_pool(p, None);
                self.shared.destroyed(Kind::DescriptorPool);
            }
        }
    }
}

impl DescriptorPool {
    pub fn new(ctx: &Context) -> DescriptorPool {
        DescriptorPool {
            inner: Arc::new(Mutex::new(Pools {
                shared: ctx.shared.clone(),
                pools: vec![],
            })),
        }
    }
}

/// One descriptor set from a shared [`DescriptorPool`], freed into it when dropped.
pub struct DescriptorSet {
    shared: Arc<Shared>,
    pools: Arc<Mutex<Pools>>,
    pool: vk::DescriptorPool,
    pub(crate) raw: vk::DescriptorSet,
    /// The layout it was allocated with (checked against the pipeline layout it is bound to).
    pub(crate) layout: vk::DescriptorSetLayout,
    bindings: Vec<Binding>,
    /// Per binding, the bytes its buffer descriptor covers and the buffer's size: a dynamic
    /// offset must keep the range inside the buffer. Written by the set's owner (`&mut`),
    /// so each draw's check takes no lock.
    ranges: Vec<Option<(u64, u64)>>,
}

impl DescriptorSet {
    pub fn new(
        ctx: &Context,
        pool: &DescriptorPool,
        layout: &DescriptorSetLayout,
        name: &str,
    ) -> Result<DescriptorSet> {
        let mut pools = pool.inner.lock().unwrap_or_else(|p| p.into_inner());
        let layouts = [layout.raw];
        let name_pool = |p: vk::DescriptorPool, n: &str| ctx.name(p, n);
        let mut target = match pools.pools.last() {
            Some(p) => *p,
            None => pools.grow(&name_pool)?,
        };
        let raw = loop {
            let alloc = vk::DescriptorSetAllocateInfo::default()
                .descriptor_pool(target)
                .set_layouts(&layouts);
            // SAFETY: the pool belongs to this device; access to it is serialised by the lock.
            match unsafe { ctx.device().allocate_descriptor_sets(&alloc) } {
                Ok(sets) => break sets[0],
                Err(vk::Result::ERROR_OUT_OF_POOL_MEMORY | vk::Result::ERROR_FRAGMENTED_POOL)
                    if pools.pools.last() == Some(&target) =>
                {
                    target = pools.grow(&name_pool)?;
                }
                Err(e) => return check("vkAllocateDescriptorSets", Err(e)),
            }
        };
        ctx.shared.created(Kind::DescriptorSet);
        ctx.name(raw, name);
        Ok(DescriptorSet {
            shared: ctx.shared.clone(),
            pools: pool.inner.clone(),
            pool: target,
            raw,
            layout: layout.raw,
            bindings: layout.bindings.clone(),
            ranges: vec![None; layout.bindings.len()],
        })
    }

    pub fn write_buffer(&mut self, binding: u32, buffer: &Buffer) {
        self.write_buffer_range(binding, buffer, vk::WHOLE_SIZE);
    }

    /// `range` bytes of `buffer` from its start (a dynamic binding's record; the offset
    /// is given when the set is bound).
    pub fn write_buffer_range(&mut self, binding: u32, buffer: &Buffer, range: u64) {
        let covered = if range == vk::WHOLE_SIZE {
            buffer.size
        } else {
            range
        };
        self.ranges[binding as usize] = Some((covered, buffer.size.max(16)));
        let info = [vk::DescriptorBufferInfo {
            buffer: buffer.raw,
            offset: 0,
            range,
        }];
        let write = vk::WriteDescriptorSet::default()
            .dst_set(self.raw)
            .dst_binding(binding)
            .descriptor_type(self.bindings[binding as usize].raw())
            .buffer_info(&info);
        // SAFETY: the set is not in use by a pending command buffer (sets are written before
        // the frame that binds them is recorded, after the previous one finished).
        unsafe { self.shared.device.update_descriptor_sets(&[write], &[]) };
    }

    /// A sampled image in SHADER_READ_ONLY_OPTIMAL layout (its full view).
    pub fn write_texture(&mut self, binding: u32, image: &Image) {
        let info = [vk::DescriptorImageInfo {
            sampler: vk::Sampler::null(),
            image_view: image.view,
            image_layout: vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
        }];
        let write = vk::WriteDescriptorSet::default()
            .dst_set(self.raw)
            .dst_binding(binding)
            .descriptor_type(vk::DescriptorType::SAMPLED_IMAGE)
            .image_info(&info);
        // SAFETY: as in write_buffer.
        unsafe { self.shared.device.update_descriptor_sets(&[write], &[]) };
    }

    pub fn write_sampler(&mut self, binding: u32, sampler: &Sampler) {
        let info = [vk::DescriptorImageInfo {
            sampler: sampler.raw,
            image_view: vk::ImageView::null(),
            image_layout: vk::ImageLayout::UNDEFINED,
        }];
        let write = vk::WriteDescriptorSet::default()
            .dst_set(self.raw)
            .dst_binding(binding)
            .descriptor_type(vk::DescriptorType::SAMPLER)
            .image_info(&info);
        // SAFETY: as in write_buffer.
        unsafe { self.shared.device.update_descriptor_sets(&[write], &[]) };
    }
}

impl DescriptorSet {
    /// Panics unless `offsets` has one offset per dynamic binding, in binding order, each
    /// keeping that binding's range inside its buffer.
    pub(crate) fn check_dynamic_offsets(&self, offsets: &[u32]) {
        // Checked per draw: no allocation, one pass over the bindings.
        let mut offsets = offsets.iter();
        let dynamic =
            (0..self.bindings.len()).filter(|&i| self.bindings[i] == Binding::UniformDynamic);
        for i in dynamic {
            let offset = offsets
                .next()
                .expect("one dynamic offset per dynamic binding");
            let (range, size) =
                self.ranges[i].expect("a dynamic binding written before it is bound");
            assert!(
                *offset as u64 + range <= size,
                "dynamic offset {offset} + range {range} beyond the buffer's {size} bytes (binding {i})"
            );
        }
        assert!(
            offsets.next().is_none(),
            "one dynamic offset per dynamic binding"
        );
    }
}

impl Drop for DescriptorSet {
    fn drop(&mut self) {
        let _pools = self.pools.lock().unwrap_or_else(|p| p.into_inner());
        // SAFETY: owners drop sets only after the last frame that bound them finished (the
        // frames keep what they used alive); the lock serialises access to the pool.
        unsafe {
            let _ = self
                .shared
                .device
                .free_descriptor_sets(self.pool, &[self.raw]);
        }
        self.shared.destroyed(Kind::DescriptorSet);
    }
}
