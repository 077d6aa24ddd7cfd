//! The sandbox, driven through AccessKit with egui_kittest (no GPU, no
//! window): it opens on the default lesson, keys move the step, dragging the
//! eye across a splitter changes the painter's order, a segment can be added
//! and undone, and a bad file shows its error without losing anything.

mod common;

use egui_kittest::kittest::Queryable;
use egui_kittest::Harness;
use treestep::app::state::Command;
use treestep::app::TreestepApp;
use treestep::bsp::FragId;
use treestep::lesson::Scene;
use treestep::run::BspRun;

fn harness() -> Harness<'static, TreestepApp> {
    let mut h = Harness::builder()
        .with_size(egui::vec2(1400.0, 860.0))
        .build_eframe(|_cc| TreestepApp::new(None));
    h.run();
    h
}

/// A window tall enough that the whole side panel is on the screen (its
/// Theme and View rows are below the fold at 860).
fn tall_harness() -> Harness<'static, TreestepApp> {
    let mut h = Harness::builder()
        .with_size(egui::vec2(1400.0, 1300.0))
        .build_eframe(|_cc| TreestepApp::new(None));
    h.run();
    h
}

fn order(app: &TreestepApp) -> Vec<String> {
    let run = app.session.outcome().get::<BspRun>().expect("a BSP lesson");
    let (tree, order) = (&run.tree, &run.order);
    order.iter().map(|&f: &FragId| tree.frag(f).name.clone()).collect()
}

/// Where a world point is on the screen, from the frame last drawn.
fn screen(app: &TreestepApp, p: glam::DVec2) -> egui::Pos2 {
    let (list, origin) = app.last_frame().expect("a frame was drawn");
    let s = list.scene.expect("the scene has a map").to_screen(p);
    *origin + egui::vec2(s.x, s.y)
}

/// The number of segments in the session's BSP scene.
fn segments(h: &Harness<TreestepApp>) -> usize {
    match &h.state().session.lesson().scene {
        Scene::Bsp(b) => b.segments.0.len(),
        _ => 0,
    }
}

/// Draws a new segment from (6.5, 1.5) to (8.5, 2.0) with the Add tool;
/// returns where its second end is on the screen.
fn draw_a_segment(h: &mut Harness<'static, TreestepApp>) -> egui::Pos2 {
    h.get_by_label("Add").click();
    h.run();
    let a = screen(h.state(), glam::DVec2::new(6.5, 1.5));
    let b = screen(h.state(), glam::DVec2::new(8.5, 2.0));
    drag(h, a, b);
    b
}

fn drag(h: &mut Harness<'static, TreestepApp>, from: egui::Pos2, to: egui::Pos2) {
    h.hover_at(from);
    h.run();
    h.drag_at(from);
    h.run();
    for k in 1..=8 {
        let t = k as f32 / 8.0;
        h.hover_at(from + (to - from) * t);
        h.run();
    }
    h.drop_at(to);
    h.run();
}

#[test]
fn opens_on_the_default_lesson() {
    let h = harness();
    assert_eq!(h.state().session.source(), treestep::lessons::DEFAULT);
    h.get_by_label("BSP visibility traversal: nearest first");
    h.get_by_label("Play");
    assert_eq!(h.state().session.player().frame(), 0);
}

/// Presses that come faster than the window repaints are each one step:
/// 40 Right presses queued before one repaint move 40 frames, and the order
/// of mixed presses is kept.
#[test]
fn no_key_press_is_lost_however_fast_they_come() {
    // All in one frame's input, as a slow repaint receives them (kittest's
    // own key_press gives each press a frame of its own).
    let press = |key| egui::Event::Key {
        key,
        physical_key: None,
        pressed: true,
        repeat: false,
        modifiers: egui::Modifiers::NONE,
    };
    let mut h = harness();
    h.input_mut()
        .events
        .extend((0..40).map(|_| press(egui::Key::ArrowRight)));
    h.run();
    assert_eq!(h.state().session.player().frame(), 40);
    let mixed = [
        egui::Key::ArrowLeft,
        egui::Key::ArrowLeft,
        egui::Key::ArrowRight,
        egui::Key::ArrowLeft,
    ];
    h.input_mut().events.extend(mixed.map(press));
    h.run();
    assert_eq!(h.state().session.player().frame(), 38);
}

/// The theme chosen applies to the whole window, the side panel and the
/// bottom bar too, not only the canvas.
#[test]
fn the_light_theme_applies_to_the_whole_window() {
    let mut h = tall_harness();
    h.get_by_label("Light").click();
    h.run();
    assert!(!h.ctx.global_style().visuals.dark_mode);
    assert_eq!(h.ctx.theme(), egui::Theme::Light);
    h.get_by_label("Dark").click();
    h.run();
    assert_eq!(h.ctx.theme(), egui::Theme::Dark);
    assert!(h.ctx.global_style().visuals.dark_mode);
}

#[test]
fn keys_move_the_step() {
    let mut h = harness();
    h.key_press(egui::Key::ArrowRight);
    h.run();
    h.key_press(egui::Key::ArrowRight);
    h.run();
    assert_eq!(h.state().session.player().frame(), 2);
    h.key_press(egui::Key::ArrowLeft);
    h.run();
    assert_eq!(h.state().session.player().frame(), 1);
    h.key_press(egui::Key::Space);
    h.run_steps(2);
    assert!(h.state().session.player().is_playing());
    h.key_press(egui::Key::Space);
    h.run();
    assert!(!h.state().session.player().is_playing());
    h.key_press(egui::Key::End);
    h.run();
    let p = &h.state().session.player();
    assert_eq!(p.frame() + 1, p.frames());
    h.key_press(egui::Key::Home);
    h.run();
    assert_eq!(h.state().session.player().frame(), 0);
    // Buttons do the same.
    h.get_by_label("Forward >").click();
    h.run();
    assert_eq!(h.state().session.player().frame(), 1);
}

#[test]
fn shortcuts_do_not_fire_while_typing() {
    let mut h = harness();
    h.get_by_label("File").click();
    h.run();
    h.get_by_label("File").type_text("x y");
    h.run();
    h.key_press(egui::Key::ArrowRight);
    h.run();
    assert_eq!(h.state().session.player().frame(), 0);
    assert!(!h.state().session.player().is_playing());
}

