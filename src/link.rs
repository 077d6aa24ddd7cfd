//! The web sandbox's address: where a student is, in the URL fragment.
//!
//! `#lesson=quadtree-nearest&frame=12&mode=predict` names a shipped lesson,
//! the frame (counted from 1, as the sandbox shows it) and the mode. A
//! shared scene travels in the link itself: `#scene=...` is the lesson's
//! JSON, deflated and written in URL-safe base64, so a link opens the same
//! scene for anyone with no server to keep it.

use base64::Engine;

/// The largest scene (its JSON) that Share puts in a link. Compressed, a
/// scene this size comes to a link of a few tens of kilobytes, which every
/// browser, chat and mail program carries whole.
pub const MAX_SHARED_SCENE: usize = 50 * 1024;
/// The most a link's scene may inflate to: a damaged or hostile link is
/// refused before it fills the tab's memory.
pub const MAX_INFLATED: usize = 4 << 20;
/// The longest fragment read; a longer one is refused unread.
pub const MAX_FRAGMENT: usize = 1 << 20;

/// A place in the sandbox, as the address carries it.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Place {
    /// A shipped lesson's name.
    pub lesson: Option<String>,
    /// A shared scene: the lesson's JSON.
    pub scene: Option<String>,
    /// The frame shown, from 0 (the address counts from 1).
    pub frame: Option<usize>,
    pub predict: bool,
}

impl Place {
    /// The fragment for this place, without the `#`. The scene is deflated
    /// and encoded; a scene over [`MAX_SHARED_SCENE`] is refused.
    pub fn fragment(&self) -> Result<String, String> {
        let mut parts = Vec::new();
        if let Some(s) = &self.scene {
            parts.push(format!("scene={}", encode_scene(s)?));
        } else if let Some(l) = &self.lesson {
            parts.push(format!("lesson={}", escape(l)));
        }
        if let Some(f) = self.frame {
            parts.push(format!("frame={}", f + 1));
        }
        if self.predict {
            parts.push("mode=predict".into());
        }
        Ok(parts.join("&"))
    }

    /// Reads a fragment (with or without its `#`). An empty one is the
    /// default place. A key it does not know is refused, so a typo in a
    /// hand-made link is said rather than ignored.
    pub fn parse(fragment: &str) -> Result<Place, String> {
        let f = fragment.strip_prefix('#').unwrap_or(fragment);
        if f.len() > MAX_FRAGMENT {
            return Err(format!(
                "the link is {} long; links are read up to {}",
                kb(f.len()),
                kb(MAX_FRAGMENT)
            ));
        }
        let mut p = Place::default();
        for pair in f.split('&').filter(|s| !s.is_empty()) {
            let (k, v) = pair.split_once('=').unwrap_or((pair, ""));
            match k {
                "lesson" => p.lesson = Some(unescape(v)),
                "scene" => p.scene = Some(decode_scene(v)?),
                "frame" => {
                    let n: usize = v
                        .parse()
                        .ok()
                        .filter(|&n| n >= 1)
                        .ok_or_else(|| format!("frame={v}: a frame is a whole number from 1"))?;
                    p.frame = Some(n - 1);
                }
                "mode" => match v {
                    "predict" => p.predict = true,
                    "explore" | "" => p.predict = false,
                    _ => return Err(format!("mode={v}: the modes are predict and explore")),
                },
                _ => return Err(format!("{k}: a link knows lesson=, scene=, frame= and mode=")),
            }
        }
        if p.lesson.is_some() && p.scene.is_some() {
            return Err("the link has both lesson= and scene=; it may carry one".into());
        }
        Ok(p)
    }
}

fn kb(n: usize) -> String {
    format!("{:.1} KB", n as f64 / 1024.0)
}

/// JSON without its spaces and line breaks (the keys in their order): what
/// a link carries. Text that is not JSON comes back as it was.
pub fn minify(json: &str) -> String {
    serde_json::from_str::<serde_json::Value>(json)
        .ok()
        .and_then(|v| serde_json::to_string(&v).ok())
        .unwrap_or_else(|| json.to_string())
}

/// A scene's JSON, without its spaces, deflated and in URL-safe base64
/// without padding. A scene over [`MAX_SHARED_SCENE`] so written is refused.
pub fn encode_scene(json: &str) -> Result<String, String> {
    let json = minify(json);
    if json.len() > MAX_SHARED_SCENE {
        return Err(format!(
            "this scene is {} of JSON; a link carries scenes up to {}. Save it and share the file instead.",
            kb(json.len()),
            kb(MAX_SHARED_SCENE)
        ));
    }
    let z = miniz_oxide::deflate::compress_to_vec(json.as_bytes(), 9);
    Ok(base64::engine::general_purpose::URL_SAFE_NO_PAD.encode(z))
}

