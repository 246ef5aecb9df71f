//! Nonlinear solvers (`SNES`): Newton with line search on Rust residual and Jacobian closures.
//!
//! # Callbacks
//!
//! [`Snes::set_function`] and [`Snes::set_jacobian`] box the closures in a heap block whose
//! address is the context pointer PETSc hands back to two `extern "C"` trampolines. Each call of a
//! trampoline:
//!
//! 1. takes its closure out of the block (a nested call finds none and fails instead of aliasing
//!    it), wraps PETSc's `Vec`s in [`Vector`]s that hold one extra PETSc reference of their own (so
//!    nothing the closure does with them, even replacing `*f`, can destroy PETSc's objects), and
//!    refreshes the ghost entries of `x` if it has any;
//! 2. runs the closure under `catch_unwind`: a panic never crosses the FFI boundary, it becomes a
//!    failure carrying the panic message;
//! 3. agrees on the outcome with all ranks (one `MPI_Allreduce` of two integers): if the closure
//!    failed anywhere, every rank returns `PETSC_ERR_USER`, so all ranks leave `SNESSolve`
//!    together and [`Snes::solve`] returns `Err` everywhere (with the closure's message on the
//!    failing rank, the failing rank's number elsewhere) instead of some ranks waiting in a
//!    collective;
//! 4. residual: if the closure succeeded but wrote a NaN or Inf into `f`, calls
//!    `SNESSetFunctionDomainError`. SNES then sees an infinite norm on every rank: a line search
//!    backtracks, otherwise the solve stops with `SNES_DIVERGED_FUNCTION_DOMAIN` (a negative
//!    [`Snes::converged_reason`], not an error). Writing NaN is thus how a closure rejects a state
//!    outside the domain of the model (an inverted element, a negative opening);
//! 5. Jacobian: finishes the assembly of the matrix if the closure left it unassembled on any
//!    rank, and assembles the operator when SNES uses another one than the preconditioning matrix
//!    (`-snes_mf_operator`).
//!
//! PETSc prints nothing on any of these paths (the crate's error handler records and returns).

use std::any::Any;
use std::ffi::{c_int, c_void};
use std::marker::PhantomData;
use std::panic::{catch_unwind, AssertUnwindSafe};

use petsc_sys as sys;

use crate::error::{check, chk};
use crate::{
    alive, comm, cstring, to_int, to_usize, type_name, Error, Ksp, Matrix, NotSend, Petsc, Result,
    Vector,
};

/// What a residual or Jacobian closure returns: `Err(message)` aborts the solve.
type CallbackResult = std::result::Result<(), String>;
type ResidualFn<'a> = dyn FnMut(&Vector, &mut Vector) -> CallbackResult + 'a;
/// `(x, operator, Some(preconditioning matrix))`, or `None` when they are one matrix.
type JacobianFn<'a> = dyn FnMut(&Vector, &mut Matrix, Option<&mut Matrix>) -> CallbackResult + 'a;

/// The heap block PETSc's context pointer refers to. Reached only through a raw pointer, in
/// short accesses that never overlap a closure call.
struct Callbacks<'a> {
    residual: Option<Box<ResidualFn<'a>>>,
    jacobian: Option<Box<JacobianFn<'a>>>,
    /// The operator given to [`Snes::set_jacobian`], exclusively borrowed for `'a` (null before).
    matrix: *mut Matrix,
    /// The preconditioning matrix of [`Snes::set_jacobian_with_preconditioner`], exclusively
    /// borrowed for `'a`; null when it is `matrix`.
    preconditioner: *mut Matrix,
    /// First callback failure of the current solve, reported by [`Snes::solve`].
    failure: Option<String>,
    /// This process's rank on `PETSC_COMM_WORLD` (for messages).
    rank: c_int,
}

/// A nonlinear solver (`SNES`) on `PETSC_COMM_WORLD`; by default Newton with a backtracking line
/// search (`newtonls` + `bt`).
///
/// Typical use: [`Snes::new`], optionally [`Snes::set_options_prefix`] / [`Snes::set_type`] /
/// [`Snes::set_tolerances`], [`Snes::set_function`], [`Snes::set_jacobian`],
/// [`Snes::set_from_options`] (reads `-snes_*`, `-snes_linesearch_*` and, for the inner linear
/// solver, `-ksp_*` / `-pc_*`; command-line options win over the calls before it), then
/// [`Snes::ksp`] for what options cannot say (field-split index sets), and [`Snes::solve`].
/// A solve that does not converge is not an error: check [`Snes::converged_reason`]. A closure
/// that fails or panics is one: [`Snes::solve`] returns `Err` on every rank.
///
/// # Lifetimes
///
/// `'a` bounds everything the SNES calls back into: the closures (and what they borrow), the
/// Jacobian matrix and the residual vector, which stay exclusively borrowed until the `Snes` is
/// dropped, so the closures cannot hold other handles to them. They therefore outlive every
/// [`Snes::solve`]. Drop destroys the SNES first and frees the closures afterwards, so PETSc
/// never calls a freed closure (handles taken from [`Snes::raw`] must not outlive the `Snes`).
pub struct Snes<'a> {
    raw: sys::SNES,
    /// `Box::into_raw` of the callbacks; freed in `Drop`, after the SNES.
    cb: *mut Callbacks<'a>,
    _borrows: PhantomData<&'a mut ()>,
    _not_send: NotSend,
}

