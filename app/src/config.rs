//! The case file (`case.toml`) schema, its validation, and the resolved [`Case`] the app runs.
//!
//! ```toml
//! [case]                     # optional
//! name = "lame-2d"           # default: the case file's folder name
//! description = "..."
//! [mesh]
//! file = "annulus.geo"       # .geo (meshed by gmsh at run time) or .msh (4.1), relative to this file
//! order = 2                  # element order for .geo meshing, 1 or 2 (default 2)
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
//! [fracture]                 # optional: cohesive cracks (interface elements on facets)
//! cracks = ["notch"]         # facet groups split at the start (default none)
//! paths = ["path"]           # facet groups cracks may grow along (default: every interior facet)
//! nucleation = ["weak"]      # facet groups where a crack nucleates away from the others when the
//!                            # normal effective stress across a facet reaches sigma_t (default none)
//! tensile_strength = "2 MPa" # sigma_t, Pa, > 0: the Rankine criterion and the cohesive peak
//! fracture_energy = "10 J/m^2"  # G_f, J/m^2, > 0: critical opening d_c = 2 G_f / sigma_t
//! mixed_mode_weight = 1.0    # beta, >= 0 (default 1)
//! contact_stiffness = "1e14 Pa/m"  # closed lips, Pa/m, > 0 (default 100 E / h_min)
//! friction = 0.6             # Coulomb coefficient of closed lips, >= 0 (default 0.6)
//! lip_pressure = "1 MPa"     # model elasticity: a uniform pressure on the lips, Pa
//! leakoff_coefficient = "1e-5 m/s^(1/2)"  # model biot: Carter C_L, >= 0 (default 0)
//! residual_aperture = "10 um"  # model biot: hydraulic aperture floor w_r of the crack channel,
//!                            # m, in (0, d_c) (default 1e-3 d_c): conductivity max(w, w_r)^3/(12 mu_w)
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

use crate::units::{self, Dimension, Quantity};
use serde::de::{self, Deserializer, MapAccess, SeqAccess, Visitor};
use serde::Deserialize;
use std::collections::{BTreeMap, HashMap};
use std::fmt;
use std::ops::Range;
use std::path::{Path, PathBuf};
use toml::Spanned;

mod fracture;
mod heat;
pub use fracture::Fracture;
pub use heat::{FluidTables, HeatSource, ThermalBcKind, ThermalMaterial};
use porofrac_physics::materials::Table;

// ------------------------------------------------------------------------------------------------
// Errors and locations

/// Where a value sits in the case file, for messages raised after loading (e.g. by [`Case::check_groups`]).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Loc {
    /// 1-based line.
    pub line: usize,
    /// 1-based column (in characters).
    pub column: usize,
    /// The key as users read it: `[[material]] youngs_modulus`, `[mesh] file`.
    pub key: String,
}

/// A problem with the input. Renders as one line:
/// `cases/x/case.toml:12:18: [[material]] youngs_modulus: expected a positive pressure (Pa), got "-3 GPa"`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct InputError {
    /// The case file, as given.
    pub file: PathBuf,
    /// Line and column, when the problem has a place in the file.
    pub line: Option<usize>,
    pub column: Option<usize>,
    /// The key, e.g. `[mesh] file`.
    pub key: Option<String>,
    /// What was expected and what was found.
    pub message: String,
}

impl InputError {
    /// An error about the file as a whole.
    pub fn new(file: &Path, message: impl Into<String>) -> InputError {
        InputError {
            file: file.to_path_buf(),
            line: None,
            column: None,
            key: None,
            message: one_line(&message.into()),
        }
    }

    /// An error at a recorded location.
    pub fn at(file: &Path, loc: &Loc, message: impl Into<String>) -> InputError {
        InputError {
            file: file.to_path_buf(),
            line: Some(loc.line),
            column: Some(loc.column),
            key: Some(loc.key.clone()),
            message: one_line(&message.into()),
        }
    }
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file.display())?;
        if let Some(line) = self.line {
            write!(f, ":{line}")?;
            if let Some(col) = self.column {
                write!(f, ":{col}")?;
            }
        }
        if let Some(key) = &self.key {
            write!(f, ": {key}")?;
        }
        write!(f, ": {}", self.message)
    }
}

impl std::error::Error for InputError {}

fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

// ------------------------------------------------------------------------------------------------
// The resolved case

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
}

/// How the mesh file is read.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MeshFormat {
    /// A gmsh geometry, meshed at run time (`gmsh -<dim> -order <order> -clscale <size_factor>`).
    Geo,
    /// A gmsh mesh, format 4.1.
    Msh,
}

/// `[mesh]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Mesh {
    /// The mesh or geometry file, resolved against the case folder.
    pub file: PathBuf,
    pub format: MeshFormat,
    /// Element order for .geo meshing: 1 or 2.
    pub order: usize,
    /// gmsh -clscale (> 0).
    pub size_factor: f64,
    /// gmsh -setnumber name value, sorted by name.
    pub parameters: Vec<(String, f64)>,
    /// Location of `[mesh] file` (for "file not found", "gmsh failed").
    pub loc: Loc,
}

/// The model to solve.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Model {
    /// Linear isotropic elasticity: one static solve.
    Elasticity,
    /// Biot poroelasticity: displacement and pore pressure, stepped in time (`[time]`).
    Biot,
}

impl Model {
    /// The `model` string of the case file.
    pub fn as_str(&self) -> &'static str {
        match self {
            Model::Elasticity => "elasticity",
            Model::Biot => "biot",
        }
    }
}

/// The 2D idealisation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Plane {
    /// Plane strain: eps_zz = 0, sigma_zz = nu (sigma_xx + sigma_yy).
    Strain,
}

impl Plane {
    /// The `plane` string of the case file.
    pub fn as_str(&self) -> &'static str {
        match self {
            Plane::Strain => "strain",
        }
    }
}

/// `[physics]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Physics {
    pub model: Model,
    /// 2D only; `Strain` by default.
    pub plane: Plane,
    /// Location of `plane` when given explicitly.
    pub plane_loc: Option<Loc>,
    /// Gravity vector, m/s^2 (2 or 3 components), if given.
    pub gravity: Option<Vec<f64>>,
    pub gravity_loc: Option<Loc>,
    /// `heat = true` (model biot): the temperature T, its energy balance and couplings.
    pub heat: bool,
    /// `supg` (heat only, default true): the streamline-upwind stabilisation of advected heat.
    pub supg: bool,
    /// Location of `model`.
    pub loc: Loc,
}

/// `[[material]]`: linear isotropic elastic solid (drained constants under model biot), with the
/// pore and fluid properties of model biot.
#[derive(Debug, Clone, PartialEq)]
pub struct Material {
    /// Physical group of the cells; `None` means all cells (`"*"` or omitted).
    pub group: Option<String>,
    /// E, Pa (> 0): `youngs_modulus`, or 2 G (1 + nu) from `shear_modulus`.
    pub youngs_modulus: f64,
    /// nu (drained), -1 < nu < 0.5.
    pub poisson_ratio: f64,
    /// Bulk density rho, kg/m^3 (>= 0): `density` if given, else (1 - n) rho_s + n rho_w under
    /// model biot, else 0.
    pub density: f64,
    /// Pore and fluid properties: `Some` under model biot, `None` under elasticity.
    pub poro: Option<PoroMaterial>,
    /// Thermal properties: `Some` with `[physics] heat = true`.
    pub thermal: Option<ThermalMaterial>,
    /// Location of `group` (or of the `[[material]]` header when there is no group).
    pub loc: Loc,
}

impl Material {
    /// Drained bulk modulus K = E / (3 (1 - 2 nu)), Pa.
    pub fn bulk_modulus(&self) -> f64 {
        self.youngs_modulus / (3.0 * (1.0 - 2.0 * self.poisson_ratio))
    }

    /// Shear modulus G = E / (2 (1 + nu)), Pa.
    pub fn shear_modulus(&self) -> f64 {
        self.youngs_modulus / (2.0 * (1.0 + self.poisson_ratio))
    }

    /// Biot modulus M, Pa (model biot): 1/M = (b - n)/K_s + n/K_w with K_s = K/(1 - b).
    pub fn biot_modulus(&self) -> Option<f64> {
        let p = self.poro.as_ref()?;
        let (b, n) = (p.biot_coefficient, p.porosity);
        Some(1.0 / ((b - n) * (1.0 - b) / self.bulk_modulus() + n / p.fluid_bulk_modulus))
    }
}

/// The pore and fluid properties of a `[[material]]` under model biot.
#[derive(Debug, Clone, PartialEq)]
pub struct PoroMaterial {
    /// b, porosity < b <= 1: `biot_coefficient`, or 1 - K/K_s from `solid_bulk_modulus`.
    pub biot_coefficient: f64,
    /// K_w, Pa (> 0).
    pub fluid_bulk_modulus: f64,
    /// n, 0 < n < 1.
    pub porosity: f64,
    /// Intrinsic permeability, m^2, each > 0: the diagonal (k_xx, k_yy, k_zz) of the tensor. One
    /// value fills all three; entries the file does not give (k_zz of a 2D diagonal) repeat the
    /// first.
    pub permeability: [f64; 3],
    /// How many permeability values the file gives: 1 (isotropic) or one per mesh dimension.
    pub permeability_components: usize,
    /// mu_w, Pa s (> 0).
    pub fluid_viscosity: f64,
    /// rho_s, kg/m^3 (>= 0, default 0).
    pub solid_density: f64,
    /// rho_w, kg/m^3 (>= 0, default 0).
    pub fluid_density: f64,
    /// mu_w(T) and rho_w(T) (`fluid_table`, heat only); `fluid_viscosity` and `fluid_density`
    /// are then their values at the initial temperature.
    pub fluid_table: Option<FluidTables>,
    /// Location of `biot_coefficient` or `solid_bulk_modulus`, whichever is given.
    pub biot_loc: Loc,
    /// Location of `fluid_bulk_modulus`.
    pub fluid_bulk_modulus_loc: Loc,
    /// Location of `permeability`.
    pub permeability_loc: Loc,
}

/// What a boundary condition prescribes.
#[derive(Debug, Clone, PartialEq)]
pub enum BcKind {
    /// Prescribed displacement components ux, uy, uz in m (`None` = free).
    Displacement([Option<f64>; 3]),
    /// Normal pressure, Pa, pushing into the body (traction = -p n).
    Pressure(f64),
    /// Traction vector, Pa (2 or 3 components).
    Traction(Vec<f64>),
}

impl BcKind {
    /// The `type` string of the case file.
    pub fn type_name(&self) -> &'static str {
        match self {
            BcKind::Displacement(_) => "displacement",
            BcKind::Pressure(_) => "pressure",
            BcKind::Traction(_) => "traction",
        }
    }
}

/// What a boundary condition on the pore pressure prescribes (model biot).
#[derive(Debug, Clone, PartialEq)]
pub enum FluidBcKind {
    /// Pore pressure, Pa.
    PorePressure(f64),
    /// Outward normal Darcy flux q . n, m/s (> 0: fluid leaves the body).
    FluidFlux(f64),
}

impl FluidBcKind {
    /// The `type` string of the case file.
    pub fn type_name(&self) -> &'static str {
        match self {
            FluidBcKind::PorePressure(_) => "pore_pressure",
            FluidBcKind::FluidFlux(_) => "fluid_flux",
        }
    }
}

/// `[[bc]]`: `Bc` (= `Bc<BcKind>`) on the displacement, [`FluidBc`] on the pore pressure.
#[derive(Debug, Clone, PartialEq)]
pub struct Bc<K = BcKind> {
    /// Physical group name.
    pub group: String,
    pub kind: K,
    /// Multiplies the prescribed value(s) at time t; `Constant` unless `function` is given.
    pub function: TimeFunction,
    /// Location of `group`.
    pub loc: Loc,
    /// Displacement: locations of ux, uy, uz when given. Others: `[Some(value), None, None]`.
    pub component_locs: [Option<Loc>; 3],
}

/// A `[[bc]]` on the pore pressure: `type = "pore_pressure"` or `"fluid_flux"`.
pub type FluidBc = Bc<FluidBcKind>;

/// A `[[bc]]` on the temperature: `type = "temperature"`, `"heat_flux"` or `"convection"`.
pub type ThermalBc = Bc<ThermalBcKind>;

/// The `[[bc]]` tables by the field they act on: displacement, pore pressure, temperature.
type BcLists = (Vec<Bc>, Vec<FluidBc>, Vec<ThermalBc>);

/// `function = { type = ... }` of a `[[bc]]` or `[[source]]`: a factor on its value in time.
#[derive(Debug, Clone, PartialEq)]
pub enum TimeFunction {
    /// 1 at all times (the default).
    Constant,
    /// 0 up to `start`, linear to 1 at `end`, 1 after; s, `start` < `end`.
    Ramp { start: f64, end: f64 },
    /// 0 for t < `at`, 1 from `at` on (s): a load applied at t = 0+ is `at = 0`.
    Step { at: f64 },
    /// Piecewise linear through `[time (s), value]` points (times strictly increasing, at least
    /// two), constant beyond the first and last point.
    Table(Vec<[f64; 2]>),
}

impl TimeFunction {
    /// The factor at time `t` (s).
    pub fn eval(&self, t: f64) -> f64 {
        match self {
            TimeFunction::Constant => 1.0,
            TimeFunction::Ramp { start, end } => {
                if t <= *start {
                    0.0
                } else if t >= *end {
                    1.0
                } else {
                    (t - start) / (end - start)
                }
            }
            TimeFunction::Step { at } => {
                if t < *at {
                    0.0
                } else {
                    1.0
                }
            }
            TimeFunction::Table(points) => {
                let (Some(first), Some(last)) = (points.first(), points.last()) else {
                    return 1.0;
                };
                if t <= first[0] {
                    return first[1];
                }
                if t >= last[0] {
                    return last[1];
                }
                // points[i - 1][0] < t < points[i][0]
                let i = points.partition_point(|p| p[0] <= t);
                let ([t0, v0], [t1, v1]) = (points[i - 1], points[i]);
                v0 + (v1 - v0) * (t - t0) / (t1 - t0)
            }
        }
    }

    /// The `type` string of the case file.
    pub fn type_name(&self) -> &'static str {
        match self {
            TimeFunction::Constant => "constant",
            TimeFunction::Ramp { .. } => "ramp",
            TimeFunction::Step { .. } => "step",
            TimeFunction::Table(_) => "table",
        }
    }
}

