//! Biot poroelasticity driver: Taylor-Hood u (P2) - p (P1), theta time stepping, one PETSc SNES
//! solve per time step (without cracks the problem is linear: one Newton step), output and
//! history per step; with `[fracture]`, cohesive cracks filled by the pore fluid that grow by the
//! Rankine criterion, several elements per step if need be (see [`run`]).
//!
//! At each step, with the Dirichlet values of t_{n+1} put into the iterate, SNES solves
//! R(x; x_n) = 0, where R is assembled from one pointwise term per PDE term (physics::terms) and
//! constrained rows read x_i - g_i (their columns eliminated so du = 0 there).

use crate::checkpoint::{self, Signals};
use crate::config::{Case, CheckpointEvery, FluidBcKind, SourceAt};
use crate::crack::{self, tip_stresses, CrackModel, Lips};
use crate::discretization::{Discretization, MeshEntities};
use crate::history::History;
use crate::parallel::{agree, Fatal};
use crate::probes::{self, find_cell, ProbeDofs};
use crate::progress::Progress;
use crate::regions::{constraints, displacement_loads, gravity, owned_facets, per_cell};
use crate::results::{CrackGrid, Results};
use crate::solver;
use crate::state::{LocalValues, MatSink, VecSink};
use crate::summary::{MeshReport, Report, SolverReport};
use crate::timestep::{Controller, Reason};
use mpi::collective::SystemOperation;
use mpi::topology::SimpleCommunicator;
use mpi::traits::*;
use petsc::{IndexSet, InsertMode, Matrix, Petsc, Snes, Vector};
use porofrac_mesh::{Field as MeshField, Mesh, Support};
use porofrac_physics::assembly::{
    assemble_boundary_jacobian, assemble_boundary_residual, assemble_interface_jacobian,
    assemble_interface_residual, assemble_jacobian, assemble_residual, visit_interface_points,
    ByNode, CellSet, DofValues, FacetSet, Field, InterfaceFields, InterfaceTerm, TimeLevel,
    TimeStep, VolumeTerm,
};
use porofrac_physics::fe::{FacetTabulation, Tabulation};
use porofrac_physics::kernels::cohesive::{response, CohesiveHistory};
use porofrac_physics::kernels::elasticity::von_mises;
use porofrac_physics::kernels::Tensor;
use porofrac_physics::materials::{
    Biot, Elastic, FluidAt, FluidLaw, Permeability, Poroelastic, PoroelasticParameters, Thermal,
};
use porofrac_physics::terms::{
    cell_darcy_velocity, cell_heat_flux, cell_poroelastic_stress, cell_thermal_stress,
    point_source_residual, BiotCoupling, BodyForce, ChannelStorage, Darcy, Elasticity, FixedStress,
    FluidFlux, FluidSource, HeatAdvection, HeatConduction, HeatFlux, HeatSource, HeatStorage,
    InitialStress, Storage, StrainRate, Supg, ThermalPressurization, ThermalStrain,
};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;
use std::time::Instant;

/// Field indices in the DOF map (T only with `[physics] heat = true`).
const U: usize = 0;
const P: usize = 1;
const T: usize = 2;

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

/// A point source located in its cell (the cell's vertex pressure or temperature DOFs carry it
/// with the P1 weights of `located`): of fluid (rate, m^3/s) or of heat (W).
struct PointSource {
    cell: usize,
    located: porofrac_physics::fe::LocatedPoint,
    rate: f64,
    function: crate::config::TimeFunction,
    /// The temperature of injected fluid (K), if given.
    temperature: Option<f64>,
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

/// A source placed on the mesh.
enum Placed {
    Point(PointSource),
    Group(GroupSource),
}

/// Places a source at `at` (case location `loc`) of `(rate, function, temperature)` on `mesh`:
/// in the cell holding its point, or over its group. The same on every rank (the mesh is
/// replicated), so an input error here is raised on every rank alike.
fn locate_source(
    case: &Case,
    mesh: &Mesh,
    at: &SourceAt,
    loc: &crate::config::Loc,
    (rate, function, temperature): (f64, &crate::config::TimeFunction, Option<f64>),
) -> Result<Placed, Fatal> {
    match at {
        SourceAt::Group(name) => {
            let group = mesh
                .group(name)
                .expect("groups were checked against the mesh");
            let measure = group_measure(mesh, group)?;
            if measure.is_nan() || measure <= 0.0 || group.dim + 1 < mesh.dim {
                return Err(Fatal::input(case.error_at(
                    loc,
                    format!("source group \"{name}\" needs facets or cells of positive size (it has dimension {})", group.dim),
                )));
            }
            Ok(Placed::Group(GroupSource {
                group: name.clone(),
                on_cells: group.dim == mesh.dim,
                measure,
                rate,
                function: function.clone(),
            }))
        }
        SourceAt::Point(x) => {
            let (cell, located) = find_cell(mesh, x).ok_or_else(|| {
                Fatal::input(case.error_at(
                    loc,
                    format!(
                        "source point ({}, {}, {}) is outside the mesh",
                        x[0], x[1], x[2]
                    ),
                ))
            })?;
            Ok(Placed::Point(PointSource {
                cell,
                located,
                rate,
                function: function.clone(),
                temperature,
            }))
        }
    }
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

/// What the solve of one time step sees that does not depend on the mesh's cracks: the case, the
/// volume terms (numbered by cell), the sources and the crack model.
struct Model<'a> {
    case: &'a Case,
    dim: usize,
    materials: &'a [Poroelastic],
    volume_terms: Vec<&'a dyn VolumeTerm>,
    fixed_stress: &'a dyn VolumeTerm,
    sources: &'a [PointSource],
    group_sources: &'a [GroupSource],
    /// The heat model, with `[physics] heat = true`.
    heat: Option<HeatModel<'a>>,
    cracks: Option<&'a crack::CrackModel>,
    /// Shortest cell edge (m), the scale of geometric tolerances.
    h_min: f64,
    /// Factor on the fluid mass-balance rows of the residual and the Jacobian (1 without
    /// cracks), so that Newton's norms weigh both equations alike: a volume rate per node (m^2/s
    /// in 2D) times E dt/h becomes a force per node (N/m) of the displacement error it reflects.
    p_scale: f64,
}

/// What `[physics] heat = true` adds to a [`Model`].
#[derive(Copy, Clone)]
struct HeatModel<'a> {
    /// The thermal material of each cell.
    thermal: &'a [Thermal],
    /// The initial and stress-free temperature T0 (K).
    t0: f64,
    /// The SUPG size of each cell (m); `None` with `[physics] supg = false`.
    supg_sizes: Option<&'a [f64]>,
    /// Point heat sources (power in `rate`, W) and heat spread over groups.
    sources: &'a [PointSource],
    group_sources: &'a [GroupSource],
    /// The fluid at (cell, T (K)), if a `fluid_table` makes mu_w or rho_w depend on T.
    fluid: Option<FluidAt<'a>>,
}

/// Everything numbered by the DOF map: rebuilt when a crack grows.
struct System {
    disc: Discretization,
    ghosts: Vec<usize>,
    jac: Matrix,
    /// The preconditioning matrix of the `fieldsplit` preset.
    pre: Option<Matrix>,
    /// The iterate (and, between steps, the state).
    x: Vector,
    is_u: IndexSet,
    is_p: IndexSet,
    /// The temperature rows (heat).
    is_t: Option<IndexSet>,
    lips: Lips,
    probes: Vec<ProbeDofs>,
    /// The pressure DOFs of each point source's cell.
    source_dofs: Vec<Vec<usize>>,
    /// The temperature DOFs of each point source's cell (heat; empty lists without).
    source_t_dofs: Vec<Vec<usize>>,
    /// The temperature DOFs of each point heat source's cell.
    heat_source_dofs: Vec<Vec<usize>>,
}

impl System {
    /// The DOF map, PETSc objects, crack lips and probes of `mesh` on the partition `cell_part`,
    /// with the point sources of fluid `sources` and of heat `heat_sources`. Collective.
    #[allow(clippy::too_many_arguments)]
    fn new(
        world: &SimpleCommunicator,
        petsc: &Petsc,
        case: &Case,
        mesh: Mesh,
        cell_part: Vec<usize>,
        sources: &[PointSource],
        heat_sources: &[PointSource],
        with_preconditioner: bool,
    ) -> Result<System, Fatal> {
        let dim = mesh.dim;
        let heat = case.physics.heat;
        let mut fields = vec![
            MeshField::new("displacement", dim, Support::AllNodes),
            MeshField::new("pressure", 1, Support::Vertices),
        ];
        if heat {
            fields.push(MeshField::new("temperature", 1, Support::Vertices));
        }
        let disc = Discretization::with_partition(world, mesh, cell_part, fields);
        let (dofs, rank) = (&disc.dofs, disc.rank);
        let ghosts = disc.ghosts();
        let jac = disc.matrix(petsc, 1)?;
        let pre = if with_preconditioner {
            Some(disc.matrix(petsc, 1)?)
        } else {
            None
        };
        let x = disc.ghosted_vector(petsc, &ghosts)?;
        let mut is_u = IndexSet::new_general(petsc, &dofs.field_owned_dofs(U, rank))?;
        let is_p = IndexSet::new_general(petsc, &dofs.field_owned_dofs(P, rank))?;
        let is_t = match heat {
            true => Some(IndexSet::new_general(
                petsc,
                &dofs.field_owned_dofs(T, rank),
            )?),
            false => None,
        };
        // The u split (nodes of `dim` interlaced rows) carries the rigid-body near-null space,
        // which PCFIELDSPLIT attaches to its sub-matrix for GAMG / BoomerAMG (DESIGN.md s.6).
        is_u.set_block_size(dim)?;
        is_u.compose_near_null_space(&disc.rigid_body_coordinates(petsc, U)?)?;
        let probes = agree(
            world,
            probes::resolve(case, &disc, U, Some(P), heat.then_some(T)),
        )?;
        let cell_dofs = |field: usize, list: &[PointSource]| -> Vec<Vec<usize>> {
            list.iter()
                .map(|s| {
                    let mut d = Vec::new();
                    if field < dofs.fields().len() {
                        dofs.cell_dofs(field, &disc.mesh, s.cell, &mut d);
                    }
                    d
                })
                .collect()
        };
        let source_dofs = cell_dofs(P, sources);
        let source_t_dofs = cell_dofs(T, sources);
        let heat_source_dofs = cell_dofs(T, heat_sources);
        let lips = Lips::new(&disc);
        Ok(System {
            disc,
            ghosts,
            jac,
            pre,
            x,
            is_u,
            is_p,
            is_t,
            lips,
            probes,
            source_dofs,
            source_t_dofs,
            heat_source_dofs,
        })
    }

    fn state(&self) -> Result<LocalValues, Fatal> {
        Ok(LocalValues::new(&self.x, &self.ghosts)?)
    }
}

/// The outcome of one attempt at a time step.
struct Attempt {
    /// SNES converged.
    converged: bool,
    newton: usize,
    report: SolverReport,
    /// The owned entries of the unconstrained residual at the solution, when asked for (the
    /// reactions on the momentum rows, the fluid balance of the constrained pressure rows).
    unconstrained: Option<Vec<f64>>,
    /// |F| at the first guess, without any pseudo-time term (mixed units, as SNES sees it).
    initial_norm: f64,
    /// The owned entries of the residual at the last iterate of a failed solve (as SNES sees
    /// it), when it can be evaluated there.
    failed_residual: Option<Vec<f64>>,
}

/// What the crack terms read of the interface elements.
#[derive(Copy, Clone)]
struct Faces<'a> {
    /// Cohesive history of the last accepted station, per interface point.
    history: &'a [CohesiveHistory],
    /// The time each interface element was split (s): 0 for the starting cracks, t_n for those
    /// split in the step [t_n, t_{n+1}].
    exposed: &'a [f64],
}

/// How [`solve_step`] solves: Newton as the options database says, Newton with the other line
/// search, or one pseudo-time step.
#[derive(Copy, Clone)]
enum Solve<'a> {
    Newton,
    /// The line search of the two in [`solver::NONLINEAR_NEWTON`]'s fallback pair (critical
    /// point `cp`, backtracking `bt`) that the database does not name: `cp` (the step length
    /// that makes F along the Newton direction orthogonal to it) carries a fresh face past the
    /// peak of its law, where backtracking on |F| stalls; `bt` gets a dry notch through its
    /// breakdown, where `cp` overshoots.
    OtherLineSearch,
    Pseudo(PseudoStep<'a>),
}

/// One pseudo-time step of [`relax_station`]: `solve_step` then solves
/// F(x) + c |diag J(x_0)| (x - x_ref) = 0, a damped Newton problem at the same time station.
#[derive(Copy, Clone)]
struct PseudoStep<'a> {
    /// The previous pseudo-time iterate (also the first guess).
    x_ref: &'a Vector,
    /// |diag J| at the start of the continuation (rows as SNES sees them).
    diagonal: &'a Vector,
    /// The inverse pseudo-time step c = 1/dtau (-), relative to `diagonal`.
    c: f64,
}