#[test]
fn dragging_the_eye_across_a_splitter_changes_the_order() {
    let mut h = harness();
    let before = order(h.state());
    let Scene::Bsp(b) = &h.state().session.lesson().scene else {
        panic!()
    };
    let eye = b.eye.0;
    // The eye is below A's line (y = 5); take it above, to (6, 9).
    assert!(eye.y < 5.0);
    let from = screen(h.state(), eye);
    let to = screen(h.state(), glam::DVec2::new(6.0, 9.0));
    drag(&mut h, from, to);
    let Scene::Bsp(b) = &h.state().session.lesson().scene else {
        panic!()
    };
    assert!(b.eye.0.y > 5.0, "the eye moved: {:?}", b.eye.0);
    let after = order(h.state());
    assert_ne!(before, after, "the painter's order changes");
    // One drag is one undo step.
    h.get_by_label("Undo").click();
    h.run();
    assert_eq!(order(h.state()), before);
}

#[test]
fn a_dragged_handle_stays_under_the_pointer_as_the_scene_grows() {
    let mut h = harness();
    let Scene::Bsp(b) = &h.state().session.lesson().scene else {
        panic!()
    };
    let from = screen(h.state(), b.eye.0);
    // Near the far corner of the scene view: beyond the segments, so the
    // scene's bounds grow as the eye goes there, and a view fitted to them
    // would slide under the pointer.
    let (list, origin) = h.state().last_frame().unwrap();
    let m = list.scene.unwrap();
    let corner = treestep::render::display::Pt::new(m.area.max.x - 12.0, m.area.min.y + 12.0);
    let want = m.to_world(corner);
    let to = *origin + egui::vec2(corner.x, corner.y);
    drag(&mut h, from, to);
    let Scene::Bsp(b) = &h.state().session.lesson().scene else {
        panic!()
    };
    assert!(
        (b.eye.0 - want).length() < 1e-6 * want.length().max(1.0),
        "the eye is at {:?}, the pointer at {want:?}",
        b.eye.0
    );
}

#[test]
fn adding_a_segment_and_undoing_it() {
    let mut h = harness();
    assert_eq!(segments(&h), 7);
    draw_a_segment(&mut h);
    assert_eq!(segments(&h), 8, "{:?}", h.state().session.error());
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run();
    assert_eq!(segments(&h), 7);
    h.get_by_label("Redo").click();
    h.run();
    assert_eq!(segments(&h), 8);
}

/// The crash of the architecture issue: Ctrl+Z while holding the end of a
/// segment just drawn removed that segment, and the next move indexed past
/// the end of the list. Undo now ends the drag, which holds its handle by
/// the segment's name, not by its index.
#[test]
fn undo_while_dragging_a_new_segments_end_ends_the_drag() {
    let mut h = harness();
    let b = draw_a_segment(&mut h);
    assert_eq!(segments(&h), 8);
    // Grab the new segment's end and hold it.
    h.hover_at(b);
    h.run();
    h.drag_at(b);
    h.run();
    h.hover_at(b + egui::vec2(0.0, 1.0));
    h.run();
    assert!(h.state().session.dragging(), "the end is held");
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run();
    assert!(!h.state().session.dragging(), "undo ends the drag");
    for k in 1..=6 {
        h.hover_at(b + egui::vec2(10.0 * k as f32, 8.0 * k as f32));
        h.run();
    }
    h.drop_at(b + egui::vec2(70.0, 50.0));
    h.run();
    // The undo took back the tiny move of the held end; the segment stays,
    // where it was drawn, and the moves after the undo changed nothing.
    assert_eq!(segments(&h), 8);
    let Scene::Bsp(s) = &h.state().session.lesson().scene else {
        unreachable!()
    };
    let end = s.segments.0[7].b.0;
    assert!((end - glam::DVec2::new(8.5, 2.0)).length() < 0.05, "{end}");
    // A second undo removes the segment itself.
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run();
    assert_eq!(segments(&h), 7);
}

/// The same in the Move tool with the end pressed but not yet moved: the
/// undo removes the segment under the pointer, and moving on must not touch
/// anything.
#[test]
fn undo_before_a_held_end_moves_removes_the_segment_and_the_drag() {
    let mut h = harness();
    let b = draw_a_segment(&mut h);
    let before_draw = {
        let mut l = h.state().session.lesson().clone();
        if let Scene::Bsp(s) = &mut l.scene {
            s.segments.make_mut().pop();
        }
        l
    };
    h.get_by_label("Move").click();
    h.run();
    h.hover_at(b);
    h.run();
    h.drag_at(b);
    h.run();
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run();
    assert_eq!(segments(&h), 7);
    for k in 1..=6 {
        h.hover_at(b + egui::vec2(10.0 * k as f32, 8.0 * k as f32));
        h.run();
    }
    h.drop_at(b + egui::vec2(70.0, 50.0));
    h.run();
    assert_eq!(segments(&h), 7);
    assert_eq!(h.state().session.lesson(), &before_draw, "nothing else moved");
}

#[test]
fn a_bad_file_shows_its_error_and_keeps_the_scene() {
    let dir = common::Scratch::new("app");
    let bad = dir.join("bad.json");
    std::fs::write(
        &bad,
        "{\n  \"title\": \"x\",\n  \"kind\": \"bsp\",\n  \"segments\": [\n",
    )
    .unwrap();
    let mut h = harness();
    h.get_by_label("File").click();
    h.run();
    h.get_by_label("File").type_text(bad.to_str().unwrap());
    h.run();
    h.get_by_label("Open").click();
    h.run();
    let err = h
        .state()
        .session
        .error()
        .map(str::to_string)
        .expect("an error is shown");
    assert!(err.contains("bad.json:"), "{err}");
    h.get_by_label_contains("bad.json:");
    assert_eq!(
        h.state().session.source(),
        treestep::lessons::DEFAULT,
        "the lesson is kept"
    );
}

#[test]
fn every_shipped_lesson_opens_from_the_list() {
    let mut h = harness();
    for (name, _) in treestep::lessons::BUILTIN {
        h.get_by_label(name).click();
        h.run();
        assert_eq!(h.state().session.source(), *name);
        assert!(h.state().session.error().is_none());
        assert!(h.state().last_frame().is_some());
    }
}

#[test]
fn predict_mode_scores_the_next_pop() {
    let mut h = harness();
    h.get_by_label("Predict mode").click();
    h.run();
    let (frame, want) = h.state().session.next_event().expect("a pop is ahead");
    h.state_mut().session.apply(Command::PredictClick(want));
    assert_eq!(h.state().session.score().right, 1);
    assert_eq!(h.state().session.player().frame(), frame);
    let (_, want2) = h.state().session.next_event().unwrap();
    h.state_mut().session.apply(Command::PredictClick(want2 ^ 1));
    assert_eq!(h.state().session.score().tried, 2);
    assert_eq!(h.state().session.score().right, 1);
}

