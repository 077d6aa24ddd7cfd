//! The paper a handout is printed on.

/// A paper size, in points.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Paper {
    #[default]
    A4,
    Letter,
}

impl Paper {
    pub fn parse(s: &str) -> Option<Paper> {
        match s {
            "a4" | "A4" => Some(Paper::A4),
            "letter" | "Letter" => Some(Paper::Letter),
            _ => None,
        }
    }

    /// Width and height in points, portrait.
    pub fn size(self) -> (f32, f32) {
        match self {
            Paper::A4 => (595.276, 841.89),
            Paper::Letter => (612.0, 792.0),
        }
    }
}
