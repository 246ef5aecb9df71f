//! The time stepper (DESIGN.md s.4): fixed steps on the grid k dt, or the adaptive controller's
//! ([`crate::timestep`]), landing on every output time and on t_end; a step whose solve failed is
//! cut (halved with fixed steps, at most `max_cuts` times in a row; the controller's cut with
//! adaptive steps) and doubled back after each success, never past its station.

use super::system::System;
use crate::config::Time;
use crate::parallel::Fatal;
use crate::timestep::{Controller, Reason};
use mpi::collective::SystemOperation;
use mpi::topology::SimpleCommunicator;
use mpi::traits::*;
use petsc::Vector;
use serde::{Deserialize, Serialize};

/// The next output time after `t` (s), or t_end.
fn next_stop(time: &Time, t: f64) -> f64 {
    time.output_times
        .iter()
        .copied()
        .find(|&to| to > t * (1.0 + 1e-12))
        .unwrap_or(time.t_end)
}

/// One time step from t_n to its station, in sub-steps after failed solves.
pub struct Step {
    /// The station t_{n+1} (s) and why the step has its size.
    pub station: f64,
    pub reason: Reason,
    /// The next output time or t_end (s).
    stop: f64,
    /// The sub-step in use (s): halved on each failed solve, doubled back after each success.
    dt_sub: f64,
    /// Halvings in a row (fixed steps).
    cuts: usize,
    /// `[time] dt` (s) with fixed steps.
    fixed_dt: Option<f64>,
}

/// Why a step cannot go on.
pub struct Stalled(pub String);

impl Step {
    /// The step from `t` (s): the next grid point k dt of `time` (or t_end), landing on an
    /// output time between; or with `controller` its step, landing on the next output time.
    pub fn from(time: &Time, controller: Option<&Controller>, t: f64) -> Step {
        let stop = next_stop(time, t);
        let (station, reason) = match controller {
            None => {
                let k = (t / time.dt + 1e-6).floor() + 1.0;
                let grid = (k * time.dt).min(time.t_end);
                if stop < grid * (1.0 - 1e-9) {
                    (stop, Reason::Output)
                } else {
                    (grid, Reason::Fixed)
                }
            }
            Some(c) => {
                let (dt, reason) = c.step_from(t, stop);
                let station = if reason == Reason::Output {
                    stop
                } else {
                    t + dt
                };
                (station, reason)
            }
        };
        Step {
            station,
            reason,
            stop,
            dt_sub: station - t,
            cuts: 0,
            fixed_dt: controller.is_none().then_some(time.dt),
        }
    }

    /// The sub-step's size as the stepper chose it (s), free of the round-off of t_{n+1} - t_n:
    /// `[time] dt` halved once per cut with fixed steps, the controller's step with adaptive
    /// ones. The scale of the mass-balance rows follows it ([`super::model::Model::p_scale`]).
    pub fn size(&self) -> f64 {
        match self.fixed_dt {
            Some(dt) => dt * 0.5f64.powi(self.cuts as i32),
            None => self.dt_sub,
        }
    }

    /// Whether the station is reached from `t` (s).
    pub fn reached(&self, t: f64) -> bool {
        t >= self.station * (1.0 - 1e-12)
    }

    /// The next sub-step from `t` (s): its length (s) and its end (s). A sub-step that is the
    /// step's [`Step::size`] but for the round-off of t_{n+1} - t_n has that size exactly, so
    /// that equal steps have bit-equal sizes (and a linear problem keeps its Jacobian).
    pub fn sub_step(&self, t: f64) -> (f64, f64) {
        let dt = self.dt_sub.min(self.station - t);
        let end = if dt == self.station - t {
            self.station
        } else {
            t + dt
        };
        let size = self.size();
        let dt = if (dt - size).abs() <= 1e-12 * size {
            size
        } else {
            dt
        };
        (dt, end)
    }

    /// The solve of the sub-step `dt` (s) from `t` (s) failed: the step is cut (the controller
    /// moves the station with it), at most `max_cuts` halvings in a row with fixed steps.
    /// Returns the next sub-step's length.
    pub fn cut(
        &mut self,
        controller: Option<&mut Controller>,
        (t, dt): (f64, f64),
        (max_cuts, dt_min): (usize, f64),
    ) -> Result<f64, Stalled> {
        if let Some(c) = controller {
            if c.diverged(dt).is_err() {
                return Err(Stalled(format!(
                    "the step {dt:.3e} s cannot be cut below dt_min = {dt_min:.3e} s"
                )));
            }
            return Ok(self.retry(c, t));
        }
        self.cuts += 1;
        self.dt_sub = dt / 2.0;
        if self.cuts > max_cuts {
            return Err(Stalled(format!(
                "dt was cut {max_cuts} times to {dt:.3e} s"
            )));
        }
        Ok(self.dt_sub)
    }

