//! Running a lesson: build its structure, run its query, record every step,
//! and stream the result as the `treestep trace` JSON.
//!
//! Each structure has its own run here (`bsp.rs`, `aabb.rs`, ...): the scene
//! it ran, the structure, the recorded steps and the answer. [`run`] is the
//! one place that turns a lesson's kind into a run; everything after it
//! (the trace JSON, the frames) goes through the [`Ran`] trait.

mod aabb;
mod bsp;
mod camera;
mod collide;
mod grid;
mod image;
mod notes;
mod points;
mod quadtree;
mod writer;

pub use aabb::{trace_ray as trace_aabb_ray, AabbRun};
pub use bsp::BspRun;
pub use camera::CameraRun;
pub use collide::CollideRun;
pub use grid::GridRun;
pub use image::ImageRun;
pub use notes::place_notes;
pub use points::{PointAnswer, PointsRun};
pub use writer::TraceWriter;

use crate::lesson::Lesson;
use crate::render::FrameSource;
use crate::trace::Overflow;
use std::any::Any;
use std::io::{self, Write};
use std::sync::Arc;

/// A run's own fields of the trace JSON: the answer, the structure, and
/// every step.
pub trait TraceFields {
    fn write_fields(&self, w: &mut TraceWriter<'_>) -> io::Result<()>;
    /// The `k`-th entry of the trace's `"steps"`, as it writes it.
    fn step_json(&self, k: usize) -> Option<serde_json::Value>;
}

/// What one structure's run offers the rest of treestep. Every run that
/// has [`TraceFields`] and draws its frames (`render::source::Drawn`) has
/// it.
pub trait Ran: Any + Send + Sync {
    /// Writes the run's own trace fields (the answer, the structure, the
    /// steps) after the title and kind.
    fn write_trace(&self, w: &mut TraceWriter<'_>) -> io::Result<()>;
    /// A cursor over the run's frames, at frame 0.
    fn frames(self: Arc<Self>) -> Box<dyn FrameSource>;
    /// The number of recorded steps.
    fn step_count(&self) -> usize;
    /// The `k`-th step as the trace writes it.
    fn step_json(&self, k: usize) -> Option<serde_json::Value>;
    fn as_any(&self) -> &dyn Any;
}

/// What running a lesson produced, shared cheaply between the app's
/// session, its frame cursor and the exporter.
#[derive(Clone)]
pub struct Outcome(Arc<dyn Ran>);

impl std::fmt::Debug for Outcome {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Outcome({} steps)", self.0.step_count())
    }
}

impl Outcome {
    pub fn new<R: Ran>(r: R) -> Outcome {
        Outcome(Arc::new(r))
    }

    /// The run as its own structure's type, if it is one.
    pub fn get<R: Ran>(&self) -> Option<&R> {
        self.0.as_any().downcast_ref()
    }

    /// A cursor over the frames, at frame 0.
    pub fn frames(&self) -> Box<dyn FrameSource> {
        self.0.clone().frames()
    }

    pub fn step_count(&self) -> usize {
        self.0.step_count()
    }

    /// The `k`-th step as the trace's `"steps"` writes it.
    pub fn step_json(&self, k: usize) -> Option<serde_json::Value> {
        self.0.step_json(k)
    }
}

/// How much work a run may do. A lesson over it is refused before its
/// trace is kept, so that no input can take unbounded time or memory.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Budget {
    /// The most steps a run records (a step costs 24 to 40 bytes, and a
    /// frame in the app or a slide).
    pub max_steps: usize,
}

impl Budget {
    pub const DEFAULT_MAX_STEPS: usize = 10_000_000;
}

impl Default for Budget {
    fn default() -> Self {
        Budget {
            max_steps: Self::DEFAULT_MAX_STEPS,
        }
    }
}

/// A lesson whose run would go over its [`Budget`]: the field to change and
/// one line that says why.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TooBig {
    pub field: &'static str,
    pub message: String,
}

impl std::fmt::Display for TooBig {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "field `{}`: {}", self.field, self.message)
    }
}

