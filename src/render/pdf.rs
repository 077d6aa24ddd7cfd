//! The PDF backend: display lists as vector pages, with krilla. Text stays
//! text in the frames' own fonts, embedded and cut down to the glyphs used,
//! each glyph placed where the PNG draws it. The document carries no date
//! and its ids are hashes of its content, so the same deck gives the same
//! bytes.

use super::display::{Dash, DisplayList, Item, Pt, Rgba, Stroke};
use super::skia::arrow_head;
use super::text::{self, Face};
use krilla::color::rgb;
use krilla::geom::{Path, PathBuilder, Point, Transform};
use krilla::metadata::Metadata;
use krilla::num::NormalizedF32;
use krilla::page::PageSettings;
use krilla::paint::{Fill, FillRule, LineCap, LineJoin, StrokeDash};
use krilla::surface::Surface;
use krilla::text::{Font, GlyphId, KrillaGlyph};
use krilla::Document;

/// Points per pixel: a 1280×720 frame is a 960×540 pt page (13.33 × 7.5
/// inches, the size of a widescreen slide), as CSS maps pixels to inches.
pub const PT_PER_PX: f32 = 0.75;

/// Written into every document this backend makes, so that a later export
/// can tell its own file from anyone else's.
pub const CREATOR: &str = "treestep export";

/// A PDF being written, page by page.
pub struct Pdf {
    doc: Document,
    fonts: [Font; 2],
    /// The pages written so far.
    pages: usize,
}

/// A bookmark of the document's outline: its words, the page it opens
/// (from 0), and the bookmarks under it.
pub struct Bookmark {
    pub text: String,
    pub page: usize,
    pub children: Vec<Bookmark>,
}

impl Bookmark {
    fn node(self) -> krilla::outline::OutlineNode {
        let to = krilla::destination::XyzDestination::new(self.page, krilla::geom::Point::from_xy(0.0, 0.0));
        let mut n = krilla::outline::OutlineNode::new(self.text, to);
        for c in self.children {
            n.push_child(c.node());
        }
        n
    }
}

/// A page label as a viewer shows it in its page box: "48" as a number,
/// anything else ("48 notes", "title") as it is.
fn page_label(label: &str) -> krilla::page::PageLabel {
    use krilla::page::{NumberingStyle, PageLabel};
    match label.parse::<u32>().ok().and_then(std::num::NonZeroU32::new) {
        Some(n) => PageLabel::new(Some(NumberingStyle::Arabic), None, Some(n)),
        None => PageLabel::new(None, Some(label.to_string()), None),
    }
}

impl Pdf {
    pub fn new(title: &str) -> Pdf {
        let mut doc = Document::new();
        doc.set_metadata(
            Metadata::new()
                .title(title.to_string())
                .creator(CREATOR.to_string())
                .producer(format!("treestep {}", env!("CARGO_PKG_VERSION"))),
        );
        let fonts = Face::ALL.map(|f| Font::new(f.data().into(), 0).expect("an embedded font parses"));
        Pdf { doc, fonts, pages: 0 }
    }

    /// A page of `w × h` points, drawn by `draw`.
    pub fn page(&mut self, w: f32, h: f32, draw: impl FnOnce(&mut Painter)) {
        self.page_labelled(w, h, None, draw);
    }

    /// As [`Pdf::page`], with the label a viewer shows for it ("48"); returns
    /// its index, from 0.
    pub fn page_labelled(&mut self, w: f32, h: f32, label: Option<&str>, draw: impl FnOnce(&mut Painter)) -> usize {
        let mut settings = PageSettings::from_wh(w.max(1.0), h.max(1.0)).expect("a positive page size");
        if let Some(l) = label {
            settings = settings.with_page_label(page_label(l));
        }
        let mut page = self.doc.start_page_with(settings);
        let mut surface = page.surface();
        draw(&mut Painter {
            s: &mut surface,
            fonts: &self.fonts,
        });
        surface.finish();
        page.finish();
        self.pages += 1;
        self.pages - 1
    }

