//! Crack insertion: splitting facets of the replicated mesh into zero-thickness interface
//! elements (DESIGN.md s.3, "Splitting duplicates the displacement nodes ...").
//!
//! A split facet separates the two cells it bounds. After each split, every node of the facet
//! is re-examined: the cells around it form a fan, two cells of the fan are connected when
//! they share a facet through the node that is not split, and each connected component past
//! the first gets its own copy of the node (same coordinates). So a crack tip vertex (one split
//! edge, interior) stays shared, a vertex the crack passes through (two split edges) or where
//! it meets the boundary is duplicated, and the mid-edge node of a split edge always is.
//!
//! Copies remember their [`Mesh::parent`], the node of the original mesh they were copied
//! from: the displacement gets new DOFs at a copy, the pressure and temperature (P1 on the
//! vertices) do not, they stay those of the parent (see [`crate::DofMap`]).
//!
//! The cell partition does not change: a split renumbers no cell, it only points some cells at
//! new nodes. Every rank applies the same splits in the same order and gets the same mesh.
//!
//! 2D only for now (tri3 / tri6 cells, line lips); the fan rule itself is dimension-free, the
//! lips of a 3D crack (tri6 pairs) need [`CrackFace::local`] to hold six nodes, which it does.

use std::collections::{BTreeMap, BTreeSet};

use crate::error::{MeshError, Result};
use crate::mesh::Mesh;

/// Largest number of nodes of a lip (a tri6 facet).
pub const MAX_LIP_NODES: usize = 6;

/// One interface element: a split facet seen from the two cells it separates.
///
/// The '+' side is the lower-numbered cell. The lips are listed in the same node order on both
/// sides (the '+' cell's facet order), so the unit normal of the facet computed from its nodes
/// (2D: the direction from vertex 0 to vertex 1 rotated counter-clockwise) points into the '+'
/// cell, and the opening is w = (u+ - u-) . n.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CrackFace {
    /// The cells on the '+' and '-' sides.
    pub cells: [usize; 2],
    /// For each side, the local nodes (indices into that cell's nodes) of the lip, in the
    /// facet's node order (vertices first, then mid-edge nodes); `n_nodes` are used.
    pub local: [[usize; MAX_LIP_NODES]; 2],
    /// Nodes per lip (3 for a line3, 2 for a line2 lip).
    pub n_nodes: usize,
}

/// The crack part of a mesh: node parents and interface elements.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Crack {
    /// `parent[n]`: the node of the original mesh node `n` is a copy of; empty while no node has
    /// been copied (then every node is its own parent).
    parent: Vec<usize>,
    /// The interface elements, in the order of the splits.
    faces: Vec<CrackFace>,
    /// The split facets, each as its sorted parent vertices.
    split: BTreeSet<Vec<usize>>,
}

/// A crack tip (parent node numbers): the crack runs from `behind` to `vertex` and ends there.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub struct CrackTip {
    /// The tip vertex.
    pub vertex: usize,
    /// The other vertex of the tip's split edge.
    pub behind: usize,
}

/// What a call to [`Mesh::split_facets`] did.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct SplitReport {
    /// The new interface elements (indices into [`Mesh::crack_faces`]).
    pub faces: std::ops::Range<usize>,
    /// `(new, from)`: node `new` was created as a copy of node `from` (which existed before the
    /// call), in creation order: the state of `from` is the initial state of `new`.
    pub copies: Vec<(usize, usize)>,
}

impl Mesh {
    /// The node of the original mesh that node `n` is (a copy of).
    pub fn parent(&self, n: usize) -> usize {
        self.crack.parent.get(n).copied().unwrap_or(n)
    }

    /// The interface elements inserted so far.
    pub fn crack_faces(&self) -> &[CrackFace] {
        &self.crack.faces
    }

