//! Facet loads: `int_Gamma v . f0` with f0 = -t (traction t, Pa) or f0 = p n (pressure).

use super::TermSetup;
use crate::assembly::{BoundaryTerm, FacetPoint, Kink};
use crate::fe::CellKind;
use crate::kernels::traction;

/// A traction vector `traction(facet, x)` (Pa) on displacement field 0; default
/// quadrature degree 2 order.
pub struct Traction<F> {
    traction: F,
    pub(super) setup: TermSetup,
}

impl<F: Fn(usize, &[f64; 3]) -> [f64; 3]> Traction<F> {
    /// The traction.
    pub fn new(traction: F) -> Self {
        Traction {
            traction,
            setup: TermSetup::default(),
        }
    }
}

impl<F: Fn(usize, &[f64; 3]) -> [f64; 3]> BoundaryTerm for Traction<F> {
    fn test_field(&self) -> usize {
        self.setup.field
    }
    fn quadrature_degree(&self, kind: CellKind) -> usize {
        self.setup.degree(2 * kind.order())
    }
    fn residual(&self, facet: usize, p: &FacetPoint<'_>, f0: &mut [f64; 3]) {
        let v = traction::f0(&(self.traction)(facet, &p.x));
        for c in 0..p.dim {
            f0[c] += v[c];
        }
    }
}

/// A normal pressure `pressure(facet, x)` (Pa, positive pushing on the surface):
/// t = -p n with the facet's outward normal n; default quadrature degree 2 order.
pub struct Pressure<F> {
    pressure: F,
    kink: Option<Kink>,
    pub(super) setup: TermSetup,
}

impl<F: Fn(usize, &[f64; 3]) -> f64> Pressure<F> {
    /// The pressure.
    pub fn new(pressure: F) -> Self {
        Pressure {
            pressure,
            kink: None,
            setup: TermSetup::default(),
        }
    }

    /// A pressure that has a kink across a plane (water up to its level): the facets the
    /// plane crosses are integrated on each side of it.
    pub fn with_kink(mut self, kink: Kink) -> Self {
        self.kink = Some(kink);
        self
    }
}

impl<F: Fn(usize, &[f64; 3]) -> f64> BoundaryTerm for Pressure<F> {
    fn test_field(&self) -> usize {
        self.setup.field
    }
    fn quadrature_degree(&self, kind: CellKind) -> usize {
        self.setup.degree(2 * kind.order())
    }
    fn kink(&self) -> Option<Kink> {
        self.kink
    }
    fn residual(&self, facet: usize, p: &FacetPoint<'_>, f0: &mut [f64; 3]) {
        let v = traction::f0_pressure((self.pressure)(facet, &p.x), &p.normal);
        for c in 0..p.dim {
            f0[c] += v[c];
        }
    }
}
