//! Constitutive parameters, validated at construction.

mod cohesive;
mod elastic;
mod fluid;
mod poroelastic;
mod thermal;

pub use cohesive::{CohesiveLaw, CohesiveParameters, DEFAULT_INITIAL_OPENING_RATIO};
pub use elastic::Elastic;
pub use fluid::{FluidAt, FluidLaw, FluidState, Table};
pub use poroelastic::{Biot, Permeability, Poroelastic, PoroelasticParameters};
pub use thermal::{isotropic_tensor, Thermal, ThermalParameters};

use crate::kernels::Tensor;

/// Checks that `t` is a finite symmetric positive definite tensor and returns its mean
/// principal value (trace / 3; trace / 2 for a plane tensor, whose third row and column are
/// zero and of which only the xy block must be positive definite). The error says why not.
fn spd_mean(t: &Tensor) -> Result<f64, String> {
    if t.iter().flatten().any(|v| !v.is_finite()) {
        return Err(format!("non-finite entry in {t:?}"));
    }
    let max = t.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()));
    for i in 0..3 {
        for j in 0..i {
            if (t[i][j] - t[j][i]).abs() > 1e-12 * max {
                return Err(format!(
                    "k[{i}][{j}] = {} differs from k[{j}][{i}] = {}",
                    t[i][j], t[j][i]
                ));
            }
        }
    }
    let plane = (0..3).all(|i| t[2][i] == 0.0 && t[i][2] == 0.0);
    // Sylvester: the leading principal minors are positive.
    let m1 = t[0][0];
    let m2 = t[0][0] * t[1][1] - t[0][1] * t[1][0];
    let m3 = m1 * (t[1][1] * t[2][2] - t[1][2] * t[2][1])
        - t[0][1] * (t[1][0] * t[2][2] - t[1][2] * t[2][0])
        + t[0][2] * (t[1][0] * t[2][1] - t[1][1] * t[2][0]);
    let minors: &[f64] = if plane { &[m1, m2] } else { &[m1, m2, m3] };
    if let Some(i) = minors.iter().position(|&m| m <= 0.0) {
        return Err(format!(
            "leading principal minor {} is {:e} (not positive) in {t:?}",
            i + 1,
            minors[i]
        ));
    }
    let n = if plane { 2.0 } else { 3.0 };
    Ok((t[0][0] + t[1][1] + t[2][2]) / n)
}