/// What every attempt at one time station shares.
#[derive(Copy, Clone)]
struct Station<'a, 'm> {
    petsc: &'a Petsc,
    model: &'a Model<'m>,
    /// The state at t_n, in the numbering of the system being solved.
    prev: &'a LocalValues,
    level: TimeStep,
    /// The station t_{n+1} (s).
    t: f64,
    faces: Faces<'a>,
    /// Whether the attempt keeps the unconstrained residual at the solution.
    want_unconstrained: bool,
}

/// Solves the step from `prev` (the state at t_n, in `sys`'s numbering) over `level` to time `t`
/// (s) into `sys.x`. Collective. A SNES that does not converge is an [`Attempt`] with
/// `converged = false`; a failing assembly or PETSc is an error.
fn solve_step(
    station: &Station<'_, '_>,
    sys: &mut System,
    residual_scale: &mut f64,
    how: Solve<'_>,
) -> Result<Attempt, Fatal> {
    let Station {
        petsc,
        model,
        prev,
        level,
        t,
        faces,
        want_unconstrained,
    } = *station;
    let case = model.case;
    let dim = model.dim;
    let t_theta = t - (1.0 - level.theta()) * level.dt();
    let System {
        disc,
        ghosts,
        jac,
        pre,
        x,
        is_u,
        is_p,
        is_t,
        lips,
        source_dofs,
        source_t_dofs,
        heat_source_dofs,
        ..
    } = sys;
    let (mesh, dofs, rank) = (&disc.mesh, &disc.dofs, disc.rank);
    let owned = dofs.owned_range(rank);
    let owned_cells = disc.owned_cells();
    let cells = MeshEntities::cells(mesh);
    let facets = MeshEntities::facets(mesh);
    let udofs = ByNode(|node, c| {
        dofs.dof(U, node, c)
            .expect("every node carries displacement")
    });
    let pdofs = ByNode(|node, _| dofs.dof(P, node, 0).expect("every vertex carries pressure"));
    let tdofs = ByNode(|node, _| {
        dofs.dof(T, node, 0)
            .expect("every vertex carries temperature")
    });
    let mut fe_fields = vec![Field::vector(dim, &udofs), Field::vertex_scalar(&pdofs)];
    if model.heat.is_some() {
        fe_fields.push(Field::vertex_scalar(&tdofs));
    }
    let set = CellSet {
        coords: &mesh.coords,
        topology: &cells,
        cells: &owned_cells,
    };
    let lip_set = lips.set(mesh);
    let lip_fields = InterfaceFields {
        u: fe_fields[U],
        p: Some(fe_fields[P]),
        t: fe_fields.get(T).copied(),
    };
    let crack_terms = model
        .cracks
        .map(|c| c.terms(t, faces.history, faces.exposed));
    let interface_terms: Vec<&dyn InterfaceTerm> =
        crack_terms.as_ref().map(|t| t.list()).unwrap_or_default();
    let interface_terms = interface_terms.as_slice();

    // Boundary loads: tractions at t_{n+1} (momentum is taken there), fluxes at t_{n+theta}.
    let mut loads = displacement_loads(case, disc, t);
    let mut cell_sources = Vec::new();
    for g in model.group_sources {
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
                owned_facets(disc, &g.group),
                Box::new(FluidFlux::new(move |_, _| -density)),
            ));
        }
    }
    // Heat: flux and convection conditions, heat spread over groups (facets: an inflow; cells: a
    // volume source, which the SUPG residual subtracts too).
    let mut heat_density: Vec<(&[usize], f64)> = Vec::new();
    if let Some(hm) = &model.heat {
        loads.extend(crate::heat::thermal_loads(case, disc, t_theta, (U, P, T)));
        for g in hm.group_sources {
            let density = g.rate * g.function.eval(t_theta) / g.measure;
            if g.on_cells {
                let cells = &mesh.group(&g.group).expect("checked").entities;
                heat_density.push((cells, density));
            } else {
                loads.push((
                    owned_facets(disc, &g.group),
                    Box::new(HeatFlux::new(move |_, _| -density)),
                ));
            }
        }
    }
    let heat_density = &heat_density;
    let heat_rate = move |c: usize, _: &[f64; 3]| -> f64 {
        heat_density
            .iter()
            .filter(|(cells, _)| cells.binary_search(&c).is_ok())
            .map(|(_, d)| d)
            .sum()
    };
    let heat_source = HeatSource::new(heat_rate);
    let supg = model.heat.and_then(|hm| {
        let (thermal, sizes) = (hm.thermal, hm.supg_sizes?);
        let supg = Supg::new(|c| thermal[c], move |c| sizes[c], heat_rate, gravity(case));
        Some(match hm.fluid {
            Some(f) => Box::new(supg.with_fluid(f)) as Box<dyn VolumeTerm>,
            None => Box::new(supg),
        })
    });
    let mut step_terms = model.volume_terms.clone();
    step_terms.extend(cell_sources.iter().map(|s| s as &dyn VolumeTerm));
    let mut jacobian_terms = model.volume_terms.clone();
    if model.heat.is_some() {
        step_terms.push(&heat_source);
    }
    if let Some(s) = &supg {
        step_terms.push(s.as_ref());
        jacobian_terms.push(s.as_ref());
    }
    // The heat injected fluid brings (sources with a temperature) and point heat sources.
    let injected = injected_heat(model, disc, source_t_dofs, t_theta);
    let heat_points = model.heat.map_or(&[][..], |hm| hm.sources);
    for bc in &case.fluid_bcs {
        if let FluidBcKind::FluidFlux(q) = bc.kind {
            let q = q * bc.function.eval(t_theta);
            loads.push((
                owned_facets(disc, &bc.group),
                Box::new(FluidFlux::new(move |_, _| q)),
            ));
        }
    }
    let (fixed, fixed_values) = constraints(case, disc, t);
    x.set_values(&fixed, &fixed_values, InsertMode::Insert)?;
    x.assemble()?;

    // R(x) without the constrained rows replaced: on the momentum rows, internal minus external
    // forces (what the reaction probes sum).
    let unconstrained = |xk: &Vector, f: &mut Vector| -> Result<(), String> {
        let e = |e: &dyn std::fmt::Display| e.to_string();
        let state = LocalValues::new(xk, ghosts).map_err(|x| e(&x))?;
        f.zero().map_err(|x| e(&x))?;
        let tl = || Some(TimeLevel::new(prev, level));
        let mut result =
            assemble_residual(&set, &fe_fields, &state, tl(), &step_terms, &mut VecSink(f))
                .map_err(|x| e(&x));
        if result.is_ok() && !interface_terms.is_empty() {
            result = assemble_interface_residual(
                &lip_set,
                lip_fields,
                &state,
                tl(),
                interface_terms,
                &mut VecSink(f),
            )
            .map_err(|x| e(&x));
        }
        for (mine, term) in &loads {
            if result.is_ok() {
                result = assemble_boundary_residual(
                    &facet_set(mesh, &facets, mine),
                    &fe_fields,
                    &state,
                    &[term.as_ref()],
                    &mut VecSink(f),
                )
                .map_err(|x| e(&x));
            }
        }
        for (s, sd) in model
            .sources
            .iter()
            .zip(source_dofs.iter())
            .chain(heat_points.iter().zip(heat_source_dofs.iter()))
        {
            if disc.cell_part[s.cell] == rank {
                let vals = point_source_residual(s.rate * s.function.eval(t_theta), &s.located);
                f.set_values(sd, &vals, InsertMode::Add)
                    .map_err(|x| e(&x))?;
            }
        }
        for (heat, td) in &injected {
            f.set_values(td, &heat.residual(td, &state), InsertMode::Add)
                .map_err(|x| e(&x))?;
        }
        // Assembly is collective: every rank gets here, even after a local failure.
        f.assemble().map_err(|x| e(&x))?;
        result
    };
    let p_rows = dofs.field_owned_range(P, rank);
    let p_scale = model.p_scale;
    // The pseudo-time shift c |diag J| and its reference iterate, owned entries.
    let shift = match &how {
        Solve::Pseudo(ps) => {
            let mut d = ps.diagonal.duplicate()?;
            d.copy_from(ps.diagonal)?;
            d.scale(ps.c)?;
            Some((
                d.with_array(|a| a.to_vec())?,
                ps.x_ref.with_array(|a| a.to_vec())?,
                d,
            ))
        }
        _ => None,
    };
    let residual = |xk: &Vector, f: &mut Vector| -> Result<(), String> {
        let e = |e: &dyn std::fmt::Display| e.to_string();
        unconstrained(xk, f)?;
        let start = owned.start;
        let xa = xk.with_array(|a| a.to_vec()).map_err(|x| e(&x))?;
        f.with_array_mut(|fa| {
            if p_scale != 1.0 {
                for v in &mut fa[p_rows.start - start..p_rows.end - start] {
                    *v *= p_scale;
                }
            }
            if let Some((d, x_ref, _)) = &shift {
                for (i, v) in fa.iter_mut().enumerate() {
                    *v += d[i] * (xa[i] - x_ref[i]);
                }
            }
            for (&d, &gv) in fixed.iter().zip(&fixed_values) {
                fa[d - start] = xa[d - start] - gv;
            }
            if rank == 0 && !fa.is_empty() && crate::faults::nan_residual(t) {
                fa[0] = f64::NAN;
            }
        })
        .map_err(|x| e(&x))
    };
    // The fixed-stress diagonal of the preconditioning matrix (it depends on dt only).
    let fixed_stress_diagonal = match pre {
        Some(_) => {
            let mut d = x.duplicate()?;
            d.zero()?;
            let tl = Some(TimeLevel::new(prev, level));
            let terms = [model.fixed_stress];
            let assembled =
                assemble_residual(&set, &fe_fields, prev, tl, &terms, &mut VecSink(&mut d));
            d.assemble()?;
            assembled.map_err(Fatal::runtime)?;
            Some(d)
        }
        None => None,
    };
    let row_scale = if p_scale != 1.0 {
        let mut l = x.duplicate()?;
        l.set(1.0)?;
        let start = owned.start;
        l.with_array_mut(|a| {
            for v in &mut a[p_rows.start - start..p_rows.end - start] {
                *v = p_scale;
            }
        })?;
        Some(l)
    } else {
        None
    };
    // The Jacobian, or with `diagonal` the preconditioning matrix, with the constraints imposed
    // symmetrically (and the mass-balance rows scaled by p_scale, then the pseudo-time shift).
    let assemble_matrix =
        |xk: &Vector, a: &mut Matrix, diagonal: Option<&Vector>| -> Result<(), String> {
            let e = |e: &dyn std::fmt::Display| e.to_string();
            let state = LocalValues::new(xk, ghosts).map_err(|x| e(&x))?;
            a.zero_entries().map_err(|x| e(&x))?;
            let tl = || Some(TimeLevel::new(prev, level));
            let mut result = assemble_jacobian(
                &set,
                &fe_fields,
                &state,
                tl(),
                &jacobian_terms,
                &mut MatSink(a),
            )
            .map_err(|x| e(&x));
            for (mine, term) in &loads {
                if result.is_ok() {
                    result = assemble_boundary_jacobian(
                        &facet_set(mesh, &facets, mine),
                        &fe_fields,
                        &state,
                        &[term.as_ref()],
                        &mut MatSink(a),
                    )
                    .map_err(|x| e(&x));
                }
            }
            for (heat, td) in &injected {
                if result.is_ok() {
                    result = a.add_values(td, td, &heat.jacobian()).map_err(|x| e(&x));
                }
            }
            if result.is_ok() && !interface_terms.is_empty() {
                result = assemble_interface_jacobian(
                    &lip_set,
                    lip_fields,
                    &state,
                    tl(),
                    interface_terms,
                    &mut MatSink(a),
                )
                .map_err(|x| e(&x));
            }
            a.assemble().map_err(|x| e(&x))?;
            result?;
            if let Some(d) = diagonal {
                a.add_to_diagonal(d).map_err(|x| e(&x))?;
            }
            if let Some(l) = &row_scale {
                a.scale_rows(l).map_err(|x| e(&x))?;
            }
            if let Some((_, _, d)) = &shift {
                a.add_to_diagonal(d).map_err(|x| e(&x))?;
            }
            a.zero_rows_columns(&fixed, 1.0, None, None)
                .map_err(|x| e(&x))
        };
    let jacobian = |xk: &Vector, a: &mut Matrix| assemble_matrix(xk, a, None);
    // Newton stops once |F| falls below 1e-12 of the largest initial residual seen (the scale of
    // the loads): the momentum and mass rows carry different units, and once the load is on, the
    // initial residual of a step is many orders below it, while the round-off floor of the
    // momentum rows grows with the internal forces (about 1e-13 of the load scale).
    let mut f0 = x.duplicate()?;
    residual(x, &mut f0).map_err(Fatal::runtime)?;
    let initial_norm = f0.norm2()?;
    *residual_scale = residual_scale.max(initial_norm);
    let atol = 1e-12 * *residual_scale;
    let mut snes = Snes::new(petsc)?;
    snes.set_tolerances(Some(atol), None, None, None, None)?;
    snes.set_function(None, residual)?;
    match pre.as_mut() {
        None => snes.set_jacobian(jac, jacobian)?,
        Some(pre) => snes.set_jacobian_with_preconditioner(jac, pre, |xk, a, p| {
            jacobian(xk, a)?;
            assemble_matrix(xk, p, fixed_stress_diagonal.as_ref())
        })?,
    }
    snes.set_from_options()?;
    match how {
        Solve::Newton => {}
        Solve::OtherLineSearch => {
            let other = if snes.line_search_type()? == "cp" {
                "bt"
            } else {
                "cp"
            };
            snes.set_line_search_type(other)?
        }
        // A pseudo-time step is one damped Newton step (Kelley & Keyes 1998).
        Solve::Pseudo(_) => snes.set_tolerances(Some(atol), None, None, Some(1), None)?,
    }
    {
        let mut ksp = snes.ksp()?;
        ksp.set_fieldsplit_is("u", is_u)?;
        ksp.set_fieldsplit_is("p", is_p)?;
        if let Some(is_t) = is_t {
            ksp.set_fieldsplit_is("T", is_t)?;
        }
    }
    snes.solve(x)
        .map_err(|e| Fatal::runtime(format!("t = {t:.6e} s: {e}")))?;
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
    drop(snes);
    x.ghost_update()?;
    let converged = report.converged_reason > 0;
    let unconstrained = if want_unconstrained && converged {
        unconstrained(x, &mut f0).map_err(Fatal::runtime)?;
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

/// The heat brought by each of this rank's point injections of fluid with a temperature, at
/// t_{n+theta} = `t_theta` (s), with the temperature DOFs of its cell (empty without heat).
fn injected_heat<'a>(
    model: &'a Model<'_>,
    disc: &Discretization,
    source_t_dofs: &'a [Vec<usize>],
    t_theta: f64,
) -> Vec<(crate::heat::InjectedHeat<'a>, &'a [usize])> {
    let Some(hm) = &model.heat else {
        return Vec::new();
    };
    model
        .sources
        .iter()
        .zip(source_t_dofs)
        .filter(|(s, _)| disc.cell_part[s.cell] == disc.rank)
        .filter_map(|(s, d)| {
            let temperature = s.temperature?;
            Some((
                crate::heat::InjectedHeat {
                    at: &s.located,
                    fluid_heat_capacity: hm.thermal[s.cell].fluid_heat_capacity(),
                    rate: s.rate * s.function.eval(t_theta),
                    temperature,
                },
                d.as_slice(),
            ))
        })
        .collect()
}

