//! IGES import: 126 (rational B-spline curve), 128 (rational B-spline surface), 114 (parametric spline
//! surface: exact bicubic patches), 110 (line), 100 (circular
//! arc), 104 (ellipse arcs), 102 (composite curve), 106 (copious data: polylines), 124 (transformation
//! matrix, applied to control points, weights kept) and 144 (trimmed surface: its 128 with a `trim`, each
//! 142 boundary's curve in (u, v), computed from its model-space curve where the file has none). Curves
//! that are part of another entity (a
//! composite's members, a trimmed surface's boundaries) are not imported again. Coordinates go to
//! millimetres by the global section's unit flag.

use std::collections::HashSet;

use glam::{DMat3, DVec3};
use ratbez_core::curve::RationalBezier;
use ratbez_core::document::Document;

use super::entries::{err, int, label, need, num, Reader};
use super::file::{parse, Entry, IgesFile, Param};
use crate::build::{Builder, ImportReport};
use crate::error::{ExchangeError, Result};
use crate::nurbs::{ccw_end, conic_arc, line, Ellipse, NurbsCurve, NurbsSurface};
use crate::pcurve::{fit, OnSurface};
use crate::pieces::{chain, cut};
use ratbez_core::document::TrimDoc;

/// Entities that structure a file without being geometry of their own.
const STRUCTURE: &[i64] = &[0, 124, 142, 402, 406, 314, 212, 410, 404, 186, 514, 508, 504, 502];

