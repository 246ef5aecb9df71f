//! Convergence on refined structured Tri6 meshes of the unit square: the L2 error of the
//! P2 interpolant of a smooth field decreases at order 3, and so does the error of the
//! P2 finite element solution of a manufactured plane-strain problem.
#![allow(clippy::needless_range_loop)]

mod common;

use common::{solve_free, square, Csr};
use porofrac_physics::assembly::{
    assemble_jacobian, assemble_residual, l2_error, radial_xy, Field, Interleaved, L2Sums,
    Triplets, VolumeTerm,
};
use porofrac_physics::fe::CellKind;
use porofrac_physics::materials::Elastic;
use porofrac_physics::terms::{BodyForce, Elasticity};
use std::f64::consts::PI;

fn smooth(x: &[f64; 3]) -> [f64; 3] {
    [
        (1.3 * x[0]).sin() * (0.7 * x[1]).exp() + 0.2,
        (2.0 * x[0] * x[1]).cos() - x[1] * x[1] * x[0],
        0.0,
    ]
}

fn rates(label: &str, ns: &[usize], errs: &[f64]) -> Vec<f64> {
    let r: Vec<f64> = (1..errs.len())
        .map(|i| (errs[i - 1] / errs[i]).ln() / (ns[i] as f64 / ns[i - 1] as f64).ln())
        .collect();
    let es: Vec<String> = errs.iter().map(|e| format!("{e:.3e}")).collect();
    let rs: Vec<String> = r.iter().map(|v| format!("{v:.3}")).collect();
    println!("{label}: n = {ns:?}, relative L2 errors = {es:?}, orders = {rs:?}");
    r
}

#[test]
fn interpolant_converges_at_order_3() {
    let ns = [2, 4, 8, 16];
    let (mut e, mut es) = (Vec::new(), Vec::new());
    for &n in &ns {
        let mesh = square(n, CellKind::Tri6, false);
        let mut u = vec![0.0; 2 * mesh.coords.len()];
        for (i, x) in mesh.coords.iter().enumerate() {
            let v = smooth(x);
            u[2 * i] = v[0];
            u[2 * i + 1] = v[1];
        }
        let ids = mesh.cell_ids();
        let set = mesh.cell_set(&ids);
        // Split the cells in two "ranks" and reduce the sums, as the app does.
        let (a, b) = ids.split_at(ids.len() / 3);
        let field = Field::vector(2, &Interleaved);
        let part = |cells: &[usize]| {
            l2_error(&mesh.cell_set(cells), &field, &u, smooth, radial_xy).unwrap()
        };
        let sums: L2Sums = part(a) + part(b);
        let whole = l2_error(&set, &field, &u, smooth, radial_xy).unwrap();
        assert!((sums.error_sq - whole.error_sq).abs() <= 1e-12 * whole.error_sq);
        e.push(sums.relative());
        es.push(sums.scalar_relative());
    }
    let r = rates("P2 interpolant |u|", &ns, &e);
    let rs = rates("P2 interpolant radial u", &ns, &es);
    assert!(r.iter().skip(1).all(|&v| v >= 2.8), "{r:?}");
    assert!(rs.iter().skip(1).all(|&v| v >= 2.8), "{rs:?}");
}

#[test]
fn manufactured_solution_converges_at_order_3() {
    // u = (sin pi x sin pi y) (1, 1) vanishes on the boundary; plane strain, so
    // div sigma = mu lap u + (lambda + mu) grad div u and f = -div sigma.
    let mat = Elastic::from_young_poisson(1.0, 0.3).unwrap();
    let (l, m) = (mat.lambda(), mat.mu());
    let exact = |x: &[f64; 3]| {
        let s = (PI * x[0]).sin() * (PI * x[1]).sin();
        [s, s, 0.0]
    };
    let force = move |_cell: usize, x: &[f64; 3]| {
        let (sx, cx, sy, cy) = (
            (PI * x[0]).sin(),
            (PI * x[0]).cos(),
            (PI * x[1]).sin(),
            (PI * x[1]).cos(),
        );
        let lap = -2.0 * PI * PI * sx * sy;
        let gdiv = PI * PI * (cx * cy - sx * sy);
        let div_sigma = m * lap + (l + m) * gdiv;
        [-div_sigma, -div_sigma, 0.0]
    };
    let ns = [4, 8, 16];
    let mut e = Vec::new();
    for &n in &ns {
        let mesh = square(n, CellKind::Tri6, true);
        let ndof = 2 * mesh.coords.len();
        let ids = mesh.cell_ids();
        let set = mesh.cell_set(&ids);
        let fields = [Field::vector(2, &Interleaved)];
        let elastic = Elasticity::new(|_| mat);
        let body = BodyForce::density(force);
        let terms: [&dyn VolumeTerm; 2] = [&elastic, &body];
        let u0 = vec![0.0; ndof];
        let mut r = vec![0.0; ndof];
        assemble_residual(&set, &fields, &u0, None, &terms, &mut r).unwrap();
        let mut jac = Triplets::default();
        assemble_jacobian(&set, &fields, &u0, None, &terms, &mut jac).unwrap();
        let k = Csr::from_triplets(ndof, jac.0);
        let fixed: Vec<bool> = (0..ndof).map(|d| mesh.on_boundary[d / 2]).collect();
        let du = solve_free(&k, &r, &fixed);
        let sums = l2_error(&set, &fields[0], &du, exact, radial_xy).unwrap();
        e.push(sums.relative());
    }
    let r = rates("P2 elasticity solution", &ns, &e);
    assert!(r.last().copied().unwrap() >= 2.8, "{r:?}");
}

#[test]
fn gravity_constructor_and_quadrature_override() {
    // BodyForce::gravity: total residual of -rho g over the unit square is -rho g * 1.
    let mesh = square(3, CellKind::Tri6, true);
    let ids = mesh.cell_ids();
    let set = mesh.cell_set(&ids);
    let fields = [Field::vector(2, &Interleaved)];
    let plain = BodyForce::gravity(|_| 2500.0, [0.0, -9.81, 0.0]);
    let fine = BodyForce::gravity(|_| 2500.0, [0.0, -9.81, 0.0]).with_quadrature_degree(6);
    for body in [&plain as &dyn VolumeTerm, &fine] {
        let mut r = vec![0.0; 2 * mesh.coords.len()];
        assemble_residual(&set, &fields, &vec![0.0; r.len()], None, &[body], &mut r).unwrap();
        let fy: f64 = r.iter().skip(1).step_by(2).sum();
        let fx: f64 = r.iter().step_by(2).sum();
        assert!(
            (fy - 2500.0 * 9.81).abs() < 1e-9 * 2500.0 * 9.81 && fx.abs() < 1e-9,
            "{fx} {fy}"
        );
    }
}
