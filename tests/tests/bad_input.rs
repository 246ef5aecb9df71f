//! Requirement: bad input gets a one-paragraph message naming the file, the line or key and what
//! was expected, exit code 2, no panic and no backtrace, and every rank exits (run under
//! `mpirun -n 2`; a hang would hit the timeout and fail the test).

use porofrac_tests::*;
use std::path::Path;

/// Runs `porofrac run` on 2 ranks and checks the failure is a clean input error whose message
/// contains every string of `expect`.
fn assert_input_error(case_file: &Path, expect: &[&str]) {
    let out = case_file.parent().unwrap().join("out");
    let r = mpirun(
        2,
        &[
            "run",
            case_file.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
        120,
    );
    assert!(
        r.code.is_some(),
        "porofrac hung (killed after the timeout)\nstderr:\n{}",
        r.stderr
    );
    assert_eq!(
        r.code,
        Some(2),
        "exit code\nstdout:\n{}\nstderr:\n{}",
        r.stdout,
        r.stderr
    );
    for bad in ["panicked", "RUST_BACKTRACE", "stack backtrace", "MPI_ABORT"] {
        assert!(
            !r.stderr.contains(bad),
            "stderr shows {bad:?}:\n{}",
            r.stderr
        );
    }
    let errors: Vec<&str> = r
        .stderr
        .lines()
        .filter(|l| l.starts_with("porofrac: error:"))
        .collect();
    assert_eq!(
        errors.len(),
        1,
        "expected exactly one error message (from one rank):\n{}",
        r.stderr
    );
    for e in expect {
        assert!(errors[0].contains(e), "message lacks {e:?}:\n{}", errors[0]);
    }
}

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
