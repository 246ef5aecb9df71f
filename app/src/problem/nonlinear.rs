//! The nonlinear strategy of a time station (DESIGN.md s.6): PETSc SNES (Newton with the line
//! search the options database names) on the monolithic system; if it fails, Newton with the
//! other line search; if that fails too, pseudo-transient continuation at the same station. And
//! what a failed solve left, for the message of a run that cannot go on.

use super::fields::{lip_fields, node_dofs};
use super::loads::StationLoads;
use super::model::Model;
use super::residual::{Discrete, Shift};
use super::system::System;
use super::P;
use crate::discretization::MeshEntities;
use crate::parallel::Fatal;
use crate::regions::constraints;
use crate::state::{LocalValues, VecSink};
use crate::summary::SolverReport;
use mpi::topology::SimpleCommunicator;
use petsc::{IndexSet, InsertMode, Matrix, Petsc, Snes, Vector};
use porofrac_physics::assembly::{
    assemble_residual, CellSet, Field, InterfaceTerm, TimeLevel, TimeStep,
};
use porofrac_physics::kernels::cohesive::CohesiveHistory;

/// The outcome of one attempt at a time step.
pub struct Attempt {
    /// SNES converged.
    pub converged: bool,
    pub newton: usize,
    pub report: SolverReport,
    /// The owned entries of the unconstrained residual at the solution, when asked for (the
    /// reactions on the momentum rows, the fluid balance of the constrained pressure rows).
    pub unconstrained: Option<Vec<f64>>,
    /// |F| at the first guess, without any pseudo-time term (mixed units, as SNES sees it).
    pub initial_norm: f64,
    /// The owned entries of the residual at the last iterate of a failed solve (as SNES sees
    /// it), when it can be evaluated there.
    pub failed_residual: Option<Vec<f64>>,
}

/// What the crack terms read of the interface elements.
#[derive(Copy, Clone)]
pub struct Faces<'a> {
    /// Cohesive history of the last accepted station, per interface point.
    pub history: &'a [CohesiveHistory],
    /// The time each interface element was split (s): 0 for the starting cracks, t_n for those
    /// split in the step [t_n, t_{n+1}].
    pub exposed: &'a [f64],
    /// The material of each interface element (that of its '+' cell).
    pub material: &'a [usize],
}

/// How [`solve_step`] solves: Newton as the options database says, with full steps, with the
/// other line search, or one pseudo-time step.
#[derive(Copy, Clone)]
pub enum Solve<'a> {
    Newton,
    /// The line search of the two in [`crate::solver::NONLINEAR_NEWTON`]'s fallback pair (critical
    /// point `cp`, backtracking `bt`) that the database does not name: `cp` (the step length
    /// that makes F along the Newton direction orthogonal to it) carries a fresh face past the
    /// peak of its law, where backtracking on |F| stalls; `bt` gets a dry notch through its
    /// breakdown, where `cp` overshoots.
    OtherLineSearch,
    /// Full Newton steps (line search `basic`): see [`ATTEMPTS`].
    FullSteps,
    Pseudo(PseudoStep<'a>),
}

/// One pseudo-time step of [`relax_station`]: `solve_step` then solves
/// F(x) + c |diag J(x_0)| (x - x_ref) = 0, a damped Newton problem at the same time station.
#[derive(Copy, Clone)]
pub struct PseudoStep<'a> {
    /// The previous pseudo-time iterate (also the first guess).
    pub x_ref: &'a Vector,
    /// |diag J| at the start of the continuation (rows as SNES sees them).
    pub diagonal: &'a Vector,
    /// The inverse pseudo-time step c = 1/dtau (-), relative to `diagonal`.
    pub c: f64,
}

/// What every attempt at one time station shares.
#[derive(Copy, Clone)]
pub struct Station<'a, 'm> {
    pub model: &'a Model<'m>,
    /// The state at t_n, in the numbering of the system being solved.
    pub prev: &'a LocalValues,
    pub level: TimeStep,
    /// The station t_{n+1} (s).
    pub t: f64,
    /// The factor on the mass-balance rows ([`Model::p_scale`] of the step's size).
    pub p_scale: f64,
    pub faces: Faces<'a>,
    /// Whether the attempt keeps the unconstrained residual at the solution.
    pub want_unconstrained: bool,
    /// The gravity stage's drained solve: every pressure and temperature DOF held at its value
    /// in the iterate (after the station's conditions), so that only the momentum balance is
    /// solved.
    pub drained: bool,
}

