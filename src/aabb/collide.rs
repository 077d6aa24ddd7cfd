//! Which objects collide: "two objects cannot collide if their bounding
//! shapes don't overlap".
//!
//! The tree is tested against itself. A pair of nodes is popped off a stack;
//! a node paired with itself pairs up its children (each two, and each with
//! itself); two different nodes are tested box against box, and only where
//! their boxes overlap does the descent go on, into the larger box's
//! children, down to two leaves, whose polygons are then tested. Every pair
//! of boxes apart rules out every pair of objects below them at once.
//!
//! ```text
//! CollideSubTrees(A, B)
//!   If A is B
//!     If A is group
//!       Foreach two children c1 before c2: CollideSubTrees(c1, c2)
//!       Foreach child c: CollideSubTrees(c, c)
//!   Else If BoxesOverlap(A.box, B.box)
//!     If A and B are leaves
//!       If ShapesOverlap(A.geom, B.geom): report (A, B)
//!     Else
//!       Foreach child c of the larger: CollideSubTrees(c, the other)
//! ```

use super::{AabbStep, AabbTree, BoxMethod, NodeId, ShapeId};
use crate::geom::{orient, polygon_contains, Aabb, DVec2};
use crate::trace::Tracer;

/// What the descent tested.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct CollideStats {
    pub box_pair_tests: u64,
    pub shape_pair_tests: u64,
}

/// Whether two closed polygons share a point: an edge of one meets an edge
/// of the other (touching counts), or one lies inside the other.
pub fn polygons_overlap(a: &[DVec2], b: &[DVec2]) -> bool {
    let edges = |p: &[DVec2]| {
        let n = p.len();
        (0..n).map(move |i| (p[i], p[(i + 1) % n])).collect::<Vec<_>>()
    };
    let (ea, eb) = (edges(a), edges(b));
    if ea
        .iter()
        .any(|&(p, q)| eb.iter().any(|&(r, s)| segments_meet(p, q, r, s)))
    {
        return true;
    }
    // No edges meet: one is inside the other, or they are apart.
    a.first().is_some_and(|&p| polygon_contains(b, p)) || b.first().is_some_and(|&p| polygon_contains(a, p))
}

/// Whether closed segments `p–q` and `r–s` share a point.
fn segments_meet(p: DVec2, q: DVec2, r: DVec2, s: DVec2) -> bool {
    let (d1, d2) = (orient(r, s, p), orient(r, s, q));
    let (d3, d4) = (orient(p, q, r), orient(p, q, s));
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0)) && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0)) {
        return true;
    }
    let on = |a: DVec2, b: DVec2, x: DVec2| {
        x.x >= a.x.min(b.x) && x.x <= a.x.max(b.x) && x.y >= a.y.min(b.y) && x.y <= a.y.max(b.y)
    };
    (d1 == 0.0 && on(r, s, p)) || (d2 == 0.0 && on(r, s, q)) || (d3 == 0.0 && on(p, q, r)) || (d4 == 0.0 && on(p, q, s))
}

impl AabbTree {
    /// Every node's box in the world frame by `method`: by method 1 the
    /// min/max of the world points below it; by method 2 its `xfBB`, the
    /// corners taken to the world by its parent's transform.
    pub fn world_boxes(&self, method: BoxMethod) -> Vec<Aabb> {
        let n = self.nodes.len();
        match method {
            BoxMethod::TransformBox => (0..n as u32)
                .map(|i| {
                    let id = NodeId(i);
                    let b = self.boxes_by(id, method).xf_bb;
                    match self.node(id).parent {
                        None => b,
                        Some(_) => b.transformed(&self.parent_to_world(id)),
                    }
                })
                .collect(),
            BoxMethod::Refit => {
                let mut out = vec![Aabb::EMPTY; n];
                // Preorder: children come after their parent, so a reverse
                // sweep sees every child before its parent.
                for i in (0..n).rev() {
                    let id = NodeId(i as u32);
                    out[i] = match self.node(id).shape {
                        Some(s) => Aabb::from_points(self.world_polygon(s)),
                        None => self
                            .children(id)
                            .iter()
                            .fold(Aabb::EMPTY, |b, c| b.union(&out[c.0 as usize])),
                    };
                }
                out
            }
        }
    }

