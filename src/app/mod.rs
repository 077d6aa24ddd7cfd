//! The sandbox: an eframe window on a lesson. The canvas draws the same
//! [`DisplayList`](crate::render::DisplayList) as the slides, through the
//! egui backend; [`state::Session`] holds everything else as plain data.

pub mod edit;
pub mod keys;
pub mod platform;
pub mod player;
pub mod state;

use crate::export::{self, Format};
use crate::render::display::{DisplayList, Pt};
use crate::render::layout::{Layout, SMALLEST_TEXT};
use crate::render::{skia, svg, Style, ThemeName};
use edit::{Handle, Tool};
use eframe::egui::{self, Pos2, Sense};
use state::{Command, Session, Verdict};
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};

/// How close (in points) the pointer must be to grab a handle.
const GRAB: f32 = 10.0;
/// How close a finger must be: a fingertip covers more than a pointer's tip.
const GRAB_TOUCH: f32 = 22.0;
/// The smallest text on the canvas, in points: a small window scrolls the
/// canvas rather than draw text any smaller.
pub const MIN_CANVAS_TEXT: f32 = 11.0;
/// The canvas's least scale from the layout's logical pixels
/// ([`crate::render::Style::min_scale`]): its smallest text at 11 points.
pub const CANVAS_MIN_SCALE: f32 = MIN_CANVAS_TEXT / SMALLEST_TEXT;

/// A whole-lesson export running in the background.
struct ExportRun {
    done: Arc<AtomicUsize>,
    total: usize,
    result: Arc<Mutex<Option<Result<String, String>>>>,
}

/// What the pointer is doing on the canvas.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Gesture {
    /// Dragging a handle (the session knows which), with the scene view
    /// pinned to this world box until the button is let go.
    Dragging(crate::geom::Aabb),
    /// Dragging a handle that a finger rested on before it moved: egui
    /// ends its own drag at a long touch, so this one follows the finger
    /// until it lifts.
    Held(crate::geom::Aabb),
    /// Drawing a new segment from this world point.
    Drawing(crate::geom::DVec2),
}

/// The eframe app: the session plus what only the window needs.
pub struct TreestepApp {
    pub session: Session,
    /// Follow the system's light or dark setting unless the user chose.
    pub dark: Option<bool>,
    /// The choice the whole window was last set to (panels and bars too).
    window_theme: Option<Option<bool>>,
    /// The fallback fonts are set (on the first frame).
    fonts_set: bool,
    pub path: String,
    pub export_dir: String,
    gesture: Option<Gesture>,
    hot: Option<u32>,
    last: Option<(DisplayList, Pos2)>,
    export: Option<ExportRun>,
    pub status: Option<String>,
    /// Said under the File row: that no file dialog could be shown.
    file_note: Option<String>,
    /// Where the canvas's panels divide; drag the gaps to change it.
    pub split: crate::render::Split,
    /// The side panel is shown; a small window can hide it for the canvas.
    pub show_controls: bool,
    /// The student chose whether the side panel shows (now or in an
    /// earlier visit); until then a narrow screen starts without it.
    controls_chosen: bool,
    /// The canvas's look: every panel (screen) or a lecture hall's
    /// (projector), as `--preset` chooses for exports; frames exported from
    /// here use it too.
    pub preset: crate::render::Preset,
    /// The panels chosen by hand, as `--panels` does, or the preset's.
    pub panels: Option<crate::render::Panels>,
    resizing: Option<Divider>,
    frame_log: bool,
    /// What the desktop or the browser does for the app.
    host: platform::Host,
    /// The last link Share made, shown for copying by hand.
    pub shared: Option<String>,
    /// What the address says of the scene, as of the session's revision
    /// it was worked out at.
    scene_place: Option<ScenePlace>,
    /// When the first frame was drawn (milliseconds, the host's clock).
    first_frame: Option<f64>,
    /// Where some buttons were drawn this frame, named, for the page's
    /// scripts (the browser tests press them as a student would).
    buttons: Vec<(&'static str, egui::Rect)>,
    /// The last frame's work in milliseconds: drawing, then the address.
    work_ms: (f64, f64),
    /// The notice shown, by its number, and since when (egui's clock).
    toast: Option<(u64, f64)>,
}

/// How long a notice stays under the canvas.
const NOTICE_SECONDS: f64 = 10.0;

/// A gap between canvas panels that can be dragged.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Divider {
    /// Between the scene and the stack column.
    Scene,
    /// Between the tree and the pseudo-code.
    Tree,
}

impl TreestepApp {
    /// The app on the autosaved session if there is one, else on the default
    /// lesson.
    pub fn new(autosave: Option<PathBuf>) -> Self {
        Self::with_budget(autosave, crate::run::Budget::default())
    }

    /// As [`TreestepApp::new`], the autosave restored within `budget`
    /// (`--max-steps`), as a file would be opened.
    pub fn with_budget(autosave: Option<PathBuf>, budget: crate::run::Budget) -> Self {
        Self::with_store(
            autosave.map(|p| Box::new(state::FileStore(p)) as Box<dyn state::Store>),
            budget,
        )
    }

    /// The app on the store's autosave if it holds a good one, else on the
    /// default lesson (an autosave it cannot use is set aside, and the
    /// window says where); the session is kept in the store from then on.
    pub fn with_store(store: Option<Box<dyn state::Store>>, budget: crate::run::Budget) -> Self {
        let session = match store {
            Some(store) => Session::reopen(store, budget),
            None => {
                let mut s = Session::builtin(crate::lessons::DEFAULT).expect("the default lesson runs");
                s.set_budget(budget);
                s
            }
        };
        TreestepApp {
            session,
            dark: None,
            window_theme: None,
            fonts_set: false,
            path: String::new(),
            export_dir: "treestep-export".into(),
            gesture: None,
            hot: None,
            last: None,
            export: None,
            status: None,
            file_note: None,
            split: Default::default(),
            show_controls: true,
            controls_chosen: false,
            preset: Default::default(),
            panels: None,
            resizing: None,
            frame_log: platform::Host::frame_log(),
            host: platform::Host::new(None),
            shared: None,
            scene_place: None,
            first_frame: None,
            toast: None,
            buttons: Vec::new(),
            work_ms: (0.0, 0.0),
        }
    }

    /// The app in a browser tab: the autosave from local storage, the
    /// window's settings from eframe's storage, then the place the address
    /// names.
    pub fn on_web(cc: &eframe::CreationContext) -> Self {
        let mut app = TreestepApp::with_store(platform::Host::autosave(), crate::run::Budget::default());
        app.host = platform::Host::new(Some(&cc.egui_ctx));
        app.settings_from(cc.storage);
        if let Some(f) = app.host.address() {
            app.go_to(&f);
        }
        app
    }

