//! The frame's per-frame data: the packet's records and blocks as bytes, and the buffers
//! that hold them from frame to frame (written with `Queue::write_buffer`, made again
//! larger when a frame's data outgrows them).

use super::scene_buffers::MIN_BUFFER_BYTES;
use crate::config::MAX_LIGHTS;
use crate::plan::{FramePacket, GpuLight, GpuView};
use bytemuck::Zeroable;

/// The frame's uniform and storage buffers (sets 1 and 3), and D3's index list.
pub struct Buffers {
    pub frame_block: wgpu::Buffer,
    pub lights: wgpu::Buffer,
    pub objects: wgpu::Buffer,
    pub layers: wgpu::Buffer,
    pub sorted: wgpu::Buffer,
    pub draws: wgpu::Buffer,
    pub views: wgpu::Buffer,
    pub volume_indices: wgpu::Buffer,
    /// T4 `sort = "triangles"`: the sorted draws' index list (`SortedTriangles::indices`).
    pub sorted_indices: wgpu::Buffer,
}

/// A frame's data, as bytes per buffer of [`Buffers`] (in its order).
pub struct Data {
    bytes: [Vec<u8>; 9],
}

const BUFFERS: [(&str, wgpu::BufferUsages); 9] = {
    use wgpu::BufferUsages as U;
    [
        ("frame block", U::UNIFORM),
        ("lights", U::UNIFORM),
        ("objects", U::STORAGE),
        ("shadow layers", U::STORAGE),
        ("sorted triangles", U::STORAGE),
        ("draw records", U::UNIFORM),
        ("view records", U::UNIFORM),
        ("volume indices", U::INDEX),
        ("sorted indices", U::INDEX),
    ]
};

/// Each of `records` at a multiple of the device's uniform offset alignment.
fn records<T: bytemuck::Pod>(records: &[T], stride: u32) -> Vec<u8> {
    let size = std::mem::size_of::<T>();
    let mut bytes = vec![0u8; (stride as usize * records.len()).max(stride as usize)];
    for (i, r) in records.iter().enumerate() {
        let at = i * stride as usize;
        bytes[at..at + size].copy_from_slice(bytemuck::bytes_of(r));
    }
    bytes
}

/// `size` rounded up to a multiple of the uniform offset alignment `align`.
pub fn stride_of(size: usize, align: u32) -> u32 {
    (size as u32).div_ceil(align) * align
}

impl Data {
    pub fn new(packet: &FramePacket, draw_stride: u32, view_stride: u32) -> Data {
        let block = packet.gpu_frame();
        let mut lights = vec![GpuLight::zeroed(); MAX_LIGHTS as usize];
        lights[..packet.lights.len()].copy_from_slice(&packet.lights);
        // Views in wgpu's clip space, y up as the plan's own (no correction): see mod.rs.
        let views: Vec<GpuView> = packet.gpu_views(glam::Mat4::IDENTITY).collect();
        Data {
            bytes: [
                bytemuck::bytes_of(&block).to_vec(),
                bytemuck::cast_slice(&lights).to_vec(),
                bytemuck::cast_slice(&packet.objects).to_vec(),
                bytemuck::cast_slice(&packet.shadow_layers).to_vec(),
                bytemuck::cast_slice(&packet.sorted.triangles).to_vec(),
                records(&packet.draw_records, draw_stride),
                records(&views, view_stride),
                bytemuck::cast_slice(&packet.volume_indices).to_vec(),
                bytemuck::cast_slice(&packet.sorted.indices).to_vec(),
            ],
        }
    }

    /// A buffer's size for `bytes`: at least [`MIN_BUFFER_BYTES`] (a binding must hold one
    /// element of its array, an empty list is bound too; the shaders never read the
    /// padding), with room to grow (a power of two) so that a frame with a few more
    /// objects does not make it again.
    fn capacity(bytes: &[u8]) -> u64 {
        (bytes.len().max(MIN_BUFFER_BYTES) as u64).next_power_of_two()
    }
}

impl Buffers {
    pub fn new(device: &wgpu::Device, data: &Data) -> Buffers {
        let [frame_block, lights, objects, layers, sorted, draws, views, volume_indices, sorted_indices] =
            std::array::from_fn(|i| {
                let (label, usage) = BUFFERS[i];
                device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some(label),
                    size: Data::capacity(&data.bytes[i]),
                    usage: usage | wgpu::BufferUsages::COPY_DST,
                    mapped_at_creation: false,
                })
            });
        Buffers {
            frame_block,
            lights,
            objects,
            layers,
            sorted,
            draws,
            views,
            volume_indices,
            sorted_indices,
        }
    }

    fn all(&self) -> [&wgpu::Buffer; 9] {
        [
            &self.frame_block,
            &self.lights,
            &self.objects,
            &self.layers,
            &self.sorted,
            &self.draws,
            &self.views,
            &self.volume_indices,
            &self.sorted_indices,
        ]
    }

    pub fn fits(&self, data: &Data) -> bool {
        self.all()
            .iter()
            .zip(&data.bytes)
            .all(|(b, bytes)| b.size() >= bytes.len() as u64)
    }

    pub fn write(&self, queue: &wgpu::Queue, data: &Data) {
        for (b, bytes) in self.all().into_iter().zip(&data.bytes) {
            if !bytes.is_empty() {
                queue.write_buffer(b, 0, bytes);
            }
        }
    }
}
