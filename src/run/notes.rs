//! Placing a lesson's notes: each goes to the first frame whose step the
//! trace writes with the note's `op` and every other field of its `at`.

use super::{trace_text, Outcome};
use crate::lesson::{Lesson, LessonError};
use serde_json::Value;

/// The frame (numbered from 0, the intro) and the text of every note, in
/// frame order; notes on one frame are joined. A note that matches no step
/// is an error naming it, in `file`.
pub fn place_notes(lesson: &Lesson, outcome: &Outcome, file: &str) -> Result<Vec<(usize, String)>, LessonError> {
    if lesson.notes.is_empty() {
        return Ok(Vec::new());
    }
    let trace: Value = serde_json::from_str(&trace_text(lesson, outcome)).expect("the trace is JSON");
    let steps = trace["steps"].as_array().map(Vec::as_slice).unwrap_or(&[]);
    let same = |a: &Value, b: &Value| match (a.as_f64(), b.as_f64()) {
        (Some(x), Some(y)) => x == y,
        _ => a == b,
    };
    let mut placed: Vec<(usize, String)> = Vec::new();
    for (i, note) in lesson.notes.iter().enumerate() {
        let hit = steps
            .iter()
            .position(|s| note.at.iter().all(|(k, v)| s.get(k).is_some_and(|w| same(v, w))));
        let Some(k) = hit else {
            let op = note.at.get("op").and_then(Value::as_str).unwrap_or("");
            let ops: Vec<&str> = {
                let mut o: Vec<&str> = steps.iter().filter_map(|s| s["op"].as_str()).collect();
                o.sort_unstable();
                o.dedup();
                o
            };
            let message = if ops.contains(&op) {
                format!(
                    "no `{op}` step has {}: the trace (`treestep trace`) shows each step's fields",
                    note.at
                        .iter()
                        .filter(|(k, _)| *k != "op")
                        .map(|(k, v)| format!("{k} {v}"))
                        .collect::<Vec<_>>()
                        .join(" and ")
                )
            } else {
                format!("this lesson has no `{op}` step; its steps are {}", ops.join(", "))
            };
            return Err(LessonError {
                file: file.to_string(),
                field: Some(format!("notes[{i}].at")),
                position: note.position,
                message,
            });
        };
        placed.push((k + 1, note.text.clone()));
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
