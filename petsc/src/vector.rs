//! Distributed vectors (`Vec`), optionally with ghost entries.

use petsc_sys as sys;

use crate::error::chk;
use crate::{alive, comm, to_int, to_usize, with_ints, Error, InsertMode, NotSend, Petsc, Result};

/// A distributed vector (`VECMPI`, `Vec`) on `PETSC_COMM_WORLD`.
///
/// Ghosted vectors ([`Vector::new_ghost`]) additionally carry read copies of some entries owned
/// by other ranks, refreshed by [`Vector::ghost_update`] and read through
/// [`Vector::with_local_form`]. Duplicates of a ghosted vector are ghosted the same way.
pub struct Vector {
    raw: sys::Vec,
    _not_send: NotSend,
}

impl Vector {
    /// Takes ownership of a Vec handle created by PETSc.
    pub(crate) fn from_raw_owned(raw: sys::Vec) -> Self {
        Vector {
            raw,
            _not_send: NotSend::default(),
        }
    }

    /// A vector with `n_local` entries on this rank and `n_global` in total (the sum of
    /// `n_local` over ranks; collective), initialised to zero.
    pub fn new_mpi(_p: &Petsc, n_local: usize, n_global: usize) -> Result<Self> {
        let (n, big_n) = (to_int(n_local)?, to_int(n_global)?);
        let mut raw: sys::Vec = std::ptr::null_mut();
        // SAFETY: valid communicator (PETSc is initialised, `_p` proves it); `raw` receives the Vec.
        unsafe { chk!(VecCreateMPI(comm(), n, big_n, &mut raw))? };
        Ok(Self::from_raw_owned(raw))
    }

    /// A ghosted vector: `n_local` owned entries, `n_global` in total, plus local copies of the
    /// entries with global indices `ghosts` (owned by other ranks), in that order after the owned
    /// entries in the local form (VecCreateGhost; collective).
    pub fn new_ghost(
        _p: &Petsc,
        n_local: usize,
        n_global: usize,
        ghosts: &[usize],
    ) -> Result<Self> {
        let (n, big_n) = (to_int(n_local)?, to_int(n_global)?);
        let mut raw: sys::Vec = std::ptr::null_mut();
        with_ints(ghosts, |g| {
            // SAFETY: `g` holds `g.len()` indices alive for the call (PETSc copies them);
            // `raw` receives the Vec.
            unsafe {
                chk!(VecCreateGhost(
                    comm(),
                    n,
                    big_n,
                    to_int(g.len())?,
                    g.as_ptr(),
                    &mut raw
                ))
            }
        })?;
        Ok(Self::from_raw_owned(raw))
    }

    /// A new vector with the same layout (and ghosts); values are not copied.
    pub fn duplicate(&self) -> Result<Self> {
        let mut raw: sys::Vec = std::ptr::null_mut();
        // SAFETY: `self.raw` is a valid Vec; `raw` receives the new one.
        unsafe { chk!(VecDuplicate(self.raw, &mut raw))? };
        Ok(Self::from_raw_owned(raw))
    }

    /// Sets every owned entry to `alpha`.
    pub fn set(&mut self, alpha: f64) -> Result<()> {
        // SAFETY: `self.raw` is a valid Vec.
        unsafe { chk!(VecSet(self.raw, alpha)) }
    }

    /// Sets every owned entry to zero.
    pub fn zero(&mut self) -> Result<()> {
        // SAFETY: `self.raw` is a valid Vec.
        unsafe { chk!(VecZeroEntries(self.raw)) }
    }

    /// Copies the owned entries of `x` (same layout) into `self`.
    pub fn copy_from(&mut self, x: &Vector) -> Result<()> {
        // SAFETY: both handles are valid Vecs; they are distinct (`&mut self` and `&x`).
        unsafe { chk!(VecCopy(x.raw, self.raw)) }
    }

    /// `self += alpha * x`.
    pub fn axpy(&mut self, alpha: f64, x: &Vector) -> Result<()> {
        // SAFETY: both handles are valid, distinct Vecs.
        unsafe { chk!(VecAXPY(self.raw, alpha, x.raw)) }
    }

    /// `self *= alpha`.
    pub fn scale(&mut self, alpha: f64) -> Result<()> {
        // SAFETY: `self.raw` is a valid Vec.
        unsafe { chk!(VecScale(self.raw, alpha)) }
    }

