//! The point (PR) quadtree and its build.

use super::{child_path, NodeId, QuadStep};
use crate::geom::{Aabb, DVec2};
use crate::trace::{NoTrace, Tracer};

/// A cell of a point quadtree. Its points are a contiguous run of
/// [`PointQuadtree::order`], so every node (leaf or not) knows its points.
#[derive(Clone, Debug, PartialEq)]
pub struct QuadNode {
    pub bounds: Aabb,
    pub depth: u8,
    pub path: u32,
    /// The index of the NW child; the other three follow it. 0 for a leaf.
    first_child: u32,
    points_start: u32,
    points_len: u32,
}

impl QuadNode {
    #[inline]
    pub fn is_leaf(&self) -> bool {
        self.first_child == 0
    }

    #[inline]
    pub fn children(&self) -> Option<[NodeId; 4]> {
        (!self.is_leaf()).then(|| std::array::from_fn(|q| NodeId(self.first_child + q as u32)))
    }

    #[inline]
    pub fn point_count(&self) -> usize {
        self.points_len as usize
    }

    pub fn name(&self) -> String {
        super::path_name(self.depth, self.path)
    }
}

/// A bucket point quadtree over fixed bounds.
#[derive(Clone, Debug, PartialEq)]
pub struct PointQuadtree {
    pub nodes: Vec<QuadNode>,
    /// The points, in input order.
    pub points: Vec<DVec2>,
    /// Point indices grouped by node.
    order: Vec<u32>,
    /// The points in `order`'s order: a leaf's points lie side by side, so a
    /// query scans them without jumping about.
    packed: Vec<DVec2>,
    /// What a search reads of each cell besides its bounds, four siblings to
    /// a cache line (see [`Cell`]).
    cells: Vec<Quad>,
    pub capacity: usize,
    pub max_depth: u8,
}

/// What nearest-neighbour search and point location read of a cell, 8
/// bytes: its children, or its points if it is a leaf, and how many points
/// it holds. The display node is 56 bytes with its bounds and name; a search
/// reads these instead, four siblings and their parent's bounds to a cache
/// line ([`Quad`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(super) struct Cell {
    /// The index of the NW child, or with [`LEAF`] set, where the points
    /// start in `order` and `packed`.
    link: u32,
    pub len: u32,
}

const LEAF: u32 = 1 << 31;

impl Cell {
    /// The index of the NW child (the other three follow it); `None` for a
    /// leaf.
    #[inline]
    pub fn first_child(&self) -> Option<u32> {
        (self.link & LEAF == 0).then_some(self.link)
    }
}

/// Four sibling cells and their parent's bounds, one cache line: what a
/// search reads to open a cell (its children's bounds are its quadrants,
/// worked out exactly as the build did) or to step down into one. Cell
/// `id` is slot `(id + 3) % 4` of quad `(id + 3) / 4`: the root fills the
/// last slot of quad 0, and each node's children (`first_child` is 1 more
/// than a multiple of 4) fill a quad of their own, in quadrant order.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(C, align(64))]
pub(super) struct Quad {
    parent: Aabb,
    cells: [Cell; 4],
}

/// Where cell `id` sits: its quad and its slot there.
#[inline]
const fn quad_slot(id: usize) -> (usize, usize) {
    let i = id + 3;
    (i / 4, i % 4)
}

const _: () = assert!(std::mem::size_of::<Cell>() == 8);
const _: () = assert!(std::mem::size_of::<Quad>() == 64);
const _: () = assert!(std::mem::size_of::<QuadNode>() == 56);

/// Which quadrant of a cell with centre `mid` holds `p`.
#[inline]
pub(crate) fn quadrant(mid: DVec2, p: DVec2) -> u32 {
    let east = (p.x >= mid.x) as u32;
    let south = (p.y < mid.y) as u32;
    2 * south + east
}

/// The bounds of quadrant `q` of `b`.
#[inline]
pub(crate) fn quadrant_bounds(b: &Aabb, q: u32) -> Aabb {
    quadrant_of(b, b.center(), q)
}

/// The bounds of quadrant `q` of `b`, whose centre is `mid`.
#[inline]
pub(crate) fn quadrant_of(b: &Aabb, mid: DVec2, q: u32) -> Aabb {
    let (x0, x1) = if q & 1 == 1 { (mid.x, b.max.x) } else { (b.min.x, mid.x) };
    let (y0, y1) = if q & 2 == 2 { (b.min.y, mid.y) } else { (mid.y, b.max.y) };
    Aabb::new(DVec2::new(x0, y0), DVec2::new(x1, y1))
}

