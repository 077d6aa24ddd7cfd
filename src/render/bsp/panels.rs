//! The tree, the stack, the output and the pseudo-code of a BSP frame.

use super::super::canvas::{Canvas, Marker};
use super::super::display::{Dash, Stroke};
use super::super::layout::{self, Entry, Layout};
use super::super::legend;
use super::super::source::{Phase, StepCtx};
use super::super::tree::{self, EdgeKind, Look, TreeNode};
use super::*;
use crate::bsp::{BspStep, BspTree, Class, FragId, NodeId, Order};
use crate::lesson::RuleName;
use crate::run::BspRun;

pub(super) const BUILD_CODE: &[&str] = &[
    "BuildBSP(segments)",
    "  if segments is empty: return empty",
    "  select a splitter s (rule: {rule})",
    "  for each other segment t",
    "    classify t against s's line",
    "    if t spans the line: cut t in two",
    "  node.front = BuildBSP(segments in front)",
    "  node.back  = BuildBSP(segments behind)",
];

pub(super) const PAINT_CODE: &[&str] = &[
    "Visibility(root, eye)  // save nodes when popped",
    "  node = root",
    "  loop",
    "    while node is not empty",
    "      which side of node's line is the eye on?",
    "      push node",
    "      node = child {far} the eye",
    "    if the stack is empty: done",
    "    node = pop   // pop before traversing children",
    "    save node's segments",
    "    node = child {near} the eye",
];

/// The diagram's nodes: front child, then back.
pub(super) fn tree_shape(tree: &BspTree) -> tree::Shape {
    let nodes: Vec<TreeNode> = tree
        .nodes
        .iter()
        .enumerate()
        .map(|(i, n)| {
            let id = NodeId(i as u32);
            let edge = match n.parent {
                Some(p) if tree.node(p).front == Some(id) => EdgeKind::Front,
                Some(_) => EdgeKind::Back,
                None => EdgeKind::Plain,
            };
            TreeNode {
                edge,
                code: tree.splitter(id).0,
            }
        })
        .collect();
    let children = |i: usize| {
        let n = &tree.nodes[i];
        n.front.into_iter().chain(n.back).map(|k| k.0 as usize)
    };
    tree::Shape::new(nodes, children, tree.root.map(|r| r.0 as usize), true)
}

pub(super) fn draw_tree(
    c: &mut Canvas,
    lay: &Layout,
    tree: &BspTree,
    cx: &StepCtx<BspRun>,
    node_made: &dyn Fn(NodeId) -> bool,
    step_node: Option<NodeId>,
    hot: Option<u32>,
) {
    let th = c.theme.clone();
    let Some(tree_r) = lay.tree else { return };
    let mut area = layout::panel(c, tree_r, "BSP tree   (front edges solid, back edges dashed)");
    // The node states of the traversal, in a legend under the tree.
    if cx.query_side() {
        let plain = Look::plain(&th);
        let entries = [
            (
                Look {
                    fill: th.tint(th.hit, 0.55),
                    ring: Stroke::new(th.done, 1.8),
                    marker: Some((Marker::Dot, th.done)),
                    ..plain
                },
                "saved",
            ),
            (Look::waiting(&th), "on the stack"),
            (
                Look {
                    fill: th.panel,
                    ring: Stroke::new(th.ink, 1.4).dashed(Dash::Dotted),
                    ..plain
                },
                "side tested",
            ),
            (plain, "not reached yet"),
        ];
        area = legend::nodes(c, area, &entries);
    }
    let pending = cx.query;
    let saved_at = cx.query.output_places();
    let look = |i: usize| {
        let id = NodeId(i as u32);
        let code = tree.splitter(id).0;
        let q = cx.query;
        let on_stack = pending.is_pending(code);
        let saved = saved_at.contains_key(&code);
        let (fill, ring, marker) = if saved {
            (
                th.tint(th.hit, 0.55),
                Stroke::new(th.done, 1.8),
                Some((Marker::Dot, th.done)),
            )
        } else if on_stack {
            Look::waiting(&th).parts()
        } else if q.mark(code) != crate::trace::Mark::Untested {
            (th.panel, Stroke::new(th.ink, 1.4).dashed(Dash::Dotted), None)
        } else {
            (th.background, Stroke::new(th.ink, 1.4), None)
        };
        Look {
            visible: node_made(id),
            fill,
            ring,
            marker,
            current: step_node == Some(id),
            hot: hot == Some(code),
        }
    };
    let label = |i: usize| {
        let names: Vec<&str> = tree
            .node_frags(NodeId(i as u32))
            .iter()
            .map(|&f| tree.frag(f).name.as_str())
            .collect();
        names.join(",")
    };
    let focus = tree::Focus {
        current: step_node.map(|n| n.0 as usize),
        hot: hot.and_then(|h| cx.shape.index_of(h)),
    };
    tree::draw(c, area, cx.shape, cx.built, focus, &look, &label);
}

