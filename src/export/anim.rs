//! A deck as a looping animation, for a course page: GIF or APNG, at
//! `--fps` frames a second, the last frame held for two seconds. After the
//! first, a frame stores only the rectangle that changed, with the pixels
//! that stayed the same inside it left transparent, so a step that moves
//! one node costs little more than that node.
//!
//! A GIF holds at most 256 colours a frame. The frames are a few flat
//! colours and their anti-aliased edges, so each frame's palette is its
//! most used colours, exactly, and the rare edge shades take the nearest
//! of them.

use super::deck::Deck;
use super::{ExportError, Job, MARK};
use crate::render::{skia, Style};
use std::collections::HashMap;

/// The default rate, in frames a second.
pub const DEFAULT_FPS: f32 = 2.0;
/// How long the last frame stays before the loop starts again.
pub const HOLD_MS: u32 = 2000;
/// The fastest rate: a GIF's delays are whole hundredths of a second, and
/// viewers slow anything under two of them.
pub const MAX_FPS: f32 = 50.0;

/// The frames' pixels, RGBA.
type Rgba = Vec<u8>;

/// The milliseconds at which frame `i` of `n` starts (and `n`: the end).
fn start_ms(i: usize, n: usize, fps: f32) -> u64 {
    let step = |k: usize| (k as f64 * 1000.0 / fps as f64).round() as u64;
    if i < n {
        step(i)
    } else {
        step(n.saturating_sub(1)) + HOLD_MS as u64
    }
}

/// The smallest rectangle `(x, y, w, h)` holding every pixel that differs;
/// `None` if none does.
fn changed(a: &[u8], b: &[u8], w: usize, h: usize) -> Option<(usize, usize, usize, usize)> {
    let row = |y: usize| a[y * w * 4..(y + 1) * w * 4] != b[y * w * 4..(y + 1) * w * 4];
    let top = (0..h).find(|&y| row(y))?;
    let bottom = (0..h).rev().find(|&y| row(y))?;
    let px = |x: usize, y: usize| a[(y * w + x) * 4..(y * w + x) * 4 + 4] != b[(y * w + x) * 4..(y * w + x) * 4 + 4];
    let col = |x: usize| (top..=bottom).any(|y| px(x, y));
    let left = (0..w).find(|&x| col(x))?;
    let right = (0..w).rev().find(|&x| col(x))?;
    Some((left, top, right - left + 1, bottom - top + 1))
}

/// A palette of at most `max` colours for the pixels given, and each
/// pixel's index in it: the most used colours exactly (ties by colour, so
/// that it is deterministic), the rest mapped to the nearest of them.
fn quantize(pixels: &[u32], max: usize) -> (Vec<u32>, Vec<u8>) {
    let mut count: HashMap<u32, u32> = HashMap::new();
    for &p in pixels {
        *count.entry(p).or_default() += 1;
    }
    let mut by_use: Vec<(u32, u32)> = count.into_iter().collect();
    by_use.sort_unstable_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
    let palette: Vec<u32> = by_use.iter().take(max).map(|&(c, _)| c).collect();
    let mut index: HashMap<u32, u8> = palette.iter().enumerate().map(|(i, &c)| (c, i as u8)).collect();
    let ch = |c: u32, s: u32| ((c >> s) & 0xFF) as i32;
    let out = pixels
        .iter()
        .map(|&p| {
            *index.entry(p).or_insert_with(|| {
                // Nearest by a weighted distance that follows the eye's
                // sensitivity to each channel.
                let d = |q: u32| {
                    let (dr, dg, db) = (ch(p, 16) - ch(q, 16), ch(p, 8) - ch(q, 8), ch(p, 0) - ch(q, 0));
                    2 * dr * dr + 4 * dg * dg + 3 * db * db
                };
                (0..palette.len()).min_by_key(|&i| (d(palette[i]), i)).unwrap_or(0) as u8
            })
        })
        .collect();
    (palette, out)
}