/// The facets `mine` of `mesh` (seen through `topology`) for a boundary assembly.
fn facet_set<'a>(
    mesh: &'a Mesh,
    topology: &'a MeshEntities<'a>,
    mine: &'a [usize],
) -> FacetSet<'a> {
    FacetSet {
        coords: &mesh.coords,
        topology,
        facets: mine,
    }
}

/// Pseudo-transient continuation (Kelley & Keyes 1998, "Psi-tc") of a station whose Newton
/// solve failed, at the same t and dt: from `start`, pseudo-time steps solve
/// F(x) + c |diag J| (x - x_k) = 0 by one damped Newton step each. The damped dynamics carries a
/// freshly split face past the peak of its law, where the line search of plain Newton stalls,
/// and it ends at an equilibrium of the same station: a crack event does not cut dt.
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
fn relax_station(
    station: &Station<'_, '_>,
    sys: &mut System,
    residual_scale: &mut f64,
    start: &Vector,
) -> Result<(Attempt, usize, usize), Fatal> {
    const MAX_STEPS: usize = 200;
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
    for _ in 0..MAX_STEPS {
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

/// Solves a station of a run with cracks: Newton; if it fails, Newton again from the same first
/// guess with the other line search ([`Solve::OtherLineSearch`]); if that fails too, the station
/// relaxed in pseudo-time ([`relax_station`]). Returns the last attempt and the Newton and Krylov
/// iterations of all of them. Without cracks (a linear problem), Newton alone. Collective.
fn solve_station(
    station: &Station<'_, '_>,
    sys: &mut System,
    residual_scale: &mut f64,
    say: impl Fn(&str),
) -> Result<(Attempt, usize, usize), Fatal> {
    let mut start = sys.x.duplicate()?;
    start.copy_from(&sys.x)?;
    let mut attempt = solve_step(station, sys, residual_scale, Solve::Newton)?;
    let (mut newton, mut krylov) = (attempt.newton, attempt.report.iterations);
    if attempt.converged || station.model.cracks.is_none() {
        return Ok((attempt, newton, krylov));
    }
    sys.x.copy_from(&start)?;
    sys.x.ghost_update()?;
    attempt = solve_step(station, sys, residual_scale, Solve::OtherLineSearch)?;
    (newton, krylov) = (newton + attempt.newton, krylov + attempt.report.iterations);
    if attempt.converged {
        return Ok((attempt, newton, krylov));
    }
    say(&format!(
        "porofrac: t = {:.6e} s: Newton failed ({}, with either line search), relaxing the station in pseudo-time",
        station.t, attempt.report.reason
    ));
    let (attempt, n, k) = relax_station(station, sys, residual_scale, &start)?;
    Ok((attempt, newton + n, krylov + k))
}

/// Solves the case's Biot problem over `[time]` and writes the time series. Collective.
///
/// With `[fracture]`, each time station is solved, the crack tips are checked against the
/// Rankine criterion, violating tips are split and the same station is solved again from the
/// state at t_n on the new mesh, until no tip violates it (DESIGN.md s.3): a crack may advance
/// several elements within one step, and crack events never change the time step. A station
/// whose Newton solve fails is solved again at the same t with the other line search, then in
/// pseudo-time ([`solve_station`]); only if that fails too is dt cut in halves (at most 8 times).
///
/// With `restart`, the run continues from that checkpoint (see [`crate::checkpoint`]). A
/// SIGINT or SIGTERM caught by `signals` ends the run after the current step with a checkpoint:
/// then the result is `None`.
pub fn run(
    world: &SimpleCommunicator,
    petsc: &Petsc,
    case: &Case,
    mesh: Mesh,
    out_dir: &Path,
    quiet: bool,
    (restart, signals): (Option<&Path>, &Signals),
) -> Result<Option<Report>, Fatal> {
    let start = Instant::now();
    let time = case.time.as_ref().expect("model biot has [time]");
    let mut mesh = mesh;
    agree(world, crack::insert_cracks(case, &mut mesh))?;
    let dim = mesh.dim;
    let h_min = mesh.stats().min_edge;
    let nranks = world.size() as usize;
    let cell_part = agree(
        world,
        porofrac_mesh::partition_cells(&mesh, nranks).map_err(Fatal::input),
    )?;
    let materials = agree(world, per_cell(case, &mesh, poroelastic))?;
    let rank = world.rank() as usize;
    if rank == 0 && !quiet {
        println!(
            "porofrac: {}",
            materials[0].describe().replace('\n', "\n  ")
        );
    }
    let mut cracks = agree(world, CrackModel::new(case, &mesh, &materials[0], h_min))?;
    if let Some(w) = cracks.as_ref().and_then(|c| c.warning.as_ref()) {
        if rank == 0 {
            eprintln!("porofrac: warning: {w}");
        }
    }

    // Point sources, located once (every rank finds the same cell; its owner adds the load), and
    // sources spread evenly over a group of facets (as an inflow) or cells (as a volume source):
    // of fluid, and of heat.
    let (mut sources, mut group_sources) = (Vec::new(), Vec::new());
    for s in &case.sources {
        let source = (s.rate, &s.function, s.temperature);
        match locate_source(case, &mesh, &s.at, &s.loc, source)? {
            Placed::Point(p) => {
                if cracks.is_some() {
                    let SourceAt::Point(x) = &s.at else {
                        unreachable!("a point source")
                    };
                    agree(world, crack::check_injection(case, &mesh, &s.loc, x))?;
                }
                sources.push(p);
            }
            Placed::Group(g) => group_sources.push(g),
        }
    }
    let (mut heat_sources, mut heat_group_sources) = (Vec::new(), Vec::new());
    for s in &case.heat_sources {
        match locate_source(case, &mesh, &s.at, &s.loc, (s.power, &s.function, None))? {
            Placed::Point(p) => heat_sources.push(p),
            Placed::Group(g) => heat_group_sources.push(g),
        }
    }

    // The volume terms, numbered by cell (a split renumbers no cell).
    let g = gravity(case);
    let mat = |c: usize| materials[c];
    let elastic = Elasticity::new(|c| materials[c].drained());
    let coupling = BiotCoupling::new(mat);
    let storage = Storage::new(mat);
    let strain_rate = StrainRate::new(mat);
    // The fluid's mu_w(T) and rho_w(T) of `fluid_table`, by material (heat only).
    let laws: Vec<FluidLaw> = case.materials.iter().map(crate::heat::fluid_law).collect();
    let law_of = per_cell(case, &mesh, |m| {
        Ok(case
            .materials
            .iter()
            .position(|x| std::ptr::eq(x, m))
            .unwrap_or(0))
    })?;
    let fluid_at = |c: usize, t: f64| laws[law_of[c]].at(t);
    let fluid: Option<FluidAt> = laws
        .iter()
        .any(FluidLaw::depends_on_temperature)
        .then_some(&fluid_at);
    let darcy = Darcy::new(mat, g);
    let darcy_t = fluid.map(|f| Darcy::new(mat, g).with_fluid(T, f));
    let weight = BodyForce::gravity(|c| materials[c].bulk_density(), g);
    let mut volume_terms: Vec<&dyn VolumeTerm> = vec![&elastic, &coupling, &storage, &strain_rate];
    match &darcy_t {
        Some(d) => volume_terms.push(d),
        None => volume_terms.push(&darcy),
    }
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
    // Heat: the energy balance and the thermal couplings (SUPG is built per step, with the step's
    // heat sources in its strong residual).
    let thermal = match case.physics.heat {
        true => agree(
            world,
            per_cell(case, &mesh, |m| crate::heat::thermal(m, &poroelastic(m)?)),
        )?,
        false => Vec::new(),
    };
    if rank == 0 && !quiet && !thermal.is_empty() {
        println!("porofrac: {}", thermal[0].describe());
    }
    let t0 = case.initial.temperature.unwrap_or(0.0);
    if let (Some(cm), Some(first)) = (cracks.as_mut(), thermal.first()) {
        cm.heat = Some((first.fluid_heat_capacity(), first.fluid_expansion()));
        // the channel's fluid is cell 0's, as its viscosity
        let law = &laws[law_of[0]];
        cm.fluid = law.depends_on_temperature().then(|| law.clone());
    }
    let th = |c: usize| thermal[c];
    let heat_storage = HeatStorage::new(th);
    let conduction = HeatConduction::new(th);
    let advection = HeatAdvection::new(th, g);
    let advection_t = fluid.map(|f| HeatAdvection::new(th, g).with_fluid(f));
    let thermal_strain = ThermalStrain::new(th, t0);
    let pressurization = ThermalPressurization::new(th);
    if case.physics.heat {
        volume_terms.extend([
            &heat_storage as &dyn VolumeTerm,
            &conduction,
            match &advection_t {
                Some(a) => a as &dyn VolumeTerm,
                None => &advection,
            },
            &thermal_strain,
            &pressurization,
        ]);
    }
    let supg_sizes = match case.physics.heat && case.physics.supg {
        true => crate::heat::cell_sizes(&mesh),
        false => Vec::new(),
    };
    let fixed_stress = FixedStress::new(mat);
    let model = Model {
        case,
        dim,
        materials: &materials,
        volume_terms,
        fixed_stress: &fixed_stress,
        sources: &sources,
        group_sources: &group_sources,
        heat: case.physics.heat.then_some(HeatModel {
            thermal: &thermal,
            t0,
            supg_sizes: case.physics.supg.then_some(&supg_sizes[..]),
            sources: &heat_sources,
            group_sources: &heat_group_sources,
            fluid,
        }),
        cracks: cracks.as_ref(),
        h_min,
        p_scale: match &cracks {
            Some(_) => materials[0].drained().young() * time.dt / h_min,
            None => 1.0,
        },
    };

    solver::apply_options(
        if cracks.is_some() {
            solver::NONLINEAR_NEWTON
        } else {
            solver::LINEAR_NEWTON
        },
        &solver::preset_options_for(case.solver.preset.as_str(), case.physics.heat),
        &case.petsc_options(),
    )?;
    let with_preconditioner = solver::schur_from_preconditioning_matrix()?;
    // A restart: the checkpoint's bookkeeping, checked against this case, its mesh and the
    // number of ranks, and its splits made again, in order (the same numbering as before).
    let case_hash = agree(world, checkpoint::case_hash(&case.path, &case.mesh.file))?;
    let mut resumed = match restart {
        Some(path) => {
            let mut reader = checkpoint::Reader::open(world, petsc, path)?;
            let json = reader.state(world, petsc)?;
            let state = RunState::parse(&json, path, &case_hash, nranks);
            let state = agree(world, state)?;
            for batch in &state.book.splits {
                agree(world, mesh.split_facets(batch).map_err(Fatal::runtime))?;
            }
            Some((state, reader))
        }
        None => None,
    };
    let mut sys = System::new(
        world,
        petsc,
        case,
        mesh,
        cell_part,
        &sources,
        &heat_sources,
        with_preconditioner,
    )?;
    let need_residual = probes::need_residual(&sys.probes);

    // Initial state: u = 0, p from [initial]; or the checkpoint's.
    let mut older: Option<(Vector, f64)> = None;
    if let Some((state, reader)) = resumed.as_mut() {
        reader.vector_into(world, petsc, "x", &mut sys.x)?;
        sys.x.ghost_update()?;
        if let Some(dt) = state.older_dt {
            let mut v = sys.x.duplicate()?;
            reader.vector_into(world, petsc, "older", &mut v)?;
            older = Some((v, dt));
        }
    } else {
        let (dofs, mesh) = (&sys.disc.dofs, &sys.disc.mesh);
        let (p_rows, p_vals): (Vec<usize>, Vec<f64>) = dofs
            .owned_nodes(rank)
            .iter()
            .filter_map(|&n| {
                dofs.dof(P, n, 0)
                    .filter(|_| mesh.parent(n) == n)
                    .map(|d| (d, case.initial.pore_pressure_at(mesh.coords[n])))
            })
            .unzip();
        sys.x.set_values(&p_rows, &p_vals, InsertMode::Insert)?;
        if case.physics.heat {
            let t_rows: Vec<usize> = dofs
                .owned_nodes(rank)
                .iter()
                .filter(|&&n| mesh.parent(n) == n)
                .filter_map(|&n| dofs.dof(T, n, 0))
                .collect();
            sys.x
                .set_values(&t_rows, &vec![t0; t_rows.len()], InsertMode::Insert)?;
        }
        sys.x.assemble()?;
        sys.x.ghost_update()?;
    }
    let npts = sys.lips.set(&sys.disc.mesh).rule().len();
    // Cohesive history per interface point; pre-existing cracks are fully separated.
    let mut history: Vec<CohesiveHistory> = match &cracks {
        Some(c) => vec![crack::separated(&c.law); sys.disc.mesh.crack_faces().len() * npts],
        None => Vec::new(),
    };
    // When each interface element was split (s): the starting cracks at t = 0.
    let mut exposed: Vec<f64> = match &cracks {
        Some(_) => vec![0.0; sys.disc.mesh.crack_faces().len()],
        None => Vec::new(),
    };
    if let Some((_, reader)) = resumed.as_mut() {
        let n = history.len();
        let (d_max, slip) = (
            reader.array(world, petsc, "d_max", n)?,
            reader.array(world, petsc, "slip_plastic", n)?,
        );
        history = d_max
            .iter()
            .zip(&slip)
            .map(|(&d_max, &slip_plastic)| CohesiveHistory {
                d_max,
                slip_plastic,
            })
            .collect();
        exposed = reader.array(world, petsc, "exposed", exposed.len())?;
    }
    // The tips the case starts with name the crack_length_<k> columns (k = 0, 1, ...).
    let tips: Vec<usize> = sys
        .disc
        .mesh
        .crack_tips()
        .iter()
        .map(|t| t.vertex)
        .collect();
    // Where the fluid enters: the first point source, or else a pore pressure held on a physical
    // point (a pressure-controlled wellbore).
    let injection_at = case
        .sources
        .iter()
        .find_map(|s| match &s.at {
            SourceAt::Point(x) => Some(*x),
            SourceAt::Group(_) => None,
        })
        .or_else(|| {
            let mesh = &sys.disc.mesh;
            case.fluid_bcs
                .iter()
                .filter(|b| matches!(b.kind, FluidBcKind::PorePressure(_)))
                .find_map(|b| match mesh.group(&b.group) {
                    Some(g) if g.dim == 0 && g.entities.len() == 1 => {
                        Some(mesh.coords[g.entities[0]])
                    }
                    _ => None,
                })
        });

    let mut results = match &resumed {
        Some((state, _)) => {
            Results::reopen(world, petsc, &sys.disc, out_dir, &case.name, &state.output)?
        }
        None => Results::create(world, petsc, &sys.disc, out_dir, &case.name)?,
    };
    let mut columns: Vec<String> = Vec::new();
    if cracks.is_some() {
        if injection_at.is_some() {
            columns.push("injection_pressure".into());
        }
        columns.push("crack_length".into());
        columns.extend((0..tips.len()).map(|k| format!("crack_length_{k}")));
        columns.extend((0..tips.len()).map(|k| format!("open_length_{k}")));
        if injection_at.is_some() {
            columns.push("mouth_opening".into());
        }
        columns.extend(["splits".into(), "resolves".into()]);
    }
    columns.extend(case.probes.iter().map(|p| p.name.clone()));
    // With adaptive steps the last column says why each step has its size.
    if time.adapt.is_some() {
        columns.push("dt_reason".into());
    }
    let mut history_csv = match &resumed {
        Some((state, _)) => History::reopen(world, out_dir, &columns, state.history_rows)?,
        None => History::create(world, out_dir, &columns)?,
    };
    if resumed.is_none() {
        write_fields(world, &mut results, &model, &sys, &history, 0.0)?;
    }

    let nsteps = (time.t_end / time.dt - 1e-9).ceil() as usize;
    let mut progress = Progress::new(rank, quiet, time.adapt.is_none().then_some(nsteps));
    let mut last = SolverReport::default();
    // `older` is the state one accepted step back and that step's dt (runs with cracks or
    // adaptive steps), read above on a restart with the rest of the bookkeeping.
    let mut book = match resumed.take() {
        Some((state, _)) => {
            if rank == 0 && !quiet {
                println!(
                    "porofrac: restarting at t = {:.6e} s after {} steps from {}",
                    state.book.t,
                    state.book.step,
                    restart
                        .map(Path::display)
                        .expect("resumed from a checkpoint")
                );
            }
            // the case's [time] may have changed (a restart is not refused for it)
            let mut book = state.book;
            book.controller = match (book.controller.take(), time.adapt) {
                (Some(c), Some(a)) => Some(c.with_settings(a)),
                (None, Some(a)) => Some(Controller::new(a, time.dt)),
                (_, None) => None,
            };
            book
        }
        None => Bookkeeping {
            t: 0.0,
            step: 0,
            newton_total: 0,
            krylov_total: 0,
            residual_scale: 0.0,
            splits: Vec::new(),
            tips,
            controller: time.adapt.map(|a| Controller::new(a, time.dt)),
            extremes: FieldExtremes::new(world, &sys, if case.physics.heat { 3 } else { 2 })?,
            mass: MassBalance::default(),
            energy: EnergyBalance::default(),
            splits_per_step: Vec::new(),
            capped_stations: 0,
            nucleations: Vec::new(),
            remeshed: false,
        },
    };
    let (mut checkpoints, mut last_checkpoint) = (0usize, Instant::now());
    // A checkpoint of the state `x` (and `older`) with the bookkeeping as it stands, the rows of
    // history.csv and the output index; counts this run's checkpoints. Collective.
    let mut save_checkpoint =
        |book: &Bookkeeping,
         (x, older): (&Vector, &Option<(Vector, f64)>),
         (history_rows, output): (usize, String),
         interface: (&[CohesiveHistory], &[f64])| {
            checkpoints += 1;
            let state = RunState {
                case_hash: case_hash.clone(),
                ranks: nranks,
                older_dt: older.as_ref().map(|o| o.1),
                history_rows,
                output,
                book,
            };
            let vectors = (x, older.as_ref().map(|o| &o.0));
            state.save(world, petsc, out_dir, vectors, interface, checkpoints)
        };
    while book.t < time.t_end * (1.0 - 1e-12) {
        book.step += 1;
        let t_before = book.t;
        // The station: the next multiple of dt, or with adaptive steps the controller's step,
        // landing on the next output time or t_end.
        let stop = time
            .output_times
            .iter()
            .copied()
            .find(|&to| to > book.t * (1.0 + 1e-12))
            .unwrap_or(time.t_end);
        let (mut t_station, mut reason) = match &book.controller {
            None => ((book.step as f64 * time.dt).min(time.t_end), Reason::Fixed),
            Some(c) => {
                let (dt, reason) = c.step_from(book.t, stop);
                (
                    if reason == Reason::Output {
                        stop
                    } else {
                        book.t + dt
                    },
                    reason,
                )
            }
        };
        // The step in use: the station's, halved on each Newton failure, doubled back after each
        // success (never past the station).
        let mut cuts = 0usize;
        let mut dt_sub = t_station - book.t;
        // Splits and re-solves since the last accepted (sub-)step: a split made in an attempt
        // that then failed stays (the crack exists), and counts for the step that passes.
        let (mut resolves, mut splits) = (0usize, 0usize);
        // Set when the run cannot go on (then the state is the last accepted one).
        let mut stalled: Option<String> = None;
        while book.t < t_station * (1.0 - 1e-12) {
            let dt = dt_sub.min(t_station - book.t);
            let t = if dt == t_station - book.t {
                t_station
            } else {
                book.t + dt
            };
            let level = TimeStep::new(dt, time.theta).map_err(Fatal::input)?;
            let mut prev_x = sys.x.duplicate()?;
            prev_x.copy_from(&sys.x)?;
            prev_x.ghost_update()?;
            // The first guess: the state at t_n extrapolated linearly from t_{n-1} (Newton on
            // the cubic law converges much faster from it than from the state at t_n).
            if let Some((old, dt_old)) = &older {
                sys.x.axpy(dt / dt_old, &prev_x)?;
                sys.x.axpy(-dt / dt_old, old)?;
                sys.x.ghost_update()?;
            }
            let (mut station_newton, mut station_krylov) = (0usize, 0usize);
            let attempt = loop {
                let prev = LocalValues::new(&prev_x, &sys.ghosts)?;
                let station = Station {
                    petsc,
                    model: &model,
                    prev: &prev,
                    level,
                    t,
                    faces: Faces {
                        history: &history,
                        exposed: &exposed,
                    },
                    want_unconstrained: need_residual || cracks.is_some() || case.physics.heat,
                };
                let (attempt, newton, krylov) =
                    solve_station(&station, &mut sys, &mut book.residual_scale, |line| {
                        if rank == 0 && !quiet {
                            println!("{line}");
                        }
                    })?;
                book.newton_total += newton;
                book.krylov_total += krylov;
                station_newton += newton;
                station_krylov += krylov;
                if !attempt.converged {
                    break attempt;
                }
                let Some(cm) = &cracks else {
                    break attempt;
                };
                let stresses = tip_stresses(world, &sys.disc, |cells| {
                    effective_stresses(&model, &sys, cells)
                })?;
                let mut split = crack::rankine_splits(&sys.disc.mesh, cm, &stresses);
                let nucleus = crack::nucleation_split(world, &sys.disc, cm, |cells| {
                    effective_stresses(&model, &sys, cells)
                })?;
                if let Some(n) = &nucleus {
                    split.push(n.facet.clone());
                }
                if split.is_empty() {
                    break attempt;
                }
                if resolves == cm.max_resolves {
                    book.capped_stations += 1;
                    if rank == 0 {
                        eprintln!(
                            "porofrac: warning: t = {t:.6e} s: {} tips still violate the tensile strength after {resolves} re-solves of the station (the cap); going on",
                            split.len()
                        );
                    }
                    break attempt;
                }
                if let Some(n) = &nucleus {
                    let (a, b) = (
                        sys.disc.mesh.coords[n.facet[0]],
                        sys.disc.mesh.coords[n.facet[1]],
                    );
                    let at = [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])];
                    if rank == 0 && !quiet {
                        println!(
                            "porofrac: t = {t:.6e} s: a crack nucleates at ({:.4e}, {:.4e}) m, normal effective stress {:.4e} Pa",
                            at[0], at[1], n.normal_stress
                        );
                    }
                    book.nucleations.push(serde_json::json!({
                        "time": t,
                        "at": at,
                        "normal_stress": n.normal_stress,
                    }));
                }
                // Split, rebuild, and solve the station again from the state at t_n.
                let mut mesh = sys.disc.mesh.clone();
                let report = agree(world, mesh.split_facets(&split).map_err(Fatal::runtime))?;
                book.splits.push(split.clone());
                for tip in book.tips.iter_mut() {
                    if let Some(e) = split.iter().find(|e| e.contains(tip)) {
                        *tip = if e[0] == *tip { e[1] } else { e[0] };
                    }
                }
                let mut new_sys = System::new(
                    world,
                    petsc,
                    case,
                    mesh,
                    sys.disc.cell_part.clone(),
                    &sources,
                    &heat_sources,
                    with_preconditioner,
                )?;
                let mut new_prev = new_sys.x.duplicate()?;
                crack::transfer(
                    world,
                    &sys.disc,
                    &new_sys.disc,
                    &report.copies,
                    &prev_x,
                    &mut new_prev,
                )?;
                crack::transfer(
                    world,
                    &sys.disc,
                    &new_sys.disc,
                    &report.copies,
                    &sys.x,
                    &mut new_sys.x,
                )?;
                if let Some((old, _)) = older.as_mut() {
                    let mut moved = new_sys.x.duplicate()?;
                    crack::transfer(
                        world,
                        &sys.disc,
                        &new_sys.disc,
                        &report.copies,
                        old,
                        &mut moved,
                    )?;
                    *old = moved;
                }
                let n_faces = new_sys.disc.mesh.crack_faces().len();
                history.resize(n_faces * npts, cm.law.fresh_history());
                exposed.resize(n_faces, book.t);
                sys = new_sys;
                prev_x = new_prev;
                book.remeshed = true;
                resolves += 1;
                splits += split.len();
            };
            if !attempt.converged {
                // A run that cannot go on: what failed and where, and a checkpoint of the last
                // accepted state to continue from (exit 3).
                let give_up = |why: String| {
                    format!(
                        "t = {t:.6e} s: {why}: {}",
                        newton_failure(world, &sys, &attempt)
                    )
                };
                if let Some(c) = book.controller.as_mut() {
                    // The controller cuts the step (the station moves with it).
                    if c.diverged(dt).is_err() {
                        let dt_min = time.adapt.map_or(0.0, |a| a.dt_min);
                        stalled = Some(give_up(format!(
                            "the step {dt:.3e} s cannot be cut below dt_min = {dt_min:.3e} s"
                        )));
                        sys.x.copy_from(&prev_x)?;
                        break;
                    }
                    let (dt_next, why) = c.step_from(book.t, stop);
                    (t_station, reason, dt_sub) = (book.t + dt_next, why, dt_next);
                    sys.x.copy_from(&prev_x)?;
                    sys.x.ghost_update()?;
                    if rank == 0 && !quiet {
                        println!(
                            "porofrac: t = {t:.6e} s: Newton diverged ({}), cutting dt to {dt_next:.3e} s",
                            attempt.report.reason
                        );
                    }
                    continue;
                }
                cuts += 1;
                dt_sub = dt / 2.0;
                if cuts > 8 {
                    stalled = Some(give_up(format!("dt was cut 8 times to {dt:.3e} s")));
                    sys.x.copy_from(&prev_x)?;
                    break;
                }
                sys.x.copy_from(&prev_x)?;
                sys.x.ghost_update()?;
                if rank == 0 && !quiet {
                    println!(
                        "porofrac: t = {t:.6e} s: Newton diverged ({}), cutting dt to {:.3e} s",
                        attempt.report.reason,
                        dt / 2.0
                    );
                }
                continue;
            }
            // With adaptive steps, the step's error decides: a rejected step is solved again,
            // shorter (never one where the crack grew: see crate::timestep).
            if let Some(c) = book.controller.as_mut() {
                let err = match &older {
                    Some((old, dt_old)) => Some(book.extremes.step_error(
                        world,
                        &sys,
                        (&prev_x, old),
                        (dt, *dt_old, c.tolerance()),
                    )?),
                    None => None,
                };
                if !c.converged(dt, err, splits > 0, attempt.newton) {
                    let (dt_next, why) = c.step_from(book.t, stop);
                    if rank == 0 && !quiet {
                        println!(
                            "porofrac: t = {t:.6e} s: step error {:.3} of the tolerance, solving again with dt = {dt_next:.3e} s",
                            err.unwrap_or(0.0)
                        );
                    }
                    (t_station, reason, dt_sub) = (book.t + dt_next, why, dt_next);
                    sys.x.copy_from(&prev_x)?;
                    sys.x.ghost_update()?;
                    continue;
                }
            }
            // The station is accepted: the energy balance and the cohesive history move on.
            let state = sys.state()?;
            if model.heat.is_some() {
                let prev = LocalValues::new(&prev_x, &sys.ghosts)?;
                book.energy.step(
                    world,
                    &model,
                    &sys,
                    &state,
                    &prev,
                    level,
                    t,
                    Faces {
                        history: &history,
                        exposed: &exposed,
                    },
                    attempt.unconstrained.as_deref(),
                )?;
            }
            if let Some(cm) = &cracks {
                let prev = LocalValues::new(&prev_x, &sys.ghosts)?;
                update_history(&sys, cm, &state, &mut history)?;
                book.mass.step(
                    world,
                    &model,
                    &sys,
                    &state,
                    &prev,
                    level,
                    t,
                    &exposed,
                    attempt.unconstrained.as_deref(),
                )?;
                book.splits_per_step.push(splits);
            }
            // Newton and Krylov iterations of the station, re-solves included.
            let mut row = vec![t, dt, station_newton as f64, station_krylov as f64];
            if cracks.is_some() {
                row.extend(crack_columns(
                    world,
                    &model,
                    &sys,
                    &state,
                    injection_at,
                    &book.tips,
                )?);
                row.extend([splits as f64, resolves as f64]);
            }
            row.extend(probes::values(
                world,
                &sys.disc,
                &sys.probes,
                &state,
                attempt.unconstrained.as_deref(),
            ));
            let why = [reason.name()];
            history_csv.row(
                world,
                &row,
                if book.controller.is_some() { &why } else { &[] },
            )?;
            last = attempt.report;
            book.t = t;
            book.extremes.update(world, &sys)?;
            if cracks.is_some() || book.controller.is_some() {
                older = Some((prev_x, dt));
            }
            (resolves, splits) = (0, 0);
            if cuts > 0 {
                cuts -= 1;
                dt_sub *= 2.0;
            }
        }
        if let Some(msg) = stalled {
            // the station was not reached: a restart tries it again
            book.step -= 1;
            sys.x.ghost_update()?;
            let path = save_checkpoint(
                &book,
                (&sys.x, &older),
                (history_csv.rows(), results.document()),
                (&history, &exposed),
            )?;
            progress.finish();
            results.close()?;
            return Err(Fatal::stalled(format!(
                "{msg}. The state at t = {:.6e} s is in {}: porofrac run {} --restart {} continues from it (after changing [time] or [solver] if needed)",
                book.t,
                path.display(),
                case.path.display(),
                path.display()
            )));
        }
        let t = t_station;
        let is_output = time
            .output_every
            .is_some_and(|k| book.step.is_multiple_of(k))
            || time
                .output_times
                .iter()
                .any(|&to| (to - t).abs() <= 1e-9 * to.abs().max(time.dt))
            || t >= time.t_end * (1.0 - 1e-12);
        if is_output {
            // the output mesh follows the splits made since the last output
            if book.remeshed {
                results.remesh(&sys.disc)?;
                book.remeshed = false;
            }
            write_fields(world, &mut results, &model, &sys, &history, t)?;
        }
        progress.step(
            book.step,
            t,
            t - t_before,
            book.newton_total,
            book.krylov_total,
            is_output,
        );

        // A checkpoint when one is due or a signal asked for it (then the run stops here).
        let signalled = signals.stop_requested(world);
        let due = match case.output.checkpoint_every {
            Some(CheckpointEvery::Steps(k)) => book.step.is_multiple_of(k),
            Some(CheckpointEvery::WallClock(s)) => {
                let mut due = u8::from(last_checkpoint.elapsed().as_secs_f64() >= s);
                world.process_at_rank(0).broadcast_into(&mut due);
                due == 1
            }
            None => false,
        };
        if (signalled || due) && t < time.t_end * (1.0 - 1e-12) {
            let path = save_checkpoint(
                &book,
                (&sys.x, &older),
                (history_csv.rows(), results.document()),
                (&history, &exposed),
            )?;
            last_checkpoint = Instant::now();
            if signalled {
                progress.finish();
                results.close()?;
                if rank == 0 {
                    eprintln!(
                        "porofrac: stopped by a signal at t = {t:.6e} s after {} steps; continue with: porofrac run {} --restart {}",
                        book.step,
                        case.path.display(),
                        path.display()
                    );
                }
                return Ok(None);
            }
        }
    }
    progress.finish();
    results.close()?;
    let n_global = sys.disc.dofs.n_global();
    let Bookkeeping {
        step,
        newton_total,
        krylov_total,
        ..
    } = book;
    if rank == 0 && !quiet {
        println!(
            "porofrac: {n_global} DOFs on {} ranks, {step} steps to t = {:.6e} s: {newton_total} Newton and {krylov_total} Krylov iterations ({} + {})",
            sys.disc.nranks, time.t_end, last.ksp_type, last.pc_type
        );
    }
    let fracture = cracks.as_ref().map(|_| {
        let mut distribution = BTreeMap::new();
        for &s in &book.splits_per_step {
            *distribution.entry(s.to_string()).or_insert(0usize) += 1;
        }
        serde_json::json!({
            "faces": sys.disc.mesh.crack_faces().len(),
            "splits": book.splits_per_step.iter().sum::<usize>(),
            "steps_by_splits": distribution,
            "stations_at_resolve_cap": book.capped_stations,
            "nucleations": book.nucleations,
            "mass_balance": book.mass.report(),
        })
    });
    let mesh = &sys.disc.mesh;
    Ok(Some(Report {
        dofs: n_global,
        mesh: MeshReport {
            kind: mesh.cells.kind.name().to_string(),
            nodes: mesh.coords.len(),
            cells: mesh.cells.len(),
        },
        cells_assembled: sys.disc.owned_cells().len(),
        assembly_mallocs: sys.jac.info()?.mallocs,
        solver: last,
        solution: None,
        errors: None,
        crack: None,
        fracture,
        heat: model
            .heat
            .is_some()
            .then(|| serde_json::json!({ "energy_balance": book.energy.report() })),
        timings: vec![("time_loop".to_string(), start.elapsed().as_secs_f64())],
    }))
}