    /// Euclidean norm over all ranks (collective).
    pub fn norm2(&self) -> Result<f64> {
        self.norm(sys::NORM_2)
    }

    /// Maximum absolute entry over all ranks (collective).
    pub fn norm_inf(&self) -> Result<f64> {
        self.norm(sys::NORM_INFINITY)
    }

    fn norm(&self, kind: sys::NormType) -> Result<f64> {
        let mut v = 0.0;
        // SAFETY: `self.raw` is a valid Vec; `v` is written.
        unsafe { chk!(VecNorm(self.raw, kind, &mut v))? };
        Ok(v)
    }

    /// Dot product `self . x` over all ranks (collective).
    pub fn dot(&self, x: &Vector) -> Result<f64> {
        let mut v = 0.0;
        // SAFETY: both handles are valid Vecs; `v` is written.
        unsafe { chk!(VecDot(self.raw, x.raw, &mut v))? };
        Ok(v)
    }

    /// Sets or adds `vals[k]` at global index `idx[k]`; indices may belong to other ranks (they are
    /// communicated by [`Vector::assemble`], which must follow before the vector is used). Modes
    /// cannot be mixed between two assemblies.
    pub fn set_values(&mut self, idx: &[usize], vals: &[f64], mode: InsertMode) -> Result<()> {
        if idx.len() != vals.len() {
            return Err(Error::invalid(format!(
                "VecSetValues: {} indices but {} values",
                idx.len(),
                vals.len()
            )));
        }
        with_ints(idx, |ix| {
            // SAFETY: `ix` and `vals` both hold `ix.len()` entries, alive for the call.
            unsafe {
                chk!(VecSetValues(
                    self.raw,
                    to_int(ix.len())?,
                    ix.as_ptr(),
                    vals.as_ptr(),
                    mode.raw()
                ))
            }
        })
    }

    /// Completes [`Vector::set_values`] (VecAssemblyBegin/End; collective).
    pub fn assemble(&mut self) -> Result<()> {
        // SAFETY: `self.raw` is a valid Vec.
        unsafe {
            chk!(VecAssemblyBegin(self.raw))?;
            chk!(VecAssemblyEnd(self.raw))
        }
    }

    /// Sets the block size (e.g. the space dimension for coordinate vectors); the local size must
    /// be a multiple of it.
    pub fn set_block_size(&mut self, bs: usize) -> Result<()> {
        // SAFETY: `self.raw` is a valid Vec.
        unsafe { chk!(VecSetBlockSize(self.raw, to_int(bs)?)) }
    }

    /// Block size.
    pub fn block_size(&self) -> Result<usize> {
        let mut bs = 0;
        // SAFETY: `self.raw` is a valid Vec; `bs` is written.
        unsafe { chk!(VecGetBlockSize(self.raw, &mut bs))? };
        Ok(to_usize(bs))
    }

    /// Global indices `[start, end)` owned by this rank.
    pub fn ownership_range(&self) -> Result<(usize, usize)> {
        let (mut lo, mut hi) = (0, 0);
        // SAFETY: `self.raw` is a valid Vec; `lo`, `hi` are written.
        unsafe { chk!(VecGetOwnershipRange(self.raw, &mut lo, &mut hi))? };
        Ok((to_usize(lo), to_usize(hi)))
    }

    /// Number of entries owned by this rank (ghosts not included).
    pub fn local_size(&self) -> Result<usize> {
        let mut n = 0;
        // SAFETY: `self.raw` is a valid Vec; `n` is written.
        unsafe { chk!(VecGetLocalSize(self.raw, &mut n))? };
        Ok(to_usize(n))
    }

    /// Total number of entries.
    pub fn global_size(&self) -> Result<usize> {
        let mut n = 0;
        // SAFETY: `self.raw` is a valid Vec; `n` is written.
        unsafe { chk!(VecGetSize(self.raw, &mut n))? };
        Ok(to_usize(n))
    }

