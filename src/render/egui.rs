//! The egui backend: the same display list as the slides, painted in the
//! app's window. Coordinates are egui points, offset to the canvas.

use super::display::{Anchor, Dash, DisplayList, Font, Item, Pt, Rgba, Stroke};
use eframe::egui::{self, epaint, Align2, Color32, FontFamily, FontId, Pos2, Shape};

fn col(c: Rgba) -> Color32 {
    Color32::from_rgba_unmultiplied(c.0, c.1, c.2, c.3)
}

/// Solid segments and plain filled rectangles, in order, as one mesh.
///
/// A large scene is tens of thousands of them; egui tessellates each shape
/// through a general path, which costs far more than the few vertices each
/// needs. The batch writes those vertices itself, with the same one-pixel
/// feathered edge, and is flushed before any other shape so that the paint
/// order stays the list's order.
struct Batch {
    mesh: epaint::Mesh,
    /// One pixel, in points: the width of the feathered edge.
    feather: f32,
}

impl Batch {
    fn flush(&mut self, out: &mut Vec<Shape>) {
        if !self.mesh.is_empty() {
            out.push(Shape::mesh(std::mem::take(&mut self.mesh)));
        }
    }

    /// The segment from `a` to `b` as a strip of quads: `cross` is the row
    /// of vertices across it at each end, each (offset along the normal,
    /// colour).
    fn strip(&mut self, a: Pos2, b: Pos2, cross: &[(f32, Color32)]) {
        let d = b - a;
        let len = d.length();
        if len <= f32::EPSILON || !len.is_finite() {
            return;
        }
        let n = egui::vec2(-d.y, d.x) / len;
        let base = self.mesh.vertices.len() as u32;
        let k = cross.len() as u32;
        for p in [a, b] {
            for &(o, c) in cross {
                self.mesh.colored_vertex(p + n * o, c);
            }
        }
        for i in 0..k - 1 {
            let (p, q) = (base + i, base + k + i);
            self.mesh.add_triangle(p, p + 1, q);
            self.mesh.add_triangle(p + 1, q + 1, q);
        }
    }

    fn line(&mut self, a: Pos2, b: Pos2, width: f32, color: Color32) {
        let f = self.feather;
        let none = Color32::TRANSPARENT;
        if width <= f {
            // Thinner than a pixel: one pixel wide, and fainter.
            let c = color.gamma_multiply(width / f);
            self.strip(a, b, &[(-f, none), (0.0, c), (f, none)]);
        } else {
            let (i, o) = ((width - f) * 0.5, (width + f) * 0.5);
            self.strip(a, b, &[(-o, none), (-i, color), (i, color), (o, none)]);
        }
    }

    fn rect(&mut self, r: egui::Rect, color: Color32) {
        let h = self.feather * 0.5;
        let (inner, outer) = (r.shrink(h.min(r.width() * 0.5).min(r.height() * 0.5)), r.expand(h));
        let base = self.mesh.vertices.len() as u32;
        for (q, c) in [(inner, color), (outer, Color32::TRANSPARENT)] {
            for p in [q.left_top(), q.right_top(), q.right_bottom(), q.left_bottom()] {
                self.mesh.colored_vertex(p, c);
            }
        }
        self.mesh.add_triangle(base, base + 1, base + 2);
        self.mesh.add_triangle(base, base + 2, base + 3);
        for i in 0..4 {
            let j = (i + 1) % 4;
            let (a, b, c, d) = (base + i, base + j, base + 4 + j, base + 4 + i);
            self.mesh.add_triangle(a, b, c);
            self.mesh.add_triangle(a, c, d);
        }
    }
}

fn stroked(out: &mut Vec<Shape>, pts: &[Pos2], s: &Stroke) {
    let st = egui::Stroke::new(s.width, col(s.color));
    match s.dash.pattern(s.width) {
        None if pts.len() == 2 => out.push(Shape::line_segment([pts[0], pts[1]], st)),
        None => out.push(Shape::line(pts.to_vec(), st)),
        Some([on, off]) if s.dash != Dash::Dotted => out.extend(Shape::dashed_line(pts, st, on, off)),
        Some([on, off]) => out.extend(Shape::dotted_line(pts, st.color, on + off, s.width * 0.5)),
    }
}

