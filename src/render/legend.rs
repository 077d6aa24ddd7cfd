//! Legends: a row per style a frame draws, its swatch and its words, in a
//! column beside a view, flowing in lines under it, under a tree (its
//! nodes' looks) or along the eye's strip. Every legend row of every
//! structure is drawn here, by [`row`].

use super::canvas::{Canvas, Marker};
use super::display::{Anchor, Font, Pt, Rect, Rgba, Stroke};
use super::layout::Layout;
use super::text;
use super::tree::Look;
use crate::geom::DVec2;

/// A legend row's swatch: a stroke with an optional marker, a fill, or a
/// marker alone.
#[derive(Clone, Copy, Debug)]
pub enum Swatch {
    Line(Stroke, Option<Marker>),
    Fill(Rgba),
    Mark(Marker, Rgba),
    /// A small square cell: its fill and its outline.
    Cell(Option<Rgba>, Stroke),
    /// A disc of this radius: its fill and its ring.
    Disc(f32, Option<Rgba>, Stroke),
    /// A tree's node: its fill, its ring and its marker.
    Node(Rgba, Stroke, Option<(Marker, Rgba)>),
    /// A span of the eye's strip: its fill and its edge.
    Bar(Rgba, Stroke),
    /// The strip's hatching, where a span is reached again.
    Hatch(Rgba),
}

impl From<Look> for Swatch {
    fn from(l: Look) -> Swatch {
        Swatch::Node(l.fill, l.ring, l.marker)
    }
}

/// How a legend's rows are set: the room before the words (the swatch's),
/// the words' size, and whether they are muted (beside a tree or the strip,
/// where the legend is a side note).
#[derive(Clone, Copy)]
struct Metrics {
    swatch: f32,
    size: f32,
    muted: bool,
}

/// A scene's legend.
const SCENE: Metrics = Metrics {
    swatch: 34.0,
    size: 12.0,
    muted: false,
};
/// The legend of a tree's node looks.
const NODES: Metrics = Metrics {
    swatch: 18.0,
    size: 12.0,
    muted: true,
};
/// The eye strip's legend.
const STRIP: Metrics = Metrics {
    swatch: 22.0,
    size: 11.0,
    muted: true,
};

impl Metrics {
    /// An entry's width in a row: its swatch, its words and a gap.
    fn width(self, s: &str) -> f32 {
        self.swatch + text::width(Font::Sans, self.size, s) + 14.0
    }
}

/// A legend row's height where it flows under the view.
pub const LEGEND_ROW: f32 = 20.0;

/// The legend: one row per style the frame draws.
pub fn legend(c: &mut Canvas, r: &Rect, rows: &[(Swatch, &str)]) {
    for (i, (sw, s)) in rows.iter().enumerate() {
        let y = r.min.y + 8.0 + i as f32 * 22.0;
        // A panel too short for every row keeps those that fit.
        if y + 8.0 > r.max.y {
            return;
        }
        legend_row(c, Pt::new(r.min.x, y), sw, s);
    }
}

/// Where each entry of a legend that flows in lines `width` wide goes,
/// relative to its top left.
pub fn flow_legend(rows: &[(Swatch, &str)], width: f32) -> Vec<(f32, f32)> {
    flow(rows, width, SCENE)
}

fn flow(rows: &[(Swatch, &str)], width: f32, m: Metrics) -> Vec<(f32, f32)> {
    let (mut x, mut y) = (0.0, 0.0);
    rows.iter()
        .map(|(_, s)| {
            let w = m.width(s);
            if x > 0.0 && x + w > width {
                (x, y) = (0.0, y + LEGEND_ROW);
            }
            let at = (x, y);
            x += w;
            at
        })
        .collect()
}

/// One scene legend entry: its swatch, and its words after it; `a` is the
/// swatch's left end, on the row's middle.
pub fn legend_row(c: &mut Canvas, a: Pt, sw: &Swatch, s: &str) {
    row(c, a, sw, s, SCENE);
}

