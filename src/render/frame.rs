//! The frames of a lesson: frame 0 shows the scene as given, then one frame
//! for every build step and one for every query step. [`Frames`] is a cursor
//! that replays the recorded steps to any frame and draws it.

use super::canvas::Canvas;
use super::display::DisplayList;
use super::layout::{self, Layout};
use super::theme::Theme;
use super::{aabb, bsp, grid, quadtree};
use crate::geom::Aabb;
use crate::lesson::Lesson;
use crate::run::Outcome;
use crate::trace::{Effect, FrameState, Replay, TraceStep};

fn is_pop(e: Effect) -> bool {
    matches!(e, Effect::Pop(_) | Effect::Dequeue(_))
}

/// Which part of the lesson a frame belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    /// Frame 0: the scene, before anything runs.
    Intro,
    Build,
    Query,
}

impl Phase {
    /// As `index.json` names it.
    pub fn name(self) -> &'static str {
        match self {
            Phase::Intro => "scene",
            Phase::Build => "build",
            Phase::Query => "query",
        }
    }
}

/// A build and a query trace, replayed in sequence.
pub struct Phased<'a, S> {
    build: Replay<'a, S>,
    query: Replay<'a, S>,
    build_steps: &'a [S],
    query_steps: &'a [S],
}

impl<'a, S: TraceStep> Phased<'a, S> {
    fn new(build: &'a [S], query: &'a [S]) -> Self {
        Phased {
            build: Replay::new(build),
            query: Replay::new(query),
            build_steps: build,
            query_steps: query,
        }
    }

    fn len(&self) -> usize {
        1 + self.build_steps.len() + self.query_steps.len()
    }

    /// The next pop or dequeue after this frame (or, in a trace with
    /// neither, the next emit), as (frame, item).
    fn next_event(&self) -> Option<(usize, u32)> {
        let b = self.build_steps.len();
        let f = self.build.frame() + self.query.frame();
        let all = self.build_steps.iter().chain(self.query_steps);
        let (build_has, query_has) = (
            self.build_steps.iter().any(|s| is_pop(s.effect())),
            self.query_steps.iter().any(|s| is_pop(s.effect())),
        );
        all.enumerate().skip(f).find_map(|(i, s)| {
            let pops = if i < b { build_has } else { query_has };
            let hit = if pops {
                is_pop(s.effect())
            } else {
                matches!(s.effect(), Effect::Emit(_))
            };
            hit.then(|| s.item().map(|it| (i + 1, it))).flatten()
        })
    }

    fn seek(&mut self, f: usize) {
        let b = self.build_steps.len();
        self.build.seek(f.min(b));
        self.query.seek(f.saturating_sub(b));
    }

    fn at(&self) -> StepCtx<'_, S> {
        let f = self.build.frame() + self.query.frame();
        let b = self.build_steps.len();
        let (phase, step) = if f == 0 {
            (Phase::Intro, None)
        } else if f <= b {
            (Phase::Build, Some(&self.build_steps[f - 1]))
        } else {
            (Phase::Query, Some(&self.query_steps[f - b - 1]))
        };
        StepCtx {
            frame: f,
            frames: self.len(),
            phase,
            step,
            build: self.build.state(),
            query: self.query.state(),
            build_steps: &self.build_steps[..self.build.frame()],
            query_steps: &self.query_steps[..self.query.frame()],
            all_build: self.build_steps,
            all_query: self.query_steps,
        }
    }
}

/// What a structure's drawer knows about the frame it draws.
pub struct StepCtx<'r, S> {
    pub frame: usize,
    pub frames: usize,
    pub phase: Phase,
    /// The step this frame shows (none for frame 0).
    pub step: Option<&'r S>,
    pub build: &'r FrameState,
    pub query: &'r FrameState,
    /// The steps applied so far, in each phase.
    pub build_steps: &'r [S],
    pub query_steps: &'r [S],
    pub all_build: &'r [S],
    pub all_query: &'r [S],
}

impl<S> StepCtx<'_, S> {
    pub fn is_last(&self) -> bool {
        self.frame + 1 == self.frames
    }

    /// Whether the build is complete in this frame.
    pub fn built(&self) -> bool {
        self.build_steps.len() == self.all_build.len()
    }
}