impl<'a> Snes<'a> {
    /// A new nonlinear solver (Newton with line search until set otherwise).
    pub fn new(_p: &Petsc) -> Result<Self> {
        let mut rank: c_int = 0;
        // SAFETY: MPI and PETSc are initialised (`_p` proves it); `rank` is written.
        unsafe { mpi::ffi::MPI_Comm_rank(comm(), &mut rank) };
        let mut raw: sys::SNES = std::ptr::null_mut();
        // SAFETY: valid communicator; `raw` receives the new SNES, owned by the value built below.
        unsafe { chk!(SNESCreate(comm(), &mut raw))? };
        let cb = Box::into_raw(Box::new(Callbacks {
            residual: None,
            jacobian: None,
            matrix: std::ptr::null_mut(),
            preconditioner: std::ptr::null_mut(),
            failure: None,
            rank,
        }));
        Ok(Snes {
            raw,
            cb,
            _borrows: PhantomData,
            _not_send: NotSend::default(),
        })
    }

    /// Prefix for this solver's options and its linear solver's, e.g. `"flow_"` reads
    /// `-flow_snes_type` and `-flow_ksp_type`.
    pub fn set_options_prefix(&mut self, prefix: &str) -> Result<()> {
        let c = cstring(prefix)?;
        // SAFETY: valid SNES; `c` is NUL-terminated and copied by PETSc.
        unsafe { chk!(SNESSetOptionsPrefix(self.raw, c.as_ptr())) }
    }

    /// Sets the method, e.g. `"newtonls"` (default), `"newtontr"`, `"ksponly"`.
    pub fn set_type(&mut self, snes_type: &str) -> Result<()> {
        let c = cstring(snes_type)?;
        // SAFETY: valid SNES; `c` is NUL-terminated and alive for the call.
        unsafe { chk!(SNESSetType(self.raw, c.as_ptr())) }
    }

    /// The method name (`""` until set, set from options or set up).
    pub fn snes_type(&self) -> Result<String> {
        let mut t: sys::SNESType = std::ptr::null();
        // SAFETY: valid SNES; the type name is a static string or NULL.
        unsafe {
            chk!(SNESGetType(self.raw, &mut t))?;
            Ok(type_name(t))
        }
    }

    /// Sets the line search of `newtonls`, e.g. `"bt"` (default), `"basic"` (full steps), `"l2"`.
    pub fn set_line_search_type(&mut self, ls_type: &str) -> Result<()> {
        let c = cstring(ls_type)?;
        let ls = self.line_search()?;
        // SAFETY: `ls` is this SNES's line search; `c` is NUL-terminated and alive for the call.
        unsafe { chk!(SNESLineSearchSetType(ls, c.as_ptr())) }
    }

    /// The line search name (`""` until set or set from options).
    pub fn line_search_type(&self) -> Result<String> {
        let ls = self.line_search()?;
        let mut t: sys::SNESLineSearchType = std::ptr::null();
        // SAFETY: `ls` is valid; the type name is a static string or NULL.
        unsafe {
            chk!(SNESLineSearchGetType(ls, &mut t))?;
            Ok(type_name(t))
        }
    }

    fn line_search(&self) -> Result<sys::SNESLineSearch> {
        let mut ls: sys::SNESLineSearch = std::ptr::null_mut();
        // SAFETY: valid SNES; returns (creating it if needed) a line search owned by the SNES.
        unsafe { chk!(SNESGetLineSearch(self.raw, &mut ls))? };
        Ok(ls)
    }

    /// Convergence tolerances (SNESSetTolerances): absolute and relative on `||F||`, relative on
    /// the step, maximum iterations and function evaluations. `None` keeps PETSc's current value.
    pub fn set_tolerances(
        &mut self,
        atol: Option<f64>,
        rtol: Option<f64>,
        stol: Option<f64>,
        max_its: Option<usize>,
        max_funcs: Option<usize>,
    ) -> Result<()> {
        let def = f64::from(sys::PETSC_DEFAULT);
        let int = |n: Option<usize>| n.map_or(Ok(sys::PETSC_DEFAULT), to_int);
        let (its, funcs) = (int(max_its)?, int(max_funcs)?);
        // SAFETY: valid SNES; plain values.
        unsafe {
            chk!(SNESSetTolerances(
                self.raw,
                atol.unwrap_or(def),
                rtol.unwrap_or(def),
                stol.unwrap_or(def),
                its,
                funcs
            ))
        }
    }

