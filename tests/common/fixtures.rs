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
