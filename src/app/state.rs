//! The sandbox's state as plain data: the lesson being explored, its traced
//! run, playback, the undo history, predict mode and the autosave. The UI
//! reads and changes it only through these methods, so it is tested without
//! a window.

use super::edit::{self, Handle, Tool};
use super::player::Player;
use crate::geom::DVec2;
use crate::lesson::{self, Lesson};
use crate::render::{Frames, Phase};
use crate::run::{self, Outcome};
use std::path::{Path, PathBuf};

/// What an autosave holds.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
struct Saved {
    source: String,
    lesson: String,
    frame: usize,
}

/// Predict mode's running score.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Score {
    pub right: u32,
    pub tried: u32,
}

/// The feedback on the last prediction.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Verdict {
    Right(String),
    Wrong(String),
}

pub struct Session {
    /// Where the lesson came from: a shipped lesson's name or a file path.
    pub source: String,
    pub lesson: Lesson,
    pub outcome: Outcome,
    pub player: Player,
    pub tool: Tool,
    /// The last problem (a bad file, an edit the rules refuse), shown until
    /// the next success.
    pub error: Option<String>,
    pub predict: bool,
    pub score: Score,
    pub verdict: Option<Verdict>,
    undo: Vec<Lesson>,
    redo: Vec<Lesson>,
    /// The lesson when a drag began, for one undo step per drag.
    drag_start: Option<Lesson>,
    autosave: Option<PathBuf>,
}

/// The build and query lengths of a run, as frames count them.
fn lengths(l: &Lesson, o: &Outcome) -> (usize, usize) {
    Frames::new(l, o).phase_lengths()
}

impl Session {
    /// A session on a shipped lesson.
    pub fn builtin(name: &str) -> Result<Session, String> {
        let (l, o) = crate::lessons::open(Some(name))?;
        Ok(Session::with(name.to_string(), l, o))
    }

    /// A session on a lesson already run.
    pub fn from_run(source: String, lesson: Lesson, outcome: Outcome) -> Session {
        Session::with(source, lesson, outcome)
    }

    fn with(source: String, lesson: Lesson, outcome: Outcome) -> Session {
        let frames = Frames::new(&lesson, &outcome).len();
        Session {
            source,
            lesson,
            outcome,
            player: Player::new(frames),
            tool: Tool::Move,
            error: None,
            predict: false,
            score: Score::default(),
            verdict: None,
            undo: Vec::new(),
            redo: Vec::new(),
            drag_start: None,
            autosave: None,
        }
    }

