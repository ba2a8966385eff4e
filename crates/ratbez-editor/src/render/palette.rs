//! Every colour the editor draws with, in one place (sRGB, 8 bits a channel).

use super::Rgba;

/// The canvas and 3-D view background.
pub const BACKGROUND: Rgba = [24, 26, 30, 255];

/// Curves: the control polygon.
pub const POLYGON: Rgba = [128, 128, 128, 255];
/// Curves: the curve.
pub const CURVE: Rgba = [240, 240, 240, 255];
/// Curves: the unit-weight "before" ghost.
pub const GHOST: Rgba = [120, 120, 120, 255];
/// Curves: the offset curve's teeth.
pub const TEETH: Rgba = [90, 160, 255, 255];
/// Curves: the offset curve's envelope.
pub const ENVELOPE: Rgba = [140, 200, 255, 255];
/// Control points.
pub const POINT: Rgba = [150, 200, 240, 255];
/// The hovered point.
pub const HOT: Rgba = [255, 220, 0, 255];
/// Selected points.
pub const SELECTED: Rgba = [255, 120, 60, 255];
/// The 2-D grid.
pub const GRID: Rgba = [44, 48, 54, 255];
/// The 2-D axes.
pub const AXIS: Rgba = [70, 76, 86, 255];
/// The two-parameter markers a, b.
pub const MARKER: Rgba = [255, 150, 40, 255];
/// Inflection points.
pub const INFLECTION: Rgba = [255, 100, 200, 255];
/// Curvature extrema.
pub const EXTREMUM: Rgba = [255, 240, 120, 255];
/// The osculating circle.
pub const OSCULATING: Rgba = [200, 200, 120, 255];
/// Weight handles (fairing off).
pub const HANDLE: Rgba = [120, 230, 140, 255];
/// The ring around a control point whose faired weight rests on its bound.
pub const AT_BOUND: Rgba = [255, 140, 40, 255];
/// Alternating segment colours (per-segment colouring of curve and teeth).
pub const SEGMENTS: [Rgba; 4] =
    [[240, 240, 240, 255], [255, 190, 120, 255], [150, 230, 170, 255], [220, 160, 255, 255]];

/// Joint markers: C2, G2, C1, G1, G0, broken.
pub const JOINT_C2: Rgba = [80, 220, 120, 255];
pub const JOINT_G2: Rgba = [80, 210, 210, 255];
pub const JOINT_C1: Rgba = [90, 140, 255, 255];
pub const JOINT_G1: Rgba = [240, 220, 80, 255];
pub const JOINT_G0: Rgba = [255, 150, 60, 255];
pub const JOINT_BROKEN: Rgba = [255, 60, 60, 255];

/// Surfaces: the control net.
pub const NET: Rgba = [150, 150, 150, 255];
/// Surfaces: the offset surface's iso-lines.
pub const OFFSET: Rgba = [140, 200, 255, 255];
/// Surfaces: curvature hairs.
pub const HAIR: Rgba = [255, 150, 60, 255];
/// Surfaces: the unit-weight ghost.
pub const SURFACE_GHOST: Rgba = [110, 110, 110, 255];
/// Surfaces: the ground grid.
pub const GROUND: Rgba = [52, 56, 62, 255];
/// Surfaces: the x, y, z axes.
pub const AXES: [Rgba; 3] = [[220, 80, 80, 255], [80, 200, 90, 255], [90, 130, 240, 255]];

/// Colour maps' stops, RGB in [0, 1]: blue-white-red for signed values.
pub const DIVERGING: [[f64; 3]; 3] = [[0.15, 0.3, 0.85], [0.95, 0.95, 0.95], [0.85, 0.2, 0.15]];
/// A dark-blue-to-yellow ramp for unsigned values.
pub const SEQUENTIAL: [[f64; 3]; 4] = [[0.1, 0.1, 0.45], [0.1, 0.55, 0.75], [0.3, 0.8, 0.45], [0.98, 0.9, 0.2]];

/// Status and read-out text: warnings and errors.
pub const WARNING_TEXT: Rgba = [255, 200, 60, 255];
pub const ERROR_TEXT: Rgba = [255, 90, 90, 255];

/// An egui colour.
pub fn egui_colour(c: Rgba) -> egui::Color32 {
    egui::Color32::from_rgba_unmultiplied(c[0], c[1], c[2], c[3])
}

fn lerp(a: [f64; 3], b: [f64; 3], t: f64) -> [f64; 3] {
    [a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t, a[2] + (b[2] - a[2]) * t]
}

/// A palette interpolated at 1024 levels (colouring 10⁵ vertices a frame by interpolating the stops each
/// time costs a millisecond or two).
fn table(signed: bool) -> &'static [[f64; 3]] {
    static TABLES: std::sync::OnceLock<[Vec<[f64; 3]>; 2]> = std::sync::OnceLock::new();
    let t = TABLES.get_or_init(|| {
        let make = |stops: &[[f64; 3]]| -> Vec<[f64; 3]> {
            (0..1024)
                .map(|i| {
                    let x = i as f64 / 1023.0 * (stops.len() - 1) as f64;
                    let k = (x.floor() as usize).min(stops.len() - 2);
                    lerp(stops[k], stops[k + 1], x - k as f64)
                })
                .collect()
        };
        [make(&SEQUENTIAL), make(&DIVERGING)]
    });
    &t[signed as usize]
}

/// The colour of `value` in `range` (NaN, a singular point, is grey).
/// A value's colour in the range (the diverging palette for signed maps, else the sequential one).
pub fn colour(value: f64, range: [f64; 2], signed: bool) -> [f64; 3] {
    if !value.is_finite() {
        return [0.5, 0.5, 0.5];
    }
    let t = ((value - range[0]) / (range[1] - range[0])).clamp(0.0, 1.0);
    let lut = table(signed);
    lut[((t * (lut.len() - 1) as f64) + 0.5) as usize]
}

pub fn to_rgba(c: [f64; 3], shade: f64) -> Rgba {
    let f = |x: f64| ((x * shade).clamp(0.0, 1.0) * 255.0).round() as u8;
    [f(c[0]), f(c[1]), f(c[2]), 255]
}
