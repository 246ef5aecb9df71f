//! The case file (`case.toml`) schema, its validation, and the resolved [`Case`] the app runs.
//!
//! ```toml
//! [case]                     # optional
//! name = "lame-2d"           # default: the case file's folder name
//! description = "..."
//! [mesh]
//! file = "annulus.geo"       # .geo (meshed by gmsh at run time) or .msh (4.1), relative to this file
//! order = 2                  # element order for .geo meshing, 1 or 2 (default 2); model biot
//!                            # needs order-2 elements (Taylor-Hood P2/P1), from a .geo or a .msh
//! size_factor = 1.0          # gmsh -clscale, > 0 (default 1)
//! [mesh.parameters]          # optional: gmsh -setnumber name value
//! h = 0.1
//! [physics]
//! model = "elasticity"       # "elasticity" (one static solve) or "biot" (u-p, stepped in time)
//! plane = "strain"           # 2D only: "strain" (the default and, for now, the only choice)
//! gravity = [0.0, -9.81]     # optional, m/s^2
//! heat = true                # model biot: the temperature T with its energy balance, the thermal
//!                            # strain and pressurization (default false)
//! supg = true                # heat: SUPG stabilisation of heat advected by the Darcy flux
//!                            # (default true)
//! [[material]]
//! group = "solid"            # physical group of the region ("*" or omitted: all cells)
//! youngs_modulus = "24 GPa"  # E, Pa; or shear_modulus = "10 GPa" (G, Pa; E = 2 G (1 + nu))
//! poisson_ratio = 0.2        # drained under biot
//! density = "2400 kg/m^3"    # optional, default 0 (biot: (1 - n) rho_s + n rho_w)
//! # model = "biot" only, and required there but for the densities:
//! biot_coefficient = 0.8     # b, porosity < b <= 1; or solid_bulk_modulus = "36 GPa" (K_s, Pa;
//!                            # b = 1 - K/K_s with K = E/(3 (1 - 2 nu)) the drained bulk modulus)
//! fluid_bulk_modulus = "2.2 GPa"  # K_w, Pa, > 0
//! porosity = 0.2             # n, 0 < n < 1
//! permeability = "0.018 mD"  # m^2, > 0: one value or one per mesh dimension (tensor diagonal)
//! fluid_viscosity = "1 mPa s"     # mu_w, Pa s, > 0
//! solid_density = "2650 kg/m^3"   # rho_s, kg/m^3, default 0
//! fluid_density = "1000 kg/m^3"   # rho_w, kg/m^3, default 0
//! # heat = true only, and required there but for the expansions:
//! thermal_conductivity = "2 W/(m K)"  # lambda of the saturated rock, W/(m K), > 0: one value or
//!                            # one per mesh dimension (tensor diagonal)
//! solid_specific_heat = "800 J/(kg K)"    # c_s, >= 0
//! fluid_specific_heat = "4186 J/(kg K)"   # c_w, >= 0; (1 - n) rho_s c_s + n rho_w c_w > 0
//! solid_thermal_expansion = "3e-5 1/K"    # alpha_s, volumetric, 1/K (default 0)
//! fluid_thermal_expansion = "2.1e-4 1/K"  # alpha_w, volumetric, 1/K (default 0)
//! fluid_table = { temperature = ["20 degC", "60 degC", "120 degC"],
//!                 viscosity = ["1.002 mPa s", "0.467 mPa s", "0.232 mPa s"],
//!                 density = ["998 kg/m^3", "983 kg/m^3", "943 kg/m^3"] }
//!                            # optional: mu_w(T) and/or rho_w(T), piecewise linear, constant
//!                            # beyond the ends (temperatures increasing, values > 0, at least
//!                            # two points), in place of fluid_viscosity / fluid_density (whose
//!                            # values become the tables' at the initial temperature). mu_w(T)
//!                            # scales the rock's and the crack channel's mobility, rho_w(T)
//!                            # the buoyancy rho_w g of the Darcy flux (Boussinesq)
//! [[bc]]
//! group = "x0"
//! type = "displacement"      # ux, uy, uz (m), at least one
//! ux = 0.0
//! [[bc]]
//! group = "inner"
//! type = "pressure"          # value: normal pressure pushing into the body, Pa
//! value = "10 MPa"
//! [[bc]]                     # a reservoir's water instead of value (pressure, pore_pressure):
//! group = "upstream"         #   rho_w |g| max(h - z, 0), z the elevation against [physics]
//! type = "pressure"          #   gravity (needed), h = level times the function (e.g. a table)
//! hydrostatic = { level = "80 m", density = "1000 kg/m^3" }  # density default 1000 kg/m^3
//! [[bc]]
//! group = "top"
//! type = "traction"          # value: traction vector, Pa
//! value = ["0 Pa", "-1 MPa"]
//! function = { type = "ramp", start = "0 s", end = "1 h" }  # any [[bc]]: a factor on the value
//! #   { type = "constant" } (default); ramp: 0 before start (default 0), linear to 1 at end;
//! #   { type = "step", at = "0 s" }: 0 for t < at, 1 from at (default 0) on;
//! #   { type = "table", points = [[0, 0], ["1 h", 1.0]] }: [time, value], times increasing,
//! #   linear between, constant beyond the ends. Other than constant: model biot only.
//! [[bc]]                     # model biot only:
//! group = "top"
//! type = "pore_pressure"     # value: pore pressure, Pa
//! value = 0.0
//! [[bc]]
//! group = "left"
//! type = "fluid_flux"        # value: outward normal Darcy flux, m/s
//! value = "1e-7 m/s"
//! [[bc]]                     # heat only:
//! group = "top"
//! type = "temperature"       # value: temperature, K or degC; a function f blends from the
//! value = "80 degC"          # initial temperature: T = T0 + f(t) (value - T0). Any group.
//! [[bc]]
//! group = "left"
//! type = "heat_flux"         # value: outward normal heat flux, W/m^2 (< 0 heats)
//! value = "-50 W/m^2"
//! [[bc]]
//! group = "right"
//! type = "convection"        # value: film coefficient h, W/(m^2 K), > 0 (a function multiplies
//! value = "25 W/(m^2 K)"     # it): outward flux h (T - T_inf)
//! ambient_temperature = "10 degC"  # T_inf, required
//! [[heat_source]]            # heat only: heat production
//! point = [0.0, 0.0]         # m; or group = "heater" (the power is the total over the group)
//! power = "100 W"            # W (in 2D per unit thickness, W/m); < 0 extracts
//! function = { type = "step", at = 0 }  # optional, as for [[bc]]
//! [[source]]                 # model biot: fluid injection
//! point = [0.0, 0.0]         # m; or group = "well" (the rate is the total over the group)
//! rate = "1e-4 m^3/s"        # < 0 extracts; in 2D per unit thickness (m^3/s per m out of plane)
//! function = { type = "step", at = 0 }  # optional, as for [[bc]]
//! temperature = "20 degC"    # heat only: the injected fluid's temperature (default: the rock's
//!                            # where it enters); it brings rho_w c_w Q (T_in - T) (W)
//! [initial]                  # model biot, optional
//! pore_pressure = "1 MPa"    # p0, Pa (default 0)
//! pore_pressure_gradient = "10 kPa/m"  # Pa/m along -y (default 0): p = p0 + gradient (y_ref - y)
//! y_ref = "0 m"              # m (default 0): depth d = y_ref - y, in 2D and 3D alike (y is up)
//! stress = ["-20 MPa", "-30 MPa", "-25 MPa"]  # total, Pa, tension positive: [sxx, syy, szz] or
//!                            # [sxx, syy, szz, sxy, syz, sxz] (default 0), at depth 0
//! stress_gradient = ["-12 kPa/m", "-24 kPa/m", "-12 kPa/m"]  # Pa/m, same layout (default 0):
//!                            # sigma0 = stress + stress_gradient (y_ref - y); the gradients need
//!                            # [physics] gravity along -y, if gravity is given
//! temperature = "120 degC"   # heat: uniform initial and stress-free temperature, required
//! equilibrium = "gravity"    # "given" (default: the state above, u = 0) or "gravity": first a
//!                            # drained static stage under self-weight and the t = 0 loads (p and
//!                            # T held, no crack growth; needs [physics] gravity); the transient
//!                            # starts from its stress, displacements are reported relative to it
//! [fracture]                 # optional: cohesive cracks (interface elements on facets), 2D
//!                            # meshes only for now
//! cracks = ["notch"]         # facet groups split at the start (default none)
//! paths = ["path"]           # facet groups cracks may grow along (default: every interior facet)
//! nucleation = ["weak"]      # facet groups where a crack nucleates away from the others when the
//!                            # normal effective stress across a facet reaches sigma_t (default none)
//! tensile_strength = "2 MPa" # sigma_t, Pa, > 0: the Rankine criterion and the cohesive peak
//! fracture_energy = "10 J/m^2"  # G_f, J/m^2, > 0: critical opening d_c = 2 G_f / sigma_t
//! shear_fracture_energy = "50 J/m^2"  # G_II, J/m^2, > 0 (default G_f): the work of a separation
//!                            # in pure shear; G_f + (G_II - G_f) m at the mixity m = beta^2 s^2/d^2
//! mixed_mode_weight = 1.0    # beta, >= 0 (default 1): shear strength beta sigma_t
//! contact_stiffness = "1e14 Pa/m"  # closed lips, Pa/m, > 0 (default 100 E / h_min)
//! friction = 0.6             # Coulomb coefficient of closed lips, >= 0 (default 0.6)
//! lip_pressure = "1 MPa"     # model elasticity: a uniform pressure on the lips, Pa
//! leakoff_coefficient = "1e-5 m/s^(1/2)"  # model biot: Carter C_L, >= 0 (default 0)
//! residual_aperture = "10 um"  # model biot: hydraulic aperture floor w_r of the crack channel,
//!                            # m, in (0, d_c) (default 1e-3 d_c): conductivity max(w, w_r)^3/(12 mu_w)
//! viscous_regularization = "1 min"  # model biot: zeta, s, >= 0 (default 0): a traction
//!                            # zeta (sigma_t/d_c) d(delta)/dt resisting the jump's rate (Gao and
//!                            # Bower 2004), so that short steps converge where the softening would
//!                            # snap a point open; keep zeta small against the loading's time scale
//! max_resolves = 100         # model biot: the most split-and-re-solve rounds in one time station,
//!                            # integer >= 1 (default 100); a station still violating the
//!                            # criterion after them goes on, with a warning
//! [[interface]]              # model biot, with [fracture]: a facet group with a law of its own
//!                            # (a dam-foundation joint, a natural fracture); one table per group
//! group = "joint"            # a group of interior facets; cracks may run along it even where
//!                            # [fracture] paths does not list it
//! state = "intact"           # "intact" (default): interface elements from the start, bonded
//!                            # (the law's stiff first branch, then softening past the strength);
//!                            # "open": from the start, separated (no tension); "weak": split only
//!                            # when the growth criterion reaches its strength (a weak plane)
//! tensile_strength = "1.3 MPa"  # sigma_t on these facets, Pa (default [fracture]'s): the
//!                            # criterion's threshold and the cohesive peak
//! fracture_energy = "150 J/m^2"  # G_f, J/m^2 (default [fracture]'s)
//! shear_fracture_energy = "1500 J/m^2"  # G_II, J/m^2 (default [fracture]'s if given, else this
//!                            # table's G_f)
//! mixed_mode_weight = 1.0    # beta (default [fracture]'s): shear strength beta sigma_t
//! friction = 0.6             # Coulomb coefficient of the closed state (default [fracture]'s)
//! cohesion = "0.5 MPa"       # cohesion of the closed state, Pa, >= 0 (default 0), lost with damage
//! residual_aperture = "10 um"  # w_r, m (default 1e-3 d_c of this law)
//! viscous_regularization = "1 min"  # zeta, s (default [fracture]'s)
//! [time]                     # required for model biot, an error for elasticity
//! t_end = "2 h"              # s, > 0
//! dt = "1 min"               # s, > 0
//! theta = 1.0                # 0.5 <= theta <= 1 (default 1, backward Euler)
//! output_every = 10          # write every N steps, N >= 1 (default 1 unless only output_times)
//! output_times = ["1 h", "2 h"]  # also write at these times, in (0, t_end], increasing
//! adapt = true               # adaptive steps (default false): dt is the first step, then a PI
//!                            # controller on the local error (each dt and why: history.csv)
//! tolerance = 1e-3           # adapt: local error per step relative to each field's range
//! dt_min = "1 ms"            # adapt: smallest step (default 1e-6 dt); below it the run stops
//! dt_max = "10 min"          # adapt: largest step (default t_end / 10)
//! growth = 2.0               # adapt: largest growth of the step, > 1 (default 2)
//! cut = 0.5                  # adapt: factor on the step after a failed solve, in (0, 1)
//! newton_target = 10         # adapt: more Newton iterations in a step shrink the next one
//!                            # by target / iterations (default 10)
//! [[probe]]                  # optional, any model: a history.csv column
//! name = "p_centre"          # unique; letters, digits, '_', '-'
//! field = "pressure"         # "pressure" (biot only), "temperature" (heat only),
//!                            # "displacement_x", "displacement_y",
//!                            # "displacement_z", or "reaction_x", "reaction_y", "reaction_z"
//! point = [0.5, 0.5]         # m: the value there; or group = "top" with kind = "average" (the
//!                            # average over the group's facets or cells; "average" is the default)
//! # A reaction probe takes group = "bottom" (a facet group), no point and no kind: the total
//! # force, N (N/m per unit thickness in 2D), that the constraints on the group's nodes exert on
//! # the body along the axis; it balances the loads (a column of width w under a downward load q
//! # on top, fixed at its base, has reaction_y = +q w at the base).
//! [solver]
//! preset = "gamg"            # "gamg" (elasticity default), "direct", "fieldsplit" (biot default)
//! max_cuts = 8               # model biot, fixed steps: how many times a step whose Newton solve
//!                            # failed may be halved (each accepted sub-step doubles it back)
//!                            # before the run stops with exit code 3; integer >= 0 (default 8;
//!                            # 0: the first failure stops). With adapt = true: [time] cut, dt_min
//! relaxation_steps = 200     # model biot with [fracture]: the most pseudo-time steps of the
//!                            # station relaxation, the last resort after Newton failed with
//!                            # every line search; integer >= 1 (default 200)
//! [solver.petsc]             # PETSc options without the leading dash
//! ksp_rtol = 1e-10
//! [output]
//! dir = "out"                # default: out/<case name> in the current directory
//! checkpoint_every = 20      # write <out>/checkpoint.h5 every 20 steps, or "30 min" of wall-clock
//!                            # time (biot; `porofrac run case.toml --restart out/checkpoint.h5`)
//! [exact]                    # optional reference solution
//! kind = "lame"
//! inner_radius = "1 m"
//! outer_radius = "2 m"
//! inner_pressure = "10 MPa"
//! outer_pressure = 0.0
//! ```
//!
//! Quantities are SI numbers or strings with a unit (see [`crate::units`]). Unknown keys are errors.
//! Every error is an [`InputError`]: one line naming the file, line, column, key and what was expected.

