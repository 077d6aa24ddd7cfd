//! The steps of a grid walk.

use serde::Serialize;
use serde_json::{json, Value};

use crate::trace::{Effect, TraceStep};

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
}

impl GridStep {
    pub fn to_json(&self) -> Value {
        match self {
            GridStep::Visit { cell, t0, t1, how } => json!({
                "op": "visit", "node": format!("({},{})", cell[0], cell[1]), "cell": cell, "t0": t0, "t1": t1, "via": how
            }),
            GridStep::Exit { t, why } => json!({"op": "exit", "t": t, "why": why}),
        }
    }
}

/// Replay items are cells, numbered `j · 65536 + i`.
impl TraceStep for GridStep {
    const OPS: &'static [&'static str] = &["visit", "exit"];

    fn op(&self) -> &'static str {
        match self {
            GridStep::Visit { .. } => "visit",
            GridStep::Exit { .. } => "exit",
        }
    }

    fn item(&self) -> Option<u32> {
        match self {
            GridStep::Visit { cell, .. } => Some(cell[1] * 65536 + cell[0]),
            GridStep::Exit { .. } => None,
        }
    }

    fn effect(&self) -> Effect {
        match self {
            GridStep::Visit { cell, .. } => Effect::Emit(cell[1] * 65536 + cell[0]),
            GridStep::Exit { .. } => Effect::None,
        }
    }
}