/// Any legend's entry, set as `m` says.
fn row(c: &mut Canvas, a: Pt, sw: &Swatch, s: &str, m: Metrics) {
    let th = c.theme.clone();
    match *sw {
        Swatch::Line(st, mk) => {
            c.line(a, a + Pt::new(26.0, 0.0), st);
            if let Some(mk) = mk {
                c.marker(mk, a + Pt::new(13.0, 0.0), 3.5, st.color);
            }
        }
        Swatch::Fill(f) => c.rect(Rect::new(a.x, a.y - 7.0, 26.0, 14.0), Some(f), None),
        Swatch::Mark(mk, col) => c.marker(mk, a + Pt::new(13.0, 0.0), 3.5, col),
        Swatch::Cell(fill, st) => c.rect(Rect::new(a.x + 5.0, a.y - 6.5, 16.0, 13.0), fill, Some(st)),
        Swatch::Disc(r, fill, st) => c.circle(a + Pt::new(13.0, 0.0), r, fill, Some(st)),
        Swatch::Node(fill, ring, mk) => {
            let p = a + Pt::new(7.0, 0.0);
            c.circle(p, 6.0, Some(fill), Some(ring));
            if let Some((mk, col)) = mk {
                c.marker(mk, p, 2.7, col);
            }
        }
        Swatch::Bar(fill, edge) => c.rect(Rect::new(a.x, a.y - 5.0, 16.0, 10.0), Some(fill), Some(edge)),
        Swatch::Hatch(col) => {
            for k in 0..4 {
                let tx = a.x + 3.0 + k as f32 * 3.5;
                c.line(Pt::new(tx, a.y - 2.5), Pt::new(tx, a.y + 2.5), Stroke::new(col, 1.0));
            }
        }
    }
    let col = if m.muted { th.muted } else { th.text };
    c.text(
        a + Pt::new(m.swatch, 0.0),
        s,
        m.size,
        Anchor::CenterLeft,
        Font::Sans,
        col,
    );
}

/// A legend of a tree's node looks along the bottom of `area`, in rows
/// that fit its width; returns the area left above it for the tree.
pub fn nodes(c: &mut Canvas, area: Rect, entries: &[(Look, &str)]) -> Rect {
    let rows: Vec<(Swatch, &str)> = entries.iter().map(|&(l, s)| (Swatch::from(l), s)).collect();
    let at = flow(&rows, area.width(), NODES);
    let lines = at.last().map_or(1, |&(_, y)| (y / LEGEND_ROW).round() as usize + 1);
    let top = area.max.y - lines as f32 * LEGEND_ROW;
    for (&(x, y), (sw, s)) in at.iter().zip(&rows) {
        row(c, Pt::new(area.min.x + x, top + y + LEGEND_ROW / 2.0), sw, s, NODES);
    }
    Rect::from_min_max(area.min, Pt::new(area.max.x, top - 4.0))
}

/// The eye strip's legend: one line in `r`, in the first of `choices` that
/// fits its width (long words, then short ones), or the last.
pub fn strip_row(c: &mut Canvas, r: Rect, choices: &[&[(Swatch, &str)]]) {
    let fits = |rows: &[(Swatch, &str)]| {
        rows.iter()
            .map(|(_, s)| 36.0 + text::width(Font::Sans, STRIP.size, s))
            .sum::<f32>()
            <= r.width()
    };
    let Some(rows) = choices.iter().find(|rows| fits(rows)).or(choices.last()) else {
        return;
    };
    let y = r.center().y;
    let mut x = r.min.x;
    for (sw, s) in rows.iter() {
        row(c, Pt::new(x, y), sw, s, STRIP);
        x += STRIP.width(s);
    }
}

/// The height of a legend flowed in lines `width` wide.
pub fn flow_height(rows: &[(Swatch, &str)], width: f32) -> f32 {
    flow_legend(rows, width)
        .last()
        .map_or(0.0, |&(_, y)| y + LEGEND_ROW + 4.0)
}

/// Draws a flowed legend with its top left at `origin`.
pub fn draw_flow(c: &mut Canvas, origin: Pt, width: f32, rows: &[(Swatch, &str)]) {
    for (&(x, y), (sw, label)) in flow_legend(rows, width).iter().zip(rows) {
        legend_row(c, origin + Pt::new(x, y + LEGEND_ROW / 2.0), sw, label);
    }
}

