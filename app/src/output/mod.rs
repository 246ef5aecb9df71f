//! Time-series output: one HDF5 file written collectively with parallel HDF5 through PETSc's
//! HDF5 viewer (as PyLith writes its output), plus an XDMF 3 index that ParaView (and meshio)
//! open.
//!
//! # Files
//!
//! `<dir>/<name>.h5`:
//!
//! | path                    | shape                          | type | content                        |
//! |-------------------------|--------------------------------|------|--------------------------------|
//! | `/mesh/geometry`        | `N x 3`                        | f64  | node coordinates (m)           |
//! | `/mesh/topology`        | `M x nodes_per_cell`           | i32  | global node numbers, XDMF order|
//! | `/mesh_<k>/...`         | as `/mesh`                     |      | mesh k >= 1 ([`Writer::new_mesh`]) |
//! | `/step_<s>`             | group, attribute `time` (f64)  |      | output step s = 0, 1, ...      |
//! | `/step_<s>/<field>`     | `N` or `N x c` (`M`, `M x c`)  | f64  | point (cell) field             |
//! | `/crack/step_<s>`       | group, attribute `time` (f64)  |      | crack grid of step s (if any)  |
//! | `/crack/step_<s>/geometry` | `E*k x 3`                   | f64  | lip node coordinates (m)       |
//! | `/crack/step_<s>/topology` | `E x k`                     | i32  | `e*k .. e*k+k-1` (own nodes)   |
//! | `/crack/step_<s>/<field>`  | `E` or `E x c`              | f64  | cell field of the crack cells  |
//!
//! The crack grid of a step ([`Writer::crack_grid`]) is `E` interface cells of `k` nodes each,
//! every cell with its own `k` nodes (no sharing: rows `e*k ..` of `geometry`), written only for
//! steps with at least one crack cell. Its cells follow the ranks' blocks like the mesh's.
//!
//! Scalars are stored 1-D, other fields as rows of `c` components (3 vector, 6 symmetric
//! tensor, 9 full tensor, row-major). The topology is PETSc's integer type (`PetscInt`, 32-bit
//! little-endian `H5T_NATIVE_INT` in Debian's build). PETSc stores every dataset chunked, one
//! chunk per dataset (up to 4 GB).
//!
//! `<dir>/<name>.xdmf`: a `Temporal` collection with one `Uniform` grid `step_<s>` per completed
//! step. Each grid references its mesh's `geometry` and `topology` datasets and carries one
//! `Attribute` per field (`Center` `Node`/`Cell`, `AttributeType` `Scalar`/`Vector`/`Tensor6`/
//! `Tensor`). HDF5 references name the file only (`<name>.h5:/step_0/displacement`) so the
//! folder can be moved. Rank 0 rewrites the `.xdmf` atomically at every [`Writer::end_step`]: a
//! run that dies leaves an index of the steps completed so far.
//!
//! Once a step has a crack grid, the `Domain` holds a second `Temporal` collection, `crack`,
//! *before* the bulk one: one grid `crack_<s>` per step (an empty placeholder grid for steps
//! without crack cells), at the times of the bulk steps. ParaView shows both as blocks; meshio
//! reads the last collection, the bulk (see `xdmf.rs` for why the order and placeholders).
//!
//! # Parallel model
//!
//! Every method is collective over the communicator given to [`Writer::create`], which must be
//! the one PETSc was initialised on (`PETSC_COMM_WORLD`): all ranks call them in the same order
//! with the same names, times and global sizes. Rank `r` passes its own contiguous block of rows
//! (nodes `[node_offset, node_offset + n_owned)`, likewise cells), and the blocks follow each
//! other in rank order (rank 0 first; a rank may own none). Arguments are checked on every rank
//! and the verdicts exchanged before any collective HDF5 call, so a mistake on one rank becomes
//! an error on all ranks instead of a deadlock.
//!
//! The data go through [`petsc::Viewer`] (`PetscViewerHDF5Open` with the MPI-IO driver): each
//! block of rows is viewed as a PETSc vector (fields, geometry; no copy) or index set (topology)
//! of block size `c` whose ownership range is the rank's rows, and `VecView`/`ISView` write every
//! rank's rows to its hyperslab of the dataset with collective transfers
//! (`PetscViewerHDF5SetCollective`, i.e. `H5FD_MPIO_COLLECTIVE` on the transfer property list
//! of each `H5Dwrite`). Groups and attributes are HDF5 metadata operations done by all ranks.
//!
//! # Errors
//!
//! Every [`OutputError`] names the file and what failed. A failed `.xdmf` rewrite (e.g. disk
//! full) leaves the previous `.xdmf` in place and the writer usable. A failed HDF5 operation
//! breaks the writer ([`Writer::is_broken`]): parallel HDF5 cannot close such a file
//! consistently, so the viewer is leaked and HDF5 would deadlock or crash in `MPI_Finalize`.
//! The failing rank therefore prints the error and ends the job (`MPI_Abort`, exit 1) at once:
//! the other ranks may be waiting inside the failed call's collective steps (a new dataset's
//! storage is filled by rank 0 alone, then all ranks meet in a barrier), where no agreement can
//! reach them. Each step is flushed at [`Writer::end_step`], so the `.h5` and the
//! `.xdmf` keep the steps completed before the failure.
//!
//! # Topology changes
//!
//! A topology change (crack growth) is [`Writer::new_mesh`]: later steps reference
//! `/mesh_<k>`, so the XDMF has a new grid from that step on.

pub(crate) mod h5;
mod xdmf;