    /// Solves the step again from `t` (s) with the controller's new step (a rejected error or a
    /// failed solve); returns its length (s).
    pub fn retry(&mut self, c: &Controller, t: f64) -> f64 {
        let (dt_next, why) = c.step_from(t, self.stop);
        (self.station, self.reason, self.dt_sub) = (t + dt_next, why, dt_next);
        dt_next
    }

    /// A sub-step was accepted: a halved step is doubled back.
    pub fn accepted(&mut self) {
        if self.cuts > 0 {
            self.cuts -= 1;
            self.dt_sub *= 2.0;
        }
    }
}

/// Whether the accepted `step`-th station `t` (s) is an output time of `time`.
pub fn is_output(time: &Time, step: usize, t: f64) -> bool {
    time.output_every.is_some_and(|k| step.is_multiple_of(k))
        || time
            .output_times
            .iter()
            .any(|&to| (to - t).abs() <= 1e-9 * to.abs().max(time.dt))
        || t >= time.t_end * (1.0 - 1e-12)
}

/// The smallest and largest value of each field (u, p and T) so far, over all ranks and
/// accepted steps: the range an adaptive step's error is measured on ([`crate::timestep`]).
#[derive(Serialize, Deserialize)]
pub struct FieldExtremes {
    fields: usize,
    /// The smallest and largest value of each field.
    lo: Vec<f64>,
    hi: Vec<f64>,
}

impl FieldExtremes {
    /// The extremes of the `fields` first fields of the state of `sys`. Collective.
    pub fn new(world: &SimpleCommunicator, sys: &System, fields: usize) -> Result<Self, Fatal> {
        let mut e = FieldExtremes {
            fields,
            lo: vec![f64::INFINITY; fields],
            hi: vec![f64::NEG_INFINITY; fields],
        };
        e.update(world, sys)?;
        Ok(e)
    }

    /// This rank's owned entries of `x`, by field (indices into the owned array).
    fn by_field(&self, sys: &System) -> Vec<std::ops::Range<usize>> {
        let (dofs, rank) = (&sys.disc.dofs, sys.disc.rank);
        let start = dofs.owned_range(rank).start;
        (0..self.fields)
            .map(|f| {
                let r = dofs.field_owned_range(f, rank);
                r.start - start..r.end - start
            })
            .collect()
    }

    /// Takes in the state of `sys` (an accepted step). Collective.
    pub fn update(&mut self, world: &SimpleCommunicator, sys: &System) -> Result<(), Fatal> {
        let x = sys.x.with_array(|a| a.to_vec())?;
        let (mut lo, mut hi) = (self.lo.clone(), self.hi.clone());
        for (f, r) in self.by_field(sys).into_iter().enumerate() {
            for &v in &x[r] {
                lo[f] = lo[f].min(v);
                hi[f] = hi[f].max(v);
            }
        }
        world.all_reduce_into(&lo[..], &mut self.lo[..], SystemOperation::min());
        world.all_reduce_into(&hi[..], &mut self.hi[..], SystemOperation::max());
        Ok(())
    }

    /// The error of the step just solved (1: at the tolerance): the state of `sys` against the
    /// predictor from `(x_n, x_{n-1})`, for steps `(dt, dt_prev, tolerance)`. Collective.
    pub fn step_error(
        &self,
        world: &SimpleCommunicator,
        sys: &System,
        (x_n, x_old): (&Vector, &Vector),
        (dt, dt_prev, tolerance): (f64, f64, f64),
    ) -> Result<f64, Fatal> {
        let (x, a, b) = (
            sys.x.with_array(|v| v.to_vec())?,
            x_n.with_array(|v| v.to_vec())?,
            x_old.with_array(|v| v.to_vec())?,
        );
        let ratio = dt / dt_prev;
        let mut diff = [0.0f64; 3];
        for (f, r) in self.by_field(sys).into_iter().enumerate() {
            for i in r {
                let predicted = a[i] + ratio * (a[i] - b[i]);
                diff[f] = diff[f].max((x[i] - predicted).abs());
            }
        }
        let mut global = [0.0; 3];
        world.all_reduce_into(&diff[..], &mut global[..], SystemOperation::max());
        let range: Vec<f64> = (0..self.fields)
            .map(|f| (self.hi[f] - self.lo[f]).max(0.0))
            .collect();
        Ok(crate::timestep::step_error(
            &global[..self.fields],
            &range,
            dt,
            dt_prev,
            tolerance,
        ))
    }
}
