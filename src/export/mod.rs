//! Frames to files and decks. The folder formats write `frame-0001.png`
//! onwards, an `index.json` of captions, and a contact sheet, rendered on
//! every core and written atomically: the output folder is built beside
//! the target and renamed into place, so a failed export leaves nothing
//! half-written and a re-export replaces the old one whole. The deck
//! formats write one file (a PDF, a handout, an animation, an HTML deck)
//! from one or more lessons, just as atomically ([`file`]).

pub mod anim;
pub mod deck;
pub mod file;
#[cfg(feature = "pdf")]
pub mod handout;
pub mod html;
pub mod ours;
pub mod paper;
#[cfg(feature = "pdf")]
pub mod pdf;
pub mod pptx;
#[cfg(not(target_arch = "wasm32"))]
pub mod signals;
pub mod zip;

pub use deck::{Cover, Deck, Part};
pub use paper::Paper;

use crate::lesson::Lesson;
use crate::render::display::{Anchor, Font, Item, Pt, Rect, SceneView, Text};
use crate::render::{skia, svg, Frames, Panels, Preset, Style, ThemeName};
use crate::run::Outcome;
use serde_json::json;
use std::fmt;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// The smallest and largest frame sizes.
pub const MIN_SIZE: (u32, u32) = (320, 180);
pub const MAX_SIZE: (u32, u32) = (7680, 4320);
/// The most frames one export writes unless told otherwise.
pub const DEFAULT_MAX_FRAMES: usize = 20_000;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// A folder of PNG frames.
    Png,
    /// A folder of SVG frames.
    Svg,
    /// One vector PDF, a page per frame.
    Pdf,
    /// A PDF to print, six frames a page with their captions and notes.
    Handout,
    /// A looping GIF.
    Gif,
    /// A looping animated PNG.
    Apng,
    /// One self-contained HTML deck.
    Html,
    /// A PowerPoint deck: a slide per frame, notes in its notes pane.
    Pptx,
}

impl Format {
    pub const NAMES: [&'static str; 8] = ["png", "svg", "pdf", "handout", "gif", "apng", "html", "pptx"];

    pub fn parse(s: &str) -> Option<Format> {
        match s {
            "png" => Some(Format::Png),
            "svg" => Some(Format::Svg),
            "pdf" => Some(Format::Pdf),
            "handout" => Some(Format::Handout),
            "gif" => Some(Format::Gif),
            "apng" => Some(Format::Apng),
            "html" => Some(Format::Html),
            "pptx" => Some(Format::Pptx),
            _ => None,
        }
    }

    /// The name `--format` takes.
    pub fn name(self) -> &'static str {
        Format::NAMES[self as usize]
    }

    /// What it makes, in words.
    pub fn noun(self) -> &'static str {
        match self {
            Format::Png => "a folder of PNG frames",
            Format::Svg => "a folder of SVG frames",
            Format::Pdf => "a PDF",
            Format::Handout => "a handout",
            Format::Gif => "a GIF",
            Format::Apng => "an APNG",
            Format::Html => "an HTML deck",
            Format::Pptx => "a PowerPoint deck",
        }
    }

    /// The extension of the files it writes.
    pub fn ext(self) -> &'static str {
        match self {
            Format::Png | Format::Apng => "png",
            Format::Svg => "svg",
            Format::Pdf | Format::Handout => "pdf",
            Format::Gif => "gif",
            Format::Html => "html",
            Format::Pptx => "pptx",
        }
    }

    /// Whether it writes a folder of frames (else one file).
    pub fn is_folder(self) -> bool {
        matches!(self, Format::Png | Format::Svg)
    }

    /// Whether several lessons can go into one file of it.
    pub fn takes_several(self) -> bool {
        matches!(self, Format::Pdf | Format::Handout | Format::Html | Format::Pptx)
    }

    /// The format to write to `out`: the one given, if the file's name does
    /// not say another; else the one its extension names (`lecture.pdf` a
    /// PDF, `loop.gif` a GIF, `deck.html` an HTML deck, `walk.png` an
    /// APNG); else a folder of PNG frames. A name that says another format
    /// than the one given is refused, in one line.
    pub fn for_out(given: Option<Format>, out: &Path) -> Result<Format, String> {
        let ext = out
            .extension()
            .map(|e| e.to_string_lossy().to_ascii_lowercase())
            .unwrap_or_default();
        let named: &[Format] = match ext.as_str() {
            "pdf" => &[Format::Pdf, Format::Handout],
            "gif" => &[Format::Gif],
            "png" | "apng" => &[Format::Apng],
            "html" | "htm" => &[Format::Html],
            "pptx" => &[Format::Pptx],
            "svg" => &[],
            _ => return Ok(given.unwrap_or(Format::Png)),
        };
        let shown = out.display();
        match given {
            Some(f) if named.contains(&f) => Ok(f),
            Some(f) if f.is_folder() => Err(format!(
                "--format {} writes a folder of frames, but {shown} names a .{ext} file; give a folder name such as slides/",
                f.name()
            )),
            Some(f) => Err(format!(
                "--format {} writes {}, but {shown} ends in .{ext}; end it in .{}, or leave out --format to write what the name says",
                f.name(),
                f.noun(),
                f.ext()
            )),
            None => named.first().copied().ok_or_else(|| {
                format!("{shown}: one SVG file is not an export; --format svg writes a folder of SVG frames, so give a folder name")
            }),
        }
    }
}

/// Why an export could not be done.
#[derive(Debug, PartialEq, Eq)]
pub struct ExportError(pub String);

impl fmt::Display for ExportError {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str(&self.0)
    }
}