/// The question fits the structure's step, a wrong answer names both
/// items, and the end says the score.
#[test]
fn predict_mode_asks_what_the_step_does_and_ends_with_the_score() {
    use treestep::app::state::{Session, Verdict};
    let ask = |name: &str| {
        let l = treestep::lesson::parse(treestep::lessons::builtin(name).unwrap(), name).unwrap();
        let o = treestep::run::run(&l);
        let mut s = Session::from_run(name.into(), l, o);
        s.apply(Command::SetPredict(true));
        s
    };
    for (name, build, query) in [
        (
            "bsp-painter",
            "Which segment is the next splitter?",
            "Which node is popped next?",
        ),
        (
            "aabb-tree-ray",
            "Which node's box is fitted next?",
            "Which box is tested next?",
        ),
        (
            "quadtree-nearest",
            "Which cell becomes the next leaf?",
            "Which cell or point is dequeued next?",
        ),
        (
            "grid-ray-walk",
            "Which cell does the ray enter next?",
            "Which cell does the ray enter next?",
        ),
    ] {
        let mut s = ask(name);
        assert_eq!(s.question(), Some(build), "{name}");
        s.apply(Command::Seek(s.frames().phase_lengths().0 + 1));
        assert_eq!(s.question(), Some(query), "{name}");
    }
    let mut s = ask("bsp-painter");
    s.apply(Command::Seek(s.frames().phase_lengths().0 + 1));
    let (_, want) = s.next_event().unwrap();
    let other = (0..64)
        .find(|&c| c != want && s.frames().item_name(c) != s.frames().item_name(want))
        .unwrap();
    let (picked, answer) = (s.frames().item_name(other), s.frames().item_name(want));
    s.apply(Command::PredictClick(other));
    match s.verdict() {
        Some(Verdict::Wrong(m, code)) => {
            assert!(
                m.starts_with(&format!("You picked {picked}; the answer was {answer}.")),
                "{m}"
            );
            assert_eq!(*code, other, "the pick is kept, to be marked");
            assert_eq!(s.frames().current_item(), Some(want), "the answer is the current item");
        }
        v => panic!("{v:?}"),
    }
    // Right to the end.
    while let Some((_, want)) = s.next_event() {
        s.apply(Command::PredictClick(want));
    }
    let sc = s.score();
    assert_eq!(sc.right + 1, sc.tried);
    assert_eq!(s.question(), None);
    s.apply(Command::PredictClick(0));
    assert_eq!(s.verdict(), Some(&Verdict::Done));
    assert_eq!(s.score(), sc, "a click after the end is not scored");
}

/// The camera lesson asks what the next pixel sees: the answer is the shape
/// its ray hits first, or the background, and both can be clicked in the
/// frame the student sees.
#[test]
fn camera_predictions_are_the_shapes_and_the_background() {
    use treestep::app::state::{Session, Verdict};
    use treestep::render::{display::Pt, theme::ThemeName, Style};
    let name = "aabb-camera";
    let l = treestep::lesson::parse(treestep::lessons::builtin(name).unwrap(), name).unwrap();
    let o = treestep::run::run(&l);
    let mut s = Session::from_run(name.into(), l, o);
    s.apply(Command::SetPredict(true));
    let (mut shapes, mut misses, mut k) = (0, 0, 0u32);
    while let Some((_, want)) = s.next_event() {
        let list = s.frames().draw(&Style::slide(1280, 800, ThemeName::Light));
        let name_of = |c: u32| s.frames().item_name(c);
        // Where a click lands on each target: a grid over the canvas.
        let clicks: Vec<u32> = (0..64 * 40)
            .filter_map(|n| list.target_at(Pt::new((n % 64) as f32 * 20.0 + 10.0, (n / 64) as f32 * 20.0 + 10.0)))
            .collect();
        assert!(clicks.contains(&want), "the answer {} cannot be clicked", name_of(want));
        let background = *clicks
            .iter()
            .find(|&&c| name_of(c) == "the background")
            .expect("the background can be clicked");
        if want == background {
            misses += 1;
        } else {
            shapes += 1;
        }
        // Every other answer right; the rest wrong, naming both.
        let pick = if k % 2 == 0 {
            want
        } else if want == background {
            *clicks.iter().find(|&&c| c != want).unwrap()
        } else {
            background
        };
        let (picked, answer) = (name_of(pick), name_of(want));
        s.apply(Command::PredictClick(pick));
        match s.verdict() {
            Some(Verdict::Right(_)) => assert_eq!(pick, want),
            Some(Verdict::Wrong(m, _)) => {
                assert_ne!(pick, want);
                assert!(
                    m.starts_with(&format!("You picked {picked}; the answer was {answer}.")),
                    "{m}"
                );
            }
            v => panic!("{v:?}"),
        }
        k += 1;
    }
    assert!(
        shapes > 0 && misses > 0,
        "the pixels see {shapes} shapes and {misses} backgrounds"
    );
    assert_eq!(s.score().right, k.div_ceil(2));
    assert_eq!(s.question(), None);
}

#[test]
fn jumping_to_the_traversal_skips_the_build() {
    let mut h = harness();
    h.get_by_label("Traversal").click();
    h.run();
    assert!(h.state().session.in_query());
    let f = h.state().session.player().frame();
    h.key_press(egui::Key::ArrowLeft);
    h.run();
    assert!(
        !h.state().session.in_query(),
        "the frame before is the end of the build"
    );
    assert_eq!(h.state().session.player().frame(), f - 1);
}

#[test]
fn edits_are_autosaved_and_come_back() {
    let dir = common::Scratch::new("autosave");
    let path = dir.join("autosave.json");
    let mut app = TreestepApp::new(Some(path.clone()));
    app.session.apply(Command::OpenBuiltin("quadtree-range".into()));
    let before = app.session.lesson().clone();
    app.session.apply(Command::AddAt(glam::DVec2::new(1.0, 1.0), 10.0));
    assert_ne!(app.session.lesson(), &before, "the point was added");
    app.session.apply(Command::Seek(5));
    app.session.save_now();
    let edited = app.session.lesson().clone();
    drop(app);
    let back = TreestepApp::new(Some(path.clone()));
    assert_eq!(back.session.source(), "quadtree-range");
    assert_eq!(back.session.lesson(), &edited, "the edit survives a restart");
    assert_eq!(back.session.player().frame(), 5);
    // A damaged autosave falls back to the default lesson.
    std::fs::write(&path, "{ not json").unwrap();
    let fresh = TreestepApp::new(Some(path));
    assert_eq!(fresh.session.source(), treestep::lessons::DEFAULT);
}

/// The files beside the autosave whose names start with `prefix`.
fn beside(dir: &std::path::Path, prefix: &str) -> Vec<std::path::PathBuf> {
    let mut v: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .filter(|e| e.file_name().to_string_lossy().starts_with(prefix))
        .map(|e| e.path())
        .collect();
    v.sort();
    v
}

