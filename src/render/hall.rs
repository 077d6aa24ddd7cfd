//! The projector's frame, built around the picture. A hall reads a slide
//! from thirty metres away, and a lecturer steps through it: so the scene
//! takes most of the frame, every panel keeps its place from the first
//! frame to the last (the scene keeps one scale), and the caption sits in a
//! box of three lines at 28 px that never grows.
//!
//! A caption longer than its box is shown in a short form: the whole
//! sentences from its start that fit. The full caption stays in
//! `index.json`, the notes and the handout.

use super::canvas::Canvas;
use super::display::{Anchor, Font, Pt, Rect, Stroke};
use super::layout::{FrameTexts, Layout};
use super::preset::{Panel, Panels, Preset};
use super::text;

/// The caption's size, in logical pixels: 28 px at 1280×720.
pub const CAPTION: f32 = 12.2;
/// The lines the caption box holds, on every frame.
pub const CAPTION_LINES: usize = 3;
/// The frame title's size: 32 px at 1280×720.
pub const TITLE: f32 = 14.0;
/// The frame counter's size: 25 px at 1280×720.
const COUNTER: f32 = 11.0;
const M: f32 = 6.0;
const GAP: f32 = 6.0;
/// The caption's inset from its box.
const PAD: f32 = 6.0;
/// The scene's share of the width when a panel stands beside it.
const SCENE_SHARE: f32 = 0.6;

/// The projector's layout for a frame of `w × h` pixels, and its scale (see
/// [`Preset::scale`]). The scene is on the left, the panels the frame keeps
/// are stacked on its right, and the caption runs along the bottom. Only
/// the lesson's title can change a place (a title too long for one line
/// gets a header of two), and it is the same on every frame.
pub fn layout(w: u32, h: u32, panels: Panels, texts: &FrameTexts) -> (Layout, f32) {
    let s = Preset::Projector
        .scale(w, h)
        .unwrap_or((w as f32 / super::layout::BASE.0).min(h as f32 / super::layout::BASE.1));
    let (lw, lh) = (w as f32 / s, h as f32 / s);
    let header = Rect::new(
        M,
        M,
        lw - 2.0 * M,
        header_height(lw - 2.0 * M, texts.title, texts.counter),
    );
    let cap_h = caption_height() + if texts.notes_shown { note_height() } else { 0.0 };
    let caption = panels
        .has(Panel::Caption)
        .then(|| Rect::new(M, lh - M - cap_h, lw - 2.0 * M, cap_h));
    let top = header.max.y + 4.0;
    let bottom = caption.map_or(lh - M, |c| c.min.y - GAP);
    let side: Vec<Panel> = [Panel::Stack, Panel::Output, Panel::Tree, Panel::Code]
        .into_iter()
        .filter(|&p| panels.has(p))
        .collect();
    let avail = lw - 2.0 * M;
    let scene_w = if side.is_empty() {
        avail
    } else {
        ((avail - GAP) * SCENE_SHARE).round()
    };
    let mut lay = Layout {
        width: lw,
        height: lh,
        header,
        scene: Rect::new(M, top, scene_w, bottom - top),
        stack: None,
        output: None,
        tree: None,
        code: None,
        caption,
    };
    let x = M + scene_w + GAP;
    let n = side.len() as f32;
    let each = (bottom - top - GAP * (n - 1.0)) / n;
    for (i, &p) in side.iter().enumerate() {
        lay.set(p, Rect::new(x, top + i as f32 * (each + GAP), lw - M - x, each));
    }
    (lay, s)
}

/// The caption box's height: [`CAPTION_LINES`] lines and its inset.
pub fn caption_height() -> f32 {
    CAPTION_LINES as f32 * text::line_height(Font::Sans, CAPTION) + 2.0 * PAD
}

/// The note's line under the caption, where notes are shown on slides.
fn note_height() -> f32 {
    text::line_height(Font::Sans, NOTE) + 4.0
}

/// A note's size on a hall's slide: 24 px at 1280×720.
const NOTE: f32 = super::layout::SMALLEST_TEXT;

/// The counter as wide as it can grow in this lesson: every number as
/// zeros, as many as the widest number has (the frame count), and its phase
/// as the longest phase's name. The title's room is measured against it, so
/// that a header does not change its height as frames count up.
fn widest_counter(counter: &str) -> String {
    let digits = counter
        .split(|ch: char| !ch.is_ascii_digit())
        .map(str::len)
        .max()
        .unwrap_or(0);
    let out = super::layout::widest_count(counter, digits);
    let phase_end = out.find(" · ").unwrap_or(0);
    format!("the scene{}", &out[phase_end..])
}

fn title_room(width: f32, counter: &str) -> f32 {
    width - text::width(Font::Sans, COUNTER, &widest_counter(counter)) - 16.0
}

fn header_height(width: f32, title: &str, counter: &str) -> f32 {
    let lines = text::wrap(Font::Sans, TITLE, title, title_room(width, counter)).len();
    lines.clamp(1, 2) as f32 * text::line_height(Font::Sans, TITLE) + 2.0
}

