//! Linear isotropic poroelasticity (Biot), DESIGN.md section 3: drained skeleton, Biot
//! coefficient, fluid and grain compressibility, porosity, permeability, fluid viscosity
//! and densities, with the derived moduli and coefficients the run log reports.

use super::{Elastic, MaterialError};
use crate::kernels::Tensor;
use std::fmt::Write as _;

/// How the Biot coefficient is given.
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum Biot {
    /// The coefficient b (-), in (n, 1].
    Coefficient(f64),
    /// The grain (solid constituent) bulk modulus K_s (Pa): b = 1 - K/K_s.
    GrainModulus(f64),
}

/// Intrinsic permeability (m^2).
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum Permeability {
    /// k I.
    Isotropic(f64),
    /// A symmetric positive definite tensor. A tensor whose third row and column are zero
    /// is a plane (2D) tensor: only its xy block must be positive definite.
    Tensor(Tensor),
}

/// Input of [`Poroelastic::new`], in SI units.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct PoroelasticParameters {
    /// Drained skeleton: [`Elastic::from_young_poisson`] or
    /// [`Elastic::from_shear_poisson`].
    pub drained: Elastic,
    /// Biot coefficient b or grain modulus K_s.
    pub biot: Biot,
    /// Fluid bulk modulus K_w (Pa).
    pub fluid_modulus: f64,
    /// Porosity n (-), in (0, 1).
    pub porosity: f64,
    /// Intrinsic permeability k (m^2).
    pub permeability: Permeability,
    /// Fluid dynamic viscosity mu_w (Pa s).
    pub viscosity: f64,
    /// Density of the solid grains rho_s (kg/m^3).
    pub solid_density: f64,
    /// Fluid density rho_w (kg/m^3).
    pub fluid_density: f64,
}

/// A validated poroelastic material and its derived quantities. Plane strain in 2D: the
/// moduli are the 3D ones (K = lambda + 2 G / 3, constrained modulus K + 4 G / 3).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Poroelastic {
    params: PoroelasticParameters,
    b: f64,
    /// K_s (Pa); infinite for b = 1.
    k_s: f64,
    /// 1/M (1/Pa).
    inv_m: f64,
    /// k as a tensor (m^2).
    k: Tensor,
    /// k / mu_w (m^2 / (Pa s)).
    mobility: Tensor,
    /// Scalar permeability for c_v (m^2).
    k_scalar: f64,
}

fn positive(v: f64) -> bool {
    v.is_finite() && v > 0.0
}

/// The tensor k, its scalar measure (mean principal value) and validation.
fn permeability_tensor(p: Permeability) -> Result<(Tensor, f64), MaterialError> {
    match p {
        Permeability::Isotropic(k) => {
            if !positive(k) {
                return Err(MaterialError::Permeability(k));
            }
            Ok(([[k, 0.0, 0.0], [0.0, k, 0.0], [0.0, 0.0, k]], k))
        }
        Permeability::Tensor(t) => {
            let mean = super::spd_mean(&t).map_err(MaterialError::PermeabilityTensor)?;
            Ok((t, mean))
        }
    }
}

