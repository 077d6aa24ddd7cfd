//! Frames of a point quadtree lesson: the cells, the points, the query, and
//! the stack or the priority queue.

use super::super::canvas::{Canvas, Marker, Patches, View};
use super::super::display::{Anchor, Dash, Font, Pt, Rect, Stroke};
use super::super::layout::{self, fmt_num, Entry, Layout};
use super::super::legend::{self, Swatch};
use super::super::source::{Phase, StepCtx};
use super::super::theme::Theme;
use super::super::tree::{self, Look};
use super::*;
use crate::geom::DVec2;
use crate::lesson::QueryIn;
use crate::quadtree::{NodeId, PointQuadtree, QuadStep, POINT_ITEM};
use crate::run::PointsRun;
use crate::trace::Mark;

pub(super) const BUILD: &[&str] = &[
    "Build(cell)   // all points start in the root",
    "  if cell holds <= capacity points",
    "     or cell is at the maximum depth: a leaf",
    "  else split it into NW, NE, SW, SE",
    "    (east: x >= mid, north: y >= mid)",
    "    move each point into its quadrant",
    "    Build each quadrant",
];
pub(super) const RANGE: &[&str] = &[
    "RangeQuery(rect)",
    "  push root",
    "  while the stack is not empty",
    "    cell = pop",
    "    if cell does not overlap rect: skip it",
    "    if cell is a leaf",
    "      for each point: inside rect? output it",
    "    else push its non-empty children",
];
pub(super) const NEAREST: &[&str] = &[
    "Nearest(q)   // best first",
    "  enqueue root at its distance from q",
    "  while the queue is not empty",
    "    item = dequeue the nearest",
    "    if item is a point: it is the answer",
    "    if item is a leaf: enqueue its points",
    "    else enqueue its children (box distance)",
];
pub(super) const LOCATE: &[&str] = &[
    "Locate(q)",
    "  cell = root",
    "  while cell is split",
    "    cell = the quadrant that holds q",
    "  report cell and its points",
];

pub(super) fn item_name(tree: &PointQuadtree, names: &[String], code: u32) -> String {
    if code & POINT_ITEM != 0 {
        format!("point {}", names[(code & !POINT_ITEM) as usize])
    } else {
        tree.node(NodeId(code)).name()
    }
}

pub fn caption(run: &PointsRun, cx: &StepCtx<PointsRun>) -> String {
    let (tree, names) = (&run.tree, &run.names);
    let p = &run.scene;
    let n = |id: NodeId| tree.node(id).name();
    let Some(step) = cx.step else {
        return String::new();
    };
    let mut s = match *step {
        QuadStep::Split { node, count } => format!(
            "Cell {} holds {count} points, more than its capacity of {}: split it into four quadrants.",
            n(node),
            p.capacity
        ),
        QuadStep::Leaf { node, count } => {
            if count as usize > p.capacity as usize {
                format!(
                    "Cell {} is at the maximum depth {}: it stays a leaf with {count} points.",
                    n(node),
                    p.max_depth
                )
            } else {
                format!(
                    "Cell {} holds {count} point{}: a leaf.",
                    n(node),
                    if count == 1 { "" } else { "s" }
                )
            }
        }
        QuadStep::Push { node } => format!("Push cell {}.", n(node)),
        QuadStep::Pop { node } => format!("Pop cell {}.", n(node)),
        QuadStep::TestCell { node, hit } => match (p.query, hit) {
            (QueryIn::Range(_), true) => format!("Cell {} overlaps the query rectangle: look inside.", n(node)),
            (QueryIn::Range(_), false) => format!(
                "Cell {} does not overlap the query rectangle: skip it and all it holds.",
                n(node)
            ),
            (_, true) => format!("Cell {} holds the query point.", n(node)),
            (_, false) => format!("Cell {} does not hold the query point.", n(node)),
        },
        QuadStep::TestPoint { point, inside } => format!(
            "Point {} is {} the rectangle{}",
            names[point as usize],
            if inside { "inside" } else { "outside" },
            if inside { ": output it." } else { "." }
        ),
        QuadStep::Descend { node } => format!("The query point lies in quadrant {}: go down into it.", n(node)),
        QuadStep::Enqueue { item, distance } => format!(
            "Enqueue {} at distance {}.",
            item_name(tree, names, code(item)),
            fmt_num(distance)
        ),
        QuadStep::Dequeue { item, distance } => match item {
            crate::quadtree::QuadItem::Point(pt) => format!(
                "Dequeue point {} at distance {}: nothing left in the queue is nearer, so it is the nearest point.",
                names[pt as usize],
                fmt_num(distance)
            ),
            crate::quadtree::QuadItem::Node(id) => format!(
                "Dequeue cell {}, the nearest item at distance {}: open it.",
                n(id),
                fmt_num(distance)
            ),
        },
        QuadStep::Seed { leaf, point, distance } => format!(
            "The query point lies in cell {}, whose nearest point {} is at distance {}: the answer is no farther.",
            n(leaf),
            names[point as usize],
            fmt_num(distance)
        ),
        QuadStep::Skip { item, distance } => format!(
            "Skip {} at distance {}: a nearer point is already queued and comes off first, so it is never queued.",
            item_name(tree, names, code(item)),
            fmt_num(distance)
        ),
    };
    if cx.is_last() && cx.phase == Phase::Query {
        s.push_str(&match p.query {
            QueryIn::Range(_) => format!(" Done: {} points found.", cx.query.output.len()),
            QueryIn::Nearest(_) => " Done.".into(),
            QueryIn::Locate(_) => " Done.".into(),
        });
    }
    s
}

