//! Physics-agnostic assembly: element loops over the cells, boundary facets or interface
//! (crack) elements a rank owns, evaluating the fields at quadrature points, calling the
//! pointwise terms and adding element vectors and matrices into caller-provided sinks.
//!
//! Residual convention: `R(u) = int grad v : f1 + int v . f0 + int_Gamma v . f0_Gamma`
//! (for elasticity `int grad v : sigma(u) - int v . rho g - int_Gamma v . t`), Jacobian
//! `J = dR/du`, so a linear problem is solved by `J du = -R(u0)`.
//!
//! The caller supplies:
//! - node coordinates `&[[f64; 3]]` (m) and a [`Topology`] (kind and gmsh-ordered node
//!   list of each cell or facet), bundled with the entity numbers to loop over in a
//!   [`CellSet`] or [`FacetSet`] (or the lip node lists of an [`InterfaceSet`]);
//! - one [`Field`] per unknown field (displacement; for Biot also the pore pressure, and
//!   with heat the temperature): its number of components, its basis (the geometry's, or
//!   the P1 vertex basis) and a [`CellDofs`] giving the global DOF numbers of the field on
//!   each entity;
//! - the current state through [`DofValues`] (indexed by global DOF) and, for transient
//!   problems, a [`TimeLevel`]: the converged state at t_n (same numbering), dt and the
//!   theta weight (stationary problems pass `None`);
//! - sinks [`VectorSink`] / [`MatrixSink`] receiving `(rows, cols, values)` blocks with
//!   the DOF numbers of [`CellDofs`] unchanged (a PETSc sink calls `VecSetValues` /
//!   `MatSetValues` with `ADD_VALUES`; it may translate numbers, e.g. map a marker of
//!   constrained DOFs to PETSc's negative "ignore" index).

mod boundary;
mod driver;
mod eval;
mod interface;
mod post;
mod time;
mod volume;

pub use boundary::{
    assemble_boundary_jacobian, assemble_boundary_residual, BoundaryTerm, FacetPoint, Kink,
};
pub use interface::{
    assemble_interface_jacobian, assemble_interface_residual, visit_interface_points,
    InterfaceFields, InterfaceJacobian, InterfacePoint, InterfaceQuadrature, InterfaceResidual,
    InterfaceSet, InterfaceState, InterfaceTerm,
};
pub use post::{cell_averages, error_quadrature_degree, l2_error, radial_xy, L2Sums, PostError};
pub use time::{TimeLevel, TimeStep, TimeStepError};
pub use volume::{
    assemble_jacobian, assemble_residual, Couplings, FieldPoint, Point, PointJacobian,
    PointResidual, VolumeTerm,
};

use crate::fe::{CellKind, FeError};
use std::convert::Infallible;
use std::fmt;

/// Kinds and node lists of mesh entities (cells or facets).
pub trait Topology {
    /// Kind of entity `e`.
    fn kind(&self, e: usize) -> CellKind;
    /// Node numbers of entity `e` (indices into the coordinate array), gmsh order.
    fn nodes(&self, e: usize) -> &[usize];
}

/// Boundary (or interface) facets.
pub trait FacetTopology: Topology {
    /// A point inside the cell that facet `f` bounds (m), used to orient the normal
    /// outward. `None` keeps the facet's natural normal (see
    /// [`crate::fe::FacetTabulation`]), outward when the facet was taken from
    /// [`CellKind::facets`] of a positively oriented cell.
    fn inside_point(&self, f: usize) -> Option<[f64; 3]> {
        let _ = f;
        None
    }
}

/// Global DOF numbers of a field on an entity.
pub trait CellDofs {
    /// Fill `dofs` (length `nodes.len() * ncomp`) node-major: `dofs[a * ncomp + c]` is the
    /// DOF of component `c` at local node `a`. `nodes` are the entity's nodes carrying the
    /// field: all of them for [`Basis::Geometry`], the vertices for [`Basis::Vertices`].
    fn cell_dofs(&self, entity: usize, nodes: &[usize], ncomp: usize, dofs: &mut [usize]);
}

/// DOF `node * ncomp + c` (one global numbering interleaved by node; serial tests).
#[derive(Copy, Clone, Debug, Default)]
pub struct Interleaved;

impl CellDofs for Interleaved {
    fn cell_dofs(&self, _entity: usize, nodes: &[usize], ncomp: usize, dofs: &mut [usize]) {
        for (a, &n) in nodes.iter().enumerate() {
            for c in 0..ncomp {
                dofs[a * ncomp + c] = n * ncomp + c;
            }
        }
    }
}

