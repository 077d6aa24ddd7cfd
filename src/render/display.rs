//! The display list: a frame as plain shapes and text in pixel coordinates
//! (y down), with no idea of trees. Every backend draws the same list, so the
//! slides, the SVG files and the app cannot drift apart.

use serde::Serialize;

pub use glam::Vec2 as Pt;

/// An sRGB colour with alpha.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
pub struct Rgba(pub u8, pub u8, pub u8, pub u8);

impl Rgba {
    pub const fn rgb(r: u8, g: u8, b: u8) -> Self {
        Rgba(r, g, b, 255)
    }

    pub const fn alpha(self, a: u8) -> Self {
        Rgba(self.0, self.1, self.2, a)
    }

    /// `#rrggbb`, for SVG.
    pub fn hex(self) -> String {
        format!("#{:02x}{:02x}{:02x}", self.0, self.1, self.2)
    }
}

/// How a stroke is broken up. Dash lengths scale with the stroke width.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Dash {
    Solid,
    Dashed,
    Dotted,
    /// Long dashes with short gaps.
    Long,
}

impl Dash {
    /// The on/off lengths of the pattern for a stroke of `width`.
    pub fn pattern(self, width: f32) -> Option<[f32; 2]> {
        let w = width.max(1.0);
        match self {
            Dash::Solid => None,
            Dash::Dashed => Some([5.0 * w, 3.5 * w]),
            Dash::Dotted => Some([1.2 * w, 2.2 * w]),
            Dash::Long => Some([10.0 * w, 3.0 * w]),
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Stroke {
    pub color: Rgba,
    pub width: f32,
    pub dash: Dash,
}

impl Stroke {
    pub const fn new(color: Rgba, width: f32) -> Self {
        Stroke {
            color,
            width,
            dash: Dash::Solid,
        }
    }

    pub const fn dashed(self, dash: Dash) -> Self {
        Stroke { dash, ..self }
    }
}

/// An axis-aligned rectangle in pixels.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Rect {
    pub min: Pt,
    pub max: Pt,
}

impl Rect {
    pub fn new(x: f32, y: f32, w: f32, h: f32) -> Self {
        Rect {
            min: Pt::new(x, y),
            max: Pt::new(x + w, y + h),
        }
    }

    pub fn from_min_max(min: Pt, max: Pt) -> Self {
        Rect { min, max }
    }

    pub fn width(&self) -> f32 {
        self.max.x - self.min.x
    }

    pub fn height(&self) -> f32 {
        self.max.y - self.min.y
    }

    pub fn center(&self) -> Pt {
        (self.min + self.max) * 0.5
    }

    /// Shrunk by `d` on every side.
    pub fn inset(&self, d: f32) -> Rect {
        Rect {
            min: self.min + Pt::splat(d),
            max: self.max - Pt::splat(d),
        }
    }

    /// Whether the interiors intersect (touching edges do not count).
    pub fn overlaps(&self, o: &Rect) -> bool {
        self.min.x < o.max.x && o.min.x < self.max.x && self.min.y < o.max.y && o.min.y < self.max.y
    }

    pub fn contains(&self, p: Pt) -> bool {
        p.x >= self.min.x && p.x <= self.max.x && p.y >= self.min.y && p.y <= self.max.y
    }

    /// Whether `o` lies entirely inside.
    pub fn encloses(&self, o: &Rect) -> bool {
        o.min.x >= self.min.x && o.max.x <= self.max.x && o.min.y >= self.min.y && o.max.y <= self.max.y
    }
}

/// Which point of the text's box `pos` names.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Anchor {
    TopLeft,
    TopCenter,
    TopRight,
    CenterLeft,
    Center,
    CenterRight,
}

impl Anchor {
    /// The fractions of the box's width and height to the left of and above `pos`.
    pub fn fractions(self) -> (f32, f32) {
        match self {
            Anchor::TopLeft => (0.0, 0.0),
            Anchor::TopCenter => (0.5, 0.0),
            Anchor::TopRight => (1.0, 0.0),
            Anchor::CenterLeft => (0.0, 0.5),
            Anchor::Center => (0.5, 0.5),
            Anchor::CenterRight => (1.0, 0.5),
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
pub enum Font {
    /// Ubuntu Light, egui's proportional font.
    Sans,
    /// Hack, egui's monospace font, for pseudo-code.
    Mono,
}

/// One line of text. `size` is the em size in pixels.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Text {
    pub pos: Pt,
    pub text: String,
    pub size: f32,
    pub anchor: Anchor,
    pub font: Font,
    pub color: Rgba,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub enum Item {
    Line {
        a: Pt,
        b: Pt,
        stroke: Stroke,
    },
    Polyline {
        points: Vec<Pt>,
        closed: bool,
        stroke: Stroke,
    },
    Polygon {
        points: Vec<Pt>,
        fill: Rgba,
        stroke: Option<Stroke>,
    },
    Rect {
        rect: Rect,
        fill: Option<Rgba>,
        stroke: Option<Stroke>,
    },
    Circle {
        center: Pt,
        radius: f32,
        fill: Option<Rgba>,
        stroke: Option<Stroke>,
    },
    /// A line from `a` to `b` with a filled head at `b`.
    Arrow {
        a: Pt,
        b: Pt,
        stroke: Stroke,
        head: f32,
    },
    Text(Text),
}

/// A frame: its size, background and items, drawn in order.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DisplayList {
    pub width: u32,
    pub height: u32,
    pub background: Rgba,
    pub items: Vec<Item>,
    /// Areas that stand for an item of the structure (a node, a point, a
    /// cell), with its replay code, so that a view can tell what is hovered.
    pub targets: Vec<(Rect, u32)>,
    /// How the scene's world maps to this list's pixels, for views that let
    /// the user point at the scene.
    pub scene: Option<SceneMap>,
    /// The scene panel, in this list's pixels.
    pub scene_panel: Option<Rect>,
    /// The caption's box, in this list's pixels: a deck whose slides carry
    /// the caption as text of their own (PowerPoint) finds it here.
    pub caption_panel: Option<Rect>,
    /// Text drawn heavier than the font's light weight (the projector).
    pub heavy: bool,
}

/// `screen = offset + (x, -y) · scale`, inside `area`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SceneMap {
    pub scale: f64,
    pub offset: [f64; 2],
    pub area: Rect,
}

/// The scene as a frame shows it: the scene panel, in the frame's pixels,
/// and the world rectangle that the view maps onto that panel (x0, y0 at
/// the panel's bottom left, x1, y1 at its top right).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SceneView {
    pub panel: [f32; 4],
    pub world: [f64; 4],
}

impl SceneMap {
    pub fn to_screen(&self, p: glam::DVec2) -> Pt {
        Pt::new(
            (self.offset[0] + p.x * self.scale) as f32,
            (self.offset[1] - p.y * self.scale) as f32,
        )
    }

