//! Isoparametric mapping of volume cells and basis tabulation at quadrature points.

use super::{shape_gradients, shape_values, CellKind, FeError, QuadratureRule};

/// Reference values and gradients of a basis at the points of a rule.
#[derive(Clone, Debug)]
struct RefBasis {
    kind: CellKind,
    /// `n[q * nn + a]`.
    n: Vec<f64>,
    /// `dn[q * nn + a]` = dN_a/dxi.
    dn: Vec<[f64; 3]>,
}

impl RefBasis {
    fn new(kind: CellKind, rule: &QuadratureRule) -> RefBasis {
        let nn = kind.n_nodes();
        let nq = rule.len();
        let mut n = vec![0.0; nq * nn];
        let mut dn = vec![[0.0; 3]; nq * nn];
        for (q, xi) in rule.points.iter().enumerate() {
            shape_values(kind, xi, &mut n[q * nn..(q + 1) * nn]);
            shape_gradients(kind, xi, &mut dn[q * nn..(q + 1) * nn]);
        }
        RefBasis { kind, n, dn }
    }
}

/// A volume cell (triangle in 2D, tetrahedron in 3D) tabulated at the points of a
/// quadrature rule: physical coordinates (m), Jacobian determinant, quadrature weight
/// times determinant (m^2 or m^3), and values and physical gradients (1/m) of the
/// geometry basis, which is also the basis of fields of the same order.
///
/// Create once per kind, then [`Tabulation::reinit`] for each cell (no allocation).
/// In 2D the z coordinates of the nodes are ignored.
#[derive(Clone, Debug)]
pub struct Tabulation {
    rule: QuadratureRule,
    basis: RefBasis,
    cell: usize,
    node_x: Vec<[f64; 3]>,
    x: Vec<[f64; 3]>,
    det: Vec<f64>,
    jxw: Vec<f64>,
    /// Inverse Jacobian dxi/dx per point (dim x dim block used).
    jinv: Vec<[[f64; 3]; 3]>,
    grad: Vec<[f64; 3]>,
}

impl Tabulation {
    /// Tabulation of `kind` (Tri3, Tri6, Tet4, Tet10) with a rule exact for `degree`.
    pub fn new(kind: CellKind, degree: usize) -> Result<Tabulation, FeError> {
        Tabulation::with_rule(kind, QuadratureRule::for_kind(kind, degree))
    }

    /// Tabulation with a given rule (its dimension must be the kind's).
    pub fn with_rule(kind: CellKind, rule: QuadratureRule) -> Result<Tabulation, FeError> {
        if kind.dim() < 2 || rule.dim != kind.dim() {
            return Err(FeError::UnsupportedKind {
                kind,
                role: "a volume cell (2D triangle or 3D tetrahedron) with this rule",
            });
        }
        let nq = rule.len();
        let nn = kind.n_nodes();
        Ok(Tabulation {
            basis: RefBasis::new(kind, &rule),
            rule,
            cell: usize::MAX,
            node_x: vec![[0.0; 3]; nn],
            x: vec![[0.0; 3]; nq],
            det: vec![0.0; nq],
            jxw: vec![0.0; nq],
            jinv: vec![[[0.0; 3]; 3]; nq],
            grad: vec![[0.0; 3]; nq * nn],
        })
    }

    /// Map the cell numbered `cell` (used in errors) with node coordinates gathered from
    /// `coords` (m) through `nodes` (the cell's node numbers in gmsh order).
    pub fn reinit_gather(
        &mut self,
        cell: usize,
        nodes: &[usize],
        coords: &[[f64; 3]],
    ) -> Result<(), FeError> {
        FeError::check_node_count(cell, self.kind(), nodes.len())?;
        for (dst, &n) in self.node_x.iter_mut().zip(nodes) {
            *dst = coords[n];
        }
        self.update(cell)
    }

    /// Map cell `cell` given its node coordinates (m) in gmsh order.
    pub fn reinit(&mut self, cell: usize, node_coords: &[[f64; 3]]) -> Result<(), FeError> {
        FeError::check_node_count(cell, self.kind(), node_coords.len())?;
        self.node_x.copy_from_slice(node_coords);
        self.update(cell)
    }