/// Solves `station`: from its `prev` (the state at t_n, in `sys`'s numbering) over its `level`
/// to its time `t` (s), into `sys.x`. Collective. A SNES that does not converge is an [`Attempt`] with
/// `converged = false`; a failing assembly or PETSc is an error.
pub fn solve_step(
    station: &Station<'_, '_>,
    sys: &mut System,
    residual_scale: &mut f64,
    how: Solve<'_>,
) -> Result<Attempt, Fatal> {
    let Station {
        model,
        prev,
        level,
        t,
        p_scale,
        faces,
        ..
    } = *station;
    let dim = model.dim;
    let t_theta = t - (1.0 - level.theta()) * level.dt();
    let System {
        disc,
        ghosts,
        jac,
        pre,
        x,
        solver,
        lips,
        source_dofs,
        source_t_dofs,
        heat_source_dofs,
        ..
    } = sys;
    let (mesh, dofs, rank) = (&disc.mesh, &disc.dofs, disc.rank);
    let owned_cells = disc.owned_cells();
    let cells = MeshEntities::cells(mesh);
    let facets = MeshEntities::facets(mesh);
    let [udofs, pdofs, tdofs] = node_dofs(dofs);
    let mut fe_fields = vec![Field::vector(dim, &udofs), Field::vertex_scalar(&pdofs)];
    if model.heat.is_some() {
        fe_fields.push(Field::vertex_scalar(&tdofs));
    }
    let crack_terms = model
        .cracks
        .map(|c| c.terms(t, faces.history, (faces.exposed, faces.material)));
    let interface_terms: Vec<&dyn InterfaceTerm> =
        crack_terms.as_ref().map(|t| t.list()).unwrap_or_default();
    let loads = StationLoads::new(model, disc, source_t_dofs, (t, t_theta));
    let (mut fixed, mut fixed_values) = constraints(model.case, disc, t);
    x.set_values(&fixed, &fixed_values, InsertMode::Insert)?;
    x.assemble()?;
    if station.drained {
        (fixed, fixed_values) = with_fields_held(x, (fixed, fixed_values), dofs, rank)?;
    }
    let points = model
        .sources
        .points
        .iter()
        .zip(source_dofs.iter())
        .chain(
            model
                .sources
                .heat_points
                .iter()
                .zip(heat_source_dofs.iter()),
        )
        .filter(|(s, _)| disc.cell_part[s.cell] == rank)
        .map(|(s, d)| (s, d.as_slice()))
        .collect();
    let owned = dofs.owned_range(rank);
    let p_rows = dofs.field_owned_range(P, rank);
    loads.with_volume_terms(model, |step_terms, jacobian_terms| {
        let problem = Discrete {
            mesh,
            set: CellSet {
                coords: &mesh.coords,
                topology: &cells,
                cells: &owned_cells,
            },
            fields: &fe_fields,
            facets: &facets,
            lips: lips.set(mesh),
            lip_fields: lip_fields(&fe_fields),
            interface_terms: &interface_terms,
            step_terms,
            jacobian_terms,
            loads: &loads,
            points,
            t_theta,
            ghosts,
            time: TimeLevel::new(prev, level),
            fixed: &fixed,
            fixed_values: &fixed_values,
            row_scale: row_scale(x, p_scale, (owned.start, &p_rows))?,
            owned,
            p_rows,
            p_scale,
            shift: pseudo_shift(&how)?,
            // A Jacobian that depends on the iterate is assembled in every Newton iteration:
            // in COO form. A linear problem's is assembled once per step size (see
            // `Operator`), by MatSetValues, which keeps no more than the matrix.
            coo: !linear(model),
            t,
            rank,
        };
        let fixed_stress = fixed_stress_diagonal(model, &problem, pre.is_some(), x)?;
        let unknowns = Unknowns {
            x,
            jac,
            pre: pre.as_mut(),
        };
        newton(
            &problem,
            (solver, unknowns),
            fixed_stress.as_ref(),
            (station, how),
            residual_scale,
        )
    })
}

