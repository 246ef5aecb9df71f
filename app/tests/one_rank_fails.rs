//! Requirement: an error on any one rank ends every rank with one message and a non-zero exit,
//! never a hang (DESIGN.md s.2, parallel::agree), and a panic on one rank aborts the whole job.
//!
//! A `harness = false` test: run plainly, it starts itself under `mpirun -n 2` in each mode and
//! checks the outcome; under mpirun it plays the ranks.

use mpi::traits::*;
use porofrac::parallel::{abort_all_ranks_on_panic, agree, Fatal, EXIT_INPUT};
use porofrac_tests::{relaunch_under_mpirun, under_mpirun};

/// Under mpirun: checks `agree` on every rank; exits 1 on the first broken expectation.
fn agree_ranks() {
    let universe = mpi::initialize().unwrap();
    let world = universe.world();
    let rank = world.rank();
    let check = |ok: bool, what: &str| {
        if !ok {
            eprintln!("[rank {rank}] {what}");
            std::process::exit(1);
        }
    };
    // No rank fails: every rank gets its own value back.
    check(
        matches!(agree(&world, Ok::<i32, Fatal>(rank)), Ok(r) if r == rank),
        "all-ok case",
    );
    // Only rank 1 fails: every rank fails with its exit code, only rank 1 keeps the message.
    let r = if rank == 1 {
        Err(Fatal::input("only rank 1"))
    } else {
        Ok(())
    };
    match agree(&world, r) {
        Err(f) => {
            check(f.code == EXIT_INPUT, "exit code of rank 1 not shared");
            check(
                f.message.is_some() == (rank == 1),
                "message on the wrong rank",
            );
        }
        Ok(()) => check(false, "rank 1's failure was not seen"),
    }
    // All ranks fail: the lowest one reports.
    match agree::<()>(&world, Err(Fatal::runtime("everyone"))) {
        Err(f) => check(
            f.message.is_some() == (rank == 0) && f.code == 1,
            "all-fail case",
        ),
        Ok(()) => check(false, "all-fail case returned Ok"),
    }
    if rank == 0 {
        println!("agree: ok");
    }
}

/// Under mpirun: rank 1 panics while rank 0 waits in a barrier that rank 1 never reaches.
fn panic_ranks() {
    let universe = mpi::initialize().unwrap();
    abort_all_ranks_on_panic();
    let world = universe.world();
    if world.rank() == 1 {
        panic!("deliberate panic on rank 1");
    }
    world.barrier();
    println!("rank 0 passed a barrier rank 1 never entered");
}

fn main() {
    if under_mpirun() {
        match std::env::args().nth(1).as_deref() {
            Some("agree") => agree_ranks(),
            Some("panic") => panic_ranks(),
            other => panic!("unknown mode {other:?}"),
        }
        return;
    }
    let agree_run = relaunch_under_mpirun(2, &["agree"], 120);
    assert_eq!(
        agree_run.code,
        Some(0),
        "agree on 2 ranks:\n{}\n{}",
        agree_run.stdout,
        agree_run.stderr
    );
    assert!(agree_run.stdout.contains("agree: ok"));
    println!("test agree_on_2_ranks ... ok");

    let panic_run = relaunch_under_mpirun(2, &["panic"], 120);
    assert!(
        panic_run.code.is_some(),
        "a panic on one rank left the job hanging"
    );
    assert_ne!(panic_run.code, Some(0), "the job survived a panic");
    assert!(
        panic_run.stderr.contains("deliberate panic on rank 1"),
        "{}",
        panic_run.stderr
    );
    assert!(
        !panic_run.stdout.contains("passed a barrier"),
        "rank 0 went on"
    );
    println!("test panic_on_one_rank_aborts_all ... ok");
}
