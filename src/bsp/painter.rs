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

/// A node as the traversal sees it, in one array shared by every eye. Nodes
/// are numbered in preorder (a node, its front subtree, its back subtree), so
/// a walk mostly reads forward. Index `nodes.len()` is "no node": its
/// children are itself, so the walk can read past a missing child without
/// asking first.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(super) struct Walk {
    /// Front, back.
    kids: [u32; 2],
    /// The splitter's fragment: what a node with nothing collinear saves.
    first: u32,
    /// How many fragments lie on its line besides the splitter.
    rest: u32,
}

// What the traversal reads at each node: 16 bytes (see docs/architecture.md).
const _: () = assert!(std::mem::size_of::<Walk>() == 16);

/// Working space for [`BspTree::paint_order_into`], reusable across calls.
#[derive(Clone, Debug, Default)]
pub struct PaintScratch {
    /// (node, its near side); entry 0 is a sentinel.
    stack: Vec<(u32, u32)>,
    /// For every node, whether the eye's far side of its line is its back.
    sides: Vec<u8>,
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
                first: self.node_frags[n.frags_start as usize].0,
                rest: n.frags_len - 1,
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

    /// The eye's side of every node's line, in one pass over the lines (a
    /// loop the compiler runs several lines at a time): for each node, 1 if
    /// its far side is its back (the eye is in front, or on the line) for
    /// `BackToFront`, and the other way round for `FrontToBack`. One more
    /// entry, for "no node", ends the list.
    pub fn eye_sides_into(&self, eye: DVec2, order: Order, sides: &mut Vec<u8>) {
        let far_first = (order == Order::BackToFront) as u8;
        sides.clear();
        sides.extend(
            self.node_lines
                .iter()
                .map(|l| ((orient(l.a, l.b, eye) >= 0.0) as u8) ^ far_first ^ 1),
        );
        sides.push(0);
    }

    /// The traversal itself, reporting each side test, push, pop and emit.
    /// `out` receives the order.
    pub fn paint_order_into<T: Tracer<BspStep>>(
        &self,
        eye: DVec2,
        order: Order,
        out: &mut Vec<FragId>,
        scratch: &mut PaintScratch,
        t: &mut T,
    ) {
        let mut sides = std::mem::take(&mut scratch.sides);
        self.eye_sides_into(eye, order, &mut sides);
        self.paint_order_by_sides(eye, order, &sides, out, scratch, t);
        scratch.sides = sides;
    }

    /// The depth-first walk, given the eye's side of every line
    /// ([`BspTree::eye_sides_into`]); `eye` is read only for the trace.
    ///
    /// Each turn of the loop does one of the slides' moves: at a node, push
    /// it and go to its far side; at no node, pop, save the popped node's
    /// segments, and go to its near side. A node with nothing on its far
    /// side is pushed and popped in the same turn, as the trace shows. Which
    /// move is a coin toss for the CPU, so the next node, the stack and the
    /// output are worked out for every move and the right one kept: there
    /// is no branch to guess.
    pub fn paint_order_by_sides<T: Tracer<BspStep>>(
        &self,
        eye: DVec2,
        order: Order,
        sides: &[u8],
        out: &mut Vec<FragId>,
        scratch: &mut PaintScratch,
        t: &mut T,
    ) {
        let none = self.nodes.len() as u32;
        assert_eq!(sides.len(), self.walk.len(), "one side per node, and one for no node");
        let far_first = order == Order::BackToFront;
        let stack = &mut scratch.stack;
        stack.clear();
        stack.resize(self.height as usize + 2, (none, none));
        // One spare slot: a turn that pushes also writes a fragment it drops.
        out.clear();
        out.resize(self.node_frags.len() + 1, FragId(0));
        let (mut cur, mut sp, mut op) = (self.root.map_or(none, |r| r.0), 1usize, 0usize);
        // Plain slices, so that the loop keeps them in registers.
        let (stack, out_s, walk) = (&mut stack[..], &mut out[..], &self.walk[..]);
        loop {
            let at_node = cur != none;
            if !at_node & (sp == 1) {
                break;
            }
            let w = walk[cur as usize];
            let [front, back] = w.kids;
            let back_far = sides[cur as usize] != 0;
            let far = if back_far { back } else { front };
            let near = if back_far { front } else { back };
            // At a node with a far side: push. At one without: push and pop
            // at once, saving it. At no node: pop and save the top.
            let push = at_node & (far != none);
            let (top, up) = stack[sp - 1];
            stack[sp] = (cur, near);
            let saved = if at_node { cur } else { top };
            let sw = walk[saved as usize];
            out_s[op] = FragId(sw.first);
            if T::ENABLED {
                self.trace_turn(eye, cur, at_node, push, &w, &sw, t);
            }
            if !push & (sw.rest != 0) {
                op = self.save_collinear(saved, far_first, op, out_s, t);
            }
            op += !push as usize;
            let next = if at_node { near } else { up };
            cur = if push { far } else { next };
            sp = (sp + push as usize) - (!at_node as usize);
        }
        out.truncate(op);
    }

    /// The steps of one turn of the walk: the side test and push at a node,
    /// and the pop and save of the node that is done.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn trace_turn<T: Tracer<BspStep>>(
        &self,
        eye: DVec2,
        cur: u32,
        at_node: bool,
        push: bool,
        w: &Walk,
        sw: &Walk,
        t: &mut T,
    ) {
        if at_node {
            let l = self.node_lines[cur as usize];
            let value = orient(l.a, l.b, eye);
            let side = if value >= 0.0 { EyeSide::Front } else { EyeSide::Back };
            let splitter = FragId(w.first);
            t.step(BspStep::Side {
                node: splitter,
                side,
                value,
            });
            t.step(BspStep::Push { node: splitter });
        }
        if !push {
            let splitter = FragId(sw.first);
            t.step(BspStep::Pop { node: splitter });
            if sw.rest == 0 {
                t.step(BspStep::Emit {
                    node: splitter,
                    frag: splitter,
                });
            }
        }
    }

    /// Saves all of a node's fragments when it holds more than its splitter
    /// (rare): the splitter first, or last from front to back. Returns the
    /// output position of the last.
    #[cold]
    fn save_collinear<T: Tracer<BspStep>>(
        &self,
        node: u32,
        far_first: bool,
        op: usize,
        out: &mut [FragId],
        t: &mut T,
    ) -> usize {
        let frags = self.node_frags(NodeId(node));
        let k = frags.len();
        for i in 0..k {
            let f = if far_first { frags[i] } else { frags[k - 1 - i] };
            out[op + i] = f;
            t.step(BspStep::Emit {
                node: frags[0],
                frag: f,
            });
        }
        op + k - 1
    }
}
