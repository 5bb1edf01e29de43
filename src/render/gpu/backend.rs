//! Which wgpu backend to open: a CLI/env choice and the order `Auto` tries them in.
use crate::render::RenderError;

/// The graphics backend to render with.
///
/// `Auto` picks a real GPU when there is one, else Vulkan lavapipe, else OpenGL llvmpipe (EGL
/// surfaceless). The environment variable `WGPU_BACKEND` (`vulkan`, `gl`, `metal`, `dx12`)
/// overrides `Auto`; an explicit choice is never overridden.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BackendChoice {
    /// Best available adapter, or `WGPU_BACKEND` when set.
    Auto,
    /// Vulkan (lavapipe when there is no GPU).
    Vulkan,
    /// OpenGL / GLES through EGL (llvmpipe when there is no GPU).
    Gl,
    /// Metal (macOS).
    Metal,
    /// Direct3D 12 (Windows).
    Dx12,
}

impl BackendChoice {
    /// Parse `auto`, `vulkan`/`vk`, `gl`/`gles`/`opengl`, `metal`/`mtl`, `dx12`/`d3d12`
    /// (case-insensitive); `origin` says where the text came from, for the error message.
    pub fn parse(value: &str, origin: &str) -> Result<BackendChoice, RenderError> {
        match value.trim().to_ascii_lowercase().as_str() {
            "auto" | "" => Ok(BackendChoice::Auto),
            "vulkan" | "vk" => Ok(BackendChoice::Vulkan),
            "gl" | "gles" | "opengl" => Ok(BackendChoice::Gl),
            "metal" | "mtl" => Ok(BackendChoice::Metal),
            "dx12" | "d3d12" => Ok(BackendChoice::Dx12),
            _ => Err(RenderError::UnknownBackend { value: value.to_string(), origin: origin.to_string() }),
        }
    }

    /// This choice with `Auto` replaced by `WGPU_BACKEND` when that is set, plus a description
    /// of where the choice came from.
    pub fn resolve_env(self) -> Result<(BackendChoice, String), RenderError> {
        if self != BackendChoice::Auto {
            return Ok((self, format!("{self:?} (explicit)")));
        }
        match std::env::var("WGPU_BACKEND") {
            Ok(value) if !value.trim().is_empty() => {
                let choice = BackendChoice::parse(&value, "environment variable WGPU_BACKEND")?;
                Ok((choice, format!("{choice:?} (from WGPU_BACKEND={value})")))
            }
            _ => Ok((BackendChoice::Auto, "Auto".to_string())),
        }
    }

    /// The wgpu backends this choice searches.
    pub fn backends(self) -> wgpu::Backends {
        match self {
            BackendChoice::Auto => wgpu::Backends::all(),
            BackendChoice::Vulkan => wgpu::Backends::VULKAN,
            BackendChoice::Gl => wgpu::Backends::GL,
            BackendChoice::Metal => wgpu::Backends::METAL,
            BackendChoice::Dx12 => wgpu::Backends::DX12,
        }
    }
}

/// Preference rank of an adapter for `Auto` (lower is better): real GPUs, then Vulkan
/// software, then GL software, then anything else.
pub(crate) fn auto_rank(info: &wgpu::AdapterInfo, is_software: bool) -> u32 {
    use wgpu::{Backend, DeviceType};
    if !is_software {
        return match info.device_type {
            DeviceType::DiscreteGpu => 0,
            DeviceType::IntegratedGpu => 1,
            DeviceType::VirtualGpu => 2,
            _ => 3,
        };
    }
    match info.backend {
        Backend::Vulkan => 10,
        Backend::Gl => 11,
        _ => 12,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_parse_and_unknown_names_say_the_choices() {
        assert_eq!(BackendChoice::parse("Vulkan", "test").unwrap(), BackendChoice::Vulkan);
        assert_eq!(BackendChoice::parse("gl", "test").unwrap(), BackendChoice::Gl);
        assert_eq!(BackendChoice::parse("dx12", "test").unwrap(), BackendChoice::Dx12);
        let message = BackendChoice::parse("opengl3", "WGPU_BACKEND").unwrap_err().to_string();
        assert!(message.contains("vulkan, gl, metal, dx12"), "{message}");
        assert!(message.contains("WGPU_BACKEND"), "{message}");
    }
}
