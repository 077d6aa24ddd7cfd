//! serde's words put as a lesson's author reads them: what the field takes,
//! in the format's terms (a list, an object, the documented range of a
//! number, the names an enum field takes), then what was found.
//! `invalid type: map, expected a number` becomes `takes a number; found
//! an object`, and `expected value` at an enum field becomes `must be one
//! of "front_to_back", "back_to_front"; found 3`.

use super::{DEFAULT_MAX_DEPTH, MAX_QUADTREE_DEPTH};

/// What an integer field takes, as `docs/lessons.md` gives it, by the
/// field's own name (its path's last part, without indices).
fn documented_range(field: &str) -> Option<String> {
    let name = field.rsplit('.').next().unwrap_or(field);
    let name = name.split('[').next().unwrap_or(name);
    Some(match name {
        "capacity" => "a whole number from 1 to 1000000 (default 1)".into(),
        "max_depth" => format!("a whole number from 0 to {MAX_QUADTREE_DEPTH} (default {DEFAULT_MAX_DEPTH})"),
        "seed" => "a whole number, 0 or more (default 0)".into(),
        "cells" => "a whole number of cells from 1 to 4096".into(),
        "pixels" => format!("a whole number from 1 to {}", super::MAX_PIXELS),
        _ => return None,
    })
}

/// A type as serde names it, put in JSON's words.
fn json_words(what: &str) -> String {
    let what = what.trim();
    let swapped = [
        ("an array of length ", "a list of "),
        ("a sequence", "a list"),
        ("an array", "a list"),
        ("a map", "an object"),
        ("a boolean", "true or false"),
    ];
    for (serde, json) in swapped {
        if let Some(rest) = what.strip_prefix(serde) {
            let items = if serde.ends_with("length ") { " items" } else { "" };
            return format!("{json}{rest}{items}");
        }
    }
    what.to_string()
}

/// What serde found (`integer `3``, `map`, `string "x"`), as JSON shows it.
fn found_words(found: &str) -> String {
    let found = found.trim();
    for kind in ["integer ", "floating point ", "boolean "] {
        if let Some(v) = found.strip_prefix(kind) {
            return v.trim_matches('`').to_string();
        }
    }
    match found {
        "map" => "an object".into(),
        "sequence" => "a list".into(),
        "unit value" | "null" => "null".into(),
        _ => found.strip_prefix("string ").unwrap_or(found).to_string(),
    }
}

/// The backticked names in serde's `expected `a` or `b`` or `expected one
/// of `a`, `b`, `c``, in order.
fn backticked(list: &str) -> Vec<&str> {
    list.trim_start_matches("one of ")
        .split([',', ' '])
        .filter_map(|w| w.strip_prefix('`')?.strip_suffix('`'))
        .collect()
}

/// The names in serde's list, quoted as JSON writes them; `None` if none.
pub(super) fn quoted_names(expected: &str) -> Option<Vec<String>> {
    let names: Vec<String> = backticked(expected).iter().map(|n| format!("\"{n}\"")).collect();
    (!names.is_empty()).then_some(names)
}

/// The names a field takes, from a list of two or more (`one of`, `or`).
fn names_of(expected: &str) -> Option<Vec<String>> {
    let several = expected.starts_with("one of ") || expected.contains(" or ");
    several.then(|| quoted_names(expected)).flatten()
}

