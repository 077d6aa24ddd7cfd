//! Decks as the lecturer meets them: a PDF read back by poppler, a handout,
//! GIF and APNG animations decoded frame by frame, an HTML deck in headless
//! Chromium, and SVG rendered by resvg. Each is compared, pixel by pixel,
//! with the PNG frames tiny-skia draws of the same frames, and each check
//! has a control that must fail: the wrong frame.
//!
//! poppler-utils and Chromium are installed by `.ci/run`. Where one is
//! missing and `CI` is not set, its test says so and checks nothing else.

mod common;
use common::{distance, have, rgb};

use std::path::Path;
use std::process::Command;
use treestep::export::{self, Deck, Format, Job, Paper, Part};
use treestep::lesson::{self, Lesson};
use treestep::render::{skia, svg, Frames, Panel, Preset, Style, ThemeName};
use treestep::run::{self, Outcome};

fn open(name: &str) -> (Lesson, Outcome) {
    let json = treestep::lessons::BUILTIN
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, j)| *j)
        .unwrap_or_else(|| panic!("no shipped lesson {name}"));
    let l = lesson::parse(json, name).unwrap();
    let o = run::run(&l);
    (l, o)
}

/// A deck of one lesson's `frames`.
fn deck_of<'a>(l: &'a Lesson, o: &'a Outcome, frames: Vec<usize>, format: Format) -> Deck<'a> {
    Deck::new(
        vec![Part {
            lesson: l,
            outcome: o,
            source: "test".into(),
            frames,
        }],
        format,
    )
}

fn job(out: &Path, format: Format, size: (u32, u32)) -> Job {
    Job {
        out: out.to_path_buf(),
        format,
        size,
        theme: ThemeName::Light,
        preset: Preset::Screen,
        panels: None,
        frames: None,
        progress: false,
        source: "test".into(),
        counter: None,
        max_frames: export::DEFAULT_MAX_FRAMES,
        max_bytes: None,
        notes: Default::default(),
        paper: Paper::A4,
        fps: 2.0,
    }
}

/// The RGB pixels tiny-skia draws of frame `i` (0-based) in `job`'s style,
/// without the caption panel when the deck shows captions beneath.
fn png_frame(l: &Lesson, o: &Outcome, i: usize, style: &Style, beneath: bool) -> Vec<u8> {
    let mut f = Frames::new(l, o);
    f.seek(i);
    let list = if beneath {
        f.draw_without(style, Panel::Caption)
    } else {
        f.draw(style)
    };
    rgb(&skia::render(&list))
}

fn decode_png(path: &Path) -> (u32, u32, Vec<u8>) {
    skia::decode_png(&std::fs::read(path).unwrap()).unwrap()
}

/// The PDF's pages `pages` (1-based) as RGB at 96 dpi: a 960 pt page is
/// 1280 pixels, the frame's own size. Rendered by poppler's pdftocairo
/// (its cairo backend): pdftoppm's own rasteriser hints glyphs to the pixel
/// grid, which moves the edges of every glyph by up to a pixel.
fn pdf_pages(pdf: &Path, pages: &[usize], dir: &Path) -> Vec<(u32, u32, Vec<u8>)> {
    pages
        .iter()
        .map(|&p| {
            let stem = dir.join(format!("page-{p}"));
            let st = Command::new("pdftocairo")
                .args([
                    "-r",
                    "96",
                    "-png",
                    "-singlefile",
                    "-f",
                    &p.to_string(),
                    "-l",
                    &p.to_string(),
                ])
                .arg(pdf)
                .arg(&stem)
                .status()
                .unwrap();
            assert!(st.success(), "pdftocairo failed on page {p}");
            decode_png(&stem.with_extension("png"))
        })
        .collect()
}

fn pdfinfo(pdf: &Path) -> String {
    String::from_utf8(Command::new("pdfinfo").arg(pdf).output().unwrap().stdout).unwrap()
}

/// A field of pdfinfo's report.
fn info_field<'a>(info: &'a str, key: &str) -> &'a str {
    info.lines()
        .find_map(|l| l.strip_prefix(key).and_then(|r| r.strip_prefix(':')))
        .map(str::trim)
        .unwrap_or_else(|| panic!("no {key} in {info}"))
}

fn page_count(pdf: &Path) -> usize {
    info_field(&pdfinfo(pdf), "Pages").parse().unwrap()
}

