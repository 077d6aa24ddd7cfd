//! An AABB lesson's run: the tree (by median split or from a transform
//! hierarchy), and a ray cast through it or against every object.

use super::{bx, pt, rerun_from, Outcome, Runs, TraceFields, TraceWriter};
use crate::aabb::{
    AabbStep, AabbTree, Bound, BoxMethod, ChildOrder, NodeId, RayHit, RayOptions, RayStats, SceneNode, ShapeBound,
    ShapeDesc,
};
use crate::geom::Ray;
use crate::lesson::{AabbQuery, AabbScene, NodeBody, NodeIn, RayIn, Search, Tree};
use crate::trace::{Overflow, Recorder};
use serde_json::json;
use std::io;
use std::sync::Arc;

/// The traced build and ray cast of an AABB lesson.
#[derive(Clone, Debug)]
pub struct AabbRun {
    pub scene: AabbScene,
    /// The tree and its build, shared by the runs that differ only in the
    /// ray or the search.
    pub tree: Arc<AabbTree>,
    pub ray: Ray,
    pub build: Arc<Vec<AabbStep>>,
    pub query: Vec<AabbStep>,
    pub hit: Option<RayHit>,
    pub stats: RayStats,
    /// Each object's circle and box, where the loop tests bounds (empty
    /// otherwise); they depend only on the tree.
    pub bounds: Arc<Vec<ShapeBound>>,
    /// Where the loop tests bounds, both bounds' counts side by side: entry
    /// k totals the first k objects (so it has one entry more than there
    /// are objects), as `[circle hits, circle false positives, box hits,
    /// box false positives]`.
    pub bound_tally: Arc<Vec<[u32; 4]>>,
}

/// The tree of an AABB lesson and its traced build (by median split, or
/// fitting a given hierarchy).
pub(super) fn build_tree(a: &AabbScene, limit: usize) -> Result<(AabbTree, Vec<AabbStep>), Overflow> {
    let mut build = Recorder::limited(limit, 0);
    let tree = match &a.tree {
        Tree::Shapes { shapes, build: how } => {
            AabbTree::build_median_traced(&shape_descs(shapes), how.split, how.select, a.boxes, &mut build)
        }
        Tree::Hierarchy(root) => AabbTree::from_hierarchy_traced(&scene_node(root), a.boxes, &mut build),
    };
    Ok((tree, build.finish()?))
}

/// A lesson's flat shapes, as the median split takes them.
pub(super) fn shape_descs(shapes: &crate::lesson::NamedList<crate::lesson::ShapeIn>) -> Vec<ShapeDesc> {
    shapes
        .0
        .iter()
        .map(|s| ShapeDesc {
            name: s.name.0.clone(),
            polygon: s.polygon.points(),
            xf: s.transform.affine(),
        })
        .collect()
}

fn run(a: &AabbScene, ray: &RayIn, limit: usize) -> Result<AabbRun, Overflow> {
    let (tree, build) = build_tree(a, limit)?;
    cast(a, ray, Arc::new(tree), Arc::new(build), None, limit)
}

/// The run of `a` after `prev`: if only the ray or the search changed, the
/// tree is kept and only the ray is cast again.
fn rerun(prev: &AabbRun, a: &AabbScene, ray: &RayIn, limit: usize) -> Result<AabbRun, Overflow> {
    if prev.scene.tree == a.tree && prev.scene.boxes == a.boxes && prev.build.len() <= limit {
        let bounds = (!prev.bounds.is_empty()).then(|| prev.bounds.clone());
        cast(a, ray, prev.tree.clone(), prev.build.clone(), bounds, limit)
    } else {
        run(a, ray, limit)
    }
}

fn cast(
    a: &AabbScene,
    ray: &RayIn,
    tree: Arc<AabbTree>,
    build: Arc<Vec<AabbStep>>,
    bounds: Option<Arc<Vec<ShapeBound>>>,
    limit: usize,
) -> Result<AabbRun, Overflow> {
    let ray = ray.ray();
    let bounds = bounds_for(a, &tree, bounds);
    let bound_tally = Arc::new(if bounds.is_empty() {
        Vec::new()
    } else {
        tally(&tree, &ray, &bounds)
    });
    let mut query = Recorder::limited(limit.saturating_sub(build.len()), 0);
    let (hit, stats) = trace_ray(a, &tree, &bounds, &ray, &mut Default::default(), &mut query);
    Ok(AabbRun {
        scene: a.clone(),
        tree,
        ray,
        build,
        query: query.finish()?,
        hit,
        stats,
        bounds,
        bound_tally,
    })
}