    /// Calls `f` with the owned entries (VecGetArrayRead/VecRestoreArrayRead).
    pub fn with_array<R>(&self, f: impl FnOnce(&[f64]) -> R) -> Result<R> {
        let n = self.local_size()?;
        let mut p: *const f64 = std::ptr::null();
        // SAFETY: `self.raw` is a valid Vec; PETSc returns a pointer to its `n` owned entries.
        unsafe { chk!(VecGetArrayRead(self.raw, &mut p))? };
        // SAFETY: `p` points to `n` initialised scalars valid until the restore below; `&self`
        // prevents mutation meanwhile. An empty slice needs a non-null pointer.
        let slice = unsafe { slice_from(p, n) };
        let r = f(slice);
        // SAFETY: restores the array obtained above; `slice` is no longer used.
        unsafe { chk!(VecRestoreArrayRead(self.raw, &mut p))? };
        Ok(r)
    }

    /// Calls `f` with the owned entries, mutably (VecGetArray/VecRestoreArray). Ghost copies are
    /// not updated: call [`Vector::ghost_update`] afterwards.
    pub fn with_array_mut<R>(&mut self, f: impl FnOnce(&mut [f64]) -> R) -> Result<R> {
        let n = self.local_size()?;
        let mut p: *mut f64 = std::ptr::null_mut();
        // SAFETY: `self.raw` is a valid Vec; PETSc returns a pointer to its `n` owned entries.
        unsafe { chk!(VecGetArray(self.raw, &mut p))? };
        // SAFETY: `p` points to `n` scalars valid and exclusively ours (`&mut self`) until the
        // restore below.
        let slice = unsafe { slice_from_mut(p, n) };
        let r = f(slice);
        // SAFETY: restores the array obtained above; `slice` is no longer used.
        unsafe { chk!(VecRestoreArray(self.raw, &mut p))? };
        Ok(r)
    }

    /// Copies owned values to the ghost copies on other ranks (VecGhostUpdateBegin/End with
    /// INSERT_VALUES, SCATTER_FORWARD; collective). Does nothing for a vector without ghosts.
    pub fn ghost_update(&mut self) -> Result<()> {
        if !self.is_ghosted()? {
            return Ok(());
        }
        // SAFETY: `self.raw` is a valid ghosted Vec.
        unsafe {
            chk!(VecGhostUpdateBegin(
                self.raw,
                sys::INSERT_VALUES,
                sys::SCATTER_FORWARD
            ))?;
            chk!(VecGhostUpdateEnd(
                self.raw,
                sys::INSERT_VALUES,
                sys::SCATTER_FORWARD
            ))
        }
    }

    /// Adds the ghost entries of the local form into their owners' entries (VecGhostUpdateBegin/End
    /// with ADD_VALUES, SCATTER_REVERSE; collective): the assembly step after each rank has added
    /// element contributions into its local form. The ghost entries keep their values; zero them
    /// (or call [`Vector::ghost_update`]) before reuse.
    pub fn ghost_accumulate(&mut self) -> Result<()> {
        if !self.is_ghosted()? {
            return Ok(());
        }
        // SAFETY: `self.raw` is a valid ghosted Vec.
        unsafe {
            chk!(VecGhostUpdateBegin(
                self.raw,
                sys::ADD_VALUES,
                sys::SCATTER_REVERSE
            ))?;
            chk!(VecGhostUpdateEnd(
                self.raw,
                sys::ADD_VALUES,
                sys::SCATTER_REVERSE
            ))
        }
    }

    /// Whether the vector was created with ghosts (has a local form).
    pub fn is_ghosted(&self) -> Result<bool> {
        let mut l: sys::Vec = std::ptr::null_mut();
        // SAFETY: `self.raw` is valid; VecGhostGetLocalForm writes NULL for an unghosted MPI Vec,
        // otherwise a reference that is returned right away.
        unsafe {
            chk!(VecGhostGetLocalForm(self.raw, &mut l))?;
            if l.is_null() {
                return Ok(false);
            }
            chk!(VecGhostRestoreLocalForm(self.raw, &mut l))?;
        }
        Ok(true)
    }