pub mod units;

mod bc;
mod checks;
mod doc;
mod exact;
mod fracture;
mod function;
mod heat;
mod initial;
mod interface;
mod material;
mod mesh;
mod output;
mod physics;
mod probe;
mod solver;
mod source;
mod time;

pub use bc::{
    elevation, Bc, BcKind, BoundaryPressure, FluidBc, FluidBcKind, Hydrostatic, ThermalBc,
};
pub use doc::{InputError, Loc};
pub use exact::{Exact, LameExact, SelfWeightExact, SneddonExact};
pub use fracture::Fracture;
pub use function::TimeFunction;
pub use heat::{FluidTables, HeatSource, ThermalBcKind, ThermalMaterial};
pub use initial::{Equilibrium, Initial};
pub use interface::{CohesiveProperties, Interface, InterfaceStart};
pub use material::{Material, PoroMaterial};
pub use mesh::{Mesh, MeshFormat};
pub use output::{CheckpointEvery, Output};
pub use physics::{Model, Physics, Plane};
pub use probe::{Probe, ProbeAt, ProbeField};
pub use solver::{PetscOption, Preset, Solver};
pub use source::{Source, SourceAt};
pub use time::Time;

use bc::RawBc;
use doc::{walk, Doc};
use exact::RawExact;
use initial::RawInitial;
use material::RawMaterial;
use mesh::RawMesh;
use output::RawOutput;
use physics::RawPhysics;
use probe::RawProbe;
use serde::Deserialize;
use solver::RawSolver;
use source::RawSource;
use std::path::{Path, PathBuf};
use time::RawTime;
use toml::Spanned;