use mpi::collective::SystemOperation;
use mpi::topology::SimpleCommunicator;
use mpi::traits::*;
use petsc::{Petsc, Viewer};
use std::collections::hash_map::DefaultHasher;
use std::hash::{Hash, Hasher};
use std::path::{Path, PathBuf};
use xdmf::{Center, CrackRef, Document, FieldRef, MeshRef, StepRef};

/// Cell types the writer knows, with connectivity given in gmsh node order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CellType {
    /// 3-node triangle.
    Tri3,
    /// 6-node triangle (gmsh order = XDMF/VTK order: vertices, then edges 01, 12, 20).
    Tri6,
    /// 4-node tetrahedron.
    Tet4,
    /// 10-node tetrahedron. Gmsh orders the last two edge nodes (2,3) then (1,3); XDMF/VTK
    /// order them (1,3) then (2,3), so local nodes 8 and 9 are swapped on output.
    Tet10,
    /// 2-node line (XDMF `Polyline` of 2 nodes): crack lips in a tri3 mesh.
    Line2,
    /// 3-node line (gmsh order = XDMF `Edge_3` order: ends, then middle): crack lips in a tri6
    /// mesh.
    Line3,
}

impl CellType {
    /// Number of nodes per cell.
    pub fn nodes_per_cell(self) -> usize {
        match self {
            CellType::Tri3 => 3,
            CellType::Tri6 => 6,
            CellType::Tet4 => 4,
            CellType::Tet10 => 10,
            CellType::Line2 => 2,
            CellType::Line3 => 3,
        }
    }

    /// XDMF 3 `TopologyType` name.
    pub fn xdmf_name(self) -> &'static str {
        match self {
            CellType::Tri3 => "Triangle",
            CellType::Tri6 => "Triangle_6",
            CellType::Tet4 => "Tetrahedron",
            CellType::Tet10 => "Tetrahedron_10",
            CellType::Line2 => "Polyline",
            CellType::Line3 => "Edge_3",
        }
    }

    /// The type of the interface cells (crack lips) of a mesh of this type, given their
    /// number of nodes: lines in 2D, triangles in 3D.
    fn facet_type(self, nodes_per_cell: usize) -> Option<CellType> {
        let candidates: &[CellType] = match self {
            CellType::Tri3 | CellType::Tri6 => &[CellType::Line2, CellType::Line3],
            CellType::Tet4 | CellType::Tet10 => &[CellType::Tri3, CellType::Tri6],
            CellType::Line2 | CellType::Line3 => &[],
        };
        candidates
            .iter()
            .copied()
            .find(|c| c.nodes_per_cell() == nodes_per_cell)
    }

    /// For each XDMF local node, the gmsh local node it is taken from.
    fn gmsh_of_xdmf(self) -> &'static [usize] {
        match self {
            CellType::Tri3 => &[0, 1, 2],
            CellType::Tri6 => &[0, 1, 2, 3, 4, 5],
            CellType::Tet4 => &[0, 1, 2, 3],
            CellType::Tet10 => &[0, 1, 2, 3, 4, 5, 6, 7, 9, 8],
            CellType::Line2 => &[0, 1],
            CellType::Line3 => &[0, 1, 2],
        }
    }
}

/// The crack grid of one output step: this rank's interface elements.
#[derive(Debug, Clone, Copy)]
pub struct CrackGrid<'a> {
    /// Node coordinates (m) of this rank's elements, `nodes_per_cell` per element, each element
    /// with its own nodes (no sharing: lips are written as separate line cells; use the '+'
    /// lip's coordinates), in gmsh node order (vertices, then mid-edge nodes).
    pub coords: &'a [[f64; 3]],
    /// 3 for line3 lips (2D), 2 for line2 (3 and 6 for tri3 and tri6 lips in 3D).
    pub nodes_per_cell: usize,
    /// Cell fields: (name, components, rows of this rank's elements in order).
    pub cell_fields: &'a [(&'a str, usize, &'a [f64])],
}

/// Failure of an output operation. Every variant names the file concerned.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// A file-system operation failed (create directory, write, fsync, rename, ...).
    #[error("cannot {action} {}: {source}", path.display())]
    Io {
        /// What was being attempted, e.g. "create directory".
        action: &'static str,
        /// The file or directory concerned.
        path: PathBuf,
        /// The operating-system error (e.g. "No space left on device").
        source: std::io::Error,
    },
    /// An HDF5 call failed.
    #[error("HDF5 error in {} while {what}: {detail}", path.display())]
    Hdf5 {
        /// The HDF5 file.
        path: PathBuf,
        /// What was being done, e.g. "writing /step_3/stress".
        what: String,
        /// PETSc's message, naming the failing HDF5 call (plus a hint for failed file writes
        /// such as a full disk).
        detail: String,
        /// The error of PETSc's HDF5 viewer.
        source: petsc::Error,
    },
    /// The caller asked for something inconsistent (wrong lengths, bad names, order of calls).
    #[error("invalid output request for {}: {msg}", path.display())]
    Invalid {
        /// The file the request was for.
        path: PathBuf,
        /// What is wrong.
        msg: String,
    },
    /// Another rank failed in this collective operation; its own error says why.
    #[error("output to {} failed on rank {rank}: {what}", path.display())]
    OtherRank {
        /// The file the operation was for.
        path: PathBuf,
        /// The first rank that failed.
        rank: usize,
        /// The operation, or the failing rank's message when it is known.
        what: String,
    },
}

/// Result of output operations.
pub type Result<T, E = OutputError> = std::result::Result<T, E>;

/// A block of rows owned by this rank out of a global table.
#[derive(Debug, Clone, Copy)]
struct Rows {
    n_global: usize,
    offset: usize,
    n_owned: usize,
}