    /// The window's own settings, as [`eframe::App::save`] kept them.
    pub fn settings_from(&mut self, storage: Option<&dyn eframe::Storage>) {
        if let Some(st) = storage {
            self.split = eframe::get_value(st, "split").unwrap_or_default();
            self.dark = eframe::get_value(st, "dark").unwrap_or_default();
            let chosen: Option<bool> = eframe::get_value(st, "show_controls");
            self.show_controls = chosen.unwrap_or(true);
            self.controls_chosen = chosen.is_some();
        }
    }

    /// Goes to the place an address names (see [`crate::link`]). A bad or
    /// cut link opens the default lesson and says what was wrong, as a bad
    /// file does. A link to the lesson already open keeps its edits (a
    /// reload of the page).
    pub fn go_to(&mut self, fragment: &str) {
        let place = match crate::link::Place::parse(fragment) {
            Ok(p) => p,
            Err(e) => return self.bad_link(e),
        };
        if let Some(name) = &place.lesson {
            if self.session.source() != name {
                if crate::lessons::builtin(name).is_none() {
                    return self.bad_link(format!("lesson={name}: no shipped lesson is called {name}"));
                }
                self.command(Command::OpenBuiltin(name.clone()));
            }
        }
        if let Some(json) = place.scene {
            if crate::link::minify(&edit::to_json(self.session.lesson())) != json {
                self.command(Command::OpenBytes(LINK.into(), json.into_bytes()));
                if let Some(e) = self.session.error().map(str::to_string) {
                    return self.bad_link(e);
                }
            }
        }
        if let Some(f) = place.frame {
            self.command(Command::Seek(f));
        }
        if place.predict != self.session.predict() {
            self.command(Command::SetPredict(place.predict));
        }
    }

    fn bad_link(&mut self, e: String) {
        self.command(Command::OpenBuiltin(crate::lessons::DEFAULT.into()));
        self.command(Command::ShowError(format!("The link could not be opened: {e}")));
    }

    /// What the address says of the scene, worked out once per change of
    /// the lesson: a scene's link is its JSON deflated, too slow to redo at
    /// every frame of a large one.
    fn scene_place(&mut self) -> &ScenePlace {
        let rev = self.session.revision();
        if self.scene_place.as_ref().is_none_or(|w| w.revision != rev) {
            let json = edit::to_json(self.session.lesson());
            let name = self.session.source();
            let pristine = crate::lessons::builtin(name)
                .and_then(|b| crate::lesson::parse(b, name).ok())
                .is_some_and(|b| edit::to_json(&b) == json);
            let hash = scene_hash(&json);
            let place = if pristine {
                crate::link::Place {
                    lesson: Some(name.to_string()),
                    ..Default::default()
                }
            } else if let Some(small) =
                Some(crate::link::minify(&json)).filter(|j| j.len() <= crate::link::MAX_SHARED_SCENE)
            {
                crate::link::Place {
                    scene: Some(small),
                    ..Default::default()
                }
            } else {
                Default::default()
            };
            let fragment = place.fragment().unwrap_or_default();
            self.scene_place = Some(ScenePlace {
                revision: rev,
                place,
                fragment,
                hash,
            });
        }
        self.scene_place.as_ref().expect("worked out above")
    }

    /// Where the student is, as the address says it: a shipped lesson by
    /// name while it is unedited, else the scene itself (while it fits in a
    /// link); the frame; the mode.
    pub fn place(&mut self) -> crate::link::Place {
        let mut p = self.scene_place().place.clone();
        p.frame = Some(self.session.player().frame());
        p.predict = self.session.predict();
        p
    }

    /// The address's fragment for [`TreestepApp::place`].
    pub fn fragment(&mut self) -> String {
        let rest = crate::link::Place {
            frame: Some(self.session.player().frame()),
            predict: self.session.predict(),
            ..Default::default()
        };
        let rest = rest.fragment().unwrap_or_default();
        let head = &self.scene_place().fragment;
        if head.is_empty() {
            rest
        } else {
            format!("{head}&{rest}")
        }
    }

    /// The link that opens this scene at this frame for anyone, or why
    /// there is none.
    pub fn share_link(&mut self, page: &str) -> Result<String, String> {
        let mut p = self.place();
        // The place already holds the scene while it fits in a link; a
        // larger one goes in here so that the fragment says why it cannot.
        if p.lesson.is_none() && p.scene.is_none() {
            p.scene = Some(edit::to_json(self.session.lesson()));
        }
        Ok(format!("{page}#{}", p.fragment()?))
    }

    fn theme(&self, ctx: &egui::Context) -> ThemeName {
        let dark = self.dark.unwrap_or_else(|| ctx.global_style().visuals.dark_mode);
        if dark {
            ThemeName::Dark
        } else {
            ThemeName::Light
        }
    }

    fn keys(&mut self, ctx: &egui::Context) {
        if ctx.egui_wants_keyboard_input() {
            return;
        }
        let cmds = ctx.input_mut(|i| keys::take_commands(&mut i.events));
        for c in cmds {
            self.command(c);
        }
    }

    /// A file dropped on the window, or one the browser finished reading.
    fn arrived_files(&mut self, ctx: &egui::Context) {
        let dropped = ctx.input(|i| i.raw.dropped_files.first().cloned());
        let opened = dropped.and_then(|f| self.host.dropped(&f)).or_else(|| self.host.poll());
        if let Some(o) = opened {
            if let platform::Opened::Path(p) = &o {
                self.path = p.display().to_string();
            }
            self.command(o.command());
        }
    }

