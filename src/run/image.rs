//! A region quadtree lesson's run: a pixel image split into square cells
//! until each cell is one colour.

use super::{pt, TraceFields, TraceWriter};
use crate::lesson::ImageIn;
use crate::quadtree::{RegionQuadtree, RegionStep};
use crate::trace::{Overflow, Recorder};
use serde_json::json;
use std::io;

/// The traced build of a region quadtree.
#[derive(Clone, Debug)]
pub struct ImageRun {
    pub tree: RegionQuadtree,
    pub steps: Vec<RegionStep>,
}

pub(super) fn run(im: &ImageIn, limit: usize) -> Result<ImageRun, Overflow> {
    let mut rec = Recorder::limited(limit, 0);
    let tree = RegionQuadtree::build_traced(im.side, im.pixels.clone(), &mut rec);
    Ok(ImageRun {
        tree,
        steps: rec.finish()?,
    })
}

impl TraceFields for ImageRun {
    fn write_fields(&self, w: &mut TraceWriter<'_>) -> io::Result<()> {
        let tree = &self.tree;
        w.lines(
            "leaves",
            tree.leaves().into_iter().map(|id| {
                let b = tree.world_box(id);
                let n = tree.node(id);
                json!({"node": n.name(), "min": pt(b.min), "max": pt(b.max), "value": if n.value() { "#" } else { "." }})
            }),
        )?;
        w.lines("steps", self.steps.iter().map(|s| s.to_json(tree)))
    }

    fn step_json(&self, k: usize) -> Option<serde_json::Value> {
        self.steps.get(k).map(|s| s.to_json(&self.tree))
    }
}
