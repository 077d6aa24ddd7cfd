//! The `treestep` command line: raw arguments become a validated job. In
//! the browser there is no command line: the page starts the sandbox.
#![cfg_attr(target_arch = "wasm32", allow(dead_code, unused_imports))]

use clap::{Parser, Subcommand};
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;
use treestep::export::{self, Format, Job};
use treestep::lesson;
use treestep::render::{Frames, ThemeName};
use treestep::{lessons, progress, render, run};

/// treestep: BSP trees, AABB trees, quadtrees and uniform grids, step by step.
#[derive(Parser)]
#[command(name = "treestep", version, about)]
struct Cli {
    /// Without a command, open the sandbox window on the built-in lesson.
    #[command(subcommand)]
    command: Option<Command>,
    /// The most steps a lesson's run may record; a larger lesson is refused
    /// before its trace is kept.
    #[arg(long, global = true, default_value_t = run::Budget::DEFAULT_MAX_STEPS)]
    max_steps: usize,
}

#[derive(Subcommand)]
enum Command {
    /// Print a lesson's recorded steps and result as one JSON object.
    Trace {
        /// A lesson file, or the name of a shipped lesson (see `treestep
        /// lessons`). Default: the built-in bsp-front-to-back lesson.
        lesson: Option<String>,
        /// Write the trace to this file, atomically (the old file or the new
        /// one, whole, at every moment), instead of to standard output. A
        /// file there is replaced only if it is an earlier trace.
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Validate lesson files, reporting every problem.
    Check {
        #[arg(required = true)]
        lessons: Vec<PathBuf>,
        /// Also list every step, one a line, as a note's `at` names it
        /// (its op and its fields), even for a lesson whose note matches
        /// none.
        #[arg(long)]
        steps: bool,
    },
    /// List the shipped lessons.
    Lessons,
    /// Open the sandbox window on a lesson file or a shipped lesson (bare
    /// `treestep` reopens the last session, or the default lesson).
    Open { lesson: String },
    /// Draw every step as a slide: a folder of frames (png, svg: frame-0001.png
    /// onwards, index.json with the captions, and contact-sheet.png), or one
    /// file: a PDF deck, a printed handout, a GIF or APNG animation, or an
    /// HTML deck. pdf, handout and html take several lessons, each opened
    /// by a title slide.
    Export(Box<ExportArgs>),
    /// Print a link that opens the web sandbox on a lesson: a shipped
    /// lesson by name, or a lesson file's scene carried in the link itself.
    Link {
        /// A lesson file, or the name of a shipped lesson.
        lesson: String,
        /// The frame to open at, from 1.
        #[arg(long)]
        frame: Option<usize>,
        /// Start in predict mode.
        #[arg(long)]
        predict: bool,
        /// Carry the scene in the link even for a shipped lesson.
        #[arg(long)]
        scene: bool,
        /// The page the site is at (where `dist/` is served).
        #[arg(long, default_value = "http://localhost:8000/")]
        page: String,
    },
}

#[derive(clap::Args)]
struct ExportArgs {
    /// Lesson files, or names of shipped lessons; several make one deck.
    #[arg(required = true)]
    lessons: Vec<String>,
    /// The folder (png, svg) or file (the others) to write. An earlier
    /// export there is replaced whole; anything else is left alone.
    #[arg(long)]
    out: PathBuf,
    /// png or svg (a folder of frames), pdf, handout, gif, apng, html or
    /// pptx. Default: what --out's name says (lecture.pdf a PDF, loop.gif a
    /// GIF, walk.png an APNG, deck.html an HTML deck, talk.pptx a PowerPoint
    /// deck), else a folder of PNGs.
    #[arg(long, value_parser = Format::NAMES)]
    format: Option<String>,
    /// WIDTHxHEIGHT, from 320x180 to 7680x4320.
    #[arg(long, default_value = "1280x720", value_parser = export::parse_size)]
    size: (u32, u32),
    /// light (for slides), dark or print. Default: light; print for a handout.
    #[arg(long, value_parser = ["light", "dark", "print"])]
    theme: Option<String>,
    /// screen: every panel. projector: for a lecture hall: text at least
    /// 24 px at 1280x720, and only the scene, the caption and the panel
    /// that matters in each phase. Default: screen; projector for a
    /// handout, whose small frames need its large text.
    #[arg(long, value_parser = ["screen", "projector"])]
    preset: Option<String>,
    /// The handout's paper: a4 or letter.
    #[arg(long, value_parser = ["a4", "letter"])]
    paper: Option<String>,
    /// An animation's frames a second (gif, apng); the last is held 2 s.
    #[arg(long)]
    fps: Option<f32>,
    /// The panels to draw, in either preset: scene,tree,stack,output,code,caption
    /// (the scene is always drawn).
    #[arg(long, value_parser = render::Panels::parse)]
    panels: Option<render::Panels>,
    /// Which frames, numbered from 1 as the files are: 1-20,31.
    #[arg(long)]
    frames: Option<String>,
    /// Only the frames of these steps, as the trace names them: pop,emit.
    #[arg(long)]
    steps: Option<String>,
    /// Only the frames of the build or of the query.
    #[arg(long, value_parser = ["build", "query"])]
    phase: Option<String>,
    /// The most frames one export may write.
    #[arg(long, default_value_t = export::DEFAULT_MAX_FRAMES)]
    max_frames: usize,
    /// Where the lecturer's notes go. off (the default): never on a slide
    /// the hall sees, nor in a handout; in index.json and the HTML deck's
    /// notes (N) and presenter view (P), and the PowerPoint deck's notes
    /// pane. slide: on each slide, under the
    /// caption. pages (pdf): a notes page after each slide. pdfpc (pdf): a
    /// .pdfpc file beside the PDF, for the pdfpc presenter console.
    #[arg(long, value_parser = export::Notes::NAMES)]
    notes: Option<String>,
    /// A lecture title page first, with this title, which is also the
    /// document's (pdf, html, pptx, handout).
    #[arg(long)]
    title: Option<String>,
    /// The title page's subtitle (with --title).
    #[arg(long, requires = "title")]
    subtitle: Option<String>,
    /// The title page's date, as it should read: "24 December 2026" (with
    /// --title).
    #[arg(long, requires = "title")]
    date: Option<String>,
}

/// A line on stderr, as `eprintln!` writes it, but never a panic: with
/// stderr itself full or closed there is no one to tell, and the exit
/// code still says what happened.
macro_rules! say {
    ($($arg:tt)*) => {{
        let _ = writeln!(std::io::stderr(), $($arg)*);
    }};
}

/// Bad input: exit 2 with one message on stderr.
const BAD_INPUT: u8 = 2;

#[cfg(all(feature = "app", target_arch = "wasm32"))]
fn main() {
    treestep::app::platform::start();
}

/// The sandbox's window, on `lesson` or the default lesson.
#[cfg(all(feature = "app", not(target_arch = "wasm32")))]
fn open(lesson: Option<&str>, budget: run::Budget) -> ExitCode {
    match treestep::app::platform::run(lesson, budget) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            say!("error: {e}");
            ExitCode::from(BAD_INPUT)
        }
    }
}