impl Poroelastic {
    /// Validate `p` and derive M, K_u, ... Errors name the quantity and its value:
    /// permeability <= 0 (or a tensor not symmetric positive definite), b outside
    /// (n, 1] (or a K_s giving such a b), K_w <= 0, n outside (0, 1), mu_w <= 0, a
    /// density <= 0.
    pub fn new(p: PoroelasticParameters) -> Result<Poroelastic, MaterialError> {
        let n = p.porosity;
        if !(n > 0.0 && n < 1.0) {
            return Err(MaterialError::Porosity(n));
        }
        let k_dr = p.drained.bulk_modulus();
        let (b, k_s) = match p.biot {
            Biot::Coefficient(b) => {
                if !(b > n && b <= 1.0) {
                    return Err(MaterialError::BiotCoefficient { b, porosity: n });
                }
                (
                    b,
                    if b == 1.0 {
                        f64::INFINITY
                    } else {
                        k_dr / (1.0 - b)
                    },
                )
            }
            Biot::GrainModulus(k_s) => {
                let b = 1.0 - k_dr / k_s;
                if !(k_s > 0.0 && b > n && b <= 1.0) {
                    return Err(MaterialError::GrainModulus {
                        k_s,
                        b,
                        k: k_dr,
                        porosity: n,
                        min: k_dr / (1.0 - n),
                    });
                }
                (b, k_s)
            }
        };
        if !positive(p.fluid_modulus) {
            return Err(MaterialError::FluidModulus(p.fluid_modulus));
        }
        let (k, k_scalar) = permeability_tensor(p.permeability)?;
        if !positive(p.viscosity) {
            return Err(MaterialError::Viscosity(p.viscosity));
        }
        for (name, value) in [
            ("solid density rho_s", p.solid_density),
            ("fluid density rho_w", p.fluid_density),
        ] {
            // Zero is allowed: densities matter only under gravity.
            if !(value.is_finite() && value >= 0.0) {
                return Err(MaterialError::Density { name, value });
            }
        }
        // (b - n)/K_s, written (b - n)(1 - b)/K so that b = 1 (K_s infinite) is exact.
        let inv_m = (b - n) * (1.0 - b) / k_dr + n / p.fluid_modulus;
        let mut mobility = k;
        for row in mobility.iter_mut() {
            for v in row.iter_mut() {
                *v /= p.viscosity;
            }
        }
        Ok(Poroelastic {
            params: p,
            b,
            k_s,
            inv_m,
            k,
            mobility,
            k_scalar,
        })
    }

    /// The parameters it was built from.
    pub fn parameters(&self) -> &PoroelasticParameters {
        &self.params
    }
    /// The drained skeleton (for [`crate::terms::Elasticity`]: effective stress C : eps).
    pub fn drained(&self) -> Elastic {
        self.params.drained
    }
    /// Biot coefficient b (-).
    pub fn biot(&self) -> f64 {
        self.b
    }
    /// Grain bulk modulus K_s = K / (1 - b) (Pa; infinite for b = 1).
    pub fn grain_modulus(&self) -> f64 {
        self.k_s
    }
    /// Fluid bulk modulus K_w (Pa).
    pub fn fluid_modulus(&self) -> f64 {
        self.params.fluid_modulus
    }
    /// Porosity n (-).
    pub fn porosity(&self) -> f64 {
        self.params.porosity
    }
    /// Permeability tensor k (m^2).
    pub fn permeability(&self) -> &Tensor {
        &self.k
    }
    /// Scalar permeability (m^2): k if isotropic, else the mean principal value (trace / 3,
    /// or trace / 2 for a plane tensor). Used by [`Poroelastic::consolidation_coefficient`].
    pub fn scalar_permeability(&self) -> f64 {
        self.k_scalar
    }
    /// Fluid viscosity mu_w (Pa s).
    pub fn viscosity(&self) -> f64 {
        self.params.viscosity
    }
    /// Mobility tensor k / mu_w (m^2 / (Pa s)).
    pub fn mobility(&self) -> &Tensor {
        &self.mobility
    }
    /// Solid grain density rho_s (kg/m^3).
    pub fn solid_density(&self) -> f64 {
        self.params.solid_density
    }
    /// Fluid density rho_w (kg/m^3).
    pub fn fluid_density(&self) -> f64 {
        self.params.fluid_density
    }
    /// Saturated bulk density rho = (1 - n) rho_s + n rho_w (kg/m^3), for the body force.
    pub fn bulk_density(&self) -> f64 {
        let n = self.params.porosity;
        (1.0 - n) * self.params.solid_density + n * self.params.fluid_density
    }
    /// Storage coefficient 1/M = (b - n)/K_s + n/K_w (1/Pa).
    pub fn inverse_biot_modulus(&self) -> f64 {
        self.inv_m
    }
    /// Biot modulus M (Pa).
    pub fn biot_modulus(&self) -> f64 {
        1.0 / self.inv_m
    }
    /// Drained bulk modulus K (Pa).
    pub fn drained_bulk_modulus(&self) -> f64 {
        self.params.drained.bulk_modulus()
    }
    /// Shear modulus G (Pa).
    pub fn shear_modulus(&self) -> f64 {
        self.params.drained.mu()
    }
    /// Drained constrained (oedometric) modulus K + 4 G / 3 (Pa).
    pub fn constrained_modulus(&self) -> f64 {
        self.drained_bulk_modulus() + 4.0 * self.shear_modulus() / 3.0
    }
    /// Undrained bulk modulus K_u = K + b^2 M (Pa).
    pub fn undrained_bulk_modulus(&self) -> f64 {
        self.drained_bulk_modulus() + self.b * self.b * self.biot_modulus()
    }
    /// Undrained Poisson's ratio nu_u = (3 K_u - 2 G) / (2 (3 K_u + G)) (-).
    pub fn undrained_poisson(&self) -> f64 {
        let (ku, g) = (self.undrained_bulk_modulus(), self.shear_modulus());
        (3.0 * ku - 2.0 * g) / (2.0 * (3.0 * ku + g))
    }
    /// Skempton's coefficient B = b M / K_u (-): undrained pressure per unit mean total
    /// compressive stress.
    pub fn skempton(&self) -> f64 {
        self.b * self.biot_modulus() / self.undrained_bulk_modulus()
    }
    /// Undrained pressure per unit vertical load under uniaxial strain (-):
    /// p0 / sigma0 = b M / (K + 4G/3 + b^2 M) (Terzaghi's initial value, VERIFICATION.md).
    pub fn loading_efficiency_1d(&self) -> f64 {
        let m = self.biot_modulus();
        self.b * m / (self.constrained_modulus() + self.b * self.b * m)
    }
    /// One-dimensional consolidation coefficient (m^2/s), VERIFICATION.md:
    /// c_v = (k/mu_w) M (K + 4G/3) / (K + 4G/3 + b^2 M), with
    /// [`Poroelastic::scalar_permeability`]. (It equals Mandel's c.)
    pub fn consolidation_coefficient(&self) -> f64 {
        self.c_v(self.k_scalar)
    }
    /// c_v (m^2/s) for flow along the unit vector `n`, with permeability n . k . n.
    pub fn consolidation_coefficient_along(&self, n: [f64; 3]) -> f64 {
        let mut knn = 0.0;
        for i in 0..3 {
            for j in 0..3 {
                knn += n[i] * self.k[i][j] * n[j];
            }
        }
        self.c_v(knn)
    }
    fn c_v(&self, k: f64) -> f64 {
        let (m, kc) = (self.biot_modulus(), self.constrained_modulus());
        k / self.params.viscosity * m * kc / (kc + self.b * self.b * m)
    }

