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

use crate::aabb::{BoxMethod, SplitAxis};
use crate::bsp::{Order, SplitRule};
use crate::geom::{trs, Aabb, DAffine2, DVec2};
use serde::de::{self, Deserializer, SeqAccess, Visitor};
use serde::{Deserialize, Serialize};
use std::fmt;
use std::path::Path;

/// The largest coordinate magnitude a lesson may use. Far beyond any scene,
/// and small enough that products of coordinates stay exact enough.
pub const MAX_COORD: f64 = 1e9;

/// A parsed, validated lesson.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Lesson {
    pub title: String,
    pub intro: String,
    #[serde(flatten)]
    pub scene: Scene,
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

// ----- Errors ---------------------------------------------------------------

/// A lesson that cannot be used, with where and why.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LessonError {
    pub file: String,
    /// The field, as a path: `segments[2].a`.
    pub field: Option<String>,
    /// 1-based line and column in the file, where known.
    pub position: Option<(usize, usize)>,
    pub message: String,
}

impl fmt::Display for LessonError {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(f, "{}", self.file)?;
        if let Some((l, c)) = self.position {
            write!(f, ":{l}:{c}")?;
        }
        if let Some(field) = &self.field {
            write!(f, ": field `{field}`")?;
        }
        write!(f, ": {}", self.message)
    }
}

impl std::error::Error for LessonError {}

// ----- Loading --------------------------------------------------------------

/// Reads and validates a lesson file.
pub fn load(path: &Path) -> Result<Lesson, LessonError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| LessonError {
        file: file.clone(),
        field: None,
        position: None,
        message: format!("cannot read the lesson: {e}"),
    })?;
    parse(&text, &file)
}

/// Validates lesson text; `file` names it in errors.
pub fn parse(text: &str, file: &str) -> Result<Lesson, LessonError> {
    #[derive(Deserialize)]
    #[serde(rename = "lesson")]
    struct Probe {
        kind: Kind,
    }
    #[derive(Deserialize)]
    #[serde(rename_all = "snake_case")]
    enum Kind {
        Bsp,
        Aabb,
        Quadtree,
        Grid,
    }
    let kind = read::<Probe>(text, file)?.kind;
    let at = |field: &str, message: String| LessonError {
        file: file.to_string(),
        field: Some(field.to_string()),
        position: find_key(text, field),
        message,
    };
    let (title, intro, scene) = match kind {
        Kind::Bsp => {
            let (t, i, sc) = read::<BspLesson>(text, file)?.split();
            (t, i, Scene::Bsp(sc))
        }
        Kind::Aabb => {
            let l: AabbLesson = read(text, file)?;
            let tree = match (l.shapes, l.root, l.build) {
                (Some(shapes), None, build) => Tree::Shapes {
                    shapes,
                    build: build.unwrap_or_default(),
                },
                (None, Some(root), None) => Tree::Hierarchy(root),
                (None, Some(_), Some(_)) => {
                    return Err(at(
                        "build",
                        "`build` applies only to `shapes`; a given `root` is used as it is".into(),
                    ))
                }
                (Some(_), Some(_), _) => {
                    return Err(at(
                        "root",
                        "give either `shapes` (built automatically) or `root` (a hierarchy), not both".into(),
                    ))
                }
                (None, None, _) => {
                    return Err(LessonError {
                        file: file.to_string(),
                        field: None,
                        position: None,
                        message: "an aabb lesson needs `shapes` (built automatically) or `root` (a hierarchy)".into(),
                    })
                }
            };
            let scene = AabbScene {
                tree,
                ray: l.ray,
                boxes: l.boxes,
                search: l.search,
            };
            (l.title, l.intro, Scene::Aabb(scene))
        }
        Kind::Quadtree => {
            let l: QuadtreeLesson = read(text, file)?;
            let scene = if let Some(image) = l.image {
                for (key, given) in [
                    ("bounds", l.bounds.is_some()),
                    ("capacity", l.capacity.is_some()),
                    ("max_depth", l.max_depth.is_some()),
                    ("points", l.points.is_some()),
                    ("query", l.query.is_some()),
                ] {
                    if given {
                        return Err(at(
                            key,
                            format!("an image lesson takes no `{key}`: the image is the whole scene"),
                        ));
                    }
                }
                QuadtreeScene::Image(image)
            } else {
                let need = |key: &str| LessonError {
                    file: file.to_string(),
                    field: Some(key.to_string()),
                    position: None,
                    message: format!("missing field `{key}` (or give an `image` instead)"),
                };
                let capacity = l.capacity.unwrap_or(1);
                if !(1..=1_000_000).contains(&capacity) {
                    return Err(at(
                        "capacity",
                        format!("capacity {capacity} is out of range (1 to 1000000)"),
                    ));
                }
                let max_depth = l.max_depth.unwrap_or(DEFAULT_MAX_DEPTH);
                if max_depth > MAX_QUADTREE_DEPTH {
                    return Err(at(
                        "max_depth",
                        format!("max_depth {max_depth} is out of range (0 to {MAX_QUADTREE_DEPTH})"),
                    ));
                }
                QuadtreeScene::Points(PointScene {
                    bounds: l.bounds.ok_or_else(|| need("bounds"))?,
                    capacity,
                    max_depth,
                    points: l.points.ok_or_else(|| need("points"))?,
                    query: l.query.ok_or_else(|| need("query"))?,
                })
            };
            (l.title, l.intro, Scene::Quadtree(scene))
        }
        Kind::Grid => {
            let l: GridLesson = read(text, file)?;
            let scene = GridScene {
                bounds: l.bounds,
                cells: l.cells,
                ray: l.ray,
            };
            (l.title, l.intro, Scene::Grid(scene))
        }
    };
    let lesson = Lesson {
        title: title.0,
        intro,
        scene,
    };
    check(&lesson, text, file)?;
    Ok(lesson)
}

