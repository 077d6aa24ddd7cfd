//! The tree, the stack, the lists and the pseudo-code of an AABB frame.

use super::super::canvas::{Canvas, Marker};
use super::super::display::{Dash, Stroke};
use super::super::layout::{self, fmt_num, Entry, Layout};
use super::super::legend;
use super::super::source::{Phase, StepCtx};
use super::super::tree::{self, EdgeKind, Look, TreeNode};
use crate::aabb::{AabbStep, AabbTree, BoxFrame, BoxMethod, NodeId};
use crate::lesson::Search;
use crate::run::AabbRun;
use crate::trace::Mark;

pub(super) const RAY_HIT_SUBTREE: &[&str] = &[
    "RayHitSubTree(&ray, node)",
    "  If RayHitsBB(ray, node.xfBB)",
    "    ixfRay = Inverse(node.xf) * ray",
    "    If RayHitsBB(ixfRay, node.BB)",
    "      If node is group",
    "        Foreach child in node.children",
    "          RayHitSubTree(ixfRay, child)",
    "      else // node not group",
    "        RayHitGeometry(ixfRay, node.geom)",
    "        ray.collisionInfo.update(ixfRay)",
];

/// The loop with a bound before each object.
pub(super) const BOUNDED_LOOP: &[&str] = &[
    "Trace(ray)",
    "  t_hit = infinity",
    "  For object in scene",
    "    If RayHitsBound(ray, object.bound)",
    "      t_hit = min(object.intersect(ray), t_hit)",
    "  shade at t_hit",
];

pub(super) const RAY_TRACER_LOOP: &[&str] = &[
    "Trace(ray)",
    "  t_hit = infinity",
    "  For object in scene",
    "    t_hit = min(object.intersect(ray), t_hit)",
    "  shade at t_hit",
];

/// A tree given as a scene hierarchy is not built, only fitted: each node's
/// box, leaves first, in its own frame.
pub(super) const FIT_GIVEN: &[&str] = &[
    "FitSubTree(node)   // the hierarchy is given",
    "  if node is a leaf: fit its geometry's box",
    "  else:",
    "    Foreach child in node.children",
    "      FitSubTree(child)",
    "    fit the box around the children",
    "    (1) min/max of the transformed points",
    "    (2) transform the box: adds slop",
];

pub(super) const BUILD: &[&str] = &[
    "Build(shapes, axis)",
    "  if one shape: a leaf; fit its box",
    "  Sort (or QuickSelect) on axis",
    "    and split at the median",
    "  left  = Build(lower half, the other axis)",
    "  right = Build(upper half, the other axis)",
    "  fit the box around the children",
    "    (1) min/max of the transformed points",
    "    (2) transform the box: adds slop",
];

/// The diagram's nodes: each node's children, in order.
pub(super) fn tree_shape(tree: &AabbTree) -> tree::Shape {
    let nodes: Vec<TreeNode> = (0..tree.nodes.len())
        .map(|i| TreeNode {
            edge: EdgeKind::Plain,
            code: i as u32,
        })
        .collect();
    let children = |i: usize| tree.children(NodeId(i as u32)).iter().map(|k| k.0 as usize);
    tree::Shape::new(nodes, children, tree.root.map(|r| r.0 as usize), false)
}

