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

impl BspTree {
    /// The fragments in visibility order from `eye`.
    pub fn paint_order(&self, eye: DVec2, order: Order) -> Vec<FragId> {
        let mut out = Vec::with_capacity(self.frags.len());
        self.paint_order_into(eye, order, &mut out, &mut Vec::new(), &mut NoTrace);
        out
    }

    /// The traversal itself, reporting each side test, push, pop and emit.
    /// `out` receives the order; `stack` is working space, reusable across
    /// calls.
    pub fn paint_order_into<T: Tracer<BspStep>>(
        &self,
        eye: DVec2,
        order: Order,
        out: &mut Vec<FragId>,
        stack: &mut Vec<(NodeId, bool)>,
        t: &mut T,
    ) {
        out.clear();
        stack.clear();
        let far_first = order == Order::BackToFront;
        let mut cur = self.root;
        loop {
            while let Some(id) = cur {
                let node = self.node(id);
                let line = self.line(id);
                let value = orient(line.a, line.b, eye);
                let eye_front = value >= 0.0;
                if T::ENABLED {
                    let splitter = self.splitter(id);
                    t.step(BspStep::Side {
                        node: splitter,
                        side: if eye_front { EyeSide::Front } else { EyeSide::Back },
                        value,
                    });
                    t.step(BspStep::Push { node: splitter });
                }
                stack.push((id, eye_front));
                // Back to front: go first to the side the eye is not on.
                cur = if eye_front == far_first { node.back } else { node.front };
            }
            let Some((id, eye_front)) = stack.pop() else {
                break;
            };
            let frags = self.node_frags(id);
            let splitter = frags[0];
            t.step(BspStep::Pop { node: splitter });
            let mut emit = |f: FragId| {
                out.push(f);
                t.step(BspStep::Emit {
                    node: splitter,
                    frag: f,
                });
            };
            if far_first {
                frags.iter().copied().for_each(&mut emit);
            } else {
                frags.iter().rev().copied().for_each(&mut emit);
            }
            let node = self.node(id);
            cur = if eye_front == far_first { node.front } else { node.back };
        }
    }
}
