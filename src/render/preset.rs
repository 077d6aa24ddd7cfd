//! What a frame shows and how large: the screen and projector presets, and
//! the panels a lecturer may choose by hand.

/// One of a frame's panels. The header (the title and the frame counter)
/// is always drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Panel {
    Scene,
    Tree,
    Stack,
    Output,
    Code,
    Caption,
}

impl Panel {
    pub const ALL: [Panel; 6] = [
        Panel::Scene,
        Panel::Tree,
        Panel::Stack,
        Panel::Output,
        Panel::Code,
        Panel::Caption,
    ];

    /// As `--panels` names it.
    pub fn name(self) -> &'static str {
        match self {
            Panel::Scene => "scene",
            Panel::Tree => "tree",
            Panel::Stack => "stack",
            Panel::Output => "output",
            Panel::Code => "code",
            Panel::Caption => "caption",
        }
    }

    fn bit(self) -> u8 {
        1 << Panel::ALL.iter().position(|&p| p == self).unwrap_or(0)
    }
}

/// A set of panels.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Panels(u8);

impl Panels {
    pub const ALL: Panels = Panels(0b11_1111);
    pub const NONE: Panels = Panels(0);

    pub fn of(panels: &[Panel]) -> Panels {
        Panels(panels.iter().fold(0, |m, p| m | p.bit()))
    }

    pub fn has(self, p: Panel) -> bool {
        self.0 & p.bit() != 0
    }

    pub fn with(self, p: Panel) -> Panels {
        Panels(self.0 | p.bit())
    }

    pub fn without(self, p: Panel) -> Panels {
        Panels(self.0 & !p.bit())
    }

    /// Reads `--panels`: names from [`Panel::name`], separated by commas.
    pub fn parse(s: &str) -> Result<Panels, String> {
        let mut set = Panels::NONE;
        for word in s.split(',').map(str::trim) {
            let p = Panel::ALL.iter().find(|p| p.name() == word).ok_or_else(|| {
                let names: Vec<&str> = Panel::ALL.iter().map(|p| p.name()).collect();
                format!("no panel is called {word:?}; the panels are {}", names.join(", "))
            })?;
            set = set.with(*p);
        }
        if set == Panels::NONE {
            return Err("name at least one panel".into());
        }
        Ok(set)
    }
}

/// How a frame is sized for where it is shown.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Preset {
    /// Every panel, laid out at 1280×720 and scaled to the frame: for a
    /// screen, a handout, the app.
    #[default]
    Screen,
    /// For a lecture hall. At 1280×720 every text is at least 24 px (18 pt
    /// on a 720-pixel slide, the usual least for projected text), titles
    /// are larger still, lines are at least 2.5 px, and text is drawn no
    /// lighter than regular. The frame keeps the scene, the caption and the
    /// one panel that matters in its phase: the stack of a traversal, the
    /// tree of a build, the queue of a nearest-neighbour search.
    Projector,
}

impl Preset {
    /// As `--preset` names it.
    pub fn name(self) -> &'static str {
        match self {
            Preset::Screen => "screen",
            Preset::Projector => "projector",
        }
    }

    /// How many frame pixels a logical pixel takes in a frame `w × h`, at
    /// least: the smallest text, [`super::layout::SMALLEST_TEXT`], comes
    /// out at 24 px or more at 1280×720 and larger (in proportion), and
    /// at a 4:3 projector's 1024×768 too: a frame narrower than 16:9 keeps
    /// the scale of its height's 16:9 frame, up to 1280×720's. Only a frame
    /// smaller than 1024×720 scales down.
    pub fn scale(self, w: u32, h: u32) -> Option<f32> {
        match self {
            Preset::Screen => None,
            Preset::Projector => {
                let (w, h) = (w as f32, h as f32);
                let fit = (w / super::layout::BASE.0).min(h / super::layout::BASE.1);
                let narrow = (w / 1024.0).min(h / super::layout::BASE.1).min(1.0);
                Some(fit.max(narrow) * PROJECTOR_SCALE)
            }
        }
    }

    /// The thinnest line, in logical pixels.
    pub fn min_line(self) -> f32 {
        match self {
            Preset::Screen => 0.0,
            Preset::Projector => 2.5 / PROJECTOR_SCALE,
        }
    }

    /// Whether text is drawn heavier than the font's own (light) weight.
    pub fn heavy_text(self) -> bool {
        self == Preset::Projector
    }
}

/// The projector's scale at 1280×720: the smallest text, 10.5 logical
/// pixels, comes out at 24.2 px, a panel's title (13) at 29.9 px and the
/// frame's title (20) at 46 px.
pub const PROJECTOR_SCALE: f32 = 2.3;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn panels_parse_from_their_names() {
        let p = Panels::parse("scene, stack,caption").unwrap();
        assert!(p.has(Panel::Scene) && p.has(Panel::Stack) && p.has(Panel::Caption));
        assert!(!p.has(Panel::Tree) && !p.has(Panel::Output) && !p.has(Panel::Code));
        let all = Panels::parse("scene,tree,stack,output,code,caption").unwrap();
        assert_eq!(all, Panels::ALL);
        let e = Panels::parse("scene,queue").unwrap_err();
        assert!(
            e.contains("\"queue\"") && e.contains("scene, tree, stack, output, code, caption"),
            "{e}"
        );
        assert!(Panels::parse("").is_err());
    }

    #[test]
    fn the_projector_makes_the_smallest_text_24_px_at_1280_by_720() {
        let s = Preset::Projector.scale(1280, 720).unwrap();
        assert!(super::super::layout::SMALLEST_TEXT * s >= 24.0, "{s}");
        assert!(Preset::Projector.min_line() * s >= 2.5);
        assert_eq!(Preset::Screen.scale(1280, 720), None);
        for (w, h) in [(1024, 768), (1920, 1080), (1280, 1024), (1400, 1050)] {
            let s = Preset::Projector.scale(w, h).unwrap();
            assert!(super::super::layout::SMALLEST_TEXT * s >= 24.0, "{w}x{h}: {s}");
        }
    }
}
