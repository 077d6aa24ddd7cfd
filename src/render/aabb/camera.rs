//! Frames of a camera lesson: "for ray in camera: image[pixel] =
//! Trace(ray)". Each frame traces one pixel. The scene shows every ray so
//! far and the boxes the current one tested; in the tree's place, the image
//! as a strip of pixels and, under it, a bar of each pixel's tests against
//! the loop over every object, so the tree's saving shows pixel by pixel.

use super::super::canvas::{clamp_to, Canvas, Marker, View};
use super::super::display::{Anchor, Dash, Font, Pt, Rect, Stroke};
use super::super::layout::{self, fmt_num, Entry, Layout};
use super::super::legend::{self, Swatch};
use super::super::source::{Drawn, StepCtx};
use super::super::text;
use super::super::theme::Theme;
use crate::aabb::{AabbStep, BoxFrame, NodeId, RayHit, RayStats};
use crate::geom::{Aabb, DVec2};
use crate::lesson::Search;
use crate::run::CameraRun;
use crate::trace::{Effect, Recorder, TraceStep, Tracer};

/// The most earlier rays a frame draws.
const MAX_RAYS: usize = 200;

/// The click target of the scene's background, which a pixel whose ray
/// hits nothing sees: no node or pixel has this code.
const BACKGROUND: u32 = u32::MAX;

const RENDER: &[&str] = &["Render(camera)", "  For ray in camera", "    image[pixel] = Trace(ray)"];

impl CameraRun {
    /// Pixel `i`'s ray, traced again by the lesson's search with `t`
    /// watching: the same answer and counts as its `pixel` step.
    pub fn trace_pixel<T: Tracer<AabbStep>>(&self, i: u32, t: &mut T) -> (Option<RayHit>, RayStats) {
        crate::run::trace_aabb_ray(
            &self.scene,
            &self.tree,
            &self.bounds,
            &self.camera.ray(i),
            &mut Default::default(),
            t,
        )
    }
}

/// The pixel steps so far: `(pixel, hit, t, tests)`.
#[derive(Default)]
pub struct CameraFacts {
    pixels: Vec<(u32, Option<NodeId>, f64, u32)>,
}

impl crate::trace::Facts<AabbStep> for CameraFacts {
    type Undo = bool;

    fn apply(&mut self, _: usize, step: &AabbStep) -> bool {
        if let AabbStep::Pixel {
            pixel,
            hit,
            t,
            box_tests,
            shape_tests,
            bound_tests,
            ..
        } = *step
        {
            self.pixels.push((pixel, hit, t, box_tests + shape_tests + bound_tests));
            true
        } else {
            false
        }
    }

    fn undo(&mut self, pushed: bool) {
        if pushed {
            self.pixels.pop();
        }
    }
}

impl Drawn for CameraRun {
    type Step = AabbStep;
    type Facts = CameraFacts;
    type Memo = super::WorldPolys;

    fn question(&self, _: Effect) -> &'static str {
        "What does the next pixel see: a shape, or the background?"
    }

    fn answer_hint(&self) -> &'static str {
        "Click the shape in the scene or the tree, or the background."
    }

    /// The shape the pixel's ray hits first, or the background.
    fn answer(&self, step: &AabbStep) -> Option<u32> {
        match *step {
            AabbStep::Pixel { hit, .. } => Some(hit.map_or(BACKGROUND, |h| h.0)),
            _ => step.item(),
        }
    }

    fn item_name(&self, code: u32) -> String {
        if code == BACKGROUND {
            return "the background".into();
        }
        match self.pixel(code) {
            // Counted from 1, as the image's list numbers them.
            Some(AabbStep::Pixel { pixel, .. }) => format!("pixel {}", pixel + 1),
            _ if (code as usize) < self.tree.nodes.len() => self.tree.name(NodeId(code)).to_string(),
            _ => format!("#{code}"),
        }
    }

    /// A camera moved keeps the tree (and the shapes' world points).
    fn keeps_tree_of(&self, old: &Self) -> bool {
        std::sync::Arc::ptr_eq(&self.tree, &old.tree)
    }

    fn adopt_memo(mine: &mut Self::Memo, old: Self::Memo) {
        if let Some(p) = old.into_inner() {
            let _ = mine.set(p);
        }
    }

    /// The frames start from the built tree; the trace keeps its build.
    fn build(&self) -> &[AabbStep] {
        &[]
    }

    fn query(&self) -> &[AabbStep] {
        &self.query
    }

    /// The image is the story: it keeps the tree's place on a projector.
    fn main_panel(&self, _: super::super::source::Phase) -> super::super::preset::Panel {
        super::super::preset::Panel::Tree
    }

    fn caption(&self, cx: &StepCtx<'_, Self>) -> String {
        caption(self, cx)
    }

    fn draw(&self, c: &mut Canvas, lay: &Layout, cx: &StepCtx<'_, Self>, hot: Option<u32>) {
        draw(c, lay, self, cx, hot)
    }
}

