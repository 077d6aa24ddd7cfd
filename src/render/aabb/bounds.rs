//! The ray tracer loop with bounding shapes: each object's circle or box in
//! the scene, marked as the ray hits or misses it, and, in the tree's place,
//! circle against box side by side: their areas and their tests so far.

use super::super::canvas::{Canvas, Marker, View};
use super::super::display::{Anchor, Dash, Font, Pt, Rect, Rgba, Stroke};
use super::super::layout::{self, fmt_num, Layout};
use super::super::legend::Swatch;
use super::super::source::StepCtx;
use super::super::text;
use super::super::theme::Theme;
use super::caption::other;
use crate::aabb::{AabbStep, Bound, NodeId, ShapeBound};
use crate::run::AabbRun;
use crate::trace::Mark;

/// How a bound is drawn: by what the loop found.
#[derive(Clone, Copy, PartialEq)]
enum State {
    Untested,
    Missed,
    Hit,
    /// Hit, but its object was missed.
    FalsePositive,
}

fn stroke(th: &Theme, s: State) -> Stroke {
    match s {
        State::Untested => Stroke::new(th.ink, 1.2).dashed(Dash::Dotted),
        State::Missed => Stroke::new(th.miss, 1.8).dashed(Dash::Dashed),
        State::Hit => Stroke::new(th.hit, 2.2),
        State::FalsePositive => Stroke::new(th.hit, 2.2).dashed(Dash::Long),
    }
}

fn fp_fill(th: &Theme) -> Rgba {
    th.tint(th.back, 0.3)
}

/// What the bounds draw, for the legend (short: it sits in a column
/// as narrow as its widest row).
pub(super) fn rows(th: &Theme, bound: Bound) -> Vec<(Swatch, &'static str)> {
    let (not_yet, hit, miss, fp) = (
        "not tested yet",
        "the ray hits it",
        "missed: skip object",
        "hit, object missed",
    );
    let other_one = match bound {
        Bound::Box => "its circle, to compare",
        _ => "its box, to compare",
    };
    vec![
        (Swatch::Line(stroke(th, State::Untested), None), not_yet),
        (Swatch::Line(stroke(th, State::Hit), None), hit),
        (Swatch::Line(stroke(th, State::Missed), None), miss),
        (Swatch::Cell(Some(fp_fill(th)), stroke(th, State::FalsePositive)), fp),
        (
            Swatch::Line(Stroke::new(th.current, 1.4).dashed(Dash::Dashed), None),
            other_one,
        ),
        (
            Swatch::Line(Stroke::new(th.done, 1.0), Some(Marker::Diamond)),
            "closest hit so far",
        ),
    ]
}

/// Each object's bound state in this frame, by object.
fn states(run: &AabbRun, cx: &StepCtx<AabbRun>) -> Vec<State> {
    let mut out = vec![State::Untested; run.tree.shapes.len()];
    for &(node, hit) in cx.query_facts.bounds() {
        let Some(id) = run.tree.node(node).shape else { continue };
        out[id.0 as usize] = match (hit, cx.query.mark(node.0)) {
            (false, _) => State::Missed,
            (true, Mark::Miss) => State::FalsePositive,
            (true, _) => State::Hit,
        };
    }
    out
}

/// The world box a bound covers.
pub(super) fn extent(b: &ShapeBound, bound: Bound) -> crate::geom::Aabb {
    match bound {
        Bound::Circle => {
            let r = crate::geom::DVec2::splat(b.circle.radius);
            crate::geom::Aabb::new(b.circle.center - r, b.circle.center + r)
        }
        _ => b.bx,
    }
}

fn outline(b: Bound, sb: &ShapeBound, view: &View) -> Vec<Pt> {
    match b {
        Bound::Circle => {
            // A polygon fine enough to look round at any size.
            let r = sb.circle.radius * view.scale;
            let n = ((r * 0.8) as usize).clamp(24, 256);
            (0..n)
                .map(|k| {
                    let a = std::f64::consts::TAU * k as f64 / n as f64;
                    let p = sb.circle.center + sb.circle.radius * crate::geom::DVec2::new(a.cos(), a.sin());
                    view.to_screen(p)
                })
                .collect()
        }
        _ => sb.bx.corners().iter().map(|&p| view.to_screen(p)).collect(),
    }
}

