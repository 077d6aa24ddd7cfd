//! Queries on a point quadtree: range, nearest neighbour and point location.

use super::point::{quadrant, quadrant_of, Cell};
use super::{NodeId, PointQuadtree, QuadItem, QuadStep};
use crate::geom::{Aabb, DVec2};
use crate::trace::{NoTrace, Tracer};
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// What nearest-neighbour search puts in its priority queue.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum NearestQueue {
    /// Every cell and point met: the search as the slides give it, with the
    /// whole queue to see.
    #[default]
    Everything,
    /// Only what can still be served: the best point of the query point's
    /// own leaf is known first (that leaf is at distance 0, so it is always
    /// opened), and nothing ranking after the best point queued so far is
    /// queued, since that point comes off first. The trace shows each skip.
    Contenders,
}

/// The leaf cell that holds a point, and the points stored there.
#[derive(Clone, Debug, PartialEq)]
pub struct Located {
    pub node: NodeId,
    pub points: Vec<u32>,
}

/// An entry of the nearest-neighbour frontier, ordered so that the heap pops
/// the smallest distance first; on equal distance cells before points (a cell
/// may still hold an earlier point at that distance), then lower index.
/// (Public so that callers can reuse one heap across queries.)
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Entry {
    /// The squared distance's bits (a float that is not negative orders as
    /// its bits), then 1 for a point, then the index: one integer compare,
    /// and the item itself in the low bits.
    key: u128,
}

impl Entry {
    #[inline]
    fn new(dist2: f64, item: QuadItem) -> Entry {
        debug_assert!(dist2 >= 0.0 && dist2.is_sign_positive());
        let rank = match item {
            QuadItem::Node(n) => n.0 as u128,
            QuadItem::Point(p) => 1 << 32 | p as u128,
        };
        Entry {
            key: (dist2.to_bits() as u128) << 64 | rank,
        }
    }

    #[inline]
    fn dist2(&self) -> f64 {
        f64::from_bits((self.key >> 64) as u64)
    }

    #[inline]
    fn item(&self) -> QuadItem {
        let index = self.key as u32;
        if self.key >> 32 & 1 == 1 {
            QuadItem::Point(index)
        } else {
            QuadItem::Node(NodeId(index))
        }
    }
}

impl PartialOrd for Entry {
    #[inline]
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Entry {
    /// Reversed, so that `BinaryHeap` (a max-heap) serves the nearest first.
    #[inline]
    fn cmp(&self, o: &Self) -> Ordering {
        o.key.cmp(&self.key)
    }
}

impl PointQuadtree {
    /// The points inside the closed rectangle `rect`, in input order.
    pub fn locate_in_rect(&self, rect: &Aabb) -> Vec<u32> {
        self.locate_in_rect_with(rect, &mut Vec::new(), &mut NoTrace)
    }

    /// The range query: a depth-first search with an explicit stack. A cell
    /// that does not overlap the rectangle is skipped with everything in it;
    /// in a leaf that does, each point is tested.
    pub fn locate_in_rect_with<T: Tracer<QuadStep>>(
        &self,
        rect: &Aabb,
        stack: &mut Vec<NodeId>,
        t: &mut T,
    ) -> Vec<u32> {
        let mut found = Vec::new();
        self.locate_in_rect_into(rect, &mut found, stack, t);
        found.sort_unstable();
        found
    }

    /// The range query into `found`, in the order the search meets the
    /// points (what [`Self::locate_in_rect_with`] sorts). `found` and
    /// `stack` are reusable across calls.
    pub fn locate_in_rect_into<T: Tracer<QuadStep>>(
        &self,
        rect: &Aabb,
        found: &mut Vec<u32>,
        stack: &mut Vec<NodeId>,
        t: &mut T,
    ) {
        found.clear();
        stack.clear();
        if !self.points.is_empty() {
            stack.push(self.root());
            t.step(QuadStep::Push { node: self.root() });
        }
        while let Some(id) = stack.pop() {
            t.step(QuadStep::Pop { node: id });
            let node = self.node(id);
            let hit = node.bounds.overlaps(rect);
            t.step(QuadStep::TestCell { node: id, hit });
            if !hit {
                continue;
            }
            match node.children() {
                None => {
                    for (p, at) in self.points_at(id) {
                        let inside = rect.contains(at);
                        t.step(QuadStep::TestPoint { point: p, inside });
                        if inside {
                            found.push(p);
                        }
                    }
                }
                Some(kids) => {
                    for &k in kids.iter().rev() {
                        if self.node(k).point_count() > 0 {
                            stack.push(k);
                            t.step(QuadStep::Push { node: k });
                        }
                    }
                }
            }
        }
    }

    /// The nearest point to `q` and its distance; on a tie, the earliest point.
    pub fn nearest(&self, q: DVec2) -> Option<(u32, f64)> {
        self.nearest_with(q, NearestQueue::Contenders, &mut BinaryHeap::new(), &mut NoTrace)
    }