/// Tests per pixel with every object: the loop's, or with a bound two per
/// object at most.
fn brute(run: &CameraRun) -> u32 {
    run.tree.shapes.len() as u32
}

fn search_words(run: &CameraRun) -> &'static str {
    match run.scene.search {
        Search::BruteForce => "the ray tracer loop",
        _ => "RayHitSubTree",
    }
}

fn caption(run: &CameraRun, cx: &StepCtx<CameraRun>) -> String {
    let Some(&AabbStep::Pixel {
        pixel,
        hit,
        t,
        box_tests,
        shape_tests,
        bound_tests,
        ..
    }) = cx.step
    else {
        return String::new();
    };
    let deg = run.camera.angle(pixel).to_degrees();
    let seen = match run.hit_name(hit) {
        Some(n) => format!("sees {n} at t = {}", fmt_num(t)),
        None => "sees nothing".into(),
    };
    let mut tests = Vec::new();
    if bound_tests > 0 {
        tests.push(text::count(bound_tests as usize, "bound test"));
    }
    if run.scene.search != Search::BruteForce {
        tests.push(text::count(box_tests as usize, "box test"));
    }
    tests.push(text::count(shape_tests as usize, "shape test"));
    let mut s = format!(
        "Pixel {} of {}, at {:.1}°: {} {seen}, with {}",
        pixel + 1,
        run.camera.pixels,
        deg,
        search_words(run),
        tests.join(" and ")
    );
    if run.scene.search != Search::BruteForce {
        s.push_str(&format!(" (every object: {}).", brute(run)));
    } else {
        s.push('.');
    }
    if cx.is_last() {
        let total: u64 = cx.query_facts.pixels.iter().map(|p| p.3 as u64).sum();
        s.push_str(&format!(
            " Done: {total} tests in all; every object for every pixel: {}.",
            run.brute_force_shape_tests()
        ));
    }
    s
}

/// What every layer of a camera frame reads.
struct Frame<'a> {
    th: Theme,
    run: &'a CameraRun,
    cx: &'a StepCtx<'a, CameraRun>,
    /// The pixel this step renders.
    current: Option<u32>,
    /// What the current pixel's ray tested, traced again to show it.
    tested: Vec<AabbStep>,
}

/// The frame as layers: the panel with its counter, the legend and the
/// view; the shapes, the boxes the pixel's ray tested, the field of view
/// and the rays, the eye, the names; then the image, this pixel's tests,
/// the image so far and the pseudo-code.
fn draw(c: &mut Canvas, lay: &Layout, run: &CameraRun, cx: &StepCtx<CameraRun>, hot: Option<u32>) {
    let current = match cx.step {
        Some(&AabbStep::Pixel { pixel, .. }) => Some(pixel),
        _ => None,
    };
    let mut rec = Recorder::new();
    if let Some(p) = current {
        run.trace_pixel(p, &mut rec);
    }
    let f = Frame {
        th: c.theme.clone(),
        run,
        cx,
        current,
        tested: rec.steps,
    };
    let area = f.panel(c, lay);
    let polys = super::world_polys(cx.memo, &run.tree);
    let world = f.world(polys);
    let (view_r, lay) = f.legend(c, lay, area, world);
    let view = c.scene_view(world, view_r, 0.05);
    c.list.scene = Some(view.map());
    // Under the shapes' targets, which come after it and so win.
    c.list.targets.push((view_r, BACKGROUND));
    f.shapes(c, &view, polys, hot);
    f.tested_boxes(c, &view);
    f.rays(c, &view, view_r);
    f.eye(c, &view, view_r);
    // A name over a small object would hide it: the strip names them.
    for (node, poly) in polys {
        let q: Vec<Pt> = poly.iter().map(|&p| view.to_screen(p)).collect();
        c.label_inside(&q, run.tree.name(*node), 12.0, f.th.text, &view_r);
    }
    draw_image(c, &lay, run, cx, current);
    f.lists(c, &lay);
    layout::code(c, lay.code, "Pseudo-code: rendering", RENDER, current.map(|_| 2));
}

