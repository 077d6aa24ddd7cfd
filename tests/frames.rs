//! Frames: golden PNGs, SVG that parses, labels that never overlap, glyphs
//! that exist, and the eye's screen strip against ray casting.

mod common;

use proptest::prelude::*;
use std::path::PathBuf;
use treestep::bsp::{BspTree, Order, SplitRule};
use treestep::geom::{DVec2, Ray, Segment};
use treestep::lesson::{self, Lesson};
use treestep::render::display::{DisplayList, Item};
use treestep::render::{
    skia, strip_angles, strip_columns, strip_owners, svg, text, Frames, Panels, Preset, Strip, Style, ThemeName,
};
use treestep::run::{self, Outcome};

fn shipped() -> Vec<(String, Lesson, Outcome)> {
    treestep::lessons::BUILTIN
        .iter()
        .map(|(name, json)| {
            let l = lesson::parse(json, name).unwrap();
            let o = run::run(&l);
            (name.to_string(), l, o)
        })
        .collect()
}

fn style(w: u32, h: u32, theme: ThemeName) -> Style {
    Style {
        width: w,
        height: h,
        theme: theme.theme(),
        hot: None,
        pin: None,
        split: Default::default(),
        min_scale: 0.0,
        preset: Default::default(),
        panels: None,
        notes: false,
    }
}

/// Every pair of texts is apart, and every text is inside the frame.
fn check_texts(list: &DisplayList, what: &str) {
    let boxes: Vec<(treestep::render::display::Rect, &str)> = list
        .items
        .iter()
        .filter_map(|it| match it {
            Item::Text(t) => Some((text::text_box(t), t.text.as_str())),
            _ => None,
        })
        .collect();
    let frame = treestep::render::display::Rect::new(0.0, 0.0, list.width as f32, list.height as f32);
    for (i, (a, s)) in boxes.iter().enumerate() {
        assert!(
            frame.encloses(&a.inset(0.5)),
            "{what}: text {s:?} leaves the frame at {a:?}"
        );
        for (b, t) in &boxes[i + 1..] {
            // Half a pixel of tolerance for boxes that only touch.
            assert!(
                !a.inset(0.5).overlaps(&b.inset(0.5)),
                "{what}: {s:?} at {a:?} overlaps {t:?} at {b:?}"
            );
        }
    }
}

/// The smallest text of a frame.
/// The texts of a frame, in the order drawn.
fn texts_of(list: &DisplayList) -> Vec<&str> {
    list.items
        .iter()
        .filter_map(|it| match it {
            Item::Text(t) => Some(t.text.as_str()),
            _ => None,
        })
        .collect()
}

fn smallest_text(list: &DisplayList) -> f32 {
    list.items
        .iter()
        .filter_map(|it| match it {
            Item::Text(t) => Some(t.size),
            _ => None,
        })
        .fold(f32::MAX, f32::min)
}

/// No two texts overlap, at the slides' size and at the smallest the app's
/// canvas lays out (a small window, its text kept at 11 px); and no text is
/// smaller than the layout's `SMALLEST_TEXT`.
#[test]
fn no_label_overlaps_in_any_frame_of_any_lesson() {
    use treestep::render::layout::{Layout, MIN_LOGICAL, SMALLEST_TEXT};
    let k = treestep::app::CANVAS_MIN_SCALE;
    let small = Layout::canvas_size(1, 1, k);
    assert_eq!(
        small,
        ((MIN_LOGICAL.0 * k).ceil() as u32, (MIN_LOGICAL.1 * k).ceil() as u32)
    );
    for (name, l, o) in shipped() {
        let mut f = Frames::new(&l, &o);
        for i in 0..f.len() {
            f.seek(i);
            let list = f.draw(&style(1280, 720, ThemeName::Light));
            check_texts(&list, &format!("{name} frame {}", i + 1));
            assert!(smallest_text(&list) >= SMALLEST_TEXT, "{name} frame {}", i + 1);
            let mut st = style(small.0, small.1, ThemeName::Light);
            st.min_scale = k;
            let small_list = f.draw(&st);
            // The pseudo-code is never cut short, at either size.
            for l in [&list, &small_list] {
                for it in &l.items {
                    if let Item::Text(t) = it {
                        let mono = t.font == treestep::render::display::Font::Mono;
                        assert!(
                            !(mono && t.text.ends_with('…')),
                            "{name} frame {}: {:?} cut",
                            i + 1,
                            t.text
                        );
                    }
                }
            }
            let list = small_list;
            check_texts(&list, &format!("{name} frame {} at {small:?}", i + 1));
            assert!(
                smallest_text(&list) >= treestep::app::MIN_CANVAS_TEXT - 1e-3,
                "{name} frame {} at {small:?}: {} px",
                i + 1,
                smallest_text(&list)
            );
        }
    }
}

/// No text of any frame of any shipped lesson is cut short with "…", in
/// either preset, and no two texts of a projector frame overlap. (The SVG
/// check from outside is in `projector_frames_read_from_the_back_of_a_hall`.)
#[test]
fn nothing_is_truncated_in_either_preset() {
    for (name, l, o) in shipped() {
        let mut f = Frames::new(&l, &o);
        for i in 0..f.len() {
            f.seek(i);
            for (preset, list) in [
                ("screen", f.draw(&style(1280, 720, ThemeName::Light))),
                ("projector", f.draw(&projector())),
            ] {
                for it in &list.items {
                    if let Item::Text(t) = it {
                        assert!(!t.text.contains('…'), "{name} frame {} ({preset}): {:?}", i + 1, t.text);
                    }
                }
                if preset == "projector" {
                    check_texts(&list, &format!("{name} frame {} (projector)", i + 1));
                }
            }
        }
    }
}

