//! The `surfaces` part of the document.
//!
//! ```json
//! "surfaces": [ { "name": "fig18", "patches": [
//!     { "type": "tensor", "points": [[[x,y,z], ...n+1 ], ...m+1 ], "weights": [[...n+1], ...m+1] },
//!     { "type": "triangle", "degree": 3, "points": [[x,y,z], ...], "weights": [...] } ],
//!   "grid": [2, 2],
//!   "fairing": { "criterion": "plate" } } ]
//! ```
//! `points[i][j]` is b_ij (i along u). Triangle points and weights list b_ijk for i = n down to 0, then
//! j = n − i down to 0. `grid` says the patches form a rows × cols grid in row-major order (see
//! [`crate::patch::PatchGrid`] for the orientation).

use serde::{Deserialize, Serialize};

use super::point3_at;
use crate::bspline::BSplineSurface;
use crate::error::{CoreError, Result};
use crate::patch::{PatchGrid, TensorPatch, TrianglePatch};
use crate::path::ElementPath;

/// One surface: patches, an optional grid layout and fairing settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SurfaceDoc {
    /// A name for messages and the editor.
    pub name: String,
    /// The patches (none for a B-spline surface).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub patches: Vec<PatchDoc>,
    /// The surface as one rational B-spline surface, instead of patches.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bspline: Option<BSplineSurfaceDoc>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    /// [rows, cols] when the tensor patches form a grid sharing boundaries (row-major).
    pub grid: Option<[usize; 2]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    /// The criterion the surface is faired with; none: each patch's default.
    pub fairing: Option<SurfaceFairingSpec>,
    /// Whether the surface's outward side is against its parametrisation: its normal is −(Xu × Xv)/‖Xu × Xv‖
    /// (a CAD face whose orientation is opposite to its surface's, STEP `same_sense` false).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub reversed: bool,
    /// The CAD layer the surface is on, if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub layer: Option<String>,
    /// The face's boundary loops in (u, v), if the surface is trimmed ([`super::TrimDoc`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub trim: Option<super::TrimDoc>,
}

/// A rational B-spline surface: `points[i][j]` (i along u), `knots_u` of n_u + p + 1 and `knots_v` of
/// n_v + q + 1 numbers.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BSplineSurfaceDoc {
    /// The degrees [p, q] (along u, along v).
    pub degree: [usize; 2],
    /// The knot vector in u, multiplicities written out.
    pub knots_u: Vec<f64>,
    /// The knot vector in v.
    pub knots_v: Vec<f64>,
    /// The net, `points[i][j]`, 2 or 3 coordinates.
    pub points: Vec<Vec<Vec<f64>>>,
    /// `weights[i][j]`, finite and > 0.
    pub weights: Vec<Vec<f64>>,
}

impl BSplineSurfaceDoc {
    /// Validate into a [`BSplineSurface`]; `path` names it in errors (`surfaces[0] "s".bspline`).
    pub fn to_surface(&self, path: &ElementPath) -> Result<BSplineSurface> {
        let points = self
            .points
            .iter()
            .enumerate()
            .map(|(i, row)| row.iter().enumerate().map(|(j, p)| point3_at(p, || path.point(i).index(j))).collect())
            .collect::<Result<Vec<Vec<_>>>>()?;
        let knots = [self.knots_u.clone(), self.knots_v.clone()];
        BSplineSurface::named(self.degree, knots, points, self.weights.clone(), path)
    }

    /// The document form of `surface` (3-D points).
    pub fn from_surface(surface: &BSplineSurface) -> BSplineSurfaceDoc {
        let nv = surface.counts()[1];
        BSplineSurfaceDoc {
            degree: surface.degree(),
            knots_u: surface.knots()[0].clone(),
            knots_v: surface.knots()[1].clone(),
            points: surface.points().chunks(nv).map(|r| r.iter().map(|q| q.to_array().to_vec()).collect()).collect(),
            weights: surface.weights().chunks(nv).map(<[f64]>::to_vec).collect(),
        }
    }
}

/// A patch as written in the document.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "lowercase", deny_unknown_fields)]
pub enum PatchDoc {
    /// A tensor-product patch: rows of points (u) of equal length (v).
    Tensor {
        /// `points[i][j]` = b_ij, 2 or 3 coordinates.
        points: Vec<Vec<Vec<f64>>>,
        /// `weights[i][j]` = ω_ij.
        weights: Vec<Vec<f64>>,
    },
    /// A triangular patch of `degree` n with (n+1)(n+2)/2 points in the order of `tri_index`.
    Triangle {
        /// The degree n.
        degree: usize,
        /// The points b_ijk.
        points: Vec<Vec<f64>>,
        /// The weights ω_ijk.
        weights: Vec<f64>,
    },
}

