//! METIS element partition of the (replicated) mesh.
//!
//! Every rank runs the same deterministic partition on the same mesh and gets the same
//! answer, so the partition is never communicated.

use std::fmt;

use metis::Idx;

use crate::error::{MeshError, Result};
use crate::mesh::Mesh;

/// Seed of METIS's random number generator: fixed so every rank and every run agree.
const METIS_SEED: Idx = 4321;

/// Partitions the volume cells into `nparts` parts with METIS k-way on the element dual
/// graph (cells are adjacent when they share a facet: `ncommon` = number of facet
/// vertices, built on vertex nodes only). Deterministic (fixed seed and options).
/// Returns the part of every cell; `nparts == 1` gives all zeros.
///
/// Errors if `nparts` is 0, if METIS fails, or if any part would be empty.
pub fn partition_cells(mesh: &Mesh, nparts: usize) -> Result<Vec<usize>> {
    let ncells = mesh.cells.len();
    let err = |what: String| MeshError::Partition {
        ncells,
        nparts,
        what,
    };
    if nparts == 0 {
        return Err(err("zero parts asked for".into()));
    }
    if nparts == 1 {
        return Ok(vec![0; ncells]);
    }
    if nparts > ncells {
        return Err(err("more parts than cells: some part would be empty".into()));
    }
    let too_big = |_| err("mesh too large for METIS's 32-bit indices".into());
    let kind = mesh.cells.kind;
    let nv = kind.n_vertices();
    let ncommon = kind.facet_kind().map_or(1, |f| f.n_vertices());
    let mut eptr: Vec<Idx> = Vec::with_capacity(ncells + 1);
    let mut eind: Vec<Idx> = Vec::with_capacity(ncells * nv);
    eptr.push(0);
    for c in 0..ncells {
        for &n in mesh.cells.vertices(c) {
            eind.push(Idx::try_from(n).map_err(too_big)?);
        }
        eptr.push(Idx::try_from(eind.len()).map_err(too_big)?);
    }
    let ncommon = Idx::try_from(ncommon).map_err(too_big)?;
    let dual = metis::mesh_to_dual(&eptr, &eind, ncommon)
        .map_err(|e| err(format!("METIS_MeshToDual: {e}")))?;
    let nparts_idx = Idx::try_from(nparts).map_err(too_big)?;
    let mut part: Vec<Idx> = vec![0; ncells];
    metis::Graph::new(1, nparts_idx, dual.xadj(), dual.adjncy())
        .map_err(|e| err(format!("METIS graph: {e}")))?
        .set_option(metis::option::Seed(METIS_SEED))
        .set_option(metis::option::NIter(10))
        .set_option(metis::option::NCuts(1))
        .part_kway(&mut part)
        .map_err(|e| err(format!("METIS_PartGraphKway: {e}")))?;
    let part: Vec<usize> = part
        .into_iter()
        .map(|p| usize::try_from(p).expect("METIS part numbers are >= 0"))
        .collect();
    let stats = PartitionStats::new(&part, nparts);
    if let Some(empty) = stats.cells_per_part.iter().position(|&n| n == 0) {
        return Err(err(format!("METIS left part {empty} empty")));
    }
    Ok(part)
}

/// Load balance of a cell partition.
#[derive(Clone, Debug, PartialEq)]
pub struct PartitionStats {
    /// Number of cells of each part.
    pub cells_per_part: Vec<usize>,
    /// max / mean of `cells_per_part` (1 is perfect balance).
    pub imbalance: f64,
}

impl PartitionStats {
    /// Counts the cells per part. Parts are `0..nparts`; a part number `>= nparts`
    /// panics.
    pub fn new(cell_part: &[usize], nparts: usize) -> PartitionStats {
        let mut cells_per_part = vec![0usize; nparts];
        for &p in cell_part {
            cells_per_part[p] += 1;
        }
        let max = cells_per_part.iter().copied().max().unwrap_or(0);
        let mean = cell_part.len() as f64 / nparts.max(1) as f64;
        let imbalance = if mean > 0.0 { max as f64 / mean } else { 1.0 };
        PartitionStats {
            cells_per_part,
            imbalance,
        }
    }
}

impl fmt::Display for PartitionStats {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let min = self.cells_per_part.iter().copied().min().unwrap_or(0);
        let max = self.cells_per_part.iter().copied().max().unwrap_or(0);
        write!(
            f,
            "partition: {} parts, cells per part min {min} max {max}, imbalance {:.3} (max/mean)",
            self.cells_per_part.len(),
            self.imbalance
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::tests::square_tri6;

    #[test]
    fn three_parts_of_2048_cells_are_balanced_and_deterministic() {
        let m = square_tri6(32, 32);
        assert_eq!(m.cells.len(), 2048);
        let a = partition_cells(&m, 3).unwrap();
        let b = partition_cells(&m, 3).unwrap();
        assert_eq!(a, b, "partition is not deterministic");
        let s = PartitionStats::new(&a, 3);
        assert!(s.cells_per_part.iter().all(|&n| n > 0), "{s}");
        assert!(s.imbalance < 1.1, "{s}");
        assert!(s.to_string().contains("3 parts"), "{s}");
        // parts are compact: cut facets far fewer than a random split would give
        let (off, adj) = m.node_cells();
        let mut cut_vertices = 0;
        for n in 0..m.coords.len() {
            let first = a[adj[off[n]]];
            if adj[off[n]..off[n + 1]].iter().any(|&c| a[c] != first) {
                cut_vertices += 1;
            }
        }
        assert!(
            cut_vertices < 400,
            "{cut_vertices} nodes on part boundaries"
        );
    }

    #[test]
    fn one_part_and_errors() {
        let m = square_tri6(2, 2);
        assert_eq!(partition_cells(&m, 1).unwrap(), vec![0; 8]);
        let e = partition_cells(&m, 9).unwrap_err().to_string();
        assert!(e.contains("more parts than cells"), "{e}");
        assert!(partition_cells(&m, 0).is_err());
        // METIS k-way may leave parts empty on tiny graphs: that is an error, not a
        // partition with an idle rank
        match partition_cells(&m, 8) {
            Ok(p) => {
                let mut q = p.clone();
                q.sort_unstable();
                assert_eq!(q, (0..8).collect::<Vec<_>>());
            }
            Err(e) => assert!(e.to_string().contains("empty"), "{e}"),
        }
    }
}
