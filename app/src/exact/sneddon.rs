//! Sneddon's pressurized crack (Sneddon 1946; Sneddon & Lowengrub 1969; Tada, Paris & Irwin
//! 2000): a straight crack -a < x < a in an infinite linear elastic plane, its faces loaded by a
//! uniform net pressure p (fluid pressure minus the far-field normal stress, Pa). With the
//! effective modulus E* = E/(1 - nu^2) in plane strain (E* = E in plane stress), the opening
//! (the jump of the normal displacement across the crack) is the ellipse
//!
//! ```text
//!   w(x) = 4 p/E* sqrt(a^2 - x^2)   (|x| < a; 0 outside),   w_max = w(0) = 4 p a/E*,
//!   V = int_{-a}^{a} w dx = 2 pi p a^2/E*   (m^2 per unit thickness),
//!   K_I = p sqrt(pi a)   at both tips.
//! ```
//!
//! [`Sneddon::l2_relative_error`] measures a computed opening profile against w(x).

use std::f64::consts::PI;

/// A crack of half-length `half_length` under a uniform net pressure (see the module docs).
#[derive(Clone, Copy, Debug)]
pub struct Sneddon {
    /// Half-length a (the tips are at x = +-a), m.
    pub half_length: f64,
    /// Uniform net pressure p on the faces (opening positive), Pa.
    pub net_pressure: f64,
    /// Young's modulus E, Pa.
    pub young: f64,
    /// Poisson ratio nu (unused in plane stress).
    pub poisson: f64,
    /// Plane strain (E* = E/(1 - nu^2)) if true, plane stress (E* = E) if false.
    pub plane_strain: bool,
}

impl Sneddon {
    /// Effective modulus E*: E/(1 - nu^2) in plane strain, E in plane stress, Pa.
    pub fn effective_modulus(&self) -> f64 {
        if self.plane_strain {
            self.young / (1.0 - self.poisson * self.poisson)
        } else {
            self.young
        }
    }

    /// Opening w(x) = 4 p/E* sqrt(a^2 - x^2) at abscissa x (m, from the crack centre), m;
    /// 0 for |x| >= a.
    pub fn opening(&self, x: f64) -> f64 {
        let a = self.half_length;
        if x.abs() >= a {
            return 0.0;
        }
        4.0 * self.net_pressure / self.effective_modulus() * ((a - x) * (a + x)).sqrt()
    }

    /// Largest opening, at the centre: w(0) = 4 p a/E*, m.
    pub fn max_opening(&self) -> f64 {
        4.0 * self.net_pressure * self.half_length / self.effective_modulus()
    }

    /// Area of the opening profile, int_{-a}^{a} w dx = 2 pi p a^2/E* (the crack volume per unit
    /// thickness), m^2.
    pub fn volume(&self) -> f64 {
        2.0 * PI * self.net_pressure * self.half_length * self.half_length
            / self.effective_modulus()
    }

    /// Mode-I stress intensity factor at either tip, K_I = p sqrt(pi a), Pa m^1/2.
    pub fn stress_intensity(&self) -> f64 {
        self.net_pressure * (PI * self.half_length).sqrt()
    }