fn code(i: crate::quadtree::QuadItem) -> u32 {
    match i {
        crate::quadtree::QuadItem::Node(n) => n.0,
        crate::quadtree::QuadItem::Point(p) => p | POINT_ITEM,
    }
}

pub fn draw(c: &mut Canvas, lay: &Layout, run: &PointsRun, cx: &StepCtx<PointsRun>, hot: Option<u32>) {
    let th = c.theme.clone();
    let (tree, names) = (&run.tree, &run.names);
    let p = &run.scene;
    let inner = layout::panel(c, lay.scene, "Scene");
    let root = tree.node(tree.root()).bounds;

    // Which cells exist in this frame: the root and the children of every
    // split so far.
    let mut exists = vec![cx.built; tree.nodes.len()];
    exists[0] = true;
    if !cx.built {
        for &node in cx.build_facts.split() {
            if let Some(k) = tree.node(node).children() {
                for c in k {
                    exists[c.0 as usize] = true;
                }
            }
        }
    }
    let step_item = cx.step.and_then(crate::trace::TraceStep::item);
    let opened = cx.query_facts;
    let pending = cx.query;
    let leaves_made = cx.build.output_places();
    // In the build, the points of the step's cell: what its caption counts.
    let in_step_cell: Vec<u32> = match cx.step {
        Some(QuadStep::Split { node, .. } | QuadStep::Leaf { node, .. }) if cx.phase == Phase::Build => {
            tree.points_in(*node).to_vec()
        }
        _ => Vec::new(),
    };
    let rows = legend_rows(&th, p.query, cx.phase);
    let states: Vec<State> = rows.iter().map(|r| r.2).collect();
    let present = || -> Vec<bool> {
        let q = cx.query;
        let cells = || (0..tree.nodes.len()).filter(|&i| exists[i]).map(|i| i as u32);
        let points = || (0..tree.points.len() as u32).map(|i| (i, q.mark(i | POINT_ITEM)));
        let found = |i: u32| cx.query_facts.is_found(i) || cx.query_facts.nearest() == Some(i);
        states
            .iter()
            .map(|&st| match st {
                State::Cell | State::Query | State::Point => true,
                State::Looked => cells().any(|k| matches!(q.mark(k), Mark::Hit | Mark::Visited) || opened.is_opened(k)),
                State::Skipped => cells().any(|k| q.mark(k) == Mark::Miss),
                State::Waiting => cells().any(|k| pending.is_pending(k)),
                State::Step => step_item.is_some_and(|c| c & POINT_ITEM == 0),
                State::InStep => !in_step_cell.is_empty(),
                State::Radius => cx.query_facts.radius().is_some_and(|d| d > 0.0),
                State::Found => points().any(|(i, _)| found(i)),
                State::Outside => points().any(|(i, m)| m == Mark::Miss && !found(i)),
            })
            .collect()
    };
    let rows: Vec<(Swatch, &str)> = rows.into_iter().map(|(sw, s, _)| (sw, s)).collect();
    let (inner, lay) = if c.hall {
        // (Laid out for the build's legend and the query's.)
        let sets = [Phase::Build, Phase::Query].map(|ph| {
            legend_rows(&th, p.query, ph)
                .into_iter()
                .map(|(sw, s, _)| (sw, s))
                .collect()
        });
        legend::place_held(c, lay, inner, &sets, &rows, root.size())
    } else {
        legend::place_in(c, lay, inner, rows, &present, root.size())
    };
    let lay = &lay;
    let view = c.scene_view(root, inner, 0.03);
    c.list.scene = Some(view.map());
    let sp = |q: DVec2| view.to_screen(q);
    // Cells: shaded by the query's marks. Cells too small to see on the
    // screen are left to their parents: outlines under 5 px, fills under 2.
    const MIN_OUTLINE: f32 = 5.0;
    const MIN_FILL: f32 = 2.0;
    for (i, n) in tree.nodes.iter().enumerate() {
        if !exists[i] {
            continue;
        }
        let r = view.rect(&n.bounds);
        if r.width().min(r.height()) < MIN_FILL {
            continue;
        }
        let q = cx.query;
        let code = i as u32;
        let fill = match q.mark(code) {
            Mark::Hit | Mark::Visited => Some(th.tint(th.front, 0.28)),
            Mark::Miss => Some(th.tint(th.miss, 0.12)),
            _ if opened.is_opened(code) => Some(th.tint(th.front, 0.28)),
            _ => None,
        };
        // Shade leaves (and skipped cells); a split cell is seen through its leaves.
        if let Some(f) = fill.filter(|_| n.is_leaf() || q.mark(code) == Mark::Miss) {
            c.rect(r, Some(f), None);
        }
        if r.width().min(r.height()) >= MIN_OUTLINE {
            c.list.targets.push((r, code));
        }
    }
    for (i, n) in tree.nodes.iter().enumerate() {
        let r = view.rect(&n.bounds);
        if exists[i] && (i == 0 || r.width().min(r.height()) >= MIN_OUTLINE) {
            let st = if cx.query.mark(i as u32) == Mark::Miss {
                Stroke::new(th.miss, 1.2).dashed(Dash::Dashed)
            } else if pending.is_pending(i as u32) {
                Stroke::new(th.active, 2.0).dashed(Dash::Dashed)
            } else {
                Stroke::new(th.muted, 1.0)
            };
            c.rect(r, None, Some(st));
        }
    }
    if let Some(code) = step_item
        .filter(|&c| c & POINT_ITEM == 0)
        .or(hot.filter(|&h| h & POINT_ITEM == 0))
    {
        if let Some(n) = tree.nodes.get(code as usize) {
            c.rect(view.rect(&n.bounds), None, Some(Stroke::new(th.current, 3.0)));
        }
    }
    // The query.
    let query_pt = match p.query {
        QueryIn::Range(r) => {
            let rr = view.rect(&r.0);
            c.rect(rr, None, Some(Stroke::new(th.background, 5.0)));
            c.rect(rr, None, Some(Stroke::new(th.ray, 3.0)));
            for p in [rr.min, rr.max, Pt::new(rr.min.x, rr.max.y), Pt::new(rr.max.x, rr.min.y)] {
                c.rect(
                    Rect::from_min_max(p - Pt::splat(3.5), p + Pt::splat(3.5)),
                    Some(th.ray),
                    None,
                );
            }
            let spots = [
                (Pt::new(rr.min.x, rr.min.y - 6.0), Anchor::TopLeft),
                (Pt::new(rr.min.x, rr.max.y + 6.0), Anchor::TopLeft),
            ];
            let h = super::super::text::line_height(Font::Sans, 12.0);
            let spots = [(spots[0].0 - Pt::new(0.0, h), spots[0].1), spots[1]];
            c.label(&spots, "query", 12.0, th.ray, &inner);
            // Point labels keep off the rectangle's edges and corners.
            for (a, b) in [
                (rr.min, Pt::new(rr.max.x, rr.min.y)),
                (Pt::new(rr.min.x, rr.max.y), rr.max),
                (rr.min, Pt::new(rr.min.x, rr.max.y)),
                (Pt::new(rr.max.x, rr.min.y), rr.max),
            ] {
                c.reserve(Rect::from_min_max(a - Pt::splat(4.0), b + Pt::splat(4.0)));
            }
            None
        }
        QueryIn::Nearest(q) | QueryIn::Locate(q) => Some(q.0),
    };
    if let (Some(q), QueryIn::Nearest(_)) = (query_pt, p.query) {
        // The search radius: the distance of the last item dequeued.
        let rad = cx.query_facts.radius();
        if let Some(d) = rad.filter(|&d| d > 0.0) {
            c.circle(
                sp(q),
                (d * view.scale) as f32,
                None,
                Some(Stroke::new(th.ray, 1.4).dashed(Dash::Dashed)),
            );
        }
    }
    // Points.
    let found = cx.query_facts.found();
    let nearest = cx.query_facts.nearest();
    // The current point is drawn first, so that its neighbours' labels give way.
    let order = || {
        let cur = step_item
            .filter(|&c| c & POINT_ITEM != 0)
            .map(|c| (c & !POINT_ITEM) as usize);
        cur.into_iter()
            .chain((0..tree.points.len()).filter(move |&i| Some(i) != cur))
    };
    if tree.points.len() > DENSE {
        draw_dense(c, tree, &view, cx, step_item.or(hot));
    } else {
        for i in order() {
            let q = sp(tree.points[i]);
            let code = i as u32 | POINT_ITEM;
            let is_cur = step_item == Some(code) || hot == Some(code);
            if is_cur {
                c.circle(q, 8.0, None, Some(Stroke::new(th.current, 2.5)));
            } else if in_step_cell.contains(&(i as u32)) {
                c.circle(q, 7.0, None, Some(Stroke::new(th.current, 2.0)));
            }
            if cx.query_facts.is_found(i as u32) || nearest == Some(i as u32) {
                c.marker(Marker::Dot, q, 5.0, th.done);
            } else if cx.query.mark(code) == Mark::Miss {
                c.marker(Marker::Cross, q, 4.5, th.miss);
            } else {
                c.circle(q, 3.6, Some(th.background), Some(Stroke::new(th.ink, 1.6)));
            }
            c.reserve(Rect::from_min_max(q - Pt::splat(4.0), q + Pt::splat(4.0)));
            c.list
                .targets
                .push((Rect::from_min_max(q - Pt::splat(6.0), q + Pt::splat(6.0)), code));
        }
    }
    if let Some(q) = query_pt {
        let s = sp(q);
        c.marker(Marker::Diamond, s, 5.0, th.ray);
        c.reserve(Rect::from_min_max(s - Pt::splat(7.0), s + Pt::splat(7.0)));
        c.label(&Canvas::spots_around(s, 10.0), "q", 13.0, th.ray, &inner);
    }
    if tree.points.len() <= 200 {
        // Beside its point, or a little way off on a leader line where
        // points crowd; a name that fits nowhere is listed under the view.
        let mut unplaced = Vec::new();
        // Those the caption names, and the answer: never left out unsaid.
        let mut must: Vec<&str> = Vec::new();
        // The step's point, then those the caption names, then the answer
        // (the points found, the nearest), then the rest.
        let mut by_need: Vec<usize> = order().collect();
        let answer = |i: usize| cx.query_facts.is_found(i as u32) || nearest == Some(i as u32);
        by_need.sort_by_key(|&i| {
            (
                step_item != Some(i as u32 | POINT_ITEM),
                !c.is_named(&names[i]),
                !answer(i),
            )
        });
        for i in by_need {
            let q = sp(tree.points[i]);
            let col = if step_item == Some(i as u32 | POINT_ITEM) {
                th.current
            } else {
                th.text
            };
            if c.label(&Canvas::spots_around(q, 7.0), &names[i], 12.0, col, &inner)
                .is_some()
            {
                continue;
            }
            let far: Vec<(Pt, Anchor)> = [20.0, 32.0].iter().flat_map(|&d| Canvas::spots_around(q, d)).collect();
            match c.label(&far, &names[i], 12.0, col, &inner) {
                Some(r) => {
                    let end = Pt::new(q.x.clamp(r.min.x, r.max.x), q.y.clamp(r.min.y, r.max.y));
                    let dir = (end - q).normalize_or_zero();
                    c.line(q + dir * 4.5, end, Stroke::new(th.muted, 1.0));
                }
                None => {
                    unplaced.push(names[i].as_str());
                    if c.is_named(&names[i]) || answer(i) {
                        must.push(names[i].as_str());
                    }
                }
            }
        }
        if !unplaced.is_empty() {
            // On lines across the view, as low as they all fit, or not at all:
            // half a list would mislead.
            let s = format!("not labelled: {}", unplaced.join(", "));
            let lines = super::super::text::wrap(Font::Sans, 12.0, &s, inner.width() - 4.0);
            let h = super::super::text::line_height(Font::Sans, 12.0) + 3.0;
            let boxes = |y: f32| -> Vec<Rect> {
                lines
                    .iter()
                    .enumerate()
                    .map(|(i, l)| {
                        let m = super::super::text::measure(Font::Sans, 12.0, l);
                        Rect::new(inner.min.x + 2.0, y + i as f32 * h, m.x, m.y).inset(-1.5)
                    })
                    .collect()
            };
            let bottom = inner.max.y - h * lines.len() as f32;
            let fits = |y: f32| boxes(y).iter().all(|b| inner.encloses(b) && c.is_free(b));
            if let Some(y) = (0..60).map(|k| bottom - k as f32 * 5.0).find(|&y| fits(y)) {
                for (i, line) in lines.iter().enumerate() {
                    let at = [(Pt::new(inner.min.x + 2.0, y + i as f32 * h), Anchor::TopLeft)];
                    c.label(&at, line, 12.0, th.text, &inner);
                }
            } else {
                // No room for them all: those the caption names, at least,
                // are listed in the frame's own line.
                c.unlabelled.extend(must.iter().map(|n| n.to_string()));
            }
        }
    }

    // Tree.
    let query_side = cx.phase == Phase::Query;
    let area = lay
        .tree
        .map(|r| layout::panel(c, r, "Quadtree   (children NW, NE, SW, SE)"));
    let label = |i: usize| {
        let n = tree.node(NodeId(i as u32));
        short(n.depth, n.path)
    };
    let look = |i: usize| {
        let code = i as u32;
        let q = cx.query;
        let (fill, ring, marker) = match q.mark(code) {
            Mark::Hit | Mark::Visited => Look::looked(&th).parts(),
            Mark::Miss => Look::missed(&th).parts(),
            _ if pending.is_pending(code) => Look::waiting(&th).parts(),
            _ if opened.is_opened(code) => Look::looked(&th).parts(),
            _ if cx.phase != Phase::Query && leaves_made.contains_key(&code) => {
                (th.tint(th.ink, 0.2), Stroke::new(th.ink, 1.4), None)
            }
            _ => (th.background, Stroke::new(th.ink, 1.4), None),
        };
        Look {
            visible: exists[i],
            fill,
            ring,
            marker,
            current: step_item == Some(code),
            hot: hot == Some(code),
        }
    };
    let focus = tree::Focus {
        current: step_item.filter(|&c| c & POINT_ITEM == 0).map(|c| c as usize),
        hot: hot.filter(|&c| c & POINT_ITEM == 0).map(|c| c as usize),
    };
    if let Some(mut area) = area {
        // The node states, in a legend under the tree.
        let plain = Look::plain(&th);
        let (looked, skipped) = (Look::looked(&th), Look::missed(&th));
        let waiting = Look::waiting(&th);
        let entries: Vec<(Look, &str)> = match (query_side, p.query) {
            (false, _) => vec![
                (
                    Look {
                        fill: th.tint(th.ink, 0.2),
                        ..plain
                    },
                    "a leaf",
                ),
                (plain, "split, or not reached yet"),
            ],
            (true, QueryIn::Range(_)) => vec![
                (looked, "looked inside"),
                (skipped, "skipped"),
                (waiting, "on the stack"),
                (plain, "not reached"),
            ],
            (true, QueryIn::Nearest(_)) => vec![
                (looked, "opened"),
                (waiting, "in the queue"),
                (skipped, "skipped"),
                (plain, "not reached"),
            ],
            (true, QueryIn::Locate(_)) => vec![
                (looked, "on the way down"),
                (skipped, "does not hold q"),
                (plain, "not reached"),
            ],
        };
        area = tree::legend(c, area, &entries);
        tree::draw(c, area, cx.shape, cx.built, focus, &look, &label);
    }

    // Stack or queue, output, code.
    if matches!(p.query, QueryIn::Nearest(_)) {
        let mut q = cx.query.queue.clone();
        q.sort_by(|a, b| a.1.total_cmp(&b.1));
        let entries: Vec<Entry> = q
            .iter()
            .map(|&(code, d)| Entry {
                name: item_name(tree, names, code),
                key: Some(d),
                code: Some(code),
            })
            .collect();
        layout::stack(c, lay.stack, "Queue (nearest first)", "next", &entries);
    } else {
        let title = if matches!(p.query, QueryIn::Locate(_)) {
            "Stack (not used)"
        } else {
            "Stack (top first)"
        };
        layout::stack_of(c, lay.stack, title, "top", &cx.query.stack, |code| {
            tree.node(NodeId(code)).name()
        });
    }
    if query_side {
        let facts = cx.query_facts;
        let (title, n, item): (&str, usize, &dyn Fn(usize) -> String) = match p.query {
            QueryIn::Range(_) => ("Points found", found.len(), &|k| names[found[k] as usize].clone()),
            QueryIn::Nearest(_) => ("Nearest point", usize::from(nearest.is_some()), &|_| {
                nearest.map(|i| names[i as usize].clone()).unwrap_or_default()
            }),
            QueryIn::Locate(_) => ("Cells on the way down", facts.descended().len(), &|k| {
                tree.node(facts.descended()[k]).name()
            }),
        };
        layout::output_lazy(c, lay.output, title, n, item, &|_| None, true);
    } else {
        let out = &cx.build.output;
        layout::output_lazy(
            c,
            lay.output,
            "Leaves made",
            out.len(),
            &|k| tree.node(NodeId(out[k])).name(),
            &|_| None,
            matches!(cx.step, Some(QuadStep::Leaf { .. })),
        );
    }
    let (code_lines, title, line) = if !query_side {
        let line = cx.step.map(|s| match s {
            QuadStep::Split { .. } => 3,
            _ => 1,
        });
        (BUILD, "Pseudo-code: building the quadtree", line)
    } else {
        match p.query {
            QueryIn::Range(_) => (
                RANGE,
                "Pseudo-code: range query",
                cx.step.map(|s| match s {
                    QuadStep::Push { node } if node.0 == 0 => 1,
                    QuadStep::Push { .. } => 7,
                    QuadStep::Pop { .. } => 3,
                    QuadStep::TestCell { .. } => 4,
                    _ => 6,
                }),
            ),
            QueryIn::Nearest(_) => (
                NEAREST,
                "Pseudo-code: nearest neighbour, best first",
                cx.step.map(|s| match s {
                    QuadStep::Enqueue {
                        item: crate::quadtree::QuadItem::Point(_),
                        ..
                    } => 5,
                    QuadStep::Enqueue { item, .. } if code(*item) == 0 => 1,
                    QuadStep::Enqueue { .. } => 6,
                    QuadStep::Dequeue {
                        item: crate::quadtree::QuadItem::Point(_),
                        ..
                    } => 4,
                    _ => 3,
                }),
            ),
            QueryIn::Locate(_) => (
                LOCATE,
                "Pseudo-code: locate a point",
                cx.step.map(|s| match s {
                    QuadStep::Descend { .. } => 3,
                    _ => {
                        if cx.is_last() {
                            4
                        } else {
                            1
                        }
                    }
                }),
            ),
        }
    };
    layout::code(c, lay.code, title, code_lines, line);
}

