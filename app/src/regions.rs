//! Per-cell data from the case's `[[material]]` tables and per-DOF data from its `[[bc]]` tables,
//! shared by the drivers.

use crate::config::{BcKind, BoundaryPressure, Case, FluidBcKind, Material, ThermalBcKind};
use crate::discretization::Discretization;
use crate::parallel::Fatal;
use porofrac_mesh::Mesh;
use porofrac_physics::assembly::{BoundaryTerm, Kink};
use porofrac_physics::terms::{Pressure, Traction};

/// The case's gravity vector, m/s^2 (zero when `[physics] gravity` is absent).
pub fn gravity(case: &Case) -> [f64; 3] {
    let g = case.physics.gravity.as_deref().unwrap_or_default();
    [0, 1, 2].map(|d| g.get(d).copied().unwrap_or(0.0))
}

/// The pressure and traction conditions at time `t` (s) as boundary terms on the displacement,
/// each with the facets of its group this rank assembles.
pub fn displacement_loads(
    case: &Case,
    disc: &Discretization,
    t: f64,
) -> Vec<(Vec<usize>, Box<dyn BoundaryTerm>)> {
    let mut loads: Vec<(Vec<usize>, Box<dyn BoundaryTerm>)> = Vec::new();
    let g = gravity(case);
    for bc in &case.bcs {
        let f = bc.function.eval(t);
        let term: Box<dyn BoundaryTerm> = match &bc.kind {
            BcKind::Pressure(BoundaryPressure::Uniform(p)) => {
                let p = p * f;
                Box::new(Pressure::new(move |_, _| p))
            }
            BcKind::Pressure(BoundaryPressure::Hydrostatic(water)) => {
                let water = *water;
                // the free surface, elevation -(g . x)/|g| = level: the kink of max(h - z, 0)
                let g_norm = g.iter().map(|c| c * c).sum::<f64>().sqrt();
                let surface = Kink {
                    normal: g.map(|c| -c),
                    offset: water.level * f * g_norm,
                };
                Box::new(
                    Pressure::new(move |_, x| water.pressure(x, water.level * f, &g))
                        .with_kink(surface),
                )
            }
            BcKind::Traction(v) => {
                let v = [0, 1, 2].map(|d| v.get(d).copied().unwrap_or(0.0) * f);
                Box::new(Traction::new(move |_, _| v))
            }
            BcKind::Displacement(_) => continue,
        };
        loads.push((owned_facets(disc, &bc.group), term));
    }
    loads
}

/// The `[[material]]` (index in case order) of each cell of `mesh`.
pub fn material_of_cells(case: &Case, mesh: &Mesh) -> Result<Vec<usize>, Fatal> {
    per_cell(case, mesh, |m| {
        Ok(case
            .materials
            .iter()
            .position(|x| std::ptr::eq(x, m))
            .unwrap_or(0))
    })
}

/// `build(material)` for every cell, from the `[[material]]` whose group holds the cell (or the
/// one for all cells). A cell no material covers, or a material `build` rejects, is an input error
/// naming the file (and the material's line).
pub fn per_cell<T: Clone>(
    case: &Case,
    mesh: &Mesh,
    build: impl Fn(&Material) -> Result<T, String>,
) -> Result<Vec<T>, Fatal> {
    let mut cells: Vec<Option<T>> = vec![None; mesh.cells.len()];
    for m in &case.materials {
        let value = build(m).map_err(|err| Fatal::input(case.error_at(&m.loc, err)))?;
        match &m.group {
            None => cells.iter_mut().for_each(|x| *x = Some(value.clone())),
            Some(g) => {
                let group = mesh.group(g).expect("groups were checked against the mesh");
                for &c in &group.entities {
                    cells[c] = Some(value.clone());
                }
            }
        }
    }
    if let Some(c) = cells.iter().position(Option::is_none) {
        let regions: Vec<&str> = mesh
            .groups
            .iter()
            .filter(|g| g.dim == mesh.dim && g.entities.binary_search(&c).is_ok())
            .map(|g| g.name.as_str())
            .collect();
        return Err(Fatal::input(format!(
            "{}: cell {c} (in {}) has no [[material]]; give one for every region, or one without a group for all cells",
            case.path.display(),
            if regions.is_empty() { "no physical group".to_string() } else { format!("group {}", regions.join(", ")) }
        )));
    }
    Ok(cells.into_iter().flatten().collect())
}

/// The owned constrained DOFs and their values at time `t` (s): displacement components on
/// field 0 and, when the DOF map has more fields, pore pressure on field 1 and temperature on
/// field 2 (their vertex nodes). A temperature condition's time function f blends from the
/// initial temperature T0: T = T0 + f(t) (value - T0). A DOF named by several conditions keeps
/// the value of the last one.
pub fn constraints(case: &Case, disc: &Discretization, t: f64) -> (Vec<usize>, Vec<f64>) {
    let owned = disc.dofs.owned_range(disc.rank);
    let mut fixed: Vec<(usize, f64)> = Vec::new();
    // the value of each node of `group`, from its coordinates (m)
    let mut fix = |group: &str, field: usize, comp: usize, value: &dyn Fn(&[f64; 3]) -> f64| {
        let group = disc
            .mesh
            .group(group)
            .expect("groups were checked against the mesh");
        for node in disc.mesh.group_nodes(group) {
            if let Some(dof) = disc.dofs.dof(field, node, comp) {
                if owned.contains(&dof) {
                    fixed.push((dof, value(&disc.mesh.coords[node])));
                }
            }
        }
    };
    for bc in &case.bcs {
        if let BcKind::Displacement(components) = &bc.kind {
            for (c, value) in components.iter().enumerate().take(disc.mesh.dim) {
                if let Some(v) = value {
                    let v = v * bc.function.eval(t);
                    fix(&bc.group, 0, c, &|_| v);
                }
            }
        }
    }
    let g = gravity(case);
    for bc in &case.fluid_bcs {
        if let FluidBcKind::PorePressure(p) = bc.kind {
            let f = bc.function.eval(t);
            fix(&bc.group, 1, 0, &|x| p.at(x, f, &g));
        }
    }
    let t0 = case.initial.temperature.unwrap_or(0.0);
    for bc in &case.thermal_bcs {
        if let ThermalBcKind::Temperature(v) = bc.kind {
            let v = t0 + bc.function.eval(t) * (v - t0);
            fix(&bc.group, 2, 0, &|_| v);
        }
    }
    fixed.reverse();
    fixed.sort_by_key(|&(d, _)| d);
    fixed.dedup_by_key(|&mut (d, _)| d);
    fixed.into_iter().unzip()
}

/// The facets of `group` this rank assembles.
pub fn owned_facets(disc: &Discretization, group: &str) -> Vec<usize> {
    let group = disc
        .mesh
        .group(group)
        .expect("groups were checked against the mesh");
    group
        .entities
        .iter()
        .copied()
        .filter(|&f| disc.owns_facet(f))
        .collect()
}
