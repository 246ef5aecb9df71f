use std::fmt;
use std::path::Path;

use crate::cell::CellKind;
use crate::error::{MeshError, Result};

/// A block of cells of one kind, stored as flat connectivity (node indices into
/// [`Mesh::coords`], `kind.n_nodes()` per cell, gmsh local node order).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Cells {
    /// The kind of every cell of the block.
    pub kind: CellKind,
    /// Flat connectivity, `len() * kind.n_nodes()` node indices.
    pub conn: Vec<usize>,
}

impl Cells {
    /// An empty block of the given kind.
    pub fn empty(kind: CellKind) -> Cells {
        Cells {
            kind,
            conn: Vec::new(),
        }
    }

    /// Number of cells.
    pub fn len(&self) -> usize {
        self.conn.len() / self.kind.n_nodes()
    }

    /// True if there is no cell.
    pub fn is_empty(&self) -> bool {
        self.conn.is_empty()
    }

    /// The nodes of cell `i` in local (gmsh) order.
    pub fn nodes(&self, i: usize) -> &[usize] {
        let n = self.kind.n_nodes();
        &self.conn[i * n..(i + 1) * n]
    }

    /// The vertex nodes of cell `i` (the first `kind.n_vertices()` nodes).
    pub fn vertices(&self, i: usize) -> &[usize] {
        &self.nodes(i)[..self.kind.n_vertices()]
    }

    /// Iterator over the node lists of all cells.
    pub fn iter(&self) -> impl ExactSizeIterator<Item = &[usize]> + '_ {
        self.conn.chunks_exact(self.kind.n_nodes())
    }
}

/// A gmsh physical group.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Group {
    /// Name from `$PhysicalNames`; a group without a name is named by its tag (`"7"`).
    pub name: String,
    /// Dimension of the group's entities (gmsh physical dimension).
    pub dim: usize,
    /// gmsh physical tag (unique per dimension).
    pub tag: usize,
    /// Sorted, unique indices: cell indices if `dim == mesh.dim`, facet indices if
    /// `dim == mesh.dim - 1`, node indices otherwise (points, and curves in 3D).
    pub entities: Vec<usize>,
}

/// What the entities of a group index.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum GroupTarget {
    /// Indices into [`Mesh::cells`].
    Cells,
    /// Indices into [`Mesh::facets`].
    Facets,
    /// Indices into [`Mesh::coords`].
    Nodes,
}

/// A replicated finite-element mesh: every rank holds all of it.
#[derive(Clone, Debug, PartialEq)]
pub struct Mesh {
    /// Topological dimension of the volume cells (1, 2 or 3). 2D meshes lie in the
    /// xy plane (z = 0).
    pub dim: usize,
    /// Node coordinates (m); always three components, unused ones are 0.
    pub coords: Vec<[f64; 3]>,
    /// The volume cells (dimension `dim`), one kind per mesh, positively oriented
    /// (positive area in the xy plane in 2D, positive volume in 3D).
    pub cells: Cells,
    /// The (dim-1)-dimensional elements the mesh file carries (in gmsh, those in
    /// physical groups), of kind `cells.kind.facet_kind()`, gmsh node order as written.
    pub facets: Cells,
    /// For each facet, the volume cell it is a face of (the lowest-index one if two
    /// cells share it, e.g. for an interior interface).
    pub facet_cell: Vec<usize>,
    /// Physical groups, sorted by (dim, tag).
    pub groups: Vec<Group>,
    /// Split facets and copied nodes (see [`crate::crack`]); empty until the first split.
    pub(crate) crack: crate::crack::Crack,
}

/// Per-group line of [`MeshStats`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct GroupStats {
    /// Group name.
    pub name: String,
    /// Group dimension.
    pub dim: usize,
    /// gmsh physical tag.
    pub tag: usize,
    /// What `count` counts.
    pub target: GroupTarget,
    /// Number of entities (cells, facets or nodes).
    pub count: usize,
}

