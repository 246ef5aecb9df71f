//! Closed-form thermal references: transient conduction into a semi-infinite solid (the erfc
//! solution), and one-dimensional thermo-poroelastic consolidation of a half-space whose drained,
//! traction-free surface is heated at t = 0+ (McTigue 1986).

use libm::erfc;
use std::f64::consts::PI;

/// T(x, t) = T0 + (T1 - T0) erfc(x / (2 sqrt(kappa t))): a semi-infinite solid x >= 0 at T0 whose
/// surface x = 0 is held at T1 from t = 0+ (Carslaw & Jaeger 1959, s.2.5), with the thermal
/// diffusivity kappa = lambda / C (m^2/s).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Conduction {
    /// Initial temperature T0 (K).
    pub t0: f64,
    /// Surface temperature T1 (K).
    pub t1: f64,
    /// Thermal diffusivity kappa (m^2/s).
    pub kappa: f64,
}

impl Conduction {
    /// The temperature (K) at depth `x` (m) and time `t` (s, > 0).
    pub fn temperature(&self, x: f64, t: f64) -> f64 {
        self.t0 + (self.t1 - self.t0) * erfc(x / (2.0 * (self.kappa * t).sqrt()))
    }
}

/// One-dimensional thermal consolidation of a fluid-saturated half-space z >= 0 (depth z below the
/// surface), after McTigue (1986), "Thermoelastic response of fluid-saturated porous rock",
/// J. Geophys. Res. 91(B9), 9533-9542: at t = 0+ the surface, drained (p = 0) and traction-free,
/// is heated by dT; uniaxial strain (no lateral strain). With heat carried by conduction alone
/// (advection by the Darcy flux negligible), the temperature is the erfc solution with
/// diffusivity kappa, and, with the vertical total stress zero throughout,
/// eps = (b p + K alpha_s (T - T0)) / K_c (K_c = K + 4G/3), the fluid mass balance
///     (1/M + b^2/K_c) dp/dt - (k/mu_w) d2p/dz2 = (beta_T - b K alpha_s / K_c) dT/dt
/// is a diffusion equation for p with diffusivity c = (k/mu_w) / S, S = 1/M + b^2/K_c, forced by
/// the heating. Its solution with p(0, t) = 0 and p(z, 0) = 0 is
///     p(z, t) = a dT kappa / (kappa - c) [erfc(z / 2 sqrt(kappa t)) - erfc(z / 2 sqrt(c t))]
/// with a = (beta_T - b K alpha_s / K_c) / S (Pa/K): each erfc solves the diffusion equation
/// with its own diffusivity, and the difference vanishes at the surface and at t = 0. The surface
/// rises by the integral of eps over the depth.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct ThermalConsolidation {
    /// Surface temperature change dT (K).
    pub dt: f64,
    /// Thermal diffusivity kappa (m^2/s).
    pub kappa: f64,
    /// Pore-pressure diffusivity c = (k/mu_w) / S (m^2/s).
    pub c: f64,
    /// Pressure per kelvin of heating a (Pa/K).
    pub a: f64,
    /// Strain per pascal of pore pressure b / K_c (1/Pa) and per kelvin K alpha_s / K_c (1/K).
    strain: (f64, f64),
}

