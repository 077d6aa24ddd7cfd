//! A handout to print: six frames a page in two columns, each with its
//! caption beneath (and the lecturer's note, with `--notes slide`: students
//! get the handout), on A4 or Letter. In a deck of
//! several lessons each lesson starts a page, headed by its title and intro.

use super::deck::{Deck, Drawn, Slide};
use super::Paper;
use super::{ExportError, Job};
use crate::render::display::{Anchor, DisplayList, Font, Item, Pt, Rect, Rgba, Stroke, Text};
use crate::render::pdf::Pdf;
use crate::render::{text, Style, Theme};

const MARGIN: f32 = 40.0;
const GAP_X: f32 = 20.0;
const GAP_Y: f32 = 14.0;
const HEADER: f32 = 22.0;
const FOOTER: f32 = 18.0;
/// Caption and note sizes, in points: small print, as a handout's notes are.
const CAPTION_PT: f32 = 8.5;
const NOTE_PT: f32 = 8.0;
const TITLE_PT: f32 = 16.0;
const INTRO_PT: f32 = 9.5;
const ROWS: usize = 3;
const COLS: usize = 2;

/// Where things go on a page.
struct Geometry {
    page: (f32, f32),
    cell_w: f32,
    frame_h: f32,
    row_h: f32,
}

impl Geometry {
    fn new(paper: Paper, frame: (u32, u32)) -> Geometry {
        let page = paper.size();
        let cell_w = (page.0 - 2.0 * MARGIN - GAP_X) / COLS as f32;
        let row_h = (page.1 - 2.0 * MARGIN - HEADER - FOOTER - (ROWS - 1) as f32 * GAP_Y) / ROWS as f32;
        let frame_h = (cell_w * frame.1 as f32 / frame.0 as f32).min(row_h * 0.7);
        Geometry {
            page,
            cell_w,
            frame_h,
            row_h,
        }
    }
}

/// One page being filled.
struct Sheet {
    /// The page's own text and lines, in points.
    list: DisplayList,
    frames: Vec<(DisplayList, Pt, f32)>,
    /// Where the next row starts, and how many cells the current row holds.
    y: f32,
    col: usize,
}

fn line(
    list: &mut DisplayList,
    pos: Pt,
    s: &str,
    size: f32,
    font: Font,
    color: crate::render::display::Rgba,
    anchor: Anchor,
) {
    list.push(Item::Text(Text {
        pos,
        text: s.to_string(),
        size,
        anchor,
        font,
        color,
    }));
}

/// Lines of text down from `y`, `leading` times the line height apart;
/// returns where the next line would go.
fn paragraph(
    list: &mut DisplayList,
    x: f32,
    mut y: f32,
    lines: &[String],
    size: f32,
    color: Rgba,
    leading: f32,
) -> f32 {
    for l in lines {
        line(list, Pt::new(x, y), l, size, Font::Sans, color, Anchor::TopLeft);
        y += text::line_height(Font::Sans, size) * leading;
    }
    y
}

/// Wraps `s` into at most `max_lines` lines of `width`, the last ending in
/// an ellipsis if some of it is left out.
fn lines(s: &str, size: f32, width: f32, max_lines: usize) -> Vec<String> {
    let mut out = text::wrap(Font::Sans, size, s, width);
    if out.len() > max_lines {
        out.truncate(max_lines);
        if let Some(last) = out.last_mut() {
            *last = text::ellipsize(Font::Sans, size, &format!("{last} …"), width);
        }
    }
    out
}

struct Writer<'a> {
    pdf: Pdf,
    g: Geometry,
    theme: &'a Theme,
    sheet: Option<Sheet>,
    page_no: usize,
    /// The title of the lesson on the page, for its header.
    running: String,
}

