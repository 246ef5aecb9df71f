//! The time level of a transient assembly: the state at t_n, the step dt and the weight
//! theta of the theta scheme (theta = 1 backward Euler, 1/2 Crank-Nicolson).

use super::DofValues;
use std::fmt;

/// A time step dt (s) and the weight theta of the new level, validated: dt positive and
/// finite, theta in (0, 1]. theta >= 1/2 is unconditionally stable; theta = 1 (backward
/// Euler) damps the non-smooth start of a step load, theta = 1/2 is second order.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct TimeStep {
    dt: f64,
    theta: f64,
}

/// An invalid [`TimeStep`]; the message names the quantity and the value.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum TimeStepError {
    /// dt not positive or not finite.
    #[error("time step dt must be positive and finite, got dt = {0} s")]
    Dt(f64),
    /// theta outside (0, 1].
    #[error("time-stepping weight theta must lie in (0, 1], got theta = {0}")]
    Theta(f64),
}

impl TimeStep {
    /// Step `dt` (s) with weight `theta`.
    pub fn new(dt: f64, theta: f64) -> Result<TimeStep, TimeStepError> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(TimeStepError::Dt(dt));
        }
        if !(theta > 0.0 && theta <= 1.0) {
            return Err(TimeStepError::Theta(theta));
        }
        Ok(TimeStep { dt, theta })
    }
    /// Backward Euler (theta = 1) with step `dt` (s).
    pub fn backward_euler(dt: f64) -> Result<TimeStep, TimeStepError> {
        TimeStep::new(dt, 1.0)
    }
    /// The step t_{n+1} - t_n (s).
    pub fn dt(&self) -> f64 {
        self.dt
    }
    /// The weight of the new level (-).
    pub fn theta(&self) -> f64 {
        self.theta
    }
}

/// What a transient assembly knows besides the current (t_{n+1}) state: the converged
/// state at t_n and the step. Terms see the previous fields at each quadrature point as
/// [`super::Point::previous`] and the step as [`super::Point::step`]. Stationary
/// assemblies pass `None` instead.
#[derive(Copy, Clone)]
pub struct TimeLevel<'a> {
    /// The state at t_n, with the same DOF numbering as the current state.
    pub previous: &'a dyn DofValues,
    /// dt and theta.
    pub step: TimeStep,
}

impl<'a> TimeLevel<'a> {
    /// The level with state `previous` at t_n and step `step`.
    pub fn new(previous: &'a dyn DofValues, step: TimeStep) -> TimeLevel<'a> {
        TimeLevel { previous, step }
    }
}

impl fmt::Debug for TimeLevel<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("TimeLevel")
            .field("step", &self.step)
            .finish_non_exhaustive()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn validation_names_the_value() {
        assert!(TimeStep::new(1e-3, 0.5).is_ok());
        assert_eq!(TimeStep::backward_euler(2.0).unwrap().theta(), 1.0);
        for dt in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            let e = TimeStep::new(dt, 1.0).unwrap_err();
            assert!(e.to_string().contains("time step dt"), "{e}");
        }
        assert!(TimeStep::new(-2.5, 1.0)
            .unwrap_err()
            .to_string()
            .contains("-2.5"));
        for th in [0.0, -0.1, 1.5, f64::NAN] {
            let e = TimeStep::new(1.0, th).unwrap_err();
            assert!(e.to_string().contains("theta"), "{e}");
        }
    }
}
