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

mod bound;
mod build;
mod collide;
mod packed;
mod ray;
mod select;
mod step;
mod validate;

pub use bound::{Bound, ShapeBound};
pub use build::{SceneNode, ShapeDesc, SplitAxis};
pub use collide::{polygons_overlap, CollideStats};
pub use ray::{ChildOrder, Cull, RayHit, RayOptions, RayScratch, RayStats};
pub use select::Select;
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
    Refit = 0,
    /// Method 2: the min/max of the transformed box corners.
    TransformBox = 1,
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
///
/// The boxes and the transform live beside the nodes, in the tree (see
/// [`AabbTree::boxes_by`] and [`AabbTree::xf`]), so that a node is a few
/// links and a node whose transform is the identity stores no transform.
#[derive(Clone, Debug, PartialEq)]
pub struct Node {
    /// Where its name lies in [`AabbTree::names`]; see [`AabbTree::name`].
    name: (u32, u32),
    pub parent: Option<NodeId>,
    pub depth: u32,
    /// A group: its children in `child_list`. A geometry node: its
    /// polygon's points in `points`.
    first: u32,
    len: u32,
    /// The polygon of a geometry node.
    pub shape: Option<ShapeId>,
    /// Index into `AabbTree::frames`, or `u32::MAX` where `xf` is
    /// exactly the identity (then `BB == xfBB`).
    frame: u32,
}

/// A node's transform and, by each method, its box in its parent's frame:
/// kept only for nodes whose transform is not the identity.
#[derive(Clone, Copy, Debug, PartialEq)]
struct NodeFrame {
    /// Maps the node's frame into its parent's.
    xf: DAffine2,
    /// `xfBB` by method 1 and by method 2.
    xf_bb: [Aabb; 2],
}

/// A polygon, by its index in [`AabbTree::shapes`]: the input order, which
/// also breaks ties between equally close hits.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
pub struct ShapeId(pub u32);

#[derive(Clone, Debug, PartialEq)]
pub struct Shape {
    pub node: NodeId,
    /// Its map from world coordinates, in [`AabbTree::world_maps`].
    world: u32,
}

/// The tree, as flat arenas.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct AabbTree {
    pub nodes: Vec<Node>,
    /// Each node's own-frame box `BB`, by method 1 and by method 2.
    bbs: Vec<[Aabb; 2]>,
    /// The transforms that are not the identity, with their `xfBB`s.
    frames: Vec<NodeFrame>,
    /// The distinct maps from world coordinates into a polygon's frame.
    world_maps: Vec<DAffine2>,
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
        match n.shape {
            Some(_) => &[],
            None => &self.child_list[n.first as usize..(n.first + n.len) as usize],
        }
    }

    pub fn shape(&self, id: ShapeId) -> &Shape {
        &self.shapes[id.0 as usize]
    }

    /// Maps world coordinates into a polygon's frame (for brute force).
    pub fn world_to_local(&self, id: ShapeId) -> DAffine2 {
        self.world_maps[self.shape(id).world as usize]
    }

    /// A polygon in its own frame.
    pub fn polygon(&self, id: ShapeId) -> &[DVec2] {
        let n = self.node(self.shape(id).node);
        &self.points[n.first as usize..(n.first + n.len) as usize]
    }

    /// The boxes the query uses at a node.
    #[inline]
    pub fn boxes(&self, id: NodeId) -> NodeBoxes {
        self.boxes_by(id, self.method)
    }

    /// A node's boxes by either method.
    #[inline]
    pub fn boxes_by(&self, id: NodeId, method: BoxMethod) -> NodeBoxes {
        let m = method as usize;
        let bb = self.bbs[id.0 as usize][m];
        let xf_bb = self.frame(id).map_or(bb, |f| f.xf_bb[m]);
        NodeBoxes { bb, xf_bb }
    }

    fn frame(&self, id: NodeId) -> Option<&NodeFrame> {
        self.frames.get(self.node(id).frame as usize)
    }

    /// Maps this node's frame into its parent's.
    pub fn xf(&self, id: NodeId) -> DAffine2 {
        self.frame(id).map_or(DAffine2::IDENTITY, |f| f.xf)
    }

    /// Whether the node's transform is exactly the identity (then
    /// `BB == xfBB`, and the query makes one box test, not two).
    pub fn is_identity(&self, id: NodeId) -> bool {
        self.node(id).frame == packed::NONE
    }

    /// The map from a node's frame to the world.
    pub fn to_world(&self, id: NodeId) -> DAffine2 {
        let mut m = DAffine2::IDENTITY;
        let mut cur = Some(id);
        while let Some(c) = cur {
            if let Some(f) = self.frame(c) {
                m = f.xf * m;
            }
            cur = self.node(c).parent;
        }
        m
    }

    /// The map from a node's parent frame to the world.
    pub fn parent_to_world(&self, id: NodeId) -> DAffine2 {
        self.node(id).parent.map_or(DAffine2::IDENTITY, |p| self.to_world(p))
    }

    /// The extra area method 2 gives a node's `xfBB` over method 1.
    pub fn slop(&self, id: NodeId) -> f64 {
        self.boxes_by(id, BoxMethod::TransformBox).xf_bb.area() - self.boxes_by(id, BoxMethod::Refit).xf_bb.area()
    }
}
