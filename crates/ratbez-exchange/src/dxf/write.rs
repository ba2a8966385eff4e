//! DXF export (R2000, with the `dxf` crate): each curve as one SPLINE (rational flag when its weights
//! differ, closed flag when its ends meet), on a layer named after the curve; $INSUNITS millimetres.
//! DXF has no B-spline surface entity (only ACIS solids): surfaces are not written, and the export says so.
//!
//! The `dxf` crate writes reals with 12 decimals. The SPLINE's knots, weights and control points are
//! written again afterwards as the shortest decimals that read back to the same f64 (`{:?}`), so a curve
//! survives the round trip bit for bit; every replaced value is checked against the crate's to 1e-11.

use dxf::entities::{Entity, EntityType, Spline};
use dxf::enums::{AcadVersion, Units};
use dxf::tables::Layer;
use dxf::{Drawing, Point};
use ratbez_core::document::Document;

use crate::error::{ExchangeError, Result};
use crate::export::curve_nurbs;
use crate::nurbs::NurbsCurve;

/// A layer name DXF accepts: without < > / \ " : ; ? * | = ` and control characters, at most 255.
pub fn layer_name(name: &str, i: usize) -> String {
    let s: String =
        name.chars().map(|c| if "<>/\\\":;?*|=`".contains(c) || c.is_control() { '_' } else { c }).take(255).collect();
    let s = s.trim().to_string();
    if s.is_empty() {
        format!("curve {i}")
    } else {
        s
    }
}

/// The document's curves as a DXF drawing, and the names of the surfaces it cannot hold.
pub fn write_dxf(doc: &Document) -> Result<(String, Vec<String>)> {
    let mut d = Drawing::new();
    d.header.version = AcadVersion::R2000;
    d.header.default_drawing_units = Units::Millimeters;
    let mut exact: Vec<Vec<f64>> = Vec::new();
    for (i, c) in doc.curves.iter().enumerate() {
        let n = curve_nurbs(doc, i)?;
        // The curve's own layer where it has one (read from a DXF file), else a layer named after it.
        let layer = layer_name(c.layer.as_deref().unwrap_or(&c.name), i);
        if !d.layers().any(|l| l.name == layer) {
            d.add_layer(Layer { name: layer.clone(), ..Default::default() });
        }
        let rational = n.weights.iter().any(|&w| w != n.weights[0]);
        let closed = c.closed;
        let planar = planar_normal(&n);
        let mut s = Spline {
            degree_of_curve: n.degree as i32,
            flags: i32::from(closed) | if rational { 4 } else { 0 } | if planar.is_some() { 8 } else { 0 },
            knot_values: n.knots.clone(),
            weight_values: if rational { n.weights.clone() } else { Vec::new() },
            control_points: n.poles.iter().map(|p| Point::new(p.x, p.y, p.z)).collect(),
            ..Default::default()
        };
        if let Some(v) = planar {
            s.normal = dxf::Vector::new(v.x, v.y, v.z);
        }
        let mut e = Entity::new(EntityType::Spline(s));
        e.common.layer = layer;
        d.add_entity(e);
        exact.push(spline_values(&n, rational));
    }
    let mut bytes = Vec::new();
    d.save(&mut bytes).map_err(|e| ExchangeError::export("the DXF drawing", e.to_string()))?;
    let text = String::from_utf8(bytes).map_err(|e| ExchangeError::export("the DXF drawing", e.to_string()))?;
    let skipped =
        doc.surfaces.iter().map(|s| format!("surface {:?}: DXF has no B-spline surface entity", s.name)).collect();
    Ok((with_table_handles(&exact_reals(&text, &exact)?)?, skipped))
}

/// The unit normal of a planar curve's control polygon (all poles in one plane), if it is planar.
fn planar_normal(n: &NurbsCurve) -> Option<glam::DVec3> {
    let p0 = n.poles[0];
    let size = n.poles.iter().map(|p| p.distance(p0)).fold(0.0, f64::max);
    let a = n.poles.iter().map(|p| *p - p0).find(|v| v.length() > 1e-9 * size)?;
    let normal =
        n.poles.iter().map(|p| a.cross(*p - p0)).max_by(|x, y| x.length().total_cmp(&y.length()))?.try_normalize()?;
    n.poles.iter().all(|p| (*p - p0).dot(normal).abs() <= 1e-12 * size.max(1e-300)).then_some(normal)
}

