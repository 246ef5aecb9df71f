//! Linear solver set-up: presets, and the options flow
//! built-in defaults < case.toml `[solver.petsc]` < command line (DESIGN.md s.6).

use crate::parallel::Fatal;
use crate::summary::SolverReport;
use petsc::{options, Ksp, Matrix, Petsc, Vector};

/// PETSc options of a preset, without the leading dash.
pub fn preset_options(preset: &str) -> &'static [(&'static str, &'static str)] {
    match preset {
        // MUMPS LU: small problems and tests.
        "direct" => &[
            ("ksp_type", "preonly"),
            ("pc_type", "lu"),
            ("pc_factor_mat_solver_type", "mumps"),
        ],
        // CG + smoothed-aggregation GAMG; the rigid-body near-null space is attached to the matrix.
        // The relative tolerance applies to the true (unpreconditioned) residual.
        _ => &[
            ("ksp_type", "cg"),
            ("pc_type", "gamg"),
            ("ksp_norm_type", "unpreconditioned"),
            ("ksp_rtol", "1e-8"),
            ("ksp_max_it", "1000"),
        ],
    }
}

/// Puts the preset and the case's `[solver.petsc]` options (names with the leading dash) into
/// PETSc's database, except those given on the command line (already in the database from
/// PetscInitialize), which win.
pub fn apply_options(preset: &str, case_options: &[(String, Option<String>)]) -> petsc::Result<()> {
    let mut merged: Vec<(String, Option<String>)> = preset_options(preset)
        .iter()
        .map(|(k, v)| (format!("-{k}"), Some(v.to_string())))
        .collect();
    for (k, v) in case_options {
        match merged.iter_mut().find(|(mk, _)| mk == k) {
            Some(entry) => entry.1 = v.clone(),
            None => merged.push((k.clone(), v.clone())),
        }
    }
    for (name, value) in merged {
        if !options::has_name(&name)? {
            options::set_value(&name, value.as_deref())?;
        }
    }
    Ok(())
}

/// A KSP configured from PETSc's options database (see [`apply_options`]) for one operator.
pub struct LinearSolver {
    ksp: Ksp,
}

impl LinearSolver {
    /// KSP on `a` with its options applied and its preconditioner set up. Collective.
    pub fn new(petsc: &Petsc, a: &Matrix) -> petsc::Result<Self> {
        let mut ksp = Ksp::new(petsc)?;
        ksp.set_operators(a)?;
        ksp.set_from_options()?;
        ksp.set_up()?;
        Ok(LinearSolver { ksp })
    }

    /// Solves A x = b; a solve that does not converge is an error naming the reason. Collective.
    pub fn solve(&mut self, b: &Vector) -> Result<(Vector, SolverReport), Fatal> {
        let mut x = b.duplicate()?;
        let ksp = &mut self.ksp;
        ksp.solve(b, &mut x)?;
        let report = SolverReport {
            ksp_type: ksp.ksp_type()?,
            pc_type: ksp.pc_type()?,
            iterations: ksp.iterations()?,
            residual_norm: ksp.residual_norm()?,
            converged_reason: ksp.converged_reason()?,
            reason: ksp.reason_name()?,
        };
        if report.converged_reason < 0 {
            return Err(Fatal::runtime(format!(
                "the linear solver ({} + {}) did not converge: {} after {} iterations, residual {:.3e}",
                report.ksp_type, report.pc_type, report.reason, report.iterations, report.residual_norm
            )));
        }
        Ok((x, report))
    }
}