/// The time loop's progress: what a checkpoint keeps of it besides the state vectors and the
/// per-interface arrays.
#[derive(Serialize, Deserialize)]
struct Bookkeeping {
    /// The time reached (s) and the steps taken to it.
    t: f64,
    step: usize,
    newton_total: usize,
    krylov_total: usize,
    /// The largest initial residual so far (Newton's tolerance is relative to it).
    residual_scale: f64,
    /// The facets split, batch by batch, in the numbering of the mesh of their time (a
    /// checkpoint's mesh is the case's with these splits made again).
    splits: Vec<Vec<Vec<usize>>>,
    /// The crack tips (vertices).
    tips: Vec<usize>,
    /// The time step controller (adaptive steps).
    controller: Option<Controller>,
    /// Each field's smallest and largest value so far, the range the step error is measured on.
    extremes: FieldExtremes,
    mass: MassBalance,
    energy: EnergyBalance,
    splits_per_step: Vec<usize>,
    capped_stations: usize,
    /// Cracks nucleated away from the existing ones: time, place, normal stress (summary.json).
    nucleations: Vec<serde_json::Value>,
    /// Whether the mesh has split since the last output step.
    remeshed: bool,
}

/// A checkpoint's `/run/state` (see [`crate::checkpoint`]): the loop's [`Bookkeeping`] `B` (a
/// reference when written) and what ties it to the run.
#[derive(Serialize, Deserialize)]
struct RunState<B> {
    /// [`checkpoint::case_hash`] of the case file and its mesh file.
    case_hash: String,
    /// The number of ranks (the vectors are in their DOF numbering).
    ranks: usize,
    /// The step (s) from the state one step back to the state (`/vectors/older`).
    older_dt: Option<f64>,
    /// The rows of history.csv written.
    history_rows: usize,
    /// The output index ([`Results::document`]).
    output: String,
    book: B,
}