/// The lesson's search for one ray: RayHitSubTree (children as stored or
/// near first, culled as the lesson says), or the ray tracer loop with the
/// lesson's bound (`bounds` is empty for none).
pub fn trace_ray<T: crate::trace::Tracer<AabbStep>>(
    a: &AabbScene,
    tree: &AabbTree,
    bounds: &[ShapeBound],
    ray: &Ray,
    scratch: &mut crate::aabb::RayScratch,
    t: &mut T,
) -> (Option<RayHit>, RayStats) {
    match a.search {
        Search::Tree | Search::TreeNearFirst => {
            let order = if a.search == Search::Tree {
                ChildOrder::AsStored
            } else {
                ChildOrder::NearFirst
            };
            tree.cast_ray_ordered(ray, RayOptions { order, cull: a.cull }, scratch, t)
        }
        Search::BruteForce => tree.cast_ray_loop(ray, a.bound, bounds, t),
    }
}

/// Each object's bounds when the lesson tests them (none otherwise).
pub(super) fn bounds_for(a: &AabbScene, tree: &AabbTree, kept: Option<Arc<Vec<ShapeBound>>>) -> Arc<Vec<ShapeBound>> {
    match a.bound {
        Bound::None => Arc::new(Vec::new()),
        _ => kept.unwrap_or_else(|| Arc::new(tree.shape_bounds())),
    }
}

/// Each object's verdicts under both bounds, worked out one object at a
/// time (not by the loop), and totalled.
fn tally(tree: &AabbTree, ray: &Ray, bounds: &[ShapeBound]) -> Vec<[u32; 4]> {
    let mut sum = [0u32; 4];
    let mut out = vec![sum];
    for (i, b) in bounds.iter().enumerate() {
        let id = crate::aabb::ShapeId(i as u32);
        let local = ray.transformed(&tree.world_to_local(id));
        let shape = local.hit_polygon(tree.polygon(id), ray.max_t).is_some();
        for (k, bound) in [Bound::Circle, Bound::Box].into_iter().enumerate() {
            let hit = b.hit(bound, ray, ray.max_t).is_some();
            sum[2 * k] += hit as u32;
            sum[2 * k + 1] += (hit && !shape) as u32;
        }
        out.push(sum);
    }
    out
}

fn scene_node(n: &NodeIn) -> SceneNode {
    match &n.body {
        NodeBody::Children(kids) => SceneNode::Group {
            name: n.name.0.clone(),
            xf: n.transform.affine(),
            children: kids.iter().map(scene_node).collect(),
        },
        NodeBody::Polygon(p) => SceneNode::Shape {
            name: n.name.0.clone(),
            xf: n.transform.affine(),
            polygon: p.points(),
        },
    }
}

impl AabbRun {
    /// The ray tracer loop does not use the tree: it shows no build.
    pub fn shown_build(&self) -> &[AabbStep] {
        if self.scene.search == Search::BruteForce {
            &[]
        } else {
            &self.build
        }
    }
}

impl Runs for AabbScene {
    fn size(&self) -> (&'static str, String) {
        match &self.tree {
            Tree::Shapes { shapes, .. } => ("shapes", format!("{} shapes", shapes.0.len())),
            Tree::Hierarchy(_) => ("root", "the hierarchy".into()),
        }
    }