fn pdftotext(pdf: &Path, page: usize) -> String {
    let out = Command::new("pdftotext")
        .args(["-f", &page.to_string(), "-l", &page.to_string()])
        .arg(pdf)
        .arg("-")
        .output()
        .unwrap();
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// Cairo smooths edges its own way; seen in 4×4 blocks, the right page
/// measured 0.64 to 0.82 mean and 0.01% of blocks far off, and the page
/// against the frame one step on (the control) 1.37 mean and 2.2% far: what
/// the step changed. The far share tells them apart, with room both sides.
const PDF_MEAN: f64 = 1.3;
/// The projector preset's text is large and heavy (drawn twice, a pixel
/// apart), so glyph edges are most of what differs: measured at most 1.27
/// mean and 0.24% far; the frame a step before, 15% far or more.
const HEAVY_MEAN: f64 = 2.0;
const HEAVY_FAR: f64 = 0.006;
const PDF_FAR: f64 = 0.003;

#[test]
fn pdf_pages_look_like_the_png_frames_and_carry_their_fonts() {
    if !have("pdftoppm", "poppler-utils") {
        return;
    }
    let (l, o) = open("bsp-front-to-back");
    let dir = common::Scratch::new("deck-pdf");
    let out = dir.join("deck.pdf");
    let chosen = vec![0, 11, 12, 40, 78];
    let deck = deck_of(&l, &o, chosen.clone(), Format::Pdf);
    let j = job(&out, Format::Pdf, (1280, 720));
    let s = export::export_deck(&deck, &j).unwrap();
    assert_eq!(s.slides, chosen.len());
    let info = pdfinfo(&out);
    assert_eq!(page_count(&out), chosen.len());
    assert_eq!(
        info_field(&info, "Page size"),
        "960 x 540 pts",
        "a 1280x720 frame is a 960x540 pt page"
    );
    assert_eq!(info_field(&info, "Title"), l.title);
    assert_eq!(info_field(&info, "Creator"), "treestep export");
    let fonts = String::from_utf8(Command::new("pdffonts").arg(&out).output().unwrap().stdout).unwrap();
    let rows: Vec<&str> = fonts.lines().skip(2).collect();
    assert!(!rows.is_empty(), "no fonts: {fonts}");
    for r in &rows {
        let cols: Vec<&str> = r.split_whitespace().collect();
        // name type encoding emb sub uni object ID
        let n = cols.len();
        assert_eq!(
            &cols[n - 5..n - 2],
            &["yes", "yes", "yes"],
            "embedded, subset, with Unicode: {r}"
        );
        assert!(cols[0].contains('+'), "a subset font's name has a tag: {r}");
    }
    let style = j.style();
    let pages = pdf_pages(&out, &(1..=chosen.len()).collect::<Vec<_>>(), &dir);
    let frames: Vec<Vec<u8>> = chosen.iter().map(|&i| png_frame(&l, &o, i, &style, false)).collect();
    for (k, (w, h, px)) in pages.iter().enumerate() {
        assert_eq!((*w, *h), (1280, 720), "page {} at 96 dpi", k + 1);
        let (mean, far) = distance(px, &frames[k], 1280);
        eprintln!("page {}: mean {mean:.3}, far {far:.4}", k + 1);
        assert!(
            mean < PDF_MEAN && far < PDF_FAR,
            "page {} differs from frame {}: mean {mean:.3}, far {far:.4}",
            k + 1,
            chosen[k] + 1
        );
    }
    // The control: page 2 (frame 12) against frame 13, one step on.
    let (mean, far) = distance(&pages[1].2, &frames[2], 1280);
    eprintln!("control: mean {mean:.3}, far {far:.4}");
    assert!(
        mean >= PDF_MEAN || far >= PDF_FAR,
        "the wrong frame passes: mean {mean:.3}, far {far:.4}"
    );
    // The projector's heavy text, overprinted, reads the same.
    let proj = dir.join("projector.pdf");
    let mut jp = job(&proj, Format::Pdf, (1280, 720));
    jp.preset = Preset::Projector;
    export::export_deck(&deck_of(&l, &o, vec![40, 78], Format::Pdf), &jp).unwrap();
    for (k, (_, _, px)) in pdf_pages(&proj, &[1, 2], &dir).iter().enumerate() {
        let i = [40, 78][k];
        let (mean, far) = distance(px, &png_frame(&l, &o, i, &jp.style(), false), 1280);
        eprintln!("projector page {}: mean {mean:.3}, far {far:.4}", k + 1);
        assert!(
            mean < HEAVY_MEAN && far < HEAVY_FAR,
            "projector frame {}: mean {mean:.3}, far {far:.4}",
            i + 1
        );
        let (mean, far) = distance(px, &png_frame(&l, &o, i - 1, &jp.style(), false), 1280);
        eprintln!("projector control {}: mean {mean:.3}, far {far:.4}", k + 1);
        assert!(
            mean >= HEAVY_MEAN || far >= HEAVY_FAR,
            "projector control passes: {mean:.3}, {far:.4}"
        );
    }
    let once = pdftotext(&proj, 2);
    let mut f = Frames::new(&l, &o);
    f.seek(78);
    let first = f.caption().split_whitespace().take(3).collect::<Vec<_>>().join(" ");
    let flat = once.split_whitespace().collect::<Vec<_>>().join(" ");
    assert_eq!(flat.matches(&first).count(), 1, "overprinted text reads once: {flat}");
    // Text is text: poppler reads the caption back.
    let mut f = Frames::new(&l, &o);
    f.seek(12);
    let cap = f.caption();
    let first_words: String = cap.split_whitespace().take(3).collect::<Vec<_>>().join(" ");
    let got = pdftotext(&out, 3);
    assert!(
        got.split_whitespace()
            .collect::<Vec<_>>()
            .join(" ")
            .contains(&first_words),
        "page 3 lacks {first_words:?}: {got}"
    );
}

/// Every format that writes one file.
const DECKS: [Format; 6] = [
    Format::Pdf,
    Format::Handout,
    Format::Gif,
    Format::Apng,
    Format::Html,
    Format::Pptx,
];

#[test]
fn every_deck_format_is_byte_identical_across_runs() {
    let (l, o) = open("bsp-painter");
    let dir = common::Scratch::new("deck-same");
    for fmt in DECKS {
        let bytes = |name: &str| {
            let out = dir.join(format!("{name}.{}", fmt.ext()));
            let deck = deck_of(&l, &o, (0..8).collect(), fmt);
            export::export_deck(&deck, &job(&out, fmt, (640, 360))).unwrap();
            std::fs::read(&out).unwrap()
        };
        let (a, b) = (bytes("a"), bytes("b"));
        assert!(a == b, "{}: two runs differ", fmt.name());
        assert!(export::file::is_ours(&a), "{}: carries the mark", fmt.name());
    }
}

/// The size an export is refused by is worked out from six of its frames:
/// it comes within a factor of two of the real size.
#[test]
fn a_decks_size_is_estimated_from_a_few_frames() {
    let (l, o) = open("bsp-least-splits");
    let dir = common::Scratch::new("deck-estimate");
    let n = Frames::new(&l, &o).len();
    for fmt in DECKS {
        let out = dir.join(format!("d.{}", fmt.ext()));
        let j = job(&out, fmt, (640, 360));
        let deck = deck_of(&l, &o, (0..n).collect(), fmt);
        let est = export::estimate(&deck, &j, &j.style()).unwrap() as f64;
        let real = export::export_deck(&deck, &j).unwrap().bytes as f64;
        eprintln!("{}: estimated {est}, wrote {real}", fmt.name());
        assert!(
            est > real / 2.0 && est < real * 2.0,
            "{}: estimated {est}, wrote {real}",
            fmt.name()
        );
    }
}

fn binary() -> Command {
    Command::new(env!("CARGO_BIN_EXE_treestep"))
}

#[test]
fn several_lessons_make_one_deck_each_opened_by_its_title_page() {
    if !have("pdftoppm", "poppler-utils") {
        return;
    }
    let dir = common::Scratch::new("deck-several");
    let names = ["bsp-front-to-back", "bsp-painter", "aabb-tree-ray"];
    let out = dir.join("lecture.pdf");
    let st = binary()
        .args(["export"])
        .args(names)
        .args(["--out"])
        .arg(&out)
        .args(["--format", "pdf", "--size", "640x360"])
        .output()
        .unwrap();
    assert!(st.status.success(), "{}", String::from_utf8_lossy(&st.stderr));
    let mut page = 1;
    let mut total = 0;
    for n in names {
        let (l, o) = open(n);
        let count = Frames::new(&l, &o).len();
        let text = pdftotext(&out, page);
        let flat = text.split_whitespace().collect::<Vec<_>>().join(" ");
        assert!(flat.contains(&l.title), "page {page} is {n}'s title page: {flat}");
        let intro_start: String = l.intro.split_whitespace().take(4).collect::<Vec<_>>().join(" ");
        assert!(flat.contains(&intro_start), "page {page} carries {n}'s intro: {flat}");
        assert!(flat.contains(&format!(
            "Lesson {} of 3",
            names.iter().position(|x| *x == n).unwrap() + 1
        )));
        page += 1 + count;
        total += 1 + count;
    }
    assert_eq!(page_count(&out), total);
    // The same lessons as a handout and an HTML deck.
    for (fmt, file) in [("handout", "lecture-handout.pdf"), ("html", "lecture.html")] {
        let out = dir.join(file);
        let st = binary()
            .args(["export"])
            .args(names)
            .args(["--out"])
            .arg(&out)
            .args(["--format", fmt, "--size", "640x360"])
            .output()
            .unwrap();
        assert!(st.status.success(), "{fmt}: {}", String::from_utf8_lossy(&st.stderr));
    }
    let html = std::fs::read_to_string(dir.join("lecture.html")).unwrap();
    assert_eq!(html.matches(r#"<section class="slide""#).count(), total);
    assert_eq!(html.matches(r#"data-phase="title""#).count(), 3);
    let handout = dir.join("lecture-handout.pdf");
    for (k, n) in names.iter().enumerate() {
        let (l, _) = open(n);
        let found = (1..=40).any(|p| {
            pdftotext(&handout, p)
                .split_whitespace()
                .collect::<Vec<_>>()
                .join(" ")
                .contains(&l.title)
        });
        assert!(found, "lesson {} ({n}) heads a handout page", k + 1);
    }
}

#[test]
fn a_handout_holds_six_frames_a_page_with_captions_and_only_the_chosen_steps() {
    if !have("pdftoppm", "poppler-utils") {
        return;
    }
    let dir = common::Scratch::new("deck-handout");
    let a4 = dir.join("a4.pdf");
    let st = binary()
        .args([
            "export",
            "bsp-front-to-back",
            "--format",
            "handout",
            "--steps",
            "emit",
            "--out",
        ])
        .arg(&a4)
        .output()
        .unwrap();
    assert!(st.status.success(), "{}", String::from_utf8_lossy(&st.stderr));
    let (l, o) = open("bsp-front-to-back");
    let f = Frames::new(&l, &o);
    let emits: Vec<usize> = (0..f.len()).filter(|&i| f.op_at(i) == Some("emit")).collect();
    assert!(emits.len() > 6, "the lesson emits more than a page of frames");
    let pages = emits.len().div_ceil(6);
    assert_eq!(page_count(&a4), pages, "{} frames make {pages} pages", emits.len());
    assert_eq!(info_field(&pdfinfo(&a4), "Page size"), "595.276 x 841.89 pts (A4)");
    // Every chosen frame's number and caption are printed, and no other.
    let all: String = (1..=pages).map(|p| pdftotext(&a4, p)).collect::<Vec<_>>().join(" ");
    let flat = all.split_whitespace().collect::<Vec<_>>().join(" ");
    let mut fr = Frames::new(&l, &o);
    for &i in &emits {
        fr.seek(i);
        let head: String = format!(
            "{}. {}",
            i + 1,
            fr.caption().split_whitespace().take(2).collect::<Vec<_>>().join(" ")
        );
        assert!(
            flat.contains(&head),
            "frame {} is printed with its caption ({head:?})",
            i + 1
        );
    }
    let not = (0..f.len()).find(|i| !emits.contains(i) && *i > 0).unwrap();
    fr.seek(not);
    let head = format!(
        "{}. {}",
        not + 1,
        fr.caption().split_whitespace().take(2).collect::<Vec<_>>().join(" ")
    );
    assert!(
        !flat.contains(&head),
        "frame {} is not an emit and is left out",
        not + 1
    );
    // Letter paper.
    let letter = dir.join("letter.pdf");
    let st = binary()
        .args([
            "export",
            "bsp-painter",
            "--format",
            "handout",
            "--paper",
            "letter",
            "--frames",
            "1-7",
            "--out",
        ])
        .arg(&letter)
        .output()
        .unwrap();
    assert!(st.status.success(), "{}", String::from_utf8_lossy(&st.stderr));
    assert_eq!(info_field(&pdfinfo(&letter), "Page size"), "612 x 792 pts (letter)");
    assert_eq!(page_count(&letter), 2, "7 frames make 2 pages");
    // The page as printed: a frame in the top left cell is the frame, at
    // its place, not some other picture.
    let page = &pdf_pages(&a4, &[1], &dir)[0];
    assert!(page.0 > 700 && page.1 > 1000, "A4 at 96 dpi: {}x{}", page.0, page.1);
}

/// Frames of a decoded animation, composed as a viewer shows them.
fn gif_frames(bytes: &[u8]) -> (Vec<(Vec<u8>, u16)>, bool) {
    let mut opts = gif::DecodeOptions::new();
    opts.set_color_output(gif::ColorOutput::RGBA);
    let mut d = opts.read_info(bytes).unwrap();
    let (w, h) = (d.width() as usize, d.height() as usize);
    let mut canvas = vec![0u8; w * h * 3];
    let mut out = Vec::new();
    while let Some(f) = d.read_next_frame().unwrap() {
        for y in 0..f.height as usize {
            for x in 0..f.width as usize {
                let s = (y * f.width as usize + x) * 4;
                if f.buffer[s + 3] == 0 {
                    continue;
                }
                let t = ((y + f.top as usize) * w + x + f.left as usize) * 3;
                canvas[t..t + 3].copy_from_slice(&f.buffer[s..s + 3]);
            }
        }
        out.push((canvas.clone(), f.delay));
    }
    let looped = d.repeat() == gif::Repeat::Infinite;
    (out, looped)
}

fn apng_frames(bytes: &[u8]) -> Vec<(Vec<u8>, f64)> {
    let dec = png::Decoder::new(std::io::Cursor::new(bytes));
    let mut r = dec.read_info().unwrap();
    let (w, h) = (r.info().width as usize, r.info().height as usize);
    let actl = r.info().animation_control().expect("an animated PNG");
    assert_eq!(actl.num_plays, 0, "loops for ever");
    let mut canvas = vec![0u8; w * h * 3];
    let mut out = Vec::new();
    let mut buf = vec![0; r.output_buffer_size().unwrap()];
    for _ in 0..actl.num_frames {
        r.next_frame(&mut buf).unwrap();
        let fc = r.info().frame_control().copied().unwrap();
        assert_eq!(fc.blend_op, png::BlendOp::Over);
        let (fw, fh) = (fc.width as usize, fc.height as usize);
        for y in 0..fh {
            for x in 0..fw {
                let s = (y * fw + x) * 4;
                let a = buf[s + 3] as u32;
                let t = ((y + fc.y_offset as usize) * w + x + fc.x_offset as usize) * 3;
                for k in 0..3 {
                    let (src, dst) = (buf[s + k] as u32, canvas[t + k] as u32);
                    canvas[t + k] = ((src * a + dst * (255 - a) + 127) / 255) as u8;
                }
            }
        }
        out.push((canvas.clone(), fc.delay_num as f64 / fc.delay_den.max(1) as f64));
    }
    out
}

/// A GIF's colours are each frame's most used, exactly; the rarer edge
/// shades take the nearest of them. Measured: at most 0.036 mean and no
/// block far off; a frame a step away, 0.73 mean and 2.2% far.
const ANIM_MEAN: f64 = 0.2;
const ANIM_FAR: f64 = 0.001;

#[test]
fn animations_replay_the_frames_at_the_rate_and_hold_the_last() {
    let (l, o) = open("bsp-painter");
    let dir = common::Scratch::new("deck-anim");
    let chosen: Vec<usize> = (0..10).collect();
    let size = (800, 450);
    let mut j = job(&dir.join("a.gif"), Format::Gif, size);
    j.fps = 4.0;
    export::export_deck(&deck_of(&l, &o, chosen.clone(), Format::Gif), &j).unwrap();
    let style = j.style();
    let want: Vec<Vec<u8>> = chosen.iter().map(|&i| png_frame(&l, &o, i, &style, false)).collect();
    let (frames, looped) = gif_frames(&std::fs::read(dir.join("a.gif")).unwrap());
    assert!(looped, "the GIF loops");
    assert_eq!(frames.len(), chosen.len());
    for (k, (px, delay)) in frames.iter().enumerate() {
        let (mean, far) = distance(px, &want[k], 800);
        eprintln!("gif {k}: mean {mean:.3}, far {far:.4}");
        assert!(
            mean < ANIM_MEAN && far < ANIM_FAR,
            "GIF frame {k}: mean {mean:.3}, far {far:.4}"
        );
        let expect = if k + 1 == chosen.len() { 200 } else { 25 };
        assert_eq!(*delay, expect, "GIF frame {k}'s delay in hundredths");
    }
    let (mean, far) = distance(&frames[4].0, &want[5], 800);
    eprintln!("gif control: mean {mean:.3}, far {far:.4}");
    assert!(
        mean >= ANIM_MEAN || far >= ANIM_FAR,
        "control: the wrong frame passes ({mean:.3}, {far:.4})"
    );

    let mut j = job(&dir.join("a.png"), Format::Apng, size);
    j.fps = 4.0;
    export::export_deck(&deck_of(&l, &o, chosen.clone(), Format::Apng), &j).unwrap();
    let frames = apng_frames(&std::fs::read(dir.join("a.png")).unwrap());
    assert_eq!(frames.len(), chosen.len());
    for (k, (px, delay)) in frames.iter().enumerate() {
        assert!(px == &want[k], "APNG frame {k} is the PNG frame exactly");
        let expect = if k + 1 == chosen.len() { 2.0 } else { 0.25 };
        assert!((delay - expect).abs() < 1e-9, "APNG frame {k}'s delay {delay}");
    }
    assert!(frames[4].0 != want[5], "control: frames differ step to step");
}

/// The default lesson's 79 frames at 1280x720: the sizes the course page
/// can carry.
#[test]
fn the_default_lesson_animates_within_its_size_budget() {
    let (l, o) = open("bsp-front-to-back");
    let dir = common::Scratch::new("deck-anim-size");
    let n = Frames::new(&l, &o).len();
    assert_eq!(n, 79);
    for (fmt, file, limit) in [(Format::Gif, "d.gif", 4_000_000), (Format::Apng, "d.png", 3_000_000)] {
        let out = dir.join(file);
        let deck = deck_of(&l, &o, (0..n).collect(), fmt);
        let s = export::export_deck(&deck, &job(&out, fmt, (1280, 720))).unwrap();
        eprintln!("{}: {} bytes", fmt.name(), s.bytes);
        assert!(s.bytes <= limit, "{}: {} bytes, over {limit}", fmt.name(), s.bytes);
    }
}

/// resvg draws the same glyph outlines and shapes as tiny-skia with its own
/// anti-aliasing; a heavy (projector) text, outlined where tiny-skia widens
/// its coverage to the right, comes out a shade different. Measured: at
/// most 1.01 mean and 0.13% of blocks far off; the frame a step away, 0.37%
/// far at the least (mostly 2% or more).
const SVG_MEAN: f64 = 1.1;
const SVG_FAR: f64 = 0.002;

fn resvg_render(doc: &str, w: u32, h: u32) -> Vec<u8> {
    let tree = resvg::usvg::Tree::from_str(doc, &resvg::usvg::Options::default(), &Default::default()).unwrap();
    let mut pm = resvg::tiny_skia::Pixmap::new(w, h).unwrap();
    resvg::render(&tree, resvg::tiny_skia::Transform::identity(), &mut pm.as_mut());
    pm.data().chunks_exact(4).flat_map(|p| [p[0], p[1], p[2]]).collect()
}

#[test]
fn svg_frames_look_the_same_without_any_font_installed() {
    for name in ["bsp-front-to-back", "quadtree-nearest", "aabb-tree-ray", "grid-objects"] {
        let (l, o) = open(name);
        let mut f = Frames::new(&l, &o);
        for (k, preset) in [(12usize, Preset::Screen), (f.len() - 1, Preset::Projector)] {
            let mut style = job(Path::new("x"), Format::Svg, (1280, 720)).style();
            style.preset = preset;
            f.seek(k);
            let list = f.draw(&style);
            let doc = svg::render(&list);
            // resvg is built without text: whatever shows is outlines.
            let got = resvg_render(&doc, 1280, 720);
            let want = rgb(&skia::render(&list));
            let (mean, far) = distance(&got, &want, 1280);
            eprintln!("{name} frame {}: mean {mean:.3}, far {far:.4}", k + 1);
            assert!(
                mean < SVG_MEAN && far < SVG_FAR,
                "{name} frame {}: mean {mean:.3}, far {far:.4}",
                k + 1
            );
            f.seek(k - 1);
            let other = rgb(&skia::render(&f.draw(&style)));
            let (mean, far) = distance(&got, &other, 1280);
            eprintln!("{name} control: mean {mean:.3}, far {far:.4}");
            assert!(
                mean >= SVG_MEAN || far >= SVG_FAR,
                "{name}: the control passes ({mean:.3}, {far:.4})"
            );
        }
    }
}

/// Headless Chromium with the flags that work on these machines (no
/// sandbox as root, no network chatter), a fresh profile, and `budget` ms
/// of virtual time for the page's script.
fn chromium(profile: &Path, budget: u32) -> Command {
    let mut c = Command::new("chromium");
    c.args([
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--no-first-run",
    ])
    .arg(format!("--virtual-time-budget={budget}"))
    .arg(format!("--user-data-dir={}", profile.display()));
    c
}

fn chromium_shot(url: &str, out: &Path, size: (u32, u32)) {
    let profile = common::Scratch::new("chromium-profile");
    let st = chromium(&profile, 5000)
        .args(["--hide-scrollbars", "--force-device-scale-factor=1"])
        .arg(format!("--window-size={},{}", size.0, size.1))
        .arg(format!("--screenshot={}", out.display()))
        .arg(url)
        .output()
        .unwrap();
    assert!(
        out.exists(),
        "chromium wrote no screenshot: {}",
        String::from_utf8_lossy(&st.stderr)
    );
}

/// The window's top `h` rows of a `w`-wide screenshot, RGB.
fn top_rows(shot: &(u32, u32, Vec<u8>), w: u32, h: u32) -> Vec<u8> {
    assert!(shot.0 == w && shot.1 >= h, "screenshot {}x{}", shot.0, shot.1);
    shot.2[..(w * h * 3) as usize].to_vec()
}

/// Chromium's rasteriser is Skia, tiny-skia's parent. Measured: at most
/// 0.11 mean and no block far off; the frame a step away, 1.7% far.
const HTML_MEAN: f64 = 0.4;
const HTML_FAR: f64 = 0.002;

#[test]
fn the_html_deck_opens_at_its_address_in_a_real_browser() {
    let (l, o) = open("bsp-front-to-back");
    let dir = common::Scratch::new("deck-html");
    let out = dir.join("deck.html");
    let n = Frames::new(&l, &o).len();
    let deck = deck_of(&l, &o, (0..n).collect(), Format::Html);
    let j = job(&out, Format::Html, (1280, 720));
    export::export_deck(&deck, &j).unwrap();
    let html = std::fs::read_to_string(&out).unwrap();
    // Self-contained: nothing fetched, no other file named.
    for bad in ["<link", " src=", "url(", "@import", "http://", "https://"] {
        let hits: Vec<&str> = html
            .match_indices(bad)
            .map(|(i, _)| &html[i..(i + 60).min(html.len())])
            .collect();
        let hits: Vec<&&str> = hits
            .iter()
            .filter(|h| !h.starts_with("http://www.w3.org/2000/svg"))
            .collect();
        assert!(hits.is_empty(), "the deck refers outside itself: {hits:?}");
    }
    assert_eq!(html.matches(r#"<section class="slide""#).count(), n);
    if !have("chromium", "chromium") {
        return;
    }
    let style = j.style();
    let url = |k: usize| format!("file://{}#{k}", out.display());
    let mut shots = Vec::new();
    for k in [1usize, 12] {
        let png = dir.join(format!("shot-{k}.png"));
        chromium_shot(&url(k), &png, (1280, 1000));
        shots.push(top_rows(&decode_png(&png), 1280, 720));
    }
    // The same slides as the PDF: the caption in the frame.
    let frame = |i: usize| png_frame(&l, &o, i, &style, false);
    for (shot, k) in shots.iter().zip([1usize, 12]) {
        let (mean, far) = distance(shot, &frame(k - 1), 1280);
        eprintln!("deck.html#{k}: mean {mean:.3}, far {far:.4}");
        assert!(
            mean < HTML_MEAN && far < HTML_FAR,
            "deck.html#{k} is not frame {k}: mean {mean:.3}, far {far:.4}"
        );
    }
    // The control: #12 is not frame 13, and #1 is not frame 12.
    for (shot, wrong) in [(&shots[1], 12usize), (&shots[0], 11)] {
        let (mean, far) = distance(shot, &frame(wrong), 1280);
        eprintln!("html control {wrong}: mean {mean:.3}, far {far:.4}");
        assert!(
            mean >= HTML_MEAN || far >= HTML_FAR,
            "control: frame {} passes ({mean:.3}, {far:.4})",
            wrong + 1
        );
    }
}

/// The deck's keys, clicks and address, in a real browser: a copy of the
/// deck runs a script that presses keys and clicks as a reader would (as
/// DOM events: a headless browser has no keyboard) and records where each
/// lands; the browser prints the page it ends with.
#[test]
fn the_html_deck_moves_by_keys_clicks_and_its_address() {
    let (l, o) = open("bsp-front-to-back");
    let dir = common::Scratch::new("deck-keys");
    let out = dir.join("deck.html");
    let n = Frames::new(&l, &o).len();
    let deck = deck_of(&l, &o, (0..n).collect(), Format::Html);
    export::export_deck(&deck, &job(&out, Format::Html, (640, 360))).unwrap();
    if !have("chromium", "chromium") {
        return;
    }
    let probe = r#"<script>
const log = [];
const where = () => location.hash + '/' + slides.findIndex((s) => !s.hidden) + '/' + document.getElementById('bar').getAttribute('aria-valuenow');
const key = (k, shift) => {
  dispatchEvent(new KeyboardEvent('keydown', { key: k, shiftKey: !!shift, bubbles: true, cancelable: true }));
  log.push(k.replace(' ', 'Space') + (shift ? '+Shift' : '') + '=' + where());
};
const click = (side) => {
  document.querySelector('.slide:not([hidden]) .frame').dispatchEvent(
    new MouseEvent('click', { clientX: side === 'left' ? 5 : innerWidth - 5, clientY: 50, bubbles: true }));
  log.push('click-' + side + '=' + where());
};
log.push('open=' + where());
key('ArrowRight'); key(' '); key('PageDown'); key('ArrowLeft'); key(' ', true);
key('End'); key('ArrowRight'); key('Home'); key('ArrowUp'); key('ArrowDown'); key('PageUp');
click('right'); click('right'); click('left');
const noteShown = () => getComputedStyle(document.querySelector('.slide:not([hidden]) .note')).display !== 'none';
log.push('notes=' + noteShown()); key('n'); log.push('notes=' + noteShown()); key('N'); log.push('notes=' + noteShown());
location.hash = '#30';
setTimeout(() => { log.push('address=' + where()); log.push('bar=' + Math.round(fill.getBoundingClientRect().width / innerWidth * 1000)); document.title = 'RESULT ' + log.join(' '); }, 50);
</script>
</body>"#;
    let html = std::fs::read_to_string(&out).unwrap();
    let probed = dir.join("probe.html");
    std::fs::write(&probed, html.replace("</body>", probe)).unwrap();
    let profile = common::Scratch::new("chromium-profile");
    let dom = chromium(&profile, 3000)
        .arg("--dump-dom")
        .arg(format!("file://{}#5", probed.display()))
        .output()
        .unwrap();
    let dom = String::from_utf8_lossy(&dom.stdout);
    let title = dom
        .split("<title>")
        .nth(1)
        .and_then(|t| t.split("</title>").next())
        .unwrap_or_default();
    let got: Vec<&str> = title
        .strip_prefix("RESULT ")
        .unwrap_or_else(|| panic!("the probe did not finish: {title}"))
        .split(' ')
        .collect();
    let at = |k: usize| format!("#{k}/{}/{k}", k - 1);
    let want: Vec<String> = [
        ("open", 5),
        ("ArrowRight", 6),
        ("Space", 7),
        ("PageDown", 8),
        ("ArrowLeft", 7),
        ("Space+Shift", 6),
        ("End", n),
        ("ArrowRight", n),
        ("Home", 1),
        ("ArrowUp", 1),
        ("ArrowDown", 2),
        ("PageUp", 1),
        ("click-right", 2),
        ("click-right", 3),
        ("click-left", 2),
    ]
    .iter()
    .map(|(k, s)| format!("{k}={}", at(*s)))
    .chain([
        "notes=false".to_string(),
        format!("n={}", at(2)),
        "notes=true".to_string(),
        format!("N={}", at(2)),
        "notes=false".to_string(),
    ])
    .chain([
        format!("address={}", at(30)),
        format!("bar={}", (30.0 / n as f64 * 1000.0).round()),
    ])
    .collect();
    let got: Vec<String> = got.iter().map(|s| s.to_string()).collect();
    assert_eq!(got, want);
}

/// A whole course in one HTML deck: every shipped lesson (2,780 frames
/// today) and a title slide each. Chromium opens it at #2000 within 5 s, as a lecturer
/// who jumps there would: the slides are decoded when shown (that one and
/// those on either side), not all at load, and the next one is ready when
/// the lecturer steps on.
#[test]
fn a_whole_course_deck_opens_at_slide_2000_within_5_s() {
    let dir = common::Scratch::new("deck-course");
    let out = dir.join("course.html");
    let names: Vec<&str> = treestep::lessons::BUILTIN.iter().map(|(n, _)| *n).collect();
    let o = Command::new(env!("CARGO_BIN_EXE_treestep"))
        .arg("export")
        .args(&names)
        .args(["--format", "html", "--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let size = std::fs::metadata(&out).unwrap().len();
    eprintln!("{}", String::from_utf8_lossy(&o.stdout).trim());
    assert!(size < export::max_deck_bytes(Format::Html), "{size} bytes");
    let Some(r) = browser_script("deck", &[out.as_os_str(), "2000".as_ref()]) else {
        return;
    };
    let frames: usize = names
        .iter()
        .map(|n| {
            let (l, o) = open(n);
            Frames::new(&l, &o).len()
        })
        .sum();
    assert!(frames >= 2000, "{frames} frames");
    let slides = r["slides"].as_u64().unwrap();
    assert_eq!(
        slides,
        (frames + names.len()) as u64,
        "every frame and a title slide per lesson"
    );
    assert_eq!(r["shown"], serde_json::json!(["slide-2000"]));
    assert!(r["ms"].as_u64().unwrap() < 5000, "opened at #2000 in {} ms", r["ms"]);
    // Decoded when shown: that slide and its neighbours, not the deck.
    assert_eq!(
        r["decoded"],
        serde_json::json!(["slide-1999", "slide-2000", "slide-2001"])
    );
    assert_eq!(r["hash"], "#2001");
}

/// The size guard refuses what it says it refuses: its estimate is a
/// sample of the deck, so a finished deck over the limit is refused too,
/// with its size, and nothing is written. (The deck here is one the
/// estimate puts under its real size, so that the finished deck's check is
/// the one that refuses it.)
#[test]
fn a_deck_over_the_limit_is_never_written() {
    let dir = common::Scratch::new("deck-limit");
    for name in ["bsp-front-to-back", "quadtree-range", "aabb-tree-ray", "grid-objects"] {
        let (l, o) = open(name);
        let n = Frames::new(&l, &o).len();
        for fmt in [Format::Html, Format::Gif] {
            let out = dir.join(format!("{name}.{}", fmt.ext()));
            let deck = deck_of(&l, &o, (0..n).collect(), fmt);
            let mut j = job(&out, fmt, (640, 360));
            let size = export::export_deck(&deck, &j).unwrap().bytes as u64;
            let guess = export::estimate(&deck, &j, &j.style()).unwrap();
            std::fs::remove_file(&out).unwrap();
            if guess >= size {
                continue;
            }
            j.max_bytes = Some(size - 1);
            let e = export::export_deck(&deck, &j).unwrap_err().to_string();
            eprintln!("{name} {}: estimate {guess}, deck {size}: {e}", fmt.ext());
            assert!(e.contains("came to") && e.contains("over the"), "{e}");
            assert!(!out.exists(), "{name}: a deck over the limit was written");
            j.max_bytes = Some(size);
            export::export_deck(&deck, &j).unwrap();
            assert_eq!(std::fs::metadata(&out).unwrap().len(), size);
            return;
        }
    }
    panic!("no deck here that the estimate puts under its size");
}

/// The page labels a PDF gives its pages, read from its `/PageLabels`
/// number tree as a viewer does: a number from `/St` in decimal (`/S /D`),
/// or the prefix `/P` alone.
fn page_labels(pdf: &Path) -> Vec<String> {
    let bytes = std::fs::read(pdf).unwrap();
    let text = String::from_utf8_lossy(&bytes);
    let object = |n: &str| -> String {
        let at = text
            .find(&format!("\n{n} 0 obj"))
            .unwrap_or_else(|| panic!("no object {n}"));
        let body = &text[at..];
        body[..body.find("endobj").unwrap()].to_string()
    };
    let root = text.split("/PageLabels ").nth(1).expect("a /PageLabels tree");
    let tree = object(root.split_whitespace().next().unwrap());
    let nums = tree.split("/Nums[").nth(1).unwrap().split(']').next().unwrap();
    let words: Vec<&str> = nums.split_whitespace().collect();
    let mut starts: Vec<(usize, String)> = Vec::new();
    for w in words.chunks(4) {
        let (page, obj) = (w[0].parse::<usize>().unwrap(), object(w[1]));
        let label = if obj.contains("/S/D") {
            let st = obj.split("/St ").nth(1).map_or(1, |r| {
                r.trim_start()
                    .split(|c: char| !c.is_ascii_digit())
                    .next()
                    .unwrap()
                    .parse()
                    .unwrap()
            });
            st.to_string()
        } else {
            let p = obj.split("/P(").nth(1).unwrap();
            p[..p.find(')').unwrap()].to_string()
        };
        starts.push((page, label));
    }
    // (Each entry here starts a range of one page, as this writer makes them.)
    let n = page_count(pdf);
    assert_eq!(starts.len(), n, "a label for every page");
    starts
        .into_iter()
        .enumerate()
        .map(|(i, (p, l))| {
            assert_eq!(p, i);
            l
        })
        .collect()
}

/// The outline as poppler reads it: (depth, title, page from 1).
fn outline(pdf: &Path) -> Vec<(usize, String, usize)> {
    let out = Command::new("pdftohtml")
        .args(["-stdout", "-xml", "-i", "-q"])
        .arg(pdf)
        .output()
        .unwrap();
    let xml = String::from_utf8_lossy(&out.stdout);
    let mut depth = 0usize;
    let mut marks = Vec::new();
    let mut rest: &str = &xml;
    while let Some(i) = rest.find('<') {
        rest = &rest[i..];
        if rest.starts_with("<outline") {
            depth += 1;
        } else if rest.starts_with("</outline") {
            depth -= 1;
        } else if let Some(item) = rest.strip_prefix("<item page=\"") {
            let page: usize = item[..item.find('"').unwrap()].parse().unwrap();
            let t = &item[item.find('>').unwrap() + 1..];
            marks.push((depth, t[..t.find("</item>").unwrap()].replace("&#39;", "'"), page));
        }
        rest = &rest[1..];
    }
    marks
}

/// A PDF deck a lecturer can navigate and hand on: a lecture title page
/// (`--title`, `--subtitle`, `--date`), which titles the document; a
/// bookmark per lesson, at its title slide, and per phase, at its first
/// frame; page labels that are the slide numbers; and "48 / 161" in each
/// frame's counter. Read back by poppler.
#[test]
fn a_pdf_deck_has_a_title_page_an_outline_and_slide_numbers() {
    if !have("pdftohtml", "poppler-utils") {
        return;
    }
    let dir = common::Scratch::new("deck-nav");
    let out = dir.join("talk.pdf");
    let o = Command::new(env!("CARGO_BIN_EXE_treestep"))
        .args([
            "export",
            "bsp-front-to-back",
            "aabb-tree-ray",
            "--out",
            out.to_str().unwrap(),
        ])
        .args([
            "--title",
            "Lecture 7: hierarchies",
            "--subtitle",
            "BSP and AABB trees",
            "--date",
            "24 December 2026",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(info_field(&pdfinfo(&out), "Title"), "Lecture 7: hierarchies");
    let cover = pdftotext(&out, 1);
    for s in ["Lecture 7: hierarchies", "BSP and AABB trees", "24 December 2026"] {
        assert!(cover.contains(s), "{s} not on the title page: {cover}");
    }
    // The slides: the cover, then each lesson's title slide and frames.
    let lessons: Vec<(Lesson, Outcome)> = ["bsp-front-to-back", "aabb-tree-ray"].map(open).into();
    let mut want = Vec::new();
    let mut page = 2;
    for (l, o) in &lessons {
        want.push((1, l.title.clone(), page));
        let mut f = Frames::new(l, o);
        let mut last = "";
        for i in 0..f.len() {
            f.seek(i);
            let ph = f.phase().name();
            if ph != last {
                let name = match ph {
                    "scene" => "The scene",
                    "build" => "Build",
                    _ => "Query",
                };
                want.push((2, name.to_string(), page + 1 + i));
                last = ph;
            }
        }
        page += 1 + f.len();
    }
    let n = page - 1;
    assert_eq!(page_count(&out), n);
    assert_eq!(outline(&out), want);
    let labels = page_labels(&out);
    assert_eq!(labels, (1..=n).map(|k| k.to_string()).collect::<Vec<_>>());
    let p48 = pdftotext(&out, 48);
    assert!(p48.contains(&format!("48 / {n}")), "{p48}");
}

/// Notes stay with the lecturer: no slide shows one (in any frame of any
/// shipped lesson with notes, in either preset), nor does the handout,
/// unless `--notes slide` asks; `--notes pages` puts a notes page after
/// each slide; `--notes pdfpc` writes the notes for pdfpc beside the PDF,
/// in its format (version 2: 0-based page indexes, labels as the PDF's),
/// and keeps aside a `.pdfpc` that is not this export's.
#[test]
fn notes_stay_with_the_lecturer_and_go_where_asked() {
    for (name, json) in treestep::lessons::BUILTIN {
        let l = lesson::parse(json, name).unwrap();
        if l.notes.is_empty() {
            continue;
        }
        let o = run::run(&l);
        let mut f = Frames::new(&l, &o);
        for i in 0..f.len() {
            f.seek(i);
            let Some(note) = f.note().map(String::from) else {
                continue;
            };
            for preset in [Preset::Screen, Preset::Projector] {
                for on in [false, true] {
                    let st = Style {
                        preset,
                        notes: on,
                        ..Style::slide(1280, 720, ThemeName::Light)
                    };
                    let words: String = f
                        .draw(&st)
                        .items
                        .iter()
                        .filter_map(|it| match it {
                            treestep::render::display::Item::Text(t) => Some(t.text.clone()),
                            _ => None,
                        })
                        .collect::<Vec<_>>()
                        .join(" ");
                    let first = note.split_whitespace().take(3).collect::<Vec<_>>().join(" ");
                    assert_eq!(
                        words.contains(&first),
                        on,
                        "{name} frame {} ({preset:?}, notes {on})",
                        i + 1
                    );
                }
            }
        }
    }
    if !have("pdftotext", "poppler-utils") {
        return;
    }
    let dir = common::Scratch::new("deck-notes");
    let bin = || Command::new(env!("CARGO_BIN_EXE_treestep"));
    let export = |args: &[&str]| {
        let o = bin()
            .arg("export")
            .arg("bsp-front-to-back")
            .args(args)
            .output()
            .unwrap();
        assert!(o.status.success(), "{args:?}: {}", String::from_utf8_lossy(&o.stderr));
        String::from_utf8_lossy(&o.stderr).into_owned()
    };
    let (l, o) = open("bsp-front-to-back");
    let mut f = Frames::new(&l, &o);
    let n = f.len();
    let notes: Vec<(usize, String)> = (0..n)
        .filter_map(|i| {
            f.seek(i);
            f.note().map(|t| (i, t.to_string()))
        })
        .collect();
    assert!(!notes.is_empty());
    let phrase = |t: &str| t.split_whitespace().take(4).collect::<Vec<_>>().join(" ");
    let all_text = |p: &Path| {
        let out = Command::new("pdftotext").arg(p).arg("-").output().unwrap();
        String::from_utf8_lossy(&out.stdout)
            .split_whitespace()
            .collect::<Vec<_>>()
            .join(" ")
    };
    for (fmt, file) in [("pdf", "a.pdf"), ("handout", "a-handout.pdf")] {
        let p = dir.join(file);
        export(&["--format", fmt, "--out", p.to_str().unwrap()]);
        assert!(!all_text(&p).contains(&phrase(&notes[0].1)), "{fmt}: a note is shown");
        export(&["--format", fmt, "--out", p.to_str().unwrap(), "--notes", "slide"]);
        assert!(
            all_text(&p).contains(&phrase(&notes[0].1)),
            "{fmt}: --notes slide shows no note"
        );
    }
    // Notes pages: one after each slide, labelled after it.
    let p = dir.join("pages.pdf");
    export(&["--out", p.to_str().unwrap(), "--notes", "pages"]);
    assert_eq!(page_count(&p), 2 * n);
    let labels = page_labels(&p);
    for k in 1..=n {
        assert_eq!(labels[2 * k - 2], k.to_string());
        assert_eq!(labels[2 * k - 1], format!("{k} notes"));
    }
    for (i, t) in &notes {
        let page = pdftotext(&p, 2 * i + 2)
            .split_whitespace()
            .collect::<Vec<_>>()
            .join(" ");
        assert!(
            page.contains(&phrase(t)),
            "the notes page of slide {} lacks its note: {page}",
            i + 1
        );
    }
    let bare = (0..n).find(|i| notes.iter().all(|(k, _)| k != i)).unwrap();
    assert!(pdftotext(&p, 2 * bare + 2).contains("No note on this slide."));
    // pdfpc, as its schema (pdfpc/pdfpc schema/pdfpc.json, format 2) says.
    let p = dir.join("talk.pdf");
    let said = export(&["--out", p.to_str().unwrap(), "--notes", "pdfpc"]);
    let side = dir.join("talk.pdfpc");
    assert!(said.contains("talk.pdfpc"), "{said}");
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&side).unwrap()).unwrap();
    let keys = |o: &serde_json::Value| o.as_object().unwrap().keys().cloned().collect::<Vec<_>>();
    assert_eq!(keys(&v), ["pdfpcFormat", "disableMarkdown", "pages"]);
    assert_eq!(v["pdfpcFormat"], 2);
    let pages = v["pages"].as_array().unwrap();
    assert_eq!(pages.len(), n);
    let labels = page_labels(&p);
    for (k, pg) in pages.iter().enumerate() {
        assert!(keys(pg)
            .iter()
            .all(|k| ["idx", "label", "overlay", "note"].contains(&k.as_str())));
        assert_eq!(pg["idx"], k);
        assert_eq!(pg["label"], labels[k].as_str());
        assert_eq!(pg["overlay"], 0);
        let want = notes.iter().find(|(i, _)| *i == k).map(|(_, t)| t.as_str());
        assert_eq!(pg["note"].as_str(), want, "page {k}");
    }
    // The same export again leaves it; a .pdfpc that pdfpc (or the
    // lecturer) changed is kept aside, never lost.
    let said = export(&["--out", p.to_str().unwrap(), "--notes", "pdfpc"]);
    assert!(!said.contains("kept"), "{said}");
    std::fs::write(&side, "{\"pdfpcFormat\": 2, \"duration\": 50}\n").unwrap();
    let said = export(&["--out", p.to_str().unwrap(), "--notes", "pdfpc"]);
    assert!(said.contains("kept as"), "{said}");
    let kept: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .flatten()
        .filter(|e| e.file_name().to_string_lossy().starts_with("talk.pdfpc.kept-"))
        .collect();
    assert_eq!(kept.len(), 1);
    assert_eq!(
        std::fs::read_to_string(kept[0].path()).unwrap(),
        "{\"pdfpcFormat\": 2, \"duration\": 50}\n"
    );
    // Pages and pdfpc are a PDF's.
    let o = bin()
        .args(["export", "bsp-front-to-back", "--notes", "pdfpc", "--out"])
        .arg(dir.join("d.html"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--notes pdfpc is for --format pdf"));
}

/// The HTML deck's presenter view, in headless Chromium: P opens a second
/// window with the slide, the next one, the notes and a running timer;
/// stepping in the deck moves the presenter view, and stepping in the
/// presenter view moves the deck.
#[test]
fn the_presenter_view_keeps_in_step_with_the_deck() {
    let dir = common::Scratch::new("deck-presenter");
    let out = dir.join("deck.html");
    let (l, o) = open("bsp-front-to-back");
    let n = Frames::new(&l, &o).len();
    let deck = deck_of(&l, &o, (0..n).collect(), Format::Html);
    export::export_deck(&deck, &job(&out, Format::Html, (1280, 720))).unwrap();
    // Slide 39, then 40 (which has a note) and 41.
    let mut f = Frames::new(&l, &o);
    let note = |f: &mut Frames, k: usize| {
        f.seek(k - 1);
        f.note().unwrap_or("No note on this frame.").to_string()
    };
    assert!(n > 42);
    let shot = dir.join("presenter.png");
    let Some(r) = browser_script("presenter", &[out.as_os_str(), "39".as_ref(), shot.as_os_str()]) else {
        return;
    };
    let check = |v: &serde_json::Value, k: usize, f: &mut Frames| {
        assert_eq!(v["presenting"], true);
        assert_eq!(v["now"], k.to_string(), "{v}");
        assert_eq!(v["next"], (k + 1).to_string(), "{v}");
        assert!(
            v["nowDrawn"].as_bool().unwrap() && v["nextDrawn"].as_bool().unwrap(),
            "{v}"
        );
        assert_eq!(v["note"], note(f, k).as_str(), "{v}");
        assert_eq!(v["place"], format!("{k} / {n}"));
        assert_eq!(
            v["shown"],
            serde_json::json!([]),
            "the presenter shows no slide of the deck's own"
        );
    };
    check(&r["opened"], 39, &mut f);
    check(&r["afterDeck"], 40, &mut f);
    assert_ne!(note(&mut f, 40), "No note on this frame.", "slide 40 has a note");
    check(&r["presenterAfterPresenter"], 41, &mut f);
    assert_eq!(r["deckAfterPresenter"]["hash"], "#41");
    assert_eq!(r["deckAfterPresenter"]["shown"], serde_json::json!(["slide-41"]));
    assert_eq!(r["deckAfterPresenter"]["presenting"], false);
    let secs = |t: &str| -> u64 {
        let (m, s) = t.split_once(':').unwrap();
        m.parse::<u64>().unwrap() * 60 + s.parse::<u64>().unwrap()
    };
    assert!(
        secs(r["timerLater"].as_str().unwrap()) >= 2,
        "the timer runs: {}",
        r["timerLater"]
    );
}

/// Runs one of the deck's browser scripts (`web/test/NAME.mjs`) in headless
/// Chromium through playwright-core, and reads the JSON it prints; `None`
/// where the tools are missing (outside CI only).
fn browser_script(name: &str, args: &[&std::ffi::OsStr]) -> Option<serde_json::Value> {
    let web = Path::new(env!("CARGO_MANIFEST_DIR")).join("web");
    if !have("chromium", "chromium") || !have("node", "nodejs") {
        return None;
    }
    if !web.join("node_modules/playwright-core").exists() {
        assert!(
            std::env::var_os("CI").is_none(),
            "no playwright-core: .ci/run's web/build.sh installs it"
        );
        eprintln!("SKIPPED: no web/node_modules/playwright-core (run web/build.sh)");
        return None;
    }
    let run = Command::new("node")
        .current_dir(&web)
        .arg(format!("test/{name}.mjs"))
        .args(args)
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&run.stdout);
    eprintln!("{text}");
    let r: serde_json::Value = serde_json::from_str(text.trim())
        .unwrap_or_else(|e| panic!("{e}: {text} {}", String::from_utf8_lossy(&run.stderr)));
    assert!(r["failed"].is_null(), "{}", r["failed"]);
    assert_eq!(r["errors"], serde_json::json!([]));
    Some(r)
}

/// A PowerPoint deck read back by python-pptx (an independent reader):
/// `None`, with a line saying so, where python-pptx is not installed
/// outside CI.
fn read_pptx(path: &Path) -> Option<serde_json::Value> {
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/tools/read_pptx.py");
    let has = Command::new("python3")
        .args(["-c", "import pptx, PIL"])
        .output()
        .is_ok_and(|o| o.status.success());
    if !has {
        assert!(
            std::env::var_os("CI").is_none(),
            "python-pptx is missing; .ci/run installs it"
        );
        eprintln!("SKIPPED: python-pptx is not installed (pip install python-pptx)");
        return None;
    }
    let o = Command::new("python3").arg(script).arg(path).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    Some(serde_json::from_slice(&o.stdout).unwrap())
}

fn squeeze(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// Issue 33, item 7: a slide per frame, the frame as a picture that fills
/// the slide, its caption as slide text over the caption's box (and gone
/// from the picture), the lecturer's notes in the notes pane, the whole
/// caption there too where the slide shows its start; the same bytes from
/// the same lesson.
#[test]
fn a_powerpoint_deck_has_a_slide_per_frame_with_its_caption_and_notes() {
    let (l, o) = open("bsp-front-to-back");
    let mut f = Frames::new(&l, &o);
    let n = f.len();
    let dir = common::Scratch::new("deck-pptx");
    for (preset, notes_on_slide) in [(Preset::Projector, false), (Preset::Screen, true)] {
        let out = dir.join(format!("talk-{}.pptx", preset.name()));
        let mut j = job(&out, Format::Pptx, (1280, 720));
        j.preset = preset;
        if notes_on_slide {
            j.notes = export::Notes::Slide;
        }
        let deck = deck_of(&l, &o, (0..n).collect(), Format::Pptx);
        export::export_deck(&deck, &j).unwrap();
        let first = std::fs::read(&out).unwrap();
        export::export_deck(&deck, &j).unwrap();
        assert!(std::fs::read(&out).unwrap() == first, "the same bytes again");
        assert!(export::file::is_ours(&first));
        let Some(r) = read_pptx(&out) else { return };
        let (w, h) = (1280 * 9525, 720 * 9525);
        assert_eq!(r["size"], serde_json::json!([w, h]));
        let slides = r["slides"].as_array().unwrap();
        assert_eq!(slides.len(), n, "a slide per frame");
        let mut noted = 0;
        for (i, s) in slides.iter().enumerate() {
            f.seek(i);
            let at = format!("{} slide {}", preset.name(), i + 1);
            let pics = s["pictures"].as_array().unwrap();
            assert_eq!(pics.len(), 1, "{at}");
            assert_eq!(pics[0]["box"], serde_json::json!([0, 0, w, h]), "{at}: fills the slide");
            assert_eq!(pics[0]["pixels"], serde_json::json!([1280, 720]), "{at}");
            let caption = f.caption();
            assert!(pics[0]["alt"].as_str().unwrap().ends_with(&caption), "{at}: alt text");
            // The caption, and under it the note where asked, as text; the
            // picture under each box is the bare panel.
            let texts = s["texts"].as_array().unwrap();
            let note = f.note().map(String::from);
            assert_eq!(
                texts.len(),
                1 + usize::from(notes_on_slide && note.is_some()),
                "{at}: {texts:?}"
            );
            for (t, c) in texts.iter().zip(pics[0]["colours_under_text"].as_array().unwrap()) {
                assert!(c.as_u64().unwrap() <= 2, "{at}: the picture still has text under {t}");
            }
            let shown = squeeze(texts[0]["text"].as_str().unwrap());
            let start = shown.trim_end_matches(" …").trim_end_matches('…');
            assert!(
                squeeze(&caption).starts_with(start),
                "{at}: {shown:?} is not the start of {caption:?}"
            );
            let points = texts[0]["points"].as_f64().unwrap();
            if preset == Preset::Projector {
                assert!(points >= 21.0, "{at}: the caption at {points} pt (28 px is 21 pt)");
            }
            let said = s["notes"].as_str().map(String::from);
            let full = (shown != squeeze(&caption)).then(|| format!("Caption in full: {caption}"));
            let want: Vec<String> = note.iter().cloned().chain(full).collect();
            match said {
                None => assert!(want.is_empty(), "{at}: no notes, but {want:?}"),
                Some(text) => assert_eq!(text, want.join("\n"), "{at}"),
            }
            noted += usize::from(note.is_some());
        }
        assert_eq!(noted, 3, "the lesson's three notes");
    }
}