/// A build without the window says so, and what it can do instead.
#[cfg(not(feature = "app"))]
fn open(_lesson: Option<&str>, _budget: run::Budget) -> ExitCode {
    say!("error: this treestep was built without the sandbox (the `app` feature); `treestep trace`, `check`, `link` and `export` work, or build it with the default features");
    ExitCode::from(BAD_INPUT)
}

#[cfg(not(target_arch = "wasm32"))]
fn main() -> ExitCode {
    // A closed output pipe (`treestep check ... | head -1`) ends the process
    // quietly, as it does any Unix filter, instead of a panic on the write.
    #[cfg(target_os = "linux")]
    // SAFETY: setting a signal's disposition to the default, before any
    // thread starts.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let cli = Cli::parse();
    let budget = run::Budget {
        max_steps: cli.max_steps,
    };
    // Bare `treestep` and `treestep open` fail the same way (no display, a
    // bad lesson): one line on stderr, exit 2.
    let Some(command) = cli.command else {
        return open(None, budget);
    };
    match command {
        Command::Trace { lesson, out } => trace(lesson.as_deref(), out.as_deref(), budget),
        Command::Check { lessons, steps } => check(&lessons, steps, budget),
        Command::Export(args) => export_lesson(&args, budget),
        Command::Link {
            lesson,
            frame,
            predict,
            scene,
            page,
        } => link(&lesson, frame, predict, scene, &page, budget),
        Command::Open { lesson } => open(Some(&lesson), budget),
        Command::Lessons => {
            let mut out = std::io::stdout().lock();
            let listed = lessons::BUILTIN.iter().try_for_each(|(name, json)| {
                let title = lesson::parse(json, name).map(|l| l.title).unwrap_or_default();
                writeln!(out, "{name:22} {title}")
            });
            wrote(listed.and_then(|()| out.flush()), "the list of lessons")
        }
    }
}

