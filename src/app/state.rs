//! The sandbox's state as plain data: the lesson being explored, its traced
//! run, playback, the undo history, predict mode and the autosave. The UI
//! reads and changes it only through these methods, so it is tested without
//! a window.

use super::edit::{self, Handle, HandleKey, Tool};
use super::player::Player;
use crate::geom::DVec2;
use crate::lesson::{self, Lesson};
use crate::render::{Frames, Phase};
use crate::run::{self, Budget, Outcome};
use std::path::{Path, PathBuf};

/// What an autosave holds.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
struct Saved {
    source: String,
    lesson: String,
    frame: usize,
    /// The lesson as it was opened, when the scene is an edit of it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    opened: Option<String>,
    /// Edited scenes of other lessons, kept by a switch: (source, lesson).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    kept: Vec<(String, String)>,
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
    /// What to say, and the item the student picked, which the frames mark
    /// beside the answer (the current step's item).
    Wrong(String, u32),
    /// Nothing is left to predict.
    Done,
}

/// What the UI asks of the session. Every change to the session goes
/// through one of these, so the session is tested without a window.
#[derive(Clone, Debug, PartialEq)]
pub enum Command {
    // Playback.
    TogglePlay,
    Forward,
    Back,
    First,
    Last,
    Seek(usize),
    Faster,
    Slower,
    /// To the next or the previous pop, dequeue or visit.
    NextEvent,
    PrevEvent,
    /// The wall clock, in seconds (egui's `i.time`): playback moves on by
    /// the time since the last tick.
    Tick(f64),
    // Lessons.
    OpenBuiltin(String),
    OpenFile(PathBuf),
    /// A lesson file's bytes, read by the browser (its picker, a drop or a
    /// link), and the name to call it by.
    OpenBytes(String, Vec<u8>),
    // Edits, each one undo step.
    Undo,
    Redo,
    /// Replace the lesson by an edited copy (the options panel).
    SetLesson(Box<Lesson>),
    AddSegment(DVec2, DVec2),
    /// Place a point or a shape of about this size.
    AddAt(DVec2, f64),
    TogglePixel(DVec2),
    Delete(Handle),
    /// Grab a handle; the drag is one undo step, however far it moves.
    BeginDrag(Handle),
    DragTo(DVec2),
    EndDrag,
    // Modes.
    SetTool(Tool),
    SetPredict(bool),
    /// In predict mode: the student says the item with this replay code is next.
    PredictClick(u32),
    /// Show a problem found outside the session (an export that failed).
    ShowError(String),
}

/// A drag in progress: the handle by its element's name, and the lesson
/// when it began, for one undo step per drag.
#[derive(Clone, Debug)]
struct Drag {
    key: HandleKey,
    start: Lesson,
}

/// A student's session: the lesson being explored, its traced run with a
/// frame cursor that lives as long as the run, playback, the undo history,
/// predict mode and the autosave.
pub struct Session {
    /// Where the lesson came from: a shipped lesson's name or a file path.
    source: String,
    lesson: Lesson,
    outcome: Outcome,
    /// The cursor over the run's frames, kept at the player's frame.
    frames: Frames,
    player: Player,
    tool: Tool,
    /// The last problem (a bad file, an edit the rules refuse), shown until
    /// the next success.
    error: Option<String>,
    predict: bool,
    score: Score,
    verdict: Option<Verdict>,
    /// Earlier lessons, each with where it came from.
    undo: Vec<(String, Lesson)>,
    redo: Vec<(String, Lesson)>,
    drag: Option<Drag>,
    autosave: Option<Box<dyn Store>>,
    /// Counts the runs the session has had: it changes whenever the lesson
    /// does.
    revision: u64,
    /// What an open or an edit may cost; one over it is refused, and the
    /// scene stays as it was.
    budget: Budget,
    /// Whether this session came back from its autosave.
    restored: bool,
    /// Why the last autosave failed, until one succeeds.
    save_failed: std::cell::RefCell<Option<String>>,
    /// What just happened that the student may not have seen (a delete, a
    /// switch that set edits aside), with Undo at hand; and its number, so
    /// that the window shows each notice once, for a while.
    notice: Option<(u64, String)>,
    /// Each lesson as it was opened, by source, to tell an edited scene.
    opened: Vec<(String, Lesson)>,
    /// Edited scenes of lessons switched away from, by source: opening
    /// that lesson again brings its edits back.
    kept_edits: Vec<(String, Lesson)>,
}

