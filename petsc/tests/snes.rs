//! PETSc integration checks for `petsc::Snes` (Newton with line search on Rust closures).
//!
//! A `harness = false` test like `solve.rs`: `main` initialises MPI and PETSc once and runs every
//! check, prints `N passed, M failed` on rank 0 and exits non-zero if any check failed on any rank.
//! `cargo test -p petsc --test snes` runs the checks on 2 and 3 ranks (the binary starts itself
//! under `mpirun`), then on one rank. Each check uses its own options prefix, so options given on
//! the command line by hand (`-nl_snes_monitor`, `-lin_ksp_view`, ...) reach one check only.

#![warn(clippy::undocumented_unsafe_blocks)]

#[macro_use]
mod common;

use common::{capture_output, p, Check, CheckFn, Ctx};

use std::cell::{Cell, RefCell};
use std::f64::consts::PI;

use mpi::collective::SystemOperation;
use mpi::traits::*;
use petsc::{options, InsertMode, Matrix, Snes, Vector};

/// `n` unknowns split contiguously over the ranks (as PETSC_DECIDE does); this rank owns
/// `[lo, hi)`. Unknown `i` is the grid node `x_i = (i + 1) h`, `h = 1 / (n + 1)`, on (0, 1) with
/// homogeneous Dirichlet conditions at both ends.
#[derive(Clone, Copy)]
struct Grid {
    n: usize,
    lo: usize,
    hi: usize,
    h: f64,
}

impl Grid {
    fn new(ctx: &Ctx, n: usize) -> Grid {
        let (n_local, lo) = ctx.split(n);
        Grid {
            n,
            lo,
            hi: lo + n_local,
            h: 1.0 / (n + 1) as f64,
        }
    }

    fn local(&self) -> usize {
        self.hi - self.lo
    }

    fn x(&self, i: usize) -> f64 {
        (i + 1) as f64 * self.h
    }

    /// The neighbours owned by other ranks, in local-form order.
    fn ghosts(&self) -> Vec<usize> {
        let mut g = Vec::new();
        if self.lo > 0 {
            g.push(self.lo - 1);
        }
        if self.hi < self.n {
            g.push(self.hi);
        }
        g
    }

    /// `(u_{i-1}, u_i, u_{i+1})` for local index `k` from the local form `xl` (owned entries, then
    /// the ghosts); 0 beyond the boundary.
    fn stencil(&self, xl: &[f64], k: usize) -> Result<(f64, f64, f64), String> {
        let n = self.local();
        let want = n + self.ghosts().len();
        if xl.len() != want {
            return Err(format!(
                "local form of x has {} entries, expected {want}",
                xl.len()
            ));
        }
        let left = match (k, self.lo) {
            (0, 0) => 0.0,
            (0, _) => xl[n],
            _ => xl[k - 1],
        };
        let right = if k + 1 < n {
            xl[k + 1]
        } else if self.hi < self.n {
            xl[n + usize::from(self.lo > 0)]
        } else {
            0.0
        };
        Ok((left, xl[k], right))
    }

    /// A tridiagonal matrix with exact preallocation.
    fn matrix(&self, ctx: &Ctx) -> Result<Matrix, String> {
        let (d, o): (Vec<usize>, Vec<usize>) = (self.lo..self.hi)
            .map(|i| {
                let cols = self.cols(i);
                let d = cols
                    .iter()
                    .filter(|&&j| (self.lo..self.hi).contains(&j))
                    .count();
                (d, cols.len() - d)
            })
            .unzip();
        let n = self.local();
        p(Matrix::new_aij(&ctx.petsc, n, n, self.n, self.n, 1, &d, &o))
    }

    fn cols(&self, i: usize) -> Vec<usize> {
        (i.saturating_sub(1)..=(i + 1).min(self.n - 1)).collect()
    }

    /// Inserts row `i` of `tridiag(-1, diag, -1) / h` into `a`.
    fn insert_row(&self, a: &mut Matrix, i: usize, diag: f64) -> petsc::Result<()> {
        let cols = self.cols(i);
        let vals: Vec<f64> = cols
            .iter()
            .map(|&j| if j == i { diag / self.h } else { -1.0 / self.h })
            .collect();
        a.set_values(&[i], &cols, &vals, InsertMode::Insert)
    }
}

