//! Index sets (`IS`).

use petsc_sys as sys;

use crate::error::chk;
use crate::{alive, comm, to_usize, with_ints, NotSend, Petsc, Result, Vector};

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

    /// Composes the rigid-body modes of `coords` on this index set as `"nearnullspace"`
    /// (MatNullSpaceCreateRigidBody + PetscObjectCompose). PCFIELDSPLIT hands it to the split's
    /// sub-matrix (MatSetNearNullSpace), so GAMG or BoomerAMG on a displacement block sees the
    /// translations and rotations. `coords` holds the coordinates of the node of each index of this
    /// rank, interlaced, with the same local size as the index set and block size = space
    /// dimension (1, 2 or 3); set that block size on the index set too. The index set keeps its own
    /// reference to the null space; `coords` may be dropped afterwards.
    pub fn compose_near_null_space(&mut self, coords: &Vector) -> Result<()> {
        let mut sp: sys::MatNullSpace = std::ptr::null_mut();
        // SAFETY: `coords.raw()` is a valid Vec and `self.raw` a valid IS; `sp` receives a new
        // null space; PetscObjectCompose takes its own reference (and drops any earlier object of
        // that name), so our reference is released right after, whatever the outcome.
        unsafe {
            chk!(MatNullSpaceCreateRigidBody(coords.raw(), &mut sp))?;
            let name = b"nearnullspace\0";
            let r = chk!(PetscObjectCompose(
                self.raw as sys::PetscObject,
                name.as_ptr().cast(),
                sp as sys::PetscObject
            ));
            let d = chk!(MatNullSpaceDestroy(&mut sp));
            r.and(d)
        }
    }

    /// Dimension of the near-null space composed by [`IndexSet::compose_near_null_space`], the
    /// constant vector included if flagged (`None` if there is none).
    pub fn near_null_space_size(&self) -> Result<Option<usize>> {
        let mut obj: sys::PetscObject = std::ptr::null_mut();
        let name = b"nearnullspace\0";
        // SAFETY: `self.raw` is a valid IS; PetscObjectQuery returns a borrowed reference (or NULL).
        unsafe {
            chk!(PetscObjectQuery(
                self.raw as sys::PetscObject,
                name.as_ptr().cast(),
                &mut obj
            ))?
        };
        if obj.is_null() {
            return Ok(None);
        }
        let sp = obj as sys::MatNullSpace;
        let mut has_const = sys::PETSC_FALSE;
        let mut n = 0;
        let mut vecs: *const sys::Vec = std::ptr::null();
        // SAFETY: only a MatNullSpace is composed under this name (above), owned by the IS; the
        // outputs are written.
        unsafe { chk!(MatNullSpaceGetVecs(sp, &mut has_const, &mut n, &mut vecs))? };
        Ok(Some(
            to_usize(n) + usize::from(has_const == sys::PETSC_TRUE),
        ))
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
