//! Requirement: P2 linear elasticity reproduces Lame's thick-walled cylinder (VERIFICATION.md), in
//! plane strain (cases/lame-2d) and in 3D (cases/lame-3d), below 0.5 % relative L2 error of the
//! radial displacement on the default meshes, and converges at order >= 2.7 in L2 under refinement
//! (P1: order 2).

use porofrac_tests::*;

fn radial_error(summary: &serde_json::Value) -> f64 {
    summary["errors"]["radial_displacement_l2_rel"]
        .as_f64()
        .expect("summary has no radial error")
}

/// Runs `case` at each gmsh size factor on 2 ranks with a tight solver tolerance (rtol 1e-12, so
/// the solver error stays far below the discretisation error); returns (DOFs, relative L2 error
/// of u_r) per mesh, after checking the element kind.
fn refinement_study(
    case: &str,
    size_factors: &[f64],
    edits: &[(&str, &str)],
    kind: &str,
) -> Vec<(f64, f64)> {
    size_factors
        .iter()
        .map(|f| {
            let line = format!("[mesh]\nsize_factor = {f}\n");
            let mut all = vec![("[mesh]\n", line.as_str())];
            all.extend_from_slice(edits);
            let s = run_case(case, &all, 2, &["-ksp_rtol", "1e-12"]).summary;
            assert_eq!(s["mesh"]["kind"], kind);
            (s["dofs"].as_f64().unwrap(), radial_error(&s))
        })
        .collect()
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

fn assert_orders(what: &str, runs: &[(f64, f64)], dim: f64, min_order: f64) {
    let p = orders(runs, dim);
    eprintln!("{what} (DOFs, error): {runs:?}, orders {p:?}");
    assert!(
        p.iter().all(|&q| q >= min_order),
        "{what}: observed orders {p:?} from {runs:?}"
    );
}

#[test]
fn lame_2d_default_mesh_error_below_half_percent() {
    let e = radial_error(&run_case("lame-2d", &[], 2, &[]).summary);
    assert!(e < 5e-3, "relative L2 error of u_r = {e}");
}

#[test]
fn lame_3d_default_mesh_error_below_half_percent() {
    let e = radial_error(&run_case("lame-3d", &[], 2, &[]).summary);
    assert!(e < 5e-3, "relative L2 error of u_r = {e}");
}

#[test]
fn lame_2d_p2_converges_at_order_three() {
    // P2 isoparametric elements converge at order 3 in L2 (VERIFICATION.md); unstructured meshes
    // and the pre-asymptotic first mesh scatter the observed order, hence the 2.7 floor.
    let runs = refinement_study("lame-2d", &[4.0, 2.0, 1.0, 0.5], &[], "tri6");
    assert_orders("lame-2d P2", &runs, 2.0, 2.7);
}

#[test]
fn lame_3d_p2_converges_at_order_three() {
    // Halving h three times; the finest mesh has about 110k DOFs.
    let runs = refinement_study("lame-3d", &[2.0, 1.0, 0.5, 0.25], &[], "tet10");
    assert_orders("lame-3d P2", &runs, 3.0, 2.7);
}

#[test]
fn lame_2d_p1_converges_at_order_two() {
    // Linear triangles (order = 1): L2 order 2; 1.8 leaves room for unstructured meshes.
    let runs = refinement_study(
        "lame-2d",
        &[2.0, 1.0, 0.5],
        &[("order = 2", "order = 1")],
        "tri3",
    );
    assert_orders("lame-2d P1", &runs, 2.0, 1.8);
}
