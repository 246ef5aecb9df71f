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
//! model = "elasticity"
//! plane = "strain"           # 2D only: "strain" (the default and, for now, the only choice)
//! gravity = [0.0, -9.81]     # optional, m/s^2
//! [[material]]
//! group = "solid"            # physical group of the region ("*" or omitted: all cells)
//! youngs_modulus = "24 GPa"
//! poisson_ratio = 0.2
//! density = "2400 kg/m^3"    # optional, default 0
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
//! [solver]
//! preset = "gamg"            # "gamg" (default) or "direct"
//! [solver.petsc]             # PETSc options without the leading dash
//! ksp_rtol = 1e-10
//! [output]
//! dir = "out"                # default: out/<case name> in the current directory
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
    /// `[[bc]]` in file order.
    pub bcs: Vec<Bc>,
    pub solver: Solver,
    pub output: Output,
    /// `[exact]`, the reference solution, if the case declares one.
    pub exact: Option<Exact>,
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
    /// Linear isotropic elasticity.
    Elasticity,
}

impl Model {
    /// The `model` string of the case file.
    pub fn as_str(&self) -> &'static str {
        match self {
            Model::Elasticity => "elasticity",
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
    /// Location of `model`.
    pub loc: Loc,
}

/// `[[material]]`: linear isotropic elastic solid.
#[derive(Debug, Clone, PartialEq)]
pub struct Material {
    /// Physical group of the cells; `None` means all cells (`"*"` or omitted).
    pub group: Option<String>,
    /// E, Pa (> 0).
    pub youngs_modulus: f64,
    /// nu, -1 < nu < 0.5.
    pub poisson_ratio: f64,
    /// rho, kg/m^3 (>= 0, default 0).
    pub density: f64,
    /// Location of `group` (or of the `[[material]]` header when there is no group).
    pub loc: Loc,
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

/// `[[bc]]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Bc {
    /// Physical group name.
    pub group: String,
    pub kind: BcKind,
    /// Location of `group`.
    pub loc: Loc,
    /// Displacement: locations of ux, uy, uz when given. Others: `[Some(value), None, None]`.
    pub component_locs: [Option<Loc>; 3],
}

/// Solver presets.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Preset {
    /// CG + GAMG with the rigid-body near-null space.
    Gamg,
    /// MUMPS LU.
    Direct,
}

impl Preset {
    /// The `preset` string of the case file.
    pub fn as_str(&self) -> &'static str {
        match self {
            Preset::Gamg => "gamg",
            Preset::Direct => "direct",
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
}

/// `[exact]`: a closed-form reference solution.
#[derive(Debug, Clone, PartialEq)]
pub enum Exact {
    Lame(LameExact),
    SelfWeight(SelfWeightExact),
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
        let src = Source { path, text, index };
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
    /// [`Case::check_dimension`]). Materials need a cell group, pressure and traction a facet group.
    pub fn check_groups(&self, available: &[(String, usize)]) -> Result<(), InputError> {
        let Some(mesh_dim) = available.iter().map(|g| g.1).max() else {
            if let Some(m) = self.materials.iter().find(|m| m.group.is_some()) {
                return Err(self.error_at(&m.loc, "the mesh has no physical groups"));
            }
            if let Some(b) = self.bcs.first() {
                return Err(self.error_at(&b.loc, "the mesh has no physical groups"));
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
        Ok(())
    }

    /// Checks what depends on the mesh dimension (2 or 3): `plane` only in 2D, the number of
    /// gravity and traction components, no uz in 2D.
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
        Ok(())
    }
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
    /// `[solver]`, optional.
    solver: Option<RawSolver>,
    /// `[output]`, optional.
    output: Option<RawOutput>,
    /// `[exact]`, optional.
    exact: Option<Spanned<RawExact>>,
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
    /// `"elasticity"`.
    model: Spanned<String>,
    /// 2D only: `"strain"` (default; plane stress is not available yet).
    plane: Option<Spanned<String>>,
    /// Gravity vector, m/s^2, one component per mesh dimension.
    gravity: Option<Spanned<Vec<Spanned<Quantity>>>>,
}

/// `[[material]]`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMaterial {
    /// Physical group name of the cells; `"*"` or omitted: all cells.
    group: Option<Spanned<String>>,
    /// Young's modulus E, Pa, > 0.
    youngs_modulus: Spanned<Quantity>,
    /// Poisson's ratio nu, dimensionless, -1 < nu < 0.5.
    poisson_ratio: Spanned<Quantity>,
    /// Density rho, kg/m^3, >= 0 (default 0).
    density: Option<Spanned<Quantity>>,
}

/// `[[bc]]`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawBc {
    /// Physical group name of the boundary.
    group: Spanned<String>,
    /// `"displacement"`, `"pressure"` or `"traction"`.
    #[serde(rename = "type")]
    kind: Spanned<String>,
    /// displacement: x component, m.
    ux: Option<Spanned<Quantity>>,
    /// displacement: y component, m.
    uy: Option<Spanned<Quantity>>,
    /// displacement: z component, m.
    uz: Option<Spanned<Quantity>>,
    /// pressure: normal pressure, Pa, pushing into the body. traction: vector, Pa.
    value: Option<Spanned<BcValue>>,
}

