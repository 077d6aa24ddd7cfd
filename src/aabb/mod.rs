//! An AABB tree (a bounding-volume hierarchy) with a transform at every node.
//!
//! A bounding shape completely encloses its object, so a ray that misses the
//! box cannot hit the object: one cheap box test can skip a whole subtree. As
//! in the slides, each node stores its transform `xf` (mapping its children, or
//! its polygon, into its parent's frame), its box `BB` in its own frame, and
//! `xfBB`, the box in its parent's frame.
//!
//! Boxes are kept by both of the slides' methods:
//! - **method 1, refit**: the min/max of the transformed points. Tight, but
//!   linear in the number of points;
//! - **method 2, transform the box**: the min/max of the transformed corners of
//!   `BB`. Constant time, but it adds slop, and the slop accumulates when
//!   transforms are nested.
//!
//! The ray query uses the method the tree was asked for; both are always
//! available for display.

mod build;
mod packed;
mod ray;
mod step;
mod validate;

pub use build::{SceneNode, ShapeDesc, SplitAxis};
pub use ray::{ChildOrder, RayHit, RayScratch, RayStats};
pub use step::{AabbStep, Axis, BoxFrame};

use crate::geom::{Aabb, DAffine2, DVec2};
use serde::Serialize;

/// A node, by its index in [`AabbTree::nodes`] (preorder).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
pub struct NodeId(pub u32);

/// Which of the slides' two methods gives the boxes the query tests.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BoxMethod {
    /// Method 1: the min/max of the transformed points.
    #[default]
    Refit,
    /// Method 2: the min/max of the transformed box corners.
    TransformBox,
}

/// A node's two boxes by one method.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NodeBoxes {
    /// In the node's own frame: its geometry, or the union of its children.
    pub bb: Aabb,
    /// In the parent's frame, after the node's transform.
    pub xf_bb: Aabb,
}

/// A group node (children) or a geometry node (a polygon).
#[derive(Clone, Debug, PartialEq)]
pub struct Node {
    /// Where its name lies in [`AabbTree::names`]; see [`AabbTree::name`].
    name: (u32, u32),
    /// Maps this node's frame into its parent's.
    pub xf: DAffine2,
    /// Whether `xf` is exactly the identity (then `BB == xfBB`).
    pub identity: bool,
    /// The boxes by method 1.
    pub refit: NodeBoxes,
    /// The boxes by method 2.
    pub transformed: NodeBoxes,
    pub parent: Option<NodeId>,
    pub depth: u32,
    children_start: u32,
    children_len: u32,
    /// The polygon of a geometry node.
    pub shape: Option<ShapeId>,
}

/// A polygon, by its index in [`AabbTree::shapes`]: the input order, which
/// also breaks ties between equally close hits.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
pub struct ShapeId(pub u32);

#[derive(Clone, Debug, PartialEq)]
pub struct Shape {
    pub node: NodeId,
    points_start: u32,
    points_len: u32,
    /// Maps world coordinates into the polygon's frame (for brute force).
    pub world_to_local: DAffine2,
}

/// The tree, as flat arenas.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct AabbTree {
    pub nodes: Vec<Node>,
    /// Every node's name, end to end (one allocation, not one per node).
    names: String,
    child_list: Vec<NodeId>,
    points: Vec<DVec2>,
    pub shapes: Vec<Shape>,
    pub root: Option<NodeId>,
    method: BoxMethod,
    /// What the ray query reads, packed tight (see [`packed`]).
    packed: packed::Packed,
}

impl AabbTree {
    /// Which method's boxes the ray query tests.
    pub fn method(&self) -> BoxMethod {
        self.method
    }

    pub fn node(&self, id: NodeId) -> &Node {
        &self.nodes[id.0 as usize]
    }

    /// A node's name: the lesson's, or `#k` for the k-th group a median
    /// split made.
    pub fn name(&self, id: NodeId) -> &str {
        let (a, b) = self.node(id).name;
        &self.names[a as usize..b as usize]
    }

    pub fn children(&self, id: NodeId) -> &[NodeId] {
        let n = self.node(id);
        &self.child_list[n.children_start as usize..(n.children_start + n.children_len) as usize]
    }

    pub fn shape(&self, id: ShapeId) -> &Shape {
        &self.shapes[id.0 as usize]
    }

    /// A polygon in its own frame.
    pub fn polygon(&self, id: ShapeId) -> &[DVec2] {
        let s = self.shape(id);
        &self.points[s.points_start as usize..(s.points_start + s.points_len) as usize]
    }

    /// The boxes the query uses at a node.
    #[inline]
    pub fn boxes(&self, id: NodeId) -> &NodeBoxes {
        let n = self.node(id);
        match self.method {
            BoxMethod::Refit => &n.refit,
            BoxMethod::TransformBox => &n.transformed,
        }
    }

    /// The map from a node's frame to the world.
    pub fn to_world(&self, id: NodeId) -> DAffine2 {
        let mut m = DAffine2::IDENTITY;
        let mut cur = Some(id);
        while let Some(c) = cur {
            let n = self.node(c);
            if !n.identity {
                m = n.xf * m;
            }
            cur = n.parent;
        }
        m
    }

    /// The map from a node's parent frame to the world.
    pub fn parent_to_world(&self, id: NodeId) -> DAffine2 {
        self.node(id).parent.map_or(DAffine2::IDENTITY, |p| self.to_world(p))
    }

    /// The extra area method 2 gives a node's `xfBB` over method 1.
    pub fn slop(&self, id: NodeId) -> f64 {
        let n = self.node(id);
        n.transformed.xf_bb.area() - n.refit.xf_bb.area()
    }
}
