//! STEP import: which instances become curves and surfaces, the file's units, B-spline surfaces.
//!
//! An entity that cannot be read (a dangling reference, a weight ≤ 0, knots that decrease) is skipped with
//! its id, type, line and reason, and the rest of the file is read; only a file that is not STEP at all is an
//! error (`part21`).
//!
//! Imported: the curves of every GEOMETRIC_CURVE_SET / GEOMETRIC_SET and every curve listed as an item of
//! a shape representation or referred to by nothing (loose wireframe geometry); the surface of every face
//! (ADVANCED_FACE, FACE_SURFACE) and every loose B-spline surface. Edges' curves are the boundaries of
//! their faces and are not imported again. Coordinates are converted to millimetres by the length unit of
//! their representation's context (`units`: SI prefixes, CONVERSION_BASED_UNIT such as INCH); angles to
//! radians by its plane angle unit.

use std::collections::HashSet;

use glam::DVec3;

use super::curves::{CURVE_ENTITIES, UNSUPPORTED_CURVES};
use super::entities::{Entity, Model};
use super::part21::{parse, Exchange, IdHasher, Value};
use super::units::{push_refs, FileUnits};
use crate::build::{Builder, ContextUnit, ImportReport};
use crate::error::Result;
use crate::nurbs::{NurbsSurface, PatchLayout};
use ratbez_core::document::Document;
use ratbez_core::document::TrimDoc;

const SURFACE_ENTITIES: &[&str] = &["B_SPLINE_SURFACE_WITH_KNOTS", "B_SPLINE_SURFACE", "BEZIER_SURFACE"];
const ANALYTIC_SURFACES: &[&str] = &[
    "PLANE",
    "CYLINDRICAL_SURFACE",
    "CONICAL_SURFACE",
    "SPHERICAL_SURFACE",
    "TOROIDAL_SURFACE",
    "SURFACE_OF_REVOLUTION",
    "SURFACE_OF_LINEAR_EXTRUSION",
    "OFFSET_SURFACE",
    "RECTANGULAR_TRIMMED_SURFACE",
];

/// Read a STEP file into a document.
pub fn read_step(bytes: &[u8]) -> Result<(Document, ImportReport)> {
    let ex = parse(bytes)?;
    let mut b = Builder::new("STEP");
    let units = FileUnits::read(&ex);
    report_units(&mut b.report, &units);
    // Each element's coordinates in the units of its representation's context.
    let model = |id: u64| Model { ex: &ex, length: units.of(id).length, angle: units.of(id).angle };
    let m = model(0);
    let refs = referenced(&ex);
    let Roots { curves, surfaces, faces, planar } = roots(&ex, &m, &refs, &mut b);
    let layers = layers_of(&ex);
    let layer = |b: &mut Builder, before: (usize, usize), ids: &[u64]| {
        if let Some(l) = ids.iter().find_map(|id| layers.get(id)) {
            b.layer_since(before, l);
        }
    };
    for id in curves {
        let before = b.counts();
        let e = Entity { id, inst: &ex.instances[&id] };
        if e.name() == "LINE" {
            b.skip(e.label(), "an unbounded line (only a trimmed line has ends)");
            continue;
        }
        let m = model(id);
        // A B-spline stays one (its knots and poles kept for export); every other curve is segments.
        let kept = match m.bspline_entity(&e) {
            Some(nurbs) => nurbs.and_then(|c| b.nurbs_curve(name_of(&m, &e, "curve"), &c, &e.label())),
            None => m.curve(&e).map(|segs| b.curve(name_of(&m, &e, "curve"), segs)),
        };
        if let Err(err) = kept {
            b.skip(e.label(), reason_of(err));
        }
        layer(&mut b, before, &[id]);
    }
    for id in surfaces {
        let before = b.counts();
        let e = Entity { id, inst: &ex.instances[&id] };
        let m = model(id);
        // A B-spline surface stays one (its knots and net kept for export).
        let kept = m.nurbs_surface(&e).and_then(|n| b.nurbs_surface(name_of(&m, &e, "surface"), &n, false, &e.label()));
        if let Err(err) = kept {
            b.skip(e.label(), reason_of(err));
        }
        layer(&mut b, before, &[id]);
    }
    for (fid, sid) in faces {
        let before = b.counts();
        let (face, e) = (Entity { id: fid, inst: &ex.instances[&fid] }, Entity { id: sid, inst: &ex.instances[&sid] });
        let m = model(sid);
        let name = if face.label_attr().is_empty() { name_of(&m, &e, "face") } else { face.label_attr() };
        let same_sense = !matches!(face.boolean(face.name(), 3), Ok(false));
        if let Err(err) = m.nurbs_surface(&e).and_then(|n| {
            b.nurbs_surface(name, &n, !same_sense, &e.label())?;
            bound_face(&mut b, &m, &face, sid, &n);
            Ok(())
        }) {
            b.skip(face.label(), reason_of(err));
        }
        layer(&mut b, before, &[fid, sid]);
    }
    for id in planar {
        let before = b.counts();
        let e = Entity { id, inst: &ex.instances[&id] };
        let m = model(id);
        match m.planar_face(&e) {
            Ok(Ok(patch)) => b.surface(name_of(&m, &e, "face"), PatchLayout { rows: 1, cols: 1, patches: vec![patch] }),
            Ok(Err(_)) => planar_trimmed(&mut b, &m, &e),
            Err(err) => b.skip(e.label(), reason_of(err)),
        }
        layer(&mut b, before, &[id]);
    }
    // The parse tree is no longer needed: free it before the document is validated (peak memory).
    drop(refs);
    drop(ex);
    b.finish()
}