/// `WxH`, within [`MIN_SIZE`] and [`MAX_SIZE`].
pub fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let (w, h) = s
        .split_once(['x', 'X'])
        .ok_or_else(|| format!("size `{s}` is not WIDTHxHEIGHT, e.g. 1280x720"))?;
    let w: u32 = w
        .trim()
        .parse()
        .map_err(|_| format!("width `{w}` is not a whole number"))?;
    let h: u32 = h
        .trim()
        .parse()
        .map_err(|_| format!("height `{h}` is not a whole number"))?;
    if w < MIN_SIZE.0 || h < MIN_SIZE.1 || w > MAX_SIZE.0 || h > MAX_SIZE.1 {
        return Err(format!(
            "size {w}x{h} is outside {}x{} to {}x{}",
            MIN_SIZE.0, MIN_SIZE.1, MAX_SIZE.0, MAX_SIZE.1
        ));
    }
    Ok((w, h))
}

/// A frame list like `1-20,31` (1-based, as the files are numbered) into
/// sorted, distinct 0-based frame indices, checked against `count` frames.
pub fn parse_frames(s: &str, count: usize) -> Result<Vec<usize>, String> {
    let mut out = Vec::new();
    for part in s.split(',').map(str::trim) {
        let num = |x: &str| -> Result<usize, String> {
            x.trim()
                .parse::<usize>()
                .map_err(|_| format!("`{x}` in --frames is not a frame number"))
        };
        let (a, b) = match part.split_once('-') {
            Some((a, b)) => (num(a)?, num(b)?),
            None => {
                let a = num(part)?;
                (a, a)
            }
        };
        if a == 0 || b < a {
            return Err(format!("`{part}` in --frames is not a range of frames from 1"));
        }
        if b > count {
            return Err(format!("frame {b} is beyond the trace, which has {count} frames"));
        }
        out.extend(a - 1..b);
    }
    out.sort_unstable();
    out.dedup();
    Ok(out)
}

/// Which frames to export, each given or not: by number (`--frames 1-20,31`),
/// by what their step does (`--steps pop,emit`, as the trace names ops), and
/// by phase (`--phase build` or `query`). A frame must meet every one given.
#[derive(Clone, Copy, Debug, Default)]
pub struct Choice<'a> {
    pub frames: Option<&'a str>,
    pub steps: Option<&'a str>,
    pub phase: Option<&'a str>,
}

/// The 0-based frames of `f` that `choice` keeps, in order; `None` when it
/// asks for no choice (every frame).
pub fn choose_frames(f: &crate::render::Frames, choice: &Choice) -> Result<Option<Vec<usize>>, String> {
    if choice.frames.is_none() && choice.steps.is_none() && choice.phase.is_none() {
        return Ok(None);
    }
    let count = f.len();
    let numbered = choice.frames.map(|s| parse_frames(s, count)).transpose()?;
    let ops = f.ops();
    let steps: Option<Vec<&str>> = match choice.steps {
        None => None,
        Some(s) => {
            let wanted: Vec<&str> = s.split(',').map(str::trim).filter(|x| !x.is_empty()).collect();
            if wanted.is_empty() {
                return Err("--steps names no step; give ops such as pop,emit".into());
            }
            if let Some(bad) = wanted.iter().find(|w| !ops.contains(w)) {
                return Err(format!(
                    "`{bad}` in --steps is not a step of this lesson's kind; its steps are {}",
                    ops.join(", ")
                ));
            }
            Some(wanted)
        }
    };
    let (build, _) = f.phase_lengths();
    // Some(true): the build's frames; Some(false): the query's.
    let in_build = match choice.phase {
        None => None,
        Some("build") => Some(true),
        Some("query") => Some(false),
        Some(p) => return Err(format!("--phase is build or query, not `{p}`")),
    };
    let phase_ok = |i: usize| match in_build {
        None => true,
        Some(true) => (1..=build).contains(&i),
        Some(false) => i > build,
    };
    let keep = |i: usize| {
        phase_ok(i)
            && steps
                .as_ref()
                .is_none_or(|w| f.op_at(i).is_some_and(|op| w.contains(&op)))
    };
    let chosen: Vec<usize> = match numbered {
        Some(n) => n.into_iter().filter(|&i| keep(i)).collect(),
        None => (0..count).filter(|&i| keep(i)).collect(),
    };
    if chosen.is_empty() {
        let given: Vec<String> = [
            ("frames", choice.frames),
            ("steps", choice.steps),
            ("phase", choice.phase),
        ]
        .iter()
        .filter_map(|(k, v)| v.map(|v| format!("--{k} {v}")))
        .collect();
        return Err(format!("no frame of this lesson meets {}", given.join(" and ")));
    }
    Ok(Some(chosen))
}

/// What to export.
#[derive(Clone, Debug)]
pub struct Job {
    pub out: PathBuf,
    pub format: Format,
    pub size: (u32, u32),
    pub theme: ThemeName,
    /// For a screen or a lecture hall.
    pub preset: Preset,
    /// The panels to draw; `None` for the preset's own.
    pub panels: Option<Panels>,
    /// 0-based frames; `None` for all.
    pub frames: Option<Vec<usize>>,
    /// Show a progress bar on stderr (it hides itself off a terminal).
    pub progress: bool,
    /// Where the lesson came from, for index.json.
    pub source: String,
    /// Counts the frames written, for a progress display elsewhere.
    pub counter: Option<std::sync::Arc<AtomicUsize>>,
    /// The most frames this export may write.
    pub max_frames: usize,
    /// The largest deck file it may write; `None`: the format's own limit
    /// ([`max_deck_bytes`]).
    pub max_bytes: Option<u64>,
    /// Where the lecturer's notes go.
    pub notes: Notes,
    /// The handout's paper.
    pub paper: Paper,
    /// An animation's frames a second.
    pub fps: f32,
}

