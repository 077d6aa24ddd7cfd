//! The scene panel of a BSP frame: regions, splitting lines, fragments, the
//! eye, and the eye's screen strip.

use super::super::canvas::{clamp_to, Canvas, Marker, Patches, View};
use super::super::display::{Anchor, Dash, Font, Pt, Rect, Stroke};
use super::super::layout::{self, Layout};
use super::super::legend::{self, Swatch};
use super::super::source::{Phase, StepCtx};
use super::super::text;
use super::super::theme::Theme;
use super::geometry::*;
use super::panels::{draw_lists, draw_tree};
use super::*;
use crate::bsp::{BspStep, BspTree, FragId, NodeId, Order};
use crate::geom::{Aabb, DVec2};
use crate::run::BspRun;

/// What every layer of a BSP frame reads.
struct Frame<'a> {
    th: Theme,
    run: &'a BspRun,
    cx: &'a StepCtx<'a, BspRun>,
    hot: Option<u32>,
    /// The fragments of this frame: the segments as given, with each one
    /// cut so far replaced by its two pieces where it stood.
    live: Vec<FragId>,
    /// The node the step is about: its region's two sides are tinted.
    step_node: Option<NodeId>,
    /// The fragment the step is about.
    cur_frag: Option<FragId>,
    /// The fragments painted (or saved) so far, in order.
    painted: Vec<FragId>,
    /// How crowded the view is: over 1, thinner lines, no ticks.
    crowd: f32,
}

/// How a fragment is drawn: painted, placed in a node, or neither.
const PAINTED: u8 = 1;
const PLACED: u8 = 2;
const LOOSE: u8 = 3;
/// In a crowded view, an input segment whose pieces do not all look alike.
const MIXED: u8 = u8::MAX;
/// A view holds a few hundred labels at most: trying thousands more only
/// costs time.
const LABELS: usize = 400;

/// The frame as layers: the view and the strip's room; the step's region,
/// the splitting lines, the fragments, a candidate's cuts, the front arrow,
/// the eye's field of view and the eye; the labels; then the strip, the
/// tree and the lists.
pub fn draw(c: &mut Canvas, lay: &Layout, run: &BspRun, cx: &StepCtx<BspRun>, hot: Option<u32>) {
    let f = Frame::new(c, run, cx, hot);
    let inner = layout::panel(
        c,
        lay.scene,
        "Scene   (a tick marks each segment's front side: left, going from a to b)",
    );
    let (view_r, strip_r) = strip_room(c, inner);
    let tree = &run.tree;
    let world = Aabb::from_points(tree.frags.iter().flat_map(|f| [f.seg.a, f.seg.b])).grown(run.scene.eye.0);
    let view = c.scene_view(world, view_r, 0.06);
    c.list.scene = Some(view.map());
    let regions = cx.memo.regions(tree, &view.world);
    let crowd = f.live.len() as f32 / (view_r.width() * view_r.height() / 400.0).max(1.0);
    let f = Frame { crowd, ..f };
    f.step_region(c, &view, &regions);
    f.split_lines(c, &view, &regions);
    let labels = f.fragments(c, &view, view_r);
    if let Some(&BspStep::Candidate { frag, splits }) = cx.step.filter(|_| !cx.built) {
        f.candidate(c, &view, &regions, view_r, frag, splits);
    }
    if let Some(&BspStep::Cut { at, .. }) = cx.step.filter(|_| !cx.built) {
        c.marker(Marker::Dot, view.to_screen(at), 4.0, f.th.current);
    }
    f.front_arrow(c, &view);
    if strip_r.height() > 0.0 {
        f.field_of_view(c, &view, view_r);
    }
    f.eye(c, &view, view_r);
    f.fragment_labels(c, &view, view_r, labels);
    f.front_and_back(c, &view, view_r);
    if strip_r.height() > 0.0 {
        let eye = run.scene.eye.0;
        draw_strip(c, strip_r, tree, cx.memo, run.scene.order, eye, &f.painted, f.cur_frag);
    }
    draw_tree(c, lay, tree, cx, &|id| f.node_made(id), f.step_node, hot);
    draw_lists(c, lay, run, cx);
}

