//! The crack model of a case with `[fracture]` (DESIGN.md s.3): the cohesive law, the fluid in
//! the crack channel, where cracks may grow and nucleate; its interface terms at a station; and
//! the check that an injection feeds a crack.

use super::criterion::NucleationSite;
use super::{distance, Law};
use crate::config::{Case, CohesiveProperties, Fracture, Interface, Loc};
use crate::parallel::Fatal;
use porofrac_mesh::Mesh;
use porofrac_physics::assembly::InterfaceTerm;
use porofrac_physics::kernels::cohesive::CohesiveHistory;
use porofrac_physics::materials::{
    CohesiveLaw, CohesiveParameters, FluidLaw, Poroelastic, Thermal,
};
use porofrac_physics::terms::{
    ByFace, CarterLeakOff, ChannelFlow, ChannelHeat, ChannelStorage, CohesiveTraction,
    CohesiveViscosity, FluidOnLips,
};
use std::collections::BTreeSet;

/// A cohesive law as the case gives it: `[fracture]`'s, or an `[[interface]]`'s (which falls
/// back on `[fracture]`'s), with the table that gives it ("[fracture]" or "[[interface]]") and
/// where.
#[derive(Clone, Copy)]
pub struct LawSpec<'c> {
    pub law: CohesiveProperties,
    pub table: &'static str,
    pub loc: &'c Loc,
}

impl<'c> LawSpec<'c> {
    /// `[fracture]`'s law.
    pub fn of_fracture(f: &'c Fracture) -> Self {
        LawSpec {
            law: CohesiveProperties::of_fracture(f),
            table: "[fracture]",
            loc: &f.loc,
        }
    }

    /// An `[[interface]]`'s law.
    pub fn of_interface(i: &'c Interface) -> Self {
        LawSpec {
            law: i.law,
            table: "[[interface]]",
            loc: &i.loc,
        }
    }
}

/// The cohesive law `spec` for a matrix of Young's modulus `young` (Pa) meshed down to `h_min`
/// (m): the contact penalty is `[fracture] contact_stiffness`, by default 100 E / h_min.
pub fn cohesive_law(
    case: &Case,
    spec: &LawSpec<'_>,
    young: f64,
    h_min: f64,
) -> Result<CohesiveLaw, Fatal> {
    let contact = case.fracture.as_ref().and_then(|f| f.contact_stiffness);
    let normal_penalty = contact.unwrap_or(100.0 * young / h_min);
    let law = &spec.law;
    CohesiveLaw::new(CohesiveParameters {
        tensile_strength: law.tensile_strength,
        fracture_energy: law.fracture_energy,
        shear_fracture_energy: law.shear_fracture_energy.unwrap_or(law.fracture_energy),
        mixed_mode_weight: law.mixed_mode_weight,
        initial_opening: None,
        normal_penalty,
        shear_penalty: normal_penalty,
        friction: law.friction,
        cohesion: law.cohesion,
    })
    .map_err(|e| Fatal::input(case.error_at(spec.loc, e.to_string())))
}

/// What a crack face takes from the bulk material on its '+' side: the cohesive law with that
/// material's contact penalty, and the fluid of its pores in the channel.
pub struct FaceMaterial {
    /// The cohesive law: `[fracture]`'s, with the contact penalty 100 E/h_min of this
    /// material's drained Young's modulus E (unless `[fracture] contact_stiffness` is given).
    pub law: CohesiveLaw,
    /// Residual hydraulic aperture w_r (m): the channel conducts as if open by at least w_r.
    pub min_aperture: f64,
    /// The viscous regularization's eta = zeta sigma_t/d_c (Pa s/m); 0: none.
    pub damping: f64,
    /// Fluid bulk modulus K_w in the channel (Pa).
    pub fluid_modulus: f64,
    /// Fluid viscosity mu_w in the channel (Pa s; at the initial temperature with `fluid`).
    pub viscosity: f64,
    /// With a temperature-dependent fluid (`fluid_table`): mu_w(T) in the channel.
    pub fluid: Option<FluidLaw>,
    /// With heat: the fluid's heat capacity rho_w c_w (J/(m^3 K)) and volumetric thermal
    /// expansion alpha_w (1/K) in the channel.
    pub heat: Option<(f64, f64)>,
}

/// A `[[material]]` as the crack sees it: its poroelastic constants, with heat its thermal
/// ones, and its pore fluid.
#[derive(Clone, Copy)]
pub struct Bulk<'a> {
    pub poro: &'a Poroelastic,
    pub thermal: Option<&'a Thermal>,
    pub fluid: &'a FluidLaw,
}