impl RunState<Bookkeeping> {
    /// The bookkeeping in `json`, read from the checkpoint `path`, checked against this run's
    /// inputs and number of ranks.
    fn parse(json: &str, path: &Path, case_hash: &str, ranks: usize) -> Result<Self, Fatal> {
        let at = path.display();
        let state: Self = serde_json::from_str(json).map_err(|e| {
            Fatal::input(format!("--restart {at}: not a porofrac checkpoint ({e})"))
        })?;
        if state.case_hash != case_hash {
            return Err(Fatal::input(format!(
                "--restart {at}: the checkpoint is of another case or mesh (its inputs hash to {}, this case and mesh to {case_hash})",
                state.case_hash
            )));
        }
        if state.ranks != ranks {
            return Err(Fatal::input(format!(
                "--restart {at}: the checkpoint was written on {} ranks; restart it on as many (mpirun -n {})",
                state.ranks, state.ranks
            )));
        }
        Ok(state)
    }
}

impl RunState<&Bookkeeping> {
    /// Writes the checkpoint with the state `x`, the state one step back and the cohesive
    /// history and exposure times of the interface. Collective.
    fn save(
        &self,
        world: &SimpleCommunicator,
        petsc: &Petsc,
        out_dir: &Path,
        (x, older): (&Vector, Option<&Vector>),
        (history, exposed): (&[CohesiveHistory], &[f64]),
        count: usize,
    ) -> Result<std::path::PathBuf, Fatal> {
        let d_max: Vec<f64> = history.iter().map(|h| h.d_max).collect();
        let slip: Vec<f64> = history.iter().map(|h| h.slip_plastic).collect();
        let mut vectors = vec![("x", x)];
        vectors.extend(older.map(|o| ("older", o)));
        let content = checkpoint::Content {
            state: serde_json::to_string(self).map_err(Fatal::runtime)?,
            vectors,
            arrays: vec![
                ("d_max", &d_max),
                ("slip_plastic", &slip),
                ("exposed", exposed),
            ],
        };
        checkpoint::write(world, petsc, out_dir, &content, count)
    }
}

