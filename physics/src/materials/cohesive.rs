//! Cohesive interface law of the crack (DESIGN.md section 3): extrinsic Camacho-Ortiz
//! mixed-mode linear softening with a stiff initial branch and a mode II fracture energy of its
//! own, penalty contact and Coulomb friction. This file holds the validated parameters and derived quantities; the
//! pointwise law is [`crate::kernels::cohesive`].

use super::MaterialError;
use crate::kernels::cohesive::CohesiveHistory;

/// Ratio d0 / d_c used when [`CohesiveParameters::initial_opening`] is `None`.
pub const DEFAULT_INITIAL_OPENING_RATIO: f64 = 1e-3;

/// Input of [`CohesiveLaw::new`], in SI units.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct CohesiveParameters {
    /// Tensile strength sigma_t (Pa, > 0): the peak of the softening envelope.
    pub tensile_strength: f64,
    /// Fracture energy G_f (J/m^2, > 0): area under the softening envelope,
    /// G_f = sigma_t d_c / 2, in mode I.
    pub fracture_energy: f64,
    /// Mode II fracture energy G_II (J/m^2, > 0): the work of a separation in pure shear.
    /// In mixed mode the energy is G_f + (G_II - G_f) m with the mixity m = beta^2 |s|^2 / d^2
    /// (Benzeggagh and Kenane 1996 with exponent 1): see [`CohesiveLaw::mode_factor`]. G_II =
    /// G_f is the plain Camacho-Ortiz law.
    pub shear_fracture_energy: f64,
    /// Mixed-mode weight beta (-, >= 0): effective opening d = sqrt(beta^2 s^2 + w^2),
    /// ratio of shear to normal strength (Camacho and Ortiz 1996). beta = 0 makes the
    /// open interface purely normal (no shear traction).
    pub mixed_mode_weight: f64,
    /// Initial-stiffness regularisation d0 (m), in (0, d_c): the effective opening at
    /// which the first loading reaches the softening envelope, i.e. the traction
    /// sigma_t (1 - d0/d_c) (= sigma_t to 0.1 % with the default), from the origin.
    /// `None`: d0 = [`DEFAULT_INITIAL_OPENING_RATIO`] d_c.
    pub initial_opening: Option<f64>,
    /// Contact penalty stiffness k_n (Pa/m, > 0): t_n = k_n w for closed lips (w < 0).
    pub normal_penalty: f64,
    /// Shear stick penalty k_s (Pa/m, > 0): t_s = k_s (s - s_p) while closed lips stick.
    pub shear_penalty: f64,
    /// Coulomb friction coefficient mu_f (-, >= 0).
    pub friction: f64,
    /// Cohesion c_f (Pa, >= 0) of closed lips, added to the friction limit and degraded
    /// with the damage: F = mu_f |t_n| + c_f (1 - D). Natural fractures; 0 for a
    /// hydraulic fracture (the usual value).
    pub cohesion: f64,
}

/// A validated cohesive law and its derived quantities (critical opening d_c, initial
/// opening d0).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct CohesiveLaw {
    params: CohesiveParameters,
    d_c: f64,
    d0: f64,
}

fn positive(v: f64) -> bool {
    v.is_finite() && v > 0.0
}

fn non_negative(v: f64) -> bool {
    v.is_finite() && v >= 0.0
}

