//! The ray query, as the slides' RayHitSubTree:
//!
//! ```text
//! RayHitSubTree(&ray, node)
//!   If RayHitsBB(ray, node.xfBB)
//!     ixfRay = Inverse(node.xf) * ray
//!     If RayHitsBB(ixfRay, node.BB)
//!       If node is group
//!         Foreach child in node.children
//!           RayHitSubTree(ixfRay, child)
//!       else
//!         RayHitGeometry(ixfRay, node.geom)
//!         ray.collisionInfo.update(ixfRay)
//! ```
//!
//! The recursion runs on an explicit stack of (node, ray in the parent's
//! frame), children in their stored order. Affine maps keep the ray parameter
//! t, so hits found in different frames compare directly, and a box that starts
//! beyond the closest hit so far is skipped. Where `xf` is the identity the
//! second box test would repeat the first, so it is not made.

use super::{AabbStep, AabbTree, BoxFrame, NodeId, ShapeId};
use crate::geom::Ray;
use crate::trace::{NoTrace, Tracer};
use serde::Serialize;

/// The closest hit: the polygon's node and the ray parameter.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct RayHit {
    pub node: NodeId,
    pub shape: ShapeId,
    pub t: f64,
}

/// What a query tested.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct RayStats {
    pub box_tests: u32,
    pub shape_tests: u32,
}

impl RayHit {
    /// Closer wins; on an exact tie, the earlier shape.
    #[inline]
    fn beats(t: f64, shape: ShapeId, best: &Option<RayHit>) -> bool {
        best.is_none_or(|b| t < b.t || (t == b.t && shape < b.shape))
    }
}

/// The order in which RayHitSubTree visits a group's children.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ChildOrder {
    /// As stored, the slides' "Foreach child in node.children".
    #[default]
    AsStored,
    /// The child whose box the ray enters first, first: its hit is found
    /// early, and then prunes every box beyond it.
    NearFirst,
}

impl AabbTree {
    /// The closest hit of the ray, walking the tree.
    pub fn cast_ray(&self, ray: &Ray) -> (Option<RayHit>, RayStats) {
        self.cast_ray_with(ray, &mut Vec::new(), &mut NoTrace)
    }

    /// [`AabbTree::cast_ray`], reporting every push, pop, box test, transform
    /// and shape test. `stack` is working space, reusable across calls.
    pub fn cast_ray_with<T: Tracer<AabbStep>>(
        &self,
        ray: &Ray,
        stack: &mut Vec<(NodeId, Ray)>,
        t: &mut T,
    ) -> (Option<RayHit>, RayStats) {
        self.cast_ray_ordered(ray, ChildOrder::AsStored, stack, t)
    }

    /// RayHitSubTree with the children of each group visited in `order`.
    pub fn cast_ray_ordered<T: Tracer<AabbStep>>(
        &self,
        ray: &Ray,
        order: ChildOrder,
        stack: &mut Vec<(NodeId, Ray)>,
        t: &mut T,
    ) -> (Option<RayHit>, RayStats) {
        let mut stats = RayStats::default();
        let mut best: Option<RayHit> = None;
        stack.clear();
        if let Some(root) = self.root {
            stack.push((root, *ray));
            t.step(AabbStep::Push { node: root });
        }
        while let Some((id, ray)) = stack.pop() {
            t.step(AabbStep::Pop { node: id });
            let node = self.node(id);
            let boxes = self.boxes(id);
            let limit = best.map_or(ray.max_t, |b| b.t.min(ray.max_t));
            stats.box_tests += 1;
            if !test_box(&ray, id, BoxFrame::XfBb, &boxes.xf_bb, limit, t) {
                continue;
            }
            let local = if node.identity {
                ray
            } else {
                t.step(AabbStep::Transform { node: id });
                stats.box_tests += 1;
                let local = ray.transformed(&node.inv_xf);
                if !test_box(&local, id, BoxFrame::Bb, &boxes.bb, limit, t) {
                    continue;
                }
                local
            };
            match node.shape {
                Some(shape) => {
                    stats.shape_tests += 1;
                    let hit = local.hit_polygon(self.polygon(shape), limit);
                    t.step(AabbStep::TestShape { node: id, t: hit });
                    if let Some(th) = hit.filter(|&th| RayHit::beats(th, shape, &best)) {
                        best = Some(RayHit { node: id, shape, t: th });
                        t.step(AabbStep::Closest { node: id, t: th });
                    }
                }
                None => {
                    let kids = self.children(id);
                    match order {
                        ChildOrder::AsStored => {
                            for &c in kids.iter().rev() {
                                stack.push((c, local));
                                t.step(AabbStep::Push { node: c });
                            }
                        }
                        ChildOrder::NearFirst => {
                            // Pushed farthest first, so that the nearest is popped first.
                            let entry = |c: NodeId| {
                                local
                                    .hit_box(&self.boxes(c).xf_bb, limit)
                                    .map_or(f64::INFINITY, |h| h.0)
                            };
                            let from = stack.len();
                            for &c in kids {
                                stack.push((c, local));
                            }
                            if kids.len() == 2 {
                                if entry(kids[0]) < entry(kids[1]) {
                                    stack.swap(from, from + 1);
                                }
                            } else {
                                stack[from..].sort_by(|a, b| entry(b.0).total_cmp(&entry(a.0)));
                            }
                            if T::ENABLED {
                                for &(c, _) in &stack[from..] {
                                    t.step(AabbStep::Push { node: c });
                                }
                            }
                        }
                    }
                }
            }
        }
        (best, stats)
    }

    /// The ray tracer loop: test the ray against every object in the scene and
    /// keep the minimum t. No boxes.
    pub fn cast_ray_brute<T: Tracer<AabbStep>>(&self, ray: &Ray, t: &mut T) -> (Option<RayHit>, RayStats) {
        let mut stats = RayStats::default();
        let mut best: Option<RayHit> = None;
        for (i, s) in self.shapes.iter().enumerate() {
            let shape = ShapeId(i as u32);
            let local = ray.transformed(&s.world_to_local);
            stats.shape_tests += 1;
            let hit = local.hit_polygon(self.polygon(shape), ray.max_t);
            t.step(AabbStep::TestShape { node: s.node, t: hit });
            if let Some(th) = hit.filter(|&th| RayHit::beats(th, shape, &best)) {
                best = Some(RayHit {
                    node: s.node,
                    shape,
                    t: th,
                });
                t.step(AabbStep::Closest { node: s.node, t: th });
            }
        }
        (best, stats)
    }
}

#[inline]
fn test_box<T: Tracer<AabbStep>>(
    ray: &Ray,
    node: NodeId,
    frame: BoxFrame,
    bx: &crate::geom::Aabb,
    limit: f64,
    t: &mut T,
) -> bool {
    let hit = ray.hit_box(bx, limit);
    if T::ENABLED {
        let culled = hit.is_none() && limit < ray.max_t && ray.hit_box(bx, ray.max_t).is_some();
        let (t0, t1) = hit.unwrap_or((f64::NAN, f64::NAN));
        t.step(AabbStep::TestBox {
            node,
            frame,
            hit: hit.is_some(),
            culled,
            t0,
            t1,
        });
    }
    hit.is_some()
}
