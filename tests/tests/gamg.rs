//! Requirement: on the 3D case with at least 100k DOFs, CG + GAMG (with the rigid-body near-null
//! space) converges to rtol 1e-8 in at most 40 iterations, and summary.json reports the count.

use porofrac_tests::*;

#[test]
fn lame_3d_100k_dofs_cg_gamg_within_40_iterations() {
    let edits = [
        ("[mesh]\n", "[mesh]\nsize_factor = 0.25\n"),
        ("ksp_rtol = 1e-10", "ksp_rtol = 1e-8"),
    ];
    let s = run_case("lame-3d", &edits, 2, &[]).summary;
    let dofs = s["dofs"].as_u64().unwrap();
    let its = s["solver"]["iterations"].as_u64().unwrap();
    assert!(dofs >= 100_000, "only {dofs} DOFs");
    assert_eq!(s["solver"]["ksp_type"], "cg");
    assert_eq!(s["solver"]["pc_type"], "gamg");
    assert!(
        s["solver"]["converged_reason"].as_i64().unwrap() > 0,
        "{}",
        s["solver"]
    );
    assert!(its <= 40, "{its} CG iterations on {dofs} DOFs");
    // The solution must still be right: the discretisation error, not the solver, dominates.
    let e = s["errors"]["radial_displacement_l2_rel"].as_f64().unwrap();
    assert!(e < 5e-3, "error {e}");
}