/// The step currently being written.
struct OpenStep {
    index: usize,
    time: f64,
    fields: Vec<FieldRef>,
    /// Whether [`Writer::crack_grid`] was called in this step (even with no cells).
    crack_done: bool,
    crack: Option<CrackRef>,
}

/// Collective writer of a mesh and a time series of point and cell fields (see the module
/// documentation for the file layout).
///
/// Call [`Writer::create`], then per output step [`Writer::begin_step`], any number of
/// [`Writer::point_field`] / [`Writer::cell_field`], at most one [`Writer::crack_grid`], and
/// [`Writer::end_step`]; after a topology change [`Writer::new_mesh`] between steps; finally
/// [`Writer::close`] (dropping the writer also closes the file, collectively as well).
pub struct Writer {
    comm: SimpleCommunicator,
    h5_path: PathBuf,
    xdmf_path: PathBuf,
    /// PETSc's HDF5 viewer on the open file (`None` once closed).
    viewer: Option<Viewer>,
    doc: Document,
    /// Cell type of the current mesh.
    cell_type: CellType,
    nodes: Rows,
    cells: Rows,
    open: Option<OpenStep>,
    /// Set when an HDF5 operation failed on some rank: the ranks' views of the file may have
    /// diverged, so the file is neither written to nor closed any more (see `Drop`).
    poisoned: bool,
}

impl Drop for Writer {
    /// Closes the file (collective; the viewer's own drop). After an HDF5 failure (e.g. disk
    /// full) closing a parallel file can deadlock inside HDF5 because the ranks' metadata
    /// diverged, so the viewer is leaked instead: the `.h5` keeps whatever reached the disk and
    /// the `.xdmf` still lists the steps completed before the failure.
    fn drop(&mut self) {
        if self.poisoned {
            if let Some(viewer) = self.viewer.take() {
                std::mem::forget(viewer);
            }
        }
    }
}

impl std::fmt::Debug for Writer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Writer")
            .field("h5_path", &self.h5_path)
            .field("steps", &self.doc.steps.len())
            .field("meshes", &self.doc.meshes.len())
            .finish()
    }
}

/// Stable (per build) fingerprint of values that must agree across ranks.
fn fingerprint<T: Hash + ?Sized>(v: &T) -> u64 {
    let mut h = DefaultHasher::new();
    v.hash(&mut h);
    h.finish()
}

/// Exchanges every rank's verdict on a step of a collective operation (and a fingerprint of the
/// arguments that must be identical everywhere). Returns the local error if there is one, else
/// an [`OutputError::OtherRank`] if any rank failed or disagrees, else `Ok`.
fn agree<T>(
    comm: &SimpleCommunicator,
    path: &Path,
    what: &str,
    key: u64,
    local: Result<T>,
) -> Result<T> {
    let size = comm.size() as usize;
    let mine = [u64::from(local.is_ok()), key];
    let mut all = vec![0u64; 2 * size];
    comm.all_gather_into(&mine[..], &mut all[..]);
    let value = local?;
    if let Some(r) = (0..size).find(|&r| all[2 * r] == 0) {
        return Err(OutputError::OtherRank {
            path: path.to_path_buf(),
            rank: r,
            what: what.to_string(),
        });
    }
    if let Some(r) = (0..size).find(|&r| all[2 * r + 1] != key) {
        return Err(OutputError::Invalid {
            path: path.to_path_buf(),
            msg: format!(
                "{what}: arguments differ between rank {r} and rank {}",
                comm.rank()
            ),
        });
    }
    Ok(value)
}

/// Broadcasts the outcome of an operation done by rank 0 alone. Rank 0 returns its own result;
/// the others return `Ok` or an [`OutputError::OtherRank`] carrying rank 0's message.
fn root_outcome(comm: &SimpleCommunicator, path: &Path, local: Result<()>) -> Result<()> {
    let root = comm.process_at_rank(0);
    let is_root = comm.rank() == 0;
    let mut msg = match (&local, is_root) {
        (Err(e), true) => e.to_string().into_bytes(),
        _ => Vec::new(),
    };
    // 0: success; n + 1: failure with an n-byte message.
    let mut code: u64 = if is_root && local.is_err() {
        msg.len() as u64 + 1
    } else {
        0
    };
    root.broadcast_into(&mut code);
    if code > 1 {
        msg.resize(code as usize - 1, 0);
        root.broadcast_into(&mut msg[..]);
    }
    if is_root {
        return local;
    }
    if code == 0 {
        Ok(())
    } else {
        Err(OutputError::OtherRank {
            path: path.to_path_buf(),
            rank: 0,
            what: String::from_utf8_lossy(&msg).into_owned(),
        })
    }
}

/// Checks that the blocks `(offset, n_owned)` of all ranks tile `[0, n_global)` exactly, in rank
/// order (PETSc's layout: rank `r`'s rows follow those of the ranks before it).
fn check_tiling(
    comm: &SimpleCommunicator,
    rows: Rows,
    what: &str,
) -> std::result::Result<(), String> {
    let size = comm.size() as usize;
    let mine = [
        rows.offset as u64,
        rows.n_owned as u64,
        rows.n_global as u64,
    ];
    let mut all = vec![0u64; 3 * size];
    comm.all_gather_into(&mine[..], &mut all[..]);
    if let Some(r) = (0..size).find(|&r| all[3 * r + 2] != rows.n_global as u64) {
        return Err(format!(
            "global number of {what} is {} on rank {r} but {} on rank {}",
            all[3 * r + 2],
            rows.n_global,
            comm.rank()
        ));
    }
    let mut next = 0u64;
    for r in 0..size {
        let (offset, n) = (all[3 * r], all[3 * r + 1]);
        if n == 0 {
            continue;
        }
        if offset != next {
            return Err(format!(
                "{what} rows of rank {r} start at {offset}, expected {next} \
                 (blocks must tile 0..{} in rank order without gaps or overlaps)",
                rows.n_global
            ));
        }
        next = offset + n;
    }
    if next != rows.n_global as u64 {
        return Err(format!(
            "owned {what} rows add up to {next}, but the global number is {}",
            rows.n_global
        ));
    }
    Ok(())
}

