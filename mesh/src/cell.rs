use std::fmt;

/// The Lagrange cell kinds porofrac uses. Local node order is gmsh's (see the gmsh
/// manual, "Node ordering"): vertices first, then one node per edge in the order of
/// [`CellKind::edges`].
///
/// Tet10 edges (mid-node: vertices) are 4: 0-1, 5: 1-2, 6: 2-0, 7: 3-0, 8: 3-2, 9: 3-1.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum CellKind {
    /// 1-node point (gmsh type 15).
    Point1,
    /// 2-node line (gmsh type 1).
    Line2,
    /// 3-node line (gmsh type 8): vertices 0, 1, mid-node 2.
    Line3,
    /// 3-node triangle (gmsh type 2).
    Tri3,
    /// 6-node triangle (gmsh type 9): vertices 0..3, mid-edge nodes 3: 0-1, 4: 1-2, 5: 2-0.
    Tri6,
    /// 4-node tetrahedron (gmsh type 4).
    Tet4,
    /// 10-node tetrahedron (gmsh type 11).
    Tet10,
}

impl CellKind {
    /// All kinds, lowest dimension first.
    pub const ALL: [CellKind; 7] = [
        CellKind::Point1,
        CellKind::Line2,
        CellKind::Line3,
        CellKind::Tri3,
        CellKind::Tri6,
        CellKind::Tet4,
        CellKind::Tet10,
    ];

    /// Topological dimension (0 point, 1 line, 2 triangle, 3 tetrahedron).
    pub fn dim(self) -> usize {
        match self {
            CellKind::Point1 => 0,
            CellKind::Line2 | CellKind::Line3 => 1,
            CellKind::Tri3 | CellKind::Tri6 => 2,
            CellKind::Tet4 | CellKind::Tet10 => 3,
        }
    }

    /// Number of nodes (vertices plus mid-edge nodes).
    pub fn n_nodes(self) -> usize {
        match self {
            CellKind::Point1 => 1,
            CellKind::Line2 => 2,
            CellKind::Line3 => 3,
            CellKind::Tri3 => 3,
            CellKind::Tri6 => 6,
            CellKind::Tet4 => 4,
            CellKind::Tet10 => 10,
        }
    }

    /// Number of vertices (corner nodes); they are local nodes `0..n_vertices()`.
    pub fn n_vertices(self) -> usize {
        self.dim() + 1
    }

    /// Polynomial order of the geometry/Lagrange basis (1 or 2; 1 for Point1).
    pub fn order(self) -> usize {
        match self {
            CellKind::Line3 | CellKind::Tri6 | CellKind::Tet10 => 2,
            _ => 1,
        }
    }

    /// The first-order kind with the same vertices (Tri6 -> Tri3, Tet10 -> Tet4, ...).
    pub fn linear(self) -> CellKind {
        match self {
            CellKind::Line3 => CellKind::Line2,
            CellKind::Tri6 => CellKind::Tri3,
            CellKind::Tet10 => CellKind::Tet4,
            k => k,
        }
    }

    /// Kind of the facets (the (dim-1)-dimensional faces): Tri6 -> Line3, Tet10 -> Tri6,
    /// Line2 -> Point1, ...; `None` for Point1.
    pub fn facet_kind(self) -> Option<CellKind> {
        match self {
            CellKind::Point1 => None,
            CellKind::Line2 | CellKind::Line3 => Some(CellKind::Point1),
            CellKind::Tri3 => Some(CellKind::Line2),
            CellKind::Tri6 => Some(CellKind::Line3),
            CellKind::Tet4 => Some(CellKind::Tri3),
            CellKind::Tet10 => Some(CellKind::Tri6),
        }
    }

    /// Number of facets of the cell.
    pub fn n_facets(self) -> usize {
        self.facets().len()
    }

