//! Cracks in a case's mesh (DESIGN.md s.3): the pre-existing cracks of `[fracture] cracks` split
//! into interface elements, their lips as the physics crate sees them, and the cohesive law.

use crate::config::{Case, Fracture};
use crate::discretization::Discretization;
use crate::parallel::{all_gather_f64, Fatal};
use mpi::topology::SimpleCommunicator;
use petsc::{InsertMode, Vector};
use porofrac_mesh::{CrackTip, Mesh};
use porofrac_physics::assembly::{InterfaceQuadrature, InterfaceSet, InterfaceTerm};
use porofrac_physics::kernels::cohesive::CohesiveHistory;
use porofrac_physics::kernels::Tensor;
use porofrac_physics::materials::{CohesiveLaw, CohesiveParameters, FluidLaw, Poroelastic};
use porofrac_physics::terms::{
    CarterLeakOff, ChannelFlow, ChannelHeat, ChannelStorage, CohesiveTraction, FluidOnLips,
};
use std::collections::BTreeSet;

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

/// The distance between the points `a` and `b` (m).
pub fn distance(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// The history of a pre-existing crack: fully separated (its lips carry no cohesive traction).
pub fn separated(law: &CohesiveLaw) -> CohesiveHistory {
    CohesiveHistory {
        d_max: law.critical_opening(),
        slip_plastic: 0.0,
    }
}

/// The crack model of a poroelastic case: the cohesive law, the fluid in the channel and where
/// cracks may grow.
pub struct CrackModel {
    /// The cohesive law of every interface element.
    pub law: CohesiveLaw,
    /// Tensile strength sigma_t of the Rankine criterion (Pa).
    pub strength: f64,
    /// Fluid bulk modulus in the channel (Pa).
    pub fluid_modulus: f64,
    /// Fluid viscosity in the channel (Pa s).
    pub viscosity: f64,
    /// Residual hydraulic aperture w_r (m): the channel conducts as if open by at least w_r
    /// (`[fracture] residual_aperture`, default 1e-3 d_c).
    pub min_aperture: f64,
    /// Carter leak-off coefficient C_L (m/s^(1/2)); 0: none. Faces leak once open by
    /// `min_aperture`.
    pub leakoff: f64,
    /// The facets cracks may grow into (sorted parent vertices); `None`: every interior facet.
    pub paths: Option<BTreeSet<Vec<usize>>>,
    /// Where cracks may nucleate away from the existing ones (`[fracture] nucleation`).
    pub nucleation: Vec<NucleationSite>,
    /// Most re-solves of one time station; reaching it is reported, never silent.
    pub max_resolves: usize,
    /// A warning for the run log when the cohesive process zone is under-resolved.
    pub warning: Option<String>,
    /// With heat: the fluid's heat capacity rho_w c_w (J/(m^3 K)) and volumetric thermal
    /// expansion alpha_w (1/K) in the channel.
    pub heat: Option<(f64, f64)>,
    /// With a temperature-dependent fluid (`fluid_table`): mu_w(T) in the channel, with
    /// `viscosity` its value at the initial temperature.
    pub fluid: Option<FluidLaw>,
}

/// The interface terms of a [`CrackModel`] at one time station.
pub struct CrackTerms<'a> {
    cohesive: CohesiveTraction<'a>,
    storage: ChannelStorage,
    flow: ChannelFlow<'a>,
    leakoff: Option<CarterLeakOff<'a>>,
    heat: Option<ChannelHeat<'a>>,
}

impl CrackTerms<'_> {
    /// The channel's heat term alone (none without heat), for the energy balance.
    pub fn heat_terms(&self) -> Vec<&dyn InterfaceTerm> {
        self.heat.iter().map(|h| h as &dyn InterfaceTerm).collect()
    }
    /// The channel's heat term, if any.
    pub fn heat(&self) -> Option<&ChannelHeat<'_>> {
        self.heat.as_ref()
    }

    /// The terms, for the interface assembly.
    pub fn list(&self) -> Vec<&dyn InterfaceTerm> {
        let mut terms: Vec<&dyn InterfaceTerm> =
            vec![&self.cohesive, &FluidOnLips, &self.storage, &self.flow];
        if let Some(l) = &self.leakoff {
            terms.push(l);
        }
        if let Some(h) = &self.heat {
            terms.push(h);
        }
        terms
    }
}

