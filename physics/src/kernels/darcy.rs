//! Darcy flow in the fluid mass balance. The flux (Darcy velocity, m/s) is
//! q = -(k/mu_w) (grad p - rho_w g); its divergence, integrated by parts, gives the term
//! `int grad q . f1_p` with the theta-weighted
//! f1_p = (k/mu_w) (theta (grad p - rho_w g) + (1 - theta) (grad p_n - rho_w g)) (m/s),
//! and g3_pp = d f1_p / d grad p = theta k/mu_w (m^2/(Pa s)).
//! The mobility tensor k/mu_w is passed in, so the same kernel serves anisotropic rock
//! and, later, a crack channel (w^3 / (12 mu_w)).

use super::{Tensor, Vector};

/// f1_p (m/s) for the mobility `mobility` (m^2/(Pa s)), weight `theta` (-), pressure
/// gradients `grad_p` and `grad_p_n` at t_{n+1} and t_n (Pa/m), fluid density `rho_w`
/// (kg/m^3) and gravity `g` (m/s^2). Only the first `dim` components are used.
pub fn f1_p(
    dim: usize,
    mobility: &Tensor,
    theta: f64,
    grad_p: &Vector,
    grad_p_n: &Vector,
    rho_w: f64,
    g: &Vector,
) -> Vector {
    let mut drive = [0.0; 3];
    for d in 0..dim {
        drive[d] = theta * grad_p[d] + (1.0 - theta) * grad_p_n[d] - rho_w * g[d];
    }
    let mut f = [0.0; 3];
    for d in 0..dim {
        for e in 0..dim {
            f[d] += mobility[d][e] * drive[e];
        }
    }
    f
}

/// `g3[d][f] = d f1_p[d] / d grad_p[f]` = `theta mobility[d][f]` (m^2/(Pa s)) (the c = e = 0
/// entry of the generic g3).
pub fn g3_pp(dim: usize, mobility: &Tensor, theta: f64) -> Tensor {
    let mut g = [[0.0; 3]; 3];
    for d in 0..dim {
        for f in 0..dim {
            g[d][f] = theta * mobility[d][f];
        }
    }
    g
}

/// `g2[d] = d f1_p[d] / dT` (m/(s K)) when the mobility `mobility` and the density `rho_w`
/// depend on the temperature, with derivatives `d_mobility` (m^2/(Pa s K)) and `d_rho_w`
/// (kg/(m^3 K)): (d mobility/dT) . drive - mobility . (d rho_w/dT) g.
#[allow(clippy::too_many_arguments)]
pub fn g2_pt(
    dim: usize,
    mobility: &Tensor,
    d_mobility: &Tensor,
    theta: f64,
    grad_p: &Vector,
    grad_p_n: &Vector,
    rho_w: f64,
    d_rho_w: f64,
    g: &Vector,
) -> Vector {
    let mut out = f1_p(dim, d_mobility, theta, grad_p, grad_p_n, rho_w, g);
    for d in 0..dim {
        for e in 0..dim {
            out[d] -= mobility[d][e] * d_rho_w * g[e];
        }
    }
    out
}

/// Darcy velocity q = -(k/mu_w) (grad p - rho_w g) (m/s), for post-processing.
pub fn velocity(dim: usize, mobility: &Tensor, grad_p: &Vector, rho_w: f64, g: &Vector) -> Vector {
    let f = f1_p(dim, mobility, 1.0, grad_p, grad_p, rho_w, g);
    [-f[0], -f[1], -f[2]]
}

#[cfg(test)]
mod tests {
    use super::*;

    const MOB: Tensor = [
        [2e-12, 3e-13, 1e-13],
        [3e-13, 1e-12, -2e-13],
        [1e-13, -2e-13, 3e-12],
    ];
    const G: Vector = [0.0, -9.81, 0.0];

