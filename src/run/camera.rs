//! An AABB lesson with a camera: "for ray in camera: image[pixel] =
//! Trace(ray)", each pixel's ray traced by the lesson's search.

use super::{aabb, TraceFields, TraceWriter};
use crate::aabb::{AabbStep, AabbTree, NodeId, ShapeBound};
use crate::lesson::{AabbScene, CameraIn};
use crate::trace::{NoTrace, Overflow};
use serde_json::json;
use std::io;
use std::sync::Arc;

/// The tree and the image of a camera lesson: a `pixel` step per pixel,
/// with its hit and its tests.
#[derive(Clone, Debug)]
pub struct CameraRun {
    pub scene: AabbScene,
    pub camera: CameraIn,
    pub tree: Arc<AabbTree>,
    /// The build's steps, for the trace (the frames start from the built
    /// tree).
    pub build: Arc<Vec<AabbStep>>,
    /// One `pixel` step per pixel, left to right.
    pub query: Vec<AabbStep>,
    pub bounds: Arc<Vec<ShapeBound>>,
}

pub(super) fn run(a: &AabbScene, cam: &CameraIn, limit: usize) -> Result<CameraRun, Overflow> {
    let (tree, build) = aabb::build_tree(a, limit)?;
    image(a, cam, Arc::new(tree), Arc::new(build), None, limit)
}

/// After an edit that kept the tree (the camera moved), only the image is
/// made again.
pub(super) fn rerun(prev: &CameraRun, a: &AabbScene, cam: &CameraIn, limit: usize) -> Result<CameraRun, Overflow> {
    if prev.scene.tree == a.tree && prev.scene.boxes == a.boxes && prev.build.len() <= limit {
        let bounds = (!prev.bounds.is_empty()).then(|| prev.bounds.clone());
        image(a, cam, prev.tree.clone(), prev.build.clone(), bounds, limit)
    } else {
        run(a, cam, limit)
    }
}

fn image(
    a: &AabbScene,
    cam: &CameraIn,
    tree: Arc<AabbTree>,
    build: Arc<Vec<AabbStep>>,
    bounds: Option<Arc<Vec<ShapeBound>>>,
    limit: usize,
) -> Result<CameraRun, Overflow> {
    let bounds = aabb::bounds_for(a, &tree, bounds);
    if build.len() + cam.pixels as usize > limit {
        return Err(Overflow { limit });
    }
    let base = tree.nodes.len() as u32;
    let mut scratch = Default::default();
    let query = (0..cam.pixels)
        .map(|i| {
            let (hit, st) = aabb::trace_ray(a, &tree, &bounds, &cam.ray(i), &mut scratch, &mut NoTrace);
            AabbStep::Pixel {
                pixel: i,
                code: base.saturating_add(i),
                hit: hit.map(|h| h.node),
                t: hit.map_or(f64::NAN, |h| h.t),
                box_tests: st.box_tests,
                shape_tests: st.shape_tests,
                bound_tests: st.bound_tests,
            }
        })
        .collect();
    Ok(CameraRun {
        scene: a.clone(),
        camera: *cam,
        tree,
        build,
        query,
        bounds,
    })
}

impl CameraRun {
    /// The shape tests the loop over every object makes for every pixel.
    pub fn brute_force_shape_tests(&self) -> u64 {
        self.camera.pixels as u64 * self.tree.shapes.len() as u64
    }

    /// Pixel `code - nodes.len()`'s step.
    pub fn pixel(&self, code: u32) -> Option<&AabbStep> {
        self.query.get((code as usize).checked_sub(self.tree.nodes.len())?)
    }

    /// A node's name, for a hit.
    pub fn hit_name(&self, hit: Option<NodeId>) -> Option<&str> {
        hit.map(|h| self.tree.name(h))
    }
}

impl TraceFields for CameraRun {
    fn write_fields(&self, w: &mut TraceWriter<'_>) -> io::Result<()> {
        let (mut boxes, mut shapes, mut bounds) = (0u64, 0u64, 0u64);
        for s in &self.query {
            if let AabbStep::Pixel {
                box_tests,
                shape_tests,
                bound_tests,
                ..
            } = *s
            {
                boxes += box_tests as u64;
                shapes += shape_tests as u64;
                bounds += bound_tests as u64;
            }
        }
        w.lines(
            "image",
            self.query.iter().filter_map(|s| match *s {
                AabbStep::Pixel {
                    pixel,
                    hit,
                    t,
                    box_tests,
                    shape_tests,
                    ..
                } => Some(json!({
                    "pixel": pixel,
                    "hit": self.hit_name(hit),
                    "t": hit.map(|_| t),
                    "box_tests": box_tests,
                    "shape_tests": shape_tests,
                })),
                _ => None,
            }),
        )?;
        w.field("box_tests", &boxes)?;
        w.field("shape_tests", &shapes)?;
        if self.scene.bound != crate::aabb::Bound::None {
            w.field("bound_tests", &bounds)?;
        }
        w.field("brute_force_shape_tests", &self.brute_force_shape_tests())?;
        w.lines(
            "steps",
            self.build
                .iter()
                .chain(&self.query)
                .map(|s| s.to_json(&self.tree, None)),
        )
    }

    fn step_json(&self, k: usize) -> Option<serde_json::Value> {
        self.build
            .iter()
            .chain(&self.query)
            .nth(k)
            .map(|s| s.to_json(&self.tree, None))
    }
}
