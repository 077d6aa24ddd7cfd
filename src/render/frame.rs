//! The frames of a lesson, drawn whole: the header and caption that every
//! lesson shares, around the panels its structure's [`FrameSource`] draws.

use super::canvas::Canvas;
use super::display::DisplayList;
use super::layout::{self, Layout};
use super::preset::{Panel, Panels, Preset};
use super::source::{FrameSource, Phase};
use super::theme::Theme;
use crate::geom::Aabb;
use crate::lesson::Lesson;
use crate::run::Outcome;

/// Options for drawing a frame.
#[derive(Clone, Debug)]
pub struct Style {
    pub width: u32,
    pub height: u32,
    pub theme: Theme,
    /// A hovered item (a replay code) to highlight everywhere it appears.
    pub hot: Option<u32>,
    /// Where the panels divide.
    pub split: Split,
    /// A world box for the scene view to show instead of fitting the scene:
    /// the app pins the view while a handle is dragged, so that the scene
    /// cannot move under the pointer as its bounds change.
    pub pin: Option<Aabb>,
    /// The least scale from the layout's logical pixels to the frame's: the
    /// app's canvas keeps its text at least this large (see
    /// [`super::layout::Layout::canvas_size`]); 0 for slides, which scale to fit.
    pub min_scale: f32,
    /// For a screen or a lecture hall.
    pub preset: Preset,
    /// The panels to draw; `None` for the preset's own choice (every panel
    /// on a screen; on a projector the scene, the caption and the panel
    /// that matters in the frame's phase).
    pub panels: Option<Panels>,
}

/// The panel divisions, as fractions: the scene's share of the width, and
/// the tree's share of the height beside it.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Split {
    pub scene: f32,
    pub tree: f32,
}

impl Default for Split {
    fn default() -> Self {
        Split {
            scene: 0.49,
            tree: 0.47,
        }
    }
}

impl Split {
    /// Kept within bounds that leave every panel usable.
    pub fn clamped(self) -> Split {
        Split {
            scene: self.scene.clamp(0.3, 0.62),
            tree: self.tree.clamp(0.2, 0.8),
        }
    }
}

/// A cursor over the frames of one run of a lesson. It owns what it shows
/// (the run is shared), so it can live as long as its session.
pub struct Frames {
    title: String,
    intro: String,
    source: Box<dyn FrameSource>,
    /// The lecturer's notes by frame, in frame order.
    notes: Vec<(usize, String)>,
}

impl Frames {
    pub fn new(lesson: &Lesson, outcome: &Outcome) -> Self {
        Frames {
            title: lesson.title.clone(),
            intro: lesson.intro.clone(),
            source: outcome.frames(),
            // A note an edit has left without its step is not shown (the
            // command line refuses such a lesson with the reason).
            notes: crate::run::place_notes(lesson, outcome, "").unwrap_or_default(),
        }
    }

    /// The lecturer's note on the frame shown now, if any.
    pub fn note(&self) -> Option<&str> {
        let f = self.frame();
        self.notes
            .binary_search_by_key(&f, |n| n.0)
            .ok()
            .map(|k| self.notes[k].1.as_str())
    }

    /// The number of frames: one for the scene, then one per step.
    pub fn len(&self) -> usize {
        self.source.len()
    }

    /// Takes over what `old`, the cursor of the run this one re-ran, has
    /// replayed of the steps both share.
    pub fn adopt(&mut self, old: Frames) {
        self.source.adopt(old.source);
    }

    pub fn is_empty(&self) -> bool {
        false
    }

    /// The number of build steps and of query steps that the frames show.
    pub fn phase_lengths(&self) -> (usize, usize) {
        self.source.phase_lengths()
    }

    /// The op of frame `f`'s step, as the trace names it (none for frame 0,
    /// the intro).
    pub fn op_at(&self, f: usize) -> Option<&'static str> {
        self.source.op_at(f)
    }

    /// Every op this lesson's kind of step can be.
    pub fn ops(&self) -> &'static [&'static str] {
        self.source.ops()
    }

    /// The step predict mode asks about: the next pop or dequeue (or visit),
    /// as (its frame, its item).
    pub fn next_event(&self) -> Option<(usize, u32)> {
        self.source.next_event()
    }

    /// The last pop or dequeue (or visit) before this frame.
    pub fn prev_event(&self) -> Option<(usize, u32)> {
        self.source.prev_event()
    }

    /// What predict mode asks about the next event.
    pub fn question(&self) -> Option<&'static str> {
        self.source.question()
    }

    /// A replay item's name.
    pub fn item_name(&self, code: u32) -> String {
        self.source.item_name(code)
    }

    /// Moves to frame `f` (clamped to the last).
    pub fn seek(&mut self, f: usize) {
        self.source.seek(f)
    }

    /// The frame shown now.
    pub fn frame(&self) -> usize {
        self.source.frame()
    }

    /// The phase of the frame shown now.
    pub fn phase(&self) -> Phase {
        self.source.phase()
    }

    /// The replay item the current step concerns, if any (a node, a
    /// fragment, a point or a cell).
    pub fn current_item(&self) -> Option<u32> {
        self.source.current_item()
    }

    /// The caption of the frame shown now.
    pub fn caption(&self) -> String {
        if self.frame() == 0 {
            self.intro.clone()
        } else {
            self.source.caption()
        }
    }

    /// Draws the frame shown now.
    /// The panels frame `self.frame()` shows in `style`.
    pub fn panels(&self, style: &Style) -> Panels {
        style.panels.unwrap_or_else(|| match style.preset {
            Preset::Screen => Panels::ALL,
            Preset::Projector => Panels::of(&[Panel::Scene, Panel::Caption, self.source.main_panel()]),
        })
    }

    pub fn draw(&self, style: &Style) -> DisplayList {
        let caption = self.caption();
        let phase = match self.phase() {
            Phase::Intro => "the scene",
            Phase::Build => "build",
            Phase::Query => "query",
        };
        let counter = format!("{} · frame {} of {}", phase, self.frame() + 1, self.len());
        let note = self.note();
        let texts = layout::FrameTexts {
            title: &self.title,
            counter: &counter,
            caption: &caption,
            note,
        };
        let (lay, s) = Layout::for_frame(
            style.width,
            style.height,
            style.split,
            style.min_scale,
            style.preset,
            self.panels(style),
            &texts,
        );
        let mut c = Canvas::new(lay.width.ceil() as u32, lay.height.ceil() as u32, &style.theme);
        c.hot = style.hot;
        c.pin = style.pin;
        layout::header(&mut c, lay.header, &self.title, &counter);
        if let Some(r) = lay.caption {
            layout::caption(&mut c, r, &caption, note);
        }
        self.source.draw(&mut c, &lay, style.hot);
        let mut list = c.finish().scaled(s, style.width, style.height);
        list.thicken(style.preset.min_line() * s);
        if style.preset == Preset::Projector {
            list.enlarge_text(layout::SMALLEST_TEXT * s);
        }
        list.heavy = style.preset.heavy_text();
        list
    }
}
