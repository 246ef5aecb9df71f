//! In-situ stress: the constant f1_u = sigma_0 + b p_0 I of
//! [`crate::kernels::initial_stress`], so that the total stress is sigma_0 at u = 0, p = p_0.

use super::PoroSetup;
use crate::assembly::{Point, PointResidual, VolumeTerm};
use crate::fe::CellKind;
use crate::kernels::{initial_stress, Tensor};
use crate::materials::Poroelastic;

/// The in-situ state `state(cell, x) -> (sigma_0, p_0)` (total stress, Pa, tension positive;
/// pore pressure, Pa) on the displacement field; `material(cell)` gives b. Default quadrature
/// degree 2 order (a state linear in x times the gradient of the order-`order` basis).
pub struct InitialStress<M, S> {
    material: M,
    state: S,
    pub(super) setup: PoroSetup,
}

impl<M, S> InitialStress<M, S>
where
    M: Fn(usize) -> Poroelastic,
    S: Fn(usize, &[f64; 3]) -> (Tensor, f64),
{
    /// The in-situ stress on fields u = 0, p = 1.
    pub fn new(material: M, state: S) -> Self {
        InitialStress {
            material,
            state,
            setup: PoroSetup::default(),
        }
    }
}

impl<M, S> VolumeTerm for InitialStress<M, S>
where
    M: Fn(usize) -> Poroelastic,
    S: Fn(usize, &[f64; 3]) -> (Tensor, f64),
{
    fn test_field(&self) -> usize {
        self.setup.u
    }
    fn quadrature_degree(&self, kind: CellKind) -> usize {
        self.setup.degree(2 * kind.order())
    }
    fn residual(&self, cell: usize, p: &Point<'_>, r: &mut PointResidual) {
        let (sigma0, p0) = (self.state)(cell, &p.x);
        let f = initial_stress::f1_u(p.dim, &sigma0, (self.material)(cell).biot(), p0);
        for i in 0..p.dim {
            for j in 0..p.dim {
                r.f1[i][j] += f[i][j];
            }
        }
    }
}
