//! The frames of one run, as the layout, the exporter and the app see them.
//!
//! Frame 0 shows the scene as given, then there is one frame for every build
//! step and one for every query step. Each structure implements [`Drawn`] on
//! its run: which steps it shows, the [`Facts`] its drawers need, and how a
//! frame is captioned and drawn. [`Phased`] is the cursor that replays a
//! [`Drawn`] run to any frame; it is the structure's [`FrameSource`].

use super::canvas::Canvas;
use super::layout::Layout;
use super::preset::Panel;
use super::tree::Shape;
use crate::run::{Ran, TraceFields, TraceWriter};
use crate::trace::{Effect, Facts, FrameState, Replay, TraceStep};
use std::sync::{Arc, OnceLock};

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

/// A cursor over the frames of one run: what the layout, the exporter and
/// the app call, whatever the structure.
pub trait FrameSource {
    /// The number of frames: one for the scene, then one per step.
    fn len(&self) -> usize;
    /// Never: frame 0 shows the scene.
    fn is_empty(&self) -> bool {
        false
    }
    /// The frame shown now.
    fn frame(&self) -> usize;
    /// Moves to frame `f` (clamped to the last): O(1) for a step either way,
    /// O(distance) for a jump.
    fn seek(&mut self, f: usize);
    fn phase(&self) -> Phase;
    /// The number of build steps and of query steps that the frames show.
    fn phase_lengths(&self) -> (usize, usize);
    /// The op of frame `f`'s step (none for the intro, frame 0).
    fn op_at(&self, f: usize) -> Option<&'static str>;
    /// Every op this structure's steps can be.
    fn ops(&self) -> &'static [&'static str];
    /// The replay item the current step concerns, if any (a node, a
    /// fragment, a point or a cell).
    fn current_item(&self) -> Option<u32>;
    /// The step predict mode asks about: the next pop or dequeue (or, in a
    /// trace with neither, the next emit) after this frame, as (its frame,
    /// its item).
    fn next_event(&self) -> Option<(usize, u32)>;
    /// The last such step before this frame.
    fn prev_event(&self) -> Option<(usize, u32)>;
    /// Where predict mode asks about the next event: this frame, or the
    /// first after it that shows the answer (see [`Drawn::shows_first`]).
    fn question_frame(&self) -> Option<usize>;
    /// The panel that matters most in the frame shown now: what the
    /// projector preset keeps beside the scene and the caption. The last
    /// frame of a query shows its answer (the output) rather than the
    /// stack, then empty.
    fn main_panel(&self) -> Panel;
    /// The caption of a frame after the first (frame 0 shows the intro).
    fn caption(&self) -> String;
    /// What predict mode asks about the next event, if there is one.
    fn question(&self) -> Option<&'static str>;
    /// How a student answers predict mode's questions.
    fn answer_hint(&self) -> &'static str;
    /// Whether clicking the item `code` answers an event whose answer is
    /// `answer`.
    fn accepts(&self, answer: u32, code: u32) -> bool;
    /// A replay item's name (a node, fragment, point or cell).
    fn item_name(&self, code: u32) -> String;
    /// Draws the structure's panels of the frame shown now.
    fn draw(&self, c: &mut Canvas, lay: &Layout, hot: Option<u32>);
    /// Takes over what `old`, a cursor over an earlier run of the same
    /// lesson, has already replayed and this run shares (the build, when an
    /// edit kept the tree), so that a re-run does not replay it again, and
    /// reuses the allocations of the rest.
    fn adopt(&mut self, old: Box<dyn FrameSource>);
    fn into_any(self: Box<Self>) -> Box<dyn std::any::Any>;
}

