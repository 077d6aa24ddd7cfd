//! The web sandbox in a real browser: the site `web/build.sh` wrote to
//! `dist/`, served here over HTTP and driven in Debian's Chromium by
//! `web/test/browser.mjs` (Playwright), as a student would use it. What the
//! page drew is checked by pixels against tiny-skia's frame of the same
//! lesson, frame and canvas size; what it did (the address, the scene, the
//! files it gave) against the library.
//!
//! Without a built site, Node or Chromium the test says what it skipped,
//! unless `CI` is set: `.ci/run` builds the site and installs both.

mod common;
use common::{distance, have, rgb};
use serde_json::Value;
use std::io::{BufRead, BufReader, Write};
use std::net::TcpListener;
use std::path::{Path, PathBuf};
use std::process::Command;
use treestep::app::{edit, scene_hash, CANVAS_MIN_SCALE};
use treestep::lesson::{self, Lesson};
use treestep::render::{skia, Frames, Preset, Style, ThemeName};
use treestep::run::{self, Budget, Outcome};

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// The built site, or `None` (said) outside CI.
fn site() -> Option<PathBuf> {
    let dist = std::env::var_os("TREESTEP_WEB_DIST")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(ROOT).join("dist"));
    let tools = Path::new(ROOT).join("web/node_modules/playwright-core");
    if dist.join("index.html").is_file() && tools.is_dir() {
        return Some(dist);
    }
    assert!(
        std::env::var_os("CI").is_none(),
        "no site at {} (or no web/node_modules): run web/build.sh first, as .ci/run does",
        dist.display()
    );
    eprintln!("SKIPPED: no site in {}: web/build.sh builds it", dist.display());
    None
}

/// Serves `dir` on a free local port, one thread per request, until the
/// test ends.
fn serve(dir: PathBuf) -> String {
    let listener = TcpListener::bind("127.0.0.1:0").unwrap();
    let port = listener.local_addr().unwrap().port();
    std::thread::spawn(move || {
        for stream in listener.incoming().flatten() {
            let dir = dir.clone();
            std::thread::spawn(move || {
                let mut line = String::new();
                let mut r = BufReader::new(&stream);
                if r.read_line(&mut line).is_err() {
                    return;
                }
                // The rest of the request's head.
                let mut h = String::new();
                while r.read_line(&mut h).is_ok_and(|n| n > 2) {
                    h.clear();
                }
                let path = line.split_whitespace().nth(1).unwrap_or("/");
                let path = path.split(['?', '#']).next().unwrap_or("/");
                let file = if path == "/" {
                    "index.html"
                } else {
                    path.trim_start_matches('/')
                };
                let mut s = &stream;
                let body = (!file.contains(".."))
                    .then(|| std::fs::read(dir.join(file)).ok())
                    .flatten();
                let _ = match body {
                    Some(b) => {
                        let kind = match file.rsplit('.').next() {
                            Some("html") => "text/html; charset=utf-8",
                            Some("js") => "text/javascript",
                            Some("wasm") => "application/wasm",
                            _ => "application/octet-stream",
                        };
                        write!(
                            s,
                            "HTTP/1.1 200 OK\r\nContent-Type: {kind}\r\nContent-Length: {}\r\nCache-Control: no-cache\r\nConnection: close\r\n\r\n",
                            b.len()
                        )
                        .and_then(|_| s.write_all(&b))
                    }
                    None => s.write_all(b"HTTP/1.1 404 Not Found\r\nContent-Length: 0\r\nConnection: close\r\n\r\n"),
                };
            });
        }
    });
    format!("http://127.0.0.1:{port}/")
}

fn browser(base: &str, out: &Path, plan: &Value) -> Value {
    let st = Command::new("node")
        .current_dir(Path::new(ROOT).join("web"))
        .arg("test/browser.mjs")
        .arg(base)
        .arg(out)
        .arg(plan.to_string())
        .status()
        .expect("node runs");
    assert!(st.success(), "web/test/browser.mjs failed");
    let r: Value = serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).unwrap()).unwrap();
    for (name, v) in r.as_object().unwrap() {
        assert!(v.get("failed").is_none(), "{name}: {}", v["failed"]);
    }
    r
}

fn open(name: &str) -> (Lesson, Outcome) {
    treestep::lessons::open(Some(name), Budget::default()).unwrap()
}

