//! PETSc integration checks for the `petsc` crate.
//!
//! PETSc can be initialised only once per process, so this is a `harness = false` test: `main`
//! initialises MPI and PETSc once and runs every check, then prints `N passed, M failed` on rank 0
//! and exits non-zero if any check failed on any rank.
//!
//! `cargo test -p petsc --test solve` runs the checks on 2 and 3 ranks (the binary starts itself
//! under `mpirun`), then on one rank.
//! By hand:    `cargo test -p petsc --test solve --no-run` prints the binary
//!             (`target/debug/deps/solve-<hash>`), then
//!             `OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 mpirun -n 2 target/debug/deps/solve-<hash>`
//!             (add `--oversubscribe` for `-n 3` on a 2-core machine). Extra single-dash arguments
//!             are passed to PETSc (e.g. `-poisson_ksp_monitor`).

#![warn(clippy::undocumented_unsafe_blocks)]

#[macro_use]
mod common;

use common::{capture_output, p, Check, CheckFn, Ctx};

use mpi::collective::SystemOperation;
use mpi::traits::*;
use petsc::{options, Error, IndexSet, InsertMode, Ksp, Matrix, Petsc, Vector, Viewer};

/// Exact preallocation for a matrix whose row `i` has nonzeros in `cols(i)`, rows and columns
/// split alike with this rank owning `[lo, hi)`.
fn nnz(lo: usize, hi: usize, cols: impl Fn(usize) -> Vec<usize>) -> (Vec<usize>, Vec<usize>) {
    (lo..hi)
        .map(|i| {
            let c = cols(i);
            let d = c.iter().filter(|&&j| (lo..hi).contains(&j)).count();
            (d, c.len() - d)
        })
        .unzip()
}

/// Assembles the 1D linear-FE Laplacian (h = 1, scaled by `scale`) on nodes `0..nodes` and the
/// load of `-u'' = scale` into `a` and `b`, elements split over the ranks (so some entries go to
/// rows of other ranks). Node `k` is matrix row `row(k)`, or not an unknown if `None`
/// (homogeneous Dirichlet). Finishes with the final assembly.
fn assemble_laplacian(
    ctx: &Ctx,
    a: &mut Matrix,
    b: &mut Vector,
    nodes: usize,
    row: impl Fn(usize) -> Option<usize>,
    scale: f64,
) -> Check {
    add_laplacian(ctx, a, b, nodes, row, scale)?;
    p(a.assemble())?;
    p(b.assemble())?;
    Ok(())
}

fn check_version_and_init(ctx: &Ctx) -> Check {
    let v = Petsc::version();
    ensure!(v.starts_with("3.18."), "version {v}");
    // Debian's PETSc is configured with hypre and MUMPS (DESIGN.md section 2).
    ensure!(p(Petsc::has_external_package("hypre"))?, "no hypre");
    ensure!(p(Petsc::has_external_package("MUMPS"))?, "no mumps");
    ensure!(
        !p(Petsc::has_external_package("no_such_package"))?,
        "unknown package reported present"
    );
    // A second initialisation is refused while the guard lives.
    let world = mpi::topology::SimpleCommunicator::self_comm();
    ensure!(
        matches!(
            Petsc::init(&world, &[]),
            Err(Error::InvalidArgument(ref m)) if m.contains("already")
        ),
        "second init was not refused"
    );
    let _ = &ctx.petsc;
    Ok(())
}

fn check_options(_ctx: &Ctx) -> Check {
    ensure!(
        !p(options::has_name("porofrac_test_flag"))?,
        "flag set at start"
    );
    p(options::set_value("-porofrac_test_flag", None))?;
    ensure!(p(options::has_name("-porofrac_test_flag"))?, "flag not set");
    ensure!(
        p(options::get_string("porofrac_test_flag"))? == Some(String::new()),
        "flag has a value"
    );
    p(options::set_value("porofrac_test_value", Some("42 x")))?;
    let got = p(options::get_string("-porofrac_test_value"))?;
    ensure!(got.as_deref() == Some("42 x"), "got {got:?}");
    p(options::clear("porofrac_test_value"))?;
    p(options::clear("porofrac_test_flag"))?;
    ensure!(
        !p(options::has_name("porofrac_test_flag"))?,
        "flag not cleared"
    );
    ensure!(
        p(options::get_string("porofrac_test_value"))?.is_none(),
        "value not cleared"
    );
    p(options::insert_string("-porofrac_a 1 -porofrac_b two"))?;
    ensure!(
        p(options::get_string("porofrac_b"))?.as_deref() == Some("two"),
        "insert_string"
    );
    p(options::clear("porofrac_a"))?;
    p(options::clear("porofrac_b"))?;
    ensure!(
        matches!(options::has_name("a\0b"), Err(Error::InvalidArgument(_))),
        "NUL accepted"
    );
    Ok(())
}

/// Max-norm relative error of the owned entries of `x` against `exact(global index)`.
fn rel_error(x: &Vector, exact: impl Fn(usize) -> f64) -> Result<f64, String> {
    let (lo, _) = p(x.ownership_range())?;
    let (err, scale) = p(x.with_array(|a| {
        a.iter()
            .enumerate()
            .fold((0.0f64, 0.0f64), |(e, s), (k, &v)| {
                let ex = exact(lo + k);
                (e.max((v - ex).abs()), s.max(ex.abs()))
            })
    }))?;
    let world = mpi::topology::SimpleCommunicator::world();
    let (mut gerr, mut gscale) = (0.0, 0.0);
    world.all_reduce_into(&err, &mut gerr, SystemOperation::max());
    world.all_reduce_into(&scale, &mut gscale, SystemOperation::max());
    Ok(gerr / gscale)
}