    fn update(&mut self, cell: usize) -> Result<(), FeError> {
        self.cell = cell;
        let kind = self.kind();
        let d = kind.dim();
        let nn = kind.n_nodes();
        for q in 0..self.rule.len() {
            let n = &self.basis.n[q * nn..(q + 1) * nn];
            let dn = &self.basis.dn[q * nn..(q + 1) * nn];
            let mut x = [0.0; 3];
            let mut j = [[0.0; 3]; 3];
            for a in 0..nn {
                let xa = self.node_x[a];
                for i in 0..d {
                    x[i] += n[a] * xa[i];
                    for k in 0..d {
                        j[i][k] += xa[i] * dn[a][k];
                    }
                }
            }
            let (det, jinv) = invert(d, &j);
            if det.is_nan() || det <= 0.0 {
                return Err(FeError::NonPositiveJacobian {
                    cell,
                    kind,
                    point: q,
                    det,
                });
            }
            self.x[q] = x;
            self.det[q] = det;
            self.jxw[q] = det * self.rule.weights[q];
            self.jinv[q] = jinv;
            physical_gradients(d, &jinv, dn, &mut self.grad[q * nn..(q + 1) * nn]);
        }
        Ok(())
    }

    /// Geometry kind.
    pub fn kind(&self) -> CellKind {
        self.basis.kind
    }
    /// Spatial dimension (2 or 3).
    pub fn dim(&self) -> usize {
        self.basis.kind.dim()
    }
    /// The quadrature rule.
    pub fn rule(&self) -> &QuadratureRule {
        &self.rule
    }
    /// Number of quadrature points.
    pub fn num_points(&self) -> usize {
        self.rule.len()
    }
    /// Number of geometry nodes.
    pub fn num_nodes(&self) -> usize {
        self.basis.kind.n_nodes()
    }
    /// The cell last mapped.
    pub fn cell(&self) -> usize {
        self.cell
    }
    /// Coordinates of the cell's nodes (m).
    pub fn node_coords(&self) -> &[[f64; 3]] {
        &self.node_x
    }
    /// Physical coordinates of quadrature point `q` (m).
    pub fn x(&self, q: usize) -> [f64; 3] {
        self.x[q]
    }
    /// det(dx/dxi) at point `q` (ratio of physical to reference measure).
    pub fn det_j(&self, q: usize) -> f64 {
        self.det[q]
    }
    /// Quadrature weight times det(dx/dxi) at point `q` (m^2 in 2D, m^3 in 3D).
    pub fn jxw(&self, q: usize) -> f64 {
        self.jxw[q]
    }
    /// All weights times determinants.
    pub fn jxws(&self) -> &[f64] {
        &self.jxw
    }
    /// Inverse Jacobian dxi/dx at point `q` (1/m; the dim x dim block is used).
    pub fn jinv(&self, q: usize) -> &[[f64; 3]; 3] {
        &self.jinv[q]
    }
    /// Basis values N_a at point `q`.
    pub fn values(&self, q: usize) -> &[f64] {
        let nn = self.num_nodes();
        &self.basis.n[q * nn..(q + 1) * nn]
    }
    /// Physical gradients dN_a/dx at point `q` (1/m; components beyond dim are 0).
    pub fn grads(&self, q: usize) -> &[[f64; 3]] {
        let nn = self.num_nodes();
        &self.grad[q * nn..(q + 1) * nn]
    }
    /// Measure of the cell by quadrature (m^2 or m^3).
    pub fn measure(&self) -> f64 {
        self.jxw.iter().sum()
    }
    /// A point inside the cell: the mean of its vertices (m).
    pub fn centroid(&self) -> [f64; 3] {
        let nv = self.kind().n_vertices();
        let mut c = [0.0; 3];
        for xa in &self.node_x[..nv] {
            for k in 0..3 {
                c[k] += xa[k] / nv as f64;
            }
        }
        c
    }
}