/// The message in the lesson's terms, for the error at `field`. `names`
/// gives, where serde could not, the names an enum field takes, and
/// `value` the JSON text found there.
pub fn explain(field: Option<&str>, message: &str, names: Option<&[String]>, value: Option<&str>) -> String {
    let takes = |expected: &str| {
        let expected = expected.trim();
        let whole =
            expected.starts_with("a whole number") || matches!(expected, "u8" | "u16" | "u32" | "u64" | "usize");
        let range = whole.then(|| field.and_then(documented_range)).flatten();
        range.unwrap_or_else(|| match expected {
            "f64" | "f32" => "a number".into(),
            "bool" => "true or false".into(),
            "u8" | "u16" | "u32" | "u64" | "usize" => "a whole number, 0 or more".into(),
            _ => json_words(expected),
        })
    };
    if let (Some(names), Some(v)) = (names, value) {
        return format!("must be one of {}; found {v}", names.join(", "));
    }
    if let Some(rest) = message.strip_prefix("unknown variant ") {
        if let Some((found, expected)) = rest.split_once(", expected ") {
            if let Some(names) = names_of(expected) {
                let found = found.trim_matches('`');
                return format!("must be one of {}; found \"{found}\"", names.join(", "));
            }
        }
    }
    if let Some(rest) = message.strip_prefix("unknown field ") {
        if let Some((found, expected)) = rest.split_once(", expected ") {
            let found = found.trim_matches('`');
            let names = backticked(expected);
            // A slip of a letter or two; short names need a closer match.
            let near_enough = if found.chars().count() <= 5 { 1 } else { 2 };
            let near = names.iter().filter(|n| {
                let d = edits(n, found);
                d <= near_enough && d < found.chars().count()
            });
            if let Some(near) = near.min_by_key(|n| edits(n, found)) {
                return format!("unknown field; did you mean \"{near}\"?");
            }
            // As many of the fields as fit the line, in the format's order.
            let mut list = String::new();
            for (k, n) in names.iter().enumerate() {
                if list.len() + n.len() > 56 {
                    list += &format!(" and {} more", names.len() - k);
                    break;
                }
                list += &format!("{}{n}", if k == 0 { "" } else { ", " });
            }
            return format!("unknown field; this object takes {list}");
        }
    }
    for lead in ["invalid type: ", "invalid value: "] {
        if let Some(rest) = message.strip_prefix(lead) {
            if let Some((found, expected)) = rest.rsplit_once(", expected ") {
                return format!("takes {}; found {}", takes(expected), found_words(found));
            }
        }
    }
    if let Some((head, expected)) = message.split_once(", expected ") {
        if let Some(n) = head.strip_prefix("invalid length ") {
            let items = if n == "1" { "item" } else { "items" };
            return format!("takes {}; found a list of {n} {items}", takes(expected));
        }
    }
    if message == "expected ident" {
        return "this is not JSON: the words JSON knows are true, false and null".into();
    }
    if message == "expected value" {
        return "expected a value here: a number, a string, a list or an object".into();
    }
    message.to_string()
}

/// The edit distance between two names (Levenshtein's, by characters).
fn edits(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut diag = row[0];
        row[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let next = (diag + usize::from(ca != cb)).min(row[j] + 1).min(row[j + 1] + 1);
            diag = row[j + 1];
            row[j + 1] = next;
        }
    }
    row[b.len()]
}

#[cfg(test)]
mod tests {
    use super::explain;

    #[test]
    fn serde_words_become_the_formats() {
        assert_eq!(
            explain(Some("ray.max_t"), "invalid type: map, expected a number", None, None),
            "takes a number; found an object"
        );
        assert_eq!(
            explain(Some("title"), "invalid type: sequence, expected a string", None, None),
            "takes a string; found a list"
        );
        assert_eq!(
            explain(
                Some("capacity"),
                "invalid type: boolean `true`, expected a whole number from 0 to 18446744073709551615",
                None,
                None
            ),
            "takes a whole number from 1 to 1000000 (default 1); found true"
        );
        assert_eq!(
            explain(
                Some("order"),
                "unknown variant `up`, expected `back_to_front` or `front_to_back`",
                None,
                None
            ),
            "must be one of \"back_to_front\", \"front_to_back\"; found \"up\""
        );
        let names = ["\"first\"".to_string(), "\"random\"".to_string()];
        assert_eq!(
            explain(Some("splitter.rule"), "expected value", Some(&names), Some("3")),
            "must be one of \"first\", \"random\"; found 3"
        );
        assert_eq!(
            explain(
                Some("cells[1]"),
                "invalid type: string \"x\", expected a whole number from 0 to 4294967295",
                None,
                None
            ),
            "takes a whole number of cells from 1 to 4096; found \"x\""
        );
        assert_eq!(explain(None, "trailing characters", None, None), "trailing characters");
        assert_eq!(
            explain(
                Some("max_xdepth"),
                "unknown field `max_xdepth`, expected one of `title`, `max_depth`",
                None,
                None
            ),
            "unknown field; did you mean \"max_depth\"?"
        );
        assert_eq!(
            explain(
                Some("colour"),
                "unknown field `colour`, expected `title` or `kind`",
                None,
                None
            ),
            "unknown field; this object takes title, kind"
        );
    }
}
