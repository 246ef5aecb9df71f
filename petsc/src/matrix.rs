//! Sparse matrices (`Mat`, AIJ format).

use petsc_sys as sys;

use crate::error::chk;
use crate::{
    alive, comm, to_int, to_usize, type_name, with_ints, Error, InsertMode, NotSend, Petsc, Result,
    Vector,
};

/// Storage statistics of a matrix, summed over all ranks (MatGetInfo with MAT_GLOBAL_SUM).
///
/// With exact preallocation, `nz_allocated == nz_used` and `mallocs == 0` after assembly.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MatInfo {
    /// Nonzeros allocated.
    pub nz_allocated: u64,
    /// Nonzeros stored.
    pub nz_used: u64,
    /// Allocated but unused.
    pub nz_unneeded: u64,
    /// Mallocs during MatSetValues (0 when the preallocation sufficed).
    pub mallocs: u64,
    /// Number of assemblies so far.
    pub assemblies: u64,
}

/// A sparse matrix (`MATAIJ`: MPIAIJ in parallel, SeqAIJ on one rank) on `PETSC_COMM_WORLD`.
pub struct Matrix {
    raw: sys::Mat,
    /// The (row, column) of every value of a COO assembly, in order
    /// ([`Matrix::set_preallocation_coo`]).
    coo: Option<(Vec<usize>, Vec<usize>)>,
    _not_send: NotSend,
}

impl Matrix {
    /// An AIJ matrix with exact preallocation.
    ///
    /// Sizes are this rank's rows/columns (`n_local_*`) and the totals (`n_global_*`). The column
    /// layout is that of the vectors `x` in `y = A x`. `d_nnz[i]` / `o_nnz[i]` are, for local row
    /// `i`, the number of nonzeros in the columns this rank owns (the diagonal block) and in the
    /// other columns; both slices have `n_local_rows` entries (scalar rows, also when
    /// `block_size > 1`). `block_size` (e.g. the space dimension for displacement) is recorded for
    /// solvers such as GAMG; local sizes must be multiples of it.
    ///
    /// `MAT_NEW_NONZERO_ALLOCATION_ERR` is on: inserting outside the preallocation is an error
    /// (code 63, "New nonzero at (i,j) caused a malloc"). Explicit zeros passed to
    /// [`Matrix::add_values`] are stored entries, so count the full element blocks.
    /// MatSetFromOptions is not called, so the type is always AIJ whatever `-mat_type` says.
    #[allow(clippy::too_many_arguments)]
    pub fn new_aij(
        _p: &Petsc,
        n_local_rows: usize,
        n_local_cols: usize,
        n_global_rows: usize,
        n_global_cols: usize,
        block_size: usize,
        d_nnz: &[usize],
        o_nnz: &[usize],
    ) -> Result<Self> {
        if d_nnz.len() != n_local_rows || o_nnz.len() != n_local_rows {
            return Err(Error::invalid(format!(
                "new_aij: d_nnz has {} and o_nnz {} entries, expected one per local row ({})",
                d_nnz.len(),
                o_nnz.len(),
                n_local_rows
            )));
        }
        if block_size == 0 || n_local_rows % block_size != 0 || n_local_cols % block_size != 0 {
            return Err(Error::invalid(format!(
                "new_aij: local sizes {n_local_rows} x {n_local_cols} are not multiples of block size {block_size}"
            )));
        }
        let (m, n) = (to_int(n_local_rows)?, to_int(n_local_cols)?);
        let (big_m, big_n) = (to_int(n_global_rows)?, to_int(n_global_cols)?);
        let bs = to_int(block_size)?;
        let mut raw: sys::Mat = std::ptr::null_mut();
        // SAFETY: valid communicator; `raw` receives the new Mat, owned by the returned value (built
        // right after so that it is destroyed on a later error).
        unsafe { chk!(MatCreate(comm(), &mut raw))? };
        let mat = Matrix {
            raw,
            coo: None,
            _not_send: NotSend::default(),
        };
        // SAFETY: `mat.raw` is a valid, not yet set up Mat; sizes, type and block size are set
        // before preallocation as PETSc requires.
        unsafe {
            chk!(MatSetSizes(mat.raw, m, n, big_m, big_n))?;
            chk!(MatSetType(mat.raw, sys::MATAIJ.as_ptr().cast()))?;
            chk!(MatSetBlockSizes(mat.raw, bs, bs))?;
        }
        with_ints(d_nnz, |d| {
            with_ints(o_nnz, |o| {
                // SAFETY: `d` and `o` hold one count per local row, alive for the calls; PETSc copies
                // them. The Seq/MPI variants are no-ops for the other type, so exactly one applies.
                unsafe {
                    chk!(MatSeqAIJSetPreallocation(mat.raw, 0, d.as_ptr()))?;
                    chk!(MatMPIAIJSetPreallocation(
                        mat.raw,
                        0,
                        d.as_ptr(),
                        0,
                        o.as_ptr()
                    ))
                }
            })
        })?;
        // SAFETY: `mat.raw` is a valid, preallocated Mat.
        unsafe {
            chk!(MatSetOption(
                mat.raw,
                sys::MAT_NEW_NONZERO_ALLOCATION_ERR,
                sys::PETSC_TRUE
            ))?;
        }
        Ok(mat)
    }