/// A validated patch.
#[derive(Debug, Clone, PartialEq)]
pub enum Patch {
    /// A tensor-product patch.
    Tensor(TensorPatch),
    /// A triangular patch.
    Triangle(TrianglePatch),
}

/// A validated surface.
#[derive(Debug, Clone, PartialEq)]
pub struct Surface {
    /// The patches, validated.
    pub patches: Vec<Patch>,
    /// Present when the document gives `grid` (all patches are then tensor-product patches).
    pub grid: Option<PatchGrid>,
}

/// Surface criteria (the surfaces chapters 4-6).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SurfaceCriterionName {
    /// Minimum-energy twist weights, closed form (ch. 4).
    Twist,
    /// Σ over the corners of ‖Xuu‖² + 2‖Xuv‖² + ‖Xvv‖² (ch. 5.2).
    Plate,
    /// The same sum at boundary parameter points (ch. 5.3, (5.8)).
    PlateBoundary,
    /// Triangles: Σ over corners and the three edge directions of α‖D²X‖² + β‖D³X‖² (ch. 6, (6.1)).
    Stiffness,
}

impl SurfaceCriterionName {
    /// The name the document uses.
    pub fn as_str(&self) -> &'static str {
        match self {
            SurfaceCriterionName::Twist => "twist",
            SurfaceCriterionName::Plate => "plate",
            SurfaceCriterionName::PlateBoundary => "plate-boundary",
            SurfaceCriterionName::Stiffness => "stiffness",
        }
    }
}

/// The `fairing` object of a surface.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SurfaceFairingSpec {
    /// Which criterion.
    pub criterion: SurfaceCriterionName,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    /// α of the triangle stiffness (6.1) (default 0.8).
    pub alpha: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    /// β of the triangle stiffness (6.1) (default 0.2).
    pub beta: Option<f64>,
    /// `plate-boundary`: boundary parameter points [u, v] (default the midpoints of the four boundary curves).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub at: Option<Vec<[f64; 2]>>,
    /// Weights held: [i, j] for tensor patches, [i, j, k] for triangles.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fixed: Option<Vec<Vec<usize>>>,
    /// Bounds on the free weights (default [`super::fairing::DEFAULT_WEIGHT_BOUNDS`]; not used by `twist`, a
    /// closed form).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub weight_bounds: Option<super::fairing::WeightBoundsSetting>,
}

impl SurfaceFairingSpec {
    /// The criterion with its defaults.
    pub fn new(criterion: SurfaceCriterionName) -> Self {
        SurfaceFairingSpec { criterion, alpha: None, beta: None, at: None, fixed: None, weight_bounds: None }
    }
    /// The bounds on the free weights as (lo, hi): the spec's, the default when it has none, `None` for
    /// `"none"`.
    pub fn weight_bounds(&self) -> Option<(f64, f64)> {
        self.weight_bounds.map_or(Some(super::fairing::DEFAULT_WEIGHT_BOUNDS), |b| b.range())
    }
    /// α, or its default.
    pub fn alpha(&self) -> f64 {
        self.alpha.unwrap_or(0.8)
    }
    /// β, or its default.
    pub fn beta(&self) -> f64 {
        self.beta.unwrap_or(0.2)
    }
    /// The boundary points of `plate-boundary`.
    pub fn at(&self) -> Vec<[f64; 2]> {
        self.at.clone().unwrap_or_else(|| vec![[0.5, 0.0], [1.0, 0.5], [0.5, 1.0], [0.0, 0.5]])
    }
    /// The fixed weight indices ([i, j] or [i, j, k]; default none).
    pub fn fixed(&self) -> &[Vec<usize>] {
        self.fixed.as_deref().unwrap_or(&[])
    }
}