/// `[solver]`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSolver {
    /// `"gamg"` (CG + GAMG with rigid-body near-null space, default) or `"direct"` (MUMPS).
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
}

/// A `value`: one quantity or an array of them.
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
                let label = match (inline, header.is_empty()) {
                    (true, false) => format!("{header} {key}"),
                    _ => format!("[{path}]"),
                };
                out.push(Entry {
                    key_span: Some(k.span()),
                    value_span: v.span(),
                    label,
                });
                walk(text, t, &format!("[{path}]"), &path, out);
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
                let label = if header.is_empty() {
                    key.to_string()
                } else {
                    format!("{header} {key}")
                };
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

fn contains(r: &Range<usize>, s: &Range<usize>) -> bool {
    r.start <= s.start && s.end <= r.end
}

const TOP_TABLES: [&str; 8] = [
    "case", "mesh", "physics", "material", "bc", "solver", "output", "exact",
];

struct Source<'a> {
    path: &'a Path,
    text: &'a str,
    index: Vec<Entry>,
}

impl Source<'_> {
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

const MODELS: [&str; 1] = ["elasticity"];
const PLANES: [&str; 1] = ["strain"];
const BC_TYPES: [&str; 3] = ["displacement", "pressure", "traction"];
const PRESETS: [&str; 2] = ["gamg", "direct"];
const EXACT_KINDS: [&str; 2] = ["lame", "self_weight"];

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

impl Source<'_> {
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
        let materials = self.materials(raw.material)?;
        let bcs = self.bcs(raw.bc)?;
        let solver = self.solver(raw.solver)?;
        let output = Output {
            dir: match raw.output.and_then(|o| o.dir) {
                Some(d) => Some(dir.join(self.non_empty(&d, "[output] dir")?)),
                None => None,
            },
        };
        let exact = raw.exact.map(|e| self.exact(e)).transpose()?;
        Ok(Case {
            path: self.path.to_path_buf(),
            dir,
            name,
            description,
            mesh,
            physics,
            materials,
            bcs,
            solver,
            output,
            exact,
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
        self.choice(&p.model, "[physics] model", "model", &MODELS)?;
        let model = Model::Elasticity;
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
        Ok(Physics {
            model,
            plane,
            plane_loc,
            gravity,
            gravity_loc,
            loc: self.loc(&p.model.span(), "[physics] model"),
        })
    }

    fn materials(&self, raw: Vec<Spanned<RawMaterial>>) -> Result<Vec<Material>, InputError> {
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
            let youngs_modulus = self.positive(
                &m.youngs_modulus,
                units::PRESSURE,
                "[[material]] youngs_modulus",
            )?;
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
            let density = match &m.density {
                Some(q) => {
                    let key = "[[material]] density";
                    let rho = self.quantity(q, units::DENSITY, key)?;
                    if rho < 0.0 {
                        return Err(self.err(
                            &q.span(),
                            key,
                            format!(
                                "expected a non-negative density (kg/m^3), got {}",
                                self.lit(&q.span())
                            ),
                        ));
                    }
                    rho
                }
                None => 0.0,
            };
            out.push(Material {
                group,
                youngs_modulus,
                poisson_ratio: nu,
                density,
                loc,
            });
        }
        Ok(out)
    }

    fn bcs(&self, raw: Vec<Spanned<RawBc>>) -> Result<Vec<Bc>, InputError> {
        let mut out = Vec::new();
        let mut seen: HashMap<(String, &'static str), usize> = HashMap::new();
        for sb in raw {
            let b = sb.into_inner();
            const GROUP: &str = "[[bc]] group";
            let group = self.non_empty(&b.group, GROUP)?;
            let loc = self.loc(&b.group.span(), GROUP);
            let type_index =
                self.choice(&b.kind, "[[bc]] type", "boundary condition type", &BC_TYPES)?;
            let type_name = BC_TYPES[type_index];
            let components = [("ux", &b.ux), ("uy", &b.uy), ("uz", &b.uz)];
            let not_for = |key: &str, span: Range<usize>, allowed: &str| {
                self.err(
                    &span,
                    &format!("[[bc]] {key}"),
                    format!(
                        "not a key of a {type_name} condition (its keys: group, type, {allowed})"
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
                (BcKind::Displacement(values), locs)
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
                            if type_name == "pressure" {
                                "value = \"10 MPa\""
                            } else {
                                "value = [\"0 Pa\", \"-1 MPa\"]"
                            }
                        ),
                    ));
                };
                let vloc = Some(self.loc(&v.span(), VALUE));
                let kind = match (type_name, v.get_ref()) {
                    ("pressure", BcValue::Scalar(q)) => {
                        let q = Spanned::new(v.span(), q.clone());
                        BcKind::Pressure(self.quantity(&q, units::PRESSURE, VALUE)?)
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
                        BcKind::Traction(t)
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
            out.push(Bc {
                group,
                kind,
                loc,
                component_locs,
            });
        }
        Ok(out)
    }

    fn solver(&self, raw: Option<RawSolver>) -> Result<Solver, InputError> {
        let (preset, table) = match raw {
            Some(s) => (s.preset, s.petsc),
            None => (None, None),
        };
        let preset = match &preset {
            Some(p) => match self.choice(p, "[solver] preset", "preset", &PRESETS)? {
                0 => Preset::Gamg,
                _ => Preset::Direct,
            },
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
