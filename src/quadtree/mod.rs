//! Quadtrees: the plane cut into four quadrants, again and again, only where
//! something is there.
//!
//! - A **point (PR) quadtree** stores points in buckets. A cell holding more
//!   than `capacity` points splits into four equal quadrants, until
//!   `max_depth`, so dense regions get small cells and empty ones stay large.
//! - A **region quadtree** of a pixel image splits every square that is not all
//!   one colour, so that every leaf is uniform: the 2D picture of an octree of
//!   voxels.
//!
//! Quadrants are numbered NW, NE, SW, SE. A point on a dividing line belongs to
//! the east or north side; the outer bounds are closed.

mod point;
mod query;
mod region;
mod step;

pub use point::{PointQuadtree, QuadNode};
pub use query::{Entry, Frontier, Located, NearestQueue};
pub use region::{RegionNode, RegionQuadtree};
pub use step::{QuadItem, QuadStep, RegionStep, POINT_ITEM};

use serde::Serialize;

/// A node, by its index in the tree's node arena.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
pub struct NodeId(pub u32);

/// The quadrant names, in child order.
pub const QUADRANTS: [&str; 4] = ["NW", "NE", "SW", "SE"];

/// A node's name from its path: `root`, or the quadrants from the root down,
/// joined by dots (`NW.SE`).
pub fn path_name(depth: u8, path: u32) -> String {
    if depth == 0 {
        return "root".to_string();
    }
    (0..depth)
        .map(|l| QUADRANTS[((path >> (2 * l)) & 3) as usize])
        .collect::<Vec<_>>()
        .join(".")
}

/// The path of child `q` of a node at `depth` with `path`.
pub(crate) fn child_path(depth: u8, path: u32, q: u32) -> u32 {
    path | (q << (2 * depth))
}
