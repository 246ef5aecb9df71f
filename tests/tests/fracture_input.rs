//! Requirement (issue 4, bad input): a crack group that does not exist, is not a facet group or
//! is not interior, a tensile strength <= 0, and a negative leak-off coefficient or one in a model
//! without fluid, each give one clear message naming the file, line and key, exit code 2 and
//! every rank exits.

use porofrac_tests::*;

fn sneddon(dir: &std::path::Path, edits: &[(&str, &str)]) -> std::path::PathBuf {
    case_variant("sneddon", dir, edits)
}

#[test]
fn crack_group_not_in_the_mesh() {
    let d = tempfile::tempdir().unwrap();
    let f = sneddon(d.path(), &[("cracks = [\"crack\"]", "cracks = [\"crak\"]")]);
    assert_input_error(
        &f,
        &[
            "case.toml:",
            "[fracture] cracks",
            "\"crak\" is not in the mesh",
            "\"crack\" (1D)",
        ],
    );
}

#[test]
fn crack_group_of_cells() {
    let d = tempfile::tempdir().unwrap();
    let f = sneddon(
        d.path(),
        &[("cracks = [\"crack\"]", "cracks = [\"plane\"]")],
    );
    assert_input_error(
        &f,
        &[
            "case.toml:",
            "\"plane\" is 2D",
            "1D group of interior facets",
        ],
    );
}

#[test]
fn crack_on_the_boundary() {
    let d = tempfile::tempdir().unwrap();
    let f = sneddon(
        d.path(),
        &[("cracks = [\"crack\"]", "cracks = [\"outer\"]")],
    );
    assert_input_error(
        &f,
        &["case.toml:", "\"outer\" cannot be split", "on the boundary"],
    );
}

#[test]
fn tensile_strength_not_positive() {
    let d = tempfile::tempdir().unwrap();
    let f = sneddon(
        d.path(),
        &[(
            "tensile_strength = \"1 MPa\"",
            "tensile_strength = \"-1 MPa\"",
        )],
    );
    assert_input_error(
        &f,
        &["case.toml:", "[fracture] tensile_strength", "positive"],
    );
}

#[test]
fn leakoff_coefficient_negative() {
    let d = tempfile::tempdir().unwrap();
    let f = case_variant(
        "stepwise",
        d.path(),
        &[(
            "fracture_energy = \"10 J/m^2\"",
            "fracture_energy = \"10 J/m^2\"\nleakoff_coefficient = \"-1e-5 m/s^(1/2)\"",
        )],
    );
    assert_input_error(
        &f,
        &["case.toml:", "[fracture] leakoff_coefficient", ">= 0"],
    );
}

#[test]
fn leakoff_without_fluid() {
    let d = tempfile::tempdir().unwrap();
    let f = sneddon(
        d.path(),
        &[(
            "lip_pressure = \"1 MPa\"",
            "lip_pressure = \"1 MPa\"\nleakoff_coefficient = \"1e-5 m/s^(1/2)\"",
        )],
    );
    assert_input_error(
        &f,
        &[
            "case.toml:",
            "[fracture] leakoff_coefficient",
            "model = \"biot\"",
        ],
    );
}

#[test]
fn injection_off_the_crack_path() {
    let d = tempfile::tempdir().unwrap();
    let f = case_variant(
        "stepwise",
        d.path(),
        &[("point = [0.0, 0.0]", "point = [0.0, 1.0]")],
    );
    assert_input_error(
        &f,
        &[
            "case.toml:",
            "[[source]]",
            "not on a crack or crack path",
            "nearest",
        ],
    );
}

#[test]
fn lip_pressure_in_model_biot() {
    let d = tempfile::tempdir().unwrap();
    let f = case_variant(
        "stepwise",
        d.path(),
        &[(
            "fracture_energy = \"10 J/m^2\"",
            "fracture_energy = \"10 J/m^2\"\nlip_pressure = \"1 MPa\"",
        )],
    );
    assert_input_error(&f, &["case.toml:", "lip_pressure", "pore pressure field"]);
}

#[test]
fn under_resolved_process_zone_is_a_warning_naming_the_numbers() {
    // cases/stepwise: E' G_f/sigma_t^2 = 15e9 Pa x 10 J/m^2 / (2 MPa)^2 = 3.8e-2 m against 5e-2 m
    // elements along the path. One step is enough: the warning comes before the time loop.
    let run = run_case(
        "stepwise",
        &[
            ("t_end = \"1 s\"", "t_end = \"0.05 s\""),
            (
                "output_times = [\"0.5 s\", \"1 s\"]",
                "output_times = [\"0.05 s\"]",
            ),
        ],
        2,
        &["--quiet"],
    );
    let warnings: Vec<&str> = run
        .run
        .stderr
        .lines()
        .filter(|l| l.contains("warning") && l.contains("process zone"))
        .collect();
    assert_eq!(warnings.len(), 1, "stderr:\n{}", run.run.stderr);
    // gmsh places the path nodes to about 1e-4 of the target size
    for s in ["case.toml", "3.750e-2 m", "(5.00", "e-2 m)", "fewer than 3"] {
        assert!(warnings[0].contains(s), "{s:?} missing in {}", warnings[0]);
    }
}