/// A structure's run, as its frames show it.
pub trait Drawn: Send + Sync + Sized + 'static {
    type Step: TraceStep;
    /// What the drawers need beyond the shared picture, kept step by step.
    type Facts: Facts<Self::Step>;
    /// What the drawers work out once and keep while the cursor lives (a
    /// layout-dependent picture that a frame extends rather than redraws).
    type Memo: Default + Send + Sync;
    /// The build steps the frames show.
    fn build(&self) -> &[Self::Step];
    /// The query steps the frames show.
    fn query(&self) -> &[Self::Step];
    fn caption(&self, cx: &StepCtx<'_, Self>) -> String;
    fn draw(&self, c: &mut Canvas, lay: &Layout, cx: &StepCtx<'_, Self>, hot: Option<u32>);
    /// The tree's diagram: its nodes, worked out once per tree (none for a
    /// structure with no tree).
    fn tree_shape(&self) -> Shape {
        Shape::default()
    }
    /// Whether the query's frames read the build's replay state (its marks,
    /// output and facts) rather than only the finished tree. When not, a
    /// jump into the query leaves the build's replay where it is: a re-run
    /// lands on the query's frame without replaying the whole build.
    const QUERY_READS_BUILD: bool = true;
    /// Keeps what of `old`, the memo of a run with the same tree, still holds.
    fn adopt_memo(_mine: &mut Self::Memo, _old: Self::Memo) {}
    /// Whether this run kept `old`'s tree (an edit that changed only the
    /// query): by default, whether it shares its build's steps, the same
    /// steps and not merely equal ones. Two empty builds share nothing.
    fn keeps_tree_of(&self, old: &Self) -> bool {
        let (mine, theirs) = (self.build(), old.build());
        !mine.is_empty() && std::ptr::eq(mine, theirs)
    }
    /// The panel that matters most in a phase (the intro shows the one of
    /// the phase that follows it): by default the tree of a build and the
    /// stack (or queue) of a query.
    fn main_panel(&self, phase: Phase) -> Panel {
        match phase {
            Phase::Query => Panel::Stack,
            Phase::Build | Phase::Intro => {
                if self.build().is_empty() {
                    Panel::Stack
                } else {
                    Panel::Tree
                }
            }
        }
    }
    /// What predict mode asks before a step with this effect.
    fn question(&self, e: Effect) -> &'static str {
        match e {
            Effect::Pop(_) => "Which node is popped next?",
            Effect::Dequeue(_) => "Which item is dequeued next?",
            _ => "Which node is made next?",
        }
    }
    /// How a student answers the questions, after each one.
    fn answer_hint(&self) -> &'static str {
        "Click it in the tree or the scene."
    }
    /// Whether predict mode asks about the pops of a phase that has any
    /// (the depth-first order), rather than about what it emits.
    fn predicts_pops(&self) -> bool {
        true
    }
    /// Whether clicking the item `code` answers an event whose answer is
    /// `answer`: by default only the answer itself.
    fn accepts(&self, answer: u32, code: u32) -> bool {
        answer == code
    }
    /// A replay item's name, as captions give it.
    fn item_name(&self, code: u32) -> String {
        format!("#{code}")
    }
    /// What a student clicks to predict an event step: by default its item.
    fn answer(&self, step: &Self::Step) -> Option<u32> {
        step.item()
    }
    /// Whether `step` is what first puts the answer `code` on the screen (a
    /// piece cut, a cell split off). Predict mode asks about an
    /// answer no earlier than the frame of that step, so that the student
    /// can click it. By default answers are on the screen from the start.
    fn shows_first(&self, _step: &Self::Step, _code: u32) -> bool {
        false
    }
}

/// What a structure's drawer knows about the frame it draws: the state, never
/// the history.
pub struct StepCtx<'r, R: Drawn> {
    pub frame: usize,
    pub frames: usize,
    pub phase: Phase,
    /// The step this frame shows (none for frame 0).
    pub step: Option<&'r R::Step>,
    pub build: &'r FrameState,
    pub query: &'r FrameState,
    pub build_facts: &'r R::Facts,
    pub query_facts: &'r R::Facts,
    /// Whether the build is complete in this frame.
    pub built: bool,
    /// Whether the frames show a build at all.
    pub has_build: bool,
    /// The tree's diagram, from [`Drawn::tree_shape`].
    pub shape: &'r Shape,
    pub memo: &'r R::Memo,
}