impl Writer<'_> {
    fn new_sheet(&mut self) -> Sheet {
        let (w, h) = self.g.page;
        let mut list = DisplayList::new(w.ceil() as u32, h.ceil() as u32, self.theme.background);
        self.page_no += 1;
        line(
            &mut list,
            Pt::new(MARGIN, MARGIN),
            &text::ellipsize(Font::Sans, 10.0, &self.running, w - 2.0 * MARGIN - 60.0),
            10.0,
            Font::Sans,
            self.theme.muted,
            Anchor::TopLeft,
        );
        line(
            &mut list,
            Pt::new(w - MARGIN, h - MARGIN - 10.0),
            &format!("{}", self.page_no),
            9.0,
            Font::Sans,
            self.theme.muted,
            Anchor::TopRight,
        );
        list.push(Item::Line {
            a: Pt::new(MARGIN, MARGIN + HEADER - 6.0),
            b: Pt::new(w - MARGIN, MARGIN + HEADER - 6.0),
            stroke: Stroke::new(self.theme.panel_edge, 0.5),
        });
        Sheet {
            list,
            frames: Vec::new(),
            y: MARGIN + HEADER,
            col: 0,
        }
    }

    fn flush(&mut self) {
        if let Some(sheet) = self.sheet.take() {
            let (w, h) = self.g.page;
            self.pdf.page(w, h, |p| {
                p.list(&sheet.list, 1.0, Pt::ZERO);
                for (f, at, scale) in &sheet.frames {
                    p.list(f, *scale, *at);
                }
            });
        }
    }

    /// Where the page ends for rows.
    fn bottom(&self) -> f32 {
        self.g.page.1 - MARGIN - FOOTER
    }

    /// A lesson's title and intro, on a page of its own start.
    fn lesson_head(&mut self, title: &str, intro: &str) {
        self.flush();
        self.running = title.to_string();
        let mut sheet = self.new_sheet();
        let width = self.g.page.0 - 2.0 * MARGIN;
        let th = self.theme;
        let y = paragraph(
            &mut sheet.list,
            MARGIN,
            sheet.y,
            &lines(title, TITLE_PT, width, 2),
            TITLE_PT,
            th.text,
            1.0,
        );
        let y = paragraph(
            &mut sheet.list,
            MARGIN,
            y + 4.0,
            &lines(intro, INTRO_PT, width, 8),
            INTRO_PT,
            th.text,
            1.1,
        );
        sheet.y = y + GAP_Y;
        self.sheet = Some(sheet);
    }

    fn frame(&mut self, d: Drawn, number: usize) {
        let fits = |s: &Sheet, bottom: f32, row_h: f32| s.col > 0 || s.y + row_h <= bottom + 0.5;
        let (bottom, row_h) = (self.bottom(), self.g.row_h);
        if self.sheet.as_ref().is_none_or(|s| !fits(s, bottom, row_h)) {
            self.flush();
            let s = self.new_sheet();
            self.sheet = Some(s);
        }
        let g = &self.g;
        let theme = self.theme;
        let Some(sheet) = self.sheet.as_mut() else { return };
        let x = MARGIN + sheet.col as f32 * (g.cell_w + GAP_X);
        let y = sheet.y;
        let scale = (g.cell_w / d.list.width as f32).min(g.frame_h / d.list.height as f32);
        let fw = d.list.width as f32 * scale;
        let fh = d.list.height as f32 * scale;
        sheet.list.push(Item::Rect {
            rect: Rect::new(x - 0.25, y - 0.25, fw + 0.5, fh + 0.5),
            fill: None,
            stroke: Some(Stroke::new(theme.panel_edge, 0.5)),
        });
        // The caption and note share the rest of the cell, the caption first.
        let ty = y + fh + 5.0;
        let room = y + g.row_h - ty;
        let cap_lh = text::line_height(Font::Sans, CAPTION_PT);
        let note_lh = text::line_height(Font::Sans, NOTE_PT);
        let note_lines = d.note.as_deref().map_or(Vec::new(), |n| {
            lines(
                &format!("Note: {n}"),
                NOTE_PT,
                g.cell_w,
                ((room * 0.45) / note_lh).floor().max(1.0) as usize,
            )
        });
        let note_h = note_lines.len() as f32 * note_lh + if note_lines.is_empty() { 0.0 } else { 3.0 };
        let cap_max = ((room - note_h) / cap_lh).floor().max(1.0) as usize;
        let label = format!("{number}. {}", d.caption);
        let ty = paragraph(
            &mut sheet.list,
            x,
            ty,
            &lines(&label, CAPTION_PT, g.cell_w, cap_max),
            CAPTION_PT,
            theme.text,
            1.0,
        );
        paragraph(&mut sheet.list, x, ty + 3.0, &note_lines, NOTE_PT, theme.muted, 1.0);
        sheet.frames.push((d.list, Pt::new(x, y), scale));
        sheet.col += 1;
        if sheet.col == COLS {
            sheet.col = 0;
            sheet.y += g.row_h + GAP_Y;
        }
    }
}

pub fn write(deck: &Deck, job: &Job, style: &Style, tick: &dyn Fn()) -> Result<Vec<u8>, ExportError> {
    let mut w = Writer {
        pdf: Pdf::new(&deck.title()),
        g: Geometry::new(job.paper, job.size),
        theme: &style.theme,
        sheet: None,
        page_no: 0,
        running: deck.title(),
    };
    deck.each(
        style,
        job.workers(),
        |_| (),
        |mut d, ()| {
            // Students get the handout: a note only where the lecturer asks.
            if job.notes != super::Notes::Slide {
                d.note = None;
            }
            match d.slide {
                Slide::Cover => {
                    let c = deck.cover.as_ref().expect("a cover slide comes with its cover");
                    let under: Vec<&str> = [c.subtitle.as_deref(), c.date.as_deref()]
                        .into_iter()
                        .flatten()
                        .collect();
                    w.lesson_head(&c.title, &under.join(" · "));
                }
                Slide::Title(k) => {
                    let l = deck.parts[k].lesson;
                    w.lesson_head(&l.title, &l.intro);
                }
                Slide::Frame { frame, .. } => w.frame(d, frame + 1),
            }
            tick();
            Ok(())
        },
    )?;
    w.flush();
    w.pdf.finish().map_err(ExportError)
}
