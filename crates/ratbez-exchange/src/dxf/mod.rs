//! DXF: SPLINE read and written, lines, arcs, circles, ellipses and polylines with bulges read.

mod read;
mod write;

pub use read::{ocs, read_dxf};
pub use write::{layer_name, write_dxf};