/// Summary of a mesh, printed by `porofrac check`.
#[derive(Clone, Debug, PartialEq)]
pub struct MeshStats {
    /// Mesh dimension.
    pub dim: usize,
    /// Cell kind.
    pub kind: CellKind,
    /// Number of nodes.
    pub nodes: usize,
    /// Number of vertex nodes (corner nodes; the P1 nodes).
    pub vertices: usize,
    /// Number of volume cells.
    pub cells: usize,
    /// Number of facets.
    pub facets: usize,
    /// Lower corner of the bounding box (m).
    pub bbox_min: [f64; 3],
    /// Upper corner of the bounding box (m).
    pub bbox_max: [f64; 3],
    /// Shortest straight vertex-to-vertex cell edge (m).
    pub min_edge: f64,
    /// Longest straight vertex-to-vertex cell edge (m).
    pub max_edge: f64,
    /// The physical groups with their entity counts.
    pub groups: Vec<GroupStats>,
}

impl fmt::Display for MeshStats {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let fk = self.kind.facet_kind().map_or("-", |k| k.name());
        writeln!(
            f,
            "mesh: {}D, {} {} cells, {} nodes ({} vertices), {} {} facets",
            self.dim, self.cells, self.kind, self.nodes, self.vertices, self.facets, fk
        )?;
        let [a, b, c] = self.bbox_min;
        let [x, y, z] = self.bbox_max;
        writeln!(f, "bounding box: [{a}, {b}, {c}] .. [{x}, {y}, {z}] m")?;
        writeln!(
            f,
            "edge length: min {:.4e} m, max {:.4e} m",
            self.min_edge, self.max_edge
        )?;
        if self.groups.is_empty() {
            return writeln!(f, "physical groups: none");
        }
        writeln!(f, "physical groups:")?;
        let w = self
            .groups
            .iter()
            .map(|g| g.name.len())
            .max()
            .unwrap_or(4)
            .max(4);
        writeln!(f, "  dim  tag  {:<w$}  entities", "name")?;
        for g in &self.groups {
            let what = match g.target {
                GroupTarget::Cells => "cells",
                GroupTarget::Facets => "facets",
                GroupTarget::Nodes => "nodes",
            };
            writeln!(
                f,
                "  {:<3}  {:<3}  {:<w$}  {} {}",
                g.dim, g.tag, g.name, g.count, what
            )?;
        }
        Ok(())
    }
}

impl Mesh {
    /// Builds a mesh from its parts and checks it: node indices in range, every node
    /// used by a volume cell, facets of kind `cells.kind.facet_kind()` that are faces of
    /// a cell (`facet_cell` is computed here), group entities in range and sorted.
    /// Cells are taken as given (no reorientation).
    pub fn new(
        coords: Vec<[f64; 3]>,
        cells: Cells,
        facets: Cells,
        groups: Vec<Group>,
    ) -> Result<Mesh> {
        Mesh::build(coords, cells, facets, groups).map_err(|what| MeshError::Invalid { what })
    }

