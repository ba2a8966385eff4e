//! `ratbez eval FILE --at T1,T2,...`.

use std::path::Path;

use ratbez_core::curve::RationalBezier;
use ratbez_core::document::read_document;
use serde::Serialize;

use super::{parse_list, to_json, Failure};

#[derive(Serialize)]
struct Report {
    curves: Vec<CurveReport>,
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

pub(crate) fn run(file: &Path, at: &str) -> Result<String, Failure> {
    let ts = parse_list(at, "--at")?;
    if let Some(t) = ts.iter().find(|t| !(0.0..=1.0).contains(*t)) {
        return Err(Failure::Error(format!("--at: {t} is outside [0, 1] (t is the local Bézier parameter)")));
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
    Ok(to_json(&Report { curves }))
}