    /// Sets the residual `F`: `f(x, out)` writes `F(x)` into `out`.
    ///
    /// * `out` arrives with arbitrary contents (it is not always `r`: line searches evaluate into
    ///   work vectors): write every owned entry, or zero it first. `x` and `out` are duplicates of
    ///   the solution vector, so they are ghosted when it is; the ghost entries of `x` are up to
    ///   date when `f` runs, those of `out` are not (zero them before accumulating into the local
    ///   form and finishing with [`Vector::ghost_accumulate`]).
    /// * `Err(message)` or a panic aborts the solve: [`Snes::solve`] returns `Err` with the
    ///   message on every rank. `f` is called collectively, so it may use collective operations,
    ///   but then it must reach them on every rank even when it is about to fail (fail after
    ///   them), or the ranks that did not fail wait forever.
    /// * NaN or Inf in `out` marks `x` as outside the domain of `F` (see the module docs).
    ///
    /// `r` is where SNES keeps the residual (it holds the residual of the last iterate after a
    /// solve); `None` lets SNES duplicate the solution vector at the first solve. Calling this
    /// again replaces the closure.
    pub fn set_function<F>(&mut self, r: Option<&'a mut Vector>, f: F) -> Result<()>
    where
        F: FnMut(&Vector, &mut Vector) -> CallbackResult + 'a,
    {
        let r_raw = r.map_or(std::ptr::null_mut(), |v| v.raw());
        // SAFETY: `self.cb` is the live block from `new`; no trampoline runs (`&mut self` excludes
        // a solve), so this is the only access.
        unsafe { (*self.cb).residual = Some(Box::new(f)) };
        // SAFETY: valid SNES; `r_raw` is a valid Vec (PETSc takes a reference) or NULL; the
        // trampoline matches PETSc's signature and the context outlives the SNES (freed after
        // SNESDestroy in `Drop`).
        unsafe {
            chk!(SNESSetFunction(
                self.raw,
                r_raw,
                Some(residual_trampoline),
                self.cb.cast()
            ))
        }
    }

    /// Sets the Jacobian: `f(x, a)` writes `F'(x)` into `a`, which is both the operator and the
    /// preconditioning matrix of the linear solves.
    ///
    /// `a` keeps the values of the previous evaluation: zero it ([`Matrix::zero_entries`]) before
    /// adding, or insert every entry. The closure may assemble `a` itself; if it does not, the
    /// trampoline does. Attach a near-null space ([`Matrix::set_near_null_space_rigid_body`])
    /// before this call: the matrix keeps it across re-assemblies. Errors and panics abort the
    /// solve as for [`Snes::set_function`]. Calling this again replaces closure and matrix.
    pub fn set_jacobian<F>(&mut self, a: &'a mut Matrix, mut f: F) -> Result<()>
    where
        F: FnMut(&Vector, &mut Matrix) -> CallbackResult + 'a,
    {
        self.register_jacobian(a, None, Box::new(move |x, a, _| f(x, a)))
    }

    /// Sets the Jacobian `a` and a separate preconditioning matrix `p`: `f(x, a, p)` writes
    /// `F'(x)` into `a` and the matrix the preconditioner is built from into `p` (e.g. the
    /// Jacobian plus a Schur-complement approximation in a diagonal block, for
    /// `-pc_fieldsplit_schur_precondition a11`). Krylov iterations apply `a`. Both keep their
    /// previous values and are assembled by the trampoline if the closure leaves them
    /// unassembled, as in [`Snes::set_jacobian`].
    pub fn set_jacobian_with_preconditioner<F>(
        &mut self,
        a: &'a mut Matrix,
        p: &'a mut Matrix,
        mut f: F,
    ) -> Result<()>
    where
        F: FnMut(&Vector, &mut Matrix, &mut Matrix) -> CallbackResult + 'a,
    {
        self.register_jacobian(
            a,
            Some(p),
            Box::new(move |x, a, p| match p {
                Some(p) => f(x, a, p),
                None => Err("no preconditioning matrix was passed".to_owned()),
            }),
        )
    }

    fn register_jacobian(
        &mut self,
        a: &'a mut Matrix,
        p: Option<&'a mut Matrix>,
        f: Box<JacobianFn<'a>>,
    ) -> Result<()> {
        let a_raw = a.raw();
        let p_raw = p.as_ref().map_or(a_raw, |p| p.raw());
        let p_ptr: *mut Matrix = p.map_or(std::ptr::null_mut(), |p| p);
        // SAFETY: as in `set_function`; `a` and `p` are exclusively borrowed for `'a` (so distinct),
        // which outlives the SNES, so the pointers stay valid and unaliased for every Jacobian
        // evaluation.
        unsafe {
            (*self.cb).jacobian = Some(f);
            (*self.cb).matrix = a;
            (*self.cb).preconditioner = p_ptr;
        }
        // SAFETY: valid SNES and Mats (PETSc takes references); trampoline and context as in
        // `set_function`.
        unsafe {
            chk!(SNESSetJacobian(
                self.raw,
                a_raw,
                p_raw,
                Some(jacobian_trampoline),
                self.cb.cast()
            ))
        }
    }

    /// Reads `-[prefix]snes_*` (type, tolerances, `-snes_monitor`, ...), the line search's
    /// `-snes_linesearch_*` and the linear solver's `-ksp_*` / `-pc_*` options.
    pub fn set_from_options(&mut self) -> Result<()> {
        // SAFETY: valid SNES.
        unsafe { chk!(SNESSetFromOptions(self.raw)) }
    }

    /// The linear solver of the Newton steps (owned by the SNES, created if needed; the handle
    /// holds a reference of its own), e.g. to register field-split index sets after
    /// [`Snes::set_from_options`].
    pub fn ksp(&mut self) -> Result<Ksp> {
        let mut raw: sys::KSP = std::ptr::null_mut();
        // SAFETY: valid SNES; returns the KSP the SNES owns; `Ksp::from_shared` references it.
        unsafe { chk!(SNESGetKSP(self.raw, &mut raw))? };
        Ksp::from_shared(raw)
    }

    /// Solves `F(x) = 0` starting from the content of `x` (collective; `SNESSolve` without
    /// right-hand side). `Ok` also when the solve diverged: check [`Snes::converged_reason`].
    /// `Err` when a closure failed or panicked (on any rank: every rank gets the `Err`) or PETSc
    /// raised an error.
    pub fn solve(&mut self, x: &mut Vector) -> Result<()> {
        // SAFETY: short access to the live callback block; trampolines run only inside
        // SNESSolve, so nothing else accesses it (the same holds for the two accesses below).
        if unsafe { (*self.cb).residual.is_none() } {
            return Err(Error::invalid("Snes::solve: set_function was not called"));
        }
        // SAFETY: see above.
        unsafe { (*self.cb).failure = None };
        // SAFETY: valid SNES and Vec; NULL right-hand side is allowed. The callbacks' context is
        // alive and the borrows it refers to last for `'a`.
        let rc = unsafe { sys::SNESSolve(self.raw, std::ptr::null_mut(), x.raw()) };
        // SAFETY: see above.
        let failure = unsafe { (*self.cb).failure.take() };
        // Consume PETSc's record of the error even when the closure's message replaces it.
        let result = check(rc, "SNESSolve");
        match failure {
            Some(message) => Err(Error::Petsc {
                code: result
                    .err()
                    .and_then(|e| e.code())
                    .unwrap_or(sys::PETSC_ERR_USER),
                func: "SNESSolve",
                message,
            }),
            None => result,
        }
    }

    /// How often Newton computes the Jacobian (SNESSetLagJacobian): `1` in every iteration
    /// (PETSc's default), `-2` once more at the next iteration and then never again, `-1` never
    /// again: the matrices, and so the factorisation or AMG hierarchy the PC built from them,
    /// are reused by every later iteration and solve (the PC is rebuilt only when a matrix
    /// changes). For problems whose Jacobian does not depend on the iterate.
    pub fn set_lag_jacobian(&mut self, lag: sys::PetscInt) -> Result<()> {
        // SAFETY: valid SNES; a plain value (PETSc checks its range).
        unsafe { chk!(SNESSetLagJacobian(self.raw, lag)) }
    }

    /// The absolute tolerance on |F| and the maximum number of Newton iterations
    /// (SNESGetTolerances).
    fn tolerances(&self) -> Result<(f64, sys::PetscInt)> {
        let (mut atol, mut rtol, mut stol) = (0.0, 0.0, 0.0);
        let (mut its, mut funcs): (sys::PetscInt, sys::PetscInt) = (0, 0);
        // SAFETY: valid SNES; every output pointer is written.
        unsafe {
            chk!(SNESGetTolerances(
                self.raw, &mut atol, &mut rtol, &mut stol, &mut its, &mut funcs
            ))?
        };
        Ok((atol, its))
    }

    /// The maximum number of Newton iterations (SNESGetTolerances), e.g. to restore it after
    /// a solve that changed it.
    pub fn max_iterations(&self) -> Result<usize> {
        Ok(to_usize(self.tolerances()?.1))
    }

    /// Whether the last solve found a solution: a positive converged reason, except
    /// CONVERGED_FNORM_ABS with |F| above the absolute tolerance. PETSc's `cp` line search
    /// reports that when it stops at the initial point because F.Y < atol_ls |Y| (a Newton step
    /// orthogonal to F, or the huge step of a near-singular Jacobian), whatever |F| is.
    pub fn solved(&self) -> Result<bool> {
        let reason = self.converged_reason()?;
        let false_abs =
            reason == sys::SNES_CONVERGED_FNORM_ABS && self.function_norm()? > self.tolerances()?.0;
        Ok(reason > 0 && !false_abs)
    }

    /// Newton iterations of the last solve.
    pub fn iterations(&self) -> Result<usize> {
        let mut n = 0;
        // SAFETY: valid SNES; `n` is written.
        unsafe { chk!(SNESGetIterationNumber(self.raw, &mut n))? };
        Ok(to_usize(n))
    }

    /// Krylov iterations of the last solve, summed over its Newton steps.
    pub fn linear_iterations(&self) -> Result<usize> {
        let mut n = 0;
        // SAFETY: valid SNES; `n` is written.
        unsafe { chk!(SNESGetLinearSolveIterations(self.raw, &mut n))? };
        Ok(to_usize(n))
    }

    /// Residual evaluations of the last solve (line-search trials included).
    pub fn function_evaluations(&self) -> Result<usize> {
        let mut n = 0;
        // SAFETY: valid SNES; `n` is written.
        unsafe { chk!(SNESGetNumberFunctionEvals(self.raw, &mut n))? };
        Ok(to_usize(n))
    }

    /// `SNESConvergedReason` of the last solve: > 0 converged (2 `FNORM_ABS`, 3 `FNORM_RELATIVE`,
    /// 4 `SNORM_RELATIVE`), < 0 diverged (-1 `FUNCTION_DOMAIN`, -3 `LINEAR_SOLVE`, -4 `FNORM_NAN`,
    /// -5 `MAX_IT`, -6 `LINE_SEARCH`, ...), 0 still iterating.
    pub fn converged_reason(&self) -> Result<i32> {
        let mut r: sys::SNESConvergedReason = 0;
        // SAFETY: valid SNES; `r` is written.
        unsafe { chk!(SNESGetConvergedReason(self.raw, &mut r))? };
        Ok(r)
    }

    /// Name of the convergence reason, e.g. `"CONVERGED_FNORM_RELATIVE"`,
    /// `"DIVERGED_FUNCTION_DOMAIN"`.
    pub fn reason_name(&self) -> Result<String> {
        let mut s: *const std::ffi::c_char = std::ptr::null();
        // SAFETY: valid SNES; PETSc returns a pointer to a static string.
        unsafe {
            chk!(SNESGetConvergedReasonString(self.raw, &mut s))?;
            Ok(type_name(s))
        }
    }

    /// `||F||_2` at the last iterate of the last solve.
    pub fn function_norm(&self) -> Result<f64> {
        let mut n = 0.0;
        // SAFETY: valid SNES; `n` is written.
        unsafe { chk!(SNESGetFunctionNorm(self.raw, &mut n))? };
        Ok(n)
    }

    /// The raw handle (still owned by `self`; must not be used after it drops).
    pub fn raw(&self) -> sys::SNES {
        self.raw
    }
}

/// A SNES that outlives the closures and matrices of each solve: created once with the system
/// it solves (its options read once, its KSP and PC kept from solve to solve), and given the
/// residual, the Jacobian and the matrices for the length of one [`Snes::solve_scoped`] call.
impl Snes<'static> {
    /// Solves `F(x) = 0` from `x` with `residual` and `jacobian` (as in [`Snes::set_function`]
    /// and [`Snes::set_jacobian_with_preconditioner`]: `jacobian(x, a, p)` gets `p` =
    /// `Some(pre)` when `pre` is given) on the operator `a` and, if given, the preconditioning
    /// matrix `pre`, all borrowed for this call only. Returns as [`Snes::solve`] does. The
    /// closures are removed before it returns (also when it fails), so PETSc never calls them
    /// afterwards. Collective.
    pub fn solve_scoped<'s, R, J>(
        &mut self,
        x: &mut Vector,
        (a, pre): (&'s mut Matrix, Option<&'s mut Matrix>),
        residual: R,
        mut jacobian: J,
    ) -> Result<()>
    where
        R: FnMut(&Vector, &mut Vector) -> CallbackResult + 's,
        J: FnMut(&Vector, &mut Matrix, Option<&mut Matrix>) -> CallbackResult + 's,
    {
        /// Clears the callback block when the solve is over, however it ends.
        struct Clear(*mut Callbacks<'static>);
        impl Drop for Clear {
            fn drop(&mut self) {
                // SAFETY: the live block of the `Snes` (freed only in its `Drop`, which cannot
                // run while `solve_scoped` borrows it); no trampoline runs outside SNESSolve.
                unsafe {
                    (*self.0).residual = None;
                    (*self.0).jacobian = None;
                    (*self.0).matrix = std::ptr::null_mut();
                    (*self.0).preconditioner = std::ptr::null_mut();
                }
            }
        }
        let residual: Box<ResidualFn<'s>> = Box::new(residual);
        let jacobian: Box<JacobianFn<'s>> = Box::new(move |x, a, p| jacobian(x, a, p));
        // SAFETY: only the lifetime bound of the trait objects changes (same layout). The
        // 'static is never relied on: `Clear` removes both boxes, and the matrix pointers, before
        // this function returns or unwinds, so nothing reaches what they borrow after 's.
        let (residual, jacobian): (Box<ResidualFn<'static>>, Box<JacobianFn<'static>>) = unsafe {
            (
                std::mem::transmute::<Box<ResidualFn<'s>>, Box<ResidualFn<'static>>>(residual),
                std::mem::transmute::<Box<JacobianFn<'s>>, Box<JacobianFn<'static>>>(jacobian),
            )
        };
        let _clear = Clear(self.cb);
        // SAFETY: the live block; no trampoline runs (no solve is in progress).
        unsafe { (*self.cb).residual = Some(residual) };
        // SAFETY: as in `set_function`; the context block outlives the SNES.
        unsafe {
            chk!(SNESSetFunction(
                self.raw,
                std::ptr::null_mut(),
                Some(residual_trampoline),
                self.cb.cast()
            ))?
        };
        // SAFETY: `a` and `pre` are exclusively borrowed for 's, which covers this call; the
        // pointers the block keeps are cleared by `_clear` before 's ends. They are stored
        // with the 'static lifetime of the block only in name, as the closures above.
        let (a, pre): (&'static mut Matrix, Option<&'static mut Matrix>) = unsafe {
            (
                &mut *(a as *mut Matrix),
                pre.map(|p| &mut *(p as *mut Matrix)),
            )
        };
        self.register_jacobian(a, pre, jacobian)?;
        self.solve(x)
    }
}

impl std::fmt::Debug for Snes<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_tuple("Snes").field(&self.raw).finish()
    }
}

