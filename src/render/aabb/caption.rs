//! The caption of each AABB step, in the lecture's words.

use super::super::layout::fmt_num;
use super::super::source::{Phase, StepCtx};
use super::super::text;
use super::*;
use crate::aabb::{AabbStep, Axis, Bound, BoxFrame, NodeId};
use crate::lesson::Search;
use crate::run::AabbRun;

pub fn caption(run: &AabbRun, cx: &StepCtx<AabbRun>) -> String {
    let tree = &run.tree;
    let n = |id: NodeId| tree.name(id).to_string();
    let brute = run.scene.search == Search::BruteForce;
    let Some(step) = cx.step else {
        return String::new();
    };
    let mut s = match *step {
        AabbStep::Split {
            node,
            axis,
            at,
            left,
            right,
            comparisons,
        } => {
            let how = match build_select(run) {
                crate::aabb::Select::Quickselect => "QuickSelect the median",
                crate::aabb::Select::Sort => "Sort the shapes",
            };
            let so_far: u64 = cx.build_facts.comparisons();
            format!(
                "Split {}: {how} on {} ({}, {so_far} so far) and split at {} = {}: {} below, {} from it.",
                n(node),
                axis_name(axis),
                text::count(comparisons as usize, "comparison"),
                axis_name(axis),
                fmt_num(at),
                text::count(left as usize, "shape"),
                right
            )
        }
        AabbStep::Fit {
            node,
            refit_area,
            transformed_area,
        } => {
            let slop = transformed_area - refit_area;
            format!(
                "Fit {}'s xfBB: re-fitting the points gives area {}, transforming the box gives {} ({} of slop). This tree uses {}.",
                n(node),
                fmt_num(refit_area),
                fmt_num(transformed_area),
                fmt_num(slop.max(0.0)),
                method_words(tree.method())
            )
        }
        AabbStep::Push { node } => match tree.node(node).parent {
            Some(p) => format!(
                "Push {}, a child of {}: RayHitSubTree(ixfRay, {}) comes later.",
                n(node),
                n(p),
                n(node)
            ),
            None => format!("Push the root {}: RayHitSubTree(ray, {}).", n(node), n(node)),
        },
        AabbStep::Pop { node } => match tree.node(node).parent {
            Some(p) => format!(
                "Pop {}: RayHitSubTree(ixfRay, {}), with the ray in {}'s frame.",
                n(node),
                n(node),
                n(p)
            ),
            None => format!("Pop {}: RayHitSubTree(ray, {}).", n(node), n(node)),
        },
        AabbStep::TestBox {
            node,
            frame,
            hit,
            culled,
            t0,
            t1,
        } => {
            let (what, ray) = match frame {
                BoxFrame::XfBb => ("xfBB", "ray"),
                BoxFrame::Bb => ("BB", "ixfRay"),
            };
            if run.scene.slabs {
                slab_words(run, node, frame, hit, culled, (t0, t1))
            } else if hit {
                format!(
                    "RayHitsBB({ray}, {}.{what}): hit. The ray is inside for t from {} to {}.",
                    n(node),
                    fmt_num(t0),
                    fmt_num(t1)
                )
            } else if culled {
                format!(
                    "RayHitsBB({ray}, {}.{what}): the box lies beyond the closest hit so far, so {} is skipped.",
                    n(node),
                    n(node)
                )
            } else {
                format!(
                    "RayHitsBB({ray}, {}.{what}): miss, so nothing inside {} can be hit. Skip it.",
                    n(node),
                    n(node)
                )
            }
        }
        AabbStep::Transform { node } => format!(
            "ixfRay = Inverse({}.xf) * ray: the ray enters {}'s own frame.",
            n(node),
            n(node)
        ),
        AabbStep::TestShape { node, t } => {
            let call = if brute {
                format!("{}.intersect(ray)", n(node))
            } else {
                format!("RayHitGeometry(ixfRay, {}.geom)", n(node))
            };
            let bound = run.scene.bound;
            match t {
                Some(t) => format!("{call}: hit at t = {}.", fmt_num(t)),
                None if brute && bound != Bound::None => format!(
                    "{call}: miss, though the ray hit its bounding {}: a false positive, the price of a loose bound.",
                    bound.name()
                ),
                None => format!("{call}: miss."),
            }
        }
        AabbStep::TestBound {
            node,
            bound,
            hit,
            t0,
            t1,
        } => {
            let what = format!("{}'s bounding {}", n(node), bound.name());
            if hit {
                format!(
                    "RayHitsBound(ray, {what}): hit, for t from {} to {}. So test {} itself.",
                    fmt_num(t0),
                    fmt_num(t1),
                    n(node)
                )
            } else {
                format!(
                    "RayHitsBound(ray, {what}): miss, so the ray cannot hit {} inside it. Skip {} untested.",
                    n(node),
                    n(node)
                )
            }
        }
        // (Only a collide or a camera run has these; each has its own captions.)
        AabbStep::Pixel { .. }
        | AabbStep::PushPair { .. }
        | AabbStep::PopPair { .. }
        | AabbStep::TestPairBox { .. }
        | AabbStep::TestPairShapes { .. } => String::new(),
        AabbStep::Closest { node, t } => {
            if brute {
                format!("t_hit = min(t_hit, {}): {} is the closest so far.", fmt_num(t), n(node))
            } else {
                format!(
                    "ray.collisionInfo.update: {} is the closest hit so far, at t = {}.",
                    n(node),
                    fmt_num(t)
                )
            }
        }
        AabbStep::Cull { node, t0, limit } => {
            let why = if t0.is_nan() {
                "the ray misses its xfBB".to_string()
            } else if limit.is_finite() {
                format!(
                    "the ray enters its xfBB at t = {}, beyond the closest hit so far (t = {})",
                    fmt_num(t0),
                    fmt_num(limit)
                )
            } else {
                format!("the ray enters its xfBB only at t = {}", fmt_num(t0))
            };
            format!(
                "Skip {} without pushing it: {why}, so nothing inside can be hit first.",
                n(node)
            )
        }
    };
    // The build's last step: what finding the medians cost, level by level.
    let comparisons = cx.build_facts.comparisons();
    if cx.phase == Phase::Build && cx.built && comparisons > 0 {
        let mut levels: Vec<u64> = Vec::new();
        for st in run.build.iter() {
            if let AabbStep::Split { node, comparisons, .. } = *st {
                let d = tree.node(node).depth as usize;
                if levels.len() <= d {
                    levels.resize(d + 1, 0);
                }
                levels[d] += comparisons;
            }
        }
        let list = levels.iter().map(u64::to_string).collect::<Vec<_>>().join(", ");
        let n = tree.shapes.len();
        s.push_str(&format!(
            " In all {comparisons} comparisons; level by level, from the root: {list}."
        ));
        s.push_str(&match build_select(run) {
            crate::aabb::Select::Sort => format!(
                " Sorting a group of k costs about k log2 k, so a level of {n} shapes costs O(n log n), less as the groups shrink."
            ),
            crate::aabb::Select::Quickselect => format!(
                " QuickSelect on a group of k costs about 3k, so a level of {n} shapes costs O(n), whatever the group sizes; on tiny groups near the leaves a sort is as cheap."
            ),
        });
    }
    if cx.is_last() && cx.phase == Phase::Query {
        let (boxes, shapes) = cx.query_facts.counts();
        let closest = cx.query.output.last().map(|&c| n(NodeId(c)));
        let plural = |n: usize, what: &str| format!("{n} {what} test{}", if n == 1 { "" } else { "s" });
        let tests = format!("{} and {}", plural(boxes, "box"), plural(shapes, "shape"));
        let bound = run.scene.bound;
        let tests = if brute && bound != Bound::None {
            let st = &run.stats;
            format!(
                "{} and {}, {} of them false positives. Without bounds the loop makes {}",
                plural(st.bound_tests as usize, "bound"),
                plural(shapes, "shape"),
                st.false_positives,
                plural(tree.shapes.len(), "shape")
            )
        } else {
            tests
        };
        s.push_str(&match closest {
            Some(c) => format!(" Done: {c} is hit first; {tests}."),
            None => format!(" Done: the ray hits nothing; {tests}."),
        });
        if !brute {
            let all = tree.shapes.len();
            s.push_str(&format!(" The loop over every object would make {all}."));
            if boxes + shapes > all {
                s.push_str(" Here the tree did more work: on a handful of objects, testing the boxes costs more than it saves.");
            }
        }
    }
    s
}

