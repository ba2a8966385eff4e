//! Planar faces: a face on a PLANE bounded by three or four straight edges is exactly a bilinear patch
//! through its corners (a triangle: one edge collapsed), in the loop's order. Any other planar face (curved
//! edges, more edges, holes) is a trimmed bilinear patch: a rectangle of the plane and the face's loops.

use glam::{DVec2, DVec3};
use ratbez_core::curve::RationalBezier;
use ratbez_core::patch::TensorPatch;

use super::entities::{Entity, Model};
use crate::error::Result;
use crate::nurbs::line;
use crate::pcurve::{between, VERTEX_TOL};
use crate::pieces::reversed;

impl Model<'_> {
    /// The patch of a planar face, or why there is none.
    pub fn planar_face(&self, face: &Entity) -> Result<std::result::Result<TensorPatch, String>> {
        let name = face.name();
        let bounds = face.references(name, 1)?;
        if bounds.len() != 1 {
            return Ok(Err(format!(
                "a plane face with {} boundaries (holes): ratbez patches are untrimmed",
                bounds.len()
            )));
        }
        let bound = self.get(bounds[0], face)?;
        let lp = self.get(bound.reference(bound.name(), 1)?, &bound)?;
        if lp.name() != "EDGE_LOOP" {
            return Ok(Err(format!("a plane face bounded by a {}", lp.name())));
        }
        let mut corners: Vec<DVec3> = Vec::new();
        let edges = lp.references("EDGE_LOOP", 1)?;
        for r in &edges {
            let oe = self.get(*r, &lp)?;
            let edge = self.get(oe.reference("ORIENTED_EDGE", 3)?, &oe)?;
            let forward = oe.boolean("ORIENTED_EDGE", 4)?;
            let (a, b) = (
                self.vertex(edge.reference("EDGE_CURVE", 1)?, &edge)?,
                self.vertex(edge.reference("EDGE_CURVE", 2)?, &edge)?,
            );
            let geom = self.get(edge.reference("EDGE_CURVE", 3)?, &edge)?;
            if !self.straight(&geom, a, b)? {
                return Ok(Err(format!("a plane face with a curved edge ({})", geom.label())));
            }
            corners.push(if forward { a } else { b });
        }
        let (c0, c1, c2, c3) = match corners[..] {
            [a, b, c] => (a, b, c, c),
            [a, b, c, d] => (a, b, c, d),
            _ => return Ok(Err(format!("a plane face of {} edges (a tensor patch has four)", corners.len()))),
        };
        // On the face's plane, corner for corner (a loop that does not close would not be a face).
        let size = corners.iter().map(|p| p.distance(c0)).fold(0.0, f64::max);
        let n = (c1 - c0).cross(c2 - c0).try_normalize();
        if n.is_none_or(|n| (c3 - c0).dot(n).abs() > 1e-9 * size) {
            return Ok(Err("a plane face whose corners are not in one plane".into()));
        }
        let patch = TensorPatch::new(vec![vec![c0, c3], vec![c1, c2]], vec![vec![1.0; 2]; 2])
            .map_err(|e| face.err(e.to_string()))?;
        Ok(Ok(patch))
    }

    pub(super) fn vertex(&self, id: u64, from: &Entity) -> Result<DVec3> {
        let v = self.get(id, from)?;
        self.point(v.reference("VERTEX_POINT", 1)?, &v)
    }

    /// Whether the edge geometry between `a` and `b` is a straight segment: a LINE, or a curve whose
    /// control points all lie on the line through its ends.
    fn straight(&self, geom: &Entity, a: DVec3, b: DVec3) -> Result<bool> {
        if a == b {
            // A closed edge (a full circle) is not a side of a polygon.
            return Ok(false);
        }
        match geom.name() {
            "LINE" => Ok(true),
            "SURFACE_CURVE" | "SEAM_CURVE" => {
                let c = self.get(geom.reference(geom.name(), 1)?, geom)?;
                self.straight(&c, a, b)
            }
            _ => {
                let Ok(segs) = self.curve(geom) else { return Ok(false) };
                let d = (b - a).normalize_or_zero();
                let len = a.distance(b);
                Ok(segs.iter().flat_map(|s| s.points()).all(|p| (*p - a).cross(d).length() <= 1e-9 * len.max(1e-300)))
            }
        }
    }
}

/// A planar face that is not a three- or four-sided polygon (curved edges, more sides, holes) as a trimmed
/// bilinear patch: the rectangle of the plane (in its placement's axes) around the face's edges, and each
/// loop's edges mapped into the rectangle's (u, v) by the plane's affine chart, which keeps every edge's
/// control points' shape exactly (rational Bézier curves are affine invariant).
pub struct PlanarTrim {
    /// The rectangle's patch (u along the plane's x axis, v along its y).
    pub patch: TensorPatch,
    /// The loops' edges in (u, v).
    pub edges: Vec<Vec<Vec<RationalBezier>>>,
    /// Each edge's EDGE_CURVE in the file.
    pub ids: Vec<Vec<Option<u64>>>,
}

