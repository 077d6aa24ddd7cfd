//! A deck as a PowerPoint file (Office Open XML, `.pptx`): a slide per
//! frame, the same slides as the PDF of the same export. Each slide is the
//! frame as a picture, with its caption taken out of the picture and laid
//! over the same box as slide text, at the same size and in the same place,
//! so that a lecturer can edit or translate it. The lecturer's note goes in
//! the slide's notes pane, with the whole caption where the slide shows a
//! short form of it; it is on the slide itself only with `--notes slide`.
//!
//! Written by hand over [`super::zip`]: the PPTX crates stamp the clock
//! into the file (the package's dates, or every ZIP entry's), and a deck
//! must come out the same, byte for byte, from the same lesson.

use super::deck::{Deck, Drawn, Slide};
use super::zip::{self, Method};
use super::{ExportError, Job, MARK};
use crate::render::display::{DisplayList, Item, Rect, Rgba};
use crate::render::{skia, svg, Style};
use std::fmt::Write;

/// The parts of a slide: a picture and the text laid over it.
struct Prepared {
    png: Vec<u8>,
    texts: Vec<TextBox>,
}

/// Lines of one size and colour, laid out top down from `rect`'s corner.
struct TextBox {
    rect: Rect,
    size: f32,
    line_height: f32,
    color: Rgba,
    lines: Vec<String>,
}

impl TextBox {
    /// The lines as one paragraph, as they would be typed.
    fn words(&self) -> String {
        self.lines.join(" ")
    }
}

/// The most slides a deck holds: each takes up to five ZIP entries (the
/// slide, its picture, its notes and two relationship parts).
pub const MAX_SLIDES: usize = (zip::MAX_ENTRIES - 20) / 5;

/// The caption's text lines taken out of `list`, in order, in boxes of one
/// size and colour each (the caption; the note, where it is shown).
fn take_caption(list: &mut DisplayList) -> Vec<TextBox> {
    let Some(panel) = list.caption_panel else {
        return Vec::new();
    };
    let mut boxes: Vec<TextBox> = Vec::new();
    list.items.retain(|it| {
        let Item::Text(t) = it else { return true };
        if !panel.contains(t.pos) {
            return true;
        }
        let lh = crate::render::text::line_height(t.font, t.size);
        match boxes.last_mut() {
            Some(b) if b.size == t.size && b.color == t.color => b.lines.push(t.text.clone()),
            _ => boxes.push(TextBox {
                rect: Rect::from_min_max(t.pos, panel.inset(2.0).max),
                size: t.size,
                line_height: lh,
                color: t.color,
                lines: vec![t.text.clone()],
            }),
        }
        false
    });
    // Top down, as they are read (a screen caption draws its note first,
    // along the bottom).
    boxes.sort_by(|a, b| a.rect.min.y.total_cmp(&b.rect.min.y));
    let tops: Vec<f32> = boxes
        .iter()
        .skip(1)
        .map(|b| b.rect.min.y)
        .chain([panel.max.y])
        .collect();
    for (b, next) in boxes.iter_mut().zip(tops) {
        let bottom = b.rect.min.y + b.line_height * (b.lines.len() as f32 + 0.5);
        b.rect.max.y = bottom.min(next);
    }
    boxes
}

fn prepare(d: &Drawn) -> Prepared {
    let mut list = d.list.clone();
    let texts = take_caption(&mut list);
    Prepared {
        png: skia::encode_png_with(&skia::render(&list), png::Compression::Balanced),
        texts,
    }
}

/// Pixels to EMU (914,400 to the inch): 96 pixels to the inch, as Office
/// takes a picture's pixels, within the slide sizes PowerPoint allows
/// (1 to 56 inches a side).
#[derive(Clone, Copy)]
struct Emu(f64);

impl Emu {
    fn for_size(w: u32, h: u32) -> Emu {
        let (lo, hi) = (914_400.0, 51_206_400.0);
        let (big, small) = (w.max(h).max(1) as f64, w.min(h).max(1) as f64);
        Emu(9525f64.min(hi / big).max(lo / small))
    }
    fn of(self, px: f32) -> i64 {
        (px as f64 * self.0).round() as i64
    }
    /// A text size in hundredths of a point (12,700 EMU to the point).
    fn points(self, px: f32) -> i64 {
        (px as f64 * self.0 / 127.0).round() as i64
    }
}

