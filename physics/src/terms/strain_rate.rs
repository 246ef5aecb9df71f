//! Rate of volumetric strain in the fluid mass balance: `int q b (div u - div u_n) / dt`
//! (1/s per unit volume). A rate term: it needs a [`TimeLevel`].
//!
//! [`TimeLevel`]: crate::assembly::TimeLevel

use super::PoroSetup;
use crate::assembly::{Couplings, Point, PointJacobian, PointResidual, VolumeTerm};
use crate::fe::CellKind;
use crate::kernels::strain_rate;
use crate::materials::Poroelastic;

/// f0_p = b (div u - div u_n) / dt (test field p, depends on u through g1). Default
/// quadrature degree `order` (P1 test times the derivative of the order-`order` u basis).
pub struct StrainRate<M> {
    material: M,
    pub(super) setup: PoroSetup,
}

impl<M: Fn(usize) -> Poroelastic> StrainRate<M> {
    /// The term on fields u = 0, p = 1.
    pub fn new(material: M) -> Self {
        StrainRate {
            material,
            setup: PoroSetup::default(),
        }
    }
}

impl<M: Fn(usize) -> Poroelastic> VolumeTerm for StrainRate<M> {
    fn test_field(&self) -> usize {
        self.setup.p
    }
    fn quadrature_degree(&self, kind: CellKind) -> usize {
        self.setup.degree(kind.order())
    }
    fn needs_time_level(&self) -> bool {
        true
    }
    fn residual(&self, cell: usize, p: &Point<'_>, r: &mut PointResidual) {
        let dt = p.step.expect("checked by the assembly").dt();
        let b = (self.material)(cell).biot();
        let (now, before) = (&p.fields[self.setup.u], &p.previous[self.setup.u]);
        r.f0[0] += strain_rate::f0_p(p.dim, b, &now.grad, &before.grad, dt);
    }
    fn couplings(&self, trial: usize) -> Couplings {
        if trial == self.setup.u {
            Couplings {
                g1: true,
                ..Couplings::NONE
            }
        } else {
            Couplings::NONE
        }
    }
    fn jacobian(&self, cell: usize, trial: usize, p: &Point<'_>, j: &mut PointJacobian) {
        if trial != self.setup.u {
            return;
        }
        let dt = p.step.expect("checked by the assembly").dt();
        let g = strain_rate::g1_pu(p.dim, (self.material)(cell).biot(), dt);
        for e in 0..p.dim {
            j.g1[0][e][e] += g[0][e][e];
        }
    }
}
