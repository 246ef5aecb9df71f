//! Linear elasticity driver: assemble, constrain, solve with PETSc, post-process and write.
//!
//! A linear problem solved the Newton way, as later nonlinear physics will be: with u0 carrying
//! the Dirichlet values, solve J du = -R(u0) with du = 0 on constrained DOFs, then u = u0 + du.

use crate::config::{Case, Exact};
use crate::discretization::{Discretization, MeshEntities};
use crate::exact::Reference;
use crate::fracture::{self, CrackCells, CrackState, Law, LawSpec, Lips};
use crate::parallel::{agree, Fatal};
use crate::probes;
use crate::regions::{constraints, displacement_loads, gravity, material_of_cells, per_cell};
use crate::results::Results;
use crate::solver;
use crate::state::{LocalValues, MatSink, VecSink};
use crate::summary::{CrackReport, ErrorReport, MeshReport, Report, SolutionReport};
use mpi::collective::SystemOperation;
use mpi::topology::SimpleCommunicator;
use mpi::traits::*;
use petsc::{InsertMode, Petsc, Vector};
use porofrac_mesh::{Field as MeshField, Mesh, Support};
use porofrac_physics::assembly::{
    assemble_boundary_residual, assemble_interface_jacobian, assemble_interface_residual,
    assemble_jacobian, assemble_residual, l2_error, radial_xy, visit_interface_points, ByNode,
    CellSet, DofValues, FacetSet, Field, InterfaceFields, InterfaceQuadrature, InterfaceTerm,
    L2Sums, VolumeTerm,
};
use porofrac_physics::kernels::elasticity::von_mises;
use porofrac_physics::materials::Elastic;
use porofrac_physics::terms::{
    cell_stress, BodyForce, ByFace, CohesiveTraction, Elasticity, LipPressure,
};
use std::path::Path;
use std::time::Instant;

struct Timer(Vec<(String, f64)>, Instant);

impl Timer {
    fn lap(&mut self, phase: &str) {
        self.0
            .push((phase.to_string(), self.1.elapsed().as_secs_f64()));
        self.1 = Instant::now();
    }
}

