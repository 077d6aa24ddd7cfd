//! Frames of a BSP lesson: the regions each node owns, the splitting lines
//! clipped to them, the fragments, the eye, and the eye's screen strip that
//! the painter's order paints segment after segment.

use super::canvas::{Canvas, Marker};
use super::display::{Anchor, Dash, Font, Pt, Rect, Stroke};
use super::frame::{Phase, StepCtx};
use super::layout::{self, fmt_num, Entry, Layout};
use super::text;
use super::tree::{self, EdgeKind, Look, TreeNode};
use crate::bsp::{Branch, BspStep, BspTree, Class, EyeSide, FragId, NodeId, Order};
use crate::geom::{orient, Aabb, DVec2, Segment};
use crate::lesson::{Lesson, RuleName, Scene};

const BUILD_CODE: &[&str] = &[
    "BuildBSP(segments)",
    "  if segments is empty: return empty",
    "  select a splitter s (rule: {rule})",
    "  for each other segment t",
    "    classify t against s's line",
    "    if t spans the line: cut t in two",
    "  node.front = BuildBSP(segments in front)",
    "  node.back  = BuildBSP(segments behind)",
];

const PAINT_CODE: &[&str] = &[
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

fn order_words(o: Order) -> (&'static str, &'static str) {
    match o {
        Order::BackToFront => ("on the far side from", "on the same side as"),
        Order::FrontToBack => ("on the same side as", "on the far side from"),
    }
}

fn scene(l: &Lesson) -> &crate::lesson::BspScene {
    match &l.scene {
        Scene::Bsp(b) => b,
        _ => unreachable!("a BSP outcome comes from a BSP lesson"),
    }
}

fn node_of(tree: &BspTree, f: FragId) -> Option<NodeId> {
    tree.frag(f).node
}

fn side_word(s: EyeSide) -> &'static str {
    match s {
        EyeSide::Front => "front",
        EyeSide::Back => "back",
    }
}

/// The side the eye was found on at `node`, from the side steps so far.
fn eye_side(steps: &[BspStep], node: FragId) -> Option<EyeSide> {
    steps.iter().rev().find_map(|s| match *s {
        BspStep::Side { node: n, side, .. } if n == node => Some(side),
        _ => None,
    })
}

