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

criterion_group!(benches, frames);
criterion_main!(benches);
