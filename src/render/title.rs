//! A lesson's title slide, which opens it in a deck of several lessons:
//! its place in the deck, its title, what it is about (its kind and its
//! frames) and its intro, at the sizes a frame's own text uses.

use super::display::{Anchor, DisplayList, Font, Item, Pt, Rect, Text};
use super::frame::Style;
use super::layout::BASE;
use super::preset::Preset;
use super::text;

/// What a title slide says.
pub struct TitleSlide<'a> {
    pub title: &'a str,
    pub intro: &'a str,
    /// The lesson's kind, as its file names it (`bsp`).
    pub kind: &'a str,
    pub frames: usize,
    /// 1-based, of `of`.
    pub part: usize,
    pub of: usize,
}

/// An empty slide in the style's theme, laid out at 1280×720 and scaled,
/// as a frame is: the list, the scale, and the logical width and height.
fn blank(style: &Style) -> (DisplayList, f32, f32, f32) {
    let mut list = DisplayList::new(style.width, style.height, style.theme.background);
    list.heavy = style.preset.heavy_text();
    let s = (style.width as f32 / BASE.0).min(style.height as f32 / BASE.1);
    (list, s, style.width as f32 / s, style.height as f32 / s)
}

/// A slide laid out in logical pixels, at the style's size.
fn scaled(list: DisplayList, s: f32, style: &Style) -> DisplayList {
    if (s - 1.0).abs() > f32::EPSILON {
        list.scaled(s, style.width, style.height)
    } else {
        list
    }
}

/// The slide at the style's size, theme and preset.
pub fn draw(t: &TitleSlide, style: &Style) -> DisplayList {
    let th = &style.theme;
    let (mut list, s, lw, lh) = blank(style);
    let big = style.preset == Preset::Projector;
    let (title_size, body_size, small) = if big { (48.0, 28.0, 24.0) } else { (44.0, 22.0, 18.0) };
    let margin = 80.0;
    let width = lw - 2.0 * margin;
    let mut items: Vec<Item> = Vec::new();
    let line = |items: &mut Vec<Item>, y: f32, s: &str, size: f32, color| {
        items.push(Item::Text(Text {
            pos: Pt::new(margin, y),
            text: s.to_string(),
            size,
            anchor: Anchor::TopLeft,
            font: Font::Sans,
            color,
        }));
    };
    let title = text::wrap(Font::Sans, title_size, t.title, width);
    let intro = text::wrap(Font::Sans, body_size, t.intro, width);
    let lh_title = text::line_height(Font::Sans, title_size);
    let lh_body = text::line_height(Font::Sans, body_size) * 1.15;
    let lh_small = text::line_height(Font::Sans, small);
    // As many intro lines as the slide holds; the last one shown ends in an
    // ellipsis if some are left out.
    let fixed = lh_small + 24.0 + title.len() as f32 * lh_title + 16.0 + lh_small + 36.0;
    let room = ((lh - 2.0 * 60.0 - fixed) / lh_body).floor().max(1.0) as usize;
    let mut intro_lines = intro.clone();
    if intro_lines.len() > room {
        intro_lines.truncate(room);
        if let Some(last) = intro_lines.last_mut() {
            *last = text::ellipsize(Font::Sans, body_size, &format!("{last} …"), width);
        }
    }
    let total = fixed + intro_lines.len() as f32 * lh_body;
    let mut y = ((lh - total) * 0.45).max(60.0);
    line(
        &mut items,
        y,
        &format!("Lesson {} of {}", t.part, t.of),
        small,
        th.muted,
    );
    y += lh_small + 24.0;
    for l in &title {
        line(&mut items, y, l, title_size, th.text);
        y += lh_title;
    }
    y += 16.0;
    line(
        &mut items,
        y,
        &format!("{} lesson · {}", t.kind, text::count(t.frames, "frame")),
        small,
        th.muted,
    );
    y += lh_small + 20.0;
    items.push(Item::Rect {
        rect: Rect::new(margin, y, 120.0, 4.0),
        fill: Some(th.current),
        stroke: None,
    });
    y += 16.0;
    for l in &intro_lines {
        line(&mut items, y, l, body_size, th.text);
        y += lh_body;
    }
    list.items = items;
    scaled(list, s, style)
}

/// A lecture's own title page, first in its deck: its title, and under it
/// the subtitle and the date, as the lecturer gave them.
pub fn cover(title: &str, subtitle: Option<&str>, date: Option<&str>, style: &Style) -> DisplayList {
    let th = &style.theme;
    let (mut list, s, lw, lh) = blank(style);
    let big = style.preset == Preset::Projector;
    let (title_size, body_size) = if big { (56.0, 30.0) } else { (52.0, 26.0) };
    let margin = 80.0;
    let width = lw - 2.0 * margin;
    let mut blocks: Vec<(Vec<String>, f32, super::display::Rgba)> =
        vec![(text::wrap(Font::Sans, title_size, title, width), title_size, th.text)];
    for (t, color) in [(subtitle, th.text), (date, th.muted)] {
        if let Some(t) = t {
            blocks.push((text::wrap(Font::Sans, body_size, t, width), body_size, color));
        }
    }
    let gap = 28.0;
    let total: f32 = blocks
        .iter()
        .map(|(l, size, _)| l.len() as f32 * text::line_height(Font::Sans, *size))
        .sum::<f32>()
        + gap * (blocks.len() as f32 - 1.0)
        + 4.0
        + gap;
    let mut y = ((lh - total) * 0.45).max(40.0);
    for (k, (lines, size, color)) in blocks.iter().enumerate() {
        for l in lines {
            list.items.push(Item::Text(Text {
                pos: Pt::new(margin, y),
                text: l.clone(),
                size: *size,
                anchor: Anchor::TopLeft,
                font: Font::Sans,
                color: *color,
            }));
            y += text::line_height(Font::Sans, *size);
        }
        y += gap;
        if k == 0 {
            list.items.push(Item::Rect {
                rect: Rect::new(margin, y - gap / 2.0 - 2.0, 160.0, 4.0),
                fill: Some(th.current),
                stroke: None,
            });
        }
    }
    scaled(list, s, style)
}
