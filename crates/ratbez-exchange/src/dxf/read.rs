//! DXF import with the `dxf` crate: SPLINE (rational or not, any degree), LINE, ARC, CIRCLE, ELLIPSE,
//! LWPOLYLINE and 2-D POLYLINE with bulges (exact circular arcs). Arcs, circles and polylines lie in their
//! entity's object coordinate system (the arbitrary axis algorithm of the DXF reference on the extrusion
//! direction). A curve's name is its layer's (numbered when a layer holds several), and it keeps its layer.
//! Coordinates go to millimetres by $INSUNITS (unitless drawings are taken as millimetres).

use std::collections::HashMap;
use std::f64::consts::TAU;

use dxf::entities::{Entity, EntityType};
use dxf::enums::Units;
use dxf::{Drawing, Point, Vector};
use glam::{DAffine3, DVec3};
use ratbez_core::curve::RationalBezier;
use ratbez_core::document::Document;

use crate::build::{Builder, ImportReport};
use crate::error::{ExchangeError, Result};
use crate::nurbs::{ccw_end, line, Ellipse, NurbsCurve};
use crate::pieces::chain;

fn p3(p: &Point) -> DVec3 {
    DVec3::new(p.x, p.y, p.z)
}

fn v3(v: &Vector) -> DVec3 {
    DVec3::new(v.x, v.y, v.z)
}

/// The object coordinate system of extrusion direction `n`: (x axis, y axis, n) by the arbitrary axis
/// algorithm (DXF reference, "Arbitrary Axis Algorithm").
pub fn ocs(n: DVec3) -> Option<(DVec3, DVec3, DVec3)> {
    let n = n.try_normalize()?;
    let ax = if n.x.abs() < 1.0 / 64.0 && n.y.abs() < 1.0 / 64.0 { DVec3::Y.cross(n) } else { DVec3::Z.cross(n) }
        .normalize();
    Some((ax, n.cross(ax), n))
}

/// Millimetres per drawing unit.
fn unit(u: Units) -> (f64, &'static str) {
    match u {
        Units::Inches => (25.4, "inch"),
        Units::Feet => (304.8, "foot"),
        Units::Miles => (1_609_344.0, "mile"),
        Units::Centimeters => (10.0, "centimetre"),
        Units::Meters => (1000.0, "metre"),
        Units::Kilometers => (1e6, "kilometre"),
        Units::Microinches => (2.54e-5, "microinch"),
        Units::Mils => (0.0254, "mil"),
        Units::Yards => (914.4, "yard"),
        Units::Angstroms => (1e-7, "angstrom"),
        Units::Nanometers => (1e-6, "nanometre"),
        Units::Microns => (1e-3, "micron"),
        Units::Decimeters => (100.0, "decimetre"),
        _ => (1.0, "millimetre"),
    }
}

