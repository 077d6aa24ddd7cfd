//! An AABB lesson's fields: shapes or a transform hierarchy, the box method, the ray and the search.

use super::*;
use crate::aabb::{Bound, BoxMethod, Cull, SplitAxis};
use serde::de::{self};
use serde::{Deserialize, Serialize};

/// An AABB lesson: a tree (built from shapes, or given), and a ray.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct AabbScene {
    #[serde(flatten)]
    pub tree: Tree,
    /// What is asked of the tree: a ray's closest hit, or which shapes collide.
    #[serde(flatten)]
    pub query: AabbQuery,
    pub boxes: BoxMethod,
    pub search: Search,
    /// When a box out of the ray's reach is skipped: at its pop, as the
    /// slides' recursion does (the default), or at its push.
    #[serde(skip_serializing_if = "is_default")]
    pub cull: Cull,
    /// Draw each box test axis by axis: the x slab, the y slab, where the
    /// ray is in each, and `tin = max`, `tout = min`.
    #[serde(skip_serializing_if = "is_default")]
    pub slabs: bool,
    /// The ray tracer loop's bound before each object (brute force only).
    #[serde(skip_serializing_if = "is_default")]
    pub bound: Bound,
}

pub(super) fn is_default<T: Default + PartialEq>(v: &T) -> bool {
    *v == T::default()
}

/// Where an AABB lesson's tree comes from.
#[derive(Clone, Debug, PartialEq)]
pub enum Tree {
    /// Built automatically by median split.
    Shapes { shapes: NamedList<ShapeIn>, build: BuildIn },
    /// Given as a scene hierarchy.
    Hierarchy(NodeIn),
}

/// As a lesson file has it: `shapes` and `build`, or `root`.
impl Serialize for Tree {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut m = s.serialize_map(None)?;
        match self {
            Tree::Shapes { shapes, build } => {
                m.serialize_entry("shapes", shapes)?;
                m.serialize_entry("build", build)?;
            }
            Tree::Hierarchy(root) => m.serialize_entry("root", root)?,
        }
        m.end()
    }
}

/// What an AABB lesson asks of its tree.
#[derive(Clone, Debug, PartialEq)]
pub enum AabbQuery {
    /// The closest hit of a ray.
    Ray(RayIn),
    /// Every pair of shapes that collide.
    Collide(Collide),
    /// A ray for every pixel of a 1D camera.
    Camera(CameraIn),
}

/// A camera that sees the scene as a row of pixels: "for ray in camera:
/// image[pixel] = Trace(ray)".
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, try_from = "RawCamera")]
pub struct CameraIn {
    pub eye: P2,
    /// Where the middle of the view points.
    pub look: P2,
    pub fov_deg: f64,
    pub pixels: u32,
}

/// The most pixels a camera may have.
pub const MAX_PIXELS: u32 = 4096;

#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename = "camera")]
pub(super) struct RawCamera {
    pub(super) eye: P2,
    pub(super) look: P2,
    pub(super) fov_deg: f64,
    pub(super) pixels: u64,
}

impl TryFrom<RawCamera> for CameraIn {
    type Error = String;
    fn try_from(r: RawCamera) -> Result<Self, String> {
        if r.look.0.length() < 1e-9 {
            return Err("the camera's `look` direction must not be zero".into());
        }
        if !(r.fov_deg >= 0.01 && r.fov_deg <= 179.0) {
            return Err(format!(
                "`fov_deg` must be from 0.01 to 179 degrees, found {}",
                r.fov_deg
            ));
        }
        let Some(pixels) = u32::try_from(r.pixels).ok().filter(|p| (1..=MAX_PIXELS).contains(p)) else {
            return Err(format!("`pixels` must be from 1 to {MAX_PIXELS}, found {}", r.pixels));
        };
        Ok(CameraIn {
            eye: r.eye,
            look: r.look,
            fov_deg: r.fov_deg,
            pixels,
        })
    }
}

impl CameraIn {
    /// Pixel `i`'s ray, left to right as seen from the eye: from the eye at
    /// `atan2(look) + fov/2 - (i + 0.5) fov/n`, with no far limit.
    pub fn ray(&self, i: u32) -> crate::geom::Ray {
        crate::geom::Ray::new(self.eye.0, crate::geom::DVec2::from_angle(self.angle(i)))
    }

    /// Pixel `i`'s angle, in radians.
    pub fn angle(&self, i: u32) -> f64 {
        let fov = self.fov_deg.to_radians();
        self.look.0.y.atan2(self.look.0.x) + fov / 2.0 - (i as f64 + 0.5) * fov / self.pixels as f64
    }
}

