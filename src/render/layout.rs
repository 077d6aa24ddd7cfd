//! The frame layout: where the scene, the tree, the stack, the output, the
//! pseudo-code and the caption go, and how the panels other than the scene
//! and the tree are drawn. Everything is laid out at 1280×720 or larger and
//! then scaled, so a frame looks the same at every size.

use super::canvas::Canvas;
use super::display::{Anchor, Font, Pt, Rect, Stroke};
use super::preset::{Panel, Panels};
use super::text;

/// The logical size that the layout is designed at.
pub const BASE: (f32, f32) = (1280.0, 720.0);
/// The smallest logical size the panels are laid out at, when a view keeps
/// its text from shrinking (`Style::min_scale`): below it, the view scrolls.
pub const MIN_LOGICAL: (f32, f32) = (940.0, 540.0);
/// The smallest text a frame draws, in logical pixels (tree labels, counts
/// under folded subtrees). `tests/frames.rs` checks every frame of every
/// shipped lesson against it.
pub const SMALLEST_TEXT: f32 = 10.5;

const M: f32 = 14.0;
const GAP: f32 = 12.0;
const TITLE: f32 = 13.0;
/// The least width of the tree and pseudo-code column.
const RIGHT_MIN: f32 = 420.0;

/// The panels of a frame, in logical pixels. A panel the frame leaves out
/// (see [`Panels`]) is `None`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Layout {
    pub width: f32,
    pub height: f32,
    pub header: Rect,
    /// The scene is always drawn.
    pub scene: Rect,
    pub stack: Option<Rect>,
    pub output: Option<Rect>,
    pub tree: Option<Rect>,
    pub code: Option<Rect>,
    pub caption: Option<Rect>,
}

impl Layout {
    /// The layout for a frame of `w × h` pixels, and the scale from logical
    /// pixels to real ones.
    pub fn new(w: u32, h: u32) -> (Layout, f32) {
        Self::with_split(w, h, super::frame::Split::default(), 0.0)
    }

    /// As [`Layout::new`], with the panels divided where `split` says, and
    /// the scale at least `min_scale` as far as the frame holds
    /// [`MIN_LOGICAL`]: the frame is then laid out smaller than [`BASE`]
    /// rather than drawn smaller. (See [`Layout::canvas_size`].)
    pub fn with_split(w: u32, h: u32, split: super::frame::Split, min_scale: f32) -> (Layout, f32) {
        Self::for_frame(w, h, split, min_scale, Panels::ALL, &FrameTexts::default())
    }

