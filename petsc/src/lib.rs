//! Safe RAII layer over PETSc 3.18 for porofrac.
//!
//! * [`Petsc`] initialises PETSc on top of an MPI already initialised by the `mpi` crate and
//!   finalises it on drop. Every PETSc object ([`Vector`], [`Matrix`], [`IndexSet`], [`Ksp`]) must be
//!   dropped before the [`Petsc`] guard (an object dropped after finalisation is leaked, not
//!   destroyed).
//! * All objects live on `PETSC_COMM_WORLD` (the communicator given to [`Petsc::init`]). Collective
//!   PETSc operations must be called on every rank in the same order.
//! * Every PETSc error code becomes [`Error::Petsc`] with PETSc's message; PETSc prints nothing.
//! * Objects are `!Send` and `!Sync`: PETSc is not thread safe.
//! * Indices are global `usize` and are checked to fit in [`Int`] (32-bit `PetscInt`).
//!
//! ```
//! use petsc::{InsertMode, Ksp, Matrix, Petsc, Vector};
//!
//! let universe = mpi::initialize().unwrap();
//! let world = universe.world();
//! let args: Vec<String> = std::env::args().collect(); // e.g. prog -ksp_monitor
//! let petsc = Petsc::init(&world, &args)?;
//! {
//!     // One rank, 2 x 2 diagonal system. Explicit zeros are stored entries too: adding the full
//!     // 2 x 2 block would overflow this diagonal preallocation and fail.
//!     let mut a = Matrix::new_aij(&petsc, 2, 2, 2, 2, 1, &[1, 1], &[0, 0])?;
//!     a.add_values(&[0], &[0], &[2.0])?;
//!     a.add_values(&[1], &[1], &[4.0])?;
//!     a.assemble()?;
//!     let (mut x, mut b) = a.create_vecs()?;
//!     b.set_values(&[0, 1], &[2.0, 4.0], InsertMode::Insert)?;
//!     b.assemble()?;
//!     let mut ksp = Ksp::new(&petsc)?;
//!     ksp.set_operators(&a)?;
//!     ksp.set_from_options()?;
//!     ksp.solve(&b, &mut x)?;
//!     assert!(ksp.converged_reason()? > 0);
//!     x.with_array(|v| assert!((v[0] - 1.0).abs() < 1e-12 && (v[1] - 1.0).abs() < 1e-12))?;
//! } // PETSc objects dropped here, before the guard
//! petsc.finalize()?; // or drop it; then the mpi Universe drops
//! # Ok::<(), petsc::Error>(())
//! ```

#![warn(missing_docs)]
#![warn(clippy::undocumented_unsafe_blocks)]

mod error;
mod index_set;
mod init;
mod ksp;
mod log;
mod matrix;
pub mod options;
mod snes;
mod vector;
mod viewer;

pub use error::{Error, Result};
pub use index_set::IndexSet;
pub use init::Petsc;
pub use ksp::Ksp;
pub use log::LogStage;
pub use matrix::{MatInfo, Matrix};
pub use snes::Snes;
pub use vector::Vector;
pub use viewer::{hdf5_version, Viewer};

/// Re-export of the raw bindings, for what this layer does not cover (`unsafe` to use).
pub use petsc_sys as sys;

/// PETSc's index type (`PetscInt`, 32-bit in Debian's build).
pub type Int = petsc_sys::PetscInt;
/// PETSc's scalar type (`PetscScalar`, real `f64` in Debian's `petsc_real` build).
pub type Scalar = petsc_sys::PetscScalar;

/// How values are combined with existing entries in `set_values` calls.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InsertMode {
    /// Replace (`INSERT_VALUES`).
    Insert,
    /// Add (`ADD_VALUES`).
    Add,
}

impl InsertMode {
    fn raw(self) -> petsc_sys::InsertMode {
        match self {
            InsertMode::Insert => petsc_sys::INSERT_VALUES,
            InsertMode::Add => petsc_sys::ADD_VALUES,
        }
    }
}

/// `Debug` showing the raw handle.
macro_rules! debug_handle {
    ($($t:ident),*) => {$(
        impl std::fmt::Debug for $t {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.debug_tuple(stringify!($t)).field(&self.raw()).finish()
            }
        }
    )*};
}
debug_handle!(Vector, Matrix, IndexSet, Ksp);

/// Marker making a type `!Send` and `!Sync`.
type NotSend = std::marker::PhantomData<*mut ()>;

/// The communicator all objects are created on.
fn comm() -> petsc_sys::MPI_Comm {
    // SAFETY: plain read (copy) of a PETSc global that is written only by `Petsc::init` before
    // PetscInitialize; objects (and so callers of this) exist only while PETSc is initialised.
    unsafe { petsc_sys::PETSC_COMM_WORLD }
}