    /// Local facet node lists: for each facet, the local nodes of the cell that make it,
    /// vertices and mid-edge nodes, in the node order of [`CellKind::facet_kind`].
    ///
    /// The facets follow gmsh's face order (triangles: edges 0-1, 1-2, 2-0; tetrahedra:
    /// faces 0-2-1, 0-1-3, 0-3-2, 3-1-2). For a positively oriented cell (positive area
    /// in the xy plane, positive volume) every facet is oriented with its normal pointing
    /// out of the cell (2D: normal = edge direction rotated clockwise; 3D: right-hand
    /// rule on the facet's vertices).
    pub fn facets(self) -> &'static [&'static [usize]] {
        match self {
            CellKind::Point1 => &[],
            CellKind::Line2 | CellKind::Line3 => &[&[0], &[1]],
            CellKind::Tri3 => &[&[0, 1], &[1, 2], &[2, 0]],
            CellKind::Tri6 => &[&[0, 1, 3], &[1, 2, 4], &[2, 0, 5]],
            CellKind::Tet4 => &[&[0, 2, 1], &[0, 1, 3], &[0, 3, 2], &[3, 1, 2]],
            CellKind::Tet10 => &[
                &[0, 2, 1, 6, 5, 4],
                &[0, 1, 3, 4, 9, 7],
                &[0, 3, 2, 7, 8, 6],
                &[3, 1, 2, 9, 5, 8],
            ],
        }
    }

    /// Local vertex pairs of the edges in gmsh's order; for second-order kinds the
    /// mid-node of edge `e` is local node `n_vertices() + e`.
    pub fn edges(self) -> &'static [[usize; 2]] {
        match self {
            CellKind::Point1 => &[],
            CellKind::Line2 | CellKind::Line3 => &[[0, 1]],
            CellKind::Tri3 | CellKind::Tri6 => &[[0, 1], [1, 2], [2, 0]],
            CellKind::Tet4 | CellKind::Tet10 => &[[0, 1], [1, 2], [2, 0], [3, 0], [3, 2], [3, 1]],
        }
    }

    /// gmsh element type id (msh format "elementType").
    pub fn gmsh_type(self) -> u32 {
        match self {
            CellKind::Point1 => 15,
            CellKind::Line2 => 1,
            CellKind::Line3 => 8,
            CellKind::Tri3 => 2,
            CellKind::Tri6 => 9,
            CellKind::Tet4 => 4,
            CellKind::Tet10 => 11,
        }
    }

    /// The kind of a gmsh element type id, `None` if porofrac does not support it.
    pub fn from_gmsh_type(id: u32) -> Option<CellKind> {
        CellKind::ALL.into_iter().find(|k| k.gmsh_type() == id)
    }

    /// Short lower-case name: `point1`, `line2`, `line3`, `tri3`, `tri6`, `tet4`, `tet10`
    /// (the XDMF/VTK-independent name used in messages and `porofrac check`).
    pub fn name(self) -> &'static str {
        match self {
            CellKind::Point1 => "point1",
            CellKind::Line2 => "line2",
            CellKind::Line3 => "line3",
            CellKind::Tri3 => "tri3",
            CellKind::Tri6 => "tri6",
            CellKind::Tet4 => "tet4",
            CellKind::Tet10 => "tet10",
        }
    }

    /// Permutation of local nodes that reverses the orientation of the cell (swaps
    /// vertices 1 and 2 and the edge nodes accordingly); `new[i] = old[perm[i]]`.
    /// `None` for kinds without an orientation (points and lines).
    pub(crate) fn flip_permutation(self) -> Option<&'static [usize]> {
        match self {
            CellKind::Tri3 => Some(&[0, 2, 1]),
            CellKind::Tri6 => Some(&[0, 2, 1, 5, 4, 3]),
            CellKind::Tet4 => Some(&[0, 2, 1, 3]),
            CellKind::Tet10 => Some(&[0, 2, 1, 3, 6, 5, 4, 7, 9, 8]),
            _ => None,
        }
    }
}

