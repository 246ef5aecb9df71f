//! Heat conduction in the energy balance (Fourier's law): the heat flux is
//! -lambda grad T (W/m^2); its divergence, integrated by parts, gives `int grad w . f1_T`
//! with the theta-weighted f1_T = lambda (theta grad T + (1 - theta) grad T_n) (W/m^2) and
//! g3_TT = theta lambda (W/(m K)). It is the same linear flux law as Darcy's without
//! gravity, so it is [`super::darcy`]'s kernel with the conductivity in place of the
//! mobility.

use super::{darcy, Tensor, Vector};

/// f1_T (W/m^2) for the conductivity tensor `lambda` (W/(m K)), weight `theta` (-) and the
/// temperature gradients `grad_t`, `grad_t_n` at t_{n+1} and t_n (K/m).
pub fn f1_t(dim: usize, lambda: &Tensor, theta: f64, grad_t: &Vector, grad_t_n: &Vector) -> Vector {
    darcy::f1_p(dim, lambda, theta, grad_t, grad_t_n, 0.0, &[0.0; 3])
}

/// `g3[d][f] = d f1_T[d] / d grad_T[f]` = theta lambda[d][f] (W/(m K)).
pub fn g3_tt(dim: usize, lambda: &Tensor, theta: f64) -> Tensor {
    darcy::g3_pp(dim, lambda, theta)
}

/// The conductive heat flux -lambda grad T (W/m^2), for post-processing.
pub fn heat_flux(dim: usize, lambda: &Tensor, grad_t: &Vector) -> Vector {
    darcy::velocity(dim, lambda, grad_t, 0.0, &[0.0; 3])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn heat_flows_down_the_gradient() {
        let lambda = [[2.0, 0.5, 0.0], [0.5, 3.0, 0.0], [0.0, 0.0, 1.0]];
        // 10 K/m along x: -lambda grad T = (-20, -5) W/m^2.
        let q = heat_flux(2, &lambda, &[10.0, 0.0, 0.0]);
        assert_eq!(q, [-20.0, -5.0, 0.0]);
        let f = f1_t(2, &lambda, 0.5, &[10.0, 0.0, 0.0], &[30.0, 0.0, 0.0]);
        assert_eq!(f, [40.0, 10.0, 0.0]);
        assert_eq!(g3_tt(2, &lambda, 0.5)[0][1], 0.25);
    }
}