    /// Every pair of shapes whose polygons overlap, each pair in input
    /// order and the list sorted, found by descending the tree against
    /// itself (see the module's pseudo-code). `boxes` is
    /// [`AabbTree::world_boxes`]. Each pair pushed gets the item code
    /// `nodes.len() + k`, k counting the pushes. Stops early once the
    /// tracer is full.
    pub fn collide_pairs<T: Tracer<AabbStep>>(
        &self,
        boxes: &[Aabb],
        t: &mut T,
    ) -> (Vec<(ShapeId, ShapeId)>, CollideStats) {
        let mut stats = CollideStats::default();
        let mut pairs = Vec::new();
        let Some(root) = self.root else {
            return (pairs, stats);
        };
        let base = self.nodes.len() as u64;
        let mut next = 0u64;
        let mut stack: Vec<(NodeId, NodeId, u32)> = Vec::new();
        let mut push = |a: NodeId, b: NodeId, stack: &mut Vec<(NodeId, NodeId, u32)>, t: &mut T| -> bool {
            let Ok(code) = u32::try_from(base + next) else {
                return false;
            };
            next += 1;
            stack.push((a, b, code));
            t.step(AabbStep::PushPair { a, b, code });
            true
        };
        push(root, root, &mut stack, t);
        let mut polys: Vec<Option<Vec<DVec2>>> = vec![None; self.shapes.len()];
        while let Some((a, b, code)) = stack.pop() {
            if t.full() {
                break;
            }
            t.step(AabbStep::PopPair { a, b, code });
            let kids_a = self.children(a);
            if a == b {
                // Pushed so that the first pair pushed is on top: the
                // children's pairs first, in order, then each child alone.
                let mut todo: Vec<(NodeId, NodeId)> = Vec::new();
                for (i, &c1) in kids_a.iter().enumerate() {
                    for &c2 in &kids_a[i + 1..] {
                        todo.push((c1, c2));
                    }
                }
                todo.extend(kids_a.iter().map(|&c| (c, c)));
                for &(x, y) in todo.iter().rev() {
                    if !push(x, y, &mut stack, t) {
                        return (pairs, stats);
                    }
                }
                continue;
            }
            stats.box_pair_tests += 1;
            let (ba, bb) = (&boxes[a.0 as usize], &boxes[b.0 as usize]);
            let hit = ba.overlaps(bb);
            t.step(AabbStep::TestPairBox { a, b, code, hit });
            if !hit {
                continue;
            }
            let kids_b = self.children(b);
            if kids_a.is_empty() && kids_b.is_empty() {
                let (Some(sa), Some(sb)) = (self.node(a).shape, self.node(b).shape) else {
                    continue;
                };
                stats.shape_pair_tests += 1;
                for s in [sa, sb] {
                    if polys[s.0 as usize].is_none() {
                        polys[s.0 as usize] = Some(self.world_polygon(s));
                    }
                }
                let world = |s: ShapeId| polys[s.0 as usize].as_deref().unwrap_or(&[]);
                let hit = polygons_overlap(world(sa), world(sb));
                t.step(AabbStep::TestPairShapes { a, b, code, hit });
                if hit {
                    pairs.push((sa.min(sb), sa.max(sb)));
                }
                continue;
            }
            // Into the larger box's children (a leaf is never split).
            let split_a = kids_b.is_empty() || (!kids_a.is_empty() && ba.area() >= bb.area());
            let (other, kids) = if split_a { (b, kids_a) } else { (a, kids_b) };
            for &c in kids.iter().rev() {
                let (x, y) = if split_a { (c, other) } else { (other, c) };
                if !push(x, y, &mut stack, t) {
                    return (pairs, stats);
                }
            }
        }
        pairs.sort_unstable();
        (pairs, stats)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sq(x: f64, y: f64, s: f64) -> Vec<DVec2> {
        vec![
            DVec2::new(x, y),
            DVec2::new(x + s, y),
            DVec2::new(x + s, y + s),
            DVec2::new(x, y + s),
        ]
    }

    #[test]
    fn closed_polygons_overlap_when_they_touch_or_nest() {
        assert!(polygons_overlap(&sq(0.0, 0.0, 1.0), &sq(0.5, 0.5, 1.0)), "crossing");
        assert!(
            polygons_overlap(&sq(0.0, 0.0, 1.0), &sq(1.0, 0.0, 1.0)),
            "sharing an edge"
        );
        assert!(
            polygons_overlap(&sq(0.0, 0.0, 1.0), &sq(1.0, 1.0, 1.0)),
            "sharing a corner"
        );
        assert!(polygons_overlap(&sq(0.0, 0.0, 4.0), &sq(1.0, 1.0, 1.0)), "one inside");
        assert!(
            polygons_overlap(&sq(1.0, 1.0, 1.0), &sq(0.0, 0.0, 4.0)),
            "the other inside"
        );
        assert!(!polygons_overlap(&sq(0.0, 0.0, 1.0), &sq(1.5, 0.0, 1.0)), "apart");
        // A triangle whose box overlaps the square's, but not the square.
        let tri = vec![DVec2::new(1.2, 0.0), DVec2::new(3.0, 0.0), DVec2::new(3.0, 1.8)];
        assert!(!polygons_overlap(&sq(0.0, 0.5, 1.0), &tri));
    }
}
