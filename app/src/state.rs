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

/// The (row, column) pairs of a COO assembly, in order.
pub type CooPairs = (Vec<usize>, Vec<usize>);

/// Collects element matrices for a COO assembly ([`Matrix::set_values_coo`]): their values in
/// the order given, and their (row, column) pairs once they differ from the matrix's layout
/// (a first assembly, or other blocks than the last time).
pub struct CooSink<'a> {
    layout: Option<(&'a [usize], &'a [usize])>,
    vals: Vec<f64>,
    fresh: Option<CooPairs>,
}

impl<'a> CooSink<'a> {
    /// A sink comparing its blocks with `layout` (a matrix's [`Matrix::coo_layout`]).
    pub fn new(layout: Option<(&'a [usize], &'a [usize])>) -> Self {
        let vals = Vec::with_capacity(layout.map_or(0, |(r, _)| r.len()));
        CooSink {
            layout,
            vals,
            fresh: None,
        }
    }

    /// The values, and the pairs if they are not the layout's.
    pub fn finish(mut self) -> (Vec<f64>, Option<CooPairs>) {
        let n = self.vals.len();
        if self.fresh.is_none() && self.layout.map(|(r, _)| r.len()) != Some(n) {
            self.diverge(n);
        }
        (self.vals, self.fresh)
    }

    /// Starts the pairs of their own from the layout's first `k`.
    fn diverge(&mut self, k: usize) {
        let (r, c) = self.layout.unwrap_or((&[], &[]));
        self.fresh = Some((r[..k].to_vec(), c[..k].to_vec()));
    }
}

impl MatrixSink for CooSink<'_> {
    type Error = petsc::Error;
    fn add(&mut self, rows: &[usize], cols: &[usize], vals: &[f64]) -> petsc::Result<()> {
        for (a, &i) in rows.iter().enumerate() {
            for (b, &j) in cols.iter().enumerate() {
                let k = self.vals.len();
                if self.fresh.is_none() {
                    let same = self
                        .layout
                        .is_some_and(|(r, c)| r.get(k) == Some(&i) && c.get(k) == Some(&j));
                    if !same {
                        self.diverge(k);
                    }
                }
                if let Some((r, c)) = &mut self.fresh {
                    r.push(i);
                    c.push(j);
                }
                self.vals.push(vals[a * cols.len() + b]);
            }
        }
        Ok(())
    }
}
