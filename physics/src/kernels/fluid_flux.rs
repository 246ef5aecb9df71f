//! Prescribed normal fluid flux on a boundary: `int_Gamma q qbar`, f0_p = qbar, with
//! qbar = q . n the outward normal Darcy flux (m/s; negative injects fluid through the
//! boundary). It does not depend on the unknowns (g0 = 0).

/// f0_p = qbar (m/s).
pub fn f0_p(qbar: f64) -> f64 {
    qbar
}

#[cfg(test)]
mod tests {
    #[test]
    fn outflow_is_positive() {
        assert_eq!(super::f0_p(1e-7), 1e-7);
    }
}