/// DOF given by a function of `(node, component)`, e.g. a mesh DOF map lookup.
pub struct ByNode<F>(pub F);

impl<F: Fn(usize, usize) -> usize> CellDofs for ByNode<F> {
    fn cell_dofs(&self, _entity: usize, nodes: &[usize], ncomp: usize, dofs: &mut [usize]) {
        for (a, &n) in nodes.iter().enumerate() {
            for c in 0..ncomp {
                dofs[a * ncomp + c] = (self.0)(n, c);
            }
        }
    }
}

/// Which basis a field uses on a cell.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Basis {
    /// The geometry's own basis (P2 displacement on Tri6/Tet10, P1 on Tri3/Tet4).
    Geometry,
    /// The P1 basis on the vertices (pressure and temperature of Taylor-Hood).
    Vertices,
}

impl Basis {
    /// The field's kind on an entity of geometry kind `geometry`.
    pub fn kind_on(self, geometry: CellKind) -> CellKind {
        match self {
            Basis::Geometry => geometry,
            Basis::Vertices => geometry.linear(),
        }
    }
}

/// One unknown field: number of components, basis and DOF numbering.
#[derive(Copy, Clone)]
pub struct Field<'a> {
    /// Components (spatial dimension for displacement, 1 for scalars; at most 3).
    pub ncomp: usize,
    /// Basis on each cell.
    pub basis: Basis,
    /// DOF numbers on each entity.
    pub dofs: &'a dyn CellDofs,
}

impl<'a> Field<'a> {
    /// A vector field with `dim` components on the geometry basis (displacement).
    pub fn vector(dim: usize, dofs: &'a dyn CellDofs) -> Field<'a> {
        Field {
            ncomp: dim,
            basis: Basis::Geometry,
            dofs,
        }
    }
    /// A scalar field on the vertex basis (pressure, temperature).
    pub fn vertex_scalar(dofs: &'a dyn CellDofs) -> Field<'a> {
        Field {
            ncomp: 1,
            basis: Basis::Vertices,
            dofs,
        }
    }
}

/// The cells to assemble: coordinates, topology and the entity numbers (the rank's own
/// cells).
#[derive(Copy, Clone)]
pub struct CellSet<'a> {
    /// Node coordinates (m).
    pub coords: &'a [[f64; 3]],
    /// Cell kinds and nodes.
    pub topology: &'a dyn Topology,
    /// Cells to loop over.
    pub cells: &'a [usize],
}

/// The facets to assemble (boundary loads), like [`CellSet`].
#[derive(Copy, Clone)]
pub struct FacetSet<'a> {
    /// Node coordinates (m).
    pub coords: &'a [[f64; 3]],
    /// Facet kinds, nodes and orientation.
    pub topology: &'a dyn FacetTopology,
    /// Facets to loop over.
    pub facets: &'a [usize],
}

/// Entities of one kind with a flat node array (`nodes.len() = n * kind.n_nodes()`).
#[derive(Copy, Clone, Debug)]
pub struct UniformCells<'a> {
    /// Kind of every entity.
    pub kind: CellKind,
    /// Flat node lists.
    pub nodes: &'a [usize],
}

impl UniformCells<'_> {
    /// Number of entities.
    pub fn len(&self) -> usize {
        self.nodes.len() / self.kind.n_nodes()
    }
    /// True if there is none.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }
}

impl Topology for UniformCells<'_> {
    fn kind(&self, _e: usize) -> CellKind {
        self.kind
    }
    fn nodes(&self, e: usize) -> &[usize] {
        let n = self.kind.n_nodes();
        &self.nodes[e * n..(e + 1) * n]
    }
}

impl FacetTopology for UniformCells<'_> {}

/// Read access to the current values of DOFs.
pub trait DofValues {
    /// Value of global DOF `dof`.
    fn value(&self, dof: usize) -> f64;
    /// Values of several DOFs (override for batched access).
    fn gather(&self, dofs: &[usize], out: &mut [f64]) {
        for (o, &d) in out.iter_mut().zip(dofs) {
            *o = self.value(d);
        }
    }
}

impl DofValues for [f64] {
    fn value(&self, dof: usize) -> f64 {
        self[dof]
    }
}

impl DofValues for Vec<f64> {
    fn value(&self, dof: usize) -> f64 {
        self[dof]
    }
}

/// All DOFs zero (Jacobians of linear problems, initial residuals).
#[derive(Copy, Clone, Debug, Default)]
pub struct Zero;

