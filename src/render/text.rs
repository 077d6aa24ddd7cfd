//! Text metrics and glyph coverage, from the fonts egui itself draws with
//! (Ubuntu Light and Hack, embedded), so that layout can measure a label
//! before placing it and the slides look like the app. Every backend takes
//! its glyphs from [`run`], so PNG, SVG and PDF place each glyph alike.

use super::display::{Font, Pt, Rect, Text};
use ab_glyph::{Font as _, FontRef, GlyphId, OutlineCurve, PxScale, ScaleFont};
use std::ops::Range;
use std::sync::OnceLock;

/// One of the two font files every frame's text is drawn in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Face {
    /// Ubuntu Light, egui's proportional font.
    Ubuntu,
    /// Hack, egui's monospace font.
    Hack,
}

impl Face {
    pub const ALL: [Face; 2] = [Face::Ubuntu, Face::Hack];

    /// The font file, as egui ships it.
    pub fn data(self) -> &'static [u8] {
        match self {
            Face::Ubuntu => epaint_default_fonts::UBUNTU_LIGHT,
            Face::Hack => epaint_default_fonts::HACK_REGULAR,
        }
    }

    fn font(self) -> &'static FontRef<'static> {
        static FONTS: OnceLock<[FontRef<'static>; 2]> = OnceLock::new();
        let fs = FONTS
            .get_or_init(|| Face::ALL.map(|f| FontRef::try_from_slice(f.data()).expect("an embedded font parses")));
        &fs[self as usize]
    }

    /// Font units per em.
    pub fn units_per_em(self) -> f32 {
        self.font().units_per_em().unwrap_or(1000.0)
    }
}

/// A family's faces: the first that has a character's glyph draws it.
/// Hack has the arrows Ubuntu Light lacks, and Ubuntu Light what Hack
/// lacks; the app's fonts fall back the same way (`app::fonts`).
fn chain(f: Font) -> [Face; 2] {
    match f {
        Font::Sans => [Face::Ubuntu, Face::Hack],
        Font::Mono => [Face::Hack, Face::Ubuntu],
    }
}

/// The family's own font: its metrics set the line.
fn font(f: Font) -> &'static FontRef<'static> {
    chain(f)[0].font()
}

/// The face that draws `ch`, and its glyph: the first in the family's chain
/// that has one (the family's own "missing" box if none has).
fn pick(f: Font, ch: char) -> (Face, GlyphId) {
    chain(f)
        .into_iter()
        .map(|face| (face, face.font().glyph_id(ch)))
        .find(|(_, g)| g.0 != 0)
        .unwrap_or((chain(f)[0], GlyphId(0)))
}

/// ab_glyph scales by the font's height (ascent − descent); this gives the
/// scale for an em size, as CSS and SVG mean it.
fn scale_of(fr: &FontRef<'static>, size: f32) -> PxScale {
    let em = fr.units_per_em().unwrap_or(1000.0);
    PxScale::from(size * fr.height_unscaled() / em)
}

fn scale(f: Font, size: f32) -> PxScale {
    scale_of(font(f), size)
}

/// Each character's face, glyph and byte range, and its x, starting at
/// `x0`, with kerning between neighbours of the same face; and where the
/// text ends.
fn place(f: Font, size: f32, s: &str, x0: f32, mut each: impl FnMut(Face, GlyphId, f32, Range<usize>)) -> f32 {
    let mut x = x0;
    let mut prev: Option<(Face, GlyphId)> = None;
    for (at, ch) in s.char_indices() {
        let (face, g) = pick(f, ch);
        let sf = face.font().as_scaled(scale_of(face.font(), size));
        if let Some((pf, pg)) = prev {
            if pf == face {
                x += sf.kern(pg, g);
            }
        }
        each(face, g, x, at..at + ch.len_utf8());
        x += sf.h_advance(g);
        prev = Some((face, g));
    }
    x
}

/// A glyph of a laid-out line.
#[derive(Clone, Debug, PartialEq)]
pub struct Placed {
    pub face: Face,
    pub id: u16,
    /// Where its origin sits on the baseline, in pixels.
    pub x: f32,
    /// The bytes of the text it draws.
    pub range: Range<usize>,
}

