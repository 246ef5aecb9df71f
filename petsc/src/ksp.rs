//! Krylov solvers (`KSP`) and their preconditioner (`PC`).

use std::ffi::c_char;

use petsc_sys as sys;

use crate::error::chk;
use crate::{
    alive, comm, cstring, petsc_bool, to_int, to_usize, type_name, IndexSet, Matrix, NotSend,
    Petsc, Result, Vector,
};

/// A linear solver (`KSP`) on `PETSC_COMM_WORLD`, with its preconditioner.
///
/// Typical use: [`Ksp::new`], [`Ksp::set_operators`], optionally [`Ksp::set_options_prefix`] /
/// [`Ksp::set_type`] / [`Ksp::set_tolerances`], then [`Ksp::set_from_options`] (command-line
/// options win), [`Ksp::set_fieldsplit_is`] if the PC is `fieldsplit`, and [`Ksp::solve`].
/// A solve that does not converge is not an error: check [`Ksp::converged_reason`].
pub struct Ksp {
    raw: sys::KSP,
    _not_send: NotSend,
}

impl Ksp {
    /// A new solver (default type GMRES with ILU/block Jacobi, until set otherwise).
    pub fn new(_p: &Petsc) -> Result<Self> {
        let mut raw: sys::KSP = std::ptr::null_mut();
        // SAFETY: valid communicator; `raw` receives the new KSP.
        unsafe { chk!(KSPCreate(comm(), &mut raw))? };
        Ok(Ksp {
            raw,
            _not_send: NotSend::default(),
        })
    }

    /// A handle on a KSP that another PETSc object owns (e.g. the one inside a SNES), holding a
    /// reference of its own: dropping the handle releases that reference only.
    pub(crate) fn from_shared(raw: sys::KSP) -> Result<Self> {
        // SAFETY: `raw` is a valid KSP; the extra reference keeps it alive while this handle
        // exists, and `Drop` (KSPDestroy) gives it back.
        unsafe { chk!(PetscObjectReference(raw.cast()))? };
        Ok(Ksp {
            raw,
            _not_send: NotSend::default(),
        })
    }

    /// Uses `a` as the operator and to build the preconditioner. The KSP keeps its own reference,
    /// so `a` may be dropped first; after changing `a`'s values call this again before solving.
    pub fn set_operators(&mut self, a: &Matrix) -> Result<()> {
        // SAFETY: both handles are valid; PETSc takes a reference on the Mat.
        unsafe { chk!(KSPSetOperators(self.raw, a.raw(), a.raw())) }
    }

    /// Prefix for this solver's options, e.g. `"fs_"` reads `-fs_ksp_type`.
    pub fn set_options_prefix(&mut self, prefix: &str) -> Result<()> {
        let c = cstring(prefix)?;
        // SAFETY: valid KSP; `c` is NUL-terminated and copied by PETSc.
        unsafe { chk!(KSPSetOptionsPrefix(self.raw, c.as_ptr())) }
    }

    /// Sets the Krylov method, e.g. `"cg"`, `"gmres"`, `"preonly"`.
    pub fn set_type(&mut self, ksp_type: &str) -> Result<()> {
        let c = cstring(ksp_type)?;
        // SAFETY: valid KSP; `c` is NUL-terminated and alive for the call.
        unsafe { chk!(KSPSetType(self.raw, c.as_ptr())) }
    }

    /// Sets the preconditioner type, e.g. `"jacobi"`, `"gamg"`, `"hypre"`, `"lu"`, `"fieldsplit"`.
    pub fn set_pc_type(&mut self, pc_type: &str) -> Result<()> {
        let c = cstring(pc_type)?;
        let pc = self.pc()?;
        // SAFETY: `pc` is this KSP's valid PC; `c` is NUL-terminated and alive for the call.
        unsafe { chk!(PCSetType(pc, c.as_ptr())) }
    }

    /// Convergence tolerances; `None` keeps PETSc's current value (PETSC_DEFAULT).
    pub fn set_tolerances(
        &mut self,
        rtol: Option<f64>,
        atol: Option<f64>,
        dtol: Option<f64>,
        max_its: Option<usize>,
    ) -> Result<()> {
        let def = f64::from(sys::PETSC_DEFAULT);
        let its = match max_its {
            Some(n) => to_int(n)?,
            None => sys::PETSC_DEFAULT,
        };
        // SAFETY: valid KSP; plain values.
        unsafe {
            chk!(KSPSetTolerances(
                self.raw,
                rtol.unwrap_or(def),
                atol.unwrap_or(def),
                dtol.unwrap_or(def),
                its
            ))
        }
    }

    /// Keeps the preconditioner as it is set up even when the operator's values change
    /// (KSPSetReusePreconditioner): with `-ksp_diagonal_scale`, every solve scales the operator in
    /// place and back, which would otherwise count as a new matrix and set the PC up again.
    pub fn set_reuse_preconditioner(&mut self, reuse: bool) -> Result<()> {
        // SAFETY: valid KSP.
        unsafe { chk!(KSPSetReusePreconditioner(self.raw, petsc_bool(reuse))) }
    }