/// The constraints `fixed` (owned rows, sorted, with their values) and every owned pressure and
/// temperature row of `x`, held at its value there.
fn with_fields_held(
    x: &Vector,
    fixed: (Vec<usize>, Vec<f64>),
    dofs: &porofrac_mesh::DofMap,
    rank: usize,
) -> Result<(Vec<usize>, Vec<f64>), Fatal> {
    let start = dofs.owned_range(rank).start;
    let values = x.with_array(|a| a.to_vec())?;
    let mut rows: Vec<usize> = fixed.0;
    for field in 1..dofs.fields().len() {
        rows.extend(dofs.field_owned_range(field, rank));
    }
    rows.sort_unstable();
    rows.dedup();
    let held = rows.iter().map(|&r| values[r - start]).collect();
    Ok((rows, held))
}

/// The pseudo-time shift c |diag J| of `how` and its reference iterate, owned entries.
fn pseudo_shift(how: &Solve<'_>) -> Result<Option<Shift>, Fatal> {
    let Solve::Pseudo(ps) = how else {
        return Ok(None);
    };
    let mut d = ps.diagonal.duplicate()?;
    d.copy_from(ps.diagonal)?;
    d.scale(ps.c)?;
    Ok(Some(Shift {
        diagonal: d.with_array(|a| a.to_vec())?,
        x_ref: ps.x_ref.with_array(|a| a.to_vec())?,
        vector: d,
    }))
}

/// The row scaling of the Jacobian: 1, and `p_scale` on this rank's mass-balance rows `p_rows`
/// (global numbers, owned rows from `start`); none when `p_scale` is 1.
fn row_scale(
    like: &Vector,
    p_scale: f64,
    (start, p_rows): (usize, &std::ops::Range<usize>),
) -> Result<Option<Vector>, Fatal> {
    if p_scale == 1.0 {
        return Ok(None);
    }
    let mut l = like.duplicate()?;
    l.set(1.0)?;
    l.with_array_mut(|a| {
        for v in &mut a[p_rows.start - start..p_rows.end - start] {
            *v = p_scale;
        }
    })?;
    Ok(Some(l))
}

/// The fixed-stress diagonal of the preconditioning matrix, if there is one (it depends on dt
/// only): the model's fixed-stress term assembled at the state at t_n, its rows scaled as the
/// Jacobian's ([`Discrete::row_scale`]) and zero on the constrained rows, so that the
/// preconditioning matrix is the finished Jacobian plus this diagonal.
fn fixed_stress_diagonal(
    model: &Model<'_>,
    problem: &Discrete<'_>,
    with_preconditioner: bool,
    like: &Vector,
) -> Result<Option<Vector>, Fatal> {
    if !with_preconditioner {
        return Ok(None);
    }
    let mut d = like.duplicate()?;
    d.zero()?;
    let terms = [model.fixed_stress.as_ref()];
    let prev = problem.time.previous;
    let assembled = assemble_residual(
        &problem.set,
        problem.fields,
        prev,
        Some(problem.time),
        &terms,
        &mut VecSink(&mut d),
    );
    d.assemble()?;
    assembled.map_err(Fatal::runtime)?;
    let scale = match &problem.row_scale {
        Some(l) => Some(l.with_array(|a| a.to_vec())?),
        None => None,
    };
    let start = problem.owned.start;
    d.with_array_mut(|a| {
        if let Some(l) = scale {
            a.iter_mut().zip(l).for_each(|(v, l)| *v *= l);
        }
        for &r in problem.fixed {
            a[r - start] = 0.0;
        }
    })?;
    Ok(Some(d))
}