    /// As [`Layout::with_split`], with only `panels`. A title too long for
    /// one line gets a header of two. (The projector's layout is
    /// [`super::hall::layout`].)
    pub fn for_frame(
        w: u32,
        h: u32,
        split: super::frame::Split,
        min_scale: f32,
        panels: Panels,
        texts: &FrameTexts,
    ) -> (Layout, f32) {
        let split = split.clamped();
        let (wf, hf) = (w as f32, h as f32);
        let fit = (wf / BASE.0).min(hf / BASE.1);
        let room = (wf / MIN_LOGICAL.0).min(hf / MIN_LOGICAL.1);
        let s = fit.max(min_scale.min(room));
        let (lw, lh) = (w as f32 / s, h as f32 / s);
        let header_w = lw - 2.0 * M;
        let header_h = match title_lines(header_w, texts.title, texts.counter) {
            (_, 1) => 30.0,
            (size, n) => 8.0 + n as f32 * text::line_height(Font::Sans, size),
        };
        let header = Rect::new(M, M, header_w, header_h);
        // A note takes the lines it needs under the caption.
        let note_h = texts.note.map_or(0.0, |n| note_room(n, lw - 2.0 * M - 20.0) + 6.0);
        let caption_h = note_h + 62.0;
        let caption = panels
            .has(Panel::Caption)
            .then(|| Rect::new(M, lh - M - caption_h, lw - 2.0 * M, caption_h));
        let top = header.max.y + 8.0;
        let bottom = caption.map_or(lh - M, |c| c.min.y - GAP);
        let body_h = bottom - top;
        let mut lay = Layout {
            width: lw,
            height: lh,
            header,
            scene: Rect::new(0.0, 0.0, 0.0, 0.0),
            stack: None,
            output: None,
            tree: None,
            code: None,
            caption,
        };
        if panels == Panels::ALL {
            // A narrow frame keeps room for the pseudo-code beside the tree.
            let mid_w = 150.0;
            let scene_w = (lw * split.scene)
                .round()
                .min(lw - 2.0 * M - 2.0 * GAP - mid_w - RIGHT_MIN)
                .max(RIGHT_MIN * 0.5);
            let scene = Rect::new(M, top, scene_w, body_h);
            let mid_x = scene.max.x + GAP;
            let stack_h = (body_h * 0.5).round();
            lay.scene = scene;
            lay.stack = Some(Rect::new(mid_x, top, mid_w, stack_h - GAP / 2.0));
            lay.output = Some(Rect::new(
                mid_x,
                top + stack_h + GAP / 2.0,
                mid_w,
                body_h - stack_h - GAP / 2.0,
            ));
            let right_x = mid_x + mid_w + GAP;
            let right_w = lw - M - right_x;
            let tree_h = (body_h * split.tree).round();
            lay.tree = Some(Rect::new(right_x, top, right_w, tree_h - GAP / 2.0));
            lay.code = Some(Rect::new(
                right_x,
                top + tree_h + GAP / 2.0,
                right_w,
                body_h - tree_h - GAP / 2.0,
            ));
            return (lay, s);
        }
        // Columns: the scene, the stack over the output, the tree over the
        // pseudo-code; each only if it holds a chosen panel.
        let mid: Vec<Panel> = [Panel::Stack, Panel::Output]
            .into_iter()
            .filter(|&p| panels.has(p))
            .collect();
        let right: Vec<Panel> = [Panel::Tree, Panel::Code]
            .into_iter()
            .filter(|&p| panels.has(p))
            .collect();
        // The scene always has a column of its own; the others share the
        // rest, the stack's column narrower than the tree's.
        let cols = 1 + !mid.is_empty() as usize + !right.is_empty() as usize;
        let avail = lw - 2.0 * M - GAP * (cols as f32 - 1.0);
        let scene_w = match cols {
            1 => avail,
            2 => (avail * 0.66).round(),
            _ => (avail * split.scene).round(),
        };
        let others = avail - scene_w;
        let (mid_w, right_w) = match (mid.is_empty(), right.is_empty()) {
            (false, false) => ((others * 0.3).round(), others - (others * 0.3).round()),
            (false, true) => (others, 0.0),
            (true, _) => (0.0, others),
        };
        lay.scene = Rect::new(M, top, scene_w, body_h);
        let mut x = M + scene_w + GAP;
        for (column, w, share) in [(&mid, mid_w, 0.5), (&right, right_w, split.tree)] {
            match column.as_slice() {
                [] => continue,
                [one] => lay.set(*one, Rect::new(x, top, w, body_h)),
                [upper, lower, ..] => {
                    let h = (body_h * share).round();
                    lay.set(*upper, Rect::new(x, top, w, h - GAP / 2.0));
                    lay.set(*lower, Rect::new(x, top + h + GAP / 2.0, w, body_h - h - GAP / 2.0));
                }
            }
            x += w + GAP;
        }
        (lay, s)
    }

    pub(super) fn set(&mut self, p: Panel, r: Rect) {
        let slot = match p {
            Panel::Scene => {
                self.scene = r;
                return;
            }
            Panel::Tree => &mut self.tree,
            Panel::Stack => &mut self.stack,
            Panel::Output => &mut self.output,
            Panel::Code => &mut self.code,
            Panel::Caption => &mut self.caption,
        };
        *slot = Some(r);
    }
}

impl Layout {
    /// The size a view of `w × h` must draw its frame at so that its scale
    /// is at least `min_scale`: `w × h` itself when that holds, larger (and
    /// scrolled) when the view is smaller than [`MIN_LOGICAL`] at that scale.
    pub fn canvas_size(w: u32, h: u32, min_scale: f32) -> (u32, u32) {
        let need = |n: u32, logical: f32| n.max((logical * min_scale).ceil() as u32);
        (need(w, MIN_LOGICAL.0), need(h, MIN_LOGICAL.1))
    }
}

