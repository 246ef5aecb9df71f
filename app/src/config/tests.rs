use super::doc::sig;
use super::*;
use std::fs;
use tempfile::TempDir;

const FULL: &str = r#"# A full case.
[case]
name = "lame-2d"
description = "quarter annulus"

[mesh]
file = "annulus.geo"
order = 1
size_factor = 0.5

[mesh.parameters]
h = 0.1
n = "3 mm"

[physics]
model = "elasticity"
plane = "strain"
gravity = [0.0, "-9.81 m/s^2"]

[[material]]
group = "solid"
youngs_modulus = "24 GPa"
poisson_ratio = 0.2
density = "2.4 g/cm^3"

[[bc]]
group = "x0"
type = "displacement"
ux = 0.0

[[bc]]
group = "y0"
type = "displacement"
uy = "1 mm"

[[bc]]
group = "inner"
type = "pressure"
value = "10 MPa"

[[bc]]
group = "top"
type = "traction"
value = ["0 Pa", "-1 MPa"]

[solver]
preset = "direct"

[solver.petsc]
ksp_rtol = 1e-10
ksp_monitor = ""
pc_type = "hypre"
ksp_max_it = 200
log_view = true
ksp_view = false

[output]
dir = "results"

[exact]
kind = "lame"
inner_radius = "1 m"
outer_radius = "200 cm"
inner_pressure = "10 MPa"
outer_pressure = 0.0
"#;

const MINIMAL: &str = r#"[mesh]
file = "annulus.geo"

[physics]
model = "elasticity"

[[material]]
youngs_modulus = 1e9
poisson_ratio = 0.25

[[bc]]
group = "x0"
type = "displacement"
ux = 0
"#;

/// Writes `text` as `<tmp>/mycase/case.toml` next to empty annulus.geo and mesh.msh files.
fn write_case(text: &str) -> (TempDir, PathBuf) {
    let tmp = TempDir::new().unwrap();
    let dir = tmp.path().join("mycase");
    fs::create_dir(&dir).unwrap();
    fs::write(dir.join("annulus.geo"), "// geometry\n").unwrap();
    fs::write(dir.join("mesh.msh"), "").unwrap();
    let path = dir.join("case.toml");
    fs::write(&path, text).unwrap();
    (tmp, path)
}

fn load(text: &str) -> Result<Case, InputError> {
    let (_tmp, path) = write_case(text);
    Case::load(&path)
}

/// The 1-based line of the first line containing `needle`.
fn line_of(text: &str, needle: &str) -> usize {
    text.lines()
        .position(|l| l.contains(needle))
        .unwrap_or_else(|| panic!("{needle:?} not in the text"))
        + 1
}

/// Loads `text`, expects an error, checks it is one line naming case.toml at `line` and `key`.
#[track_caller]
fn expect_error(text: &str, line: usize, key: &str, fragments: &[&str]) -> String {
    let e = load(text).expect_err("the case should be rejected");
    let msg = e.to_string();
    assert!(!msg.contains('\n'), "not one line: {msg}");
    assert!(msg.contains("case.toml:"), "no file name: {msg}");
    assert_eq!(e.line, Some(line), "wrong line: {msg}");
    assert!(
        msg.contains(&format!("case.toml:{line}:")),
        "no line {line}: {msg}"
    );
    assert!(msg.contains(key), "no key {key:?}: {msg}");
    for f in fragments {
        assert!(msg.contains(f), "no {f:?} in: {msg}");
    }
    msg
}

/// `FULL` with the line containing `from` replaced by `to`.
fn full_with(from: &str, to: &str) -> String {
    assert!(FULL.contains(from), "{from:?} not in FULL");
    FULL.replacen(from, to, 1)
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * a.abs().max(b.abs())
}

#[test]
fn full_case_resolves_to_si() {
    let (_tmp, path) = write_case(FULL);
    let case = Case::load(&path).unwrap_or_else(|e| panic!("{e}"));
    let dir = path.parent().unwrap();
    assert_eq!(case.name, "lame-2d");
    assert_eq!(case.description.as_deref(), Some("quarter annulus"));
    assert_eq!(case.dir, dir);
    assert_eq!(case.mesh.file, dir.join("annulus.geo"));
    assert_eq!(case.mesh.format, MeshFormat::Geo);
    assert_eq!(case.mesh.order, 1);
    assert_eq!(case.mesh.size_factor, 0.5);
    assert_eq!(
        case.mesh.parameters,
        vec![("h".to_string(), 0.1), ("n".to_string(), 3e-3)]
    );
    assert_eq!(case.mesh.loc.line, line_of(FULL, "annulus.geo"));
    assert_eq!(case.mesh.loc.key, "[mesh] file");

    assert_eq!(case.physics.model, Model::Elasticity);
    assert_eq!(case.physics.plane, Plane::Strain);
    assert_eq!(case.physics.gravity, Some(vec![0.0, -9.81]));

    assert_eq!(case.materials.len(), 1);
    let m = &case.materials[0];
    assert_eq!(m.group.as_deref(), Some("solid"));
    assert_eq!(m.youngs_modulus, 24e9);
    assert_eq!(m.poisson_ratio, 0.2);
    assert!(close(m.density, 2400.0), "{}", m.density);
    assert_eq!(m.loc.line, line_of(FULL, "\"solid\""));

    assert_eq!(case.bcs.len(), 4);
    assert_eq!(case.bcs[0].group, "x0");
    assert_eq!(
        case.bcs[0].kind,
        BcKind::Displacement([Some(0.0), None, None])
    );
    assert_eq!(case.bcs[0].loc.line, line_of(FULL, "\"x0\""));
    assert_eq!(
        case.bcs[1].kind,
        BcKind::Displacement([None, Some(1e-3), None])
    );
    assert_eq!(
        case.bcs[2].kind,
        BcKind::Pressure(BoundaryPressure::Uniform(10e6))
    );
    assert_eq!(case.bcs[3].kind, BcKind::Traction(vec![0.0, -1e6]));
    assert_eq!(case.bcs[3].kind.type_name(), "traction");

    assert_eq!(case.solver.preset, Preset::Direct);
    assert_eq!(
        case.petsc_options(),
        vec![
            ("-ksp_rtol".to_string(), Some("1e-10".to_string())),
            ("-ksp_monitor".to_string(), None),
            ("-pc_type".to_string(), Some("hypre".to_string())),
            ("-ksp_max_it".to_string(), Some("200".to_string())),
            ("-log_view".to_string(), None),
        ]
    );
    assert_eq!(case.solver.petsc[0].name, "ksp_rtol");
    assert_eq!(case.solver.petsc[0].loc.line, line_of(FULL, "ksp_rtol"));

    assert_eq!(case.output.dir, Some(dir.join("results")));
    assert_eq!(case.output_dir(None), dir.join("results"));
    assert_eq!(
        case.output_dir(Some(Path::new("elsewhere"))),
        PathBuf::from("elsewhere")
    );

    let Some(Exact::Lame(l)) = &case.exact else {
        panic!("no exact solution")
    };
    assert_eq!(
        (
            l.inner_radius,
            l.outer_radius,
            l.inner_pressure,
            l.outer_pressure
        ),
        (1.0, 2.0, 10e6, 0.0)
    );

    let groups: Vec<(String, usize)> =
        [("solid", 2), ("x0", 1), ("y0", 1), ("inner", 1), ("top", 1)]
            .iter()
            .map(|(n, d)| (n.to_string(), *d))
            .collect();
    case.check_groups(&groups).unwrap();
}

#[test]
fn minimal_case_defaults() {
    let case = load(MINIMAL).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(case.name, "mycase");
    assert_eq!(case.mesh.order, 2);
    assert_eq!(case.mesh.size_factor, 1.0);
    assert_eq!(case.physics.plane, Plane::Strain);
    assert_eq!(case.physics.gravity, None);
    assert_eq!(case.materials[0].group, None);
    assert_eq!(case.materials[0].density, 0.0);
    assert_eq!(case.solver.preset, Preset::Gamg);
    assert!(case.petsc_options().is_empty());
    assert_eq!(case.output_dir(None), PathBuf::from("out/mycase"));
    assert!(case.exact.is_none());
    case.check_groups(&[("x0".into(), 2), ("x0".into(), 1)])
        .unwrap();
    case.check_dimension(3).unwrap();
}

#[test]
fn repository_cases_load() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../cases");
    for name in ["lame-2d", "lame-3d"] {
        let path = root.join(name).join("case.toml");
        if !path.exists() {
            continue;
        }
        let case = Case::load(&path).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(case.name, name);
        assert_eq!(case.materials[0].youngs_modulus, 24e9);
        assert!(matches!(case.exact, Some(Exact::Lame(_))));
    }
}

#[test]
fn every_repository_case_loads() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../cases");
    let Ok(entries) = fs::read_dir(&root) else {
        return;
    };
    for entry in entries.flatten() {
        let path = entry.path().join("case.toml");
        if path.exists() {
            Case::load(&path).unwrap_or_else(|e| panic!("{e}"));
        }
    }
}

#[test]
fn malformed_toml() {
    let text = full_with("pc_type = \"hypre\"", "pc_type = \"hypre");
    expect_error(
        &text,
        line_of(&text, "pc_type"),
        "pc_type",
        &["invalid TOML"],
    );
    let text = full_with("[physics]", "[physics");
    expect_error(
        &text,
        line_of(&text, "[physics"),
        "[physics",
        &["invalid TOML"],
    );
    let text = full_with("order = 1", "order = 1\norder = 2");
    expect_error(
        &text,
        line_of(&text, "order = 2"),
        "order",
        &["duplicate key"],
    );
}

#[test]
fn unknown_key() {
    let text = full_with("order = 1", "order = 1\nsize = 3");
    let msg = expect_error(
        &text,
        line_of(&text, "size = 3"),
        "[mesh] size",
        &["unknown key `size`", "file", "order", "size_factor"],
    );
    assert!(msg.contains("expected one of"), "{msg}");
    let text = full_with("ux = 0.0", "ux = 0.0\nuxx = 1");
    expect_error(
        &text,
        line_of(&text, "uxx"),
        "[[bc]] uxx",
        &["unknown key `uxx`"],
    );
    let text = full_with("[output]", "[outputs]");
    expect_error(
        &text,
        line_of(&text, "[outputs]"),
        "[outputs]",
        &["unknown key"],
    );
}

