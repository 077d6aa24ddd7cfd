//! The scene panel of an AABB frame: the shapes, every node's box by depth,
//! the ray, and the current node's own frame.

use super::super::canvas::{clamp_to, Canvas, Marker, View};
use super::super::display::{Anchor, Dash, Font, Pt, Rect, Stroke};
use super::super::layout::{self, fmt_num, Layout};
use super::super::source::{Phase, StepCtx};
use super::super::text;
use super::panels::{draw_lists, draw_tree};
use crate::aabb::{AabbStep, AabbTree, BoxMethod, NodeId};
use crate::geom::{Aabb, DAffine2, DVec2, Ray};
use crate::lesson::Search;
use crate::run::AabbRun;
use crate::trace::Mark;
use std::sync::Arc;

pub fn draw(c: &mut Canvas, lay: &Layout, run: &AabbRun, cx: &StepCtx<AabbRun>, hot: Option<u32>) {
    let th = c.theme.clone();
    let (tree, ray) = (&run.tree, &run.ray);
    let brute = run.scene.search == Search::BruteForce;
    let inner = layout::panel(c, lay.scene, "Scene (world frame)");
    // Counters against brute force: on one line, or wrapped in a narrow view.
    let (boxes, shapes) = cx.query_facts.counts();
    let counter = if brute {
        format!("the ray tracer loop: {shapes} of {} objects tested", tree.shapes.len())
    } else {
        format!(
            "box tests {boxes} · shape tests {shapes} · brute force: {} · {}",
            text::count(tree.shapes.len(), "shape test"),
            match tree.method() {
                BoxMethod::Refit => "method (1)",
                BoxMethod::TransformBox => "method (2)",
            }
        )
    };
    let counter_lines = if text::width(Font::Sans, 13.0, &counter) <= inner.width() {
        vec![counter]
    } else {
        text::wrap(Font::Sans, 13.0, &counter, inner.width())
    };
    let counter_h = 18.0 * counter_lines.len().max(1) as f32;
    let counter_r = Rect::from_min_max(inner.min, Pt::new(inner.max.x, inner.min.y + counter_h));
    // A side column: the legend, and the current node's own frame.
    let side_w = if brute { 0.0 } else { 176.0 };
    let view_r = Rect::from_min_max(
        Pt::new(inner.min.x, inner.min.y + counter_h + 4.0),
        Pt::new(inner.max.x - side_w - if brute { 0.0 } else { 10.0 }, inner.max.y),
    );
    let side_r = Rect::from_min_max(Pt::new(view_r.max.x + 10.0, view_r.min.y), inner.max);

    // World geometry, worked out once per tree.
    let geo = cx.memo.get_or_init(|| Arc::new(Geometry::new(tree)));
    let (shapes_world, mut world) = (&geo.shapes, geo.world);
    world = world.grown(ray.origin);
    let view = c.scene_view(world, view_r, 0.05);
    c.list.scene = Some(view.map());
    let sp = |p: DVec2| view.to_screen(p);

    let fitted_at = cx.build.output_places();
    let fitted = |id: NodeId| cx.built || fitted_at.contains_key(&id.0);
    // Every AABB step's replay item is its node.
    let step_node = cx.step.and_then(crate::trace::TraceStep::item).map(NodeId);

    // The current node's xfBB, shaded: between it and BB lies the slop.
    if let Some(id) = step_node.filter(|&id| fitted(id) && !brute) {
        let b = tree.boxes(id);
        if !b.xf_bb.is_empty() {
            let q: Vec<Pt> = quad(&tree.parent_to_world(id), &b.xf_bb)
                .iter()
                .map(|&p| sp(p))
                .collect();
            c.polygon(q, th.tint(th.current, 0.16), None);
            let inner_q: Vec<Pt> = quad(&tree.to_world(id), &b.bb).iter().map(|&p| sp(p)).collect();
            c.polyline(inner_q, true, Stroke::new(th.current, 1.6).dashed(Dash::Dashed));
        }
    }
    // Shapes.
    let closest = cx.query.output.last().map(|&n| NodeId(n));
    for (node, poly) in shapes_world {
        let pts: Vec<Pt> = poly.iter().map(|&p| sp(p)).collect();
        let is_cur = step_node == Some(*node) || hot == Some(node.0);
        // A shape tested and missed is hollow and dashed, one hit is green;
        // one not tested yet keeps its grey.
        let tested = cx.query.mark(node.0);
        let fill = if closest == Some(*node) {
            th.tint(th.hit, 0.6)
        } else if tested == Mark::Hit {
            th.tint(th.hit, 0.25)
        } else if tested == Mark::Miss && cx.phase == Phase::Query {
            th.tint(th.ink, 0.05)
        } else {
            th.tint(th.ink, 0.18)
        };
        let st = if is_cur {
            Stroke::new(th.current, 2.6)
        } else if tested == Mark::Hit {
            Stroke::new(th.hit, 2.0)
        } else if tested == Mark::Miss && cx.phase == Phase::Query {
            Stroke::new(th.miss, 1.4).dashed(Dash::Dashed)
        } else {
            Stroke::new(th.ink, 1.4)
        };
        let bb = pts.iter().fold((pts[0], pts[0]), |(a, b), &p| (a.min(p), b.max(p)));
        let size = (bb.1 - bb.0).max_element();
        if size >= MIN_TARGET || is_cur {
            c.list.targets.push((Rect::from_min_max(bb.0, bb.1), node.0));
        }
        // A shape a few pixels across is its fill: an outline would cover it.
        let st = (size >= MIN_OUTLINE || is_cur).then_some(st);
        c.polygon(pts, fill, st);
    }
    // Boxes by depth: thinner and lighter deeper down; tested ones by outcome.
    if !brute {
        for (i, n) in tree.nodes.iter().enumerate() {
            let id = NodeId(i as u32);
            if !fitted(id) {
                continue;
            }
            let Some(world_q) = &geo.boxes[i] else {
                continue;
            };
            let q: Vec<Pt> = world_q.iter().map(|&p| sp(p)).collect();
            let mark = cx.query.mark(id.0);
            // Untested boxes too small to tell apart are left out; tested
            // ones are the story, and stay.
            let (lo, hi) = q.iter().fold((q[0], q[0]), |(a, b), &p| (a.min(p), b.max(p)));
            if (hi - lo).max_element() < MIN_BOX && mark == Mark::Untested && step_node != Some(id) {
                continue;
            }
            // Untested boxes are the legend's dotted ink, thinner with
            // depth: never the hit or miss colours, nor a pale hue.
            let w = (2.2 - 0.35 * n.depth as f32).max(0.9);
            let st = match mark {
                Mark::Hit => Stroke::new(th.hit, w + 0.8),
                Mark::Miss => Stroke::new(th.miss, w + 0.8).dashed(Dash::Dashed),
                // Long dashes of the muted grey: the ray crosses the box,
                // beyond the closest hit.
                Mark::Skipped => Stroke::new(th.muted, w + 0.8).dashed(Dash::Long),
                _ => Stroke::new(th.ink, w).dashed(Dash::Dotted),
            };
            c.polyline(q, true, st);
        }
    }
    // The ray: where it is inside the tested box, and the closest hit.
    let far_t = if ray.max_t.is_finite() {
        ray.max_t
    } else {
        let d = view.world.size().length() * 2.0 / ray.dir.length().max(1e-12);
        d + (view.world.center() - ray.origin).length() / ray.dir.length().max(1e-12)
    };
    let r0 = sp(ray.origin);
    let r1 = sp(ray.at(far_t));
    c.arrow(r0, clamp_to(r0, r1, &view_r), Stroke::new(th.ray, 2.0), 9.0);
    c.circle(r0, 4.0, Some(th.ray), None);
    c.reserve(Rect::from_min_max(r0 - Pt::splat(5.0), r0 + Pt::splat(5.0)));
    if let Some(AabbStep::TestBox { hit: true, t0, t1, .. }) = cx.step.copied() {
        let a = sp(ray.at(t0.max(0.0)));
        let b = sp(ray.at(t1.min(far_t)));
        c.line(a, clamp_to(a, b, &view_r), Stroke::new(th.hit, 5.0));
    }
    // Every hit so far, with its t; the closest is the diamond below.
    let closest_t = cx.query_facts.closest().last().map(|c| c.1);
    for &(_, t) in cx.query_facts.hits() {
        if Some(t) == closest_t {
            continue;
        }
        let p = sp(ray.at(t));
        c.marker(Marker::Dot, p, 4.0, th.hit);
        c.reserve(Rect::from_min_max(p - Pt::splat(5.0), p + Pt::splat(5.0)));
        c.label(
            &Canvas::spots_around(p, 9.0),
            &format!("t = {}", fmt_num(t)),
            12.0,
            th.text,
            &view_r,
        );
    }
    if let Some(t) = closest_t {
        let p = sp(ray.at(t));
        c.marker(Marker::Diamond, p, 5.5, th.done);
        c.reserve(Rect::from_min_max(p - Pt::splat(7.0), p + Pt::splat(7.0)));
        c.label(
            &Canvas::spots_around(p, 10.0),
            &format!("closest, t = {}", fmt_num(t)),
            12.0,
            th.text,
            &view_r,
        );
    }
    c.label(&Canvas::spots_around(r0, 8.0), "ray", 13.0, th.ray, &view_r);
    // Shape labels.
    // A view holds a few hundred labels at most: the current shape's and the
    // first others are tried. (Keys are distinct, so picking the first
    // LABELS and sorting them is the same as sorting all.)
    // The current shape first, then those the query tested, then a spread
    // of the rest (node ids follow the build's split, so a stride spreads).
    let mut order: Vec<&(NodeId, Vec<DVec2>)> = shapes_world.iter().collect();
    let stride = (order.len() / LABELS).max(1) as u32;
    let key = |e: &&(NodeId, Vec<DVec2>)| {
        let untested = cx.query.mark(e.0 .0) == Mark::Untested;
        (step_node != Some(e.0), untested, e.0 .0 % stride, e.0 .0)
    };
    if order.len() > LABELS {
        order.select_nth_unstable_by_key(LABELS, key);
        order.truncate(LABELS);
    }
    order.sort_unstable_by_key(key);
    for (node, poly) in order {
        // In a crowded view a label would hide its shape and the ray: only
        // shapes big enough to carry one, and those the step and query name.
        let named = step_node == Some(*node) || cx.query.mark(node.0) != Mark::Untested;
        let (lo, hi) = poly.iter().fold((poly[0], poly[0]), |(a, b), &p| (a.min(p), b.max(p)));
        if !named && ((hi - lo) * view.scale).max_element() < MIN_LABELLED as f64 {
            continue;
        }
        let cen = poly.iter().fold(DVec2::ZERO, |a, &p| a + p) / poly.len() as f64;
        let p = sp(cen);
        let mut spots = vec![(p, Anchor::Center)];
        spots.extend(Canvas::spots_around(p, 10.0));
        let col = if step_node == Some(*node) { th.current } else { th.text };
        c.label(&spots, tree.name(*node), 13.0, col, &view_r);
    }

    // Counters against brute force, drawn above the view.
    for (i, l) in counter_lines.iter().enumerate() {
        c.text(
            counter_r.min + Pt::new(0.0, i as f32 * 18.0),
            l,
            13.0,
            Anchor::TopLeft,
            Font::Sans,
            th.text,
        );
    }

    // The ray in the current node's own frame.
    if !brute {
        // (Not in a column too short to hold it: a projector's.)
        // The ray in the node's frame, once the step has put it there: the
        // transform, the BB test and the shape test that follow it.
        let in_frame = matches!(
            cx.step,
            Some(AabbStep::Transform { .. })
                | Some(AabbStep::TestBox {
                    frame: crate::aabb::BoxFrame::Bb,
                    ..
                })
                | Some(AabbStep::TestShape { .. })
                | Some(AabbStep::Closest { .. })
        );
        let inset = step_node
            .filter(|&id| in_frame && !tree.is_identity(id) && cx.phase == Phase::Query)
            .filter(|_| side_r.height() >= inset_height(&side_r) + 20.0);
        // The legend keeps above the inset.
        let legend_r = match inset {
            Some(_) => Rect::from_min_max(
                side_r.min,
                Pt::new(side_r.max.x, side_r.max.y - inset_height(&side_r) - 6.0),
            ),
            None => side_r,
        };
        legend(c, &legend_r);
        if let Some(id) = inset {
            draw_local(c, &side_r, tree, ray, id);
        }
    }

    draw_tree(c, lay, tree, cx, &fitted, step_node, hot, brute);
    draw_lists(c, lay, run, cx, brute);
}