pub fn caption(l: &Lesson, tree: &BspTree, cx: &StepCtx<BspStep>) -> String {
    let b = scene(l);
    let n = |f: FragId| tree.frag(f).name.clone();
    let Some(step) = cx.step else {
        return l.intro.clone();
    };
    let (far, near) = order_words(b.order);
    let mut s = match *step {
        BspStep::Candidate { frag, splits } => format!(
            "Least splits: {} as the splitter would cut {} other segment{}.",
            n(frag),
            splits,
            if splits == 1 { "" } else { "s" }
        ),
        BspStep::Split {
            node,
            parent,
            branch,
            count,
        } => match (parent, branch) {
            (Some(p), Branch::Front | Branch::Back) if count == 1 => format!(
                "{} is all that lies {} {}'s line: it becomes {}'s {} child, with empty children.",
                n(node),
                if branch == Branch::Front {
                    "in front of"
                } else {
                    "behind"
                },
                n(p),
                n(p),
                if branch == Branch::Front { "front" } else { "back" },
            ),
            (Some(p), Branch::Front | Branch::Back) => format!(
                "{} becomes the splitter of the {} segment{} {} {}'s line.",
                n(node),
                count,
                if count == 1 { "" } else { "s" },
                if branch == Branch::Front {
                    "in front of"
                } else {
                    "behind"
                },
                n(p)
            ),
            _ => format!(
                "{} becomes the root: its line splits the plane, and the other {} segments go to its sides.",
                n(node),
                count.saturating_sub(1)
            ),
        },
        BspStep::Classify { node, frag, class, .. } => match class {
            Class::Front => format!(
                "{} lies in front of {}'s line: it goes to the front child.",
                n(frag),
                n(node)
            ),
            Class::Back => format!("{} lies behind {}'s line: it goes to the back child.", n(frag), n(node)),
            Class::On => format!("{} lies on {}'s line: it stays at node {}.", n(frag), n(node), n(node)),
            Class::Spanning => format!("{} crosses {}'s line, so it must be cut in two.", n(frag), n(node)),
        },
        BspStep::Cut {
            node,
            frag,
            front,
            back,
            at,
        } => format!(
            "Cut {} at ({}, {}) on {}'s line: {} goes in front, {} behind.",
            n(frag),
            fmt_num(at.x),
            fmt_num(at.y),
            n(node),
            n(front),
            n(back)
        ),
        BspStep::Empty { node, branch } => format!(
            "Nothing lies {} {}'s line: its {} child is empty.",
            if branch == Branch::Front {
                "in front of"
            } else {
                "behind"
            },
            n(node),
            if branch == Branch::Front { "front" } else { "back" }
        ),
        BspStep::Side { node, side, .. } => {
            let first = match (side, b.order) {
                (EyeSide::Front, Order::BackToFront) | (EyeSide::Back, Order::FrontToBack) => "back",
                _ => "front",
            };
            format!(
                "The eye is on {}'s {} side, so {}'s {} subtree is drawn first.",
                n(node),
                side_word(side),
                n(node),
                first
            )
        }
        BspStep::Push { node } => {
            let id = node_of(tree, node).expect("a splitter has a node");
            let side = eye_side(cx.query_steps, node).unwrap_or(EyeSide::Front);
            let go_back = (side == EyeSide::Front) == (b.order == Order::BackToFront);
            let child = if go_back {
                tree.node(id).back
            } else {
                tree.node(id).front
            };
            let which = if go_back { "back" } else { "front" };
            match child {
                Some(c) => format!(
                    "Push {}, then go to its {} child {}, {} the eye.",
                    n(node),
                    which,
                    tree.node_name(c),
                    far
                ),
                None => format!("Push {}. Its {} child, {} the eye, is empty.", n(node), which, far),
            }
        }
        BspStep::Pop { node } => {
            let side = eye_side(cx.query_steps, node).unwrap_or(EyeSide::Front);
            let (done, next) = match (side, b.order) {
                (EyeSide::Front, Order::BackToFront) | (EyeSide::Back, Order::FrontToBack) => ("back", "front"),
                _ => ("front", "back"),
            };
            format!(
                "Pop {}. Its {done} subtree, {far} the eye, is done: save {}, then go to its {next} subtree, {near} the eye.",
                n(node),
                n(node),
            )
        }
        BspStep::Emit { frag, .. } => {
            let k = cx.query.output.len();
            match b.order {
                Order::BackToFront => {
                    format!(
                        "Save {} as number {k}: paint it over everything painted before.",
                        n(frag)
                    )
                }
                Order::FrontToBack => format!(
                    "Save {} as number {k}: only what is not already covered on the screen shows.",
                    n(frag)
                ),
            }
        }
    };
    if cx.is_last() {
        s.push_str(match b.order {
            Order::BackToFront => " Done: the screen shows what the eye sees.",
            Order::FrontToBack => " Done: the screen is filled front to back.",
        });
    }
    s
}

/// Clips a convex, counter-clockwise polygon to one side of the line a→b
/// (`sign` = 1: the front, left side; -1: the back).
pub fn clip(poly: &[DVec2], a: DVec2, b: DVec2, sign: f64) -> Vec<DVec2> {
    let mut out = Vec::with_capacity(poly.len() + 1);
    for i in 0..poly.len() {
        let p = poly[i];
        let q = poly[(i + 1) % poly.len()];
        let fp = sign * orient(a, b, p);
        let fq = sign * orient(a, b, q);
        if fp >= 0.0 {
            out.push(p);
        }
        if (fp >= 0.0) != (fq >= 0.0) {
            let t = fp / (fp - fq);
            out.push(p + (q - p) * t);
        }
    }
    out
}

