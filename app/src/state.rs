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

/// Adds element matrices into a PETSc matrix.
pub struct MatSink<'a>(pub &'a mut Matrix);

impl MatrixSink for MatSink<'_> {
    type Error = petsc::Error;
    fn add(&mut self, rows: &[usize], cols: &[usize], vals: &[f64]) -> petsc::Result<()> {
        self.0.add_values(rows, cols, vals)
    }
}