    /// Calls `f` with the local form: the owned entries followed by the ghost entries in the order
    /// given to [`Vector::new_ghost`] (VecGhostGetLocalForm). Ghost values are those of the last
    /// [`Vector::ghost_update`]. For a vector without ghosts this is the owned entries.
    pub fn with_local_form<R>(&self, f: impl FnOnce(&[f64]) -> R) -> Result<R> {
        let mut l: sys::Vec = std::ptr::null_mut();
        // SAFETY: `self.raw` is valid; `l` receives the local form or NULL.
        unsafe { chk!(VecGhostGetLocalForm(self.raw, &mut l))? };
        if l.is_null() {
            return self.with_array(f);
        }
        let r = local_array(l, |p, n| {
            // SAFETY: `p` points to the `n` entries of the local form, valid until restored by
            // `local_array`; `&self` prevents mutation meanwhile.
            f(unsafe { slice_from(p, n) })
        });
        // SAFETY: returns the local form obtained above.
        unsafe { chk!(VecGhostRestoreLocalForm(self.raw, &mut l))? };
        r
    }

    /// Calls `f` with the local form, mutably (owned entries then ghosts). Writes to ghost
    /// entries stay local until [`Vector::ghost_accumulate`]; writes to owned entries are the
    /// vector's values.
    pub fn with_local_form_mut<R>(&mut self, f: impl FnOnce(&mut [f64]) -> R) -> Result<R> {
        let mut l: sys::Vec = std::ptr::null_mut();
        // SAFETY: `self.raw` is valid; `l` receives the local form or NULL.
        unsafe { chk!(VecGhostGetLocalForm(self.raw, &mut l))? };
        if l.is_null() {
            return self.with_array_mut(f);
        }
        let r = local_array_mut(l, |p, n| {
            // SAFETY: `p` points to the `n` entries of the local form, valid and exclusively ours
            // (`&mut self`) until restored by `local_array_mut`.
            f(unsafe { slice_from_mut(p, n) })
        });
        // SAFETY: returns the local form obtained above.
        unsafe { chk!(VecGhostRestoreLocalForm(self.raw, &mut l))? };
        r
    }

    /// The raw handle (still owned by `self`).
    pub fn raw(&self) -> sys::Vec {
        self.raw
    }
}

/// Read access to the array of a sequential local-form Vec `l`.
fn local_array<R>(l: sys::Vec, f: impl FnOnce(*const f64, usize) -> R) -> Result<R> {
    let mut n = 0;
    let mut p: *const f64 = std::ptr::null();
    // SAFETY: `l` is a valid local-form Vec obtained by the caller; the array is restored below.
    unsafe {
        chk!(VecGetLocalSize(l, &mut n))?;
        chk!(VecGetArrayRead(l, &mut p))?;
    }
    let r = f(p, to_usize(n));
    // SAFETY: restores the array obtained above.
    unsafe { chk!(VecRestoreArrayRead(l, &mut p))? };
    Ok(r)
}

/// Write access to the array of a sequential local-form Vec `l`.
fn local_array_mut<R>(l: sys::Vec, f: impl FnOnce(*mut f64, usize) -> R) -> Result<R> {
    let mut n = 0;
    let mut p: *mut f64 = std::ptr::null_mut();
    // SAFETY: `l` is a valid local-form Vec obtained by the caller; the array is restored below.
    unsafe {
        chk!(VecGetLocalSize(l, &mut n))?;
        chk!(VecGetArray(l, &mut p))?;
    }
    let r = f(p, to_usize(n));
    // SAFETY: restores the array obtained above.
    unsafe { chk!(VecRestoreArray(l, &mut p))? };
    Ok(r)
}

/// # Safety
/// If `n > 0`, `p` points to `n` initialised `f64` valid for the returned lifetime and not
/// mutated meanwhile.
unsafe fn slice_from<'a>(p: *const f64, n: usize) -> &'a [f64] {
    if n == 0 || p.is_null() {
        &[]
    } else {
        // SAFETY: per this function's contract.
        unsafe { std::slice::from_raw_parts(p, n) }
    }
}

/// # Safety
/// If `n > 0`, `p` points to `n` initialised `f64` valid and not otherwise accessed for the
/// returned lifetime.
unsafe fn slice_from_mut<'a>(p: *mut f64, n: usize) -> &'a mut [f64] {
    if n == 0 || p.is_null() {
        &mut []
    } else {
        // SAFETY: per this function's contract.
        unsafe { std::slice::from_raw_parts_mut(p, n) }
    }
}

impl Drop for Vector {
    fn drop(&mut self) {
        if alive() {
            // SAFETY: `self.raw` is a valid Vec owned by `self`, destroyed once; PETSc is alive.
            let _ = unsafe { chk!(VecDestroy(&mut self.raw)) };
        }
    }
}
