//! Thermal strain in the momentum balance: `int grad v : (-K alpha_s (T - T0) I)`, so that
//! with [`super::Elasticity`] the effective stress is C : (eps - alpha_s/3 (T - T0) I).

use super::ThmSetup;
use crate::assembly::{Couplings, Point, PointJacobian, PointResidual, VolumeTerm};
use crate::fe::CellKind;
use crate::kernels::thermal_strain;
use crate::materials::Thermal;

/// f1_u = -K alpha_s (T - T0) I (test field u, depends on T) with the stress-free
/// temperature `t0` (K). Default quadrature degree `order`.
pub struct ThermalStrain<M> {
    material: M,
    t0: f64,
    pub(super) setup: ThmSetup,
}

impl<M: Fn(usize) -> Thermal> ThermalStrain<M> {
    /// The term on fields u = 0, p = 1, T = 2.
    pub fn new(material: M, t0: f64) -> Self {
        ThermalStrain {
            material,
            t0,
            setup: ThmSetup::default(),
        }
    }
}

impl<M: Fn(usize) -> Thermal> VolumeTerm for ThermalStrain<M> {
    fn test_field(&self) -> usize {
        self.setup.u
    }
    fn quadrature_degree(&self, kind: CellKind) -> usize {
        self.setup.degree(kind.order())
    }
    fn residual(&self, cell: usize, p: &Point<'_>, r: &mut PointResidual) {
        let k_alpha = (self.material)(cell).stress_coefficient();
        let t = p.fields[self.setup.t].value[0];
        let f = thermal_strain::f1_u(p.dim, k_alpha, t, self.t0);
        for i in 0..p.dim {
            r.f1[i][i] += f[i][i];
        }
    }
    fn couplings(&self, trial: usize) -> Couplings {
        if trial == self.setup.t {
            Couplings {
                g2: true,
                ..Couplings::NONE
            }
        } else {
            Couplings::NONE
        }
    }
    fn jacobian(&self, cell: usize, trial: usize, p: &Point<'_>, j: &mut PointJacobian) {
        if trial != self.setup.t {
            return;
        }
        let g = thermal_strain::g2_ut(p.dim, (self.material)(cell).stress_coefficient());
        for c in 0..p.dim {
            j.g2[c][0][c] += g[c][0][c];
        }
    }
}
