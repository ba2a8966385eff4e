//! The 3-D view's state and the data it draws: per-patch meshes recomputed only for patches whose document
//! entry changed, colour maps with their range, and the OBJ export of the tessellated surface with the
//! mapped value as a vertex colour.

use std::fmt::Write as _;

use ratbez_core::document::{Patch, PatchDoc, SurfaceFairingSpec, TrimDoc};
use ratbez_core::trim::Region;
use ratbez_core::{DVec2, DVec3};

use super::camera::Camera;
use super::commands::{SurfacePointId, SurfaceRefair};
use super::mesh::{tensor_mesh, tensor_samples, triangle_mesh, ColourMap, PatchMesh};
use crate::session::Session;

/// The 3-D view's settings and state.
#[derive(Debug, Clone)]
pub struct SurfaceView {
    pub camera: Option<Camera>,
    pub map: ColourMap,
    /// A fixed colour range; `None`: from the values (2nd to 98th percentile).
    pub range: Option<[f64; 2]>,
    pub offset: bool,
    pub offset_scale: f64,
    pub hairs: bool,
    pub hair_scale: f64,
    pub net: bool,
    pub ghost: bool,
    pub ground: bool,
    /// Samples per patch side; `None`: adaptive.
    pub samples: Option<usize>,
    pub active: usize,
    /// Re-fair while dragging.
    pub live: bool,
    pub last: SurfaceRefair,
    pub cache: MeshCache,
    pub hover: Option<SurfacePointId>,
    pub selected: Option<SurfacePointId>,
    /// The surface selected as a whole.
    pub selected_surface: Option<usize>,
    /// Draw the surfaces on the CPU even when a wgpu device is there (sorted triangles, no depth buffer).
    pub cpu_surface: bool,
    /// The colour range the last frame used (the legend shows it).
    pub shown_range: Option<[f64; 2]>,
}

impl Default for SurfaceView {
    fn default() -> Self {
        SurfaceView {
            camera: None,
            map: ColourMap::StrainDensity,
            range: None,
            offset: false,
            offset_scale: 0.05,
            hairs: false,
            hair_scale: 0.1,
            net: true,
            ghost: false,
            ground: true,
            samples: None,
            active: 0,
            live: true,
            last: SurfaceRefair::default(),
            cache: MeshCache::default(),
            hover: None,
            selected: None,
            selected_surface: None,
            shown_range: None,
            cpu_surface: false,
        }
    }
}

/// What a patch's mesh was made from: its entry, the surface's fairing, the samples, `reversed`, and a
/// fingerprint of the surface's trim.
type Key = (PatchDoc, Option<SurfaceFairingSpec>, usize, bool, u64);

/// A fingerprint of a trim (its points and weights), so that a changed trim re-tessellates; 0 for none.
fn trim_key(trim: Option<&TrimDoc>) -> u64 {
    use std::hash::{Hash, Hasher};
    let Some(t) = trim else { return 0 };
    let mut h = std::collections::hash_map::DefaultHasher::new();
    for c in t.loops.iter().flatten() {
        for s in &c.segments {
            s.points.iter().flatten().chain(&s.weights).for_each(|x| x.to_bits().hash(&mut h));
        }
        if let Some(b) = &c.bspline {
            b.points.iter().flatten().chain(&b.weights).chain(&b.knots).for_each(|x| x.to_bits().hash(&mut h));
        }
    }
    h.finish() | 1
}

/// The mesh without the triangles whose centre is outside the trim's region (patch `k` of a grid of
/// `cols` columns sits at [c, c + 1] × [r, r + 1] of the trim's (u, v)): the face as the file bounds it,
/// to the mesh's resolution.
fn trimmed(mut m: PatchMesh, region: &Region, k: usize, cols: usize) -> PatchMesh {
    let (r, c) = ((k / cols) as f64, (k % cols) as f64);
    m.triangles.retain(|t| {
        let [s, u] = t.iter().fold([0.0, 0.0], |a, &i| {
            let p = m.params[i as usize];
            [a[0] + p[0] / 3.0, a[1] + p[1] / 3.0]
        });
        region.contains(DVec2::new(c + s, r + u))
    });
    m
}