fn read<T: for<'de> Deserialize<'de>>(text: &str, file: &str) -> Result<T, LessonError> {
    let mut de = serde_json::Deserializer::from_str(text);
    let value = serde_path_to_error::deserialize(&mut de).map_err(|e| {
        let path = e.path().to_string();
        json_error(file, (path != ".").then_some(path), e.into_inner())
    })?;
    de.end().map_err(|e| json_error(file, None, e))?;
    Ok(value)
}

fn json_error(file: &str, field: Option<String>, e: serde_json::Error) -> LessonError {
    let text = e.to_string();
    let message = match text.rfind(" at line ") {
        Some(i) if e.line() > 0 => text[..i].to_string(),
        _ => text,
    };
    LessonError {
        file: file.to_string(),
        field,
        position: (e.line() > 0).then(|| (e.line(), e.column())),
        message,
    }
}

/// The line:column of the first `"key":` in the text, for errors found after
/// reading.
fn find_key(text: &str, key: &str) -> Option<(usize, usize)> {
    let needle = format!("\"{key}\"");
    let mut from = 0;
    while let Some(i) = text[from..].find(&needle) {
        let at = from + i;
        let rest = text[at + needle.len()..].trim_start();
        if rest.starts_with(':') {
            let line = text[..at].matches('\n').count() + 1;
            let col = at - text[..at].rfind('\n').map_or(0, |n| n + 1) + 1;
            return Some((line, col));
        }
        from = at + needle.len();
    }
    None
}

/// Checks that need the whole lesson.
fn check(lesson: &Lesson, text: &str, file: &str) -> Result<(), LessonError> {
    let err = |field: &str, key: &str, message: String| LessonError {
        file: file.to_string(),
        field: Some(field.to_string()),
        position: find_key(text, key),
        message,
    };
    match &lesson.scene {
        Scene::Aabb(a) => {
            if let Tree::Hierarchy(root) = &a.tree {
                let mut seen = std::collections::HashMap::new();
                let mut stack = vec![(root, "root".to_string())];
                while let Some((n, path)) = stack.pop() {
                    if let Some(first) = seen.insert(n.name.0.clone(), path.clone()) {
                        return Err(err(
                            &format!("{path}.name"),
                            "root",
                            format!("duplicate name \"{}\" (also at {first})", n.name.0),
                        ));
                    }
                    if let NodeBody::Children(kids) = &n.body {
                        for (i, k) in kids.iter().enumerate().rev() {
                            stack.push((k, format!("{path}.children[{i}]")));
                        }
                    }
                }
            }
        }
        Scene::Quadtree(QuadtreeScene::Points(p)) => {
            for (i, pt) in p.points.0.iter().enumerate() {
                if !p.bounds.0.contains(pt.at.0) {
                    return Err(err(
                        &format!("points[{i}].at"),
                        "points",
                        format!("point \"{}\" lies outside the bounds", pt.name.0),
                    ));
                }
            }
        }
        _ => {}
    }
    Ok(())
}

