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
    pub capacity: usize,
    pub max_depth: u8,
}

/// Which quadrant of a cell with centre `mid` holds `p`.
#[inline]
pub(crate) fn quadrant(mid: DVec2, p: DVec2) -> u32 {
    let east = (p.x >= mid.x) as u32;
    let south = (p.y < mid.y) as u32;
    2 * south + east
}

/// The bounds of quadrant `q` of `b`.
pub(crate) fn quadrant_bounds(b: &Aabb, q: u32) -> Aabb {
    let mid = b.center();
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
        tree
    }

    /// A node's points as (index, position), side by side in memory.
    #[inline]
    pub fn points_at(&self, id: NodeId) -> impl Iterator<Item = (u32, DVec2)> + '_ {
        let n = self.node(id);
        let r = n.points_start as usize..(n.points_start + n.points_len) as usize;
        self.order[r.clone()]
            .iter()
            .copied()
            .zip(self.packed[r].iter().copied())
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
                    if n.point_count() <= self.capacity || n.depth >= self.max_depth {
                        return Err(format!("{} should not have split", n.name()));
                    }
                    let total: usize = kids.iter().map(|&k| self.node(k).point_count()).sum();
                    let area: f64 = kids.iter().map(|&k| self.node(k).bounds.area()).sum();
                    if total != n.point_count() || (area - n.bounds.area()).abs() > 1e-9 * n.bounds.area() {
                        return Err(format!("the children of {} do not tile it", n.name()));
                    }
                    for (q, &k) in kids.iter().enumerate() {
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
