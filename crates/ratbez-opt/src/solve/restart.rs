//! A second solve from unit weights where the first drifted towards zero weights (Remark 3.5c).

use super::{minimise, minimise_from, SolveOptions};
use crate::error::Result;
use crate::objective::Objective;
use crate::report::{FairingReport, Outcome};

/// [`minimise`], and when the iteration from the criterion's start collapses towards zero weights
/// (Remark 3.5c), once more from unit free weights (the polynomial-like start); the second result is taken
/// only if it is a verified local minimum, and its `termination` says that it came from the restart.
pub fn minimise_with_restart<C: Objective + ?Sized>(criterion: &C, opts: &SolveOptions) -> Result<FairingReport> {
    let first = minimise(criterion, opts)?;
    if first.outcome != Outcome::DegenerateDrift {
        return Ok(first);
    }
    let ones = vec![1.0; criterion.dim()];
    if criterion.start() == ones || criterion.value(&ones).is_infinite() {
        return Ok(first);
    }
    let second = minimise_from(criterion, &ones, opts)?;
    if second.is_verified_minimum() {
        Ok(FairingReport {
            before: first.before,
            iterations: first.iterations + second.iterations,
            termination: format!(
                "{} (restarted from unit weights: the document's weights drifted towards zero)",
                second.termination
            )
            .into(),
            ..second
        })
    } else {
        Ok(first)
    }
}
