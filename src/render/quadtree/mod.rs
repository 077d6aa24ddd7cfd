//! Frames of a quadtree lesson: a point quadtree's cells, points and query
//! ([`points`]), or a region quadtree of a pixel image ([`image`]).

mod image;
mod points;

use super::canvas::Canvas;
use super::layout::Layout;
use super::source::{Drawn, StepCtx};
use super::tree::{EdgeKind, Shape, TreeNode};
use crate::quadtree::{NodeId, QuadItem, QuadStep, RegionStep, QUADRANTS};
use crate::run::{ImageRun, PointsRun};
use crate::trace::{Facts, ItemSet};

/// What point quadtree frames need beyond the stack, queue and output: the
/// cells split so far (build), and for the query the cells opened, the
/// distances dequeued, the points found or dequeued, and the cells descended.
#[derive(Default)]
pub struct PointsFacts {
    split: Vec<NodeId>,
    opened: ItemSet,
    distances: Vec<f64>,
    dequeued_points: Vec<u32>,
    found: Vec<u32>,
    found_set: ItemSet,
    descended: Vec<NodeId>,
}

pub enum PointsUndo {
    Nothing,
    Split,
    Dequeue { opened: Option<u32>, point: bool },
    Found(u32),
    Descend,
}

impl PointsFacts {
    /// The nodes split so far.
    pub fn split(&self) -> &[NodeId] {
        &self.split
    }

    /// Whether the cell `code` has been taken out of the queue.
    pub fn is_opened(&self, code: u32) -> bool {
        self.opened.contains(&code)
    }

    /// The search radius: the distance of the last item dequeued.
    pub fn radius(&self) -> Option<f64> {
        self.distances.last().copied()
    }

    /// The last point dequeued: the nearest, once one is.
    pub fn nearest(&self) -> Option<u32> {
        self.dequeued_points.last().copied()
    }

    /// The points found in the range so far, in order.
    pub fn found(&self) -> &[u32] {
        &self.found
    }

    pub fn is_found(&self, point: u32) -> bool {
        self.found_set.contains(&point)
    }

    /// The cells located into so far, root first.
    pub fn descended(&self) -> &[NodeId] {
        &self.descended
    }
}

impl Facts<QuadStep> for PointsFacts {
    type Undo = PointsUndo;

    fn apply(&mut self, _: usize, step: &QuadStep) -> PointsUndo {
        match *step {
            QuadStep::Split { node, .. } => {
                self.split.push(node);
                PointsUndo::Split
            }
            QuadStep::Dequeue { item, distance } => {
                self.distances.push(distance);
                match item {
                    QuadItem::Node(n) => PointsUndo::Dequeue {
                        opened: self.opened.insert(n.0).then_some(n.0),
                        point: false,
                    },
                    QuadItem::Point(p) => {
                        self.dequeued_points.push(p);
                        PointsUndo::Dequeue {
                            opened: None,
                            point: true,
                        }
                    }
                }
            }
            QuadStep::TestPoint { point, inside: true } => {
                self.found.push(point);
                let fresh = self.found_set.insert(point);
                PointsUndo::Found(if fresh { point } else { u32::MAX })
            }
            QuadStep::Descend { node } => {
                self.descended.push(node);
                PointsUndo::Descend
            }
            _ => PointsUndo::Nothing,
        }
    }

    fn undo(&mut self, u: PointsUndo) {
        match u {
            PointsUndo::Nothing => {}
            PointsUndo::Split => {
                self.split.pop();
            }
            PointsUndo::Dequeue { opened, point } => {
                self.distances.pop();
                if let Some(n) = opened {
                    self.opened.remove(&n);
                }
                if point {
                    self.dequeued_points.pop();
                }
            }
            PointsUndo::Found(p) => {
                self.found.pop();
                if p != u32::MAX {
                    self.found_set.remove(&p);
                }
            }
            PointsUndo::Descend => {
                self.descended.pop();
            }
        }
    }
}

/// The last quadrant of a node's path: the tree shows the rest.
fn short(depth: u8, path: u32) -> String {
    if depth == 0 {
        "root".into()
    } else {
        QUADRANTS[((path >> (2 * (depth as u32 - 1))) & 3) as usize].to_string()
    }
}

/// The diagram of a quadtree of `count` nodes: each node's four children.
fn quad_shape(count: usize, node: impl Fn(NodeId) -> Option<[NodeId; 4]>) -> Shape {
    let nodes = (0..count)
        .map(|i| TreeNode {
            edge: EdgeKind::Plain,
            code: i as u32,
        })
        .collect();
    let children = |i: usize| node(NodeId(i as u32)).into_iter().flatten().map(|k| k.0 as usize);
    Shape::new(nodes, children, Some(0), false)
}

impl Drawn for PointsRun {
    type Step = QuadStep;
    type Facts = PointsFacts;
    type Memo = ();

    fn question(&self, e: crate::trace::Effect) -> &'static str {
        match e {
            crate::trace::Effect::Dequeue(_) => "Which cell or point is dequeued next?",
            crate::trace::Effect::Pop(_) => "Which cell is popped next?",
            _ => "Which cell becomes the next leaf?",
        }
    }

    fn item_name(&self, code: u32) -> String {
        points::item_name(&self.tree, &self.names, code)
    }

    /// A cell is drawn once its parent splits.
    fn shows_first(&self, step: &QuadStep, code: u32) -> bool {
        match *step {
            QuadStep::Split { node, .. } => self
                .tree
                .node(node)
                .children()
                .is_some_and(|k| k.contains(&NodeId(code))),
            _ => false,
        }
    }

    fn build(&self) -> &[QuadStep] {
        &self.build
    }

    fn query(&self) -> &[QuadStep] {
        &self.query
    }

    fn caption(&self, cx: &StepCtx<'_, Self>) -> String {
        points::caption(self, cx)
    }

    fn draw(&self, c: &mut Canvas, lay: &Layout, cx: &StepCtx<'_, Self>, hot: Option<u32>) {
        points::draw(c, lay, self, cx, hot)
    }

    fn tree_shape(&self) -> Shape {
        quad_shape(self.tree.nodes.len(), |id| self.tree.node(id).children())
    }
}

/// A region quadtree is only built: its frames are all build frames.
impl Drawn for ImageRun {
    type Step = RegionStep;
    type Facts = ();
    type Memo = ();

    fn question(&self, e: crate::trace::Effect) -> &'static str {
        match e {
            crate::trace::Effect::Pop(_) => "Which square is popped next?",
            _ => "Which square becomes the next leaf?",
        }
    }

    fn item_name(&self, code: u32) -> String {
        self.tree.node(NodeId(code)).name()
    }

    fn build(&self) -> &[RegionStep] {
        &self.steps
    }

    fn query(&self) -> &[RegionStep] {
        &[]
    }

    fn caption(&self, cx: &StepCtx<'_, Self>) -> String {
        image::caption(self, cx)
    }

    fn draw(&self, c: &mut Canvas, lay: &Layout, cx: &StepCtx<'_, Self>, hot: Option<u32>) {
        image::draw(c, lay, self, cx, hot)
    }

    fn tree_shape(&self) -> Shape {
        quad_shape(self.tree.nodes.len(), |id| self.tree.node(id).children())
    }
}