#[test]
fn wrong_type() {
    let text = full_with("file = \"annulus.geo\"", "file = 3");
    expect_error(
        &text,
        line_of(&text, "file = 3"),
        "[mesh] file",
        &["invalid type: integer `3`, expected a string"],
    );
    let text = full_with("order = 1", "order = \"two\"");
    expect_error(
        &text,
        line_of(&text, "order ="),
        "[mesh] order",
        &["expected an integer"],
    );
    let text = full_with("youngs_modulus = \"24 GPa\"", "youngs_modulus = true");
    expect_error(
        &text,
        line_of(&text, "youngs_modulus"),
        "[[material]] youngs_modulus",
        &["expected a number (SI) or a string with a unit"],
    );
    let text = full_with("gravity = [0.0, \"-9.81 m/s^2\"]", "gravity = 9.81");
    expect_error(
        &text,
        line_of(&text, "gravity"),
        "[physics] gravity",
        &["expected an array"],
    );
    let text = full_with("[mesh]\n", "mesh = 3\n[meshx]\n");
    let e = load(&text).unwrap_err().to_string();
    assert!(e.contains("mesh") && !e.contains("RawMesh"), "{e}");
}

#[test]
fn negative_youngs_modulus() {
    let text = full_with("\"24 GPa\"", "\"-3 GPa\"");
    expect_error(
        &text,
        line_of(&text, "youngs_modulus"),
        "[[material]] youngs_modulus",
        &["expected a positive pressure (Pa), got \"-3 GPa\""],
    );
    let text = full_with("\"24 GPa\"", "0");
    expect_error(
        &text,
        line_of(&text, "youngs_modulus"),
        "youngs_modulus",
        &["got 0"],
    );
}

#[test]
fn poisson_ratio_limits() {
    let text = full_with("poisson_ratio = 0.2", "poisson_ratio = 0.5");
    expect_error(
        &text,
        line_of(&text, "poisson_ratio"),
        "[[material]] poisson_ratio",
        &["Poisson ratio must be below 0.5 (incompressible limit), got 0.5"],
    );
    let text = full_with("poisson_ratio = 0.2", "poisson_ratio = -1");
    expect_error(
        &text,
        line_of(&text, "poisson_ratio"),
        "poisson_ratio",
        &["above -1"],
    );
    let text = full_with("poisson_ratio = 0.2", "poisson_ratio = \"0.2 m\"");
    expect_error(
        &text,
        line_of(&text, "poisson_ratio"),
        "poisson_ratio",
        &["dimensionless"],
    );
}

#[test]
fn missing_mesh_table_and_keys() {
    let text = MINIMAL.replace("[mesh]\nfile = \"annulus.geo\"\n", "");
    expect_error(&text, 1, "[mesh]", &["required table is missing"]);
    let text = MINIMAL.replace("poisson_ratio = 0.25\n", "");
    expect_error(
        &text,
        line_of(&text, "[[material]]"),
        "[[material]] poisson_ratio",
        &["required key is missing"],
    );
    let text = MINIMAL.replace("model = \"elasticity\"\n", "");
    expect_error(
        &text,
        line_of(&text, "[physics]"),
        "[physics] model",
        &["missing"],
    );
}

#[test]
fn bad_unit_dimension_and_unknown_unit() {
    let text = full_with("value = \"10 MPa\"", "value = \"33 mm\"");
    expect_error(
        &text,
        line_of(&text, "\"33 mm\""),
        "[[bc]] value",
        &["expected a pressure (Pa), got \"33 mm\" (a length)"],
    );
    let text = full_with("density = \"2.4 g/cm^3\"", "density = \"2.4 GPa\"");
    expect_error(
        &text,
        line_of(&text, "density"),
        "[[material]] density",
        &["expected a density"],
    );
    let text = full_with("\"-1 MPa\"]", "\"-1 mm\"]");
    expect_error(
        &text,
        line_of(&text, "\"-1 mm\""),
        "[[bc]] value",
        &["(a length)"],
    );
    let text = full_with("ux = 0.0", "ux = \"1 MPa\"");
    expect_error(
        &text,
        line_of(&text, "ux ="),
        "[[bc]] ux",
        &["expected a length (m)"],
    );
    let text = full_with("\"24 GPa\"", "\"24 GPascal\"");
    expect_error(
        &text,
        line_of(&text, "youngs_modulus"),
        "[[material]] youngs_modulus",
        &["unknown unit `GPascal`"],
    );
    let text = full_with("inner_radius = \"1 m\"", "inner_radius = \"1 degC\"");
    expect_error(
        &text,
        line_of(&text, "inner_radius"),
        "[exact] inner_radius",
        &["a length"],
    );
}

#[test]
fn duplicated_bc() {
    let text = full_with(
        "[solver]\n",
        "[[bc]]\ngroup = \"inner\"\ntype = \"pressure\"\nvalue = 1\n\n[solver]\n",
    );
    let second = text
        .lines()
        .enumerate()
        .filter(|(_, l)| l.contains("\"inner\""))
        .nth(1)
        .unwrap()
        .0
        + 1;
    expect_error(
        &text,
        second,
        "[[bc]] group",
        &[
            "duplicated",
            "\"inner\"",
            &format!("line {}", line_of(FULL, "\"inner\"")),
        ],
    );
    // The same group with another type is fine.
    let text = full_with(
        "[solver]\n",
        "[[bc]]\ngroup = \"inner\"\ntype = \"displacement\"\nux = 0\n\n[solver]\n",
    );
    load(&text).unwrap();
}

#[test]
fn absent_group() {
    let case = load(FULL).unwrap();
    let groups: Vec<(String, usize)> = vec![
        ("solid".into(), 2),
        ("x0".into(), 1),
        ("y0".into(), 1),
        ("inner".into(), 1),
    ];
    let e = case.check_groups(&groups).unwrap_err();
    let msg = e.to_string();
    assert_eq!(e.line, Some(line_of(FULL, "\"top\"")), "{msg}");
    assert!(
        msg.contains(&format!("case.toml:{}:", line_of(FULL, "\"top\""))),
        "{msg}"
    );
    assert!(msg.contains("[[bc]] group"), "{msg}");
    assert!(msg.contains("group \"top\" is not in the mesh"), "{msg}");
    assert!(
        msg.contains("\"inner\" (1D)") && msg.contains("\"solid\" (2D)"),
        "{msg}"
    );

    let groups: Vec<(String, usize)> = vec![("rock".into(), 2), ("x0".into(), 1)];
    let e = case.check_groups(&groups).unwrap_err();
    assert_eq!(e.line, Some(line_of(FULL, "\"solid\"")));
    assert!(e.to_string().contains("[[material]] group"), "{e}");

    // A material on a boundary group, a pressure on a cell group.
    let mut groups: Vec<(String, usize)> =
        [("solid", 1), ("x0", 1), ("y0", 1), ("inner", 1), ("top", 1)]
            .iter()
            .map(|(n, d)| (n.to_string(), *d))
            .collect();
    groups.push(("cells".into(), 2));
    let e = case.check_groups(&groups).unwrap_err();
    assert!(e.to_string().contains("needs a 2D cell group"), "{e}");
    groups[0].1 = 2;
    groups[3].1 = 2;
    let e = case.check_groups(&groups).unwrap_err();
    assert!(e.to_string().contains("needs a 1D boundary group"), "{e}");
}

#[test]
fn dimension_checks() {
    let case = load(FULL).unwrap();
    let e = case.check_dimension(3).unwrap_err();
    assert_eq!(e.line, Some(line_of(FULL, "plane =")), "{e}");
    let text = full_with("plane = \"strain\"\n", "");
    let case = load(&text).unwrap();
    let e = case.check_dimension(3).unwrap_err();
    assert_eq!(e.line, Some(line_of(&text, "gravity")), "{e}");
    assert!(e.to_string().contains("expected 3 components"), "{e}");
    let text = full_with("ux = 0.0", "ux = 0.0\nuz = 0.0");
    let case = load(&text).unwrap();
    let e = case.check_dimension(2).unwrap_err();
    assert_eq!(e.line, Some(line_of(&text, "uz =")), "{e}");
}

#[test]
fn choices_list_the_allowed() {
    let text = full_with("model = \"elasticity\"", "model = \"thermo\"");
    expect_error(
        &text,
        line_of(&text, "model"),
        "[physics] model",
        &["unknown model \"thermo\"", "\"elasticity\", \"biot\""],
    );
    let text = full_with("preset = \"direct\"", "preset = \"ilu\"");
    expect_error(
        &text,
        line_of(&text, "preset"),
        "[solver] preset",
        &["\"gamg\"", "\"direct\"", "\"fieldsplit\""],
    );
    let text = full_with("type = \"pressure\"", "type = \"flux\"");
    expect_error(
        &text,
        line_of(&text, "\"flux\""),
        "[[bc]] type",
        &["\"displacement\", \"pressure\", \"traction\", \"pore_pressure\", \"fluid_flux\""],
    );
    let text = full_with("plane = \"strain\"", "plane = \"axi\"");
    expect_error(
        &text,
        line_of(&text, "plane"),
        "[physics] plane",
        &["\"strain\""],
    );
    let text = full_with("kind = \"lame\"", "kind = \"griffith\"");
    expect_error(
        &text,
        line_of(&text, "kind"),
        "[exact] kind",
        &["\"lame\"", "\"sneddon\""],
    );
}

#[test]
fn bc_shape_errors() {
    let text = full_with("ux = 0.0\n", "");
    expect_error(
        &text,
        line_of(FULL, "type = \"displacement\""),
        "[[bc]] type",
        &["at least one of ux, uy, uz"],
    );
    let text = full_with("value = \"10 MPa\"", "value = \"10 MPa\"\nux = 7");
    expect_error(
        &text,
        line_of(&text, "ux = 7"),
        "[[bc]] ux",
        &["not a key of a pressure"],
    );
    let text = full_with("value = \"10 MPa\"", "value = [1, 2]");
    expect_error(
        &text,
        line_of(&text, "[1, 2]"),
        "[[bc]] value",
        &["traction"],
    );
    let text = full_with("value = [\"0 Pa\", \"-1 MPa\"]", "value = \"1 MPa\"");
    expect_error(
        &text,
        line_of(&text, "\"1 MPa\""),
        "[[bc]] value",
        &["vector"],
    );
    let text = full_with("value = [\"0 Pa\", \"-1 MPa\"]", "value = [1]");
    expect_error(&text, line_of(&text, "[1]"), "[[bc]] value", &["2 or 3"]);
    let text = full_with("value = \"10 MPa\"\n", "");
    expect_error(
        &text,
        line_of(&text, "type = \"pressure\""),
        "[[bc]] value",
        &["needs a value"],
    );
}