/// The values a SPLINE writes in the order it writes them: knots (40), weights (41), then x, y, z (10,
/// 20, 30) of each control point.
fn spline_values(n: &NurbsCurve, rational: bool) -> Vec<f64> {
    let mut v = n.knots.clone();
    if rational {
        v.extend(&n.weights);
    }
    v.extend(n.poles.iter().flat_map(|p| [p.x, p.y, p.z]));
    v
}

/// Replace the SPLINEs' 40/41/10/20/30 values by their exact decimals (module notes).
fn exact_reals(text: &str, splines: &[Vec<f64>]) -> Result<String> {
    let lines: Vec<&str> = text.lines().collect();
    let mut out = String::with_capacity(text.len() + text.len() / 4);
    let mut k = 0;
    let mut which: Option<(usize, usize)> = None;
    let mut next = 0;
    let mut in_entities = false;
    while k + 1 < lines.len() {
        let (code, value) = (lines[k].trim(), lines[k + 1]);
        let mut value = value.to_string();
        if code == "2" && value.trim() == "ENTITIES" {
            in_entities = true;
        }
        if code == "0" {
            which = (in_entities && value.trim() == "SPLINE").then(|| {
                next += 1;
                (next - 1, 0)
            });
            if value.trim() == "ENDSEC" {
                in_entities = false;
            }
        } else if let Some((s, pos)) = which.as_mut() {
            if matches!(code, "40" | "41" | "10" | "20" | "30") {
                let want = splines.get(*s).and_then(|v| v.get(*pos)).copied();
                let got: Option<f64> = value.trim().parse().ok();
                match (want, got) {
                    (Some(w), Some(g)) if (w - g).abs() <= 1e-11 * w.abs().max(1.0) => value = format!("{w:?}"),
                    _ => {
                        return Err(ExchangeError::export(
                            "the DXF drawing",
                            format!("SPLINE {s}: value {} is not the curve's {want:?}", value.trim()),
                        ))
                    }
                }
                *pos += 1;
            }
        }
        out.push_str(lines[k]);
        out.push_str("\r\n");
        out.push_str(&value);
        out.push_str("\r\n");
        k += 2;
    }
    for l in &lines[k..] {
        out.push_str(l);
        out.push_str("\r\n");
    }
    Ok(out)
}

/// `text` with a handle (group 5) and an owner (group 330, the drawing) on every symbol table's `TABLE`
/// header, numbered from the header's `$HANDSEED`, which is moved past them. The DXF writer leaves table
/// headers without handles, which AutoCAD's format requires from R13 on: ezdxf's audit repairs them on
/// every file it reads.
fn with_table_handles(text: &str) -> Result<String> {
    let lines: Vec<&str> = text.lines().collect();
    let bad = |reason: &str| ExchangeError::export("the DXF drawing", reason.to_string());
    let seed_at = lines.iter().position(|l| l.trim() == "$HANDSEED").ok_or_else(|| bad("no $HANDSEED"))?;
    let seed = lines.get(seed_at + 2).and_then(|v| u64::from_str_radix(v.trim(), 16).ok());
    let mut next = seed.ok_or_else(|| bad("$HANDSEED is not a hexadecimal handle"))?;
    let mut out = String::with_capacity(text.len() + 1024);
    let mut k = 0;
    while k < lines.len() {
        let header = k + 2 < lines.len()
            && lines[k].trim() == "0"
            && lines[k + 1].trim() == "TABLE"
            && lines[k + 2].trim() == "2";
        // A header that has its handle already (a writer that sets it) is left as it is.
        let has_handle = lines.get(k + 4).is_some_and(|l| l.trim() == "5");
        if header && k + 3 < lines.len() && !has_handle {
            for line in &lines[k..k + 4] {
                out.push_str(line);
                out.push_str("\r\n");
            }
            out.push_str(&format!("  5\r\n{next:X}\r\n330\r\n0\r\n"));
            next += 1;
            k += 4;
            continue;
        }
        out.push_str(lines[k]);
        out.push_str("\r\n");
        k += 1;
    }
    let seed_line = format!("{next:X}");
    // The seed's value line, rewritten (its position is the same in `out`: insertions come after the header).
    let mut fixed: Vec<&str> = out.lines().collect();
    fixed[seed_at + 2] = &seed_line;
    Ok(fixed.join("\r\n") + "\r\n")
}