#[allow(clippy::too_many_arguments)]
pub(super) fn draw_tree(
    c: &mut Canvas,
    lay: &Layout,
    tree: &AabbTree,
    cx: &StepCtx<AabbRun>,
    fitted: &dyn Fn(NodeId) -> bool,
    step_node: Option<NodeId>,
    hot: Option<u32>,
    brute: bool,
) {
    let th = c.theme.clone();
    let title = if brute {
        "AABB tree (not used by the ray tracer loop)"
    } else {
        "AABB tree   (a transform at every node)"
    };
    let Some(tree_r) = lay.tree else { return };
    let mut area = layout::panel(c, tree_r, title);
    // In the build, a node is drawn once a split has made it, dotted until
    // its box is fitted; the children of the step's split are its halves.
    // A tree no split makes (a given one, or a lone leaf) is there from
    // the start.
    let given = matches!(cx.build_facts.splits(), []) && !matches!(cx.step, Some(AabbStep::Split { .. }));
    let building = cx.phase == Phase::Build && !cx.built;
    let made = made_by_splits(tree, cx, building && !given);
    let halves: [Option<NodeId>; 2] = match cx.step {
        Some(&AabbStep::Split { node, .. }) => {
            let k = tree.children(node);
            [k.first().copied(), k.get(1).copied()]
        }
        _ => [None, None],
    };
    let half_fill = [th.tint(th.front, 0.55), th.tint(th.back, 0.55)];
    let unfitted = (th.panel, Stroke::new(th.ink, 1.4).dashed(Dash::Dotted));
    if building {
        area = legend::nodes(c, area, &build_legend(&th, halves[0].is_some(), unfitted, half_fill));
    }
    let closest = cx.query.output.last().copied();
    let look = |i: usize| {
        let code = i as u32;
        let q = cx.query;
        let id = NodeId(code);
        let half = halves.iter().position(|&h| h == Some(id));
        let (fill, ring, marker) = if let Some(h) = half {
            (half_fill[h], Stroke::new(th.ink, 1.4), None)
        } else if building && !fitted(id) {
            (unfitted.0, unfitted.1, None)
        } else if closest == Some(code) {
            (
                th.tint(th.hit, 0.6),
                Stroke::new(th.done, 2.0),
                Some((Marker::Diamond, th.done)),
            )
        } else {
            match q.mark(code) {
                Mark::Hit => (
                    th.tint(th.hit, 0.3),
                    Stroke::new(th.hit, 2.2),
                    Some((Marker::Dot, th.hit)),
                ),
                Mark::Miss => Look::missed(&th).parts(),
                Mark::Skipped => (
                    th.background,
                    Stroke::new(th.muted, 2.0).dashed(Dash::Dotted),
                    Some((Marker::Ring, th.muted)),
                ),
                _ if q.is_pending(code) => Look::waiting(&th).parts(),
                _ => (th.background, Stroke::new(th.ink, 1.4), None),
            }
        };
        let shown = fitted(id) || cx.phase == Phase::Intro || (building && (given || made[i]));
        Look {
            visible: shown,
            fill,
            ring,
            marker,
            current: step_node == Some(NodeId(code)),
            hot: hot == Some(code),
        }
    };
    let label = |i: usize| tree.name(NodeId(i as u32)).to_string();
    let focus = tree::Focus {
        current: step_node.map(|n| n.0 as usize),
        hot: hot.map(|h| h as usize),
    };
    tree::draw(c, area, cx.shape, cx.built, focus, &look, &label);
}

pub(super) fn draw_lists(c: &mut Canvas, lay: &Layout, run: &AabbRun, cx: &StepCtx<AabbRun>, brute: bool) {
    let tree = &run.tree;
    let n = |id: u32| tree.name(NodeId(id)).to_string();
    let query_side = cx.query_side();
    if query_side {
        let title = if brute { "Stack (not used)" } else { "Stack (top first)" };
        layout::stack_of(c, lay.stack, title, "top", &cx.query.stack, n);
        let closest = cx.query_facts.closest();
        layout::output_lazy(
            c,
            lay.output,
            "Closest hit so far",
            closest.len(),
            &|k| format!("{}  t={}", n(closest[k].0 .0), fmt_num(closest[k].1)),
            &|_| None,
            matches!(cx.step, Some(AabbStep::Closest { .. })),
        );
    } else {
        let fits = cx.build_facts.fits();
        let entries = fits.iter().rev().map(|&(node, slop)| Entry {
            name: n(node.0),
            key: Some(slop),
            code: Some(node.0),
        });
        layout::stack_lazy(c, lay.stack, "Slop of method (2)", "new", fits.len(), entries);
        let out = &cx.build.output;
        layout::output_lazy(
            c,
            lay.output,
            "Nodes fitted",
            out.len(),
            &|k| n(out[k]),
            &|_| None,
            matches!(cx.step, Some(AabbStep::Fit { .. })),
        );
    }
    draw_code(c, lay, run, cx, brute);
}

