//! Reading a lesson: the JSON, each kind's fields, and the checks that need the whole lesson.

use super::*;
use crate::trace::TraceStep;
use serde::Deserialize;
use std::path::Path;

/// Reads and validates a lesson file.
pub fn load(path: &Path) -> Result<Lesson, LessonError> {
    let file = path.display().to_string();
    // A FIFO or a device would block the read, or never end.
    if let Ok(m) = std::fs::metadata(path) {
        if !m.is_file() {
            let what = if m.is_dir() { "a folder" } else { "not a regular file" };
            return Err(LessonError {
                file,
                field: None,
                position: None,
                message: format!("cannot read the lesson: it is {what}"),
            });
        }
    }
    let bytes = std::fs::read(path).map_err(|e| LessonError {
        file: file.clone(),
        field: None,
        position: None,
        message: format!("cannot read the lesson: {e}"),
    })?;
    parse_bytes(bytes, &file)
}

/// Validates a lesson file's bytes (a file the browser read, say); `file`
/// names it in errors.
pub fn parse_bytes(bytes: Vec<u8>, file: &str) -> Result<Lesson, LessonError> {
    let file = file.to_string();
    let text = String::from_utf8(bytes).map_err(|e| {
        let good = &e.as_bytes()[..e.utf8_error().valid_up_to()];
        let line = good.iter().filter(|&&b| b == b'\n').count() + 1;
        let last = good.iter().rposition(|&b| b == b'\n').map_or(0, |n| n + 1);
        let column = String::from_utf8_lossy(&good[last..]).chars().count() + 1;
        LessonError {
            file: file.clone(),
            field: None,
            position: Some((line, column)),
            message: "this is not UTF-8 text (save the lesson as UTF-8)".into(),
        }
    })?;
    parse(&text, &file)
}

/// The lesson as JSON, as a lesson file has it.
pub fn to_json(l: &Lesson) -> String {
    serde_json::to_string_pretty(l).expect("a lesson serializes") + "\n"
}