fn hex(c: Rgba) -> String {
    c.hex()[1..].to_ascii_uppercase()
}

const NS: &str = r#"xmlns:a="http://schemas.openxmlformats.org/drawingml/2006/main" xmlns:r="http://schemas.openxmlformats.org/officeDocument/2006/relationships" xmlns:p="http://schemas.openxmlformats.org/presentationml/2006/main""#;
const XML: &str = "<?xml version=\"1.0\" encoding=\"UTF-8\" standalone=\"yes\"?>\n";
const REL: &str = "http://schemas.openxmlformats.org/officeDocument/2006/relationships";
const TREE: &str = r#"<p:nvGrpSpPr><p:cNvPr id="1" name=""/><p:cNvGrpSpPr/><p:nvPr/></p:nvGrpSpPr><p:grpSpPr><a:xfrm><a:off x="0" y="0"/><a:ext cx="0" cy="0"/><a:chOff x="0" y="0"/><a:chExt cx="0" cy="0"/></a:xfrm></p:grpSpPr>"#;

/// A relationships part: (id, type, target).
fn rels(items: &[(String, &str, String)]) -> String {
    let mut o = format!("{XML}<Relationships xmlns=\"http://schemas.openxmlformats.org/package/2006/relationships\">");
    for (id, kind, target) in items {
        let kind = if kind.starts_with("http") {
            kind.to_string()
        } else {
            format!("{REL}/{kind}")
        };
        let _ = write!(o, r#"<Relationship Id="{id}" Type="{kind}" Target="{target}"/>"#);
    }
    o + "</Relationships>"
}

/// What the slide says for a screen reader and a search: the lesson, the
/// frame, the full caption.
fn alt_text(deck: &Deck, d: &Drawn) -> String {
    match d.slide {
        Slide::Frame { part, frame } => {
            let p = &deck.parts[part];
            format!("{}, frame {}: {}", p.lesson.title, frame + 1, d.caption)
        }
        _ => d.caption.clone(),
    }
}

fn picture_xml(e: Emu, list: &DisplayList, alt: &str) -> String {
    format!(
        r#"<p:pic><p:nvPicPr><p:cNvPr id="2" name="Frame" descr="{alt}"/><p:cNvPicPr><a:picLocks noChangeAspect="1"/></p:cNvPicPr><p:nvPr/></p:nvPicPr><p:blipFill><a:blip r:embed="rId2"/><a:stretch><a:fillRect/></a:stretch></p:blipFill><p:spPr><a:xfrm><a:off x="0" y="0"/><a:ext cx="{}" cy="{}"/></a:xfrm><a:prstGeom prst="rect"><a:avLst/></a:prstGeom></p:spPr></p:pic>"#,
        e.of(list.width as f32),
        e.of(list.height as f32),
        alt = svg::escape(alt)
    )
}

/// A text box set as the picture set its lines: the same corner, size,
/// colour and line spacing; PowerPoint wraps it within the caption's box.
fn text_xml(e: Emu, b: &TextBox, id: usize) -> String {
    let r = b.rect;
    format!(
        r#"<p:sp><p:nvSpPr><p:cNvPr id="{id}" name="Caption {n}"/><p:cNvSpPr txBox="1"/><p:nvPr/></p:nvSpPr><p:spPr><a:xfrm><a:off x="{x}" y="{y}"/><a:ext cx="{w}" cy="{h}"/></a:xfrm><a:prstGeom prst="rect"><a:avLst/></a:prstGeom><a:noFill/></p:spPr><p:txBody><a:bodyPr wrap="square" lIns="0" tIns="0" rIns="0" bIns="0" anchor="t"><a:normAutofit/></a:bodyPr><a:lstStyle/><a:p><a:pPr><a:lnSpc><a:spcPts val="{lh}"/></a:lnSpc></a:pPr><a:r><a:rPr lang="en-GB" sz="{sz}" dirty="0"><a:solidFill><a:srgbClr val="{color}"/></a:solidFill><a:latin typeface="Ubuntu Light" pitchFamily="34" charset="0"/></a:rPr><a:t>{text}</a:t></a:r></a:p></p:txBody></p:sp>"#,
        n = id - 2,
        x = e.of(r.min.x),
        y = e.of(r.min.y),
        w = e.of(r.width()),
        h = e.of(r.height()),
        lh = e.points(b.line_height),
        sz = e.points(b.size).clamp(100, 400_000),
        color = hex(b.color),
        text = svg::escape(&b.words()),
    )
}

fn slide_xml(e: Emu, list: &DisplayList, alt: &str, texts: &[TextBox]) -> String {
    let mut shapes = picture_xml(e, list, alt);
    for (i, b) in texts.iter().enumerate() {
        shapes.push_str(&text_xml(e, b, i + 3));
    }
    format!(
        r#"{XML}<p:sld {NS}><p:cSld><p:bg><p:bgPr><a:solidFill><a:srgbClr val="{bg}"/></a:solidFill><a:effectLst/></p:bgPr></p:bg><p:spTree>{TREE}{shapes}</p:spTree></p:cSld><p:clrMapOvr><a:masterClrMapping/></p:clrMapOvr></p:sld>"#,
        bg = hex(list.background)
    )
}

/// What the notes pane holds: the lecturer's note, and the whole caption
/// where the slide shows only its start.
fn notes_text(d: &Drawn, texts: &[TextBox]) -> Vec<String> {
    let mut out: Vec<String> = d.note.iter().cloned().collect();
    let shown = texts.first().map(TextBox::words).unwrap_or_default();
    let squeeze = |s: &str| s.split_whitespace().collect::<Vec<_>>().join(" ");
    if !texts.is_empty() && squeeze(&shown) != squeeze(&d.caption) {
        out.push(format!("Caption in full: {}", d.caption));
    }
    out
}

fn notes_xml(paragraphs: &[String]) -> String {
    let body: String = paragraphs
        .iter()
        .map(|p| {
            format!(
                r#"<a:p><a:r><a:rPr lang="en-GB" dirty="0"/><a:t>{}</a:t></a:r></a:p>"#,
                svg::escape(p)
            )
        })
        .collect();
    format!(
        r#"{XML}<p:notes {NS}><p:cSld><p:spTree>{TREE}<p:sp><p:nvSpPr><p:cNvPr id="2" name="Slide Image"/><p:cNvSpPr><a:spLocks noGrp="1" noRot="1" noChangeAspect="1"/></p:cNvSpPr><p:nvPr><p:ph type="sldImg"/></p:nvPr></p:nvSpPr><p:spPr/></p:sp><p:sp><p:nvSpPr><p:cNvPr id="3" name="Notes"/><p:cNvSpPr><a:spLocks noGrp="1"/></p:cNvSpPr><p:nvPr><p:ph type="body" idx="1"/></p:nvPr></p:nvSpPr><p:spPr/><p:txBody><a:bodyPr/><a:lstStyle/>{body}</p:txBody></p:sp></p:spTree></p:cSld><p:clrMapOvr><a:masterClrMapping/></p:clrMapOvr></p:notes>"#
    )
}

/// The parts every deck has, whatever its slides: the master, its one
/// blank layout, the notes master and their themes.
fn fixed_parts(z: &mut zip::Writer, (w, h): (u32, u32), style: &Style) -> Result<(), String> {
    let clr_map = r#"<p:clrMap bg1="lt1" tx1="dk1" bg2="lt2" tx2="dk2" accent1="accent1" accent2="accent2" accent3="accent3" accent4="accent4" accent5="accent5" accent6="accent6" hlink="hlink" folHlink="folHlink"/>"#;
    let master = format!(
        r#"{XML}<p:sldMaster {NS}><p:cSld><p:bg><p:bgRef idx="1001"><a:schemeClr val="bg1"/></p:bgRef></p:bg><p:spTree>{TREE}</p:spTree></p:cSld>{clr_map}<p:sldLayoutIdLst><p:sldLayoutId id="2147483649" r:id="rId1"/></p:sldLayoutIdLst></p:sldMaster>"#
    );
    let layout = format!(
        r#"{XML}<p:sldLayout {NS} type="blank" preserve="1"><p:cSld name="Blank"><p:spTree>{TREE}</p:spTree></p:cSld><p:clrMapOvr><a:masterClrMapping/></p:clrMapOvr></p:sldLayout>"#
    );
    // The notes page: portrait A4-ish (7.5 × 10 in), the slide's image on
    // its upper half and the notes under it.
    let (nw, nh) = (6_858_000i64, 9_144_000i64);
    let img_w = nw - 2 * 685_800;
    let img_h = (img_w as f64 * h as f64 / w.max(1) as f64).round() as i64;
    let img_h = img_h.min(nh / 2 - 685_800);
    let img_w2 = (img_h as f64 * w as f64 / h.max(1) as f64).round() as i64;
    let body_y = 685_800 + img_h + 457_200;
    let notes_master = format!(
        r#"{XML}<p:notesMaster {NS}><p:cSld><p:bg><p:bgRef idx="1001"><a:schemeClr val="bg1"/></p:bgRef></p:bg><p:spTree>{TREE}<p:sp><p:nvSpPr><p:cNvPr id="2" name="Slide Image"/><p:cNvSpPr><a:spLocks noGrp="1" noRot="1" noChangeAspect="1"/></p:cNvSpPr><p:nvPr><p:ph type="sldImg" idx="2"/></p:nvPr></p:nvSpPr><p:spPr><a:xfrm><a:off x="{ix}" y="685800"/><a:ext cx="{img_w2}" cy="{img_h}"/></a:xfrm><a:prstGeom prst="rect"><a:avLst/></a:prstGeom><a:noFill/><a:ln w="12700"><a:solidFill><a:prstClr val="black"/></a:solidFill></a:ln></p:spPr></p:sp><p:sp><p:nvSpPr><p:cNvPr id="3" name="Notes"/><p:cNvSpPr><a:spLocks noGrp="1"/></p:cNvSpPr><p:nvPr><p:ph type="body" sz="quarter" idx="3"/></p:nvPr></p:nvSpPr><p:spPr><a:xfrm><a:off x="685800" y="{body_y}"/><a:ext cx="{img_w}" cy="{body_h}"/></a:xfrm><a:prstGeom prst="rect"><a:avLst/></a:prstGeom></p:spPr><p:txBody><a:bodyPr vert="horz" lIns="91440" tIns="45720" rIns="91440" bIns="45720" rtlCol="0"/><a:lstStyle/><a:p><a:pPr lvl="0"/><a:endParaRPr lang="en-GB"/></a:p></p:txBody></p:sp></p:spTree></p:cSld>{clr_map}<p:notesStyle><a:lvl1pPr marL="0" algn="l" rtl="0"><a:defRPr sz="1400" kern="1200"><a:solidFill><a:schemeClr val="tx1"/></a:solidFill><a:latin typeface="+mn-lt"/></a:defRPr></a:lvl1pPr></p:notesStyle></p:notesMaster>"#,
        ix = (nw - img_w2) / 2,
        body_h = nh - body_y - 685_800,
    );
    let rel = |target: &str, kind: &str| rels(&[("rId1".into(), kind, target.into())]);
    z.add("ppt/slideMasters/slideMaster1.xml", master.as_bytes(), Method::Deflated)?;
    let master_rels = rels(&[
        ("rId1".into(), "slideLayout", "../slideLayouts/slideLayout1.xml".into()),
        ("rId2".into(), "theme", "../theme/theme1.xml".into()),
    ]);
    z.add(
        "ppt/slideMasters/_rels/slideMaster1.xml.rels",
        master_rels.as_bytes(),
        Method::Deflated,
    )?;
    z.add("ppt/slideLayouts/slideLayout1.xml", layout.as_bytes(), Method::Deflated)?;
    let layout_rels = rel("../slideMasters/slideMaster1.xml", "slideMaster");
    z.add(
        "ppt/slideLayouts/_rels/slideLayout1.xml.rels",
        layout_rels.as_bytes(),
        Method::Deflated,
    )?;
    z.add(
        "ppt/notesMasters/notesMaster1.xml",
        notes_master.as_bytes(),
        Method::Deflated,
    )?;
    let nm_rels = rel("../theme/theme2.xml", "theme");
    z.add(
        "ppt/notesMasters/_rels/notesMaster1.xml.rels",
        nm_rels.as_bytes(),
        Method::Deflated,
    )?;
    let th = &style.theme;
    z.add(
        "ppt/theme/theme1.xml",
        theme(th.background, th.text).as_bytes(),
        Method::Deflated,
    )?;
    let (white, black) = (Rgba::rgb(255, 255, 255), Rgba::rgb(0, 0, 0));
    z.add("ppt/theme/theme2.xml", theme(white, black).as_bytes(), Method::Deflated)?;
    Ok(())
}

/// An Office theme whose light and dark colours are the deck's.
fn theme(light: Rgba, dark: Rgba) -> String {
    let c = |name: &str, v: &str| format!(r#"<a:{name}><a:srgbClr val="{v}"/></a:{name}>"#);
    let colours: String = [
        ("dk1", hex(dark)),
        ("lt1", hex(light)),
        ("dk2", hex(dark)),
        ("lt2", hex(light)),
        ("accent1", "0072B2".into()),
        ("accent2", "E69F00".into()),
        ("accent3", "009E73".into()),
        ("accent4", "CC79A7".into()),
        ("accent5", "56B4E9".into()),
        ("accent6", "D55E00".into()),
        ("hlink", "0072B2".into()),
        ("folHlink", "CC79A7".into()),
    ]
    .iter()
    .map(|(n, v)| c(n, v))
    .collect();
    let font = |which: &str| {
        format!(r#"<a:{which}><a:latin typeface="Ubuntu Light"/><a:ea typeface=""/><a:cs typeface=""/></a:{which}>"#)
    };
    let fill = r#"<a:solidFill><a:schemeClr val="phClr"/></a:solidFill>"#;
    let line = r#"<a:ln w="12700"><a:solidFill><a:schemeClr val="phClr"/></a:solidFill></a:ln>"#;
    let effect = "<a:effectStyle><a:effectLst/></a:effectStyle>";
    format!(
        r#"{XML}<a:theme xmlns:a="http://schemas.openxmlformats.org/drawingml/2006/main" name="treestep"><a:themeElements><a:clrScheme name="treestep">{colours}</a:clrScheme><a:fontScheme name="treestep">{major}{minor}</a:fontScheme><a:fmtScheme name="treestep"><a:fillStyleLst>{fill}{fill}{fill}</a:fillStyleLst><a:lnStyleLst>{line}{line}{line}</a:lnStyleLst><a:effectStyleLst>{effect}{effect}{effect}</a:effectStyleLst><a:bgFillStyleLst>{fill}{fill}{fill}</a:bgFillStyleLst></a:fmtScheme></a:themeElements></a:theme>"#,
        major = font("majorFont"),
        minor = font("minorFont"),
    )
}

/// The package's own parts, written last since they list the slides.
fn package_parts(
    z: &mut zip::Writer,
    deck: &Deck,
    e: Emu,
    size: (u32, u32),
    n: usize,
    notes: &[usize],
) -> Result<(), String> {
    let ct = "application/vnd.openxmlformats-officedocument.presentationml";
    let mut types = format!(
        r#"{XML}<Types xmlns="http://schemas.openxmlformats.org/package/2006/content-types"><Default Extension="rels" ContentType="application/vnd.openxmlformats-package.relationships+xml"/><Default Extension="xml" ContentType="application/xml"/><Default Extension="png" ContentType="image/png"/><Override PartName="/ppt/presentation.xml" ContentType="{ct}.presentation.main+xml"/><Override PartName="/ppt/slideMasters/slideMaster1.xml" ContentType="{ct}.slideMaster+xml"/><Override PartName="/ppt/slideLayouts/slideLayout1.xml" ContentType="{ct}.slideLayout+xml"/><Override PartName="/ppt/notesMasters/notesMaster1.xml" ContentType="{ct}.notesMaster+xml"/><Override PartName="/ppt/theme/theme1.xml" ContentType="application/vnd.openxmlformats-officedocument.theme+xml"/><Override PartName="/ppt/theme/theme2.xml" ContentType="application/vnd.openxmlformats-officedocument.theme+xml"/><Override PartName="/ppt/presProps.xml" ContentType="{ct}.presProps+xml"/><Override PartName="/ppt/viewProps.xml" ContentType="{ct}.viewProps+xml"/><Override PartName="/docProps/core.xml" ContentType="application/vnd.openxmlformats-package.core-properties+xml"/><Override PartName="/docProps/app.xml" ContentType="application/vnd.openxmlformats-officedocument.extended-properties+xml"/>"#
    );
    for k in 1..=n {
        let _ = write!(
            types,
            r#"<Override PartName="/ppt/slides/slide{k}.xml" ContentType="{ct}.slide+xml"/>"#
        );
    }
    for k in notes {
        let _ = write!(
            types,
            r#"<Override PartName="/ppt/notesSlides/notesSlide{k}.xml" ContentType="{ct}.notesSlide+xml"/>"#
        );
    }
    types.push_str("</Types>");
    z.add("[Content_Types].xml", types.as_bytes(), Method::Deflated)?;
    let root = rels(&[
        ("rId1".into(), "officeDocument", "ppt/presentation.xml".into()),
        (
            "rId2".into(),
            "http://schemas.openxmlformats.org/package/2006/relationships/metadata/core-properties",
            "docProps/core.xml".into(),
        ),
        ("rId3".into(), "extended-properties", "docProps/app.xml".into()),
    ]);
    z.add("_rels/.rels", root.as_bytes(), Method::Deflated)?;
    let mut pres_rels = vec![
        (
            "rId1".to_string(),
            "slideMaster",
            "slideMasters/slideMaster1.xml".to_string(),
        ),
        ("rId2".into(), "notesMaster", "notesMasters/notesMaster1.xml".into()),
        ("rId3".into(), "theme", "theme/theme1.xml".into()),
        ("rId4".into(), "presProps", "presProps.xml".into()),
        ("rId5".into(), "viewProps", "viewProps.xml".into()),
    ];
    let mut ids = String::new();
    for k in 1..=n {
        pres_rels.push((format!("rId{}", k + 9), "slide", format!("slides/slide{k}.xml")));
        let _ = write!(ids, r#"<p:sldId id="{}" r:id="rId{}"/>"#, 255 + k, k + 9);
    }
    let pres = format!(
        r#"{XML}<p:presentation {NS} saveSubsetFonts="1"><p:sldMasterIdLst><p:sldMasterId id="2147483648" r:id="rId1"/></p:sldMasterIdLst><p:notesMasterIdLst><p:notesMasterId r:id="rId2"/></p:notesMasterIdLst><p:sldIdLst>{ids}</p:sldIdLst><p:sldSz cx="{cx}" cy="{cy}"/><p:notesSz cx="6858000" cy="9144000"/></p:presentation>"#,
        cx = e.of(size.0 as f32),
        cy = e.of(size.1 as f32),
    );
    z.add("ppt/presentation.xml", pres.as_bytes(), Method::Deflated)?;
    z.add(
        "ppt/_rels/presentation.xml.rels",
        rels(&pres_rels).as_bytes(),
        Method::Deflated,
    )?;
    let pres_props = format!("{XML}<p:presentationPr {NS}/>");
    z.add("ppt/presProps.xml", pres_props.as_bytes(), Method::Deflated)?;
    let view_props = format!("{XML}<p:viewPr {NS}/>");
    z.add("ppt/viewProps.xml", view_props.as_bytes(), Method::Deflated)?;
    let core = format!(
        r#"{XML}<cp:coreProperties xmlns:cp="http://schemas.openxmlformats.org/package/2006/metadata/core-properties" xmlns:dc="http://purl.org/dc/elements/1.1/" xmlns:dcterms="http://purl.org/dc/terms/" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"><dc:title>{}</dc:title><dc:creator>{MARK}</dc:creator></cp:coreProperties>"#,
        svg::escape(&deck.title())
    );
    z.add("docProps/core.xml", core.as_bytes(), Method::Deflated)?;
    z.add("docProps/app.xml", app_xml(n, notes.len()).as_bytes(), Method::Deflated)?;
    Ok(())
}

/// The application that wrote the file, where Office keeps it: the mark an
/// earlier export is known by.
fn app_xml(slides: usize, notes: usize) -> String {
    format!(
        r#"{XML}<Properties xmlns="http://schemas.openxmlformats.org/officeDocument/2006/extended-properties"><Application>{MARK} {}</Application><Slides>{slides}</Slides><Notes>{notes}</Notes></Properties>"#,
        env!("CARGO_PKG_VERSION")
    )
}

/// Whether `b` is, whole, a PowerPoint deck treestep wrote: a ZIP that
/// reads back entry by entry, whose `docProps/app.xml` names the mark.
pub fn is_ours(b: &[u8]) -> bool {
    if !b.starts_with(b"PK\x03\x04") {
        return false;
    }
    let Some(entries) = zip::read(b) else {
        return false;
    };
    let want = format!("<Application>{MARK} ");
    entries
        .iter()
        .any(|(name, data)| name == "docProps/app.xml" && std::str::from_utf8(data).is_ok_and(|s| s.contains(&want)))
        && entries.iter().any(|(name, _)| name == "ppt/presentation.xml")
}

pub fn write(deck: &Deck, job: &Job, style: &Style, tick: &dyn Fn()) -> Result<Vec<u8>, ExportError> {
    let slides = deck.slides().len();
    if slides > MAX_SLIDES {
        return Err(ExportError(format!(
            "{}: a PowerPoint deck holds at most {MAX_SLIDES} slides, and this one has {slides}; choose fewer with --frames, --steps or --phase",
            job.out.display()
        )));
    }
    let size = (style.width, style.height);
    let e = Emu::for_size(size.0, size.1);
    let zerr = |m: String| ExportError(format!("{}: {m}", job.out.display()));
    let mut z = zip::Writer::default();
    let mut notes = Vec::new();
    deck.each(style, job.workers(), prepare, |d: Drawn, p: Prepared| {
        let k = d.index + 1;
        let alt = alt_text(deck, &d);
        let said = notes_text(&d, &p.texts);
        let mut slide_rels = vec![
            (
                "rId1".to_string(),
                "slideLayout",
                "../slideLayouts/slideLayout1.xml".to_string(),
            ),
            ("rId2".into(), "image", format!("../media/image{k}.png")),
        ];
        if !said.is_empty() {
            slide_rels.push(("rId3".into(), "notesSlide", format!("../notesSlides/notesSlide{k}.xml")));
        }
        let add = |z: &mut zip::Writer, name: String, data: &[u8], m| z.add(&name, data, m).map_err(zerr);
        add(&mut z, format!("ppt/media/image{k}.png"), &p.png, Method::Stored)?;
        let xml = slide_xml(e, &d.list, &alt, &p.texts);
        add(
            &mut z,
            format!("ppt/slides/slide{k}.xml"),
            xml.as_bytes(),
            Method::Deflated,
        )?;
        let r = rels(&slide_rels);
        add(
            &mut z,
            format!("ppt/slides/_rels/slide{k}.xml.rels"),
            r.as_bytes(),
            Method::Deflated,
        )?;
        if !said.is_empty() {
            let xml = notes_xml(&said);
            add(
                &mut z,
                format!("ppt/notesSlides/notesSlide{k}.xml"),
                xml.as_bytes(),
                Method::Deflated,
            )?;
            let r = rels(&[
                ("rId1".into(), "notesMaster", "../notesMasters/notesMaster1.xml".into()),
                ("rId2".into(), "slide", format!("../slides/slide{k}.xml")),
            ]);
            add(
                &mut z,
                format!("ppt/notesSlides/_rels/notesSlide{k}.xml.rels"),
                r.as_bytes(),
                Method::Deflated,
            )?;
            notes.push(k);
        }
        tick();
        Ok(())
    })?;
    // The package's parts first, as Office writes them, then the slides.
    let mut head = zip::Writer::default();
    package_parts(&mut head, deck, e, size, slides, &notes).map_err(zerr)?;
    fixed_parts(&mut head, size, style).map_err(zerr)?;
    head.append(z).map_err(zerr)?;
    head.finish().map_err(zerr)
}
