//! The lessons shipped with treestep, embedded in the binary.

/// The lesson `treestep` opens when none is given: the slides' visibility
/// traversal, child one on the eye's side ("a forward-to-backward
/// traversal"). `bsp-painter` is its companion, back to front.
pub const DEFAULT: &str = "bsp-front-to-back";

/// Every shipped lesson: its name (the file stem in `lessons/`) and its JSON.
pub const BUILTIN: &[(&str, &str)] = &[
    ("bsp-front-to-back", include_str!("../lessons/bsp-front-to-back.json")),
    ("bsp-painter", include_str!("../lessons/bsp-painter.json")),
    ("bsp-construction", include_str!("../lessons/bsp-construction.json")),
    ("bsp-random", include_str!("../lessons/bsp-random.json")),
    ("bsp-least-splits", include_str!("../lessons/bsp-least-splits.json")),
    (
        "aabb-ray-tracer-loop",
        include_str!("../lessons/aabb-ray-tracer-loop.json"),
    ),
    (
        "aabb-bounding-circles",
        include_str!("../lessons/aabb-bounding-circles.json"),
    ),
    (
        "aabb-bounding-boxes",
        include_str!("../lessons/aabb-bounding-boxes.json"),
    ),
    ("aabb-tree-ray", include_str!("../lessons/aabb-tree-ray.json")),
    ("aabb-collide-pairs", include_str!("../lessons/aabb-collide-pairs.json")),
    ("aabb-camera", include_str!("../lessons/aabb-camera.json")),
    (
        "aabb-hierarchy-slop",
        include_str!("../lessons/aabb-hierarchy-slop.json"),
    ),
    ("aabb-median-split", include_str!("../lessons/aabb-median-split.json")),
    ("aabb-slab-test", include_str!("../lessons/aabb-slab-test.json")),
    (
        "aabb-build-quickselect",
        include_str!("../lessons/aabb-build-quickselect.json"),
    ),
    ("aabb-build-sort", include_str!("../lessons/aabb-build-sort.json")),
    ("quadtree-range", include_str!("../lessons/quadtree-range.json")),
    ("quadtree-nearest", include_str!("../lessons/quadtree-nearest.json")),
    ("quadtree-image", include_str!("../lessons/quadtree-image.json")),
    ("quadtree-scan", include_str!("../lessons/quadtree-scan.json")),
    ("grid-ray-walk", include_str!("../lessons/grid-ray-walk.json")),
    ("grid-objects", include_str!("../lessons/grid-objects.json")),
];

/// A shipped lesson's JSON by name.
pub fn builtin(name: &str) -> Option<&'static str> {
    BUILTIN.iter().find(|(n, _)| *n == name).map(|(_, j)| *j)
}

/// Where [`open`] takes `name` from: `builtin:NAME` for a shipped lesson,
/// or the path of a file.
pub fn source_of(name: &str) -> String {
    if builtin(name).is_some() && !std::path::Path::new(name).is_file() {
        format!("builtin:{name}")
    } else {
        name.to_string()
    }
}

/// The lesson in an autosave the sandbox set aside (`{"source", "lesson",
/// "frame"}`, the lesson as JSON text), so that `treestep --max-steps N
/// open autosave.json.over-budget-DATE` opens the scene it kept.
fn autosaved(path: &std::path::Path) -> Option<String> {
    #[derive(serde::Deserialize)]
    struct Saved {
        #[allow(dead_code)]
        source: String,
        lesson: String,
        #[allow(dead_code)]
        frame: usize,
    }
    // Only a regular file is read here: a FIFO or a device would block
    // (the loader refuses those with its own line).
    if !std::fs::metadata(path).is_ok_and(|m| m.is_file()) {
        return None;
    }
    let text = std::fs::read_to_string(path).ok()?;
    serde_json::from_str::<Saved>(&text).ok().map(|s| s.lesson)
}

/// Loads a lesson from a path, or a shipped lesson by name, and runs it. A
/// file of that name wins; a folder never does (an export folder is often
/// named like its lesson), so `grid-ray-walk/` beside you still leaves
/// `grid-ray-walk` the shipped lesson.
pub fn open(
    arg: Option<&str>,
    budget: crate::run::Budget,
) -> Result<(crate::lesson::Lesson, crate::run::Outcome), String> {
    let (l, outcome, notes) = open_run(arg, budget)?;
    notes?;
    Ok((l, outcome))
}

/// As [`open`], with a note whose step the run never takes said apart
/// (the third value) rather than refusing the lesson: its trace shows the
/// steps a note can name, which the lecturer needs to mend it.
pub fn open_run(
    arg: Option<&str>,
    budget: crate::run::Budget,
) -> Result<(crate::lesson::Lesson, crate::run::Outcome, Result<(), String>), String> {
    use std::path::Path;
    let name = arg.unwrap_or(DEFAULT);
    let file = source_of(name);
    let shipped = builtin(name).filter(|_| !Path::new(name).is_file());
    let l = match (shipped, autosaved(Path::new(name))) {
        (Some(json), _) => crate::lesson::parse(json, &file),
        (None, Some(json)) => crate::lesson::parse(&json, &file),
        (None, None) => crate::lesson::load(Path::new(name)),
    }
    .map_err(|e| e.to_string())?;
    let outcome = crate::run::try_run(&l, budget).map_err(|e| {
        // Refused by the budget: at the field's place in the file, as a
        // bad value would be.
        let text = shipped.map_or_else(|| std::fs::read_to_string(name).unwrap_or_default(), String::from);
        crate::lesson::LessonError {
            file: file.clone(),
            field: Some(e.field.to_string()),
            position: crate::lesson::find_key(&text, e.field),
            message: e.message,
        }
        .to_string()
    })?;
    let notes = crate::run::place_notes(&l, &outcome, &file)
        .map(|_| ())
        .map_err(|e| e.to_string());
    Ok((l, outcome, notes))
}