impl CrackModel {
    /// The crack model of a case with `[fracture]` whose first material is `material`, on a
    /// mesh whose shortest edge is `h_min` (m).
    pub fn new(
        case: &Case,
        mesh: &Mesh,
        material: &Poroelastic,
        h_min: f64,
    ) -> Result<Option<CrackModel>, Fatal> {
        let Some(f) = &case.fracture else {
            return Ok(None);
        };
        let young = material.drained().young();
        let law = cohesive_law(case, f, young, h_min)?;
        let paths = if f.paths.is_empty() {
            None
        } else {
            let mut keys = BTreeSet::new();
            for (name, _) in &f.paths {
                let group = mesh
                    .group(name)
                    .expect("groups were checked against the mesh");
                for &facet in &group.entities {
                    let mut k: Vec<usize> = mesh
                        .facets
                        .vertices(facet)
                        .iter()
                        .map(|&v| mesh.parent(v))
                        .collect();
                    k.sort_unstable();
                    keys.insert(k);
                }
            }
            Some(keys)
        };
        // The process zone against the facets the crack runs along (its path, or its start).
        let groups = if f.paths.is_empty() {
            &f.cracks
        } else {
            &f.paths
        };
        let longest = groups
            .iter()
            .flat_map(|(name, _)| {
                let g = mesh
                    .group(name)
                    .expect("groups were checked against the mesh");
                g.entities.iter().map(|&facet| {
                    let v = mesh.facets.vertices(facet);
                    distance(&mesh.coords[v[0]], &mesh.coords[v[1]])
                })
            })
            .fold(0.0, f64::max);
        let nu = material.drained().poisson();
        let l_cz = law.process_zone_length(young / (1.0 - nu * nu));
        let warning = (longest > 0.0 && l_cz < 3.0 * longest).then(|| {
            format!(
                "{}: the process zone E' G_f/sigma_t^2 = {l_cz:.3e} m spans {:.2} of the largest elements ({longest:.3e} m) along the crack path, fewer than 3 (about 30 give mesh-independent results): refine the path or check tensile_strength and fracture_energy",
                case.path.display(),
                l_cz / longest
            )
        });
        let mut nucleation: Vec<NucleationSite> = Vec::new();
        let mut seen = BTreeSet::new();
        for (name, loc) in &f.nucleation {
            let group = mesh
                .group(name)
                .expect("groups were checked against the mesh");
            let keys: Vec<Vec<usize>> = group
                .entities
                .iter()
                .map(|&facet| {
                    let mut key: Vec<usize> = mesh
                        .facets
                        .vertices(facet)
                        .iter()
                        .map(|&v| mesh.parent(v))
                        .collect();
                    key.sort_unstable();
                    key
                })
                .collect();
            for (key, cells) in keys.iter().zip(mesh.cells_of_facets(&keys)) {
                let [a, b] = cells[..] else {
                    let x = mesh.coords[key[0]];
                    return Err(Fatal::input(case.error_at(
                        loc,
                        format!("nucleation group \"{name}\" has a boundary facet (a vertex at ({}, {})): a crack nucleates only at interior facets", x[0], x[1]),
                    )));
                };
                if seen.insert(key.clone()) {
                    nucleation.push(NucleationSite {
                        facet: key.clone(),
                        cells: [a, b],
                    });
                }
            }
        }
        // By default a thousandth of the cohesive law's critical opening: closed and fresh faces
        // conduct, yet orders of magnitude below the open crack's w^3.
        let d_c = law.critical_opening();
        let min_aperture = f.residual_aperture.unwrap_or(1e-3 * d_c);
        if min_aperture >= d_c {
            return Err(Fatal::input(case.error_at(
                &f.loc,
                format!("[fracture] residual_aperture = {min_aperture:.3e} m: expected less than the critical opening d_c = 2 G_f/sigma_t = {d_c:.3e} m of the cohesive law"),
            )));
        }
        Ok(Some(CrackModel {
            warning,
            heat: None,
            fluid: None,
            strength: f.tensile_strength,
            fluid_modulus: material.fluid_modulus(),
            viscosity: material.viscosity(),
            min_aperture,
            leakoff: f.leakoff_coefficient,
            law,
            paths,
            nucleation,
            max_resolves: 100,
        }))
    }