impl CohesiveLaw {
    /// Validate `p` and derive d_c = 2 G_f / sigma_t and d0. Errors name the quantity
    /// and its value: sigma_t, G_f, k_n or k_s not positive and finite; beta, mu_f or c_f
    /// negative or not finite; d0 outside (0, d_c).
    pub fn new(p: CohesiveParameters) -> Result<CohesiveLaw, MaterialError> {
        if !positive(p.tensile_strength) {
            return Err(MaterialError::TensileStrength(p.tensile_strength));
        }
        if !positive(p.fracture_energy) {
            return Err(MaterialError::FractureEnergy(p.fracture_energy));
        }
        if !positive(p.shear_fracture_energy) {
            return Err(MaterialError::ShearFractureEnergy(p.shear_fracture_energy));
        }
        if !non_negative(p.mixed_mode_weight) {
            return Err(MaterialError::MixedModeWeight(p.mixed_mode_weight));
        }
        let d_c = 2.0 * p.fracture_energy / p.tensile_strength;
        if !positive(d_c) {
            // Overflow (G_f / sigma_t beyond f64) or underflow to 0.
            return Err(MaterialError::CriticalOpening {
                d_c,
                g_f: p.fracture_energy,
                sigma_t: p.tensile_strength,
            });
        }
        let d0 = p
            .initial_opening
            .unwrap_or(DEFAULT_INITIAL_OPENING_RATIO * d_c);
        if !(d0.is_finite() && d0 > 0.0 && d0 < d_c) {
            return Err(MaterialError::InitialOpening { d0, d_c });
        }
        if !positive(p.normal_penalty) {
            return Err(MaterialError::NormalPenalty(p.normal_penalty));
        }
        if !positive(p.shear_penalty) {
            return Err(MaterialError::ShearPenalty(p.shear_penalty));
        }
        if !non_negative(p.friction) {
            return Err(MaterialError::FrictionCoefficient(p.friction));
        }
        if !non_negative(p.cohesion) {
            return Err(MaterialError::Cohesion(p.cohesion));
        }
        Ok(CohesiveLaw { params: p, d_c, d0 })
    }

