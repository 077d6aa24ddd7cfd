//! The desktop: files are paths, dialogs come from the desktop (rfd, through
//! the XDG portal on Linux), the autosave is a file, and there is no address.

use super::Opened;
use crate::app::state::{self, FileStore, Store};
use eframe::egui;
use std::path::Path;
use std::time::{Duration, Instant};

/// The platform is the desktop.
pub const WEB: bool = false;

/// The desktop's side of the app.
#[derive(Default)]
pub struct Host;

impl Host {
    pub fn new(_ctx: Option<&egui::Context>) -> Host {
        Host
    }

    /// Asks the desktop for a lesson file. `Err` says why no dialog could be
    /// shown, when one answered too quickly to have been seen.
    pub fn pick_lesson(&mut self) -> Result<Option<Opened>, String> {
        let asked = Instant::now();
        match rfd::FileDialog::new().add_filter("lesson", &["json"]).pick_file() {
            Some(p) => Ok(Some(Opened::Path(p))),
            None => no_dialog(asked.elapsed(), "Open").map_or(Ok(None), Err),
        }
    }

    /// A file the browser finished reading since the last frame: none here,
    /// where files open at once.
    pub fn poll(&mut self) -> Option<Opened> {
        None
    }

    /// A file dropped on the window, by its path.
    pub fn dropped(&mut self, f: &egui::DroppedFileHandle) -> Option<Opened> {
        let p = f.path();
        (!p.as_os_str().is_empty()).then(|| Opened::Path(p.to_path_buf()))
    }

    /// Asks where to save `bytes` and writes them there atomically. Returns
    /// the path written, `Ok(None)` if the student cancelled, and `Err`
    /// with what to say otherwise.
    pub fn save_as(&mut self, suggested: &str, bytes: &[u8]) -> Result<Option<String>, String> {
        let asked = Instant::now();
        match rfd::FileDialog::new()
            .add_filter("lesson", &["json"])
            .set_file_name(suggested)
            .save_file()
        {
            Some(p) => state::write_atomic(&p, bytes)
                .map(|_| Some(p.display().to_string()))
                .map_err(|e| format!("{}: cannot save: {e}", p.display())),
            None => no_dialog(asked.elapsed(), "Save").map_or(Ok(None), Err),
        }
    }

    /// Writes an exported frame into the export folder.
    pub fn deliver(&mut self, dir: &Path, name: &str, bytes: &[u8]) -> Result<String, String> {
        let path = dir.join(name);
        std::fs::create_dir_all(dir)
            .and_then(|_| state::write_atomic(&path, bytes))
            .map(|_| format!("wrote {}", path.display()))
            .map_err(|e| format!("{}: cannot write: {e}", path.display()))
    }

    /// The address's fragment: the desktop has none.
    pub fn address(&mut self) -> Option<String> {
        None
    }

    /// Follows the student's place in the address: nothing to follow here.
    pub fn set_address(&mut self, _fragment: &str, _now: f64) -> Option<f64> {
        None
    }

    /// The page a shared link opens, without its fragment.
    pub fn page(&self) -> Option<String> {
        None
    }

    /// Tells scripts and tests what is shown: nothing reads it here.
    pub fn show_state(&mut self, _state: &[(&str, String)]) {}

    /// Milliseconds since the program started, for the frame log.
    pub fn now_ms() -> f64 {
        thread_local!(static START: Instant = Instant::now());
        START.with(|s| s.elapsed().as_secs_f64() * 1e3)
    }

    /// `TREESTEP_FRAME_LOG=1`: log each repaint's work to stderr.
    pub fn frame_log() -> bool {
        std::env::var_os("TREESTEP_FRAME_LOG").is_some()
    }

    /// The autosave: a file in the user's data folder.
    pub fn autosave() -> Option<Box<dyn Store>> {
        autosave_path().map(|p| Box::new(FileStore(p)) as Box<dyn Store>)
    }
}

/// Where the autosave lives: `$XDG_DATA_HOME/treestep` or
/// `~/.local/share/treestep`.
pub fn autosave_path() -> Option<std::path::PathBuf> {
    use std::path::PathBuf;
    let base = std::env::var_os("XDG_DATA_HOME")
        .map(PathBuf::from)
        .filter(|p| p.is_absolute())
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".local/share")))?;
    Some(base.join("treestep").join("autosave.json"))
}

/// What to say when a file dialog gave no file after `waited`: a person
/// takes longer than a quarter of a second to cancel one, so a quicker
/// answer means no dialog could be shown (under Xvfb, or with no desktop
/// portal), and the path field is the way instead.
pub fn no_dialog(waited: Duration, button: &str) -> Option<String> {
    (waited < Duration::from_millis(250)).then(|| {
        format!("No file dialog can be shown here: type the lesson's path in the File field and press {button}.")
    })
}

/// Opens the window. Fails with a message (not a panic) when there is no
/// display.
/// With `lesson`, the window opens on it (a file or a shipped lesson's
/// name); without, on the last session or the default lesson.
pub fn run(lesson: Option<&str>, budget: crate::run::Budget) -> Result<(), String> {
    use crate::app::{keep_freed_memory, state::Session, TreestepApp};
    keep_freed_memory();
    let opened = match lesson {
        Some(name) => {
            let (l, o) = crate::lessons::open(Some(name), budget)?;
            Some((name.to_string(), l, o))
        }
        None => None,
    };
    let no_display = std::env::var_os("DISPLAY").is_none() && std::env::var_os("WAYLAND_DISPLAY").is_none();
    if no_display && cfg!(target_os = "linux") {
        return Err(no_display_message());
    }
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("treestep")
            .with_inner_size([1400.0, 860.0])
            .with_min_inner_size([800.0, 500.0]),
        persist_window: true,
        ..Default::default()
    };
    let autosave = autosave_path();
    eframe::run_native(
        "treestep",
        options,
        Box::new(move |cc| {
            let mut app = TreestepApp::with_budget(autosave.clone(), budget);
            app.settings_from(cc.storage);
            if let Some((name, l, o)) = opened {
                app.session = Session::from_run(name, l, o);
                if let Some(p) = autosave {
                    app.session.autosave_to(p);
                }
            }
            app.session.set_budget(budget);
            Ok(Box::new(app))
        }),
    )
    .map_err(|e| format!("{e}\n{}", no_display_message()))
}

fn no_display_message() -> String {
    "treestep: no display to open the sandbox window on. To make slides without a window, run \
     `treestep export LESSON --out DIR` (see `treestep export --help`)."
        .to_string()
}
