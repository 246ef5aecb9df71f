//! Finite elements: shapes, quadrature, isoparametric mapping and tabulation.

mod facet;
mod quadrature;
mod shape;
mod tabulation;

pub use facet::FacetTabulation;
pub use quadrature::{gauss_legendre, QuadratureRule};
pub use shape::{Shape, MAX_NODES};
pub use tabulation::{FieldTabulation, Tabulation};

/// Errors of the element geometry. They name the cell (or facet) so that a bad mesh can
/// be found.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FeError {
    /// The isoparametric map is inverted or degenerate at a quadrature point.
    #[error(
        "cell {cell} ({shape:?}): non-positive Jacobian determinant {det:e} at quadrature point {point} \
         (inverted or degenerate element; check its node order and coordinates)"
    )]
    NonPositiveJacobian {
        /// Cell number given by the caller.
        cell: usize,
        /// Its shape.
        shape: Shape,
        /// Quadrature point index.
        point: usize,
        /// det(dx/dxi) there.
        det: f64,
    },
    /// A facet has zero surface measure (coincident nodes).
    #[error("facet {facet} ({shape:?}): zero surface measure at quadrature point {point}")]
    DegenerateFacet {
        /// Facet number given by the caller.
        facet: usize,
        /// Its shape.
        shape: Shape,
        /// Quadrature point index.
        point: usize,
    },
    /// A shape used where it does not fit (e.g. a line as a volume cell).
    #[error("{shape:?} cannot be used as {role}")]
    UnsupportedShape {
        /// The shape.
        shape: Shape,
        /// What it was asked to be.
        role: &'static str,
    },
    /// Wrong number of nodes for the shape.
    #[error("entity {entity} ({shape:?}): expected {expected} nodes, got {got}")]
    NodeCount {
        /// Cell or facet number.
        entity: usize,
        /// Its shape.
        shape: Shape,
        /// `shape.num_nodes()`.
        expected: usize,
        /// Number supplied.
        got: usize,
    },
}
