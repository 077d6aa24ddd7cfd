//! The scene panel of a BSP frame: regions, splitting lines, fragments, the
//! eye, and the eye's screen strip.

use super::super::canvas::{clamp_to, Canvas, Marker, Patches};
use super::super::display::{Anchor, Dash, Font, Pt, Rect, Stroke};
use super::super::layout::{self, Layout};
use super::super::legend::{self, Swatch};
use super::super::source::{Phase, StepCtx};
use super::super::text;
use super::geometry::*;
use super::panels::{draw_lists, draw_tree};
use super::*;
use crate::bsp::{BspStep, BspTree, FragId, NodeId, Order};
use crate::geom::{Aabb, DVec2};
use crate::run::BspRun;

pub fn draw(c: &mut Canvas, lay: &Layout, run: &BspRun, cx: &StepCtx<BspRun>, hot: Option<u32>) {
    let th = c.theme.clone();
    let (b, tree) = (&run.scene, &run.tree);
    let eye = b.eye.0;

    // Scene panel: the view on top, the eye's screen strip below.
    let inner = layout::panel(
        c,
        lay.scene,
        "Scene   (a tick marks each segment's front side: left, going from a to b)",
    );
    // A panel too short for both (a projector's intro, under a long
    // caption) keeps the view and leaves the strip out.
    // (With a legend row under the strip where there is room for both.)
    // (A hall's panel is short but the same on every frame: its view keeps
    // 100 px, and every style of the strip keeps its legend row.)
    let least_view = if c.hall { 100.0 } else { 120.0 };
    let strip_h = if inner.height() >= STRIP + STRIP_LEGEND + 8.0 + least_view {
        STRIP + STRIP_LEGEND
    } else if inner.height() >= STRIP + 8.0 + 60.0 {
        STRIP
    } else {
        0.0
    };
    let view_r = Rect::from_min_max(
        inner.min,
        Pt::new(
            inner.max.x,
            inner.max.y - if strip_h > 0.0 { strip_h + 8.0 } else { 0.0 },
        ),
    );
    let strip_r = Rect::from_min_max(Pt::new(inner.min.x, inner.max.y - strip_h), inner.max);
    let mut world = Aabb::from_points(tree.frags.iter().flat_map(|f| [f.seg.a, f.seg.b]));
    world = world.grown(eye);
    let view = c.scene_view(world, view_r, 0.06);
    c.list.scene = Some(view.map());
    let regions = cx.memo.regions(tree, &view.world);

    // Which nodes exist, and which fragments, in this frame.
    let built = cx.built;
    let made = cx.build.output_places();
    let node_made = |id: NodeId| built || made.contains_key(&tree.splitter(id).0);
    // The fragments of this frame: the segments as given, with each one cut
    // so far replaced by its two pieces where it stood.
    let live: Vec<FragId> = if built {
        tree.final_fragments().collect()
    } else {
        let facts = cx.build_facts;
        let mut live = Vec::new();
        let mut todo = Vec::new();
        for root in (0..tree.frags.len() as u32)
            .map(FragId)
            .filter(|&f| tree.frag(f).parent.is_none())
        {
            todo.push(root);
            while let Some(f) = todo.pop() {
                match tree.frag(f).pieces {
                    Some([front, back]) if facts.is_cut(f) => todo.extend([back, front]),
                    _ => live.push(f),
                }
            }
        }
        live
    };
    let cut_at = match cx.step {
        Some(&BspStep::Cut { at, .. }) if !built => Some(at),
        _ => None,
    };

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
        let poly = regions.get(id.0 as usize);
        let line = tree.line(id);
        let front = clip(poly, line.a, line.b, 1.0);
        let back = clip(poly, line.a, line.b, -1.0);
        c.polygon(front.iter().map(|&p| sp(p)).collect(), th.tint(th.front, 0.22), None);
        c.polygon(back.iter().map(|&p| sp(p)).collect(), th.tint(th.back, 0.22), None);
    }
    // Thousands of fragments drawn at full width are one blob: thinner
    // lines as they crowd the view, down to a hairline.
    let crowd = live.len() as f32 / (view_r.width() * view_r.height() / 400.0).max(1.0);
    let thin = (1.0 / crowd.max(1.0).sqrt()).max(0.4);
    // Splitting lines, clipped to the region each node owns. In a crowded
    // view they are faint solid hairlines, and those shorter than a
    // fragment's few pixels are left out: thousands of dotted lines would be
    // a grey haze over the fragments, and cost a dot each.
    let split_line = if crowd > 1.0 {
        Stroke::new(th.tint(th.muted, 0.45), 1.0)
    } else {
        Stroke::new(th.muted, 1.0).dashed(Dash::Dotted)
    };
    for (i, poly) in regions.iter().enumerate() {
        let id = NodeId(i as u32);
        if !node_made(id) {
            continue;
        }
        if let Some((p, q)) = line_in(poly, &tree.line(id)) {
            let (p, q) = (sp(p), sp(q));
            let current = step_node == Some(id);
            if current {
                c.line(p, q, Stroke::new(th.current, 1.6).dashed(Dash::Dashed));
            } else if crowd <= 1.0 || (q - p).length() >= 8.0 {
                c.line(p, q, split_line);
            }
        }
    }

    // Fragments.
    let query = cx.phase == Phase::Query;
    let painted: Vec<FragId> = if query {
        cx.query.output.iter().map(|&f| FragId(f)).collect()
    } else {
        Vec::new()
    };
    let painted_at = |f: FragId| {
        if query {
            cx.query.output_places().get(&f.0).copied()
        } else {
            None
        }
    };
    let cur_frag = cx.step.and_then(|s| match *s {
        BspStep::Classify { frag, .. } | BspStep::Cut { frag, .. } | BspStep::Candidate { frag, .. } => Some(frag),
        BspStep::Emit { frag, .. } => Some(frag),
        _ => None,
    });
    let placed = |f: FragId| tree.frag(f).node.is_some_and(node_made) && tree.frag(f).pieces.is_none();
    let mut labels: Vec<FragId> = Vec::with_capacity(live.len());
    // How a fragment is drawn: painted, placed in a node, or neither.
    let look = |f: FragId| -> u8 {
        if painted_at(f).is_some() {
            1
        } else if placed(f) && cx.phase != Phase::Query {
            2
        } else {
            3
        }
    };
    let stroke = |look: u8| match look {
        1 => Stroke::new(th.done, 3.6 * thin),
        2 => Stroke::new(th.ink, 3.0 * thin),
        _ => Stroke::new(th.ink, 2.0 * thin),
    };
    // In a crowded view (no ticks), an input segment whose pieces all look
    // alike is one line: its pieces cover it end to end. Per input
    // segment, the look its pieces share (0: none seen yet, MIXED: differ).
    const MIXED: u8 = u8::MAX;
    let mut whole: Vec<u8> = Vec::new();
    if crowd > 1.0 {
        whole.resize(b.segments.0.len(), 0);
        for &f in &live {
            let (s, l) = (tree.frag(f).source as usize, look(f));
            if let Some(w) = whole.get_mut(s) {
                *w = if cur_frag == Some(f) || hot == Some(f.0) || (*w != 0 && *w != l) {
                    MIXED
                } else {
                    l
                };
            }
        }
    }
    let is_whole = |f: FragId| whole.get(tree.frag(f).source as usize).is_some_and(|&w| w != MIXED);
    // In a crowded view, fragments under two pixels long are dots: they go
    // into one patch grid (painted over the unpainted), drawn as runs.
    let mut dots = (crowd > 1.0).then(|| Patches::new(view_r, 1.0));
    for (s, &w) in whole.iter().enumerate() {
        if w == 0 || w == MIXED {
            continue;
        }
        let seg = &b.segments.0[s];
        let (a, bb) = (sp(seg.a.0), sp(seg.b.0));
        match dots.as_mut().filter(|_| (bb - a).length() < 2.0) {
            Some(d) => d.mark_line(a, bb, if w == 1 { 2 } else { 1 }),
            None => c.line(a, bb, stroke(w)),
        }
    }
    for &f in &live {
        let fr = tree.frag(f);
        let (a, bb) = (sp(fr.seg.a), sp(fr.seg.b));
        if is_whole(f) {
            c.list.targets.push((
                Rect::from_min_max(a.min(bb) - Pt::splat(4.0), a.max(bb) + Pt::splat(4.0)),
                f.0,
            ));
            labels.push(f);
            continue;
        }
        let num = painted_at(f);
        let is_cur = cur_frag == Some(f) || hot == Some(f.0);
        if is_cur {
            c.line(a, bb, Stroke::new(th.current.alpha(110), 9.0));
        }
        if let Some(d) = dots.as_mut().filter(|_| !is_cur && (bb - a).length() < 2.0) {
            d.mark_line(a, bb, if num.is_some() { 2 } else { 1 });
            labels.push(f);
            continue;
        }
        let st = stroke(look(f));
        c.line(a, bb, st);
        // Front is the left of a to b: a short tick on that side, where the
        // segment is long enough on screen and the scene not too crowded.
        let (len, d) = ((bb - a).length(), (bb - a).normalize_or_zero());
        if len >= 24.0 && crowd <= 1.0 {
            let mid = (a + bb) * 0.5;
            let nrm = Pt::new(d.y, -d.x); // screen y is down: the left normal
            c.line(mid, mid + nrm * 7.0, Stroke::new(st.color, st.width.min(2.4)));
        }
        c.list.targets.push((
            Rect::from_min_max(a.min(bb) - Pt::splat(4.0), a.max(bb) + Pt::splat(4.0)),
            f.0,
        ));
        labels.push(f);
    }
    if let Some(d) = &dots {
        d.draw(c, |rank| if rank == 2 { th.done } else { th.ink });
    }
    // A least-splits candidate: its line across the region its list fills,
    // and a cross where it would cut each other segment of that list.
    if let Some(&BspStep::Candidate { frag: cand, splits }) = cx.step.filter(|_| !built) {
        // The open slot a point falls in: down the nodes made so far by
        // its side of each line, to a child not made yet.
        let slot_of = |p: DVec2| -> Option<(NodeId, bool)> {
            let mut at = tree.root.filter(|&r| node_made(r))?;
            loop {
                let l = tree.line(at);
                let front = crate::geom::orient(l.a, l.b, p) >= 0.0;
                let n = tree.node(at);
                match (if front { n.front } else { n.back }).filter(|&k| node_made(k)) {
                    Some(k) => at = k,
                    None => return Some((at, front)),
                }
            }
        };
        let mid = |f: FragId| (tree.frag(f).seg.a + tree.frag(f).seg.b) * 0.5;
        let slot = slot_of(mid(cand));
        let region: Vec<DVec2> = match (slot, tree.root) {
            (Some((n, front)), _) => {
                let l = tree.line(n);
                clip(regions.get(n.0 as usize), l.a, l.b, if front { 1.0 } else { -1.0 })
            }
            (None, Some(r)) => regions.get(r.0 as usize).to_vec(),
            (None, None) => Vec::new(),
        };
        let line = tree.frag(cand).line;
        if let Some((p, q)) = line_in(&region, &line) {
            c.line(sp(p), sp(q), Stroke::new(th.current, 1.6).dashed(Dash::Dashed));
        }
        for &f in live
            .iter()
            .filter(|&&f| f != cand && !placed(f) && slot_of(mid(f)) == slot)
        {
            let seg = tree.frag(f).seg;
            let (class, da, db) = crate::bsp::classify(&line, &seg);
            if class == crate::bsp::Class::Spanning {
                c.marker(Marker::Cross, sp(seg.at(da / (da - db))), 5.0, th.miss);
            }
        }
        let m = sp(mid(cand));
        c.label(
            &Canvas::spots_around(m, 8.0),
            &format!("would cut {splits}"),
            12.0,
            th.current,
            &view_r,
        );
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
    // The eye's field of view, as the strip below sweeps it: a fan from its
    // left end clockwise to its right end (none when it sees all round).
    if strip_h > 0.0 {
        let (right, span) = cx.memo.with_strip(tree, eye, STRIP_COLUMNS, &painted, |s| s.fan());
        if span < std::f64::consts::TAU - 1e-9 {
            let e = sp(eye);
            let reach = (view_r.width() + view_r.height()) as f64;
            let edge = |a: f64| {
                let far = e + Pt::new(a.cos() as f32, -a.sin() as f32) * reach as f32;
                clamp_to(e, far, &view_r)
            };
            let (l, r) = (edge(right + span), edge(right));
            let st = Stroke::new(th.ray, 1.4).dashed(Dash::Dashed);
            c.line(e, l, st);
            c.line(e, r, st);
            c.label(&Canvas::spots_around(l, 6.0), "strip's left end", 12.0, th.ray, &view_r);
            c.label(&Canvas::spots_around(r, 6.0), "right end", 12.0, th.ray, &view_r);
        }
    }
    // The eye.
    let e = sp(eye);
    c.circle(e, 8.0, Some(th.background), Some(Stroke::new(th.ray, 2.0)));
    c.circle(e, 3.2, Some(th.ray), None);
    c.reserve(Rect::from_min_max(e - Pt::splat(9.0), e + Pt::splat(9.0)));
    // Labels: the current fragment first, then the painted, then the rest.
    c.label(&Canvas::spots_around(e, 12.0), "eye", 13.0, th.ray, &view_r);
    // A view holds a few hundred labels at most: trying thousands more only
    // costs time, so the current, the painted and the first others go first.
    // (Keys are distinct, so picking the first 400 and sorting them is the
    // same as sorting all.)
    // The step's fragment first, then those the caption names.
    let named = c.named.clone();
    let key = |f: &FragId| {
        (
            cur_frag != Some(*f),
            !named.contains(&tree.frag(*f).name),
            painted_at(*f).is_none(),
            f.0,
        )
    };
    const LABELS: usize = 400;
    if labels.len() > LABELS {
        labels.select_nth_unstable_by_key(LABELS, key);
        labels.truncate(LABELS);
    }
    labels.sort_unstable_by_key(key);
    for f in &labels {
        let fr = tree.frag(*f);
        let s = &match painted_at(*f) {
            Some(k) => format!("{} ({})", fr.name, k + 1),
            None => fr.name.clone(),
        };
        let m = text::measure(Font::Sans, 13.0, s);
        let spots = seg_spots(sp(fr.seg.a), sp(fr.seg.b), m);
        let col = if cur_frag == Some(*f) { th.current } else { th.text };
        c.label_for(&fr.name, &spots, s, 13.0, col, &view_r);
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

    if strip_h > 0.0 {
        draw_strip(c, strip_r, tree, cx.memo, b.order, eye, &painted, cur_frag);
    }
    draw_tree(c, lay, tree, cx, &node_made, step_node, hot);
    draw_lists(c, lay, run, cx);
}

#[allow(clippy::too_many_arguments)]
fn draw_strip(
    c: &mut Canvas,
    r: Rect,
    tree: &BspTree,
    memo: &BspMemo,
    order: Order,
    eye: DVec2,
    painted: &[FragId],
    cur: Option<FragId>,
) {
    let th = c.theme.clone();
    // The longest wording that fits beside the tally.
    let titles: &[&str] = match order {
        Order::BackToFront => &[
            "What the eye sees: the screen, painted back to front (clockwise, left to right)",
            "What the eye sees: the screen, painted back to front",
            "What the eye sees, back to front",
            "The eye's screen",
        ],
        Order::FrontToBack => &[
            "What the eye sees: the screen, filled front to back (clockwise, left to right)",
            "What the eye sees: the screen, filled front to back",
            "What the eye sees, front to back",
            "The eye's screen",
        ],
    };
    // Room on the right for the share painted over, at its widest.
    let tally = match order {
        Order::BackToFront => "painted over: 100%",
        Order::FrontToBack => "already covered: 100%",
    };
    let room = r.width() - text::width(Font::Sans, 12.0, tally) - 12.0;
    let title = titles
        .iter()
        .find(|t| text::width(Font::Sans, 12.0, t) <= room)
        .unwrap_or(&titles[titles.len() - 1]);
    let t = text::ellipsize(Font::Sans, 12.0, title, room);
    c.text(r.min, &t, 12.0, Anchor::TopLeft, Font::Sans, th.muted);
    // The legend takes a row of its own, partly in the panel's margin: the
    // bar gives up 10 px of its 28 to it.
    let legend = r.height() >= STRIP + STRIP_LEGEND;
    let bottom = r.max.y - 12.0 - if legend { STRIP_LEGEND + 10.0 } else { 0.0 };
    let bar = Rect::from_min_max(Pt::new(r.min.x, r.min.y + 18.0), Pt::new(r.max.x, bottom));
    c.rect(bar, Some(th.background), Some(Stroke::new(th.panel_edge, 1.0)));
    if legend {
        let row = Rect::from_min_max(Pt::new(r.min.x, r.max.y - 10.0), Pt::new(r.max.x, r.max.y + 4.0));
        strip_legend(c, row, order);
    }
    if painted.is_empty() {
        return;
    }
    let later_wins = order == Order::BackToFront;
    memo.with_strip(tree, eye, STRIP_COLUMNS, painted, |strip| {
        draw_strip_columns(c, r, bar, tree, &strip.columns, later_wins, cur)
    });
}

/// The strip's columns, whatever its width: each a ray from the eye, so
/// that a frame's strip, and the share already covered, are the same in
/// every preset and at every size.
const STRIP_COLUMNS: usize = 480;

/// The strip's height, and its legend row's.
const STRIP: f32 = 58.0;
const STRIP_LEGEND: f32 = 4.0;

/// What the strip's marks mean, on one row: as many entries as fit.
fn strip_legend(c: &mut Canvas, r: Rect, order: Order) {
    let th = c.theme.clone();
    let (over, short) = match order {
        Order::BackToFront => ("painted over: more than once", "painted over"),
        Order::FrontToBack => ("already covered: reached again", "covered again"),
    };
    let edge = if th.name == super::super::ThemeName::Print {
        th.ink
    } else {
        th.background
    };
    let segment = Swatch::Bar(th.tint(th.cycle[0], 0.8), Stroke::new(edge, 1.0));
    let step = Swatch::Bar(th.tint(th.cycle[1], 0.8), Stroke::new(th.current, 2.5));
    let hatch = Swatch::Hatch(th.muted);
    // In shorter words where the long ones do not fit on the row.
    legend::strip_row(
        c,
        r,
        &[
            &[(segment, "the segment a column shows"), (step, "the step's segment"), (hatch, over)],
            &[(segment, "a segment"), (step, "the step's"), (hatch, short)],
        ],
    );
}

fn draw_strip_columns(
    c: &mut Canvas,
    r: Rect,
    bar: Rect,
    tree: &BspTree,
    columns: &StripColumns,
    later_wins: bool,
    cur: Option<FragId>,
) {
    let th = c.theme.clone();
    let cols = columns.last.len();
    let owners = if later_wins { &columns.last } else { &columns.first };
    let col_w = bar.width() / cols.max(1) as f32;
    // Overdraw: columns that more than one painted fragment covers.
    let mut i = 0;
    while i < cols {
        let o = owners[i];
        let mut j = i + 1;
        while j < cols && owners[j] == o {
            j += 1;
        }
        if let Some(f) = o {
            let x0 = bar.min.x + i as f32 * col_w;
            let x1 = bar.min.x + j as f32 * col_w;
            let span = Rect::from_min_max(Pt::new(x0, bar.min.y), Pt::new(x1, bar.max.y));
            let fr = tree.frag(f);
            let fill = th.cycle[fr.source as usize % th.cycle.len()];
            let stroke = if cur == Some(f) {
                Some(Stroke::new(th.current, 2.5))
            } else if th.name == super::super::ThemeName::Print {
                // (Greys alone do not tell neighbours apart on paper.)
                Some(Stroke::new(th.ink, 1.0))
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
            let x = bar.min.x + (k as f32 + 0.5) * col_w;
            c.line(
                Pt::new(x, bar.max.y + 3.0),
                Pt::new(x, bar.max.y + 8.0),
                Stroke::new(th.muted, 1.0),
            );
        }
    }
    {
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