/// Above this many points, a scene draws one small square per occupied
/// patch of the screen, coloured by the most telling point in it (found,
/// then tested and missed, then untested): thousands of overlapping discs
/// are a blob, and cost a repaint its frame.
const DENSE: usize = 1500;

fn draw_dense(c: &mut Canvas, tree: &PointQuadtree, view: &View, cx: &StepCtx<PointsRun>, current: Option<u32>) {
    const PATCH: f32 = 3.0;
    let th = c.theme.clone();
    let area = view.screen;
    // 1 untested, 2 missed, 3 found.
    let mut patch = Patches::new(area, PATCH);
    let nearest = cx.query_facts.nearest();
    for (i, &p) in tree.points.iter().enumerate() {
        let code = i as u32 | POINT_ITEM;
        let rank = if cx.query_facts.is_found(i as u32) || nearest == Some(i as u32) {
            3
        } else if cx.query.mark(code) == Mark::Miss {
            2
        } else {
            1
        };
        patch.mark(view.to_screen(p), rank);
    }
    patch.draw(c, |rank| match rank {
        3 => th.done,
        2 => th.miss,
        _ => th.muted,
    });
    if let Some(i) = current
        .filter(|&c| c & POINT_ITEM != 0)
        .map(|c| (c & !POINT_ITEM) as usize)
    {
        if let Some(&p) = tree.points.get(i) {
            let q = view.to_screen(p);
            c.circle(q, 8.0, None, Some(Stroke::new(th.current, 2.5)));
            c.list.targets.push((
                Rect::from_min_max(q - Pt::splat(6.0), q + Pt::splat(6.0)),
                i as u32 | POINT_ITEM,
            ));
        }
    }
}