#[test]
fn mesh_errors() {
    let text = full_with("size_factor = 0.5", "size_factor = -1");
    expect_error(
        &text,
        line_of(&text, "size_factor"),
        "[mesh] size_factor",
        &["expected a positive dimensionless, got -1"],
    );
    let text = full_with("order = 1", "order = 3");
    expect_error(
        &text,
        line_of(&text, "order"),
        "[mesh] order",
        &["expected 1 or 2, got 3"],
    );
    let text = full_with("annulus.geo", "missing.geo");
    expect_error(
        &text,
        line_of(&text, "missing.geo"),
        "[mesh] file",
        &["no such file", "missing.geo"],
    );
    let text = full_with("annulus.geo", "annulus.stl");
    expect_error(
        &text,
        line_of(&text, "annulus.stl"),
        "[mesh] file",
        &[".geo or .msh"],
    );
    let text = full_with("annulus.geo", "mesh.msh");
    expect_error(
        &text,
        line_of(&text, "order"),
        "[mesh] order",
        &[".geo files only"],
    );
    let text = MINIMAL.replace("annulus.geo", "mesh.msh");
    assert_eq!(load(&text).unwrap().mesh.format, MeshFormat::Msh);
}

#[test]
fn exact_errors() {
    let text = full_with("outer_radius = \"200 cm\"", "outer_radius = \"50 cm\"");
    expect_error(
        &text,
        line_of(&text, "outer_radius"),
        "[exact] outer_radius",
        &["larger than inner_radius"],
    );
    let text = full_with("inner_radius = \"1 m\"", "inner_radius = \"-1 m\"");
    expect_error(
        &text,
        line_of(&text, "inner_radius"),
        "[exact] inner_radius",
        &["positive length"],
    );
    let text = full_with("inner_radius = \"1 m\"\n", "");
    expect_error(
        &text,
        line_of(&text, "[exact]"),
        "[exact] inner_radius",
        &["required"],
    );
    let text = full_with("kind = \"lame\"", "kind = \"self_weight\"");
    expect_error(
        &text,
        line_of(&text, "[exact]"),
        "[exact] height",
        &["required for kind = \"self_weight\""],
    );
    let text = full_with(
        "kind = \"lame\"",
        "kind = \"self_weight\"\nheight = \"-2 m\"",
    );
    expect_error(
        &text,
        line_of(&text, "height"),
        "[exact] height",
        &["positive length"],
    );
}

#[test]
fn other_validation() {
    let text = full_with("density = \"2.4 g/cm^3\"", "density = -1");
    expect_error(
        &text,
        line_of(&text, "density"),
        "[[material]] density",
        &["non-negative"],
    );
    let text = full_with("ksp_rtol", "-ksp_rtol");
    let text = text.replace("-ksp_rtol", "\"-ksp_rtol\"");
    expect_error(
        &text,
        line_of(&text, "-ksp_rtol"),
        "[solver.petsc]",
        &["leading dash"],
    );
    let text = full_with("name = \"lame-2d\"", "name = \"a/b\"");
    expect_error(
        &text,
        line_of(&text, "name ="),
        "[case] name",
        &["letters, digits"],
    );
    let text = format!(
        "{MINIMAL}\n[[material]]\ngroup = \"rock\"\nyoungs_modulus = 1\npoisson_ratio = 0\n"
    );
    expect_error(
        &text,
        line_of(&text, "[[material]]"),
        "[[material]]",
        &["must be the only"],
    );
    let text = full_with(
        "[[bc]]\ngroup = \"x0\"",
        "[[material]]\ngroup = \"solid\"\nyoungs_modulus = 1\npoisson_ratio = 0\n\n[[bc]]\ngroup = \"x0\"",
    );
    let second = text
        .lines()
        .enumerate()
        .filter(|(_, l)| l.contains("\"solid\""))
        .nth(1)
        .unwrap()
        .0
        + 1;
    expect_error(
        &text,
        second,
        "[[material]] group",
        &["duplicated material"],
    );
    let text = MINIMAL.replace(
        "[[material]]\nyoungs_modulus = 1e9\npoisson_ratio = 0.25\n",
        "",
    );
    let e = load(&text).unwrap_err().to_string();
    assert!(
        e.contains("[[material]]") && e.contains("at least one"),
        "{e}"
    );
}

#[test]
fn unreadable_file() {
    let e = Case::load(Path::new("/nonexistent/dir/case.toml")).unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.starts_with("/nonexistent/dir/case.toml: cannot read"),
        "{msg}"
    );
    assert!(!msg.contains('\n'));
}

#[test]
fn multi_line_array_points_at_the_element() {
    let text = full_with(
        "gravity = [0.0, \"-9.81 m/s^2\"]",
        "gravity = [\n  0.0,\n  \"-9.81 Pa\",\n]",
    );
    expect_error(
        &text,
        line_of(&text, "-9.81 Pa"),
        "[physics] gravity",
        &["acceleration"],
    );
}

// ------------------------------------------------------------------------------------------------
// Model biot

const BIOT: &str = r#"# A Biot case.
[mesh]
file = "annulus.geo"

[physics]
model = "biot"
gravity = [0.0, "-9.81 m/s^2"]

[[material]]
group = "rock"
shear_modulus = "10 GPa"
poisson_ratio = 0.25
biot_coefficient = 0.8
fluid_bulk_modulus = "2.2 GPa"
porosity = 0.3
permeability = ["0.018 mD", "0.009 mD"]
fluid_viscosity = "1 mPa s"
solid_density = "2650 kg/m^3"
fluid_density = "1000 kg/m^3"

[[material]]
group = "clay"
youngs_modulus = "1 GPa"
poisson_ratio = 0.2
solid_bulk_modulus = "5 GPa"
fluid_bulk_modulus = 2e9
porosity = 0.4
permeability = "1e-18 m^2"
fluid_viscosity = 1e-3
density = "2000 kg/m^3"

[[bc]]
group = "bottom"
type = "displacement"
uy = 0

[[bc]]
group = "top"
type = "pressure"
value = "1 MPa"
function = { type = "step", at = 0 }

[[bc]]
group = "top"
type = "pore_pressure"
value = 0

[[bc]]
group = "left"
type = "fluid_flux"
value = "1e-7 m/s"
function = { type = "table", points = [[0, 0], ["1 h", 1.0], ["2 h", 0.5]] }

[[bc]]
group = "right"
type = "traction"
value = ["1 MPa", 0]
function = { type = "ramp", start = "0 s", end = "1 h" }

[[source]]
point = [0.5, "50 cm"]
rate = "1e-4 m^3/s"
function = { type = "ramp", end = "10 min" }

[[source]]
group = "well"
rate = "-2 L/s"

[initial]
pore_pressure = "1 MPa"
pore_pressure_gradient = "10 kPa/m"
y_ref = "10 m"
stress = ["-20 MPa", "-30 MPa", "-25 MPa"]

[time]
t_end = "2 h"
dt = "1 min"
theta = 0.5
output_every = 10
output_times = ["30 min", "1 h", "2 h"]

[[probe]]
name = "p_centre"
field = "pressure"
point = [0.5, 0.5]

[[probe]]
name = "settlement"
field = "displacement_y"
group = "top"
kind = "average"
"#;

/// `BIOT` with the first `from` replaced by `to`.
fn biot_with(from: &str, to: &str) -> String {
    assert!(BIOT.contains(from), "{from:?} not in BIOT");
    BIOT.replacen(from, to, 1)
}

/// The 1-based line of the `n`-th (0-based) line containing `needle`.
fn nth_line_of(text: &str, needle: &str, n: usize) -> usize {
    text.lines()
        .enumerate()
        .filter(|(_, l)| l.contains(needle))
        .nth(n)
        .unwrap_or_else(|| panic!("{needle:?} not {} times in the text", n + 1))
        .0
        + 1
}

fn biot_groups() -> Vec<(String, usize)> {
    [
        ("rock", 2),
        ("clay", 2),
        ("bottom", 1),
        ("top", 1),
        ("left", 1),
        ("right", 1),
        ("well", 0),
    ]
    .iter()
    .map(|(n, d)| (n.to_string(), *d))
    .collect()
}