    /// The terms at the station `t` (s) with the cohesive history of the last accepted station
    /// and the time each crack face was split, `exposed` (s, by face).
    pub fn terms<'a>(
        &'a self,
        t: f64,
        history: &'a [CohesiveHistory],
        exposed: &'a [f64],
    ) -> CrackTerms<'a> {
        let flow = ChannelFlow {
            viscosity: self.viscosity,
            min_aperture: self.min_aperture,
            fluid: self.fluid.as_ref(),
        };
        CrackTerms {
            leakoff: self.leakoff_term(t, exposed),
            cohesive: CohesiveTraction::new(&self.law, history),
            storage: ChannelStorage {
                fluid_modulus: self.fluid_modulus,
            },
            flow,
            heat: self.heat.map(|(rc, aw)| ChannelHeat {
                fluid_heat_capacity: rc,
                fluid_expansion: aw,
                flow,
            }),
        }
    }

    /// The Carter leak-off at the station `t` (s), if the case has any.
    pub fn leakoff_term<'a>(&self, t: f64, exposed: &'a [f64]) -> Option<CarterLeakOff<'a>> {
        (self.leakoff > 0.0).then_some(CarterLeakOff {
            coefficient: self.leakoff,
            wet_opening: self.min_aperture,
            t,
            exposed,
        })
    }
}

/// A tip and the stress the Rankine criterion reads there.
#[derive(Copy, Clone, Debug)]
pub struct TipStress {
    /// The tip.
    pub tip: CrackTip,
    /// Maximum principal effective stress (Pa, tension positive) of the tip's sample.
    pub sigma_1: f64,
    /// Its direction (unit).
    pub direction: [f64; 3],
}

/// A facet where a crack may nucleate: its vertices (sorted parent numbers) and the two cells
/// across it (cell numbers do not change with splits).
#[derive(Clone, Debug, PartialEq)]
pub struct NucleationSite {
    /// The facet's vertices.
    pub facet: Vec<usize>,
    /// The cells on either side.
    pub cells: [usize; 2],
}

/// A crack nucleating at a site: the facet and the normal effective stress across it.
#[derive(Clone, Debug)]
pub struct Nucleus {
    /// The facet's vertices (sorted parent numbers).
    pub facet: Vec<usize>,
    /// Normal effective stress n . sigma' . n across the facet (Pa, tension positive).
    pub normal_stress: f64,
}

/// Area (m^2) and mean effective stress [xx, yy, xy] (Pa) of each of `cells` (the same list on
/// every rank; each rank evaluates the ones it owns with `effective_stress`), gathered on every
/// rank. Collective.
fn cell_samples(
    world: &SimpleCommunicator,
    disc: &Discretization,
    cells: &[usize],
    effective_stress: impl Fn(&[usize]) -> Result<Vec<Tensor>, Fatal>,
) -> Result<std::collections::BTreeMap<usize, [f64; 4]>, Fatal> {
    let mesh = &disc.mesh;
    let area = |c: usize| {
        let v = mesh.cells.vertices(c);
        let (a, b, e) = (mesh.coords[v[0]], mesh.coords[v[1]], mesh.coords[v[2]]);
        0.5 * ((b[0] - a[0]) * (e[1] - a[1]) - (e[0] - a[0]) * (b[1] - a[1])).abs()
    };
    let mine: Vec<usize> = cells
        .iter()
        .copied()
        .filter(|&c| disc.cell_part[c] == disc.rank)
        .collect();
    let stress = effective_stress(&mine)?;
    let mut local = Vec::with_capacity(mine.len() * 5);
    for (c, s) in mine.iter().zip(&stress) {
        local.extend([*c as f64, area(*c), s[0][0], s[1][1], s[0][1]]);
    }
    let all = all_gather_f64(world, &local);
    Ok(all
        .chunks_exact(5)
        .map(|r| (r[0] as usize, [r[1], r[2], r[3], r[4]]))
        .collect())
}