/// Every object's bound, under the shapes: a false positive shaded, and the
/// step's object's other bound dashed beside its own.
pub(super) fn draw(c: &mut Canvas, view: &View, run: &AabbRun, cx: &StepCtx<AabbRun>, step_node: Option<NodeId>) {
    let th = c.theme.clone();
    let bound = run.scene.bound;
    let st = states(run, cx);
    for (i, sb) in run.bounds.iter().enumerate() {
        let q = outline(bound, sb, view);
        if st[i] == State::FalsePositive {
            c.polygon(q.clone(), fp_fill(&th), None);
        }
        c.polyline(q, true, stroke(&th, st[i]));
    }
    let cur = step_node.and_then(|n| run.tree.node(n).shape);
    if let Some(sb) = cur.and_then(|id| run.bounds.get(id.0 as usize)) {
        let q = outline(other(bound), sb, view);
        c.polyline(q, true, Stroke::new(th.current, 1.4).dashed(Dash::Dashed));
    }
}

/// The table's numbers in this frame, by column (no bound, circle, box):
/// the total area, the bound tests and object tests so far, and the false
/// positives so far.
pub struct Table {
    pub area: [f64; 3],
    pub bound_tests: [usize; 3],
    pub object_tests: [usize; 3],
    pub false_positives: [usize; 3],
    /// Objects whose bound has been tested so far.
    pub reached: usize,
}

pub fn table(run: &AabbRun, cx: &StepCtx<AabbRun>) -> Table {
    let b = cx.query_facts.bounds().len();
    // At a bound's own test, its object has not been tested yet.
    let k = if matches!(cx.step, Some(AabbStep::TestBound { .. })) {
        b.saturating_sub(1)
    } else {
        b
    };
    let t = run.bound_tally.get(k).copied().unwrap_or_default();
    let sum = |f: &dyn Fn(&ShapeBound) -> f64| run.bounds.iter().map(f).sum::<f64>();
    Table {
        area: [sum(&|s| s.area), sum(&|s| s.circle.area()), sum(&|s| s.bx.area())],
        bound_tests: [0, b, b],
        object_tests: [b, t[0] as usize, t[2] as usize],
        false_positives: [0, t[1] as usize, t[3] as usize],
        reached: b,
    }
}

