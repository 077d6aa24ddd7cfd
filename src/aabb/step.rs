//! The steps of an AABB tree's build and ray query.

use super::{AabbTree, NodeId};
use crate::geom::{Ray, Slab};
use crate::trace::{Effect, Mark, TraceStep};
use serde::Serialize;
use serde_json::{json, Value};

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Axis {
    X = 0,
    Y = 1,
}

/// Which of a node's two boxes a test is against.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum BoxFrame {
    /// `node.xfBB`, in the parent's frame, with the parent's ray.
    XfBb,
    /// `node.BB`, in the node's own frame, with the transformed ray.
    Bb,
}

/// One step of an AABB build or ray query.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(tag = "op", rename_all = "snake_case")]
pub enum AabbStep {
    // Build.
    /// A median split of `node`'s shapes: `left` below `at` on `axis`, `right`
    /// from it.
    Split {
        node: NodeId,
        axis: Axis,
        at: f64,
        left: u32,
        right: u32,
        /// The comparisons the median took.
        comparisons: u64,
    },
    /// `node`'s boxes are fitted; the areas of its `xfBB` by both methods.
    Fit {
        node: NodeId,
        refit_area: f64,
        transformed_area: f64,
    },

    // Query.
    Push {
        node: NodeId,
    },
    Pop {
        node: NodeId,
    },
    /// A slab test of the ray against one of `node`'s boxes. On a hit,
    /// `[t0, t1]` is where the ray is inside. `culled` is a miss only because
    /// the box lies beyond the closest hit so far.
    TestBox {
        node: NodeId,
        frame: BoxFrame,
        hit: bool,
        culled: bool,
        t0: f64,
        t1: f64,
    },
    /// `ixfRay = Inverse(node.xf) * ray`: the ray enters `node`'s frame.
    Transform {
        node: NodeId,
    },
    /// `RayHitGeometry`: the ray against `node`'s polygon.
    TestShape {
        node: NodeId,
        t: Option<f64>,
    },
    /// The ray tracer loop tests `node`'s bound before its polygon; on a
    /// hit, `[t0, t1]` is where the ray is inside.
    TestBound {
        node: NodeId,
        bound: super::Bound,
        hit: bool,
        t0: f64,
        t1: f64,
    },
    /// Which objects collide: the pair `a|b` goes on the stack. `code` is
    /// the pair's item: the node count plus the number of pairs before it.
    PushPair {
        a: NodeId,
        b: NodeId,
        code: u32,
    },
    PopPair {
        a: NodeId,
        b: NodeId,
        code: u32,
    },
    /// Whether the world boxes of `a` and `b` overlap.
    TestPairBox {
        a: NodeId,
        b: NodeId,
        code: u32,
        hit: bool,
    },
    /// Whether the polygons of leaves `a` and `b` overlap: they collide.
    TestPairShapes {
        a: NodeId,
        b: NodeId,
        code: u32,
        hit: bool,
    },
    /// A camera's pixel is traced: its ray's closest hit (the polygon's
    /// node) at `t`, and the tests it took. `code` is the pixel's item:
    /// the node count plus the pixel.
    Pixel {
        pixel: u32,
        code: u32,
        hit: Option<NodeId>,
        t: f64,
        box_tests: u32,
        shape_tests: u32,
        bound_tests: u32,
    },
    /// `node`'s polygon is the closest hit so far, at `t`.
    Closest {
        node: NodeId,
        t: f64,
    },
    /// Culled at the push (`Cull::AtPush`): the ray misses `node`'s xfBB
    /// (`t0` is NaN), or enters it at `t0`, beyond `limit`, the closest hit
    /// so far or the ray's end. It is never pushed.
    Cull {
        node: NodeId,
        t0: f64,
        limit: f64,
    },
}

impl AabbStep {
    pub fn is_build(&self) -> bool {
        matches!(self, AabbStep::Split { .. } | AabbStep::Fit { .. })
    }

