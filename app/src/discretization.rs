//! From a case's `[mesh]` to the distributed discretisation every rank shares: the replicated mesh,
//! the METIS cell partition and the DOF map (DESIGN.md s.5).

use crate::parallel::{agree, Fatal};
use mpi::topology::SimpleCommunicator;
use mpi::traits::*;
use petsc::{Matrix, Petsc, Vector};
use porofrac_mesh::{gmsh, partition_cells, CellKind, DofMap, Field, Mesh};
use porofrac_physics::assembly::{FacetTopology, Topology};
use std::path::Path;

/// The replicated mesh, its partition and the DOF map, identical on every rank.
pub struct Discretization {
    /// The whole mesh (every rank holds all of it).
    pub mesh: Mesh,
    /// Owning rank of each cell.
    pub cell_part: Vec<usize>,
    /// Global DOF numbering of the fields.
    pub dofs: DofMap,
    /// This rank.
    pub rank: usize,
    /// Number of ranks.
    pub nranks: usize,
}

impl Discretization {
    /// Partitions `mesh` over the ranks of `world` and numbers the DOFs of `fields`.
    pub fn new(world: &SimpleCommunicator, mesh: Mesh, fields: Vec<Field>) -> Result<Self, Fatal> {
        let nranks = world.size() as usize;
        let cell_part = agree(world, partition_cells(&mesh, nranks).map_err(Fatal::input))?;
        Ok(Discretization::with_partition(
            world, mesh, cell_part, fields,
        ))
    }

    /// Numbers the DOFs of `fields` on `mesh` with a given cell partition (a mesh whose cracks
    /// grew keeps the partition of its cells).
    pub fn with_partition(
        world: &SimpleCommunicator,
        mesh: Mesh,
        cell_part: Vec<usize>,
        fields: Vec<Field>,
    ) -> Self {
        let nranks = world.size() as usize;
        let dofs = DofMap::new(&mesh, &cell_part, nranks, fields);
        Discretization {
            mesh,
            cell_part,
            dofs,
            rank: world.rank() as usize,
            nranks,
        }
    }

    /// Indices of the cells this rank assembles.
    pub fn owned_cells(&self) -> Vec<usize> {
        (0..self.mesh.cells.len())
            .filter(|&c| self.cell_part[c] == self.rank)
            .collect()
    }

    /// Whether this rank assembles facet `f` (it owns the cell the facet belongs to).
    pub fn owns_facet(&self, f: usize) -> bool {
        self.cell_part[self.mesh.facet_cell[f]] == self.rank
    }

    /// The DOFs of this rank's ghost entries: DOFs it does not own that its cells touch.
    pub fn ghosts(&self) -> Vec<usize> {
        self.dofs.ghost_dofs(&self.mesh, &self.cell_part, self.rank)
    }

    /// The system matrix (MATAIJ) with exact preallocation over the DOF map, block size `bs`.
    pub fn matrix(&self, petsc: &Petsc, bs: usize) -> petsc::Result<Matrix> {
        let (n_local, n_global) = (self.dofs.owned_range(self.rank).len(), self.dofs.n_global());
        let (d_nnz, o_nnz) = self.dofs.preallocation(&self.mesh, self.rank);
        Matrix::new_aij(
            petsc, n_local, n_local, n_global, n_global, bs, &d_nnz, &o_nnz,
        )
    }

    /// A vector over the DOF map with the ghost entries `ghosts` (see [`Discretization::ghosts`]).
    pub fn ghosted_vector(&self, petsc: &Petsc, ghosts: &[usize]) -> petsc::Result<Vector> {
        let n_local = self.dofs.owned_range(self.rank).len();
        Vector::new_ghost(petsc, n_local, self.dofs.n_global(), ghosts)
    }

    /// Coordinates of the owned nodes of the vector field `field`, block size dim, laid out as
    /// that field's rows (its block of each rank's DOFs): what MatNullSpaceCreateRigidBody needs
    /// for the rigid-body modes of the displacement matrix, or of its split when there are
    /// several fields.
    pub fn rigid_body_coordinates(&self, petsc: &Petsc, field: usize) -> petsc::Result<Vector> {
        let owned = self.dofs.field_owned_range(field, self.rank);
        let n_global = (0..self.nranks)
            .map(|r| self.dofs.field_owned_range(field, r).len())
            .sum();
        let mut v = Vector::new_mpi(petsc, owned.len(), n_global)?;
        v.set_block_size(self.mesh.dim)?;
        v.with_array_mut(|c| {
            for &n in self.dofs.owned_nodes(self.rank) {
                for (k, &xk) in self.mesh.coords[n].iter().take(self.mesh.dim).enumerate() {
                    if let Some(dof) = self.dofs.dof(field, n, k) {
                        c[dof - owned.start] = xk;
                    }
                }
            }
        })?;
        Ok(v)
    }
}

/// The mesh's cells or facets seen through the physics crate's [`Topology`].
pub struct MeshEntities<'a> {
    mesh: &'a Mesh,
    kind: CellKind,
    facets: bool,
}

impl<'a> MeshEntities<'a> {
    /// The volume cells.
    pub fn cells(mesh: &'a Mesh) -> Self {
        MeshEntities {
            mesh,
            kind: mesh.cells.kind,
            facets: false,
        }
    }
    /// The facets the mesh file carries (boundary groups).
    pub fn facets(mesh: &'a Mesh) -> Self {
        MeshEntities {
            mesh,
            kind: mesh.facets.kind,
            facets: true,
        }
    }
}

impl Topology for MeshEntities<'_> {
    fn kind(&self, _e: usize) -> CellKind {
        self.kind
    }
    fn nodes(&self, e: usize) -> &[usize] {
        if self.facets {
            self.mesh.facets.nodes(e)
        } else {
            self.mesh.cells.nodes(e)
        }
    }
}

impl FacetTopology for MeshEntities<'_> {
    /// The centroid of the cell the facet bounds: pressure and traction normals point out of it.
    fn inside_point(&self, f: usize) -> Option<[f64; 3]> {
        let vertices = self.mesh.cells.vertices(self.mesh.facet_cell[f]);
        let mut c = [0.0; 3];
        for &n in vertices {
            for (cd, xd) in c.iter_mut().zip(self.mesh.coords[n]) {
                *cd += xd / vertices.len() as f64;
            }
        }
        Some(c)
    }
}

/// Loads the mesh a case names: a `.geo` is meshed by gmsh on rank 0 into `<out>/<name>.msh`,
/// a `.msh` is read as is; every rank then reads the same file. Collective.
pub fn load_mesh(
    world: &SimpleCommunicator,
    file: &Path,
    order: usize,
    size_factor: f64,
    parameters: &[(String, f64)],
    out_dir: &Path,
    name: &str,
) -> Result<Mesh, Fatal> {
    let is_geo = file.extension().is_some_and(|e| e == "geo");
    let msh = if is_geo {
        out_dir.join(format!("{name}.msh"))
    } else {
        file.to_path_buf()
    };
    if is_geo {
        let meshed = if world.rank() == 0 {
            gmsh::mesh_geo(file, &msh, order, size_factor, parameters).map_err(Fatal::input)
        } else {
            Ok(())
        };
        agree(world, meshed)?;
    }
    agree(world, Mesh::read_msh(&msh).map_err(Fatal::input))
}