    pub(crate) fn build(
        coords: Vec<[f64; 3]>,
        cells: Cells,
        facets: Cells,
        mut groups: Vec<Group>,
    ) -> std::result::Result<Mesh, String> {
        let dim = cells.kind.dim();
        if dim == 0 {
            return Err("volume cells must have dimension 1, 2 or 3, not points".into());
        }
        if cells.is_empty() {
            return Err("no volume cells".into());
        }
        let fk = cells.kind.facet_kind().expect("dim >= 1 has facets");
        if facets.kind != fk {
            return Err(format!(
                "facets are {} but {} cells have {} facets",
                facets.kind, cells.kind, fk
            ));
        }
        for (what, c) in [("cell", &cells), ("facet", &facets)] {
            if c.conn.len() % c.kind.n_nodes() != 0 {
                return Err(format!(
                    "{what} connectivity length {} is not a multiple of {}",
                    c.conn.len(),
                    c.kind.n_nodes()
                ));
            }
            if let Some(&n) = c.conn.iter().find(|&&n| n >= coords.len()) {
                return Err(format!(
                    "{what} connectivity refers to node {n}, there are {} nodes",
                    coords.len()
                ));
            }
        }
        let mut used = vec![false; coords.len()];
        for &n in &cells.conn {
            used[n] = true;
        }
        if let Some(n) = used.iter().position(|u| !u) {
            return Err(format!("node {n} belongs to no volume cell"));
        }
        let (off, adj) = node_cells_csr(&cells, coords.len());
        let mut facet_cell = Vec::with_capacity(facets.len());
        let nfv = fk.n_vertices();
        for (fi, fnodes) in facets.iter().enumerate() {
            let fv = &fnodes[..nfv];
            let cands = &adj[off[fv[0]]..off[fv[0] + 1]];
            let found = cands.iter().copied().find(|&c| {
                let cv = cells.vertices(c);
                fv.iter().all(|v| cv.contains(v))
            });
            let Some(c) = found else {
                return Err(format!(
                    "facet {fi} ({fk} with nodes {fnodes:?}) is not a face of any {} cell",
                    cells.kind
                ));
            };
            // the full node set (mid-edge nodes too) must match the cell's facet
            let l = local_facet_of(cells.kind, cells.nodes(c), fv)
                .ok_or_else(|| format!("facet {fi}: internal error, no local facet"))?;
            let cn = cells.nodes(c);
            let mut a: Vec<usize> = cells.kind.facets()[l].iter().map(|&i| cn[i]).collect();
            let mut b = fnodes.to_vec();
            a.sort_unstable();
            b.sort_unstable();
            if a != b {
                return Err(format!(
                    "facet {fi} has the vertices of a face of cell {c} but nodes {fnodes:?} \
                     differ from the face's nodes"
                ));
            }
            facet_cell.push(c);
        }
        for g in &mut groups {
            let (target, n) = match group_target(dim, g.dim) {
                GroupTarget::Cells => ("cells", cells.len()),
                GroupTarget::Facets => ("facets", facets.len()),
                GroupTarget::Nodes => ("nodes", coords.len()),
            };
            g.entities.sort_unstable();
            g.entities.dedup();
            if let Some(&e) = g.entities.last() {
                if e >= n {
                    return Err(format!(
                        "group '{}' (dim {}) refers to entity {e}, there are {n} {target}",
                        g.name, g.dim
                    ));
                }
            }
        }
        groups.sort_by_key(|g| (g.dim, g.tag));
        Ok(Mesh {
            dim,
            coords,
            cells,
            facets,
            facet_cell,
            groups,
            crack: Default::default(),
        })
    }

    /// Reads a gmsh msh 4.1 file (ascii or binary). See the crate docs of
    /// [`crate::Mesh`] fields for what is kept: gmsh node tags are compacted to `0..n`
    /// (increasing tag order) keeping only the nodes of the volume cells; volume cells
    /// are reoriented to positive orientation.
    pub fn read_msh(path: impl AsRef<Path>) -> Result<Mesh> {
        crate::msh::read_msh(path.as_ref())
    }

    /// Parses the content of a gmsh msh 4.1 file (ascii or binary) already in memory, as
    /// [`Mesh::read_msh`] does after reading the file; `name` is the file the bytes came
    /// from and only names it in error messages. Any input gives a mesh or an error,
    /// never a panic.
    pub fn parse_msh(bytes: &[u8], name: impl AsRef<Path>) -> Result<Mesh> {
        crate::msh::parse_msh(bytes, name.as_ref())
    }

    /// The group with this name; if several groups of different dimensions share the
    /// name, the one of highest dimension.
    pub fn group(&self, name: &str) -> Option<&Group> {
        self.groups.iter().rev().find(|g| g.name == name)
    }

    /// What the entities of groups of dimension `dim` index in this mesh.
    pub fn group_target(&self, dim: usize) -> GroupTarget {
        group_target(self.dim, dim)
    }

    /// Sorted unique nodes of a group's entities (all nodes, vertices and mid-edge).
    pub fn group_nodes(&self, group: &Group) -> Vec<usize> {
        let mut nodes: Vec<usize> = match self.group_target(group.dim) {
            GroupTarget::Nodes => return group.entities.clone(),
            GroupTarget::Cells => group
                .entities
                .iter()
                .flat_map(|&c| self.cells.nodes(c).iter().copied())
                .collect(),
            GroupTarget::Facets => group
                .entities
                .iter()
                .flat_map(|&f| self.facets.nodes(f).iter().copied())
                .collect(),
        };
        nodes.sort_unstable();
        nodes.dedup();
        nodes
    }

    /// `true` for vertex (corner) nodes, `false` for mid-edge nodes.
    pub fn is_vertex(&self) -> Vec<bool> {
        let mut v = vec![false; self.coords.len()];
        for c in 0..self.cells.len() {
            for &n in self.cells.vertices(c) {
                v[n] = true;
            }
        }
        v
    }

