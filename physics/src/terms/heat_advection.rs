//! Heat advected by the Darcy flux in the energy balance: `int w rho_w c_w q . grad T_theta`
//! with q = -(k/mu_w)(grad p - rho_w g) at t_{n+1} and the theta-weighted temperature
//! gradient (see [`crate::kernels::heat_advection`]). It couples T to p.

use super::ThmSetup;
use crate::assembly::{Couplings, Point, PointJacobian, PointResidual, VolumeTerm};
use crate::fe::CellKind;
use crate::kernels::{heat_advection, Vector};
use crate::materials::Thermal;

/// f0_T = a . grad T_theta, a = rho_w c_w q (test field T; depends on grad T and grad p
/// through g1). Default quadrature degree 2.
pub struct HeatAdvection<M> {
    material: M,
    gravity: [f64; 3],
    pub(super) setup: ThmSetup,
}

impl<M: Fn(usize) -> Thermal> HeatAdvection<M> {
    /// Advection on fields u = 0, p = 1, T = 2 with gravity `gravity` (m/s^2).
    pub fn new(material: M, gravity: [f64; 3]) -> Self {
        HeatAdvection {
            material,
            gravity,
            setup: ThmSetup::default(),
        }
    }
}

/// The theta-weighted temperature gradient at a point (K/m) and theta.
pub(super) fn grad_t_theta(p: &Point<'_>, t: usize) -> (Vector, f64) {
    let now = p.fields[t].grad[0];
    match p.step {
        Some(s) => {
            let (th, before) = (s.theta(), p.previous[t].grad[0]);
            (
                std::array::from_fn(|d| th * now[d] + (1.0 - th) * before[d]),
                th,
            )
        }
        None => (now, 1.0),
    }
}

/// The advective coefficient a = rho_w c_w q (W/(m^2 K)) at a point.
pub(super) fn advective_coefficient(m: &Thermal, p: &Point<'_>, pf: usize, g: &[f64; 3]) -> Vector {
    heat_advection::advective_coefficient(
        p.dim,
        m.fluid_heat_capacity(),
        m.mobility(),
        &p.fields[pf].grad[0],
        m.fluid_density(),
        g,
    )
}

impl<M: Fn(usize) -> Thermal> VolumeTerm for HeatAdvection<M> {
    fn test_field(&self) -> usize {
        self.setup.t
    }
    fn quadrature_degree(&self, _kind: CellKind) -> usize {
        self.setup.degree(2)
    }
    fn residual(&self, cell: usize, p: &Point<'_>, r: &mut PointResidual) {
        let m = (self.material)(cell);
        let a = advective_coefficient(&m, p, self.setup.p, &self.gravity);
        let (gt, _) = grad_t_theta(p, self.setup.t);
        r.f0[0] += heat_advection::f0_t(p.dim, &a, &gt);
    }
    fn couplings(&self, trial: usize) -> Couplings {
        if trial == self.setup.t || trial == self.setup.p {
            Couplings {
                g1: true,
                ..Couplings::NONE
            }
        } else {
            Couplings::NONE
        }
    }
    fn jacobian(&self, cell: usize, trial: usize, p: &Point<'_>, j: &mut PointJacobian) {
        let m = (self.material)(cell);
        let (gt, theta) = grad_t_theta(p, self.setup.t);
        let g = if trial == self.setup.t {
            let a = advective_coefficient(&m, p, self.setup.p, &self.gravity);
            heat_advection::g1_tt(p.dim, &a, theta)
        } else if trial == self.setup.p {
            heat_advection::g1_tp(p.dim, m.fluid_heat_capacity(), m.mobility(), &gt)
        } else {
            return;
        };
        for f in 0..p.dim {
            j.g1[0][0][f] += g[f];
        }
    }
}
