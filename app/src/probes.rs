//! `[[probe]]` evaluation, shared by the drivers: each probe is resolved once to a weighted sum
//! of DOF entries, of the solution (point values, group averages) or of the unconstrained
//! momentum residual (reaction forces), and evaluated collectively.
//!
//! Reactions. The residual R(x) = int grad v : sigma - int v . rho g - int_Gamma v . t
//! (internal minus external forces: the effective stress, the Biot term -b p I, the in-situ
//! state, body forces and boundary loads), assembled WITHOUT the Dirichlet row replacement, is
//! at a converged state zero on every free DOF and, on a constrained DOF, the nodal force the
//! constraint exerts on the body (equilibrium: internal = external + reaction). A reaction
//! probe sums it over the displacement DOFs of component c of the nodes of its facet group
//! (each rank its owned DOFs, then an MPI sum). Sign: the force ON the body, so that reaction
//! plus applied loads is zero for the whole body; a column under a downward load q on its top,
//! fixed at its base, has a base reaction_y of +q times the top's area (N, or N/m per unit
//! thickness in 2D). A node shared with another constrained group (a corner) counts in both.

use crate::config::{Case, ProbeAt, ProbeField};
use crate::discretization::Discretization;
use crate::parallel::Fatal;
use crate::state::LocalValues;
use mpi::collective::SystemOperation;
use mpi::topology::SimpleCommunicator;
use mpi::traits::*;
use porofrac_mesh::Mesh;
use porofrac_physics::assembly::DofValues;
use porofrac_physics::fe::{locate_point, shape_values, LocatedPoint};

/// What a probe's DOF entries are read from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Reads {
    /// The solution (displacement, m; pore pressure, Pa; temperature, K).
    Solution,
    /// The unconstrained momentum residual (nodal forces, N or N/m).
    Residual,
}

/// A probe resolved to a weighted sum of DOF entries: the field's shape functions at a point
/// (read on the rank owning the cell that holds the point), the mean over a group's nodes, or
/// the residual summed over a facet group's nodes (each DOF read on the rank owning it).
pub struct ProbeDofs {
    terms: Vec<(usize, f64)>,
    /// The rank that reads every term (point probes); `None`: each DOF's owner.
    reader: Option<usize>,
    reads: Reads,
}

/// The cell containing `x` (the lowest-numbered one on a shared facet), if any.
pub fn find_cell(mesh: &Mesh, x: &[f64; 3]) -> Option<(usize, LocatedPoint)> {
    (0..mesh.cells.len()).find_map(|c| {
        let coords: Vec<[f64; 3]> = mesh
            .cells
            .nodes(c)
            .iter()
            .map(|&n| mesh.coords[n])
            .collect();
        locate_point(mesh.cells.kind, &coords, x, 1e-10).map(|l| (c, l))
    })
}

/// Resolves the case's probes on `disc`, whose field `u` is the displacement and fields `p` and
/// `t`, if any, the pore pressure and the temperature (on the vertices). The same on every rank
/// (the mesh is replicated).
pub fn resolve(
    case: &Case,
    disc: &Discretization,
    u: usize,
    p: Option<usize>,
    t: Option<usize>,
) -> Result<Vec<ProbeDofs>, Fatal> {
    let mesh = &disc.mesh;
    let mut out = Vec::new();
    for probe in &case.probes {
        let field = match probe.field {
            ProbeField::Pressure => p.ok_or_else(|| {
                Fatal::input(case.error_at(&probe.loc, "this model has no pore pressure"))
            })?,
            ProbeField::Temperature => t.ok_or_else(|| {
                Fatal::input(case.error_at(&probe.loc, "this model has no temperature"))
            })?,
            ProbeField::Displacement(_) | ProbeField::Reaction(_) => u,
        };
        let comp = probe.field.component().unwrap_or(0);
        let dof = |n: usize| disc.dofs.dof(field, n, comp);
        out.push(match &probe.at {
            ProbeAt::Point(x) => {
                let (cell, located) = find_cell(mesh, x).ok_or_else(|| {
                    Fatal::input(
                        case.error_at(&probe.loc, format!("probe point {x:?} is outside the mesh")),
                    )
                })?;
                let nodes = mesh.cells.nodes(cell);
                let weights: Vec<f64> = if Some(field) == p || Some(field) == t {
                    located.vertex_values().to_vec()
                } else {
                    let mut n = vec![0.0; nodes.len()];
                    shape_values(mesh.cells.kind, &located.xi, &mut n);
                    n
                };
                let terms = nodes
                    .iter()
                    .zip(weights)
                    .filter_map(|(&n, w)| dof(n).map(|d| (d, w)))
                    .collect();
                ProbeDofs {
                    terms,
                    reader: Some(disc.cell_part[cell]),
                    reads: Reads::Solution,
                }
            }
            ProbeAt::Average(group) => {
                let g = mesh
                    .group(group)
                    .expect("groups were checked against the mesh");
                let dofs: Vec<usize> = mesh.group_nodes(g).into_iter().filter_map(dof).collect();
                let w = 1.0 / dofs.len() as f64;
                ProbeDofs {
                    terms: dofs.into_iter().map(|d| (d, w)).collect(),
                    reader: None,
                    reads: Reads::Solution,
                }
            }
            ProbeAt::Total(group) => {
                // The facet group of that name (a name may also label a group of another
                // dimension; the case check made sure the facet one exists).
                let g = mesh
                    .groups
                    .iter()
                    .find(|g| &g.name == group && g.dim + 1 == mesh.dim)
                    .expect("reaction groups were checked to be facet groups");
                ProbeDofs {
                    terms: mesh
                        .group_nodes(g)
                        .into_iter()
                        .filter_map(dof)
                        .map(|d| (d, 1.0))
                        .collect(),
                    reader: None,
                    reads: Reads::Residual,
                }
            }
        });
    }
    Ok(out)
}

/// Whether any probe reads the unconstrained residual (a reaction), which the driver must then
/// assemble at the converged state.
pub fn need_residual(probes: &[ProbeDofs]) -> bool {
    probes.iter().any(|p| p.reads == Reads::Residual)
}

/// The probes' values (collective): from the ghosted `state` and, for reactions, from
/// `residual`, this rank's owned entries of the momentum residual assembled without the
/// Dirichlet row replacement (required when [`need_residual`]).
pub fn values(
    world: &SimpleCommunicator,
    disc: &Discretization,
    probes: &[ProbeDofs],
    state: &LocalValues,
    residual: Option<&[f64]>,
) -> Vec<f64> {
    let owned = disc.dofs.owned_range(disc.rank);
    let local: Vec<f64> = probes
        .iter()
        .map(|p| {
            let mine = p.terms.iter().filter(|(d, _)| match p.reader {
                Some(r) => r == disc.rank,
                None => owned.contains(d),
            });
            match p.reads {
                Reads::Solution => mine.map(|&(d, w)| w * state.value(d)).sum::<f64>(),
                Reads::Residual => {
                    let r = residual.expect("reaction probes need the unconstrained residual");
                    mine.map(|&(d, w)| w * r[d - owned.start]).sum::<f64>()
                }
            }
        })
        .collect();
    let mut global = vec![0.0; local.len()];
    if !local.is_empty() {
        world.all_reduce_into(&local[..], &mut global[..], SystemOperation::sum());
    }
    global
}
