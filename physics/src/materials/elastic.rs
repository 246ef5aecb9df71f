//! Linear isotropic elasticity.

use super::MaterialError;

/// Linear isotropic elastic solid (drained moduli in poroelasticity).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Elastic {
    young: f64,
    poisson: f64,
    lambda: f64,
    mu: f64,
}

impl Elastic {
    /// From Young's modulus `e` (Pa, > 0) and Poisson's ratio `nu` (in (-1, 0.5)).
    pub fn from_young_poisson(e: f64, nu: f64) -> Result<Elastic, MaterialError> {
        if !(e.is_finite() && e > 0.0) {
            return Err(MaterialError::YoungModulus(e));
        }
        if !(nu > -1.0 && nu < 0.5) {
            return Err(MaterialError::PoissonRatio(nu));
        }
        Ok(Elastic {
            young: e,
            poisson: nu,
            lambda: e * nu / ((1.0 + nu) * (1.0 - 2.0 * nu)),
            mu: e / (2.0 * (1.0 + nu)),
        })
    }

    /// From the shear modulus `g` (Pa, > 0) and Poisson's ratio `nu` (in (-1, 0.5)):
    /// E = 2 G (1 + nu).
    pub fn from_shear_poisson(g: f64, nu: f64) -> Result<Elastic, MaterialError> {
        if !(g.is_finite() && g > 0.0) {
            return Err(MaterialError::ShearModulus(g));
        }
        if !(nu > -1.0 && nu < 0.5) {
            return Err(MaterialError::PoissonRatio(nu));
        }
        Elastic::from_young_poisson(2.0 * g * (1.0 + nu), nu)
    }

    /// Young's modulus E (Pa).
    pub fn young(&self) -> f64 {
        self.young
    }
    /// Poisson's ratio nu (-).
    pub fn poisson(&self) -> f64 {
        self.poisson
    }
    /// First Lame parameter lambda = E nu / ((1+nu)(1-2nu)) (Pa).
    pub fn lambda(&self) -> f64 {
        self.lambda
    }
    /// Shear modulus mu = G = E / (2(1+nu)) (Pa).
    pub fn mu(&self) -> f64 {
        self.mu
    }
    /// Bulk modulus K = lambda + 2 mu / 3 = E / (3(1-2nu)) (Pa; 3D, also used in plane
    /// strain for the Biot coefficient b = 1 - K/K_s).
    pub fn bulk_modulus(&self) -> f64 {
        self.lambda + 2.0 * self.mu / 3.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn moduli() {
        let m = Elastic::from_young_poisson(10e9, 0.25).unwrap();
        assert!((m.lambda() - 4e9).abs() < 1.0);
        assert!((m.mu() - 4e9).abs() < 1.0);
        assert!((m.bulk_modulus() - 10e9 / 1.5).abs() < 1.0);
        assert_eq!(m.young(), 10e9);
        assert_eq!(m.poisson(), 0.25);
        assert!(Elastic::from_young_poisson(1.0, -0.99).is_ok());
        assert!(Elastic::from_young_poisson(1.0, 0.499).is_ok());
    }

    #[test]
    fn rejects_bad_values_naming_them() {
        for e in [0.0, -5.0, f64::NAN, f64::INFINITY] {
            let err = Elastic::from_young_poisson(e, 0.3).unwrap_err();
            assert!(matches!(err, MaterialError::YoungModulus(v) if v.to_bits() == e.to_bits()));
            assert!(err.to_string().contains("Young's modulus"), "{err}");
        }
        let err = Elastic::from_young_poisson(-5.0, 0.3).unwrap_err();
        assert!(err.to_string().contains("-5"), "{err}");
        for nu in [0.5, 0.7, -1.0, -2.0, f64::NAN] {
            let err = Elastic::from_young_poisson(1e9, nu).unwrap_err();
            assert!(matches!(err, MaterialError::PoissonRatio(_)));
            assert!(err.to_string().contains("Poisson's ratio"), "{err}");
        }
        let err = Elastic::from_young_poisson(1e9, 0.5).unwrap_err();
        assert!(err.to_string().contains("nu = 0.5"), "{err}");
        let err = Elastic::from_shear_poisson(-3e9, 0.2).unwrap_err();
        assert!(err.to_string().contains("got G = -3"), "{err}");
        assert!(Elastic::from_shear_poisson(3e9, 0.5).is_err());
    }

    #[test]
    fn from_shear_modulus() {
        let m = Elastic::from_shear_poisson(4e9, 0.25).unwrap();
        assert!((m.mu() - 4e9).abs() < 1e-3);
        assert!((m.young() - 10e9).abs() < 1e-3);
    }
}
