//! Legends: a row per style a frame draws, its swatch and its words, in a
//! column beside a view or flowing in lines under it.

use super::canvas::{Canvas, Marker};
use super::display::{Anchor, Font, Pt, Rect, Rgba, Stroke};
use super::text;
use crate::geom::DVec2;

/// A legend row's swatch: a stroke with an optional marker, a fill, or a
/// marker alone.
pub enum Swatch {
    Line(Stroke, Option<Marker>),
    Fill(Rgba),
    Mark(Marker, Rgba),
    /// A small square cell: its fill and its outline.
    Cell(Option<Rgba>, Stroke),
    /// A disc of this radius: its fill and its ring.
    Disc(f32, Option<Rgba>, Stroke),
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
    let (mut x, mut y) = (0.0, 0.0);
    rows.iter()
        .map(|(_, s)| {
            let w = 34.0 + text::width(Font::Sans, 12.0, s) + 14.0;
            if x > 0.0 && x + w > width {
                (x, y) = (0.0, y + LEGEND_ROW);
            }
            let at = (x, y);
            x += w;
            at
        })
        .collect()
}

/// One legend entry: its swatch, and its words after it; `a` is the
/// swatch's left end, on the row's middle.
pub fn legend_row(c: &mut Canvas, a: Pt, sw: &Swatch, s: &str) {
    let th = c.theme.clone();
    match *sw {
        Swatch::Line(st, m) => {
            c.line(a, a + Pt::new(26.0, 0.0), st);
            if let Some(m) = m {
                c.marker(m, a + Pt::new(13.0, 0.0), 3.5, st.color);
            }
        }
        Swatch::Fill(f) => c.rect(Rect::new(a.x, a.y - 7.0, 26.0, 14.0), Some(f), None),
        Swatch::Mark(m, col) => c.marker(m, a + Pt::new(13.0, 0.0), 3.5, col),
        Swatch::Cell(fill, st) => c.rect(Rect::new(a.x + 5.0, a.y - 6.5, 16.0, 13.0), fill, Some(st)),
        Swatch::Disc(r, fill, st) => c.circle(a + Pt::new(13.0, 0.0), r, fill, Some(st)),
    }
    c.text(a + Pt::new(34.0, 0.0), s, 12.0, Anchor::CenterLeft, Font::Sans, th.text);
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
pub fn place(
    c: &mut Canvas,
    area: Rect,
    rows: Vec<(Swatch, &str)>,
    present: &dyn Fn() -> Vec<bool>,
    size: DVec2,
) -> Rect {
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