impl Job {
    /// The threads that draw frames.
    pub fn workers(&self) -> usize {
        std::thread::available_parallelism().map_or(1, |n| n.get())
    }

    /// The style every frame of this job is drawn in.
    pub fn style(&self) -> Style {
        Style {
            preset: self.preset,
            panels: self.panels,
            notes: self.notes == Notes::Slide,
            ..Style::slide(self.size.0, self.size.1, self.theme)
        }
    }
}

/// Where an export puts the lecturer's notes. Whatever it says, every note
/// is in a folder's `index.json`, and in an HTML deck's notes (N) and
/// presenter view (P), which the lecturer's own screen shows.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Notes {
    /// Never on a slide the hall sees, nor in the handout students get.
    #[default]
    Off,
    /// On each slide, under its caption (and in the handout).
    Slide,
    /// A PDF's notes pages: after each slide, a page with the slide small
    /// and its note, as Beamer's notes pages are.
    Pages,
    /// A `.pdfpc` file beside the PDF, for the pdfpc presenter console.
    Pdfpc,
}

impl Notes {
    pub const NAMES: [&'static str; 4] = ["off", "slide", "pages", "pdfpc"];

    pub fn parse(s: &str) -> Option<Notes> {
        Some(match s {
            "off" => Notes::Off,
            "slide" => Notes::Slide,
            "pages" => Notes::Pages,
            "pdfpc" => Notes::Pdfpc,
            _ => return None,
        })
    }
}

/// What an export wrote.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Summary {
    pub frames: usize,
    pub dir: PathBuf,
    /// Old exports of this folder kept aside, because a file was added to
    /// them while a re-export ran (`slides.kept-DATE`); never swept.
    pub kept: Vec<PathBuf>,
}

impl Summary {
    /// A line for each old export kept aside, to say after the export's own.
    pub fn kept_notes(&self) -> Vec<String> {
        self.kept
            .iter()
            .map(|k| {
                format!(
                    "an earlier export, with a file that was added to it while it was replaced, is kept at {}; it is yours to keep or delete",
                    k.display()
                )
            })
            .collect()
    }
}

/// The file name of a 0-based frame.
pub fn frame_file(i: usize, f: Format) -> String {
    format!("frame-{:04}.{}", i + 1, f.ext())
}

/// Renders one frame in the job's format.
pub fn render_frame(frames: &mut Frames, i: usize, style: &Style, format: Format) -> (Vec<u8>, Option<SceneView>) {
    frames.seek(i);
    let list = frames.draw(style);
    // A folder holds PNG or SVG frames.
    let bytes = if format == Format::Svg {
        svg::render(&list).into_bytes()
    } else {
        skia::encode_png(&skia::render(&list))
    };
    (bytes, list.scene_view())
}

pub(crate) const MARK: &str = "treestep export";
/// Written first into every export folder, so that a folder left by a
/// killed export can be told from anything else before it is removed.
const STAMP: &str = ".treestep-export";

/// The bytes free to this user on the file system holding `dir`.
#[cfg(target_os = "linux")]
fn free_space(dir: &Path) -> Option<u64> {
    use std::os::unix::ffi::OsStrExt;
    let path = std::ffi::CString::new(dir.as_os_str().as_bytes()).ok()?;
    let mut st = std::mem::MaybeUninit::<libc::statvfs>::uninit();
    // SAFETY: a NUL-terminated path and a buffer the size statvfs writes.
    let st = unsafe {
        if libc::statvfs(path.as_ptr(), st.as_mut_ptr()) != 0 {
            return None;
        }
        st.assume_init()
    };
    // A file system with no blocks at all (/proc) says nothing of its room.
    (st.f_blocks > 0).then(|| st.f_bavail as u64 * st.f_frsize as u64)
}

#[cfg(not(target_os = "linux"))]
fn free_space(_: &Path) -> Option<u64> {
    None
}

/// Whether `dir` holds an earlier export to replace (false: it is absent
/// or empty). A folder may be replaced only if every entry in it is one
/// that earlier export wrote, as its `index.json` lists; anything else
/// the user put there is named, and nothing is touched.
fn replaceable(dir: &Path) -> Result<bool, ExportError> {
    let cannot = |e: std::io::Error| ExportError(format!("{}: cannot read the output folder: {e}", dir.display()));
    let entries = match std::fs::read_dir(dir) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(false),
        Err(e) => return Err(cannot(e)),
        Ok(entries) => entries.collect::<Result<Vec<_>, _>>().map_err(cannot)?,
    };
    if entries.is_empty() {
        return Ok(false);
    }
    let index = std::fs::read_to_string(dir.join("index.json")).unwrap_or_default();
    let index = serde_json::from_str::<serde_json::Value>(&index)
        .ok()
        .filter(|v| v["generator"] == MARK);
    let Some(index) = index else {
        return Err(ExportError(format!(
            "{}: the folder is not empty and was not written by treestep export; choose another --out",
            dir.display()
        )));
    };
    let mut ours: std::collections::HashSet<String> = ["index.json", STAMP].map(String::from).into();
    ours.extend(index["contact_sheet"].as_str().map(String::from));
    if let Some(frames) = index["frames"].as_array() {
        ours.extend(frames.iter().filter_map(|f| f["file"].as_str().map(String::from)));
    }
    let mut names: Vec<String> = entries
        .iter()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    let is_file = |n: &str| std::fs::symlink_metadata(dir.join(n)).is_ok_and(|m| m.is_file());
    if let Some(other) = names.iter().find(|n| !ours.contains(*n) || !is_file(n)) {
        return Err(ExportError(format!(
            "{}: the folder holds {other}, which no earlier export wrote; move it away or choose another --out",
            dir.display()
        )));
    }
    Ok(true)
}

