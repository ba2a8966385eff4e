//! A trim's region as polygons: inside tests, clipping to a parameter rectangle, integrals over it.

use glam::DVec2;

/// The region inside a trim's loops, each loop a closed polygon in (u, v).
#[derive(Debug, Clone, PartialEq)]
pub struct Region {
    loops: Vec<Vec<DVec2>>,
    /// +1 or −1 per loop: the sign that makes Σ sign·(winding number of the loop) the region's indicator
    /// (the loop's orientation times (−1)^(how many other loops hold it)). Loops that do not cross each
    /// other (an outer loop and its holes) make that sum the even–odd rule exactly.
    signs: Vec<f64>,
}

impl Region {
    /// The region of these closed polygons (each without its closing point); a polygon of fewer than three
    /// points bounds nothing and is left out.
    pub fn new(mut loops: Vec<Vec<DVec2>>) -> Region {
        loops.retain(|l| l.len() >= 3);
        let signs = (0..loops.len())
            .map(|k| {
                let depth = (0..loops.len()).filter(|&j| j != k && crossings(&loops[j], loops[k][0]) % 2 == 1).count();
                let orientation = signed_area(&loops[k]).signum();
                if depth % 2 == 0 {
                    orientation
                } else {
                    -orientation
                }
            })
            .collect();
        Region { loops, signs }
    }

    /// The polygons.
    pub fn loops(&self) -> &[Vec<DVec2>] {
        &self.loops
    }

    /// Whether (u, v) is inside (the even–odd rule over all loops).
    pub fn contains(&self, p: DVec2) -> bool {
        self.loops.iter().map(|l| crossings(l, p)).sum::<usize>() % 2 == 1
    }

    /// The region's area in the (u, v) plane.
    pub fn parameter_area(&self) -> f64 {
        self.loops.iter().zip(&self.signs).map(|(l, s)| s * signed_area(l)).sum()
    }

    /// The region within the rectangle `[[u0, u1], [v0, v1]]`: each loop clipped to it, with its sign.
    pub fn clipped(&self, rect: [[f64; 2]; 2]) -> Region {
        let (mut loops, mut signs) = (Vec::new(), Vec::new());
        for (l, &s) in self.loops.iter().zip(&self.signs) {
            let c = clip(l, rect);
            if c.len() >= 3 {
                loops.push(c);
                signs.push(s);
            }
        }
        Region { loops, signs }
    }

    /// ∫ f du dv over the region, each loop's winding number integrated as a fan of signed triangles, each
    /// triangle by an n × n Gauss–Legendre rule on the collapsed square (exact for polynomials of degree
    /// 2n − 2 in u and v). Accurate where f is smooth over each loop's bounding box: clip the region to
    /// cells where it is first ([`Region::clipped`]).
    pub fn integrate(&self, f: &mut impl FnMut(DVec2) -> f64, n: usize) -> f64 {
        let (x, w) = crate::gauss::rule(n);
        // The rule moved to [0, 1].
        let nodes: Vec<(f64, f64)> = x.iter().zip(w).map(|(x, w)| (0.5 * (x + 1.0), 0.5 * w)).collect();
        let mut total = 0.0;
        for (l, s) in self.loops.iter().zip(&self.signs) {
            let a = l[0];
            for k in 1..l.len() - 1 {
                let (e1, e2) = (l[k] - a, l[k + 1] - a);
                let det = e1.perp_dot(e2);
                if det == 0.0 {
                    continue;
                }
                // (r, t) ∈ [0, 1]² ↦ a + r((1 − t) e1 + t e2), Jacobian r·det.
                let mut sum = 0.0;
                for &(r, wr) in &nodes {
                    for &(t, wt) in &nodes {
                        sum += wr * wt * r * f(a + r * (e1 * (1.0 - t) + e2 * t));
                    }
                }
                total += s * det * sum;
            }
        }
        total
    }
}

/// How many edges of the closed polygon cross the ray from `p` towards +u (half-open in v, so a vertex on
/// the ray counts once).
fn crossings(poly: &[DVec2], p: DVec2) -> usize {
    let n = poly.len();
    (0..n)
        .filter(|&i| {
            let (a, b) = (poly[i], poly[(i + 1) % n]);
            (a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x)
        })
        .count()
}

/// The signed area of a closed polygon (positive counter-clockwise).
pub(crate) fn signed_area(poly: &[DVec2]) -> f64 {
    let n = poly.len();
    0.5 * (0..n).map(|i| poly[i].perp_dot(poly[(i + 1) % n])).sum::<f64>()
}

/// Sutherland–Hodgman clipping of a closed polygon (any shape) to a rectangle: the result's winding number
/// is the polygon's inside the rectangle and 0 outside (it may run along the rectangle's sides twice, which
/// integrates to nothing).
fn clip(poly: &[DVec2], [[u0, u1], [v0, v1]]: [[f64; 2]; 2]) -> Vec<DVec2> {
    let mut out = poly.to_vec();
    // Each side as (axis, bound, keep-greater).
    for (axis, bound, greater) in [(0, u0, true), (0, u1, false), (1, v0, true), (1, v1, false)] {
        if out.is_empty() {
            break;
        }
        let inside = |p: DVec2| if greater { p[axis] >= bound } else { p[axis] <= bound };
        let input = std::mem::take(&mut out);
        for i in 0..input.len() {
            let (a, b) = (input[i], input[(i + 1) % input.len()]);
            match (inside(a), inside(b)) {
                (true, true) => out.push(b),
                (true, false) => out.push(cross_at(a, b, axis, bound)),
                (false, true) => {
                    out.push(cross_at(a, b, axis, bound));
                    out.push(b);
                }
                (false, false) => {}
            }
        }
    }
    out
}

/// Where the segment a–b meets the line `p[axis] = bound` (exactly on it in that coordinate).
fn cross_at(a: DVec2, b: DVec2, axis: usize, bound: f64) -> DVec2 {
    let t = (bound - a[axis]) / (b[axis] - a[axis]);
    let mut p = a + (b - a) * t;
    p[axis] = bound;
    p
}
