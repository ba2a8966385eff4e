//! SVG: paths and basic shapes read exactly; curves written as paths (exact where SVG can hold them).

pub mod path;
mod read;
mod write;

pub use read::{parse_transform, read_svg};
pub use write::{arc_command, cubics, write_svg, DEFAULT_RELATIVE_TOLERANCE};
