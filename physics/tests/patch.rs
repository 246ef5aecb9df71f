//! Patch tests: a linear displacement field is reproduced exactly by P1 and P2
//! triangles and tetrahedra on distorted meshes (interior residual zero, constant exact
//! stress), and a Dirichlet solve with linear boundary values recovers it.
#![allow(clippy::needless_range_loop)]

mod common;

use common::{cube, solve_free, square, Csr, Mesh};
use porofrac_physics::assembly::{
    assemble_jacobian, assemble_residual, Field, Interleaved, Triplets, VolumeTerm,
};
use porofrac_physics::fe::CellKind;
use porofrac_physics::kernels::elasticity::stress;
use porofrac_physics::materials::Elastic;
use porofrac_physics::terms::{cell_stress, Elasticity};

/// grad u of the imposed field u = A x + b (non-symmetric A: includes a rotation).
const A: [[f64; 3]; 3] = [
    [1.0e-3, 4.0e-4, -2.0e-4],
    [-1.0e-4, -6.0e-4, 3.0e-4],
    [5.0e-4, 2.0e-4, 8.0e-4],
];
const B: [f64; 3] = [1e-3, -2e-3, 5e-4];

fn linear(dim: usize, x: &[f64; 3]) -> [f64; 3] {
    let mut u = [0.0; 3];
    for i in 0..dim {
        u[i] = B[i];
        for j in 0..dim {
            u[i] += A[i][j] * x[j];
        }
    }
    u
}

/// Per-cell material lookup (one material: a constant stress needs a homogeneous patch).
fn materials(_cell: usize) -> Elastic {
    Elastic::from_young_poisson(20e9, 0.3).unwrap()
}

fn patch(mesh: &Mesh) {
    let dim = mesh.kind.dim();
    let nn = mesh.coords.len();
    let ids = mesh.cell_ids();
    let set = mesh.cell_set(&ids);
    let dofs = Interleaved;
    let fields = [Field::vector(dim, &dofs)];
    let mut u = vec![0.0; nn * dim];
    for (n, x) in mesh.coords.iter().enumerate() {
        let v = linear(dim, x);
        u[n * dim..(n + 1) * dim].copy_from_slice(&v[..dim]);
    }
    let elastic = Elasticity::new(materials);
    let terms: [&dyn VolumeTerm; 1] = [&elastic];

    // 1. Residual of interior DOFs vanishes.
    let mut r = vec![0.0; nn * dim];
    assemble_residual(&set, &fields, &u, None, &terms, &mut r).unwrap();
    let scale = r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(scale > 0.0);
    let mut worst = 0.0f64;
    for n in 0..nn {
        if !mesh.on_boundary[n] {
            for c in 0..dim {
                worst = worst.max(r[n * dim + c].abs() / scale);
            }
        }
    }
    assert!(
        worst < 1e-10,
        "{:?}: interior residual {worst:e} (relative)",
        mesh.kind
    );
    // Boundary reactions balance (no loads): sum of all residuals is zero.
    for c in 0..dim {
        let s: f64 = (0..nn).map(|n| r[n * dim + c]).sum();
        assert!(s.abs() < 1e-10 * scale);
    }

    // 2. Constant, exact stress.
    let exact = stress(dim, &materials(0), &A);
    let smax = exact.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()));
    let sig = cell_stress(&set, &fields, 0, &u, materials).unwrap();
    assert_eq!(sig.len(), ids.len());
    for s in &sig {
        for i in 0..3 {
            for j in 0..3 {
                assert!(
                    (s[i][j] - exact[i][j]).abs() < 1e-10 * smax,
                    "{:?} sigma_{i}{j}",
                    mesh.kind
                );
            }
        }
    }

    // 3. Solve J du = -R(u0) with u0 = linear field on the boundary, 0 inside.
    let fixed: Vec<bool> = (0..nn * dim).map(|d| mesh.on_boundary[d / dim]).collect();
    let u0: Vec<f64> = (0..nn * dim)
        .map(|d| if fixed[d] { u[d] } else { 0.0 })
        .collect();
    let mut r0 = vec![0.0; nn * dim];
    assemble_residual(&set, &fields, &u0, None, &terms, &mut r0).unwrap();
    let mut jac = Triplets::default();
    assemble_jacobian(&set, &fields, &u0, None, &terms, &mut jac).unwrap();
    let k = Csr::from_triplets(nn * dim, jac.0);
    let du = solve_free(&k, &r0, &fixed);
    let umax = u.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for d in 0..nn * dim {
        assert!(
            (u0[d] + du[d] - u[d]).abs() < 1e-9 * umax,
            "{:?} dof {d}",
            mesh.kind
        );
    }
}

#[test]
fn patch_tri3() {
    patch(&square(4, CellKind::Tri3, true));
}

#[test]
fn patch_tri6() {
    patch(&square(3, CellKind::Tri6, true));
}

#[test]
fn patch_tri6_curved_edges() {
    // Isoparametric Tri6 with curved interior edges: the P2 map still contains linear
    // fields, and the degree-2 rule integrates cof(J) grad N exactly in 2D.
    let mut mesh = square(3, CellKind::Tri6, true);
    let m = 7;
    for j in 1..m - 1 {
        for i in 1..m - 1 {
            if i % 2 == 1 || j % 2 == 1 {
                let id = j * m + i;
                mesh.coords[id][0] += 0.03 * common::hash01(5 * id);
                mesh.coords[id][1] += 0.03 * common::hash01(5 * id + 1);
            }
        }
    }
    patch(&mesh);
}

#[test]
fn patch_tet4() {
    patch(&cube(3, CellKind::Tet4, true));
}

#[test]
fn patch_tet10() {
    patch(&cube(2, CellKind::Tet10, true));
}
