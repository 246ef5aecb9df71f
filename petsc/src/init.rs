//! PETSc initialisation guard.

use std::ffi::{c_char, c_int, CString};
use std::sync::atomic::{AtomicBool, Ordering};

use mpi::traits::AsRaw;
use petsc_sys as sys;

use crate::error::{chk, error_handler};
use crate::{cstring, Error, NotSend, Result};

/// Set while a [`Petsc`] guard exists (PETSc is initialised once at a time per process).
static ACTIVE: AtomicBool = AtomicBool::new(false);

/// PETSc initialisation guard: PETSc is initialised while it lives.
///
/// Create it with [`Petsc::init`] after `mpi::initialize()`; drop it (or call
/// [`Petsc::finalize`]) before the `mpi` Universe drops, and after every PETSc object.
/// PETSc does not finalize MPI because MPI was initialised first.
pub struct Petsc {
    /// `argv` strings and the NULL-terminated pointer array handed to PetscInitialize; PETSc keeps
    /// pointers to them (PetscGetArgs), so they live as long as the guard.
    _args: std::vec::Vec<CString>,
    _argv: std::vec::Vec<*mut c_char>,
    finalized: bool,
    _not_send: NotSend,
}

impl Petsc {
    /// Initialises PETSc on communicator `comm` (sets `PETSC_COMM_WORLD = comm.as_raw()`).
    ///
    /// `args` is the command line: `args[0]` is the program name, the rest are PETSc options such
    /// as `-ksp_monitor` or `-log_view` (an empty slice is allowed). The `PETSC_OPTIONS`
    /// environment variable is read as usual. Installs this crate's error handler, so PETSc errors
    /// come back as [`Error::Petsc`] and PETSc prints nothing.
    ///
    /// Fails if PETSc is already initialised, or if PetscInitialize fails.
    pub fn init<C>(comm: &C, args: &[String]) -> Result<Petsc>
    where
        C: AsRaw<Raw = sys::MPI_Comm>,
    {
        if ACTIVE.swap(true, Ordering::SeqCst) {
            return Err(Error::invalid("PETSc is already initialised"));
        }
        match Self::init_inner(comm.as_raw(), args) {
            Ok(p) => Ok(p),
            Err(e) => {
                ACTIVE.store(false, Ordering::SeqCst);
                Err(e)
            }
        }
    }

    fn init_inner(comm: sys::MPI_Comm, args: &[String]) -> Result<Petsc> {
        // SAFETY: plain read of a PETSc global flag.
        if unsafe { sys::PetscInitializeCalled } == sys::PETSC_TRUE {
            return Err(Error::invalid("PETSc is already initialised"));
        }
        let mut strings = std::vec::Vec::with_capacity(args.len().max(1));
        if args.is_empty() {
            strings.push(cstring("porofrac")?);
        }
        for a in args {
            strings.push(cstring(a)?);
        }
        let mut argv: std::vec::Vec<*mut c_char> = strings
            .iter()
            .map(|s| s.as_ptr() as *mut c_char)
            .chain(std::iter::once(std::ptr::null_mut()))
            .collect();
        let mut argc = c_int::try_from(strings.len())
            .map_err(|_| Error::invalid("too many command-line arguments"))?;
        let mut argv_ptr = argv.as_mut_ptr();
        // SAFETY: PETSC_COMM_WORLD must be set before PetscInitialize, which is not yet called
        // (checked above; single thread). argc/argv describe NUL-terminated strings followed by a
        // NULL pointer, all owned by the returned guard; PETSc only reads the strings (the `*mut`
        // is C's signature). MPI is initialised (the caller holds a communicator), so PETSc will
        // not finalize it.
        unsafe {
            sys::PETSC_COMM_WORLD = comm;
            chk!(PetscInitialize(
                &mut argc,
                &mut argv_ptr,
                std::ptr::null(),
                std::ptr::null()
            ))?;
        }
        let guard = Petsc {
            _args: strings,
            _argv: argv,
            finalized: false,
            _not_send: NotSend::default(),
        };
        // SAFETY: PETSc is initialised; the handler is a valid `extern "C"` function with PETSc's
        // handler signature and ignores the (NULL) context.
        unsafe {
            chk!(PetscPushErrorHandler(
                Some(error_handler),
                std::ptr::null_mut()
            ))?
        };
        Ok(guard)
    }

    /// Finalises PETSc now, reporting a failure of PetscFinalize (dropping the guard ignores it).
    pub fn finalize(mut self) -> Result<()> {
        self.finalize_inner()
    }

    fn finalize_inner(&mut self) -> Result<()> {
        if self.finalized {
            return Ok(());
        }
        self.finalized = true;
        // SAFETY: this guard initialised PETSc, pushed the error handler and has not finalised;
        // MPI is still initialised (documented requirement: the guard drops before the mpi
        // Universe). Popping the handler frees its entry (errors in PetscFinalize itself are
        // then printed by PETSc's default handler).
        let r = unsafe { chk!(PetscPopErrorHandler()).and(chk!(PetscFinalize())) };
        ACTIVE.store(false, Ordering::SeqCst);
        r
    }

    /// PETSc's version, e.g. `"3.18.5"` (PetscGetVersionNumber; works without initialisation).
    pub fn version() -> String {
        let (mut major, mut minor, mut sub, mut release) = (0, 0, 0, 0);
        // SAFETY: PetscGetVersionNumber only writes the four integers.
        let rc =
            unsafe { sys::PetscGetVersionNumber(&mut major, &mut minor, &mut sub, &mut release) };
        if rc != 0 {
            // Cannot fail in PETSc 3.18; fall back to the header's numbers.
            return format!(
                "{}.{}.{}",
                sys::PETSC_VERSION_MAJOR,
                sys::PETSC_VERSION_MINOR,
                sys::PETSC_VERSION_SUBMINOR
            );
        }
        format!("{major}.{minor}.{sub}")
    }

    /// Whether PETSc was built with an external package, by its configure name (case-insensitive):
    /// `"hypre"`, `"mumps"`, `"superlu_dist"`, `"ml"`, ... (PetscHasExternalPackage).
    /// Built-in components such as GAMG are not packages.
    pub fn has_external_package(name: &str) -> Result<bool> {
        let c = cstring(name)?;
        let mut has = sys::PETSC_FALSE;
        // SAFETY: `c` is a NUL-terminated string alive for the call; `has` is written.
        unsafe { chk!(PetscHasExternalPackage(c.as_ptr(), &mut has))? };
        Ok(has == sys::PETSC_TRUE)
    }
}

impl std::fmt::Debug for Petsc {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Petsc")
            .field("finalized", &self.finalized)
            .finish_non_exhaustive()
    }
}

impl Drop for Petsc {
    /// Calls PetscFinalize (errors ignored; use [`Petsc::finalize`] to see them). PETSc objects
    /// still alive afterwards are leaked rather than destroyed.
    fn drop(&mut self) {
        let _ = self.finalize_inner();
    }
}