/// `b` as a `PetscBool`.
fn petsc_bool(b: bool) -> petsc_sys::PetscBool {
    match b {
        true => petsc_sys::PETSC_TRUE,
        false => petsc_sys::PETSC_FALSE,
    }
}

/// Whether `flag` holds on any rank of `PETSC_COMM_WORLD` (MPI_Allreduce, logical or;
/// collective: every rank calls it, in the same order as its other collective calls).
pub fn any_rank(flag: bool) -> Result<bool> {
    let send = i32::from(flag);
    let mut recv = 0i32;
    // SAFETY: both buffers hold one `i32` (MPI_INT32_T); `comm()` is PETSc's world
    // communicator, valid while PETSc is initialised (every object's lifetime).
    let rc = unsafe {
        mpi::ffi::MPI_Allreduce(
            (&send as *const i32).cast(),
            (&mut recv as *mut i32).cast(),
            1,
            mpi::ffi::RSMPI_INT32_T,
            mpi::ffi::RSMPI_LOR,
            comm(),
        )
    };
    match rc {
        0 => Ok(recv != 0),
        rc => Err(Error::invalid(format!(
            "any_rank: MPI_Allreduce failed ({rc})"
        ))),
    }
}

/// Whether PETSc is still usable for destroying objects (initialised and not yet finalised).
fn alive() -> bool {
    // SAFETY: plain reads of two PETSc global flags; single-threaded use (objects are !Send).
    unsafe {
        petsc_sys::PetscInitializeCalled == petsc_sys::PETSC_TRUE
            && petsc_sys::PetscFinalizeCalled != petsc_sys::PETSC_TRUE
    }
}

/// Converts a global index or size to `PetscInt`.
fn to_int(i: usize) -> Result<Int> {
    Int::try_from(i).map_err(|_| Error::invalid(format!("{i} does not fit in a 32-bit PetscInt")))
}

/// Converts a size or index PETSc returned (never negative for sizes and ownership) to `usize`.
fn to_usize(i: Int) -> usize {
    usize::try_from(i).expect("PETSc returned a negative size or index")
}

/// Runs `f` on `idx` converted to `PetscInt`, without allocating for short slices.
fn with_ints<R>(idx: &[usize], f: impl FnOnce(&[Int]) -> Result<R>) -> Result<R> {
    const STACK: usize = 81;
    if idx.len() <= STACK {
        let mut buf = [0 as Int; STACK];
        for (b, &i) in buf.iter_mut().zip(idx) {
            *b = to_int(i)?;
        }
        f(&buf[..idx.len()])
    } else {
        let v = idx
            .iter()
            .map(|&i| to_int(i))
            .collect::<Result<std::vec::Vec<Int>>>()?;
        f(&v)
    }
}

/// Copies a PETSc type name (`const char*`, possibly NULL) into a `String`.
///
/// # Safety
/// `p` is NULL or a NUL-terminated string.
unsafe fn type_name(p: *const std::ffi::c_char) -> String {
    if p.is_null() {
        String::new()
    } else {
        // SAFETY: non-null and NUL-terminated per this function's contract.
        unsafe { std::ffi::CStr::from_ptr(p) }
            .to_string_lossy()
            .into_owned()
    }
}

/// Makes a C string, rejecting interior NULs.
fn cstring(s: &str) -> Result<std::ffi::CString> {
    std::ffi::CString::new(s).map_err(|_| Error::invalid(format!("{s:?} contains a NUL byte")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn index_conversion_checks_range() {
        assert_eq!(to_int(7).unwrap(), 7);
        assert_eq!(to_int(i32::MAX as usize).unwrap(), i32::MAX);
        let err = to_int(i32::MAX as usize + 1).unwrap_err();
        assert!(matches!(err, Error::InvalidArgument(_)));
        assert!(err.to_string().contains("2147483648"));
    }

    #[test]
    fn with_ints_handles_short_and_long_slices() {
        let short: std::vec::Vec<usize> = (0..5).collect();
        let long: std::vec::Vec<usize> = (0..200).collect();
        for idx in [&short, &long] {
            let sum = with_ints(idx, |v| Ok(v.iter().map(|&i| i64::from(i)).sum::<i64>())).unwrap();
            assert_eq!(sum as usize, idx.iter().sum::<usize>());
        }
        assert!(with_ints(&[usize::MAX], |_| Ok(())).is_err());
    }

    #[test]
    fn cstring_rejects_nul() {
        assert!(cstring("a\0b").is_err());
        assert_eq!(cstring("-ksp_type").unwrap().as_bytes(), b"-ksp_type");
    }
}
