//! Drawing helpers over a [`DisplayList`]: shapes with the theme's styles,
//! markers, and labels placed so that no two texts overlap.

use super::display::{Anchor, DisplayList, Font, Item, Pt, Rect, Rgba, Stroke, Text};
use super::text;
use super::theme::Theme;
use crate::geom::{Aabb, DVec2};

/// A marker drawn on a tested item, so that the outcome does not depend on
/// colour alone.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Marker {
    /// A filled dot: passed, or found.
    Dot,
    /// A cross: failed.
    Cross,
    /// A ring: looked at.
    Ring,
    /// A diamond: the answer (the closest hit).
    Diamond,
}

/// The boxes of the texts placed so far, bucketed on a coarse grid so that a
/// frame with thousands of labels places each in constant time.
#[derive(Default)]
struct Placed {
    boxes: Vec<Rect>,
    buckets: std::collections::HashMap<(i32, i32), Vec<u32>>,
}

const BUCKET: f32 = 48.0;

impl Placed {
    fn cells(r: &Rect) -> impl Iterator<Item = (i32, i32)> {
        let (x0, y0) = ((r.min.x / BUCKET).floor() as i32, (r.min.y / BUCKET).floor() as i32);
        let (x1, y1) = ((r.max.x / BUCKET).floor() as i32, (r.max.y / BUCKET).floor() as i32);
        (x0..=x1).flat_map(move |x| (y0..=y1).map(move |y| (x, y)))
    }

    fn push(&mut self, r: Rect) {
        let i = self.boxes.len() as u32;
        self.boxes.push(r);
        for c in Self::cells(&r) {
            self.buckets.entry(c).or_default().push(i);
        }
    }

    fn is_free(&self, r: &Rect) -> bool {
        Self::cells(r).all(|c| {
            self.buckets
                .get(&c)
                .is_none_or(|v| v.iter().all(|&i| !self.boxes[i as usize].overlaps(r)))
        })
    }
}

/// A display list being drawn, with the theme and the boxes of the texts
/// placed so far.
pub struct Canvas<'t> {
    pub list: DisplayList,
    pub theme: &'t Theme,
    /// The hovered item, highlighted wherever it appears.
    pub hot: Option<u32>,
    /// The scene view's world box, if pinned (see [`Canvas::scene_view`]).
    pub pin: Option<Aabb>,
    /// Drawn for a hall (the projector): a panel's title keeps to one line.
    pub hall: bool,
    /// The words of the frame's caption: an element it names is labelled
    /// before the rest, and listed as not labelled where it cannot be.
    pub named: std::collections::HashSet<String>,
    /// The named elements whose label found no room, in order.
    pub unlabelled: Vec<String>,
    placed: Placed,
}

impl<'t> Canvas<'t> {
    pub fn new(width: u32, height: u32, theme: &'t Theme) -> Self {
        Canvas {
            list: DisplayList::new(width, height, theme.background),
            theme,
            hot: None,
            pin: None,
            hall: false,
            named: Default::default(),
            unlabelled: Vec::new(),
            placed: Placed::default(),
        }
    }

    /// The scene's view: `world` fitted into `screen` with a `margin`, or
    /// the pinned world box exactly.
    pub fn scene_view(&self, world: Aabb, screen: Rect, margin: f64) -> View {
        match self.pin {
            Some(w) => View::fit(w, screen, 0.0),
            None => View::fit(world, screen, margin),
        }
    }

    pub fn line(&mut self, a: Pt, b: Pt, stroke: Stroke) {
        self.list.push(Item::Line { a, b, stroke });
    }

    pub fn polyline(&mut self, points: Vec<Pt>, closed: bool, stroke: Stroke) {
        if points.len() >= 2 {
            self.list.push(Item::Polyline { points, closed, stroke });
        }
    }

    pub fn polygon(&mut self, points: Vec<Pt>, fill: Rgba, stroke: Option<Stroke>) {
        if points.len() >= 3 {
            self.list.push(Item::Polygon { points, fill, stroke });
        }
    }

