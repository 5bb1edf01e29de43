//! Ctrl-C (SIGINT) and SIGTERM: a flag that long loops check, so that a run or an encoding
//! stops cleanly, removing its temporary files, instead of dying mid-write.
//!
//! The binary calls [`install_handler`] once; the run loop and [`crate::video::VideoWriter`]
//! check [`requested`] and stop with an "interrupted" error. A second Ctrl-C exits at once.

use std::sync::atomic::{AtomicBool, Ordering};

static REQUESTED: AtomicBool = AtomicBool::new(false);

/// The exit status of a process stopped by Ctrl-C (128 + SIGINT), as shells report it.
pub const EXIT_STATUS: u8 = 130;

/// Has Ctrl-C (or SIGTERM) been received?
pub fn requested() -> bool {
    REQUESTED.load(Ordering::Relaxed)
}

/// Asks every loop that checks [`requested`] to stop (what the signal handler does).
pub fn request() {
    REQUESTED.store(true, Ordering::Relaxed);
}

/// Installs the handler: the first signal sets the flag, a second exits at once with
/// [`EXIT_STATUS`] (temporary files `*.tmpPID` may then remain). Call once, from `main`.
pub fn install_handler() -> Result<(), ctrlc::Error> {
    ctrlc::set_handler(|| {
        if REQUESTED.swap(true, Ordering::Relaxed) {
            eprintln!("interrupted again: exiting now (temporary files *.tmp<pid> may remain)");
            std::process::exit(i32::from(EXIT_STATUS));
        }
        eprintln!("interrupted: stopping after the current step (Ctrl-C again to exit at once)");
    })
}
