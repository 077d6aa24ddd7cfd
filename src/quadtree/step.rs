//! The steps of quadtree builds and queries.

use super::{NodeId, PointQuadtree, RegionQuadtree};
use crate::trace::{Effect, Mark, TraceStep};
use serde::Serialize;
use serde_json::{json, Value};

/// An entry of the nearest-neighbour queue: a cell or a point.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum QuadItem {
    Node(NodeId),
    Point(u32),
}

/// Replay items: nodes as themselves, points with the top bit set.
pub const POINT_ITEM: u32 = 1 << 31;

impl QuadItem {
    fn code(self) -> u32 {
        match self {
            QuadItem::Node(n) => n.0,
            QuadItem::Point(p) => p | POINT_ITEM,
        }
    }
}

/// One step of a point quadtree build or query.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(tag = "op", rename_all = "snake_case")]
pub enum QuadStep {
    // Build.
    /// `node` holds `count` points, more than it may: it splits in four.
    Split {
        node: NodeId,
        count: u32,
    },
    /// `node` keeps its `count` points as a leaf.
    Leaf {
        node: NodeId,
        count: u32,
    },

    // Range query and location.
    Push {
        node: NodeId,
    },
    Pop {
        node: NodeId,
    },
    /// Does `node`'s cell overlap the query (or hold the query point)?
    TestCell {
        node: NodeId,
        hit: bool,
    },
    /// Is point `point` inside the query rectangle?
    TestPoint {
        point: u32,
        inside: bool,
    },
    /// Location steps into the quadrant `node`.
    Descend {
        node: NodeId,
    },

    // Nearest neighbour.
    Enqueue {
        item: QuadItem,
        distance: f64,
    },
    Dequeue {
        item: QuadItem,
        distance: f64,
    },
    /// With `NearestQueue::Contenders`: the query point lies in `leaf`, whose
    /// nearest point `point`, at `distance`, bounds the search from the start.
    Seed {
        leaf: NodeId,
        point: u32,
        distance: f64,
    },
    /// With `NearestQueue::Contenders`: `item`, at `distance`, ranks after
    /// the best point queued, so it is never queued.
    Skip {
        item: QuadItem,
        distance: f64,
    },
}

impl QuadStep {
    pub fn is_build(&self) -> bool {
        matches!(self, QuadStep::Split { .. } | QuadStep::Leaf { .. })
    }

    /// As lesson JSON. `names` are the points' names.
    pub fn to_json(&self, tree: &PointQuadtree, names: &[String]) -> Value {
        let n = |id: &NodeId| tree.node(*id).name();
        let item = |v: &mut Value, i: &QuadItem| match i {
            QuadItem::Node(id) => v["node"] = json!(n(id)),
            QuadItem::Point(p) => v["point"] = json!(names[*p as usize]),
        };
        match self {
            QuadStep::Split { node, count } => json!({"op": "split", "node": n(node), "count": count}),
            QuadStep::Leaf { node, count } => json!({"op": "leaf", "node": n(node), "count": count}),
            QuadStep::Push { node } => json!({"op": "push", "node": n(node)}),
            QuadStep::Pop { node } => json!({"op": "pop", "node": n(node)}),
            QuadStep::TestCell { node, hit } => json!({"op": "test_cell", "node": n(node), "hit": hit}),
            QuadStep::TestPoint { point, inside } => {
                json!({"op": "test_point", "point": names[*point as usize], "inside": inside})
            }
            QuadStep::Descend { node } => json!({"op": "descend", "node": n(node)}),
            QuadStep::Enqueue { item: i, distance } => {
                let mut v = json!({"op": "enqueue"});
                item(&mut v, i);
                v["distance"] = json!(distance);
                v
            }
            QuadStep::Dequeue { item: i, distance } => {
                let mut v = json!({"op": "dequeue"});
                item(&mut v, i);
                v["distance"] = json!(distance);
                v
            }
            QuadStep::Seed { leaf, point, distance } => {
                json!({"op": "seed", "node": n(leaf), "point": names[*point as usize], "distance": distance})
            }
            QuadStep::Skip { item: i, distance } => {
                let mut v = json!({"op": "skip"});
                item(&mut v, i);
                v["distance"] = json!(distance);
                v
            }
        }
    }
}

