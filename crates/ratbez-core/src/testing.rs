//! Test support shared by every crate of the workspace: [`assert_near!`](crate::assert_near) over
//! numbers, vectors and slices of them, with one message format.

use glam::DVec3;

/// How far apart two values are: |a − b| for numbers, the distance for points, the largest entry's for
/// slices (∞ when their lengths differ).
pub trait Near {
    /// The distance to `other`.
    fn distance_to(&self, other: &Self) -> f64;
}

impl Near for f64 {
    fn distance_to(&self, other: &Self) -> f64 {
        (self - other).abs()
    }
}

impl Near for DVec3 {
    fn distance_to(&self, other: &Self) -> f64 {
        self.distance(*other)
    }
}

impl<T: Near> Near for [T] {
    fn distance_to(&self, other: &Self) -> f64 {
        if self.len() != other.len() {
            return f64::INFINITY;
        }
        self.iter().zip(other).map(|(a, b)| a.distance_to(b)).fold(0.0, f64::max)
    }
}

impl<T: Near + ?Sized> Near for &T {
    fn distance_to(&self, other: &Self) -> f64 {
        (**self).distance_to(*other)
    }
}

impl<T: Near> Near for Vec<T> {
    fn distance_to(&self, other: &Self) -> f64 {
        self.as_slice().distance_to(other.as_slice())
    }
}

impl<T: Near, const N: usize> Near for [T; N] {
    fn distance_to(&self, other: &Self) -> f64 {
        self.as_slice().distance_to(other.as_slice())
    }
}

/// `assert_near!(a, b, tol)`: the values are within `tol` of each other ([`testing::Near`](crate::testing::Near):
/// absolute difference, distance, largest entry's); a NaN is never near anything. An optional message
/// follows as in `assert!`.
///
/// ```
/// use ratbez_core::{assert_near, DVec3};
/// assert_near!(0.1 + 0.2, 0.3, 1e-15);
/// assert_near!(DVec3::X, DVec3::new(1.0, 1e-13, 0.0), 1e-12, "at t = {}", 0.5);
/// assert_near!(vec![1.0, 2.0], vec![1.0, 2.0 + 1e-14], 1e-13);
/// ```
#[macro_export]
macro_rules! assert_near {
    ($a:expr, $b:expr, $tol:expr $(,)?) => {
        $crate::assert_near!($a, $b, $tol, "")
    };
    ($a:expr, $b:expr, $tol:expr, $($msg:tt)+) => {{
        let (a, b, tol) = (&$a, &$b, $tol);
        let d = $crate::testing::Near::distance_to(a, b);
        if !(d <= tol) {
            panic!(
                "assert_near!({}, {}) failed: {:?} and {:?} are {:e} apart (tolerance {:e}) {}",
                stringify!($a),
                stringify!($b),
                a,
                b,
                d,
                tol,
                format!($($msg)+)
            );
        }
    }};
}

/// xorshift64*: a small deterministic generator for tests (no dependency, the same numbers everywhere).
pub struct Rng(u64);

impl Rng {
    /// A generator from `seed`.
    pub fn new(seed: u64) -> Self {
        Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }
    /// Uniform in [0, 1).
    pub fn next_f64(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next_f64()
    }
    /// A point of the cube [−2, 2)³.
    pub fn point(&mut self) -> DVec3 {
        DVec3::new(self.range(-2.0, 2.0), self.range(-2.0, 2.0), self.range(-2.0, 2.0))
    }
    /// A random segment of degree n with weights in [0.3, 3] on a random interval.
    pub fn segment(&mut self, n: usize) -> crate::curve::RationalBezier {
        let pts = (0..=n).map(|_| self.point()).collect();
        let w = (0..=n).map(|_| self.range(0.3, 3.0)).collect();
        let u0 = self.range(-1.0, 1.0);
        let u1 = u0 + self.range(0.5, 2.0);
        crate::curve::RationalBezier::with_interval(pts, w, [u0, u1])
            .expect("random points and positive weights make a segment")
    }
}
