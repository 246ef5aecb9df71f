//! PETSc's HDF5 viewer (`PetscViewer` of type `PETSCVIEWERHDF5`): parallel HDF5 files written and
//! read collectively, the way PyLith writes its HDF5 + XDMF output.
//!
//! Debian's PETSc 3.18 is built with the OpenMPI build of HDF5 (parallel, MPI-IO driver). A
//! viewer from [`Viewer::hdf5_create`] has collective data transfers switched on
//! (`PetscViewerHDF5SetCollective`, i.e. `H5Pset_dxpl_mpio(H5FD_MPIO_COLLECTIVE)` on the
//! transfer property list PETSc passes to every `H5Dwrite`); [`Viewer::is_collective`] reads the
//! mode back from that property list.
//!
//! What PETSc writes (PETSc 3.18, no timestepping, checked by `petsc/tests/solve.rs`):
//!
//! | call                          | dataset                                                 |
//! |-------------------------------|---------------------------------------------------------|
//! | [`Viewer::write_vec`], bs = 1 | 1-D, `N` doubles (`H5T_NATIVE_DOUBLE`)                 |
//! | [`Viewer::write_vec`], bs > 1 | 2-D, `N/bs x bs` doubles                                |
//! | [`Viewer::write_index_set`]   | 2-D `N/bs x bs` 32-bit ints (`H5T_NATIVE_INT`, `PetscInt`), also for bs = 1 |
//!
//! Each rank's owned entries `[lo, hi)` of the global layout land in rows `[lo/bs, hi/bs)`, so a
//! rank passing the rows it owns (contiguous blocks in rank order) writes exactly those rows of
//! the dataset. Dataset names are the objects' names; they are created in the current group
//! ([`Viewer::push_group`]), which PETSc creates as needed.
//!
//! Datasets are chunked (PETSc's choice), one chunk per dataset up to 4 GB, with HDF5's default
//! fill settings. Parallel HDF5 allocates chunked storage when the dataset is created and writes
//! the fill value into it (one collective write by the rank the chunk is assigned to, rank 0),
//! so every dataset's bytes reach the file twice: once filled, once with the data. Each data
//! `H5Dwrite` is one `MPI_File_write_at_all` on every rank, a rank without rows included.
//!
//! Errors: PETSc reports a failed HDF5 call as [`Error::Petsc`] naming the call (e.g. "Error in
//! HDF5 call H5Dwrite() Status -1"); HDF5 itself prints its error stack on stderr of the failing
//! rank (the only place the MPI-IO system error, e.g. "No space left on device", shows up).
//!
//! Every method is collective on `PETSC_COMM_WORLD`: all ranks call it in the same order with
//! the same names, group paths, block sizes and attribute values. A viewer must be dropped before
//! the [`Petsc`] guard (dropping it closes the file, collectively).

use std::ffi::CString;
use std::path::Path;

use petsc_sys as sys;

use crate::error::chk;
use crate::{alive, comm, cstring, to_int, Error, IndexSet, NotSend, Petsc, Result, Vector};

/// A PETSc HDF5 viewer on `PETSC_COMM_WORLD`: one open HDF5 file.
pub struct Viewer {
    raw: sys::PetscViewer,
    _not_send: NotSend,
}

/// The path as a C string (any bytes except NUL; non-UTF-8 paths are fine).
fn path_cstring(path: &Path) -> Result<CString> {
    use std::os::unix::ffi::OsStrExt;
    CString::new(path.as_os_str().as_bytes())
        .map_err(|_| Error::invalid(format!("path {} contains a NUL byte", path.display())))
}

/// A dataset or attribute name: non-empty, no NUL. PETSc treats `/` in names as group paths.
fn name_cstring(what: &str, name: &str) -> Result<CString> {
    if name.is_empty() {
        return Err(Error::invalid(format!("empty {what} name")));
    }
    cstring(name)
}

