//! Frames of a region quadtree lesson: the pixels, the cells split so far,
//! and the leaves of one colour.

use super::super::canvas::{Canvas, Marker, View};
use super::super::display::{Dash, Rect, Stroke};
use super::super::layout::{self, Layout};
use super::super::legend::{self, Swatch};
use super::super::source::StepCtx;
use super::super::text;
use super::super::tree::{self, Look};
use super::*;
use crate::geom::DVec2;
use crate::quadtree::{NodeId, RegionStep};
use crate::run::ImageRun;
use crate::trace::Mark;

pub(super) const IMAGE: &[&str] = &[
    "Build(square)",
    "  count its set pixels (summed-area table)",
    "  if all are set or none: a leaf of one colour",
    "  else split into NW, NE, SW, SE",
    "    Build each quadrant",
];

pub fn caption(run: &ImageRun, cx: &StepCtx<ImageRun>) -> String {
    let tree = &run.tree;
    // "the root square", "square NW.SE": never "square root".
    let n = |id: NodeId| match tree.node(id).name() {
        root if id == NodeId(0) => format!("the {root} square"),
        name => format!("square {name}"),
    };
    let cap = |s: String| {
        let mut ch = s.chars();
        ch.next()
            .map_or(String::new(), |f| f.to_uppercase().chain(ch).collect())
    };
    let Some(step) = cx.step else {
        return String::new();
    };
    let mut s = match *step {
        RegionStep::Push { node } => format!("Push {}.", n(node)),
        RegionStep::Pop { node } => format!("Pop {}.", n(node)),
        RegionStep::Count { node, filled, total } => {
            format!(
                "{} has {filled} of its {} set.",
                cap(n(node)),
                text::count(total as usize, "pixel")
            )
        }
        RegionStep::Split { node } => format!(
            "{} is mixed, neither all set nor all clear: split it into four quadrants.",
            cap(n(node))
        ),
        RegionStep::Leaf { node, value } => format!(
            "{} is uniform ({}): one leaf stands for {}.",
            cap(n(node)),
            if value { "all set" } else { "all clear" },
            match tree.node(node).size {
                1 => "its one pixel".to_string(),
                s => format!("all its {} pixels", s * s),
            }
        ),
    };
    if cx.is_last() {
        s.push_str(&format!(
            " Done: {} instead of {}.",
            match cx.build.output.len() {
                1 => "1 leaf".to_string(),
                k => format!("{k} leaves"),
            },
            text::count((tree.side * tree.side) as usize, "pixel")
        ));
    }
    s
}

/// The frame as layers: the legend and the view; the pixels, the squares
/// (leaves made, those on the stack, the step's); then the tree, the lists
/// and the pseudo-code.
pub fn draw(c: &mut Canvas, lay: &Layout, run: &ImageRun, cx: &StepCtx<ImageRun>, hot: Option<u32>) {
    let th = c.theme.clone();
    let inner = layout::panel(c, lay.scene, "Image");
    let root = run.tree.world_box(NodeId(0));
    let rows = vec![
        (Swatch::Fill(th.tint(th.ink, 0.75)), "a set pixel"),
        (Swatch::Cell(None, Stroke::new(th.hit, 2.0)), "a leaf: one colour"),
        (
            Swatch::Cell(None, Stroke::new(th.active, 1.4).dashed(Dash::Dashed)),
            "on the stack",
        ),
        (Swatch::Cell(None, Stroke::new(th.current, 3.0)), "the step's square"),
    ];
    let present = || {
        vec![
            true,
            !cx.build.output.is_empty(),
            !cx.build.stack.is_empty(),
            cx.step.is_some(),
        ]
    };
    let (inner, lay) = legend::place_in(c, lay, inner, rows, &present, root.size());
    let view = c.scene_view(root, inner, 0.03);
    c.list.scene = Some(view.map());
    pixels(c, &view, run);
    squares(c, &view, run, cx, hot);
    if let Some(r) = lay.tree {
        tree_panel(c, r, run, cx, hot);
    }
    lists(c, &lay, run, cx);
    let line = cx.step.map(|s| match s {
        RegionStep::Count { .. } => 1,
        RegionStep::Leaf { .. } => 2,
        RegionStep::Split { .. } => 3,
        RegionStep::Push { .. } => 4,
        RegionStep::Pop { .. } => 0,
    });
    layout::code(c, lay.code, "Pseudo-code: a region quadtree of pixels", IMAGE, line);
}

/// The set pixels.
fn pixels(c: &mut Canvas, view: &View, run: &ImageRun) {
    let (tree, fill) = (&run.tree, c.theme.tint(c.theme.ink, 0.75));
    let side = tree.side;
    for row in 0..side {
        for col in 0..side {
            if tree.pixel(col, row) {
                let b = crate::geom::Aabb::new(
                    DVec2::new(col as f64, (side - row - 1) as f64),
                    DVec2::new(col as f64 + 1.0, (side - row) as f64),
                );
                c.rect(view.rect(&b), Some(fill), None);
            }
        }
    }
}

