//! The 3-D view's orbit camera: it looks at `target` from `distance` along the direction given by `yaw`
//! (about +z) and `pitch` (above the xy plane), z up, with a perspective of vertical field of view `fov`.
//! Projection to the screen and back (a ray through a pixel, and a screen displacement turned into a model
//! displacement in the plane through a point facing the camera) are in one place.

use ratbez_core::DVec3;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    pub target: DVec3,
    pub distance: f64,
    pub yaw: f64,
    pub pitch: f64,
    /// Vertical field of view, radians.
    pub fov: f64,
    /// The screen rectangle: top-left corner and size, pixels.
    pub min: [f64; 2],
    pub size: [f64; 2],
}

/// [`Camera::project`] with its frame precomputed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Projector {
    right: DVec3,
    up: DVec3,
    forward: DVec3,
    eye: DVec3,
    focal: f64,
    centre: [f64; 2],
    near: f64,
}

impl Projector {
    pub fn project(&self, p: DVec3) -> Projected {
        let d = p - self.eye;
        let depth = d.dot(self.forward).max(self.near);
        let k = self.focal / depth;
        Projected { screen: [self.centre[0] + k * d.dot(self.right), self.centre[1] - k * d.dot(self.up)], depth }
    }
}

/// A projected point: screen position and the depth along the view direction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Projected {
    pub screen: [f64; 2],
    pub depth: f64,
}

impl Camera {
    /// A camera that shows the box [lo, hi] whole, from a three-quarter view.
    pub fn fit(lo: DVec3, hi: DVec3, min: [f64; 2], size: [f64; 2]) -> Camera {
        let radius = (0.5 * (hi - lo).length()).max(1e-9);
        let fov = 40f64.to_radians();
        let aspect = (size[0] / size[1].max(1.0)).min(1.0);
        let distance = radius / (0.5 * fov).tan().min((0.5 * fov).tan() * aspect) * 1.15;
        Camera { target: 0.5 * (lo + hi), distance, yaw: -0.9, pitch: 0.55, fov, min, size }
    }

    pub fn eye(&self) -> DVec3 {
        self.target + self.distance * self.back()
    }

    /// From the target towards the eye.
    fn back(&self) -> DVec3 {
        DVec3::new(self.pitch.cos() * self.yaw.cos(), self.pitch.cos() * self.yaw.sin(), self.pitch.sin())
    }

    /// The camera frame: right, up, forward (unit vectors).
    pub fn frame(&self) -> (DVec3, DVec3, DVec3) {
        let f = -self.back();
        let r = f.cross(DVec3::Z).try_normalize().unwrap_or(DVec3::X);
        (r, r.cross(f), f)
    }

    /// Pixels per model unit at depth `depth`.
    fn focal(&self) -> f64 {
        0.5 * self.size[1] / (0.5 * self.fov).tan()
    }

    pub fn project(&self, p: DVec3) -> Projected {
        self.projector().project(p)
    }

    /// The projection with the camera frame worked out once (for projecting many points).
    pub fn projector(&self) -> Projector {
        let (right, up, forward) = self.frame();
        Projector {
            right,
            up,
            forward,
            eye: self.eye(),
            focal: self.focal(),
            centre: [self.min[0] + 0.5 * self.size[0], self.min[1] + 0.5 * self.size[1]],
            near: 1e-9 * self.distance,
        }
    }

    /// The unit direction of the ray from the eye through a screen point.
    pub fn ray(&self, s: [f64; 2]) -> DVec3 {
        let (r, u, f) = self.frame();
        let c = [self.min[0] + 0.5 * self.size[0], self.min[1] + 0.5 * self.size[1]];
        let k = self.focal();
        (f + r * ((s[0] - c[0]) / k) - u * ((s[1] - c[1]) / k)).normalize()
    }

    /// The model point under screen point `s` in the plane through `through` facing the camera (a drag in
    /// the view plane).
    pub fn unproject_in_plane(&self, s: [f64; 2], through: DVec3) -> DVec3 {
        let (_, _, f) = self.frame();
        let ray = self.ray(s);
        let t = (through - self.eye()).dot(f) / ray.dot(f);
        self.eye() + ray * t
    }

    /// Orbit by a screen displacement (pixels).
    pub fn orbit(&mut self, d: [f64; 2]) {
        self.yaw -= d[0] * 0.01;
        self.pitch = (self.pitch + d[1] * 0.01).clamp(-1.55, 1.55);
    }

    /// Pan by a screen displacement: the target moves with the pointer in the view plane.
    pub fn pan(&mut self, d: [f64; 2]) {
        let (r, u, _) = self.frame();
        let k = self.distance / self.focal();
        self.target += (-r * d[0] + u * d[1]) * k;
    }

    /// Zoom (factor > 1 comes closer).
    pub fn zoom(&mut self, factor: f64) {
        self.distance = (self.distance / factor).max(1e-9);
    }
}
