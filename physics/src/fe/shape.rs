//! Lagrange basis functions and reference nodes of the [`CellKind`]s. The topology
//! (gmsh node order, edges, facets) is `porofrac-mesh`'s; this module adds what the
//! elements need on top of it.
//!
//! Reference elements: the point `0`, lines on `[0, 1]`, the triangle `(0,0) (1,0) (0,1)`,
//! the tetrahedron `(0,0,0) (1,0,0) (0,1,0) (0,0,1)`. Second-order kinds add one node per
//! edge at its midpoint, in the order of [`CellKind::edges`]: Tri6 nodes 3, 4, 5 on edges
//! (0,1), (1,2), (2,0); Tet10 nodes 4..9 on edges (0,1), (1,2), (2,0), (3,0), (3,2), (3,1)
//! (gmsh `MTetrahedron10`).

use porofrac_mesh::CellKind;

/// Largest number of nodes of any kind (Tet10).
pub const MAX_NODES: usize = 10;

/// Reference coordinates of the nodes of `kind` (unused coordinates are 0).
pub fn reference_nodes(kind: CellKind) -> Vec<[f64; 3]> {
    let d = kind.dim();
    let mut v: Vec<[f64; 3]> = Vec::with_capacity(kind.n_nodes());
    v.push([0.0; 3]);
    for i in 0..d {
        let mut p = [0.0; 3];
        p[i] = 1.0;
        v.push(p);
    }
    if kind.order() == 2 {
        for &[a, b] in kind.edges() {
            let (pa, pb) = (v[a], v[b]);
            v.push([
                0.5 * (pa[0] + pb[0]),
                0.5 * (pa[1] + pb[1]),
                0.5 * (pa[2] + pb[2]),
            ]);
        }
    }
    v
}

/// Barycentric coordinates `L` (length `dim+1`) at reference point `xi` and their
/// (constant) reference gradients.
fn barycentric(kind: CellKind, xi: &[f64; 3]) -> ([f64; 4], [[f64; 3]; 4]) {
    let d = kind.dim();
    let mut l = [0.0; 4];
    let mut dl = [[0.0; 3]; 4];
    l[0] = 1.0 - xi[..d].iter().sum::<f64>();
    for i in 0..d {
        l[i + 1] = xi[i];
        dl[0][i] = -1.0;
        dl[i + 1][i] = 1.0;
    }
    (l, dl)
}

/// Basis function values of `kind` at reference point `xi` into `n` (length
/// `kind.n_nodes()`).
pub fn shape_values(kind: CellKind, xi: &[f64; 3], n: &mut [f64]) {
    let (l, _) = barycentric(kind, xi);
    let nv = kind.n_vertices();
    if kind.order() == 1 {
        n[..nv].copy_from_slice(&l[..nv]);
        return;
    }
    for i in 0..nv {
        n[i] = l[i] * (2.0 * l[i] - 1.0);
    }
    for (e, &[a, b]) in kind.edges().iter().enumerate() {
        n[nv + e] = 4.0 * l[a] * l[b];
    }
}