/// What Newton's failed `attempt` left: its reason, iterations and |F|, and where the residual
/// of the last iterate is largest (NaN counts as largest): the field and the node's place.
/// Collective.
fn newton_failure(world: &SimpleCommunicator, sys: &System, attempt: &Attempt) -> String {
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
                    let Some(d) = dofs.dof(fi, n, c) else {
                        continue;
                    };
                    let v = f[d - start];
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

/// The u, p (and T, with heat) fields of `sys` for the physics crate.
fn with_fields<R>(sys: &System, dim: usize, f: impl FnOnce(&[Field<'_>], &CellSet<'_>) -> R) -> R {
    let (mesh, dofs) = (&sys.disc.mesh, &sys.disc.dofs);
    let udofs = ByNode(|node, c| {
        dofs.dof(U, node, c)
            .expect("every node carries displacement")
    });
    let pdofs = ByNode(|node, _| dofs.dof(P, node, 0).expect("every vertex carries pressure"));
    let tdofs = ByNode(|node, _| {
        dofs.dof(T, node, 0)
            .expect("every vertex carries temperature")
    });
    let mut fe_fields = vec![Field::vector(dim, &udofs), Field::vertex_scalar(&pdofs)];
    if dofs.fields().len() > T {
        fe_fields.push(Field::vertex_scalar(&tdofs));
    }
    let owned_cells = sys.disc.owned_cells();
    let cells = MeshEntities::cells(mesh);
    let set = CellSet {
        coords: &mesh.coords,
        topology: &cells,
        cells: &owned_cells,
    };
    f(&fe_fields, &set)
}

/// Calls `visit` at every point of this rank's interface elements (Newton-Cotes, as assembled)
/// at `state`.
fn visit_lips(
    sys: &System,
    dim: usize,
    state: &LocalValues,
    time: Option<TimeLevel<'_>>,
    visit: impl FnMut(&porofrac_physics::assembly::InterfacePoint),
) -> Result<(), Fatal> {
    let set = sys.lips.set(&sys.disc.mesh);
    with_fields(sys, dim, |fields, _| {
        let lip_fields = InterfaceFields {
            u: fields[U],
            p: Some(fields[P]),
            t: fields.get(T).copied(),
        };
        visit_interface_points(&set, lip_fields, state, time, visit)
    })
    .map_err(Fatal::runtime)
}

/// The mean effective stress of each of `cells` (this rank's), for the Rankine criterion.
fn effective_stresses(
    model: &Model<'_>,
    sys: &System,
    cells: &[usize],
) -> Result<Vec<Tensor>, Fatal> {
    let state = sys.state()?;
    let initial = &model.case.initial;
    let in_situ = |_: usize, x: &[f64; 3]| (initial.stress_at(*x), initial.pore_pressure_at(*x));
    with_fields(sys, model.dim, |fields, set| {
        let subset = CellSet { cells, ..*set };
        let stress = cell_poroelastic_stress(
            &subset,
            fields,
            U,
            P,
            &state,
            |c| model.materials[c],
            initial.is_set().then_some(in_situ),
        )
        .map_err(Fatal::runtime)?;
        let thermal = thermal_stresses(model, &subset, fields, &state)?;
        Ok(stress
            .into_iter()
            .zip(thermal)
            .map(|(s, st)| with_isotropic(s.effective, st))
            .collect())
    })
}

/// The thermal stress -K alpha_s (T - T0) of each cell of `set` (Pa; zeros without heat).
fn thermal_stresses(
    model: &Model<'_>,
    set: &CellSet<'_>,
    fields: &[Field<'_>],
    state: &LocalValues,
) -> Result<Vec<f64>, Fatal> {
    match &model.heat {
        Some(hm) => cell_thermal_stress(set, fields, T, state, |c| hm.thermal[c], hm.t0)
            .map_err(Fatal::runtime),
        None => Ok(vec![0.0; set.cells.len()]),
    }
}

/// `s` plus `v` on the diagonal (Pa).
fn with_isotropic(mut s: Tensor, v: f64) -> Tensor {
    for (i, row) in s.iter_mut().enumerate() {
        row[i] += v;
    }
    s
}

/// Moves the cohesive history of this rank's interface points on to the accepted `state`.
fn update_history(
    sys: &System,
    cm: &CrackModel,
    state: &LocalValues,
    history: &mut [CohesiveHistory],
) -> Result<(), Fatal> {
    let mut updates = Vec::new();
    visit_lips(sys, sys.disc.mesh.dim, state, None, |p| {
        let k = p.face * p.n_points + p.q;
        let r = response(&cm.law, [p.now.opening, p.now.slip], &history[k]);
        updates.push((k, r.history));
    })?;
    for (k, h) in updates {
        history[k] = h;
    }
    Ok(())
}

/// A vector sink that only sums what it is given (volumes of fluid, m^3 or m^2 per unit
/// thickness, when the terms are mass-balance rates times dt).
struct Sum(f64);

impl porofrac_physics::assembly::VectorSink for Sum {
    type Error = std::convert::Infallible;
    fn add(&mut self, _rows: &[usize], vals: &[f64]) -> Result<(), Self::Error> {
        self.0 += vals.iter().sum::<f64>();
        Ok(())
    }
}

/// |input - sum of parts| relative to the largest of |input| and the |parts| (0 when all are
/// zero): how far a balance is from closing, on the scale of what it moves.
fn imbalance(input: f64, parts: &[f64]) -> f64 {
    let gap = (input - parts.iter().sum::<f64>()).abs();
    let scale = parts.iter().fold(input.abs(), |m, p| m.max(p.abs()));
    if scale > 0.0 {
        gap / scale
    } else {
        0.0
    }
}

/// What the constraints on field `field` take out of the body at `t` (s): minus the sum of the
/// unconstrained residual `r` (this rank's owned entries) over this rank's constrained rows of
/// that field (a drained boundary's outflow on the pressure rows, the heat conducted out through
/// a fixed-temperature boundary on the temperature rows), each row weighted by `weight(node)`.
fn taken_by_constraints(
    case: &Case,
    disc: &Discretization,
    field: usize,
    t: f64,
    r: &[f64],
    weight: impl Fn(usize) -> f64,
) -> f64 {
    let (dofs, rank) = (&disc.dofs, disc.rank);
    let owned = dofs.owned_range(rank);
    let (fixed, _) = constraints(case, disc, t);
    let mut rows: std::collections::HashSet<usize> = fixed.into_iter().collect();
    // each constrained row once (the lip nodes of a crack share their parent's p and T DOFs)
    let mut taken = 0.0;
    for n in 0..disc.mesh.coords.len() {
        if let Some(d) = dofs.dof(field, n, 0).filter(|d| owned.contains(d)) {
            if rows.remove(&d) {
                taken -= r[d - owned.start] * weight(n);
            }
        }
    }
    taken
}

/// The fluid volume balance of a run with cracks (m^3, per unit thickness in 2D), step by step:
/// injected = stored in the crack (less what its fluid's thermal expansion adds) + stored in the
/// matrix + out through fluid_flux boundaries + out through drained (pore_pressure) boundaries +
/// leaked off by the Carter term. Each part is integrated on its own: the matrix storage,
/// strain-rate and thermal pressurization terms, the channel storage and expansion terms, the
/// flux terms, the unconstrained residual of the constrained pressure rows, and the leak-off
/// term. Their sum matches the injection up
/// to the residual the Newton solve leaves on the free pressure rows.
#[derive(Default, Serialize, Deserialize)]
struct MassBalance {
    injected: f64,
    crack: f64,
    matrix: f64,
    boundary_flux: f64,
    drained: f64,
    leaked: f64,
    /// The volume the crack fluid's thermal expansion adds, as a residual (< 0: expansion).
    crack_expansion: f64,
    /// |imbalance| relative to the largest part after each step.
    per_step: Vec<f64>,
}

impl MassBalance {
    #[allow(clippy::too_many_arguments)]
    fn step(
        &mut self,
        world: &SimpleCommunicator,
        model: &Model<'_>,
        sys: &System,
        state: &LocalValues,
        prev: &LocalValues,
        level: TimeStep,
        t: f64,
        exposed: &[f64],
        unconstrained: Option<&[f64]>,
    ) -> Result<(), Fatal> {
        let case = model.case;
        let dt = level.dt();
        let t_theta = t - (1.0 - level.theta()) * dt;
        let mut injected: f64 = model
            .sources
            .iter()
            .map(|s| s.rate * s.function.eval(t_theta) * dt)
            .sum();
        injected += model
            .group_sources
            .iter()
            .map(|g| g.rate * g.function.eval(t_theta) * dt)
            .sum::<f64>();
        let tl = || Some(TimeLevel::new(prev, level));
        let (mut matrix, mut crack, mut flux) = (Sum(0.0), Sum(0.0), Sum(0.0));
        let mut leaked = Sum(0.0);
        let mesh = &sys.disc.mesh;
        let facets = MeshEntities::facets(mesh);
        with_fields(sys, model.dim, |fields, set| -> Result<(), Fatal> {
            let storage = Storage::new(|c| model.materials[c]);
            let strain_rate = StrainRate::new(|c| model.materials[c]);
            let pressurization = model
                .heat
                .map(|hm| ThermalPressurization::new(move |c| hm.thermal[c]));
            let mut terms: Vec<&dyn VolumeTerm> = vec![&storage, &strain_rate];
            if let Some(p) = &pressurization {
                terms.push(p);
            }
            assemble_residual(set, fields, state, tl(), &terms, &mut matrix)
                .map_err(Fatal::runtime)?;
            if let Some(cm) = model.cracks {
                let channel = ChannelStorage {
                    fluid_modulus: cm.fluid_modulus,
                };
                let lip_fields = InterfaceFields {
                    u: fields[U],
                    p: Some(fields[P]),
                    t: fields.get(T).copied(),
                };
                let lips = sys.lips.set(mesh);
                assemble_interface_residual(
                    &lips,
                    lip_fields,
                    state,
                    tl(),
                    &[&channel],
                    &mut crack,
                )
                .map_err(Fatal::runtime)?;
                if let Some(leakoff) = cm.leakoff_term(t, exposed) {
                    assemble_interface_residual(
                        &lips,
                        lip_fields,
                        state,
                        tl(),
                        &[&leakoff],
                        &mut leaked,
                    )
                    .map_err(Fatal::runtime)?;
                }
            }
            for bc in &case.fluid_bcs {
                if let FluidBcKind::FluidFlux(q) = bc.kind {
                    let q = q * bc.function.eval(t_theta);
                    let term = FluidFlux::new(move |_, _| q);
                    let mine = owned_facets(&sys.disc, &bc.group);
                    let fset = facet_set(mesh, &facets, &mine);
                    assemble_boundary_residual(&fset, fields, state, &[&term], &mut flux)
                        .map_err(Fatal::runtime)?;
                }
            }
            Ok(())
        })?;
        // The crack fluid's thermal expansion (a volume source, with heat).
        let mut expansion = 0.0;
        if let Some(heat) = model.cracks.map(|cm| cm.terms(t, &[], exposed)) {
            if let Some(h) = heat.heat() {
                visit_lips(sys, model.dim, state, tl(), |p| {
                    expansion += p.jxw * h.expansion(p);
                })?;
            }
        }
        // The drained boundaries: what the constrained pressure rows would need to balance.
        let drained = unconstrained.map_or(0.0, |r| {
            taken_by_constraints(case, &sys.disc, P, t, r, |_| 1.0)
        });
        let local = [
            matrix.0 * dt,
            crack.0 * dt,
            flux.0 * dt,
            drained * dt,
            leaked.0 * dt,
            expansion * dt,
        ];
        let mut sum = [0.0; 6];
        world.all_reduce_into(&local[..], &mut sum[..], SystemOperation::sum());
        self.injected += injected;
        self.matrix += sum[0];
        self.crack += sum[1];
        self.boundary_flux += sum[2];
        self.drained += sum[3];
        self.leaked += sum[4];
        self.crack_expansion += sum[5];
        let parts = [
            self.crack,
            self.crack_expansion,
            self.matrix,
            self.boundary_flux,
            self.drained,
            self.leaked,
        ];
        self.per_step.push(imbalance(self.injected, &parts));
        Ok(())
    }

    fn report(&self) -> serde_json::Value {
        serde_json::json!({
            "injected": self.injected,
            "crack": self.crack,
            "crack_thermal_expansion": self.crack_expansion,
            "matrix": self.matrix,
            "boundary_flux": self.boundary_flux,
            "drained": self.drained,
            "leaked": self.leaked,
            "imbalance_max_rel": self.per_step.iter().copied().fold(0.0, f64::max),
            "imbalance_rel_per_step": self.per_step,
        })
    }
}

/// The smallest and largest value of each field (u, p and T) so far, over all ranks and
/// accepted steps: the range an adaptive step's error is measured on ([`crate::timestep`]).
#[derive(Serialize, Deserialize)]
struct FieldExtremes {
    fields: usize,
    /// The smallest and largest value of each field.
    lo: Vec<f64>,
    hi: Vec<f64>,
}

impl FieldExtremes {
    /// The extremes of the `fields` first fields of the state of `sys`. Collective.
    fn new(world: &SimpleCommunicator, sys: &System, fields: usize) -> Result<Self, Fatal> {
        let mut e = FieldExtremes {
            fields,
            lo: vec![f64::INFINITY; fields],
            hi: vec![f64::NEG_INFINITY; fields],
        };
        e.update(world, sys)?;
        Ok(e)
    }

    /// This rank's owned entries of `x`, by field (indices into the owned array).
    fn by_field(&self, sys: &System) -> Vec<std::ops::Range<usize>> {
        let (dofs, rank) = (&sys.disc.dofs, sys.disc.rank);
        let start = dofs.owned_range(rank).start;
        (0..self.fields)
            .map(|f| {
                let r = dofs.field_owned_range(f, rank);
                r.start - start..r.end - start
            })
            .collect()
    }

    /// Takes in the state of `sys` (an accepted step). Collective.
    fn update(&mut self, world: &SimpleCommunicator, sys: &System) -> Result<(), Fatal> {
        let x = sys.x.with_array(|a| a.to_vec())?;
        let (mut lo, mut hi) = (self.lo.clone(), self.hi.clone());
        for (f, r) in self.by_field(sys).into_iter().enumerate() {
            for &v in &x[r] {
                lo[f] = lo[f].min(v);
                hi[f] = hi[f].max(v);
            }
        }
        world.all_reduce_into(&lo[..], &mut self.lo[..], SystemOperation::min());
        world.all_reduce_into(&hi[..], &mut self.hi[..], SystemOperation::max());
        Ok(())
    }

    /// The error of the step just solved (1: at the tolerance): the state of `sys` against the
    /// predictor from `(x_n, x_{n-1})`, for steps `(dt, dt_prev, tolerance)`. Collective.
    fn step_error(
        &self,
        world: &SimpleCommunicator,
        sys: &System,
        (x_n, x_old): (&Vector, &Vector),
        (dt, dt_prev, tolerance): (f64, f64, f64),
    ) -> Result<f64, Fatal> {
        let (x, a, b) = (
            sys.x.with_array(|v| v.to_vec())?,
            x_n.with_array(|v| v.to_vec())?,
            x_old.with_array(|v| v.to_vec())?,
        );
        let ratio = dt / dt_prev;
        let mut diff = [0.0f64; 3];
        for (f, r) in self.by_field(sys).into_iter().enumerate() {
            for i in r {
                let predicted = a[i] + ratio * (a[i] - b[i]);
                diff[f] = diff[f].max((x[i] - predicted).abs());
            }
        }
        let mut global = [0.0; 3];
        world.all_reduce_into(&diff[..], &mut global[..], SystemOperation::max());
        let range: Vec<f64> = (0..self.fields)
            .map(|f| (self.hi[f] - self.lo[f]).max(0.0))
            .collect();
        Ok(crate::timestep::step_error(
            &global[..self.fields],
            &range,
            dt,
            dt_prev,
            tolerance,
        ))
    }
}

/// A vector sink summing only the rows `rows` marks (by global DOF).
struct RowSum<'a> {
    rows: &'a [bool],
    total: f64,
}

impl porofrac_physics::assembly::VectorSink for RowSum<'_> {
    type Error = std::convert::Infallible;
    fn add(&mut self, rows: &[usize], vals: &[f64]) -> Result<(), Self::Error> {
        for (&r, v) in rows.iter().zip(vals) {
            if self.rows[r] {
                self.total += v;
            }
        }
        Ok(())
    }
}

/// The energy balance of a run with heat (J, per unit thickness in 2D), step by step, in the
/// advective form of the energy balance that porofrac solves (DESIGN.md s.3): the heat brought
/// in (injected fluid, rho_w c_w Q (T_in - T) at the injection point, and heat sources) equals
/// the heat stored in the rock (C (T - T_n)), the heat given up by the fluid flowing through the
/// rock (rho_w c_w q . grad T) and along the crack (with the heat stored in the crack fluid),
/// and the heat leaving through the boundaries: conducted out through the fixed-temperature ones
/// (the unconstrained residual of their rows) and through the heat_flux and convection ones.
/// Conduction and SUPG move heat between nodes and add nothing to the total (the gradients of
/// the P1 basis sum to zero). Each part is integrated on its own; their sum matches the heat
/// brought in up to the residual the Newton solve leaves on the free rows.
///
/// It also keeps the enthalpy balance relative to the initial temperature T0, the conservation
/// law the advective form comes from: the enthalpy injected, rho_w c_w Q (T_in - T0) dt summed
/// with the heat sources, equals the heat content of the rock, int C (T - T0), plus that of the
/// crack fluid, int rho_w c_w w (T - T0) over the crack, plus what left through the boundaries.
/// It counts the enthalpy of the volume the crack fluid's thermal expansion adds (Boussinesq: no
/// mass is injected for it) and the enthalpy the fluid carries through fixed-pressure boundaries.
/// The discrete advective form conserves it step by step in the channel (its heat storage takes
/// the opening at t_n: see `kernels::crack_heat`), up to the compression of the channel's fluid,
/// the rock's storage at the crack nodes and the fluid stored in the matrix, whose enthalpy is left
/// out (negligible in an impermeable rock).
#[derive(Default, Serialize, Deserialize)]
struct EnergyBalance {
    injected: f64,
    stored: f64,
    advected: f64,
    crack: f64,
    boundary_flux: f64,
    conducted_out: f64,
    /// The imbalance relative to its largest part after each step.
    per_step: Vec<f64>,
    /// Enthalpy injected relative to T0 (J).
    enthalpy_in: f64,
    /// The latest heat contents relative to T0 of the rock and of the crack fluid (J).
    content: [f64; 2],
    /// Enthalpy relative to T0 of the volume the crack fluid's thermal expansion adds (J).
    expansion: f64,
    /// Enthalpy relative to T0 carried out by the fluid through fixed-pressure boundaries (J).
    through_pressure: f64,
    /// The enthalpy imbalance relative to its largest part after each step.
    enthalpy_per_step: Vec<f64>,
}

/// A state with its temperature DOFs replaced by T0 (the reference of the heat contents).
struct AtT0<'a> {
    state: &'a LocalValues,
    t_rows: &'a [bool],
    t0: f64,
}