/// Validates lesson text; `file` names it in errors.
pub fn parse(text: &str, file: &str) -> Result<Lesson, LessonError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let whole = |message: &str| LessonError {
        file: file.to_string(),
        field: None,
        position: None,
        message: message.to_string(),
    };
    if text.trim().is_empty() {
        return Err(whole(
            "the file is empty; a lesson is a JSON object such as {\"title\": ..., \"kind\": \"bsp\", ...}",
        ));
    }
    let value = read::<serde_json::Value>(text, file)?;
    if !value.is_object() {
        return Err(LessonError {
            position: Some((1, 1)),
            ..whole("a lesson is a JSON object such as {\"title\": ..., \"kind\": \"bsp\", ...}")
        });
    }
    #[derive(Deserialize)]
    #[serde(rename = "lesson")]
    struct Probe {
        kind: Kind,
    }
    #[derive(Deserialize)]
    #[serde(rename_all = "snake_case")]
    enum Kind {
        Bsp,
        Aabb,
        Quadtree,
        Grid,
    }
    let kind = read::<Probe>(text, file)?.kind;
    let at = |field: &str, message: String| LessonError {
        file: file.to_string(),
        field: Some(field.to_string()),
        position: find_key(text, field),
        message,
    };
    let (title, intro, scene) = match kind {
        Kind::Bsp => {
            let (t, i, sc) = read::<BspLesson>(text, file)?.split();
            (t, i, Scene::Bsp(sc))
        }
        Kind::Aabb => {
            let l: AabbLesson = read(text, file)?;
            let tree = match (l.shapes, l.root, l.build) {
                (Some(shapes), None, build) => Tree::Shapes {
                    shapes,
                    build: build.unwrap_or_default(),
                },
                (None, Some(root), None) => Tree::Hierarchy(root),
                (None, Some(_), Some(_)) => {
                    return Err(at(
                        "build",
                        "`build` applies only to `shapes`; a given `root` is used as it is".into(),
                    ))
                }
                (Some(_), Some(_), _) => {
                    return Err(at(
                        "root",
                        "give either `shapes` (built automatically) or `root` (a hierarchy), not both".into(),
                    ))
                }
                (None, None, _) => {
                    return Err(LessonError {
                        file: file.to_string(),
                        field: Some("shapes".into()),
                        position: end_of(text),
                        message: "an aabb lesson needs `shapes` (built automatically) or `root` (a hierarchy)".into(),
                    })
                }
            };
            let query = match (l.ray, l.collide, l.camera) {
                (Some(r), None, None) => AabbQuery::Ray(r),
                (None, Some(c), None) => AabbQuery::Collide(c),
                (None, None, Some(c)) => AabbQuery::Camera(c),
                (ray, collide, _) if ray.is_some() || collide.is_some() => {
                    let key = if ray.is_some() && collide.is_some() {
                        "collide"
                    } else {
                        "camera"
                    };
                    return Err(at(
                        key,
                        "give one of a `ray` (its closest hit), `collide` (which shapes collide) or a `camera` (a ray per pixel), not more".into(),
                    ));
                }
                _ => {
                    return Err(LessonError {
                        file: file.to_string(),
                        field: Some("ray".into()),
                        position: end_of(text),
                        message: "an aabb lesson needs a `ray` (or `\"collide\": \"pairs\"`, or a `camera`)".into(),
                    })
                }
            };
            if let AabbQuery::Collide(_) = query {
                for (key, given) in [
                    ("search", l.search != Search::Tree),
                    ("cull", l.cull != crate::aabb::Cull::default()),
                    ("slabs", l.slabs),
                    ("bound", l.bound != crate::aabb::Bound::None),
                ] {
                    if given {
                        return Err(at(
                            key,
                            format!("`{key}` is a ray's: `collide` descends the tree against itself"),
                        ));
                    }
                }
            }
            if let (AabbQuery::Camera(_), true) = (&query, l.slabs) {
                return Err(at(
                    "slabs",
                    "`slabs` draws one ray's box tests; a camera casts a ray per pixel".into(),
                ));
            }
            if l.bound != crate::aabb::Bound::None && l.search != Search::BruteForce {
                return Err(at(
                    "bound",
                    "`bound` is the ray tracer loop's: it needs \"search\": \"brute_force\" (a tree's boxes are its bounds)".into(),
                ));
            }
            let scene = AabbScene {
                tree,
                query,
                boxes: l.boxes,
                search: l.search,
                cull: l.cull,
                slabs: l.slabs,
                bound: l.bound,
            };
            (l.title, l.intro, Scene::Aabb(scene))
        }
        Kind::Quadtree => {
            let l: QuadtreeLesson = read(text, file)?;
            let scene = if let Some(image) = l.image {
                for (key, given) in [
                    ("bounds", l.bounds.is_some()),
                    ("capacity", l.capacity.is_some()),
                    ("max_depth", l.max_depth.is_some()),
                    ("points", l.points.is_some()),
                    ("query", l.query.is_some()),
                    ("queue", l.queue.is_some()),
                ] {
                    if given {
                        return Err(at(
                            key,
                            format!("an image lesson takes no `{key}`: the image is the whole scene"),
                        ));
                    }
                }
                QuadtreeScene::Image(image)
            } else {
                let need = |key: &str| LessonError {
                    file: file.to_string(),
                    field: Some(key.to_string()),
                    position: end_of(text),
                    message: format!("missing field `{key}` (or give an `image` instead)"),
                };
                let capacity = l.capacity.unwrap_or(1);
                let Some(capacity) = u32::try_from(capacity).ok().filter(|c| (1..=1_000_000).contains(c)) else {
                    return Err(at(
                        "capacity",
                        format!("capacity {capacity} is out of range (1 to 1000000)"),
                    ));
                };
                let max_depth = l.max_depth.unwrap_or(DEFAULT_MAX_DEPTH as u64);
                let Some(max_depth) = u8::try_from(max_depth).ok().filter(|&d| d <= MAX_QUADTREE_DEPTH) else {
                    return Err(at(
                        "max_depth",
                        format!("max_depth {max_depth} is out of range (0 to {MAX_QUADTREE_DEPTH})"),
                    ));
                };
                QuadtreeScene::Points(PointScene {
                    bounds: l.bounds.ok_or_else(|| need("bounds"))?,
                    capacity,
                    max_depth,
                    points: l.points.ok_or_else(|| need("points"))?,
                    query: l.query.ok_or_else(|| need("query"))?,
                    queue: l.queue.unwrap_or_default(),
                })
            };
            (l.title, l.intro, Scene::Quadtree(scene))
        }
        Kind::Grid => {
            let l: GridLesson = read(text, file)?;
            let scene = GridScene {
                bounds: l.bounds,
                cells: l.cells,
                ray: l.ray,
                shapes: l.shapes,
            };
            (l.title, l.intro, Scene::Grid(scene))
        }
    };
    // The steps that get a frame: each an op of this kind's steps.
    #[derive(Deserialize)]
    struct ShowProbe {
        #[serde(default)]
        show_steps: Vec<String>,
    }
    let show_steps = read::<ShowProbe>(text, file)?.show_steps;
    let ops: &[&str] = match &scene {
        Scene::Bsp(_) => crate::bsp::BspStep::OPS,
        Scene::Aabb(_) => crate::aabb::AabbStep::OPS,
        Scene::Quadtree(QuadtreeScene::Points(_)) => crate::quadtree::QuadStep::OPS,
        Scene::Quadtree(QuadtreeScene::Image(_)) => crate::quadtree::RegionStep::OPS,
        Scene::Grid(_) => crate::grid::GridStep::OPS,
    };
    if let Some(bad) = show_steps.iter().find(|s| !ops.contains(&s.as_str())) {
        return Err(at(
            "show_steps",
            format!(
                "`{}` is not a step of this lesson's kind; its steps are {}",
                super::error::tidy(bad),
                ops.join(", ")
            ),
        ));
    }
    if show_steps.is_empty() && value.get("show_steps").is_some() {
        return Err(at(
            "show_steps",
            "`show_steps` names no step; give ops such as [\"split\", \"leaf\"], or leave it out for every step".into(),
        ));
    }
    let notes = read::<notes::NotesProbe>(text, file)?.notes;
    let places = notes::positions(text, notes.len());
    let lesson = Lesson {
        title: title.0,
        intro,
        scene,
        notes: notes.into_iter().zip(places).map(|(n, p)| n.note(p)).collect(),
        show_steps,
    };
    // After the typed read, which explains a wrong type better: an array
    // left now is one that serde took for a struct.
    if let Some(field) = array_for_object(&value, "") {
        let key = field.rsplit(['.', '[']).find(|k| !k.ends_with(']')).unwrap_or("");
        return Err(LessonError {
            file: file.to_string(),
            position: find_key(text, key),
            message: "this is an array, where the lesson format has an object with named fields; write each field by its name".into(),
            field: Some(field),
        });
    }
    check(&lesson, text, file)?;
    Ok(lesson)
}