/// A validated case: SI values, absolute-or-relative-to-cwd paths, and locations for later messages.
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    /// The case file, as given on the command line.
    pub path: PathBuf,
    /// The folder of the case file (relative paths in the file are relative to it).
    pub dir: PathBuf,
    /// `[case] name`, default the case folder's name. Names the output files.
    pub name: String,
    /// `[case] description`.
    pub description: Option<String>,
    pub mesh: Mesh,
    pub physics: Physics,
    /// `[[material]]` in file order (at least one).
    pub materials: Vec<Material>,
    /// `[[bc]]` on the displacement (displacement, pressure, traction), in file order.
    pub bcs: Vec<Bc>,
    /// `[[bc]]` on the pore pressure (pore_pressure, fluid_flux; model biot), in file order.
    pub fluid_bcs: Vec<FluidBc>,
    /// `[[bc]]` on the temperature (`[physics] heat = true`).
    pub thermal_bcs: Vec<ThermalBc>,
    /// `[[heat_source]]` (`[physics] heat = true`).
    pub heat_sources: Vec<HeatSource>,
    /// `[[source]]` in file order (model biot).
    pub sources: Vec<Source>,
    /// `[initial]` (model biot); zero pore pressure and stress when absent.
    pub initial: Initial,
    /// `[time]`: required for model biot, `None` for elasticity.
    pub time: Option<Time>,
    /// `[[probe]]` in file order (history.csv columns).
    pub probes: Vec<Probe>,
    pub solver: Solver,
    pub output: Output,
    /// `[exact]`, the reference solution, if the case declares one.
    pub exact: Option<Exact>,
    /// `[fracture]`: cracks and the cohesive law, if the case has any.
    pub fracture: Option<Fracture>,
    /// `[[interface]]` in file order: facet groups with their own cohesive law (model biot,
    /// with `[fracture]`).
    pub interfaces: Vec<Interface>,
}

