//! An AABB lesson that asks which shapes collide: the tree, built as for a
//! ray, descended against itself.

use super::{bx, TraceFields, TraceWriter};
use crate::aabb::{AabbStep, AabbTree, CollideStats, NodeId, ShapeId};
use crate::geom::Aabb;
use crate::lesson::AabbScene;
use crate::trace::{Overflow, Recorder};
use serde_json::json;
use std::io;
use std::sync::Arc;

/// The tree and the traced descent of a collide lesson.
#[derive(Clone, Debug)]
pub struct CollideRun {
    pub scene: AabbScene,
    pub tree: Arc<AabbTree>,
    /// The build's steps, for the trace (the frames start from the built
    /// tree: its build is the median-split lesson's).
    pub build: Vec<AabbStep>,
    pub query: Vec<AabbStep>,
    /// Every node's world box by the lesson's method.
    pub boxes: Vec<Aabb>,
    pub pairs: Vec<(ShapeId, ShapeId)>,
    pub stats: CollideStats,
    /// The pair each pushed code names, by `code - nodes.len()`.
    pub pair_of: Vec<(NodeId, NodeId)>,
}

pub(super) fn run(a: &AabbScene, limit: usize) -> Result<CollideRun, Overflow> {
    let (tree, build) = super::aabb::build_tree(a, limit)?;
    let boxes = tree.world_boxes(a.boxes);
    let mut rec = Recorder::limited(limit.saturating_sub(build.len()), 0);
    let (pairs, stats) = tree.collide_pairs(&boxes, &mut rec);
    let query = rec.finish().map_err(|_| Overflow { limit })?;
    let pair_of = query
        .iter()
        .filter_map(|s| match *s {
            AabbStep::PushPair { a, b, .. } => Some((a, b)),
            _ => None,
        })
        .collect();
    Ok(CollideRun {
        scene: a.clone(),
        tree: Arc::new(tree),
        build,
        query,
        boxes,
        pairs,
        stats,
        pair_of,
    })
}

impl CollideRun {
    /// The pair a replay item names, for a pair's code.
    pub fn pair(&self, code: u32) -> Option<(NodeId, NodeId)> {
        let k = (code as usize).checked_sub(self.tree.nodes.len())?;
        self.pair_of.get(k).copied()
    }

    /// The pairs of objects the loop over every pair would test.
    pub fn brute_force_pair_tests(&self) -> u64 {
        let n = self.tree.shapes.len() as u64;
        n * n.saturating_sub(1) / 2
    }

    fn shape_name(&self, s: ShapeId) -> &str {
        self.tree.name(self.tree.shape(s).node)
    }
}

impl TraceFields for CollideRun {
    fn write_fields(&self, w: &mut TraceWriter<'_>) -> io::Result<()> {
        let pairs: Vec<[&str; 2]> = self
            .pairs
            .iter()
            .map(|&(a, b)| [self.shape_name(a), self.shape_name(b)])
            .collect();
        w.field("pairs", &pairs)?;
        w.field("box_pair_tests", &self.stats.box_pair_tests)?;
        w.field("shape_pair_tests", &self.stats.shape_pair_tests)?;
        w.field("brute_force_pair_tests", &self.brute_force_pair_tests())?;
        let tree = &self.tree;
        w.lines(
            "nodes",
            (0..tree.nodes.len() as u32).map(|i| {
                let id = NodeId(i);
                let kids: Vec<&str> = tree.children(id).iter().map(|&c| tree.name(c)).collect();
                json!({"node": tree.name(id), "children": kids, "world_box": bx(&self.boxes[i as usize])})
            }),
        )?;
        w.lines(
            "steps",
            self.build.iter().chain(&self.query).map(|s| self.step_value(s)),
        )
    }

    fn step_json(&self, k: usize) -> Option<serde_json::Value> {
        self.build.iter().chain(&self.query).nth(k).map(|s| self.step_value(s))
    }
}

impl CollideRun {
    fn step_value(&self, s: &AabbStep) -> serde_json::Value {
        s.to_json(&self.tree, None)
    }
}