/// Checks a user-supplied name used in HDF5 paths and XDMF references.
fn check_name(kind: &str, name: &str) -> std::result::Result<(), String> {
    if name.is_empty() || name == "." || name == ".." {
        return Err(format!("{kind} name {name:?} is empty or reserved"));
    }
    if let Some(c) = name
        .chars()
        .find(|c| matches!(c, '/' | '\\' | ':') || c.is_control())
    {
        return Err(format!("{kind} name {name:?} contains {c:?}"));
    }
    Ok(())
}

impl Writer {
    /// Creates `<dir>/<name>.h5` (collective, PETSc's HDF5 viewer over MPI-IO; an existing file
    /// is truncated and a stale `<dir>/<name>.xdmf` removed) and writes the mesh once to `/mesh`.
    ///
    /// `comm` is the communicator `petsc` was initialised on. `owned_coords` are this rank's
    /// node rows `[node_offset, node_offset + len)` out of `n_global_nodes` (2D meshes pass
    /// z = 0). `owned_cells` is this rank's flat connectivity (`nodes_per_cell` global node
    /// numbers per cell, gmsh local order) for the cell rows `[cell_offset, ...)` out of
    /// `n_global_cells`. The blocks of all ranks must tile the global tables in rank order.
    /// `dir` is created (rank 0) if missing. The writer must be closed or dropped before
    /// `petsc`.
    #[allow(clippy::too_many_arguments)]
    pub fn create(
        comm: &SimpleCommunicator,
        petsc: &Petsc,
        dir: &Path,
        name: &str,
        cell_type: CellType,
        n_global_nodes: usize,
        node_offset: usize,
        owned_coords: &[[f64; 3]],
        n_global_cells: usize,
        cell_offset: usize,
        owned_cells: &[usize],
    ) -> Result<Writer> {
        let h5_name = format!("{name}.h5");
        let h5_path = dir.join(&h5_name);
        let xdmf_path = dir.join(format!("{name}.xdmf"));
        let local = check_name("output", name).map_err(|msg| OutputError::Invalid {
            path: h5_path.clone(),
            msg,
        });
        agree(
            comm,
            &h5_path,
            "checking the output name",
            fingerprint(name),
            local,
        )?;
        let (nodes, cells) = check_mesh(
            comm,
            &h5_path,
            0,
            cell_type,
            (n_global_nodes, node_offset, owned_coords),
            (n_global_cells, cell_offset, owned_cells),
        )?;

        let prepared = if comm.rank() == 0 {
            prepare_dir(dir, &xdmf_path)
        } else {
            Ok(())
        };
        root_outcome(comm, &h5_path, prepared)?;

        let comm = comm.duplicate();
        let viewer = Viewer::hdf5_create(petsc, &h5_path)
            .map_err(|source| h5_error(&h5_path, "creating the file (MPI-IO)".into(), source));
        let viewer = agree(&comm, &h5_path, "creating the file", 0, viewer)?;

        let mut writer = Writer {
            comm,
            h5_path,
            xdmf_path,
            viewer: Some(viewer),
            doc: Document {
                name: name.to_string(),
                h5_file: h5_name,
                meshes: Vec::new(),
                steps: Vec::new(),
            },
            cell_type,
            nodes: Rows {
                n_global: 0,
                offset: 0,
                n_owned: 0,
            },
            cells: Rows {
                n_global: 0,
                offset: 0,
                n_owned: 0,
            },
            open: None,
            poisoned: false,
        };
        writer.write_mesh(cell_type, nodes, cells, owned_coords, owned_cells)?;
        Ok(writer)
    }

    /// Reopens the time series `<dir>/<name>.h5` of an earlier run to continue it (a restart):
    /// the file is opened for appending (`FILE_MODE_APPEND`) and its index becomes `document`,
    /// what [`Writer::document`] returned when the run's checkpoint was written. Steps and meshes
    /// the earlier run wrote after that are forgotten: the continued run writes their groups
    /// again (HDF5 overwrites datasets of the same size in place). The other arguments describe
    /// the current mesh, the one the next step is written on, as in [`Writer::create`]. Rank 0
    /// rewrites the `.xdmf` at once, so it lists the steps up to the checkpoint. Collective.
    #[allow(clippy::too_many_arguments)]
    pub fn reopen(
        comm: &SimpleCommunicator,
        petsc: &Petsc,
        dir: &Path,
        name: &str,
        document: &str,
        cell_type: CellType,
        (n_global_nodes, node_offset, owned_coords): (usize, usize, &[[f64; 3]]),
        (n_global_cells, cell_offset, owned_cells): (usize, usize, &[usize]),
    ) -> Result<Writer> {
        let h5_path = dir.join(format!("{name}.h5"));
        let xdmf_path = dir.join(format!("{name}.xdmf"));
        let doc: std::result::Result<Document, _> = serde_json::from_str(document);
        let local = match &doc {
            Ok(d) if d.name == name && !d.meshes.is_empty() => Ok(()),
            Ok(d) => Err(format!(
                "the checkpoint's index is of \"{}\" with {} meshes",
                d.name,
                d.meshes.len()
            )),
            Err(e) => Err(format!("the checkpoint's index cannot be read: {e}")),
        }
        .map_err(|msg| OutputError::Invalid {
            path: h5_path.clone(),
            msg,
        });
        agree(
            comm,
            &h5_path,
            "reading the index",
            fingerprint(document),
            local,
        )?;
        let doc = doc.expect("agreed above");
        let (nodes, cells) = check_mesh(
            comm,
            &h5_path,
            doc.meshes.len() - 1,
            cell_type,
            (n_global_nodes, node_offset, owned_coords),
            (n_global_cells, cell_offset, owned_cells),
        )?;
        let comm = comm.duplicate();
        let viewer = Viewer::hdf5_append(petsc, &h5_path)
            .map_err(|source| h5_error(&h5_path, "reopening the file (MPI-IO)".into(), source));
        let viewer = agree(&comm, &h5_path, "reopening the file", 0, viewer)?;
        let writer = Writer {
            comm,
            h5_path,
            xdmf_path,
            viewer: Some(viewer),
            doc,
            cell_type,
            nodes,
            cells,
            open: None,
            poisoned: false,
        };
        writer.write_xdmf()?;
        Ok(writer)
    }