/// An autosave the app cannot restore is never dropped: a truncated one is
/// moved aside and the window says why and where, and the next edit's
/// save does not touch it (issue 32, item 3).
#[test]
fn an_unreadable_autosave_is_kept_aside_and_named() {
    let dir = common::Scratch::new("autosave-broken");
    let path = dir.join("autosave.json");
    let mut app = TreestepApp::new(Some(path.clone()));
    app.session.apply(Command::OpenBuiltin("quadtree-range".into()));
    app.session.apply(Command::AddAt(glam::DVec2::new(1.0, 1.0), 10.0));
    let whole = std::fs::read(&path).unwrap();
    drop(app);
    std::fs::write(&path, &whole[..whole.len() / 2]).unwrap();
    let mut back = TreestepApp::new(Some(path.clone()));
    assert_eq!(back.session.source(), treestep::lessons::DEFAULT);
    let kept = beside(&dir, "autosave.json.broken-");
    assert_eq!(kept.len(), 1, "{kept:?}");
    assert_eq!(
        std::fs::read(&kept[0]).unwrap(),
        &whole[..whole.len() / 2],
        "kept whole"
    );
    let said = back.session.error().expect("the window says so").to_string();
    assert!(
        said.contains(&kept[0].display().to_string()) && said.contains("not a whole autosave"),
        "{said}"
    );
    // The first edit saves the new session; the kept one stays.
    back.session.apply(Command::AddSegment(
        glam::DVec2::new(1.0, 1.0),
        glam::DVec2::new(2.0, 3.0),
    ));
    assert!(path.exists());
    assert_eq!(std::fs::read(&kept[0]).unwrap(), &whole[..whole.len() / 2]);
}

/// `--max-steps` applies to the restore as to a file; a scene over the
/// budget is kept aside with the refusal a file gets, and `treestep
/// --max-steps N open` (here `check`, the same loader) takes the kept file.
#[test]
fn an_autosave_over_the_budget_is_refused_as_a_file_is_and_kept() {
    use treestep::run::Budget;
    let dir = common::Scratch::new("autosave-budget");
    let path = dir.join("autosave.json");
    let mut app = TreestepApp::new(Some(path.clone()));
    app.session.apply(Command::OpenBuiltin("bsp-least-splits".into()));
    app.session.apply(Command::AddSegment(
        glam::DVec2::new(1.0, 1.0),
        glam::DVec2::new(2.0, 3.0),
    ));
    let edited = app.session.lesson().clone();
    let steps = app.session.outcome().step_count();
    let saved = std::fs::read(&path).unwrap();
    drop(app);
    // Within a budget that is large enough, it comes back.
    let back = TreestepApp::with_budget(Some(path.clone()), Budget { max_steps: steps });
    assert_eq!(back.session.lesson(), &edited);
    assert!(back.session.error().is_none());
    drop(back);
    // Under a smaller one, it is set aside, whole, and the refusal named.
    let small = TreestepApp::with_budget(Some(path.clone()), Budget { max_steps: steps / 2 });
    assert_eq!(small.session.source(), treestep::lessons::DEFAULT);
    let kept = beside(&dir, "autosave.json.over-budget-");
    assert_eq!(kept.len(), 1, "{kept:?}");
    assert_eq!(std::fs::read(&kept[0]).unwrap(), saved);
    let said = small.session.error().unwrap();
    assert!(
        said.contains("bsp-least-splits: field `")
            && said.contains("--max-steps")
            && said.contains(&kept[0].display().to_string()),
        "{said}"
    );
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_treestep"))
        .args(["--max-steps", &steps.to_string(), "check"])
        .arg(&kept[0])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
}

#[test]
fn without_a_display_the_app_points_to_export() {
    // Bare `treestep` and `treestep open` say the same, with the same code.
    let mut said = Vec::new();
    for args in [&[][..], &["open", "bsp-painter"][..]] {
        let home = common::Scratch::new("nodisplay");
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_treestep"))
            .args(args)
            .env_remove("DISPLAY")
            .env_remove("WAYLAND_DISPLAY")
            .env("XDG_DATA_HOME", &*home)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr).into_owned();
        assert!(err.contains("treestep export"), "{err}");
        assert!(!err.contains("panicked"), "{err}");
        assert_eq!(err.lines().count(), 1, "one line: {err}");
        said.push(err);
    }
    assert_eq!(said[0], said[1]);
}

#[test]
fn the_panels_resize_by_dragging_their_gaps() {
    let mut h = harness();
    let before = h.state().split;
    let (list, origin) = h.state().last_frame().unwrap().clone();
    let (lay, s) =
        treestep::render::layout::Layout::with_split(list.width, list.height, before, treestep::app::CANVAS_MIN_SCALE);
    let gap = origin + egui::vec2((lay.scene.max.x + 6.0) * s, lay.scene.center().y * s);
    drag(&mut h, gap, gap + egui::vec2(-120.0, 0.0));
    let after = h.state().split;
    assert!(after.scene < before.scene - 0.05, "{before:?} -> {after:?}");
    // The scene was not edited by the drag.
    assert!(!h.state().session.can_undo());
}

/// A file dialog that answers at once was never shown (Xvfb has none): the
/// app says so and points to the path field; a slower answer is a cancel.
#[test]
fn browse_without_a_file_dialog_says_so() {
    use std::time::Duration;
    let said = treestep::app::platform::no_dialog(Duration::from_millis(3), "Open").expect("a note");
    assert!(said.contains("File field") && said.contains("Open"), "{said}");
    assert_eq!(treestep::app::platform::no_dialog(Duration::from_secs(2), "Open"), None);
}

/// The lesson list stays where it is whatever the title above it: a long
/// title is cut to one line, not wrapped.
#[test]
fn the_lesson_list_does_not_shift_with_a_long_title() {
    let mut h = harness();
    let top = |h: &Harness<TreestepApp>| h.get_by_label("grid-ray-walk").rect().top();
    let before = top(&h);
    let mut l = h.state().session.lesson().clone();
    l.title = "A very long lesson title that would wrap over two or three lines of the side panel".into();
    h.state_mut().session.apply(Command::SetLesson(Box::new(l)));
    h.run();
    assert_eq!(top(&h), before);
}

/// Undoing an open brings back where the lesson came from too, in the
/// autosave and the lesson list, and that survives a restart.
#[test]
fn undoing_an_open_brings_back_its_source() {
    use treestep::app::state::Session;
    let dir = common::Scratch::new("undo-open");
    let path = dir.join("autosave.json");
    let l = treestep::lesson::parse(treestep::lessons::builtin("bsp-painter").unwrap(), "bsp-painter").unwrap();
    let o = treestep::run::run(&l);
    let mut s = Session::from_run("bsp-painter".into(), l, o);
    s.autosave_to(path.clone());
    s.apply(Command::OpenBuiltin("grid-ray-walk".into()));
    assert_eq!(s.source(), "grid-ray-walk");
    s.apply(Command::Undo);
    assert_eq!(s.source(), "bsp-painter");
    assert_eq!(
        s.lesson().title,
        treestep::lesson::parse(treestep::lessons::builtin("bsp-painter").unwrap(), "x")
            .unwrap()
            .title
    );
    let back = Session::restore_from(&path).expect("the autosave reads back");
    assert_eq!(back.source(), "bsp-painter");
    s.apply(Command::Redo);
    assert_eq!(s.source(), "grid-ray-walk");
    assert_eq!(Session::restore_from(&path).unwrap().source(), "grid-ray-walk");
}