/// The default lesson with its eye moved and a new title: a scene no
/// shipped lesson has.
fn edited() -> (String, Lesson, Outcome) {
    let mut v: Value = serde_json::from_str(treestep::lessons::builtin(treestep::lessons::DEFAULT).unwrap()).unwrap();
    v["eye"] = serde_json::json!([2.5, 1.5]);
    v["title"] = "An edited scene, shared".into();
    let text = serde_json::to_string_pretty(&v).unwrap();
    let l = lesson::parse(&text, "edited.json").unwrap();
    let o = run::try_run(&l, Budget::default()).unwrap();
    (text, l, o)
}

/// Where the page drew its canvas, and the size: `data-view`.
fn view(state: &Value) -> (u32, u32, u32, u32) {
    let v: Vec<u32> = state["view"]
        .as_str()
        .unwrap()
        .split(' ')
        .map(|x| x.parse::<f32>().unwrap().round() as u32)
        .collect();
    (v[0], v[1], v[2], v[3])
}

/// The style the canvas draws with at this size (the app's own).
fn canvas_style(w: u32, h: u32, theme: &str) -> Style {
    Style {
        width: w,
        height: h,
        theme: if theme == "dark" {
            ThemeName::Dark
        } else {
            ThemeName::Light
        }
        .theme(),
        hot: None,
        pin: None,
        split: Default::default(),
        min_scale: CANVAS_MIN_SCALE,
        preset: Preset::Screen,
        panels: None,
        notes: false,
    }
}

fn frame_rgb(l: &Lesson, o: &Outcome, frame: usize, style: &Style) -> Vec<u8> {
    let mut f = Frames::new(l, o);
    f.seek(frame);
    rgb(&skia::render(&f.draw(style)))
}

/// The canvas's part of a screenshot, as RGB.
fn crop(shot: &Path, (x, y, w, h): (u32, u32, u32, u32)) -> Vec<u8> {
    let (sw, sh, px) = skia::decode_png(&std::fs::read(shot).unwrap()).unwrap();
    let channels = px.len() / (sw * sh) as usize;
    let mut out = Vec::with_capacity((w * h * 3) as usize);
    for row in y..y + h {
        for col in x..x + w {
            let i = (row * sw + col) as usize * channels;
            out.extend_from_slice(&px[i..i + 3]);
        }
    }
    out
}

/// Checks that the screenshot's canvas shows frame `frame` of the lesson:
/// it is near tiny-skia's drawing of that frame, and clearly nearer than to
/// `control` (another frame or scene) and to an empty canvas.
fn shows(shot: &Path, state: &Value, want: (&Lesson, &Outcome, usize), control: (&Lesson, &Outcome, usize)) {
    let v = view(state);
    let style = canvas_style(v.2, v.3, state["theme"].as_str().unwrap());
    let got = crop(shot, v);
    let w = v.2 as usize;
    let right = distance(&got, &frame_rgb(want.0, want.1, want.2, &style), w);
    let other = distance(&got, &frame_rgb(control.0, control.1, control.2, &style), w);
    let bg = style.theme.background;
    let blank: Vec<u8> = (0..got.len() / 3).flat_map(|_| [bg.0, bg.1, bg.2]).collect();
    let empty = distance(&got, &blank, w);
    eprintln!(
        "{}: right frame {:.2} mean, {:.3}% far; control {:.2}, {:.3}%; blank {:.2}, {:.3}%",
        shot.display(),
        right.0,
        right.1 * 100.0,
        other.0,
        other.1 * 100.0,
        empty.0,
        empty.1 * 100.0
    );
    assert!(right.1 < 0.01, "the canvas is not that frame: {right:?}");
    assert!(
        right.1 * 2.0 < other.1,
        "the canvas is as near another frame: {right:?} {other:?}"
    );
    assert!(right.1 * 5.0 < empty.1, "the canvas is near blank: {right:?} {empty:?}");
}

fn num(v: &Value) -> usize {
    v.as_str().unwrap().parse().unwrap()
}