/// The first place where an array stands for an object. serde reads a
/// struct from an array of its fields in order, so `"splitter": ["first",
/// 0]` would load; the lesson format has no such form. Its arrays are
/// points and sizes (numbers), lists (objects), a polygon (points), an
/// image and `show_steps` (strings); any other array is a struct written as
/// one.
fn array_for_object(v: &serde_json::Value, path: &str) -> Option<String> {
    use serde_json::Value;
    let key = path.rsplit('.').next().unwrap_or(path);
    match v {
        Value::Object(m) => m.iter().find_map(|(k, x)| {
            let sub = if path.is_empty() {
                k.clone()
            } else {
                format!("{path}.{k}")
            };
            array_for_object(x, &sub)
        }),
        Value::Array(a) => {
            let all = |f: fn(&Value) -> bool| a.iter().all(f);
            let fine = all(Value::is_number)
                || all(Value::is_object)
                || ((key == "image" || key == "show_steps") && all(Value::is_string))
                || (key == "polygon" && all(|p| p.as_array().is_some_and(|p| p.iter().all(Value::is_number))));
            if !fine {
                return Some(path.to_string());
            }
            a.iter()
                .enumerate()
                .find_map(|(i, x)| array_for_object(x, &format!("{path}[{i}]")))
        }
        _ => None,
    }
}