impl Session {
    /// A session on a shipped lesson.
    pub fn builtin(name: &str) -> Result<Session, String> {
        let (l, o) = crate::lessons::open(Some(name), Budget::default())?;
        Ok(Session::with(name.to_string(), l, o))
    }

    /// A session on a lesson already run.
    pub fn from_run(source: String, lesson: Lesson, outcome: Outcome) -> Session {
        Session::with(source, lesson, outcome)
    }

    fn with(source: String, lesson: Lesson, outcome: Outcome) -> Session {
        let frames = Frames::new(&lesson, &outcome);
        let opened = vec![(source.clone(), lesson.clone())];
        Session {
            source,
            player: Player::new(frames.len()),
            frames,
            lesson,
            outcome,
            tool: Tool::Move,
            error: None,
            predict: false,
            score: Score::default(),
            verdict: None,
            undo: Vec::new(),
            redo: Vec::new(),
            drag: None,
            autosave: None,
            revision: 0,
            budget: Budget::default(),
            restored: false,
            save_failed: Default::default(),
            notice: None,
            opened,
            kept_edits: Vec::new(),
        }
    }

    /// Sets what an open or an edit may cost (`--max-steps`).
    pub fn set_budget(&mut self, budget: Budget) {
        self.budget = budget;
    }

    pub fn source(&self) -> &str {
        &self.source
    }

    pub fn lesson(&self) -> &Lesson {
        &self.lesson
    }

    pub fn outcome(&self) -> &Outcome {
        &self.outcome
    }

    pub fn player(&self) -> &Player {
        &self.player
    }

    pub fn tool(&self) -> Tool {
        self.tool
    }

    pub fn error(&self) -> Option<&str> {
        self.error.as_deref()
    }

    pub fn predict(&self) -> bool {
        self.predict
    }

    pub fn score(&self) -> Score {
        self.score
    }

    pub fn verdict(&self) -> Option<&Verdict> {
        self.verdict.as_ref()
    }

    /// The frames, at the frame shown now.
    pub fn frames(&self) -> &Frames {
        &self.frames
    }

    /// Whether a handle is being dragged.
    pub fn dragging(&self) -> bool {
        self.drag.is_some()
    }

    /// The handle being dragged, where it is now.
    pub fn dragged(&self) -> Option<Handle> {
        self.drag.as_ref().and_then(|d| edit::resolve(&self.lesson, &d.key))
    }

    /// Carries out one command.
    pub fn apply(&mut self, c: Command) {
        match c {
            Command::TogglePlay => self.player.toggle(),
            Command::Forward => self.player.forward(),
            Command::Back => self.player.back(),
            Command::First => self.player.first(),
            Command::Last => self.player.last(),
            Command::Seek(f) => self.player.seek(f),
            Command::Faster => self.player.faster(),
            Command::Slower => self.player.slower(),
            Command::NextEvent => {
                if let Some((f, _)) = self.frames.next_event() {
                    self.player.pause();
                    self.player.seek(f);
                }
            }
            Command::PrevEvent => {
                if let Some((f, _)) = self.frames.prev_event() {
                    self.player.pause();
                    self.player.seek(f);
                }
            }
            Command::Tick(now) => {
                self.player.tick_at(now);
            }
            Command::OpenBuiltin(name) => self.open_builtin(&name),
            Command::OpenFile(p) => self.open_file(&p),
            Command::OpenBytes(name, bytes) => {
                let r = lesson::parse_bytes(bytes, &name)
                    .map_err(|e| e.to_string())
                    .and_then(|l| self.switch(name, l));
                if let Err(e) = r {
                    self.error = Some(e);
                }
            }
            Command::Undo => self.undo(),
            Command::Redo => self.redo(),
            Command::SetLesson(l) => {
                self.edit(|x| {
                    *x = *l;
                    true
                });
            }
            Command::AddSegment(a, b) => {
                self.edit(|l| edit::add_segment(l, a, b));
            }
            Command::AddAt(at, size) => {
                self.edit(|l| edit::add_at(l, at, size));
            }
            Command::TogglePixel(at) => {
                self.edit(|l| edit::toggle_pixel(l, at));
            }
            Command::Delete(h) => {
                let what = edit::key_of(&self.lesson, h).map(|k| k.describe());
                if self.edit(|l| edit::delete(l, h)) {
                    let what = what.unwrap_or_else(|| "the element".into());
                    self.say(format!("Deleted {what}. Undo brings it back."));
                }
            }
            Command::BeginDrag(h) => self.begin_drag(h),
            Command::DragTo(to) => self.drag_to(to),
            Command::EndDrag => self.end_drag(),
            Command::SetTool(t) => self.tool = t,
            Command::SetPredict(on) => {
                self.predict = on;
                self.verdict = None;
                if on {
                    self.pose();
                }
            }
            Command::PredictClick(code) => self.predict_click(code),
            Command::ShowError(e) => self.error = Some(e),
        }
        self.frames.seek(self.player.frame());
    }