#[test]
fn biot_case_resolves_to_si() {
    let case = load(BIOT).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(case.physics.model, Model::Biot);
    assert_eq!(case.physics.model.as_str(), "biot");

    let rock = &case.materials[0];
    assert!(close(rock.youngs_modulus, 25e9), "{}", rock.youngs_modulus);
    assert!(close(rock.shear_modulus(), 10e9));
    assert!(close(rock.bulk_modulus(), 25e9 / 1.5));
    assert!(
        close(rock.density, 0.7 * 2650.0 + 0.3 * 1000.0),
        "{}",
        rock.density
    );
    let p = rock.poro.as_ref().expect("biot properties");
    assert_eq!(p.biot_coefficient, 0.8);
    assert_eq!(p.fluid_bulk_modulus, 2.2e9);
    assert_eq!(p.porosity, 0.3);
    let darcy = 9.869233e-13;
    assert!(
        close(p.permeability[0], 0.018e-3 * darcy),
        "{:?}",
        p.permeability
    );
    assert!(
        close(p.permeability[1], 0.009e-3 * darcy),
        "{:?}",
        p.permeability
    );
    assert_eq!(p.permeability[2], p.permeability[0]);
    assert_eq!(p.permeability_components, 2);
    assert!(close(p.fluid_viscosity, 1e-3), "{}", p.fluid_viscosity);
    assert_eq!((p.solid_density, p.fluid_density), (2650.0, 1000.0));
    assert_eq!(p.biot_loc.line, line_of(BIOT, "biot_coefficient"));
    assert_eq!(p.biot_loc.key, "[[material]] biot_coefficient");
    assert_eq!(p.permeability_loc.line, line_of(BIOT, "\"0.018 mD\""));
    assert_eq!(p.fluid_bulk_modulus_loc.line, line_of(BIOT, "\"2.2 GPa\""));
    // 1/M = (b - n)(1 - b)/K + n/K_w
    let m = 1.0 / (0.5 * 0.2 / (25e9 / 1.5) + 0.3 / 2.2e9);
    assert!(close(rock.biot_modulus().unwrap(), m));

    let clay = &case.materials[1];
    assert_eq!(clay.youngs_modulus, 1e9);
    assert_eq!(clay.density, 2000.0);
    let p = clay.poro.as_ref().unwrap();
    let k = 1e9 / (3.0 * 0.6);
    assert!(
        close(p.biot_coefficient, 1.0 - k / 5e9),
        "{}",
        p.biot_coefficient
    );
    assert_eq!(p.biot_loc.key, "[[material]] solid_bulk_modulus");
    assert_eq!(p.permeability, [1e-18; 3]);
    assert_eq!(p.permeability_components, 1);
    assert_eq!((p.solid_density, p.fluid_density), (0.0, 0.0));

    assert_eq!(case.bcs.len(), 3);
    assert_eq!(
        case.bcs[0].kind,
        BcKind::Displacement([None, Some(0.0), None])
    );
    assert_eq!(case.bcs[0].function, TimeFunction::Constant);
    assert_eq!(
        case.bcs[1].kind,
        BcKind::Pressure(BoundaryPressure::Uniform(1e6))
    );
    assert_eq!(case.bcs[1].function, TimeFunction::Step { at: 0.0 });
    assert_eq!(case.bcs[2].kind, BcKind::Traction(vec![1e6, 0.0]));
    assert_eq!(
        case.bcs[2].function,
        TimeFunction::Ramp {
            start: 0.0,
            end: 3600.0
        }
    );
    assert_eq!(case.fluid_bcs.len(), 2);
    assert_eq!(case.fluid_bcs[0].group, "top");
    assert_eq!(
        case.fluid_bcs[0].kind,
        FluidBcKind::PorePressure(BoundaryPressure::Uniform(0.0))
    );
    assert_eq!(case.fluid_bcs[0].kind.type_name(), "pore_pressure");
    assert_eq!(case.fluid_bcs[0].loc.line, nth_line_of(BIOT, "\"top\"", 1));
    assert_eq!(case.fluid_bcs[1].kind, FluidBcKind::FluidFlux(1e-7));
    assert_eq!(
        case.fluid_bcs[1].function,
        TimeFunction::Table(vec![[0.0, 0.0], [3600.0, 1.0], [7200.0, 0.5]])
    );
    assert_eq!(
        case.fluid_bcs[1].component_locs[0].as_ref().unwrap().line,
        line_of(BIOT, "\"1e-7 m/s\"")
    );

    assert_eq!(case.sources.len(), 2);
    let s = &case.sources[0];
    assert_eq!(s.at, SourceAt::Point([0.5, 0.5, 0.0]));
    assert_eq!(s.components, 2);
    assert!(close(s.rate, 1e-4));
    assert_eq!(
        s.function,
        TimeFunction::Ramp {
            start: 0.0,
            end: 600.0
        }
    );
    assert_eq!(s.loc.line, line_of(BIOT, "point = [0.5, \"50 cm\"]"));
    assert_eq!(s.loc.key, "[[source]] point");
    assert_eq!(case.sources[1].at, SourceAt::Group("well".into()));
    assert!(close(case.sources[1].rate, -2e-3));
    assert_eq!(case.sources[1].function, TimeFunction::Constant);

    let i = &case.initial;
    assert_eq!(i.pore_pressure, 1e6);
    assert_eq!(i.pore_pressure_gradient, 1e4);
    assert_eq!(i.y_ref, 10.0);
    assert_eq!(i.stress, [-20e6, -30e6, -25e6, 0.0, 0.0, 0.0]);
    assert!(close(i.pore_pressure_at([0.0, 0.0, 0.0]), 1.1e6));
    assert!(close(i.pore_pressure_at([3.0, 10.0, 0.0]), 1e6));

    let t = case.time.as_ref().expect("[time]");
    assert_eq!((t.t_end, t.dt, t.theta), (7200.0, 60.0, 0.5));
    assert_eq!(t.output_every, Some(10));
    assert_eq!(t.output_times, vec![1800.0, 3600.0, 7200.0]);
    assert_eq!(t.loc.line, line_of(BIOT, "dt ="));
    assert_eq!(t.loc.key, "[time] dt");

    assert_eq!(case.probes.len(), 2);
    assert_eq!(case.probes[0].name, "p_centre");
    assert_eq!(case.probes[0].field, ProbeField::Pressure);
    assert_eq!(case.probes[0].at, ProbeAt::Point([0.5, 0.5, 0.0]));
    assert_eq!(case.probes[1].field, ProbeField::Displacement(1));
    assert_eq!(case.probes[1].field.as_str(), "displacement_y");
    assert_eq!(case.probes[1].at, ProbeAt::Average("top".into()));

    assert_eq!(case.solver.preset, Preset::Fieldsplit);
    assert_eq!(case.solver.preset.as_str(), "fieldsplit");

    case.check_groups(&biot_groups()).unwrap();
    case.check_dimension(2).unwrap();
    case.check_sources(|x| x[0] < 1.0).unwrap();
    case.check_probes(|x| x[0] < 1.0).unwrap();
}

#[test]
fn biot_defaults() {
    let text = BIOT
        .replace("theta = 0.5\n", "")
        .replace("output_every = 10\n", "")
        .replace("output_times = [\"30 min\", \"1 h\", \"2 h\"]\n", "");
    let text =
        text[..text.find("[initial]").unwrap()].to_string() + &text[text.find("[time]").unwrap()..];
    let case = load(&text).unwrap_or_else(|e| panic!("{e}"));
    let t = case.time.unwrap();
    assert_eq!((t.theta, t.output_every), (1.0, Some(1)));
    assert!(t.output_times.is_empty());
    assert_eq!(case.initial, Initial::default());
    assert_eq!(case.initial.pore_pressure_at([1.0, -5.0, 2.0]), 0.0);
    // Only output times: no periodic output.
    let text = biot_with("output_every = 10\n", "");
    assert_eq!(load(&text).unwrap().time.unwrap().output_every, None);
    // Six stress components; [solver] preset direct.
    let text = biot_with(
        "stress = [\"-20 MPa\", \"-30 MPa\", \"-25 MPa\"]",
        "stress = [-1, -2, -3, 4, 0, 0]",
    ) + "\n[solver]\npreset = \"direct\"\n";
    let case = load(&text).unwrap();
    assert_eq!(case.initial.stress, [-1.0, -2.0, -3.0, 4.0, 0.0, 0.0]);
    assert_eq!(case.solver.preset, Preset::Direct);
    // Elasticity cases have no biot state.
    let case = load(FULL).unwrap();
    assert!(case.time.is_none() && case.sources.is_empty() && case.fluid_bcs.is_empty());
    assert!(case.materials[0].poro.is_none() && case.materials[0].biot_modulus().is_none());
    assert!(case
        .bcs
        .iter()
        .all(|b| b.function == TimeFunction::Constant));
}

#[test]
fn derived_numbers_in_messages() {
    assert_eq!(sig(0.3), "0.3");
    assert_eq!(sig(1.0), "1");
    assert_eq!(sig(0.074074074), "0.07407");
    assert_eq!(sig(7200.0), "7200");
    assert_eq!(sig(555_555_555.5), "5.556e8");
    assert_eq!(sig(1e9), "1e9");
    assert_eq!(sig(1.5e-5), "1.5e-5");
    assert_eq!(sig(0.0), "0");
}

#[test]
fn time_function_eval() {
    let c = TimeFunction::Constant;
    assert_eq!((c.eval(-1.0), c.eval(0.0), c.eval(1e9)), (1.0, 1.0, 1.0));
    let r = TimeFunction::Ramp {
        start: 10.0,
        end: 20.0,
    };
    assert_eq!(r.eval(0.0), 0.0);
    assert_eq!(r.eval(10.0), 0.0);
    assert_eq!(r.eval(12.5), 0.25);
    assert_eq!(r.eval(20.0), 1.0);
    assert_eq!(r.eval(100.0), 1.0);
    let s = TimeFunction::Step { at: 0.0 };
    assert_eq!(s.eval(-1e-12), 0.0);
    assert_eq!(s.eval(0.0), 1.0);
    assert_eq!(s.eval(5.0), 1.0);
    let t = TimeFunction::Table(vec![[0.0, 0.0], [3600.0, 1.0], [7200.0, 0.5]]);
    assert_eq!(t.eval(-5.0), 0.0);
    assert_eq!(t.eval(0.0), 0.0);
    assert_eq!(t.eval(900.0), 0.25);
    assert_eq!(t.eval(3600.0), 1.0);
    assert_eq!(t.eval(5400.0), 0.75);
    assert_eq!(t.eval(7200.0), 0.5);
    assert_eq!(t.eval(1e6), 0.5);
    assert_eq!(t.type_name(), "table");
}

#[test]
fn permeability_must_be_positive() {
    let text = biot_with("\"0.009 mD\"]", "\"0 mD\"]");
    expect_error(
        &text,
        line_of(&text, "permeability"),
        "[[material]] permeability",
        &["permeability must be positive (m^2), got \"0 mD\""],
    );
    let text = biot_with("permeability = \"1e-18 m^2\"", "permeability = -1e-18");
    expect_error(
        &text,
        line_of(&text, "-1e-18"),
        "[[material]] permeability",
        &["must be positive", "got -1e-18"],
    );
    let text = biot_with(
        "permeability = \"1e-18 m^2\"",
        "permeability = [1, 2, 3, 4]",
    );
    expect_error(
        &text,
        line_of(&text, "[1, 2, 3, 4]"),
        "[[material]] permeability",
        &["one per mesh dimension", "got 4"],
    );
    let text = biot_with("permeability = \"1e-18 m^2\"", "permeability = [\"1 mD\"]");
    let p = load(&text).unwrap().materials[1].poro.clone().unwrap();
    assert_eq!(p.permeability_components, 1);
    assert!(
        close(p.permeability[2], 9.869233e-16),
        "{:?}",
        p.permeability
    );
    let text = biot_with("permeability = \"1e-18 m^2\"", "permeability = \"1 mm\"");
    expect_error(
        &text,
        line_of(&text, "\"1 mm\""),
        "[[material]] permeability",
        &["(m^2)", "(a length)"],
    );
}

#[test]
fn biot_coefficient_range() {
    let text = biot_with("biot_coefficient = 0.8", "biot_coefficient = 0.2");
    expect_error(
        &text,
        line_of(&text, "biot_coefficient"),
        "[[material]] biot_coefficient",
        &["must lie in (porosity, 1] = (0.3, 1]", "got 0.2"],
    );
    let text = biot_with("biot_coefficient = 0.8", "biot_coefficient = 1.01");
    expect_error(
        &text,
        line_of(&text, "biot_coefficient"),
        "[[material]] biot_coefficient",
        &["(0.3, 1]", "got 1.01"],
    );
    let text = biot_with("biot_coefficient = 0.8", "biot_coefficient = 1");
    assert_eq!(
        load(&text).unwrap().materials[0]
            .poro
            .as_ref()
            .unwrap()
            .biot_coefficient,
        1.0
    );
    // K_s below K/(1 - n): b = 1 - K/K_s <= n.
    let text = biot_with(
        "solid_bulk_modulus = \"5 GPa\"",
        "solid_bulk_modulus = \"0.6 GPa\"",
    );
    expect_error(
        &text,
        line_of(&text, "solid_bulk_modulus"),
        "[[material]] solid_bulk_modulus",
        &[
            "1 - K/K_s = 0.07407 (drained K = 5.556e8 Pa",
            "(0.4, 1]",
            "K_s must exceed K/(1 - n) = 9.259e8 Pa",
        ],
    );
    let text = biot_with(
        "solid_bulk_modulus = \"5 GPa\"",
        "solid_bulk_modulus = \"5 GPa\"\nbiot_coefficient = 1",
    );
    expect_error(
        &text,
        line_of(&text, "solid_bulk_modulus"),
        "[[material]] solid_bulk_modulus",
        &["not both"],
    );
    let text = biot_with("biot_coefficient = 0.8\n", "");
    expect_error(
        &text,
        line_of(&text, "[[material]]"),
        "[[material]] biot_coefficient",
        &["required for model = \"biot\"", "solid_bulk_modulus"],
    );
    let text = biot_with("porosity = 0.3", "porosity = 1");
    expect_error(
        &text,
        line_of(&text, "porosity"),
        "[[material]] porosity",
        &["(0, 1)", "got 1"],
    );
}

