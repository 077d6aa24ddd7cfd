//! A deck: the chosen frames of one or more lessons, in order, each lesson
//! opened by its title slide when there are several. The slides are drawn
//! on every core and handed to the writer in order, a few at a time, so a
//! long deck never sits in memory whole.

use super::ExportError;
use crate::lesson::Lesson;
use crate::render::display::DisplayList;
use crate::render::title::{self, TitleSlide};
use crate::render::{Frames, Panel, Style};
use crate::run::Outcome;
use std::sync::mpsc;

/// One lesson of a deck.
pub struct Part<'a> {
    pub lesson: &'a Lesson,
    pub outcome: &'a Outcome,
    /// Where it came from, as the user named it.
    pub source: String,
    /// Its 0-based frames, in order.
    pub frames: Vec<usize>,
}

/// A lecture's own title page, first in its deck (`--title`,
/// `--subtitle`, `--date`); its title is the document's.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Cover {
    pub title: String,
    pub subtitle: Option<String>,
    pub date: Option<String>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Slide {
    /// The lecture's title page.
    Cover,
    /// The title slide of part `.0`.
    Title(usize),
    /// Frame `frame` (0-based) of part `part`.
    Frame { part: usize, frame: usize },
}

/// A slide, drawn.
pub struct Drawn {
    pub slide: Slide,
    /// Its place in the deck, from 0.
    pub index: usize,
    pub list: DisplayList,
    /// The frame's caption (a title slide's is the lesson's title).
    pub caption: String,
    /// The lecturer's note on the frame.
    pub note: Option<String>,
    /// "scene", "build" or "query"; "title" for a title slide.
    pub phase: &'static str,
}

pub struct Deck<'a> {
    pub parts: Vec<Part<'a>>,
    /// Whether the frames leave out their caption panel, because the page
    /// shows the caption under them.
    pub captions_beneath: bool,
    /// The lecture's title page, if it has one.
    pub cover: Option<Cover>,
    /// Whether each frame carries its slide number, "48 / 239" (a deck to
    /// present from: PDF and HTML).
    pub numbered: bool,
}

impl<'a> Deck<'a> {
    /// The deck of `parts` for `format`: a handout shows each caption under
    /// its frame, so its frames leave theirs out. (An HTML deck shows the
    /// same slides as the PDF of the same export.)
    pub fn new(parts: Vec<Part<'a>>, format: super::Format) -> Deck<'a> {
        Deck {
            parts,
            captions_beneath: format == super::Format::Handout,
            cover: None,
            numbered: matches!(format, super::Format::Pdf | super::Format::Html | super::Format::Pptx),
        }
    }

    /// The deck opened by a lecture's title page.
    pub fn with_cover(mut self, cover: Option<Cover>) -> Deck<'a> {
        self.cover = cover;
        self
    }

    /// Whether each lesson is opened by a title slide: when there are several.
    pub fn has_titles(&self) -> bool {
        self.parts.len() > 1
    }

    pub fn slides(&self) -> Vec<Slide> {
        let mut out = Vec::new();
        if self.cover.is_some() {
            out.push(Slide::Cover);
        }
        for (k, p) in self.parts.iter().enumerate() {
            if self.has_titles() {
                out.push(Slide::Title(k));
            }
            out.extend(p.frames.iter().map(|&frame| Slide::Frame { part: k, frame }));
        }
        out
    }

    /// The frames, without the title slides.
    pub fn frame_count(&self) -> usize {
        self.parts.iter().map(|p| p.frames.len()).sum()
    }

    /// The document's title: the lecture's, or the lesson's, or each
    /// lesson's in turn.
    pub fn title(&self) -> String {
        if let Some(c) = &self.cover {
            return c.title.clone();
        }
        self.parts
            .iter()
            .map(|p| p.lesson.title.as_str())
            .collect::<Vec<_>>()
            .join(" · ")
    }

    /// Draws every slide in `style` on up to `workers` threads, turns each
    /// into what the writer needs with `prepare` (there too), and hands the
    /// results to `take` in order. Stops at the first error `take` returns.
    pub fn each<T: Send>(
        &self,
        style: &Style,
        workers: usize,
        prepare: impl Fn(&Drawn) -> T + Sync,
        mut take: impl FnMut(Drawn, T) -> Result<(), ExportError>,
    ) -> Result<(), ExportError> {
        let slides = self.slides();
        let workers = workers.clamp(1, slides.len().max(1));
        std::thread::scope(|s| {
            // Worker w draws slides w, w + W, w + 2W, ...; the writer takes
            // them round the workers, so they arrive in order, and each
            // worker runs at most a few slides ahead.
            let mut inboxes = Vec::new();
            for w in 0..workers {
                let (tx, rx) = mpsc::sync_channel::<(Drawn, T)>(2);
                inboxes.push(rx);
                let (slides, prepare) = (&slides, &prepare);
                s.spawn(move || {
                    let mut cursors: Vec<Option<Frames>> = self.parts.iter().map(|_| None).collect();
                    for (i, &slide) in slides.iter().enumerate().skip(w).step_by(workers) {
                        let d = self.draw(i, slide, slides.len(), style, &mut cursors);
                        let t = prepare(&d);
                        if tx.send((d, t)).is_err() {
                            return;
                        }
                    }
                });
            }
            for i in 0..slides.len() {
                let Ok((d, t)) = inboxes[i % workers].recv() else {
                    return Err(ExportError("a drawing thread stopped early".into()));
                };
                take(d, t)?;
            }
            Ok(())
        })
    }

    fn draw(&self, index: usize, slide: Slide, of: usize, style: &Style, cursors: &mut [Option<Frames>]) -> Drawn {
        match slide {
            Slide::Cover => {
                let c = self.cover.as_ref().expect("a deck with a cover slide has a cover");
                Drawn {
                    slide,
                    index,
                    list: title::cover(&c.title, c.subtitle.as_deref(), c.date.as_deref(), style),
                    caption: c.title.clone(),
                    note: None,
                    phase: "title",
                }
            }
            Slide::Title(k) => {
                let p = &self.parts[k];
                let list = title::draw(
                    &TitleSlide {
                        title: &p.lesson.title,
                        intro: &p.lesson.intro,
                        kind: p.lesson.scene.kind(),
                        frames: p.frames.len(),
                        part: k + 1,
                        of: self.parts.len(),
                    },
                    style,
                );
                Drawn {
                    slide,
                    index,
                    list,
                    caption: p.lesson.title.clone(),
                    note: None,
                    phase: "title",
                }
            }
            Slide::Frame { part, frame } => {
                let p = &self.parts[part];
                let f = cursors[part].get_or_insert_with(|| Frames::new(p.lesson, p.outcome));
                f.seek(frame);
                let number = self.numbered.then_some((index + 1, of));
                Drawn {
                    slide,
                    index,
                    list: f.draw_slide(style, self.captions_beneath.then_some(Panel::Caption), number),
                    caption: f.caption(),
                    note: f.note().map(String::from),
                    phase: f.phase().name(),
                }
            }
        }
    }
}