/// Tolerance for the Poisson solves. CG stops when the relative residual is below rtol = 1e-12
/// (Jacobi here is 1/2 times identity, so the preconditioned and true relative residuals agree),
/// and the relative error is at most cond(A) times the relative residual. For the 1D Laplacian
/// with n unknowns cond(A) = cot^2(pi / (2(n+1))) ~ 4(n+1)^2/pi^2 ~ 4.2e3 for n = 101, so the
/// error is below ~4.2e-9 (plus rounding, ~cond * eps ~ 1e-12); 1e-8 leaves a margin of 2.
const POISSON_TOL: f64 = 1e-8;
const N: usize = 101;

fn check_poisson(ctx: &Ctx) -> Check {
    // Unknowns are the interior nodes 1..=N of the nodes 0..=N+1; row = node - 1.
    let (n_local, lo) = ctx.split(N);
    let hi = lo + n_local;
    let (d, o) = nnz(lo, hi, |i| {
        (i.saturating_sub(1)..(i + 2).min(N)).collect::<Vec<usize>>()
    });
    let mut a = p(Matrix::new_aij(
        &ctx.petsc, n_local, n_local, N, N, 1, &d, &o,
    ))?;
    let mut b = p(Vector::new_mpi(&ctx.petsc, n_local, N))?;
    let interior = |node: usize| (1..=N).contains(&node).then(|| node - 1);
    assemble_laplacian(ctx, &mut a, &mut b, N + 2, interior, 1.0)?;

    let info = p(a.info())?;
    let nnz_exact = (3 * N - 2) as u64;
    ensure!(info.mallocs == 0, "mallocs {info:?}");
    ensure!(
        info.nz_used == nnz_exact && info.nz_allocated == nnz_exact && info.nz_unneeded == 0,
        "preallocation not exact: {info:?}"
    );
    let expect_type = if ctx.size == 1 { "seqaij" } else { "mpiaij" };
    ensure!(p(a.mat_type())? == expect_type, "type {}", p(a.mat_type())?);

    // Method chosen through the options database with a prefix, tolerances through the API.
    p(options::set_value("-poisson_ksp_type", Some("cg")))?;
    p(options::set_value("-poisson_pc_type", Some("jacobi")))?;
    let mut ksp = p(Ksp::new(&ctx.petsc))?;
    p(ksp.set_options_prefix("poisson_"))?;
    p(ksp.set_operators(&a))?;
    p(ksp.set_tolerances(Some(1e-12), Some(1e-50), None, Some(10 * N)))?;
    p(ksp.set_from_options())?;
    p(ksp.set_up())?;
    let mut x = p(b.duplicate())?;
    p(ksp.solve(&b, &mut x))?;
    ensure!(p(ksp.ksp_type())? == "cg", "ksp {}", p(ksp.ksp_type())?);
    ensure!(p(ksp.pc_type())? == "jacobi", "pc {}", p(ksp.pc_type())?);
    let reason = p(ksp.converged_reason())?;
    let name = p(ksp.reason_name())?;
    // CG may hit an exactly zero residual (b is symmetric, so the Krylov space has dimension
    // about N/2), which PETSc reports as CONVERGED_ATOL.
    ensure!(
        reason > 0 && (name == "CONVERGED_RTOL" || name == "CONVERGED_ATOL"),
        "reason {reason} {name}"
    );
    let its = p(ksp.iterations())?;
    // CG on an n x n SPD matrix converges in at most n steps in exact arithmetic.
    ensure!(its > 0 && its <= N + 10, "iterations {its}");
    let bnorm = p(b.norm2())?;
    ensure!(
        p(ksp.residual_norm())? <= 1e-12 * bnorm,
        "residual {} vs |b| {bnorm}",
        p(ksp.residual_norm())?
    );
    // Discrete solution of -u'' = 1, u(0) = u(N+1) = 0 at node j = row + 1: j (N+1-j) / 2
    // (linear FE / central differences are nodally exact for a quadratic).
    let exact = |row: usize| {
        let j = (row + 1) as f64;
        j * ((N + 1) as f64 - j) / 2.0
    };
    let err = rel_error(&x, exact)?;
    ensure!(err < POISSON_TOL, "relative error {err:e}");

    // A x_exact == b to rounding: checks mult and the assembled values.
    let mut xe = p(x.duplicate())?;
    p(xe.with_array_mut(|v| {
        for (k, e) in v.iter_mut().enumerate() {
            *e = exact(lo + k);
        }
    }))?;
    let mut r = p(b.duplicate())?;
    p(a.mult(&xe, &mut r))?;
    p(r.axpy(-1.0, &b))?;
    ensure!(
        p(r.norm2())? < 1e-12 * bnorm,
        "|A x_exact - b| = {}",
        p(r.norm2())?
    );

    // Deliberate size mismatch: PETSc's message comes back in the error, nothing is printed.
    let (_, probe) = capture_output(|| eprint!("probe"));
    ensure!(probe == "probe", "stderr capture does not work: {probe:?}");
    let (wl, _) = ctx.split(N + 1);
    let wrong = p(Vector::new_mpi(&ctx.petsc, wl, N + 1))?;
    let (res, printed) = capture_output(|| a.mult(&wrong, &mut r));
    match res {
        Err(Error::Petsc {
            code,
            func,
            ref message,
        }) => {
            ensure!(code == 60, "code {code}");
            ensure!(func == "MatMult", "func {func}");
            ensure!(
                message.contains("Nonconforming object sizes"),
                "message {message:?}"
            );
            // PETSc's specific text names the two global sizes.
            ensure!(
                message.contains(&format!("{N}")) && message.contains(&format!("{}", N + 1)),
                "message {message:?}"
            );
        }
        ref other => ensure!(false, "expected a PETSc error, got {other:?}"),
    }
    ensure!(printed.is_empty(), "PETSc printed {printed:?}");
    if ctx.rank == 0 {
        println!("  (expected error: {})", res.unwrap_err());
    }
    // The error left PETSc usable.
    p(a.mult(&xe, &mut r))?;

    // Argument checks before PETSc.
    ensure!(
        matches!(
            a.add_values(&[lo], &[lo], &[1.0, 2.0]),
            Err(Error::InvalidArgument(_))
        ),
        "length mismatch accepted"
    );
    p(options::clear("poisson_ksp_type"))?;
    p(options::clear("poisson_pc_type"))?;
    Ok(())
}

