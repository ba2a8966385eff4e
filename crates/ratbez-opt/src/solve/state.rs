//! The solver's argmin state: the iteration count, its budget, the cost and the termination status.
//!
//! argmin's `IterState` keeps a parameter vector, a gradient, Hessians, Jacobians and residuals with their
//! previous values, a map of evaluation counts and a clock, large even with every one of them `()`, which
//! `Executor::run` moves many times a solve (and a randomly seeded map built each solve). The trust-region
//! solver keeps its iterate, gradient and Hessian itself, so it needs none of them: this state is the part of `IterState`
//! that argmin's executor and `terminate_internal` read, and it obeys the same rules.

use std::collections::HashMap;
use std::sync::LazyLock;

use argmin::core::{Problem, State, TerminationReason, TerminationStatus};
use std::time::Duration;

/// No evaluation counts are kept (the solver calls its problem directly, see `inner`); argmin's executor
/// only reads them for its observers.
static NO_COUNTS: LazyLock<HashMap<String, u64>> = LazyLock::new(HashMap::new);

/// See the module documentation.
#[derive(Debug, Clone)]
pub(super) struct SolveState {
    iter: u64,
    max_iters: u64,
    cost: f64,
    best_cost: f64,
    last_best_iter: u64,
    status: TerminationStatus,
}

impl SolveState {
    /// The state with an iteration budget.
    pub(super) fn max_iters(mut self, iters: u64) -> Self {
        self.max_iters = iters;
        self
    }

    /// The state with the cost of the current iterate.
    pub(super) fn cost(mut self, cost: f64) -> Self {
        self.cost = cost;
        self
    }
}

impl State for SolveState {
    type Param = ();
    type Float = f64;

    fn new() -> Self {
        SolveState {
            iter: 0,
            max_iters: u64::MAX,
            cost: f64::INFINITY,
            best_cost: f64::INFINITY,
            last_best_iter: 0,
            status: TerminationStatus::NotTerminated,
        }
    }

    /// As `IterState::update`: a lower cost, or +∞ (or −∞) again, is the best so far.
    fn update(&mut self) {
        let both_infinite = self.cost.is_infinite()
            && self.best_cost.is_infinite()
            && self.cost.is_sign_positive() == self.best_cost.is_sign_positive();
        if self.cost < self.best_cost || both_infinite {
            self.best_cost = self.cost;
            self.last_best_iter = self.iter;
        }
    }

    fn get_param(&self) -> Option<&()> {
        None
    }

    fn get_best_param(&self) -> Option<&()> {
        None
    }

    fn get_max_iters(&self) -> u64 {
        self.max_iters
    }

    fn increment_iter(&mut self) {
        self.iter += 1;
    }

    fn get_iter(&self) -> u64 {
        self.iter
    }

    fn get_cost(&self) -> f64 {
        self.cost
    }

    fn get_best_cost(&self) -> f64 {
        self.best_cost
    }

    /// No target: the solver stops on its own tests or the budget.
    fn get_target_cost(&self) -> f64 {
        f64::NEG_INFINITY
    }

    fn func_counts<O>(&mut self, _problem: &Problem<O>) {}

    fn get_func_counts(&self) -> &HashMap<String, u64> {
        &NO_COUNTS
    }

    /// The executor runs without its timer (`Executor::timer(false)`), so there is no time to keep.
    fn time(&mut self, _time: Option<Duration>) -> &mut Self {
        self
    }

    fn get_time(&self) -> Option<Duration> {
        None
    }

    fn get_last_best_iter(&self) -> u64 {
        self.last_best_iter
    }

    fn is_best(&self) -> bool {
        self.last_best_iter == self.iter
    }

    fn terminate_with(mut self, reason: TerminationReason) -> Self {
        self.status = TerminationStatus::Terminated(reason);
        self
    }

    fn get_termination_status(&self) -> &TerminationStatus {
        &self.status
    }

    fn get_termination_reason(&self) -> Option<&TerminationReason> {
        match &self.status {
            TerminationStatus::Terminated(reason) => Some(reason),
            TerminationStatus::NotTerminated => None,
        }
    }
}
