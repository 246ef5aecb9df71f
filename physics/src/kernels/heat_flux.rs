//! Heat leaving through a boundary: `int_Gamma w f0_T` in the energy balance, with
//! - a prescribed outward normal heat flux qbar (W/m^2; negative heats the body):
//!   f0_T = qbar, no dependence on T;
//! - convective exchange with a fluid at T_inf through a film coefficient h
//!   (W/(m^2 K)): f0_T = h (T - T_inf), g0_TT = h.

/// f0_T = qbar (W/m^2).
pub fn f0_prescribed(qbar: f64) -> f64 {
    qbar
}

/// f0_T = h (T - T_inf) (W/m^2) for the coefficient `h` (W/(m^2 K)), the surface temperature
/// `t` and the ambient temperature `t_inf` (K).
pub fn f0_convective(h: f64, t: f64, t_inf: f64) -> f64 {
    h * (t - t_inf)
}

/// g0_TT = h (W/(m^2 K)).
pub fn g0_convective(h: f64) -> f64 {
    h
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_warm_surface_loses_heat_to_a_cold_fluid() {
        assert_eq!(f0_prescribed(-20.0), -20.0);
        assert_eq!(f0_convective(10.0, 300.0, 290.0), 100.0);
        let (h, t) = (25.0, 310.0);
        let fd = (f0_convective(h, t + 0.5, 290.0) - f0_convective(h, t - 0.5, 290.0)) / 1.0;
        assert!((fd - g0_convective(h)).abs() < 1e-12);
    }
}
