//! View culling and level of detail for the curve scene: a segment whose drawing lies off the canvas is
//! not drawn at all, and a segment that is small on screen is drawn with the samples its size can show.
//!
//! How much a segment shows follows its screen extent (the larger side of its drawing's screen box):
//! - [`Detail::Full`] from [`FULL_PX`]: every sample, control point, tick and marker, as before;
//! - [`Detail::Reduced`] from [`MINIMAL_PX`]: about one sample per [`PX_PER_SAMPLE`] pixels (always the first,
//!   the last and the one with the largest offset, so the comb's peak stays), the end points of the control
//!   polygon and the joint markers;
//! - [`Detail::Minimal`] below: the first, peak and last sample only, drawn as part of one polyline with the
//!   neighbouring small segments of the same colour ([`Run`]), without control points.
//!
//! Hovered and selected points are drawn at every level. A 10,000-segment curve fitted to the window is
//! then a few polylines instead of 150,000 primitives.

use ratbez_core::DVec3;

use super::samples::Entry;
use super::view::View;
use crate::render::{Prim, Rgba};

/// Screen extent (pixels) from which a segment is drawn in full.
pub const FULL_PX: f32 = 24.0;
/// Screen extent below which a segment is drawn with three samples in a shared polyline.
pub const MINIMAL_PX: f32 = 4.0;
/// Pixels per drawn sample at [`Detail::Reduced`].
pub const PX_PER_SAMPLE: f32 = 2.0;
/// Pixels around the canvas in which off-canvas drawing is still built (wide strokes, markers).
const MARGIN: f32 = 16.0;

/// How much of a segment is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Detail {
    /// Off the canvas: nothing.
    Hidden,
    Minimal,
    Reduced,
    Full,
}

/// The screen box [min, max] of what segment `e` draws: its samples, ghost and control points, and the
/// teeth at `offset_scale` when the comb is shown.
pub(super) fn screen_box(e: &Entry, view: &View, offset_scale: Option<f64>) -> [[f32; 2]; 2] {
    let [mut lo, mut hi] = e.bounds;
    if let Some(s) = offset_scale {
        let [olo, ohi] = e.offset_bounds;
        // p + s·o with p in [lo, hi] and o in [olo, ohi] (s ≥ 0) lies in [lo + s·olo, hi + s·ohi].
        let (tlo, thi) = (lo + s * olo, hi + s * ohi);
        (lo, hi) = (lo.min(tlo), hi.max(thi));
    }
    let (a, b) = (view.to_screen(lo.to_array()), view.to_screen(hi.to_array()));
    let (x0, x1) = (a[0].min(b[0]) as f32, a[0].max(b[0]) as f32);
    let (y0, y1) = (a[1].min(b[1]) as f32, a[1].max(b[1]) as f32);
    [[x0, y0], [x1, y1]]
}

/// The level of detail of a segment with screen box `sb` on the canvas [min, min + size].
pub(super) fn detail(sb: [[f32; 2]; 2], [min, size]: [[f32; 2]; 2]) -> Detail {
    let [[x0, y0], [x1, y1]] = sb;
    let off = x1 < min[0] - MARGIN
        || y1 < min[1] - MARGIN
        || x0 > min[0] + size[0] + MARGIN
        || y0 > min[1] + size[1] + MARGIN
        || !(x0.is_finite() && y0.is_finite() && x1.is_finite() && y1.is_finite());
    let extent = (x1 - x0).max(y1 - y0);
    if off {
        Detail::Hidden
    } else if extent >= FULL_PX {
        Detail::Full
    } else if extent >= MINIMAL_PX {
        Detail::Reduced
    } else {
        Detail::Minimal
    }
}

/// The sample indices drawn at `detail` for a segment of `count` samples, screen extent `extent` and
/// largest offset at `peak`, in order.
pub(super) fn sample_indices(count: usize, extent: f32, peak: usize, detail: Detail) -> Vec<usize> {
    let last = count.saturating_sub(1);
    let stride = match detail {
        Detail::Full | Detail::Hidden => 1,
        Detail::Reduced => ((last as f32 * PX_PER_SAMPLE / extent.max(1e-3)).ceil() as usize).max(1),
        Detail::Minimal => last.max(1),
    };
    let mut idx: Vec<usize> = (0..last).step_by(stride).collect();
    idx.push(last);
    if let Err(at) = idx.binary_search(&peak) {
        if peak <= last {
            idx.insert(at, peak);
        }
    }
    idx
}

/// Minimal segments of one colour drawn together: the curve, the envelope of the comb and its teeth, in
/// screen points.
#[derive(Debug, Default)]
pub(super) struct Run {
    colours: Option<[Rgba; 3]>,
    curve: Vec<[f32; 2]>,
    envelope: Vec<[f32; 2]>,
    teeth: Vec<[[f32; 2]; 2]>,
}

