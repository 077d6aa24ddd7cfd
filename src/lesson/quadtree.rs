//! A quadtree lesson's fields: points and a query, or a pixel image.

use super::*;
use crate::quadtree::NearestQueue;
use serde::de::{self};
use serde::{Deserialize, Serialize};

/// A quadtree lesson: points and a query, or a pixel image.
#[derive(Clone, Debug, PartialEq)]
pub enum QuadtreeScene {
    Points(PointScene),
    Image(ImageIn),
}

/// As a lesson file has it: the point scene's fields, or `image`.
impl Serialize for QuadtreeScene {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        match self {
            QuadtreeScene::Points(p) => p.serialize(s),
            QuadtreeScene::Image(im) => {
                let mut m = s.serialize_map(Some(1))?;
                m.serialize_entry("image", im)?;
                m.end()
            }
        }
    }
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PointScene {
    pub bounds: Bounds,
    pub capacity: u32,
    pub max_depth: u8,
    pub points: NamedList<PointIn>,
    pub query: QueryIn,
    /// What a nearest-neighbour search queues: everything it meets (the
    /// default), or only the contenders.
    #[serde(skip_serializing_if = "is_default")]
    pub queue: NearestQueue,
}

/// The deepest a point quadtree may go.
pub const MAX_QUADTREE_DEPTH: u8 = 16;
/// The default depth limit.
pub const DEFAULT_MAX_DEPTH: u8 = 8;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PointIn {
    pub name: Name,
    pub at: P2,
}

impl Named for PointIn {
    fn name(&self) -> &Name {
        &self.name
    }
}

/// `{"range": {"min", "max"}}`, `{"nearest": [x, y]}` or `{"locate": [x, y]}`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum QueryIn {
    Range(Rect),
    Nearest(P2),
    Locate(P2),
}

/// Rows of `#` (set) and `.` (clear), top row first: a square whose side is a
/// power of two, at most 1024.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "Vec<String>", into = "Vec<String>")]
pub struct ImageIn {
    pub side: u32,
    /// Row-major, top row first.
    pub pixels: Vec<bool>,
}

impl From<ImageIn> for Vec<String> {
    fn from(im: ImageIn) -> Vec<String> {
        im.pixels
            .chunks(im.side as usize)
            .map(|r| r.iter().map(|&p| if p { '#' } else { '.' }).collect())
            .collect()
    }
}

impl TryFrom<Vec<String>> for ImageIn {
    type Error = String;
    fn try_from(rows: Vec<String>) -> Result<Self, String> {
        let side = rows.len();
        if side == 0 || !side.is_power_of_two() || side > 1024 {
            return Err(format!(
                "an image needs a power-of-two number of rows (1 to 1024), found {side}"
            ));
        }
        let mut pixels = Vec::with_capacity(side * side);
        for (r, row) in rows.iter().enumerate() {
            let n = row.chars().count();
            if n != side {
                return Err(format!(
                    "the image is not square: row {r} has {n} pixels, but there are {side} rows"
                ));
            }
            for (c, ch) in row.chars().enumerate() {
                pixels.push(match ch {
                    '#' => true,
                    '.' => false,
                    _ => return Err(format!("row {r}, column {c}: pixel {ch:?} must be `#` or `.`")),
                });
            }
        }
        Ok(ImageIn {
            side: side as u32,
            pixels,
        })
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename = "quadtree lesson")]
pub(super) struct QuadtreeLesson {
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
    pub(super) bounds: Option<Bounds>,
    // Read wide, so that any whole number gets the range message.
    pub(super) capacity: Option<u64>,
    pub(super) max_depth: Option<u64>,
    pub(super) points: Option<NamedList<PointIn>>,
    pub(super) query: Option<QueryIn>,
    pub(super) queue: Option<NearestQueue>,
    pub(super) image: Option<ImageIn>,
}