impl Reader<'_> {
    pub(super) fn curve(&self, e: &Entry, depth: usize) -> Result<Vec<RationalBezier>> {
        if depth > 32 {
            return Err(err(e, "curves nested deeper than 32 (a cycle?)"));
        }
        let what = label(e);
        match e.kind {
            126 => self.bspline_curve(e),
            110 => {
                let v: Vec<f64> = (0..6).map(|k| num(e, k)).collect::<Result<_>>()?;
                let (a, b) =
                    (self.place(e, DVec3::new(v[0], v[1], v[2]))?, self.place(e, DVec3::new(v[3], v[4], v[5]))?);
                Ok(vec![line(a, b, [0.0, 1.0], &what)?])
            }
            100 => {
                let v: Vec<f64> = (0..7).map(|k| num(e, k)).collect::<Result<_>>()?;
                let (zt, c) = (v[0], [v[1], v[2]]);
                let r = (v[3] - c[0]).hypot(v[4] - c[1]);
                let a0 = (v[4] - c[1]).atan2(v[3] - c[0]);
                let a1 = ccw_end(a0, (v[6] - c[1]).atan2(v[5] - c[0]));
                self.conic(
                    e,
                    Ellipse { center: DVec3::new(c[0], c[1], zt), x: DVec3::X, y: DVec3::Y, a: r, b: r },
                    a0,
                    a1,
                )
            }
            104 => self.conic_entity(e),
            102 => self.composite(e, depth),
            106 if matches!(e.form, 11 | 12 | 13 | 63) => self.copious(e),
            _ => Err(err(e, "not a curve entity ratbez reads")),
        }
    }

    /// A rational B-spline curve (126) as its poles, weights and knots, with the parameter range [V0, V1].
    fn nurbs_126(&self, e: &Entry) -> Result<(NurbsCurve, [f64; 2])> {
        let (k, m) = (int(e, 0)?, int(e, 1)?);
        let n = k + 1;
        need(e, 6 + (n + m + 1) + 4 * n + 2)?;
        let at = 6;
        let knots: Vec<f64> = (0..n + m + 1).map(|i| num(e, at + i)).collect::<Result<_>>()?;
        let w0 = at + n + m + 1;
        let weights: Vec<f64> = (0..n).map(|i| num(e, w0 + i)).collect::<Result<_>>()?;
        let p0 = w0 + n;
        let poles = (0..n)
            .map(|i| self.place(e, DVec3::new(num(e, p0 + 3 * i)?, num(e, p0 + 3 * i + 1)?, num(e, p0 + 3 * i + 2)?)))
            .collect::<Result<Vec<_>>>()?;
        let range = [num(e, p0 + 3 * n)?, num(e, p0 + 3 * n + 1)?];
        Ok((NurbsCurve { degree: m, knots, poles, weights }, range))
    }

    /// A 126 whose parameter range is its knots' (or says nothing: V0 = V1), as the B-spline it is;
    /// `None` for one cut to a smaller range (read as its segments).
    fn whole_bspline(&self, e: &Entry) -> Result<Option<NurbsCurve>> {
        let (c, [v0, v1]) = self.nurbs_126(e)?;
        c.validate(&label(e))?;
        let [a, b] = c.domain();
        let whole = v0 == v1 || (v0 <= a + 1e-12 * (b - a) && v1 >= b - 1e-12 * (b - a));
        Ok(whole.then_some(c))
    }

    /// A rational B-spline curve (126), cut to its parameter range where that is inside the knots'.
    fn bspline_curve(&self, e: &Entry) -> Result<Vec<RationalBezier>> {
        let what = label(e);
        let (c, [v0, v1]) = self.nurbs_126(e)?;
        let segs = c.to_segments(&what)?;
        let [a, b] = c.domain();
        // V0 = V1 (a Solid Edge file writes 0, 0) says nothing of the range: OpenCASCADE then takes the
        // knots' range, and so does this reader.
        if v1 == v0 {
            return Ok(segs);
        }
        if v1 < v0 {
            return Err(err(e, format!("start parameter {v0} is above the end parameter {v1}")));
        }
        if v0 > a + 1e-12 * (b - a) || v1 < b - 1e-12 * (b - a) {
            return cut(&segs, v0, v1)
                .ok_or_else(|| err(e, format!("the parameter range [{v0}, {v1}] leaves nothing of the curve")));
        }
        Ok(segs)
    }

    /// A conic arc (104): a standard-position ellipse by its angles, any other conic as one rational
    /// quadratic between its end points.
    fn conic_entity(&self, e: &Entry) -> Result<Vec<RationalBezier>> {
        let v: Vec<f64> = (0..11).map(|k| num(e, k)).collect::<Result<_>>()?;
        let [a, b, c, d, ee, f, zt, x1, y1, x2, y2] =
            [v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8], v[9], v[10]];
        // The standard-position ellipse A x² + C y² + F = 0 (form 1), as IGES writes it: its arc runs
        // counter-clockwise and may exceed half a turn. Any other conic arc (parabola, hyperbola, a
        // general ellipse) is one rational quadratic between its end points.
        let standard = e.form == 1
            && b.abs() <= 1e-12 * (a.abs() + c.abs())
            && d == 0.0
            && ee == 0.0
            && a * f < 0.0
            && c * f < 0.0;
        if !standard {
            let (m, t) = self.transform(e, 0)?;
            let arc =
                conic_arc([a, b, c, d, ee, f], glam::DVec2::new(x1, y1), glam::DVec2::new(x2, y2), zt, &label(e))?;
            return Ok(vec![moved(&arc, m, t, self.scale, &label(e))?]);
        }
        let (ra, rb) = ((-f / a).sqrt(), (-f / c).sqrt());
        let t0 = (y1 / rb).atan2(x1 / ra);
        let t1 = ccw_end(t0, (y2 / rb).atan2(x2 / ra));
        self.conic(e, Ellipse { center: DVec3::new(0.0, 0.0, zt), x: DVec3::X, y: DVec3::Y, a: ra, b: rb }, t0, t1)
    }

    /// A composite curve (102): its members joined, placed by their own matrices and then by its own.
    fn composite(&self, e: &Entry, depth: usize) -> Result<Vec<RationalBezier>> {
        let what = label(e);
        let n = int(e, 0)?;
        let mut parts = Vec::new();
        for k in 0..n {
            let member = self.entry(int(e, 1 + k)?, e)?;
            let segs = self.curve(member, depth + 1)?;
            parts.push(segs);
        }
        // A composite's members are placed by their own matrices and then by the composite's.
        let segs = chain(parts).ok_or_else(|| err(e, "a composite curve of no curves"))?;
        let (m, t) = self.transform(e, 0)?;
        if e.transform == 0 {
            return Ok(segs);
        }
        // The members are in millimetres already: scale only the translation.
        segs.iter().map(|s| moved(s, m, t * self.scale, 1.0, &what)).collect()
    }

    /// Copious data (106) of the polyline forms: the lines between its distinct points.
    fn copious(&self, e: &Entry) -> Result<Vec<RationalBezier>> {
        let what = label(e);
        let (ip, n) = (int(e, 0)?, int(e, 1)?);
        let pts: Vec<DVec3> = match ip {
            1 => {
                let zt = num(e, 2)?;
                (0..n)
                    .map(|i| self.place(e, DVec3::new(num(e, 3 + 2 * i)?, num(e, 4 + 2 * i)?, zt)))
                    .collect::<Result<_>>()?
            }
            2 | 3 => {
                let stride = if ip == 2 { 3 } else { 6 };
                (0..n)
                    .map(|i| {
                        self.place(
                            e,
                            DVec3::new(num(e, 2 + stride * i)?, num(e, 3 + stride * i)?, num(e, 4 + stride * i)?),
                        )
                    })
                    .collect::<Result<_>>()?
            }
            _ => return Err(err(e, format!("copious data with IP = {ip} (1, 2 or 3 expected)"))),
        };
        let mut pts = pts;
        pts.dedup();
        if e.form == 63 && pts.first() != pts.last() {
            pts.push(pts[0]);
        }
        if pts.len() < 2 {
            return Err(err(e, "a polyline of fewer than 2 distinct points"));
        }
        (0..pts.len() - 1).map(|i| line(pts[i], pts[i + 1], [i as f64, i as f64 + 1.0], &what)).collect()
    }

    /// A conic arc of the definition plane, then placed.
    fn conic(&self, e: &Entry, el: Ellipse, t0: f64, t1: f64) -> Result<Vec<RationalBezier>> {
        let (m, t) = self.transform(e, 0)?;
        el.arc(t0, t1, &label(e))?.iter().map(|s| moved(s, m, t, self.scale, &label(e))).collect()
    }

    /// A rational B-spline surface (128) as its net, weights and knots, placed.
    pub(super) fn nurbs_surface(&self, e: &Entry) -> Result<NurbsSurface> {
        let (k1, k2, m1, m2) = (int(e, 0)?, int(e, 1)?, int(e, 2)?, int(e, 3)?);
        let (nu, nv) = (k1 + 1, k2 + 1);
        need(e, 9 + (nu + m1 + 1) + (nv + m2 + 1) + 4 * nu * nv + 4)?;
        let at = 9;
        let knots_u: Vec<f64> = (0..nu + m1 + 1).map(|i| num(e, at + i)).collect::<Result<_>>()?;
        let kv = at + nu + m1 + 1;
        let knots_v: Vec<f64> = (0..nv + m2 + 1).map(|i| num(e, kv + i)).collect::<Result<_>>()?;
        let w0 = kv + nv + m2 + 1;
        let p0 = w0 + nu * nv;
        // IGES lists the net with u fastest: index (i, j) at j·nu + i.
        let mut poles = vec![Vec::with_capacity(nv); nu];
        let mut weights = vec![Vec::with_capacity(nv); nu];
        for j in 0..nv {
            for i in 0..nu {
                let q = j * nu + i;
                weights[i].push(num(e, w0 + q)?);
                poles[i].push(
                    self.place(e, DVec3::new(num(e, p0 + 3 * q)?, num(e, p0 + 3 * q + 1)?, num(e, p0 + 3 * q + 2)?))?,
                );
            }
        }
        Ok(NurbsSurface { degree: [m1, m2], knots_u, knots_v, poles, weights })
    }
}

