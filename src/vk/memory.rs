//! Buffers, described as values and freed by ownership.

use super::{check, context::Shared, live::Kind, Context};
use crate::{Error, Result};
use ash::vk;
use gpu_allocator::vulkan::{Allocation, AllocationCreateDesc, AllocationScheme};
use gpu_allocator::MemoryLocation;
use std::sync::Arc;

/// What a buffer is for and where it lives.
#[derive(Clone, Copy, Debug)]
pub struct BufferDesc {
    pub size: u64,
    pub usage: vk::BufferUsageFlags,
    pub location: MemoryLocation,
}

impl BufferDesc {
    /// Device-local data filled once through a staging copy (meshes, materials).
    pub fn gpu_only(size: u64, usage: vk::BufferUsageFlags) -> BufferDesc {
        BufferDesc {
            size,
            usage: usage | vk::BufferUsageFlags::TRANSFER_DST,
            location: MemoryLocation::GpuOnly,
        }
    }

    /// A scene's meshes: read as vertex and index buffers and, by flat and Gouraud
    /// shading, as storage buffers (a triangle's corners fetched by gl_PrimitiveID).
    pub fn geometry(size: u64) -> BufferDesc {
        use vk::BufferUsageFlags as U;
        Self::gpu_only(size, U::STORAGE_BUFFER | U::VERTEX_BUFFER | U::INDEX_BUFFER)
    }

    /// Static storage data (materials).
    pub fn storage(size: u64) -> BufferDesc {
        Self::gpu_only(size, vk::BufferUsageFlags::STORAGE_BUFFER)
    }

    /// Static vertices (shadow-volume meshes).
    pub fn vertices(size: u64) -> BufferDesc {
        Self::gpu_only(size, vk::BufferUsageFlags::VERTEX_BUFFER)
    }

    /// Written by the CPU every frame (lights, shadow-volume indices).
    pub fn host_to_gpu(size: u64, usage: vk::BufferUsageFlags) -> BufferDesc {
        BufferDesc {
            size,
            usage,
            location: MemoryLocation::CpuToGpu,
        }
    }

    /// A uniform block the CPU writes every frame.
    pub fn frame_uniform(size: u64) -> BufferDesc {
        Self::host_to_gpu(size, vk::BufferUsageFlags::UNIFORM_BUFFER)
    }

    /// A storage buffer the CPU writes every frame.
    pub fn frame_storage(size: u64) -> BufferDesc {
        Self::host_to_gpu(size, vk::BufferUsageFlags::STORAGE_BUFFER)
    }

    /// An index buffer the CPU writes every frame (shadow volumes).
    pub fn frame_indices(size: u64) -> BufferDesc {
        Self::host_to_gpu(size, vk::BufferUsageFlags::INDEX_BUFFER)
    }

    /// Read back by the CPU (the finished image).
    pub fn readback(size: u64) -> BufferDesc {
        BufferDesc {
            size,
            usage: vk::BufferUsageFlags::TRANSFER_DST,
            location: MemoryLocation::GpuToCpu,
        }
    }

    /// A staging buffer for uploads.
    pub fn staging(size: u64) -> BufferDesc {
        BufferDesc {
            size,
            usage: vk::BufferUsageFlags::TRANSFER_SRC,
            location: MemoryLocation::CpuToGpu,
        }
    }
}

pub struct Buffer {
    shared: Arc<Shared>,
    pub(crate) raw: vk::Buffer,
    allocation: Option<Allocation>,
    pub size: u64,
}

impl Buffer {
    pub fn new(ctx: &Context, desc: BufferDesc, name: &str) -> Result<Buffer> {
        let device = ctx.device();
        // Zero-sized buffers are invalid in Vulkan; an empty list still gets a buffer.
        let size = desc.size.max(16);
        let info = vk::BufferCreateInfo::default()
            .size(size)
            .usage(desc.usage)
            .sharing_mode(vk::SharingMode::EXCLUSIVE);
        // SAFETY: valid create info on a live device.
        let raw = check("vkCreateBuffer", unsafe {
            device.create_buffer(&info, None)
        })?;
        ctx.shared.created(Kind::Buffer);
        // SAFETY: raw was just created on this device.
        let requirements = unsafe { device.get_buffer_memory_requirements(raw) };
        let allocation = match allocate(ctx, requirements, desc.location, true, name) {
            Ok(a) => a,
            Err(e) => {
                // SAFETY: not bound, not in use.
                unsafe { device.destroy_buffer(raw, None) };
                ctx.shared.destroyed(Kind::Buffer);
                return Err(explain_oom(e, || {
                    format!(
                        "a buffer of {} bytes; lower the mesh sizes, object count or render size",
                        desc.size
                    )
                }));
            }
        };
        // Owned from here, so a failed bind frees the memory and the buffer in Drop.
        let buffer = Buffer {
            shared: ctx.shared.clone(),
            raw,
            allocation: Some(allocation),
            size: desc.size,
        };
        let a = buffer.allocation.as_ref().expect("just set");
        // SAFETY: the allocation satisfies the requirements of `raw` and is not bound elsewhere.
        check("vkBindBufferMemory", unsafe {
            device.bind_buffer_memory(raw, a.memory(), a.offset())
        })?;
        ctx.name(raw, name);
        Ok(buffer)
    }

