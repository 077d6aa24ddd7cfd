//! Frames of an AABB lesson: the shapes, every node's box by depth (xfBB
//! against BB, and the slop of method 2), the ray and the ray in the current
//! node's own frame, the tested boxes marked hit or miss, the closest hit so
//! far, and this tree's tests counted against brute force.

use super::canvas::{Canvas, Marker, View};
use super::display::{Anchor, Dash, Font, Pt, Rect, Stroke};
use super::frame::{Phase, StepCtx};
use super::layout::{self, fmt_num, Entry, Layout};
use super::tree::{self, EdgeKind, Look, TreeNode};
use crate::aabb::{AabbStep, AabbTree, Axis, BoxFrame, BoxMethod, NodeId};
use crate::geom::{Aabb, DAffine2, DVec2, Ray};
use crate::lesson::{Lesson, Scene, Search};
use crate::run::Outcome;
use crate::trace::Mark;

const RAY_HIT_SUBTREE: &[&str] = &[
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

const RAY_TRACER_LOOP: &[&str] = &[
    "Trace(ray)",
    "  t_hit = infinity",
    "  For object in scene",
    "    t_hit = min(object.intersect(ray), t_hit)",
    "  shade at t_hit",
];

const BUILD: &[&str] = &[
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

fn search(l: &Lesson) -> Search {
    match &l.scene {
        Scene::Aabb(a) => a.search,
        _ => Search::Tree,
    }
}

fn parts(o: &Outcome) -> (&AabbTree, &Ray) {
    match o {
        Outcome::Aabb { tree, ray, .. } => (tree, ray),
        _ => unreachable!("an AABB outcome"),
    }
}

fn method_words(m: BoxMethod) -> &'static str {
    match m {
        BoxMethod::Refit => "method (1), re-fit the transformed points",
        BoxMethod::TransformBox => "method (2), transform the box",
    }
}

pub fn caption(l: &Lesson, o: &Outcome, cx: &StepCtx<AabbStep>) -> String {
    let (tree, _) = parts(o);
    let n = |id: NodeId| tree.name(id).to_string();
    let brute = search(l) == Search::BruteForce;
    let Some(step) = cx.step else {
        return l.intro.clone();
    };
    let mut s = match *step {
        AabbStep::Split {
            node,
            axis,
            at,
            left,
            right,
        } => format!(
            "Split {}: QuickSelect the median on {} and split at {} = {}: {} shapes below, {} from it.",
            n(node),
            axis_name(axis),
            axis_name(axis),
            fmt_num(at),
            left,
            right
        ),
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
            if hit {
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
            match t {
                Some(t) => format!("{call}: hit at t = {}.", fmt_num(t)),
                None => format!("{call}: miss."),
            }
        }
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
    };
    if cx.is_last() && cx.phase == Phase::Query {
        let (boxes, shapes) = counts(cx.query_steps);
        let closest = cx.query.output.last().map(|&c| n(NodeId(c)));
        s.push_str(&match closest {
            Some(c) => format!(" Done: {c} is hit first; {boxes} box tests and {shapes} shape tests."),
            None => format!(" Done: the ray hits nothing; {boxes} box tests and {shapes} shape tests."),
        });
        if !brute {
            s.push_str(&format!(
                " The loop over every object would make {}.",
                tree.shapes.len()
            ));
        }
    }
    s
}

fn axis_name(a: Axis) -> &'static str {
    match a {
        Axis::X => "x",
        Axis::Y => "y",
    }
}

fn counts(steps: &[AabbStep]) -> (usize, usize) {
    let b = steps.iter().filter(|s| matches!(s, AabbStep::TestBox { .. })).count();
    let s = steps.iter().filter(|s| matches!(s, AabbStep::TestShape { .. })).count();
    (b, s)
}

/// The box's corners mapped by `m`: a parallelogram in the world.
fn quad(m: &DAffine2, b: &Aabb) -> [DVec2; 4] {
    b.corners().map(|p| m.transform_point2(p))
}