    /// The parameters and derived quantities with units, one per line, for the run log.
    pub fn describe(&self) -> String {
        let p = &self.params;
        let e = &p.drained;
        let mut s = String::new();
        let mut line = |l: String| {
            s.push_str(&l);
            s.push('\n');
        };
        line(format!(
            "drained: E = {:.4e} Pa, nu = {:.4}, G = {:.4e} Pa, K = {:.4e} Pa, K + 4G/3 = {:.4e} Pa",
            e.young(),
            e.poisson(),
            self.shear_modulus(),
            self.drained_bulk_modulus(),
            self.constrained_modulus()
        ));
        line(format!(
            "Biot coefficient b = {:.4}, grain modulus K_s = {:.4e} Pa, fluid modulus K_w = {:.4e} Pa, porosity n = {:.4}",
            self.b, self.k_s, p.fluid_modulus, p.porosity
        ));
        let k = match p.permeability {
            Permeability::Isotropic(k) => format!("k = {k:.4e} m^2 (isotropic)"),
            Permeability::Tensor(t) => {
                let mut k = String::from("k = [");
                for (i, row) in t.iter().enumerate() {
                    let sep = if i == 0 { "" } else { "; " };
                    let _ = write!(k, "{sep}{:.3e} {:.3e} {:.3e}", row[0], row[1], row[2]);
                }
                let _ = write!(k, "] m^2 (mean {:.4e} m^2)", self.k_scalar);
                k
            }
        };
        line(format!(
            "permeability {k}, viscosity mu_w = {:.4e} Pa s, mobility k/mu_w = {:.4e} m^2/(Pa s)",
            p.viscosity,
            self.k_scalar / p.viscosity
        ));
        line(format!(
            "densities: rho_s = {:.1} kg/m^3, rho_w = {:.1} kg/m^3, bulk rho = {:.1} kg/m^3",
            p.solid_density,
            p.fluid_density,
            self.bulk_density()
        ));
        line(format!(
            "derived: M = {:.4e} Pa (1/M = {:.4e} 1/Pa), K_u = {:.4e} Pa, nu_u = {:.4}, Skempton B = {:.4}, \
             1D p0/sigma0 = {:.4}, c_v = {:.4e} m^2/s",
            self.biot_modulus(),
            self.inv_m,
            self.undrained_bulk_modulus(),
            self.undrained_poisson(),
            self.skempton(),
            self.loading_efficiency_1d(),
            self.consolidation_coefficient()
        ));
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params() -> PoroelasticParameters {
        PoroelasticParameters {
            drained: Elastic::from_young_poisson(10e9, 0.25).unwrap(),
            biot: Biot::Coefficient(0.8),
            fluid_modulus: 2.2e9,
            porosity: 0.2,
            permeability: Permeability::Isotropic(1e-15),
            viscosity: 1e-3,
            solid_density: 2650.0,
            fluid_density: 1000.0,
        }
    }

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs()
    }

