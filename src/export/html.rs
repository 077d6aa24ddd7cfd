//! A deck as one self-contained HTML file: the same slides as the PDF of
//! the same export, each an SVG whose text is drawn with glyph outlines
//! defined once for the whole deck (and kept as invisible text for copy),
//! so it opens from `file://` with no network and no other files and looks
//! the same in every browser.
//!
//! Each slide is kept deflated, in base64, in a `<script>` block that the
//! browser reads past without building anything, and is decoded only when
//! it is shown (with the slides on either side, ahead of time): a deck of
//! thousands of slides opens at any of them at once.
//!
//! Arrow keys, Space, Page Up/Down, Home and End move through it, as do
//! clicks (the left third of the window goes back); N shows the lecturer's
//! notes, and P opens the presenter view: the same file in a second window
//! (`deck.html?presenter`), with the slide, the next one, the notes and a
//! timer, kept in step with the deck. The address follows the slide:
//! `deck.html#12` opens at slide 12.

use super::deck::{Deck, Drawn};
use super::{ExportError, Job, MARK};
use crate::render::svg::{self, Glyphs};
use crate::render::Style;
use std::fmt::Write;

/// A slide's SVG, deflated (raw, as the browser's `DecompressionStream`
/// reads it) and in base64, and the glyphs its text uses.
fn pack(d: &Drawn) -> (String, Glyphs) {
    use base64::Engine;
    let mut glyphs = Glyphs::default();
    let (w, h) = (d.list.width, d.list.height);
    let doc = format!(
        r#"<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {w} {h}" preserveAspectRatio="xMidYMin meet" role="img">{}</svg>"#,
        svg::render_sharing(&d.list, &mut glyphs, 0.0)
    );
    let packed = miniz_oxide::deflate::compress_to_vec(doc.as_bytes(), 6);
    (base64::engine::general_purpose::STANDARD.encode(packed), glyphs)
}

const SCRIPT: &str = r#"
const slides = Array.from(document.querySelectorAll('.slide'));
const fill = document.getElementById('fill');
const decoding = new Map();
// A slide's SVG, inflated from its script block the first time it is needed.
function decode(k) {
  if (k < 0 || k >= slides.length) return Promise.resolve();
  if (!decoding.has(k)) {
    const s = slides[k];
    const data = s.querySelector('script.data');
    const bytes = Uint8Array.from(atob(data.textContent.trim()), (c) => c.charCodeAt(0));
    const text = new Response(new Blob([bytes]).stream().pipeThrough(new DecompressionStream('deflate-raw'))).text();
    decoding.set(k, text.then((svg) => { s.querySelector('.frame').innerHTML = svg; data.remove(); }));
  }
  return decoding.get(k);
}
let at = 0;
// The presenter view (P): this deck in a second window, showing the slide,
// the next one, the notes and a timer; the two keep in step through a
// BroadcastChannel (and, where a browser gives file:// pages no shared
// channel, through the window that opened the other).
const presenter = new URLSearchParams(location.search).has('presenter');
const channel = typeof BroadcastChannel === 'function' ? new BroadcastChannel('treestep-deck:' + document.title + ':' + slides.length) : null;
let other = null;
function tell(k) {
  const m = { treestepDeck: true, at: k };
  if (channel) channel.postMessage(m);
  const w = presenter ? window.opener : other;
  if (w && !w.closed) w.postMessage(m, '*');
}
function hear(m) {
  if (m && m.treestepDeck && m.at !== at) show(m.at, false);
}
if (channel) channel.onmessage = (e) => hear(e.data);
addEventListener('message', (e) => hear(e.data));
function openPresenter() {
  const url = location.href.split('#')[0].split('?')[0] + '?presenter#' + (at + 1);
  other = window.open(url, 'treestep-presenter', 'width=1280,height=800');
}
const started = Date.now();
function clock() {
  const s = Math.floor((Date.now() - started) / 1000);
  document.getElementById('p-timer').textContent = String(Math.floor(s / 60)).padStart(2, '0') + ':' + String(s % 60).padStart(2, '0');
}
function pane(id, k) {
  const p = document.getElementById(id);
  p.dataset.at = k < slides.length ? k + 1 : '';
  if (k >= slides.length) { p.querySelector('.frame').innerHTML = ''; return; }
  decode(k).then(() => {
    if (Number(p.dataset.at) === k + 1) p.querySelector('.frame').innerHTML = slides[k].querySelector('.frame').innerHTML;
  });
}
function showPresenter() {
  pane('p-cur', at);
  pane('p-next', at + 1);
  document.getElementById('p-note').textContent = slides[at].querySelector('.note').textContent;
  document.getElementById('p-place').textContent = (at + 1) + ' / ' + slides.length;
}
function show(k, told) {
  k = Math.max(0, Math.min(slides.length - 1, k));
  slides[at].hidden = true;
  at = k;
  if (presenter) showPresenter(); else slides[at].hidden = false;
  if (told !== false) tell(at);
  decode(at).then(() => { decode(at + 1); decode(at - 1); });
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
  else if ((k === 'n' || k === 'N') && !presenter) document.body.classList.toggle('notes');
  else if ((k === 'p' || k === 'P') && !presenter) openPresenter();
  else return;
  e.preventDefault();
});
addEventListener('click', (e) => {
  if (e.target.closest('.note') || e.target.closest('#presenter')) return;
  show(e.clientX < innerWidth / 3 ? at - 1 : at + 1);
});
if (presenter) {
  document.body.classList.add('presenting');
  document.title = 'Presenter: ' + document.title;
  clock();
  setInterval(clock, 1000);
}
fromHash();
"#;

