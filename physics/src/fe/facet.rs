//! Facet (boundary and interface) tabulation: lines in 2D, triangles in 3D.

use super::{shape_gradients, shape_values, CellKind, FeError, QuadratureRule};

/// A facet tabulated at quadrature points: physical coordinates (m), weight times
/// surface measure (m in 2D, m^2 in 3D), unit normal, basis values.
///
/// The natural normal is the 2D tangent dx/ds rotated clockwise, n = (t_y, -t_x)/|t|,
/// and in 3D the right-hand rule on the facet's vertex order,
/// n = (dx/dxi1 x dx/dxi2)/|.|. The facets in [`CellKind::facets`] of a positively
/// oriented cell thus have outward normals; [`FacetTabulation::orient_outward`] fixes
/// any other facet given a point inside its cell.
#[derive(Clone, Debug)]
pub struct FacetTabulation {
    kind: CellKind,
    rule: QuadratureRule,
    n: Vec<f64>,
    dn: Vec<[f64; 3]>,
    node_x: Vec<[f64; 3]>,
    x: Vec<[f64; 3]>,
    jxw: Vec<f64>,
    normal: Vec<[f64; 3]>,
    /// Sub-basis for P1 fields on a P2 facet: values at the points.
    vn: Vec<f64>,
}

impl FacetTabulation {
    /// Tabulation of facet kind `kind` (Line2/Line3 in 2D, Tri3/Tri6 in 3D) with a rule
    /// exact for `degree`.
    pub fn new(kind: CellKind, degree: usize) -> Result<FacetTabulation, FeError> {
        if !(1..=2).contains(&kind.dim()) {
            return Err(FeError::UnsupportedKind {
                kind,
                role: "a facet (line in 2D, triangle in 3D)",
            });
        }
        Ok(FacetTabulation::with_rule(
            kind,
            QuadratureRule::for_kind(kind, degree),
        ))
    }

    /// Tabulation of facet kind `kind` (a line or a triangle, checked by [`Self::new`]) with
    /// the reference rule `rule`, e.g. a composite one ([`QuadratureRule::split`]).
    pub fn with_rule(kind: CellKind, rule: QuadratureRule) -> FacetTabulation {
        let nn = kind.n_nodes();
        let nq = rule.len();
        let vk = kind.linear();
        let nv = vk.n_nodes();
        let mut n = vec![0.0; nq * nn];
        let mut dn = vec![[0.0; 3]; nq * nn];
        let mut vn = vec![0.0; nq * nv];
        for (q, xi) in rule.points.iter().enumerate() {
            shape_values(kind, xi, &mut n[q * nn..(q + 1) * nn]);
            shape_gradients(kind, xi, &mut dn[q * nn..(q + 1) * nn]);
            shape_values(vk, xi, &mut vn[q * nv..(q + 1) * nv]);
        }
        FacetTabulation {
            kind,
            n,
            dn,
            vn,
            node_x: vec![[0.0; 3]; nn],
            x: vec![[0.0; 3]; nq],
            jxw: vec![0.0; nq],
            normal: vec![[0.0; 3]; nq],
            rule,
        }
    }

    /// Spatial dimension of the problem the facet lives in (2 for lines, 3 for triangles).
    pub fn space_dim(&self) -> usize {
        self.kind.dim() + 1
    }

    /// Map facet `facet` (number used in errors) with nodes gathered from `coords`.
    pub fn reinit_gather(
        &mut self,
        facet: usize,
        nodes: &[usize],
        coords: &[[f64; 3]],
    ) -> Result<(), FeError> {
        FeError::check_node_count(facet, self.kind, nodes.len())?;
        for (dst, &n) in self.node_x.iter_mut().zip(nodes) {
            *dst = coords[n];
        }
        self.update(facet)
    }

    /// Map facet `facet` given its node coordinates (m).
    pub fn reinit(&mut self, facet: usize, node_coords: &[[f64; 3]]) -> Result<(), FeError> {
        FeError::check_node_count(facet, self.kind, node_coords.len())?;
        self.node_x.copy_from_slice(node_coords);
        self.update(facet)
    }