/// The scene panel's view on top and the eye's strip below. A panel too
/// short for both (a projector's intro, under a long caption) keeps the
/// view and leaves the strip out, with a legend row under the strip where
/// there is room for both. (A hall's panel is short but the same on every
/// frame: its view keeps 100 px, and every style of the strip keeps its
/// legend row.) Returns the view's area and the strip's (0 high if none).
fn strip_room(c: &Canvas, inner: Rect) -> (Rect, Rect) {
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
    (view_r, strip_r)
}

impl<'a> Frame<'a> {
    fn new(c: &Canvas, run: &'a BspRun, cx: &'a StepCtx<'a, BspRun>, hot: Option<u32>) -> Self {
        let tree = &run.tree;
        let live: Vec<FragId> = if cx.built {
            tree.final_fragments().collect()
        } else {
            let mut live = Vec::new();
            let mut todo = Vec::new();
            let roots = (0..tree.frags.len() as u32)
                .map(FragId)
                .filter(|&f| tree.frag(f).parent.is_none());
            for root in roots {
                todo.push(root);
                while let Some(f) = todo.pop() {
                    match tree.frag(f).pieces {
                        Some([front, back]) if cx.build_facts.is_cut(f) => todo.extend([back, front]),
                        _ => live.push(f),
                    }
                }
            }
            live
        };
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
        let cur_frag = cx.step.and_then(|s| match *s {
            BspStep::Classify { frag, .. } | BspStep::Cut { frag, .. } | BspStep::Candidate { frag, .. } => Some(frag),
            BspStep::Emit { frag, .. } => Some(frag),
            _ => None,
        });
        let painted = if cx.phase == Phase::Query {
            cx.query.output.iter().map(|&f| FragId(f)).collect()
        } else {
            Vec::new()
        };
        Frame {
            th: c.theme.clone(),
            run,
            cx,
            hot,
            live,
            step_node,
            cur_frag,
            painted,
            crowd: 0.0,
        }
    }

    /// Whether node `id` is made in this frame.
    fn node_made(&self, id: NodeId) -> bool {
        self.cx.built
            || self
                .cx
                .build
                .output_places()
                .contains_key(&self.run.tree.splitter(id).0)
    }

    /// The place a fragment was painted (or saved) in, from 0.
    fn painted_at(&self, f: FragId) -> Option<usize> {
        if self.cx.phase == Phase::Query {
            self.cx.query.output_places().get(&f.0).copied()
        } else {
            None
        }
    }

    /// Whether a fragment is in a node made so far, uncut.
    fn placed(&self, f: FragId) -> bool {
        let fr = self.run.tree.frag(f);
        fr.node.is_some_and(|n| self.node_made(n)) && fr.pieces.is_none()
    }

    fn look(&self, f: FragId) -> u8 {
        if self.painted_at(f).is_some() {
            PAINTED
        } else if self.placed(f) && self.cx.phase != Phase::Query {
            PLACED
        } else {
            LOOSE
        }
    }

    /// Thousands of fragments drawn at full width are one blob: thinner
    /// lines as they crowd the view, down to a hairline.
    fn stroke(&self, look: u8) -> Stroke {
        let (th, thin) = (&self.th, (1.0 / self.crowd.max(1.0).sqrt()).max(0.4));
        match look {
            PAINTED => Stroke::new(th.done, 3.6 * thin),
            PLACED => Stroke::new(th.ink, 3.0 * thin),
            _ => Stroke::new(th.ink, 2.0 * thin),
        }
    }

    /// The step's node's region, its front and back sides tinted.
    fn step_region(&self, c: &mut Canvas, view: &View, regions: &Regions) {
        let Some(id) = self.step_node else { return };
        let poly = regions.get(id.0 as usize);
        let line = self.run.tree.line(id);
        let side = |s: f64| -> Vec<Pt> {
            clip(poly, line.a, line.b, s)
                .iter()
                .map(|&p| view.to_screen(p))
                .collect()
        };
        c.polygon(side(1.0), self.th.tint(self.th.front, 0.22), None);
        c.polygon(side(-1.0), self.th.tint(self.th.back, 0.22), None);
    }