    /// A new run in place of the old: a fresh cursor at the player's frame.
    fn set_run(&mut self, l: Lesson, o: Outcome) -> Lesson {
        self.revision += 1;
        let prev = std::mem::replace(&mut self.lesson, l);
        let old = std::mem::replace(&mut self.frames, Frames::new(&self.lesson, &o));
        self.frames.adopt(old);
        self.outcome = o;
        prev
    }

    /// Switches to another lesson (kept in the undo history). Edits to the
    /// lesson left are kept, and said so; a lesson opened again comes back
    /// with its kept edits, one Undo from the lesson as opened.
    fn switch(&mut self, source: String, l: Lesson) -> Result<(), String> {
        let o = run::try_run(&l, self.budget).map_err(|e| format!("{source}: {e}"))?;
        self.end_drag();
        let left = self.source.clone();
        let edited = self.opened_as(&left).is_some_and(|was| *was != self.lesson);
        if edited {
            self.kept_edits.retain(|(s, _)| *s != left);
            self.kept_edits.push((left.clone(), self.lesson.clone()));
        }
        self.remember_opened(&source, &l);
        let prev = self.set_run(l, o);
        let was = std::mem::replace(&mut self.source, source.clone());
        self.undo.push((was, prev));
        self.redo.clear();
        self.player = Player::new(self.frames.len());
        self.score = Score::default();
        self.verdict = None;
        self.error = None;
        if edited {
            self.say(format!(
                "Your edits to {left} are kept: Undo, or open {left} again, to get them back."
            ));
        }
        if let Some(k) = self.kept_edits.iter().position(|(s, _)| *s == source) {
            let (_, mine) = self.kept_edits.remove(k);
            if self.try_edit_checked(|l| std::mem::replace(l, mine) != *l, Ok) {
                let opened = self.opened_as(&source).cloned().unwrap_or_else(|| self.lesson.clone());
                self.undo.push((source.clone(), opened));
                self.say(format!("Your edited {source} is back; Undo shows it as it was opened."));
            }
        }
        self.save();
        Ok(())
    }

    /// The lesson `source` was as it was last opened.
    fn opened_as(&self, source: &str) -> Option<&Lesson> {
        self.opened.iter().find(|(s, _)| s == source).map(|(_, l)| l)
    }

    fn remember_opened(&mut self, source: &str, l: &Lesson) {
        self.opened.retain(|(s, _)| s != source);
        self.opened.push((source.to_string(), l.clone()));
    }

    /// Shows `text` as the newest notice.
    fn say(&mut self, text: String) {
        let id = self.notice.as_ref().map_or(1, |(n, _)| n + 1);
        self.notice = Some((id, text));
    }

    /// The newest notice and its number: what just happened, with Undo at
    /// hand (a delete, edits set aside by a switch).
    pub fn notice(&self) -> Option<(u64, &str)> {
        self.notice.as_ref().map(|(n, t)| (*n, t.as_str()))
    }

    fn open_builtin(&mut self, name: &str) {
        let r = crate::lessons::builtin(name)
            .ok_or_else(|| format!("no shipped lesson is called {name}"))
            .and_then(|json| lesson::parse(json, &format!("builtin:{name}")).map_err(|e| e.to_string()))
            .and_then(|l| self.switch(name.to_string(), l));
        if let Err(e) = r {
            self.error = Some(e);
        }
    }

    /// A bad file leaves everything as it was and sets the same error the
    /// command line prints.
    fn open_file(&mut self, path: &Path) {
        let r = lesson::load(path)
            .map_err(|e| e.to_string())
            .and_then(|l| self.switch(path.display().to_string(), l));
        if let Err(e) = r {
            self.error = Some(e);
        }
    }

    /// Changes whenever the lesson does (an edit, an undo, an open).
    pub fn revision(&self) -> u64 {
        self.revision
    }

    /// The lesson was saved to this path (by a dialog): it is its source now.
    pub fn saved_as(&mut self, path: &str) {
        self.source = path.to_string();
        self.remember_opened(path, &self.lesson.clone());
        self.error = None;
    }

