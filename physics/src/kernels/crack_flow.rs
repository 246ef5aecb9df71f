//! Fluid flow in the crack channel (DESIGN.md section 3), per unit crack area, on the
//! interface of aperture (opening) w:
//! `(w/K_w) dp/dt + dw/dt + div_G(-(w^3/(12 mu_w)) grad_G p) = -q_leak + injection`.
//! Backward Euler / theta weighting as in [`super::darcy`] and [`super::storage`]:
//!
//! - storage [`f0_storage`] (m/s) = (w - w_n)/dt + (w_+/K_w)(p - p_n)/dt, with
//!   [`f0_storage_dw`], [`f0_storage_dp`];
//! - along-crack flux [`f1`] (m^2/s) = C (theta dp/ds + (1 - theta) dp_n/ds), C the
//!   cubic-law [`conductivity`] (transmissivity), with [`f1_dgrad`] and, since f1 is
//!   linear in C, d f1/dw = f1(C'(w), ...) with [`conductivity_dw`];
//! - Carter leak-off [`carter`] (m/s) and its step integral [`carter_volume`] (m), a loss:
//!   the caller adds `carter_volume(c_l, t_n, t_{n+1}, t0) / dt` to f0.
//!
//! s is the arc length along the crack (m), dp/ds the along-crack pressure gradient
//! (Pa/m). Gravity along the crack is left out here (the caller may pass
//! dp/ds - rho_w g . t as the gradient); the thermal term -w alpha_w dT/dt is a separate
//! term. Sign of f1 as in Darcy: the volumetric flux along the crack is -f1.

/// Cubic-law conductivity (transmissivity) C = w_+^3 / (12 mu_w) (m^3/(Pa s)), with
/// w_+ = max(w, w_min), for the opening `w` (m), the fluid viscosity `mu_w` (Pa s) and
/// the floor `w_min` (m, >= 0). In 2D the flux per unit out-of-plane length is
/// Q = -C dp/ds (m^2/s): C is the channel permeability w^2/12 (m^2) over mu_w, times the
/// aperture (m). The floor keeps closed cells conductive: with C = 0 the pressure rows of
/// crack nodes where the matrix is impermeable would be singular.
pub fn conductivity(w: f64, mu_w: f64, w_min: f64) -> f64 {
    let wp = w.max(w_min);
    wp * wp * wp / (12.0 * mu_w)
}

/// dC/dw = 3 w^2 / (12 mu_w) = w^2 / (4 mu_w) (m^2/(Pa s)) for w > w_min, 0 below the
/// floor (the one-sided derivative above at w = w_min is not used: 0 there).
pub fn conductivity_dw(w: f64, mu_w: f64, w_min: f64) -> f64 {
    if w > w_min {
        w * w / (4.0 * mu_w)
    } else {
        0.0
    }
}

/// Storage rate per unit crack area (m/s):
/// f0 = (w - w_n)/dt + (w_+/K_w)(p - p_n)/dt, w_+ = max(w, 0), for openings `w`, `w_n`
/// (m) and pressures `p`, `p_n` (Pa) at t_{n+1} and t_n, the fluid bulk modulus `k_w`
/// (Pa) and the step `dt` (s). The compressibility term uses w_+: an interpenetration of
/// the contact penalty (w < 0) stores no fluid, and a negative w would make the storage
/// coefficient negative.
pub fn f0_storage(w: f64, w_n: f64, p: f64, p_n: f64, k_w: f64, dt: f64) -> f64 {
    (w - w_n) / dt + w.max(0.0) / k_w * (p - p_n) / dt
}

/// d f0_storage / dw = (1 + (p - p_n)/K_w)/dt for w > 0, 1/dt for w < 0 (1/s).
pub fn f0_storage_dw(w: f64, p: f64, p_n: f64, k_w: f64, dt: f64) -> f64 {
    if w > 0.0 {
        (1.0 + (p - p_n) / k_w) / dt
    } else {
        1.0 / dt
    }
}

/// d f0_storage / dp = w_+ / (K_w dt) (m/(Pa s)).
pub fn f0_storage_dp(w: f64, k_w: f64, dt: f64) -> f64 {
    w.max(0.0) / (k_w * dt)
}