/// A segment moved by an affine map (control points; weights unchanged) and scaled to millimetres.
fn moved(s: &RationalBezier, m: DMat3, t: DVec3, scale: f64, what: &str) -> Result<RationalBezier> {
    let pts = s.points().iter().map(|p| (m * *p + t) * scale).collect();
    RationalBezier::with_interval(pts, s.weights().to_vec(), s.interval())
        .map_err(|e| ExchangeError::entity(what, e.to_string()))
}

/// Millimetres per model unit by the global unit flag (field 14) and the unit's name.
fn unit(global: &[Param]) -> (f64, String) {
    let flag = match global.get(13) {
        Some(Param::Number(x)) => *x as i64,
        _ => 2,
    };
    let name = match global.get(14) {
        Some(Param::Text(t)) => t.to_ascii_uppercase(),
        _ => String::new(),
    };
    match flag {
        1 => (25.4, "inch".into()),
        3 if name.contains("IN") => (25.4, "inch".into()),
        4 => (304.8, "foot".into()),
        5 => (1_609_344.0, "mile".into()),
        6 => (1000.0, "metre".into()),
        7 => (1e6, "kilometre".into()),
        8 => (0.0254, "mil".into()),
        9 => (1e-3, "micron".into()),
        10 => (10.0, "centimetre".into()),
        11 => (2.54e-5, "microinch".into()),
        _ => (1.0, "millimetre".into()),
    }
}