/// The part of the infinite line through `s` inside a convex CCW polygon.
pub fn line_in(poly: &[DVec2], s: &Segment) -> Option<(DVec2, DVec2)> {
    let (mut t0, mut t1) = (f64::NEG_INFINITY, f64::INFINITY);
    for i in 0..poly.len() {
        let p = poly[i];
        let q = poly[(i + 1) % poly.len()];
        let fa = orient(p, q, s.a);
        let fb = orient(p, q, s.b);
        let d = fb - fa;
        if d.abs() < 1e-300 {
            if fa < 0.0 {
                return None;
            }
        } else if d > 0.0 {
            t0 = t0.max(-fa / d);
        } else {
            t1 = t1.min(-fa / d);
        }
    }
    (poly.len() >= 3 && t0 < t1).then(|| (s.a + (s.b - s.a) * t0, s.a + (s.b - s.a) * t1))
}

/// The region each node owns: the world box cut by its ancestors' lines.
pub fn regions(tree: &BspTree, world: &Aabb) -> Vec<Vec<DVec2>> {
    let mut out = vec![Vec::new(); tree.nodes.len()];
    let Some(root) = tree.root else { return out };
    let c = world.corners();
    let mut stack = vec![(root, vec![c[0], c[1], c[2], c[3]])];
    while let Some((id, poly)) = stack.pop() {
        let line = tree.line(id);
        let n = tree.node(id);
        if let Some(f) = n.front {
            stack.push((f, clip(&poly, line.a, line.b, 1.0)));
        }
        if let Some(b) = n.back {
            stack.push((b, clip(&poly, line.a, line.b, -1.0)));
        }
        out[id.0 as usize] = poly;
    }
    out
}

/// Whether the direction `u` from `eye` passes through segment `s`.
fn covers(s: &Segment, eye: DVec2, u: DVec2) -> bool {
    let (a, b) = (s.a - eye, s.b - eye);
    let w = a.perp_dot(b);
    if w == 0.0 {
        return false;
    }
    a.perp_dot(u) * w >= 0.0 && u.perp_dot(b) * w >= 0.0
}

/// The directions, one per column of the screen strip, from left to right.
/// The strip sweeps clockwise around the eye and leaves out the widest
/// direction in which nothing is seen.
pub fn strip_angles(segments: &[Segment], eye: DVec2, columns: usize) -> Vec<f64> {
    const SAMPLES: usize = 720;
    let step = std::f64::consts::TAU / SAMPLES as f64;
    let seen: Vec<bool> = (0..SAMPLES)
        .map(|k| {
            let th = k as f64 * step;
            let u = DVec2::new(th.cos(), th.sin());
            segments.iter().any(|s| covers(s, eye, u))
        })
        .collect();
    // The longest circular run of unseen samples.
    let (mut best_len, mut best_end) = (0usize, 0usize);
    let mut run = 0;
    for k in 0..2 * SAMPLES {
        if seen[k % SAMPLES] {
            run = 0;
        } else {
            run += 1;
            if run > best_len && run <= SAMPLES {
                best_len = run;
                best_end = k % SAMPLES;
            }
        }
    }
    let (start, span) = if best_len == 0 || best_len >= SAMPLES {
        (0.0, std::f64::consts::TAU)
    } else {
        // Keep a little of the empty run on each side as a margin.
        let margin = (best_len / 8).min(6);
        let gap = best_len - 2 * margin;
        // What is seen starts (counter-clockwise) just after the gap.
        let seen_start = (best_end + 1) as f64 * step - margin as f64 * step;
        (seen_start, std::f64::consts::TAU - gap as f64 * step)
    };
    // Left to right is clockwise: start at the far counter-clockwise end.
    (0..columns)
        .map(|i| start + span - (i as f64 + 0.5) / columns as f64 * span)
        .collect()
}

