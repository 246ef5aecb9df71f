//! Results on disk: the rank's block of nodes and cells, and the fields written per time step
//! through [`crate::output::Writer`] (`<out>/<case>.h5` + `.xdmf`).

use crate::discretization::Discretization;
use crate::output::{CellType, OutputError, Writer};
use crate::parallel::{Fatal, EXIT_RUNTIME};
use mpi::collective::SystemOperation;
use mpi::topology::SimpleCommunicator;
use mpi::traits::*;
use petsc::Petsc;
use porofrac_mesh::CellKind;
use porofrac_physics::assembly::DofValues;
use std::path::Path;

/// The output time series of a run. Nodes are written by their owning rank, cells by the rank
/// that assembles them, each rank a contiguous block of rows.
pub struct Results<'a> {
    world: &'a SimpleCommunicator,
    disc: &'a Discretization,
    writer: Writer,
    /// For each mid-edge node: the two vertices of its edge (a P1 field is linear along it).
    edge_ends: Vec<Option<[usize; 2]>>,
}

/// The edge endpoints of every mid-edge node of the mesh.
fn edge_ends(mesh: &porofrac_mesh::Mesh) -> Vec<Option<[usize; 2]>> {
    let kind = mesh.cells.kind;
    let mut ends = vec![None; mesh.coords.len()];
    if kind.order() == 2 {
        for cell in mesh.cells.iter() {
            for (e, [a, b]) in kind.edges().iter().enumerate() {
                ends[cell[kind.n_vertices() + e]] = Some([cell[*a], cell[*b]]);
            }
        }
    }
    ends
}

impl<'a> Results<'a> {
    /// Creates `<out_dir>/<name>.h5` and writes the mesh. Collective; `world` is the communicator
    /// `petsc` was initialised on, and the results are closed before `petsc` is finalised.
    pub fn create(
        world: &'a SimpleCommunicator,
        petsc: &Petsc,
        disc: &'a Discretization,
        out_dir: &Path,
        name: &str,
    ) -> Result<Self, Fatal> {
        let (mesh, rank) = (&disc.mesh, disc.rank);
        let (new_of_old, offsets) = disc.dofs.output_node_numbering();
        let coords: Vec<[f64; 3]> = disc
            .dofs
            .owned_nodes(rank)
            .iter()
            .map(|&n| mesh.coords[n])
            .collect();
        let owned_cells = disc.owned_cells();
        let conn: Vec<usize> = owned_cells
            .iter()
            .flat_map(|&c| mesh.cells.nodes(c).iter().map(|&n| new_of_old[n]))
            .collect();
        let mut cell_offset = 0usize;
        world.exclusive_scan_into(&owned_cells.len(), &mut cell_offset, SystemOperation::sum());
        if rank == 0 {
            cell_offset = 0; // MPI leaves rank 0's exclusive-scan result undefined
        }
        let cell_type = match mesh.cells.kind {
            CellKind::Tri3 => CellType::Tri3,
            CellKind::Tri6 => CellType::Tri6,
            CellKind::Tet4 => CellType::Tet4,
            CellKind::Tet10 => CellType::Tet10,
            other => {
                return Err(Fatal::input(format!(
                    "cannot write {} cells to XDMF",
                    other.name()
                )))
            }
        };
        let writer = Writer::create(
            world,
            petsc,
            out_dir,
            name,
            cell_type,
            mesh.coords.len(),
            offsets[rank],
            &coords,
            mesh.cells.len(),
            cell_offset,
            &conn,
        );
        let writer = writer.map_err(Fatal::runtime)?;
        Ok(Results {
            world,
            disc,
            writer,
            edge_ends: edge_ends(mesh),
        })
    }

    /// Writes one time step (s): the point fields, each (name, DOF-map field, values), as
    /// 3-component vectors or scalars, and the cell fields (name, components, rows of the rank's
    /// own cells in cell order). A field on the vertices (P1 on a P2 mesh) is written on the
    /// mid-edge nodes too, as the mean of the edge's vertices (its value there).
    pub fn write_step(
        &mut self,
        time: f64,
        point_fields: &[(&str, usize, &dyn DofValues)],
        cell_fields: &[(&str, usize, &[f64])],
    ) -> Result<(), Fatal> {
        let result = self.try_write_step(time, point_fields, cell_fields);
        self.check(result)
    }

    fn try_write_step(
        &mut self,
        time: f64,
        point_fields: &[(&str, usize, &dyn DofValues)],
        cell_fields: &[(&str, usize, &[f64])],
    ) -> Result<(), OutputError> {
        let (dofs, rank) = (&self.disc.dofs, self.disc.rank);
        let edge_ends = &self.edge_ends;
        self.writer.begin_step(time)?;
        for &(name, field, values) in point_fields {
            let ncomp = dofs.fields()[field].ncomp;
            let width = if ncomp == 1 { 1 } else { 3 };
            let at = move |n: usize, c: usize| match (dofs.dof(field, n, c), edge_ends[n]) {
                (Some(d), _) => values.value(d),
                (None, Some([a, b])) => match (dofs.dof(field, a, c), dofs.dof(field, b, c)) {
                    (Some(da), Some(db)) => 0.5 * (values.value(da) + values.value(db)),
                    _ => 0.0,
                },
                (None, None) => 0.0,
            };
            let rows: Vec<f64> = dofs
                .owned_nodes(rank)
                .iter()
                .flat_map(|&n| {
                    // 2D vectors are padded with z = 0 for ParaView.
                    (0..width).map(move |c| if c < ncomp { at(n, c) } else { 0.0 })
                })
                .collect();
            self.writer.point_field(name, width, &rows)?;
        }
        for &(name, ncomp, rows) in cell_fields {
            self.writer.cell_field(name, ncomp, rows)?;
        }
        self.writer.end_step()
    }

    /// Flushes and closes the files. Collective.
    pub fn close(self) -> Result<(), Fatal> {
        let Results { world, writer, .. } = self;
        let result = writer.close();
        result.map_err(|e| abort_if_broken(world, e, false))
    }

    fn check(&self, result: Result<(), OutputError>) -> Result<(), Fatal> {
        result.map_err(|e| abort_if_broken(self.world, e, self.writer.is_broken()))
    }
}

/// An HDF5 write that failed part-way leaves the ranks' HDF5 states inconsistent: closing the file,
/// or even MPI_Finalize, can then deadlock inside HDF5. Such a failure ends the job at once (the
/// files written before stay readable: the .xdmf lists only completed steps).
fn abort_if_broken(world: &SimpleCommunicator, e: OutputError, broken: bool) -> Fatal {
    if broken && world.size() > 1 {
        eprintln!("porofrac: error: {e}");
        world.abort(EXIT_RUNTIME);
    }
    Fatal::runtime(e)
}