impl Case {
    /// Reads and validates a case file.
    pub fn load(path: &Path) -> Result<Case, InputError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| InputError::new(path, format!("cannot read the case file: {e}")))?;
        Case::parse(&text, path)
    }

    /// Validates case text as if read from `path` (which names it in messages and anchors
    /// relative paths; the mesh file must exist).
    pub fn parse(text: &str, path: &Path) -> Result<Case, InputError> {
        let (table, errors) = toml::de::DeTable::parse_recoverable(text);
        let mut index = Vec::new();
        walk(text, table.get_ref(), "", "", &mut index);
        let src = Doc { path, text, index };
        if let Some(e) = errors.into_iter().next() {
            return Err(src.toml_error(&e, true));
        }
        let raw: RawCase = toml::from_str(text).map_err(|e| src.toml_error(&e, false))?;
        src.resolve(raw)
    }

    /// An error at a recorded location in this case file.
    pub fn error_at(&self, loc: &Loc, message: impl Into<String>) -> InputError {
        InputError::at(&self.path, loc, message)
    }

    /// `[solver.petsc]` as (`-name`, value) pairs (with the dash); `None` for flags.
    pub fn petsc_options(&self) -> Vec<(String, Option<String>)> {
        self.solver.petsc_options()
    }

    /// The output folder: `--out` if given, else `[output] dir`, else `out/<name>` (cwd-relative).
    pub fn output_dir(&self, cli_out: Option<&Path>) -> PathBuf {
        match (cli_out, &self.output.dir) {
            (Some(d), _) => d.to_path_buf(),
            (None, Some(d)) => d.clone(),
            (None, None) => Path::new("out").join(&self.name),
        }
    }
}

