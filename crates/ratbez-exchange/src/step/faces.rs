//! Planar faces: a face on a PLANE bounded by three or four straight edges is exactly a bilinear patch
//! through its corners (a triangle: one edge collapsed), in the loop's order. Other planar faces (curved
//! edges, more edges, holes) have no tensor patch and are named in the report.

use glam::DVec3;
use ratbez_core::patch::TensorPatch;

use super::entities::{Entity, Model};
use crate::error::Result;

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