/// The Delete tool takes the element under the click, anywhere on it: here
/// the body of a segment, well away from its ends.
#[test]
fn delete_works_anywhere_on_an_element() {
    let mut h = harness();
    h.get_by_label("Delete").click();
    h.run();
    let (name, on) = match &h.state().session.lesson().scene {
        Scene::Bsp(b) => {
            let s = b.segments.0.iter().find(|s| s.name.0 == "E").expect("segment E");
            (s.name.0.clone(), s.a.0 + (s.b.0 - s.a.0) * 0.4)
        }
        _ => panic!("a BSP lesson"),
    };
    let before = segments(&h);
    let at = screen(h.state(), on);
    h.hover_at(at);
    h.run();
    h.drag_at(at);
    h.run();
    h.drop_at(at);
    h.run();
    assert_eq!(segments(&h), before - 1);
    match &h.state().session.lesson().scene {
        Scene::Bsp(b) => assert!(b.segments.0.iter().all(|s| s.name.0 != name)),
        _ => unreachable!(),
    }
}

/// The timeline jumps from event to event (pops, dequeues, visits), both
/// ways, with buttons and Page Up / Page Down.
#[test]
fn the_timeline_jumps_to_the_next_and_previous_event() {
    let mut h = harness();
    let b = h.state().session.frames().phase_lengths().0;
    h.state_mut().session.apply(Command::Seek(b));
    let first = h.state().session.next_event().expect("an event ahead").0;
    h.state_mut().session.apply(Command::NextEvent);
    assert_eq!(h.state().session.player().frame(), first);
    let second = h.state().session.next_event().unwrap().0;
    h.key_press(egui::Key::PageDown);
    h.run();
    assert_eq!(h.state().session.player().frame(), second);
    h.key_press(egui::Key::PageUp);
    h.run();
    assert_eq!(h.state().session.player().frame(), first);
    h.get_by_label("Event >").click();
    h.run();
    assert_eq!(h.state().session.player().frame(), second);
}

/// From 800×500 to 1920×1080, the timeline and its frame box are never
/// under the side panel.
#[test]
fn the_timeline_is_never_under_the_side_panel() {
    use egui::accesskit::Role;
    for (w, hgt) in [(800.0, 500.0), (1024.0, 640.0), (1280.0, 720.0), (1920.0, 1080.0)] {
        let mut h = Harness::builder()
            .with_size(egui::vec2(w, hgt))
            .build_eframe(|_cc| TreestepApp::new(None));
        h.run();
        let panel_left = h.get_by_label("treestep").rect().left();
        let slider = h.get_by_role_and_label(Role::Slider, "Frame").rect();
        assert!(
            slider.right() <= panel_left,
            "{w}x{hgt}: slider to {} under the panel at {panel_left}",
            slider.right()
        );
        assert!(slider.bottom() <= hgt, "{w}x{hgt}: slider below the window");
        for b in h.get_all_by_role(Role::SpinButton) {
            let r = b.rect();
            if r.top() > hgt - 120.0 {
                assert!(
                    r.right() <= panel_left,
                    "{w}x{hgt}: frame box to {} under the panel at {panel_left}",
                    r.right()
                );
            }
        }
    }
}

/// At every window size from 800×500 to 1920×1080, no canvas text is under
/// 11 px, on every shipped lesson: a window too small for that scrolls the
/// canvas, and the canvas never reaches under the side panel.
#[test]
fn canvas_text_is_never_under_eleven_pixels() {
    use treestep::render::display::Item;
    let sizes = [
        (800.0, 500.0),
        (1024.0, 640.0),
        (1100.0, 900.0),
        (1280.0, 720.0),
        (1920.0, 1080.0),
    ];
    for (w, hgt) in sizes {
        let mut h = Harness::builder()
            .with_size(egui::vec2(w, hgt))
            .build_eframe(|_cc| TreestepApp::new(None));
        for (name, _) in treestep::lessons::BUILTIN {
            h.state_mut()
                .command(treestep::app::state::Command::OpenBuiltin(name.to_string()));
            h.run();
            for cmd in [
                treestep::app::state::Command::Seek(30),
                treestep::app::state::Command::Last,
            ] {
                h.state_mut().command(cmd);
                h.run();
                let (list, _) = h.state().last_frame().expect("a frame was drawn");
                let smallest = list
                    .items
                    .iter()
                    .filter_map(|it| match it {
                        Item::Text(t) => Some(t.size),
                        _ => None,
                    })
                    .fold(f32::MAX, f32::min);
                assert!(
                    smallest >= treestep::app::MIN_CANVAS_TEXT - 1e-3,
                    "{w}x{hgt} {name}: text of {smallest} px: {:?}",
                    list.items
                        .iter()
                        .filter_map(|it| match it {
                            Item::Text(t) if t.size < 11.0 => Some((&t.text, t.size)),
                            _ => None,
                        })
                        .take(5)
                        .collect::<Vec<_>>()
                );
            }
        }
    }
}

/// A small window can give the side panel's room to the canvas: at
/// 1024×640 the canvas then needs no scrolling sideways.
#[test]
fn hiding_the_controls_gives_the_canvas_the_window() {
    let mut h = Harness::builder()
        .with_size(egui::vec2(1024.0, 640.0))
        .build_eframe(|_cc| TreestepApp::new(None));
    h.run();
    let width = |h: &Harness<'_, TreestepApp>| h.state().last_frame().unwrap().0.width;
    let before = width(&h);
    assert!(h.query_by_label("treestep").is_some());
    h.get_by_label("Hide controls").click();
    h.run();
    h.run();
    assert!(h.query_by_label("treestep").is_none(), "the side panel is gone");
    let wide = width(&h);
    assert!(wide > before, "{before} -> {wide}");
    assert!(wide <= 1024, "the canvas fits the window: {wide}");
    h.get_by_label("Show controls").click();
    h.run();
    h.run();
    assert!(h.query_by_label("treestep").is_some());
}

