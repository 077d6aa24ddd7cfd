//! Placing a lesson's notes: each goes to the first frame whose step the
//! trace writes with the note's `op` and every other field of its `at`.

use super::Outcome;
use crate::lesson::{Lesson, LessonError};
use serde_json::Value;

/// The frame (numbered from 0, the intro) and the text of every note, in
/// frame order; notes on one frame are joined. A note that matches no step
/// is an error naming it, in `file`.
pub fn place_notes(lesson: &Lesson, outcome: &Outcome, file: &str) -> Result<Vec<(usize, String)>, LessonError> {
    if lesson.notes.is_empty() {
        return Ok(Vec::new());
    }
    // Frame f shows step f - 1. Only the steps of a note's op are written
    // out to compare: a lesson of a million steps stays quick to edit.
    let frames = outcome.frames();
    let same = |a: &Value, b: &Value| match (a.as_f64(), b.as_f64()) {
        (Some(x), Some(y)) => x == y,
        _ => a == b,
    };
    let mut placed: Vec<(usize, String)> = Vec::new();
    for (i, note) in lesson.notes.iter().enumerate() {
        let op = note.at.get("op").and_then(Value::as_str).unwrap_or("");
        let hit = (1..frames.len()).filter(|&f| frames.op_at(f) == Some(op)).find(|&f| {
            outcome
                .step_json(f - 1)
                .is_some_and(|s| note.at.iter().all(|(key, v)| s.get(key).is_some_and(|w| same(v, w))))
        });
        let Some(f) = hit else {
            let kinds = frames.ops();
            let message = if kinds.contains(&op) {
                format!(
                    "no `{op}` step has {}: `treestep check --steps` lists each step's fields",
                    note.at
                        .iter()
                        .filter(|(k, _)| *k != "op")
                        .map(|(k, v)| format!("{k} {v}"))
                        .collect::<Vec<_>>()
                        .join(" and ")
                )
            } else {
                format!(
                    "a {} lesson has no `{op}` step; its steps are {}",
                    lesson.scene.kind(),
                    kinds.join(", ")
                )
            };
            return Err(LessonError {
                file: file.to_string(),
                field: Some(format!("notes[{i}].at")),
                position: note.position,
                message,
            });
        };
        // (A prompt before its step: on the frame that leads up to it.)
        let f = match note.show {
            crate::lesson::Show::Step => f,
            crate::lesson::Show::Before => f - 1,
        };
        placed.push((f, note.text.clone()));
    }
    placed.sort_by_key(|p| p.0);
    let mut out: Vec<(usize, String)> = Vec::new();
    for (f, t) in placed {
        match out.last_mut() {
            Some(last) if last.0 == f => {
                last.1.push(' ');
                last.1.push_str(&t);
            }
            _ => out.push((f, t)),
        }
    }
    Ok(out)
}
