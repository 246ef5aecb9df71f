//! Volumetric fluid source in the fluid mass balance: `- int q Q`, f0_p = -Q for an
//! injection rate Q per unit volume (1/s, positive injecting). It does not depend on the
//! unknowns (g = 0). A point source of V (m^3/s; per unit thickness, m^2/s, in 2D) is
//! the nodal load -V N_a(x_s) on the vertex pressure DOFs of the cell holding x_s (see
//! [`crate::fe::locate_point`]).

/// f0_p = -Q (1/s) for the source density `q_rate` (1/s).
pub fn f0_p(q_rate: f64) -> f64 {
    -q_rate
}

/// Residual contributions -V N_a of a point source of rate `rate` (m^3/s, or m^2/s per
/// unit thickness in 2D) at a point with vertex basis values `vertex_values` (-).
pub fn point_load(rate: f64, vertex_values: &[f64]) -> [f64; 4] {
    let mut r = [0.0; 4];
    for (ra, &n) in r.iter_mut().zip(vertex_values) {
        *ra = -rate * n;
    }
    r
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn injection_is_a_negative_residual() {
        assert_eq!(f0_p(2e-6), -2e-6);
        let r = point_load(1e-3, &[0.2, 0.3, 0.5]);
        assert_eq!(r[3], 0.0);
        // The loads add up to the injected rate (partition of unity).
        assert!((r.iter().sum::<f64>() + 1e-3).abs() < 1e-18);
    }
}
