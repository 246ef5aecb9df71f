//! Volumetric heat source in the energy balance: `- int w s` for a heat production per unit
//! volume s (W/m^3). Point sources use [`super::point_source_residual`] with the power
//! (W, or W/m per unit thickness in 2D) in place of the fluid rate.

use super::ThmSetup;
use crate::assembly::{Point, PointResidual, VolumeTerm};
use crate::fe::CellKind;
use crate::kernels::heat_source;

/// A heat production `rate(cell, x)` (W/m^3, positive heating) on the temperature field;
/// for the theta scheme give it at t_{n+theta}. Default quadrature degree 2.
pub struct HeatSource<F> {
    rate: F,
    pub(super) setup: ThmSetup,
}

impl<F: Fn(usize, &[f64; 3]) -> f64> HeatSource<F> {
    /// A source on fields u = 0, p = 1, T = 2.
    pub fn new(rate: F) -> Self {
        HeatSource {
            rate,
            setup: ThmSetup::default(),
        }
    }
}

impl<F: Fn(usize, &[f64; 3]) -> f64> VolumeTerm for HeatSource<F> {
    fn test_field(&self) -> usize {
        self.setup.t
    }
    fn quadrature_degree(&self, _kind: CellKind) -> usize {
        self.setup.degree(2)
    }
    fn residual(&self, cell: usize, p: &Point<'_>, r: &mut PointResidual) {
        r.f0[0] += heat_source::f0_t((self.rate)(cell, &p.x));
    }
}
