//! Fuzz target `msh`: the gmsh msh 4.1 reader, `porofrac_mesh::Mesh::parse_msh` (what
//! `Mesh::read_msh` runs on a file's bytes: header, mshio's parse, `$PhysicalNames`, node tags,
//! the mesh build and its consistency checks), then the cheap pure queries a run makes of a mesh
//! (statistics, vertex flags, node-to-cell adjacency, group nodes, local facets).
//!
//! Any bytes must give a mesh or an error naming the file, never a panic, abort, hang or huge
//! allocation.
#![no_main]

use libfuzzer_sys::fuzz_target;
use porofrac_mesh::Mesh;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let name = Path::new("fuzz.msh");
    let mesh = match Mesh::parse_msh(data, name) {
        Ok(mesh) => mesh,
        Err(e) => {
            let message = e.to_string();
            assert!(
                message.starts_with("fuzz.msh: "),
                "the error names the file: {message}"
            );
            return;
        }
    };
    let _ = mesh.stats().to_string();
    let _ = mesh.is_vertex();
    let _ = mesh.node_cells();
    for g in &mesh.groups {
        let _ = mesh.group_nodes(g);
        let _ = mesh.group(&g.name);
        let _ = mesh.group_target(g.dim);
    }
    for f in 0..mesh.facets.len() {
        let _ = mesh.local_facet(f);
    }
});