    /// The index of the steps and meshes written so far (JSON), for a checkpoint: what
    /// [`Writer::reopen`] continues from.
    pub fn document(&self) -> String {
        serde_json::to_string(&self.doc).expect("the index serialises (plain data)")
    }

    /// Writes a new mesh to `/mesh_<k>` (k = 1, 2, ...) that the following steps refer to, e.g.
    /// after crack growth changed the topology. Arguments as in [`Writer::create`]. Must not be
    /// called inside a step.
    #[allow(clippy::too_many_arguments)]
    pub fn new_mesh(
        &mut self,
        cell_type: CellType,
        n_global_nodes: usize,
        node_offset: usize,
        owned_coords: &[[f64; 3]],
        n_global_cells: usize,
        cell_offset: usize,
        owned_cells: &[usize],
    ) -> Result<()> {
        self.usable()?;
        let local = match &self.open {
            Some(s) => Err(self.invalid(format!(
                "new_mesh inside step {} (call end_step first)",
                s.index
            ))),
            None => Ok(()),
        };
        agree(&self.comm, &self.h5_path, "starting a new mesh", 0, local)?;
        let (nodes, cells) = check_mesh(
            &self.comm,
            &self.h5_path,
            self.doc.meshes.len(),
            cell_type,
            (n_global_nodes, node_offset, owned_coords),
            (n_global_cells, cell_offset, owned_cells),
        )?;
        self.write_mesh(cell_type, nodes, cells, owned_coords, owned_cells)
    }

    /// Opens output step `k` (0, 1, ...) at `time` (s): creates `/step_<k>` with attribute
    /// `time`. Times must be finite and strictly increasing (ParaView merges equal times).
    pub fn begin_step(&mut self, time: f64) -> Result<()> {
        self.usable()?;
        let index = self.doc.steps.len();
        let last = self.doc.steps.last().map(|s| s.time);
        let local = if let Some(s) = &self.open {
            Err(self.invalid(format!("begin_step while step {} is open", s.index)))
        } else if !time.is_finite() {
            Err(self.invalid(format!("step time {time} is not finite")))
        } else if last.is_some_and(|t| time <= t) {
            Err(self.invalid(format!(
                "step time {time:?} is not after the previous step time {:?}",
                last.unwrap_or_default()
            )))
        } else {
            Ok(())
        };
        let what = format!("beginning step {index}");
        agree(&self.comm, &self.h5_path, &what, time.to_bits(), local)?;

        let group_name = step_group(index);
        let created = self
            .viewer()
            .write_attribute_f64(&group_name, "time", time)
            .map_err(|source| self.h5_err(format!("creating {group_name}"), source));
        self.agree_h5(&what, created)?;
        self.open = Some(OpenStep {
            index,
            time,
            fields: Vec::new(),
            crack_done: false,
            crack: None,
        });
        Ok(())
    }

    /// Writes the point field `name` of the open step: `ncomp` (1 scalar, 3 vector, 6 symmetric
    /// tensor xx yy zz xy yz xz, 9 tensor row-major) values per owned node, row-major. 2D
    /// vectors are padded to 3 components by the caller.
    pub fn point_field(&mut self, name: &str, ncomp: usize, owned_rows: &[f64]) -> Result<()> {
        self.field(Center::Node, name, ncomp, owned_rows)
    }

    /// Writes the cell field `name` of the open step: `ncomp` values per owned cell (see
    /// [`Writer::point_field`]).
    pub fn cell_field(&mut self, name: &str, ncomp: usize, owned_rows: &[f64]) -> Result<()> {
        self.field(Center::Cell, name, ncomp, owned_rows)
    }

