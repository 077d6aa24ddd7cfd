//! The egui backend: the same display list as the slides, painted in the
//! app's window. Coordinates are egui points, offset to the canvas.

use super::display::{Anchor, Dash, DisplayList, Font, Item, Pt, Rgba, Stroke};
use eframe::egui::{self, epaint, Align2, Color32, FontFamily, FontId, Pos2, Shape};

fn col(c: Rgba) -> Color32 {
    Color32::from_rgba_unmultiplied(c.0, c.1, c.2, c.3)
}

fn stroked(out: &mut Vec<Shape>, pts: &[Pos2], s: &Stroke) {
    let st = egui::Stroke::new(s.width, col(s.color));
    match s.dash.pattern(s.width) {
        // A segment tessellates as one quad, cheaper than a path.
        None if pts.len() == 2 => out.push(Shape::line_segment([pts[0], pts[1]], st)),
        None => out.push(Shape::line(pts.to_vec(), st)),
        Some([on, off]) if s.dash == Dash::Dashed => out.extend(Shape::dashed_line(pts, st, on, off)),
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
    for it in &list.items {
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
    painter.extend(out);
}