fn check_preallocation_error(ctx: &Ctx) -> Check {
    // Diagonal-only preallocation; adding an off-diagonal entry must fail, not malloc.
    let n_local = 4;
    let n = n_local * ctx.size;
    let lo = n_local * ctx.rank;
    let mut a = p(Matrix::new_aij(
        &ctx.petsc, n_local, n_local, n, n, 1, &[1; 4], &[0; 4],
    ))?;
    p(a.add_values(&[lo], &[lo], &[1.0]))?;
    let (res, printed) = capture_output(|| a.add_values(&[lo], &[lo + 1], &[1.0]));
    match res {
        Err(Error::Petsc {
            code, ref message, ..
        }) => {
            ensure!(code == 63, "code {code}: {message}");
            ensure!(
                message.to_lowercase().contains("new nonzero"),
                "message {message:?}"
            );
        }
        ref other => ensure!(false, "expected a PETSc error, got {other:?}"),
    }
    ensure!(printed.is_empty(), "PETSc printed {printed:?}");
    if ctx.rank == 0 {
        println!("  (expected error: {})", res.unwrap_err());
    }
    ensure!(
        matches!(
            Matrix::new_aij(
                &ctx.petsc,
                3,
                3,
                3 * ctx.size,
                3 * ctx.size,
                2,
                &[1; 3],
                &[0; 3]
            ),
            Err(Error::InvalidArgument(_))
        ),
        "local size not a multiple of the block size accepted"
    );
    ensure!(
        matches!(
            Matrix::new_aij(&ctx.petsc, 4, 4, n, n, 1, &[1; 2], &[0; 2]),
            Err(Error::InvalidArgument(_))
        ),
        "short d_nnz accepted"
    );
    Ok(())
}

fn check_ghosts(ctx: &Ctx) -> Check {
    let n_local = 4;
    let n = n_local * ctx.size;
    // Rank r ghosts the first entry of rank r+1 and the last of rank r-1 (periodic).
    let ghosts_of = |r: usize| -> Vec<usize> {
        if ctx.size == 1 {
            return Vec::new();
        }
        let next_first = ((r + 1) % ctx.size) * n_local;
        let prev_last = ((r + ctx.size - 1) % ctx.size) * n_local + n_local - 1;
        if next_first == prev_last {
            vec![next_first]
        } else {
            vec![next_first, prev_last]
        }
    };
    let ghosts = ghosts_of(ctx.rank);
    let mut v = p(Vector::new_ghost(&ctx.petsc, n_local, n, &ghosts))?;
    ensure!(p(v.is_ghosted())? || ghosts.is_empty(), "not ghosted");
    let (lo, hi) = p(v.ownership_range())?;
    ensure!(
        lo == n_local * ctx.rank && hi == lo + n_local,
        "range {lo}..{hi}"
    );
    let value = |g: usize| 10.0 * g as f64 + 1.0;
    p(v.with_array_mut(|a| {
        for (k, e) in a.iter_mut().enumerate() {
            *e = value(lo + k);
        }
    }))?;
    p(v.ghost_update())?;
    let local = p(v.with_local_form(|l| l.to_vec()))?;
    ensure!(
        local.len() == n_local + ghosts.len(),
        "local form length {}",
        local.len()
    );
    for (k, g) in (lo..hi).chain(ghosts.iter().copied()).enumerate() {
        ensure!(
            local[k] == value(g),
            "local[{k}] = {} for global {g}",
            local[k]
        );
    }

    // Reverse: every rank adds 1 into its ghost slots; owners receive one per rank ghosting them.
    let mut w = p(v.duplicate())?;
    ensure!(
        p(w.is_ghosted())? == p(v.is_ghosted())?,
        "duplicate lost ghosts"
    );
    p(w.with_local_form_mut(|l| {
        l.fill(0.0);
        for e in &mut l[n_local..] {
            *e = 1.0;
        }
    }))?;
    p(w.ghost_accumulate())?;
    let owned = p(w.with_array(|a| a.to_vec()))?;
    for (k, &got) in owned.iter().enumerate() {
        let g = lo + k;
        let expected = (0..ctx.size).filter(|&r| ghosts_of(r).contains(&g)).count() as f64;
        ensure!(
            got == expected,
            "accumulated {got} at {g}, expected {expected}"
        );
    }
    Ok(())
}