/// The whole file.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCase {
    /// `[case]`, optional.
    case: Option<RawMeta>,
    /// `[mesh]`, required.
    mesh: RawMesh,
    /// `[physics]`, required.
    physics: RawPhysics,
    /// `[[material]]`, at least one.
    #[serde(default)]
    material: Vec<Spanned<RawMaterial>>,
    /// `[[bc]]`.
    #[serde(default)]
    bc: Vec<Spanned<RawBc>>,
    /// `[[source]]` (model biot).
    #[serde(default)]
    source: Vec<Spanned<RawSource>>,
    /// `[[heat_source]]` (heat).
    #[serde(default)]
    heat_source: Vec<Spanned<heat::RawHeatSource>>,
    /// `[initial]` (model biot), optional.
    initial: Option<Spanned<RawInitial>>,
    /// `[time]`: required for model biot, an error for elasticity.
    time: Option<Spanned<RawTime>>,
    /// `[[probe]]`.
    #[serde(default)]
    probe: Vec<Spanned<RawProbe>>,
    /// `[solver]`, optional.
    solver: Option<RawSolver>,
    /// `[output]`, optional.
    output: Option<RawOutput>,
    /// `[exact]`, optional.
    exact: Option<Spanned<RawExact>>,
    /// `[fracture]`, optional.
    fracture: Option<Spanned<fracture::RawFracture>>,
    /// `[[interface]]` (model biot, with `[fracture]`).
    #[serde(default)]
    interface: Vec<Spanned<interface::RawInterface>>,
}

