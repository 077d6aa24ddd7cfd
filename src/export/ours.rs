//! Telling an earlier export from anyone else's file. A file may be
//! replaced only if it is, whole, something treestep wrote: its own
//! format's metadata says so (not merely its text somewhere), and it
//! reads as that format to its end. A shell script, a README or lecture
//! notes that mention `treestep export` are none of these.

use super::MARK;

/// What kind of earlier export `bytes` are, if they are one, whole.
pub fn export_kind(bytes: &[u8]) -> Option<&'static str> {
    if is_pdf(bytes) {
        Some("PDF")
    } else if is_gif(bytes) {
        Some("GIF")
    } else if is_png(bytes) {
        Some("APNG")
    } else if is_html(bytes) {
        Some("HTML deck")
    } else if super::pptx::is_ours(bytes) {
        Some("PowerPoint deck")
    } else if is_trace(bytes) {
        Some("trace")
    } else {
        None
    }
}

/// A PDF whose Info dictionary names treestep export as its creator, and
/// whose end is a cross-reference offset and `%%EOF`.
fn is_pdf(b: &[u8]) -> bool {
    if !b.starts_with(b"%PDF-") {
        return false;
    }
    let end = trim_end(b);
    if !end.ends_with(b"%%EOF") {
        return false;
    }
    let Some(sx) = rfind(end, b"startxref") else {
        return false;
    };
    let offset: Option<usize> = std::str::from_utf8(&end[sx + 9..end.len() - 5])
        .ok()
        .and_then(|s| s.trim().parse().ok());
    let Some(offset) = offset.filter(|&o| o < sx) else {
        return false;
    };
    // The trailer (after an xref table) or the xref stream's dictionary.
    let tail = &b[offset..sx];
    let Some(at) = find(tail, b"/Info") else {
        return false;
    };
    // `/Info 40 0 R`, up to the next name or the dictionary's end.
    let refer = &tail[at + 5..];
    let refer = &refer[..refer
        .iter()
        .position(|&c| c == b'/' || c == b'>')
        .unwrap_or(refer.len())];
    let words: Vec<&str> = std::str::from_utf8(refer).unwrap_or("").split_whitespace().collect();
    let [num, gen, "R"] = words[..] else {
        return false;
    };
    let head = format!("{num} {gen} obj");
    let Some(start) = find_at_line_start(b, head.as_bytes()) else {
        return false;
    };
    let obj = &b[start..];
    let obj = &obj[..find(obj, b"endobj").unwrap_or(0)];
    let Some(c) = find(obj, b"/Creator") else {
        return false;
    };
    let value = obj[c + 8..].trim_ascii_start();
    value.starts_with(format!("({MARK})").as_bytes())
}

/// A GIF whose first comment extension is the mark, read block by block
/// to its trailer.
fn is_gif(b: &[u8]) -> bool {
    if !(b.starts_with(b"GIF89a") || b.starts_with(b"GIF87a")) || b.len() < 13 {
        return false;
    }
    let table = |flags: u8| {
        if flags & 0x80 != 0 {
            3usize << ((flags & 7) + 1)
        } else {
            0
        }
    };
    let mut at = 13 + table(b[10]);
    let mut marked = false;
    let mut first_comment = true;
    // Sub-blocks from `at`: returns where they end and what they hold.
    let blocks = |mut at: usize| -> Option<(usize, Vec<u8>)> {
        let mut data = Vec::new();
        loop {
            let n = *b.get(at)? as usize;
            at += 1;
            if n == 0 {
                return Some((at, data));
            }
            if data.len() < 64 {
                data.extend_from_slice(b.get(at..at + n)?);
            }
            at += n;
        }
    };
    loop {
        match b.get(at) {
            Some(0x3B) => return marked && at + 1 == b.len(),
            Some(0x21) => {
                let Some(&label) = b.get(at + 1) else { return false };
                let Some((next, data)) = blocks(at + 2) else {
                    return false;
                };
                if label == 0xFE && first_comment {
                    marked = data == MARK.as_bytes();
                    first_comment = false;
                }
                at = next;
            }
            Some(0x2C) => {
                let Some(&flags) = b.get(at + 9) else { return false };
                at += 10 + table(flags) + 1;
                let Some((next, _)) = blocks(at) else { return false };
                at = next;
            }
            _ => return false,
        }
    }
}

/// A PNG whose `Software` text chunk is the mark, read chunk by chunk,
/// each chunk's CRC checked, to `IEND`.
fn is_png(b: &[u8]) -> bool {
    const SIG: &[u8] = b"\x89PNG\r\n\x1a\n";
    if !b.starts_with(SIG) {
        return false;
    }
    let mut at = SIG.len();
    let mut marked = false;
    let text = [b"Software\0".as_slice(), MARK.as_bytes()].concat();
    while let Some(len) = b.get(at..at + 4) {
        let len = u32::from_be_bytes([len[0], len[1], len[2], len[3]]) as usize;
        let Some(chunk) = b.get(at + 4..at + 8 + len) else {
            return false;
        };
        let Some(crc) = b.get(at + 8 + len..at + 12 + len) else {
            return false;
        };
        if super::zip::crc32(chunk).to_be_bytes() != crc {
            return false;
        }
        let (kind, data) = chunk.split_at(4);
        marked |= kind == b"tEXt" && data == text.as_slice();
        at += 12 + len;
        if kind == b"IEND" {
            return marked && at == b.len();
        }
    }
    false
}

/// An HTML deck: a document whose head's `generator` meta names the mark,
/// and which ends with `</html>`.
fn is_html(b: &[u8]) -> bool {
    let Ok(s) = std::str::from_utf8(b) else {
        return false;
    };
    if !s.starts_with("<!DOCTYPE html>") || !s.trim_end().ends_with("</html>") {
        return false;
    }
    let Some(head) = s.find("<head>").zip(s.find("</head>")).map(|(a, z)| &s[a..z.max(a)]) else {
        return false;
    };
    head.contains(&format!("<meta name=\"generator\" content=\"{MARK} "))
}

/// A trace `treestep trace --out` wrote: JSON in the trace writer's own
/// layout (the title, then the kind, a field a line), with its steps.
fn is_trace(b: &[u8]) -> bool {
    b.starts_with(b"{\n  \"title\": ")
        && b.ends_with(b"\n}\n")
        && find(b, b"\n  \"kind\": ").is_some()
        && find(b, b"\n  \"steps\": [").is_some()
        && serde_json::from_slice::<serde::de::IgnoredAny>(b).is_ok()
}

fn trim_end(b: &[u8]) -> &[u8] {
    let n = b.iter().rposition(|c| !c.is_ascii_whitespace()).map_or(0, |i| i + 1);
    &b[..n]
}

fn find(hay: &[u8], needle: &[u8]) -> Option<usize> {
    hay.windows(needle.len()).position(|w| w == needle)
}

fn rfind(hay: &[u8], needle: &[u8]) -> Option<usize> {
    hay.windows(needle.len()).rposition(|w| w == needle)
}

/// Where `needle` first starts a line (or the file) in `hay`.
fn find_at_line_start(hay: &[u8], needle: &[u8]) -> Option<usize> {
    let mut from = 0;
    while let Some(i) = find(&hay[from..], needle) {
        let at = from + i;
        if at == 0 || matches!(hay[at - 1], b'\n' | b'\r') {
            return Some(at);
        }
        from = at + 1;
    }
    None
}
