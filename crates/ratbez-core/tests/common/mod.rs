//! Shared helpers of the core tests: a small deterministic generator of random curves ([`Rng`]), proptest
//! strategies over random positive weights ([`strategies`]), and the laws every curve-like type obeys
//! ([`laws`]).
#![allow(dead_code)]

pub mod laws;
pub mod strategies;

use ratbez_core::curve::RationalBezier;
use ratbez_core::DVec3;

/// xorshift64*: deterministic, no dependency.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }
    pub fn next_f64(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next_f64()
    }
    pub fn point(&mut self) -> DVec3 {
        DVec3::new(self.range(-2.0, 2.0), self.range(-2.0, 2.0), self.range(-2.0, 2.0))
    }
    /// A random segment of degree n with weights in [0.3, 3] on a random interval.
    pub fn segment(&mut self, n: usize) -> RationalBezier {
        let pts = (0..=n).map(|_| self.point()).collect();
        let w = (0..=n).map(|_| self.range(0.3, 3.0)).collect();
        let u0 = self.range(-1.0, 1.0);
        let u1 = u0 + self.range(0.5, 2.0);
        RationalBezier::with_interval(pts, w, [u0, u1]).unwrap()
    }
}