impl DofValues for Zero {
    fn value(&self, _dof: usize) -> f64 {
        0.0
    }
}

/// Receives element matrices: `vals` is `rows.len() x cols.len()`, row-major, to be
/// added (PETSc `MatSetValues(..., ADD_VALUES)`).
pub trait MatrixSink {
    /// Error passed through from the backend (e.g. a PETSc error).
    type Error;
    /// Add the block.
    fn add(&mut self, rows: &[usize], cols: &[usize], vals: &[f64]) -> Result<(), Self::Error>;
}

/// Receives element vectors, to be added (PETSc `VecSetValues(..., ADD_VALUES)`).
pub trait VectorSink {
    /// Error passed through from the backend.
    type Error;
    /// Add `vals[i]` to entry `rows[i]`.
    fn add(&mut self, rows: &[usize], vals: &[f64]) -> Result<(), Self::Error>;
}

impl VectorSink for [f64] {
    type Error = Infallible;
    fn add(&mut self, rows: &[usize], vals: &[f64]) -> Result<(), Infallible> {
        for (&r, &v) in rows.iter().zip(vals) {
            self[r] += v;
        }
        Ok(())
    }
}

impl VectorSink for Vec<f64> {
    type Error = Infallible;
    fn add(&mut self, rows: &[usize], vals: &[f64]) -> Result<(), Infallible> {
        self.as_mut_slice().add(rows, vals)
    }
}

/// Dense row-major matrix sink (tests, element matrices).
#[derive(Clone, Debug, PartialEq)]
pub struct DenseMatrix {
    /// Rows.
    pub nrows: usize,
    /// Columns.
    pub ncols: usize,
    /// Entries, row-major.
    pub data: Vec<f64>,
}

impl DenseMatrix {
    /// Zero matrix.
    pub fn zeros(nrows: usize, ncols: usize) -> DenseMatrix {
        DenseMatrix {
            nrows,
            ncols,
            data: vec![0.0; nrows * ncols],
        }
    }
    /// Entry (i, j).
    pub fn get(&self, i: usize, j: usize) -> f64 {
        self.data[i * self.ncols + j]
    }
}

impl MatrixSink for DenseMatrix {
    type Error = Infallible;
    fn add(&mut self, rows: &[usize], cols: &[usize], vals: &[f64]) -> Result<(), Infallible> {
        for (i, &r) in rows.iter().enumerate() {
            for (j, &c) in cols.iter().enumerate() {
                self.data[r * self.ncols + c] += vals[i * cols.len() + j];
            }
        }
        Ok(())
    }
}

/// Coordinate-format (row, col, value) sink; duplicates are to be summed.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Triplets(pub Vec<(usize, usize, f64)>);

impl MatrixSink for Triplets {
    type Error = Infallible;
    fn add(&mut self, rows: &[usize], cols: &[usize], vals: &[f64]) -> Result<(), Infallible> {
        for (i, &r) in rows.iter().enumerate() {
            for (j, &c) in cols.iter().enumerate() {
                self.0.push((r, c, vals[i * cols.len() + j]));
            }
        }
        Ok(())
    }
}

/// Failure of an assembly loop.
#[derive(Debug)]
pub enum AssemblyError<E> {
    /// Bad element geometry (names the cell or facet).
    Fe(FeError),
    /// The sink failed.
    Sink(E),
    /// Inconsistent set-up (e.g. a term refers to a field that was not given).
    Setup(String),
}

impl<E> From<FeError> for AssemblyError<E> {
    fn from(e: FeError) -> Self {
        AssemblyError::Fe(e)
    }
}

impl<E: fmt::Display> fmt::Display for AssemblyError<E> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            AssemblyError::Fe(e) => write!(f, "{e}"),
            AssemblyError::Sink(e) => write!(f, "adding to the matrix or vector failed: {e}"),
            AssemblyError::Setup(s) => write!(f, "assembly set-up: {s}"),
        }
    }
}

impl<E: std::error::Error + 'static> std::error::Error for AssemblyError<E> {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            AssemblyError::Fe(e) => Some(e),
            AssemblyError::Sink(e) => Some(e),
            AssemblyError::Setup(_) => None,
        }
    }
}

fn check_fields<E>(fields: &[Field<'_>]) -> Result<(), AssemblyError<E>> {
    for (i, f) in fields.iter().enumerate() {
        if f.ncomp == 0 || f.ncomp > 3 {
            return Err(AssemblyError::Setup(format!(
                "field {i} has {} components (1 to 3 supported)",
                f.ncomp
            )));
        }
    }
    Ok(())
}