fn check_dirichlet(ctx: &Ctx) -> Check {
    // All N+2 nodes are unknowns (natural BC); impose u(0) = ua, u(L) = ub with
    // zero_rows_columns and compare with the discrete solution of -u'' = 1.
    let nn = N + 2;
    let l = (nn - 1) as f64;
    let (ua, ub) = (1.0, 3.0);
    let (n_local, lo) = ctx.split(nn);
    let hi = lo + n_local;
    let (d, o) = nnz(lo, hi, |i| (i.saturating_sub(1)..(i + 2).min(nn)).collect());
    let mut a = p(Matrix::new_aij(
        &ctx.petsc, n_local, n_local, nn, nn, 1, &d, &o,
    ))?;
    let (mut x, mut b) = p(a.create_vecs())?;
    assemble_laplacian(ctx, &mut a, &mut b, nn, Some, 1.0)?;
    let bc: Vec<usize> = [0, nn - 1]
        .into_iter()
        .filter(|r| (lo..hi).contains(r))
        .collect();
    let bc_vals: Vec<f64> = bc.iter().map(|&r| if r == 0 { ua } else { ub }).collect();
    p(x.set_values(&bc, &bc_vals, InsertMode::Insert))?;
    p(x.assemble())?;
    let x_bc = p(x.duplicate())?;
    let mut x_bc = x_bc;
    p(x_bc.copy_from(&x))?;
    p(a.zero_rows_columns(&bc, 1.0, Some(&x_bc), Some(&mut b)))?;
    ensure!(
        matches!(
            a.zero_rows_columns(&bc, 1.0, Some(&x_bc), None),
            Err(Error::InvalidArgument(_))
        ),
        "x without b accepted"
    );
    let mut ksp = p(Ksp::new(&ctx.petsc))?;
    p(ksp.set_operators(&a))?;
    p(ksp.set_type("cg"))?;
    p(ksp.set_pc_type("jacobi"))?;
    p(ksp.set_tolerances(Some(1e-12), Some(1e-50), None, Some(10 * nn)))?;
    p(ksp.solve(&b, &mut x))?;
    ensure!(p(ksp.converged_reason())? > 0, "{}", p(ksp.reason_name())?);
    let exact = |j: usize| {
        let j = j as f64;
        j * (l - j) / 2.0 + ua + (ub - ua) * j / l
    };
    // Same tolerance argument as the Poisson check (the reduced system is the N x N Laplacian;
    // the unit diagonal of the two Dirichlet rows does not raise its condition number).
    let err = rel_error(&x, exact)?;
    ensure!(err < POISSON_TOL, "relative error {err:e}");
    let owned = p(x.with_array(|v| v.to_vec()))?;
    for (&r, &val) in bc.iter().zip(&bc_vals) {
        ensure!(
            (owned[r - lo] - val).abs() < 1e-12,
            "Dirichlet value {} at {r}",
            owned[r - lo]
        );
    }
    // MatCopy into a matrix preallocated alike: refused before its first assembly (no
    // pattern yet), then, with other values assembled (as the fieldsplit preset's
    // preconditioning matrix, into which the Jacobian's values are copied), the same operator
    // after the copy, the zeroed Dirichlet rows and columns included; into another pattern it
    // is refused.
    let mut twin = p(Matrix::new_aij(
        &ctx.petsc, n_local, n_local, nn, nn, 1, &d, &o,
    ))?;
    ensure!(
        twin.copy_values_from(&a).is_err(),
        "a copy into a matrix never assembled accepted"
    );
    let (_, mut scratch) = p(twin.create_vecs())?;
    assemble_laplacian(ctx, &mut twin, &mut scratch, nn, Some, 2.0)?;
    p(twin.copy_values_from(&a))?;
    let (mut ax, mut tx) = (p(x.duplicate())?, p(x.duplicate())?);
    p(a.mult(&x, &mut ax))?;
    p(twin.mult(&x, &mut tx))?;
    let (ax, tx) = (
        p(ax.with_array(|v| v.to_vec()))?,
        p(tx.with_array(|v| v.to_vec()))?,
    );
    ensure!(ax == tx, "the copy's product differs: {ax:?} and {tx:?}");
    let ones = vec![1; n_local];
    let mut diagonal = p(Matrix::new_aij(
        &ctx.petsc,
        n_local,
        n_local,
        nn,
        nn,
        1,
        &ones,
        &vec![0; n_local],
    ))?;
    for r in lo..hi {
        p(diagonal.set_values(&[r], &[r], &[1.0], InsertMode::Insert))?;
    }
    p(diagonal.assemble())?;
    ensure!(
        diagonal.copy_values_from(&a).is_err(),
        "a copy into another nonzero pattern accepted"
    );
    Ok(())
}

fn check_coo(ctx: &Ctx) -> Check {
    // The 1D Laplacian by MatSetValues and by COO (MatSetPreallocationCOO + MatSetValuesCOO)
    // from the same element loop, whose elements are split over the ranks otherwise than the
    // rows (so some pairs are other ranks' rows): the same operator, then twice it after a
    // second set of values; a value list of the wrong length is refused.
    let nn = N + 2;
    let (n_local, lo) = ctx.split(nn);
    let hi = lo + n_local;
    let (d, o) = nnz(lo, hi, |i| (i.saturating_sub(1)..(i + 2).min(nn)).collect());
    let new = || {
        p(Matrix::new_aij(
            &ctx.petsc, n_local, n_local, nn, nn, 1, &d, &o,
        ))
    };
    let mut a = new()?;
    let (mut x, mut b) = p(a.create_vecs())?;
    assemble_laplacian(ctx, &mut a, &mut b, nn, Some, 1.0)?;
    let mut c = new()?;
    ensure!(c.coo_layout().is_none(), "a layout before any");
    let (n_mine, e0) = ctx.split(nn - 1);
    let (rows, cols): (Vec<usize>, Vec<usize>) = (e0..e0 + n_mine)
        .flat_map(|e| [(e, e), (e, e + 1), (e + 1, e), (e + 1, e + 1)])
        .unzip();
    let vals = |scale: f64| -> Vec<f64> {
        (0..n_mine)
            .flat_map(|_| [scale, -scale, -scale, scale])
            .collect()
    };
    p(c.set_preallocation_coo(rows.clone(), cols))?;
    ensure!(
        c.coo_layout().map(|(r, _)| r) == Some(rows.as_slice()),
        "the layout kept"
    );
    let product = |m: &Matrix, x: &Vector| -> Result<Vec<f64>, String> {
        let mut y = p(x.duplicate())?;
        p(m.mult(x, &mut y))?;
        p(y.with_array(|v| v.to_vec()))
    };
    let owned: Vec<usize> = (lo..hi).collect();
    let xs: Vec<f64> = owned.iter().map(|&i| (i * i) as f64).collect();
    p(x.set_values(&owned, &xs, InsertMode::Insert))?;
    p(x.assemble())?;
    let ax = product(&a, &x)?;
    for scale in [1.0, 2.0] {
        p(c.set_values_coo(&vals(scale)))?;
        let cx = product(&c, &x)?;
        let expected: Vec<f64> = ax.iter().map(|v| scale * v).collect();
        ensure!(cx == expected, "scale {scale}: {cx:?} against {expected:?}");
    }
    ensure!(
        c.set_values_coo(&vals(1.0)[1..]).is_err(),
        "a value list of the wrong length accepted"
    );
    // The agreement a re-layout needs: true on one rank is true on all.
    ensure!(
        p(petsc::any_rank(ctx.rank == ctx.size - 1))? && !p(petsc::any_rank(false))?,
        "any_rank"
    );
    Ok(())
}

