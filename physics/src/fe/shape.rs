//! Lagrange simplex shapes in gmsh node order, their reference nodes and basis functions.

/// The element shapes porofrac uses, with gmsh's local node order.
///
/// Reference elements: lines on `[0, 1]`, the triangle `(0,0) (1,0) (0,1)`, the
/// tetrahedron `(0,0,0) (1,0,0) (0,1,0) (0,0,1)`. Second-order shapes add one node per
/// edge at its midpoint, in the order of [`Shape::edges`]:
/// Tri6 nodes 3, 4, 5 on edges (0,1), (1,2), (2,0); Tet10 nodes 4..9 on edges
/// (0,1), (1,2), (2,0), (3,0), (3,2), (3,1) (gmsh `MTetrahedron10`).
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Shape {
    /// 2-node line (gmsh type 1).
    Line2,
    /// 3-node line (gmsh type 8): ends 0, 1, midpoint 2.
    Line3,
    /// 3-node triangle (gmsh type 2).
    Tri3,
    /// 6-node triangle (gmsh type 9).
    Tri6,
    /// 4-node tetrahedron (gmsh type 4).
    Tet4,
    /// 10-node tetrahedron (gmsh type 11).
    Tet10,
}

/// Largest number of nodes of any shape (Tet10).
pub const MAX_NODES: usize = 10;

impl Shape {
    /// All shapes.
    pub const ALL: [Shape; 6] = [
        Shape::Line2,
        Shape::Line3,
        Shape::Tri3,
        Shape::Tri6,
        Shape::Tet4,
        Shape::Tet10,
    ];

    /// Dense index `0..6` (position in [`Shape::ALL`]).
    pub fn index(self) -> usize {
        self as usize
    }

    /// Topological (and reference) dimension: 1, 2 or 3.
    pub fn dim(self) -> usize {
        match self {
            Shape::Line2 | Shape::Line3 => 1,
            Shape::Tri3 | Shape::Tri6 => 2,
            Shape::Tet4 | Shape::Tet10 => 3,
        }
    }

    /// Number of nodes.
    pub fn num_nodes(self) -> usize {
        match self {
            Shape::Line2 => 2,
            Shape::Line3 => 3,
            Shape::Tri3 => 3,
            Shape::Tri6 => 6,
            Shape::Tet4 => 4,
            Shape::Tet10 => 10,
        }
    }

    /// Number of vertices; they are local nodes `0..num_vertices()`.
    pub fn num_vertices(self) -> usize {
        self.dim() + 1
    }

    /// Polynomial order of the basis (1 or 2).
    pub fn order(self) -> usize {
        match self {
            Shape::Line3 | Shape::Tri6 | Shape::Tet10 => 2,
            _ => 1,
        }
    }

    /// The first-order shape on the same vertices (Tri6 -> Tri3, ...; identity for P1).
    /// Used for P1 fields (pressure, temperature) on a P2 geometry.
    pub fn vertex_shape(self) -> Shape {
        match self {
            Shape::Line3 => Shape::Line2,
            Shape::Tri6 => Shape::Tri3,
            Shape::Tet10 => Shape::Tet4,
            s => s,
        }
    }

    /// Shape of the facets: Tri3 -> Line2, Tri6 -> Line3, Tet4 -> Tri3, Tet10 -> Tri6;
    /// `None` for lines.
    pub fn facet_shape(self) -> Option<Shape> {
        match self {
            Shape::Line2 | Shape::Line3 => None,
            Shape::Tri3 => Some(Shape::Line2),
            Shape::Tri6 => Some(Shape::Line3),
            Shape::Tet4 => Some(Shape::Tri3),
            Shape::Tet10 => Some(Shape::Tri6),
        }
    }

