//! Cryer's problem (Cryer 1963; Cheng 2016 s.7.10; Detournay & Cheng 1993): a saturated
//! poroelastic sphere of radius R, loaded at t = 0+ by a sudden uniform confining pressure sigma0
//! on its drained surface (p = 0 at r = R). The centre pressure starts at the undrained value
//! p0 = B sigma0, rises above it (the Mandel-Cryer effect: the drained outer shell contracts and
//! squeezes the core) and then decays to 0.
//!
//! Centre pressure, with tau = c t / R^2 and c = (k/mu) M (K + 4G/3) / (K_u + 4G/3) the
//! consolidation coefficient:
//!
//! ```text
//!   p(0, t) / p0 = eta sum_n (xi_n sin xi_n - sin^2 xi_n)
//!                  / (1 + sin xi_n cos xi_n / xi_n - 2 sin^2 xi_n / xi_n^2) exp(-xi_n^2 tau)
//!   eta = (1 - nu)(1 + nu_u) / (3 (nu_u - nu)) = (K + 4G/3) / (2 G b B),
//! ```
//!
//! where xi_n are the positive roots of the characteristic equation
//! `(1 - eta xi^2 / 2) tan xi = xi` (the form of Verruijt 2015 s.3.3; Cheng's
//! `tan sqrt(x) = 6 (nu_u - nu) sqrt(x) / (6 (nu_u - nu) - (1 - nu)(1 + nu_u) x)` with x = xi^2).
//! The sum comes from the residues of the Laplace-domain solution
//! `p^(0, s) = (b sigma0 / (s (K + 4G/3) S)) (1 - x / sinh x) / (K/(K+4G/3) - zeta g(x))`,
//! x = R sqrt(s/c), g(x) = coth x / x - 1/x^2 - 1/3, S = 1/M + b^2/(K + 4G/3),
//! zeta = 4 G b^2 / ((K + 4G/3)^2 S); the unit tests check it against a numerical inversion.
//!
//! At t = 0+ the terms do not decay (the series is only Abel-summable there): evaluate at tau > 0.
//! Roots are kept up to xi = [`XI_MAX`], enough for tau >= 1e-6 (exp(-xi^2 tau) < 1e-17 beyond).

use std::f64::consts::PI;

/// Largest root kept.
pub const XI_MAX: f64 = 6500.0;

/// Cryer's sphere: parameters and the roots of its characteristic equation.
#[derive(Clone, Debug)]
pub struct Cryer {
    /// Sphere radius R, m.
    pub radius: f64,
    /// Undrained pressure at t = 0+, p0 = B sigma0, Pa.
    pub p0: f64,
    /// Consolidation coefficient c, m^2/s.
    pub c: f64,
    /// Drained Poisson ratio nu.
    pub nu: f64,
    /// Undrained Poisson ratio nu_u.
    pub nu_u: f64,
    /// Skempton's coefficient B.
    pub skempton: f64,
    /// eta = (1 - nu)(1 + nu_u) / (3 (nu_u - nu)).
    pub eta: f64,
    /// Positive roots xi_n of (1 - eta xi^2/2) sin xi - xi cos xi = 0, increasing.
    pub roots: Vec<f64>,
}

impl Cryer {
    /// From the drained bulk and shear moduli K, G (Pa), Biot coefficient b, Biot modulus M (Pa),
    /// mobility k/mu (m^2/(Pa s)), confining load sigma0 (Pa, compression positive) and radius
    /// R (m).
    pub fn new(k: f64, g: f64, b: f64, m: f64, mobility: f64, sigma0: f64, radius: f64) -> Self {
        let k_v = k + 4.0 * g / 3.0;
        let k_u = k + b * b * m;
        let nu = (3.0 * k - 2.0 * g) / (2.0 * (3.0 * k + g));
        let nu_u = (3.0 * k_u - 2.0 * g) / (2.0 * (3.0 * k_u + g));
        let skempton = b * m / k_u;
        let eta = (1.0 - nu) * (1.0 + nu_u) / (3.0 * (nu_u - nu));
        Cryer {
            radius,
            p0: skempton * sigma0,
            c: mobility * m * k_v / (k_u + 4.0 * g / 3.0),
            nu,
            nu_u,
            skempton,
            eta,
            roots: roots(eta, XI_MAX),
        }
    }