fn check_rigid_body(ctx: &Ctx) -> Check {
    // 2D: 3 nodes per rank, 2 displacement rows per node, identity matrix with block size 2.
    let nodes = 3;
    let n_local = 2 * nodes;
    let n = n_local * ctx.size;
    let mut a = p(Matrix::new_aij(
        &ctx.petsc, n_local, n_local, n, n, 2, &[1; 6], &[0; 6],
    ))?;
    let (lo, hi) = p(a.ownership_range())?;
    for r in lo..hi {
        p(a.add_values(&[r], &[r], &[1.0]))?;
    }
    p(a.assemble())?;
    let mut coords = p(Vector::new_mpi(&ctx.petsc, n_local, n))?;
    p(coords.set_block_size(2))?;
    ensure!(p(coords.block_size())? == 2, "block size");
    p(coords.with_array_mut(|c| {
        for (k, node) in c.chunks_mut(2).enumerate() {
            let x = (lo / 2 + k) as f64;
            node[0] = x;
            node[1] = x * x;
        }
    }))?;
    ensure!(
        p(a.near_null_space_size())?.is_none(),
        "null space before set"
    );
    p(a.set_near_null_space_rigid_body(&coords))?;
    drop(coords);
    // Two translations and one rotation in 2D.
    ensure!(
        p(a.near_null_space_size())? == Some(3),
        "near null space {:?}",
        p(a.near_null_space_size())?
    );
    Ok(())
}

fn check_fieldsplit(ctx: &Ctx) -> Check {
    // Two decoupled Laplacians interlaced (u at even rows, p at odd rows); the second is scaled by
    // 2 with load 2, so both have the Poisson solution. Solved with an additive fieldsplit whose
    // splits are defined only by the index sets (with block size 1 PETSc cannot guess them).
    let (nl, lo) = ctx.split(N);
    let (n_local, n, lo2, hi2) = (2 * nl, 2 * N, 2 * lo, 2 * (lo + nl));
    let (d, o) = nnz(lo2, hi2, |r| {
        let (i, f) = (r / 2, r % 2);
        (i.saturating_sub(1)..(i + 2).min(N))
            .map(|j| 2 * j + f)
            .collect()
    });
    let mut a = p(Matrix::new_aij(
        &ctx.petsc, n_local, n_local, n, n, 1, &d, &o,
    ))?;
    let (mut x, mut b) = p(a.create_vecs())?;
    for f in 0..2 {
        let row = |node: usize| (1..=N).contains(&node).then(|| 2 * (node - 1) + f);
        add_laplacian(ctx, &mut a, &mut b, N + 2, row, (f + 1) as f64)?;
    }
    p(a.assemble())?;
    p(b.assemble())?;
    let u_rows: Vec<usize> = (lo2..hi2).filter(|r| r % 2 == 0).collect();
    let p_rows: Vec<usize> = (lo2..hi2).filter(|r| r % 2 == 1).collect();
    let is_u = p(IndexSet::new_general(&ctx.petsc, &u_rows))?;
    let is_p = p(IndexSet::new_general(&ctx.petsc, &p_rows))?;
    ensure!(
        p(is_u.local_size())? == nl && p(is_p.global_size())? == N,
        "IS sizes"
    );
    for (k, v) in [
        ("ksp_type", "cg"),
        ("pc_type", "fieldsplit"),
        ("pc_fieldsplit_type", "additive"),
        ("fieldsplit_u_ksp_type", "preonly"),
        ("fieldsplit_u_pc_type", "jacobi"),
        ("fieldsplit_p_ksp_type", "preonly"),
        ("fieldsplit_p_pc_type", "jacobi"),
        ("ksp_rtol", "1e-12"),
        ("ksp_atol", "1e-50"),
        ("ksp_max_it", "2000"),
    ] {
        p(options::set_value(&format!("fs_{k}"), Some(v)))?;
    }
    let mut ksp = p(Ksp::new(&ctx.petsc))?;
    p(ksp.set_options_prefix("fs_"))?;
    p(ksp.set_operators(&a))?;
    p(ksp.set_from_options())?;
    p(ksp.set_fieldsplit_is("u", &is_u))?;
    p(ksp.set_fieldsplit_is("p", &is_p))?;
    drop((is_u, is_p));
    p(ksp.solve(&b, &mut x))?;
    ensure!(
        p(ksp.pc_type())? == "fieldsplit",
        "pc {}",
        p(ksp.pc_type())?
    );
    ensure!(p(ksp.converged_reason())? > 0, "{}", p(ksp.reason_name())?);
    let exact = |r: usize| {
        let j = (r / 2 + 1) as f64;
        j * ((N + 1) as f64 - j) / 2.0
    };
    let err = rel_error(&x, exact)?;
    ensure!(err < POISSON_TOL, "relative error {err:e}");
    Ok(())
}