    pub fn frames(&self) -> Frames<'_> {
        let mut f = Frames::new(&self.lesson, &self.outcome);
        f.seek(self.player.frame());
        f
    }

    /// Switches to another lesson (kept in the undo history).
    fn switch(&mut self, source: String, l: Lesson) -> Result<(), String> {
        let o = run::run(&l).map_err(|e| format!("{source}: field `{}`: {}", e.field, e.message))?;
        self.undo.push(std::mem::replace(&mut self.lesson, l));
        self.redo.clear();
        self.source = source;
        self.outcome = o;
        self.player = Player::new(Frames::new(&self.lesson, &self.outcome).len());
        self.score = Score::default();
        self.verdict = None;
        self.error = None;
        self.save();
        Ok(())
    }

    /// Opens a shipped lesson.
    pub fn open_builtin(&mut self, name: &str) {
        let r = crate::lessons::builtin(name)
            .ok_or_else(|| format!("no shipped lesson is called {name}"))
            .and_then(|json| lesson::parse(json, &format!("builtin:{name}")).map_err(|e| e.to_string()))
            .and_then(|l| self.switch(name.to_string(), l));
        if let Err(e) = r {
            self.error = Some(e);
        }
    }

    /// Opens a lesson file. A bad file leaves everything as it was and sets
    /// the same error the command line prints.
    pub fn open_file(&mut self, path: &Path) {
        let r = lesson::load(path)
            .map_err(|e| e.to_string())
            .and_then(|l| self.switch(path.display().to_string(), l));
        if let Err(e) = r {
            self.error = Some(e);
        }
    }

    /// Writes the lesson as JSON, atomically.
    pub fn save_file(&mut self, path: &Path) -> Result<(), String> {
        let r = write_atomic(path, edit::to_json(&self.lesson).as_bytes())
            .map_err(|e| format!("{}: cannot save: {e}", path.display()));
        match &r {
            Ok(()) => {
                self.source = path.display().to_string();
                self.error = None;
            }
            Err(e) => self.error = Some(e.clone()),
        }
        r
    }

    /// Applies an edit to a copy of the lesson; keeps it only if the lesson
    /// rules accept it and it runs. Returns whether it was kept.
    fn try_edit(&mut self, f: impl FnOnce(&mut Lesson) -> bool) -> bool {
        let mut l = self.lesson.clone();
        if !f(&mut l) {
            return false;
        }
        let l = match edit::checked(&l) {
            Ok(l) => l,
            Err(e) => {
                self.error = Some(e);
                return false;
            }
        };
        let o = match run::run(&l) {
            Ok(o) => o,
            Err(e) => {
                self.error = Some(format!("field `{}`: {}", e.field, e.message));
                return false;
            }
        };
        let old = lengths(&self.lesson, &self.outcome);
        self.lesson = l;
        self.outcome = o;
        let new = lengths(&self.lesson, &self.outcome);
        self.player.retarget(old, new);
        self.error = None;
        self.verdict = None;
        true
    }

    /// One undoable edit.
    pub fn edit(&mut self, f: impl FnOnce(&mut Lesson) -> bool) -> bool {
        let before = self.lesson.clone();
        let kept = self.try_edit(f);
        if kept {
            self.undo.push(before);
            self.redo.clear();
            self.save();
        }
        kept
    }

    pub fn begin_drag(&mut self) {
        self.drag_start = Some(self.lesson.clone());
    }

    /// Moves a handle during a drag: the scene re-runs at once.
    pub fn drag(&mut self, h: Handle, to: DVec2) {
        self.try_edit(|l| {
            edit::drag(l, h, to);
            true
        });
    }

    /// Ends a drag: one undo step, if anything moved.
    pub fn end_drag(&mut self) {
        if let Some(start) = self.drag_start.take() {
            if start != self.lesson {
                self.undo.push(start);
                self.redo.clear();
                self.save();
            }
        }
    }

    pub fn can_undo(&self) -> bool {
        !self.undo.is_empty()
    }

    pub fn can_redo(&self) -> bool {
        !self.redo.is_empty()
    }

    /// Puts `l` in place and returns the lesson it replaces.
    fn restore(&mut self, l: Lesson) -> Result<Lesson, String> {
        let o = run::run(&l).map_err(|e| e.message)?;
        let old = lengths(&self.lesson, &self.outcome);
        let prev = std::mem::replace(&mut self.lesson, l);
        self.outcome = o;
        let new = lengths(&self.lesson, &self.outcome);
        let same_lesson = std::mem::discriminant(&prev.scene) == std::mem::discriminant(&self.lesson.scene)
            && prev.title == self.lesson.title;
        if same_lesson {
            self.player.retarget(old, new);
        } else {
            self.player = Player::new(Frames::new(&self.lesson, &self.outcome).len());
        }
        self.verdict = None;
        Ok(prev)
    }

    pub fn undo(&mut self) {
        if let Some(l) = self.undo.pop() {
            if let Ok(prev) = self.restore(l) {
                self.redo.push(prev);
                self.save();
            }
        }
    }

    pub fn redo(&mut self) {
        if let Some(l) = self.redo.pop() {
            if let Ok(prev) = self.restore(l) {
                self.undo.push(prev);
                self.save();
            }
        }
    }

    /// The step a student predicts in predict mode: the next pop (or
    /// dequeue, or visit) from here, as (frame, item).
    pub fn next_event(&self) -> Option<(usize, u32)> {
        self.frames().next_event()
    }

    /// A click in predict mode on the item with replay code `code`.
    pub fn predict_click(&mut self, code: u32) {
        let Some((frame, want)) = self.next_event() else {
            self.verdict = Some(Verdict::Wrong(
                "Nothing is left to predict: the traversal is done.".into(),
            ));
            return;
        };
        self.score.tried += 1;
        self.player.seek(frame);
        let caption = self.frames().caption();
        if code == want {
            self.score.right += 1;
            self.verdict = Some(Verdict::Right(caption));
        } else {
            self.verdict = Some(Verdict::Wrong(caption));
        }
    }

    /// Whether the shown frame is in the query (after the build).
    pub fn in_query(&self) -> bool {
        self.frames().phase() == Phase::Query
    }

    /// Keeps the session in this file after every change.
    pub fn autosave_to(&mut self, path: PathBuf) {
        self.autosave = Some(path);
    }

    fn save(&self) {
        if let Some(p) = &self.autosave {
            let s = Saved {
                source: self.source.clone(),
                lesson: edit::to_json(&self.lesson),
                frame: self.player.frame(),
            };
            if let Ok(text) = serde_json::to_string(&s) {
                if let Some(dir) = p.parent() {
                    let _ = std::fs::create_dir_all(dir);
                }
                let _ = write_atomic(p, text.as_bytes());
            }
        }
    }

    /// Saves the frame too (called now and then, and on exit).
    pub fn save_now(&self) {
        self.save();
    }

    /// The session from an autosave, if there is a good one.
    pub fn restore_from(path: &Path) -> Option<Session> {
        let text = std::fs::read_to_string(path).ok()?;
        let s: Saved = serde_json::from_str(&text).ok()?;
        let l = lesson::parse(&s.lesson, &s.source).ok()?;
        let o = run::run(&l).ok()?;
        let mut sess = Session::with(s.source, l, o);
        sess.player.seek(s.frame);
        sess.autosave = Some(path.to_path_buf());
        Some(sess)
    }
}

/// Writes a file by writing a temporary file beside it and renaming it over.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = path.with_file_name(format!(".{name}.tmp-{}", std::process::id()));
    std::fs::write(&tmp, bytes)?;
    std::fs::rename(&tmp, path).inspect_err(|_| {
        let _ = std::fs::remove_file(&tmp);
    })
}

/// Where the autosave lives: `$XDG_DATA_HOME/treestep` or
/// `~/.local/share/treestep`.
pub fn autosave_path() -> Option<PathBuf> {
    let base = std::env::var_os("XDG_DATA_HOME")
        .map(PathBuf::from)
        .filter(|p| p.is_absolute())
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".local/share")))?;
    Some(base.join("treestep").join("autosave.json"))
}
