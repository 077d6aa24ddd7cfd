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
    /// Shape tests so far.
    tests: usize,
    /// Each closest hit so far (object, t), oldest first.
    closest: Vec<(u32, f64)>,
}

impl GridFacts {
    pub fn visits(&self) -> &[([u32; 2], f64, f64, Stepped)] {
        &self.visits
    }

    /// The shape tests so far.
    pub fn tests(&self) -> usize {
        self.tests
    }

    /// The closest hit so far.
    pub fn closest(&self) -> Option<(u32, f64)> {
        self.closest.last().copied()
    }
}

pub enum GridUndo {
    Nothing,
    Visit,
    Test,
    Closest,
}

impl Facts<GridStep> for GridFacts {
    type Undo = GridUndo;

    fn apply(&mut self, _: usize, step: &GridStep) -> GridUndo {
        match *step {
            GridStep::Visit { cell, t0, t1, how } => {
                self.visits.push((cell, t0, t1, how));
                GridUndo::Visit
            }
            GridStep::TestShape { .. } => {
                self.tests += 1;
                GridUndo::Test
            }
            GridStep::Closest { shape, t } => {
                self.closest.push((shape, t));
                GridUndo::Closest
            }
            _ => GridUndo::Nothing,
        }
    }

    fn undo(&mut self, u: GridUndo) {
        match u {
            GridUndo::Nothing => {}
            GridUndo::Visit => {
                self.visits.pop();
            }
            GridUndo::Test => self.tests -= 1,
            GridUndo::Closest => {
                self.closest.pop();
            }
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

    fn answer_hint(&self) -> &'static str {
        "Click it in the scene."
    }

    fn item_name(&self, code: u32) -> String {
        match code.checked_sub(crate::grid::SHAPE_CODE) {
            Some(s) => self.names().get(s as usize).cloned().unwrap_or_default(),
            None => format!("cell ({}, {})", code % 65536, code / 65536),
        }
    }

    fn build(&self) -> &[GridStep] {
        &[]
    }

    fn query(&self) -> &[GridStep] {
        &self.steps
    }

    fn caption(&self, cx: &StepCtx<'_, Self>) -> String {
        draw::caption(self, cx)
    }

    fn draw(&self, c: &mut Canvas, lay: &Layout, cx: &StepCtx<'_, Self>, hot: Option<u32>) {
        draw::draw(c, lay, self, cx, hot)
    }
}