// ----- Values ---------------------------------------------------------------

/// A point `[x, y]`: exactly two finite numbers within ±[`MAX_COORD`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct P2(pub DVec2);

impl Serialize for P2 {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        [self.0.x, self.0.y].serialize(s)
    }
}

fn check_coord<E: de::Error>(v: f64) -> Result<f64, E> {
    if !v.is_finite() || v.abs() > MAX_COORD {
        return Err(E::custom(format!(
            "coordinate {v} is out of range (at most {MAX_COORD:e} in size)"
        )));
    }
    Ok(v)
}

impl<'de> Deserialize<'de> for P2 {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = P2;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a point [x, y] of two numbers")
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<P2, A::Error> {
                let mut v = [0.0; 2];
                for (i, slot) in v.iter_mut().enumerate() {
                    *slot = seq
                        .next_element::<f64>()?
                        .ok_or_else(|| de::Error::custom(format!("a point needs 2 coordinates [x, y], found {i}")))?;
                    check_coord::<A::Error>(*slot)?;
                }
                if seq.next_element::<de::IgnoredAny>()?.is_some() {
                    return Err(de::Error::custom(
                        "a point needs exactly 2 coordinates [x, y], found more",
                    ));
                }
                Ok(P2(DVec2::new(v[0], v[1])))
            }
        }
        d.deserialize_seq(V)
    }
}

/// A name: non-empty, at most 64 characters, no control characters.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Serialize)]
pub struct Name(pub String);

impl<'de> Deserialize<'de> for Name {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let s = String::deserialize(d)?;
        if s.trim().is_empty() {
            return Err(de::Error::custom("a name must not be empty"));
        }
        if s.chars().count() > 64 || s.chars().any(char::is_control) {
            return Err(de::Error::custom(format!(
                "the name {s:?} is too long or has control characters (at most 64 characters)"
            )));
        }
        Ok(Name(s))
    }
}

/// Things in a list that must have distinct names.
pub trait Named {
    fn name(&self) -> &Name;
}

/// A list whose names are distinct.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(transparent)]
pub struct NamedList<T>(pub Vec<T>);

impl<'de, T: Deserialize<'de> + Named> Deserialize<'de> for NamedList<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let items = Vec::<T>::deserialize(d)?;
        let mut seen = std::collections::HashMap::new();
        for (i, it) in items.iter().enumerate() {
            if let Some(j) = seen.insert(&it.name().0, i) {
                return Err(de::Error::custom(format!(
                    "duplicate name \"{}\" (items {j} and {i})",
                    it.name().0
                )));
            }
        }
        Ok(NamedList(items))
    }
}

/// A number within `lo..=hi`; `what` names it in the error.
fn bounded<'de, D: Deserializer<'de>>(d: D, lo: f64, hi: f64, what: &str) -> Result<f64, D::Error> {
    let v = f64::deserialize(d)?;
    if !(lo..=hi).contains(&v) {
        return Err(de::Error::custom(format!("{what} {v} is out of range ({lo} to {hi})")));
    }
    Ok(v)
}

/// A lesson transform: scale, then rotate, then translate.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Transform {
    #[serde(default = "zero")]
    pub translate: P2,
    #[serde(default, deserialize_with = "degrees")]
    pub rotate_deg: f64,
    #[serde(default = "one", deserialize_with = "scale")]
    pub scale: P2,
}

fn zero() -> P2 {
    P2(DVec2::ZERO)
}
fn one() -> P2 {
    P2(DVec2::ONE)
}
fn degrees<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    bounded(d, -1e6, 1e6, "the angle")
}
fn scale<'de, D: Deserializer<'de>>(d: D) -> Result<P2, D::Error> {
    let s = P2::deserialize(d)?;
    if s.0.abs().min_element() < 1e-6 || s.0.abs().max_element() > 1e6 {
        return Err(de::Error::custom(
            "a scale must be nonzero (between 1e-6 and 1e6 in size) on both axes, so that it can be inverted",
        ));
    }
    Ok(s)
}