impl DofValues for AtT0<'_> {
    fn value(&self, dof: usize) -> f64 {
        if self.t_rows[dof] {
            self.t0
        } else {
            self.state.value(dof)
        }
    }
}

impl EnergyBalance {
    #[allow(clippy::too_many_arguments)]
    fn step(
        &mut self,
        world: &SimpleCommunicator,
        model: &Model<'_>,
        sys: &System,
        state: &LocalValues,
        prev: &LocalValues,
        level: TimeStep,
        t: f64,
        faces: Faces<'_>,
        unconstrained: Option<&[f64]>,
    ) -> Result<(), Fatal> {
        let Some(hm) = &model.heat else {
            return Ok(());
        };
        let (case, disc) = (model.case, &sys.disc);
        let (mesh, dofs, rank) = (&disc.mesh, &disc.dofs, disc.rank);
        let dt = level.dt();
        let t_theta = t - (1.0 - level.theta()) * dt;
        let mut t_rows = vec![false; dofs.n_global()];
        for n in 0..mesh.coords.len() {
            if let Some(d) = dofs.dof(T, n, 0) {
                t_rows[d] = true;
            }
        }
        let sum = || RowSum {
            rows: &t_rows,
            total: 0.0,
        };
        // Heat brought in: the injections (on the rank owning the source's cell) and sources;
        // and the enthalpy injected relative to T0.
        let injections = injected_heat(model, disc, &sys.source_t_dofs, t_theta);
        let mut injected: f64 = injections
            .iter()
            .map(|(h, td)| -h.residual(td, state).iter().sum::<f64>())
            .sum();
        let mut enthalpy: f64 = injections
            .iter()
            .map(|(h, _)| h.fluid_heat_capacity * h.rate.max(0.0) * (h.temperature - hm.t0))
            .sum();
        let mut sources = 0.0;
        for (s, _) in hm.sources.iter().zip(&sys.heat_source_dofs) {
            if disc.cell_part[s.cell] == rank {
                sources += s.rate * s.function.eval(t_theta);
            }
        }
        if rank == 0 {
            sources += hm
                .group_sources
                .iter()
                .map(|g| g.rate * g.function.eval(t_theta))
                .sum::<f64>();
        }
        injected += sources;
        enthalpy += sources;
        // The heat contents relative to T0: int C (T - T0) as the storage term over a unit
        // step from the state at T0, and the crack fluid's at the lip points.
        let reference = AtT0 {
            state,
            t_rows: &t_rows,
            t0: hm.t0,
        };
        let unit = TimeStep::backward_euler(1.0).map_err(Fatal::runtime)?;
        let mut rock = sum();
        let mut fluid = 0.0;
        with_fields(sys, model.dim, |fields, set| {
            let storage = HeatStorage::new(|c| hm.thermal[c]);
            let at_t0 = Some(TimeLevel::new(&reference, unit));
            assemble_residual(set, fields, state, at_t0, &[&storage], &mut rock)
                .map_err(Fatal::runtime)
        })?;
        let tl = || Some(TimeLevel::new(prev, level));
        // The enthalpy the fluid's thermal expansion brings into the crack: under the Boussinesq
        // approximation the volume it adds to the channel's mass balance holds fluid at T with
        // no mass injected for it, rho_w c_w (T - T0) times that volume.
        let mut expansion = 0.0;
        if let Some((cm, (rc, _))) = model.cracks.and_then(|c| c.heat.map(|h| (c, h))) {
            visit_lips(sys, model.dim, state, None, |p| {
                fluid += p.jxw * rc * p.now.opening.max(0.0) * (p.now.temperature - hm.t0);
            })?;
            let terms = cm.terms(t, faces.history, faces.exposed);
            if let Some(heat) = terms.heat() {
                visit_lips(sys, model.dim, state, tl(), |p| {
                    expansion -= p.jxw * rc * (p.now.temperature - hm.t0) * heat.expansion(p);
                })?;
            }
        }
        let (mut stored, mut advected, mut crack, mut flux) = (sum(), sum(), sum(), sum());
        let facets = MeshEntities::facets(mesh);
        with_fields(sys, model.dim, |fields, set| -> Result<(), Fatal> {
            let storage = HeatStorage::new(|c| hm.thermal[c]);
            assemble_residual(set, fields, state, tl(), &[&storage], &mut stored)
                .map_err(Fatal::runtime)?;
            let advection = HeatAdvection::new(|c| hm.thermal[c], gravity(case));
            let advection_t = hm
                .fluid
                .map(|f| HeatAdvection::new(|c| hm.thermal[c], gravity(case)).with_fluid(f));
            let advection: &dyn VolumeTerm = match &advection_t {
                Some(a) => a,
                None => &advection,
            };
            assemble_residual(set, fields, state, tl(), &[advection], &mut advected)
                .map_err(Fatal::runtime)?;
            if let Some(cm) = model.cracks {
                let terms = cm.terms(t, faces.history, faces.exposed);
                let lip_fields = InterfaceFields {
                    u: fields[U],
                    p: Some(fields[P]),
                    t: fields.get(T).copied(),
                };
                let lips = sys.lips.set(mesh);
                let heat: Vec<&dyn InterfaceTerm> = terms.heat_terms();
                assemble_interface_residual(&lips, lip_fields, state, tl(), &heat, &mut crack)
                    .map_err(Fatal::runtime)?;
            }
            // (heat spread over facet groups is counted as brought in, not as a flux)
            let loads = crate::heat::thermal_loads(case, disc, t_theta, (U, P, T));
            for (mine, term) in &loads {
                let fset = facet_set(mesh, &facets, mine);
                assemble_boundary_residual(&fset, fields, state, &[term.as_ref()], &mut flux)
                    .map_err(Fatal::runtime)?;
            }
            Ok(())
        })?;
        // Conducted out through the fixed-temperature boundaries: minus what their rows would
        // need to balance.
        let conducted =
            unconstrained.map_or(0.0, |r| taken_by_constraints(case, disc, T, t, r, |_| 1.0));
        // The enthalpy relative to T0 the fluid carries out through the fixed-pressure boundaries
        // (in, where it enters: a pressure-controlled injection), at the fluid heat capacity of
        // cell 0's material.
        let rc = hm.thermal[0].fluid_heat_capacity();
        let through_pressure = unconstrained.map_or(0.0, |r| {
            taken_by_constraints(case, disc, P, t, r, |n| {
                dofs.dof(T, n, 0)
                    .map_or(0.0, |d| rc * (state.value(d) - hm.t0))
            })
        });
        let local = [
            injected * dt,
            stored.total * dt,
            advected.total * dt,
            crack.total * dt,
            flux.total * dt,
            conducted * dt,
            enthalpy * dt,
            rock.total,
            fluid,
            expansion * dt,
            through_pressure * dt,
        ];
        let mut total = [0.0; 11];
        world.all_reduce_into(&local[..], &mut total[..], SystemOperation::sum());
        self.enthalpy_in += total[6];
        self.content = [total[7], total[8]];
        self.expansion += total[9];
        self.injected += total[0];
        self.stored += total[1];
        self.advected += total[2];
        self.crack += total[3];
        self.boundary_flux += total[4];
        self.conducted_out += total[5];
        self.through_pressure += total[10];
        let out = [
            self.stored,
            self.advected,
            self.crack,
            self.boundary_flux,
            self.conducted_out,
        ];
        self.per_step.push(imbalance(self.injected, &out));
        let held = [
            self.content[0],
            self.content[1],
            self.boundary_flux,
            self.conducted_out,
            self.through_pressure,
            -self.expansion,
        ];
        self.enthalpy_per_step
            .push(imbalance(self.enthalpy_in, &held));
        Ok(())
    }