/// A line of text as glyphs: what every backend draws.
#[derive(Clone, Debug, PartialEq)]
pub struct Run {
    pub baseline: f32,
    pub glyphs: Vec<Placed>,
    /// Where the last glyph's advance ends.
    pub end: f32,
}

/// The glyphs of a text item, placed as the PNG draws them.
pub fn run(t: &Text) -> Run {
    let bx = text_box(t);
    let baseline = bx.min.y + ascent(t.font, t.size);
    let mut glyphs = Vec::new();
    let end = place(t.font, t.size, &t.text, bx.min.x, |face, g, x, range| {
        glyphs.push(Placed {
            face,
            id: g.0,
            x,
            range,
        })
    });
    Run { baseline, glyphs, end }
}

/// How far to the right a heavy text's glyphs are widened (see [`rasterize`]).
pub fn smear(t: &Text, heavy: bool) -> f32 {
    // Hack, the mono face, is regular already.
    if heavy && t.font == Font::Sans {
        t.size / 25.0
    } else {
        0.0
    }
}

/// One piece of a glyph's outline, in font units with y up.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Seg {
    Move(Pt),
    Line(Pt),
    Quad(Pt, Pt),
    Cubic(Pt, Pt, Pt),
    Close,
}

/// A glyph's outline as closed contours, in font units with y up (empty
/// for a space).
pub fn outline(face: Face, id: u16) -> Vec<Seg> {
    let mut out = Vec::new();
    let Some(o) = face.font().outline(GlyphId(id)) else {
        return out;
    };
    let p = |q: ab_glyph::Point| Pt::new(q.x, q.y);
    let mut at: Option<Pt> = None;
    for c in &o.curves {
        let (start, seg) = match *c {
            OutlineCurve::Line(a, b) => (p(a), Seg::Line(p(b))),
            OutlineCurve::Quad(a, b, e) => (p(a), Seg::Quad(p(b), p(e))),
            OutlineCurve::Cubic(a, b, d, e) => (p(a), Seg::Cubic(p(b), p(d), p(e))),
        };
        if at != Some(start) {
            if at.is_some() {
                out.push(Seg::Close);
            }
            out.push(Seg::Move(start));
        }
        at = Some(match seg {
            Seg::Line(e) | Seg::Quad(_, e) | Seg::Cubic(_, _, e) => e,
            _ => start,
        });
        out.push(seg);
    }
    if at.is_some() {
        out.push(Seg::Close);
    }
    out
}

/// `n` things, in words: "1 pixel", "4 pixels". `one` is the singular; the
/// plural adds an s, as every count the captions make does.
pub fn count(n: usize, one: &str) -> String {
    if n == 1 {
        format!("1 {one}")
    } else {
        format!("{n} {one}s")
    }
}

/// The line height: ascent − descent.
pub fn line_height(f: Font, size: f32) -> f32 {
    let sf = font(f).as_scaled(scale(f, size));
    sf.ascent() - sf.descent()
}

/// The advance width of a line of text.
pub fn width(f: Font, size: f32, s: &str) -> f32 {
    place(f, size, s, 0.0, |_, _, _, _| {})
}

/// The box a text item covers: its advance width by its line height.
pub fn text_box(t: &Text) -> Rect {
    let w = width(t.font, t.size, &t.text);
    let h = line_height(t.font, t.size);
    let (fx, fy) = t.anchor.fractions();
    Rect::new(t.pos.x - fx * w, t.pos.y - fy * h, w, h)
}

/// The box a text of this font, size and content would cover at `pos` with
/// `anchor`, without building it.
pub fn measure(f: Font, size: f32, s: &str) -> Pt {
    Pt::new(width(f, size, s), line_height(f, size))
}