/// The leaves made so far, outlined; the squares on the stack, dashed;
/// the step's (or the hovered) square ringed; the image's outline.
fn squares(c: &mut Canvas, view: &View, run: &ImageRun, cx: &StepCtx<ImageRun>, hot: Option<u32>) {
    let (th, tree) = (c.theme.clone(), &run.tree);
    for &code in &cx.build.output {
        let r = view.rect(&tree.world_box(NodeId(code)));
        c.rect(r, None, Some(Stroke::new(th.hit, 2.0)));
    }
    for &code in &cx.build.stack {
        let r = view.rect(&tree.world_box(NodeId(code)));
        c.rect(r, None, Some(Stroke::new(th.active, 1.4).dashed(Dash::Dashed)));
    }
    for i in 0..tree.nodes.len() {
        let r = view.rect(&tree.world_box(NodeId(i as u32)));
        c.list.targets.push((r, i as u32));
    }
    if let Some(code) = cx.step.and_then(crate::trace::TraceStep::item).or(hot) {
        let r = view.rect(&tree.world_box(NodeId(code)));
        c.rect(r, None, Some(Stroke::new(th.current, 3.0)));
    }
    let outline = view.rect(&tree.world_box(NodeId(0)));
    c.rect(outline, None, Some(Stroke::new(th.muted, 1.0)));
}

/// The tree: only the squares visited so far, with its legend.
fn tree_panel(c: &mut Canvas, r: Rect, run: &ImageRun, cx: &StepCtx<ImageRun>, hot: Option<u32>) {
    let (th, tree) = (c.theme.clone(), &run.tree);
    let step_item = cx.step.and_then(crate::trace::TraceStep::item);
    let mut area = layout::panel(c, r, "Region quadtree   (children NW, NE, SW, SE)");
    let label = |i: usize| {
        let n = tree.node(NodeId(i as u32));
        short(n.depth, n.path)
    };
    let split = |plain: Look| Look {
        fill: th.panel,
        ring: Stroke::new(th.ink, 1.4).dashed(Dash::Dashed),
        marker: Some((Marker::Ring, th.ink)),
        ..plain
    };
    let look = |i: usize| {
        let (code, b) = (i as u32, cx.build);
        let leaf = b.output_places().contains_key(&code);
        let (fill, ring, marker) = if leaf {
            let f = if tree.node(NodeId(code)).value() {
                th.tint(th.ink, 0.75)
            } else {
                th.background
            };
            (f, Stroke::new(th.hit, 2.0), None)
        } else if b.is_pending(code) {
            Look::waiting(&th).parts()
        } else if b.mark(code) == Mark::Miss {
            split(Look::plain(&th)).parts()
        } else {
            (th.background, Stroke::new(th.ink, 1.4), None)
        };
        Look {
            visible: b.mark(code) != Mark::Untested || b.is_pending(code) || leaf || step_item == Some(code),
            fill,
            ring,
            marker,
            current: step_item == Some(code),
            hot: hot == Some(code),
        }
    };
    let focus = tree::Focus {
        current: step_item.map(|c| c as usize),
        hot: hot.map(|c| c as usize),
    };
    let plain = Look::plain(&th);
    let leaf_ring = Stroke::new(th.hit, 2.0);
    let entries = [
        (
            Look {
                fill: th.tint(th.ink, 0.75),
                ring: leaf_ring,
                ..plain
            },
            "leaf, set",
        ),
        (
            Look {
                ring: leaf_ring,
                ..plain
            },
            "leaf, clear",
        ),
        (Look::waiting(&th), "on the stack"),
        (split(plain), "split"),
    ];
    area = legend::nodes(c, area, &entries);
    tree::draw(c, area, cx.shape, cx.built, focus, &look, &label);
}

/// The stack and the leaves. A deep tree's paths (NW.NE.SW.NW.SW.SE) are
/// too long for the lists: there a square goes by its size and its top
/// left pixel.
fn lists(c: &mut Canvas, lay: &Layout, run: &ImageRun, cx: &StepCtx<ImageRun>) {
    let tree = &run.tree;
    let deep = tree.side >= DEEP_SIDE;
    let list_name = |id: NodeId| {
        let n = tree.node(id);
        if deep {
            format!("{0}×{0} at {1},{2}", n.size, n.col, n.row)
        } else {
            n.name()
        }
    };
    let stack_title = if deep {
        "Stack: squares at column,row"
    } else {
        "Stack (top first)"
    };
    layout::stack_of(c, lay.stack, stack_title, "top", &cx.build.stack, |code| {
        list_name(NodeId(code))
    });
    let out = &cx.build.output;
    let item = |k: usize| {
        let id = NodeId(out[k]);
        format!("{} {}", list_name(id), if tree.node(id).value() { "#" } else { "." })
    };
    let last = matches!(cx.step, Some(RegionStep::Leaf { .. }));
    layout::output_lazy(
        c,
        lay.output,
        "Leaves (# set, . clear)",
        out.len(),
        &item,
        &|_| None,
        last,
    );
}

/// From this image side up, the lists name squares by place, not path.
const DEEP_SIDE: u32 = 64;
