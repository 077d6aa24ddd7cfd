//! Pictures of steps. A structure's step becomes a [`DisplayList`] of plain
//! shapes and text ([`frame::Frames`] draws any frame of a lesson); backends
//! turn the list into pixels ([`skia`]), vector files ([`svg`]) or, in the
//! app, egui shapes. None of the backends knows anything about trees.

mod aabb;
mod bsp;
pub mod canvas;
pub mod display;
pub mod egui;
pub mod frame;
mod grid;
pub mod layout;
mod quadtree;
pub mod skia;
pub mod svg;
pub mod text;
pub mod theme;
pub mod tree;

pub use bsp::{strip_angles, strip_columns, strip_owners, StripColumns};
pub use display::DisplayList;
pub use frame::{Frames, Phase, Split, Style};
pub use theme::{Theme, ThemeName};