    /// The document's outline: a bookmark per lesson, and under each its
    /// phases.
    pub fn outline(&mut self, marks: Vec<Bookmark>) {
        let mut o = krilla::outline::Outline::new();
        for m in marks {
            o.push_child(m.node());
        }
        self.doc.set_outline(o);
    }

    /// A page the size of `list` (in pixels, at [`PT_PER_PX`]) showing it.
    pub fn list_page(&mut self, list: &DisplayList) {
        self.list_page_labelled(list, None);
    }

    /// As [`Pdf::list_page`], labelled; returns the page's index, from 0.
    pub fn list_page_labelled(&mut self, list: &DisplayList, label: Option<&str>) -> usize {
        let (w, h) = (list.width as f32 * PT_PER_PX, list.height as f32 * PT_PER_PX);
        self.page_labelled(w, h, label, |p| p.list(list, PT_PER_PX, Pt::ZERO))
    }

    pub fn finish(self) -> Result<Vec<u8>, String> {
        self.doc
            .finish()
            .map_err(|e| format!("the PDF could not be written: {e:?}"))
    }
}

/// Draws display lists onto one page.
pub struct Painter<'a, 'b> {
    s: &'a mut Surface<'b>,
    fonts: &'a [Font; 2],
}

fn color(c: Rgba) -> (rgb::Color, NormalizedF32) {
    (
        rgb::Color::new(c.0, c.1, c.2),
        NormalizedF32::new(c.3 as f32 / 255.0).unwrap_or(NormalizedF32::ONE),
    )
}

fn fill(c: Rgba) -> Fill {
    let (paint, opacity) = color(c);
    Fill {
        paint: paint.into(),
        opacity,
        rule: FillRule::NonZero,
    }
}

/// The stroke tiny-skia draws: butt caps (round when dotted), miter joins
/// with a limit of 4.
fn stroke(s: &Stroke) -> krilla::paint::Stroke {
    let (paint, opacity) = color(s.color);
    krilla::paint::Stroke {
        paint: paint.into(),
        width: s.width,
        miter_limit: 4.0,
        line_cap: if s.dash == Dash::Dotted {
            LineCap::Round
        } else {
            LineCap::Butt
        },
        line_join: LineJoin::Miter,
        opacity,
        dash: s.dash.pattern(s.width).map(|[on, off]| StrokeDash {
            array: vec![on, off],
            offset: 0.0,
        }),
    }
}

fn poly(points: &[Pt], closed: bool) -> Option<Path> {
    let (first, rest) = points.split_first()?;
    let mut pb = PathBuilder::new();
    pb.move_to(first.x, first.y);
    for p in rest {
        pb.line_to(p.x, p.y);
    }
    if closed {
        pb.close();
    }
    pb.finish()
}

fn circle(c: Pt, r: f32) -> Option<Path> {
    // Four cubic quarters, each within 0.03% of the circle.
    const K: f32 = 0.552_284_8;
    let k = K * r;
    let mut pb = PathBuilder::new();
    pb.move_to(c.x + r, c.y);
    pb.cubic_to(c.x + r, c.y + k, c.x + k, c.y + r, c.x, c.y + r);
    pb.cubic_to(c.x - k, c.y + r, c.x - r, c.y + k, c.x - r, c.y);
    pb.cubic_to(c.x - r, c.y - k, c.x - k, c.y - r, c.x, c.y - r);
    pb.cubic_to(c.x + k, c.y - r, c.x + r, c.y - k, c.x + r, c.y);
    pb.close();
    pb.finish()
}

impl Painter<'_, '_> {
    fn shape(&mut self, path: Option<Path>, f: Option<Rgba>, s: Option<&Stroke>) {
        let Some(path) = path else { return };
        if let Some(f) = f {
            self.s.set_fill(Some(fill(f)));
            self.s.set_stroke(None);
            self.s.draw_path(&path);
        }
        if let Some(s) = s {
            self.s.set_fill(None);
            self.s.set_stroke(Some(stroke(s)));
            self.s.draw_path(&path);
        }
    }

    /// Fills a rectangle given in points.
    pub fn rect(&mut self, x: f32, y: f32, w: f32, h: f32, c: Rgba) {
        self.shape(
            poly(
                &[
                    Pt::new(x, y),
                    Pt::new(x + w, y),
                    Pt::new(x + w, y + h),
                    Pt::new(x, y + h),
                ],
                true,
            ),
            Some(c),
            None,
        );
    }

