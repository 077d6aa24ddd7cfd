//! Running a lesson: build its structure, run its query, record every step,
//! and stream the result as the `treestep trace` JSON.
//!
//! Each structure has its own run here (`bsp.rs`, `aabb.rs`, ...): the scene
//! it ran, the structure, the recorded steps and the answer. [`run`] is the
//! one place that turns a lesson's kind into a run; everything after it
//! (the trace JSON, the frames) goes through the [`Ran`] trait.

mod aabb;
mod bsp;
mod grid;
mod image;
mod points;
mod writer;

pub use aabb::AabbRun;
pub use bsp::BspRun;
pub use grid::GridRun;
pub use image::ImageRun;
pub use points::{PointAnswer, PointsRun};
pub use writer::TraceWriter;

use crate::lesson::{Lesson, QuadtreeScene, Scene};
use crate::render::FrameSource;
use std::any::Any;
use std::io::{self, Write};
use std::sync::Arc;

/// A run's own fields of the trace JSON: the answer, the structure, and
/// every step.
pub trait TraceFields {
    fn write_fields(&self, w: &mut TraceWriter<'_>) -> io::Result<()>;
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
}

/// Builds, queries and records a lesson (one that [`crate::lesson::parse`]
/// accepted). This is the registry: the one place that matches on the
/// lesson's kind.
pub fn run(lesson: &Lesson) -> Outcome {
    match &lesson.scene {
        Scene::Bsp(s) => Outcome::new(bsp::run(s)),
        Scene::Aabb(s) => Outcome::new(aabb::run(s)),
        Scene::Quadtree(QuadtreeScene::Points(s)) => Outcome::new(points::run(s)),
        Scene::Quadtree(QuadtreeScene::Image(s)) => Outcome::new(image::run(s)),
        Scene::Grid(s) => Outcome::new(grid::run(s)),
    }
}

/// Runs `lesson`, an edit of the lesson that gave `prev`, re-running only
/// what the edit changed: a moved eye, ray or query keeps the built tree.
/// The result is the same as [`run`]'s.
pub fn rerun(lesson: &Lesson, prev: &Outcome) -> Outcome {
    match &lesson.scene {
        Scene::Bsp(s) => Outcome::new(match prev.get::<BspRun>() {
            Some(p) => bsp::rerun(p, s),
            None => bsp::run(s),
        }),
        Scene::Aabb(s) => Outcome::new(match prev.get::<AabbRun>() {
            Some(p) => aabb::rerun(p, s),
            None => aabb::run(s),
        }),
        Scene::Quadtree(QuadtreeScene::Points(s)) => Outcome::new(match prev.get::<PointsRun>() {
            Some(p) => points::rerun(p, s),
            None => points::run(s),
        }),
        _ => run(lesson),
    }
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