/// Shapes under this many pixels across are not hover targets, and under
/// `MIN_OUTLINE` have no outline; untested boxes under `MIN_BOX` are left out.
const MIN_TARGET: f32 = 3.0;
const MIN_OUTLINE: f32 = 4.0;
const MIN_BOX: f32 = 16.0;
/// Shapes under this many pixels across are labelled only when the step or
/// the query concerns them.
const MIN_LABELLED: f32 = 24.0;
/// The most shape labels tried in one frame.
const LABELS: usize = 400;

/// What an AABB frame draws in the world frame, worked out once per tree:
/// each shape's polygon, each node's box (its xfBB in its parent's frame),
/// and the box around them all.
pub struct Geometry {
    shapes: Vec<(NodeId, Vec<DVec2>)>,
    boxes: Vec<Option<[DVec2; 4]>>,
    world: Aabb,
}

impl Geometry {
    fn new(tree: &AabbTree) -> Geometry {
        let shapes: Vec<(NodeId, Vec<DVec2>)> = tree
            .shapes
            .iter()
            .enumerate()
            .map(|(i, s)| {
                let m = tree.to_world(s.node);
                let poly = tree.polygon(crate::aabb::ShapeId(i as u32));
                (s.node, poly.iter().map(|&p| m.transform_point2(p)).collect())
            })
            .collect();
        let boxes: Vec<Option<[DVec2; 4]>> = (0..tree.nodes.len())
            .map(|i| {
                let id = NodeId(i as u32);
                let b = tree.boxes(id).xf_bb;
                (!b.is_empty()).then(|| quad(&tree.parent_to_world(id), &b))
            })
            .collect();
        let mut world = Aabb::from_points(shapes.iter().flat_map(|(_, p)| p.iter().copied()));
        for q in boxes.iter().flatten() {
            world = world.union(&Aabb::from_points(q.iter().copied()));
        }
        Geometry { shapes, boxes, world }
    }
}