    /// A device-local buffer holding `data`, uploaded through a staging buffer; `desc`
    /// gives the description for a size (`BufferDesc::geometry`, ...).
    pub fn with_data<T: bytemuck::Pod>(
        ctx: &Context,
        desc: fn(u64) -> BufferDesc,
        data: &[T],
        name: &str,
    ) -> Result<Buffer> {
        let bytes: &[u8] = bytemuck::cast_slice(data);
        let buffer = Buffer::new(ctx, desc(bytes.len() as u64), name)?;
        if !bytes.is_empty() {
            let mut staging = Buffer::new(
                ctx,
                BufferDesc::staging(bytes.len() as u64),
                &format!("{name} staging"),
            )?;
            staging.write(0, bytes);
            // SAFETY: both buffers are borrowed from outside the closure and outlive the
            // call, which waits for the copy.
            unsafe { ctx.one_shot(|cmd| cmd.copy_buffer(&staging, &buffer, bytes.len() as u64))? };
        }
        Ok(buffer)
    }

    /// The mapped bytes of a host-visible buffer.
    pub fn mapped(&self) -> &[u8] {
        let a = self.allocation.as_ref().unwrap();
        &a.mapped_slice().expect("buffer is not host visible")[..self.size as usize]
    }

    /// Writes `bytes` at `offset` into a host-visible buffer (host-coherent memory:
    /// gpu-allocator picks HOST_COHERENT for CpuToGpu, so no flush is needed).
    pub fn write<T: bytemuck::Pod>(&mut self, offset: usize, data: &[T]) {
        let bytes: &[u8] = bytemuck::cast_slice(data);
        let a = self.allocation.as_mut().unwrap();
        a.mapped_slice_mut().expect("buffer is not host visible")[offset..offset + bytes.len()]
            .copy_from_slice(bytes);
    }
}

/// Memory for a buffer (`linear`) or an optimally tiled image, from the device's allocator.
pub(crate) fn allocate(
    ctx: &Context,
    requirements: vk::MemoryRequirements,
    location: MemoryLocation,
    linear: bool,
    name: &str,
) -> Result<Allocation> {
    let mib = requirements.size.div_ceil(1 << 20);
    // One allocation larger than every heap it may come from cannot succeed (and asking
    // the driver for it is invalid usage): refuse it with the sizes.
    let memory = &ctx.shared.memory_properties;
    let largest_heap = memory.memory_types[..memory.memory_type_count as usize]
        .iter()
        .enumerate()
        .filter(|(i, _)| requirements.memory_type_bits & (1 << i) != 0)
        .map(|(_, t)| memory.memory_heaps[t.heap_index as usize].size)
        .max()
        .unwrap_or(0);
    if requirements.size > largest_heap {
        return Err(Error::OutOfMemory(format!(
            "allocation of {mib} MiB for \"{name}\" is larger than the device's largest heap ({} MiB)",
            largest_heap >> 20
        )));
    }
    let desc = AllocationCreateDesc {
        name,
        requirements,
        location,
        linear,
        allocation_scheme: AllocationScheme::GpuAllocatorManaged,
    };
    ctx.shared
        .allocator
        .lock()
        .unwrap_or_else(|p| p.into_inner())
        .allocate(&desc)
        .map_err(|e| {
            Error::OutOfMemory(format!(
                "allocation of {mib} MiB for \"{name}\" failed ({e})"
            ))
        })
}

/// Adds what was being made and what to lower to an out-of-memory error.
pub(crate) fn explain_oom(e: Error, detail: impl FnOnce() -> String) -> Error {
    match e {
        Error::OutOfMemory(m) => Error::OutOfMemory(format!("{m}: {}", detail())),
        e => e,
    }
}

impl Drop for Buffer {
    fn drop(&mut self) {
        if let Some(a) = self.allocation.take() {
            let _ = self.shared.allocator.lock().unwrap().free(a);
        }
        // SAFETY: the owner guarantees the GPU no longer uses this buffer (frames wait on
        // their fence before dropping what they recorded).
        unsafe { self.shared.device.destroy_buffer(self.raw, None) };
        self.shared.destroyed(Kind::Buffer);
    }
}

impl Buffer {
    /// Drops the wrapper and frees its memory but leaves the Vulkan buffer alive: a leak
    /// on purpose, for the negative control of the teardown test (tests/soak.rs), which
    /// must see the validation layer report it when the device is destroyed. The buffer
    /// stays counted in [`Context::live`], as it is still alive.
    #[doc(hidden)]
    pub fn leak_for_negative_control(mut self) {
        if let Some(a) = self.allocation.take() {
            let _ = self.shared.allocator.lock().unwrap().free(a);
        }
        // Only the device reference may be released: forgetting it too would keep the
        // device alive, and the layer reports leaks only when the device is destroyed.
        let this = std::mem::ManuallyDrop::new(self);
        // SAFETY: `this` is never dropped, so its Arc is moved out exactly once; the other
        // fields own nothing (the allocation was taken above).
        drop(unsafe { std::ptr::read(&this.shared) });
    }
}
