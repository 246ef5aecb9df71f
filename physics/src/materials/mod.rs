//! Constitutive parameters, validated at construction.

mod elastic;

pub use elastic::Elastic;

/// Invalid material parameters; the message names the quantity and the value.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MaterialError {
    /// Young's modulus not positive (or not finite).
    #[error("Young's modulus E must be positive and finite, got E = {0} Pa")]
    YoungModulus(f64),
    /// Poisson's ratio outside the open interval (-1, 0.5).
    #[error("Poisson's ratio nu must lie in (-1, 0.5), got nu = {0}")]
    PoissonRatio(f64),
}