/// Append `q` unless it is within half a pixel of the last point (the curve's decimation).
fn push_point(line: &mut Vec<[f32; 2]>, q: [f32; 2]) {
    if line.last().is_none_or(|l| (q[0] - l[0]).powi(2) + (q[1] - l[1]).powi(2) >= 0.25) {
        line.push(q);
    }
}

impl Run {
    /// Add a minimal segment drawn in `colours` (curve, teeth, envelope); `teeth` is the comb's scale
    /// when it is shown. The first, peak and last samples stand for the segment, and of teeth whose bases
    /// are within 1.5 pixels only the longest is kept, so the comb's outline survives the decimation.
    pub(super) fn add(
        &mut self,
        e: &Entry,
        colours: [Rgba; 3],
        teeth: Option<f64>,
        to: &impl Fn(DVec3) -> [f32; 2],
        prims: &mut Vec<Prim>,
    ) {
        let s = &e.samples;
        let idx = sample_indices(s.points.len(), 0.0, e.peak, Detail::Minimal);
        let first = to(s.points[idx[0]]);
        let joined =
            self.curve.last().is_some_and(|l| (first[0] - l[0]).abs() <= 1.0 && (first[1] - l[1]).abs() <= 1.0);
        if self.colours != Some(colours) || !joined {
            self.flush(prims);
            self.colours = Some(colours);
        }
        for &k in &idx {
            push_point(&mut self.curve, to(s.points[k]));
            if let Some(scale) = teeth {
                push_point(&mut self.envelope, to(s.points[k] + s.offsets[k] * scale));
            }
        }
        if let Some(scale) = teeth {
            let p = s.points[e.peak];
            let tooth = [to(p), to(p + s.offsets[e.peak] * scale)];
            let len = |t: &[[f32; 2]; 2]| (t[1][0] - t[0][0]).powi(2) + (t[1][1] - t[0][1]).powi(2);
            match self.teeth.last_mut() {
                Some(last) if (last[0][0] - tooth[0][0]).powi(2) + (last[0][1] - tooth[0][1]).powi(2) < 2.25 => {
                    if len(&tooth) > len(last) {
                        *last = tooth;
                    }
                }
                _ => self.teeth.push(tooth),
            }
        }
    }

    /// Push what the run holds (teeth, envelope, curve: the order a full segment draws them in) and start
    /// afresh.
    pub(super) fn flush(&mut self, prims: &mut Vec<Prim>) {
        let Some([curve, teeth, envelope]) = self.colours.take() else { return };
        if !self.teeth.is_empty() {
            prims.push(Prim::Lines { lines: std::mem::take(&mut self.teeth), width: 1.0, colour: teeth });
        }
        if self.envelope.len() >= 2 {
            prims.push(Prim::Polyline { points: std::mem::take(&mut self.envelope), width: 1.0, colour: envelope });
        }
        if self.curve.len() >= 2 {
            prims.push(Prim::Polyline { points: std::mem::take(&mut self.curve), width: 2.0, colour: curve });
        }
        self.curve.clear();
        self.envelope.clear();
        self.teeth.clear();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sample_indices_keep_the_ends_and_the_peak() {
        assert_eq!(sample_indices(65, 100.0, 7, Detail::Full), (0..65).collect::<Vec<_>>());
        let r = sample_indices(65, 16.0, 37, Detail::Reduced);
        // 64 intervals over 16 px at 2 px a sample: every 8th, plus the peak.
        assert_eq!(r, vec![0, 8, 16, 24, 32, 37, 40, 48, 56, 64]);
        assert_eq!(sample_indices(65, 1.0, 64, Detail::Minimal), vec![0, 64]);
        assert_eq!(sample_indices(65, 1.0, 20, Detail::Minimal), vec![0, 20, 64]);
    }

    #[test]
    fn detail_follows_the_screen_extent_and_the_canvas() {
        let canvas = [[0.0, 0.0], [800.0, 600.0]];
        assert_eq!(detail([[10.0, 10.0], [50.0, 20.0]], canvas), Detail::Full);
        assert_eq!(detail([[10.0, 10.0], [20.0, 15.0]], canvas), Detail::Reduced);
        assert_eq!(detail([[10.0, 10.0], [11.0, 11.0]], canvas), Detail::Minimal);
        assert_eq!(detail([[900.0, 10.0], [950.0, 20.0]], canvas), Detail::Hidden);
        assert_eq!(detail([[-100.0, 10.0], [-20.0, 20.0]], canvas), Detail::Hidden);
        // Partly on the canvas: drawn.
        assert_eq!(detail([[-100.0, 10.0], [10.0, 20.0]], canvas), Detail::Full);
    }
}