pub(super) fn read<T: for<'de> Deserialize<'de>>(text: &str, file: &str) -> Result<T, LessonError> {
    let mut de = serde_json::Deserializer::from_str(text);
    let value = serde_path_to_error::deserialize(&mut de).map_err(|e| {
        let path = e.path().to_string();
        let mut err = json_error(file, (path != ".").then(|| path.clone()), e.into_inner());
        if let Some(word) = err.position.and_then(|p| not_a_number(text, p)) {
            err.message = format!("{word} is not a number in JSON; write a finite number");
            return err;
        }
        // An enum field given a number, a list or an object: serde says
        // only "expected value"; the names it takes are asked of serde by
        // reading the lesson again with a name no field takes put there.
        let names = (err.message == "expected value")
            .then(|| err.position.and_then(|p| enum_names::<T>(text, p, &path)))
            .flatten();
        let (names, value) = match names {
            Some((n, v, at)) => {
                err.position = Some(at);
                (Some(n), Some(v))
            }
            None => (None, None),
        };
        err.message = super::explain::explain(err.field.as_deref(), &err.message, names.as_deref(), value.as_deref());
        err
    })?;
    de.end().map_err(|e| json_error(file, None, e))?;
    Ok(value)
}

/// The names the enum field at `path` takes, the JSON text found there
/// (cut short) and where it starts, for a value serde stopped in at
/// `(line, column)`.
fn enum_names<T: for<'de> Deserialize<'de>>(
    text: &str,
    (line, column): (usize, usize),
    path: &str,
) -> Option<(Vec<String>, String, (usize, usize))> {
    let line_start = if line == 1 {
        0
    } else {
        text.match_indices('\n').nth(line - 2)?.0 + 1
    };
    let from = line_start + column.checked_sub(1)?;
    let rest = text.get(from..)?;
    let mut start = from + (rest.len() - rest.trim_start().len());
    // Inside an empty object or list, serde stops at its end.
    if text[start..].starts_with(['}', ']']) {
        let before = text[..start].trim_end();
        if before.ends_with(['{', '[']) {
            start = before.len() - 1;
        }
    }
    let rest = &text[start..];
    let mut values = serde_json::Deserializer::from_str(rest).into_iter::<serde::de::IgnoredAny>();
    values.next()?.ok()?;
    let len = values.byte_offset();
    let probe = format!("{}\"\\u0001\"{}", &text[..start], &text[start + len..]);
    let mut de = serde_json::Deserializer::from_str(&probe);
    let e = serde_path_to_error::deserialize::<_, T>(&mut de).err()?;
    if e.path().to_string() != path {
        return None;
    }
    let message = e.into_inner().to_string();
    let (_, expected) = message.split_once("unknown variant `\u{1}`, expected ")?;
    let expected = expected.rsplit_once(" at line ").map_or(expected, |(m, _)| m);
    let names = super::explain::quoted_names(expected)?;
    let raw = &rest[..len];
    let found = match serde_json::from_str::<serde_json::Value>(raw) {
        Ok(v) if raw.len() <= 4096 => v.to_string(),
        _ => raw.split_whitespace().collect::<Vec<_>>().join(" "),
    };
    let found = if found.chars().count() > 40 {
        found.chars().take(39).collect::<String>() + "…"
    } else {
        found
    };
    let line = text[..start].matches('\n').count() + 1;
    let column = start - text[..start].rfind('\n').map_or(0, |n| n + 1) + 1;
    Some((names, found, (line, column)))
}

