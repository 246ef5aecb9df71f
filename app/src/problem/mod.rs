//! The time-dependent (Biot) driver: Taylor-Hood u (P2) - p (P1) (and T, P1, with heat), theta
//! time stepping, one PETSc SNES solve per station; with `[fracture]`, cohesive cracks filled by
//! the pore fluid that grow by the Rankine criterion, several elements per step if need be.
//!
//! [`run`] sets the run up and then calls its phases in a loop (DESIGN.md s.9): the next step
//! ([`stepper`]), the station's solve ([`nonlinear`], on the [`system`] of the [`model`]'s terms
//! and the station's [`loads`]), crack growth and the re-solve of the same station
//! ([`crate::fracture`]), acceptance and the [`observers`] (history.csv columns, [`balance`]s,
//! field [`output`]), and checkpoints ([`restart`]).

mod balance;
mod crack_columns;
mod equilibrium;
mod fields;
mod loads;
mod model;
mod nonlinear;
mod observers;
mod output;
mod residual;
mod restart;
mod sources;
mod stepper;
mod system;

pub use model::describe_materials;

use crate::checkpoint::{self, Signals};
use crate::config::{Case, CheckpointEvery, Equilibrium, Time};
use crate::fracture::{self, CrackModel, CrackState, GrowthCriterion, Splits};
use crate::history::History;
use crate::parallel::{agree, Fatal};
use crate::progress::Progress;
use crate::results::Results;
use crate::solver;
use crate::state::LocalValues;
use crate::summary::{MeshReport, Report, SolverReport};
use crate::timestep::Controller;
use balance::{EnergyBalance, MassBalance};
use crack_columns::CrackColumns;
use model::{Materials, Model};
use mpi::topology::SimpleCommunicator;
use mpi::traits::*;
use nonlinear::{newton_failure, solve_station, Attempt, Faces, Station};
use observers::{
    Accepted, DtReason, Observer, Observers, ProbeColumns, ReservoirLevel, StepColumns,
};
use output::FieldOutput;
use petsc::{InsertMode, LogStage, Petsc, Vector};
use porofrac_mesh::Mesh;
use porofrac_physics::assembly::TimeStep;
use restart::{Bookkeeping, Checkpoint, Identity, Resumed};
use sources::Sources;
use std::path::{Path, PathBuf};
use std::time::Instant;
use stepper::{FieldExtremes, Stalled, Step};

/// Field indices in the DOF map (T only with `[physics] heat = true`).
const U: usize = 0;
const P: usize = 1;
const T: usize = 2;

