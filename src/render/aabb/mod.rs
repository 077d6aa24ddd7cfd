//! Frames of an AABB lesson: the shapes, every node's box by depth (xfBB
//! against BB, and the slop of method 2), the ray and the ray in the current
//! node's own frame, the tested boxes marked hit or miss, the closest hit so
//! far, and this tree's tests counted against brute force.

mod bounds;
mod camera;
mod caption;
mod collide;
mod panels;
mod scene;

use super::canvas::Canvas;
use super::layout::Layout;
use super::preset::Panel;
use super::source::{Drawn, Phase, StepCtx};
use crate::aabb::{AabbStep, Axis, Bound, BoxMethod, NodeId};
use crate::run::AabbRun;
use crate::trace::Facts;
use std::sync::Arc;

/// What AABB frames need beyond the stack and the output: the median splits
/// so far, the tests counted so far, every closest hit so far, and every box
/// fitted so far with its slop.
#[derive(Default)]
pub struct AabbFacts {
    splits: Vec<(NodeId, Axis, f64)>,
    /// The comparisons of the splits so far.
    comparisons: u64,
    box_tests: usize,
    shape_tests: usize,
    closest: Vec<(NodeId, f64)>,
    hits: Vec<(NodeId, f64)>,
    fits: Vec<(NodeId, f64)>,
    /// Each bound the ray tracer loop has tested so far, and whether the
    /// ray hit it.
    bounds: Vec<(NodeId, bool)>,
}

pub enum AabbUndo {
    Nothing,
    Split(u64),
    BoxTest,
    ShapeTest,
    ShapeHit,
    Closest,
    Fit,
    Bound,
}

impl AabbFacts {
    /// Each group split so far, with its axis and median, in build order.
    pub fn splits(&self) -> &[(NodeId, Axis, f64)] {
        &self.splits
    }

    /// The comparisons the median splits have made so far.
    pub fn comparisons(&self) -> u64 {
        self.comparisons
    }

    /// Box tests and shape tests so far.
    pub fn counts(&self) -> (usize, usize) {
        (self.box_tests, self.shape_tests)
    }

    /// Each closest hit so far, with its t, oldest first.
    pub fn closest(&self) -> &[(NodeId, f64)] {
        &self.closest
    }

    /// Every shape the ray has hit so far, with its t, in order.
    pub fn hits(&self) -> &[(NodeId, f64)] {
        &self.hits
    }

    /// Each bound tested so far, and whether the ray hit it, in order.
    pub fn bounds(&self) -> &[(NodeId, bool)] {
        &self.bounds
    }

    /// Each node fitted so far, with method (2)'s slop over method (1).
    pub fn fits(&self) -> &[(NodeId, f64)] {
        &self.fits
    }
}

impl Facts<AabbStep> for AabbFacts {
    type Undo = AabbUndo;

    fn apply(&mut self, _: usize, step: &AabbStep) -> AabbUndo {
        match *step {
            AabbStep::Split {
                node,
                axis,
                at,
                comparisons,
                ..
            } => {
                self.splits.push((node, axis, at));
                self.comparisons += comparisons;
                AabbUndo::Split(comparisons)
            }
            AabbStep::TestBox { .. } => {
                self.box_tests += 1;
                AabbUndo::BoxTest
            }
            AabbStep::TestShape { node, t } => {
                self.shape_tests += 1;
                match t {
                    Some(t) => {
                        self.hits.push((node, t));
                        AabbUndo::ShapeHit
                    }
                    None => AabbUndo::ShapeTest,
                }
            }
            AabbStep::Closest { node, t } => {
                self.closest.push((node, t));
                AabbUndo::Closest
            }
            AabbStep::Fit {
                node,
                refit_area,
                transformed_area,
            } => {
                self.fits.push((node, (transformed_area - refit_area).max(0.0)));
                AabbUndo::Fit
            }
            AabbStep::TestBound { node, hit, .. } => {
                self.bounds.push((node, hit));
                AabbUndo::Bound
            }
            _ => AabbUndo::Nothing,
        }
    }