/// The entity's DXF type name (`LWPOLYLINE`, `INSERT`, `DIMENSION`), as the `dxf` crate's entity kinds
/// map to them (its EntitiesSpec). A match rather than the kind's `Debug` name: that would build every entity
/// type's `Debug` into the web page.
fn kind(e: &Entity) -> &'static str {
    // Every kind of this version is listed; the last arm is for the kinds a later `dxf` may add.
    #[allow(unreachable_patterns)]
    match &e.specific {
        EntityType::Face3D(_) => "3DFACE",
        EntityType::Solid3D(_) => "3DSOLID",
        EntityType::ProxyEntity(_) => "ACAD_PROXY_ENTITY",
        EntityType::Arc(_) => "ARC",
        EntityType::ArcAlignedText(_) => "ARCALIGNEDTEXT",
        EntityType::AttributeDefinition(_) => "ATTDEF",
        EntityType::Attribute(_) => "ATTRIB",
        EntityType::Body(_) => "BODY",
        EntityType::Circle(_) => "CIRCLE",
        EntityType::RotatedDimension(_) => "DIMENSION",
        EntityType::RadialDimension(_) => "DIMENSION",
        EntityType::DiameterDimension(_) => "DIMENSION",
        EntityType::AngularThreePointDimension(_) => "DIMENSION",
        EntityType::OrdinateDimension(_) => "DIMENSION",
        EntityType::Ellipse(_) => "ELLIPSE",
        EntityType::Helix(_) => "HELIX",
        EntityType::Image(_) => "IMAGE",
        EntityType::Insert(_) => "INSERT",
        EntityType::Leader(_) => "LEADER",
        EntityType::Light(_) => "LIGHT",
        EntityType::Line(_) => "LINE",
        EntityType::LwPolyline(_) => "LWPOLYLINE",
        EntityType::MLine(_) => "MLINE",
        EntityType::MText(_) => "MTEXT",
        EntityType::OleFrame(_) => "OLEFRAME",
        EntityType::Ole2Frame(_) => "OLE2FRAME",
        EntityType::ModelPoint(_) => "POINT",
        EntityType::Polyline(_) => "POLYLINE",
        EntityType::Ray(_) => "RAY",
        EntityType::Region(_) => "REGION",
        EntityType::RText(_) => "RTEXT",
        EntityType::Section(_) => "SECTION",
        EntityType::Seqend(_) => "SEQEND",
        EntityType::Shape(_) => "SHAPE",
        EntityType::Solid(_) => "SOLID",
        EntityType::Spline(_) => "SPLINE",
        EntityType::Text(_) => "TEXT",
        EntityType::Tolerance(_) => "TOLERANCE",
        EntityType::Trace(_) => "TRACE",
        EntityType::DgnUnderlay(_) => "DGNUNDERLAY",
        EntityType::DwfUnderlay(_) => "DWFUNDERLAY",
        EntityType::PdfUnderlay(_) => "PDFUNDERLAY",
        EntityType::Vertex(_) => "VERTEX",
        EntityType::Wipeout(_) => "WIPEOUT",
        EntityType::XLine(_) => "XLINE",
        _ => "entity",
    }
}

/// The entity as DXF names it, with its handle.
fn label(e: &Entity) -> String {
    format!("DXF {} (handle {:X})", kind(e), e.common.handle.0)
}

/// The entities of the ENTITIES section of a text DXF by type, counted from the text itself: the types the
/// `dxf` crate leaves out when it loads a file (HATCH, MESH, ACAD_TABLE, MULTILEADER, VIEWPORT, …) are there
/// too. Sub-entities (a polyline's VERTEX, an insert's ATTRIB, SEQEND) are not counted.
fn entity_types_in_text(text: &str) -> HashMap<String, usize> {
    let mut counts = HashMap::new();
    let mut lines = text.lines().map(str::trim);
    let mut in_entities = false;
    while let (Some(code), Some(value)) = (lines.next(), lines.next()) {
        match (code, value) {
            ("2", "ENTITIES") => in_entities = true,
            ("0", "ENDSEC") if in_entities => break,
            ("0", kind) if in_entities && !matches!(kind, "VERTEX" | "ATTRIB" | "SEQEND") => {
                *counts.entry(kind.to_string()).or_insert(0) += 1;
            }
            _ => {}
        }
    }
    counts
}

/// Entities of the text that the loaded drawing does not hold, named in `skipped` by type and count.
fn skip_unloaded(text: &str, drawing: &Drawing, b: &mut Builder) {
    let mut loaded: HashMap<String, usize> = HashMap::new();
    for e in drawing.entities() {
        *loaded.entry(kind(e).to_string()).or_insert(0) += 1;
    }
    let mut missing: Vec<(String, usize)> = entity_types_in_text(text)
        .into_iter()
        .filter_map(|(kind, n)| {
            n.checked_sub(loaded.get(&kind).copied().unwrap_or(0)).filter(|m| *m > 0).map(|m| (kind, m))
        })
        .collect();
    missing.sort();
    for (kind, n) in missing {
        b.skip(format!("DXF {kind} × {n}"), "an entity type the DXF reader does not load (no curves read from it)");
    }
}

