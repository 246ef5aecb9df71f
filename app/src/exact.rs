//! Closed-form reference solutions the cases declare under `[exact]` (see ../shared/VERIFICATION.md).

pub mod cryer;
pub mod kgd;
pub mod mandel;
pub mod sneddon;
pub mod thermal;

use crate::config::{Case, Exact};
use std::f64::consts::PI;

/// The reference solution a case declares, with the case's (first) material.
pub enum Reference {
    /// Lame's cylinder.
    Lame(Lame),
    /// The confined column under its own weight.
    SelfWeight(SelfWeight),
}

impl Reference {
    /// The case's `[exact]` solution, if it declares one.
    pub fn of(case: &Case) -> Option<Reference> {
        let m = case.materials.first()?;
        Some(match case.exact.as_ref()? {
            Exact::Lame(l) => Reference::Lame(Lame {
                a: l.inner_radius,
                b: l.outer_radius,
                p_i: l.inner_pressure,
                p_o: l.outer_pressure,
                young: m.youngs_modulus,
                poisson: m.poisson_ratio,
            }),
            Exact::SelfWeight(c) => Reference::SelfWeight(SelfWeight {
                height: c.height,
                density: m.density,
                gravity: -case
                    .physics
                    .gravity
                    .as_ref()
                    .and_then(|g| g.get(1).copied())
                    .unwrap_or(0.0),
                young: m.youngs_modulus,
                poisson: m.poisson_ratio,
            }),
            Exact::Sneddon(_) => return None,
        })
    }

    /// Displacement at x (m).
    pub fn displacement(&self, x: [f64; 3]) -> [f64; 3] {
        match self {
            Reference::Lame(l) => l.displacement(x),
            Reference::SelfWeight(c) => c.displacement(x),
        }
    }

    /// Whether the radial displacement is the quantity of interest.
    pub fn is_radial(&self) -> bool {
        matches!(self, Reference::Lame(_))
    }
}

/// Lame's thick-walled cylinder in plane strain, centred on the origin with its axis along z.
///
/// Inner radius `a` carries pressure `p_i`, outer radius `b` carries `p_o` (Pa, compression
/// positive). Tension is positive in the stresses it returns.
#[derive(Clone, Copy, Debug)]
pub struct Lame {
    /// Inner radius, m.
    pub a: f64,
    /// Outer radius, m.
    pub b: f64,
    /// Inner pressure, Pa.
    pub p_i: f64,
    /// Outer pressure, Pa.
    pub p_o: f64,
    /// Young's modulus, Pa.
    pub young: f64,
    /// Poisson ratio.
    pub poisson: f64,
}

impl Lame {
    /// A = (p_i a^2 - p_o b^2)/(b^2 - a^2), Pa.
    fn coef_a(&self) -> f64 {
        (self.p_i * self.a * self.a - self.p_o * self.b * self.b)
            / (self.b * self.b - self.a * self.a)
    }

    /// B = (p_i - p_o) a^2 b^2/(b^2 - a^2), Pa m^2.
    fn coef_b(&self) -> f64 {
        (self.p_i - self.p_o) * self.a * self.a * self.b * self.b
            / (self.b * self.b - self.a * self.a)
    }

    /// Radial displacement at radius r (m): u_r = (1+nu)/E [ (1-2nu) A r + B/r ].
    pub fn radial_displacement(&self, r: f64) -> f64 {
        let nu = self.poisson;
        (1.0 + nu) / self.young * ((1.0 - 2.0 * nu) * self.coef_a() * r + self.coef_b() / r)
    }

    /// (sigma_rr, sigma_tt) at radius r, Pa.
    pub fn radial_hoop_stress(&self, r: f64) -> (f64, f64) {
        let (a, b) = (self.coef_a(), self.coef_b());
        (a - b / (r * r), a + b / (r * r))
    }

    /// Displacement vector at x (m); u_z = 0.
    pub fn displacement(&self, x: [f64; 3]) -> [f64; 3] {
        let r = x[0].hypot(x[1]);
        let ur = self.radial_displacement(r);
        [ur * x[0] / r, ur * x[1] / r, 0.0]
    }
}

/// A laterally confined column under its own weight (the oedometric, K0 state): u_x = 0 (and
/// u_z = 0), fixed base y = 0, free top y = H, gravity g along -y. Tension positive:
///
///   sigma_yy = -rho g (H - y),   sigma_xx = sigma_zz = nu/(1 - nu) sigma_yy,
///   u_y = -(rho g / M) (H y - y^2/2),   M = E (1 - nu)/((1 + nu)(1 - 2 nu)) (oedometric modulus).
#[derive(Clone, Copy, Debug)]
pub struct SelfWeight {
    /// Column height H, m.
    pub height: f64,
    /// Density, kg/m^3.
    pub density: f64,
    /// Gravitational acceleration (magnitude, along -y), m/s^2.
    pub gravity: f64,
    /// Young's modulus, Pa.
    pub young: f64,
    /// Poisson ratio.
    pub poisson: f64,
}

