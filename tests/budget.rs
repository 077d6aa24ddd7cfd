//! Bounded work: a lesson whose run would take more than the budget of steps
//! (or an export more than its frames) is refused with one line naming the
//! field to change, before the work grows; the app keeps its scene. Also the
//! command line's handling of a closed pipe and of a path that is no file.

mod common;

use std::process::{Command, Stdio};
use treestep::app::state::{Command as Cmd, Session};
use treestep::geom::DVec2;
use treestep::run::{try_run, Budget};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_treestep"))
}

fn write(name: &str, json: &str) -> common::ScratchFile {
    common::Scratch::file("budget", name, json)
}

/// `n` horizontal segments, one above the other: each node's list holds all
/// those below it, so the build classifies about n²/2 times.
fn parallel(n: usize) -> String {
    let segs: Vec<String> = (0..n)
        .map(|i| format!(r#"{{"name": "P{i}", "a": [0, {i}], "b": [10, {i}]}}"#))
        .collect();
    format!(
        r#"{{"title": "parallel", "kind": "bsp", "segments": [{}], "eye": [5, -3]}}"#,
        segs.join(",")
    )
}

/// `n` near-horizontal and `n` near-vertical long segments that all cross:
/// cuts make about n² pieces, with names as long as the cuts are deep.
fn crossing(n: usize) -> String {
    let mut segs = Vec::new();
    for i in 0..n {
        let f = i as f64;
        segs.push(format!(
            r#"{{"name": "H{i}", "a": [0, {f}], "b": [{}, {}]}}"#,
            2.0 * n as f64,
            f + 0.3
        ));
        segs.push(format!(
            r#"{{"name": "V{i}", "a": [{}, -1], "b": [{}, {}]}}"#,
            2.0 * f,
            2.0 * f + 0.1,
            n as f64
        ));
    }
    format!(
        r#"{{"title": "crossing", "kind": "bsp", "segments": [{}], "eye": [1, -3]}}"#,
        segs.join(",")
    )
}

/// Every shipped lesson runs within the default budget, and is refused
/// under half its steps, the message naming the option that raises it.
#[test]
fn the_budget_counts_the_steps_of_every_shipped_lesson() {
    for (name, json) in treestep::lessons::BUILTIN {
        let l = treestep::lesson::parse(json, name).unwrap();
        let steps = treestep::run::run(&l).step_count();
        let o = try_run(&l, Budget::default()).unwrap();
        assert_eq!(o.step_count(), steps, "{name}");
        let e = try_run(&l, Budget { max_steps: steps / 2 }).unwrap_err();
        assert!(e.message.contains("--max-steps"), "{name}: {e}");
    }
    // Exact where every recorded step is shown: the budget of its own steps
    // passes, one fewer is refused.
    let l = treestep::lesson::parse(&parallel(50), "p.json").unwrap();
    let steps = treestep::run::run(&l).step_count();
    assert!(try_run(&l, Budget { max_steps: steps }).is_ok());
    assert!(try_run(&l, Budget { max_steps: steps - 1 }).is_err());
}

#[test]
fn quadratic_builds_are_refused_early_and_small() {
    let l = treestep::lesson::parse(&parallel(2000), "p.json").unwrap();
    let steps = treestep::run::run(&l).step_count();
    assert!(steps > 1_900_000, "{steps}");
    let e = try_run(&l, Budget { max_steps: 1_000_000 }).unwrap_err();
    assert_eq!(e.field, "segments");
    assert!(e.message.contains("2000 segments"), "{e}");
    // Cuts: the pieces' names count against the budget too, so the build
    // stops long before its 600 x 600 pieces (and their names) are made.
    let l = treestep::lesson::parse(&crossing(300), "c.json").unwrap();
    let full = treestep::run::run(&l).step_count();
    let e = try_run(&l, Budget { max_steps: full / 4 }).unwrap_err();
    assert_eq!(e.field, "segments", "{e}");
    // least_splits is refused from its size alone: n² tests.
    let json = parallel(200).replace(r#""eye""#, r#""splitter": {"rule": "least_splits"}, "eye""#);
    let l = treestep::lesson::parse(&json, "ls.json").unwrap();
    let e = try_run(
        &l,
        Budget {
            max_steps: 200 * 200 - 1,
        },
    )
    .unwrap_err();
    assert_eq!(e.field, "splitter");
    assert!(try_run(
        &l,
        Budget {
            max_steps: 4 * 200 * 200
        }
    )
    .is_ok());
}

#[test]
fn the_command_line_refuses_with_one_line_and_max_steps_raises_the_limit() {
    let p = write("parallel.json", &parallel(1500));
    let out = bin().args(["trace", "--max-steps", "100000"]).arg(&p).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(out.stdout.is_empty());
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(err.lines().count(), 1, "{err}");
    // At the field's line:column, as any bad value is (issue 32, item 9).
    assert!(
        err.contains("parallel.json:1:38: field `segments`: 1500 segments"),
        "{err}"
    );
    let out = bin()
        .args(["check", "--max-steps", "2000000"])
        .arg(&p)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
}

#[test]
fn an_export_over_its_frames_is_refused_before_writing() {
    let scratch = common::Scratch::new("budget-export");
    let dir = scratch.join("out");
    let out = bin()
        .args(["export", "quadtree-image", "--max-frames", "50", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(err.contains("--frames") && err.contains("--max-frames"), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(!dir.exists(), "nothing written");
    // Choosing frames within the limit exports them.
    let out = bin()
        .args([
            "export",
            "quadtree-image",
            "--max-frames",
            "50",
            "--frames",
            "1-50",
            "--out",
        ])
        .arg(&dir)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
}

/// An edit that would go over the budget shows the message and keeps the
/// scene as it was.
#[test]
fn the_app_refuses_an_edit_over_the_budget_and_keeps_the_scene() {
    let mut s = Session::builtin("bsp-painter").unwrap();
    let steps = s.outcome().step_count();
    s.set_budget(Budget { max_steps: steps + 2 });
    let before = s.lesson().clone();
    s.apply(Cmd::AddSegment(DVec2::new(-3.0, -3.0), DVec2::new(30.0, 31.0)));
    assert_eq!(s.lesson(), &before, "the scene is kept");
    let e = s.error().expect("the refusal is shown");
    assert!(e.contains("--max-steps"), "{e}");
    assert!(!s.can_undo(), "nothing to undo");
}

#[test]
fn a_closed_pipe_ends_quietly() {
    let lessons: Vec<_> = std::fs::read_dir("lessons")
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    for args in [&["check"][..], &["trace"][..], &["lessons"][..]] {
        let mut cmd = bin();
        cmd.args(args);
        if args[0] == "check" {
            cmd.args(&lessons);
        }
        let mut child = cmd.stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap();
        drop(child.stdout.take());
        let out = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            !err.contains("panicked") && !err.contains("Broken pipe"),
            "{args:?}: {err}"
        );
        assert_ne!(out.status.code(), Some(101), "{args:?}");
    }
}

#[cfg(unix)]
#[test]
fn a_path_that_is_no_regular_file_is_refused_at_once() {
    let dir = common::Scratch::new("fifo");
    let fifo = dir.join("lesson.json");
    assert!(Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    for path in [fifo.as_path(), &dir, std::path::Path::new("/dev/zero")] {
        let out = bin().arg("check").arg(path).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{}", path.display());
        let err = String::from_utf8(out.stderr).unwrap();
        assert!(err.contains("cannot read the lesson"), "{err}");
    }
}

/// A trace that takes over a second shows a spinner on a terminal (here a
/// pseudo-terminal made by `script`), and writes nothing to a stderr that is
/// a file or a pipe.
#[test]
fn a_slow_trace_shows_progress_only_on_a_terminal() {
    let p = write("slow.json", &parallel(3000));
    let out = bin().arg("trace").arg(&p).stdout(Stdio::null()).output().unwrap();
    assert_eq!(out.status.code(), Some(0));
    assert!(out.stderr.is_empty(), "{}", String::from_utf8_lossy(&out.stderr));
    if Command::new("script").arg("--version").output().is_err() {
        eprintln!("no `script` here to make a terminal; the terminal half is not run");
        return;
    }
    let cmd = format!("{} trace {} > /dev/null", env!("CARGO_BIN_EXE_treestep"), p.display());
    let out = Command::new("script")
        .args(["-qec", &cmd, "/dev/null"])
        .stdin(Stdio::null())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let shown = String::from_utf8_lossy(&out.stdout);
    assert!(
        shown.contains("building and tracing") || shown.contains("writing the trace"),
        "{shown}"
    );
}

/// An export that could not fit on its disk is refused before it writes.
#[cfg(target_os = "linux")]
#[test]
fn an_export_that_cannot_fit_on_the_disk_is_refused_before_writing() {
    // About 1.1 million frames at 7680x4320: at least 4 TB.
    let p = write("huge.json", &parallel(1500));
    let scratch = common::Scratch::new("budget-disk");
    let dir = scratch.join("out");
    let out = bin()
        .args(["export", "--size", "7680x4320", "--max-frames", "2000000", "--out"])
        .arg(&dir)
        .arg(&p)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(err.contains("MB free"), "{err}");
    assert!(!dir.exists(), "nothing written");
}

/// A grid whose shapes' listing would take more memory than a machine has
/// is refused before any is allocated, at its field, whatever the step
/// budget; one just under the step budget stays small (issue 32, item 7).
#[cfg(target_os = "linux")]
#[test]
fn a_grids_listing_is_bounded_in_memory_before_the_work() {
    let lesson = |cells: u32| {
        let shapes: Vec<String> = (0..8700)
            .map(|i| {
                let (x, y) = ((i * 37 % 1000) as f64, (i * 91 % 1000) as f64);
                let s = 100.0 + (i * 13 % 300) as f64;
                format!(
                    r#"{{"name": "S{i}", "polygon": [[{x}, {y}], [{}, {y}], [{x}, {}]]}}"#,
                    x + s,
                    y + s
                )
            })
            .collect();
        format!(
            r#"{{"title": "many", "kind": "grid", "bounds": {{"min": [0, 0], "max": [1400, 1400]}},
  "cells": [{cells}, {cells}], "ray": {{"origin": [0, 3], "dir": [1, 0.001]}},
  "shapes": [{}]}}"#,
            shapes.join(",")
        )
    };
    let big = write("grid-big.json", &lesson(1000));
    // Under a 2 GB address space, as the issue's machine had, and with the
    // step budget raised far beyond it.
    let run = |p: &std::path::Path, steps: &str| {
        Command::new("sh")
            .arg("-c")
            .arg(format!(
                "ulimit -v 2000000; exec \"$0\" --max-steps {steps} trace \"$1\" > /dev/null"
            ))
            .arg(env!("CARGO_BIN_EXE_treestep"))
            .arg(p)
            .output()
            .unwrap()
    };
    let out = run(&big, "1000000000");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("grid-big.json:3:3: field `shapes`") && err.contains("MB") && err.lines().count() == 1,
        "{err}"
    );
    let small = write("grid-small.json", &lesson(150));
    let out = run(&small, "10000000");
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
}
