//! Descriptor sets: a layout is a list of bindings, a set owns its pool, writes name
//! the resource. All bindings are visible to the vertex and fragment stages.

use super::{check, context::Shared, Buffer, Context, Image, Sampler};
use crate::Result;
use ash::vk;
use std::sync::Arc;

/// What binding `i` of a set holds (binding numbers are list positions).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Binding {
    Uniform,
    Storage,
    /// A sampled image without a sampler (`texture2D`, naga-friendly).
    Texture,
    /// A sampler (`sampler` or `samplerShadow`).
    Sampler,
}

impl Binding {
    fn raw(self) -> vk::DescriptorType {
        match self {
            Binding::Uniform => vk::DescriptorType::UNIFORM_BUFFER,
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
                    .stage_flags(vk::ShaderStageFlags::VERTEX | vk::ShaderStageFlags::FRAGMENT)
            })
            .collect();
        let info = vk::DescriptorSetLayoutCreateInfo::default().bindings(&raw_bindings);
        // SAFETY: valid create info on a live device.
        let raw = check("vkCreateDescriptorSetLayout", unsafe {
            ctx.device().create_descriptor_set_layout(&info, None)
        })?;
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
    }
}

/// One descriptor set with a pool of its own, so it is freed by dropping it.
pub struct DescriptorSet {
    shared: Arc<Shared>,
    pool: vk::DescriptorPool,
    pub(crate) raw: vk::DescriptorSet,
    bindings: Vec<Binding>,
}

impl DescriptorSet {
    pub fn new(ctx: &Context, layout: &DescriptorSetLayout, name: &str) -> Result<DescriptorSet> {
        let sizes: Vec<_> = layout
            .bindings
            .iter()
            .map(|b| vk::DescriptorPoolSize {
                ty: b.raw(),
                descriptor_count: 1,
            })
            .collect();
        let info = vk::DescriptorPoolCreateInfo::default()
            .max_sets(1)
            .pool_sizes(&sizes);
        // SAFETY: valid create info on a live device.
        let pool = check("vkCreateDescriptorPool", unsafe {
            ctx.device().create_descriptor_pool(&info, None)
        })?;
        let layouts = [layout.raw];
        let alloc = vk::DescriptorSetAllocateInfo::default()
            .descriptor_pool(pool)
            .set_layouts(&layouts);
        // SAFETY: the pool was sized for exactly this layout.
        let raw = match unsafe { ctx.device().allocate_descriptor_sets(&alloc) } {
            Ok(sets) => sets[0],
            Err(e) => {
                // SAFETY: the pool is unused.
                unsafe { ctx.device().destroy_descriptor_pool(pool, None) };
                return check("vkAllocateDescriptorSets", Err(e));
            }
        };
        ctx.name(raw, name);
        Ok(DescriptorSet {
            shared: ctx.shared.clone(),
            pool,
            raw,
            bindings: layout.bindings.clone(),
        })
    }

    pub fn write_buffer(&self, binding: u32, buffer: &Buffer) {
        let info = [vk::DescriptorBufferInfo {
            buffer: buffer.raw,
            offset: 0,
            range: vk::WHOLE_SIZE,
        }];
        let write = vk::WriteDescriptorSet::default()
            .dst_set(self.raw)
            .dst_binding(binding)
            .descriptor_type(self.bindings[binding as usize].raw())
            .buffer_info(&info);
        // SAFETY: the set is not in use by a pending command buffer (sets are written at setup).
        unsafe { self.shared.device.update_descriptor_sets(&[write], &[]) };
    }

    /// A sampled image in SHADER_READ_ONLY_OPTIMAL layout (its full view).
    pub fn write_texture(&self, binding: u32, image: &Image) {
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

    pub fn write_sampler(&self, binding: u32, sampler: &Sampler) {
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

impl Drop for DescriptorSet {
    fn drop(&mut self) {
        // SAFETY: destroying the pool frees the set; owners drop sets after their last frame.
        unsafe { self.shared.device.destroy_descriptor_pool(self.pool, None) };
    }
}