impl Model<'_> {
    /// The trimmed patch of a planar face, or why there is none.
    pub fn planar_trim(&self, face: &Entity) -> std::result::Result<PlanarTrim, String> {
        let err = |e: crate::error::ExchangeError| e.to_string();
        let name = face.name();
        let plane = self.get(face.reference(name, 2).map_err(err)?, face).map_err(err)?;
        let (origin, x, y) = self.placement(plane.reference("PLANE", 1).map_err(err)?, &plane).map_err(err)?;
        let mut loops3 = Vec::new();
        for b in face.references(name, 1).map_err(err)? {
            let bound = self.get(b, face).map_err(err)?;
            let lp = bound.reference(bound.name(), 1).and_then(|l| self.get(l, &bound)).map_err(err)?;
            match lp.name() {
                "VERTEX_LOOP" => continue,
                "EDGE_LOOP" => loops3.push(self.planar_loop(&lp).map_err(|e| format!("{}: {e}", lp.label()))?),
                other => return Err(format!("a face bounded by a {other}")),
            }
        }
        let ids = loops3.iter().map(|l| l.iter().map(|e| Some(e.1)).collect()).collect();
        let loops3: Vec<Vec<Vec<RationalBezier>>> =
            loops3.into_iter().map(|l| l.into_iter().map(|e| e.0).collect()).collect();
        let all = || loops3.iter().flatten().flatten().flat_map(|s: &RationalBezier| s.points().iter().copied());
        let chart = |p: DVec3| DVec2::new((p - origin).dot(x), (p - origin).dot(y));
        let (lo, hi) = all().map(chart).fold((DVec2::INFINITY, DVec2::NEG_INFINITY), |(a, b), q| (a.min(q), b.max(q)));
        let size = hi - lo;
        if loops3.is_empty() || !(size.x > 0.0 && size.y > 0.0) {
            return Err("a plane face without an edge loop of any extent".into());
        }
        let corner = |u: f64, v: f64| origin + x * (lo.x + u * size.x) + y * (lo.y + v * size.y);
        let patch = TensorPatch::new(
            vec![vec![corner(0.0, 0.0), corner(0.0, 1.0)], vec![corner(1.0, 0.0), corner(1.0, 1.0)]],
            vec![vec![1.0; 2]; 2],
        )
        .map_err(|e| e.to_string())?;
        let to_uv = |s: &RationalBezier| {
            let pts = s.points().iter().map(|&p| ((chart(p) - lo) / size).extend(0.0)).collect();
            RationalBezier::with_interval(pts, s.weights().to_vec(), s.interval()).map_err(|e| e.to_string())
        };
        let edges = loops3
            .iter()
            .map(|l| l.iter().map(|e| e.iter().map(to_uv).collect::<std::result::Result<Vec<_>, _>>()).collect())
            .collect::<std::result::Result<Vec<Vec<_>>, _>>()?;
        Ok(PlanarTrim { patch, edges, ids })
    }

    /// An EDGE_LOOP's edges in 3-D, each between its vertices in the loop's sense, with its EDGE_CURVE.
    fn planar_loop(&self, lp: &Entity) -> Result<Vec<(Vec<RationalBezier>, u64)>> {
        let mut out = Vec::new();
        for r in lp.references("EDGE_LOOP", 1)? {
            let oe = self.get(r, lp)?;
            let edge = self.get(oe.reference("ORIENTED_EDGE", 3)?, &oe)?;
            let forward = oe.boolean("ORIENTED_EDGE", 4)?;
            let v0 = self.vertex(edge.reference("EDGE_CURVE", 1)?, &edge)?;
            let v1 = self.vertex(edge.reference("EDGE_CURVE", 2)?, &edge)?;
            let geom = self.get(edge.reference("EDGE_CURVE", 3)?, &edge)?;
            let same = edge.boolean("EDGE_CURVE", 4)?;
            let ends = if same { [v0, v1] } else { [v1, v0] };
            let basis = match geom.name() {
                "SURFACE_CURVE" | "SEAM_CURVE" => self.get(geom.reference(geom.name(), 1)?, &geom)?,
                _ => geom,
            };
            let piece = if basis.name() == "LINE" {
                vec![line(ends[0], ends[1], [0.0, 1.0], &edge.label())?]
            } else {
                let segs = self.curve(&basis)?;
                let size = segs.iter().flat_map(|s| s.points()).map(|p| p.distance(ends[0])).fold(0.0, f64::max);
                between(&segs, &|p| p, ends, VERTEX_TOL * size.max(ends[0].distance(ends[1])))
                    .map_err(|why| edge.err(why))?
            };
            out.push((if forward == same { piece } else { reversed(&piece) }, edge.id));
        }
        Ok(out)
    }
}