/// Solves the case's elasticity problem on `mesh` and writes `<out>/<case>.h5/.xdmf`. Collective.
pub fn run(
    world: &SimpleCommunicator,
    petsc: &Petsc,
    case: &Case,
    mut mesh: Mesh,
    out_dir: &Path,
) -> Result<Report, Fatal> {
    let mut timer = Timer(Vec::new(), Instant::now());
    let dim = mesh.dim;
    agree(world, fracture::insert_cracks(case, &mut mesh))?;
    let h_min = mesh.stats().min_edge;
    let disc = Discretization::new(
        world,
        mesh,
        vec![MeshField::new("displacement", dim, Support::AllNodes)],
    )?;
    let (mesh, dofs, rank) = (&disc.mesh, &disc.dofs, disc.rank);
    let materials = agree(
        world,
        per_cell(case, mesh, |m| {
            Elastic::from_young_poisson(m.youngs_modulus, m.poisson_ratio)
                .map_err(|e| e.to_string())
        }),
    )?;
    let density = agree(world, per_cell(case, mesh, |m| Ok(m.density)))?;
    timer.lap("partition");

    // Discretisation seen by the physics crate: the rank's own cells and boundary facets.
    let owned_cells = disc.owned_cells();
    let cells = MeshEntities::cells(mesh);
    let facets = MeshEntities::facets(mesh);
    let udofs = ByNode(|node, c| {
        dofs.dof(0, node, c)
            .expect("every node carries displacement")
    });
    let fields = [Field::vector(dim, &udofs)];
    let set = CellSet {
        coords: &mesh.coords,
        topology: &cells,
        cells: &owned_cells,
    };
    let elastic = Elasticity::new(|c| materials[c]);
    let g = gravity(case);
    let weight = BodyForce::gravity(|c| density[c], g);
    let mut volume_terms: Vec<&dyn VolumeTerm> = vec![&elastic];
    if g.iter().any(|&x| x != 0.0) {
        volume_terms.push(&weight);
    }

    // Pre-existing cracks: separated lips (no cohesive traction, contact when they close) under
    // the prescribed lip pressure.
    let lips = Lips::new(&disc);
    // Each face's cohesive law (its contact penalty) is that of the material of its '+' cell.
    let laws = match &case.fracture {
        Some(f) => (case.materials.iter())
            .map(|m| {
                fracture::cohesive_law(case, &LawSpec::of_fracture(f), m.youngs_modulus, h_min)
            })
            .collect::<Result<Vec<_>, _>>()?,
        None => Vec::new(),
    };
    let material_of = material_of_cells(case, mesh)?;
    let face_material: Vec<usize> = (mesh.crack_faces().iter())
        .map(|f| material_of[f.cells[0]])
        .collect();
    let lip_set = lips.set(mesh);
    let law_refs: Vec<&dyn Law> = laws.iter().map(|l| l as &dyn Law).collect();
    let points = lip_set.rule().len();
    let separated: &dyn Fn(usize) -> bool = &|_| false;
    let faces = (face_material.clone(), separated);
    let history = CrackState::new(&law_refs, faces, points, mesh.dim).history;
    let cohesive = (!laws.is_empty()).then(|| ByFace {
        terms: laws
            .iter()
            .map(|law| CohesiveTraction::new(law, &history))
            .collect(),
        material: &face_material,
    });
    let lip_pressure = case
        .fracture
        .as_ref()
        .and_then(|f| f.lip_pressure)
        .map(|p| LipPressure::prescribed(move |_: &[f64; 3]| p));
    let mut interface_terms: Vec<&dyn InterfaceTerm> = Vec::new();
    if let Some(c) = &cohesive {
        interface_terms.push(c);
    }
    if let Some(p) = &lip_pressure {
        interface_terms.push(p);
    }
    let lip_fields = InterfaceFields {
        u: fields[0],
        p: None,
        t: None,
    };

    // PETSc objects: matrix with exact preallocation, ghosted solution, residual.
    let owned = dofs.owned_range(rank);
    let (n_local, n_global) = (owned.len(), dofs.n_global());
    let ghosts = disc.ghosts();
    let mut jac = disc.matrix(petsc, dim)?;
    let mut u = disc.ghosted_vector(petsc, &ghosts)?;
    let mut residual = Vector::new_mpi(petsc, n_local, n_global)?;

    // u0: the Dirichlet values on constrained DOFs, zero elsewhere.
    let (fixed, fixed_values) = constraints(case, &disc, 0.0);
    u.set_values(&fixed, &fixed_values, InsertMode::Insert)?;
    u.assemble()?;
    u.ghost_update()?;
    let u0 = LocalValues::new(&u, &ghosts)?;

    // R(u) without constrained rows (internal minus external forces; before assembly), and J.
    let fail = |e: porofrac_physics::assembly::AssemblyError<petsc::Error>| Fatal::runtime(e);
    let loads = displacement_loads(case, &disc, 0.0);
    let assemble_r = |state: &LocalValues, r: &mut Vector| -> Result<(), Fatal> {
        assemble_residual(&set, &fields, state, None, &volume_terms, &mut VecSink(r))
            .map_err(fail)?;
        assemble_interface_residual(
            &lip_set,
            lip_fields,
            state,
            None,
            &interface_terms,
            &mut VecSink(r),
        )
        .map_err(fail)?;
        for (mine, term) in &loads {
            let fset = FacetSet {
                coords: &mesh.coords,
                topology: &facets,
                facets: mine,
            };
            assemble_boundary_residual(&fset, &fields, state, &[term.as_ref()], &mut VecSink(r))
                .map_err(fail)?;
        }
        Ok(())
    };
    let assembled = (|| -> Result<(), Fatal> {
        assemble_r(&u0, &mut residual)?;
        assemble_jacobian(
            &set,
            &fields,
            &u0,
            None,
            &volume_terms,
            &mut MatSink::new(&mut jac),
        )
        .map_err(fail)?;
        assemble_interface_jacobian(
            &lip_set,
            lip_fields,
            &u0,
            None,
            &interface_terms,
            &mut MatSink::new(&mut jac),
        )
        .map_err(fail)?;
        Ok(())
    })();
    agree(world, assembled)?;
    residual.assemble()?;
    jac.assemble()?;
    let mallocs = jac.info()?.mallocs;

    // J du = -R(u0), du = 0 on the constrained rows (symmetric elimination keeps CG applicable).
    let mut rhs = residual;
    rhs.scale(-1.0)?;
    let zero = rhs.duplicate()?;
    jac.zero_rows_columns(&fixed, 1.0, Some(&zero), Some(&mut rhs))?;
    let coords = disc.rigid_body_coordinates(petsc, 0)?;
    jac.set_near_null_space_rigid_body(&coords)?;
    timer.lap("assembly");

    solver::apply_options(
        &[],
        solver::preset_options(case.solver.preset.as_str()),
        &case.petsc_options(),
    )?;
    let mut ksp = solver::LinearSolver::new(petsc, &jac)?;
    timer.lap("solver_setup");
    let (du, report) = ksp.solve(&rhs)?;
    timer.lap("solve");
    u.axpy(1.0, &du)?;
    u.ghost_update()?;
    let state = LocalValues::new(&u, &ghosts)?;

    // The probes (summary.json): values at the solution and reactions from R(u).
    let probes = agree(world, probes::resolve(case, &disc, 0, None, None))?;
    let reactions = if probes::need_residual(&probes) {
        let mut r = Vector::new_mpi(petsc, n_local, n_global)?;
        let assembled = assemble_r(&state, &mut r);
        r.assemble()?;
        agree(world, assembled)?;
        Some(r.with_array(|a| a.to_vec())?)
    } else {
        None
    };
    let probe_values = probes::values(world, &disc, &probes, &state, reactions.as_deref());

    // Post-processing on the rank's own cells.
    let stress = agree(
        world,
        cell_stress(&set, &fields, 0, &state, |c| materials[c]).map_err(Fatal::runtime),
    )?;
    let errors = match Reference::of(case) {
        Some(reference) => {
            let local = l2_error(
                &set,
                &fields[0],
                &state,
                |x| reference.displacement(*x),
                radial_xy,
            );
            let local = agree(world, local.map_err(Fatal::runtime))?;
            let mut sums = [0.0; 4];
            world.all_reduce_into(&local.to_array()[..], &mut sums[..], SystemOperation::sum());
            let sums = L2Sums::from_array(sums);
            Some(ErrorReport {
                displacement_l2_rel: sums.relative(),
                radial_displacement_l2_rel: reference.is_radial().then(|| sums.scalar_relative()),
            })
        }
        None => None,
    };
    let crack = match &case.fracture {
        Some(_) => Some(crack_report(world, case, &lips, mesh, lip_fields, &state)?),
        None => None,
    };
    let vm: Vec<f64> = stress.iter().map(von_mises).collect();
    let vm_local = vm.iter().copied().fold(0.0, f64::max);
    let mut von_mises_max = 0.0;
    world.all_reduce_into(&vm_local, &mut von_mises_max, SystemOperation::max());
    let solution = SolutionReport {
        displacement_max_abs: u.norm_inf()?,
        displacement_l2: u.norm2()?,
        von_mises_max,
        probes: case
            .probes
            .iter()
            .zip(probe_values)
            .map(|(p, v)| (p.name.clone(), serde_json::json!(v)))
            .collect(),
    };
    timer.lap("postprocess");

    // Displacement on nodes; stress (3 x 3, row-major) and von Mises on cells; one step at t = 0.
    let sigma: Vec<f64> = stress
        .iter()
        .flat_map(|s| s.iter().flatten().copied())
        .collect();
    // With cracks, their grid: opening, slip, tractions, damage and the lip pressure per element.
    let crack_cells = match &case.fracture {
        Some(f) => {
            let lip_p = |_: &[f64; 3]| f.lip_pressure.unwrap_or(0.0);
            let law = |face: usize| &laws[face_material[face]];
            let cells = CrackCells::collect(
                mesh,
                &lips,
                lip_fields,
                &state,
                (&law, &history),
                Some(&lip_p),
            );
            Some(agree(world, cells)?)
        }
        None => None,
    };
    let mut results = Results::create(world, petsc, &disc, out_dir, &case.name)?;
    let point_fields: [(&str, usize, &dyn DofValues); 1] = [("displacement", 0, &state)];
    let cell_fields: [(&str, usize, &[f64]); 2] = [("stress", 9, &sigma), ("von_mises", 1, &vm)];
    match &crack_cells {
        Some(cells) => cells.with_grid(|grid| {
            results.write_step_with_crack(0.0, &point_fields, &cell_fields, Some(grid))
        })?,
        None => results.write_step(0.0, &point_fields, &cell_fields)?,
    }
    results.close()?;
    timer.lap("output");
    if rank == 0 {
        let e = errors.as_ref().map(|e| {
            format!(
                ", displacement L2 error {:.3e} (relative)",
                e.displacement_l2_rel
            )
        });
        println!(
            "porofrac: {} DOFs on {} ranks, {} + {}: {} in {} iterations{}",
            n_global,
            disc.nranks,
            report.ksp_type,
            report.pc_type,
            report.reason,
            report.iterations,
            e.unwrap_or_default()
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
        assembly_mallocs: mallocs,
        solver: report,
        solution: Some(solution),
        errors,
        crack,
        fracture: None,
        heat: None,
        timings: timer.0,
    })
}

