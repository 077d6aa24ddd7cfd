//! A deck as one vector PDF, a page per slide, for presenting (Beamer and
//! PowerPoint import it page by page).

use super::deck::Deck;
use super::{ExportError, Job};
use crate::render::pdf::Pdf;
use crate::render::Style;

pub fn write(deck: &Deck, job: &Job, style: &Style, tick: &dyn Fn()) -> Result<Vec<u8>, ExportError> {
    let mut pdf = Pdf::new(&deck.title());
    deck.each(
        style,
        job.workers(),
        |_| (),
        |d, ()| {
            pdf.list_page(&d.list);
            tick();
            Ok(())
        },
    )?;
    pdf.finish().map_err(ExportError)
}
