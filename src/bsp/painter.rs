//! The visibility traversal from an eye point, as the slides run it: a
//! depth-first search with an explicit stack, saving nodes in the order they
//! are popped. Each node is pushed on the way down to its far side; when the
//! far side is done it is popped, its segments are saved, and only then is its
//! near side traversed ("remember to pop before traversing children").
//!
//! The walk's order needs no stack to be worked out, though. A node is saved
//! after everything on its far side and before everything on its near side,
//! so its place in the order is where its subtree starts plus the number of
//! fragments on its far side. Its far subtree starts where it starts, and its
//! near subtree just after its own fragments. Going through the nodes parent
//! before child, each node's place follows from its parent's in a few
//! additions, with no branch and no pointer to chase. The steps of the walk
//! (each push, pop and save) are placed the same way, so a traced run gives
//! the slides' steps one by one, in the slides' order.

use super::{BspStep, BspTree, EyeSide, FragId};
use crate::geom::{orient, DVec2, Segment};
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

/// A node as the traversal sees it, in one array shared by every eye, in
/// the nodes' order (a parent before its children). Index `nodes.len()` is
/// "no node": a missing child points there, so a place written for it lands
/// in a spare slot.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(super) struct Walk {
    /// Front, back.
    kids: [u32; 2],
    /// How many fragments the front and the back subtrees hold.
    below: [u32; 2],
    /// The splitter's fragment: what a node with nothing collinear saves.
    first: u32,
    /// How many fragments lie on its line besides the splitter.
    rest: u32,
}

/// Every node's splitting line, coordinate by coordinate: four arrays, not
/// one of segments, so that the side pass tests several lines at a time.
#[derive(Clone, Debug, Default, PartialEq)]
pub(super) struct Lines {
    ax: Vec<f64>,
    ay: Vec<f64>,
    bx: Vec<f64>,
    by: Vec<f64>,
}

impl Lines {
    pub(super) fn reserve(&mut self, n: usize) {
        for v in [&mut self.ax, &mut self.ay, &mut self.bx, &mut self.by] {
            v.reserve(n);
        }
    }

    pub(super) fn push(&mut self, l: Segment) {
        self.ax.push(l.a.x);
        self.ay.push(l.a.y);
        self.bx.push(l.b.x);
        self.by.push(l.b.y);
    }

    #[inline]
    pub(super) fn get(&self, i: usize) -> Segment {
        Segment::new(DVec2::new(self.ax[i], self.ay[i]), DVec2::new(self.bx[i], self.by[i]))
    }
}

// What the traversal reads at each node: 24 bytes (see docs/architecture.md).
const _: () = assert!(std::mem::size_of::<Walk>() == 24);

/// Working space for [`BspTree::paint_order_into`], reusable across calls.
#[derive(Clone, Debug, Default)]
pub struct PaintScratch {
    /// For every node, where its subtree starts in the order.
    starts: Vec<u32>,
    /// For every node, whether the eye's far side of its line is its back.
    sides: Vec<u8>,
    /// A traced run's steps, placed before they are handed on.
    steps: StepPlaces,
}

impl BspTree {
    /// Packs the traversal's copy of the nodes, once built.
    pub(super) fn pack_walk(&mut self) {
        self.walk = self.walk_copy();
    }

    /// The walk array, from the nodes. A child comes after its parent, so
    /// going backwards counts every subtree before its parent needs it.
    pub(super) fn walk_copy(&self) -> Vec<Walk> {
        let none = self.nodes.len() as u32;
        let mut walk = vec![
            Walk {
                kids: [none, none],
                ..Walk::default()
            };
            self.nodes.len() + 1
        ];
        for (i, n) in self.nodes.iter().enumerate().rev() {
            let mut w = Walk {
                first: self.node_frags[n.frags_start as usize].0,
                rest: n.frags_len - 1,
                ..walk[i]
            };
            for (k, kid) in [n.front, n.back].into_iter().enumerate() {
                let kid = kid.map_or(none, |k| k.0);
                let below = &walk[kid as usize];
                w.kids[k] = kid;
                w.below[k] = below.below[0] + below.below[1] + (kid != none) as u32 * (below.rest + 1);
            }
            walk[i] = w;
        }
        walk
    }