/// `[time]` (model biot).
#[derive(Debug, Clone, PartialEq)]
pub struct Time {
    /// End time, s (> 0); the run starts at t = 0.
    pub t_end: f64,
    /// Time step, s (> 0).
    pub dt: f64,
    /// theta of the theta method, 0.5 <= theta <= 1 (1: backward Euler, the default).
    pub theta: f64,
    /// Write the fields every this many steps (>= 1); `None` when only `output_times` is given
    /// (default 1).
    pub output_every: Option<usize>,
    /// Also write at these times, s: increasing, in (0, t_end].
    pub output_times: Vec<f64>,
    /// `adapt = true`: the step controller's settings (`dt` is the first step).
    pub adapt: Option<crate::timestep::Adapt>,
    /// Location of `dt`.
    pub loc: Loc,
}

/// Where a `[[source]]` injects.
#[derive(Debug, Clone, PartialEq)]
pub enum SourceAt {
    /// At a point, m (z = 0 in 2D).
    Point([f64; 3]),
    /// Over a physical group (of any dimension), the rate being the total over the group.
    Group(String),
}

/// `[[source]]`: fluid injection (model biot).
#[derive(Debug, Clone, PartialEq)]
pub struct Source {
    pub at: SourceAt,
    /// Injection rate, m^3/s (< 0 extracts); in 2D per unit thickness (m^3/s per metre out of
    /// plane). Multiplied by `function`.
    pub rate: f64,
    /// Multiplies `rate` at time t; `Constant` unless given.
    pub function: TimeFunction,
    /// heat: the temperature of the injected fluid, K; `None`: that of the rock where it enters
    /// (no heat exchanged).
    pub temperature: Option<f64>,
    /// Number of coordinates `point` gives (2 or 3); 0 for a group.
    pub components: usize,
    /// Location of `point` or `group`.
    pub loc: Loc,
}

/// `[initial]` (model biot): the state at t = 0.
#[derive(Debug, Clone, PartialEq)]
pub struct Initial {
    /// Uniform pore pressure p0, Pa (default 0).
    pub pore_pressure: f64,
    /// Pore pressure gradient along -y, Pa/m (default 0).
    pub pore_pressure_gradient: f64,
    /// y where the pore pressure is p0, m (default 0).
    pub y_ref: f64,
    /// In-situ total stress at depth 0 (y = y_ref): (sxx, syy, szz, sxy, syz, sxz), Pa, tension
    /// positive (default 0).
    pub stress: [f64; 6],
    /// Location of `stress` when given.
    pub stress_loc: Option<Loc>,
    /// Rate of change of the in-situ total stress with depth y_ref - y, same layout, Pa/m
    /// (default 0; compression growing with depth is negative).
    pub stress_gradient: [f64; 6],
    /// Location of `stress_gradient` when given.
    pub stress_gradient_loc: Option<Loc>,
    /// heat: the uniform initial temperature T0, K, which is also the stress-free temperature
    /// of the thermal strain (required with `[physics] heat = true`).
    pub temperature: Option<f64>,
    /// Location of the `[initial]` header when the table is given.
    pub loc: Option<Loc>,
}

impl Default for Initial {
    fn default() -> Initial {
        Initial {
            pore_pressure: 0.0,
            pore_pressure_gradient: 0.0,
            y_ref: 0.0,
            stress: [0.0; 6],
            stress_loc: None,
            stress_gradient: [0.0; 6],
            stress_gradient_loc: None,
            temperature: None,
            loc: None,
        }
    }
}

impl Initial {
    /// The depth of `x` (m) below y_ref: y_ref - y. The vertical is y in 2D and 3D alike (the
    /// convention of the verification cases, DESIGN.md s.7).
    pub fn depth(&self, x: [f64; 3]) -> f64 {
        self.y_ref - x[1]
    }

    /// The initial pore pressure at `x`, Pa: p0 + gradient (y_ref - y).
    pub fn pore_pressure_at(&self, x: [f64; 3]) -> f64 {
        self.pore_pressure + self.pore_pressure_gradient * self.depth(x)
    }

    /// The in-situ total stress tensor at `x`, Pa, tension positive:
    /// stress + stress_gradient (y_ref - y).
    pub fn stress_at(&self, x: [f64; 3]) -> [[f64; 3]; 3] {
        let d = self.depth(x);
        let s: [f64; 6] = std::array::from_fn(|i| self.stress[i] + self.stress_gradient[i] * d);
        let [sxx, syy, szz, sxy, syz, sxz] = s;
        [[sxx, sxy, sxz], [sxy, syy, syz], [sxz, syz, szz]]
    }

    /// Whether there is any in-situ state (a non-zero stress or pore pressure somewhere).
    pub fn is_set(&self) -> bool {
        self.stress
            .iter()
            .chain(&self.stress_gradient)
            .any(|&s| s != 0.0)
            || self.pore_pressure != 0.0
            || self.pore_pressure_gradient != 0.0
    }
}

/// The field a `[[probe]]` records.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ProbeField {
    /// Pore pressure, Pa (model biot).
    Pressure,
    /// Temperature, K (heat).
    Temperature,
    /// Displacement component 0, 1 or 2 (x, y, z), m.
    Displacement(usize),
    /// Reaction force component 0, 1 or 2 (x, y, z) of the constraints on a facet group, N (N/m
    /// per unit thickness in 2D): the force they exert on the body, which balances the loads.
    Reaction(usize),
}

impl ProbeField {
    /// The `field` string of the case file.
    pub fn as_str(&self) -> &'static str {
        match self {
            ProbeField::Pressure => "pressure",
            ProbeField::Temperature => "temperature",
            ProbeField::Displacement(0) => "displacement_x",
            ProbeField::Displacement(1) => "displacement_y",
            ProbeField::Displacement(_) => "displacement_z",
            ProbeField::Reaction(0) => "reaction_x",
            ProbeField::Reaction(1) => "reaction_y",
            ProbeField::Reaction(_) => "reaction_z",
        }
    }

    /// The vector component a displacement or reaction probe records (`None`: pressure or
    /// temperature).
    pub fn component(&self) -> Option<usize> {
        match self {
            ProbeField::Pressure | ProbeField::Temperature => None,
            ProbeField::Displacement(c) | ProbeField::Reaction(c) => Some(*c),
        }
    }
}

/// Where a `[[probe]]` reads its field.
#[derive(Debug, Clone, PartialEq)]
pub enum ProbeAt {
    /// The value at a point, m (z = 0 in 2D).
    Point([f64; 3]),
    /// The average over the facets or cells of a physical group (`kind = "average"`).
    Average(String),
    /// The total over the nodes of a facet group (reaction probes).
    Total(String),
}

impl ProbeAt {
    /// The group a group probe reads (`None`: a point probe).
    pub fn group(&self) -> Option<&str> {
        match self {
            ProbeAt::Point(_) => None,
            ProbeAt::Average(g) | ProbeAt::Total(g) => Some(g),
        }
    }
}

/// `[[probe]]`: a history.csv column.
#[derive(Debug, Clone, PartialEq)]
pub struct Probe {
    /// The column name: unique, letters, digits, '_' and '-'.
    pub name: String,
    pub field: ProbeField,
    pub at: ProbeAt,
    /// Number of coordinates `point` gives (2 or 3); 0 for a group.
    pub components: usize,
    /// Location of `point` or `group`.
    pub loc: Loc,
}

/// Solver presets.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Preset {
    /// CG + GAMG with the rigid-body near-null space.
    Gamg,
    /// MUMPS LU.
    Direct,
    /// FGMRES + PCFIELDSPLIT on the fields u and p (model biot).
    Fieldsplit,
}

impl Preset {
    /// The `preset` string of the case file.
    pub fn as_str(&self) -> &'static str {
        match self {
            Preset::Gamg => "gamg",
            Preset::Direct => "direct",
            Preset::Fieldsplit => "fieldsplit",
        }
    }
}

/// One `[solver.petsc]` entry.
#[derive(Debug, Clone, PartialEq)]
pub struct PetscOption {
    /// Option name without the leading dash (`ksp_rtol`).
    pub name: String,
    /// The value; `None` for a flag (`""` or `true`).
    pub value: Option<String>,
    pub loc: Loc,
}

/// `[solver]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Solver {
    /// Default: `Gamg` for elasticity, `Fieldsplit` for biot.
    pub preset: Preset,
    /// `[solver.petsc]` in file order; `false` entries are dropped.
    pub petsc: Vec<PetscOption>,
}

impl Solver {
    /// `[solver.petsc]` as (`-name`, value) pairs WITH the leading dash, ready for
    /// PetscOptionsSetValue; `None` for flags.
    pub fn petsc_options(&self) -> Vec<(String, Option<String>)> {
        self.petsc
            .iter()
            .map(|o| (format!("-{}", o.name), o.value.clone()))
            .collect()
    }
}

/// `[output]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Output {
    /// `dir`, resolved against the case folder, if given.
    pub dir: Option<PathBuf>,
    /// `checkpoint_every`: how often the run writes its checkpoint, if at all.
    pub checkpoint_every: Option<CheckpointEvery>,
}

/// `[output] checkpoint_every`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CheckpointEvery {
    /// Every this many time steps (>= 1).
    Steps(usize),
    /// At the end of the first step after this much wall-clock time (s) since the last one.
    WallClock(f64),
}

/// `[exact]`: a closed-form reference solution.
#[derive(Debug, Clone, PartialEq)]
pub enum Exact {
    Lame(LameExact),
    SelfWeight(SelfWeightExact),
    Sneddon(SneddonExact),
}

/// `kind = "sneddon"`: a crack -a <= x <= a on y = 0 in an infinite plane (plane strain), opened
/// by the uniform `[fracture] lip_pressure`; uses the elastic constants of the case's material.
#[derive(Debug, Clone, PartialEq)]
pub struct SneddonExact {
    /// a, m (> 0).
    pub half_length: f64,
    /// Location of `kind`.
    pub loc: Loc,
}

/// `kind = "self_weight"`: a laterally confined column (u_x = 0 on its sides, u_z = 0 in 3D) on
/// a fixed base y = 0 with a free top y = height, loaded by its own weight under `[physics]
/// gravity` (along -y); uses the density and elastic constants of the case's material.
#[derive(Debug, Clone, PartialEq)]
pub struct SelfWeightExact {
    /// Column height H, m (> 0).
    pub height: f64,
    /// Location of `kind`.
    pub loc: Loc,
}

/// `kind = "lame"`: thick-walled cylinder centred on the origin, axis z, plane strain.
#[derive(Debug, Clone, PartialEq)]
pub struct LameExact {
    /// a, m (> 0).
    pub inner_radius: f64,
    /// b, m (> a).
    pub outer_radius: f64,
    /// p_i, Pa (compression positive).
    pub inner_pressure: f64,
    /// p_o, Pa (default 0).
    pub outer_pressure: f64,
    /// Location of `kind`.
    pub loc: Loc,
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

    /// Checks the groups the case names against the mesh's physical groups `(name, dimension)`,
    /// and the vector sizes against the mesh dimension (the largest group dimension, see
    /// [`Case::check_dimension`]). Materials need a cell group; pressure, traction and fluid_flux
    /// a facet group; probe averages a facet or cell group; sources any group.
    pub fn check_groups(&self, available: &[(String, usize)]) -> Result<(), InputError> {
        let Some(mesh_dim) = available.iter().map(|g| g.1).max() else {
            let first = self
                .materials
                .iter()
                .filter(|m| m.group.is_some())
                .map(|m| &m.loc)
                .chain(self.bcs.iter().map(|b| &b.loc))
                .chain(self.fluid_bcs.iter().map(|b| &b.loc))
                .chain(self.thermal_bcs.iter().map(|b| &b.loc))
                .chain(
                    self.sources
                        .iter()
                        .map(|s| (&s.at, &s.loc))
                        .chain(self.heat_sources.iter().map(|s| (&s.at, &s.loc)))
                        .filter_map(|(at, loc)| match at {
                            SourceAt::Group(_) => Some(loc),
                            SourceAt::Point(_) => None,
                        }),
                )
                .chain(
                    self.probes
                        .iter()
                        .filter_map(|p| p.at.group().map(|_| &p.loc)),
                )
                .min_by_key(|loc| (loc.line, loc.column));
            if let Some(loc) = first {
                return Err(self.error_at(loc, "the mesh has no physical groups"));
            }
            return Ok(());
        };
        self.check_dimension(mesh_dim)?;
        let listing = || {
            let mut groups: Vec<&(String, usize)> = available.iter().collect();
            groups.sort_by(|a, b| (a.1, &a.0).cmp(&(b.1, &b.0)));
            groups.dedup();
            let list: Vec<String> = groups
                .iter()
                .map(|(n, d)| format!("\"{n}\" ({d}D)"))
                .collect();
            format!("the mesh has {}", list.join(", "))
        };
        let dims_of = |name: &str| -> Vec<usize> {
            available
                .iter()
                .filter(|g| g.0 == name)
                .map(|g| g.1)
                .collect()
        };
        for m in &self.materials {
            let Some(group) = &m.group else { continue };
            let dims = dims_of(group);
            if dims.is_empty() {
                return Err(self.error_at(
                    &m.loc,
                    format!("group \"{group}\" is not in the mesh; {}", listing()),
                ));
            }
            if !dims.contains(&mesh_dim) {
                return Err(self.error_at(
                    &m.loc,
                    format!(
                        "group \"{group}\" is {}D, a material needs a {mesh_dim}D cell group; {}",
                        dims[0],
                        listing()
                    ),
                ));
            }
        }
        for b in &self.bcs {
            let dims = dims_of(&b.group);
            if dims.is_empty() {
                return Err(self.error_at(
                    &b.loc,
                    format!("group \"{}\" is not in the mesh; {}", b.group, listing()),
                ));
            }
            let facet = mesh_dim - 1;
            if !matches!(b.kind, BcKind::Displacement(_)) && !dims.contains(&facet) {
                return Err(self.error_at(
                    &b.loc,
                    format!(
                        "group \"{}\" is {}D, a {} condition needs a {facet}D boundary group; {}",
                        b.group,
                        dims[0],
                        b.kind.type_name(),
                        listing()
                    ),
                ));
            }
        }
        let facet = mesh_dim - 1;
        for b in &self.fluid_bcs {
            let dims = dims_of(&b.group);
            if dims.is_empty() {
                return Err(self.error_at(
                    &b.loc,
                    format!("group \"{}\" is not in the mesh; {}", b.group, listing()),
                ));
            }
            if matches!(b.kind, FluidBcKind::FluidFlux(_)) && !dims.contains(&facet) {
                return Err(self.error_at(
                    &b.loc,
                    format!(
                        "group \"{}\" is {}D, a fluid_flux condition needs a {facet}D boundary \
                         group; {}",
                        b.group,
                        dims[0],
                        listing()
                    ),
                ));
            }
        }
        for b in &self.thermal_bcs {
            let dims = dims_of(&b.group);
            if dims.is_empty() {
                return Err(self.error_at(
                    &b.loc,
                    format!("group \"{}\" is not in the mesh; {}", b.group, listing()),
                ));
            }
            if !matches!(b.kind, ThermalBcKind::Temperature(_)) && !dims.contains(&facet) {
                return Err(self.error_at(
                    &b.loc,
                    format!(
                        "group \"{}\" is {}D, a {} condition needs a {facet}D boundary group; {}",
                        b.group,
                        dims[0],
                        b.kind.type_name(),
                        listing()
                    ),
                ));
            }
        }
        let source_groups = self.sources.iter().map(|s| (&s.at, &s.loc));
        let heat_groups = self.heat_sources.iter().map(|s| (&s.at, &s.loc));
        for (at, loc) in source_groups.chain(heat_groups) {
            let SourceAt::Group(group) = at else {
                continue;
            };
            if dims_of(group).is_empty() {
                return Err(self.error_at(
                    loc,
                    format!("group \"{group}\" is not in the mesh; {}", listing()),
                ));
            }
        }
        for (group, loc) in self
            .fracture
            .iter()
            .flat_map(|f| f.cracks.iter().chain(&f.paths).chain(&f.nucleation))
        {
            let dims = dims_of(group);
            if dims.is_empty() {
                return Err(self.error_at(
                    loc,
                    format!("group \"{group}\" is not in the mesh; {}", listing()),
                ));
            }
            if !dims.contains(&facet) {
                return Err(self.error_at(
                    loc,
                    format!(
                        "group \"{group}\" is {}D, a crack, crack path or nucleation group needs \
                         a {facet}D group of interior facets; {}",
                        dims[0],
                        listing()
                    ),
                ));
            }
        }
        for p in &self.probes {
            let Some(group) = p.at.group() else {
                continue;
            };
            let dims = dims_of(group);
            if dims.is_empty() {
                return Err(self.error_at(
                    &p.loc,
                    format!("group \"{group}\" is not in the mesh; {}", listing()),
                ));
            }
            if matches!(p.at, ProbeAt::Total(_)) && !dims.contains(&facet) {
                return Err(self.error_at(
                    &p.loc,
                    format!(
                        "group \"{group}\" is {}D, a reaction probe needs a {facet}D boundary \
                         group (the facets whose constraints it sums); {}",
                        dims[0],
                        listing()
                    ),
                ));
            }
            if !dims.contains(&facet) && !dims.contains(&mesh_dim) {
                return Err(self.error_at(
                    &p.loc,
                    format!(
                        "group \"{group}\" is {}D, a probe average needs a {facet}D (facet) or \
                         {mesh_dim}D (cell) group; {}",
                        dims[0],
                        listing()
                    ),
                ));
            }
        }
        Ok(())
    }

