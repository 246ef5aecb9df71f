//! Requirement (cases/dam-icold-2d, uncracked): the dam with a joint too strong to crack (100 MPa,
//! and G_f = 1 MJ/m^2, so that the stiff first branch reaches 2e-5 m of effective opening, far
//! beyond the micrometres of slip the thrust gives a contact penalty) under its own weight and the reservoir at 20, 40, 60 and 80 m (one step a day, 2 ranks):
//! - the supports' reactions are the loads: base_fy = the dam's weight rho_c g A (A = 2408 m^2 of
//!   dam) plus the water on the 80 m of reservoir floor, rho_w g h 80 m, to 1e-6 (the Newton
//!   tolerance is 1e-12 of the load scale; the floor's pressure is uniform, the weight's integrand
//!   constant); base_fx = -rho_w g h^2 / 2 (the thrust on the upstream face) to 1e-6 with the
//!   water at the crest (a node of the face) and to 1e-3 below it, where the water line cuts a
//!   facet of the face: the Gauss rule integrates the kinked max(h - y, 0) on that facet (about
//!   8 m) inexactly (measured 1.4e-5 of the thrust at 20 m, 5.2e-4 at 40 m; splitting the facet at
//!   the water line would make it exact);
//! - the crack's pressure at the mouth (the heel) is the reservoir's there, rho_w g h, to 1e-6;
//! - the crest displacement history starts from the gravity stage: zero at t = 0;
//! - the vertical stress along the base, away from the corners (10 m <= x <= 50 m), follows the
//!   trapezoidal beam theory N/B + 12 M (x - B/2)/B^3 (N the weight, M the moment of the weight
//!   and the thrust about the base's centre) within 15 % of its largest value: beam theory knows
//!   nothing of the foundation's flexibility or of the heel's and toe's corners (measured: 12.0 %
//!   at 20 m, 9.2 % at 40 m, 2.3 % at 60 m, 14.8 % at 80 m, where the heel is near tension).

use porofrac_tests::*;

const RHO_W_G: f64 = 1000.0 * 9.81;

#[test]
fn the_uncracked_dam_carries_its_weight_and_the_thrust_as_beam_theory_says() {
    let run = run_case(
        "dam-icold-2d",
        &[
            (
                "tensile_strength = \"1.3 MPa\"",
                "tensile_strength = \"100 MPa\"",
            ),
            (
                "fracture_energy = \"150 J/m^2\"",
                "fracture_energy = \"1e6 J/m^2\"",
            ),
            ("t_end = \"20 d\"", "t_end = \"4 d\""),
            ("dt = \"0.25 d\"", "dt = \"1 d\""),
            ("output_every = 4", "output_every = 1"),
        ],
        2,
        &[],
    );
    let h = History::read(&run.out);
    let weight = 2400.0 * 9.81 * (8.0 * 80.0 + 0.5 * 52.0 * 68.0);
    let levels = h.column("reservoir_level");
    assert_eq!(levels, [20.0, 40.0, 60.0, 80.0]);
    for (k, &level) in levels.iter().enumerate() {
        let thrust = RHO_W_G * level * level / 2.0;
        let floor = RHO_W_G * level * 80.0;
        let (fx, fy) = (h.column("base_fx")[k], h.column("base_fy")[k]);
        let tol = if level == 80.0 { 1e-6 } else { 1e-3 };
        assert!(
            (fx + thrust).abs() < tol * thrust,
            "h = {level} m: base_fx {fx:e} N/m, thrust {thrust:e} N/m"
        );
        assert!(
            (fy - weight - floor).abs() < 1e-6 * (weight + floor),
            "h = {level} m: base_fy {fy:e} N/m, weight {weight:e} + floor {floor:e} N/m"
        );
        let p = h.column("mouth_pressure")[k];
        assert!(
            (p - RHO_W_G * level).abs() < 1e-6 * RHO_W_G * level,
            "h = {level} m: mouth pressure {p:e} Pa"
        );
        assert_eq!(h.column("cracked_length")[k], 0.0, "h = {level} m");
    }

    let u = read_field(&run, "dam-icold-2d", "displacement");
    assert!(u.steps[0]
        .1
        .iter()
        .flat_map(|v| v.as_array().unwrap())
        .all(|c| c == 0.0));
    let stress = read_field(&run, "dam-icold-2d", "stress");
    // the dam's centroid: the 8 m x 80 m block and the triangle below the slope
    let (area, b) = (8.0 * 80.0 + 0.5 * 52.0 * 68.0, 60.0);
    let x_bar = (8.0 * 80.0 * 4.0 + 0.5 * 52.0 * 68.0 * (8.0 + 52.0 / 3.0)) / area;
    for (k, &level) in levels.iter().enumerate() {
        // moment about the base's centre, positive when it compresses the toe side (x > B/2)
        let m = -weight * (b / 2.0 - x_bar) + RHO_W_G * level.powi(3) / 6.0;
        let beam = |x: f64| -weight / b - 12.0 * m * (x - b / 2.0) / b.powi(3);
        let scale = beam(10.0).abs().max(beam(50.0).abs());
        let (_, values) = &stress.steps[k + 1];
        let mut worst: f64 = 0.0;
        for (x, s) in stress.coords.iter().zip(values) {
            // the dam's cells on the joint
            if !(x[1] > 0.0 && x[1] < 0.7 && (10.0..=50.0).contains(&x[0])) {
                continue;
            }
            let syy = s.as_array().unwrap()[4].as_f64().unwrap();
            worst = worst.max((syy - beam(x[0])).abs() / scale);
        }
        eprintln!("h = {level} m: sigma_yy along the base within {worst:.3} of beam theory");
        assert!(worst < 0.15, "h = {level} m: {worst:.3} from beam theory");
    }
}

