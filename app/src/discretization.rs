//! From a case's `[mesh]` to the distributed discretisation every rank shares: the replicated mesh,
//! the METIS cell partition and the DOF map (DESIGN.md s.5).

use crate::parallel::{agree, Fatal};
use mpi::topology::SimpleCommunicator;
use mpi::traits::*;
use porofrac_mesh::{gmsh, partition_cells, DofMap, Field, Mesh};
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
        let dofs = DofMap::new(&mesh, &cell_part, nranks, fields);
        Ok(Discretization {
            mesh,
            cell_part,
            dofs,
            rank: world.rank() as usize,
            nranks,
        })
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
