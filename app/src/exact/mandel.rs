//! Mandel's problem (Mandel 1953; Abousleiman et al. 1996; Cheng 2016 s.7.4): a poroelastic
//! slab -a <= x <= a, -b <= y <= b in plane strain, squeezed from t = 0+ by a force 2F per unit
//! length (out of plane) between two rigid, frictionless, impermeable plates at y = +-b; the
//! lateral faces x = +-a are drained and traction free.
//!
//! With alpha_n the positive roots of tan(alpha) = (1 - nu)/(nu_u - nu) alpha, the consolidation
//! coefficient c = 2 (k/mu) B^2 G (1 - nu)(1 + nu_u)^2 / (9 (1 - nu_u)(nu_u - nu)) and
//! e_n = exp(-alpha_n^2 c t / a^2), D_n = alpha_n - sin(alpha_n) cos(alpha_n):
//!
//! ```text
//! p   = 2 F B (1 + nu_u)/(3 a) sum sin(alpha_n)/D_n (cos(alpha_n x/a) - cos(alpha_n)) e_n
//! u_x = [F nu/(2 G a) - F nu_u/(G a) sum sin(alpha_n) cos(alpha_n)/D_n e_n] x
//!       + F/G sum cos(alpha_n)/D_n sin(alpha_n x/a) e_n
//! u_y = [-F (1 - nu)/(2 G a) + F (1 - nu_u)/(G a) sum sin(alpha_n) cos(alpha_n)/D_n e_n] y
//! ```
//!
//! Compression is positive in F and p; displacements are positive along the axes (the plates
//! move towards each other: u_y(b, t) < 0). At t = 0+ the response is undrained: a uniform
//! p = B (1 + nu_u) F/(3 a); in the long run it is drained: u_x = F nu x/(2 G a),
//! u_y = -F (1 - nu) y/(2 G a). In between, the centre pressure first rises above its undrained
//! value (the Mandel-Cryer effect) before decaying.

use std::f64::consts::PI;

/// How many roots of the characteristic equation a [`Mandel`] keeps: enough for
/// c t/a^2 >= 1e-6 (alpha_n^2 c t/a^2 > 40 beyond), where the sums are converged to round-off.
const ROOTS: usize = 4000;

/// Mandel's problem for one set of material parameters (see the module documentation).
#[derive(Clone, Debug)]
pub struct Mandel {
    /// Half-width a of the slab (the lateral drained faces are at x = +-a), m.
    pub a: f64,
    /// Half-height b (the plates are at y = +-b), m.
    pub b: f64,
    /// Half the plate force, F (the plates carry 2F per unit length), N/m, compression positive.
    pub force: f64,
    /// Shear modulus G, Pa.
    pub shear: f64,
    /// Drained Poisson ratio nu.
    pub nu: f64,
    /// Undrained Poisson ratio nu_u.
    pub nu_u: f64,
    /// Skempton's coefficient B.
    pub skempton: f64,
    /// Consolidation coefficient c, m^2/s.
    pub c: f64,
    /// The first [`ROOTS`] positive roots alpha_n of tan(alpha) = (1 - nu)/(nu_u - nu) alpha.
    pub roots: Vec<f64>,
}

