//! Nothing named is dropped: every element of the scene that a frame's
//! caption names (a segment or a piece of one, a shape, a point) has its
//! label drawn in the scene panel, or is listed under the view as "not
//! labelled: …", never left out in silence; and a query's found points are
//! labelled where they are. Every frame of every shipped lesson, in both
//! presets, read from the SVG's text.

mod common;

use std::collections::BTreeSet;
use treestep::lesson::{self, Lesson};
use treestep::render::display::Rect;
use treestep::render::{svg, Frames, Preset, Style, ThemeName};
use treestep::run::{self, Outcome};

/// Every shipped lesson, and two of a lecturer's own, run.
fn shipped() -> Vec<(String, Lesson, Outcome, serde_json::Value)> {
    common::lessons_and_own()
        .into_iter()
        .map(|(name, json)| {
            let l = lesson::parse(&json, &name).unwrap();
            let o = run::run(&l);
            (name, l, o, serde_json::from_str(&json).unwrap())
        })
        .collect()
}

/// The names of a lesson's scene elements: its segments and the pieces the
/// trace cuts them into, its shapes, its points.
fn element_names(lesson: &serde_json::Value, o: &Outcome) -> BTreeSet<String> {
    let mut names = BTreeSet::new();
    for key in ["segments", "shapes", "points"] {
        for e in lesson[key].as_array().into_iter().flatten() {
            if let Some(n) = e["name"].as_str() {
                names.insert(n.to_string());
            }
        }
    }
    for k in 0..o.step_count() {
        let s = o.step_json(k).unwrap();
        if s["op"] == "cut" {
            for side in ["front", "back"] {
                names.insert(s[side].as_str().unwrap().to_string());
            }
        }
    }
    names
}

/// The words of a caption, as names are written: letters, digits and the
/// `+`, `-` and `#` that pieces and nodes carry.
fn words(caption: &str) -> BTreeSet<String> {
    caption
        .split(|c: char| !(c.is_alphanumeric() || c == '+' || c == '-' || c == '#'))
        .map(String::from)
        .filter(|w| !w.is_empty())
        .collect()
}

/// The texts an SVG frame draws inside `r`, as its invisible text layer
/// carries them.
fn texts_in(doc: &str, r: &Rect) -> Vec<String> {
    let xml = roxmltree::Document::parse(doc).unwrap();
    xml.descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter(|n| {
            let x: f32 = n.attribute("x").unwrap().parse().unwrap();
            let y: f32 = n.attribute("y").unwrap().parse().unwrap();
            x >= r.min.x - 1.0 && x <= r.max.x + 1.0 && y >= r.min.y - 1.0 && y <= r.max.y + 1.0
        })
        .map(|n| n.text().unwrap_or("").to_string())
        .collect()
}

/// Whether `name` is labelled among `texts`: a label of its own ("E", or
/// "E (3)" with its place in the order, "Crate t=3"), or listed under the
/// view as not labelled.
fn labelled(name: &str, texts: &[String]) -> bool {
    texts.iter().any(|t| {
        t == name
            || t.strip_prefix(name)
                .is_some_and(|r| r.starts_with(' ') || r.starts_with(':'))
            || t.strip_prefix("not labelled: ")
                .is_some_and(|l| l.split(", ").any(|n| n == name))
    })
}

/// A quadtree query's answer, worked out from the lesson alone: the points
/// inside its rectangle, or its query point's nearest.
fn answer(lesson: &serde_json::Value) -> Vec<String> {
    let xy = |v: &serde_json::Value| (v[0].as_f64().unwrap(), v[1].as_f64().unwrap());
    let points: Vec<(String, (f64, f64))> = lesson["points"]
        .as_array()
        .into_iter()
        .flatten()
        .map(|p| (p["name"].as_str().unwrap().to_string(), xy(&p["at"])))
        .collect();
    let q = &lesson["query"];
    if q["range"].is_object() {
        let (lo, hi) = (xy(&q["range"]["min"]), xy(&q["range"]["max"]));
        points
            .into_iter()
            .filter(|(_, (x, y))| *x >= lo.0 && *x <= hi.0 && *y >= lo.1 && *y <= hi.1)
            .map(|(n, _)| n)
            .collect()
    } else if q["nearest"].is_array() {
        let p = xy(&q["nearest"]);
        let d = |(x, y): (f64, f64)| (x - p.0).powi(2) + (y - p.1).powi(2);
        points
            .into_iter()
            .min_by(|a, b| d(a.1).total_cmp(&d(b.1)))
            .map(|(n, _)| vec![n])
            .unwrap_or_default()
    } else {
        Vec::new()
    }
}