    /// Uses the content of `x` passed to [`Ksp::solve`] as the initial guess (default: zero).
    pub fn set_initial_guess_nonzero(&mut self, nonzero: bool) -> Result<()> {
        // SAFETY: valid KSP.
        unsafe { chk!(KSPSetInitialGuessNonzero(self.raw, petsc_bool(nonzero))) }
    }

    /// Reads `-ksp_*` / `-pc_*` options (with the prefix, if any) from the options database.
    pub fn set_from_options(&mut self) -> Result<()> {
        // SAFETY: valid KSP.
        unsafe { chk!(KSPSetFromOptions(self.raw)) }
    }

    /// Sets up the solver and preconditioner now (otherwise done by the first solve).
    pub fn set_up(&mut self) -> Result<()> {
        // SAFETY: valid KSP.
        unsafe { chk!(KSPSetUp(self.raw)) }
    }

    /// Solves `A x = b` (collective).
    pub fn solve(&mut self, b: &Vector, x: &mut Vector) -> Result<()> {
        // SAFETY: all handles valid; `b` and `x` are distinct (`&` and `&mut`).
        unsafe { chk!(KSPSolve(self.raw, b.raw(), x.raw())) }
    }

    /// Iterations of the last solve.
    pub fn iterations(&self) -> Result<usize> {
        let mut n = 0;
        // SAFETY: valid KSP; `n` is written.
        unsafe { chk!(KSPGetIterationNumber(self.raw, &mut n))? };
        Ok(to_usize(n))
    }

    /// Last residual norm of the last solve (the norm the method monitors: preconditioned for
    /// left-preconditioned CG/GMRES unless `-ksp_norm_type` says otherwise).
    pub fn residual_norm(&self) -> Result<f64> {
        let mut r = 0.0;
        // SAFETY: valid KSP; `r` is written.
        unsafe { chk!(KSPGetResidualNorm(self.raw, &mut r))? };
        Ok(r)
    }

    /// `KSPConvergedReason` of the last solve: > 0 converged, < 0 diverged, 0 still iterating.
    pub fn converged_reason(&self) -> Result<i32> {
        let mut r: sys::KSPConvergedReason = 0;
        // SAFETY: valid KSP; `r` is written.
        unsafe { chk!(KSPGetConvergedReason(self.raw, &mut r))? };
        Ok(r)
    }

    /// Name of the convergence reason, e.g. `"CONVERGED_RTOL"`, `"DIVERGED_ITS"`.
    pub fn reason_name(&self) -> Result<String> {
        let mut s: *const c_char = std::ptr::null();
        // SAFETY: valid KSP; PETSc returns a pointer to a static string.
        unsafe {
            chk!(KSPGetConvergedReasonString(self.raw, &mut s))?;
            Ok(type_name(s))
        }
    }

    /// The Krylov method name (`""` until set or set up).
    pub fn ksp_type(&self) -> Result<String> {
        let mut t: sys::KSPType = std::ptr::null();
        // SAFETY: valid KSP; the type name is a static string or NULL.
        unsafe {
            chk!(KSPGetType(self.raw, &mut t))?;
            Ok(type_name(t))
        }
    }

    /// The preconditioner name (`""` until set or set up).
    pub fn pc_type(&self) -> Result<String> {
        let pc = self.pc()?;
        let mut t: sys::PCType = std::ptr::null();
        // SAFETY: `pc` is this KSP's valid PC; the type name is a static string or NULL.
        unsafe {
            chk!(PCGetType(pc, &mut t))?;
            Ok(type_name(t))
        }
    }

    /// Defines field `name` of a `fieldsplit` preconditioner by the global rows in `is`
    /// (PCFieldSplitSetIS). Sub-solver options are then `-[prefix]fieldsplit_<name>_*`. PETSc
    /// ignores this unless the PC type is already `fieldsplit`: set the type (or call
    /// [`Ksp::set_from_options`]) first, and call it before [`Ksp::set_up`]/[`Ksp::solve`].
    pub fn set_fieldsplit_is(&mut self, name: &str, is: &IndexSet) -> Result<()> {
        let c = cstring(name)?;
        let pc = self.pc()?;
        // SAFETY: `pc` and `is` are valid; `c` is NUL-terminated and copied; PETSc references `is`.
        unsafe { chk!(PCFieldSplitSetIS(pc, c.as_ptr(), is.raw())) }
    }

    fn pc(&self) -> Result<sys::PC> {
        let mut pc: sys::PC = std::ptr::null_mut();
        // SAFETY: valid KSP; returns a reference owned by the KSP (not to be destroyed by us).
        unsafe { chk!(KSPGetPC(self.raw, &mut pc))? };
        Ok(pc)
    }

    /// The raw handle (still owned by `self`).
    pub fn raw(&self) -> sys::KSP {
        self.raw
    }
}

impl Drop for Ksp {
    fn drop(&mut self) {
        if alive() {
            // SAFETY: `self.raw` is a valid KSP owned by `self`, destroyed once; PETSc is alive.
            let _ = unsafe { chk!(KSPDestroy(&mut self.raw)) };
        }
    }
}