    fn controls(&mut self, ui: &mut egui::Ui) {
        let mut cmds = Vec::new();
        let s = &self.session;
        // Wrapped: in a narrow window the bar takes two rows rather than
        // running under the side panel.
        ui.horizontal_wrapped(|ui| {
            if ui.button("|< First").clicked() {
                cmds.push(Command::First);
            }
            if ui.button("< Back").clicked() {
                cmds.push(Command::Back);
            }
            let play = if s.player().is_playing() { "Pause" } else { "Play" };
            if ui.button(play).clicked() {
                cmds.push(Command::TogglePlay);
            }
            let fwd = ui.button("Forward >");
            self.buttons.push(("forward", fwd.rect));
            if fwd.clicked() {
                cmds.push(Command::Forward);
            }
            if ui.button("Last >|").clicked() {
                cmds.push(Command::Last);
            }
            let what = "pop, dequeue or visit";
            if ui
                .button("< Event")
                .on_hover_text(format!("The previous {what} (Page Up)"))
                .clicked()
            {
                cmds.push(Command::PrevEvent);
            }
            if ui
                .button("Event >")
                .on_hover_text(format!("The next {what} (Page Down)"))
                .clicked()
            {
                cmds.push(Command::NextEvent);
            }
            ui.separator();
            if ui.button("-").on_hover_text("Slower (-)").clicked() {
                cmds.push(Command::Slower);
            }
            ui.label(format!("{} steps/s", s.player().speed()));
            if ui.button("+").on_hover_text("Faster (+)").clicked() {
                cmds.push(Command::Faster);
            }
            ui.separator();
            let panel = if self.show_controls {
                "Hide controls"
            } else {
                "Show controls"
            };
            if ui
                .button(panel)
                .on_hover_text("The side panel: lessons, files, edits, export")
                .clicked()
            {
                self.show_controls = !self.show_controls;
                self.controls_chosen = true;
            }
            ui.separator();
            let (build, query) = s.frames().phase_lengths();
            if build > 0 && query > 0 {
                if ui
                    .button("Build")
                    .on_hover_text("Jump to the first build step")
                    .clicked()
                {
                    cmds.push(Command::Seek(1));
                }
                if ui
                    .button("Traversal")
                    .on_hover_text("Jump to the first step of the query")
                    .clicked()
                {
                    cmds.push(Command::Seek(build + 1));
                }
                ui.separator();
            }
            let mut f = s.player().frame() + 1;
            let n = s.player().frames();
            // (A wrapped row's available_width is the whole row's, not what
            // is left of it.)
            let left = |ui: &egui::Ui| ui.max_rect().right() - ui.cursor().min.x;
            if left(ui) < 320.0 {
                ui.end_row();
            }
            let label = ui.label("Frame");
            // The slider takes the rest of the bar: at 64,000 frames a fixed
            // 100 px would be 640 frames a pixel.
            ui.spacing_mut().slider_width = (left(ui) - 110.0).max(100.0);
            let slider = ui
                .add(egui::Slider::new(&mut f, 1..=n).clamping(egui::SliderClamping::Always))
                .labelled_by(label.id);
            if slider.changed() {
                cmds.push(Command::Seek(f - 1));
            }
            // Where the build ends and the query begins.
            if build > 0 && query > 0 && n > 1 {
                let r = slider.rect;
                let w = ui.spacing().slider_width;
                let handle = r.height() / 2.0;
                let x = r.left() + handle + (w - 2.0 * handle) * (build as f32) / (n - 1) as f32;
                ui.painter().line_segment(
                    [egui::pos2(x, r.top()), egui::pos2(x, r.bottom())],
                    egui::Stroke::new(2.0, egui::Color32::from_rgb(0xE6, 0x9F, 0x00)),
                );
            }
        });
        for c in cmds {
            self.command(c);
        }
    }

    /// Sends a command to the session. A command that replaces the scene
    /// (undo, redo, open) ends the drag, and the gesture with it.
    pub fn command(&mut self, c: Command) {
        self.session.apply(c);
        if matches!(self.gesture, Some(Gesture::Dragging(_) | Gesture::Held(_))) && !self.session.dragging() {
            self.gesture = None;
        }
    }

    fn side_panel(&mut self, ui: &mut egui::Ui) {
        ui.heading("treestep");
        // One line, whatever the title: a wrapped title would push the
        // lesson list down, and a click meant for one lesson open another.
        let title = &self.session.lesson().title;
        ui.add(egui::Label::new(egui::RichText::new(title).strong()).truncate())
            .on_hover_text(title);
        ui.separator();
        ui.label("Lessons");
        // In two columns, half as tall, so that the scene's options below
        // stay nearer the top; each kind's lessons keep together.
        let half = crate::lessons::BUILTIN.len().div_ceil(2);
        let mut open = None;
        ui.columns(2, |cols| {
            for (k, (name, _)) in crate::lessons::BUILTIN.iter().enumerate() {
                let on = self.session.source() == *name;
                if cols[k / half].selectable_label(on, *name).clicked() && !on {
                    open = Some(name.to_string());
                }
            }
        });
        if let Some(name) = open {
            self.command(Command::OpenBuiltin(name));
        }
        ui.separator();
        // The intro whole: the canvas's caption box cuts a long one short.
        // Below the list, so that its length never moves the list.
        let intro = &self.session.lesson().intro;
        if !intro.is_empty() {
            egui::CollapsingHeader::new("About this lesson")
                .default_open(true)
                .show(ui, |ui| {
                    // Its own scroll, so that a long intro leaves the rest
                    // of the panel where it was.
                    egui::ScrollArea::vertical()
                        .id_salt("intro")
                        .max_height(80.0)
                        .show(ui, |ui| ui.label(intro.as_str()));
                });
            ui.separator();
        }
        self.files_ui(ui);
        ui.separator();
        ui.label("Edit the scene");
        ui.horizontal(|ui| {
            let mut t = self.session.tool();
            ui.selectable_value(&mut t, Tool::Move, "Move");
            ui.selectable_value(&mut t, Tool::Add, "Add");
            ui.selectable_value(&mut t, Tool::Delete, "Delete");
            if t != self.session.tool() {
                self.command(Command::SetTool(t));
            }
        });
        ui.small(match self.session.tool() {
            Tool::Move => {
                "Drag the handles: ends of segments, the eye, the ray, points, shapes, parts; levers turn groups."
            }
            Tool::Add => "Drag to draw a segment, or click to add a point or shape.",
            Tool::Delete => "Click an element to delete it (right-click works in any tool).",
        });
        ui.horizontal(|ui| {
            if ui
                .add_enabled(self.session.can_undo(), egui::Button::new("Undo"))
                .clicked()
            {
                self.command(Command::Undo);
            }
            if ui
                .add_enabled(self.session.can_redo(), egui::Button::new("Redo"))
                .clicked()
            {
                self.command(Command::Redo);
            }
        });
        self.options(ui);
        ui.separator();
        let mut predict = self.session.predict();
        ui.checkbox(&mut predict, "Predict mode")
            .on_hover_text("Say what the traversal does next: click the node, cell or point it takes next.");
        if predict != self.session.predict() {
            self.command(Command::SetPredict(predict));
        }
        if self.session.predict() {
            self.predict_status(ui);
        }
        ui.separator();
        self.export_ui(ui);
        ui.separator();
        ui.horizontal(|ui| {
            ui.label("Theme");
            let mut d = self.dark;
            ui.selectable_value(&mut d, None, "System");
            ui.selectable_value(&mut d, Some(false), "Light");
            ui.selectable_value(&mut d, Some(true), "Dark");
            self.dark = d;
        });
        self.view_ui(ui);
        ui.separator();
        ui.label("Keys");
        ui.small("Space: play or pause\nLeft, Right arrows: step back, forward\nHome, End: first, last frame\n+ and -: faster, slower\nCtrl+Z: undo · Ctrl+Shift+Z: redo");
    }