impl Drop for Snes<'_> {
    fn drop(&mut self) {
        if alive() {
            // SAFETY: `self.raw` is a valid SNES owned by `self`, destroyed once; PETSc is alive.
            // Afterwards PETSc holds no pointer to the callbacks.
            let _ = unsafe { chk!(SNESDestroy(&mut self.raw)) };
        }
        // SAFETY: `self.cb` came from `Box::into_raw` in `new` and is freed only here. If PETSc
        // was finalised first the SNES is leaked, but finalised PETSc calls nothing back.
        drop(unsafe { Box::from_raw(self.cb) });
    }
}

/// `SNESSetFunction` callback. Never unwinds; returns 0 or a PETSc error code on every rank alike.
///
/// # Safety
/// Called by PETSc with valid `snes`, `x`, `f` and the context registered in
/// [`Snes::set_function`] (a live `Callbacks`).
unsafe extern "C" fn residual_trampoline(
    snes: sys::SNES,
    x: sys::Vec,
    f: sys::Vec,
    ctx: *mut c_void,
) -> sys::PetscErrorCode {
    let cb = ctx.cast::<Callbacks<'_>>();
    let body = AssertUnwindSafe(|| {
        // SAFETY: `cb` is live (contract); short access, the closure is moved out before it runs.
        let (closure, rank) = unsafe { ((*cb).residual.take(), (*cb).rank) };
        let local = match closure {
            None => Err("called re-entrantly".to_owned()),
            Some(mut closure) => {
                let r = run_residual(&mut *closure, snes, x, f);
                // SAFETY: as above; puts the closure back for the next evaluation.
                unsafe { (*cb).residual = Some(closure) };
                r
            }
        };
        // SAFETY: `snes` is valid and `cb` live (contract).
        unsafe { conclude(snes, cb, rank, "residual", local, false).0 }
    });
    catch_unwind(body).unwrap_or(sys::PETSC_ERR_USER)
}

