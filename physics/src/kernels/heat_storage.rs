//! Heat storage in the energy balance: the rate of heat stored in grains and pore fluid,
//! f0_T = C (T - T_n) / dt (W/m^3), with the effective heat capacity
//! C = (1 - n) rho_s c_s + n rho_w c_w (J/(m^3 K)) and T_n the temperature at t_n;
//! g0_TT = C / dt (W/(m^3 K)).

/// f0_T = c (T - T_n) / dt (W/m^3) for the heat capacity `c` (J/(m^3 K)), temperatures `t`,
/// `t_n` (K) and step `dt` (s).
pub fn f0_t(c: f64, t: f64, t_n: f64, dt: f64) -> f64 {
    c * (t - t_n) / dt
}

/// g0_TT = c / dt (W/(m^3 K)).
pub fn g0_tt(c: f64, dt: f64) -> f64 {
    c / dt
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn g0_is_the_derivative_of_f0() {
        // Linear in T: the central difference is exact up to rounding, ~ eps |f0| / h
        // = 1e-16 * 2.5e7 / 1e-2 = 2.5e-7 against g0 = 2.5e7: relative tolerance 1e-9.
        let (c, t_n, dt, h) = (2.5e6, 293.15, 0.1, 1e-2);
        let t = 294.15;
        let fd = (f0_t(c, t + h, t_n, dt) - f0_t(c, t - h, t_n, dt)) / (2.0 * h);
        assert!((fd - g0_tt(c, dt)).abs() < 1e-9 * g0_tt(c, dt));
        // Heating stores heat: one kelvin in 0.1 s at C = 2.5e6 is 2.5e7 W/m^3.
        assert!((f0_t(c, t, t_n, dt) - 2.5e7).abs() < 1e-3);
    }
}