/// Why an entity gives no curve.
enum NoCurve {
    /// Not a curve at all (text, hatches, …).
    NotACurve,
    /// A curve ratbez cannot represent exactly.
    Unsupported(&'static str),
}

/// A SPLINE given by control points as its B-spline, unscaled (`None` for any other entity).
fn spline_nurbs(e: &Entity) -> Option<NurbsCurve> {
    let EntityType::Spline(s) = &e.specific else { return None };
    if s.control_points.is_empty() {
        return None;
    }
    let n = s.control_points.len();
    Some(NurbsCurve {
        degree: s.degree_of_curve.max(0) as usize,
        knots: s.knot_values.clone(),
        poles: s.control_points.iter().map(p3).collect(),
        weights: if s.weight_values.is_empty() { vec![1.0; n] } else { s.weight_values.clone() },
    })
}

/// The segments of one curve entity, unscaled.
fn curve(e: &Entity) -> std::result::Result<Result<Vec<RationalBezier>>, NoCurve> {
    let what = label(e);
    let bad = |r: &str| Ok(Err(ExchangeError::entity(&what, r)));
    Ok(match &e.specific {
        EntityType::Spline(s) => {
            if s.control_points.is_empty() {
                return Err(NoCurve::Unsupported("a SPLINE given by fit points only: its curve depends on the fitting method (ratbez reads control points)"));
            }
            spline_nurbs(e).expect("a SPLINE with control points").to_segments(&what)
        }
        // Degenerate entities (stray points drawn as lines or circles) are skipped by name, not fatal.
        EntityType::Line(l) if l.p1 == l.p2 => return Err(NoCurve::Unsupported("a line of zero length")),
        EntityType::Arc(a) if a.radius.is_nan() || a.radius <= 0.0 => {
            return Err(NoCurve::Unsupported("an arc of radius ≤ 0"))
        }
        EntityType::Circle(c) if c.radius.is_nan() || c.radius <= 0.0 => {
            return Err(NoCurve::Unsupported("a circle of radius ≤ 0"))
        }
        EntityType::Line(l) => line(p3(&l.p1), p3(&l.p2), [0.0, 1.0], &what).map(|s| vec![s]),
        EntityType::Arc(a) => {
            arc(&what, p3(&a.center), a.radius, v3(&a.normal), a.start_angle.to_radians(), a.end_angle.to_radians())
        }
        EntityType::Circle(c) => arc(&what, p3(&c.center), c.radius, v3(&c.normal), 0.0, TAU),
        EntityType::Ellipse(el) => {
            let major = v3(&el.major_axis);
            let a = major.length();
            let n = v3(&el.normal).try_normalize();
            let (Some(x), Some(n)) = (major.try_normalize(), n) else {
                return bad("an ellipse with a zero axis or normal");
            };
            let ellipse = Ellipse { center: p3(&el.center), x, y: n.cross(x), a, b: a * el.minor_axis_ratio };
            let t0 = el.start_parameter;
            ellipse.arc(t0, ccw_end(t0, el.end_parameter), &what)
        }
        EntityType::LwPolyline(p) => {
            let pts: Vec<(DVec3, f64)> = p.vertices.iter().map(|v| (DVec3::new(v.x, v.y, 0.0), v.bulge)).collect();
            bulged(&what, &pts, p.flags & 1 == 1, v3(&p.extrusion_direction))
        }
        EntityType::Polyline(p) => {
            if p.flags & (16 | 64) != 0 {
                return Err(NoCurve::Unsupported("a polygon or polyface mesh, not a curve"));
            }
            let pts: Vec<(DVec3, f64)> = p.vertices().map(|v| (p3(&v.location), v.bulge)).collect();
            if p.flags & 8 != 0 {
                // A 3-D polyline: world coordinates, no bulges.
                let pts: Vec<(DVec3, f64)> = pts.into_iter().map(|(q, _)| (q, 0.0)).collect();
                bulged(&what, &pts, p.flags & 1 == 1, DVec3::Z)
            } else {
                bulged(&what, &pts, p.flags & 1 == 1, v3(&p.normal))
            }
        }
        _ => return Err(NoCurve::NotACurve),
    })
}

/// A circular arc of the OCS of `normal`, counter-clockwise from `a0` to `a1`.
fn arc(what: &str, center: DVec3, r: f64, normal: DVec3, a0: f64, a1: f64) -> Result<Vec<RationalBezier>> {
    let (x, y, z) = ocs(normal).ok_or_else(|| ExchangeError::entity(what, "an extrusion direction of length 0"))?;
    let c = x * center.x + y * center.y + z * center.z;
    Ellipse { center: c, x, y, a: r, b: r }.arc(a0, ccw_end(a0, a1), what)
}

/// A polyline with bulges in the OCS of `normal`: a bulge b ≠ 0 makes the piece to the next vertex the
/// circular arc of included angle 4·atan(b) (counter-clockwise for b > 0), exactly; its centre lies at
/// distance d·(1 − b²)/(4b) from the chord's midpoint along the chord's left normal (chord length d).
fn bulged(what: &str, pts: &[(DVec3, f64)], closed: bool, normal: DVec3) -> Result<Vec<RationalBezier>> {
    let (x, y, z) = ocs(normal).ok_or_else(|| ExchangeError::entity(what, "an extrusion direction of length 0"))?;
    let world = |p: DVec3| x * p.x + y * p.y + z * p.z;
    let n = pts.len();
    let pieces = if closed { n } else { n.saturating_sub(1) };
    let mut parts = Vec::new();
    for i in 0..pieces {
        let (a, b) = (pts[i], pts[(i + 1) % n]);
        if a.0 == b.0 {
            continue;
        }
        if a.1 == 0.0 {
            parts.push(vec![line(world(a.0), world(b.0), [0.0, 1.0], what)?]);
            continue;
        }
        let chord = b.0 - a.0;
        let d = chord.truncate().length();
        let left = DVec3::new(-chord.y, chord.x, 0.0) / d;
        let mid = (a.0 + b.0) * 0.5;
        let center = mid + left * (d * (1.0 - a.1 * a.1) / (4.0 * a.1));
        let r = (a.0 - center).truncate().length();
        let sweep = 4.0 * a.1.atan();
        let a0 = (a.0.y - center.y).atan2(a.0.x - center.x);
        let el = Ellipse { center: world(center), x, y, a: r, b: r };
        let segs = if sweep > 0.0 {
            el.arc(a0, a0 + sweep, what)?
        } else {
            crate::pieces::reversed(&el.arc(a0 + sweep, a0, what)?)
        };
        parts.push(segs);
    }
    chain(parts).ok_or_else(|| ExchangeError::entity(what, "a polyline of fewer than 2 distinct vertices"))
}

/// An ASCII DXF whose HEADER keeps only $ACADVER and $INSUNITS, the variables the import uses; every
/// other header pair becomes a 999 comment pair, so line numbers stay those of the file. The `dxf` crate
/// panics on some out-of-range header values (dates past chrono's range, found by the fuzzer), and
/// nothing else of the header matters for the geometry.
fn reduced_header(text: &str) -> String {
    let lines: Vec<&str> = text.lines().collect();
    let trimmed = |k: usize| lines.get(k).map(|l| l.trim());
    let mut out: Vec<&str> = Vec::with_capacity(lines.len());
    let (mut k, mut in_header, mut keeping) = (0, false, false);
    while k + 1 < lines.len() {
        let (code, value) = (trimmed(k), trimmed(k + 1));
        if code == Some("0")
            && value == Some("SECTION")
            && trimmed(k + 2) == Some("2")
            && trimmed(k + 3) == Some("HEADER")
        {
            out.extend(&lines[k..k + 4]);
            (k, in_header) = (k + 4, true);
            continue;
        }
        if in_header && code == Some("0") {
            in_header = false;
        }
        if in_header {
            if code == Some("9") {
                keeping = matches!(value, Some("$ACADVER" | "$INSUNITS"));
            }
            if !keeping {
                out.extend(["999", "ratbez: header value not read"]);
                k += 2;
                continue;
            }
        }
        out.extend(&lines[k..k + 2]);
        k += 2;
    }
    out.extend(&lines[k..]);
    out.join("\n")
}

/// An entity of the drawing, or of a block where an INSERT places it, with the map into the drawing and the
/// layer its curve goes on.
struct Placed<'a> {
    entity: &'a Entity,
    map: DAffine3,
    layer: String,
}