/// A legend beside or under a view of a world `size` across, in `area`:
/// a column on the right where that leaves the view at the larger scale
/// (a wide panel), else lines along the bottom. Returns the view's area.
///
/// Where the whole legend would shrink the view below `KEEP` of the scale
/// it has without one (a projector's short panel), only the rows `present`
/// in this frame are shown (asked only then: it may cost a pass over the
/// scene).
fn place(c: &mut Canvas, area: Rect, rows: Vec<(Swatch, &str)>, present: &dyn Fn() -> Vec<bool>, size: DVec2) -> Rect {
    const KEEP: f64 = 0.7;
    let size = size.max(DVec2::splat(1e-12));
    let scale = |r: &Rect| (r.width() as f64 / size.x).min(r.height() as f64 / size.y);
    let (view, drawn) = arrange(&rows, area, &scale);
    if scale(&view) >= KEEP * scale(&area) {
        drawn.draw(c, &rows);
        return view;
    }
    let rows: Vec<(Swatch, &str)> = rows
        .into_iter()
        .zip(present())
        .filter(|(_, p)| *p)
        .map(|(r, _)| r)
        .collect();
    let (view, drawn) = arrange(&rows, area, &scale);
    drawn.draw(c, &rows);
    view
}

/// A legend beside or under a view, or in a key beside the scene: on a
/// screen as [`place`] lays it out, in a hall as [`place_held`] does with
/// the one legend the lesson shows. Returns the view's area and the layout
/// the frame's other panels are drawn in.
pub fn place_in(
    c: &mut Canvas,
    lay: &Layout,
    area: Rect,
    rows: Vec<(Swatch, &str)>,
    present: &dyn Fn() -> Vec<bool>,
    size: DVec2,
) -> (Rect, Layout) {
    if c.hall {
        place_held(c, lay, area, std::slice::from_ref(&rows), &rows, size)
    } else {
        (place(c, area, rows, present, size), *lay)
    }
}

/// As [`place`], for a hall, where the view keeps its place and scale from
/// the first frame to the last. The legend's room is laid out once for its
/// lesson, for the most demanding of the legends its frames can show
/// (`sets`; where one would not fit in the room laid out for another, the
/// room holds them all), and this frame's `rows` are drawn in it. The room
/// is beside or under the view in `area`, or, where that leaves the view
/// much smaller, a key under the panel beside the scene (which is then that
/// much shorter, on every frame). Returns the view's area and the layout
/// the frame's other panels are drawn in.
pub fn place_held(
    c: &mut Canvas,
    lay: &Layout,
    area: Rect,
    sets: &[Vec<(Swatch, &str)>],
    rows: &[(Swatch, &str)],
    size: DVec2,
) -> (Rect, Layout) {
    // A hall's legend in its short words.
    fn short<'s>(set: &[(Swatch, &'s str)]) -> Vec<(Swatch, &'s str)> {
        set.iter().map(|&(sw, s)| (sw, hall_words(s))).collect()
    }
    let sets: Vec<Vec<(Swatch, &str)>> = sets.iter().map(|s| short(s)).collect();
    let rows = short(rows);
    let (sets, rows) = (sets.as_slice(), rows.as_slice());
    let size = size.max(DVec2::splat(1e-12));
    let scale = |r: &Rect| (r.width() as f64 / size.x).min(r.height() as f64 / size.y);
    let holds = |(_, p): &(Rect, Placed), set: &[(Swatch, &str)]| {
        set.is_empty() || flow_height(set, p.width) <= area.max.y - p.origin.y + 0.5
    };
    let worst = sets
        .iter()
        .map(|set| arrange(set, area, &scale))
        .min_by(|a, b| scale(&a.0).total_cmp(&scale(&b.0)));
    let (view, drawn) = match worst {
        Some(w) if sets.iter().all(|s| holds(&w, s)) && holds(&w, rows) => w,
        _ => {
            let mut all: Vec<(Swatch, &str)> = Vec::new();
            for &(sw, s) in sets.iter().flatten().chain(rows) {
                if !all.iter().any(|&(_, t)| t == s) {
                    all.push((sw, s));
                }
            }
            arrange(&all, area, &scale)
        }
    };
    if let Some((key, lay)) = key_beside(lay, sets, rows).filter(|_| scale(&area) > 1.2 * scale(&view)) {
        let th = c.theme.clone();
        c.rect(key, Some(th.panel), Some(Stroke::new(th.panel_edge, 1.0)));
        draw_flow(c, key.min + Pt::new(8.0, 6.0), key.width() - 16.0, rows);
        return (area, lay);
    }
    drawn.draw(c, rows);
    (view, *lay)
}

