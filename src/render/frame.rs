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
    /// Whether the lecturer's note is drawn on the frame, under the caption
    /// (the sandbox, and `export --notes slide`). A note stays with the
    /// lecturer otherwise: a slide the hall sees never shows it.
    pub notes: bool,
}

impl Style {
    /// A slide's style: `width × height` in `theme`, the screen preset with
    /// its own panels, nothing hovered or pinned.
    pub fn slide(width: u32, height: u32, theme: super::ThemeName) -> Style {
        Style {
            width,
            height,
            theme: theme.theme(),
            hot: None,
            split: Split::default(),
            pin: None,
            min_scale: 0.0,
            preset: Preset::Screen,
            panels: None,
            notes: false,
        }
    }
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
    /// Where the lesson shows only some steps (`show_steps`): the source's
    /// frames that are shown, in order, the first and the last always
    /// among them. `None`: every frame.
    shown: Option<Vec<usize>>,
}

impl Frames {
    pub fn new(lesson: &Lesson, outcome: &Outcome) -> Self {
        let source = outcome.frames();
        let shown = (!lesson.show_steps.is_empty()).then(|| {
            let last = source.len().saturating_sub(1);
            (0..source.len())
                .filter(|&f| {
                    f == 0
                        || f == last
                        || source
                            .op_at(f)
                            .is_some_and(|op| lesson.show_steps.iter().any(|s| s == op))
                })
                .collect::<Vec<usize>>()
        });
        // A note an edit has left without its step is not shown (the
        // command line refuses such a lesson with the reason). A note on a
        // step not shown goes to the next frame shown.
        let mut notes = crate::run::place_notes(lesson, outcome, "").unwrap_or_default();
        if let Some(sh) = &shown {
            for n in &mut notes {
                n.0 = sh.partition_point(|&f| f < n.0).min(sh.len() - 1);
            }
            notes.dedup_by_key(|n| n.0);
        }
        Frames {
            title: lesson.title.clone(),
            intro: lesson.intro.clone(),
            source,
            notes,
            shown,
        }
    }

    /// The source's frame for frame `f`.
    fn source_frame(&self, f: usize) -> usize {
        match &self.shown {
            Some(sh) => sh[f.min(sh.len() - 1)],
            None => f,
        }
    }

    /// The frame that shows source frame `sf`, or the first after it.
    fn frame_of(&self, sf: usize) -> usize {
        match &self.shown {
            Some(sh) => sh.partition_point(|&f| f < sf).min(sh.len() - 1),
            None => sf,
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

    /// The number of frames: one for the scene, then one per step (or
    /// per step the lesson shows).
    pub fn len(&self) -> usize {
        self.shown.as_ref().map_or_else(|| self.source.len(), Vec::len)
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
        let (build, query) = self.source.phase_lengths();
        match &self.shown {
            None => (build, query),
            Some(sh) => {
                let b = sh.iter().filter(|&&f| (1..=build).contains(&f)).count();
                (b, sh.len() - 1 - b)
            }
        }
    }

    /// The op of frame `f`'s step, as the trace names it (none for frame 0,
    /// the intro).
    pub fn op_at(&self, f: usize) -> Option<&'static str> {
        self.source.op_at(self.source_frame(f))
    }

    /// Every op this lesson's kind of step can be.
    pub fn ops(&self) -> &'static [&'static str] {
        self.source.ops()
    }

    /// The step predict mode asks about: the next pop or dequeue (or visit),
    /// as (its frame, its item).
    pub fn next_event(&self) -> Option<(usize, u32)> {
        self.source.next_event().map(|(f, item)| (self.frame_of(f), item))
    }

    /// The last pop or dequeue (or visit) before this frame.
    pub fn prev_event(&self) -> Option<(usize, u32)> {
        let (f, item) = self.source.prev_event()?;
        let k = self.frame_of(f);
        // (The last frame shown at or before it.)
        let k = match &self.shown {
            Some(sh) if sh[k] > f => k.saturating_sub(1),
            _ => k,
        };
        Some((k, item))
    }

    /// The frame where predict mode asks about the next event: this one, or
    /// the first that shows its answer.
    pub fn question_frame(&self) -> Option<usize> {
        self.source.question_frame().map(|f| self.frame_of(f))
    }