impl Mandel {
    /// The problem for a porofrac Biot material: drained bulk modulus `k` and shear modulus `g`
    /// (Pa), Biot coefficient `biot`, Biot modulus `m` (Pa; 1/M = (b - n)/K_s + n/K_w),
    /// mobility k/mu (m^2/(Pa s)), half plate force `force` (N/m) and the slab's half-width `a`
    /// and half-height `b` (m).
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        k: f64,
        g: f64,
        biot: f64,
        m: f64,
        mobility: f64,
        force: f64,
        a: f64,
        b: f64,
    ) -> Mandel {
        let k_u = k + biot * biot * m;
        let poisson = |k: f64| (3.0 * k - 2.0 * g) / (2.0 * (3.0 * k + g));
        let nu = poisson(k);
        let nu_u = poisson(k_u);
        let skempton = biot * m / k_u;
        let c = 2.0 * mobility * skempton * skempton * g * (1.0 - nu) * (1.0 + nu_u).powi(2)
            / (9.0 * (1.0 - nu_u) * (nu_u - nu));
        Mandel {
            a,
            b,
            force,
            shear: g,
            nu,
            nu_u,
            skempton,
            c,
            roots: roots((1.0 - nu) / (nu_u - nu), ROOTS),
        }
    }

    /// The undrained pressure at t = 0+, B (1 + nu_u) F/(3 a), Pa.
    pub fn p0(&self) -> f64 {
        self.skempton * (1.0 + self.nu_u) * self.force / (3.0 * self.a)
    }

    /// Dimensionless time c t/a^2.
    pub fn time_factor(&self, t: f64) -> f64 {
        self.c * t / (self.a * self.a)
    }

    /// sum_n f(alpha_n) exp(-alpha_n^2 c t/a^2) over the roots, stopping once the exponential
    /// drops below 1e-17.
    fn sum(&self, t: f64, f: impl Fn(f64) -> f64) -> f64 {
        let tf = self.time_factor(t);
        let mut s = 0.0;
        for &al in &self.roots {
            let decay = (-al * al * tf).exp();
            s += f(al) * decay;
            if decay < 1e-17 {
                break;
            }
        }
        s
    }

    /// Pore pressure at abscissa x (|x| <= a) and time t > 0, Pa. At t = 0 (and before), the
    /// undrained value [`Mandel::p0`].
    pub fn pressure(&self, x: f64, t: f64) -> f64 {
        if t <= 0.0 {
            return self.p0();
        }
        let xa = x / self.a;
        2.0 * self.p0()
            * self.sum(t, |al| {
                al.sin() / (al - al.sin() * al.cos()) * ((al * xa).cos() - al.cos())
            })
    }

    /// sum_n sin(alpha_n) cos(alpha_n)/D_n e_n; its value at t = 0+ is
    /// (nu_u - nu)/(2 (1 - nu_u)) (the undrained limit).
    fn strain_sum(&self, t: f64) -> f64 {
        if t <= 0.0 {
            return (self.nu_u - self.nu) / (2.0 * (1.0 - self.nu_u));
        }
        self.sum(t, |al| al.sin() * al.cos() / (al - al.sin() * al.cos()))
    }

    /// Horizontal displacement at abscissa x and time t > 0 (at t = 0, the undrained
    /// F nu_u x/(2 G a)), m.
    pub fn ux(&self, x: f64, t: f64) -> f64 {
        let (f, g, a) = (self.force, self.shear, self.a);
        if t <= 0.0 {
            return f * self.nu_u * x / (2.0 * g * a);
        }
        let xa = x / a;
        (f * self.nu / (2.0 * g * a) - f * self.nu_u / (g * a) * self.strain_sum(t)) * x
            + f / g
                * self.sum(t, |al| {
                    al.cos() / (al - al.sin() * al.cos()) * (al * xa).sin()
                })
    }

    /// Vertical displacement at ordinate y and time t (t <= 0: the undrained response), m.
    pub fn uy(&self, y: f64, t: f64) -> f64 {
        let (f, g, a) = (self.force, self.shear, self.a);
        (-f * (1.0 - self.nu) / (2.0 * g * a)
            + f * (1.0 - self.nu_u) / (g * a) * self.strain_sum(t))
            * y
    }
}

