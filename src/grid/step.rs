//! The steps of a grid walk.

use serde::Serialize;
use serde_json::{json, Value};

use crate::trace::{Effect, Mark, TraceStep};

/// How the walk got into a cell.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Stepped {
    /// The first cell.
    Start,
    /// Across a vertical wall (i changes).
    X,
    /// Across a horizontal wall (j changes).
    Y,
    /// Through a corner (both change).
    Corner,
}

/// Why the walk ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Exit {
    /// The ray never enters the grid.
    Missed,
    /// It left the bounds.
    Bounds,
    /// It reached `max_t` inside the grid.
    MaxT,
    /// The closest hit so far lies in the cell just walked: no cell beyond
    /// can hold a nearer one.
    Hit,
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(tag = "op", rename_all = "snake_case")]
pub enum GridStep {
    /// The ray is inside `cell` for `t0 <= t <= t1`.
    Visit {
        cell: [u32; 2],
        t0: f64,
        t1: f64,
        how: Stepped,
    },
    /// The walk ends at `t`.
    Exit { t: f64, why: Exit },
    /// Object `shape`, listed in the cell, is tested against the ray.
    TestShape { shape: u32, t: Option<f64> },
    /// Object `shape`, listed in the cell, was tested in an earlier cell:
    /// its mailbox says so, and it is not tested again.
    Mailbox { shape: u32 },
    /// Object `shape` is the closest hit so far, at `t`.
    Closest { shape: u32, t: f64 },
}

/// Objects' replay items: above every cell's (`j · 65536 + i` < 2^31).
pub const SHAPE_CODE: u32 = 1 << 31;

impl GridStep {
    /// The step as the trace writes it; `names` are the objects'.
    pub fn to_json(&self, names: &[String]) -> Value {
        let n = |s: &u32| names.get(*s as usize).map_or("", |s| s.as_str());
        match self {
            GridStep::TestShape { shape, t } => {
                json!({"op": "test_shape", "node": n(shape), "hit": t.is_some(), "t": t})
            }
            GridStep::Mailbox { shape } => json!({"op": "mailbox", "node": n(shape)}),
            GridStep::Closest { shape, t } => json!({"op": "closest", "node": n(shape), "t": t}),
            GridStep::Visit { cell, t0, t1, how } => json!({
                "op": "visit", "node": format!("({},{})", cell[0], cell[1]), "cell": cell, "t0": t0, "t1": t1, "via": how
            }),
            GridStep::Exit { t, why } => json!({"op": "exit", "t": t, "why": why}),
        }
    }
}

/// Replay items are cells, numbered `j · 65536 + i`.
impl TraceStep for GridStep {
    const OPS: &'static [&'static str] = &["visit", "exit", "test_shape", "mailbox", "closest"];

    fn op(&self) -> &'static str {
        match self {
            GridStep::Visit { .. } => "visit",
            GridStep::Exit { .. } => "exit",
            GridStep::TestShape { .. } => "test_shape",
            GridStep::Mailbox { .. } => "mailbox",
            GridStep::Closest { .. } => "closest",
        }
    }

    fn item(&self) -> Option<u32> {
        match self {
            GridStep::Visit { cell, .. } => Some(cell[1] * 65536 + cell[0]),
            GridStep::Exit { .. } => None,
            GridStep::TestShape { shape, .. } | GridStep::Mailbox { shape } | GridStep::Closest { shape, .. } => {
                Some(SHAPE_CODE + shape)
            }
        }
    }

    fn effect(&self) -> Effect {
        match *self {
            GridStep::Visit { cell, .. } => Effect::Emit(cell[1] * 65536 + cell[0]),
            GridStep::TestShape { shape, t } => {
                Effect::Mark(SHAPE_CODE + shape, if t.is_some() { Mark::Hit } else { Mark::Miss })
            }
            GridStep::Exit { .. } | GridStep::Mailbox { .. } | GridStep::Closest { .. } => Effect::None,
        }
    }
}
