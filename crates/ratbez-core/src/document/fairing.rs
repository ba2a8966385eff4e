//! The `fairing` object of a curve: which criterion the weights minimise, with its parameters.

use serde::de::{self, Deserializer, SeqAccess, Visitor};
use serde::ser::Serializer;
use serde::{Deserialize, Serialize};

use super::CurveDoc;
use crate::error::{CoreError, Result};
use crate::path::ElementPath;

/// The criteria of the curve-fairing chapters.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CriterionName {
    /// Σ κ²‖X'‖ at both ends of every cubic segment, closed form (thesis ch. 2).
    Bending,
    /// a0(α‖X''(a)‖² + β‖X'''(a)‖²) + a1(α‖X''(b)‖² + β‖X'''(b)‖²) (thesis ch. 3).
    Stiffness,
    /// ∫ α‖X''‖² + β‖X'''‖² dt on the standard form.
    StiffnessIntegral,
    /// ∫ κ² ds.
    BendingIntegral,
}

impl CriterionName {
    /// The name as written in documents.
    pub fn as_str(&self) -> &'static str {
        match self {
            CriterionName::Bending => "bending",
            CriterionName::Stiffness => "stiffness",
            CriterionName::StiffnessIntegral => "stiffness-integral",
            CriterionName::BendingIntegral => "bending-integral",
        }
    }
}

/// Where the stiffness criterion is evaluated: at the segment ends, or at two parameters 0 < a < b < 1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum At {
    /// At the segment's ends (3.5).
    Ends,
    /// At the local parameters a < b (3.7).
    Params(f64, f64),
}

impl Serialize for At {
    fn serialize<S: Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        match self {
            At::Ends => s.serialize_str("ends"),
            At::Params(a, b) => [*a, *b].serialize(s),
        }
    }
}

impl<'de> Deserialize<'de> for At {
    fn deserialize<D: Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        let expecting = "\"ends\" or a pair [a, b] with 0 < a < b < 1";
        d.deserialize_any(WordOrPair { word: "ends", expecting, of_word: At::Ends, of_pair: At::Params })
    }
}

/// A visitor of a setting written either as one word or as a pair of numbers (`at`, `weight_bounds`).
struct WordOrPair<T> {
    word: &'static str,
    expecting: &'static str,
    of_word: T,
    of_pair: fn(f64, f64) -> T,
}

impl<'de, T> Visitor<'de> for WordOrPair<T> {
    type Value = T;
    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str(self.expecting)
    }
    fn visit_str<E: de::Error>(self, v: &str) -> std::result::Result<T, E> {
        if v == self.word {
            Ok(self.of_word)
        } else {
            Err(E::invalid_value(de::Unexpected::Str(v), &self))
        }
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> std::result::Result<T, A::Error> {
        let a: f64 = seq.next_element()?.ok_or_else(|| de::Error::invalid_length(0, &self))?;
        let b: f64 = seq.next_element()?.ok_or_else(|| de::Error::invalid_length(1, &self))?;
        if seq.next_element::<f64>()?.is_some() {
            return Err(de::Error::invalid_length(3, &self));
        }
        Ok((self.of_pair)(a, b))
    }
}

/// Which continuity the fairing keeps at the joints of a curve.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum Continuity {
    /// Segments are faired independently; G1 (set by the points) is kept.
    #[default]
    G1,
    /// The curve is faired jointly with equal curvature at every joint where weights can reach it.
    G2,
}

/// The bounds a spec without `weight_bounds` gets: [`DEFAULT_WEIGHT_BOUNDS`].0 ≤ ω ≤ `.1` on every free
/// weight, in the criterion's normal form (docs/fairing.md says how they were chosen).
pub const DEFAULT_WEIGHT_BOUNDS: (f64, f64) = (0.1, 10.0);

/// `weight_bounds`: `[lo, hi]` on every free weight (in the criterion's normal form), or `"none"` for only
/// ω > 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum WeightBoundsSetting {
    /// lo ≤ ω ≤ hi.
    Range(f64, f64),
    /// No bounds but ω > 0 (the degenerate infimum of Remark 3.5c can then be approached).
    Unbounded,
}

