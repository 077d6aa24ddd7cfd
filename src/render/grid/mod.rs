//! Frames of a grid lesson: the cells the ray visits, numbered in order, with
//! the ray, the walls ahead of it, and the table of visits.

mod draw;

use super::canvas::Canvas;
use super::layout::Layout;
use super::source::{Drawn, Phase, StepCtx};
use crate::grid::{GridStep, Stepped};
use crate::run::GridRun;
use crate::trace::Facts;

/// The cells visited so far: each cell, the ray's t on entering and on
/// leaving it, and the wall it came through.
#[derive(Default)]
pub struct GridFacts {
    visits: Vec<([u32; 2], f64, f64, Stepped)>,
}

impl GridFacts {
    pub fn visits(&self) -> &[([u32; 2], f64, f64, Stepped)] {
        &self.visits
    }
}

impl Facts<GridStep> for GridFacts {
    /// Whether the step was a visit.
    type Undo = bool;

    fn apply(&mut self, _: usize, step: &GridStep) -> bool {
        match *step {
            GridStep::Visit { cell, t0, t1, how } => {
                self.visits.push((cell, t0, t1, how));
                true
            }
            _ => false,
        }
    }

    fn undo(&mut self, visit: bool) {
        if visit {
            self.visits.pop();
        }
    }
}

/// A grid lesson has no build: every frame after the scene is the walk.
impl Drawn for GridRun {
    type Step = GridStep;
    type Facts = GridFacts;
    type Memo = ();

    /// The table of cells visited, in the tree's place: the walk itself.
    fn main_panel(&self, _: Phase) -> crate::render::preset::Panel {
        crate::render::preset::Panel::Tree
    }

    fn question(&self, _: crate::trace::Effect) -> &'static str {
        "Which cell does the ray enter next?"
    }

    fn item_name(&self, code: u32) -> String {
        format!("cell ({}, {})", code % 65536, code / 65536)
    }

    fn build(&self) -> &[GridStep] {
        &[]
    }

    fn query(&self) -> &[GridStep] {
        &self.steps
    }

    fn caption(&self, cx: &StepCtx<'_, Self>) -> String {
        draw::caption(cx)
    }

    fn draw(&self, c: &mut Canvas, lay: &Layout, cx: &StepCtx<'_, Self>, hot: Option<u32>) {
        draw::draw(c, lay, self, cx, hot)
    }
}