fn is_convex(p: &[Pos2]) -> bool {
    let n = p.len();
    let mut sign = 0.0f32;
    for i in 0..n {
        let (a, b, c) = (p[i], p[(i + 1) % n], p[(i + 2) % n]);
        let z = (b - a).x * (c - b).y - (b - a).y * (c - b).x;
        if z.abs() > 1e-6 {
            if sign != 0.0 && z.signum() != sign {
                return false;
            }
            sign = z.signum();
        }
    }
    true
}

/// Ear clipping, for the fill of a simple polygon that is not convex.
fn triangulate(p: &[Pos2]) -> Vec<[usize; 3]> {
    let area: f32 = (0..p.len())
        .map(|i| {
            let (a, b) = (p[i], p[(i + 1) % p.len()]);
            a.x * b.y - b.x * a.y
        })
        .sum();
    let ccw = area > 0.0;
    let mut idx: Vec<usize> = (0..p.len()).collect();
    let mut tris = Vec::new();
    let cross = |a: Pos2, b: Pos2, c: Pos2| (b - a).x * (c - a).y - (b - a).y * (c - a).x;
    let mut guard = 0;
    while idx.len() > 3 && guard < 10_000 {
        guard += 1;
        let n = idx.len();
        let mut cut = None;
        for i in 0..n {
            let (ia, ib, ic) = (idx[(i + n - 1) % n], idx[i], idx[(i + 1) % n]);
            let z = cross(p[ia], p[ib], p[ic]);
            if (z > 0.0) != ccw || z == 0.0 {
                continue;
            }
            let inside = idx.iter().any(|&j| {
                j != ia && j != ib && j != ic && {
                    let (d1, d2, d3) = (
                        cross(p[ia], p[ib], p[j]),
                        cross(p[ib], p[ic], p[j]),
                        cross(p[ic], p[ia], p[j]),
                    );
                    (d1 > 0.0) == ccw && (d2 > 0.0) == ccw && (d3 > 0.0) == ccw
                }
            });
            if !inside {
                cut = Some(i);
                tris.push([ia, ib, ic]);
                break;
            }
        }
        match cut {
            Some(i) => {
                idx.remove(i);
            }
            None => break,
        }
    }
    if idx.len() == 3 {
        tris.push([idx[0], idx[1], idx[2]]);
    }
    tris
}

fn filled(out: &mut Vec<Shape>, pts: &[Pos2], fill: Color32) {
    if is_convex(pts) {
        out.push(Shape::convex_polygon(pts.to_vec(), fill, egui::Stroke::NONE));
    } else {
        let mut mesh = epaint::Mesh::default();
        for &q in pts {
            mesh.colored_vertex(q, fill);
        }
        for [a, b, c] in triangulate(pts) {
            mesh.add_triangle(a as u32, b as u32, c as u32);
        }
        out.push(Shape::mesh(mesh));
    }
}

fn align(a: Anchor) -> Align2 {
    match a {
        Anchor::TopLeft => Align2::LEFT_TOP,
        Anchor::TopCenter => Align2::CENTER_TOP,
        Anchor::TopRight => Align2::RIGHT_TOP,
        Anchor::CenterLeft => Align2::LEFT_CENTER,
        Anchor::Center => Align2::CENTER_CENTER,
        Anchor::CenterRight => Align2::RIGHT_CENTER,
    }
}

