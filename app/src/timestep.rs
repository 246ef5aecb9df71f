//! The time step of a transient run with `[time] adapt = true`: a PI controller (Gustafsson,
//! Söderlind; in the form of Hairer and Wanner, Solving ODEs II, IV.2) on an estimate of the local
//! error of each step, with limits dt_min, dt_max, a largest growth and a cut factor, retries after
//! a failed solve or a rejected error, and output times hit exactly.
//!
//! The error estimate is the difference between the solution of the step and the explicit
//! predictor x_n + dt (x_n - x_{n-1}) / dt_{n-1}: for backward Euler both differ from the exact
//! solution by O(dt^2) terms, and the local error of the step is about dt / (dt + dt_{n-1}) times
//! their difference. Each field's error is measured against the tolerance times the largest
//! change the field has shown since the start (so a field that decays, as a pore pressure
//! draining, keeps its absolute accuracy); the step's error `err` is the largest over the fields,
//! 1 meaning at the tolerance.
//!
//! The crack driver keeps its splits per station: a station with splits is never rejected for its
//! error (the jump of a split is not a time-discretisation error), its error only shapes the next
//! step.

use serde::{Deserialize, Serialize};

/// `[time] adapt = true` settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Adapt {
    /// Local error per step relative to the range of each field (-), > 0.
    pub tolerance: f64,
    /// Smallest step (s): below it the run cannot go on.
    pub dt_min: f64,
    /// Largest step (s).
    pub dt_max: f64,
    /// Largest growth of the step from one step to the next (> 1).
    pub growth: f64,
    /// Factor on the step after a failed solve (in (0, 1)).
    pub cut: f64,
    /// Newton iterations per step above which the next step shrinks by target / iterations
    /// (at most by `cut`) instead of following the error (>= 1).
    pub newton_target: usize,
}

/// Why a step has its size (history.csv `dt_reason`).
#[derive(Copy, Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Reason {
    /// The first step: `[time] dt`.
    Initial,
    /// Fixed stepping (no `adapt`).
    Fixed,
    /// Chosen by the error controller.
    Error,
    /// Limited by the growth factor.
    Growth,
    /// Limited by dt_max.
    Maximum,
    /// Shortened (or stretched a little) to end on an output time or t_end.
    Output,
    /// After a step whose error was above the tolerance.
    Rejected,
    /// Cut after a solve that failed (Newton or Krylov divergence, a NaN or Inf residual).
    Divergence,
    /// After a station where the crack grew (its error only shapes the next step).
    Splits,
    /// Held back by a step that needed more Newton iterations than the target.
    Iterations,
}

impl Reason {
    /// The word in history.csv.
    pub fn name(self) -> &'static str {
        match self {
            Reason::Initial => "initial",
            Reason::Fixed => "fixed",
            Reason::Error => "error",
            Reason::Growth => "growth",
            Reason::Maximum => "dt_max",
            Reason::Output => "output_time",
            Reason::Rejected => "rejected",
            Reason::Divergence => "divergence",
            Reason::Splits => "splits",
            Reason::Iterations => "iterations",
        }
    }
}

/// Safety factor on the controller's step (the usual 0.9).
const SAFETY: f64 = 0.9;
/// Order k of the error estimate in dt (err ~ dt^k): 2 for the predictor difference.
const ORDER: f64 = 2.0;

/// The step controller: the step it proposes and why.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Controller {
    adapt: Adapt,
    dt: f64,
    reason: Reason,
    /// The error of the last accepted step (for the PI term).
    err_prev: Option<f64>,
}

/// The step cannot be cut further: dt would fall below dt_min.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BelowMinimum {
    /// The step that would come next (s).
    pub dt: f64,
}

impl Controller {
    /// The controller with the settings `adapt` from now on (a restart whose case changed
    /// them): the next step is kept within the new limits.
    pub fn with_settings(self, adapt: Adapt) -> Controller {
        Controller {
            adapt,
            dt: self.dt.clamp(adapt.dt_min, adapt.dt_max),
            ..self
        }
    }

    /// A controller starting with the step `dt` (s).
    pub fn new(adapt: Adapt, dt: f64) -> Controller {
        Controller {
            adapt,
            dt: dt.clamp(adapt.dt_min, adapt.dt_max),
            reason: Reason::Initial,
            err_prev: None,
        }
    }

