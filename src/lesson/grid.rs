//! A grid lesson's fields: the bounds, the cells and the ray.

use super::*;
use serde::de::{self};
use serde::{Deserialize, Serialize};

/// A grid lesson: bounds, cell counts, and a ray to walk.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GridScene {
    pub bounds: Bounds,
    pub cells: Cells,
    pub ray: RayIn,
    /// Objects the grid holds, as in a flat AABB lesson; the ray tests
    /// those listed in the cells it walks.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub shapes: Option<NamedList<ShapeIn>>,
}

impl GridScene {
    /// Each object's polygon in the world.
    pub fn world_polygons(&self) -> Vec<Vec<crate::geom::DVec2>> {
        self.shapes
            .as_ref()
            .map_or_else(Vec::new, |s| s.0.iter().map(ShapeIn::world_points).collect())
    }
}

/// `[nx, ny]`: 1 to 4096 cells on each axis.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(try_from = "[u32; 2]", into = "[u32; 2]")]
pub struct Cells(pub u32, pub u32);

impl From<Cells> for [u32; 2] {
    fn from(c: Cells) -> Self {
        [c.0, c.1]
    }
}

impl TryFrom<[u32; 2]> for Cells {
    type Error = String;
    fn try_from([nx, ny]: [u32; 2]) -> Result<Self, String> {
        if !(1..=4096).contains(&nx) || !(1..=4096).contains(&ny) {
            return Err(format!("a grid needs 1 to 4096 cells on each axis, found [{nx}, {ny}]"));
        }
        Ok(Cells(nx, ny))
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename = "grid lesson")]
pub(super) struct GridLesson {
    pub(super) title: Title,
    #[allow(dead_code)]
    pub(super) kind: de::IgnoredAny,
    #[serde(default, deserialize_with = "super::values::intro")]
    pub(super) intro: String,
    /// Read on their own (see `notes.rs`).
    #[serde(default)]
    #[allow(dead_code)]
    pub(super) notes: de::IgnoredAny,
    /// Read on its own (see `load.rs`).
    #[serde(default)]
    #[allow(dead_code)]
    pub(super) show_steps: de::IgnoredAny,
    pub(super) bounds: Bounds,
    pub(super) cells: Cells,
    pub(super) ray: RayIn,
    pub(super) shapes: Option<NamedList<ShapeIn>>,
}