    /// Writes the lesson as JSON, atomically.
    pub fn save_file(&mut self, path: &Path) -> Result<(), String> {
        let r = write_atomic(path, edit::to_json(&self.lesson).as_bytes())
            .map_err(|e| format!("{}: cannot save: {e}", path.display()));
        match &r {
            Ok(()) => {
                self.source = path.display().to_string();
                self.remember_opened(&self.source.clone(), &self.lesson.clone());
                self.error = None;
            }
            Err(e) => self.error = Some(e.clone()),
        }
        r
    }

    /// Applies an edit to a copy of the lesson; keeps it only if the lesson
    /// rules accept it and it runs. Returns whether it was kept.
    fn try_edit(&mut self, f: impl FnOnce(&mut Lesson) -> bool) -> bool {
        self.try_edit_checked(f, |l| edit::checked(&l))
    }

    /// As [`Session::try_edit`], validated by `check`.
    fn try_edit_checked(
        &mut self,
        f: impl FnOnce(&mut Lesson) -> bool,
        check: impl FnOnce(Lesson) -> Result<Lesson, String>,
    ) -> bool {
        let mut l = self.lesson.clone();
        if !f(&mut l) {
            return false;
        }
        let l = match check(l) {
            Ok(l) => l,
            Err(e) => {
                self.error = Some(e);
                return false;
            }
        };
        let o = match run::try_rerun(&l, &self.outcome, self.budget) {
            Ok(o) => o,
            Err(e) => {
                self.error = Some(e.to_string());
                return false;
            }
        };
        let old = self.frames.phase_lengths();
        self.set_run(l, o);
        let new = self.frames.phase_lengths();
        self.player.retarget(old, new);
        self.error = None;
        self.verdict = None;
        true
    }

    /// One undoable edit. A drag in progress ends first, as its own step.
    fn edit(&mut self, f: impl FnOnce(&mut Lesson) -> bool) -> bool {
        self.end_drag();
        let before = self.lesson.clone();
        let kept = self.try_edit(f);
        if kept {
            self.undo.push((self.source.clone(), before));
            self.redo.clear();
            self.save();
        }
        kept
    }

    fn begin_drag(&mut self, h: Handle) {
        self.end_drag();
        if let Some(key) = edit::key_of(&self.lesson, h) {
            self.drag = Some(Drag {
                key,
                start: self.lesson.clone(),
            });
        }
    }

    /// Moves the dragged handle: the scene re-runs at once. If its element
    /// is gone, the drag is over.
    fn drag_to(&mut self, to: DVec2) {
        let Some(d) = &self.drag else { return };
        match edit::resolve(&self.lesson, &d.key) {
            Some(h) => {
                self.try_edit_checked(
                    |l| {
                        edit::drag(l, h, to);
                        true
                    },
                    |l| edit::checked_move(l, h),
                );
            }
            None => self.end_drag(),
        }
    }

    /// Ends a drag: one undo step, if anything moved.
    fn end_drag(&mut self) {
        if let Some(d) = self.drag.take() {
            if d.start != self.lesson {
                self.undo.push((self.source.clone(), d.start));
                self.redo.clear();
                self.save();
            }
        }
    }

    /// Whether a drag in progress has moved its element yet.
    pub fn lesson_moved_by_drag(&self) -> bool {
        self.drag.as_ref().is_some_and(|d| d.start != self.lesson)
    }

    pub fn can_undo(&self) -> bool {
        !self.undo.is_empty() || self.lesson_moved_by_drag()
    }

    pub fn can_redo(&self) -> bool {
        !self.redo.is_empty()
    }

    /// Puts `l` in place and returns the lesson it replaces.
    fn restore(&mut self, l: Lesson) -> Lesson {
        let o = run::run(&l);
        let old = self.frames.phase_lengths();
        let same_lesson = std::mem::discriminant(&l.scene) == std::mem::discriminant(&self.lesson.scene)
            && l.title == self.lesson.title;
        let prev = self.set_run(l, o);
        if same_lesson {
            self.player.retarget(old, self.frames.phase_lengths());
        } else {
            self.player = Player::new(self.frames.len());
        }
        self.verdict = None;
        prev
    }

    /// Undo replaces the scene, so a drag in progress ends first and is
    /// itself the step undone.
    /// Undoes an edit or an open: the lesson, and where it came from.
    fn undo(&mut self) {
        self.end_drag();
        if let Some((src, l)) = self.undo.pop() {
            let prev = self.restore(l);
            let was = std::mem::replace(&mut self.source, src);
            self.redo.push((was, prev));
            self.save();
        }
    }