    /// The parameters it was built from.
    pub fn parameters(&self) -> &CohesiveParameters {
        &self.params
    }
    /// Tensile strength sigma_t (Pa).
    pub fn tensile_strength(&self) -> f64 {
        self.params.tensile_strength
    }
    /// Fracture energy G_f (J/m^2).
    pub fn fracture_energy(&self) -> f64 {
        self.params.fracture_energy
    }
    /// Mode II fracture energy G_II (J/m^2).
    pub fn shear_fracture_energy(&self) -> f64 {
        self.params.shear_fracture_energy
    }
    /// Whether G_II differs from G_f (the history's `d_max_shear` then matters).
    pub fn has_shear_energy(&self) -> bool {
        self.params.shear_fracture_energy != self.params.fracture_energy
    }
    /// Mixed-mode weight beta (-).
    pub fn mixed_mode_weight(&self) -> f64 {
        self.params.mixed_mode_weight
    }
    /// The factor gamma(m) = G_f / G(m) = 1 / (1 + (G_II/G_f - 1) m) (-) by which a jump of
    /// mixity m (-, 0 mode I .. 1 mode II) and effective opening d counts as the mode I
    /// opening gamma d on the softening envelope, so that a separation at a fixed mixity works
    /// G(m) = G_f + (G_II - G_f) m; and d gamma / d m (-).
    pub fn mode_factor(&self, m: f64) -> (f64, f64) {
        let r = self.params.shear_fracture_energy / self.params.fracture_energy - 1.0;
        let gamma = 1.0 / (1.0 + r * m);
        (gamma, -r * gamma * gamma)
    }
    /// Critical effective opening d_c = 2 G_f / sigma_t (m): full separation beyond.
    pub fn critical_opening(&self) -> f64 {
        self.d_c
    }
    /// Initial-stiffness regularisation d0 (m), in (0, d_c).
    pub fn initial_opening(&self) -> f64 {
        self.d0
    }
    /// Contact penalty stiffness k_n (Pa/m).
    pub fn normal_penalty(&self) -> f64 {
        self.params.normal_penalty
    }
    /// Shear stick penalty k_s (Pa/m).
    pub fn shear_penalty(&self) -> f64 {
        self.params.shear_penalty
    }
    /// Friction coefficient mu_f (-).
    pub fn friction(&self) -> f64 {
        self.params.friction
    }
    /// Cohesion c_f of closed lips (Pa), before degradation by the damage.
    pub fn cohesion(&self) -> f64 {
        self.params.cohesion
    }
    /// Softening envelope T(d) = sigma_t (1 - d/d_c) for d < d_c, 0 beyond (Pa), at the
    /// effective opening `d` (m). Meant for d >= d0; below d0 the law follows the
    /// secant from the origin to (d0, T(d0)).
    pub fn envelope(&self, d: f64) -> f64 {
        if d < self.d_c {
            self.params.tensile_strength * (1.0 - d / self.d_c)
        } else {
            0.0
        }
    }
    /// Peak traction T(d0) = sigma_t (1 - d0/d_c) (Pa), reached at d = d0 on the first
    /// loading.
    pub fn peak_traction(&self) -> f64 {
        self.envelope(self.d0)
    }
    /// Normal stiffness of the intact open interface T(d0)/d0 (Pa/m) (its shear stiffness
    /// is beta^2 times this). Choosing k_n close to it makes the normal stiffness
    /// continuous through w = 0.
    pub fn initial_stiffness(&self) -> f64 {
        self.peak_traction() / self.d0
    }
    /// Work per unit area of a monotonic opening from 0 to d_c (J/m^2):
    /// d_c T(d0) / 2 = G_f - sigma_t d0 / 2. The regularisation's secant from the origin
    /// cuts the triangle sigma_t d0 / 2 off the envelope.
    pub fn separation_work(&self) -> f64 {
        0.5 * self.d_c * self.peak_traction()
    }
    /// Energy per unit area the law has dissipated at the history `h` (J/m^2). In mode I, the
    /// work of a loading along the secant to d0 and the envelope to d_max, less the elastic
    /// energy the secant to the origin gives back on unloading, (T(d0) d - T(d) d0) / 2 =
    /// sigma_t (d - d0) / 2 with d = min(d_max, d_c): 0 intact, [`CohesiveLaw::separation_work`]
    /// once separated. In mixed mode each increment of d_max at mixity m dissipates
    /// G(m)/G_f times as much, which the history's `d_max_shear` (the integral of m dd_max)
    /// accounts for: sigma_t ((d - d0) + (G_II/G_f - 1) d_max_shear) / 2.
    pub fn dissipated(&self, h: &CohesiveHistory) -> f64 {
        let d = h.d_max.max(self.d0).min(self.d_c);
        if d.is_nan() {
            return 0.0;
        }
        let r = self.params.shear_fracture_energy / self.params.fracture_energy - 1.0;
        0.5 * self.params.tensile_strength * ((d - self.d0) + r * h.d_max_shear)
    }
    /// History of a new (intact) interface point: d_max = d0, no plastic slip.
    pub fn fresh_history(&self) -> CohesiveHistory {
        CohesiveHistory {
            d_max: self.d0,
            slip_plastic: [0.0; 2],
            d_max_shear: 0.0,
        }
    }
    /// Damage D = (d_max - d0) / (d_c - d0) clamped to [0, 1] (-) for the history `h`: the
    /// fraction of the softening branch traversed (0 intact, 1 fully separated). It is
    /// not the loss of secant stiffness.
    pub fn damage(&self, h: &CohesiveHistory) -> f64 {
        let d = (h.d_max - self.d0) / (self.d_c - self.d0);
        if d.is_nan() {
            0.0
        } else {
            d.clamp(0.0, 1.0)
        }
    }
    /// Whether the history `h` is fully separated (d_max >= d_c): no traction while open.
    pub fn is_separated(&self, h: &CohesiveHistory) -> bool {
        h.d_max >= self.d_c
    }

    /// Cohesive zone length estimate l_cz = E' G_f / sigma_t^2 (m), Hillerborg's
    /// characteristic length, for the plane-strain modulus `young_plane_strain`
    /// E' = E / (1 - nu^2) (Pa). Other estimates of the process zone of a
    /// linear-softening law are 0.2 to 0.9 times this one (Turon et al. 2007), so it is
    /// an upper estimate; the app warns when fewer than 3 interface elements resolve it
    /// (VERIFICATION.md asks for about 30 for mesh-independent results).
    pub fn process_zone_length(&self, young_plane_strain: f64) -> f64 {
        let s = self.params.tensile_strength;
        young_plane_strain * self.params.fracture_energy / (s * s)
    }