/// The nodes a build has made so far, where they come and go with its
/// splits (`tracked`): every split node and its children.
fn made_by_splits(tree: &AabbTree, cx: &StepCtx<AabbRun>, tracked: bool) -> Vec<bool> {
    if !tracked {
        return Vec::new();
    }
    let mut made = vec![false; tree.nodes.len()];
    for &(node, ..) in cx.build_facts.splits() {
        made[node.0 as usize] = true;
        for &k in tree.children(node) {
            made[k.0 as usize] = true;
        }
    }
    made
}

/// The build's node looks, with the split's two halves where a split is
/// the step.
fn build_legend(
    th: &super::super::theme::Theme,
    split: bool,
    unfitted: (crate::render::display::Rgba, Stroke),
    half_fill: [crate::render::display::Rgba; 2],
) -> Vec<(Look, &'static str)> {
    let plain = Look::plain(th);
    let mut entries = vec![
        (plain, "box fitted"),
        (
            Look {
                fill: unfitted.0,
                ring: unfitted.1,
                ..plain
            },
            "box not fitted yet",
        ),
    ];
    if split {
        entries.push((
            Look {
                fill: half_fill[0],
                ..plain
            },
            "lower half",
        ));
        entries.push((
            Look {
                fill: half_fill[1],
                ..plain
            },
            "upper half",
        ));
    }
    entries
}

/// The pseudo-code of the phase (fitting a given tree, building one, the
/// ray tracer's loop with or without bounds, or RayHitSubTree) at the
/// step's line.
fn draw_code(c: &mut Canvas, lay: &Layout, run: &AabbRun, cx: &StepCtx<AabbRun>, brute: bool) {
    let (tree, query_side) = (&run.tree, cx.query_side());
    let (code, title, line) = if !query_side && matches!(run.scene.tree, crate::lesson::Tree::Hierarchy(_)) {
        let line = cx.step.map(|s| match s {
            AabbStep::Fit { node, .. } if tree.node(*node).shape.is_some() => 1,
            _ => {
                if tree.method() == BoxMethod::Refit {
                    6
                } else {
                    7
                }
            }
        });
        (FIT_GIVEN, "Pseudo-code: fitting the given tree", line)
    } else if !query_side {
        let line = cx.step.map(|s| match s {
            AabbStep::Split { .. } => 2,
            AabbStep::Fit { node, .. } if tree.node(*node).shape.is_some() => 1,
            _ => {
                if tree.method() == BoxMethod::Refit {
                    7
                } else {
                    8
                }
            }
        });
        (BUILD, "Pseudo-code: building the tree", line)
    } else if brute && run.scene.bound != crate::aabb::Bound::None {
        let line = cx.step.map(|s| match s {
            AabbStep::TestBound { .. } => 3,
            AabbStep::TestShape { .. } | AabbStep::Closest { .. } => 4,
            _ => 2,
        });
        let line = if cx.is_last() { Some(5) } else { line.or(Some(1)) };
        (BOUNDED_LOOP, "Pseudo-code: your ray tracer, with bounds", line)
    } else if brute {
        let line = cx.step.map(|s| match s {
            AabbStep::TestShape { .. } | AabbStep::Closest { .. } => 3,
            _ => 2,
        });
        let line = if cx.is_last() { Some(4) } else { line.or(Some(1)) };
        (RAY_TRACER_LOOP, "Pseudo-code: your ray tracer", line)
    } else {
        let line = cx.step.map(|s| match s {
            AabbStep::Push { .. } => 6,
            AabbStep::Pop { .. } => 0,
            AabbStep::TestBox {
                frame: BoxFrame::XfBb, ..
            } => 1,
            AabbStep::Transform { .. } => 2,
            AabbStep::TestBox {
                frame: BoxFrame::Bb, ..
            } => 3,
            AabbStep::TestShape { .. } => 8,
            AabbStep::Closest { .. } => 9,
            AabbStep::Cull { .. } => 1,
            _ => 0,
        });
        (RAY_HIT_SUBTREE, "Pseudo-code: ray test against the bound tree", line)
    };
    let near_first = code == RAY_HIT_SUBTREE && run.scene.search == Search::TreeNearFirst;
    let lines: Vec<&str> = code
        .iter()
        .map(|&s| {
            if near_first && s.contains("Foreach child") {
                "        Foreach child, the box the ray enters first first"
            } else {
                s
            }
        })
        .collect();
    layout::code(c, lay.code, title, &lines, line);
}