/// Largest `|x_i - exact(i)|` over all ranks.
fn max_error(x: &Vector, exact: impl Fn(usize) -> f64) -> Result<f64, String> {
    let (lo, _) = p(x.ownership_range())?;
    let e = p(x.with_array(|a| {
        a.iter()
            .enumerate()
            .fold(0.0f64, |m, (k, &v)| m.max((v - exact(lo + k)).abs()))
    }))?;
    let mut g = 0.0;
    mpi::topology::SimpleCommunicator::world().all_reduce_into(&e, &mut g, SystemOperation::max());
    Ok(g)
}

// ---------------------------------------------------------------------------------------------
// (a) -u'' + u^3 = f on (0, 1), u(0) = u(1) = 0, manufactured u = sin(pi x)

/// Unknowns of the nonlinear problem.
const N_NONLINEAR: usize = 64;

fn source(x: f64) -> f64 {
    let s = (PI * x).sin();
    PI * PI * s + s * s * s
}

/// Sets up the finite-difference problem scaled by h:
/// `F_i = (2 u_i - u_{i-1} - u_{i+1}) / h + h (u_i^3 - f(x_i))`, Jacobian
/// `tridiag(-1, 2 + 3 h^2 u_i^2, -1) / h`. The residual reads the neighbours from the ghost
/// entries of `x` (so it is wrong unless the trampoline refreshed them) and records `||F||` of
/// every evaluation in `norms`; the Jacobian leaves the assembly to the trampoline.
fn nonlinear_snes<'a>(
    ctx: &Ctx,
    g: Grid,
    a: &'a mut Matrix,
    norms: &'a RefCell<Vec<f64>>,
    prefix: &str,
) -> Result<Snes<'a>, String> {
    let mut snes = p(Snes::new(&ctx.petsc))?;
    p(snes.set_options_prefix(prefix))?;
    p(snes.set_function(None, move |x: &Vector, f: &mut Vector| {
        let vals = p(x.with_local_form(|xl| {
            (0..g.local())
                .map(|k| {
                    let (l, c, r) = g.stencil(xl, k)?;
                    Ok((2.0 * c - l - r) / g.h + g.h * (c * c * c - source(g.x(g.lo + k))))
                })
                .collect::<Result<Vec<f64>, String>>()
        }))??;
        p(f.with_array_mut(|v| v.copy_from_slice(&vals)))?;
        norms.borrow_mut().push(p(f.norm2())?);
        Ok(())
    }))?;
    p(snes.set_jacobian(a, move |x: &Vector, a: &mut Matrix| {
        let u = p(x.with_array(|v| v.to_vec()))?;
        for (k, uk) in u.iter().enumerate() {
            p(g.insert_row(a, g.lo + k, 2.0 + 3.0 * g.h * g.h * uk * uk))?;
        }
        Ok(())
    }))?;
    p(snes.set_from_options())?;
    Ok(snes)
}

