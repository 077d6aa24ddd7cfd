//! Lecturer's notes: a few words for a frame, tied to an event of the trace
//! (`{"op": "pop", "node": "C+"}`) rather than to a frame number, so that
//! they stay with their step when the scene is edited.

use super::values::prose;
use serde::de::{self, Deserializer};
use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};

/// The longest note, in characters: a few lines under the caption.
pub const MAX_NOTE: usize = 300;
/// The most notes a lesson may carry.
pub const MAX_NOTES: usize = 1000;

/// Which frame a note goes to: its step's, or the one before it, for an
/// "ask the room" prompt that the step's own caption would answer.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Show {
    #[default]
    Step,
    Before,
}

impl Show {
    fn is_step(&self) -> bool {
        *self == Show::Step
    }
}

/// A note, shown under the caption of the first frame whose step matches
/// `at` (or of the frame before it, with `"show": "before"`), and written
/// into `index.json` as that frame's speaker note.
#[derive(Clone, Debug, Serialize)]
pub struct Note {
    /// The step: its `op`, and any other fields of the step as the trace
    /// writes them.
    pub at: Map<String, Value>,
    pub text: String,
    #[serde(skip_serializing_if = "Show::is_step")]
    pub show: Show,
    /// Where the note's `at` is in the lesson file, for errors.
    #[serde(skip)]
    pub position: Option<(usize, usize)>,
}

/// Two notes are the same note wherever they sit in their files.
impl PartialEq for Note {
    fn eq(&self, other: &Note) -> bool {
        self.at == other.at && self.text == other.text && self.show == other.show
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename = "note")]
pub(super) struct NoteIn {
    #[serde(deserialize_with = "at")]
    at: Map<String, Value>,
    #[serde(deserialize_with = "text")]
    text: String,
    #[serde(default)]
    show: Show,
}

/// The notes of a lesson, read apart from its kind's fields.
#[derive(Deserialize)]
pub(super) struct NotesProbe {
    #[serde(default, deserialize_with = "notes")]
    pub(super) notes: Vec<NoteIn>,
}

fn notes<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<NoteIn>, D::Error> {
    let v = Vec::<NoteIn>::deserialize(d)?;
    if v.len() > MAX_NOTES {
        return Err(de::Error::custom(format!(
            "{} notes; a lesson takes at most {MAX_NOTES}",
            v.len()
        )));
    }
    Ok(v)
}

fn at<'de, D: Deserializer<'de>>(d: D) -> Result<Map<String, Value>, D::Error> {
    let m = Map::<String, Value>::deserialize(d)?;
    match m.get("op") {
        Some(Value::String(_)) => {}
        _ => {
            return Err(de::Error::custom(
                "`at` names a step by its `op` and its fields as the trace writes them, such as {\"op\": \"pop\", \"node\": \"C+\"}",
            ))
        }
    }
    if let Some((k, _)) = m
        .iter()
        .find(|(_, v)| !matches!(v, Value::String(_) | Value::Number(_) | Value::Bool(_)))
    {
        return Err(de::Error::custom(format!(
            "`{k}` must be a string, a number or true/false, as the trace writes it"
        )));
    }
    Ok(m)
}

fn text<'de, D: Deserializer<'de>>(d: D) -> Result<String, D::Error> {
    let s = String::deserialize(d)?;
    if s.trim().is_empty() {
        return Err(de::Error::custom("a note must not be empty"));
    }
    if s.chars().count() > MAX_NOTE {
        return Err(de::Error::custom(format!(
            "a note is at most {MAX_NOTE} characters; this one has {}",
            s.chars().count()
        )));
    }
    prose(&s, "the note").map_err(de::Error::custom)?;
    Ok(s)
}

impl NoteIn {
    /// The note, at `position` in its file.
    pub(super) fn note(self, position: Option<(usize, usize)>) -> Note {
        Note {
            at: self.at,
            text: self.text,
            show: self.show,
            position,
        }
    }
}

/// Where each note's `"at"` key is in `text`: the `k`-th after `"notes"`.
pub(super) fn positions(text: &str, count: usize) -> Vec<Option<(usize, usize)>> {
    let pos = |at: usize| {
        let line = text[..at].matches('\n').count() + 1;
        let col = at - text[..at].rfind('\n').map_or(0, |n| n + 1) + 1;
        (line, col)
    };
    let mut out = Vec::with_capacity(count);
    let mut from = text.find("\"notes\"").unwrap_or(text.len());
    for _ in 0..count {
        match text[from..].find("\"at\"") {
            Some(i) => {
                out.push(Some(pos(from + i)));
                from += i + 4;
            }
            None => out.push(None),
        }
    }
    out
}
