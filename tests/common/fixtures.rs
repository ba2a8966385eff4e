//! Generated documents for the tests and the batch benches (built in code, not stored).

/// `n` quintic arches (the Fig. 15 set-up's top segment, mirrored for odd k, shifted by 8k) with varied
/// weights: a document generated here, not stored.
pub fn quintic_arches(n: usize) -> String {
    let p = [(-4.0, 1.0), (-4.0, 3.0), (-1.5, 4.0), (1.5, 4.0), (4.0, 3.0), (4.0, 1.0)];
    let segs: Vec<String> = (0..n)
        .map(|k| {
            let s = if k % 2 == 0 { 1.0 } else { -1.0 };
            let points: Vec<String> =
                p.iter().map(|(x, y)| format!("[{}, {}]", x + 8.0 * k as f64, 1.0 + s * (y - 1.0))).collect();
            let w: Vec<String> = (0..6).map(|i| format!("{}", 1.0 + 0.1 * ((k * 7 + i * 3) % 5) as f64)).collect();
            format!(r#"{{ "points": [{}], "weights": [{}] }}"#, points.join(", "), w.join(", "))
        })
        .collect();
    format!(r#"{{ "ratbez": 1, "curves": [ {{ "name": "arches", "segments": [{}] }} ] }}"#, segs.join(",\n"))
}

/// One surface of `n` separate skewed bicubics (no grid: each patch faired on its own; the designer-like
/// patch of the surface tests, heights and weights varied with k) under `criterion` (`None`: the default,
/// plate): a document generated here, not stored.
pub fn bicubic_patches(n: usize, criterion: Option<&str>) -> String {
    let patches: Vec<String> = (0..n)
        .map(|k| {
            let h = 0.2 + 0.02 * (k % 4) as f64;
            let rows: Vec<String> = (0..4)
                .map(|i| {
                    let row: Vec<String> = (0..4)
                        .map(|j| {
                            let (x, y) = (i as f64 + 0.3 * j as f64 + 4.0 * k as f64, j as f64 + 0.1 * (i * i) as f64);
                            let z = h * (i * (3 - i) * j) as f64 + 0.03 * ((k + i + 2 * j) % 3) as f64;
                            format!("[{x}, {y}, {z}]")
                        })
                        .collect();
                    format!("[{}]", row.join(", "))
                })
                .collect();
            let w: Vec<String> = (0..4)
                .map(|i| {
                    let e = if i == 0 || i == 3 { 1.0 } else { 1.0 + 0.1 * ((k + i) % 3) as f64 };
                    format!("[{e}, {}, {}, {e}]", 1.0 + 0.1 * ((k + i) % 3) as f64, 1.0 + 0.05 * i as f64)
                })
                .collect();
            format!(r#"{{ "type": "tensor", "points": [{}], "weights": [{}] }}"#, rows.join(", "), w.join(", "))
        })
        .collect();
    let fairing = criterion.map_or(String::new(), |c| format!(r#", "fairing": {{ "criterion": "{c}" }}"#));
    format!(
        r#"{{ "ratbez": 1, "surfaces": [ {{ "name": "patches", "patches": [{}]{fairing} }} ] }}"#,
        patches.join(",\n")
    )
}
