//! Darcy flow in the fluid mass balance: `int grad q . (k/mu_w) (grad p - rho_w g)`,
//! theta-weighted between t_n and t_{n+1} in a transient assembly,
//! f1_p = (k/mu_w) (theta (grad p - rho_w g) + (1 - theta)(grad p_n - rho_w g)) (m/s).
//! In a stationary assembly (no time level) it is the steady flux (theta = 1).
//!
//! With a [`FluidLaw`] (`with_fluid`), mu_w and rho_w follow the temperature at t_{n+1}: the
//! mobility is scaled by mu_ref / mu_w(T), the buoyancy uses rho_w(T), and the term depends on
//! T (g2_pT).
//!
//! [`FluidLaw`]: crate::materials::FluidLaw

use super::{NoFluidLaw, PoroSetup};
use crate::assembly::{Couplings, Point, PointJacobian, PointResidual, VolumeTerm};
use crate::fe::CellKind;
use crate::kernels::{darcy, Tensor};
use crate::materials::{FluidState, Poroelastic};

/// Darcy flux with the cell's mobility k/mu_w and fluid density, and gravity `g`
/// (m/s^2). Test field p; g3_pp = theta k/mu_w. Default quadrature degree 1 (the P1
/// gradients are constant on straight cells; 2 with a fluid law, whose T varies in the cell).
pub struct Darcy<M, L = NoFluidLaw> {
    material: M,
    gravity: [f64; 3],
    /// The temperature field and the fluid at (cell, T (K)), if mu_w and rho_w depend on T.
    fluid: Option<(usize, L)>,
    pub(super) setup: PoroSetup,
}

/// The mobility (m^2/(Pa s)) and fluid density (kg/m^3) at a point, with their temperature
/// derivatives (zero without a fluid law).
#[derive(Copy, Clone, Debug)]
pub(super) struct PointFluid {
    pub mobility: Tensor,
    pub d_mobility: Tensor,
    pub density: f64,
    pub d_density: f64,
}

impl PointFluid {
    /// The reference mobility `mobility` and density `density` as they are at a point whose
    /// fluid is `state` (if it depends on temperature).
    pub fn new(mobility: &Tensor, density: f64, state: Option<FluidState>) -> PointFluid {
        match state {
            None => PointFluid {
                mobility: *mobility,
                d_mobility: [[0.0; 3]; 3],
                density,
                d_density: 0.0,
            },
            Some(s) => PointFluid {
                mobility: mobility.map(|r| r.map(|v| v * s.mobility_scale)),
                d_mobility: mobility.map(|r| r.map(|v| v * s.d_mobility_scale)),
                density: s.density,
                d_density: s.d_density,
            },
        }
    }
}

impl<M: Fn(usize) -> Poroelastic> Darcy<M> {
    /// Darcy flow on fields u = 0, p = 1 with gravity `gravity` (m/s^2, e.g.
    /// `[0, -9.81, 0]`; zero for none).
    pub fn new(material: M, gravity: [f64; 3]) -> Self {
        Darcy {
            material,
            gravity,
            fluid: None,
            setup: PoroSetup::default(),
        }
    }
}

impl<M, L> Darcy<M, L> {
    /// Let the viscosity and density follow the temperature field `t` through
    /// `law(cell, T)`; the mobility of the material is the one at the reference viscosity.
    pub fn with_fluid<L2: Fn(usize, f64) -> FluidState>(self, t: usize, law: L2) -> Darcy<M, L2> {
        Darcy {
            material: self.material,
            gravity: self.gravity,
            fluid: Some((t, law)),
            setup: self.setup,
        }
    }
}

impl<M: Fn(usize) -> Poroelastic, L: Fn(usize, f64) -> FluidState> Darcy<M, L> {
    /// The fluid at point `p` of `cell`, and theta.
    fn at(&self, cell: usize, p: &Point<'_>) -> (PointFluid, f64) {
        let m = (self.material)(cell);
        let state = self
            .fluid
            .as_ref()
            .map(|(t, law)| law(cell, p.fields[*t].value[0]));
        let theta = p.step.map_or(1.0, |s| s.theta());
        (
            PointFluid::new(m.mobility(), m.fluid_density(), state),
            theta,
        )
    }
    /// The pressure gradients at t_{n+1} and t_n (Pa/m).
    fn gradients<'p>(&self, p: &'p Point<'_>) -> (&'p [f64; 3], &'p [f64; 3]) {
        let now = &p.fields[self.setup.p].grad[0];
        match p.step {
            Some(_) => (now, &p.previous[self.setup.p].grad[0]),
            None => (now, now),
        }
    }
}

impl<M: Fn(usize) -> Poroelastic, L: Fn(usize, f64) -> FluidState> VolumeTerm for Darcy<M, L> {
    fn test_field(&self) -> usize {
        self.setup.p
    }
    fn quadrature_degree(&self, _kind: CellKind) -> usize {
        self.setup.degree(if self.fluid.is_some() { 2 } else { 1 })
    }
    fn residual(&self, cell: usize, p: &Point<'_>, r: &mut PointResidual) {
        let (fl, theta) = self.at(cell, p);
        let (now, before) = self.gradients(p);
        let f = darcy::f1_p(
            p.dim,
            &fl.mobility,
            theta,
            now,
            before,
            fl.density,
            &self.gravity,
        );
        for d in 0..p.dim {
            r.f1[0][d] += f[d];
        }
    }
    fn couplings(&self, trial: usize) -> Couplings {
        if trial == self.setup.p {
            Couplings::G3
        } else if self.fluid.as_ref().is_some_and(|(t, _)| *t == trial) {
            Couplings {
                g2: true,
                ..Couplings::NONE
            }
        } else {
            Couplings::NONE
        }
    }
    fn jacobian(&self, cell: usize, trial: usize, p: &Point<'_>, j: &mut PointJacobian) {
        let (fl, theta) = self.at(cell, p);
        if trial == self.setup.p {
            let g = darcy::g3_pp(p.dim, &fl.mobility, theta);
            for d in 0..p.dim {
                for f in 0..p.dim {
                    j.g3[0][0][d][f] += g[d][f];
                }
            }
        } else if self.fluid.as_ref().is_some_and(|(t, _)| *t == trial) {
            let (now, before) = self.gradients(p);
            let g = darcy::g2_pt(
                p.dim,
                &fl.mobility,
                &fl.d_mobility,
                theta,
                now,
                before,
                fl.density,
                fl.d_density,
                &self.gravity,
            );
            for d in 0..p.dim {
                j.g2[0][0][d] += g[d];
            }
        }
    }
}
