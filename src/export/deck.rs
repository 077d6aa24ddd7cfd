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

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Slide {
    /// The title slide of part `.0`.
    Title(usize),
    /// Frame `frame` (0-based) of part `part`.
    Frame { part: usize, frame: usize },
}

/// A slide, drawn.
pub struct Drawn {
    pub slide: Slide,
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
}

impl<'a> Deck<'a> {
    /// The deck of `parts` for `format`: a handout shows each caption under
    /// its frame, so its frames leave theirs out. (An HTML deck shows the
    /// same slides as the PDF of the same export.)
    pub fn new(parts: Vec<Part<'a>>, format: super::Format) -> Deck<'a> {
        Deck {
            parts,
            captions_beneath: format == super::Format::Handout,
        }
    }

    /// Whether each lesson is opened by a title slide: when there are several.
    pub fn has_titles(&self) -> bool {
        self.parts.len() > 1
    }

    pub fn slides(&self) -> Vec<Slide> {
        let mut out = Vec::new();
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

    /// The document's title: the lesson's, or each lesson's in turn.
    pub fn title(&self) -> String {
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
                    for &slide in slides.iter().skip(w).step_by(workers) {
                        let d = self.draw(slide, style, &mut cursors);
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

    fn draw(&self, slide: Slide, style: &Style, cursors: &mut [Option<Frames>]) -> Drawn {
        match slide {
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
                Drawn {
                    slide,
                    list: if self.captions_beneath {
                        f.draw_without(style, Panel::Caption)
                    } else {
                        f.draw(style)
                    },
                    caption: f.caption(),
                    note: f.note().map(String::from),
                    phase: f.phase().name(),
                }
            }
        }
    }
}