/// Length, largest opening and volume of the cracks, and the opening error against Sneddon's
/// profile when the case declares it (integrated with 6-point Gauss on every element: the
/// profile's square root at the tips is what limits the accuracy, not the rule). Collective.
fn crack_report(
    world: &SimpleCommunicator,
    case: &Case,
    lips: &Lips,
    mesh: &Mesh,
    fields: InterfaceFields<'_>,
    state: &LocalValues,
) -> Result<CrackReport, Fatal> {
    let sneddon = match (&case.exact, case.materials.first(), &case.fracture) {
        (Some(Exact::Sneddon(s)), Some(m), Some(f)) => Some(crate::exact::sneddon::Sneddon {
            half_length: s.half_length,
            net_pressure: f.lip_pressure.unwrap_or(0.0),
            young: m.youngs_modulus,
            poisson: m.poisson_ratio,
            plane_strain: true,
        }),
        _ => None,
    };
    let mut set = lips.set(mesh);
    set.quadrature = InterfaceQuadrature::Gauss(11);
    // [length, volume, squared error, squared exact maximum times length]
    let mut sums = [0.0f64; 4];
    let mut max = 0.0f64;
    let visited = visit_interface_points(&set, fields, state, None, |p| {
        let w = p.now.opening();
        sums[0] += p.jxw;
        sums[1] += p.jxw * w;
        max = max.max(w);
        if let Some(s) = &sneddon {
            sums[2] += p.jxw * (w - s.opening(p.x[0])).powi(2);
            sums[3] += p.jxw * s.max_opening().powi(2);
        }
    });
    agree(world, visited.map_err(Fatal::runtime))?;
    let mut total = [0.0f64; 4];
    world.all_reduce_into(&sums[..], &mut total[..], SystemOperation::sum());
    let mut opening_max = 0.0;
    world.all_reduce_into(&max, &mut opening_max, SystemOperation::max());
    Ok(CrackReport {
        faces: mesh.crack_faces().len(),
        length: total[0],
        opening_max,
        volume: total[1],
        opening_l2_rel: sneddon.map(|_| (total[2] / total[3]).sqrt()),
    })
}
