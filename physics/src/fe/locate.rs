//! Locating a physical point in a cell: reference coordinates by Newton iteration on the
//! isoparametric map, and the P1 (vertex) basis values there, e.g. to find and weight a
//! point source of fluid on the pressure DOFs.

use super::tabulation::invert;
use super::{shape_gradients, shape_values, CellKind, MAX_NODES};

/// A point found inside a cell.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct LocatedPoint {
    /// Reference coordinates (unused coordinates 0).
    pub xi: [f64; 3],
    n_vertices: usize,
    vertex_values: [f64; 4],
}

impl LocatedPoint {
    /// Values at the point of the P1 basis on the cell's vertices (-), in vertex order;
    /// they sum to 1 and are all >= -tol.
    pub fn vertex_values(&self) -> &[f64] {
        &self.vertex_values[..self.n_vertices]
    }
}

/// Locate `x` (m) in the cell of kind `kind` (Tri3, Tri6, Tet4, Tet10) with node
/// coordinates `node_coords` (m, gmsh order). Returns `None` if `x` lies outside the cell
/// by more than `tol` in barycentric coordinates (e.g. 1e-10; a point on a shared facet is
/// then found in each neighbour, and the caller picks one), or if the map is degenerate.
/// Curved (P2) cells are handled by Newton iteration on their map.
pub fn locate_point(
    kind: CellKind,
    node_coords: &[[f64; 3]],
    x: &[f64; 3],
    tol: f64,
) -> Option<LocatedPoint> {
    let d = kind.dim();
    let nn = kind.n_nodes();
    if !(2..=3).contains(&d) || node_coords.len() != nn {
        return None;
    }
    let mut xi = [1.0 / (d as f64 + 1.0); 3];
    if d == 2 {
        xi[2] = 0.0;
    }
    let (mut n, mut dn) = ([0.0; MAX_NODES], [[0.0; 3]; MAX_NODES]);
    let mut converged = false;
    for _ in 0..50 {
        shape_values(kind, &xi, &mut n[..nn]);
        shape_gradients(kind, &xi, &mut dn[..nn]);
        let mut r = [0.0; 3];
        let mut j = [[0.0; 3]; 3];
        for a in 0..nn {
            for i in 0..d {
                r[i] += n[a] * node_coords[a][i];
                for k in 0..d {
                    j[i][k] += node_coords[a][i] * dn[a][k];
                }
            }
        }
        let (det, jinv) = invert(d, &j);
        if !det.is_finite() || det == 0.0 {
            return None;
        }
        let mut step = 0.0f64;
        for k in 0..d {
            let mut dxi = 0.0;
            for i in 0..d {
                dxi += jinv[k][i] * (x[i] - r[i]);
            }
            xi[k] += dxi;
            step = step.max(dxi.abs());
        }
        if step < 1e-14 {
            converged = true;
            break;
        }
    }
    if !converged {
        return None;
    }
    let lin = kind.linear();
    let mut vertex_values = [0.0; 4];
    shape_values(lin, &xi, &mut vertex_values[..lin.n_nodes()]);
    if vertex_values[..lin.n_nodes()].iter().any(|&l| l < -tol) {
        return None;
    }
    Some(LocatedPoint {
        xi,
        n_vertices: lin.n_nodes(),
        vertex_values,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fe::reference_nodes;

    #[test]
    fn finds_points_in_straight_and_curved_cells() {
        for kind in [
            CellKind::Tri3,
            CellKind::Tri6,
            CellKind::Tet4,
            CellKind::Tet10,
        ] {
            let mut nodes: Vec<[f64; 3]> = reference_nodes(kind)
                .iter()
                .map(|p| {
                    [
                        2.0 * p[0] + 0.3 * p[1] + 1.0,
                        1.5 * p[1] - 0.2 * p[2],
                        0.9 * p[2],
                    ]
                })
                .collect();
            if kind.order() == 2 {
                nodes[kind.n_vertices()][1] -= 0.05; // curve the first edge
            }
            // Map a reference point, then find it back.
            let xi0 = if kind.dim() == 2 {
                [0.2, 0.3, 0.0]
            } else {
                [0.2, 0.3, 0.1]
            };
            let nn = kind.n_nodes();
            let mut n = vec![0.0; nn];
            shape_values(kind, &xi0, &mut n);
            let mut x = [0.0; 3];
            for a in 0..nn {
                for i in 0..3 {
                    x[i] += n[a] * nodes[a][i];
                }
            }
            let p = locate_point(kind, &nodes, &x, 1e-10).unwrap();
            for k in 0..kind.dim() {
                assert!((p.xi[k] - xi0[k]).abs() < 1e-12, "{kind:?}");
            }
            let v = p.vertex_values();
            assert_eq!(v.len(), kind.n_vertices());
            assert!((v.iter().sum::<f64>() - 1.0).abs() < 1e-14);
            assert!((v[1] - xi0[0]).abs() < 1e-12 && (v[2] - xi0[1]).abs() < 1e-12);
            // A vertex gives the Kronecker values; a far point is outside.
            let p = locate_point(kind, &nodes, &nodes[1], 1e-10).unwrap();
            assert!((p.vertex_values()[1] - 1.0).abs() < 1e-12);
            assert!(locate_point(kind, &nodes, &[10.0, 10.0, 0.3], 1e-10).is_none());
        }
        assert!(locate_point(CellKind::Line2, &[[0.0; 3]; 2], &[0.0; 3], 0.0).is_none());
    }
}
