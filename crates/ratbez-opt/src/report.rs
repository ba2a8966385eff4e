//! The one report every fairing returns: curves, segments, patches, grids and the solver itself.

use crate::bounds::Side;
use crate::surface::TwistCorner;
use std::borrow::Cow;

/// How a fairing ended. Only the first four leave the element at a minimum that can be written back; the
/// report's `converged` and `local_minimum` are derived from it, so they cannot contradict each other.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Outcome {
    /// The gradient test passed and ∇²F is positive definite at the result: a verified local minimum.
    VerifiedMinimum,
    /// A verified local minimum of the criterion within its weight bounds, with at least one weight on a
    /// bound: the projected gradient vanishes, every held bound's multiplier has the sign that holds it, and
    /// ∇²F on the other weights is positive definite (the KKT conditions;
    /// `docs/derivations/bounds.md`). [`FairingReport::active_bounds`] names the weights on a bound.
    BoundedMinimum,
    /// An exact closed form (bending, Prop. 2.5; twist, Prop. 4.4): the minimum by derivation, no iteration.
    ClosedForm,
    /// No weight could move (a line, every weight fixed, `bending-integral` on collinear points): the
    /// element is left as it is, and its only admissible point is trivially the minimum.
    NothingToFair,
    /// The gradient test passed but ∇²F is not positive definite there: a saddle or a flat direction.
    Saddle,
    /// The iteration budget ran out before the gradient test passed.
    IterationBudget,
    /// The weights drifted towards zero, the degenerate infimum of Remark 3.5c.
    DegenerateDrift,
    /// The solver stopped without passing the test (no further descent, dependent constraints, a collapsed
    /// trust region); [`FairingReport::termination`] says which.
    Stalled,
    /// A closed form does not apply (a twist corner with a degenerate frame); `termination` says why.
    NoClosedForm,
}

impl Outcome {
    /// The name `ratbez fair` prints (snake case).
    pub fn as_str(&self) -> &'static str {
        match self {
            Outcome::VerifiedMinimum => "verified_minimum",
            Outcome::BoundedMinimum => "bounded_minimum",
            Outcome::ClosedForm => "closed_form",
            Outcome::NothingToFair => "nothing_to_fair",
            Outcome::Saddle => "saddle",
            Outcome::IterationBudget => "iteration_budget",
            Outcome::DegenerateDrift => "degenerate_drift",
            Outcome::Stalled => "stalled",
            Outcome::NoClosedForm => "no_closed_form",
        }
    }

    /// The outcome of an iteration from how it ended.
    pub fn of_iteration(end: IterationEnd) -> Self {
        match (end.degenerate, end.gradient_test, end.positive_definite) {
            (true, _, _) => Outcome::DegenerateDrift,
            (false, true, true) => Outcome::VerifiedMinimum,
            (false, true, false) => Outcome::Saddle,
            (false, false, _) if end.budget_spent => Outcome::IterationBudget,
            (false, false, _) => Outcome::Stalled,
        }
    }
}

/// How an iterative solve ended, as [`Outcome::of_iteration`] reads it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct IterationEnd {
    /// Whether its convergence test (on the gradient and the step) passed.
    pub gradient_test: bool,
    /// Whether ∇²F is positive definite at the result (on the weights no bound holds).
    pub positive_definite: bool,
    /// Whether the weights collapsed towards a degenerate limit (Remark 3.5c).
    pub degenerate: bool,
    /// Whether the iteration budget was used up.
    pub budget_spent: bool,
}

/// A weight on one of its bounds at the result of a bounded fairing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActiveBound {
    /// The weight's index among the element's weights (row-major for a tensor patch, the document's order
    /// for a triangle).
    pub index: usize,
    /// Which bound.
    pub side: Side,
    /// The bound's value (the weight's, in the criterion's normal form).
    pub bound: f64,
    /// ∂F/∂ω at the result: the bound's multiplier, ≥ 0 at a lower bound and ≤ 0 at an upper one (0 when
    /// the weight rests on the bound without being held by it).
    pub multiplier: f64,
}

