//! Facet loads: `int_Gamma v . f0` with f0 = -t (traction t, Pa) or f0 = p n (pressure).

use crate::assembly::{BoundaryTerm, FacetPoint};
use crate::fe::Shape;
use crate::kernels::traction;

/// A traction vector `traction(facet, x)` (Pa) on displacement field 0; default
/// quadrature degree 2 order.
pub struct Traction<F> {
    traction: F,
    field: usize,
    degree: Option<usize>,
}

impl<F: Fn(usize, &[f64; 3]) -> [f64; 3]> Traction<F> {
    /// The traction.
    pub fn new(traction: F) -> Self {
        Traction {
            traction,
            field: 0,
            degree: None,
        }
    }
    /// Use field `field` as the displacement.
    pub fn on_field(mut self, field: usize) -> Self {
        self.field = field;
        self
    }
    /// Override the quadrature degree.
    pub fn with_quadrature_degree(mut self, degree: usize) -> Self {
        self.degree = Some(degree);
        self
    }
}

impl<F: Fn(usize, &[f64; 3]) -> [f64; 3]> BoundaryTerm for Traction<F> {
    fn test_field(&self) -> usize {
        self.field
    }
    fn quadrature_degree(&self, shape: Shape) -> usize {
        self.degree.unwrap_or(2 * shape.order())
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
    field: usize,
    degree: Option<usize>,
}

impl<F: Fn(usize, &[f64; 3]) -> f64> Pressure<F> {
    /// The pressure.
    pub fn new(pressure: F) -> Self {
        Pressure {
            pressure,
            field: 0,
            degree: None,
        }
    }
    /// Use field `field` as the displacement.
    pub fn on_field(mut self, field: usize) -> Self {
        self.field = field;
        self
    }
    /// Override the quadrature degree.
    pub fn with_quadrature_degree(mut self, degree: usize) -> Self {
        self.degree = Some(degree);
        self
    }
}

impl<F: Fn(usize, &[f64; 3]) -> f64> BoundaryTerm for Pressure<F> {
    fn test_field(&self) -> usize {
        self.field
    }
    fn quadrature_degree(&self, shape: Shape) -> usize {
        self.degree.unwrap_or(2 * shape.order())
    }
    fn residual(&self, facet: usize, p: &FacetPoint<'_>, f0: &mut [f64; 3]) {
        let v = traction::f0_pressure((self.pressure)(facet, &p.x), &p.normal);
        for c in 0..p.dim {
            f0[c] += v[c];
        }
    }
}
