//! Crack terms on the interface elements ([`crate::assembly::InterfaceTerm`]): the cohesive law
//! of [`crate::kernels::cohesive`] with its history, and the fluid pressure on the lips.

use crate::assembly::{InterfaceJacobian, InterfacePoint, InterfaceResidual, InterfaceTerm};
use crate::kernels::cohesive::{response, CohesiveHistory};
use crate::materials::CohesiveLaw;

/// The cohesive traction (and contact with friction when the lips close) of `law`, from the
/// history of the last accepted step at each interface point (`history[face * n_points + q]`).
pub struct CohesiveTraction<'a> {
    law: &'a CohesiveLaw,
    history: &'a [CohesiveHistory],
}

impl<'a> CohesiveTraction<'a> {
    /// The term; `history` holds one entry per quadrature point of every interface element.
    pub fn new(law: &'a CohesiveLaw, history: &'a [CohesiveHistory]) -> Self {
        CohesiveTraction { law, history }
    }

    fn at(&self, p: &InterfacePoint) -> crate::kernels::cohesive::CohesiveResponse {
        let h = &self.history[p.face * p.n_points + p.q];
        response(self.law, [p.now.opening, p.now.slip], h)
    }
}

impl InterfaceTerm for CohesiveTraction<'_> {
    fn residual(&self, p: &InterfacePoint, r: &mut InterfaceResidual) {
        let t = self.at(p).traction;
        r.traction[0] += t[0];
        r.traction[1] += t[1];
    }
    fn jacobian(&self, p: &InterfacePoint, j: &mut InterfaceJacobian) {
        let k = self.at(p).tangent;
        for a in 0..2 {
            for b in 0..2 {
                j.traction_jump[a][b] += k[a][b];
            }
        }
    }
}

/// A fluid pressure on both lips, t_n = -p (Pa): prescribed by `pressure(x)`.
pub struct LipPressure<F> {
    pressure: F,
}

impl<F: Fn(&[f64; 3]) -> f64> LipPressure<F> {
    /// The prescribed pressure (Pa) at x (m).
    pub fn prescribed(pressure: F) -> Self {
        LipPressure { pressure }
    }
}

impl<F: Fn(&[f64; 3]) -> f64> InterfaceTerm for LipPressure<F> {
    fn residual(&self, p: &InterfacePoint, r: &mut InterfaceResidual) {
        r.traction[0] -= (self.pressure)(&p.x);
    }
    fn jacobian(&self, _p: &InterfacePoint, _j: &mut InterfaceJacobian) {}
}
