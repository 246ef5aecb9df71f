//! The global PETSc options database (`PetscOptions*` with the default database).
//!
//! Names may be given with or without the leading `-` (`"ksp_type"` and `"-ksp_type"` are the
//! same option). Values set here override command-line options; to give a default that the command
//! line may override, set it only when [`has_name`] is false.

use std::ffi::c_char;

use crate::error::chk;
use crate::{cstring, Result};

fn option_name(name: &str) -> Result<std::ffi::CString> {
    if name.starts_with('-') {
        cstring(name)
    } else {
        cstring(&format!("-{name}"))
    }
}

/// Whether option `name` is set (with or without a value).
pub fn has_name(name: &str) -> Result<bool> {
    let c = option_name(name)?;
    let mut set = petsc_sys::PETSC_FALSE;
    // SAFETY: NULL selects the default database and no prefix; `c` is NUL-terminated and alive.
    unsafe {
        chk!(PetscOptionsHasName(
            std::ptr::null_mut(),
            std::ptr::null(),
            c.as_ptr(),
            &mut set
        ))?
    };
    Ok(set == petsc_sys::PETSC_TRUE)
}

/// Sets option `name` to `value` (`None`: a flag without value, like `-ksp_monitor`).
pub fn set_value(name: &str, value: Option<&str>) -> Result<()> {
    let c = option_name(name)?;
    let v = value.map(cstring).transpose()?;
    let vp = v.as_ref().map_or(std::ptr::null(), |v| v.as_ptr());
    // SAFETY: default database; name and value are NUL-terminated (value may be NULL); PETSc
    // copies both.
    unsafe { chk!(PetscOptionsSetValue(std::ptr::null_mut(), c.as_ptr(), vp)) }
}

/// The value of option `name`: `None` if unset, `Some("")` if set without a value.
pub fn get_string(name: &str) -> Result<Option<String>> {
    const LEN: usize = 4096;
    let c = option_name(name)?;
    let mut buf = [0 as c_char; LEN];
    let mut set = petsc_sys::PETSC_FALSE;
    // SAFETY: default database, no prefix; PETSc writes at most LEN bytes (NUL-terminated) into
    // `buf` and sets `set`.
    unsafe {
        chk!(PetscOptionsGetString(
            std::ptr::null_mut(),
            std::ptr::null(),
            c.as_ptr(),
            buf.as_mut_ptr(),
            LEN,
            &mut set
        ))?
    };
    if set != petsc_sys::PETSC_TRUE {
        return Ok(None);
    }
    // PETSc NUL-terminates within LEN; find the terminator ourselves to stay within `buf`.
    let bytes: std::vec::Vec<u8> = buf
        .iter()
        .take_while(|&&b| b != 0)
        .map(|&b| b as u8)
        .collect();
    Ok(Some(String::from_utf8_lossy(&bytes).into_owned()))
}

/// Removes option `name` (no error if it was not set).
pub fn clear(name: &str) -> Result<()> {
    let c = option_name(name)?;
    // SAFETY: default database; `c` is NUL-terminated and alive.
    unsafe { chk!(PetscOptionsClearValue(std::ptr::null_mut(), c.as_ptr())) }
}

/// Inserts options from a string as on a command line, e.g. `"-ksp_type cg -pc_type jacobi"`
/// (PetscOptionsInsertString; overrides existing values).
pub fn insert_string(options: &str) -> Result<()> {
    let c = cstring(options)?;
    // SAFETY: default database; `c` is NUL-terminated and alive; PETSc copies what it keeps.
    unsafe { chk!(PetscOptionsInsertString(std::ptr::null_mut(), c.as_ptr())) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_get_a_leading_dash() {
        assert_eq!(option_name("ksp_type").unwrap().as_bytes(), b"-ksp_type");
        assert_eq!(option_name("-ksp_type").unwrap().as_bytes(), b"-ksp_type");
    }
}