    /// The tolerance of the step error (-).
    pub fn tolerance(&self) -> f64 {
        self.adapt.tolerance
    }

    /// The step to take from `t` (s) when the run must stop at `stop` (s: the next output time
    /// or t_end), and why: the proposed step, shortened to land on `stop`, or stretched to it when
    /// it would otherwise leave a sliver of less than a tenth of a step.
    pub fn step_from(&self, t: f64, stop: f64) -> (f64, Reason) {
        let left = stop - t;
        if left <= self.dt * 1.1 {
            (left, Reason::Output)
        } else {
            (self.dt, self.reason)
        }
    }

    /// A step of `dt` (s) converged in `newton` iterations with error `err` (1: at the
    /// tolerance; `None` when there is no estimate yet, the first step), `splits` when the crack
    /// grew in it. Returns whether the step is accepted; either way the next step is set.
    pub fn converged(&mut self, dt: f64, err: Option<f64>, splits: bool, newton: usize) -> bool {
        let a = self.adapt;
        // More Newton iterations than the target: the next step shrinks by target / iterations.
        let hard =
            (newton > a.newton_target).then(|| (a.newton_target as f64 / newton as f64).max(a.cut));
        let Some(err) = err else {
            match hard {
                Some(f) => self.set(dt * f, Reason::Iterations),
                None => self.set(dt * a.growth, Reason::Growth),
            }
            return true;
        };
        let err = err.max(1e-10);
        if err > 1.0 && !splits && dt > a.dt_min * (1.0 + 1e-12) {
            let factor = (SAFETY * err.powf(-1.0 / ORDER)).clamp(a.cut, 1.0);
            self.set(dt * factor, Reason::Rejected);
            return false;
        }
        // PI: (1/err)^(0.7/k) (err_prev)^(0.4/k), the I controller without a previous error.
        let factor = match self.err_prev {
            Some(prev) => SAFETY * err.powf(-0.7 / ORDER) * prev.powf(0.4 / ORDER),
            None => SAFETY * err.powf(-1.0 / ORDER),
        };
        self.err_prev = Some(err);
        let (factor, reason) = match hard {
            Some(f) if f < factor => (f, Reason::Iterations),
            _ if factor >= a.growth => (a.growth, Reason::Growth),
            _ => (factor.max(a.cut), Reason::Error),
        };
        self.set(dt * factor, if splits { Reason::Splits } else { reason });
        true
    }

    /// A solve of `dt` (s) failed: the next try is `cut` times shorter, or the run cannot go on.
    pub fn diverged(&mut self, dt: f64) -> Result<(), BelowMinimum> {
        let next = dt * self.adapt.cut;
        if next < self.adapt.dt_min * (1.0 - 1e-12) {
            return Err(BelowMinimum { dt: next });
        }
        self.set(next, Reason::Divergence);
        Ok(())
    }

    fn set(&mut self, dt: f64, reason: Reason) {
        let a = self.adapt;
        (self.dt, self.reason) = if dt >= a.dt_max {
            (a.dt_max, Reason::Maximum)
        } else {
            (dt.max(a.dt_min), reason)
        };
    }
}

