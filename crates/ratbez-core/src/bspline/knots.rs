//! Knot insertion (Boehm's algorithm), knot removal within a stated tolerance, clamping, and the
//! continuity a knot vector gives (MIT 13.472, lecture 5; Piegl & Tiller, algorithms A5.1 and A5.8, on the
//! homogeneous poles).

use glam::DVec4;

use super::BSplineCurve;
use crate::error::{CoreError, Result};
use crate::path::ElementPath;

/// The continuity a knot of the domain's interior gives: C^(p − multiplicity) whatever the weights.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Continuity {
    /// The knot value.
    pub knot: f64,
    /// Its multiplicity.
    pub multiplicity: usize,
    /// p − multiplicity: the curve is C^order there.
    pub order: usize,
}

impl BSplineCurve {
    /// How many times `u` appears in the knot vector.
    pub fn multiplicity(&self, u: f64) -> usize {
        self.knots.iter().filter(|&&k| k == u).count()
    }

    /// The distinct knots strictly inside the domain with their multiplicity and the continuity C^(p−k)
    /// they give.
    pub fn interior_continuity(&self) -> Vec<Continuity> {
        let [a, b] = self.domain();
        let mut out: Vec<Continuity> = Vec::new();
        for &u in self.knots.iter().filter(|&&u| u > a && u < b) {
            match out.last_mut() {
                Some(c) if c.knot == u => c.multiplicity += 1,
                _ => out.push(Continuity { knot: u, multiplicity: 1, order: 0 }),
            }
        }
        for c in &mut out {
            c.order = self.degree - c.multiplicity;
        }
        out
    }

    /// The same curve with `u` (strictly inside the domain) inserted `times` more times (Boehm): the point
    /// set and the parametrisation do not change. Fails where the multiplicity would exceed p.
    pub fn insert_knot(&self, u: f64, times: usize) -> Result<BSplineCurve> {
        let [a, b] = self.domain();
        let what = ElementPath::element("B-spline");
        if !(u > a && u < b) {
            return Err(CoreError::ParameterOutOfRange { what, value: u, lo: a, hi: b });
        }
        let s = self.multiplicity(u);
        if s + times > self.degree {
            return Err(CoreError::Invalid {
                path: what.field("knots"),
                reason: format!("knot {u} has multiplicity {s}; {times} more would exceed the degree {}", self.degree),
            });
        }
        let (knots, h) = insert(&self.knots, &self.homog, self.degree, self.find_span(u), s, u, times);
        BSplineCurve::from_homogeneous(self.degree, knots, &h, self.unscale)
    }

    /// The same curve with clamped ends (end knots of multiplicity p + 1), the domain unchanged: the end
    /// knots are inserted up to multiplicity p, which makes the end points poles, and the poles and knots
    /// outside the domain are dropped.
    pub fn clamped(&self) -> Result<BSplineCurve> {
        if self.is_clamped() {
            return Ok(self.clone());
        }
        clamp_end(&clamp_start(self)?)
    }

    /// Removes the interior knot `u` up to `times` times where the curve moves by at most `tol` (a
    /// Euclidean distance bound): returns the curve and how many were removed.
    ///
    /// Each removal solves for the new poles from both ends of the affected range and compares the two
    /// solutions met in the middle; their homogeneous distance d bounds the curve's displacement by
    /// d (1 + max‖P‖) / min ω (Piegl & Tiller, (5.30)), so d is held to tol · min ω / (1 + max‖P‖).
    pub fn remove_knot(&self, u: f64, times: usize, tol: f64) -> (BSplineCurve, usize) {
        let [a, b] = self.domain();
        let s = self.multiplicity(u);
        if !(u > a && u < b) || s == 0 || times == 0 {
            return (self.clone(), 0);
        }
        let r = self.knots.iter().rposition(|&k| k == u).expect("u is a knot");
        let wmin = self.homog.iter().fold(f64::INFINITY, |m, q| m.min(q.w));
        let pmax = self.points.iter().fold(0.0f64, |m, q| m.max(q.length()));
        let htol = tol * wmin / (1.0 + pmax);
        let mut knots = self.knots.clone();
        let mut h = self.homog.clone();
        let removed = remove(&mut knots, &mut h, self.degree, r, s, times.min(s), htol);
        if removed == 0 {
            return (self.clone(), 0);
        }
        match BSplineCurve::from_homogeneous(self.degree, knots, &h, self.unscale) {
            Ok(c) => (c, removed),
            Err(_) => (self.clone(), 0),
        }
    }

    /// Every interior knot removed as many times as the curve allows within `tol` (see
    /// [`BSplineCurve::remove_knot`]): the fewest poles for the same curve, e.g. a B-spline back from its
    /// Bézier segments.
    pub fn remove_knots(&self, tol: f64) -> BSplineCurve {
        let mut c = self.clone();
        for k in self.interior_continuity() {
            c = c.remove_knot(k.knot, k.multiplicity, tol).0;
        }
        c
    }
}

