//! GPU time per step, as the ash backend takes it (`vk::Timestamps`): a timestamp before
//! the first step ("start") and one after each step, named as the step; a step's time is
//! its mark's minus the previous one. Written between passes on the command encoder
//! (`TIMESTAMP_QUERY_INSIDE_ENCODERS`), resolved into a buffer at the end of the frame and
//! read back with its image. Kept from frame to frame, made again larger for a plan with
//! more steps.

/// A frame's marks and where they are resolved and read.
pub struct Timestamps {
    set: wgpu::QuerySet,
    capacity: u32,
    resolve: wgpu::Buffer,
    read: wgpu::Buffer,
    labels: Vec<String>,
}

impl Timestamps {
    /// Room for `marks` marks.
    pub fn new(device: &wgpu::Device, marks: u32) -> Timestamps {
        let bytes = marks as u64 * wgpu::QUERY_SIZE as u64;
        let buffer = |label, usage| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: bytes,
                usage,
                mapped_at_creation: false,
            })
        };
        use wgpu::BufferUsages as U;
        Timestamps {
            set: device.create_query_set(&wgpu::QuerySetDescriptor {
                label: Some("step timestamps"),
                ty: wgpu::QueryType::Timestamp,
                count: marks,
            }),
            capacity: marks,
            resolve: buffer("step timestamps resolved", U::QUERY_RESOLVE | U::COPY_SRC),
            read: buffer("step timestamps read back", U::COPY_DST | U::MAP_READ),
            labels: vec![],
        }
    }

    /// Whether a frame of `marks` marks fits.
    pub fn fits(&self, marks: u32) -> bool {
        marks <= self.capacity
    }

    /// Forgets the last frame's marks (before a frame is recorded).
    pub fn clear(&mut self) {
        self.labels.clear();
    }

    /// Marks the moment the commands recorded so far finish; marks beyond the capacity are
    /// dropped (the caller sized it for the plan: one per step and the start).
    pub fn mark(&mut self, encoder: &mut wgpu::CommandEncoder, label: impl Into<String>) {
        let index = self.labels.len() as u32;
        if index < self.capacity {
            encoder.write_timestamp(&self.set, index);
            self.labels.push(label.into());
        }
    }

    /// Resolves the frame's marks and copies them where `read` maps them (after the last
    /// mark).
    pub fn resolve(&self, encoder: &mut wgpu::CommandEncoder) {
        let n = self.labels.len() as u32;
        if n == 0 {
            return;
        }
        encoder.resolve_query_set(&self.set, 0..n, &self.resolve, 0);
        let bytes = n as u64 * wgpu::QUERY_SIZE as u64;
        encoder.copy_buffer_to_buffer(&self.resolve, 0, &self.read, 0, bytes);
    }

    /// Starts mapping the resolved marks: the frame's wait completes it.
    pub fn map(&self) {
        if !self.labels.is_empty() {
            self.read.slice(..).map_async(wgpu::MapMode::Read, |_| {});
        }
    }

    /// (label, ms since the previous mark) for every mark after the first, once the frame
    /// was waited for after `map`; `period_ns` is the queue's nanoseconds per tick.
    pub fn read(&self, period_ns: f32) -> Result<Vec<(String, f64)>, wgpu::MapRangeError> {
        let n = self.labels.len();
        if n == 0 {
            return Ok(vec![]);
        }
        let mapped = self.read.slice(..).get_mapped_range()?;
        let ticks: Vec<u64> = mapped
            .chunks_exact(8)
            .take(n)
            .map(|b| u64::from_le_bytes(b.try_into().expect("8 bytes")))
            .collect();
        drop(mapped);
        self.read.unmap();
        Ok((1..n)
            .map(|i| {
                let ns = ticks[i].saturating_sub(ticks[i - 1]) as f64 * period_ns as f64;
                (self.labels[i].clone(), ns * 1e-6)
            })
            .collect())
    }
}
