//! Ctrl-C (SIGINT) and SIGTERM: a flag that long loops check, so that a run or an encoding
//! stops cleanly, removing its temporary files, instead of dying mid-write; and a deadline, so
//! that one signal stops any command within half a second wherever it is.
//!
//! The binary calls [`install_handler`] once. The run loop, `decide`, the figures and
//! [`crate::video::VideoWriter`] check [`requested`] and stop with an "interrupted" error that
//! says what was kept. Work that does not check it (one long period of a huge crowd, a GPU
//! readback) is cut off by the deadline: [`GRACE_S`] after the signal the handler removes every
//! temporary file still registered ([`temp_sibling`]) and exits with [`EXIT_STATUS`]. A second
//! signal exits at once the same way.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;
#[cfg(feature = "cli")]
use std::time::Duration;

static REQUESTED: AtomicBool = AtomicBool::new(false);

/// Temporary files being written now (removed if the process is cut off).
static PENDING: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// The exit status of a process stopped by Ctrl-C (128 + SIGINT), as shells report it.
pub const EXIT_STATUS: u8 = 130;

/// How long after the first signal a command may take to stop on its own, s.
pub const GRACE_S: f64 = 0.3;

/// Has Ctrl-C (or SIGTERM) been received?
pub fn requested() -> bool {
    REQUESTED.load(Ordering::Relaxed)
}

/// Asks every loop that checks [`requested`] to stop (what the signal handler does).
pub fn request() {
    REQUESTED.store(true, Ordering::Relaxed);
}

/// The temporary sibling `NAME.tmpPID` of `path`, registered so that a cut-off process removes
/// it; call [`release_temp`] once it is renamed into place or removed.
pub fn temp_sibling(path: &Path) -> PathBuf {
    let mut name = path.file_name().map(|n| n.to_os_string()).unwrap_or_default();
    name.push(format!(".tmp{}", std::process::id()));
    let tmp = path.with_file_name(name);
    if let Ok(mut pending) = PENDING.lock() {
        pending.push(tmp.clone());
    }
    tmp
}

/// Forgets a temporary file of [`temp_sibling`] (committed or removed).
pub fn release_temp(tmp: &Path) {
    if let Ok(mut pending) = PENDING.lock() {
        if let Some(k) = pending.iter().rposition(|p| p == tmp) {
            pending.swap_remove(k);
        }
    }
}

/// Removes every registered temporary file; returns how many there were.
#[cfg(feature = "cli")]
fn remove_pending() -> usize {
    let files = match PENDING.lock() {
        Ok(mut pending) => std::mem::take(&mut *pending),
        Err(_) => Vec::new(),
    };
    for f in &files {
        let _ = std::fs::remove_file(f);
    }
    files.len()
}

#[cfg(feature = "cli")]
fn exit_now(why: &str) -> ! {
    let removed = remove_pending();
    eprintln!(
        "interrupted: {why}; exiting now. {removed} temporary file{} removed; files completed before the signal \
         (finished frames, say) are kept",
        if removed == 1 { " was" } else { "s were" }
    );
    std::process::exit(i32::from(EXIT_STATUS));
}

/// Installs the handler (feature `cli`): the first signal sets the flag and starts the [`GRACE_S`] deadline, a
/// second exits at once. Call once, from `main`.
#[cfg(feature = "cli")]
pub fn install_handler() -> Result<(), ctrlc::Error> {
    ctrlc::set_handler(|| {
        if REQUESTED.swap(true, Ordering::Relaxed) {
            exit_now("second signal");
        }
        eprintln!("interrupted: stopping (Ctrl-C again to exit at once)");
        std::thread::spawn(|| {
            std::thread::sleep(Duration::from_secs_f64(GRACE_S));
            exit_now("the command did not stop by itself in time");
        });
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn temp_names_carry_the_pid_and_are_released() {
        let path = Path::new("/nonexistent/dir/frame_00001.png");
        let tmp = temp_sibling(path);
        assert_eq!(
            tmp.file_name().and_then(|n| n.to_str()),
            Some(format!("frame_00001.png.tmp{}", std::process::id()).as_str()),
            "NAME.tmpPID beside NAME"
        );
        assert!(PENDING.lock().expect("lock").contains(&tmp), "registered while pending");
        release_temp(&tmp);
        assert!(!PENDING.lock().expect("lock").contains(&tmp), "released once committed");
    }
}
