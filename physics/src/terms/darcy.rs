//! Darcy flow in the fluid mass balance: `int grad q . (k/mu_w) (grad p - rho_w g)`,
//! theta-weighted between t_n and t_{n+1} in a transient assembly,
//! f1_p = (k/mu_w) (theta (grad p - rho_w g) + (1 - theta)(grad p_n - rho_w g)) (m/s).
//! In a stationary assembly (no time level) it is the steady flux (theta = 1).

use super::PoroSetup;
use crate::assembly::{Couplings, Point, PointJacobian, PointResidual, VolumeTerm};
use crate::fe::CellKind;
use crate::kernels::darcy;
use crate::materials::Poroelastic;

/// Darcy flux with the cell's mobility k/mu_w and fluid density, and gravity `g`
/// (m/s^2). Test field p; g3_pp = theta k/mu_w. Default quadrature degree 1 (the P1
/// gradients are constant on straight cells).
pub struct Darcy<M> {
    material: M,
    gravity: [f64; 3],
    pub(super) setup: PoroSetup,
}

impl<M: Fn(usize) -> Poroelastic> Darcy<M> {
    /// Darcy flow on fields u = 0, p = 1 with gravity `gravity` (m/s^2, e.g.
    /// `[0, -9.81, 0]`; zero for none).
    pub fn new(material: M, gravity: [f64; 3]) -> Self {
        Darcy {
            material,
            gravity,
            setup: PoroSetup::default(),
        }
    }
}

impl<M: Fn(usize) -> Poroelastic> VolumeTerm for Darcy<M> {
    fn test_field(&self) -> usize {
        self.setup.p
    }
    fn quadrature_degree(&self, _kind: CellKind) -> usize {
        self.setup.degree(1)
    }
    fn residual(&self, cell: usize, p: &Point<'_>, r: &mut PointResidual) {
        let m = (self.material)(cell);
        let now = &p.fields[self.setup.p].grad[0];
        let (theta, before) = match p.step {
            Some(s) => (s.theta(), &p.previous[self.setup.p].grad[0]),
            None => (1.0, now),
        };
        let f = darcy::f1_p(
            p.dim,
            m.mobility(),
            theta,
            now,
            before,
            m.fluid_density(),
            &self.gravity,
        );
        for d in 0..p.dim {
            r.f1[0][d] += f[d];
        }
    }
    fn couplings(&self, trial: usize) -> Couplings {
        if trial == self.setup.p {
            Couplings::G3
        } else {
            Couplings::NONE
        }
    }
    fn jacobian(&self, cell: usize, trial: usize, p: &Point<'_>, j: &mut PointJacobian) {
        if trial != self.setup.p {
            return;
        }
        let theta = p.step.map_or(1.0, |s| s.theta());
        let g = darcy::g3_pp(p.dim, (self.material)(cell).mobility(), theta);
        for d in 0..p.dim {
            for f in 0..p.dim {
                j.g3[0][0][d][f] += g[d][f];
            }
        }
    }
}
