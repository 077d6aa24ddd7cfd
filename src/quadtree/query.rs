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

/// An entry of the nearest-neighbour frontier, ordered so that the greater
/// entry is served first: the smaller distance; on equal distance cells
/// before points (a cell may still hold an earlier point at that distance),
/// then lower index. No two entries of one search are equal.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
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

/// How many entries the frontier holds in its flat array before it turns
/// into a binary heap.
const FLAT: usize = 16;

/// The nearest-neighbour search's priority queue, reusable across queries.
///
/// A search usually holds one to four entries, so they sit unsorted in a
/// small array and `pop` scans it for the greatest. Whether an entry is
/// queued or skipped is then an addition, not a branch the processor must
/// guess: the entry is written either way, and the length grows only if it
/// is kept. Once the array fills, its entries move to a binary heap until
/// that empties. Both serve the same entries in the same order, since no two
/// are equal.
#[derive(Clone, Debug, Default)]
pub struct Frontier {
    /// `len` entries, then whatever was last written.
    flat: [Entry; FLAT],
    len: usize,
    /// Empty while the flat array is in use.
    heap: BinaryHeap<Entry>,
}

impl Frontier {
    #[inline]
    fn clear(&mut self) {
        self.len = 0;
        self.heap.clear();
    }

    /// Queues `e` if `keep`.
    #[inline]
    fn offer(&mut self, e: Entry, keep: bool) {
        if !self.heap.is_empty() {
            if keep {
                self.heap.push(e);
            }
            return;
        }
        self.flat[self.len] = e;
        self.len += keep as usize;
        if self.len == FLAT {
            self.heap.extend(self.flat);
            self.len = 0;
        }
    }

    /// Takes the entry served next.
    #[inline]
    fn pop(&mut self) -> Option<Entry> {
        if !self.heap.is_empty() {
            return self.heap.pop();
        }
        let live = &self.flat[..self.len];
        let (&first, rest) = live.split_first()?;
        let (mut at, mut top) = (0, first);
        for (i, &e) in (1..).zip(rest) {
            if e > top {
                (at, top) = (i, e);
            }
        }
        self.len -= 1;
        self.flat[at] = self.flat[self.len];
        Some(top)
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
        self.nearest_with(q, NearestQueue::Contenders, &mut Frontier::default(), &mut NoTrace)
    }

    /// Best-first search: a priority queue of cells and points keyed by their
    /// distance from `q`. The first point to come off the queue is the
    /// nearest, since everything left is at least as far. `queue` says what
    /// is queued: everything met, or only what can still be served.
    pub fn nearest_with<T: Tracer<QuadStep>>(
        &self,
        q: DVec2,
        queue: NearestQueue,
        frontier: &mut Frontier,
        t: &mut T,
    ) -> Option<(u32, f64)> {
        frontier.clear();
        let contenders = queue == NearestQueue::Contenders;
        // The best point queued so far, as a queue entry (a greater entry is
        // served earlier).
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
        let mut offer = |frontier: &mut Frontier, dist2: f64, item: QuadItem, t: &mut T| {
            let e = Entry::new(dist2, item);
            let keep = !(contenders && best.is_some_and(|b| e < b));
            let distance = dist2.sqrt();
            if keep {
                t.step(QuadStep::Enqueue { item, distance });
            } else {
                t.step(QuadStep::Skip { item, distance });
            }
            if matches!(item, QuadItem::Point(_)) {
                // A kept point ranks no later than the best (or there is none).
                best = Some(best.map_or(e, |b| if keep { b.max(e) } else { b }));
            }
            frontier.offer(e, keep);
        };
        if !self.points.is_empty() {
            let d = self.node(self.root()).bounds.distance_squared(q);
            offer(frontier, d, QuadItem::Node(self.root()), t);
        }
        while let Some(e) = frontier.pop() {
            let item = e.item();
            t.step(QuadStep::Dequeue {
                item,
                distance: e.dist2().sqrt(),
            });
            let id = match item {
                QuadItem::Point(p) => return Some((p, e.dist2().sqrt())),
                QuadItem::Node(id) => id,
            };
            let cell = self.cell(id);
            match cell.first_child() {
                None => {
                    for (p, at) in self.points_of(cell) {
                        offer(frontier, at.distance_squared(q), QuadItem::Point(p), t);
                    }
                }
                Some(first) => {
                    let (b, kids) = self.children_of(first);
                    let mid = b.center();
                    // Four calls, not `[0, 1, 2, 3].map`, which stayed a call.
                    let far = |k| quadrant_of(b, mid, k).distance_squared(q);
                    let far = [far(0), far(1), far(2), far(3)];
                    for ((k, kid), d) in (0..).zip(kids).zip(far) {
                        if kid.len > 0 {
                            offer(frontier, d, QuadItem::Node(NodeId(first + k)), t);
                        }
                    }
                }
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
        // The build lays a subtree's quads out depth first, one after the
        // other, so below the first cell of at most `small` points the rest of
        // the way down mostly lies in the few lines after its children's quad:
        // ask for them all at once, rather than each when the last arrives.
        let small = u32::try_from(self.capacity.saturating_mul(8)).unwrap_or(u32::MAX);
        while let Some(first) = cell.first_child() {
            let (b, kids) = self.children_of(first);
            let k = quadrant(b.center(), p);
            id = NodeId(first + k);
            let above = cell.len;
            cell = kids[k as usize];
            if above > small && cell.len <= small {
                if let Some(below) = cell.first_child() {
                    self.prefetch_quads(below, 6);
                }
            }
            t.step(QuadStep::Descend { node: id });
        }
        Some((id, cell))
    }
}
