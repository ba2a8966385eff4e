//! New surfaces, flat on the ground plane z = 0 and centred on the origin: a tensor-product patch of
//! degrees (m, n), a grid of rows × cols such patches sharing their boundaries, or a triangular patch of
//! degree n; unit weights, each patch's default criterion. Their points are then dragged as any others.

use ratbez_core::document::{PatchDoc, SurfaceDoc};
use ratbez_core::patch::tri_index;

/// What to create.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NewSurface {
    /// One tensor-product patch of degrees (m, n).
    Tensor {
        /// Degree in u.
        m: usize,
        /// Degree in v.
        n: usize,
    },
    /// A grid of rows × cols tensor-product patches of degrees (m, n).
    Grid {
        /// Degree in u.
        m: usize,
        /// Degree in v.
        n: usize,
        /// Rows of patches (along v).
        rows: usize,
        /// Columns of patches (along u).
        cols: usize,
    },
    /// A triangular patch of degree n.
    Triangle {
        /// The degree.
        n: usize,
    },
}

impl NewSurface {
    /// The kind's name in the panel.
    pub fn label(&self) -> &'static str {
        match self {
            NewSurface::Tensor { .. } => "tensor-product patch",
            NewSurface::Grid { .. } => "grid of patches",
            NewSurface::Triangle { .. } => "triangular patch",
        }
    }
}

/// The surface `kind`, `size` across, named `name`.
pub fn flat(kind: NewSurface, size: f64, name: &str) -> SurfaceDoc {
    let (patches, grid) = match kind {
        NewSurface::Tensor { m, n } => (vec![tensor(m, n, [-0.5 * size, -0.5 * size], [size, size])], None),
        NewSurface::Grid { m, n, rows, cols } => {
            let cell = size / rows.max(cols) as f64;
            let origin = [-0.5 * cell * cols as f64, -0.5 * cell * rows as f64];
            // Patch r·cols + c: u along the columns (x), v along the rows (y), as `PatchGrid` pairs them.
            let patches = (0..rows)
                .flat_map(|r| (0..cols).map(move |c| (r, c)))
                .map(|(r, c)| tensor(m, n, [origin[0] + c as f64 * cell, origin[1] + r as f64 * cell], [cell, cell]))
                .collect();
            (patches, Some([rows, cols]))
        }
        NewSurface::Triangle { n } => (vec![triangle(n, size)], None),
    };
    SurfaceDoc {
        name: name.to_string(),
        patches,
        bspline: None,
        grid,
        fairing: None,
        reversed: false,
        layer: None,
        trim: None,
    }
}

/// b_ij = corner + (i/m·w, j/n·h, 0).
fn tensor(m: usize, n: usize, corner: [f64; 2], [w, h]: [f64; 2]) -> PatchDoc {
    let points = (0..=m)
        .map(|i| {
            (0..=n)
                .map(|j| vec![corner[0] + w * i as f64 / m as f64, corner[1] + h * j as f64 / n as f64, 0.0])
                .collect()
        })
        .collect();
    PatchDoc::Tensor { points, weights: vec![vec![1.0; n + 1]; m + 1] }
}

/// An equilateral triangle of side `size` about the origin; b_ijk at (i·U + j·V + k·W)/n.
fn triangle(n: usize, size: f64) -> PatchDoc {
    let r = size / 3f64.sqrt();
    let corner = |a: f64| [r * a.cos(), r * a.sin()];
    let (u, v, w) = (corner(-30f64.to_radians()), corner(90f64.to_radians()), corner(210f64.to_radians()));
    let count = (n + 1) * (n + 2) / 2;
    let mut points = vec![Vec::new(); count];
    for i in 0..=n {
        for j in 0..=n - i {
            let k = n - i - j;
            let at = |c: usize| (i as f64 * u[c] + j as f64 * v[c] + k as f64 * w[c]) / n as f64;
            points[tri_index(n, i, j)] = vec![at(0), at(1), 0.0];
        }
    }
    PatchDoc::Triangle { degree: n, points, weights: vec![1.0; count] }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_kind_is_a_valid_flat_surface() {
        let kinds = [
            NewSurface::Tensor { m: 3, n: 2 },
            NewSurface::Grid { m: 3, n: 3, rows: 2, cols: 3 },
            NewSurface::Triangle { n: 4 },
            NewSurface::Tensor { m: 1, n: 1 },
        ];
        for kind in kinds {
            let s = flat(kind, 2.0, "s");
            let v =
                s.to_surface(&ratbez_core::ElementPath::surface(0, "s")).unwrap_or_else(|e| panic!("{kind:?}: {e}"));
            for p in &v.patches {
                let z = match p {
                    ratbez_core::document::Patch::Tensor(t) => t.eval(0.3, 0.6).z,
                    ratbez_core::document::Patch::Triangle(t) => t.eval([0.2, 0.5, 0.3]).z,
                };
                assert_eq!(z, 0.0, "{kind:?} lies on the ground plane");
            }
            if let NewSurface::Grid { rows, cols, .. } = kind {
                let g = v.grid.expect("a grid");
                assert!(g.boundary_report(8, 1e-6).iter().all(|b| b.g0 && b.g1), "{kind:?}");
                assert_eq!(g.patches().len(), rows * cols);
            }
        }
    }
}
