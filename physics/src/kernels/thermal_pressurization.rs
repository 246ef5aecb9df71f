//! Thermal pressurization in the fluid mass balance: heating expands fluid and grains by
//! different amounts, releasing beta_T (T - T_n) of fluid volume per unit volume, so
//! f0_p = -beta_T (T - T_n) / dt (1/s) with beta_T = (b - n) alpha_s + n alpha_w (1/K),
//! and g0_pT = -beta_T / dt (1/(K s)). Undrained and at fixed strain, 1/M dp = beta_T dT.

use super::storage;

/// f0_p = -beta_t (T - T_n) / dt (1/s).
pub fn f0_p(beta_t: f64, t: f64, t_n: f64, dt: f64) -> f64 {
    -storage::f0_p(beta_t, t, t_n, dt)
}

/// g0_pT = -beta_t / dt (1/(K s)).
pub fn g0_pt(beta_t: f64, dt: f64) -> f64 {
    -storage::g0_pp(beta_t, dt)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn heating_releases_fluid_volume() {
        // With storage (1/M) (p - p_n)/dt it gives the undrained rise dp = M beta_T dT.
        let (beta, inv_m, dt) = (7.8e-5, 1e-10, 2.0);
        let f = f0_p(beta, 303.15, 293.15, dt);
        assert!((f + 3.9e-4).abs() < 1e-15);
        let dp = -f * dt / inv_m;
        assert!((dp - 7.8e6).abs() < 1e-6);
        assert_eq!(g0_pt(beta, dt), -3.9e-5);
    }
}
