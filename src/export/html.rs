//! A deck as one self-contained HTML file: every slide inline as SVG, its
//! text drawn with glyph outlines defined once for the whole deck (and kept
//! as invisible text for search and copy), so it opens from `file://` with
//! no network and no other files and looks the same in every browser.
//!
//! Arrow keys, Space, Page Up/Down, Home and End move through it, as do
//! clicks (the left third of the window goes back); N shows the lecturer's
//! notes. The address follows the slide: `deck.html#12` opens at slide 12.

use super::deck::{Deck, Drawn};
use super::{ExportError, Job, MARK};
use crate::render::display::{Anchor, DisplayList, Font, Item, Pt, Text};
use crate::render::layout::BASE;
use crate::render::svg::{self, Glyphs};
use crate::render::{text, Preset, Style};
use std::fmt::Write;

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The caption under a frame, as a strip the frame's width, at the size a
/// hall can read (22 px at 1280 wide; 26 on the projector preset).
pub fn caption_strip(caption: &str, style: &Style) -> DisplayList {
    let s = style.width as f32 / BASE.0;
    let size = if style.preset == Preset::Projector { 26.0 } else { 22.0 } * s;
    let margin = 24.0 * s;
    let width = style.width as f32 - 2.0 * margin;
    let lines = text::wrap(Font::Sans, size, caption, width);
    let lh = text::line_height(Font::Sans, size) * 1.1;
    let h = (2.0 * 12.0 * s + lines.len().max(1) as f32 * lh).ceil();
    let mut list = DisplayList::new(style.width, h as u32, style.theme.background);
    list.heavy = style.preset.heavy_text();
    for (k, l) in lines.iter().enumerate() {
        list.push(Item::Text(Text {
            pos: Pt::new(margin, 12.0 * s + k as f32 * lh),
            text: l.clone(),
            size,
            anchor: Anchor::TopLeft,
            font: Font::Sans,
            color: style.theme.text,
        }));
    }
    list
}

const SCRIPT: &str = r#"
const slides = Array.from(document.querySelectorAll('.slide'));
const fill = document.getElementById('fill');
let at = 0;
function show(k) {
  k = Math.max(0, Math.min(slides.length - 1, k));
  slides[at].hidden = true;
  at = k;
  slides[at].hidden = false;
  fill.style.width = ((at + 1) / slides.length * 100) + '%';
  document.getElementById('bar').setAttribute('aria-valuenow', at + 1);
  const want = '#' + (at + 1);
  if (location.hash !== want) {
    try { history.replaceState(null, '', want); } catch (e) { location.hash = want; }
  }
}
function fromHash() {
  const n = parseInt(location.hash.slice(1), 10);
  show(Number.isFinite(n) ? n - 1 : 0);
}
addEventListener('hashchange', fromHash);
addEventListener('keydown', (e) => {
  if (e.altKey || e.ctrlKey || e.metaKey) return;
  const k = e.key;
  if (k === 'ArrowRight' || k === 'ArrowDown' || k === 'PageDown' || (k === ' ' && !e.shiftKey)) show(at + 1);
  else if (k === 'ArrowLeft' || k === 'ArrowUp' || k === 'PageUp' || (k === ' ' && e.shiftKey)) show(at - 1);
  else if (k === 'Home') show(0);
  else if (k === 'End') show(slides.length - 1);
  else if (k === 'n' || k === 'N') document.body.classList.toggle('notes');
  else return;
  e.preventDefault();
});
addEventListener('click', (e) => {
  if (e.target.closest('.note')) return;
  show(e.clientX < innerWidth / 3 ? at - 1 : at + 1);
});
fromHash();
"#;

pub fn write(deck: &Deck, job: &Job, style: &Style, tick: &dyn Fn()) -> Result<Vec<u8>, ExportError> {
    let th = &style.theme;
    let mut glyphs = Glyphs::default();
    let mut slides = String::new();
    let mut k = 0usize;
    deck.each(
        style,
        job.workers(),
        |d: &Drawn| caption_strip(&d.caption, style),
        |d, strip| {
            k += 1;
            let (w, h) = (d.list.width, d.list.height);
            let total = h + strip.height;
            let note = match &d.note {
                Some(n) => format!(r#"<div class="note">{}</div>"#, escape(n)),
                None => r#"<div class="note none">No note on this frame.</div>"#.to_string(),
            };
            let _ = write!(
                slides,
                r#"<section class="slide" id="slide-{k}" data-phase="{}" aria-label="{}"{}>
<svg class="frame" xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {w} {total}" preserveAspectRatio="xMidYMin meet" role="img">
{}{}</svg>
{note}
</section>
"#,
                d.phase,
                escape(&d.caption),
                if k == 1 { "" } else { " hidden" },
                svg::render_sharing(&d.list, &mut glyphs, 0.0),
                svg::render_sharing(&strip, &mut glyphs, h as f32),
            );
            tick();
            Ok(())
        },
    )?;
    let mut o = String::new();
    let _ = write!(
        o,
        r#"<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="generator" content="{MARK} {version}">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>{title}</title>
<style>
html, body {{ margin: 0; height: 100%; background: {bg}; color: {fg}; overflow: hidden; }}
body {{ font-family: Ubuntu, "DejaVu Sans", "Segoe UI", sans-serif; }}
.slide {{ position: absolute; left: 0; right: 0; top: 0; bottom: 6px; display: flex; flex-direction: column; }}
.slide[hidden] {{ display: none; }}
.frame {{ flex: 1 1 auto; min-height: 0; width: 100%; display: block; }}
.note {{ display: none; flex: 0 0 auto; max-height: 30vh; overflow: auto; padding: 10px 24px; font-size: 20px; line-height: 1.35; border-top: 1px solid {edge}; background: {panel}; }}
.note.none {{ color: {muted}; }}
body.notes .note {{ display: block; }}
#bar {{ position: fixed; left: 0; right: 0; bottom: 0; height: 6px; background: {edge}; }}
#fill {{ height: 100%; width: 0; background: {accent}; }}
</style>
</head>
<body>
<svg width="0" height="0" style="position:absolute" aria-hidden="true">
{defs}</svg>
{slides}<div id="bar" role="progressbar" aria-label="place in the deck" aria-valuemin="1" aria-valuemax="{n}" aria-valuenow="1"><div id="fill"></div></div>
<script>{SCRIPT}</script>
</body>
</html>
"#,
        version = env!("CARGO_PKG_VERSION"),
        title = escape(&deck.title()),
        bg = th.background.hex(),
        fg = th.text.hex(),
        muted = th.muted.hex(),
        edge = th.panel_edge.hex(),
        panel = th.panel.hex(),
        accent = th.current.hex(),
        defs = glyphs.defs(),
        n = k,
    );
    Ok(o.into_bytes())
}