/// Along-crack flux kernel f1 = C (theta dp/ds + (1 - theta) dp_n/ds) (m^2/s) for the
/// conductivity `cond` = C (m^3/(Pa s), e.g. [`conductivity`] at w_{n+1}), the weight
/// `theta` (-) and the along-crack pressure gradients `dp_ds`, `dp_ds_n` (Pa/m) at
/// t_{n+1} and t_n. The volumetric flux along the crack (m^2/s per unit out-of-plane
/// length in 2D) is -f1.
pub fn f1(cond: f64, theta: f64, dp_ds: f64, dp_ds_n: f64) -> f64 {
    cond * (theta * dp_ds + (1.0 - theta) * dp_ds_n)
}

/// d f1 / d(dp/ds) = theta C (m^3/(Pa s)).
pub fn f1_dgrad(cond: f64, theta: f64) -> f64 {
    theta * cond
}

/// Carter leak-off velocity summed over BOTH crack faces, q_leak = 2 C_L / sqrt(t - t0)
/// (m/s) for t > t0, 0 otherwise, with the leak-off coefficient `c_l` = C_L (m/s^0.5)
/// and the time `t0` (s) at which the point was first wetted. Each face loses
/// C_L / sqrt(t - t0). Singular at t0: integrate it over the step with
/// [`carter_volume`] instead of sampling it.
pub fn carter(c_l: f64, t: f64, t0: f64) -> f64 {
    if t > t0 {
        2.0 * c_l / (t - t0).sqrt()
    } else {
        0.0
    }
}