fn check_nonlinear_newton(ctx: &Ctx) -> Check {
    let g = Grid::new(ctx, N_NONLINEAR);
    let new_x = || p(Vector::new_ghost(&ctx.petsc, g.local(), g.n, &g.ghosts()));

    // Reference: the discrete solution, converged to the absolute tolerance only (reachable: the
    // rounding floor of ||F|| is about sqrt(n) * eps * |u| / h ~ 1e-13).
    p(options::insert_string(
        "-ref_snes_atol 1e-11 -ref_snes_rtol 1e-30 -ref_snes_stol 0 -ref_snes_max_it 30 \
         -ref_ksp_rtol 1e-14",
    ))?;
    let mut a_ref = g.matrix(ctx)?;
    let ref_norms = RefCell::new(Vec::new());
    let mut snes = nonlinear_snes(ctx, g, &mut a_ref, &ref_norms, "ref_")?;
    let mut u_ref = new_x()?;
    p(snes.solve(&mut u_ref))?;
    let reason = p(snes.converged_reason())?;
    ensure!(reason == 2, "reference solve: {}", p(snes.reason_name())?);
    let ref_fnorm = p(snes.function_norm())?;
    ensure!(ref_fnorm <= 1e-11, "reference ||F|| = {ref_fnorm:e}");
    drop(snes);

    // Discretisation error against sin(pi x): the truncation error is (h^2 / 12) u'''' =
    // (pi^4 h^2 / 12) sin(pi x), which the inverse of -d2/dx2 (plus the monotone u^3 term) damps
    // by at least pi^2 on this mode: |e| <= (pi^2 / 12) h^2 ~ 0.82 h^2 to leading order.
    let disc = max_error(&u_ref, |i| (PI * g.x(i)).sin())?;
    ensure!(
        disc <= g.h * g.h,
        "|u_h - sin(pi x)| = {disc:e} > h^2 = {:e}",
        g.h * g.h
    );

    // The solve under test: default SNES options (newtonls, bt, rtol 1e-8), linear solves tight
    // enough (rtol 1e-12) that they do not spoil the quadratic rate.
    p(options::insert_string("-nl_ksp_rtol 1e-12"))?;
    let mut a = g.matrix(ctx)?;
    let norms = RefCell::new(Vec::new());
    let mut snes = nonlinear_snes(ctx, g, &mut a, &norms, "nl_")?;
    ensure!(
        p(snes.snes_type())? == "newtonls",
        "type {}",
        p(snes.snes_type())?
    );
    ensure!(
        p(snes.line_search_type())? == "bt",
        "line search {}",
        p(snes.line_search_type())?
    );
    let mut u = new_x()?;
    p(snes.solve(&mut u))?;
    let reason = p(snes.converged_reason())?;
    let its = p(snes.iterations())?;
    let norms = norms.borrow().clone();
    ensure!(reason > 0, "{} after {its}", p(snes.reason_name())?);
    ensure!((1..=6).contains(&its), "{its} Newton iterations: {norms:?}");
    // Every step was a full Newton step: one evaluation per iteration plus the initial one.
    ensure!(
        norms.len() == its + 1 && p(snes.function_evaluations())? == its + 1,
        "{} evaluations for {its} iterations",
        norms.len()
    );
    let fnorm = p(snes.function_norm())?;
    ensure!(
        (fnorm - norms[its]).abs() <= 1e-12 * norms[0] && fnorm <= 1e-8 * norms[0],
        "||F|| = {fnorm:e}, history {norms:?}"
    );
    // Quadratic convergence: in the asymptotic regime ||F_{k+1}|| <= C ||F_k||^2. With this
    // scaling ||F''|| / ||F'||^2 is O(1); C = 10 leaves a margin over the observed constant while
    // a linear rate (||F_{k+1}|| ~ rho ||F_k||) fails it as soon as ||F_k|| < rho / 10.
    for k in 1..its {
        let (r0, r1) = (norms[k], norms[k + 1]);
        ensure!(
            r1 <= 10.0 * r0 * r0 || r1 < 1e-12,
            "not quadratic at step {k}: {r0:e} -> {r1:e} (history {norms:?})"
        );
    }
    ensure!(
        p(snes.linear_iterations())? >= its,
        "{} Krylov iterations",
        p(snes.linear_iterations())?
    );

    // Error against the reference. F is monotone: F'(u) = L + 3h diag(u^2) >= L, the scaled
    // Dirichlet Laplacian with smallest eigenvalue lambda = (4/h) sin^2(pi h / 2) ~ pi^2 h. By the
    // mean value theorem F(u) - F(u_ref) = M (u - u_ref) with M >= L, so
    // ||u - u_ref||_2 <= (||F(u)|| + ||F(u_ref)||) / lambda. That is the tolerance (times 1.01
    // for rounding in the norms).
    let lambda = 4.0 / g.h * (PI * g.h / 2.0).sin().powi(2);
    let mut diff = p(u.duplicate())?;
    p(diff.copy_from(&u))?;
    p(diff.axpy(-1.0, &u_ref))?;
    let err = p(diff.norm2())?;
    let bound = 1.01 * (fnorm + ref_fnorm) / lambda;
    ensure!(
        err <= bound,
        "||u - u_ref|| = {err:e} > {bound:e} (||F|| = {fnorm:e})"
    );
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// (b) a linear problem: exactly one Newton step

/// Unknowns of the linear problems.
const N_LINEAR: usize = 40;

/// `F(u) = L u - h` with `L = tridiag(-1, 2, -1) / h` (`-u'' = 1`): the residual uses a copy `l`
/// of the Jacobian through MatMult, on unghosted vectors; the Jacobian closure assembles itself.
/// `on_residual(call)` runs at the end of every residual evaluation and may fail it.
fn linear_snes<'a>(
    ctx: &Ctx,
    g: Grid,
    l: &'a Matrix,
    b: &'a Vector,
    a: &'a mut Matrix,
    prefix: &str,
    mut on_residual: impl FnMut(usize) -> Result<(), String> + 'a,
) -> Result<Snes<'a>, String> {
    let mut snes = p(Snes::new(&ctx.petsc))?;
    p(snes.set_options_prefix(prefix))?;
    let mut calls = 0;
    p(snes.set_function(None, move |x: &Vector, f: &mut Vector| {
        calls += 1;
        // Collective work first: a rank that fails must not skip it (see Snes::set_function).
        p(l.mult(x, f))?;
        p(f.axpy(-1.0, b))?;
        on_residual(calls)
    }))?;
    p(snes.set_jacobian(a, move |_x: &Vector, a: &mut Matrix| {
        for i in g.lo..g.hi {
            p(g.insert_row(a, i, 2.0))?;
        }
        p(a.assemble())
    }))?;
    p(snes.set_from_options())?;
    Ok(snes)
}

