//! Partial derivatives of a rational surface from those of its homogeneous form.
//!
//! With P = (p, w) and X = p/w, Leibniz in two variables gives p^(a,b) = Σ_{k≤a, l≤b} C(a,k) C(b,l)
//! w^(k,l) X^(a−k, b−l), hence (the two-variable form of the thesis' (3.2), used in (5.7))
//!
//!   X^(a,b) = ( p^(a,b) − Σ_{(k,l) ≠ (0,0)} C(a,k) C(b,l) w^(k,l) X^(a−k, b−l) ) / w,
//!
//! evaluated in order of increasing a + b.

use glam::{DVec3, DVec4};

/// C(a, k) for a ≤ 3.
const BIN: [[f64; 4]; 4] = [[1.0, 0.0, 0.0, 0.0], [1.0, 1.0, 0.0, 0.0], [1.0, 2.0, 1.0, 0.0], [1.0, 3.0, 3.0, 1.0]];

/// X^(a,b) = ∂^(a+b) X / ∂u^a ∂v^b for a + b ≤ 3; `d[a][b]` (entries with a + b > 3 are zero).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Partials {
    /// `d[a][b]` = X^(a,b).
    pub d: [[DVec3; 4]; 4],
}

impl Partials {
    /// X.
    pub fn point(&self) -> DVec3 {
        self.d[0][0]
    }
    /// Xu.
    pub fn du(&self) -> DVec3 {
        self.d[1][0]
    }
    /// Xv.
    pub fn dv(&self) -> DVec3 {
        self.d[0][1]
    }
    /// Xuu.
    pub fn duu(&self) -> DVec3 {
        self.d[2][0]
    }
    /// Xuv.
    pub fn duv(&self) -> DVec3 {
        self.d[1][1]
    }
    /// Xvv.
    pub fn dvv(&self) -> DVec3 {
        self.d[0][2]
    }
}

/// The rational partials from the homogeneous ones `h[a][b]` (a + b ≤ 3).
pub fn rational_partials(h: &[[DVec4; 4]; 4]) -> Partials {
    rational_partials_to(h, 3)
}

/// [`rational_partials`] up to total order `order` (≤ 3); the entries above it are zero.
pub fn rational_partials_to(h: &[[DVec4; 4]; 4], order: usize) -> Partials {
    if order == 2 {
        return rational_partials_2(h);
    }
    let w = h[0][0].w;
    let mut d = [[DVec3::ZERO; 4]; 4];
    for total in 0..=order.min(3) {
        for a in 0..=total {
            let b = total - a;
            let mut acc = h[a][b].truncate();
            for k in 0..=a {
                for l in 0..=b {
                    if k == 0 && l == 0 {
                        continue;
                    }
                    acc -= BIN[a][k] * BIN[b][l] * h[k][l].w * d[a - k][b - l];
                }
            }
            d[a][b] = acc / w;
        }
    }
    Partials { d }
}

/// [`rational_partials_to`] for order 2 written out (the same operations in the same order: the corners
/// of the twist and plate criteria and the 3-D view's normals call it in their inner loops).
fn rational_partials_2(h: &[[DVec4; 4]; 4]) -> Partials {
    let w = h[0][0].w;
    let (wu, wv) = (h[1][0].w, h[0][1].w);
    let x = h[0][0].truncate() / w;
    let xu = (h[1][0].truncate() - wu * x) / w;
    let xv = (h[0][1].truncate() - wv * x) / w;
    let xuu = (h[2][0].truncate() - 2.0 * wu * xu - h[2][0].w * x) / w;
    let xuv = (h[1][1].truncate() - wv * xu - wu * xv - h[1][1].w * x) / w;
    let xvv = (h[0][2].truncate() - 2.0 * wv * xv - h[0][2].w * x) / w;
    let z = DVec3::ZERO;
    Partials { d: [[x, xv, xvv, z], [xu, xuv, z, z], [xuu, z, z, z], [z; 4]] }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The written-out order 2 is the recurrence's first six partials, bit for bit.
    #[test]
    fn order_two_is_the_recurrence() {
        let mut s = 0.37f64;
        let mut next = || {
            s = (s * 7.13 + 0.29).fract();
            s - 0.5
        };
        for _ in 0..50 {
            let mut h = [[DVec4::ZERO; 4]; 4];
            for (a, row) in h.iter_mut().enumerate() {
                for (b, e) in row.iter_mut().enumerate().take(4 - a) {
                    *e = DVec4::new(next(), next(), next(), next() * 0.5 + if a + b == 0 { 1.5 } else { 0.0 });
                }
            }
            let (two, three) = (rational_partials_to(&h, 2), rational_partials_to(&h, 3));
            for a in 0..4 {
                for b in 0..4 {
                    let want = if a + b <= 2 { three.d[a][b] } else { DVec3::ZERO };
                    assert_eq!(two.d[a][b], want, "({a}, {b})");
                }
            }
        }
    }
}