/// Requirement (runs that cannot go on): a Biot run whose Newton fails on 2 ranks, with interface
/// elements across the partition (lip copies whose pressure is their parent's, owned by the other
/// rank), ends with exit 3 and the message naming the place of the largest residual, never a
/// panic. The dam with the reservoir raised to 72 m in one step and no pseudo-time or dt cuts to
/// fall back on (a known difficulty of the wet heel: see cases/dam-icold-2d/README.md).
const TABLE: &str = "[[0, 0], [\"4 d\", 1.0], [\"20 d\", 1.2]]";
const FAST: &str = "[[0, 0], [\"0.25 d\", 0.9], [\"4 d\", 1.1]]";

#[test]
fn a_failed_newton_across_the_partition_is_a_clean_stop() {
    let (_dir, out, run) = run_variant(
        "dam-icold-2d",
        &[
            // the level table of the four water conditions (each edit replaces one)
            (TABLE, FAST),
            (TABLE, FAST),
            (TABLE, FAST),
            (TABLE, FAST),
            ("t_end = \"20 d\"", "t_end = \"0.25 d\""),
            (
                "preset = \"direct\"",
                "preset = \"direct\"\nrelaxation_steps = 1\nmax_cuts = 0",
            ),
        ],
        2,
        &["--quiet"],
    );
    assert_eq!(run.code, Some(3), "{}", run.stderr);
    for bad in ["panicked", "MPI_ABORT"] {
        assert!(!run.stderr.contains(bad), "{}", run.stderr);
    }
    assert!(
        run.stderr.contains("the largest residual"),
        "{}",
        run.stderr
    );
    assert!(out.join("checkpoint.h5").exists());
}

/// The reservoir to 60 m in a day, then 1 m per quarter-day step (the level table of the case's
/// four water conditions, each edit replacing one).
const RISE: &str = "[[0, 0], [\"1 d\", 0.75], [\"6 d\", 1.0]]";

/// The water of the upstream face and the floor as a load only: no pore pressure there, so no
/// water gets into the crack or the ground (a dry crack).
fn dry_edits() -> Vec<(String, String)> {
    ["upstream", "floor"]
        .map(|g| {
            let bc = format!(
                "[[bc]]\ngroup = \"{g}\"\ntype = \"pore_pressure\"\nhydrostatic = {{ level = \"80 m\", density = \"1000 kg/m^3\" }}\nfunction = {{ type = \"table\", points = {TABLE} }}\n"
            );
            (bc, String::new())
        })
        .to_vec()
}

/// The coarse dam with the reservoir rising by `RISE` to `t_end` on `ranks` ranks, wet or dry.
fn cracking(ranks: usize, t_end: &str, dry: bool) -> History {
    let t_end = format!("t_end = \"{t_end}\"");
    let mut edits: Vec<(String, String)> = if dry { dry_edits() } else { Vec::new() };
    let conditions = if dry { 2 } else { 4 };
    edits.extend((0..conditions).map(|_| (TABLE.to_string(), RISE.to_string())));
    edits.push(("t_end = \"20 d\"".into(), t_end));
    edits.push(("output_every = 4".into(), "output_every = 1".into()));
    let edits: Vec<(&str, &str)> = edits
        .iter()
        .map(|(a, b)| (a.as_str(), b.as_str()))
        .collect();
    let run = run_case("dam-icold-2d", &edits, ranks, &["--quiet"]);
    History::read(&run.out)
}