/// The Laplacian `l` and the load `b` of [`linear_snes`].
fn linear_data(ctx: &Ctx, g: Grid) -> Result<(Matrix, Vector), String> {
    let mut l = g.matrix(ctx)?;
    for i in g.lo..g.hi {
        p(g.insert_row(&mut l, i, 2.0))?;
    }
    p(l.assemble())?;
    let mut b = p(Vector::new_mpi(&ctx.petsc, g.local(), g.n))?;
    p(b.set(g.h))?;
    Ok((l, b))
}

/// The exact solution x (1 - x) / 2 of `-u'' = 1`, which the 3-point scheme reproduces at nodes.
fn parabola(g: Grid) -> impl Fn(usize) -> f64 {
    move |i| g.x(i) * (1.0 - g.x(i)) / 2.0
}

fn check_linear_one_step(ctx: &Ctx) -> Check {
    let g = Grid::new(ctx, N_LINEAR);
    let (l, b) = linear_data(ctx, g)?;
    let mut a = g.matrix(ctx)?;
    p(options::insert_string(
        "-lin_snes_type newtonls -lin_snes_linesearch_type basic -lin_snes_monitor \
         -lin_ksp_type cg -lin_pc_type jacobi -lin_ksp_rtol 1e-12",
    ))?;
    let mut snes = linear_snes(ctx, g, &l, &b, &mut a, "lin_", |_| Ok(()))?;
    ensure!(
        p(snes.snes_type())? == "newtonls",
        "type {}",
        p(snes.snes_type())?
    );
    ensure!(
        p(snes.line_search_type())? == "basic",
        "line search {}",
        p(snes.line_search_type())?
    );
    {
        let ksp = p(snes.ksp())?;
        ensure!(
            p(ksp.ksp_type())? == "cg" && p(ksp.pc_type())? == "jacobi",
            "inner solver {} + {}",
            p(ksp.ksp_type())?,
            p(ksp.pc_type())?
        );
    }
    let mut x = p(Vector::new_mpi(&ctx.petsc, g.local(), g.n))?;
    let (r, out) = capture_output(|| snes.solve(&mut x));
    p(r)?;
    let reason = p(snes.converged_reason())?;
    ensure!(reason > 0, "{}", p(snes.reason_name())?);
    let its = p(snes.iterations())?;
    ensure!(its == 1, "{its} Newton iterations for a linear problem");
    let (lin, ksp_its) = (
        p(snes.linear_iterations())?,
        p(p(snes.ksp())?.iterations())?,
    );
    ensure!(
        lin == ksp_its && lin > 0,
        "linear iterations {lin}, last KSP solve {ksp_its}"
    );
    // -lin_snes_monitor prints on rank 0: the initial and the final norm.
    if ctx.rank == 0 {
        ensure!(
            out.contains("0 SNES Function norm") && out.contains("1 SNES Function norm"),
            "monitor output: {out:?}"
        );
    }
    // CG stops at a relative residual 1e-12, so the relative error is at most cond(L) * 1e-12 ~
    // (4 (n + 1)^2 / pi^2) * 1e-12 ~ 7e-10 for n = 40; max |u| = 1/8.
    let err = max_error(&x, parabola(g))?;
    ensure!(err <= 1e-9 / 8.0, "max error {err:e}");
    Ok(())
}