    /// Adds the dense block `vals` (row-major, `rows.len() x cols.len()`) at global `rows` x `cols`.
    /// Rows may belong to other ranks. Call [`Matrix::assemble`] before use.
    pub fn add_values(&mut self, rows: &[usize], cols: &[usize], vals: &[f64]) -> Result<()> {
        self.set_values(rows, cols, vals, InsertMode::Add)
    }

    /// Sets or adds the dense block `vals` (row-major, `rows.len() x cols.len()`) at global
    /// `rows` x `cols` (MatSetValues). Modes cannot be mixed between two assemblies.
    pub fn set_values(
        &mut self,
        rows: &[usize],
        cols: &[usize],
        vals: &[f64],
        mode: InsertMode,
    ) -> Result<()> {
        if vals.len() != rows.len() * cols.len() {
            return Err(Error::invalid(format!(
                "MatSetValues: {} values for {} x {} indices",
                vals.len(),
                rows.len(),
                cols.len()
            )));
        }
        with_ints(rows, |r| {
            with_ints(cols, |c| {
                // SAFETY: `r`, `c` and `vals` hold `r.len()`, `c.len()` and `r.len() * c.len()`
                // entries, alive for the call.
                unsafe {
                    chk!(MatSetValues(
                        self.raw,
                        to_int(r.len())?,
                        r.as_ptr(),
                        to_int(c.len())?,
                        c.as_ptr(),
                        vals.as_ptr(),
                        mode.raw()
                    ))
                }
            })
        })
    }

    /// Final assembly (MatAssemblyBegin/End with MAT_FINAL_ASSEMBLY; collective).
    pub fn assemble(&mut self) -> Result<()> {
        // SAFETY: `self.raw` is a valid Mat.
        unsafe {
            chk!(MatAssemblyBegin(self.raw, sys::MAT_FINAL_ASSEMBLY))?;
            chk!(MatAssemblyEnd(self.raw, sys::MAT_FINAL_ASSEMBLY))
        }
    }

    /// Sets all stored entries to zero, keeping the nonzero pattern (for re-assembly).
    pub fn zero_entries(&mut self) -> Result<()> {
        // SAFETY: `self.raw` is a valid Mat.
        unsafe { chk!(MatZeroEntries(self.raw)) }
    }