enum Inner<'a> {
    Bsp(Phased<'a, crate::bsp::BspStep>),
    Aabb(Phased<'a, crate::aabb::AabbStep>),
    Points(Phased<'a, crate::quadtree::QuadStep>),
    Image(Phased<'a, crate::quadtree::RegionStep>),
    Grid(Phased<'a, crate::grid::GridStep>),
}

/// Options for drawing a frame.
#[derive(Clone, Debug)]
pub struct Style {
    pub width: u32,
    pub height: u32,
    pub theme: Theme,
    /// A hovered item (a replay code) to highlight everywhere it appears.
    pub hot: Option<u32>,
    /// Where the panels divide.
    pub split: Split,
    /// A world box for the scene view to show instead of fitting the scene:
    /// the app pins the view while a handle is dragged, so that the scene
    /// cannot move under the pointer as its bounds change.
    pub pin: Option<Aabb>,
}

/// The panel divisions, as fractions: the scene's share of the width, and
/// the tree's share of the height beside it.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Split {
    pub scene: f32,
    pub tree: f32,
}

impl Default for Split {
    fn default() -> Self {
        Split {
            scene: 0.49,
            tree: 0.47,
        }
    }
}

impl Split {
    /// Kept within bounds that leave every panel usable.
    pub fn clamped(self) -> Split {
        Split {
            scene: self.scene.clamp(0.3, 0.62),
            tree: self.tree.clamp(0.2, 0.8),
        }
    }
}

/// A cursor over the frames of one run of a lesson.
pub struct Frames<'a> {
    lesson: &'a Lesson,
    outcome: &'a Outcome,
    inner: Inner<'a>,
}

impl<'a> Frames<'a> {
    pub fn new(lesson: &'a Lesson, outcome: &'a Outcome) -> Self {
        const NONE_G: &[crate::grid::GridStep] = &[];
        const NONE_R: &[crate::quadtree::RegionStep] = &[];
        let inner = match outcome {
            Outcome::Bsp { build, query, .. } => Inner::Bsp(Phased::new(build, query)),
            // The ray tracer loop does not use the tree: no build frames.
            Outcome::Aabb { build, query, .. } => match &lesson.scene {
                crate::lesson::Scene::Aabb(a) if a.search == crate::lesson::Search::BruteForce => {
                    Inner::Aabb(Phased::new(&[], query))
                }
                _ => Inner::Aabb(Phased::new(build, query)),
            },
            Outcome::Points { build, query, .. } => Inner::Points(Phased::new(build, query)),
            Outcome::Image { steps, .. } => Inner::Image(Phased::new(steps, NONE_R)),
            Outcome::Grid { steps, .. } => Inner::Grid(Phased::new(NONE_G, steps)),
        };
        Frames { lesson, outcome, inner }
    }

    /// The number of frames: one for the scene, then one per step.
    pub fn len(&self) -> usize {
        match &self.inner {
            Inner::Bsp(p) => p.len(),
            Inner::Aabb(p) => p.len(),
            Inner::Points(p) => p.len(),
            Inner::Image(p) => p.len(),
            Inner::Grid(p) => p.len(),
        }
    }

    pub fn is_empty(&self) -> bool {
        false
    }

    /// The number of build steps and of query steps that the frames show.
    pub fn phase_lengths(&self) -> (usize, usize) {
        fn l<S>(p: &Phased<'_, S>) -> (usize, usize) {
            (p.build_steps.len(), p.query_steps.len())
        }
        match &self.inner {
            Inner::Bsp(p) => l(p),
            Inner::Aabb(p) => l(p),
            Inner::Points(p) => l(p),
            Inner::Image(p) => l(p),
            Inner::Grid(p) => l(p),
        }
    }

    /// The step predict mode asks about: the next pop or dequeue (or visit),
    /// as (its frame, its item).
    pub fn next_event(&self) -> Option<(usize, u32)> {
        match &self.inner {
            Inner::Bsp(p) => p.next_event(),
            Inner::Aabb(p) => p.next_event(),
            Inner::Points(p) => p.next_event(),
            Inner::Image(p) => p.next_event(),
            Inner::Grid(p) => p.next_event(),
        }
    }

    /// Moves to frame `f` (clamped to the last).
    pub fn seek(&mut self, f: usize) {
        let f = f.min(self.len() - 1);
        match &mut self.inner {
            Inner::Bsp(p) => p.seek(f),
            Inner::Aabb(p) => p.seek(f),
            Inner::Points(p) => p.seek(f),
            Inner::Image(p) => p.seek(f),
            Inner::Grid(p) => p.seek(f),
        }
    }

    /// The frame shown now.
    pub fn frame(&self) -> usize {
        match &self.inner {
            Inner::Bsp(p) => p.at().frame,
            Inner::Aabb(p) => p.at().frame,
            Inner::Points(p) => p.at().frame,
            Inner::Image(p) => p.at().frame,
            Inner::Grid(p) => p.at().frame,
        }
    }

    /// The phase of the frame shown now.
    pub fn phase(&self) -> Phase {
        match &self.inner {
            Inner::Bsp(p) => p.at().phase,
            Inner::Aabb(p) => p.at().phase,
            Inner::Points(p) => p.at().phase,
            Inner::Image(p) => p.at().phase,
            Inner::Grid(p) => p.at().phase,
        }
    }

    /// The replay item the current step concerns, if any (a node, a
    /// fragment, a point or a cell).
    pub fn current_item(&self) -> Option<u32> {
        fn cur<S: TraceStep>(p: &Phased<'_, S>) -> Option<u32> {
            p.at().step.and_then(|s| s.item())
        }
        match &self.inner {
            Inner::Bsp(p) => cur(p),
            Inner::Aabb(p) => cur(p),
            Inner::Points(p) => cur(p),
            Inner::Image(p) => cur(p),
            Inner::Grid(p) => cur(p),
        }
    }

    /// The caption of the frame shown now.
    pub fn caption(&self) -> String {
        match (&self.inner, self.outcome) {
            (Inner::Bsp(p), Outcome::Bsp { tree, .. }) => bsp::caption(self.lesson, tree, &p.at()),
            (Inner::Aabb(p), Outcome::Aabb { .. }) => aabb::caption(self.lesson, self.outcome, &p.at()),
            (Inner::Points(p), Outcome::Points { .. }) => quadtree::caption(self.lesson, self.outcome, &p.at()),
            (Inner::Image(p), Outcome::Image { tree, .. }) => quadtree::image_caption(self.lesson, tree, &p.at()),
            (Inner::Grid(p), Outcome::Grid { .. }) => grid::caption(self.lesson, self.outcome, &p.at()),
            _ => unreachable!("the cursor is made from this outcome"),
        }
    }

    /// Draws the frame shown now.
    pub fn draw(&self, style: &Style) -> DisplayList {
        let (lay, s) = Layout::with_split(style.width, style.height, style.split);
        let mut c = Canvas::new(lay.width.ceil() as u32, lay.height.ceil() as u32, &style.theme);
        c.hot = style.hot;
        c.pin = style.pin;
        let caption = self.caption();
        let phase = match self.phase() {
            Phase::Intro => "the scene",
            Phase::Build => "build",
            Phase::Query => "query",
        };
        let counter = format!("{} · frame {} of {}", phase, self.frame() + 1, self.len());
        layout::header(&mut c, lay.header, &self.lesson.title, &counter);
        layout::caption(&mut c, lay.caption, &caption);
        match (&self.inner, self.outcome) {
            (Inner::Bsp(p), Outcome::Bsp { tree, .. }) => {
                bsp::draw(&mut c, &lay, self.lesson, tree, &p.at(), style.hot)
            }
            (Inner::Aabb(p), o @ Outcome::Aabb { .. }) => aabb::draw(&mut c, &lay, self.lesson, o, &p.at(), style.hot),
            (Inner::Points(p), o @ Outcome::Points { .. }) => {
                quadtree::draw(&mut c, &lay, self.lesson, o, &p.at(), style.hot)
            }
            (Inner::Image(p), Outcome::Image { tree, .. }) => {
                quadtree::draw_image(&mut c, &lay, tree, &p.at(), style.hot)
            }
            (Inner::Grid(p), o @ Outcome::Grid { .. }) => grid::draw(&mut c, &lay, o, &p.at(), style.hot),
            _ => unreachable!("the cursor is made from this outcome"),
        }
        c.finish().scaled(s, style.width, style.height)
    }
}