    /// Writes the crack grid of the open step to `/crack/step_<k>` (see the module
    /// documentation): this rank's interface cells `grid` (each with its own nodes; the ranks'
    /// cells follow each other in rank order, placed by an exclusive scan of their counts) and
    /// their cell fields (1, 3, 6 or 9 components, not named `geometry` or `topology`). The cell
    /// type follows from the mesh and `grid.nodes_per_cell`: 2 (line2) or 3 (line3) on a
    /// triangle mesh, 3 (tri3) or 6 (tri6) on a tetrahedral mesh.
    ///
    /// Collective: every rank passes `Some` (a rank without interface cells passes an empty
    /// grid with the same field names) or every rank passes `None` (no crack grid: a no-op).
    /// When no rank has a cell nothing is written to the `.h5` and the `.xdmf` lists an empty
    /// crack grid for the step. At most once per step.
    pub fn crack_grid(&mut self, grid: Option<&CrackGrid<'_>>) -> Result<()> {
        self.usable()?;
        let index = self.open.as_ref().map_or(0, |s| s.index);
        let what = format!("writing the crack grid /crack/step_{index}");
        let npc = grid.map_or(0, |g| g.nodes_per_cell);
        let n_local = grid.map_or(0, |g| g.coords.len() / npc.max(1));
        let local = match (&self.open, grid) {
            (None, _) => Err("crack grid outside a step (call begin_step first)".to_string()),
            (Some(step), _) if step.crack_done => {
                Err(format!("crack grid written twice in step {}", step.index))
            }
            (Some(_), None) => Ok(None),
            (Some(_), Some(g)) => self.check_crack(g).map(Some),
        }
        .map_err(|msg| self.invalid(msg));
        let key = fingerprint(&(
            grid.is_some(),
            npc,
            grid.map(|g| {
                g.cell_fields
                    .iter()
                    .map(|&(name, ncomp, _)| (name, ncomp))
                    .collect::<Vec<_>>()
            }),
        ));
        let Some(cell_type) = agree(&self.comm, &self.h5_path, &what, key, local)? else {
            return Ok(());
        };
        let grid = grid.expect("Some on every rank (agreed)");

        let count = n_local as u64;
        let mut offset = 0u64;
        let mut total = 0u64;
        self.comm
            .exclusive_scan_into(&count, &mut offset, SystemOperation::sum());
        if self.comm.rank() == 0 {
            offset = 0; // MPI leaves rank 0's exclusive-scan result undefined
        }
        self.comm
            .all_reduce_into(&count, &mut total, SystemOperation::sum());
        let (offset, total) = (offset as usize, total as usize);
        let max_rows = petsc::Int::MAX as usize / 9;
        if total.saturating_mul(npc) > max_rows {
            // The same verdict on every rank (`total` is global).
            return Err(self.invalid(format!(
                "{total} crack cells of {npc} nodes: more than {max_rows} rows do not fit \
                 PETSc's 32-bit indices"
            )));
        }
        let step = self.open.as_mut().expect("checked above");
        step.crack_done = true;
        if total == 0 {
            return Ok(());
        }

        let group = format!("/crack/step_{index}");
        let time = step.time;
        let geometry: Vec<f64> = grid.coords.iter().flatten().copied().collect();
        let perm = cell_type.gmsh_of_xdmf();
        let topology: Vec<usize> = (0..n_local)
            .flat_map(|e| perm.iter().map(move |&g| (offset + e) * npc + g))
            .collect();
        let viewer = self.viewer();
        let written = viewer
            .write_attribute_f64(&group, "time", time)
            .and_then(|()| h5::write_rows(viewer, &group, "geometry", 3, &geometry))
            .and_then(|()| h5::write_index_rows(viewer, &group, "topology", npc, &topology))
            .map_err(|source| self.h5_err(what.clone(), source));
        self.agree_h5(&what, written)?;
        let mut fields = Vec::with_capacity(grid.cell_fields.len());
        for &(name, ncomp, rows) in grid.cell_fields {
            let what = format!("writing crack field {group}/{name}");
            let written = h5::write_rows(self.viewer(), &group, name, ncomp, rows)
                .map_err(|source| self.h5_err(what.clone(), source));
            self.agree_h5(&what, written)?;
            fields.push(FieldRef {
                name: name.to_string(),
                center: Center::Cell,
                ncomp,
                dataset: format!("{group}/{name}"),
            });
        }
        let step = self.open.as_mut().expect("checked above");
        step.crack = Some(CrackRef {
            group,
            topology_type: cell_type.xdmf_name().to_string(),
            nodes_per_cell: npc,
            n_cells: total,
            fields,
        });
        Ok(())
    }

    /// This rank's checks of a crack grid; returns its cell type.
    fn check_crack(&self, g: &CrackGrid<'_>) -> std::result::Result<CellType, String> {
        let npc = g.nodes_per_cell;
        let cell_type = self.cell_type.facet_type(npc).ok_or_else(|| {
            format!(
                "crack cells of {npc} nodes do not fit a {:?} mesh",
                self.cell_type
            )
        })?;
        let n_local = g.coords.len() / npc;
        if n_local * npc != g.coords.len() {
            return Err(format!(
                "{} crack node coordinates are not cells of {npc} nodes",
                g.coords.len()
            ));
        }
        for (i, &(name, ncomp, rows)) in g.cell_fields.iter().enumerate() {
            check_name("crack field", name)?;
            if name == "geometry" || name == "topology" {
                return Err(format!("crack field name {name:?} is reserved"));
            }
            if xdmf::attribute_type(ncomp).is_none() {
                return Err(format!(
                    "crack field {name:?} has {ncomp} components; expected 1, 3, 6 or 9"
                ));
            }
            if g.cell_fields[..i].iter().any(|f| f.0 == name) {
                return Err(format!("crack field {name:?} given twice"));
            }
            if rows.len() != n_local * ncomp {
                return Err(format!(
                    "crack field {name:?}: {} values given, expected {n_local} cells x {ncomp}",
                    rows.len()
                ));
            }
        }
        Ok(cell_type)
    }

