//! The model ↔ screen transform, in one place. The view looks at the plane of two model axes (xy, yz or
//! xz); screen y grows downwards, model y upwards.

/// A 2-D view: which model axes are shown, the model point at the screen centre, pixels per model unit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct View {
    pub axes: (usize, usize),
    pub center: [f64; 2],
    pub scale: f64,
    /// The screen point (pixels) of the view centre.
    pub origin: [f64; 2],
}

impl View {
    /// A view that fits the model box [lo, hi] (in the two view axes) into a `width` × `height` screen
    /// rectangle at `origin` (its top-left corner) with `margin` pixels around.
    pub fn fit(
        axes: (usize, usize),
        lo: [f64; 2],
        hi: [f64; 2],
        origin: [f64; 2],
        width: f64,
        height: f64,
        margin: f64,
    ) -> View {
        let w = (hi[0] - lo[0]).max(1e-9);
        let h = (hi[1] - lo[1]).max(1e-9);
        let scale = ((width - 2.0 * margin) / w).min((height - 2.0 * margin) / h).max(1e-9);
        View {
            axes,
            center: [0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1])],
            scale,
            origin: [origin[0] + 0.5 * width, origin[1] + 0.5 * height],
        }
    }

    /// Screen position of a model point.
    pub fn to_screen(&self, p: [f64; 3]) -> [f64; 2] {
        let (a, b) = self.axes;
        [self.origin[0] + (p[a] - self.center[0]) * self.scale, self.origin[1] - (p[b] - self.center[1]) * self.scale]
    }

    /// Model point of a screen position, keeping the coordinate off the view plane from `base`.
    pub fn to_model(&self, s: [f64; 2], base: [f64; 3]) -> [f64; 3] {
        let (a, b) = self.axes;
        let mut p = base;
        p[a] = self.center[0] + (s[0] - self.origin[0]) / self.scale;
        p[b] = self.center[1] - (s[1] - self.origin[1]) / self.scale;
        p
    }

    /// Zoom by `factor` about the screen point `at` (the model point under it stays put).
    pub fn zoom_about(&mut self, at: [f64; 2], factor: f64) {
        let before = self.to_model(at, [0.0; 3]);
        self.scale *= factor;
        let after = self.to_model(at, [0.0; 3]);
        let (a, b) = self.axes;
        self.center[0] += before[a] - after[a];
        self.center[1] += before[b] - after[b];
    }

    /// Pan by a screen displacement.
    pub fn pan(&mut self, d: [f64; 2]) {
        self.center[0] -= d[0] / self.scale;
        self.center[1] += d[1] / self.scale;
    }

    /// The normal of the view plane.
    pub fn plane(&self) -> ratbez_core::DVec3 {
        view_plane(self)
    }

    /// `p` on the grid when snapping is on.
    pub fn snapped(&self, on: bool, mut p: [f64; 3]) -> [f64; 3] {
        if on {
            let step = grid_step(self);
            let (a, b) = self.axes;
            p[a] = (p[a] / step).round() * step;
            p[b] = (p[b] / step).round() * step;
        }
        p
    }
}

/// Pick radius, pixels.
pub const PICK: f32 = 9.0;

/// The grid spacing for a view: a power of ten times 1, 2 or 5, at least 24 pixels.
pub fn grid_step(view: &View) -> f64 {
    let min = 24.0 / view.scale;
    let p = 10f64.powf(min.log10().floor());
    [1.0, 2.0, 5.0, 10.0].iter().map(|m| m * p).find(|s| *s >= min).unwrap_or(10.0 * p)
}

/// The normal of the view plane.
pub fn view_plane(view: &View) -> ratbez_core::DVec3 {
    let (a, b) = view.axes;
    ratbez_core::DVec3::from_array(std::array::from_fn(|k| if k != a && k != b { 1.0 } else { 0.0 }))
}