/// What changed since the last frame, ready to encode.
struct Patch {
    rect: (usize, usize, usize, usize),
    /// RGBA, unchanged pixels transparent (except in the first frame).
    pixels: Rgba,
}

fn patch(prev: Option<&[u8]>, cur: &[u8], w: usize, h: usize) -> Patch {
    let Some(prev) = prev else {
        return Patch {
            rect: (0, 0, w, h),
            pixels: cur.to_vec(),
        };
    };
    // An unchanged frame still needs a pixel to carry its time.
    let rect = changed(prev, cur, w, h).unwrap_or((0, 0, 1, 1));
    let (x0, y0, rw, rh) = rect;
    let mut pixels = Vec::with_capacity(rw * rh * 4);
    for y in y0..y0 + rh {
        for x in x0..x0 + rw {
            let i = (y * w + x) * 4;
            if prev[i..i + 4] == cur[i..i + 4] {
                pixels.extend_from_slice(&[0, 0, 0, 0]);
            } else {
                pixels.extend_from_slice(&cur[i..i + 3]);
                pixels.push(255);
            }
        }
    }
    Patch { rect, pixels }
}

fn gif_err(e: gif::EncodingError) -> ExportError {
    ExportError(format!("the GIF could not be written: {e}"))
}

fn png_err(e: png::EncodingError) -> ExportError {
    ExportError(format!("the APNG could not be written: {e}"))
}

/// Renders the deck's slides to pixels on the workers and hands each
/// frame's patch, with its delay in milliseconds, to `put`, in order.
fn patches(
    deck: &Deck,
    job: &Job,
    style: &Style,
    tick: &dyn Fn(),
    mut put: impl FnMut(Patch, u64) -> Result<(), ExportError>,
) -> Result<(), ExportError> {
    let (w, h) = (style.width as usize, style.height as usize);
    let n = deck.slides().len();
    let mut prev: Option<Rgba> = None;
    let mut k = 0;
    deck.each(
        style,
        job.workers(),
        |d| skia::render(&d.list).take(),
        |_, cur| {
            let p = patch(prev.as_deref(), &cur, w, h);
            let delay = start_ms(k + 1, n, job.fps) - start_ms(k, n, job.fps);
            put(p, delay)?;
            prev = Some(cur);
            k += 1;
            tick();
            Ok(())
        },
    )
}

pub fn write_gif(deck: &Deck, job: &Job, style: &Style, tick: &dyn Fn()) -> Result<Vec<u8>, ExportError> {
    let (w, h) = (style.width as u16, style.height as u16);
    let mut out = Vec::new();
    {
        let mut enc = gif::Encoder::new(&mut out, w, h, &[]).map_err(gif_err)?;
        enc.set_repeat(gif::Repeat::Infinite).map_err(gif_err)?;
        enc.write_raw_extension(gif::Extension::Comment.into(), &[MARK.as_bytes()])
            .map_err(gif_err)?;
        // The delay is in hundredths: each frame's is where the next starts,
        // rounded, less where it starts, so that the rounding never adds up.
        let mut t_ms = 0u64;
        patches(deck, job, style, tick, |p, delay| {
            let (x, y, rw, rh) = p.rect;
            let rgb: Vec<u32> = p
                .pixels
                .chunks_exact(4)
                .filter(|c| c[3] != 0)
                .map(|c| u32::from_be_bytes([0, c[0], c[1], c[2]]))
                .collect();
            let has_clear = rgb.len() < rw * rh;
            let (palette, idx) = quantize(&rgb, if has_clear { 255 } else { 256 });
            let clear = palette.len() as u8;
            let mut it = idx.into_iter();
            let buffer: Vec<u8> = p
                .pixels
                .chunks_exact(4)
                .map(|c| if c[3] == 0 { clear } else { it.next().unwrap_or(0) })
                .collect();
            let mut pal: Vec<u8> = palette
                .iter()
                .flat_map(|c| [(c >> 16) as u8, (c >> 8) as u8, *c as u8])
                .collect();
            if has_clear {
                pal.extend_from_slice(&[0, 0, 0]);
            }
            let cs = |ms: u64| (ms + 5) / 10;
            let frame = gif::Frame {
                delay: (cs(t_ms + delay) - cs(t_ms)).min(u16::MAX as u64) as u16,
                dispose: gif::DisposalMethod::Keep,
                transparent: has_clear.then_some(clear),
                left: x as u16,
                top: y as u16,
                width: rw as u16,
                height: rh as u16,
                palette: Some(pal),
                buffer: std::borrow::Cow::Owned(buffer),
                ..gif::Frame::default()
            };
            t_ms += delay;
            enc.write_frame(&frame).map_err(gif_err)
        })?;
    }
    Ok(out)
}

