//! Body force in the momentum balance: `int v . f0` with f0 = -f (N/m^3).

use crate::assembly::{Point, PointResidual, VolumeTerm};
use crate::fe::Shape;
use crate::kernels::body_force;

/// A body force density `force(cell, x)` (N/m^3) acting on displacement field 0.
pub struct BodyForce<F> {
    force: F,
    field: usize,
    degree_of: fn(Shape) -> usize,
    degree: Option<usize>,
}

fn order(s: Shape) -> usize {
    s.order()
}

fn twice_order(s: Shape) -> usize {
    2 * s.order()
}

impl<F: Fn(usize, &[f64; 3]) -> [f64; 3]> BodyForce<F> {
    /// A force density depending on the cell and position (N/m^3); default quadrature
    /// degree 2 order.
    pub fn density(force: F) -> Self {
        BodyForce {
            force,
            field: 0,
            degree_of: twice_order,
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

fn gravity<R: Fn(usize) -> f64>(
    rho: R,
    g: [f64; 3],
) -> BodyForce<impl Fn(usize, &[f64; 3]) -> [f64; 3]> {
    BodyForce {
        force: move |cell: usize, _x: &[f64; 3]| {
            let r = rho(cell);
            [r * g[0], r * g[1], r * g[2]]
        },
        field: 0,
        degree_of: order,
        degree: None,
    }
}

impl BodyForce<fn(usize, &[f64; 3]) -> [f64; 3]> {
    /// Gravity rho g with density `rho(cell)` (kg/m^3) and acceleration `g` (m/s^2, e.g.
    /// `[0, -9.81, 0]`); default quadrature degree `order` (exact for the constant load).
    pub fn gravity<R: Fn(usize) -> f64>(
        rho: R,
        g: [f64; 3],
    ) -> BodyForce<impl Fn(usize, &[f64; 3]) -> [f64; 3]> {
        gravity(rho, g)
    }
}

impl<F: Fn(usize, &[f64; 3]) -> [f64; 3]> VolumeTerm for BodyForce<F> {
    fn test_field(&self) -> usize {
        self.field
    }
    fn quadrature_degree(&self, shape: Shape) -> usize {
        self.degree.unwrap_or((self.degree_of)(shape))
    }
    fn residual(&self, cell: usize, p: &Point<'_>, r: &mut PointResidual) {
        let f0 = body_force::f0_force(&(self.force)(cell, &p.x));
        for c in 0..p.dim {
            r.f0[c] += f0[c];
        }
    }
}