/// What the box styles mean.
fn legend(c: &mut Canvas, r: &Rect) {
    let th = c.theme.clone();
    let rows: [(Stroke, Option<Marker>, &str); 6] = [
        (Stroke::new(th.hit, 2.4), Some(Marker::Dot), "the ray hits the box"),
        (
            Stroke::new(th.miss, 2.4).dashed(Dash::Dashed),
            Some(Marker::Cross),
            "misses: skip inside",
        ),
        (
            Stroke::new(th.muted, 2.4).dashed(Dash::Long),
            Some(Marker::Ring),
            "past the closest hit",
        ),
        (Stroke::new(th.ink, 1.4).dashed(Dash::Dotted), None, "not tested yet"),
        (
            Stroke::new(th.current, 1.6).dashed(Dash::Dashed),
            None,
            "BB, in its own frame",
        ),
        (Stroke::new(th.done, 1.0), Some(Marker::Diamond), "closest hit so far"),
    ];
    // A panel too short for every row (a projector's) keeps those that fit.
    let fits = |y: f32| y + 8.0 <= r.max.y;
    for (i, (st, m, s)) in rows.iter().enumerate() {
        let y = r.min.y + 8.0 + i as f32 * 22.0;
        if !fits(y) {
            return;
        }
        let a = Pt::new(r.min.x, y);
        c.line(a, a + Pt::new(26.0, 0.0), *st);
        if let Some(m) = m {
            c.marker(*m, a + Pt::new(13.0, 0.0), 3.5, st.color);
        }
        c.text(a + Pt::new(34.0, 0.0), s, 12.0, Anchor::CenterLeft, Font::Sans, th.text);
    }
    let y = r.min.y + 8.0 + rows.len() as f32 * 22.0;
    if !fits(y) {
        return;
    }
    let sw = Rect::new(r.min.x, y - 7.0, 26.0, 14.0);
    c.rect(sw, Some(th.tint(th.current, 0.16)), None);
    c.text(
        Pt::new(r.min.x + 34.0, y),
        "xfBB of the step's node",
        12.0,
        Anchor::CenterLeft,
        Font::Sans,
        th.text,
    );
}