    fn redo(&mut self) {
        self.end_drag();
        if let Some((src, l)) = self.redo.pop() {
            let prev = self.restore(l);
            let was = std::mem::replace(&mut self.source, src);
            self.undo.push((was, prev));
            self.save();
        }
    }

    /// The step a student predicts in predict mode: the next pop (or
    /// dequeue, or visit) from here, as (frame, item).
    pub fn next_event(&self) -> Option<(usize, u32)> {
        self.frames.next_event()
    }

    fn predict_click(&mut self, code: u32) {
        let Some((frame, want)) = self.next_event() else {
            self.verdict = Some(Verdict::Done);
            return;
        };
        self.score.tried += 1;
        let (picked, answer) = (self.frames.item_name(code), self.frames.item_name(want));
        self.player.seek(frame);
        self.frames.seek(frame);
        let caption = self.frames.caption();
        if self.frames.accepts(want, code) {
            self.score.right += 1;
            self.verdict = Some(Verdict::Right(caption));
        } else {
            self.verdict = Some(Verdict::Wrong(
                format!("You picked {picked}; the answer was {answer}. {caption}"),
                code,
            ));
        }
        self.pose();
    }

    /// Moves on to where the next question's answer is on the screen, if it
    /// is not yet (a piece about to be cut, a cell about to be made).
    fn pose(&mut self) {
        self.frames.seek(self.player.frame());
        if let Some(q) = self.frames.question_frame().filter(|&q| q > self.player.frame()) {
            self.player.pause();
            self.player.seek(q);
        }
    }

    /// What predict mode asks now: the question for the next event, or
    /// none when the traversal is done.
    pub fn question(&self) -> Option<&'static str> {
        self.frames.question()
    }

    /// How a student answers the questions.
    pub fn answer_hint(&self) -> &'static str {
        self.frames.answer_hint()
    }

    /// Whether the shown frame is in the query (after the build).
    pub fn in_query(&self) -> bool {
        self.frames.phase() == Phase::Query
    }

    /// Keeps the session in this file after every change.
    pub fn autosave_to(&mut self, path: PathBuf) {
        self.autosave_into(Box::new(FileStore(path)));
    }

    /// Keeps the session in this store after every change.
    pub fn autosave_into(&mut self, store: Box<dyn Store>) {
        self.autosave = Some(store);
    }

    fn save(&self) {
        if let Some(store) = &self.autosave {
            let s = Saved {
                source: self.source.clone(),
                lesson: edit::to_json(&self.lesson),
                frame: self.player.frame(),
                opened: self
                    .opened_as(&self.source)
                    .filter(|l| **l != self.lesson)
                    .map(edit::to_json),
                kept: self
                    .kept_edits
                    .iter()
                    .map(|(s, l)| (s.clone(), edit::to_json(l)))
                    .collect(),
            };
            if let Ok(text) = serde_json::to_string(&s) {
                // A failed save (a full disk, a full browser storage) is
                // said in the window until a save succeeds.
                self.save_failed.replace(store.store(&text).err());
            }
        }
    }

    /// Why the last autosave could not be written, if it could not.
    pub fn save_failed(&self) -> Option<String> {
        self.save_failed.borrow().clone()
    }

    /// Saves the frame too (called now and then, and on exit).
    pub fn save_now(&self) {
        self.save();
    }

    /// The session from an autosave file, if there is a good one.
    pub fn restore_from(path: &Path) -> Option<Session> {
        Session::restore_store(Box::new(FileStore(path.to_path_buf()))).ok()
    }

    /// The session from a store's autosave, if it holds a good one that
    /// runs within the default budget; it goes on saving there. Without
    /// one, the store comes back untouched.
    pub fn restore_store(store: Box<dyn Store>) -> Result<Session, Box<dyn Store>> {
        let s = Session::reopen(store, Budget::default());
        if s.restored {
            Ok(s)
        } else {
            Err(s.autosave.expect("restore keeps the store"))
        }
    }

    /// The session the app opens on: the store's autosave, run within
    /// `budget` (`--max-steps`), or else the default lesson. Nothing the
    /// student saved is dropped: an autosave that cannot be read is moved
    /// aside (`autosave.json.broken-DATE`), one whose scene is over the
    /// budget too (`autosave.json.over-budget-DATE`, which `treestep
    /// --max-steps N open` opens), and the window says why and where.
    pub fn reopen(store: Box<dyn Store>, budget: Budget) -> Session {
        let fresh = |store: Box<dyn Store>, said: Option<String>| {
            let mut s = Session::builtin(crate::lessons::DEFAULT).expect("the default lesson runs");
            s.budget = budget;
            s.autosave = Some(store);
            s.error = said;
            s
        };
        let Some(text) = store.load() else {
            return fresh(store, None);
        };
        let read = serde_json::from_str::<Saved>(&text)
            .map_err(|e| {
                let at = format!("line {}, column {}", e.line(), e.column());
                match e.classify() {
                    serde_json::error::Category::Eof => format!("it is not a whole autosave: it ends early, at {at}"),
                    _ => format!("it is not a whole autosave: it is damaged at {at}"),
                }
            })
            .and_then(|s| {
                lesson::parse(&s.lesson, &s.source)
                    .map(|l| (s, l))
                    .map_err(|e| e.to_string())
            });
        let (saved, l) = match read {
            Ok(x) => x,
            Err(why) => {
                let said = match store.set_aside("broken") {
                    Ok(at) => format!("Your last session could not be restored: {why}. It is kept at {at}."),
                    Err(e) => format!("Your last session could not be restored: {why}; nor set aside: {e}."),
                };
                return fresh(store, Some(said));
            }
        };
        match run::try_run(&l, budget) {
            Ok(o) => {
                let mut sess = Session::with(saved.source.clone(), l, o);
                sess.budget = budget;
                let parse = |text: &str| lesson::parse(text, &saved.source).ok();
                if let Some(was) = saved.opened.as_deref().and_then(parse) {
                    sess.opened = vec![(saved.source.clone(), was)];
                }
                sess.kept_edits = saved
                    .kept
                    .iter()
                    .filter_map(|(src, text)| Some((src.clone(), lesson::parse(text, src).ok()?)))
                    .collect();
                sess.apply(Command::Seek(saved.frame));
                sess.autosave = Some(store);
                sess.restored = true;
                sess
            }
            Err(e) => {
                let refusal = format!("{}: {e}", saved.source);
                let said = match store.set_aside("over-budget") {
                    Ok(at) => format!(
                        "Your last session is over the step limit ({refusal}). It is kept at {at}: `treestep --max-steps N open` it, with N above the limit."
                    ),
                    Err(err) => format!("Your last session is over the step limit ({refusal}); it could not be set aside: {err}."),
                };
                fresh(store, Some(said))
            }
        }
    }
}

