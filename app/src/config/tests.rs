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
    assert_eq!(case.bcs[2].kind, BcKind::Pressure(10e6));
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
    let text = full_with("model = \"elasticity\"", "model = \"biot\"");
    expect_error(
        &text,
        line_of(&text, "model"),
        "[physics] model",
        &["unknown model \"biot\"", "\"elasticity\""],
    );
    let text = full_with("preset = \"direct\"", "preset = \"ilu\"");
    expect_error(
        &text,
        line_of(&text, "preset"),
        "[solver] preset",
        &["\"gamg\"", "\"direct\""],
    );
    let text = full_with("type = \"pressure\"", "type = \"flux\"");
    expect_error(
        &text,
        line_of(&text, "\"flux\""),
        "[[bc]] type",
        &["\"displacement\", \"pressure\", \"traction\""],
    );
    let text = full_with("plane = \"strain\"", "plane = \"axi\"");
    expect_error(
        &text,
        line_of(&text, "plane"),
        "[physics] plane",
        &["\"strain\""],
    );
    let text = full_with("kind = \"lame\"", "kind = \"sneddon\"");
    expect_error(&text, line_of(&text, "kind"), "[exact] kind", &["\"lame\""]);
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