impl Viewer {
    fn open(path: &Path, mode: sys::PetscFileMode) -> Result<Viewer> {
        let c = path_cstring(path)?;
        let mut raw: sys::PetscViewer = std::ptr::null_mut();
        // SAFETY: PETSc is initialised (callers hold a `&Petsc`); `c` is NUL-terminated and alive
        // for the call; `raw` receives the new viewer (NULL on failure).
        let opened = unsafe { chk!(PetscViewerHDF5Open(comm(), c.as_ptr(), mode, &mut raw)) };
        let viewer = Viewer {
            raw,
            _not_send: NotSend::default(),
        };
        match opened {
            Ok(()) => Ok(viewer),
            Err(e) => {
                // PetscViewerHDF5Open creates the viewer before it opens the file, and keeps the
                // failed (negative) HDF5 file id: destroying it would call HDF5 on that id and
                // make HDF5 print a second, misleading error. The small viewer is leaked instead.
                std::mem::forget(viewer);
                Err(e)
            }
        }
    }

    /// Creates (truncates) the HDF5 file `path` for writing (`FILE_MODE_WRITE`, MPI-IO) and
    /// switches collective data transfers on. Collective.
    pub fn hdf5_create(_p: &Petsc, path: &Path) -> Result<Viewer> {
        let viewer = Self::open(path, sys::FILE_MODE_WRITE)?;
        // SAFETY: `viewer.raw` is a valid HDF5 viewer.
        unsafe { chk!(PetscViewerHDF5SetCollective(viewer.raw, sys::PETSC_TRUE))? };
        Ok(viewer)
    }

    /// Opens the existing HDF5 file `path` for reading and writing (`FILE_MODE_APPEND`: nothing
    /// is truncated; datasets written again with their sizes are overwritten in place), collective
    /// transfers on. Collective.
    pub fn hdf5_append(_p: &Petsc, path: &Path) -> Result<Viewer> {
        let viewer = Self::open(path, sys::FILE_MODE_APPEND)?;
        // SAFETY: `viewer.raw` is a valid HDF5 viewer.
        unsafe { chk!(PetscViewerHDF5SetCollective(viewer.raw, sys::PETSC_TRUE))? };
        Ok(viewer)
    }

    /// Opens the existing HDF5 file `path` for reading (`FILE_MODE_READ`), collective transfers
    /// on. Collective.
    pub fn hdf5_open_read(_p: &Petsc, path: &Path) -> Result<Viewer> {
        let viewer = Self::open(path, sys::FILE_MODE_READ)?;
        // SAFETY: `viewer.raw` is a valid HDF5 viewer.
        unsafe { chk!(PetscViewerHDF5SetCollective(viewer.raw, sys::PETSC_TRUE))? };
        Ok(viewer)
    }

    /// Whether data transfers are collective (`PetscViewerHDF5GetCollective`, which reads the
    /// MPI-IO mode of the viewer's transfer property list with `H5Pget_dxpl_mpio`).
    pub fn is_collective(&self) -> Result<bool> {
        let mut flg = sys::PETSC_FALSE;
        // SAFETY: `self.raw` is a valid HDF5 viewer; `flg` is written.
        unsafe { chk!(PetscViewerHDF5GetCollective(self.raw, &mut flg))? };
        Ok(flg == sys::PETSC_TRUE)
    }

    /// Makes `group` the current group (absolute like `/mesh`, or relative to the current one);
    /// datasets are written into it. Groups are created when something is written into them.
    pub fn push_group(&mut self, group: &str) -> Result<()> {
        let c = name_cstring("group", group)?;
        // SAFETY: `self.raw` is a valid HDF5 viewer; PETSc copies the NUL-terminated string.
        unsafe { chk!(PetscViewerHDF5PushGroup(self.raw, c.as_ptr())) }
    }

    /// Returns to the group that was current before the last [`Viewer::push_group`].
    pub fn pop_group(&mut self) -> Result<()> {
        // SAFETY: `self.raw` is a valid HDF5 viewer; popping an empty stack is a PETSc error.
        unsafe { chk!(PetscViewerHDF5PopGroup(self.raw)) }
    }

    /// Writes `v` as dataset `name` of the current group (VecView): 1-D for block size 1, else
    /// `N/bs x bs`. Sets the vector's object name to `name`. Collective.
    pub fn write_vec(&mut self, v: &Vector, name: &str) -> Result<()> {
        let c = name_cstring("dataset", name)?;
        // SAFETY: `v.raw()` and `self.raw` are valid; a Vec is a PetscObject (PETSc's header comes
        // first); PETSc copies the name. VecView only reads the vector's values.
        unsafe {
            chk!(PetscObjectSetName(v.raw() as sys::PetscObject, c.as_ptr()))?;
            chk!(VecView(v.raw(), self.raw))
        }
    }