pub fn write(deck: &Deck, job: &Job, style: &Style, tick: &dyn Fn()) -> Result<Vec<u8>, ExportError> {
    let th = &style.theme;
    let mut glyphs = Glyphs::default();
    let mut slides = String::new();
    let mut k = 0usize;
    deck.each(style, job.workers(), pack, |d: Drawn, (packed, used)| {
        glyphs.absorb(used);
        k += 1;
        let note = match &d.note {
            Some(n) => format!(r#"<div class="note">{}</div>"#, svg::escape(n)),
            None => r#"<div class="note none">No note on this frame.</div>"#.to_string(),
        };
        let _ = write!(
            slides,
            r#"<section class="slide" id="slide-{k}" data-phase="{}" aria-label="{}"{}>
<div class="frame"></div>
<script class="data" type="application/x-treestep-slide">{packed}</script>
{note}
</section>
"#,
            d.phase,
            svg::escape(&d.caption),
            if k == 1 { "" } else { " hidden" },
        );
        tick();
        Ok(())
    })?;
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
.frame > svg {{ width: 100%; height: 100%; display: block; }}
.note {{ display: none; flex: 0 0 auto; max-height: 30vh; overflow: auto; padding: 10px 24px; font-size: 20px; line-height: 1.35; border-top: 1px solid {edge}; background: {panel}; }}
.note.none {{ color: {muted}; }}
body.notes .note {{ display: block; }}
#bar {{ position: fixed; left: 0; right: 0; bottom: 0; height: 6px; background: {edge}; }}
#presenter {{ display: none; }}
body.presenting .slide {{ display: none; }}
body.presenting #presenter {{ display: grid; position: absolute; inset: 0 0 6px 0; grid-template-columns: minmax(0, 62fr) minmax(0, 38fr); grid-template-rows: auto 1fr auto; gap: 12px; padding: 12px; box-sizing: border-box; }}
#p-cur {{ grid-row: 1 / 3; }}
#p-cur, #p-next {{ display: flex; flex-direction: column; min-height: 0; }}
#p-cur .frame, #p-next .frame {{ flex: 1 1 auto; min-height: 0; border: 1px solid {edge}; }}
.p-label {{ font-size: 16px; color: {muted}; margin-bottom: 4px; }}
#p-note {{ grid-column: 1 / 3; font-size: 26px; line-height: 1.35; padding: 10px 14px; background: {panel}; border-top: 1px solid {edge}; max-height: 30vh; overflow: auto; }}
#p-side {{ display: flex; flex-direction: column; gap: 12px; }}
#p-timer {{ font-size: 48px; font-variant-numeric: tabular-nums; }}
#p-place {{ font-size: 22px; color: {muted}; }}
#fill {{ height: 100%; width: 0; background: {accent}; }}
</style>
</head>
<body>
<svg width="0" height="0" style="position:absolute" aria-hidden="true">
{defs}</svg>
{slides}<div id="presenter" aria-label="presenter view">
<div id="p-cur"><div class="p-label">Now</div><div class="frame"></div></div>
<div id="p-side"><div id="p-next"><div class="p-label">Next</div><div class="frame"></div></div><div id="p-timer">00:00</div><div id="p-place"></div></div>
<div id="p-note"></div>
</div>
<div id="bar" role="progressbar" aria-label="place in the deck" aria-valuemin="1" aria-valuemax="{n}" aria-valuenow="1"><div id="fill"></div></div>
<script>{SCRIPT}</script>
</body>
</html>
"#,
        version = env!("CARGO_PKG_VERSION"),
        title = svg::escape(&deck.title()),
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
