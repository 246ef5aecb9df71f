//! Biot poroelasticity driver: Taylor-Hood u (P2) - p (P1), theta time stepping, one PETSc SNES
//! solve per time step (the problem is linear: one Newton step), output and history per step.
//!
//! At each step, with the Dirichlet values of t_{n+1} put into the iterate, SNES solves
//! R(x; x_n) = 0, where R is assembled from one pointwise term per PDE term (physics::terms) and
//! constrained rows read x_i - g_i (their columns eliminated so du = 0 there).

use crate::config::{Case, FluidBcKind, SourceAt};
use crate::discretization::{Discretization, MeshEntities};
use crate::history::History;
use crate::parallel::{agree, Fatal};
use crate::probes::{self, find_cell, ProbeDofs};
use crate::progress::Progress;
use crate::regions::{constraints, displacement_loads, gravity, owned_facets, per_cell};
use crate::results::Results;
use crate::solver;
use crate::state::{LocalValues, MatSink, VecSink};
use crate::summary::{MeshReport, Report, SolverReport};
use mpi::topology::SimpleCommunicator;
use petsc::{IndexSet, InsertMode, Matrix, Petsc, Snes, Vector};
use porofrac_mesh::{Field as MeshField, Mesh, Support};
use porofrac_physics::assembly::{
    assemble_boundary_residual, assemble_jacobian, assemble_residual, ByNode, CellSet, FacetSet,
    Field, TimeLevel, TimeStep, VolumeTerm,
};
use porofrac_physics::fe::{FacetTabulation, Tabulation};
use porofrac_physics::kernels::elasticity::von_mises;
use porofrac_physics::materials::{
    Biot, Elastic, Permeability, Poroelastic, PoroelasticParameters,
};
use porofrac_physics::terms::{
    cell_darcy_velocity, cell_poroelastic_stress, point_source_residual, BiotCoupling, BodyForce,
    Darcy, Elasticity, FixedStress, FluidFlux, FluidSource, InitialStress, Storage, StrainRate,
};
use std::path::Path;
use std::time::Instant;

/// Field indices in the DOF map.
const U: usize = 0;
const P: usize = 1;

/// The material of a `[[material]]` table (model biot).
fn poroelastic(m: &crate::config::Material) -> Result<Poroelastic, String> {
    let poro = m
        .poro
        .as_ref()
        .ok_or("model biot needs the pore and fluid properties")?;
    let k = poro.permeability;
    let permeability = if poro.permeability_components == 1 {
        Permeability::Isotropic(k[0])
    } else {
        Permeability::Tensor([[k[0], 0.0, 0.0], [0.0, k[1], 0.0], [0.0, 0.0, k[2]]])
    };
    Poroelastic::new(PoroelasticParameters {
        drained: Elastic::from_young_poisson(m.youngs_modulus, m.poisson_ratio)
            .map_err(|e| e.to_string())?,
        biot: Biot::Coefficient(poro.biot_coefficient),
        fluid_modulus: poro.fluid_bulk_modulus,
        porosity: poro.porosity,
        permeability,
        viscosity: poro.fluid_viscosity,
        solid_density: poro.solid_density,
        fluid_density: poro.fluid_density,
    })
    .map_err(|e| e.to_string())
}

/// A point source located in its cell: the cell's vertex pressure DOFs and their weights.
struct PointSource {
    cell: usize,
    dofs: Vec<usize>,
    located: porofrac_physics::fe::LocatedPoint,
    rate: f64,
    function: crate::config::TimeFunction,
}

/// A source spread evenly over a physical group: its facets (an inflow) or its cells.
struct GroupSource {
    group: String,
    on_cells: bool,
    /// Area (m^2, or m per unit thickness in 2D) or volume (m^3, or m^2) of the group.
    measure: f64,
    rate: f64,
    function: crate::config::TimeFunction,
}

