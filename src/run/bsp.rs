//! A BSP lesson's run: the tree built from the segments, and the painter's
//! order from the eye.

use super::{pt, rerun_from, Budget, Outcome, Runs, TooBig, TraceFields, TraceWriter};
use crate::bsp::{BspStep, BspTree, FragId, NodeId};
use crate::geom::Segment;
use crate::lesson::BspScene;
use crate::trace::{Overflow, Recorder};
use serde_json::json;
use std::io;
use std::sync::Arc;

/// The traced build and painter's traversal of a BSP lesson.
#[derive(Clone, Debug)]
pub struct BspRun {
    pub scene: BspScene,
    /// The tree and its build, shared by the runs that differ only in the
    /// eye or the order.
    pub tree: Arc<BspTree>,
    pub build: Arc<Vec<BspStep>>,
    pub query: Vec<BspStep>,
    pub order: Vec<FragId>,
}

/// Runs a lesson's BSP scene. Its segments' names never clash with the
/// names of cut pieces: the lesson's own check refuses such a scene.
fn run(b: &BspScene, limit: usize) -> Result<BspRun, Overflow> {
    run_sized(b, limit, (0, 0))
}

/// [`run`], with room for about `steps` (build, query) steps.
fn run_sized(b: &BspScene, limit: usize, steps: (usize, usize)) -> Result<BspRun, Overflow> {
    let segs = b
        .segments
        .0
        .iter()
        .map(|s| (s.name.0.clone(), Segment::new(s.a.0, s.b.0)));
    let mut build = Recorder::limited(limit, steps.0);
    let tree = BspTree::build_traced(segs, b.splitter.rule(), &mut build);
    paint(b, Arc::new(tree), Arc::new(build.finish()?), limit, steps.1)
}

/// The painter's traversal of a built tree.
fn paint(
    b: &BspScene,
    tree: Arc<BspTree>,
    build: Arc<Vec<BspStep>>,
    limit: usize,
    steps: usize,
) -> Result<BspRun, Overflow> {
    let mut query = Recorder::limited(limit.saturating_sub(build.len()), steps);
    let mut order = Vec::new();
    tree.paint_order_into(b.eye.0, b.order, &mut order, &mut Default::default(), &mut query);
    Ok(BspRun {
        scene: b.clone(),
        tree,
        build,
        query: query.finish()?,
        order,
    })
}

/// The run of `b` after `prev`: if only the eye or the order changed, the
/// tree is kept and only the traversal runs again. An edit changes the
/// step counts little, so the recorders start with the room `prev` needed.
fn rerun(prev: &BspRun, b: &BspScene, limit: usize) -> Result<BspRun, Overflow> {
    if prev.scene.segments == b.segments && prev.scene.splitter == b.splitter && prev.build.len() <= limit {
        paint(b, prev.tree.clone(), prev.build.clone(), limit, prev.query.len())
    } else {
        run_sized(b, limit, (prev.build.len(), prev.query.len()))
    }
}

impl Runs for BspScene {
    fn size(&self) -> (&'static str, String) {
        ("segments", format!("{} segments", self.segments.0.len()))
    }

    /// `least_splits` tests every segment against every other at each node:
    /// its cost is known from the scene's size alone.
    fn check_size(&self, budget: Budget) -> Result<(), TooBig> {
        let n = self.segments.0.len();
        let tests = n.saturating_mul(n);
        if self.splitter.rule == crate::lesson::RuleName::LeastSplits && tests > budget.max_steps {
            return Err(TooBig {
                field: "splitter",
                message: format!(
                    "least_splits tests every segment against every other at each node: {n} segments need over {tests} tests, and the limit is {}; split by `first` or `random`, use at most {} segments, or raise the limit with --max-steps",
                    budget.max_steps,
                    (budget.max_steps as f64).sqrt() as usize
                ),
            });
        }
        Ok(())
    }

    fn run(&self, limit: usize) -> Result<Outcome, Overflow> {
        run(self, limit).map(Outcome::new)
    }

    fn rerun(&self, prev: &Outcome, limit: usize) -> Result<Outcome, Overflow> {
        rerun_from(prev, |p| rerun(p, self, limit), || run(self, limit))
    }
}

impl TraceFields for BspRun {
    fn write_fields(&self, w: &mut TraceWriter<'_>) -> io::Result<()> {
        let tree = &self.tree;
        w.lines(
            "fragments",
            tree.final_fragments().map(|f| {
                let fr = tree.frag(f);
                json!({"name": fr.name, "a": pt(fr.seg.a), "b": pt(fr.seg.b)})
            }),
        )?;
        let names: Vec<&str> = self.order.iter().map(|&f| tree.frag(f).name.as_str()).collect();
        w.field("order", &names)?;
        w.lines(
            "nodes",
            (0..tree.nodes.len() as u32).map(|i| {
                let id = NodeId(i);
                let n = tree.node(id);
                let name = |c: Option<NodeId>| c.map(|c| tree.node_name(c).to_string());
                let held: Vec<&str> = tree
                    .node_frags(id)
                    .iter()
                    .map(|&f| tree.frag(f).name.as_str())
                    .collect();
                json!({"node": tree.node_name(id), "segments": held, "front": name(n.front), "back": name(n.back)})
            }),
        )?;
        w.lines("steps", self.build.iter().chain(&self.query).map(|s| s.to_json(tree)))
    }

    fn step_json(&self, k: usize) -> Option<serde_json::Value> {
        let mut steps = self.build.iter().chain(&self.query);
        steps.nth(k).map(|s| s.to_json(&self.tree))
    }
}
