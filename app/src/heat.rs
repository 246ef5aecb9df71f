//! The heat model of the Biot driver (`[physics] heat = true`, DESIGN.md s.3): the thermal
//! material of a `[[material]]`, the SUPG cell sizes, the thermal boundary loads of a step and the
//! heat carried in by injected fluid. The physics itself is in `porofrac_physics::terms` (heat
//! storage, conduction, advection, SUPG, thermal strain and pressurization).

use crate::config::{Case, Material, ThermalBcKind};
use crate::discretization::Discretization;
use crate::regions::owned_facets;
use porofrac_mesh::Mesh;
use porofrac_physics::assembly::{BoundaryTerm, DofValues};
use porofrac_physics::fe::LocatedPoint;
use porofrac_physics::materials::{FluidLaw, Poroelastic, Thermal, ThermalParameters};
use porofrac_physics::terms::{Convection, HeatFlux};

/// The thermal material of `m` on its skeleton `poro`.
pub fn thermal(m: &Material, poro: &Poroelastic) -> Result<Thermal, String> {
    let t = m
        .thermal
        .as_ref()
        .ok_or("[physics] heat = true needs the thermal properties of every material")?;
    let k = t.conductivity;
    Thermal::new(
        ThermalParameters {
            conductivity: [[k[0], 0.0, 0.0], [0.0, k[1], 0.0], [0.0, 0.0, k[2]]],
            solid_specific_heat: t.solid_specific_heat,
            fluid_specific_heat: t.fluid_specific_heat,
            solid_expansion: t.solid_expansion,
            fluid_expansion: t.fluid_expansion,
        },
        poro,
    )
    .map_err(|e| e.to_string())
}

/// The pore fluid of `m`: its viscosity and density, and their `fluid_table` if any.
pub fn fluid_law(m: &Material) -> FluidLaw {
    match &m.poro {
        Some(p) => {
            let tables = p.fluid_table.as_ref();
            FluidLaw::new(
                p.fluid_viscosity,
                p.fluid_density,
                tables.and_then(|t| t.viscosity.clone()),
                tables.and_then(|t| t.density.clone()),
            )
        }
        None => FluidLaw::new(1.0, 0.0, None, None),
    }
}

/// The SUPG size of each cell (m): its diameter, the longest distance between two of its
/// vertices (the conservative choice: a larger h adds more streamline diffusion, never less).
pub fn cell_sizes(mesh: &Mesh) -> Vec<f64> {
    (0..mesh.cells.len())
        .map(|c| {
            let v = mesh.cells.vertices(c);
            let mut h = 0.0f64;
            for (i, &a) in v.iter().enumerate() {
                for &b in &v[i + 1..] {
                    let (xa, xb) = (mesh.coords[a], mesh.coords[b]);
                    let d2: f64 = (0..3).map(|d| (xa[d] - xb[d]).powi(2)).sum();
                    h = h.max(d2.sqrt());
                }
            }
            h
        })
        .collect()
}

/// The `heat_flux` and `convection` conditions at time `t` (s) as boundary terms on the
/// temperature, each with the facets of its group this rank assembles. The time function
/// multiplies the flux, or the film coefficient h of a convection condition.
pub fn thermal_loads(
    case: &Case,
    disc: &Discretization,
    t: f64,
    fields: (usize, usize, usize),
) -> Vec<(Vec<usize>, Box<dyn BoundaryTerm>)> {
    let (u, p, tf) = fields;
    let mut loads: Vec<(Vec<usize>, Box<dyn BoundaryTerm>)> = Vec::new();
    for bc in &case.thermal_bcs {
        let f = bc.function.eval(t);
        let term: Box<dyn BoundaryTerm> = match bc.kind {
            ThermalBcKind::HeatFlux(q) => {
                let q = q * f;
                Box::new(HeatFlux::new(move |_, _| q).on_fields(u, p, tf))
            }
            ThermalBcKind::Convection {
                coefficient,
                ambient,
            } => Box::new(Convection::new(coefficient * f, ambient).on_fields(u, p, tf)),
            ThermalBcKind::Temperature(_) => continue,
        };
        loads.push((owned_facets(disc, &bc.group), term));
    }
    loads
}

/// The heat a point injection of fluid at temperature T_in brings to the rock it enters, in the
/// advective form of the energy balance: rho_w c_w Q (T_in - T(x_s)) (W, or W/m per unit
/// thickness in 2D), for an injection rate Q > 0 (m^3/s; extraction carries the local
/// temperature away and exchanges nothing). As a residual on the temperature DOFs of the cell
/// holding x_s: r_a = rho_w c_w Q N_a (T(x_s) - T_in), with the Jacobian rho_w c_w Q N_a N_b.
pub struct InjectedHeat<'a> {
    /// The P1 weights N_a(x_s) of the cell's vertices.
    pub at: &'a LocatedPoint,
    /// rho_w c_w of the cell's material (J/(m^3 K)).
    pub fluid_heat_capacity: f64,
    /// Q at t_{n+theta} (m^3/s).
    pub rate: f64,
    /// T_in (K).
    pub temperature: f64,
}

impl InjectedHeat<'_> {
    fn coefficient(&self) -> f64 {
        self.fluid_heat_capacity * self.rate.max(0.0)
    }

    /// The residual entries for the temperature DOFs `dofs` of the cell (vertex order) at `state`.
    pub fn residual(&self, dofs: &[usize], state: &dyn DofValues) -> Vec<f64> {
        let n = self.at.vertex_values();
        let t: f64 = n.iter().zip(dofs).map(|(w, &d)| w * state.value(d)).sum();
        let c = self.coefficient() * (t - self.temperature);
        n.iter().map(|w| c * w).collect()
    }

    /// The Jacobian block (row-major, vertex order) for the same DOFs.
    pub fn jacobian(&self) -> Vec<f64> {
        let n = self.at.vertex_values();
        let c = self.coefficient();
        n.iter()
            .flat_map(|a| n.iter().map(move |b| c * a * b))
            .collect()
    }
}
