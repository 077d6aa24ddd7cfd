//! The scene panel of an AABB frame: the shapes, every node's box by depth,
//! the ray, and the current node's own frame.

use super::super::canvas::{clamp_to, Canvas, Marker, View};
use super::super::display::{Anchor, Dash, Font, Pt, Rect, Rgba, Stroke};
use super::super::layout::{self, fmt_num, Layout};
use super::super::legend::{self, draw_flow, flow_height, legend, Swatch};
use super::super::source::{Phase, StepCtx};
use super::super::text;
use super::super::theme::Theme;
use super::bounds;
use super::panels::{draw_lists, draw_tree};
use crate::aabb::{AabbStep, AabbTree, Axis, Bound, BoxMethod, NodeId};
use crate::geom::{Aabb, DAffine2, DVec2, Ray};
use crate::lesson::Search;
use crate::run::AabbRun;
use crate::trace::Mark;
use std::sync::Arc;

/// What every layer of an AABB frame reads.
struct Frame<'a> {
    th: Theme,
    run: &'a AabbRun,
    cx: &'a StepCtx<'a, AabbRun>,
    hot: Option<u32>,
    /// The ray tracer loop: every shape tested, the tree not used.
    brute: bool,
    /// A brute-force loop that tests a bound around each shape first.
    bounded: bool,
    /// World geometry, worked out once per tree.
    geo: Arc<Geometry>,
    /// Every AABB step's replay item is its node.
    step_node: Option<NodeId>,
    /// Fitting a node: both methods' boxes are drawn.
    fitting: bool,
    /// A median split this step: its node, axis and place.
    split_now: Option<(NodeId, Axis, f64)>,
}

/// Where a frame's parts go in the scene panel.
struct Areas {
    view: Rect,
    /// The column beside the view (its legend and the node's own frame);
    /// 0 wide where the legend flows under the view.
    side: Rect,
    side_w: f32,
    narrow: bool,
}

/// The frame as layers: the panel and its counter, the legend's room and
/// the view; under the shapes the slabs, the step's boxes and the bounds;
/// the shapes, the tree's boxes, the splits and slabs, the ray, the labels;
/// then the side column, the tree (or the bounds table) and the lists.
pub fn draw(c: &mut Canvas, lay: &Layout, run: &AabbRun, cx: &StepCtx<AabbRun>, hot: Option<u32>) {
    let f = Frame::new(c, run, cx, hot);
    let (inner, counter_lines) = f.panel(c, lay);
    // (A hall's counter is on the panel's title line.)
    let counter_h = if c.hall {
        0.0
    } else {
        18.0 * counter_lines.len().max(1) as f32 + 4.0
    };
    let rows = f.rows();
    let below = Rect::from_min_max(Pt::new(inner.min.x, inner.min.y + counter_h), inner.max);
    let world = f.world();
    let (areas, held) = f.areas(c, lay, below, inner, &rows, world);
    let view = c.scene_view(world, areas.view, 0.05);
    c.list.scene = Some(view.map());
    let slab_test = run.scene.slabs && cx.phase == Phase::Query;
    let tested = match cx.step {
        Some(&AabbStep::TestBox { node, frame, .. }) if slab_test => Some((node, frame)),
        _ => None,
    };
    // A box test axis by axis: the two slabs, under the boxes, which stay
    // in sight where the slabs cross them.
    if let Some((node, frame)) = tested {
        slab_bands(c, &view, &run.tree, node, frame, &areas.view);
    }
    let area_labels = f.step_boxes(c, &view);
    // The bounds the loop tests, under the shapes.
    if f.bounded {
        bounds::draw(c, &view, run, cx, f.step_node);
    }
    f.shapes(c, &view);
    f.node_boxes(c, &view);
    place_area_labels(c, &area_labels, &areas.view);
    // The median splits so far, until the boxes are fitted: the current one
    // over its group, with the group's centroids.
    if cx.phase == Phase::Build && cx.build_facts.fits().is_empty() {
        let splits = cx.build_facts.splits();
        draw_splits(c, &view, &f.geo, &run.tree, splits, f.split_now, &areas.view);
    }
    // A box test axis by axis: where the ray is in each slab.
    if let Some((node, frame)) = tested {
        draw_slabs(c, &view, &run.tree, &run.ray, node, frame, &areas.view);
    }
    f.ray(c, &view, &areas.view);
    f.shape_labels(c, &view, &areas.view);
    // Counters against brute force, drawn above the view.
    for (i, l) in counter_lines.iter().enumerate() {
        let at = inner.min + Pt::new(0.0, i as f32 * 18.0);
        c.text(at, l, 13.0, Anchor::TopLeft, Font::Sans, f.th.text);
    }
    if areas.side_w > 0.0 {
        f.side_column(c, &areas, inner, rows);
    }
    let fitted = |id: NodeId| f.fitted(id);
    if f.bounded {
        bounds::draw_table(c, &held, run, cx);
    } else {
        draw_tree(c, &held, &run.tree, cx, &fitted, f.step_node, hot, f.brute);
    }
    draw_lists(c, &held, run, cx, f.brute);
}