    /// Node-to-cell adjacency in CSR form `(offsets, cells)`: the cells containing node
    /// `n` are `cells[offsets[n]..offsets[n + 1]]`, in increasing order.
    pub fn node_cells(&self) -> (Vec<usize>, Vec<usize>) {
        node_cells_csr(&self.cells, self.coords.len())
    }

    /// Which local facet of `facet_cell[facet]` the facet is (index into
    /// `cells.kind.facets()`).
    pub fn local_facet(&self, facet: usize) -> usize {
        let fk = self.facets.kind;
        let fv = &self.facets.nodes(facet)[..fk.n_vertices()];
        let c = self.facet_cell[facet];
        local_facet_of(self.cells.kind, self.cells.nodes(c), fv)
            .expect("facet_cell is consistent by construction")
    }

    /// Summary numbers for `porofrac check`.
    pub fn stats(&self) -> MeshStats {
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for x in &self.coords {
            for d in 0..3 {
                lo[d] = lo[d].min(x[d]);
                hi[d] = hi[d].max(x[d]);
            }
        }
        let (mut emin, mut emax) = (f64::INFINITY, 0.0f64);
        for nodes in self.cells.iter() {
            for &[a, b] in self.cells.kind.edges() {
                let (p, q) = (self.coords[nodes[a]], self.coords[nodes[b]]);
                let l =
                    ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt();
                emin = emin.min(l);
                emax = emax.max(l);
            }
        }
        MeshStats {
            dim: self.dim,
            kind: self.cells.kind,
            nodes: self.coords.len(),
            vertices: self.is_vertex().iter().filter(|&&v| v).count(),
            cells: self.cells.len(),
            facets: self.facets.len(),
            bbox_min: lo,
            bbox_max: hi,
            min_edge: emin,
            max_edge: emax,
            groups: self
                .groups
                .iter()
                .map(|g| GroupStats {
                    name: g.name.clone(),
                    dim: g.dim,
                    tag: g.tag,
                    target: self.group_target(g.dim),
                    count: g.entities.len(),
                })
                .collect(),
        }
    }
}

fn group_target(mesh_dim: usize, dim: usize) -> GroupTarget {
    if dim == mesh_dim {
        GroupTarget::Cells
    } else if dim + 1 == mesh_dim {
        GroupTarget::Facets
    } else {
        GroupTarget::Nodes
    }
}

/// Local facet of a cell whose vertex set equals `fv`.
fn local_facet_of(kind: CellKind, cell_nodes: &[usize], fv: &[usize]) -> Option<usize> {
    let nfv = fv.len();
    kind.facets()
        .iter()
        .position(|lf| lf[..nfv].iter().all(|&i| fv.contains(&cell_nodes[i])))
}

