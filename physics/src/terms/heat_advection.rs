//! Heat advected by the Darcy flux in the energy balance: `int w rho_w c_w q . grad T_theta`
//! with q = -(k/mu_w)(grad p - rho_w g) at t_{n+1} and the theta-weighted temperature
//! gradient (see [`crate::kernels::heat_advection`]). It couples T to p, and with a fluid law
//! (`with_fluid`: mu_w(T), rho_w(T) at T_{n+1}) the flux itself depends on T.

use super::darcy::PointFluid;
use super::{NoFluidLaw, ThmSetup};
use crate::assembly::{Couplings, Point, PointJacobian, PointResidual, VolumeTerm};
use crate::fe::CellKind;
use crate::kernels::{darcy, heat_advection, Vector};
use crate::materials::{FluidState, Thermal};

/// f0_T = a . grad T_theta, a = rho_w c_w q (test field T; depends on grad T and grad p
/// through g1, and on T through g0 with a fluid law). Default quadrature degree 2.
pub struct HeatAdvection<M, L = NoFluidLaw> {
    material: M,
    gravity: [f64; 3],
    fluid: Option<L>,
    pub(super) setup: ThmSetup,
}

impl<M: Fn(usize) -> Thermal> HeatAdvection<M> {
    /// Advection on fields u = 0, p = 1, T = 2 with gravity `gravity` (m/s^2).
    pub fn new(material: M, gravity: [f64; 3]) -> Self {
        HeatAdvection {
            material,
            gravity,
            fluid: None,
            setup: ThmSetup::default(),
        }
    }
}

impl<M, L> HeatAdvection<M, L> {
    /// Let the Darcy flux follow mu_w(T) and rho_w(T) of `law(cell, T)`.
    pub fn with_fluid<L2: Fn(usize, f64) -> FluidState>(self, law: L2) -> HeatAdvection<M, L2> {
        HeatAdvection {
            material: self.material,
            gravity: self.gravity,
            fluid: Some(law),
            setup: self.setup,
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

/// The advection at a point: the fluid there, a = rho_w c_w q (W/(m^2 K)) and da/dT
/// (W/(m^2 K^2); zero without a fluid law).
pub(super) struct Advection {
    pub fluid: PointFluid,
    pub a: Vector,
    pub da_dt: Vector,
}

impl Advection {
    /// The advection of material `m` at point `p` with the pressure field `pf`, the fluid
    /// `state` (if it depends on temperature) and gravity `g` (m/s^2).
    pub fn at(
        m: &Thermal,
        p: &Point<'_>,
        pf: usize,
        state: Option<FluidState>,
        g: &[f64; 3],
    ) -> Advection {
        let fluid = PointFluid::new(m.mobility(), m.fluid_density(), state);
        let (rc, gp) = (m.fluid_heat_capacity(), &p.fields[pf].grad[0]);
        let a =
            heat_advection::advective_coefficient(p.dim, rc, &fluid.mobility, gp, fluid.density, g);
        // q = -f1_p at theta = 1: da/dT = -rho_w c_w d f1_p/dT.
        let df = darcy::g2_pt(
            p.dim,
            &fluid.mobility,
            &fluid.d_mobility,
            1.0,
            gp,
            gp,
            fluid.density,
            fluid.d_density,
            g,
        );
        Advection {
            fluid,
            a,
            da_dt: df.map(|v| -rc * v),
        }
    }
}

impl<M: Fn(usize) -> Thermal, L: Fn(usize, f64) -> FluidState> HeatAdvection<M, L> {
    fn advection(&self, cell: usize, p: &Point<'_>) -> (Thermal, Advection) {
        let m = (self.material)(cell);
        let state = self
            .fluid
            .as_ref()
            .map(|law| law(cell, p.fields[self.setup.t].value[0]));
        let adv = Advection::at(&m, p, self.setup.p, state, &self.gravity);
        (m, adv)
    }
}

impl<M: Fn(usize) -> Thermal, L: Fn(usize, f64) -> FluidState> VolumeTerm for HeatAdvection<M, L> {
    fn test_field(&self) -> usize {
        self.setup.t
    }
    fn quadrature_degree(&self, _kind: CellKind) -> usize {
        self.setup.degree(2)
    }
    fn residual(&self, cell: usize, p: &Point<'_>, r: &mut PointResidual) {
        let (_, adv) = self.advection(cell, p);
        let (gt, _) = grad_t_theta(p, self.setup.t);
        r.f0[0] += heat_advection::f0_t(p.dim, &adv.a, &gt);
    }
    fn couplings(&self, trial: usize) -> Couplings {
        if trial == self.setup.t {
            Couplings {
                g0: self.fluid.is_some(),
                g1: true,
                ..Couplings::NONE
            }
        } else if trial == self.setup.p {
            Couplings {
                g1: true,
                ..Couplings::NONE
            }
        } else {
            Couplings::NONE
        }
    }
    fn jacobian(&self, cell: usize, trial: usize, p: &Point<'_>, j: &mut PointJacobian) {
        let (m, adv) = self.advection(cell, p);
        let (gt, theta) = grad_t_theta(p, self.setup.t);
        let g = if trial == self.setup.t {
            j.g0[0][0] += heat_advection::f0_t(p.dim, &adv.da_dt, &gt);
            heat_advection::g1_tt(p.dim, &adv.a, theta)
        } else if trial == self.setup.p {
            heat_advection::g1_tp(p.dim, m.fluid_heat_capacity(), &adv.fluid.mobility, &gt)
        } else {
            return;
        };
        for f in 0..p.dim {
            j.g1[0][0][f] += g[f];
        }
    }
}