/// Swaps the folders at `a` and `b` in one step, so that `b` holds either
/// the old or the new folder at every moment.
#[cfg(target_os = "linux")]
fn exchange(a: &Path, b: &Path) -> std::io::Result<()> {
    use std::ffi::CString;
    use std::os::unix::ffi::OsStrExt;
    let c = |p: &Path| CString::new(p.as_os_str().as_bytes()).map_err(std::io::Error::other);
    let (ca, cb) = (c(a)?, c(b)?);
    // SAFETY: both are valid NUL-terminated paths that outlive the call.
    let r = unsafe {
        libc::renameat2(
            libc::AT_FDCWD,
            ca.as_ptr(),
            libc::AT_FDCWD,
            cb.as_ptr(),
            libc::RENAME_EXCHANGE,
        )
    };
    if r == 0 {
        Ok(())
    } else {
        Err(std::io::Error::last_os_error())
    }
}

#[cfg(not(target_os = "linux"))]
fn exchange(_: &Path, _: &Path) -> std::io::Result<()> {
    Err(std::io::Error::from(std::io::ErrorKind::Unsupported))
}

/// Whether process `pid` is still running (where that cannot be known, it
/// is taken to be).
pub(crate) fn alive(pid: u32) -> bool {
    if cfg!(target_os = "linux") {
        Path::new("/proc").join(pid.to_string()).exists()
    } else {
        true
    }
}

/// Removes what killed exports into `parent` left: `.NAME.tmp-PID` and
/// `.NAME.old-PID` folders of processes no longer running, and only those
/// holding the stamp every export writes first (or empty: killed before it).
fn sweep(parent: &Path) {
    let Ok(entries) = std::fs::read_dir(parent) else {
        return;
    };
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        let Some(rest) = name.strip_prefix('.') else { continue };
        let pid = rest
            .rsplit_once(".tmp-")
            .or_else(|| rest.rsplit_once(".old-"))
            .and_then(|(_, pid)| pid.parse::<u32>().ok());
        let Some(pid) = pid else { continue };
        let path = e.path();
        let Ok(inside) = std::fs::read_dir(&path).map(|d| d.flatten().collect::<Vec<_>>()) else {
            continue;
        };
        // Stamped, or killed before the stamp was written; and holding only
        // what an export writes.
        let stamped = inside.is_empty() || std::fs::read_to_string(path.join(STAMP)).is_ok_and(|s| s.trim() == MARK);
        let only_ours = inside
            .iter()
            .all(|e| e.file_type().is_ok_and(|t| t.is_file()) && export_writes(&e.file_name().to_string_lossy()));
        let is_dir = std::fs::symlink_metadata(&path).is_ok_and(|m| m.is_dir());
        if pid != std::process::id() && is_dir && stamped && only_ours && !alive(pid) {
            let _ = std::fs::remove_dir_all(&path);
        }
    }
}

/// Whether an export writes a file of this name into its folder.
fn export_writes(name: &str) -> bool {
    let frame = name
        .strip_prefix("frame-")
        .and_then(|r| r.strip_suffix(".png").or_else(|| r.strip_suffix(".svg")))
        .is_some_and(|n| n.len() >= 4 && n.bytes().all(|c| c.is_ascii_digit()));
    frame || [STAMP, "index.json", "contact-sheet.png"].contains(&name)
}