/// The JSON of a link's scene. A link cut short, or changed on the way,
/// fails here with a message that says so.
pub fn decode_scene(text: &str) -> Result<String, String> {
    const CUT: &str = "the link's scene is damaged or cut short; copy the whole link again";
    let z = base64::engine::general_purpose::URL_SAFE_NO_PAD
        .decode(text.trim_end_matches('='))
        .map_err(|_| CUT.to_string())?;
    let bytes = miniz_oxide::inflate::decompress_to_vec_with_limit(&z, MAX_INFLATED).map_err(|e| {
        if matches!(e.status, miniz_oxide::inflate::TINFLStatus::HasMoreOutput) {
            format!("the link's scene inflates past {}; it is refused", kb(MAX_INFLATED))
        } else {
            CUT.to_string()
        }
    })?;
    String::from_utf8(bytes).map_err(|_| CUT.to_string())
}

/// Percent-escapes what a fragment's value must not hold.
fn escape(s: &str) -> String {
    let mut out = String::new();
    for b in s.bytes() {
        if b.is_ascii_alphanumeric() || b"-_.~".contains(&b) {
            out.push(b as char);
        } else {
            out.push_str(&format!("%{b:02X}"));
        }
    }
    out
}

fn unescape(s: &str) -> String {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        let hex = |c: u8| (c as char).to_digit(16);
        if b[i] == b'%' && i + 2 < b.len() {
            if let (Some(h), Some(l)) = (hex(b[i + 1]), hex(b[i + 2])) {
                out.push((h * 16 + l) as u8);
                i += 3;
                continue;
            }
        }
        out.push(b[i]);
        i += 1;
    }
    String::from_utf8_lossy(&out).into_owned()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_place_reads_back_as_written() {
        let p = Place {
            lesson: Some("quadtree-nearest".into()),
            scene: None,
            frame: Some(11),
            predict: true,
        };
        let f = p.fragment().unwrap();
        assert_eq!(f, "lesson=quadtree-nearest&frame=12&mode=predict");
        assert_eq!(Place::parse(&format!("#{f}")).unwrap(), p);
        assert_eq!(Place::parse("").unwrap(), Place::default());
    }

    #[test]
    fn bad_links_are_said_not_ignored() {
        for bad in ["frame=0", "frame=x", "mode=guess", "lessn=bsp", "lesson=a&scene=eJw"] {
            assert!(Place::parse(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn a_scene_survives_the_link_and_a_cut_link_is_refused() {
        let json = crate::lessons::builtin(crate::lessons::DEFAULT).unwrap();
        let enc = encode_scene(json).unwrap();
        assert!(enc.len() < json.len() * 3 / 4, "{} of {}", enc.len(), json.len());
        let back = decode_scene(&enc).unwrap();
        assert_eq!(back, minify(json));
        assert!(back.len() < json.len());
        let v = |t: &str| serde_json::from_str::<serde_json::Value>(t).unwrap();
        assert_eq!(v(&back), v(json));
        for cut in [enc.len() / 2, enc.len() - 3] {
            let e = decode_scene(&enc[..cut]).unwrap_err();
            assert!(e.contains("cut short"), "{e}");
        }
        assert!(encode_scene(&"x".repeat(MAX_SHARED_SCENE + 1)).is_err());
        // Spaces do not count against the limit.
        let spaced = format!("[{}1]", " ".repeat(MAX_SHARED_SCENE));
        assert_eq!(decode_scene(&encode_scene(&spaced).unwrap()).unwrap(), "[1]");
    }

    #[test]
    fn a_link_that_inflates_too_far_is_refused() {
        let z = miniz_oxide::deflate::compress_to_vec(&vec![b' '; MAX_INFLATED + 1], 9);
        let enc = base64::engine::general_purpose::URL_SAFE_NO_PAD.encode(z);
        assert!(decode_scene(&enc).unwrap_err().contains("inflates past"));
    }

    #[test]
    fn names_are_escaped() {
        let p = Place {
            lesson: Some("my lesson&more=1".into()),
            ..Default::default()
        };
        assert_eq!(Place::parse(&p.fragment().unwrap()).unwrap(), p);
    }
}
