//! Requirement (reservoir loads): a `hydrostatic` boundary condition loads its group with the
//! water's pressure rho_w g max(h(t) - z, 0), on tri6 and tet10 meshes:
//! - as a total pressure on a wall: a box with nu = 0 held by rollers on the opposite wall has the
//!   exact solution u_x = -p(y) x / E, u_y = -rho_w g x^2 / (2 E) (sigma_xx = -p(y), the other
//!   stresses 0), quadratic, so P2 reproduces it to the solver's tolerance;
//! - as a pore pressure following a level table in time: the wall's pressure nodes carry
//!   rho_w g max(h(t) - z, 0) at every station, including the part of the wall above the water.

use porofrac_tests::*;

/// gravity = -9.81 m/s^2 along y, written as [physics] gravity for `dim`.
fn gravity(dim: usize) -> &'static str {
    if dim == 2 {
        "gravity = [0.0, \"-9.81 m/s^2\"]"
    } else {
        "gravity = [0.0, \"-9.81 m/s^2\", 0.0]"
    }
}

/// u_z = 0 on front and back in 3D (nothing in 2D).
fn plane(dim: usize) -> &'static str {
    if dim == 2 {
        ""
    } else {
        "[[bc]]\ngroup = \"front\"\ntype = \"displacement\"\nuz = 0.0\n\n\
         [[bc]]\ngroup = \"back\"\ntype = \"displacement\"\nuz = 0.0\n"
    }
}

const RHO_G: f64 = 1000.0 * 9.81;

/// Runs `case` on the box of `dim` on 2 ranks: (its temporary folder, the output folder).
fn run_box(dim: usize, case: &str) -> (tempfile::TempDir, std::path::PathBuf) {
    let tmp = tempfile::TempDir::new().unwrap();
    let out = run_written_case(tmp.path(), ("box.geo", &box_geo(dim)), case, 2, "out", 300);
    (tmp, out)
}

/// The elastic box of `dim` held by rollers on its left wall (and at the pin), with water at
/// `level` (m) pressing on its right wall, Poisson's ratio `nu`, and `extra` tables.
fn wall_case(dim: usize, nu: f64, level: &str, extra: &str) -> String {
    format!(
        "[case]\nname = \"wall\"\n\n[mesh]\nfile = \"box.geo\"\norder = 2\n\n\
         [physics]\nmodel = \"elasticity\"\n{}\n\n\
         [[material]]\ngroup = \"solid\"\nyoungs_modulus = \"1 GPa\"\npoisson_ratio = {nu:?}\n\n\
         [[bc]]\ngroup = \"left\"\ntype = \"displacement\"\nux = 0.0\n\n\
         [[bc]]\ngroup = \"pin\"\ntype = \"displacement\"\nuy = 0.0\n\n{}\n\
         [[bc]]\ngroup = \"right\"\ntype = \"pressure\"\nhydrostatic = {{ level = \"{level}\" }}\n\n\
         {extra}[solver]\npreset = \"direct\"\n",
        gravity(dim),
        plane(dim)
    )
}

#[test]
fn a_wall_under_hydrostatic_pressure_has_the_exact_displacement_on_tri6_and_tet10() {
    for dim in [2, 3] {
        // the water at 3 m, above the top (2 m): p = rho_w g (3 - y) on the whole wall
        let case = wall_case(dim, 0.0, "3 m", "");
        let (_tmp, out) = run_box(dim, &case);
        let u = read_field_in(&out, "wall", "displacement");
        let (_, values) = u.steps.last().unwrap();
        let e = 1e9;
        // |u| up to rho_w g 3 m x 1 m / E = 2.9e-5 m; a direct solve leaves round-off only:
        // 1e-9 of that scale
        let scale = RHO_G * 3.0 / e;
        for (x, v) in u.coords.iter().zip(values) {
            let exact = [
                -RHO_G * (3.0 - x[1]) * x[0] / e,
                -RHO_G * x[0] * x[0] / (2.0 * e),
            ];
            for c in 0..2 {
                let got = v[c].as_f64().unwrap();
                assert!(
                    (got - exact[c]).abs() < 1e-9 * scale,
                    "{dim}D at {x:?}: u[{c}] = {got:e}, exact {:e}",
                    exact[c]
                );
            }
        }
    }
}

/// Requirement (reservoir loads, the water line across a facet): with the water at 1.3 m on the
/// 2 m wall, the level cuts facets of the unstructured mesh (h = 0.5 m) anywhere, and the wall's
/// load is still integrated exactly: each cut facet is integrated on both sides of the water line.
/// The roller wall's reaction equals the thrust rho_w g h^2 / 2 (times the 0.5 m depth in 3D) to
/// 1e-9 (a direct solve: round-off). Without the split the Gauss rule misses the kink by 1e-5 to
/// 1e-3 of the thrust (measured on the dam).
#[test]
fn the_water_line_across_a_facet_loads_the_wall_with_the_exact_thrust_on_tri6_and_tet10() {
    for dim in [2, 3] {
        let probe = "[[probe]]\nname = \"wall_fx\"\nfield = \"reaction_x\"\ngroup = \"left\"\n\n";
        let case = wall_case(dim, 0.25, "1.3 m", probe);
        let (_tmp, out) = run_box(dim, &case);
        let depth = if dim == 2 { 1.0 } else { 0.5 };
        let thrust = RHO_G * 1.3 * 1.3 / 2.0 * depth;
        let fx = summary(&out)["solution"]["probes"]["wall_fx"]
            .as_f64()
            .unwrap();
        eprintln!("{dim}D: wall reaction {fx:e} N, thrust {thrust:e} N");
        assert!(
            (fx - thrust).abs() < 1e-9 * thrust,
            "{dim}D: wall reaction {fx:e} N, thrust {thrust:e} N"
        );
    }
}

