//! Multi-field degree-of-freedom numbering for the replicated mesh.
//!
//! Every rank builds the same [`DofMap`] from the same mesh and cell partition.
//!
//! - A node is owned by the lowest rank among the cells that contain it; all DOFs of a
//!   node (of every field) belong to its owner.
//! - Global DOF numbers are contiguous per rank (the PETSc ownership ranges): rank 0
//!   owns `0..n0`, rank 1 `n0..n0+n1`, ...
//! - Inside a rank the numbering is field-major: first all DOFs of field 0 on the
//!   rank's owned nodes (node-major, component-minor), then field 1, ... The owned
//!   nodes are ordered for locality by first appearance when walking the rank's cells
//!   in cell order (and each cell's nodes in local order).

use std::ops::Range;

use crate::mesh::Mesh;

/// On which nodes a field has DOFs.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Support {
    /// Every node (vertices and mid-edge nodes): the P2 displacement.
    AllNodes,
    /// Vertex nodes only: P1 pressure and temperature on a second-order mesh.
    Vertices,
}

/// A field to number: `ncomp` DOFs on every node of its support.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Field {
    /// Field name (`u`, `p`, `T` are the PCFieldSplit names).
    pub name: String,
    /// Number of components (dim for a displacement, 1 for a scalar).
    pub ncomp: usize,
    /// Nodes carrying the field.
    pub support: Support,
}

impl Field {
    /// Shorthand constructor.
    pub fn new(name: impl Into<String>, ncomp: usize, support: Support) -> Field {
        Field {
            name: name.into(),
            ncomp,
            support,
        }
    }
}

const NONE: usize = usize::MAX;

/// The DOF numbering of all fields on all ranks (see the module docs).
#[derive(Clone, Debug)]
pub struct DofMap {
    fields: Vec<Field>,
    nranks: usize,
    node_owner: Vec<usize>,
    /// Owned nodes of all ranks, rank after rank, each in its local order.
    local_nodes: Vec<usize>,
    /// `local_nodes[rank_node_offsets[r]..rank_node_offsets[r + 1]]` are rank r's.
    rank_node_offsets: Vec<usize>,
    /// `first_dof[f][node]`: DOF of component 0 of field f at node, or NONE.
    first_dof: Vec<Vec<usize>>,
    /// `field_starts[r * (nf + 1) + f]`: first DOF of field f on rank r; entry nf is
    /// the end of rank r's range.
    field_starts: Vec<usize>,
    is_vertex: Vec<bool>,
    /// Number of DOFs (all fields) at each node.
    node_ndofs: Vec<usize>,
}

impl DofMap {
    /// Numbers `fields` on `mesh` partitioned by `cell_part` (the rank of every cell,
    /// e.g. from [`crate::partition_cells`]) over `nranks` ranks.
    ///
    /// # Panics
    /// If `cell_part.len() != mesh.cells.len()`, a part is `>= nranks`, or a field has
    /// zero components.
    pub fn new(mesh: &Mesh, cell_part: &[usize], nranks: usize, fields: Vec<Field>) -> DofMap {
        let ncells = mesh.cells.len();
        let nnodes = mesh.coords.len();
        assert_eq!(
            cell_part.len(),
            ncells,
            "cell_part must have one entry per cell"
        );
        assert!(
            cell_part.iter().all(|&p| p < nranks),
            "cell_part has a part >= nranks ({nranks})"
        );
        assert!(
            fields.iter().all(|f| f.ncomp > 0),
            "a field has zero components"
        );

        // ownership: lowest rank among the cells containing the node
        let mut node_owner = vec![NONE; nnodes];
        for (c, nodes) in mesh.cells.iter().enumerate() {
            let p = cell_part[c];
            for &n in nodes {
                if p < node_owner[n] {
                    node_owner[n] = p;
                }
            }
        }
        // nodes in no cell (not produced by read_msh or Mesh::new) go to rank 0
        for o in node_owner.iter_mut().filter(|o| **o == NONE) {
            *o = 0;
        }

        // local order: first appearance walking each rank's cells in cell order
        let mut per_rank: Vec<Vec<usize>> = vec![Vec::new(); nranks.max(1)];
        let mut seen = vec![false; nnodes];
        for (c, nodes) in mesh.cells.iter().enumerate() {
            let p = cell_part[c];
            for &n in nodes {
                if node_owner[n] == p && !seen[n] {
                    seen[n] = true;
                    per_rank[p].push(n);
                }
            }
        }
        for (n, s) in seen.iter().enumerate() {
            if !s {
                per_rank[0].push(n);
            }
        }
        let mut rank_node_offsets = Vec::with_capacity(nranks + 1);
        let mut local_nodes = Vec::with_capacity(nnodes);
        rank_node_offsets.push(0);
        for (r, nodes) in per_rank.iter().enumerate() {
            local_nodes.extend_from_slice(nodes);
            if r < nranks {
                rank_node_offsets.push(local_nodes.len());
            }
        }
        drop(per_rank);

        let is_vertex = mesh.is_vertex();
        let supported = |f: &Field, n: usize| match f.support {
            Support::AllNodes => true,
            Support::Vertices => is_vertex[n],
        };
        let nf = fields.len();
        let mut first_dof = vec![vec![NONE; nnodes]; nf];
        let mut field_starts = Vec::with_capacity(nranks * (nf + 1));
        let mut next = 0usize;
        for r in 0..nranks {
            let nodes = &local_nodes[rank_node_offsets[r]..rank_node_offsets[r + 1]];
            for (fi, f) in fields.iter().enumerate() {
                field_starts.push(next);
                for &n in nodes {
                    if supported(f, n) {
                        first_dof[fi][n] = next;
                        next += f.ncomp;
                    }
                }
            }
            field_starts.push(next);
        }
        let node_ndofs = (0..nnodes)
            .map(|n| {
                fields
                    .iter()
                    .filter(|f| supported(f, n))
                    .map(|f| f.ncomp)
                    .sum()
            })
            .collect();
        DofMap {
            fields,
            nranks,
            node_owner,
            local_nodes,
            rank_node_offsets,
            first_dof,
            field_starts,
            is_vertex,
            node_ndofs,
        }
    }

