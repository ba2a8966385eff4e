//! The banded linear algebra of the joint solve: the Schur complement A M Aᵀ of the block-diagonal M is
//! tridiagonal (cyclic for a closed curve), solved in O(segments); and the reduced-Hessian test
//! (Finsler's lemma on the same band) that decides whether a KKT point is a minimum on the constraints.

use nalgebra::{DMatrix, DVector};

use super::layout::{a_mul, at_mul, Layout, Row};

/// S = A M Aᵀ for a block-diagonal M given per segment, as its non-zero entries (a ≤ b). Rows share a
/// segment only with their neighbours (and the first with the last on a closed curve), so S is tridiagonal,
/// or tridiagonal plus the corner (0, J − 1): O(J) entries, found through the rows of each segment.
pub(super) fn schur(rows: &[Row], layout: &Layout, m: &[DMatrix<f64>]) -> Sym {
    let mut by_segment: Vec<Vec<(usize, usize, f64)>> = vec![Vec::new(); layout.free.len()];
    for (j, r) in rows.iter().enumerate() {
        for &(s, k, c) in &r.terms {
            by_segment[s].push((j, k, c));
        }
    }
    let n = rows.len();
    let mut sym = Sym { n, diag: vec![0.0; n], off: vec![0.0; n.saturating_sub(1)], other: Default::default() };
    for (s, terms) in by_segment.iter().enumerate() {
        for &(a, ka, ca) in terms {
            for &(b, kb, cb) in terms {
                let v = ca * cb * m[s][(ka, kb)];
                match b.checked_sub(a) {
                    Some(0) => sym.diag[a] += v,
                    Some(1) => sym.off[a] += v,
                    Some(_) => *sym.other.entry((a, b)).or_insert(0.0) += v,
                    None => {}
                }
            }
        }
    }
    sym
}

/// A symmetric matrix by its diagonal, first superdiagonal and any other upper entries (the seam of a
/// closed curve couples the first row with the last).
#[derive(Clone)]
pub(super) struct Sym {
    pub(super) n: usize,
    pub(super) diag: Vec<f64>,
    pub(super) off: Vec<f64>,
    pub(super) other: std::collections::BTreeMap<(usize, usize), f64>,
}

impl Sym {
    fn get(&self, a: usize, b: usize) -> f64 {
        let (a, b) = (a.min(b), a.max(b));
        match b - a {
            0 => self.diag[a],
            1 => self.off[a],
            _ => self.other.get(&(a, b)).copied().unwrap_or(0.0),
        }
    }
}

/// Solve S x = r: by the tridiagonal (Thomas) recurrence when S is tridiagonal, with the Sherman–Morrison–
/// Woodbury correction for the corner of a closed curve, and densely only for the tiny systems (J ≤ 3)
/// where the corner and the band overlap.
pub(super) fn solve_banded(s: &Sym, r: &DVector<f64>) -> Option<DVector<f64>> {
    let n = s.n;
    if n == 0 {
        return Some(DVector::zeros(0));
    }
    let banded = s.other.is_empty();
    let corner_only = n > 3 && s.other.keys().all(|&k| k == (0, n - 1));
    if !banded && !corner_only {
        // LU, not Cholesky: with an indefinite block (a reduced-Hessian-positive step) S is indefinite.
        let dense = DMatrix::from_fn(n, n, |a, b| s.get(a, b));
        return dense.lu().solve(r);
    }
    let thomas = |rhs: &DVector<f64>| tridiagonal(&s.diag, &s.off, rhs);
    if banded {
        return thomas(r);
    }
    // S = T + c(e0 e_{n−1}ᵀ + e_{n−1} e0ᵀ) = T + U C Uᵀ with U = [e0, e_{n−1}], C = [[0, c], [c, 0]].
    let c = s.get(0, n - 1);
    let y = thomas(r)?;
    let mut e0 = DVector::zeros(n);
    e0[0] = 1.0;
    let mut e1 = DVector::zeros(n);
    e1[n - 1] = 1.0;
    let (z0, z1) = (thomas(&e0)?, thomas(&e1)?);
    // (C⁻¹ + Uᵀ T⁻¹ U) w = Uᵀ y; x = y − T⁻¹U w.
    let m = nalgebra::Matrix2::new(z0[0], 1.0 / c + z1[0], 1.0 / c + z0[n - 1], z1[n - 1]);
    let w = m.try_inverse()? * nalgebra::Vector2::new(y[0], y[n - 1]);
    Some(y - z0 * w[0] - z1 * w[1])
}

/// The Thomas algorithm for a symmetric tridiagonal system (no pivoting: S is positive definite for the
/// shifted steps; an exact step with an indefinite block that meets a zero pivot falls back to them).
pub(super) fn tridiagonal(diag: &[f64], off: &[f64], r: &DVector<f64>) -> Option<DVector<f64>> {
    let n = diag.len();
    let mut c = vec![0.0; n];
    let mut d = vec![0.0; n];
    let mut piv = diag[0];
    if piv.abs() <= f64::MIN_POSITIVE {
        return None;
    }
    c[0] = if n > 1 { off[0] / piv } else { 0.0 };
    d[0] = r[0] / piv;
    for i in 1..n {
        piv = diag[i] - off[i - 1] * c[i - 1];
        if piv.is_nan() || piv.abs() <= 1e-300 {
            return None;
        }
        c[i] = if i + 1 < n { off[i] / piv } else { 0.0 };
        d[i] = (r[i] - off[i - 1] * d[i - 1]) / piv;
    }
    let mut x = DVector::zeros(n);
    x[n - 1] = d[n - 1];
    for i in (0..n - 1).rev() {
        x[i] = d[i] - c[i] * x[i + 1];
    }
    Some(x)
}

