//! The plane-strain (KGD) hydraulic fracture in impermeable rock with zero fluid lag, driven by
//! a Newtonian fluid injected at the constant rate Q0 (total, per unit out-of-plane thickness,
//! into both wings; a symmetric half model injects Q0/2) (Spence & Sharp 1985; Adachi &
//! Detournay 2002; Detournay 2004; Garagash & Detournay 2005; VERIFICATION.md). With the
//! plane-strain modulus E' = E/(1 - nu^2), mu' = 12 mu and K' = 4 sqrt(2/pi) K_IC, the regime is
//! set by the (time-independent) toughness number
//!
//! ```text
//!   K_m = K' (E'^3 mu' Q0)^(-1/4):   viscosity-dominated (M vertex) for K_m < 1,
//!                                    toughness-dominated (K vertex) for K_m > 4.
//! ```
//!
//! Everything here is a net pressure (fluid pressure minus the far-field stress normal to the
//! fracture) and an opening w (jump of the normal displacement), on the fracture -l < x < l.
//!
//! **M vertex** (K' = 0), with eps_m = (mu'/(E' t))^(1/3), L_m = (E' Q0^3 t^4/mu')^(1/6) and
//! rho = x/l:
//!
//! ```text
//!   l = gamma_m0 L_m,   w = eps_m L_m gamma_m0 Obar(rho),   p = eps_m E' Pibar(rho),
//!   Obar(rho) = A0 (1-rho^2)^(2/3) + A1 (1-rho^2)^(5/3)
//!             + B [4 sqrt(1-rho^2) + 2 rho^2 ln((1 - sqrt(1-rho^2))/(1 + sqrt(1-rho^2)))],
//!   gamma_m0 = 0.616,  A0 = sqrt(3),  A1 = -0.156,  B = 0.0663
//! ```
//!
//! (the two-term approximation of Adachi & Detournay 2002, as quoted in VERIFICATION.md), so
//! l ~ t^(2/3), w ~ t^(1/3), p ~ t^(-1/3). A0 = sqrt(3) is exact: it reproduces the
//! viscosity tip asymptote w = 2^(1/3) 3^(5/6) (mu' V/E')^(1/3) (l - x)^(2/3), V = dl/dt
//! (Desroches et al. 1994).
//!
//! The pressure is *derived here* from Obar by plane-strain elasticity,
//! p(x) = E'/(4 pi) PV int_{-l}^{l} (dw/ds)/(x - s) ds (the normalization that gives
//! Sneddon's p for w = 4 p/E' sqrt(l^2 - x^2)), term by term:
//!
//! ```text
//!   (1-rho^2)^nu  ->  Gamma(nu+1)/(2 sqrt(pi) Gamma(nu+1/2)) 2F1(1/2-nu, 1; 1/2; rho^2),
//!   B-term        ->  2 - pi |rho|,
//!   Pibar(rho) = A0 C 2F1(-1/6, 1; 1/2; rho^2) + A1 (10/7) C 2F1(-7/6, 1; 1/2; rho^2)
//!              + B (2 - pi |rho|),
//!   C = Gamma(5/3)/(2 sqrt(pi) Gamma(7/6)) = 2^(7/3) pi/(3 Gamma(1/3)^3) = 0.2745008.
//! ```
//!
//! (The same hypergeometric form as the pressure terms of Adachi & Detournay 2002, as far as
//! recalled; not checked against the paper.) The constants here come from the derivation, which
//! the unit tests check against the elasticity integral evaluated numerically (to 1e-15) and
//! against zero stress intensity and Betti reciprocity. Near the tip the first term is
//! singular: Pibar ~ -(1/3) (1-rho^2)^(-1/3) (the suction of a viscosity-dominated tip;
//! evaluated there through the 1 - rho^2 transformation of 2F1, whose coefficients reduce to
//! elementary ones). At the inlet Pibar(0) = 0.546875 and
//! the kink -pi B |rho| carries the injected flux.
//!
//! The approximate solution is not exactly conservative: with the quoted constants the volume
//! int w dx is 1.0097 Q0 t (the gamma_m0 the volume of Obar implies is 0.6130) and the
//! lubrication flux -w^3/mu' dp/dx at the inlet is 0.9867 Q0/2 (see the unit tests).
//!
//! **K vertex** (mu' = 0): uniform pressure, Sneddon's (elliptic) opening, K_I = K_IC. With
//! eps_k = (K'^4/(E'^4 Q0 t))^(1/3), L_k = (E' Q0 t/K')^(2/3):
//!
//! ```text
//!   l = gamma_k0 L_k,  gamma_k0 = 2/pi^(2/3) = 0.9324,
//!   w = eps_k L_k gamma_k0 (pi^(1/3)/2) sqrt(1-rho^2),   p = eps_k E' pi^(1/3)/8,
//! ```
//!
//! which is exact (closed form): l = (2/pi^(2/3)) (E' Q0 t/K')^(2/3), so l ~ t^(2/3),
//! w ~ t^(1/3), p ~ t^(-1/3).

use super::sneddon::Sneddon;
use std::f64::consts::PI;