    /// Dimensionless time tau = c t / R^2.
    pub fn time_factor(&self, t: f64) -> f64 {
        self.c * t / (self.radius * self.radius)
    }

    /// p(0, t) / p0 at dimensionless time tau > 0.
    pub fn centre_ratio(&self, tau: f64) -> f64 {
        let mut sum = 0.0;
        for &xi in &self.roots {
            let decay = (-xi * xi * tau).exp();
            if decay < 1e-17 {
                break;
            }
            let (s, co) = xi.sin_cos();
            let term = (xi * s - s * s) / (1.0 + s * co / xi - 2.0 * s * s / (xi * xi));
            sum += term * decay;
        }
        self.eta * sum
    }

    /// Centre pore pressure at time t > 0 (s), Pa.
    pub fn centre_pressure(&self, t: f64) -> f64 {
        self.p0 * self.centre_ratio(self.time_factor(t))
    }

    /// The peak of the centre pressure: (tau, p/p0) at its maximum, located to 1e-6 in tau.
    pub fn peak(&self) -> (f64, f64) {
        // The centre pressure rises from tau = 0, peaks once and decays: golden-section search
        // on a bracket found by scanning.
        let mut best = (1e-4, self.centre_ratio(1e-4));
        let mut tau = 1e-4;
        while tau < 2.0 {
            let v = self.centre_ratio(tau);
            if v > best.1 {
                best = (tau, v);
            }
            tau *= 1.05;
        }
        let (mut a, mut b) = (best.0 / 1.05, best.0 * 1.05);
        let r = (5f64.sqrt() - 1.0) / 2.0;
        while b - a > 1e-6 {
            let (x1, x2) = (b - r * (b - a), a + r * (b - a));
            if self.centre_ratio(x1) > self.centre_ratio(x2) {
                b = x2;
            } else {
                a = x1;
            }
        }
        let t = 0.5 * (a + b);
        (t, self.centre_ratio(t))
    }
}

