//! Small structured meshes, boundary extraction and dense/sparse solvers for the
//! integration tests.
#![allow(dead_code, clippy::needless_range_loop)]

use porofrac_physics::assembly::{CellSet, FacetTopology, Topology};
use porofrac_physics::fe::CellKind;
use std::collections::HashMap;

/// A mesh of one cell kind.
pub struct Mesh {
    pub kind: CellKind,
    pub coords: Vec<[f64; 3]>,
    pub cells: Vec<usize>,
    /// True for nodes on the outer boundary.
    pub on_boundary: Vec<bool>,
}

impl Mesh {
    /// The mesh with every mid-edge node moved to the midpoint of its edge.
    pub fn new(
        kind: CellKind,
        coords: Vec<[f64; 3]>,
        cells: Vec<usize>,
        on_boundary: Vec<bool>,
    ) -> Mesh {
        let mut mesh = Mesh {
            kind,
            coords,
            cells,
            on_boundary,
        };
        straighten(&mut mesh);
        mesh
    }
    pub fn num_cells(&self) -> usize {
        self.cells.len() / self.kind.n_nodes()
    }
    pub fn cell_ids(&self) -> Vec<usize> {
        (0..self.num_cells()).collect()
    }
    pub fn cell(&self, c: usize) -> &[usize] {
        let n = self.kind.n_nodes();
        &self.cells[c * n..(c + 1) * n]
    }
    /// The cells `ids` (e.g. [`Mesh::cell_ids`]) as an assembly set.
    pub fn cell_set<'a>(&'a self, ids: &'a [usize]) -> CellSet<'a> {
        CellSet {
            coords: &self.coords,
            topology: self,
            cells: ids,
        }
    }
}

impl Topology for Mesh {
    fn kind(&self, _e: usize) -> CellKind {
        self.kind
    }
    fn nodes(&self, e: usize) -> &[usize] {
        self.cell(e)
    }
}

/// Boundary facets with a point inside the adjacent cell.
pub struct Facets {
    pub kind: CellKind,
    pub nodes: Vec<usize>,
    pub inside: Vec<[f64; 3]>,
}

impl Facets {
    pub fn ids(&self) -> Vec<usize> {
        (0..self.inside.len()).collect()
    }
}

impl Topology for Facets {
    fn kind(&self, _e: usize) -> CellKind {
        self.kind
    }
    fn nodes(&self, e: usize) -> &[usize] {
        let n = self.kind.n_nodes();
        &self.nodes[e * n..(e + 1) * n]
    }
}

impl FacetTopology for Facets {
    fn inside_point(&self, f: usize) -> Option<[f64; 3]> {
        Some(self.inside[f])
    }
}