/// A row of the table: its name, and its value without a bound, with the
/// circle and with the box.
type Row = (&'static str, [String; 3]);

const HEADS: [&str; 3] = ["no bound", "circle", "box"];
const SIZE: f32 = 13.0;

/// The table's rows; `compact`, a narrow panel's: short names, one
/// decimal, and only the counts that change.
fn table_rows(t: &Table, cur: Option<&ShapeBound>, compact: bool) -> Vec<Row> {
    let num = |x: f64| if compact { format!("{x:.1}") } else { fmt_num(x) };
    let ratio = |a: f64| {
        if t.area[0] > 0.0 {
            format!("{}x", num(a / t.area[0]))
        } else {
            "-".into()
        }
    };
    let counts = |v: [usize; 3]| v.map(|x| x.to_string());
    let mut rows = vec![(
        if compact { "area" } else { "total area" },
        [num(t.area[0]), num(t.area[1]), num(t.area[2])],
    )];
    if !compact {
        rows.push(("  over the objects'", ["1x".into(), ratio(t.area[1]), ratio(t.area[2])]));
    }
    if let Some(sb) = cur.filter(|_| !compact) {
        rows.push((
            "this object's",
            [num(sb.area), num(sb.circle.area()), num(sb.bx.area())],
        ));
    }
    rows.push((if compact { "bounds" } else { "bound tests" }, counts(t.bound_tests)));
    rows.push((if compact { "objects" } else { "object tests" }, counts(t.object_tests)));
    let fp = &t.false_positives;
    rows.push((
        if compact { "false pos." } else { "false positives" },
        ["-".into(), fp[1].to_string(), fp[2].to_string()],
    ));
    rows
}

/// The width of the rows' names.
fn label_width(rows: &[Row]) -> f32 {
    rows.iter()
        .map(|(l, _)| text::width(Font::Sans, SIZE, l))
        .fold(0.0f32, f32::max)
        + 10.0
}

/// Whether `rows` fit `w` in the columns `cols`, each as wide as the widest.
fn fits(rows: &[Row], cols: &[usize], w: f32) -> bool {
    let need = |i: usize| {
        rows.iter()
            .map(|(_, c)| text::width(Font::Mono, SIZE, &c[i]))
            .fold(text::width(Font::Sans, SIZE, HEADS[i]), f32::max)
            + 12.0
    };
    label_width(rows) + cols.iter().map(|&i| need(i)).fold(0.0f32, f32::max) * cols.len() as f32 <= w
}

/// Circle against box, in the tree's place. A panel too narrow for the
/// whole table (a projector's) keeps the two bounds' columns with short
/// row names.
pub(super) fn draw_table(c: &mut Canvas, lay: &Layout, run: &AabbRun, cx: &StepCtx<AabbRun>) {
    let Some(r) = lay.tree else { return };
    let t = table(run, cx);
    let cur = cx
        .step
        .and_then(crate::trace::TraceStep::item)
        .and_then(|c| run.tree.node(NodeId(c)).shape)
        .and_then(|id| run.bounds.get(id.0 as usize));
    let full = table_rows(&t, cur, false);
    let inner_w = r.width() - 16.0;
    let (title, rows, cols) = if fits(&full, &[0, 1, 2], inner_w) {
        ("Bounding shapes: circle against box", full, vec![0, 1, 2])
    } else if fits(&full, &[1, 2], inner_w) {
        ("Bounding shapes: circle against box", full, vec![1, 2])
    } else {
        ("Circle against box", table_rows(&t, cur, true), vec![1, 2])
    };
    let area = layout::panel(c, r, title);
    let so_far = format!("so far: {} of {} objects", t.reached, run.tree.shapes.len());
    let muted = c.theme.muted;
    c.text(area.min, &so_far, 12.0, Anchor::TopLeft, Font::Sans, muted);
    let own = match run.scene.bound {
        Bound::Circle => 1,
        _ => 2,
    };
    draw_rows(c, area, &rows, &cols, own);
}

/// The table's heads and rows in `area`, under its "so far" line: every
/// row, closer together in a short panel, never one left out (the false
/// positives are the point of the lesson); the lesson's own column `own`
/// framed.
fn draw_rows(c: &mut Canvas, area: Rect, rows: &[Row], cols: &[usize], own: usize) {
    let th = c.theme.clone();
    let lw = label_width(rows);
    let col_w = ((area.width() - lw) / cols.len() as f32).max(1.0);
    let line = text::line_height(Font::Mono, SIZE) + 1.0;
    let row_h = (area.height() / (rows.len() as f32 + 2.0)).clamp(line, 22.0);
    let head_y = area.min.y + row_h;
    let right = |slot: usize| area.min.x + lw + col_w * (slot as f32 + 1.0) - 6.0;
    let colour = |i: usize| if i == own { th.current } else { th.text };
    for (slot, &i) in cols.iter().enumerate() {
        c.text(
            Pt::new(right(slot), head_y),
            HEADS[i],
            SIZE,
            Anchor::TopRight,
            Font::Sans,
            colour(i),
        );
    }
    let mut shown = 0;
    for (k, (label, cells)) in rows.iter().enumerate() {
        let y = head_y + row_h * (k as f32 + 1.0);
        if y + row_h > area.max.y + 8.0 {
            break;
        }
        shown += 1;
        c.text(
            Pt::new(area.min.x, y),
            label,
            SIZE,
            Anchor::TopLeft,
            Font::Sans,
            th.text,
        );
        for (slot, &i) in cols.iter().enumerate() {
            c.text(
                Pt::new(right(slot), y),
                &cells[i],
                SIZE,
                Anchor::TopRight,
                Font::Mono,
                colour(i),
            );
        }
    }
    let Some(slot) = cols.iter().position(|&i| i == own) else {
        return;
    };
    let x0 = area.min.x + lw + col_w * slot as f32;
    let frame = Rect::from_min_max(
        Pt::new(x0, head_y - 3.0),
        Pt::new(x0 + col_w, head_y + row_h * (shown as f32 + 1.0) - 3.0),
    );
    c.rect(frame, None, Some(Stroke::new(th.current, 1.4)));
}
