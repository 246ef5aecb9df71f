//! Cracks in a case's mesh (DESIGN.md s.3): the pre-existing cracks of `[fracture] cracks` split
//! into interface elements, their lips as the physics crate sees them, and the cohesive law.

use crate::config::{Case, Fracture};
use crate::discretization::Discretization;
use crate::parallel::Fatal;
use porofrac_mesh::Mesh;
use porofrac_physics::assembly::{InterfaceQuadrature, InterfaceSet};
use porofrac_physics::kernels::cohesive::CohesiveHistory;
use porofrac_physics::materials::{CohesiveLaw, CohesiveParameters};

/// Splits the facets of every group of `[fracture] cracks` (in file order, each group's facets in
/// mesh order), identically on every rank. A group with a boundary facet is an input error.
pub fn insert_cracks(case: &Case, mesh: &mut Mesh) -> Result<(), Fatal> {
    let Some(fracture) = &case.fracture else {
        return Ok(());
    };
    for (name, loc) in &fracture.cracks {
        let group = mesh
            .group(name)
            .expect("groups were checked against the mesh");
        let facets: Vec<Vec<usize>> = group
            .entities
            .iter()
            .map(|&f| mesh.facets.vertices(f).to_vec())
            .collect();
        mesh.split_facets(&facets).map_err(|e| {
            Fatal::input(case.error_at(
                loc,
                format!("crack group \"{name}\" cannot be split: {e} (a crack must lie inside the mesh)"),
            ))
        })?;
    }
    Ok(())
}

/// The lips of the mesh's interface elements, flat, and the elements this rank assembles (those
/// whose '+' cell it owns).
pub struct Lips {
    /// '+' lip nodes, facet order.
    pub plus: Vec<usize>,
    /// '-' lip nodes.
    pub minus: Vec<usize>,
    /// Elements of this rank.
    pub owned: Vec<usize>,
}

impl Lips {
    /// The lips of `disc`'s mesh.
    pub fn new(disc: &Discretization) -> Lips {
        let mesh = &disc.mesh;
        let n = mesh.crack_faces().len();
        Lips {
            plus: (0..n).flat_map(|f| mesh.lip_nodes(f, 0)).collect(),
            minus: (0..n).flat_map(|f| mesh.lip_nodes(f, 1)).collect(),
            owned: (0..n)
                .filter(|&f| disc.cell_part[mesh.crack_faces()[f].cells[0]] == disc.rank)
                .collect(),
        }
    }

    /// The interface set over this rank's elements (lumped, Newton-Cotes integration).
    pub fn set<'a>(&'a self, mesh: &'a Mesh) -> InterfaceSet<'a> {
        InterfaceSet {
            coords: &mesh.coords,
            kind: mesh.facets.kind,
            plus: &self.plus,
            minus: &self.minus,
            faces: &self.owned,
            quadrature: InterfaceQuadrature::NewtonCotes,
        }
    }
}

/// The cohesive law of `[fracture]` for a matrix of Young's modulus `young` (Pa) meshed down to
/// `h_min` (m): the contact penalty defaults to 100 E / h_min.
pub fn cohesive_law(
    case: &Case,
    fracture: &Fracture,
    young: f64,
    h_min: f64,
) -> Result<CohesiveLaw, Fatal> {
    let normal_penalty = fracture.contact_stiffness.unwrap_or(100.0 * young / h_min);
    CohesiveLaw::new(CohesiveParameters {
        tensile_strength: fracture.tensile_strength,
        fracture_energy: fracture.fracture_energy,
        mixed_mode_weight: fracture.mixed_mode_weight,
        initial_opening: None,
        normal_penalty,
        shear_penalty: normal_penalty,
        friction: fracture.friction,
        cohesion: 0.0,
    })
    .map_err(|e| Fatal::input(case.error_at(&fracture.loc, e.to_string())))
}

/// The history of a pre-existing crack: fully separated (its lips carry no cohesive traction).
pub fn separated(law: &CohesiveLaw) -> CohesiveHistory {
    CohesiveHistory {
        d_max: law.critical_opening(),
        slip_plastic: 0.0,
    }
}