/// z − Aᵀ(AAᵀ)⁻¹(Az − b): the nearest point (least squares in log-weights) that satisfies every row.
pub(super) fn project(rows: &[Row], layout: &Layout, z: &DVector<f64>) -> DVector<f64> {
    if rows.is_empty() {
        return z.clone();
    }
    let eye: Vec<DMatrix<f64>> = layout.free.iter().map(|f| DMatrix::identity(f.len(), f.len())).collect();
    let b = DVector::from_iterator(rows.len(), rows.iter().map(|r| r.rhs));
    let res = a_mul(rows, layout, z) - b;
    match solve_banded(&schur(rows, layout, &eye), &res) {
        Some(mu) => z - at_mul(rows, layout, &mu),
        None => z.clone(),
    }
}

/// Whether the Hessian restricted to the null space of A is positive definite (dense; for the verification
/// only, when some block alone is not).
pub(super) fn reduced_hessian_pd(layout: &Layout, rows: &[Row], blocks: &[DMatrix<f64>]) -> bool {
    let n = layout.dim;
    if let Some(pd) = finsler_banded(layout, rows, blocks) {
        return pd;
    }
    if n > 400 {
        return false;
    }
    let mut a = DMatrix::zeros(rows.len(), n);
    for (j, r) in rows.iter().enumerate() {
        for &(s, k, c) in &r.terms {
            a[(j, layout.offset[s] + k)] += c;
        }
    }
    let mut h = DMatrix::zeros(n, n);
    for (s, b) in blocks.iter().enumerate() {
        let o = layout.offset[s];
        h.view_mut((o, o), (b.nrows(), b.ncols())).copy_from(b);
    }
    // The null space of A: eigenvectors of AᵀA with eigenvalue ~0 (nalgebra's SVD is thin).
    let ata: DMatrix<f64> = a.transpose() * &a;
    let e = ata.symmetric_eigen();
    let top: f64 = e.eigenvalues.amax().max(1e-300);
    let cols: Vec<usize> = (0..n).filter(|&k| e.eigenvalues[k] <= 1e-12 * top).collect();
    if cols.is_empty() {
        return true;
    }
    let null = DMatrix::from_fn(n, cols.len(), |i, j| e.eigenvectors[(i, cols[j])]);
    let reduced: DMatrix<f64> = null.transpose() * h * &null;
    reduced.cholesky().is_some()
}

/// Finsler's lemma for long curves: Zᵀ H Z ≻ 0 on the null space Z of A exactly when H + ρAᵀA ≻ 0 for
/// all large ρ. With the variables ordered by segment, H + ρAᵀA is banded (a row couples two neighbouring
/// segments), so a banded Cholesky decides it in O(n·bandwidth²). ρ = 10⁴·max|H| / max|AᵀA| leaves the
/// range of Aᵀ far more positive than any curvature of H while the rounding on the null space stays at
/// ~10⁻¹² relative. A closed curve's seam row makes the band as wide as the curve: such a long closed
/// curve goes to the dense test instead (None).
pub(super) fn finsler_banded(layout: &Layout, rows: &[Row], blocks: &[DMatrix<f64>]) -> Option<bool> {
    let n = layout.dim;
    fn pairs<'a>(layout: &'a Layout, r: &'a Row) -> impl Iterator<Item = (usize, usize, f64)> + 'a {
        r.terms.iter().flat_map(move |&(sa, ka, ca)| {
            r.terms.iter().map(move |&(sb, kb, cb)| (layout.offset[sa] + ka, layout.offset[sb] + kb, ca * cb))
        })
    }
    let mut bw = blocks.iter().map(|b| b.nrows().saturating_sub(1)).max().unwrap_or(0);
    let mut ata_max = 0.0f64;
    for r in rows {
        for (i, k, c) in pairs(layout, r) {
            bw = bw.max(i.abs_diff(k));
            ata_max = ata_max.max(c.abs());
        }
    }
    if bw > 64 {
        return None;
    }
    let h_max = blocks.iter().map(|b| b.amax()).fold(0.0f64, f64::max);
    let rho = if ata_max > 0.0 { 1e4 * h_max.max(1e-300) / ata_max } else { 0.0 };
    // Lower band: band[i][i − j] for j ≤ i, i − j ≤ bw.
    let mut band = vec![vec![0.0; bw + 1]; n];
    for (s, b) in blocks.iter().enumerate() {
        let o = layout.offset[s];
        for i in 0..b.nrows() {
            for j in 0..=i {
                band[o + i][i - j] += b[(i, j)];
            }
        }
    }
    for r in rows {
        for (i, k, c) in pairs(layout, r) {
            if k <= i {
                band[i][i - k] += rho * c;
            }
        }
    }
    for i in 0..n {
        for j in i.saturating_sub(bw)..=i {
            let lo = i.saturating_sub(bw).max(j.saturating_sub(bw));
            let mut sum = band[i][i - j];
            for k in lo..j {
                sum -= band[i][i - k] * band[j][j - k];
            }
            if i == j {
                if sum.is_nan() || sum <= 0.0 {
                    return Some(false);
                }
                band[i][0] = sum.sqrt();
            } else {
                band[i][i - j] = sum / band[j][0];
            }
        }
    }
    Some(true)
}
