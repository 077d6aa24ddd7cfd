//! The steps of a BSP build and of its visibility traversal.
//!
//! Every step names its node by the splitter fragment, as the lesson output
//! does, so that a step is a few machine words.

use super::{BspTree, Class, FragId};
use crate::geom::DVec2;
use crate::trace::{Effect, Mark, TraceStep};
use serde::Serialize;
use serde_json::{json, Value};

/// Which child of its parent a subtree is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Branch {
    Root,
    Front,
    Back,
}

/// The side of a node's line that the eye is on. An eye exactly on the line
/// counts as being in front.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum EyeSide {
    Front,
    Back,
}

/// One step of a BSP build or traversal.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(tag = "op", rename_all = "snake_case")]
pub enum BspStep {
    // Build.
    /// `least_splits` weighs a candidate: its line would cut `splits` others.
    Candidate {
        frag: FragId,
        splits: u32,
    },
    /// A list of `count` segments gets a node, with `node` as its splitter.
    Split {
        node: FragId,
        parent: Option<FragId>,
        branch: Branch,
        count: u32,
    },
    /// Segment `frag` is classified against the line of `node`; `a` and `b` are
    /// the orientation values of its end points.
    Classify {
        node: FragId,
        frag: FragId,
        class: Class,
        a: f64,
        b: f64,
    },
    /// Segment `frag` spans the line of `node` and is cut at `at` into a
    /// front piece and a back piece.
    Cut {
        node: FragId,
        frag: FragId,
        front: FragId,
        back: FragId,
        at: DVec2,
    },
    /// Nothing lies on the `branch` side of `node`: that child is empty.
    Empty {
        node: FragId,
        branch: Branch,
    },

    // Traversal.
    /// The eye is on `side` of the line of `node` (orientation `value`).
    Side {
        node: FragId,
        side: EyeSide,
        value: f64,
    },
    Push {
        node: FragId,
    },
    Pop {
        node: FragId,
    },
    /// Fragment `frag`, held at `node`, is output: painted or visited.
    Emit {
        node: FragId,
        frag: FragId,
    },
}

impl BspStep {
    /// Whether the step belongs to the build rather than the traversal.
    pub fn is_build(&self) -> bool {
        matches!(
            self,
            BspStep::Candidate { .. }
                | BspStep::Split { .. }
                | BspStep::Classify { .. }
                | BspStep::Cut { .. }
                | BspStep::Empty { .. }
        )
    }

    /// The step as lesson-output JSON, with names for ids.
    pub fn to_json(&self, tree: &BspTree) -> Value {
        let n = |f: &FragId| tree.frag(*f).name.as_str();
        match self {
            BspStep::Candidate { frag, splits } => json!({"op": "candidate", "node": n(frag), "splits": splits}),
            BspStep::Split {
                node,
                parent,
                branch,
                count,
            } => {
                json!({"op": "split", "node": n(node), "parent": parent.as_ref().map(n), "branch": branch, "count": count})
            }
            BspStep::Classify {
                node,
                frag,
                class,
                a,
                b,
            } => {
                json!({"op": "classify", "node": n(node), "frag": n(frag), "class": class, "a": a, "b": b})
            }
            BspStep::Cut {
                node,
                frag,
                front,
                back,
                at,
            } => {
                json!({"op": "cut", "node": n(node), "frag": n(frag), "front": n(front), "back": n(back), "at": [at.x, at.y]})
            }
            BspStep::Empty { node, branch } => json!({"op": "empty", "node": n(node), "branch": branch}),
            BspStep::Side { node, side, value } => json!({"op": "side", "node": n(node), "side": side, "value": value}),
            BspStep::Push { node } => json!({"op": "push", "node": n(node)}),
            BspStep::Pop { node } => json!({"op": "pop", "node": n(node)}),
            BspStep::Emit { node, frag } => json!({"op": "emit", "node": n(node), "frag": n(frag)}),
        }
    }
}

/// Replay items are fragment ids: a node is its splitter.
impl TraceStep for BspStep {
    const OPS: &'static [&'static str] = &[
        "candidate",
        "split",
        "classify",
        "cut",
        "empty",
        "side",
        "push",
        "pop",
        "emit",
    ];

    fn op(&self) -> &'static str {
        match self {
            BspStep::Candidate { .. } => "candidate",
            BspStep::Split { .. } => "split",
            BspStep::Classify { .. } => "classify",
            BspStep::Cut { .. } => "cut",
            BspStep::Empty { .. } => "empty",
            BspStep::Side { .. } => "side",
            BspStep::Push { .. } => "push",
            BspStep::Pop { .. } => "pop",
            BspStep::Emit { .. } => "emit",
        }
    }

    fn item(&self) -> Option<u32> {
        Some(match *self {
            BspStep::Candidate { frag, .. } | BspStep::Classify { frag, .. } | BspStep::Cut { frag, .. } => frag.0,
            BspStep::Emit { frag, .. } => frag.0,
            BspStep::Split { node, .. }
            | BspStep::Empty { node, .. }
            | BspStep::Side { node, .. }
            | BspStep::Push { node }
            | BspStep::Pop { node } => node.0,
        })
    }

    fn effect(&self) -> Effect {
        match *self {
            BspStep::Candidate { .. } | BspStep::Empty { .. } | BspStep::Cut { .. } => Effect::None,
            BspStep::Split { node, .. } => Effect::Emit(node.0),
            BspStep::Classify { frag, .. } => Effect::Mark(frag.0, Mark::Visited),
            BspStep::Side { node, .. } => Effect::Mark(node.0, Mark::Visited),
            BspStep::Push { node } => Effect::Push(node.0),
            BspStep::Pop { node } => Effect::Pop(node.0),
            BspStep::Emit { frag, .. } => Effect::Emit(frag.0),
        }
    }
}