impl FaceMaterial {
    /// The face material of the law `spec` on `bulk`, on a mesh whose shortest edge is `h_min`
    /// (m).
    pub fn new(
        case: &Case,
        spec: &LawSpec<'_>,
        bulk: Bulk<'_>,
        h_min: f64,
    ) -> Result<FaceMaterial, Fatal> {
        let law = cohesive_law(case, spec, bulk.poro.drained().young(), h_min)?;
        // By default a thousandth of the cohesive law's critical opening: closed and fresh faces
        // conduct, yet orders of magnitude below the open crack's w^3.
        let d_c = law.critical_opening();
        let min_aperture = spec.law.residual_aperture.unwrap_or(1e-3 * d_c);
        if min_aperture >= d_c {
            return Err(Fatal::input(case.error_at(
                spec.loc,
                format!("{} residual_aperture = {min_aperture:.3e} m: expected less than the critical opening d_c = 2 G_f/sigma_t = {d_c:.3e} m of the cohesive law", spec.table),
            )));
        }
        Ok(FaceMaterial {
            damping: spec.law.viscous_regularization * law.tensile_strength() / d_c,
            law,
            min_aperture,
            fluid_modulus: bulk.poro.fluid_modulus(),
            viscosity: bulk.poro.viscosity(),
            fluid: bulk.thermal.and(
                bulk.fluid
                    .depends_on_temperature()
                    .then(|| bulk.fluid.clone()),
            ),
            heat: bulk
                .thermal
                .map(|th| (th.fluid_heat_capacity(), th.fluid_expansion())),
        })
    }
}

/// The crack model of a poroelastic case: the cohesive law and the channel's fluid of each
/// material and interface group, and where cracks may grow.
pub struct CrackModel {
    /// What a face takes from its law and its '+' cell's `[[material]]`, by face material
    /// index: first `[fracture]`'s law on each material (index = material), then each
    /// `[[interface]]` group's on each (index = (1 + group) n_materials + material).
    pub materials: Vec<FaceMaterial>,
    /// Whether the faces of each face material index start bonded (an intact interface) rather
    /// than separated (a starting crack).
    pub bonded: Vec<bool>,
    /// The material index of each cell.
    pub material_of_cell: Vec<usize>,
    /// Tensile strength sigma_t of the Rankine criterion away from the interfaces (Pa).
    pub strength: f64,
    /// The facets of each `[[interface]]` group (sorted parent vertices) and its tensile
    /// strength (Pa), in case order.
    pub interfaces: Vec<(BTreeSet<Vec<usize>>, f64)>,
    /// The wetted opening of the leak-off (m): `[fracture]`'s residual aperture.
    pub min_aperture: f64,
    /// Carter leak-off coefficient C_L (m/s^(1/2)); 0: none. Faces leak once open by
    /// `min_aperture`.
    pub leakoff: f64,
    /// The facets cracks may grow into (sorted parent vertices); `None`: every interior facet.
    pub paths: Option<BTreeSet<Vec<usize>>>,
    /// Where cracks may nucleate away from the existing ones (`[fracture] nucleation`).
    pub nucleation: Vec<NucleationSite>,
    /// Most re-solves of one time station (`[fracture] max_resolves`); reaching it is
    /// reported, never silent.
    pub max_resolves: usize,
    /// A note for the run log on how the cohesive process zone is resolved along the path.
    pub note: Option<String>,
}

/// The interface terms of a [`CrackModel`] at one time station.
pub struct CrackTerms<'a> {
    cohesive: ByFace<'a, CohesiveTraction<'a>>,
    viscous: Option<ByFace<'a, CohesiveViscosity>>,
    storage: ByFace<'a, ChannelStorage>,
    flow: ByFace<'a, ChannelFlow<'a>>,
    leakoff: Option<CarterLeakOff<'a>>,
    heat: Option<ByFace<'a, ChannelHeat<'a>>>,
}