/// The curve with its start clamped (see [`BSplineCurve::clamped`]).
fn clamp_start(c: &BSplineCurve) -> Result<BSplineCurve> {
    let (p, a) = (c.degree, c.domain()[0]);
    let s = c.multiplicity(a);
    if s > p || (s == p && c.knots[..=p].iter().all(|&k| k == a)) {
        return Ok(c.clone());
    }
    let (knots, h) = if s < p {
        let k = c.knots.iter().rposition(|&x| x == a).expect("U_p is a knot");
        insert(&c.knots, &c.homog, p, k, s, a, p - s)
    } else {
        (c.knots.clone(), c.homog.clone())
    };
    // Now a has multiplicity p with last index k: X(a) is pole k − p.
    let k = knots.iter().rposition(|&x| x == a).expect("U_p is a knot");
    let mut out_knots = vec![a; p + 1];
    out_knots.extend_from_slice(&knots[k + 1..]);
    BSplineCurve::from_homogeneous(p, out_knots, &h[k - p..], c.unscale)
}

/// The curve with its end clamped: b inserted up to multiplicity p, first at index f, makes X(b) pole
/// f − 1.
fn clamp_end(c: &BSplineCurve) -> Result<BSplineCurve> {
    let (p, b) = (c.degree, c.domain()[1]);
    let last = c.knots.len() - 1;
    if c.knots[last - p..].iter().all(|&k| k == b) {
        return Ok(c.clone());
    }
    let s = c.multiplicity(b);
    let (knots, h) = if s < p {
        let k = c.knots.iter().rposition(|&x| x == b).expect("U_n is a knot");
        insert(&c.knots, &c.homog, p, k, s, b, p - s)
    } else {
        (c.knots.clone(), c.homog.clone())
    };
    let f = knots.iter().position(|&x| x == b).expect("U_n is a knot");
    let mut out_knots = knots[..f + p].to_vec();
    out_knots.push(b);
    BSplineCurve::from_homogeneous(p, out_knots, &h[..f], c.unscale)
}

/// Knots and homogeneous poles with u inserted r times into span k, where u has multiplicity s
/// (Piegl & Tiller, A5.1).
fn insert(knots: &[f64], pw: &[DVec4], p: usize, k: usize, s: usize, u: f64, r: usize) -> (Vec<f64>, Vec<DVec4>) {
    let n = pw.len();
    let mut uq = Vec::with_capacity(knots.len() + r);
    uq.extend_from_slice(&knots[..=k]);
    uq.extend(std::iter::repeat_n(u, r));
    uq.extend_from_slice(&knots[k + 1..]);
    let mut qw = vec![DVec4::ZERO; n + r];
    qw[..=k - p].copy_from_slice(&pw[..=k - p]);
    qw[k - s + r..].copy_from_slice(&pw[k - s..]);
    let mut rw: Vec<DVec4> = pw[k - p..=k - s].to_vec();
    let mut l = k - p;
    for j in 1..=r {
        l = k - p + j;
        for i in 0..=p - j - s {
            let alpha = (u - knots[l + i]) / (knots[i + k + 1] - knots[l + i]);
            rw[i] = rw[i + 1] * alpha + rw[i] * (1.0 - alpha);
        }
        qw[l] = rw[0];
        qw[k + r - j - s] = rw[p - j - s];
    }
    if l + 1 < k - s {
        qw[l + 1..k - s].copy_from_slice(&rw[1..k - s - l]);
    }
    (uq, qw)
}

/// Removes knot u = U_r (multiplicity s) up to `num` times within the homogeneous tolerance `tol`
/// (Piegl & Tiller, A5.8), in place; returns how many were removed.
fn remove(knots: &mut Vec<f64>, pw: &mut Vec<DVec4>, p: usize, r: usize, s: usize, num: usize, tol: f64) -> usize {
    let n = pw.len() - 1;
    let u = knots[r];
    let ord = p + 1;
    let fout = (2 * r - s - p) / 2;
    let (mut first, mut last) = (r - p, r - s);
    let mut temp = vec![DVec4::ZERO; 2 * p + 1];
    let mut t = 0;
    while t < num {
        if first == 0 || last + 1 > n {
            break;
        }
        let off = first - 1;
        temp[0] = pw[off];
        temp[last + 1 - off] = pw[last + 1];
        let (mut i, mut j, mut ii, mut jj) = (first, last, 1, last - off);
        while j > i + t {
            let alfi = (u - knots[i]) / (knots[i + ord + t] - knots[i]);
            let alfj = (u - knots[j - t]) / (knots[j + ord] - knots[j - t]);
            temp[ii] = (pw[i] - temp[ii - 1] * (1.0 - alfi)) / alfi;
            temp[jj] = (pw[j] - temp[jj + 1] * alfj) / (1.0 - alfj);
            i += 1;
            ii += 1;
            j -= 1;
            jj -= 1;
        }
        let ok = if j < i + t {
            temp[ii - 1].distance(temp[jj + 1]) <= tol
        } else {
            let alfi = (u - knots[i]) / (knots[i + ord + t] - knots[i]);
            pw[i].distance(temp[ii + t + 1] * alfi + temp[ii - 1] * (1.0 - alfi)) <= tol
        };
        if !ok {
            break;
        }
        let (mut i, mut j) = (first, last);
        while j > i + t {
            pw[i] = temp[i - off];
            pw[j] = temp[j - off];
            i += 1;
            j -= 1;
        }
        first -= 1;
        last += 1;
        t += 1;
    }
    if t == 0 {
        return 0;
    }
    knots.drain(r + 1 - t..=r);
    let (mut i, mut j) = (fout, fout);
    for k in 1..t {
        if k % 2 == 1 {
            i += 1;
        } else {
            j -= 1;
        }
    }
    for k in i + 1..=n {
        pw[j] = pw[k];
        j += 1;
    }
    pw.truncate(n + 1 - t);
    t
}
