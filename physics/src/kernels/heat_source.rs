//! Volumetric heat source in the energy balance: `- int w s`, f0_T = -s for a heat
//! production s per unit volume (W/m^3, positive heating). It does not depend on the
//! unknowns (g = 0). A point source of Q (W; per unit thickness, W/m, in 2D) is the nodal
//! load -Q N_a(x_s), as for a fluid point source ([`super::fluid_source::point_load`]).

/// f0_T = -s (W/m^3) for the heat production `s` (W/m^3).
pub fn f0_t(s: f64) -> f64 {
    -s
}

#[cfg(test)]
mod tests {
    #[test]
    fn heating_is_a_negative_residual() {
        assert_eq!(super::f0_t(5e3), -5e3);
    }
}
