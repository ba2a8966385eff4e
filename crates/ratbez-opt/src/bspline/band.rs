//! Symmetric banded matrices and their Cholesky factor: a B-spline weight touches only the p + 1 spans
//! around it, so the Hessian of a criterion summed over the spans has half-bandwidth p and a Newton step
//! costs O(n p²), not O(n³).

/// A symmetric n × n matrix with entries only where |i − j| ≤ `bw`, stored by rows of its lower band:
/// entry (i, j), j ≤ i, at `data[i * (bw + 1) + (i − j)]`.
#[derive(Debug, Clone, PartialEq)]
pub struct BandMatrix {
    n: usize,
    bw: usize,
    data: Vec<f64>,
}

impl BandMatrix {
    /// The zero matrix.
    pub fn zeros(n: usize, bw: usize) -> Self {
        BandMatrix { n, bw, data: vec![0.0; n * (bw + 1)] }
    }

    /// The dimension n.
    pub fn dim(&self) -> usize {
        self.n
    }

    /// The half-bandwidth.
    pub fn bandwidth(&self) -> usize {
        self.bw
    }

    /// Entry (i, j) (either order; 0 outside the band).
    pub fn get(&self, i: usize, j: usize) -> f64 {
        let (i, j) = if i >= j { (i, j) } else { (j, i) };
        if i - j > self.bw {
            return 0.0;
        }
        self.data[i * (self.bw + 1) + (i - j)]
    }

    /// Adds v to entry (i, j) and (j, i), |i − j| ≤ bw.
    pub fn add(&mut self, i: usize, j: usize, v: f64) {
        let (i, j) = if i >= j { (i, j) } else { (j, i) };
        debug_assert!(i - j <= self.bw, "({i}, {j}) outside the band {}", self.bw);
        self.data[i * (self.bw + 1) + (i - j)] += v;
    }

    /// The rows and columns `keep` (increasing): still banded with the same half-bandwidth, since removing
    /// indices brings no two kept ones further apart.
    pub fn restricted(&self, keep: &[usize]) -> BandMatrix {
        let mut out = BandMatrix::zeros(keep.len(), self.bw);
        for (a, &i) in keep.iter().enumerate() {
            for (b, &j) in keep[..=a].iter().enumerate().rev() {
                if i - j > self.bw {
                    break;
                }
                out.data[a * (self.bw + 1) + (a - b)] = self.get(i, j);
            }
        }
        out
    }

    /// The Cholesky factor of this matrix plus λI, or `None` when that is not positive definite.
    pub fn cholesky(&self, lambda: f64) -> Option<BandCholesky> {
        let (n, bw) = (self.n, self.bw);
        let w = bw + 1;
        let mut l = self.data.clone();
        for i in 0..n {
            l[i * w] += lambda;
        }
        for i in 0..n {
            let lo = i.saturating_sub(bw);
            for j in lo..=i {
                // L_ij = (A_ij − Σ_{k<j} L_ik L_jk) / L_jj over the k both rows share.
                let mut s = l[i * w + (i - j)];
                for k in lo.max(j.saturating_sub(bw))..j {
                    s -= l[i * w + (i - k)] * l[j * w + (j - k)];
                }
                if j == i {
                    if s.is_nan() || s <= 0.0 {
                        return None;
                    }
                    l[i * w] = s.sqrt();
                } else {
                    l[i * w + (i - j)] = s / l[j * w];
                }
            }
        }
        Some(BandCholesky { n, bw, l })
    }
}

/// L with LLᵀ = A, banded like A.
#[derive(Debug, Clone)]
pub struct BandCholesky {
    n: usize,
    bw: usize,
    l: Vec<f64>,
}

impl BandCholesky {
    /// x with LLᵀx = b.
    pub fn solve(&self, b: &[f64]) -> Vec<f64> {
        let (n, bw, w) = (self.n, self.bw, self.bw + 1);
        let mut y = b.to_vec();
        for i in 0..n {
            let mut s = y[i];
            for k in i.saturating_sub(bw)..i {
                s -= self.l[i * w + (i - k)] * y[k];
            }
            y[i] = s / self.l[i * w];
        }
        for i in (0..n).rev() {
            let mut s = y[i];
            for k in i + 1..(i + bw + 1).min(n) {
                s -= self.l[k * w + (k - i)] * y[k];
            }
            y[i] = s / self.l[i * w];
        }
        y
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The banded solve agrees with a dense Cholesky solve (nalgebra) on a random diagonally dominant
    /// band, and the restriction keeps the entries it names.
    #[test]
    fn banded_cholesky_solves_like_the_dense_one() {
        let (n, bw) = (23, 3);
        let mut a = BandMatrix::zeros(n, bw);
        let mut seed = 7u64;
        let mut next = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for i in 0..n {
            for j in i.saturating_sub(bw)..i {
                a.add(i, j, next());
            }
            a.add(i, i, 4.0 + next());
        }
        let dense = nalgebra::DMatrix::from_fn(n, n, |i, j| a.get(i, j));
        let b: Vec<f64> = (0..n).map(|i| (i as f64).sin()).collect();
        let x = a.cholesky(0.0).unwrap().solve(&b);
        let want = dense.cholesky().unwrap().solve(&nalgebra::DVector::from_vec(b.clone()));
        for i in 0..n {
            assert!((x[i] - want[i]).abs() < 1e-13, "{i}: {} vs {}", x[i], want[i]);
        }
        let keep = [0, 2, 3, 7, 8, 9, 20];
        let r = a.restricted(&keep);
        for (p, &i) in keep.iter().enumerate() {
            for (q, &j) in keep.iter().enumerate() {
                assert_eq!(r.get(p, q), a.get(i, j));
            }
        }
        let mut neg = BandMatrix::zeros(2, 1);
        neg.add(0, 0, 1.0);
        neg.add(1, 1, 1.0);
        neg.add(1, 0, 2.0);
        assert!(neg.cholesky(0.0).is_none() && neg.cholesky(1.5).is_some());
    }
}