/// The layer of every instance a PRESENTATION_LAYER_ASSIGNMENT holds, directly or through what it refers
/// to (a shell's faces, a model's shells, a set's curves), down to faces and curves; the first assignment
/// of an instance wins.
fn layers_of(ex: &Exchange) -> std::collections::HashMap<u64, String> {
    let mut out = std::collections::HashMap::new();
    let mut refs = Vec::new();
    for &id in &ex.order {
        let e = Entity { id, inst: &ex.instances[&id] };
        if e.name() != "PRESENTATION_LAYER_ASSIGNMENT" {
            continue;
        }
        let name = e.label_attr();
        let mut stack = e.references("PRESENTATION_LAYER_ASSIGNMENT", 2).unwrap_or_default();
        let mut seen = IdSet::default();
        while let Some(item) = stack.pop() {
            let Some(inst) = ex.instances.get(&item) else { continue };
            if !seen.insert(item) || seen.len() > 1 << 20 {
                continue;
            }
            out.entry(item).or_insert_with(|| name.clone());
            let it = Entity { id: item, inst };
            let leaf = matches!(it.name(), "ADVANCED_FACE" | "FACE_SURFACE") || CURVE_ENTITIES.iter().any(|n| it.is(n));
            if !leaf {
                inst.parts.iter().flat_map(|(_, p)| p).for_each(|v| push_refs(v, &mut refs));
                stack.append(&mut refs);
            }
        }
    }
    out
}

/// Sets of instance ids.
type IdSet = HashSet<u64, std::hash::BuildHasherDefault<IdHasher>>;

/// What a file's top-level structure holds to import: curves, loose B-spline surfaces, faces on B-spline
/// surfaces, planar faces.
struct Roots {
    curves: Vec<u64>,
    surfaces: Vec<u64>,
    /// Faces on B-spline surfaces, (face, surface).
    faces: Vec<(u64, u64)>,
    planar: Vec<u64>,
}