/// `[case]`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMeta {
    /// Case name (letters, digits, `-`, `_`, `.`); names the output files. Default: the folder name.
    name: Option<Spanned<String>>,
    /// Free text.
    description: Option<String>,
}

impl Doc<'_> {
    fn resolve(&self, raw: RawCase) -> Result<Case, InputError> {
        let dir = match self.path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let (name, description) = self.meta(raw.case, &dir)?;
        let mesh = self.mesh(raw.mesh, &dir)?;
        let physics = self.physics(raw.physics)?;
        let model = physics.model;
        let heat = physics.heat;
        // The initial temperature T0 with heat (fluid tables are evaluated there); the rest of
        // [initial] is resolved below, after the tables before it in the file.
        let t0 = match (&raw.initial, heat) {
            (Some(i), true) => i
                .get_ref()
                .temperature
                .as_ref()
                .map(|q| self.quantity(q, units::TEMPERATURE, "[initial] temperature")),
            _ => None,
        }
        .transpose()?;
        let materials = self.materials(raw.material, model, heat, t0)?;
        let (bcs, fluid_bcs, thermal_bcs) =
            self.bcs(raw.bc, model, heat, physics.gravity.as_deref())?;
        let sources = self.sources(raw.source, model, heat)?;
        let heat_sources = self.heat_sources(raw.heat_source, &physics)?;
        let initial = match raw.initial {
            Some(i) => self.initial(i, &physics)?,
            None => Initial::default(),
        };
        if heat && initial.temperature.is_none() {
            return Err(InputError::at(
                self.path,
                initial.loc.as_ref().unwrap_or(&physics.loc),
                "[initial] temperature is required with [physics] heat = true (the initial and \
                 stress-free temperature, e.g. temperature = \"20 degC\")",
            ));
        }
        let time = self.time(raw.time, &physics)?;
        let probes = self.probes(raw.probe, model, heat)?;
        let adaptive = time.as_ref().is_some_and(|t| t.adapt.is_some());
        let solver = self.solver(raw.solver, model, (adaptive, raw.fracture.is_some()))?;
        let output = self.output(raw.output, &dir, model)?;
        let exact = raw.exact.map(|e| self.exact(e)).transpose()?;
        let fracture = match raw.fracture {
            Some(f) => {
                let span = f.span();
                let f = self.fracture(f, model)?;
                if model == Model::Biot && f.lip_pressure.is_some() {
                    return Err(self.err(
                        &span,
                        "[fracture] lip_pressure",
                        "in model = \"biot\" the lips carry the pore pressure field: \
                         lip_pressure is for model = \"elasticity\"",
                    ));
                }
                if model != Model::Biot && f.leakoff_coefficient != 0.0 {
                    return Err(self.err(
                        &span,
                        "[fracture] leakoff_coefficient",
                        "leak-off needs a fluid: leakoff_coefficient is for model = \"biot\"",
                    ));
                }
                if model != Model::Biot && f.residual_aperture.is_some() {
                    return Err(self.err(
                        &span,
                        "[fracture] residual_aperture",
                        "the crack channel carries fluid only in model = \"biot\": residual_aperture is for model = \"biot\"",
                    ));
                }
                Some(f)
            }
            None => None,
        };
        if let (Some(i), true) = (raw.interface.first(), model != Model::Biot) {
            return Err(self.err(
                &i.span(),
                "[[interface]]",
                "interfaces grow and carry fluid under model = \"biot\" only",
            ));
        }
        let interfaces = self.interfaces(raw.interface, fracture.as_ref())?;
        Ok(Case {
            path: self.path.to_path_buf(),
            dir,
            name,
            description,
            mesh,
            physics,
            materials,
            bcs,
            fluid_bcs,
            thermal_bcs,
            heat_sources,
            sources,
            initial,
            time,
            probes,
            solver,
            output,
            exact,
            fracture,
            interfaces,
        })
    }

    fn meta(
        &self,
        meta: Option<RawMeta>,
        dir: &Path,
    ) -> Result<(String, Option<String>), InputError> {
        let (name, description) = match meta {
            Some(m) => (m.name, m.description),
            None => (None, None),
        };
        let name = match name {
            Some(n) => {
                let s = n.get_ref();
                if s.is_empty() || s.starts_with('.') || !s.chars().all(valid_name_char) {
                    return Err(self.err(
                        &n.span(),
                        "[case] name",
                        format!(
                            "expected a name of letters, digits, '-', '_' and '.' (it names the \
                             output files), got {}",
                            self.lit(&n.span())
                        ),
                    ));
                }
                s.clone()
            }
            None => default_name(self.path, dir),
        };
        Ok((name, description))
    }
}

/// The case folder's name, made safe for file names.
fn default_name(path: &Path, dir: &Path) -> String {
    let from = |p: &Path| p.file_name().and_then(|n| n.to_str()).map(str::to_string);
    let raw = from(dir)
        .or_else(|| dir.canonicalize().ok().as_deref().and_then(from))
        .or_else(|| {
            path.file_stem()
                .and_then(|s| s.to_str())
                .map(str::to_string)
        })
        .unwrap_or_else(|| "case".to_string());
    let name: String = raw
        .chars()
        .map(|c| if valid_name_char(c) { c } else { '_' })
        .collect();
    let name = name.trim_start_matches('.').to_string();
    if name.is_empty() {
        "case".to_string()
    } else {
        name
    }
}

fn valid_name_char(c: char) -> bool {
    c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.')
}

#[cfg(test)]
mod tests;