impl PointQuadtree {
    /// Builds the tree over `points`, all inside `bounds`. A cell splits while
    /// it holds more than `capacity` points and is above `max_depth`.
    pub fn build(bounds: Aabb, points: Vec<DVec2>, capacity: usize, max_depth: u8) -> PointQuadtree {
        Self::build_traced(bounds, points, capacity, max_depth, &mut NoTrace)
    }

    pub fn build_traced<T: Tracer<QuadStep>>(
        bounds: Aabb,
        points: Vec<DVec2>,
        capacity: usize,
        max_depth: u8,
        t: &mut T,
    ) -> PointQuadtree {
        let n = points.len() as u32;
        let mut tree = PointQuadtree {
            nodes: vec![QuadNode {
                bounds,
                depth: 0,
                path: 0,
                first_child: 0,
                points_start: 0,
                points_len: n,
            }],
            points,
            order: Vec::new(),
            packed: Vec::new(),
            cells: Vec::new(),
            capacity: capacity.max(1),
            max_depth,
        };
        // Each point travels with its index, so the sorts below read memory
        // in order instead of looking every point up.
        let mut items: Vec<(u32, DVec2)> = tree.points.iter().enumerate().map(|(i, &p)| (i as u32, p)).collect();
        let mut scratch = Vec::new();
        let mut work = vec![NodeId(0)];
        while let Some(id) = work.pop() {
            let node = tree.nodes[id.0 as usize].clone();
            if node.point_count() <= tree.capacity || node.depth >= tree.max_depth {
                t.step(QuadStep::Leaf {
                    node: id,
                    count: node.points_len,
                });
                continue;
            }
            t.step(QuadStep::Split {
                node: id,
                count: node.points_len,
            });
            // A stable counting sort of the node's points into its quadrants.
            let (s, e) = (
                node.points_start as usize,
                (node.points_start + node.points_len) as usize,
            );
            let mid = node.bounds.center();
            let mut counts = [0u32; 4];
            for &(_, at) in &items[s..e] {
                counts[quadrant(mid, at) as usize] += 1;
            }
            scratch.clear();
            scratch.extend_from_slice(&items[s..e]);
            let mut offs = [0u32; 4];
            for q in 1..4 {
                offs[q] = offs[q - 1] + counts[q - 1];
            }
            let starts = offs;
            for &(p, at) in &scratch {
                let q = quadrant(mid, at) as usize;
                items[s + offs[q] as usize] = (p, at);
                offs[q] += 1;
            }
            let first = tree.nodes.len() as u32;
            tree.nodes[id.0 as usize].first_child = first;
            for q in 0..4u32 {
                tree.nodes.push(QuadNode {
                    bounds: quadrant_bounds(&node.bounds, q),
                    depth: node.depth + 1,
                    path: child_path(node.depth, node.path, q),
                    first_child: 0,
                    points_start: node.points_start + starts[q as usize],
                    points_len: counts[q as usize],
                });
            }
            work.extend((0..4).rev().map(|q| NodeId(first + q)));
        }
        tree.order = items.iter().map(|&(p, _)| p).collect();
        tree.packed = items.into_iter().map(|(_, at)| at).collect();
        tree.cells = tree.cells_copy();
        tree
    }

    fn cells_copy(&self) -> Vec<Quad> {
        let mut quads = vec![Quad::default(); (self.nodes.len() + 3).div_ceil(4)];
        for (i, n) in self.nodes.iter().enumerate() {
            let link = if n.is_leaf() {
                LEAF | n.points_start
            } else {
                n.first_child
            };
            assert!(
                n.points_start < LEAF && n.first_child < LEAF,
                "over 2^31 points or cells"
            );
            let (quad, slot) = quad_slot(i);
            quads[quad].cells[slot] = Cell {
                link,
                len: n.points_len,
            };
            if !n.is_leaf() {
                quads[quad_slot(n.first_child as usize).0].parent = n.bounds;
            }
        }
        quads
    }

    /// Asks for `lines` quads from the one holding cell `first` (a hint).
    #[inline]
    pub(super) fn prefetch_quads(&self, first: u32, lines: usize) {
        let q = quad_slot(first as usize).0;
        self.cells
            .iter()
            .skip(q)
            .take(lines)
            .for_each(crate::prefetch::prefetch);
    }

    /// A cell's links.
    #[inline]
    pub(super) fn cell(&self, id: NodeId) -> Cell {
        let (quad, slot) = quad_slot(id.0 as usize);
        self.cells[quad].cells[slot]
    }