impl<R: Drawn> StepCtx<'_, R> {
    pub fn is_last(&self) -> bool {
        self.frame + 1 == self.frames
    }

    /// Whether the frame belongs to the query's side: the query, or the
    /// scene of a lesson that shows no build.
    pub fn query_side(&self) -> bool {
        self.phase == Phase::Query || (self.phase == Phase::Intro && !self.has_build)
    }
}

fn is_pop(e: Effect) -> bool {
    matches!(e, Effect::Pop(_) | Effect::Dequeue(_))
}

/// A build and a query trace of a run, replayed in sequence.
pub struct Phased<R: Drawn> {
    run: Arc<R>,
    /// The frame shown. In the query, the build's replay is at its end,
    /// unless the query's frames do not read it ([`Drawn::QUERY_READS_BUILD`]).
    at: usize,
    build: Replay<R::Step, R::Facts>,
    query: Replay<R::Step, R::Facts>,
    /// Predict mode's events in frame order: (frame, item, the first frame
    /// that shows the item, if after the event before).
    events: OnceLock<Vec<(usize, u32, usize)>>,
    /// Made at the first frame drawn, and shared with the next run's cursor
    /// when an edit keeps the tree.
    shape: OnceLock<Arc<Shape>>,
    memo: R::Memo,
}

impl<R: Drawn> Phased<R> {
    pub fn new(run: Arc<R>) -> Self {
        Phased {
            run,
            at: 0,
            build: Replay::new(),
            query: Replay::new(),
            events: OnceLock::new(),
            shape: OnceLock::new(),
            memo: R::Memo::default(),
        }
    }

    /// Predict mode's events, found on first use: a drag re-runs the lesson
    /// at every move, and predict mode is off while dragging.
    fn events(&self) -> &[(usize, u32, usize)] {
        self.events.get_or_init(|| {
            let b = self.run.build().len();
            let mut events = Vec::new();
            for (offset, steps) in [(0, self.run.build()), (b, self.run.query())] {
                let pops = self.run.predicts_pops() && steps.iter().any(|s| is_pop(s.effect()));
                let mut after = 0;
                for (i, s) in steps.iter().enumerate() {
                    let e = s.effect();
                    if if pops { is_pop(e) } else { matches!(e, Effect::Emit(_)) } {
                        if let Some(it) = self.run.answer(s) {
                            let shown = (after..i)
                                .rev()
                                .find(|&j| self.run.shows_first(&steps[j], it))
                                .map_or(0, |j| offset + j + 1);
                            events.push((offset + i + 1, it, shown));
                        }
                        after = i + 1;
                    }
                }
            }
            events
        })
    }

    /// The first event after the frame shown now.
    fn upcoming(&self) -> Option<(usize, u32, usize)> {
        let (f, events) = (self.frame(), self.events());
        events.get(events.partition_point(|&(at, ..)| at <= f)).copied()
    }

    pub fn run(&self) -> &R {
        &self.run
    }

    /// The phase of frame `f`, and the step it shows (none for frame 0).
    fn step_at(&self, f: usize) -> (Phase, Option<&R::Step>) {
        let b = self.run.build().len();
        if f == 0 {
            (Phase::Intro, None)
        } else if f <= b {
            (Phase::Build, self.run.build().get(f - 1))
        } else {
            (Phase::Query, self.run.query().get(f - b - 1))
        }
    }

    fn ctx(&self) -> StepCtx<'_, R> {
        let f = self.frame();
        let b = self.run.build().len();
        let (phase, step) = self.step_at(f);
        StepCtx {
            frame: f,
            frames: self.len(),
            phase,
            step,
            build: self.build.state(),
            query: self.query.state(),
            build_facts: self.build.facts(),
            query_facts: self.query.facts(),
            built: f >= b,
            has_build: b > 0,
            shape: self.shape.get_or_init(|| Arc::new(self.run.tree_shape())),
            memo: &self.memo,
        }
    }
}

impl<R: Drawn> FrameSource for Phased<R> {
    fn len(&self) -> usize {
        1 + self.run.build().len() + self.run.query().len()
    }

    fn frame(&self) -> usize {
        self.at
    }