/// Solves the case's Biot problem over `[time]` and writes the time series. Collective.
///
/// With `[fracture]`, each time station is solved, the crack tips are checked against the
/// Rankine criterion, violating tips are split and the same station is solved again from the
/// state at t_n on the new mesh, until no tip violates it (DESIGN.md s.3): a crack may advance
/// several elements within one step, and crack events never change the time step. A station
/// whose Newton solve fails is solved again at the same t with full Newton steps, then with the
/// other line search, then in pseudo-time ([`solve_station`]); only if that fails too is dt cut.
///
/// With `restart`, the run continues from that checkpoint (see [`crate::checkpoint`]). A
/// SIGINT or SIGTERM caught by `signals` ends the run after the current step with a checkpoint:
/// then the result is `None`.
pub fn run(
    world: &SimpleCommunicator,
    petsc: &Petsc,
    case: &Case,
    mut mesh: Mesh,
    out_dir: &Path,
    quiet: bool,
    (restart, signals): (Option<&Path>, &Signals),
) -> Result<Option<Report>, Fatal> {
    let start = Instant::now();
    let time = case.time.as_ref().expect("model biot has [time]");
    agree(world, fracture::insert_cracks(case, &mut mesh))?;
    let (dim, h_min, nranks) = (mesh.dim, mesh.stats().min_edge, world.size() as usize);
    let cell_part = agree(
        world,
        porofrac_mesh::partition_cells(&mesh, nranks).map_err(Fatal::input),
    )?;
    let say = |line: &str| {
        if world.rank() == 0 && !quiet {
            println!("{line}");
        }
    };
    let materials = Materials::new(world, case, &mesh)?;
    for text in agree(world, describe_materials(case).map_err(Fatal::input))? {
        say(&format!("porofrac: {text}"));
    }
    let cracks = crack_model(world, case, &mesh, &materials, h_min)?;
    if let Some(note) = cracks.as_ref().and_then(|c| c.note.as_ref()) {
        say(&format!("porofrac: note: {note}"));
    }
    let sources = Sources::place(world, case, &mesh, cracks.is_some())?;
    let model = Model::new(case, (dim, h_min), &materials, &sources, cracks.as_ref());
    solver::apply_options(
        match cracks {
            Some(_) => solver::NONLINEAR_NEWTON,
            None => solver::LINEAR_NEWTON,
        },
        &solver::preset_options_for(case.solver.preset.as_str(), case.physics.heat),
        &case.petsc_options(),
    )?;
    let with_preconditioner = solver::schur_from_preconditioning_matrix()?;
    let case_hash = agree(world, checkpoint::case_hash(&case.path, &case.mesh.file))?;
    let id = Identity {
        case_hash: &case_hash,
        ranks: nranks,
    };
    // A restart: the checkpoint's splits made again, in order (the same numbering as before).
    let resumed = match restart {
        Some(path) => Some(Resumed::open((world, petsc), &id, path)?),
        None => None,
    };
    for batch in resumed.iter().flat_map(|r| &r.book.growth.splits) {
        agree(world, mesh.split_facets(batch).map_err(Fatal::runtime))?;
    }
    let parts = (mesh, cell_part);
    let sys = system::System::new(world, petsc, case, parts, &sources, with_preconditioner)?;
    let resumed = resumed.zip(restart);
    let mut run = Run::new((world, petsc), &model, sys, (out_dir, quiet), resumed)?;
    let nsteps = (time.t_end / time.dt - 1e-9).ceil() as usize;
    let mut progress = Progress::new(
        world.rank() as usize,
        quiet,
        time.adapt.is_none().then_some(nsteps),
        (run.book.newton_total, run.book.krylov_total),
    );
    while run.book.t < time.t_end * (1.0 - 1e-12) {
        let t_before = run.book.t;
        if let Some(why) = run.step()? {
            progress.finish();
            return Err(run.stalled(&id, why)?);
        }
        let t = run.book.t;
        let is_output = stepper::is_output(time, run.book.step, t);
        if is_output {
            run.write_fields()?;
        }
        let book = &run.book;
        progress.step(
            book.step,
            t,
            t - t_before,
            book.newton_total,
            book.krylov_total,
            is_output,
        );
        if run.checkpoint_if_due(&id, signals)? {
            progress.finish();
            run.output.results.close()?;
            return Ok(None);
        }
    }
    progress.finish();
    run.finish(start).map(Some)
}

/// The crack model of a case with `[fracture]`: the cohesive law and the channel's fluid of
/// each material, taken by each face from its '+' cell. Collective.
fn crack_model(
    world: &SimpleCommunicator,
    case: &Case,
    mesh: &Mesh,
    materials: &Materials,
    h_min: f64,
) -> Result<Option<CrackModel>, Fatal> {
    let of_cell = materials.material_of.clone();
    // the mouth history.csv reads must be a vertex on a crack or a crack path
    if let Some((x, loc)) = case.fracture.as_ref().and_then(|f| f.mouth.as_ref()) {
        let why = (
            "[fracture] mouth",
            "the crack's mouth is where a crack meets the boundary",
        );
        agree(world, fracture::check_on_crack(case, mesh, (loc, x), why))?;
    }
    agree(
        world,
        CrackModel::new(case, mesh, (&materials.bulk(), of_cell), h_min),
    )
}

/// Newton and Krylov iterations of a (sub-)step's station, re-solves included; and the splits
/// and re-solves since the last accepted (sub-)step: a split made in an attempt that then failed
/// stays (the crack exists), and counts for the step that passes.
#[derive(Default)]
struct Counts {
    newton: usize,
    krylov: usize,
    splits: usize,
    resolves: usize,
}