    /// The parameters and derived quantities with units on one line (ending in a newline),
    /// for the run log.
    pub fn describe(&self) -> String {
        let p = &self.params;
        format!(
            "cohesive: sigma_t = {:.4e} Pa, G_f = {:.4e} J/m^2, G_II = {:.4e} J/m^2, \
             d_c = {:.4e} m, d0 = {:.4e} m, beta = {:.4}, k_n = {:.4e} Pa/m, k_s = {:.4e} Pa/m, \
             mu_f = {:.4}, c_f = {:.4e} Pa\n",
            p.tensile_strength,
            p.fracture_energy,
            p.shear_fracture_energy,
            self.d_c,
            self.d0,
            p.mixed_mode_weight,
            p.normal_penalty,
            p.shear_penalty,
            p.friction,
            p.cohesion
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params() -> CohesiveParameters {
        CohesiveParameters {
            tensile_strength: 1e6,
            fracture_energy: 100.0,
            shear_fracture_energy: 100.0,
            mixed_mode_weight: 1.0,
            initial_opening: None,
            normal_penalty: 1e13,
            shear_penalty: 1e13,
            friction: 0.6,
            cohesion: 0.0,
        }
    }

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs()
    }

    #[test]
    fn derived_quantities() {
        let law = CohesiveLaw::new(params()).unwrap();
        assert!(rel(law.critical_opening(), 2e-4) < 1e-15);
        assert!(rel(law.initial_opening(), 2e-7) < 1e-15);
        assert!(rel(law.peak_traction(), 1e6 * (1.0 - 1e-3)) < 1e-15);
        assert!(rel(law.initial_stiffness(), 0.999e6 / 2e-7) < 1e-14);
        assert!(rel(law.separation_work(), 100.0 - 1e6 * 2e-7 / 2.0) < 1e-14);
        assert_eq!(law.envelope(3e-4), 0.0);
        assert_eq!(law.envelope(0.0), 1e6);
        // l_cz = E' G_f / sigma_t^2 = 1e10 * 100 / 1e12 = 1 m.
        assert!(rel(law.process_zone_length(1e10), 1.0) < 1e-15);
        let h = law.fresh_history();
        assert_eq!(h.d_max, law.initial_opening());
        assert_eq!(h.slip_plastic, [0.0; 2]);
        assert_eq!(law.damage(&h), 0.0);
        assert!(!law.is_separated(&h));
        let mid = CohesiveHistory {
            d_max: 0.5 * (2e-7 + 2e-4),
            slip_plastic: [0.0; 2],
            d_max_shear: 0.0,
        };
        assert!((law.damage(&mid) - 0.5).abs() < 1e-12);
        let broken = CohesiveHistory {
            d_max: 1.0,
            slip_plastic: [0.0; 2],
            d_max_shear: 0.0,
        };
        assert_eq!(law.damage(&broken), 1.0);
        assert!(law.is_separated(&broken));
        let nan = CohesiveHistory {
            d_max: f64::NAN,
            slip_plastic: [0.0; 2],
            d_max_shear: 0.0,
        };
        assert_eq!(law.damage(&nan), 0.0);
        // dissipated: none intact, all of the separation's work once separated, and halfway
        // (T0 d - T(d) d0)/2 = (0.999e6 x 1.001e-4 - 0.4995e6 x 2e-7)/2 J/m^2
        assert_eq!(law.dissipated(&h), 0.0);
        assert!(rel(law.dissipated(&broken), law.separation_work()) < 1e-14);
        let half = (0.999e6 * 1.001e-4 - 0.4995e6 * 2e-7) / 2.0;
        assert!(rel(law.dissipated(&mid), half) < 1e-12);
        assert_eq!(law.dissipated(&nan), 0.0);
        // An explicit d0.
        let mut p = params();
        p.initial_opening = Some(1e-6);
        assert_eq!(CohesiveLaw::new(p).unwrap().initial_opening(), 1e-6);
        let d = law.describe();
        for key in [
            "sigma_t = 1.0000e6 Pa",
            "J/m^2",
            "d_c = 2.0000e-4 m",
            "Pa/m",
            "mu_f = 0.6000",
        ] {
            assert!(d.contains(key), "{key} missing in\n{d}");
        }
        assert_eq!(d.lines().count(), 1);
    }

    #[test]
    fn rejects_bad_values_naming_them() {
        let msg = |p: CohesiveParameters| CohesiveLaw::new(p).unwrap_err().to_string();
        for v in [0.0, -1e6, f64::NAN, f64::INFINITY] {
            let mut p = params();
            p.tensile_strength = v;
            let err = CohesiveLaw::new(p).unwrap_err();
            assert!(matches!(err, MaterialError::TensileStrength(x) if x.to_bits() == v.to_bits()));
            assert!(msg(p).contains("tensile strength sigma_t"), "{}", msg(p));
        }
        let mut p = params();
        p.tensile_strength = -2e6;
        assert!(msg(p).contains("got sigma_t = -2000000 Pa"), "{}", msg(p));
        for v in [0.0, -100.0, f64::NAN, f64::INFINITY] {
            let mut p = params();
            p.fracture_energy = v;
            assert!(matches!(
                CohesiveLaw::new(p),
                Err(MaterialError::FractureEnergy(_))
            ));
            assert!(msg(p).contains("fracture energy G_f"), "{}", msg(p));
        }
        let mut p = params();
        p.fracture_energy = -5.0;
        assert!(msg(p).contains("got G_f = -5 J/m^2"), "{}", msg(p));
        for v in [-0.1, f64::NAN, f64::INFINITY] {
            let mut p = params();
            p.mixed_mode_weight = v;
            assert!(matches!(
                CohesiveLaw::new(p),
                Err(MaterialError::MixedModeWeight(_))
            ));
            assert!(msg(p).contains("mixed-mode weight beta"), "{}", msg(p));
        }
        let mut p = params();
        p.mixed_mode_weight = 0.0;
        assert!(CohesiveLaw::new(p).is_ok(), "beta = 0 is pure mode I");
        // d_c overflowing.
        let mut p = params();
        p.fracture_energy = 1e300;
        p.tensile_strength = 1e-300;
        assert!(matches!(
            CohesiveLaw::new(p),
            Err(MaterialError::CriticalOpening { .. })
        ));
        assert!(msg(p).contains("critical opening d_c"), "{}", msg(p));
        for v in [0.0, -1e-7, 2e-4, 3e-4, f64::NAN, f64::INFINITY] {
            let mut p = params();
            p.initial_opening = Some(v);
            assert!(matches!(
                CohesiveLaw::new(p),
                Err(MaterialError::InitialOpening { .. })
            ));
            let m = msg(p);
            assert!(
                m.contains("initial opening d0") && m.contains("(0, 0.0002) m"),
                "{m}"
            );
        }
        let mut p = params();
        p.initial_opening = Some(3e-4);
        assert!(msg(p).contains("got d0 = 0.0003 m"), "{}", msg(p));
        for v in [0.0, -1e13, f64::NAN, f64::INFINITY] {
            let mut p = params();
            p.normal_penalty = v;
            assert!(matches!(
                CohesiveLaw::new(p),
                Err(MaterialError::NormalPenalty(_))
            ));
            assert!(
                msg(p).contains("contact penalty stiffness k_n"),
                "{}",
                msg(p)
            );
            let mut p = params();
            p.shear_penalty = v;
            assert!(matches!(
                CohesiveLaw::new(p),
                Err(MaterialError::ShearPenalty(_))
            ));
            assert!(msg(p).contains("shear stick penalty k_s"), "{}", msg(p));
        }
        let mut p = params();
        p.shear_penalty = -3.0;
        assert!(msg(p).contains("got k_s = -3 Pa/m"), "{}", msg(p));
        for v in [-0.6, f64::NAN, f64::INFINITY] {
            let mut p = params();
            p.friction = v;
            assert!(matches!(
                CohesiveLaw::new(p),
                Err(MaterialError::FrictionCoefficient(_))
            ));
            assert!(msg(p).contains("friction coefficient mu_f"), "{}", msg(p));
            let mut p = params();
            p.cohesion = v;
            assert!(matches!(
                CohesiveLaw::new(p),
                Err(MaterialError::Cohesion(_))
            ));
            assert!(msg(p).contains("cohesion c_f"), "{}", msg(p));
        }
        let mut p = params();
        p.cohesion = -1.5;
        assert!(msg(p).contains("got c_f = -1.5 Pa"), "{}", msg(p));
        let mut p = params();
        p.friction = 0.0;
        p.cohesion = 2e6;
        assert!(CohesiveLaw::new(p).is_ok());
    }
}