impl<'a> Frame<'a> {
    fn new(c: &Canvas, run: &'a AabbRun, cx: &'a StepCtx<'a, AabbRun>, hot: Option<u32>) -> Self {
        let brute = run.scene.search == Search::BruteForce;
        Frame {
            th: c.theme.clone(),
            run,
            cx,
            hot,
            brute,
            bounded: brute && run.scene.bound != Bound::None,
            geo: cx.memo.get_or_init(|| Arc::new(Geometry::new(&run.tree))).clone(),
            step_node: cx.step.and_then(crate::trace::TraceStep::item).map(NodeId),
            fitting: matches!(cx.step, Some(AabbStep::Fit { .. })) && cx.phase == Phase::Build,
            split_now: match cx.step {
                Some(&AabbStep::Split { node, axis, at, .. }) if cx.phase == Phase::Build => Some((node, axis, at)),
                _ => None,
            },
        }
    }

    fn fitted(&self, id: NodeId) -> bool {
        self.cx.built || self.cx.build.output_places().contains_key(&id.0)
    }

    /// The scene panel, with its counters against brute force: on the
    /// title line in a hall, else on a line of their own (wrapped in a
    /// narrow view). Returns the panel's inside and the counter's lines.
    fn panel(&self, c: &mut Canvas, lay: &Layout) -> (Rect, Vec<String>) {
        let forms = counter_forms(self.run, self.cx);
        const TITLE: &str = "Scene (world frame)";
        if c.hall {
            return (
                layout::counted_panel(c, lay.scene, TITLE, &forms, self.cx.frames),
                Vec::new(),
            );
        }
        let inner = layout::panel(c, lay.scene, TITLE);
        let counter = &forms[0];
        let lines = if text::width(Font::Sans, 13.0, counter) <= inner.width() {
            vec![counter.clone()]
        } else {
            text::wrap(Font::Sans, 13.0, counter, inner.width())
        };
        (inner, lines)
    }

    /// The legend's rows: what this frame draws.
    fn rows(&self) -> Vec<(Swatch, &'static str)> {
        let (th, cx) = (&self.th, self.cx);
        if self.bounded {
            bounds::rows(th, self.run.scene.bound)
        } else if self.brute {
            Vec::new()
        } else if cx.query_side() {
            // A slab lesson's own rows first: a short column keeps those.
            let mut rows = if self.run.scene.slabs {
                slab_rows(th)
            } else {
                Vec::new()
            };
            rows.extend(query_rows(th));
            rows
        } else if cx.phase == Phase::Intro {
            Vec::new()
        } else if cx.build_facts.fits().is_empty() {
            split_rows(th)
        } else {
            fit_rows(th)
        }
    }

    /// The world the view shows: the shapes, the ray's origin, the bounds.
    fn world(&self) -> Aabb {
        let run = self.run;
        let world = self.geo.world.grown(run.ray.origin);
        if !self.bounded {
            return world;
        }
        run.bounds
            .iter()
            .fold(world, |w, b| w.union(&bounds::extent(b, run.scene.bound)))
    }

    /// The view, and the legend's room beside or under it. A hall lays its
    /// legend out once for the lesson, for the most demanding of its
    /// phases' legends, so that the view keeps its place and scale on every
    /// frame; it has no room for an inset. Returns the areas and the layout
    /// the other panels are drawn in.
    fn areas(
        &self,
        c: &mut Canvas,
        lay: &Layout,
        below: Rect,
        inner: Rect,
        rows: &[(Swatch, &str)],
        world: Aabb,
    ) -> (Areas, Layout) {
        let (view, side_w, narrow, held) = if c.hall {
            let sets = lesson_row_sets(&self.th, self.run, self.cx.has_build);
            let (view, held) = legend::place_held(c, lay, below, &sets, rows, world.size());
            (view, 0.0, true, held)
        } else {
            let (view, side_w, narrow) = screen_areas(below, rows, self.bounded, self.brute, world);
            (view, side_w, narrow, *lay)
        };
        let side = Rect::from_min_max(Pt::new(view.max.x + 10.0, view.min.y), inner.max);
        (
            Areas {
                view,
                side,
                side_w,
                narrow,
            },
            held,
        )
    }

