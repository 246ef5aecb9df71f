//! Faults injected through environment variables, for the tests of the guards that must survive
//! them (tests/tests/restart.rs, tests/tests/guards.rs). Unset, they do nothing.
//!
//! | variable                              | fault                                              |
//! |---------------------------------------|----------------------------------------------------|
//! | `POROFRAC_TEST_KILL_IN_CHECKPOINT=k`  | rank 0 kills itself (SIGKILL) half way through writing its k-th checkpoint (1, 2, ...) |
//! | `POROFRAC_TEST_NAN_RESIDUAL_AT=t`     | the residuals of the first attempt at the station t (s) have a NaN (rank 0's first row) |

use std::sync::atomic::{AtomicBool, Ordering};

/// Whether to die now, writing checkpoint number `count` on rank `rank`.
pub fn kill_in_checkpoint(count: usize, rank: i32) -> bool {
    rank == 0
        && std::env::var("POROFRAC_TEST_KILL_IN_CHECKPOINT").is_ok_and(|k| k == count.to_string())
}

/// Whether the residual evaluated now, for the station at `t` (s), gets a NaN: every residual of
/// the first attempt at that station, until one at another time is evaluated (the retry with a
/// shorter step); none after that.
pub fn nan_residual(t: f64) -> bool {
    static INJECTED: AtomicBool = AtomicBool::new(false);
    static OVER: AtomicBool = AtomicBool::new(false);
    let Some(at) = std::env::var("POROFRAC_TEST_NAN_RESIDUAL_AT")
        .ok()
        .and_then(|a| a.parse::<f64>().ok())
    else {
        return false;
    };
    if OVER.load(Ordering::SeqCst) {
        return false;
    }
    if (t - at).abs() <= 1e-9 * at.abs().max(1.0) {
        INJECTED.store(true, Ordering::SeqCst);
        return true;
    }
    if INJECTED.load(Ordering::SeqCst) {
        OVER.store(true, Ordering::SeqCst);
    }
    false
}