/// An arrow in a lesson's own text (a title, a name) draws in the window as
/// in the slides: Ubuntu Light lacks it, and Hack stands in.
#[test]
fn the_window_has_the_slides_fallback_glyphs() {
    let mut h = harness();
    h.run();
    h.run();
    let font = egui::FontId::proportional(14.0);
    let has = |h: &Harness<'_, TreestepApp>, s: &str| h.ctx.fonts_mut(|f| f.has_glyphs(&font, s));
    assert!(has(&h, "A → B ⇒ C"), "the window draws a box for an arrow");
    for ch in "→⇒←".chars() {
        assert!(treestep::render::text::has_glyph(
            treestep::render::display::Font::Sans,
            ch
        ));
    }
}

/// Typing a path and clicking Save in the same frame (a quick click after
/// the last key) keeps every letter: egui drops the field's focus before it
/// reads that frame's typing.
#[test]
fn save_keeps_a_path_typed_just_before_the_click() {
    let dir = common::Scratch::new("app-save");
    let path = dir.join("my-lesson.json");
    let text = path.to_str().unwrap();
    let (head, tail) = text.split_at(text.len() - 4);
    let mut h = harness();
    h.get_by_label("File").click();
    h.run();
    h.get_by_label("File").type_text(head);
    h.run();
    // The last letters, typed as keys are, and the click on Save arrive in
    // one frame.
    let save = h.get_by_label("Save").rect().center();
    h.hover_at(save);
    h.run();
    let press = |pressed| egui::Event::PointerButton {
        pos: save,
        button: egui::PointerButton::Primary,
        pressed,
        modifiers: Default::default(),
    };
    h.input_mut()
        .events
        .extend([egui::Event::Text(tail.to_string()), press(true), press(false)]);
    h.run();
    h.run();
    assert_eq!(h.state().path, text);
    assert!(path.exists(), "saved under the whole path");
}

/// The intro, which the caption box cuts short for a long one, is shown
/// whole in the side panel, for every shipped lesson.
#[test]
fn every_intro_is_shown_whole() {
    let mut h = harness();
    for (name, json) in treestep::lessons::BUILTIN {
        h.state_mut()
            .command(treestep::app::state::Command::OpenBuiltin(name.to_string()));
        h.run();
        let intro = treestep::lesson::parse(json, name).unwrap().intro;
        if !intro.is_empty() {
            h.get_by_label(intro.as_str());
        }
    }
}

/// What the pointer is on (a list entry, a tree label, a cell) reads whole
/// in a tooltip, however short the canvas had to cut it.
#[test]
fn the_full_name_of_what_is_under_the_pointer_shows_on_hover() {
    let mut h = harness();
    h.state_mut()
        .command(treestep::app::state::Command::OpenBuiltin("quadtree-image".into()));
    h.run();
    h.state_mut().command(treestep::app::state::Command::Last);
    h.run();
    let (at, name) = {
        let app = h.state();
        let (list, origin) = app.last_frame().expect("a frame was drawn");
        let (r, code) = list
            .targets
            .iter()
            .max_by_key(|(_, c)| app.session.frames().item_name(*c).len())
            .expect("targets");
        let c = r.center();
        (*origin + egui::vec2(c.x, c.y), app.session.frames().item_name(*code))
    };
    assert!(name.len() > 8, "{name}");
    h.hover_at(at);
    h.run();
    h.run();
    assert!(h.query_all_by_label(name.as_str()).count() > 0, "no tooltip {name}");
}

/// The texts of the frame last drawn on the canvas.
fn canvas_texts(app: &TreestepApp) -> Vec<(String, f32)> {
    let (list, _) = app.last_frame().expect("a frame was drawn");
    list.items
        .iter()
        .filter_map(|it| match it {
            treestep::render::display::Item::Text(t) => Some((t.text.clone(), t.size)),
            _ => None,
        })
        .collect()
}

/// The View row chooses the canvas's panels and preset, as `--panels` and
/// `--preset` do for exports: a panel unticked leaves the canvas, and the
/// projector draws larger text with the panel that matters.
#[test]
fn the_view_row_chooses_panels_and_the_projector() {
    let mut h = tall_harness();
    let has_tree = |app: &TreestepApp| canvas_texts(app).iter().any(|(t, _)| t.starts_with("BSP tree"));
    assert!(has_tree(h.state()), "the screen preset draws the tree");
    h.get_by_label("tree").click();
    h.run();
    h.run();
    assert!(
        !has_tree(h.state()),
        "unticked, the tree is gone: {:?}",
        h.state().panels
    );
    assert!(
        canvas_texts(h.state())
            .iter()
            .any(|(t, _)| t.starts_with("Pseudo-code")),
        "the code stays"
    );
    let smallest = |app: &TreestepApp| canvas_texts(app).iter().map(|t| t.1).fold(f32::MAX, f32::min);
    let screen = smallest(h.state());
    h.get_by_label("Projector").click();
    h.run();
    h.run();
    assert!(h.state().panels.is_none(), "a preset brings its own panels");
    assert!(
        smallest(h.state()) > 1.8 * screen,
        "{} against {screen}",
        smallest(h.state())
    );
    h.get_by_label("Screen").click();
    h.run();
    h.run();
    assert!(has_tree(h.state()), "back on the screen preset, every panel");
}

/// An AABB lesson's options turn the box tests axis by axis on and off: one
/// undo step, and the lesson says so.
#[test]
fn the_slab_view_is_an_option_of_an_aabb_lesson() {
    let mut h = tall_harness();
    h.state_mut().command(Command::OpenBuiltin("aabb-tree-ray".into()));
    h.run();
    let slabs = |h: &Harness<TreestepApp>| match &h.state().session.lesson().scene {
        Scene::Aabb(a) => a.slabs,
        _ => panic!("an aabb lesson"),
    };
    assert!(!slabs(&h));
    h.get_by_label("Box tests axis by axis (slabs)").click();
    h.run();
    assert!(slabs(&h), "ticked");
    h.state_mut().command(Command::Undo);
    h.run();
    assert!(!slabs(&h), "undone");
}

/// The loop's bound is an option of an AABB lesson that searches every
/// object: none, circle or box; a tree search has no bound to choose, and
/// choosing one drops the bound (a lesson with both would not load).
#[test]
fn the_bound_is_an_option_of_the_ray_tracer_loop() {
    use treestep::aabb::Bound;
    use treestep::lesson::Search;
    let mut h = tall_harness();
    h.state_mut()
        .command(Command::OpenBuiltin("aabb-bounding-circles".into()));
    h.run();
    let scene = |h: &Harness<TreestepApp>| match &h.state().session.lesson().scene {
        Scene::Aabb(a) => (a.search, a.bound),
        _ => panic!("an aabb lesson"),
    };
    assert_eq!(scene(&h), (Search::BruteForce, Bound::Circle));
    h.get_by_label("box").click();
    h.run();
    assert_eq!(scene(&h), (Search::BruteForce, Bound::Box), "box chosen");
    h.get_by_label("RayHitSubTree").click();
    h.run();
    assert_eq!(scene(&h), (Search::Tree, Bound::None), "a tree search has no bound");
    assert!(h.query_by_label("circle").is_none(), "no bound row for a tree search");
    let saved = treestep::app::edit::to_json(h.state().session.lesson());
    assert!(
        treestep::lesson::parse(&saved, "saved.json").is_ok(),
        "what it saves loads"
    );
    h.state_mut().command(Command::Undo);
    h.run();
    assert_eq!(scene(&h), (Search::BruteForce, Bound::Box), "undone");
}

