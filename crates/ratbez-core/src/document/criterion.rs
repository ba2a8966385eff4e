//! The typed form of a curve's `fairing` object: a [`Criterion`] with its parameters, and [`Fairing`], the
//! criterion with the settings around it. [`FairingSpec`] is their JSON form; each converts into the other.

use super::fairing::{At, Continuity, CriterionName, FairingSpec, WeightBoundsSetting, DEFAULT_WEIGHT_BOUNDS};
use crate::error::Result;
use crate::path::ElementPath;

/// A curve criterion with its parameters. The defaults of the constructors are those of Bonneau 1993, §3.2:
/// α = 0.8, β = 0.2, a0 = a1 = ½.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum Criterion {
    /// Σ κ²‖X'‖ at both ends of every cubic segment, solved in closed form (Bonneau 1993, ch. 2).
    Bending,
    /// a0(α‖X''(a)‖² + β‖X'''(a)‖²) + a1(α‖X''(b)‖² + β‖X'''(b)‖²): at the ends, (3.5), or at two
    /// parameters 0 < a < b < 1, (3.7) (Bonneau 1993, §3.2–3.3).
    Stiffness {
        /// α, the weight of ‖X''‖².
        alpha: f64,
        /// β, the weight of ‖X'''‖².
        beta: f64,
        /// Where the criterion is evaluated.
        at: At,
        /// The factor of the first evaluation point.
        a0: f64,
        /// The factor of the second evaluation point.
        a1: f64,
    },
    /// ∫₀¹ α‖X''‖² + β‖X'''‖² dt on the standard form.
    StiffnessIntegral {
        /// α, the weight of ‖X''‖².
        alpha: f64,
        /// β, the weight of ‖X'''‖².
        beta: f64,
    },
    /// ∫ κ² ds, the bending energy of the curve.
    BendingIntegral,
}

impl Criterion {
    /// `stiffness` at the segment ends with α = 0.8, β = 0.2, a0 = a1 = ½.
    pub const fn stiffness() -> Self {
        Criterion::Stiffness { alpha: 0.8, beta: 0.2, at: At::Ends, a0: 0.5, a1: 0.5 }
    }

    /// `stiffness` at the local parameters a < b (the two-parameter form), α = 0.8, β = 0.2, a0 = a1 = ½.
    pub const fn stiffness_at(a: f64, b: f64) -> Self {
        Criterion::Stiffness { alpha: 0.8, beta: 0.2, at: At::Params(a, b), a0: 0.5, a1: 0.5 }
    }

    /// `stiffness-integral` with α = 0.8, β = 0.2.
    pub const fn stiffness_integral() -> Self {
        Criterion::StiffnessIntegral { alpha: 0.8, beta: 0.2 }
    }

    /// The criterion's name, as documents write it.
    pub fn name(&self) -> CriterionName {
        match self {
            Criterion::Bending => CriterionName::Bending,
            Criterion::Stiffness { .. } => CriterionName::Stiffness,
            Criterion::StiffnessIntegral { .. } => CriterionName::StiffnessIntegral,
            Criterion::BendingIntegral => CriterionName::BendingIntegral,
        }
    }
}

/// How a curve is faired: the criterion, the weights held, the continuity kept at the joints and the bounds
/// on the free weights. `Fairing::default()` is `stiffness` with its defaults, G1, weights within
/// [`DEFAULT_WEIGHT_BOUNDS`].
#[derive(Debug, Clone, PartialEq)]
pub struct Fairing {
    /// The criterion the weights minimise.
    pub criterion: Criterion,
    /// Weight indices (within each segment) held at their current values.
    pub fixed: Vec<usize>,
    /// The continuity kept at the joints.
    pub continuity: Continuity,
    /// Bounds on every free weight, in the criterion's normal form (not used by `bending`, a closed form, nor
    /// by the joint solve of G2; anything but the default is an error there).
    pub weight_bounds: WeightBoundsSetting,
}

impl Default for Fairing {
    fn default() -> Self {
        Fairing::new(Criterion::stiffness())
    }
}

impl Fairing {
    /// `criterion` with no fixed weight, G1 joints and the default bounds.
    pub fn new(criterion: Criterion) -> Self {
        let (lo, hi) = DEFAULT_WEIGHT_BOUNDS;
        Fairing {
            criterion,
            fixed: Vec::new(),
            continuity: Continuity::G1,
            weight_bounds: WeightBoundsSetting::Range(lo, hi),
        }
    }

    /// The same fairing with the free weights within lo ≤ ω ≤ hi.
    pub fn with_bounds(self, lo: f64, hi: f64) -> Self {
        Fairing { weight_bounds: WeightBoundsSetting::Range(lo, hi), ..self }
    }

    /// The same fairing with no bound on the weights but ω > 0.
    pub fn unbounded(self) -> Self {
        Fairing { weight_bounds: WeightBoundsSetting::Unbounded, ..self }
    }

    /// The same fairing with the curve faired jointly for equal curvature at its joints (G2).
    pub fn g2(self) -> Self {
        let (lo, hi) = DEFAULT_WEIGHT_BOUNDS;
        Fairing { continuity: Continuity::G2, weight_bounds: WeightBoundsSetting::Range(lo, hi), ..self }
    }