    pub fn to_world(&self, p: Pt) -> glam::DVec2 {
        glam::DVec2::new(
            (p.x as f64 - self.offset[0]) / self.scale,
            (self.offset[1] - p.y as f64) / self.scale,
        )
    }
}

impl DisplayList {
    /// Where the scene panel is and what part of the world it shows.
    pub fn scene_view(&self) -> Option<SceneView> {
        let (p, m) = (self.scene_panel?, self.scene?);
        let lo = m.to_world(Pt::new(p.min.x, p.max.y));
        let hi = m.to_world(Pt::new(p.max.x, p.min.y));
        Some(SceneView {
            panel: [p.min.x, p.min.y, p.width(), p.height()],
            world: [lo.x, lo.y, hi.x, hi.y],
        })
    }

    pub fn new(width: u32, height: u32, background: Rgba) -> Self {
        DisplayList {
            width,
            height,
            background,
            items: Vec::new(),
            targets: Vec::new(),
            scene: None,
            scene_panel: None,
            caption_panel: None,
            heavy: false,
        }
    }

    pub fn push(&mut self, item: Item) {
        self.items.push(item);
    }

    /// The target under `p`, the last drawn winning.
    pub fn target_at(&self, p: Pt) -> Option<u32> {
        self.targets.iter().rev().find(|(r, _)| r.contains(p)).map(|&(_, t)| t)
    }

    /// Every coordinate, width and text size multiplied by `s`, into a list of
    /// `width × height` pixels.
    /// Every text at least `min` pixels (a few labels, such as a grid
    /// cell's visit number, are drawn smaller than the smallest text).
    pub fn enlarge_text(&mut self, min: f32) {
        for it in &mut self.items {
            if let Item::Text(t) = it {
                t.size = t.size.max(min);
            }
        }
    }

    /// Every stroke at least `min` wide.
    pub fn thicken(&mut self, min: f32) {
        if min <= 0.0 {
            return;
        }
        let th = |st: &mut Stroke| st.width = st.width.max(min);
        for it in &mut self.items {
            match it {
                Item::Line { stroke, .. } | Item::Arrow { stroke, .. } | Item::Polyline { stroke, .. } => th(stroke),
                Item::Polygon { stroke, .. } | Item::Rect { stroke, .. } | Item::Circle { stroke, .. } => {
                    stroke.iter_mut().for_each(th)
                }
                Item::Text(_) => {}
            }
        }
    }

    pub fn scaled(mut self, s: f32, width: u32, height: u32) -> Self {
        let sp = |p: &mut Pt| *p *= s;
        let ss = |st: &mut Stroke| st.width *= s;
        for it in &mut self.items {
            match it {
                Item::Line { a, b, stroke } | Item::Arrow { a, b, stroke, .. } => {
                    sp(a);
                    sp(b);
                    ss(stroke);
                }
                Item::Polyline { points, stroke, .. } => {
                    points.iter_mut().for_each(sp);
                    ss(stroke);
                }
                Item::Polygon { points, stroke, .. } => {
                    points.iter_mut().for_each(sp);
                    stroke.iter_mut().for_each(ss);
                }
                Item::Rect { rect, stroke, .. } => {
                    sp(&mut rect.min);
                    sp(&mut rect.max);
                    stroke.iter_mut().for_each(ss);
                }
                Item::Circle {
                    center, radius, stroke, ..
                } => {
                    sp(center);
                    *radius *= s;
                    stroke.iter_mut().for_each(ss);
                }
                Item::Text(t) => {
                    sp(&mut t.pos);
                    t.size *= s;
                }
            }
            if let Item::Arrow { head, .. } = it {
                *head *= s;
            }
        }
        for (r, _) in &mut self.targets {
            sp(&mut r.min);
            sp(&mut r.max);
        }
        for r in self.scene_panel.iter_mut().chain(&mut self.caption_panel) {
            sp(&mut r.min);
            sp(&mut r.max);
        }
        if let Some(m) = &mut self.scene {
            m.scale *= s as f64;
            m.offset = [m.offset[0] * s as f64, m.offset[1] * s as f64];
            sp(&mut m.area.min);
            sp(&mut m.area.max);
        }
        self.width = width;
        self.height = height;
        self
    }
}