    /// Predict mode's score, the verdict on the last answer, and the
    /// question: in the side panel, or under the timeline while it is hidden.
    /// The session's newest notice (a delete, edits set aside), with Undo
    /// beside it, for [`NOTICE_SECONDS`] after it is first shown.
    fn notice(&mut self, ui: &mut egui::Ui, now: f64) {
        let Some((id, text)) = self.session.notice() else {
            return;
        };
        let since = match self.toast {
            Some((shown, at)) if shown == id => at,
            _ => {
                self.toast = Some((id, now));
                now
            }
        };
        let left = NOTICE_SECONDS - (now - since);
        if left <= 0.0 {
            return;
        }
        let text = text.to_string();
        ui.ctx().request_repaint_after(std::time::Duration::from_secs_f64(left));
        ui.horizontal_wrapped(|ui| {
            ui.strong(text);
            if self.session.can_undo() && ui.button("Undo").clicked() {
                self.command(Command::Undo);
                self.toast = Some((id, f64::NEG_INFINITY));
            }
            if ui.small_button("Hide").clicked() {
                self.toast = Some((id, f64::NEG_INFINITY));
            }
        });
    }

    fn predict_status(&self, ui: &mut egui::Ui) {
        let sc = self.session.score();
        ui.label(format!("Score: {} of {}", sc.right, sc.tried));
        match self.session.verdict() {
            Some(Verdict::Right(m)) => {
                ui.colored_label(egui::Color32::from_rgb(0x00, 0x9E, 0x73), format!("Right: {m}"));
            }
            Some(Verdict::Wrong(m, _)) => {
                ui.colored_label(egui::Color32::from_rgb(0xD5, 0x5E, 0x00), format!("No: {m}"));
            }
            Some(Verdict::Done) | None => {}
        }
        match self.session.question() {
            Some(q) => {
                ui.label(format!("{q} {}", self.session.answer_hint()));
            }
            None => {
                ui.label(format!("Done: {} of {} right.", sc.right, sc.tried));
            }
        }
    }

    /// Opening and saving lessons: a path and the desktop's dialogs, or the
    /// browser's picker, downloads and Share.
    fn files_ui(&mut self, ui: &mut egui::Ui) {
        if !platform::WEB {
            ui.horizontal(|ui| {
                let l = ui.label("File");
                path_field(ui, "lesson path", &mut self.path, "lesson.json").labelled_by(l.id);
            });
        }
        ui.horizontal(|ui| {
            if !platform::WEB {
                if ui.button("Open").clicked() {
                    let p = PathBuf::from(self.path.trim());
                    self.command(Command::OpenFile(p));
                }
                if ui.button("Save").clicked() {
                    let p = PathBuf::from(self.path.trim());
                    if self.session.save_file(&p).is_ok() {
                        self.status = Some(format!("saved {}", p.display()));
                    }
                }
            }
            let (open, save) = if platform::WEB {
                ("Open…", "Save")
            } else {
                ("Browse…", "Save as…")
            };
            let b = ui.button(open).on_hover_text("Open a lesson file");
            self.buttons.push(("open", b.rect));
            if b.clicked() {
                match self.host.pick_lesson() {
                    Ok(Some(o)) => {
                        self.file_note = None;
                        if let platform::Opened::Path(p) = &o {
                            self.path = p.display().to_string();
                        }
                        self.command(o.command());
                    }
                    Ok(None) => self.file_note = None,
                    Err(n) => self.file_note = Some(n),
                }
            }
            let b = ui.button(save).on_hover_text("Save the lesson as a file");
            self.buttons.push(("save", b.rect));
            if b.clicked() {
                let name = format!("{}.json", slug(self.session.source()));
                let json = edit::to_json(self.session.lesson());
                match self.host.save_as(&name, json.as_bytes()) {
                    Ok(Some(p)) => {
                        if !platform::WEB {
                            self.path = p.clone();
                            self.session.saved_as(&p);
                        }
                        self.status = Some(format!("saved {p}"));
                    }
                    Ok(None) => {}
                    Err(n) => self.file_note = Some(n),
                }
            }
            if let Some(page) = self.host.page() {
                let b = ui
                    .button("Share")
                    .on_hover_text("Copy a link that opens this scene, at this frame, for anyone");
                self.buttons.push(("share", b.rect));
                if b.clicked() {
                    match self.share_link(&page) {
                        Ok(link) => {
                            ui.ctx().copy_text(link.clone());
                            self.status = Some(format!("Link copied ({} characters).", link.len()));
                            self.shared = Some(link);
                        }
                        Err(e) => self.file_note = Some(e),
                    }
                }
            }
        });
        if let Some(link) = &mut self.shared {
            ui.horizontal(|ui| {
                let l = ui.label("Link");
                ui.add(egui::TextEdit::singleline(link).desired_width(150.0))
                    .labelled_by(l.id);
            });
        }
        ui.small(if platform::WEB {
            "Or drop a lesson file on the page."
        } else {
            "Or drop a lesson file on the window."
        });
        if let Some(n) = &self.file_note {
            ui.colored_label(egui::Color32::from_rgb(0xD5, 0x5E, 0x00), n);
        }
    }

    /// The canvas's preset and panels, as `export --preset` and `--panels`
    /// choose them.
    fn view_ui(&mut self, ui: &mut egui::Ui) {
        use crate::render::{Panel, Preset};
        ui.horizontal(|ui| {
            ui.label("View");
            let mut p = self.preset;
            ui.selectable_value(&mut p, Preset::Screen, "Screen");
            ui.selectable_value(&mut p, Preset::Projector, "Projector");
            if p != self.preset {
                // A new preset brings its own panels.
                self.preset = p;
                self.panels = None;
            }
        });
        let shown = self
            .panels
            .unwrap_or_else(|| self.session.frames().panels(&self.view_style()));
        ui.horizontal_wrapped(|ui| {
            ui.label("Panels");
            for panel in Panel::ALL.into_iter().filter(|&p| p != Panel::Scene) {
                let mut on = shown.has(panel);
                if ui.checkbox(&mut on, panel.name()).changed() {
                    self.panels = Some(if on { shown.with(panel) } else { shown.without(panel) }.with(Panel::Scene));
                }
            }
        });
    }