/// A panel's background and title; returns the area left for its content.
/// A title too long for the panel's width wraps (up to three lines), and
/// the content starts below it.
pub fn panel(c: &mut Canvas, r: Rect, title: &str) -> Rect {
    let th = c.theme.clone();
    c.rect(r, Some(th.panel), Some(Stroke::new(th.panel_edge, 1.0)));
    let room = r.width() - 16.0;
    if c.hall {
        hall_title(c, r, title, room);
        return Rect::from_min_max(
            r.min + Pt::new(8.0, 26.0),
            Pt::new(r.max.x - 8.0, (r.max.y - 8.0).max(r.min.y + 26.0)),
        );
    }
    let mut lines = if text::width(Font::Sans, TITLE, title) <= room {
        vec![title.to_string()]
    } else {
        text::wrap(Font::Sans, TITLE, title, room)
    };
    const MAX_LINES: usize = 3;
    if lines.len() > MAX_LINES {
        lines.truncate(MAX_LINES);
        lines[MAX_LINES - 1] = text::ellipsize(Font::Sans, TITLE, &(lines[MAX_LINES - 1].clone() + " …"), room);
    }
    let lh = text::line_height(Font::Sans, TITLE);
    for (i, l) in lines.iter().enumerate() {
        // A single word wider than the panel is still cut to fit.
        let l = text::ellipsize(Font::Sans, TITLE, l, room);
        c.text(
            r.min + Pt::new(8.0, 6.0 + i as f32 * lh),
            &l,
            TITLE,
            Anchor::TopLeft,
            Font::Sans,
            th.muted,
        );
    }
    let extra = (lines.len().max(1) - 1) as f32 * lh;
    Rect::from_min_max(
        r.min + Pt::new(8.0, 26.0 + extra),
        Pt::new(r.max.x - 8.0, (r.max.y - 8.0).max(r.min.y + 26.0 + extra)),
    )
}

/// A panel whose title comes with a counter (the tests so far, against
/// brute force); returns the area left for its content. `forms` are the
/// counter's words, the screen's first and shorter ones after. On a screen
/// the first takes its lines under the title. In a hall the counter is
/// small, on the title's line at the right (the title keeps only its words
/// before any brackets, if need be), or on a line of its own under it where
/// even the shortest form is too wide for that; the longest form that fits
/// is shown. The choice is made with each form at its widest in a lesson of
/// `frames` frames (no count can pass the number of steps), so that the
/// content keeps its place on every frame.
pub fn counted_panel(c: &mut Canvas, r: Rect, title: &str, forms: &[String], frames: usize) -> Rect {
    let Some(full) = forms.first() else {
        return panel(c, r, title);
    };
    if !c.hall {
        let inner = panel(c, r, title);
        return c.counter(inner, full);
    }
    let th = c.theme.clone();
    c.rect(r, Some(th.panel), Some(Stroke::new(th.panel_edge, 1.0)));
    let room = r.width() - 16.0;
    let digits = frames.max(1).ilog10() as usize + 1;
    let wide = |s: &String| text::width(Font::Sans, SMALLEST_TEXT, &widest_count(s, digits));
    let head = title.split(" (").next().unwrap_or(title).trim_end();
    let beside = [title, head].into_iter().find_map(|t| {
        let left = room - text::width(Font::Sans, TITLE, t) - 12.0;
        forms.iter().find(|f| wide(f) <= left).map(|f| (t, f))
    });
    let top = match beside {
        Some((t, form)) => {
            c.text(
                r.min + Pt::new(8.0, 6.0),
                t,
                TITLE,
                Anchor::TopLeft,
                Font::Sans,
                th.muted,
            );
            let at = Pt::new(r.max.x - 8.0, r.min.y + 6.0 + text::ascent(Font::Sans, TITLE));
            let asc = text::ascent(Font::Sans, SMALLEST_TEXT);
            c.text(
                at - Pt::new(0.0, asc),
                form,
                SMALLEST_TEXT,
                Anchor::TopRight,
                Font::Sans,
                th.text,
            );
            26.0
        }
        None => {
            hall_title(c, r, title, room);
            let form = forms
                .iter()
                .find(|f| wide(f) <= room)
                .unwrap_or(&forms[forms.len() - 1]);
            let shown = text::ellipsize(Font::Sans, SMALLEST_TEXT, form, room);
            c.text(
                r.min + Pt::new(8.0, 24.0),
                &shown,
                SMALLEST_TEXT,
                Anchor::TopLeft,
                Font::Sans,
                th.text,
            );
            26.0 + text::line_height(Font::Sans, SMALLEST_TEXT) + 2.0
        }
    };
    Rect::from_min_max(
        r.min + Pt::new(8.0, top),
        Pt::new(r.max.x - 8.0, (r.max.y - 8.0).max(r.min.y + top)),
    )
}

