//! Results on disk: the rank's block of nodes and cells, and the fields written per time step
//! through [`crate::output::Writer`] (`<out>/<case>.h5` + `.xdmf`), with the crack grid of each
//! step ([`CrackGrid`]) and new meshes after topology changes ([`Results::remesh`]).

use crate::discretization::Discretization;
pub use crate::output::CrackGrid;
use crate::output::{CellType, OutputError, Writer};
use crate::parallel::Fatal;
use mpi::collective::SystemOperation;
use mpi::topology::SimpleCommunicator;
use mpi::traits::*;
use petsc::Petsc;
use porofrac_mesh::{CellKind, DofMap};
use porofrac_physics::assembly::DofValues;
use std::path::Path;

/// The output time series of a run. Nodes are written by their owning rank, cells by the rank
/// that assembles them, each rank a contiguous block of rows.
///
/// The results keep what they need of the discretisation by value (a snapshot of the mesh they
/// write on), so the driver may change its [`Discretization`] (crack splits: new nodes, cells
/// pointing at them, a new DOF map) and then call [`Results::remesh`].
pub struct Results<'a> {
    world: &'a SimpleCommunicator,
    writer: Writer,
    snapshot: Snapshot,
}

/// What writing point fields needs of the discretisation of the current mesh.
struct Snapshot {
    /// This rank.
    rank: usize,
    /// The DOF map: the owned nodes (in output row order) and the DOFs of the fields on them.
    dofs: DofMap,
    /// For each mid-edge node: the two vertices of its edge (a P1 field is linear along it).
    edge_ends: Vec<Option<[usize; 2]>>,
}

/// The rows of the mesh of `disc` this rank writes (see [`Writer::create`]).
struct MeshRows {
    cell_type: CellType,
    n_nodes: usize,
    node_offset: usize,
    coords: Vec<[f64; 3]>,
    n_cells: usize,
    cell_offset: usize,
    conn: Vec<usize>,
}

impl MeshRows {
    /// Collective (an exclusive scan of the cell counts).
    fn new(world: &SimpleCommunicator, disc: &Discretization) -> Result<MeshRows, Fatal> {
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
        // The mesh is replicated: every rank gets the same verdict.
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
        Ok(MeshRows {
            cell_type,
            n_nodes: mesh.coords.len(),
            node_offset: offsets[rank],
            coords,
            n_cells: mesh.cells.len(),
            cell_offset,
            conn,
        })
    }
}

impl Snapshot {
    fn new(disc: &Discretization) -> Snapshot {
        Snapshot {
            rank: disc.rank,
            dofs: disc.dofs.clone(),
            edge_ends: edge_ends(&disc.mesh),
        }
    }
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
    /// `disc` is not borrowed beyond the call.
    pub fn create(
        world: &'a SimpleCommunicator,
        petsc: &Petsc,
        disc: &Discretization,
        out_dir: &Path,
        name: &str,
    ) -> Result<Self, Fatal> {
        let m = MeshRows::new(world, disc)?;
        let writer = Writer::create(
            world,
            petsc,
            out_dir,
            name,
            m.cell_type,
            m.n_nodes,
            m.node_offset,
            &m.coords,
            m.n_cells,
            m.cell_offset,
            &m.conn,
        );
        let writer = writer.map_err(Fatal::runtime)?;
        Ok(Results {
            world,
            writer,
            snapshot: Snapshot::new(disc),
        })
    }

    /// Continues the time series of an earlier run in `<out_dir>/<name>.h5` from a checkpoint
    /// (see [`Writer::reopen`]): `document` is what [`Results::document`] gave when it was
    /// written, `disc` the current discretisation. Collective.
    pub fn reopen(
        world: &'a SimpleCommunicator,
        petsc: &Petsc,
        disc: &Discretization,
        out_dir: &Path,
        name: &str,
        document: &str,
    ) -> Result<Self, Fatal> {
        let m = MeshRows::new(world, disc)?;
        let writer = Writer::reopen(
            world,
            petsc,
            out_dir,
            name,
            document,
            m.cell_type,
            (m.n_nodes, m.node_offset, &m.coords),
            (m.n_cells, m.cell_offset, &m.conn),
        );
        Ok(Results {
            world,
            writer: writer.map_err(Fatal::runtime)?,
            snapshot: Snapshot::new(disc),
        })
    }

