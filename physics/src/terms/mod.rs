//! PDE terms: the pointwise [`crate::kernels`] bound to materials and loads, as
//! [`crate::assembly::VolumeTerm`] / [`crate::assembly::BoundaryTerm`] for the assembly
//! loops, plus the matching post-processing.
//!
//! Default quadrature degrees are exact on straight-sided cells: elasticity
//! 2 (order - 1) (at least 1), body force `order` for constant and 2 order for
//! position-dependent densities, facet loads 2 order. Every term has
//! `with_quadrature_degree` to override, and `on_field` to choose its displacement field.

mod body_force;
mod elasticity;
mod traction;

pub use body_force::BodyForce;
pub use elasticity::{cell_stress, Elasticity};
pub use traction::{Pressure, Traction};

/// What every term is told besides its physics: the displacement field it tests (and, for
/// Jacobians, depends on) and an optional quadrature degree override.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
struct TermSetup {
    field: usize,
    degree: Option<usize>,
}

impl TermSetup {
    /// The quadrature degree: the override if any, else `default`.
    fn degree(&self, default: usize) -> usize {
        self.degree.unwrap_or(default)
    }
}

/// The builder methods of the terms, each of which has a member `setup: TermSetup`.
macro_rules! setup_builders {
    ($($term:ident),+) => {$(
        impl<F> $term<F> {
            /// Use field `field` as the displacement (the term's test field).
            pub fn on_field(mut self, field: usize) -> Self {
                self.setup.field = field;
                self
            }
            /// Override the quadrature degree.
            pub fn with_quadrature_degree(mut self, degree: usize) -> Self {
                self.setup.degree = Some(degree);
                self
            }
        }
    )+};
}

setup_builders!(BodyForce, Elasticity, Pressure, Traction);