    /// Writes this rank's rows of a table of doubles as dataset `name` of the current group:
    /// `local` holds `local.len() / bs` rows of `bs` values (row-major), and the ranks' blocks
    /// follow each other in rank order. Same shapes as [`Viewer::write_vec`] (1-D for `bs == 1`).
    /// No copy: PETSc views `local` through a vector created on it. Collective.
    pub fn write_rows(&mut self, name: &str, bs: usize, local: &[f64]) -> Result<()> {
        if bs == 0 || local.len() % bs != 0 {
            return Err(Error::invalid(format!(
                "{} values are not rows of {bs} for dataset {name:?}",
                local.len()
            )));
        }
        let (b, n) = (to_int(bs)?, to_int(local.len())?);
        self.live()?;
        let mut raw: sys::Vec = std::ptr::null_mut();
        // SAFETY: PETSc is alive (checked above); `local` holds `n` scalars that outlive the vector
        // (destroyed below, before returning). PETSc does not copy or free the array, and VecView
        // only reads it.
        unsafe {
            chk!(VecCreateMPIWithArray(
                comm(),
                b,
                n,
                sys::PETSC_DETERMINE,
                local.as_ptr(),
                &mut raw
            ))?
        };
        let v = Vector::from_raw_owned(raw);
        self.write_vec(&v, name)
    }

    /// Writes `is` as dataset `name` of the current group (ISView): `N/bs x bs` 32-bit integers
    /// (`PetscInt`), bs the index set's block size. Sets the index set's object name. Collective.
    pub fn write_index_set(&mut self, is: &IndexSet, name: &str) -> Result<()> {
        let c = name_cstring("dataset", name)?;
        // SAFETY: `is.raw()` and `self.raw` are valid; an IS is a PetscObject; PETSc copies the
        // name. ISView only reads the indices.
        unsafe {
            chk!(PetscObjectSetName(is.raw() as sys::PetscObject, c.as_ptr()))?;
            chk!(ISView(is.raw(), self.raw))
        }
    }

    /// Writes this rank's rows of a table of integers (e.g. cell connectivity, `bs` nodes per
    /// cell) as dataset `name` of the current group, through an index set of block size `bs`
    /// (see [`Viewer::write_index_set`]). Values must fit in a 32-bit `PetscInt`. Collective.
    pub fn write_index_rows(&mut self, name: &str, bs: usize, local: &[usize]) -> Result<()> {
        if bs == 0 || local.len() % bs != 0 {
            return Err(Error::invalid(format!(
                "{} values are not rows of {bs} for dataset {name:?}",
                local.len()
            )));
        }
        self.live()?;
        let mut is = IndexSet::create_general(local)?;
        is.set_block_size(bs)?;
        self.write_index_set(&is, name)
    }

    /// Writes the scalar `f64` attribute `name` on the group or dataset `parent` (absolute, or
    /// relative to the current group; `"."` is the current group), creating a missing group.
    /// Every rank passes the same value. Collective.
    pub fn write_attribute_f64(&mut self, parent: &str, name: &str, value: f64) -> Result<()> {
        let (cp, cn) = (
            name_cstring("attribute parent", parent)?,
            name_cstring("attribute", name)?,
        );
        // SAFETY: `self.raw` is valid; both strings are NUL-terminated and alive for the call;
        // PETSc reads one double from `value`.
        unsafe {
            chk!(PetscViewerHDF5WriteAttribute(
                self.raw,
                cp.as_ptr(),
                cn.as_ptr(),
                sys::PETSC_DOUBLE,
                (&value as *const f64).cast()
            ))
        }
    }

    /// Reads the scalar `f64` attribute `name` of `parent` (see
    /// [`Viewer::write_attribute_f64`]). Collective.
    pub fn read_attribute_f64(&mut self, parent: &str, name: &str) -> Result<f64> {
        let (cp, cn) = (
            name_cstring("attribute parent", parent)?,
            name_cstring("attribute", name)?,
        );
        let mut value = 0.0f64;
        // SAFETY: `self.raw` is valid; strings as above; no default value (NULL: a missing
        // attribute is an error); PETSc writes one double into `value`.
        unsafe {
            chk!(PetscViewerHDF5ReadAttribute(
                self.raw,
                cp.as_ptr(),
                cn.as_ptr(),
                sys::PETSC_DOUBLE,
                std::ptr::null(),
                (&mut value as *mut f64).cast()
            ))?
        };
        Ok(value)
    }

