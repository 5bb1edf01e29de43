//! A vertex buffer that grows (by powers of two) to hold each frame's data.

/// A reusable GPU vertex buffer.
pub(crate) struct GrowableBuffer {
    label: &'static str,
    buffer: Option<wgpu::Buffer>,
    capacity_bytes: u64,
}

impl GrowableBuffer {
    pub(crate) fn new(label: &'static str) -> GrowableBuffer {
        GrowableBuffer { label, buffer: None, capacity_bytes: 0 }
    }

    /// Upload `bytes`, reallocating when they do not fit (nothing to do when empty).
    pub(crate) fn upload(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, bytes: &[u8]) {
        if bytes.is_empty() {
            return;
        }
        let needed = (bytes.len() as u64).next_power_of_two().max(1024);
        if self.buffer.is_none() || self.capacity_bytes < needed {
            self.buffer = Some(device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(self.label),
                size: needed,
                usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            }));
            self.capacity_bytes = needed;
        }
        if let Some(buffer) = self.buffer.as_ref() {
            queue.write_buffer(buffer, 0, bytes);
        }
    }

    /// The buffer, once something was uploaded.
    pub(crate) fn buffer(&self) -> Option<&wgpu::Buffer> {
        self.buffer.as_ref()
    }
}