    fn update(&mut self, facet: usize) -> Result<(), FeError> {
        let nn = self.kind.n_nodes();
        let sd = self.space_dim();
        for q in 0..self.rule.len() {
            let n = &self.n[q * nn..(q + 1) * nn];
            let dn = &self.dn[q * nn..(q + 1) * nn];
            let mut x = [0.0; 3];
            let mut t = [[0.0; 3]; 2]; // tangents dx/dxi_k
            for a in 0..nn {
                for i in 0..sd {
                    x[i] += n[a] * self.node_x[a][i];
                    for (k, tk) in t.iter_mut().enumerate().take(sd - 1) {
                        tk[i] += dn[a][k] * self.node_x[a][i];
                    }
                }
            }
            let c = if sd == 2 {
                [t[0][1], -t[0][0], 0.0]
            } else {
                [
                    t[0][1] * t[1][2] - t[0][2] * t[1][1],
                    t[0][2] * t[1][0] - t[0][0] * t[1][2],
                    t[0][0] * t[1][1] - t[0][1] * t[1][0],
                ]
            };
            let m = (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt();
            if m.is_nan() || m <= 0.0 {
                return Err(FeError::DegenerateFacet {
                    facet,
                    kind: self.kind,
                    point: q,
                });
            }
            self.x[q] = x;
            self.jxw[q] = m * self.rule.weights[q];
            self.normal[q] = [c[0] / m, c[1] / m, c[2] / m];
        }
        Ok(())
    }

    /// Flip the normals if they point towards `inside`, a point inside the cell the facet
    /// bounds (m), so that they point out of it. Decided once for the whole facet by the
    /// sign of the integral of (x - inside).n. Returns true if flipped.
    pub fn orient_outward(&mut self, inside: [f64; 3]) -> bool {
        let mut s = 0.0;
        for q in 0..self.rule.len() {
            let (x, n) = (self.x[q], self.normal[q]);
            s += self.jxw[q]
                * ((x[0] - inside[0]) * n[0]
                    + (x[1] - inside[1]) * n[1]
                    + (x[2] - inside[2]) * n[2]);
        }
        if s < 0.0 {
            self.flip();
            true
        } else {
            false
        }
    }

    /// Reverse all normals.
    pub fn flip(&mut self) {
        for n in &mut self.normal {
            *n = [-n[0], -n[1], -n[2]];
        }
    }

    /// Facet kind.
    pub fn kind(&self) -> CellKind {
        self.kind
    }
    /// The quadrature rule.
    pub fn rule(&self) -> &QuadratureRule {
        &self.rule
    }
    /// Number of quadrature points.
    pub fn num_points(&self) -> usize {
        self.rule.len()
    }
    /// Physical coordinates of point `q` (m).
    pub fn x(&self, q: usize) -> [f64; 3] {
        self.x[q]
    }
    /// Weight times surface measure at point `q` (m in 2D, m^2 in 3D).
    pub fn jxw(&self, q: usize) -> f64 {
        self.jxw[q]
    }
    /// Unit normal at point `q`.
    pub fn normal(&self, q: usize) -> [f64; 3] {
        self.normal[q]
    }
    /// Basis values at point `q`.
    pub fn values(&self, q: usize) -> &[f64] {
        let nn = self.kind.n_nodes();
        &self.n[q * nn..(q + 1) * nn]
    }
    /// Vertex (P1) basis values at point `q`, for P1 fields on a P2 facet.
    pub fn vertex_values(&self, q: usize) -> &[f64] {
        let nv = self.kind.n_vertices();
        &self.vn[q * nv..(q + 1) * nv]
    }
    /// Length (2D) or area (3D) by quadrature (m or m^2).
    pub fn measure(&self) -> f64 {
        self.jxw.iter().sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fe::{reference_nodes, Tabulation};

    #[test]
    fn line_measure_and_normal() {
        let mut f = FacetTabulation::new(CellKind::Line3, 2).unwrap();
        let nodes = [[1.0, 1.0, 0.0], [4.0, 5.0, 0.0], [2.5, 3.0, 0.0]];
        f.reinit(0, &nodes).unwrap();
        assert!((f.measure() - 5.0).abs() < 1e-14);
        for q in 0..f.num_points() {
            let n = f.normal(q);
            assert!((n[0] - 0.8).abs() < 1e-14 && (n[1] + 0.6).abs() < 1e-14);
        }
        assert!(!f.orient_outward([0.0, 10.0, 0.0]));
        assert!(f.orient_outward([10.0, 0.0, 0.0]));
        assert!((f.normal(0)[0] + 0.8).abs() < 1e-14);
        // Curved Line3: a parabolic arc; length by a fine rule matches the closed form.
        let mut f = FacetTabulation::new(CellKind::Line3, 20).unwrap();
        f.reinit(1, &[[0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [1.0, 0.5, 0.0]])
            .unwrap();
        // y = x(2-x)/2, ds = sqrt(1 + (1-x)^2) dx on [0, 2]: 2 * (sqrt2 + asinh 1)/2.
        let exact = 2f64.sqrt() + 1f64.asinh();
        assert!((f.measure() - exact).abs() < 1e-6, "{}", f.measure());
    }

    #[test]
    fn triangle_measure_and_normal() {
        let mut f = FacetTabulation::new(CellKind::Tri6, 2).unwrap();
        let v = [[0.0, 0.0, 1.0], [2.0, 0.0, 1.0], [0.0, 3.0, 1.0]];
        let mid = |a: usize, b: usize| {
            [
                0.5 * (v[a][0] + v[b][0]),
                0.5 * (v[a][1] + v[b][1]),
                0.5 * (v[a][2] + v[b][2]),
            ]
        };
        let nodes = [v[0], v[1], v[2], mid(0, 1), mid(1, 2), mid(2, 0)];
        f.reinit(0, &nodes).unwrap();
        assert!((f.measure() - 3.0).abs() < 1e-14);
        assert!((f.normal(0)[2] - 1.0).abs() < 1e-14);
        assert!(f.orient_outward([0.1, 0.1, 2.0]));
        assert!((f.normal(0)[2] + 1.0).abs() < 1e-14);
        let e = f
            .reinit(9, &[v[0], v[0], v[0], v[0], v[0], v[0]])
            .unwrap_err();
        assert!(e.to_string().contains("facet 9"));
        assert!(FacetTabulation::new(CellKind::Tet4, 1).is_err());
    }

    #[test]
    fn cell_facets_are_outward_and_close() {
        // Sum of n dA over the facets of a cell is zero, and every natural normal points
        // away from the centroid.
        for kind in [
            CellKind::Tri3,
            CellKind::Tri6,
            CellKind::Tet4,
            CellKind::Tet10,
        ] {
            let mut nodes = reference_nodes(kind);
            for x in nodes.iter_mut() {
                *x = [
                    1.3 * x[0] + 0.2 * x[1],
                    0.9 * x[1] - 0.1 * x[2],
                    1.1 * x[2] + 0.3 * x[0],
                ];
            }
            if kind.dim() == 2 {
                for x in nodes.iter_mut() {
                    x[2] = 0.0;
                }
            }
            let mut cell = Tabulation::new(kind, 1).unwrap();
            cell.reinit(0, &nodes).unwrap();
            let c = cell.centroid();
            let fk = kind.facet_kind().unwrap();
            let mut ft = FacetTabulation::new(fk, 2).unwrap();
            let mut total = [0.0; 3];
            for local in kind.facets() {
                ft.reinit_gather(0, local, &nodes).unwrap();
                let mut fixed = ft.clone();
                assert!(
                    !fixed.orient_outward(c),
                    "{kind:?} facet {local:?} points inward"
                );
                for q in 0..ft.num_points() {
                    for k in 0..3 {
                        total[k] += ft.jxw(q) * ft.normal(q)[k];
                    }
                }
            }
            assert!(total.iter().all(|t| t.abs() < 1e-14), "{kind:?}: {total:?}");
        }
    }
}
