//! The values a lesson is made of: points, names, named lists, transforms, polygons, rays and boxes, each checked as it is read.

use super::*;
use crate::geom::{trs, Aabb, DAffine2, DVec2};
use serde::de::{self, Deserializer, SeqAccess, Visitor};
use serde::{Deserialize, Serialize};
use std::fmt;

/// A point `[x, y]`: exactly two finite numbers within ±[`MAX_COORD`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct P2(pub DVec2);

impl Serialize for P2 {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        [self.0.x, self.0.y].serialize(s)
    }
}

pub(super) fn check_coord<E: de::Error>(v: f64) -> Result<f64, E> {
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

/// A list whose names are distinct. It is shared, not copied, when a
/// lesson is cloned (for the undo history, a drag's start, each run), so an
/// edit that leaves the list alone costs nothing at 100,000 points; an edit
/// of one element copies the list once, through [`NamedList::make_mut`].
#[derive(Clone, Debug, Serialize)]
#[serde(transparent)]
pub struct NamedList<T>(pub std::sync::Arc<Vec<T>>);

impl<T> NamedList<T> {
    pub fn new(items: Vec<T>) -> Self {
        NamedList(std::sync::Arc::new(items))
    }
}

impl<T: Clone> NamedList<T> {
    /// The list to change, copied first if another lesson shares it.
    pub fn make_mut(&mut self) -> &mut Vec<T> {
        std::sync::Arc::make_mut(&mut self.0)
    }
}

impl<T: PartialEq> PartialEq for NamedList<T> {
    fn eq(&self, o: &Self) -> bool {
        std::sync::Arc::ptr_eq(&self.0, &o.0) || self.0 == o.0
    }
}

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
        Ok(NamedList::new(items))
    }
}

/// A number within `lo..=hi`; `what` names it in the error.
pub(super) fn bounded<'de, D: Deserializer<'de>>(d: D, lo: f64, hi: f64, what: &str) -> Result<f64, D::Error> {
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

pub(super) fn zero() -> P2 {
    P2(DVec2::ZERO)
}
pub(super) fn one() -> P2 {
    P2(DVec2::ONE)
}
pub(super) fn degrees<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    bounded(d, -1e6, 1e6, "the angle")
}
pub(super) fn scale<'de, D: Deserializer<'de>>(d: D) -> Result<P2, D::Error> {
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
pub(super) struct RawRay {
    pub(super) origin: P2,
    pub(super) dir: P2,
    pub(super) max_t: Option<f64>,
}

impl TryFrom<RawRay> for RayIn {
    type Error = String;
    fn try_from(r: RawRay) -> Result<Self, String> {
        if r.dir.0 == DVec2::ZERO {
            return Err("the ray's direction `dir` must not be zero".into());
        }
        let len = r.dir.0.length();
        if len < MIN_DIR {
            return Err(format!(
                "the ray's direction `dir` is too short to normalise (length {len:.1e}; at least {MIN_DIR:e})"
            ));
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
pub(super) struct RawBox {
    pub(super) min: P2,
    pub(super) max: P2,
}

pub(super) fn ser_box<S: serde::Serializer>(b: &Aabb, s: S) -> Result<S::Ok, S::Error> {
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
pub(super) struct Title(pub(super) String);

impl<'de> Deserialize<'de> for Title {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let s = String::deserialize(d)?;
        if s.trim().is_empty() {
            return Err(de::Error::custom("the title must not be empty"));
        }
        prose(&s, "the title").map_err(de::Error::custom)?;
        Ok(Title(s))
    }
}

/// The intro: any text without control characters but line breaks and tabs.
pub(super) fn intro<'de, D: Deserializer<'de>>(d: D) -> Result<String, D::Error> {
    let s = String::deserialize(d)?;
    prose(&s, "the intro").map_err(de::Error::custom)?;
    Ok(s)
}

/// Text shown on slides: a control character has no glyph, and no place in
/// an SVG.
pub(super) fn prose(s: &str, what: &str) -> Result<(), String> {
    match s.chars().find(|&c| c.is_control() && !matches!(c, '\n' | '\t')) {
        Some(c) => Err(format!("{what} has a control character, U+{:04X}", c as u32)),
        None => Ok(()),
    }
}
