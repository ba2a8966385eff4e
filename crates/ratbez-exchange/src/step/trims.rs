//! A face's bounds as its surface's trim: every EDGE_LOOP of an ADVANCED_FACE (FACE_OUTER_BOUND and
//! FACE_BOUND alike: the region is inside an odd number of loops) becomes a loop of curves in the
//! surface's (u, v).
//!
//! Each edge's curve in (u, v) is its PCURVE on the face's surface (through the edge's SURFACE_CURVE or
//! SEAM_CURVE), cut at the parameters where the surface at the pcurve meets the edge's vertices; a seam's
//! two pcurves are told apart by which one continues the loop. Where the file has only the 3-D edge, the
//! pcurve is computed by point inversion onto the surface within [`crate::pcurve::FIT_TOL`]; likewise where a
//! pcurve misses the edge's vertices by more than [`crate::pcurve::PCURVE_TOL`].

use glam::DVec3;
use ratbez_core::curve::RationalBezier;

use super::entities::{Entity, Model};
use crate::error::Result;
use crate::nurbs::line;
use crate::pcurve::{between, bridge_poles, fit, OnSurface, PCURVE_TOL, VERTEX_TOL};
use crate::pieces::reversed;

/// An edge of a loop: its curve in (u, v) and its EDGE_CURVE (none for a bridged pole).
type LoopEdge = (Vec<RationalBezier>, Option<u64>);

/// A face's trim and how many of its edges had no pcurve in the file (computed by inversion).
pub struct FaceTrim {
    /// The loops, each a list of edges, each edge's curve in (u, v) as segments (the document keeps one
    /// trim curve per edge, and export writes one edge per trim curve).
    pub edges: Vec<Vec<Vec<RationalBezier>>>,
    /// The file's EDGE_CURVE of each of them (none for a collapsed side ratbez bridged): faces sharing an
    /// edge name the same one.
    pub ids: Vec<Vec<Option<u64>>>,
    /// Edges whose pcurve ratbez computed.
    pub fitted: usize,
}