/// Every caption, label, panel title and line of pseudo-code of every frame
/// of every shipped lesson: a character the font lacks is drawn as a box.
#[test]
fn every_character_drawn_has_a_glyph() {
    for (name, l, o) in shipped() {
        let mut f = Frames::new(&l, &o);
        for i in 0..f.len() {
            f.seek(i);
            for it in &f.draw(&style(1280, 720, ThemeName::Light)).items {
                if let Item::Text(t) = it {
                    for ch in t.text.chars() {
                        assert!(
                            text::has_glyph(t.font, ch),
                            "{name} frame {}: no glyph for {ch:?} in {:?}",
                            i + 1,
                            t.text
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn frames_do_not_depend_on_the_path_taken_to_them() {
    // Seeking backwards, forwards and jumping give the same picture. `a`
    // passes the end of the build before it goes to the end of the query;
    // `b` jumps straight to each frame, which in a query that does not read
    // the build's state leaves the build unreplayed.
    for (_, l, o) in shipped() {
        let st = style(640, 360, ThemeName::Light);
        let mut a = Frames::new(&l, &o);
        let mut b = Frames::new(&l, &o);
        let n = a.len();
        a.seek(a.phase_lengths().0);
        a.seek(n - 1);
        for i in (0..n).rev().step_by(7) {
            a.seek(i);
            b.seek(0);
            b.seek(i);
            assert_eq!(a.draw(&st), b.draw(&st));
            assert_eq!(a.caption(), b.caption());
        }
    }
}

fn golden_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/golden")
}

const PRINT_GOLDENS: [&str; 5] = [
    "bsp-painter",
    "aabb-hierarchy-slop",
    "quadtree-nearest",
    "quadtree-image",
    "grid-ray-walk",
];

/// Golden PNGs, compared exactly. `TREESTEP_UPDATE_GOLDEN=1` rewrites them;
/// on a mismatch the actual image and a diff are written beside the golden.
#[test]
fn golden_frames() {
    let update = std::env::var_os("TREESTEP_UPDATE_GOLDEN").is_some();
    let mut failures = Vec::new();
    for (name, l, o) in shipped() {
        let mut f = Frames::new(&l, &o);
        let n = f.len();
        let mut picks = vec![
            (n / 2, ThemeName::Light, Preset::Screen),
            (n - 1, ThemeName::Dark, Preset::Screen),
        ];
        // One lesson per structure also in the print theme (greys, line
        // styles and markers only), and for the projector.
        if PRINT_GOLDENS.contains(&name.as_str()) {
            picks.push((n / 4, ThemeName::Print, Preset::Screen));
            picks.push((n / 2, ThemeName::Light, Preset::Projector));
        }
        for (i, theme, preset) in picks {
            f.seek(i);
            let st = Style {
                preset,
                ..style(480, 270, theme)
            };
            let pm = skia::render(&f.draw(&st));
            let png = skia::encode_png_with(&pm, png::Compression::High);
            let tag = match preset {
                Preset::Screen => String::new(),
                p => format!("-{}", p.name()),
            };
            let file = golden_dir().join(format!("{name}-{:04}-{}{tag}.png", i + 1, theme.name()));
            if update {
                std::fs::write(&file, &png).unwrap();
                continue;
            }
            let Ok(want) = std::fs::read(&file) else {
                failures.push(format!(
                    "{}: missing (run with TREESTEP_UPDATE_GOLDEN=1)",
                    file.display()
                ));
                continue;
            };
            // Compared pixel for pixel, so that a new PNG encoder cannot fail it.
            let (w, h, a) = skia::decode_png(&png).unwrap();
            let (wb, hb, b) = skia::decode_png(&want).unwrap_or((0, 0, Vec::new()));
            if (w, h, &a) != (wb, hb, &b) {
                let actual = file.with_extension("actual.png");
                std::fs::write(&actual, &png).unwrap();
                let diff = diff_image(w, h, &a, &b);
                std::fs::write(file.with_extension("diff.png"), diff).unwrap();
                failures.push(format!("{}: differs; see {}", file.display(), actual.display()));
            }
        }
    }
    assert!(failures.is_empty(), "golden frames:\n{}", failures.join("\n"));
}

/// Differing pixels in red over a faded copy of the actual image.
fn diff_image(w: u32, h: u32, a: &[u8], b: &[u8]) -> Vec<u8> {
    let mut pm = tiny_skia::Pixmap::new(w, h).unwrap();
    for (k, px) in pm.data_mut().chunks_exact_mut(4).enumerate() {
        let (pa, pb) = (&a[3 * k..3 * k + 3], b.get(3 * k..3 * k + 3).unwrap_or(&[0, 0, 0]));
        let v = if pa == pb {
            let g = 200 + (pa.iter().map(|&c| c as u32).sum::<u32>() / 3 / 5) as u8;
            [g, g, g, 255]
        } else {
            [255, 0, 0, 255]
        };
        px.copy_from_slice(&v);
    }
    skia::encode_png(&pm)
}

#[test]
fn svg_frames_parse_and_keep_their_text() {
    for (name, l, o) in shipped() {
        let mut f = Frames::new(&l, &o);
        for i in [0, f.len() / 2, f.len() - 1] {
            f.seek(i);
            let list = f.draw(&style(1280, 720, ThemeName::Print));
            let doc_text = svg::render(&list);
            let doc = roxmltree::Document::parse(&doc_text).unwrap_or_else(|e| panic!("{name}: {e}"));
            let root = doc.root_element();
            assert_eq!(root.tag_name().name(), "svg");
            assert_eq!(root.attribute("width"), Some("1280"));
            let texts: Vec<String> = root
                .descendants()
                .filter(|n| n.has_tag_name("text"))
                .map(|n| n.text().unwrap_or("").to_string())
                .collect();
            let want: Vec<String> = texts_of(&list).into_iter().map(String::from).collect();
            assert_eq!(texts, want, "{name}: every text item is a <text> element");
            let shapes = root.descendants().filter(|n| n.is_element()).count();
            assert!(
                shapes > list.items.len(),
                "{name}: one element per item, plus the background"
            );
        }
    }
}

#[test]
fn png_and_svg_are_byte_identical_across_runs() {
    for (_, l, _) in shipped().into_iter().step_by(3) {
        let render = || {
            let o2 = run::run(&l);
            let mut f = Frames::new(&l, &o2);
            f.seek(f.len() / 2);
            let list = f.draw(&style(800, 450, ThemeName::Light));
            (skia::encode_png(&skia::render(&list)), svg::render(&list))
        };
        assert_eq!(render(), render());
    }
}

#[test]
fn sizes_scale_the_same_picture() {
    let (_, l, o) = shipped().into_iter().next().unwrap();
    let mut f = Frames::new(&l, &o);
    f.seek(30);
    for (w, h) in [(320, 180), (1920, 1080), (1000, 1000), (7680, 4320)] {
        let list = f.draw(&style(w, h, ThemeName::Light));
        assert_eq!((list.width, list.height), (w, h));
        check_texts(&list, &format!("{w}x{h}"));
    }
}

/// A BSP lesson of `n` random segments.
fn random_bsp(n: usize, seed: u64) -> String {
    let mut r = treestep::rng::SplitMix64::new(seed);
    let segs: Vec<String> = (0..n)
        .map(|i| {
            let x = r.unit() * 100.0;
            let y = r.unit() * 100.0;
            let a = r.unit() * std::f64::consts::TAU;
            let len = 3.0 + r.unit() * 12.0;
            format!(
                r#"{{"name": "S{i}", "a": [{:.3}, {:.3}], "b": [{:.3}, {:.3}]}}"#,
                x,
                y,
                x + len * a.cos(),
                y + len * a.sin()
            )
        })
        .collect();
    format!(
        r#"{{"title": "Fifty segments", "kind": "bsp", "intro": "A crowded scene.", "segments": [{}], "eye": [50, 50], "splitter": {{"rule": "random", "seed": 3}}}}"#,
        segs.join(",")
    )
}

#[test]
fn fifty_segments_stay_readable() {
    let json = random_bsp(50, 7);
    let l = lesson::parse(&json, "fifty.json").unwrap();
    let o = run::run(&l);
    let tree = &o.get::<treestep::run::BspRun>().expect("a BSP run").tree;
    let mut f = Frames::new(&l, &o);
    let last = f.len() - 1;
    for i in (0..f.len()).step_by(25).chain([last]) {
        f.seek(i);
        check_texts(
            &f.draw(&style(1280, 720, ThemeName::Light)),
            &format!("frame {}", i + 1),
        );
    }
    f.seek(last);
    let list = f.draw(&style(1280, 720, ThemeName::Light));
    let finals: Vec<String> = tree.final_fragments().map(|id| tree.frag(id).name.clone()).collect();
    let labelled = finals
        .iter()
        .filter(|name| {
            list.items.iter().any(|it| match it {
                Item::Text(t) => t.text.starts_with(&format!("{name} (")),
                _ => false,
            })
        })
        .count();
    assert!(
        labelled * 10 >= finals.len() * 7,
        "only {labelled} of {} fragments labelled",
        finals.len()
    );
}

/// A tree too crowded to label every node is thinned: the labels that fit
/// are drawn and none overlaps, and every node drawn is a hover target,
/// whose full name the app shows in a tooltip.
#[test]
fn a_crowded_tree_thins_its_labels_and_every_node_can_be_hovered() {
    let l = lesson::parse(&random_bsp(300, 9), "crowd.json").unwrap();
    let o = run::run(&l);
    let mut f = Frames::new(&l, &o);
    f.seek(f.len() - 1);
    let list = f.draw(&style(1280, 720, ThemeName::Light));
    check_texts(&list, "300 segments");
    let (lay, _) = treestep::render::layout::Layout::new(1280, 720);
    let tree_r = lay.tree.expect("a screen frame has every panel");
    let inside = |r: &treestep::render::display::Rect| tree_r.encloses(r);
    let nodes: Vec<u32> = list
        .targets
        .iter()
        .filter(|(r, _)| inside(r))
        .map(|&(_, c)| c)
        .collect();
    let labels = list
        .items
        .iter()
        .filter(|it| {
            // Node names, not the legend's words or the folded counts.
            matches!(it, Item::Text(t) if inside(&text::text_box(t)) && t.pos.y > tree_r.min.y + 24.0
                && t.color != ThemeName::Light.theme().muted)
        })
        .count();
    assert!(nodes.len() > 50, "{} nodes drawn", nodes.len());
    assert!(
        labels < nodes.len(),
        "{labels} labels for {} nodes: nothing thinned",
        nodes.len()
    );
    assert!(labels > 5, "only {labels} labels");
    for c in nodes {
        assert!(!f.item_name(c).is_empty(), "node {c} has no name to show");
    }
}

/// In a crowded view the splitting lines are faint solid hairlines, and those
/// under 8 px are left out: thousands of dotted lines are a haze over the
/// fragments (and a dot each for the app to draw). A sparse view keeps them
/// dotted, as the slides draw them.
#[test]
fn a_crowded_scene_draws_its_splitting_lines_as_hairlines() {
    use treestep::render::display::Dash;
    let splitting = |n: usize| {
        let l = lesson::parse(&random_bsp(n, 5), "crowd.json").unwrap();
        let o = run::run(&l);
        let nodes = o.get::<treestep::run::BspRun>().expect("a BSP run").tree.nodes.len();
        let mut f = Frames::new(&l, &o);
        f.seek(f.len() - 1);
        let list = f.draw(&style(1280, 720, ThemeName::Light));
        // Splitting lines are 1 px wide, in the muted colour or its tint,
        // in the scene's view (not the strip below it).
        let th = ThemeName::Light.theme();
        let muted = [th.muted, th.tint(th.muted, 0.45)];
        let view = list.scene.as_ref().expect("a scene view").area;
        let inside = |p: &treestep::render::display::Pt| {
            (view.min.x..=view.max.x).contains(&p.x) && (view.min.y..=view.max.y).contains(&p.y)
        };
        let lines: Vec<(f32, Dash)> = list
            .items
            .iter()
            .filter_map(|it| match it {
                Item::Line { a, b, stroke }
                    if stroke.width == 1.0 && muted.contains(&stroke.color) && inside(a) && inside(b) =>
                {
                    Some(((*b - *a).length(), stroke.dash))
                }
                _ => None,
            })
            .collect();
        (nodes, lines)
    };
    let (nodes, lines) = splitting(3000);
    let bad: Vec<_> = lines
        .iter()
        .filter(|&&(len, dash)| dash != Dash::Solid || len < 8.0)
        .collect();
    assert!(bad.is_empty(), "{bad:?}");
    assert!(lines.len() < nodes, "{} lines for {nodes} nodes", lines.len());
    let (nodes, lines) = splitting(30);
    let dotted = lines.iter().filter(|l| l.1 == Dash::Dotted).count();
    assert!(
        dotted + 2 >= nodes && dotted <= nodes,
        "{dotted} dotted of {nodes} nodes"
    );
}

/// A scene far denser than the screen draws its sub-pixel fragments as runs
/// of dots, not one line each, so a frame's size follows the screen rather
/// than the fragment count.
#[test]
fn a_scene_denser_than_the_screen_draws_dots_not_lines() {
    let l = lesson::parse(&random_bsp(6000, 4), "dense.json").unwrap();
    let o = run::run(&l);
    let tree = &o.get::<treestep::run::BspRun>().expect("a BSP run").tree;
    let frags = tree.final_fragments().count();
    let mut f = Frames::new(&l, &o);
    f.seek(f.len() - 1);
    let list = f.draw(&style(640, 360, ThemeName::Light));
    let lines = list.items.iter().filter(|it| matches!(it, Item::Line { .. })).count();
    let rects = list.items.iter().filter(|it| matches!(it, Item::Rect { .. })).count();
    assert!(frags > 20_000, "{frags} fragments");
    assert!(lines < frags / 2, "{lines} lines for {frags} fragments");
    assert!(rects > 0, "no dots drawn");
    check_texts(&list, "dense");
}

/// A tree of lattice segments (zero-length ones dropped) and an eye off the
/// lattice, so that it is never on a line.
fn scene(raw: &[(i32, i32, i32, i32)], ex: i32, ey: i32) -> (BspTree, DVec2) {
    let p = |x: i32, y: i32| DVec2::new(x as f64, y as f64);
    let segs: Vec<(String, Segment)> = raw
        .iter()
        .enumerate()
        .filter(|(_, s)| (s.0, s.1) != (s.2, s.3))
        .map(|(i, s)| (format!("S{i}"), Segment::new(p(s.0, s.1), p(s.2, s.3))))
        .collect();
    (
        BspTree::build(segs, SplitRule::First),
        DVec2::new(ex as f64 + 0.37, ey as f64 + 0.61),
    )
}

fn seg_strategy() -> impl Strategy<Value = Vec<(i32, i32, i32, i32)>> {
    prop::collection::vec((-20..20i32, -20..20i32, -20..20i32, -20..20i32), 1..25)
}

proptest! {
    #![proptest_config(common::seeded(0x5_7219, 120))]

    /// Once every fragment is painted, each column of the strip shows the
    /// fragment that a ray from the eye in that direction meets first.
    #[test]
    fn the_final_strip_shows_what_the_eye_sees(raw in seg_strategy(), ex in -25..25i32, ey in -25..25i32, ftb in any::<bool>()) {
        let (tree, eye) = scene(&raw, ex, ey);
        let order = if ftb { Order::FrontToBack } else { Order::BackToFront };
        let painted = tree.paint_order(eye, order);
        let finals: Vec<Segment> = tree.final_fragments().map(|f| tree.frag(f).seg).collect();
        let angles = strip_angles(&finals, eye, 400);
        let owners = strip_owners(&tree, eye, &painted, !ftb, &angles);
        for (&th, owner) in angles.iter().zip(&owners) {
            let ray = Ray::new(eye, DVec2::new(th.cos(), th.sin()));
            let mut hits: Vec<(f64, u32)> = tree
                .final_fragments()
                .filter_map(|f| ray.hit_segment(&tree.frag(f).seg, f64::INFINITY).map(|t| (t, f.0)))
                .collect();
            hits.sort_by(|a, b| a.0.total_cmp(&b.0));
            // Skip directions through an end point or a tie, where either is right.
            if hits.len() >= 2 && hits[1].0 - hits[0].0 < 1e-6 {
                continue;
            }
            let near_end = tree.final_fragments().any(|f| {
                let s = tree.frag(f).seg;
                [s.a, s.b].iter().any(|&p| {
                    let d = p - eye;
                    (d.y.atan2(d.x) - th).rem_euclid(std::f64::consts::TAU).min((th - d.y.atan2(d.x)).rem_euclid(std::f64::consts::TAU)) < 1e-6
                })
            });
            if near_end {
                continue;
            }
            prop_assert_eq!(owner.map(|f| f.0), hits.first().map(|h| h.1), "direction {}", th);
        }
    }
}

#[test]
#[should_panic(expected = "overlaps")]
fn the_overlap_check_catches_overlapping_texts() {
    use treestep::render::display::{Anchor, Font, Pt, Rgba, Text};
    let mut list = DisplayList::new(200, 100, Rgba::rgb(255, 255, 255));
    for x in [10.0, 20.0] {
        list.push(Item::Text(Text {
            pos: Pt::new(x, 10.0),
            text: "label".into(),
            size: 14.0,
            anchor: Anchor::TopLeft,
            font: Font::Sans,
            color: Rgba::rgb(0, 0, 0),
        }));
    }
    check_texts(&list, "two labels");
}

/// Whether the direction at angle `th` from `eye` passes through `s`
/// (written independently of the library).
fn sees(s: &Segment, eye: DVec2, th: f64) -> bool {
    let (a, b) = (s.a - eye, s.b - eye);
    let u = DVec2::new(th.cos(), th.sin());
    let w = a.x * b.y - a.y * b.x;
    w != 0.0 && (a.x * u.y - a.y * u.x) * w >= 0.0 && (u.x * b.y - u.y * b.x) * w >= 0.0
}

proptest! {
    #![proptest_config(common::seeded(0x5_7220, 120))]

    /// Testing only the columns near each fragment finds exactly what testing
    /// every column finds, for any prefix of the painter's order.
    #[test]
    fn strip_columns_match_testing_every_column(raw in seg_strategy(), ex in -25..25i32, ey in -25..25i32, cut in 0usize..100) {
        let (tree, eye) = scene(&raw, ex, ey);
        let order = tree.paint_order(eye, Order::BackToFront);
        let painted = &order[..cut.min(order.len())];
        let finals: Vec<Segment> = tree.final_fragments().map(|f| tree.frag(f).seg).collect();
        let angles = strip_angles(&finals, eye, 300);
        let got = strip_columns(&tree, eye, painted, &angles);
        for (c, &th) in angles.iter().enumerate() {
            let hits: Vec<u32> = painted.iter().filter(|f| sees(&tree.frag(**f).seg, eye, th)).map(|f| f.0).collect();
            prop_assert_eq!(got.count[c] as usize, hits.len(), "column {}", c);
            prop_assert_eq!(got.last[c].map(|f| f.0), hits.last().copied());
            prop_assert_eq!(got.first[c].map(|f| f.0), hits.first().copied());
        }
    }

    /// A strip moved to one prefix of the painter's order after another, by
    /// painting and unpainting, holds what painting that prefix afresh holds.
    #[test]
    fn a_strip_stepped_back_and_forth_matches_a_fresh_one(raw in seg_strategy(), ex in -25..25i32, ey in -25..25i32, cuts in proptest::collection::vec(0usize..100, 1..8)) {
        let (tree, eye) = scene(&raw, ex, ey);
        let order = tree.paint_order(eye, Order::BackToFront);
        let finals: Vec<Segment> = tree.final_fragments().map(|f| tree.frag(f).seg).collect();
        let angles = strip_angles(&finals, eye, 200);
        let mut strip = Strip::new(eye, angles.clone());
        for cut in cuts {
            let painted = &order[..cut.min(order.len())];
            strip.sync(&tree, painted);
            prop_assert_eq!(strip.painted(), painted);
            prop_assert_eq!(&strip.columns, &strip_columns(&tree, eye, painted, &angles));
        }
    }
}

#[test]
fn a_hovered_node_is_highlighted_in_the_tree_and_the_stack() {
    let (_, l, o) = shipped().into_iter().find(|(n, _, _)| n == "bsp-painter").unwrap();
    let mut f = Frames::new(&l, &o);
    // The first frame of the traversal with two nodes on the stack.
    let (build, query) = f.phase_lengths();
    let mut found = None;
    for i in build + 1..=build + query {
        f.seek(i);
        let list = f.draw(&style(1280, 720, ThemeName::Light));
        let (lay, _) = treestep::render::layout::Layout::new(1280, 720);
        let stack = lay.stack.expect("a screen frame has every panel");
        let second_row = treestep::render::display::Pt::new(stack.center().x, stack.min.y + 62.0);
        if let Some(code) = list.target_at(second_row) {
            found = Some((i, code));
            break;
        }
    }
    let (i, code) = found.expect("some frame has a stack");
    f.seek(i);
    let plain = f.draw(&style(1280, 720, ThemeName::Light));
    let mut hot_style = style(1280, 720, ThemeName::Light);
    hot_style.hot = Some(code);
    let hot = f.draw(&hot_style);
    assert_ne!(plain, hot, "hovering changes the picture");
    // Every place the node stands (tree disc, stack row) is a target with its code.
    let places = hot.targets.iter().filter(|(_, c)| *c == code).count();
    assert!(
        places >= 3,
        "the node is in the scene, the tree and the stack: {places}"
    );
    let highlight = theme_current();
    let rings_in = |list: &DisplayList| {
        list.items
            .iter()
            .filter(|it| match it {
                Item::Rect { stroke: Some(s), .. } | Item::Circle { stroke: Some(s), .. } => s.color == highlight,
                _ => false,
            })
            .count()
    };
    let (rings, rings_plain) = (rings_in(&hot), rings_in(&plain));
    assert!(
        rings >= rings_plain + 2,
        "highlighted in the tree and the stack: {rings_plain} -> {rings}"
    );
}

fn theme_current() -> treestep::render::display::Rgba {
    ThemeName::Light.theme().current
}

/// bsp-construction's root has a segment on its own line (E, on A's line):
/// the caption counts it apart from those that go to the sides.
#[test]
fn the_root_caption_counts_what_lies_on_its_line() {
    let (_, l, o) = shipped().into_iter().find(|(n, _, _)| n == "bsp-construction").unwrap();
    let run = o.get::<treestep::run::BspRun>().unwrap();
    let root = run.tree.root.expect("a root");
    let on = run.tree.node_frags(root).len() - 1;
    assert!(on >= 1, "the lesson has a segment on the root's line");
    let mut f = Frames::new(&l, &o);
    let caption = (1..f.len())
        .map(|i| {
            f.seek(i);
            f.caption()
        })
        .find(|c| c.contains("becomes the root"))
        .expect("a root caption");
    let treestep::lesson::Scene::Bsp(b) = &l.scene else {
        panic!("a BSP lesson")
    };
    let sides = b.segments.0.len() - 1 - on;
    assert!(
        caption
            .to_lowercase()
            .contains(&format!("the other {sides} segments go to its sides"))
            && caption.contains(&format!("the {on} on its line stay")),
        "{caption}"
    );
}

/// A lesson whose tree is given (`root`) fits its boxes and builds nothing:
/// its build frames show the fitting pseudo-code, and a lesson built by
/// median split shows the sort-and-split one.
#[test]
fn a_given_tree_shows_how_it_is_fitted_not_built() {
    let st = style(1280, 720, ThemeName::Light);
    for (name, want, not) in [
        ("aabb-hierarchy-slop", "FitSubTree(node)", "Sort (or QuickSelect)"),
        ("aabb-median-split", "Sort (or QuickSelect) on axis", "FitSubTree"),
    ] {
        let (_, l, o) = shipped().into_iter().find(|(n, _, _)| n == name).unwrap();
        let mut f = Frames::new(&l, &o);
        let build = f.phase_lengths().0;
        assert!(build > 0, "{name} has a build");
        for k in 1..=build {
            f.seek(k);
            let list = f.draw(&st);
            let texts = texts_of(&list);
            assert!(
                texts.iter().any(|t| t.contains(want)),
                "{name} frame {}: no {want:?}",
                k + 1
            );
            assert!(
                !texts.iter().any(|t| t.contains(not)),
                "{name} frame {}: {not:?}",
                k + 1
            );
        }
    }
}

fn projector() -> Style {
    Style {
        preset: Preset::Projector,
        ..style(1280, 720, ThemeName::Light)
    }
}

/// The projector preset at 1280×720, in every shipped lesson (every third
/// frame, and the last): every text is at least 24 px and the title at
/// least 32, every line at least 2.5 px, text is drawn heavier than the
/// light face, and the SVG says the same from outside.
#[test]
fn projector_frames_read_from_the_back_of_a_hall() {
    for (name, l, o) in shipped() {
        let mut f = Frames::new(&l, &o);
        let n = f.len();
        for k in (0..n).step_by(3).chain([n - 1]) {
            f.seek(k);
            let list = f.draw(&projector());
            assert!(list.heavy, "{name} frame {}", k + 1);
            // The title, on one line or the first of two.
            let title = list.items.iter().find_map(|it| match it {
                Item::Text(t) if !t.text.is_empty() && l.title.starts_with(&t.text) => Some(t.size),
                _ => None,
            });
            assert!(title.is_some_and(|s| s >= 32.0), "{name}: title at {title:?} px");
            for it in &list.items {
                let stroke = match it {
                    Item::Text(t) => {
                        assert!(t.size >= 24.0, "{name} frame {}: {:?} at {} px", k + 1, t.text, t.size);
                        None
                    }
                    Item::Line { stroke, .. } | Item::Arrow { stroke, .. } | Item::Polyline { stroke, .. } => {
                        Some(*stroke)
                    }
                    Item::Polygon { stroke, .. } | Item::Rect { stroke, .. } | Item::Circle { stroke, .. } => *stroke,
                };
                if let Some(st) = stroke {
                    assert!(st.width >= 2.5, "{name} frame {}: a line {} px wide", k + 1, st.width);
                }
            }
            if k % 30 == 0 {
                let doc = svg::render(&list);
                let xml = roxmltree::Document::parse(&doc).unwrap();
                for t in xml.descendants().filter(|d| d.has_tag_name("text")) {
                    let size: f32 = t.attribute("font-size").unwrap().parse().unwrap();
                    assert!(size >= 24.0, "{name} frame {}: SVG text at {size}", k + 1);
                    assert!(
                        !t.text().unwrap_or("").contains('…'),
                        "{name} frame {}: {:?}",
                        k + 1,
                        t.text()
                    );
                    assert_ne!(t.attribute("font-weight"), Some("300"), "{name}: light text in the SVG");
                }
            }
        }
    }
}

/// The projector keeps the scene, the caption and the panel of the phase:
/// the tree while a BSP tree is built, the stack while it is traversed;
/// `panels` chooses by hand, in either preset.
#[test]
fn the_projector_keeps_the_panel_that_matters() {
    let (_, l, o) = shipped().into_iter().find(|(n, _, _)| n == "bsp-painter").unwrap();
    let mut f = Frames::new(&l, &o);
    let texts =
        |f: &Frames, st: &Style| -> Vec<String> { texts_of(&f.draw(st)).into_iter().map(String::from).collect() };
    let has = |t: &[String], s: &str| t.iter().any(|x| x.starts_with(s));
    f.seek(3);
    let build = texts(&f, &projector());
    assert!(has(&build, "BSP tree") && !has(&build, "Stack") && !has(&build, "Pseudo-code"));
    f.seek(f.len() - 5);
    let query = texts(&f, &projector());
    assert!(has(&query, "Stack") && !has(&query, "BSP tree") && !has(&query, "Pseudo-code"));
    assert!(has(&query, "Scene"));
    let chosen = Style {
        panels: Some(Panels::parse("scene,code").unwrap()),
        ..style(1280, 720, ThemeName::Light)
    };
    let both = texts(&f, &chosen);
    assert!(has(&both, "Pseudo-code") && !has(&both, "Stack") && !has(&both, "BSP tree"));
    let screen = texts(&f, &style(1280, 720, ThemeName::Light));
    assert!(has(&screen, "Pseudo-code") && has(&screen, "Stack") && has(&screen, "BSP tree"));
}

/// WCAG's contrast ratio of two colours.
fn contrast(a: treestep::render::display::Rgba, b: treestep::render::display::Rgba) -> f64 {
    let lum = |c: treestep::render::display::Rgba| {
        let f = |v: u8| {
            let v = v as f64 / 255.0;
            if v <= 0.03928 {
                v / 12.92
            } else {
                ((v + 0.055) / 1.055).powf(2.4)
            }
        };
        0.2126 * f(c.0) + 0.7152 * f(c.1) + 0.0722 * f(c.2)
    };
    let (x, y) = (lum(a), lum(b));
    (x.max(y) + 0.05) / (x.min(y) + 0.05)
}

/// Every line a frame draws (outlines, segments, boxes, rays, rings) has at
/// least 3:1 contrast (WCAG's threshold for graphics) against the panels
/// and the background, in every theme. Panel edges are frames, not marks,
/// and a stroke in the background's own colour is a knock-out gap.
#[test]
fn every_mark_has_three_to_one_contrast() {
    for theme in ThemeName::ALL {
        let th = theme.theme();
        for (name, l, o) in shipped() {
            let mut f = Frames::new(&l, &o);
            let n = f.len();
            for k in (0..n).step_by(5).chain([n - 1]) {
                f.seek(k);
                for it in f.draw(&style(1280, 720, theme)).items {
                    let stroke = match it {
                        Item::Line { stroke, .. } | Item::Arrow { stroke, .. } | Item::Polyline { stroke, .. } => {
                            Some(stroke)
                        }
                        Item::Polygon { stroke, .. } | Item::Rect { stroke, .. } | Item::Circle { stroke, .. } => {
                            stroke
                        }
                        Item::Text(_) => None,
                    };
                    let Some(st) = stroke else { continue };
                    if st.color == th.panel_edge || st.color == th.background || st.color.3 < 255 {
                        continue;
                    }
                    let worst = contrast(st.color, th.panel).min(contrast(st.color, th.background));
                    assert!(
                        worst >= 3.0,
                        "{name} frame {} ({}): a line in {:?} at {worst:.2}:1",
                        k + 1,
                        theme.name(),
                        st.color
                    );
                }
            }
        }
    }
}

/// A box the ray enters beyond the closest hit is drawn as skipped (long
/// grey dashes, a ring in the tree), not as missed, and the legend says so;
/// the inset of the ray in a node's frame appears only once the ray has been
/// put there, never for a box the ray misses.
#[test]
fn boxes_past_the_closest_hit_are_skipped_not_missed() {
    use treestep::render::display::Dash;
    let th = ThemeName::Light.theme();
    for (name, frame, skipped) in [("aabb-tree-ray", 78, true), ("aabb-median-split", 46, false)] {
        let (_, l, o) = shipped().into_iter().find(|(n, _, _)| n == name).unwrap();
        let mut f = Frames::new(&l, &o);
        f.seek(frame - 1);
        let list = f.draw(&style(1280, 720, ThemeName::Light));
        let long = list.items.iter().any(
            |it| matches!(it, Item::Polyline { stroke, .. } if stroke.dash == Dash::Long && stroke.color == th.muted),
        );
        assert_eq!(long, skipped, "{name} frame {frame}: a box drawn as skipped");
        let texts = texts_of(&list);
        assert!(texts.contains(&"past the closest hit"), "{name}: the legend");
        if !skipped {
            assert!(
                !texts.iter().any(|t| t.starts_with("ixfRay in")),
                "{name} frame {frame}: an inset for a miss"
            );
        }
    }
}

/// The ray tracer loop: every shape it tested and missed is drawn as missed
/// (dashed, hollow), every hit is marked with its t, and the closest is the
/// diamond. Counted against the trace itself.
#[test]
fn the_ray_tracer_loop_marks_every_test() {
    use treestep::render::display::Dash;
    let th = ThemeName::Light.theme();
    let (_, l, o) = shipped()
        .into_iter()
        .find(|(n, _, _)| n == "aabb-ray-tracer-loop")
        .unwrap();
    let run = o.get::<treestep::run::AabbRun>().expect("an AABB run");
    let (mut hits, mut misses) = (Vec::new(), 0);
    for s in &run.query {
        if let treestep::aabb::AabbStep::TestShape { t, .. } = s {
            match t {
                Some(t) => hits.push(*t),
                None => misses += 1,
            }
        }
    }
    assert!(hits.len() >= 2 && misses > 0, "{hits:?} {misses}");
    let mut f = Frames::new(&l, &o);
    f.seek(f.len() - 1);
    let list = f.draw(&style(1280, 720, ThemeName::Light));
    let dashed = list
        .items
        .iter()
        .filter(
            |it| matches!(it, Item::Polygon { stroke: Some(s), .. } if s.dash == Dash::Dashed && s.color == th.miss),
        )
        .count();
    // The last shape tested is the current one, drawn as such.
    assert_eq!(dashed, misses - 1, "missed shapes drawn as missed");
    let texts = texts_of(&list);
    let closest = hits.iter().copied().fold(f64::INFINITY, f64::min);
    for t in hits {
        let want = if t == closest {
            format!("closest, t = {}", treestep::render::layout::fmt_num(t))
        } else {
            format!("t = {}", treestep::render::layout::fmt_num(t))
        };
        assert!(texts.contains(&want.as_str()), "no {want:?}");
    }
}

/// The scene draws the eye's field of view as a fan whose two edges are the
/// strip's ends: its left end, then clockwise to its right end.
#[test]
fn the_eye_fan_matches_the_strip() {
    let th = ThemeName::Light.theme();
    for name in ["bsp-painter", "bsp-front-to-back"] {
        let (_, l, o) = shipped().into_iter().find(|(n, _, _)| n == name).unwrap();
        let treestep::lesson::Scene::Bsp(b) = &l.scene else {
            panic!("{name} is a BSP lesson")
        };
        let segs: Vec<Segment> = b.segments.0.iter().map(|s| Segment::new(s.a.0, s.b.0)).collect();
        let angles = strip_angles(&segs, b.eye.0, 720);
        let mut f = Frames::new(&l, &o);
        f.seek(f.len() - 1);
        let list = f.draw(&style(1280, 720, ThemeName::Light));
        let e = list.scene.as_ref().unwrap().to_screen(b.eye.0);
        let edges: Vec<f64> = list
            .items
            .iter()
            .filter_map(|it| match it {
                Item::Line { a, b, stroke }
                    if stroke.color == th.ray
                        && stroke.dash != treestep::render::display::Dash::Solid
                        && a.distance(e) < 0.01 =>
                {
                    Some(((a.y - b.y) as f64).atan2((b.x - a.x) as f64))
                }
                _ => None,
            })
            .collect();
        assert_eq!(edges.len(), 2, "{name}: the fan's two edges");
        let same = |x: f64, y: f64| {
            (x - y)
                .rem_euclid(std::f64::consts::TAU)
                .min((y - x).rem_euclid(std::f64::consts::TAU))
                < 0.02
        };
        assert!(
            same(edges[0], angles[0]),
            "{name}: left end {} against {}",
            edges[0],
            angles[0]
        );
        assert!(
            same(edges[1], angles[719]),
            "{name}: right end {} against {}",
            edges[1],
            angles[719]
        );
    }
}

/// Each least-splits candidate frame draws the candidate's line and a cross
/// where it would cut each other segment of its list: as many crosses as
/// the step counts, and the count beside it.
#[test]
fn least_splits_candidates_draw_their_cuts() {
    let th = ThemeName::Light.theme();
    let (_, l, o) = shipped().into_iter().find(|(n, _, _)| n == "bsp-least-splits").unwrap();
    let run = o.get::<treestep::run::BspRun>().expect("a BSP run");
    let mut f = Frames::new(&l, &o);
    let mut seen = 0;
    for (i, s) in run.build.iter().enumerate() {
        let treestep::bsp::BspStep::Candidate { splits, .. } = *s else {
            continue;
        };
        f.seek(i + 1);
        let list = f.draw(&style(1280, 720, ThemeName::Light));
        // A cross is two solid strokes in the miss colour (the eye's fan is
        // dashed, in the ray's, which is the same hue).
        let strokes = list
            .items
            .iter()
            .filter(|it| {
                matches!(it, Item::Line { stroke, .. }
                    if stroke.color == th.miss && stroke.dash == treestep::render::display::Dash::Solid)
            })
            .count();
        assert_eq!(strokes, 2 * splits as usize, "frame {}: {splits} cuts", i + 2);
        let label = format!("would cut {splits}");
        assert!(
            list.items
                .iter()
                .any(|it| matches!(it, Item::Text(t) if t.text == label)),
            "frame {}: {label:?}",
            i + 2
        );
        seen += 1;
    }
    assert!(seen > 20, "{seen} candidate frames");
}

/// The BSP tree's node states during the traversal are named in a legend
/// on the frame, each drawn as the tree draws it, and so are the eye
/// strip's marks.
#[test]
fn the_bsp_tree_has_a_legend_of_its_node_states() {
    let (_, l, o) = shipped().into_iter().find(|(n, _, _)| n == "bsp-painter").unwrap();
    let mut f = Frames::new(&l, &o);
    f.seek(59);
    let list = f.draw(&style(1280, 720, ThemeName::Light));
    for word in [
        "saved",
        "on the stack",
        "side tested",
        "not reached yet",
        // The eye strip's marks.
        "the segment a column shows",
        "the step's segment",
        "painted over: more than once",
    ] {
        assert!(
            list.items
                .iter()
                .any(|it| matches!(it, Item::Text(t) if t.text == word)),
            "no {word:?}"
        );
    }
    // Not during the build, where the nodes have no such states.
    f.seek(3);
    let list = f.draw(&style(1280, 720, ThemeName::Light));
    assert!(!list
        .items
        .iter()
        .any(|it| matches!(it, Item::Text(t) if t.text == "on the stack")));
}

/// A frame whose panels are the scene alone gives the scene the width.
#[test]
fn a_scene_alone_takes_the_frame_width() {
    use treestep::render::layout::{FrameTexts, Layout};
    let panels = Panels::parse("scene,caption").unwrap();
    let (lay, _) = Layout::for_frame(1280, 720, Default::default(), 0.0, panels, &FrameTexts::default());
    let (hall, s) = treestep::render::hall::layout(1280, 720, panels, &FrameTexts::default());
    for (lay, s) in [(lay, 1.0), (hall, s)] {
        assert!(lay.scene.width() * s > 1200.0, "{:?}", lay.scene);
        assert!(lay.stack.is_none() && lay.tree.is_none() && lay.code.is_none() && lay.output.is_none());
    }
}

/// The median splits worked out here by sorting centroids: for each split
/// in preorder, its axis (0 for x), its median and its two halves' shapes.
fn median_splits(cents: &[DVec2]) -> Vec<(usize, f64, Vec<usize>, Vec<usize>)> {
    fn go(idx: Vec<usize>, depth: usize, cents: &[DVec2], out: &mut Vec<(usize, f64, Vec<usize>, Vec<usize>)>) {
        if idx.len() < 2 {
            return;
        }
        let a = depth % 2;
        let mut idx = idx;
        idx.sort_by(|&i, &j| cents[i][a].total_cmp(&cents[j][a]).then(i.cmp(&j)));
        let hi = idx.split_off(idx.len() / 2);
        out.push((a, cents[hi[0]][a], idx.clone(), hi.clone()));
        go(idx, depth + 1, cents, out);
        go(hi, depth + 1, cents, out);
    }
    let mut out = Vec::new();
    go((0..cents.len()).collect(), 0, cents, &mut out);
    out
}

/// Each median-split frame draws the split its caption names: the median
/// line where the centroids' median lies (sorted here, independently of the
/// build's quickselect), each half's shapes in its own fill, and a tree
/// panel that has grown by the split's two children. On the shipped
/// lessons and on seeded random scenes.
#[test]
fn median_split_frames_draw_the_split() {
    use treestep::lesson::{Scene, Tree};
    let th = ThemeName::Light.theme();
    let (lower, upper) = (th.tint(th.front, 0.55), th.tint(th.back, 0.55));
    let mut lessons: Vec<(String, Lesson)> = shipped()
        .into_iter()
        .filter(|(n, _, _)| n == "aabb-median-split" || n == "aabb-tree-ray")
        .map(|(n, l, _)| (n, l))
        .collect();
    let mut rng = treestep::rng::SplitMix64::new(7);
    let mut range = |lo: f64, hi: f64| lo + (hi - lo) * rng.unit();
    for k in 0..3 {
        let shapes: Vec<String> = (0..9 + 5 * k)
            .map(|i| {
                let (x, y, s) = (range(0.0, 30.0), range(0.0, 20.0), range(0.3, 1.5));
                format!(
                    r#"{{"name": "S{i}", "polygon": [[-1, -1], [1, -1], [0, 1]], "transform": {{"translate": [{x}, {y}], "rotate_deg": {}, "scale": [{s}, {s}]}}}}"#,
                    range(0.0, 90.0)
                )
            })
            .collect();
        let json = format!(
            r#"{{"title": "t", "kind": "aabb", "shapes": [{}], "build": {{"split": "alternate"}}, "ray": {{"origin": [0, 0], "dir": [1, 0.5]}}}}"#,
            shapes.join(",")
        );
        lessons.push((format!("random {k}"), lesson::parse(&json, "random.json").unwrap()));
    }
    for (name, l) in lessons {
        let Scene::Aabb(a) = &l.scene else { panic!("{name}") };
        let Tree::Shapes { shapes, .. } = &a.tree else {
            panic!("{name}")
        };
        let cents: Vec<DVec2> = shapes
            .0
            .iter()
            .map(|s| {
                let xf = s.transform.affine();
                let pts: Vec<DVec2> = s.polygon.points().iter().map(|&p| xf.transform_point2(p)).collect();
                let lo = pts.iter().fold(DVec2::splat(f64::INFINITY), |a, &p| a.min(p));
                let hi = pts.iter().fold(DVec2::splat(f64::NEG_INFINITY), |a, &p| a.max(p));
                (lo + hi) / 2.0
            })
            .collect();
        let want = median_splits(&cents);
        let o = run::run(&l);
        let mut f = Frames::new(&l, &o);
        let split_frames: Vec<usize> = (0..f.len()).filter(|&k| f.op_at(k) == Some("split")).collect();
        assert_eq!(split_frames.len(), want.len(), "{name}: one frame per split");
        for (k, (&fr, (axis, at, lo, hi))) in split_frames.iter().zip(&want).enumerate() {
            f.seek(fr);
            let list = f.draw(&style(1280, 720, ThemeName::Light));
            let map = list.scene.as_ref().unwrap();
            let on_axis = |p: treestep::render::display::Pt| if *axis == 0 { p.x } else { p.y };
            let s = map.to_screen(if *axis == 0 {
                DVec2::new(*at, 0.0)
            } else {
                DVec2::new(0.0, *at)
            });
            let lines = list
                .items
                .iter()
                .filter(|it| {
                    matches!(it, Item::Line { a, b, stroke } if stroke.color == th.current && stroke.width >= 2.5
                        && (on_axis(*a) - on_axis(s)).abs() < 0.5 && (on_axis(*b) - on_axis(s)).abs() < 0.5)
                })
                .count();
            assert_eq!(lines, 1, "{name} split {k}: the median line at {at}");
            let fills = |c| {
                list.items
                    .iter()
                    .filter(|it| matches!(it, Item::Polygon { fill, .. } if *fill == c))
                    .count()
            };
            assert_eq!(
                (fills(lower), fills(upper)),
                (lo.len(), hi.len()),
                "{name} split {k}: the halves"
            );
            let texts = texts_of(&list);
            for row in ["the median line", "lower half: left child", "upper half: right child"] {
                assert!(texts.contains(&row), "{name} split {k}: legend {row:?}");
            }
            // The tree: the root and two children per split so far, each a
            // hover target beside the scene's shapes.
            let tree_nodes = list.targets.len() - shapes.0.len();
            assert_eq!(tree_nodes, 1 + 2 * (k + 1), "{name} split {k}: the tree's nodes");
        }
    }
}

/// The area of a closed screen polygon (the shoelace formula).
fn shoelace(p: &[treestep::render::display::Pt]) -> f64 {
    let n = p.len();
    (0..n)
        .map(|i| {
            let (a, b) = (p[i], p[(i + 1) % n]);
            a.x as f64 * b.y as f64 - b.x as f64 * a.y as f64
        })
        .sum::<f64>()
        .abs()
        / 2.0
}

/// Each fit frame draws the node's xfBB by both methods at once: method
/// (1) tight and solid, method (2) in long dashes, the slop between them
/// shaded where there is any, and both areas labelled. The drawn areas are
/// in the ratio of the trace's `refit_area` and `transformed_area`.
#[test]
fn fitting_draws_both_methods_boxes_and_the_slop() {
    use treestep::render::display::Dash;
    let th = ThemeName::Light.theme();
    let slop_fill = th.tint(th.back, 0.5);
    for name in ["aabb-hierarchy-slop", "aabb-median-split"] {
        let (_, l, o) = shipped().into_iter().find(|(n, _, _)| n == name).unwrap();
        let mut json = Vec::new();
        run::write_trace(&l, &o, &mut json).unwrap();
        let trace: serde_json::Value = serde_json::from_slice(&json).unwrap();
        let fits: Vec<(f64, f64)> = trace["steps"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|s| s["op"] == "fit")
            .map(|s| {
                (
                    s["refit_area"].as_f64().unwrap(),
                    s["transformed_area"].as_f64().unwrap(),
                )
            })
            .collect();
        let mut f = Frames::new(&l, &o);
        let frames: Vec<usize> = (0..f.len()).filter(|&k| f.op_at(k) == Some("fit")).collect();
        assert_eq!(frames.len(), fits.len(), "{name}");
        let mut slopped = 0;
        for (&fr, &(a1, a2)) in frames.iter().zip(&fits) {
            f.seek(fr);
            let list = f.draw(&style(1280, 720, ThemeName::Light));
            let poly = |want: &dyn Fn(&treestep::render::display::Stroke) -> bool| {
                list.items
                    .iter()
                    .filter_map(|it| match it {
                        Item::Polyline { points, stroke, .. } if want(stroke) => Some(shoelace(points)),
                        _ => None,
                    })
                    .collect::<Vec<f64>>()
            };
            let m1 = poly(&|s| s.color == th.current && s.width == 2.4 && s.dash == Dash::Solid);
            let m2 = poly(&|s| s.color == th.text && s.dash == Dash::Long);
            assert_eq!((m1.len(), m2.len()), (1, 1), "{name} frame {}: both boxes", fr + 1);
            let (want, got) = (a2 / a1, m2[0] / m1[0]);
            assert!(
                (want - got).abs() <= 0.02 * want,
                "{name} frame {}: areas in the ratio {want}, drawn {got}",
                fr + 1
            );
            let shaded = list
                .items
                .iter()
                .any(|it| matches!(it, Item::Polygon { fill, .. } if *fill == slop_fill));
            let slop = a2 - a1 > 1e-9 * a2;
            assert_eq!(shaded, slop, "{name} frame {}: the slop shaded", fr + 1);
            slopped += slop as usize;
            let texts = texts_of(&list);
            let labelled = if slop {
                texts.iter().any(|t| t.starts_with("(1) area")) && texts.iter().any(|t| t.starts_with("(2) area"))
            } else {
                texts.iter().any(|t| t.starts_with("(1) = (2): area"))
            };
            assert!(labelled, "{name} frame {}: the areas labelled", fr + 1);
            assert!(texts.contains(&"slop of (2)"), "{name} frame {}: the legend", fr + 1);
        }
        if name == "aabb-hierarchy-slop" {
            assert!(slopped >= 2, "{name}: the lesson shows slop");
        }
    }
}

/// Point quadtree frames, in both presets: every point is labelled or
/// listed as not labelled (on a screen); no label covers the query rectangle's edges;
/// a build caption's "holds N points" rings N points; and each state drawn
/// (a found point, a point outside, a skipped cell) has its legend row.
#[test]
fn quadtree_points_are_named_and_their_states_explained() {
    use treestep::lesson::{QuadtreeScene, QueryIn, Scene};
    use treestep::render::display::{Dash, Rect};
    let th = ThemeName::Light.theme();
    for (name, l, o) in shipped() {
        let Scene::Quadtree(QuadtreeScene::Points(q)) = &l.scene else {
            continue;
        };
        let points: Vec<(String, ())> = q.points.0.iter().map(|p| (p.name.0.clone(), ())).collect();
        let mut f = Frames::new(&l, &o);
        for st in [style(1280, 720, ThemeName::Light), projector()] {
            for k in 0..f.len() {
                f.seek(k);
                let list = f.draw(&st);
                let at = format!("{name} frame {} ({:?})", k + 1, st.preset);
                let texts = texts_of(&list);
                // (A projector's scene is too small to name twenty towns.)
                for (n, _) in points.iter().filter(|_| st.preset == Preset::Screen) {
                    assert!(
                        texts
                            .iter()
                            .any(|t| t == n || (t.starts_with("not labelled:") && t.contains(n.as_str()))),
                        "{at}: {n} neither labelled nor listed"
                    );
                }
                if let QueryIn::Range(r) = q.query {
                    let map = list.scene.as_ref().unwrap();
                    let (a, b) = (map.to_screen(r.0.min), map.to_screen(r.0.max));
                    let rr = Rect::from_min_max(a.min(b), a.max(b));
                    let edges = [
                        Rect::from_min_max(
                            rr.min - 1.0,
                            treestep::render::display::Pt::new(rr.max.x, rr.min.y) + 1.0,
                        ),
                        Rect::from_min_max(
                            treestep::render::display::Pt::new(rr.min.x, rr.max.y) - 1.0,
                            rr.max + 1.0,
                        ),
                        Rect::from_min_max(
                            rr.min - 1.0,
                            treestep::render::display::Pt::new(rr.min.x, rr.max.y) + 1.0,
                        ),
                        Rect::from_min_max(
                            treestep::render::display::Pt::new(rr.max.x, rr.min.y) - 1.0,
                            rr.max + 1.0,
                        ),
                    ];
                    for it in &list.items {
                        if let Item::Text(t) = it {
                            if points.iter().any(|(n, _)| *n == t.text) {
                                let b = text::text_box(t);
                                assert!(
                                    !edges.iter().any(|e| e.overlaps(&b)),
                                    "{at}: {:?} covers the query rectangle",
                                    t.text
                                );
                            }
                        }
                    }
                }
                let caption = f.caption();
                if let Some(n) = caption
                    .split("holds ")
                    .nth(1)
                    .and_then(|r| r.split(' ').next())
                    .and_then(|n| n.parse::<usize>().ok())
                {
                    let rings = list
                        .items
                        .iter()
                        .filter(|it| matches!(it, Item::Circle { fill: None, stroke: Some(s), radius, .. } if s.color == th.current && *radius == 7.0))
                        .count();
                    if st.preset == Preset::Screen {
                        assert_eq!(rings, n, "{at}: {caption:?} rings {rings}");
                    }
                }
                let drawn = |want: &dyn Fn(&Item) -> bool| list.items.iter().any(want);
                let cross = drawn(
                    &|it| matches!(it, Item::Line { stroke, .. } if stroke.color == th.miss && stroke.width == 2.2),
                );
                let dot = drawn(&|it| matches!(it, Item::Circle { fill: Some(c), .. } if *c == th.done));
                let skipped = drawn(
                    &|it| matches!(it, Item::Rect { stroke: Some(s), .. } if s.color == th.miss && s.dash == Dash::Dashed),
                );
                // (A hall's legend in its short words: "skip".)
                for (is, words) in [
                    (cross, ["outside", "skipped point", "outside"]),
                    (dot, ["found", "the nearest", "found"]),
                    (skipped, ["no overlap: skip", "skipped", "skip"]),
                ] {
                    if is {
                        assert!(
                            words.iter().any(|w| texts.contains(w)),
                            "{at}: no legend row for {words:?}"
                        );
                    }
                }
            }
        }
    }
}

/// A tree too big for its panel is folded, but not the path to the current
/// node: in every frame of the region quadtree the step's node is drawn in
/// the tree (a hover target of its own); in a 300-segment BSP, whose paths
/// can be deeper than the panel has levels, it is drawn or its folded
/// ancestor is ringed. No two nodes' discs overlap.
#[test]
fn a_folded_tree_keeps_the_current_node_open() {
    let crowd = lesson::parse(&random_bsp(300, 9), "crowd.json").unwrap();
    let image = shipped().into_iter().find(|(n, _, _)| n == "quadtree-image").unwrap().1;
    for (name, l) in [("quadtree-image", image), ("300 segments", crowd)] {
        let o = run::run(&l);
        let mut f = Frames::new(&l, &o);
        let (lay, _) = treestep::render::layout::Layout::new(1280, 720);
        let tree_r = lay.tree.unwrap();
        let step = (f.len() / 150).max(1);
        for k in (1..f.len()).step_by(step) {
            f.seek(k);
            // (A BSP build's steps name segments; its query's, nodes.)
            let Some(cur) = f.current_item() else { continue };
            if name != "quadtree-image" && f.phase() != treestep::render::Phase::Query {
                continue;
            }
            let list = f.draw(&style(1280, 720, ThemeName::Light));
            let nodes: Vec<&(treestep::render::display::Rect, u32)> =
                list.targets.iter().filter(|(r, _)| tree_r.encloses(r)).collect();
            // A path deeper than the panel has levels for is folded, and
            // the folded node that holds the current one is ringed.
            let ringed = list.items.iter().any(|it| {
                matches!(it, Item::Circle { center, stroke: Some(s), .. }
                    if s.color == theme_current() && s.width == 3.0 && tree_r.contains(*center))
            });
            assert!(
                nodes.iter().any(|(_, c)| *c == cur) || (name != "quadtree-image" && ringed),
                "{name} frame {}: the current node {cur} is folded away",
                k + 1
            );
            for (i, (a, _)) in nodes.iter().enumerate() {
                for (b, _) in &nodes[i + 1..] {
                    assert!(
                        !a.inset(2.5).overlaps(&b.inset(2.5)),
                        "{name} frame {}: nodes overlap",
                        k + 1
                    );
                }
            }
        }
    }
}

/// Every box style an AABB frame draws is in that frame's legend: hit,
/// missed, skipped past the closest hit, not tested (or fitted), and the
/// median split's halves, in every frame of every AABB lesson.
#[test]
fn every_aabb_box_style_drawn_is_in_the_legend() {
    use treestep::render::display::Dash;
    let th = ThemeName::Light.theme();
    for (name, l, o) in shipped()
        .into_iter()
        .filter(|(n, _, _)| n.starts_with("aabb-") && n != "aabb-ray-tracer-loop")
    {
        let mut f = Frames::new(&l, &o);
        for k in 0..f.len() {
            f.seek(k);
            let list = f.draw(&style(1280, 720, ThemeName::Light));
            let texts = texts_of(&list);
            let map = list.scene.as_ref().unwrap();
            let in_scene = |p: &treestep::render::display::Pt| map.area.contains(*p);
            let drawn = |c: treestep::render::display::Rgba, d: Dash| {
                list.items.iter().any(|it| {
                    matches!(it, Item::Polyline { points, stroke, .. }
                        if stroke.color == c && stroke.dash == d && points.iter().all(in_scene))
                })
            };
            let filled = |c: treestep::render::display::Rgba| {
                list.items.iter().any(
                    |it| matches!(it, Item::Polygon { fill, points, .. } if *fill == c && points.iter().all(in_scene)),
                )
            };
            for (is, words) in [
                (
                    drawn(th.hit, Dash::Solid),
                    vec!["the ray hits the box", "the ray hits it", "a box it hits"],
                ),
                (
                    drawn(th.miss, Dash::Dashed),
                    vec!["misses: skip inside", "missed: skip object", "a box it misses"],
                ),
                (drawn(th.muted, Dash::Long), vec!["past the closest hit"]),
                (drawn(th.hit, Dash::Long), vec!["hit, object missed"]),
                (
                    drawn(th.ink, Dash::Dotted),
                    vec!["not tested yet", "a box fitted", "an object's box"],
                ),
                (filled(th.tint(th.front, 0.55)), vec!["lower half: left child"]),
                (filled(th.tint(th.back, 0.5)), vec!["slop of (2)"]),
            ] {
                if is {
                    assert!(
                        words.iter().any(|w| texts.contains(w)),
                        "{name} frame {}: drawn but not in the legend: {words:?}",
                        k + 1
                    );
                }
            }
        }
    }
}

/// A slab lesson's box test draws both slabs and, beside the ray, where the
/// ray is inside each: bars as long as the ray between the t the lesson's
/// numbers give, worked out here from the boxes and the ray; and tin and
/// tout, labelled.
#[test]
fn the_slab_lesson_draws_both_intervals_of_each_box_test() {
    use treestep::render::display::Dash;
    let th = ThemeName::Light.theme();
    let (_, l, o) = shipped().into_iter().find(|(n, _, _)| n == "aabb-slab-test").unwrap();
    // The boxes of the lesson (identity transforms, axis-aligned squares)
    // and its ray, from (0, 0) along (1, 0.5).
    let boxes = [
        ("Crate", [3.0, 1.0, 5.0, 3.0]),
        ("Post", [7.0, 0.0, 9.0, 2.0]),
        ("Wall", [10.0, 4.5, 12.0, 7.0]),
    ];
    let (o_, d) = (DVec2::ZERO, DVec2::new(1.0, 0.5));
    let mut f = Frames::new(&l, &o);
    let mut seen = 0;
    for k in 0..f.len() {
        if f.op_at(k) != Some("test_box") {
            continue;
        }
        f.seek(k);
        let caption = f.caption();
        let Some((_, b)) = boxes
            .iter()
            .find(|(n, _)| caption.contains(&format!("{n}.xfBB")) || caption.contains(&format!("so {n} is skipped")))
        else {
            continue;
        };
        seen += 1;
        let tx = ((b[0] - o_.x) / d.x, (b[2] - o_.x) / d.x);
        let ty = ((b[1] - o_.y) / d.y, (b[3] - o_.y) / d.y);
        let list = f.draw(&style(1280, 720, ThemeName::Light));
        let map = list.scene.as_ref().unwrap();
        // A bar that runs out of the view is cut there.
        let inside = |t: f64| map.area.inset(10.0).contains(map.to_screen(o_ + d * t));
        let len = |t: (f64, f64)| map.to_screen(o_ + d * t.1).distance(map.to_screen(o_ + d * t.0));
        let fits = |l: f32, t: (f64, f64)| {
            if inside(t.0) && inside(t.1) {
                (l - len(t)).abs() < 0.5
            } else {
                l > 10.0 && l <= len(t) + 0.5
            }
        };
        let bars = |want: &dyn Fn(&treestep::render::display::Stroke) -> bool| -> Vec<f32> {
            list.items
                .iter()
                .filter_map(|it| match it {
                    Item::Line { a, b, stroke } if want(stroke) && stroke.width == 3.0 => Some(a.distance(*b)),
                    _ => None,
                })
                .collect()
        };
        let x = bars(&|s| s.color == th.active && s.dash == Dash::Solid);
        let y = bars(&|s| s.color == th.ink && s.dash == Dash::Dashed);
        assert!(
            x.iter().any(|&l| fits(l, tx)),
            "{caption}: x bar {x:?} against {}",
            len(tx)
        );
        assert!(
            y.iter().any(|&l| fits(l, ty)),
            "{caption}: y bar {y:?} against {}",
            len(ty)
        );
        let tin = tx.0.max(ty.0).max(0.0);
        let texts = texts_of(&list);
        assert!(
            texts
                .iter()
                .any(|t| t.starts_with("tin = ") && t.ends_with(&format!("{tin}"))),
            "{caption}: {texts:?}"
        );
        for row in ["x slab", "y slab", "t in the x slab", "t in the y slab"] {
            assert!(texts.contains(&row), "{caption}: legend {row:?}");
        }
    }
    assert_eq!(seen, 3, "a test of each box");
}

/// The circle-against-box table counts, in every frame of both bound
/// lessons, what the trace has done so far in the lesson's own column, and
/// in the other what that bound would have done on the same objects:
/// worked out here from the trace's steps, the bounds' circles and boxes,
/// and the ray, with the objects' polygons crossed independently.
#[test]
fn the_bound_table_counts_both_bounds_as_the_trace_does() {
    use treestep::aabb::{AabbStep, Bound};
    for name in ["aabb-bounding-circles", "aabb-bounding-boxes"] {
        let (_, l, o) = shipped().into_iter().find(|(n, _, _)| n == name).unwrap();
        let run = o.get::<treestep::run::AabbRun>().expect("an AABB run");
        let ray = run.ray;
        let own = run.scene.bound;
        let crosses = |poly: &[DVec2]| {
            (0..poly.len()).any(|i| {
                let s = Segment::new(poly[i], poly[(i + 1) % poly.len()]);
                let (e, w) = (s.b - s.a, s.a - ray.origin);
                let den = ray.dir.perp_dot(e);
                den != 0.0 && {
                    let (t, u) = (w.perp_dot(e) / den, w.perp_dot(ray.dir) / den);
                    t > 0.0 && (0.0..=1.0).contains(&u)
                }
            })
        };
        let treestep::lesson::Scene::Aabb(a) = &l.scene else {
            panic!()
        };
        let treestep::lesson::Tree::Shapes { shapes, .. } = &a.tree else {
            panic!()
        };
        let object_hit: Vec<bool> = shapes
            .0
            .iter()
            .map(|s| {
                let m = s.transform.affine();
                crosses(
                    &s.polygon
                        .points()
                        .iter()
                        .map(|&p| m.transform_point2(p))
                        .collect::<Vec<_>>(),
                )
            })
            .collect();
        let bound_hit = |i: usize, b: Bound| {
            let sb = &run.bounds[i];
            match b {
                Bound::Circle => {
                    let c = sb.circle;
                    let t = ((c.center - ray.origin).dot(ray.dir) / ray.dir.length_squared()).max(0.0);
                    (ray.at(t) - c.center).length() <= c.radius
                }
                _ => crosses(&sb.bx.corners()) || sb.bx.contains(ray.origin),
            }
        };
        assert!(
            (0..shapes.0.len())
                .filter(|&i| bound_hit(i, own) && !object_hit[i])
                .count()
                >= 2,
            "{name} shows false positives"
        );
        let mut f = Frames::new(&l, &o);
        for k in 1..f.len() {
            f.seek(k);
            let list = f.draw(&style(1280, 720, ThemeName::Light));
            let row = |label: &str| -> Vec<String> {
                let at = list
                    .items
                    .iter()
                    .find_map(|it| match it {
                        Item::Text(t) if t.text == label => Some(t.pos),
                        _ => None,
                    })
                    .unwrap_or_else(|| panic!("{name} frame {k}: no row {label:?}"));
                let mut cells: Vec<(f32, String)> = list
                    .items
                    .iter()
                    .filter_map(|it| match it {
                        Item::Text(t) if (t.pos.y - at.y).abs() < 0.5 && t.pos.x > at.x => {
                            Some((t.pos.x, t.text.clone()))
                        }
                        _ => None,
                    })
                    .collect();
                cells.sort_by(|a, b| a.0.total_cmp(&b.0));
                cells.into_iter().map(|c| c.1).collect()
            };
            let steps = &run.query[..k];
            let tested = steps.iter().filter(|s| matches!(s, AabbStep::TestBound { .. })).count();
            // Objects whose whole turn is done: at a bound's own test, its
            // object's test is still to come.
            let done = match steps.last() {
                Some(AabbStep::TestBound { .. }) => tested - 1,
                _ => tested,
            };
            let mut want = vec![
                vec!["0".to_string(), tested.to_string(), tested.to_string()],
                vec![tested.to_string()],
                vec!["-".to_string()],
            ];
            for b in [Bound::Circle, Bound::Box] {
                let hits = (0..done).filter(|&i| bound_hit(i, b)).count();
                let fps = (0..done).filter(|&i| bound_hit(i, b) && !object_hit[i]).count();
                if b == own {
                    let shape_tests = steps.iter().filter(|s| matches!(s, AabbStep::TestShape { .. })).count();
                    let misses = steps
                        .iter()
                        .filter(|s| matches!(s, AabbStep::TestShape { t: None, .. }))
                        .count();
                    assert_eq!(
                        (hits, fps),
                        (shape_tests, misses),
                        "{name} frame {k}: the trace's own counts"
                    );
                }
                want[1].push(hits.to_string());
                want[2].push(fps.to_string());
            }
            for (label, w) in ["bound tests", "object tests", "false positives"].iter().zip(&want) {
                assert_eq!(&row(label), w, "{name} frame {}: {label}", k + 1);
            }
        }
    }
}

/// Every frame of the collide lesson draws the world boxes of the pair its
/// step is about (A solid, B dashed), exactly where the trace's world
/// boxes map, and lists as colliding the pairs whose shape test has hit so
/// far, in order.
#[test]
fn collide_frames_draw_the_pair_and_list_the_pairs_found() {
    use treestep::aabb::AabbStep;
    use treestep::render::display::Dash;
    let th = ThemeName::Light.theme();
    let (_, l, o) = shipped()
        .into_iter()
        .find(|(n, _, _)| n == "aabb-collide-pairs")
        .unwrap();
    let run = o.get::<treestep::run::CollideRun>().expect("a collide run");
    assert!(run.pairs.len() >= 3 && run.stats.shape_pair_tests < run.brute_force_pair_tests());
    let mut f = Frames::new(&l, &o);
    for k in 1..f.len() {
        f.seek(k);
        let list = f.draw(&style(1280, 720, ThemeName::Light));
        let map = list.scene.as_ref().unwrap();
        let step = run.query[k - 1];
        let (a, b) = match step {
            AabbStep::PushPair { a, b, .. }
            | AabbStep::PopPair { a, b, .. }
            | AabbStep::TestPairBox { a, b, .. }
            | AabbStep::TestPairShapes { a, b, .. } => (a, b),
            _ => panic!("a pair step"),
        };
        let drawn = |id: treestep::aabb::NodeId, col, dash| {
            let want: Vec<_> = run.boxes[id.0 as usize]
                .corners()
                .iter()
                .map(|&p| map.to_screen(p))
                .collect();
            list.items.iter().any(|it| {
                matches!(it, Item::Polyline { points, stroke, .. }
                    if stroke.color == col && stroke.dash == dash
                        && points.len() == 4 && points.iter().zip(&want).all(|(p, q)| (*p - *q).length() < 0.01))
            })
        };
        assert!(drawn(a, th.active, Dash::Solid), "frame {}: A's box", k + 1);
        if a != b {
            assert!(drawn(b, th.current, Dash::Dashed), "frame {}: B's box", k + 1);
        }
        let found: Vec<String> = run.query[..k]
            .iter()
            .filter_map(|s| match *s {
                AabbStep::TestPairShapes { a, b, hit: true, .. } => {
                    Some(format!("{}|{}", run.tree.name(a), run.tree.name(b)))
                }
                _ => None,
            })
            .collect();
        let texts = texts_of(&list);
        for (i, p) in found.iter().enumerate() {
            let at = texts
                .iter()
                .position(|t| t == p)
                .unwrap_or_else(|| panic!("frame {}: {p} listed", k + 1));
            if i > 0 {
                let before = texts.iter().position(|t| *t == found[i - 1]).unwrap();
                assert!(before < at, "in order");
            }
        }
    }
}

/// The camera lesson's image panel: after k pixels, k bars, each as tall as
/// its pixel's tests in proportion (the current one in the step's colour),
/// and a strip cell in the colour of what each seeing pixel sees.
#[test]
fn the_camera_image_draws_a_bar_and_a_cell_per_pixel() {
    use treestep::aabb::AabbStep;
    let th = ThemeName::Light.theme();
    let (_, l, o) = shipped().into_iter().find(|(n, _, _)| n == "aabb-camera").unwrap();
    let run = o.get::<treestep::run::CameraRun>().expect("a camera run");
    let tests: Vec<(u32, bool)> = run
        .query
        .iter()
        .map(|s| match *s {
            AabbStep::Pixel {
                box_tests,
                shape_tests,
                bound_tests,
                hit,
                ..
            } => (box_tests + shape_tests + bound_tests, hit.is_some()),
            _ => panic!("a pixel step"),
        })
        .collect();
    assert!(
        tests.iter().any(|t| t.0 == 1) && tests.iter().any(|t| t.0 > 10),
        "cheap and dear pixels"
    );
    let mut f = Frames::new(&l, &o);
    for k in 1..f.len() {
        f.seek(k);
        let list = f.draw(&style(1280, 720, ThemeName::Light));
        // The image panel's left edge: its title's.
        let panel_x = list
            .items
            .iter()
            .find_map(|it| match it {
                Item::Text(t) if t.text.starts_with("Image: a pixel per ray") => Some(t.pos.x - 10.0),
                _ => None,
            })
            .expect("the image panel");
        let rects = |pick: &dyn Fn(treestep::render::display::Rgba) -> bool| -> Vec<treestep::render::display::Rect> {
            list.items
                .iter()
                .filter_map(|it| match it {
                    Item::Rect {
                        rect,
                        fill: Some(c),
                        stroke: None,
                    } if rect.min.x > panel_x && pick(*c) => Some(*rect),
                    _ => None,
                })
                .collect()
        };
        let mut bars = rects(&|c| c == th.ink || c == th.current);
        bars.sort_by(|a, b| a.min.x.total_cmp(&b.min.x));
        assert_eq!(bars.len(), k, "frame {}: a bar per pixel", k + 1);
        let per_test = bars[0].height() / tests[0].0 as f32;
        for (b, t) in bars.iter().zip(&tests) {
            assert!(
                (b.height() - per_test * t.0 as f32).abs() < 0.01,
                "frame {}: heights in proportion",
                k + 1
            );
        }
        let cells = rects(&|c| th.cycle.contains(&c));
        let seeing = tests[..k].iter().filter(|t| t.1).count();
        assert_eq!(cells.len(), seeing, "frame {}: a cell per seeing pixel", k + 1);
    }
}

/// A lesson's `show_steps` gives a frame only to the steps it names (and
/// the scene and the last step): each shown frame is the same picture, bar
/// its counter, as the frame of that step with every step shown, and
/// stepping back and forth lands on the same frames.
#[test]
fn show_steps_keeps_only_the_frames_of_the_steps_it_names() {
    let (_, mut l, o) = shipped().into_iter().find(|(n, _, _)| n == "quadtree-image").unwrap();
    let mut every = Frames::new(&l, &o);
    l.show_steps = vec!["split".into()];
    let mut some = Frames::new(&l, &o);
    let splits = (1..every.len()).filter(|&f| every.op_at(f) == Some("split")).count();
    let last_is_split = every.op_at(every.len() - 1) == Some("split");
    assert_eq!(some.len(), 1 + splits + usize::from(!last_is_split));
    let (b, q) = some.phase_lengths();
    assert_eq!(b + q + 1, some.len());
    let strip = |list: DisplayList| -> Vec<Item> {
        list.items
            .into_iter()
            .filter(|it| !matches!(it, Item::Text(t) if t.text.contains(" · frame ")))
            .collect()
    };
    let mut source = 0;
    for k in 0..some.len() {
        some.seek(k);
        assert_eq!(some.frame(), k);
        let op = some.op_at(k);
        if k > 0 && k + 1 < some.len() {
            assert_eq!(op, Some("split"), "frame {}", k + 1);
        }
        // The matching frame with every step shown.
        source = if k == 0 {
            0
        } else if k + 1 == some.len() {
            every.len() - 1
        } else {
            (source + 1..every.len())
                .find(|&f| every.op_at(f) == Some("split"))
                .unwrap()
        };
        every.seek(source);
        assert_eq!(some.caption(), every.caption(), "frame {}", k + 1);
        let st = style(640, 360, ThemeName::Light);
        assert_eq!(
            strip(some.draw(&st)),
            strip(every.draw(&st)),
            "frame {} is source frame {}",
            k + 1,
            source + 1
        );
    }
    // Back and forth lands on the same frame.
    some.seek(5);
    let five = some.caption();
    some.seek(some.len() - 1);
    some.seek(5);
    assert_eq!(some.caption(), five);
}
