//! Thermal strain in the momentum balance: the effective stress is
//! C : (eps - alpha_s/3 (T - T0) I) = C : eps - K alpha_s (T - T0) I (isotropic skeleton,
//! alpha_s the volumetric expansion coefficient, K the drained bulk modulus, T0 the
//! stress-free temperature), so the u equation gets f1_u = -K alpha_s (T - T0) I (Pa) on top
//! of [`super::elasticity`], and the Jacobian block (u, T) g2_uT = -K alpha_s I (Pa/K). It is
//! an isotropic stress proportional to a scalar field, like the Biot coupling -b p I, and
//! uses [`super::biot_coupling`]'s kernel.

use super::biot_coupling;

/// f1_u = -k_alpha (T - T0) I on the `dim` x `dim` block (Pa), for k_alpha = K alpha_s (Pa/K).
pub fn f1_u(dim: usize, k_alpha: f64, t: f64, t0: f64) -> super::Tensor {
    biot_coupling::f1_u(dim, k_alpha, t - t0)
}

/// `g2[c][0][d]` = -k_alpha delta_cd (Pa/K).
pub fn g2_ut(dim: usize, k_alpha: f64) -> [[[f64; 3]; 3]; 3] {
    biot_coupling::g2_up(dim, k_alpha)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn heating_a_held_body_compresses_it() {
        // K alpha_s = 2e5 Pa/K, 10 K above T0: -2 MPa on the diagonal (tension positive).
        let f = f1_u(3, 2e5, 303.15, 293.15);
        assert!((f[0][0] + 2e6).abs() < 1e-6 && f[0][1] == 0.0);
        let (fp, fm) = (f1_u(2, 2e5, 300.5, 293.15), f1_u(2, 2e5, 299.5, 293.15));
        assert!(((fp[1][1] - fm[1][1]) - g2_ut(2, 2e5)[1][0][1]).abs() < 1e-6);
    }
}