/// A NaN or infinity just before `(line, column)`, where serde stops at it.
fn not_a_number(text: &str, (line, column): (usize, usize)) -> Option<&'static str> {
    let l = text.lines().nth(line.checked_sub(1)?)?;
    let near: String = l.chars().skip(column.saturating_sub(4)).take(12).collect();
    ["NaN", "nan", "Infinity", "infinity", "inf"]
        .into_iter()
        .find(|w| near.contains(w))
}

pub(super) fn json_error(file: &str, field: Option<String>, e: serde_json::Error) -> LessonError {
    let text = e.to_string();
    let message = match text.rfind(" at line ") {
        Some(i) if e.line() > 0 => text[..i].to_string(),
        _ => text,
    };
    LessonError {
        file: file.to_string(),
        field,
        position: (e.line() > 0).then(|| (e.line(), e.column())),
        message,
    }
}

/// The line:column of the lesson's closing brace, where serde too reports a
/// missing field.
fn end_of(text: &str) -> Option<(usize, usize)> {
    let at = text.rfind('}')?;
    let line = text[..at].matches('\n').count() + 1;
    let col = text[..at].rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    Some((line, col))
}

/// The line:column of the first `"key":` in the text, for errors found after
/// reading.
pub fn find_key(text: &str, key: &str) -> Option<(usize, usize)> {
    let needle = format!("\"{key}\"");
    let mut from = 0;
    while let Some(i) = text[from..].find(&needle) {
        let at = from + i;
        let rest = text[at + needle.len()..].trim_start();
        if rest.starts_with(':') {
            let line = text[..at].matches('\n').count() + 1;
            let col = at - text[..at].rfind('\n').map_or(0, |n| n + 1) + 1;
            return Some((line, col));
        }
        from = at + needle.len();
    }
    None
}

