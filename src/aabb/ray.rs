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
//! The recursion runs on an explicit stack. Affine maps keep the ray
//! parameter t, so hits found in different frames compare directly, and a box
//! that starts beyond the closest hit so far is skipped. Where `xf` is the
//! identity the second box test would repeat the first, so it is not made.
//!
//! Each child's `xfBB` is tested once, when its parent pushes it, and the
//! slab interval rides on the stack; the pop compares it with the closest hit
//! found since. The trace shows that test at the pop, where the pseudo-code
//! makes it, with the same numbers. With [`Cull::AtPush`] a child whose box
//! the ray cannot reach before the closest hit so far is never pushed: the
//! trace records that as a `cull` step, and a traced run and an untraced
//! run make the same moves.

use super::{AabbStep, AabbTree, BoxFrame, NodeId, ShapeId};
use crate::geom::Ray;
use crate::prefetch::prefetch;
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
    /// The bounds the ray tracer loop tested (see [`super::Bound`]).
    pub bound_tests: u32,
    /// Bounds hit whose object was missed.
    pub false_positives: u32,
}

impl RayHit {
    /// Closer wins; on an exact tie, the earlier shape.
    #[inline]
    pub(super) fn beats(t: f64, shape: ShapeId, best: &Option<RayHit>) -> bool {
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

/// What RayHitSubTree does with a child box that the ray misses, or enters
/// only beyond the closest hit so far.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Cull {
    /// Push it, and skip it when it is popped: the slides' recursion, with
    /// every call made.
    #[default]
    AtPop,
    /// Skip it when its parent is opened, and never push it: fewer moves.
    AtPush,
}

/// How a ray query walks the tree.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RayOptions {
    pub order: ChildOrder,
    pub cull: Cull,
}

impl RayOptions {
    /// The fastest walk: near child first, culled at the push.
    pub const FAST: RayOptions = RayOptions {
        order: ChildOrder::NearFirst,
        cull: Cull::AtPush,
    };
}

/// Working space for [`AabbTree::cast_ray_with`], reusable across calls so
/// that a query allocates nothing.
#[derive(Clone, Debug, Default)]
pub struct RayScratch {
    stack: Vec<Entry>,
    /// The ray in each frame entered so far; entries point into it.
    rays: Vec<Ray>,
}

/// A pushed node (by its packed slot) with its `xfBB` slab interval against
/// the ray in its parent's frame (`t0` is NaN where the ray misses the box).
#[derive(Clone, Copy, Debug)]
struct Entry {
    slot: u32,
    ray: u32,
    t0: f64,
    t1: f64,
}

impl Entry {
    /// The slab test of `bx`, up to the ray's own end.
    #[inline]
    fn tested(slot: u32, ray_ix: u32, ray: &Ray, bx: &crate::geom::Aabb) -> Entry {
        let (t0, t1) = ray.hit_box(bx, ray.max_t).unwrap_or((f64::NAN, f64::NAN));
        Entry {
            slot,
            ray: ray_ix,
            t0,
            t1,
        }
    }

    /// Where the ray enters the box, if before `limit`: the same answer as
    /// testing the box again with `limit` as the ray's end.
    #[inline]
    fn entry_before(&self, limit: f64) -> Option<f64> {
        (self.t0 <= limit).then_some(self.t0)
    }
}

impl AabbTree {
    /// The ray as a search tests `node`'s `frame` box: in its parent's frame
    /// for the xfBB, in its own for the BB. Worked out as the search does,
    /// one framed node at a time from the root, so the numbers are the same.
    pub fn ray_for(&self, ray: &Ray, node: NodeId, frame: BoxFrame) -> Ray {
        let mut path = Vec::new();
        let mut at = match frame {
            BoxFrame::XfBb => self.node(node).parent,
            BoxFrame::Bb => Some(node),
        };
        while let Some(n) = at {
            path.push(n);
            at = self.node(n).parent;
        }
        path.iter()
            .rev()
            .filter(|&&n| !self.is_identity(n))
            .fold(*ray, |r, &n| r.transformed(&self.xf(n).inverse()))
    }

    /// The closest hit of the ray, walking the tree.
    pub fn cast_ray(&self, ray: &Ray) -> (Option<RayHit>, RayStats) {
        self.cast_ray_with(ray, &mut RayScratch::default(), &mut NoTrace)
    }

    /// [`AabbTree::cast_ray`], reporting every push, pop, box test, transform
    /// and shape test.
    pub fn cast_ray_with<T: Tracer<AabbStep>>(
        &self,
        ray: &Ray,
        scratch: &mut RayScratch,
        t: &mut T,
    ) -> (Option<RayHit>, RayStats) {
        self.cast_ray_ordered(ray, RayOptions::default(), scratch, t)
    }

    /// RayHitSubTree with the children of each group visited in `opts.order`
    /// and boxes out of reach culled as `opts.cull` says.
    pub fn cast_ray_ordered<T: Tracer<AabbStep>>(
        &self,
        ray: &Ray,
        opts: RayOptions,
        scratch: &mut RayScratch,
        t: &mut T,
    ) -> (Option<RayHit>, RayStats) {
        // Each cull is its own copy of the loop, so the choice costs nothing
        // inside it.
        match opts.cull {
            Cull::AtPop => self.walk::<T, true>(ray, opts.order, scratch, t),
            Cull::AtPush => self.walk::<T, false>(ray, opts.order, scratch, t),
        }
    }