/// Exports the frames of one run of a lesson.
pub fn export(lesson: &Lesson, outcome: &Outcome, job: &Job) -> Result<Summary, ExportError> {
    if !job.format.is_folder() {
        return Err(ExportError(format!(
            "--format {} writes one file: export it as a deck",
            job.format.name()
        )));
    }
    let count = Frames::new(lesson, outcome).len();
    let wanted: Vec<usize> = match &job.frames {
        Some(f) => {
            if let Some(&bad) = f.iter().find(|&&i| i >= count) {
                return Err(ExportError(format!(
                    "frame {} is beyond the trace, which has {count} frames",
                    bad + 1
                )));
            }
            f.clone()
        }
        None => (0..count).collect(),
    };
    let (w, h) = job.size;
    if w < MIN_SIZE.0 || h < MIN_SIZE.1 || w > MAX_SIZE.0 || h > MAX_SIZE.1 {
        return Err(ExportError(format!("size {w}x{h} is outside 320x180 to 7680x4320")));
    }
    if wanted.len() > job.max_frames {
        return Err(ExportError(format!(
            "{}: an export of {} frames is over the limit of {}; choose some with --frames (1-{}, say), or raise the limit with --max-frames",
            job.source,
            wanted.len(),
            job.max_frames,
            job.max_frames
        )));
    }
    let dir = job.out.clone();
    let exists = replaceable(&dir)?;
    let name = dir
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "export".into());
    let parent = dir
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    sweep(parent);
    // A slide's PNG takes about a byte per six pixels (more when it is busy);
    // an eighth is a floor, so an export refused here could never fit.
    let least = wanted.len() as u64 * (w as u64 * h as u64 / 8);
    if let Some(free) = free_space(parent).filter(|&free| least > free) {
        return Err(ExportError(format!(
            "{} frames at {w}x{h} need at least {} MB, and {} has {} MB free; export fewer with --frames, or a smaller --size",
            wanted.len(),
            least >> 20,
            parent.display(),
            free >> 20
        )));
    }
    let tmp = parent.join(format!(".{name}.tmp-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&tmp);
    std::fs::create_dir_all(&tmp)
        .and_then(|()| std::fs::write(tmp.join(STAMP), format!("{MARK}\n")))
        .map_err(|e| ExportError(format!("{}: cannot create the output folder: {e}", dir.display())))?;
    #[cfg(not(target_arch = "wasm32"))]
    let guard = signals::Guard::dir(&tmp);
    let result = write_all(lesson, outcome, job, &wanted, &tmp);
    if let Err(e) = result {
        let _ = std::fs::remove_dir_all(&tmp);
        return Err(e);
    }
    // From the swap on, `tmp` may hold the old export, which is not the
    // signal's to remove; a signal now leaves a stamped folder, swept later.
    #[cfg(not(target_arch = "wasm32"))]
    guard.disarm();
    // Swap the new folder in: in one step where the system can, so that the
    // target holds the old export or the new one, whole, at every moment.
    if exists {
        let old = parent.join(format!(".{name}.old-{}", std::process::id()));
        let swapped = match exchange(&tmp, &dir) {
            Ok(()) => Ok(tmp.clone()),
            Err(_) => std::fs::rename(&dir, &old)
                .and_then(|()| {
                    std::fs::rename(&tmp, &dir).inspect_err(|_| {
                        let _ = std::fs::rename(&old, &dir);
                    })
                })
                .map(|()| old.clone()),
        };
        match swapped {
            // `gone` holds the old export; checked again, in case a file
            // was put there while this export ran.
            Ok(gone) => {
                if replaceable(&gone).is_ok() {
                    let _ = std::fs::remove_dir_all(&gone);
                } else {
                    // A file was put into the old export while this one ran:
                    // the old folder, with it, is kept under a name no sweep
                    // matches, and every later export names it again.
                    let kept = file::rename_aside(&gone, parent, &name, KEPT).map_err(|e| {
                        ExportError(format!(
                            "{}: written, but a file was added to the old export while it ran; the old export, with that file, is at {} and could not be renamed: {e}",
                            dir.display(),
                            gone.display()
                        ))
                    })?;
                    return Ok(Summary {
                        frames: wanted.len(),
                        dir,
                        kept: vec![kept],
                    });
                }
            }
            Err(e) => {
                let _ = std::fs::remove_dir_all(&tmp);
                return Err(ExportError(format!(
                    "{}: cannot replace the old export: {e}",
                    dir.display()
                )));
            }
        }
    } else if let Err(e) = std::fs::rename(&tmp, &dir) {
        let _ = std::fs::remove_dir_all(&tmp);
        return Err(ExportError(format!(
            "{}: cannot write the output folder: {e}",
            dir.display()
        )));
    }
    let kept = kept_beside(parent, &name);
    Ok(Summary {
        frames: wanted.len(),
        dir,
        kept,
    })
}

/// The suffix of an old export kept aside: `slides.kept-20261224T003300Z`.
const KEPT: &str = ".kept-";

/// The old exports of `NAME` kept aside in `parent`, by name.
fn kept_beside(parent: &Path, name: &str) -> Vec<PathBuf> {
    let prefix = format!("{name}{KEPT}");
    let mut kept: Vec<PathBuf> = std::fs::read_dir(parent)
        .into_iter()
        .flatten()
        .flatten()
        .filter(|e| e.file_name().to_string_lossy().starts_with(&prefix))
        .map(|e| e.path())
        .collect();
    kept.sort();
    kept
}

/// A moment as `YYYYMMDDTHHMMSSZ`, in UTC (days to a civil date by Howard
/// Hinnant's algorithm).
pub(crate) fn utc_stamp(t: std::time::SystemTime) -> String {
    let secs = t.duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_secs()) as i64;
    let (days, rem) = (secs.div_euclid(86_400), secs.rem_euclid(86_400));
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}{m:02}{d:02}T{:02}{:02}{:02}Z",
        rem / 3600,
        rem / 60 % 60,
        rem % 60
    )
}

fn io_err(p: &Path, e: std::io::Error) -> ExportError {
    ExportError(format!("{}: {e}", p.display()))
}

