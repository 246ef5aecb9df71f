//! Requirement (interface groups): an `[[interface]]` group has its own cohesive law, which holds
//! on its facets while `[fracture]`'s holds elsewhere.
//!
//! A block 1 m wide and 2 m high with a joint across it at y = 1 m is pulled
//! apart in mode I by a displacement of its top that grows from 0 to 0.5 mm in 50 steps (the
//! joint's critical opening is 2 G_f / sigma_t = 0.23 mm); the block is drained at top and bottom
//! and permeable, so the pore and crack pressures stay near zero (the suction that feeds the
//! opening joint costs 50 N/m of pull, 4e-5 of the peak).
//! - The peak pull is the joint's tensile strength times the width, not `[fracture]`'s (four
//!   times higher): within 2 %, since the first station after the joint cracks lies on the
//!   softening envelope, below the peak by the envelope's drop over one step's displacement
//!   (1.4 % here).
//! - The work of the pull, the integral of the force over the top's displacement, is the joint's
//!   G_f times its area once the joint has separated (within 2 %: the trapezoid rule over the
//!   steps of the softening, the stiff first branch's 0.1 %; measured 0.06 %), and so is the
//!   energy history.csv says the intact joint's law dissipated (`dissipated_energy`).
//!
//! The joint starts in each of the three states: `intact` (interface elements from the start,
//! bonded by the law's stiff first branch), `weak` (a nucleation group: it splits where the
//! normal stress reaches its strength, then the tips run along it) and `open` (separated from the
//! start: it carries no tension at all). Intact and weak give the same peak and work.

use porofrac_tests::*;

const GEO: &str = "h = 0.25;\n\
    Point(1) = {0, 0, 0, h}; Point(2) = {1, 0, 0, h}; Point(3) = {1, 1, 0, h};\n\
    Point(4) = {0, 1, 0, h}; Point(5) = {1, 2, 0, h}; Point(6) = {0, 2, 0, h};\n\
    Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};\n\
    Line(5) = {3, 5}; Line(6) = {5, 6}; Line(7) = {6, 4};\n\
    Curve Loop(1) = {1, 2, 3, 4}; Plane Surface(1) = {1};\n\
    Curve Loop(2) = {-3, 5, 6, 7}; Plane Surface(2) = {2};\n\
    Physical Curve(\"bottom\") = {1}; Physical Curve(\"top\") = {6};\n\
    Physical Curve(\"joint\") = {3}; Physical Surface(\"solid\") = {1, 2};\n\
    Physical Point(\"pin\") = {1};\n";

const CASE: &str = r#"[case]
name = "pull"

[mesh]
file = "block.geo"
order = 2

[physics]
model = "biot"

[[material]]
group = "solid"
youngs_modulus = "24 GPa"
poisson_ratio = 0.0
biot_coefficient = 1.0
fluid_bulk_modulus = "2.2 GPa"
porosity = 0.1
permeability = "1e-10 m^2"
fluid_viscosity = "1 mPa s"

[fracture]
tensile_strength = "5.2 MPa"
fracture_energy = "1000 J/m^2"
nucleation = ["joint"]

[[interface]]
group = "joint"
state = "weak"
tensile_strength = "1.3 MPa"
fracture_energy = "150 J/m^2"

[[bc]]
group = "bottom"
type = "displacement"
uy = 0.0

[[bc]]
group = "pin"
type = "displacement"
ux = 0.0

[[bc]]
group = "top"
type = "displacement"
uy = "0.5 mm"
function = { type = "ramp", start = 0.0, end = 50.0 }

[[bc]]
group = "top"
type = "pore_pressure"
value = 0.0

[[bc]]
group = "bottom"
type = "pore_pressure"
value = 0.0

[time]
t_end = "50 s"
dt = "1 s"

[solver]
preset = "direct"

[[probe]]
name = "pull"
field = "reaction_y"
group = "top"
"#;

/// The pull (N/m) over time (s) of the block (the top's reaction), its joint as `CASE` has it
/// with `edits`.
fn pulled(edits: &[(&str, &str)]) -> (Vec<f64>, Vec<f64>) {
    let tmp = tempfile::TempDir::new().unwrap();
    let (t, pull, _) = pulled_in(&tmp, edits);
    (t, pull)
}