    /// Closes the open step: flushes the HDF5 file, then rank 0 rewrites `<name>.xdmf` atomically
    /// (`<name>.xdmf.tmp`, fsync, rename). If the `.xdmf` cannot be written the error is
    /// returned on every rank, the previous `.xdmf` stays in place and the step is still listed
    /// by the next successful `end_step`.
    pub fn end_step(&mut self) -> Result<()> {
        self.usable()?;
        let local = match &self.open {
            None => Err(self.invalid("end_step without begin_step".into())),
            Some(_) => Ok(()),
        };
        agree(&self.comm, &self.h5_path, "ending a step", 0, local)?;
        let step = self.open.take().expect("checked above");
        let what = format!("flushing step {}", step.index);
        let flushed = self
            .viewer()
            .flush()
            .map_err(|source| self.h5_err(what.clone(), source));
        self.doc.steps.push(StepRef {
            index: step.index,
            time: step.time,
            mesh: self.doc.meshes.len() - 1,
            fields: step.fields,
            crack: step.crack,
        });
        self.agree_h5(&what, flushed)?;
        self.write_xdmf()
    }

    /// Flushes and closes the HDF5 file (collective). A step still open is left out of the
    /// `.xdmf` (its data stays in the `.h5`).
    pub fn close(mut self) -> Result<()> {
        self.usable()?;
        self.open = None;
        let viewer = self.viewer.take().expect("file is open until close");
        let closed = viewer
            .close()
            .map_err(|source| self.h5_err("closing".into(), source));
        agree(&self.comm, &self.h5_path, "closing the file", 0, closed)
    }

    /// Errors if an earlier HDF5 failure made the file unusable.
    fn usable(&self) -> Result<()> {
        if self.poisoned {
            Err(self.invalid("the file is unusable after an earlier HDF5 error".into()))
        } else {
            Ok(())
        }
    }

    /// [`agree`] on the outcome of an HDF5 operation. A rank whose collective HDF5 call failed
    /// ends the job at once (see [`crate::parallel::abort_on_collective_io_failure`]); `poisoned`
    /// stays for the writer's own checks.
    fn agree_h5<T>(&mut self, what: &str, local: Result<T>) -> Result<T> {
        crate::parallel::abort_on_collective_io_failure(&self.comm, &local);
        let agreed = agree(&self.comm, &self.h5_path, what, 0, local);
        self.poisoned |= agreed.is_err();
        agreed
    }

    /// Path of the HDF5 file.
    pub fn h5_path(&self) -> &Path {
        &self.h5_path
    }

    /// Path of the XDMF index.
    pub fn xdmf_path(&self) -> &Path {
        &self.xdmf_path
    }

    /// True after an HDF5 failure: the file can neither be written nor closed any more, and a
    /// multi-rank run should abort instead of finalising MPI (see the module documentation).
    pub fn is_broken(&self) -> bool {
        self.poisoned
    }

    /// Number of completed steps.
    pub fn n_steps(&self) -> usize {
        self.doc.steps.len()
    }

    fn viewer(&mut self) -> &mut Viewer {
        self.viewer.as_mut().expect("file is open until close")
    }

    fn invalid(&self, msg: String) -> OutputError {
        OutputError::Invalid {
            path: self.h5_path.clone(),
            msg,
        }
    }

    fn h5_err(&self, what: String, source: petsc::Error) -> OutputError {
        h5_error(&self.h5_path, what, source)
    }

    fn field(
        &mut self,
        center: Center,
        name: &str,
        ncomp: usize,
        owned_rows: &[f64],
    ) -> Result<()> {
        self.usable()?;
        let (rows, kind) = match center {
            Center::Node => (self.nodes, "point"),
            Center::Cell => (self.cells, "cell"),
        };
        let local = match &self.open {
            None => Err(format!(
                "{kind} field {name:?} outside a step (call begin_step first)"
            )),
            Some(step) => check_name("field", name).and_then(|()| {
                if xdmf::attribute_type(ncomp).is_none() {
                    Err(format!(
                        "{kind} field {name:?} has {ncomp} components; expected 1, 3, 6 or 9"
                    ))
                } else if step.fields.iter().any(|f| f.name == name) {
                    Err(format!(
                        "field {name:?} written twice in step {}",
                        step.index
                    ))
                } else if owned_rows.len() != rows.n_owned * ncomp {
                    Err(format!(
                        "{kind} field {name:?}: {} values given, expected {} owned rows x {ncomp}",
                        owned_rows.len(),
                        rows.n_owned
                    ))
                } else {
                    Ok(())
                }
            }),
        }
        .map_err(|msg| self.invalid(msg));
        let index = self.open.as_ref().map_or(0, |s| s.index);
        let what = format!("writing {kind} field /step_{index}/{name}");
        let key = fingerprint(&(name, ncomp, kind));
        agree(&self.comm, &self.h5_path, &what, key, local)?;

        let written = h5::write_rows(self.viewer(), &step_group(index), name, ncomp, owned_rows)
            .map_err(|source| self.h5_err(what.clone(), source));
        self.agree_h5(&what, written)?;
        let step = self.open.as_mut().expect("checked above");
        step.fields.push(FieldRef {
            name: name.to_string(),
            center,
            ncomp,
            dataset: format!("/step_{index}/{name}"),
        });
        Ok(())
    }

    /// Writes a checked mesh (see [`check_mesh`]) to `/mesh` (first) or `/mesh_<k>`.
    fn write_mesh(
        &mut self,
        cell_type: CellType,
        nodes: Rows,
        cells: Rows,
        owned_coords: &[[f64; 3]],
        owned_cells: &[usize],
    ) -> Result<()> {
        let group_name = mesh_group(self.doc.meshes.len());
        let npc = cell_type.nodes_per_cell();
        let what = format!("writing mesh {group_name}");
        let geometry: Vec<f64> = owned_coords.iter().flatten().copied().collect();
        let perm = cell_type.gmsh_of_xdmf();
        let topology: Vec<usize> = owned_cells
            .chunks_exact(npc)
            .flat_map(|c| perm.iter().map(move |&g| c[g]))
            .collect();
        let viewer = self.viewer();
        let written = h5::write_rows(viewer, &group_name, "geometry", 3, &geometry)
            .and_then(|()| h5::write_index_rows(viewer, &group_name, "topology", npc, &topology))
            .map_err(|source| self.h5_err(what.clone(), source));
        self.agree_h5(&what, written)?;

        self.doc.meshes.push(MeshRef {
            group: group_name,
            topology_type: cell_type.xdmf_name().to_string(),
            nodes_per_cell: npc,
            n_nodes: nodes.n_global,
            n_cells: cells.n_global,
        });
        self.cell_type = cell_type;
        self.nodes = nodes;
        self.cells = cells;
        Ok(())
    }

