//! Heat leaving through boundary facets, tested with the P1 temperature basis:
//! [`HeatFlux`] (a prescribed outward normal heat flux) and [`Convection`] (exchange
//! h (T - T_inf) with an ambient fluid). Both act at t_{n+1}.

use super::ThmSetup;
use crate::assembly::{BoundaryTerm, FacetPoint};
use crate::fe::CellKind;
use crate::kernels::heat_flux;

/// Outward normal heat flux `flux(facet, x)` (W/m^2; negative heats the body). Default
/// quadrature degree 2.
pub struct HeatFlux<F> {
    flux: F,
    pub(super) setup: ThmSetup,
}

impl<F: Fn(usize, &[f64; 3]) -> f64> HeatFlux<F> {
    /// A flux on fields u = 0, p = 1, T = 2.
    pub fn new(flux: F) -> Self {
        HeatFlux {
            flux,
            setup: ThmSetup::default(),
        }
    }
}

impl<F: Fn(usize, &[f64; 3]) -> f64> BoundaryTerm for HeatFlux<F> {
    fn test_field(&self) -> usize {
        self.setup.t
    }
    fn quadrature_degree(&self, _kind: CellKind) -> usize {
        self.setup.degree(2)
    }
    fn residual(&self, facet: usize, p: &FacetPoint<'_>, f0: &mut [f64; 3]) {
        f0[0] += heat_flux::f0_prescribed((self.flux)(facet, &p.x));
    }
}

/// Convective exchange h (T - T_inf) with the film coefficient `h` (W/(m^2 K)) and the
/// ambient temperature `ambient` (K). Default quadrature degree 2 (P1 times P1).
pub struct Convection {
    h: f64,
    ambient: f64,
    pub(super) setup: ThmSetup,
}

impl Convection {
    /// Convection on fields u = 0, p = 1, T = 2.
    pub fn new(h: f64, ambient: f64) -> Self {
        Convection {
            h,
            ambient,
            setup: ThmSetup::default(),
        }
    }
    /// Use fields `u`, `p`, `t` of the assembly call.
    pub fn on_fields(mut self, u: usize, p: usize, t: usize) -> Self {
        self.setup = ThmSetup {
            u,
            p,
            t,
            ..self.setup
        };
        self
    }
}

impl BoundaryTerm for Convection {
    fn test_field(&self) -> usize {
        self.setup.t
    }
    fn quadrature_degree(&self, _kind: CellKind) -> usize {
        self.setup.degree(2)
    }
    fn residual(&self, _facet: usize, p: &FacetPoint<'_>, f0: &mut [f64; 3]) {
        let t = p.fields[self.setup.t].value[0];
        f0[0] += heat_flux::f0_convective(self.h, t, self.ambient);
    }
    fn couples(&self, trial: usize) -> bool {
        trial == self.setup.t
    }
    fn jacobian(&self, _facet: usize, trial: usize, _p: &FacetPoint<'_>, g0: &mut [[f64; 3]; 3]) {
        if trial == self.setup.t {
            g0[0][0] += heat_flux::g0_convective(self.h);
        }
    }
}
