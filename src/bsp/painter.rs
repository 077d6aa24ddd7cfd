//! The visibility traversal from an eye point, as the slides run it: a
//! depth-first search with an explicit stack, saving nodes in the order they
//! are popped. Each node is pushed on the way down to its far side; when the
//! far side is done it is popped, its segments are saved, and only then is its
//! near side traversed ("remember to pop before traversing children").

use super::{BspStep, BspTree, EyeSide, FragId, NodeId};
use crate::geom::{orient, DVec2};
use crate::trace::{NoTrace, Tracer};
use serde::{Deserialize, Serialize};

/// The direction of a visibility traversal.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Order {
    /// The painter's order: farthest first, so nearer segments paint over.
    #[default]
    BackToFront,
    /// Nearest first: the exact reverse of the painter's order.
    FrontToBack,
}

/// A node as the traversal sees it. Index `nodes.len()` is "no node": its
/// children are itself, so the walk can read past a missing child without
/// asking first.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(super) struct Walk {
    /// Front, back.
    kids: [u32; 2],
    frags_start: u32,
    frags_len: u32,
}

// What the traversal reads at each node: 16 bytes (see docs/architecture.md).
const _: () = assert!(std::mem::size_of::<Walk>() == 16);

/// Working space for [`BspTree::paint_order_into`], reusable across calls.
#[derive(Clone, Debug, Default)]
pub struct PaintScratch {
    /// (node, its near side); entry 0 is a sentinel.
    stack: Vec<(u32, u32)>,
    /// The eye's side value for every node's line, for the trace.
    sides: Vec<f64>,
    /// Every node's far and near child for this eye.
    next: Vec<[u32; 2]>,
}

impl BspTree {
    /// Packs the traversal's copy of the nodes, once built.
    pub(super) fn pack_walk(&mut self) {
        (self.walk, self.height) = self.walk_copy();
    }

    /// The walk array and the height, from the nodes.
    pub(super) fn walk_copy(&self) -> (Vec<Walk>, u32) {
        let none = self.nodes.len() as u32;
        let kid = |k: Option<NodeId>| k.map_or(none, |k| k.0);
        let walk = self
            .nodes
            .iter()
            .map(|n| Walk {
                kids: [kid(n.front), kid(n.back)],
                frags_start: n.frags_start,
                frags_len: n.frags_len,
            })
            .chain([Walk {
                kids: [none, none],
                ..Walk::default()
            }])
            .collect();
        (walk, self.nodes.iter().map(|n| n.depth + 1).max().unwrap_or(0))
    }

    /// The fragments in visibility order from `eye`.
    pub fn paint_order(&self, eye: DVec2, order: Order) -> Vec<FragId> {
        let mut out = Vec::new();
        self.paint_order_into(eye, order, &mut out, &mut PaintScratch::default(), &mut NoTrace);
        out
    }

    /// The traversal itself, reporting each side test, push, pop and emit.
    /// `out` receives the order.
    ///
    /// Each turn of the loop does one of the slides' two moves: at a node,
    /// push it and go to its far side; at no node, pop, save the popped node's
    /// segments, and go to its near side. Which move is a coin toss for the
    /// CPU, so both are worked out and the right one kept (no branch to
    /// guess); the eye's side of every line is found first, in one pass.
    pub fn paint_order_into<T: Tracer<BspStep>>(
        &self,
        eye: DVec2,
        order: Order,
        out: &mut Vec<FragId>,
        scratch: &mut PaintScratch,
        t: &mut T,
    ) {
        let PaintScratch { stack, sides, next } = scratch;
        let none = self.nodes.len() as u32;
        // Back to front: far side first. kids[0] is the front, so for an eye in
        // front the far side is kids[1].
        let far_first = order == Order::BackToFront;
        sides.clear();
        next.clear();
        for (l, w) in self.node_lines.iter().zip(&self.walk) {
            let v = orient(l.a, l.b, eye);
            if T::ENABLED {
                sides.push(v);
            }
            let [front, back] = w.kids;
            next.push(if (v >= 0.0) == far_first {
                [back, front]
            } else {
                [front, back]
            });
        }
        next.push([none, none]);
        stack.clear();
        stack.resize(self.height as usize + 2, (none, none));
        // One spare slot: a turn that pushes also writes a fragment it drops.
        out.clear();
        out.resize(self.node_frags.len() + 1, FragId(0));
        let (mut cur, mut sp, mut op) = (self.root.map_or(none, |r| r.0), 1usize, 0usize);
        // Plain slices, so that the loop keeps them in registers.
        let (stack, out_s, next, walk, node_frags) = (
            &mut stack[..],
            &mut out[..],
            &next[..],
            &self.walk[..],
            &self.node_frags[..],
        );
        loop {
            let at_node = cur != none;
            if !at_node & (sp == 1) {
                break;
            }
            let [far, near] = next[cur as usize];
            stack[sp] = (cur, near);
            let (top, up) = stack[sp - 1];
            let w = walk[top as usize];
            let first = if far_first { 0 } else { w.frags_len.saturating_sub(1) };
            out_s[op] = node_frags[(w.frags_start + first) as usize];
            if T::ENABLED {
                if at_node {
                    let splitter = node_frags[walk[cur as usize].frags_start as usize];
                    let value = sides[cur as usize];
                    let side = if value >= 0.0 { EyeSide::Front } else { EyeSide::Back };
                    t.step(BspStep::Side {
                        node: splitter,
                        side,
                        value,
                    });
                    t.step(BspStep::Push { node: splitter });
                } else {
                    let splitter = node_frags[w.frags_start as usize];
                    t.step(BspStep::Pop { node: splitter });
                    t.step(BspStep::Emit {
                        node: splitter,
                        frag: out_s[op],
                    });
                }
            }
            if !at_node & (w.frags_len > 1) {
                // The rest of the collinear fragments (rare).
                let frags = &node_frags[w.frags_start as usize..(w.frags_start + w.frags_len) as usize];
                let n = frags.len();
                for k in 1..n {
                    let f = if far_first { frags[k] } else { frags[n - 1 - k] };
                    op += 1;
                    out_s[op] = f;
                    t.step(BspStep::Emit {
                        node: frags[0],
                        frag: f,
                    });
                }
            }
            op += !at_node as usize;
            cur = if at_node { far } else { up };
            sp = if at_node { sp + 1 } else { sp - 1 };
        }
        out.truncate(op);
    }
}