    /// The index of what has been written (JSON), for a checkpoint.
    pub fn document(&self) -> String {
        self.writer.document()
    }

    /// After a topology change (e.g. crack splits: new nodes, cells pointing at them, a new DOF
    /// map): writes the mesh of `disc` as a new mesh (`/mesh_<k>`) and makes it the mesh of the
    /// following steps (a new grid in the `.xdmf` from the next step on). Collective; not inside
    /// a step (`write_step` leaves none open).
    pub fn remesh(&mut self, disc: &Discretization) -> Result<(), Fatal> {
        let m = MeshRows::new(self.world, disc)?;
        let written = self.writer.new_mesh(
            m.cell_type,
            m.n_nodes,
            m.node_offset,
            &m.coords,
            m.n_cells,
            m.cell_offset,
            &m.conn,
        );
        self.check(written)?;
        self.snapshot = Snapshot::new(disc);
        Ok(())
    }

    /// Writes one time step (s): the point fields, each (name, DOF-map field, values), as
    /// 3-component vectors or scalars, and the cell fields (name, components, rows of the rank's
    /// own cells in cell order). A field on the vertices (P1 on a P2 mesh) is written on the
    /// mid-edge nodes too, as the mean of the edge's vertices (its value there). The DOF-map
    /// fields and DOFs are those of the current mesh (the last [`Results::create`] or
    /// [`Results::remesh`]). Collective.
    pub fn write_step(
        &mut self,
        time: f64,
        point_fields: &[(&str, usize, &dyn DofValues)],
        cell_fields: &[(&str, usize, &[f64])],
    ) -> Result<(), Fatal> {
        self.write_step_with_crack(time, point_fields, cell_fields, None)
    }

    /// [`Results::write_step`] plus the step's crack grid: this rank's interface elements and
    /// their cell fields (DESIGN.md s.7 names: `opening`, `slip`, `normal_traction`,
    /// `shear_traction`, `damage`, `pressure`), written to `/crack/step_<s>` and listed in the
    /// `.xdmf` collection `crack`. Collective: `Some` on every rank (a rank without elements
    /// passes an empty grid with the same field names) or `None` on every rank. A step whose
    /// crack has no element on any rank is listed as an empty crack grid.
    pub fn write_step_with_crack(
        &mut self,
        time: f64,
        point_fields: &[(&str, usize, &dyn DofValues)],
        cell_fields: &[(&str, usize, &[f64])],
        crack: Option<&CrackGrid<'_>>,
    ) -> Result<(), Fatal> {
        let result = self.try_write_step(time, point_fields, cell_fields, crack);
        self.check(result)
    }

    fn try_write_step(
        &mut self,
        time: f64,
        point_fields: &[(&str, usize, &dyn DofValues)],
        cell_fields: &[(&str, usize, &[f64])],
        crack: Option<&CrackGrid<'_>>,
    ) -> Result<(), OutputError> {
        let (dofs, rank) = (&self.snapshot.dofs, self.snapshot.rank);
        let edge_ends = &self.snapshot.edge_ends;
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
        self.writer.crack_grid(crack)?;
        self.writer.end_step()
    }

    /// Flushes and closes the files. Collective.
    pub fn close(self) -> Result<(), Fatal> {
        self.writer.close().map_err(Fatal::runtime)
    }

    /// An output error as a run's error (a failed HDF5 call has ended the job already: see
    /// [`crate::output`]).
    fn check(&self, result: Result<(), OutputError>) -> Result<(), Fatal> {
        result.map_err(Fatal::runtime)
    }
}
