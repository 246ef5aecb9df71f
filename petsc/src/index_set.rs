//! Index sets (`IS`).

use petsc_sys as sys;

use crate::error::chk;
use crate::{alive, comm, to_usize, with_ints, NotSend, Petsc, Result};

/// A parallel index set (`IS`) on `PETSC_COMM_WORLD`; each rank holds its own part.
pub struct IndexSet {
    raw: sys::IS,
    _not_send: NotSend,
}

impl IndexSet {
    /// A general index set holding this rank's `idx` (global indices, copied).
    pub fn new_general(_p: &Petsc, idx: &[usize]) -> Result<Self> {
        Self::create_general(idx)
    }

    /// [`IndexSet::new_general`] for callers that know PETSc is alive without a `&Petsc`.
    pub(crate) fn create_general(idx: &[usize]) -> Result<Self> {
        let mut raw: sys::IS = std::ptr::null_mut();
        with_ints(idx, |v| {
            let n = crate::to_int(v.len())?;
            // SAFETY: `v` holds `n` indices alive for the call; PETSC_COPY_VALUES makes PETSc copy
            // them; `raw` receives the new IS.
            unsafe {
                chk!(ISCreateGeneral(
                    comm(),
                    n,
                    v.as_ptr(),
                    sys::PETSC_COPY_VALUES,
                    &mut raw
                ))
            }
        })?;
        Ok(IndexSet {
            raw,
            _not_send: NotSend::default(),
        })
    }

    /// Sets the block size: the indices are rows of `bs` (e.g. the nodes of a cell, see
    /// [`crate::Viewer::write_index_set`]); the local size must be a multiple of it.
    pub fn set_block_size(&mut self, bs: usize) -> Result<()> {
        // SAFETY: `self.raw` is a valid IS.
        unsafe { chk!(ISSetBlockSize(self.raw, crate::to_int(bs)?)) }
    }

    /// Block size (1 unless set).
    pub fn block_size(&self) -> Result<usize> {
        let mut bs = 0;
        // SAFETY: `self.raw` is a valid IS; `bs` is written.
        unsafe { chk!(ISGetBlockSize(self.raw, &mut bs))? };
        Ok(to_usize(bs))
    }

    /// Number of indices on this rank.
    pub fn local_size(&self) -> Result<usize> {
        let mut n = 0;
        // SAFETY: `self.raw` is a valid IS; `n` is written.
        unsafe { chk!(ISGetLocalSize(self.raw, &mut n))? };
        Ok(to_usize(n))
    }

    /// Total number of indices over all ranks (collective).
    pub fn global_size(&self) -> Result<usize> {
        let mut n = 0;
        // SAFETY: `self.raw` is a valid IS; `n` is written.
        unsafe { chk!(ISGetSize(self.raw, &mut n))? };
        Ok(to_usize(n))
    }

    /// The raw handle (still owned by `self`).
    pub fn raw(&self) -> sys::IS {
        self.raw
    }
}

impl Drop for IndexSet {
    fn drop(&mut self) {
        if alive() {
            // SAFETY: `self.raw` is a valid IS owned by `self`, destroyed once; PETSc is alive.
            let _ = unsafe { chk!(ISDestroy(&mut self.raw)) };
        }
    }
}