/// How one kind of scene runs: its entry in the registry. Each kind
/// implements it in its own file (`bsp.rs`, `aabb.rs`, ...), and
/// [`try_run`] reaches it through [`crate::with_scene!`].
pub(crate) trait Runs {
    /// The field whose size sets the scene's work, and that size in words.
    fn size(&self) -> (&'static str, String);
    /// Refuses, before any work, a scene whose cost is known to be over the
    /// budget from its size alone.
    fn check_size(&self, _budget: Budget) -> Result<(), TooBig> {
        Ok(())
    }
    /// Builds, queries and records the scene, recording at most `limit` steps.
    fn run(&self, limit: usize) -> Result<Outcome, Overflow>;
    /// The run of this scene, an edit of the one that gave `prev`: what the
    /// edit did not change (the built tree, when only the eye, the ray or the
    /// query moved) is kept. The same result as [`Runs::run`].
    fn rerun(&self, _prev: &Outcome, limit: usize) -> Result<Outcome, Overflow> {
        self.run(limit)
    }
}

/// `rerun` from `prev` when it is a run of the same structure (a `R`),
/// else a fresh `run`: the body of each structure's [`Runs::rerun`].
fn rerun_from<R: Ran>(
    prev: &Outcome,
    rerun: impl FnOnce(&R) -> Result<R, Overflow>,
    run: impl FnOnce() -> Result<R, Overflow>,
) -> Result<Outcome, Overflow> {
    match prev.get::<R>() {
        Some(p) => rerun(p),
        None => run(),
    }
    .map(Outcome::new)
}

fn too_big(size: (&'static str, String), o: Overflow) -> TooBig {
    let (field, size) = size;
    TooBig {
        field,
        message: format!(
            "{size} take more than the limit of {} steps to trace; use fewer, or raise the limit with --max-steps",
            o.limit
        ),
    }
}

fn run_kind<S: Runs>(s: &S, prev: Option<&Outcome>, budget: Budget) -> Result<Outcome, TooBig> {
    s.check_size(budget)?;
    let limit = budget.max_steps;
    match prev {
        Some(p) => s.rerun(p, limit),
        None => s.run(limit),
    }
    .map_err(|o| too_big(s.size(), o))
}

/// Builds, queries and records a lesson (one that [`crate::lesson::parse`]
/// accepted), within `budget`.
pub fn try_run(lesson: &Lesson, budget: Budget) -> Result<Outcome, TooBig> {
    crate::with_scene!(&lesson.scene, s => run_kind(s, None, budget))
}

/// Runs `lesson`, an edit of the lesson that gave `prev`, re-running only
/// what the edit changed: a moved eye, ray or query keeps the built tree.
/// The result is the same as [`try_run`]'s.
pub fn try_rerun(lesson: &Lesson, prev: &Outcome, budget: Budget) -> Result<Outcome, TooBig> {
    crate::with_scene!(&lesson.scene, s => run_kind(s, Some(prev), budget))
}

/// [`try_run`] with no limit, for lessons known to be small: the shipped
/// ones, and tests.
pub fn run(lesson: &Lesson) -> Outcome {
    try_run(lesson, Budget { max_steps: usize::MAX }).expect("no budget to go over")
}

/// [`try_rerun`] with no limit.
pub fn rerun(lesson: &Lesson, prev: &Outcome) -> Outcome {
    try_rerun(lesson, prev, Budget { max_steps: usize::MAX }).expect("no budget to go over")
}

/// Streams the `treestep trace` output: the title and kind, the answer, then
/// every step (build steps first), with names for ids. One top-level field
/// per line, and arrays of objects one element per line, so that traces
/// diff well and stay readable.
pub fn write_trace<W: Write>(lesson: &Lesson, outcome: &Outcome, w: W) -> io::Result<()> {
    let mut w = io::BufWriter::new(w);
    let mut t = TraceWriter::new(&mut w)?;
    t.field("title", &lesson.title)?;
    t.field("kind", lesson.scene.kind())?;
    outcome.0.write_trace(&mut t)?;
    t.finish()?;
    w.flush()
}

/// The trace JSON as text.
pub fn trace_text(lesson: &Lesson, outcome: &Outcome) -> String {
    let mut out = Vec::new();
    write_trace(lesson, outcome, &mut out).expect("writing to memory cannot fail");
    String::from_utf8(out).expect("JSON is UTF-8")
}

pub(crate) fn pt(p: crate::geom::DVec2) -> serde_json::Value {
    serde_json::json!([p.x, p.y])
}

pub(crate) fn bx(b: &crate::geom::Aabb) -> serde_json::Value {
    if b.is_empty() {
        serde_json::Value::Null
    } else {
        serde_json::json!({"min": pt(b.min), "max": pt(b.max)})
    }
}
