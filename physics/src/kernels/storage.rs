//! Storage in the fluid mass balance: the rate of fluid content stored by fluid and grain
//! compressibility, f0_p = (1/M) (p - p_n) / dt (1/s), with 1/M = (b - n)/K_s + n/K_w
//! (1/Pa) and p_n the pressure at t_n; g0_pp = d f0_p / d p = 1/(M dt) (1/(Pa s)).

/// f0_p = inv_m (p - p_n) / dt (1/s), for `inv_m` = 1/M (1/Pa), pressures `p`, `p_n` (Pa)
/// and step `dt` (s).
pub fn f0_p(inv_m: f64, p: f64, p_n: f64, dt: f64) -> f64 {
    inv_m * (p - p_n) / dt
}

/// g0_pp = inv_m / dt (1/(Pa s)).
pub fn g0_pp(inv_m: f64, dt: f64) -> f64 {
    inv_m / dt
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn g0_is_the_derivative_of_f0() {
        // Linear in p: central differences exact up to rounding ~ eps |f0| / h
        // = 1e-16 * 4e-4 / 1 = 4e-20 against g0 = 1e-10 / 0.1 = 1e-9 (relative 4e-11):
        // a relative tolerance of 1e-8 leaves a margin of 250.
        let (inv_m, p_n, dt, h) = (1e-10, 3e6, 0.1, 1.0);
        let p = 3.4e6;
        let fd = (f0_p(inv_m, p + h, p_n, dt) - f0_p(inv_m, p - h, p_n, dt)) / (2.0 * h);
        let g = g0_pp(inv_m, dt);
        assert!((fd - g).abs() < 1e-8 * g, "{fd} vs {g}");
        // No change, no storage rate.
        assert_eq!(f0_p(inv_m, p_n, p_n, dt), 0.0);
        assert!((f0_p(inv_m, p, p_n, dt) - 4e-4).abs() < 1e-18);
    }
}
