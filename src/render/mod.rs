//! Pictures of steps. A structure's step becomes a [`DisplayList`] of plain
//! shapes and text ([`Frames`] draws any frame of a lesson); backends turn
//! the list into pixels ([`skia`]), vector files ([`svg`]) or, in the app,
//! egui shapes. None of the backends knows anything about trees.
//!
//! Each structure's frames live in its own folder (`bsp/`, `aabb/`,
//! `quadtree/`, `grid/`): its replay facts, drawers, captions, pseudo-code
//! and legend, behind the [`source::Drawn`] trait.

mod aabb;
mod bsp;
pub mod canvas;
pub mod display;
#[cfg(feature = "app")]
pub mod egui;
pub mod frame;
mod grid;
pub mod hall;
pub mod layout;
pub mod legend;
#[cfg(feature = "pdf")]
pub mod pdf;
pub mod preset;
mod quadtree;
pub mod skia;
pub mod source;
pub mod svg;
pub mod text;
pub mod theme;
pub mod title;
pub mod tree;

pub use bsp::{strip_angles, strip_columns, strip_owners, Strip, StripColumns};
pub use display::DisplayList;
pub use frame::{Frames, Split, Style};
pub use preset::{Panel, Panels, Preset};
pub use source::{FrameSource, Phase};
pub use theme::{Theme, ThemeName};