    /// Relative L2 error of a computed opening profile,
    ///
    /// ```text
    ///   e = sqrt( int (w_h - w)^2 dx / int_{-a}^{a} w_max^2 dx )
    ///     = ||w_h - w||_2 / (w_max sqrt(2a)),
    /// ```
    ///
    /// from samples (x_i, w_h(x_i)) (m, m) in any order, e.g. the nodal openings along the crack.
    /// The numerator is the trapezoidal rule over the samples sorted by x, on the span of the
    /// samples (a sample beyond the tips counts against the exact w = 0 there); the denominator
    /// is exact, 2 a w_max^2. So the samples should cover the whole crack -a..a: a half model
    /// must mirror its samples (x -> -x), otherwise e comes out sqrt(2) too small. The exact
    /// profile's own samples give 0; for any samples the trapezoidal rule is first-order accurate
    /// near the tips (w has a square-root end) and second-order elsewhere. Fewer than two
    /// samples: NaN.
    pub fn l2_relative_error(&self, samples: &[(f64, f64)]) -> f64 {
        if samples.len() < 2 {
            return f64::NAN;
        }
        let mut s: Vec<(f64, f64)> = samples
            .iter()
            .map(|&(x, w)| (x, (w - self.opening(x)).powi(2)))
            .collect();
        s.sort_by(|p, q| p.0.total_cmp(&q.0));
        let num: f64 = s
            .windows(2)
            .map(|p| 0.5 * (p[1].0 - p[0].0) * (p[0].1 + p[1].1))
            .sum();
        let w_max = self.max_opening();
        (num / (2.0 * self.half_length * w_max * w_max)).sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn crack() -> Sneddon {
        Sneddon {
            half_length: 2.0,
            net_pressure: 1e6,
            young: 10e9,
            poisson: 0.25,
            plane_strain: true,
        }
    }

    /// Composite Simpson rule with `n` (even) intervals.
    fn simpson(f: impl Fn(f64) -> f64, lo: f64, hi: f64, n: usize) -> f64 {
        let h = (hi - lo) / n as f64;
        let inner: f64 = (1..n)
            .map(|i| f(lo + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 })
            .sum();
        (f(lo) + inner + f(hi)) * h / 3.0
    }

    /// `n + 1` equally spaced samples of `w` over -a..a.
    fn uniform_samples(c: &Sneddon, n: usize, w: impl Fn(f64) -> f64) -> Vec<(f64, f64)> {
        let a = c.half_length;
        (0..=n)
            .map(|i| -a + 2.0 * a * i as f64 / n as f64)
            .map(|x| (x, w(x)))
            .collect()
    }

    #[test]
    fn sneddon_moduli_and_closed_forms() {
        let c = crack();
        let e_star = 10e9 / (1.0 - 0.0625);
        assert!((c.effective_modulus() - e_star).abs() < 1e-6);
        let stress = Sneddon {
            plane_strain: false,
            ..c
        };
        assert_eq!(stress.effective_modulus(), 10e9);
        // w(0) = 4 p a/E* = 4 * 1e6 * 2/1.0667e10 = 7.5e-4 m; K_I = 1e6 sqrt(2 pi).
        assert!((c.max_opening() - 7.5e-4).abs() < 1e-15);
        assert!((c.opening(0.0) - c.max_opening()).abs() < 1e-18);
        assert!((c.stress_intensity() - 1e6 * (2.0 * PI).sqrt()).abs() < 1e-6);
        // The profile is an ellipse with semi-axes a and w_max.
        for x in [0.3, 1.0, 1.9] {
            let e = (x / c.half_length).powi(2) + (c.opening(x) / c.max_opening()).powi(2);
            assert!((e - 1.0).abs() < 1e-12, "x = {x}: {e}");
        }
    }

    #[test]
    fn sneddon_opening_is_symmetric_and_closed_at_the_tips() {
        let c = crack();
        for x in [0.0, 0.1, 0.7, 1.5, 1.999] {
            assert_eq!(c.opening(x), c.opening(-x), "x = {x}");
            assert!(c.opening(x) > 0.0);
        }
        for x in [2.0, -2.0, 2.5, -1e3] {
            assert_eq!(c.opening(x), 0.0, "x = {x}");
        }
    }

    #[test]
    fn sneddon_volume_is_the_integral_of_the_opening() {
        let c = crack();
        let a = c.half_length;
        // x = a sin(theta) removes the square-root ends: Simpson is then spectrally accurate.
        let v = simpson(
            |th| c.opening(a * th.sin()) * a * th.cos(),
            -0.5 * PI,
            0.5 * PI,
            2000,
        );
        assert!(
            (v - c.volume()).abs() < 1e-6 * c.volume(),
            "{v} vs {}",
            c.volume()
        );
        // The same in plane stress.
        let s = Sneddon {
            plane_strain: false,
            ..c
        };
        let v = simpson(
            |th| s.opening(a * th.sin()) * a * th.cos(),
            -0.5 * PI,
            0.5 * PI,
            2000,
        );
        assert!((v - s.volume()).abs() < 1e-6 * s.volume());
    }

    #[test]
    fn sneddon_error_of_the_exact_profile_is_zero() {
        let c = crack();
        let mut s = uniform_samples(&c, 40, |x| c.opening(x));
        assert_eq!(c.l2_relative_error(&s), 0.0);
        // Order does not matter, nor do samples beyond the tips that are closed.
        s.reverse();
        s.push((3.0, 0.0));
        s.push((-2.5, 0.0));
        assert_eq!(c.l2_relative_error(&s), 0.0);
        assert!(c.l2_relative_error(&s[..1]).is_nan());
    }

    #[test]
    fn sneddon_error_of_a_uniform_scaling() {
        // w_h = 1.01 w: e = 0.01 sqrt(T / (2 a w_max^2)) with T the trapezoidal integral of w^2 =
        // w_max^2 (1 - x^2/a^2). For a quadratic the trapezoidal error is exactly
        // (h^2/12) (f'(a) - f'(-a)), so on n equal intervals (h = 2a/n)
        // T = (4a/3) w_max^2 (1 - 1/n^2) and e = 0.01 sqrt(2/3 (1 - 1/n^2)) (0.8165 % for large n:
        // the w_max normalization, not ||w||, is the reference).
        let c = crack();
        for n in [2, 5, 40, 1000] {
            let s = uniform_samples(&c, n, |x| 1.01 * c.opening(x));
            let e = c.l2_relative_error(&s);
            let nf = n as f64;
            let expected = 0.01 * (2.0 / 3.0 * (1.0 - 1.0 / (nf * nf))).sqrt();
            assert!((e - expected).abs() < 1e-12, "n = {n}: {e} vs {expected}");
        }
        // An unsorted, non-uniform sampling of the same: the integrand is a parabola, each
        // trapezoid's error is -f'' h^3/12 with f'' = -2 (0.01 w_max/a)^2.
        let a = c.half_length;
        let xs = [0.3, -2.0, 1.1, 2.0, -0.4, -1.7, 0.0, 1.9];
        let s: Vec<(f64, f64)> = xs.iter().map(|&x| (x, 1.01 * c.opening(x))).collect();
        let mut sorted = xs.to_vec();
        sorted.sort_by(f64::total_cmp);
        let cubes: f64 = sorted.windows(2).map(|p| (p[1] - p[0]).powi(3)).sum();
        let t = 4.0 * a / 3.0 - cubes / (6.0 * a * a); // / w_max^2
        let expected = 0.01 * (t / (2.0 * a)).sqrt();
        let e = c.l2_relative_error(&s);
        assert!((e - expected).abs() < 1e-12, "{e} vs {expected}");
    }
}
