//! METIS partitions and DOF maps on gmsh meshes.

mod common;

use common::*;
use porofrac_mesh::{partition_cells, DofMap, Field, Mesh, PartitionStats, Support};

const SQUARE: &str = r#"
DefineConstant[ lc = 0.25 ];
Point(1) = {0, 0, 0, lc}; Point(2) = {1, 0, 0, lc}; Point(3) = {1, 1, 0, lc}; Point(4) = {0, 1, 0, lc};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};
Curve Loop(1) = {1, 2, 3, 4}; Plane Surface(1) = {1};
Physical Surface("domain") = {1};
Physical Curve("boundary") = {1, 2, 3, 4};
"#;

fn box_geo(h: f64) -> String {
    format!(
        r#"
SetFactory("OpenCASCADE");
Box(1) = {{0, 0, 0, 1, 1, 1}};
Mesh.MeshSizeMax = {h};
Physical Volume("solid") = {{1}};
Physical Surface("bottom") = {{5}};
"#
    )
}

#[test]
fn partition_of_a_gmsh_box_into_3() {
    let dir = tempfile::tempdir().unwrap();
    let m = mesh(dir.path(), "box", &box_geo(0.12), 1);
    assert!(m.cells.len() > 2000, "{} cells", m.cells.len());
    let a = partition_cells(&m, 3).unwrap();
    let b = partition_cells(&m, 3).unwrap();
    assert_eq!(a, b, "not deterministic");
    let s = PartitionStats::new(&a, 3);
    assert!(s.cells_per_part.iter().all(|&n| n > 0), "{s}");
    assert!(s.imbalance < 1.1, "{s}");
    assert_eq!(partition_cells(&m, 1).unwrap(), vec![0; m.cells.len()]);
}

fn check_all(m: &Mesh, fields: Vec<Field>) {
    for nranks in 1..=3 {
        let part = partition_cells(m, nranks).unwrap();
        let dm = DofMap::new(m, &part, nranks, fields.clone());
        check_dofmap(m, &part, &dm);
        let mut off_diagonal = 0;
        for r in 0..nranks {
            let (d, o) = dm.preallocation(m, r);
            let (bd, bo) = brute_force_preallocation(m, &dm, r);
            assert_eq!(d, bd, "d_nnz, rank {r} of {nranks}");
            assert_eq!(o, bo, "o_nnz, rank {r} of {nranks}");
            off_diagonal += o.iter().sum::<usize>();
            if nranks > 1 {
                assert!(!dm.ghost_dofs(m, &part, r).is_empty() || r == 0);
            }
        }
        // with several ranks, some coupling crosses rank boundaries
        assert_eq!(off_diagonal > 0, nranks > 1, "{nranks} ranks");
    }
}

#[test]
fn dofmap_square_tri6_p2_vector_p1_scalar() {
    let dir = tempfile::tempdir().unwrap();
    let m = mesh(dir.path(), "square", SQUARE, 2);
    assert!(m.cells.len() > 20);
    check_all(&m, taylor_hood(2));
}

#[test]
fn dofmap_box_tet10_u_p_t() {
    let dir = tempfile::tempdir().unwrap();
    let m = mesh(dir.path(), "box", &box_geo(0.4), 2);
    assert!(m.cells.len() > 30);
    let mut f = taylor_hood(3);
    f.push(Field::new("T", 1, Support::Vertices));
    check_all(&m, f);
}

/// Rank 0's owned rows: a row owned by rank 0 also gets columns from cells of rank 1
/// (the node is on the partition boundary) - those must be counted.
#[test]
fn boundary_rows_count_other_ranks_cells() {
    let dir = tempfile::tempdir().unwrap();
    let m = mesh(dir.path(), "square", SQUARE, 2);
    let part = partition_cells(&m, 2).unwrap();
    let dm = DofMap::new(&m, &part, 2, taylor_hood(2));
    let (d, o) = dm.preallocation(&m, 0);
    let (bd, bo) = brute_force_preallocation(&m, &dm, 0);
    assert_eq!((d.clone(), o.clone()), (bd, bo));
    // some rank-0 row must couple to rank-1 dofs
    assert!(o.iter().any(|&x| x > 0));
    // and the total row length of a node on the boundary exceeds what rank 0's cells
    // alone give
    let (off, adj) = m.node_cells();
    let shared = (0..m.coords.len())
        .find(|&n| dm.node_owner(n) == 0 && adj[off[n]..off[n + 1]].iter().any(|&c| part[c] == 1))
        .expect("a shared node");
    let row = dm.dof(0, shared, 0).unwrap();
    let mut only_rank0 = std::collections::BTreeSet::new();
    let mut out = Vec::new();
    for &c in &adj[off[shared]..off[shared + 1]] {
        if part[c] == 0 {
            for fi in 0..2 {
                dm.cell_dofs(fi, &m, c, &mut out);
                only_rank0.extend(out.iter().copied());
            }
        }
    }
    assert!(d[row] + o[row] > only_rank0.len());
}
