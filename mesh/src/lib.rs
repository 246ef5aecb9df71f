//! `porofrac-mesh`: gmsh meshes, topology, METIS partitions and multi-field DOF maps.
//!
//! Everything here is plain serial data, computed identically on every MPI rank
//! (replicated mesh, distributed algebra, see DESIGN.md section 5). The crate knows
//! nothing of physics, PETSc or MPI.
//!
//! Units: coordinates and lengths are in metres (m), areas in m^2, volumes in m^3.
//!
//! - [`CellKind`]: the supported Lagrange elements, in gmsh's node order.
//! - [`Mesh`]: volume cells, boundary/interface facets and physical groups, read from
//!   gmsh msh 4.1 files ([`Mesh::read_msh`]).
//! - [`gmsh`]: running the gmsh CLI on `.geo` files.
//! - [`partition`]: METIS element partition.
//! - [`crack`]: splitting facets into interface elements (copies of the displacement nodes).
//! - [`dofmap`]: per-rank contiguous multi-field DOF numbering and exact preallocation.

#![forbid(unsafe_code)]

mod cell;
pub mod crack;
pub mod dofmap;
mod error;
pub mod gmsh;
mod mesh;
mod msh;
pub mod partition;

pub use cell::CellKind;
pub use crack::{CrackFace, CrackTip, SplitReport};
pub use dofmap::{DofMap, Field, Support};
pub use error::{MeshError, Result};
pub use mesh::{Cells, Group, GroupStats, GroupTarget, Mesh, MeshStats};
pub use partition::{partition_cells, PartitionStats};
