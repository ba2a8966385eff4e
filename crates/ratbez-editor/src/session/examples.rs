//! The documents File → New from example offers: the editor's default set-up and the thesis examples of
//! `assets/`, built into the editor so it needs no files beside it.

use ratbez_core::document::Document;

/// (what it shows, the document).
pub const EXAMPLES: &[(&str, &str)] = &[
    ("The default: the degree-4 example and a composite cubic", super::DEFAULT_DOCUMENT),
    ("Fig. 11: a cubic segment", include_str!("../../../../assets/fig11-cubic-segment.json")),
    ("Fig. 12: four cubic segments", include_str!("../../../../assets/fig12-cubic-four-segments.json")),
    ("Fig. 13: weights 1, 1, 1, 20", include_str!("../../../../assets/fig13-weights-1-1-1-20.json")),
    ("Fig. 14: the degree-4 example", include_str!("../../../../assets/fig14-degree4.json")),
    ("Fig. 15: a closed curve of degrees 5, 4, 4, 5", include_str!("../../../../assets/fig15-closed-5-4-4-5.json")),
    ("Fig. 17: cubics 3-3-3", include_str!("../../../../assets/fig17-cubic-3-3-3.json")),
    ("Fig. 18: a high corner curvature", include_str!("../../../../assets/fig18-high-corner-curvature.json")),
    ("Fig. 19: a planar bicubic patch", include_str!("../../../../assets/fig19-planar-bicubic-8-1-8.json")),
    ("Fig. 20: a 2 × 2 biquintic grid", include_str!("../../../../assets/fig20-biquintic-2x2.json")),
    ("Fig. 21: a planar cubic triangle", include_str!("../../../../assets/fig21-planar-cubic-triangle-10-5.json")),
    ("Fig. 22: a cubic triangle", include_str!("../../../../assets/fig22-cubic-triangle.json")),
    ("A G2 oval of four cubics", include_str!("../../../../assets/g2-oval-four-cubics.json")),
];

/// Example `k`, parsed (the examples are checked by the tests).
pub fn example(k: usize) -> Result<Document, String> {
    let (_, text) = EXAMPLES.get(k).ok_or_else(|| format!("no example {k}"))?;
    Document::from_json(text).map_err(|e| e.to_string())
}

/// A document with nothing in it (File → New).
pub fn empty() -> Document {
    Document { ratbez: ratbez_core::document::VERSION, curves: Vec::new(), surfaces: Vec::new() }
}

#[cfg(test)]
mod tests {
    #[test]
    fn every_example_is_a_valid_document() {
        for k in 0..super::EXAMPLES.len() {
            super::example(k).unwrap_or_else(|e| panic!("{}: {e}", super::EXAMPLES[k].0));
        }
        super::empty().validate().unwrap();
    }
}