    /// A style with only the view's choices, to ask which panels it shows.
    fn view_style(&self) -> Style {
        Style {
            width: 1280,
            height: 720,
            theme: ThemeName::Light.theme(),
            hot: None,
            pin: None,
            split: self.split,
            min_scale: 0.0,
            preset: self.preset,
            panels: self.panels,
            notes: true,
        }
    }

    fn options(&mut self, ui: &mut egui::Ui) {
        let mut l = self.session.lesson().clone();
        if edit::options(&mut l, ui) {
            self.command(Command::SetLesson(Box::new(l)));
        }
    }

    fn export_ui(&mut self, ui: &mut egui::Ui) {
        ui.label("Export");
        if !platform::WEB {
            ui.horizontal(|ui| {
                let l = ui.label("Folder");
                path_field(ui, "export folder", &mut self.export_dir, "").labelled_by(l.id);
            });
        }
        ui.horizontal(|ui| {
            let png = ui.button("Frame PNG");
            self.buttons.push(("png", png.rect));
            if png.clicked() {
                self.export_frame(ui.ctx(), Format::Png);
            }
            if ui.button("Frame SVG").clicked() {
                self.export_frame(ui.ctx(), Format::Svg);
            }
            // A whole lesson's frames are a folder, which a browser cannot
            // write: the command line's `treestep export` makes decks.
            let busy = self.export.is_some();
            if !platform::WEB && ui.add_enabled(!busy, egui::Button::new("Whole lesson")).clicked() {
                self.export_lesson(ui.ctx());
            }
        });
        if let Some(run) = &self.export {
            let done = run.done.load(Ordering::Relaxed);
            ui.add(
                egui::ProgressBar::new(done as f32 / run.total.max(1) as f32)
                    .text(format!("{done}/{} frames", run.total)),
            );
            ui.ctx().request_repaint_after(std::time::Duration::from_millis(100));
            let finished = run.result.lock().ok().and_then(|mut r| r.take());
            if let Some(r) = finished {
                match r {
                    Ok(m) => self.status = Some(m),
                    Err(e) => self.command(Command::ShowError(e)),
                }
                self.export = None;
            }
        }
        if let Some(s) = &self.status {
            ui.small(s);
        }
    }

    fn folder(&self) -> PathBuf {
        let d = self.export_dir.trim();
        PathBuf::from(if d.is_empty() { "treestep-export" } else { d })
    }

    fn export_frame(&mut self, ctx: &egui::Context, format: Format) {
        let dir = self.folder();
        let f = self.session.frames();
        let list = f.draw(&Style {
            width: 1280,
            height: 720,
            theme: self.theme(ctx).theme(),
            hot: None,
            split: Default::default(),
            pin: None,
            min_scale: 0.0,
            preset: self.preset,
            panels: self.panels,
            notes: false,
        });
        // The app saves single frames, as PNG or SVG.
        let bytes = if format == Format::Svg {
            svg::render(&list).into_bytes()
        } else {
            skia::encode_png(&skia::render(&list))
        };
        let name = format!(
            "{}-{}",
            slug(self.session.source()),
            export::frame_file(f.frame(), format)
        );
        match self.host.deliver(&dir, &name, &bytes) {
            Ok(m) => self.status = Some(m),
            Err(e) => self.command(Command::ShowError(e)),
        }
    }

    fn export_lesson(&mut self, ctx: &egui::Context) {
        let out = self.folder().join(slug(self.session.source()));
        let lesson = self.session.lesson().clone();
        let outcome = self.session.outcome().clone();
        let total = self.session.frames().len();
        let done = Arc::new(AtomicUsize::new(0));
        let result = Arc::new(Mutex::new(None));
        let job = export::Job {
            out: out.clone(),
            format: Format::Png,
            size: (1280, 720),
            theme: self.theme(ctx),
            preset: self.preset,
            panels: self.panels,
            frames: None,
            progress: false,
            source: self.session.source().to_string(),
            counter: Some(done.clone()),
            max_frames: export::DEFAULT_MAX_FRAMES,
            max_bytes: None,
            notes: Default::default(),
            paper: Default::default(),
            fps: export::anim::DEFAULT_FPS,
        };
        let r2 = result.clone();
        let ctx2 = ctx.clone();
        std::thread::spawn(move || {
            let r = export::export(&lesson, &outcome, &job)
                .map(|s| {
                    let mut said = format!(
                        "wrote {} to {}",
                        crate::render::text::count(s.frames, "frame"),
                        s.dir.display()
                    );
                    for n in s.kept_notes() {
                        said += &format!("; {n}");
                    }
                    said
                })
                .map_err(|e| e.to_string());
            if let Ok(mut slot) = r2.lock() {
                *slot = Some(r);
            }
            ctx2.request_repaint();
        });
        self.export = Some(ExportRun { done, total, result });
    }

    /// The canvas: at the size of the space it has, or, in a window too small
    /// for its text to stay readable, larger and scrolled.
    fn canvas(&mut self, ui: &mut egui::Ui) {
        let size = ui.available_size();
        let (w, h) = (size.x.max(1.0).round() as u32, size.y.max(1.0).round() as u32);
        let need = Layout::canvas_size(w, h, CANVAS_MIN_SCALE);
        if need == (w, h) {
            self.canvas_at(ui, need);
        } else {
            egui::ScrollArea::both()
                .auto_shrink(false)
                .scroll_source(egui::scroll_area::ScrollSource {
                    drag: egui::scroll_area::DragScroll::Never,
                    ..Default::default()
                })
                .show(ui, |ui| self.canvas_at(ui, need));
        }
    }

