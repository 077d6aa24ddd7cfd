//! The web sandbox's address and shared links, without a browser: what a
//! fragment opens, what the address says back, and links that are bad.

mod common;
use proptest::prelude::*;
use treestep::app::state::Command;
use treestep::app::{edit, TreestepApp};
use treestep::lessons::DEFAULT;
use treestep::link::{decode_scene, encode_scene, Place, MAX_SHARED_SCENE};

fn app() -> TreestepApp {
    TreestepApp::new(None)
}

/// The default lesson with its eye moved: an edit a student makes.
fn edit_eye(a: &mut TreestepApp) {
    let mut l = a.session.lesson().clone();
    if let treestep::lesson::Scene::Bsp(b) = &mut l.scene {
        b.eye.0 = treestep::geom::DVec2::new(2.5, 1.5);
    }
    a.command(Command::SetLesson(Box::new(l)));
    assert_eq!(a.session.error(), None);
}

#[test]
fn a_deep_link_opens_its_lesson_frame_and_mode_and_the_address_says_it_back() {
    let mut a = app();
    a.go_to("#lesson=quadtree-nearest&frame=12&mode=predict");
    assert_eq!(a.session.source(), "quadtree-nearest");
    assert_eq!(a.session.player().frame(), 11);
    assert!(a.session.predict());
    assert_eq!(a.session.error(), None);
    assert_eq!(
        a.place().fragment().unwrap(),
        "lesson=quadtree-nearest&frame=12&mode=predict"
    );
    // The address follows the student's place.
    a.command(Command::Forward);
    assert_eq!(a.place().frame, Some(12));
    assert_eq!(a.fragment(), a.place().fragment().unwrap());
    // A frame past the end is the last frame.
    a.go_to("lesson=quadtree-nearest&frame=100000");
    assert_eq!(a.session.player().frame() + 1, a.session.player().frames());
}

#[test]
fn a_bad_or_cut_link_opens_the_default_lesson_and_says_why() {
    let (json, enc) = {
        let mut a = app();
        edit_eye(&mut a);
        let j = edit::to_json(a.session.lesson());
        let e = encode_scene(&j).unwrap();
        (j, e)
    };
    assert!(!json.is_empty());
    let cases = [
        (format!("scene={}", &enc[..enc.len() / 2]), "cut short"),
        (
            "lesson=no-such-lesson".to_string(),
            "no shipped lesson is called no-such-lesson",
        ),
        ("frame=0".to_string(), "a frame is a whole number"),
        ("colour=red".to_string(), "a link knows"),
        // Well-formed, but not a lesson: the lesson's own error, with its place.
        (
            format!("scene={}", encode_scene("{\"kind\": \"bsp\"}").unwrap()),
            "link",
        ),
        (format!("scene={}", encode_scene("not json").unwrap()), "link:1:2"),
    ];
    for (link, said) in cases {
        let mut a = app();
        a.go_to("lesson=grid-ray-walk&frame=3");
        a.go_to(&link);
        assert_eq!(a.session.source(), DEFAULT, "{link}");
        let e = a.session.error().unwrap_or_default();
        assert!(e.starts_with("The link could not be opened"), "{link}: {e}");
        assert!(e.contains(said), "{link}: {e}");
    }
}

#[test]
fn share_carries_the_edited_scene_to_another_student() {
    let mut a = app();
    edit_eye(&mut a);
    a.command(Command::Seek(6));
    // Unedited, the address names the lesson; edited, it carries the scene.
    let p = a.place();
    assert_eq!(a.fragment(), p.fragment().unwrap());
    assert_eq!(p.lesson, None);
    let json = treestep::link::minify(&edit::to_json(a.session.lesson()));
    assert_eq!(p.scene.as_deref(), Some(json.as_str()));
    let link = a.share_link("https://example.org/treestep/").unwrap();
    let (page, fragment) = link.split_once('#').unwrap();
    assert_eq!(page, "https://example.org/treestep/");
    let mut b = app();
    b.go_to(fragment);
    assert_eq!(b.session.error(), None);
    assert_eq!(b.scene_hash(), a.scene_hash());
    assert_eq!(edit::to_json(b.session.lesson()), edit::to_json(a.session.lesson()));
    assert_eq!(b.session.player().frame(), 6);
    assert_eq!(b.session.frames().caption(), a.session.frames().caption());
    // A shipped lesson, unedited, is shared by name.
    let mut c = app();
    c.go_to("lesson=bsp-painter&frame=2");
    assert_eq!(c.share_link("p").unwrap(), "p#lesson=bsp-painter&frame=2");
}