/// Calls `put(x, y, coverage)` for every pixel the text's glyphs cover.
///
/// `heavy` draws the light sans face heavier, as FreeType's synthetic emboldening
/// does: each glyph's coverage is widened to the right by a twenty-fifth of
/// the size (about a pixel at 24 px), which reads as a regular weight.
pub fn rasterize(t: &Text, heavy: bool, mut put: impl FnMut(i32, i32, f32)) {
    let r = run(t);
    let smear = smear(t, heavy);
    let (whole, part) = (smear.floor() as usize, smear.fract());
    let mut buf: Vec<f32> = Vec::new();
    for g in &r.glyphs {
        let fr = g.face.font();
        let glyph = GlyphId(g.id).with_scale_and_position(scale_of(fr, t.size), ab_glyph::point(g.x, r.baseline));
        let Some(og) = fr.outline_glyph(glyph) else { continue };
        let b = og.px_bounds();
        let (ox, oy) = (b.min.x as i32, b.min.y as i32);
        if smear == 0.0 {
            og.draw(|gx, gy, c| put(ox + gx as i32, oy + gy as i32, c));
            continue;
        }
        let (gw, gh) = (b.width().ceil() as usize + 1, b.height().ceil() as usize + 1);
        let out_w = gw + whole + 1;
        buf.clear();
        buf.resize(gw * gh, 0.0);
        og.draw(|gx, gy, c| {
            if let Some(v) = buf.get_mut(gy as usize * gw + gx as usize) {
                *v = c;
            }
        });
        for y in 0..gh {
            let row = &buf[y * gw..(y + 1) * gw];
            let at = |x: isize| {
                if x >= 0 && (x as usize) < gw {
                    row[x as usize]
                } else {
                    0.0
                }
            };
            for xo in 0..out_w {
                let x = xo as isize;
                let mut c = (0..=whole).map(|s| at(x - s as isize)).fold(0.0, f32::max);
                c = c.max(part * at(x - whole as isize - 1));
                if c > 0.0 {
                    put(ox + xo as i32, oy + y as i32, c);
                }
            }
        }
    }
}

/// Splits `s` into lines no wider than `max` (a word longer than a line
/// stays whole).
pub fn wrap(f: Font, size: f32, s: &str, max: f32) -> Vec<String> {
    let mut lines = Vec::new();
    let mut cur = String::new();
    for word in s.split_whitespace() {
        let cand = if cur.is_empty() {
            word.to_string()
        } else {
            format!("{cur} {word}")
        };
        if !cur.is_empty() && width(f, size, &cand) > max {
            lines.push(std::mem::replace(&mut cur, word.to_string()));
        } else {
            cur = cand;
        }
    }
    if !cur.is_empty() {
        lines.push(cur);
    }
    lines
}

/// Shortens `s` with an ellipsis until it fits in `max`.
pub fn ellipsize(f: Font, size: f32, s: &str, max: f32) -> String {
    if width(f, size, s) <= max {
        return s.to_string();
    }
    let mut chars: Vec<char> = s.chars().collect();
    while !chars.is_empty() {
        chars.pop();
        let t: String = chars.iter().collect::<String>() + "…";
        if width(f, size, &t) <= max {
            return t;
        }
    }
    String::new()
}

/// The ascent above the baseline.
pub fn ascent(f: Font, size: f32) -> f32 {
    font(f).as_scaled(scale(f, size)).ascent()
}

/// Whether the family (its own font or a fallback) has a glyph for `ch`
/// (else it would draw a box).
pub fn has_glyph(f: Font, ch: char) -> bool {
    ch == ' ' || pick(f, ch).1 .0 != 0
}

#[cfg(test)]
mod fallback_tests {
    use super::*;
    use crate::render::display::{Anchor, Rgba};

    /// The arrows Ubuntu Light lacks come from Hack, as in the app: they
    /// draw, and take room.
    #[test]
    fn arrows_and_ticks_come_from_a_fallback_font() {
        for f in [Font::Sans, Font::Mono] {
            for ch in "→←⇒↦".chars() {
                assert!(has_glyph(f, ch), "{ch} has no glyph in {f:?}");
            }
            assert!(width(f, 14.0, "a→b") > width(f, 14.0, "ab") + 4.0);
            let t = Text {
                pos: Pt::new(0.0, 0.0),
                text: "→".into(),
                size: 20.0,
                anchor: Anchor::TopLeft,
                font: f,
                color: Rgba::rgb(0, 0, 0),
            };
            let mut ink = 0.0;
            rasterize(&t, false, |_, _, c| ink += c);
            assert!(ink > 10.0, "{f:?}: the arrow drew {ink} pixels of ink");
        }
        assert_eq!(font(Font::Sans).glyph_id('→').0, 0, "Ubuntu Light has → after all");
        // A character no font has is still reported missing.
        assert!(!has_glyph(Font::Sans, '\u{10FFFD}'));
    }
}