fn check_fieldsplit_near_null_space(ctx: &Ctx) -> Check {
    // N nodes on a line, 3 rows each (u_x, u_y, p interlaced): a vector Laplacian on u and the
    // identity on p. The rigid-body modes composed on the u index set (block size 2) must reach
    // the u split's sub-matrix, where GAMG uses them.
    let (nl, lo) = ctx.split(N);
    let (lo3, hi3) = (3 * lo, 3 * (lo + nl));
    let cols = |r: usize| -> Vec<usize> {
        let (j, c) = (r / 3, r % 3);
        if c == 2 {
            vec![r]
        } else {
            (j.saturating_sub(1)..(j + 2).min(N))
                .map(|k| 3 * k + c)
                .collect()
        }
    };
    let (d, o) = nnz(lo3, hi3, cols);
    let mut a = p(Matrix::new_aij(
        &ctx.petsc,
        3 * nl,
        3 * nl,
        3 * N,
        3 * N,
        1,
        &d,
        &o,
    ))?;
    for r in lo3..hi3 {
        let cs = cols(r);
        let vals: Vec<f64> = cs
            .iter()
            .map(|&c| if c == r { 2.0 } else { -1.0 })
            .collect();
        p(a.add_values(&[r], &cs, &vals))?;
    }
    p(a.assemble())?;
    let (mut x, mut b) = p(a.create_vecs())?;
    p(b.set(1.0))?;
    let u_rows: Vec<usize> = (lo3..hi3).filter(|r| r % 3 != 2).collect();
    let p_rows: Vec<usize> = (lo3..hi3).filter(|r| r % 3 == 2).collect();
    let mut is_u = p(IndexSet::new_general(&ctx.petsc, &u_rows))?;
    let is_p = p(IndexSet::new_general(&ctx.petsc, &p_rows))?;
    p(is_u.set_block_size(2))?;
    ensure!(
        p(is_u.near_null_space_size())?.is_none(),
        "null space before compose"
    );
    let mut coords = p(Vector::new_mpi(&ctx.petsc, 2 * nl, 2 * N))?;
    p(coords.set_block_size(2))?;
    p(coords.with_array_mut(|c| {
        for (k, node) in c.chunks_mut(2).enumerate() {
            let x = (lo + k) as f64;
            node[0] = x;
            node[1] = 0.5 * x * x;
        }
    }))?;
    p(is_u.compose_near_null_space(&coords))?;
    drop(coords);
    ensure!(
        p(is_u.near_null_space_size())? == Some(3),
        "composed near null space {:?}",
        p(is_u.near_null_space_size())?
    );
    for (k, v) in [
        ("ksp_type", "fgmres"),
        ("ksp_rtol", "1e-10"),
        ("pc_type", "fieldsplit"),
        ("pc_fieldsplit_type", "additive"),
        ("fieldsplit_u_ksp_type", "preonly"),
        ("fieldsplit_u_pc_type", "gamg"),
        ("fieldsplit_p_ksp_type", "preonly"),
        ("fieldsplit_p_pc_type", "jacobi"),
        ("ksp_view", ""),
    ] {
        let value = (!v.is_empty()).then_some(v);
        p(options::set_value(&format!("fsn_{k}"), value))?;
    }
    let mut ksp = p(Ksp::new(&ctx.petsc))?;
    p(ksp.set_options_prefix("fsn_"))?;
    p(ksp.set_operators(&a))?;
    p(ksp.set_from_options())?;
    p(ksp.set_fieldsplit_is("u", &is_u))?;
    p(ksp.set_fieldsplit_is("p", &is_p))?;
    drop((is_u, is_p));
    let (solved, view) = capture_output(|| ksp.solve(&b, &mut x));
    p(solved)?;
    ensure!(p(ksp.converged_reason())? > 0, "{}", p(ksp.reason_name())?);
    // KSPView prints (on rank 0) the u split's matrix with its block size and null space.
    if ctx.rank == 0 {
        let u_view = view
            .split("Split number 1")
            .next()
            .unwrap_or_default()
            .split("Split number 0")
            .nth(1)
            .unwrap_or_default();
        ensure!(
            u_view.contains("has attached near null space") && u_view.contains("bs=2"),
            "u split without the near null space or block size 2:\n{view}"
        );
    }
    Ok(())
}

/// Debian's python with h5py (DESIGN.md s.2; the `python3` first on PATH does not see it).
const PYTHON: &str = "/usr/bin/python3";

/// Prints every dataset of an HDF5 file as `path|shape|dtype|values` and every attribute as
/// `@path|name|values`, one per line (h5py: a read-back independent of PETSc; `repr` of a float
/// round-trips exactly).
const H5_LIST: &str = r#"
import sys, h5py, numpy as np
with h5py.File(sys.argv[1], "r") as f:
    def show(name, obj):
        for k, v in obj.attrs.items():
            print(f"@/{name}|{k}|{np.asarray(v).ravel().tolist()}")
        if isinstance(obj, h5py.Dataset):
            vals = ",".join(repr(x) for x in obj[()].ravel().tolist())
            print(f"/{name}|{'x'.join(map(str, obj.shape))}|{obj.dtype.str}|{vals}")
    f.visititems(show)
