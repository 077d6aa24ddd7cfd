//! The trace JSON, written field by field as it is produced.

use serde::Serialize;
use std::io::{self, Write};

/// Writes one JSON object, a field per line; an array of objects or arrays
/// gets one element per line. Each element is serialized as it comes, so
/// a trace of millions of steps is never held whole in memory.
pub struct TraceWriter<'w> {
    w: &'w mut dyn Write,
    fields: usize,
}

impl<'w> TraceWriter<'w> {
    pub fn new(w: &'w mut dyn Write) -> io::Result<Self> {
        w.write_all(b"{")?;
        Ok(TraceWriter { w, fields: 0 })
    }

    fn key(&mut self, key: &str) -> io::Result<()> {
        let sep: &[u8] = if self.fields == 0 { b"\n  " } else { b",\n  " };
        self.w.write_all(sep)?;
        self.fields += 1;
        serde_json::to_writer(&mut *self.w, key)?;
        self.w.write_all(b": ")
    }

    /// A field on one line.
    pub fn field<T: Serialize + ?Sized>(&mut self, key: &str, value: &T) -> io::Result<()> {
        self.key(key)?;
        serde_json::to_writer(&mut *self.w, value)?;
        Ok(())
    }

    /// An array of objects or arrays, one element per line (`[]` if empty).
    pub fn lines<T: Serialize, I: IntoIterator<Item = T>>(&mut self, key: &str, items: I) -> io::Result<()> {
        self.key(key)?;
        let mut n = 0;
        for it in items {
            self.w.write_all(if n == 0 { b"[\n    " } else { b",\n    " })?;
            serde_json::to_writer(&mut *self.w, &it)?;
            n += 1;
        }
        self.w.write_all(if n == 0 { b"[]" } else { b"\n  ]" })
    }

    pub fn finish(self) -> io::Result<()> {
        self.w.write_all(if self.fields == 0 { b"}\n" } else { b"\n}\n" })
    }
}
