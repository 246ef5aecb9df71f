//! Thermal pressurization in the fluid mass balance: `- int q beta_T (T - T_n) / dt`
//! (1/s per unit volume). A rate term: it needs a [`TimeLevel`].
//!
//! [`TimeLevel`]: crate::assembly::TimeLevel

use super::ThmSetup;
use crate::assembly::{Couplings, Point, PointJacobian, PointResidual, VolumeTerm};
use crate::fe::CellKind;
use crate::kernels::thermal_pressurization;
use crate::materials::Thermal;

/// f0_p = -beta_T (T - T_n) / dt, g0_pT = -beta_T / dt (test field p, depends on T).
/// Default quadrature degree 2.
pub struct ThermalPressurization<M> {
    material: M,
    pub(super) setup: ThmSetup,
}

impl<M: Fn(usize) -> Thermal> ThermalPressurization<M> {
    /// The term on fields u = 0, p = 1, T = 2.
    pub fn new(material: M) -> Self {
        ThermalPressurization {
            material,
            setup: ThmSetup::default(),
        }
    }
}

impl<M: Fn(usize) -> Thermal> VolumeTerm for ThermalPressurization<M> {
    fn test_field(&self) -> usize {
        self.setup.p
    }
    fn quadrature_degree(&self, _kind: CellKind) -> usize {
        self.setup.degree(2)
    }
    fn needs_time_level(&self) -> bool {
        true
    }
    fn residual(&self, cell: usize, p: &Point<'_>, r: &mut PointResidual) {
        let dt = p.step.expect("checked by the assembly").dt();
        let beta = (self.material)(cell).pressurization();
        let (now, before) = (&p.fields[self.setup.t], &p.previous[self.setup.t]);
        r.f0[0] += thermal_pressurization::f0_p(beta, now.value[0], before.value[0], dt);
    }
    fn couplings(&self, trial: usize) -> Couplings {
        if trial == self.setup.t {
            Couplings::G0
        } else {
            Couplings::NONE
        }
    }
    fn jacobian(&self, cell: usize, trial: usize, p: &Point<'_>, j: &mut PointJacobian) {
        if trial == self.setup.t {
            let dt = p.step.expect("checked by the assembly").dt();
            let beta = (self.material)(cell).pressurization();
            j.g0[0][0] += thermal_pressurization::g0_pt(beta, dt);
        }
    }
}