pub fn write_apng(deck: &Deck, job: &Job, style: &Style, tick: &dyn Fn()) -> Result<Vec<u8>, ExportError> {
    let n = deck.slides().len() as u32;
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, style.width, style.height);
        enc.set_color(png::ColorType::Rgba);
        enc.set_depth(png::BitDepth::Eight);
        enc.set_compression(png::Compression::Balanced);
        enc.add_text_chunk("Software".into(), MARK.into()).map_err(png_err)?;
        enc.set_animated(n.max(1), 0).map_err(png_err)?;
        let mut wr = enc.write_header().map_err(png_err)?;
        patches(deck, job, style, tick, |p, delay| {
            let (x, y, rw, rh) = p.rect;
            wr.set_frame_position(0, 0).map_err(png_err)?;
            wr.set_frame_dimension(rw as u32, rh as u32).map_err(png_err)?;
            wr.set_frame_position(x as u32, y as u32).map_err(png_err)?;
            wr.set_dispose_op(png::DisposeOp::None).map_err(png_err)?;
            wr.set_blend_op(png::BlendOp::Over).map_err(png_err)?;
            wr.set_frame_delay(delay.min(u16::MAX as u64) as u16, 1000)
                .map_err(png_err)?;
            wr.write_image_data(&p.pixels).map_err(png_err)
        })?;
        wr.finish().map_err(png_err)?;
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn delays_add_up_to_the_rate_and_the_hold() {
        let n = 7;
        for fps in [1.0, 2.0, 3.0, 7.5, 50.0] {
            let total: u64 = (0..n).map(|i| start_ms(i + 1, n, fps) - start_ms(i, n, fps)).sum();
            let want = ((n - 1) as f64 * 1000.0 / fps as f64).round() as u64 + HOLD_MS as u64;
            assert_eq!(total, want, "fps {fps}");
            assert_eq!(start_ms(n, n, fps) - start_ms(n - 1, n, fps), HOLD_MS as u64);
        }
    }

    #[test]
    fn the_changed_rectangle_is_the_least_that_holds_every_change() {
        let (w, h) = (9, 7);
        let a = vec![7u8; w * h * 4];
        assert_eq!(changed(&a, &a, w, h), None);
        let mut b = a.clone();
        for (x, y) in [(2, 5), (6, 1), (3, 3)] {
            b[(y * w + x) * 4 + 1] = 0;
        }
        assert_eq!(changed(&a, &b, w, h), Some((2, 1, 5, 5)));
    }

    #[test]
    fn a_palette_keeps_the_most_used_colours_exactly() {
        let mut px = vec![0x102030u32; 50];
        px.extend(std::iter::repeat_n(0xFFFFFFu32, 30));
        px.extend((0..30u32).map(|i| 0x800000 + i));
        let (pal, idx) = quantize(&px, 4);
        assert_eq!(pal.len(), 4);
        assert_eq!(pal[0], 0x102030);
        assert_eq!(pal[1], 0xFFFFFF);
        assert!(idx[..50].iter().all(|&i| i == 0));
        assert!(idx[50..80].iter().all(|&i| i == 1));
        // Every other shade took a colour near it, never white or the dark one.
        assert!(idx[80..].iter().all(|&i| i >= 2));
    }
}