/// The end of a command that wrote to standard output: exit 0 if it was
/// all written; else exit 2 with one line (a full disk, `> /dev/full`). A
/// closed pipe (`| head`) ends the process quietly before this, by SIGPIPE.
fn wrote(r: std::io::Result<()>, what: &str) -> ExitCode {
    match to_stdout(r, what) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            say!("error: {e}");
            ExitCode::from(BAD_INPUT)
        }
    }
}

/// A write to standard output as a one-line error, a closed pipe aside.
fn to_stdout(r: std::io::Result<()>, what: &str) -> Result<(), String> {
    match r {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
            Err(format!("standard output: cannot write {what}: {e}"))
        }
        _ => Ok(()),
    }
}

fn link(name: &str, frame: Option<usize>, predict: bool, scene: bool, page: &str, budget: run::Budget) -> ExitCode {
    let fail = |e: String| {
        say!("error: {e}");
        ExitCode::from(BAD_INPUT)
    };
    let (l, outcome) = match lessons::open(Some(name), budget) {
        Ok(x) => x,
        Err(e) => return fail(e),
    };
    let frames = Frames::new(&l, &outcome).len();
    if let Some(f) = frame.filter(|&f| f == 0 || f > frames) {
        return fail(format!("--frame {f}: {name} has frames 1 to {frames}"));
    }
    let shipped = lessons::source_of(name).starts_with("builtin:");
    let place = treestep::link::Place {
        lesson: (shipped && !scene).then(|| name.to_string()),
        scene: (!shipped || scene).then(|| lesson::to_json(&l)),
        frame: frame.map(|f| f - 1),
        predict,
    };
    match place.fragment() {
        Ok(f) => {
            let mut out = std::io::stdout().lock();
            wrote(writeln!(out, "{page}#{f}").and_then(|()| out.flush()), "the link")
        }
        Err(e) => fail(format!("{name}: {e}")),
    }
}

