//! What the `harness = false` PETSc test binaries (solve.rs, snes.rs) share: the check type, the
//! `ensure!` macro, the per-rank context, output capture, and `main`'s set-up and teardown.

// Each test binary uses its own part of this module.
#![allow(dead_code)]

use std::fs::File;
use std::io::Write;
use std::os::fd::AsRawFd;

use mpi::collective::SystemOperation;
use mpi::traits::*;
use petsc::Petsc;

pub type Check = Result<(), String>;
pub type CheckFn = fn(&Ctx) -> Check;

/// Returns a failure naming the line unless `$cond` holds (a NaN comparison does not hold).
macro_rules! ensure {
    ($cond:expr, $($fmt:tt)+) => {{
        let ok: bool = $cond;
        if !ok {
            return Err(format!("{}:{}: {}", file!(), line!(), format!($($fmt)+)));
        }
    }};
}

/// Converts a PETSc error into a check failure (or a closure's `Err`).
pub fn p<T>(r: petsc::Result<T>) -> Result<T, String> {
    r.map_err(|e| e.to_string())
}

/// What every check gets: PETSc and this rank's place.
pub struct Ctx {
    pub petsc: Petsc,
    pub rank: usize,
    pub size: usize,
}

impl Ctx {
    /// Contiguous split of `n` rows over the ranks (as PETSC_DECIDE does): `(n_local, start)`.
    pub fn split(&self, n: usize) -> (usize, usize) {
        let (q, r) = (n / self.size, n % self.size);
        let n_local = q + usize::from(self.rank < r);
        let start = self.rank * q + self.rank.min(r);
        (n_local, start)
    }
}

/// Runs `f` with file descriptors 1 and 2 redirected to a file; returns what was written.
pub fn capture_output<R>(f: impl FnOnce() -> R) -> (R, String) {
    let _ = std::io::stdout().flush();
    let _ = std::io::stderr().flush();
    let path = std::env::temp_dir().join(format!("petsc-test-capture-{}", std::process::id()));
    let file = File::create(&path).expect("create capture file");
    // SAFETY: dup/dup2 on valid descriptors; the saved descriptors are restored before returning;
    // no other thread writes meanwhile.
    let saved = unsafe {
        let saved = (libc::dup(1), libc::dup(2));
        assert!(saved.0 >= 0 && saved.1 >= 0, "dup failed");
        libc::dup2(file.as_raw_fd(), 1);
        libc::dup2(file.as_raw_fd(), 2);
        saved
    };
    let r = f();
    let _ = std::io::stdout().flush();
    let _ = std::io::stderr().flush();
    // SAFETY: fflush(NULL) flushes all C streams (PETSc prints through them); then the original
    // stdout and stderr are restored and the saved copies closed.
    unsafe {
        libc::fflush(std::ptr::null_mut());
        libc::dup2(saved.0, 1);
        libc::dup2(saved.1, 2);
        libc::close(saved.0);
        libc::close(saved.1);
    }
    drop(file);
    let text = std::fs::read_to_string(&path).unwrap_or_default();
    let _ = std::fs::remove_file(&path);
    (r, text)
}

/// A test binary's `main`: runs itself on 2 and 3 ranks (when not under mpirun), then
/// initialises MPI and PETSc once (PETSc gets the program name and the arguments `keep`
/// selects), runs `checks` and exits non-zero if any failed on any rank.
pub fn run(name: &str, keep: impl Fn(&str) -> bool, checks: &[(&'static str, CheckFn)]) -> ! {
    porofrac_tests::run_also_on_2_and_3_ranks(name);
    let universe = mpi::initialize().expect("MPI initialisation failed");
    let world = universe.world();
    let args: Vec<String> = std::env::args()
        .enumerate()
        .filter(|(i, a)| *i == 0 || keep(a))
        .map(|(_, a)| a)
        .collect();
    let petsc = Petsc::init(&world, &args).expect("PetscInitialize failed");
    let ctx = Ctx {
        petsc,
        rank: world.rank() as usize,
        size: world.size() as usize,
    };
    let any_rank = |flag: bool| {
        let (local, mut any) = (i32::from(flag), 0);
        world.all_reduce_into(&local, &mut any, SystemOperation::max());
        any != 0
    };
    let mut failed = porofrac_tests::run_checks(name, &ctx, ctx.rank, ctx.size, checks, any_rank);
    let Ctx { petsc, .. } = ctx;
    if let Err(e) = petsc.finalize() {
        eprintln!("PetscFinalize: {e}");
        failed += 1;
    }
    drop(universe);
    std::process::exit(if failed == 0 { 0 } else { 1 });
}