    /// The step as the trace writes it; `ray` is the lesson's, for the
    /// slab intervals of a box test (a lesson with no ray has none).
    pub fn to_json(&self, tree: &AabbTree, ray: Option<&Ray>) -> Value {
        let n = |id: &NodeId| tree.name(*id);
        match self {
            AabbStep::Split {
                node,
                axis,
                at,
                left,
                right,
                comparisons,
            } => {
                json!({"op": "split", "node": n(node), "axis": axis, "at": at, "left": left, "right": right, "comparisons": comparisons})
            }
            AabbStep::Fit {
                node,
                refit_area,
                transformed_area,
            } => json!({"op": "fit", "node": n(node), "refit_area": refit_area, "transformed_area": transformed_area}),
            AabbStep::Push { node } => json!({"op": "push", "node": n(node)}),
            AabbStep::Pop { node } => json!({"op": "pop", "node": n(node)}),
            AabbStep::TestBox {
                node,
                frame,
                hit,
                culled,
                t0,
                t1,
            } => {
                let mut v = json!({"op": "test_box", "node": n(node), "box": frame, "hit": hit});
                if *hit {
                    v["t0"] = json!(t0);
                    v["t1"] = json!(t1);
                }
                // Where the ray is between the box's lines, axis by axis.
                let boxes = tree.boxes(*node);
                let bx = match frame {
                    BoxFrame::XfBb => boxes.xf_bb,
                    BoxFrame::Bb => boxes.bb,
                };
                let slabs = ray.map_or([Slab::Always; 2], |ray| tree.ray_for(ray, *node, *frame).slabs(&bx));
                for (axis, s) in ["x", "y"].into_iter().zip(slabs).filter(|_| ray.is_some()) {
                    v[axis] = match s {
                        Slab::Between(a, b) => json!([a, b]),
                        Slab::Always => json!([null, null]),
                        Slab::Never => Value::Null,
                    };
                }
                if *culled {
                    v["beyond_closest"] = json!(true);
                }
                v
            }
            AabbStep::Transform { node } => json!({"op": "transform", "node": n(node)}),
            AabbStep::Pixel {
                pixel,
                hit,
                t,
                box_tests,
                shape_tests,
                bound_tests,
                ..
            } => {
                let mut v = json!({"op": "pixel", "pixel": pixel, "hit": hit.map(|h| n(&h)), "box_tests": box_tests, "shape_tests": shape_tests});
                if hit.is_some() {
                    v["t"] = json!(t);
                }
                if *bound_tests > 0 {
                    v["bound_tests"] = json!(bound_tests);
                }
                v
            }
            AabbStep::PushPair { a, b, .. } => json!({"op": "push", "node": format!("{}|{}", n(a), n(b))}),
            AabbStep::PopPair { a, b, .. } => json!({"op": "pop", "node": format!("{}|{}", n(a), n(b))}),
            AabbStep::TestPairBox { a, b, hit, .. } => {
                json!({"op": "test_pair_box", "node": format!("{}|{}", n(a), n(b)), "hit": hit})
            }
            AabbStep::TestPairShapes { a, b, hit, .. } => {
                json!({"op": "test_pair_shapes", "node": format!("{}|{}", n(a), n(b)), "hit": hit})
            }
            AabbStep::TestBound {
                node,
                bound,
                hit,
                t0,
                t1,
            } => {
                let mut v = json!({"op": "test_bound", "node": n(node), "bound": bound, "hit": hit});
                if *hit {
                    v["t0"] = json!(t0);
                    v["t1"] = json!(t1);
                }
                v
            }
            AabbStep::TestShape { node, t } => json!({"op": "test_shape", "node": n(node), "hit": t.is_some(), "t": t}),
            AabbStep::Closest { node, t } => json!({"op": "closest", "node": n(node), "t": t}),
            AabbStep::Cull { node, t0, limit } => {
                let mut v = json!({"op": "cull", "node": n(node)});
                if t0.is_finite() {
                    v["t0"] = json!(t0);
                }
                if limit.is_finite() {
                    v["limit"] = json!(limit);
                }
                v
            }
        }
    }
}