    /// Makes the nonzero pattern that of the values at `rows` x `cols` (global numbers, one
    /// pair per value, repeated pairs summed, rows of any rank), in the order in which
    /// [`Matrix::set_values_coo`] gives them (MatSetPreallocationCOO; collective). It replaces
    /// the preallocation; the pairs are kept ([`Matrix::coo_layout`]).
    pub fn set_preallocation_coo(&mut self, rows: Vec<usize>, cols: Vec<usize>) -> Result<()> {
        if rows.len() != cols.len() {
            return Err(Error::invalid(format!(
                "set_preallocation_coo: {} rows and {} columns",
                rows.len(),
                cols.len()
            )));
        }
        // PETSc may overwrite the index arrays it is given: copies.
        let mut i = rows
            .iter()
            .map(|&r| to_int(r))
            .collect::<Result<Vec<_>>>()?;
        let mut j = cols
            .iter()
            .map(|&c| to_int(c))
            .collect::<Result<Vec<_>>>()?;
        let n = sys::PetscCount::try_from(i.len())
            .map_err(|_| Error::invalid("set_preallocation_coo: too many values"))?;
        // SAFETY: `self.raw` is a valid Mat; `i` and `j` hold `n` indices each, alive and
        // writable for the call (PETSc copies what it keeps).
        unsafe {
            chk!(MatSetPreallocationCOO(
                self.raw,
                n,
                i.as_mut_ptr(),
                j.as_mut_ptr()
            ))?
        };
        self.coo = Some((rows, cols));
        Ok(())
    }

    /// The (rows, columns) of the last [`Matrix::set_preallocation_coo`], if any.
    pub fn coo_layout(&self) -> Option<(&[usize], &[usize])> {
        self.coo.as_ref().map(|(r, c)| (r.as_slice(), c.as_slice()))
    }

    /// Sets every value of the matrix from `vals`, one per pair of the COO layout, in its order
    /// (MatSetValuesCOO with INSERT_VALUES: repeated pairs summed, values of other ranks' rows
    /// sent; collective; the matrix is assembled after).
    pub fn set_values_coo(&mut self, vals: &[f64]) -> Result<()> {
        let n = self.coo.as_ref().map(|(r, _)| r.len());
        if n != Some(vals.len()) {
            return Err(Error::invalid(format!(
                "set_values_coo: {} values for a COO layout of {n:?}",
                vals.len()
            )));
        }
        // SAFETY: `self.raw` is a valid Mat preallocated by MatSetPreallocationCOO with
        // `vals.len()` pairs; `vals` is only read.
        unsafe {
            chk!(MatSetValuesCOO(
                self.raw,
                vals.as_ptr(),
                InsertMode::Insert.raw()
            ))
        }
    }

    /// Whether the matrix has been assembled (MatAssembled): a preallocated matrix has its
    /// nonzero pattern only after its first assembly.
    pub fn is_assembled(&self) -> Result<bool> {
        let mut assembled = sys::PETSC_FALSE;
        // SAFETY: `self.raw` is a valid Mat; `assembled` receives a flag.
        unsafe { chk!(MatAssembled(self.raw, &mut assembled))? };
        Ok(assembled == sys::PETSC_TRUE)
    }

    /// Copies the values of `a` into this matrix, which has the same nonzero pattern (MatCopy
    /// with SAME_NONZERO_PATTERN: the value arrays are copied, nothing is re-allocated or
    /// searched; collective). Both must have been assembled: a preallocated matrix never
    /// assembled has row lengths but no column indices, and PETSc checks no more than the
    /// number of nonzeros. An error if that differs or if this matrix was never assembled.
    pub fn copy_values_from(&mut self, a: &Matrix) -> Result<()> {
        if !self.is_assembled()? {
            return Err(Error::invalid(
                "copy_values_from: the target has no nonzero pattern yet (never assembled)",
            ));
        }
        // SAFETY: `a.raw` and `self.raw` are valid, distinct Mats (`&` and `&mut` borrows);
        // `a` is only read.
        unsafe { chk!(MatCopy(a.raw, self.raw, sys::SAME_NONZERO_PATTERN)) }
    }