/// `s` with every number written as zeros, at least `digits` of them: as
/// wide as it can be when its counts have grown.
pub(super) fn widest_count(s: &str, digits: usize) -> String {
    let mut out = String::new();
    let mut run = 0;
    let flush = |out: &mut String, run: &mut usize| {
        if *run > 0 {
            out.extend(std::iter::repeat_n('0', (*run).max(digits)));
            *run = 0;
        }
    };
    for ch in s.chars() {
        if ch.is_ascii_digit() {
            run += 1;
        } else {
            flush(&mut out, &mut run);
            out.push(ch);
        }
    }
    flush(&mut out, &mut run);
    out
}

/// A hall's panel title, on one line at the panel's top left.
fn hall_title(c: &mut Canvas, r: Rect, title: &str, room: f32) {
    let (t, size) = one_line_title(title, room);
    let muted = c.theme.muted;
    c.text(r.min + Pt::new(8.0, 6.0), &t, size, Anchor::TopLeft, Font::Sans, muted);
}

/// A panel's title on one line `room` wide, for a hall: whole, smaller if
/// need be (down to [`SMALLEST_TEXT`]), or without its explanation in
/// brackets (the screen's frames give it).
fn one_line_title(title: &str, room: f32) -> (String, f32) {
    // Without its brackets, then without what follows a comma or a colon.
    let head = title.split(" (").next().unwrap_or(title).trim_end();
    let clause = head.split(", ").next().unwrap_or(head);
    let word = clause.split(": ").next().unwrap_or(clause);
    [title, head, clause, word]
        .into_iter()
        .flat_map(|t| [TITLE, 11.5, SMALLEST_TEXT].map(|size| (t, size)))
        .find(|&(t, size)| text::width(Font::Sans, size, t) <= room)
        .map(|(t, size)| (t.to_string(), size))
        .unwrap_or_else(|| (text::ellipsize(Font::Sans, SMALLEST_TEXT, head, room), SMALLEST_TEXT))
}

/// The texts around a frame's panels, which the layout makes room for.
#[derive(Clone, Copy, Debug, Default)]
pub struct FrameTexts<'a> {
    pub title: &'a str,
    pub counter: &'a str,
    pub caption: &'a str,
    /// The lecturer's note, shown under the caption.
    pub note: Option<&'a str>,
    /// Whether some frame of the lesson shows a note: a hall's caption box
    /// then keeps a line for it on every frame.
    pub notes_shown: bool,
}

/// The size of a header's title and its lines: one line, stepping down from
/// 20 to 14 (32 px on a projector); else two lines at 17.
fn title_lines(width: f32, title: &str, counter: &str) -> (f32, usize) {
    let room = width - text::width(Font::Sans, 15.0, counter) - 24.0;
    match [20.0, 17.0, 14.0]
        .into_iter()
        .find(|&s| text::width(Font::Sans, s, title) <= room)
    {
        Some(size) => (size, 1),
        None => (17.0, text::wrap(Font::Sans, 17.0, title, room).len().clamp(1, 2)),
    }
}