/// The first `count` positive roots of tan(alpha) = k alpha for k > 1: one in each interval
/// ((n - 1) pi, (n - 1/2) pi), n = 1, 2, ..., found by bisection on
/// f(alpha) = sin(alpha) - k alpha cos(alpha), which changes sign there and has no poles.
pub fn roots(k: f64, count: usize) -> Vec<f64> {
    assert!(k > 1.0, "tan(alpha) = k alpha: k = {k} must exceed 1");
    let f = |al: f64| al.sin() - k * al * al.cos();
    (1..=count)
        .map(|n| {
            let mut lo = (n as f64 - 1.0) * PI;
            let mut hi = (n as f64 - 0.5) * PI;
            if n == 1 {
                // f ~ (1 - k) alpha near 0: start just right of the trivial root.
                lo = 1e-6;
            }
            let f_lo = f(lo);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if mid <= lo || mid >= hi {
                    break;
                }
                if (f(mid) > 0.0) == (f_lo > 0.0) {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            0.5 * (lo + hi)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The cases/mandel slab: E = 2.4 GPa, nu = 0.2 (K = 1.333 GPa, G = 1 GPa), b = 1,
    /// M = K_w/n = 1 GPa/0.3, k/mu = 1e-9, F = 1 MN/m, a = b = 1 m: nu_u = 0.4, B = 5/7.
    fn slab() -> Mandel {
        Mandel::new(4e9 / 3.0, 1e9, 1.0, 1e9 / 0.3, 1e-9, 1e6, 1.0, 1.0)
    }

    #[test]
    fn mandel_derived_parameters() {
        let m = slab();
        assert!((m.nu - 0.2).abs() < 1e-12, "nu {}", m.nu);
        assert!((m.nu_u - 0.4).abs() < 1e-12, "nu_u {}", m.nu_u);
        assert!((m.skempton - 5.0 / 7.0).abs() < 1e-12);
        // c equals the usual (k/mu) M (K + 4G/3)/(K_u + 4G/3).
        let (k, g, mm) = (4e9 / 3.0, 1e9, 1e9 / 0.3);
        let c = 1e-9 * mm * (k + 4.0 * g / 3.0) / (k + mm + 4.0 * g / 3.0);
        assert!((m.c - c).abs() < 1e-12 * c, "c {} vs {c}", m.c);
        assert!((m.p0() - 1e6 * 5.0 / 7.0 * 1.4 / 3.0).abs() < 1e-6);
    }

    #[test]
    fn mandel_roots_solve_the_characteristic_equation() {
        let m = slab();
        let k = (1.0 - m.nu) / (m.nu_u - m.nu);
        assert!((k - 4.0).abs() < 1e-12, "k {k}");
        // tan(alpha) = 4 alpha: alpha_1 = 1.393249 (and tan(1.393249) = 5.57300).
        assert!((m.roots[0] - 1.393_249).abs() < 1e-6, "{}", m.roots[0]);
        for (n, &al) in m.roots.iter().enumerate() {
            let lo = n as f64 * PI;
            assert!(al > lo && al < lo + 0.5 * PI, "root {n}: {al}");
            // sin - k alpha cos, scaled: tan itself is ill-conditioned near the poles.
            let res = (al.sin() - k * al * al.cos()).abs() / (k * al);
            assert!(res < 1e-10, "root {n}: {al}, residual {res}");
        }
        // Increasing, towards (n - 1/2) pi.
        assert!(m.roots.windows(2).all(|w| w[1] > w[0]));
        let last = *m.roots.last().unwrap();
        assert!(((ROOTS as f64 - 0.5) * PI - last) < 1e-4);
    }

    #[test]
    fn mandel_starts_undrained() {
        let m = slab();
        // c t/a^2 = 1e-6: the drained boundary layer is 1e-3 a thick.
        let t = 1e-6 * m.a * m.a / m.c;
        for x in [0.0, 0.3, 0.6, 0.9] {
            let p = m.pressure(x, t);
            // The Mandel-Cryer rise starts as sqrt(c t/a^2): 3e-4 p0 here.
            assert!(
                (p - m.p0()).abs() < 1e-3 * m.p0(),
                "x = {x}: p {p}, p0 {}",
                m.p0()
            );
        }
        assert!(
            m.pressure(m.a, t).abs() < 1e-9 * m.p0(),
            "the face is drained"
        );
        let uy0 = -m.force * (1.0 - m.nu_u) * m.b / (2.0 * m.shear * m.a);
        assert!(
            (m.uy(m.b, t) - uy0).abs() < 1e-3 * uy0.abs(),
            "{}",
            m.uy(m.b, t)
        );
        assert!((m.uy(m.b, 0.0) - uy0).abs() < 1e-12 * uy0.abs());
        let ux0 = m.force * m.nu_u / (2.0 * m.shear);
        for x in [0.3, 0.9] {
            let u = m.ux(x * m.a, t);
            assert!(
                (u - ux0 * x).abs() < 1e-3 * ux0,
                "x = {x}: ux {u}, {}",
                ux0 * x
            );
        }
    }

    #[test]
    fn mandel_ends_drained() {
        let m = slab();
        let t = 20.0 * m.a * m.a / m.c;
        let ux = m.force * m.nu / (2.0 * m.shear);
        let uy = -m.force * (1.0 - m.nu) / (2.0 * m.shear);
        for x in [0.25, 0.5, 1.0] {
            assert!((m.ux(x, t) - ux * x).abs() < 1e-9 * ux, "x = {x}");
            assert!(m.pressure(x, t).abs() < 1e-9 * m.p0());
        }
        assert!((m.uy(1.0, t) - uy).abs() < 1e-9 * uy.abs());
        assert!(m.pressure(0.0, t).abs() < 1e-9 * m.p0());
    }

    #[test]
    fn mandel_cryer_centre_pressure_rises_then_decays() {
        let m = slab();
        let t = |tf: f64| tf * m.a * m.a / m.c;
        let p0 = m.p0();
        // The centre pressure climbs above p0, peaks, then decays below it and towards zero.
        let samples: Vec<(f64, f64)> = (0..=300)
            .map(|i| 1e-4 * 10f64.powf(i as f64 / 100.0))
            .map(|tf| (tf, m.pressure(0.0, t(tf))))
            .collect();
        let (tf_peak, p_peak) = samples
            .iter()
            .copied()
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap();
        assert!(p_peak > 1.05 * p0, "peak {p_peak} vs p0 {p0}");
        assert!(
            tf_peak > 1e-3 && tf_peak < 0.5,
            "peak at c t/a^2 = {tf_peak}"
        );
        // At c t/a^2 = 1e-4 still within 0.3 % (the rise grows as sqrt(c t/a^2)) of p0.
        assert!(
            (samples[0].1 - p0).abs() < 5e-3 * p0,
            "early {}",
            samples[0].1
        );
        assert!(m.pressure(0.0, t(1.0)) < 0.5 * p0);
        // u_x(a) and u_y(b) move monotonically from the undrained to the drained values.
        assert!(samples
            .windows(2)
            .all(|w| m.uy(m.b, t(w[1].0)) < m.uy(m.b, t(w[0].0))));
    }
}