    /// Imposes Dirichlet conditions symmetrically (MatZeroRowsColumns; collective, after
    /// assembly): zeroes the given global rows and the same columns, puts `diag` on their diagonal.
    /// With `x` (holding the prescribed values at those rows) and `b`, also adjusts the right-hand
    /// side: `b[i] = diag * x[i]` on the rows, `b -= A[:, rows] x[rows]` elsewhere, so the solution
    /// of the modified system has the prescribed values. `x` and `b` go together (both or none).
    /// Each rank may list any rows, typically the ones it owns.
    pub fn zero_rows_columns(
        &mut self,
        rows: &[usize],
        diag: f64,
        x: Option<&Vector>,
        b: Option<&mut Vector>,
    ) -> Result<()> {
        let (xr, br) = match (x, b) {
            (Some(x), Some(b)) => (x.raw(), b.raw()),
            (None, None) => (std::ptr::null_mut(), std::ptr::null_mut()),
            _ => {
                return Err(Error::invalid(
                    "zero_rows_columns: give both x and b, or neither",
                ))
            }
        };
        with_ints(rows, |r| {
            // SAFETY: `r` holds `r.len()` indices alive for the call; `xr`/`br` are valid Vecs
            // (borrowed for the call, `b` mutably) or both NULL.
            unsafe {
                chk!(MatZeroRowsColumns(
                    self.raw,
                    to_int(r.len())?,
                    r.as_ptr(),
                    diag,
                    xr,
                    br
                ))
            }
        })
    }

    /// Adds `d` to the diagonal, `A[i][i] += d[i]` (MatDiagonalSet with ADD_VALUES; collective,
    /// after assembly; the diagonal entries must be in the nonzero pattern). `d` has the row
    /// layout of the matrix.
    pub fn add_to_diagonal(&mut self, d: &Vector) -> Result<()> {
        // SAFETY: `self.raw` and `d.raw()` are valid; `d` is only read.
        unsafe { chk!(MatDiagonalSet(self.raw, d.raw(), InsertMode::Add.raw())) }
    }

    /// Writes the diagonal, `d[i] = A[i][i]` (MatGetDiagonal; collective, after assembly). `d` has
    /// the row layout of the matrix.
    pub fn diagonal(&self, d: &mut Vector) -> Result<()> {
        // SAFETY: `self.raw` and `d.raw()` are valid; the matrix is only read, `d` only written.
        unsafe { chk!(MatGetDiagonal(self.raw, d.raw())) }
    }

    /// Scales row i by `l[i]`, `A[i][j] *= l[i]` (MatDiagonalScale with no right scaling;
    /// collective, after assembly). `l` has the row layout of the matrix.
    pub fn scale_rows(&mut self, l: &Vector) -> Result<()> {
        // SAFETY: `self.raw` and `l.raw()` are valid; `l` is only read; a NULL right vector
        // means no column scaling.
        unsafe { chk!(MatDiagonalScale(self.raw, l.raw(), std::ptr::null_mut())) }
    }

    /// Attaches the rigid-body modes built from nodal coordinates as the near-null space (for
    /// GAMG / BoomerAMG on elasticity): MatNullSpaceCreateRigidBody + MatSetNearNullSpace.
    /// `coords` has block size = space dimension (1, 2 or 3) and the same row layout as the matrix
    /// (coordinates of the node of each displacement row, interlaced). The matrix keeps its own
    /// reference to the null space.
    pub fn set_near_null_space_rigid_body(&mut self, coords: &Vector) -> Result<()> {
        let mut sp: sys::MatNullSpace = std::ptr::null_mut();
        // SAFETY: `coords.raw()` is a valid Vec; `sp` receives a new null space, which the matrix
        // references after MatSetNearNullSpace, so our reference is released right after.
        unsafe {
            chk!(MatNullSpaceCreateRigidBody(coords.raw(), &mut sp))?;
            let r = chk!(MatSetNearNullSpace(self.raw, sp));
            let d = chk!(MatNullSpaceDestroy(&mut sp));
            r.and(d)
        }
    }

