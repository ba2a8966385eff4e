//! Document points as `[x, y]` (in the plane z = 0) or `[x, y, z]`, read and written.

/// Write `to` into a document point, keeping a 2-D point 2-D while it stays in z = 0.
pub fn set_coords(q: &mut Vec<f64>, to: [f64; 3]) {
    *q = if q.len() == 2 && to[2] == 0.0 { vec![to[0], to[1]] } else { to.to_vec() };
}

/// A document point as [x, y, z] (z = 0 for a 2-D point; NaN for a malformed one, which validation refuses).
pub fn point_of(q: &[f64]) -> [f64; 3] {
    match q {
        [x, y] => [*x, *y, 0.0],
        [x, y, z] => [*x, *y, *z],
        _ => [f64::NAN; 3],
    }
}