/// One SNES, created before the data it solves, solves `-u'' = s` for two loads s = 1 and
/// s = 3 with closures and matrices lent for each call only (`solve_scoped`), and keeps its
/// options and KSP between them; a residual that fails in the second call aborts that call only.
fn check_scoped_solves(ctx: &Ctx) -> Check {
    let g = Grid::new(ctx, N_LINEAR);
    p(options::insert_string(
        "-scoped_snes_linesearch_type basic -scoped_ksp_type cg -scoped_pc_type jacobi \
         -scoped_ksp_rtol 1e-12",
    ))?;
    let mut snes: Snes<'static> = p(Snes::new(&ctx.petsc))?;
    p(snes.set_options_prefix("scoped_"))?;
    p(snes.set_from_options())?;
    for (load, fail) in [(1.0, false), (3.0, false), (1.0, true)] {
        // fresh data each time, dropped after the call
        let (l, mut b) = linear_data(ctx, g)?;
        p(b.scale(load))?;
        let mut a = g.matrix(ctx)?;
        let mut x = p(Vector::new_mpi(&ctx.petsc, g.local(), g.n))?;
        let residual = |x: &Vector, f: &mut Vector| {
            p(l.mult(x, f))?;
            p(f.axpy(-1.0, &b))?;
            match fail {
                true => Err("refused".to_owned()),
                false => Ok(()),
            }
        };
        let jacobian = |_x: &Vector, a: &mut Matrix, pre: Option<&mut Matrix>| {
            ensure!(pre.is_none(), "a preconditioning matrix that was not given");
            for i in g.lo..g.hi {
                p(g.insert_row(a, i, 2.0))?;
            }
            p(a.assemble())
        };
        let solved = snes.solve_scoped(&mut x, (&mut a, None), residual, jacobian);
        if fail {
            ensure!(
                solved.is_err(),
                "a failing residual did not abort the scoped solve"
            );
            continue;
        }
        p(solved)?;
        ensure!(
            p(snes.converged_reason())? > 0,
            "{}",
            p(snes.reason_name())?
        );
        ensure!(
            p(snes.line_search_type())? == "basic",
            "options lost between solves"
        );
        // as in check_linear_one_step, scaled by the load
        let err = max_error(&x, |i| load * parabola(g)(i))?;
        ensure!(err <= load * 1e-9 / 8.0, "load {load}: max error {err:e}");
    }
    Ok(())
}