/// What the strip's columns hold once `painted` is painted: the last
/// fragment painted in each, the first, and how many were.
pub struct StripColumns {
    pub last: Vec<Option<FragId>>,
    pub first: Vec<Option<FragId>>,
    pub count: Vec<u32>,
}

/// Paints `painted`, in order, onto the columns at `angles` (as made by
/// [`strip_angles`]). Each fragment tests only the columns near its angular
/// extent; the test itself is exact.
pub fn strip_columns(tree: &BspTree, eye: DVec2, painted: &[FragId], angles: &[f64]) -> StripColumns {
    let n = angles.len();
    let mut out = StripColumns {
        last: vec![None; n],
        first: vec![None; n],
        count: vec![0; n],
    };
    if n == 0 {
        return out;
    }
    use std::f64::consts::TAU;
    // angles[i] = start + span - (i + 0.5) / n * span
    let span = if n > 1 {
        (angles[0] - angles[n - 1]) * n as f64 / (n as f64 - 1.0)
    } else {
        TAU
    };
    let start = angles[n - 1] - 0.5 / n as f64 * span;
    let column = |p: DVec2| {
        let d = p - eye;
        let phi = (d.y.atan2(d.x) - start).rem_euclid(TAU);
        ((span - phi) / span * n as f64 - 0.5, phi)
    };
    for &f in painted {
        let seg = tree.frag(f).seg;
        let ((ca, pa), (cb, pb)) = (column(seg.a), column(seg.b));
        let (lo, hi) = (ca.min(cb).floor() as i64 - 1, ca.max(cb).ceil() as i64 + 1);
        let mut visit = |c: usize| {
            let th = angles[c];
            if covers(&seg, eye, DVec2::new(th.cos(), th.sin())) {
                out.last[c] = Some(f);
                out.first[c].get_or_insert(f);
                out.count[c] += 1;
            }
        };
        if (pa - pb).abs() <= std::f64::consts::PI {
            for c in lo.max(0)..=hi.min(n as i64 - 1) {
                visit(c as usize);
            }
        } else {
            // The short arc crosses the strip's start: the columns outside.
            for c in (0..=lo.min(n as i64 - 1) + 2).chain((hi - 2).max(0)..n as i64) {
                if c >= 0 && (c as usize) < n {
                    visit(c as usize);
                }
            }
        }
    }
    out
}

/// Which painted fragment each column of the strip shows. Back to front,
/// later fragments paint over earlier ones; front to back, a column once
/// covered keeps its first fragment.
pub fn strip_owners(
    tree: &BspTree,
    eye: DVec2,
    painted: &[FragId],
    later_wins: bool,
    angles: &[f64],
) -> Vec<Option<FragId>> {
    let c = strip_columns(tree, eye, painted, angles);
    if later_wins {
        c.last
    } else {
        c.first
    }
}

fn seg_spots(a: Pt, b: Pt, m: Pt) -> Vec<(Pt, Anchor)> {
    let d = (b - a).normalize_or_zero();
    let nrm = Pt::new(-d.y, d.x);
    let off = 5.0 + 0.5 * (nrm.x.abs() * m.x + nrm.y.abs() * m.y);
    let mut v = Vec::new();
    for t in [0.5f32, 0.3, 0.7, 0.15, 0.85] {
        let p = a + (b - a) * t;
        v.push((p + nrm * off, Anchor::Center));
        v.push((p - nrm * off, Anchor::Center));
    }
    v
}

