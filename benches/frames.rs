//! Frame rendering: building the display list, drawing it with tiny-skia,
//! and encoding the PNG, for a 228-step lesson at 1280x720 (one iteration
//! renders every frame, so frames per second = steps / time); what one frame
//! costs early and late in a lesson of over 100,000 steps; and what one drag
//! costs in the app on a large scene, through egui's tessellation; and whole
//! exports as a PNG folder and as PDF, HTML and GIF decks.

mod scenes;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use eframe::egui;
use treestep::app::edit::Handle;
use treestep::app::state::{Command, Session};
use treestep::geom::DVec2;
use treestep::render::{skia, svg, Frames, Style, ThemeName};

fn style(width: u32, height: u32) -> Style {
    Style::slide(width, height, ThemeName::Light)
}

fn frames(c: &mut Criterion) {
    let json = treestep::lessons::builtin("bsp-least-splits").unwrap();
    let lesson = treestep::lesson::parse(json, "bsp-least-splits").unwrap();
    let outcome = treestep::run::run(&lesson);
    let style = style(1280, 720);
    let n = Frames::new(&lesson, &outcome).len();
    let mut g = c.benchmark_group("frames_1280x720");
    g.throughput(Throughput::Elements(n as u64));
    g.sample_size(10);
    g.bench_function("display_list", |b| {
        let mut f = Frames::new(&lesson, &outcome);
        b.iter(|| {
            (0..n)
                .map(|i| {
                    f.seek(i);
                    f.draw(&style).items.len()
                })
                .sum::<usize>()
        })
    });
    g.bench_function("render", |b| {
        let mut f = Frames::new(&lesson, &outcome);
        b.iter(|| {
            (0..n)
                .map(|i| {
                    f.seek(i);
                    skia::render(&f.draw(&style)).width() as usize
                })
                .sum::<usize>()
        })
    });
    g.bench_function("render_png", |b| {
        let mut f = Frames::new(&lesson, &outcome);
        b.iter(|| {
            (0..n)
                .map(|i| {
                    f.seek(i);
                    skia::encode_png(&skia::render(&f.draw(&style))).len()
                })
                .sum::<usize>()
        })
    });
    g.bench_function("svg", |b| {
        let mut f = Frames::new(&lesson, &outcome);
        b.iter(|| {
            (0..n)
                .map(|i| {
                    f.seek(i);
                    svg::render(&f.draw(&style)).len()
                })
                .sum::<usize>()
        })
    });
    g.finish();
}

/// One frame's display list at frame 100 and at the last frame of a lesson
/// of over 100,000 steps: a drawer reads the state at its frame, so the two
/// should cost about the same.
fn frames_cost(c: &mut Criterion) {
    let style = style(1280, 720);
    let mut g = c.benchmark_group("frames_cost");
    g.sample_size(10);
    for (name, lesson) in [
        ("bsp", scenes::bsp(4000, 7)),
        ("aabb", scenes::aabb(60_000, 7)),
        ("quadtree", scenes::points(70_000, 7)),
    ] {
        let outcome = treestep::run::run(&lesson);
        let mut f = Frames::new(&lesson, &outcome);
        let steps = f.len() - 1;
        assert!(steps >= 100_000, "{name}: {steps} steps");
        // `first` and `last` are the points; `query_first` is frame
        // 100 of the query, which shows the whole tree as `last` does, after
        // all of the build's history.
        let build = f.phase_lengths().0;
        for (at, frame) in [("first", 100), ("query_first", build + 100), ("last", f.len() - 1)] {
            f.seek(frame);
            g.bench_function(format!("{name}/{at}"), |b| b.iter(|| f.draw(&style).items.len()));
        }
    }
    g.finish();
}

/// The egui side of a repaint: the display list painted into a 1600×900
/// window and tessellated into meshes, as the app does every frame.
fn paint_and_tessellate(ctx: &egui::Context, list: &treestep::render::DisplayList) -> usize {
    let input = egui::RawInput {
        screen_rect: Some(egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(1600.0, 900.0))),
        ..Default::default()
    };
    let mut out = ctx.run_ui(input, |ui| {
        treestep::render::egui::paint(ui.painter(), list, egui::Pos2::ZERO);
    });
    out.textures_delta.clear();
    ctx.tessellate(out.shapes, out.pixels_per_point).len()
}