    /// Checks that every point source lies in the mesh (`inside(x)`, x in m, z = 0 in 2D):
    /// "source point (x, y) is outside the mesh" at the point's line otherwise.
    pub fn check_sources(&self, inside: impl Fn([f64; 3]) -> bool) -> Result<(), InputError> {
        for s in &self.sources {
            if let SourceAt::Point(x) = &s.at {
                if !inside(*x) {
                    return Err(self.error_at(
                        &s.loc,
                        format!(
                            "source point {} is outside the mesh",
                            point_text(x, s.components)
                        ),
                    ));
                }
            }
        }
        Ok(())
    }

    /// Checks that every point probe lies in the mesh, like [`Case::check_sources`].
    pub fn check_probes(&self, inside: impl Fn([f64; 3]) -> bool) -> Result<(), InputError> {
        for p in &self.probes {
            if let ProbeAt::Point(x) = &p.at {
                if !inside(*x) {
                    return Err(self.error_at(
                        &p.loc,
                        format!(
                            "probe \"{}\": point {} is outside the mesh",
                            p.name,
                            point_text(x, p.components)
                        ),
                    ));
                }
            }
        }
        Ok(())
    }

    /// Checks what depends on the mesh dimension (2 or 3): `plane` only in 2D, the number of
    /// gravity, traction, permeability and point components, no uz (nor displacement_z probe, nor
    /// out-of-plane shear stress) in 2D.
    pub fn check_dimension(&self, dim: usize) -> Result<(), InputError> {
        if dim != 2 && dim != 3 {
            return Err(self.error_at(
                &self.mesh.loc,
                format!("expected a 2D or 3D mesh, got a {dim}D one"),
            ));
        }
        if let (3, Some(loc)) = (dim, &self.physics.plane_loc) {
            return Err(self.error_at(loc, "plane applies to 2D meshes only; this mesh is 3D"));
        }
        if let (3, Some((_, loc))) = (
            dim,
            self.fracture.as_ref().and_then(|f| f.nucleation.first()),
        ) {
            return Err(self.error_at(
                loc,
                "crack nucleation is available on 2D meshes only; this mesh is 3D",
            ));
        }
        let components = |n: usize, loc: &Loc| {
            if n == dim {
                Ok(())
            } else {
                Err(self.error_at(
                    loc,
                    format!("expected {dim} components for a {dim}D mesh, got {n}"),
                ))
            }
        };
        if let (Some(g), Some(loc)) = (&self.physics.gravity, &self.physics.gravity_loc) {
            components(g.len(), loc)?;
        }
        for b in &self.bcs {
            match &b.kind {
                BcKind::Traction(t) => {
                    if let Some(loc) = &b.component_locs[0] {
                        components(t.len(), loc)?;
                    }
                }
                BcKind::Displacement(_) if dim == 2 => {
                    if let Some(loc) = &b.component_locs[2] {
                        return Err(self.error_at(loc, "uz is given but the mesh is 2D"));
                    }
                }
                _ => {}
            }
        }
        for m in &self.materials {
            let Some(p) = &m.poro else { continue };
            let n = p.permeability_components;
            if n != 1 && n != dim {
                return Err(self.error_at(
                    &p.permeability_loc,
                    format!(
                        "expected one permeability value or {dim} (the diagonal of the tensor) \
                         for a {dim}D mesh, got {n}"
                    ),
                ));
            }
        }
        for s in &self.sources {
            if matches!(s.at, SourceAt::Point(_)) {
                components(s.components, &s.loc)?;
            }
        }
        for p in &self.probes {
            if matches!(p.at, ProbeAt::Point(_)) {
                components(p.components, &p.loc)?;
            }
            if dim == 2 && p.field.component() == Some(2) {
                return Err(self.error_at(
                    &p.loc,
                    format!(
                        "probe \"{}\" records {} but the mesh is 2D",
                        p.name,
                        p.field.as_str()
                    ),
                ));
            }
        }
        let i = &self.initial;
        for (values, loc, what) in [
            (&i.stress, &i.stress_loc, ""),
            (&i.stress_gradient, &i.stress_gradient_loc, " gradients"),
        ] {
            if let (2, Some(loc)) = (dim, loc) {
                if values[4] != 0.0 || values[5] != 0.0 {
                    return Err(self.error_at(
                        loc,
                        format!(
                            "the syz and sxz{what} (the 5th and 6th components) must be 0 on a 2D \
                             mesh"
                        ),
                    ));
                }
            }
        }
        Ok(())
    }
}

/// "(x, y)" or "(x, y, z)".
fn point_text(x: &[f64; 3], components: usize) -> String {
    let shown: Vec<String> = x[..components.clamp(2, 3)]
        .iter()
        .map(|v| v.to_string())
        .collect();
    format!("({})", shown.join(", "))
}

// ------------------------------------------------------------------------------------------------
// Raw schema (what serde reads; mirrors the TOML keys)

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

/// `[mesh]`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMesh {
    /// Path of a `.geo` (meshed by gmsh at run time) or `.msh` 4.1 file, relative to the case folder.
    file: Spanned<String>,
    /// Element order for `.geo` meshing: 1 or 2 (default 2).
    order: Option<Spanned<i64>>,
    /// gmsh `-clscale` factor on all mesh sizes, dimensionless, > 0 (default 1).
    size_factor: Option<Spanned<Quantity>>,
    /// `[mesh.parameters]`: gmsh `-setnumber name value` (values in SI if given with a unit).
    parameters: Option<BTreeMap<String, Spanned<Quantity>>>,
}

/// `[physics]`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPhysics {
    /// `"elasticity"` or `"biot"`.
    model: Spanned<String>,
    /// 2D only: `"strain"` (default; plane stress is not available yet).
    plane: Option<Spanned<String>>,
    /// Gravity vector, m/s^2, one component per mesh dimension.
    gravity: Option<Spanned<Vec<Spanned<Quantity>>>>,
    /// Temperature field with the energy balance (model biot; default false).
    heat: Option<Spanned<bool>>,
    /// SUPG stabilisation of the advected heat (default true; heat only).
    supg: Option<Spanned<bool>>,
}

/// `[[material]]`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMaterial {
    /// Physical group name of the cells; `"*"` or omitted: all cells.
    group: Option<Spanned<String>>,
    /// Young's modulus E, Pa, > 0 (this or `shear_modulus`).
    youngs_modulus: Option<Spanned<Quantity>>,
    /// Shear modulus G, Pa, > 0 (this or `youngs_modulus`; E = 2 G (1 + nu)).
    shear_modulus: Option<Spanned<Quantity>>,
    /// Poisson's ratio nu (drained), dimensionless, -1 < nu < 0.5.
    poisson_ratio: Spanned<Quantity>,
    /// Bulk density rho, kg/m^3, >= 0 (default 0; biot: (1 - n) rho_s + n rho_w).
    density: Option<Spanned<Quantity>>,
    /// biot: Biot coefficient b, porosity < b <= 1 (this or `solid_bulk_modulus`).
    biot_coefficient: Option<Spanned<Quantity>>,
    /// biot: grain bulk modulus K_s, Pa, > 0, giving b = 1 - K/K_s.
    solid_bulk_modulus: Option<Spanned<Quantity>>,
    /// biot: fluid bulk modulus K_w, Pa, > 0.
    fluid_bulk_modulus: Option<Spanned<Quantity>>,
    /// biot: porosity n, 0 < n < 1.
    porosity: Option<Spanned<Quantity>>,
    /// biot: intrinsic permeability, m^2, > 0: one value or the diagonal (one per dimension).
    permeability: Option<Spanned<BcValue>>,
    /// biot: fluid viscosity mu_w, Pa s, > 0.
    fluid_viscosity: Option<Spanned<Quantity>>,
    /// biot: grain density rho_s, kg/m^3, >= 0 (default 0).
    solid_density: Option<Spanned<Quantity>>,
    /// biot: fluid density rho_w, kg/m^3, >= 0 (default 0).
    fluid_density: Option<Spanned<Quantity>>,
    /// heat: conductivity lambda, W/(m K), > 0: one value or the diagonal (one per dimension).
    thermal_conductivity: Option<Spanned<BcValue>>,
    /// heat: grain specific heat c_s, J/(kg K), >= 0.
    solid_specific_heat: Option<Spanned<Quantity>>,
    /// heat: fluid specific heat c_w, J/(kg K), >= 0.
    fluid_specific_heat: Option<Spanned<Quantity>>,
    /// heat: volumetric thermal expansion of the skeleton alpha_s, 1/K (default 0).
    solid_thermal_expansion: Option<Spanned<Quantity>>,
    /// heat: volumetric thermal expansion of the fluid alpha_w, 1/K (default 0).
    fluid_thermal_expansion: Option<Spanned<Quantity>>,
    /// heat: the fluid's viscosity and density against temperature.
    pub(super) fluid_table: Option<Spanned<heat::RawFluidTable>>,
}

/// `[[bc]]`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawBc {
    /// Physical group name of the boundary.
    group: Spanned<String>,
    /// `"displacement"`, `"pressure"`, `"traction"`, or (biot) `"pore_pressure"`, `"fluid_flux"`.
    #[serde(rename = "type")]
    kind: Spanned<String>,
    /// displacement: x component, m.
    ux: Option<Spanned<Quantity>>,
    /// displacement: y component, m.
    uy: Option<Spanned<Quantity>>,
    /// displacement: z component, m.
    uz: Option<Spanned<Quantity>>,
    /// pressure: normal pressure, Pa, pushing into the body. traction: vector, Pa.
    /// pore_pressure: Pa. fluid_flux: outward normal Darcy flux, m/s.
    value: Option<Spanned<BcValue>>,
    /// A factor on the value(s) in time (default constant).
    function: Option<Spanned<RawFunction>>,
    /// convection: the ambient temperature T_inf, K.
    ambient_temperature: Option<Spanned<Quantity>>,
}

/// `function = { type = ... }` (inline table).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFunction {
    /// `"constant"`, `"ramp"`, `"step"` or `"table"`.
    #[serde(rename = "type")]
    kind: Spanned<String>,
    /// ramp: time the ramp starts, s (default 0).
    start: Option<Spanned<Quantity>>,
    /// ramp: time it reaches 1, s, > start.
    end: Option<Spanned<Quantity>>,
    /// step: time of the step, s (default 0).
    at: Option<Spanned<Quantity>>,
    /// table: `[time (s), value]` points, times strictly increasing.
    points: Option<Spanned<Vec<QuantityList>>>,
}

/// `[[source]]`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSource {
    /// Injection point, m, one coordinate per mesh dimension (this or `group`).
    point: Option<QuantityList>,
    /// Physical group injected over (this or `point`).
    group: Option<Spanned<String>>,
    /// Injection rate, m^3/s (per unit thickness in 2D).
    rate: Spanned<Quantity>,
    /// A factor on the rate in time (default constant).
    function: Option<Spanned<RawFunction>>,
    /// heat: the temperature of the injected fluid, K (default: that of the rock there).
    temperature: Option<Spanned<Quantity>>,
}

/// `[initial]`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawInitial {
    /// Uniform pore pressure p0, Pa (default 0).
    pore_pressure: Option<Spanned<Quantity>>,
    /// Pore pressure gradient along -y, Pa/m (default 0): p = p0 + gradient (y_ref - y).
    pore_pressure_gradient: Option<Spanned<Quantity>>,
    /// y where p = p0, m (default 0).
    y_ref: Option<Spanned<Quantity>>,
    /// In-situ total stress at y = y_ref, Pa, tension positive: [sxx, syy, szz] or
    /// [sxx, syy, szz, sxy, syz, sxz] (default 0).
    stress: Option<QuantityList>,
    /// Its gradient with depth y_ref - y, Pa/m, the same layout (default 0).
    stress_gradient: Option<QuantityList>,
    /// heat: uniform initial (and stress-free) temperature, K.
    temperature: Option<Spanned<Quantity>>,
}