/// Checks that need the whole lesson.
pub(super) fn check(lesson: &Lesson, text: &str, file: &str) -> Result<(), LessonError> {
    let err = |field: &str, key: &str, message: String| LessonError {
        file: file.to_string(),
        field: Some(field.to_string()),
        position: find_key(text, key),
        message,
    };
    match &lesson.scene {
        Scene::Aabb(a) => {
            if let Tree::Hierarchy(root) = &a.tree {
                let mut seen = std::collections::HashMap::new();
                // (node, its path, the largest and the smallest scale above it)
                let mut stack = vec![(root, "root".to_string(), 1.0f64, 1.0f64)];
                while let Some((n, path, big, small)) = stack.pop() {
                    let s = n.transform.scale.0.abs();
                    let (big, small) = (big * s.max_element(), small * s.min_element());
                    if big > MAX_PATH_SCALE || small < 1.0 / MAX_PATH_SCALE {
                        return Err(LessonError {
                            file: file.to_string(),
                            field: Some(format!("{path}.transform.scale")),
                            position: find_value(text, "name", &n.name.0).or_else(|| find_key(text, "root")),
                            message: format!(
                                "the scales from the root down to \"{}\" multiply to {:.1e}, beyond {MAX_PATH_SCALE:e} (or its inverse): world coordinates would not stay finite",
                                n.name.0,
                                if big > MAX_PATH_SCALE { big } else { small }
                            ),
                        });
                    }
                    if let Some(first) = seen.insert(n.name.0.clone(), path.clone()) {
                        return Err(err(
                            &format!("{path}.name"),
                            "root",
                            format!("duplicate name \"{}\" (also at {first})", n.name.0),
                        ));
                    }
                    if let NodeBody::Children(kids) = &n.body {
                        for (i, k) in kids.iter().enumerate().rev() {
                            stack.push((k, format!("{path}.children[{i}]"), big, small));
                        }
                    }
                }
            }
        }
        Scene::Grid(g) => {
            // The grid holds what lies in its bounds: an object partly
            // outside could be hit where no cell lists it.
            for (i, poly) in g.world_polygons().iter().enumerate() {
                if !poly.iter().all(|&p| g.bounds.0.contains(p)) {
                    let name = g.shapes.as_ref().map_or("", |s| s.0[i].name.0.as_str());
                    return Err(LessonError {
                        file: file.to_string(),
                        field: Some(format!("shapes[{i}]")),
                        position: find_value(text, "name", name).or_else(|| find_key(text, "shapes")),
                        message: format!("shape \"{name}\" reaches outside the grid's bounds: a grid holds only what lies inside them"),
                    });
                }
            }
        }
        Scene::Quadtree(QuadtreeScene::Points(p)) => {
            for (i, pt) in p.points.0.iter().enumerate() {
                if !p.bounds.0.contains(pt.at.0) {
                    return Err(err(
                        &format!("points[{i}].at"),
                        "points",
                        format!("point \"{}\" lies outside the bounds", pt.name.0),
                    ));
                }
            }
        }
        Scene::Bsp(b) => {
            if let Some((i, message)) = cut_name_clash(b) {
                let name = &b.segments.0[i].name.0;
                return Err(LessonError {
                    file: file.to_string(),
                    field: Some(format!("segments[{i}].name")),
                    position: find_value(text, "name", name).or_else(|| find_key(text, "segments")),
                    message,
                });
            }
        }
        _ => {}
    }
    Ok(())
}

/// Where `"key": "value"` is in the text, if it is there.
fn find_value(text: &str, key: &str, value: &str) -> Option<(usize, usize)> {
    let needle = format!("\"{key}\"");
    let want = serde_json::to_string(value).ok()?;
    let mut from = 0;
    while let Some(i) = text[from..].find(&needle) {
        let at = from + i;
        let rest = text[at + needle.len()..].trim_start();
        if let Some(v) = rest.strip_prefix(':') {
            if v.trim_start().starts_with(&want) {
                let line = text[..at].matches('\n').count() + 1;
                let col = at - text[..at].rfind('\n').map_or(0, |n| n + 1) + 1;
                return Some((line, col));
            }
        }
        from = at + needle.len();
    }
    None
}

/// A segment whose name a cut would give to a piece of another segment
/// (cutting `A` makes `A+` and `A-`): its index, and what to tell the
/// author. Only a lesson that has such a pair of names is built to see
/// whether the cut happens.
pub fn cut_name_clash(b: &BspScene) -> Option<(usize, String)> {
    use std::collections::HashMap;
    let index: HashMap<&str, usize> = b
        .segments
        .0
        .iter()
        .enumerate()
        .map(|(i, s)| (s.name.0.as_str(), i))
        .collect();
    let maybe = b.segments.0.iter().any(|s| {
        let base = s.name.0.trim_end_matches(['+', '-']);
        base.len() < s.name.0.len() && index.contains_key(base)
    });
    if !maybe {
        return None;
    }
    let segs = b
        .segments
        .0
        .iter()
        .map(|s| (s.name.0.clone(), crate::geom::Segment::new(s.a.0, s.b.0)));
    let tree = crate::bsp::BspTree::build(segs, b.splitter.rule());
    tree.frags.iter().filter(|f| f.parent.is_some()).find_map(|f| {
        index.get(f.name.as_str()).map(|&i| {
            (
                i,
                format!(
                    "cutting a segment makes a piece named \"{}\", which is already the name of a segment; rename it",
                    f.name
                ),
            )
        })
    })
}
