//! Heat conduction in the energy balance: `int grad w . lambda grad T`, theta-weighted
//! between t_n and t_{n+1} in a transient assembly (steady in a stationary one).

use super::ThmSetup;
use crate::assembly::{Couplings, Point, PointJacobian, PointResidual, VolumeTerm};
use crate::fe::CellKind;
use crate::kernels::heat_conduction;
use crate::materials::Thermal;

/// f1_T = lambda (theta grad T + (1 - theta) grad T_n), g3_TT = theta lambda (test field T).
/// Default quadrature degree 1 (constant P1 gradients on straight cells).
pub struct HeatConduction<M> {
    material: M,
    pub(super) setup: ThmSetup,
}

impl<M: Fn(usize) -> Thermal> HeatConduction<M> {
    /// Conduction on fields u = 0, p = 1, T = 2.
    pub fn new(material: M) -> Self {
        HeatConduction {
            material,
            setup: ThmSetup::default(),
        }
    }
}

impl<M: Fn(usize) -> Thermal> VolumeTerm for HeatConduction<M> {
    fn test_field(&self) -> usize {
        self.setup.t
    }
    fn quadrature_degree(&self, _kind: CellKind) -> usize {
        self.setup.degree(1)
    }
    fn residual(&self, cell: usize, p: &Point<'_>, r: &mut PointResidual) {
        let m = (self.material)(cell);
        let now = &p.fields[self.setup.t].grad[0];
        let (theta, before) = match p.step {
            Some(s) => (s.theta(), &p.previous[self.setup.t].grad[0]),
            None => (1.0, now),
        };
        let f = heat_conduction::f1_t(p.dim, m.conductivity(), theta, now, before);
        for d in 0..p.dim {
            r.f1[0][d] += f[d];
        }
    }
    fn couplings(&self, trial: usize) -> Couplings {
        if trial == self.setup.t {
            Couplings::G3
        } else {
            Couplings::NONE
        }
    }
    fn jacobian(&self, cell: usize, trial: usize, p: &Point<'_>, j: &mut PointJacobian) {
        if trial != self.setup.t {
            return;
        }
        let theta = p.step.map_or(1.0, |s| s.theta());
        let g = heat_conduction::g3_tt(p.dim, (self.material)(cell).conductivity(), theta);
        for d in 0..p.dim {
            for f in 0..p.dim {
                j.g3[0][0][d][f] += g[d][f];
            }
        }
    }
}