/// The header: the lesson's title on the left, the frame counter on the right.
pub fn header(c: &mut Canvas, r: Rect, title: &str, counter: &str) {
    let th = c.theme.clone();
    let lh = text::line_height(Font::Sans, TITLE);
    c.text(
        Pt::new(r.max.x, r.min.y + lh / 2.0),
        counter,
        COUNTER,
        Anchor::CenterRight,
        Font::Sans,
        th.muted,
    );
    let room = title_room(r.width(), counter);
    let lines = text::wrap(Font::Sans, TITLE, title, room);
    for (i, l) in lines.iter().take(2).enumerate() {
        let l = if i == 1 && lines.len() > 2 {
            text::ellipsize(Font::Sans, TITLE, &lines[1..].join(" "), room)
        } else {
            l.clone()
        };
        c.text(
            Pt::new(r.min.x, r.min.y + i as f32 * lh),
            &l,
            TITLE,
            Anchor::TopLeft,
            Font::Sans,
            th.text,
        );
    }
}

/// The caption in its box, in its short form if the whole does not fit,
/// and the note (`--notes slide`) on a line of its own under it.
pub fn caption(c: &mut Canvas, r: Rect, s: &str, note: Option<&str>) {
    let th = c.theme.clone();
    c.rect(r, Some(th.panel), Some(Stroke::new(th.panel_edge, 1.0)));
    let inner = r.inset(PAD);
    if let Some(n) = note {
        let room = inner.width() - 4.0;
        let words = format!("Note: {n}");
        let first = sentence_ends(&words).into_iter().rev().map(|e| words[..e].to_string());
        let line = std::iter::once(words.clone())
            .chain(first)
            .find(|t| text::width(Font::Sans, NOTE, t) <= room)
            .unwrap_or_else(|| text::ellipsize(Font::Sans, NOTE, &words, room));
        let y = inner.max.y - text::line_height(Font::Sans, NOTE);
        c.text(
            Pt::new(inner.min.x + 2.0, y),
            &line,
            NOTE,
            Anchor::TopLeft,
            Font::Sans,
            th.muted,
        );
    }
    let lh = text::line_height(Font::Sans, CAPTION);
    for (i, l) in caption_lines(s, inner.width() - 4.0).iter().enumerate() {
        c.text(
            Pt::new(inner.min.x + 2.0, inner.min.y + i as f32 * lh),
            l,
            CAPTION,
            Anchor::TopLeft,
            Font::Sans,
            th.text,
        );
    }
}

/// The lines of the caption `s` as a box `width` wide shows it: all of it
/// when it fits [`CAPTION_LINES`] lines; else the most whole sentences from
/// its start that do; else its first sentence up to the last clause (at a
/// comma, a semicolon or a colon) that fits, with "…".
pub fn caption_lines(s: &str, width: f32) -> Vec<String> {
    let wrap = |t: &str| text::wrap(Font::Sans, CAPTION, t, width);
    let fits = |t: &str| wrap(t).len() <= CAPTION_LINES;
    if fits(s) {
        return wrap(s);
    }
    let ends = sentence_ends(s);
    if let Some(&end) = ends.iter().rev().find(|&&e| fits(&s[..e])) {
        return wrap(&s[..end]);
    }
    let first = &s[..ends.first().copied().unwrap_or(s.len())];
    let cut = first
        .char_indices()
        .filter(|&(_, ch)| matches!(ch, ',' | ';' | ':'))
        .map(|(i, _)| i)
        .rev()
        .find(|&i| fits(&format!("{} …", &first[..i])));
    match cut {
        Some(i) => wrap(&format!("{} …", &first[..i])),
        None => {
            let mut lines = wrap(first);
            lines.truncate(CAPTION_LINES);
            let last = lines.pop().unwrap_or_default();
            lines.push(text::ellipsize(Font::Sans, CAPTION, &format!("{last} …"), width));
            lines
        }
    }
}

/// Where each sentence of `s` ends (after its full stop, question or
/// exclamation mark), before the last.
fn sentence_ends(s: &str) -> Vec<usize> {
    let b = s.as_bytes();
    (0..b.len().saturating_sub(1))
        .filter(|&i| matches!(b[i], b'.' | b'?' | b'!') && b[i + 1] == b' ')
        // Not after "e.g" or "i.e", nor in a number.
        .filter(|&i| i < 2 || b[i - 2] != b'.')
        .map(|i| i + 1)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_long_caption_keeps_its_first_sentences_whole() {
        let one = "Pop A. It is in front of the eye.";
        assert_eq!(caption_lines(one, 500.0).join(" "), one);
        let long = format!("{one} {}", "And a sentence that goes on and on. ".repeat(12));
        let lines = caption_lines(&long, 500.0);
        assert!(lines.len() <= CAPTION_LINES);
        let short = lines.join(" ");
        assert!(short.starts_with(one) && short.ends_with('.'), "{short}");
        assert!(long.starts_with(&short));
    }

    #[test]
    fn a_counter_is_measured_at_its_widest() {
        assert_eq!(
            widest_counter("build · frame 12 of 239"),
            "the scene · frame 000 of 000"
        );
        assert_eq!(
            widest_counter("the scene · frame 1 of 96"),
            "the scene · frame 00 of 00"
        );
    }
}