/// Reference gradients `dN/dxi` of `kind` at `xi` into `dn` (length `kind.n_nodes()`;
/// components beyond `dim()` are 0).
pub fn shape_gradients(kind: CellKind, xi: &[f64; 3], dn: &mut [[f64; 3]]) {
    let (l, dl) = barycentric(kind, xi);
    let nv = kind.n_vertices();
    if kind.order() == 1 {
        dn[..nv].copy_from_slice(&dl[..nv]);
        return;
    }
    for i in 0..nv {
        let s = 4.0 * l[i] - 1.0;
        dn[i] = [s * dl[i][0], s * dl[i][1], s * dl[i][2]];
    }
    for (e, &[a, b]) in kind.edges().iter().enumerate() {
        let g = &mut dn[nv + e];
        for k in 0..3 {
            g[k] = 4.0 * (l[b] * dl[a][k] + l[a] * dl[b][k]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample_points(s: CellKind) -> Vec<[f64; 3]> {
        let mut pts = reference_nodes(s);
        let extra: &[[f64; 3]] = match s.dim() {
            0 => &[],
            1 => &[[0.13, 0.0, 0.0], [0.71, 0.0, 0.0]],
            2 => &[[0.21, 0.33, 0.0], [0.6, 0.1, 0.0]],
            _ => &[[0.11, 0.23, 0.31], [0.5, 0.2, 0.15]],
        };
        pts.extend_from_slice(extra);
        pts
    }

    #[test]
    fn partition_of_unity_and_zero_gradient_sum() {
        for s in CellKind::ALL {
            let mut n = vec![0.0; s.n_nodes()];
            let mut dn = vec![[0.0; 3]; s.n_nodes()];
            for xi in sample_points(s) {
                shape_values(s, &xi, &mut n);
                shape_gradients(s, &xi, &mut dn);
                assert!((n.iter().sum::<f64>() - 1.0).abs() < 1e-14, "{s:?}");
                for k in 0..3 {
                    let g: f64 = dn.iter().map(|d| d[k]).sum();
                    assert!(g.abs() < 1e-13, "{s:?} sum of dN/dxi_{k} = {g}");
                }
            }
        }
    }

    #[test]
    fn kronecker_at_nodes() {
        for s in CellKind::ALL {
            let nodes = reference_nodes(s);
            assert_eq!(nodes.len(), s.n_nodes());
            let mut n = vec![0.0; s.n_nodes()];
            for (i, xi) in nodes.iter().enumerate() {
                shape_values(s, xi, &mut n);
                for (j, &v) in n.iter().enumerate() {
                    let expect = if i == j { 1.0 } else { 0.0 };
                    assert!((v - expect).abs() < 1e-14, "{s:?} N_{j}(node {i}) = {v}");
                }
            }
        }
    }

    #[test]
    fn gradients_match_finite_differences() {
        // Central differences are exact for quadratics up to rounding: error ~ eps/h ~ 1e-10.
        let h = 1e-6;
        for s in CellKind::ALL {
            let nn = s.n_nodes();
            let (mut np, mut nm) = (vec![0.0; nn], vec![0.0; nn]);
            let mut dn = vec![[0.0; 3]; nn];
            for xi in sample_points(s) {
                shape_gradients(s, &xi, &mut dn);
                for k in 0..s.dim() {
                    let (mut xp, mut xm) = (xi, xi);
                    xp[k] += h;
                    xm[k] -= h;
                    shape_values(s, &xp, &mut np);
                    shape_values(s, &xm, &mut nm);
                    for a in 0..nn {
                        let fd = (np[a] - nm[a]) / (2.0 * h);
                        assert!((fd - dn[a][k]).abs() < 1e-8, "{s:?} dN_{a}/dxi_{k}");
                    }
                }
            }
        }
    }

    #[test]
    fn gmsh_ids_and_facets() {
        for s in CellKind::ALL {
            assert_eq!(CellKind::from_gmsh_type(s.gmsh_type()), Some(s));
            if let Some(f) = s.facet_kind() {
                assert_eq!(s.facets().len(), s.dim() + 1);
                for nodes in s.facets() {
                    assert_eq!(nodes.len(), f.n_nodes());
                }
            }
        }
        let max = CellKind::ALL.iter().map(|k| k.n_nodes()).max();
        assert_eq!(max, Some(MAX_NODES));
        // Tet10 mid-edge nodes sit at the midpoints of the listed edges.
        let r = reference_nodes(CellKind::Tet10);
        assert_eq!(r[7], [0.0, 0.0, 0.5]); // edge (3,0)
        assert_eq!(r[8], [0.0, 0.5, 0.5]); // edge (3,2)
        assert_eq!(r[9], [0.5, 0.0, 0.5]); // edge (3,1)

        // Facet mid-nodes are the cell's mid-nodes of the facet's edges.
        for s in [CellKind::Tri6, CellKind::Tet10] {
            let r = reference_nodes(s);
            let f = s.facet_kind().unwrap();
            for nodes in s.facets() {
                for (e, &[a, b]) in f.edges().iter().enumerate() {
                    let m = r[nodes[f.n_vertices() + e]];
                    let (pa, pb) = (r[nodes[a]], r[nodes[b]]);
                    for k in 0..3 {
                        assert_eq!(m[k], 0.5 * (pa[k] + pb[k]));
                    }
                }
            }
        }
    }
}