/// What one drag move costs in the app on a large scene: the edit is
/// validated, the scene rebuilt and re-traced, the frame drawn, and the
/// canvas painted and tessellated by egui at 1600×900.
fn app_edit(c: &mut Criterion) {
    // As the app's window does at its start.
    treestep::app::keep_freed_memory();
    let mut g = c.benchmark_group("app_edit");
    g.sample_size(10);
    type Case = (&'static str, treestep::lesson::Lesson, Handle, fn(f64) -> DVec2);
    let cases: [Case; 4] = [
        ("bsp_5000/drag_eye_and_draw", scenes::bsp(5000, 11), Handle::Eye, |k| {
            DVec2::new(400.0 + k % 200.0, 500.0)
        }),
        (
            "bsp_5000/drag_segment_end_and_draw",
            scenes::bsp(5000, 11),
            Handle::SegB(2500),
            |k| DVec2::new(300.0 + k % 200.0, 640.0),
        ),
        (
            "aabb_3000/drag_shape_and_draw",
            scenes::aabb(3000, 11),
            Handle::Shape(1500),
            |k| DVec2::new(50.0 + k % 100.0, 120.0),
        ),
        (
            "quadtree_100000/drag_query_and_draw",
            scenes::points(100_000, 11),
            Handle::QueryMax,
            |k| DVec2::new(700.0 + k % 100.0, 760.0),
        ),
    ];
    for (name, lesson, handle, to) in cases {
        let outcome = treestep::run::run(&lesson);
        let mut s = Session::from_run("big".into(), lesson, outcome);
        s.apply(Command::Last);
        s.apply(Command::BeginDrag(handle));
        let style = style(1600, 900);
        let ctx = egui::Context::default();
        let mut k = 0.0;
        g.bench_function(name, |b| {
            b.iter(|| {
                k += 1.0;
                s.apply(Command::DragTo(to(k)));
                let list = s.frames().draw(&style);
                paint_and_tessellate(&ctx, &list)
            })
        });
        assert!(s.dragging(), "{name}: the drag held");
    }
    g.finish();
}

/// Whole exports of the 228-frame bsp-least-splits at 1280x720, files
/// written: the PNG folder beside the PDF deck, the HTML deck and the GIF,
/// in one run. The PDF is to take at most twice the PNG folder's time.
fn decks(c: &mut Criterion) {
    use treestep::export::{self, Deck, Format, Job, Part};
    let json = treestep::lessons::builtin("bsp-least-splits").unwrap();
    let lesson = treestep::lesson::parse(json, "bsp-least-splits").unwrap();
    let outcome = treestep::run::run(&lesson);
    let n = Frames::new(&lesson, &outcome).len();
    let dir = std::env::temp_dir().join(format!("treestep-bench-decks-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let job = |format: Format, out: &str| Job {
        out: dir.join(out),
        format,
        size: (1280, 720),
        theme: ThemeName::Light,
        preset: Default::default(),
        panels: None,
        frames: None,
        progress: false,
        source: "bsp-least-splits".into(),
        counter: None,
        max_frames: export::DEFAULT_MAX_FRAMES,
        max_bytes: None,
        notes: Default::default(),
        paper: Default::default(),
        fps: export::anim::DEFAULT_FPS,
    };
    let mut g = c.benchmark_group("decks");
    g.throughput(Throughput::Elements(n as u64));
    g.sample_size(10);
    g.bench_function("png", |b| {
        let j = job(Format::Png, "png");
        b.iter(|| export::export(&lesson, &outcome, &j).unwrap().frames)
    });
    for (name, format, out) in [
        ("pdf", Format::Pdf, "deck.pdf"),
        ("html", Format::Html, "deck.html"),
        ("gif", Format::Gif, "deck.gif"),
    ] {
        let j = job(format, out);
        let deck = Deck::new(
            vec![Part {
                lesson: &lesson,
                outcome: &outcome,
                source: "bsp-least-splits".into(),
                frames: (0..n).collect(),
            }],
            format,
        );
        g.bench_function(name, |b| b.iter(|| export::export_deck(&deck, &j).unwrap().bytes));
    }
    g.finish();
    let _ = std::fs::remove_dir_all(&dir);
}

criterion_group!(benches, frames, frames_cost, app_edit, decks);
criterion_main!(benches);