/// Another basis on the same reference cell and quadrature points as a [`Tabulation`],
/// e.g. the P1 vertex basis on a P2 geometry (pressure and temperature in Taylor-Hood).
#[derive(Clone, Debug)]
pub struct FieldTabulation {
    basis: RefBasis,
    grad: Vec<[f64; 3]>,
}

impl FieldTabulation {
    /// Basis of `kind` at the points of `geometry`'s rule; `kind` must have the same
    /// reference cell (e.g. Tet4 on Tet10).
    pub fn new(kind: CellKind, geometry: &Tabulation) -> Result<FieldTabulation, FeError> {
        if kind.dim() != geometry.dim() {
            return Err(FeError::UnsupportedKind {
                kind,
                role: "a field basis on this geometry",
            });
        }
        let basis = RefBasis::new(kind, geometry.rule());
        let grad = vec![[0.0; 3]; basis.dn.len()];
        Ok(FieldTabulation { basis, grad })
    }

    /// The vertex (P1) basis on `geometry` (identical to it for P1 geometry).
    pub fn vertices(geometry: &Tabulation) -> FieldTabulation {
        FieldTabulation::new(geometry.kind().linear(), geometry)
            .expect("the linear kind has the geometry's dimension")
    }

    /// Recompute physical gradients after `geometry` was reinitialised.
    pub fn update(&mut self, geometry: &Tabulation) {
        let nn = self.basis.kind.n_nodes();
        let d = geometry.dim();
        for q in 0..geometry.num_points() {
            physical_gradients(
                d,
                geometry.jinv(q),
                &self.basis.dn[q * nn..(q + 1) * nn],
                &mut self.grad[q * nn..(q + 1) * nn],
            );
        }
    }

    /// The field's kind.
    pub fn kind(&self) -> CellKind {
        self.basis.kind
    }
    /// Number of basis functions.
    pub fn num_nodes(&self) -> usize {
        self.basis.kind.n_nodes()
    }
    /// Values at point `q`.
    pub fn values(&self, q: usize) -> &[f64] {
        let nn = self.num_nodes();
        &self.basis.n[q * nn..(q + 1) * nn]
    }
    /// Physical gradients at point `q` (1/m).
    pub fn grads(&self, q: usize) -> &[[f64; 3]] {
        let nn = self.num_nodes();
        &self.grad[q * nn..(q + 1) * nn]
    }
}

/// dN/dx_i = sum_k dN/dxi_k (dxi_k/dx_i).
fn physical_gradients(d: usize, jinv: &[[f64; 3]; 3], dref: &[[f64; 3]], out: &mut [[f64; 3]]) {
    for (g, r) in out.iter_mut().zip(dref) {
        *g = [0.0; 3];
        for i in 0..d {
            for k in 0..d {
                g[i] += r[k] * jinv[k][i];
            }
        }
    }
}