fn write_all(lesson: &Lesson, outcome: &Outcome, job: &Job, wanted: &[usize], tmp: &Path) -> Result<(), ExportError> {
    let style = job.style();
    let bar = if job.progress {
        crate::progress::frames_bar(wanted.len())
    } else {
        indicatif::ProgressBar::hidden()
    };
    let workers = std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .min(wanted.len().max(1));
    let next = AtomicUsize::new(0);
    let failure: Mutex<Option<ExportError>> = Mutex::new(None);
    // Each frame's number, phase, caption, note and view, for index.json.
    type Entry<'p> = (usize, &'p str, String, Option<String>, Option<SceneView>);
    let captions: Mutex<Vec<Entry>> = Mutex::new(Vec::new());
    const CHUNK: usize = 8;
    std::thread::scope(|s| {
        for _ in 0..workers {
            s.spawn(|| {
                let mut frames = Frames::new(lesson, outcome);
                loop {
                    let start = next.fetch_add(CHUNK, Ordering::Relaxed);
                    if start >= wanted.len() || failure.lock().map_or(true, |f| f.is_some()) {
                        break;
                    }
                    for &i in &wanted[start..(start + CHUNK).min(wanted.len())] {
                        let (bytes, view) = render_frame(&mut frames, i, &style, job.format);
                        let p = tmp.join(frame_file(i, job.format));
                        if let Err(e) = std::fs::write(&p, bytes) {
                            if let Ok(mut f) = failure.lock() {
                                f.get_or_insert(io_err(&p, e));
                            }
                            return;
                        }
                        if let Ok(mut c) = captions.lock() {
                            c.push((
                                i,
                                frames.phase().name(),
                                frames.caption(),
                                frames.note().map(String::from),
                                view,
                            ));
                        }
                        bar.inc(1);
                        if let Some(c) = &job.counter {
                            c.fetch_add(1, Ordering::Relaxed);
                        }
                    }
                }
            });
        }
    });
    bar.finish_and_clear();
    if let Some(e) = failure.into_inner().ok().flatten() {
        return Err(e);
    }
    let mut captions = captions.into_inner().unwrap_or_default();
    captions.sort_by_key(|c| c.0);
    let entries: Vec<serde_json::Value> = captions
        .iter()
        .map(|(i, phase, cap, note, view)| {
            let mut e = json!({
                "frame": i + 1,
                "file": frame_file(*i, job.format),
                "phase": phase,
                "caption": cap,
            });
            // The lecturer's note: the frame's speaker note.
            if let Some(n) = note {
                e["note"] = json!(n);
            }
            // Where the scene is drawn, and what part of the world it shows.
            if let Some(v) = view {
                e["view"] = json!(v);
            }
            e
        })
        .collect();
    let index = json!({
        "generator": MARK,
        "version": env!("CARGO_PKG_VERSION"),
        "lesson": job.source,
        "title": lesson.title,
        "size": [job.size.0, job.size.1],
        "theme": job.theme.name(),
        "preset": job.preset.name(),
        "format": job.format.ext(),
        "contact_sheet": "contact-sheet.png",
        "frames": entries,
    });
    let text = serde_json::to_string_pretty(&index).expect("JSON values serialize") + "\n";
    let p = tmp.join("index.json");
    std::fs::write(&p, text).map_err(|e| io_err(&p, e))?;
    let p = tmp.join("contact-sheet.png");
    std::fs::File::create(&p)
        .and_then(|f| {
            let mut w = std::io::BufWriter::new(f);
            contact_sheet(lesson, outcome, wanted, &style, &mut w)?;
            std::io::Write::flush(&mut w)
        })
        .map_err(|e| io_err(&p, e))?;
    Ok(())
}

/// What a deck export wrote.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DeckSummary {
    /// The lessons' frames, without title slides.
    pub frames: usize,
    /// Pages, slides or animation frames, with title slides.
    pub slides: usize,
    pub bytes: usize,
    pub file: PathBuf,
    /// The `.pdfpc` file written beside a PDF (`--notes pdfpc`).
    pub pdfpc: Option<PathBuf>,
    /// An earlier `.pdfpc` there that was not this export's, kept aside.
    pub kept: Option<PathBuf>,
}

/// Exports `deck` as one file in `job.format` (a deck format), to `job.out`.
pub fn export_deck(deck: &Deck, job: &Job) -> Result<DeckSummary, ExportError> {
    let fmt = job.format;
    if fmt.is_folder() {
        return Err(ExportError(format!(
            "--format {} writes a folder of frames, not a deck",
            fmt.name()
        )));
    }
    if deck.parts.is_empty() {
        return Err(ExportError("a deck needs at least one lesson".into()));
    }
    if deck.parts.len() > 1 && !fmt.takes_several() {
        return Err(ExportError(format!(
            "--format {} takes one lesson; several lessons go into one deck with --format pdf, handout or html",
            fmt.name()
        )));
    }
    let (w, h) = job.size;
    if w < MIN_SIZE.0 || h < MIN_SIZE.1 || w > MAX_SIZE.0 || h > MAX_SIZE.1 {
        return Err(ExportError(format!("size {w}x{h} is outside 320x180 to 7680x4320")));
    }
    for p in &deck.parts {
        let count = Frames::new(p.lesson, p.outcome).len();
        if let Some(&bad) = p.frames.iter().find(|&&i| i >= count) {
            return Err(ExportError(format!(
                "{}: frame {} is beyond the trace, which has {count} frames",
                p.source,
                bad + 1
            )));
        }
    }
    let slides = deck.slides().len();
    if deck.frame_count() > job.max_frames {
        return Err(ExportError(format!(
            "a deck of {} frames is over the limit of {}; choose some with --frames, --steps or --phase, or raise the limit with --max-frames",
            deck.frame_count(),
            job.max_frames
        )));
    }
    if matches!(fmt, Format::Gif | Format::Apng) {
        if !(job.fps > 0.0 && job.fps <= anim::MAX_FPS) {
            return Err(ExportError(format!(
                "--fps {} is outside 0 to {} frames a second",
                job.fps,
                anim::MAX_FPS
            )));
        }
        // Every frame is held as pixels while it is compared with the next:
        // two at a time, but a GIF's frame size is limited to 65535.
        if w > u16::MAX as u32 || h > u16::MAX as u32 {
            return Err(ExportError(format!("an animation of {w}x{h} is too large")));
        }
    }
    file::check_target(&job.out)?;
    let style = job.style();
    let limit = job.max_bytes.unwrap_or_else(|| max_deck_bytes(fmt));
    let too_big = |size: u64, about: &str| {
        // (In bytes where megabytes would print the same two numbers.)
        let (a, b) = match (megabytes(size), megabytes(limit)) {
            (a, b) if a == b => (format!("{size} bytes"), format!("{limit} bytes")),
            ab => ab,
        };
        ExportError(format!(
            "{}: {} of these {} frames {about} {a}, over the {b} one may be; choose fewer with --frames, --steps or --phase{}",
            job.out.display(),
            fmt.noun(),
            deck.frame_count(),
            if deck.parts.len() == 1 { ", or export a folder with --format png" } else { "" }
        ))
    };
    let estimate = estimate(deck, job, &style)?;
    if estimate > limit {
        return Err(too_big(estimate, "would come to about"));
    }
    let bar = if job.progress {
        crate::progress::frames_bar(slides)
    } else {
        indicatif::ProgressBar::hidden()
    };
    let tick = || {
        bar.inc(1);
        if let Some(c) = &job.counter {
            c.fetch_add(1, Ordering::Relaxed);
        }
    };
    #[cfg_attr(not(feature = "pdf"), allow(unused_mut))]
    let mut sidecar: Option<String> = None;
    let bytes = match fmt {
        #[cfg(feature = "pdf")]
        Format::Pdf => pdf::write(deck, job, &style, &tick).map(|(b, s)| {
            sidecar = s;
            b
        }),
        #[cfg(feature = "pdf")]
        Format::Handout => handout::write(deck, job, &style, &tick),
        #[cfg(not(feature = "pdf"))]
        Format::Pdf | Format::Handout => Err(no_pdf()),
        Format::Gif => anim::write_gif(deck, job, &style, &tick),
        Format::Apng => anim::write_apng(deck, job, &style, &tick),
        Format::Html => html::write(deck, job, &style, &tick),
        Format::Pptx => pptx::write(deck, job, &style, &tick),
        Format::Png | Format::Svg => unreachable!("folder formats are refused above"),
    };
    bar.finish_and_clear();
    let bytes = bytes?;
    // The estimate was a sample: the finished deck is held to the limit too,
    // and nothing is written.
    if bytes.len() as u64 > limit {
        return Err(too_big(bytes.len() as u64, "came to"));
    }
    if let Some(free) = job
        .out
        .parent()
        .and_then(|p| free_space(if p.as_os_str().is_empty() { Path::new(".") } else { p }))
    {
        if bytes.len() as u64 > free {
            return Err(ExportError(format!(
                "{}: needs {} MB and the disk has {} MB free",
                job.out.display(),
                bytes.len() >> 20,
                free >> 20
            )));
        }
    }
    file::write(&job.out, &bytes)?;
    let (pdfpc, kept) = match sidecar {
        Some(text) => {
            let (path, kept) = write_pdfpc(&job.out, &text)?;
            (Some(path), kept)
        }
        None => (None, None),
    };
    Ok(DeckSummary {
        frames: deck.frame_count(),
        slides,
        bytes: bytes.len(),
        file: job.out.clone(),
        pdfpc,
        kept,
    })
}