/// Read an IGES file into a document.
pub fn read_iges(bytes: &[u8]) -> Result<(Document, ImportReport)> {
    let file = parse(bytes)?;
    let (scale, unit_name) = unit(&file.global);
    let r = Reader { file: &file, scale };
    let mut b = Builder::new("IGES");
    b.report.unit = unit_name;
    b.report.scale = scale;
    // What other entities consume: a composite's members, a trimmed surface's surface and boundaries.
    let mut part_of: HashSet<usize> = HashSet::new();
    for e in &file.entries {
        // An entity whose pointers cannot be read is reported when it is read itself.
        let ptrs = || -> Result<Vec<usize>> {
            Ok(match e.kind {
                102 => (0..int(e, 0)?).map(|k| int(e, 1 + k)).collect::<Result<_>>()?,
                142 => vec![int(e, 1)?, int(e, 2)?, int(e, 3)?],
                144 => {
                    let n2 = int(e, 2)?;
                    [int(e, 0)?, int(e, 3)?].into_iter().chain((0..n2).map(|k| int(e, 4 + k).unwrap_or(0))).collect()
                }
                _ => Vec::new(),
            })
        };
        part_of.extend(ptrs().unwrap_or_default());
    }
    let (brep, face_reversed) = super::brep::parts(&file);
    part_of.extend(brep);
    // Members of members (a 142's model-space 102 and its curves).
    let mut stack: Vec<usize> = part_of.iter().copied().collect();
    while let Some(de) = stack.pop() {
        if let Some(e) = file.at(de) {
            if e.kind == 102 {
                for k in 0..int(e, 0).unwrap_or(0) {
                    let Ok(m) = int(e, 1 + k) else { continue };
                    if part_of.insert(m) {
                        stack.push(m);
                    }
                }
            }
        }
    }
    for e in &file.entries {
        let name = full_name(&file, e).unwrap_or_else(|| {
            if e.label.is_empty() {
                format!("{} {}", kind_name(e.kind), e.de)
            } else {
                e.label.clone()
            }
        });
        match e.kind {
            126 | 110 | 100 | 104 | 102 | 106 if !part_of.contains(&e.de) => {
                if e.kind == 106 && matches!(e.form, 1..=3) {
                    b.skip(label(e), format!("copious data form {}: a set of separate points, not a curve", e.form));
                    continue;
                }
                if e.kind == 106 && !matches!(e.form, 11 | 12 | 13 | 63) {
                    b.skip(label(e), "copious data of another form than a polyline (11, 12, 13, 63)");
                    continue;
                }
                if e.kind == 110 && (0..3).all(|k| num(e, k).ok() == num(e, k + 3).ok()) {
                    b.skip(label(e), "a line of zero length");
                    continue;
                }
                // A whole B-spline stays one (its knots and poles kept for export).
                let whole = if e.kind == 126 { r.whole_bspline(e) } else { Ok(None) };
                let kept = whole.and_then(|c| match c {
                    Some(c) => b.nurbs_curve(name, &c, &label(e)),
                    None => r.curve(e, 0).map(|segs| b.curve(name, segs)),
                });
                if let Err(why) = kept {
                    b.skip(label(e), format!("not read: {why}"));
                }
            }
            114 if !part_of.contains(&e.de) => match super::spline::spline_surface(&r, e) {
                Ok(layout) => b.surface(name, layout),
                Err(why) => b.skip(label(e), format!("not read: {why}")),
            },
            128 if !part_of.contains(&e.de) => {
                match r.nurbs_surface(e).and_then(|n| b.nurbs_surface(name, &n, false, &label(e))) {
                    Ok(()) => {}
                    Err(why) => b.skip(label(e), format!("not read: {why}")),
                }
            }
            144 => {
                if let Err(why) = trimmed_surface(&r, &mut b, e, name) {
                    b.skip(label(e), format!("not read: {why}"));
                }
            }
            510 => {
                let reversed = face_reversed.get(&e.de).copied().unwrap_or(false);
                if let Err(why) = super::brep::read_face(&r, &mut b, e, name, reversed) {
                    b.skip(label(e), format!("not read: {why}"));
                }
            }
            k if STRUCTURE.contains(&k) || part_of.contains(&e.de) => {}
            _ => b.skip(label(e), "an entity type ratbez does not read"),
        }
    }
    b.finish()
}

/// A trimmed surface (144): its 128 surface bounded by its 142 boundaries (a `trim`, as a STEP face's).
fn trimmed_surface(r: &Reader, b: &mut Builder, e: &Entry, name: String) -> Result<()> {
    let s = r.entry(int(e, 0)?, e)?;
    if s.kind != 128 {
        b.skip(label(e), format!("a trimmed surface on entity {} (only 128 surfaces are read)", s.kind));
        return Ok(());
    }
    let surface = r.nurbs_surface(s)?;
    let name = full_name(r.file, s).or_else(|| (!s.label.is_empty()).then(|| s.label.clone())).unwrap_or(name);
    b.nurbs_surface(name, &surface, false, &label(s))?;
    bound_trimmed_surface(r, b, e, &surface);
    Ok(())
}