/// Where an autosave is kept: a file on the desktop, the browser's local
/// storage on the web.
pub trait Store {
    /// The last text stored, if any.
    fn load(&self) -> Option<String>;
    /// Replaces the stored text whole, or leaves the old.
    fn store(&self, text: &str) -> Result<(), String>;
    /// Moves the stored text aside, whole, under a name of its own that
    /// says `why` (`broken`, `over-budget`) and when, so that the next
    /// save cannot overwrite it; says where it now is.
    fn set_aside(&self, why: &str) -> Result<String, String>;
}

/// An autosave in a file, replaced atomically.
pub struct FileStore(pub PathBuf);

impl Store for FileStore {
    fn load(&self) -> Option<String> {
        std::fs::read_to_string(&self.0).ok()
    }

    fn store(&self, text: &str) -> Result<(), String> {
        if let Some(dir) = self.0.parent() {
            let _ = std::fs::create_dir_all(dir);
        }
        write_atomic(&self.0, text.as_bytes()).map_err(|e| format!("{}: {e}", self.0.display()))
    }

    fn set_aside(&self, why: &str) -> Result<String, String> {
        let name = self
            .0
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let dir = self.0.parent().unwrap_or(Path::new("."));
        let to = crate::export::file::rename_aside(&self.0, dir, &name, &format!(".{why}-"))
            .map_err(|e| format!("{}: {e}", self.0.display()))?;
        Ok(to.display().to_string())
    }
}

/// Writes a file by writing a temporary file beside it and renaming it over.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = path.with_file_name(format!(".{name}.tmp-{}", std::process::id()));
    // On disk before the rename, so that a crash of the machine too leaves
    // the old file or the new one.
    let write = || {
        use std::io::Write;
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_data()
    };
    write().inspect_err(|_| {
        let _ = std::fs::remove_file(&tmp);
    })?;
    std::fs::rename(&tmp, path).inspect_err(|_| {
        let _ = std::fs::remove_file(&tmp);
    })
}
