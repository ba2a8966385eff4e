//! The geometry the formats hold, and its exact mapping onto ratbez's rational Bézier segments and patches.

pub mod conic;
pub mod curve;
pub mod surface;
pub mod triangle;

pub use conic::{ccw_end, conic_arc, line, Ellipse};
pub use curve::{de_boor, NurbsCurve};
pub use surface::{NurbsSurface, PatchLayout};
pub use triangle::triangle_as_tensor;