/// Paints the list with its top-left corner at `origin`.
pub fn paint(painter: &egui::Painter, list: &DisplayList, origin: Pos2) {
    let at = |p: Pt| origin + egui::vec2(p.x, p.y);
    let mut out: Vec<Shape> = Vec::with_capacity(list.items.len() + 1);
    out.push(Shape::rect_filled(
        egui::Rect::from_min_size(origin, egui::vec2(list.width as f32, list.height as f32)),
        0.0,
        col(list.background),
    ));
    let mut batch = Batch {
        mesh: epaint::Mesh::default(),
        feather: 1.0 / painter.pixels_per_point(),
    };
    // Room for every batched item at once, so that the mesh never regrows.
    let (mut verts, mut tris) = (0, 0);
    for it in &list.items {
        let (v, t) = match it {
            Item::Line { stroke, .. } if stroke.dash == Dash::Solid => (8, 6),
            Item::Rect {
                fill: Some(_),
                stroke: None,
                ..
            } => (8, 10),
            _ => (0, 0),
        };
        verts += v;
        tris += t;
    }
    batch.mesh.reserve_vertices(verts);
    batch.mesh.reserve_triangles(tris);
    for it in &list.items {
        match it {
            Item::Line { a, b, stroke } if stroke.dash == Dash::Solid => {
                batch.line(at(*a), at(*b), stroke.width, col(stroke.color));
                continue;
            }
            Item::Rect {
                rect,
                fill: Some(f),
                stroke: None,
            } => {
                batch.rect(egui::Rect::from_min_max(at(rect.min), at(rect.max)), col(*f));
                continue;
            }
            _ => batch.flush(&mut out),
        }
        match it {
            Item::Line { a, b, stroke } => stroked(&mut out, &[at(*a), at(*b)], stroke),
            Item::Polyline { points, closed, stroke } => {
                let mut pts: Vec<Pos2> = points.iter().map(|&p| at(p)).collect();
                if *closed {
                    pts.push(pts[0]);
                }
                stroked(&mut out, &pts, stroke);
            }
            Item::Polygon { points, fill, stroke } => {
                let pts: Vec<Pos2> = points.iter().map(|&p| at(p)).collect();
                filled(&mut out, &pts, col(*fill));
                if let Some(s) = stroke {
                    let mut closed = pts.clone();
                    closed.push(pts[0]);
                    stroked(&mut out, &closed, s);
                }
            }
            Item::Rect { rect, fill, stroke } => {
                let r = egui::Rect::from_min_max(at(rect.min), at(rect.max));
                if let Some(f) = fill {
                    out.push(Shape::rect_filled(r, 0.0, col(*f)));
                }
                if let Some(s) = stroke {
                    let pts = [
                        r.left_top(),
                        r.right_top(),
                        r.right_bottom(),
                        r.left_bottom(),
                        r.left_top(),
                    ];
                    stroked(&mut out, &pts, s);
                }
            }
            Item::Circle {
                center,
                radius,
                fill,
                stroke,
            } => {
                if let Some(f) = fill {
                    out.push(Shape::circle_filled(at(*center), *radius, col(*f)));
                }
                if let Some(s) = stroke {
                    if s.dash == Dash::Solid {
                        out.push(Shape::circle_stroke(
                            at(*center),
                            *radius,
                            egui::Stroke::new(s.width, col(s.color)),
                        ));
                    } else {
                        let n = 48;
                        let pts: Vec<Pos2> = (0..=n)
                            .map(|k| {
                                let a = k as f32 / n as f32 * std::f32::consts::TAU;
                                at(*center + Pt::new(a.cos(), a.sin()) * *radius)
                            })
                            .collect();
                        stroked(&mut out, &pts, s);
                    }
                }
            }
            Item::Arrow { a, b, stroke, head } => {
                let (tip, l, r, base) = super::skia::arrow_head(*a, *b, *head);
                stroked(&mut out, &[at(*a), at(base)], stroke);
                out.push(Shape::convex_polygon(
                    vec![at(tip), at(l), at(r)],
                    col(stroke.color),
                    egui::Stroke::NONE,
                ));
            }
            Item::Text(t) => {
                let family = match t.font {
                    Font::Sans => FontFamily::Proportional,
                    Font::Mono => FontFamily::Monospace,
                };
                let galley = painter.layout_no_wrap(t.text.clone(), FontId::new(t.size, family), col(t.color));
                let rect = align(t.anchor).anchor_size(at(t.pos), galley.size());
                out.push(Shape::galley(rect.min, galley, col(t.color)));
            }
        }
    }
    batch.flush(&mut out);
    painter.extend(out);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::display::{Rect, Text};

    /// The shapes egui is given for `list`, painted at the origin.
    fn shapes(list: &DisplayList) -> Vec<Shape> {
        let ctx = egui::Context::default();
        let input = egui::RawInput {
            screen_rect: Some(egui::Rect::from_min_size(Pos2::ZERO, egui::vec2(200.0, 100.0))),
            ..Default::default()
        };
        let mut out = ctx.run_ui(input, |ui| paint(ui.painter(), list, Pos2::ZERO));
        // The font atlas it made is not uploaded anywhere here; say so, or
        // a debug build's epaint objects to the dropped delta.
        out.textures_delta.clear();
        out.shapes.into_iter().map(|c| c.shape).collect()
    }

    fn mesh(s: &Shape) -> &epaint::Mesh {
        match s {
            Shape::Mesh(m) => m,
            other => panic!("expected a mesh, got {other:?}"),
        }
    }

    #[test]
    fn batched_lines_and_rects_keep_the_lists_order_and_their_extent() {
        let ink = Rgba::rgb(10, 20, 30);
        let mut list = DisplayList::new(200, 100, Rgba::rgb(255, 255, 255));
        let line = |a: Pt, b: Pt, w: f32| Item::Line {
            a,
            b,
            stroke: Stroke::new(ink, w),
        };
        list.items.push(line(Pt::new(10.0, 10.0), Pt::new(60.0, 10.0), 3.0));
        list.items.push(line(Pt::new(10.0, 20.0), Pt::new(10.0, 70.0), 0.5));
        list.items.push(Item::Text(Text {
            pos: Pt::new(100.0, 50.0),
            text: "over the lines".into(),
            size: 13.0,
            anchor: Anchor::Center,
            font: Font::Sans,
            color: ink,
        }));
        list.items.push(Item::Rect {
            rect: Rect::new(120.0, 60.0, 30.0, 20.0),
            fill: Some(ink),
            stroke: None,
        });
        // A zero-length line draws nothing, and does not break the batch.
        list.items.push(line(Pt::new(5.0, 5.0), Pt::new(5.0, 5.0), 2.0));
        let s = shapes(&list);
        // Background, the two lines as one mesh, the text, the rectangle.
        assert_eq!(s.len(), 4, "{s:?}");
        assert!(matches!(s[2], Shape::Text(_)));
        let (lines, rect) = (mesh(&s[1]), mesh(&s[3]));
        assert!(lines.is_valid() && rect.is_valid());
        // A thick line: 4 vertices across each end; a thin one: 3.
        assert_eq!(lines.vertices.len(), 8 + 6);
        // The thick line spans its width plus one pixel of feathering.
        let ys: Vec<f32> = lines.vertices[..8].iter().map(|v| v.pos.y).collect();
        let (lo, hi) = (
            ys.iter().cloned().fold(f32::MAX, f32::min),
            ys.iter().cloned().fold(f32::MIN, f32::max),
        );
        assert!((lo - 8.0).abs() < 1e-4 && (hi - 12.0).abs() < 1e-4, "{lo}..{hi}");
        // Its core is opaque ink; its outer edge is transparent.
        assert!(lines.vertices[..8].iter().any(|v| v.color == col(ink)));
        assert!(lines.vertices[..8].iter().any(|v| v.color == Color32::TRANSPARENT));
        // The thin line is one pixel wide and fainter.
        let thin = lines.vertices[9].color;
        assert!(thin.a() < 255 && thin.a() > 0, "{thin:?}");
        // The rectangle: an opaque inside and a feathered border, its outer
        // edge half a pixel outside.
        let xs: Vec<f32> = rect.vertices.iter().map(|v| v.pos.x).collect();
        let (lo, hi) = (
            xs.iter().cloned().fold(f32::MAX, f32::min),
            xs.iter().cloned().fold(f32::MIN, f32::max),
        );
        assert!((lo - 119.5).abs() < 1e-4 && (hi - 150.5).abs() < 1e-4, "{lo}..{hi}");
        assert_eq!(rect.indices.len(), 3 * 10);
    }
}
