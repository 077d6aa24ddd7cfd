//! Bounding shapes in the ray tracer loop: "a bounding shape completely
//! encloses its object; a ray that misses the shape cannot hit the object".
//!
//! The loop tests each object's bound first, and the object itself only
//! where the bound is hit. A circle is simple (one center, one radius, the
//! same however the object turns), a box usually tighter: the slides'
//! "tradeoff: simplicity vs tightness". A bound hit where its object is
//! missed is a false positive, the price of a loose bound.

use super::{AabbStep, AabbTree, RayHit, RayStats, ShapeId};
use crate::geom::{Aabb, Circle, DVec2, Ray};
use crate::trace::Tracer;
use serde::{Deserialize, Serialize};

/// The bound the ray tracer loop tests before each object.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Bound {
    /// No bound: every object is tested.
    #[default]
    None,
    /// The minimal enclosing circle of the object's points.
    Circle,
    /// The object's world box, by method 1 (the min/max of its points).
    Box,
}

impl Bound {
    /// As lessons and the trace name it.
    pub fn name(self) -> &'static str {
        match self {
            Bound::None => "none",
            Bound::Circle => "circle",
            Bound::Box => "box",
        }
    }

    /// The name of more than one.
    pub fn plural(self) -> &'static str {
        match self {
            Bound::None => "none",
            Bound::Circle => "circles",
            Bound::Box => "boxes",
        }
    }
}

/// An object's two bounds in the world frame, and its own area.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShapeBound {
    pub circle: Circle,
    pub bx: Aabb,
    /// The polygon's area (by the shoelace formula).
    pub area: f64,
}

impl ShapeBound {
    /// The ray against this bound: where it is inside, up to `limit`.
    pub fn hit(&self, bound: Bound, ray: &Ray, limit: f64) -> Option<(f64, f64)> {
        match bound {
            Bound::None => Some((0.0, limit)),
            Bound::Circle => ray.hit_circle(&self.circle, limit),
            Bound::Box => ray.hit_box(&self.bx, limit),
        }
    }

    pub fn area_of(&self, bound: Bound) -> f64 {
        match bound {
            Bound::None => self.area,
            Bound::Circle => self.circle.area(),
            Bound::Box => self.bx.area(),
        }
    }
}

/// The area of a simple polygon, whichever way it winds.
fn polygon_area(p: &[DVec2]) -> f64 {
    let n = p.len();
    (0..n).map(|i| p[i].perp_dot(p[(i + 1) % n])).sum::<f64>().abs() * 0.5
}

impl AabbTree {
    /// A polygon's points in the world frame.
    pub fn world_polygon(&self, id: ShapeId) -> Vec<DVec2> {
        let m = self.to_world(self.shape(id).node);
        self.polygon(id).iter().map(|&p| m.transform_point2(p)).collect()
    }

    /// Every polygon's bounds, in input order.
    pub fn shape_bounds(&self) -> Vec<ShapeBound> {
        (0..self.shapes.len() as u32)
            .map(|i| {
                let world = self.world_polygon(ShapeId(i));
                ShapeBound {
                    circle: Circle::enclosing(&world).unwrap_or(Circle {
                        center: DVec2::ZERO,
                        radius: 0.0,
                    }),
                    bx: Aabb::from_points(world.iter().copied()),
                    area: polygon_area(&world),
                }
            })
            .collect()
    }

    /// The ray tracer loop: test the ray against every object in the scene
    /// and keep the minimum t. No boxes.
    pub fn cast_ray_brute<T: Tracer<AabbStep>>(&self, ray: &Ray, t: &mut T) -> (Option<RayHit>, RayStats) {
        self.cast_ray_loop(ray, Bound::None, &[], t)
    }

    /// The ray tracer loop with a bound before each object: the object is
    /// tested only where the ray hits its bound. `bounds` is
    /// [`AabbTree::shape_bounds`] (it may be empty for [`Bound::None`]).
    pub fn cast_ray_loop<T: Tracer<AabbStep>>(
        &self,
        ray: &Ray,
        bound: Bound,
        bounds: &[ShapeBound],
        t: &mut T,
    ) -> (Option<RayHit>, RayStats) {
        let mut stats = RayStats::default();
        let mut best: Option<RayHit> = None;
        for (i, s) in self.shapes.iter().enumerate() {
            let shape = ShapeId(i as u32);
            if bound != Bound::None {
                stats.bound_tests += 1;
                let hit = bounds[i].hit(bound, ray, ray.max_t);
                let (t0, t1) = hit.unwrap_or((f64::NAN, f64::NAN));
                t.step(AabbStep::TestBound {
                    node: s.node,
                    bound,
                    hit: hit.is_some(),
                    t0,
                    t1,
                });
                if hit.is_none() {
                    continue;
                }
            }
            let local = ray.transformed(&self.world_to_local(shape));
            stats.shape_tests += 1;
            let hit = local.hit_polygon(self.polygon(shape), ray.max_t);
            t.step(AabbStep::TestShape { node: s.node, t: hit });
            if hit.is_none() && bound != Bound::None {
                stats.false_positives += 1;
            }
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
