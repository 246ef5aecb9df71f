//! Requirement (Biot, issue 3 item 4): a model in equilibrium with its in-situ state (`[initial]`
//! total stress and pore pressure) starts, and stays, with zero displacement. The Terzaghi column
//! under its 10 kPa load, given that load as its in-situ vertical stress and a uniform 50 kPa pore
//! pressure held on its drained top, must not consolidate; without `[initial]` it settles (the
//! control, so the check can fail).

use porofrac_tests::*;

/// The last row of the probe columns (settlement, base pressure) of history.csv.
fn last_probes(run: &CaseRun) -> (f64, f64) {
    let text = std::fs::read_to_string(run.out.join("history.csv")).unwrap();
    let last: Vec<f64> = text
        .lines()
        .last()
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    (last[4], last[5])
}

const SHORT: [(&str, &str); 2] = [
    ("t_end = \"8347 s\"", "t_end = \"83.47 s\""),
    (
        "output_times = [\"4.1735 s\", \"83.47 s\", \"834.7 s\", \"4173.5 s\", \"8347 s\"]",
        "output_times = [\"83.47 s\"]",
    ),
];

#[test]
fn in_situ_equilibrium_starts_and_stays_at_zero_displacement() {
    let mut edits = SHORT.to_vec();
    edits.push((
        "type = \"pore_pressure\"\nvalue = 0.0",
        "type = \"pore_pressure\"\nvalue = \"50 kPa\"",
    ));
    edits.push(("[solver]", "[initial]\nstress = [\"-5 kPa\", \"-10 kPa\", \"-5 kPa\"]\npore_pressure = \"50 kPa\"\n\n[solver]"));
    let run = run_case("terzaghi", &edits, 2, &["--quiet"]);
    let (settlement, base_pressure) = last_probes(&run);
    // The control below settles by about 1 mm by then; round-off leaves some 1e-16 m.
    assert!(
        settlement.abs() < 1e-12,
        "in-situ equilibrium moved by {settlement} m"
    );
    assert!(
        (base_pressure - 5e4).abs() < 1e-9 * 5e4,
        "base pressure {base_pressure} Pa"
    );

    let control = run_case("terzaghi", &SHORT, 2, &["--quiet"]);
    let (settlement, _) = last_probes(&control);
    assert!(
        settlement < -1e-4,
        "the loaded column without [initial] should settle, got {settlement} m"
    );
}