    /// The ray tracer loop over a camera tests every object for every
    /// pixel: known from the sizes alone.
    fn check_size(&self, budget: super::Budget) -> Result<(), super::TooBig> {
        let (AabbQuery::Camera(cam), Search::BruteForce, Tree::Shapes { shapes, .. }) =
            (&self.query, self.search, &self.tree)
        else {
            return Ok(());
        };
        let tests = (cam.pixels as usize).saturating_mul(shapes.0.len());
        let most = budget.max_steps.saturating_mul(10);
        if tests > most {
            return Err(super::TooBig {
                field: "camera",
                message: format!(
                    "the ray tracer loop tests every object for every pixel: {} pixels and {} shapes make {tests} shape tests, over {most} (ten per step of the limit); use fewer pixels, search the tree, or raise the limit with --max-steps",
                    cam.pixels,
                    shapes.0.len()
                ),
            });
        }
        Ok(())
    }

    fn run(&self, limit: usize) -> Result<Outcome, Overflow> {
        match &self.query {
            AabbQuery::Ray(ray) => run(self, ray, limit).map(Outcome::new),
            AabbQuery::Collide(_) => super::collide::run(self, limit).map(Outcome::new),
            AabbQuery::Camera(cam) => super::camera::run(self, cam, limit).map(Outcome::new),
        }
    }

    fn rerun(&self, prev: &Outcome, limit: usize) -> Result<Outcome, Overflow> {
        match &self.query {
            AabbQuery::Ray(ray) => rerun_from(prev, |p| rerun(p, self, ray, limit), || run(self, ray, limit)),
            AabbQuery::Collide(_) => self.run(limit),
            AabbQuery::Camera(cam) => rerun_from(
                prev,
                |p: &super::CameraRun| super::camera::rerun(p, self, cam, limit),
                || super::camera::run(self, cam, limit),
            ),
        }
    }
}

impl TraceFields for AabbRun {
    fn write_fields(&self, w: &mut TraceWriter<'_>) -> io::Result<()> {
        let (tree, ray) = (&self.tree, &self.ray);
        let hit = self
            .hit
            .map(|h| json!({"name": tree.name(h.node), "t": h.t, "point": pt(ray.at(h.t))}));
        w.field("hit", &hit)?;
        w.field("box_tests", &self.stats.box_tests)?;
        w.field("shape_tests", &self.stats.shape_tests)?;
        w.field("brute_force_shape_tests", &tree.shapes.len())?;
        if self.scene.bound != Bound::None {
            w.field("bound_tests", &self.stats.bound_tests)?;
            w.field("false_positives", &self.stats.false_positives)?;
            w.lines(
                "bounds",
                self.bounds.iter().enumerate().map(|(i, b)| {
                    let node = tree.shape(crate::aabb::ShapeId(i as u32)).node;
                    json!({
                        "name": tree.name(node),
                        "circle": {"center": pt(b.circle.center), "radius": b.circle.radius},
                        "box": bx(&b.bx),
                        "area": b.area,
                        "circle_area": b.circle.area(),
                        "box_area": b.bx.area(),
                    })
                }),
            )?;
        }
        if let crate::lesson::Tree::Shapes { .. } = self.scene.tree {
            let comparisons: u64 = self
                .build
                .iter()
                .map(|s| match s {
                    AabbStep::Split { comparisons, .. } => *comparisons,
                    _ => 0,
                })
                .sum();
            w.field("build_comparisons", &comparisons)?;
        }
        w.lines(
            "nodes",
            (0..tree.nodes.len() as u32).map(|i| {
                let id = NodeId(i);
                let refit = tree.boxes_by(id, BoxMethod::Refit);
                let transformed = tree.boxes_by(id, BoxMethod::TransformBox);
                let kids: Vec<&str> = tree.children(id).iter().map(|&c| tree.name(c)).collect();
                json!({
                    "node": tree.name(id),
                    "children": kids,
                    "bb": bx(&refit.bb),
                    "xf_bb": bx(&refit.xf_bb),
                    "method2_bb": bx(&transformed.bb),
                    "method2_xf_bb": bx(&transformed.xf_bb),
                    "slop": tree.slop(id),
                })
            }),
        )?;
        w.lines(
            "steps",
            self.build
                .iter()
                .chain(&self.query)
                .map(|s| s.to_json(tree, Some(&self.ray))),
        )
    }

    fn step_json(&self, k: usize) -> Option<serde_json::Value> {
        let mut steps = self.build.iter().chain(&self.query);
        steps.nth(k).map(|s| s.to_json(&self.tree, Some(&self.ray)))
    }
}
