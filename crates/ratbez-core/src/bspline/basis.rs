//! The B-spline basis functions of one span and their derivatives (the triangular table of the Cox–de Boor
//! recursion, MIT 13.472, lecture 5; the derivative recursion of Piegl & Tiller's algorithm A2.3).

/// N_{k−p+j,p}^(d)(u) for d = 0 … `order` and j = 0 … p, row-major ((order + 1) × (p + 1)), for the span k
/// (U_k ≤ u ≤ U_{k+1}, U_k < U_{k+1}) of `knots`. Rows above p are zero. The basis functions of a span are
/// polynomials of degree p, so u may lie anywhere: outside the span they continue that span's polynomials
/// (a one-sided derivative at a knot takes the span on that side).
///
/// N_{i,0} = 1 on the span, N_{i,r} = (u − U_i)/(U_{i+r} − U_i) N_{i,r−1} + (U_{i+r+1} − u)/(U_{i+r+1} − U_{i+1})
/// N_{i+1,r−1}; the derivatives come from N'_{i,r} = r [N_{i,r−1}/(U_{i+r} − U_i) − N_{i+1,r−1}/(U_{i+r+1} − U_{i+1})]
/// applied d times to the table's lower-degree functions.
pub fn basis_derivatives(knots: &[f64], k: usize, u: f64, p: usize, order: usize) -> Vec<f64> {
    let mut ders = vec![0.0; (order + 1) * (p + 1)];
    basis_derivatives_into(knots, k, u, p, &mut ders, &mut Vec::new());
    ders
}

/// [`basis_derivatives`] written into `ders` ((order + 1) × (p + 1), every entry overwritten), with
/// `scratch` as working memory (reused across calls, it makes a table of many nodes allocation-free).
pub fn basis_derivatives_into(knots: &[f64], k: usize, u: f64, p: usize, ders: &mut [f64], scratch: &mut Vec<f64>) {
    // ndu[j][r] (j = row): upper triangle the basis functions of degree j, lower triangle the knot
    // differences (right[r+1] + left[j−r]); then left, right and the two rows of the derivative recursion.
    let w = p + 1;
    let order = ders.len() / w - 1;
    scratch.clear();
    scratch.resize(w * w + 4 * w, 0.0);
    let (ndu, rest) = scratch.split_at_mut(w * w);
    let (left, rest) = rest.split_at_mut(w);
    let (right, rows) = rest.split_at_mut(w);
    ndu[0] = 1.0;
    for j in 1..=p {
        left[j] = u - knots[k + 1 - j];
        right[j] = knots[k + j] - u;
        let mut saved = 0.0;
        for r in 0..j {
            ndu[j * w + r] = right[r + 1] + left[j - r];
            let temp = ndu[r * w + j - 1] / ndu[j * w + r];
            ndu[r * w + j] = saved + right[r + 1] * temp;
            saved = left[j - r] * temp;
        }
        ndu[j * w + j] = saved;
    }
    ders.fill(0.0);
    for j in 0..=p {
        ders[j] = ndu[j * w + p];
    }
    for r in 0..=p {
        derivative_column(ndu, p, r, order.min(p), ders, rows);
    }
    // Multiply by p!/(p−d)!.
    let mut f = p as f64;
    for d in 1..=order.min(p) {
        for j in 0..=p {
            ders[d * w + j] *= f;
        }
        f *= p.saturating_sub(d) as f64;
    }
}

/// The derivatives 1 … `top` of basis function r (column r of `ders`), before the factor p!/(p−d)!;
/// `rows` holds the recursion's two rows (2 (p + 1) numbers).
fn derivative_column(ndu: &[f64], p: usize, r: usize, top: usize, ders: &mut [f64], rows: &mut [f64]) {
    let w = p + 1;
    let (ri, pi) = (r as isize, p as isize);
    let at = |row: isize, col: isize| ndu[row as usize * w + col as usize];
    rows.fill(0.0);
    let (mut s1, mut s2) = (0, w);
    rows[0] = 1.0;
    for k in 1..=top {
        let ki = k as isize;
        let (rk, pk) = (ri - ki, pi - ki);
        let mut d = 0.0;
        if ri >= ki {
            rows[s2] = rows[s1] / at(pk + 1, rk);
            d = rows[s2] * at(rk, pk);
        }
        let j1: isize = if rk >= -1 { 1 } else { -rk };
        let j2: isize = if ri - 1 <= pk { ki - 1 } else { pi - ri };
        for j in j1..=j2 {
            let j = j as usize;
            rows[s2 + j] = (rows[s1 + j] - rows[s1 + j - 1]) / at(pk + 1, rk + j as isize);
            d += rows[s2 + j] * at(rk + j as isize, pk);
        }
        if ri <= pk {
            rows[s2 + k] = -rows[s1 + k - 1] / at(pk + 1, ri);
            d += rows[s2 + k] * at(ri, pk);
        }
        ders[k * w + r] = d;
        std::mem::swap(&mut s1, &mut s2);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The basis of a clamped single span is the Bernstein basis: values and derivatives.
    #[test]
    fn one_clamped_span_is_the_bernstein_basis() {
        let knots = [0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0];
        let d = basis_derivatives(&knots, 3, 0.3, 3, 4);
        let t: f64 = 0.3;
        let b = [(1.0 - t).powi(3), 3.0 * t * (1.0 - t).powi(2), 3.0 * t * t * (1.0 - t), t.powi(3)];
        let db = [-3.0 * (1.0 - t).powi(2), 3.0 * (1.0 - t) * (1.0 - 3.0 * t), 3.0 * t * (2.0 - 3.0 * t), 3.0 * t * t];
        for j in 0..4 {
            assert!((d[j] - b[j]).abs() < 1e-15);
            assert!((d[4 + j] - db[j]).abs() < 1e-14);
        }
        assert_eq!(&d[16..], &[0.0; 4], "fourth derivatives of a cubic vanish");
    }

    /// Partition of unity and its derivatives, on a non-uniform vector with a double knot.
    #[test]
    fn the_basis_sums_to_one_and_its_derivatives_to_zero() {
        let knots = [0.0, 0.0, 0.0, 0.3, 0.3, 0.7, 1.6, 2.0, 2.0, 2.0];
        for (k, u) in [(4, 0.45), (5, 1.0), (6, 1.9), (2, 0.1)] {
            let d = basis_derivatives(&knots, k, u, 2, 2);
            let rows: Vec<f64> = d.chunks(3).map(|r| r.iter().sum()).collect();
            assert!((rows[0] - 1.0).abs() < 1e-15 && rows[1].abs() < 1e-13 && rows[2].abs() < 1e-12, "{rows:?}");
        }
    }
}