/// The site where a crack nucleates at this station, if any (collective, the same on every
/// rank): among the sites of `model` that are not split and have no vertex on a crack (growth
/// there is the tips' business), the one with the largest normal effective stress
/// sigma_n = n . sigma' . n, with sigma' the area-weighted mean of its two cells' mean effective
/// stress, if that reaches the strength; ties go to the site listed first.
pub fn nucleation_split(
    world: &SimpleCommunicator,
    disc: &Discretization,
    model: &CrackModel,
    effective_stress: impl Fn(&[usize]) -> Result<Vec<Tensor>, Fatal>,
) -> Result<Option<Nucleus>, Fatal> {
    let mesh = &disc.mesh;
    let free: Vec<&NucleationSite> = model
        .nucleation
        .iter()
        .filter(|s| !mesh.is_split(&s.facet) && !s.facet.iter().any(|&v| mesh.on_crack(v)))
        .collect();
    if free.is_empty() {
        return Ok(None);
    }
    let mut cells: Vec<usize> = free.iter().flat_map(|s| s.cells).collect();
    cells.sort_unstable();
    cells.dedup();
    let samples = cell_samples(world, disc, &cells, effective_stress)?;
    let mut best: Option<Nucleus> = None;
    for site in free {
        let (mut w, mut sxx, mut syy, mut sxy) = (0.0, 0.0, 0.0, 0.0);
        for c in site.cells {
            let [a, xx, yy, xy] = samples[&c];
            w += a;
            sxx += a * xx;
            syy += a * yy;
            sxy += a * xy;
        }
        let (p, q) = (mesh.coords[site.facet[0]], mesh.coords[site.facet[1]]);
        let (tx, ty) = (q[0] - p[0], q[1] - p[1]);
        let len = tx.hypot(ty);
        let (nx, ny) = (-ty / len, tx / len);
        let sigma_n = (nx * nx * sxx + ny * ny * syy + 2.0 * nx * ny * sxy) / w;
        if sigma_n >= model.strength && best.as_ref().is_none_or(|b| sigma_n > b.normal_stress) {
            best = Some(Nucleus {
                facet: site.facet.clone(),
                normal_stress: sigma_n,
            });
        }
    }
    Ok(best)
}

/// The stress at every crack tip (collective), sampled the same way whatever the partition: the
/// area-weighted mean of the cells' mean effective stress over the cells around the tip vertex
/// that lie ahead of it (centroid on the far side of the tip from the crack: (c - tip) . (tip -
/// behind) > 0; all of them if none does). Each rank evaluates its own cells with
/// `effective_stress(cells)`; the samples are gathered and summed in cell order on every rank.
pub fn tip_stresses(
    world: &SimpleCommunicator,
    disc: &Discretization,
    effective_stress: impl Fn(&[usize]) -> Result<Vec<Tensor>, Fatal>,
) -> Result<Vec<TipStress>, Fatal> {
    let mesh = &disc.mesh;
    let tips = mesh.crack_tips();
    if tips.is_empty() {
        return Ok(Vec::new());
    }
    let nv = mesh.cells.kind.n_vertices();
    let centroid = |c: usize| {
        let mut x = [0.0; 3];
        for &n in mesh.cells.vertices(c) {
            for (xd, cd) in x.iter_mut().zip(mesh.coords[n]) {
                *xd += cd / nv as f64;
            }
        }
        x
    };
    // (tip, cell) of every fan cell, ahead ones flagged
    let mut fan: Vec<(usize, usize, bool)> = Vec::new();
    for (k, tip) in tips.iter().enumerate() {
        let (t, b) = (mesh.coords[tip.vertex], mesh.coords[tip.behind]);
        for c in 0..mesh.cells.len() {
            if mesh
                .cells
                .vertices(c)
                .iter()
                .any(|&n| mesh.parent(n) == tip.vertex)
            {
                let x = centroid(c);
                let ahead = (0..3).map(|d| (x[d] - t[d]) * (t[d] - b[d])).sum::<f64>() > 0.0;
                fan.push((k, c, ahead));
            }
        }
    }
    let fan_cells: Vec<usize> = fan.iter().map(|f| f.1).collect();
    let by_cell = cell_samples(world, disc, &fan_cells, effective_stress)?;
    let mut out = Vec::with_capacity(tips.len());
    for (k, tip) in tips.iter().enumerate() {
        let cells: Vec<&(usize, usize, bool)> = fan.iter().filter(|f| f.0 == k).collect();
        let any_ahead = cells.iter().any(|f| f.2);
        let (mut w, mut sxx, mut syy, mut sxy) = (0.0, 0.0, 0.0, 0.0);
        for f in cells.iter().filter(|f| f.2 || !any_ahead) {
            let [a, xx, yy, xy] = by_cell[&f.1];
            w += a;
            sxx += a * xx;
            syy += a * yy;
            sxy += a * xy;
        }
        let (sxx, syy, sxy) = (sxx / w, syy / w, sxy / w);
        let mean = 0.5 * (sxx + syy);
        let radius = (0.25 * (sxx - syy).powi(2) + sxy * sxy).sqrt();
        let angle = 0.5 * (2.0 * sxy).atan2(sxx - syy);
        out.push(TipStress {
            tip: *tip,
            sigma_1: mean + radius,
            direction: [angle.cos(), angle.sin(), 0.0],
        });
    }
    Ok(out)
}

