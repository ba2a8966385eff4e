//! What the canvas draws (display settings, view state not saved in the document) and the interaction
//! state it highlights.

use std::collections::BTreeSet;

use ratbez_core::document::{CriterionName, Document};

use super::overlay::OffsetMode;
use super::PointId;

/// Which density the offset curve shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum OffsetKind {
    Curvature,
    Bending,
    Stiffness,
}

impl OffsetKind {
    pub const ALL: [OffsetKind; 3] = [OffsetKind::Curvature, OffsetKind::Bending, OffsetKind::Stiffness];

    pub fn label(&self) -> &'static str {
        match self {
            OffsetKind::Curvature => "curvature κ",
            OffsetKind::Bending => "bending energy κ²|X'|",
            OffsetKind::Stiffness => "stiffness α|X''|²+β|X'''|²",
        }
    }
}

/// Display settings (view state, not saved in the document).
#[derive(Debug, Clone, PartialEq)]
pub struct Display {
    /// The offset curve, or none.
    pub offset: Option<OffsetKind>,
    /// Model units of offset per unit of density.
    pub scale: f64,
    /// Teeth per segment.
    pub samples: usize,
    pub polygon: bool,
    /// The "before" ghost: the same control points with unit weights.
    pub ghost: bool,
    /// Uniform parameter ticks (ten per segment).
    pub ticks: bool,
    /// Joint markers coloured by the continuity report.
    pub joints: bool,
    pub grid: bool,
    /// Alternate colours per segment.
    pub segment_colours: bool,
    /// Markers at the inflection points and curvature extrema of planar curves.
    pub inflections: bool,
    /// The osculating circle at the curve point under the pointer, with κ and radius.
    pub osculating: bool,
    /// The curvature plot under the canvas.
    pub plot: bool,
    /// The curve and its teeth coloured by the offset's density (|κ|, the bending energy or the stiffness
    /// density; |κ| without an offset curve), with a legend.
    pub density_colours: bool,
}

impl Default for Display {
    fn default() -> Self {
        Display {
            offset: Some(OffsetKind::Curvature),
            scale: 0.5,
            samples: 64,
            polygon: true,
            ghost: true,
            ticks: false,
            joints: true,
            grid: true,
            segment_colours: false,
            inflections: true,
            osculating: true,
            plot: false,
            density_colours: false,
        }
    }
}

/// Interaction state the scene highlights.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Marks {
    pub hover: Option<PointId>,
    pub selection: BTreeSet<PointId>,
    /// A selection box being dragged, screen corners.
    pub rubber_band: Option<[[f32; 2]; 2]>,
    /// The curve selected as a whole.
    pub curve: Option<usize>,
    /// The pen's unfinished segment through the pointer, model points.
    pub pen: Option<Vec<[f64; 3]>>,
    /// The curve point under the pointer: (curve, segment, local t).
    pub on_curve: Option<(usize, usize, f64)>,
    /// The curve point the pointer marks in the curvature plot.
    pub plot_hover: Option<(usize, usize, f64)>,
}

/// The offset mode of `kind` for a curve (the stiffness density uses the curve's α, β).
pub fn offset_mode(kind: OffsetKind, doc: &Document, curve: usize) -> OffsetMode {
    match kind {
        OffsetKind::Curvature => OffsetMode::Curvature,
        OffsetKind::Bending => OffsetMode::BendingEnergy,
        OffsetKind::Stiffness => {
            let f = doc.curves.get(curve).and_then(|c| c.fairing.as_ref());
            let uses = f.filter(|f| matches!(f.criterion, CriterionName::Stiffness | CriterionName::StiffnessIntegral));
            OffsetMode::Stiffness { alpha: uses.map_or(0.8, |f| f.alpha()), beta: uses.map_or(0.2, |f| f.beta()) }
        }
    }
}
