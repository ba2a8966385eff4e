//! The one report every fairing returns: curves, segments, patches, grids and the solver itself.

use crate::surface::TwistCorner;
use std::borrow::Cow;

/// How a fairing ended. Only the first three leave the element at a minimum that can be written back.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Outcome {
    /// The gradient test passed and ∇²F is positive definite at the result: a verified local minimum.
    VerifiedMinimum,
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
    /// The outcome of an iteration: whether its test passed, whether ∇²F is positive definite at the
    /// result, whether the weights collapsed, and whether the budget was used up.
    pub fn of_iteration(gradient_test: bool, positive_definite: bool, degenerate: bool, budget_spent: bool) -> Self {
        match (degenerate, gradient_test, positive_definite) {
            (true, _, _) => Outcome::DegenerateDrift,
            (false, true, true) => Outcome::VerifiedMinimum,
            (false, true, false) => Outcome::Saddle,
            (false, false, _) if budget_spent => Outcome::IterationBudget,
            (false, false, _) => Outcome::Stalled,
        }
    }
}

/// What a fairing did, for one element (a segment, a patch) or for the solver's free weights.
#[derive(Debug, Clone, PartialEq)]
pub struct FairingReport {
    /// How it ended.
    pub outcome: Outcome,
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

    /// A verified minimum, a closed form, or nothing to fair: the weights may be written back.
    pub fn is_verified_minimum(&self) -> bool {
        matches!(self.outcome, Outcome::VerifiedMinimum | Outcome::ClosedForm | Outcome::NothingToFair)
    }

    /// The stopping test was met (a minimum or a saddle; closed forms and nothing-to-fair trivially).
    pub fn converged(&self) -> bool {
        matches!(
            self.outcome,
            Outcome::VerifiedMinimum | Outcome::ClosedForm | Outcome::NothingToFair | Outcome::Saddle
        )
    }

    /// ∇²F is positive definite at the result (and the weights did not collapse).
    pub fn local_minimum(&self) -> bool {
        self.hessian_positive_definite && self.outcome != Outcome::DegenerateDrift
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
            + usize::from(!self.corners.is_empty());
        let mut st = s.serialize_struct("FairingReport", 7 + optional)?;
        st.serialize_field("before", &self.before)?;
        st.serialize_field("after", &self.after)?;
        st.serialize_field("iterations", &self.iterations)?;
        st.serialize_field("converged", &self.converged())?;
        st.serialize_field("local_minimum", &self.local_minimum())?;
        st.serialize_field("weights", &self.weights)?;
        st.serialize_field("termination", &self.termination)?;
        if self.nothing_to_fair() {
            st.serialize_field("nothing_to_fair", &true)?;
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
        assert_eq!(Outcome::of_iteration(true, true, false, false), Outcome::VerifiedMinimum);
        assert_eq!(Outcome::of_iteration(true, false, false, false), Outcome::Saddle);
        assert_eq!(Outcome::of_iteration(false, true, false, true), Outcome::IterationBudget);
        assert_eq!(Outcome::of_iteration(false, true, false, false), Outcome::Stalled);
        assert_eq!(Outcome::of_iteration(true, true, true, false), Outcome::DegenerateDrift);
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
        assert!(!budget.converged() && budget.local_minimum() && !budget.is_verified_minimum());
    }
}