    #[test]
    fn g3_is_the_derivative_of_f1() {
        // Linear in grad p: rounding only, ~ eps |f1| / h = 1e-16 * 1e-7 / 1 ~ 1e-23
        // against entries of g3 ~ 1e-12: tolerance 1e-9 of the largest entry.
        let gp = [1.5e4, -2e4, 7e3];
        let gpn = [1e4, 3e3, -5e3];
        let h = 1.0;
        for dim in [2, 3] {
            for theta in [1.0, 0.5] {
                let g3 = g3_pp(dim, &MOB, theta);
                for f in 0..3 {
                    let (mut a, mut b) = (gp, gp);
                    a[f] += h;
                    b[f] -= h;
                    let fa = f1_p(dim, &MOB, theta, &a, &gpn, 1000.0, &G);
                    let fb = f1_p(dim, &MOB, theta, &b, &gpn, 1000.0, &G);
                    for d in 0..3 {
                        let fd = (fa[d] - fb[d]) / (2.0 * h);
                        assert!((fd - g3[d][f]).abs() < 1e-9 * 3e-12, "dim {dim} [{d}][{f}]");
                    }
                }
            }
        }
    }

    #[test]
    fn g2_is_the_temperature_derivative_of_f1() {
        // mobility(T) = MOB (1 + 0.02 (T - 300)), rho_w(T) = 1000 - 0.4 (T - 300): f1 is
        // quadratic in T, so central differences are exact up to rounding (~1e-16 |f1| / h
        // with |f1| ~ 1e-7, h = 1 K: 1e-23) against entries ~ 1e-9: tolerance 1e-9 relative.
        let (gp, gpn) = ([1.5e4, -2e4, 7e3], [1e4, 3e3, -5e3]);
        let at = |t: f64| -> Vector {
            let s = 1.0 + 0.02 * (t - 300.0);
            let mob = MOB.map(|r| r.map(|v| v * s));
            f1_p(3, &mob, 0.5, &gp, &gpn, 1000.0 - 0.4 * (t - 300.0), &G)
        };
        let t = 320.0;
        let s = 1.0 + 0.02 * (t - 300.0);
        let (mob, dmob) = (
            MOB.map(|r| r.map(|v| v * s)),
            MOB.map(|r| r.map(|v| v * 0.02)),
        );
        let g2 = g2_pt(
            3,
            &mob,
            &dmob,
            0.5,
            &gp,
            &gpn,
            1000.0 - 0.4 * 20.0,
            -0.4,
            &G,
        );
        let (a, b) = (at(t + 1.0), at(t - 1.0));
        for d in 0..3 {
            let fd = (a[d] - b[d]) / 2.0;
            assert!(
                (fd - g2[d]).abs() < 1e-9 * g2[d].abs().max(1e-12),
                "[{d}]: {fd} vs {}",
                g2[d]
            );
        }
    }

    #[test]
    fn hydrostatic_has_no_flow_and_theta_weights_levels() {
        // p = rho_w |g| depth: grad p = rho_w g, no flow at either level.
        let gp = [0.0, -9810.0, 0.0];
        assert_eq!(f1_p(2, &MOB, 0.5, &gp, &gp, 1000.0, &G), [0.0; 3]);
        assert_eq!(velocity(3, &MOB, &gp, 1000.0, &G), [0.0; 3]);
        // Flow from high to low pressure: grad p along +x, q along -x (isotropic k).
        let iso = [[1e-12, 0.0, 0.0], [0.0, 1e-12, 0.0], [0.0, 0.0, 1e-12]];
        let q = velocity(2, &iso, &[1e5, 0.0, 0.0], 1000.0, &[0.0; 3]);
        assert!((q[0] + 1e-7).abs() < 1e-20 && q[1] == 0.0);
        // theta = 1/2: the mean of the two levels.
        let (a, b) = ([1e4, 0.0, 0.0], [3e4, 0.0, 0.0]);
        let half = f1_p(2, &iso, 0.5, &a, &b, 0.0, &G);
        assert!((half[0] - 2e-8).abs() < 1e-22);
        assert_eq!(
            f1_p(2, &iso, 1.0, &a, &b, 0.0, &G),
            f1_p(2, &iso, 1.0, &a, &a, 0.0, &G)
        );
    }
}
