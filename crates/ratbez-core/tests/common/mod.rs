//! Shared helpers of the core tests: a small deterministic generator of random curves ([`Rng`]), proptest
//! strategies over random positive weights ([`strategies`]), and the laws every curve-like type obeys
//! ([`laws`]).
#![allow(dead_code)]

pub mod laws;
pub mod strategies;

#[allow(unused_imports)]
pub use ratbez_core::testing::Rng;
