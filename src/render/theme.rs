//! Themes: light (for slides), dark, and print. The hues are the Okabe–Ito
//! palette, which stays distinguishable under the common colour-vision
//! deficiencies; every state is also told apart by line style or marker.

use super::display::Rgba;
use serde::Serialize;

/// The Okabe–Ito palette (Okabe & Ito, 2008).
pub mod okabe_ito {
    use super::Rgba;
    pub const ORANGE: Rgba = Rgba::rgb(0xE6, 0x9F, 0x00);
    pub const SKY_BLUE: Rgba = Rgba::rgb(0x56, 0xB4, 0xE9);
    pub const BLUISH_GREEN: Rgba = Rgba::rgb(0x00, 0x9E, 0x73);
    pub const YELLOW: Rgba = Rgba::rgb(0xF0, 0xE4, 0x42);
    pub const BLUE: Rgba = Rgba::rgb(0x00, 0x72, 0xB2);
    pub const VERMILLION: Rgba = Rgba::rgb(0xD5, 0x5E, 0x00);
    pub const REDDISH_PURPLE: Rgba = Rgba::rgb(0xCC, 0x79, 0xA7);
    pub const BLACK: Rgba = Rgba::rgb(0, 0, 0);
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ThemeName {
    Light,
    Dark,
    Print,
}

impl ThemeName {
    pub const ALL: [ThemeName; 3] = [ThemeName::Light, ThemeName::Dark, ThemeName::Print];

    pub fn parse(s: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|t| t.name() == s)
    }

    pub fn name(self) -> &'static str {
        match self {
            ThemeName::Light => "light",
            ThemeName::Dark => "dark",
            ThemeName::Print => "print",
        }
    }

    pub fn theme(self) -> Theme {
        match self {
            ThemeName::Light => Theme::light(),
            ThemeName::Dark => Theme::dark(),
            ThemeName::Print => Theme::print(),
        }
    }
}

/// The colours of a frame, by role.
#[derive(Clone, Debug, PartialEq)]
pub struct Theme {
    pub name: ThemeName,
    pub background: Rgba,
    pub panel: Rgba,
    pub panel_edge: Rgba,
    pub text: Rgba,
    pub muted: Rgba,
    /// Segments, shapes and points not yet reached.
    pub ink: Rgba,
    /// The front side of a line, or what is inside a query.
    pub front: Rgba,
    /// The back side.
    pub back: Rgba,
    /// A passed test (solid, with a dot marker).
    pub hit: Rgba,
    /// A failed test (dashed, with a cross marker).
    pub miss: Rgba,
    /// On the stack or queue.
    pub active: Rgba,
    /// The step's own item (thick, with a halo).
    pub current: Rgba,
    /// The answer: painted segments, the closest hit, found points.
    pub done: Rgba,
    /// The ray and the eye.
    pub ray: Rgba,
    /// Highlight behind the current pseudo-code line.
    pub code_highlight: Rgba,
    /// Fills that tell apart neighbours on the screen strip.
    pub cycle: [Rgba; 6],
}

impl Theme {
    pub fn light() -> Self {
        use okabe_ito::*;
        Theme {
            name: ThemeName::Light,
            background: Rgba::rgb(0xFF, 0xFF, 0xFF),
            panel: Rgba::rgb(0xF6, 0xF6, 0xF4),
            panel_edge: Rgba::rgb(0xC8, 0xC8, 0xC4),
            text: Rgba::rgb(0x1A, 0x1A, 0x1A),
            muted: Rgba::rgb(0x6B, 0x6B, 0x6B),
            ink: Rgba::rgb(0x55, 0x55, 0x55),
            front: SKY_BLUE,
            back: ORANGE,
            hit: BLUISH_GREEN,
            miss: VERMILLION,
            active: BLUE,
            // Okabe–Ito's reddish purple a shade darker: 3.4:1 on the panels
            // (the palette's own is 2.8:1).
            current: Rgba::rgb(0xC0, 0x6A, 0x9C),
            done: BLACK,
            ray: VERMILLION,
            code_highlight: Rgba::rgb(0xFB, 0xF1, 0xB0),
            cycle: [SKY_BLUE, ORANGE, BLUISH_GREEN, REDDISH_PURPLE, YELLOW, BLUE],
        }
    }

    pub fn dark() -> Self {
        use okabe_ito::*;
        Theme {
            name: ThemeName::Dark,
            background: Rgba::rgb(0x1B, 0x1C, 0x1E),
            panel: Rgba::rgb(0x26, 0x27, 0x2A),
            panel_edge: Rgba::rgb(0x4A, 0x4C, 0x50),
            text: Rgba::rgb(0xEC, 0xEC, 0xEA),
            muted: Rgba::rgb(0xA4, 0xA4, 0xA0),
            ink: Rgba::rgb(0xB8, 0xB8, 0xB4),
            front: SKY_BLUE,
            back: ORANGE,
            hit: BLUISH_GREEN,
            miss: VERMILLION,
            active: Rgba::rgb(0x4F, 0xA3, 0xE0),
            current: REDDISH_PURPLE,
            done: Rgba::rgb(0xFF, 0xFF, 0xFF),
            ray: VERMILLION,
            code_highlight: Rgba::rgb(0x4A, 0x43, 0x1C),
            cycle: [SKY_BLUE, ORANGE, BLUISH_GREEN, REDDISH_PURPLE, YELLOW, BLUE],
        }
    }

    /// Black on white with greys, for handouts printed without colour: states
    /// are told apart by line style and markers alone.
    pub fn print() -> Self {
        Theme {
            name: ThemeName::Print,
            background: Rgba::rgb(0xFF, 0xFF, 0xFF),
            panel: Rgba::rgb(0xFF, 0xFF, 0xFF),
            panel_edge: Rgba::rgb(0x80, 0x80, 0x80),
            text: Rgba::rgb(0, 0, 0),
            muted: Rgba::rgb(0x50, 0x50, 0x50),
            ink: Rgba::rgb(0x70, 0x70, 0x70),
            front: Rgba::rgb(0xA0, 0xA0, 0xA0),
            back: Rgba::rgb(0x50, 0x50, 0x50),
            hit: Rgba::rgb(0, 0, 0),
            miss: Rgba::rgb(0x40, 0x40, 0x40),
            active: Rgba::rgb(0x20, 0x20, 0x20),
            current: Rgba::rgb(0, 0, 0),
            done: Rgba::rgb(0, 0, 0),
            ray: Rgba::rgb(0, 0, 0),
            code_highlight: Rgba::rgb(0xDD, 0xDD, 0xDD),
            // Greys far apart from one to the next (black text keeps 5:1
            // on the darkest); the strip also outlines each span.
            cycle: [
                Rgba::rgb(0xF0, 0xF0, 0xF0),
                Rgba::rgb(0x98, 0x98, 0x98),
                Rgba::rgb(0xD2, 0xD2, 0xD2),
                Rgba::rgb(0x80, 0x80, 0x80),
                Rgba::rgb(0xB8, 0xB8, 0xB8),
                Rgba::rgb(0xE0, 0xE0, 0xE0),
            ],
        }
    }

    /// A region tint: the colour faded towards the background.
    pub fn tint(&self, c: Rgba, amount: f32) -> Rgba {
        let mix = |a: u8, b: u8| (a as f32 * amount + b as f32 * (1.0 - amount)).round() as u8;
        Rgba::rgb(
            mix(c.0, self.background.0),
            mix(c.1, self.background.1),
            mix(c.2, self.background.2),
        )
    }
}