    /// Best-first search: a priority queue of cells and points keyed by their
    /// distance from `q`. The first point to come off the queue is the
    /// nearest, since everything left is at least as far. `queue` says what
    /// is queued: everything met, or only what can still be served.
    pub fn nearest_with<T: Tracer<QuadStep>>(
        &self,
        q: DVec2,
        queue: NearestQueue,
        heap: &mut BinaryHeap<Entry>,
        t: &mut T,
    ) -> Option<(u32, f64)> {
        heap.clear();
        let contenders = queue == NearestQueue::Contenders;
        // The best point queued so far, as a heap entry (the heap's `Ord` is
        // reversed: a greater entry is served earlier).
        let mut best: Option<Entry> = None;
        if contenders {
            // The leaf that holds `q` is at distance 0, so it is always opened
            // and its points queued: start from the best of them.
            if let Some((leaf, cell)) = self.descend(q, &mut NoTrace) {
                best = self
                    .points_of(cell)
                    .map(|(p, at)| Entry::new(at.distance_squared(q), QuadItem::Point(p)))
                    .max();
                if let Some(b) = best {
                    if let QuadItem::Point(point) = b.item() {
                        t.step(QuadStep::Seed {
                            leaf,
                            point,
                            distance: b.dist2().sqrt(),
                        });
                    }
                }
            }
        }
        // The entry just served stays on top of the heap until the first
        // entry queued after it takes its place: one sift instead of a pop
        // and a push. The queue is the same either way.
        let served = std::cell::Cell::new(false);
        let mut push = |heap: &mut BinaryHeap<Entry>, dist2: f64, item: QuadItem, t: &mut T| {
            let e = Entry::new(dist2, item);
            if contenders && best.is_some_and(|b| e < b) {
                t.step(QuadStep::Skip {
                    item,
                    distance: dist2.sqrt(),
                });
                return;
            }
            if matches!(item, QuadItem::Point(_)) && best.is_none_or(|b| e > b) {
                best = Some(e);
            }
            if served.replace(false) {
                if let Some(mut top) = heap.peek_mut() {
                    *top = e;
                }
            } else {
                heap.push(e);
            }
            t.step(QuadStep::Enqueue {
                item,
                distance: dist2.sqrt(),
            });
        };
        if !self.points.is_empty() {
            push(
                heap,
                self.node(self.root()).bounds.distance_squared(q),
                QuadItem::Node(self.root()),
                t,
            );
        }
        while let Some(&e) = heap.peek() {
            served.set(true);
            let item = e.item();
            t.step(QuadStep::Dequeue {
                item,
                distance: e.dist2().sqrt(),
            });
            match item {
                QuadItem::Point(p) => return Some((p, e.dist2().sqrt())),
                QuadItem::Node(id) => {
                    let cell = self.cell(id);
                    match cell.first_child() {
                        None => {
                            for (p, at) in self.points_of(cell) {
                                push(heap, at.distance_squared(q), QuadItem::Point(p), t);
                            }
                        }
                        Some(first) => {
                            let (b, kids) = self.children_of(first);
                            let mid = b.center();
                            for (k, kid) in (0..).zip(kids) {
                                if kid.len > 0 {
                                    let d = quadrant_of(b, mid, k).distance_squared(q);
                                    push(heap, d, QuadItem::Node(NodeId(first + k)), t);
                                }
                            }
                        }
                    }
                }
            }
            if served.get() {
                heap.pop();
            }
        }
        None
    }

    /// The leaf cell holding `p`, or `None` outside the bounds.
    pub fn locate(&self, p: DVec2) -> Option<Located> {
        self.locate_with(p, &mut NoTrace)
    }

    /// Point location: from the root, step into the quadrant that holds `p`
    /// until a leaf.
    pub fn locate_with<T: Tracer<QuadStep>>(&self, p: DVec2, t: &mut T) -> Option<Located> {
        let (id, cell) = self.descend(p, t)?;
        t.step(QuadStep::Leaf {
            node: id,
            count: cell.len,
        });
        let mut points = self.points_in(id).to_vec();
        points.sort_unstable();
        Some(Located { node: id, points })
    }

    /// The leaf whose cell holds `p` (by the quadrant rule), with its links,
    /// or `None` outside the bounds. Each step reads one cache line: the
    /// children and their parent's bounds, whose centre picks the quadrant.
    fn descend<T: Tracer<QuadStep>>(&self, p: DVec2, t: &mut T) -> Option<(NodeId, Cell)> {
        let mut id = self.root();
        let inside = self.node(id).bounds.contains(p);
        t.step(QuadStep::TestCell { node: id, hit: inside });
        if !inside {
            return None;
        }
        let mut cell = self.cell(id);
        while let Some(first) = cell.first_child() {
            let (b, kids) = self.children_of(first);
            let k = quadrant(b.center(), p);
            id = NodeId(first + k);
            cell = kids[k as usize];
            t.step(QuadStep::Descend { node: id });
        }
        Some((id, cell))
    }
}