/// As a lesson file has it: `"ray": {...}` or `"collide": "pairs"`.
impl Serialize for AabbQuery {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut m = s.serialize_map(None)?;
        match self {
            AabbQuery::Ray(r) => m.serialize_entry("ray", r)?,
            AabbQuery::Collide(c) => m.serialize_entry("collide", c)?,
            AabbQuery::Camera(c) => m.serialize_entry("camera", c)?,
        }
        m.end()
    }
}

impl AabbQuery {
    /// The ray, for a ray query.
    pub fn ray(&self) -> Option<&RayIn> {
        match self {
            AabbQuery::Ray(r) => Some(r),
            _ => None,
        }
    }

    pub fn ray_mut(&mut self) -> Option<&mut RayIn> {
        match self {
            AabbQuery::Ray(r) => Some(r),
            _ => None,
        }
    }
}

/// Which collisions are found.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Collide {
    /// Every pair of shapes whose polygons overlap.
    Pairs,
}

/// How the ray is tested.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Search {
    /// RayHitSubTree over the AABB tree.
    #[default]
    Tree,
    /// The ray tracer loop: every object in the scene.
    BruteForce,
    /// RayHitSubTree, visiting the child whose box the ray enters first first.
    TreeNearFirst,
}

#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BuildIn {
    #[serde(default)]
    pub split: SplitAxis,
    /// How each median is found: `quickselect` (the default) or `sort`.
    #[serde(default, skip_serializing_if = "is_default")]
    pub select: crate::aabb::Select,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename = "aabb lesson")]
pub(super) struct AabbLesson {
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
    pub(super) shapes: Option<NamedList<ShapeIn>>,
    pub(super) root: Option<NodeIn>,
    pub(super) build: Option<BuildIn>,
    pub(super) ray: Option<RayIn>,
    pub(super) collide: Option<Collide>,
    pub(super) camera: Option<CameraIn>,
    #[serde(default)]
    pub(super) boxes: BoxMethod,
    #[serde(default)]
    pub(super) search: Search,
    #[serde(default)]
    pub(super) cull: Cull,
    #[serde(default)]
    pub(super) slabs: bool,
    #[serde(default)]
    pub(super) bound: Bound,
}

/// A polygon with its transform, for the automatic build. Names starting with
/// `#` are kept for the groups the build makes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "RawShape")]
pub struct ShapeIn {
    pub name: Name,
    pub polygon: Polygon,
    pub transform: Transform,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename = "shape")]
pub(super) struct RawShape {
    pub(super) name: Name,
    pub(super) polygon: Polygon,
    #[serde(default)]
    pub(super) transform: Transform,
}

impl TryFrom<RawShape> for ShapeIn {
    type Error = String;
    fn try_from(r: RawShape) -> Result<Self, String> {
        if r.name.0.starts_with('#') {
            return Err(format!(
                "shape name \"{}\" starts with `#`, which is kept for the groups of the built tree",
                r.name.0
            ));
        }
        Ok(ShapeIn {
            name: r.name,
            polygon: r.polygon,
            transform: r.transform,
        })
    }
}

impl ShapeIn {
    /// The polygon's points in the world: its transform applied.
    pub fn world_points(&self) -> Vec<crate::geom::DVec2> {
        let m = self.transform.affine();
        self.polygon.points().iter().map(|&p| m.transform_point2(p)).collect()
    }
}

impl Named for ShapeIn {
    fn name(&self) -> &Name {
        &self.name
    }
}

/// A node of a given hierarchy: children or a polygon, and the transform that
/// maps it into its parent's frame.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "RawNode")]
pub struct NodeIn {
    pub name: Name,
    pub transform: Transform,
    #[serde(flatten)]
    pub body: NodeBody,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum NodeBody {
    Children(Vec<NodeIn>),
    Polygon(Polygon),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename = "node")]
pub(super) struct RawNode {
    pub(super) name: Name,
    #[serde(default)]
    pub(super) transform: Transform,
    pub(super) children: Option<Vec<NodeIn>>,
    pub(super) polygon: Option<Polygon>,
}

impl TryFrom<RawNode> for NodeIn {
    type Error = String;
    fn try_from(r: RawNode) -> Result<Self, String> {
        let body = match (r.children, r.polygon) {
            (Some(c), None) => NodeBody::Children(c),
            (None, Some(p)) => NodeBody::Polygon(p),
            _ => {
                return Err(format!(
                    "node \"{}\" needs exactly one of `children` (a group) or `polygon` (geometry)",
                    r.name.0
                ))
            }
        };
        Ok(NodeIn {
            name: r.name,
            transform: r.transform,
            body,
        })
    }
}