impl Frame<'_> {
    /// The scene panel, with the pixels done and the tests so far against
    /// testing every object each time on its title line.
    fn panel(&self, c: &mut Canvas, lay: &Layout) -> Rect {
        let (done, pixels) = (&self.cx.query_facts.pixels, self.run.camera.pixels);
        let total: u64 = done.iter().map(|p| p.3 as u64).sum();
        let every = brute(self.run) as u64 * done.len() as u64;
        let n = done.len();
        let forms = [
            format!("{n} of {pixels} pixels · {total} tests · every object each time: {every}"),
            format!("{n} of {pixels} pixels · {total} tests · brute force {every}"),
            format!("{n}/{pixels} pixels · {total} tests · brute {every}"),
        ];
        layout::counted_panel(c, lay.scene, "Scene (world frame)", &forms, self.cx.frames)
    }

    /// The objects and the eye (a unit square round a lone eye).
    fn world(&self, polys: &[(NodeId, Vec<DVec2>)]) -> Aabb {
        let eye = self.run.camera.eye.0;
        let world = polys
            .iter()
            .flat_map(|(_, p)| p.iter().copied())
            .fold(Aabb::EMPTY, |b, p| b.grown(p))
            .grown(eye);
        if world.size().max_element() <= 0.0 {
            Aabb::new(eye - DVec2::ONE, eye + DVec2::ONE)
        } else {
            world
        }
    }

    /// The legend beside or under the view (a panel too short for a legend
    /// and a view keeps the view); returns the view's area.
    fn legend(&self, c: &mut Canvas, lay: &Layout, area: Rect, world: Aabb) -> (Rect, Layout) {
        let th = &self.th;
        let rows: Vec<(Swatch, &str)> = vec![
            (Swatch::Line(Stroke::new(th.ray, 2.4), None), "this pixel's ray"),
            (
                Swatch::Line(Stroke::new(th.ray, 1.0).dashed(Dash::Dotted), None),
                "earlier pixels' rays",
            ),
            (Swatch::Line(Stroke::new(th.hit, 2.2), None), "a box it hits"),
            (
                Swatch::Line(Stroke::new(th.miss, 2.2).dashed(Dash::Dashed), None),
                "a box it misses",
            ),
            (
                Swatch::Line(Stroke::new(th.muted, 1.2).dashed(Dash::Long), None),
                "the field of view",
            ),
            (
                Swatch::Line(Stroke::new(th.ray, 1.6).dashed(Dash::Dashed), None),
                "where it looks",
            ),
        ];
        let has_boxes = self.tested.iter().any(|s| matches!(s, AabbStep::TestBox { .. }));
        let done = self.cx.query_facts.pixels.len();
        let present = || vec![self.current.is_some(), done > 1, has_boxes, has_boxes, true, true];
        let rows = if area.height() < 150.0 { Vec::new() } else { rows };
        legend::place_in(c, lay, area, rows, &present, world.size())
    }

    /// The shapes: those some pixel sees take their colour in the strip.
    fn shapes(&self, c: &mut Canvas, view: &View, polys: &[(NodeId, Vec<DVec2>)], hot: Option<u32>) {
        let th = &self.th;
        let seen: std::collections::HashSet<NodeId> = self.cx.query_facts.pixels.iter().filter_map(|p| p.1).collect();
        for (node, poly) in polys {
            let pts: Vec<Pt> = poly.iter().map(|&p| view.to_screen(p)).collect();
            let fill = if seen.contains(node) {
                th.tint(colour_of(self.run, *node, th), 0.7)
            } else {
                th.tint(th.ink, 0.15)
            };
            super::object(c, pts, fill, node.0, hot);
        }
    }

    /// The boxes the current ray tested, by their verdict.
    fn tested_boxes(&self, c: &mut Canvas, view: &View) {
        let (th, tree) = (&self.th, &self.run.tree);
        for s in &self.tested {
            let AabbStep::TestBox { node, frame, hit, .. } = *s else {
                continue;
            };
            let b = tree.boxes(node);
            let (bx, m) = match frame {
                BoxFrame::XfBb => (b.xf_bb, tree.parent_to_world(node)),
                BoxFrame::Bb => (b.bb, tree.to_world(node)),
            };
            if bx.is_empty() {
                continue;
            }
            let q: Vec<Pt> = bx
                .corners()
                .iter()
                .map(|&p| view.to_screen(m.transform_point2(p)))
                .collect();
            let st = if hit {
                Stroke::new(th.hit, 2.2)
            } else {
                Stroke::new(th.miss, 2.2).dashed(Dash::Dashed)
            };
            c.polyline(q, true, st);
        }
    }

    /// The field of view, and every ray so far (a few hundred earlier rays
    /// at most: more would be one blot).
    fn rays(&self, c: &mut Canvas, view: &View, view_r: Rect) {
        let (th, cam, done) = (&self.th, &self.run.camera, &self.cx.query_facts.pixels);
        let far = view.world.size().length() * 3.0;
        let eye = view.to_screen(cam.eye.0);
        let fov = cam.fov_deg.to_radians();
        let look = cam.look.0.y.atan2(cam.look.0.x);
        for a in [look + fov / 2.0, look - fov / 2.0] {
            let end = view.to_screen(cam.eye.0 + DVec2::from_angle(a) * far);
            let st = Stroke::new(th.muted, 1.2).dashed(Dash::Long);
            c.line(eye, clamp_to(eye, end, &view_r), st);
        }
        let every = done.len().div_ceil(MAX_RAYS).max(1);
        for (k, &(pixel, _, t, _)) in done.iter().enumerate() {
            if Some(pixel) != self.current && k % every != 0 {
                continue;
            }
            let ray = cam.ray(pixel);
            let end = if t.is_finite() { ray.at(t) } else { ray.at(far) };
            let (a, b) = (eye, view.to_screen(end));
            if Some(pixel) == self.current {
                c.arrow(a, clamp_to(a, b, &view_r), Stroke::new(th.ray, 2.4), 8.0);
                if t.is_finite() {
                    c.marker(Marker::Dot, b, 4.0, th.done);
                }
            } else {
                let st = Stroke::new(th.ray, 1.0).dashed(Dash::Dotted);
                c.line(a, clamp_to(a, b, &view_r), st);
            }
        }
    }

    /// The eye, and where it looks, as long as the app's handle for it is
    /// far.
    fn eye(&self, c: &mut Canvas, view: &View, view_r: Rect) {
        let (th, cam) = (&self.th, &self.run.camera);
        let eye = view.to_screen(cam.eye.0);
        let seen_world = Aabb::new(
            view.to_world(Pt::new(view_r.min.x, view_r.max.y)),
            view.to_world(Pt::new(view_r.max.x, view_r.min.y)),
        );
        let len = (seen_world.size().max_element() * 0.15).max(1e-6);
        let tip = view.to_screen(cam.eye.0 + cam.look.0.normalize_or_zero() * len);
        c.arrow(eye, tip, Stroke::new(th.ray, 1.6).dashed(Dash::Dashed), 7.0);
        c.label(&Canvas::spots_around(tip, 8.0), "look", 12.0, th.ray, &view_r);
        c.circle(eye, 7.0, Some(th.background), Some(Stroke::new(th.ray, 2.0)));
        c.circle(eye, 3.0, Some(th.ray), None);
        c.reserve(Rect::from_min_max(eye - Pt::splat(8.0), eye + Pt::splat(8.0)));
        c.label(&Canvas::spots_around(eye, 11.0), "eye", 13.0, th.ray, &view_r);
    }

    /// This pixel's counts, in the stack's place, and the image so far.
    fn lists(&self, c: &mut Canvas, lay: &Layout) {
        let run = self.run;
        let entries: Vec<Entry> = match self.cx.step {
            Some(&AabbStep::Pixel {
                box_tests,
                shape_tests,
                bound_tests,
                ..
            }) => {
                let mut e = Vec::new();
                if bound_tests > 0 {
                    e.push(("bound tests", bound_tests));
                }
                if run.scene.search != Search::BruteForce {
                    e.push(("box tests", box_tests));
                }
                e.push(("shape tests", shape_tests));
                e.push(("every object", brute(run)));
                e.into_iter()
                    .map(|(n, k)| Entry {
                        name: n.into(),
                        key: Some(k as f64),
                        code: None,
                    })
                    .collect()
            }
            _ => Vec::new(),
        };
        layout::stack(c, lay.stack, "This pixel's tests", "", &entries);
        let done = &self.cx.query_facts.pixels;
        // (Row k is pixel k, numbered from 1 as the captions count.)
        let item = |k: usize| run.hit_name(done[k].1).unwrap_or("-").to_string();
        let last = self.current.is_some();
        layout::output_lazy(c, lay.output, "Image so far", done.len(), &item, &|_| None, last);
    }
}