/// The crack's history and split times as the crack terms read them (empty without).
fn faces_of(crack: &Option<(CrackState, Box<dyn GrowthCriterion>)>) -> Faces<'_> {
    match crack {
        Some((c, _)) => Faces {
            history: &c.history,
            exposed: &c.exposed,
            material: &c.material,
        },
        None => Faces {
            history: &[],
            exposed: &[],
            material: &[],
        },
    }
}

/// The initial state of a fresh start: u = 0, p and T from `[initial]`. Collective.
fn initial_state(sys: &mut system::System, model: &Model<'_>) -> Result<(), Fatal> {
    let case = model.case;
    let (dofs, mesh, rank) = (&sys.disc.dofs, &sys.disc.mesh, sys.disc.rank);
    let vertices: Vec<usize> = dofs
        .owned_nodes(rank)
        .iter()
        .copied()
        .filter(|&n| mesh.parent(n) == n)
        .collect();
    let (p_rows, p_vals): (Vec<usize>, Vec<f64>) = vertices
        .iter()
        .filter_map(|&n| {
            dofs.dof(P, n, 0)
                .map(|d| (d, case.initial.pore_pressure_at(mesh.coords[n])))
        })
        .unzip();
    let x = &mut sys.x;
    x.set_values(&p_rows, &p_vals, InsertMode::Insert)?;
    if let Some(hm) = &model.heat {
        let t_rows: Vec<usize> = vertices.iter().filter_map(|&n| dofs.dof(T, n, 0)).collect();
        x.set_values(&t_rows, &vec![hm.t0; t_rows.len()], InsertMode::Insert)?;
    }
    x.assemble()?;
    x.ghost_update()?;
    Ok(())
}

/// The observers of a run of `model` on `mesh` with `tips` crack tips, in column order.
fn observers_of(model: &Model<'_>, mesh: &Mesh, tips: usize) -> Observers {
    let case = model.case;
    let mut observers: Vec<Box<dyn Observer>> = vec![Box::new(StepColumns)];
    if let Some(level) = ReservoirLevel::of(case) {
        observers.push(Box::new(level));
    }
    if model.cracks.is_some() {
        let mouth = (case.fracture.as_ref().and_then(|f| f.mouth.as_ref()))
            .map(|(x, _)| (*x, "mouth_pressure"))
            .or_else(|| sources::injection_point(case, mesh).map(|x| (x, "injection_pressure")));
        observers.push(Box::new(CrackColumns { mouth, tips }));
        if model.cracks.is_some_and(|c| c.bonded.iter().any(|&b| b)) {
            observers.push(Box::new(crack_columns::CohesiveLengths));
        }
        observers.push(Box::new(MassBalance::default()));
    }
    if model.heat.is_some() {
        observers.push(Box::new(EnergyBalance::default()));
    }
    let probes = (case.probes.iter())
        .map(|p| (p.name.clone(), p.field.unit(mesh.dim)))
        .collect();
    observers.push(Box::new(ProbeColumns(probes)));
    // With adaptive steps the last column says why each step has its size.
    if case.time.as_ref().is_some_and(|t| t.adapt.is_some()) {
        observers.push(Box::new(DtReason));
    }
    Observers(observers)
}

/// A run between its steps: the system and its state, the crack, the bookkeeping and the outputs.
struct Run<'r, 'm> {
    world: &'r SimpleCommunicator,
    petsc: &'r Petsc,
    model: &'r Model<'m>,
    time: &'r Time,
    out_dir: &'r Path,
    quiet: bool,
    sys: system::System,
    /// The state one accepted step back and that step's dt (s) (runs with cracks or adaptive
    /// steps: the first guess of the next step, the step error).
    older: Option<(Vector, f64)>,
    /// The crack's interface state and its growth criterion.
    crack: Option<(CrackState, Box<dyn GrowthCriterion>)>,
    book: Bookkeeping,
    observers: Observers,
    output: FieldOutput<'r>,
    history: History,
    /// The last station's solver report.
    last: SolverReport,
    /// This run's checkpoints and when the last was written.
    checkpoints: usize,
    last_checkpoint: Instant,
}

