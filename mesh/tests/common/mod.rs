//! Helpers shared by the integration tests: meshing .geo strings with gmsh in a
//! temporary directory, geometry, and brute-force checks of DOF maps.
#![allow(dead_code)]

use std::collections::{BTreeSet, HashSet};
use std::path::{Path, PathBuf};

use porofrac_mesh::{gmsh, DofMap, Field, Mesh, Support};

/// Writes `geo` as `<dir>/<name>.geo`, meshes it (msh 4.1 ascii) and returns the .msh path.
pub fn mesh_file(dir: &Path, name: &str, geo: &str, order: usize) -> PathBuf {
    let g = dir.join(format!("{name}.geo"));
    std::fs::write(&g, geo).unwrap();
    let out = dir.join(format!("{name}.msh"));
    gmsh::mesh_geo(&g, &out, order, 1.0, &[]).unwrap();
    out
}

/// Meshes and reads.
pub fn mesh(dir: &Path, name: &str, geo: &str, order: usize) -> Mesh {
    Mesh::read_msh(mesh_file(dir, name, geo, order)).unwrap()
}

pub fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
pub fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
pub fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
pub fn norm(a: [f64; 3]) -> f64 {
    dot(a, a).sqrt()
}
pub fn mid(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        (a[0] + b[0]) / 2.0,
        (a[1] + b[1]) / 2.0,
        (a[2] + b[2]) / 2.0,
    ]
}

/// Signed area (2D) or volume (3D) of a cell's vertex simplex.
pub fn measure(m: &Mesh, c: usize) -> f64 {
    let v = m.cells.vertices(c);
    let x = |i: usize| m.coords[v[i]];
    match m.dim {
        2 => {
            let (a, b) = (sub(x(1), x(0)), sub(x(2), x(0)));
            (a[0] * b[1] - a[1] * b[0]) / 2.0
        }
        3 => dot(cross(sub(x(1), x(0)), sub(x(2), x(0))), sub(x(3), x(0))) / 6.0,
        _ => unreachable!(),
    }
}

/// Unique edges, faces (3D) and vertex count: the Euler characteristic of the mesh.
pub fn euler(m: &Mesh) -> (usize, usize, usize, usize, i64) {
    let isv = m.is_vertex();
    let v = isv.iter().filter(|&&b| b).count();
    let mut edges = HashSet::new();
    let mut faces = HashSet::new();
    for c in 0..m.cells.len() {
        let n = m.cells.nodes(c);
        for [a, b] in m.cells.kind.edges() {
            let (a, b) = (n[*a], n[*b]);
            edges.insert((a.min(b), a.max(b)));
        }
        if m.dim == 3 {
            for f in m.cells.kind.facets() {
                let mut k = [n[f[0]], n[f[1]], n[f[2]]];
                k.sort_unstable();
                faces.insert(k);
            }
        }
    }
    let (e, f, c) = (edges.len(), faces.len(), m.cells.len());
    let chi = if m.dim == 2 {
        v as i64 - e as i64 + c as i64
    } else {
        v as i64 - e as i64 + f as i64 - c as i64
    };
    (v, e, f, c, chi)
}

/// Mid-edge nodes of straight-sided cells sit at the middle of their edge.
pub fn check_mid_nodes_straight(m: &Mesh, tol: f64) {
    let k = m.cells.kind;
    for c in 0..m.cells.len() {
        let n = m.cells.nodes(c);
        for (e, [a, b]) in k.edges().iter().enumerate() {
            let d = norm(sub(
                m.coords[n[k.n_vertices() + e]],
                mid(m.coords[n[*a]], m.coords[n[*b]]),
            ));
            assert!(d < tol, "cell {c} edge {e}: mid-node off the middle by {d}");
        }
    }
}

/// Facet vertices are vertices of facet_cell, and local_facet gives the same nodes.
pub fn check_facet_cells(m: &Mesh) {
    assert_eq!(m.facet_cell.len(), m.facets.len());
    let nfv = m.facets.kind.n_vertices();
    for f in 0..m.facets.len() {
        let c = m.facet_cell[f];
        let cv = m.cells.vertices(c);
        for v in &m.facets.nodes(f)[..nfv] {
            assert!(
                cv.contains(v),
                "facet {f}: vertex {v} not in cell {c} {cv:?}"
            );
        }
        let cn = m.cells.nodes(c);
        let mut a: Vec<usize> = m.cells.kind.facets()[m.local_facet(f)]
            .iter()
            .map(|&i| cn[i])
            .collect();
        let mut b = m.facets.nodes(f).to_vec();
        a.sort_unstable();
        b.sort_unstable();
        assert_eq!(a, b, "facet {f}");
    }
}

