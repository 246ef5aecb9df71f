//! Requirement (solver limits): `[solver] max_cuts` bounds how many times in a row a fixed step
//! whose Newton solve failed is halved before the run stops with exit code 3, and `[solver]
//! relaxation_steps` bounds the pseudo-time steps of the station relaxation (the last resort
//! of a run with cracks after Newton failed with every line search), each as given in the case.
//!
//! A linear solver that never converges (one GMRES iteration, no preconditioner) makes every
//! Newton solve fail, so the number of attempts is known exactly.

use porofrac_tests::*;

/// `[solver] preset = "direct"` followed by `keys` and a linear solver that never converges.
fn failing_solver(keys: &str) -> String {
    format!(
        "preset = \"direct\"\n{keys}\n[solver.petsc]\nksp_type = \"gmres\"\npc_type = \"none\"\n\
         ksp_max_it = 1"
    )
}

/// Runs the variant of case `name` with `edits` on 2 ranks with extra `args`; it must stop with
/// exit code 3 (the run cannot go on).
fn run_stopped(name: &str, edits: &[(&str, &str)], args: &[&str]) -> Run {
    let (_dir, _out, r) = run_variant(name, edits, 2, args);
    assert_eq!(
        r.code,
        Some(3),
        "stdout:\n{}\nstderr:\n{}",
        r.stdout,
        r.stderr
    );
    r
}

#[test]
fn max_cuts_bounds_the_halvings_of_a_fixed_step() {
    // cases/terzaghi, fixed steps of 4.1735 s: halved to 2.087 s, then to 1.043 s; the third
    // failure would be a third halving, one more than max_cuts = 2 allows (the default is 8).
    let solver = failing_solver("max_cuts = 2");
    let r = run_stopped("terzaghi", &[("preset = \"direct\"", &solver)], &[]);
    let cuts: Vec<&str> = r
        .stdout
        .lines()
        .filter(|l| l.contains("cutting dt to"))
        .collect();
    assert_eq!(cuts.len(), 2, "{}", r.stdout);
    assert!(cuts[0].ends_with("cutting dt to 2.087e0 s"), "{}", cuts[0]);
    assert!(cuts[1].ends_with("cutting dt to 1.043e0 s"), "{}", cuts[1]);
    let stop = "t = 1.043375e0 s: dt was cut 2 times to 1.043e0 s";
    assert!(r.stderr.contains(stop), "no {stop:?} in {}", r.stderr);
}

#[test]
fn relaxation_steps_bounds_the_pseudo_time_steps_of_a_station() {
    // cases/stepwise (with cracks), max_cuts = 0: the first station's solves are Newton, Newton
    // with full steps, Newton with the other line search, relaxation_steps pseudo-time steps and
    // the final Newton, each one SNES solve (one "0 SNES Function norm" line of -snes_monitor).
    // Every pseudo-step fails and multiplies its shift by 10, from 0.1 to past the 1e8 that ends
    // the relaxation after 10 steps: 3 and 5 stay below that.
    for n in [3, 5] {
        let solver = failing_solver(&format!("max_cuts = 0\nrelaxation_steps = {n}"));
        let edits = [("preset = \"direct\"", solver.as_str())];
        let r = run_stopped("stepwise", &edits, &["-snes_monitor"]);
        let solves = r
            .stdout
            .lines()
            .filter(|l| l.trim_start().starts_with("0 SNES Function norm"))
            .count();
        assert_eq!(solves, 3 + n + 1, "relaxation_steps = {n}:\n{}", r.stdout);
        let relaxed = "relaxing the station in pseudo-time";
        assert!(r.stdout.contains(relaxed), "{}", r.stdout);
    }
}
