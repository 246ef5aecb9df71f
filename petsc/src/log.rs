//! Logging stages (`PetscLogStageRegister`, `Push`, `Pop`): the time and the events between a
//! push and its pop are reported under the stage's name by `-log_view` (its "Summary of Stages"
//! and one event table per stage).

use crate::error::chk;
use crate::{cstring, Petsc, Result};

/// A logging stage, registered once per name and process.
#[derive(Copy, Clone, Debug)]
pub struct LogStage(petsc_sys::PetscLogStage);

impl LogStage {
    /// The stage named `name` (no spaces, so that `-log_view` is easy to read back), registered
    /// at the first call. Not collective.
    pub fn named(_petsc: &Petsc, name: &str) -> Result<LogStage> {
        let c = cstring(name)?;
        let mut stage: petsc_sys::PetscLogStage = -1;
        // SAFETY: PETSc is initialised (`_petsc`); `c` is NUL-terminated and alive for the call;
        // `stage` is written (-1 when no stage has that name).
        unsafe { chk!(PetscLogStageGetId(c.as_ptr(), &mut stage))? };
        if stage < 0 {
            // SAFETY: as above; PETSc copies the name.
            unsafe { chk!(PetscLogStageRegister(c.as_ptr(), &mut stage))? };
        }
        Ok(LogStage(stage))
    }

    /// Runs `f` in this stage (pushed before, popped after, also when `f` returns an error).
    pub fn run<T>(self, f: impl FnOnce() -> T) -> Result<T> {
        // SAFETY: a stage registered by `named`; PETSc keeps a stack of stages.
        unsafe { chk!(PetscLogStagePush(self.0))? };
        let out = f();
        // SAFETY: pops the stage pushed above (the stages `f` pushes, it pops: `run` is their
        // only entry point).
        unsafe { chk!(PetscLogStagePop())? };
        Ok(out)
    }
}