#[test]
fn the_site_works_in_chromium_as_a_student_meets_it() {
    let Some(dist) = site() else { return };
    if !have("chromium", "chromium") || !have("node", "nodejs") {
        return;
    }
    let dir = common::Scratch::new("web");
    let out: &Path = &dir;
    let base = serve(dist.clone());

    // Size: everything a first visit fetches, gzip-compressed.
    let mut gz = 0;
    for f in ["index.html", "treestep.js", "treestep_bg.wasm", "sw.js"] {
        let b = std::fs::read(dist.join(f)).unwrap();
        gz += miniz_oxide::deflate::compress_to_vec(&b, 9).len() + 18;
    }
    eprintln!("a first visit fetches {gz} bytes gzip-compressed");
    assert!(gz <= 3 << 20, "a first visit is {gz} bytes gzip-compressed, over 3 MB");

    let (text, l, o) = edited();
    let file = out.join("edited.json");
    std::fs::write(&file, &text).unwrap();
    let want_scene = format!("{:016x}", scene_hash(&edit::to_json(&l)));
    let made = Command::new(env!("CARGO_BIN_EXE_treestep"))
        .args(["link", file.to_str().unwrap(), "--frame", "5", "--page", &base])
        .output()
        .unwrap();
    assert!(made.status.success(), "{}", String::from_utf8_lossy(&made.stderr));
    let link = String::from_utf8(made.stdout).unwrap().trim().to_string();
    let r = browser(
        &base,
        out,
        &serde_json::json!({"link": link, "lesson": file, "only": ["first", "slop", "link", "cut", "share", "files", "drop", "tablet"]}),
    );
    let (dl, dout) = open(treestep::lessons::DEFAULT);

    // The default lesson at frame 1, drawn within 3 s of navigation.
    let first = &r["first"];
    assert_eq!(first["lesson"], treestep::lessons::DEFAULT);
    assert_eq!(first["frame"], "1");
    assert_eq!(first["error"], "");
    assert_eq!(first["errors"], serde_json::json!([]), "the page threw");
    let ms = num(&first["firstFrameMs"]);
    eprintln!("first frame {ms} ms after navigation");
    assert!(ms <= 3000, "the first frame came {ms} ms after navigation");
    shows(&out.join("first.png"), first, (&dl, &dout, 0), (&dl, &dout, 3));
    // Three presses of the right arrow: frame 4, and the address follows.
    assert_eq!(first["stepped"]["frame"], "4");
    let hash = first["stepped"]["hash"].as_str().unwrap();
    assert_eq!(hash, format!("#lesson={}&frame=4", treestep::lessons::DEFAULT));
    // A new address typed into the same tab opens its place.
    assert_eq!(first["typed"]["lesson"], "grid-ray-walk");
    assert_eq!(first["typed"]["frame"], "2");

    // A deep link into another lesson.
    let slop = &r["slop"];
    let (sl, so) = open("aabb-hierarchy-slop");
    assert_eq!(slop["lesson"], "aabb-hierarchy-slop");
    assert_eq!(slop["frame"], "20");
    shows(&out.join("slop.png"), slop, (&sl, &so, 19), (&sl, &so, 18));

    // A link carrying an edited scene shows that scene, not the shipped one.
    let lk = &r["link"];
    assert_eq!(lk["scene"], want_scene.as_str());
    assert_eq!(lk["frame"], "5");
    assert_eq!(lk["error"], "");
    shows(&out.join("link.png"), lk, (&l, &o, 4), (&dl, &dout, 4));

    // A link cut short: the default lesson, and the reason.
    let cut = &r["cut"];
    assert_eq!(cut["lesson"], treestep::lessons::DEFAULT);
    let e = cut["error"].as_str().unwrap();
    assert!(e.contains("cut short"), "{e}");

    // Share copies a link that opens the same scene at the same frame.
    let sh = &r["share"];
    let copied = sh["copied"].as_str().unwrap();
    assert!(copied.starts_with(&base) && copied.contains("#scene="), "{copied}");
    assert_eq!(sh["after"]["scene"], want_scene.as_str());
    assert_eq!(sh["after"]["frame"], sh["before"]["frame"]);
    assert_eq!(sh["after"]["error"], "");

    // Open (the picker), Save and Frame PNG (downloads), the autosave, offline.
    let f = &r["files"];
    assert_eq!(f["opened"]["scene"], want_scene.as_str());
    assert_eq!(f["opened"]["lesson"], "edited.json");
    let saved = std::fs::read_to_string(out.join("saved.json")).unwrap();
    let back = lesson::parse(&saved, "saved.json").unwrap();
    assert_eq!(edit::to_json(&back), edit::to_json(&l), "the download is not the scene");
    assert_eq!(f["saved"], "edited.json");
    let (pw, ph, png) = skia::decode_png(&std::fs::read(out.join("frame.png")).unwrap()).unwrap();
    assert_eq!((pw, ph), (1280, 720));
    let channels = png.len() / (pw * ph) as usize;
    let png: Vec<u8> = png.chunks_exact(channels).flat_map(|p| [p[0], p[1], p[2]]).collect();
    let mut st = canvas_style(1280, 720, f["opened"]["theme"].as_str().unwrap());
    st.min_scale = 0.0;
    let d = distance(&png, &frame_rgb(&l, &o, 0, &st), 1280);
    assert!(d.1 < 0.001, "the downloaded PNG is not the frame: {d:?}");
    assert_eq!(
        f["reloaded"]["scene"],
        want_scene.as_str(),
        "the autosave was lost on reload"
    );
    assert_eq!(f["offline"]["lesson"], "grid-ray-walk");
    assert_eq!(f["offline"]["frame"], "3");

    // A lesson file dropped on the page opens.
    let dr = &r["drop"];
    assert_eq!(dr["dropped"]["scene"], want_scene.as_str());
    assert_eq!(dr["dropped"]["lesson"], "dropped.json");
    assert_eq!(dr["dropped"]["error"], "");

    // A tablet starts with the canvas whole, the side panel hidden.
    let tab = &r["tablet"];
    assert_eq!(
        (tab["lesson"].as_str(), tab["frame"].as_str()),
        (Some("quadtree-nearest"), Some("12"))
    );
    let (_, _, tw, _) = view(tab);
    assert!(tw >= 1000, "the canvas is {tw} wide in a 1024 wide tablet");
    assert!(
        !tab["buttons"].as_str().unwrap().contains("open"),
        "the side panel shows"
    );

    // Touch: a tap is a click, and a drag moves the eye.
    let v = view(first);
    let style = canvas_style(v.2, v.3, first["theme"].as_str().unwrap());
    let mut fr = Frames::new(&dl, &dout);
    fr.seek(1);
    let m = fr.draw(&style).scene.unwrap();
    let eye = match &dl.scene {
        treestep::lesson::Scene::Bsp(b) => b.eye.0,
        _ => unreachable!("the default lesson is a BSP scene"),
    };
    let at = m.to_screen(eye);
    let (x0, y0) = (v.0 as f32 + at.x, v.1 as f32 + at.y);
    let (x1, y1) = (x0 + 60.0, y0 - 40.0);
    let target = m.to_world(treestep::render::display::Pt::new(x1 - v.0 as f32, y1 - v.1 as f32));
    // A segment's end, held still and then rested on before a drag.
    let end = match &dl.scene {
        treestep::lesson::Scene::Bsp(b) => b.segments.0[0].a.0,
        _ => unreachable!(),
    };
    let at = m.to_screen(end);
    let (hx, hy) = (v.0 as f32 + at.x, v.1 as f32 + at.y);
    let (tx, ty) = (hx + 50.0, hy + 30.0);
    let end_to = m.to_world(treestep::render::display::Pt::new(tx - v.0 as f32, ty - v.1 as f32));
    let t = browser(
        &base,
        out,
        &serde_json::json!({"only": ["touch"], "drag": [x0, y0, x1, y1], "hold": [hx, hy, tx, ty]}),
    );
    let t = &t["touch"];
    assert_eq!(t["tapped"]["frame"], "2", "a tap on Forward did not step");
    let saved: Value = serde_json::from_str(t["dragged"]["autosave"].as_str().unwrap()).unwrap();
    let moved = lesson::parse(saved["lesson"].as_str().unwrap(), "autosave").unwrap();
    let now = match &moved.scene {
        treestep::lesson::Scene::Bsp(b) => b.eye.0,
        _ => unreachable!(),
    };
    let px = m.to_screen(now).distance(m.to_screen(target));
    assert!(
        px < 3.0,
        "the eye went to {now:?}, {px:.1} px from where the finger let go ({target:?})"
    );
    // A finger held still for 1.2 s deletes nothing (issue 32, item 4): no
    // edit, so nothing autosaved and the scene as it was.
    let segments = |saved: &Value| match lesson::parse(saved["lesson"].as_str().unwrap(), "autosave")
        .unwrap()
        .scene
    {
        treestep::lesson::Scene::Bsp(b) => b.segments.0,
        _ => unreachable!(),
    };
    let held = &t["held"];
    assert_eq!(held["scene"], t["st"]["scene"], "a held finger changed the scene");
    if let Some(a) = held["autosave"].as_str() {
        let kept = segments(&serde_json::from_str(a).unwrap());
        assert_eq!(kept.len(), dl_segments(&dl), "a held finger deleted a segment");
    }
    // A finger that rests, then drags, moves the end it rests on.
    let rested: Value = serde_json::from_str(t["rested"]["autosave"].as_str().expect("the drag autosaved")).unwrap();
    let segs = segments(&rested);
    assert_eq!(segs.len(), dl_segments(&dl), "a resting finger deleted a segment");
    let px = m.to_screen(segs[0].a.0).distance(m.to_screen(end_to));
    assert!(
        px < 3.0,
        "the end went to {:?}, {px:.1} px from where the finger let go",
        segs[0].a.0
    );
}

fn dl_segments(l: &Lesson) -> usize {
    match &l.scene {
        treestep::lesson::Scene::Bsp(b) => b.segments.0.len(),
        _ => unreachable!(),
    }
}