/// Writes a PDF's `.pdfpc` notes beside it (`talk.pdf`, `talk.pdfpc`). Its
/// format has no room for a mark of ours, so a file there that is not
/// already the same is kept aside (`talk.pdfpc.kept-DATE`), never lost: it
/// may be pdfpc's own, with what the lecturer set in it. Returns the path
/// written and the one kept.
fn write_pdfpc(pdf: &Path, text: &str) -> Result<(PathBuf, Option<PathBuf>), ExportError> {
    let path = pdf.with_extension("pdfpc");
    let kept = match std::fs::read(&path) {
        Ok(old) if old == text.as_bytes() => return Ok((path, None)),
        Ok(_) => {
            let dir = path
                .parent()
                .filter(|p| !p.as_os_str().is_empty())
                .unwrap_or(Path::new("."));
            let name = path
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default();
            Some(file::rename_aside(&path, dir, &name, ".kept-").map_err(|e| io_err(&path, e))?)
        }
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => None,
        Err(e) => return Err(io_err(&path, e)),
    };
    file::write(&path, text.as_bytes())?;
    Ok((path, kept))
}

/// The refusal of a PDF deck by a build without the `pdf` feature.
#[cfg(not(feature = "pdf"))]
fn no_pdf() -> ExportError {
    ExportError(
        "this treestep was built without PDF support: build it with the default features (or `--features pdf`)".into(),
    )
}

/// A size in MB, to a tenth where that says more: "271.5 MB", "512 MB".
fn megabytes(bytes: u64) -> String {
    let mb = bytes as f64 / (1u64 << 20) as f64;
    if mb >= 10.0 && (mb - mb.round()).abs() < 0.05 {
        format!("{} MB", mb.round())
    } else {
        format!("{:.1} MB", mb)
    }
}

/// The largest deck of each format: what a PDF viewer, a browser or a
/// course page can open. A larger one is refused before the work starts.
pub fn max_deck_bytes(f: Format) -> u64 {
    match f {
        Format::Pdf | Format::Handout => 512 << 20,
        _ => 256 << 20,
    }
}

fn write_deck(deck: &Deck, job: &Job, style: &Style) -> Result<Vec<u8>, ExportError> {
    let tick = || {};
    match job.format {
        #[cfg(feature = "pdf")]
        Format::Pdf => pdf::write(deck, job, style, &tick).map(|(b, _)| b),
        #[cfg(feature = "pdf")]
        Format::Handout => handout::write(deck, job, style, &tick),
        #[cfg(not(feature = "pdf"))]
        Format::Pdf | Format::Handout => Err(no_pdf()),
        Format::Gif => anim::write_gif(deck, job, style, &tick),
        Format::Apng => anim::write_apng(deck, job, style, &tick),
        Format::Html => html::write(deck, job, style, &tick),
        Format::Pptx => pptx::write(deck, job, style, &tick),
        Format::Png | Format::Svg => Ok(Vec::new()),
    }
}