    /// The scene canvas at `w × h`: draw the frame, and handle hover, drags
    /// and clicks.
    fn canvas_at(&mut self, ui: &mut egui::Ui, (w, h): (u32, u32)) {
        let (w, h) = (w as f32, h as f32);
        let (resp, painter) = ui.allocate_painter(egui::vec2(w, h), Sense::click_and_drag());
        let origin = resp.rect.min;
        let theme = self.theme(ui.ctx());
        let style = Style {
            width: w.round() as u32,
            height: h.round() as u32,
            theme: theme.theme(),
            // After a wrong prediction the pick is marked as well as the
            // answer, the current step's item, in the scene and the tree.
            hot: self.hot.or(match self.session.verdict() {
                Some(Verdict::Wrong(_, picked)) => Some(*picked),
                _ => None,
            }),
            split: self.split,
            pin: match self.gesture {
                Some(Gesture::Dragging(w) | Gesture::Held(w)) => Some(w),
                _ => None,
            },
            min_scale: CANVAS_MIN_SCALE,
            preset: self.preset,
            panels: self.panels,
            notes: true,
        };
        let list = self.session.frames().draw(&style);
        crate::render::egui::paint(&painter, &list, origin);

        let local = |p: Pos2| Pt::new(p.x - origin.x, p.y - origin.y);
        let pointer = resp.hover_pos().map(local);
        self.hot = pointer.and_then(|p| list.target_at(p));
        // The full name of what is under the pointer: a list entry or a
        // tree label cut short to fit reads whole here.
        if let Some(code) = self.hot {
            resp.clone()
                .on_hover_text_at_pointer(self.session.frames().item_name(code));
        }
        let world_box = list
            .scene
            .map(|m| {
                crate::geom::Aabb::new(
                    m.to_world(Pt::new(m.area.min.x, m.area.max.y)),
                    m.to_world(Pt::new(m.area.max.x, m.area.min.y)),
                )
            })
            .unwrap_or(crate::geom::Aabb::EMPTY);
        let hs = edit::handles(self.session.lesson(), &world_box);
        let grab = if ui.input(|i| i.any_touches()) {
            GRAB_TOUCH
        } else {
            GRAB
        };
        let near_handle = |p: Pt| -> Option<Handle> {
            let m = list.scene?;
            hs.iter()
                .copied()
                .map(|(h, w)| (h, m.to_screen(w).distance(p)))
                .filter(|&(_, d)| d <= grab)
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .map(|(h, _)| h)
        };
        // Handles, so students see what they can drag. In a big scene a
        // circle at every end is a grey blob: only the one under the pointer
        // and the one being dragged are drawn, with the eye, the ray and the
        // query, which are always there.
        if let Some(m) = list.scene {
            let hov = pointer.and_then(near_handle);
            for (hd, wp) in edit::handles_to_draw(&hs, hov, self.session.dragged()) {
                let sp = m.to_screen(wp);
                if !m.area.contains(sp) {
                    continue;
                }
                let c = if Some(hd) == hov {
                    egui::Color32::from_rgb(0xCC, 0x79, 0xA7)
                } else {
                    egui::Color32::from_gray(140)
                };
                if let Some(joint) = edit::pivot(self.session.lesson(), hd) {
                    // A group's lever, from its joint to the handle.
                    let j = m.to_screen(joint);
                    painter.line_segment(
                        [origin + egui::vec2(j.x, j.y), origin + egui::vec2(sp.x, sp.y)],
                        egui::Stroke::new(1.0, c),
                    );
                    painter.circle_filled(origin + egui::vec2(j.x, j.y), 2.0, c);
                }
                painter.circle_stroke(origin + egui::vec2(sp.x, sp.y), 5.0, egui::Stroke::new(1.5, c));
            }
            if hov.is_some() {
                ui.ctx().set_cursor_icon(egui::CursorIcon::Grab);
            }
        }
        // The gaps between panels: drag them to resize.
        // (The window shows every panel, so the three are there.)
        let (lay, sc) = Layout::with_split(style.width, style.height, self.split, style.min_scale);
        let none = crate::render::display::Rect::new(0.0, 0.0, 0.0, 0.0);
        let (scene, tree, code) = (lay.scene, lay.tree.unwrap_or(none), lay.code.unwrap_or(none));
        let gap_x = (scene.max.x + 6.0) * sc;
        let gap_y = (tree.max.y + 6.0) * sc;
        let tree_x = (tree.min.x * sc, tree.max.x * sc);
        let on_divider = |p: Pt| -> Option<Divider> {
            if (p.x - gap_x).abs() <= 5.0 && p.y > scene.min.y * sc && p.y < scene.max.y * sc {
                Some(Divider::Scene)
            } else if (p.y - gap_y).abs() <= 5.0 && p.x > tree_x.0 && p.x < tree_x.1 {
                Some(Divider::Tree)
            } else {
                None
            }
        };
        match pointer.and_then(on_divider).or(self.resizing) {
            Some(Divider::Scene) => ui.ctx().set_cursor_icon(egui::CursorIcon::ResizeHorizontal),
            Some(Divider::Tree) => ui.ctx().set_cursor_icon(egui::CursorIcon::ResizeVertical),
            None => {}
        }
        if resp.drag_started() {
            let start = ui.input(|i| i.pointer.press_origin()).map(local);
            self.resizing = start.and_then(on_divider);
        }
        if let Some(d) = self.resizing {
            if let Some(p) = resp.interact_pointer_pos().map(local) {
                match d {
                    Divider::Scene => self.split.scene = p.x / sc / lay.width,
                    Divider::Tree => {
                        let top = tree.min.y;
                        let body = code.max.y - top;
                        self.split.tree = (p.y / sc - top) / body;
                    }
                }
                self.split = self.split.clamped();
            }
            if resp.drag_stopped() {
                self.resizing = None;
            }
            self.last = Some((list, origin));
            return;
        }
        let Some(m) = list.scene else {
            self.last = Some((list, origin));
            return;
        };
        let to_world = |p: Pos2| m.to_world(local(p));
        // What a click deletes: any part of an element, within GRAB pixels.
        let element_under = |l: &crate::lesson::Lesson, p: Pos2| {
            let tol = to_world(p).distance(to_world(p + egui::vec2(grab, 0.0)));
            edit::element_at(l, to_world(p), tol)
        };

        if resp.drag_started() {
            // Where the button went down, not where the drag was noticed.
            let start = ui.input(|i| i.pointer.press_origin()).or(resp.interact_pointer_pos());
            if let Some(p) = start {
                let tool = self.session.tool();
                match (tool, near_handle(local(p))) {
                    (Tool::Move | Tool::Add, Some(h)) if tool == Tool::Move || h != Handle::Eye => {
                        self.command(Command::BeginDrag(h));
                        self.gesture = Some(Gesture::Dragging(world_box));
                    }
                    (Tool::Add, _) => self.gesture = Some(Gesture::Drawing(to_world(p))),
                    _ => {}
                }
            }
        }
        // A finger that rests on a handle, then moves: the handle follows.
        if resp.long_touched() && matches!(self.session.tool(), Tool::Move | Tool::Add) && !self.session.predict() {
            let start = ui.input(|i| i.pointer.press_origin());
            if let Some(h) = start.and_then(|p| near_handle(local(p))) {
                if self.session.tool() == Tool::Move || h != Handle::Eye {
                    self.command(Command::BeginDrag(h));
                    self.gesture = Some(Gesture::Held(world_box));
                }
            }
        }
        if let Some(Gesture::Held(_)) = self.gesture {
            let (down, at, from) = ui.input(|i| {
                (
                    i.pointer.primary_down(),
                    i.pointer.latest_pos(),
                    i.pointer.press_origin(),
                )
            });
            // A finger held still moves nothing: only once it has moved.
            let moved = |p: Pos2| from.is_none_or(|o| o.distance(p) > 3.0) || self.session.lesson_moved_by_drag();
            match (down, at) {
                (true, Some(p)) if moved(p) => self.command(Command::DragTo(to_world(p))),
                (true, _) => {}
                (false, _) => {
                    self.gesture = None;
                    self.command(Command::EndDrag);
                }
            }
        }
        if resp.dragged() {
            if let (Some(Gesture::Dragging(_)), Some(p)) = (self.gesture, resp.interact_pointer_pos()) {
                self.command(Command::DragTo(to_world(p)));
            }
            if let (Some(Gesture::Drawing(a)), Some(p)) = (self.gesture, resp.interact_pointer_pos()) {
                let (sa, sb) = (m.to_screen(a), local(p));
                painter.line_segment(
                    [origin + egui::vec2(sa.x, sa.y), origin + egui::vec2(sb.x, sb.y)],
                    egui::Stroke::new(2.0, egui::Color32::from_rgb(0xCC, 0x79, 0xA7)),
                );
            }
        }
        if resp.drag_stopped() {
            match self.gesture.take() {
                Some(Gesture::Dragging(..)) => self.command(Command::EndDrag),
                // egui ended its drag at the long touch; this one goes on.
                Some(held @ Gesture::Held(_)) => self.gesture = Some(held),
                Some(Gesture::Drawing(a)) => {
                    if let Some(p) = resp.interact_pointer_pos() {
                        let b = to_world(p);
                        if m.to_screen(a).distance(local(p)) > 4.0 {
                            self.command(Command::AddSegment(a, b));
                        }
                    }
                }
                None => {}
            }
        }
        if resp.clicked() {
            if let Some(p) = resp.interact_pointer_pos() {
                let lp = local(p);
                if self.session.predict() {
                    if let Some(code) = list.target_at(lp) {
                        self.command(Command::PredictClick(code));
                    }
                } else {
                    match self.session.tool() {
                        Tool::Delete => {
                            if let Some(h) = element_under(self.session.lesson(), p).or_else(|| near_handle(lp)) {
                                self.command(Command::Delete(h));
                            }
                        }
                        Tool::Add if m.area.contains(lp) => {
                            let size = world_box.size().max_element();
                            self.command(Command::AddAt(to_world(p), size));
                        }
                        _ if m.area.contains(lp) => {
                            self.command(Command::TogglePixel(to_world(p)));
                        }
                        _ => {}
                    }
                }
            }
        }
        // The right button only: egui counts a long touch as a secondary
        // click too, and a finger held still, or resting before a drag,
        // must never delete.
        if resp.clicked_by(egui::PointerButton::Secondary) {
            if let Some(h) = resp
                .interact_pointer_pos()
                .and_then(|p| element_under(self.session.lesson(), p).or_else(|| near_handle(local(p))))
            {
                self.command(Command::Delete(h));
            }
        }
        self.last = Some((list, origin));
    }

