//! Requirement: bad input gets a one-paragraph message naming the file, the line or key and what
//! was expected, exit code 2, no panic and no backtrace, and every rank exits (run under
//! `mpirun -n 2`; a hang would hit the timeout and fail the test).

use porofrac_tests::*;
use std::path::Path;

fn variant(dir: &Path, edits: &[(&str, &str)]) -> std::path::PathBuf {
    case_variant("lame-2d", dir, edits)
}

#[test]
fn malformed_toml_names_file_and_line() {
    let d = tempfile::tempdir().unwrap();
    let f = variant(d.path(), &[("[physics]", "[physics")]);
    assert_input_error(&f, &["case.toml:", ":11"]);
}

#[test]
fn unknown_key_is_named() {
    let d = tempfile::tempdir().unwrap();
    let f = variant(
        d.path(),
        &[(
            "poisson_ratio = 0.2",
            "poisson_ratio = 0.2\npoison_ratio = 0.2",
        )],
    );
    assert_input_error(&f, &["case.toml:", "poison_ratio"]);
}

#[test]
fn wrong_type_is_named() {
    let d = tempfile::tempdir().unwrap();
    let f = variant(d.path(), &[("order = 2", "order = \"two\"")]);
    assert_input_error(&f, &["case.toml:", "order"]);
}

#[test]
fn missing_mesh_file_is_named() {
    let d = tempfile::tempdir().unwrap();
    let f = variant(
        d.path(),
        &[("file = \"annulus.geo\"", "file = \"no-such-mesh.msh\"")],
    );
    assert_input_error(&f, &["case.toml:", "no-such-mesh.msh"]);
}

#[test]
fn geo_rejected_by_gmsh_shows_gmsh_error() {
    let d = tempfile::tempdir().unwrap();
    let geo = d.path().join("broken.geo");
    std::fs::write(
        &geo,
        "Point(1) = {0, 0, 0, 0.1};\nLine(1) = {1, 2};\nPlane Surface(1) = {7};\n",
    )
    .unwrap();
    let f = variant(
        d.path(),
        &[(
            "file = \"annulus.geo\"",
            &format!("file = \"{}\"", geo.display()),
        )],
    );
    assert_input_error(&f, &["broken.geo"]);
}

#[test]
fn absent_boundary_group_is_named_with_line() {
    let d = tempfile::tempdir().unwrap();
    let f = variant(d.path(), &[("group = \"inner\"", "group = \"innr\"")]);
    assert_input_error(&f, &["case.toml:", "innr", "inner"]);
}

#[test]
fn negative_youngs_modulus_is_rejected() {
    let d = tempfile::tempdir().unwrap();
    let f = variant(d.path(), &[("\"24 GPa\"", "\"-24 GPa\"")]);
    assert_input_error(&f, &["case.toml:", "youngs_modulus"]);
}

#[test]
fn poisson_ratio_of_one_half_is_rejected() {
    let d = tempfile::tempdir().unwrap();
    let f = variant(d.path(), &[("poisson_ratio = 0.2", "poisson_ratio = 0.5")]);
    assert_input_error(&f, &["case.toml:", "poisson_ratio", "0.5"]);
}