impl SurfaceDoc {
    /// Validate into patches (and the grid); `path` names the surface in errors.
    pub fn to_surface(&self, path: &ElementPath) -> Result<Surface> {
        self.to_trim(path)?;
        if let Some(b) = self.to_bspline(path)? {
            return bspline_patches(&b, self, path);
        }
        if self.patches.is_empty() {
            return Err(CoreError::Invalid { path: path.field("patches"), reason: "no patches".into() });
        }
        let patches =
            self.patches.iter().enumerate().map(|(k, p)| p.to_patch(&path.patch(k))).collect::<Result<Vec<_>>>()?;
        let grid = match self.grid {
            None => None,
            Some([rows, cols]) => {
                let tensors = patches
                    .iter()
                    .enumerate()
                    .map(|(k, p)| match p {
                        Patch::Tensor(t) => Ok(t.clone()),
                        Patch::Triangle(_) => Err(CoreError::Invalid {
                            path: path.patch(k),
                            reason: "a grid holds tensor-product patches only".into(),
                        }),
                    })
                    .collect::<Result<Vec<_>>>()?;
                Some(PatchGrid::new(rows, cols, tensors, path)?)
            }
        };
        if let Some(f) = &self.fairing {
            f.validate(&path.field("fairing"), &patches)?;
        }
        Ok(Surface { patches, grid })
    }
}

impl SurfaceDoc {
    /// The surface's B-spline, validated, or `None` for a surface of patches; `path` names the surface.
    pub fn to_bspline(&self, path: &ElementPath) -> Result<Option<BSplineSurface>> {
        let Some(b) = &self.bspline else { return Ok(None) };
        if !self.patches.is_empty() || self.grid.is_some() {
            return Err(CoreError::Invalid {
                path: path.clone(),
                reason: "a surface has either \"patches\" (and a \"grid\") or a \"bspline\", not both".into(),
            });
        }
        b.to_surface(&path.field("bspline")).map(Some)
    }
}

/// A B-spline surface as its exact patches (a grid of them where there are several), its fairing checked
/// against its net.
fn bspline_patches(b: &BSplineSurface, doc: &SurfaceDoc, path: &ElementPath) -> Result<Surface> {
    if let Some(f) = &doc.fairing {
        let at = path.field("fairing");
        if f.criterion != SurfaceCriterionName::Plate {
            return Err(CoreError::Invalid {
                path: at.field("criterion"),
                reason: format!(
                    "a B-spline surface is faired by \"plate\" (at the corners of every knot span); \"{}\" applies \
                     to patches",
                    f.criterion.as_str()
                ),
            });
        }
        let [nu, nv] = b.counts();
        if let Some(k) = f.fixed().iter().find(|k| k.len() != 2 || k[0] >= nu || k[1] >= nv) {
            return Err(CoreError::Invalid {
                path: at.field("fixed"),
                reason: format!("weight index {k:?} does not exist in the {nu} × {nv} net"),
            });
        }
    }
    let (rows, cols, tensors) = b.to_patches()?;
    let grid = if tensors.len() > 1 { Some(PatchGrid::new(rows, cols, tensors.clone(), path)?) } else { None };
    Ok(Surface { patches: tensors.into_iter().map(Patch::Tensor).collect(), grid })
}

impl PatchDoc {
    /// Validate one patch.
    pub fn to_patch(&self, path: &ElementPath) -> Result<Patch> {
        match self {
            PatchDoc::Tensor { points, weights } => {
                // A well-shaped net (every row as long as the first, at least 2 × 2, weights alike) is read
                // straight into the flat arrays a patch keeps (a grid is validated on every edit); any other
                // goes through `TensorPatch::named`, whose messages say what is wrong with the shape.
                let n1 = points.first().map_or(0, |r| r.len());
                let shaped = points.len() >= 2
                    && n1 >= 2
                    && weights.len() == points.len()
                    && points.iter().zip(weights).all(|(r, w)| r.len() == n1 && w.len() == n1);
                if shaped {
                    let mut flat = Vec::with_capacity(points.len() * n1);
                    for (i, row) in points.iter().enumerate() {
                        for (j, p) in row.iter().enumerate() {
                            flat.push(point3_at(p, || path.point(i).index(j))?);
                        }
                    }
                    let w = weights.iter().flatten().copied().collect();
                    let (m, n) = (points.len() - 1, n1 - 1);
                    return Ok(Patch::Tensor(TensorPatch::from_flat(m, n, flat, w, [[0.0, 1.0], [0.0, 1.0]], path)?));
                }
                let rows = points
                    .iter()
                    .enumerate()
                    .map(|(i, row)| {
                        row.iter()
                            .enumerate()
                            .map(|(j, p)| point3_at(p, || path.point(i).index(j)))
                            .collect::<Result<Vec<_>>>()
                    })
                    .collect::<Result<Vec<_>>>()?;
                Ok(Patch::Tensor(TensorPatch::named(rows, weights.clone(), path)?))
            }
            PatchDoc::Triangle { degree, points, weights } => {
                let pts = points
                    .iter()
                    .enumerate()
                    .map(|(k, p)| point3_at(p, || path.point(k)))
                    .collect::<Result<Vec<_>>>()?;
                Ok(Patch::Triangle(TrianglePatch::named(*degree, pts, weights.clone(), path)?))
            }
        }
    }