"#;

/// One dataset as h5py sees it.
struct Dataset {
    shape: String,
    dtype: String,
    values: Vec<f64>,
}

/// Runs [`H5_LIST`] on `path`: datasets by path, attributes by `(path, name)`.
#[allow(clippy::type_complexity)]
fn h5_list(
    path: &std::path::Path,
) -> Result<
    (
        std::collections::BTreeMap<String, Dataset>,
        std::collections::BTreeMap<(String, String), String>,
    ),
    String,
> {
    let out = std::process::Command::new(PYTHON)
        .args(["-c", H5_LIST])
        .arg(path)
        .output()
        .map_err(|e| format!("cannot run {PYTHON}: {e}"))?;
    if !out.status.success() {
        return Err(format!(
            "h5py could not read {}: {}",
            path.display(),
            String::from_utf8_lossy(&out.stderr)
        ));
    }
    let mut sets = std::collections::BTreeMap::new();
    let mut attrs = std::collections::BTreeMap::new();
    for line in String::from_utf8_lossy(&out.stdout).lines() {
        let f: Vec<&str> = line.split('|').collect();
        if let Some(obj) = f[0].strip_prefix('@') {
            attrs.insert((obj.to_string(), f[1].to_string()), f[2].to_string());
        } else {
            let values = f[3]
                .split(',')
                .filter(|v| !v.is_empty())
                .map(|v| v.parse::<f64>().map_err(|e| format!("{line}: {e}")))
                .collect::<Result<Vec<f64>, String>>()?;
            sets.insert(
                f[0].to_string(),
                Dataset {
                    shape: f[1].to_string(),
                    dtype: f[2].to_string(),
                    values,
                },
            );
        }
    }
    Ok((sets, attrs))
}

/// Rows `[offset, offset + count)` of `n` for this rank; on 3 or more ranks rank 1 owns none
/// (an empty rank takes part in every collective write without data).
fn uneven_split(ctx: &Ctx, n: usize) -> (usize, usize) {
    let owns = |r: usize| !(ctx.size >= 3 && r == 1);
    let owners = (0..ctx.size).filter(|&r| owns(r)).count();
    let before = (0..ctx.rank).filter(|&r| owns(r)).count();
    let lo = n * before / owners;
    if !owns(ctx.rank) {
        return (lo, 0);
    }
    (lo, n * (before + 1) / owners - lo)
}

