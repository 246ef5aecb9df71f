//! SUPG stabilisation of the advected heat (see [`crate::kernels::supg`]):
//! `int (tau v . grad w) R`, written as f1_T = beta a R with the strong residual
//! R = C (T - T_n)/dt + a . grad T_theta - s of the energy balance. It needs a
//! [`TimeLevel`] (the storage part of R) and the size of each cell.
//!
//! [`TimeLevel`]: crate::assembly::TimeLevel

use super::heat_advection::{grad_t_theta, Advection};
use super::{NoFluidLaw, ThmSetup};
use crate::assembly::{Couplings, Point, PointJacobian, PointResidual, VolumeTerm};
use crate::fe::CellKind;
use crate::kernels::{heat_storage, supg};
use crate::materials::{FluidState, Thermal};

/// The stabilisation with the cell size `size(cell)` (m) and the volumetric heat source
/// `source(cell, x)` (W/m^3, at t_{n+theta}) that the strong residual subtracts. Test field T,
/// depends on T (g2, g3) and on grad p (g3). Default quadrature degree 2. With a fluid law
/// (`with_fluid`) the flux follows mu_w(T) and rho_w(T) as in [`super::HeatAdvection`].
pub struct Supg<M, H, S, L = NoFluidLaw> {
    material: M,
    size: H,
    source: S,
    gravity: [f64; 3],
    fluid: Option<L>,
    pub(super) setup: ThmSetup,
}

impl<M, H, S> Supg<M, H, S>
where
    M: Fn(usize) -> Thermal,
    H: Fn(usize) -> f64,
    S: Fn(usize, &[f64; 3]) -> f64,
{
    /// The stabilisation on fields u = 0, p = 1, T = 2, with gravity `gravity` (m/s^2).
    pub fn new(material: M, size: H, source: S, gravity: [f64; 3]) -> Self {
        Supg {
            material,
            size,
            source,
            gravity,
            fluid: None,
            setup: ThmSetup::default(),
        }
    }
}

impl<M, H, S, L> Supg<M, H, S, L> {
    /// Let the Darcy flux follow mu_w(T) and rho_w(T) of `law(cell, T)`.
    pub fn with_fluid<L2: Fn(usize, f64) -> FluidState>(self, law: L2) -> Supg<M, H, S, L2> {
        Supg {
            material: self.material,
            size: self.size,
            source: self.source,
            gravity: self.gravity,
            fluid: Some(law),
            setup: self.setup,
        }
    }
}

impl<M, H, S, L> Supg<M, H, S, L>
where
    M: Fn(usize) -> Thermal,
    H: Fn(usize) -> f64,
    S: Fn(usize, &[f64; 3]) -> f64,
    L: Fn(usize, f64) -> FluidState,
{
    fn at(&self, cell: usize, p: &Point<'_>) -> (supg::Supg, Thermal, Advection, f64, f64) {
        let m = (self.material)(cell);
        let step = p.step.expect("checked by the assembly");
        let state = self
            .fluid
            .as_ref()
            .map(|law| law(cell, p.fields[self.setup.t].value[0]));
        let adv = Advection::at(&m, p, self.setup.p, state, &self.gravity);
        let (gt, theta) = grad_t_theta(p, self.setup.t);
        let (now, before) = (&p.fields[self.setup.t], &p.previous[self.setup.t]);
        let r0 = heat_storage::f0_t(m.heat_capacity(), now.value[0], before.value[0], step.dt())
            - (self.source)(cell, &p.x);
        let s = supg::Supg::new(
            p.dim,
            (self.size)(cell),
            m.mean_conductivity(),
            &adv.a,
            r0,
            &gt,
        );
        (s, m, adv, theta, step.dt())
    }
}

impl<M, H, S, L> VolumeTerm for Supg<M, H, S, L>
where
    M: Fn(usize) -> Thermal,
    H: Fn(usize) -> f64,
    S: Fn(usize, &[f64; 3]) -> f64,
    L: Fn(usize, f64) -> FluidState,
{
    fn test_field(&self) -> usize {
        self.setup.t
    }
    fn quadrature_degree(&self, _kind: CellKind) -> usize {
        self.setup.degree(2)
    }
    fn needs_time_level(&self) -> bool {
        true
    }
    fn residual(&self, cell: usize, p: &Point<'_>, r: &mut PointResidual) {
        let (s, ..) = self.at(cell, p);
        for d in 0..p.dim {
            r.f1[0][d] += s.f1[d];
        }
    }
    fn couplings(&self, trial: usize) -> Couplings {
        if trial == self.setup.t {
            Couplings {
                g2: true,
                g3: true,
                ..Couplings::NONE
            }
        } else if trial == self.setup.p {
            Couplings::G3
        } else {
            Couplings::NONE
        }
    }
    fn jacobian(&self, cell: usize, trial: usize, p: &Point<'_>, j: &mut PointJacobian) {
        let (s, m, adv, theta, dt) = self.at(cell, p);
        let dim = p.dim;
        if trial == self.setup.t {
            // dR/dT = C/dt, dR/d grad T = theta a; beta a = df1/dr0; and a follows T through
            // the fluid law: df1/dT += df1/da . da/dT.
            let a = adv.a;
            let c_dt = heat_storage::g0_tt(m.heat_capacity(), dt);
            for d in 0..dim {
                j.g2[0][0][d] += s.df1_dr0[d] * c_dt;
                for e in 0..dim {
                    j.g2[0][0][d] += s.df1_da[d][e] * adv.da_dt[e];
                }
                for f in 0..dim {
                    j.g3[0][0][d][f] += s.df1_dr0[d] * theta * a[f];
                }
            }
        } else if trial == self.setup.p {
            // a = -rho_w c_w (k/mu_w)(grad p - rho_w g): da[e]/d grad p[f] = -rho_w c_w mob[e][f].
            let (rc, mob) = (m.fluid_heat_capacity(), &adv.fluid.mobility);
            for d in 0..dim {
                for f in 0..dim {
                    let mut v = 0.0;
                    for e in 0..dim {
                        v -= s.df1_da[d][e] * rc * mob[e][f];
                    }
                    j.g3[0][0][d][f] += v;
                }
            }
        }
    }
}