#[test]
fn fluid_modulus_must_be_positive() {
    let text = biot_with(
        "fluid_bulk_modulus = \"2.2 GPa\"",
        "fluid_bulk_modulus = \"0 GPa\"",
    );
    expect_error(
        &text,
        line_of(&text, "fluid_bulk_modulus"),
        "[[material]] fluid_bulk_modulus",
        &["expected a positive pressure (Pa), got \"0 GPa\""],
    );
    let text = biot_with("fluid_bulk_modulus = 2e9", "fluid_bulk_modulus = -2e9");
    expect_error(
        &text,
        line_of(&text, "-2e9"),
        "[[material]] fluid_bulk_modulus",
        &["positive", "got -2e9"],
    );
    let text = biot_with("fluid_bulk_modulus = 2e9\n", "");
    expect_error(
        &text,
        nth_line_of(&text, "[[material]]", 1),
        "[[material]] fluid_bulk_modulus",
        &["required for model = \"biot\""],
    );
}

#[test]
fn dt_must_be_positive() {
    let text = biot_with("dt = \"1 min\"", "dt = 0");
    expect_error(
        &text,
        line_of(&text, "dt ="),
        "[time] dt",
        &["dt must be positive, got 0"],
    );
    let text = biot_with("dt = \"1 min\"", "dt = \"-1 s\"");
    expect_error(
        &text,
        line_of(&text, "dt ="),
        "[time] dt",
        &["dt must be positive, got \"-1 s\""],
    );
}

#[test]
fn time_table_presence_follows_the_model() {
    let start = BIOT.find("[time]").unwrap();
    let end = BIOT.find("[[probe]]").unwrap();
    let text = format!("{}{}", &BIOT[..start], &BIOT[end..]);
    expect_error(
        &text,
        line_of(&text, "model = \"biot\""),
        "[time]",
        &["required table is missing", "t_end and dt"],
    );
    let text = format!("{FULL}\n[time]\nt_end = 1\ndt = 1\n");
    expect_error(
        &text,
        line_of(&text, "[time]"),
        "[time]",
        &["of model = \"biot\"", "model = \"elasticity\""],
    );
    let text = biot_with("dt = \"1 min\"\n", "");
    expect_error(
        &text,
        line_of(&text, "[time]"),
        "[time] dt",
        &["required key is missing"],
    );
}

#[test]
fn fluid_bc_needs_biot() {
    let text = format!("{FULL}\n[[bc]]\ngroup = \"top\"\ntype = \"fluid_flux\"\nvalue = 0\n");
    expect_error(
        &text,
        line_of(&text, "\"fluid_flux\""),
        "[[bc]] type",
        &[
            "type = \"fluid_flux\"",
            "model = \"biot\"",
            "model = \"elasticity\"",
        ],
    );
    let text = full_with("type = \"pressure\"", "type = \"pore_pressure\"");
    expect_error(
        &text,
        line_of(&text, "\"pore_pressure\""),
        "[[bc]] type",
        &["model = \"elasticity\""],
    );
    let text = full_with(
        "ux = 0.0",
        "ux = 0.0\nfunction = { type = \"ramp\", end = 1 }",
    );
    expect_error(
        &text,
        line_of(&text, "function ="),
        "[[bc]] function.type",
        &["varies in time", "model = \"biot\""],
    );
    let text = full_with("ux = 0.0", "ux = 0.0\nfunction = { type = \"constant\" }");
    load(&text).unwrap();
    let text = biot_with("value = \"1e-7 m/s\"", "value = \"1e-7 m\"");
    expect_error(
        &text,
        line_of(&text, "\"1e-7 m\""),
        "[[bc]] value",
        &["expected a velocity (m/s)"],
    );
    let text = biot_with("value = 0\n", "");
    expect_error(
        &text,
        line_of(&text, "\"pore_pressure\""),
        "[[bc]] value",
        &["a pore_pressure condition needs a value"],
    );
}

#[test]
fn biot_keys_in_elasticity() {
    let text = full_with("poisson_ratio = 0.2", "poisson_ratio = 0.2\nporosity = 0.2");
    expect_error(
        &text,
        line_of(&text, "porosity"),
        "[[material]] porosity",
        &[
            "porosity is a key of model = \"biot\"",
            "model = \"elasticity\"",
        ],
    );
    let text = full_with(
        "poisson_ratio = 0.2",
        "poisson_ratio = 0.2\npermeability = [1, 1]",
    );
    expect_error(
        &text,
        line_of(&text, "permeability"),
        "[[material]] permeability",
        &["is a key of model = \"biot\""],
    );
    let text = format!("{FULL}\n[[source]]\npoint = [0, 0]\nrate = 1\n");
    expect_error(
        &text,
        line_of(&text, "[[source]]"),
        "[[source]]",
        &["of model = \"biot\""],
    );
    let text = format!("{FULL}\n[initial]\npore_pressure = 1\n");
    expect_error(
        &text,
        line_of(&text, "[initial]"),
        "[initial]",
        &["of model = \"biot\""],
    );
    let text = full_with("preset = \"direct\"", "preset = \"fieldsplit\"");
    expect_error(
        &text,
        line_of(&text, "preset"),
        "[solver] preset",
        &["fieldsplit", "model = \"biot\""],
    );
    // Shear modulus and displacement probes work in elasticity.
    let text = full_with("youngs_modulus = \"24 GPa\"", "shear_modulus = \"10 GPa\"")
        + "\n[[probe]]\nname = \"ux_top\"\nfield = \"displacement_x\"\ngroup = \"top\"\n";
    let case = load(&text).unwrap();
    assert!(close(case.materials[0].youngs_modulus, 24e9));
    assert_eq!(case.probes[0].at, ProbeAt::Average("top".into()));
    let text = text.replace("\"displacement_x\"", "\"pressure\"");
    expect_error(
        &text,
        line_of(&text, "field ="),
        "[[probe]] field",
        &["model = \"biot\""],
    );
}

#[test]
fn youngs_or_shear_modulus() {
    let text = biot_with(
        "shear_modulus = \"10 GPa\"",
        "youngs_modulus = \"25 GPa\"\nshear_modulus = \"10 GPa\"",
    );
    expect_error(
        &text,
        line_of(&text, "shear_modulus"),
        "[[material]] shear_modulus",
        &["youngs_modulus or shear_modulus, not both"],
    );
    let text = biot_with("shear_modulus = \"10 GPa\"\n", "");
    expect_error(
        &text,
        line_of(&text, "[[material]]"),
        "[[material]] youngs_modulus",
        &["required key is missing", "shear_modulus"],
    );
    let text = biot_with("shear_modulus = \"10 GPa\"", "shear_modulus = \"-1 GPa\"");
    expect_error(
        &text,
        line_of(&text, "shear_modulus"),
        "[[material]] shear_modulus",
        &["positive pressure"],
    );
}

#[test]
fn source_errors() {
    let text = biot_with(
        "point = [0.5, \"50 cm\"]",
        "point = [0.5, \"50 cm\"]\ngroup = \"well\"",
    );
    expect_error(
        &text,
        nth_line_of(&text, "group = \"well\"", 0),
        "[[source]] group",
        &["give point or group, not both"],
    );
    let text = biot_with("group = \"well\"\n", "");
    expect_error(
        &text,
        nth_line_of(&text, "[[source]]", 1),
        "[[source]] point",
        &["point = [x, y(, z)] (m) or group"],
    );
    let text = biot_with("rate = \"-2 L/s\"", "rate = \"-2 L\"");
    expect_error(
        &text,
        line_of(&text, "rate = \"-2 L\""),
        "[[source]] rate",
        &["expected a volume rate (m^3/s)"],
    );
    let text = biot_with("point = [0.5, \"50 cm\"]", "point = [0.5]");
    expect_error(
        &text,
        line_of(&text, "point = [0.5]"),
        "[[source]] point",
        &["2 or 3 coordinates"],
    );
    let text = biot_with("rate = \"-2 L/s\"\n", "");
    expect_error(
        &text,
        nth_line_of(&text, "[[source]]", 1),
        "[[source]] rate",
        &["required key is missing"],
    );
}

#[test]
fn source_outside_the_mesh() {
    let case = load(BIOT).unwrap();
    let e = case.check_sources(|x| x[0] > 1.0).unwrap_err();
    let msg = e.to_string();
    let line = line_of(BIOT, "point = [0.5, \"50 cm\"]");
    assert!(msg.contains(&format!("case.toml:{line}:")), "{msg}");
    assert!(msg.contains("[[source]] point"), "{msg}");
    assert!(
        msg.contains("source point (0.5, 0.5) is outside the mesh"),
        "{msg}"
    );
    let e = case.check_probes(|x| x[0] > 1.0).unwrap_err();
    assert_eq!(e.line, Some(line_of(BIOT, "point = [0.5, 0.5]")));
    assert!(
        e.to_string()
            .contains("probe \"p_centre\": point (0.5, 0.5) is outside"),
        "{e}"
    );
}

#[test]
fn time_function_errors() {
    let text = biot_with(
        "[\"1 h\", 1.0], [\"2 h\", 0.5]",
        "[\"2 h\", 1.0], [\"1 h\", 0.5]",
    );
    expect_error(
        &text,
        line_of(&text, "points ="),
        "[[bc]] function.points",
        &["times must be strictly increasing: \"1 h\" does not follow \"2 h\""],
    );
    let text = biot_with("[\"1 h\", 1.0], [\"2 h\", 0.5]", "[0, 1.0]");
    expect_error(
        &text,
        line_of(&text, "points ="),
        "[[bc]] function.points",
        &["strictly increasing"],
    );
    let text = biot_with("[[0, 0], [\"1 h\", 1.0], [\"2 h\", 0.5]]", "[[0, 0]]");
    expect_error(
        &text,
        line_of(&text, "points ="),
        "[[bc]] function.points",
        &["at least two"],
    );
    let text = biot_with("[\"2 h\", 0.5]", "[\"2 h\", 0.5, 3]");
    expect_error(
        &text,
        line_of(&text, "points ="),
        "[[bc]] function.points",
        &["expected a [time, value] pair, got [\"2 h\", 0.5, 3]"],
    );
    let text = biot_with(
        "start = \"0 s\", end = \"1 h\"",
        "start = \"2 h\", end = \"1 h\"",
    );
    expect_error(
        &text,
        line_of(&text, "start ="),
        "[[bc]] function.end",
        &["expected an end after start = \"2 h\", got \"1 h\""],
    );
    let text = biot_with("end = \"10 min\"", "start = 0");
    expect_error(
        &text,
        line_of(&text, "start = 0"),
        "[[source]] function.end",
        &["required for a ramp function"],
    );
    let text = biot_with("type = \"step\", at = 0", "type = \"step\", end = 0");
    expect_error(
        &text,
        line_of(&text, "\"step\""),
        "[[bc]] function.end",
        &["not a key of a step function (its keys: type, at)"],
    );
    let text = biot_with("type = \"step\", at = 0", "type = \"pulse\"");
    expect_error(
        &text,
        line_of(&text, "\"pulse\""),
        "[[bc]] function.type",
        &["unknown time function type \"pulse\"", "\"ramp\""],
    );
    let text = biot_with("type = \"step\", at = 0", "type = \"step\", when = 0");
    expect_error(
        &text,
        line_of(&text, "when"),
        "[[bc]] function.when",
        &["unknown key `when`"],
    );
    let text = biot_with("type = \"step\", at = 0", "at = 0");
    expect_error(
        &text,
        line_of(&text, "at = 0 }"),
        "[[bc]] function.type",
        &["required key is missing"],
    );
    let text = biot_with("type = \"step\", at = 0", "type = \"step\", at = \"1 m\"");
    expect_error(
        &text,
        line_of(&text, "\"step\""),
        "[[bc]] function.at",
        &["expected a time (s)"],
    );
}

