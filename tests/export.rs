//! `treestep export` through the binary: what it writes, and every way it
//! refuses, with exit 2 and nothing half-written.

mod common;

use std::path::Path;
use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_treestep"))
}

fn tmp(name: &str) -> common::Scratch {
    common::Scratch::new(&format!("export-{name}"))
}

fn export(args: &[&str]) -> std::process::Output {
    bin().arg("export").args(args).output().unwrap()
}

fn files(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn exports_every_frame_with_an_index_and_a_contact_sheet() {
    let d = tmp("all");
    let out = d.join("slides");
    let o = export(&["lessons/grid-ray-walk.json", "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let trace = bin().args(["trace", "lessons/grid-ray-walk.json"]).output().unwrap();
    let v: serde_json::Value = serde_json::from_slice(&trace.stdout).unwrap();
    let steps = v["steps"].as_array().unwrap().len();
    let names = files(&out);
    let frames: Vec<&String> = names.iter().filter(|n| n.starts_with("frame-")).collect();
    assert_eq!(frames.len(), steps + 1, "the scene, then one frame per step");
    assert_eq!(frames[0], "frame-0001.png");
    assert!(names.contains(&"index.json".to_string()) && names.contains(&"contact-sheet.png".to_string()));
    let index: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("index.json")).unwrap()).unwrap();
    let entries = index["frames"].as_array().unwrap();
    assert_eq!(entries.len(), steps + 1);
    assert_eq!(entries[3]["file"], "frame-0004.png");
    assert!(entries.iter().all(|e| !e["caption"].as_str().unwrap().is_empty()));
    let png = std::fs::read(out.join("frame-0001.png")).unwrap();
    let (w, h, _) = treestep::render::skia::decode_png(&png).unwrap();
    assert_eq!((w, h), (1280, 720));
    // The contact sheet, streamed a row of thumbnails at a time, decodes
    // whole: 15 frames in 4 columns of 320 x 180 thumbnails, and the first
    // thumbnail is the first frame, shrunk (its background, top left).
    let sheet = std::fs::read(out.join("contact-sheet.png")).unwrap();
    let (sw, sh, rgb) = treestep::render::skia::decode_png(&sheet).unwrap();
    let cols = ((steps + 1) as f64 * 0.75).sqrt().ceil() as u32;
    let rows = (steps as u32 + 1).div_ceil(cols);
    assert_eq!((sw, sh), (cols * 332 + 12, 44 + rows * 212 + 12));
    let (_, _, first) = treestep::render::skia::decode_png(&png).unwrap();
    let at = |x: u32, y: u32| &rgb[((y * sw + x) * 3) as usize..][..3];
    assert_eq!(
        at(12 + 2, 44 + 2),
        &first[6..9],
        "the first thumbnail starts below the title"
    );
    // Nothing else is left beside the output.
    assert_eq!(files(&d), vec!["slides".to_string()]);
}

#[test]
fn two_exports_are_byte_identical_and_a_re_export_replaces_the_old() {
    let d = tmp("twice");
    let (a, b) = (d.join("a"), d.join("b"));
    for out in [&a, &b] {
        let o = export(&["bsp-painter", "--out", out.to_str().unwrap(), "--size", "640x360"]);
        assert!(o.status.success());
    }
    for f in files(&a) {
        assert_eq!(
            std::fs::read(a.join(&f)).unwrap(),
            std::fs::read(b.join(&f)).unwrap(),
            "{f}"
        );
    }
    // Re-export a few frames over `a`: the old frames are gone.
    let o = export(&[
        "bsp-painter",
        "--out",
        a.to_str().unwrap(),
        "--frames",
        "1-3,10",
        "--format",
        "svg",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(
        files(&a),
        vec![
            ".treestep-export",
            "contact-sheet.png",
            "frame-0001.svg",
            "frame-0002.svg",
            "frame-0003.svg",
            "frame-0010.svg",
            "index.json"
        ]
    );
    assert_eq!(files(&d), vec!["a".to_string(), "b".to_string()]);
}

fn refused(args: &[&str], needle: &str) {
    let o = export(args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    assert!(err.contains(needle), "{args:?}: {err}");
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn bad_requests_are_refused_with_exit_2_and_nothing_written() {
    let d = tmp("bad");
    let out = d.join("out");
    let o = out.to_str().unwrap();
    refused(&["bsp-painter", "--out", o, "--frames", "1-500"], "beyond the trace");
    refused(&["bsp-painter", "--out", o, "--frames", "0"], "from 1");
    refused(&["bsp-painter", "--out", o, "--frames", "x"], "not a frame number");
    refused(
        &["bsp-painter", "--out", o, "--size", "100x100"],
        "outside 320x180 to 7680x4320",
    );
    refused(&["bsp-painter", "--out", o, "--size", "8000x4320"], "outside");
    refused(&["bsp-painter", "--out", o, "--size", "wide"], "WIDTHxHEIGHT");
    refused(&["bsp-painter", "--out", o, "--format", "jpeg"], "jpeg");
    refused(
        &["bsp-painter", "--out", o, "--format", "pdf", "--paper", "letter"],
        "--paper is for --format handout",
    );
    refused(
        &["bsp-painter", "--out", o, "--format", "handout", "--paper", "a5"],
        "a5",
    );
    refused(
        &["bsp-painter", "--out", o, "--format", "pdf", "--fps", "4"],
        "--fps is for --format gif or apng",
    );
    refused(
        &["bsp-painter", "--out", o, "--format", "gif", "--fps", "0"],
        "--fps 0 is outside 0 to 50",
    );
    refused(
        &["bsp-painter", "--out", o, "--format", "apng", "--fps", "90"],
        "outside 0 to 50",
    );
    refused(
        &["bsp-painter", "bsp-front-to-back", "--out", o, "--format", "gif"],
        "--format gif takes one lesson; several lessons go into one deck with --format pdf, handout, html or pptx",
    );
    refused(
        &["bsp-painter", "bsp-front-to-back", "--out", o],
        "--format png takes one lesson",
    );
    refused(
        &[
            "bsp-painter",
            "aabb-tree-ray",
            "--out",
            o,
            "--format",
            "pdf",
            "--steps",
            "emit",
        ],
        "aabb-tree-ray: `emit` in --steps is not a step of this lesson's kind",
    );
    refused(&["bsp-painter", "--out", o, "--theme", "neon"], "neon");
    refused(&["no-such-lesson.json", "--out", o], "no-such-lesson.json");
    refused(
        &["bsp-painter", "--out", o, "--steps", "popp"],
        "its steps are candidate, split",
    );
    refused(&["bsp-painter", "--out", o, "--steps", ","], "names no step");
    refused(&["bsp-painter", "--out", o, "--phase", "both"], "both");
    refused(
        &["bsp-painter", "--out", o, "--steps", "pop", "--phase", "build"],
        "no frame of this lesson meets --steps pop and --phase build",
    );
    assert!(files(&d).is_empty(), "nothing is written: {:?}", files(&d));
    // A folder that cannot be created: under a file.
    std::fs::write(d.join("file"), "x").unwrap();
    refused(
        &["bsp-painter", "--out", d.join("file/out").to_str().unwrap()],
        "file/out: cannot",
    );
    // A folder of someone else's files is not replaced.
    std::fs::create_dir_all(d.join("mine")).unwrap();
    std::fs::write(d.join("mine/notes.txt"), "keep me").unwrap();
    refused(
        &["bsp-painter", "--out", d.join("mine").to_str().unwrap()],
        "not written by treestep export",
    );
    assert_eq!(std::fs::read_to_string(d.join("mine/notes.txt")).unwrap(), "keep me");
    assert_eq!(files(&d), vec!["file".to_string(), "mine".to_string()]);
}

#[test]
fn a_folder_that_cannot_be_written_is_an_error_not_a_panic() {
    let d = tmp("ro");
    let mut perm = std::fs::metadata(&d).unwrap().permissions();
    std::os::unix::fs::PermissionsExt::set_mode(&mut perm, 0o555);
    std::fs::set_permissions(&d, perm).unwrap();
    if std::fs::write(d.join("probe"), "x").is_ok() {
        // Running as root: permissions do not stop us, so there is nothing to test.
        return;
    }
    refused(
        &["bsp-painter", "--out", d.join("out").to_str().unwrap()],
        "cannot create",
    );
}

/// Whether `dir` holds one whole export: an index, and every file it lists.
fn whole_export(dir: &Path) -> Result<usize, String> {
    let text = std::fs::read_to_string(dir.join("index.json")).map_err(|e| format!("index.json: {e}"))?;
    let index: serde_json::Value = serde_json::from_str(&text).map_err(|e| format!("index.json: {e}"))?;
    let frames = index["frames"].as_array().ok_or("no frames")?;
    for f in frames {
        let name = f["file"].as_str().ok_or("no file")?;
        let bytes = std::fs::read(dir.join(name)).map_err(|e| format!("{name}: {e}"))?;
        if bytes.is_empty() {
            return Err(format!("{name} is empty"));
        }
    }
    std::fs::read(dir.join("contact-sheet.png")).map_err(|e| format!("contact sheet: {e}"))?;
    Ok(frames.len())
}

#[test]
fn a_re_export_never_deletes_a_file_it_did_not_write() {
    let d = tmp("others");
    let out = d.join("slides");
    let o = out.to_str().unwrap();
    let args = ["bsp-painter", "--out", o, "--size", "320x180"];
    assert!(export(&args).status.success());
    let before = files(&out);
    // A file the user added to an earlier export.
    std::fs::write(out.join("my-notes.txt"), "keep me").unwrap();
    refused(&args, "my-notes.txt");
    assert_eq!(std::fs::read_to_string(out.join("my-notes.txt")).unwrap(), "keep me");
    std::fs::remove_file(out.join("my-notes.txt")).unwrap();
    assert_eq!(files(&out), before, "the earlier export is untouched");
    // A folder of the user's own.
    std::fs::create_dir(out.join("drafts")).unwrap();
    refused(&args, "drafts");
    std::fs::remove_dir(out.join("drafts")).unwrap();
    // A folder whose index.json only claims to be an export.
    let fake = d.join("fake");
    std::fs::create_dir(&fake).unwrap();
    std::fs::write(fake.join("index.json"), r#"{"generator":"treestep export"}"#).unwrap();
    std::fs::write(fake.join("thesis.tex"), "chapter 1").unwrap();
    refused(&["bsp-painter", "--out", fake.to_str().unwrap()], "thesis.tex");
    assert_eq!(std::fs::read_to_string(fake.join("thesis.tex")).unwrap(), "chapter 1");
    // With nothing but its own files, a re-export replaces it.
    assert!(export(&args).status.success());
    assert_eq!(files(&out), before);
}

/// A deck too large to open (a 100x scene, every frame, as HTML) is
/// refused before the work starts, with the size it would be; fewer frames
/// of it are written.
#[test]
fn a_deck_too_large_to_open_is_refused_before_the_work() {
    let d = tmp("huge");
    let mut seed = 7u64;
    let mut next = || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (seed >> 33) as f64 / (1u64 << 31) as f64 * 1000.0
    };
    let segs: Vec<String> = (0..700)
        .map(|i| {
            let (x, y) = (next(), next());
            format!(
                r#"{{"name": "S{i}", "a": [{x}, {y}], "b": [{}, {}]}}"#,
                x + 15.0,
                y + 9.0
            )
        })
        .collect();
    let lesson = d.join("huge.json");
    std::fs::write(
        &lesson,
        format!(
            r#"{{"title": "700 segments", "kind": "bsp", "segments": [{}], "eye": [500, 500], "splitter": {{"rule": "random", "seed": 1}}}}"#,
            segs.join(",")
        ),
    )
    .unwrap();
    let l = lesson.to_str().unwrap();
    let out = d.join("deck.html");
    let started = std::time::Instant::now();
    refused(
        &[l, "--format", "html", "--out", out.to_str().unwrap()],
        "an HTML deck of these",
    );
    refused(
        &[l, "--format", "html", "--out", out.to_str().unwrap()],
        "MB, over the 256 MB one may be; choose fewer with --frames, --steps or --phase",
    );
    eprintln!("refused in {:?}", started.elapsed());
    assert!(!out.exists());
    let o = export(&[
        l,
        "--format",
        "html",
        "--frames",
        "1-40",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(out.exists());
}

/// A deck is one file, written beside its target and renamed over it: an
/// earlier deck is replaced, anything else is left alone, and what a
/// killed export left is swept up.
#[test]
fn a_deck_file_replaces_only_a_deck_it_wrote() {
    let d = tmp("deckfile");
    let pdf = d.join("lecture.pdf");
    let args = |out: &Path, fmt: &str| -> Vec<String> {
        [
            "bsp-painter",
            "--frames",
            "1-4",
            "--size",
            "320x180",
            "--format",
            fmt,
            "--out",
        ]
        .iter()
        .map(|s| s.to_string())
        .chain([out.to_string_lossy().into_owned()])
        .collect()
    };
    let run = |a: &[String]| export(&a.iter().map(String::as_str).collect::<Vec<_>>());
    let o = run(&args(&pdf, "pdf"));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let first = std::fs::read(&pdf).unwrap();
    assert!(first.starts_with(b"%PDF-"));
    // A killed export's temporary file (its process is gone), and one of
    // a running process (pid 1), which is left alone.
    std::fs::write(d.join(".lecture.pdf.tmp-4000000"), "half").unwrap();
    std::fs::write(d.join(".lecture.pdf.tmp-1"), "running").unwrap();
    let o = run(&args(&pdf, "pdf"));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(std::fs::read(&pdf).unwrap(), first, "the same deck again");
    assert_eq!(
        files(&d),
        vec![".lecture.pdf.tmp-1".to_string(), "lecture.pdf".to_string()]
    );
    // The user's own files, of every deck format, are never replaced.
    for (name, fmt) in [
        ("mine.pdf", "pdf"),
        ("mine-handout.pdf", "handout"),
        ("mine.gif", "gif"),
        ("mine.png", "apng"),
        ("mine.html", "html"),
        ("mine.pptx", "pptx"),
    ] {
        let p = d.join(name);
        std::fs::write(&p, "my own slides").unwrap();
        let a = args(&p, fmt);
        refused(
            &a.iter().map(String::as_str).collect::<Vec<_>>(),
            "not, whole, an earlier treestep export",
        );
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "my own slides");
        // Once it is gone, the deck is written, and a re-export replaces it.
        std::fs::remove_file(&p).unwrap();
        assert!(run(&a).status.success());
        assert!(run(&a).status.success(), "{fmt}: a re-export replaces its own file");
    }
    // A folder where the file should go.
    std::fs::create_dir(d.join("folder.pdf")).unwrap();
    let a = args(&d.join("folder.pdf"), "pdf");
    refused(&a.iter().map(String::as_str).collect::<Vec<_>>(), "is a folder");
    let left: Vec<String> = files(&d)
        .into_iter()
        .filter(|f| f.contains(".tmp-") && f != ".lecture.pdf.tmp-1")
        .collect();
    assert!(left.is_empty(), "no temporary file is left: {left:?}");
}

#[cfg(target_os = "linux")]
#[test]
fn a_kill_at_any_moment_leaves_the_old_export_or_the_new_one_and_the_next_export_sweeps_up() {
    let d = tmp("killed");
    let out = d.join("slides");
    let o = out.to_str().unwrap();
    let small = ["bsp-painter", "--out", o, "--size", "320x180"];
    assert!(export(&small).status.success());
    whole_export(&out).unwrap();
    // Kill re-exports of another frame count at moments spread over their run.
    let mut run = bin();
    run.arg("export")
        .args(["bsp-painter", "--out", o, "--size", "320x180", "--frames", "1-9"]);
    let t = std::time::Instant::now();
    assert!(run.output().unwrap().status.success());
    let full = t.elapsed();
    assert_eq!(whole_export(&out), Ok(9));
    let mut seed = 0x5eed_u64;
    for k in 0..12 {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        let frames = if k % 2 == 0 { "1-9" } else { "1-20" };
        let mut child = bin()
            .arg("export")
            .args(["bsp-painter", "--out", o, "--size", "320x180", "--frames", frames])
            .spawn()
            .unwrap();
        let at = full.mul_f64((seed >> 11) as f64 / (1u64 << 53) as f64 * 1.2);
        std::thread::sleep(at);
        let _ = child.kill();
        let _ = child.wait();
        let n = whole_export(&out).unwrap_or_else(|e| panic!("after a kill at {at:?}: {e}"));
        assert!([9, 20].contains(&n), "{n} frames");
    }
    // Whatever the kills left beside it is stamped, and the next export
    // removes it, as it removes a stamped folder of a process that is gone;
    // a look-alike folder without the stamp is not touched.
    let mut gone = bin().arg("--version").spawn().unwrap();
    let dead = gone.id();
    gone.wait().unwrap();
    let stamped = d.join(format!(".slides.tmp-{dead}"));
    std::fs::create_dir(&stamped).unwrap();
    std::fs::write(stamped.join(".treestep-export"), "treestep export\n").unwrap();
    let mine = d.join(format!(".notes.old-{dead}"));
    std::fs::create_dir(&mine).unwrap();
    std::fs::write(mine.join("mine.txt"), "keep").unwrap();
    assert!(export(&small).status.success());
    // Only a folder whose process id now names a live process (ids are
    // reused, and other tests run beside this one) may be left.
    let left: Vec<String> = files(&d)
        .into_iter()
        .filter(|n| match n.rsplit_once(".tmp-").or_else(|| n.rsplit_once(".old-")) {
            Some((_, pid)) => !Path::new("/proc").join(pid).exists(),
            None => true,
        })
        .collect();
    assert_eq!(left, vec![format!(".notes.old-{dead}"), "slides".to_string()]);
    assert!(d.join(format!(".notes.old-{dead}/mine.txt")).exists());
    assert!(whole_export(&out).is_ok());
}

/// Exporting a shipped lesson into a folder named like it, twice, works: a
/// folder is never taken for the lesson (issue 13, item 17), and the message
/// says which lesson was used.
#[test]
fn a_folder_named_like_a_lesson_is_not_the_lesson() {
    let d = tmp("named");
    for _ in 0..2 {
        let out = bin()
            .current_dir(&d)
            .args(["export", "grid-ray-walk", "--out", "grid-ray-walk"])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(0), "{err}");
        assert!(err.contains("of the shipped lesson grid-ray-walk"), "{err}");
    }
    assert!(d.join("grid-ray-walk/index.json").is_file());
}

/// `--steps` and `--phase` keep the frames whose step the trace names so,
/// worked out here from the trace JSON itself; with `--frames` too, only
/// those of its numbers.
#[test]
fn frames_are_chosen_by_their_step_and_phase() {
    for lesson in ["bsp-painter", "aabb-tree-ray", "quadtree-nearest", "grid-ray-walk"] {
        let trace = bin().args(["trace", lesson]).output().unwrap();
        let v: serde_json::Value = serde_json::from_slice(&trace.stdout).unwrap();
        let ops: Vec<String> = v["steps"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| s["op"].as_str().unwrap().to_string())
            .collect();
        let l = treestep::lesson::parse(treestep::lessons::builtin(lesson).unwrap(), lesson).unwrap();
        let o = treestep::run::run(&l);
        let f = treestep::render::Frames::new(&l, &o);
        let (build, _) = f.phase_lengths();
        // Frame i (0-based; frame 0 is the intro) shows step i - 1 of the
        // trace, build steps first; its file is numbered i + 1.
        let want = |keep: &dyn Fn(usize, &str) -> bool| -> Vec<String> {
            ops.iter()
                .enumerate()
                .filter(|(k, op)| keep(k + 1, op))
                .map(|(k, _)| format!("frame-{:04}.png", k + 2))
                .collect()
        };
        let cases: Vec<(Vec<&str>, Vec<String>)> = vec![
            (vec!["--steps", "pop"], want(&|_, op| op == "pop")),
            (vec!["--steps", "pop,push"], want(&|_, op| op == "pop" || op == "push")),
            (vec!["--phase", "query"], want(&|i, _| i > build)),
            (vec!["--phase", "build"], want(&|i, _| i <= build)),
            // Files 1-40 are frames 0-39.
            (
                vec!["--steps", "pop", "--frames", "1-40"],
                want(&|i, op| op == "pop" && i < 40),
            ),
        ];
        for (args, mut expected) in cases {
            if expected.is_empty() {
                continue;
            }
            let d = tmp(&format!("choose-{lesson}"));
            let out = d.join("out");
            let mut all = vec![lesson, "--out", out.to_str().unwrap()];
            all.extend(&args);
            let o = export(&all);
            assert!(
                o.status.success(),
                "{lesson} {args:?}: {}",
                String::from_utf8_lossy(&o.stderr)
            );
            let got: Vec<String> = files(&out).into_iter().filter(|n| n.starts_with("frame-")).collect();
            expected.sort();
            assert_eq!(got, expected, "{lesson} {args:?}");
        }
    }
}

/// `--preset projector` and `--panels` reach the frames; a panel that does
/// not exist is refused with the list of those that do.
#[test]
fn the_projector_preset_and_chosen_panels_export() {
    let d = tmp("projector");
    let out = d.join("out");
    let o = export(&[
        "bsp-painter",
        "--out",
        out.to_str().unwrap(),
        "--preset",
        "projector",
        "--format",
        "svg",
        "--frames",
        "40",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let svg = std::fs::read_to_string(out.join("frame-0040.svg")).unwrap();
    assert!(
        svg.contains("Stack (top first)") && !svg.contains("Pseudo-code"),
        "the stack, not the code"
    );
    let index: serde_json::Value = serde_json::from_slice(&std::fs::read(out.join("index.json")).unwrap()).unwrap();
    assert_eq!(index["preset"], "projector");
    let o = export(&["bsp-painter", "--out", out.to_str().unwrap(), "--panels", "scene,queue"]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("\"queue\"") && err.contains("scene, tree, stack, output, code, caption"),
        "{err}"
    );
}

/// The shipped lesson's notes are each frame's speaker note in index.json,
/// on the first frame of the step each names, read here from the trace.
#[test]
fn lecturers_notes_are_speaker_notes_in_the_index() {
    let lesson = "bsp-front-to-back";
    let trace = bin().args(["trace", lesson]).output().unwrap();
    let v: serde_json::Value = serde_json::from_slice(&trace.stdout).unwrap();
    let steps = v["steps"].as_array().unwrap();
    let l: serde_json::Value = serde_json::from_str(treestep::lessons::builtin(lesson).unwrap()).unwrap();
    let notes = l["notes"].as_array().unwrap();
    assert!(notes.len() >= 2, "the lesson carries notes");
    let dir = tmp("notes");
    let out = export(&[lesson, "--out", dir.to_str().unwrap(), "--steps", "side,emit,pop"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let index: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("index.json")).unwrap()).unwrap();
    let frames = index["frames"].as_array().unwrap();
    for n in notes {
        let at = n["at"].as_object().unwrap();
        let k = steps
            .iter()
            .position(|s| at.iter().all(|(key, val)| &s[key] == val))
            .unwrap();
        let e = frames
            .iter()
            .find(|f| f["frame"] == k + 2)
            .expect("the note's frame is exported");
        assert_eq!(e["note"], n["text"], "frame {}", k + 2);
    }
    let with = frames.iter().filter(|f| f.get("note").is_some()).count();
    assert_eq!(with, notes.len(), "no other frame has a note");
}

/// A file that merely mentions treestep is not an export: a deck replaces
/// only a file that is, whole, an earlier export, as its own format's
/// metadata says (issue 32, item 1).
#[test]
fn a_deck_never_replaces_a_file_that_only_mentions_treestep() {
    let d = tmp("mentions");
    let deck = |fmt: &str, out: &Path| {
        export(&[
            "bsp-painter",
            "--frames",
            "1-3",
            "--size",
            "320x180",
            "--format",
            fmt,
            "--out",
            out.to_str().unwrap(),
        ])
    };
    // The issue's repro: a build script that names an export.
    let script = d.join("build.sh");
    let text = "treestep export bsp-painter --format pdf --out lecture.pdf\n";
    std::fs::write(&script, text).unwrap();
    for fmt in ["pdf", "handout", "gif", "apng", "html", "pptx"] {
        let o = deck(fmt, &script);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{fmt}: {err}");
        assert!(err.contains("build.sh") && err.lines().count() == 1, "{fmt}: {err}");
        assert_eq!(std::fs::read_to_string(&script).unwrap(), text, "{fmt}");
    }
    // Files that carry the words, even where a format keeps its marks, but
    // not as that format's own metadata, or not whole.
    let good = |fmt: &str| {
        let p = d.join(format!("good.{fmt}"));
        assert!(deck(fmt, &p).status.success());
        std::fs::read(&p).unwrap()
    };
    let (pdf, gif, apng, html) = (good("pdf"), good("gif"), good("apng"), good("html"));
    let pptx = good("pptx");
    // Another program's PowerPoint file, whole; ours with a byte changed.
    let theirs = {
        use treestep::export::zip::{Method, Writer};
        let mut z = Writer::default();
        z.add("ppt/presentation.xml", b"<p:presentation/>", Method::Deflated)
            .unwrap();
        let app =
            "<Properties><Application>Microsoft Office PowerPoint</Application></Properties><!-- treestep export -->";
        z.add("docProps/app.xml", app.as_bytes(), Method::Deflated).unwrap();
        z.finish().unwrap()
    };
    let mut flipped = pptx.clone();
    flipped[pptx.len() / 2] ^= 0x10;
    let fakes: Vec<(&str, Vec<u8>)> = vec![
        ("README.md", b"# Slides\nMade with `treestep export`.\n".to_vec()),
        ("notes.txt", b"Lecture 4: run treestep export before class".to_vec()),
        ("fake.pdf", b"%PDF-1.7\n% treestep export\n/Creator(treestep export)\n%%EOF\n".to_vec()),
        ("cut.pdf", pdf[..pdf.len() - 200].to_vec()),
        ("cut.gif", gif[..gif.len() - 1].to_vec()),
        ("fake.gif", [b"GIF89a".as_slice(), b"treestep export"].concat()),
        ("cut.png", apng[..apng.len() - 12].to_vec()),
        ("fake.png", [b"\x89PNG\r\n\x1a\n".as_slice(), b"treestep export"].concat()),
        (
            "body.html",
            b"<!DOCTYPE html>\n<html><head><title>mine</title></head><body><meta name=\"generator\" content=\"treestep export 0.1\"></body></html>\n".to_vec(),
        ),
        ("cut.html", html[..html.len() / 2].to_vec()),
        ("cut.pptx", pptx[..pptx.len() - 1].to_vec()),
        ("flipped.pptx", flipped),
        ("theirs.pptx", theirs),
    ];
    for (name, bytes) in &fakes {
        let p = d.join(name);
        std::fs::write(&p, bytes).unwrap();
        for fmt in ["pdf", "gif", "html", "pptx"] {
            let o = deck(fmt, &p);
            assert_eq!(o.status.code(), Some(2), "{name} as {fmt}");
            assert_eq!(&std::fs::read(&p).unwrap(), bytes, "{name} as {fmt}: untouched");
        }
    }
    // Each whole export is replaced by the next.
    for (fmt, bytes) in [
        ("pdf", &pdf),
        ("gif", &gif),
        ("apng", &apng),
        ("html", &html),
        ("pptx", &pptx),
    ] {
        let p = d.join(format!("again.{fmt}"));
        std::fs::write(&p, bytes).unwrap();
        let o = deck(fmt, &p);
        assert!(o.status.success(), "{fmt}: {}", String::from_utf8_lossy(&o.stderr));
    }
}

/// The format follows the name: `--out lecture.pdf` alone writes a PDF,
/// and a name that says another format than `--format` is refused in one
/// line, before any work (issue 33, item 8).
#[test]
fn the_format_follows_the_name() {
    let d = tmp("named");
    let run = |out: &str, format: Option<&str>| {
        let p = d.join(out);
        let mut args = vec![
            "bsp-painter",
            "--frames",
            "1-3",
            "--size",
            "320x180",
            "--out",
            p.to_str().unwrap(),
        ];
        if let Some(f) = format {
            args.extend(["--format", f]);
        }
        export(&args)
    };
    for (name, starts) in [
        ("lecture.pdf", b"%PDF-".as_slice()),
        ("loop.gif", b"GIF89a"),
        ("walk.png", b"\x89PNG"),
        ("deck.html", b"<!DOCTYPE html>"),
        ("talk.pptx", b"PK\x03\x04"),
    ] {
        let o = run(name, None);
        assert!(o.status.success(), "{name}: {}", String::from_utf8_lossy(&o.stderr));
        let bytes = std::fs::read(d.join(name)).expect("one file, not a folder");
        assert!(bytes.starts_with(starts), "{name}");
    }
    let o = run("frames", None);
    assert!(o.status.success());
    assert!(
        d.join("frames/frame-0001.png").exists(),
        "no extension: a folder of PNGs"
    );
    for (name, format, says) in [
        ("y.png", "pdf", "--format pdf writes a PDF, but"),
        ("y.pdf", "gif", "ends in .pdf; end it in .gif"),
        ("y.pdf", "png", "writes a folder of frames, but"),
        ("y.svg", "svg", "writes a folder of frames, but"),
    ] {
        let o = run(name, Some(format));
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{name} {format}: {err}");
        assert!(err.contains(says) && err.lines().count() == 1, "{name} {format}: {err}");
        assert!(!d.join(name).exists(), "{name}: nothing written");
    }
    let o = run("one.svg", None);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--format svg writes a folder"));
    // A handout is a PDF too.
    assert!(run("handout.pdf", Some("handout")).status.success());
}

/// A re-export that finds a file added to the old export keeps the old
/// export, with the file, under a name no sweep matches, and every later
/// export names it again (issue 32, item 2). A temporary folder of a
/// process that is gone is swept only if it holds only an export's files.
#[cfg(target_os = "linux")]
#[test]
fn an_old_export_that_was_kept_is_never_swept() {
    let d = tmp("kept");
    let out = d.join("slides");
    let o = out.to_str().unwrap();
    let args = ["bsp-painter", "--out", o, "--size", "320x180", "--frames", "1-30"];
    assert!(export(&args).status.success());
    // Add a file to the export while a re-export runs.
    let mut child = bin().arg("export").args(args).spawn().unwrap();
    let added = out.join("my-notes.txt");
    let t = std::time::Instant::now();
    let mut put = false;
    while child.try_wait().unwrap().is_none() && t.elapsed().as_secs() < 60 {
        if !put
            && std::fs::read_dir(&d)
                .unwrap()
                .flatten()
                .any(|e| e.file_name().to_string_lossy().contains(".tmp-"))
        {
            std::fs::write(&added, "mine").unwrap();
            put = true;
        }
        std::thread::sleep(std::time::Duration::from_millis(1));
    }
    let status = child.wait().unwrap();
    assert!(status.success());
    let kept: Vec<String> = files(&d)
        .into_iter()
        .filter(|n| n.starts_with("slides.kept-"))
        .collect();
    // The file was put in the old export (then kept aside) or after the
    // swap, into the new one (then the next re-export refuses to replace it).
    let kept_dir = match kept.as_slice() {
        [k] => d.join(k),
        [] => {
            assert!(added.exists(), "the file is in the new export");
            std::fs::remove_file(&added).unwrap();
            // Put it in the old export by hand, and kept aside as a race would.
            let k = d.join("slides.kept-20261224T000000Z");
            std::fs::create_dir(&k).unwrap();
            std::fs::write(k.join("my-notes.txt"), "mine").unwrap();
            k
        }
        more => panic!("{more:?}"),
    };
    assert_eq!(std::fs::read_to_string(kept_dir.join("my-notes.txt")).unwrap(), "mine");
    // Later exports into the same parent leave it, and say where it is.
    for _ in 0..2 {
        let o = export(&args);
        assert!(o.status.success());
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            err.contains(&kept_dir.display().to_string()) && err.contains("kept"),
            "{err}"
        );
        assert_eq!(std::fs::read_to_string(kept_dir.join("my-notes.txt")).unwrap(), "mine");
    }
    // A temporary folder of a process that is gone, stamped, but holding a
    // file no export writes, is not swept; one holding only frames is.
    let mut gone = bin().arg("--version").spawn().unwrap();
    let dead = gone.id();
    gone.wait().unwrap();
    let theirs = d.join(format!(".slides.tmp-{dead}"));
    std::fs::create_dir(&theirs).unwrap();
    std::fs::write(theirs.join(".treestep-export"), "treestep export\n").unwrap();
    std::fs::write(theirs.join("frame-0001.png"), "x").unwrap();
    std::fs::write(theirs.join("thesis.tex"), "mine").unwrap();
    let ours = d.join(format!(".other.tmp-{dead}"));
    std::fs::create_dir(&ours).unwrap();
    std::fs::write(ours.join(".treestep-export"), "treestep export\n").unwrap();
    std::fs::write(ours.join("frame-0001.png"), "x").unwrap();
    assert!(export(&args).status.success());
    assert!(
        theirs.join("thesis.tex").exists(),
        "a folder with a file of someone else's stays"
    );
    assert!(!ours.exists(), "a killed export's folder is swept");
}

/// A write that fails is an error, with exit 2 and one line, on every
/// subcommand: standard output to a full device (issue 32, item 6).
#[cfg(target_os = "linux")]
#[test]
fn a_write_that_fails_exits_2_with_one_line() {
    let lesson = concat!(env!("CARGO_MANIFEST_DIR"), "/lessons/bsp-painter.json");
    for args in [
        vec!["trace", "bsp-painter"],
        vec!["check", lesson],
        vec!["lessons"],
        vec!["link", "bsp-painter"],
        vec!["link", lesson],
    ] {
        let full = std::fs::OpenOptions::new().write(true).open("/dev/full").unwrap();
        let o = bin().args(&args).stdout(full).output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(
            err.contains("standard output") && !err.contains("panicked"),
            "{args:?}: {err}"
        );
    }
    // With stderr itself full there is no one to tell, but no panic either:
    // the exit code still says it.
    let full = std::fs::OpenOptions::new().write(true).open("/dev/full").unwrap();
    let o = bin()
        .args(["check", "/no/such/lesson.json"])
        .stderr(full)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    // A closed pipe stays quiet.
    let mut child = bin()
        .args(["trace", "bsp-least-splits"])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let o = child.wait_with_output().unwrap();
    assert!(o.stderr.is_empty(), "{}", String::from_utf8_lossy(&o.stderr));
}

/// `trace --out` writes the trace atomically, as the exports do: the same
/// bytes as standard output, an earlier trace replaced, anything else kept.
#[test]
fn a_trace_to_a_file_replaces_only_an_earlier_trace() {
    let d = tmp("trace-out");
    let out = d.join("t.json");
    let o = out.to_str().unwrap();
    let to_stdout = bin().args(["trace", "bsp-painter"]).output().unwrap();
    assert!(to_stdout.status.success());
    for _ in 0..2 {
        let r = bin().args(["trace", "bsp-painter", "--out", o]).output().unwrap();
        assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
        assert_eq!(std::fs::read(&out).unwrap(), to_stdout.stdout);
    }
    // A lesson file is not a trace, though it too has a title and a kind.
    let lesson = d.join("lesson.json");
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/lessons/bsp-painter.json")).unwrap();
    std::fs::write(&lesson, &text).unwrap();
    let r = bin()
        .args(["trace", lesson.to_str().unwrap(), "--out", lesson.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(r.status.code(), Some(2));
    assert_eq!(std::fs::read_to_string(&lesson).unwrap(), text);
    assert_eq!(files(&d), vec!["lesson.json".to_string(), "t.json".to_string()]);
}

/// Ctrl-C or SIGTERM during an export removes what it was writing; the
/// old export stays whole (issue 32, item 10).
#[cfg(target_os = "linux")]
#[test]
fn a_signal_during_an_export_leaves_no_temporary_folder() {
    let d = tmp("signal");
    let out = d.join("slides");
    let o = out.to_str().unwrap();
    assert!(
        export(&["bsp-painter", "--out", o, "--size", "320x180", "--frames", "1-3"])
            .status
            .success()
    );
    for sig in ["TERM", "INT"] {
        let mut child = bin()
            .arg("export")
            // (661 frames: seconds of work, long after the signal.)
            .args(["quadtree-image", "--out", o, "--size", "1920x1080"])
            .spawn()
            .unwrap();
        let tmp_of = |d: &Path| {
            std::fs::read_dir(d)
                .unwrap()
                .flatten()
                .find(|e| e.file_name().to_string_lossy().contains(".tmp-"))
        };
        let t = std::time::Instant::now();
        while tmp_of(&d).is_none() && t.elapsed().as_secs() < 60 {
            std::thread::sleep(std::time::Duration::from_millis(5));
        }
        let was = tmp_of(&d).expect("the export started writing").path();
        std::thread::sleep(std::time::Duration::from_millis(300));
        let k = Command::new("kill")
            .args([format!("-{sig}"), child.id().to_string()])
            .status()
            .unwrap();
        assert!(k.success());
        let status = child.wait().unwrap();
        assert!(!status.success(), "{sig}: ended by the signal");
        assert!(!was.exists(), "{sig}: {} was removed", was.display());
        assert_eq!(whole_export(&out), Ok(3), "{sig}: the old export is whole");
    }
}

/// The contact sheet's thumbnails are the export's own slides, shrunk: its
/// shape, preset and theme (issue 33, item 6).
#[test]
fn the_contact_sheet_follows_the_export() {
    let d = tmp("sheet");
    let sheet = |name: &str, extra: &[&str]| {
        let out = d.join(name);
        let mut args = vec!["bsp-front-to-back", "--frames", "1-12", "--out", out.to_str().unwrap()];
        args.extend(extra);
        assert!(export(&args).status.success());
        treestep::render::skia::decode_png(&std::fs::read(out.join("contact-sheet.png")).unwrap()).unwrap()
    };
    // 12 frames in 3 columns of 240 x 180 thumbnails at 4:3.
    let (w, h, _) = sheet("four-three", &["--size", "1024x768"]);
    assert_eq!((w, h), (3 * 252 + 12, 44 + 4 * 212 + 12));
    // The dark theme's background, and a projector thumbnail unlike the
    // screen one.
    let (w, _, dark) = sheet("dark", &["--theme", "dark"]);
    let (_, _, light) = sheet("light", &[]);
    assert!(dark[..3].iter().map(|&c| c as u32).sum::<u32>() < light[..3].iter().map(|&c| c as u32).sum::<u32>());
    let (_, _, hall) = sheet("hall", &["--preset", "projector"]);
    let row = |rgb: &[u8]| rgb[(60 * w * 3) as usize..(61 * w * 3) as usize].to_vec();
    assert_ne!(row(&hall), row(&light), "the projector's thumbnails are its own");
}

/// Every coordinate pair an SVG frame draws: line ends, circle centres,
/// rectangle corners and the points of paths.
fn drawn_points(svg: &str) -> Vec<(f64, f64)> {
    let doc = roxmltree::Document::parse(svg).unwrap();
    let num = |n: &roxmltree::Node, a: &str| n.attribute(a).and_then(|v| v.parse::<f64>().ok());
    let mut pts = Vec::new();
    for n in doc.descendants() {
        match n.tag_name().name() {
            "line" => {
                for (x, y) in [("x1", "y1"), ("x2", "y2")] {
                    if let (Some(x), Some(y)) = (num(&n, x), num(&n, y)) {
                        pts.push((x, y));
                    }
                }
            }
            "circle" => {
                if let (Some(x), Some(y)) = (num(&n, "cx"), num(&n, "cy")) {
                    pts.push((x, y));
                }
            }
            "rect" => {
                if let (Some(x), Some(y), Some(w), Some(h)) =
                    (num(&n, "x"), num(&n, "y"), num(&n, "width"), num(&n, "height"))
                {
                    pts.extend([(x, y), (x + w, y), (x, y + h), (x + w, y + h)]);
                }
            }
            "path" | "polygon" | "polyline" => {
                let d = n.attribute("d").or(n.attribute("points")).unwrap_or("");
                let nums: Vec<f64> = d
                    .split(|c: char| !(c.is_ascii_digit() || c == '.' || c == '-'))
                    .filter_map(|s| s.parse().ok())
                    .collect();
                pts.extend(nums.chunks_exact(2).map(|p| (p[0], p[1])));
            }
            _ => {}
        }
    }
    pts
}

/// The points of a lesson's own geometry, in the world: a BSP lesson's
/// segment ends and eye, a quadtree's points, a grid's corners and ray
/// origin, an AABB lesson's ray origin and its shapes' corners.
fn lesson_points(lesson: &serde_json::Value) -> Vec<(f64, f64)> {
    let xy = |v: &serde_json::Value| (v[0].as_f64().unwrap(), v[1].as_f64().unwrap());
    let mut pts = Vec::new();
    for s in lesson["segments"].as_array().into_iter().flatten() {
        pts.extend([xy(&s["a"]), xy(&s["b"])]);
    }
    if lesson["eye"].is_array() {
        pts.push(xy(&lesson["eye"]));
    }
    for p in lesson["points"].as_array().into_iter().flatten() {
        pts.push(xy(&p["at"]));
    }
    if lesson["kind"] == "grid" {
        let (lo, hi) = (xy(&lesson["bounds"]["min"]), xy(&lesson["bounds"]["max"]));
        pts.extend([lo, hi, (lo.0, hi.1), (hi.0, lo.1)]);
    }
    if lesson["ray"]["origin"].is_array() {
        pts.push(xy(&lesson["ray"]["origin"]));
    }
    // A shape's corners in the world: scaled, turned, then moved.
    for sh in lesson["shapes"].as_array().into_iter().flatten() {
        let t = &sh["transform"];
        let (sx, sy) = if t["scale"].is_array() {
            xy(&t["scale"])
        } else {
            (1.0, 1.0)
        };
        let a = t["rotate_deg"].as_f64().unwrap_or(0.0).to_radians();
        let (tx, ty) = if t["translate"].is_array() {
            xy(&t["translate"])
        } else {
            (0.0, 0.0)
        };
        for v in sh["polygon"].as_array().into_iter().flatten() {
            let (x, y) = xy(v);
            let (x, y) = (x * sx, y * sy);
            pts.push((x * a.cos() - y * a.sin() + tx, x * a.sin() + y * a.cos() + ty));
        }
    }
    pts
}

/// index.json tells each frame's picture: the scene panel in pixels and the
/// world rectangle mapped onto it. Projected through it, every point of the
/// lesson's own geometry is found drawn in the frame's SVG, in both presets,
/// on a lesson of each kind.
#[test]
fn the_index_tells_where_the_world_is_drawn() {
    for name in ["bsp-front-to-back", "quadtree-range", "grid-ray-walk", "aabb-tree-ray"] {
        let lesson: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(format!("{}/lessons/{name}.json", env!("CARGO_MANIFEST_DIR"))).unwrap(),
        )
        .unwrap();
        let want = lesson_points(&lesson);
        assert!(want.len() >= 2, "{name}");
        for preset in ["screen", "projector"] {
            let dir = tmp("view");
            let out = dir.join("f");
            let o = export(&[
                name,
                "--format",
                "svg",
                "--preset",
                preset,
                "--frames",
                "1,3",
                "--out",
                out.to_str().unwrap(),
            ]);
            assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
            let index: serde_json::Value =
                serde_json::from_str(&std::fs::read_to_string(out.join("index.json")).unwrap()).unwrap();
            for e in index["frames"].as_array().unwrap() {
                let v = &e["view"];
                let p: Vec<f64> = v["panel"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|x| x.as_f64().unwrap())
                    .collect();
                let w: Vec<f64> = v["world"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|x| x.as_f64().unwrap())
                    .collect();
                assert!(p[2] > 0.0 && p[3] > 0.0 && w[2] > w[0] && w[3] > w[1], "{name}: {v}");
                // One scale on both axes: the world keeps its shape.
                let (sx, sy) = (p[2] / (w[2] - w[0]), p[3] / (w[3] - w[1]));
                assert!((sx - sy).abs() < 1e-3 * sx, "{name}: {sx} against {sy}");
                let svg = std::fs::read_to_string(out.join(e["file"].as_str().unwrap())).unwrap();
                let drawn = drawn_points(&svg);
                for &(x, y) in &want {
                    let (px, py) = (p[0] + (x - w[0]) * sx, p[1] + (w[3] - y) * sy);
                    assert!(
                        drawn
                            .iter()
                            .any(|&(dx, dy)| (dx - px).abs() <= 1.0 && (dy - py).abs() <= 1.0),
                        "{name} ({preset}) frame {}: ({x}, {y}) should be drawn at ({px:.1}, {py:.1})",
                        e["frame"]
                    );
                }
            }
        }
    }
}

/// A note may go on the frame before its step (`"show": "before"`), for an
/// "ask the room" prompt that the step's own caption would answer; and a
/// note that names no step of the run still lets the lecturer see the steps
/// it could name: `check --steps` lists them and `trace` writes the whole
/// trace, both with the note's error and exit 2.
#[test]
fn a_note_can_come_before_its_step_and_a_wrong_one_shows_the_steps() {
    let d = tmp("note-before");
    let mut l: serde_json::Value =
        serde_json::from_str(treestep::lessons::builtin("bsp-front-to-back").unwrap()).unwrap();
    l["notes"] = serde_json::json!([
        {"at": {"op": "emit", "node": "A"}, "text": "Ask the room: does A show?", "show": "before"},
        {"at": {"op": "emit", "node": "F"}, "text": "F is nearest."}
    ]);
    let file = d.join("before.json");
    std::fs::write(&file, serde_json::to_string_pretty(&l).unwrap()).unwrap();
    let trace = bin().arg("trace").arg(&file).output().unwrap();
    assert!(trace.status.success(), "{}", String::from_utf8_lossy(&trace.stderr));
    let v: serde_json::Value = serde_json::from_slice(&trace.stdout).unwrap();
    let steps = v["steps"].as_array().unwrap();
    let step_of = |node: &str| {
        steps
            .iter()
            .position(|s| s["op"] == "emit" && s["node"] == node)
            .unwrap()
    };
    let out = d.join("f");
    let o = export(&[
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--format",
        "svg",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let index: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("index.json")).unwrap()).unwrap();
    let note_at = |frame: usize| index["frames"][frame - 1]["note"].as_str().map(String::from);
    // Step k is frame k + 2; "before" puts the note on frame k + 1.
    let (a, f) = (step_of("A"), step_of("F"));
    assert_eq!(note_at(a + 1).as_deref(), Some("Ask the room: does A show?"));
    assert_eq!(note_at(a + 2), None);
    assert_eq!(note_at(f + 2).as_deref(), Some("F is nearest."));
    // A note that names no step.
    l["notes"] = serde_json::json!([{"at": {"op": "pop", "node": "Z"}, "text": "Which?"}]);
    std::fs::write(&file, serde_json::to_string_pretty(&l).unwrap()).unwrap();
    let c = bin().args(["check", "--steps"]).arg(&file).output().unwrap();
    assert_eq!(c.status.code(), Some(2));
    let err = String::from_utf8_lossy(&c.stderr);
    assert!(
        err.contains("notes[0].at") && err.contains("no `pop` step has node \"Z\""),
        "{err}"
    );
    let listed = String::from_utf8_lossy(&c.stdout);
    let pops: Vec<&str> = listed.lines().filter(|l| l.contains(r#""op":"pop""#)).collect();
    assert_eq!(
        pops.len(),
        steps.iter().filter(|s| s["op"] == "pop").count(),
        "{listed}"
    );
    assert!(listed.lines().count() == steps.len(), "every step is listed");
    assert!(listed.starts_with("  step 1: {\"op\":"), "{listed}");
    let t = bin().arg("trace").arg(&file).output().unwrap();
    assert_eq!(t.status.code(), Some(2));
    let whole: serde_json::Value = serde_json::from_slice(&t.stdout).expect("the whole trace");
    assert_eq!(whole["steps"].as_array().unwrap().len(), steps.len());
    assert!(String::from_utf8_lossy(&t.stderr).contains("notes[0].at"));
}
