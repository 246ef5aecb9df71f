//! Constitutive parameters, validated at construction.

mod elastic;
mod poroelastic;

pub use elastic::Elastic;
pub use poroelastic::{Biot, Permeability, Poroelastic, PoroelasticParameters};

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
    /// A negative or non-finite density.
    #[error("{name} must be non-negative and finite, got {value} kg/m^3")]
    Density {
        /// Which density (e.g. "solid density rho_s").
        name: &'static str,
        /// The value.
        value: f64,
    },
}