#[test]
fn time_errors() {
    let text = biot_with("\"1 h\", \"2 h\"]", "\"1 h\", \"3 h\"]");
    expect_error(
        &text,
        line_of(&text, "output_times"),
        "[time] output_times",
        &["(0, t_end] = (0, 7200 s]", "got \"3 h\""],
    );
    let text = biot_with("[\"30 min\", \"1 h\"", "[\"30 min\", \"20 min\"");
    expect_error(
        &text,
        line_of(&text, "output_times"),
        "[time] output_times",
        &["increasing: \"20 min\" does not follow \"30 min\""],
    );
    let text = biot_with("[\"30 min\", ", "[0, ");
    expect_error(
        &text,
        line_of(&text, "output_times"),
        "[time] output_times",
        &["got 0"],
    );
    let text = biot_with("theta = 0.5", "theta = 0.4");
    expect_error(
        &text,
        line_of(&text, "theta"),
        "[time] theta",
        &["[0.5, 1]", "got 0.4"],
    );
    let text = biot_with("output_every = 10", "output_every = 0");
    expect_error(
        &text,
        line_of(&text, "output_every"),
        "[time] output_every",
        &[">= 1, got 0"],
    );
    let text = biot_with("t_end = \"2 h\"", "t_end = 0");
    expect_error(
        &text,
        line_of(&text, "t_end"),
        "[time] t_end",
        &["positive time (s)"],
    );
}

#[test]
fn probe_errors() {
    let text = format!(
        "{BIOT}\n[[probe]]\nname = \"p_centre\"\nfield = \"displacement_x\"\npoint = [0, 0]\n"
    );
    expect_error(
        &text,
        nth_line_of(&text, "\"p_centre\"", 1),
        "[[probe]] name",
        &[
            "duplicated probe name \"p_centre\"",
            &format!("line {}", line_of(BIOT, "\"p_centre\"")),
        ],
    );
    let text = biot_with("name = \"p_centre\"", "name = \"p centre\"");
    expect_error(
        &text,
        line_of(&text, "p centre"),
        "[[probe]] name",
        &["letters, digits, '_' and '-'"],
    );
    let text = biot_with("name = \"p_centre\"", "name = \"dt\"");
    expect_error(
        &text,
        line_of(&text, "name = \"dt\""),
        "[[probe]] name",
        &["history.csv column of its own"],
    );
    let text = biot_with("field = \"pressure\"", "field = \"velocity\"");
    expect_error(
        &text,
        line_of(&text, "velocity"),
        "[[probe]] field",
        &["\"pressure\", \"displacement_x\""],
    );
    let text = biot_with(
        "point = [0.5, 0.5]",
        "point = [0.5, 0.5]\nkind = \"average\"",
    );
    expect_error(
        &text,
        line_of(&text, "kind = \"average\""),
        "[[probe]] kind",
        &["group probes only"],
    );
    let text = biot_with("kind = \"average\"", "kind = \"max\"");
    expect_error(
        &text,
        line_of(&text, "kind = \"max\""),
        "[[probe]] kind",
        &["unknown probe kind \"max\""],
    );
}

#[test]
fn biot_group_and_dimension_checks() {
    let case = load(BIOT).unwrap();
    let mut groups = biot_groups();
    groups.retain(|g| g.0 != "well");
    let e = case.check_groups(&groups).unwrap_err();
    assert_eq!(e.line, Some(line_of(BIOT, "\"well\"")), "{e}");
    assert!(e.to_string().contains("[[source]] group"), "{e}");
    let mut groups = biot_groups();
    groups.iter_mut().find(|g| g.0 == "left").unwrap().1 = 2;
    let e = case.check_groups(&groups).unwrap_err();
    assert!(
        e.to_string().contains("fluid_flux condition needs a 1D"),
        "{e}"
    );
    let mut groups = biot_groups();
    groups.iter_mut().find(|g| g.0 == "top").unwrap().1 = 0;
    let e = case.check_groups(&groups).unwrap_err();
    assert!(e.to_string().contains("is 0D"), "{e}");
    let e = case.check_groups(&[]).unwrap_err();
    assert_eq!(e.line, Some(line_of(BIOT, "\"rock\"")), "{e}");

    // 3D: the 2-value permeability (without the 2D gravity and traction).
    let text = biot_with("gravity = [0.0, \"-9.81 m/s^2\"]\n", "")
        .replace("[\"1 MPa\", 0]", "[\"1 MPa\", 0, 0]");
    let case = load(&text).unwrap();
    let e = case.check_dimension(3).unwrap_err();
    assert_eq!(e.line, Some(line_of(&text, "\"0.018 mD\"")), "{e}");
    assert!(e.to_string().contains("[[material]] permeability"), "{e}");
    let text = biot_with("[\"0.018 mD\", \"0.009 mD\"]", "1e-12")
        .replace("point = [0.5, 0.5]", "point = [0.5, 0.5, 0.5]");
    let case = load(&text).unwrap();
    let e = case.check_dimension(2).unwrap_err();
    assert_eq!(
        e.line,
        Some(line_of(&text, "point = [0.5, 0.5, 0.5]")),
        "{e}"
    );
    let text = biot_with("\"displacement_y\"", "\"displacement_z\"");
    let e = load(&text).unwrap().check_dimension(2).unwrap_err();
    assert!(
        e.to_string().contains("displacement_z but the mesh is 2D"),
        "{e}"
    );
    let text = biot_with(
        "stress = [\"-20 MPa\", \"-30 MPa\", \"-25 MPa\"]",
        "stress = [-1, -2, -3, 0, 0, 5]",
    );
    let e = load(&text).unwrap().check_dimension(2).unwrap_err();
    assert_eq!(e.line, Some(line_of(&text, "stress =")), "{e}");
    let text = biot_with(
        "stress = [\"-20 MPa\", \"-30 MPa\", \"-25 MPa\"]",
        "stress = [-1, -2]",
    );
    expect_error(
        &text,
        line_of(&text, "stress ="),
        "[initial] stress",
        &["got 2 components"],
    );
}

/// `BIOT` with a third `[[probe]]` of these keys (one per line) at its end.
fn biot_with_probe(keys: &str) -> String {
    format!("{BIOT}\n[[probe]]\nname = \"base_force\"\n{keys}\n")
}

#[test]
fn reaction_probes() {
    let text = biot_with_probe("field = \"reaction_y\"\ngroup = \"bottom\"");
    let case = load(&text).unwrap_or_else(|e| panic!("{e}"));
    let p = &case.probes[2];
    assert_eq!(p.field, ProbeField::Reaction(1));
    assert_eq!(p.field.as_str(), "reaction_y");
    assert_eq!(p.field.component(), Some(1));
    assert_eq!(p.at, ProbeAt::Total("bottom".into()));
    assert_eq!(p.at.group(), Some("bottom"));
    assert_eq!(p.loc.line, nth_line_of(&text, "\"bottom\"", 1));
    assert_eq!(p.loc.key, "[[probe]] group");
    case.check_groups(&biot_groups()).unwrap();
    case.check_dimension(2).unwrap();

    // Not at a point, no kind (a reaction is the total over its group).
    let point = biot_with_probe("field = \"reaction_y\"\npoint = [0, 0]");
    expect_error(
        &point,
        line_of(&point, "point = [0, 0]"),
        "[[probe]] point",
        &[
            "reaction_y probe is the total force",
            "give group = \"name\"",
        ],
    );
    let kind = biot_with_probe("field = \"reaction_y\"\ngroup = \"bottom\"\nkind = \"average\"");
    expect_error(
        &kind,
        nth_line_of(&kind, "kind = \"average\"", 1),
        "[[probe]] kind",
        &["applies to average probes only"],
    );
    // A facet group that exists; reaction_z only in 3D.
    let mut groups = biot_groups();
    groups.iter_mut().find(|g| g.0 == "bottom").unwrap().1 = 2;
    let e = case.check_groups(&groups).unwrap_err();
    assert_eq!(e.line, Some(nth_line_of(&text, "\"bottom\"", 1)), "{e}");
    assert!(
        e.to_string()
            .contains("[[probe]] group: group \"bottom\" is 2D, a reaction probe needs a 1D"),
        "{e}"
    );
    let absent = biot_with_probe("field = \"reaction_y\"\ngroup = \"base\"");
    let e = load(&absent)
        .unwrap()
        .check_groups(&biot_groups())
        .unwrap_err();
    assert_eq!(e.line, Some(line_of(&absent, "\"base\"")), "{e}");
    assert!(
        e.to_string().contains("group \"base\" is not in the mesh"),
        "{e}"
    );
    let z = text.replace("\"reaction_y\"", "\"reaction_z\"");
    let e = load(&z).unwrap().check_dimension(2).unwrap_err();
    assert!(
        e.to_string()
            .contains("records reaction_z but the mesh is 2D"),
        "{e}"
    );
    // Elasticity cases take reactions too (reported in summary.json).
    let text =
        format!("{FULL}\n[[probe]]\nname = \"rx\"\nfield = \"reaction_x\"\ngroup = \"x0\"\n");
    assert_eq!(
        load(&text).unwrap().probes[0].at,
        ProbeAt::Total("x0".into())
    );
}