/// M-vertex dimensionless half-length gamma_m0 (l = gamma_m0 L_m), quoted to 3 digits.
pub const GAMMA_M0: f64 = 0.616;
/// Coefficient A0 = sqrt(3) of (1-rho^2)^(2/3) in [`obar_m0`] (exact).
pub const OBAR_A0: f64 = 1.732_050_807_568_877_2;
/// Coefficient A1 of (1-rho^2)^(5/3) in [`obar_m0`], quoted to 3 digits.
pub const OBAR_A1: f64 = -0.156;
/// Coefficient B of the logarithmic term in [`obar_m0`], quoted to 3 digits.
pub const OBAR_B: f64 = 0.0663;
/// K-vertex dimensionless half-length gamma_k0 = 2/pi^(2/3) (l = gamma_k0 L_k).
pub const GAMMA_K0: f64 = 0.932_388_154_070_823_3;

/// Gamma(1/3) = 2.678938534707747633...
const GAMMA_ONE_THIRD: f64 = 2.678_938_534_707_748;

/// C = Gamma(5/3)/(2 sqrt(pi) Gamma(7/6)) = 2^(7/3) pi/(3 Gamma(1/3)^3): the pressure of
/// (1-rho^2)^(2/3) at rho = 0.
fn c_two_thirds() -> f64 {
    2f64.powf(7.0 / 3.0) * PI / (3.0 * GAMMA_ONE_THIRD.powi(3))
}

/// 1 - rho^2, accurately near |rho| = 1.
fn one_minus_sq(rho: f64) -> f64 {
    (1.0 - rho) * (1.0 + rho)
}

/// Gauss's series 2F1(a, 1; c; z) = sum_n (a)_n/(c)_n z^n, for 0 <= z <= 1/2 (it converges
/// like 2^-n there).
fn hyp2f1_b1(a: f64, c: f64, z: f64) -> f64 {
    let (mut term, mut sum) = (1.0, 1.0);
    for n in 0..200 {
        let n = n as f64;
        term *= (a + n) / (c + n) * z;
        sum += term;
        if term.abs() < 1e-17 * sum.abs() {
            break;
        }
    }
    sum
}

/// Pressure of the opening (1-rho^2)^(2/3) (dimensionless, p/(eps E') for w/(eps l)) at
/// q = |rho|, y = 1 - rho^2: C 2F1(-1/6, 1; 1/2; rho^2) for rho^2 <= 1/2, else its 1 - rho^2
/// form (3/2) C 2F1(-1/6, 1; 4/3; 1-rho^2) - |rho| (1-rho^2)^(-1/3)/(3 sqrt(3)).
fn pressure_two_thirds(q: f64, y: f64) -> f64 {
    let c = c_two_thirds();
    if y >= 0.5 {
        c * hyp2f1_b1(-1.0 / 6.0, 0.5, q * q)
    } else {
        1.5 * c * hyp2f1_b1(-1.0 / 6.0, 4.0 / 3.0, y) - q * y.powf(-1.0 / 3.0) / (3.0 * OBAR_A0)
    }
}

/// Pressure of the opening (1-rho^2)^(5/3) at q = |rho|, y = 1 - rho^2:
/// (10/7) C 2F1(-7/6, 1; 1/2; rho^2), or for rho^2 > 1/2
/// -(15/14) C 2F1(-7/6, 1; 1/3; 1-rho^2) - 5 |rho| (1-rho^2)^(2/3)/(6 sqrt(3)).
fn pressure_five_thirds(q: f64, y: f64) -> f64 {
    let c = c_two_thirds();
    if y >= 0.5 {
        10.0 / 7.0 * c * hyp2f1_b1(-7.0 / 6.0, 0.5, q * q)
    } else {
        -15.0 / 14.0 * c * hyp2f1_b1(-7.0 / 6.0, 1.0 / 3.0, y)
            - 5.0 * q * y.powf(2.0 / 3.0) / (6.0 * OBAR_A0)
    }
}

/// The logarithmic opening term 4 sqrt(1-rho^2) + 2 rho^2 ln((1 - r)/(1 + r)), r = sqrt(1-rho^2),
/// at q = |rho|, y = 1 - rho^2. It equals 4 r - 4 (1 - r^2) artanh(r)
/// = sum_{k>=1} 8 r^(2k+1)/(4k^2-1),
/// summed near the tips (r < 0.1) where the O(r) terms cancel; elsewhere it is evaluated as
/// 4 r + 4 rho^2 (ln|rho| - ln(1 + r)), which avoids the cancellation in 1 - r.
fn log_term(q: f64, y: f64) -> f64 {
    if q == 0.0 {
        return 4.0;
    }
    let r = y.max(0.0).sqrt();
    if r < 0.1 {
        let (r2, mut pow, mut sum) = (r * r, r * r * r, 0.0);
        for k in 1..20 {
            let k = k as f64;
            sum += 8.0 * pow / (4.0 * k * k - 1.0);
            pow *= r2;
        }
        return sum;
    }
    let ln_q = if q < 0.5 { q.ln() } else { 0.5 * (-y).ln_1p() };
    4.0 * r + 4.0 * (1.0 - y) * (ln_q - r.ln_1p())
}

/// [`obar_m0`] at q = |rho| < 1, y = 1 - rho^2 > 0.
fn obar_parts(q: f64, y: f64) -> f64 {
    OBAR_A0 * y.powf(2.0 / 3.0) + OBAR_A1 * y.powf(5.0 / 3.0) + OBAR_B * log_term(q, y)
}