pub fn draw(c: &mut Canvas, lay: &Layout, l: &Lesson, o: &Outcome, cx: &StepCtx<AabbStep>, hot: Option<u32>) {
    let th = c.theme.clone();
    let (tree, ray) = parts(o);
    let brute = search(l) == Search::BruteForce;
    let inner = layout::panel(c, lay.scene, "Scene (world frame)");
    let counter_r = Rect::from_min_max(inner.min, Pt::new(inner.max.x, inner.min.y + 18.0));
    // A side column: the legend, and the current node's own frame.
    let side_w = if brute { 0.0 } else { 176.0 };
    let view_r = Rect::from_min_max(
        Pt::new(inner.min.x, inner.min.y + 22.0),
        Pt::new(inner.max.x - side_w - if brute { 0.0 } else { 10.0 }, inner.max.y),
    );
    let side_r = Rect::from_min_max(Pt::new(view_r.max.x + 10.0, view_r.min.y), inner.max);

    // World geometry.
    let shapes_world: Vec<(NodeId, Vec<DVec2>)> = tree
        .shapes
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let m = tree.to_world(s.node);
            let poly = tree.polygon(crate::aabb::ShapeId(i as u32));
            (s.node, poly.iter().map(|&p| m.transform_point2(p)).collect())
        })
        .collect();
    let mut world = Aabb::from_points(shapes_world.iter().flat_map(|(_, p)| p.iter().copied()));
    for (i, _) in tree.nodes.iter().enumerate() {
        let id = NodeId(i as u32);
        let b = tree.boxes(id).xf_bb;
        if !b.is_empty() {
            world = world.union(&Aabb::from_points(quad(&tree.parent_to_world(id), &b)));
        }
    }
    world = world.grown(ray.origin);
    let view = c.scene_view(world, view_r, 0.05);
    c.list.scene = Some(view.map());
    let sp = |p: DVec2| view.to_screen(p);

    let fitted_at = cx.build.output_places();
    let fitted = |id: NodeId| cx.built() || fitted_at.contains_key(&id.0);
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
    for (node, poly) in &shapes_world {
        let pts: Vec<Pt> = poly.iter().map(|&p| sp(p)).collect();
        let is_cur = step_node == Some(*node) || hot == Some(node.0);
        let fill = if closest == Some(*node) {
            th.tint(th.hit, 0.6)
        } else {
            th.tint(th.ink, 0.18)
        };
        let st = if is_cur {
            Stroke::new(th.current, 2.6)
        } else {
            Stroke::new(th.ink, 1.4)
        };
        let bb = pts.iter().fold((pts[0], pts[0]), |(a, b), &p| (a.min(p), b.max(p)));
        c.list.targets.push((Rect::from_min_max(bb.0, bb.1), node.0));
        c.polygon(pts, fill, Some(st));
    }
    // Boxes by depth: thinner and lighter deeper down; tested ones by outcome.
    if !brute {
        for (i, n) in tree.nodes.iter().enumerate() {
            let id = NodeId(i as u32);
            if !fitted(id) {
                continue;
            }
            let b = tree.boxes(id).xf_bb;
            if b.is_empty() {
                continue;
            }
            let q: Vec<Pt> = quad(&tree.parent_to_world(id), &b).iter().map(|&p| sp(p)).collect();
            let depth_col = th.cycle[n.depth as usize % th.cycle.len()];
            let w = (2.2 - 0.35 * n.depth as f32).max(0.9);
            let st = match cx.query.mark(id.0) {
                Mark::Hit => Stroke::new(th.hit, w + 0.8),
                Mark::Miss => Stroke::new(th.miss, w + 0.8).dashed(Dash::Dashed),
                _ => Stroke::new(depth_col, w).dashed(Dash::Dotted),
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
    let closest_t = cx.query_steps.iter().rev().find_map(|s| match *s {
        AabbStep::Closest { t, .. } => Some(t),
        _ => None,
    });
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
    let mut order: Vec<&(NodeId, Vec<DVec2>)> = shapes_world.iter().collect();
    order.sort_by_key(|(n, _)| (step_node != Some(*n), n.0));
    for (node, poly) in order {
        let cen = poly.iter().fold(DVec2::ZERO, |a, &p| a + p) / poly.len() as f64;
        let p = sp(cen);
        let mut spots = vec![(p, Anchor::Center)];
        spots.extend(Canvas::spots_around(p, 10.0));
        let col = if step_node == Some(*node) { th.current } else { th.text };
        c.label(&spots, tree.name(*node), 13.0, col, &view_r);
    }

    // Counters against brute force.
    let (boxes, shapes) = counts(cx.query_steps);
    let counter = if brute {
        format!("the ray tracer loop: {shapes} of {} objects tested", tree.shapes.len())
    } else {
        format!(
            "box tests {boxes} · shape tests {shapes} · brute force: {} shape tests · {}",
            tree.shapes.len(),
            match tree.method() {
                BoxMethod::Refit => "method (1)",
                BoxMethod::TransformBox => "method (2)",
            }
        )
    };
    let counter = super::text::ellipsize(Font::Sans, 13.0, &counter, counter_r.width());
    c.text(counter_r.min, &counter, 13.0, Anchor::TopLeft, Font::Sans, th.text);

    // The ray in the current node's own frame.
    if !brute {
        legend(c, &side_r);
        if let Some(id) = step_node.filter(|&id| !tree.is_identity(id) && cx.phase == Phase::Query) {
            draw_local(c, &side_r, tree, ray, id);
        }
    }

    draw_tree(c, lay, tree, cx, &fitted, step_node, hot, brute);
    draw_lists(c, lay, l, tree, cx, brute);
}

/// Cuts a screen segment at the rectangle's edge (from a point inside it).
fn clamp_to(a: Pt, b: Pt, r: &Rect) -> Pt {
    let mut t: f32 = 1.0;
    let d = b - a;
    for (dv, lo, hi, av) in [(d.x, r.min.x, r.max.x, a.x), (d.y, r.min.y, r.max.y, a.y)] {
        if dv > 0.0 {
            t = t.min((hi - av) / dv);
        } else if dv < 0.0 {
            t = t.min((lo - av) / dv);
        }
    }
    a + d * t.clamp(0.0, 1.0)
}

/// What the box styles mean.
fn legend(c: &mut Canvas, r: &Rect) {
    let th = c.theme.clone();
    let rows: [(Stroke, Option<Marker>, &str); 5] = [
        (Stroke::new(th.hit, 2.4), Some(Marker::Dot), "the ray hits the box"),
        (
            Stroke::new(th.miss, 2.4).dashed(Dash::Dashed),
            Some(Marker::Cross),
            "misses: skip inside",
        ),
        (Stroke::new(th.ink, 1.4).dashed(Dash::Dotted), None, "not tested yet"),
        (
            Stroke::new(th.current, 1.6).dashed(Dash::Dashed),
            None,
            "BB, in its own frame",
        ),
        (Stroke::new(th.done, 1.0), Some(Marker::Diamond), "closest hit so far"),
    ];
    for (i, (st, m, s)) in rows.iter().enumerate() {
        let y = r.min.y + 8.0 + i as f32 * 22.0;
        let a = Pt::new(r.min.x, y);
        c.line(a, a + Pt::new(26.0, 0.0), *st);
        if let Some(m) = m {
            c.marker(*m, a + Pt::new(13.0, 0.0), 3.5, st.color);
        }
        c.text(a + Pt::new(34.0, 0.0), s, 12.0, Anchor::CenterLeft, Font::Sans, th.text);
    }
    let y = r.min.y + 8.0 + 5.0 * 22.0;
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

/// An inset: the node's frame, its BB, what it holds, and ixfRay.
fn draw_local(c: &mut Canvas, side: &Rect, tree: &AabbTree, ray: &Ray, id: NodeId) {
    let th = c.theme.clone();
    let w = side.width();
    let h = (w * 0.9).min(side.height() - 150.0).max(60.0);
    let r = Rect::new(side.min.x, side.max.y - h, w, h);
    c.rect(r, Some(th.panel), Some(Stroke::new(th.current, 1.4)));
    let title = format!("ixfRay in {}'s frame", tree.name(id));
    let title = super::text::ellipsize(Font::Sans, 11.0, &title, w - 8.0);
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
fn draw_tree(
    c: &mut Canvas,
    lay: &Layout,
    tree: &AabbTree,
    cx: &StepCtx<AabbStep>,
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
    let area = layout::panel(c, lay.tree, title);
    let nodes: Vec<TreeNode> = (0..tree.nodes.len())
        .map(|i| TreeNode {
            label: tree.name(NodeId(i as u32)).to_string(),
            children: tree.children(NodeId(i as u32)).iter().map(|k| k.0 as usize).collect(),
            edge: EdgeKind::Plain,
            code: i as u32,
        })
        .collect();
    let closest = cx.query.output.last().copied();
    let looks: Vec<Look> = (0..tree.nodes.len())
        .map(|i| {
            let code = i as u32;
            let q = cx.query;
            let (fill, ring, marker) = if closest == Some(code) {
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
                    Mark::Miss => (
                        th.background,
                        Stroke::new(th.miss, 2.0).dashed(Dash::Dashed),
                        Some((Marker::Cross, th.miss)),
                    ),
                    _ if q.stack.contains(&code) => (th.tint(th.active, 0.35), Stroke::new(th.active, 2.4), None),
                    _ => (th.background, Stroke::new(th.ink, 1.4), None),
                }
            };
            Look {
                visible: fitted(NodeId(code)) || cx.phase == Phase::Intro,
                fill,
                ring,
                marker,
                current: step_node == Some(NodeId(code)),
                hot: hot == Some(code),
            }
        })
        .collect();
    tree::draw(c, area, &nodes, tree.root.map(|r| r.0 as usize), false, &looks);
}

fn draw_lists(c: &mut Canvas, lay: &Layout, l: &Lesson, tree: &AabbTree, cx: &StepCtx<AabbStep>, brute: bool) {
    let n = |id: u32| tree.name(NodeId(id)).to_string();
    let query_side = cx.phase == Phase::Query || (cx.phase == Phase::Intro && cx.all_build.is_empty());
    if query_side {
        let entries = layout::stack_entries(&cx.query.stack, n);
        let title = if brute { "Stack (not used)" } else { "Stack (top first)" };
        layout::stack(c, lay.stack, title, "top", &entries);
        let out: Vec<String> = cx
            .query_steps
            .iter()
            .filter_map(|s| match *s {
                AabbStep::Closest { node, t } => Some(format!("{}  t={}", n(node.0), fmt_num(t))),
                _ => None,
            })
            .collect();
        layout::output(
            c,
            lay.output,
            "Closest hit so far",
            &out,
            matches!(cx.step, Some(AabbStep::Closest { .. })),
        );
    } else {
        let entries: Vec<Entry> = cx
            .build_steps
            .iter()
            .rev()
            .filter_map(|s| match *s {
                AabbStep::Fit {
                    node,
                    refit_area,
                    transformed_area,
                } => Some(Entry {
                    name: n(node.0),
                    key: Some((transformed_area - refit_area).max(0.0)),
                    code: Some(node.0),
                }),
                _ => None,
            })
            .collect();
        layout::stack(c, lay.stack, "Slop of method (2)", "new", &entries);
        let out: Vec<String> = cx.build.output.iter().map(|&i| n(i)).collect();
        layout::output(
            c,
            lay.output,
            "Nodes fitted",
            &out,
            matches!(cx.step, Some(AabbStep::Fit { .. })),
        );
    }
    let (code, title, line) = if !query_side {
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
            _ => 0,
        });
        (RAY_HIT_SUBTREE, "Pseudo-code: ray test against the bound tree", line)
    };
    let near_first = code == RAY_HIT_SUBTREE && search(l) == Search::TreeNearFirst;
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
