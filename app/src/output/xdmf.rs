//! XDMF 3 index document: an in-memory description of the time series and its rendering to XML.
//!
//! The document is a `Temporal` collection with one `Uniform` grid per output step. Every grid
//! repeats the `DataItem` references to the HDF5 geometry and topology of the mesh it uses
//! (`/mesh` or `/mesh_<k>`), so every grid is self-contained and a topology change simply points
//! later grids at another mesh group. HDF5 references are `<file name>:<h5 path>` with the file
//! name relative to the `.xdmf`, so the output folder can be moved.
//!
//! Nothing here touches MPI or HDF5; rank 0 renders the document and writes it atomically with
//! [`write_atomic`].

use std::fmt::Write as _;
use std::fs::{self, File};
use std::io::Write as _;
use std::path::{Path, PathBuf};

/// Bytes per topology entry: PETSc writes connectivity as its integer type (`PetscInt`, 4 in
/// Debian's build).
const TOPOLOGY_PRECISION: usize = std::mem::size_of::<petsc::Int>();

/// A mesh stored in the HDF5 file (geometry and topology datasets under one group).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct MeshRef {
    /// HDF5 group path, e.g. `/mesh` or `/mesh_1`.
    pub group: String,
    /// XDMF topology type, e.g. `Tetrahedron_10`.
    pub topology_type: &'static str,
    /// Nodes per cell.
    pub nodes_per_cell: usize,
    /// Global number of nodes.
    pub n_nodes: usize,
    /// Global number of cells.
    pub n_cells: usize,
}

/// Where an attribute lives.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Center {
    Node,
    Cell,
}

impl Center {
    fn xdmf(self) -> &'static str {
        match self {
            Center::Node => "Node",
            Center::Cell => "Cell",
        }
    }
}

/// One attribute (field) of one step.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct FieldRef {
    pub name: String,
    pub center: Center,
    pub ncomp: usize,
    /// HDF5 dataset path, e.g. `/step_3/displacement`.
    pub dataset: String,
}

/// One completed output step.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct StepRef {
    pub index: usize,
    pub time: f64,
    /// Index into [`Document::meshes`].
    pub mesh: usize,
    pub fields: Vec<FieldRef>,
}

/// The whole XDMF document.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Document {
    /// Name of the collection (the case name).
    pub name: String,
    /// HDF5 file name relative to the `.xdmf` (no directory part).
    pub h5_file: String,
    pub meshes: Vec<MeshRef>,
    pub steps: Vec<StepRef>,
}

/// XDMF `AttributeType` for a number of components.
pub(crate) fn attribute_type(ncomp: usize) -> Option<&'static str> {
    match ncomp {
        1 => Some("Scalar"),
        3 => Some("Vector"),
        6 => Some("Tensor6"),
        9 => Some("Tensor"),
        _ => None,
    }
}

/// Escapes text for use inside XML attribute values and element content.
fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}

/// `Dimensions` of a dataset with `rows` rows of `ncomp` components (scalars are 1-D).
fn dims(rows: usize, ncomp: usize) -> String {
    if ncomp == 1 {
        format!("{rows}")
    } else {
        format!("{rows} {ncomp}")
    }
}