    /// The nodes of lip `side` (0: '+', 1: '-') of interface element `face`, in facet order.
    pub fn lip_nodes(&self, face: usize, side: usize) -> impl Iterator<Item = usize> + '_ {
        let f = &self.crack.faces[face];
        let cell = self.cells.nodes(f.cells[side]);
        f.local[side][..f.n_nodes].iter().map(move |&l| cell[l])
    }

    /// Whether the facet with these vertices (any copies) has been split.
    pub fn is_split(&self, vertices: &[usize]) -> bool {
        self.crack.split.contains(&self.facet_key(vertices))
    }

    /// Whether the vertex `v` (a node or a copy) is a vertex of a split facet.
    pub fn on_crack(&self, v: usize) -> bool {
        let p = self.parent(v);
        self.crack.split.iter().any(|k| k.contains(&p))
    }

    /// The cells that have a facet with these vertices (nodes or copies of them), in increasing
    /// order: two for an interior facet, one on the boundary, none if it is not a facet.
    pub fn cells_of_facet(&self, vertices: &[usize]) -> Vec<usize> {
        self.cells_of_facets(&[vertices.to_vec()]).remove(0)
    }

    /// [`Mesh::cells_of_facet`] of each of `facets`, with one pass over the mesh.
    pub fn cells_of_facets(&self, facets: &[Vec<usize>]) -> Vec<Vec<usize>> {
        let nv = self.cells.kind.n_vertices();
        let (off, adj) = self.parent_cells();
        facets
            .iter()
            .map(|vertices| {
                let key = self.facet_key(vertices);
                adj[off[key[0]]..off[key[0] + 1]]
                    .iter()
                    .copied()
                    .filter(|&c| {
                        let cv = &self.cells.nodes(c)[..nv];
                        key.iter().all(|&k| cv.iter().any(|&n| self.parent(n) == k))
                    })
                    .collect()
            })
            .collect()
    }

    /// Splits the interior facets with the given vertices (one list per facet, `dim` vertices
    /// each, nodes or copies), in order, and re-examines their nodes (see the module docs).
    ///
    /// Errors, before changing anything, if a list is not a facet of the mesh, is a boundary
    /// facet, is split already or appears twice.
    pub fn split_facets(&mut self, facets: &[Vec<usize>]) -> Result<SplitReport> {
        let kind = self.cells.kind;
        let fk = kind.facet_kind().expect("volume cells have facets");
        let invalid = |what: String| MeshError::Invalid { what };
        let mut keys = Vec::with_capacity(facets.len());
        let mut sides = Vec::with_capacity(facets.len());
        let mut fresh = BTreeSet::new();
        for vs in facets {
            let key = self.facet_key(vs);
            let at = || {
                let x = self.coords[key[0]];
                format!(
                    "facet with vertices {vs:?} (first at ({}, {}, {}))",
                    x[0], x[1], x[2]
                )
            };
            if vs.len() != fk.n_vertices() {
                return Err(invalid(format!(
                    "a {fk} facet has {} vertices, got {vs:?}",
                    fk.n_vertices()
                )));
            }
            let cells = self.cells_of_facet(vs);
            match cells.len() {
                2 => {}
                1 => {
                    return Err(invalid(format!(
                        "{} is on the boundary: only interior facets split",
                        at()
                    )))
                }
                _ => return Err(invalid(format!("{} is not a facet of any cell", at()))),
            }
            if self.crack.split.contains(&key) || !fresh.insert(key.clone()) {
                return Err(invalid(format!("{} is split already", at())));
            }
            keys.push(key);
            sides.push([cells[0], cells[1]]);
        }
        if self.crack.parent.is_empty() {
            self.crack.parent = (0..self.coords.len()).collect();
        }
        let first_face = self.crack.faces.len();
        let mut copies = Vec::new();
        for (key, [plus, minus]) in keys.into_iter().zip(sides) {
            let face = self.crack_face(plus, minus, &key);
            let touched: Vec<usize> = face.local[0][..face.n_nodes]
                .iter()
                .map(|&l| self.parent(self.cells.nodes(plus)[l]))
                .collect();
            self.crack.split.insert(key);
            self.crack.faces.push(face);
            for p in touched {
                self.separate_fan(p, &mut copies);
            }
        }
        self.update_facet_nodes(&copies);
        Ok(SplitReport {
            faces: first_face..self.crack.faces.len(),
            copies,
        })
    }

    /// The crack tips: vertices of split facets that no split has duplicated (the crack ends
    /// there inside the mesh), each with the other vertex of its split edge (the crack runs from
    /// `behind` to `vertex`), in increasing vertex order. Parent numbers. 2D.
    pub fn crack_tips(&self) -> Vec<CrackTip> {
        let mut count: BTreeMap<usize, (usize, usize)> = BTreeMap::new();
        for key in &self.crack.split {
            for (i, &v) in key.iter().enumerate() {
                let e = count.entry(v).or_insert((0, 0));
                e.0 += 1;
                e.1 = key[1 - i];
            }
        }
        let copied: BTreeSet<usize> = self
            .crack
            .parent
            .iter()
            .enumerate()
            .filter(|&(n, &p)| n != p)
            .map(|(_, &p)| p)
            .collect();
        count
            .into_iter()
            .filter(|&(v, (k, _))| k == 1 && !copied.contains(&v))
            .map(|(vertex, (_, behind))| CrackTip { vertex, behind })
            .collect()
    }

    /// The facet a crack grows into from `tip` (2D: an edge `[tip, q]`, parent numbers): among
    /// the interior, unsplit edges at the tip that point ahead (at less than 90 degrees from the
    /// crack's direction `behind -> tip`) and that `eligible` accepts, the one most nearly normal
    /// to `principal`, the direction of the maximum principal stress (the crack opens against
    /// it); ties go to the lower vertex number. `None` if there is no such edge.
    pub fn growth_facet(
        &self,
        tip: &CrackTip,
        principal: [f64; 3],
        eligible: impl Fn(&[usize]) -> bool,
    ) -> Option<[usize; 2]> {
        let x = |n: usize| self.coords[n];
        let (t, b) = (x(tip.vertex), x(tip.behind));
        let ahead = [t[0] - b[0], t[1] - b[1], t[2] - b[2]];
        let (off, adj) = self.parent_cells();
        let nv = self.cells.kind.n_vertices();
        let norm = |v: [f64; 3]| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        let pn = norm(principal);
        let mut best: Option<(f64, usize)> = None;
        let mut seen = BTreeSet::new();
        for &c in &adj[off[tip.vertex]..off[tip.vertex + 1]] {
            for &m in &self.cells.nodes(c)[..nv] {
                let q = self.parent(m);
                if q == tip.vertex || !seen.insert(q) {
                    continue;
                }
                let edge = [tip.vertex.min(q), tip.vertex.max(q)];
                if self.crack.split.contains(edge.as_slice())
                    || self.cells_of_facet(&edge).len() != 2
                    || !eligible(&edge)
                {
                    continue;
                }
                let xq = x(q);
                let d = [xq[0] - t[0], xq[1] - t[1], xq[2] - t[2]];
                if d[0] * ahead[0] + d[1] * ahead[1] + d[2] * ahead[2] <= 0.0 {
                    continue;
                }
                // |cos| between the edge and the principal direction: 0 for an edge normal to it
                let cos = (d[0] * principal[0] + d[1] * principal[1] + d[2] * principal[2]).abs()
                    / (norm(d) * pn);
                if best.is_none_or(|(bc, bq)| cos < bc - 1e-12 || (cos <= bc + 1e-12 && q < bq)) {
                    best = Some((cos, q));
                }
            }
        }
        best.map(|(_, q)| [tip.vertex, q])
    }

    /// Sorted parents of a facet's vertices.
    fn facet_key(&self, vertices: &[usize]) -> Vec<usize> {
        let mut k: Vec<usize> = vertices.iter().map(|&v| self.parent(v)).collect();
        k.sort_unstable();
        k
    }

    /// Cells by parent node, CSR `(offsets, cells)`: the cells with a node whose parent is `p`
    /// are `cells[offsets[p]..offsets[p + 1]]`, increasing. Splits do not change it.
    fn parent_cells(&self) -> (Vec<usize>, Vec<usize>) {
        let n = self.coords.len();
        let mut off = vec![0usize; n + 1];
        for &m in &self.cells.conn {
            off[self.parent(m) + 1] += 1;
        }
        for i in 0..n {
            off[i + 1] += off[i];
        }
        let mut pos = off.clone();
        let mut adj = vec![0usize; self.cells.conn.len()];
        for (c, nodes) in self.cells.iter().enumerate() {
            for &m in nodes {
                let p = self.parent(m);
                adj[pos[p]] = c;
                pos[p] += 1;
            }
        }
        (off, adj)
    }

    /// The interface element of the facet `key` (sorted parent vertices) between cells `plus`
    /// (the lower-numbered) and `minus`.
    fn crack_face(&self, plus: usize, minus: usize, key: &[usize]) -> CrackFace {
        let kind = self.cells.kind;
        let nv = key.len();
        let pn = self.cells.nodes(plus);
        let lf = kind
            .facets()
            .iter()
            .find(|lf| {
                let mut k: Vec<usize> = lf[..nv].iter().map(|&l| self.parent(pn[l])).collect();
                k.sort_unstable();
                k == key
            })
            .expect("the facet is a face of both its cells");
        let mut local = [[0usize; MAX_LIP_NODES]; 2];
        local[0][..lf.len()].copy_from_slice(lf);
        let mn = self.cells.nodes(minus);
        for (i, &l) in lf.iter().enumerate() {
            let p = self.parent(pn[l]);
            local[1][i] = mn
                .iter()
                .position(|&m| self.parent(m) == p)
                .expect("both cells hold every node of their common facet");
        }
        CrackFace {
            cells: [plus, minus],
            local,
            n_nodes: lf.len(),
        }
    }

    /// Gives each connected component of the fan of cells around the copies of parent `p` its
    /// own node (see the module docs); appends `(new, from)` to `copies`.
    fn separate_fan(&mut self, p: usize, copies: &mut Vec<(usize, usize)>) {
        let kind = self.cells.kind;
        let nv = kind.n_vertices();
        let (off, adj) = self.parent_cells();
        let fan: Vec<usize> = adj[off[p]..off[p + 1]].to_vec();
        // union-find over the fan, joining cells through unsplit facets containing p
        let mut root: Vec<usize> = (0..fan.len()).collect();
        fn find(root: &mut [usize], mut i: usize) -> usize {
            while root[i] != i {
                root[i] = root[root[i]];
                i = root[i];
            }
            i
        }
        let mut through: BTreeMap<Vec<usize>, usize> = BTreeMap::new();
        for (i, &c) in fan.iter().enumerate() {
            let cn = self.cells.nodes(c);
            for lf in kind.facets() {
                if !lf.iter().any(|&l| self.parent(cn[l]) == p) {
                    continue;
                }
                let mut key: Vec<usize> =
                    lf[..nv - 1].iter().map(|&l| self.parent(cn[l])).collect();
                key.sort_unstable();
                if self.crack.split.contains(&key) {
                    continue;
                }
                match through.get(&key) {
                    Some(&j) => {
                        let (a, b) = (find(&mut root, i), find(&mut root, j));
                        root[a.max(b)] = a.min(b);
                    }
                    None => {
                        through.insert(key, i);
                    }
                }
            }
        }
        // the node each component uses now; the component with the lowest cell keeps it
        let local_of = |mesh: &Mesh, c: usize| {
            mesh.cells
                .nodes(c)
                .iter()
                .position(|&m| mesh.parent(m) == p)
                .expect("fan cells hold a copy of p")
        };
        let mut kept: BTreeSet<usize> = BTreeSet::new();
        let mut new_of_root: BTreeMap<usize, usize> = BTreeMap::new();
        for i in 0..fan.len() {
            let r = find(&mut root, i);
            if new_of_root.contains_key(&r) {
                continue;
            }
            let c = fan[r];
            let node = self.cells.nodes(c)[local_of(self, c)];
            if kept.insert(node) {
                new_of_root.insert(r, node);
            } else {
                let new = self.coords.len();
                self.coords.push(self.coords[node]);
                self.crack.parent.push(p);
                copies.push((new, node));
                new_of_root.insert(r, new);
            }
        }
        for (i, &c) in fan.iter().enumerate() {
            let r = find(&mut root, i);
            let l = local_of(self, c);
            let n = self.cells.kind.n_nodes();
            self.cells.conn[c * n + l] = new_of_root[&r];
        }
    }

    /// Points every mesh facet touching a copied node at the copy its own cell uses.
    fn update_facet_nodes(&mut self, copies: &[(usize, usize)]) {
        if copies.is_empty() {
            return;
        }
        let parents: BTreeSet<usize> = copies.iter().map(|&(n, _)| self.parent(n)).collect();
        let nf = self.facets.kind.n_nodes();
        for f in 0..self.facets.len() {
            let cell = self.facet_cell[f];
            for k in 0..nf {
                let m = self.facets.conn[f * nf + k];
                let p = self.parent(m);
                if parents.contains(&p) {
                    let own = self
                        .cells
                        .nodes(cell)
                        .iter()
                        .copied()
                        .find(|&c| self.parent(c) == p);
                    if let Some(own) = own {
                        self.facets.conn[f * nf + k] = own;
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::mesh::tests::square_tri6;
    use crate::Mesh;

    /// Vertex node at grid point (i, j) of `square_tri6(nx, _)` (vertices at even indices of the
    /// (2nx+1)-wide point grid).
    fn v(nx: usize, i: usize, j: usize) -> usize {
        (2 * j) * (2 * nx + 1) + 2 * i
    }

    fn horizontal_crack(
        m: &mut Mesh,
        nx: usize,
        j: usize,
        from: usize,
        to: usize,
    ) -> super::SplitReport {
        let edges: Vec<Vec<usize>> = (from..to)
            .map(|i| vec![v(nx, i, j), v(nx, i + 1, j)])
            .collect();
        m.split_facets(&edges).unwrap()
    }

    #[test]
    fn an_interior_crack_duplicates_all_but_its_tips() {
        // 4 x 4 square, crack along y = 0.5 from x = 0.25 to x = 0.75 (two edges)
        let mut m = square_tri6(4, 4);
        let n0 = m.coords.len();
        let r = horizontal_crack(&mut m, 4, 2, 1, 3);
        assert_eq!(r.faces, 0..2);
        // the middle vertex and the two mid-edge nodes get a copy; the tips do not
        assert_eq!(m.coords.len(), n0 + 3, "{:?}", r.copies);
        let copied: Vec<usize> = r.copies.iter().map(|&(_, f)| f).collect();
        assert!(copied.contains(&v(4, 2, 2)));
        assert!(!copied.contains(&v(4, 1, 2)) && !copied.contains(&v(4, 3, 2)));
        for &(new, from) in &r.copies {
            assert_eq!(m.parent(new), from);
            assert_eq!(m.coords[new], m.coords[from]);
        }
        // lips: same coordinates node by node, '+' normal into the '+' cell
        for f in 0..2 {
            let plus: Vec<usize> = m.lip_nodes(f, 0).collect();
            let minus: Vec<usize> = m.lip_nodes(f, 1).collect();
            assert_eq!(plus.len(), 3);
            for (a, b) in plus.iter().zip(&minus) {
                assert_eq!(m.coords[*a], m.coords[*b]);
                assert_eq!(m.parent(*a), m.parent(*b));
            }
            // mid-nodes are always separate, tips shared
            assert_ne!(plus[2], minus[2]);
            let (a, b) = (m.coords[plus[0]], m.coords[plus[1]]);
            let n = [-(b[1] - a[1]), b[0] - a[0]];
            let c = m.cells.vertices(m.crack_faces()[f].cells[0]);
            let centroid_y: f64 = c.iter().map(|&k| m.coords[k][1]).sum::<f64>() / 3.0;
            let centroid_x: f64 = c.iter().map(|&k| m.coords[k][0]).sum::<f64>() / 3.0;
            let into = (centroid_x - a[0]) * n[0] + (centroid_y - a[1]) * n[1];
            assert!(
                into > 0.0,
                "face {f}: normal {n:?} does not point into the + cell"
            );
        }
        // a second split at the tip x = 0.75 makes that vertex a through-vertex
        let r2 = horizontal_crack(&mut m, 4, 2, 3, 4);
        // the old tip (3, 2) is copied, the new edge's mid node too; (4, 2) is on the boundary
        // x = 1 and the crack now reaches it: copied as well
        let from: Vec<usize> = r2.copies.iter().map(|&(_, f)| f).collect();
        assert!(
            from.contains(&v(4, 3, 2)) && from.contains(&v(4, 4, 2)),
            "{from:?}"
        );
        assert_eq!(r2.copies.len(), 3);
        // face 1's lips now differ at its right vertex (the old tip)
        let plus: Vec<usize> = m.lip_nodes(1, 0).collect();
        let minus: Vec<usize> = m.lip_nodes(1, 1).collect();
        assert_ne!(plus[1], minus[1]);
        assert_ne!(
            plus[0], minus[0],
            "the middle vertex is split since the first call"
        );
        // boundary facets at x = 1 keep pointing at nodes of their own cells
        for f in 0..m.facets.len() {
            let c = m.cells.nodes(m.facet_cell[f]);
            assert!(m.facets.nodes(f).iter().all(|n| c.contains(n)));
        }
    }

    #[test]
    fn bad_splits_are_refused_without_change() {
        let mut m = square_tri6(2, 2);
        let before = m.clone();
        let e = m
            .split_facets(&[vec![v(2, 0, 0), v(2, 1, 0)]])
            .unwrap_err()
            .to_string();
        assert!(e.contains("on the boundary"), "{e}");
        let e = m
            .split_facets(&[vec![v(2, 0, 0), v(2, 2, 2)]])
            .unwrap_err()
            .to_string();
        assert!(e.contains("not a facet"), "{e}");
        let e = m
            .split_facets(&[vec![v(2, 0, 1), v(2, 1, 1)], vec![v(2, 1, 1), v(2, 0, 1)]])
            .unwrap_err()
            .to_string();
        assert!(e.contains("split already"), "{e}");
        assert_eq!(m, before);
        m.split_facets(&[vec![v(2, 0, 1), v(2, 1, 1)]]).unwrap();
        let e = m
            .split_facets(&[vec![v(2, 1, 1), v(2, 0, 1)]])
            .unwrap_err()
            .to_string();
        assert!(e.contains("split already"), "{e}");
    }

    #[test]
    fn tips_and_the_edge_a_tip_grows_into() {
        let mut m = square_tri6(4, 4);
        horizontal_crack(&mut m, 4, 2, 1, 3);
        let tips = m.crack_tips();
        assert_eq!(
            tips,
            vec![
                super::CrackTip {
                    vertex: v(4, 1, 2),
                    behind: v(4, 2, 2)
                },
                super::CrackTip {
                    vertex: v(4, 3, 2),
                    behind: v(4, 2, 2)
                },
            ]
        );
        // opening against a vertical principal stress: the right tip goes on along y = 0.5
        let right = tips[1];
        assert_eq!(
            m.growth_facet(&right, [0.0, 1.0, 0.0], |_| true),
            Some([v(4, 3, 2), v(4, 4, 2)])
        );
        // against a principal stress along x the crack turns: the tip at (3, 2) has edges up and
        // down (vertical) and a diagonal; the vertical ones point sideways (not ahead), so the
        // diagonal of the structured mesh is taken
        let turned = m.growth_facet(&right, [1.0, 0.0, 0.0], |_| true).unwrap();
        assert_ne!(turned[1], v(4, 4, 2));
        // a path restriction that refuses everything leaves no edge
        assert_eq!(m.growth_facet(&right, [0.0, 1.0, 0.0], |_| false), None);
        // after growing to the boundary x = 1 that tip is gone (the vertex there is a mouth)
        horizontal_crack(&mut m, 4, 2, 3, 4);
        assert_eq!(m.crack_tips(), vec![tips[0]]);
    }
}