    /// What predict mode asks about the next event.
    pub fn question(&self) -> Option<&'static str> {
        self.source.question()
    }

    /// How a student answers predict mode's questions.
    pub fn answer_hint(&self) -> &'static str {
        self.source.answer_hint()
    }

    /// Whether clicking the item `code` answers an event whose answer is
    /// `answer` (a pair, say, by either of its objects).
    pub fn accepts(&self, answer: u32, code: u32) -> bool {
        self.source.accepts(answer, code)
    }

    /// A replay item's name.
    pub fn item_name(&self, code: u32) -> String {
        self.source.item_name(code)
    }

    /// Moves to frame `f` (clamped to the last).
    pub fn seek(&mut self, f: usize) {
        let sf = self.source_frame(f);
        self.source.seek(sf)
    }

    /// The frame shown now.
    pub fn frame(&self) -> usize {
        let sf = self.source.frame();
        match &self.shown {
            // (The source is only ever sought to shown frames.)
            Some(sh) => sh.partition_point(|&f| f <= sf).saturating_sub(1),
            None => sf,
        }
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
        self.draw_panels(style, self.panels(style), None)
    }

    /// As [`Frames::draw`], without the panel `p` (a handout prints the
    /// caption under the frame instead).
    pub fn draw_without(&self, style: &Style, p: Panel) -> DisplayList {
        self.draw_panels(style, self.panels(style).without(p), None)
    }

    /// The frame as a deck's slide: without the panel `without`, if any,
    /// and with its slide `number` of the deck's, "48 / 239", after the
    /// frame counter where it differs from the frame's own.
    pub fn draw_slide(&self, style: &Style, without: Option<Panel>, number: Option<(usize, usize)>) -> DisplayList {
        let panels = self.panels(style);
        let panels = without.map_or(panels, |p| panels.without(p));
        self.draw_panels(style, panels, number)
    }

    fn draw_panels(&self, style: &Style, panels: Panels, number: Option<(usize, usize)>) -> DisplayList {
        let caption = self.caption();
        let phase = match self.phase() {
            Phase::Intro => "the scene",
            Phase::Build => "build",
            Phase::Query => "query",
        };
        let mut counter = format!("{} · frame {} of {}", phase, self.frame() + 1, self.len());
        // (Not where it would only say the frame's number again.)
        if let Some((k, n)) = number.filter(|&kn| kn != (self.frame() + 1, self.len())) {
            counter.push_str(&format!(" · {k} / {n}"));
        }
        let hall = style.preset == Preset::Projector;
        let note = self.note().filter(|_| style.notes);
        let texts = layout::FrameTexts {
            title: &self.title,
            counter: &counter,
            caption: &caption,
            note,
            notes_shown: style.notes && !self.notes.is_empty(),
        };
        let (lay, s) = if hall {
            super::hall::layout(style.width, style.height, panels, &texts)
        } else {
            Layout::for_frame(style.width, style.height, style.split, style.min_scale, panels, &texts)
        };
        let mut c = Canvas::new(lay.width.ceil() as u32, lay.height.ceil() as u32, &style.theme);
        c.hot = style.hot;
        c.pin = style.pin;
        c.hall = hall;
        c.named = words(&caption);
        match (hall, lay.caption) {
            (true, r) => {
                super::hall::header(&mut c, lay.header, &self.title, &counter);
                r.into_iter()
                    .for_each(|r| super::hall::caption(&mut c, r, &caption, note));
            }
            (false, r) => {
                layout::header(&mut c, lay.header, &self.title, &counter);
                r.into_iter().for_each(|r| layout::caption(&mut c, r, &caption, note));
            }
        }
        self.source.draw(&mut c, &lay, style.hot);
        if let Some(view) = c.list.scene.map(|m| m.area) {
            c.list_unlabelled(view);
        }
        c.list.scene_panel = Some(lay.scene);
        c.list.caption_panel = lay.caption;
        let mut list = c.finish().scaled(s, style.width, style.height);
        list.thicken(style.preset.min_line() * s);
        if style.preset == Preset::Projector {
            list.enlarge_text(layout::SMALLEST_TEXT * s);
        }
        list.heavy = style.preset.heavy_text();
        list
    }
}

/// The words of a caption, as elements are named: letters and digits with
/// the `+`, `-` and `#` that pieces and nodes carry ("C+-", "#12").
fn words(caption: &str) -> std::collections::HashSet<String> {
    caption
        .split(|c: char| !(c.is_alphanumeric() || c == '+' || c == '-' || c == '#'))
        .filter(|w| !w.is_empty())
        .map(String::from)
        .collect()
}