    /// The same fairing with the weights of these indices held.
    pub fn fixing(self, fixed: impl Into<Vec<usize>>) -> Self {
        Fairing { fixed: fixed.into(), ..self }
    }

    /// The document's form of these settings, checked as a document's are (the fixed indices against each
    /// segment where a curve is faired).
    pub fn to_spec(&self, what: &ElementPath) -> Result<FairingSpec> {
        let spec = FairingSpec::from(self);
        spec.check(what)?;
        Ok(spec)
    }
}

impl From<Criterion> for Fairing {
    fn from(criterion: Criterion) -> Self {
        Fairing::new(criterion)
    }
}

impl From<&Criterion> for Fairing {
    fn from(criterion: &Criterion) -> Self {
        Fairing::new(*criterion)
    }
}

impl From<&Fairing> for Fairing {
    fn from(f: &Fairing) -> Self {
        f.clone()
    }
}

/// `Some(v)` where `v` is not the default, so the JSON form writes only what was chosen.
fn chosen<T: PartialEq>(v: T, default: T) -> Option<T> {
    (v != default).then_some(v)
}

impl From<&Fairing> for FairingSpec {
    fn from(f: &Fairing) -> Self {
        let mut spec = FairingSpec::new(f.criterion.name());
        match f.criterion {
            Criterion::Stiffness { alpha, beta, at, a0, a1 } => {
                (spec.alpha, spec.beta, spec.at) = (chosen(alpha, 0.8), chosen(beta, 0.2), chosen(at, At::Ends));
                (spec.a0, spec.a1) = (chosen(a0, 0.5), chosen(a1, 0.5));
            }
            Criterion::StiffnessIntegral { alpha, beta } => {
                (spec.alpha, spec.beta) = (chosen(alpha, 0.8), chosen(beta, 0.2))
            }
            Criterion::Bending | Criterion::BendingIntegral => {}
        }
        spec.fixed = (!f.fixed.is_empty()).then(|| f.fixed.clone());
        spec.continuity = chosen(f.continuity, Continuity::G1);
        let (lo, hi) = DEFAULT_WEIGHT_BOUNDS;
        spec.weight_bounds = chosen(f.weight_bounds, WeightBoundsSetting::Range(lo, hi));
        spec
    }
}

impl From<&FairingSpec> for Fairing {
    /// The typed settings of `spec`, its absent fields at their defaults (fields a criterion has no use for,
    /// which validation refuses, are dropped).
    fn from(spec: &FairingSpec) -> Self {
        let (alpha, beta) = (spec.alpha(), spec.beta());
        let criterion = match spec.criterion {
            CriterionName::Bending => Criterion::Bending,
            CriterionName::Stiffness => {
                Criterion::Stiffness { alpha, beta, at: spec.at(), a0: spec.a0(), a1: spec.a1() }
            }
            CriterionName::StiffnessIntegral => Criterion::StiffnessIntegral { alpha, beta },
            CriterionName::BendingIntegral => Criterion::BendingIntegral,
        };
        let (lo, hi) = DEFAULT_WEIGHT_BOUNDS;
        Fairing {
            criterion,
            fixed: spec.fixed().to_vec(),
            continuity: spec.continuity(),
            weight_bounds: spec.weight_bounds.unwrap_or(WeightBoundsSetting::Range(lo, hi)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Typed → JSON form → typed is the identity, and the JSON form writes only what differs from the
    /// defaults.
    #[test]
    fn the_typed_form_and_the_json_form_convert_both_ways() {
        let cases = [
            Fairing::default(),
            Fairing::new(Criterion::Bending),
            Fairing::new(Criterion::stiffness_at(0.25, 0.75)).fixing([1]).unbounded(),
            Fairing::new(Criterion::StiffnessIntegral { alpha: 1.0, beta: 0.0 }).with_bounds(0.5, 2.0),
            Fairing::new(Criterion::BendingIntegral).g2(),
        ];
        for f in &cases {
            let spec = FairingSpec::from(f);
            assert_eq!(&Fairing::from(&spec), f, "{spec:?}");
            assert!(spec.check(&ElementPath::element("curve")).is_ok(), "{spec:?}");
        }
        let json = serde_json::to_string(&FairingSpec::from(&Fairing::default())).unwrap();
        assert_eq!(json, r#"{"criterion":"stiffness"}"#);
        let json = serde_json::to_string(&FairingSpec::from(&cases[2])).unwrap();
        assert_eq!(json, r#"{"criterion":"stiffness","at":[0.25,0.75],"fixed":[1],"weight_bounds":"none"}"#);
    }

    /// Settings the criterion has no use for are refused with the field named, as in a document.
    #[test]
    fn settings_a_criterion_cannot_use_are_refused() {
        let what = ElementPath::element("curve");
        let err = Fairing::new(Criterion::Bending).with_bounds(0.5, 2.0).to_spec(&what).unwrap_err();
        assert!(err.to_string().contains("weight_bounds"), "{err}");
        let err = Fairing::new(Criterion::stiffness_at(0.8, 0.2)).to_spec(&what).unwrap_err();
        assert!(err.to_string().contains("at"), "{err}");
    }
}
