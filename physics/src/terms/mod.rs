//! PDE terms: the pointwise [`crate::kernels`] bound to materials and loads, as
//! [`crate::assembly::VolumeTerm`] / [`crate::assembly::BoundaryTerm`] for the assembly
//! loops, plus the matching post-processing.
//!
//! Default quadrature degrees are exact on straight-sided cells: elasticity
//! 2 (order - 1) (at least 1), body force `order` for constant and 2 order for
//! position-dependent densities, facet loads 2 order. Every term has
//! `with_quadrature_degree` to override.

mod body_force;
mod elasticity;
mod traction;

pub use body_force::BodyForce;
pub use elasticity::{cell_stress, Elasticity};
pub use traction::{Pressure, Traction};
