//! Error type, the PETSc error handler and the error-check macro.
//!
//! After [`crate::Petsc::init`], PETSc reports every error through [`error_handler`], which records
//! PETSc's message in a thread-local and returns the code without printing anything. The [`chk!`]
//! macro (crate-internal) turns a non-zero return code plus that record into [`Error::Petsc`].

use std::cell::RefCell;
use std::ffi::{c_char, c_int, c_void, CStr};

use petsc_sys as sys;

/// Result type of this crate.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// An error from PETSc or from argument checks done before calling PETSc.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// A PETSc function returned a non-zero error code.
    #[error("PETSc error {code} in {func}: {message}")]
    Petsc {
        /// PETSc's error code (`PETSC_ERR_*`, e.g. 60 = `PETSC_ERR_ARG_SIZ`).
        code: i32,
        /// The PETSc function this crate called (e.g. `MatMult`).
        func: &'static str,
        /// PETSc's text: the generic description of the code followed by the specific message
        /// PETSc raised, e.g. `Nonconforming object sizes: Mat mat,Vec x: global dim 4 5`, and where
        /// it was raised when that is deeper than `func`.
        message: String,
    },
    /// An argument was rejected before reaching PETSc (length mismatch, index too large for
    /// `PetscInt`, interior NUL in a string, ...).
    #[error("invalid argument: {0}")]
    InvalidArgument(String),
}

impl Error {
    /// PETSc's error code, if this is a PETSc error.
    pub fn code(&self) -> Option<i32> {
        match self {
            Error::Petsc { code, .. } => Some(*code),
            Error::InvalidArgument(_) => None,
        }
    }

    pub(crate) fn invalid(msg: impl Into<String>) -> Self {
        Error::InvalidArgument(msg.into())
    }
}

/// What the error handler saw for the most recent error raised on this thread.
#[derive(Debug, Clone)]
struct Record {
    code: i32,
    /// Function where PETSc raised the error (innermost).
    origin: String,
    /// The specific, formatted message passed to `SETERRQ`/`PetscCheck`.
    text: String,
}

thread_local! {
    static LAST_ERROR: RefCell<Option<Record>> = const { RefCell::new(None) };
}

/// PETSc error handler installed by [`crate::Petsc::init`] with `PetscPushErrorHandler`.
///
/// PETSc calls it once where the error is raised (`PETSC_ERROR_INITIAL`) and again in every caller
/// on the way up (`PETSC_ERROR_REPEAT`); only the first call is recorded. It prints nothing and
/// returns the code so PETSc propagates it to the caller.
pub(crate) unsafe extern "C" fn error_handler(
    _comm: sys::MPI_Comm,
    _line: c_int,
    func: *const c_char,
    _file: *const c_char,
    code: sys::PetscErrorCode,
    kind: sys::PetscErrorType,
    mess: *const c_char,
    _ctx: *mut c_void,
) -> sys::PetscErrorCode {
    if kind != sys::PETSC_ERROR_INITIAL {
        return code;
    }
    // SAFETY: PETSc passes NUL-terminated strings (or NULL) that live for the duration of the call;
    // they are copied before returning.
    let (origin, text) = unsafe { (c_str_lossy(func), c_str_lossy(mess)) };
    let record = Record {
        code,
        origin,
        text: text.trim().to_owned(),
    };
    // Never panic across the FFI boundary: ignore a (theoretically impossible) re-entrant borrow
    // and a thread-local that is being torn down.
    let _ = LAST_ERROR.try_with(|last| {
        if let Ok(mut last) = last.try_borrow_mut() {
            *last = Some(record);
        }
    });
    code
}

/// Copies a C string, `""` for NULL.
///
/// # Safety
/// `p` is NULL or points to a NUL-terminated string.
unsafe fn c_str_lossy(p: *const c_char) -> String {
    if p.is_null() {
        String::new()
    } else {
        // SAFETY: non-null and NUL-terminated per this function's contract.
        unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
    }
}

/// PETSc's generic description of an error code (`PetscErrorMessage`), e.g.
/// "Nonconforming object sizes" for 60.
fn generic_message(code: i32) -> Option<String> {
    let mut text: *const c_char = std::ptr::null();
    // SAFETY: PetscErrorMessage only writes a pointer to a static string into `text`; the third
    // argument may be NULL. It does not call the error handler.
    let rc = unsafe { sys::PetscErrorMessage(code, &mut text, std::ptr::null_mut()) };
    if rc != 0 || text.is_null() {
        return None;
    }
    // SAFETY: `text` points to one of PETSc's static NUL-terminated messages.
    Some(unsafe { c_str_lossy(text) })
}

