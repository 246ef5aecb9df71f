//! Finite elements: shape functions, quadrature, isoparametric mapping and tabulation on
//! the cell kinds of `porofrac-mesh` ([`CellKind`]: gmsh node order, edges, facets).

mod facet;
mod locate;
mod quadrature;
mod shape;
mod tabulation;

pub use facet::FacetTabulation;
pub use locate::{locate_point, LocatedPoint};
pub use porofrac_mesh::CellKind;
pub use quadrature::{gauss_legendre, QuadratureRule};
pub use shape::{reference_nodes, shape_gradients, shape_values, MAX_NODES};
pub use tabulation::{FieldTabulation, Tabulation};

/// Errors of the element geometry. They name the cell (or facet) so that a bad mesh can
/// be found.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FeError {
    /// The isoparametric map is inverted or degenerate at a quadrature point.
    #[error(
        "cell {cell} ({kind:?}): non-positive Jacobian determinant {det:e} at quadrature point {point} \
         (inverted or degenerate element; check its node order and coordinates)"
    )]
    NonPositiveJacobian {
        /// Cell number given by the caller.
        cell: usize,
        /// Its kind.
        kind: CellKind,
        /// Quadrature point index.
        point: usize,
        /// det(dx/dxi) there.
        det: f64,
    },
    /// A facet has zero surface measure (coincident nodes).
    #[error("facet {facet} ({kind:?}): zero surface measure at quadrature point {point}")]
    DegenerateFacet {
        /// Facet number given by the caller.
        facet: usize,
        /// Its kind.
        kind: CellKind,
        /// Quadrature point index.
        point: usize,
    },
    /// A kind used where it does not fit (e.g. a line as a volume cell).
    #[error("{kind:?} cannot be used as {role}")]
    UnsupportedKind {
        /// The kind.
        kind: CellKind,
        /// What it was asked to be.
        role: &'static str,
    },
    /// Wrong number of nodes for the kind.
    #[error("entity {entity} ({kind:?}): expected {expected} nodes, got {got}")]
    NodeCount {
        /// Cell or facet number.
        entity: usize,
        /// Its kind.
        kind: CellKind,
        /// `kind.n_nodes()`.
        expected: usize,
        /// Number supplied.
        got: usize,
    },
}

impl FeError {
    /// `Err(NodeCount)` unless `got` is the number of nodes of `kind`.
    pub(crate) fn check_node_count(entity: usize, kind: CellKind, got: usize) -> Result<(), Self> {
        if got == kind.n_nodes() {
            Ok(())
        } else {
            Err(FeError::NodeCount {
                entity,
                kind,
                expected: kind.n_nodes(),
                got,
            })
        }
    }
}