impl SelfWeight {
    /// Oedometric (constrained) modulus M, Pa.
    pub fn oedometric_modulus(&self) -> f64 {
        let nu = self.poisson;
        self.young * (1.0 - nu) / ((1.0 + nu) * (1.0 - 2.0 * nu))
    }

    /// Vertical stress at height y (m), Pa.
    pub fn vertical_stress(&self, y: f64) -> f64 {
        -self.density * self.gravity * (self.height - y)
    }

    /// Displacement vector at x (m).
    pub fn displacement(&self, x: [f64; 3]) -> [f64; 3] {
        let (h, y) = (self.height, x[1]);
        let uy = -self.density * self.gravity / self.oedometric_modulus() * (h * y - 0.5 * y * y);
        [0.0, uy, 0.0]
    }
}

/// Terzaghi's 1D consolidation (VERIFICATION.md; Verruijt 2014, Cheng 2016 s.7.3): a column of
/// height H with a drained top loaded at t = 0+ by a compressive stress sigma0 (Pa), an
/// impermeable fixed base and no lateral strain. Depth z is measured down from the drained top.
#[derive(Clone, Copy, Debug)]
pub struct Terzaghi {
    /// Column height H, m.
    pub height: f64,
    /// Undrained pressure p0 at t = 0+, Pa.
    pub p0: f64,
    /// Consolidation coefficient c_v, m^2/s.
    pub cv: f64,
    /// Settlement at t = 0+ (undrained), m.
    pub s0: f64,
    /// Final (drained) settlement, m.
    pub s_inf: f64,
}

impl Terzaghi {
    /// From the drained bulk and shear moduli K, G (Pa), Biot coefficient b, Biot modulus M (Pa),
    /// mobility k/mu (m^2/(Pa s)), load sigma0 (Pa, compression positive) and height H (m).
    pub fn new(k: f64, g: f64, b: f64, m: f64, mobility: f64, sigma0: f64, height: f64) -> Self {
        let m_d = k + 4.0 * g / 3.0; // drained oedometric modulus
        let m_u = m_d + b * b * m; // undrained oedometric modulus
        Terzaghi {
            height,
            p0: b * m * sigma0 / m_u,
            cv: mobility * m * m_d / m_u,
            s0: sigma0 * height / m_u,
            s_inf: sigma0 * height / m_d,
        }
    }

    /// Time factor T_v = c_v t / H^2.
    pub fn time_factor(&self, t: f64) -> f64 {
        self.cv * t / (self.height * self.height)
    }

    /// Pore pressure at depth z (m below the top) and time t > 0 (s), Pa.
    pub fn pressure(&self, z: f64, t: f64) -> f64 {
        let (h, tv) = (self.height, self.time_factor(t));
        let mut sum = 0.0;
        // Terms decay like exp(-k^2 pi^2 T_v / 4): at T_v = 1e-4 about 1300 are needed.
        for m in 0..100_000 {
            let k = (2 * m + 1) as f64;
            let decay = (-k * k * PI * PI * tv / 4.0).exp();
            sum += (k * PI * z / (2.0 * h)).sin() * decay / k;
            if decay < 1e-17 {
                break;
            }
        }
        4.0 * self.p0 / PI * sum
    }

