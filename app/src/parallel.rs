//! Collective error handling: one failing rank ends every rank with one message and one exit code.
//!
//! Every phase of a run ends with [`agree`]: the ranks learn together whether any of them failed.
//! The lowest failing rank prints its message; all ranks return the same exit code, so `mpirun`
//! exits with it and no rank is left waiting in a collective call.

use mpi::collective::SystemOperation;
use mpi::topology::SimpleCommunicator;
use mpi::traits::*;
use std::fmt;

/// Exit code for bad input: configuration, mesh, group names, material values.
pub const EXIT_INPUT: i32 = 2;
/// Exit code for a failure while running: PETSc errors, output errors.
pub const EXIT_RUNTIME: i32 = 1;
/// Exit code for a run that cannot go on: the solver fails even at the smallest time step (a
/// checkpoint of the last accepted state is written first).
pub const EXIT_STALLED: i32 = 3;

/// An error that ends the run, with the exit code it maps to.
#[derive(Debug)]
pub struct Fatal {
    /// Process exit code.
    pub code: i32,
    /// One paragraph for the user, or `None` when another rank reports the error.
    pub message: Option<String>,
}

impl Fatal {
    /// Bad input (exit 2).
    pub fn input(msg: impl fmt::Display) -> Self {
        Fatal {
            code: EXIT_INPUT,
            message: Some(msg.to_string()),
        }
    }

    /// A run that cannot go on (exit 3).
    pub fn stalled(msg: impl fmt::Display) -> Self {
        Fatal {
            code: EXIT_STALLED,
            message: Some(msg.to_string()),
        }
    }

    /// Failure while running (exit 1).
    pub fn runtime(msg: impl fmt::Display) -> Self {
        Fatal {
            code: EXIT_RUNTIME,
            message: Some(msg.to_string()),
        }
    }
}

impl From<petsc::Error> for Fatal {
    fn from(e: petsc::Error) -> Self {
        Fatal::runtime(e)
    }
}

/// Collective: returns `Ok` on every rank when no rank failed; otherwise every rank gets an
/// error carrying the exit code of the lowest failing rank, and only that rank keeps its message.
pub fn agree<T>(world: &SimpleCommunicator, result: Result<T, Fatal>) -> Result<T, Fatal> {
    let size = world.size();
    let mine = if result.is_err() { world.rank() } else { size };
    let mut first = size;
    world.all_reduce_into(&mine, &mut first, SystemOperation::min());
    if first == size {
        return result;
    }
    let mut code = match &result {
        Err(f) => f.code,
        Ok(_) => 0,
    };
    world.process_at_rank(first).broadcast_into(&mut code);
    let message = match result {
        Err(f) if world.rank() == first => f.message,
        _ => None,
    };
    Err(Fatal { code, message })
}

/// After a collective I/O call (parallel HDF5) failed on this rank: print the error and end the
/// whole job (MPI_Abort, exit 1). No agreement is possible then: the other ranks may still be
/// inside the call's own collective steps (parallel HDF5 has rank 0 fill a new dataset's storage
/// alone and then meets the others in a barrier), where [`agree`] would wait forever. On one
/// rank too: HDF5 would crash closing the broken file in MPI_Finalize.
pub fn abort_on_collective_io_failure<T, E: fmt::Display>(
    world: &SimpleCommunicator,
    local: &Result<T, E>,
) {
    if let Err(e) = local {
        eprintln!("porofrac: error: {e}");
        world.abort(EXIT_RUNTIME);
    }
}

/// Makes a panic on any rank end the whole job at once (MPI_Abort) instead of leaving the other
/// ranks waiting in a collective call. The panic message is still printed.
pub fn abort_all_ranks_on_panic() {
    let default = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        default(info);
        if mpi::environment::is_initialized() && !mpi::environment::is_finalized() {
            SimpleCommunicator::world().abort(70);
        }
    }));
}

/// Every rank's `local` values, concatenated in rank order, on every rank. Collective.
pub fn all_gather_f64(world: &SimpleCommunicator, local: &[f64]) -> Vec<f64> {
    use mpi::datatype::PartitionMut;
    use mpi::Count;
    let n = world.size() as usize;
    let mut counts = vec![0 as Count; n];
    world.all_gather_into(&(local.len() as Count), &mut counts[..]);
    let displs: Vec<Count> = counts
        .iter()
        .scan(0, |acc, &c| {
            let d = *acc;
            *acc += c;
            Some(d)
        })
        .collect();
    let total: Count = counts.iter().sum();
    let mut all = vec![0.0f64; total as usize];
    {
        let mut partition = PartitionMut::new(&mut all[..], counts, &displs[..]);
        world.all_gather_varcount_into(local, &mut partition);
    }
    all
}
