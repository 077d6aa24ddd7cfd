//! Ctrl-C and SIGTERM during an export: the temporary file or folder it
//! was writing is removed before the process ends, as the signal would
//! have ended it, so that nothing half-written stays behind. (A SIGKILL
//! cannot be caught: the next export sweeps what it left.)
//!
//! Each temporary path is held by a [`Guard`] for as long as it is being
//! written. The first guard starts one thread that waits for the signals
//! (signal-hook's iterator, so nothing runs inside a signal handler).

use std::path::{Path, PathBuf};
use std::sync::{Mutex, Once};

/// The temporary paths being written now, by guard.
static HELD: Mutex<Vec<(u64, PathBuf, bool)>> = Mutex::new(Vec::new());
static NEXT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
static START: Once = Once::new();

/// Holds one temporary path: removed if SIGINT or SIGTERM arrives while
/// the guard lives; let go of when it is dropped or disarmed.
#[must_use = "the path is held only while the guard lives"]
pub struct Guard(u64);

impl Guard {
    /// Holds a temporary file.
    pub fn file(path: &Path) -> Guard {
        Guard::hold(path, false)
    }

    /// Holds a temporary folder, removed with everything in it.
    pub fn dir(path: &Path) -> Guard {
        Guard::hold(path, true)
    }

    fn hold(path: &Path, dir: bool) -> Guard {
        START.call_once(start);
        let id = NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        if let Ok(mut held) = HELD.lock() {
            held.push((id, path.to_path_buf(), dir));
        }
        Guard(id)
    }

    /// Lets go of the path now: from here on it holds what must be kept
    /// (an old export swapped out, say), whatever signal comes.
    pub fn disarm(&self) {
        if let Ok(mut held) = HELD.lock() {
            held.retain(|(id, ..)| *id != self.0);
        }
    }
}

impl Drop for Guard {
    fn drop(&mut self) {
        self.disarm();
    }
}

#[cfg(unix)]
fn start() {
    use signal_hook::consts::{SIGINT, SIGTERM};
    let Ok(mut signals) = signal_hook::iterator::Signals::new([SIGINT, SIGTERM]) else {
        return;
    };
    std::thread::spawn(move || {
        if let Some(sig) = signals.forever().next() {
            // The lock is kept, so that no writer takes a new path after
            // the sweep: the process ends holding it.
            let held = HELD.lock().unwrap_or_else(|e| e.into_inner());
            for (_, path, dir) in held.iter() {
                let _ = if *dir {
                    std::fs::remove_dir_all(path)
                } else {
                    std::fs::remove_file(path)
                };
            }
            // End as the signal would have ended the process.
            let _ = signal_hook::low_level::emulate_default_handler(sig);
            std::process::exit(128 + sig);
        }
    });
}

#[cfg(not(unix))]
fn start() {}
