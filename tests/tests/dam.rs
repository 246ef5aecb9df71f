//! Requirement (cases/dam-icold-2d, uncracked): the dam with a joint too strong to crack (100 MPa,
//! and G_f = 1 MJ/m^2, so that the stiff first branch reaches 2e-5 m of effective opening, far
//! beyond the micrometres of slip the thrust gives a contact penalty) under its own weight and the reservoir at 20, 40, 60 and 80 m (one step a day, 2 ranks):
//! - the supports' reactions are the loads: base_fy = the dam's weight rho_c g A (A = 2408 m^2 of
//!   dam) plus the water on the 80 m of reservoir floor, rho_w g h 80 m, to 1e-6 (the Newton
//!   tolerance is 1e-12 of the load scale; the floor's pressure is uniform, the weight's integrand
//!   constant); base_fx = -rho_w g h^2 / 2 (the thrust on the upstream face) to 1e-6, also
//!   where the water line cuts a facet of the face (at 20, 40 and 60 m): the facet is integrated
//!   on each side of the water line (without that split the kink of max(h - y, 0) costs 1.4e-5
//!   of the thrust at 20 m and 5.2e-4 at 40 m);
//! - the crack's pressure at the mouth (the heel) is the reservoir's there, rho_w g h, to 1e-6;
//! - the crest displacement history starts from the gravity stage: zero at t = 0;
//! - the vertical stress along the base, away from the corners (10 m <= x <= 50 m), follows the
//!   trapezoidal beam theory N/B + 12 M (x - B/2)/B^3 (N the weight, M the moment of the weight
//!   and the thrust about the base's centre) within 15 % of its largest value: beam theory knows
//!   nothing of the foundation's flexibility or of the heel's and toe's corners (measured: 12.0 %
//!   at 20 m, 9.2 % at 40 m, 2.3 % at 60 m, 14.8 % at 80 m, where the heel is near tension).

use porofrac_tests::*;

const RHO_W_G: f64 = 1000.0 * 9.81;

/// The case's level table (of its four water conditions: each edit replaces one).
const TABLE: &str = "[[0, 0], [\"1 d\", 0.75], [\"6 d\", 1.0], [\"8 d\", 1.025]]";

/// The case's `[time]` table (adaptive steps), from its header to its output times.
fn time_table() -> String {
    let case = std::fs::read_to_string(root().join("cases/dam-icold-2d/case.toml")).unwrap();
    let start = case.find("[time]\n").expect("a [time] table");
    let end = start + case[start..].find("output_times").expect("output times");
    let line_end = end + case[end..].find('\n').unwrap();
    case[start..=line_end].to_string()
}

/// The edit of the case's adaptive steps into fixed steps of `dt` to `t_end`, each written
/// out.
fn fixed_steps(t_end: &str, dt: &str) -> (String, String) {
    let time = format!("[time]\nt_end = \"{t_end}\"\ndt = \"{dt}\"\noutput_every = 1\n");
    (time_table(), time)
}

/// The edits of the case's level table into `to` (one per water condition).
fn levels(to: &str) -> Vec<(String, String)> {
    vec![(TABLE.to_string(), to.to_string()); 4]
}

/// `edits` as the test helpers take them.
fn borrowed(edits: &[(String, String)]) -> Vec<(&str, &str)> {
    edits
        .iter()
        .map(|(a, b)| (a.as_str(), b.as_str()))
        .collect()
}