/// The positive roots below `xi_max` of h(xi) = (1 - eta xi^2/2) sin xi - xi cos xi (that is,
/// (1 - eta xi^2/2) tan xi = xi without the poles of tan), by scanning and bisection.
fn roots(eta: f64, xi_max: f64) -> Vec<f64> {
    let h = |x: f64| (1.0 - 0.5 * eta * x * x) * x.sin() - x * x.cos();
    // h ~ (1/3 - eta/2) xi^3 near 0 (eta > 2/3): start the scan past the triple root at 0.
    let step = PI / 32.0;
    let mut out = Vec::new();
    let mut a = 1e-3;
    let mut ha = h(a);
    while a < xi_max {
        let b = a + step;
        let hb = h(b);
        if ha == 0.0 {
            out.push(a);
        } else if ha * hb < 0.0 {
            let (mut lo, mut hi, mut hlo) = (a, b, ha);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if mid <= lo || mid >= hi {
                    break;
                }
                let hm = h(mid);
                if hm * hlo > 0.0 {
                    lo = mid;
                    hlo = hm;
                } else {
                    hi = mid;
                }
            }
            out.push(0.5 * (lo + hi));
        }
        a = b;
        ha = hb;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The sphere of cases/cryer: E = 10 MPa, nu = 0.2, b = 1, M = 2.2 GPa / 0.3, k/mu = 1e-9,
    /// sigma0 = 10 kPa, R = 1 m.
    fn sphere() -> Cryer {
        let (e, nu) = (1e7, 0.2);
        let (k, g) = (e / (3.0 * (1.0 - 2.0 * nu)), e / (2.0 * (1.0 + nu)));
        Cryer::new(k, g, 1.0, 2.2e9 / 0.3, 1e-9, 1e4, 1.0)
    }

    /// A compressible sphere (PyLith's Cryer parameters): K = 4, G = 3, b = 0.6, K_s = 10,
    /// K_w = 8, n = 0.1 (Pa), k/mu = 1.5.
    fn compressible() -> Cryer {
        let m = 1.0 / (0.1 / 8.0 + (0.6 - 0.1) / 10.0);
        Cryer::new(4.0, 3.0, 0.6, m, 1.5, 1.0, 1.0)
    }

    #[test]
    fn roots_solve_the_characteristic_equation_once_per_interval() {
        for c in [sphere(), compressible()] {
            let r = &c.roots;
            assert!(r.len() > 2000, "{} roots", r.len());
            // Cheng's form: tan sqrt(x) = 6 (nu_u - nu) sqrt(x) / (6 (nu_u - nu) - (1-nu)(1+nu_u) x).
            let d = c.nu_u - c.nu;
            for &xi in &r[..50] {
                let rhs = 6.0 * d * xi / (6.0 * d - (1.0 - c.nu) * (1.0 + c.nu_u) * xi * xi);
                assert!(
                    (xi.tan() - rhs).abs() < 1e-8 * (1.0 + rhs.abs()),
                    "xi = {xi}"
                );
            }
            // One root in each (n pi, (n+1) pi): the first below pi, then near n pi from above.
            assert!(r[0] > 0.0 && r[0] < PI);
            for (n, w) in r.windows(2).enumerate().take(500) {
                assert!(
                    w[1] > w[0] && (w[1] / PI).floor() as usize == n + 1,
                    "{w:?}"
                );
            }
        }
    }

    #[test]
    fn eta_in_the_loading_efficiency_form() {
        // eta = (K + 4G/3) / (2 G b B) ties the nu, nu_u form to Skempton's B.
        let (e, nu) = (1e7, 0.2);
        let (k, g) = (e / (3.0 * (1.0 - 2.0 * nu)), e / (2.0 * (1.0 + nu)));
        let c = sphere();
        let other = (k + 4.0 * g / 3.0) / (2.0 * g * c.skempton);
        assert!((c.eta - other).abs() < 1e-12 * c.eta);
        let c = compressible();
        let other = (4.0 + 4.0) / (2.0 * 3.0 * 0.6 * c.skempton);
        assert!((c.eta - other).abs() < 1e-12 * c.eta);
    }

    #[test]
    fn starts_undrained_at_b_sigma0() {
        for c in [sphere(), compressible()] {
            // p0 = B sigma0; near t = 0+ the excess over p0 grows like sqrt(tau).
            let r1 = c.centre_ratio(1e-6);
            let r2 = c.centre_ratio(4e-6);
            assert!((r1 - 1.0).abs() < 2e-3, "p/p0 at tau = 1e-6: {r1}");
            assert!(r1 > 1.0 && r2 > r1);
            let slope = (r2 - 1.0) / (r1 - 1.0);
            assert!(
                (slope - 2.0).abs() < 0.05,
                "excess ratio {slope}, expected sqrt(4)"
            );
        }
        let c = sphere();
        assert!((c.p0 - c.skempton * 1e4).abs() < 1e-9 * c.p0);
        assert!((c.p0 - 9992.43).abs() < 0.01, "p0 = {}", c.p0);
        assert!((c.c - 1.10943e-2).abs() < 1e-6, "c = {}", c.c);
    }

    #[test]
    fn overshoots_then_decays_to_zero() {
        let c = sphere();
        let (tau, peak) = c.peak();
        // nu = 0.2, nu_u = 0.4998: the peak is 36 % above p0 at tau = 0.052.
        assert!(peak > 1.0, "no overshoot: {peak}");
        assert!((peak - 1.3639).abs() < 1e-3, "peak {peak} at tau {tau}");
        assert!((tau - 0.052).abs() < 2e-3, "peak at tau = {tau}");
        // Decay: the first mode dominates, p/p0 ~ exp(-xi_1^2 tau).
        assert!(c.centre_ratio(1.0) < 0.01 && c.centre_ratio(1.0) > 0.0);
        assert!(c.centre_ratio(5.0).abs() < 1e-12);
        let rate = (c.centre_ratio(2.0) / c.centre_ratio(3.0)).ln();
        assert!((rate - c.roots[0] * c.roots[0]).abs() < 1e-6);
        // The compressible sphere overshoots less.
        let (_, peak_c) = compressible().peak();
        assert!(peak_c > 1.0 && peak_c < peak, "compressible peak {peak_c}");
    }

    /// A minimal complex number for the Laplace-domain check.
    #[derive(Clone, Copy)]
    struct Cx(f64, f64);

    impl Cx {
        fn add(self, o: Cx) -> Cx {
            Cx(self.0 + o.0, self.1 + o.1)
        }
        fn sub(self, o: Cx) -> Cx {
            Cx(self.0 - o.0, self.1 - o.1)
        }
        fn mul(self, o: Cx) -> Cx {
            Cx(self.0 * o.0 - self.1 * o.1, self.0 * o.1 + self.1 * o.0)
        }
        fn div(self, o: Cx) -> Cx {
            let d = o.0 * o.0 + o.1 * o.1;
            Cx(
                (self.0 * o.0 + self.1 * o.1) / d,
                (self.1 * o.0 - self.0 * o.1) / d,
            )
        }
        fn scale(self, a: f64) -> Cx {
            Cx(a * self.0, a * self.1)
        }
        fn exp(self) -> Cx {
            let r = self.0.exp();
            Cx(r * self.1.cos(), r * self.1.sin())
        }
        fn sqrt(self) -> Cx {
            // Principal root: Re >= 0.
            let r = self.0.hypot(self.1);
            let re = (0.5 * (r + self.0)).sqrt();
            let im = (0.5 * (r - self.0)).sqrt().copysign(self.1);
            Cx(re, im)
        }
    }

    /// Talbot's inversion (fixed contour, 32 nodes: rounding caps it near 1e-10) of the Laplace-domain centre pressure per
    /// unit load, with the moduli and storage of `sphere()`.
    fn talbot_centre(t: f64) -> f64 {
        let (e, nu, b, m, mobility) = (1e7, 0.2, 1.0, 2.2e9 / 0.3, 1e-9);
        let (k, g) = (e / (3.0 * (1.0 - 2.0 * nu)), e / (2.0 * (1.0 + nu)));
        let k_v = k + 4.0 * g / 3.0;
        let s_store = 1.0 / m + b * b / k_v;
        let c = mobility / s_store;
        let zeta = 4.0 * g * b * b / (k_v * k_v * s_store);
        let one = Cx(1.0, 0.0);
        let f = |s: Cx| {
            let x = s.scale(1.0 / c).sqrt();
            // x has a large real part on the contour: use e^-2x forms of coth and x/sinh.
            let em2 = x.scale(-2.0).exp();
            let coth = one.add(em2).div(one.sub(em2));
            let x_over_sinh = x.scale(2.0).mul(x.scale(-1.0).exp()).div(one.sub(em2));
            let gx = coth.div(x).sub(one.div(x.mul(x))).sub(Cx(1.0 / 3.0, 0.0));
            let num = one.sub(x_over_sinh).scale(b / (k_v * s_store));
            let den = s.mul(Cx(k / k_v, 0.0).sub(gx.scale(zeta)));
            num.div(den)
        };
        let n = 32;
        let r = 2.0 * n as f64 / (5.0 * t);
        let mut sum = 0.5 * f(Cx(r, 0.0)).0 * (r * t).exp();
        for j in 1..n {
            let th = j as f64 * PI / n as f64;
            let cot = th.cos() / th.sin();
            let s = Cx(r * th * cot, r * th);
            let sigma = th + (th * cot - 1.0) * cot;
            sum += s.scale(t).exp().mul(f(s)).mul(Cx(1.0, sigma)).0;
        }
        r / n as f64 * sum
    }

    #[test]
    fn series_matches_the_laplace_inversion() {
        let c = sphere();
        for tau in [1e-3, 0.01, 0.05, 0.2, 1.0] {
            let t = tau / c.c;
            let reference = talbot_centre(t) * 1e4 / c.p0;
            let series = c.centre_ratio(tau);
            assert!(
                (series - reference).abs() < 1e-8,
                "tau = {tau}: series {series}, Laplace {reference}"
            );
        }
    }
}