    /// Rank 0 renders and atomically replaces the `.xdmf`; the outcome is shared with all ranks.
    fn write_xdmf(&self) -> Result<()> {
        let local = if self.comm.rank() == 0 {
            xdmf::write_atomic(&self.xdmf_path, self.doc.render().as_bytes()).map_err(|e| {
                OutputError::Io {
                    action: e.action,
                    path: e.path,
                    source: e.source,
                }
            })
        } else {
            Ok(())
        };
        root_outcome(&self.comm, &self.xdmf_path, local)
    }
}

/// An [`OutputError::Hdf5`] whose detail is PETSc's message (it names the failing HDF5 call,
/// e.g. "Error in HDF5 call H5Dwrite() Status -1"). Neither PETSc nor HDF5's MPI-IO driver pass
/// on the system error of a failed write (HDF5 and Open MPI print it on stderr, e.g. "No space
/// left on device"), so a failed call that writes to the file gets a hint instead.
fn h5_error(path: &Path, what: String, source: petsc::Error) -> OutputError {
    let mut detail = match &source {
        petsc::Error::Petsc { func, message, .. } => format!("{func}: {message}"),
        other => other.to_string(),
    };
    if [
        "H5Dwrite",
        "H5Fflush",
        "H5Fclose",
        "H5Dcreate",
        "H5Gcreate",
        "H5Awrite",
    ]
    .iter()
    .any(|call| detail.contains(&format!("HDF5 call {call}")))
    {
        detail.push_str(
            " (file system full, quota exceeded or I/O error; \
             HDF5 and the MPI-IO layer print the system error on stderr)",
        );
    }
    OutputError::Hdf5 {
        path: path.to_path_buf(),
        what,
        detail,
        source,
    }
}

/// HDF5 group of output step `s`.
fn step_group(s: usize) -> String {
    format!("/step_{s}")
}

/// HDF5 group of mesh `k`.
fn mesh_group(k: usize) -> String {
    if k == 0 {
        "/mesh".to_string()
    } else {
        format!("/mesh_{k}")
    }
}

/// Checks (collectively) mesh `k`'s arguments: connectivity length, node numbers in range, and
/// that the node and cell blocks of all ranks tile the global tables. Returns the row blocks.
fn check_mesh(
    comm: &SimpleCommunicator,
    path: &Path,
    k: usize,
    cell_type: CellType,
    (n_global_nodes, node_offset, owned_coords): (usize, usize, &[[f64; 3]]),
    (n_global_cells, cell_offset, owned_cells): (usize, usize, &[usize]),
) -> Result<(Rows, Rows)> {
    let npc = cell_type.nodes_per_cell();
    let nodes = Rows {
        n_global: n_global_nodes,
        offset: node_offset,
        n_owned: owned_coords.len(),
    };
    let cells = Rows {
        n_global: n_global_cells,
        offset: cell_offset,
        n_owned: owned_cells.len() / npc,
    };
    // PETSc indexes vectors with its 32-bit `PetscInt`: every dataset (up to 9 values per row)
    // must fit, which also bounds the node numbers written to the topology.
    let max_rows = petsc::Int::MAX as usize / 9;
    let local = if n_global_nodes.max(n_global_cells) > max_rows {
        Err(format!(
            "{n_global_nodes} nodes and {n_global_cells} cells: more than {max_rows} rows \
             do not fit PETSc's 32-bit indices"
        ))
    } else if owned_cells.len() % npc != 0 {
        Err(format!(
            "{} connectivity entries is not a multiple of {npc} ({cell_type:?})",
            owned_cells.len()
        ))
    } else if let Some(i) = owned_cells.iter().position(|&n| n >= n_global_nodes) {
        Err(format!(
            "cell {} refers to node {}, but there are {n_global_nodes} nodes",
            cell_offset + i / npc,
            owned_cells[i]
        ))
    } else {
        Ok(())
    };
    // Both tilings are checked on every rank (they are collective); a local error wins.
    let node_tiling = check_tiling(comm, nodes, "node");
    let cell_tiling = check_tiling(comm, cells, "cell");
    let group = mesh_group(k);
    let local = local
        .and(node_tiling)
        .and(cell_tiling)
        .map_err(|msg| OutputError::Invalid {
            path: path.to_path_buf(),
            msg: format!("mesh {group}: {msg}"),
        });
    let what = format!("checking mesh {group}");
    agree(comm, path, &what, fingerprint(&(npc, k)), local)?;
    Ok((nodes, cells))
}

/// Rank 0: creates the output directory and removes a stale index from an earlier run.
fn prepare_dir(dir: &Path, xdmf_path: &Path) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(|source| OutputError::Io {
        action: "create directory",
        path: dir.to_path_buf(),
        source,
    })?;
    match std::fs::remove_file(xdmf_path) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(OutputError::Io {
            action: "remove stale index",
            path: xdmf_path.to_path_buf(),
            source: e,
        }),
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests;