#[test]
fn a_reload_keeps_the_edits_and_a_new_link_keeps_them_in_undo() {
    let mut a = app();
    edit_eye(&mut a);
    let edited = edit::to_json(a.session.lesson());
    // The page reloads on its own address: the autosaved edits stay.
    let here = a.place().fragment().unwrap();
    a.go_to(&here);
    assert_eq!(edit::to_json(a.session.lesson()), edited);
    // A link to the lesson by name, while it is edited, keeps the edits too.
    a.go_to(&format!("lesson={DEFAULT}&frame=2"));
    assert_eq!(edit::to_json(a.session.lesson()), edited);
    assert_eq!(a.session.player().frame(), 1);
    // A link to another lesson: the edited one is an undo away.
    a.go_to("lesson=bsp-painter");
    assert_eq!(a.session.source(), "bsp-painter");
    a.command(Command::Undo);
    assert_eq!(edit::to_json(a.session.lesson()), edited);
}

#[test]
fn a_scene_too_large_for_a_link_is_refused_with_the_way_out() {
    let e = encode_scene(&" ".repeat(MAX_SHARED_SCENE + 1)).unwrap_err();
    assert!(e.contains("Save it and share the file"), "{e}");
    // The address then says only the frame; the autosave keeps the scene.
    let mut a = app();
    let mut l = a.session.lesson().clone();
    l.intro = "x".repeat(MAX_SHARED_SCENE);
    a.command(Command::SetLesson(Box::new(l)));
    assert_eq!(a.session.error(), None);
    let p = a.place();
    assert_eq!((p.lesson, p.scene), (None, None));
    assert!(a.share_link("p").unwrap_err().contains("a link carries scenes up to"));
}

#[test]
fn treestep_link_prints_links_and_refuses_frames_the_lesson_lacks() {
    let bin = env!("CARGO_BIN_EXE_treestep");
    let run = |args: &[&str]| std::process::Command::new(bin).arg("link").args(args).output().unwrap();
    let o = run(&["bsp-painter", "--frame", "3", "--predict"]);
    assert!(o.status.success());
    assert_eq!(
        String::from_utf8_lossy(&o.stdout).trim(),
        "http://localhost:8000/#lesson=bsp-painter&frame=3&mode=predict"
    );
    let o = run(&["bsp-painter", "--scene", "--page", "https://x.org/"]);
    let url = String::from_utf8(o.stdout).unwrap();
    let p = Place::parse(url.trim().strip_prefix("https://x.org/").unwrap()).unwrap();
    let json = p.scene.unwrap();
    let l = treestep::lesson::parse(&json, "link").unwrap();
    assert_eq!(
        l.title,
        treestep::lesson::parse(treestep::lessons::builtin("bsp-painter").unwrap(), "b")
            .unwrap()
            .title
    );
    for bad in [["bsp-painter", "--frame", "0"], ["bsp-painter", "--frame", "100000"]] {
        let o = run(&bad);
        assert_eq!(o.status.code(), Some(2));
        assert!(String::from_utf8_lossy(&o.stderr).contains("has frames 1 to"));
    }
}

proptest! {
    #![proptest_config(common::seeded(0x11e6, 256))]

    #[test]
    fn any_place_reads_back_as_written(
        lesson in proptest::option::of("[ -~]{0,24}|[a-z\u{e9}\u{4e2d}&=#%]{1,12}"),
        frame in proptest::option::of(0usize..1_000_000),
        predict: bool,
    ) {
        let p = Place { lesson, scene: None, frame, predict };
        prop_assert_eq!(Place::parse(&p.fragment().unwrap()).unwrap(), p);
    }

    #[test]
    fn any_scene_text_survives_the_link(text in "\\PC{0,2000}") {
        let enc = encode_scene(&text).unwrap();
        prop_assert!(enc.bytes().all(|b| b.is_ascii_alphanumeric() || b == b'-' || b == b'_'));
        prop_assert_eq!(decode_scene(&enc).unwrap(), treestep::link::minify(&text));
    }

    #[test]
    fn no_fragment_makes_the_app_panic(f in "[ -~]{0,200}", cut in 0usize..2000) {
        // Random text, and a real scene link cut anywhere.
        let _ = Place::parse(&f);
        let json = treestep::lessons::builtin("quadtree-range").unwrap();
        let enc = format!("scene={}", encode_scene(json).unwrap());
        let mut a = app();
        a.go_to(&enc[..cut.min(enc.len())]);
        prop_assert!(!a.session.frames().is_empty());
        if cut >= enc.len() {
            prop_assert_eq!(a.session.error(), None);
            prop_assert_eq!(a.session.source(), treestep::app::LINK);
        } else {
            // Cut: the default lesson, said or (an empty link) not.
            prop_assert_eq!(a.session.source(), DEFAULT);
        }
    }
}