/// Deterministic pseudo-random number in [-1, 1].
pub fn hash01(i: usize) -> f64 {
    let mut x = (i as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ 0xD1B5_4A32_D192_ED03;
    x ^= x >> 29;
    x = x.wrapping_mul(0xBF58_476D_1CE4_E5B9);
    x ^= x >> 32;
    (x % 2_000_001) as f64 / 1_000_000.0 - 1.0
}

/// Unit square [0,1]^2 split into n x n squares, each into two triangles (Tri3 or Tri6).
/// `perturb`: interior vertices moved by up to 0.2 h (mid-edge nodes stay at midpoints).
pub fn square(n: usize, kind: CellKind, perturb: bool) -> Mesh {
    let k = kind.order();
    let m = k * n + 1;
    let idx = |i: usize, j: usize| j * m + i;
    let h = 1.0 / n as f64;
    let mut coords = vec![[0.0; 3]; m * m];
    let mut on_boundary = vec![false; m * m];
    for j in 0..m {
        for i in 0..m {
            coords[idx(i, j)] = [i as f64 / (m - 1) as f64, j as f64 / (m - 1) as f64, 0.0];
            on_boundary[idx(i, j)] = i == 0 || j == 0 || i == m - 1 || j == m - 1;
        }
    }
    let mut cells = Vec::new();
    for bj in 0..n {
        for bi in 0..n {
            let (i0, j0) = (k * bi, k * bj);
            let c = [(i0, j0), (i0 + k, j0), (i0 + k, j0 + k), (i0, j0 + k)];
            for tri in [[c[0], c[1], c[2]], [c[0], c[2], c[3]]] {
                for v in tri {
                    cells.push(idx(v.0, v.1));
                }
                if k == 2 {
                    for &[a, b] in kind.edges() {
                        cells.push(idx((tri[a].0 + tri[b].0) / 2, (tri[a].1 + tri[b].1) / 2));
                    }
                }
            }
        }
    }
    if perturb {
        for j in (k..m - 1).step_by(k) {
            for i in (k..m - 1).step_by(k) {
                let id = idx(i, j);
                coords[id][0] += 0.2 * h * hash01(2 * id);
                coords[id][1] += 0.2 * h * hash01(2 * id + 1);
            }
        }
    }
    Mesh::new(kind, coords, cells, on_boundary)
}

/// Unit cube [0,1]^3, n^3 cubes, each split into 6 Kuhn tetrahedra (Tet4 or Tet10).
pub fn cube(n: usize, kind: CellKind, perturb: bool) -> Mesh {
    let k = kind.order();
    let m = k * n + 1;
    let idx = |g: [usize; 3]| (g[2] * m + g[1]) * m + g[0];
    let h = 1.0 / n as f64;
    let mut coords = vec![[0.0; 3]; m * m * m];
    let mut on_boundary = vec![false; m * m * m];
    for kk in 0..m {
        for j in 0..m {
            for i in 0..m {
                let id = idx([i, j, kk]);
                let s = (m - 1) as f64;
                coords[id] = [i as f64 / s, j as f64 / s, kk as f64 / s];
                on_boundary[id] = [i, j, kk].iter().any(|&v| v == 0 || v == m - 1);
            }
        }
    }
    let perms = [
        [0, 1, 2],
        [0, 2, 1],
        [1, 0, 2],
        [1, 2, 0],
        [2, 0, 1],
        [2, 1, 0],
    ];
    let mut cells = Vec::new();
    for bk in 0..n {
        for bj in 0..n {
            for bi in 0..n {
                let g0 = [k * bi, k * bj, k * bk];
                for p in perms {
                    let mut v = [g0; 4];
                    for s in 0..3 {
                        v[s + 1] = v[s];
                        v[s + 1][p[s]] += k;
                    }
                    // Positive orientation.
                    let x: Vec<[f64; 3]> = v.iter().map(|&g| coords[idx(g)]).collect();
                    if signed_volume(&x) < 0.0 {
                        v.swap(1, 2);
                    }
                    for g in v {
                        cells.push(idx(g));
                    }
                    if k == 2 {
                        for &[a, b] in kind.edges() {
                            let mid = [
                                (v[a][0] + v[b][0]) / 2,
                                (v[a][1] + v[b][1]) / 2,
                                (v[a][2] + v[b][2]) / 2,
                            ];
                            cells.push(idx(mid));
                        }
                    }
                }
            }
        }
    }
    if perturb {
        for kk in (k..m - 1).step_by(k) {
            for j in (k..m - 1).step_by(k) {
                for i in (k..m - 1).step_by(k) {
                    let id = idx([i, j, kk]);
                    for c in 0..3 {
                        coords[id][c] += 0.15 * h * hash01(3 * id + c);
                    }
                }
            }
        }
    }
    Mesh::new(kind, coords, cells, on_boundary)
}

/// Put every mid-edge node at the midpoint of its edge's vertices.
pub fn straighten(mesh: &mut Mesh) {
    if mesh.kind.order() == 1 {
        return;
    }
    let nv = mesh.kind.n_vertices();
    for c in 0..mesh.num_cells() {
        let nodes = mesh.cell(c).to_vec();
        for (e, &[a, b]) in mesh.kind.edges().iter().enumerate() {
            let (xa, xb) = (mesh.coords[nodes[a]], mesh.coords[nodes[b]]);
            mesh.coords[nodes[nv + e]] = [
                0.5 * (xa[0] + xb[0]),
                0.5 * (xa[1] + xb[1]),
                0.5 * (xa[2] + xb[2]),
            ];
        }
    }
}

pub fn signed_volume(x: &[[f64; 3]]) -> f64 {
    let a = [x[1][0] - x[0][0], x[1][1] - x[0][1], x[1][2] - x[0][2]];
    let b = [x[2][0] - x[0][0], x[2][1] - x[0][1], x[2][2] - x[0][2]];
    let c = [x[3][0] - x[0][0], x[3][1] - x[0][1], x[3][2] - x[0][2]];
    a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0])
        + a[2] * (b[0] * c[1] - b[1] * c[0])
}

