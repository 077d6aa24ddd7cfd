//! The SVG backend: a display list as a vector file that stays sharp on a
//! projector and looks the same in every viewer. Text is drawn with the
//! frames' own glyph outlines, each glyph defined once (a subset of the
//! fonts, carried in the file), and kept as invisible text over them for
//! search, selection and copy.

use super::display::{Dash, DisplayList, Font, Item, Pt, Rgba, Stroke, Text};
use super::skia::arrow_head;
use super::text::{self, Face, Seg};
use std::collections::BTreeSet;
use std::fmt::Write;

/// `x` with up to `places` decimals, without trailing zeros: small files,
/// stable bytes.
fn decimals(x: f32, places: usize) -> String {
    let s = format!("{:.*}", places, x);
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.to_string()
    }
}

/// Two decimals, for coordinates.
fn n(x: f32) -> String {
    decimals(x, 2)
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

/// Text as XML takes it: the five characters that mark up escaped, and
/// the control characters XML 1.0 has no place for replaced.
pub fn escape(s: &str) -> String {
    // XML 1.0 has no place for other control characters, even escaped.
    s.replace(|c: char| c.is_control() && !matches!(c, '\t' | '\n' | '\r'), "\u{FFFD}")
        .replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Six decimals, for glyph scales.
fn fine(x: f32) -> String {
    decimals(x, 6)
}

/// Glyph outlines are defined in this many units to the em, whatever their
/// font's own: one scale then places every glyph of a text.
const UNITS: f32 = 2048.0;

/// The glyphs a document's text uses: each becomes one `<path>` in its
/// `<defs>`, drawn by `<use>` wherever it appears. One set can serve many
/// frames (an HTML deck defines each glyph once for all of them).
#[derive(Clone, Debug, Default)]
pub struct Glyphs {
    used: BTreeSet<(Face, u16)>,
}

fn glyph_id(face: Face, id: u16) -> String {
    format!("{}{id}", if face == Face::Ubuntu { "u" } else { "h" })
}

impl Glyphs {
    fn note(&mut self, face: Face, id: u16) -> String {
        self.used.insert((face, id));
        glyph_id(face, id)
    }

    pub fn is_empty(&self) -> bool {
        self.used.is_empty()
    }

    /// Takes in the glyphs another document's text used (a slide drawn on
    /// another thread): a glyph's id is the same in every set.
    pub fn absorb(&mut self, other: Glyphs) {
        self.used.extend(other.used);
    }

    /// `<defs>` with a path per glyph used, in [`UNITS`] to the em with y down.
    pub fn defs(&self) -> String {
        let mut o = String::from("<defs>\n");
        for &(face, id) in &self.used {
            let mut d = String::new();
            let k = UNITS / face.units_per_em();
            let p = |d: &mut String, q: Pt| {
                let _ = write!(d, "{} {}", (q.x * k).round() as i32, -(q.y * k).round() as i32);
            };
            for seg in text::outline(face, id) {
                match seg {
                    Seg::Move(a) => {
                        d.push('M');
                        p(&mut d, a);
                    }
                    Seg::Line(a) => {
                        d.push('L');
                        p(&mut d, a);
                    }
                    Seg::Quad(a, b) => {
                        d.push('Q');
                        p(&mut d, a);
                        d.push(' ');
                        p(&mut d, b);
                    }
                    Seg::Cubic(a, b, c) => {
                        d.push('C');
                        p(&mut d, a);
                        d.push(' ');
                        p(&mut d, b);
                        d.push(' ');
                        p(&mut d, c);
                    }
                    Seg::Close => d.push('Z'),
                }
            }
            let _ = writeln!(o, r#"<path id="{}" d="{d}"/>"#, glyph_id(face, id));
        }
        o.push_str("</defs>\n");
        o
    }
}

fn header(o: &mut String, list: &DisplayList, y: f32) {
    let at = if y != 0.0 {
        format!(r#" y="{}""#, n(y))
    } else {
        String::new()
    };
    let _ = writeln!(
        o,
        r#"<svg xmlns="http://www.w3.org/2000/svg"{at} width="{w}" height="{h}" viewBox="0 0 {w} {h}">"#,
        w = list.width,
        h = list.height
    );
}

/// The list as a standalone SVG document, carrying the glyphs it uses.
pub fn render(list: &DisplayList) -> String {
    let mut glyphs = Glyphs::default();
    let items = body(list, &mut glyphs);
    let mut o = String::new();
    header(&mut o, list, 0.0);
    if !glyphs.is_empty() {
        o.push_str(&glyphs.defs());
    }
    o.push_str(&items);
    o.push_str("</svg>\n");
    o
}

/// The list as an `<svg>` element, `y` pixels down its parent, whose glyphs
/// are defined elsewhere in the page, by `glyphs.defs()` (the HTML deck).
pub fn render_sharing(list: &DisplayList, glyphs: &mut Glyphs, y: f32) -> String {
    let mut o = String::new();
    header(&mut o, list, y);
    o.push_str(&body(list, glyphs));
    o.push_str("</svg>\n");
    o
}

/// The background and the items, each glyph drawn by reference.
fn body(list: &DisplayList, glyphs: &mut Glyphs) -> String {
    let mut o = String::new();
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
            Item::Text(t) => text_item(&mut o, t, list.heavy, glyphs),
        }
    }
    o
}

/// A text item: its glyphs, then the same text, invisible, over them. A
/// heavy text, which the PNG widens to the right by its smear, has each
/// glyph drawn once, moved right by half the smear, with an outline 0.7 of
/// it wide: about the same ink (an outline as wide as the smear would also
/// thicken the glyphs upwards and downwards, which the PNG does not).
fn text_item(o: &mut String, t: &Text, heavy: bool, glyphs: &mut Glyphs) {
    let run = text::run(t);
    let smear = text::smear(t, heavy);
    let x0 = run.glyphs.first().map_or(0.0, |g| g.x);
    // Glyphs are placed in units of the em, 1/UNITS of the size each.
    let per_px = UNITS / t.size.max(f32::MIN_POSITIVE);
    let outline = if smear > 0.0 {
        format!(
            r#"{} stroke-width="{}" stroke-linejoin="round""#,
            color_attr("stroke", t.color),
            (smear * 0.7 * per_px).round() as i64
        )
    } else {
        String::new()
    };
    let _ = write!(
        o,
        r#"<g{}{outline} transform="matrix({s} 0 0 {s} {} {})">"#,
        color_attr("fill", t.color),
        fine(x0),
        fine(run.baseline),
        s = fine(t.size / UNITS)
    );
    for g in &run.glyphs {
        if t.text[g.range.clone()].trim().is_empty() {
            continue;
        }
        let id = glyphs.note(g.face, g.id);
        let x = ((g.x + smear / 2.0 - x0) * per_px).round() as i64;
        let _ = write!(o, r##"<use href="#{id}" x="{x}"/>"##);
    }
    o.push_str("</g>\n");
    let b = text::text_box(t);
    let weight = match (t.font, heavy) {
        (Font::Sans, false) => "Ubuntu, sans-serif\" font-weight=\"300",
        (Font::Sans, true) => "Ubuntu, sans-serif\" font-weight=\"500",
        (Font::Mono, _) => "Hack, monospace",
    };
    let length = if b.width() > 0.0 {
        format!(r#" textLength="{}" lengthAdjust="spacingAndGlyphs""#, n(b.width()))
    } else {
        String::new()
    };
    let _ = writeln!(
        o,
        r#"<text x="{}" y="{}" font-family="{weight}" font-size="{}" fill-opacity="0"{length}>{}</text>"#,
        n(b.min.x),
        n(run.baseline),
        n(t.size),
        escape(&t.text)
    );
}