/// Runs the residual closure on views of `x` and `f`, then flags a non-finite residual.
fn run_residual(
    closure: &mut ResidualFn<'_>,
    snes: sys::SNES,
    x: sys::Vec,
    f: sys::Vec,
) -> CallbackResult {
    let mut xv = view(x)?;
    let mut fv = view(f)?;
    xv.ghost_update()
        .map_err(|e| format!("updating the ghosts of x: {e}"))?;
    call_guarded(|| closure(&xv, &mut fv))?;
    let non_finite = fv
        .with_array(|v| v.iter().any(|y| !y.is_finite()))
        .map_err(|e| e.to_string())?;
    if non_finite {
        // SAFETY: `snes` is the valid SNES that called us; this only sets a flag on it.
        unsafe {
            check(
                sys::SNESSetFunctionDomainError(snes),
                "SNESSetFunctionDomainError",
            )
        }
        .map_err(|e| e.to_string())?;
    }
    Ok(())
}

/// `SNESSetJacobian` callback. Never unwinds; returns 0 or a PETSc error code on every rank alike.
///
/// # Safety
/// Called by PETSc with valid `snes`, `x`, `amat`, `pmat` and the context registered in
/// [`Snes::set_jacobian`] (a live `Callbacks` whose `matrix` and `preconditioner` are the
/// matrices given there).
unsafe extern "C" fn jacobian_trampoline(
    snes: sys::SNES,
    x: sys::Vec,
    amat: sys::Mat,
    pmat: sys::Mat,
    ctx: *mut c_void,
) -> sys::PetscErrorCode {
    let cb = ctx.cast::<Callbacks<'_>>();
    let body = AssertUnwindSafe(|| {
        // SAFETY: `cb` is live (contract); short access, the closure is moved out before it runs.
        let (closure, matrix, preconditioner, rank) = unsafe {
            (
                (*cb).jacobian.take(),
                (*cb).matrix,
                (*cb).preconditioner,
                (*cb).rank,
            )
        };
        let mut unassembled = false;
        let local = match closure {
            None => Err("called re-entrantly".to_owned()),
            Some(mut closure) => {
                let mats = JacobianMats {
                    amat,
                    pmat,
                    matrix,
                    preconditioner,
                };
                let r = run_jacobian(&mut *closure, x, mats, &mut unassembled);
                // SAFETY: as above; puts the closure back for the next evaluation.
                unsafe { (*cb).jacobian = Some(closure) };
                r
            }
        };
        // SAFETY: `snes` is valid and `cb` live (contract).
        let (code, any_unassembled) =
            unsafe { conclude(snes, cb, rank, "Jacobian", local, unassembled) };
        // With a preconditioning matrix of the user's, the operator is the user's too (checked in
        // `run_jacobian`) and covered by `unassembled`; otherwise an operator other than `pmat`
        // is PETSc's (-snes_mf_operator) and is assembled here.
        let own_operator = !preconditioner.is_null();
        if code != 0 || (!any_unassembled && (amat == pmat || own_operator)) {
            return code;
        }
        // Collective on every rank alike: `any_unassembled` is agreed, `amat == pmat` and
        // `own_operator` are too.
        let finish = |m: sys::Mat| {
            // SAFETY: `m` is one of the valid matrices PETSc passed.
            unsafe {
                chk!(MatAssemblyBegin(m, sys::MAT_FINAL_ASSEMBLY))?;
                chk!(MatAssemblyEnd(m, sys::MAT_FINAL_ASSEMBLY))
            }
        };
        let mut r = Ok(());
        if any_unassembled {
            r = finish(pmat);
        }
        if r.is_ok() && amat != pmat && (any_unassembled || !own_operator) {
            r = finish(amat);
        }
        let local = r.map_err(|e| format!("assembling the matrix: {e}"));
        // SAFETY: as above.
        unsafe { conclude(snes, cb, rank, "Jacobian", local, false).0 }
    });
    catch_unwind(body).unwrap_or(sys::PETSC_ERR_USER)
}