/// The first output at which the joint's softened length exceeds its value at the first output
/// (after the gravity stage, the heel's corner point has softened in shear under the dam's
/// weight alone, with no opening): where the crack starts to run along the joint. Its level is
/// the critical level.
fn first_growth(h: &History) -> Option<usize> {
    let cracked = h.column("cracked_length");
    cracked.iter().position(|&c| c > cracked[0])
}

/// Requirement (cases/dam-icold-2d, cracking; the coarse mesh, 1 m cells along the joint, the
/// reservoir to 60 m in a day and then 1 m per quarter-day step; the full run is the README's):
/// - the crack starts at the heel: the heel's opening (CMOD) is past the end of the joint law's
///   elastic branch (d0 = 2.3e-7 m) before the softened length grows, and it stays on the
///   joint (the split length is the joint's 60 m at every output);
/// - CMOD and the softened (cracked) length grow monotonically with the level, wet (to 75 m)
///   and dry (to 78 m);
/// - with water in the crack, the crack's pressure at the mouth is the reservoir's there,
///   rho_w g h, to 1e-6 at every output (the pore pressure of the upstream face's node);
/// - the critical level (the softened length starts to grow) is lower with water in the crack
///   (measured: 74 m wet, 76 m dry on this mesh), and at every level from 67 m on the wet
///   crack opens more;
/// - the same answer on 1, 2 and 3 ranks: the same softened lengths, and CMOD, crest
///   displacement and base reactions within 1e-6 of the 1-rank run's (LU solves: round-off).
#[test]
fn the_dam_cracks_from_the_heel_earlier_with_water_in_the_crack_on_1_2_and_3_ranks() {
    // the wet run ends before the heel's first point separates (76 m: see the README)
    let wet: Vec<History> = [1, 2, 3].map(|n| cracking(n, "4.75 d", false)).into();
    let dry = cracking(2, "5.5 d", true);
    let d0 = 2.0 * 150.0 / 1.3e6 * 1e-3;
    // the critical levels, wet and dry (m)
    let mut critical = Vec::new();
    for (what, h) in [("wet", &wet[0]), ("dry", &dry)] {
        let (levels, cmod) = (h.column("reservoir_level"), h.column("mouth_opening"));
        let cracked = h.column("cracked_length");
        assert!(
            h.column("crack_length").iter().all(|&l| l == 60.0),
            "{what}"
        );
        for k in 1..levels.len() {
            assert!(levels[k] > levels[k - 1], "{what}: {levels:?}");
            assert!(cmod[k] >= cmod[k - 1], "{what}: CMOD {cmod:?}");
            assert!(cracked[k] >= cracked[k - 1], "{what}: {cracked:?}");
        }
        let k = first_growth(h).unwrap_or_else(|| panic!("{what}: {cracked:?}"));
        assert!(cmod[k - 1] > d0, "{what}: CMOD {cmod:?}");
        eprintln!(
            "{what}: critical level {} m, CMOD at 75 m {:e} m",
            levels[k],
            cmod[levels.iter().position(|&l| l == 75.0).unwrap()]
        );
        critical.push(levels[k]);
    }
    let (h, d) = (&wet[0], &dry);
    let (wet_level, dry_level) = (critical[0], critical[1]);
    assert!(
        wet_level < dry_level,
        "wet {wet_level} m, dry {dry_level} m"
    );
    for (k, &level) in h.column("reservoir_level").iter().enumerate() {
        let p = h.column("mouth_pressure")[k];
        assert!(
            (p - RHO_W_G * level).abs() < 1e-6 * RHO_W_G * level,
            "h = {level} m: mouth pressure {p:e} Pa"
        );
        if level >= 67.0 {
            assert!(h.column("mouth_opening")[k] > d.column("mouth_opening")[k]);
        }
    }
    for (n, other) in wet.iter().enumerate().skip(1) {
        assert_eq!(
            other.column("cracked_length"),
            h.column("cracked_length"),
            "{} ranks",
            n + 1
        );
        for col in ["mouth_opening", "crest_ux", "base_fx", "base_fy"] {
            let (a, b) = (h.column(col), other.column(col));
            let scale = a.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            for (x, y) in a.iter().zip(&b) {
                assert!(
                    (x - y).abs() <= 1e-6 * scale,
                    "{col} on {} ranks: {x} vs {y}",
                    n + 1
                );
            }
        }
    }
}