/// The header: lesson title on the left, the step counter on the right.
pub fn header(c: &mut Canvas, r: Rect, title: &str, counter: &str) {
    let th = c.theme.clone();
    let cw = text::width(Font::Sans, 15.0, counter);
    c.text(
        Pt::new(r.max.x, r.min.y + 15.0),
        counter,
        15.0,
        Anchor::CenterRight,
        Font::Sans,
        th.muted,
    );
    let room = r.width() - cw - 24.0;
    let (size, n) = title_lines(r.width(), title, counter);
    let lines = if n == 1 {
        vec![title.to_string()]
    } else {
        text::wrap(Font::Sans, size, title, room)
    };
    let lh = text::line_height(Font::Sans, size);
    let y0 = if n == 1 {
        r.min.y + 15.0 - lh / 2.0
    } else {
        r.min.y + 4.0
    };
    for (i, l) in lines.iter().take(2).enumerate() {
        // Shortened only past two lines.
        let l = if i == 1 && lines.len() > 2 {
            text::ellipsize(Font::Sans, size, &format!("{l} {}", lines[2..].join(" ")), room)
        } else {
            text::ellipsize(Font::Sans, size, l, room)
        };
        c.text(
            Pt::new(r.min.x, y0 + i as f32 * lh),
            &l,
            size,
            Anchor::TopLeft,
            Font::Sans,
            th.text,
        );
    }
}

/// The caption: the step narrated in plain words, on up to two lines (three,
/// smaller, if it is long).
pub fn caption(c: &mut Canvas, r: Rect, s: &str, note: Option<&str>) {
    let th = c.theme.clone();
    c.rect(r, Some(th.panel), Some(Stroke::new(th.panel_edge, 1.0)));
    let mut inner = r.inset(10.0);
    // The note along the bottom, in the muted colour, under a rule.
    if let Some(raw) = note {
        let n = note_words(raw);
        let (size, lines) = wrapped_to_fit(&n, 14.5, inner.width(), note_room(raw, inner.width()));
        let lh = text::line_height(Font::Sans, size);
        let top = inner.max.y - lines.len() as f32 * lh;
        c.line(
            Pt::new(inner.min.x, top - 3.0),
            Pt::new(inner.max.x, top - 3.0),
            Stroke::new(th.panel_edge, 1.0),
        );
        for (i, l) in lines.iter().enumerate() {
            c.text(
                Pt::new(inner.min.x, top + i as f32 * lh),
                l,
                size,
                Anchor::TopLeft,
                Font::Sans,
                th.muted,
            );
        }
        inner = Rect::from_min_max(inner.min, Pt::new(inner.max.x, top - 6.0));
    }
    // A long caption (a lesson's intro) steps down in size until it fits
    // whole, rather than end in "…".
    let fits = |size: f32, n: usize| n as f32 * text::line_height(Font::Sans, size) <= inner.height() + 0.5;
    // Three lines or more are smaller, unless the box was made for them (a
    // projector's).
    let lines = text::wrap(Font::Sans, 18.0, s, inner.width()).len();
    let size = if lines > 2 && !fits(18.0, lines) { 14.5 } else { 18.0 };
    let (size, lines) = wrapped_to_fit(s, size, inner.width(), inner.height());
    let lh = text::line_height(Font::Sans, size);
    let y0 = inner.center().y - lh * lines.len() as f32 / 2.0;
    for (i, l) in lines.iter().enumerate() {
        c.text(
            Pt::new(inner.min.x, y0 + i as f32 * lh),
            l,
            size,
            Anchor::TopLeft,
            Font::Sans,
            th.text,
        );
    }
}

/// `s` wrapped `width` wide at `size`, or smaller (13, 12, then
/// [`SMALLEST_TEXT`]) until its lines fit in `room` high; shortened with
/// "…" only if even that does not.
fn wrapped_to_fit(s: &str, size: f32, width: f32, room: f32) -> (f32, Vec<String>) {
    let fits = |size: f32, n: usize| n as f32 * text::line_height(Font::Sans, size) <= room + 0.5;
    let mut size = size;
    let mut lines = text::wrap(Font::Sans, size, s, width);
    for smaller in [13.0, 12.0, SMALLEST_TEXT] {
        if fits(size, lines.len()) {
            break;
        }
        size = smaller;
        lines = text::wrap(Font::Sans, size, s, width);
    }
    let max = (((room + 0.5) / text::line_height(Font::Sans, size)).floor() as usize).max(1);
    if lines.len() > max {
        lines.truncate(max);
        let last = lines[max - 1].clone() + " …";
        lines[max - 1] = text::ellipsize(Font::Sans, size, &last, width);
    }
    (size, lines)
}

