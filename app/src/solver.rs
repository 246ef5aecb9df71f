//! Linear solver set-up: presets, and the options flow
//! built-in defaults < case.toml `[solver.petsc]` < command line (DESIGN.md s.6).

use crate::parallel::Fatal;
use crate::summary::SolverReport;
use petsc::{options, Ksp, Matrix, Petsc, Vector};

/// PETSc options of a preset, without the leading dash, for a system with the temperature field
/// (`heat`) or without: with heat, the `fieldsplit` preset's Schur factorisation of (u, p) becomes
/// a block Gauss-Seidel sweep over the three fields ([`THERMAL_FIELDSPLIT`]).
pub fn preset_options_for(preset: &str, heat: bool) -> Vec<(&'static str, &'static str)> {
    let mut options = preset_options(preset).to_vec();
    if heat && preset == "fieldsplit" {
        for &(k, v) in THERMAL_FIELDSPLIT {
            match options.iter_mut().find(|(ok, _)| *ok == k) {
                Some(entry) => entry.1 = v,
                None => options.push((k, v)),
            }
        }
        options.retain(|(k, _)| !k.starts_with("pc_fieldsplit_schur"));
    }
    options
}

/// The `fieldsplit` preset on the three fields (u, p, T) of a thermo-poroelastic system
/// (DESIGN.md s.6): PCFIELDSPLIT's Schur factorisation takes two splits only, so the splits are
/// swept multiplicatively, u then p then T (block Gauss-Seidel), each diagonal block taken from
/// the preconditioning matrix: A_uu (CG + GAMG to a relative 1e-1, as for Biot), A_pp plus the
/// lumped fixed-stress term (one GAMG V-cycle: this block-triangular sweep with the stabilised
/// p block is the fixed-stress split used as a preconditioner), and A_TT (one GAMG V-cycle; the
/// energy balance is a diffusion-advection operator, SUPG-stabilised).
pub const THERMAL_FIELDSPLIT: &[(&str, &str)] = &[
    ("pc_fieldsplit_type", "multiplicative"),
    ("fieldsplit_T_ksp_type", "preonly"),
    ("fieldsplit_T_pc_type", "gamg"),
];

