//! `ratbez eval FILE --at T1,T2,...`.

use std::path::Path;

use ratbez_core::curve::RationalBezier;
use ratbez_core::document::read_document;
use serde::Serialize;

use super::{parse_list, parse_tuples, to_json, Failure};
use ratbez_core::document::Patch;
use ratbez_core::patch::{TensorPatch, TrianglePatch};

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

fn tensor_sample(p: &TensorPatch, u: f64, v: f64) -> serde_json::Value {
    let d = p.partials(u, v);
    let g = p.geometry(u, v);
    serde_json::json!({
        "uv": [u, v], "point": d.point().to_array(), "du": d.du().to_array(), "dv": d.dv().to_array(),
        "duu": d.duu().to_array(), "duv": d.duv().to_array(), "dvv": d.dvv().to_array(),
        "normal": g.normal.is_finite().then(|| g.normal.to_array()),
        "gaussian": opt(g.gaussian), "mean": opt(g.mean), "k1": opt(g.k1), "k2": opt(g.k2),
    })
}

fn triangle_sample(p: &TrianglePatch, x: [f64; 3]) -> serde_json::Value {
    let g = p.geometry(x);
    serde_json::json!({
        "bary": x, "point": g.point.to_array(), "normal": g.normal.is_finite().then(|| g.normal.to_array()),
        "gaussian": opt(g.gaussian), "mean": opt(g.mean),
    })
}

#[derive(Serialize)]
struct CurveReport {
    name: String,
    segments: Vec<SegmentReport>,
}

#[derive(Serialize)]
struct SegmentReport {
    samples: Vec<Sample>,
}

/// One sample; curvature and torsion are `null` where they are undefined (X' = 0, resp. X'×X'' = 0).
#[derive(Serialize)]
struct Sample {
    t: f64,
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

fn sample(seg: &RationalBezier, t: f64) -> Sample {
    let d = seg.eval_d3_u(t);
    let c = d[1].cross(d[2]);
    let speed = d[1].length();
    let curvature = finite(c.length() / (speed * speed * speed));
    let torsion = if c.length_squared() > 0.0 { finite(c.dot(d[3]) / c.length_squared()) } else { None };
    Sample {
        t,
        point: d[0].to_array(),
        d1: d[1].to_array(),
        d2: d[2].to_array(),
        d3: d[3].to_array(),
        curvature,
        torsion,
    }
}

pub(crate) fn run(
    file: &Path,
    at: Option<&str>,
    at_uv: Option<&str>,
    at_bary: Option<&str>,
) -> Result<String, Failure> {
    if at.is_none() && at_uv.is_none() && at_bary.is_none() {
        return Err(Failure::Error(
            "eval needs --at (curves), --at-uv (tensor patches) or --at-bary (triangles)".into(),
        ));
    }
    let ts = at.map(|a| parse_list(a, "--at")).transpose()?.unwrap_or_default();
    if let Some(t) = ts.iter().find(|t| !(0.0..=1.0).contains(*t)) {
        return Err(Failure::Error(format!("--at: {t} is outside [0, 1] (t is the local Bézier parameter)")));
    }
    let uvs = at_uv.map(|a| parse_tuples(a, 2, "--at-uv")).transpose()?.unwrap_or_default();
    if let Some(p) = uvs.iter().find(|p| !p.iter().all(|x| (0.0..=1.0).contains(x))) {
        return Err(Failure::Error(format!("--at-uv: {}:{} is outside [0, 1]²", p[0], p[1])));
    }
    let barys = at_bary.map(|a| parse_tuples(a, 3, "--at-bary")).transpose()?.unwrap_or_default();
    if let Some(p) = barys.iter().find(|p| p.iter().any(|x| *x < 0.0) || (p.iter().sum::<f64>() - 1.0).abs() > 1e-9) {
        return Err(Failure::Error(format!("--at-bary: {}:{}:{} is not barycentric (≥ 0, sum 1)", p[0], p[1], p[2])));
    }
    let doc = read_document(file)?;
    let mut curves = Vec::new();
    for i in 0..doc.curves.len() {
        let c = doc.composite(i)?;
        let segments = c
            .segments()
            .iter()
            .map(|s| SegmentReport { samples: ts.iter().map(|&t| sample(s, t)).collect() })
            .collect();
        curves.push(CurveReport { name: doc.curves[i].name.clone(), segments });
    }
    let mut surfaces = Vec::new();
    for i in 0..doc.surfaces.len() {
        let s = doc.surface(i)?;
        let patches = s
            .patches
            .iter()
            .map(|p| PatchReport {
                samples: match p {
                    Patch::Tensor(t) => uvs.iter().map(|uv| tensor_sample(t, uv[0], uv[1])).collect(),
                    Patch::Triangle(t) => barys.iter().map(|b| triangle_sample(t, [b[0], b[1], b[2]])).collect(),
                },
            })
            .collect();
        surfaces.push(SurfaceReport { name: doc.surfaces[i].name.clone(), patches });
    }
    Ok(to_json(&Report { curves, surfaces }))
}