/// Volume leaked per unit crack area over [t_prev, t], BOTH faces counted (m):
/// the integral of [`carter`], 4 C_L (sqrt(t - t0)_+ - sqrt(t_prev - t0)_+), i.e. 2 C_L
/// (sqrt(t - t0)_+ - sqrt(t_prev - t0)_+) per face. From t_prev <= t0 this is
/// V_L/A = 4 C_L sqrt(t - t0) of VERIFICATION.md ("Carter leak-off"), without the spurt
/// loss S0, which the caller adds once when the point is first wetted.
pub fn carter_volume(c_l: f64, t_prev: f64, t: f64, t0: f64) -> f64 {
    let root = |t: f64| if t > t0 { (t - t0).sqrt() } else { 0.0 };
    4.0 * c_l * (root(t) - root(t_prev))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn conductivity_and_its_derivative() {
        let (mu, w_min) = (1e-3, 1e-6);
        let w = 1e-4;
        // C = w^3 / (12 mu) = 1e-12 / 1.2e-2.
        assert!((conductivity(w, mu, w_min) - 1e-12 / 1.2e-2).abs() < 1e-14 * 1e-10);
        // C is a cubic: the central difference has truncation error h^2 C''' / 6
        // = h^2 / (12 mu) = 1e-18 / 1.2e-2 ~ 8e-17 at h = 1e-9, against
        // C' = w^2/(4 mu) = 2.5e-6 (relative 3e-11); rounding eps C / h
        // = 2e-16 * 8e-11 / 1e-9 ~ 2e-17 (relative 7e-12). Tolerance 1e-8 of C'.
        let h = 1e-9;
        let fd = (conductivity(w + h, mu, w_min) - conductivity(w - h, mu, w_min)) / (2.0 * h);
        let d = conductivity_dw(w, mu, w_min);
        assert!((fd - d).abs() < 1e-8 * d, "{fd} vs {d}");
        // Below the floor: constant, derivative 0.
        for w in [0.0, -1e-5, 5e-7] {
            assert_eq!(conductivity(w, mu, w_min), conductivity(w_min, mu, w_min));
            assert_eq!(conductivity_dw(w, mu, w_min), 0.0);
        }
        assert!(conductivity(-1.0, mu, w_min) > 0.0);
        assert_eq!(conductivity(-1.0, mu, 0.0), 0.0);
    }

    #[test]
    fn storage_derivatives() {
        // f0 is bilinear in (w, p) for w > 0: central differences exact up to rounding
        // ~ eps |f0| / h. With |f0| ~ 1e-3 m/s: h_w = 1e-8 m gives 1e-11 against
        // d/dw ~ 10 1/s; h_p = 1 Pa gives 1e-19 against d/dp ~ 5e-13. Tolerance 1e-6.
        let (w, w_n, p, p_n, k_w, dt) = (1e-4, 9e-5, 3.2e6, 3e6, 2.2e9, 0.1);
        let f = |w: f64, p: f64| f0_storage(w, w_n, p, p_n, k_w, dt);
        let expect = (w - w_n) / dt + w / k_w * (p - p_n) / dt;
        assert!((f(w, p) - expect).abs() < 1e-15);
        let hw = 1e-8;
        let fd_w = (f(w + hw, p) - f(w - hw, p)) / (2.0 * hw);
        let dw = f0_storage_dw(w, p, p_n, k_w, dt);
        assert!((fd_w - dw).abs() < 1e-6 * dw, "{fd_w} vs {dw}");
        let hp = 1.0;
        let fd_p = (f(w, p + hp) - f(w, p - hp)) / (2.0 * hp);
        let dp = f0_storage_dp(w, k_w, dt);
        assert!((fd_p - dp).abs() < 1e-6 * dp, "{fd_p} vs {dp}");
        // Closed (w < 0): no compressibility storage, only the volume change.
        let wc = -1e-7;
        assert_eq!(f0_storage_dp(wc, k_w, dt), 0.0);
        assert_eq!(f0_storage_dw(wc, p, p_n, k_w, dt), 1.0 / dt);
        let fd_w = (f(wc + 1e-9, p) - f(wc - 1e-9, p)) / 2e-9;
        assert!((fd_w - 1.0 / dt).abs() < 1e-6 / dt);
        // No change, no storage.
        assert_eq!(f0_storage(w, w, p, p, k_w, dt), 0.0);
    }

    #[test]
    fn flux_and_its_derivative() {
        let cond = conductivity(1e-4, 1e-3, 1e-6);
        // Linear in dp/ds: central difference exact up to rounding
        // ~ eps |f1| / h = 1e-16 * 1e-6 / 1 against theta C ~ 4e-11: tolerance 1e-8.
        for theta in [1.0, 0.5] {
            let (g, gn) = (1e4, -3e3);
            let fd = (f1(cond, theta, g + 1.0, gn) - f1(cond, theta, g - 1.0, gn)) / 2.0;
            let d = f1_dgrad(cond, theta);
            assert!((fd - d).abs() < 1e-8 * d);
            assert!(
                (f1(cond, theta, g, gn) - cond * (theta * g + (1.0 - theta) * gn)).abs() < 1e-20
            );
        }
        // Backward Euler ignores the old gradient; flow runs down the gradient.
        assert_eq!(f1(cond, 1.0, 5.0, 1e9), f1(cond, 1.0, 5.0, 0.0));
        assert!(-f1(cond, 1.0, 1e5, 0.0) < 0.0);
        // d f1 / dw through C.
        let (w, mu, h) = (1e-4, 1e-3, 1e-9);
        let g = 2e4;
        let fd = (f1(conductivity(w + h, mu, 0.0), 1.0, g, 0.0)
            - f1(conductivity(w - h, mu, 0.0), 1.0, g, 0.0))
            / (2.0 * h);
        let d = f1(conductivity_dw(w, mu, 0.0), 1.0, g, 0.0);
        assert!((fd - d).abs() < 1e-8 * d);
    }

    #[test]
    fn carter_volume_integrates_the_velocity_on_both_faces() {
        let (c_l, t0) = (1e-5, 10.0);
        assert_eq!(carter(c_l, 5.0, t0), 0.0);
        assert_eq!(carter(c_l, t0, t0), 0.0);
        assert!((carter(c_l, t0 + 4.0, t0) - 2.0 * c_l / 2.0).abs() < 1e-20);
        // V_L/A = 4 C_L sqrt(t - t0) (both faces) from before wetting.
        for t_prev in [0.0, t0] {
            let v = carter_volume(c_l, t_prev, t0 + 9.0, t0);
            assert!((v - 4.0 * c_l * 3.0).abs() < 1e-18, "{v}");
        }
        assert_eq!(carter_volume(c_l, 0.0, 5.0, t0), 0.0);
        // Additive over steps.
        let (a, b, c) = (t0 + 1.0, t0 + 2.5, t0 + 7.0);
        let split = carter_volume(c_l, a, b, t0) + carter_volume(c_l, b, c, t0);
        assert!((split - carter_volume(c_l, a, c, t0)).abs() < 1e-18);
        // Its time derivative is the velocity: smooth away from t0; the central
        // difference has relative truncation error ~ (h/(t - t0))^2 = 1e-8 at h = 1e-4,
        // t - t0 = 1: tolerance 1e-6.
        let (t, h) = (t0 + 1.0, 1e-4);
        let fd =
            (carter_volume(c_l, t0, t + h, t0) - carter_volume(c_l, t0, t - h, t0)) / (2.0 * h);
        let q = carter(c_l, t, t0);
        assert!((fd - q).abs() < 1e-6 * q, "{fd} vs {q}");
    }
}