    /// Splitting lines, clipped to the region each node owns. In a crowded
    /// view they are faint solid hairlines, and those shorter than a
    /// fragment's few pixels are left out: thousands of dotted lines would
    /// be a grey haze over the fragments, and cost a dot each.
    fn split_lines(&self, c: &mut Canvas, view: &View, regions: &Regions) {
        let th = &self.th;
        let split_line = if self.crowd > 1.0 {
            Stroke::new(th.tint(th.muted, 0.45), 1.0)
        } else {
            Stroke::new(th.muted, 1.0).dashed(Dash::Dotted)
        };
        for (i, poly) in regions.iter().enumerate() {
            let id = NodeId(i as u32);
            if !self.node_made(id) {
                continue;
            }
            if let Some((p, q)) = line_in(poly, &self.run.tree.line(id)) {
                let (p, q) = (view.to_screen(p), view.to_screen(q));
                if self.step_node == Some(id) {
                    c.line(p, q, Stroke::new(th.current, 1.6).dashed(Dash::Dashed));
                } else if self.crowd <= 1.0 || (q - p).length() >= 8.0 {
                    c.line(p, q, split_line);
                }
            }
        }
    }

    /// In a crowded view (no ticks), an input segment whose pieces all look
    /// alike is one line: its pieces cover it end to end. Per input
    /// segment, the look its pieces share (0: none seen yet, MIXED: differ).
    fn whole_segments(&self) -> Vec<u8> {
        let mut whole: Vec<u8> = Vec::new();
        if self.crowd <= 1.0 {
            return whole;
        }
        whole.resize(self.run.scene.segments.0.len(), 0);
        for &f in &self.live {
            let (s, l) = (self.run.tree.frag(f).source as usize, self.look(f));
            if let Some(w) = whole.get_mut(s) {
                let differs = self.cur_frag == Some(f) || self.hot == Some(f.0) || (*w != 0 && *w != l);
                *w = if differs { MIXED } else { l };
            }
        }
        whole
    }

    /// The fragments, each by its look, with a tick on its front side. In
    /// a crowded view, fragments under two pixels long are dots: they go
    /// into one patch grid (painted over the unpainted), drawn as runs.
    /// Returns the fragments to label.
    fn fragments(&self, c: &mut Canvas, view: &View, view_r: Rect) -> Vec<FragId> {
        let (th, tree) = (&self.th, &self.run.tree);
        let sp = |p: DVec2| view.to_screen(p);
        let whole = self.whole_segments();
        let is_whole = |f: FragId| whole.get(tree.frag(f).source as usize).is_some_and(|&w| w != MIXED);
        let mut labels: Vec<FragId> = Vec::with_capacity(self.live.len());
        let mut dots = (self.crowd > 1.0).then(|| Patches::new(view_r, 1.0));
        for (s, &w) in whole.iter().enumerate() {
            if w == 0 || w == MIXED {
                continue;
            }
            let seg = &self.run.scene.segments.0[s];
            let (a, bb) = (sp(seg.a.0), sp(seg.b.0));
            match dots.as_mut().filter(|_| (bb - a).length() < 2.0) {
                Some(d) => d.mark_line(a, bb, if w == PAINTED { 2 } else { 1 }),
                None => c.line(a, bb, self.stroke(w)),
            }
        }
        let target = |a: Pt, b: Pt| Rect::from_min_max(a.min(b) - Pt::splat(4.0), a.max(b) + Pt::splat(4.0));
        for &f in &self.live {
            let fr = tree.frag(f);
            let (a, bb) = (sp(fr.seg.a), sp(fr.seg.b));
            labels.push(f);
            if is_whole(f) {
                c.list.targets.push((target(a, bb), f.0));
                continue;
            }
            let is_cur = self.cur_frag == Some(f) || self.hot == Some(f.0);
            if is_cur {
                c.line(a, bb, Stroke::new(th.current.alpha(110), 9.0));
            }
            if let Some(d) = dots.as_mut().filter(|_| !is_cur && (bb - a).length() < 2.0) {
                d.mark_line(a, bb, if self.painted_at(f).is_some() { 2 } else { 1 });
                continue;
            }
            let st = self.stroke(self.look(f));
            c.line(a, bb, st);
            // Front is the left of a to b: a short tick on that side, where
            // the segment is long enough on screen and the scene not too
            // crowded.
            let (len, d) = ((bb - a).length(), (bb - a).normalize_or_zero());
            if len >= 24.0 && self.crowd <= 1.0 {
                let mid = (a + bb) * 0.5;
                let nrm = Pt::new(d.y, -d.x); // screen y is down: the left normal
                c.line(mid, mid + nrm * 7.0, Stroke::new(st.color, st.width.min(2.4)));
            }
            c.list.targets.push((target(a, bb), f.0));
        }
        if let Some(d) = &dots {
            d.draw(c, |rank| if rank == 2 { th.done } else { th.ink });
        }
        labels
    }

