//! Frame rendering: building the display list, drawing it with tiny-skia,
//! and encoding the PNG, for a 228-step lesson at 1280x720. One iteration
//! renders every frame of the lesson, so frames per second = steps / time.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use treestep::render::{skia, svg, Frames, Style, ThemeName};

fn frames(c: &mut Criterion) {
    let json = treestep::lessons::builtin("bsp-least-splits").unwrap();
    let lesson = treestep::lesson::parse(json, "bsp-least-splits").unwrap();
    let outcome = treestep::run::run(&lesson).unwrap();
    let style = Style {
        width: 1280,
        height: 720,
        theme: ThemeName::Light.theme(),
        hot: None,
        pin: None,
        split: Default::default(),
    };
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

/// What one drag costs in the app on a large scene: the edit is validated,
/// the scene rebuilt and re-traced, and the frame drawn (display list only;
/// egui paints it).
fn app_edit(c: &mut Criterion) {
    use treestep::app::edit::Handle;
    use treestep::app::state::Command;
    use treestep::geom::DVec2;
    let mut r = treestep::rng::SplitMix64::new(11);
    for n in [1000usize, 3000] {
        let segs: Vec<String> = (0..n)
            .map(|i| {
                let (x, y) = (r.unit() * 1000.0, r.unit() * 1000.0);
                let a = r.unit() * std::f64::consts::TAU;
                format!(
                    r#"{{"name": "S{i}", "a": [{x}, {y}], "b": [{}, {}]}}"#,
                    x + 20.0 * a.cos(),
                    y + 20.0 * a.sin()
                )
            })
            .collect();
        let json = format!(
            r#"{{"title": "big", "kind": "bsp", "segments": [{}], "eye": [500, 500], "splitter": {{"rule": "random", "seed": 1}}}}"#,
            segs.join(",")
        );
        let lesson = treestep::lesson::parse(&json, "big").unwrap();
        let outcome = treestep::run::run(&lesson).unwrap();
        let mut s = treestep::app::state::Session::from_run("big".into(), lesson, outcome);
        s.apply(Command::Last);
        s.apply(Command::BeginDrag(Handle::Eye));
        let style = Style {
            width: 1000,
            height: 700,
            theme: ThemeName::Dark.theme(),
            hot: None,
            pin: None,
            split: Default::default(),
        };
        let mut k = 0.0;
        c.bench_function(&format!("app_edit/bsp_{n}/drag_eye_and_draw"), |b| {
            b.iter(|| {
                k += 1.0;
                s.apply(Command::DragTo(DVec2::new(400.0 + k % 200.0, 500.0)));
                s.frames().draw(&style).items.len()
            })
        });
    }
}

criterion_group!(benches, frames, app_edit);
criterion_main!(benches);