    /// The step's node's xfBB, shaded: between it and BB lies the slop.
    /// Fitting a node draws both methods' boxes: (1) tight, (2) with its
    /// slop shaded. Returns the areas to label beside them.
    fn step_boxes(&self, c: &mut Canvas, view: &View) -> Vec<(Vec<Pt>, String, Rgba)> {
        let (th, tree) = (&self.th, &self.run.tree);
        let mut labels = Vec::new();
        let Some(id) = self.step_node.filter(|&id| self.fitted(id) && !self.brute) else {
            return labels;
        };
        let slab_frame = self.run.scene.slabs && matches!(self.cx.step, Some(AabbStep::TestBox { .. }));
        let b = tree.boxes(id);
        let to_screen = |m: &DAffine2, b: &Aabb| -> Vec<Pt> { quad(m, b).iter().map(|&p| view.to_screen(p)).collect() };
        let (m1, m2) = (
            tree.boxes_by(id, BoxMethod::Refit).xf_bb,
            tree.boxes_by(id, BoxMethod::TransformBox).xf_bb,
        );
        if self.fitting && !m1.is_empty() && !m2.is_empty() {
            let parent = tree.parent_to_world(id);
            let (q1, q2) = (to_screen(&parent, &m1), to_screen(&parent, &m2));
            let same = (m2.area() - m1.area()).abs() <= 1e-9 * m2.area().max(1.0);
            if !same {
                c.polygon(q2.clone(), th.tint(th.back, 0.5), None);
                c.polygon(q1.clone(), th.panel, None);
            }
            c.polyline(q2.clone(), true, Stroke::new(th.text, 1.6).dashed(Dash::Long));
            c.polyline(q1.clone(), true, Stroke::new(th.current, 2.4));
            let bb_q = to_screen(&tree.to_world(id), &b.bb);
            c.polyline(bb_q, true, Stroke::new(th.current, 1.4).dashed(Dash::Dashed));
            if same {
                labels.push((q1, format!("(1) = (2): area {}", fmt_num(m1.area())), th.current));
            } else {
                let slop = fmt_num(m2.area() - m1.area());
                labels.push((q1, format!("(1) area {}", fmt_num(m1.area())), th.current));
                labels.push((q2, format!("(2) area {}, slop {slop}", fmt_num(m2.area())), th.text));
            }
        } else if !b.xf_bb.is_empty() && !slab_frame {
            // (Where the slabs are drawn, they show the box.)
            let xf = to_screen(&tree.parent_to_world(id), &b.xf_bb);
            c.polygon(xf, th.tint(th.current, 0.16), None);
            let inner_q = to_screen(&tree.to_world(id), &b.bb);
            c.polyline(inner_q, true, Stroke::new(th.current, 1.6).dashed(Dash::Dashed));
        }
        labels
    }

