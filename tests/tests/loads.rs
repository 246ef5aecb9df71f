//! Requirement: body force (gravity), traction and Dirichlet conditions by group name give the
//! exact solutions that P1/P2 elements reproduce exactly: a laterally confined column under its
//! own weight (quadratic displacement, cases/block-2d) and a block under a uniform lateral
//! traction (linear displacement, uniform stress with sigma_zz = nu sigma_xx in plane strain).

use porofrac_tests::*;

/// Per-component (min, max) of a field in the run's .h5, read back with h5py.
fn field_range(run: &CaseRun, case: &str, field: &str) -> (Vec<f64>, Vec<f64>) {
    let h5 = run.out.join(format!("{case}.h5"));
    let r = command(
        PYTHON,
        &[
            script("field_range.py").to_str().unwrap(),
            h5.to_str().unwrap(),
            field,
        ],
        60,
    )
    .ok();
    let v: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    let list = |k: &str| {
        v[k].as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect()
    };
    (list("min"), list("max"))
}

#[test]
fn column_under_its_own_weight_is_exact_with_p2() {
    // The exact u_y is quadratic in y: P2 reproduces it, so only the solver (rtol 1e-12) and
    // round-off remain; 1e-9 leaves three orders of margin.
    let run = run_case("block-2d", &[], 2, &[]);
    let e = run.summary["errors"]["displacement_l2_rel"]
        .as_f64()
        .unwrap();
    assert!(e < 1e-9, "relative L2 error {e}");
    // sigma_yy ranges from -rho g H at the base to 0 at the top (cell averages: within one cell
    // of either end), sigma_xx = sigma_zz = nu/(1-nu) sigma_yy.
    let (min, max) = field_range(&run, "block-2d", "stress");
    let rho_g_h = 2500.0 * 9.81 * 2.0;
    assert!(
        min[4] < -0.8 * rho_g_h && min[4] > -rho_g_h,
        "sigma_yy min {}",
        min[4]
    );
    assert!(
        max[4] < 0.0 && max[4] > -0.2 * rho_g_h,
        "sigma_yy max {}",
        max[4]
    );
    let k0 = 0.25 / 0.75;
    assert!(
        (min[0] - k0 * min[4]).abs() < 1e-6 * rho_g_h
            && (min[8] - k0 * min[4]).abs() < 1e-6 * rho_g_h
    );
}

#[test]
fn uniform_traction_gives_uniform_stress_p1_and_p2() {
    for order in ["order = 1", "order = 2"] {
        let edits = [
            ("order = 2", order),
            ("gravity = [0.0, \"-9.81 m/s^2\"]\n", ""),
            (
                "group = \"right\"\ntype = \"displacement\"\nux = 0.0",
                "group = \"right\"\ntype = \"traction\"\nvalue = [\"1 MPa\", 0.0]",
            ),
            ("[exact]\nkind = \"self_weight\"\nheight = \"2 m\"\n", ""),
        ];
        let run = run_case("block-2d", &edits, 2, &[]);
        let (min, max) = field_range(&run, "block-2d", "stress");
        // Uniform stress: every cell has sigma_xx = t, sigma_yy = sigma_xy = 0, sigma_zz = nu t;
        // the solver tolerance (rtol 1e-12) bounds the deviation far below 1e-8 t.
        let t = 1e6;
        let expect = [t, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.25 * t];
        for c in 0..9 {
            assert!(
                (min[c] - expect[c]).abs() < 1e-8 * t && (max[c] - expect[c]).abs() < 1e-8 * t,
                "{order}: stress component {c} spans [{}, {}], expected {}",
                min[c],
                max[c],
                expect[c]
            );
        }
    }
}