/// Invalid material parameters; the message names the quantity and the value.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MaterialError {
    /// Young's modulus not positive (or not finite).
    #[error("Young's modulus E must be positive and finite, got E = {0} Pa")]
    YoungModulus(f64),
    /// Shear modulus not positive (or not finite).
    #[error("shear modulus G must be positive and finite, got G = {0} Pa")]
    ShearModulus(f64),
    /// Poisson's ratio outside the open interval (-1, 0.5).
    #[error("Poisson's ratio nu must lie in (-1, 0.5), got nu = {0}")]
    PoissonRatio(f64),
    /// Porosity outside (0, 1).
    #[error("porosity n must lie in (0, 1), got n = {0}")]
    Porosity(f64),
    /// Biot coefficient outside (n, 1].
    #[error("Biot coefficient b must lie in (n, 1] = ({porosity}, 1] (n: porosity), got b = {b}")]
    BiotCoefficient {
        /// The coefficient given.
        b: f64,
        /// The porosity.
        porosity: f64,
    },
    /// Grain bulk modulus K_s giving b = 1 - K/K_s outside (n, 1].
    #[error(
        "grain (solid) bulk modulus K_s = {k_s} Pa gives the Biot coefficient b = 1 - K/K_s = {b} \
         outside (n, 1] = ({porosity}, 1] (drained bulk modulus K = {k} Pa): K_s must exceed \
         K/(1 - n) = {min} Pa"
    )]
    GrainModulus {
        /// K_s given (Pa).
        k_s: f64,
        /// Resulting b.
        b: f64,
        /// Drained bulk modulus (Pa).
        k: f64,
        /// Porosity.
        porosity: f64,
        /// Lower bound K/(1-n) (Pa).
        min: f64,
    },
    /// Fluid bulk modulus not positive.
    #[error("fluid bulk modulus K_w must be positive and finite, got K_w = {0} Pa")]
    FluidModulus(f64),
    /// Isotropic permeability not positive.
    #[error("permeability k must be positive and finite, got k = {0} m^2")]
    Permeability(f64),
    /// Permeability tensor not symmetric positive definite.
    #[error("permeability tensor k (m^2) must be symmetric positive definite: {0}")]
    PermeabilityTensor(String),
    /// Fluid viscosity not positive.
    #[error("fluid viscosity mu_w must be positive and finite, got mu_w = {0} Pa s")]
    Viscosity(f64),
    /// A property table (e.g. the viscosity as a function of temperature) that is not usable.
    #[error("{name} table: {reason}")]
    Table {
        /// Which property.
        name: &'static str,
        /// What is wrong with it.
        reason: String,
    },
    /// A negative or non-finite density.
    #[error("{name} must be non-negative and finite, got {value} kg/m^3")]
    Density {
        /// Which density (e.g. "solid density rho_s").
        name: &'static str,
        /// The value.
        value: f64,
    },
    /// Cohesive tensile strength not positive (or not finite).
    #[error("tensile strength sigma_t must be positive and finite, got sigma_t = {0} Pa")]
    TensileStrength(f64),
    /// Cohesive fracture energy not positive (or not finite).
    #[error("fracture energy G_f must be positive and finite, got G_f = {0} J/m^2")]
    FractureEnergy(f64),
    /// Mode II fracture energy not positive (or not finite).
    #[error("mode II fracture energy G_II must be positive and finite, got G_II = {0} J/m^2")]
    ShearFractureEnergy(f64),
    /// Mixed-mode weight negative (or not finite).
    #[error("mixed-mode weight beta must be non-negative and finite, got beta = {0}")]
    MixedModeWeight(f64),
    /// Critical opening 2 G_f / sigma_t not representable (overflow or underflow).
    #[error(
        "critical opening d_c = 2 G_f / sigma_t = {d_c} m must be positive and finite \
         (G_f = {g_f} J/m^2, sigma_t = {sigma_t} Pa)"
    )]
    CriticalOpening {
        /// 2 G_f / sigma_t (m).
        d_c: f64,
        /// Fracture energy (J/m^2).
        g_f: f64,
        /// Tensile strength (Pa).
        sigma_t: f64,
    },
    /// Initial-stiffness opening d0 outside (0, d_c).
    #[error("initial opening d0 must lie in (0, d_c) = (0, {d_c}) m, got d0 = {d0} m")]
    InitialOpening {
        /// d0 given (m).
        d0: f64,
        /// Critical opening d_c = 2 G_f / sigma_t (m).
        d_c: f64,
    },
    /// Contact penalty stiffness not positive (or not finite).
    #[error("contact penalty stiffness k_n must be positive and finite, got k_n = {0} Pa/m")]
    NormalPenalty(f64),
    /// Shear stick penalty not positive (or not finite).
    #[error("shear stick penalty k_s must be positive and finite, got k_s = {0} Pa/m")]
    ShearPenalty(f64),
    /// Friction coefficient negative (or not finite).
    #[error("friction coefficient mu_f must be non-negative and finite, got mu_f = {0}")]
    FrictionCoefficient(f64),
    /// Thermal conductivity not symmetric positive definite (or an isotropic value not
    /// positive).
    #[error(
        "thermal conductivity lambda (W/(m K)) must be positive (symmetric positive definite): {0}"
    )]
    Conductivity(String),
    /// A negative or non-finite specific heat.
    #[error("{name} must be non-negative and finite, got {value} J/(kg K)")]
    SpecificHeat {
        /// Which (e.g. "solid specific heat c_s").
        name: &'static str,
        /// The value.
        value: f64,
    },
    /// Effective heat capacity (1 - n) rho_s c_s + n rho_w c_w not positive.
    #[error(
        "the effective heat capacity (1 - n) rho_s c_s + n rho_w c_w must be positive, got {0} \
         J/(m^3 K) (give the densities and specific heats)"
    )]
    HeatCapacity(f64),
    /// A non-finite thermal expansion coefficient.
    #[error("{name} must be finite, got {value} 1/K")]
    ThermalExpansion {
        /// Which (e.g. "solid thermal expansion alpha_s").
        name: &'static str,
        /// The value.
        value: f64,
    },
    /// Cohesion of closed lips negative (or not finite).
    #[error("cohesion c_f must be non-negative and finite, got c_f = {0} Pa")]
    Cohesion(f64),
}