pub(super) fn draw_lists(c: &mut Canvas, lay: &Layout, run: &BspRun, cx: &StepCtx<BspRun>) {
    let tree = &run.tree;
    let b = &run.scene;
    let n = |f: u32| tree.frag(FragId(f)).name.clone();
    let rule = match b.splitter.rule {
        RuleName::First => "first".to_string(),
        RuleName::Random => format!("random, seed {}", b.splitter.seed),
        RuleName::LeastSplits => "least splits".to_string(),
    };
    if cx.query_side() {
        layout::stack_of(c, lay.stack, "Stack (top first)", "top", &cx.query.stack, n);
        let out = &cx.query.output;
        let title = match b.order {
            Order::BackToFront => "Painted, back to front",
            Order::FrontToBack => "Visited, front to back",
        };
        layout::output_lazy(
            c,
            lay.output,
            title,
            out.len(),
            &|k| n(out[k]),
            &|k| Some(out[k]),
            matches!(cx.step, Some(BspStep::Emit { .. })),
        );
    } else {
        // During the build: how the segments fall at the node being split,
        // newest first.
        let facts = cx.build_facts;
        let node = facts.splitting();
        let entries = facts.sorted_since_split().map(|s| match *s {
            Sorted::Class(frag, class) => {
                let w = match class {
                    Class::Front => "front",
                    Class::Back => "back",
                    Class::On => "on line",
                    Class::Spanning => "spans",
                };
                Entry {
                    name: format!("{}  {w}", n(frag.0)),
                    key: None,
                    code: None,
                }
            }
            Sorted::Cut(front, back) => Entry {
                name: format!("cut: {}, {}", n(front.0), n(back.0)),
                key: None,
                code: None,
            },
        });
        let title = match node {
            Some(nd) => format!("Sides of {}'s line", n(nd.0)),
            None => "Sides of the splitter's line".to_string(),
        };
        layout::stack_lazy(c, lay.stack, &title, "new", facts.sorted_count(), entries);
        let out = &cx.build.output;
        layout::output_lazy(
            c,
            lay.output,
            "Nodes made",
            out.len(),
            &|k| n(out[k]),
            &|_| None,
            matches!(cx.step, Some(BspStep::Split { .. })),
        );
    }
    // Pseudo-code.
    let (code, line, title) = if cx.query_side() {
        let (far, near) = order_words(b.order);
        let lines: Vec<String> = PAINT_CODE
            .iter()
            .map(|s| s.replace("{far}", far).replace("{near}", near))
            .collect();
        let line = cx.step.map(|s| match s {
            BspStep::Side { .. } => 4,
            BspStep::Push { .. } => 5,
            BspStep::Pop { .. } => 8,
            _ => 9,
        });
        let line = if cx.is_last() && cx.phase == Phase::Query {
            Some(7)
        } else {
            line
        };
        (lines, line, "Pseudo-code: visibility traversal")
    } else {
        let lines: Vec<String> = BUILD_CODE.iter().map(|s| s.replace("{rule}", &rule)).collect();
        let line = cx.step.map(|s| match s {
            BspStep::Candidate { .. } | BspStep::Split { .. } => 2,
            BspStep::Classify { .. } => 4,
            BspStep::Cut { .. } => 5,
            BspStep::Empty { .. } => 1,
            _ => 0,
        });
        (lines, line, "Pseudo-code: building the tree")
    };
    let refs: Vec<&str> = code.iter().map(|s| s.as_str()).collect();
    layout::code(c, lay.code, title, &refs, line);
}