    /// The frame last drawn on the canvas, and where (for tests).
    pub fn last_frame(&self) -> Option<&(DisplayList, Pos2)> {
        self.last.as_ref()
    }
}

fn slug(s: &str) -> String {
    let base = std::path::Path::new(s)
        .file_stem()
        .map(|x| x.to_string_lossy().into_owned())
        .unwrap_or_else(|| s.to_string());
    base.chars()
        .map(|c| if c.is_ascii_alphanumeric() || c == '-' { c } else { '_' })
        .collect()
}

impl eframe::App for TreestepApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        let started = platform::Host::now_ms();
        let ctx = ui.ctx().clone();
        self.ui_inner(ui, &ctx);
        let drawn = platform::Host::now_ms();
        // The desktop has no address and no page scripts.
        if platform::WEB {
            self.follow_address(&ctx);
        }
        self.work_ms = (drawn - started, platform::Host::now_ms() - drawn);
        // `TREESTEP_FRAME_LOG=1`: how long each repaint's work takes, for
        // measuring the real window (the README's Xvfb recipe).
        if self.frame_log {
            eprintln!(
                "treestep frame at {:.1} ms: {:.2} ms of work (frame {} of {})",
                ctx.input(|i| i.time) * 1e3,
                platform::Host::now_ms() - started,
                self.session.player().frame() + 1,
                self.session.player().frames()
            );
        }
    }

    /// The window's own settings (its size is kept by eframe itself).
    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        eframe::set_value(storage, "split", &self.split);
        eframe::set_value(storage, "dark", &self.dark);
        if self.controls_chosen {
            eframe::set_value(storage, "show_controls", &self.show_controls);
        }
        self.session.save_now();
    }

    fn on_exit(&mut self, _gl: Option<&eframe::glow::Context>) {
        self.session.save_now();
    }
}

/// What the address says of the scene at one revision of the session.
struct ScenePlace {
    revision: u64,
    /// The lesson by name, or the scene, or neither (too large for a link).
    place: crate::link::Place,
    /// `place` as a fragment.
    fragment: String,
    /// [`scene_hash`] of the scene's JSON.
    hash: u64,
}

/// A screen narrower than this (points) starts with the side panel hidden.
const NARROW: f32 = 1200.0;

/// What a lesson opened from a link is called.
pub const LINK: &str = "link";

impl TreestepApp {
    /// Keeps the address at the student's place, and follows a new address
    /// the student typed or a link opened in this tab; shows the page's
    /// scripts what is on the canvas. During a drag, which changes the scene
    /// at every move, the scene's part waits for the drop.
    fn follow_address(&mut self, ctx: &egui::Context) {
        if let Some(f) = self.host.address() {
            self.go_to(&f);
        }
        let settled = !self.session.dragging();
        if settled {
            let f = self.fragment();
            let now = ctx.input(|i| i.time);
            if let Some(wait) = self.host.set_address(&f, now) {
                ctx.request_repaint_after(std::time::Duration::from_secs_f64(wait));
            }
        }
        let first = *self.first_frame.get_or_insert_with(platform::Host::now_ms);
        let view = self.last.as_ref().map_or(String::new(), |(l, o)| {
            format!("{} {} {} {}", o.x, o.y, l.width, l.height)
        });
        let buttons = self
            .buttons
            .iter()
            .map(|(n, r)| format!("{n} {} {} {} {}", r.min.x, r.min.y, r.width(), r.height()))
            .collect::<Vec<_>>()
            .join(";");
        let scene = settled.then(|| format!("{:016x}", self.scene_hash()));
        let p = self.session.player();
        let mut state = vec![
            ("lesson", self.session.source().to_string()),
            ("frame", (p.frame() + 1).to_string()),
            ("frames", p.frames().to_string()),
            ("theme", self.theme(ctx).name().to_string()),
            ("view", view),
            ("error", self.session.error().unwrap_or_default().to_string()),
            ("first-frame-ms", format!("{first:.0}")),
            ("buttons", buttons),
            ("work-ms", format!("{:.1} {:.1}", self.work_ms.0, self.work_ms.1)),
        ];
        state.extend(scene.map(|h| ("scene", h)));
        self.host.show_state(&state);
    }