/// The elements to import: the members of curve sets and shape representations, the surfaces of faces, and
/// instances referred to by nothing; what cannot be read is skipped with its reason.
fn roots(ex: &Exchange, m: &Model, refs: &IdSet, b: &mut Builder) -> Roots {
    let mut r = Roots { curves: Vec::new(), surfaces: Vec::new(), faces: Vec::new(), planar: Vec::new() };
    let mut seen = IdSet::default();
    for &id in &ex.order {
        let e = Entity { id, inst: &ex.instances[&id] };
        let name = e.name();
        let members = match name {
            "GEOMETRIC_CURVE_SET" | "GEOMETRIC_SET" => e.references(name, 1).unwrap_or_default(),
            "ADVANCED_FACE" | "FACE_SURFACE" => {
                let surface = e.reference(name, 2).and_then(|s| m.get(s, &e).map(|g| (s, g.name() == "PLANE")));
                match surface {
                    Ok((_, true)) => {
                        r.planar.push(id);
                        continue;
                    }
                    Ok((s, false)) => {
                        // A face on a B-spline surface is that surface bounded by the face's loops.
                        if m.get(s, &e).is_ok_and(|g| SURFACE_ENTITIES.iter().any(|n| g.is(n))) {
                            r.faces.push((id, s));
                            seen.insert(s);
                            continue;
                        }
                        vec![s]
                    }
                    Err(err) => {
                        b.skip(e.label(), reason_of(err));
                        continue;
                    }
                }
            }
            n if n.ends_with("REPRESENTATION") && n != "DEFINITIONAL_REPRESENTATION" => {
                e.references(name, 1).unwrap_or_default()
            }
            _ if !refs.contains(&id) => vec![id],
            _ => Vec::new(),
        };
        for member in members {
            let c = match m.get(member, &e) {
                Ok(c) => c,
                Err(err) => {
                    b.skip(e.label(), reason_of(err));
                    continue;
                }
            };
            if !seen.insert(member) {
                continue;
            }
            if CURVE_ENTITIES.iter().any(|n| c.is(n)) {
                r.curves.push(member);
            } else if SURFACE_ENTITIES.iter().any(|n| c.is(n)) {
                r.surfaces.push(member);
            } else if UNSUPPORTED_CURVES.contains(&c.name()) {
                b.skip(c.label(), "no exact rational Bézier form in ratbez (B-spline, Bézier, line, conic, trimmed, composite and polyline curves are read)");
            } else if ANALYTIC_SURFACES.contains(&c.name()) {
                b.skip(c.label(), "an analytic surface bounded by its face: not read (B-spline and Bézier surfaces and planar faces with three or four straight edges are)");
            }
        }
    }
    r
}

/// Bound the surface just added (face `face` on surface `sid`) by the face's loops, or say in the report
/// why its boundary is not kept (the whole surface stands for the face then).
fn bound_face(b: &mut Builder, m: &Model, face: &Entity, sid: u64, n: &NurbsSurface) {
    b.bound_last_surface(face.label(), n, |on| {
        let t = m.face_trim(face, sid, on)?;
        Ok((with_edge_ids(TrimDoc::from_edges(&t.edges), &t.ids), t.fitted))
    });
}

/// The trim with each curve naming the file's edge it came from (`#id`), so that faces sharing an edge can
/// be compared after fairing.
fn with_edge_ids(mut trim: TrimDoc, ids: &[Vec<Option<u64>>]) -> TrimDoc {
    for (l, lids) in trim.loops.iter_mut().zip(ids) {
        for (c, id) in l.iter_mut().zip(lids) {
            c.edge = id.map(|id| format!("#{id}"));
        }
    }
    trim
}

/// A planar face that is no polygon of three or four sides as a trimmed bilinear patch, or named in the
/// report with the reason.
fn planar_trimmed(b: &mut Builder, m: &Model, face: &Entity) {
    let trimmed = m.planar_trim(face).and_then(|t| {
        let flat = t.edges.iter().map(|l| l.iter().flatten().cloned().collect()).collect();
        ratbez_core::trim::Trim::named(flat, &ratbez_core::ElementPath::element("face")).map_err(|e| e.to_string())?;
        Ok(t)
    });
    match trimmed {
        Ok(t) => {
            let same_sense = !matches!(face.boolean(face.name(), 3), Ok(false));
            let layout = PatchLayout { rows: 1, cols: 1, patches: vec![t.patch] };
            b.oriented_surface(name_of(m, face, "face"), layout, !same_sense);
            b.trim_last_surface(with_edge_ids(TrimDoc::from_edges(&t.edges), &t.ids));
        }
        Err(why) => b.skip(face.label(), format!("a plane face not read: {why}")),
    }
}

/// The file's units in the report: the first context's as the file's, and every context's.
fn report_units(report: &mut ImportReport, units: &FileUnits) {
    let first = &units.contexts[0];
    (report.unit, report.scale) = (first.length_name.clone(), first.length);
    report.contexts = units
        .contexts
        .iter()
        .filter(|c| !c.context.is_empty())
        .map(|c| ContextUnit { context: c.context.clone(), unit: c.length_name.clone(), scale: c.length })
        .collect();
}

