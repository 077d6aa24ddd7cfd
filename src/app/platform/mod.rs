//! What the desktop window and the browser tab do differently, in one
//! place: where files come from and go to, where the autosave lives, and
//! the address. The rest of the app is the same code on both, and asks its
//! [`Host`] rather than the operating system.
//!
//! On the desktop a lesson is a path and a dialog answers at once; in the
//! browser a file is bytes that arrive later, a save is a download, and the
//! address (the URL fragment, see [`crate::link`]) follows the student's
//! place.

use std::path::PathBuf;

#[cfg(not(target_arch = "wasm32"))]
mod native;
#[cfg(not(target_arch = "wasm32"))]
pub use native::*;
#[cfg(target_arch = "wasm32")]
mod web;
#[cfg(target_arch = "wasm32")]
pub use web::*;

/// A lesson file the student chose: a path on the desktop, or the bytes the
/// browser read and the file's name.
#[derive(Clone, Debug, PartialEq)]
pub enum Opened {
    Path(PathBuf),
    Bytes(String, Vec<u8>),
}

impl Opened {
    /// The session's command that opens it.
    pub fn command(self) -> super::state::Command {
        match self {
            Opened::Path(p) => super::state::Command::OpenFile(p),
            Opened::Bytes(name, bytes) => super::state::Command::OpenBytes(name, bytes),
        }
    }
}
