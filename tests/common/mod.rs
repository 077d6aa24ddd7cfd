//! Shared by the tests: seeded proptest configurations, scratch folders
//! that a test removes when it ends, and a ray's first crossing of a
//! polygon worked out without the library.

#![allow(dead_code)]

use proptest::test_runner::{Config, RngSeed};
use treestep::geom::DVec2;

/// A proptest configuration with a fixed seed, so that every run (and CI)
/// tests the same scenes, and no failure files are written.
pub fn seeded(seed: u64, cases: u32) -> Config {
    Config {
        cases,
        rng_seed: RngSeed::Fixed(seed),
        failure_persistence: None,
        ..Config::default()
    }
}

/// A folder of one test's own under the system's temporary folder, removed
/// when the test ends. A failing test keeps it, for a look at what it wrote.
pub struct Scratch(std::path::PathBuf);

impl Scratch {
    /// A new, empty folder: `treestep-{name}-{process}-{n}`.
    pub fn new(name: &str) -> Scratch {
        use std::sync::atomic::{AtomicUsize, Ordering};
        static N: AtomicUsize = AtomicUsize::new(0);
        let n = N.fetch_add(1, Ordering::Relaxed);
        let dir = std::env::temp_dir().join(format!("treestep-{name}-{}-{n}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        Scratch(dir)
    }

    /// A new folder holding one file, `file`, with `text` in it; the
    /// guard's path is the file's.
    pub fn file(name: &str, file: &str, text: impl AsRef<[u8]>) -> ScratchFile {
        let dir = Scratch::new(name);
        let path = dir.join(file);
        std::fs::write(&path, text).unwrap();
        ScratchFile { path, _dir: dir }
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        if !std::thread::panicking() {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }
}

impl std::ops::Deref for Scratch {
    type Target = std::path::Path;
    fn deref(&self) -> &std::path::Path {
        &self.0
    }
}

impl AsRef<std::path::Path> for Scratch {
    fn as_ref(&self) -> &std::path::Path {
        &self.0
    }
}

impl AsRef<std::ffi::OsStr> for Scratch {
    fn as_ref(&self) -> &std::ffi::OsStr {
        self.0.as_os_str()
    }
}

/// A file in a [`Scratch`] folder of its own, removed with it.
pub struct ScratchFile {
    path: std::path::PathBuf,
    _dir: Scratch,
}

impl std::ops::Deref for ScratchFile {
    type Target = std::path::Path;
    fn deref(&self) -> &std::path::Path {
        &self.path
    }
}

impl AsRef<std::path::Path> for ScratchFile {
    fn as_ref(&self) -> &std::path::Path {
        &self.path
    }
}

impl AsRef<std::ffi::OsStr> for ScratchFile {
    fn as_ref(&self) -> &std::ffi::OsStr {
        self.path.as_os_str()
    }
}

/// First crossing of a world-space polygon's boundary, written out
/// independently of the library.
pub fn first_crossing(o: DVec2, d: DVec2, poly: &[DVec2], max_t: f64) -> Option<f64> {
    let mut best: Option<f64> = None;
    for i in 0..poly.len() {
        let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
        let e = b - a;
        let den = d.x * e.y - d.y * e.x;
        if den == 0.0 {
            continue;
        }
        let w = a - o;
        let t = (w.x * e.y - w.y * e.x) / den;
        let u = (w.x * d.y - w.y * d.x) / den;
        if t > 0.0 && t <= max_t && (0.0..=1.0).contains(&u) && best.is_none_or(|b| t < b) {
            best = Some(t);
        }
    }
    best
}
