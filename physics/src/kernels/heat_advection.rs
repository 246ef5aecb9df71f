//! Heat advected by the pore fluid in the energy balance (advective form):
//! f0_T = rho_w c_w q . grad T_theta (W/m^3), with the Darcy flux
//! q = -(k/mu_w) (grad p - rho_w g) (m/s) at t_{n+1} and the theta-weighted temperature
//! gradient grad T_theta = theta grad T + (1 - theta) grad T_n (K/m). With a = rho_w c_w q
//! (W/(m^2 K)):
//! - g1_TT[f] = d f0_T / d grad T[f] = theta a[f];
//! - g1_Tp[f] = d f0_T / d grad p[f] = -rho_w c_w sum_d grad T_theta[d] (k/mu_w)[d][f].

use super::{darcy, Tensor, Vector};

/// The advective coefficient a = rho_w c_w q (W/(m^2 K)) for the fluid heat capacity
/// `rho_c_w` (J/(m^3 K)), mobility `mobility` (m^2/(Pa s)), pressure gradient `grad_p`
/// (Pa/m), fluid density `rho_w` (kg/m^3) and gravity `g` (m/s^2).
pub fn advective_coefficient(
    dim: usize,
    rho_c_w: f64,
    mobility: &Tensor,
    grad_p: &Vector,
    rho_w: f64,
    g: &Vector,
) -> Vector {
    let q = darcy::velocity(dim, mobility, grad_p, rho_w, g);
    [rho_c_w * q[0], rho_c_w * q[1], rho_c_w * q[2]]
}

/// f0_T = a . grad T_theta (W/m^3).
pub fn f0_t(dim: usize, a: &Vector, grad_t_theta: &Vector) -> f64 {
    (0..dim).map(|d| a[d] * grad_t_theta[d]).sum()
}

/// g1_TT[f] = theta a[f] (W/(m^2 K)).
pub fn g1_tt(dim: usize, a: &Vector, theta: f64) -> Vector {
    let mut g = [0.0; 3];
    for f in 0..dim {
        g[f] = theta * a[f];
    }
    g
}

/// g1_Tp[f] = -rho_c_w sum_d grad T_theta[d] mobility[d][f] (W/(m^2 Pa)): how the advected
/// heat follows the pressure gradient.
pub fn g1_tp(dim: usize, rho_c_w: f64, mobility: &Tensor, grad_t_theta: &Vector) -> Vector {
    let mut g = [0.0; 3];
    for f in 0..dim {
        for d in 0..dim {
            g[f] -= rho_c_w * grad_t_theta[d] * mobility[d][f];
        }
    }
    g
}

#[cfg(test)]
mod tests {
    use super::*;

    const MOB: Tensor = [[2e-12, 3e-13, 0.0], [3e-13, 1e-12, 0.0], [0.0, 0.0, 1e-12]];
    const G: Vector = [0.0, -9.81, 0.0];

    fn f0(grad_p: &Vector, grad_t: &Vector) -> f64 {
        let a = advective_coefficient(2, 4.2e6, &MOB, grad_p, 1000.0, &G);
        f0_t(2, &a, grad_t)
    }

    #[test]
    fn g1_are_the_derivatives_of_f0() {
        // f0 is bilinear in (grad p, grad T): central differences are exact up to rounding,
        // ~ eps |f0| / h = 1e-16 * 1e2 / 1 = 1e-14 against entries of 1e-5 (grad p) and 1e-1
        // (grad T): tolerances of 1e-9 relative to each.
        let (gp, gt) = ([2e4, -1e4, 0.0], [30.0, -10.0, 0.0]);
        let a = advective_coefficient(2, 4.2e6, &MOB, &gp, 1000.0, &G);
        let (gtt, gtp) = (g1_tt(2, &a, 1.0), g1_tp(2, 4.2e6, &MOB, &gt));
        for f in 0..2 {
            let (mut p1, mut p2) = (gp, gp);
            p1[f] += 1.0;
            p2[f] -= 1.0;
            let fd = (f0(&p1, &gt) - f0(&p2, &gt)) / 2.0;
            assert!((fd - gtp[f]).abs() < 1e-9 * gtp[f].abs().max(1e-5), "p {f}");
            let (mut t1, mut t2) = (gt, gt);
            t1[f] += 1.0;
            t2[f] -= 1.0;
            let fd = (f0(&gp, &t1) - f0(&gp, &t2)) / 2.0;
            assert!((fd - gtt[f]).abs() < 1e-9 * gtt[f].abs().max(1e-1), "T {f}");
        }
        // Flow along +x (grad p along -x) into a temperature rising along +x: a . grad T > 0,
        // so C dT/dt = -a . grad T < 0: the colder fluid from upstream cools the point.
        let iso = [[1e-12, 0.0, 0.0], [0.0, 1e-12, 0.0], [0.0; 3]];
        let a = advective_coefficient(2, 4.2e6, &iso, &[-1e5, 0.0, 0.0], 0.0, &G);
        assert!((a[0] - 4.2e6 * 1e-7).abs() < 1e-12 && a[1] == 0.0);
        assert!(f0_t(2, &a, &[1.0, 0.0, 0.0]) > 0.0);
    }
}