pub(crate) fn node_cells_csr(cells: &Cells, n_nodes: usize) -> (Vec<usize>, Vec<usize>) {
    let mut off = vec![0usize; n_nodes + 1];
    for &n in &cells.conn {
        off[n + 1] += 1;
    }
    for i in 0..n_nodes {
        off[i + 1] += off[i];
    }
    let mut pos = off.clone();
    let mut adj = vec![0usize; cells.conn.len()];
    for (c, nodes) in cells.iter().enumerate() {
        for &n in nodes {
            adj[pos[n]] = c;
            pos[n] += 1;
        }
    }
    // a node appears at most once per cell, and cells are visited in order: sorted
    (off, adj)
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// Structured `nx` x `ny` Tri6 mesh of the unit square (two triangles per square,
    /// counter-clockwise). Groups: "domain" (all cells), "bottom" (facets y = 0),
    /// "corner" (node at the origin).
    pub(crate) fn square_tri6(nx: usize, ny: usize) -> Mesh {
        // grid of (2nx+1) x (2ny+1) points; vertices at even indices
        let (px, py) = (2 * nx + 1, 2 * ny + 1);
        let id = |i: usize, j: usize| j * px + i;
        let coords: Vec<[f64; 3]> = (0..py)
            .flat_map(|j| {
                (0..px).map(move |i| [i as f64 / (2 * nx) as f64, j as f64 / (2 * ny) as f64, 0.0])
            })
            .collect();
        let mut conn = Vec::new();
        for j in 0..ny {
            for i in 0..nx {
                let (i0, j0) = (2 * i, 2 * j);
                // lower-right triangle (a, b, c), upper-left (a, c, d)
                let a = (i0, j0);
                let b = (i0 + 2, j0);
                let c = (i0 + 2, j0 + 2);
                let d = (i0, j0 + 2);
                for [p, q, r] in [[a, b, c], [a, c, d]] {
                    let m =
                        |u: (usize, usize), v: (usize, usize)| id((u.0 + v.0) / 2, (u.1 + v.1) / 2);
                    conn.extend([
                        id(p.0, p.1),
                        id(q.0, q.1),
                        id(r.0, r.1),
                        m(p, q),
                        m(q, r),
                        m(r, p),
                    ]);
                }
            }
        }
        let mut fconn = Vec::new();
        for i in 0..nx {
            fconn.extend([id(2 * i, 0), id(2 * i + 2, 0), id(2 * i + 1, 0)]);
        }
        let cells = Cells {
            kind: CellKind::Tri6,
            conn,
        };
        let ncells = cells.len();
        // drop nothing: every grid point is a vertex or a mid-edge node of some cell
        Mesh::new(
            coords,
            cells,
            Cells {
                kind: CellKind::Line3,
                conn: fconn,
            },
            vec![
                Group {
                    name: "domain".into(),
                    dim: 2,
                    tag: 1,
                    entities: (0..ncells).collect(),
                },
                Group {
                    name: "bottom".into(),
                    dim: 1,
                    tag: 2,
                    entities: (0..nx).collect(),
                },
                Group {
                    name: "corner".into(),
                    dim: 0,
                    tag: 3,
                    entities: vec![0],
                },
            ],
        )
        .unwrap()
    }

    #[test]
    fn structured_square_is_consistent() {
        let m = square_tri6(3, 2);
        assert_eq!(m.cells.len(), 12);
        assert_eq!(m.coords.len(), 7 * 5);
        assert_eq!(m.facets.len(), 3);
        let s = m.stats();
        assert_eq!(s.vertices, 4 * 3);
        assert_eq!(m.facet_cell, vec![0, 2, 4]);
        for f in 0..3 {
            assert_eq!(m.local_facet(f), 0);
        }
        assert_eq!(m.group("bottom").unwrap().dim, 1);
        assert_eq!(
            m.group_nodes(m.group("bottom").unwrap()),
            vec![0, 1, 2, 3, 4, 5, 6]
        );
        assert!(m.group("nope").is_none());
        let text = s.to_string();
        assert!(text.contains("12 tri6 cells"), "{text}");
        assert!(text.contains("bottom"), "{text}");
        assert!((s.min_edge - 1.0 / 3.0).abs() < 1e-12, "{}", s.min_edge);
    }

    #[test]
    fn new_rejects_bad_meshes() {
        let m = square_tri6(1, 1);
        // facet that is not a face
        let bad = Mesh::new(
            m.coords.clone(),
            m.cells.clone(),
            Cells {
                kind: CellKind::Line3,
                conn: vec![2, 6, 4],
            },
            vec![],
        );
        let e = bad.unwrap_err().to_string();
        assert!(e.contains("not a face"), "{e}");
        // the diagonal is a face, but not with this mid-node
        let e = Mesh::new(
            m.coords.clone(),
            m.cells.clone(),
            Cells {
                kind: CellKind::Line3,
                conn: vec![0, 8, 1],
            },
            vec![],
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("differ from the face's nodes"), "{e}");
        // wrong facet kind
        let e = Mesh::new(
            m.coords.clone(),
            m.cells.clone(),
            Cells::empty(CellKind::Line2),
            vec![],
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("facets are line2"), "{e}");
        // unused node
        let mut coords = m.coords.clone();
        coords.push([5.0, 5.0, 0.0]);
        let e = Mesh::new(
            coords,
            m.cells.clone(),
            Cells::empty(CellKind::Line3),
            vec![],
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("belongs to no volume cell"), "{e}");
        // group out of range
        let e = Mesh::new(
            m.coords.clone(),
            m.cells.clone(),
            Cells::empty(CellKind::Line3),
            vec![Group {
                name: "g".into(),
                dim: 2,
                tag: 1,
                entities: vec![7],
            }],
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("group 'g'"), "{e}");
    }
}