/// `[time]`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawTime {
    /// End time, s, > 0.
    t_end: Spanned<Quantity>,
    /// Time step, s, > 0.
    dt: Spanned<Quantity>,
    /// theta method, 0.5 <= theta <= 1 (default 1, backward Euler).
    theta: Option<Spanned<Quantity>>,
    /// Write the fields every N steps, N >= 1 (default 1 unless only `output_times` is given).
    output_every: Option<Spanned<i64>>,
    /// Also write at these times, s, increasing, in (0, t_end].
    output_times: Option<QuantityList>,
    /// Adaptive time stepping (default false): `dt` is then the first step.
    adapt: Option<Spanned<bool>>,
    /// adapt: local error per step relative to each field's range (default 1e-3).
    tolerance: Option<Spanned<Quantity>>,
    /// adapt: smallest step, s (default 1e-6 dt).
    dt_min: Option<Spanned<Quantity>>,
    /// adapt: largest step, s (default t_end / 10).
    dt_max: Option<Spanned<Quantity>>,
    /// adapt: largest growth factor of the step (> 1, default 2).
    growth: Option<Spanned<Quantity>>,
    /// adapt: factor on the step after a failed solve (in (0, 1), default 0.5).
    cut: Option<Spanned<Quantity>>,
    /// adapt: Newton iterations per step above which the next step shrinks (default 10).
    newton_target: Option<Spanned<i64>>,
}

/// `[[probe]]`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawProbe {
    /// Column name in history.csv: unique, letters, digits, `_`, `-`.
    name: Spanned<String>,
    /// `"pressure"`, `"displacement_x"`, `"displacement_y"`, `"displacement_z"`, or
    /// `"reaction_x"`, `"reaction_y"`, `"reaction_z"` (the total over a facet group).
    field: Spanned<String>,
    /// The value at this point, m (this or `group`).
    point: Option<QuantityList>,
    /// A physical group (this or `point`), reduced by `kind`.
    group: Option<Spanned<String>>,
    /// group: `"average"` (the default) over the group's facets or cells; not for reactions.
    kind: Option<Spanned<String>>,
}

/// `[solver]`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSolver {
    /// `"gamg"` (CG + GAMG with rigid-body near-null space, default for elasticity), `"direct"`
    /// (MUMPS) or `"fieldsplit"` (biot: FGMRES + PCFIELDSPLIT on u and p, default for biot).
    preset: Option<Spanned<String>>,
    /// `[solver.petsc]`: PETSc options without the leading dash; string, number or bool values
    /// (`""` or `true`: a flag; `false`: omitted).
    petsc: Option<PetscTable>,
}

/// `[output]`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawOutput {
    /// Output folder, relative to the case folder. Default: `out/<case name>` in the current
    /// directory; `--out` overrides.
    dir: Option<Spanned<String>>,
    /// A number of steps, or a wall-clock time ("30 min").
    checkpoint_every: Option<Spanned<StepsOrTime>>,
}

/// A number of steps or a time with its unit.
#[derive(Deserialize)]
#[serde(untagged)]
enum StepsOrTime {
    Steps(i64),
    Time(String),
    /// Anything else (reported as expecting one of the two).
    Other(serde::de::IgnoredAny),
}

/// `[exact]`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawExact {
    /// `"lame"`: thick-walled cylinder, plane strain, centred on the origin, axis z;
    /// `"self_weight"`: laterally confined column under its own weight, vertical y.
    kind: Spanned<String>,
    /// lame: inner radius a, m, > 0.
    inner_radius: Option<Spanned<Quantity>>,
    /// lame: outer radius b, m, > a.
    outer_radius: Option<Spanned<Quantity>>,
    /// lame: pressure on r = a, Pa (default 0).
    inner_pressure: Option<Spanned<Quantity>>,
    /// lame: pressure on r = b, Pa (default 0).
    outer_pressure: Option<Spanned<Quantity>>,
    /// self_weight: column height H, m, > 0.
    height: Option<Spanned<Quantity>>,
    /// sneddon: crack half-length a, m, > 0.
    half_length: Option<Spanned<Quantity>>,
}

/// An array of quantities (a point, a stress, a `[time, value]` pair).
type QuantityList = Spanned<Vec<Spanned<Quantity>>>;

/// A `value` or `permeability`: one quantity or an array of them.
enum BcValue {
    Scalar(Quantity),
    Vector(Vec<Spanned<Quantity>>),
}

impl<'de> Deserialize<'de> for BcValue {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<BcValue, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = BcValue;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a quantity such as \"10 MPa\" or an array of quantities")
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<BcValue, E> {
                Ok(BcValue::Scalar(Quantity::from_si(v as f64)))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<BcValue, E> {
                Ok(BcValue::Scalar(Quantity::from_si(v as f64)))
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<BcValue, E> {
                Ok(BcValue::Scalar(Quantity::from_si(v)))
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<BcValue, E> {
                Quantity::parse(v).map(BcValue::Scalar).map_err(E::custom)
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<BcValue, A::Error> {
                let mut out = Vec::new();
                while let Some(q) = seq.next_element::<Spanned<Quantity>>()? {
                    out.push(q);
                }
                Ok(BcValue::Vector(out))
            }
        }
        d.deserialize_any(V)
    }
}

/// A `[solver.petsc]` value.
enum PetscValue {
    Str(String),
    Int(i64),
    Float(f64),
    Bool(bool),
}

impl<'de> Deserialize<'de> for PetscValue {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<PetscValue, D::Error> {
        struct V;
        impl Visitor<'_> for V {
            type Value = PetscValue;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a string, number or boolean")
            }
            fn visit_bool<E: de::Error>(self, v: bool) -> Result<PetscValue, E> {
                Ok(PetscValue::Bool(v))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<PetscValue, E> {
                Ok(PetscValue::Int(v))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<PetscValue, E> {
                i64::try_from(v)
                    .map(PetscValue::Int)
                    .map_err(|_| E::custom("integer out of range"))
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<PetscValue, E> {
                Ok(PetscValue::Float(v))
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<PetscValue, E> {
                Ok(PetscValue::Str(v.to_string()))
            }
        }
        d.deserialize_any(V)
    }
}

/// `[solver.petsc]` with key spans.
struct PetscTable(Vec<(Spanned<String>, Spanned<PetscValue>)>);

impl<'de> Deserialize<'de> for PetscTable {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<PetscTable, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = PetscTable;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a table of PETSc options")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<PetscTable, A::Error> {
                let mut out = Vec::new();
                while let Some(k) = map.next_key::<Spanned<String>>()? {
                    let v = map.next_value::<Spanned<PetscValue>>()?;
                    out.push((k, v));
                }
                out.sort_by_key(|(k, _)| k.span().start);
                Ok(PetscTable(out))
            }
        }
        d.deserialize_map(V)
    }
}

// ------------------------------------------------------------------------------------------------
// Source positions and key labels

/// A key or value of the document with the label users read (`[[bc]] group`).
struct Entry {
    key_span: Option<Range<usize>>,
    value_span: Range<usize>,
    label: String,
}

fn walk(
    text: &str,
    table: &toml::de::DeTable<'_>,
    header: &str,
    prefix: &str,
    out: &mut Vec<Entry>,
) {
    use toml::de::DeValue;
    for (k, v) in table.iter() {
        let key: &str = k.get_ref();
        let path = if prefix.is_empty() {
            key.to_string()
        } else {
            format!("{prefix}.{key}")
        };
        match v.get_ref() {
            DeValue::Table(t) => {
                let inline = text.get(v.span()).is_some_and(|s| s.starts_with('{'));
                // An inline table under a header labels its keys `[[bc]] function.type`.
                let (label, child_header) = match (inline, header.is_empty()) {
                    (true, false) => {
                        let label = join_label(header, key);
                        let child = format!("{label}.");
                        (label, child)
                    }
                    _ => (format!("[{path}]"), format!("[{path}]")),
                };
                out.push(Entry {
                    key_span: Some(k.span()),
                    value_span: v.span(),
                    label,
                });
                walk(text, t, &child_header, &path, out);
            }
            DeValue::Array(a) if !a.is_empty() && a.iter().all(|e| e.get_ref().is_table()) => {
                let label = format!("[[{path}]]");
                out.push(Entry {
                    key_span: Some(k.span()),
                    value_span: v.span(),
                    label: label.clone(),
                });
                for e in a.iter() {
                    out.push(Entry {
                        key_span: None,
                        value_span: e.span(),
                        label: label.clone(),
                    });
                    if let DeValue::Table(t) = e.get_ref() {
                        walk(text, t, &label, &path, out);
                    }
                }
            }
            other => {
                let label = join_label(header, key);
                out.push(Entry {
                    key_span: Some(k.span()),
                    value_span: v.span(),
                    label: label.clone(),
                });
                if let DeValue::Array(a) = other {
                    for e in a.iter() {
                        out.push(Entry {
                            key_span: None,
                            value_span: e.span(),
                            label: label.clone(),
                        });
                    }
                }
            }
        }
    }
}

/// `[mesh] file`, or `[[bc]] function.type` under the header `[[bc]] function.`.
fn join_label(header: &str, key: &str) -> String {
    if header.is_empty() {
        key.to_string()
    } else if header.ends_with('.') {
        format!("{header}{key}")
    } else {
        format!("{header} {key}")
    }
}

fn contains(r: &Range<usize>, s: &Range<usize>) -> bool {
    r.start <= s.start && s.end <= r.end
}

const TOP_TABLES: [&str; 12] = [
    "case", "mesh", "physics", "material", "bc", "source", "initial", "time", "probe", "solver",
    "output", "exact",
];

/// The case text being read: its path, text and key index.
struct Doc<'a> {
    path: &'a Path,
    text: &'a str,
    index: Vec<Entry>,
}

impl Doc<'_> {
    /// 1-based (line, column) of a byte offset.
    fn position(&self, offset: usize) -> (usize, usize) {
        let mut offset = offset.min(self.text.len());
        while !self.text.is_char_boundary(offset) {
            offset -= 1;
        }
        let before = &self.text[..offset];
        let line = before.matches('\n').count() + 1;
        let line_start = before.rfind('\n').map_or(0, |i| i + 1);
        (line, before[line_start..].chars().count() + 1)
    }

    fn loc(&self, span: &Range<usize>, key: &str) -> Loc {
        let (line, column) = self.position(span.start);
        Loc {
            line,
            column,
            key: key.to_string(),
        }
    }

    fn err(&self, span: &Range<usize>, key: &str, message: impl Into<String>) -> InputError {
        InputError::at(self.path, &self.loc(span, key), message)
    }

    /// The source text of a value, as written (strings keep their quotes).
    fn lit(&self, span: &Range<usize>) -> String {
        self.text
            .get(span.clone())
            .map_or_else(String::new, |s| one_line(s.trim()))
    }

    /// The innermost key label whose key or value contains `span`.
    fn label(&self, span: &Range<usize>) -> Option<String> {
        let mut best: Option<(usize, &str)> = None;
        for e in &self.index {
            for r in e.key_span.iter().chain(std::iter::once(&e.value_span)) {
                if contains(r, span) && best.is_none_or(|(len, _)| r.len() <= len) {
                    best = Some((r.len(), &e.label));
                }
            }
        }
        best.map(|(_, l)| l.to_string())
            .or_else(|| self.label_from_text(span.start))
    }

    /// Fallback for broken documents: `key = ...` on the line, under the last `[header]` above.
    fn label_from_text(&self, offset: usize) -> Option<String> {
        let (line_no, _) = self.position(offset);
        let lines: Vec<&str> = self.text.lines().collect();
        let line = lines.get(line_no - 1)?.trim();
        if line.starts_with('[') {
            return Some(line.split('#').next()?.trim().to_string());
        }
        let key = line.split_once('=')?.0.trim();
        if key.is_empty() {
            return None;
        }
        let header = lines[..line_no - 1]
            .iter()
            .rev()
            .map(|l| l.trim())
            .find(|l| l.starts_with('['))
            .and_then(|l| l.split('#').next())
            .map(str::trim);
        Some(match header {
            Some(h) => format!("{h} {key}"),
            None => key.to_string(),
        })
    }

    /// Turns a toml error (syntax or schema) into a one-line InputError.
    fn toml_error(&self, e: &toml::de::Error, syntax: bool) -> InputError {
        let span = e.span().unwrap_or(0..0);
        let message = one_line(e.message());
        if let Some(field) = message
            .strip_prefix("missing field `")
            .and_then(|r| r.strip_suffix('`'))
        {
            let table = self
                .index
                .iter()
                .find(|x| x.value_span == span)
                .map(|x| x.label.clone());
            let (key, what) = match table {
                // An inline table's label has a space (`[[bc]] function`).
                Some(t) if t.contains(' ') => (format!("{t}.{field}"), "required key is missing"),
                Some(t) => (format!("{t} {field}"), "required key is missing"),
                None if TOP_TABLES.contains(&field) => {
                    (format!("[{field}]"), "required table is missing")
                }
                None => (field.to_string(), "required key is missing"),
            };
            return self.err(&span, &key, what);
        }
        let message = tidy_serde_message(&message);
        let message = if syntax {
            format!("invalid TOML: {message}")
        } else {
            message
        };
        let (line, column) = self.position(span.start);
        // A broken document is best described by the line it breaks on.
        let key = if syntax {
            self.label_from_text(span.start)
                .or_else(|| self.label(&span))
        } else {
            self.label(&span)
        };
        InputError {
            file: self.path.to_path_buf(),
            line: Some(line),
            column: Some(column),
            key,
            message,
        }
    }
}

/// Replaces serde's Rust-flavoured words by TOML ones.
fn tidy_serde_message(m: &str) -> String {
    let mut s = m
        .replace("unknown field", "unknown key")
        .replace("expected a sequence", "expected an array")
        .replace("expected a map", "expected a table")
        .replace("expected i64", "expected an integer")
        .replace("invalid type: map", "invalid type: table")
        .replace("invalid type: sequence", "invalid type: array");
    while let Some(i) = s.find("struct Raw") {
        let end = s[i + 7..]
            .find(|c: char| !c.is_alphanumeric())
            .map_or(s.len(), |j| i + 7 + j);
        s.replace_range(i..end, "a table");
    }
    s
}