impl Document {
    /// Renders the document as XDMF 3 XML.
    pub fn render(&self) -> String {
        let h5 = escape(&self.h5_file);
        let mut x = String::new();
        // `write!` into a String cannot fail.
        let _ = writeln!(x, r#"<?xml version="1.0" encoding="utf-8"?>"#);
        let _ = writeln!(
            x,
            r#"<Xdmf Version="3.0" xmlns:xi="http://www.w3.org/2001/XInclude">"#
        );
        let _ = writeln!(x, "  <Domain>");
        let _ = writeln!(
            x,
            r#"    <Grid Name="{}" GridType="Collection" CollectionType="Temporal">"#,
            escape(&self.name)
        );
        for step in &self.steps {
            let mesh = &self.meshes[step.mesh];
            let _ = writeln!(
                x,
                r#"      <Grid Name="step_{}" GridType="Uniform">"#,
                step.index
            );
            // `{:?}` prints the shortest representation that round-trips (exponent when large or
            // small), which every XDMF reader parses.
            let _ = writeln!(x, r#"        <Time Value="{:?}"/>"#, step.time);
            let _ = writeln!(
                x,
                r#"        <Topology TopologyType="{}" NumberOfElements="{}" NodesPerElement="{}">"#,
                mesh.topology_type, mesh.n_cells, mesh.nodes_per_cell
            );
            let _ = writeln!(
                x,
                r#"          <DataItem Dimensions="{} {}" NumberType="Int" Precision="{}" Format="HDF">{}:{}/topology</DataItem>"#,
                mesh.n_cells,
                mesh.nodes_per_cell,
                TOPOLOGY_PRECISION,
                h5,
                escape(&mesh.group)
            );
            let _ = writeln!(x, "        </Topology>");
            let _ = writeln!(x, r#"        <Geometry GeometryType="XYZ">"#);
            let _ = writeln!(
                x,
                r#"          <DataItem Dimensions="{} 3" NumberType="Float" Precision="8" Format="HDF">{}:{}/geometry</DataItem>"#,
                mesh.n_nodes,
                h5,
                escape(&mesh.group)
            );
            let _ = writeln!(x, "        </Geometry>");
            for f in &step.fields {
                let rows = match f.center {
                    Center::Node => mesh.n_nodes,
                    Center::Cell => mesh.n_cells,
                };
                let _ = writeln!(
                    x,
                    r#"        <Attribute Name="{}" AttributeType="{}" Center="{}">"#,
                    escape(&f.name),
                    attribute_type(f.ncomp).unwrap_or("Matrix"),
                    f.center.xdmf()
                );
                let _ = writeln!(
                    x,
                    r#"          <DataItem Dimensions="{}" NumberType="Float" Precision="8" Format="HDF">{}:{}</DataItem>"#,
                    dims(rows, f.ncomp),
                    h5,
                    escape(&f.dataset)
                );
                let _ = writeln!(x, "        </Attribute>");
            }
            let _ = writeln!(x, "      </Grid>");
        }
        let _ = writeln!(x, "    </Grid>");
        let _ = writeln!(x, "  </Domain>");
        let _ = writeln!(x, "</Xdmf>");
        x
    }
}

/// A failed step of [`write_atomic`]: what was being done, to which path, and the I/O error.
#[derive(Debug)]
pub(crate) struct AtomicWriteError {
    pub action: &'static str,
    pub path: PathBuf,
    pub source: std::io::Error,
}

/// Replaces `path` with `contents` so that a reader sees either the old or the new file, never
/// a partial one: writes `<path>.tmp`, fsyncs it, renames it over `path`, then fsyncs the
/// directory (best effort). On failure the temporary file is removed and `path` is untouched.
pub(crate) fn write_atomic(path: &Path, contents: &[u8]) -> Result<(), AtomicWriteError> {
    let mut tmp_name = path.as_os_str().to_owned();
    tmp_name.push(".tmp");
    let tmp = PathBuf::from(tmp_name);
    let fail = |action, p: &Path, source| AtomicWriteError {
        action,
        path: p.to_path_buf(),
        source,
    };
    let result = (|| {
        let mut f = File::create(&tmp).map_err(|e| fail("create", &tmp, e))?;
        f.write_all(contents).map_err(|e| fail("write", &tmp, e))?;
        f.sync_all().map_err(|e| fail("fsync", &tmp, e))?;
        drop(f);
        fs::rename(&tmp, path).map_err(|e| fail("rename into place", path, e))
    })();
    if result.is_err() {
        // Only remove a regular file we may have created; never a directory in the way.
        if fs::symlink_metadata(&tmp).is_ok_and(|m| m.is_file()) {
            let _ = fs::remove_file(&tmp);
        }
        return result;
    }
    // Make the rename durable. Not all file systems allow opening a directory; ignore that.
    if let Some(dir) = path.parent() {
        let dir = if dir.as_os_str().is_empty() {
            Path::new(".")
        } else {
            dir
        };
        if let Ok(d) = File::open(dir) {
            let _ = d.sync_all();
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn doc() -> Document {
        Document {
            name: "a&b".into(),
            h5_file: "a&b.h5".into(),
            meshes: vec![MeshRef {
                group: "/mesh".into(),
                topology_type: "Triangle_6",
                nodes_per_cell: 6,
                n_nodes: 9,
                n_cells: 2,
            }],
            steps: vec![StepRef {
                index: 0,
                time: 1e-7,
                mesh: 0,
                fields: vec![
                    FieldRef {
                        name: "pressure".into(),
                        center: Center::Node,
                        ncomp: 1,
                        dataset: "/step_0/pressure".into(),
                    },
                    FieldRef {
                        name: "stress".into(),
                        center: Center::Cell,
                        ncomp: 9,
                        dataset: "/step_0/stress".into(),
                    },
                ],
            }],
        }
    }

    #[test]
    fn renders_expected_elements() {
        let x = doc().render();
        assert!(
            x.contains(r#"<Grid Name="a&amp;b" GridType="Collection" CollectionType="Temporal">"#)
        );
        assert!(x.contains(r#"<Time Value="1e-7"/>"#));
        assert!(x.contains(r#"Dimensions="2 6" NumberType="Int" Precision="4" Format="HDF">a&amp;b.h5:/mesh/topology<"#));
        assert!(x.contains(r#"Dimensions="9" NumberType="Float" Precision="8" Format="HDF">a&amp;b.h5:/step_0/pressure<"#));
        assert!(x.contains(r#"<Attribute Name="stress" AttributeType="Tensor" Center="Cell">"#));
        assert_eq!(x.matches("<Grid ").count(), 2);
        assert_eq!(x.matches("</Grid>").count(), 2);
    }

    #[test]
    fn atomic_write_keeps_old_file_on_failure() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("x.xdmf");
        write_atomic(&path, b"old").unwrap();
        assert_eq!(fs::read(&path).unwrap(), b"old");
        // A directory squatting on the temporary name makes the write fail.
        fs::create_dir(dir.path().join("x.xdmf.tmp")).unwrap();
        let err = write_atomic(&path, b"new").unwrap_err();
        assert_eq!(err.action, "create");
        assert!(err.path.ends_with("x.xdmf.tmp"));
        assert_eq!(fs::read(&path).unwrap(), b"old");
        assert!(dir.path().join("x.xdmf.tmp").is_dir());
    }
}
