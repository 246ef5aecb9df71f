//! XDMF 3 index document: an in-memory description of the time series and its rendering to XML.
//!
//! The document is a `Temporal` collection with one `Uniform` grid per output step. Every grid
//! repeats the `DataItem` references to the HDF5 geometry and topology of the mesh it uses
//! (`/mesh` or `/mesh_<k>`), so every grid is self-contained and a topology change simply points
//! later grids at another mesh group. HDF5 references are `<file name>:<h5 path>` with the file
//! name relative to the `.xdmf`, so the output folder can be moved.
//!
//! Once some step has a crack grid, a second `Temporal` collection named `crack` comes *before*
//! the bulk collection in the `Domain` (ParaView shows the two as blocks of a multiblock data
//! set). It has one grid `crack_<s>` per step, at the same times as the bulk grids: the step's
//! interface cells, or an empty placeholder (`NumberOfElements="0"`, no data) for a step without
//! crack cells. The order and the placeholders are what the readers need (checked with
//! ParaView 5.11 and meshio 5): meshio's `TimeSeriesReader` reads the *last* collection of the
//! domain, so the bulk must come last; ParaView's XDMF 2 reader reports no time steps at all
//! when the first collection lacks some of the times; and an empty grid must carry no
//! `DataItem` (a zero-size dataset crashes ParaView's Xdmf3 readers, zero-size inline data its
//! XDMF 2 reader) and `GeometryType="None"` (else the Xdmf3 readers print a warning).
//!
//! Nothing here touches MPI or HDF5; rank 0 renders the document and writes it atomically with
//! [`write_atomic`].

use serde::{Deserialize, Serialize};
use std::fmt::Write as _;
use std::fs::{self, File};
use std::io::Write as _;
use std::path::{Path, PathBuf};

/// Bytes per topology entry: PETSc writes connectivity as its integer type (`PetscInt`, 4 in
/// Debian's build).
const TOPOLOGY_PRECISION: usize = std::mem::size_of::<petsc::Int>();

/// A mesh stored in the HDF5 file (geometry and topology datasets under one group).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(crate) struct MeshRef {
    /// HDF5 group path, e.g. `/mesh` or `/mesh_1`.
    pub group: String,
    /// XDMF topology type, e.g. `Tetrahedron_10`.
    pub topology_type: String,
    /// Nodes per cell.
    pub nodes_per_cell: usize,
    /// Global number of nodes.
    pub n_nodes: usize,
    /// Global number of cells.
    pub n_cells: usize,
}

/// Where an attribute lives.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(crate) struct FieldRef {
    pub name: String,
    pub center: Center,
    pub ncomp: usize,
    /// HDF5 dataset path, e.g. `/step_3/displacement`.
    pub dataset: String,
}

/// The crack grid of one step: interface cells, each with its own nodes (cell `e` uses nodes
/// `e * nodes_per_cell ..`), and their cell fields.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(crate) struct CrackRef {
    /// HDF5 group holding `geometry`, `topology` and the fields, e.g. `/crack/step_3`.
    pub group: String,
    /// XDMF topology type, e.g. `Edge_3`.
    pub topology_type: String,
    /// Nodes per cell.
    pub nodes_per_cell: usize,
    /// Global number of cells (> 0).
    pub n_cells: usize,
    /// Cell fields (`Center::Cell`).
    pub fields: Vec<FieldRef>,
}

/// One completed output step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(crate) struct StepRef {
    pub index: usize,
    pub time: f64,
    /// Index into [`Document::meshes`].
    pub mesh: usize,
    pub fields: Vec<FieldRef>,
    /// The step's crack grid; `None` when the step has no crack cells.
    pub crack: Option<CrackRef>,
}

/// The whole XDMF document.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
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

/// The mesh part of one uniform grid.
struct GridMesh<'a> {
    topology_type: &'a str,
    nodes_per_cell: usize,
    n_cells: usize,
    n_nodes: usize,
    /// HDF5 group with `geometry` and `topology` (`None`: an empty grid without data).
    group: Option<&'a str>,
}

