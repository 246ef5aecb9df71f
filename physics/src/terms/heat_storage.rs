//! Heat storage in the energy balance: `int w C (T - T_n) / dt` (W/m^3), with the effective
//! heat capacity C = (1 - n) rho_s c_s + n rho_w c_w. A rate term: it needs a [`TimeLevel`].
//!
//! [`TimeLevel`]: crate::assembly::TimeLevel

use super::ThmSetup;
use crate::assembly::{Couplings, Point, PointJacobian, PointResidual, VolumeTerm};
use crate::fe::CellKind;
use crate::kernels::heat_storage;
use crate::materials::Thermal;

/// f0_T = C (T - T_n) / dt, g0_TT = C / dt (test field T). Default quadrature degree 2.
pub struct HeatStorage<M> {
    material: M,
    pub(super) setup: ThmSetup,
}

impl<M: Fn(usize) -> Thermal> HeatStorage<M> {
    /// Heat storage on fields u = 0, p = 1, T = 2.
    pub fn new(material: M) -> Self {
        HeatStorage {
            material,
            setup: ThmSetup::default(),
        }
    }
}

impl<M: Fn(usize) -> Thermal> VolumeTerm for HeatStorage<M> {
    fn test_field(&self) -> usize {
        self.setup.t
    }
    fn quadrature_degree(&self, _kind: CellKind) -> usize {
        self.setup.degree(2)
    }
    fn needs_time_level(&self) -> bool {
        true
    }
    fn residual(&self, cell: usize, p: &Point<'_>, r: &mut PointResidual) {
        let dt = p.step.expect("checked by the assembly").dt();
        let c = (self.material)(cell).heat_capacity();
        let (now, before) = (&p.fields[self.setup.t], &p.previous[self.setup.t]);
        r.f0[0] += heat_storage::f0_t(c, now.value[0], before.value[0], dt);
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
            j.g0[0][0] += heat_storage::g0_tt((self.material)(cell).heat_capacity(), dt);
        }
    }
}