#[test]
fn the_uncracked_dam_carries_its_weight_and_the_thrust_as_beam_theory_says() {
    // the reservoir to the crest in 4 days, one step a day
    let mut edits = levels("[[0, 0], [\"4 d\", 1.0]]");
    edits.push(fixed_steps("4 d", "1 d"));
    edits.extend([
        ("\"1.3 MPa\"".into(), "\"100 MPa\"".into()),
        ("\"150 J/m^2\"".into(), "\"1e6 J/m^2\"".into()),
    ]);
    let run = run_case("dam-icold-2d", &borrowed(&edits), 2, &[]);
    let h = History::read(&run.out);
    let weight = 2400.0 * 9.81 * (8.0 * 80.0 + 0.5 * 52.0 * 68.0);
    let levels = h.column("reservoir_level");
    assert_eq!(levels, [20.0, 40.0, 60.0, 80.0]);
    for (k, &level) in levels.iter().enumerate() {
        let thrust = RHO_W_G * level * level / 2.0;
        let floor = RHO_W_G * level * 80.0;
        let (fx, fy) = (h.column("base_fx")[k], h.column("base_fy")[k]);
        eprintln!(
            "h = {level} m: base_fx {:.1e} and base_fy {:.1e} from the loads (relative)",
            (fx + thrust) / thrust,
            (fy - weight - floor) / (weight + floor)
        );
        assert!(
            (fx + thrust).abs() < 1e-6 * thrust,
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
/// panic. The dam with the reservoir raised to 72 m in one step, without the joint's viscous
/// regularization and with no pseudo-time or dt cuts to fall back on (the heel snaps open: see
/// "The jumps and the regularization" in cases/dam-icold-2d/README.md).
const FAST: &str = "[[0, 0], [\"0.25 d\", 0.9], [\"4 d\", 1.1]]";

#[test]
fn a_failed_newton_across_the_partition_is_a_clean_stop() {
    let mut edits = levels(FAST);
    edits.push(fixed_steps("0.25 d", "0.25 d"));
    edits.extend([
        (
            "relaxation_steps = 1".into(),
            "relaxation_steps = 1\nmax_cuts = 0".into(),
        ),
        ("viscous_regularization = \"20 s\"".into(), String::new()),
    ]);
    let (_dir, out, run) = run_variant("dam-icold-2d", &borrowed(&edits), 2, &["--quiet"]);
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

/// The water of the upstream face and the floor as a load only: the pore pressure there is the
/// air's, 0, so that no water gets into the crack or the ground and the crack, open to the air
/// at the heel, stays at p = 0 (a dry crack).
fn dry_edits() -> Vec<(String, String)> {
    let wet = format!(
        "type = \"pore_pressure\"\nhydrostatic = {{ level = \"80 m\", density = \"1000 kg/m^3\" }}\nfunction = {{ type = \"table\", points = {TABLE} }}"
    );
    let dry = "type = \"pore_pressure\"\nvalue = 0.0".to_string();
    vec![(wet, dry); 2]
}

/// The coarse dam in fixed quarter-day steps (1 m of rise each from day 1) to `t_end` on `ranks`
/// ranks, wet or dry.
fn cracking(ranks: usize, t_end: &str, dry: bool) -> History {
    let mut edits = vec![fixed_steps(t_end, "0.25 d")];
    if dry {
        edits.extend(dry_edits());
    }
    let run = run_case("dam-icold-2d", &borrowed(&edits), ranks, &["--quiet"]);
    History::read(&run.out)
}

/// The first output at which the joint's softened length exceeds `l` (m).
fn first_past(h: &History, l: f64) -> Option<usize> {
    h.column("cracked_length").iter().position(|&c| c > l)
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
///   (measured: 74 m wet, 75 m dry on this mesh), and at every level from 67 m on the wet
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
        // where the crack starts to run along the joint: the softened length grows past its
        // value after the gravity stage (the heel's corner point, softened in shear under the
        // dam's weight alone, with no opening); its level is the critical level
        let k = first_past(h, cracked[0]).unwrap_or_else(|| panic!("{what}: {cracked:?}"));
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

/// The case on `ranks` ranks (its adaptive steps) to 5.4 d (77.6 m), with the joint's viscous
/// regularization `zeta` (s).
fn jumping(zeta: f64, ranks: usize) -> History {
    let time = time_table();
    let output = &time[time.find("output_times").unwrap()..];
    let short = time
        .replace("t_end = \"8 d\"", "t_end = \"5.4 d\"")
        .replace(output, "output_times = [\"5 d\", \"5.4 d\"]\n");
    let edits = [
        (time, short),
        (
            "viscous_regularization = \"20 s\"".into(),
            format!("viscous_regularization = \"{zeta} s\""),
        ),
    ];
    let run = run_case("dam-icold-2d", &borrowed(&edits), ranks, &["--quiet"]);
    History::read(&run.out)
}

/// The level (m) at which the softened length of `h` first exceeds `l` (m).
fn level_past(h: &History, l: f64) -> f64 {
    let at = first_past(h, l).unwrap_or_else(|| panic!("never past {l} m"));
    h.column("reservoir_level")[at]
}

/// Requirement (cases/dam-icold-2d, the wet crack's jump; the coarse mesh, the case's adaptive
/// steps, to 77.6 m): the crack runs along the joint in a jump, the same on 1, 2 and 3 ranks,
/// and what it comes to does not depend on the viscous regularization that carries the solver
/// through the jump.
/// - The crack softens its first 3 m over 2.3 m of rise from the critical level (74 to 76.3 m),
///   then runs from 3 m to 18 m within less than 0.6 m of rise (measured 0.24 m with zeta =
///   20 s, 0.49 m with 60 s), the steps cut to about zeta to follow it.
/// - It stays on the joint, the softened length never decreases, and the crack's pressure at
///   the mouth is rho_w g h to 1e-6 at every step. CMOD grows with the level up to the jump, and
///   with zeta = 20 s (the case's) again once the crack has come to rest past 18 m, from the
///   first step of 30 zeta or more there (the viscous traction has died down: measured from
///   76.75 m) to 77.6 m. Inside the jump it rises and falls back, states that are not
///   equilibria (the README: "The jumps and the regularization"); with zeta = 60 s the
///   relaxation lingers to 77.15 m (a 0.3 % dip of CMOD at 77.1 m, steps of 70 to 340 s).
/// - After the jump, the state is the same with zeta = 20 s and 60 s: at 77.6 m the softened
///   lengths within one element (1 m; measured 27.0 and 26.7 m), CMOD within 3 % (measured
///   6.15e-4 and 6.21e-4 m, 1.1 %) and the crest displacement within 1 %. (Through the jump the
///   regularization sets the course: CMOD overshoots and falls back as the crack runs from 15
///   to 20 m, by 15 % with zeta = 20 s and 12 % with 60 s: the README.)
/// - With zeta = 20 s on 1, 2 and 3 ranks, the same jump: the levels where the softened length
///   passes 3 m and 18 m within 1e-3 m (measured: the same to 1e-5 m), and at 77.6 m the same
///   softened length, the crest displacement within 1e-3 (measured 2e-4) and CMOD within 5e-3
///   (measured 1.2e-5 between 1 and 2 ranks, 1.6e-3 and 2.5e-3 on 3 ranks in two runs). The
///   adaptive steps follow the round-off of the partition's LU (MUMPS on several ranks is not
///   bit-reproducible) through the jump: 232 steps on 1 and 2 ranks, 222 on 3. The states
///   inside the jump are not equilibria, so the damage the jump leaves in the process zone
///   depends on the steps that carried it, as it does on zeta (1 % of CMOD between 20 and 60 s):
///   the bound is half that.
#[test]
fn the_wet_crack_jumps_along_the_joint_and_ends_where_it_would_with_any_regularization() {
    let runs =
        [(20.0, 2), (60.0, 2), (20.0, 1), (20.0, 3)].map(|(zeta, n)| (zeta, jumping(zeta, n)));
    for (zeta, h) in &runs {
        let levels = h.column("reservoir_level");
        let (cmod, cracked) = (h.column("mouth_opening"), h.column("cracked_length"));
        assert!(h.column("crack_length").iter().all(|&l| l == 60.0));
        let dt = h.column("dt");
        // the first step after the jump with the crack at rest (checked for the case's zeta)
        let at_rest = match *zeta == 20.0 {
            true => (0..levels.len())
                .find(|&k| cracked[k] >= 18.0 && dt[k] >= 30.0 * zeta)
                .expect("the crack at rest after the jump"),
            false => levels.len(),
        };
        for (k, &level) in levels.iter().enumerate() {
            let p = h.column("mouth_pressure")[k];
            assert!(
                (p - RHO_W_G * level).abs() < 1e-6 * RHO_W_G * level,
                "zeta {zeta} s, h = {level} m: mouth pressure {p:e} Pa"
            );
            if k > 0 {
                assert!(cracked[k] >= cracked[k - 1], "zeta {zeta} s: {cracked:?}");
                if cracked[k] <= 3.0 || k > at_rest {
                    assert!(
                        cmod[k] >= cmod[k - 1],
                        "zeta {zeta} s, h = {level} m: CMOD {} then {} m",
                        cmod[k - 1],
                        cmod[k]
                    );
                }
            }
        }
        let (from, to) = (level_past(h, 3.0), level_past(h, 18.0));
        eprintln!("zeta {zeta} s: the crack runs from 3 to 18 m from {from} to {to} m");
        eprintln!(
            "  at {} m: CMOD {:e} m, crest_ux {:e} m, softened {} m, {} steps",
            levels.last().unwrap(),
            cmod.last().unwrap(),
            h.column("crest_ux").last().unwrap(),
            cracked.last().unwrap(),
            levels.len()
        );
        assert!(to - from < 0.6, "zeta {zeta} s: from {from} m to {to} m");
    }
    let [(_, a), (_, b), ranks @ ..] = &runs;
    let last = |h: &History, col: &str| *h.column(col).last().unwrap();
    for (n, (_, other)) in [1, 3].iter().zip(ranks) {
        for l in [3.0, 18.0] {
            let (x, y) = (level_past(a, l), level_past(other, l));
            assert!(
                (x - y).abs() < 1e-3,
                "{l} m: {x} m on 2 ranks, {y} m on {n}"
            );
        }
        assert_eq!(
            last(a, "cracked_length"),
            last(other, "cracked_length"),
            "{n} ranks"
        );
        for (col, tol) in [("mouth_opening", 5e-3), ("crest_ux", 1e-3)] {
            let (x, y) = (last(a, col), last(other, col));
            assert!(
                (x - y).abs() <= tol * x.abs(),
                "{col}: {x} on 2 ranks, {y} on {n}"
            );
        }
    }
    assert_eq!(last(a, "reservoir_level"), last(b, "reservoir_level"));
    let (la, lb) = (last(a, "cracked_length"), last(b, "cracked_length"));
    assert!((la - lb).abs() <= 1.0, "softened {la} and {lb} m");
    for (col, tol) in [("mouth_opening", 0.03), ("crest_ux", 0.01)] {
        let (x, y) = (last(a, col), last(b, col));
        eprintln!("{col} at 77.6 m: {x:e} (20 s), {y:e} (60 s)");
        assert!((x - y).abs() <= tol * x.abs(), "{col}: {x} and {y}");
    }
}

/// Requirement (mesh convergence, before the jump): CMOD at 72, 74 and 75 m (the last three
/// levels of the quarter-day steps before the first jump; the crack starts at 74 m) on joints of 2, 1
/// and 0.5 m cells (2 ranks): the 1 m and 0.5 m joints within 10 % (measured 5.4, 1.5 and 1.0 %),
/// and the difference between two meshes smaller on the finer pair at every level (2 against
/// 1 m: 16, 16 and 1.8 %). Lower, where the heel has opened by less than a tenth of w_c, the
/// finer joint opens earlier (the re-entrant corner's singular stress on a smaller cell): 23 %
/// between 1 and 0.5 m at 68 m (the README's table).
#[test]
fn the_heel_opening_converges_as_the_joint_is_refined() {
    let levels = [72.0, 74.0, 75.0];
    let cmod: Vec<Vec<f64>> = ["2.0", "1.0", "0.5"]
        .iter()
        .map(|h| {
            let mut edits = vec![fixed_steps("4.75 d", "0.25 d")];
            edits.push(("h_joint = 1.0".into(), format!("h_joint = {h}")));
            let run = run_case("dam-icold-2d", &borrowed(&edits), 2, &["--quiet"]);
            let history = History::read(&run.out);
            let at = history.column("reservoir_level");
            let w = history.column("mouth_opening");
            levels
                .iter()
                .map(|l| w[at.iter().position(|a| a == l).expect("the level")])
                .collect()
        })
        .collect();
    for (k, level) in levels.iter().enumerate() {
        let [coarse, mid, fine] = [0, 1, 2].map(|m| cmod[m][k]);
        let (d_coarse, d_fine) = ((coarse - mid).abs() / mid, (mid - fine).abs() / fine);
        eprintln!("{level} m: CMOD {coarse:e}, {mid:e}, {fine:e} m: {d_coarse:.3}, {d_fine:.3}");
        assert!(d_fine < 0.10, "{level} m: {mid} and {fine} m");
        assert!(d_fine < d_coarse, "{level} m: {d_coarse} then {d_fine}");
    }
}