/// A quadtree query ends with its answer labelled where it is: every point
/// found (or the nearest), worked out by brute force from the lesson.
#[test]
fn a_query_ends_with_its_answer_labelled() {
    let mut checked = 0;
    for (name, l, o, json) in shipped() {
        let found = answer(&json);
        if found.is_empty() {
            continue;
        }
        let mut f = Frames::new(&l, &o);
        f.seek(f.len() - 1);
        for preset in [Preset::Screen, Preset::Projector] {
            let st = Style {
                preset,
                ..Style::slide(1280, 720, ThemeName::Light)
            };
            let list = f.draw(&st);
            let texts = texts_in(&svg::render(&list), &list.scene_panel.unwrap());
            for n in &found {
                checked += 1;
                assert!(
                    labelled(n, &texts),
                    "{name} ({preset:?}): {n} is found and not labelled"
                );
            }
        }
    }
    assert!(checked >= 4, "{checked}");
}

#[test]
fn every_element_a_caption_names_is_labelled() {
    let mut failures = Vec::new();
    let mut checked = 0;
    for (name, l, o, json) in shipped() {
        let names = element_names(&json, &o);
        let mut f = Frames::new(&l, &o);
        for preset in [Preset::Screen, Preset::Projector] {
            let st = Style {
                preset,
                ..Style::slide(1280, 720, ThemeName::Light)
            };
            for i in 1..f.len() {
                f.seek(i);
                let caption = f.caption();
                let named: Vec<&String> = words(&caption).iter().filter_map(|w| names.get(w)).collect();
                if named.is_empty() {
                    continue;
                }
                let list = f.draw(&st);
                let panel = list.scene_panel.unwrap();
                let doc = svg::render(&list);
                let texts = texts_in(&doc, &panel);
                for n in named {
                    checked += 1;
                    // A segment cut in two is drawn as its pieces.
                    let pieces = names.contains(&format!("{n}+"))
                        && labelled(&format!("{n}+"), &texts)
                        && labelled(&format!("{n}-"), &texts);
                    if !labelled(n, &texts) && !pieces {
                        failures.push(format!(
                            "{name} frame {} ({preset:?}): {n} is named by {caption:?}",
                            i + 1
                        ));
                    }
                }
            }
        }
    }
    eprintln!("{checked} names checked");
    assert!(checked > 1000, "{checked}");
    assert!(
        failures.is_empty(),
        "{} of {checked} named elements unlabelled:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

/// A legend row is kept for every style a frame draws: the eye's strip
/// (its segments, the step's, the ticks where paint goes over paint) has
/// its legend on every BSP frame that draws it, in both presets.
#[test]
fn the_strip_keeps_its_legend_in_both_presets() {
    let rows: [&[&str]; 3] = [
        &["the segment a column shows", "a segment"],
        &["the step's segment", "the step's"],
        &[
            "painted over: more than once",
            "already covered: reached again",
            "painted over",
            "covered again",
        ],
    ];
    let mut strips = 0;
    for (name, l, o, _) in shipped().into_iter().filter(|(n, ..)| n.starts_with("bsp-")) {
        let mut f = Frames::new(&l, &o);
        for preset in [Preset::Screen, Preset::Projector] {
            let st = Style {
                preset,
                ..Style::slide(1280, 720, ThemeName::Light)
            };
            for i in (0..f.len()).step_by(3) {
                f.seek(i);
                let list = f.draw(&st);
                let texts: Vec<String> = list
                    .items
                    .iter()
                    .filter_map(|it| match it {
                        treestep::render::display::Item::Text(t) => Some(t.text.clone()),
                        _ => None,
                    })
                    .collect();
                if !texts
                    .iter()
                    .any(|t| t.starts_with("What the eye sees") || t == "The eye's screen")
                {
                    continue;
                }
                strips += 1;
                for row in rows {
                    assert!(
                        texts.iter().any(|t| row.contains(&t.as_str())),
                        "{name} frame {} ({preset:?}): no legend row {:?}",
                        i + 1,
                        row[0]
                    );
                }
            }
        }
    }
    assert!(strips > 100, "{strips}");
}