    fn report(&self) -> serde_json::Value {
        serde_json::json!({
            "injected": self.injected,
            "stored": self.stored,
            "advected": self.advected,
            "crack": self.crack,
            "boundary_flux": self.boundary_flux,
            "conducted_out": self.conducted_out,
            "imbalance_max_rel": self.per_step.iter().copied().fold(0.0, f64::max),
            "imbalance_rel_per_step": self.per_step,
            "enthalpy": {
                "injected": self.enthalpy_in,
                "expansion": self.expansion,
                "through_pressure_boundaries": self.through_pressure,
                "rock": self.content[0],
                "crack_fluid": self.content[1],
                "imbalance_rel_per_step": self.enthalpy_per_step,
            },
        })
    }
}

/// The history.csv crack columns of a step: injection pressure (Pa, at the first point source, a
/// crack node) if any, total crack length (m, one lip), the distance from the injection point (or
/// the origin) to each tip (m), the open length of each wing (m, [`open_lengths`]), the opening at
/// the injection point (m) if any. Collective.
fn crack_columns(
    world: &SimpleCommunicator,
    model: &Model<'_>,
    sys: &System,
    state: &LocalValues,
    injection_at: Option<[f64; 3]>,
    tips: &[usize],
) -> Result<Vec<f64>, Fatal> {
    let (mesh, dofs, rank) = (&sys.disc.mesh, &sys.disc.dofs, sys.disc.rank);
    let mut out = Vec::new();
    let h = 1e-9 * model.h_min;
    let near = |x: [f64; 3], y: [f64; 3]| (0..3).all(|d| (x[d] - y[d]).abs() <= h);
    if let Some(xi) = injection_at {
        // the vertex there (check_injection made sure there is one); its owner reads p
        let mut local = 0.0;
        if let Some(v) = (0..mesh.coords.len()).find(|&n| {
            mesh.parent(n) == n && dofs.dof(P, n, 0).is_some() && near(mesh.coords[n], xi)
        }) {
            if dofs.node_owner(v) == rank {
                local = state.value(dofs.dof(P, v, 0).expect("a vertex"));
            }
        }
        let mut p = 0.0;
        world.all_reduce_into(&local, &mut p, SystemOperation::sum());
        out.push(p);
    }
    let length: f64 = (0..mesh.crack_faces().len())
        .map(|f| {
            let n: Vec<usize> = mesh.lip_nodes(f, 0).collect();
            crack::distance(&mesh.coords[n[0]], &mesh.coords[n[1]])
        })
        // from +0: an empty f64 sum is -0
        .fold(0.0, |a, b| a + b);
    out.push(length);
    let origin = injection_at.unwrap_or([0.0; 3]);
    for &tip in tips {
        out.push(crack::distance(&mesh.coords[tip], &origin));
    }
    // One pass over the lip points: per face (distance from the origin, opening, nearest tip),
    // and the opening at the injection point.
    let mut faces: BTreeMap<usize, Vec<(f64, f64, usize)>> = BTreeMap::new();
    let mut mouth = 0.0f64;
    visit_lips(sys, model.dim, state, None, |p| {
        let nearest = (0..tips.len())
            .min_by(|&a, &b| {
                let d = |k: usize| crack::distance(&p.x, &mesh.coords[tips[k]]);
                d(a).total_cmp(&d(b))
            })
            .unwrap_or(0);
        faces.entry(p.face).or_default().push((
            crack::distance(&p.x, &origin),
            p.now.opening,
            nearest,
        ));
        if injection_at.is_some_and(|xi| near(p.x, xi)) {
            mouth = mouth.max(p.now.opening);
        }
    })?;
    let d_c = model
        .cracks
        .map_or(f64::INFINITY, |c| c.law.critical_opening());
    let local = open_lengths(d_c, faces, tips.len());
    let mut open = vec![0.0f64; tips.len()];
    world.all_reduce_into(&local[..], &mut open[..], SystemOperation::max());
    out.extend(open);
    if injection_at.is_some() {
        let mut w = 0.0;
        world.all_reduce_into(&mouth, &mut w, SystemOperation::max());
        out.push(w);
    }
    Ok(out)
}

/// The open length of each of `n_tips` wings (m) on this rank's lip points `faces` (per face:
/// distance from the origin, opening, nearest tip): the largest distance of a point whose
/// opening reaches the critical opening `d_c` of the cohesive law (the traction-free,
/// fluid-loaded part of the crack; the cohesive zone ahead, and faces split but held shut, do
/// not count), linearly interpolated between the points of a face. This is the length that
/// compares with LEFM solutions (KGD), whose crack carries no traction. 0 for a tip with no such
/// point.
fn open_lengths(
    d_c: f64,
    mut faces: BTreeMap<usize, Vec<(f64, f64, usize)>>,
    n_tips: usize,
) -> Vec<f64> {
    let mut length = vec![0.0f64; n_tips];
    for points in faces.values_mut() {
        points.sort_by(|a, b| a.0.total_cmp(&b.0));
        for (i, &(r, w, k)) in points.iter().enumerate() {
            if w < d_c || k >= n_tips {
                continue;
            }
            // where the opening falls below d_c on the way to the next point, if it does
            let end = match points.get(i + 1) {
                Some(&(r1, w1, _)) if w1 < d_c => r + (r1 - r) * (w - d_c) / (w - w1),
                _ => r,
            };
            length[k] = length[k].max(end);
        }
    }
    length
}

/// Writes the output fields of `sys` at time `t` (s). Collective.
fn write_fields(
    world: &SimpleCommunicator,
    results: &mut Results,
    model: &Model<'_>,
    sys: &System,
    history: &[CohesiveHistory],
    t: f64,
) -> Result<(), Fatal> {
    let state = sys.state()?;
    let initial = &model.case.initial;
    let in_situ = |_: usize, x: &[f64; 3]| (initial.stress_at(*x), initial.pore_pressure_at(*x));
    let g = gravity(model.case);
    let mat = |c: usize| model.materials[c];
    let (stress, q, heat) = with_fields(sys, model.dim, |fields, set| {
        let heat = model.heat.map(|hm| {
            let flux = cell_heat_flux(set, fields, T, &state, |c| hm.thermal[c]);
            let stress = thermal_stresses(model, set, fields, &state);
            (flux.map_err(Fatal::runtime), stress)
        });
        (
            cell_poroelastic_stress(
                set,
                fields,
                U,
                P,
                &state,
                mat,
                initial.is_set().then_some(in_situ),
            ),
            cell_darcy_velocity(
                set,
                fields,
                P,
                &state,
                mat,
                g,
                model.heat.and_then(|hm| hm.fluid).map(|f| (T, f)),
            ),
            heat,
        )
    });
    let mut stress = agree(world, stress.map_err(Fatal::runtime))?;
    let q = agree(world, q.map_err(Fatal::runtime))?;
    let heat_flux = match heat {
        Some((flux, thermal)) => {
            let thermal = agree(world, thermal)?;
            for (s, st) in stress.iter_mut().zip(thermal) {
                s.effective = with_isotropic(s.effective, st);
                s.total = with_isotropic(s.total, st);
            }
            Some(
                agree(world, flux)?
                    .into_iter()
                    .flatten()
                    .collect::<Vec<f64>>(),
            )
        }
        None => None,
    };
    let flat = |f: &dyn Fn(&porofrac_physics::terms::PoroelasticStress) -> Tensor| -> Vec<f64> {
        stress
            .iter()
            .flat_map(|s| f(s).into_iter().flatten())
            .collect()
    };
    let total = flat(&|s| s.total);
    let effective = flat(&|s| s.effective);
    let vm: Vec<f64> = stress.iter().map(|s| von_mises(&s.total)).collect();
    let q: Vec<f64> = q.into_iter().flatten().collect();
    // The crack grid: this rank's interface elements, each field the mean over its points.
    let (mut coords, mut fields) = (Vec::new(), vec![Vec::new(); 6]);
    if let Some(cm) = model.cracks {
        let mesh = &sys.disc.mesh;
        for &f in &sys.lips.owned {
            coords.extend(mesh.lip_nodes(f, 0).map(|n| mesh.coords[n]));
        }
        let mut sums = vec![[0.0f64; 6]; mesh.crack_faces().len()];
        visit_lips(sys, model.dim, &state, None, |p| {
            let h = &history[p.face * p.n_points + p.q];
            let r = response(&cm.law, [p.now.opening, p.now.slip], h);
            let w = 1.0 / p.n_points as f64;
            let values = [
                p.now.opening,
                p.now.slip,
                r.traction[0],
                r.traction[1],
                r.damage,
                p.now.pressure,
            ];
            for (s, v) in sums[p.face].iter_mut().zip(values) {
                *s += w * v;
            }
        })?;
        for &f in &sys.lips.owned {
            for (k, field) in fields.iter_mut().enumerate() {
                field.push(sums[f][k]);
            }
        }
    }
    let names = [
        "opening",
        "slip",
        "normal_traction",
        "shear_traction",
        "damage",
        "pressure",
    ];
    let crack_fields: Vec<(&str, usize, &[f64])> = names
        .iter()
        .zip(&fields)
        .map(|(n, v)| (*n, 1, v.as_slice()))
        .collect();
    let grid = CrackGrid {
        coords: &coords,
        nodes_per_cell: sys.disc.mesh.facets.kind.n_nodes(),
        cell_fields: &crack_fields,
    };
    let mut point_fields: Vec<(&str, usize, &dyn DofValues)> =
        vec![("displacement", U, &state), ("pressure", P, &state)];
    let mut cell_fields: Vec<(&str, usize, &[f64])> = vec![
        ("stress", 9, &total),
        ("effective_stress", 9, &effective),
        ("von_mises", 1, &vm),
        ("darcy_velocity", 3, &q),
    ];
    if let Some(flux) = &heat_flux {
        point_fields.push(("temperature", T, &state));
        cell_fields.push(("heat_flux", 3, flux));
    }
    results.write_step_with_crack(
        t,
        &point_fields,
        &cell_fields,
        model.cracks.is_some().then_some(&grid),
    )
}