    pub fn rect(&mut self, rect: Rect, fill: Option<Rgba>, stroke: Option<Stroke>) {
        self.list.push(Item::Rect { rect, fill, stroke });
    }

    pub fn circle(&mut self, center: Pt, radius: f32, fill: Option<Rgba>, stroke: Option<Stroke>) {
        self.list.push(Item::Circle {
            center,
            radius,
            fill,
            stroke,
        });
    }

    pub fn arrow(&mut self, a: Pt, b: Pt, stroke: Stroke, head: f32) {
        if a.distance(b) > 1e-3 {
            self.list.push(Item::Arrow { a, b, stroke, head });
        }
    }

    pub fn marker(&mut self, m: Marker, p: Pt, r: f32, color: Rgba) {
        let bg = self.theme.background;
        match m {
            Marker::Dot => self.circle(p, r, Some(color), Some(Stroke::new(bg, 1.0))),
            Marker::Ring => self.circle(p, r, None, Some(Stroke::new(color, 1.6))),
            Marker::Cross => {
                let d = r * 0.8;
                for (a, b) in [(Pt::new(-d, -d), Pt::new(d, d)), (Pt::new(-d, d), Pt::new(d, -d))] {
                    self.line(p + a, p + b, Stroke::new(bg, 4.0));
                    self.line(p + a, p + b, Stroke::new(color, 2.2));
                }
            }
            Marker::Diamond => {
                let pts = vec![
                    p + Pt::new(0.0, -r * 1.3),
                    p + Pt::new(r * 1.3, 0.0),
                    p + Pt::new(0.0, r * 1.3),
                    p + Pt::new(-r * 1.3, 0.0),
                ];
                self.polygon(pts, color, Some(Stroke::new(bg, 1.2)));
            }
        }
    }

    /// Whether a box is free of every text placed so far.
    pub fn is_free(&self, r: &Rect) -> bool {
        self.placed.is_free(r)
    }

    /// Reserves a box so that no label is placed over it.
    pub fn reserve(&mut self, r: Rect) {
        self.placed.push(r);
    }

    /// Text at a fixed place. The layout guarantees it is free; it is
    /// recorded so that labels keep away from it.
    pub fn text(&mut self, pos: Pt, s: &str, size: f32, anchor: Anchor, font: Font, color: Rgba) -> Rect {
        let t = Text {
            pos,
            text: s.to_string(),
            size,
            anchor,
            font,
            color,
        };
        let r = text::text_box(&t);
        self.placed.push(r);
        self.list.push(Item::Text(t));
        r
    }

    /// As [`Canvas::text`], recording `keep_off` instead of the text's box.
    fn text_reserving(&mut self, pos: Pt, s: &str, size: f32, anchor: Anchor, color: Rgba, keep_off: Rect) {
        self.placed.push(keep_off);
        self.list.push(Item::Text(Text {
            pos,
            text: s.to_string(),
            size,
            anchor,
            font: Font::Sans,
            color,
        }));
    }

    /// A label at the first of `spots` where it fits inside `within` and
    /// overlaps no text placed so far, on a backing that keeps it readable
    /// over lines. Returns where it went, or `None` if it fits nowhere.
    pub fn label(&mut self, spots: &[(Pt, Anchor)], s: &str, size: f32, color: Rgba, within: &Rect) -> Option<Rect> {
        let m = text::measure(Font::Sans, size, s);
        for &(pos, anchor) in spots {
            let (fx, fy) = anchor.fractions();
            let r = Rect::new(pos.x - fx * m.x, pos.y - fy * m.y, m.x, m.y);
            let padded = r.inset(-1.5);
            if within.encloses(&padded) && self.is_free(&padded) {
                self.rect(padded, Some(self.theme.background.alpha(215)), None);
                self.text_reserving(pos, s, size, anchor, color, padded);
                return Some(r);
            }
        }
        None
    }

    /// Whether the frame's caption names `name`.
    pub fn is_named(&self, name: &str) -> bool {
        self.named.contains(name)
    }