impl WeightBoundsSetting {
    /// The bounds as (lo, hi), `None` when unbounded.
    pub fn range(&self) -> Option<(f64, f64)> {
        match *self {
            WeightBoundsSetting::Range(lo, hi) => Some((lo, hi)),
            WeightBoundsSetting::Unbounded => None,
        }
    }

    /// Why these are not bounds, if they are not: 0 < lo ≤ hi < ∞.
    pub fn check(&self) -> std::result::Result<(), String> {
        match *self {
            WeightBoundsSetting::Range(lo, _) if !(lo > 0.0 && lo.is_finite()) => {
                Err(format!("the lower bound must be finite and > 0, got {lo}"))
            }
            WeightBoundsSetting::Range(lo, hi) if !(hi.is_finite() && hi >= lo) => {
                Err(format!("the upper bound must be finite and ≥ the lower bound {lo}, got {hi}"))
            }
            _ => Ok(()),
        }
    }
}

impl Serialize for WeightBoundsSetting {
    fn serialize<S: Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        match self {
            WeightBoundsSetting::Range(lo, hi) => [*lo, *hi].serialize(s),
            WeightBoundsSetting::Unbounded => s.serialize_str("none"),
        }
    }
}

impl<'de> Deserialize<'de> for WeightBoundsSetting {
    fn deserialize<D: Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        let expecting = "\"none\" or a pair [lo, hi] with 0 < lo ≤ hi";
        let (of_word, of_pair) = (WeightBoundsSetting::Unbounded, WeightBoundsSetting::Range);
        d.deserialize_any(WordOrPair { word: "none", expecting, of_word, of_pair })
    }
}

/// The `fairing` object. Absent fields take the defaults of the criterion.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FairingSpec {
    /// Which criterion.
    pub criterion: CriterionName,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    /// α, the weight of ‖X''‖² (default 0.8).
    pub alpha: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    /// β, the weight of ‖X'''‖² (default 0.2).
    pub beta: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    /// a0, the factor of the first evaluation point (default ½).
    pub a0: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    /// a1, the factor of the second evaluation point (default ½).
    pub a1: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    /// Where `stiffness` is evaluated (default the ends).
    pub at: Option<At>,
    /// Weight indices held at their current values.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fixed: Option<Vec<usize>>,
    /// `"G1"` (default) or `"G2"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub continuity: Option<Continuity>,
    /// Bounds on the free weights (default [`DEFAULT_WEIGHT_BOUNDS`]; not used by `bending`, a closed form,
    /// nor by the joint solve of `continuity: "G2"`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub weight_bounds: Option<WeightBoundsSetting>,
}

impl FairingSpec {
    /// A spec with only the criterion set.
    pub fn new(criterion: CriterionName) -> Self {
        FairingSpec {
            criterion,
            alpha: None,
            beta: None,
            a0: None,
            a1: None,
            at: None,
            fixed: None,
            continuity: None,
            weight_bounds: None,
        }
    }
    /// The bounds on the free weights as (lo, hi): the spec's, [`DEFAULT_WEIGHT_BOUNDS`] when it has none,
    /// `None` for `"none"`.
    pub fn weight_bounds(&self) -> Option<(f64, f64)> {
        self.weight_bounds.map_or(Some(DEFAULT_WEIGHT_BOUNDS), |b| b.range())
    }
    /// α (default 0.8).
    pub fn alpha(&self) -> f64 {
        self.alpha.unwrap_or(0.8)
    }
    /// β (default 0.2).
    pub fn beta(&self) -> f64 {
        self.beta.unwrap_or(0.2)
    }
    /// a0 (default 0.5).
    pub fn a0(&self) -> f64 {
        self.a0.unwrap_or(0.5)
    }
    /// a1 (default 0.5).
    pub fn a1(&self) -> f64 {
        self.a1.unwrap_or(0.5)
    }
    /// Where the stiffness is evaluated (default the ends).
    pub fn at(&self) -> At {
        self.at.unwrap_or(At::Ends)
    }
    /// The continuity kept at the joints (default G1).
    pub fn continuity(&self) -> Continuity {
        self.continuity.unwrap_or_default()
    }
    /// The fixed weight indices (default none).
    pub fn fixed(&self) -> &[usize] {
        self.fixed.as_deref().unwrap_or(&[])
    }

