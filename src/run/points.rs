//! A point quadtree lesson's run: the tree, and a range, nearest or locate
//! query.

use super::{bx, TraceFields, TraceWriter};
use crate::lesson::{PointScene, QueryIn};
use crate::quadtree::{Located, PointQuadtree, QuadStep};
use crate::trace::{Overflow, Recorder};
use serde_json::json;
use std::io;
use std::sync::Arc;

/// The answer to a point quadtree query.
#[derive(Clone, Debug, PartialEq)]
pub enum PointAnswer {
    Range(Vec<u32>),
    Nearest(Option<(u32, f64)>),
    Locate(Option<Located>),
}

/// The traced build and query of a point quadtree lesson.
#[derive(Clone, Debug)]
pub struct PointsRun {
    pub scene: PointScene,
    /// The tree, the names and the build, shared by the runs that differ
    /// only in the query.
    pub tree: Arc<PointQuadtree>,
    pub names: Arc<Vec<String>>,
    pub build: Arc<Vec<QuadStep>>,
    pub query: Vec<QuadStep>,
    pub answer: PointAnswer,
}

pub(super) fn run(p: &PointScene, limit: usize) -> Result<PointsRun, Overflow> {
    let pts = p.points.0.iter().map(|q| q.at.0).collect();
    let names = p.points.0.iter().map(|q| q.name.0.clone()).collect();
    let mut build = Recorder::limited(limit, 0);
    let tree = PointQuadtree::build_traced(p.bounds.0, pts, p.capacity as usize, p.max_depth, &mut build);
    ask(p, Arc::new(tree), Arc::new(names), Arc::new(build.finish()?), limit)
}

/// The run of `p` after `prev`: if only the query changed, the tree is kept
/// and only the query runs again.
pub(super) fn rerun(prev: &PointsRun, p: &PointScene, limit: usize) -> Result<PointsRun, Overflow> {
    let same = prev.scene.bounds == p.bounds
        && prev.scene.capacity == p.capacity
        && prev.scene.max_depth == p.max_depth
        && prev.scene.points == p.points
        && prev.build.len() <= limit;
    if same {
        ask(p, prev.tree.clone(), prev.names.clone(), prev.build.clone(), limit)
    } else {
        run(p, limit)
    }
}

fn ask(
    p: &PointScene,
    tree: Arc<PointQuadtree>,
    names: Arc<Vec<String>>,
    build: Arc<Vec<QuadStep>>,
    limit: usize,
) -> Result<PointsRun, Overflow> {
    let mut query = Recorder::limited(limit.saturating_sub(build.len()), 0);
    let answer = match p.query {
        QueryIn::Range(r) => PointAnswer::Range(tree.locate_in_rect_with(&r.0, &mut Vec::new(), &mut query)),
        QueryIn::Nearest(q) => {
            PointAnswer::Nearest(tree.nearest_with(q.0, p.queue, &mut Default::default(), &mut query))
        }
        QueryIn::Locate(q) => PointAnswer::Locate(tree.locate_with(q.0, &mut query)),
    };
    Ok(PointsRun {
        scene: p.clone(),
        tree,
        names,
        build,
        query: query.finish()?,
        answer,
    })
}

impl TraceFields for PointsRun {
    fn write_fields(&self, w: &mut TraceWriter<'_>) -> io::Result<()> {
        let (tree, names) = (&self.tree, &self.names);
        match &self.answer {
            PointAnswer::Range(found) => {
                let f: Vec<&str> = found.iter().map(|&p| names[p as usize].as_str()).collect();
                w.field("found", &f)?;
            }
            PointAnswer::Nearest(n) => {
                let v = n.map(|(p, d)| json!({"name": names[p as usize], "distance": d}));
                w.field("nearest", &v)?;
            }
            PointAnswer::Locate(l) => {
                let v = l.as_ref().map(|l| {
                    let node = tree.node(l.node);
                    let pts: Vec<&str> = l.points.iter().map(|&p| names[p as usize].as_str()).collect();
                    json!({"node": node.name(), "bounds": bx(&node.bounds), "points": pts})
                });
                w.field("located", &v)?;
            }
        }
        let leaves = tree.nodes.iter().filter(|n| n.is_leaf()).count();
        w.field("node_count", &tree.nodes.len())?;
        w.field("leaf_count", &leaves)?;
        w.lines(
            "steps",
            self.build.iter().chain(&self.query).map(|s| s.to_json(tree, names)),
        )
    }

    fn step_json(&self, k: usize) -> Option<serde_json::Value> {
        let mut steps = self.build.iter().chain(&self.query);
        steps.nth(k).map(|s| s.to_json(&self.tree, &self.names))
    }
}