/// The total size of a group's facets or cells (computed alike on every rank: the mesh is
/// replicated).
fn group_measure(mesh: &Mesh, group: &porofrac_mesh::Group) -> Result<f64, Fatal> {
    let fail = |e: porofrac_physics::fe::FeError| Fatal::input(e);
    let mut total = 0.0;
    if group.dim == mesh.dim {
        let mut tab = Tabulation::new(mesh.cells.kind, 2).map_err(fail)?;
        for &c in &group.entities {
            tab.reinit_gather(c, mesh.cells.nodes(c), &mesh.coords)
                .map_err(fail)?;
            total += tab.measure();
        }
    } else if group.dim + 1 == mesh.dim {
        let mut tab = FacetTabulation::new(mesh.facets.kind, 2).map_err(fail)?;
        for &f in &group.entities {
            tab.reinit_gather(f, mesh.facets.nodes(f), &mesh.coords)
                .map_err(fail)?;
            total += tab.measure();
        }
    }
    Ok(total)
}

/// Solves the case's Biot problem over `[time]` and writes the time series. Collective.
pub fn run(
    world: &SimpleCommunicator,
    petsc: &Petsc,
    case: &Case,
    mesh: Mesh,
    out_dir: &Path,
    quiet: bool,
) -> Result<Report, Fatal> {
    let start = Instant::now();
    let time = case.time.as_ref().expect("model biot has [time]");
    let dim = mesh.dim;
    let fields = vec![
        MeshField::new("displacement", dim, Support::AllNodes),
        MeshField::new("pressure", 1, Support::Vertices),
    ];
    let disc = Discretization::new(world, mesh, fields)?;
    let (mesh, dofs, rank) = (&disc.mesh, &disc.dofs, disc.rank);
    let materials = agree(world, per_cell(case, mesh, poroelastic))?;
    if rank == 0 && !quiet {
        println!(
            "porofrac: {}",
            materials[0].describe().replace('\n', "\n  ")
        );
    }

    // Point sources, located once (every rank finds the same cell; its owner adds the load), and
    // sources spread evenly over a group of facets (as an inflow) or cells (as a volume source).
    let mut sources = Vec::new();
    let mut group_sources = Vec::new();
    for s in &case.sources {
        let x = match &s.at {
            SourceAt::Point(x) => x,
            SourceAt::Group(name) => {
                let group = mesh
                    .group(name)
                    .expect("groups were checked against the mesh");
                let measure = agree(world, group_measure(mesh, group))?;
                if measure.is_nan() || measure <= 0.0 || group.dim + 1 < mesh.dim {
                    return Err(Fatal::input(case.error_at(
                        &s.loc,
                        format!("source group \"{name}\" needs facets or cells of positive size (it has dimension {})", group.dim),
                    )));
                }
                group_sources.push(GroupSource {
                    group: name.clone(),
                    on_cells: group.dim == mesh.dim,
                    measure,
                    rate: s.rate,
                    function: s.function.clone(),
                });
                continue;
            }
        };
        let (cell, located) = find_cell(mesh, x).ok_or_else(|| {
            Fatal::input(case.error_at(
                &s.loc,
                format!(
                    "source point ({}, {}, {}) is outside the mesh",
                    x[0], x[1], x[2]
                ),
            ))
        })?;
        let mut pd = Vec::new();
        dofs.cell_dofs(P, mesh, cell, &mut pd);
        sources.push(PointSource {
            cell,
            dofs: pd,
            located,
            rate: s.rate,
            function: s.function.clone(),
        });
    }
    let probes = agree(world, probes::resolve(case, &disc, U, Some(P)))?;
    let need_residual = probes::need_residual(&probes);

    // Discretisation seen by the physics crate.
    let owned_cells = disc.owned_cells();
    let cells = MeshEntities::cells(mesh);
    let facets = MeshEntities::facets(mesh);
    let udofs = ByNode(|node, c| {
        dofs.dof(U, node, c)
            .expect("every node carries displacement")
    });
    let pdofs = ByNode(|node, _| dofs.dof(P, node, 0).expect("every vertex carries pressure"));
    let fe_fields = [Field::vector(dim, &udofs), Field::vertex_scalar(&pdofs)];
    let set = CellSet {
        coords: &mesh.coords,
        topology: &cells,
        cells: &owned_cells,
    };
    let g = gravity(case);
    let mat = |c: usize| materials[c];
    let elastic = Elasticity::new(|c| materials[c].drained());
    let coupling = BiotCoupling::new(mat);
    let storage = Storage::new(mat);
    let strain_rate = StrainRate::new(mat);
    let darcy = Darcy::new(mat, g);
    let weight = BodyForce::gravity(|c| materials[c].bulk_density(), g);
    let mut volume_terms: Vec<&dyn VolumeTerm> =
        vec![&elastic, &coupling, &storage, &strain_rate, &darcy];
    if g.iter().any(|&x| x != 0.0) {
        volume_terms.push(&weight);
    }
    // The in-situ state of [initial] (total stress and pore pressure, uniform or linear in
    // depth): the model starts in equilibrium with it (zero displacement).
    let initial = &case.initial;
    let in_situ_state =
        |_: usize, x: &[f64; 3]| (initial.stress_at(*x), initial.pore_pressure_at(*x));
    let in_situ = InitialStress::new(mat, in_situ_state);
    if initial.is_set() {
        volume_terms.push(&in_situ);
    }

    // PETSc objects.
    let owned = dofs.owned_range(rank);
    let n_global = dofs.n_global();
    let ghosts = disc.ghosts();
    let mut jac = disc.matrix(petsc, 1)?;
    let mut x = disc.ghosted_vector(petsc, &ghosts)?;
    let mut is_u = IndexSet::new_general(petsc, &dofs.field_owned_dofs(U, rank))?;
    let is_p = IndexSet::new_general(petsc, &dofs.field_owned_dofs(P, rank))?;
    // The u split (nodes of `dim` interlaced rows) carries the rigid-body near-null space, which
    // PCFIELDSPLIT attaches to its sub-matrix for GAMG / BoomerAMG (DESIGN.md s.6).
    is_u.set_block_size(dim)?;
    is_u.compose_near_null_space(&disc.rigid_body_coordinates(petsc, U)?)?;

    // Initial state: u = 0, p from [initial].
    let (p_rows, p_vals): (Vec<usize>, Vec<f64>) = dofs
        .owned_nodes(rank)
        .iter()
        .filter_map(|&n| {
            dofs.dof(P, n, 0)
                .map(|d| (d, case.initial.pore_pressure_at(mesh.coords[n])))
        })
        .unzip();
    x.set_values(&p_rows, &p_vals, InsertMode::Insert)?;
    x.assemble()?;
    x.ghost_update()?;

    let mut results = Results::create(world, petsc, &disc, out_dir, &case.name)?;
    let mut history = History::create(
        world,
        out_dir,
        &case
            .probes
            .iter()
            .map(|p| p.name.clone())
            .collect::<Vec<_>>(),
    )?;
    let write_fields = |results: &mut Results, t: f64, state: &LocalValues| -> Result<(), Fatal> {
        let stress = agree(
            world,
            cell_poroelastic_stress(
                &set,
                &fe_fields,
                U,
                P,
                state,
                mat,
                initial.is_set().then_some(in_situ_state),
            )
            .map_err(Fatal::runtime),
        )?;
        let q = agree(
            world,
            cell_darcy_velocity(&set, &fe_fields, P, state, mat, g).map_err(Fatal::runtime),
        )?;
        let flat =
            |f: &dyn Fn(&porofrac_physics::terms::PoroelasticStress) -> [[f64; 3]; 3]| -> Vec<f64> {
                stress
                    .iter()
                    .flat_map(|s| f(s).into_iter().flatten())
                    .collect()
            };
        let total = flat(&|s| s.total);
        let effective = flat(&|s| s.effective);
        let vm: Vec<f64> = stress.iter().map(|s| von_mises(&s.total)).collect();
        let q: Vec<f64> = q.into_iter().flatten().collect();
        results.write_step(
            t,
            &[("displacement", U, state), ("pressure", P, state)],
            &[
                ("stress", 9, &total),
                ("effective_stress", 9, &effective),
                ("von_mises", 1, &vm),
                ("darcy_velocity", 3, &q),
            ],
        )
    };
    write_fields(&mut results, 0.0, &LocalValues::new(&x, &ghosts)?)?;

    solver::apply_options(
        solver::LINEAR_NEWTON,
        case.solver.preset.as_str(),
        &case.petsc_options(),
    )?;
    // The preconditioning matrix of a Schur field split that takes its Schur preconditioner from
    // the p-p block (the `fieldsplit` preset): the Jacobian plus the lumped fixed-stress term.
    let fixed_stress = FixedStress::new(mat);
    let mut preconditioner = if solver::schur_from_preconditioning_matrix()? {
        Some(disc.matrix(petsc, 1)?)
    } else {
        None
    };
    let nsteps = (time.t_end / time.dt - 1e-9).ceil() as usize;
    let (mut newton_total, mut krylov_total) = (0usize, 0usize);
    let mut progress = Progress::new(rank, quiet, nsteps);
    let mut last = SolverReport::default();
    // Newton stops once |F| falls below 1e-12 of the largest initial residual seen (the scale of
    // the loads): the momentum and mass rows carry different units, and once the load is on, the
    // initial residual of a step is many orders below it, while the round-off floor of the
    // momentum rows grows with the internal forces (about 1e-13 of the load scale).
    let mut residual_scale = 0.0f64;
    for step in 1..=nsteps {
        let t_prev = (step - 1) as f64 * time.dt;
        let t = (step as f64 * time.dt).min(time.t_end);
        let dt = t - t_prev;
        let t_theta = t_prev + time.theta * dt;
        let prev = LocalValues::new(&x, &ghosts)?;
        let level = TimeStep::new(dt, time.theta).map_err(Fatal::input)?;

        // Boundary loads: tractions at t_{n+1} (momentum is taken there), fluxes at t_{n+theta}.
        let mut loads = displacement_loads(case, &disc, t);
        let mut cell_sources = Vec::new();
        for g in &group_sources {
            let density = g.rate * g.function.eval(t_theta) / g.measure;
            if g.on_cells {
                let cells = &mesh.group(&g.group).expect("checked").entities;
                cell_sources.push(FluidSource::new(move |c, _| {
                    if cells.binary_search(&c).is_ok() {
                        density
                    } else {
                        0.0
                    }
                }));
            } else {
                // Injection is an inflow: a negative outward flux.
                loads.push((
                    owned_facets(&disc, &g.group),
                    Box::new(FluidFlux::new(move |_, _| -density)),
                ));
            }
        }
        let mut step_terms = volume_terms.clone();
        step_terms.extend(cell_sources.iter().map(|s| s as &dyn VolumeTerm));
        for bc in &case.fluid_bcs {
            if let FluidBcKind::FluidFlux(q) = bc.kind {
                let q = q * bc.function.eval(t_theta);
                loads.push((
                    owned_facets(&disc, &bc.group),
                    Box::new(FluidFlux::new(move |_, _| q)),
                ));
            }
        }
        let (fixed, fixed_values) = constraints(case, &disc, t);
        x.set_values(&fixed, &fixed_values, InsertMode::Insert)?;
        x.assemble()?;

        // R(x) without the constrained rows replaced: on the momentum rows, internal minus
        // external forces (what the reaction probes sum).
        let unconstrained = |xk: &Vector, f: &mut Vector| -> Result<(), String> {
            let e = |e: &dyn std::fmt::Display| e.to_string();
            let state = LocalValues::new(xk, &ghosts).map_err(|x| e(&x))?;
            f.zero().map_err(|x| e(&x))?;
            let tl = Some(TimeLevel::new(&prev, level));
            let assembled =
                assemble_residual(&set, &fe_fields, &state, tl, &step_terms, &mut VecSink(f));
            let mut result = assembled.map_err(|x| e(&x));
            for (mine, term) in &loads {
                let fset = FacetSet {
                    coords: &mesh.coords,
                    topology: &facets,
                    facets: mine,
                };
                if result.is_ok() {
                    result = assemble_boundary_residual(
                        &fset,
                        &fe_fields,
                        &state,
                        &[term.as_ref()],
                        &mut VecSink(f),
                    )
                    .map_err(|x| e(&x));
                }
            }
            for s in sources.iter().filter(|s| disc.cell_part[s.cell] == rank) {
                let vals = point_source_residual(s.rate * s.function.eval(t_theta), &s.located);
                f.set_values(&s.dofs, &vals, InsertMode::Add)
                    .map_err(|x| e(&x))?;
            }
            // Assembly is collective: every rank gets here, even after a local failure.
            f.assemble().map_err(|x| e(&x))?;
            result
        };
        let residual = |xk: &Vector, f: &mut Vector| -> Result<(), String> {
            let e = |e: &dyn std::fmt::Display| e.to_string();
            unconstrained(xk, f)?;
            let start = owned.start;
            let xa = xk.with_array(|a| a.to_vec()).map_err(|x| e(&x))?;
            f.with_array_mut(|fa| {
                for (&d, &gv) in fixed.iter().zip(&fixed_values) {
                    fa[d - start] = xa[d - start] - gv;
                }
            })
            .map_err(|x| e(&x))
        };
        // The fixed-stress diagonal of the preconditioning matrix (it depends on dt only).
        let fixed_stress_diagonal = match preconditioner {
            Some(_) => {
                let mut d = x.duplicate()?;
                d.zero()?;
                let tl = Some(TimeLevel::new(&prev, level));
                let terms = [&fixed_stress as &dyn VolumeTerm];
                let assembled =
                    assemble_residual(&set, &fe_fields, &prev, tl, &terms, &mut VecSink(&mut d));
                d.assemble()?;
                assembled.map_err(Fatal::runtime)?;
                Some(d)
            }
            None => None,
        };
        // The Jacobian, or with `diagonal` the preconditioning matrix, with the constraints
        // imposed symmetrically.
        let assemble_matrix =
            |xk: &Vector, a: &mut Matrix, diagonal: Option<&Vector>| -> Result<(), String> {
                let e = |e: &dyn std::fmt::Display| e.to_string();
                let state = LocalValues::new(xk, &ghosts).map_err(|x| e(&x))?;
                a.zero_entries().map_err(|x| e(&x))?;
                let tl = Some(TimeLevel::new(&prev, level));
                let result =
                    assemble_jacobian(&set, &fe_fields, &state, tl, &volume_terms, &mut MatSink(a))
                        .map_err(|x| e(&x));
                a.assemble().map_err(|x| e(&x))?;
                result?;
                if let Some(d) = diagonal {
                    a.add_to_diagonal(d).map_err(|x| e(&x))?;
                }
                a.zero_rows_columns(&fixed, 1.0, None, None)
                    .map_err(|x| e(&x))
            };
        let jacobian = |xk: &Vector, a: &mut Matrix| assemble_matrix(xk, a, None);
        let mut f0 = x.duplicate()?;
        residual(&x, &mut f0).map_err(Fatal::runtime)?;
        residual_scale = residual_scale.max(f0.norm2()?);
        let report = {
            let mut snes = Snes::new(petsc)?;
            snes.set_tolerances(Some(1e-12 * residual_scale), None, None, None, None)?;
            snes.set_function(None, residual)?;
            match preconditioner.as_mut() {
                None => snes.set_jacobian(&mut jac, jacobian)?,
                Some(pre) => snes.set_jacobian_with_preconditioner(&mut jac, pre, |xk, a, p| {
                    jacobian(xk, a)?;
                    assemble_matrix(xk, p, fixed_stress_diagonal.as_ref())
                })?,
            }
            snes.set_from_options()?;
            {
                let mut ksp = snes.ksp()?;
                ksp.set_fieldsplit_is("u", &is_u)?;
                ksp.set_fieldsplit_is("p", &is_p)?;
            }
            snes.solve(&mut x)
                .map_err(|e| Fatal::runtime(format!("time step {step} (t = {t:.6e} s): {e}")))?;
            let ksp = snes.ksp()?;
            let report = SolverReport {
                ksp_type: ksp.ksp_type()?,
                pc_type: ksp.pc_type()?,
                iterations: snes.linear_iterations()?,
                residual_norm: snes.function_norm()?,
                converged_reason: snes.converged_reason()?,
                reason: snes.reason_name()?,
            };
            let newton = snes.iterations()?;
            if report.converged_reason < 0 {
                return Err(Fatal::runtime(format!(
                    "time step {step} (t = {t:.6e} s): Newton did not converge ({}) after {newton} iterations, |F| = {:.3e}",
                    report.reason, report.residual_norm
                )));
            }
            newton_total += newton;
            krylov_total += report.iterations;
            // The reactions: the unconstrained residual at the converged state (collective).
            let reactions = if need_residual {
                x.ghost_update()?;
                unconstrained(&x, &mut f0).map_err(Fatal::runtime)?;
                Some(f0.with_array(|a| a.to_vec())?)
            } else {
                None
            };
            history_row(
                world,
                &mut history,
                &disc,
                &probes,
                &x,
                &ghosts,
                reactions.as_deref(),
                t,
                dt,
                newton,
                report.iterations,
            )?;
            report
        };
        x.ghost_update()?;
        let is_output = time.output_every.is_some_and(|k| step % k == 0)
            || time
                .output_times
                .iter()
                .any(|&to| (to - t).abs() <= 1e-9 * to.abs().max(time.dt))
            || step == nsteps;
        if is_output {
            write_fields(&mut results, t, &LocalValues::new(&x, &ghosts)?)?;
        }
        progress.step(step, t, dt, newton_total, krylov_total, is_output);
        last = report;
    }
    progress.finish();
    results.close()?;
    if rank == 0 && !quiet {
        println!(
            "porofrac: {n_global} DOFs on {} ranks, {nsteps} steps to t = {:.6e} s: {newton_total} Newton and {krylov_total} Krylov iterations ({} + {})",
            disc.nranks, time.t_end, last.ksp_type, last.pc_type
        );
    }
    Ok(Report {
        dofs: n_global,
        mesh: MeshReport {
            kind: mesh.cells.kind.name().to_string(),
            nodes: mesh.coords.len(),
            cells: mesh.cells.len(),
        },
        cells_assembled: owned_cells.len(),
        assembly_mallocs: jac.info()?.mallocs,
        solver: last,
        solution: None,
        errors: None,
        crack: None,
        fracture: None,
        timings: vec![("time_loop".to_string(), start.elapsed().as_secs_f64())],
    })
}

/// Appends the history.csv row of a step: time and step (s), Newton and Krylov iterations, then
/// the probes at the state `x` (with its ghost DOFs) and, for reactions, the owned entries of the
/// unconstrained residual. Collective.
#[allow(clippy::too_many_arguments)]
fn history_row(
    world: &SimpleCommunicator,
    history: &mut History,
    disc: &Discretization,
    probes: &[ProbeDofs],
    x: &Vector,
    ghosts: &[usize],
    residual: Option<&[f64]>,
    t: f64,
    dt: f64,
    newton: usize,
    krylov: usize,
) -> Result<(), Fatal> {
    let state = LocalValues::new(x, ghosts)?;
    let mut row = vec![t, dt, newton as f64, krylov as f64];
    row.extend(probes::values(world, disc, probes, &state, residual));
    history.row(world, &row)
}