    fn seek(&mut self, f: usize) {
        let f = f.min(self.len() - 1);
        let b = self.run.build().len();
        // Leave the query before moving the build, and the other way round.
        let build_to = if f > b && !R::QUERY_READS_BUILD {
            self.build.frame()
        } else {
            f.min(b)
        };
        if f < self.frame() {
            self.query.seek(self.run.query(), f.saturating_sub(b));
            self.build.seek(self.run.build(), build_to);
        } else {
            self.build.seek(self.run.build(), build_to);
            self.query.seek(self.run.query(), f.saturating_sub(b));
        }
        self.at = f;
    }

    fn phase(&self) -> Phase {
        self.ctx().phase
    }

    fn phase_lengths(&self) -> (usize, usize) {
        (self.run.build().len(), self.run.query().len())
    }

    fn op_at(&self, f: usize) -> Option<&'static str> {
        self.step_at(f).1.map(TraceStep::op)
    }

    fn ops(&self) -> &'static [&'static str] {
        R::Step::OPS
    }

    fn current_item(&self) -> Option<u32> {
        self.ctx().step.and_then(|s| s.item())
    }

    fn next_event(&self) -> Option<(usize, u32)> {
        self.upcoming().map(|(at, it, _)| (at, it))
    }

    fn prev_event(&self) -> Option<(usize, u32)> {
        let f = self.frame();
        let events = self.events();
        let i = events.partition_point(|&(at, ..)| at < f);
        i.checked_sub(1).map(|i| (events[i].0, events[i].1))
    }

    fn question_frame(&self) -> Option<usize> {
        self.upcoming().map(|(_, _, shown)| shown.max(self.frame()))
    }

    fn main_panel(&self) -> Panel {
        let phase = self.step_at(self.frame()).0;
        match self.run.main_panel(phase) {
            // A query ends on its answer, not on the empty stack.
            Panel::Stack if phase == Phase::Query && self.frame() + 1 == self.len() => Panel::Output,
            p => p,
        }
    }

    fn caption(&self) -> String {
        self.run.caption(&self.ctx())
    }

    fn question(&self) -> Option<&'static str> {
        let (frame, _) = self.next_event()?;
        let step = self.step_at(frame).1?;
        Some(self.run.question(step.effect()))
    }

    fn answer_hint(&self) -> &'static str {
        self.run.answer_hint()
    }

    fn accepts(&self, answer: u32, code: u32) -> bool {
        self.run.accepts(answer, code)
    }

    fn item_name(&self, code: u32) -> String {
        self.run.item_name(code)
    }

    fn draw(&self, c: &mut Canvas, lay: &Layout, hot: Option<u32>) {
        self.run.draw(c, lay, &self.ctx(), hot)
    }

    fn adopt(&mut self, old: Box<dyn FrameSource>) {
        let Ok(old) = old.into_any().downcast::<Phased<R>>() else {
            return;
        };
        if self.frame() != 0 {
            return;
        }
        let old = *old;
        let kept = self.run.keeps_tree_of(&old.run);
        self.build = old.build;
        if kept {
            if let Some(shape) = old.shape.get() {
                let _ = self.shape.set(shape.clone());
            }
            R::adopt_memo(&mut self.memo, old.memo);
        } else {
            self.build.rewind();
        }
        self.query = old.query;
        self.query.rewind();
    }

    fn into_any(self: Box<Self>) -> Box<dyn std::any::Any> {
        self
    }
}

/// Every run that writes its trace and draws its frames is a [`Ran`]: its
/// frames are a [`Phased`] cursor over it.
impl<R: Drawn + TraceFields> Ran for R {
    fn write_trace(&self, w: &mut TraceWriter<'_>) -> std::io::Result<()> {
        self.write_fields(w)
    }

    fn frames(self: Arc<Self>) -> Box<dyn FrameSource> {
        Box::new(Phased::new(self))
    }

    fn step_count(&self) -> usize {
        self.build().len() + self.query().len()
    }

    fn step_json(&self, k: usize) -> Option<serde_json::Value> {
        TraceFields::step_json(self, k)
    }

    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
}
