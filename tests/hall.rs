//! The projector's frames, as a hall sees them: a scene that takes most of
//! the frame at one scale from the first frame to the last, a caption box
//! that never grows, and text that reads from the back row, at 16:9 and at
//! 4:3.

mod common;

use treestep::lesson::{self, Lesson};
use treestep::render::display::{DisplayList, Item, Rect};
use treestep::render::{hall, Frames, Preset, Style, ThemeName};
use treestep::run::{self, Outcome};

/// Every shipped lesson, and two of a lecturer's own, run.
fn shipped() -> Vec<(String, Lesson, Outcome)> {
    common::lessons_and_own()
        .into_iter()
        .map(|(name, json)| {
            let l = lesson::parse(&json, &name).unwrap();
            let o = run::run(&l);
            (name, l, o)
        })
        .collect()
}

fn projector(w: u32, h: u32) -> Style {
    Style {
        preset: Preset::Projector,
        ..Style::slide(w, h, ThemeName::Light)
    }
}

/// The sizes a hall's projector runs at.
const SIZES: [(u32, u32); 3] = [(1280, 720), (1024, 768), (1920, 1080)];

fn scene_panel(list: &DisplayList) -> Rect {
    list.scene_panel.expect("every frame has a scene panel")
}

/// The scene panel is at least 55% of the width and 65% of the height at
/// 16:9 (60% at 4:3); the view's scale and place are the same on every
/// frame of a lesson; every text is at least 24 px.
#[test]
fn the_scene_is_large_and_still_on_every_frame() {
    let mut failures = Vec::new();
    for (name, l, o) in shipped() {
        let mut f = Frames::new(&l, &o);
        for (w, h) in SIZES {
            // (Every frame at 1280×720; every fifth at the other sizes.)
            let step = if w == 1280 { 1 } else { 5 };
            let st = projector(w, h);
            let mut first = None;
            for i in (0..f.len()).step_by(step).chain([f.len() - 1]) {
                f.seek(i);
                let list = f.draw(&st);
                let what = format!("{name} frame {} at {w}x{h}", i + 1);
                let p = scene_panel(&list);
                let (wide, tall) = (p.width() / w as f32, p.height() / h as f32);
                let least_tall = if w * 9 == h * 16 { 0.65 } else { 0.60 };
                if wide < 0.55 {
                    failures.push(format!("{what}: the scene is {:.0}% of the width", wide * 100.0));
                }
                if tall < least_tall {
                    failures.push(format!("{what}: the scene is {:.0}% of the height", tall * 100.0));
                }
                let view = (p, list.scene);
                match &first {
                    None => first = Some(view),
                    Some(v) if v != &view => {
                        failures.push(format!("{what}: the view moved from {:?} to {:?}", v.1, view.1));
                        break;
                    }
                    Some(_) => {}
                }
                for it in &list.items {
                    if let Item::Text(t) = it {
                        if t.size < 24.0 {
                            failures.push(format!("{what}: {:?} at {} px", t.text, t.size));
                        }
                        if t.text.contains('…') && !t.text.starts_with("not labelled") {
                            failures.push(format!("{what}: {:?} is cut short", t.text));
                        }
                    }
                }
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{} failures:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

/// Every caption sits in its box: at most three lines, at 28 px or more,
/// and a caption too long for it is shown by its first whole sentences,
/// which say the same words as the full one (kept in `index.json`).
#[test]
fn captions_keep_to_their_box() {
    for (name, l, o) in shipped() {
        let mut f = Frames::new(&l, &o);
        for (w, h) in SIZES {
            let st = projector(w, h);
            for i in (0..f.len()).step_by(if w == 1280 { 1 } else { 7 }) {
                f.seek(i);
                let list = f.draw(&st);
                let full = f.caption();
                let lines: Vec<&treestep::render::display::Text> = list
                    .items
                    .iter()
                    .filter_map(|it| match it {
                        Item::Text(t) if (t.size - hall::CAPTION * scale(w, h)).abs() < 0.01 => Some(t),
                        _ => None,
                    })
                    .filter(|t| t.pos.y > scene_panel(&list).max.y)
                    .collect();
                let what = format!("{name} frame {} at {w}x{h}", i + 1);
                assert!(
                    (1..=hall::CAPTION_LINES).contains(&lines.len()),
                    "{what}: {} caption lines",
                    lines.len()
                );
                assert!(lines[0].size >= 28.0, "{what}: a caption at {} px", lines[0].size);
                let shown: Vec<&str> = lines.iter().map(|t| t.text.as_str()).collect();
                let shown = shown.join(" ");
                let words = |s: &str| s.split_whitespace().map(String::from).collect::<Vec<_>>();
                let (sw, fw) = (words(&shown), words(&full));
                let same = sw.iter().zip(&fw).take_while(|(a, b)| a == b).count();
                assert!(
                    same == sw.len() || (same + 1 == sw.len() && sw[same] == "…"),
                    "{what}: {shown:?} is not the start of {full:?}"
                );
            }
        }
    }
}

fn scale(w: u32, h: u32) -> f32 {
    Preset::Projector.scale(w, h).unwrap()
}

/// A query ends on its answer: the last frame shows the output (the painted
/// order, the points found, the closest hit), not the emptied stack.
#[test]
fn a_query_ends_on_its_answer() {
    for (name, l, o) in shipped() {
        let mut f = Frames::new(&l, &o);
        let (_, query) = f.phase_lengths();
        if query == 0 {
            continue;
        }
        f.seek(f.len() - 1);
        let list = f.draw(&projector(1280, 720));
        let texts: Vec<&str> = list
            .items
            .iter()
            .filter_map(|it| match it {
                Item::Text(t) => Some(t.text.as_str()),
                _ => None,
            })
            .collect();
        assert!(
            !texts.contains(&"(empty)"),
            "{name}: the last frame shows an empty stack"
        );
    }
}

/// The eye's strip says the same share painted over (or already covered)
/// on a screen and in a hall: its columns are rays from the eye, not the
/// pixels of one preset's strip.
#[test]
fn the_strip_tells_the_same_share_in_both_presets() {
    let share = |list: &DisplayList| -> Option<String> {
        list.items.iter().find_map(|it| match it {
            Item::Text(t)
                if (t.text.starts_with("painted over: ") || t.text.starts_with("already covered: "))
                    && t.text.ends_with('%') =>
            {
                Some(t.text.clone())
            }
            _ => None,
        })
    };
    let mut compared = 0;
    for (name, l, o) in shipped().into_iter().filter(|(n, ..)| n.starts_with("bsp-")) {
        let mut f = Frames::new(&l, &o);
        for i in 0..f.len() {
            f.seek(i);
            let screen = share(&f.draw(&Style::slide(1280, 720, ThemeName::Light)));
            let hall = share(&f.draw(&projector(1280, 720)));
            let small = share(&f.draw(&Style::slide(640, 360, ThemeName::Light)));
            assert_eq!(screen, hall, "{name} frame {}", i + 1);
            assert_eq!(screen, small, "{name} frame {}", i + 1);
            compared += screen.is_some() as usize;
        }
    }
    assert!(compared > 100, "{compared} frames compared");
}