// ------------------------------------------------------------------------------------------------
// Validation

const MODELS: [&str; 2] = ["elasticity", "biot"];
const PLANES: [&str; 1] = ["strain"];
const BC_TYPES: [&str; 8] = [
    "displacement",
    "pressure",
    "traction",
    "pore_pressure",
    "fluid_flux",
    "temperature",
    "heat_flux",
    "convection",
];
const PRESETS: [&str; 3] = ["gamg", "direct", "fieldsplit"];
const EXACT_KINDS: [&str; 3] = ["lame", "self_weight", "sneddon"];
const FUNCTION_TYPES: [&str; 4] = ["constant", "ramp", "step", "table"];
const PROBE_FIELDS: [&str; 8] = [
    "pressure",
    "displacement_x",
    "displacement_y",
    "displacement_z",
    "reaction_x",
    "reaction_y",
    "reaction_z",
    "temperature",
];
const PROBE_KINDS: [&str; 1] = ["average"];
/// history.csv columns a probe must not shadow (DESIGN.md s.7); `crack_length_*` too.
const HISTORY_COLUMNS: [&str; 9] = [
    "time",
    "dt",
    "newton_its",
    "krylov_its",
    "injection_pressure",
    "crack_length",
    "mouth_opening",
    "splits",
    "resolves",
];

/// A number with 4 significant digits, for messages about derived values: `0.07407`, `5.556e8`.
fn sig(x: f64) -> String {
    let e = format!("{x:.3e}");
    let Some((mantissa, exponent)) = e.split_once('e') else {
        return x.to_string();
    };
    let mantissa = mantissa.trim_end_matches('0').trim_end_matches('.');
    match exponent.parse::<i32>() {
        Ok(p) if (-3..6).contains(&p) => format!("{mantissa}e{p}")
            .parse::<f64>()
            .map_or_else(|_| e.clone(), |v| v.to_string()),
        _ => format!("{mantissa}e{exponent}"),
    }
}

/// Where a `[[source]]` or `[[probe]]` is: a point (coordinates, m, and how many were given) or
/// a group.
enum Place {
    Point([f64; 3], usize),
    Group(String),
}

/// "... is a key of model = "biot"" and the like, when the case is not biot.
fn biot_only(what: &str, model: Model) -> String {
    format!(
        "{what} of model = \"biot\" (this case has model = \"{}\")",
        model.as_str()
    )
}

/// "a pressure (Pa)" -> "pressure (Pa)".
fn bare_name(d: Dimension) -> String {
    let s = d.describe();
    s.strip_prefix("an ")
        .or_else(|| s.strip_prefix("a "))
        .unwrap_or(&s)
        .to_string()
}

fn valid_name_char(c: char) -> bool {
    c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.')
}