    /// As [`Canvas::label`], for the element `name` (whose label `s` may
    /// say more, "E (3)"): a named element whose label finds no room is
    /// listed as not labelled.
    pub fn label_for(
        &mut self,
        name: &str,
        spots: &[(Pt, Anchor)],
        s: &str,
        size: f32,
        color: Rgba,
        within: &Rect,
    ) -> Option<Rect> {
        let r = self.label(spots, s, size, color, within);
        if r.is_none() && self.is_named(name) && !self.unlabelled.iter().any(|u| u == name) {
            self.unlabelled.push(name.to_string());
        }
        r
    }

    /// Names a polygon (its points on the screen) at its centre, or near
    /// it, only where the name fits inside: over a small shape a name would
    /// hide it. A shape the caption names is labelled beside it instead.
    pub fn label_inside(&mut self, poly: &[Pt], name: &str, size: f32, color: Rgba, within: &Rect) {
        let Some(&first) = poly.first() else { return };
        let (lo, hi) = poly.iter().fold((first, first), |(a, b), &p| (a.min(p), b.max(p)));
        let cen = poly.iter().fold(Pt::ZERO, |a, &p| a + p) / poly.len() as f32;
        if hi.x - lo.x < text::width(Font::Sans, size, name) + 4.0 || hi.y - lo.y < 16.0 {
            if self.is_named(name) {
                let d = ((hi - lo).length() / 2.0).max(6.0);
                self.label_for(name, &Canvas::spots_around(cen, d), name, size, color, within);
            }
            return;
        }
        let mut spots = vec![(cen, Anchor::Center)];
        spots.extend(Canvas::spots_around(cen, 10.0));
        self.label_for(name, &spots, name, size, color, within);
    }

    /// The named elements that found no room, in a line of their own in a
    /// free corner of the view: "not labelled: G+, D-".
    pub fn list_unlabelled(&mut self, view: Rect) {
        if self.unlabelled.is_empty() {
            return;
        }
        let s = format!("not labelled: {}", self.unlabelled.join(", "));
        let m = 3.0;
        let h = text::line_height(Font::Sans, 11.0);
        // Up from the bottom corners, then down from the top ones, a few
        // pixels at a time, to the first place that is free.
        let spots: Vec<(Pt, Anchor)> = (0..40)
            .flat_map(|k| {
                let (up, down) = (view.max.y - m - h - 4.0 * k as f32, view.min.y + m + 4.0 * k as f32);
                [
                    (Pt::new(view.min.x + m, up), Anchor::TopLeft),
                    (Pt::new(view.max.x - m, up), Anchor::TopRight),
                    (Pt::new(view.min.x + m, down), Anchor::TopLeft),
                    (Pt::new(view.max.x - m, down), Anchor::TopRight),
                ]
            })
            .collect();
        let color = self.theme.text;
        if self.label(&spots, &s, 11.0, color, &view.inset(-2.0)).is_none() {
            let (p, a) = spots[0];
            self.text(p, &s, 11.0, a, Font::Sans, color);
        }
    }

    /// The closest hit so far on a ray: a diamond at `p`, kept clear, and
    /// its t beside it.
    pub fn closest_hit(&mut self, p: Pt, t: f64, within: &Rect) {
        let (done, color) = (self.theme.done, self.theme.text);
        self.marker(Marker::Diamond, p, 5.5, done);
        self.reserve(Rect::from_min_max(p - Pt::splat(7.0), p + Pt::splat(7.0)));
        let s = format!("closest, t = {}", super::layout::fmt_num(t));
        self.label(&Canvas::spots_around(p, 10.0), &s, 12.0, color, within);
    }

    /// A scene's counter lines at the top of `r`, wrapped to its width;
    /// returns `r` below them.
    pub fn counter(&mut self, r: Rect, s: &str) -> Rect {
        let color = self.theme.text;
        let lines = text::wrap(Font::Sans, 13.0, s, r.width());
        for (i, l) in lines.iter().enumerate() {
            self.text(
                r.min + Pt::new(0.0, 18.0 * i as f32),
                l,
                13.0,
                Anchor::TopLeft,
                Font::Sans,
                color,
            );
        }
        Rect::from_min_max(
            Pt::new(r.min.x, r.min.y + 18.0 * lines.len().max(1) as f32 + 4.0),
            r.max,
        )
    }

