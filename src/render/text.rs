//! Text metrics and glyph coverage, from the fonts egui itself draws with
//! (Ubuntu Light and Hack, embedded), so that layout can measure a label
//! before placing it and the slides look like the app.

use super::display::{Font, Pt, Rect, Text};
use ab_glyph::{Font as _, FontRef, GlyphId, PxScale, ScaleFont};
use std::sync::OnceLock;

struct Fonts {
    sans: FontRef<'static>,
    mono: FontRef<'static>,
}

fn fonts() -> &'static Fonts {
    static FONTS: OnceLock<Fonts> = OnceLock::new();
    FONTS.get_or_init(|| Fonts {
        sans: FontRef::try_from_slice(epaint_default_fonts::UBUNTU_LIGHT).expect("embedded Ubuntu Light parses"),
        mono: FontRef::try_from_slice(epaint_default_fonts::HACK_REGULAR).expect("embedded Hack parses"),
    })
}

fn font(f: Font) -> &'static FontRef<'static> {
    match f {
        Font::Sans => &fonts().sans,
        Font::Mono => &fonts().mono,
    }
}

/// ab_glyph scales by the font's height (ascent − descent); this gives the
/// scale for an em size, as CSS and SVG mean it.
fn scale(f: Font, size: f32) -> PxScale {
    let fr = font(f);
    let em = fr.units_per_em().unwrap_or(1000.0);
    PxScale::from(size * fr.height_unscaled() / em)
}

/// The line height: ascent − descent.
/// `n` things, in words: "1 pixel", "4 pixels". `one` is the singular; the
/// plural adds an s, as every count the captions make does.
pub fn count(n: usize, one: &str) -> String {
    if n == 1 {
        format!("1 {one}")
    } else {
        format!("{n} {one}s")
    }
}

pub fn line_height(f: Font, size: f32) -> f32 {
    let sf = font(f).as_scaled(scale(f, size));
    sf.ascent() - sf.descent()
}

/// The advance width of a line of text.
pub fn width(f: Font, size: f32, s: &str) -> f32 {
    let sf = font(f).as_scaled(scale(f, size));
    let mut w = 0.0;
    let mut prev: Option<GlyphId> = None;
    for ch in s.chars() {
        let g = sf.glyph_id(ch);
        if let Some(p) = prev {
            w += sf.kern(p, g);
        }
        w += sf.h_advance(g);
        prev = Some(g);
    }
    w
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
pub fn rasterize(t: &Text, mut put: impl FnMut(i32, i32, f32)) {
    let fr = font(t.font);
    let sc = scale(t.font, t.size);
    let sf = fr.as_scaled(sc);
    let bx = text_box(t);
    let baseline = bx.min.y + sf.ascent();
    let mut x = bx.min.x;
    let mut prev: Option<GlyphId> = None;
    for ch in t.text.chars() {
        let g = sf.glyph_id(ch);
        if let Some(p) = prev {
            x += sf.kern(p, g);
        }
        let glyph = g.with_scale_and_position(sc, ab_glyph::point(x, baseline));
        if let Some(og) = fr.outline_glyph(glyph) {
            let b = og.px_bounds();
            let (ox, oy) = (b.min.x as i32, b.min.y as i32);
            og.draw(|gx, gy, c| put(ox + gx as i32, oy + gy as i32, c));
        }
        x += sf.h_advance(g);
        prev = Some(g);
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

/// Whether the font has a glyph for `ch` (else it would draw a box).
pub fn has_glyph(f: Font, ch: char) -> bool {
    ch == ' ' || font(f).glyph_id(ch).0 != 0
}