pub fn draw(c: &mut Canvas, lay: &Layout, l: &Lesson, tree: &BspTree, cx: &StepCtx<BspStep>, hot: Option<u32>) {
    let th = c.theme.clone();
    let b = scene(l);
    let eye = b.eye.0;

    // Scene panel: the view on top, the eye's screen strip below.
    let inner = layout::panel(c, lay.scene, "Scene");
    let strip_h = 58.0;
    let view_r = Rect::from_min_max(inner.min, Pt::new(inner.max.x, inner.max.y - strip_h - 8.0));
    let strip_r = Rect::from_min_max(Pt::new(inner.min.x, inner.max.y - strip_h), inner.max);
    let mut world = Aabb::from_points(tree.frags.iter().flat_map(|f| [f.seg.a, f.seg.b]));
    world = world.grown(eye);
    let view = c.scene_view(world, view_r, 0.06);
    c.list.scene = Some(view.map());
    let regions = regions(tree, &view.world);

    // Which nodes exist, and which fragments, in this frame.
    let built = cx.built();
    let made = cx.build.output_places();
    let node_made = |id: NodeId| built || made.contains_key(&tree.splitter(id).0);
    let mut live: Vec<FragId> = if built {
        tree.final_fragments().collect()
    } else {
        (0..tree.frags.len() as u32)
            .map(FragId)
            .filter(|&f| tree.frag(f).parent.is_none())
            .collect()
    };
    let mut cut_at = None;
    if !built {
        for s in cx.build_steps {
            if let BspStep::Cut {
                frag, front, back, at, ..
            } = *s
            {
                if let Some(i) = live.iter().position(|&x| x == frag) {
                    live.splice(i..=i, [front, back]);
                }
                cut_at = Some(at);
            }
        }
        if !matches!(cx.step, Some(BspStep::Cut { .. })) {
            cut_at = None;
        }
    }

    // The node the step is about: tint its region's two sides.
    let step_node = cx.step.and_then(|s| match *s {
        BspStep::Split { node, .. }
        | BspStep::Classify { node, .. }
        | BspStep::Cut { node, .. }
        | BspStep::Empty { node, .. }
        | BspStep::Side { node, .. }
        | BspStep::Push { node }
        | BspStep::Pop { node }
        | BspStep::Emit { node, .. } => node_of(tree, node),
        BspStep::Candidate { .. } => None,
    });
    let sp = |p: DVec2| view.to_screen(p);
    if let Some(id) = step_node {
        let poly = &regions[id.0 as usize];
        let line = tree.line(id);
        let front = clip(poly, line.a, line.b, 1.0);
        let back = clip(poly, line.a, line.b, -1.0);
        c.polygon(front.iter().map(|&p| sp(p)).collect(), th.tint(th.front, 0.22), None);
        c.polygon(back.iter().map(|&p| sp(p)).collect(), th.tint(th.back, 0.22), None);
    }
    // Splitting lines, clipped to the region each node owns.
    for (i, poly) in regions.iter().enumerate() {
        let id = NodeId(i as u32);
        if !node_made(id) {
            continue;
        }
        if let Some((p, q)) = line_in(poly, &tree.line(id)) {
            let current = step_node == Some(id);
            let st = if current {
                Stroke::new(th.current, 1.6).dashed(Dash::Dashed)
            } else {
                Stroke::new(th.muted, 1.0).dashed(Dash::Dotted)
            };
            c.line(sp(p), sp(q), st);
        }
    }

    // Fragments.
    let painted: Vec<FragId> = if cx.phase == Phase::Query {
        cx.query.output.iter().map(|&f| FragId(f)).collect()
    } else {
        Vec::new()
    };
    let painted_at = if cx.phase == Phase::Query {
        cx.query.output_places()
    } else {
        Default::default()
    };
    let cur_frag = cx.step.and_then(|s| match *s {
        BspStep::Classify { frag, .. } | BspStep::Cut { frag, .. } | BspStep::Candidate { frag, .. } => Some(frag),
        BspStep::Emit { frag, .. } => Some(frag),
        _ => None,
    });
    let placed = |f: FragId| tree.frag(f).node.is_some_and(node_made) && tree.frag(f).pieces.is_none();
    let mut labels: Vec<(FragId, String)> = Vec::new();
    for &f in &live {
        let fr = tree.frag(f);
        let (a, bb) = (sp(fr.seg.a), sp(fr.seg.b));
        let num = painted_at.get(&f.0).copied();
        let is_cur = cur_frag == Some(f) || hot == Some(f.0);
        if is_cur {
            c.line(a, bb, Stroke::new(th.current.alpha(110), 9.0));
        }
        let st = if num.is_some() {
            Stroke::new(th.done, 3.6)
        } else if placed(f) && cx.phase != Phase::Query {
            Stroke::new(th.ink, 3.0)
        } else {
            Stroke::new(th.ink, 2.0)
        };
        c.line(a, bb, st);
        c.list.targets.push((
            Rect::from_min_max(a.min(bb) - Pt::splat(4.0), a.max(bb) + Pt::splat(4.0)),
            f.0,
        ));
        let label = match num {
            Some(k) => format!("{} ({})", fr.name, k + 1),
            None => fr.name.clone(),
        };
        labels.push((f, label));
    }
    if let Some(at) = cut_at {
        c.marker(Marker::Dot, sp(at), 4.0, th.current);
    }
    // The front arrow of the step's node.
    if let Some(id) = step_node {
        let line = tree.frag(tree.splitter(id)).seg;
        let mid = sp((line.a + line.b) * 0.5);
        let d = (sp(line.b) - sp(line.a)).normalize_or_zero();
        let nrm = Pt::new(d.y, -d.x); // screen y is down: the left normal
        c.arrow(mid, mid + nrm * 26.0, Stroke::new(th.current, 2.0), 7.0);
        let tip = mid + nrm * 26.0;
        c.reserve(Rect::from_min_max(
            mid.min(tip) - Pt::splat(3.0),
            mid.max(tip) + Pt::splat(3.0),
        ));
    }
    // The eye.
    let e = sp(eye);
    c.circle(e, 8.0, Some(th.background), Some(Stroke::new(th.ray, 2.0)));
    c.circle(e, 3.2, Some(th.ray), None);
    c.reserve(Rect::from_min_max(e - Pt::splat(9.0), e + Pt::splat(9.0)));
    // Labels: the current fragment first, then the painted, then the rest.
    c.label(&Canvas::spots_around(e, 12.0), "eye", 13.0, th.ray, &view_r);
    labels.sort_by_key(|(f, _)| (cur_frag != Some(*f), !painted_at.contains_key(&f.0), f.0));
    // A view holds a few hundred labels at most: trying thousands more only
    // costs time, so the current, the painted and the first others go first.
    for (f, s) in labels.iter().take(400) {
        let fr = tree.frag(*f);
        let m = text::measure(Font::Sans, 13.0, s);
        let spots = seg_spots(sp(fr.seg.a), sp(fr.seg.b), m);
        let col = if cur_frag == Some(*f) { th.current } else { th.text };
        c.label(&spots, s, 13.0, col, &view_r);
    }
    if let Some(id) = step_node {
        let line = tree.frag(tree.splitter(id)).seg;
        let mid = sp((line.a + line.b) * 0.5);
        let d = (sp(line.b) - sp(line.a)).normalize_or_zero();
        let nrm = Pt::new(d.y, -d.x);
        c.label(
            &Canvas::spots_around(mid + nrm * 34.0, 4.0),
            "front",
            12.0,
            th.muted,
            &view_r,
        );
        c.label(
            &Canvas::spots_around(mid - nrm * 30.0, 4.0),
            "back",
            12.0,
            th.muted,
            &view_r,
        );
    }

    draw_strip(c, strip_r, tree, b.order, eye, &live, &painted, cur_frag);
    draw_tree(c, lay, tree, cx, &node_made, step_node, hot);
    draw_lists(c, lay, l, tree, cx);
}