/// The facets that belong to one cell only, with that cell's centroid as inside point.
pub fn boundary_facets(mesh: &Mesh) -> Facets {
    let fkind = mesh.kind.facet_kind().unwrap();
    let nv = mesh.kind.n_vertices();
    let mut count: HashMap<Vec<usize>, (usize, usize, usize)> = HashMap::new();
    for c in 0..mesh.num_cells() {
        let nodes = mesh.cell(c);
        for (f, local) in mesh.kind.facets().iter().enumerate() {
            let mut key: Vec<usize> = local[..fkind.n_vertices()]
                .iter()
                .map(|&l| nodes[l])
                .collect();
            key.sort_unstable();
            let e = count.entry(key).or_insert((0, c, f));
            e.0 += 1;
        }
    }
    let mut found: Vec<(usize, usize)> = count
        .values()
        .filter(|v| v.0 == 1)
        .map(|v| (v.1, v.2))
        .collect();
    found.sort_unstable();
    let mut out = Facets {
        kind: fkind,
        nodes: Vec::new(),
        inside: Vec::new(),
    };
    for (c, f) in found {
        let nodes = mesh.cell(c);
        out.nodes
            .extend(mesh.kind.facets()[f].iter().map(|&l| nodes[l]));
        let mut x = [0.0; 3];
        for &n in &nodes[..nv] {
            for k in 0..3 {
                x[k] += mesh.coords[n][k] / nv as f64;
            }
        }
        out.inside.push(x);
    }
    out
}

/// Symmetric CSR matrix assembled from triplets.
pub struct Csr {
    pub n: usize,
    pub ptr: Vec<usize>,
    pub col: Vec<usize>,
    pub val: Vec<f64>,
}

impl Csr {
    pub fn from_triplets(n: usize, mut t: Vec<(usize, usize, f64)>) -> Csr {
        t.sort_unstable_by_key(|&(r, c, _)| (r, c));
        let mut ptr = vec![0; n + 1];
        let mut col = Vec::new();
        let mut val: Vec<f64> = Vec::new();
        let mut last: Option<(usize, usize)> = None;
        for (r, c, v) in t {
            if last == Some((r, c)) {
                *val.last_mut().unwrap() += v;
            } else {
                col.push(c);
                val.push(v);
                ptr[r + 1] += 1;
                last = Some((r, c));
            }
        }
        for i in 0..n {
            ptr[i + 1] += ptr[i];
        }
        Csr { n, ptr, col, val }
    }

    pub fn mul(&self, x: &[f64], y: &mut [f64]) {
        for i in 0..self.n {
            y[i] = (self.ptr[i]..self.ptr[i + 1])
                .map(|k| self.val[k] * x[self.col[k]])
                .sum();
        }
    }

    pub fn diag(&self, i: usize) -> f64 {
        (self.ptr[i]..self.ptr[i + 1])
            .find(|&k| self.col[k] == i)
            .map_or(0.0, |k| self.val[k])
    }
}