    fn undo(&mut self, u: AabbUndo) {
        match u {
            AabbUndo::Nothing => {}
            AabbUndo::Split(k) => {
                self.splits.pop();
                self.comparisons -= k;
            }
            AabbUndo::BoxTest => self.box_tests -= 1,
            AabbUndo::ShapeTest => self.shape_tests -= 1,
            AabbUndo::ShapeHit => {
                self.shape_tests -= 1;
                self.hits.pop();
            }
            AabbUndo::Closest => {
                self.closest.pop();
            }
            AabbUndo::Fit => {
                self.fits.pop();
            }
            AabbUndo::Bound => {
                self.bounds.pop();
            }
        }
    }
}

/// Each polygon's node and its points in the world, worked out once per
/// tree for the frames that draw every shape (collide, camera).
pub type WorldPolys = std::sync::OnceLock<Arc<Vec<(NodeId, Vec<crate::geom::DVec2>)>>>;

/// An object of a frame that draws every shape (collide, camera): its
/// polygon in `fill`, ringed where hovered, and its hover target.
fn object(c: &mut Canvas, pts: Vec<super::display::Pt>, fill: super::display::Rgba, code: u32, hot: Option<u32>) {
    let th = &c.theme;
    let st = if hot == Some(code) {
        super::display::Stroke::new(th.current, 2.4)
    } else {
        super::display::Stroke::new(th.ink, 1.3)
    };
    let (lo, hi) = pts.iter().fold((pts[0], pts[0]), |(a, b), &p| (a.min(p), b.max(p)));
    c.list.targets.push((super::display::Rect::from_min_max(lo, hi), code));
    c.polygon(pts, fill, Some(st));
}

fn world_polys<'m>(memo: &'m WorldPolys, tree: &crate::aabb::AabbTree) -> &'m [(NodeId, Vec<crate::geom::DVec2>)] {
    memo.get_or_init(|| {
        Arc::new(
            (0..tree.shapes.len() as u32)
                .map(|i| {
                    let id = crate::aabb::ShapeId(i);
                    (tree.shape(id).node, tree.world_polygon(id))
                })
                .collect(),
        )
    })
}

fn method_words(m: BoxMethod) -> &'static str {
    match m {
        BoxMethod::Refit => "method (1), re-fit the transformed points",
        BoxMethod::TransformBox => "method (2), transform the box",
    }
}

impl Drawn for AabbRun {
    type Step = AabbStep;
    type Facts = AabbFacts;
    type Memo = std::sync::OnceLock<std::sync::Arc<scene::Geometry>>;

    fn question(&self, e: crate::trace::Effect) -> &'static str {
        match e {
            crate::trace::Effect::Pop(_) => "Which box is tested next?",
            _ => "Which node's box is fitted next?",
        }
    }

    fn item_name(&self, code: u32) -> String {
        self.tree.name(NodeId(code)).to_string()
    }

    /// A loop with bounds keeps its table of circle against box, in the
    /// tree's place.
    fn main_panel(&self, phase: Phase) -> Panel {
        if self.scene.bound != Bound::None {
            Panel::Tree
        } else if phase == Phase::Query || self.shown_build().is_empty() {
            Panel::Stack
        } else {
            Panel::Tree
        }
    }

    fn build(&self) -> &[AabbStep] {
        self.shown_build()
    }

    fn query(&self) -> &[AabbStep] {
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

    /// The loop shows no build, but its tree is kept all the same.
    fn keeps_tree_of(&self, old: &Self) -> bool {
        Arc::ptr_eq(&self.tree, &old.tree)
    }

    /// The world geometry depends only on the tree.
    fn adopt_memo(mine: &mut Self::Memo, old: Self::Memo) {
        if let Some(g) = old.into_inner() {
            let _ = mine.set(g);
        }
    }
}