impl TraceStep for QuadStep {
    const OPS: &'static [&'static str] = &[
        "split",
        "leaf",
        "push",
        "pop",
        "test_cell",
        "test_point",
        "descend",
        "enqueue",
        "dequeue",
        "seed",
        "skip",
    ];

    fn op(&self) -> &'static str {
        match self {
            QuadStep::Split { .. } => "split",
            QuadStep::Leaf { .. } => "leaf",
            QuadStep::Push { .. } => "push",
            QuadStep::Pop { .. } => "pop",
            QuadStep::TestCell { .. } => "test_cell",
            QuadStep::TestPoint { .. } => "test_point",
            QuadStep::Descend { .. } => "descend",
            QuadStep::Enqueue { .. } => "enqueue",
            QuadStep::Dequeue { .. } => "dequeue",
            QuadStep::Seed { .. } => "seed",
            QuadStep::Skip { .. } => "skip",
        }
    }

    fn item(&self) -> Option<u32> {
        Some(match *self {
            QuadStep::Split { node, .. }
            | QuadStep::Leaf { node, .. }
            | QuadStep::Push { node }
            | QuadStep::Pop { node }
            | QuadStep::TestCell { node, .. }
            | QuadStep::Descend { node } => node.0,
            QuadStep::TestPoint { point, .. } | QuadStep::Seed { point, .. } => point | POINT_ITEM,
            QuadStep::Enqueue { item, .. } | QuadStep::Dequeue { item, .. } | QuadStep::Skip { item, .. } => {
                item.code()
            }
        })
    }

    fn effect(&self) -> Effect {
        match *self {
            QuadStep::Split { node, .. } => Effect::Mark(node.0, Mark::Visited),
            QuadStep::Leaf { node, .. } => Effect::Emit(node.0),
            QuadStep::Push { node } => Effect::Push(node.0),
            QuadStep::Pop { node } => Effect::Pop(node.0),
            QuadStep::TestCell { node, hit } => Effect::Mark(node.0, if hit { Mark::Hit } else { Mark::Miss }),
            QuadStep::TestPoint { point, inside: true } => Effect::Emit(point | POINT_ITEM),
            QuadStep::TestPoint { point, inside: false } => Effect::Mark(point | POINT_ITEM, Mark::Miss),
            QuadStep::Descend { node } => Effect::Mark(node.0, Mark::Visited),
            QuadStep::Enqueue { item, distance } => Effect::Enqueue(item.code(), distance),
            QuadStep::Dequeue { item, .. } => Effect::Dequeue(item.code()),
            QuadStep::Seed { .. } => Effect::None,
            QuadStep::Skip { item, .. } => Effect::Mark(item.code(), Mark::Miss),
        }
    }
}

/// One step of a region quadtree build.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(tag = "op", rename_all = "snake_case")]
pub enum RegionStep {
    Push {
        node: NodeId,
    },
    Pop {
        node: NodeId,
    },
    /// `filled` of the square's `total` pixels are set.
    Count {
        node: NodeId,
        filled: u32,
        total: u32,
    },
    /// Not uniform: split into four quadrants.
    Split {
        node: NodeId,
    },
    /// Uniform: a leaf of one colour.
    Leaf {
        node: NodeId,
        value: bool,
    },
}

impl RegionStep {
    pub fn to_json(&self, tree: &RegionQuadtree) -> Value {
        let n = |id: &NodeId| tree.node(*id).name();
        match self {
            RegionStep::Push { node } => json!({"op": "push", "node": n(node)}),
            RegionStep::Pop { node } => json!({"op": "pop", "node": n(node)}),
            RegionStep::Count { node, filled, total } => {
                json!({"op": "count", "node": n(node), "filled": filled, "total": total})
            }
            RegionStep::Split { node } => json!({"op": "split", "node": n(node)}),
            RegionStep::Leaf { node, value } => {
                json!({"op": "leaf", "node": n(node), "value": if *value { "#" } else { "." }})
            }
        }
    }
}

impl TraceStep for RegionStep {
    const OPS: &'static [&'static str] = &["push", "pop", "count", "split", "leaf"];

    fn op(&self) -> &'static str {
        match self {
            RegionStep::Push { .. } => "push",
            RegionStep::Pop { .. } => "pop",
            RegionStep::Count { .. } => "count",
            RegionStep::Split { .. } => "split",
            RegionStep::Leaf { .. } => "leaf",
        }
    }

    fn item(&self) -> Option<u32> {
        Some(match *self {
            RegionStep::Push { node }
            | RegionStep::Pop { node }
            | RegionStep::Count { node, .. }
            | RegionStep::Split { node }
            | RegionStep::Leaf { node, .. } => node.0,
        })
    }

    fn effect(&self) -> Effect {
        match *self {
            RegionStep::Push { node } => Effect::Push(node.0),
            RegionStep::Pop { node } => Effect::Pop(node.0),
            RegionStep::Count { node, .. } => Effect::Mark(node.0, Mark::Visited),
            RegionStep::Split { node } => Effect::Mark(node.0, Mark::Miss),
            RegionStep::Leaf { node, .. } => Effect::Emit(node.0),
        }
    }
}