/// A note as the caption panel shows it.
fn note_words(n: &str) -> String {
    format!("Note: {n}")
}

/// The height a note takes `width` wide: its lines at 14.5 px, at most
/// four (a longer note steps down in size to fit them).
fn note_room(n: &str, width: f32) -> f32 {
    let lines = text::wrap(Font::Sans, 14.5, &note_words(n), width).len().clamp(1, 4);
    lines as f32 * text::line_height(Font::Sans, 14.5)
}

/// `s` at `size`, or smaller (down to [`SMALLEST_TEXT`]) if that is what
/// fits in `room`; shortened with "…" only if even that does not.
fn fitted(s: &str, size: f32, room: f32) -> (String, f32) {
    let size = [size, 13.0, 12.0, 11.0, SMALLEST_TEXT]
        .into_iter()
        .filter(|&k| k <= size)
        .find(|&k| text::width(Font::Sans, k, s) <= room)
        .unwrap_or(SMALLEST_TEXT);
    (text::ellipsize(Font::Sans, size, s, room), size)
}

/// One entry of the stack or queue column.
#[derive(Clone, Debug, PartialEq)]
pub struct Entry {
    pub name: String,
    /// The priority queue's key, shown beside the name.
    pub key: Option<f64>,
    /// The replay item it stands for, to highlight and point at.
    pub code: Option<u32>,
}

/// A stack kept bottom first, drawn top first with each item named by
/// `name`; only the entries that fit are named.
pub fn stack_of(
    c: &mut Canvas,
    r: Option<Rect>,
    title: &str,
    top_word: &str,
    stack: &[u32],
    name: impl Fn(u32) -> String,
) {
    let entries = stack.iter().rev().map(|&code| Entry {
        name: name(code),
        key: None,
        code: Some(code),
    });
    stack_lazy(c, r, title, top_word, stack.len(), entries)
}

/// The depth-first stack (top first, the top marked) or the priority queue
/// (nearest first, the next marked).
pub fn stack(c: &mut Canvas, r: Option<Rect>, title: &str, top_word: &str, entries_top_first: &[Entry]) {
    stack_lazy(
        c,
        r,
        title,
        top_word,
        entries_top_first.len(),
        entries_top_first.iter().cloned(),
    )
}

/// As [`stack`], for `n` entries made as they are shown: only those that fit
/// are ever made, however deep the stack.
pub fn stack_lazy(
    c: &mut Canvas,
    r: Option<Rect>,
    title: &str,
    top_word: &str,
    n: usize,
    entries_top_first: impl IntoIterator<Item = Entry>,
) {
    let th = c.theme.clone();
    let Some(r) = r else { return };
    let inner = panel(c, r, title);
    let row = 24.0;
    let fits = ((inner.height() / row).floor() as usize).max(1);
    let shown = if n > fits { fits - 1 } else { n };
    if n == 0 {
        c.text(inner.min, "(empty)", 13.0, Anchor::TopLeft, Font::Sans, th.muted);
    }
    for (i, e) in entries_top_first.into_iter().take(shown).enumerate() {
        let b = Rect::new(inner.min.x, inner.min.y + i as f32 * row, inner.width(), row - 4.0);
        let top = i == 0;
        let stroke = if top {
            Stroke::new(th.active, 2.2)
        } else {
            Stroke::new(th.panel_edge, 1.0)
        };
        let hot = e.code.is_some() && e.code == c.hot;
        let stroke = if hot { Stroke::new(th.current, 2.6) } else { stroke };
        c.rect(b, Some(th.background), Some(stroke));
        if let Some(code) = e.code {
            c.list.targets.push((b, code));
        }
        let key_w = match e.key {
            Some(k) => {
                let r = c.text(
                    Pt::new(b.max.x - 6.0, b.center().y),
                    &fmt_num(k),
                    12.0,
                    Anchor::CenterRight,
                    Font::Mono,
                    th.muted,
                );
                r.width() + 6.0
            }
            None => 0.0,
        };
        let tag_w = if top {
            let r = c.text(
                Pt::new(b.max.x - 6.0 - key_w, b.center().y),
                top_word,
                11.0,
                Anchor::CenterRight,
                Font::Sans,
                th.active,
            );
            r.width() + 6.0
        } else {
            0.0
        };
        let (name, size) = fitted(&e.name, 14.0, b.width() - 12.0 - key_w - tag_w);
        c.text(
            Pt::new(b.min.x + 6.0, b.center().y),
            &name,
            size,
            Anchor::CenterLeft,
            Font::Sans,
            th.text,
        );
    }
    if shown < n {
        let y = inner.min.y + shown as f32 * row + 2.0;
        c.text(
            Pt::new(inner.min.x + 4.0, y),
            &format!("({} more below)", n - shown),
            12.0,
            Anchor::TopLeft,
            Font::Sans,
            th.muted,
        );
    }
}