impl Default for Transform {
    fn default() -> Self {
        Transform {
            translate: zero(),
            rotate_deg: 0.0,
            scale: one(),
        }
    }
}

impl Transform {
    pub fn affine(&self) -> DAffine2 {
        trs(self.translate.0, self.rotate_deg, self.scale.0)
    }
}

/// A polygon of at least 3 points.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(transparent)]
pub struct Polygon(pub Vec<P2>);

impl<'de> Deserialize<'de> for Polygon {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let pts = Vec::<P2>::deserialize(d)?;
        if pts.len() < 3 {
            return Err(de::Error::custom(format!(
                "a polygon needs at least 3 points, found {}",
                pts.len()
            )));
        }
        Ok(Polygon(pts))
    }
}

impl Polygon {
    pub fn points(&self) -> Vec<DVec2> {
        self.0.iter().map(|p| p.0).collect()
    }
}

/// A ray: origin, a nonzero direction, and an optional far limit `max_t`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, try_from = "RawRay")]
pub struct RayIn {
    pub origin: P2,
    pub dir: P2,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_t: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename = "ray")]
struct RawRay {
    origin: P2,
    dir: P2,
    max_t: Option<f64>,
}

impl TryFrom<RawRay> for RayIn {
    type Error = String;
    fn try_from(r: RawRay) -> Result<Self, String> {
        if r.dir.0 == DVec2::ZERO {
            return Err("the ray's direction `dir` must not be zero".into());
        }
        if let Some(t) = r.max_t {
            if !(t > 0.0 && t.is_finite()) {
                return Err(format!("`max_t` must be a positive number, found {t}"));
            }
        }
        Ok(RayIn {
            origin: r.origin,
            dir: r.dir,
            max_t: r.max_t,
        })
    }
}

impl RayIn {
    pub fn ray(&self) -> crate::geom::Ray {
        crate::geom::Ray::with_max_t(self.origin.0, self.dir.0, self.max_t.unwrap_or(f64::INFINITY))
    }
}

/// A box `{"min": [x, y], "max": [x, y]}`. As bounds of a structure it must
/// have positive width and height.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "RawBox")]
pub struct Bounds(#[serde(serialize_with = "ser_box")] pub Aabb);

/// A query rectangle: min may equal max.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "RawBox")]
pub struct Rect(#[serde(serialize_with = "ser_box")] pub Aabb);

#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename = "box")]
struct RawBox {
    min: P2,
    max: P2,
}

fn ser_box<S: serde::Serializer>(b: &Aabb, s: S) -> Result<S::Ok, S::Error> {
    #[derive(Serialize)]
    struct B {
        min: P2,
        max: P2,
    }
    B {
        min: P2(b.min),
        max: P2(b.max),
    }
    .serialize(s)
}

impl TryFrom<RawBox> for Bounds {
    type Error = String;
    fn try_from(r: RawBox) -> Result<Self, String> {
        if r.min.0.x >= r.max.0.x || r.min.0.y >= r.max.0.y {
            return Err(format!(
                "bounds need min below max on both axes, found min [{}, {}] and max [{}, {}]",
                r.min.0.x, r.min.0.y, r.max.0.x, r.max.0.y
            ));
        }
        Ok(Bounds(Aabb::new(r.min.0, r.max.0)))
    }
}

impl TryFrom<RawBox> for Rect {
    type Error = String;
    fn try_from(r: RawBox) -> Result<Self, String> {
        if r.min.0.x > r.max.0.x || r.min.0.y > r.max.0.y {
            return Err(format!(
                "a rectangle needs min at most max on both axes, found min [{}, {}] and max [{}, {}]",
                r.min.0.x, r.min.0.y, r.max.0.x, r.max.0.y
            ));
        }
        Ok(Rect(Aabb::new(r.min.0, r.max.0)))
    }
}

/// The lesson title: any non-empty text.
#[derive(Clone, Debug, PartialEq)]
struct Title(String);

impl<'de> Deserialize<'de> for Title {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let s = String::deserialize(d)?;
        if s.trim().is_empty() {
            return Err(de::Error::custom("the title must not be empty"));
        }
        Ok(Title(s))
    }
}

// ----- BSP ------------------------------------------------------------------

/// A BSP lesson: segments, how to pick splitters, and an eye.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BspScene {
    pub segments: NamedList<SegmentIn>,
    pub splitter: SplitterIn,
    pub eye: P2,
    pub order: Order,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename = "bsp lesson")]
