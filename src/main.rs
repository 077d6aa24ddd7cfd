//! The `treestep` command line: raw arguments become a validated job.

use clap::{Parser, Subcommand};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use treestep::lesson::{self, Lesson, LessonError};
use treestep::{lessons, run};

/// treestep: BSP trees, AABB trees, quadtrees and uniform grids, step by step.
#[derive(Parser)]
#[command(name = "treestep", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Print a lesson's recorded steps and result as one JSON object.
    Trace {
        /// A lesson file, or the name of a shipped lesson (see `treestep
        /// lessons`). Default: the built-in bsp-painter lesson.
        lesson: Option<String>,
    },
    /// Validate lesson files, reporting every problem.
    Check {
        #[arg(required = true)]
        lessons: Vec<PathBuf>,
    },
    /// List the shipped lessons.
    Lessons,
}

/// Bad input: exit 2 with one message on stderr.
const BAD_INPUT: u8 = 2;

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Command::Trace { lesson } => trace(lesson.as_deref()),
        Command::Check { lessons } => check(&lessons),
        Command::Lessons => {
            let mut out = std::io::stdout().lock();
            for (name, json) in lessons::BUILTIN {
                let title = lesson::parse(json, name).map(|l| l.title).unwrap_or_default();
                if writeln!(out, "{name:22} {title}").is_err() {
                    break;
                }
            }
            ExitCode::SUCCESS
        }
    }
}

/// Loads a lesson from a path, or a shipped lesson by name.
fn load(arg: Option<&str>) -> Result<Lesson, LessonError> {
    let name = arg.unwrap_or(lessons::DEFAULT);
    match lessons::builtin(name) {
        Some(json) if !Path::new(name).exists() => lesson::parse(json, &format!("builtin:{name}")),
        _ => lesson::load(Path::new(name)),
    }
}

fn run_lesson(arg: Option<&str>) -> Result<(Lesson, run::Outcome), String> {
    let l = load(arg).map_err(|e| e.to_string())?;
    let outcome = run::run(&l).map_err(|e| {
        let file = arg.unwrap_or(lessons::DEFAULT);
        format!("{file}: field `{}`: {}", e.field, e.message)
    })?;
    Ok((l, outcome))
}

fn trace(arg: Option<&str>) -> ExitCode {
    match run_lesson(arg) {
        Ok((l, outcome)) => {
            let text = run::trace_text(&l, &outcome);
            // A closed pipe (`| head`) is not an error worth reporting.
            let _ = std::io::stdout().lock().write_all(text.as_bytes());
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(BAD_INPUT)
        }
    }
}

fn check(paths: &[PathBuf]) -> ExitCode {
    let mut bad = 0;
    for p in paths {
        let arg = p.to_string_lossy();
        match run_lesson(Some(&arg)) {
            Ok((l, _)) => println!("ok: {} ({}: {})", p.display(), l.scene.kind(), l.title),
            Err(e) => {
                eprintln!("error: {e}");
                bad += 1;
            }
        }
    }
    if bad > 0 {
        ExitCode::from(BAD_INPUT)
    } else {
        ExitCode::SUCCESS
    }
}