/// [`pibar_m0`] at q = |rho| < 1, y = 1 - rho^2 > 0.
fn pibar_parts(q: f64, y: f64) -> f64 {
    OBAR_A0 * pressure_two_thirds(q, y)
        + OBAR_A1 * pressure_five_thirds(q, y)
        + OBAR_B * (2.0 - PI * q)
}

/// M-vertex dimensionless opening Obar(rho) (module docs), rho = x/l; 0 for |rho| >= 1.
pub fn obar_m0(rho: f64) -> f64 {
    if rho.abs() >= 1.0 {
        return 0.0;
    }
    obar_parts(rho.abs(), one_minus_sq(rho))
}

/// M-vertex dimensionless net pressure Pibar(rho) = p/(eps_m E') (module docs), derived from
/// [`obar_m0`] by elasticity, for |rho| < 1 (NaN outside: it tends to -infinity at the tips).
pub fn pibar_m0(rho: f64) -> f64 {
    if rho.abs() >= 1.0 || rho.is_nan() {
        return f64::NAN;
    }
    pibar_parts(rho.abs(), one_minus_sq(rho))
}

/// A KGD fracture's parameters (see the module docs).
#[derive(Clone, Copy, Debug)]
pub struct Kgd {
    /// Plane-strain modulus E' = E/(1 - nu^2), Pa.
    pub young_plane_strain: f64,
    /// Fluid dynamic viscosity mu, Pa s (mu' = 12 mu).
    pub viscosity: f64,
    /// Fracture toughness K_IC, Pa m^1/2 (K' = 4 sqrt(2/pi) K_IC).
    pub toughness: f64,
    /// Injection rate Q0, m^2/s: total per unit out-of-plane thickness, into both wings.
    pub rate: f64,
}

impl Kgd {
    /// From E' (Pa), mu (Pa s), K_IC (Pa m^1/2) and Q0 (m^2/s).
    pub fn new(young_plane_strain: f64, viscosity: f64, toughness: f64, rate: f64) -> Kgd {
        Kgd {
            young_plane_strain,
            viscosity,
            toughness,
            rate,
        }
    }

    /// From Young's modulus E (Pa) and Poisson ratio nu (E' = E/(1 - nu^2)), mu (Pa s), K_IC
    /// (Pa m^1/2) and Q0 (m^2/s).
    pub fn from_elastic(
        young: f64,
        poisson: f64,
        viscosity: f64,
        toughness: f64,
        rate: f64,
    ) -> Kgd {
        Kgd::new(
            young / (1.0 - poisson * poisson),
            viscosity,
            toughness,
            rate,
        )
    }

    /// As [`Kgd::from_elastic`], with the toughness from the fracture energy G_f (J/m^2):
    /// K_IC = sqrt(E' G_f) (Irwin; plane strain, small process zone).
    pub fn from_fracture_energy(
        young: f64,
        poisson: f64,
        viscosity: f64,
        fracture_energy: f64,
        rate: f64,
    ) -> Kgd {
        let e_prime = young / (1.0 - poisson * poisson);
        Kgd::new(e_prime, viscosity, (e_prime * fracture_energy).sqrt(), rate)
    }

    /// mu' = 12 mu, Pa s.
    pub fn viscosity_prime(&self) -> f64 {
        12.0 * self.viscosity
    }

    /// K' = 4 sqrt(2/pi) K_IC, Pa m^1/2.
    pub fn toughness_prime(&self) -> f64 {
        4.0 * (2.0 / PI).sqrt() * self.toughness
    }

    /// Toughness number K_m = K' (E'^3 mu' Q0)^(-1/4) (dimensionless, constant in time).
    pub fn toughness_number(&self) -> f64 {
        let e = self.young_plane_strain;
        self.toughness_prime() * (e * e * e * self.viscosity_prime() * self.rate).powf(-0.25)
    }

    /// M-vertex small parameter eps_m = (mu'/(E' t))^(1/3) at time t (s).
    pub fn m_epsilon(&self, t: f64) -> f64 {
        (self.viscosity_prime() / (self.young_plane_strain * t)).cbrt()
    }

    /// M-vertex length scale L_m = (E' Q0^3 t^4/mu')^(1/6), m.
    pub fn m_length_scale(&self, t: f64) -> f64 {
        (self.young_plane_strain * self.rate.powi(3) * t.powi(4) / self.viscosity_prime())
            .powf(1.0 / 6.0)
    }

    /// M-vertex half-length l = gamma_m0 L_m at time t (s), m.
    pub fn m_half_length(&self, t: f64) -> f64 {
        GAMMA_M0 * self.m_length_scale(t)
    }

    /// M-vertex opening w = eps_m L_m gamma_m0 Obar(x/l) at time t (s) and abscissa x (m, from
    /// the injection point), m; 0 for |x| >= l.
    pub fn m_opening(&self, t: f64, x: f64) -> f64 {
        let l = self.m_half_length(t);
        self.m_epsilon(t) * l * obar_m0(x / l)
    }

    /// M-vertex opening at the injection point, eps_m L_m gamma_m0 Obar(0), m.
    pub fn m_wellbore_opening(&self, t: f64) -> f64 {
        self.m_opening(t, 0.0)
    }