impl Doc<'_> {
    /// `[output] checkpoint_every`: steps >= 1 or a positive wall-clock time with its unit.
    fn checkpoint_every(&self, c: &Spanned<StepsOrTime>) -> Result<CheckpointEvery, InputError> {
        const KEY: &str = "[output] checkpoint_every";
        let expected = || {
            self.err(
                &c.span(),
                KEY,
                format!(
                    "expected a number of steps >= 1 or a wall-clock time such as \"30 min\", got {}",
                    self.lit(&c.span())
                ),
            )
        };
        match c.get_ref() {
            StepsOrTime::Steps(n) => match usize::try_from(*n) {
                Ok(n) if n >= 1 => Ok(CheckpointEvery::Steps(n)),
                _ => Err(expected()),
            },
            // a time with its unit (a bare number in a string would be ambiguous)
            StepsOrTime::Time(text) => match Quantity::parse(text) {
                Ok(q) if q.dimension() == Some(units::TIME) => match q.si(units::TIME) {
                    Ok(s) if s > 0.0 && s.is_finite() => Ok(CheckpointEvery::WallClock(s)),
                    _ => Err(expected()),
                },
                _ => Err(expected()),
            },
            StepsOrTime::Other(_) => Err(expected()),
        }
    }

    fn quantity(
        &self,
        q: &Spanned<Quantity>,
        dim: Dimension,
        key: &str,
    ) -> Result<f64, InputError> {
        q.get_ref()
            .si(dim)
            .map_err(|e| self.err(&q.span(), key, e.to_string()))
    }

    fn positive(
        &self,
        q: &Spanned<Quantity>,
        dim: Dimension,
        key: &str,
    ) -> Result<f64, InputError> {
        let v = self.quantity(q, dim, key)?;
        if v > 0.0 {
            Ok(v)
        } else {
            Err(self.err(
                &q.span(),
                key,
                format!(
                    "expected a positive {}, got {}",
                    bare_name(dim),
                    self.lit(&q.span())
                ),
            ))
        }
    }

    /// The index of `s` in `allowed`, or an error listing them.
    fn choice(
        &self,
        s: &Spanned<String>,
        key: &str,
        what: &str,
        allowed: &[&str],
    ) -> Result<usize, InputError> {
        allowed
            .iter()
            .position(|a| a == s.get_ref())
            .ok_or_else(|| {
                let list: Vec<String> = allowed.iter().map(|a| format!("\"{a}\"")).collect();
                self.err(
                    &s.span(),
                    key,
                    format!(
                        "unknown {what} \"{}\", expected one of {}",
                        s.get_ref(),
                        list.join(", ")
                    ),
                )
            })
    }

    fn non_negative(
        &self,
        q: &Spanned<Quantity>,
        dim: Dimension,
        key: &str,
    ) -> Result<f64, InputError> {
        let v = self.quantity(q, dim, key)?;
        if v >= 0.0 {
            Ok(v)
        } else {
            Err(self.err(
                &q.span(),
                key,
                format!(
                    "expected a non-negative {}, got {}",
                    bare_name(dim),
                    self.lit(&q.span())
                ),
            ))
        }
    }

    /// `[x, y]` or `[x, y, z]` in m, z = 0 when not given; and the number given.
    fn point(&self, p: &QuantityList, key: &str) -> Result<([f64; 3], usize), InputError> {
        let n = p.get_ref().len();
        if n != 2 && n != 3 {
            return Err(self.err(
                &p.span(),
                key,
                format!("expected a point of 2 or 3 coordinates (m), got {n}"),
            ));
        }
        let mut x = [0.0; 3];
        for (xi, q) in x.iter_mut().zip(p.get_ref()) {
            *xi = self.quantity(q, units::LENGTH, key)?;
        }
        Ok((x, n))
    }

    /// `point = [..]` or `group = ".."`, exactly one, of `table` (`[[source]]`) at `header`,
    /// and the location of the one given.
    fn point_or_group(
        &self,
        point: &Option<QuantityList>,
        group: &Option<Spanned<String>>,
        table: &str,
        header: &Range<usize>,
    ) -> Result<(Place, Loc), InputError> {
        match (point, group) {
            (Some(_), Some(g)) => Err(self.err(
                &g.span(),
                &format!("{table} group"),
                "give point or group, not both",
            )),
            (None, None) => Err(self.err(
                header,
                &format!("{table} point"),
                "required key is missing: give point = [x, y(, z)] (m) or group = \"name\"",
            )),
            (Some(p), None) => {
                let key = format!("{table} point");
                let (x, n) = self.point(p, &key)?;
                Ok((Place::Point(x, n), self.loc(&p.span(), &key)))
            }
            (None, Some(g)) => {
                let key = format!("{table} group");
                let name = self.non_empty(g, &key)?;
                Ok((Place::Group(name), self.loc(&g.span(), &key)))
            }
        }
    }

    /// A tensor diagonal given as one value (isotropic) or one per mesh dimension: each value
    /// read by `value`, the missing ones copied from the first; and how many were given. `what`
    /// names the quantity and its unit for the message on a wrong count.
    fn diagonal(
        &self,
        k: &Spanned<BcValue>,
        key: &str,
        what: &str,
        value: impl Fn(&Spanned<Quantity>) -> Result<f64, InputError>,
    ) -> Result<([f64; 3], usize), InputError> {
        let values: Vec<Spanned<Quantity>> = match k.get_ref() {
            BcValue::Scalar(q) => vec![Spanned::new(k.span(), q.clone())],
            BcValue::Vector(qs) => qs.clone(),
        };
        if values.is_empty() || values.len() > 3 {
            return Err(self.err(
                &k.span(),
                key,
                format!(
                    "expected one {what} or one per mesh dimension (the diagonal of the tensor), \
                     got {} values",
                    values.len()
                ),
            ));
        }
        let mut out = [0.0; 3];
        for (i, q) in values.iter().enumerate() {
            out[i] = value(q)?;
        }
        for i in values.len()..3 {
            out[i] = out[0];
        }
        Ok((out, values.len()))
    }

    fn non_empty(&self, s: &Spanned<String>, key: &str) -> Result<String, InputError> {
        if s.get_ref().trim().is_empty() {
            Err(self.err(&s.span(), key, "expected a non-empty string"))
        } else {
            Ok(s.get_ref().clone())
        }
    }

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
        let (bcs, fluid_bcs, thermal_bcs) = self.bcs(raw.bc, model, heat)?;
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
        let solver = self.solver(raw.solver, model)?;
        let (out_dir, checkpoint_every) = match raw.output {
            Some(o) => (o.dir, o.checkpoint_every),
            None => (None, None),
        };
        let output = Output {
            dir: match out_dir {
                Some(d) => Some(dir.join(self.non_empty(&d, "[output] dir")?)),
                None => None,
            },
            checkpoint_every: checkpoint_every
                .map(|c| self.checkpoint_every(&c))
                .transpose()?,
        };
        if output.checkpoint_every.is_some() && model != Model::Biot {
            return Err(InputError::new(
                self.path,
                "[output] checkpoint_every: only model = \"biot\" writes checkpoints",
            ));
        }
        let exact = raw.exact.map(|e| self.exact(e)).transpose()?;
        let fracture = match raw.fracture {
            Some(f) => {
                let span = f.span();
                let f = self.fracture(f)?;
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

    fn mesh(&self, m: RawMesh, dir: &Path) -> Result<Mesh, InputError> {
        const KEY: &str = "[mesh] file";
        let file_text = self.non_empty(&m.file, KEY)?;
        let file = dir.join(&file_text);
        let ext = file
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        let format = match ext.as_deref() {
            Some("geo") => MeshFormat::Geo,
            Some("msh") => MeshFormat::Msh,
            _ => {
                return Err(self.err(
                    &m.file.span(),
                    KEY,
                    format!(
                        "expected a .geo or .msh file, got {}",
                        self.lit(&m.file.span())
                    ),
                ))
            }
        };
        if !file.is_file() {
            return Err(self.err(
                &m.file.span(),
                KEY,
                format!("no such file: {}", file.display()),
            ));
        }
        let geo_only = |span: Range<usize>, key: &str| -> Result<(), InputError> {
            if format == MeshFormat::Msh {
                Err(self.err(
                    &span,
                    key,
                    "applies to .geo files only (a .msh is read as it is)",
                ))
            } else {
                Ok(())
            }
        };
        let order = match &m.order {
            Some(o) => {
                geo_only(o.span(), "[mesh] order")?;
                match *o.get_ref() {
                    1 => 1,
                    2 => 2,
                    _ => {
                        return Err(self.err(
                            &o.span(),
                            "[mesh] order",
                            format!("expected 1 or 2, got {}", self.lit(&o.span())),
                        ))
                    }
                }
            }
            None => 2,
        };
        let size_factor = match &m.size_factor {
            Some(q) => {
                geo_only(q.span(), "[mesh] size_factor")?;
                self.positive(q, units::DIMENSIONLESS, "[mesh] size_factor")?
            }
            None => 1.0,
        };
        let mut parameters = Vec::new();
        for (name, q) in m.parameters.iter().flatten() {
            geo_only(q.span(), &format!("[mesh.parameters] {name}"))?;
            parameters.push((name.clone(), q.get_ref().si_unchecked()));
        }
        Ok(Mesh {
            file,
            format,
            order,
            size_factor,
            parameters,
            loc: self.loc(&m.file.span(), KEY),
        })
    }

    fn physics(&self, p: RawPhysics) -> Result<Physics, InputError> {
        let model = match self.choice(&p.model, "[physics] model", "model", &MODELS)? {
            0 => Model::Elasticity,
            _ => Model::Biot,
        };
        let (plane, plane_loc) = match &p.plane {
            Some(s) => {
                self.choice(s, "[physics] plane", "plane", &PLANES)?;
                (Plane::Strain, Some(self.loc(&s.span(), "[physics] plane")))
            }
            None => (Plane::Strain, None),
        };
        let (gravity, gravity_loc) = match &p.gravity {
            Some(g) => {
                const KEY: &str = "[physics] gravity";
                let n = g.get_ref().len();
                if n != 2 && n != 3 {
                    return Err(self.err(
                        &g.span(),
                        KEY,
                        format!("expected 2 or 3 components (m/s^2), got {n}"),
                    ));
                }
                let v = g
                    .get_ref()
                    .iter()
                    .map(|q| self.quantity(q, units::ACCELERATION, KEY))
                    .collect::<Result<Vec<f64>, _>>()?;
                (Some(v), Some(self.loc(&g.span(), KEY)))
            }
            None => (None, None),
        };
        let heat = p.heat.as_ref().is_some_and(|h| *h.get_ref());
        if let (true, Some(h)) = (heat && model != Model::Biot, &p.heat) {
            return Err(self.err(
                &h.span(),
                "[physics] heat",
                biot_only("heat = true (the temperature field) is a key", model),
            ));
        }
        if let (false, Some(s)) = (heat, &p.supg) {
            return Err(self.err(
                &s.span(),
                "[physics] supg",
                heat::heat_only("supg (the stabilisation of advected heat) is a key"),
            ));
        }
        Ok(Physics {
            model,
            plane,
            plane_loc,
            gravity,
            gravity_loc,
            heat,
            supg: p.supg.as_ref().is_none_or(|s| *s.get_ref()),
            loc: self.loc(&p.model.span(), "[physics] model"),
        })
    }

    /// The `[[material]]` tables; `t0` is the initial temperature, if given with `heat`.
    fn materials(
        &self,
        raw: Vec<Spanned<RawMaterial>>,
        model: Model,
        heat: bool,
        t0: Option<f64>,
    ) -> Result<Vec<Material>, InputError> {
        if raw.is_empty() {
            return Err(self.err(
                &(0..0),
                "[[material]]",
                "expected at least one [[material]] table (group, youngs_modulus, poisson_ratio)",
            ));
        }
        let mut out: Vec<Material> = Vec::new();
        let n = raw.len();
        for sm in raw {
            let header = sm.span();
            let m = sm.into_inner();
            let (group, loc) = match &m.group {
                Some(g) => {
                    let name = self.non_empty(g, "[[material]] group")?;
                    let loc = self.loc(&g.span(), "[[material]] group");
                    ((name != "*").then_some(name), loc)
                }
                None => (None, self.loc(&header, "[[material]]")),
            };
            if group.is_none() && n > 1 {
                return Err(InputError::at(
                    self.path,
                    &loc,
                    "a material for all cells (group \"*\" or no group) must be the only \
                     [[material]]; give each material its group",
                ));
            }
            if let Some(prev) = out.iter().find(|p| p.group == group) {
                return Err(InputError::at(
                    self.path,
                    &loc,
                    format!(
                        "duplicated material: group \"{}\" already has a [[material]] at line {}",
                        group.as_deref().unwrap_or("*"),
                        prev.loc.line
                    ),
                ));
            }
            let modulus = match (&m.youngs_modulus, &m.shear_modulus) {
                (Some(e), None) => (
                    self.positive(e, units::PRESSURE, "[[material]] youngs_modulus")?,
                    false,
                ),
                (None, Some(g)) => (
                    self.positive(g, units::PRESSURE, "[[material]] shear_modulus")?,
                    true,
                ),
                (Some(_), Some(g)) => {
                    return Err(self.err(
                        &g.span(),
                        "[[material]] shear_modulus",
                        "give youngs_modulus or shear_modulus, not both (E = 2 G (1 + nu))",
                    ))
                }
                (None, None) => {
                    return Err(self.err(
                        &header,
                        "[[material]] youngs_modulus",
                        "required key is missing (or give shear_modulus; E = 2 G (1 + nu))",
                    ))
                }
            };
            const NU: &str = "[[material]] poisson_ratio";
            let nu = self.quantity(&m.poisson_ratio, units::DIMENSIONLESS, NU)?;
            let span = m.poisson_ratio.span();
            if nu >= 0.5 {
                return Err(self.err(
                    &span,
                    NU,
                    format!(
                        "Poisson ratio must be below 0.5 (incompressible limit), got {}",
                        self.lit(&span)
                    ),
                ));
            }
            if nu <= -1.0 {
                return Err(self.err(
                    &span,
                    NU,
                    format!("Poisson ratio must be above -1, got {}", self.lit(&span)),
                ));
            }
            let youngs_modulus = match modulus {
                (g, true) => 2.0 * g * (1.0 + nu),
                (e, false) => e,
            };
            let density = match &m.density {
                Some(q) => Some(self.non_negative(q, units::DENSITY, "[[material]] density")?),
                None => None,
            };
            let poro = match model {
                Model::Biot => {
                    let k_drained = youngs_modulus / (3.0 * (1.0 - 2.0 * nu));
                    Some(self.poro_material(&m, &header, k_drained, (heat, t0))?)
                }
                Model::Elasticity => {
                    let biot_keys = [
                        ("biot_coefficient", &m.biot_coefficient),
                        ("solid_bulk_modulus", &m.solid_bulk_modulus),
                        ("fluid_bulk_modulus", &m.fluid_bulk_modulus),
                        ("porosity", &m.porosity),
                        ("fluid_viscosity", &m.fluid_viscosity),
                        ("solid_density", &m.solid_density),
                        ("fluid_density", &m.fluid_density),
                    ];
                    let mut given: Vec<(&str, Range<usize>)> = biot_keys
                        .iter()
                        .filter_map(|(k, q)| q.as_ref().map(|q| (*k, q.span())))
                        .collect();
                    if let Some(k) = &m.permeability {
                        given.push(("permeability", k.span()));
                    }
                    if let Some(k) = &m.fluid_table {
                        given.push(("fluid_table", k.span()));
                    }
                    if let Some((k, span)) = given.into_iter().min_by_key(|(_, s)| s.start) {
                        return Err(self.err(
                            &span,
                            &format!("[[material]] {k}"),
                            biot_only(&format!("{k} is a key"), model),
                        ));
                    }
                    None
                }
            };
            let density = match (density, &poro) {
                (Some(rho), _) => rho,
                (None, Some(p)) => {
                    (1.0 - p.porosity) * p.solid_density + p.porosity * p.fluid_density
                }
                (None, None) => 0.0,
            };
            let thermal = self.thermal_material(&m, &header, heat)?;
            out.push(Material {
                group,
                youngs_modulus,
                poisson_ratio: nu,
                density,
                poro,
                thermal,
                loc,
            });
        }
        Ok(out)
    }

    /// The biot keys of a `[[material]]` (at `header`) with drained bulk modulus `k_drained`.
    fn poro_material(
        &self,
        m: &RawMaterial,
        header: &Range<usize>,
        k_drained: f64,
        (heat, t0): (bool, Option<f64>),
    ) -> Result<PoroMaterial, InputError> {
        let required = |q: &Option<Spanned<Quantity>>, key: &str, what: &str| {
            q.clone().ok_or_else(|| {
                self.err(
                    header,
                    &format!("[[material]] {key}"),
                    format!("required for model = \"biot\" ({what})"),
                )
            })
        };
        const POROSITY: &str = "[[material]] porosity";
        let n_q = required(&m.porosity, "porosity", "0 < n < 1")?;
        let n = self.quantity(&n_q, units::DIMENSIONLESS, POROSITY)?;
        if !(n > 0.0 && n < 1.0) {
            return Err(self.err(
                &n_q.span(),
                POROSITY,
                format!("porosity must lie in (0, 1), got {}", self.lit(&n_q.span())),
            ));
        }
        let range = format!("(porosity, 1] = ({}, 1]", sig(n));
        let (biot_coefficient, biot_loc) = match (&m.biot_coefficient, &m.solid_bulk_modulus) {
            (Some(_), Some(ks)) => {
                return Err(self.err(
                    &ks.span(),
                    "[[material]] solid_bulk_modulus",
                    "give biot_coefficient or solid_bulk_modulus, not both (b = 1 - K/K_s)",
                ))
            }
            (None, None) => {
                return Err(self.err(
                    header,
                    "[[material]] biot_coefficient",
                    "required for model = \"biot\" (porosity < b <= 1), or give \
                     solid_bulk_modulus (b = 1 - K/K_s)",
                ))
            }
            (Some(bq), None) => {
                const KEY: &str = "[[material]] biot_coefficient";
                let b = self.quantity(bq, units::DIMENSIONLESS, KEY)?;
                if !(b > n && b <= 1.0) {
                    return Err(self.err(
                        &bq.span(),
                        KEY,
                        format!(
                            "the Biot coefficient must lie in {range}, got {}",
                            self.lit(&bq.span())
                        ),
                    ));
                }
                (b, self.loc(&bq.span(), KEY))
            }
            (None, Some(ks)) => {
                const KEY: &str = "[[material]] solid_bulk_modulus";
                let k_s = self.positive(ks, units::PRESSURE, KEY)?;
                let b = 1.0 - k_drained / k_s;
                if !(b > n && b <= 1.0) {
                    return Err(self.err(
                        &ks.span(),
                        KEY,
                        format!(
                            "the Biot coefficient b = 1 - K/K_s = {} (drained K = {} Pa, K_s = {}) \
                             must lie in {range}: K_s must exceed K/(1 - n) = {} Pa",
                            sig(b),
                            sig(k_drained),
                            self.lit(&ks.span()),
                            sig(k_drained / (1.0 - n))
                        ),
                    ));
                }
                (b, self.loc(&ks.span(), KEY))
            }
        };
        const KW: &str = "[[material]] fluid_bulk_modulus";
        let kw_q = required(&m.fluid_bulk_modulus, "fluid_bulk_modulus", "K_w, Pa")?;
        let fluid_bulk_modulus = self.positive(&kw_q, units::PRESSURE, KW)?;

        const PERM: &str = "[[material]] permeability";
        let Some(k) = &m.permeability else {
            return Err(self.err(
                header,
                PERM,
                "required for model = \"biot\" (m^2: one value, or the diagonal of the tensor \
                 with one value per mesh dimension)",
            ));
        };
        let (permeability, components) = self.diagonal(k, PERM, "permeability (m^2)", |q| {
            let v = self.quantity(q, units::PERMEABILITY, PERM)?;
            if v <= 0.0 {
                return Err(self.err(
                    &q.span(),
                    PERM,
                    format!(
                        "permeability must be positive (m^2), got {}",
                        self.lit(&q.span())
                    ),
                ));
            }
            Ok(v)
        })?;

        // A fluid_table column replaces the constant; the constant is then the table's value at
        // the initial temperature.
        let fluid_table = self.fluid_table(&m.fluid_table, heat, t0)?;
        let (mu_table, rho_table) = match &fluid_table {
            Some(f) => (f.viscosity.as_ref(), f.density.as_ref()),
            None => (None, None),
        };
        let at_t0 = |t: &Table| t.eval(t0.unwrap_or_default()).0;
        let fluid_viscosity = match mu_table {
            Some(t) => {
                self.not_both(&m.fluid_viscosity, "fluid_viscosity", "viscosity")?;
                at_t0(t)
            }
            None => {
                let mu_q = required(&m.fluid_viscosity, "fluid_viscosity", "mu_w, Pa s")?;
                self.positive(&mu_q, units::VISCOSITY, "[[material]] fluid_viscosity")?
            }
        };
        let density = |q: &Option<Spanned<Quantity>>, key: &str| match q {
            Some(q) => self.non_negative(q, units::DENSITY, key),
            None => Ok(0.0),
        };
        let fluid_density = match rho_table {
            Some(t) => {
                self.not_both(&m.fluid_density, "fluid_density", "density")?;
                at_t0(t)
            }
            None => density(&m.fluid_density, "[[material]] fluid_density")?,
        };
        Ok(PoroMaterial {
            biot_coefficient,
            fluid_bulk_modulus,
            porosity: n,
            permeability,
            permeability_components: components,
            fluid_viscosity,
            solid_density: density(&m.solid_density, "[[material]] solid_density")?,
            fluid_density,
            fluid_table,
            biot_loc,
            fluid_bulk_modulus_loc: self.loc(&kw_q.span(), KW),
            permeability_loc: self.loc(&k.span(), PERM),
        })
    }

    fn bcs(
        &self,
        raw: Vec<Spanned<RawBc>>,
        model: Model,
        heat: bool,
    ) -> Result<BcLists, InputError> {
        /// A resolved kind: on the displacement, the pore pressure or the temperature.
        enum Kind {
            Solid(BcKind),
            Fluid(FluidBcKind),
            Thermal(ThermalBcKind),
        }
        let mut out = Vec::new();
        let mut fluid = Vec::new();
        let mut thermal = Vec::new();
        let mut seen: HashMap<(String, &'static str), usize> = HashMap::new();
        for sb in raw {
            let b = sb.into_inner();
            const GROUP: &str = "[[bc]] group";
            let group = self.non_empty(&b.group, GROUP)?;
            let loc = self.loc(&b.group.span(), GROUP);
            let type_index =
                self.choice(&b.kind, "[[bc]] type", "boundary condition type", &BC_TYPES)?;
            let type_name = BC_TYPES[type_index];
            let is_fluid = matches!(type_name, "pore_pressure" | "fluid_flux");
            if is_fluid && model != Model::Biot {
                return Err(self.err(
                    &b.kind.span(),
                    "[[bc]] type",
                    biot_only(&format!("type = \"{type_name}\" is a condition"), model),
                ));
            }
            let is_thermal = matches!(type_name, "temperature" | "heat_flux" | "convection");
            if is_thermal && !heat {
                return Err(self.err(
                    &b.kind.span(),
                    "[[bc]] type",
                    heat::heat_only(&format!("type = \"{type_name}\" is a condition")),
                ));
            }
            if let (false, Some(a)) = (is_thermal, &b.ambient_temperature) {
                return Err(self.err(
                    &a.span(),
                    "[[bc]] ambient_temperature",
                    format!(
                        "not a key of a {type_name} condition (ambient_temperature belongs to \
                         type = \"convection\")"
                    ),
                ));
            }
            let components = [("ux", &b.ux), ("uy", &b.uy), ("uz", &b.uz)];
            let not_for = |key: &str, span: Range<usize>, allowed: &str| {
                self.err(
                    &span,
                    &format!("[[bc]] {key}"),
                    format!(
                        "not a key of a {type_name} condition (its keys: group, type, {allowed}, \
                         function)"
                    ),
                )
            };
            let (kind, component_locs) = if type_name == "displacement" {
                if let Some(v) = &b.value {
                    return Err(not_for("value", v.span(), "ux, uy, uz"));
                }
                let mut values = [None; 3];
                let mut locs = [None, None, None];
                for (i, (name, q)) in components.iter().enumerate() {
                    if let Some(q) = q {
                        let key = format!("[[bc]] {name}");
                        values[i] = Some(self.quantity(q, units::LENGTH, &key)?);
                        locs[i] = Some(self.loc(&q.span(), &key));
                    }
                }
                if values.iter().all(Option::is_none) {
                    return Err(self.err(
                        &b.kind.span(),
                        "[[bc]] type",
                        "a displacement condition needs at least one of ux, uy, uz (m)",
                    ));
                }
                (Kind::Solid(BcKind::Displacement(values)), locs)
            } else {
                for (name, q) in components {
                    if let Some(q) = q {
                        return Err(not_for(name, q.span(), "value"));
                    }
                }
                const VALUE: &str = "[[bc]] value";
                let Some(v) = &b.value else {
                    return Err(self.err(
                        &b.kind.span(),
                        "[[bc]] value",
                        format!(
                            "a {type_name} condition needs a value ({})",
                            match type_name {
                                "pressure" => "value = \"10 MPa\"",
                                "traction" => "value = [\"0 Pa\", \"-1 MPa\"]",
                                "pore_pressure" => "value = \"1 MPa\"",
                                "temperature" => "value = \"80 degC\"",
                                "heat_flux" =>
                                    "value = \"-50 W/m^2\", the outward normal heat flux",
                                "convection" => "value = \"25 W/(m^2 K)\", the film coefficient h",
                                _ => "value = \"1e-6 m/s\", the outward normal Darcy flux",
                            }
                        ),
                    ));
                };
                let vloc = Some(self.loc(&v.span(), VALUE));
                let kind = match (type_name, v.get_ref()) {
                    (_, BcValue::Scalar(q)) if is_thermal => {
                        let q = Spanned::new(v.span(), q.clone());
                        Kind::Thermal(self.thermal_bc(
                            type_name,
                            &b.kind.span(),
                            &q,
                            &b.ambient_temperature,
                        )?)
                    }
                    (_, BcValue::Vector(_)) if is_thermal => {
                        return Err(self.err(
                            &v.span(),
                            VALUE,
                            format!(
                                "expected one value for a {type_name} condition, got {}",
                                self.lit(&v.span())
                            ),
                        ))
                    }
                    ("pressure", BcValue::Scalar(q)) => {
                        let q = Spanned::new(v.span(), q.clone());
                        Kind::Solid(BcKind::Pressure(self.quantity(
                            &q,
                            units::PRESSURE,
                            VALUE,
                        )?))
                    }
                    ("pore_pressure", BcValue::Scalar(q)) => {
                        let q = Spanned::new(v.span(), q.clone());
                        Kind::Fluid(FluidBcKind::PorePressure(self.quantity(
                            &q,
                            units::PRESSURE,
                            VALUE,
                        )?))
                    }
                    ("fluid_flux", BcValue::Scalar(q)) => {
                        let q = Spanned::new(v.span(), q.clone());
                        Kind::Fluid(FluidBcKind::FluidFlux(self.quantity(
                            &q,
                            units::VELOCITY,
                            VALUE,
                        )?))
                    }
                    ("traction", BcValue::Vector(qs)) => {
                        if qs.len() != 2 && qs.len() != 3 {
                            return Err(self.err(
                                &v.span(),
                                VALUE,
                                format!(
                                    "expected a traction vector of 2 or 3 components (Pa), got {}",
                                    qs.len()
                                ),
                            ));
                        }
                        let t = qs
                            .iter()
                            .map(|q| self.quantity(q, units::PRESSURE, VALUE))
                            .collect::<Result<Vec<f64>, _>>()?;
                        Kind::Solid(BcKind::Traction(t))
                    }
                    ("pressure", BcValue::Vector(_)) => {
                        return Err(self.err(
                            &v.span(),
                            VALUE,
                            format!(
                                "expected one pressure (Pa) such as \"10 MPa\", got {} (for a \
                                 vector use type = \"traction\")",
                                self.lit(&v.span())
                            ),
                        ))
                    }
                    ("pore_pressure", BcValue::Vector(_)) => {
                        return Err(self.err(
                            &v.span(),
                            VALUE,
                            format!(
                                "expected one pore pressure (Pa) such as \"1 MPa\", got {}",
                                self.lit(&v.span())
                            ),
                        ))
                    }
                    ("fluid_flux", BcValue::Vector(_)) => {
                        return Err(self.err(
                            &v.span(),
                            VALUE,
                            format!(
                                "expected one outward normal Darcy flux (m/s) such as \
                                 \"1e-6 m/s\", got {}",
                                self.lit(&v.span())
                            ),
                        ))
                    }
                    _ => {
                        return Err(self.err(
                            &v.span(),
                            VALUE,
                            format!(
                                "expected a traction vector (Pa) such as [\"0 Pa\", \"-1 MPa\"], \
                                 got {} (for a normal pressure use type = \"pressure\")",
                                self.lit(&v.span())
                            ),
                        ))
                    }
                };
                (kind, [vloc, None, None])
            };
            let function = self.function(&b.function, "[[bc]]", model)?;
            if let Some(line) = seen.insert((group.clone(), type_name), loc.line) {
                return Err(InputError::at(
                    self.path,
                    &loc,
                    format!(
                        "duplicated boundary condition: group \"{group}\" already has a \
                         {type_name} condition at line {line}"
                    ),
                ));
            }
            match kind {
                Kind::Solid(kind) => out.push(Bc {
                    group,
                    kind,
                    function,
                    loc,
                    component_locs,
                }),
                Kind::Fluid(kind) => fluid.push(Bc {
                    group,
                    kind,
                    function,
                    loc,
                    component_locs,
                }),
                Kind::Thermal(kind) => thermal.push(Bc {
                    group,
                    kind,
                    function,
                    loc,
                    component_locs,
                }),
            }
        }
        Ok((out, fluid, thermal))
    }

    /// `function = { type = ... }` of `table` (`[[bc]]`); `Constant` when absent.
    fn function(
        &self,
        raw: &Option<Spanned<RawFunction>>,
        table: &str,
        model: Model,
    ) -> Result<TimeFunction, InputError> {
        let Some(sf) = raw else {
            return Ok(TimeFunction::Constant);
        };
        let f = sf.get_ref();
        let key = |k: &str| format!("{table} function.{k}");
        let index = self.choice(&f.kind, &key("type"), "time function type", &FUNCTION_TYPES)?;
        let name = FUNCTION_TYPES[index];
        let allowed: &[&str] = match name {
            "constant" => &[],
            "ramp" => &["start", "end"],
            "step" => &["at"],
            _ => &["points"],
        };
        let given = [
            ("start", f.start.as_ref().map(|q| q.span())),
            ("end", f.end.as_ref().map(|q| q.span())),
            ("at", f.at.as_ref().map(|q| q.span())),
            ("points", f.points.as_ref().map(|p| p.span())),
        ];
        for (k, span) in given {
            let Some(span) = span else { continue };
            if !allowed.contains(&k) {
                let keys: String = allowed.iter().map(|a| format!(", {a}")).collect();
                return Err(self.err(
                    &span,
                    &key(k),
                    format!("not a key of a {name} function (its keys: type{keys})"),
                ));
            }
        }
        if name != "constant" && model != Model::Biot {
            return Err(self.err(
                &f.kind.span(),
                &key("type"),
                format!(
                    "a {name} function varies in time, which needs model = \"biot\" (this case \
                     has model = \"{}\", one static solve)",
                    model.as_str()
                ),
            ));
        }
        let time = |q: &Option<Spanned<Quantity>>, k: &str| match q {
            Some(q) => self.quantity(q, units::TIME, &key(k)),
            None => Ok(0.0),
        };
        Ok(match name {
            "constant" => TimeFunction::Constant,
            "ramp" => {
                let start = time(&f.start, "start")?;
                let Some(end_q) = &f.end else {
                    return Err(self.err(
                        &sf.span(),
                        &key("end"),
                        "required for a ramp function (the time it reaches 1, s)",
                    ));
                };
                let end = self.quantity(end_q, units::TIME, &key("end"))?;
                if end <= start {
                    return Err(self.err(
                        &end_q.span(),
                        &key("end"),
                        format!(
                            "expected an end after start = {}, got {}",
                            f.start
                                .as_ref()
                                .map_or_else(|| "0".to_string(), |q| self.lit(&q.span())),
                            self.lit(&end_q.span())
                        ),
                    ));
                }
                TimeFunction::Ramp { start, end }
            }
            "step" => TimeFunction::Step {
                at: time(&f.at, "at")?,
            },
            _ => {
                const HINT: &str = "[time, value] points such as [[0, 0], [\"1 h\", 1.0]]";
                let k = key("points");
                let Some(points) = &f.points else {
                    return Err(self.err(
                        &sf.span(),
                        &k,
                        format!("required for a table function ({HINT})"),
                    ));
                };
                if points.get_ref().len() < 2 {
                    return Err(self.err(
                        &points.span(),
                        &k,
                        format!("expected at least two {HINT}"),
                    ));
                }
                let mut out: Vec<[f64; 2]> = Vec::new();
                let mut prev: Option<&Spanned<Quantity>> = None;
                for p in points.get_ref() {
                    let [t_q, v_q] = p.get_ref().as_slice() else {
                        return Err(self.err(
                            &p.span(),
                            &k,
                            format!("expected a [time, value] pair, got {}", self.lit(&p.span())),
                        ));
                    };
                    let t = self.quantity(t_q, units::TIME, &k)?;
                    let v = self.quantity(v_q, units::DIMENSIONLESS, &k)?;
                    if let (Some(last), Some(prev)) = (out.last(), prev) {
                        if t <= last[0] {
                            return Err(self.err(
                                &t_q.span(),
                                &k,
                                format!(
                                    "times must be strictly increasing: {} does not follow {}",
                                    self.lit(&t_q.span()),
                                    self.lit(&prev.span())
                                ),
                            ));
                        }
                    }
                    out.push([t, v]);
                    prev = Some(t_q);
                }
                TimeFunction::Table(out)
            }
        })
    }

    fn sources(
        &self,
        raw: Vec<Spanned<RawSource>>,
        model: Model,
        heat: bool,
    ) -> Result<Vec<Source>, InputError> {
        let mut out = Vec::new();
        for ss in raw {
            let header = ss.span();
            if model != Model::Biot {
                return Err(self.err(
                    &header,
                    "[[source]]",
                    biot_only("[[source]] is a table", model),
                ));
            }
            let s = ss.into_inner();
            let (place, loc) = self.point_or_group(&s.point, &s.group, "[[source]]", &header)?;
            let rate = self.quantity(&s.rate, units::VOLUME_RATE, "[[source]] rate")?;
            let function = self.function(&s.function, "[[source]]", model)?;
            let (at, components) = match place {
                Place::Point(x, n) => (SourceAt::Point(x), n),
                Place::Group(g) => (SourceAt::Group(g), 0),
            };
            const TEMPERATURE: &str = "[[source]] temperature";
            let temperature = match &s.temperature {
                Some(q) if heat => Some(self.positive(q, units::TEMPERATURE, TEMPERATURE)?),
                Some(q) => {
                    return Err(self.err(
                        &q.span(),
                        TEMPERATURE,
                        heat::heat_only("temperature (of the injected fluid) is a key"),
                    ))
                }
                None => None,
            };
            out.push(Source {
                at,
                rate,
                function,
                temperature,
                components,
                loc,
            });
        }
        Ok(out)
    }

    /// `[initial]`, checked against `physics` (model biot; gravity along -y when there are
    /// gradients, which are along the depth y_ref - y).
    fn initial(&self, si: Spanned<RawInitial>, physics: &Physics) -> Result<Initial, InputError> {
        let header = si.span();
        let model = physics.model;
        if model != Model::Biot {
            return Err(self.err(
                &header,
                "[initial]",
                biot_only("[initial] is a table", model),
            ));
        }
        let i = si.into_inner();
        let value = |q: &Option<Spanned<Quantity>>, dim: Dimension, key: &str| match q {
            Some(q) => self.quantity(q, dim, key),
            None => Ok(0.0),
        };
        let (stress, stress_loc) =
            self.stress_components(&i.stress, units::STRESS, "[initial] stress", "Pa")?;
        const GRADIENT: &str = "[initial] stress_gradient";
        let (stress_gradient, stress_gradient_loc) =
            self.stress_components(&i.stress_gradient, units::FORCE_DENSITY, GRADIENT, "Pa/m")?;
        let initial = Initial {
            pore_pressure: value(&i.pore_pressure, units::PRESSURE, "[initial] pore_pressure")?,
            pore_pressure_gradient: value(
                &i.pore_pressure_gradient,
                units::FORCE_DENSITY,
                "[initial] pore_pressure_gradient",
            )?,
            y_ref: value(&i.y_ref, units::LENGTH, "[initial] y_ref")?,
            stress,
            stress_loc,
            stress_gradient,
            stress_gradient_loc,
            temperature: match &i.temperature {
                Some(q) if physics.heat => {
                    Some(self.positive(q, units::TEMPERATURE, "[initial] temperature")?)
                }
                Some(q) => {
                    return Err(self.err(
                        &q.span(),
                        "[initial] temperature",
                        heat::heat_only("temperature is a key"),
                    ))
                }
                None => None,
            },
            loc: Some(self.loc(&header, "[initial]")),
        };
        // The gradients are along the depth y_ref - y: with gravity along another axis they would
        // build a state out of equilibrium with the model's own weight.
        let tilted = physics
            .gravity
            .as_ref()
            .is_some_and(|g| g.iter().enumerate().any(|(d, &v)| d != 1 && v != 0.0));
        if tilted {
            let gradient = [
                (
                    i.pore_pressure_gradient.as_ref().map(|q| q.span()),
                    initial.pore_pressure_gradient != 0.0,
                    "[initial] pore_pressure_gradient",
                ),
                (
                    i.stress_gradient.as_ref().map(|q| q.span()),
                    initial.stress_gradient.iter().any(|&v| v != 0.0),
                    GRADIENT,
                ),
            ]
            .into_iter()
            .find_map(|(span, nonzero, key)| span.filter(|_| nonzero).map(|s| (s, key)));
            if let Some((span, key)) = gradient {
                return Err(self.err(
                    &span,
                    key,
                    format!(
                        "the in-situ gradients act along the depth y_ref - y (y is up, in 3D too), \
                         but [physics] gravity (line {}) is not along -y",
                        physics.gravity_loc.as_ref().map_or(0, |l| l.line)
                    ),
                ));
            }
        }
        Ok(initial)
    }

    /// A stress-like `[sxx, syy, szz]` or `[sxx, syy, szz, sxy, syz, sxz]` of quantities of
    /// dimension `dim` (`unit` for messages), zero when absent; and its location.
    fn stress_components(
        &self,
        list: &Option<QuantityList>,
        dim: Dimension,
        key: &str,
        unit: &str,
    ) -> Result<([f64; 6], Option<Loc>), InputError> {
        let mut out = [0.0; 6];
        let Some(s) = list else {
            return Ok((out, None));
        };
        let n = s.get_ref().len();
        if n != 3 && n != 6 {
            return Err(self.err(
                &s.span(),
                key,
                format!(
                    "expected [sxx, syy, szz] or [sxx, syy, szz, sxy, syz, sxz] ({unit}), got {n} \
                     components"
                ),
            ));
        }
        for (v, q) in out.iter_mut().zip(s.get_ref()) {
            *v = self.quantity(q, dim, key)?;
        }
        Ok((out, Some(self.loc(&s.span(), key))))
    }

    fn time(
        &self,
        raw: Option<Spanned<RawTime>>,
        physics: &Physics,
    ) -> Result<Option<Time>, InputError> {
        let st = match (raw, physics.model) {
            (None, Model::Elasticity) => return Ok(None),
            (None, Model::Biot) => {
                let loc = Loc {
                    key: "[time]".to_string(),
                    ..physics.loc.clone()
                };
                return Err(InputError::at(
                    self.path,
                    &loc,
                    "required table is missing: model = \"biot\" steps in time (give [time] \
                     t_end and dt)",
                ));
            }
            (Some(t), Model::Elasticity) => {
                return Err(self.err(
                    &t.span(),
                    "[time]",
                    format!(
                        "{}; elasticity is one static solve",
                        biot_only("[time] is a table", physics.model)
                    ),
                ))
            }
            (Some(t), Model::Biot) => t,
        };
        let t = st.into_inner();
        let t_end = self.positive(&t.t_end, units::TIME, "[time] t_end")?;
        const DT: &str = "[time] dt";
        let dt = self.quantity(&t.dt, units::TIME, DT)?;
        if dt <= 0.0 {
            return Err(self.err(
                &t.dt.span(),
                DT,
                format!("dt must be positive, got {}", self.lit(&t.dt.span())),
            ));
        }
        let theta = match &t.theta {
            Some(q) => {
                const KEY: &str = "[time] theta";
                let theta = self.quantity(q, units::DIMENSIONLESS, KEY)?;
                if !(0.5..=1.0).contains(&theta) {
                    return Err(self.err(
                        &q.span(),
                        KEY,
                        format!(
                            "theta must lie in [0.5, 1] (0.5: Crank-Nicolson, 1: backward \
                             Euler), got {}",
                            self.lit(&q.span())
                        ),
                    ));
                }
                theta
            }
            None => 1.0,
        };
        let output_every = match &t.output_every {
            Some(n) => match usize::try_from(*n.get_ref()) {
                Ok(n) if n >= 1 => Some(n),
                _ => {
                    return Err(self.err(
                        &n.span(),
                        "[time] output_every",
                        format!(
                            "expected a number of steps >= 1, got {}",
                            self.lit(&n.span())
                        ),
                    ))
                }
            },
            None => None,
        };
        let mut output_times: Vec<f64> = Vec::new();
        let mut prev: Option<Range<usize>> = None;
        for q in t.output_times.iter().flat_map(|ts| ts.get_ref()) {
            const KEY: &str = "[time] output_times";
            let v = self.quantity(q, units::TIME, KEY)?;
            if !(v > 0.0 && v <= t_end) {
                return Err(self.err(
                    &q.span(),
                    KEY,
                    format!(
                        "expected output times in (0, t_end] = (0, {} s], got {}",
                        sig(t_end),
                        self.lit(&q.span())
                    ),
                ));
            }
            if let (Some(last), Some(p)) = (output_times.last(), &prev) {
                if v <= *last {
                    return Err(self.err(
                        &q.span(),
                        KEY,
                        format!(
                            "output times must be increasing: {} does not follow {}",
                            self.lit(&q.span()),
                            self.lit(p)
                        ),
                    ));
                }
            }
            output_times.push(v);
            prev = Some(q.span());
        }
        let output_every = match output_every {
            None if output_times.is_empty() => Some(1),
            other => other,
        };
        let adapt = self.adapt(&t, t_end, dt)?;
        Ok(Some(Time {
            t_end,
            dt,
            theta,
            output_every,
            output_times,
            adapt,
            loc: self.loc(&t.dt.span(), DT),
        }))
    }

    /// The `[time]` keys of adaptive stepping (`adapt = true`), with `t_end` and the first step
    /// `dt` (s) for the defaults.
    fn adapt(
        &self,
        t: &RawTime,
        t_end: f64,
        dt: f64,
    ) -> Result<Option<crate::timestep::Adapt>, InputError> {
        let keys = [
            ("tolerance", &t.tolerance),
            ("dt_min", &t.dt_min),
            ("dt_max", &t.dt_max),
            ("growth", &t.growth),
            ("cut", &t.cut),
        ];
        if !t.adapt.as_ref().is_some_and(|a| *a.get_ref()) {
            let target = t
                .newton_target
                .as_ref()
                .map(|n| ("newton_target", n.span()));
            let given = keys
                .iter()
                .find_map(|(k, q)| q.as_ref().map(|q| (*k, q.span())));
            if let Some((k, span)) = given.or(target) {
                return Err(self.err(
                    &span,
                    &format!("[time] {k}"),
                    format!("{k} belongs to adaptive time stepping: set [time] adapt = true"),
                ));
            }
            return Ok(None);
        }
        let get = |q: &Option<Spanned<Quantity>>, key: &str, dim, default: f64| match q {
            Some(q) => self.positive(q, dim, &format!("[time] {key}")),
            None => Ok(default),
        };
        let tolerance = get(&t.tolerance, "tolerance", units::DIMENSIONLESS, 1e-3)?;
        let dt_min = get(&t.dt_min, "dt_min", units::TIME, 1e-6 * dt)?;
        let dt_max = get(&t.dt_max, "dt_max", units::TIME, (t_end / 10.0).max(dt))?;
        let growth = get(&t.growth, "growth", units::DIMENSIONLESS, 2.0)?;
        let cut = get(&t.cut, "cut", units::DIMENSIONLESS, 0.5)?;
        let at = |q: &Option<Spanned<Quantity>>| q.as_ref().map_or(0..0, |q| q.span());
        let bad = |key: &str, q: &Option<Spanned<Quantity>>, why: String| {
            let span = match q {
                Some(q) => q.span(),
                None => t.adapt.as_ref().map_or(0..0, |a| a.span()),
            };
            Err(self.err(&span, &format!("[time] {key}"), why))
        };
        if dt_min > dt_max {
            return bad(
                "dt_min",
                &t.dt_min,
                format!(
                    "dt_min = {} s exceeds dt_max = {} s (the default dt_max is t_end / 10)",
                    sig(dt_min),
                    sig(dt_max)
                ),
            );
        }
        if !(dt_min..=dt_max).contains(&dt) {
            return Err(self.err(
                &t.dt.span(),
                "[time] dt",
                format!(
                    "the first step dt = {} s must lie in [dt_min, dt_max] = [{}, {}] s",
                    sig(dt),
                    sig(dt_min),
                    sig(dt_max)
                ),
            ));
        }
        if growth <= 1.0 {
            return bad(
                "growth",
                &t.growth,
                format!("growth must exceed 1, got {}", self.lit(&at(&t.growth))),
            );
        }
        if cut >= 1.0 {
            return bad(
                "cut",
                &t.cut,
                format!("cut must lie in (0, 1), got {}", self.lit(&at(&t.cut))),
            );
        }
        let newton_target = match &t.newton_target {
            None => 10,
            Some(n) => match usize::try_from(*n.get_ref()) {
                Ok(n) if n >= 1 => n,
                _ => {
                    return Err(self.err(
                        &n.span(),
                        "[time] newton_target",
                        format!(
                            "expected a number of iterations >= 1, got {}",
                            self.lit(&n.span())
                        ),
                    ))
                }
            },
        };
        Ok(Some(crate::timestep::Adapt {
            tolerance,
            dt_min,
            dt_max,
            growth,
            cut,
            newton_target,
        }))
    }

    fn probes(
        &self,
        raw: Vec<Spanned<RawProbe>>,
        model: Model,
        heat: bool,
    ) -> Result<Vec<Probe>, InputError> {
        let mut out: Vec<Probe> = Vec::new();
        let mut lines: HashMap<String, usize> = HashMap::new();
        for sp in raw {
            let header = sp.span();
            let p = sp.into_inner();
            const NAME: &str = "[[probe]] name";
            let name = p.name.get_ref();
            let span = p.name.span();
            if name.is_empty()
                || !name
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-'))
            {
                return Err(self.err(
                    &span,
                    NAME,
                    format!(
                        "expected a name of letters, digits, '_' and '-' (it names a \
                         history.csv column), got {}",
                        self.lit(&span)
                    ),
                ));
            }
            if HISTORY_COLUMNS.contains(&name.as_str()) || name.starts_with("crack_length_") {
                return Err(self.err(
                    &span,
                    NAME,
                    format!("\"{name}\" is a history.csv column of its own; choose another name"),
                ));
            }
            let (line, _) = self.position(span.start);
            if let Some(prev) = lines.insert(name.clone(), line) {
                return Err(self.err(
                    &span,
                    NAME,
                    format!("duplicated probe name \"{name}\": already used at line {prev}"),
                ));
            }
            const FIELD: &str = "[[probe]] field";
            let field = match self.choice(&p.field, FIELD, "probe field", &PROBE_FIELDS)? {
                0 => ProbeField::Pressure,
                i @ 1..=3 => ProbeField::Displacement(i - 1),
                i @ 4..=6 => ProbeField::Reaction(i - 4),
                _ => ProbeField::Temperature,
            };
            if field == ProbeField::Temperature && !heat {
                return Err(self.err(
                    &p.field.span(),
                    FIELD,
                    heat::heat_only("field \"temperature\" is a field"),
                ));
            }
            if field == ProbeField::Pressure && model != Model::Biot {
                return Err(self.err(
                    &p.field.span(),
                    FIELD,
                    biot_only("field \"pressure\" is a field", model),
                ));
            }
            let (place, loc) = self.point_or_group(&p.point, &p.group, "[[probe]]", &header)?;
            let reaction = matches!(field, ProbeField::Reaction(_));
            if let (true, Some(point)) = (reaction, &p.point) {
                return Err(self.err(
                    &point.span(),
                    "[[probe]] point",
                    format!(
                        "a {} probe is the total force of the constraints on a facet group: give \
                         group = \"name\", not a point",
                        field.as_str()
                    ),
                ));
            }
            if let Some(k) = &p.kind {
                const KIND: &str = "[[probe]] kind";
                if reaction {
                    return Err(self.err(
                        &k.span(),
                        KIND,
                        format!(
                            "applies to average probes only (a {} probe is the total over its \
                             group)",
                            field.as_str()
                        ),
                    ));
                }
                if matches!(place, Place::Point(..)) {
                    return Err(self.err(
                        &k.span(),
                        KIND,
                        "applies to group probes only (a point probe takes the value at the \
                         point)",
                    ));
                }
                self.choice(k, KIND, "probe kind", &PROBE_KINDS)?;
            }
            let (at, components) = match place {
                Place::Point(x, n) => (ProbeAt::Point(x), n),
                Place::Group(g) if reaction => (ProbeAt::Total(g), 0),
                Place::Group(g) => (ProbeAt::Average(g), 0),
            };
            out.push(Probe {
                name: name.clone(),
                field,
                at,
                components,
                loc,
            });
        }
        Ok(out)
    }

    fn solver(&self, raw: Option<RawSolver>, model: Model) -> Result<Solver, InputError> {
        let (preset, table) = match raw {
            Some(s) => (s.preset, s.petsc),
            None => (None, None),
        };
        let preset = match &preset {
            Some(p) => match self.choice(p, "[solver] preset", "preset", &PRESETS)? {
                0 => Preset::Gamg,
                1 => Preset::Direct,
                _ if model != Model::Biot => {
                    return Err(self.err(
                        &p.span(),
                        "[solver] preset",
                        biot_only(
                            "preset \"fieldsplit\" splits the fields u and p; it is a preset",
                            model,
                        ),
                    ))
                }
                _ => Preset::Fieldsplit,
            },
            None if model == Model::Biot => Preset::Fieldsplit,
            None => Preset::Gamg,
        };
        let mut petsc = Vec::new();
        for (k, v) in table.map(|t| t.0).unwrap_or_default() {
            let name = k.get_ref();
            let key = format!("[solver.petsc] {name}");
            if let Some(stripped) = name.strip_prefix('-') {
                return Err(self.err(
                    &k.span(),
                    &key,
                    format!(
                        "write PETSc option names without the leading dash: {}",
                        stripped.trim_start_matches('-')
                    ),
                ));
            }
            if name.is_empty() || !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
                return Err(self.err(
                    &k.span(),
                    &key,
                    "expected a PETSc option name of letters, digits and '_' (such as ksp_rtol)",
                ));
            }
            let value = match v.get_ref() {
                PetscValue::Bool(false) => continue,
                PetscValue::Bool(true) => None,
                PetscValue::Str(s) if s.is_empty() => None,
                PetscValue::Str(s) => Some(s.clone()),
                PetscValue::Int(i) => Some(i.to_string()),
                PetscValue::Float(f) => Some(format!("{f:?}")),
            };
            petsc.push(PetscOption {
                name: name.clone(),
                value,
                loc: self.loc(&v.span(), &key),
            });
        }
        Ok(Solver { preset, petsc })
    }

    fn exact(&self, se: Spanned<RawExact>) -> Result<Exact, InputError> {
        let header = se.span();
        let e = se.into_inner();
        let kind = self.choice(&e.kind, "[exact] kind", "exact solution kind", &EXACT_KINDS)?;
        let required =
            |q: &Option<Spanned<Quantity>>, key: &str| -> Result<Spanned<Quantity>, InputError> {
                q.clone().ok_or_else(|| {
                    self.err(
                        &header,
                        &format!("[exact] {key}"),
                        format!(
                            "required for kind = \"{}\" (a length, m)",
                            EXACT_KINDS[kind]
                        ),
                    )
                })
            };
        if EXACT_KINDS[kind] == "sneddon" {
            let a = required(&e.half_length, "half_length")?;
            return Ok(Exact::Sneddon(SneddonExact {
                half_length: self.positive(&a, units::LENGTH, "[exact] half_length")?,
                loc: self.loc(&e.kind.span(), "[exact] kind"),
            }));
        }
        if EXACT_KINDS[kind] == "self_weight" {
            let h = required(&e.height, "height")?;
            return Ok(Exact::SelfWeight(SelfWeightExact {
                height: self.positive(&h, units::LENGTH, "[exact] height")?,
                loc: self.loc(&e.kind.span(), "[exact] kind"),
            }));
        }
        let a_q = required(&e.inner_radius, "inner_radius")?;
        let b_q = required(&e.outer_radius, "outer_radius")?;
        let a = self.positive(&a_q, units::LENGTH, "[exact] inner_radius")?;
        let b = self.positive(&b_q, units::LENGTH, "[exact] outer_radius")?;
        if b <= a {
            return Err(self.err(
                &b_q.span(),
                "[exact] outer_radius",
                format!(
                    "expected an outer radius larger than inner_radius = {}, got {}",
                    self.lit(&a_q.span()),
                    self.lit(&b_q.span())
                ),
            ));
        }
        let pressure = |q: &Option<Spanned<Quantity>>, key: &str| match q {
            Some(q) => self.quantity(q, units::PRESSURE, key),
            None => Ok(0.0),
        };
        Ok(Exact::Lame(LameExact {
            inner_radius: a,
            outer_radius: b,
            inner_pressure: pressure(&e.inner_pressure, "[exact] inner_pressure")?,
            outer_pressure: pressure(&e.outer_pressure, "[exact] outer_pressure")?,
            loc: self.loc(&e.kind.span(), "[exact] kind"),
        }))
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

#[cfg(test)]
mod tests;