    /// A hash of the scene's JSON (FNV-1a), so that a test can tell two
    /// scenes apart without reading them whole.
    pub fn scene_hash(&mut self) -> u64 {
        self.scene_place().hash
    }

    fn ui_inner(&mut self, ui: &mut egui::Ui, ctx: &egui::Context) {
        let ctx = ctx.clone();
        self.buttons.clear();
        if !self.fonts_set {
            ctx.set_fonts(fonts());
            self.fonts_set = true;
        }
        if self.window_theme != Some(self.dark) {
            ctx.set_theme(match self.dark {
                None => egui::ThemePreference::System,
                Some(true) => egui::ThemePreference::Dark,
                Some(false) => egui::ThemePreference::Light,
            });
            self.window_theme = Some(self.dark);
        }
        self.keys(&ctx);
        self.arrived_files(&ctx);
        // Playback follows the wall clock: egui's stable_dt is fixed at 1/60 s
        // on timed wake-ups, which made Play run at a fraction of its speed.
        let now = ctx.input(|i| i.time);
        self.command(Command::Tick(now));
        if let Some(t) = self.session.player().until_next() {
            ctx.request_repaint_after(std::time::Duration::from_secs_f64(t.max(0.005)));
        }
        // A tablet or a narrow browser window starts with the canvas whole:
        // with the side panel it would scroll, which a finger on the canvas
        // cannot do (a drag there moves a handle).
        if platform::WEB && !self.controls_chosen && ctx.content_rect().width() < NARROW {
            self.show_controls = false;
        }
        if self.show_controls {
            egui::Panel::right("controls")
                .resizable(true)
                .default_size(250.0)
                .show(ui, |ui| {
                    egui::ScrollArea::vertical().show(ui, |ui| self.side_panel(ui));
                });
        }
        egui::Panel::bottom("playback").show(ui, |ui| {
            if let Some(e) = self.session.error() {
                ui.colored_label(egui::Color32::from_rgb(0xD5, 0x5E, 0x00), format!("Error: {e}"));
            }
            if let Some(e) = self.session.save_failed() {
                ui.colored_label(
                    egui::Color32::from_rgb(0xD5, 0x5E, 0x00),
                    format!("The autosave failed: {e}. Your edits since are not saved; Save them to a file."),
                );
            }
            self.notice(ui, now);
            if self.session.predict() && !self.show_controls {
                ui.horizontal_wrapped(|ui| {
                    ui.strong("Predict mode.");
                    self.predict_status(ui);
                });
            }
            self.controls(ui);
        });
        egui::CentralPanel::default().show(ui, |ui| self.canvas(ui));
    }
}

/// egui's fonts, with Hack after Ubuntu Light for the characters Ubuntu
/// Light lacks (arrows): the same fallback as the slides (`render::text`).
/// Keeps memory the program frees for its next allocations. A drag re-runs
/// the lesson at every move: each run frees the last run's steps and arenas
/// (megabytes at thousands of segments) and allocates as much again. glibc
/// gives freed memory at the top of its heap back to the system past a
/// threshold of a few megabytes, so every move faulted the same pages in
/// afresh: half the page faults of a drag at 5,000 segments, about 2 ms a
/// move. Up to 256 MB is kept instead.
pub fn keep_freed_memory() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    // SAFETY: mallopt only sets allocator parameters; it is called before
    // the window's threads start.
    unsafe {
        // Setting any parameter fixes the mmap threshold, which glibc would
        // otherwise raise itself: fix it at glibc's own ceiling.
        libc::mallopt(libc::M_MMAP_THRESHOLD, 32 << 20);
        libc::mallopt(libc::M_TRIM_THRESHOLD, 256 << 20);
    }
}

pub fn fonts() -> egui::FontDefinitions {
    let mut f = egui::FontDefinitions::default();
    if let Some(sans) = f.families.get_mut(&egui::FontFamily::Proportional) {
        sans.insert(1.min(sans.len()), "Hack".to_owned());
    }
    f
}

/// A one-line path field that keeps what was typed in the frame it loses
/// focus. egui gives up a field's focus when a click lands elsewhere, before
/// the field reads that frame's typing: a path typed just before a quick
/// click on Save lost its last letters. That typing goes in here first.
fn path_field(ui: &mut egui::Ui, salt: &str, text: &mut String, hint: &str) -> egui::Response {
    let id = ui.make_persistent_id(salt);
    let ctx = ui.ctx().clone();
    let focused = ctx.memory(|m| m.has_focus(id));
    let elsewhere = ctx.input(|i| i.pointer.any_click() && i.pointer.interact_pos().is_some());
    let on_field = ctx
        .read_response(id)
        .zip(ctx.input(|i| i.pointer.interact_pos()))
        .is_some_and(|(r, p)| r.rect.contains(p));
    if focused && elsewhere && !on_field {
        let typed: String = ctx.input(|i| {
            i.events
                .iter()
                .filter_map(|e| match e {
                    egui::Event::Text(t) | egui::Event::Paste(t) => Some(t.as_str()),
                    _ => None,
                })
                .collect()
        });
        if !typed.is_empty() {
            let chars: Vec<char> = text.chars().collect();
            let range = egui::text_edit::TextEditState::load(&ctx, id)
                .and_then(|s| s.cursor.char_range())
                .map(|r| {
                    let (a, b) = (r.primary.index.0, r.secondary.index.0);
                    (a.min(b).min(chars.len()), a.max(b).min(chars.len()))
                })
                .unwrap_or((chars.len(), chars.len()));
            *text = chars[..range.0]
                .iter()
                .chain(typed.chars().collect::<Vec<_>>().iter())
                .chain(chars[range.1..].iter())
                .collect();
        }
    }
    ui.add(
        egui::TextEdit::singleline(text)
            .id(id)
            .hint_text(hint)
            .desired_width(150.0),
    )
}

/// FNV-1a over a scene's JSON: the `data-scene` the web page shows.
pub fn scene_hash(json: &str) -> u64 {
    json.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ b as u64).wrapping_mul(0x0100_0000_01b3)
    })
}