/// About how many bytes `deck` comes to, from a few of its frames written
/// in earnest: one, then six spread over the deck (an animation's, six in a
/// row from its middle, since each stores what changed since the one
/// before).
pub fn estimate(deck: &Deck, job: &Job, style: &Style) -> Result<u64, ExportError> {
    let n = deck.frame_count();
    const K: usize = 6;
    if n <= K {
        return Ok(0);
    }
    let sub = |keep: &[usize]| -> Result<u64, ExportError> {
        let mut at = 0;
        let parts = deck
            .parts
            .iter()
            .map(|p| {
                let frames = (0..p.frames.len())
                    .filter(|i| keep.contains(&(at + i)))
                    .map(|i| p.frames[i])
                    .collect();
                at += p.frames.len();
                Part {
                    lesson: p.lesson,
                    outcome: p.outcome,
                    source: p.source.clone(),
                    frames,
                }
            })
            .filter(|p| !p.frames.is_empty())
            .collect();
        let d = Deck {
            parts,
            captions_beneath: deck.captions_beneath,
            cover: deck.cover.clone(),
            numbered: deck.numbered,
        };
        Ok(write_deck(&d, job, style)?.len() as u64)
    };
    // One frame alone gives what every file carries once (its fonts, its
    // first full picture); six give what each further frame adds.
    let keep: Vec<usize> = if matches!(job.format, Format::Gif | Format::Apng) {
        ((n - K) / 2..(n - K) / 2 + K).collect()
    } else {
        (0..K).map(|j| j * (n - 1) / (K - 1)).collect()
    };
    let one = sub(&keep[..1])?;
    let per = sub(&keep)?.saturating_sub(one) / (K as u64 - 1);
    Ok(one + per * (n as u64 - 1))
}

/// Every frame as a numbered thumbnail on one page, written to `out` as a
/// PNG one row of thumbnails at a time: a sheet of 8,000 frames is a tall
/// picture, but no more than a row of it is ever held in memory.
/// The thumbnails are the export's own slides, shrunk: drawn in its preset,
/// panels and theme (`slide`), at its frames' shape.
pub fn contact_sheet(
    lesson: &Lesson,
    outcome: &Outcome,
    wanted: &[usize],
    slide: &Style,
    out: &mut dyn std::io::Write,
) -> std::io::Result<()> {
    // Thumbnails shrink for long lessons, so that the sheet stays one page.
    let th: u32 = if wanted.len() <= 100 { 180 } else { 108 };
    let aspect = slide.width as f64 / slide.height.max(1) as f64;
    let tw = ((th as f64 * aspect).round() as u32).clamp(th / 2, th * 3);
    let cols = (wanted.len() as f64 * 0.75).sqrt().ceil().clamp(1.0, 32.0) as u32;
    let rows = (wanted.len() as u32).div_ceil(cols).max(1);
    let (gap, label, head) = (12u32, 20u32, 44u32);
    let band = th + label + gap;
    let w = cols * (tw + gap) + gap;
    let h = head + rows * band + gap;
    let style = Style {
        width: tw,
        height: th,
        ..slide.clone()
    };
    let colors = style.theme.clone();
    let mut enc = png::Encoder::new(out, w, h);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    enc.set_compression(png::Compression::Fast);
    let mut writer = enc.write_header().map_err(std::io::Error::other)?;
    let mut png = writer.stream_writer()?;
    let mut rgb = Vec::new();
    let mut put = |pm: &tiny_skia::Pixmap, png: &mut png::StreamWriter<'_, _>| {
        rgb.clear();
        rgb.extend(pm.data().chunks_exact(4).flat_map(|px| [px[0], px[1], px[2]]));
        png.write_all(&rgb)
    };
    use std::io::Write as _;
    let mut top = crate::render::DisplayList::new(w, head, colors.background);
    top.push(Item::Text(Text {
        pos: Pt::new(gap as f32, 14.0),
        text: format!("{} — {} frames", lesson.title, wanted.len()),
        size: 20.0,
        anchor: Anchor::TopLeft,
        font: Font::Sans,
        color: colors.text,
    }));
    put(&skia::render(&top), &mut png)?;
    let mut frames = Frames::new(lesson, outcome);
    for row in wanted.chunks(cols as usize) {
        let mut pm = skia::render(&crate::render::DisplayList::new(w, band, colors.background));
        for (c, &i) in row.iter().enumerate() {
            let x = (gap + c as u32 * (tw + gap)) as i32;
            frames.seek(i);
            let thumb = skia::render(&frames.draw(&style));
            let paint = tiny_skia::PixmapPaint::default();
            pm.draw_pixmap(x, 0, thumb.as_ref(), &paint, tiny_skia::Transform::identity(), None);
            let mut lab = crate::render::DisplayList::new(tw, label, colors.background);
            lab.push(Item::Rect {
                rect: Rect::new(0.0, 0.0, tw as f32, label as f32),
                fill: Some(colors.background),
                stroke: None,
            });
            lab.push(Item::Text(Text {
                pos: Pt::new(0.0, 3.0),
                text: format!("{}", i + 1),
                size: 13.0,
                anchor: Anchor::TopLeft,
                font: Font::Mono,
                color: colors.muted,
            }));
            let l = skia::render(&lab);
            pm.draw_pixmap(x, th as i32, l.as_ref(), &paint, tiny_skia::Transform::identity(), None);
        }
        put(&pm, &mut png)?;
    }
    // Rows short of a full sheet (none here) and the bottom margin.
    put(
        &skia::render(&crate::render::DisplayList::new(w, gap, colors.background)),
        &mut png,
    )?;
    png.finish().map_err(std::io::Error::other)?;
    writer.finish().map_err(std::io::Error::other)
}
