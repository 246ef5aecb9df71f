//! Closed-form reference solutions the cases declare under `[exact]` (see ../shared/VERIFICATION.md).

use crate::config::{Case, Exact};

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

#[cfg(test)]
mod tests {
    use super::*;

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
