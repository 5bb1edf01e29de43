//! What adapter a renderer runs on, and whether it is a software rasteriser.

/// Name, backend and kind of the adapter a [`crate::render::gpu::Renderer`] uses.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct AdapterSummary {
    /// Adapter name, e.g. `llvmpipe (LLVM 15.0.6, 256 bits)`.
    pub name: String,
    /// wgpu backend, e.g. `Vulkan` or `Gl`.
    pub backend: wgpu::Backend,
    /// Device type reported by the driver.
    pub device_type: wgpu::DeviceType,
    /// Driver name and version, as reported.
    pub driver: String,
    /// Mesa llvmpipe / lavapipe (or another CPU rasteriser): deterministic, compared exactly.
    pub is_software: bool,
}

impl AdapterSummary {
    /// The summary of a wgpu adapter's info.
    pub fn from_info(info: &wgpu::AdapterInfo) -> AdapterSummary {
        let name = info.name.to_ascii_lowercase();
        let is_software = info.device_type == wgpu::DeviceType::Cpu
            || ["llvmpipe", "lavapipe", "softpipe", "swiftshader"].iter().any(|soft| name.contains(soft));
        AdapterSummary {
            name: info.name.clone(),
            backend: info.backend,
            device_type: info.device_type,
            driver: format!("{} {}", info.driver, info.driver_info).trim().to_string(),
            is_software,
        }
    }

    /// A short file-name-safe tag such as `llvmpipe-gl` or `lavapipe-vulkan`.
    pub fn slug(&self) -> String {
        let lower = self.name.to_ascii_lowercase();
        let first_word = lower.split(|c: char| !c.is_ascii_alphanumeric()).find(|w| !w.is_empty()).unwrap_or("adapter");
        let family =
            if self.backend == wgpu::Backend::Vulkan && first_word == "llvmpipe" { "lavapipe" } else { first_word };
        format!("{family}-{}", format!("{:?}", self.backend).to_ascii_lowercase())
    }
}

impl std::fmt::Display for AdapterSummary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} ({:?}, {:?}{})",
            self.name,
            self.backend,
            self.device_type,
            if self.is_software { ", software" } else { "" }
        )
    }
}