impl<'r, 'm> Run<'r, 'm> {
    /// The run of `model` on `sys`: from the initial state, or continued from `resumed` (read
    /// from the checkpoint at the path paired with it), with its outputs created or reopened.
    /// Collective.
    fn new(
        (world, petsc): (&'r SimpleCommunicator, &'r Petsc),
        model: &'r Model<'m>,
        mut sys: system::System,
        (out_dir, quiet): (&'r Path, bool),
        resumed: Option<(Resumed, &Path)>,
    ) -> Result<Self, Fatal> {
        let case = model.case;
        let time = case.time.as_ref().expect("model biot has [time]");
        let mut crack = match model.cracks {
            Some(cm) => {
                let (mesh, points) = (&sys.disc.mesh, sys.lips.set(&sys.disc.mesh).rule().len());
                let bonded: &dyn Fn(usize) -> bool = &|m| cm.bonded[m];
                let faces = (cm.face_materials(mesh), bonded);
                let state = CrackState::new(&cm.laws(), faces, points, model.dim);
                Some((state, fracture::criterion_for(model.dim)?))
            }
            None => None,
        };
        // The tips the case starts with name the crack_length_<k> columns (k = 0, 1, ...).
        let tips: Vec<usize> = sys
            .disc
            .mesh
            .crack_tips()
            .iter()
            .map(|t| t.vertex)
            .collect();
        let mut observers = observers_of(model, &sys.disc.mesh, tips.len());
        let columns: Vec<String> = observers.columns().into_iter().map(|c| c.name).collect();
        // a fresh start writes the initial state; a restart (even from a checkpoint at t = 0,
        // written by a run that could not make its first step) has written it already
        let fresh = resumed.is_none();
        let (output, history, older, book) = match resumed {
            Some((mut r, path)) => {
                let older = r.vectors((world, petsc), &mut sys.x)?;
                sys.reference = r.reference((world, petsc), &sys.x)?;
                if let (Some((state, _)), Some(cm)) = (crack.as_mut(), model.cracks) {
                    r.crack((world, petsc), state, cm.laws()[0])?;
                }
                r.observers(world, &mut observers)?;
                let results =
                    Results::reopen(world, petsc, &sys.disc, out_dir, &case.name, &r.output)?;
                let history = History::reopen(world, out_dir, &columns, r.history_rows)?;
                let mut book = r.into_book();
                if world.rank() == 0 && !quiet {
                    println!(
                        "porofrac: restarting at t = {:.6e} s after {} steps from {}",
                        book.t,
                        book.step,
                        path.display()
                    );
                }
                // the case's [time] may have changed (a restart is not refused for it)
                book.controller = match (book.controller.take(), time.adapt) {
                    (Some(c), Some(a)) => Some(c.with_settings(a)),
                    (None, Some(a)) => Some(Controller::new(a, time.dt)),
                    (_, None) => None,
                };
                (results, history, older, book)
            }
            None => {
                initial_state(&mut sys, model)?;
                let (mut newton, mut krylov, mut residual_scale) = (0, 0, 0.0);
                if case.initial.equilibrium == Equilibrium::Gravity {
                    let stage = (faces_of(&crack), &mut residual_scale, quiet);
                    (newton, krylov) = equilibrium::gravity_stage(world, model, &mut sys, stage)?;
                }
                let results = Results::create(world, petsc, &sys.disc, out_dir, &case.name)?;
                let units: Vec<&str> = observers.columns().iter().map(|c| c.unit).collect();
                let history = History::create(world, out_dir, &columns, &units)?;
                let fields = if case.physics.heat { 3 } else { 2 };
                let book = Bookkeeping {
                    t: 0.0,
                    step: 0,
                    newton_total: newton,
                    krylov_total: krylov,
                    residual_scale,
                    growth: fracture::Growth::new(tips),
                    controller: time.adapt.map(|a| Controller::new(a, time.dt)),
                    extremes: FieldExtremes::new(world, &sys, fields)?,
                    remeshed: false,
                };
                (results, history, None, book)
            }
        };
        let mut run = Run {
            world,
            petsc,
            model,
            time,
            out_dir,
            quiet,
            sys,
            older,
            crack,
            book,
            observers,
            output: FieldOutput { results: output },
            history,
            last: SolverReport::default(),
            checkpoints: 0,
            last_checkpoint: Instant::now(),
        };
        if fresh {
            run.write_fields()?;
        }
        Ok(run)
    }

    /// Prints `line` on rank 0 unless quiet.
    fn say(&self, line: &str) {
        if self.world.rank() == 0 && !self.quiet {
            println!("{line}");
        }
    }

    /// One time step to its station, in sub-steps after failed solves or rejected errors.
    /// Returns why the run cannot go on, if it cannot (then the state is the last accepted
    /// one). Collective.
    fn step(&mut self) -> Result<Option<String>, Fatal> {
        self.book.step += 1;
        let mut step = Step::from(self.time, self.book.controller.as_ref(), self.book.t);
        let mut counts = Counts::default();
        while !step.reached(self.book.t) {
            let (dt, t) = step.sub_step(self.book.t);
            let level = TimeStep::new(dt, self.time.theta).map_err(Fatal::input)?;
            let mut prev_x = self.predict(dt)?;
            (counts.newton, counts.krylov) = (0, 0);
            let p_scale = self.model.p_scale(step.size());
            let attempt = self.solve_growing(&mut prev_x, (level, t, p_scale), &mut counts)?;
            if !attempt.converged {
                let max_cuts = self.model.case.solver.max_cuts;
                let limits = (max_cuts, self.time.adapt.map_or(0.0, |a| a.dt_min));
                match step.cut(self.book.controller.as_mut(), (self.book.t, dt), limits) {
                    Err(Stalled(why)) => {
                        // what failed and where, for the message of a run that cannot go on
                        let failure = newton_failure(self.world, &self.sys, &attempt);
                        self.sys.x.copy_from(&prev_x)?;
                        return Ok(Some(format!("t = {t:.6e} s: {why}: {failure}")));
                    }
                    Ok(dt_next) => {
                        self.restore(&prev_x)?;
                        self.say(&format!(
                            "porofrac: t = {t:.6e} s: Newton diverged ({}), cutting dt to {dt_next:.3e} s",
                            attempt.report.reason
                        ));
                        continue;
                    }
                }
            }
            if let Some(err) = self.rejected(&prev_x, dt, &attempt, &counts)? {
                let c = self.book.controller.as_ref().expect("adaptive steps");
                let dt_next = step.retry(c, self.book.t);
                self.say(&format!(
                    "porofrac: t = {t:.6e} s: step error {err:.3} of the tolerance, solving again with dt = {dt_next:.3e} s"
                ));
                self.restore(&prev_x)?;
                continue;
            }
            self.accept(prev_x, (level, t, step.reason), attempt, &counts)?;
            counts = Counts::default();
            step.accepted();
        }
        Ok(None)
    }

    /// The state at t_n, copied; the iterate becomes the first guess: the state extrapolated
    /// linearly from t_{n-1} over the step `dt` (s), when there is a state one step back
    /// (Newton on the cubic law converges much faster from it than from the state at t_n).
    fn predict(&mut self, dt: f64) -> Result<Vector, Fatal> {
        let x = &mut self.sys.x;
        let mut prev_x = x.duplicate()?;
        prev_x.copy_from(x)?;
        prev_x.ghost_update()?;
        if let Some((old, dt_old)) = &self.older {
            x.axpy(dt / dt_old, &prev_x)?;
            x.axpy(-dt / dt_old, old)?;
            x.ghost_update()?;
        }
        Ok(prev_x)
    }

    /// Puts the state at t_n `prev_x` back into the iterate. Collective.
    fn restore(&mut self, prev_x: &Vector) -> Result<(), Fatal> {
        self.sys.x.copy_from(prev_x)?;
        self.sys.x.ghost_update()?;
        Ok(())
    }

    /// Solves the station `t` (s) over `level` from `prev_x`, then while the crack grows splits
    /// it and solves the same station again from the state at t_n on the new mesh (at most
    /// `max_resolves` times). Returns the last attempt. Collective.
    fn solve_growing(
        &mut self,
        prev_x: &mut Vector,
        (level, t, p_scale): (TimeStep, f64, f64),
        counts: &mut Counts,
    ) -> Result<Attempt, Fatal> {
        let (world, model) = (self.world, self.model);
        let want_unconstrained = model.cracks.is_some()
            || model.case.physics.heat
            || crate::probes::need_residual(&self.sys.probes);
        loop {
            let prev = LocalValues::new(prev_x, &self.sys.ghosts)?;
            let station = Station {
                model,
                prev: &prev,
                level,
                t,
                p_scale,
                faces: faces_of(&self.crack),
                want_unconstrained,
                drained: false,
            };
            let (rank0, quiet) = (world.rank() == 0, self.quiet);
            let say = move |line: &str| {
                if rank0 && !quiet {
                    println!("{line}");
                }
            };
            let residual_scale = &mut self.book.residual_scale;
            let solved = solve_station(&station, &mut self.sys, residual_scale, say)?;
            let (attempt, newton, krylov) = solved;
            self.book.newton_total += newton;
            self.book.krylov_total += krylov;
            counts.newton += newton;
            counts.krylov += krylov;
            let (Some(cm), Some((_, criterion))) = (model.cracks, &self.crack) else {
                return Ok(attempt);
            };
            if !attempt.converged {
                return Ok(attempt);
            }
            let stress = |cells: &[usize]| fields::effective_stresses(model, &self.sys, cells);
            let splits = criterion.splits(world, &self.sys.disc, cm, &stress)?;
            if splits.facets.is_empty() {
                return Ok(attempt);
            }
            if counts.resolves == cm.max_resolves {
                self.book.growth.capped_stations += 1;
                if world.rank() == 0 {
                    eprintln!(
                        "porofrac: warning: t = {t:.6e} s: {} tips still violate the tensile strength after {} re-solves of the station (the cap); going on",
                        splits.facets.len(), counts.resolves
                    );
                }
                return Ok(attempt);
            }
            self.split(prev_x, &splits, t)?;
            counts.resolves += 1;
            counts.splits += splits.facets.len();
        }
    }

    /// Splits the facets of `splits` at the station `t` (s), rebuilds the system and moves the
    /// iterate, the state at t_n `prev_x` and the state one step back into its numbering.
    /// Collective.
    fn split(&mut self, prev_x: &mut Vector, splits: &Splits, t: f64) -> Result<(), Fatal> {
        let model = self.model;
        let cm = model.cracks.expect("a run with cracks");
        let mesh = &self.sys.disc.mesh;
        if let Some(at) = self.book.growth.record(mesh, splits, t) {
            let n = splits.nucleus.as_ref().expect("a nucleation");
            self.say(&format!(
                "porofrac: t = {t:.6e} s: a crack nucleates at ({:.4e}, {:.4e}) m, normal effective stress {:.4e} Pa",
                at[0], at[1], n.normal_stress
            ));
        }
        let mut carried: Vec<&mut Vector> = vec![prev_x];
        carried.extend(self.older.as_mut().map(|o| &mut o.0));
        let case = model.case;
        // -log_view's stage "Rebuild": the DOF map, matrices, solver and transfer of a split
        let new = LogStage::named(self.petsc, "Rebuild")?.run(|| {
            self.sys.split(
                (self.world, self.petsc),
                (case, model.sources),
                &splits.facets,
                &mut carried,
            )
        })??;
        if let Some((crack, _)) = self.crack.as_mut() {
            crack.grow(&cm.laws(), cm.face_materials(&new.disc.mesh), self.book.t);
        }
        self.sys = new;
        self.book.remeshed = true;
        Ok(())
    }

    /// With adaptive steps, whether the step's error rejects the converged `attempt` of the
    /// sub-step `dt` (s) from `prev_x` (never one where the crack grew: see
    /// crate::timestep): then its error relative to the tolerance. Collective.
    fn rejected(
        &mut self,
        prev_x: &Vector,
        dt: f64,
        attempt: &Attempt,
        counts: &Counts,
    ) -> Result<Option<f64>, Fatal> {
        let Some(c) = self.book.controller.as_mut() else {
            return Ok(None);
        };
        let err = match &self.older {
            Some((old, dt_old)) => Some(self.book.extremes.step_error(
                self.world,
                &self.sys,
                (prev_x, old),
                (dt, *dt_old, c.tolerance()),
            )?),
            None => None,
        };
        let accepted = c.converged(dt, err, counts.splits > 0, attempt.newton);
        Ok((!accepted).then(|| err.unwrap_or(0.0)))
    }

    /// The station `t` (s), solved over `level` from `prev_x` by `attempt`, is accepted: the
    /// observers take it in (history.csv gets its row), then the cohesive history moves on to it.
    /// Collective.
    fn accept(
        &mut self,
        prev_x: Vector,
        (level, t, reason): (TimeStep, f64, crate::timestep::Reason),
        attempt: Attempt,
        counts: &Counts,
    ) -> Result<(), Fatal> {
        let state = self.sys.state()?;
        let prev = LocalValues::new(&prev_x, &self.sys.ghosts)?;
        let accepted = Accepted {
            world: self.world,
            model: self.model,
            sys: &self.sys,
            state: &state,
            prev: &prev,
            level,
            t,
            faces: faces_of(&self.crack),
            unconstrained: attempt.unconstrained.as_deref(),
            newton: counts.newton,
            krylov: counts.krylov,
            splits: counts.splits,
            resolves: counts.resolves,
            tips: &self.book.growth.tips,
            reason,
        };
        let row = self.observers.observe(&accepted)?;
        if let (Some((crack, _)), Some(cm)) = (self.crack.as_mut(), self.model.cracks) {
            let mut points = Vec::new();
            fields::visit_lips(&self.sys, self.model.dim, &state, None, |p| {
                points.push((p.face * p.n_points + p.q, p.now.jump));
            })?;
            crack.advance(&cm.laws(), &points);
            self.book.growth.splits_per_step.push(counts.splits);
        }
        self.history.row(self.world, &row)?;
        self.last = attempt.report;
        self.book.t = t;
        self.book.extremes.update(self.world, &self.sys)?;
        if self.crack.is_some() || self.book.controller.is_some() {
            self.older = Some((prev_x, level.dt()));
        }
        Ok(())
    }

    /// Writes the fields at the current time (the output mesh follows the splits made since
    /// the last output). Collective.
    fn write_fields(&mut self) -> Result<(), Fatal> {
        let snapshot = observers::Snapshot {
            world: self.world,
            model: self.model,
            sys: &self.sys,
            faces: faces_of(&self.crack),
            t: self.book.t,
            remeshed: self.book.remeshed,
        };
        // -log_view's stage "Output"
        LogStage::named(self.petsc, "Output")?.run(|| self.output.write(&snapshot))??;
        self.book.remeshed = false;
        Ok(())
    }

    /// Writes a checkpoint of the state as it stands. Collective.
    fn save_checkpoint(&mut self, id: &Identity<'_>) -> Result<PathBuf, Fatal> {
        self.checkpoints += 1;
        let owned = &self.sys.lips.owned;
        let crack = match (&self.crack, self.model.cracks) {
            (Some((c, _)), Some(cm)) => Some((c, cm.laws()[0], owned.as_slice())),
            _ => None,
        };
        let snapshot = Checkpoint {
            book: &self.book,
            observers: &self.observers,
            x: &self.sys.x,
            older: self.older.as_ref().map(|(v, dt)| (v, *dt)),
            reference: self.sys.reference.as_ref(),
            crack,
            history_rows: self.history.rows(),
            output: self.output.results.document(),
        };
        let world_petsc = (self.world, self.petsc);
        restart::save(world_petsc, id, self.out_dir, &snapshot, self.checkpoints)
    }

    /// A checkpoint when one is due or a signal asked for it; returns whether the run stops
    /// here (a signal). Collective.
    fn checkpoint_if_due(&mut self, id: &Identity<'_>, signals: &Signals) -> Result<bool, Fatal> {
        let world = self.world;
        if crate::faults::sigterm_after_step(self.book.step, world.rank()) {
            signal_hook::low_level::raise(signal_hook::consts::SIGTERM).map_err(Fatal::runtime)?;
        }
        let signalled = signals.stop_requested(world);
        let due = match self.model.case.output.checkpoint_every {
            Some(CheckpointEvery::Steps(k)) => self.book.step.is_multiple_of(k),
            Some(CheckpointEvery::WallClock(s)) => {
                let mut due = u8::from(self.last_checkpoint.elapsed().as_secs_f64() >= s);
                world.process_at_rank(0).broadcast_into(&mut due);
                due == 1
            }
            None => false,
        };
        let t = self.book.t;
        if !(signalled || due) || t >= self.time.t_end * (1.0 - 1e-12) {
            return Ok(false);
        }
        let path = self.save_checkpoint(id)?;
        self.last_checkpoint = Instant::now();
        if signalled && world.rank() == 0 {
            eprintln!(
                "porofrac: stopped by a signal at t = {t:.6e} s after {} steps; continue with: porofrac run {} --restart {}",
                self.book.step,
                self.model.case.path.display(),
                path.display()
            );
        }
        Ok(signalled)
    }

    /// A run that cannot go on (`why`): a checkpoint of the last accepted state to continue
    /// from, and the error (exit 3). Collective.
    fn stalled(mut self, id: &Identity<'_>, why: String) -> Result<Fatal, Fatal> {
        // the station was not reached: a restart tries it again
        self.book.step -= 1;
        self.sys.x.ghost_update()?;
        let path = self.save_checkpoint(id)?;
        self.output.results.close()?;
        Ok(Fatal::stalled(format!(
            "{why}. The state at t = {:.6e} s is in {}: porofrac run {} --restart {} continues from it (after changing [time] or [solver] if needed)",
            self.book.t,
            path.display(),
            self.model.case.path.display(),
            path.display()
        )))
    }

    /// Closes the outputs and reports the run (summary.json). Collective.
    fn finish(self, start: Instant) -> Result<Report, Fatal> {
        self.say(&format!(
            "porofrac: {} DOFs on {} ranks, {} steps to t = {:.6e} s: {} Newton and {} Krylov iterations ({} + {})",
            self.sys.disc.dofs.n_global(), self.sys.disc.nranks, self.book.step, self.time.t_end,
            self.book.newton_total, self.book.krylov_total,
            self.last.ksp_type, self.last.pc_type
        ));
        self.output.results.close()?;
        let (sys, book) = (&self.sys, &self.book);
        let mesh = &sys.disc.mesh;
        let fracture = self.crack.as_ref().map(|_| {
            let mut entries = book.growth.summary(mesh.crack_faces().len());
            if let Some(serde_json::Value::Object(m)) = self.observers.summary("fracture") {
                entries.extend(m);
            }
            serde_json::Value::Object(entries)
        });
        Ok(Report {
            dofs: sys.disc.dofs.n_global(),
            mesh: MeshReport {
                kind: mesh.cells.kind.name().to_string(),
                nodes: mesh.coords.len(),
                cells: mesh.cells.len(),
            },
            cells_assembled: sys.disc.owned_cells().len(),
            assembly_mallocs: sys.jac.info()?.mallocs,
            solver: self.last.clone(),
            solution: None,
            errors: None,
            crack: None,
            fracture,
            heat: self.observers.summary("heat"),
            timings: vec![("time_loop".to_string(), start.elapsed().as_secs_f64())],
        })
    }
}