/// A camera lesson's eye and look are handles: dragging them moves the
/// camera and re-renders its image, each drag one undo step; the options
/// set its field of view and pixels.
#[test]
fn the_camera_eye_and_look_are_dragged_and_its_image_follows() {
    use treestep::app::edit::Handle;
    use treestep::app::state::{Command, Session};
    use treestep::geom::DVec2;
    use treestep::lesson::AabbQuery;
    let mut s = Session::builtin("aabb-camera").unwrap();
    let cam = |s: &Session| match &s.lesson().scene {
        Scene::Aabb(a) => match a.query {
            AabbQuery::Camera(c) => c,
            _ => panic!("a camera"),
        },
        _ => panic!("an aabb lesson"),
    };
    let image = |s: &Session| {
        let json = treestep::run::trace_text(s.lesson(), s.outcome());
        serde_json::from_str::<serde_json::Value>(&json).unwrap()["image"].clone()
    };
    let (before, seen) = (cam(&s), image(&s));
    s.apply(Command::BeginDrag(Handle::Eye));
    s.apply(Command::DragTo(DVec2::new(-3.0, 2.0)));
    s.apply(Command::EndDrag);
    assert_eq!(cam(&s).eye.0, DVec2::new(-3.0, 2.0));
    assert_ne!(image(&s), seen, "the image follows the eye");
    s.apply(Command::BeginDrag(Handle::RayDir));
    s.apply(Command::DragTo(DVec2::new(-3.0, 5.0)));
    s.apply(Command::EndDrag);
    let look = cam(&s).look.0;
    assert!(look.x.abs() < 1e-12 && look.y > 0.0, "looks up: {look:?}");
    s.apply(Command::Undo);
    s.apply(Command::Undo);
    assert_eq!(cam(&s), before, "two drags, two undo steps");
    assert_eq!(image(&s), seen);
}

/// A grid's shapes are edited as an AABB lesson's: dragged by their centre,
/// added by a click (a plain walk starts holding objects), deleted (the
/// last one gone, the walk is plain again); a shape dragged out of the
/// bounds is refused and the lesson keeps its place.
#[test]
fn a_grids_shapes_are_dragged_added_and_deleted() {
    use treestep::app::edit::Handle;
    use treestep::app::state::{Command, Session};
    use treestep::geom::DVec2;
    let shapes = |s: &Session| match &s.lesson().scene {
        Scene::Grid(g) => g
            .shapes
            .as_ref()
            .map(|l| l.0.iter().map(|x| x.transform.translate.0).collect::<Vec<_>>()),
        _ => panic!("a grid lesson"),
    };
    let mut s = Session::builtin("grid-objects").unwrap();
    let before = shapes(&s).unwrap();
    s.apply(Command::BeginDrag(Handle::Shape(0)));
    s.apply(Command::DragTo(DVec2::new(7.5, 7.5)));
    s.apply(Command::EndDrag);
    let moved = shapes(&s).unwrap();
    assert_ne!(moved[0], before[0], "moved");
    assert_eq!(&moved[1..], &before[1..], "only it");
    s.apply(Command::BeginDrag(Handle::Shape(0)));
    s.apply(Command::DragTo(DVec2::new(40.0, 7.5)));
    s.apply(Command::EndDrag);
    assert_eq!(shapes(&s).unwrap()[0], moved[0], "out of the bounds: refused");
    let mut w = Session::builtin("grid-ray-walk").unwrap();
    assert_eq!(shapes(&w), None);
    w.apply(Command::SetTool(treestep::app::edit::Tool::Add));
    w.apply(Command::AddAt(DVec2::new(2.0, 2.0), 10.0));
    assert_eq!(shapes(&w).map(|v| v.len()), Some(1), "a plain walk now holds one");
    let trace = treestep::run::trace_text(w.lesson(), w.outcome());
    assert!(trace.contains("\"registered\""), "and its trace says where");
    w.apply(Command::Delete(Handle::Shape(0)));
    assert_eq!(shapes(&w), None, "plain again");
}

/// With the side panel hidden (a tablet starts so), predict mode's question
/// and score show under the timeline.
#[test]
fn predict_mode_asks_its_question_with_the_controls_hidden() {
    let mut h = Harness::builder()
        .with_size(egui::vec2(1024.0, 640.0))
        .build_eframe(|_cc| TreestepApp::new(None));
    h.state_mut().go_to("lesson=quadtree-nearest&frame=12&mode=predict");
    h.run();
    h.get_by_label("Hide controls").click();
    h.run();
    h.run();
    assert!(h.query_by_label("treestep").is_none(), "the side panel is gone");
    let q = h.state().session.question().expect("a question at frame 12");
    assert!(h.query_by_label_contains(q).is_some(), "no question under the timeline");
    assert!(h.query_by_label("Score: 0 of 0").is_some());
    h.state_mut().command(Command::SetPredict(false));
    h.run();
    assert!(h.query_by_label_contains(q).is_none());
}

/// Predict mode asks each question where its answer can be clicked: a piece
/// before its cut, a cell before its parent splits or a pair before it is
/// pushed is not yet drawn, so the session moves on to the frame that first
/// shows it, and no further than the event.
#[test]
fn every_predict_answer_can_be_clicked_where_it_is_asked() {
    use treestep::app::state::{Session, Verdict};
    use treestep::render::{theme::ThemeName, Style};
    let mut moved = 0;
    for (name, json) in treestep::lessons::BUILTIN {
        let l = treestep::lesson::parse(json, name).unwrap();
        let o = treestep::run::run(&l);
        let mut s = Session::from_run((*name).into(), l, o);
        s.apply(Command::SetPredict(true));
        let mut last = 0;
        // Every question of the shorter lessons; the first 150 of the rest.
        for _ in 0..150 {
            let Some((at, want)) = s.next_event() else { break };
            let here = s.player().frame();
            assert!(here < at, "{name}: asked at frame {here} about frame {at}");
            moved += usize::from(here > last);
            let list = s.frames().draw(&Style::slide(1280, 800, ThemeName::Light));
            let Some(&(_, click)) = list.targets.iter().find(|t| s.frames().accepts(want, t.1)) else {
                panic!(
                    "{name}, frame {here}: the answer {} to {:?} cannot be clicked",
                    s.frames().item_name(want),
                    s.question()
                )
            };
            s.apply(Command::PredictClick(click));
            assert!(
                matches!(s.verdict(), Some(Verdict::Right(_))),
                "{name}: {:?}",
                s.verdict()
            );
            last = at;
        }
    }
    // Some questions had to wait for their answer (the cut pieces, cells and
    // pairs above), and so were asked after the event before them.
    assert!(moved > 0);
}