/// The SNES of a [`System`], created with it (and so rebuilt after a split): the options
/// database is read once, the field splits are registered once, and its KSP and PC live from
/// solve to solve. Each solve lends it the station's residual, Jacobian and matrices
/// ([`petsc::Snes::solve_scoped`]) and sets what differs between attempts: the absolute
/// tolerance, the line search, the iteration limit.
pub struct NonlinearSolver {
    snes: Snes<'static>,
    /// The line search the options database names (`bt` by default).
    line_search: String,
    /// The Newton iteration limit of the options database.
    max_its: usize,
    /// Whether `-snes_atol` is in the database (then it wins over the load-scaled one).
    user_atol: bool,
    /// The step whose Jacobian SNES keeps, for a problem whose Jacobian does not depend on the
    /// iterate ([`Operator::of`]).
    kept: Option<Operator>,
}

/// What the Jacobian of a linear problem (no cracks, no heat: every term is linear in the
/// unknowns) depends on besides the mesh and the materials: the step dt (s) and theta, the
/// scale of the mass-balance rows and whether pressure and temperature are held (the gravity
/// stage). The constrained rows are those of the conditions' groups at every station. While it
/// stays the same, SNES keeps the Jacobian, the preconditioning matrix and the PC built from
/// them (the LU factors, the AMG hierarchy and the field splits): a step costs its residuals
/// and the triangular solves or Krylov iterations.
#[derive(Copy, Clone, PartialEq)]
struct Operator {
    dt: f64,
    theta: f64,
    p_scale: f64,
    drained: bool,
}

/// Whether every term of `model` is linear in the unknowns (no cracks, no heat): its Jacobian
/// does not depend on the iterate.
fn linear(model: &Model<'_>) -> bool {
    model.cracks.is_none() && model.heat.is_none()
}

impl Operator {
    /// The operator of `station` solved as `how`, if its Jacobian does not depend on the iterate.
    fn of(station: &Station<'_, '_>, how: &Solve<'_>) -> Option<Operator> {
        let model = station.model;
        (linear(model) && matches!(how, Solve::Newton)).then_some(Operator {
            dt: station.level.dt(),
            theta: station.level.theta(),
            p_scale: station.p_scale,
            drained: station.drained,
        })
    }
}

impl NonlinearSolver {
    /// The solver of a system whose rows split into the fields `splits` (name, rows), for
    /// PCFIELDSPLIT. Collective.
    pub fn new(petsc: &Petsc, splits: &[(&str, &IndexSet)]) -> Result<Self, Fatal> {
        let mut snes = Snes::new(petsc)?;
        snes.set_from_options()?;
        {
            let mut ksp = snes.ksp()?;
            for (name, is) in splits {
                ksp.set_fieldsplit_is(name, is)?;
            }
        }
        Ok(NonlinearSolver {
            line_search: snes.line_search_type()?,
            max_its: snes.max_iterations()?,
            user_atol: petsc::options::has_name("-snes_atol")?,
            kept: None,
            snes,
        })
    }

    /// Lets SNES keep the Jacobian it holds if it is that of `operator` (computed once more
    /// otherwise, then kept); a problem without one computes it in every Newton iteration.
    /// Every input is the same on every rank, so every rank decides alike. Collective.
    fn reuse(&mut self, operator: Option<Operator>) -> Result<(), Fatal> {
        let keep = operator.is_some() && operator == self.kept;
        if !keep && (operator.is_some() || self.kept.is_some()) {
            // -2: computed at the next Newton iteration, then kept; 1: in every iteration
            self.snes
                .set_lag_jacobian(if operator.is_some() { -2 } else { 1 })?;
            self.kept = operator;
        }
        // The PC too: the diagonal scaling of the fieldsplit preset changes the kept operator's
        // values in place (and back) in every solve.
        self.snes.ksp()?.set_reuse_preconditioner(keep)?;
        Ok(())
    }
}

/// What SNES solves for and with: the iterate, the Jacobian and the preconditioning matrix if
/// any.
struct Unknowns<'s> {
    x: &'s mut Vector,
    jac: &'s mut Matrix,
    pre: Option<&'s mut Matrix>,
}