    /// The fields, in numbering order (field index = position).
    pub fn fields(&self) -> &[Field] {
        &self.fields
    }

    /// Index of the field with this name.
    pub fn field_index(&self, name: &str) -> Option<usize> {
        self.fields.iter().position(|f| f.name == name)
    }

    /// Number of ranks the map was built for.
    pub fn nranks(&self) -> usize {
        self.nranks
    }

    /// Total number of DOFs (all fields, all ranks).
    pub fn n_global(&self) -> usize {
        if self.nranks == 0 {
            0
        } else {
            self.field_starts[self.field_starts.len() - 1]
        }
    }

    /// The global DOFs owned by `rank` (its PETSc ownership range).
    pub fn owned_range(&self, rank: usize) -> Range<usize> {
        let nf = self.fields.len();
        let base = rank * (nf + 1);
        self.field_starts[base]..self.field_starts[base + nf]
    }

    /// The DOFs of `field` owned by `rank`: a contiguous sub-range of
    /// [`DofMap::owned_range`].
    pub fn field_owned_range(&self, field: usize, rank: usize) -> Range<usize> {
        let base = rank * (self.fields.len() + 1);
        self.field_starts[base + field]..self.field_starts[base + field + 1]
    }

    /// The DOFs of `field` owned by `rank`, as a list (for PCFieldSplitSetIS).
    pub fn field_owned_dofs(&self, field: usize, rank: usize) -> Vec<usize> {
        self.field_owned_range(field, rank).collect()
    }

    /// The rank owning `node` (and all its DOFs).
    pub fn node_owner(&self, node: usize) -> usize {
        self.node_owner[node]
    }

    /// The nodes owned by `rank`, in the rank's local (DOF) order.
    pub fn owned_nodes(&self, rank: usize) -> &[usize] {
        &self.local_nodes[self.rank_node_offsets[rank]..self.rank_node_offsets[rank + 1]]
    }

    /// Global DOF of component `comp` of `field` at `node`; `None` if the field has no
    /// DOF there (a mid-edge node for a [`Support::Vertices`] field) or `comp` is out
    /// of range.
    pub fn dof(&self, field: usize, node: usize, comp: usize) -> Option<usize> {
        let f = self.fields.get(field)?;
        if comp >= f.ncomp {
            return None;
        }
        let d = *self.first_dof[field].get(node)?;
        (d != NONE).then_some(d + comp)
    }

    /// Number of DOFs (all fields) at `node`.
    pub fn node_ndofs(&self, node: usize) -> usize {
        self.node_ndofs[node]
    }

    /// The DOFs of `field` on `cell`: for each supported node of the cell in cell-node
    /// order (all nodes, or the vertices `0..n_vertices`), its components in order.
    /// `out` is cleared first.
    pub fn cell_dofs(&self, field: usize, mesh: &Mesh, cell: usize, out: &mut Vec<usize>) {
        out.clear();
        let f = &self.fields[field];
        let nodes = match f.support {
            Support::AllNodes => mesh.cells.nodes(cell),
            Support::Vertices => mesh.cells.vertices(cell),
        };
        let first = &self.first_dof[field];
        for &n in nodes {
            let d = first[n];
            debug_assert!(d != NONE);
            out.extend(d..d + f.ncomp);
        }
    }