/// INSERTs inside blocks followed at most.
const MAX_INSERT_DEPTH: usize = 16;

/// `e` placed by `map`, or for an INSERT (and MINSERT) the entities of its block, each placed in every cell
/// of its array, nested INSERTs too. An entity on layer "0" inside a block takes the INSERT's layer
/// (`inherited`), as CAD programs draw it.
fn place<'a>(
    e: &'a Entity,
    map: DAffine3,
    inherited: Option<&str>,
    blocks: &HashMap<&str, &'a dxf::Block>,
    depth: usize,
    out: &mut Vec<Placed<'a>>,
    b: &mut Builder,
) {
    let own = e.common.layer.as_str();
    let layer = match inherited {
        Some(l) if own == "0" => l.to_string(),
        _ => own.to_string(),
    };
    let EntityType::Insert(ins) = &e.specific else {
        out.push(Placed { entity: e, map, layer });
        return;
    };
    let Some(block) = blocks.get(ins.name.as_str()) else {
        return b.skip(label(e), format!("refers to block {:?}, which the file does not define", ins.name));
    };
    if depth >= MAX_INSERT_DEPTH {
        return b.skip(label(e), format!("INSERTs nested deeper than {MAX_INSERT_DEPTH} (a cycle?)"));
    }
    let Some(cells) = insert_maps(ins, p3(&block.base_point)) else {
        return b.skip(label(e), "an INSERT whose extrusion direction is zero");
    };
    for cell in cells {
        for inner in &block.entities {
            place(inner, map * cell, Some(&layer), blocks, depth + 1, out, b);
        }
    }
}