/// The facets to split: at each tip whose stress reaches the strength, the facet ahead most
/// nearly normal to the principal direction (see [`Mesh::growth_facet`]), once each.
pub fn rankine_splits(mesh: &Mesh, model: &CrackModel, stresses: &[TipStress]) -> Vec<Vec<usize>> {
    let mut out: Vec<Vec<usize>> = Vec::new();
    for s in stresses.iter().filter(|s| s.sigma_1 >= model.strength) {
        let eligible = |edge: &[usize]| model.paths.as_ref().is_none_or(|p| p.contains(edge));
        if let Some(edge) = mesh.growth_facet(&s.tip, s.direction, eligible) {
            let e = edge.to_vec();
            if !out.iter().any(|o| {
                let (mut a, mut b) = (o.clone(), e.clone());
                a.sort_unstable();
                b.sort_unstable();
                a == b
            }) {
                out.push(e);
            }
        }
    }
    out
}

/// `old_x` (numbered by `old`) in the numbering of `new`, the same mesh after more splits that
/// made `copies` (`(new node, node copied)`, in order) into `new_x` (ghosts updated): a node keeps
/// its values, a copy takes those of the node it was copied from, the pressure lives on the
/// parents. Collective.
pub fn transfer(
    world: &SimpleCommunicator,
    old: &Discretization,
    new: &Discretization,
    copies: &[(usize, usize)],
    old_x: &Vector,
    new_x: &mut Vector,
) -> Result<(), Fatal> {
    let all = all_gather_f64(world, &old_x.with_array(|a| a.to_vec())?);
    let n_old = old.mesh.coords.len();
    let mut origin: Vec<usize> = (0..new.mesh.coords.len()).collect();
    for &(n, from) in copies {
        origin[n] = if from < n_old { from } else { origin[from] };
    }
    let owned = new.dofs.owned_range(new.rank);
    let (mut rows, mut vals) = (Vec::new(), Vec::new());
    for &n in new.dofs.owned_nodes(new.rank) {
        for (fi, f) in new.dofs.fields().iter().enumerate() {
            for c in 0..f.ncomp {
                if let (Some(d), Some(od)) =
                    (new.dofs.dof(fi, n, c), old.dofs.dof(fi, origin[n], c))
                {
                    if owned.contains(&d) {
                        rows.push(d);
                        vals.push(all[od]);
                    }
                }
            }
        }
    }
    new_x.set_values(&rows, &vals, InsertMode::Insert)?;
    new_x.assemble()?;
    new_x.ghost_update()?;
    Ok(())
}

/// Checks that an injection point `x` (m) of a case with cracks is a vertex on a crack or a crack
/// path (the wellbore feeds the crack): an input error at `loc` otherwise, naming the nearest
/// such vertex.
pub fn check_injection(
    case: &Case,
    mesh: &Mesh,
    loc: &crate::config::Loc,
    x: &[f64; 3],
) -> Result<(), Fatal> {
    let Some(f) = &case.fracture else {
        return Ok(());
    };
    let mut nodes: BTreeSet<usize> = BTreeSet::new();
    for (name, _) in f.cracks.iter().chain(&f.paths) {
        let group = mesh
            .group(name)
            .expect("groups were checked against the mesh");
        for &facet in &group.entities {
            nodes.extend(mesh.facets.vertices(facet).iter().map(|&v| mesh.parent(v)));
        }
    }
    let tol = 1e-9 * mesh.stats().max_edge.max(f64::MIN_POSITIVE);
    let dist = |n: usize| distance(&mesh.coords[n], x);
    let nearest = nodes
        .iter()
        .copied()
        .min_by(|&a, &b| dist(a).total_cmp(&dist(b)));
    match nearest {
        Some(n) if dist(n) <= tol => Ok(()),
        Some(n) => {
            let y = mesh.coords[n];
            Err(Fatal::input(case.error_at(
                loc,
                format!(
                    "source point ({}, {}) is not on a crack or crack path: with [fracture] an injection feeds the crack and must sit on a vertex of a [fracture] cracks or paths group (the nearest is ({}, {}), {:.3e} m away)",
                    x[0], x[1], y[0], y[1], dist(n)
                ),
            )))
        }
        None => Err(Fatal::input(case.error_at(
            loc,
            "with [fracture] an injection feeds the crack: give [fracture] cracks or paths groups for it to sit on",
        ))),
    }
}