/// Solve K_ff du_f = -r_f for the free DOFs (fixed DOFs get du = 0) by Jacobi-PCG to a
/// relative residual of 1e-13.
pub fn solve_free(k: &Csr, r: &[f64], fixed: &[bool]) -> Vec<f64> {
    let n = k.n;
    let mask = |v: &mut [f64]| {
        for i in 0..n {
            if fixed[i] {
                v[i] = 0.0;
            }
        }
    };
    let dinv: Vec<f64> = (0..n)
        .map(|i| if fixed[i] { 0.0 } else { 1.0 / k.diag(i) })
        .collect();
    let mut x = vec![0.0; n];
    let mut res: Vec<f64> = r.iter().map(|v| -v).collect();
    mask(&mut res);
    let norm0 = res.iter().map(|v| v * v).sum::<f64>().sqrt();
    if norm0 == 0.0 {
        return x;
    }
    let mut z: Vec<f64> = (0..n).map(|i| dinv[i] * res[i]).collect();
    let mut p = z.clone();
    let mut rz: f64 = res.iter().zip(&z).map(|(a, b)| a * b).sum();
    let mut kp = vec![0.0; n];
    for _ in 0..20 * n {
        k.mul(&p, &mut kp);
        mask(&mut kp);
        let alpha = rz / p.iter().zip(&kp).map(|(a, b)| a * b).sum::<f64>();
        for i in 0..n {
            x[i] += alpha * p[i];
            res[i] -= alpha * kp[i];
        }
        if res.iter().map(|v| v * v).sum::<f64>().sqrt() < 1e-13 * norm0 {
            break;
        }
        for i in 0..n {
            z[i] = dinv[i] * res[i];
        }
        let rz_new: f64 = res.iter().zip(&z).map(|(a, b)| a * b).sum();
        for i in 0..n {
            p[i] = z[i] + rz_new / rz * p[i];
        }
        rz = rz_new;
    }
    x
}

/// Eigenvalues of a symmetric matrix (row-major n x n) by cyclic Jacobi rotations.
pub fn jacobi_eigenvalues(a: &[f64], n: usize) -> Vec<f64> {
    let mut m = a.to_vec();
    for _sweep in 0..100 {
        let off: f64 = (0..n)
            .flat_map(|i| (0..n).filter(move |&j| j != i).map(move |j| (i, j)))
            .map(|(i, j)| m[i * n + j].powi(2))
            .sum();
        let total: f64 = m.iter().map(|v| v * v).sum();
        if off <= 1e-30 * total {
            break;
        }
        for p in 0..n {
            for q in p + 1..n {
                let apq = m[p * n + q];
                if apq == 0.0 {
                    continue;
                }
                let (app, aqq) = (m[p * n + p], m[q * n + q]);
                let theta = (aqq - app) / (2.0 * apq);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let t = if theta == 0.0 { 1.0 } else { t };
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for k in 0..n {
                    let (akp, akq) = (m[k * n + p], m[k * n + q]);
                    m[k * n + p] = c * akp - s * akq;
                    m[k * n + q] = s * akp + c * akq;
                }
                for k in 0..n {
                    let (apk, aqk) = (m[p * n + k], m[q * n + k]);
                    m[p * n + k] = c * apk - s * aqk;
                    m[q * n + k] = s * apk + c * aqk;
                }
            }
        }
    }
    let mut ev: Vec<f64> = (0..n).map(|i| m[i * n + i]).collect();
    ev.sort_by(|a, b| a.partial_cmp(b).unwrap());
    ev
}

