//! Prescribed normal fluid flux on boundary facets: `int_Gamma q qbar` in the fluid mass
//! balance, qbar = q . n (m/s) outward (negative injects). Tested with the P1 pressure
//! basis on the facet's vertices.

use super::PoroSetup;
use crate::assembly::{BoundaryTerm, FacetPoint};
use crate::fe::CellKind;
use crate::kernels::fluid_flux;

/// Outward normal flux `qbar(facet, x)` (m/s) on the pressure field (the term itself does
/// not use the facet normal: the sign is the data's convention). For the theta scheme
/// give qbar at t_{n+theta}. Default quadrature degree 2.
pub struct FluidFlux<F> {
    flux: F,
    pub(super) setup: PoroSetup,
}

impl<F: Fn(usize, &[f64; 3]) -> f64> FluidFlux<F> {
    /// A flux on fields u = 0, p = 1.
    pub fn new(flux: F) -> Self {
        FluidFlux {
            flux,
            setup: PoroSetup::default(),
        }
    }
}

impl<F: Fn(usize, &[f64; 3]) -> f64> BoundaryTerm for FluidFlux<F> {
    fn test_field(&self) -> usize {
        self.setup.p
    }
    fn quadrature_degree(&self, _kind: CellKind) -> usize {
        self.setup.degree(2)
    }
    fn residual(&self, facet: usize, p: &FacetPoint<'_>, f0: &mut [f64; 3]) {
        f0[0] += fluid_flux::f0_p((self.flux)(facet, &p.x));
    }
}