/// A legend row's words as a hall's slide gives them: short enough that a
/// legend packs two or three to a line under the view, and the picture
/// keeps the panel. A row this table does not know keeps its own words.
fn hall_words(s: &str) -> &str {
    match s {
        "the ray hits the box" => "hit",
        "misses: skip inside" => "missed: skip",
        "past the closest hit" => "past the closest",
        "not tested yet" => "not tested",
        "BB, in its own frame" => "BB, own frame",
        "closest hit so far" => "closest so far",
        "xfBB of the step's node" => "step's xfBB",
        "t in the x slab" => "t in x slab",
        "t in the y slab" => "t in y slab",
        "the group being split" => "group",
        "a shape's centroid" => "centroid",
        "the median line" => "median",
        "lower half: left child" => "lower: left",
        "upper half: right child" => "upper: right",
        "an earlier split" => "earlier split",
        "(1) re-fit the points" => "(1) re-fit",
        "(2) transform the box" => "(2) transform",
        "a box fitted" => "fitted",
        "this pixel's ray" => "this ray",
        "earlier pixels' rays" => "earlier rays",
        "a box it hits" => "hit",
        "a box it misses" => "missed",
        "the field of view" => "field of view",
        "where it looks" => "looks",
        "box of A, the pair's first" => "box of A",
        "box of B, its second" => "box of B",
        "an object's box" => "a box",
        "a pair found to collide" => "collide",
        "listed in this cell" => "in this cell",
        "overlaps: look inside" => "look inside",
        "no overlap: skip" => "skip",
        "the query rectangle" => "query",
        "the query point q" => "q",
        "the step's cell" => "step's cell",
        "a point in it" => "in the cell",
        "the step's square" => "step's square",
        "a leaf: one colour" => "leaf",
        other => other,
    }
}

/// A key under the lowest panel beside the scene, as tall as the longest
/// legend needs, and the layout with that panel shortened to make room;
/// none where the panel would keep less than 40% of its height.
fn key_beside(lay: &Layout, sets: &[Vec<(Swatch, &str)>], rows: &[(Swatch, &str)]) -> Option<(Rect, Layout)> {
    let mut out = *lay;
    let slot = [&mut out.stack, &mut out.output, &mut out.tree, &mut out.code]
        .into_iter()
        .filter(|p| p.is_some())
        .max_by(|a, b| a.unwrap().max.y.total_cmp(&b.unwrap().max.y))?;
    let p = slot.unwrap();
    let need = sets
        .iter()
        .map(Vec::as_slice)
        .chain([rows])
        .map(|set| flow_height(set, p.width() - 16.0))
        .fold(0.0, f32::max)
        + 10.0;
    const GAP: f32 = 6.0;
    if p.height() - need - GAP < p.height() * 0.4 {
        return None;
    }
    let key = Rect::from_min_max(Pt::new(p.min.x, p.max.y - need), p.max);
    *slot = Some(Rect::from_min_max(p.min, Pt::new(p.max.x, key.min.y - GAP)));
    Some((key, out))
}

/// Where a legend goes: its top left and the width it flows in.
struct Placed {
    origin: Pt,
    width: f32,
}

impl Placed {
    fn draw(&self, c: &mut Canvas, rows: &[(Swatch, &str)]) {
        draw_flow(c, self.origin, self.width, rows);
    }
}

/// Lays a legend out beside or under the view; returns the view's area.
fn arrange(rows: &[(Swatch, &str)], area: Rect, scale: &dyn Fn(&Rect) -> f64) -> (Rect, Placed) {
    if rows.is_empty() {
        return (
            area,
            Placed {
                origin: area.min,
                width: 0.0,
            },
        );
    }
    let under_h = flow_height(rows, area.width());
    let under = Rect::from_min_max(area.min, Pt::new(area.max.x, area.max.y - under_h));
    // The column: one entry wide, or as many wider as its height needs.
    let widest = rows
        .iter()
        .map(|(_, s)| 34.0 + text::width(Font::Sans, 12.0, s) + 14.0)
        .fold(0.0, f32::max);
    let col_w = (1..=3)
        .map(|k| widest * k as f32)
        .find(|&w| flow_height(rows, w) <= area.height())
        .unwrap_or(f32::INFINITY);
    let beside = Rect::from_min_max(area.min, Pt::new(area.max.x - col_w - 8.0, area.max.y));
    if col_w <= area.width() * 0.6 && scale(&beside) > scale(&under) {
        let origin = Pt::new(beside.max.x + 8.0, area.min.y);
        (beside, Placed { origin, width: col_w })
    } else {
        let origin = Pt::new(area.min.x, under.max.y);
        (
            under,
            Placed {
                origin,
                width: area.width(),
            },
        )
    }
}