    /// M-vertex net pressure p = eps_m E' Pibar(x/l) at time t (s) and abscissa |x| < l (m), Pa
    /// (NaN for |x| >= l).
    pub fn m_net_pressure(&self, t: f64, x: f64) -> f64 {
        self.m_epsilon(t) * self.young_plane_strain * pibar_m0(x / self.m_half_length(t))
    }

    /// K-vertex small parameter eps_k = (K'^4/(E'^4 Q0 t))^(1/3) at time t (s).
    pub fn k_epsilon(&self, t: f64) -> f64 {
        (self.toughness_prime() / self.young_plane_strain).powf(4.0 / 3.0) / (self.rate * t).cbrt()
    }

    /// K-vertex length scale L_k = (E' Q0 t/K')^(2/3), m.
    pub fn k_length_scale(&self, t: f64) -> f64 {
        (self.young_plane_strain * self.rate * t / self.toughness_prime()).powf(2.0 / 3.0)
    }

    /// K-vertex half-length l = (2/pi^(2/3)) L_k at time t (s), m.
    pub fn k_half_length(&self, t: f64) -> f64 {
        GAMMA_K0 * self.k_length_scale(t)
    }

    /// K-vertex (uniform) net pressure p = eps_k E' pi^(1/3)/8 at time t (s), Pa.
    pub fn k_net_pressure(&self, t: f64) -> f64 {
        self.k_epsilon(t) * self.young_plane_strain * PI.cbrt() / 8.0
    }

    /// K-vertex opening w = eps_k L_k gamma_k0 (pi^(1/3)/2) sqrt(1 - (x/l)^2) at time t (s) and
    /// abscissa x (m), m; 0 for |x| >= l.
    pub fn k_opening(&self, t: f64, x: f64) -> f64 {
        let l = self.k_half_length(t);
        let rho = x / l;
        if rho.abs() >= 1.0 {
            return 0.0;
        }
        self.k_epsilon(t) * l * PI.cbrt() / 2.0 * one_minus_sq(rho).sqrt()
    }

    /// K-vertex opening at the injection point, eps_k L_k gamma_k0 pi^(1/3)/2, m.
    pub fn k_wellbore_opening(&self, t: f64) -> f64 {
        self.k_opening(t, 0.0)
    }