    /// Whether every child comes after its parent, as the walk needs.
    pub(super) fn parents_first(&self) -> bool {
        self.nodes.iter().enumerate().all(|(i, n)| {
            [n.front, n.back]
                .into_iter()
                .flatten()
                .all(|k| k.0 as usize > i && (k.0 as usize) < self.nodes.len())
        }) && self.root.is_none_or(|r| r.0 == 0)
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
    /// `BackToFront`, and the other way round for `FrontToBack`.
    pub fn eye_sides_into(&self, eye: DVec2, order: Order, sides: &mut Vec<u8>) {
        let flip = (order == Order::FrontToBack) as u8;
        let l = &self.node_lines;
        let a = l.ax.iter().zip(&l.ay).map(|(&x, &y)| DVec2::new(x, y));
        let b = l.bx.iter().zip(&l.by).map(|(&x, &y)| DVec2::new(x, y));
        sides.clear();
        sides.extend(a.zip(b).map(|(a, b)| ((orient(a, b, eye) >= 0.0) as u8) ^ flip));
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

    /// The order, given the eye's side of every line
    /// ([`BspTree::eye_sides_into`]), by placing each node in one pass (see
    /// the module's doc); `eye` is read only for the trace.
    // Never inlined: inside its caller the walk's loop ran out of registers
    // and kept five of its values on the stack, a third slower.
    #[inline(never)]
    pub fn paint_order_by_sides<T: Tracer<BspStep>>(
        &self,
        eye: DVec2,
        order: Order,
        sides: &[u8],
        out: &mut Vec<FragId>,
        scratch: &mut PaintScratch,
        t: &mut T,
    ) {
        // The walk's own length, which the unchecked stores below rely on.
        let n = self.walk.len().saturating_sub(1);
        assert_eq!(sides.len(), n, "one side per node");
        let far_first = order == Order::BackToFront;
        let starts = &mut scratch.starts;
        starts.clear();
        starts.resize(n + 1, 0);
        out.clear();
        out.resize(self.node_frags.len(), FragId(0));
        let steps = &mut scratch.steps;
        steps.prepare(self, t);
        // Plain slices, so that the loop keeps them in registers.
        let (starts, out_s) = (&mut starts[..n + 1], &mut out[..]);
        // The start of node i's subtree. The next node is mostly a child of
        // this one, whose start is worked out here and passed on in a
        // register; otherwise an ancestor wrote it to `starts` long before.
        let mut start = 0;
        for (i, (&w, &side)) in self.walk[..n].iter().zip(sides).enumerate() {
            let written = starts[i + 1];
            let back_far = side != 0;
            let ([front, back], [front_below, back_below]) = (w.kids, w.below);
            let (far, near) = if back_far { (back, front) } else { (front, back) };
            let far_below = if back_far { back_below } else { front_below };
            let own = start + far_below;
            let near_start = own + 1 + w.rest;
            out_s[own as usize] = FragId(w.first);
            if w.rest != 0 {
                self.save_collinear(i, far_first, own as usize, out_s);
            }
            // SAFETY: `starts` has n + 1 entries, and every child is at most
            // n: `walk_copy`, which alone writes the walk, reads the walk's
            // entry (n + 1 of them) at each child it stores.
            unsafe {
                *starts.get_unchecked_mut(far as usize) = start;
                *starts.get_unchecked_mut(near as usize) = near_start;
            }
            if T::ENABLED {
                let saved = &out_s[own as usize..][..1 + w.rest as usize];
                steps.place(self, eye, i, &w, back_far as usize, saved);
            }
            let next = i as u32 + 1;
            start = if far == next {
                start
            } else if near == next {
                near_start
            } else {
                written
            };
        }
        steps.replay(t);
    }

    /// Saves all of a node's fragments when it holds more than its splitter
    /// (rare): the splitter first, or last from front to back.
    #[cold]
    fn save_collinear(&self, node: usize, far_first: bool, at: usize, out: &mut [FragId]) {
        let n = &self.nodes[node];
        let frags = &self.node_frags[n.frags_start as usize..][..n.frags_len as usize];
        let k = frags.len();
        for i in 0..k {
            out[at + i] = if far_first { frags[i] } else { frags[k - 1 - i] };
        }
    }
}

/// Where each of the walk's steps falls, for a traced run. A node's steps
/// are its side test and push, then its far subtree's, then its pop and one
/// save per fragment, then its near subtree's.
#[derive(Clone, Debug, Default)]
struct StepPlaces {
    /// For every node, where its subtree's steps start.
    starts: Vec<u32>,
    /// For every node, how many steps its subtree takes (none for "no node").
    subtree: Vec<u32>,
    /// The steps, each at its place; every place is written once.
    steps: Vec<BspStep>,
}

impl StepPlaces {
    /// Makes room for `tree`'s steps, if `t` keeps them: no more than one
    /// past what it will keep, so that a run too long for it is refused
    /// without first holding all of its steps.
    fn prepare<T: Tracer<BspStep>>(&mut self, tree: &BspTree, t: &T) {
        if !T::ENABLED {
            return;
        }
        let n = tree.nodes.len();
        self.subtree.clear();
        self.subtree.resize(n + 1, 0);
        for i in (0..n).rev() {
            let w = &tree.walk[i];
            self.subtree[i] = 4 + w.rest + self.subtree[w.kids[0] as usize] + self.subtree[w.kids[1] as usize];
        }
        let total = if n == 0 { 0 } else { self.subtree[0] as usize };
        self.starts.clear();
        self.starts.resize(n + 1, 0);
        self.steps.clear();
        let kept = total.min(t.room().saturating_add(1));
        self.steps.resize(kept, BspStep::Push { node: FragId(0) });
    }

    /// Puts a step at its place, if the tracer keeps that far.
    #[inline]
    fn put(&mut self, at: usize, step: BspStep) {
        if let Some(s) = self.steps.get_mut(at) {
            *s = step;
        }
    }

    /// Places node `i`'s steps, its saves read from the order (`saved`),
    /// and passes its subtrees their starts.
    fn place(&mut self, tree: &BspTree, eye: DVec2, i: usize, w: &Walk, far: usize, saved: &[FragId]) {
        let near = far ^ 1;
        let start = self.starts[i] as usize;
        let l = tree.node_lines.get(i);
        let value = orient(l.a, l.b, eye);
        let side = if value >= 0.0 { EyeSide::Front } else { EyeSide::Back };
        let node = FragId(w.first);
        let pop = start + 2 + self.subtree[w.kids[far] as usize] as usize;
        self.put(start, BspStep::Side { node, side, value });
        self.put(start + 1, BspStep::Push { node });
        self.put(pop, BspStep::Pop { node });
        for (k, &frag) in saved.iter().enumerate() {
            self.put(pop + 1 + k, BspStep::Emit { node, frag });
        }
        self.starts[w.kids[far] as usize] = start as u32 + 2;
        self.starts[w.kids[near] as usize] = (pop + 2 + w.rest as usize) as u32;
    }

    /// Hands the steps to the tracer in order.
    fn replay<T: Tracer<BspStep>>(&self, t: &mut T) {
        for &s in &self.steps {
            t.step(s);
        }
    }
}
