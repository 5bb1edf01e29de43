//! Known harmless messages Mesa prints while opening a headless adapter.
//!
//! Mesa writes some of these straight to stderr (the renderer cannot intercept them), others
//! arrive through the `log` crate from `wgpu_hal`. They are harmless on a machine without a
//! display: `XDG_RUNTIME_DIR is invalid` (no user session; set `XDG_RUNTIME_DIR` to a private
//! directory to silence it) and EGL's `eglInitialize` / DRI2 probe failures before it falls back
//! to the surfaceless platform. A binary's log filter can drop them with
//! [`is_harmless_driver_message`], or silence wgpu_hal with `RUST_LOG=wgpu_hal=error`.

/// Substrings of driver messages that are harmless on a headless machine.
pub const HARMLESS_DRIVER_MESSAGES: &[&str] =
    &["XDG_RUNTIME_DIR", "eglInitialize", "DRI2", "failed to load driver", "MESA-LOADER", "EGL_MESA_device_software"];

/// Whether a driver/log message is one of the known harmless headless start-up messages.
pub fn is_harmless_driver_message(message: &str) -> bool {
    HARMLESS_DRIVER_MESSAGES.iter().any(|needle| message.contains(needle))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mesa_start_up_noise_is_recognised() {
        assert!(is_harmless_driver_message("error: XDG_RUNTIME_DIR is invalid or not set in the environment."));
        assert!(is_harmless_driver_message("eglInitialize: DRI2: failed to authenticate"));
        assert!(!is_harmless_driver_message("Validation Error: buffer too small"));
    }
}
