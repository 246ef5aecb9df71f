//! Storage in the fluid mass balance: `int q (1/M) (p - p_n) / dt` (1/s per unit
//! volume), 1/M = (b - n)/K_s + n/K_w. A rate term: it needs a [`TimeLevel`].
//!
//! [`TimeLevel`]: crate::assembly::TimeLevel

use super::PoroSetup;
use crate::assembly::{Couplings, Point, PointJacobian, PointResidual, VolumeTerm};
use crate::fe::CellKind;
use crate::kernels::storage;
use crate::materials::Poroelastic;

/// f0_p = (p - p_n) / (M dt), g0_pp = 1 / (M dt) (test field p). Default quadrature
/// degree 2 (P1 times P1).
pub struct Storage<M> {
    material: M,
    pub(super) setup: PoroSetup,
}

impl<M: Fn(usize) -> Poroelastic> Storage<M> {
    /// Storage on fields u = 0, p = 1.
    pub fn new(material: M) -> Self {
        Storage {
            material,
            setup: PoroSetup::default(),
        }
    }
}

impl<M: Fn(usize) -> Poroelastic> VolumeTerm for Storage<M> {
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
        let inv_m = (self.material)(cell).inverse_biot_modulus();
        let (now, before) = (&p.fields[self.setup.p], &p.previous[self.setup.p]);
        r.f0[0] += storage::f0_p(inv_m, now.value[0], before.value[0], dt);
    }
    fn couplings(&self, trial: usize) -> Couplings {
        if trial == self.setup.p {
            Couplings::G0
        } else {
            Couplings::NONE
        }
    }
    fn jacobian(&self, cell: usize, trial: usize, p: &Point<'_>, j: &mut PointJacobian) {
        if trial == self.setup.p {
            let dt = p.step.expect("checked by the assembly").dt();
            j.g0[0][0] += storage::g0_pp((self.material)(cell).inverse_biot_modulus(), dt);
        }
    }
}