    /// The K-vertex fracture at time t (s) as a [`Sneddon`] crack: half-length l, the uniform
    /// net pressure, and the modulus E' (entered as E = E', nu = 0, plane strain).
    pub fn k_sneddon(&self, t: f64) -> Sneddon {
        Sneddon {
            half_length: self.k_half_length(t),
            net_pressure: self.k_net_pressure(t),
            young: self.young_plane_strain,
            poisson: 0.0,
            plane_strain: true,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// E' = 10 GPa, mu' = 1e-2 Pa s, Q0 = 1e-4 m^2/s: E'^3 mu' Q0 = 1e24 exactly.
    fn viscous() -> Kgd {
        Kgd::new(1e10, 1e-2 / 12.0, 1e4, 1e-4)
    }

    fn tough() -> Kgd {
        Kgd::new(1e10, 1e-2 / 12.0, 5e6, 1e-4)
    }

    /// Composite Simpson rule with `n` (even) intervals.
    fn simpson(f: impl Fn(f64) -> f64, lo: f64, hi: f64, n: usize) -> f64 {
        let h = (hi - lo) / n as f64;
        let inner: f64 = (1..n)
            .map(|i| f(lo + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 })
            .sum();
        (f(lo) + inner + f(hi)) * h / 3.0
    }

    /// int_{-1}^{1} f(rho) d rho for an even f with (1-rho)^alpha ends, alpha >= -5/6, given as
    /// f(|rho|, 1 - rho^2): rho = 1 - u^6 makes the integrand u^(6 alpha + 5) times a smooth
    /// function, and 1 - rho^2 = u^6 (2 - u^6) keeps its digits where rho rounds to 1.
    fn integrate_even(f: impl Fn(f64, f64) -> f64, n: usize) -> f64 {
        let g = |u: f64| {
            let u6 = u.powi(6);
            f(1.0 - u6, u6 * (2.0 - u6)) * 6.0 * u.powi(5)
        };
        2.0 * gauss(g, 0.0, 1.0, n)
    }

    /// Composite 4-point Gauss-Legendre rule with `n` panels: its nodes avoid the panel ends.
    fn gauss(f: impl Fn(f64) -> f64, lo: f64, hi: f64, n: usize) -> f64 {
        let (x1, x2) = (0.339_981_043_584_856_3, 0.861_136_311_594_052_6);
        let (w1, w2) = (0.652_145_154_862_546_2, 0.347_854_845_137_453_8);
        let h = (hi - lo) / n as f64;
        (0..n)
            .map(|i| {
                let m = lo + (i as f64 + 0.5) * h;
                let g = |s: f64| f(m + 0.5 * h * s);
                0.5 * h * (w1 * (g(x1) + g(-x1)) + w2 * (g(x2) + g(-x2)))
            })
            .sum()
    }

    /// The elasticity integral 1/(4 pi) PV int_{-1}^{1} f'(s)/(xi - s) ds for an even opening f
    /// whose (odd) derivative is given as df(s, 1 - s^2), with (1-s)^alpha ends
    /// (alpha >= -5/6), at |xi| < 1: the singularity is subtracted,
    /// PV int g/(xi - s) = int (g(s) - g(xi))/(xi - s) ds + g(xi) ln((1 + xi)/(1 - xi)).
    /// Each half is split at |s| = 1/2: s = 1 - u^6/2 absorbs the end singularity and
    /// s = v^4/2 the logarithmic one of the log term at s = 0 (when xi = 0).
    fn elastic_pressure(df: impl Fn(f64, f64) -> f64, xi: f64) -> f64 {
        let g_xi = df(xi, one_minus_sq(xi));
        let reg = |s: f64, y: f64| (df(s, y) - g_xi) / (xi - s);
        let n = 2000;
        let mut sum = g_xi * ((1.0 + xi) / (1.0 - xi)).ln();
        for sign in [1.0, -1.0] {
            let tip = |u: f64| {
                let d = 0.5 * u.powi(6); // 1 - |s|
                reg(sign * (1.0 - d), d * (2.0 - d)) * 3.0 * u.powi(5)
            };
            let centre = |v: f64| {
                let q = 0.5 * v.powi(4);
                reg(sign * q, one_minus_sq(q)) * 2.0 * v.powi(3)
            };
            sum += gauss(tip, 0.0, 1.0, n) + gauss(centre, 0.0, 1.0, n);
        }
        sum / (4.0 * PI)
    }

    /// d Obar/d rho at s, y = 1 - s^2: the A0 and A1 terms, and the log term's
    /// 4 s ln((1-r)/(1+r)) = 8 s ln(|s|/(1+r)).
    fn obar_derivative(s: f64, y: f64) -> f64 {
        let r = y.sqrt();
        let log = if s == 0.0 {
            0.0
        } else {
            let ln_q = if s.abs() < 0.5 {
                s.abs().ln()
            } else {
                0.5 * (-y).ln_1p()
            };
            8.0 * s * (ln_q - r.ln_1p())
        };
        -OBAR_A0 * 4.0 / 3.0 * s * y.powf(-1.0 / 3.0) - OBAR_A1 * 10.0 / 3.0 * s * y.powf(2.0 / 3.0)
            + OBAR_B * log
    }

    #[test]
    fn toughness_number_by_hand() {
        // K' = 4 sqrt(2/pi) K_IC = 3.1915382 K_IC; (E'^3 mu' Q0)^(1/4) = (1e30 * 1e-2 * 1e-4)^(1/4)
        // = 1e6: K_m = 3.1915382 (K_IC = 1 MPa m^1/2), 0.031915 (K_IC = 10 kPa m^1/2).
        let k = Kgd::new(1e10, 1e-2 / 12.0, 1e6, 1e-4);
        assert!((k.viscosity_prime() - 1e-2).abs() < 1e-17);
        assert!((k.toughness_prime() - 3.191_538_243e6).abs() < 1e-3);
        assert!((k.toughness_number() - 3.191_538_243).abs() < 1e-9);
        assert!((viscous().toughness_number() - 0.031_915_382).abs() < 1e-9);
        // Q0 x 16: K_m / 2.
        let k16 = Kgd { rate: 16e-4, ..k };
        assert!((k16.toughness_number() - 0.5 * k.toughness_number()).abs() < 1e-12);
        // K_IC = sqrt(E' G_f): E = 9.6 GPa, nu = 0.2 -> E' = 10 GPa; G_f = 100 J/m^2
        // -> 1 MPa m^1/2.
        let g = Kgd::from_fracture_energy(9.6e9, 0.2, 1e-3, 100.0, 1e-4);
        assert!((g.young_plane_strain - 1e10).abs() < 1e-3);
        assert!((g.toughness - 1e6).abs() < 1e-6);
        let e = Kgd::from_elastic(9.6e9, 0.2, 1e-3, 1e6, 1e-4);
        assert!((e.young_plane_strain - 1e10).abs() < 1e-3);
    }

    #[test]
    fn dimensionless_constants() {
        assert!((OBAR_A0 - 3f64.sqrt()).abs() < 1e-16);
        assert!((GAMMA_K0 - 2.0 / PI.powf(2.0 / 3.0)).abs() < 1e-15);
        // VERIFICATION.md quotes 0.9324 (4 digits).
        assert!((GAMMA_K0 - 0.9324).abs() < 5e-5);
        // Obar(0) = sqrt(3) - 0.156 + 4 * 0.0663 = 1.8412508.
        assert!(
            (obar_m0(0.0) - 1.841_250_8).abs() < 1e-7,
            "{}",
            obar_m0(0.0)
        );
        assert!((obar_m0(0.0) - (3f64.sqrt() - 0.156 + 0.0663 * 4.0)).abs() < 1e-15);
        // C = Gamma(5/3)/(2 sqrt(pi) Gamma(7/6)) = 0.9027453/(3.5449077 * 0.9277193).
        assert!(
            (c_two_thirds() - 0.902_745_292_950_934 / (2.0 * PI.sqrt() * 0.927_719_333_630_039))
                .abs()
                < 1e-12
        );
        assert!((c_two_thirds() - 0.274_500_85).abs() < 1e-8);
        // The ends of Obar: symmetric, closed at the tips and beyond.
        for rho in [0.1, 0.5, 0.99] {
            assert_eq!(obar_m0(rho), obar_m0(-rho));
        }
        assert_eq!(obar_m0(1.0), 0.0);
        assert_eq!(obar_m0(-1.5), 0.0);
        // The log term is continuous at rho = 0 (its special case) and 8 r^3/3 + O(r^5) at the
        // tips, also where rho rounds to 1.
        assert!((log_term(1e-9, one_minus_sq(1e-9)) - 4.0).abs() < 1e-12);
        for r in [1e-2f64, 1e-9] {
            let l = log_term((1.0 - r * r).sqrt(), r * r);
            let e = 8.0 / 3.0 * r.powi(3) + 8.0 / 15.0 * r.powi(5);
            assert!((l - e).abs() < 1e-6 * e, "r = {r}: {l}");
        }
        // The two evaluations agree where they switch, at r = 0.1
        let (r1, r2): (f64, f64) = (0.1 - 1e-12, 0.1 + 1e-12);
        let (a, b) = (
            log_term((1.0 - r1 * r1).sqrt(), r1 * r1),
            log_term((1.0 - r2 * r2).sqrt(), r2 * r2),
        );
        // (the term grows by 8 r^2 dr = 1.6e-13 between them).
        let jump = b - a - 8.0 * 0.01 * (r2 - r1);
        assert!(jump.abs() < 1e-15, "{a} vs {b}: {jump}");
    }

    #[test]
    fn scaling_in_time() {
        // l ~ t^(2/3), w ~ t^(1/3), p ~ t^(-1/3) at the same rho, both vertices.
        let (k, t) = (viscous(), 7.0);
        let (a, b, c) = (10f64.powf(2.0 / 3.0), 10f64.cbrt(), 10f64.powf(-1.0 / 3.0));
        let rel = |x: f64, y: f64| (x - y).abs() / y.abs();
        assert!(rel(k.m_half_length(10.0 * t), a * k.m_half_length(t)) < 1e-12);
        assert!(rel(k.m_wellbore_opening(10.0 * t), b * k.m_wellbore_opening(t)) < 1e-12);
        let (x1, x10) = (0.4 * k.m_half_length(t), 0.4 * k.m_half_length(10.0 * t));
        assert!(rel(k.m_opening(10.0 * t, x10), b * k.m_opening(t, x1)) < 1e-12);
        assert!(rel(k.m_net_pressure(10.0 * t, x10), c * k.m_net_pressure(t, x1)) < 1e-12);
        let k = tough();
        assert!(rel(k.k_half_length(10.0 * t), a * k.k_half_length(t)) < 1e-12);
        assert!(rel(k.k_wellbore_opening(10.0 * t), b * k.k_wellbore_opening(t)) < 1e-12);
        assert!(rel(k.k_net_pressure(10.0 * t), c * k.k_net_pressure(t)) < 1e-12);
    }

    #[test]
    fn m_vertex_wellbore_opening() {
        let (k, t) = (viscous(), 30.0);
        let w0 = k.m_epsilon(t) * k.m_length_scale(t) * GAMMA_M0 * 1.841_250_807_568_877;
        assert!((k.m_wellbore_opening(t) - w0).abs() < 1e-14 * w0);
        // By hand: eps_m = (1e-2/(1e10 * 30))^(1/3) = 3.2183e-5,
        // L_m = (1e10 * 1e-12 * 30^4/1e-2)^(1/6)
        // = 30^(2/3) = 9.6549 m: l = 5.94741 m, w(0) = 3.2183e-5 * 9.6549 * 0.616 * 1.84125.
        assert!((k.m_half_length(t) - 0.616 * 30f64.powf(2.0 / 3.0)).abs() < 1e-12);
        assert!((k.m_half_length(t) - 5.947_41).abs() < 1e-5);
        assert!((w0 - 3.524_4e-4).abs() < 1e-7, "{w0}");
    }

    #[test]
    fn m_vertex_tip_asymptote() {
        // Near the tip w -> 2^(1/3) 3^(5/6) (mu' V/E')^(1/3) (l - x)^(2/3), V = dl/dt = 2l/(3t)
        // (Desroches et al. 1994): A0 = sqrt(3) is that asymptote. The corrections are
        // O((1 - rho)) and O((1 - rho)^(5/6)); at 1 - rho = 1e-6 about 2e-6.
        let (k, t) = (viscous(), 30.0);
        let l = k.m_half_length(t);
        let v = 2.0 * l / (3.0 * t);
        let beta = 2f64.cbrt() * 3f64.powf(5.0 / 6.0);
        assert!((beta - 3.147_345).abs() < 1e-6);
        let scale = beta * (k.viscosity_prime() * v / k.young_plane_strain).cbrt();
        for (s, tol) in [(1e-3, 2e-3), (1e-6, 1e-5), (1e-9, 1e-6)] {
            let x = l * (1.0 - s);
            let tip = scale * (l - x).powf(2.0 / 3.0);
            let r = k.m_opening(t, x) / tip;
            assert!((r - 1.0).abs() < tol, "1 - rho = {s}: w/w_tip = {r}");
        }
        // The same in the dimensionless profile: Obar ~ sqrt(3) 2^(2/3) (1 - rho)^(2/3).
        let s: f64 = 1e-8;
        let r = obar_m0(1.0 - s) / (3f64.sqrt() * 2f64.powf(2.0 / 3.0) * s.powf(2.0 / 3.0));
        assert!((r - 1.0).abs() < 1e-6, "{r}");
    }

    #[test]
    fn m_vertex_mass_balance() {
        // Volume of Obar by quadrature vs its closed form int (1-rho^2)^nu = B(1/2, nu + 1):
        // B(1/2, 5/3) = 12 pi C/7 = 1.4783483, B(1/2, 8/3) = (10/13) B(1/2, 5/3), log term 4 pi/3.
        let q = integrate_even(obar_parts, 4000);
        let c = c_two_thirds();
        let b53 = 12.0 * PI * c / 7.0;
        assert!((b53 - 1.478_348_3).abs() < 1e-7);
        let closed = OBAR_A0 * b53 + OBAR_A1 * 10.0 / 13.0 * b53 + OBAR_B * 4.0 * PI / 3.0;
        assert!((q - closed).abs() < 1e-10, "{q} vs {closed}");
        // The fracture's volume, integrated in x: gamma_m0^2 int Obar = 1.0096904 Q0 t (computed
        // by hand from the Beta functions with independent Gamma values). The rounding of the
        // 3-digit constants accounts for +-0.2 % only (gamma_m0^2: 0.16 %, A1: 0.02 %, B:
        // 0.01 %): the approximate Obar with gamma_m0 = 0.616 over-fills by 0.97 % (the
        // gamma_m0 implied by its volume is 0.6130).
        let (k, t) = (viscous(), 30.0);
        let l = k.m_half_length(t);
        let v = 2.0
            * simpson(
                |u| k.m_opening(t, l * (1.0 - u.powi(3))) * 3.0 * l * u * u,
                0.0,
                1.0,
                4000,
            );
        let ratio = v / (k.rate * t);
        assert!(
            (ratio - 1.009_690_4).abs() < 1e-7,
            "volume / Q0 t = {ratio}"
        );
        assert!((ratio - 1.0).abs() < 1e-2, "volume / Q0 t = {ratio}");
        assert!(((GAMMA_M0 * GAMMA_M0 * closed) - ratio).abs() < 1e-9);
        assert!((closed.powf(-0.5) - 0.613_04).abs() < 1e-5);
    }

    #[test]
    fn m_vertex_pressure_is_the_elastic_pressure_of_the_opening() {
        // The quadrature of the elasticity integral itself: Sneddon's sqrt(1 - s^2) gives 1/4.
        for xi in [0.0, 0.35, 0.8] {
            let p = elastic_pressure(|s, y| -s / y.sqrt(), xi);
            assert!((p - 0.25).abs() < 1e-6, "xi = {xi}: {p}");
        }
        // Obar's derivative (used below) against central differences.
        for s in [0.2, 0.6, 0.9] {
            let h = 1e-6;
            let fd = (obar_m0(s + h) - obar_m0(s - h)) / (2.0 * h);
            assert!(
                (fd - obar_derivative(s, one_minus_sq(s))).abs() < 1e-6,
                "s = {s}"
            );
        }
        // The closed-form Pibar against the numerical elasticity integral of Obar, on both
        // branches of the 2F1 evaluation.
        let errors: Vec<(f64, f64)> = [0.0, 0.2, 0.5, 0.7, 0.75, 0.9, 0.97]
            .iter()
            .map(|&xi| (xi, pibar_m0(xi) - elastic_pressure(obar_derivative, xi)))
            .collect();
        assert!(errors.iter().all(|e| e.1.abs() < 1e-12), "{errors:?}");
        assert!(
            (pibar_m0(0.0) - 0.546_874_943).abs() < 1e-8,
            "{}",
            pibar_m0(0.0)
        );
        assert!(pibar_m0(0.999) < 0.0 && pibar_m0(0.999_999) < pibar_m0(0.999));
        assert!(pibar_m0(1.0).is_nan());
    }

    #[test]
    fn m_vertex_pressure_branches_agree() {
        // The series in rho^2 and the one in 1 - rho^2 are the same function: where the latter
        // is used (rho^2 > 1/2) the rho^2 series still converges, here summed to 2000 terms.
        let slow = |a: f64, c: f64, z: f64| {
            let (mut term, mut sum) = (1.0, 1.0);
            for n in 0..2000 {
                term *= (a + n as f64) / (c + n as f64) * z;
                sum += term;
            }
            sum
        };
        let c = c_two_thirds();
        for rho in [0.71f64, 0.75, 0.8, 0.9] {
            let (z, y) = (rho * rho, one_minus_sq(rho));
            let a = c * slow(-1.0 / 6.0, 0.5, z);
            assert!(
                (pressure_two_thirds(rho, y) - a).abs() < 1e-13,
                "rho = {rho}"
            );
            let b = 10.0 / 7.0 * c * slow(-7.0 / 6.0, 0.5, z);
            assert!(
                (pressure_five_thirds(rho, y) - b).abs() < 1e-13,
                "rho = {rho}"
            );
        }
        // And the ends: 2F1(a, 1; 1/2; z) at z = 1 is finite for a = -7/6: -(15/14) C.
        assert!((pressure_five_thirds(1.0, 1e-12) + 15.0 / 14.0 * c).abs() < 1e-7);
        // 2F1(-1/2, 1; 1/2; z) = 1 - sqrt(z) artanh(sqrt(z)): the series routine.
        for z in [0.1f64, 0.5] {
            let e = 1.0 - z.sqrt() * z.sqrt().atanh();
            assert!((hyp2f1_b1(-0.5, 0.5, z) - e).abs() < 1e-15);
        }
    }

    #[test]
    fn m_vertex_pressure_global_checks() {
        // Zero toughness: K_I ~ int p/sqrt(l^2 - x^2) dx = 0. Reciprocity with the uniform load
        // (Betti): int p w_unit dx = int w dx with w_unit = 4 sqrt(1 - rho^2) (per E' = 1).
        let k_i = integrate_even(|q, y| pibar_parts(q, y) / y.sqrt(), 4000);
        assert!(k_i.abs() < 1e-12, "{k_i}");
        let work = integrate_even(|q, y| pibar_parts(q, y) * 4.0 * y.sqrt(), 4000);
        let vol = integrate_even(obar_parts, 4000);
        assert!((work - vol).abs() < 1e-12 * vol, "{work} vs {vol}");
    }

    #[test]
    fn m_vertex_inlet_flux() {
        // Lubrication: q = -(w^3/mu') dp/dx at x = 0+ should be Q0/2 (one wing). The 2F1 terms
        // are even and smooth, the kink -pi B |rho| gives dp/dx(0+) = -eps_m E' pi B/l, so
        // q/(Q0/2) = 2 pi B gamma_m0^2 Obar(0)^3 = 0.98672 (by hand): 1.3 % short, more than the
        // +-0.2 % the 3-digit rounding allows (another measure of the approximation's error).
        let (k, t) = (viscous(), 30.0);
        let l = k.m_half_length(t);
        let h = 1e-7 * l;
        let dpdx = (k.m_net_pressure(t, h) - k.m_net_pressure(t, 0.0)) / h;
        let w0 = k.m_wellbore_opening(t);
        let ratio = -w0.powi(3) / k.viscosity_prime() * dpdx / (0.5 * k.rate);
        let hand = 2.0 * PI * OBAR_B * GAMMA_M0 * GAMMA_M0 * obar_m0(0.0).powi(3);
        assert!((hand - 0.986_72).abs() < 1e-5, "{hand}");
        assert!((ratio - hand).abs() < 1e-5, "{ratio} vs {hand}");
        assert!((ratio - 1.0).abs() < 1.5e-2, "{ratio}");
    }

    #[test]
    fn k_vertex_mass_balance() {
        let (k, t) = (tough(), 12.0);
        let l = k.k_half_length(t);
        // Algebraic: the ellipse's area pi l w(0)/2.
        let v = PI * l * k.k_wellbore_opening(t) / 2.0;
        assert!((v - k.rate * t).abs() < 1e-10 * k.rate * t, "{v}");
        // By quadrature (x = l sin(theta) makes it smooth).
        let q = simpson(
            |th| k.k_opening(t, l * th.sin()) * l * th.cos(),
            -0.5 * PI,
            0.5 * PI,
            2000,
        );
        assert!((q - k.rate * t).abs() < 1e-10 * k.rate * t, "{q}");
        assert!((k.k_sneddon(t).volume() - k.rate * t).abs() < 1e-10 * k.rate * t);
    }

    #[test]
    fn k_vertex_is_a_sneddon_crack_at_toughness() {
        let k = tough();
        for t in [0.5, 12.0, 3e3] {
            let s = k.k_sneddon(t);
            let l = k.k_half_length(t);
            // LEFM: K_I = p sqrt(pi l) = K_IC.
            let k_i = k.k_net_pressure(t) * (PI * l).sqrt();
            assert!(
                (k_i - k.toughness).abs() < 1e-10 * k.toughness,
                "t = {t}: {k_i}"
            );
            assert!((s.stress_intensity() - k.toughness).abs() < 1e-10 * k.toughness);
            // Sneddon's opening for that pressure: w(0) = 4 p l/E', the same ellipse.
            let w0 = 4.0 * k.k_net_pressure(t) * l / k.young_plane_strain;
            assert!((k.k_wellbore_opening(t) - w0).abs() < 1e-12 * w0);
            assert!((s.effective_modulus() - k.young_plane_strain).abs() < 1e-3);
            for rho in [0.0, 0.3, 0.9, 0.999, 1.0, 1.2] {
                let (a, b) = (k.k_opening(t, rho * l), s.opening(rho * l));
                assert!((a - b).abs() <= 1e-12 * w0, "rho = {rho}: {a} vs {b}");
            }
        }
        // By hand: l = (2/pi^(2/3)) (E' Q0 t/K')^(2/3) at t = 12 s, K' = 1.5957691e7.
        let l = GAMMA_K0 * (1e10 * 1e-4 * 12.0 / 1.595_769_1e7f64).powf(2.0 / 3.0);
        assert!((k.k_half_length(12.0) - l).abs() < 1e-7 * l);
    }
}
