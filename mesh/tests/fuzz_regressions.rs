//! Inputs found by the `msh` fuzz target (fuzz/, see fuzz/README.md) that once panicked,
//! aborted or ran away; each must now give a clear error naming the file. The inputs are the
//! files of fuzz/regressions/msh/.

use std::path::Path;

use porofrac_mesh::{Mesh, MeshError};

/// The file `fuzz/regressions/msh/<name>`, parsed as if read from `<name>`; its error message.
fn error_of(name: &str) -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../fuzz/regressions/msh")
        .join(name);
    let bytes = std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let e = match Mesh::parse_msh(&bytes, name) {
        Ok(_) => panic!("{name} gave a mesh, expected an error"),
        Err(e) => e,
    };
    let message = e.to_string();
    assert!(
        message.starts_with(&format!("{name}: ")),
        "the message names the file: {message}"
    );
    // read_msh reads the file and gives the same error, naming the path it was given
    let read = Mesh::read_msh(&path).expect_err("the same error from the file");
    assert_eq!(
        read.to_string(),
        e.to_string().replacen(name, &path.display().to_string(), 1)
    );
    assert!(matches!(
        e,
        MeshError::Format { .. } | MeshError::Content { .. }
    ));
    message
}

/// mshio 0.4.2 computes `numNodes - 1` from the `$Nodes` header: 0 nodes overflowed (a panic
/// with overflow checks). Found by the fuzzer in a binary file.
#[test]
fn nodes_count_zero_binary() {
    let m = error_of("nodes-count-zero-bin.msh");
    assert!(
        m.contains("$Nodes: the section header announces 0 nodes"),
        "{m}"
    );
}

/// The same in an ascii file (`$Nodes` header `1 0 1 1`).
#[test]
fn nodes_count_zero_ascii() {
    let m = error_of("nodes-count-zero.msh");
    assert!(
        m.contains("$Nodes: the section header announces 0 nodes"),
        "{m}"
    );
}

/// And in `$Elements` (`numElements - 1`).
#[test]
fn elements_count_zero_ascii() {
    let m = error_of("elements-count-zero.msh");
    assert!(
        m.contains("$Elements: the section header announces 0 elements"),
        "{m}"
    );
}

/// Every kept input gives a mesh or an error, never a panic.
#[test]
fn every_regression_input_is_handled() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../fuzz/regressions/msh");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        let bytes = std::fs::read(&path).unwrap();
        if let Err(e) = Mesh::parse_msh(&bytes, &path) {
            assert!(!e.to_string().is_empty());
        }
        n += 1;
    }
    assert!(n >= 3, "{n} inputs in {}", dir.display());
}

/// Node tags 0 and u64::MAX in one `$Nodes` block: the tag span `max - min + 1` overflowed
/// (a panic with overflow checks; an index out of bounds without). Found reading the tag map
/// while writing the `msh` target, confirmed with its binary. Such tags now go to the sparse
/// map, and the file reads (its one line element spans both nodes).
#[test]
fn node_tags_spanning_u64() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../fuzz/regressions/msh/node-tags-span-u64.msh");
    let m = Mesh::read_msh(&path).unwrap();
    assert_eq!(m.dim, 1);
    assert_eq!(m.cells.len(), 1);
    // nodes compacted by increasing tag: tag 0 first
    assert_eq!(m.coords, vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]]);
}