fn check_separate_preconditioning_matrix(ctx: &Ctx) -> Check {
    // Operator L (the Laplacian), preconditioning matrix P = diag(L): with an exact LU of the
    // preconditioning matrix, GMRES takes one iteration if PETSc factors L, and many (a diagonal
    // preconditioner on a Laplacian) if it factors P as it must; the answer is L's either way.
    let g = Grid::new(ctx, N_LINEAR);
    let (l, b) = linear_data(ctx, g)?;
    let (mut a, mut pm) = (g.matrix(ctx)?, g.matrix(ctx)?);
    p(options::insert_string(
        "-pre_snes_linesearch_type basic -pre_ksp_type gmres -pre_ksp_rtol 1e-12 \
         -pre_pc_type lu -pre_pc_factor_mat_solver_type mumps",
    ))?;
    let mut snes = p(Snes::new(&ctx.petsc))?;
    p(snes.set_options_prefix("pre_"))?;
    p(snes.set_function(None, |x: &Vector, f: &mut Vector| {
        p(l.mult(x, f))?;
        p(f.axpy(-1.0, &b))
    }))?;
    p(snes.set_jacobian_with_preconditioner(
        &mut a,
        &mut pm,
        |_x: &Vector, a: &mut Matrix, pm: &mut Matrix| {
            for i in g.lo..g.hi {
                p(g.insert_row(a, i, 2.0))?;
                p(pm.set_values(&[i], &[i], &[2.0 / g.h], InsertMode::Insert))?;
            }
            p(a.assemble())?;
            p(pm.assemble())
        },
    ))?;
    p(snes.set_from_options())?;
    let mut x = p(Vector::new_mpi(&ctx.petsc, g.local(), g.n))?;
    p(snes.solve(&mut x))?;
    ensure!(
        p(snes.converged_reason())? > 0,
        "{}",
        p(snes.reason_name())?
    );
    let its = p(snes.linear_iterations())?;
    ensure!(its > 5, "{its} GMRES iterations: the LU was not of diag(L)");
    // As in `check_linear_one_step`: cond(L) * 1e-12 relative.
    let err = max_error(&x, parabola(g))?;
    ensure!(
        err <= 1e-9 / 8.0,
        "max error {err:e} after {its} iterations"
    );
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// (c) failing closures

/// Checks that `r` is the `Err` of a callback failure: the failing rank's message, elsewhere the
/// failing rank's number.
fn expect_callback_error(
    ctx: &Ctx,
    r: petsc::Result<()>,
    failing: usize,
    what: &str,
    text: &str,
) -> Check {
    let Err(e) = r else {
        return Err(format!(
            "solve succeeded despite the failing {what} callback"
        ));
    };
    ensure!(e.code() == Some(83), "code {:?}: {e}", e.code());
    let want = format!("the {what} callback failed on rank {failing}");
    ensure!(e.to_string().contains(&want), "{e}");
    if ctx.rank == failing {
        ensure!(e.to_string().contains(text), "{e}");
    }
    Ok(())
}

fn check_residual_error(ctx: &Ctx) -> Check {
    let g = Grid::new(ctx, N_LINEAR);
    let (l, b) = linear_data(ctx, g)?;
    let mut a = g.matrix(ctx)?;
    // Only the last rank fails: the others must leave the solve too instead of waiting for it in
    // a collective (a hang would end in the relaunch timeout).
    let failing = ctx.size - 1;
    let calls = Cell::new(0);
    let mut snes = linear_snes(ctx, g, &l, &b, &mut a, "err_", |call| {
        calls.set(call);
        if call == 2 && ctx.rank == failing {
            return Err("boom on call 2".to_owned());
        }
        Ok(())
    })?;
    let mut x = p(Vector::new_mpi(&ctx.petsc, g.local(), g.n))?;
    let (r, out) = capture_output(|| snes.solve(&mut x));
    expect_callback_error(ctx, r, failing, "residual", "boom on call 2")?;
    ensure!(calls.get() == 2, "residual called {} times", calls.get());
    ensure!(out.is_empty(), "the failed solve printed: {out:?}");
    // The SNES stays usable: the next solve (calls 3, 4, ...) succeeds.
    p(x.zero())?;
    p(snes.solve(&mut x))?;
    ensure!(
        p(snes.converged_reason())? > 0,
        "second solve: {}",
        p(snes.reason_name())?
    );
    let err = max_error(&x, parabola(g))?;
    ensure!(err <= 1e-6, "second solve: max error {err:e}");
    Ok(())
}

fn check_residual_panic(ctx: &Ctx) -> Check {
    let g = Grid::new(ctx, N_LINEAR);
    let (l, b) = linear_data(ctx, g)?;
    let mut a = g.matrix(ctx)?;
    let mut snes = linear_snes(ctx, g, &l, &b, &mut a, "panic_", |call| {
        if call == 2 && ctx.rank == 0 {
            panic!("kaboom in the residual");
        }
        Ok(())
    })?;
    let mut x = p(Vector::new_mpi(&ctx.petsc, g.local(), g.n))?;
    // The default hook would print the panic; the point here is what PETSc prints.
    let hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    let (r, out) = capture_output(|| snes.solve(&mut x));
    std::panic::set_hook(hook);
    expect_callback_error(ctx, r, 0, "residual", "panicked: kaboom in the residual")?;
    ensure!(out.is_empty(), "the failed solve printed: {out:?}");
    Ok(())
}

fn check_jacobian_error(ctx: &Ctx) -> Check {
    let g = Grid::new(ctx, N_LINEAR);
    let (l, b) = linear_data(ctx, g)?;
    let mut a = g.matrix(ctx)?;
    let mut snes = p(Snes::new(&ctx.petsc))?;
    p(snes.set_options_prefix("jerr_"))?;
    p(snes.set_function(None, |x: &Vector, f: &mut Vector| {
        p(l.mult(x, f))?;
        p(f.axpy(-1.0, &b))
    }))?;
    p(snes.set_jacobian(&mut a, |_: &Vector, _: &mut Matrix| {
        Err("no tangent for this material".to_owned())
    }))?;
    p(snes.set_from_options())?;
    let mut x = p(Vector::new_mpi(&ctx.petsc, g.local(), g.n))?;
    let (r, out) = capture_output(|| snes.solve(&mut x));
    // Every rank failed: each reports its own failure.
    expect_callback_error(ctx, r, ctx.rank, "Jacobian", "no tangent for this material")?;
    ensure!(out.is_empty(), "the failed solve printed: {out:?}");
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// (d) NaN in the residual

fn check_nan_residual(ctx: &Ctx) -> Check {
    let g = Grid::new(ctx, N_LINEAR);
    let (l, b) = linear_data(ctx, g)?;
    let mut a = g.matrix(ctx)?;
    let jac_calls = Cell::new(0);
    // NaN in one entry of the last rank only: SNES must see it on every rank.
    let last = ctx.rank == ctx.size - 1;
    let mut snes = p(Snes::new(&ctx.petsc))?;
    p(snes.set_options_prefix("nan_"))?;
    p(snes.set_function(None, |x: &Vector, f: &mut Vector| {
        p(l.mult(x, f))?;
        p(f.axpy(-1.0, &b))?;
        if last {
            p(f.with_array_mut(|v| v[0] = f64::NAN))?;
        }
        Ok(())
    }))?;
    p(snes.set_jacobian(&mut a, |_: &Vector, a: &mut Matrix| {
        jac_calls.set(jac_calls.get() + 1);
        for i in g.lo..g.hi {
            p(g.insert_row(a, i, 2.0))?;
        }
        Ok(())
    }))?;
    p(snes.set_from_options())?;
    let mut x = p(Vector::new_mpi(&ctx.petsc, g.local(), g.n))?;
    let (r, out) = capture_output(|| snes.solve(&mut x));
    p(r)?;
    let reason = p(snes.converged_reason())?;
    ensure!(
        reason == -1 && p(snes.reason_name())? == "DIVERGED_FUNCTION_DOMAIN",
        "reason {reason} ({})",
        p(snes.reason_name())?
    );
    ensure!(
        jac_calls.get() == 0,
        "Jacobian evaluated {} times",
        jac_calls.get()
    );
    ensure!(out.is_empty(), "the diverged solve printed: {out:?}");
    Ok(())
}

/// NaN at a trial point only: the line search backtracks into the domain. `F_i(u) = ln(u_i)`
/// from `u = 3`: the full Newton step goes to `3 (1 - ln 3) < 0`, where ln is NaN.
fn check_domain_backtracking(ctx: &Ctx) -> Check {
    let g = Grid::new(ctx, N_LINEAR);
    let mut a = p(Matrix::new_aij(
        &ctx.petsc,
        g.local(),
        g.local(),
        g.n,
        g.n,
        1,
        &vec![1; g.local()],
        &vec![0; g.local()],
    ))?;
    let rejected = Cell::new(0);
    let mut snes = p(Snes::new(&ctx.petsc))?;
    p(snes.set_options_prefix("dom_"))?;
    p(snes.set_function(None, |x: &Vector, f: &mut Vector| {
        let u = p(x.with_array(|v| v.to_vec()))?;
        if u.iter().any(|&v| v <= 0.0) {
            rejected.set(rejected.get() + 1);
        }
        p(f.with_array_mut(|v| {
            for (fi, ui) in v.iter_mut().zip(&u) {
                *fi = ui.ln();
            }
        }))
    }))?;
    p(snes.set_jacobian(&mut a, |x: &Vector, a: &mut Matrix| {
        let u = p(x.with_array(|v| v.to_vec()))?;
        for (k, uk) in u.iter().enumerate() {
            let i = g.lo + k;
            p(a.set_values(&[i], &[i], &[1.0 / uk], InsertMode::Insert))?;
        }
        Ok(())
    }))?;
    p(snes.set_from_options())?;
    let mut x = p(Vector::new_mpi(&ctx.petsc, g.local(), g.n))?;
    p(x.set(3.0))?;
    p(snes.solve(&mut x))?;
    ensure!(
        p(snes.converged_reason())? > 0,
        "{} after {} iterations",
        p(snes.reason_name())?,
        p(snes.iterations())?
    );
    ensure!(rejected.get() >= 1, "no trial point left the domain");
    let err = max_error(&x, |_| 1.0)?;
    ensure!(err <= 1e-8, "max |u - 1| = {err:e}");
    Ok(())
}

/// A linear F(x) = A x - b whose A is made of 2 x 2 rotations by 90 degrees (antisymmetric,
/// so is its inverse): from x = 0 the Newton step y = A^-1 b is exact, and orthogonal to F. The
/// `cp` line search then stops at the initial point and PETSc reports CONVERGED_FNORM_ABS with
/// |F| = |b|: `solved` says no; with `bt` one step solves it and `solved` says yes.
fn check_false_convergence_of_cp(ctx: &Ctx) -> Check {
    let n = 2 * N_LINEAR;
    let (local, lo) = ctx.split(n);
    let partner = |i: usize| i ^ 1;
    let (d, o): (Vec<usize>, Vec<usize>) = (lo..lo + local)
        .map(|i| match (lo..lo + local).contains(&partner(i)) {
            true => (1, 0),
            false => (0, 1),
        })
        .unzip();
    let rotations = || -> Result<Matrix, String> {
        let mut a = p(Matrix::new_aij(&ctx.petsc, local, local, n, n, 1, &d, &o))?;
        for i in lo..lo + local {
            let v = if i % 2 == 0 { 1.0 } else { -1.0 };
            p(a.set_values(&[i], &[partner(i)], &[v], InsertMode::Insert))?;
        }
        p(a.assemble())?;
        Ok(a)
    };
    let (l, mut a) = (rotations()?, rotations()?);
    let mut b = p(Vector::new_mpi(&ctx.petsc, local, n))?;
    p(b.set(1.0))?;
    p(options::insert_string(
        "-rot_ksp_type gmres -rot_pc_type none -rot_ksp_rtol 1e-14",
    ))?;
    for (line_search, solved) in [("cp", false), ("bt", true)] {
        let mut snes = p(Snes::new(&ctx.petsc))?;
        p(snes.set_options_prefix("rot_"))?;
        p(snes.set_function(None, |x: &Vector, f: &mut Vector| {
            p(l.mult(x, f))?;
            p(f.axpy(-1.0, &b))
        }))?;
        p(snes.set_jacobian(&mut a, |_x: &Vector, _a: &mut Matrix| Ok(())))?;
        p(snes.set_from_options())?;
        p(snes.set_line_search_type(line_search))?;
        let mut x = p(Vector::new_mpi(&ctx.petsc, local, n))?;
        p(snes.solve(&mut x))?;
        let (reason, norm) = (p(snes.reason_name())?, p(snes.function_norm())?);
        ensure!(
            p(snes.solved())? == solved && (solved || reason == "CONVERGED_FNORM_ABS"),
            "{line_search}: {reason} with |F| = {norm:e}, solved should be {solved}"
        );
    }
    Ok(())
}

fn main() {
    let checks: &[(&str, CheckFn)] = &[
        ("false_convergence_of_cp", check_false_convergence_of_cp),
        ("nonlinear_newton_quadratic", check_nonlinear_newton),
        ("linear_one_newton_step", check_linear_one_step),
        ("scoped_solves_lend_closures_per_call", check_scoped_solves),
        (
            "separate_preconditioning_matrix",
            check_separate_preconditioning_matrix,
        ),
        ("residual_error_aborts", check_residual_error),
        ("residual_panic_aborts", check_residual_panic),
        ("jacobian_error_aborts", check_jacobian_error),
        ("nan_residual_diverges", check_nan_residual),
        ("domain_error_backtracks", check_domain_backtracking),
    ];
    // PETSc gets the options with their values (`-nl_snes_type newtontr`); `--flags` are dropped.
    common::run("snes", |a| !a.starts_with("--"), checks);
}
