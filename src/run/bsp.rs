//! A BSP lesson's run: the tree built from the segments, and the painter's
//! order from the eye.

use super::{pt, RunError, TraceWriter};
use crate::bsp::{BspStep, BspTree, FragId, NodeId};
use crate::geom::Segment;
use crate::lesson::BspScene;
use crate::trace::Recorder;
use serde_json::json;
use std::io;

/// The traced build and painter's traversal of a BSP lesson.
#[derive(Clone, Debug)]
pub struct BspRun {
    pub scene: BspScene,
    pub tree: BspTree,
    pub build: Vec<BspStep>,
    pub query: Vec<BspStep>,
    pub order: Vec<FragId>,
}

pub(super) fn run(b: &BspScene) -> Result<BspRun, RunError> {
    let segs = b
        .segments
        .0
        .iter()
        .map(|s| (s.name.0.clone(), Segment::new(s.a.0, s.b.0)));
    let mut build = Recorder::new();
    let tree = BspTree::build_traced(segs, b.splitter.rule(), &mut build);
    let mut seen = std::collections::HashMap::new();
    for f in &tree.frags {
        if let Some(other) = seen.insert(f.name.as_str(), f) {
            let cut = if f.parent.is_some() { f } else { other };
            return Err(RunError {
                field: "segments".into(),
                message: format!(
                    "cutting a segment makes a piece named \"{}\", which is already the name of a segment; rename it",
                    cut.name
                ),
            });
        }
    }
    let mut query = Recorder::new();
    let mut order = Vec::new();
    tree.paint_order_into(b.eye.0, b.order, &mut order, &mut Default::default(), &mut query);
    Ok(BspRun {
        scene: b.clone(),
        tree,
        build: build.steps,
        query: query.steps,
        order,
    })
}

impl BspRun {
    pub(crate) fn write_fields(&self, w: &mut TraceWriter<'_>) -> io::Result<()> {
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
}
