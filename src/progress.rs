//! Progress on stderr for the command line: shown on a terminal only, and
//! only for work that takes long enough to need it.

use std::io::Write;

/// A spinner on stderr for work that takes over a second, and only when
/// stderr is a terminal: a trace's output is often piped, and its log kept.
pub fn slow_spinner(what: &str) -> indicatif::ProgressBar {
    let bar = indicatif::ProgressBar::hidden();
    bar.set_style(
        indicatif::ProgressStyle::with_template("{spinner} {msg} ({elapsed})").expect("the template is valid"),
    );
    bar.set_message(what.to_string());
    let shown = bar.clone();
    std::thread::spawn(move || {
        std::thread::sleep(std::time::Duration::from_secs(1));
        if !shown.is_finished() {
            shown.set_draw_target(indicatif::ProgressDrawTarget::stderr());
            shown.enable_steady_tick(std::time::Duration::from_millis(120));
        }
    });
    bar
}

/// Counts what passes through, for the spinner's message.
pub struct Counted<W> {
    inner: W,
    bytes: u64,
    bar: indicatif::ProgressBar,
    what: &'static str,
}

impl<W> Counted<W> {
    /// Counts into `bar`'s message, as "WHAT: N MB".
    pub fn new(inner: W, bar: indicatif::ProgressBar, what: &'static str) -> Self {
        Counted {
            inner,
            bytes: 0,
            bar,
            what,
        }
    }
}

impl<W: Write> Write for Counted<W> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let n = self.inner.write(buf)?;
        let before = self.bytes >> 20;
        self.bytes += n as u64;
        if self.bytes >> 20 != before {
            self.bar.set_message(format!("{}: {} MB", self.what, self.bytes >> 20));
        }
        Ok(n)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.inner.flush()
    }
}

/// The bar of an export, frame by frame (it hides itself off a terminal).
pub fn frames_bar(frames: usize) -> indicatif::ProgressBar {
    let b = indicatif::ProgressBar::new(frames as u64);
    b.set_style(
        indicatif::ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} frames, {eta} left")
            .expect("the template is valid")
            .progress_chars("=> "),
    );
    b.set_message("exporting");
    b
}
