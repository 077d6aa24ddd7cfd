//! # treestep
//!
//! A teaching visualizer for 2D spatial partitioning. A lesson (a JSON scene)
//! becomes a traced build or traversal of one of the lecture's structures:
//!
//! - [`bsp`]: BSP trees over segments, and the painter's order from an eye;
//! - [`aabb`]: AABB trees with a transform at every node, and RayHitSubTree;
//! - [`quadtree`]: point quadtrees (range, nearest, locate) and region
//!   quadtrees of pixel images;
//! - [`grid`]: uniform grids, and a ray walking them cell by cell.
//!
//! Every algorithm is written once, generic over a [`trace::Tracer`]; with
//! [`trace::NoTrace`] it costs nothing, and a [`trace::Recorder`] keeps the
//! steps for [`trace::Replay`] to rebuild any frame.

pub mod aabb;
#[cfg(feature = "app")]
pub mod app;
pub mod bsp;
pub mod export;
pub mod geom;
pub mod grid;
pub mod lesson;
pub mod lessons;
pub mod link;
mod prefetch;
pub mod progress;
pub mod quadtree;
pub mod render;
pub mod rng;
pub mod run;
pub mod trace;