/// [`pulled`] in the folder `tmp`, also returning the output folder.
fn pulled_in(
    tmp: &tempfile::TempDir,
    edits: &[(&str, &str)],
) -> (Vec<f64>, Vec<f64>, std::path::PathBuf) {
    let mut case = CASE.to_string();
    for (from, to) in edits {
        assert!(case.contains(from), "{from:?}");
        case = case.replace(from, to);
    }
    let out = run_written_case(tmp.path(), ("block.geo", GEO), &case, 2, "out", 600);
    let h = History::read(&out);
    // the force pulling the top: the reaction of its constraint on the body
    (h.column("time"), h.column("pull"), out)
}

/// Requirement (plots): every fracture case's view.py (cases/<case>/view.py, each the shared
/// cases/crack_view.py with the case's colour and framing) renders the run in `out` under
/// `xvfb-run -a pvbatch`: a PNG of the deformed mesh with its crack grid, with more than a few
/// colours in it (not a blank page).
fn assert_views_render(out: &std::path::Path) {
    let xdmf = out.join("pull.xdmf");
    let mut cases: Vec<_> = std::fs::read_dir(root().join("cases"))
        .unwrap()
        .map(|e| e.unwrap().path().join("view.py"))
        .filter(|v| v.exists())
        .collect();
    cases.sort();
    assert!(cases.len() >= 6, "view.py scripts: {cases:?}");
    for view in cases {
        let case = view
            .parent()
            .unwrap()
            .file_name()
            .unwrap()
            .to_str()
            .unwrap();
        let png = out.join(format!("{case}.png"));
        let r = pvbatch(&view, &[xdmf.to_str().unwrap(), png.to_str().unwrap()]);
        assert_eq!(r.code, Some(0), "{case}/view.py: {}{}", r.stdout, r.stderr);
        assert!(r.stdout.contains("view.py: wrote"), "{case}: {}", r.stdout);
        let bytes = std::fs::read(&png).unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{case}");
        // a blank 1200 x 800 page compresses to a few kB; the mesh, its colours and the bars add
        // more
        assert!(bytes.len() > 20_000, "{case}.png: {} bytes", bytes.len());
    }
}

#[test]
fn a_joint_pulled_open_in_mode_i_has_its_own_strength_and_dissipates_its_fracture_energy() {
    let (sigma_t, g_f, width) = (1.3e6, 150.0, 1.0);
    let intact = [
        ("nucleation = [\"joint\"]\n", ""),
        ("state = \"weak\"", "state = \"intact\""),
    ];
    for (state, edits) in [("weak", &[][..]), ("intact", &intact[..])] {
        let tmp = tempfile::TempDir::new().unwrap();
        let (t, pull, out) = pulled_in(&tmp, edits);
        if state == "weak" {
            assert_views_render(&out);
        }
        // the top's displacement (m)
        let u: Vec<f64> = t.iter().map(|t| 0.5e-3 * (t / 50.0).min(1.0)).collect();
        let peak = pull.iter().cloned().fold(f64::MIN, f64::max);
        assert!(
            (peak - sigma_t * width).abs() < 0.02 * sigma_t * width,
            "{state}: peak pull {peak:e} N/m, the joint's strength x width {:e} N/m",
            sigma_t * width
        );
        let mut work = 0.5 * pull[0] * u[0];
        for k in 1..t.len() {
            work += 0.5 * (pull[k] + pull[k - 1]) * (u[k] - u[k - 1]);
        }
        let last = *pull.last().unwrap();
        assert!(
            last.abs() < 1e-3 * sigma_t * width,
            "{state}: the joint has not separated: pull {last:e} N/m at the end"
        );
        assert!(
            (work - g_f * width).abs() < 0.02 * g_f * width,
            "{state}: work of the pull {work:.2} J/m, G_f x area {:.2} J/m",
            g_f * width
        );
        eprintln!("{state}: peak {peak:.4e} N/m, work {work:.3} J/m");
        if state == "intact" {
            // the intact interface's dissipated_energy column: once separated, the law's work
            // to separation (G_f less the first branch's sigma_t d0 / 2) times the area, to
            // round-off, and the pull's work within the trapezoid rule's 2 %
            let dissipated = *History::read(&out)
                .column("dissipated_energy")
                .last()
                .unwrap();
            let d0 = 2.0 * g_f / sigma_t * 1e-3;
            let separation = (g_f - sigma_t * d0 / 2.0) * width;
            assert!(
                (dissipated - separation).abs() < 1e-9 * separation,
                "dissipated {dissipated} J/m, separation work {separation} J/m"
            );
            assert!(
                (dissipated - work).abs() < 0.02 * work,
                "{dissipated} {work}"
            );
        }
    }

    let (_, open) = pulled(&[
        ("nucleation = [\"joint\"]\n", ""),
        ("state = \"weak\"", "state = \"open\""),
    ]);
    let most = open.iter().cloned().fold(0.0, |m: f64, f| m.max(f.abs()));
    assert!(
        most < 1e-3 * sigma_t * width,
        "an open joint pulled with {most:e} N/m"
    );
}

