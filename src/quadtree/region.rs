//! The region quadtree of a pixel image.

use super::{child_path, NodeId, RegionStep};
use crate::geom::{Aabb, DVec2};
use crate::trace::{NoTrace, Tracer};

/// A square of pixels: its top-left pixel (column, row from the top) and side.
#[derive(Clone, Debug, PartialEq)]
pub struct RegionNode {
    pub col: u32,
    pub row: u32,
    pub size: u32,
    pub depth: u8,
    pub path: u32,
    /// The NW child; the other three follow. 0 for a leaf.
    first_child: u32,
    /// How many pixels of the square are set.
    pub filled: u32,
}

impl RegionNode {
    pub fn is_leaf(&self) -> bool {
        self.first_child == 0
    }

    pub fn children(&self) -> Option<[NodeId; 4]> {
        (!self.is_leaf()).then(|| std::array::from_fn(|q| NodeId(self.first_child + q as u32)))
    }

    pub fn name(&self) -> String {
        super::path_name(self.depth, self.path)
    }

    /// Whether every pixel is set (meaningful for a uniform square).
    pub fn value(&self) -> bool {
        self.filled > 0
    }

    pub fn is_uniform(&self) -> bool {
        self.filled == 0 || self.filled == self.size * self.size
    }
}

/// A square image of `side × side` pixels (a power of two), split until every
/// leaf is one colour.
#[derive(Clone, Debug, PartialEq)]
pub struct RegionQuadtree {
    pub side: u32,
    /// Row-major, top row first.
    pub pixels: Vec<bool>,
    pub nodes: Vec<RegionNode>,
}

impl RegionQuadtree {
    /// `pixels` are the image row by row, top row first; `side` is a power of
    /// two.
    pub fn build(side: u32, pixels: Vec<bool>) -> RegionQuadtree {
        Self::build_traced(side, pixels, &mut NoTrace)
    }

    /// The build is a depth-first search with an explicit stack: pop a square,
    /// count its set pixels, and either keep it as a uniform leaf or split it
    /// and push its four quadrants.
    pub fn build_traced<T: Tracer<RegionStep>>(side: u32, pixels: Vec<bool>, t: &mut T) -> RegionQuadtree {
        assert_eq!(pixels.len(), (side * side) as usize, "the image must be side × side");
        // Summed-area table: sat[r][c] = set pixels above and left of (r, c).
        let w = side as usize + 1;
        let mut sat = vec![0u32; w * w];
        for r in 0..side as usize {
            for c in 0..side as usize {
                sat[(r + 1) * w + c + 1] =
                    pixels[r * side as usize + c] as u32 + sat[r * w + c + 1] + sat[(r + 1) * w + c] - sat[r * w + c];
            }
        }
        let count = |col: u32, row: u32, size: u32| {
            let (c0, r0, c1, r1) = (col as usize, row as usize, (col + size) as usize, (row + size) as usize);
            sat[r1 * w + c1] + sat[r0 * w + c0] - sat[r0 * w + c1] - sat[r1 * w + c0]
        };
        let mut tree = RegionQuadtree {
            side,
            pixels: Vec::new(),
            nodes: vec![RegionNode {
                col: 0,
                row: 0,
                size: side,
                depth: 0,
                path: 0,
                first_child: 0,
                filled: count(0, 0, side),
            }],
        };
        let mut stack = vec![NodeId(0)];
        t.step(RegionStep::Push { node: NodeId(0) });
        while let Some(id) = stack.pop() {
            t.step(RegionStep::Pop { node: id });
            let n = tree.nodes[id.0 as usize].clone();
            t.step(RegionStep::Count {
                node: id,
                filled: n.filled,
                total: n.size * n.size,
            });
            if n.is_uniform() {
                t.step(RegionStep::Leaf {
                    node: id,
                    value: n.value(),
                });
                continue;
            }
            t.step(RegionStep::Split { node: id });
            let first = tree.nodes.len() as u32;
            tree.nodes[id.0 as usize].first_child = first;
            let h = n.size / 2;
            for q in 0..4u32 {
                let (col, row) = (n.col + h * (q & 1), n.row + h * (q >> 1));
                tree.nodes.push(RegionNode {
                    col,
                    row,
                    size: h,
                    depth: n.depth + 1,
                    path: child_path(n.depth, n.path, q),
                    first_child: 0,
                    filled: count(col, row, h),
                });
            }
            for q in (0..4).rev() {
                stack.push(NodeId(first + q));
                t.step(RegionStep::Push {
                    node: NodeId(first + q),
                });
            }
        }
        tree.pixels = pixels;
        tree
    }

    pub fn node(&self, id: NodeId) -> &RegionNode {
        &self.nodes[id.0 as usize]
    }

    /// The leaves, in depth-first order (NW, NE, SW, SE).
    pub fn leaves(&self) -> Vec<NodeId> {
        let mut out = Vec::new();
        let mut stack = vec![NodeId(0)];
        while let Some(id) = stack.pop() {
            match self.node(id).children() {
                None => out.push(id),
                Some(k) => stack.extend(k.iter().rev()),
            }
        }
        out
    }

    /// A node's square in world coordinates: one unit per pixel, y up, so the
    /// top row of the image is at the top.
    pub fn world_box(&self, id: NodeId) -> Aabb {
        let n = self.node(id);
        let (x0, y1) = (n.col as f64, (self.side - n.row) as f64);
        Aabb::new(DVec2::new(x0, y1 - n.size as f64), DVec2::new(x0 + n.size as f64, y1))
    }

    pub fn pixel(&self, col: u32, row: u32) -> bool {
        self.pixels[(row * self.side + col) as usize]
    }

    /// Checks that the leaves are uniform and tile the image, and that no
    /// split square was uniform.
    pub fn validate(&self) -> Result<(), String> {
        let mut covered = vec![false; self.pixels.len()];
        for id in self.leaves() {
            let n = self.node(id);
            let v = self.pixel(n.col, n.row);
            for r in n.row..n.row + n.size {
                for c in n.col..n.col + n.size {
                    if self.pixel(c, r) != v {
                        return Err(format!("leaf {} is not uniform", n.name()));
                    }
                    if std::mem::replace(&mut covered[(r * self.side + c) as usize], true) {
                        return Err(format!("pixel ({c}, {r}) is in two leaves"));
                    }
                }
            }
        }
        if covered.iter().any(|c| !c) {
            return Err("some pixel is in no leaf".into());
        }
        if let Some(n) = self.nodes.iter().find(|n| !n.is_leaf() && n.is_uniform()) {
            return Err(format!("{} is uniform but was split", n.name()));
        }
        Ok(())
    }
}