/// Determinant and inverse of the leading d x d block.
pub(crate) fn invert(d: usize, j: &[[f64; 3]; 3]) -> (f64, [[f64; 3]; 3]) {
    let mut inv = [[0.0; 3]; 3];
    match d {
        1 => {
            let det = j[0][0];
            inv[0][0] = 1.0 / det;
            (det, inv)
        }
        2 => {
            let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
            inv[0][0] = j[1][1] / det;
            inv[0][1] = -j[0][1] / det;
            inv[1][0] = -j[1][0] / det;
            inv[1][1] = j[0][0] / det;
            (det, inv)
        }
        _ => {
            let c00 = j[1][1] * j[2][2] - j[1][2] * j[2][1];
            let c01 = j[1][2] * j[2][0] - j[1][0] * j[2][2];
            let c02 = j[1][0] * j[2][1] - j[1][1] * j[2][0];
            let det = j[0][0] * c00 + j[0][1] * c01 + j[0][2] * c02;
            inv[0][0] = c00 / det;
            inv[1][0] = c01 / det;
            inv[2][0] = c02 / det;
            inv[0][1] = (j[0][2] * j[2][1] - j[0][1] * j[2][2]) / det;
            inv[1][1] = (j[0][0] * j[2][2] - j[0][2] * j[2][0]) / det;
            inv[2][1] = (j[0][1] * j[2][0] - j[0][0] * j[2][1]) / det;
            inv[0][2] = (j[0][1] * j[1][2] - j[0][2] * j[1][1]) / det;
            inv[1][2] = (j[0][2] * j[1][0] - j[0][0] * j[1][2]) / det;
            inv[2][2] = (j[0][0] * j[1][1] - j[0][1] * j[1][0]) / det;
            (det, inv)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fe::reference_nodes;

    /// An affine map x = A xi + b applied to reference nodes (3D; 2D uses the xy block).
    fn mapped_nodes(kind: CellKind, a: [[f64; 3]; 3], b: [f64; 3]) -> Vec<[f64; 3]> {
        reference_nodes(kind)
            .iter()
            .map(|xi| {
                let mut x = b;
                for i in 0..3 {
                    for k in 0..3 {
                        x[i] += a[i][k] * xi[k];
                    }
                }
                x
            })
            .collect()
    }

    const A3: [[f64; 3]; 3] = [[2.0, 0.3, 0.1], [0.2, 1.5, -0.4], [0.1, 0.2, 0.9]];
    const A2: [[f64; 3]; 3] = [[2.0, 0.3, 0.0], [0.2, 1.5, 0.0], [0.0, 0.0, 1.0]];

    #[test]
    fn affine_map_measure_and_gradients() {
        for kind in [
            CellKind::Tri3,
            CellKind::Tri6,
            CellKind::Tet4,
            CellKind::Tet10,
        ] {
            let a = if kind.dim() == 2 { A2 } else { A3 };
            let (deta, _) = invert(kind.dim(), &a);
            let nodes = mapped_nodes(kind, a, [1.0, -2.0, 0.5]);
            let mut t = Tabulation::new(kind, 2).unwrap();
            t.reinit(7, &nodes).unwrap();
            let ref_measure = if kind.dim() == 2 { 0.5 } else { 1.0 / 6.0 };
            assert!((t.measure() - deta * ref_measure).abs() < 1e-13);
            // Gradients reproduce linear functions exactly: sum_a x_a,i dN_a/dx_k = delta_ik.
            for q in 0..t.num_points() {
                let g = t.grads(q);
                for i in 0..kind.dim() {
                    for k in 0..kind.dim() {
                        let s: f64 = (0..nodes.len()).map(|a| nodes[a][i] * g[a][k]).sum();
                        let e = if i == k { 1.0 } else { 0.0 };
                        assert!((s - e).abs() < 1e-12, "{kind:?}");
                    }
                }
                // Physical coordinates are the map of the reference point.
                let xi = t.rule().points[q];
                let x = t.x(q);
                for i in 0..kind.dim() {
                    let mut e = [1.0, -2.0, 0.5][i];
                    for k in 0..3 {
                        e += a[i][k] * xi[k];
                    }
                    assert!((x[i] - e).abs() < 1e-13);
                }
            }
        }
    }

    #[test]
    fn gradients_match_finite_differences_on_curved_cell() {
        // Tri6 with a curved edge: compare dN/dx against a finite difference through the
        // inverse map, using the chain rule dN/dxi = J^T dN/dx.
        let mut nodes = mapped_nodes(CellKind::Tri6, A2, [0.0; 3]);
        nodes[4][0] += 0.1;
        nodes[4][1] += 0.05;
        let mut t = Tabulation::new(CellKind::Tri6, 4).unwrap();
        t.reinit(0, &nodes).unwrap();
        let h = 1e-6;
        for q in 0..t.num_points() {
            let xi = t.rule().points[q];
            let mut dxdxi = [[0.0; 2]; 2]; // [i][k] by finite differences of x(xi)
            let map = |p: [f64; 3]| {
                let mut n = [0.0; 6];
                shape_values(CellKind::Tri6, &p, &mut n);
                let mut x = [0.0; 2];
                for a in 0..6 {
                    x[0] += n[a] * nodes[a][0];
                    x[1] += n[a] * nodes[a][1];
                }
                x
            };
            for k in 0..2 {
                let (mut p, mut m) = (xi, xi);
                p[k] += h;
                m[k] -= h;
                let (xp, xm) = (map(p), map(m));
                for i in 0..2 {
                    dxdxi[i][k] = (xp[i] - xm[i]) / (2.0 * h);
                }
            }
            let mut dref = [[0.0; 3]; 6];
            shape_gradients(CellKind::Tri6, &xi, &mut dref);
            for a in 0..6 {
                let g = t.grads(q)[a];
                for k in 0..2 {
                    let chain = dxdxi[0][k] * g[0] + dxdxi[1][k] * g[1];
                    assert!((chain - dref[a][k]).abs() < 1e-7);
                }
            }
        }
    }

    #[test]
    fn inverted_cell_is_an_error_naming_it() {
        let mut nodes = reference_nodes(CellKind::Tet4);
        nodes.swap(1, 2);
        let mut t = Tabulation::new(CellKind::Tet4, 1).unwrap();
        let e = t.reinit(42, &nodes).unwrap_err();
        assert!(matches!(e, FeError::NonPositiveJacobian { cell: 42, .. }));
        assert!(e.to_string().contains("cell 42"), "{e}");
        // Degenerate (flat) triangle.
        let flat = [[0.0; 3], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0]];
        let mut t = Tabulation::new(CellKind::Tri3, 1).unwrap();
        assert!(t.reinit(3, &flat).is_err());
        assert!(Tabulation::new(CellKind::Line2, 1).is_err());
        assert!(matches!(
            t.reinit(5, &flat[..2]),
            Err(FeError::NodeCount { entity: 5, .. })
        ));
    }

    #[test]
    fn p1_on_p2_geometry() {
        let mut nodes = mapped_nodes(CellKind::Tet10, A3, [0.3, 0.0, 0.0]);
        let verts: Vec<[f64; 3]> = nodes[..4].to_vec();
        nodes[9][2] += 0.02; // curve one edge
        let mut t = Tabulation::new(CellKind::Tet10, 2).unwrap();
        t.reinit(0, &nodes).unwrap();
        let mut p1 = FieldTabulation::vertices(&t);
        p1.update(&t);
        assert_eq!(p1.kind(), CellKind::Tet4);
        for q in 0..t.num_points() {
            let n = p1.values(q);
            assert!((n.iter().sum::<f64>() - 1.0).abs() < 1e-14);
            let g = p1.grads(q);
            // Sum of gradients is zero; they are the chain rule through the P2 map.
            for k in 0..3 {
                assert!(g.iter().map(|v| v[k]).sum::<f64>().abs() < 1e-12);
            }
            let mut dref = [[0.0; 3]; 4];
            shape_gradients(CellKind::Tet4, &t.rule().points[q], &mut dref);
            let jinv = t.jinv(q);
            for a in 0..4 {
                for i in 0..3 {
                    let e: f64 = (0..3).map(|k| dref[a][k] * jinv[k][i]).sum();
                    assert!((g[a][i] - e).abs() < 1e-12);
                }
            }
        }
        // On a straight-sided P2 cell, the P1 basis reproduces linear functions.
        let nodes = mapped_nodes(CellKind::Tet10, A3, [0.3, 0.0, 0.0]);
        t.reinit(1, &nodes).unwrap();
        p1.update(&t);
        for q in 0..t.num_points() {
            for i in 0..3 {
                let v: f64 = (0..4).map(|a| p1.values(q)[a] * verts[a][i]).sum();
                assert!((v - t.x(q)[i]).abs() < 1e-13);
                for k in 0..3 {
                    let g: f64 = (0..4).map(|a| p1.grads(q)[a][k] * verts[a][i]).sum();
                    assert!((g - if i == k { 1.0 } else { 0.0 }).abs() < 1e-12);
                }
            }
        }
    }
}