/// Builds the message for `code` from PETSc's generic text and the recorded specific text.
fn compose_message(code: i32, func: &str, record: Option<Record>) -> String {
    let generic = generic_message(code).unwrap_or_else(|| format!("error code {code}"));
    match record.filter(|r| r.code == code) {
        Some(r) => {
            let mut msg = generic;
            if !r.text.is_empty() && r.text != msg {
                msg.push_str(": ");
                msg.push_str(&r.text);
            }
            if !r.origin.is_empty() && r.origin != func {
                msg.push_str(&format!(" (raised in {}())", r.origin));
            }
            msg
        }
        None => generic,
    }
}

/// Turns a PETSc return code into a `Result`, attaching the message the error handler recorded.
/// `func` is the name of the PETSc function that returned `code`.
#[inline]
pub(crate) fn check(code: sys::PetscErrorCode, func: &'static str) -> Result<()> {
    if code == 0 {
        Ok(())
    } else {
        Err(petsc_error(code, func))
    }
}

#[cold]
fn petsc_error(code: i32, func: &'static str) -> Error {
    let record = LAST_ERROR
        .try_with(|last| last.try_borrow_mut().ok().and_then(|mut l| l.take()))
        .ok()
        .flatten();
    Error::Petsc {
        code,
        func,
        message: compose_message(code, func, record),
    }
}

/// Calls `petsc_sys::$f(args..)` and converts its return code with [`check`], naming `$f` in the
/// error. Must be used inside an `unsafe` block.
macro_rules! chk {
    ($f:ident ( $($arg:expr),* $(,)? )) => {
        $crate::error::check(::petsc_sys::$f($($arg),*), stringify!($f))
    };
}
pub(crate) use chk;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn display_names_code_function_and_message() {
        let e = Error::Petsc {
            code: 60,
            func: "MatMult",
            message: "Nonconforming object sizes: Mat mat,Vec x: global dim 4 5".into(),
        };
        assert_eq!(
            e.to_string(),
            "PETSc error 60 in MatMult: Nonconforming object sizes: Mat mat,Vec x: global dim 4 5"
        );
        assert_eq!(e.code(), Some(60));
        let e = Error::invalid("3 values for 2 indices");
        assert_eq!(e.to_string(), "invalid argument: 3 values for 2 indices");
        assert_eq!(e.code(), None);
    }

    #[test]
    fn handler_records_initial_error_only_and_check_consumes_it() {
        let func = c"MatMult_SeqAIJ";
        let first = c"global dim 4 5";
        let repeat = c" ";
        // SAFETY: all pointers are valid NUL-terminated strings or NULL; the handler only reads them.
        unsafe {
            error_handler(
                sys::MPI_Comm(std::ptr::null_mut()),
                1,
                func.as_ptr(),
                std::ptr::null(),
                60,
                sys::PETSC_ERROR_INITIAL,
                first.as_ptr(),
                std::ptr::null_mut(),
            );
            error_handler(
                sys::MPI_Comm(std::ptr::null_mut()),
                2,
                c"MatMult".as_ptr(),
                std::ptr::null(),
                60,
                sys::PETSC_ERROR_REPEAT,
                repeat.as_ptr(),
                std::ptr::null_mut(),
            );
        }
        let err = check(60, "MatMult").unwrap_err();
        let Error::Petsc {
            code,
            func,
            message,
        } = err
        else {
            panic!("expected a PETSc error");
        };
        assert_eq!(code, 60);
        assert_eq!(func, "MatMult");
        // PetscErrorMessage works without PetscInitialize: generic text first, then the specific one.
        assert_eq!(
            message,
            "Nonconforming object sizes: global dim 4 5 (raised in MatMult_SeqAIJ())"
        );
        // The record was consumed: a later error without a handler call gets the generic text only.
        let err = check(60, "VecAXPY").unwrap_err();
        assert_eq!(
            err.to_string(),
            "PETSc error 60 in VecAXPY: Nonconforming object sizes"
        );
        assert!(check(0, "VecAXPY").is_ok());
    }

    #[test]
    fn record_for_another_code_is_not_attached() {
        // SAFETY: valid NUL-terminated strings; the handler only reads them.
        unsafe {
            error_handler(
                sys::MPI_Comm(std::ptr::null_mut()),
                1,
                c"VecSetValues".as_ptr(),
                std::ptr::null(),
                63,
                sys::PETSC_ERROR_INITIAL,
                c"stale".as_ptr(),
                std::ptr::null_mut(),
            );
        }
        let err = check(55, "PetscMalloc").unwrap_err();
        assert!(!err.to_string().contains("stale"), "{err}");
        assert!(err.to_string().contains("Out of memory"), "{err}");
    }
}
