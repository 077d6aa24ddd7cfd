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

pub fn rgb(pm: &tiny_skia::Pixmap) -> Vec<u8> {
    pm.data().chunks_exact(4).flat_map(|p| [p[0], p[1], p[2]]).collect()
}

/// The image averaged over blocks of 4×4 pixels: what differs in how two
/// renderers smooth an edge or hint a glyph (a pixel or two) fades, and
/// what a step changes (a node's colour, a line, a label) stays.
pub fn blocks(px: &[u8], w: usize) -> Vec<u8> {
    let h = px.len() / 3 / w;
    let (bw, bh) = (w / 4, h / 4);
    let mut out = Vec::with_capacity(bw * bh * 3);
    for by in 0..bh {
        for bx in 0..bw {
            for k in 0..3 {
                let mut s = 0u32;
                for y in 0..4 {
                    for x in 0..4 {
                        s += px[((by * 4 + y) * w + bx * 4 + x) * 3 + k] as u32;
                    }
                }
                out.push(((s + 8) / 16) as u8);
            }
        }
    }
    out
}

/// How far apart two RGB images `w` pixels wide are, seen in 4×4 blocks:
/// the mean difference per channel (0 to 255), and the share of blocks off
/// by more than 32 in some channel.
pub fn distance(a: &[u8], b: &[u8], w: usize) -> (f64, f64) {
    assert_eq!(a.len(), b.len(), "images of different sizes");
    let (a, b) = (blocks(a, w), blocks(b, w));
    let mut sum = 0u64;
    let mut far = 0usize;
    for (p, q) in a.chunks_exact(3).zip(b.chunks_exact(3)) {
        let d: Vec<u32> = (0..3).map(|k| p[k].abs_diff(q[k]) as u32).collect();
        sum += d.iter().sum::<u32>() as u64;
        if d.iter().any(|&x| x > 32) {
            far += 1;
        }
    }
    (sum as f64 / a.len() as f64, far as f64 / (a.len() / 3) as f64)
}

/// Whether a tool is here; if not, outside CI the test says so and stops.
pub fn have(tool: &str, package: &str) -> bool {
    let ok = std::process::Command::new(tool)
        .arg(if tool == "chromium" { "--version" } else { "-v" })
        .output()
        .is_ok();
    if !ok {
        assert!(
            std::env::var_os("CI").is_none(),
            "{tool} is missing; .ci/run installs {package}"
        );
        eprintln!("SKIPPED: {tool} is not installed (Debian's {package}; .ci/run installs it)");
    }
    ok
}

/// Every shipped lesson, and two of a lecturer's own (`tests/lessons/`: a
/// floor plan, a desk lamp's hierarchy of transforms), as (name, JSON).
pub fn lessons_and_own() -> Vec<(String, String)> {
    let own = ["floor-plan", "desk-lamp"].map(|n| {
        let path = format!("{}/tests/lessons/{n}.json", env!("CARGO_MANIFEST_DIR"));
        (n.to_string(), std::fs::read_to_string(path).unwrap())
    });
    treestep::lessons::BUILTIN
        .iter()
        .map(|(n, j)| (n.to_string(), j.to_string()))
        .chain(own)
        .collect()
}
