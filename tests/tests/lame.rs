//! Requirement: P2 linear elasticity reproduces Lame's thick-walled cylinder (VERIFICATION.md), in
//! plane strain (cases/lame-2d) and in 3D (cases/lame-3d), below 0.5 % relative L2 error of the
//! radial displacement on the default meshes, and converges at order >= 2.7 in L2 under refinement.

use porofrac_tests::*;

fn radial_error(summary: &serde_json::Value) -> f64 {
    summary["errors"]["radial_displacement_l2_rel"]
        .as_f64()
        .expect("summary has no radial error")
}

/// Runs a case variant with the given gmsh size factor on 2 ranks with a tight solver tolerance
/// (rtol 1e-12, so the solver error stays far below the discretisation error); returns
/// (DOFs, relative L2 error of u_r).
fn refine_run(case: &str, size_factor: f64) -> (f64, f64) {
    let dir = tempfile::tempdir().unwrap();
    let line = format!("[mesh]\nsize_factor = {size_factor}\n");
    let file = case_variant(case, dir.path(), &[("[mesh]\n", &line)]);
    let out = dir.path().join("out");
    mpirun(
        2,
        &[
            "run",
            file.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "-ksp_rtol",
            "1e-12",
        ],
        600,
    )
    .ok();
    let s = summary(&out);
    (s["dofs"].as_f64().unwrap(), radial_error(&s))
}

/// Observed orders between consecutive meshes, with h ~ DOFs^(-1/dim) (unstructured meshes:
/// the DOF count measures the resolution better than gmsh's target size).
fn orders(runs: &[(f64, f64)], dim: f64) -> Vec<f64> {
    runs.windows(2)
        .map(|w| {
            let (n0, e0) = w[0];
            let (n1, e1) = w[1];
            (e0 / e1).ln() / ((n1 / n0).ln() / dim)
        })
        .collect()
}

#[test]
fn lame_2d_default_mesh_error_below_half_percent() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    mpirun(
        2,
        &[
            "run",
            case("lame-2d").to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
        300,
    )
    .ok();
    let e = radial_error(&summary(&out));
    assert!(e < 5e-3, "relative L2 error of u_r = {e}");
}

#[test]
fn lame_3d_default_mesh_error_below_half_percent() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    mpirun(
        2,
        &[
            "run",
            case("lame-3d").to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
        300,
    )
    .ok();
    let e = radial_error(&summary(&out));
    assert!(e < 5e-3, "relative L2 error of u_r = {e}");
}

#[test]
fn lame_2d_p2_converges_at_order_three() {
    // P2 isoparametric elements converge at order 3 in L2 (VERIFICATION.md); unstructured meshes
    // and the pre-asymptotic first mesh scatter the observed order, hence the 2.7 floor.
    let runs: Vec<_> = [4.0, 2.0, 1.0, 0.5]
        .iter()
        .map(|&f| refine_run("lame-2d", f))
        .collect();
    let p = orders(&runs, 2.0);
    eprintln!("lame-2d (DOFs, error): {runs:?}, orders {p:?}");
    assert!(
        p.iter().all(|&q| q >= 2.7),
        "observed orders {p:?} from {runs:?}"
    );
}

#[test]
fn lame_3d_p2_converges_at_order_three() {
    // Halving h three times; the finest mesh has about 110k DOFs.
    let runs: Vec<_> = [2.0, 1.0, 0.5, 0.25]
        .iter()
        .map(|&f| refine_run("lame-3d", f))
        .collect();
    let p = orders(&runs, 3.0);
    eprintln!("lame-3d (DOFs, error): {runs:?}, orders {p:?}");
    assert!(
        p.iter().all(|&q| q >= 2.7),
        "observed orders {p:?} from {runs:?}"
    );
}

#[test]
fn lame_2d_p1_converges_at_order_two() {
    // Linear triangles (order = 1): L2 order 2; 1.8 leaves room for unstructured meshes.
    let runs: Vec<_> = [2.0, 1.0, 0.5]
        .iter()
        .map(|&f| {
            let dir = tempfile::tempdir().unwrap();
            let line = format!("[mesh]\nsize_factor = {f}\n");
            let file = case_variant(
                "lame-2d",
                dir.path(),
                &[("[mesh]\n", &line), ("order = 2", "order = 1")],
            );
            let out = dir.path().join("out");
            mpirun(
                2,
                &[
                    "run",
                    file.to_str().unwrap(),
                    "--out",
                    out.to_str().unwrap(),
                    "-ksp_rtol",
                    "1e-12",
                ],
                600,
            )
            .ok();
            let s = summary(&out);
            assert_eq!(s["mesh"]["kind"], "tri3");
            (s["dofs"].as_f64().unwrap(), radial_error(&s))
        })
        .collect();
    let p = orders(&runs, 2.0);
    eprintln!("lame-2d P1 (DOFs, error): {runs:?}, orders {p:?}");
    assert!(
        p.iter().all(|&q| q >= 1.8),
        "observed orders {p:?} from {runs:?}"
    );
}
