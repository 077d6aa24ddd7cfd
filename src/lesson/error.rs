//! The one error type of a lesson: the file, the field and the JSON line:column.

use std::fmt;

/// A lesson that cannot be used, with where and why.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LessonError {
    pub file: String,
    /// The field, as a path: `segments[2].a`.
    pub field: Option<String>,
    /// 1-based line and column in the file, where known.
    pub position: Option<(usize, usize)>,
    pub message: String,
}

impl fmt::Display for LessonError {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(f, "{}", self.file)?;
        if let Some((l, c)) = self.position {
            write!(f, ":{l}:{c}")?;
        }
        if let Some(field) = &self.field {
            write!(f, ": field `{field}`")?;
        }
        write!(f, ": {}", self.message)
    }
}

impl std::error::Error for LessonError {}