/// PETSc options of a preset, without the leading dash.
pub fn preset_options(preset: &str) -> &'static [(&'static str, &'static str)] {
    match preset {
        // MUMPS LU: small problems and tests.
        "direct" => &[
            ("ksp_type", "preonly"),
            ("pc_type", "lu"),
            ("pc_factor_mat_solver_type", "mumps"),
        ],
        // Coupled u-p systems (Biot): FGMRES on an upper-triangular Schur-complement
        // factorisation whose Schur preconditioner is the p-p block of a separate preconditioning
        // matrix: A_pp plus the lumped fixed-stress term b^2/(K_dr dt) (assembled by the Biot
        // driver, see `schur_from_preconditioning_matrix`), spectrally equivalent to the Schur
        // complement from the undrained to the drained limit and under refinement. The u block is
        // solved inexactly by CG preconditioned with smoothed-aggregation GAMG (rigid-body
        // near-null space and block size dim, composed on its index set) to a relative 1e-1, so
        // the outer iterations do not grow with the mesh as one V-cycle's do (FGMRES admits the
        // variable inner solve); the p block by one GAMG V-cycle on that matrix, not on the Schur
        // operator (pc_use_amat false: smoothing with S would cost an inner u solve per sweep).
        // The system is symmetrically scaled by its diagonal first: momentum and mass rows differ
        // by some 15 orders of magnitude in SI units, and unscaled, once the undrained step is
        // done, the 2-norm of the momentum rows hides the mass residual and the Krylov method
        // stalls; scaled, the tolerance must be tight (1e-14 of the scaled right-hand side) for
        // the momentum rows to meet Newton's test in one step. Measured on the 3D box of
        // ci/bench-biot (2 ranks): 40 / 34 / 34 iterations in the undrained step at 51k / 405k /
        // 1.46M DOFs, 30 / 37 / 42 in a drained step.
        "fieldsplit" => &[
            ("ksp_type", "fgmres"),
            ("ksp_rtol", "1e-14"),
            ("ksp_max_it", "500"),
            ("ksp_diagonal_scale", "true"),
            ("ksp_diagonal_scale_fix", "true"),
            ("pc_type", "fieldsplit"),
            ("pc_fieldsplit_type", "schur"),
            ("pc_fieldsplit_schur_fact_type", "upper"),
            ("pc_fieldsplit_schur_precondition", "a11"),
            ("fieldsplit_u_ksp_type", "cg"),
            ("fieldsplit_u_ksp_rtol", "1e-1"),
            ("fieldsplit_u_pc_type", "gamg"),
            ("fieldsplit_p_ksp_type", "preonly"),
            ("fieldsplit_p_pc_type", "gamg"),
            ("fieldsplit_p_pc_use_amat", "false"),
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

/// Whether the options database asks for a field split that reads the p-p block of the
/// preconditioning matrix: a Schur-complement split whose Schur preconditioner is that block
/// (`-pc_fieldsplit_schur_precondition a11`, as the `fieldsplit` preset does), or a
/// block-relaxation split (additive, multiplicative: [`THERMAL_FIELDSPLIT`]), whose diagonal
/// blocks come from it. The Biot driver then assembles a preconditioning matrix apart from the
/// Jacobian, with the fixed-stress term in that block
/// ([`porofrac_physics::terms::FixedStress`]).
pub fn schur_from_preconditioning_matrix() -> petsc::Result<bool> {
    let is = |name: &str, value: &str| -> petsc::Result<bool> {
        Ok(options::get_string(name)?.as_deref() == Some(value))
    };
    let relaxation = is("-pc_fieldsplit_type", "multiplicative")?
        || is("-pc_fieldsplit_type", "additive")?
        || is("-pc_fieldsplit_type", "symmetric_multiplicative")?;
    Ok(is("-pc_type", "fieldsplit")?
        && (relaxation
            || is("-pc_fieldsplit_type", "schur")?
                && is("-pc_fieldsplit_schur_precondition", "a11")?))
}

/// Newton for time-dependent problems that are linear (Biot without cracks) or nearly so (the
/// heat advected by the Darcy flux): one full Newton step solves them, so no line search; and
/// always at least that one step. The absolute test on |F| (1e-12 of the largest initial
/// residual, see the Biot driver) mixes the units of the rows: once a step change of temperature
/// has set that scale (its energy rows are of order C dT h^2 / dt, W per node), the first residual
/// of a later step, whose fluid-mass rows are volume rates of order 1e-8 m^3/s, may pass it, and
/// SNES would keep the state of t_n: a heated bar's pore pressure then froze at 0.3 MPa instead of
/// draining to 0.05 Pa (cases/thermoelastic-bar).
pub const LINEAR_NEWTON: &[(&str, &str)] = &[
    ("snes_type", "newtonls"),
    ("snes_linesearch_type", "basic"),
    ("snes_force_iteration", "true"),
];

/// SNES defaults of a nonlinear model (cohesive cracks with contact): Newton with a backtracking
/// line search (the Biot driver retries a failed station with full steps, then with the
/// critical-point line search, then in pseudo-time), no divergence test on the residual growth
/// (the first iterate after a split or a fresh injection can raise |F| by many orders before
/// Newton settles), and no cap on the step's
/// 2-norm: the line search's default `maxstep` of 1e8 would shrink every step whose pressure part
/// (Pa) is large, which a fresh injection's first steps always are (1e9 and more), and Newton
/// would creep at lambda ~ 0.01. Not `cp` first: it is quicker after splits (cases/stepwise's
/// first 0.3 s: 109 Newton iterations against 229), but from a dry notch it can overshoot into
/// another equilibrium (the fixed notch of tests/tests/carter_leakoff.rs then splits 17 times).
pub const NONLINEAR_NEWTON: &[(&str, &str)] = &[
    ("snes_type", "newtonls"),
    ("snes_linesearch_type", "bt"),
    ("snes_linesearch_maxstep", "1e300"),
    ("snes_divergence_tolerance", "-1"),
    ("snes_max_it", "50"),
];

/// Puts the model's defaults, the preset and the case's `[solver.petsc]` options (names with the
/// leading dash) into PETSc's database, in that order of precedence, except those given on the
/// command line (already in the database from PetscInitialize), which win.
pub fn apply_options(
    model_defaults: &[(&str, &str)],
    preset: &[(&str, &str)],
    case_options: &[(String, Option<String>)],
) -> petsc::Result<()> {
    let defaults = model_defaults
        .iter()
        .chain(preset)
        .map(|(k, v)| (format!("-{k}"), Some(v.to_string())));
    let mut merged: Vec<(String, Option<String>)> = Vec::new();
    for (k, v) in defaults.chain(case_options.iter().cloned()) {
        match merged.iter_mut().find(|(mk, _)| *mk == k) {
            Some(entry) => entry.1 = v,
            None => merged.push((k, v)),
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