/// Requirement (interface groups, a mode II fracture energy of its own): the intact joint,
/// G_II = 3 G_f = 450 J/m^2 and no friction, sheared instead of pulled: the top slides by 1 mm
/// in 50 steps, held at uy = 0 like the bottom (which is held in x too), so the joint slips in
/// (nearly) pure mode II, its critical slip 3 d_c / beta = 0.69 mm.
/// - The peak shear force is at most the joint's shear strength beta sigma_t times the width
///   (1 % over for the softening step) and within 10 % of it: the shear stress is not uniform
///   along the joint, whose ends are free edges, so the middle softens before the ends reach the
///   strength (measured 5.8 % below).
/// - Once the joint has separated, the work of the shear force over the slide is G_II times the
///   area within 2 % (the trapezoid rule over the steps, as for the pull; measured 1.3 %), and
///   the dissipated energy is the law's mode II separation work, G_II less the stiff first
///   branch's corner (3 sigma_t d0 / 2), times the area, within 1e-3 (the mixity is 1 but for
///   round-off where the lips stay closed).
#[test]
fn a_joint_sheared_in_mode_ii_dissipates_its_own_mode_ii_energy() {
    let (sigma_t, g_ii, width) = (1.3e6, 450.0, 1.0);
    let edits = [
        ("nucleation = [\"joint\"]\n", ""),
        ("state = \"weak\"", "state = \"intact\""),
        (
            "fracture_energy = \"150 J/m^2\"\n",
            "fracture_energy = \"150 J/m^2\"\nshear_fracture_energy = \"450 J/m^2\"\nfriction = 0.0\n",
        ),
        (
            "group = \"bottom\"\ntype = \"displacement\"\nuy = 0.0",
            "group = \"bottom\"\ntype = \"displacement\"\nux = 0.0\nuy = 0.0",
        ),
        ("uy = \"0.5 mm\"", "ux = \"1 mm\"\nuy = 0.0"),
        ("field = \"reaction_y\"", "field = \"reaction_x\""),
    ];
    let tmp = tempfile::TempDir::new().unwrap();
    let (t, shear, out) = pulled_in(&tmp, &edits);
    let u: Vec<f64> = t.iter().map(|t| 1e-3 * (t / 50.0).min(1.0)).collect();
    let peak = shear.iter().cloned().fold(f64::MIN, f64::max);
    let mut work = 0.5 * shear[0] * u[0];
    for k in 1..t.len() {
        work += 0.5 * (shear[k] + shear[k - 1]) * (u[k] - u[k - 1]);
    }
    let dissipated = *History::read(&out)
        .column("dissipated_energy")
        .last()
        .unwrap();
    eprintln!("sheared: peak {peak:.4e} N/m, work {work:.3} J/m, dissipated {dissipated:.6} J/m");
    assert!(
        peak < 1.01 * sigma_t * width && peak > 0.9 * sigma_t * width,
        "peak shear {peak:e} N/m, the joint's shear strength x width {:e} N/m",
        sigma_t * width
    );
    let last = *shear.last().unwrap();
    assert!(
        last.abs() < 1e-3 * sigma_t * width,
        "the joint has not separated: shear force {last:e} N/m at the end"
    );
    assert!(
        (work - g_ii * width).abs() < 0.02 * g_ii * width,
        "work of the shear force {work:.2} J/m, G_II x area {:.2} J/m",
        g_ii * width
    );
    let d0 = 2.0 * 150.0 / sigma_t * 1e-3;
    let separation = (g_ii - 3.0 * sigma_t * d0 / 2.0) * width;
    assert!(
        (dissipated - separation).abs() < 1e-3 * separation,
        "dissipated {dissipated} J/m, mode II separation work {separation} J/m"
    );
}
