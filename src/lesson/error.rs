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
            write!(f, ": field `{}`", short_path(&tidy(field)))?;
        }
        write!(f, ": {}", tidy(&self.message))
    }
}

impl std::error::Error for LessonError {}

/// A field's path cut to fit the line: its start and its end, which name
/// the object and the value, with "…" between.
fn short_path(path: &str) -> String {
    const MOST: usize = 48;
    let chars: Vec<char> = path.chars().collect();
    if chars.len() <= MOST {
        return path.to_string();
    }
    let head: String = chars[..20].iter().collect();
    let tail: String = chars[chars.len() - 27..].iter().collect();
    format!("{head}…{tail}")
}

/// The longest quoted value a message shows whole.
const LONGEST: usize = 40;

/// A message fit for one line of a terminal, in the lesson's terms: control
/// characters escaped, a long quoted value cut with "…", a long number
/// written short, and serde's Rust type names put as the JSON they expect.
pub fn tidy(message: &str) -> String {
    let mut s = message.to_string();
    for (rust, json) in [
        ("a sequence", "a list"),
        ("a map", "an object"),
        ("u8", "a whole number from 0 to 255"),
        ("u16", "a whole number from 0 to 65535"),
        ("u32", "a whole number from 0 to 4294967295"),
        ("u64", "a whole number from 0 to 18446744073709551615"),
        ("usize", "a whole number"),
        ("f64", "a number"),
    ] {
        s = s.replace(&format!("expected {rust}"), &format!("expected {json}"));
    }
    s = rename_types(&s);
    let mut out = String::with_capacity(s.len());
    let mut quoted: Option<(char, usize)> = None;
    let chars: Vec<char> = s.chars().collect();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        match quoted {
            Some((q, _)) if c == q => quoted = None,
            Some((q, n)) => {
                if n == LONGEST - 4 {
                    out.push('…');
                    // Skip to the closing quote.
                    while i + 1 < chars.len() && chars[i + 1] != q {
                        i += 1;
                    }
                    quoted = Some((q, n + 1));
                    i += 1;
                    continue;
                }
                quoted = Some((q, n + 1));
            }
            None if c == '`' || c == '"' => quoted = Some((c, 0)),
            None if c.is_ascii_digit() => {
                let start = i;
                while i < chars.len() && (chars[i].is_ascii_digit() || chars[i] == '.') {
                    i += 1;
                }
                let num: String = chars[start..i].iter().collect();
                match num.parse::<f64>() {
                    Ok(v) if num.len() > 20 => out.push_str(&format!("{v:e}")),
                    _ => out.push_str(&num),
                }
                continue;
            }
            None => {}
        }
        if breaks_a_line(c) {
            out.extend(c.escape_default());
        } else if quoted.is_none_or(|(_, n)| n <= LONGEST - 4) {
            out.push(c);
        }
        i += 1;
    }
    out
}

/// Whether a terminal or a log may take `c` as a line break or a control:
/// the C0 and C1 controls, the line and paragraph separators, and the
/// invisible marks that reorder or hide text (bidirectional overrides and
/// isolates, zero-width characters, the byte-order mark).
fn breaks_a_line(c: char) -> bool {
    c.is_control()
        || matches!(c, '\u{2028}' | '\u{2029}' | '\u{200B}'..='\u{200F}' | '\u{202A}'..='\u{202E}' | '\u{2060}'..='\u{2069}' | '\u{FEFF}')
}

/// serde names the Rust type it expected (`struct RawBox`, `enum RuleName`);
/// a lesson's author knows JSON.
fn rename_types(s: &str) -> String {
    let mut out = String::new();
    let mut rest = s;
    while let Some(at) = ["tuple struct ", "struct ", "enum "]
        .iter()
        .filter_map(|w| rest.find(w).map(|i| (i, *w)))
        .min()
    {
        let (i, word) = at;
        let after = &rest[i + word.len()..];
        let name_len = after
            .find(|c: char| !c.is_alphanumeric() && c != '_')
            .unwrap_or(after.len());
        let is_type = after[..name_len].starts_with(|c: char| c.is_ascii_uppercase());
        out.push_str(&rest[..i]);
        if is_type {
            out.push_str(if word == "enum " {
                "one of the names the format gives"
            } else {
                "an object"
            });
            rest = &after[name_len..];
            // "struct X with 7 elements": the count is of Rust fields.
            if let Some(tail) = rest.strip_prefix(" with ") {
                let n = tail.find(" elements").or_else(|| tail.find(" element"));
                if let Some(n) = n.filter(|&n| tail[..n].chars().all(|c| c.is_ascii_digit())) {
                    let skip = tail[n..]
                        .strip_prefix(" elements")
                        .map_or(" element".len(), |_| " elements".len());
                    rest = &tail[n + skip..];
                }
            }
        } else {
            out.push_str(word);
            rest = after;
        }
    }
    out.push_str(rest);
    out
}

#[cfg(test)]
mod tests {
    use super::tidy;

    #[test]
    fn messages_are_one_short_line_in_json_terms() {
        assert_eq!(tidy("unknown variant `grid\n`"), "unknown variant `grid\\n`");
        assert_eq!(tidy("unknown field `x\ny`"), "unknown field `x\\ny`");
        assert!(!tidy("`\u{1b}[31m`").contains('\u{1b}'));
        assert_eq!(tidy("name `a\u{2028}b\u{2029}`"), "name `a\\u{2028}b\\u{2029}`");
        assert_eq!(tidy("`\u{202E}evil`"), "`\\u{202e}evil`");
        let long = format!("the name \"{}\" is too long", "a".repeat(100_000));
        let t = tidy(&long);
        assert!(
            t.chars().count() < 100 && t.contains('…') && t.ends_with("\" is too long"),
            "{t}"
        );
        let big = format!("coordinate 1{} is out of range", "0".repeat(300));
        assert_eq!(tidy(&big), "coordinate 1e300 is out of range");
        assert_eq!(
            tidy("invalid type: null, expected struct Probe"),
            "invalid type: null, expected an object"
        );
        assert_eq!(
            tidy("invalid length 1, expected struct BspLesson with 7 elements"),
            "invalid length 1, expected an object"
        );
        assert_eq!(
            tidy("integer `300`, expected u8"),
            "integer `300`, expected a whole number from 0 to 255"
        );
        assert_eq!(
            tidy("expected enum RuleName"),
            "expected one of the names the format gives"
        );
        assert_eq!(tidy("a struct is fine in words"), "a struct is fine in words");
    }
}
