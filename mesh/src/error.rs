use std::io;
use std::path::PathBuf;

/// Errors of the mesh crate. Every error that comes from a file names the file and
/// what was wrong with it.
#[derive(Debug, thiserror::Error)]
pub enum MeshError {
    /// The file could not be read (missing, permissions, ...).
    #[error("cannot read mesh file {}: {io}", path.display())]
    Read {
        /// The mesh file.
        path: PathBuf,
        /// The underlying I/O error.
        io: io::Error,
    },
    /// The file is not a gmsh msh 4.1 file, or its msh structure could not be parsed.
    #[error("{}: not a readable gmsh msh 4.1 file: {what}", path.display())]
    Format {
        /// The mesh file.
        path: PathBuf,
        /// What was wrong.
        what: String,
    },
    /// The file parsed but its content cannot be used (no volume cells, unsupported or
    /// mixed element types, dangling node references, facets not on any cell, ...).
    #[error("{}: {what}", path.display())]
    Content {
        /// The mesh file.
        path: PathBuf,
        /// What was wrong.
        what: String,
    },
    /// A mesh built in memory ([`crate::Mesh::new`]) is inconsistent.
    #[error("invalid mesh: {what}")]
    Invalid {
        /// What was wrong.
        what: String,
    },
    /// The gmsh executable could not be started.
    #[error("could not run `{command}`: {io} (is gmsh installed? apt-get install gmsh)")]
    GmshSpawn {
        /// The command line that was tried.
        command: String,
        /// The underlying I/O error.
        io: io::Error,
    },
    /// gmsh ran but failed on a geometry, or produced no mesh.
    #[error("gmsh failed on {}: {what}", geo.display())]
    Gmsh {
        /// The `.geo` file gmsh was asked to mesh.
        geo: PathBuf,
        /// What went wrong, including gmsh's own `Error` lines.
        what: String,
    },
    /// The METIS partition failed or would leave a part empty.
    #[error("partition of {ncells} cells into {nparts} parts failed: {what}")]
    Partition {
        /// Number of cells to partition.
        ncells: usize,
        /// Number of parts asked for.
        nparts: usize,
        /// What went wrong.
        what: String,
    },
}

/// Result type of this crate.
pub type Result<T, E = MeshError> = std::result::Result<T, E>;