/// The colour of what a pixel sees: its shape's in the theme's cycle.
pub fn colour_of(run: &CameraRun, node: NodeId, th: &super::super::theme::Theme) -> crate::render::display::Rgba {
    let shape = run.tree.node(node).shape.map_or(0, |s| s.0 as usize);
    th.cycle[shape % th.cycle.len()]
}

/// The image as a strip of pixels, each the colour of what it sees, and
/// under it each pixel's tests as a bar, with the loop's line.
fn draw_image(c: &mut Canvas, lay: &Layout, run: &CameraRun, cx: &StepCtx<CameraRun>, current: Option<u32>) {
    let Some(r) = lay.tree else { return };
    let th = c.theme.clone();
    let area = layout::panel(c, r, "Image: a pixel per ray, left to right");
    let n = run.camera.pixels as usize;
    let done = &cx.query_facts.pixels;
    let w = area.width() / n as f32;
    let strip_h = (area.height() * 0.22).clamp(14.0, 40.0);
    let strip = Rect::new(area.min.x, area.min.y, area.width(), strip_h);
    c.rect(strip, Some(th.background), Some(Stroke::new(th.ink, 1.0)));
    for &(p, hit, ..) in done {
        let x = area.min.x + p as f32 * w;
        if let Some(h) = hit {
            c.rect(
                Rect::new(x, strip.min.y, w, strip_h),
                Some(colour_of(run, h, &th)),
                None,
            );
        }
    }
    // Names under runs of one object, where they fit.
    let mut k = 0;
    let mut label_y = strip.max.y + 2.0;
    while k < done.len() {
        let (p0, hit, ..) = done[k];
        let mut j = k;
        while j + 1 < done.len() && done[j + 1].1 == hit && done[j + 1].0 == done[j].0 + 1 {
            j += 1;
        }
        if let Some(name) = run.hit_name(hit) {
            let x0 = area.min.x + p0 as f32 * w;
            let run_w = (j - k + 1) as f32 * w;
            if text::width(Font::Sans, 11.0, name) + 2.0 <= run_w {
                c.text(
                    Pt::new(x0 + run_w / 2.0, label_y),
                    name,
                    11.0,
                    Anchor::TopCenter,
                    Font::Sans,
                    th.text,
                );
            }
        }
        k = j + 1;
    }
    label_y += 16.0;
    if let Some(p) = current {
        let x = area.min.x + p as f32 * w;
        c.rect(
            Rect::new(x, strip.min.y - 2.0, w.max(2.0), strip_h + 4.0),
            None,
            Some(Stroke::new(th.current, 2.0)),
        );
    }
    // The tests per pixel, against the loop's line.
    let words = format!("tests per pixel; dashed: every object ({})", brute(run));
    let lines = text::wrap(Font::Sans, 12.0, &words, area.width());
    for (i, l) in lines.iter().enumerate() {
        c.text(
            Pt::new(area.min.x, label_y + 4.0 + 16.0 * i as f32),
            l,
            12.0,
            Anchor::TopLeft,
            Font::Sans,
            th.muted,
        );
    }
    let bars_top = label_y + 10.0 + 16.0 * lines.len() as f32;
    let bars = Rect::from_min_max(Pt::new(area.min.x, bars_top), Pt::new(area.max.x, area.max.y - 4.0));
    if bars.height() < 16.0 {
        return;
    }
    let most = run
        .query
        .iter()
        .map(|s| match *s {
            AabbStep::Pixel {
                box_tests,
                shape_tests,
                bound_tests,
                ..
            } => box_tests + shape_tests + bound_tests,
            _ => 0,
        })
        .max()
        .unwrap_or(0)
        .max(brute(run))
        .max(1);
    let y_of = |k: u32| bars.max.y - bars.height() * k as f32 / most as f32;
    for &(p, _, _, tests) in done {
        let x = area.min.x + p as f32 * w;
        let col = if Some(p) == current { th.current } else { th.ink };
        let bar = Rect::from_min_max(Pt::new(x + w * 0.1, y_of(tests)), Pt::new(x + w * 0.9, bars.max.y));
        c.rect(bar, Some(col), None);
    }
    let y = y_of(brute(run));
    c.line(
        Pt::new(bars.min.x, y),
        Pt::new(bars.max.x, y),
        Stroke::new(th.miss, 1.6).dashed(Dash::Dashed),
    );
}