    /// The open slot a point falls in: down the nodes made so far by its
    /// side of each line, to a child not made yet.
    fn slot_of(&self, p: DVec2) -> Option<(NodeId, bool)> {
        let tree = &self.run.tree;
        let mut at = tree.root.filter(|&r| self.node_made(r))?;
        loop {
            let l = tree.line(at);
            let front = crate::geom::orient(l.a, l.b, p) >= 0.0;
            let n = tree.node(at);
            match (if front { n.front } else { n.back }).filter(|&k| self.node_made(k)) {
                Some(k) => at = k,
                None => return Some((at, front)),
            }
        }
    }

    /// A least-splits candidate: its line across the region its list
    /// fills, and a cross where it would cut each other segment of that list.
    fn candidate(&self, c: &mut Canvas, view: &View, regions: &Regions, view_r: Rect, cand: FragId, splits: u32) {
        let (th, tree) = (&self.th, &self.run.tree);
        let sp = |p: DVec2| view.to_screen(p);
        let mid = |f: FragId| (tree.frag(f).seg.a + tree.frag(f).seg.b) * 0.5;
        let slot = self.slot_of(mid(cand));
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
        let same_list = |f: &&FragId| **f != cand && !self.placed(**f) && self.slot_of(mid(**f)) == slot;
        for &f in self.live.iter().filter(same_list) {
            let seg = tree.frag(f).seg;
            let (class, da, db) = crate::bsp::classify(&line, &seg);
            if class == crate::bsp::Class::Spanning {
                c.marker(Marker::Cross, sp(seg.at(da / (da - db))), 5.0, th.miss);
            }
        }
        let words = format!("would cut {splits}");
        c.label(
            &Canvas::spots_around(sp(mid(cand)), 8.0),
            &words,
            12.0,
            th.current,
            &view_r,
        );
    }

    /// The middle of the step's node's splitter on the screen, and its
    /// front (left) normal.
    fn splitter_mid(&self, view: &View) -> Option<(Pt, Pt)> {
        let tree = &self.run.tree;
        let line = tree.frag(tree.splitter(self.step_node?)).seg;
        let mid = view.to_screen((line.a + line.b) * 0.5);
        let d = (view.to_screen(line.b) - view.to_screen(line.a)).normalize_or_zero();
        Some((mid, Pt::new(d.y, -d.x))) // screen y is down: the left normal
    }

    /// The front arrow of the step's node.
    fn front_arrow(&self, c: &mut Canvas, view: &View) {
        let Some((mid, nrm)) = self.splitter_mid(view) else {
            return;
        };
        c.arrow(mid, mid + nrm * 26.0, Stroke::new(self.th.current, 2.0), 7.0);
        let tip = mid + nrm * 26.0;
        c.reserve(Rect::from_min_max(
            mid.min(tip) - Pt::splat(3.0),
            mid.max(tip) + Pt::splat(3.0),
        ));
    }