    #[test]
    fn derived_quantities() {
        let m = Poroelastic::new(params()).unwrap();
        // K = E/(3(1-2nu)) = 6.667e9, G = 4e9, K_s = K/(1-b) = 3.333e10.
        let k = 10e9 / 1.5;
        assert!(rel(m.drained_bulk_modulus(), k) < 1e-14);
        assert!(rel(m.grain_modulus(), k / 0.2) < 1e-14);
        // 1/M = (b-n)/K_s + n/K_w.
        let inv_m = 0.6 / (k / 0.2) + 0.2 / 2.2e9;
        assert!(rel(m.inverse_biot_modulus(), inv_m) < 1e-14);
        let mm = 1.0 / inv_m;
        let ku = k + 0.64 * mm;
        assert!(rel(m.undrained_bulk_modulus(), ku) < 1e-14);
        assert!(rel(m.skempton(), 0.8 * mm / ku) < 1e-14);
        // nu_u also from (3 nu + b B (1 - 2 nu)) / (3 - b B (1 - 2 nu)) (Cheng 2016 eq. 3.71).
        let bb = 0.8 * m.skempton();
        let nu_u = (3.0 * 0.25 + bb * 0.5) / (3.0 - bb * 0.5);
        assert!(rel(m.undrained_poisson(), nu_u) < 1e-13);
        // c_v and Mandel's c of VERIFICATION.md agree.
        let (g, nu, b) = (4e9, 0.25, m.skempton());
        let mobility = 1e-15 / 1e-3;
        let c_mandel = 2.0 * mobility * b * b * g * (1.0 - nu) * (1.0 + nu_u).powi(2)
            / (9.0 * (1.0 - nu_u) * (nu_u - nu));
        assert!(rel(m.consolidation_coefficient(), c_mandel) < 1e-12);
        let kc = k + 4.0 * g / 3.0;
        assert!(rel(m.loading_efficiency_1d(), 0.8 * mm / (kc + 0.64 * mm)) < 1e-14);
        assert!(rel(m.bulk_density(), 0.8 * 2650.0 + 200.0) < 1e-14);
        assert!(rel(m.mobility()[1][1], mobility) < 1e-14);
        assert_eq!(m.mobility()[0][1], 0.0);
        // The same material from K_s.
        let mut p = params();
        p.biot = Biot::GrainModulus(k / 0.2);
        let m2 = Poroelastic::new(p).unwrap();
        assert!(rel(m2.biot(), 0.8) < 1e-14);
        assert!(rel(m2.biot_modulus(), mm) < 1e-12);
        // b = 1: incompressible grains, 1/M = n/K_w.
        let mut p = params();
        p.biot = Biot::Coefficient(1.0);
        let m3 = Poroelastic::new(p).unwrap();
        assert!(m3.grain_modulus().is_infinite());
        assert!(rel(m3.inverse_biot_modulus(), 0.2 / 2.2e9) < 1e-14);
        let d = m.describe();
        for key in [
            "M = ",
            "K_u = ",
            "nu_u = ",
            "Skempton B = ",
            "c_v = ",
            "m^2/s",
            "Pa s",
        ] {
            assert!(d.contains(key), "{key} missing in\n{d}");
        }
    }