pub fn taylor_hood(dim: usize) -> Vec<Field> {
    vec![
        Field::new("u", dim, Support::AllNodes),
        Field::new("p", 1, Support::Vertices),
    ]
}

/// All the DofMap invariants the brief asks for.
pub fn check_dofmap(m: &Mesh, part: &[usize], dm: &DofMap) {
    let nranks = dm.nranks();
    let isv = m.is_vertex();
    let mut count = vec![0usize; dm.n_global()];
    for (fi, f) in dm.fields().iter().enumerate() {
        for (n, &vertex) in isv.iter().enumerate() {
            let has = f.support == Support::AllNodes || vertex;
            for c in 0..f.ncomp {
                match dm.dof(fi, n, c) {
                    Some(d) => {
                        assert!(has, "field {fi} has a dof on unsupported node {n}");
                        count[d] += 1;
                        assert!(dm.owned_range(dm.node_owner(n)).contains(&d));
                        assert!(dm.field_owned_range(fi, dm.node_owner(n)).contains(&d));
                    }
                    None => assert!(!has, "field {fi} node {n} comp {c} has no dof"),
                }
            }
            assert_eq!(dm.dof(fi, n, f.ncomp), None);
        }
    }
    assert!(
        count.iter().all(|&c| c == 1),
        "a dof is used twice or never"
    );
    let mut next = 0;
    for r in 0..nranks {
        let range = dm.owned_range(r);
        assert_eq!(range.start, next, "gap before rank {r}");
        next = range.end;
        let mut fnext = range.start;
        for fi in 0..dm.fields().len() {
            let fr = dm.field_owned_range(fi, r);
            assert_eq!(fr.start, fnext);
            fnext = fr.end;
            assert_eq!(dm.field_owned_dofs(fi, r), fr.collect::<Vec<_>>());
        }
        assert_eq!(fnext, range.end);
    }
    assert_eq!(next, dm.n_global());
    let mut lowest = vec![usize::MAX; m.coords.len()];
    for (c, nodes) in m.cells.iter().enumerate() {
        for &n in nodes {
            lowest[n] = lowest[n].min(part[c]);
        }
    }
    for (n, &l) in lowest.iter().enumerate() {
        assert_eq!(dm.node_owner(n), l, "owner of node {n}");
    }
    let mut out = Vec::new();
    for r in 0..nranks {
        let g = dm.ghost_dofs(m, part, r);
        assert!(
            g.windows(2).all(|w| w[0] < w[1]),
            "ghosts not sorted/unique"
        );
        let owned = dm.owned_range(r);
        assert!(g.iter().all(|d| !owned.contains(d)), "a ghost is owned");
        let mut touched = BTreeSet::new();
        for c in (0..m.cells.len()).filter(|&c| part[c] == r) {
            for fi in 0..dm.fields().len() {
                dm.cell_dofs(fi, m, c, &mut out);
                touched.extend(out.iter().copied().filter(|d| !owned.contains(d)));
            }
        }
        assert_eq!(
            g,
            touched.into_iter().collect::<Vec<_>>(),
            "ghosts of rank {r}"
        );
    }
    let (new_of_old, offs) = dm.output_node_numbering();
    assert_eq!(offs.len(), nranks + 1);
    assert_eq!(*offs.last().unwrap(), m.coords.len());
    let mut seen = vec![false; m.coords.len()];
    for (n, &k) in new_of_old.iter().enumerate() {
        assert!(!seen[k], "output row {k} used twice");
        seen[k] = true;
        let r = dm.node_owner(n);
        assert!((offs[r]..offs[r + 1]).contains(&k));
        assert_eq!(dm.owned_nodes(r)[k - offs[r]], n);
    }
}

/// d_nnz / o_nnz by BTreeSet per row over all cells.
pub fn brute_force_preallocation(m: &Mesh, dm: &DofMap, rank: usize) -> (Vec<usize>, Vec<usize>) {
    let range = dm.owned_range(rank);
    let mut rows: Vec<BTreeSet<usize>> = vec![BTreeSet::new(); range.len()];
    let mut all = Vec::new();
    let mut out = Vec::new();
    for c in 0..m.cells.len() {
        all.clear();
        for fi in 0..dm.fields().len() {
            dm.cell_dofs(fi, m, c, &mut out);
            all.extend_from_slice(&out);
        }
        for &r in &all {
            if range.contains(&r) {
                rows[r - range.start].extend(all.iter().copied());
            }
        }
    }
    let d = rows
        .iter()
        .map(|s| s.iter().filter(|c| range.contains(c)).count())
        .collect();
    let o = rows
        .iter()
        .map(|s| s.iter().filter(|c| !range.contains(c)).count())
        .collect();
    (d, o)
}