    /// The eight spots around a point, nearest first, for [`Canvas::label`].
    pub fn spots_around(p: Pt, d: f32) -> [(Pt, Anchor); 8] {
        let k = d * 0.75;
        [
            (p + Pt::new(d, 0.0), Anchor::CenterLeft),
            (p + Pt::new(0.0, -d), Anchor::TopCenter),
            (p + Pt::new(-d, 0.0), Anchor::CenterRight),
            (p + Pt::new(0.0, d), Anchor::TopCenter),
            (p + Pt::new(k, -k), Anchor::CenterLeft),
            (p + Pt::new(-k, -k), Anchor::CenterRight),
            (p + Pt::new(k, k), Anchor::CenterLeft),
            (p + Pt::new(-k, k), Anchor::CenterRight),
        ]
        .map(|(q, a)| {
            // TopCenter above a point means the box ends at the spot.
            if a == Anchor::TopCenter && q.y < p.y {
                (q - Pt::new(0.0, text::line_height(Font::Sans, 12.0)), a)
            } else {
                (q, a)
            }
        })
    }

    pub fn finish(self) -> DisplayList {
        self.list
    }
}

/// World to screen: a uniform scale that fits a world box into a screen
/// rectangle, centred, with y pointing up in the world.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct View {
    pub world: Aabb,
    pub screen: Rect,
    pub scale: f64,
    offset: DVec2,
}

impl View {
    /// Fits `world` (grown by `margin` of its size) into `screen`.
    pub fn fit(world: Aabb, screen: Rect, margin: f64) -> View {
        let mut w = if world.is_empty() {
            Aabb::new(DVec2::new(-1.0, -1.0), DVec2::new(1.0, 1.0))
        } else {
            world
        };
        let size = (w.max - w.min).max(DVec2::splat(1e-9));
        let pad = size.max_element() * margin;
        w.min -= DVec2::splat(pad);
        w.max += DVec2::splat(pad);
        let size = w.max - w.min;
        let scale = (screen.width() as f64 / size.x).min(screen.height() as f64 / size.y);
        let c = (w.min + w.max) * 0.5;
        let sc = screen.center();
        let mut v = View {
            world: w,
            screen,
            scale,
            offset: DVec2::new(sc.x as f64 - c.x * scale, sc.y as f64 + c.y * scale),
        };
        // The world box seen: the whole screen rectangle.
        let a = v.to_world(Pt::new(screen.min.x, screen.max.y));
        let b = v.to_world(Pt::new(screen.max.x, screen.min.y));
        v.world = Aabb::new(a, b);
        v
    }

    /// The map for [`DisplayList::scene`].
    pub fn map(&self) -> super::display::SceneMap {
        super::display::SceneMap {
            scale: self.scale,
            offset: [self.offset.x, self.offset.y],
            area: self.screen,
        }
    }

    pub fn to_screen(&self, p: DVec2) -> Pt {
        Pt::new(
            (self.offset.x + p.x * self.scale) as f32,
            (self.offset.y - p.y * self.scale) as f32,
        )
    }

    pub fn to_world(&self, p: Pt) -> DVec2 {
        DVec2::new(
            (p.x as f64 - self.offset.x) / self.scale,
            (self.offset.y - p.y as f64) / self.scale,
        )
    }

    pub fn rect(&self, b: &Aabb) -> Rect {
        let a = self.to_screen(b.min);
        let c = self.to_screen(b.max);
        Rect::from_min_max(Pt::new(a.x, c.y), Pt::new(c.x, a.y))
    }
}

/// A screen area in square patches, each holding the rank of the most
/// telling mark in it (0: none). Marks too many or too small to draw one by
/// one (a dense point cloud, fragments under a pixel) are drawn as one
/// rectangle per run of like patches along a row: a few hundred
/// rectangles, not hundreds of thousands of shapes.
pub struct Patches {
    area: Rect,
    size: f32,
    cols: usize,
    rows: usize,
    rank: Vec<u8>,
}