#[allow(clippy::too_many_arguments)]
fn draw_strip(
    c: &mut Canvas,
    r: Rect,
    tree: &BspTree,
    order: Order,
    eye: DVec2,
    live: &[FragId],
    painted: &[FragId],
    cur: Option<FragId>,
) {
    let th = c.theme.clone();
    let title = match order {
        Order::BackToFront => "What the eye sees: the screen, painted back to front (clockwise, left to right)",
        Order::FrontToBack => "What the eye sees: the screen, filled front to back (clockwise, left to right)",
    };
    let t = text::ellipsize(Font::Sans, 12.0, title, r.width());
    c.text(r.min, &t, 12.0, Anchor::TopLeft, Font::Sans, th.muted);
    let bar = Rect::from_min_max(Pt::new(r.min.x, r.min.y + 18.0), Pt::new(r.max.x, r.max.y - 12.0));
    c.rect(bar, Some(th.background), Some(Stroke::new(th.panel_edge, 1.0)));
    let cols = bar.width().max(1.0) as usize;
    let segs: Vec<Segment> = live.iter().map(|&f| tree.frag(f).seg).collect();
    let angles = strip_angles(&segs, eye, cols);
    let later_wins = order == Order::BackToFront;
    let columns = strip_columns(tree, eye, painted, &angles);
    let owners = if later_wins { &columns.last } else { &columns.first };
    // Overdraw: columns that more than one painted fragment covers.
    let mut i = 0;
    while i < cols {
        let o = owners[i];
        let mut j = i + 1;
        while j < cols && owners[j] == o {
            j += 1;
        }
        if let Some(f) = o {
            let x0 = bar.min.x + i as f32;
            let x1 = bar.min.x + j as f32;
            let span = Rect::from_min_max(Pt::new(x0, bar.min.y), Pt::new(x1, bar.max.y));
            let fr = tree.frag(f);
            let fill = th.cycle[fr.source as usize % th.cycle.len()];
            let stroke = if cur == Some(f) {
                Some(Stroke::new(th.current, 2.5))
            } else {
                Some(Stroke::new(th.background, 1.0))
            };
            c.rect(span, Some(th.tint(fill, 0.8)), stroke);
            let m = text::measure(Font::Sans, 12.0, &fr.name);
            if m.x + 4.0 <= span.width() {
                c.text(span.center(), &fr.name, 12.0, Anchor::Center, Font::Sans, th.text);
            }
        }
        i = j;
    }
    // Under the bar: where paint went over paint.
    let mut over = 0;
    for (k, &n) in columns.count.iter().enumerate() {
        if n > 1 {
            over += 1;
            let x = bar.min.x + k as f32 + 0.5;
            c.line(
                Pt::new(x, bar.max.y + 3.0),
                Pt::new(x, bar.max.y + 8.0),
                Stroke::new(th.muted, 1.0),
            );
        }
    }
    if !painted.is_empty() {
        let word = if later_wins { "painted over" } else { "already covered" };
        let s = format!("{word}: {}%", (over * 100 + cols / 2) / cols.max(1));
        c.text(
            Pt::new(r.max.x, r.min.y),
            &s,
            12.0,
            Anchor::TopRight,
            Font::Sans,
            th.muted,
        );
    }
}

