//! The document's curves and surfaces, validated once per change: drawing, picking and read-outs read
//! these instead of re-building them from the JSON arrays every frame. A segment or surface is rebuilt
//! only when its document entry changed, so a drag revalidates the segments it moves.

use ratbez_core::curve::RationalBezier;
use ratbez_core::document::{curve_path, surface_path, Document, SegmentDoc, Surface, SurfaceDoc};

/// The validated geometry of one document revision.
#[derive(Debug, Clone, Default)]
pub struct Geometry {
    revision: Option<u64>,
    /// Per curve, per segment: its entry and the segment (`None` where it does not validate).
    curves: Vec<Vec<(SegmentDoc, Option<RationalBezier>)>>,
    surfaces: Vec<(SurfaceDoc, Option<Surface>)>,
    /// Segments and surfaces validated by the last [`Geometry::update`] (tests and benchmarks).
    pub rebuilt: usize,
}

impl Geometry {
    /// The revision the geometry is at.
    pub fn revision(&self) -> Option<u64> {
        self.revision
    }

    /// Bring the geometry to `revision` of `doc` (nothing to do when it is there already). `changed`, when
    /// known, lists the only (curve, segment) entries that changed since the geometry's revision: then only
    /// those are compared and rebuilt, so a drag on a long curve costs what its segments cost.
    pub fn update(&mut self, doc: &Document, revision: u64, changed: Option<&[(usize, usize)]>) {
        if self.revision == Some(revision) {
            return;
        }
        let known = self.revision.is_some() && changed.is_some();
        self.revision = Some(revision);
        if let (true, Some(changed)) = (known, changed) {
            let mut rebuilt = 0;
            for &(ci, si) in changed {
                let Some(c) = doc.curves.get(ci) else { continue };
                let (Some(s), Some(entry)) = (c.segments.get(si), self.curves.get_mut(ci).and_then(|v| v.get_mut(si)))
                else {
                    continue;
                };
                if entry.0 != *s {
                    rebuilt += 1;
                    *entry = (s.clone(), s.to_segment(si, &curve_path(ci, c).segment(si)).ok());
                }
            }
            self.rebuilt = rebuilt;
            return;
        }
        let mut rebuilt = 0;
        self.curves.resize_with(doc.curves.len(), Vec::new);
        for (ci, (c, cached)) in doc.curves.iter().zip(&mut self.curves).enumerate() {
            cached.truncate(c.segments.len());
            for (si, s) in c.segments.iter().enumerate() {
                let mut build = || {
                    rebuilt += 1;
                    s.to_segment(si, &curve_path(ci, c).segment(si)).ok()
                };
                match cached.get_mut(si) {
                    Some(entry) if entry.0 == *s => {}
                    Some(entry) => *entry = (s.clone(), build()),
                    None => cached.push((s.clone(), build())),
                }
            }
        }
        self.surfaces.truncate(doc.surfaces.len());
        for (i, s) in doc.surfaces.iter().enumerate() {
            let mut build = || {
                rebuilt += 1;
                s.to_surface(&surface_path(i, s)).ok()
            };
            match self.surfaces.get_mut(i) {
                Some(entry) if entry.0 == *s => {}
                Some(entry) => *entry = (s.clone(), build()),
                None => self.surfaces.push((s.clone(), build())),
            }
        }
        self.rebuilt = rebuilt;
    }

    /// Segment `si` of curve `ci`, if it exists and validates.
    pub fn segment(&self, ci: usize, si: usize) -> Option<&RationalBezier> {
        self.curves.get(ci)?.get(si)?.1.as_ref()
    }

    /// The valid segments of curve `ci` with their indices.
    pub fn segments(&self, ci: usize) -> impl Iterator<Item = (usize, &RationalBezier)> {
        self.curves.get(ci).into_iter().flatten().enumerate().filter_map(|(si, e)| Some((si, e.1.as_ref()?)))
    }

    /// Surface `i`, if it exists and validates.
    pub fn surface(&self, i: usize) -> Option<&Surface> {
        self.surfaces.get(i)?.1.as_ref()
    }
}