fn trace(arg: Option<&str>, to: Option<&std::path::Path>, budget: run::Budget) -> ExitCode {
    if let Some(e) = to.and_then(|p| export::file::check_target(p).err()) {
        say!("error: {e}");
        return ExitCode::from(BAD_INPUT);
    }
    let bar = progress::slow_spinner("building and tracing");
    let opened = lessons::open_run(arg, budget);
    match opened {
        Ok((l, outcome, notes)) => {
            bar.set_message(format!("writing the trace of {} steps", outcome.step_count()));
            // Streamed as it is written.
            let done = match to {
                Some(p) => export::file::write_with(p, |w| {
                    run::write_trace(
                        &l,
                        &outcome,
                        progress::Counted::new(w, bar.clone(), "writing the trace"),
                    )
                })
                .map_err(|e| e.to_string()),
                None => {
                    let out = progress::Counted::new(std::io::stdout().lock(), bar.clone(), "writing the trace");
                    to_stdout(run::write_trace(&l, &outcome, out), "the trace")
                }
            };
            bar.finish_and_clear();
            match (done, notes) {
                (Ok(()), Ok(())) => ExitCode::SUCCESS,
                // The whole trace is written: it shows the steps a note can
                // name. The lesson is still refused, as `check` refuses it.
                (Ok(()), Err(e)) => {
                    say!("error: {e} (the trace is written whole)");
                    ExitCode::from(BAD_INPUT)
                }
                (Err(e), _) => {
                    say!("error: {e}");
                    ExitCode::from(BAD_INPUT)
                }
            }
        }
        Err(e) => {
            bar.finish_and_clear();
            say!("error: {e}");
            ExitCode::from(BAD_INPUT)
        }
    }
}