/// The states a point quadtree frame can draw, each a legend row.
#[derive(Clone, Copy)]
enum State {
    Cell,
    Step,
    InStep,
    Point,
    Query,
    Looked,
    Skipped,
    Waiting,
    Radius,
    Found,
    Outside,
}

/// What a point quadtree frame draws, for its query and phase.
fn legend_rows(th: &Theme, query: QueryIn, phase: Phase) -> Vec<(Swatch, &'static str, State)> {
    use State::*;
    let looked = Swatch::Cell(Some(th.tint(th.front, 0.28)), Stroke::new(th.muted, 1.0));
    let skipped = Swatch::Cell(
        Some(th.tint(th.miss, 0.12)),
        Stroke::new(th.miss, 1.2).dashed(Dash::Dashed),
    );
    let waiting = Swatch::Cell(None, Stroke::new(th.active, 2.0).dashed(Dash::Dashed));
    let step = Swatch::Cell(None, Stroke::new(th.current, 3.0));
    let point = Swatch::Disc(3.6, Some(th.background), Stroke::new(th.ink, 1.6));
    let found = Swatch::Mark(Marker::Dot, th.done);
    let cross = Swatch::Mark(Marker::Cross, th.miss);
    let q_mark = match query {
        QueryIn::Range(_) => (
            Swatch::Cell(None, Stroke::new(th.ray, 3.0)),
            "the query rectangle",
            Query,
        ),
        _ => (Swatch::Mark(Marker::Diamond, th.ray), "the query point q", Query),
    };
    if phase != Phase::Query {
        return vec![
            (Swatch::Cell(None, Stroke::new(th.muted, 1.0)), "a cell", Cell),
            (step, "the step's cell", Step),
            (
                Swatch::Disc(6.0, None, Stroke::new(th.current, 2.0)),
                "a point in it",
                InStep,
            ),
            (point, "a point", Point),
            q_mark,
        ];
    }
    match query {
        QueryIn::Range(_) => vec![
            (looked, "overlaps: look inside", Looked),
            (skipped, "no overlap: skip", Skipped),
            (waiting, "on the stack", Waiting),
            (step, "the step's cell", Step),
            (found, "found", Found),
            (cross, "outside", Outside),
            (point, "not tested", Point),
            q_mark,
        ],
        QueryIn::Nearest(_) => vec![
            (looked, "opened", Looked),
            (waiting, "in the queue", Waiting),
            (skipped, "skipped", Skipped),
            (step, "the step's cell", Step),
            (
                Swatch::Line(Stroke::new(th.ray, 1.4).dashed(Dash::Dashed), None),
                "search radius",
                Radius,
            ),
            (found, "the nearest", Found),
            (cross, "skipped point", Outside),
            (point, "a point", Point),
            q_mark,
        ],
        QueryIn::Locate(_) => vec![
            (looked, "on the way down", Looked),
            (skipped, "does not hold q", Skipped),
            (step, "the step's cell", Step),
            (point, "a point", Point),
            q_mark,
        ],
    }
}