#[test]
fn in_situ_stress_gradient() {
    let text = biot_with(
        "stress = [\"-20 MPa\", \"-30 MPa\", \"-25 MPa\"]",
        "stress = [\"-20 MPa\", \"-30 MPa\", \"-25 MPa\"]\n\
         stress_gradient = [\"-10 kPa/m\", \"-25 kPa/m\", \"-15 kPa/m\", \"1 kPa/m\", 0, 0]",
    );
    let case = load(&text).unwrap_or_else(|e| panic!("{e}"));
    let i = &case.initial;
    assert_eq!(i.stress_gradient, [-1e4, -2.5e4, -1.5e4, 1e3, 0.0, 0.0]);
    assert_eq!(
        i.stress_gradient_loc.as_ref().unwrap().line,
        line_of(&text, "stress_gradient")
    );
    assert!(i.is_set());
    // y_ref = 10 m: at y = 10 the stress itself, 4 m below it stress + 4 m x gradient.
    assert_eq!(
        i.stress_at([0.0, 10.0, 0.0]),
        [[-20e6, 0.0, 0.0], [0.0, -30e6, 0.0], [0.0, 0.0, -25e6]]
    );
    let s = i.stress_at([7.0, 6.0, 0.0]);
    assert!(close(s[0][0], -20.04e6) && close(s[1][1], -30.1e6) && close(s[2][2], -25.06e6));
    assert!(close(s[0][1], 4e3) && close(s[1][0], 4e3) && s[1][2] == 0.0);
    assert_eq!(i.depth([0.0, 6.0, 0.0]), 4.0);
    case.check_dimension(2).unwrap();
    assert!(!Initial::default().is_set());

    // Wrong length, wrong unit, out-of-plane shear in 2D.
    let bad = text
        .replace(", \"1 kPa/m\", 0, 0]", "]")
        .replace("\"-15 kPa/m\"]", "\"-15 kPa/m\", 0]");
    expect_error(
        &bad,
        line_of(&bad, "stress_gradient"),
        "[initial] stress_gradient",
        &["expected [sxx, syy, szz] or [sxx, syy, szz, sxy, syz, sxz] (Pa/m), got 4 components"],
    );
    let bad = text.replace("\"-10 kPa/m\"", "\"-10 kPa\"");
    expect_error(
        &bad,
        line_of(&bad, "stress_gradient"),
        "[initial] stress_gradient",
        &["force density"],
    );
    let bad = text.replace("\"1 kPa/m\", 0, 0]", "0, 0, \"1 kPa/m\"]");
    let e = load(&bad).unwrap().check_dimension(2).unwrap_err();
    assert_eq!(e.line, Some(line_of(&bad, "stress_gradient")), "{e}");
    assert!(
        e.to_string()
            .contains("[initial] stress_gradient: the syz and sxz gradients"),
        "{e}"
    );

    // The gradients are along -y: gravity along another axis is an error at the gradient.
    let tilted = text
        .replace("[0.0, \"-9.81 m/s^2\"]", "[0.0, 0.0, \"-9.81 m/s^2\"]")
        .replace("pore_pressure_gradient = \"10 kPa/m\"\n", "");
    expect_error(
        &tilted,
        line_of(&tilted, "stress_gradient"),
        "[initial] stress_gradient",
        &["depth y_ref - y", "gravity (line 7) is not along -y"],
    );
    let tilted = biot_with("[0.0, \"-9.81 m/s^2\"]", "[\"1 m/s^2\", \"-9.81 m/s^2\"]");
    expect_error(
        &tilted,
        line_of(&tilted, "pore_pressure_gradient"),
        "[initial] pore_pressure_gradient",
        &["is not along -y"],
    );
    // Without gradients any gravity goes.
    let uniform = tilted.replace("pore_pressure_gradient = \"10 kPa/m\"\n", "");
    load(&uniform).unwrap();
}

/// Requirement (staged loading): `[initial] equilibrium` is "given" (the default) or "gravity",
/// which needs `[physics] gravity`; anything else is an error at the key.
#[test]
fn equilibrium_is_given_or_gravity_with_gravity() {
    use super::Equilibrium;
    assert_eq!(load(BIOT).unwrap().initial.equilibrium, Equilibrium::Given);
    const STRESS: &str = "stress = [\"-20 MPa\", \"-30 MPa\", \"-25 MPa\"]";
    let staged = biot_with(STRESS, &format!("{STRESS}\nequilibrium = \"gravity\""));
    let case = load(&staged).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(case.initial.equilibrium, Equilibrium::Gravity);
    let given = biot_with(STRESS, &format!("{STRESS}\nequilibrium = \"given\""));
    assert_eq!(
        load(&given).unwrap().initial.equilibrium,
        Equilibrium::Given
    );
    let weightless = staged.replace("gravity = [0.0, \"-9.81 m/s^2\"]\n", "");
    expect_error(
        &weightless,
        line_of(&weightless, "equilibrium"),
        "[initial] equilibrium",
        &["needs the self-weight", "[physics] gravity"],
    );
    let unknown = staged.replace("\"gravity\"\n", "\"geostatic\"\n");
    expect_error(
        &unknown,
        line_of(&unknown, "equilibrium"),
        "[initial] equilibrium",
        &["expected \"given\" or \"gravity\"", "geostatic"],
    );
}

/// Requirement (long runs, checkpoints): `[output] checkpoint_every` is a number of steps or a
/// wall-clock time with its unit; anything else is an error naming the line and the key.
#[test]
fn checkpoint_every_is_steps_or_a_wall_clock_time() {
    let with = |value: &str| format!("{BIOT}\n[output]\ncheckpoint_every = {value}\n");
    let every = |value: &str| load(&with(value)).unwrap().output.checkpoint_every;
    assert_eq!(every("20"), Some(CheckpointEvery::Steps(20)));
    assert_eq!(
        every("\"30 min\""),
        Some(CheckpointEvery::WallClock(1800.0))
    );
    assert_eq!(load(BIOT).unwrap().output.checkpoint_every, None);
    for bad in ["0", "-3", "\"30\"", "\"3 m\"", "\"0 s\"", "1.5"] {
        let text = with(bad);
        expect_error(
            &text,
            line_of(&text, "checkpoint_every"),
            "[output] checkpoint_every",
            &["a number of steps >= 1 or a wall-clock time such as \"30 min\""],
        );
    }
}

// ------------------------------------------------------------------------------------------------
// Solver and crack limits

/// `BIOT` with a `[fracture]` table ending in the lines `extra`.
fn biot_fracture(extra: &str) -> String {
    format!(
        "{BIOT}\n[fracture]\ncracks = [\"notch\"]\ntensile_strength = \"2 MPa\"\nfracture_energy = \"10 J/m^2\"\n{extra}"
    )
}

/// Requirement (interface groups): `[[interface]]` tables give a facet group its own cohesive
/// law, the keys left out taken from `[fracture]`; the group must be a facet group, one table
/// per group, and `[fracture]` is required; each mistake is an error at its line and key.
#[test]
fn interface_tables() {
    use super::InterfaceStart;
    let text = biot_fracture(
        "friction = 0.5\nviscous_regularization = \"30 s\"\n\n[[interface]]\ngroup = \"joint\"\n\
         tensile_strength = \"1.3 MPa\"\nfracture_energy = \"150 J/m^2\"\ncohesion = \"0.2 MPa\"\n\
         viscous_regularization = \"1 min\"\nshear_fracture_energy = \"600 J/m^2\"\n\n\
         [[interface]]\ngroup = \"fault\"\nstate = \"open\"\nresidual_aperture = \"1e-5 m\"\n",
    );
    let case = load(&text).unwrap_or_else(|e| panic!("{e}"));
    let [joint, fault] = &case.interfaces[..] else {
        panic!("{:?}", case.interfaces)
    };
    assert_eq!(
        (
            joint.start,
            joint.law.tensile_strength,
            joint.law.fracture_energy
        ),
        (InterfaceStart::Intact, 1.3e6, 150.0)
    );
    assert_eq!(
        (
            joint.law.cohesion,
            joint.law.friction,
            joint.law.mixed_mode_weight
        ),
        (2e5, 0.5, 1.0)
    );
    assert_eq!(joint.law.viscous_regularization, 60.0);
    assert_eq!(joint.loc.line, line_of(&text, "\"joint\""));
    // the rest from [fracture]
    assert_eq!(
        (
            fault.start,
            fault.law.tensile_strength,
            fault.law.fracture_energy
        ),
        (InterfaceStart::Open, 2e6, 10.0)
    );
    assert_eq!(
        (fault.law.cohesion, fault.law.residual_aperture),
        (0.0, Some(1e-5))
    );
    assert_eq!(fault.law.viscous_regularization, 30.0);
    // G_II: the joint's own; the fault's none (G_f) as [fracture] gives none, else [fracture]'s
    assert_eq!(joint.law.shear_fracture_energy, Some(600.0));
    assert_eq!(fault.law.shear_fracture_energy, None);
    assert_eq!(case.fracture.as_ref().unwrap().shear_fracture_energy, None);
    let given = text.replace(
        "friction = 0.5\n",
        "friction = 0.5\nshear_fracture_energy = \"40 J/m^2\"\n",
    );
    let with_ii = load(&given).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        with_ii.fracture.as_ref().unwrap().shear_fracture_energy,
        Some(40.0)
    );
    assert_eq!(with_ii.interfaces[0].law.shear_fracture_energy, Some(600.0));
    assert_eq!(with_ii.interfaces[1].law.shear_fracture_energy, Some(40.0));
    for (from, to, key) in [
        (
            "\"40 J/m^2\"",
            "\"-40 J/m^2\"",
            "[fracture] shear_fracture_energy",
        ),
        (
            "\"600 J/m^2\"",
            "\"0 J/m^2\"",
            "[[interface]] shear_fracture_energy",
        ),
        (
            "\"600 J/m^2\"",
            "\"600 MPa\"",
            "[[interface]] shear_fracture_energy",
        ),
    ] {
        let bad = given.replace(from, to);
        let e = load(&bad).unwrap_err();
        assert!(e.to_string().contains(key), "{e}");
        assert_eq!(e.line, Some(line_of(&bad, to)), "{e}");
    }

    let groups = |joint_dim: usize| -> Vec<(String, usize)> {
        [
            ("rock", 2),
            ("clay", 2),
            ("bottom", 1),
            ("top", 1),
            ("left", 1),
            ("right", 1),
        ]
        .into_iter()
        .chain([
            ("well", 1),
            ("notch", 1),
            ("fault", 1),
            ("joint", joint_dim),
        ])
        .map(|(n, d)| (n.to_string(), d))
        .collect()
    };
    case.check_groups(&groups(1)).unwrap();
    let e = case.check_groups(&groups(2)).unwrap_err();
    assert_eq!(e.line, Some(line_of(&text, "\"joint\"")), "{e}");
    for f in [
        "[[interface]] group",
        "interface group needs a 1D group of interior facets",
    ] {
        assert!(e.to_string().contains(f), "{e}");
    }

    let twice = text.replace("group = \"fault\"", "group = \"joint\"");
    expect_error(
        &twice,
        nth_line_of(&twice, "group = \"joint\"", 1),
        "[[interface]] group",
        &["has an [[interface]] table already", "one table per group"],
    );
    let alone = format!("{BIOT}\n[[interface]]\ngroup = \"joint\"\n");
    expect_error(
        &alone,
        line_of(&alone, "[[interface]]"),
        "[[interface]]",
        &["needs [fracture]"],
    );
    let state = text.replace("state = \"open\"", "state = \"closed\"");
    expect_error(
        &state,
        line_of(&state, "state ="),
        "[[interface]] state",
        &["expected \"intact\", \"open\" or \"weak\"", "closed"],
    );
}