    /// Its "front" and "back" words, once the labels have their places.
    fn front_and_back(&self, c: &mut Canvas, view: &View, view_r: Rect) {
        let Some((mid, nrm)) = self.splitter_mid(view) else {
            return;
        };
        let muted = self.th.muted;
        c.label(
            &Canvas::spots_around(mid + nrm * 34.0, 4.0),
            "front",
            12.0,
            muted,
            &view_r,
        );
        c.label(
            &Canvas::spots_around(mid - nrm * 30.0, 4.0),
            "back",
            12.0,
            muted,
            &view_r,
        );
    }

    /// The eye's field of view, as the strip below sweeps it: a fan from
    /// its left end clockwise to its right end (none when it sees all round).
    fn field_of_view(&self, c: &mut Canvas, view: &View, view_r: Rect) {
        let (tree, eye) = (&self.run.tree, self.run.scene.eye.0);
        let (right, span) = self
            .cx
            .memo
            .with_strip(tree, eye, STRIP_COLUMNS, &self.painted, |s| s.fan());
        if span >= std::f64::consts::TAU - 1e-9 {
            return;
        }
        let e = view.to_screen(eye);
        let reach = (view_r.width() + view_r.height()) as f64;
        let edge = |a: f64| {
            let far = e + Pt::new(a.cos() as f32, -a.sin() as f32) * reach as f32;
            clamp_to(e, far, &view_r)
        };
        let (l, r) = (edge(right + span), edge(right));
        let st = Stroke::new(self.th.ray, 1.4).dashed(Dash::Dashed);
        c.line(e, l, st);
        c.line(e, r, st);
        c.label(
            &Canvas::spots_around(l, 6.0),
            "strip's left end",
            12.0,
            self.th.ray,
            &view_r,
        );
        c.label(&Canvas::spots_around(r, 6.0), "right end", 12.0, self.th.ray, &view_r);
    }

    /// The eye, and its label.
    fn eye(&self, c: &mut Canvas, view: &View, view_r: Rect) {
        let th = &self.th;
        let e = view.to_screen(self.run.scene.eye.0);
        c.circle(e, 8.0, Some(th.background), Some(Stroke::new(th.ray, 2.0)));
        c.circle(e, 3.2, Some(th.ray), None);
        c.reserve(Rect::from_min_max(e - Pt::splat(9.0), e + Pt::splat(9.0)));
        c.label(&Canvas::spots_around(e, 12.0), "eye", 13.0, th.ray, &view_r);
    }

    /// The fragments' names (with their place in the painted order): the
    /// step's fragment first, then those the caption names, then the
    /// painted, then the rest; the first LABELS of them. (Keys are
    /// distinct, so picking the first LABELS and sorting them is the same
    /// as sorting all.)
    fn fragment_labels(&self, c: &mut Canvas, view: &View, view_r: Rect, mut labels: Vec<FragId>) {
        let (th, tree) = (&self.th, &self.run.tree);
        let named = c.named.clone();
        let key = |f: &FragId| {
            (
                self.cur_frag != Some(*f),
                !named.contains(&tree.frag(*f).name),
                self.painted_at(*f).is_none(),
                f.0,
            )
        };
        if labels.len() > LABELS {
            labels.select_nth_unstable_by_key(LABELS, key);
            labels.truncate(LABELS);
        }
        labels.sort_unstable_by_key(key);
        for f in &labels {
            let fr = tree.frag(*f);
            let s = &match self.painted_at(*f) {
                Some(k) => format!("{} ({})", fr.name, k + 1),
                None => fr.name.clone(),
            };
            let m = text::measure(Font::Sans, 13.0, s);
            let spots = seg_spots(view.to_screen(fr.seg.a), view.to_screen(fr.seg.b), m);
            let col = if self.cur_frag == Some(*f) { th.current } else { th.text };
            c.label_for(&fr.name, &spots, s, 13.0, col, &view_r);
        }
    }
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
            &[
                (segment, "the segment a column shows"),
                (step, "the step's segment"),
                (hatch, over),
            ],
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