/// Meshes per surface and patch, with what they were made from.
#[derive(Debug, Clone, Default)]
pub struct MeshCache {
    keys: Vec<Vec<Option<Key>>>,
    meshes: Vec<Vec<PatchMesh>>,
    /// Patches tessellated by the last [`MeshCache::update`] (benchmarks and tests).
    pub retessellated: usize,
}

impl MeshCache {
    /// Bring surface `i`'s meshes up to date, tessellating only the patches that changed; shared grid
    /// boundaries are stitched (identical vertices). `None` (and no meshes) if the surface does not validate.
    pub fn update(&mut self, session: &Session, i: usize, samples: Option<usize>) -> Option<&[PatchMesh]> {
        let doc = session.doc.document();
        let count = doc.surfaces.len();
        self.keys.resize_with(count, Vec::new);
        self.meshes.resize_with(count, Vec::new);
        self.keys.truncate(count);
        self.meshes.truncate(count);
        self.retessellated = 0;
        let sd = doc.surfaces.get(i)?;
        let Some(surface) = session.geometry().surface(i) else {
            self.keys[i].clear();
            self.meshes[i].clear();
            return None;
        };
        let grid_n = surface
            .grid
            .as_ref()
            .map(|g| samples.unwrap_or_else(|| g.patches().iter().map(tensor_samples).max().unwrap_or(8)));
        let count = surface.patches.len();
        self.keys[i].resize_with(count, || None);
        self.keys[i].truncate(count);
        let (keys, meshes) = (&mut self.keys[i], &mut self.meshes[i]);
        meshes.truncate(count);
        let tk = trim_key(sd.trim.as_ref());
        let path = ratbez_core::document::surface_path(i, sd);
        // Flattened only when a patch is tessellated anew (a trim that does not validate shows the whole).
        let mut region: Option<Option<Region>> = None;
        let cols = surface.grid.as_ref().map_or(1, |g| g.cols());
        for (k, (p, pd)) in surface.patches.iter().zip(&sd.patches).enumerate() {
            let n = match p {
                Patch::Tensor(t) => grid_n.or(samples).unwrap_or_else(|| tensor_samples(t)),
                Patch::Triangle(_) => samples.unwrap_or(24),
            };
            let fresh = keys[k]
                .as_ref()
                .is_some_and(|(d, f, m, r, t)| d == pd && *f == sd.fairing && *m == n && *r == sd.reversed && *t == tk);
            if fresh && k < meshes.len() {
                continue;
            }
            let spec = sd.fairing.clone().unwrap_or_else(|| ratbez_opt::surface::default_spec(p));
            let m = match p {
                Patch::Tensor(t) => tensor_mesh(t, n, &spec),
                Patch::Triangle(t) => triangle_mesh(t, n, &spec),
            };
            let m = if sd.reversed { m.reversed() } else { m };
            let region = region.get_or_insert_with(|| sd.to_trim(&path).ok().flatten().map(|t| t.region()));
            let m = match (region, p) {
                (Some(r), Patch::Tensor(_)) => trimmed(m, r, k, cols),
                _ => m,
            };
            self.retessellated += 1;
            keys[k] = Some((pd.clone(), sd.fairing.clone(), n, sd.reversed, tk));
            if k < meshes.len() {
                meshes[k] = m;
            } else {
                meshes.push(m);
            }
        }
        if let Some(g) = &surface.grid {
            super::mesh::stitch(meshes, g.cols(), &g.neighbours());
        }
        Some(&self.meshes[i])
    }