/// The output so far, numbered from 1, in columns; the newest is bold-framed.
/// If it does not fit, the earliest are summarised.
pub fn output(c: &mut Canvas, r: Option<Rect>, title: &str, items: &[String], newest: bool) {
    output_coded(c, r, title, items, &[], newest)
}

/// As [`output`], with each item's replay code (aligned with `items`), so
/// that a hovered item is highlighted and can be pointed at.
pub fn output_coded(c: &mut Canvas, r: Option<Rect>, title: &str, items: &[String], codes: &[u32], newest: bool) {
    output_lazy(
        c,
        r,
        title,
        items.len(),
        &|k| items[k].clone(),
        &|k| codes.get(k).copied(),
        newest,
    )
}

/// As [`output_coded`], for `n` items named (and coded) as they are shown:
/// only the last few that fit are ever made, however long the output.
#[allow(clippy::too_many_arguments)]
pub fn output_lazy(
    c: &mut Canvas,
    r: Option<Rect>,
    title: &str,
    n: usize,
    item: &dyn Fn(usize) -> String,
    code: &dyn Fn(usize) -> Option<u32>,
    newest: bool,
) {
    let th = c.theme.clone();
    let Some(r) = r else { return };
    let inner = panel(c, r, title);
    let row = 19.0;
    let rows = ((inner.height() / row).floor() as usize).max(1);
    if n == 0 {
        c.text(inner.min, "(nothing yet)", 13.0, Anchor::TopLeft, Font::Sans, th.muted);
        return;
    }
    // Two columns only if the names that could be shown fit in half the width.
    let tail = n.saturating_sub(2 * rows)..n;
    let names: Vec<String> = tail.clone().map(item).collect();
    let widest = names
        .iter()
        .map(|s| text::width(Font::Sans, 14.0, s))
        .fold(0.0, f32::max);
    let cols = if n > rows && widest + 34.0 <= inner.width() / 2.0 {
        2
    } else {
        1
    };
    let cap = rows * cols;
    let (skip, slots) = if n > cap { (n - (cap - 1), cap - 1) } else { (0, n) };
    let col_w = inner.width() / cols as f32;
    let mut slot = 0;
    if skip > 0 {
        // Smaller in a narrow column, or in fewer words, rather than cut.
        let (s, size) = [
            format!("(1–{skip} above)"),
            format!("({skip} above)"),
            format!("(+{skip})"),
        ]
        .iter()
        .map(|w| fitted(w, 12.0, col_w - 4.0))
        .find(|(s, _)| !s.ends_with('…'))
        .unwrap_or_else(|| fitted(&format!("(+{skip})"), 12.0, col_w - 4.0));
        c.text(inner.min, &s, size, Anchor::TopLeft, Font::Sans, th.muted);
        slot = 1;
    }
    for k in skip..skip + slots {
        let s = &names[k - tail.start];
        let (col, rr) = (slot / rows, slot % rows);
        let p = Pt::new(inner.min.x + col as f32 * col_w, inner.min.y + rr as f32 * row);
        let num = format!("{}", k + 1);
        let nr = c.text(
            p + Pt::new(24.0, 0.0),
            &num,
            12.0,
            Anchor::TopRight,
            Font::Mono,
            th.muted,
        );
        let (name, size) = fitted(s, 14.0, col_w - 34.0);
        let tr = c.text(
            Pt::new(nr.max.x + 6.0, p.y - 1.0),
            &name,
            size,
            Anchor::TopLeft,
            Font::Sans,
            th.text,
        );
        if let Some(code) = code(k) {
            let row_r = Rect::from_min_max(Pt::new(nr.min.x, tr.min.y), Pt::new(tr.max.x, tr.max.y));
            c.list.targets.push((row_r, code));
            if c.hot == Some(code) {
                c.rect(row_r.inset(-2.0), None, Some(Stroke::new(th.current, 1.8)));
            }
        }
        if newest && k + 1 == n {
            c.line(
                Pt::new(tr.min.x, tr.max.y),
                Pt::new(tr.max.x, tr.max.y),
                Stroke::new(th.current, 2.0),
            );
        }
        slot += 1;
    }
}