/// The HDF5 viewer: collective transfers, dataset shapes and types, every rank's rows where they
/// belong (read back with h5py and with VecLoad), attributes and groups.
fn check_viewer(ctx: &Ctx) -> Check {
    let world = mpi::topology::SimpleCommunicator::world();
    // One file for all ranks, named after rank 0's process.
    let mut pid = std::process::id();
    world.process_at_rank(0).broadcast_into(&mut pid);
    let dir = std::env::temp_dir().join(format!("petsc-solve-viewer-{pid}-{}", ctx.size));
    if ctx.rank == 0 {
        std::fs::create_dir_all(&dir).map_err(|e| e.to_string())?;
    }
    world.barrier();
    let path = dir.join("viewer.h5");

    const ROWS: usize = 17;
    let scalar = |i: usize| 1.5 * i as f64 - 3.0;
    let vec3 = |i: usize, c: usize| 10.0 * i as f64 + c as f64 + 0.25;
    let conn = |i: usize, k: usize| 1000 * i + 7 * k + 1;
    let (offset, count) = uneven_split(ctx, ROWS);
    let rows = offset..offset + count;
    {
        let mut v = p(Viewer::hdf5_create(&ctx.petsc, &path))?;
        ensure!(p(v.is_collective())?, "transfers are not collective");
        p(v.push_group("/g"))?;
        let s: Vec<f64> = rows.clone().map(scalar).collect();
        p(v.write_rows("scalar", 1, &s))?;
        let r3: Vec<f64> = rows
            .clone()
            .flat_map(|i| (0..3).map(move |c| vec3(i, c)))
            .collect();
        p(v.write_rows("vec3", 3, &r3))?;
        let idx: Vec<usize> = rows
            .clone()
            .flat_map(|i| (0..4).map(move |k| conn(i, k)))
            .collect();
        p(v.write_index_rows("conn", 4, &idx))?;
        let ids: Vec<usize> = rows.clone().collect();
        p(v.write_index_rows("ids", 1, &ids))?;
        // A PETSc vector with block size 2 (the default split of PETSC_DECIDE).
        let (nl, lo) = ctx.split(ROWS);
        let mut x = p(Vector::new_mpi(&ctx.petsc, 2 * nl, 2 * ROWS))?;
        p(x.set_block_size(2))?;
        p(x.with_array_mut(|a| {
            for (k, e) in a.iter_mut().enumerate() {
                *e = (2 * lo + k) as f64;
            }
        }))?;
        p(v.write_vec(&x, "pairs"))?;
        p(v.pop_group())?;
        p(v.write_attribute_f64("/g", "time", 0.25))?;
        // An attribute on a group that does not exist yet creates it; nested groups too.
        p(v.write_attribute_f64("/h", "time", -1e-300))?;
        p(v.push_group("/a/b"))?;
        p(v.write_rows("deep", 1, &s))?;
        p(v.pop_group())?;
        ensure!(v.write_rows("bad", 2, &[1.0]).is_err(), "odd row accepted");
        p(v.flush())?;
        p(v.close())?;
    }

    // PETSc's own reading: VecLoad splits the rows with PETSC_DECIDE and keeps the block size.
    {
        let mut v = p(Viewer::hdf5_open_read(&ctx.petsc, &path))?;
        ensure!(
            p(v.read_attribute_f64("/g", "time"))? == 0.25,
            "time attribute"
        );
        p(v.push_group("/g"))?;
        let x = p(v.read_vec(&ctx.petsc, "vec3"))?;
        ensure!(p(x.global_size())? == 3 * ROWS, "vec3 size");
        ensure!(p(x.block_size())? == 3, "vec3 block size");
        let (lo, _) = p(x.ownership_range())?;
        let bad = p(x.with_array(|a| {
            a.iter()
                .enumerate()
                .find(|&(k, &e)| e != vec3((lo + k) / 3, (lo + k) % 3))
                .map(|(k, &e)| (lo + k, e))
        }))?;
        ensure!(bad.is_none(), "VecLoad: entry {bad:?}");
        let y = p(v.read_vec(&ctx.petsc, "scalar"))?;
        ensure!(
            p(y.global_size())? == ROWS && p(y.block_size())? == 1,
            "scalar layout"
        );
        ensure!(
            v.read_vec(&ctx.petsc, "missing").is_err(),
            "missing dataset"
        );
        p(v.pop_group())?;
    }

    if ctx.rank == 0 {
        let (sets, attrs) = h5_list(&path)?;
        let get = |name: &str| {
            sets.get(name)
                .ok_or_else(|| format!("{name} missing; file has {:?}", sets.keys()))
        };
        let d = get("/g/scalar")?;
        ensure!(
            d.shape == "17" && d.dtype == "<f8",
            "scalar {} {}",
            d.shape,
            d.dtype
        );
        ensure!(
            d.values.iter().enumerate().all(|(i, &x)| x == scalar(i)),
            "scalar rows {:?}",
            d.values
        );
        let d = get("/g/vec3")?;
        ensure!(
            d.shape == "17x3" && d.dtype == "<f8",
            "vec3 {} {}",
            d.shape,
            d.dtype
        );
        ensure!(
            d.values
                .iter()
                .enumerate()
                .all(|(k, &x)| x == vec3(k / 3, k % 3)),
            "vec3 rows {:?}",
            d.values
        );
        let d = get("/g/conn")?;
        ensure!(
            d.shape == "17x4" && d.dtype == "<i4",
            "conn {} {}",
            d.shape,
            d.dtype
        );
        ensure!(
            d.values
                .iter()
                .enumerate()
                .all(|(k, &x)| x == conn(k / 4, k % 4) as f64),
            "conn rows {:?}",
            d.values
        );
        // ISView writes 2-D rows even for block size 1.
        let d = get("/g/ids")?;
        ensure!(
            d.shape == "17x1" && d.dtype == "<i4",
            "ids {} {}",
            d.shape,
            d.dtype
        );
        ensure!(
            d.values.iter().enumerate().all(|(k, &x)| x == k as f64),
            "ids rows {:?}",
            d.values
        );
        let d = get("/g/pairs")?;
        ensure!(
            d.shape == "17x2" && d.dtype == "<f8",
            "pairs {} {}",
            d.shape,
            d.dtype
        );
        ensure!(
            d.values.iter().enumerate().all(|(k, &x)| x == k as f64),
            "pairs {:?}",
            d.values
        );
        ensure!(get("/a/b/deep")?.values.len() == ROWS, "nested group");
        let time = |g: &str| attrs.get(&(g.to_string(), "time".to_string())).cloned();
        ensure!(
            time("/g").as_deref() == Some("[0.25]"),
            "/g time {:?}",
            time("/g")
        );
        ensure!(
            time("/h").as_deref() == Some("[-1e-300]"),
            "/h time {:?}",
            time("/h")
        );
        ensure!(attrs.len() == 2, "unexpected attributes {attrs:?}");
        std::fs::remove_dir_all(&dir).map_err(|e| e.to_string())?;
    }
    Ok(())
}

/// [`assemble_laplacian`] without the final assembly (several fields into one matrix).
fn add_laplacian(
    ctx: &Ctx,
    a: &mut Matrix,
    b: &mut Vector,
    nodes: usize,
    row: impl Fn(usize) -> Option<usize>,
    scale: f64,
) -> Check {
    let (n_mine, e0) = ctx.split(nodes - 1);
    for e in e0..e0 + n_mine {
        let rows: Vec<usize> = [e, e + 1].iter().filter_map(|&nd| row(nd)).collect();
        let k: Vec<f64> = match rows.len() {
            2 => vec![scale, -scale, -scale, scale],
            _ => vec![scale],
        };
        p(a.add_values(&rows, &rows, &k))?;
        let fe: Vec<f64> = rows.iter().map(|_| 0.5 * scale).collect();
        p(b.set_values(&rows, &fe, InsertMode::Add))?;
    }
    Ok(())
}

fn main() {
    let checks: &[(&str, CheckFn)] = &[
        ("version_and_init", check_version_and_init),
        ("options", check_options),
        ("poisson_cg_jacobi", check_poisson),
        ("preallocation_error", check_preallocation_error),
        ("ghosts", check_ghosts),
        ("dirichlet_zero_rows_columns", check_dirichlet),
        ("coo_assembly", check_coo),
        ("rigid_body_near_null_space", check_rigid_body),
        ("fieldsplit_is", check_fieldsplit),
        (
            "fieldsplit_near_null_space",
            check_fieldsplit_near_null_space,
        ),
        ("hdf5_viewer", check_viewer),
    ];
    // PETSc gets the single-dash options; libtest-style `--flags` are dropped.
    common::run(
        "solve",
        |a| a.starts_with('-') && !a.starts_with("--"),
        checks,
    );
}
