//! Derivatives of the Bernstein basis at one parameter, the fixed coefficients of the criteria (shared with
//! the geometry crate, where the derivation is written down).

pub use ratbez_core::bernstein::basis_derivatives;