/// Pseudo-code, with the line the step runs highlighted and pointed at.
pub fn code(c: &mut Canvas, r: Option<Rect>, title: &str, lines: &[&str], current: Option<usize>) {
    let th = c.theme.clone();
    let Some(r) = r else { return };
    let inner = panel(c, r, title);
    let mut size = 13.0;
    let widest = lines
        .iter()
        .map(|l| text::width(Font::Mono, 1.0, l))
        .fold(0.0, f32::max);
    if widest * size > inner.width() - 18.0 {
        size = ((inner.width() - 18.0) / widest).max(SMALLEST_TEXT);
    }
    let row = (text::line_height(Font::Mono, size) + 3.0).min(inner.height() / lines.len().max(1) as f32);
    for (i, l) in lines.iter().enumerate() {
        let y = inner.min.y + i as f32 * row;
        if y + row > inner.max.y + 1.0 {
            break;
        }
        if current == Some(i) {
            c.rect(
                Rect::new(inner.min.x, y, inner.width(), row),
                Some(th.code_highlight),
                None,
            );
            let m = Pt::new(inner.min.x + 3.0, y + row / 2.0);
            c.polygon(
                vec![m + Pt::new(0.0, -5.0), m + Pt::new(8.0, 0.0), m + Pt::new(0.0, 5.0)],
                th.current,
                None,
            );
        }
        // (Half a pixel of slack: the widest line fits exactly, give or take
        // rounding, at the size worked out for it.)
        let l = text::ellipsize(Font::Mono, size, l, inner.width() - 17.5);
        if !l.trim().is_empty() {
            c.text(
                Pt::new(inner.min.x + 16.0, y + row / 2.0),
                &l,
                size,
                Anchor::CenterLeft,
                Font::Mono,
                th.text,
            );
        }
    }
}

/// A number as the slides print it: at most three decimals, no trailing zeros.
pub fn fmt_num(x: f64) -> String {
    if !x.is_finite() {
        return if x > 0.0 { "∞".into() } else { "–".into() };
    }
    let s = format!("{x:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::display::Item;
    use crate::render::ThemeName;

    /// A title too long for its panel wraps: every word is drawn, none is
    /// cut, and the content starts below the last line.
    #[test]
    fn a_long_panel_title_wraps_and_pushes_the_content_down() {
        let theme = ThemeName::Light.theme();
        let title = "Sides of the splitter's line, in the order found";
        for width in [150.0, 400.0] {
            let mut c = Canvas::new(800, 400, &theme);
            let inner = panel(&mut c, Rect::new(10.0, 10.0, width, 300.0), title);
            let texts: Vec<(String, f32)> = c
                .finish()
                .items
                .iter()
                .filter_map(|it| match it {
                    Item::Text(t) => Some((t.text.clone(), t.pos.y)),
                    _ => None,
                })
                .collect();
            let words: Vec<&str> = texts.iter().flat_map(|(t, _)| t.split_whitespace()).collect();
            assert_eq!(words.join(" "), title, "at {width}");
            assert!(texts.iter().all(|(t, _)| !t.contains('…')));
            let last = texts.iter().map(|(_, y)| *y).fold(f32::MIN, f32::max);
            assert!(inner.min.y >= last + text::line_height(Font::Sans, TITLE), "at {width}");
            assert_eq!(texts.len() > 1, width < 300.0, "at {width}: {texts:?}");
        }
    }
}