fn draw_tree(
    c: &mut Canvas,
    lay: &Layout,
    tree: &BspTree,
    cx: &StepCtx<BspStep>,
    node_made: &dyn Fn(NodeId) -> bool,
    step_node: Option<NodeId>,
    hot: Option<u32>,
) {
    let th = c.theme.clone();
    let area = layout::panel(c, lay.tree, "BSP tree   (front edges solid, back edges dashed)");
    let nodes: Vec<TreeNode> = tree
        .nodes
        .iter()
        .enumerate()
        .map(|(i, n)| {
            let id = NodeId(i as u32);
            let mut children = Vec::new();
            children.extend(n.front.map(|f| f.0 as usize));
            children.extend(n.back.map(|b| b.0 as usize));
            let edge = match n.parent {
                Some(p) if tree.node(p).front == Some(id) => EdgeKind::Front,
                Some(_) => EdgeKind::Back,
                None => EdgeKind::Plain,
            };
            let names: Vec<&str> = tree
                .node_frags(id)
                .iter()
                .map(|&f| tree.frag(f).name.as_str())
                .collect();
            TreeNode {
                label: names.join(","),
                children,
                edge,
                code: tree.splitter(id).0,
            }
        })
        .collect();
    let pending = cx.query.pending();
    let saved_at = cx.query.output_places();
    let looks: Vec<Look> = (0..tree.nodes.len())
        .map(|i| {
            let id = NodeId(i as u32);
            let code = tree.splitter(id).0;
            let q = cx.query;
            let on_stack = pending.contains(&code);
            let saved = saved_at.contains_key(&code);
            let (fill, ring, marker) = if saved {
                (
                    th.tint(th.hit, 0.55),
                    Stroke::new(th.done, 1.8),
                    Some((Marker::Dot, th.done)),
                )
            } else if on_stack {
                (th.tint(th.active, 0.35), Stroke::new(th.active, 2.4), None)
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
        })
        .collect();
    tree::draw(c, area, &nodes, tree.root.map(|r| r.0 as usize), true, &looks);
}

fn draw_lists(c: &mut Canvas, lay: &Layout, l: &Lesson, tree: &BspTree, cx: &StepCtx<BspStep>) {
    let b = scene(l);
    let n = |f: u32| tree.frag(FragId(f)).name.clone();
    let rule = match b.splitter.rule {
        RuleName::First => "first".to_string(),
        RuleName::Random => format!("random, seed {}", b.splitter.seed),
        RuleName::LeastSplits => "least splits".to_string(),
    };
    if cx.phase == Phase::Query || (cx.phase == Phase::Intro && cx.all_build.is_empty()) {
        let entries = layout::stack_entries(&cx.query.stack, n);
        layout::stack(c, lay.stack, "Stack (top first)", "top", &entries);
        let out: Vec<String> = cx.query.output.iter().map(|&f| n(f)).collect();
        let title = match b.order {
            Order::BackToFront => "Painted, back to front",
            Order::FrontToBack => "Visited, front to back",
        };
        layout::output_coded(
            c,
            lay.output,
            title,
            &out,
            &cx.query.output,
            matches!(cx.step, Some(BspStep::Emit { .. })),
        );
    } else {
        // During the build: how the segments fall at the node being split.
        let node = cx.build_steps.iter().rev().find_map(|s| match *s {
            BspStep::Split { node, .. } => Some(node),
            _ => None,
        });
        let mut entries = Vec::new();
        if let Some(nd) = node {
            let start = cx
                .build_steps
                .iter()
                .rposition(|s| matches!(s, BspStep::Split { node, .. } if *node == nd))
                .unwrap_or(0);
            for s in &cx.build_steps[start..] {
                match *s {
                    BspStep::Classify { frag, class, .. } => {
                        let w = match class {
                            Class::Front => "front",
                            Class::Back => "back",
                            Class::On => "on line",
                            Class::Spanning => "spans",
                        };
                        entries.push(Entry {
                            name: format!("{}  {w}", n(frag.0)),
                            key: None,
                            code: None,
                        });
                    }
                    BspStep::Cut { front, back, .. } => entries.push(Entry {
                        name: format!("→ {}, {}", n(front.0), n(back.0)),
                        key: None,
                        code: None,
                    }),
                    _ => {}
                }
            }
        }
        entries.reverse();
        let title = match node {
            Some(nd) => format!("Sides of {}'s line", n(nd.0)),
            None => "Sides of the splitter's line".to_string(),
        };
        layout::stack(c, lay.stack, &title, "new", &entries);
        let out: Vec<String> = cx.build.output.iter().map(|&f| n(f)).collect();
        layout::output(
            c,
            lay.output,
            "Nodes made",
            &out,
            matches!(cx.step, Some(BspStep::Split { .. })),
        );
    }
    // Pseudo-code.
    let (code, line, title) = if cx.phase == Phase::Query || (cx.phase == Phase::Intro && cx.all_build.is_empty()) {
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