    #[test]
    fn anisotropic_permeability() {
        let mut p = params();
        let t = [[2e-15, 5e-16, 0.0], [5e-16, 1e-15, 0.0], [0.0, 0.0, 3e-15]];
        p.permeability = Permeability::Tensor(t);
        let m = Poroelastic::new(p).unwrap();
        assert!(rel(m.scalar_permeability(), 2e-15) < 1e-14);
        let iso = Poroelastic::new(params()).unwrap();
        // c_v is linear in k: along x, k_xx = 2e-15.
        let cx = m.consolidation_coefficient_along([1.0, 0.0, 0.0]);
        assert!(rel(cx, 2.0 * iso.consolidation_coefficient()) < 1e-14);
        assert!(m.describe().contains("mean 2.0000e-15"));
        // A plane tensor: only the xy block matters; mean over 2 principal values.
        let mut p = params();
        p.permeability = Permeability::Tensor([[2e-15, 0.0, 0.0], [0.0, 1e-15, 0.0], [0.0; 3]]);
        assert!(rel(Poroelastic::new(p).unwrap().scalar_permeability(), 1.5e-15) < 1e-14);
    }

    #[test]
    fn rejects_bad_values_naming_them() {
        let msg = |p: PoroelasticParameters| Poroelastic::new(p).unwrap_err().to_string();
        let mut p = params();
        p.permeability = Permeability::Isotropic(0.0);
        assert!(
            msg(p).contains("permeability k must be positive"),
            "{}",
            msg(p)
        );
        p.permeability = Permeability::Isotropic(-1e-12);
        assert!(msg(p).contains("-0.000000000001 m^2"), "{}", msg(p));
        p.permeability =
            Permeability::Tensor([[1e-15, 2e-15, 0.0], [2e-15, 1e-15, 0.0], [0.0, 0.0, 1e-15]]);
        assert!(
            msg(p).contains("positive definite") && msg(p).contains("minor 2"),
            "{}",
            msg(p)
        );
        p.permeability =
            Permeability::Tensor([[1e-15, 2e-16, 0.0], [1e-16, 1e-15, 0.0], [0.0, 0.0, 1e-15]]);
        assert!(msg(p).contains("differs"), "{}", msg(p));
        for b in [0.1, 0.2, 1.01, f64::NAN] {
            let mut p = params();
            p.biot = Biot::Coefficient(b);
            let m = msg(p);
            assert!(
                m.contains("Biot coefficient b must lie in (n, 1] = (0.2, 1]"),
                "{m}"
            );
        }
        let mut p = params();
        p.biot = Biot::GrainModulus(7e9); // b = 0.048 < n
        let m = msg(p);
        assert!(
            m.contains("K_s = 7000000000 Pa") && m.contains("must exceed"),
            "{m}"
        );
        p.biot = Biot::GrainModulus(-1.0);
        assert!(msg(p).contains("grain"), "{}", msg(p));
        for kw in [0.0, -2.2e9, f64::INFINITY] {
            let mut p = params();
            p.fluid_modulus = kw;
            assert!(msg(p).contains("fluid bulk modulus K_w"), "{}", msg(p));
        }
        for n in [0.0, 1.0, -0.1, 1.5] {
            let mut p = params();
            p.porosity = n;
            assert!(msg(p).contains(&format!("porosity n must lie in (0, 1), got n = {n}")));
        }
        for mu in [0.0, -1e-3] {
            let mut p = params();
            p.viscosity = mu;
            assert!(msg(p).contains("viscosity mu_w"), "{}", msg(p));
        }
        let mut p = params();
        p.fluid_density = -1.0;
        assert!(
            msg(p).contains("fluid density rho_w must be non-negative"),
            "{}",
            msg(p)
        );
        let mut p = params();
        p.solid_density = f64::NAN;
        assert!(msg(p).contains("solid density rho_s"), "{}", msg(p));
        let mut p = params();
        p.solid_density = 0.0;
        p.fluid_density = 0.0;
        assert!(
            Poroelastic::new(p).is_ok(),
            "zero densities are valid without gravity"
        );
    }
}