impl Patches {
    pub fn new(area: Rect, size: f32) -> Patches {
        let cols = (area.width() / size).ceil().max(1.0) as usize;
        let rows = (area.height() / size).ceil().max(1.0) as usize;
        Patches {
            area,
            size,
            cols,
            rows,
            rank: vec![0; cols * rows],
        }
    }

    /// Marks the patch under `p` (screen coordinates) with `rank`, if that
    /// outranks what it holds.
    pub fn mark(&mut self, p: Pt, rank: u8) {
        let q = p - self.area.min;
        if !(q.x >= 0.0 && q.y >= 0.0) {
            return;
        }
        let (x, y) = ((q.x / self.size) as usize, (q.y / self.size) as usize);
        if x < self.cols && y < self.rows {
            let cell = &mut self.rank[y * self.cols + x];
            *cell = (*cell).max(rank);
        }
    }

    /// Marks every patch the segment from `a` to `b` passes through.
    pub fn mark_line(&mut self, a: Pt, b: Pt, rank: u8) {
        let steps = ((b - a).length() / (self.size * 0.5)).ceil().clamp(1.0, 4096.0) as usize;
        for k in 0..=steps {
            self.mark(a + (b - a) * (k as f32 / steps as f32), rank);
        }
    }

    /// Draws each run of like, marked patches in the colour of its rank.
    pub fn draw(&self, c: &mut Canvas, color: impl Fn(u8) -> Rgba) {
        for (y, row) in self.rank.chunks(self.cols).enumerate() {
            let mut x = 0;
            while x < self.cols {
                let rank = row[x];
                let run = row[x..].iter().take_while(|&&r| r == rank).count();
                if rank != 0 {
                    let min = self.area.min + Pt::new(x as f32 * self.size, y as f32 * self.size);
                    let size = Pt::new(run as f32 * self.size, self.size);
                    c.rect(Rect::from_min_max(min, min + size), Some(color(rank)), None);
                }
                x += run;
            }
        }
    }
}

/// Where the segment from `a` (inside `r`) towards `b` leaves `r`, or `b`
/// if it does not: a ray drawn to the edge of its view.
pub fn clamp_to(a: Pt, b: Pt, r: &Rect) -> Pt {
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

/// The part of polygon `pts` inside `r` (Sutherland–Hodgman): a band that
/// runs off the view is drawn only in it.
pub fn clip_polygon(pts: &[Pt], r: &Rect) -> Vec<Pt> {
    let mut out = pts.to_vec();
    // Each edge of r: a point is inside when `f(p) >= 0`.
    let edges: [&dyn Fn(Pt) -> f32; 4] = [&|p| p.x - r.min.x, &|p| r.max.x - p.x, &|p| p.y - r.min.y, &|p| {
        r.max.y - p.y
    }];
    for f in edges {
        let input = std::mem::take(&mut out);
        for (i, &a) in input.iter().enumerate() {
            let b = input[(i + 1) % input.len()];
            let (fa, fb) = (f(a), f(b));
            if fa >= 0.0 {
                out.push(a);
            }
            if (fa >= 0.0) != (fb >= 0.0) {
                out.push(a + (b - a) * (fa / (fa - fb)));
            }
        }
        if out.is_empty() {
            break;
        }
    }
    out
}

#[cfg(test)]
mod clip_tests {
    use super::*;

    /// A band across a rectangle keeps only its part inside, with the
    /// band's area there (the shoelace formula).
    #[test]
    fn a_polygon_is_clipped_to_the_rectangle() {
        let r = Rect::new(0.0, 0.0, 10.0, 10.0);
        let band = [
            Pt::new(3.0, -50.0),
            Pt::new(5.0, -50.0),
            Pt::new(5.0, 60.0),
            Pt::new(3.0, 60.0),
        ];
        let c = clip_polygon(&band, &r);
        let area: f32 = (0..c.len())
            .map(|i| c[i].perp_dot(c[(i + 1) % c.len()]))
            .sum::<f32>()
            .abs()
            / 2.0;
        assert!((area - 20.0).abs() < 1e-3, "{area}");
        assert!(clip_polygon(&band.map(|p| p + Pt::new(40.0, 0.0)), &r).is_empty());
    }
}