/// The bound compared with `b`.
pub(super) fn other(b: Bound) -> Bound {
    match b {
        Bound::Circle => Bound::Box,
        _ => Bound::Circle,
    }
}

fn axis_name(a: Axis) -> &'static str {
    match a {
        Axis::X => "x",
        Axis::Y => "y",
    }
}

/// A box test told axis by axis, as the slides put it: "tin = max(tinx,
/// tiny), tout = min(toutx, touty); the line goes through the box if the
/// intervals overlap".
fn slab_words(run: &AabbRun, node: NodeId, frame: BoxFrame, hit: bool, culled: bool, (t0, t1): (f64, f64)) -> String {
    use crate::geom::Slab;
    let tree = &run.tree;
    let boxes = tree.boxes(node);
    let (bx, what) = match frame {
        BoxFrame::XfBb => (boxes.xf_bb, "xfBB"),
        BoxFrame::Bb => (boxes.bb, "BB"),
    };
    let name = format!("{}.{what}", tree.name(node));
    let slabs = tree.ray_for(&run.ray, node, frame).slabs(&bx);
    let mut parts = Vec::new();
    for (axis, s) in ["x", "y"].into_iter().zip(slabs) {
        match s {
            Slab::Never => {
                return format!(
                    "The ray runs parallel to the {axis} axis, outside {name}'s {axis} slab: it is never between the box's two {axis} lines, so it misses the box."
                )
            }
            Slab::Always => parts.push(format!("it is always in the {axis} slab (it runs parallel to it)")),
            Slab::Between(a, b) => parts.push(format!("{axis} slab: t from {} to {}", fmt_num(a), fmt_num(b))),
        }
    }
    let (ins, outs): (Vec<f64>, Vec<f64>) = slabs
        .iter()
        .filter_map(|s| match *s {
            Slab::Between(a, b) => Some((a, b)),
            _ => None,
        })
        .unzip();
    let list = |v: &[f64]| v.iter().map(|&t| fmt_num(t)).collect::<Vec<_>>().join(", ");
    let tin = ins.iter().fold(0.0f64, |m, &t| m.max(t));
    let tout = outs.iter().fold(f64::INFINITY, |m, &t| m.min(t));
    let head = format!(
        "{}. tin = max(0, {}) = {}, tout = min({}) = {}",
        parts.join("; "),
        list(&ins),
        fmt_num(tin),
        list(&outs),
        fmt_num(tout)
    );
    if hit {
        format!(
            "{head}: tin <= tout, the intervals overlap, so the ray goes through {name}, for t from {} to {}.",
            fmt_num(t0),
            fmt_num(t1)
        )
    } else if culled {
        format!(
            "{head}: the ray goes through the box, but only beyond the closest hit so far, so {} is skipped.",
            tree.name(node)
        )
    } else if tout < 0.0 {
        format!("{head}: tout < 0, the box lies behind where the ray starts, so the ray misses {name}.")
    } else {
        format!(
            "{head}: tin > tout, the intervals do not overlap, so the ray misses {name}, though it crosses both slabs."
        )
    }
}

/// How the lesson's build finds its medians.
fn build_select(run: &AabbRun) -> crate::aabb::Select {
    match &run.scene.tree {
        crate::lesson::Tree::Shapes { build, .. } => build.select,
        crate::lesson::Tree::Hierarchy(_) => crate::aabb::Select::Quickselect,
    }
}