/// The matrices of one Jacobian evaluation: PETSc's `amat` and `pmat`, and the user's operator
/// `matrix` and preconditioning matrix `preconditioner` (null when it is `matrix`).
struct JacobianMats {
    amat: sys::Mat,
    pmat: sys::Mat,
    matrix: *mut Matrix,
    preconditioner: *mut Matrix,
}

/// Runs the Jacobian closure on a view of `x` and the user's matrices; reports in `unassembled`
/// whether the closure left one of them unassembled on this rank.
fn run_jacobian(
    closure: &mut JacobianFn<'_>,
    x: sys::Vec,
    m: JacobianMats,
    unassembled: &mut bool,
) -> CallbackResult {
    let separate = !m.preconditioner.is_null();
    let ours = if separate { m.preconditioner } else { m.matrix };
    // SAFETY: `matrix` and `preconditioner` are null or the matrices given to `set_jacobian*`,
    // valid for `'a`.
    if ours.is_null() || unsafe { (*ours).raw() } != m.pmat {
        return Err(
            "SNES passed a preconditioning matrix other than the one given to set_jacobian"
                .to_owned(),
        );
    }
    // SAFETY: as above (`matrix` is not null when `preconditioner` is set).
    if separate && unsafe { (*m.matrix).raw() } != m.amat {
        return Err("SNES passed an operator other than the one given to \
                    set_jacobian_with_preconditioner (-snes_mf_operator needs set_jacobian)"
            .to_owned());
    }
    let mut xv = view(x)?;
    xv.ghost_update()
        .map_err(|e| format!("updating the ghosts of x: {e}"))?;
    // SAFETY: the matrices are exclusively borrowed by the `Snes` for `'a` (two distinct borrows)
    // and no other reference to them exists during this call (the closure was moved out, so a
    // nested call cannot reach them).
    let a = unsafe { &mut *m.matrix };
    // SAFETY: as above.
    let p = separate.then(|| unsafe { &mut *m.preconditioner });
    call_guarded(|| closure(&xv, a, p))?;
    let mut is_assembled = |mat: sys::Mat| -> CallbackResult {
        let mut assembled = sys::PETSC_FALSE;
        // SAFETY: `mat` is valid; `assembled` is written.
        unsafe { check(sys::MatAssembled(mat, &mut assembled), "MatAssembled") }
            .map_err(|e| e.to_string())?;
        *unassembled |= assembled != sys::PETSC_TRUE;
        Ok(())
    };
    is_assembled(m.pmat)?;
    if separate {
        is_assembled(m.amat)?;
    }
    Ok(())
}