/// One SNES solve of `problem` into `unknowns.x` with `solver`, as `how` says. Newton stops
/// once |F| falls below 1e-12 of the largest initial residual seen (`residual_scale`, the scale
/// of the loads): the momentum and mass rows carry different units, and once the load is on,
/// the initial residual of a step is many orders below it, while the round-off floor of the
/// momentum rows grows with the internal forces (about 1e-13 of the load scale). Collective.
fn newton(
    problem: &Discrete<'_>,
    (solver, unknowns): (&mut NonlinearSolver, Unknowns<'_>),
    fixed_stress: Option<&Vector>,
    (station, how): (&Station<'_, '_>, Solve<'_>),
    residual_scale: &mut f64,
) -> Result<Attempt, Fatal> {
    let Unknowns { x, jac, pre } = unknowns;
    let residual = |xk: &Vector, f: &mut Vector| problem.residual(xk, f);
    // The preconditioning matrix is the Jacobian's values plus the fixed-stress diagonal:
    // assembled the first time (that gives it the Jacobian's pattern), copied after.
    let jacobian = |xk: &Vector, a: &mut Matrix, p: Option<&mut Matrix>| {
        problem.matrix(xk, a)?;
        let (Some(p), Some(d)) = (p, fixed_stress) else {
            return Ok(());
        };
        match p.is_assembled().map_err(|e| e.to_string())? {
            true => p.copy_values_from(a).map_err(|e| e.to_string())?,
            false => problem.matrix(xk, p)?,
        }
        p.add_to_diagonal(d).map_err(|e| e.to_string())
    };
    let mut f0 = x.duplicate()?;
    residual(x, &mut f0).map_err(Fatal::runtime)?;
    let initial_norm = f0.norm2()?;
    *residual_scale = residual_scale.max(initial_norm);
    let atol = 1e-12 * *residual_scale;
    solver.reuse(Operator::of(station, &how))?;
    let line_search = match how {
        // the one of the fallback pair that the database does not name
        Solve::OtherLineSearch if solver.line_search == "cp" => "bt",
        Solve::OtherLineSearch => "cp",
        Solve::FullSteps => "basic",
        _ => solver.line_search.as_str(),
    };
    let max_its = match how {
        // A pseudo-time step is one damped Newton step (Kelley & Keyes 1998).
        Solve::Pseudo(_) => 1,
        _ => solver.max_its,
    };
    let snes = &mut solver.snes;
    snes.set_tolerances(
        (!solver.user_atol).then_some(atol),
        None,
        None,
        Some(max_its),
        None,
    )?;
    snes.set_line_search_type(line_search)?;
    let t = station.t;
    snes.solve_scoped(x, (jac, pre), residual, jacobian)
        .map_err(|e| Fatal::runtime(format!("t = {t:.6e} s: {e}")))?;
    let ksp = snes.ksp()?;
    let mut report = SolverReport {
        ksp_type: ksp.ksp_type()?,
        pc_type: ksp.pc_type()?,
        iterations: snes.linear_iterations()?,
        residual_norm: snes.function_norm()?,
        converged_reason: snes.converged_reason()?,
        reason: snes.reason_name()?,
    };
    let newton = snes.iterations()?;
    x.ghost_update()?;
    // Not `converged_reason > 0`: PETSc's `cp` line search can report a solve that never left a
    // large |F| as converged (ci/bench-fracture at 40k DOFs: CONVERGED_FNORM_ABS at |F| = 1.1e8,
    // the Newton step of the closed notch's near-singular Jacobian; see `Snes::solved`).
    let converged = snes.solved()?;
    if report.converged_reason > 0 && !converged {
        report.reason = format!(
            "{} at |F| = {:e}: not a solution",
            report.reason, report.residual_norm
        );
    }
    let unconstrained = if station.want_unconstrained && converged {
        problem.unconstrained(x, &mut f0).map_err(Fatal::runtime)?;
        Some(f0.with_array(|a| a.to_vec())?)
    } else {
        None
    };
    let failed_residual = match converged {
        false => residual(x, &mut f0)
            .ok()
            .and_then(|()| f0.with_array(|a| a.to_vec()).ok()),
        true => None,
    };
    Ok(Attempt {
        converged,
        newton,
        report,
        unconstrained,
        initial_norm,
        failed_residual,
    })
}

/// Pseudo-transient continuation (Kelley & Keyes 1998, "Psi-tc") of a station whose Newton
/// solve failed, at the same t and dt: from `start`, pseudo-time steps solve
/// F(x) + c |diag J| (x - x_k) = 0 by one damped Newton step each. The damped dynamics carries a
/// freshly split face past the peak of its law, where the line search of plain Newton stalls,
/// and it ends at an equilibrium of the same station: a crack event does not cut dt. At most
/// `[solver] relaxation_steps` pseudo-time steps (default 200).
///
/// |diag J| is taken from the Jacobian the failed solve left in `sys.jac`. c starts at 0.1 and
/// follows the residual |F(x_k)|: it falls with it (by at least half when |F| falls by more than
/// 1 %, by the ratio when it falls faster, so the last steps are Newton's) and grows fourfold
/// (up to 1) when |F| stagnates or rises; a pseudo-step whose Newton step fails is retried with
/// c ten times larger. Measured on cases/stepwise (a brittle law, G_f = 10 J/m^2, dt = 0.05 s),
/// where it is the last resort after both line searches ([`solve_station`]): 6 re-solves in
/// 1 s need it, 100 to 300 Newton iterations for their station; before it, each advance cost
/// about four halvings of dt. Returns the final plain Newton attempt (converged or not) and
/// the Newton and Krylov iterations spent, that attempt's included. Collective.
pub fn relax_station(
    station: &Station<'_, '_>,
    sys: &mut System,
    residual_scale: &mut f64,
    start: &Vector,
) -> Result<(Attempt, usize, usize), Fatal> {
    let mut diagonal = sys.x.duplicate()?;
    sys.jac.diagonal(&mut diagonal)?;
    diagonal.with_array_mut(|a| {
        for v in a {
            *v = if v.is_finite() && *v != 0.0 {
                v.abs()
            } else {
                1.0
            };
        }
    })?;
    let mut x_ref = start.duplicate()?;
    x_ref.copy_from(start)?;
    sys.x.copy_from(start)?;
    sys.x.ghost_update()?;
    let (mut c, mut f_last) = (0.1f64, f64::NAN);
    let (mut newton, mut krylov) = (0usize, 0usize);
    for _ in 0..station.model.case.solver.relaxation_steps {
        let step = PseudoStep {
            x_ref: &x_ref,
            diagonal: &diagonal,
            c,
        };
        let pseudo = Station {
            want_unconstrained: false,
            ..*station
        };
        let attempt = solve_step(&pseudo, sys, residual_scale, Solve::Pseudo(step))?;
        newton += attempt.newton;
        krylov += attempt.report.iterations;
        // |F(x_ref)|: the pseudo-time term vanishes there.
        let f_ref = attempt.initial_norm;
        if f_ref <= 1e-12 * *residual_scale {
            break;
        }
        if attempt.converged || attempt.report.reason == "DIVERGED_MAX_IT" {
            if f_last.is_finite() {
                let r = f_ref / f_last;
                c = if r < 0.99 {
                    c * r.min(0.5)
                } else {
                    (4.0 * c).min(1.0)
                };
            }
            f_last = f_ref;
            x_ref.copy_from(&sys.x)?;
        } else {
            c *= 10.0;
            if c > 1e8 {
                break;
            }
            sys.x.copy_from(&x_ref)?;
            sys.x.ghost_update()?;
        }
    }
    sys.x.copy_from(&x_ref)?;
    sys.x.ghost_update()?;
    let attempt = solve_step(station, sys, residual_scale, Solve::Newton)?;
    newton += attempt.newton;
    krylov += attempt.report.iterations;
    Ok((attempt, newton, krylov))
}

/// The attempts at a station of a run with cracks, each from the same first guess, before the
/// pseudo-time relaxation: Newton with the database's line search, then with full steps, then
/// with the other line search. Full steps come second: a freshly split face or a notch filling
/// with fluid makes the full Newton step raise |F| by orders of magnitude on its way to the
/// solution, where a line search on |F| shrinks the step to 1e-4 and stalls (ci/bench-fracture,
/// 6k DOFs: the first station's re-solve converged in 10 full steps, after backtracking gave
/// up in 20 and `cp` in 50 and 110 pseudo-time steps relaxed it).
const ATTEMPTS: [Solve<'static>; 3] = [Solve::Newton, Solve::FullSteps, Solve::OtherLineSearch];

/// Solves a station of a run with cracks: the [`ATTEMPTS`] in turn until one converges; if none
/// does, the station relaxed in pseudo-time ([`relax_station`]). Returns the last attempt and the
/// Newton and Krylov iterations of all of them. Without cracks (a linear problem), Newton
/// alone. Collective.
pub fn solve_station(
    station: &Station<'_, '_>,
    sys: &mut System,
    residual_scale: &mut f64,
    say: impl Fn(&str),
) -> Result<(Attempt, usize, usize), Fatal> {
    let mut start = sys.x.duplicate()?;
    start.copy_from(&sys.x)?;
    let (mut newton, mut krylov) = (0, 0);
    let attempts = match station.model.cracks {
        Some(_) => &ATTEMPTS[..],
        None => &ATTEMPTS[..1],
    };
    let mut last = None;
    for (i, &how) in attempts.iter().enumerate() {
        if matches!(how, Solve::FullSteps) && sys.solver.line_search == "basic" {
            continue; // the first attempt took full steps already
        }
        if i > 0 {
            sys.x.copy_from(&start)?;
            sys.x.ghost_update()?;
        }
        let attempt = solve_step(station, sys, residual_scale, how)?;
        (newton, krylov) = (newton + attempt.newton, krylov + attempt.report.iterations);
        if attempt.converged {
            return Ok((attempt, newton, krylov));
        }
        last = Some(attempt);
    }
    let last = last.expect("at least one attempt");
    if station.model.cracks.is_none() {
        return Ok((last, newton, krylov));
    }
    say(&format!(
        "porofrac: t = {:.6e} s: Newton failed ({}, with every line search), relaxing the station in pseudo-time",
        station.t, last.report.reason
    ));
    let (attempt, n, k) = relax_station(station, sys, residual_scale, &start)?;
    Ok((attempt, newton + n, krylov + k))
}

/// What Newton's failed `attempt` left: its reason, iterations and |F|, and where the residual
/// of the last iterate is largest (NaN counts as largest): the field and the node's place.
/// Collective.
pub fn newton_failure(world: &SimpleCommunicator, sys: &System, attempt: &Attempt) -> String {
    let outcome = format!(
        "Newton did not converge ({}) after {} iterations, |F| = {:.3e}",
        attempt.report.reason, attempt.newton, attempt.report.residual_norm
    );
    let (dofs, mesh, rank) = (&sys.disc.dofs, &sys.disc.mesh, sys.disc.rank);
    let start = dofs.owned_range(rank).start;
    // (|F|, field, x, y, z, F) of this rank's largest entry
    let mut mine = [-1.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    if let Some(f) = &attempt.failed_residual {
        for &n in dofs.owned_nodes(rank) {
            for (fi, field) in dofs.fields().iter().enumerate() {
                for c in 0..field.ncomp {
                    // a lip copy's pressure is its parent's, which another rank may own
                    let Some(v) = dofs
                        .dof(fi, n, c)
                        .and_then(|d| f.get(d.checked_sub(start)?))
                    else {
                        continue;
                    };
                    let v = *v;
                    let size = if v.is_nan() { f64::INFINITY } else { v.abs() };
                    if size > mine[0] {
                        let x = mesh.coords[n];
                        mine = [size, fi as f64, x[0], x[1], x[2], v];
                    }
                }
            }
        }
    }
    let all = crate::parallel::all_gather_f64(world, &mine);
    let worst = all.chunks_exact(6).fold(mine, |w, r| {
        if r[0] > w[0] {
            [r[0], r[1], r[2], r[3], r[4], r[5]]
        } else {
            w
        }
    });
    if worst[0] < 0.0 {
        return outcome;
    }
    let field = &dofs.fields()[worst[1] as usize].name;
    format!(
        "{outcome}; the largest residual, {:.3e}, is in the {field} balance at ({:.4e}, {:.4e}, {:.4e}) m",
        worst[5], worst[2], worst[3], worst[4]
    )
}
