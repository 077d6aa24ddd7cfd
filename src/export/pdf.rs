//! A deck as one vector PDF, a page per slide, for presenting (Beamer and
//! PowerPoint import it page by page). A viewer's page box shows each
//! page's slide number, and its outline has a bookmark per lesson and per
//! phase. The lecturer's notes go where `--notes` says: a notes page after
//! each slide (`pages`), or a `.pdfpc` file beside the PDF for the pdfpc
//! presenter console (`pdfpc`, written by [`super::export_deck`]).

use super::deck::{Deck, Drawn, Slide};
use super::{ExportError, Job, Notes};
use crate::render::display::{Anchor, DisplayList, Font, Item, Pt, Rect, Stroke, Text};
use crate::render::pdf::{Bookmark, Pdf, PT_PER_PX};
use crate::render::{text, Style};
use serde_json::json;

/// A PDF deck, and for `--notes pdfpc` the `.pdfpc` file that goes beside it.
pub fn write(deck: &Deck, job: &Job, style: &Style, tick: &dyn Fn()) -> Result<(Vec<u8>, Option<String>), ExportError> {
    let mut pdf = Pdf::new(&deck.title());
    let mut outline = Outline::default();
    let mut pdfpc = Vec::new();
    deck.each(
        style,
        job.workers(),
        |_| (),
        |d, ()| {
            let label = (d.index + 1).to_string();
            let page = pdf.list_page_labelled(&d.list, Some(&label));
            outline.add(deck, &d, page);
            let mut entry = json!({ "idx": page, "label": label, "overlay": 0 });
            if let Some(n) = &d.note {
                entry["note"] = json!(n);
            }
            pdfpc.push(entry);
            if job.notes == Notes::Pages && matches!(d.slide, Slide::Frame { .. }) {
                notes_page(&mut pdf, &d, &label, style);
            }
            tick();
            Ok(())
        },
    )?;
    pdf.outline(outline.marks);
    let sidecar = (job.notes == Notes::Pdfpc).then(|| {
        let file = json!({ "pdfpcFormat": 2, "disableMarkdown": true, "pages": pdfpc });
        serde_json::to_string_pretty(&file).expect("JSON values serialize") + "\n"
    });
    Ok((pdf.finish().map_err(ExportError)?, sidecar))
}

/// The outline as it is built: a bookmark per lesson (at its title slide,
/// or its first frame), and under it one per phase, at its first frame.
#[derive(Default)]
struct Outline {
    marks: Vec<Bookmark>,
    part: Option<usize>,
    phase: Option<&'static str>,
}

impl Outline {
    fn add(&mut self, deck: &Deck, d: &Drawn, page: usize) {
        let part = match d.slide {
            Slide::Cover => return,
            Slide::Title(k) | Slide::Frame { part: k, .. } => k,
        };
        if self.part != Some(part) {
            self.part = Some(part);
            self.phase = None;
            self.marks.push(Bookmark {
                text: deck.parts[part].lesson.title.clone(),
                page,
                children: Vec::new(),
            });
        }
        if matches!(d.slide, Slide::Frame { .. }) && self.phase != Some(d.phase) {
            self.phase = Some(d.phase);
            let text = match d.phase {
                "scene" => "The scene",
                "build" => "Build",
                _ => "Query",
            };
            if let Some(m) = self.marks.last_mut() {
                m.children.push(Bookmark {
                    text: text.into(),
                    page,
                    children: Vec::new(),
                });
            }
        }
    }
}

/// A notes page after slide `label`, as Beamer's are: the slide at half its
/// size, and under it the lecturer's note at a size to read from a lectern.
fn notes_page(pdf: &mut Pdf, d: &Drawn, label: &str, style: &Style) {
    let (w, h) = (d.list.width as f32, d.list.height as f32);
    let s = (w / 1280.0).min(h / 720.0);
    let mut page = DisplayList::new(d.list.width, d.list.height, style.theme.background);
    let margin = 40.0 * s;
    let thumb = 0.5;
    let frame = Rect::new(margin, margin, w * thumb, h * thumb);
    page.push(Item::Rect {
        rect: frame.inset(-1.0),
        fill: None,
        stroke: Some(Stroke::new(style.theme.panel_edge, 1.5 * s)),
    });
    let mut put = |y: f32, s_: &str, size: f32, color| {
        page.push(Item::Text(Text {
            pos: Pt::new(margin, y),
            text: s_.to_string(),
            size,
            anchor: Anchor::TopLeft,
            font: Font::Sans,
            color,
        }));
    };
    let size = 24.0 * s;
    let lh = text::line_height(Font::Sans, size) * 1.15;
    let mut y = frame.max.y + margin * 0.75;
    put(y, &format!("Notes · slide {label}"), 16.0 * s, style.theme.muted);
    y += text::line_height(Font::Sans, 16.0 * s) + 8.0 * s;
    let (words, color) = match &d.note {
        Some(n) => (n.as_str(), style.theme.text),
        None => ("No note on this slide.", style.theme.muted),
    };
    for l in text::wrap(Font::Sans, size, words, w - 2.0 * margin) {
        if y + lh > h - margin * 0.5 {
            break;
        }
        put(y, &l, size, color);
        y += lh;
    }
    let (pw, ph) = (w * PT_PER_PX, h * PT_PER_PX);
    pdf.page_labelled(pw, ph, Some(&format!("{label} notes")), |p| {
        p.list(&page, PT_PER_PX, Pt::ZERO);
        p.list(
            &d.list,
            PT_PER_PX * thumb,
            Pt::new(margin * PT_PER_PX, margin * PT_PER_PX),
        );
    });
}