/// The maps of an INSERT's block into its parent, one per cell of a MINSERT array (one for a plain INSERT):
/// the block's base point to the origin, the scale factors, the cell's offset along the rotated columns and
/// rows, the rotation (degrees) about the extrusion direction, the insertion point, all in the INSERT's
/// object coordinate system.
fn insert_maps(ins: &dxf::entities::Insert, base: DVec3) -> Option<Vec<DAffine3>> {
    let (ax, ay, az) = ocs(v3(&ins.extrusion_direction))?;
    let to_wcs = DAffine3::from_mat3(glam::DMat3::from_cols(ax, ay, az));
    let rotation = DAffine3::from_rotation_z(ins.rotation.to_radians());
    let scale = DAffine3::from_scale(DVec3::new(ins.x_scale_factor, ins.y_scale_factor, ins.z_scale_factor));
    let at = to_wcs * DAffine3::from_translation(p3(&ins.location)) * rotation;
    let (columns, rows) = (ins.column_count.max(1), ins.row_count.max(1));
    let mut cells = Vec::with_capacity(columns as usize * rows as usize);
    for r in 0..rows {
        for c in 0..columns {
            let offset = DVec3::new(c as f64 * ins.column_spacing, r as f64 * ins.row_spacing, 0.0);
            cells.push(at * DAffine3::from_translation(offset) * scale * DAffine3::from_translation(-base));
        }
    }
    Some(cells)
}