impl CrackTerms<'_> {
    /// The channel's heat term alone (none without heat), for the energy balance.
    pub fn heat_terms(&self) -> Vec<&dyn InterfaceTerm> {
        self.heat.iter().map(|h| h as &dyn InterfaceTerm).collect()
    }
    /// The channel's storage term.
    pub fn storage(&self) -> &dyn InterfaceTerm {
        &self.storage
    }
    /// The Carter leak-off term, if the case has one.
    pub fn leakoff(&self) -> Option<&CarterLeakOff<'_>> {
        self.leakoff.as_ref()
    }
    /// The channel's heat term, if any.
    pub fn heat(&self) -> Option<&ByFace<'_, ChannelHeat<'_>>> {
        self.heat.as_ref()
    }

    /// The terms, for the interface assembly.
    pub fn list(&self) -> Vec<&dyn InterfaceTerm> {
        let mut terms: Vec<&dyn InterfaceTerm> =
            vec![&self.cohesive, &FluidOnLips, &self.storage, &self.flow];
        if let Some(v) = &self.viscous {
            terms.push(v);
        }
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
    /// The crack model of a case with `[fracture]` whose `[[material]]`s are `bulk` (in case
    /// order), cell `c` of `mesh` of material `material_of_cell[c]`, on a mesh whose shortest
    /// edge is `h_min` (m).
    pub fn new(
        case: &Case,
        mesh: &Mesh,
        (bulk, material_of_cell): (&[Bulk<'_>], Vec<usize>),
        h_min: f64,
    ) -> Result<Option<CrackModel>, Fatal> {
        let Some(f) = &case.fracture else {
            return Ok(None);
        };
        let intact = |i: &Interface| i.start == crate::config::InterfaceStart::Intact;
        let specs = std::iter::once((LawSpec::of_fracture(f), false))
            .chain((case.interfaces.iter()).map(|i| (LawSpec::of_interface(i), intact(i))));
        let (mut materials, mut bonded) = (Vec::new(), Vec::new());
        for (spec, starts_bonded) in specs {
            for &b in bulk {
                materials.push(FaceMaterial::new(case, &spec, b, h_min)?);
                bonded.push(starts_bonded);
            }
        }
        let interfaces: Vec<(BTreeSet<Vec<usize>>, f64)> = case
            .interfaces
            .iter()
            .map(|i| {
                let group = [(i.group.clone(), i.loc.clone())];
                (facet_keys(mesh, &group).collect(), i.law.tensile_strength)
            })
            .collect();
        // an interface is a place cracks may run along, whatever `paths` says
        let paths = (!f.paths.is_empty()).then(|| {
            let mut p: BTreeSet<Vec<usize>> = facet_keys(mesh, &f.paths).collect();
            for (facets, _) in &interfaces {
                p.extend(facets.iter().cloned());
            }
            p
        });
        let note = process_zone_note(case, f, mesh, (&materials, bulk));
        let mut nucleation: Vec<NucleationSite> = Vec::new();
        let mut seen = BTreeSet::new();
        for group @ (name, loc) in &f.nucleation {
            let keys: Vec<Vec<usize>> = facet_keys(mesh, std::slice::from_ref(group)).collect();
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
        Ok(Some(CrackModel {
            min_aperture: materials[0].min_aperture,
            materials,
            bonded,
            material_of_cell,
            note,
            strength: f.tensile_strength,
            interfaces,
            leakoff: f.leakoff_coefficient,
            paths,
            nucleation,
            max_resolves: f.max_resolves,
        }))
    }

    /// The `[[interface]]` group (case order) of the facet with the sorted parent vertices
    /// `key`, if any (the first that holds it).
    pub fn interface_of(&self, key: &[usize]) -> Option<usize> {
        self.interfaces.iter().position(|(f, _)| f.contains(key))
    }

    /// The tensile strength (Pa) that splits the facet with the parent vertices `vertices`:
    /// its interface group's, else `[fracture]`'s.
    pub fn strength_of(&self, vertices: &[usize]) -> f64 {
        let mut key = vertices.to_vec();
        key.sort_unstable();
        self.interface_of(&key)
            .map_or(self.strength, |g| self.interfaces[g].1)
    }

    /// The face material index of each interface element of `mesh` (see
    /// [`CrackModel::materials`]): its '+' cell's material with its interface group's law, or
    /// `[fracture]`'s.
    pub fn face_materials(&self, mesh: &Mesh) -> Vec<usize> {
        let n_bulk = self.materials.len() / (1 + self.interfaces.len());
        let n_vertices = mesh.facets.kind.n_vertices();
        (0..mesh.crack_faces().len())
            .map(|f| {
                let bulk = self.material_of_cell[mesh.crack_faces()[f].cells[0]];
                if self.interfaces.is_empty() {
                    return bulk;
                }
                let mut key: Vec<usize> = mesh
                    .lip_nodes(f, 0)
                    .take(n_vertices)
                    .map(|n| mesh.parent(n))
                    .collect();
                key.sort_unstable();
                self.interface_of(&key)
                    .map_or(bulk, |g| (1 + g) * n_bulk + bulk)
            })
            .collect()
    }

    /// The cohesive law of each material, as [`CrackState`](super::CrackState) takes them.
    pub fn laws(&self) -> Vec<&dyn Law> {
        self.materials.iter().map(|m| &m.law as &dyn Law).collect()
    }

    /// The terms at the station `t` (s) with the cohesive history of the last accepted station,
    /// the time each crack face was split, `exposed` (s, by face), and the material of each
    /// face, `material` ([`CrackModel::face_materials`]).
    pub fn terms<'a>(
        &'a self,
        t: f64,
        history: &'a [CohesiveHistory],
        (exposed, material): (&'a [f64], &'a [usize]),
    ) -> CrackTerms<'a> {
        let flows: Vec<ChannelFlow<'a>> = self
            .materials
            .iter()
            .map(|m| ChannelFlow {
                viscosity: m.viscosity,
                min_aperture: m.min_aperture,
                fluid: m.fluid.as_ref(),
            })
            .collect();
        let heat = self.materials[0].heat.is_some().then(|| {
            let heat = self.materials.iter().zip(&flows).map(|(m, &flow)| {
                let (rc, aw) = m.heat.expect("every material has heat or none");
                ChannelHeat {
                    fluid_heat_capacity: rc,
                    fluid_expansion: aw,
                    flow,
                }
            });
            ByFace {
                terms: heat.collect(),
                material,
            }
        });
        CrackTerms {
            leakoff: self.leakoff_term(t, exposed),
            cohesive: ByFace {
                terms: (self.materials.iter())
                    .map(|m| CohesiveTraction::new(&m.law, history))
                    .collect(),
                material,
            },
            viscous: self
                .materials
                .iter()
                .any(|m| m.damping > 0.0)
                .then(|| ByFace {
                    terms: (self.materials.iter())
                        .map(|m| CohesiveViscosity { eta: m.damping })
                        .collect(),
                    material,
                }),
            storage: ByFace {
                terms: (self.materials.iter())
                    .map(|m| ChannelStorage {
                        fluid_modulus: m.fluid_modulus,
                    })
                    .collect(),
                material,
            },
            flow: ByFace {
                terms: flows,
                material,
            },
            heat,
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

/// The facets of the mesh groups `groups`, each as its sorted parent vertices.
fn facet_keys<'m>(
    mesh: &'m Mesh,
    groups: &'m [(String, Loc)],
) -> impl Iterator<Item = Vec<usize>> + 'm {
    groups.iter().flat_map(move |(name, _)| {
        let group = mesh
            .group(name)
            .expect("groups were checked against the mesh");
        group.entities.iter().map(move |&facet| {
            let mut key: Vec<usize> = mesh
                .facets
                .vertices(facet)
                .iter()
                .map(|&v| mesh.parent(v))
                .collect();
            key.sort_unstable();
            key
        })
    })
}

/// How the cohesive process zone l_cz = E' G_f/sigma_t^2 (the smallest of the materials'
/// E' = E/(1 - nu^2)) compares with the longest facet the crack runs along (its path, or its
/// start), when it spans fewer than 3 of them: the ratio and what it implies, for the log.
fn process_zone_note(
    case: &Case,
    f: &Fracture,
    mesh: &Mesh,
    (materials, bulk): (&[FaceMaterial], &[Bulk<'_>]),
) -> Option<String> {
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
    let l_cz = materials
        .iter()
        .zip(bulk)
        .map(|(m, b)| {
            let (e, nu) = (b.poro.drained().young(), b.poro.drained().poisson());
            m.law.process_zone_length(e / (1.0 - nu * nu))
        })
        .fold(f64::INFINITY, f64::min);
    (longest > 0.0 && l_cz < 3.0 * longest).then(|| {
        format!(
            "{}: the cohesive process zone E' G_f/sigma_t^2 = {l_cz:.3e} m spans {:.2} of the longest elements ({longest:.3e} m) along the crack path. The tip's toughness K_Ic = sqrt(E' G_f) is then resolved only on average over an element: a viscosity-dominated crack (KGD M vertex) does not depend on it, a toughness-dominated one needs the zone over about 3 elements (about 30 for mesh-independent results)",
            case.path.display(),
            l_cz / longest
        )
    })
}

/// Checks that a point `x` (m) of a case with cracks that `what` names (a source point, the
/// mouth) is a vertex on a crack or a crack path, `why` it must be: an input error at `loc`
/// otherwise, naming the nearest such vertex.
pub fn check_on_crack(
    case: &Case,
    mesh: &Mesh,
    (loc, x): (&Loc, &[f64; 3]),
    (what, why): (&str, &str),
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
                    "{what} ({}, {}) is not on a crack or crack path: {why} and must sit on a vertex of a [fracture] cracks or paths group (the nearest is ({}, {}), {:.3e} m away)",
                    x[0], x[1], y[0], y[1], dist(n)
                ),
            )))
        }
        None => Err(Fatal::input(case.error_at(
            loc,
            format!("{what}: {why}: give [fracture] cracks or paths groups for it to sit on"),
        ))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use porofrac_physics::assembly::{InterfacePoint, InterfaceResidual, InterfaceState, TimeStep};

    /// A face material with the contact penalty `k_n` (Pa/m), the fluid K_w (Pa), mu_w (Pa s)
    /// and the viscous regularization eta (Pa s/m).
    fn face(k_n: f64, fluid_modulus: f64, viscosity: f64, damping: f64) -> FaceMaterial {
        FaceMaterial {
            damping,
            law: super::super::test_law(k_n, 0.0),
            min_aperture: 1e-7,
            fluid_modulus,
            viscosity,
            fluid: None,
            heat: None,
        }
    }

    /// The residual of every crack term at a point of `face` whose opening goes from `w_n` to
    /// `w` (m) and pressure from 0 to `p` (Pa), with dp/ds = -1e5 Pa/m, in a step of 1 s.
    fn residual(
        terms: &CrackTerms<'_>,
        face: usize,
        (w_n, w): (f64, f64),
        p: f64,
    ) -> InterfaceResidual {
        let state = |w, p| InterfaceState {
            jump: [w, 0.0, 0.0],
            pressure: p,
            grad_p: [-1e5, 0.0],
            temperature: 0.0,
            grad_t: [0.0; 2],
        };
        let point = InterfacePoint {
            face,
            q: 0,
            n_points: 1,
            x: [0.0; 3],
            jxw: 1.0,
            frame: [[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0; 3]],
            now: state(w, p),
            previous: Some((state(w_n, 0.0), TimeStep::new(1.0, 1.0).unwrap())),
        };
        let mut r = InterfaceResidual::default();
        for term in terms.list() {
            term.residual(&point, &mut r);
        }
        r
    }

    /// Requirement (cracks between materials): each face takes the contact penalty, the
    /// channel fluid and the viscous regularization of its own material. Two faces, of materials
    /// 1 and 0 (the second stiffer, with a stiffer and more viscous fluid and a viscous
    /// regularization where the first has none), compared with the hand computation of each
    /// term.
    #[test]
    fn each_face_takes_the_penalty_and_the_fluid_of_its_material() {
        let materials = [(1e13, 2e9, 1e-3, 0.0), (4e13, 8e9, 5e-3, 3e11)];
        let model = CrackModel {
            materials: materials
                .iter()
                .map(|&(k, kw, mu, eta)| face(k, kw, mu, eta))
                .collect(),
            bonded: vec![false; 2],
            material_of_cell: vec![],
            strength: 1e6,
            interfaces: vec![],
            min_aperture: 1e-7,
            leakoff: 0.0,
            paths: None,
            nucleation: vec![],
            max_resolves: 100,
            note: None,
        };
        let (material, exposed) = ([1, 0], [0.0; 2]);
        let fresh = model.materials[0].law.fresh_history();
        let history = [fresh; 2];
        let terms = model.terms(1.0, &history, (&exposed, &material));
        for (f, &m) in material.iter().enumerate() {
            let (k_n, k_w, mu, eta) = materials[m];
            // Closed (w = -1e-9 m, p = 0): the contact traction k_n w and the viscous
            // eta (w - w_n)/dt.
            let closed = residual(&terms, f, (0.0, -1e-9), 0.0);
            let t_n = (k_n + eta) * -1e-9;
            assert!(
                (closed.traction[0] - t_n).abs() <= 1e-12 * t_n.abs(),
                "{closed:?}"
            );
            // Open past d_c = 2e-4 m (no cohesion) at p = 1 MPa: the storage
            // (w - w_n)/dt + w/K_w (p - p_n)/dt, the cubic-law flux w^3/(12 mu) dp/ds and the
            // lip pressure -p with the viscous eta (w - w_n)/dt.
            let (w_n, w, p) = (1e-3, 1.5e-3, 1e6);
            let open = residual(&terms, f, (w_n, w), p);
            let f0 = (w - w_n) + w / k_w * p;
            let f1 = w.powi(3) / (12.0 * mu) * -1e5;
            let t_n = eta * (w - w_n) - p;
            for (got, hand) in [(open.f0, f0), (open.f1[0], f1), (open.traction[0], t_n)] {
                assert!(
                    (got - hand).abs() <= 1e-12 * hand.abs(),
                    "face {f}: {got} vs {hand}"
                );
            }
        }
    }
}
