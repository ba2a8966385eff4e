//! `ratbez eval FILE --at T1,T2,...` (and `--at-u`, `--at-uv`, `--at-bary`).

use ratbez_core::ElementPath;
use std::path::Path;

use ratbez_core::bspline::BSplineCurve;
use ratbez_core::curve::CompositeCurve;
use ratbez_core::curve::RationalBezier;
use ratbez_core::document::{curve_path, read_document, surface_path, Document, PatchDoc};
use ratbez_core::limits::show;
use ratbez_core::DVec3;
use serde::Serialize;

use super::{parse_list, parse_tuples, to_json, Failure, Output};
use ratbez_core::document::Patch;
use ratbez_core::patch::{SurfaceGeometry, TensorPatch, TrianglePatch};

#[derive(Serialize)]
struct Report {
    curves: Vec<CurveReport>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    surfaces: Vec<SurfaceReport>,
}

#[derive(Serialize)]
struct SurfaceReport {
    name: String,
    patches: Vec<PatchReport>,
}

#[derive(Serialize)]
struct PatchReport {
    samples: Vec<serde_json::Value>,
}

fn opt(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

/// The differential geometry of a patch as its surface's outward side sees it: a reversed surface's normal
/// is −(Xu × Xv)/‖Xu × Xv‖, so its second fundamental form and mean curvature change sign and its principal
/// curvatures are −k2 ≥ −k1 (with their directions); the Gaussian curvature stays.
fn oriented(mut g: SurfaceGeometry, reversed: bool) -> SurfaceGeometry {
    if reversed {
        g.normal = -g.normal;
        (g.h11, g.h12, g.h22) = (-g.h11, -g.h12, -g.h22);
        g.mean = -g.mean;
        (g.k1, g.k2) = (-g.k2, -g.k1);
        (g.dir1, g.dir2) = (g.dir2, g.dir1);
    }
    g
}

fn tensor_sample(
    p: &TensorPatch,
    (u, v): (f64, f64),
    reversed: bool,
    what: &ElementPath,
) -> Result<serde_json::Value, Failure> {
    let d = p.partials(u, v);
    let g = oriented(p.geometry(u, v), reversed);
    finite_vectors(
        &[
            ("the point", d.point().to_array()),
            ("du", d.du().to_array()),
            ("dv", d.dv().to_array()),
            ("duu", d.duu().to_array()),
            ("duv", d.duv().to_array()),
            ("dvv", d.dvv().to_array()),
        ],
        &format!("(u, v) = ({}, {})", show(u), show(v)),
        what,
    )?;
    Ok(serde_json::json!({
        "uv": [u, v], "point": d.point().to_array(), "du": d.du().to_array(), "dv": d.dv().to_array(),
        "duu": d.duu().to_array(), "duv": d.duv().to_array(), "dvv": d.dvv().to_array(),
        "normal": g.normal.is_finite().then(|| g.normal.to_array()),
        "gaussian": opt(g.gaussian), "mean": opt(g.mean), "k1": opt(g.k1), "k2": opt(g.k2),
    }))
}

fn triangle_sample(
    p: &TrianglePatch,
    x: [f64; 3],
    reversed: bool,
    what: &ElementPath,
) -> Result<serde_json::Value, Failure> {
    let g = oriented(p.geometry(x), reversed);
    let at = format!("(u, v, w) = ({}, {}, {})", show(x[0]), show(x[1]), show(x[2]));
    finite_vectors(&[("the point", g.point.to_array())], &at, what)?;
    Ok(serde_json::json!({
        "bary": x, "point": g.point.to_array(), "normal": g.normal.is_finite().then(|| g.normal.to_array()),
        "gaussian": opt(g.gaussian), "mean": opt(g.mean),
    }))
}

#[derive(Serialize)]
struct CurveReport {
    name: String,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    segments: Vec<SegmentReport>,
    /// `--at-u`: the curve at its own parameters.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    at_u: Vec<Sample>,
}

#[derive(Serialize)]
struct SegmentReport {
    samples: Vec<Sample>,
}

/// One sample; curvature and torsion are `null` where they are undefined (X' = 0, resp. X'×X'' = 0).
#[derive(Serialize)]
struct Sample {
    /// The local Bézier parameter (`--at`).
    #[serde(skip_serializing_if = "Option::is_none")]
    t: Option<f64>,
    /// The curve's own parameter (`--at-u`).
    #[serde(skip_serializing_if = "Option::is_none")]
    u: Option<f64>,
    point: [f64; 3],
    d1: [f64; 3],
    d2: [f64; 3],
    d3: [f64; 3],
    curvature: Option<f64>,
    torsion: Option<f64>,
}

fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

/// Most samples one `eval` writes (elements × parameters), about 300 MB of JSON.
pub const MAX_SAMPLES: usize = 1_000_000;

/// Points and derivatives must be numbers: an overflow is an error naming the element, never a `null`.
fn finite_vectors(values: &[(&str, [f64; 3])], at: &str, what: &ElementPath) -> Result<(), Failure> {
    for (name, v) in values {
        if !v.iter().all(|x| x.is_finite()) {
            return Err(Failure::Error(format!(
                "{what}: {name} at {at} is not representable in f64 (it overflows for these points, weights \
                 and interval)"
            )));
        }
    }
    Ok(())
}

/// The sample of X, X', X'', X''' (`d`) at `at` (in words).
fn sample_of(d: [DVec3; 4], at: &str, what: &ElementPath) -> Result<Sample, Failure> {
    finite_vectors(
        &[("the point", d[0].to_array()), ("d1", d[1].to_array()), ("d2", d[2].to_array()), ("d3", d[3].to_array())],
        at,
        what,
    )?;
    let c = d[1].cross(d[2]);
    let speed = d[1].length();
    let curvature = finite(c.length() / (speed * speed * speed));
    let torsion = if c.length_squared() > 0.0 { finite(c.dot(d[3]) / c.length_squared()) } else { None };
    Ok(Sample {
        t: None,
        u: None,
        point: d[0].to_array(),
        d1: d[1].to_array(),
        d2: d[2].to_array(),
        d3: d[3].to_array(),
        curvature,
        torsion,
    })
}

fn sample(seg: &RationalBezier, t: f64, what: &ElementPath) -> Result<Sample, Failure> {
    Ok(Sample { t: Some(t), ..sample_of(seg.eval_d3_u(t), &format!("t = {}", show(t)), what)? })
}

/// A curve as `--at-u` evaluates it.
enum WholeCurve {
    BSpline(BSplineCurve),
    Composite(CompositeCurve),
}

impl WholeCurve {
    fn domain(&self) -> [f64; 2] {
        match self {
            WholeCurve::BSpline(b) => b.domain(),
            WholeCurve::Composite(c) => c.domain(),
        }
    }

    fn d3(&self, u: f64) -> Result<[DVec3; 4], Failure> {
        Ok(match self {
            WholeCurve::BSpline(b) => {
                let d = b.derivatives_at(u, 3);
                [d[0], d[1], d[2], d[3]]
            }
            WholeCurve::Composite(c) => c.d3(u)?,
        })
    }
}

/// The curve `i` of `doc` at its own parameters `us`: a B-spline's knot domain (at a knot, the span that
/// starts there), a composite curve's segment intervals. A parameter outside the domain is an error.
fn samples_at_u(doc: &Document, i: usize, us: &[f64]) -> Result<Vec<Sample>, Failure> {
    if us.is_empty() {
        return Ok(Vec::new());
    }
    let what = curve_path(i, &doc.curves[i]);
    let curve = match doc.curves[i].to_bspline(&what)? {
        Some(b) => WholeCurve::BSpline(b),
        None => WholeCurve::Composite(doc.composite(i)?),
    };
    let [lo, hi] = curve.domain();
    us.iter()
        .map(|&u| {
            if !(lo..=hi).contains(&u) {
                let (u, lo, hi) = (show(u), show(lo), show(hi));
                return Err(Failure::Error(format!("{what}: --at-u {u} is outside the curve's domain [{lo}, {hi}]")));
            }
            Ok(Sample { u: Some(u), ..sample_of(curve.d3(u)?, &format!("u = {}", show(u)), &what)? })
        })
        .collect()
}

/// The parameters of every flag, checked.
struct Parameters {
    ts: Vec<f64>,
    us: Vec<f64>,
    uvs: Vec<Vec<f64>>,
    barys: Vec<Vec<f64>>,
}

impl Parameters {
    fn read(flags: &EvalFlags<'_>) -> Result<Parameters, Failure> {
        let ts = flags.at.map(|a| parse_list(a, "--at")).transpose()?.unwrap_or_default();
        if let Some(t) = ts.iter().find(|t| !(0.0..=1.0).contains(*t)) {
            return Err(Failure::Error(format!(
                "--at: {} is outside [0, 1] (t is the local Bézier parameter)",
                show(*t)
            )));
        }
        let us = flags.at_u.map(|a| parse_list(a, "--at-u")).transpose()?.unwrap_or_default();
        let uvs = flags.at_uv.map(|a| parse_tuples(a, 2, "--at-uv")).transpose()?.unwrap_or_default();
        if let Some(p) = uvs.iter().find(|p| !p.iter().all(|x| (0.0..=1.0).contains(x))) {
            return Err(Failure::Error(format!("--at-uv: {}:{} is outside [0, 1]²", show(p[0]), show(p[1]))));
        }
        let barys = flags.at_bary.map(|a| parse_tuples(a, 3, "--at-bary")).transpose()?.unwrap_or_default();
        if let Some(p) = barys.iter().find(|p| p.iter().any(|x| *x < 0.0) || (p.iter().sum::<f64>() - 1.0).abs() > 1e-9)
        {
            return Err(Failure::Error(format!(
                "--at-bary: {}:{}:{} is not barycentric (≥ 0, sum 1)",
                show(p[0]),
                show(p[1]),
                show(p[2])
            )));
        }
        Ok(Parameters { ts, us, uvs, barys })
    }
}

/// The flags of `ratbez eval`, as given.
pub(crate) struct EvalFlags<'a> {
    pub at: Option<&'a str>,
    pub at_u: Option<&'a str>,
    pub at_uv: Option<&'a str>,
    pub at_bary: Option<&'a str>,
}

