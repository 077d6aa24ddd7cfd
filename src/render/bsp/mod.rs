//! Frames of a BSP lesson: the regions each node owns, the splitting lines
//! clipped to them, the fragments, the eye, and the eye's screen strip that
//! the painter's order paints segment after segment.

mod caption;
mod geometry;
mod memo;
mod panels;
mod scene;

pub use geometry::{strip_angles, strip_columns, strip_owners, Strip, StripColumns};
pub use memo::BspMemo;

use super::canvas::Canvas;
use super::layout::Layout;
use super::source::{Drawn, StepCtx};
use crate::bsp::{BspStep, BspTree, Class, EyeSide, FragId, NodeId, Order};
use crate::run::BspRun;
use crate::trace::{Facts, ItemMap, ItemSet};

/// How one segment fell at the node being split, as the build panel lists it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Sorted {
    Class(FragId, Class),
    /// A cut, into its front and back pieces.
    Cut(FragId, FragId),
}

/// What BSP frames need beyond the stack and the output: the eye's side at
/// each node tested so far, the fragments cut so far, and how the segments
/// fell at the node being split.
#[derive(Default)]
pub struct BspFacts {
    sides: ItemMap<EyeSide>,
    cut: ItemSet,
    sorted: Vec<Sorted>,
    /// Each split so far: its node, and where its sorted entries begin.
    splits: Vec<(FragId, usize)>,
}

pub enum BspUndo {
    Nothing,
    Side(u32, Option<EyeSide>),
    Cut(u32),
    Sorted,
    CutSorted(u32),
    Split,
}

impl BspFacts {
    /// The side the eye was found on at `node`.
    pub fn side(&self, node: FragId) -> Option<EyeSide> {
        self.sides.get(&node.0).copied()
    }

    pub fn is_cut(&self, f: FragId) -> bool {
        self.cut.contains(&f.0)
    }

    /// The node being split.
    pub fn splitting(&self) -> Option<FragId> {
        self.splits.last().map(|s| s.0)
    }

    fn since(&self) -> usize {
        self.splits.last().map_or(0, |s| s.1)
    }

    /// How many segments have been sorted at the node being split.
    pub fn sorted_count(&self) -> usize {
        self.sorted.len() - self.since()
    }

    /// The segments sorted at the node being split, newest first.
    pub fn sorted_since_split(&self) -> impl Iterator<Item = &Sorted> {
        self.sorted[self.since()..].iter().rev()
    }
}

impl Facts<BspStep> for BspFacts {
    type Undo = BspUndo;

    fn apply(&mut self, _: usize, step: &BspStep) -> BspUndo {
        match *step {
            BspStep::Side { node, side, .. } => BspUndo::Side(node.0, self.sides.insert(node.0, side)),
            BspStep::Classify { frag, class, .. } => {
                self.sorted.push(Sorted::Class(frag, class));
                BspUndo::Sorted
            }
            BspStep::Cut { frag, front, back, .. } => {
                self.sorted.push(Sorted::Cut(front, back));
                if self.cut.insert(frag.0) {
                    BspUndo::CutSorted(frag.0)
                } else {
                    BspUndo::Sorted
                }
            }
            BspStep::Split { node, .. } => {
                self.splits.push((node, self.sorted.len()));
                BspUndo::Split
            }
            _ => BspUndo::Nothing,
        }
    }

    fn clear(&mut self) {
        self.sides.clear();
        self.cut.clear();
        self.sorted.clear();
        self.splits.clear();
    }

    fn undo(&mut self, u: BspUndo) {
        match u {
            BspUndo::Nothing => {}
            BspUndo::Side(n, prev) => {
                match prev {
                    Some(s) => self.sides.insert(n, s),
                    None => self.sides.remove(&n),
                };
            }
            BspUndo::Cut(f) => {
                self.cut.remove(&f);
            }
            BspUndo::Sorted => {
                self.sorted.pop();
            }
            BspUndo::CutSorted(f) => {
                self.sorted.pop();
                self.cut.remove(&f);
            }
            BspUndo::Split => {
                self.splits.pop();
            }
        }
    }
}

fn order_words(o: Order) -> (&'static str, &'static str) {
    match o {
        Order::BackToFront => ("on the far side from", "on the same side as"),
        Order::FrontToBack => ("on the same side as", "on the far side from"),
    }
}

fn node_of(tree: &BspTree, f: FragId) -> Option<NodeId> {
    tree.frag(f).node
}

fn side_word(s: EyeSide) -> &'static str {
    match s {
        EyeSide::Front => "front",
        EyeSide::Back => "back",
    }
}

impl Drawn for BspRun {
    type Step = BspStep;
    type Facts = BspFacts;
    type Memo = BspMemo;
    /// The query's frames draw the finished tree: its fragments, regions
    /// and diagram, none of the build's marks.
    const QUERY_READS_BUILD: bool = false;

    fn question(&self, e: crate::trace::Effect) -> &'static str {
        match e {
            crate::trace::Effect::Pop(_) => "Which node is popped next?",
            _ => "Which segment is the next splitter?",
        }
    }

    fn item_name(&self, code: u32) -> String {
        self.tree.frag(FragId(code)).name.clone()
    }

    /// A piece is drawn once the cut makes it.
    fn shows_first(&self, step: &BspStep, code: u32) -> bool {
        matches!(*step, BspStep::Cut { front, back, .. } if front.0 == code || back.0 == code)
    }

    fn build(&self) -> &[BspStep] {
        &self.build
    }

    fn query(&self) -> &[BspStep] {
        &self.query
    }

    fn caption(&self, cx: &StepCtx<'_, Self>) -> String {
        caption::caption(self, cx)
    }

    fn draw(&self, c: &mut Canvas, lay: &Layout, cx: &StepCtx<'_, Self>, hot: Option<u32>) {
        scene::draw(c, lay, self, cx, hot)
    }

    fn tree_shape(&self) -> super::tree::Shape {
        panels::tree_shape(&self.tree)
    }

    fn adopt_memo(mine: &mut BspMemo, old: BspMemo) {
        mine.adopt(old)
    }
}