/// A [`Vector`] for a `Vec` PETSc passed to a callback, holding a PETSc reference of its own:
/// dropping it (or anything the closure does with it) releases only that reference.
fn view(v: sys::Vec) -> std::result::Result<Vector, String> {
    // SAFETY: `v` is a valid Vec for the duration of the callback; the new reference is released
    // by the returned value's `Drop` (VecDestroy decrements the count).
    unsafe { check(sys::PetscObjectReference(v.cast()), "PetscObjectReference") }
        .map_err(|e| e.to_string())?;
    Ok(Vector::from_raw_owned(v))
}

/// Runs a closure, turning a panic into `Err` with the panic's message.
fn call_guarded(f: impl FnOnce() -> CallbackResult) -> CallbackResult {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(r) => r,
        Err(payload) => Err(format!("panicked: {}", panic_message(&*payload))),
    }
}

fn panic_message(payload: &(dyn Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_owned()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "(no message)".to_owned()
    }
}

/// Agrees on a callback's outcome over the SNES's communicator and records a failure.
///
/// Returns the code for PETSc (0, or `PETSC_ERR_USER` on every rank if `local` failed on any) and
/// whether any rank set `flag`.
///
/// # Safety
/// `snes` is a valid SNES and `cb` points to a live `Callbacks` not otherwise accessed meanwhile.
unsafe fn conclude(
    snes: sys::SNES,
    cb: *mut Callbacks<'_>,
    rank: c_int,
    what: &str,
    local: CallbackResult,
    flag: bool,
) -> (sys::PetscErrorCode, bool) {
    let mut comm = comm();
    // SAFETY: `snes` is valid (contract); `comm` is written.
    let got = unsafe {
        check(
            sys::PetscObjectGetComm(snes.cast(), &mut comm),
            "PetscObjectGetComm",
        )
    };
    // Minimum over ranks of (failing rank or MAX, 0 if flagged else 1).
    let send: [c_int; 2] = [
        if local.is_err() || got.is_err() {
            rank
        } else {
            c_int::MAX
        },
        c_int::from(!flag),
    ];
    let mut recv: [c_int; 2] = [c_int::MAX, 1];
    // SAFETY: both buffers hold two `c_int` (MPI_INT32_T: `c_int` is 32-bit on every MPI
    // platform Rust supports); `comm` is a valid communicator. Every rank of the SNES reaches
    // this call in the same order, since PETSc calls the callbacks collectively.
    let rc = unsafe {
        mpi::ffi::MPI_Allreduce(
            send.as_ptr().cast(),
            recv.as_mut_ptr().cast(),
            2,
            mpi::ffi::RSMPI_INT32_T,
            mpi::ffi::RSMPI_MIN,
            comm,
        )
    };
    let message = match (&local, got, recv[0]) {
        (Err(msg), _, _) => Some(format!("the {what} callback failed on rank {rank}: {msg}")),
        (_, Err(e), _) => Some(format!("the {what} callback failed on rank {rank}: {e}")),
        _ if rc != 0 => Some(format!("the {what} callback: MPI_Allreduce failed ({rc})")),
        (Ok(()), Ok(()), r) if r != c_int::MAX => {
            Some(format!("the {what} callback failed on rank {r}"))
        }
        _ => None,
    };
    match message {
        Some(m) => {
            // SAFETY: `cb` is live and not otherwise accessed (contract).
            let failure = unsafe { &mut (*cb).failure };
            failure.get_or_insert(m);
            (sys::PETSC_ERR_USER, recv[1] == 0)
        }
        None => (0, recv[1] == 0),
    }
}
