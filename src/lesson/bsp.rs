//! A BSP lesson's fields: segments, the splitter rule, the eye and the order.

use super::*;
use crate::bsp::{Order, SplitRule};
use serde::de::{self};
use serde::{Deserialize, Serialize};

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
pub(super) struct BspLesson {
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
    pub(super) segments: NamedList<SegmentIn>,
    #[serde(default)]
    pub(super) splitter: SplitterIn,
    pub(super) eye: P2,
    #[serde(default)]
    pub(super) order: Order,
}

impl BspLesson {
    pub(super) fn split(self) -> (Title, String, BspScene) {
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
pub(super) struct RawSegment {
    pub(super) name: Name,
    pub(super) a: P2,
    pub(super) b: P2,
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