/// The error of a step from each field's largest predictor difference `diff` (the field's unit)
/// and its range `range` (the largest change since the start, same unit), for steps `dt` and
/// `dt_prev` (s) and tolerance `tolerance`: max over the fields of
/// dt / (dt + dt_prev) diff / (tolerance range). Fields that have not changed yet (range 0) are
/// left out.
pub fn step_error(diff: &[f64], range: &[f64], dt: f64, dt_prev: f64, tolerance: f64) -> f64 {
    let lte = dt / (dt + dt_prev);
    diff.iter()
        .zip(range)
        .filter(|(_, &r)| r > 0.0)
        .map(|(&d, &r)| lte * d / (tolerance * r))
        .fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;

    const A: Adapt = Adapt {
        tolerance: 1e-3,
        dt_min: 1e-3,
        dt_max: 100.0,
        growth: 2.0,
        cut: 0.25,
        newton_target: 10,
    };

    #[test]
    fn small_errors_grow_the_step_by_at_most_the_growth_factor() {
        let mut c = Controller::new(A, 1.0);
        assert!(c.converged(1.0, None, false, 1));
        assert_eq!(c.step_from(0.0, 1e9), (2.0, Reason::Growth));
        // err = 1e-6: the controller would multiply by ~100; growth caps it at 2.
        assert!(c.converged(2.0, Some(1e-6), false, 1));
        assert_eq!(c.step_from(0.0, 1e9), (4.0, Reason::Growth));
        // err = 0.5 with err_prev = 1e-6: 0.9 0.5^-0.35 (1e-6)^0.2 = 0.07: cut to 0.25 at most.
        assert!(c.converged(4.0, Some(0.5), false, 1));
        let (dt, reason) = c.step_from(0.0, 1e9);
        assert_eq!(reason, Reason::Error);
        assert!((dt - 4.0 * 0.25).abs() < 1e-12, "{dt}");
    }

    #[test]
    fn the_step_at_the_tolerance_shrinks_by_the_safety_factor() {
        // err = 1 twice: 0.9 * 1 * 1 = 0.9.
        let mut c = Controller::new(A, 1.0);
        assert!(c.converged(1.0, Some(1.0), false, 1));
        assert!(c.converged(1.0, Some(1.0), false, 1));
        let (dt, reason) = c.step_from(0.0, 1e9);
        assert!((dt - 0.9).abs() < 1e-12 && reason == Reason::Error, "{dt}");
    }

    #[test]
    fn a_large_error_is_rejected_unless_the_crack_grew() {
        let mut c = Controller::new(A, 1.0);
        // err = 16: 0.9 / 4 = 0.225, below the cut 0.25: retry at 0.25.
        assert!(!c.converged(1.0, Some(16.0), false, 1));
        assert_eq!(c.step_from(0.0, 1e9), (0.25, Reason::Rejected));
        // The same error in a station with splits is accepted; the next step still shrinks.
        let mut c = Controller::new(A, 1.0);
        assert!(c.converged(1.0, Some(16.0), true, 1));
        assert_eq!(c.step_from(0.0, 1e9), (0.25, Reason::Splits));
    }

    #[test]
    fn a_step_that_took_many_newton_iterations_holds_the_next_back() {
        // 20 iterations for a target of 10: the next step is half as long, whatever the error.
        let mut c = Controller::new(A, 1.0);
        assert!(c.converged(1.0, None, false, 20));
        assert_eq!(c.step_from(0.0, 1e9), (0.5, Reason::Iterations));
        assert!(c.converged(0.5, Some(1e-6), false, 20));
        assert_eq!(c.step_from(0.0, 1e9), (0.25, Reason::Iterations));
        // 100 iterations: at most the cut (0.25); 10 iterations: the error decides again.
        assert!(c.converged(0.25, Some(1e-6), false, 100));
        assert_eq!(c.step_from(0.0, 1e9), (0.0625, Reason::Iterations));
        assert!(c.converged(0.0625, Some(1e-6), false, 10));
        assert_eq!(c.step_from(0.0, 1e9), (0.125, Reason::Growth));
    }

    #[test]
    fn limits_and_output_times() {
        let mut c = Controller::new(A, 80.0);
        assert!(c.converged(80.0, None, false, 1));
        assert_eq!(c.step_from(0.0, 1e9), (100.0, Reason::Maximum));
        // Land on the output time at 150 from 60 (90 left, within 1.1 steps): stretched to it.
        let (dt, reason) = c.step_from(60.0, 150.0);
        assert!((dt - 90.0).abs() < 1e-12 && reason == Reason::Output);
        // 250 left: the full step.
        assert_eq!(c.step_from(0.0, 250.0), (100.0, Reason::Maximum));
        // Divergence cuts by 0.25 down to dt_min, then the run cannot go on.
        let mut c = Controller::new(A, 0.01);
        assert!(c.diverged(0.01).is_ok());
        assert_eq!(c.step_from(0.0, 1e9), (0.0025, Reason::Divergence));
        assert!(c.diverged(0.0025).is_err());
    }

    #[test]
    fn step_error_weighs_each_field_by_its_range() {
        // p: diff 2e-3 of a range of 1 (tolerance 1e-3), dt = dt_prev: 0.5 * 2 = 1.
        // u: diff 1e-9 of 1e-5: 0.5 * 1e-4 / 1e-3 = 0.05. T unchanged so far: left out.
        let e = step_error(&[1e-9, 2e-3, 5.0], &[1e-5, 1.0, 0.0], 1.0, 1.0, 1e-3);
        assert!((e - 1.0).abs() < 1e-12, "{e}");
    }
}