/// The collisions lesson asks which two objects are found to collide next,
/// answered by clicking either of them: a question for each pair the trace
/// reports, in the traversal's order.
#[test]
fn collide_predictions_are_the_colliding_pairs_by_either_object() {
    use treestep::app::state::{Session, Verdict};
    use treestep::render::{theme::ThemeName, Style};
    let name = "aabb-collide-pairs";
    let l = treestep::lesson::parse(treestep::lessons::builtin(name).unwrap(), name).unwrap();
    let o = treestep::run::run(&l);
    let trace: serde_json::Value = serde_json::from_str(&treestep::run::trace_text(&l, &o)).unwrap();
    let mut want: Vec<[String; 2]> = serde_json::from_value(trace["pairs"].clone()).unwrap();
    assert!(want.len() >= 2, "{want:?}");
    let mut s = Session::from_run(name.into(), l, o);
    s.apply(Command::SetPredict(true));
    assert_eq!(s.question(), Some("Which two objects are found to collide next?"));
    let mut asked = Vec::new();
    while let Some((_, answer)) = s.next_event() {
        let list = s.frames().draw(&Style::slide(1280, 800, ThemeName::Light));
        let named = |n: &str| list.targets.iter().map(|t| t.1).find(|&c| s.frames().item_name(c) == n);
        let pair = s.frames().item_name(answer);
        let (a, b) = pair.split_once('|').expect("a pair's name");
        asked.push([a.to_string(), b.to_string()]);
        let k = asked.len();
        if k % 2 == 1 {
            // Its second object, in the scene.
            s.apply(Command::PredictClick(named(b).expect("the object can be clicked")));
            assert!(matches!(s.verdict(), Some(Verdict::Right(_))), "{:?}", s.verdict());
        } else {
            let other = list
                .targets
                .iter()
                .map(|t| t.1)
                .find(|&c| !s.frames().accepts(answer, c))
                .expect("an object outside the pair");
            let other_name = s.frames().item_name(other);
            s.apply(Command::PredictClick(other));
            match s.verdict() {
                Some(Verdict::Wrong(m, _)) => assert!(
                    m.starts_with(&format!("You picked {other_name}; the answer was {pair}.")),
                    "{m}"
                ),
                v => panic!("{v:?}"),
            }
        }
    }
    // Each reported pair once (the trace lists them sorted).
    for p in asked.iter_mut().chain(want.iter_mut()) {
        p.sort();
    }
    asked.sort();
    want.sort();
    assert_eq!(asked, want);
    assert_eq!(s.score().tried as usize, want.len());
}

/// Every delete says what it deleted, with Undo at hand (issue 32, item 4).
#[test]
fn a_delete_says_what_it_deleted_and_undo_brings_it_back() {
    use treestep::app::edit::Handle;
    let mut app = TreestepApp::new(None);
    let before = app.session.lesson().clone();
    let name = match &before.scene {
        Scene::Bsp(b) => b.segments.0[0].name.0.clone(),
        _ => unreachable!("the default lesson is a BSP scene"),
    };
    app.session.apply(Command::Delete(Handle::SegA(0)));
    assert_ne!(app.session.lesson(), &before);
    let (_, said) = app.session.notice().expect("a notice");
    assert_eq!(said, format!("Deleted segment {name}. Undo brings it back."));
    app.session.apply(Command::Undo);
    assert_eq!(app.session.lesson(), &before);
}

/// Switching lessons keeps the edits of the lesson left, says so, and
/// opening it again brings them back, one Undo from the lesson as shipped;
/// the kept edits survive a restart (issue 32, item 5).
#[test]
fn edits_left_by_a_switch_are_kept_said_and_come_back() {
    let dir = common::Scratch::new("kept-edits");
    let path = dir.join("autosave.json");
    let mut app = TreestepApp::new(Some(path.clone()));
    app.session.apply(Command::OpenBuiltin("bsp-front-to-back".into()));
    let shipped = app.session.lesson().clone();
    app.session.apply(Command::AddSegment(
        glam::DVec2::new(1.0, 1.0),
        glam::DVec2::new(2.0, 3.0),
    ));
    let edited = app.session.lesson().clone();
    assert_ne!(edited, shipped);
    app.session.apply(Command::OpenBuiltin("quadtree-range".into()));
    let (_, said) = app.session.notice().expect("the switch says so");
    assert_eq!(
        said,
        "Your edits to bsp-front-to-back are kept: Undo, or open bsp-front-to-back again, to get them back."
    );
    // A restart in between loses nothing.
    drop(app);
    let mut app = TreestepApp::new(Some(path));
    assert_eq!(app.session.source(), "quadtree-range");
    app.session.apply(Command::OpenBuiltin("bsp-front-to-back".into()));
    assert_eq!(app.session.lesson(), &edited, "the edited scene is back");
    assert!(app
        .session
        .notice()
        .unwrap()
        .1
        .contains("Undo shows it as it was opened"));
    app.session.apply(Command::Undo);
    assert_eq!(app.session.lesson(), &shipped, "one Undo gives the lesson as shipped");
    // An unedited lesson switched away from says nothing.
    let n = app.session.notice().map(|(n, _)| n);
    app.session.apply(Command::OpenBuiltin("grid-ray-walk".into()));
    app.session.apply(Command::OpenBuiltin("quadtree-range".into()));
    assert_eq!(app.session.notice().map(|(n, _)| n), n);
}

/// An autosave that cannot be written is said in the window, not dropped
/// without a word (issue 32, item 6).
#[test]
fn a_failed_autosave_is_said() {
    use treestep::app::state::{FileStore, Session};
    let dir = common::Scratch::new("autosave-fails");
    std::fs::write(dir.join("blocker"), "a file where the folder should be").unwrap();
    let mut s = Session::builtin("bsp-painter").unwrap();
    s.autosave_into(Box::new(FileStore(dir.join("blocker/autosave.json"))));
    s.apply(Command::AddSegment(
        glam::DVec2::new(1.0, 1.0),
        glam::DVec2::new(2.0, 3.0),
    ));
    let e = s.save_failed().expect("the failure is kept");
    assert!(e.contains("blocker/autosave.json"), "{e}");
}