#[test]
fn a_pore_pressure_follows_the_reservoir_level_table_on_tri6_and_tet10() {
    for dim in [2, 3] {
        // the level: 0.5 m at t = 0, 1.5 m at 1 s, 3 m (above the top) from 2 s on
        let case = format!(
            "[case]\nname = \"reservoir\"\n\n[mesh]\nfile = \"box.geo\"\norder = 2\n\n\
             [physics]\nmodel = \"biot\"\n{}\n\n\
             [[material]]\ngroup = \"solid\"\nyoungs_modulus = \"1 GPa\"\npoisson_ratio = 0.2\n\
             biot_coefficient = 1.0\nfluid_bulk_modulus = \"2.2 GPa\"\nporosity = 0.2\n\
             permeability = \"1e-15 m^2\"\nfluid_viscosity = \"1 mPa s\"\n\n\
             [[bc]]\ngroup = \"left\"\ntype = \"displacement\"\nux = 0.0\n\n\
             [[bc]]\ngroup = \"bottom\"\ntype = \"displacement\"\nuy = 0.0\n\n{}\n\
             [[bc]]\ngroup = \"right\"\ntype = \"pore_pressure\"\n\
             hydrostatic = {{ level = \"1 m\", density = \"1000 kg/m^3\" }}\n\
             function = {{ type = \"table\", points = [[0, 0.5], [1, 1.5], [2, 3.0]] }}\n\n\
             [time]\nt_end = \"2.5 s\"\ndt = \"0.5 s\"\n\n[solver]\npreset = \"direct\"\n",
            gravity(dim),
            plane(dim)
        );
        let (_tmp, out) = run_box(dim, &case);
        let p = read_field_in(&out, "reservoir", "pressure");
        assert_eq!(p.steps.len(), 6, "t = 0, 0.5, ..., 2.5 s");
        let level = |t: f64| {
            if t <= 1.0 {
                0.5 + t
            } else {
                (1.5 + 1.5 * (t - 1.0)).min(3.0)
            }
        };
        let mut wet_and_dry = (0, 0);
        // (the state written at t = 0 is the initial one, from [initial])
        for (t, values) in &p.steps[1..] {
            let h = level(*t);
            for (x, v) in p.coords.iter().zip(values) {
                if (x[0] - 1.0).abs() > 1e-12 {
                    continue;
                }
                // The wall's nodes: the pressure is P1, its mid-side nodes carry the mean of
                // their edge's vertices, exact where the edge (at most 0.5 m, its nodes within
                // 0.25 m) lies wholly above or below the water line: there p = rho_w g
                // max(h - y, 0) up to round-off, 1e-10 of rho_w g.
                if (x[1] - h).abs() < 0.3 {
                    continue;
                }
                let got = v.as_f64().unwrap();
                let want = RHO_G * (h - x[1]).max(0.0);
                if want > 0.0 {
                    wet_and_dry.0 += 1;
                } else {
                    wet_and_dry.1 += 1;
                }
                assert!(
                    (got - want).abs() <= 1e-10 * RHO_G,
                    "{dim}D t = {t} s at {x:?}: p = {got}, want {want}"
                );
            }
        }
        assert!(wet_and_dry.0 > 0 && wet_and_dry.1 > 0, "{wet_and_dry:?}");
    }
}

/// A level that never reaches its group loads nothing: `check` and `run` say so at the
/// condition's line, and go on (exit 0).
#[test]
fn a_level_below_its_wall_is_a_warning_from_check_and_run() {
    let tmp = tempfile::TempDir::new().unwrap();
    let case = format!(
        "[case]\nname = \"dry\"\n\n[mesh]\nfile = \"box.geo\"\norder = 2\n\n\
         [physics]\nmodel = \"elasticity\"\n{}\n\n\
         [[material]]\nyoungs_modulus = \"1 GPa\"\npoisson_ratio = 0.0\n\n\
         [[bc]]\ngroup = \"left\"\ntype = \"displacement\"\nux = 0.0\n\n\
         [[bc]]\ngroup = \"pin\"\ntype = \"displacement\"\nuy = 0.0\n\n\
         [[bc]]\ngroup = \"right\"\ntype = \"pressure\"\nhydrostatic = {{ level = \"-1 m\" }}\n",
        gravity(2)
    );
    std::fs::write(tmp.path().join("box.geo"), box_geo(2)).unwrap();
    let file = tmp.path().join("case.toml");
    std::fs::write(&file, &case).unwrap();
    let line = case
        .lines()
        .position(|l| l.contains("hydrostatic"))
        .unwrap()
        + 1;
    let out = tmp.path().join("out");
    for args in [
        vec!["check", file.to_str().unwrap()],
        vec![
            "run",
            file.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--quiet",
        ],
    ] {
        let r = mpirun(2, &args, 120).ok();
        let warnings: Vec<&str> = r.stderr.lines().filter(|l| l.contains("warning")).collect();
        assert_eq!(
            warnings.len(),
            1,
            "one warning, from one rank: {}",
            r.stderr
        );
        assert!(
            warnings[0].contains(&format!("case.toml:{line}:"))
                && warnings[0].contains("loads nothing"),
            "{}",
            warnings[0]
        );
    }
}