    /// The four children of a cell whose first child is `first`, and that
    /// cell's bounds (the same numbers as its node's).
    #[inline]
    pub(super) fn children_of(&self, first: u32) -> (&Aabb, &[Cell; 4]) {
        let q = &self.cells[quad_slot(first as usize).0];
        (&q.parent, &q.cells)
    }

    /// A leaf cell's points as (index, position).
    #[inline]
    pub(super) fn points_of(&self, c: Cell) -> impl Iterator<Item = (u32, DVec2)> + '_ {
        self.run(c.link & !LEAF, c.len)
    }

    /// `len` points from `start` in `order`, as (index, position).
    #[inline]
    fn run(&self, start: u32, len: u32) -> impl Iterator<Item = (u32, DVec2)> + '_ {
        let r = start as usize..(start + len) as usize;
        self.order[r.clone()]
            .iter()
            .copied()
            .zip(self.packed[r].iter().copied())
    }

    /// A node's points as (index, position), side by side in memory.
    #[inline]
    pub fn points_at(&self, id: NodeId) -> impl Iterator<Item = (u32, DVec2)> + '_ {
        let n = self.node(id);
        self.run(n.points_start, n.points_len)
    }

    #[inline]
    pub fn node(&self, id: NodeId) -> &QuadNode {
        &self.nodes[id.0 as usize]
    }

    #[inline]
    pub fn root(&self) -> NodeId {
        NodeId(0)
    }

    /// The indices of the points in a node's cell, in input order for a leaf.
    pub fn points_in(&self, id: NodeId) -> &[u32] {
        let n = self.node(id);
        &self.order[n.points_start as usize..(n.points_start + n.points_len) as usize]
    }

    /// Checks the tree: children tile their parent, every point lies in its
    /// cell, leaves are small enough or at the maximum depth, and split cells
    /// needed splitting.
    pub fn validate(&self) -> Result<(), String> {
        if self.packed.len() != self.order.len()
            || self
                .order
                .iter()
                .zip(&self.packed)
                .any(|(&p, &at)| self.points[p as usize] != at)
        {
            return Err("the packed points do not match the points in order".into());
        }
        if self.cells != self.cells_copy() {
            return Err("the search's cells do not match the nodes".into());
        }
        let mut seen = vec![false; self.points.len()];
        for (i, n) in self.nodes.iter().enumerate() {
            let id = NodeId(i as u32);
            for &p in self.points_in(id) {
                if !n.bounds.contains(self.points[p as usize]) {
                    return Err(format!("point {p} lies outside its cell {}", n.name()));
                }
            }
            match n.children() {
                None => {
                    if n.point_count() > self.capacity && n.depth < self.max_depth {
                        return Err(format!("leaf {} holds {} points", n.name(), n.point_count()));
                    }
                    for &p in self.points_in(id) {
                        if std::mem::replace(&mut seen[p as usize], true) {
                            return Err(format!("point {p} is in two leaves"));
                        }
                    }
                }
                Some(kids) => {
                    if n.first_child % 4 != 1 {
                        return Err(format!("the children of {} do not start a quad", n.name()));
                    }
                    if n.point_count() <= self.capacity || n.depth >= self.max_depth {
                        return Err(format!("{} should not have split", n.name()));
                    }
                    let total: usize = kids.iter().map(|&k| self.node(k).point_count()).sum();
                    let area: f64 = kids.iter().map(|&k| self.node(k).bounds.area()).sum();
                    if total != n.point_count() || (area - n.bounds.area()).abs() > 1e-9 * n.bounds.area() {
                        return Err(format!("the children of {} do not tile it", n.name()));
                    }
                    for (q, &k) in kids.iter().enumerate() {
                        // Exactly: a search works a child's bounds out anew.
                        if self.node(k).bounds != quadrant_bounds(&n.bounds, q as u32) {
                            return Err(format!("{} is not a quadrant of its parent", self.node(k).name()));
                        }
                        let mid = n.bounds.center();
                        if self
                            .points_in(k)
                            .iter()
                            .any(|&p| quadrant(mid, self.points[p as usize]) != q as u32)
                        {
                            return Err(format!("a point of {} is in the wrong quadrant", self.node(k).name()));
                        }
                    }
                }
            }
        }
        if let Some(p) = seen.iter().position(|s| !s) {
            return Err(format!("point {p} is in no leaf"));
        }
        Ok(())
    }
}
