//! Tessellation of patches for the 3-D view and the OBJ export: a grid of samples per patch (tensor:
//! (n+1)² on the (u, v) square; triangle: (n+1)(n+2)/2 on the barycentric triangle) with the position, the
//! library's unit normal and every colour-map value at each vertex. The density n adapts to the control net
//! (the polynomial flatness bound n ≥ √(d(d−1)·max‖Δ²b‖ / (8·tol)) per direction, with tol a fraction of
//! the net's size) unless the caller fixes it (at least 12, so colour maps stay smooth on flat patches). Patches of a grid use one n, and the vertices of shared
//! boundaries are copied from the first patch to the second, so the mesh has no cracks.

use ratbez_core::document::{Patch, Surface, SurfaceCriterionName, SurfaceFairingSpec};
use ratbez_core::patch::{Partials, SurfaceGeometry, TensorPatch, TrianglePatch};
use ratbez_core::DVec3;

/// The colour maps.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ColourMap {
    /// Gaussian curvature K.
    Gaussian,
    /// Mean curvature H.
    Mean,
    /// κ1² + κ2².
    CurvatureSq,
    /// The strain-energy density (κ1² + κ2²)√g.
    StrainDensity,
    /// The active criterion's density.
    Criterion,
    /// Zebra stripes: the reflection of parallel light bars (see [`zebra`]).
    Zebra,
}

/// Light bars of the zebra map across the half turn of reflected directions (a dark and a light band each).
pub const ZEBRA_STRIPES: f64 = 6.0;

/// The zebra value at a unit normal n: the surface is seen from far along +z (the view direction
/// e = −z), the light comes from infinitely long bars parallel to the x axis, and the reflected direction
/// r = e − 2(e·n)n meets them at the angle φ = atan2(r_y, −r_z) about the x axis; the value is φ/π ∈
/// [−1, 1], with ZEBRA_STRIPES light bars over that range. Reflection lines depend on the normal
/// only, so a kink in them shows a G1 break, a kink in their direction a G2 one.
pub fn zebra(n: DVec3) -> f64 {
    let e = -DVec3::Z;
    let r = e - 2.0 * e.dot(n) * n;
    r.y.atan2(-r.z) / std::f64::consts::PI
}

impl ColourMap {
    /// Every map, in the order the panel lists them.
    pub const ALL: [ColourMap; 6] = [
        ColourMap::Gaussian,
        ColourMap::Mean,
        ColourMap::CurvatureSq,
        ColourMap::StrainDensity,
        ColourMap::Criterion,
        ColourMap::Zebra,
    ];

    pub fn label(&self) -> &'static str {
        match self {
            ColourMap::Gaussian => "Gaussian K",
            ColourMap::Mean => "mean H",
            ColourMap::CurvatureSq => "κ1² + κ2²",
            ColourMap::StrainDensity => "strain energy (κ1²+κ2²)√g",
            ColourMap::Criterion => "criterion density",
            ColourMap::Zebra => "zebra (reflection lines)",
        }
    }

    fn index(self) -> usize {
        self as usize
    }
}

/// The per-vertex values of every map (so switching the map needs no re-tessellation).
pub type Values = [f64; 6];

/// One patch tessellated.
#[derive(Debug, Clone, PartialEq)]
pub struct PatchMesh {
    /// Samples per side.
    pub n: usize,
    pub positions: Vec<DVec3>,
    pub normals: Vec<DVec3>,
    pub values: Vec<Values>,
    /// The (u, v) of each vertex (barycentric (u, v) for triangles, w = 1 − u − v).
    pub params: Vec<[f64; 2]>,
    pub triangles: Vec<[u32; 3]>,
}

impl PatchMesh {
    pub fn value(&self, k: usize, map: ColourMap) -> f64 {
        self.values[k][map.index()]
    }

    /// The mesh of a surface whose outward side is against its parametrisation (`reversed` in the
    /// document): normals −(Xu × Xv)/‖Xu × Xv‖, so the offsets, hairs and zebra stripes are on the outward
    /// side, the mean curvature changes sign (the Gaussian one and the energies stay).
    pub fn reversed(mut self) -> Self {
        for (n, v) in self.normals.iter_mut().zip(&mut self.values) {
            *n = -*n;
            v[ColourMap::Mean.index()] = -v[ColourMap::Mean.index()];
            v[ColourMap::Zebra.index()] = zebra(*n);
        }
        self
    }
}

/// The criterion density at a point: the plate integrand ‖Xuu‖² + 2‖Xuv‖² + ‖Xvv‖² (the summand of the
/// plate and twist criteria), and for the triangle stiffness α(‖Xuu‖²+2‖Xuv‖²+‖Xvv‖²) +
/// β(‖Xuuu‖²+3‖Xuuv‖²+3‖Xuvv‖²+‖Xvvv‖²).
fn criterion_density(d: &Partials, spec: &SurfaceFairingSpec) -> f64 {
    let l = |a: usize, b: usize| d.d[a][b].length_squared();
    let second = l(2, 0) + 2.0 * l(1, 1) + l(0, 2);
    match spec.criterion {
        SurfaceCriterionName::Stiffness => {
            spec.alpha() * second + spec.beta() * (l(3, 0) + 3.0 * l(2, 1) + 3.0 * l(1, 2) + l(0, 3))
        }
        _ => second,
    }
}

