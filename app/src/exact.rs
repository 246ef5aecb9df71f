//! Closed-form reference solutions the cases declare under `[exact]` (see ../shared/VERIFICATION.md).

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

#[cfg(test)]
mod tests {
    use super::*;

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