/// What a fairing did, for one element (a segment, a patch) or for the solver's free weights.
#[derive(Debug, Clone, PartialEq)]
pub struct FairingReport {
    /// How it ended.
    pub outcome: Outcome,
    /// The weights on a bound at the result (empty without bounds).
    pub active_bounds: Vec<ActiveBound>,
    /// The criterion at the start and at the result.
    pub before: f64,
    /// The criterion at the result.
    pub after: f64,
    /// Newton iterations taken (0 for closed forms).
    pub iterations: u64,
    /// The weights at the result: every weight of the element for `fair_*`, the free weights for
    /// [`crate::minimise`].
    pub weights: Vec<f64>,
    /// max_i |ω_i ∂F/∂ω_i| at the result (0 for closed forms).
    pub gradient_norm: f64,
    /// ∇²F (in log-weights) is positive definite at the result.
    pub hessian_positive_definite: bool,
    /// Why it stopped, in words (`closed form (Prop. 2.5)`, `nothing to fair: …`, the solver's reason).
    pub termination: Cow<'static, str>,
    /// Plate criteria and triangles: how the weights were normalised, in words.
    pub normalisation: Option<String>,
    /// `twist`: the report of each corner.
    pub corners: Vec<TwistCorner>,
}

impl FairingReport {
    /// A result that needed no iteration (a closed form or nothing to fair).
    pub fn exact(outcome: Outcome, before: f64, after: f64, weights: Vec<f64>, termination: &str) -> Self {
        let holds = matches!(outcome, Outcome::ClosedForm | Outcome::NothingToFair);
        FairingReport {
            outcome,
            active_bounds: Vec::new(),
            before,
            after,
            iterations: 0,
            weights,
            gradient_norm: 0.0,
            hessian_positive_definite: holds,
            termination: termination.to_string().into(),
            normalisation: None,
            corners: Vec::new(),
        }
    }

    /// A verified (possibly bounded) minimum, a closed form, or nothing to fair: the weights may be written
    /// back.
    pub fn is_verified_minimum(&self) -> bool {
        matches!(
            self.outcome,
            Outcome::VerifiedMinimum | Outcome::BoundedMinimum | Outcome::ClosedForm | Outcome::NothingToFair
        )
    }

    /// The stopping test was met (a minimum or a saddle; closed forms and nothing-to-fair trivially).
    pub fn converged(&self) -> bool {
        self.is_verified_minimum() || self.outcome == Outcome::Saddle
    }

    /// The result is a verified local minimum (the same as [`Self::is_verified_minimum`]: a positive definite
    /// Hessian at a point where the gradient test failed is no minimum).
    pub fn local_minimum(&self) -> bool {
        self.is_verified_minimum()
    }

    /// This report where it is a verified minimum (its weights are written), else [`Self::kept`] with the
    /// element's own `weights`.
    pub fn written_or_kept(self, weights: &[f64]) -> Self {
        if self.is_verified_minimum() {
            self
        } else {
            self.kept(weights.to_vec())
        }
    }

    /// The report of an element whose weights are kept as they were (`weights`, the document's own), with
    /// `before` as their value: what a solve that reached no verified minimum leaves, so that the report says
    /// what is written. The outcome, the iterations and the reason stay the solve's.
    pub fn kept(self, weights: Vec<f64>) -> Self {
        FairingReport { after: self.before, weights, active_bounds: Vec::new(), ..self }
    }

    /// The element had no weight to move.
    pub fn nothing_to_fair(&self) -> bool {
        self.outcome == Outcome::NothingToFair
    }
}