    #[inline(always)]
    fn walk<T: Tracer<AabbStep>, const AT_POP: bool>(
        &self,
        ray: &Ray,
        order: ChildOrder,
        scratch: &mut RayScratch,
        t: &mut T,
    ) -> (Option<RayHit>, RayStats) {
        let at_pop = AT_POP;
        let mut stats = RayStats::default();
        let mut best: Option<RayHit> = None;
        let RayScratch { stack, rays } = scratch;
        stack.clear();
        rays.clear();
        rays.push(*ray);
        let max_t = ray.max_t;
        let p = &self.packed;
        if let Some(root) = p.root() {
            stats.box_tests += 1;
            let e = Entry::tested(root, 0, ray, p.xf_bb(root));
            if at_pop || e.entry_before(max_t).is_some() {
                stack.push(e);
                t.step(AabbStep::Push {
                    node: self.slot_node(root),
                });
            } else {
                t.step(AabbStep::Cull {
                    node: self.slot_node(root),
                    t0: e.t0,
                    limit: max_t,
                });
            }
        }
        while let Some(e) = stack.pop() {
            let h = p.slot(e.slot);
            // Looked up where it is used: untraced, only for a new closest hit.
            let id = || self.slot_node(e.slot);
            t.step(AabbStep::Pop { node: id() });
            let limit = best.map_or(max_t, |b| b.t.min(max_t));
            let entered = e.entry_before(limit);
            if T::ENABLED {
                let (t0, t1) = entered.map_or((f64::NAN, f64::NAN), |t0| (t0, e.t1.min(limit)));
                t.step(AabbStep::TestBox {
                    node: id(),
                    frame: BoxFrame::XfBb,
                    hit: entered.is_some(),
                    culled: entered.is_none() && !e.t0.is_nan(),
                    t0,
                    t1,
                });
            }
            if entered.is_none() {
                continue;
            }
            let mut ray_ix = e.ray;
            let mut local = rays[e.ray as usize];
            if h.is_framed() {
                t.step(AabbStep::Transform { node: id() });
                stats.box_tests += 1;
                let f = p.frame(e.slot);
                local = local.transformed(&f.inv_xf);
                if !test_box(&local, id(), BoxFrame::Bb, &f.bb, limit, t) {
                    continue;
                }
                if !h.is_leaf() {
                    rays.push(local);
                    ray_ix = rays.len() as u32 - 1;
                }
            }
            let span = h.first as usize..(h.first + h.len()) as usize;
            if h.is_leaf() {
                stats.shape_tests += 1;
                // A box's outline is read from the box already at hand.
                let corners;
                let polygon = if h.is_boxed() {
                    corners = p.xf_bb(e.slot).corners();
                    &corners[..]
                } else {
                    &self.points[span]
                };
                let hit = local.hit_polygon(polygon, limit);
                t.step(AabbStep::TestShape { node: id(), t: hit });
                let shape = || ShapeId(p.shape(e.slot));
                if let Some(th) = hit.filter(|&th| RayHit::beats(th, shape(), &best)) {
                    let shape = shape();
                    best = Some(RayHit {
                        node: id(),
                        shape,
                        t: th,
                    });
                    t.step(AabbStep::Closest { node: id(), t: th });
                }
                continue;
            }
            // A group: test each child's xfBB now, and push them (at the push,
            // only those that can still hold the closest hit).
            let from = stack.len();
            for slot in (span.start as u32..span.end as u32).rev() {
                stats.box_tests += 1;
                let ce = Entry::tested(slot, ray_ix, &local, p.xf_bb(slot));
                if !at_pop && ce.entry_before(limit).is_none() {
                    t.step(AabbStep::Cull {
                        node: self.slot_node(slot),
                        t0: ce.t0,
                        limit,
                    });
                } else {
                    let kid = p.slot(slot);
                    if kid.is_leaf() {
                        // A box's outline is here already.
                        if !kid.is_boxed() {
                            self.points.get(kid.first as usize).map(prefetch);
                        }
                    } else if let Some(pair) = p.pairs.get(kid.first as usize / 2) {
                        // 80 bytes: two cache lines.
                        prefetch(&pair.boxes[0]);
                        prefetch(&pair.slots[0]);
                    }
                    stack.push(ce);
                    if order == ChildOrder::AsStored {
                        t.step(AabbStep::Push {
                            node: self.slot_node(slot),
                        });
                    }
                }
            }
            if order == ChildOrder::NearFirst {
                // Pushed last to first; the box the ray enters first goes on
                // top. Between boxes entered at once (a ray that starts inside
                // both), the one it leaves first: its boundary is nearer. On a
                // full tie, the earlier child.
                let key = |e: &Entry| {
                    e.entry_before(limit)
                        .map_or((f64::INFINITY, f64::INFINITY), |t0| (t0, e.t1))
                };
                let nearer = |a: &Entry, b: &Entry| {
                    let (a, b) = (key(a), key(b));
                    a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1))
                };
                let pushed = &mut stack[from..];
                if pushed.len() == 2 {
                    if nearer(&pushed[0], &pushed[1]).is_lt() {
                        pushed.swap(0, 1);
                    }
                } else {
                    pushed.sort_by(|a, b| nearer(b, a));
                }
                if T::ENABLED {
                    for e in &stack[from..] {
                        t.step(AabbStep::Push {
                            node: self.slot_node(e.slot),
                        });
                    }
                }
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