    /// How many weights the patch has.
    pub fn weight_count(&self) -> usize {
        match self {
            PatchDoc::Tensor { weights, .. } => weights.iter().map(Vec::len).sum(),
            PatchDoc::Triangle { weights, .. } => weights.len(),
        }
    }

    /// Replace the weights (tensor: row-major; triangle: document order). Lengths must match.
    pub fn set_weights(&mut self, flat: &[f64]) {
        match self {
            PatchDoc::Tensor { weights, .. } => {
                let n1 = weights.first().map_or(0, |r| r.len());
                for (i, row) in weights.iter_mut().enumerate() {
                    row.copy_from_slice(&flat[i * n1..(i + 1) * n1]);
                }
            }
            PatchDoc::Triangle { weights, .. } => weights.copy_from_slice(flat),
        }
    }
}

impl SurfaceFairingSpec {
    /// Check the settings against the criterion and the patches.
    pub fn validate(&self, path: &ElementPath, patches: &[Patch]) -> Result<()> {
        let bad = |field: ElementPath, reason: String| CoreError::Invalid { path: field, reason };
        let f = |name: &'static str| path.field(name);
        let name = self.criterion.as_str();
        for (field, v) in [("alpha", self.alpha), ("beta", self.beta)] {
            if let Some(v) = v {
                if !(v.is_finite() && v >= 0.0) {
                    return Err(bad(f(field), format!("must be finite and ≥ 0, got {v}")));
                }
            }
        }
        let triangles = self.criterion == SurfaceCriterionName::Stiffness;
        if !triangles && (self.alpha.is_some() || self.beta.is_some()) {
            let field = if self.alpha.is_some() { "alpha" } else { "beta" };
            return Err(bad(f(field), format!("criterion \"{name}\" has no α, β")));
        }
        if triangles && self.alpha() + self.beta() <= 0.0 {
            return Err(bad(f("alpha"), "α + β must be > 0".into()));
        }
        if self.at.is_some() && self.criterion != SurfaceCriterionName::PlateBoundary {
            return Err(bad(f("at"), format!("criterion \"{name}\" has no evaluation points")));
        }
        for (k, [u, v]) in self.at().iter().enumerate() {
            let on_boundary = *u == 0.0 || *u == 1.0 || *v == 0.0 || *v == 1.0;
            if !((0.0..=1.0).contains(u) && (0.0..=1.0).contains(v) && on_boundary) {
                return Err(bad(path.entry("at", k), format!("[{u}, {v}] is not a boundary point of [0, 1]²")));
            }
        }
        if let Some(b) = &self.weight_bounds {
            b.check().map_err(|reason| bad(f("weight_bounds"), reason))?;
            if b.range().is_some() && self.criterion == SurfaceCriterionName::Twist {
                return Err(bad(f("weight_bounds"), "\"twist\" is a closed form with no bounds".into()));
            }
        }
        if self.criterion == SurfaceCriterionName::Twist && self.fixed.is_some() {
            return Err(bad(f("fixed"), "\"twist\" is a closed form with no fixed weights".into()));
        }
        for (k, p) in patches.iter().enumerate() {
            match (p, triangles) {
                (Patch::Tensor(_), true) => {
                    return Err(bad(
                        f("criterion"),
                        format!("\"stiffness\" is the triangle criterion; patch {k} is tensor-product"),
                    ))
                }
                (Patch::Triangle(_), false) => {
                    return Err(bad(
                        f("criterion"),
                        format!("\"{name}\" is a tensor-product criterion; patch {k} is a triangle"),
                    ))
                }
                _ => {}
            }
            for ix in self.fixed() {
                let ok = match p {
                    Patch::Tensor(t) => ix.len() == 2 && ix[0] <= t.degree().0 && ix[1] <= t.degree().1,
                    Patch::Triangle(t) => ix.len() == 3 && ix.iter().sum::<usize>() == t.degree(),
                };
                if !ok {
                    return Err(bad(f("fixed"), format!("{ix:?} is not a weight index of patch {k}")));
                }
            }
        }
        Ok(())
    }
}