fn curve_reports(doc: &Document, ts: &[f64], us: &[f64]) -> Result<Vec<CurveReport>, Failure> {
    let mut curves = Vec::new();
    for i in 0..doc.curves.len() {
        let path = curve_path(i, &doc.curves[i]);
        let segments = if ts.is_empty() {
            Vec::new()
        } else {
            let c = doc.composite(i)?;
            // Long curves on the thread pool (`--jobs`), in order: the output is the same for every count.
            ratbez_core::parallel::in_order(c.segments().len(), |j| {
                let (s, what) = (&c.segments()[j], path.segment(j));
                Ok::<_, Failure>(SegmentReport {
                    samples: ts.iter().map(|&t| sample(s, t, &what)).collect::<Result<_, Failure>>()?,
                })
            })?
        };
        let at_u = samples_at_u(doc, i, us)?;
        curves.push(CurveReport { name: doc.curves[i].name.clone(), segments, at_u });
    }
    Ok(curves)
}

pub(crate) fn run(file: &Path, flags: EvalFlags<'_>) -> Result<Output, Failure> {
    if flags.at.is_none() && flags.at_u.is_none() && flags.at_uv.is_none() && flags.at_bary.is_none() {
        return Err(Failure::Error(
            "eval needs --at or --at-u (curves), --at-uv (tensor patches) or --at-bary (triangles)".into(),
        ));
    }
    let Parameters { ts, us, uvs, barys } = Parameters::read(&flags)?;
    let doc = read_document(file)?;
    let segments = segment_count(&doc);
    let (tensors, triangles) = patch_counts(&doc);
    let file_name = file.display();
    // A flag with nothing to evaluate is said on stderr; if no flag has anything, that is an error.
    let mut warnings = Vec::new();
    let mut useful = false;
    for (given, count, flag, kind) in [
        (flags.at.is_some(), segments, "--at", "curve segments"),
        (flags.at_u.is_some(), doc.curves.len(), "--at-u", "curves"),
        (flags.at_uv.is_some(), tensors, "--at-uv", "tensor-product patches"),
        (flags.at_bary.is_some(), triangles, "--at-bary", "triangular patches"),
    ] {
        if given && count == 0 {
            warnings.push(format!("{flag}: {file_name} has no {kind} to evaluate"));
        }
        useful |= given && count > 0;
    }
    if !useful {
        return Err(Failure::Error(warnings.join("; ")));
    }
    let total = segments.saturating_mul(ts.len())
        + doc.curves.len().saturating_mul(us.len())
        + tensors.saturating_mul(uvs.len())
        + triangles.saturating_mul(barys.len());
    if total > MAX_SAMPLES {
        return Err(Failure::Error(format!(
            "{file_name}: {total} samples requested (elements × parameters); at most {MAX_SAMPLES} are written"
        )));
    }
    let curves = curve_reports(&doc, &ts, &us)?;
    let surfaces = surface_reports(&doc, &uvs, &barys)?;
    Ok(Output { stdout: to_json(&Report { curves, surfaces }), warnings })
}