    /// Check the values against the criterion and the curve they apply to.
    pub fn validate(&self, path: &ElementPath, curve: &CurveDoc) -> Result<()> {
        self.check(path)?;
        let bad = |field: &'static str, reason: String| CoreError::Invalid { path: path.field(field), reason };
        if let Some(b) = &curve.bspline {
            if let Some(&k) = self.fixed().iter().find(|&&k| k >= b.points.len()) {
                return Err(bad(
                    "fixed",
                    format!("weight index {k} does not exist in the B-spline's {} weights", b.points.len()),
                ));
            }
            if self.continuity() == Continuity::G2 {
                return Err(bad(
                    "continuity",
                    "a B-spline keeps the continuity C^(p−k) of its knots whatever its weights; \"G2\" applies to \
                     curves of segments"
                        .into(),
                ));
            }
        }
        for &k in self.fixed() {
            if let Some((j, _)) = curve.segments.iter().enumerate().find(|(_, s)| k >= s.points.len()) {
                return Err(bad("fixed", format!("weight index {k} does not exist in segment {j}")));
            }
        }
        Ok(())
    }

    /// Check the values against the criterion (everything [`FairingSpec::validate`] checks but the fixed
    /// indices, which need the curve).
    pub fn check(&self, path: &ElementPath) -> Result<()> {
        let bad = |field: &'static str, reason: String| CoreError::Invalid { path: path.field(field), reason };
        let name = self.criterion.as_str();
        for (field, v) in [("alpha", self.alpha), ("beta", self.beta), ("a0", self.a0), ("a1", self.a1)] {
            if let Some(v) = v {
                if !(v.is_finite() && v >= 0.0) {
                    return Err(bad(field, format!("must be finite and ≥ 0, got {v}")));
                }
            }
        }
        let uses_stiffness_weights =
            matches!(self.criterion, CriterionName::Stiffness | CriterionName::StiffnessIntegral);
        if !uses_stiffness_weights && (self.alpha.is_some() || self.beta.is_some()) {
            let field = if self.alpha.is_some() { "alpha" } else { "beta" };
            return Err(bad(field, format!("criterion \"{name}\" has no α, β")));
        }
        if self.criterion != CriterionName::Stiffness {
            if self.a0.is_some() || self.a1.is_some() {
                let field = if self.a0.is_some() { "a0" } else { "a1" };
                return Err(bad(field, format!("criterion \"{name}\" has no a0, a1")));
            }
            if self.at.is_some() {
                return Err(bad("at", format!("criterion \"{name}\" has no evaluation points")));
            }
        }
        if uses_stiffness_weights && self.alpha() + self.beta() <= 0.0 {
            return Err(bad("alpha", "α + β must be > 0".into()));
        }
        if self.criterion == CriterionName::Stiffness && self.a0() + self.a1() <= 0.0 {
            return Err(bad("a0", "a0 + a1 must be > 0".into()));
        }
        if let At::Params(a, b) = self.at() {
            if !(a > 0.0 && a < b && b < 1.0) {
                return Err(bad("at", format!("needs 0 < a < b < 1, got [{a}, {b}]")));
            }
        }
        if self.continuity() == Continuity::G2 && self.criterion == CriterionName::Bending {
            return Err(bad(
                "continuity",
                "\"bending\" fixes every weight from the points by its chain form (Prop. 2.5), so it cannot \
                 also make the joints G2"
                    .into(),
            ));
        }
        // A segment `bending` does not apply to (not a cubic) is left as it is and reported, not refused.
        if self.criterion == CriterionName::Bending && self.fixed.is_some() {
            return Err(bad("fixed", "criterion \"bending\" has a closed form with no fixed weights".into()));
        }
        if let Some(b) = &self.weight_bounds {
            b.check().map_err(|reason| bad("weight_bounds", reason))?;
            if b.range().is_some() && self.criterion == CriterionName::Bending {
                return Err(bad("weight_bounds", "criterion \"bending\" is a closed form with no bounds".into()));
            }
            if b.range().is_some() && self.continuity() == Continuity::G2 {
                return Err(bad("weight_bounds", "the joint solve of continuity \"G2\" has no weight bounds".into()));
            }
        }
        Ok(())
    }
}