fn check(paths: &[PathBuf], steps: bool, budget: run::Budget) -> ExitCode {
    let mut bad = 0;
    let mut out = std::io::stdout().lock();
    for p in paths {
        let arg = p.to_string_lossy();
        match lessons::open_run(Some(&arg), budget) {
            Ok((l, outcome, notes)) => {
                let said = match notes {
                    Ok(()) => writeln!(out, "ok: {} ({}: {})", p.display(), l.scene.kind(), l.title),
                    Err(e) => {
                        say!("error: {e}");
                        bad += 1;
                        Ok(())
                    }
                };
                let listed = said.and_then(|()| if steps { list_steps(&mut out, &outcome) } else { Ok(()) });
                if let Err(e) = listed.and_then(|()| out.flush()) {
                    return wrote(Err(e), "the check's results");
                }
            }
            Err(e) => {
                say!("error: {e}");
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

/// Every step of a run, one a line, as a note's `at` names it: its number
/// (step 1 is frame 2; frame 1 is the scene) and the step as the trace
/// writes it.
fn list_steps(out: &mut impl Write, outcome: &run::Outcome) -> std::io::Result<()> {
    for k in 0..outcome.step_count() {
        if let Some(s) = outcome.step_json(k) {
            writeln!(
                out,
                "  step {}: {}",
                k + 1,
                serde_json::to_string(&s).unwrap_or_default()
            )?;
        }
    }
    Ok(())
}

fn export_lesson(args: &ExportArgs, budget: run::Budget) -> ExitCode {
    let fail = |e: String| {
        say!("error: {e}");
        ExitCode::from(BAD_INPUT)
    };
    let given = args
        .format
        .as_deref()
        .map(|f| Format::parse(f).expect("clap checks the format"));
    let format = match Format::for_out(given, &args.out) {
        Ok(f) => f,
        Err(e) => return fail(e),
    };
    if args.paper.is_some() && format != Format::Handout {
        return fail("--paper is for --format handout".into());
    }
    if args.fps.is_some() && !matches!(format, Format::Gif | Format::Apng) {
        return fail("--fps is for --format gif or apng".into());
    }
    if matches!(args.notes.as_deref(), Some("pages" | "pdfpc")) && format != Format::Pdf {
        return fail(format!(
            "--notes {} is for --format pdf; a {} takes --notes off or slide",
            args.notes.as_deref().unwrap_or_default(),
            format.name()
        ));
    }
    if args.title.is_some() && !format.takes_several() {
        return fail("--title is for a deck: --format pdf, html, pptx or handout".into());
    }
    if args.lessons.len() > 1 && !format.takes_several() {
        return fail(format!(
            "--format {} takes one lesson; several lessons go into one deck with --format pdf, handout, html or pptx",
            format.name()
        ));
    }
    let handout = format == Format::Handout;
    let theme = args.theme.as_deref().unwrap_or(if handout { "print" } else { "light" });
    let preset = args
        .preset
        .as_deref()
        .unwrap_or(if handout { "projector" } else { "screen" });
    let choice = export::Choice {
        frames: args.frames.as_deref(),
        steps: args.steps.as_deref(),
        phase: args.phase.as_deref(),
    };
    let mut opened = Vec::new();
    for arg in &args.lessons {
        let (l, outcome) = match lessons::open(Some(arg), budget) {
            Ok(x) => x,
            Err(e) => return fail(e),
        };
        let frames = match export::choose_frames(&Frames::new(&l, &outcome), &choice) {
            Ok(f) => f,
            Err(e) if args.lessons.len() > 1 => return fail(format!("{arg}: {e}")),
            Err(e) => return fail(e),
        };
        opened.push((arg.as_str(), l, outcome, frames));
    }
    let job = Job {
        out: args.out.clone(),
        format,
        size: args.size,
        theme: ThemeName::parse(theme).expect("clap checks the theme"),
        preset: if preset == "projector" {
            render::Preset::Projector
        } else {
            render::Preset::Screen
        },
        panels: args.panels,
        frames: None,
        progress: true,
        source: args.lessons.join(" "),
        counter: None,
        max_frames: args.max_frames,
        max_bytes: None,
        notes: args.notes.as_deref().and_then(export::Notes::parse).unwrap_or_default(),
        paper: args.paper.as_deref().and_then(export::Paper::parse).unwrap_or_default(),
        fps: args.fps.unwrap_or(export::anim::DEFAULT_FPS),
    };
    let started = std::time::Instant::now();
    let from = |arg: &str| {
        let from = lessons::source_of(arg);
        match from.strip_prefix("builtin:") {
            Some(name) => format!("the shipped lesson {name}"),
            None => from,
        }
    };
    if !format.is_folder() {
        let parts = opened
            .iter()
            .map(|(arg, l, o, frames)| export::Part {
                lesson: l,
                outcome: o,
                source: arg.to_string(),
                frames: frames.clone().unwrap_or_else(|| (0..Frames::new(l, o).len()).collect()),
            })
            .collect();
        let cover = args.title.as_ref().map(|t| export::Cover {
            title: t.clone(),
            subtitle: args.subtitle.clone(),
            date: args.date.clone(),
        });
        let deck = export::Deck::new(parts, format).with_cover(cover);
        return match export::export_deck(&deck, &job) {
            Ok(s) => {
                let what = if args.lessons.len() == 1 {
                    from(&args.lessons[0])
                } else {
                    format!("{} lessons", args.lessons.len())
                };
                say!(
                    "wrote {} of {what} as {} ({:.1} MB) to {} in {:.1} s",
                    treestep::render::text::count(s.frames, "frame"),
                    format.name(),
                    s.bytes as f64 / 1e6,
                    s.file.display(),
                    started.elapsed().as_secs_f64()
                );
                if let Some(p) = &s.pdfpc {
                    say!("wrote the lecturer's notes for pdfpc to {}", p.display());
                }
                if let Some(k) = &s.kept {
                    say!("note: the .pdfpc that was there is kept as {}", k.display());
                }
                ExitCode::SUCCESS
            }
            Err(e) => fail(e.to_string()),
        };
    }
    let (arg, l, outcome, frames) = opened.remove(0);
    let job = Job {
        frames,
        source: arg.to_string(),
        ..job
    };
    match export::export(&l, &outcome, &job) {
        Ok(s) => {
            say!(
                "wrote {} of {}, with index.json and contact-sheet.png, to {} in {:.1} s",
                if s.frames == 1 {
                    "1 frame".to_string()
                } else {
                    format!("{} frames", s.frames)
                },
                from(arg),
                s.dir.display(),
                started.elapsed().as_secs_f64()
            );
            for n in s.kept_notes() {
                say!("note: {n}");
            }
            ExitCode::SUCCESS
        }
        Err(e) => fail(e.to_string()),
    }
}