struct BspLesson {
    title: Title,
    #[allow(dead_code)]
    kind: de::IgnoredAny,
    #[serde(default)]
    intro: String,
    segments: NamedList<SegmentIn>,
    #[serde(default)]
    splitter: SplitterIn,
    eye: P2,
    #[serde(default)]
    order: Order,
}

impl BspLesson {
    fn split(self) -> (Title, String, BspScene) {
        let scene = BspScene {
            segments: self.segments,
            splitter: self.splitter,
            eye: self.eye,
            order: self.order,
        };
        (self.title, self.intro, scene)
    }
}

/// A named segment from `a` to `b`; its front is on its left. A zero-length
/// segment has no line to split by, so it is rejected.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "RawSegment")]
pub struct SegmentIn {
    pub name: Name,
    pub a: P2,
    pub b: P2,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename = "segment")]
struct RawSegment {
    name: Name,
    a: P2,
    b: P2,
}

impl TryFrom<RawSegment> for SegmentIn {
    type Error = String;
    fn try_from(r: RawSegment) -> Result<Self, String> {
        if r.a == r.b {
            return Err(format!(
                "segment \"{}\" has zero length (a == b), so it has no line to split by",
                r.name.0
            ));
        }
        Ok(SegmentIn {
            name: r.name,
            a: r.a,
            b: r.b,
        })
    }
}

impl Named for SegmentIn {
    fn name(&self) -> &Name {
        &self.name
    }
}

/// `{"rule": "first" | "random" | "least_splits", "seed": N}`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SplitterIn {
    #[serde(default)]
    pub rule: RuleName,
    #[serde(default)]
    pub seed: u64,
}

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RuleName {
    #[default]
    First,
    Random,
    LeastSplits,
}

impl SplitterIn {
    pub fn rule(&self) -> SplitRule {
        match self.rule {
            RuleName::First => SplitRule::First,
            RuleName::Random => SplitRule::Random { seed: self.seed },
            RuleName::LeastSplits => SplitRule::LeastSplits,
        }
    }
}

// ----- AABB -----------------------------------------------------------------

/// An AABB lesson: a tree (built from shapes, or given), and a ray.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct AabbScene {
    #[serde(flatten)]
    pub tree: Tree,
    pub ray: RayIn,
    pub boxes: BoxMethod,
    pub search: Search,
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
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename = "aabb lesson")]
struct AabbLesson {
    title: Title,
    #[allow(dead_code)]
    kind: de::IgnoredAny,
    #[serde(default)]
    intro: String,
    shapes: Option<NamedList<ShapeIn>>,
    root: Option<NodeIn>,
    build: Option<BuildIn>,
    ray: RayIn,
    #[serde(default)]
    boxes: BoxMethod,
    #[serde(default)]
    search: Search,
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
struct RawShape {
    name: Name,
    polygon: Polygon,
    #[serde(default)]
    transform: Transform,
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
struct RawNode {
    name: Name,
    #[serde(default)]
    transform: Transform,
    children: Option<Vec<NodeIn>>,
    polygon: Option<Polygon>,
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

// ----- Quadtree -------------------------------------------------------------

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
struct QuadtreeLesson {
    title: Title,
    #[allow(dead_code)]
    kind: de::IgnoredAny,
    #[serde(default)]
    intro: String,
    bounds: Option<Bounds>,
    capacity: Option<u32>,
    max_depth: Option<u8>,
    points: Option<NamedList<PointIn>>,
    query: Option<QueryIn>,
    image: Option<ImageIn>,
}

// ----- Grid -----------------------------------------------------------------

/// A grid lesson: bounds, cell counts, and a ray to walk.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GridScene {
    pub bounds: Bounds,
    pub cells: Cells,
    pub ray: RayIn,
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
struct GridLesson {
    title: Title,
    #[allow(dead_code)]
    kind: de::IgnoredAny,
    #[serde(default)]
    intro: String,
    bounds: Bounds,
    cells: Cells,
    ray: RayIn,
}