fn vertex(d: &Partials, spec: &SurfaceFairingSpec) -> (DVec3, DVec3, Values) {
    let g = SurfaceGeometry::from_partials(d.point(), d.du(), d.dv(), d.duu(), d.duv(), d.dvv());
    let values =
        [g.gaussian, g.mean, g.curvature_sum_sq(), g.strain_density(), criterion_density(d, spec), zebra(g.normal)];
    (g.point, g.normal, values)
}

/// The adaptive sample count of a tensor patch (see the module comment), within [12, 64].
pub fn tensor_samples(t: &TensorPatch) -> usize {
    let (m, n) = t.degree();
    let b = |i: usize, j: usize| t.point(i, j);
    let size = {
        let (lo, hi) = t
            .points()
            .iter()
            .fold((DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)), |(l, h), p| (l.min(*p), h.max(*p)));
        (hi - lo).max_element().max(1e-12)
    };
    let tol = 2e-3 * size;
    let mut need: f64 = 1.0;
    for i in 0..=m {
        for j in 0..=n {
            if i + 2 <= m {
                let dd = (b(i + 2, j) - 2.0 * b(i + 1, j) + b(i, j)).length();
                need = need.max(((m * (m - 1)) as f64 * dd / (8.0 * tol)).sqrt());
            }
            if j + 2 <= n {
                let dd = (b(i, j + 2) - 2.0 * b(i, j + 1) + b(i, j)).length();
                need = need.max(((n * (n - 1)) as f64 * dd / (8.0 * tol)).sqrt());
            }
        }
    }
    (need.ceil() as usize).clamp(12, 64)
}

/// A tensor patch on an n × n grid.
pub fn tensor_mesh(t: &TensorPatch, n: usize, spec: &SurfaceFairingSpec) -> PatchMesh {
    let n = n.max(1);
    // Third derivatives only where the criterion density needs them.
    let order = if spec.criterion == SurfaceCriterionName::Stiffness { 3 } else { 2 };
    let mut m = PatchMesh { n, positions: vec![], normals: vec![], values: vec![], params: vec![], triangles: vec![] };
    for i in 0..=n {
        for j in 0..=n {
            let (s, u) = (i as f64 / n as f64, j as f64 / n as f64);
            let (p, nn, v) = vertex(&t.partials_to(s, u, order), spec);
            m.positions.push(p);
            m.normals.push(nn);
            m.values.push(v);
            m.params.push([s, u]);
        }
    }
    let id = |i: usize, j: usize| (i * (n + 1) + j) as u32;
    for i in 0..n {
        for j in 0..n {
            m.triangles.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            m.triangles.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    m
}

/// A triangular patch on the barycentric grid of n steps per side.
pub fn triangle_mesh(t: &TrianglePatch, n: usize, spec: &SurfaceFairingSpec) -> PatchMesh {
    let n = n.max(1);
    let mut m = PatchMesh { n, positions: vec![], normals: vec![], values: vec![], params: vec![], triangles: vec![] };
    let mut row_start = Vec::new();
    for i in 0..=n {
        row_start.push(m.positions.len() as u32);
        for j in 0..=n - i {
            let (u, v) = (i as f64 / n as f64, j as f64 / n as f64);
            let (p, nn, val) = vertex(&t.partials([u, v, (1.0 - u - v).max(0.0)]), spec);
            m.positions.push(p);
            m.normals.push(nn);
            m.values.push(val);
            m.params.push([u, v]);
        }
    }
    for i in 0..n {
        for j in 0..n - i {
            let (a, b, c) = (row_start[i] + j as u32, row_start[i] + j as u32 + 1, row_start[i + 1] + j as u32);
            m.triangles.push([a, c, b]);
            if j + 1 < n - i {
                m.triangles.push([b, c, row_start[i + 1] + j as u32 + 1]);
            }
        }
    }
    m
}

/// Every patch of a surface; `fixed_n` overrides the adaptive density.
pub fn surface_meshes(surface: &Surface, spec: Option<&SurfaceFairingSpec>, fixed_n: Option<usize>) -> Vec<PatchMesh> {
    let specs: Vec<SurfaceFairingSpec> =
        surface.patches.iter().map(|p| spec.cloned().unwrap_or_else(|| ratbez_opt::surface::default_spec(p))).collect();
    let grid_n = surface
        .grid
        .as_ref()
        .map(|g| fixed_n.unwrap_or_else(|| g.patches().iter().map(tensor_samples).max().unwrap_or(8)));
    let mut meshes: Vec<PatchMesh> = surface
        .patches
        .iter()
        .zip(&specs)
        .map(|(p, sp)| match p {
            Patch::Tensor(t) => tensor_mesh(t, grid_n.or(fixed_n).unwrap_or_else(|| tensor_samples(t)), sp),
            Patch::Triangle(t) => triangle_mesh(t, fixed_n.unwrap_or(24), sp),
        })
        .collect();
    if let Some(g) = &surface.grid {
        stitch(&mut meshes, g.cols(), &g.neighbours());
    }
    meshes
}

/// Copy the shared boundary vertices of grid neighbours from the first patch to the second (row-major
/// patches; `along_u` neighbours share the first's u = 1 edge with the second's u = 0 edge).
pub fn stitch(meshes: &mut [PatchMesh], _cols: usize, neighbours: &[(usize, usize, bool)]) {
    for &(a, b, along_u) in neighbours {
        let n = meshes[a].n;
        if meshes[b].n != n {
            continue;
        }
        let row = n + 1;
        for k in 0..=n {
            let (from, to) = if along_u { (n * row + k, k) } else { (k * row + n, k * row) };
            let p = meshes[a].positions[from];
            meshes[b].positions[to] = p;
        }
    }
}