/// Renders one `Uniform` grid at `time` with its attributes (8 spaces of indentation for its
/// children).
fn uniform_grid(
    x: &mut String,
    h5: &str,
    name: &str,
    time: f64,
    mesh: &GridMesh,
    fields: &[FieldRef],
) {
    // `write!` into a String cannot fail.
    let _ = writeln!(
        x,
        r#"      <Grid Name="{}" GridType="Uniform">"#,
        escape(name)
    );
    // `{:?}` prints the shortest representation that round-trips (exponent when large or
    // small), which every XDMF reader parses.
    let _ = writeln!(x, r#"        <Time Value="{time:?}"/>"#);
    let Some(group) = mesh.group else {
        let _ = writeln!(
            x,
            r#"        <Topology TopologyType="{}" NumberOfElements="0" NodesPerElement="{}"/>"#,
            mesh.topology_type, mesh.nodes_per_cell
        );
        let _ = writeln!(x, r#"        <Geometry GeometryType="None"/>"#);
        let _ = writeln!(x, "      </Grid>");
        return;
    };
    let group = escape(group);
    let _ = writeln!(
        x,
        r#"        <Topology TopologyType="{}" NumberOfElements="{}" NodesPerElement="{}">"#,
        mesh.topology_type, mesh.n_cells, mesh.nodes_per_cell
    );
    let _ = writeln!(
        x,
        r#"          <DataItem Dimensions="{} {}" NumberType="Int" Precision="{}" Format="HDF">{}:{}/topology</DataItem>"#,
        mesh.n_cells, mesh.nodes_per_cell, TOPOLOGY_PRECISION, h5, group
    );
    let _ = writeln!(x, "        </Topology>");
    let _ = writeln!(x, r#"        <Geometry GeometryType="XYZ">"#);
    let _ = writeln!(
        x,
        r#"          <DataItem Dimensions="{} 3" NumberType="Float" Precision="8" Format="HDF">{}:{}/geometry</DataItem>"#,
        mesh.n_nodes, h5, group
    );
    let _ = writeln!(x, "        </Geometry>");
    for f in fields {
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
        // The crack collection first, the bulk last (see the module documentation).
        if let Some(first) = self.steps.iter().find_map(|s| s.crack.as_ref()) {
            let _ = writeln!(
                x,
                r#"    <Grid Name="crack" GridType="Collection" CollectionType="Temporal">"#
            );
            for step in &self.steps {
                let name = format!("crack_{}", step.index);
                let (mesh, fields) = match &step.crack {
                    Some(c) => (
                        GridMesh {
                            topology_type: &c.topology_type,
                            nodes_per_cell: c.nodes_per_cell,
                            n_cells: c.n_cells,
                            n_nodes: c.n_cells * c.nodes_per_cell,
                            group: Some(&c.group),
                        },
                        &c.fields[..],
                    ),
                    None => (
                        GridMesh {
                            topology_type: &first.topology_type,
                            nodes_per_cell: first.nodes_per_cell,
                            n_cells: 0,
                            n_nodes: 0,
                            group: None,
                        },
                        &[][..],
                    ),
                };
                uniform_grid(&mut x, &h5, &name, step.time, &mesh, fields);
            }
            let _ = writeln!(x, "    </Grid>");
        }
        let _ = writeln!(
            x,
            r#"    <Grid Name="{}" GridType="Collection" CollectionType="Temporal">"#,
            escape(&self.name)
        );
        for step in &self.steps {
            let mesh = &self.meshes[step.mesh];
            let grid = GridMesh {
                topology_type: &mesh.topology_type,
                nodes_per_cell: mesh.nodes_per_cell,
                n_cells: mesh.n_cells,
                n_nodes: mesh.n_nodes,
                group: Some(&mesh.group),
            };
            let name = format!("step_{}", step.index);
            uniform_grid(&mut x, &h5, &name, step.time, &grid, &step.fields);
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
                topology_type: "Triangle_6".into(),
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
                crack: None,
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
        assert!(
            !x.contains("crack"),
            "no crack collection without crack grids"
        );
    }

    #[test]
    fn crack_collection_comes_first_with_placeholders() {
        let mut d = doc();
        let mut step1 = d.steps[0].clone();
        step1.index = 1;
        step1.time = 2.0;
        step1.crack = Some(CrackRef {
            group: "/crack/step_1".into(),
            topology_type: "Edge_3".into(),
            nodes_per_cell: 3,
            n_cells: 4,
            fields: vec![FieldRef {
                name: "opening".into(),
                center: Center::Cell,
                ncomp: 1,
                dataset: "/crack/step_1/opening".into(),
            }],
        });
        d.steps.push(step1);
        let x = d.render();
        let crack = x
            .find(r#"<Grid Name="crack" GridType="Collection" CollectionType="Temporal">"#)
            .expect("crack collection");
        let bulk = x
            .find(r#"<Grid Name="a&amp;b" GridType="Collection""#)
            .unwrap();
        assert!(crack < bulk, "the bulk collection must come last (meshio)");
        // Step 0 has no crack: an empty placeholder at its time, without data.
        let placeholder = [
            r#"      <Grid Name="crack_0" GridType="Uniform">"#,
            r#"        <Time Value="1e-7"/>"#,
            r#"        <Topology TopologyType="Edge_3" NumberOfElements="0" NodesPerElement="3"/>"#,
            r#"        <Geometry GeometryType="None"/>"#,
            r#"      </Grid>"#,
        ];
        assert!(x.contains(&(placeholder.join("\n") + "\n")), "{x}");
        assert!(x.contains(
            r#"<Topology TopologyType="Edge_3" NumberOfElements="4" NodesPerElement="3">"#
        ));
        assert!(x.contains(r#"Dimensions="4 3" NumberType="Int" Precision="4" Format="HDF">a&amp;b.h5:/crack/step_1/topology<"#));
        assert!(x.contains(r#"Dimensions="12 3" NumberType="Float" Precision="8" Format="HDF">a&amp;b.h5:/crack/step_1/geometry<"#));
        assert!(x.contains(r#"Dimensions="4" NumberType="Float" Precision="8" Format="HDF">a&amp;b.h5:/crack/step_1/opening<"#));
        // Two collections, two bulk grids, two crack grids.
        assert_eq!(x.matches("<Grid ").count(), 6);
        assert_eq!(x.matches("</Grid>").count(), 6);
        assert_eq!(x.matches("<Time ").count(), 4);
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