    /// The shapes: a split's two halves, the closest hit, hit, tested and
    /// missed (hollow and dashed), or not tested yet (grey).
    fn shapes(&self, c: &mut Canvas, view: &View) {
        let (th, cx) = (&self.th, self.cx);
        let halves = self
            .split_now
            .map(|(node, ..)| halves(&self.run.tree, node))
            .unwrap_or_default();
        let half_fill = [th.tint(th.front, 0.55), th.tint(th.back, 0.55)];
        let closest = cx.query.output.last().map(|&n| NodeId(n));
        let in_query = cx.phase == Phase::Query;
        for (node, poly) in &self.geo.shapes {
            let pts: Vec<Pt> = poly.iter().map(|&p| view.to_screen(p)).collect();
            let is_cur = self.step_node == Some(*node) || self.hot == Some(node.0);
            let tested = cx.query.mark(node.0);
            let half = halves.get(node.0 as usize).copied().unwrap_or(0);
            let fill = if half > 0 {
                half_fill[half as usize - 1]
            } else if self.split_now.is_some() {
                th.tint(th.ink, 0.06)
            } else if closest == Some(*node) {
                th.tint(th.hit, 0.6)
            } else if tested == Mark::Hit {
                th.tint(th.hit, 0.25)
            } else if tested == Mark::Miss && in_query {
                th.tint(th.ink, 0.05)
            } else {
                th.tint(th.ink, 0.18)
            };
            let st = if is_cur {
                Stroke::new(th.current, 2.6)
            } else if tested == Mark::Hit {
                Stroke::new(th.hit, 2.0)
            } else if tested == Mark::Miss && in_query {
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
    }

    /// The tree's boxes by depth: thinner and lighter deeper down; tested
    /// ones by outcome. Untested boxes too small to tell apart are left
    /// out; tested ones are the story, and stay.
    fn node_boxes(&self, c: &mut Canvas, view: &View) {
        if self.brute {
            return;
        }
        let (th, tree) = (&self.th, &self.run.tree);
        for (i, n) in tree.nodes.iter().enumerate() {
            let id = NodeId(i as u32);
            let Some(world_q) = self.geo.boxes[i].as_ref().filter(|_| self.fitted(id)) else {
                continue;
            };
            let q: Vec<Pt> = world_q.iter().map(|&p| view.to_screen(p)).collect();
            let mark = self.cx.query.mark(id.0);
            let (lo, hi) = q.iter().fold((q[0], q[0]), |(a, b), &p| (a.min(p), b.max(p)));
            if (hi - lo).max_element() < MIN_BOX && mark == Mark::Untested && self.step_node != Some(id) {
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

    /// The ray: where it is inside the tested box, every hit so far with
    /// its t, and the closest hit.
    fn ray(&self, c: &mut Canvas, view: &View, view_r: &Rect) {
        let (th, ray) = (&self.th, &self.run.ray);
        let sp = |p: DVec2| view.to_screen(p);
        let far_t = if ray.max_t.is_finite() {
            ray.max_t
        } else {
            let d = view.world.size().length() * 2.0 / ray.dir.length().max(1e-12);
            d + (view.world.center() - ray.origin).length() / ray.dir.length().max(1e-12)
        };
        let (r0, r1) = (sp(ray.origin), sp(ray.at(far_t)));
        c.arrow(r0, clamp_to(r0, r1, view_r), Stroke::new(th.ray, 2.0), 9.0);
        c.circle(r0, 4.0, Some(th.ray), None);
        c.reserve(Rect::from_min_max(r0 - Pt::splat(5.0), r0 + Pt::splat(5.0)));
        if let Some(AabbStep::TestBox { hit: true, t0, t1, .. }) = self.cx.step.copied() {
            let a = sp(ray.at(t0.max(0.0)));
            let b = sp(ray.at(t1.min(far_t)));
            c.line(a, clamp_to(a, b, view_r), Stroke::new(th.hit, 5.0));
        }
        // The hits' dots, then the closest (the answer) with its label, then
        // the others' labels, which keep off it.
        let closest_t = self.closest_t();
        let others: Vec<f64> = self
            .cx
            .query_facts
            .hits()
            .iter()
            .map(|h| h.1)
            .filter(|&t| Some(t) != closest_t)
            .collect();
        for &t in &others {
            let p = sp(ray.at(t));
            c.marker(Marker::Dot, p, 4.0, th.hit);
            c.reserve(Rect::from_min_max(p - Pt::splat(5.0), p + Pt::splat(5.0)));
        }
        if let Some(t) = closest_t {
            c.closest_hit(sp(ray.at(t)), t, view_r);
        }
        for &t in &others {
            let words = format!("t = {}", fmt_num(t));
            c.label(&Canvas::spots_around(sp(ray.at(t)), 9.0), &words, 12.0, th.text, view_r);
        }
        c.label(&Canvas::spots_around(r0, 8.0), "ray", 13.0, th.ray, view_r);
    }

    fn closest_t(&self) -> Option<f64> {
        self.cx.query_facts.closest().last().map(|c| c.1)
    }

    /// The shapes' names. A view holds a few hundred labels at most: the
    /// step's shape first, then those the caption names, then those the
    /// query tested, then a spread of the rest (node ids follow the build's
    /// split, so a stride spreads). Keys are distinct, so picking the first
    /// LABELS and sorting them is the same as sorting all.
    fn shape_labels(&self, c: &mut Canvas, view: &View, view_r: &Rect) {
        let (th, tree, cx) = (&self.th, &self.run.tree, self.cx);
        let mut order: Vec<&(NodeId, Vec<DVec2>)> = self.geo.shapes.iter().collect();
        let stride = (order.len() / LABELS).max(1) as u32;
        let captioned = c.named.clone();
        let key = |e: &&(NodeId, Vec<DVec2>)| {
            let untested = cx.query.mark(e.0 .0) == Mark::Untested;
            let unnamed = !captioned.contains(tree.name(e.0));
            (self.step_node != Some(e.0), unnamed, untested, e.0 .0 % stride, e.0 .0)
        };
        if order.len() > LABELS {
            order.select_nth_unstable_by_key(LABELS, key);
            order.truncate(LABELS);
        }
        order.sort_unstable_by_key(key);
        for (node, poly) in order {
            // In a crowded view a label would hide its shape and the ray:
            // only shapes big enough to carry one, and those the step and
            // query name.
            let named = self.step_node == Some(*node)
                || cx.query.mark(node.0) != Mark::Untested
                || captioned.contains(tree.name(*node));
            let (lo, hi) = poly.iter().fold((poly[0], poly[0]), |(a, b), &p| (a.min(p), b.max(p)));
            if !named && ((hi - lo) * view.scale).max_element() < MIN_LABELLED as f64 {
                continue;
            }
            let cen = poly.iter().fold(DVec2::ZERO, |a, &p| a + p) / poly.len() as f64;
            let p = view.to_screen(cen);
            let mut spots = vec![(p, Anchor::Center)];
            spots.extend(Canvas::spots_around(p, 10.0));
            let col = if self.step_node == Some(*node) {
                th.current
            } else {
                th.text
            };
            c.label_for(tree.name(*node), &spots, tree.name(*node), 13.0, col, view_r);
        }
    }

    /// The column beside the view: the legend, and under it the ray in the
    /// step's node's own frame, once the step has put it there (the
    /// transform, the BB test and the shape test that follow it); not in a
    /// column too short to hold it (a projector's).
    fn side_column(&self, c: &mut Canvas, areas: &Areas, inner: Rect, rows: Vec<(Swatch, &str)>) {
        let (tree, cx, side_r) = (&self.run.tree, self.cx, &areas.side);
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
        let inset = self
            .step_node
            .filter(|&id| in_frame && !self.brute && !tree.is_identity(id) && cx.phase == Phase::Query)
            .filter(|_| !areas.narrow && side_r.height() >= inset_height(side_r) + 20.0);
        // The legend keeps above the inset.
        let legend_r = match inset {
            Some(_) => Rect::from_min_max(
                side_r.min,
                Pt::new(side_r.max.x, side_r.max.y - inset_height(side_r) - 6.0),
            ),
            None => *side_r,
        };
        if areas.narrow {
            draw_flow(c, Pt::new(inner.min.x, areas.view.max.y), inner.width(), &rows);
        } else if 8.0 + rows.len() as f32 * 22.0 > legend_r.height() {
            // A column too short for every row keeps the rows of what this
            // frame draws.
            let rows: Vec<(Swatch, &str)> = rows.into_iter().filter(|(_, l)| self.draws(l)).collect();
            legend(c, &legend_r, &rows);
        } else {
            legend(c, &legend_r, &rows);
        }
        if let Some(id) = inset {
            draw_local(c, side_r, tree, &self.run.ray, id);
        }
    }

    /// Whether this frame draws what the legend row `label` stands for.
    fn draws(&self, label: &str) -> bool {
        let (tree, cx) = (&self.run.tree, self.cx);
        let marked = |m: Mark| (0..tree.nodes.len() as u32).any(|k| cx.query.mark(k) == m);
        match label {
            "the ray hits the box" => marked(Mark::Hit),
            "misses: skip inside" => marked(Mark::Miss),
            "past the closest hit" => marked(Mark::Skipped),
            "closest hit so far" => self.closest_t().is_some(),
            "BB, in its own frame" | "xfBB of the step's node" => self.step_node.is_some(),
            "an earlier split" => cx.build_facts.splits().len() > 1,
            "(1) re-fit the points" | "(2) transform the box" => self.fitting,
            "slop of (2)" => self.fitting && self.step_node.is_some_and(|id| tree.slop(id) > 0.0),
            "a box fitted" => !cx.build_facts.fits().is_empty(),
            _ => true,
        }
    }
}

/// The areas of the two methods' boxes, beside their corners.
fn place_area_labels(c: &mut Canvas, labels: &[(Vec<Pt>, String, Rgba)], view_r: &Rect) {
    for (q, label, col) in labels {
        let (lo, hi) = q.iter().fold((q[0], q[0]), |(a, b), &p| (a.min(p), b.max(p)));
        let spots = [
            (Pt::new(lo.x, lo.y - 3.0 - 15.0), Anchor::TopLeft),
            (Pt::new(hi.x, hi.y + 3.0), Anchor::TopRight),
            (Pt::new(hi.x + 4.0, lo.y), Anchor::TopLeft),
            (Pt::new(lo.x - 4.0, hi.y - 15.0), Anchor::TopRight),
            (Pt::new(hi.x, lo.y - 3.0 - 15.0), Anchor::TopRight),
            (Pt::new(lo.x, hi.y + 3.0), Anchor::TopLeft),
        ];
        c.label(&spots, label, 13.0, *col, view_r);
    }
}

/// Shapes under this many pixels across are not hover targets, and under
/// `MIN_OUTLINE` have no outline; untested boxes under `MIN_BOX` are left out.
const MIN_TARGET: f32 = 3.0;
const MIN_OUTLINE: f32 = 4.0;
const MIN_BOX: f32 = 16.0;
/// Shapes under this many pixels across are labelled only when the step or
/// the query concerns them.
const MIN_LABELLED: f32 = 24.0;
/// The most centroids a split draws.
const MAX_CENTROIDS: usize = 200;
/// The most shape labels tried in one frame.
const LABELS: usize = 400;

/// What an AABB frame draws in the world frame, worked out once per tree:
/// each shape's polygon, each node's box (its xfBB in its parent's frame),
/// and the box around them all.
pub struct Geometry {
    shapes: Vec<(NodeId, Vec<DVec2>)>,
    boxes: Vec<Option<[DVec2; 4]>>,
    world: Aabb,
    /// Each node's world box of the points it holds: a group's extent.
    extents: Vec<Aabb>,
    /// Each shape's centroid, as the median split sorts it: the centre of
    /// its world box.
    centroids: Vec<DVec2>,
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
        let centroids: Vec<DVec2> = shapes
            .iter()
            .map(|(_, p)| Aabb::from_points(p.iter().copied()).center())
            .collect();
        // Nodes are in preorder, so every child comes after its parent.
        let mut extents = vec![Aabb::EMPTY; tree.nodes.len()];
        for (node, p) in &shapes {
            extents[node.0 as usize] = Aabb::from_points(p.iter().copied());
        }
        for i in (0..tree.nodes.len()).rev() {
            if let Some(parent) = tree.node(NodeId(i as u32)).parent {
                debug_assert!(parent.0 < i as u32);
                let e = extents[i];
                extents[parent.0 as usize] = extents[parent.0 as usize].union(&e);
            }
        }
        Geometry {
            shapes,
            boxes,
            world,
            extents,
            centroids,
        }
    }
}

/// Which half of `node`'s split each node falls in: 1 under its first
/// child (the lower half), 2 under its second, 0 outside the group.
fn halves(tree: &AabbTree, node: NodeId) -> Vec<u8> {
    let mut half = vec![0u8; tree.nodes.len()];
    for (k, &child) in tree.children(node).iter().take(2).enumerate() {
        let mut stack = vec![child];
        while let Some(n) = stack.pop() {
            half[n.0 as usize] = k as u8 + 1;
            stack.extend_from_slice(tree.children(n));
        }
    }
    half
}

/// The median splits so far: earlier ones faint across their groups, the
/// current one over its group's box, with the centroids it sorted.
fn draw_splits(
    c: &mut Canvas,
    view: &View,
    geo: &Geometry,
    tree: &AabbTree,
    splits: &[(NodeId, Axis, f64)],
    now: Option<(NodeId, Axis, f64)>,
    within: &Rect,
) {
    let th = c.theme.clone();
    // The split's line across a group's extent, in screen points.
    let line = |node: NodeId, axis: Axis, at: f64| {
        let e = geo.extents[node.0 as usize];
        let (a, b) = match axis {
            Axis::X => (DVec2::new(at, e.min.y), DVec2::new(at, e.max.y)),
            Axis::Y => (DVec2::new(e.min.x, at), DVec2::new(e.max.x, at)),
        };
        (view.to_screen(a), view.to_screen(b))
    };
    for &(node, axis, at) in splits {
        if now.is_some_and(|n| n.0 == node) {
            continue;
        }
        let (a, b) = line(node, axis, at);
        // Lines too short to see in a crowded view are left out.
        if (b - a).length() >= 3.0 {
            c.line(a, b, Stroke::new(th.muted, 1.2));
        }
    }
    let Some((node, axis, at)) = now else { return };
    let group = view.rect(&geo.extents[node.0 as usize]).inset(-6.0);
    c.rect(group, None, Some(Stroke::new(th.ink, 1.6)));
    let (a, b) = line(node, axis, at);
    let out = match axis {
        Axis::X => Pt::new(0.0, 6.0),
        Axis::Y => Pt::new(6.0, 0.0),
    };
    let (a, b) = if a.y > b.y || a.x > b.x {
        (a + out, b - out)
    } else {
        (a - out, b + out)
    };
    c.line(a, b, Stroke::new(th.current, 2.6));
    // The centroids of the group's shapes: what the median is taken of. A
    // crowded group's dots would hide its halves and the median line.
    let count = geo.leaves_under(tree, node);
    let mut stack = if count <= MAX_CENTROIDS { vec![node] } else { Vec::new() };
    while let Some(n) = stack.pop() {
        if let Some(s) = tree.node(n).shape {
            let p = view.to_screen(geo.centroids[s.0 as usize]);
            c.marker(Marker::Dot, p, 3.0, th.text);
            c.reserve(Rect::from_min_max(p - Pt::splat(4.0), p + Pt::splat(4.0)));
        }
        stack.extend_from_slice(tree.children(n));
    }
    let (lo, hi) = (a.min(b), a.max(b));
    let top = Pt::new(hi.x, lo.y);
    let median = format!(
        "median {} = {}",
        match axis {
            Axis::X => "x",
            Axis::Y => "y",
        },
        fmt_num(at)
    );
    let spots = [
        (top + Pt::new(0.0, -4.0 - 14.0), Anchor::TopCenter),
        (top + Pt::new(6.0, 0.0), Anchor::CenterLeft),
        (Pt::new(hi.x, hi.y + 4.0), Anchor::TopCenter),
        (Pt::new(lo.x - 6.0, lo.y), Anchor::CenterRight),
    ];
    c.label(&spots, &median, 13.0, th.current, within);
    let name = format!("{}: {}", tree.name(node), text::count(count, "shape"));
    let corner = [
        (Pt::new(group.min.x, group.min.y - 2.0 - 14.0), Anchor::TopLeft),
        (Pt::new(group.min.x + 4.0, group.min.y + 3.0), Anchor::TopLeft),
        (Pt::new(group.max.x, group.max.y + 2.0), Anchor::TopRight),
    ];
    c.label(&corner, &name, 13.0, th.text, within);
}

impl Geometry {
    /// How many shapes lie under `node`.
    fn leaves_under(&self, tree: &AabbTree, node: NodeId) -> usize {
        let mut stack = vec![node];
        let mut k = 0;
        while let Some(n) = stack.pop() {
            k += tree.node(n).shape.is_some() as usize;
            stack.extend_from_slice(tree.children(n));
        }
        k
    }
}

/// The counter of tests against brute force, and its shorter forms for a
/// hall's small counter.
fn counter_forms(run: &AabbRun, cx: &StepCtx<AabbRun>) -> Vec<String> {
    let tree = &run.tree;
    let (boxes, shapes) = cx.query_facts.counts();
    let n = tree.shapes.len();
    match (run.scene.search == Search::BruteForce, run.scene.bound) {
        (true, Bound::None) => vec![
            format!("the ray tracer loop: {shapes} of {n} objects tested"),
            format!("{shapes} of {n} objects tested"),
        ],
        (true, bound) => {
            let tested = match cx.query_facts.bounds().len() {
                1 => format!("1 {}", bound.name()),
                k => format!("{k} {}", bound.plural()),
            };
            vec![
                format!("{tested} tested, {shapes} of {n} objects tested"),
                format!("{tested}, {shapes} of {n} objects tested"),
            ]
        }
        (false, _) => {
            let method = match tree.method() {
                BoxMethod::Refit => "method (1)",
                BoxMethod::TransformBox => "method (2)",
            };
            vec![
                format!(
                    "box tests {boxes} · shape tests {shapes} · brute force: {} · {method}",
                    text::count(n, "shape test"),
                ),
                format!("box tests {boxes} · shape tests {shapes} · brute force {n} · {method}"),
                format!("{boxes} box, {shapes} shape tests · brute force {n} · {method}"),
            ]
        }
    }
}

/// The legends a lesson's frames can show: its build's (if the frames show
/// one: the splits', then the fits') and its query's.
fn lesson_row_sets(th: &Theme, run: &AabbRun, has_build: bool) -> Vec<Vec<(Swatch, &'static str)>> {
    let brute = run.scene.search == Search::BruteForce;
    if brute && run.scene.bound != Bound::None {
        return vec![bounds::rows(th, run.scene.bound)];
    }
    if brute {
        return Vec::new();
    }
    let mut sets = Vec::new();
    if has_build {
        sets.push(split_rows(th));
        sets.push(fit_rows(th));
    }
    let mut query = if run.scene.slabs { slab_rows(th) } else { Vec::new() };
    query.extend(query_rows(th));
    sets.push(query);
    sets
}

/// On a screen: a side column for the legend and the current node's own
/// frame, or, where that leaves the view at a larger scale (a short, wide
/// panel), the legend flowing under the view. Returns the view's area, the
/// column's width and whether the legend flows under.
fn screen_areas(below: Rect, rows: &[(Swatch, &str)], bounded: bool, brute: bool, world: Aabb) -> (Rect, f32, bool) {
    // (A loop with bounds has no inset: its column is as wide as its legend.)
    let side_w = if bounded {
        rows.iter()
            .map(|(_, l)| 46.0 + text::width(Font::Sans, 12.0, l))
            .fold(0.0f32, f32::max)
            .min(186.0)
    } else if brute {
        0.0
    } else {
        186.0
    };
    let beside = Rect::from_min_max(below.min, Pt::new(below.max.x - side_w, below.max.y));
    let flow_h = flow_height(rows, below.width());
    let under = Rect::from_min_max(below.min, Pt::new(below.max.x, below.max.y - flow_h));
    let size = world.size().max(DVec2::splat(1e-9));
    let scale = |r: &Rect| (r.width() as f64 / size.x).min(r.height() as f64 / size.y);
    let narrow = side_w > 0.0 && under.height() > 40.0 && scale(&under) > 1.15 * scale(&beside);
    let view_r = if narrow {
        under
    } else {
        Rect::from_min_max(
            beside.min,
            Pt::new(beside.max.x - if side_w == 0.0 { 0.0 } else { 10.0 }, beside.max.y),
        )
    };
    (view_r, side_w, narrow)
}

/// What the query's box styles mean.
fn query_rows(th: &Theme) -> Vec<(Swatch, &'static str)> {
    vec![
        (
            Swatch::Line(Stroke::new(th.hit, 2.4), Some(Marker::Dot)),
            "the ray hits the box",
        ),
        (
            Swatch::Line(Stroke::new(th.miss, 2.4).dashed(Dash::Dashed), Some(Marker::Cross)),
            "misses: skip inside",
        ),
        (
            Swatch::Line(Stroke::new(th.muted, 2.4).dashed(Dash::Long), Some(Marker::Ring)),
            "past the closest hit",
        ),
        (
            Swatch::Line(Stroke::new(th.ink, 1.4).dashed(Dash::Dotted), None),
            "not tested yet",
        ),
        (
            Swatch::Line(Stroke::new(th.current, 1.6).dashed(Dash::Dashed), None),
            "BB, in its own frame",
        ),
        (
            Swatch::Line(Stroke::new(th.done, 1.0), Some(Marker::Diamond)),
            "closest hit so far",
        ),
        (Swatch::Fill(th.tint(th.current, 0.16)), "xfBB of the step's node"),
    ]
}

/// What a box test axis by axis draws.
fn slab_rows(th: &Theme) -> Vec<(Swatch, &'static str)> {
    vec![
        (Swatch::Fill(th.tint(th.active, 0.16)), "x slab"),
        (Swatch::Fill(th.tint(th.back, 0.3)), "y slab"),
        (Swatch::Line(Stroke::new(th.active, 3.0), None), "t in the x slab"),
        (
            Swatch::Line(Stroke::new(th.ink, 3.0).dashed(Dash::Dashed), None),
            "t in the y slab",
        ),
    ]
}

/// What a median split draws.
fn split_rows(th: &Theme) -> Vec<(Swatch, &'static str)> {
    vec![
        (Swatch::Line(Stroke::new(th.ink, 1.6), None), "the group being split"),
        (Swatch::Mark(Marker::Dot, th.text), "a shape's centroid"),
        (Swatch::Line(Stroke::new(th.current, 2.6), None), "the median line"),
        (Swatch::Fill(th.tint(th.front, 0.55)), "lower half: left child"),
        (Swatch::Fill(th.tint(th.back, 0.55)), "upper half: right child"),
        (Swatch::Line(Stroke::new(th.muted, 1.2), None), "an earlier split"),
    ]
}

/// What fitting the boxes draws: the step's node's xfBB by both methods.
fn fit_rows(th: &Theme) -> Vec<(Swatch, &'static str)> {
    vec![
        (
            Swatch::Line(Stroke::new(th.current, 2.4), None),
            "(1) re-fit the points",
        ),
        (
            Swatch::Line(Stroke::new(th.text, 1.6).dashed(Dash::Long), None),
            "(2) transform the box",
        ),
        (Swatch::Fill(th.tint(th.back, 0.5)), "slop of (2)"),
        (
            Swatch::Line(Stroke::new(th.current, 1.4).dashed(Dash::Dashed), None),
            "BB, in its own frame",
        ),
        (
            Swatch::Line(Stroke::new(th.ink, 1.4).dashed(Dash::Dotted), None),
            "a box fitted",
        ),
    ]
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

/// The slab test of `node`'s `frame` box, axis by axis: the x slab and the
/// y slab as bands (in the box's own frame, so slanted under a rotation),
/// where the ray is inside each as a bar beside it, and tin and tout.
/// The box a slab test tests, and the map from its frame to the world.
fn slab_box(tree: &AabbTree, node: NodeId, frame: crate::aabb::BoxFrame) -> (Aabb, DAffine2) {
    let boxes = tree.boxes(node);
    match frame {
        crate::aabb::BoxFrame::XfBb => (boxes.xf_bb, tree.parent_to_world(node)),
        crate::aabb::BoxFrame::Bb => (boxes.bb, tree.to_world(node)),
    }
}

/// The x slab and the y slab of the box a slab test tests, as bands
/// across the view.
fn slab_bands(c: &mut Canvas, view: &View, tree: &AabbTree, node: NodeId, frame: crate::aabb::BoxFrame, within: &Rect) {
    let th = c.theme.clone();
    let (bx, m) = slab_box(tree, node, frame);
    if bx.is_empty() {
        return;
    }
    // The view's world, in the box's frame: how far the bands reach.
    let inv = m.inverse();
    let reach = Aabb::from_points(view.world.corners().map(|p| inv.transform_point2(p)));
    let reach = reach.union(&bx);
    let pad = DVec2::splat(reach.size().max_element());
    let reach = Aabb::new(reach.min - pad, reach.max + pad);
    let band = |b: Aabb, fill: Rgba, c: &mut Canvas| {
        let q: Vec<Pt> = quad(&m, &b).iter().map(|&p| view.to_screen(p)).collect();
        let q = super::super::canvas::clip_polygon(&q, within);
        if q.len() >= 3 {
            c.polygon(q, fill, None);
        }
    };
    band(
        Aabb::new(DVec2::new(bx.min.x, reach.min.y), DVec2::new(bx.max.x, reach.max.y)),
        th.tint(th.active, 0.16),
        c,
    );
    band(
        Aabb::new(DVec2::new(reach.min.x, bx.min.y), DVec2::new(reach.max.x, bx.max.y)),
        th.tint(th.back, 0.3),
        c,
    );
}

fn draw_slabs(
    c: &mut Canvas,
    view: &View,
    tree: &AabbTree,
    ray: &Ray,
    node: NodeId,
    frame: crate::aabb::BoxFrame,
    within: &Rect,
) {
    use crate::geom::Slab;
    let th = c.theme.clone();
    let (bx, _) = slab_box(tree, node, frame);
    if bx.is_empty() {
        return;
    }
    let slabs = tree.ray_for(ray, node, frame).slabs(&bx);
    let a = view.to_screen(ray.origin);
    let b = view.to_screen(ray.at(1.0));
    let side = {
        let d = (b - a).normalize_or_zero();
        Pt::new(-d.y, d.x)
    };
    let far = (view.world.size().length() * 4.0 / ray.dir.length().max(1e-12)).max(1.0);
    let bars = [
        Stroke::new(th.active, 3.0),
        Stroke::new(th.ink, 3.0).dashed(Dash::Dashed),
    ];
    for (k, (s, bar)) in slabs.iter().zip(bars).enumerate() {
        let (t0, t1) = match *s {
            Slab::Between(t0, t1) => (t0.max(-far), t1.min(far)),
            Slab::Always => (0.0, far),
            Slab::Never => continue,
        };
        let off = side * if k == 0 { 7.0 } else { -7.0 };
        let (p, q) = (view.to_screen(ray.at(t0)) + off, view.to_screen(ray.at(t1)) + off);
        let (p, q) = clip_seg(p, q, within);
        if let (Some(p), Some(q)) = (p, q) {
            c.line(p, q, bar);
        }
    }
    // tin and tout on the ray.
    let (mut tin, mut tout) = (0.0f64, f64::INFINITY);
    for s in slabs {
        if let Slab::Between(a, b) = s {
            tin = tin.max(a);
            tout = tout.min(b);
        }
    }
    for (t, name) in [(tin, "tin"), (tout, "tout")] {
        if !t.is_finite() {
            continue;
        }
        let p = view.to_screen(ray.at(t));
        if within.contains(p) {
            c.marker(Marker::Dot, p, 3.5, th.text);
            c.reserve(Rect::from_min_max(p - Pt::splat(4.0), p + Pt::splat(4.0)));
            let spots: Vec<(Pt, Anchor)> = [12.0, 24.0].iter().flat_map(|&d| Canvas::spots_around(p, d)).collect();
            c.label(&spots, &format!("{name} = {}", fmt_num(t)), 12.0, th.text, within);
        }
    }
}