/// The shape `ratbez fair` prints (the document format's field names; `converged` and `local_minimum`
/// as the solver has always reported them).
#[cfg(feature = "serde")]
impl serde::Serialize for FairingReport {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let optional = usize::from(self.nothing_to_fair())
            + usize::from(self.normalisation.is_some())
            + usize::from(!self.corners.is_empty())
            + usize::from(!self.active_bounds.is_empty());
        let mut st = s.serialize_struct("FairingReport", 8 + optional)?;
        st.serialize_field("outcome", self.outcome.as_str())?;
        // An element left alone where its criterion has no value (a bending end whose points coincide)
        // prints none; every other report's values are finite (the CLI checks).
        if self.before.is_finite() || !self.nothing_to_fair() {
            st.serialize_field("before", &self.before)?;
        }
        if self.after.is_finite() || !self.nothing_to_fair() {
            st.serialize_field("after", &self.after)?;
        }
        st.serialize_field("iterations", &self.iterations)?;
        st.serialize_field("converged", &self.converged())?;
        st.serialize_field("local_minimum", &self.local_minimum())?;
        st.serialize_field("weights", &self.weights)?;
        st.serialize_field("termination", &self.termination)?;
        if self.nothing_to_fair() {
            st.serialize_field("nothing_to_fair", &true)?;
        }
        if !self.active_bounds.is_empty() {
            st.serialize_field("active_bounds", &self.active_bounds)?;
        }
        if let Some(n) = &self.normalisation {
            st.serialize_field("normalisation", n)?;
        }
        if !self.corners.is_empty() {
            st.serialize_field("corners", &self.corners)?;
        }
        st.end()
    }
}

/// A weight on its bound as `ratbez fair` prints it.
#[cfg(feature = "serde")]
impl serde::Serialize for ActiveBound {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let mut st = s.serialize_struct("ActiveBound", 4)?;
        st.serialize_field("index", &self.index)?;
        st.serialize_field("bound", if self.side == Side::Lower { "lower" } else { "upper" })?;
        st.serialize_field("value", &self.bound)?;
        st.serialize_field("multiplier", &self.multiplier)?;
        st.end()
    }
}

/// A twist corner as `ratbez fair` prints it.
#[cfg(feature = "serde")]
impl serde::Serialize for TwistCorner {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let mut st = s.serialize_struct("TwistCorner", 6)?;
        st.serialize_field("index", &self.index)?;
        st.serialize_field("weight", &self.weight)?;
        st.serialize_field("before", &self.before)?;
        st.serialize_field("after", &self.after)?;
        st.serialize_field("ok", &self.ok)?;
        st.serialize_field("reason", &self.reason.map(|r| r.to_string()))?;
        st.end()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn outcomes_of_an_iteration() {
        assert_eq!(
            Outcome::of_iteration(IterationEnd {
                gradient_test: true,
                positive_definite: true,
                degenerate: false,
                budget_spent: false
            }),
            Outcome::VerifiedMinimum
        );
        assert_eq!(
            Outcome::of_iteration(IterationEnd {
                gradient_test: true,
                positive_definite: false,
                degenerate: false,
                budget_spent: false
            }),
            Outcome::Saddle
        );
        assert_eq!(
            Outcome::of_iteration(IterationEnd {
                gradient_test: false,
                positive_definite: true,
                degenerate: false,
                budget_spent: true
            }),
            Outcome::IterationBudget
        );
        assert_eq!(
            Outcome::of_iteration(IterationEnd {
                gradient_test: false,
                positive_definite: true,
                degenerate: false,
                budget_spent: false
            }),
            Outcome::Stalled
        );
        assert_eq!(
            Outcome::of_iteration(IterationEnd {
                gradient_test: true,
                positive_definite: true,
                degenerate: true,
                budget_spent: false
            }),
            Outcome::DegenerateDrift
        );
    }

    #[test]
    fn only_minima_are_verified() {
        let r = |o| FairingReport::exact(o, 1.0, 1.0, vec![1.0], "");
        assert!(r(Outcome::ClosedForm).is_verified_minimum() && r(Outcome::NothingToFair).is_verified_minimum());
        let mut saddle = r(Outcome::Saddle);
        saddle.hessian_positive_definite = false;
        assert!(saddle.converged() && !saddle.local_minimum() && !saddle.is_verified_minimum());
        let budget = FairingReport {
            outcome: Outcome::IterationBudget,
            hessian_positive_definite: true,
            ..r(Outcome::ClosedForm)
        };
        assert!(!budget.converged() && !budget.local_minimum() && !budget.is_verified_minimum());
    }
}