fn surface_reports(doc: &Document, uvs: &[Vec<f64>], barys: &[Vec<f64>]) -> Result<Vec<SurfaceReport>, Failure> {
    let mut surfaces = Vec::new();
    for i in 0..doc.surfaces.len() {
        let s = doc.surface(i)?;
        let path = surface_path(i, &doc.surfaces[i]);
        let reversed = doc.surfaces[i].reversed;
        let patches = s
            .patches
            .iter()
            .enumerate()
            .map(|(k, p)| {
                let what = path.patch(k);
                Ok(PatchReport {
                    samples: match p {
                        Patch::Tensor(t) => uvs
                            .iter()
                            .map(|uv| tensor_sample(t, (uv[0], uv[1]), reversed, &what))
                            .collect::<Result<_, Failure>>()?,
                        Patch::Triangle(t) => barys
                            .iter()
                            .map(|b| triangle_sample(t, [b[0], b[1], b[2]], reversed, &what))
                            .collect::<Result<_, Failure>>()?,
                    },
                })
            })
            .collect::<Result<_, Failure>>()?;
        surfaces.push(SurfaceReport { name: doc.surfaces[i].name.clone(), patches });
    }
    Ok(surfaces)
}

/// The curve segments of `doc`: a B-spline curve is evaluated span by span (its exact Bézier segments), at
/// the same local parameters.
fn segment_count(doc: &ratbez_core::document::Document) -> usize {
    doc.curves.iter().map(|c| c.bspline.as_ref().map_or(c.segments.len(), |b| b.span_count())).sum()
}

/// The tensor and triangular patches of `doc`: a B-spline surface is evaluated patch by patch (its exact
/// Bézier patches).
fn patch_counts(doc: &ratbez_core::document::Document) -> (usize, usize) {
    let listed = |tensor: bool| {
        doc.surfaces.iter().flat_map(|s| &s.patches).filter(|p| matches!(p, PatchDoc::Tensor { .. }) == tensor).count()
    };
    let nets: usize = doc.surfaces.iter().filter_map(|s| s.bspline.as_ref()).map(net_patch_count).sum();
    (listed(true) + nets, listed(false))
}

/// The Bézier patches of a B-spline surface: the non-empty span pairs, before validation.
fn net_patch_count(b: &ratbez_core::document::BSplineSurfaceDoc) -> usize {
    let spans =
        |p: usize, n: usize, k: &[f64]| k.get(p..=n).map_or(0, |k| k.windows(2).filter(|w| w[1] > w[0]).count());
    let (nu, nv) = (b.points.len(), b.points.first().map_or(0, Vec::len));
    spans(b.degree[0], nu, &b.knots_u) * spans(b.degree[1], nv, &b.knots_v)
}
