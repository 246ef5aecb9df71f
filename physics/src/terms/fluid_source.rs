//! Volumetric fluid source in the fluid mass balance: `- int q Q` for an injection rate
//! per unit volume Q (1/s), and the nodal load of a point source.

use super::PoroSetup;
use crate::assembly::{Point, PointResidual, VolumeTerm};
use crate::fe::{CellKind, LocatedPoint};
use crate::kernels::fluid_source;

/// A source density `rate(cell, x)` (1/s, positive injecting) on the pressure field.
/// For the theta scheme, give the rate at t_{n+theta} (or theta Q_{n+1} + (1 - theta)
/// Q_n). Default quadrature degree 2.
pub struct FluidSource<F> {
    rate: F,
    pub(super) setup: PoroSetup,
}

impl<F: Fn(usize, &[f64; 3]) -> f64> FluidSource<F> {
    /// A source on fields u = 0, p = 1.
    pub fn new(rate: F) -> Self {
        FluidSource {
            rate,
            setup: PoroSetup::default(),
        }
    }
}

impl<F: Fn(usize, &[f64; 3]) -> f64> VolumeTerm for FluidSource<F> {
    fn test_field(&self) -> usize {
        self.setup.p
    }
    fn quadrature_degree(&self, _kind: CellKind) -> usize {
        self.setup.degree(2)
    }
    fn residual(&self, cell: usize, p: &Point<'_>, r: &mut PointResidual) {
        r.f0[0] += fluid_source::f0_p((self.rate)(cell, &p.x));
    }
}

/// Residual entries `-rate N_a(x_s)` of a point source of `rate` (m^3/s, or m^2/s per
/// unit thickness in 2D; positive injecting) at a point located in its cell by
/// [`crate::fe::locate_point`], for the cell's vertex pressure DOFs in vertex order (the
/// app adds them to the residual of the one rank that owns the cell).
pub fn point_source_residual(rate: f64, at: &LocatedPoint) -> Vec<f64> {
    let v = at.vertex_values();
    fluid_source::point_load(rate, v)[..v.len()].to_vec()
}