impl ThermalConsolidation {
    /// From the drained bulk and shear moduli `k`, `g` (Pa), the Biot coefficient `b`, the Biot
    /// modulus `m` (Pa), the mobility k/mu_w (m^2/(Pa s)), beta_T (1/K), alpha_s (volumetric,
    /// 1/K), the thermal diffusivity `kappa` (m^2/s) and the surface heating `dt` (K). kappa and
    /// c must differ (the formula divides by kappa - c).
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        k: f64,
        g: f64,
        b: f64,
        m: f64,
        mobility: f64,
        beta_t: f64,
        alpha_s: f64,
        kappa: f64,
        dt: f64,
    ) -> ThermalConsolidation {
        let kc = k + 4.0 * g / 3.0;
        let s = 1.0 / m + b * b / kc;
        let c = mobility / s;
        assert!(
            (kappa - c).abs() > 1e-6 * kappa,
            "kappa = {kappa} and c = {c} m^2/s must differ"
        );
        ThermalConsolidation {
            dt,
            kappa,
            c,
            a: (beta_t - b * k * alpha_s / kc) / s,
            strain: (b / kc, k * alpha_s / kc),
        }
    }

    /// Temperature change T - T0 (K) at depth `z` (m), time `t` (s).
    pub fn temperature_change(&self, z: f64, t: f64) -> f64 {
        self.dt * erfc(z / (2.0 * (self.kappa * t).sqrt()))
    }

    /// Pore pressure (Pa) at depth `z` (m), time `t` (s).
    pub fn pressure(&self, z: f64, t: f64) -> f64 {
        let f = |d: f64| erfc(z / (2.0 * (d * t).sqrt()));
        self.a * self.dt * self.kappa / (self.kappa - self.c) * (f(self.kappa) - f(self.c))
    }

    /// The largest pressure over the depth at time `t` (Pa, by a scan of 2000 points to 8 times the
    /// larger diffusion length), the scale of the pressure errors.
    pub fn peak_pressure(&self, t: f64) -> f64 {
        let depth = 8.0 * (self.kappa.max(self.c) * t).sqrt();
        (0..=2000)
            .map(|i| self.pressure(depth * i as f64 / 2000.0, t).abs())
            .fold(0.0, f64::max)
    }

    /// Surface uplift (m): the integral over the depth of eps = b/K_c p + K alpha_s/K_c (T - T0),
    /// with int erfc(z / 2 sqrt(d t)) dz = 2 sqrt(d t / pi).
    pub fn uplift(&self, t: f64) -> f64 {
        let l = |d: f64| 2.0 * (d * t / PI).sqrt();
        let p = self.a * self.dt * self.kappa / (self.kappa - self.c) * (l(self.kappa) - l(self.c));
        self.strain.0 * p + self.strain.1 * self.dt * l(self.kappa)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn conduction_profile() {
        let c = Conduction {
            t0: 293.15,
            t1: 353.15,
            kappa: 1e-6,
        };
        assert_eq!(c.temperature(0.0, 100.0), 353.15);
        // erfc(1) = 0.157299207050285.
        let x = 2.0 * (1e-6f64 * 400.0).sqrt();
        assert!((c.temperature(x, 400.0) - (293.15 + 60.0 * 0.157299207050285)).abs() < 1e-9);
        assert!((c.temperature(1.0, 100.0) - 293.15).abs() < 1e-12);
    }

    #[test]
    fn consolidation_pressure_solves_its_equation() {
        // Residual of S p_t - mobility p_zz - S a dT/dt T'_t at a few points by central
        // differences (steps 1e-4 of the scales: truncation ~ 1e-8 relative), against the size
        // of the terms.
        let (k, g, b, m) = (6.667e9, 4e9, 0.8, 9.18e9);
        let (mob, beta, alpha, kappa) = (1e-17, 7.8e-5, 3e-5, 1e-6);
        let s = ThermalConsolidation::new(k, g, b, m, mob, beta, alpha, kappa, 50.0);
        let kc = k + 4.0 * g / 3.0;
        let big_s = 1.0 / m + b * b / kc;
        assert!((s.c - mob / big_s).abs() < 1e-20);
        for (z, t) in [(0.01, 1e3), (0.05, 2e3), (0.1, 5e3)] {
            let (dz, dt) = (1e-4 * z, 1e-4 * t);
            let p_t = (s.pressure(z, t + dt) - s.pressure(z, t - dt)) / (2.0 * dt);
            let p_zz = (s.pressure(z + dz, t) - 2.0 * s.pressure(z, t) + s.pressure(z - dz, t))
                / (dz * dz);
            let t_t =
                (s.temperature_change(z, t + dt) - s.temperature_change(z, t - dt)) / (2.0 * dt);
            let r = p_t - s.c * p_zz - s.a * t_t;
            let scale = p_t.abs().max(s.a * t_t.abs());
            assert!(r.abs() < 1e-5 * scale, "z {z} t {t}: {r} vs {scale}");
        }
        assert_eq!(s.pressure(0.0, 100.0), 0.0);
        assert!(s.pressure(0.05, 1e3) > 0.0 && s.peak_pressure(1e3) > 0.0);
    }
}