impl Model<'_> {
    /// The trim of `face` (ADVANCED_FACE or FACE_SURFACE) on its B-spline surface, entity `sid`, or why
    /// there is none.
    pub fn face_trim(&self, face: &Entity, sid: u64, on: &OnSurface) -> std::result::Result<FaceTrim, String> {
        let name = face.name();
        let mut loops: Vec<Vec<LoopEdge>> = Vec::new();
        let mut fitted = 0;
        for b in face.references(name, 1).map_err(|e| e.to_string())? {
            let bound = self.get(b, face).map_err(|e| e.to_string())?;
            let lp = bound.reference(bound.name(), 1).and_then(|l| self.get(l, &bound)).map_err(|e| e.to_string())?;
            match lp.name() {
                // A loop of one vertex (a cone's apex) bounds no area.
                "VERTEX_LOOP" => continue,
                "EDGE_LOOP" => loops.push(self.edge_loop(&lp, sid, on, &mut fitted)?),
                other => return Err(format!("a face bounded by a {other}")),
            }
        }
        if loops.is_empty() {
            return Err("a face without an edge loop".into());
        }
        let ids = loops.iter().map(|l| l.iter().map(|e| e.1).collect()).collect();
        let edges = loops.into_iter().map(|l| l.into_iter().map(|e| e.0).collect()).collect();
        Ok(FaceTrim { edges, ids, fitted })
    }

    /// One EDGE_LOOP as its edges' (u, v) curves in the loop's order and sense.
    fn edge_loop(
        &self,
        lp: &Entity,
        sid: u64,
        on: &OnSurface,
        fitted: &mut usize,
    ) -> std::result::Result<Vec<LoopEdge>, String> {
        let (mut options, mut ids) = (Vec::new(), Vec::new());
        for r in lp.references("EDGE_LOOP", 1).map_err(|e| e.to_string())? {
            let oe = self.get(r, lp).map_err(|e| e.to_string())?;
            let (pieces, computed) = self.oriented_edge(&oe, sid, on).map_err(|e| format!("{}: {e}", oe.label()))?;
            *fitted += usize::from(computed);
            options.push(pieces);
            ids.push(oe.reference("ORIENTED_EDGE", 3).ok());
        }
        if options.is_empty() {
            return Err(format!("{}: an edge loop of no edges", lp.label()));
        }
        Ok(bridge_poles(choose_chain(&options).into_iter().zip(ids).collect(), on))
    }

    /// An ORIENTED_EDGE's candidate curves in (u, v), in the loop's sense (two for a seam), and whether
    /// they were computed (no pcurve in the file).
    fn oriented_edge(
        &self,
        oe: &Entity,
        sid: u64,
        on: &OnSurface,
    ) -> std::result::Result<(Vec<Vec<RationalBezier>>, bool), String> {
        let err = |e: crate::error::ExchangeError| e.to_string();
        let edge = self.get(oe.reference("ORIENTED_EDGE", 3).map_err(err)?, oe).map_err(err)?;
        let forward = oe.boolean("ORIENTED_EDGE", 4).map_err(err)?;
        let v0 = self.vertex(edge.reference("EDGE_CURVE", 1).map_err(err)?, &edge).map_err(err)?;
        let v1 = self.vertex(edge.reference("EDGE_CURVE", 2).map_err(err)?, &edge).map_err(err)?;
        let geom = self.get(edge.reference("EDGE_CURVE", 3).map_err(err)?, &edge).map_err(err)?;
        let same = edge.boolean("EDGE_CURVE", 4).map_err(err)?;
        // The vertices in the order the geometry runs.
        let ends = if same { [v0, v1] } else { [v1, v0] };
        let image = |p: DVec3| on.point(p.truncate());
        let mut out = Vec::new();
        // A pcurve that misses the edge's vertices is the file's error (OpenCASCADE's ShapeFix recomputes
        // it): the edge's curve in (u, v) is then computed from its 3-D curve, as where there is none.
        for pc in self.pcurves(&geom, sid, on).map_err(err)? {
            if let Ok(piece) = between(&pc, &image, ends, PCURVE_TOL * on.size) {
                out.push(piece);
            }
        }
        let computed = out.is_empty();
        if computed {
            let segs = self.curve(&geom).map_err(err)?;
            let piece = between(&segs, &|p| p, ends, VERTEX_TOL * on.size)?;
            out.push(fit(on, &piece)?);
        }
        if forward != same {
            out = out.iter().map(|c| reversed(c)).collect();
        }
        Ok((out, computed))
    }

    /// The pcurves of an edge's geometry on surface `sid`, as segments in (u, v).
    fn pcurves(&self, geom: &Entity, sid: u64, on: &OnSurface) -> Result<Vec<Vec<RationalBezier>>> {
        let name = geom.name();
        let candidates = match name {
            "SURFACE_CURVE" | "SEAM_CURVE" => geom.references(name, 2)?,
            "PCURVE" => vec![geom.id],
            _ => return Ok(Vec::new()),
        };
        let mut out = Vec::new();
        for c in candidates {
            let p = self.get(c, geom)?;
            if p.name() != "PCURVE" || p.reference("PCURVE", 1)? != sid {
                continue;
            }
            let rep = self.get(p.reference("PCURVE", 2)?, &p)?;
            let Some(&item) = rep.references(rep.name(), 1)?.first() else { continue };
            out.push(self.parameter_curve(&self.get(item, &rep)?, on)?);
        }
        Ok(out)
    }

    /// A curve of (u, v): coordinates are parameters, not lengths (no unit). An unbounded LINE is its part
    /// over the surface's domain, widened by a tenth each way.
    fn parameter_curve(&self, c: &Entity, on: &OnSurface) -> Result<Vec<RationalBezier>> {
        let unit = Model { ex: self.ex, length: 1.0, angle: self.angle };
        if c.name() != "LINE" {
            return unit.curve(c);
        }
        let (p, d) = unit.line(c)?;
        let dom = on.surface.domain();
        let (mut t0, mut t1) = (f64::NEG_INFINITY, f64::INFINITY);
        for (axis, [lo, hi]) in dom.iter().enumerate() {
            let pad = 0.1 * (hi - lo);
            if d[axis] != 0.0 {
                let (a, b) = ((lo - pad - p[axis]) / d[axis], (hi + pad - p[axis]) / d[axis]);
                (t0, t1) = (t0.max(a.min(b)), t1.min(a.max(b)));
            }
        }
        if t0 >= t1 || !t0.is_finite() || !t1.is_finite() {
            return Err(c.err("a LINE in (u, v) that misses the surface's domain"));
        }
        Ok(vec![line(p + d * t0, p + d * t1, [t0, t1], &c.label())?])
    }
}

/// One curve per edge: where an edge has two (a seam), the choice whose chain has the smallest gaps,
/// each later edge taking the candidate that starts nearest the previous end.
fn choose_chain(options: &[Vec<Vec<RationalBezier>>]) -> Vec<Vec<RationalBezier>> {
    let start = |c: &[RationalBezier]| c[0].points()[0];
    let end = |c: &[RationalBezier]| {
        let s = &c[c.len() - 1];
        s.points()[s.degree()]
    };
    let mut best: Option<(f64, Vec<usize>)> = None;
    for first in 0..options[0].len() {
        let mut picks = vec![first];
        let mut gap = 0.0;
        let mut at = end(&options[0][first]);
        for opts in &options[1..] {
            let k = (0..opts.len())
                .min_by(|&i, &j| start(&opts[i]).distance(at).total_cmp(&start(&opts[j]).distance(at)))
                .unwrap_or(0);
            gap += start(&opts[k]).distance(at);
            at = end(&opts[k]);
            picks.push(k);
        }
        gap += at.distance(start(&options[0][first]));
        if best.as_ref().is_none_or(|b| gap < b.0) {
            best = Some((gap, picks));
        }
    }
    let picks = best.map(|b| b.1).unwrap_or_default();
    options.iter().zip(picks).map(|(o, k)| o[k].clone()).collect()
}