    /// Local node lists of the facets, each in the node order of [`Shape::facet_shape`]
    /// (same tables as gmsh and `porofrac-mesh`). For a positively oriented cell every
    /// facet's natural normal (see [`crate::fe::FacetTabulation`]) points outward.
    /// Empty for lines.
    pub fn facets(self) -> &'static [&'static [usize]] {
        match self {
            Shape::Line2 | Shape::Line3 => &[],
            Shape::Tri3 => &[&[0, 1], &[1, 2], &[2, 0]],
            Shape::Tri6 => &[&[0, 1, 3], &[1, 2, 4], &[2, 0, 5]],
            Shape::Tet4 => &[&[0, 2, 1], &[0, 1, 3], &[0, 3, 2], &[3, 1, 2]],
            Shape::Tet10 => &[
                &[0, 2, 1, 6, 5, 4],
                &[0, 1, 3, 4, 9, 7],
                &[0, 3, 2, 7, 8, 6],
                &[3, 1, 2, 9, 5, 8],
            ],
        }
    }

    /// Vertex pairs of the edges; for second-order shapes the node of edge `e` is local
    /// node `num_vertices() + e`.
    pub fn edges(self) -> &'static [[usize; 2]] {
        match self {
            Shape::Line2 | Shape::Line3 => &[[0, 1]],
            Shape::Tri3 | Shape::Tri6 => &[[0, 1], [1, 2], [2, 0]],
            Shape::Tet4 | Shape::Tet10 => &[[0, 1], [1, 2], [2, 0], [3, 0], [3, 2], [3, 1]],
        }
    }

    /// gmsh element type id.
    pub fn gmsh_type(self) -> u32 {
        match self {
            Shape::Line2 => 1,
            Shape::Line3 => 8,
            Shape::Tri3 => 2,
            Shape::Tri6 => 9,
            Shape::Tet4 => 4,
            Shape::Tet10 => 11,
        }
    }

    /// The shape of a gmsh element type id, `None` if not supported.
    pub fn from_gmsh_type(id: u32) -> Option<Shape> {
        Shape::ALL.into_iter().find(|s| s.gmsh_type() == id)
    }

    /// Reference coordinates of the nodes (unused coordinates are 0).
    pub fn reference_nodes(self) -> Vec<[f64; 3]> {
        let d = self.dim();
        let mut v: Vec<[f64; 3]> = Vec::with_capacity(self.num_nodes());
        v.push([0.0; 3]);
        for i in 0..d {
            let mut p = [0.0; 3];
            p[i] = 1.0;
            v.push(p);
        }
        if self.order() == 2 {
            for &[a, b] in self.edges() {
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
    fn barycentric(self, xi: &[f64; 3]) -> ([f64; 4], [[f64; 3]; 4]) {
        let d = self.dim();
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

    /// Basis function values at reference point `xi` into `n` (length `num_nodes()`).
    pub fn eval(self, xi: &[f64; 3], n: &mut [f64]) {
        let (l, _) = self.barycentric(xi);
        let nv = self.num_vertices();
        if self.order() == 1 {
            n[..nv].copy_from_slice(&l[..nv]);
            return;
        }
        for i in 0..nv {
            n[i] = l[i] * (2.0 * l[i] - 1.0);
        }
        for (e, &[a, b]) in self.edges().iter().enumerate() {
            n[nv + e] = 4.0 * l[a] * l[b];
        }
    }

    /// Reference gradients `dN/dxi` at `xi` into `dn` (length `num_nodes()`; components
    /// beyond `dim()` are 0).
    pub fn eval_grad(self, xi: &[f64; 3], dn: &mut [[f64; 3]]) {
        let (l, dl) = self.barycentric(xi);
        let nv = self.num_vertices();
        if self.order() == 1 {
            dn[..nv].copy_from_slice(&dl[..nv]);
            return;
        }
        for i in 0..nv {
            let s = 4.0 * l[i] - 1.0;
            dn[i] = [s * dl[i][0], s * dl[i][1], s * dl[i][2]];
        }
        for (e, &[a, b]) in self.edges().iter().enumerate() {
            let g = &mut dn[nv + e];
            for k in 0..3 {
                g[k] = 4.0 * (l[b] * dl[a][k] + l[a] * dl[b][k]);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample_points(s: Shape) -> Vec<[f64; 3]> {
        let mut pts = s.reference_nodes();
        let extra: &[[f64; 3]] = match s.dim() {
            1 => &[[0.13, 0.0, 0.0], [0.71, 0.0, 0.0]],
            2 => &[[0.21, 0.33, 0.0], [0.6, 0.1, 0.0]],
            _ => &[[0.11, 0.23, 0.31], [0.5, 0.2, 0.15]],
        };
        pts.extend_from_slice(extra);
        pts
    }

    #[test]
    fn partition_of_unity_and_zero_gradient_sum() {
        for s in Shape::ALL {
            let mut n = vec![0.0; s.num_nodes()];
            let mut dn = vec![[0.0; 3]; s.num_nodes()];
            for xi in sample_points(s) {
                s.eval(&xi, &mut n);
                s.eval_grad(&xi, &mut dn);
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
        for s in Shape::ALL {
            let nodes = s.reference_nodes();
            assert_eq!(nodes.len(), s.num_nodes());
            let mut n = vec![0.0; s.num_nodes()];
            for (i, xi) in nodes.iter().enumerate() {
                s.eval(xi, &mut n);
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
        for s in Shape::ALL {
            let nn = s.num_nodes();
            let (mut np, mut nm) = (vec![0.0; nn], vec![0.0; nn]);
            let mut dn = vec![[0.0; 3]; nn];
            for xi in sample_points(s) {
                s.eval_grad(&xi, &mut dn);
                for k in 0..s.dim() {
                    let (mut xp, mut xm) = (xi, xi);
                    xp[k] += h;
                    xm[k] -= h;
                    s.eval(&xp, &mut np);
                    s.eval(&xm, &mut nm);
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
        for s in Shape::ALL {
            assert_eq!(Shape::from_gmsh_type(s.gmsh_type()), Some(s));
            if let Some(f) = s.facet_shape() {
                assert_eq!(s.facets().len(), s.dim() + 1);
                for nodes in s.facets() {
                    assert_eq!(nodes.len(), f.num_nodes());
                }
            }
        }
        // Tet10 mid-edge nodes sit at the midpoints of the listed edges.
        let r = Shape::Tet10.reference_nodes();
        assert_eq!(r[7], [0.0, 0.0, 0.5]); // edge (3,0)
        assert_eq!(r[8], [0.0, 0.5, 0.5]); // edge (3,2)
        assert_eq!(r[9], [0.5, 0.0, 0.5]); // edge (3,1)
                                           // Facet mid-nodes are the cell's mid-nodes of the facet's edges.
        for s in [Shape::Tri6, Shape::Tet10] {
            let r = s.reference_nodes();
            let f = s.facet_shape().unwrap();
            for nodes in s.facets() {
                for (e, &[a, b]) in f.edges().iter().enumerate() {
                    let m = r[nodes[f.num_vertices() + e]];
                    let (pa, pb) = (r[nodes[a]], r[nodes[b]]);
                    for k in 0..3 {
                        assert_eq!(m[k], 0.5 * (pa[k] + pb[k]));
                    }
                }
            }
        }
    }
}