/// Why an entity could not be read, as the skipped list says it: the error's message, which names the
/// entity at fault and its line (a curve's own entity, or one it refers to).
fn reason_of(err: crate::error::ExchangeError) -> String {
    format!("not read: {err}")
}

/// The entity's name, else its basis's (a trimmed curve of a named curve), else `kind #id`.
fn name_of(m: &Model, e: &Entity, kind: &str) -> String {
    let own = e.label_attr();
    if !own.is_empty() {
        return own;
    }
    if e.name() == "TRIMMED_CURVE" {
        if let Ok(basis) = e.reference("TRIMMED_CURVE", 1).and_then(|r| m.get(r, e)) {
            let n = basis.label_attr();
            if !n.is_empty() {
                return n;
            }
        }
    }
    format!("{kind} #{}", e.id)
}

impl Model<'_> {
    /// A B-spline (or Bézier) surface entity, simple or complex.
    fn nurbs_surface(&self, e: &Entity) -> Result<NurbsSurface> {
        let base = if e.is("B_SPLINE_SURFACE") { "B_SPLINE_SURFACE" } else { e.name() };
        let simple = e.inst.parts.len() == 1;
        let off = usize::from(simple);
        let degree = [e.count(base, off)?, e.count(base, off + 1)?];
        let rows = e.list(base, off + 2)?;
        let mut poles = Vec::with_capacity(rows.len());
        for row in rows {
            let Value::List(row) = row else { return Err(e.err("the control points are not a list of lists")) };
            poles.push(
                row.iter()
                    .map(|v| match v {
                        Value::Ref(r) => self.point(*r, e),
                        _ => Err(e.err("a control point that is not a reference")),
                    })
                    .collect::<Result<Vec<DVec3>>>()?,
            );
        }
        let (nu, nv) = (poles.len(), poles.first().map_or(0, Vec::len));
        let (knots_u, knots_v) = if e.is("B_SPLINE_SURFACE_WITH_KNOTS") {
            let k = if simple { 8 } else { 0 };
            let part = "B_SPLINE_SURFACE_WITH_KNOTS";
            let expand = |m: usize, v: usize| -> Result<Vec<f64>> {
                let (mults, values) = (e.numbers(part, m)?, e.numbers(part, v)?);
                if mults.len() != values.len()
                    || mults.iter().any(|m| m.fract() != 0.0 || !(1.0..=1e6).contains(m))
                    || mults.iter().sum::<f64>() > 1e6
                {
                    return Err(e.err("the knot multiplicities do not match the knots"));
                }
                Ok(mults.iter().zip(&values).flat_map(|(&m, &v)| std::iter::repeat_n(v, m as usize)).collect())
            };
            (expand(k, k + 2)?, expand(k + 1, k + 3)?)
        } else if e.is("BEZIER_SURFACE") {
            ([vec![0.0; nu], vec![1.0; nu]].concat(), [vec![0.0; nv], vec![1.0; nv]].concat())
        } else {
            return Err(e.err("a B-spline surface without knots"));
        };
        let weights = if e.is("RATIONAL_B_SPLINE_SURFACE") {
            e.list("RATIONAL_B_SPLINE_SURFACE", 0)?
                .iter()
                .map(|row| match row {
                    Value::List(r) => r.iter().map(|v| e.as_number(v, "a weight")).collect::<Result<Vec<f64>>>(),
                    _ => Err(e.err("the weights are not a list of lists")),
                })
                .collect::<Result<Vec<_>>>()?
        } else {
            vec![vec![1.0; nv]; nu]
        };
        Ok(NurbsSurface { degree, knots_u, knots_v, poles, weights })
    }
}

/// The instances some other instance refers to.
fn referenced(ex: &Exchange) -> IdSet {
    let mut out = IdSet::default();
    let mut refs = Vec::new();
    for inst in ex.instances.values() {
        for (_, params) in &inst.parts {
            params.iter().for_each(|v| push_refs(v, &mut refs));
            out.extend(refs.drain(..));
        }
    }
    out
}
