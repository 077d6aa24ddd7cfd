//! The tiny-skia backend: a display list to pixels, and pixels to PNG.

use super::display::{Dash, DisplayList, Item, Pt, Rgba, Stroke};
use super::text;
use tiny_skia::{Color, FillRule, LineCap, Paint, PathBuilder, Pixmap, Stroke as SkStroke, StrokeDash, Transform};

fn paint(c: Rgba) -> Paint<'static> {
    let mut p = Paint::default();
    p.set_color_rgba8(c.0, c.1, c.2, c.3);
    p.anti_alias = true;
    p
}

fn sk_stroke(s: &Stroke) -> SkStroke {
    let mut st = SkStroke {
        width: s.width,
        ..SkStroke::default()
    };
    if let Some([on, off]) = s.dash.pattern(s.width) {
        st.dash = StrokeDash::new(vec![on, off], 0.0);
    }
    if s.dash == Dash::Dotted {
        st.line_cap = LineCap::Round;
    }
    st
}

fn poly_path(points: &[Pt], closed: bool) -> Option<tiny_skia::Path> {
    let mut pb = PathBuilder::new();
    let (first, rest) = points.split_first()?;
    pb.move_to(first.x, first.y);
    for p in rest {
        pb.line_to(p.x, p.y);
    }
    if closed {
        pb.close();
    }
    pb.finish()
}

fn stroke_path(pm: &mut Pixmap, path: &tiny_skia::Path, s: &Stroke) {
    pm.stroke_path(path, &paint(s.color), &sk_stroke(s), Transform::identity(), None);
}

fn fill_path(pm: &mut Pixmap, path: &tiny_skia::Path, c: Rgba) {
    pm.fill_path(path, &paint(c), FillRule::Winding, Transform::identity(), None);
}

/// Draws the list onto a new pixmap of its size.
pub fn render(list: &DisplayList) -> Pixmap {
    let mut pm = Pixmap::new(list.width.max(1), list.height.max(1)).expect("size is checked by the caller");
    let bg = list.background;
    pm.fill(Color::from_rgba8(bg.0, bg.1, bg.2, bg.3));
    for it in &list.items {
        draw_item(&mut pm, it, list.heavy);
    }
    pm
}

fn draw_item(pm: &mut Pixmap, it: &Item, heavy: bool) {
    match it {
        Item::Line { a, b, stroke } => {
            if let Some(p) = poly_path(&[*a, *b], false) {
                stroke_path(pm, &p, stroke);
            }
        }
        Item::Polyline { points, closed, stroke } => {
            if let Some(p) = poly_path(points, *closed) {
                stroke_path(pm, &p, stroke);
            }
        }
        Item::Polygon { points, fill, stroke } => {
            if let Some(p) = poly_path(points, true) {
                fill_path(pm, &p, *fill);
                if let Some(s) = stroke {
                    stroke_path(pm, &p, s);
                }
            }
        }
        Item::Rect { rect, fill, stroke } => {
            let pts = [
                rect.min,
                Pt::new(rect.max.x, rect.min.y),
                rect.max,
                Pt::new(rect.min.x, rect.max.y),
            ];
            if let Some(p) = poly_path(&pts, true) {
                if let Some(f) = fill {
                    fill_path(pm, &p, *f);
                }
                if let Some(s) = stroke {
                    stroke_path(pm, &p, s);
                }
            }
        }
        Item::Circle {
            center,
            radius,
            fill,
            stroke,
        } => {
            if let Some(p) = PathBuilder::from_circle(center.x, center.y, radius.max(0.1)) {
                if let Some(f) = fill {
                    fill_path(pm, &p, *f);
                }
                if let Some(s) = stroke {
                    stroke_path(pm, &p, s);
                }
            }
        }
        Item::Arrow { a, b, stroke, head } => {
            let (tip, left, right, base) = arrow_head(*a, *b, *head);
            if let Some(p) = poly_path(&[*a, base], false) {
                stroke_path(pm, &p, stroke);
            }
            if let Some(p) = poly_path(&[tip, left, right], true) {
                fill_path(pm, &p, stroke.color);
            }
        }
        Item::Text(t) => draw_text(pm, t, heavy),
    }
}

/// The tip, the two back corners and the middle of the base of an arrow head.
pub fn arrow_head(a: Pt, b: Pt, head: f32) -> (Pt, Pt, Pt, Pt) {
    let d = (b - a).normalize_or_zero();
    let n = Pt::new(-d.y, d.x);
    let len = head.min(a.distance(b));
    let base = b - d * len;
    (b, base + n * len * 0.45, base - n * len * 0.45, base + d * 0.5)
}

fn draw_text(pm: &mut Pixmap, t: &super::display::Text, heavy: bool) {
    let (w, h) = (pm.width() as i32, pm.height() as i32);
    let data = pm.data_mut();
    let c = t.color;
    let alpha = c.3 as f32 / 255.0;
    text::rasterize(t, heavy, |x, y, cov| {
        if x < 0 || y < 0 || x >= w || y >= h {
            return;
        }
        let a = (cov.clamp(0.0, 1.0) * alpha * 255.0).round() as u32;
        if a == 0 {
            return;
        }
        let i = 4 * (y as usize * w as usize + x as usize);
        let px = &mut data[i..i + 4];
        // Premultiplied source-over, in integers so that it is exact.
        let inv = 255 - a;
        px[0] = ((c.0 as u32 * a + px[0] as u32 * inv + 127) / 255) as u8;
        px[1] = ((c.1 as u32 * a + px[1] as u32 * inv + 127) / 255) as u8;
        px[2] = ((c.2 as u32 * a + px[2] as u32 * inv + 127) / 255) as u8;
        px[3] = ((255 * a + px[3] as u32 * inv + 127) / 255) as u8;
    });
}

/// Encodes an opaque pixmap as an 8-bit RGB PNG. The fast deflate setting is
/// near the encoder's own limit in speed and keeps these flat-coloured
/// frames small.
pub fn encode_png(pm: &Pixmap) -> Vec<u8> {
    encode_png_with(pm, png::Compression::Fast)
}

/// As [`encode_png`], with another deflate setting (`High` for files kept in
/// the repository).
pub fn encode_png_with(pm: &Pixmap, compression: png::Compression) -> Vec<u8> {
    let mut rgb = Vec::with_capacity((pm.width() * pm.height() * 3) as usize);
    for px in pm.data().chunks_exact(4) {
        rgb.extend_from_slice(&px[..3]);
    }
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, pm.width(), pm.height());
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        enc.set_compression(compression);
        let mut w = enc.write_header().expect("writing to a Vec cannot fail");
        w.write_image_data(&rgb).expect("the data matches the header");
    }
    out
}

/// Decodes a PNG into its size and RGB bytes (for tests and diffs).
pub fn decode_png(bytes: &[u8]) -> Option<(u32, u32, Vec<u8>)> {
    let dec = png::Decoder::new(std::io::Cursor::new(bytes));
    let mut r = dec.read_info().ok()?;
    let mut buf = vec![0; r.output_buffer_size()?];
    let info = r.next_frame(&mut buf).ok()?;
    buf.truncate(info.buffer_size());
    let rgb = match info.color_type {
        png::ColorType::Rgb => buf,
        png::ColorType::Rgba => buf.chunks_exact(4).flat_map(|p| [p[0], p[1], p[2]]).collect(),
        _ => return None,
    };
    Some((info.width, info.height, rgb))
}
