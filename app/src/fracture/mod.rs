//! Cohesive cracks (DESIGN.md s.3), apart from the time-dependent driver (this module imports
//! nothing from `crate::problem`): the crack model of a case ([`CrackModel`]) and its interface
//! terms; the interface elements of a mesh ([`Lips`]); where cracks grow, behind one interface
//! ([`GrowthCriterion`]: the 2D tip criterion today); the split of the mesh and the crack's
//! bookkeeping ([`Growth`]); the crack grid of the output ([`CrackCells`]); and the cohesive laws with their history per interface point
//! ([`Law`], [`CrackState`]).

mod criterion;
mod grid;
mod laws;
mod lips;
mod model;
mod propagate;

pub use criterion::{criterion_for, CellStress, GrowthCriterion, NucleationSite, Nucleus, Splits};
pub use grid::{CrackCells, PressureAt};
pub use laws::{CrackState, Law};
pub use lips::Lips;
pub use model::{
    check_on_crack, cohesive_law, Bulk, CrackModel, CrackTerms, FaceMaterial, LawSpec,
};
pub use propagate::{insert_cracks, transfer, Growth};

/// A linear-softening law for the tests: sigma_t 1 MPa, G_f 100 J/m^2, beta 1, the contact
/// penalty `k_n` (Pa/m) normal and tangential, the friction coefficient `friction` (-).
#[cfg(test)]
pub(crate) fn test_law(k_n: f64, friction: f64) -> porofrac_physics::materials::CohesiveLaw {
    use porofrac_physics::materials::{CohesiveLaw, CohesiveParameters};
    CohesiveLaw::new(CohesiveParameters {
        tensile_strength: 1e6,
        fracture_energy: 100.0,
        shear_fracture_energy: 100.0,
        mixed_mode_weight: 1.0,
        initial_opening: None,
        normal_penalty: k_n,
        shear_penalty: k_n,
        friction,
        cohesion: 0.0,
    })
    .expect("valid test parameters")
}

/// The distance between the points `a` and `b` (m).
pub fn distance(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}