/// Requirement: `[solver] max_cuts` (default 8), `[solver] relaxation_steps` (default 200) and
/// `[fracture] max_resolves` (default 100) reach the resolved case as given, with today's
/// limits as their defaults.
#[test]
fn solver_and_crack_limits_default_and_resolve() {
    let case = load(&biot_fracture("")).unwrap();
    assert_eq!(case.solver.max_cuts, 8);
    assert_eq!(case.solver.relaxation_steps, 200);
    assert_eq!(case.fracture.as_ref().unwrap().max_resolves, 100);
    let elastic = load(FULL).unwrap();
    assert_eq!(
        (elastic.solver.max_cuts, elastic.solver.relaxation_steps),
        (8, 200)
    );

    let text = biot_fracture("max_resolves = 3\n[solver]\nmax_cuts = 0\nrelaxation_steps = 50\n");
    let case = load(&text).unwrap();
    assert_eq!(case.solver.max_cuts, 0);
    assert_eq!(case.solver.relaxation_steps, 50);
    assert_eq!(case.fracture.as_ref().unwrap().max_resolves, 3);
}

/// Requirement: an out-of-range, non-integer or misplaced limit is an error naming the line and
/// the key: max_cuts >= 0, relaxation_steps >= 1, max_resolves >= 1, viscous_regularization a
/// time >= 0; max_cuts only with fixed steps, relaxation_steps only with `[fracture]`, all four
/// only under model biot.
#[test]
fn solver_and_crack_limits_are_checked() {
    let check = |text: &str, needle: &str, key: &str, fragments: &[&str]| {
        expect_error(text, line_of(text, needle), key, fragments);
    };
    let text = biot_fracture("[solver]\nmax_cuts = -1\n");
    check(
        &text,
        "max_cuts",
        "[solver] max_cuts",
        &["expected a number of halvings >= 0, got -1"],
    );
    let text = biot_fracture("[solver]\nmax_cuts = \"8\"\n");
    check(&text, "max_cuts", "[solver] max_cuts", &["integer"]);
    let text = biot_fracture("[solver]\nrelaxation_steps = 0\n");
    check(
        &text,
        "relaxation_steps",
        "[solver] relaxation_steps",
        &["expected a number of pseudo-time steps >= 1, got 0"],
    );
    let text = biot_fracture("max_resolves = 0\n");
    check(
        &text,
        "max_resolves",
        "[fracture] max_resolves",
        &["expected a number of re-solves >= 1, got 0"],
    );
    let text = biot_fracture("viscous_regularization = \"-1 s\"\n");
    check(
        &text,
        "viscous_regularization",
        "[fracture] viscous_regularization",
        &["expected a number >= 0"],
    );
    let text = biot_fracture("viscous_regularization = \"1 m\"\n");
    check(
        &text,
        "viscous_regularization",
        "[fracture] viscous_regularization",
        &["a time"],
    );
    let text = biot_fracture("max_resolves = 2.5\n");
    check(
        &text,
        "max_resolves",
        "[fracture] max_resolves",
        &["integer"],
    );

    // Misplaced: adaptive steps, no cracks, elasticity.
    let adaptive = biot_fracture("[solver]\nmax_cuts = 4\n")
        .replace("theta = 0.5\n", "theta = 0.5\nadapt = true\n");
    check(
        &adaptive,
        "max_cuts",
        "[solver] max_cuts",
        &["fixed steps", "[time] cut"],
    );
    let text = format!("{BIOT}\n[solver]\nrelaxation_steps = 10\n");
    check(
        &text,
        "relaxation_steps",
        "[solver] relaxation_steps",
        &["[fracture]"],
    );
    for key in ["max_cuts", "relaxation_steps"] {
        let text = full_with(
            "preset = \"direct\"",
            &format!("preset = \"direct\"\n{key} = 4"),
        );
        check(
            &text,
            key,
            &format!("[solver] {key}"),
            &["model = \"biot\""],
        );
    }
    let text = format!(
        "{FULL}\n[fracture]\ncracks = [\"notch\"]\ntensile_strength = \"2 MPa\"\nfracture_energy = \"10 J/m^2\"\nmax_resolves = 5\n"
    );
    check(
        &text,
        "max_resolves",
        "[fracture] max_resolves",
        &["model = \"biot\""],
    );
    let text = text.replace("max_resolves = 5", "viscous_regularization = \"1 s\"");
    check(
        &text,
        "viscous_regularization",
        "[fracture] viscous_regularization",
        &["model = \"biot\""],
    );
}

/// Requirement (reservoir loads): `hydrostatic = { level, density }` in place of `value` on a
/// pressure or pore_pressure condition gives the water's pressure rho_w |g| max(h - z, 0), the
/// elevation z against gravity and the level h times the condition's function; it needs gravity
/// and is no key of the other types.
#[test]
fn hydrostatic_pressure_follows_the_water() {
    let water = "[[bc]]\ngroup = \"inner\"\ntype = \"pressure\"\nvalue = \"10 MPa\"\n";
    let hydro = "[[bc]]\ngroup = \"inner\"\ntype = \"pressure\"\nhydrostatic = { level = \"80 m\", density = \"1 g/cm^3\" }\n";
    let case = load(&FULL.replacen(water, hydro, 1)).unwrap();
    let bc = &case.bcs[2];
    let BcKind::Pressure(BoundaryPressure::Hydrostatic(h)) = bc.kind else {
        panic!("{:?}", bc.kind);
    };
    assert!(h.level == 80.0 && close(h.density, 1000.0), "{h:?}");
    assert_eq!(
        bc.component_locs[0].as_ref().unwrap().key,
        "[[bc]] hydrostatic"
    );
    // gravity [0, -9.81]: z is y; a function (model biot) of 1.25 puts the level at 100 m
    let (g, p) = ([0.0, -9.81, 0.0], BoundaryPressure::Hydrostatic(h));
    assert!(close(
        p.at(&[3.0, 40.0, 0.0], 1.25, &g),
        1000.0 * 9.81 * 60.0
    ));
    assert_eq!(p.at(&[3.0, 100.5, 0.0], 1.25, &g), 0.0);
    // gravity along any axis: z is the height against it
    let tilted = [-6.0, 0.0, -8.0];
    assert!(close(
        p.at(&[-3.0, 7.0, -4.0], 1.0, &tilted),
        1000.0 * 10.0 * 85.0
    ));
    let table = TimeFunction::Table(vec![[0.0, 0.5], [10.0, 1.25], [20.0, 0.75]]);
    assert_eq!(table.range(), (0.5, 1.25));
    // the default density is water's
    let case = load(&FULL.replacen(
        water,
        "[[bc]]\ngroup = \"inner\"\ntype = \"pressure\"\nhydrostatic = { level = \"3 m\" }\n",
        1,
    ))
    .unwrap();
    assert!(matches!(
        case.bcs[2].kind,
        BcKind::Pressure(BoundaryPressure::Hydrostatic(Hydrostatic { density, .. })) if density == 1000.0
    ));
    // errors, each at its line and key
    let both = "[[bc]]\ngroup = \"inner\"\ntype = \"pressure\"\nhydrostatic = { level = \"3 m\" }\nvalue = \"1 MPa\"\n";
    let text = FULL.replacen(water, both, 1);
    expect_error(
        &text,
        line_of(&text, "value = \"1 MPa\""),
        "[[bc]] value",
        &["either value or hydrostatic"],
    );
    let text = FULL
        .replacen(
            water,
            "[[bc]]\ngroup = \"inner\"\ntype = \"pressure\"\nhydrostatic = { level = \"3 m\" }\n",
            1,
        )
        .replacen("gravity = [0.0, \"-9.81 m/s^2\"]\n", "", 1);
    expect_error(
        &text,
        line_of(&text, "hydrostatic ="),
        "[[bc]] hydrostatic",
        &["needs [physics] gravity"],
    );
    let text = full_with("ux = 0.0", "hydrostatic = { level = \"3 m\" }");
    expect_error(
        &text,
        line_of(&text, "hydrostatic ="),
        "[[bc]] hydrostatic",
        &["not a key of a displacement"],
    );
    let text = full_with(
        "value = [\"0 Pa\", \"-1 MPa\"]",
        "hydrostatic = { level = \"3 m\" }",
    );
    expect_error(
        &text,
        line_of(&text, "hydrostatic ="),
        "[[bc]] hydrostatic",
        &["not a key of a traction"],
    );
    let text = FULL.replacen(water, "[[bc]]\ngroup = \"inner\"\ntype = \"pressure\"\nhydrostatic = { level = \"3 m\", density = \"-1 kg/m^3\" }\n", 1);
    expect_error(
        &text,
        line_of(&text, "hydrostatic ="),
        "[[bc]] hydrostatic density",
        &["positive"],
    );
    let text = FULL.replacen(
        water,
        "[[bc]]\ngroup = \"inner\"\ntype = \"pressure\"\nhydrostatic = { level = \"3 s\" }\n",
        1,
    );
    expect_error(
        &text,
        line_of(&text, "hydrostatic ="),
        "[[bc]] hydrostatic level",
        &[],
    );
}

/// A hydrostatic level that never reaches its group is a warning naming the condition's line.
#[test]
fn a_hydrostatic_level_below_its_group_is_a_warning() {
    let water = "[[bc]]\ngroup = \"inner\"\ntype = \"pressure\"\nvalue = \"10 MPa\"\n";
    let hydro =
        "[[bc]]\ngroup = \"inner\"\ntype = \"pressure\"\nhydrostatic = { level = \"2 m\" }\n";
    let text = FULL.replacen(water, hydro, 1);
    let case = load(&text).unwrap();
    assert!(case.hydrostatic_warnings(|_| 1.5).is_empty());
    let w = case.hydrostatic_warnings(|_| 2.5);
    assert_eq!(w.len(), 1, "{w:?}");
    let line = line_of(&text, "hydrostatic =");
    assert!(w[0].contains(&format!("case.toml:{line}:")), "{}", w[0]);
    assert!(
        w[0].contains("loads nothing") && w[0].contains("\"inner\""),
        "{}",
        w[0]
    );
}
