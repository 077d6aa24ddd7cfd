//! The SVG backend: a display list as a vector file that stays sharp on a
//! projector. Text stays text, in the same fonts by name.

use super::display::{Anchor, Dash, DisplayList, Font, Item, Pt, Rgba, Stroke};
use super::skia::arrow_head;
use super::text;
use std::fmt::Write;

fn n(x: f32) -> String {
    // Two decimals, without trailing zeros: small files, stable bytes.
    let s = format!("{:.2}", x);
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.to_string()
    }
}

fn color_attr(name: &str, c: Rgba) -> String {
    if c.3 == 255 {
        format!(r#" {name}="{}""#, c.hex())
    } else {
        format!(r#" {name}="{}" {name}-opacity="{}""#, c.hex(), n(c.3 as f32 / 255.0))
    }
}

fn stroke_attrs(s: &Stroke) -> String {
    let mut a = color_attr("stroke", s.color);
    let _ = write!(a, r#" stroke-width="{}""#, n(s.width));
    if let Some([on, off]) = s.dash.pattern(s.width) {
        let _ = write!(a, r#" stroke-dasharray="{} {}""#, n(on), n(off));
    }
    if s.dash == Dash::Dotted {
        a.push_str(r#" stroke-linecap="round""#);
    }
    a
}

fn fill_stroke(fill: Option<Rgba>, stroke: Option<&Stroke>) -> String {
    let mut a = match fill {
        Some(f) => color_attr("fill", f),
        None => r#" fill="none""#.to_string(),
    };
    if let Some(s) = stroke {
        a.push_str(&stroke_attrs(s));
    }
    a
}

fn points(ps: &[Pt]) -> String {
    ps.iter()
        .map(|p| format!("{},{}", n(p.x), n(p.y)))
        .collect::<Vec<_>>()
        .join(" ")
}

fn escape(s: &str) -> String {
    // XML 1.0 has no place for other control characters, even escaped.
    s.replace(|c: char| c.is_control() && !matches!(c, '\t' | '\n' | '\r'), "\u{FFFD}")
        .replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The list as an SVG document.
pub fn render(list: &DisplayList) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}">"#,
        w = list.width,
        h = list.height
    );
    let _ = writeln!(
        o,
        r#"<rect width="{}" height="{}"{}/>"#,
        list.width,
        list.height,
        color_attr("fill", list.background)
    );
    for it in &list.items {
        match it {
            Item::Line { a, b, stroke } => {
                let _ = writeln!(
                    o,
                    r#"<line x1="{}" y1="{}" x2="{}" y2="{}"{}/>"#,
                    n(a.x),
                    n(a.y),
                    n(b.x),
                    n(b.y),
                    stroke_attrs(stroke)
                );
            }
            Item::Polyline {
                points: ps,
                closed,
                stroke,
            } => {
                let tag = if *closed { "polygon" } else { "polyline" };
                let _ = writeln!(
                    o,
                    r#"<{tag} points="{}"{}/>"#,
                    points(ps),
                    fill_stroke(None, Some(stroke))
                );
            }
            Item::Polygon {
                points: ps,
                fill,
                stroke,
            } => {
                let _ = writeln!(
                    o,
                    r#"<polygon points="{}"{}/>"#,
                    points(ps),
                    fill_stroke(Some(*fill), stroke.as_ref())
                );
            }
            Item::Rect { rect, fill, stroke } => {
                let _ = writeln!(
                    o,
                    r#"<rect x="{}" y="{}" width="{}" height="{}"{}/>"#,
                    n(rect.min.x),
                    n(rect.min.y),
                    n(rect.width()),
                    n(rect.height()),
                    fill_stroke(*fill, stroke.as_ref())
                );
            }
            Item::Circle {
                center,
                radius,
                fill,
                stroke,
            } => {
                let _ = writeln!(
                    o,
                    r#"<circle cx="{}" cy="{}" r="{}"{}/>"#,
                    n(center.x),
                    n(center.y),
                    n(*radius),
                    fill_stroke(*fill, stroke.as_ref())
                );
            }
            Item::Arrow { a, b, stroke, head } => {
                let (tip, l, r, base) = arrow_head(*a, *b, *head);
                let _ = writeln!(
                    o,
                    r#"<line x1="{}" y1="{}" x2="{}" y2="{}"{}/>"#,
                    n(a.x),
                    n(a.y),
                    n(base.x),
                    n(base.y),
                    stroke_attrs(stroke)
                );
                let _ = writeln!(
                    o,
                    r#"<polygon points="{}"{}/>"#,
                    points(&[tip, l, r]),
                    color_attr("fill", stroke.color)
                );
            }
            Item::Text(t) => {
                // Place by the box text layout measured, with the baseline
                // from the font, so SVG and PNG agree.
                let b = text::text_box(t);
                let base = b.min.y + text::line_height(t.font, t.size) * ascent_share(t.font);
                let (x, anchor) = match t.anchor {
                    Anchor::TopLeft | Anchor::CenterLeft => (b.min.x, "start"),
                    Anchor::TopCenter | Anchor::Center => (b.center().x, "middle"),
                    Anchor::TopRight | Anchor::CenterRight => (b.max.x, "end"),
                };
                let family = match (t.font, list.heavy) {
                    (Font::Sans, false) => "Ubuntu, 'Ubuntu Light', 'DejaVu Sans', sans-serif\" font-weight=\"300",
                    (Font::Sans, true) => "Ubuntu, 'DejaVu Sans', sans-serif\" font-weight=\"500",
                    (Font::Mono, _) => "Hack, 'DejaVu Sans Mono', monospace",
                };
                let _ = writeln!(
                    o,
                    r#"<text x="{}" y="{}" font-family="{family}" font-size="{}" text-anchor="{anchor}"{}>{}</text>"#,
                    n(x),
                    n(base),
                    n(t.size),
                    color_attr("fill", t.color),
                    escape(&t.text)
                );
            }
        }
    }
    o.push_str("</svg>\n");
    o
}

/// The ascent as a share of the line height.
fn ascent_share(f: Font) -> f32 {
    text::ascent(f, 100.0) / text::line_height(f, 100.0)
}