    /// Dimension of the attached near-null space, the constant vector included if flagged
    /// (`None` if there is none).
    pub fn near_null_space_size(&self) -> Result<Option<usize>> {
        let mut sp: sys::MatNullSpace = std::ptr::null_mut();
        // SAFETY: `self.raw` is valid; MatGetNearNullSpace returns a borrowed reference (or NULL).
        unsafe { chk!(MatGetNearNullSpace(self.raw, &mut sp))? };
        if sp.is_null() {
            return Ok(None);
        }
        let mut has_const = sys::PETSC_FALSE;
        let mut n = 0;
        let mut vecs: *const sys::Vec = std::ptr::null();
        // SAFETY: `sp` is a valid null space owned by the matrix; outputs are written.
        unsafe { chk!(MatNullSpaceGetVecs(sp, &mut has_const, &mut n, &mut vecs))? };
        Ok(Some(
            to_usize(n) + usize::from(has_const == sys::PETSC_TRUE),
        ))
    }

    /// `y = A x` (collective).
    pub fn mult(&self, x: &Vector, y: &mut Vector) -> Result<()> {
        // SAFETY: all handles are valid; `x` and `y` are distinct (`&` and `&mut`).
        unsafe { chk!(MatMult(self.raw, x.raw(), y.raw())) }
    }

    /// Vectors compatible with the matrix: `(right, left)`, i.e. the layout of `x` and of `y` in
    /// `y = A x` (MatCreateVecs).
    pub fn create_vecs(&self) -> Result<(Vector, Vector)> {
        let (mut r, mut l): (sys::Vec, sys::Vec) = (std::ptr::null_mut(), std::ptr::null_mut());
        // SAFETY: `self.raw` is a valid, sized Mat; `r` and `l` receive new Vecs, owned below.
        unsafe { chk!(MatCreateVecs(self.raw, &mut r, &mut l))? };
        Ok((Vector::from_raw_owned(r), Vector::from_raw_owned(l)))
    }

    /// Global rows `[start, end)` owned by this rank.
    pub fn ownership_range(&self) -> Result<(usize, usize)> {
        let (mut lo, mut hi) = (0, 0);
        // SAFETY: `self.raw` is a valid Mat; outputs are written.
        unsafe { chk!(MatGetOwnershipRange(self.raw, &mut lo, &mut hi))? };
        Ok((to_usize(lo), to_usize(hi)))
    }

    /// Global size `(rows, cols)`.
    pub fn global_size(&self) -> Result<(usize, usize)> {
        let (mut m, mut n) = (0, 0);
        // SAFETY: `self.raw` is a valid Mat; outputs are written.
        unsafe { chk!(MatGetSize(self.raw, &mut m, &mut n))? };
        Ok((to_usize(m), to_usize(n)))
    }

    /// The matrix type, e.g. `"seqaij"` or `"mpiaij"`.
    pub fn mat_type(&self) -> Result<String> {
        let mut t: sys::MatType = std::ptr::null();
        // SAFETY: `self.raw` is a valid Mat; PETSc returns a pointer to its static type name.
        unsafe {
            chk!(MatGetType(self.raw, &mut t))?;
            Ok(type_name(t))
        }
    }

    /// Storage statistics summed over all ranks (collective).
    pub fn info(&self) -> Result<MatInfo> {
        let mut info = sys::MatInfo::default();
        // SAFETY: `self.raw` is a valid Mat; `info` is written.
        unsafe { chk!(MatGetInfo(self.raw, sys::MAT_GLOBAL_SUM, &mut info))? };
        // Counts are reported as doubles; they are integers.
        let count = |x: f64| x.round() as u64;
        Ok(MatInfo {
            nz_allocated: count(info.nz_allocated),
            nz_used: count(info.nz_used),
            nz_unneeded: count(info.nz_unneeded),
            mallocs: count(info.mallocs),
            assemblies: count(info.assemblies),
        })
    }

    /// The raw handle (still owned by `self`).
    pub fn raw(&self) -> sys::Mat {
        self.raw
    }
}

impl Drop for Matrix {
    fn drop(&mut self) {
        if alive() {
            // SAFETY: `self.raw` is a valid Mat owned by `self`, destroyed once; PETSc is alive.
            let _ = unsafe { chk!(MatDestroy(&mut self.raw)) };
        }
    }
}