    /// Draws `list` with its pixels scaled by `scale` into points, its top
    /// left corner at `at` (in points), clipped to its own bounds.
    pub fn list(&mut self, list: &DisplayList, scale: f32, at: Pt) {
        self.s
            .push_transform(&Transform::from_row(scale, 0.0, 0.0, scale, at.x, at.y));
        let (w, h) = (list.width as f32, list.height as f32);
        let corners = [Pt::ZERO, Pt::new(w, 0.0), Pt::new(w, h), Pt::new(0.0, h)];
        let clipped = match poly(&corners, true) {
            Some(b) => {
                self.s.push_clip_path(&b, &FillRule::NonZero);
                true
            }
            None => false,
        };
        self.shape(poly(&corners, true), Some(list.background), None);
        for it in &list.items {
            self.item(it, list.heavy);
        }
        if clipped {
            self.s.pop();
        }
        self.s.pop();
    }

    fn item(&mut self, it: &Item, heavy: bool) {
        match it {
            Item::Line { a, b, stroke } => self.shape(poly(&[*a, *b], false), None, Some(stroke)),
            Item::Polyline { points, closed, stroke } => self.shape(poly(points, *closed), None, Some(stroke)),
            Item::Polygon { points, fill, stroke } => self.shape(poly(points, true), Some(*fill), stroke.as_ref()),
            Item::Rect { rect, fill, stroke } => {
                let pts = [
                    rect.min,
                    Pt::new(rect.max.x, rect.min.y),
                    rect.max,
                    Pt::new(rect.min.x, rect.max.y),
                ];
                self.shape(poly(&pts, true), *fill, stroke.as_ref())
            }
            Item::Circle {
                center,
                radius,
                fill,
                stroke,
            } => self.shape(circle(*center, radius.max(0.1)), *fill, stroke.as_ref()),
            Item::Arrow { a, b, stroke, head } => {
                let (tip, l, r, base) = arrow_head(*a, *b, *head);
                self.shape(poly(&[*a, base], false), None, Some(stroke));
                self.shape(poly(&[tip, l, r], true), Some(stroke.color), None);
            }
            Item::Text(t) => self.text(t, heavy),
        }
    }

    /// A text item as runs of glyphs, one per face, at the PNG's places.
    /// A heavy text, which the PNG widens to the right by its smear, is
    /// drawn again at steps of at most a pixel up to the smear, covering
    /// the same ink; readers take such overprinted copies as one text, as
    /// they do any "fake bold".
    pub fn text(&mut self, t: &super::display::Text, heavy: bool) {
        let run = text::run(t);
        if run.glyphs.is_empty() || t.size <= 0.0 {
            return;
        }
        self.s.set_fill(Some(fill(t.color)));
        self.s.set_stroke(None);
        let smear = text::smear(t, heavy);
        let copies = smear.ceil() as usize;
        let gs = &run.glyphs;
        let mut i = 0;
        while i < gs.len() {
            let face = gs[i].face;
            let mut j = i;
            while j < gs.len() && gs[j].face == face {
                j += 1;
            }
            let glyphs: Vec<KrillaGlyph> = (i..j)
                .map(|k| {
                    let next = gs.get(k + 1).map_or(run.end, |g| g.x);
                    KrillaGlyph::new(
                        GlyphId::new(gs[k].id as u32),
                        (next - gs[k].x) / t.size,
                        0.0,
                        0.0,
                        0.0,
                        gs[k].range.clone(),
                        None,
                    )
                })
                .collect();
            let font = self.fonts[face as usize].clone();
            for c in 0..=copies {
                let dx = if copies == 0 {
                    0.0
                } else {
                    smear * c as f32 / copies as f32
                };
                self.s.draw_glyphs(
                    Point::from_xy(gs[i].x + dx, run.baseline),
                    &glyphs,
                    font.clone(),
                    &t.text,
                    t.size,
                    false,
                );
            }
            i = j;
        }
    }
}
