//! A BSP tree (binary space partition) over 2D segments.
//!
//! Each node picks a splitter segment; its line cuts the plane in two. The
//! segments on the splitter's left (its positive, front side) go to the front
//! child, those on its right to the back child, and a segment that crosses the
//! line is cut in two. Segments lying on the line stay at the node.
//!
//! Once built, the tree gives a correct drawing order from any eye point:
//! visit the subtree on the far side of each line, then the node, then the near
//! side (the painter's order, back to front), or the exact reverse.

mod build;
mod painter;
mod step;
mod validate;

pub use build::{classify, Class, SplitRule};
pub use painter::{Order, PaintScratch};
pub use step::{Branch, BspStep, EyeSide};

use crate::geom::Segment;

/// A node of the tree, by its index in [`BspTree::nodes`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize)]
pub struct NodeId(pub u32);

/// A fragment (an input segment or a piece cut from one), by its index in
/// [`BspTree::frags`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize)]
pub struct FragId(pub u32);

/// An input segment or a piece of one.
#[derive(Clone, Debug, PartialEq)]
pub struct Fragment {
    /// The input name, with `+` or `-` appended for each cut: `C+-`.
    pub name: String,
    pub seg: Segment,
    /// The supporting line: the input segment this piece came from. A cut
    /// piece splits along its parent's exact line, not a rounded copy of it.
    pub line: Segment,
    /// The index of the input segment it came from.
    pub source: u32,
    /// The fragment it was cut from.
    pub parent: Option<FragId>,
    /// Its front and back pieces, if it was cut.
    pub pieces: Option<[FragId; 2]>,
    /// The node that holds it, if it was not cut.
    pub node: Option<NodeId>,
}

/// A node: its splitter, then the fragments collinear with it.
#[derive(Clone, Debug, PartialEq)]
pub struct Node {
    frags_start: u32,
    frags_len: u32,
    pub front: Option<NodeId>,
    pub back: Option<NodeId>,
    pub parent: Option<NodeId>,
    pub depth: u32,
}

/// The tree, as flat arenas of fragments and nodes.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct BspTree {
    pub frags: Vec<Fragment>,
    pub nodes: Vec<Node>,
    node_frags: Vec<FragId>,
    /// Each node's splitting line, beside the nodes, so that a traversal
    /// reads 32 bytes per node and not a whole fragment (four coordinate
    /// arrays: see `painter::Lines`).
    node_lines: painter::Lines,
    /// What the visibility traversal reads at each node, 24 bytes, with one
    /// more entry at the end standing for "no node" (see `painter`).
    walk: Vec<painter::Walk>,
    pub root: Option<NodeId>,
}

impl BspTree {
    pub fn node(&self, id: NodeId) -> &Node {
        &self.nodes[id.0 as usize]
    }

    pub fn frag(&self, id: FragId) -> &Fragment {
        &self.frags[id.0 as usize]
    }

    /// The fragments held at a node: the splitter first, then the collinear
    /// ones in list order.
    pub fn node_frags(&self, id: NodeId) -> &[FragId] {
        let n = self.node(id);
        &self.node_frags[n.frags_start as usize..(n.frags_start + n.frags_len) as usize]
    }

    pub fn splitter(&self, id: NodeId) -> FragId {
        self.node_frags(id)[0]
    }

    /// The splitting line of a node.
    #[inline]
    pub fn line(&self, id: NodeId) -> Segment {
        self.node_lines.get(id.0 as usize)
    }

    /// The node's name: its splitter's name.
    pub fn node_name(&self, id: NodeId) -> &str {
        &self.frag(self.splitter(id)).name
    }

    /// The pieces left after every cut, in the order they were made.
    pub fn final_fragments(&self) -> impl Iterator<Item = FragId> + '_ {
        (0..self.frags.len() as u32)
            .map(FragId)
            .filter(|&f| self.frag(f).pieces.is_none())
    }
}