    /// Sorted global DOFs (all fields) that `rank`'s cells touch but `rank` does not
    /// own (the ghost entries of its vectors).
    pub fn ghost_dofs(&self, mesh: &Mesh, cell_part: &[usize], rank: usize) -> Vec<usize> {
        let mut nodes: Vec<usize> = Vec::new();
        for (c, cn) in mesh.cells.iter().enumerate() {
            if cell_part[c] != rank {
                continue;
            }
            nodes.extend(cn.iter().copied().filter(|&n| self.node_owner[n] != rank));
        }
        nodes.sort_unstable();
        nodes.dedup();
        let mut dofs = Vec::with_capacity(nodes.len() * 4);
        for &n in &nodes {
            self.push_node_dofs(n, &mut dofs);
        }
        dofs.sort_unstable();
        dofs
    }

    fn push_node_dofs(&self, n: usize, out: &mut Vec<usize>) {
        for (fi, f) in self.fields.iter().enumerate() {
            let d = self.first_dof[fi][n];
            if d != NONE {
                out.extend(d..d + f.ncomp);
            }
        }
    }

    /// Exact MATMPIAIJ preallocation of `rank`'s rows: `(d_nnz, o_nnz)`, one entry per
    /// owned row in DOF order, counting columns inside / outside
    /// [`DofMap::owned_range`]. Every DOF of every field on a cell couples with every
    /// DOF on that cell; a row receives the contributions of all cells containing its
    /// node, whatever rank assembles them.
    pub fn preallocation(&self, mesh: &Mesh, rank: usize) -> (Vec<usize>, Vec<usize>) {
        let range = self.owned_range(rank);
        let mut d_nnz = vec![0usize; range.len()];
        let mut o_nnz = vec![0usize; range.len()];
        let (off, adj) = mesh.node_cells();
        let mut stamp = vec![NONE; mesh.coords.len()];
        for &n in self.owned_nodes(rank) {
            let (mut d, mut o) = (0usize, 0usize);
            for &c in &adj[off[n]..off[n + 1]] {
                for &m in mesh.cells.nodes(c) {
                    if stamp[m] == n {
                        continue;
                    }
                    stamp[m] = n;
                    if self.node_owner[m] == rank {
                        d += self.node_ndofs[m];
                    } else {
                        o += self.node_ndofs[m];
                    }
                }
            }
            for (fi, f) in self.fields.iter().enumerate() {
                let first = self.first_dof[fi][n];
                if first == NONE {
                    continue;
                }
                for row in first..first + f.ncomp {
                    d_nnz[row - range.start] = d;
                    o_nnz[row - range.start] = o;
                }
            }
        }
        (d_nnz, o_nnz)
    }

    /// A node numbering for output: nodes renumbered by owner rank, then by the
    /// rank's local order, so that each rank writes a contiguous block of rows of the
    /// node table. Returns `(new_of_old, rank_node_offsets)`: node `n` becomes row
    /// `new_of_old[n]`, and rank r writes rows
    /// `rank_node_offsets[r]..rank_node_offsets[r + 1]` (`nranks + 1` entries).
    pub fn output_node_numbering(&self) -> (Vec<usize>, Vec<usize>) {
        let mut new_of_old = vec![0usize; self.local_nodes.len()];
        for (i, &n) in self.local_nodes.iter().enumerate() {
            new_of_old[n] = i;
        }
        (new_of_old, self.rank_node_offsets.clone())
    }

    /// `true` for vertex nodes (the nodes of [`Support::Vertices`] fields).
    pub fn is_vertex(&self, node: usize) -> bool {
        self.is_vertex[node]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::tests::square_tri6;

    fn fields() -> Vec<Field> {
        vec![
            Field::new("u", 2, Support::AllNodes),
            Field::new("p", 1, Support::Vertices),
        ]
    }

    #[test]
    fn one_rank_numbering_is_field_major() {
        let m = square_tri6(2, 2);
        let part = vec![0; m.cells.len()];
        let dm = DofMap::new(&m, &part, 1, fields());
        let nv = m.is_vertex().iter().filter(|&&v| v).count();
        assert_eq!(dm.n_global(), 2 * m.coords.len() + nv);
        assert_eq!(dm.field_owned_range(0, 0), 0..2 * m.coords.len());
        // first cell's nodes come first, in cell order
        let c0 = m.cells.nodes(0);
        for (i, &n) in c0.iter().enumerate() {
            assert_eq!(dm.dof(0, n, 0), Some(2 * i));
            assert_eq!(dm.dof(0, n, 1), Some(2 * i + 1));
            assert_eq!(dm.dof(0, n, 2), None);
        }
        assert_eq!(dm.dof(1, c0[0], 0), Some(2 * m.coords.len()));
        assert_eq!(dm.dof(1, c0[3], 0), None, "mid-edge node has no pressure");
        let mut out = Vec::new();
        dm.cell_dofs(1, &m, 0, &mut out);
        assert_eq!(out.len(), 3);
        dm.cell_dofs(0, &m, 0, &mut out);
        assert_eq!(out, (0..12).collect::<Vec<_>>());
    }
}