/// Rectangle [0, width] x [0, height] split into nx x ny rectangles, each into two
/// triangles (Tri3 or Tri6, straight-sided).
pub fn rectangle(nx: usize, ny: usize, width: f64, height: f64, kind: CellKind) -> Mesh {
    let k = kind.order();
    let (mx, my) = (k * nx + 1, k * ny + 1);
    let idx = |i: usize, j: usize| j * mx + i;
    let mut coords = vec![[0.0; 3]; mx * my];
    let mut on_boundary = vec![false; mx * my];
    for j in 0..my {
        for i in 0..mx {
            coords[idx(i, j)] = [
                width * i as f64 / (mx - 1) as f64,
                height * j as f64 / (my - 1) as f64,
                0.0,
            ];
            on_boundary[idx(i, j)] = i == 0 || j == 0 || i == mx - 1 || j == my - 1;
        }
    }
    let mut cells = Vec::new();
    for bj in 0..ny {
        for bi in 0..nx {
            let (i0, j0) = (k * bi, k * bj);
            let c = [(i0, j0), (i0 + k, j0), (i0 + k, j0 + k), (i0, j0 + k)];
            for tri in [[c[0], c[1], c[2]], [c[0], c[2], c[3]]] {
                for v in tri {
                    cells.push(idx(v.0, v.1));
                }
                if k == 2 {
                    for &[a, b] in kind.edges() {
                        cells.push(idx((tri[a].0 + tri[b].0) / 2, (tri[a].1 + tri[b].1) / 2));
                    }
                }
            }
        }
    }
    Mesh::new(kind, coords, cells, on_boundary)
}

/// Number the vertices of the mesh (the nodes carrying P1 fields) 0.. in node order:
/// `map[node]` is the vertex number (`usize::MAX` for mid-edge nodes), and the count.
pub fn vertex_numbering(mesh: &Mesh) -> (Vec<usize>, usize) {
    let mut is_vertex = vec![false; mesh.coords.len()];
    for c in 0..mesh.num_cells() {
        for &n in &mesh.cell(c)[..mesh.kind.n_vertices()] {
            is_vertex[n] = true;
        }
    }
    let mut map = vec![usize::MAX; mesh.coords.len()];
    let mut count = 0;
    for (n, v) in is_vertex.iter().enumerate() {
        if *v {
            map[n] = count;
            count += 1;
        }
    }
    (map, count)
}

/// Dense LU factorisation with partial pivoting (row-major n x n), for small systems.
pub struct Lu {
    n: usize,
    a: Vec<f64>,
    piv: Vec<usize>,
}

impl Lu {
    pub fn new(mut a: Vec<f64>, n: usize) -> Lu {
        assert_eq!(a.len(), n * n);
        let mut piv: Vec<usize> = (0..n).collect();
        for k in 0..n {
            let p = (k..n)
                .max_by(|&i, &j| a[i * n + k].abs().partial_cmp(&a[j * n + k].abs()).unwrap())
                .unwrap();
            assert!(a[p * n + k] != 0.0, "singular matrix at column {k}");
            if p != k {
                for j in 0..n {
                    a.swap(k * n + j, p * n + j);
                }
                piv.swap(k, p);
            }
            let akk = a[k * n + k];
            for i in k + 1..n {
                let l = a[i * n + k] / akk;
                if l == 0.0 {
                    continue;
                }
                a[i * n + k] = l;
                for j in k + 1..n {
                    a[i * n + j] -= l * a[k * n + j];
                }
            }
        }
        Lu { n, a, piv }
    }

    pub fn solve(&self, b: &[f64]) -> Vec<f64> {
        let n = self.n;
        let mut x: Vec<f64> = self.piv.iter().map(|&p| b[p]).collect();
        for i in 0..n {
            let s: f64 = (0..i).map(|j| self.a[i * n + j] * x[j]).sum();
            x[i] -= s;
        }
        for i in (0..n).rev() {
            let s: f64 = (i + 1..n).map(|j| self.a[i * n + j] * x[j]).sum();
            x[i] = (x[i] - s) / self.a[i * n + i];
        }
        x
    }
}