/// Read a DXF file (ASCII or binary) into a document.
pub fn read_dxf(bytes: &[u8]) -> Result<(Document, ImportReport)> {
    let reduced;
    let input: &[u8] = if bytes.starts_with(b"AutoCAD Binary DXF") {
        bytes
    } else {
        let text = std::str::from_utf8(bytes)
            .map_err(|e| ExchangeError::syntax("DXF", 1, format!("neither text nor binary DXF: {e}")))?;
        reduced = reduced_header(text);
        reduced.as_bytes()
    };
    // A panic inside the `dxf` crate on data it does not expect is an error about the file, not a crash.
    let loaded = std::panic::catch_unwind(|| Drawing::load(&mut std::io::Cursor::new(input)))
        .map_err(|_| ExchangeError::syntax("DXF", 1, "the DXF reader stopped on malformed data"))?;
    let drawing = loaded.map_err(|e| ExchangeError::syntax("DXF", line_of(&e), e.to_string()))?;
    let (scale, unit_name) = unit(drawing.header.default_drawing_units);
    let mut b = Builder::new("DXF");
    b.report.unit = unit_name.into();
    b.report.scale = scale;
    if let Ok(text) = std::str::from_utf8(input) {
        skip_unloaded(text, &drawing, &mut b);
    }
    let blocks: HashMap<&str, &dxf::Block> = drawing.blocks().map(|k| (k.name.as_str(), k)).collect();
    let mut placed = Vec::new();
    for e in drawing.entities() {
        place(e, DAffine3::IDENTITY, None, &blocks, 0, &mut placed, &mut b);
    }
    let mut per_layer: HashMap<String, usize> = HashMap::new();
    for Placed { entity: e, map, layer } in placed {
        // A SPLINE stays one B-spline, its poles placed (an affine map moves a B-spline by its poles).
        if let Some(mut c) = spline_nurbs(e) {
            c.poles.iter_mut().for_each(|p| *p = map.transform_point3(*p) * scale);
            let k = per_layer.entry(layer.clone()).or_insert(0);
            *k += 1;
            let name = if *k == 1 { layer.clone() } else { format!("{layer} {k}") };
            match b.nurbs_curve(name, &c, &label(e)) {
                Ok(()) => b.on_layer(layer),
                Err(err) => b.skip(label(e), format!("not read: {err}")),
            }
            continue;
        }
        match curve(e) {
            Err(NoCurve::NotACurve) => b.skip(
                label(e),
                "not a curve ratbez reads (SPLINE, LINE, ARC, CIRCLE, ELLIPSE, LWPOLYLINE, POLYLINE; INSERT is expanded)",
            ),
            Err(NoCurve::Unsupported(why)) => b.skip(label(e), why),
            Ok(segs) => {
                let scaled = segs.and_then(|segs| {
                    segs.iter()
                        .map(|s| {
                            let points = s.points().iter().map(|p| map.transform_point3(*p) * scale).collect();
                            RationalBezier::with_interval(points, s.weights().to_vec(), s.interval())
                                .map_err(|err| ExchangeError::entity(label(e), err.to_string()))
                        })
                        .collect::<Result<Vec<RationalBezier>>>()
                });
                let segs = match scaled {
                    Ok(segs) => segs,
                    Err(err) => {
                        b.skip(label(e), format!("not read: {err}"));
                        continue;
                    }
                };
                let k = per_layer.entry(layer.clone()).or_insert(0);
                *k += 1;
                let name = if *k == 1 { layer.clone() } else { format!("{layer} {k}") };
                b.curve(name, segs);
                b.on_layer(layer);
            }
        }
    }
    b.finish()
}

/// The line/offset a dxf error names, if any (1 otherwise).
fn line_of(e: &dxf::DxfError) -> usize {
    let s = e.to_string();
    s.rsplit("line/offset ").next().and_then(|t| t.trim().parse().ok()).unwrap_or(1)
}
