//! Adapters between PETSc objects and the physics crate's assembly traits.

use petsc::{InsertMode, Matrix, Vector};
use porofrac_physics::assembly::{DofValues, MatrixSink, VectorSink};

/// A copy of a ghosted vector's local form: the rank's owned entries followed by its ghosts,
/// read by global DOF number.
pub struct LocalValues {
    start: usize,
    values: Vec<f64>,
    ghosts: Vec<usize>,
}

impl LocalValues {
    /// Copies the local form of `v` (call `v.ghost_update()` first). `ghosts` are the sorted global
    /// DOFs the vector was created with.
    pub fn new(v: &Vector, ghosts: &[usize]) -> petsc::Result<Self> {
        let (start, _) = v.ownership_range()?;
        let values = v.with_local_form(|a| a.to_vec())?;
        Ok(LocalValues {
            start,
            values,
            ghosts: ghosts.to_vec(),
        })
    }
}

impl DofValues for LocalValues {
    fn value(&self, dof: usize) -> f64 {
        let n_owned = self.values.len() - self.ghosts.len();
        if (self.start..self.start + n_owned).contains(&dof) {
            self.values[dof - self.start]
        } else {
            let i = self
                .ghosts
                .binary_search(&dof)
                .unwrap_or_else(|_| panic!("DOF {dof} is neither owned nor a ghost"));
            self.values[n_owned + i]
        }
    }
}

/// Adds element vectors into a PETSc vector (off-rank rows are sent at assembly).
pub struct VecSink<'a>(pub &'a mut Vector);

impl VectorSink for VecSink<'_> {
    type Error = petsc::Error;
    fn add(&mut self, rows: &[usize], vals: &[f64]) -> petsc::Result<()> {
        self.0.set_values(rows, vals, InsertMode::Add)
    }
}

/// Adds element matrices into a PETSc matrix, each block with its rows and columns in
/// ascending order: PETSc's AIJ insertion then searches each row for the next column from
/// where it found the previous one, not from the row's start.
pub struct MatSink<'a> {
    matrix: &'a mut Matrix,
    /// The block's rows, columns and values in ascending order (reused from block to block).
    sorted: (Vec<usize>, Vec<usize>, Vec<f64>),
    /// The orders of the rows and the columns.
    order: (Vec<usize>, Vec<usize>),
}

impl<'a> MatSink<'a> {
    /// The sink of `matrix`.
    pub fn new(matrix: &'a mut Matrix) -> Self {
        MatSink {
            matrix,
            sorted: Default::default(),
            order: Default::default(),
        }
    }
}

/// `order` the positions of `idx` in ascending order of their values, `sorted` those values.
fn ascending(idx: &[usize], order: &mut Vec<usize>, sorted: &mut Vec<usize>) {
    order.clear();
    order.extend(0..idx.len());
    order.sort_unstable_by_key(|&k| idx[k]);
    sorted.clear();
    sorted.extend(order.iter().map(|&k| idx[k]));
}

impl MatrixSink for MatSink<'_> {
    type Error = petsc::Error;
    fn add(&mut self, rows: &[usize], cols: &[usize], vals: &[f64]) -> petsc::Result<()> {
        let (r, c, v) = &mut self.sorted;
        let (ro, co) = &mut self.order;
        ascending(rows, ro, r);
        ascending(cols, co, c);
        v.clear();
        for &i in ro.iter() {
            let row = &vals[i * cols.len()..(i + 1) * cols.len()];
            v.extend(co.iter().map(|&j| row[j]));
        }
        self.matrix.add_values(r, c, v)
    }
}
