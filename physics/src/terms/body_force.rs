//! Body force in the momentum balance: `int v . f0` with f0 = -f (N/m^3).

use super::TermSetup;
use crate::assembly::{Point, PointResidual, VolumeTerm};
use crate::fe::CellKind;
use crate::kernels::body_force;

/// A body force density `force(cell, x)` (N/m^3) acting on displacement field 0.
pub struct BodyForce<F> {
    force: F,
    /// Default quadrature degree on a kind.
    degree_of: fn(CellKind) -> usize,
    pub(super) setup: TermSetup,
}

impl<F: Fn(usize, &[f64; 3]) -> [f64; 3]> BodyForce<F> {
    /// A force density depending on the cell and position (N/m^3); default quadrature
    /// degree 2 order.
    pub fn density(force: F) -> Self {
        BodyForce {
            force,
            degree_of: |k| 2 * k.order(),
            setup: TermSetup::default(),
        }
    }
}

impl BodyForce<fn(usize, &[f64; 3]) -> [f64; 3]> {
    /// Gravity rho g with density `rho(cell)` (kg/m^3) and acceleration `g` (m/s^2, e.g.
    /// `[0, -9.81, 0]`); default quadrature degree `order` (exact for the constant load).
    pub fn gravity<R: Fn(usize) -> f64>(
        rho: R,
        g: [f64; 3],
    ) -> BodyForce<impl Fn(usize, &[f64; 3]) -> [f64; 3]> {
        BodyForce {
            force: move |cell: usize, _x: &[f64; 3]| {
                let r = rho(cell);
                [r * g[0], r * g[1], r * g[2]]
            },
            degree_of: |k| k.order(),
            setup: TermSetup::default(),
        }
    }
}

impl<F: Fn(usize, &[f64; 3]) -> [f64; 3]> VolumeTerm for BodyForce<F> {
    fn test_field(&self) -> usize {
        self.setup.field
    }
    fn quadrature_degree(&self, kind: CellKind) -> usize {
        self.setup.degree((self.degree_of)(kind))
    }
    fn residual(&self, cell: usize, p: &Point<'_>, r: &mut PointResidual) {
        let f0 = body_force::f0_force(&(self.force)(cell, &p.x));
        for c in 0..p.dim {
            r.f0[c] += f0[c];
        }
    }
}