impl fmt::Display for CellKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_are_consistent() {
        for k in CellKind::ALL {
            assert_eq!(CellKind::from_gmsh_type(k.gmsh_type()), Some(k));
            if k.order() == 2 {
                assert_eq!(k.n_nodes(), k.n_vertices() + k.edges().len(), "{k}");
            } else {
                assert_eq!(k.n_nodes(), k.n_vertices(), "{k}");
            }
            match k.facet_kind() {
                None => assert!(k.facets().is_empty()),
                Some(fk) => {
                    assert_eq!(fk.dim() + 1, k.dim());
                    assert_eq!(fk.order(), k.order().min(if fk.dim() == 0 { 1 } else { 2 }));
                    assert_eq!(k.n_facets(), k.dim() + 1);
                    for f in k.facets() {
                        assert_eq!(f.len(), fk.n_nodes(), "{k}");
                        // facet vertices are cell vertices, facet edge nodes edge nodes
                        for (i, &n) in f.iter().enumerate() {
                            assert_eq!(i < fk.n_vertices(), n < k.n_vertices(), "{k}");
                        }
                    }
                }
            }
        }
        assert_eq!(CellKind::from_gmsh_type(3), None);
    }

    /// Mid-edge node of each facet edge is the cell's mid-node of that edge.
    #[test]
    fn facet_mid_nodes_match_cell_edges() {
        for k in [CellKind::Tri6, CellKind::Tet10] {
            let fk = k.facet_kind().unwrap();
            let nv = k.n_vertices();
            for f in k.facets() {
                for (e, &[a, b]) in fk.edges().iter().enumerate() {
                    let (va, vb) = (f[a], f[b]);
                    let mid = f[fk.n_vertices() + e];
                    let ce = k
                        .edges()
                        .iter()
                        .position(|&[x, y]| (x, y) == (va, vb) || (x, y) == (vb, va))
                        .unwrap();
                    assert_eq!(mid, nv + ce, "{k} facet {f:?}");
                }
            }
        }
    }

    fn tet_volume(x: &[[f64; 3]]) -> f64 {
        let a = sub(x[1], x[0]);
        let b = sub(x[2], x[0]);
        let c = sub(x[3], x[0]);
        dot(cross(a, b), c) / 6.0
    }
    fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
        [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
    }
    fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    }
    fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
        a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
    }

    fn tet10_nodes() -> Vec<[f64; 3]> {
        let v = [
            [0.1, 0.0, 0.0],
            [1.0, 0.2, 0.0],
            [0.0, 1.0, 0.1],
            [0.2, 0.1, 1.0],
        ];
        let mut x = v.to_vec();
        for [a, b] in CellKind::Tet10.edges() {
            let (p, q) = (v[*a], v[*b]);
            x.push([
                (p[0] + q[0]) / 2.0,
                (p[1] + q[1]) / 2.0,
                (p[2] + q[2]) / 2.0,
            ]);
        }
        x
    }

    #[test]
    fn tet_facets_point_outward() {
        let x = tet10_nodes();
        assert!(tet_volume(&x) > 0.0);
        let centroid = [0, 1, 2, 3].iter().fold([0.0; 3], |s, &i| {
            [
                s[0] + x[i][0] / 4.0,
                s[1] + x[i][1] / 4.0,
                s[2] + x[i][2] / 4.0,
            ]
        });
        for f in CellKind::Tet10.facets() {
            let n = cross(sub(x[f[1]], x[f[0]]), sub(x[f[2]], x[f[0]]));
            assert!(
                dot(n, sub(x[f[0]], centroid)) > 0.0,
                "facet {f:?} not outward"
            );
        }
    }

    #[test]
    fn tri_facets_point_outward() {
        let x = [[0.0, 0.0, 0.0], [1.0, 0.1, 0.0], [0.2, 0.9, 0.0]];
        let c = [0.4, 1.0 / 3.0, 0.0];
        for f in CellKind::Tri3.facets() {
            let d = sub(x[f[1]], x[f[0]]);
            let n = [d[1], -d[0], 0.0];
            assert!(dot(n, sub(x[f[0]], c)) > 0.0);
        }
    }

    #[test]
    fn flip_reverses_orientation_and_keeps_edges() {
        let x = tet10_nodes();
        let p = CellKind::Tet10.flip_permutation().unwrap();
        let y: Vec<[f64; 3]> = p.iter().map(|&i| x[i]).collect();
        assert!(tet_volume(&y) < 0.0);
        // mid-nodes still sit at the middle of their (new) edges
        for (e, [a, b]) in CellKind::Tet10.edges().iter().enumerate() {
            let m = y[4 + e];
            for d in 0..3 {
                assert!((m[d] - (y[*a][d] + y[*b][d]) / 2.0).abs() < 1e-15);
            }
        }
        let p6 = CellKind::Tri6.flip_permutation().unwrap();
        let t = [0usize, 1, 2];
        for (e, [a, b]) in CellKind::Tri6.edges().iter().enumerate() {
            let old_edge = p6[3 + e] - 3;
            let [oa, ob] = CellKind::Tri6.edges()[old_edge];
            let (na, nb) = (t[p6[*a]], t[p6[*b]]);
            assert!((oa, ob) == (na, nb) || (oa, ob) == (nb, na));
        }
    }
}
