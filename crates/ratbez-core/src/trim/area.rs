//! Surface area over a trimmed region: ∫∫_R ‖Xu × Xv‖ du dv.
//!
//! The surface is smooth inside each cell of its parameter space (a knot span pair, a patch), so the
//! region is clipped to each cell, then to a 4 × 4 grid of sub-cells, and integrated there triangle by
//! triangle with a 6 × 6 Gauss rule (exact for area elements that are polynomials of degree 10). The
//! polygons follow the loops to [`super::REGION_TOL`], which bounds the error for any trimmed region.

use glam::DVec2;

use super::region::Region;
use crate::bspline::BSplineSurface;
use crate::patch::{PatchGrid, TensorPatch};

/// Sub-cells per cell and direction, and the Gauss rule on each triangle.
const SUB: usize = 4;
const RULE: usize = 6;

/// A cell of a surface's parameter space, the surface smooth inside it: its rectangle
/// [[u0, u1], [v0, v1]] and a key the surface uses to evaluate there (a knot span pair, a patch index).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AreaCell {
    /// The rectangle.
    pub rect: [[f64; 2]; 2],
    /// The surface's key for it.
    pub key: [usize; 2],
}

/// A surface whose area element can be evaluated cell by cell over its parameter space.
pub trait AreaElement {
    /// The cells of the parameter space.
    fn cells(&self) -> Vec<AreaCell>;

    /// ‖Xu × Xv‖ at (u, v) of the cell with this key.
    fn area_element(&self, key: [usize; 2], u: f64, v: f64) -> f64;

    /// The area of the whole surface.
    fn area(&self) -> f64 {
        self.cells().iter().map(|c| cell_area(self, c, &Region::new(vec![rect_loop(c.rect)]))).sum()
    }
}

impl Region {
    /// ∫∫ ‖Xu × Xv‖ du dv over the part of the region inside `surface`'s parameter space.
    pub fn area(&self, surface: &(impl AreaElement + ?Sized)) -> f64 {
        surface.cells().iter().map(|c| cell_area(surface, c, self)).sum()
    }
}

/// The region's area in one cell.
fn cell_area<S: AreaElement + ?Sized>(surface: &S, cell: &AreaCell, region: &Region) -> f64 {
    let in_cell = region.clipped(cell.rect);
    if in_cell.loops().is_empty() {
        return 0.0;
    }
    let [[u0, u1], [v0, v1]] = cell.rect;
    let (du, dv) = ((u1 - u0) / SUB as f64, (v1 - v0) / SUB as f64);
    let mut f = |p: DVec2| surface.area_element(cell.key, p.x, p.y);
    let mut total = 0.0;
    for i in 0..SUB {
        for j in 0..SUB {
            let (a, b) = (u0 + du * i as f64, v0 + dv * j as f64);
            let sub = [[a, if i + 1 == SUB { u1 } else { a + du }], [b, if j + 1 == SUB { v1 } else { b + dv }]];
            total += in_cell.clipped(sub).integrate(&mut f, RULE);
        }
    }
    total
}

/// A rectangle as a counter-clockwise polygon.
pub(super) fn rect_loop([[u0, u1], [v0, v1]]: [[f64; 2]; 2]) -> Vec<DVec2> {
    vec![DVec2::new(u0, v0), DVec2::new(u1, v0), DVec2::new(u1, v1), DVec2::new(u0, v1)]
}

impl AreaElement for BSplineSurface {
    /// Every pair of non-empty knot spans, keyed by their knot indices.
    fn cells(&self) -> Vec<AreaCell> {
        let (su, sv) = (self.spans(0), self.spans(1));
        su.iter().flat_map(|&(ku, a)| sv.iter().map(move |&(kv, b)| AreaCell { rect: [a, b], key: [ku, kv] })).collect()
    }

    fn area_element(&self, key: [usize; 2], u: f64, v: f64) -> f64 {
        let d = self.partials_in_span(key, u, v);
        d[1].cross(d[2]).length()
    }
}

impl AreaElement for TensorPatch {
    /// The patch's domain.
    fn cells(&self) -> Vec<AreaCell> {
        vec![AreaCell { rect: self.domain(), key: [0, 0] }]
    }

    fn area_element(&self, _key: [usize; 2], u: f64, v: f64) -> f64 {
        let [[u0, u1], [v0, v1]] = self.domain();
        let d = self.partials_to((u - u0) / (u1 - u0), (v - v0) / (v1 - v0), 1);
        d.du().cross(d.dv()).length()
    }
}

impl AreaElement for PatchGrid {
    /// Patch (r, c) on [c, c + 1] × [r, r + 1] (row-major, columns along u).
    fn cells(&self) -> Vec<AreaCell> {
        let cols = self.cols();
        (0..self.patches().len())
            .map(|k| {
                let (r, c) = ((k / cols) as f64, (k % cols) as f64);
                AreaCell { rect: [[c, c + 1.0], [r, r + 1.0]], key: [k, 0] }
            })
            .collect()
    }

    fn area_element(&self, [cell, _]: [usize; 2], u: f64, v: f64) -> f64 {
        let cols = self.cols();
        let p = &self.patches()[cell];
        let (r, c) = ((cell / cols) as f64, (cell % cols) as f64);
        let [[u0, u1], [v0, v1]] = p.domain();
        let d = p.partials_to(u - c, v - r, 1);
        // d/du of the grid's parameter is the patch's d/ds: its domain's length times its own d/du.
        d.du().cross(d.dv()).length() * (u1 - u0).abs() * (v1 - v0).abs()
    }
}