/// The height of the inset in the side column `side`.
fn inset_height(side: &Rect) -> f32 {
    (side.width() * 0.9).min(side.height() - 172.0).max(60.0)
}

/// An inset: the node's frame, its BB, what it holds, and ixfRay.
fn draw_local(c: &mut Canvas, side: &Rect, tree: &AabbTree, ray: &Ray, id: NodeId) {
    let th = c.theme.clone();
    let w = side.width();
    let h = inset_height(side);
    let r = Rect::new(side.min.x, side.max.y - h, w, h);
    c.rect(r, Some(th.panel), Some(Stroke::new(th.current, 1.4)));
    let title = format!("ixfRay in {}'s frame", tree.name(id));
    let title = super::super::text::ellipsize(Font::Sans, 11.0, &title, w - 8.0);
    c.text(
        r.min + Pt::new(5.0, 3.0),
        &title,
        11.0,
        Anchor::TopLeft,
        Font::Sans,
        th.current,
    );
    let area = Rect::from_min_max(r.min + Pt::new(4.0, 18.0), r.max - Pt::splat(4.0));
    let bb = tree.boxes(id).bb;
    if bb.is_empty() {
        return;
    }
    let v = View::fit(bb, area, 0.15);
    c.rect(
        v.rect(&bb),
        None,
        Some(Stroke::new(th.current, 1.6).dashed(Dash::Dashed)),
    );
    let node = tree.node(id);
    match node.shape {
        Some(s) => {
            let pts: Vec<Pt> = tree.polygon(s).iter().map(|&p| v.to_screen(p)).collect();
            c.polygon(pts, th.tint(th.ink, 0.18), Some(Stroke::new(th.ink, 1.2)));
        }
        None => {
            for &k in tree.children(id) {
                let b = tree.boxes(k).xf_bb;
                if !b.is_empty() {
                    c.rect(v.rect(&b), None, Some(Stroke::new(th.ink, 1.0).dashed(Dash::Dotted)));
                }
            }
        }
    }
    let local = ray.transformed(&tree.to_world(id).inverse());
    let far = (v.world.size().length() + (v.world.center() - local.origin).length()) / local.dir.length().max(1e-12);
    let a = v.to_screen(local.origin);
    let b = v.to_screen(local.at(far.min(local.max_t)));
    let (a2, b2) = clip_seg(a, b, &area);
    if let Some((a2, b2)) = a2.zip(b2) {
        c.arrow(a2, b2, Stroke::new(th.ray, 1.8), 7.0);
    }
}

/// Liang–Barsky clipping of a screen segment to a rectangle.
fn clip_seg(a: Pt, b: Pt, r: &Rect) -> (Option<Pt>, Option<Pt>) {
    let d = b - a;
    let (mut t0, mut t1) = (0.0f32, 1.0f32);
    for (p, q) in [
        (-d.x, a.x - r.min.x),
        (d.x, r.max.x - a.x),
        (-d.y, a.y - r.min.y),
        (d.y, r.max.y - a.y),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return (None, None);
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
    }
    if t0 > t1 {
        (None, None)
    } else {
        (Some(a + d * t0), Some(a + d * t1))
    }
}

#[allow(clippy::too_many_arguments)]
fn quad(m: &DAffine2, b: &Aabb) -> [DVec2; 4] {
    b.corners().map(|p| m.transform_point2(p))
}
