//! Curves and surfaces as objects of the document's lists: what adding, deleting, duplicating, renaming
//! and moving one needs, once for both kinds.

use ratbez_core::document::{curve_path, surface_path, CurveDoc, Document, PatchDoc, SurfaceDoc};

use super::coords::{point_of, set_coords};
use super::history::Part;

/// A curve or a surface of the document.
pub trait Element: Clone + PartialEq {
    /// `curve` or `surface`, for messages.
    const KIND: &'static str;
    /// The history part of the whole list.
    const LIST: Part;
    /// The document's list of these.
    fn list(doc: &Document) -> &Vec<Self>;
    /// The same, to change.
    fn list_mut(doc: &mut Document) -> &mut Vec<Self>;
    /// Validate element `i` of the list.
    fn validate(&self, i: usize) -> Result<(), String>;
    /// Its name.
    fn name_mut(&mut self) -> &mut String;
    /// Every control point moved by `by`.
    fn translate(&mut self, by: [f64; 3]);
}

fn shift(q: &mut Vec<f64>, by: [f64; 3]) {
    let p = point_of(q);
    set_coords(q, [p[0] + by[0], p[1] + by[1], p[2] + by[2]]);
}

impl Element for CurveDoc {
    const KIND: &'static str = "curve";
    const LIST: Part = Part::Curves;
    fn list(doc: &Document) -> &Vec<Self> {
        &doc.curves
    }
    fn list_mut(doc: &mut Document) -> &mut Vec<Self> {
        &mut doc.curves
    }
    fn validate(&self, i: usize) -> Result<(), String> {
        let path = curve_path(i, self);
        self.to_composite(&path).map_err(|e| e.to_string())?;
        match &self.fairing {
            Some(f) => f.validate(&path.field("fairing"), self).map_err(|e| e.to_string()),
            None => Ok(()),
        }
    }
    fn name_mut(&mut self) -> &mut String {
        &mut self.name
    }
    fn translate(&mut self, by: [f64; 3]) {
        self.segments.iter_mut().flat_map(|s| s.points.iter_mut()).for_each(|q| shift(q, by));
    }
}

impl Element for SurfaceDoc {
    const KIND: &'static str = "surface";
    const LIST: Part = Part::Surfaces;
    fn list(doc: &Document) -> &Vec<Self> {
        &doc.surfaces
    }
    fn list_mut(doc: &mut Document) -> &mut Vec<Self> {
        &mut doc.surfaces
    }
    fn validate(&self, i: usize) -> Result<(), String> {
        self.to_surface(&surface_path(i, self)).map(|_| ()).map_err(|e| e.to_string())
    }
    fn name_mut(&mut self) -> &mut String {
        &mut self.name
    }
    fn translate(&mut self, by: [f64; 3]) {
        for p in &mut self.patches {
            match p {
                PatchDoc::Tensor { points, .. } => points.iter_mut().flatten().for_each(|q| shift(q, by)),
                PatchDoc::Triangle { points, .. } => points.iter_mut().for_each(|q| shift(q, by)),
            }
        }
    }
}
