//! Rational patches: tensor-product ([`TensorPatch`], thesis (1.32)) and triangular ([`TrianglePatch`], (1.37)),
//! their partial derivatives, the local differential geometry both share ([`SurfaceGeometry`]) and grids
//! of tensor-product patches with a G1 report ([`PatchGrid`]).

mod grid;
mod local;
mod quotient;
mod tensor;
mod triangle;

pub use grid::{shared_sides, BoundaryReport, PatchGrid};
pub use local::SurfaceGeometry;
pub use quotient::{rational_partials, rational_partials_to, Partials};
pub use tensor::{StandardForm, TensorPatch};
pub use triangle::{corner_terms, tri_index, TrianglePatch, DIR_U, DIR_V};