/// The parameters an entity of this kind has before its optional back pointers (126 and 128 only).
fn own_params(e: &Entry) -> Option<usize> {
    let n = |k: usize| int(e, k).ok();
    match e.kind {
        126 => {
            let (k, m) = (n(0)?, n(1)?);
            Some(6 + (k + 1 + m + 1) + 4 * (k + 1) + 5)
        }
        128 => {
            let (k1, k2, m1, m2) = (n(0)?, n(1)?, n(2)?, n(3)?);
            Some(9 + (k1 + m1 + 2) + (k2 + m2 + 2) + 4 * (k1 + 1) * (k2 + 1) + 4)
        }
        _ => None,
    }
}

/// The entity's name from a Name property (406 form 15) among its back pointers.
fn full_name(file: &IgesFile, e: &Entry) -> Option<String> {
    let at = own_params(e)?;
    let na = int(e, at).ok()?;
    let np = int(e, at + 1 + na).ok()?;
    (0..np).find_map(|k| {
        let p = file.at(int(e, at + 2 + na + k).ok()?)?;
        match (p.kind, p.form, p.params.get(1)) {
            (406, 15, Some(Param::Text(t))) => Some(t.clone()),
            _ => None,
        }
    })
}

fn kind_name(kind: i64) -> &'static str {
    match kind {
        126 | 110 | 100 | 104 | 102 | 106 => "curve",
        _ => "surface",
    }
}

/// Bound the surface just added (the 144's 128) by the 144's boundaries, or name why they are not kept.
fn bound_trimmed_surface(r: &Reader, b: &mut Builder, e: &Entry, n: &NurbsSurface) {
    b.bound_last_surface(label(e), n, |on| {
        let loops = boundaries(r, e, on)?;
        let computed = loops.iter().filter(|(_, computed)| *computed).count();
        let edges: Vec<_> = loops.into_iter().map(|(l, _)| l).collect();
        Ok((TrimDoc::from_edges(&edges), computed))
    });
}

/// One loop of a 144: its trim curves, and whether they were computed (no parameter-space curve).
type Boundary = (Vec<Vec<RationalBezier>>, bool);

/// A 144's loops (each one trim curve: its 142's curve in (u, v)) and whether each was computed: the outer
/// one (N1 = 0: the surface's domain) and the N2 inner ones.
fn boundaries(r: &Reader, e: &Entry, on: &OnSurface) -> std::result::Result<Vec<Boundary>, String> {
    let s = |x: Result<usize>| x.map_err(|e| e.to_string());
    let (n1, n2) = (s(int(e, 1))?, s(int(e, 2))?);
    let mut loops = Vec::new();
    if n1 == 0 {
        let [[u0, u1], [v0, v1]] = on.surface.domain();
        let c = [DVec3::new(u0, v0, 0.0), DVec3::new(u1, v0, 0.0), DVec3::new(u1, v1, 0.0), DVec3::new(u0, v1, 0.0)];
        let sides = (0..4).map(|k| line(c[k], c[(k + 1) % 4], [0.0, 1.0], "a domain side").map(|l| vec![l]));
        loops.push((sides.collect::<Result<Vec<_>>>().map_err(|e| e.to_string())?, false));
    } else {
        loops.push(curve_on_surface(r, s(int(e, 3))?, e, on)?);
    }
    for k in 0..n2 {
        loops.push(curve_on_surface(r, s(int(e, 4 + k))?, e, on)?);
    }
    Ok(loops)
}

/// A 142 curve on a surface as one trim curve: its parameter-space curve (BPTR) where the file has one,
/// else its model-space curve (CPTR) inverted onto the surface; and whether it was computed.
fn curve_on_surface(r: &Reader, de: usize, from: &Entry, on: &OnSurface) -> std::result::Result<Boundary, String> {
    let c = r.entry(de, from).map_err(|e| e.to_string())?;
    if c.kind != 142 {
        return Err(format!("{}: a boundary should be a 142 curve on a surface", label(c)));
    }
    // Parameter-space coordinates are parameters, not lengths: no unit.
    let uv = Reader { file: r.file, scale: 1.0 };
    if let Ok(bp) = int(c, 2) {
        if bp > 0 {
            let segs = uv.curve(uv.entry(bp, c).map_err(|e| e.to_string())?, 0).map_err(|e| e.to_string())?;
            return Ok((vec![segs], false));
        }
    }
    let cp = int(c, 3).map_err(|e| e.to_string())?;
    let segs = r.curve(r.entry(cp, c).map_err(|e| e.to_string())?, 0).map_err(|e| e.to_string())?;
    Ok((vec![fit(on, &segs)?], true))
}