    /// Reads dataset `name` of the current group into a new vector (VecLoad): PETSc splits the
    /// rows over the ranks (PETSC_DECIDE) and sets the block size to the second dimension of a
    /// 2-D dataset. Collective.
    pub fn read_vec(&mut self, _p: &Petsc, name: &str) -> Result<Vector> {
        let c = name_cstring("dataset", name)?;
        let mut raw: sys::Vec = std::ptr::null_mut();
        // SAFETY: PETSc is initialised (`_p`); `raw` receives the new Vec, owned right away.
        unsafe { chk!(VecCreate(comm(), &mut raw))? };
        let v = Vector::from_raw_owned(raw);
        // SAFETY: `v` and `self.raw` are valid; a Vec is a PetscObject; PETSc copies the name.
        // VecLoad sets the type (VECSTANDARD), sizes and values.
        unsafe {
            chk!(PetscObjectSetName(v.raw() as sys::PetscObject, c.as_ptr()))?;
            chk!(VecLoad(v.raw(), self.raw))?;
        }
        Ok(v)
    }

    /// Reads dataset `name` of the current group into `v` (VecLoad), keeping the layout of `v`:
    /// each rank gets the rows of its ownership range. The dataset must have `v`'s global size.
    /// Collective.
    pub fn read_vec_into(&mut self, v: &mut Vector, name: &str) -> Result<()> {
        let c = name_cstring("dataset", name)?;
        // SAFETY: `v` and `self.raw` are valid; a Vec is a PetscObject; PETSc copies the name.
        // VecLoad keeps the sizes already set on `v` and writes its owned values.
        unsafe {
            chk!(PetscObjectSetName(v.raw() as sys::PetscObject, c.as_ptr()))?;
            chk!(VecLoad(v.raw(), self.raw))
        }
    }

    /// Flushes HDF5's buffers to the file (PetscViewerFlush, `H5Fflush`), so that readers see
    /// everything written so far. Collective.
    pub fn flush(&mut self) -> Result<()> {
        // SAFETY: `self.raw` is a valid viewer.
        unsafe { chk!(PetscViewerFlush(self.raw)) }
    }

    /// Closes the file (PetscViewerDestroy), reporting a failure (dropping ignores it).
    /// Collective.
    pub fn close(mut self) -> Result<()> {
        self.destroy()
    }

    fn destroy(&mut self) -> Result<()> {
        if self.raw.is_null() || !alive() {
            return Ok(());
        }
        // SAFETY: `self.raw` is a valid viewer owned by `self`; PetscViewerDestroy sets it to NULL,
        // so it is destroyed once. PETSc is alive.
        unsafe { chk!(PetscViewerDestroy(&mut self.raw)) }
    }

    /// Errors unless PETSc is still initialised (for objects created without a `&Petsc`).
    fn live(&self) -> Result<()> {
        if alive() {
            Ok(())
        } else {
            Err(Error::invalid(
                "PETSc is not initialised (viewer used after PetscFinalize)",
            ))
        }
    }

    /// The raw handle (still owned by `self`).
    pub fn raw(&self) -> sys::PetscViewer {
        self.raw
    }
}

impl Drop for Viewer {
    /// Closes the file (PetscViewerDestroy; collective). After PetscFinalize the viewer is leaked.
    fn drop(&mut self) {
        let _ = self.destroy();
    }
}

/// Version `(major, minor, release)` of the HDF5 library PETSc reads and writes with
/// (`H5get_libversion` of the parallel `libhdf5_openmpi` PETSc is linked with), e.g. `(1, 10, 8)`.
/// Works without PETSc being initialised.
pub fn hdf5_version() -> (u32, u32, u32) {
    let (mut major, mut minor, mut release) = (0, 0, 0);
    // SAFETY: H5get_libversion only writes the three integers (initialising HDF5 if needed).
    let rc = unsafe { sys::H5get_libversion(&mut major, &mut minor, &mut release) };
    if rc < 0 {
        return (0, 0, 0);
    }
    (major, minor, release)
}

impl std::fmt::Debug for Viewer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_tuple("Viewer").field(&self.raw).finish()
    }
}