impl TraceStep for AabbStep {
    const OPS: &'static [&'static str] = &[
        "split",
        "fit",
        "push",
        "pop",
        "test_box",
        "transform",
        "test_shape",
        "test_bound",
        "test_pair_box",
        "test_pair_shapes",
        "pixel",
        "closest",
        "cull",
    ];

    fn op(&self) -> &'static str {
        match self {
            AabbStep::Split { .. } => "split",
            AabbStep::Fit { .. } => "fit",
            AabbStep::Push { .. } | AabbStep::PushPair { .. } => "push",
            AabbStep::Pop { .. } | AabbStep::PopPair { .. } => "pop",
            AabbStep::TestPairBox { .. } => "test_pair_box",
            AabbStep::TestPairShapes { .. } => "test_pair_shapes",
            AabbStep::Pixel { .. } => "pixel",
            AabbStep::TestBox { .. } => "test_box",
            AabbStep::Transform { .. } => "transform",
            AabbStep::TestShape { .. } => "test_shape",
            AabbStep::TestBound { .. } => "test_bound",
            AabbStep::Closest { .. } => "closest",
            AabbStep::Cull { .. } => "cull",
        }
    }

    fn item(&self) -> Option<u32> {
        Some(match *self {
            AabbStep::PushPair { code, .. }
            | AabbStep::PopPair { code, .. }
            | AabbStep::TestPairBox { code, .. }
            | AabbStep::TestPairShapes { code, .. }
            | AabbStep::Pixel { code, .. } => code,
            AabbStep::Split { node, .. }
            | AabbStep::Fit { node, .. }
            | AabbStep::Push { node }
            | AabbStep::Pop { node }
            | AabbStep::TestBox { node, .. }
            | AabbStep::Transform { node }
            | AabbStep::TestShape { node, .. }
            | AabbStep::TestBound { node, .. }
            | AabbStep::Closest { node, .. }
            | AabbStep::Cull { node, .. } => node.0,
        })
    }

    fn effect(&self) -> Effect {
        match *self {
            AabbStep::Split { .. } | AabbStep::Transform { .. } => Effect::None,
            AabbStep::Fit { node, .. } => Effect::Emit(node.0),
            AabbStep::Push { node } => Effect::Push(node.0),
            AabbStep::Pop { node } => Effect::Pop(node.0),
            AabbStep::PushPair { code, .. } => Effect::Push(code),
            AabbStep::Pixel { code, .. } => Effect::Emit(code),
            AabbStep::PopPair { code, .. } => Effect::Pop(code),
            AabbStep::TestPairBox { code, hit, .. } => Effect::Mark(code, if hit { Mark::Hit } else { Mark::Miss }),
            AabbStep::TestPairShapes { code, hit, .. } => {
                if hit {
                    Effect::Emit(code)
                } else {
                    Effect::Mark(code, Mark::Miss)
                }
            }
            AabbStep::TestBox { node, hit, culled, .. } => Effect::Mark(
                node.0,
                match (hit, culled) {
                    (true, _) => Mark::Hit,
                    (false, true) => Mark::Skipped,
                    (false, false) => Mark::Miss,
                },
            ),
            AabbStep::TestShape { node, t } => Effect::Mark(node.0, if t.is_some() { Mark::Hit } else { Mark::Miss }),
            // The object's mark is its own test's: a bound missed leaves it
            // untested (the frames keep the bounds' verdicts apart).
            AabbStep::TestBound { .. } => Effect::None,
            AabbStep::Closest { node, .. } => Effect::Emit(node.0),
            // A box the ray enters beyond the closest hit is skipped, not
            // missed: the ray crosses it.
            AabbStep::Cull { node, t0, .. } => {
                Effect::Mark(node.0, if t0.is_nan() { Mark::Miss } else { Mark::Skipped })
            }
        }
    }
}