    /// Settlement of the top at time t > 0 (s), m (positive downwards).
    pub fn settlement(&self, t: f64) -> f64 {
        let tv = self.time_factor(t);
        let mut sum = 0.0;
        for m in 0..100_000 {
            let k = (2 * m + 1) as f64;
            let decay = (-k * k * PI * PI * tv / 4.0).exp();
            sum += 8.0 / (k * k * PI * PI) * decay;
            if decay < 1e-17 {
                break;
            }
        }
        self.s_inf - (self.s_inf - self.s0) * sum
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn column() -> Terzaghi {
        // E = 10 MPa, nu = 0.25: K = 6.67 MPa, G = 4 MPa; b = 1, M = 7.33 GPa; k/mu = 1e-9.
        Terzaghi::new(1e7 / 1.5, 4e6, 1.0, 2.2e9 / 0.3, 1e-9, 1e4, 10.0)
    }

    #[test]
    fn terzaghi_starts_undrained_and_ends_drained() {
        let c = column();
        // Early (T_v = 1e-4) the interior still carries p0: the boundary layer is sqrt(T_v) H deep.
        let t_early = 1e-4 * c.height * c.height / c.cv;
        assert!((c.pressure(0.5 * c.height, t_early) - c.p0).abs() < 1e-9 * c.p0);
        assert!(
            c.pressure(0.0, t_early).abs() < 1e-12 * c.p0,
            "the top is drained"
        );
        let u_early = (c.settlement(t_early) - c.s0) / (c.s_inf - c.s0);
        assert!((u_early - (4e-4 / PI).sqrt()).abs() < 1e-6, "U = {u_early}");
        // Late (T_v = 5): consolidated.
        let t_late = 5.0 * c.height * c.height / c.cv;
        assert!(c.pressure(c.height, t_late) < 1e-4 * c.p0);
        assert!((c.settlement(t_late) - c.s_inf).abs() < 1e-4 * c.s_inf);
    }

    #[test]
    fn terzaghi_midway_matches_the_tabulated_degree_of_consolidation() {
        // Degree of consolidation U = (s - s0)/(s_inf - s0) at T_v = 0.2 is 0.504 (Terzaghi's
        // classic table; Verruijt 2014 fig. 6.2), and U = sqrt(4 T_v / pi) while U < 0.6.
        let c = column();
        let t = |tv: f64| tv * c.height * c.height / c.cv;
        let u = |tv: f64| (c.settlement(t(tv)) - c.s0) / (c.s_inf - c.s0);
        assert!((u(0.2) - 0.504).abs() < 1e-3, "U(0.2) = {}", u(0.2));
        assert!(
            (u(0.05) - (4.0 * 0.05 / PI).sqrt()).abs() < 1e-4,
            "U(0.05) = {}",
            u(0.05)
        );
    }

    #[test]
    fn self_weight_strain_follows_the_vertical_stress() {
        // eps_yy = du_y/dy = sigma_yy / M with u_y(0) = 0; central differences are exact for the
        // quadratic u_y up to round-off.
        let c = SelfWeight {
            height: 2.0,
            density: 2500.0,
            gravity: 9.81,
            young: 30e9,
            poisson: 0.25,
        };
        assert_eq!(c.displacement([0.3, 0.0, 0.0])[1], 0.0);
        for y in [0.1, 1.0, 1.9] {
            let h = 1e-3;
            let eps = (c.displacement([0.0, y + h, 0.0])[1] - c.displacement([0.0, y - h, 0.0])[1])
                / (2.0 * h);
            let rel = (eps - c.vertical_stress(y) / c.oedometric_modulus()).abs() / eps.abs();
            assert!(rel < 1e-9, "y = {y}: {rel}");
        }
        // The top is free: the stress vanishes there.
        assert_eq!(c.vertical_stress(c.height), 0.0);
    }

    fn cylinder() -> Lame {
        Lame {
            a: 1.0,
            b: 2.0,
            p_i: 10e6,
            p_o: 1e6,
            young: 24e9,
            poisson: 0.2,
        }
    }

    #[test]
    fn lame_stresses_meet_the_boundary_pressures() {
        let l = cylinder();
        // Compression positive on the boundary, tension positive in sigma: sigma_rr = -p.
        assert!((l.radial_hoop_stress(l.a).0 + l.p_i).abs() < 1e-6);
        assert!((l.radial_hoop_stress(l.b).0 + l.p_o).abs() < 1e-6);
    }

    #[test]
    fn lame_stress_is_in_radial_equilibrium() {
        // d(sigma_rr)/dr + (sigma_rr - sigma_tt)/r = 0; central difference error O(h^2) ~ 1e-8 relative.
        let l = cylinder();
        for r in [1.1, 1.5, 1.9] {
            let h = 1e-4;
            let d = (l.radial_hoop_stress(r + h).0 - l.radial_hoop_stress(r - h).0) / (2.0 * h);
            let (srr, stt) = l.radial_hoop_stress(r);
            assert!((d + (srr - stt) / r).abs() < 1e-6 * l.p_i, "r = {r}");
        }
    }

    #[test]
    fn lame_displacement_is_compatible_with_plane_strain_hooke() {
        // Hoop strain u_r/r = (1+nu)/E [(1-nu) sigma_tt - nu sigma_rr] in plane strain.
        let l = cylinder();
        let nu = l.poisson;
        for r in [1.0, 1.3, 2.0] {
            let (srr, stt) = l.radial_hoop_stress(r);
            let eps_tt = (1.0 + nu) / l.young * ((1.0 - nu) * stt - nu * srr);
            let rel = (l.radial_displacement(r) / r - eps_tt).abs() / eps_tt.abs();
            assert!(rel < 1e-12, "r = {r}: {rel}");
        }
    }
}