    /// Every surface's meshes as last updated.
    pub fn all(&self) -> impl Iterator<Item = &PatchMesh> {
        self.meshes.iter().flatten()
    }

    /// Surface `i`'s meshes as last updated.
    pub fn of(&self, i: usize) -> &[PatchMesh] {
        self.meshes.get(i).map_or(&[], |m| m.as_slice())
    }
}

/// Whether a map is signed (drawn with a diverging palette symmetric about 0).
pub fn signed(map: ColourMap) -> bool {
    matches!(map, ColourMap::Gaussian | ColourMap::Mean)
}

/// The range of a map over some meshes: the 2nd to 98th percentile (symmetric about 0 for signed maps).
pub fn auto_range<'a>(meshes: impl IntoIterator<Item = &'a PatchMesh>, map: ColourMap) -> [f64; 2] {
    // At most ~2¹⁴ values, every k-th vertex: the percentiles of a large mesh need no more.
    let all: Vec<&PatchMesh> = meshes.into_iter().collect();
    let count: usize = all.iter().map(|m| m.positions.len()).sum();
    let stride = count.div_ceil(1 << 14).max(1);
    let mut v: Vec<f64> = all
        .iter()
        .flat_map(|m| (0..m.positions.len()).map(move |k| m.value(k, map)))
        .step_by(stride)
        .filter(|x| x.is_finite())
        .collect();
    if v.is_empty() {
        return [0.0, 1.0];
    }
    // Two selections, O(n): sorting 10⁵ values every frame would cost milliseconds.
    let mut at = |q: f64| {
        let k = ((v.len() - 1) as f64 * q).round() as usize;
        *v.select_nth_unstable_by(k, |a, b| a.total_cmp(b)).1
    };
    let (lo, hi) = (at(0.02), at(0.98));
    if signed(map) {
        let m = lo.abs().max(hi.abs()).max(1e-300);
        [-m, m]
    } else if hi > lo {
        [lo, hi]
    } else {
        [lo, lo + 1.0]
    }
}

/// The colour of `value` under `map`: dark and light bands for the zebra map, else [`colour`].
pub fn map_colour(map: ColourMap, value: f64, range: [f64; 2]) -> [f64; 3] {
    if map != ColourMap::Zebra {
        return colour(value, range, signed(map));
    }
    if !value.is_finite() {
        return [0.5, 0.5, 0.5];
    }
    // A smooth band profile: the colours are interpolated across each triangle, and hard bands would
    // show the tessellation as steps along every stripe.
    let g = 0.5 - 0.5 * (std::f64::consts::PI * super::mesh::ZEBRA_STRIPES * (value + 1.0)).cos();
    let g = 0.06 + 0.9 * g;
    [g, g, g]
}

pub use crate::render::palette::{colour, to_rgba};

/// The meshes as an OBJ file: per vertex the position and the mapped colour (`v x y z r g b`), the normal,
/// one group per patch.
pub fn obj(meshes: &[&PatchMesh], map: ColourMap, range: [f64; 2]) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# ratbez surface: colour = {} in [{}, {}]", map.label(), range[0], range[1]);
    let mut base = 1usize;
    for (k, m) in meshes.iter().enumerate() {
        let _ = writeln!(s, "g patch{k}");
        for (i, p) in m.positions.iter().enumerate() {
            let c = map_colour(map, m.value(i, map), range);
            let _ = writeln!(s, "v {} {} {} {:.4} {:.4} {:.4}", p.x, p.y, p.z, c[0], c[1], c[2]);
        }
        for n in &m.normals {
            let n = if n.is_finite() { *n } else { DVec3::Z };
            let _ = writeln!(s, "vn {} {} {}", n.x, n.y, n.z);
        }
        for t in &m.triangles {
            let [a, b, c] = t.map(|i| i as usize + base);
            let _ = writeln!(s, "f {a}//{a} {b}//{b} {c}//{c}");
        }
        base += m.positions.len();
    }
    s
}
