//! The fixed-stress term of the preconditioning matrix (see [`crate::kernels::fixed_stress`]),
//! lumped: the row sums `d_i = int phi_i b^2 / (K_dr dt)` of the weighted pressure mass matrix,
//! which `assemble_residual` computes from f0 = b^2 / (K_dr dt) because the P1 basis sums to one.
//! The driver adds `d` to the p-p diagonal of the preconditioning matrix only, never to the
//! Jacobian or the residual. Lumped, the term keeps the p-p block an M-matrix (a Laplacian
//! plus a positive diagonal) that algebraic multigrid coarsens well in every regime; the
//! consistent mass matrix, with its positive off-diagonal entries, stalls GAMG once dt is small
//! and the mass dominates. Needs a [`TimeLevel`] (dt).
//!
//! [`TimeLevel`]: crate::assembly::TimeLevel

use super::PoroSetup;
use crate::assembly::{Point, PointResidual, VolumeTerm};
use crate::fe::CellKind;
use crate::kernels::fixed_stress;
use crate::materials::Poroelastic;

/// f0_p = b^2 / (K_dr dt) (1/(Pa s)): assembled, the lumped fixed-stress diagonal (m^3/(Pa s)).
/// Default quadrature degree 1 (the integrand is the P1 basis times a cellwise constant).
pub struct FixedStress<M> {
    material: M,
    pub(super) setup: PoroSetup,
}

impl<M: Fn(usize) -> Poroelastic> FixedStress<M> {
    /// The fixed-stress diagonal on fields u = 0, p = 1.
    pub fn new(material: M) -> Self {
        FixedStress {
            material,
            setup: PoroSetup::default(),
        }
    }
}

impl<M: Fn(usize) -> Poroelastic> VolumeTerm for FixedStress<M> {
    fn test_field(&self) -> usize {
        self.setup.p
    }
    fn quadrature_degree(&self, _kind: CellKind) -> usize {
        self.setup.degree(1)
    }
    fn needs_time_level(&self) -> bool {
        true
    }
    fn residual(&self, cell: usize, p: &Point<'_>, r: &mut PointResidual) {
        let dt = p.step.expect("checked by the assembly").dt();
        let m = (self.material)(cell);
        let drained = m.drained();
        let k_dr = fixed_stress::drained_modulus(p.dim, drained.lambda(), drained.mu());
        r.f0[0] += fixed_stress::g0_pp(m.biot(), k_dr, dt);
    }
}
