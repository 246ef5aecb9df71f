//! Biot coupling in the momentum balance: `int grad v : (-b p I)`, so that with
//! [`super::Elasticity`] on the drained moduli the u equation carries the total stress
//! sigma = C : eps - b p I (Pa).

use super::PoroSetup;
use crate::assembly::{Couplings, Point, PointJacobian, PointResidual, VolumeTerm};
use crate::fe::CellKind;
use crate::kernels::biot_coupling;
use crate::materials::Poroelastic;

/// f1_u = -b p I (test field u, depends on p); `material(cell)` gives the cell's
/// poroelastic material. Default quadrature degree `order` (P1 p times grad of the
/// order-`order` u basis).
pub struct BiotCoupling<M> {
    material: M,
    pub(super) setup: PoroSetup,
}

impl<M: Fn(usize) -> Poroelastic> BiotCoupling<M> {
    /// The coupling on fields u = 0, p = 1.
    pub fn new(material: M) -> Self {
        BiotCoupling {
            material,
            setup: PoroSetup::default(),
        }
    }
}

impl<M: Fn(usize) -> Poroelastic> VolumeTerm for BiotCoupling<M> {
    fn test_field(&self) -> usize {
        self.setup.u
    }
    fn quadrature_degree(&self, kind: CellKind) -> usize {
        self.setup.degree(kind.order())
    }
    fn residual(&self, cell: usize, p: &Point<'_>, r: &mut PointResidual) {
        let b = (self.material)(cell).biot();
        let f = biot_coupling::f1_u(p.dim, b, p.fields[self.setup.p].value[0]);
        for i in 0..p.dim {
            r.f1[i][i] += f[i][i];
        }
    }
    fn couplings(&self, trial: usize) -> Couplings {
        if trial == self.setup.p {
            Couplings {
                g2: true,
                ..Couplings::NONE
            }
        } else {
            Couplings::NONE
        }
    }
    fn jacobian(&self, cell: usize, trial: usize, p: &Point<'_>, j: &mut PointJacobian) {
        if trial != self.setup.p {
            return;
        }
        let g = biot_coupling::g2_up(p.dim, (self.material)(cell).biot());
        for c in 0..p.dim {
            j.g2[c][0][c] += g[c][0][c];
        }
    }
}
