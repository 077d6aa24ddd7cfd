//! The lesson file: a JSON scene, its schema, and its validation.
//!
//! A lesson has a `title`, a `kind` (`bsp`, `aabb`, `quadtree` or `grid`), an
//! optional `intro` paragraph, and the fields of its kind (see
//! `docs/lessons.md`). Unknown fields are errors, and every error names the
//! file, the field and the line:column where it was found.
//!
//! Checks that concern one value (a point, a polygon, a ray, a list of names)
//! run while the JSON is read, so the error points at that value. World
//! coordinates have y pointing up.

use serde::Serialize;

mod error;
pub use error::*;
mod explain;
mod load;
pub use load::*;
mod values;
pub use values::*;
mod bsp;
pub use bsp::*;
mod aabb;
pub use aabb::*;
mod quadtree;
pub use quadtree::*;
mod grid;
pub use grid::*;
mod notes;
pub use notes::{Note, Show, MAX_NOTE, MAX_NOTES};

/// The largest coordinate magnitude a lesson may use. Far beyond any scene,
/// and small enough that products of coordinates stay exact enough.
pub const MAX_COORD: f64 = 1e9;
/// The shortest ray direction: shorter ones lose their angle when normalised.
pub const MIN_DIR: f64 = 1e-6;
/// The most a hierarchy's transforms may scale, all the way down a path
/// (and the least, 1 / this), so that world boxes and areas stay finite.
pub const MAX_PATH_SCALE: f64 = 1e6;

/// A parsed, validated lesson.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Lesson {
    pub title: String,
    pub intro: String,
    #[serde(flatten)]
    pub scene: Scene,
    /// The lecturer's notes, each tied to a step.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub notes: Vec<Note>,
    /// The steps that get a frame (as the trace names their ops), for a
    /// lesson whose every step would be too many frames: the others are
    /// still made, between the frames. Empty: every step.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub show_steps: Vec<String>,
}

/// The kind of lesson, with its fields.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Scene {
    Bsp(BspScene),
    Aabb(AabbScene),
    Quadtree(QuadtreeScene),
    Grid(GridScene),
}

/// Runs `$body` with `$s` bound to `$scene`'s own kind's value (`&BspScene`,
/// `&mut AabbScene`, ...).
///
/// This is the one list of lesson kinds that the layers above read: each
/// layer reaches a kind through its own trait (`run::Runs`,
/// `app::edit::Editable`), implemented in that kind's own file, and none of
/// them matches on the kind. A new structure adds its `Scene` variant and its
/// line here.
#[macro_export]
macro_rules! with_scene {
    ($scene:expr, $s:ident => $body:expr) => {
        match $scene {
            $crate::lesson::Scene::Bsp($s) => $body,
            $crate::lesson::Scene::Aabb($s) => $body,
            $crate::lesson::Scene::Quadtree($s) => $body,
            $crate::lesson::Scene::Grid($s) => $body,
        }
    };
}

impl Scene {
    pub fn kind(&self) -> &'static str {
        match self {
            Scene::Bsp(_) => "bsp",
            Scene::Aabb(_) => "aabb",
            Scene::Quadtree(_) => "quadtree",
            Scene::Grid(_) => "grid",
        }
    }
}
