//! Requirement: the .xdmf opens in real ParaView (pvbatch under Xvfb: time steps, point and cell
//! field names, number of points and cells, a rendered PNG), and the values read back from the
//! files with h5py and meshio are those the solver computed (norms reported in summary.json).

use porofrac_tests::*;
use std::f64::consts::PI;

/// `measure` is the exact area (2D) or volume (3D) of the domain; `rtol` how close the P2 geometry
/// is expected to get to it.
fn open_in_paraview(name: &str, measure: f64, rtol: f64) {
    let run = run_case(name, &[], 2, &[]);
    let (out, s) = (&run.out, &run.summary);
    let xdmf = out.join(format!("{name}.xdmf"));
    let png = out.join(format!("{name}.png"));
    let points = s["mesh"]["nodes"].to_string();
    let cells = s["mesh"]["cells"].to_string();
    let r = check_paraview(
        &xdmf,
        &[
            "--points",
            &points,
            "--cells",
            &cells,
            "--point-fields",
            "displacement",
            "--cell-fields",
            "stress,von_mises",
            "--steps",
            "1",
            "--volume",
            &measure.to_string(),
            "--rtol",
            &rtol.to_string(),
            "--png",
            png.to_str().unwrap(),
        ],
    );
    eprintln!("{}{}", r.stdout, r.stderr);
    r.ok();
    assert!(
        std::fs::metadata(&png).unwrap().len() > 1000,
        "ParaView rendered no image"
    );
}

#[test]
fn lame_2d_opens_in_paraview() {
    // Quarter annulus 1 m <= r <= 2 m: area 3 pi / 4. Quadratic triangles carry the arcs to
    // O(h^4) in area: 1e-6 is a hundred times the deviation seen (1.2e-8).
    open_in_paraview("lame-2d", 3.0 * PI / 4.0, 1e-6);
}

#[test]
fn lame_3d_opens_in_paraview() {
    // Quarter slice 0.25 m thick: volume 3 pi / 16. A wrong Tet_10 node order would give wrong
    // (even negative) cell volumes; the P2 geometry itself is within 1.3e-5 of the cylinder.
    open_in_paraview("lame-3d", 3.0 * PI / 16.0, 1e-4);
}

fn values_read_back(name: &str) {
    let run = run_case(name, &[], 2, &[]);
    let (dir, out, s) = (run.dir.path(), &run.out, &run.summary);
    let xdmf = out.join(format!("{name}.xdmf"));
    // What the solver computed (PETSc norms of the solution vector, max over cells): the file must
    // hold the same to round-off.
    let expected = serde_json::json!({
        "steps": 1,
        "times": [0.0],
        "points": s["mesh"]["nodes"],
        "cells": s["mesh"]["cells"],
        "rtol": 1e-12,
        "norms": {
            "displacement": {
                "step": 0,
                "max_abs": s["solution"]["displacement_max_abs"],
                "l2": s["solution"]["displacement_l2"]
            },
            "von_mises": {"step": 0, "max_abs": s["solution"]["von_mises_max"]}
        }
    });
    let json = dir.join("expected.json");
    std::fs::write(&json, expected.to_string()).unwrap();
    let r = command(
        PYTHON,
        &[
            script("check_values.py").to_str().unwrap(),
            xdmf.to_str().unwrap(),
            json.to_str().unwrap(),
        ],
        120,
    );
    eprintln!("{}{}", r.stdout, r.stderr);
    r.ok();
}

#[test]
fn lame_2d_values_read_back_with_h5py_and_meshio() {
    values_read_back("lame-2d");
}

#[test]
fn lame_3d_values_read_back_with_h5py_and_meshio() {
    values_read_back("lame-3d");
}
