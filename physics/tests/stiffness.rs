//! Element stiffness matrices: symmetric, positive semidefinite, with exactly the rigid
//! body modes (3 in 2D, 6 in 3D) as null space.
#![allow(clippy::needless_range_loop)]

mod common;

use common::jacobi_eigenvalues;
use porofrac_physics::assembly::{
    assemble_jacobian, CellSet, DenseMatrix, Field, Interleaved, UniformCells, Zero,
};
use porofrac_physics::fe::{reference_nodes, CellKind};
use porofrac_physics::materials::Elastic;
use porofrac_physics::terms::Elasticity;

/// A distorted element of `kind` (positive orientation), straight-sided.
fn element(kind: CellKind) -> Vec<[f64; 3]> {
    let a = [[1.2, 0.3, -0.1], [-0.2, 0.9, 0.25], [0.15, -0.1, 1.4]];
    let mut x: Vec<[f64; 3]> = reference_nodes(kind)
        .iter()
        .map(|r| {
            let mut p = [0.5, -0.3, 0.2];
            for i in 0..3 {
                for k in 0..3 {
                    p[i] += a[i][k] * r[k];
                }
            }
            p
        })
        .collect();
    if kind.dim() == 2 {
        for p in x.iter_mut() {
            p[2] = 0.0;
        }
    }
    x
}

fn stiffness(kind: CellKind) -> (DenseMatrix, Vec<[f64; 3]>) {
    let coords = element(kind);
    let nodes: Vec<usize> = (0..kind.n_nodes()).collect();
    let topo = UniformCells {
        kind,
        nodes: &nodes,
    };
    let set = CellSet {
        coords: &coords,
        topology: &topo,
        cells: &[0],
    };
    let dim = kind.dim();
    let fields = [Field::vector(dim, &Interleaved)];
    let elastic = Elasticity::new(|_| Elastic::from_young_poisson(1.0, 0.3).unwrap());
    let n = kind.n_nodes() * dim;
    let mut k = DenseMatrix::zeros(n, n);
    assemble_jacobian(&set, &fields, &Zero, None, &[&elastic], &mut k).unwrap();
    (k, coords)
}

/// Rigid body modes: translations and infinitesimal rotations about the origin.
fn rigid_modes(dim: usize, x: &[[f64; 3]]) -> Vec<Vec<f64>> {
    let mut modes = Vec::new();
    for t in 0..dim {
        modes.push(
            x.iter()
                .flat_map(|_| (0..dim).map(move |c| if c == t { 1.0 } else { 0.0 }))
                .collect(),
        );
    }
    let rot = |i: usize, j: usize| -> Vec<f64> {
        x.iter()
            .flat_map(|p| {
                let mut v = [0.0; 3];
                v[i] = -p[j];
                v[j] = p[i];
                v.into_iter().take(dim)
            })
            .collect()
    };
    modes.push(rot(0, 1));
    if dim == 3 {
        modes.push(rot(1, 2));
        modes.push(rot(2, 0));
    }
    modes
}

fn check(kind: CellKind) {
    let dim = kind.dim();
    let (k, x) = stiffness(kind);
    let n = k.nrows;
    let kmax = k.data.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for i in 0..n {
        for j in 0..n {
            assert!(
                (k.get(i, j) - k.get(j, i)).abs() <= 1e-14 * kmax,
                "{kind:?} not symmetric"
            );
        }
    }
    // K r = 0 for every rigid mode.
    for r in rigid_modes(dim, &x) {
        let rn = r.iter().map(|v| v * v).sum::<f64>().sqrt();
        for i in 0..n {
            let kr: f64 = (0..n).map(|j| k.get(i, j) * r[j]).sum();
            assert!(kr.abs() < 1e-12 * kmax * rn, "{kind:?}: K r != 0");
        }
    }
    // Spectrum: exactly the rigid modes are zero, the rest clearly positive.
    let ev = jacobi_eigenvalues(&k.data, n);
    let lmax = ev[n - 1];
    let trace: f64 = (0..n).map(|i| k.get(i, i)).sum();
    assert!(
        (ev.iter().sum::<f64>() - trace).abs() < 1e-12 * trace,
        "Jacobi routine lost the trace"
    );
    let rigid = if dim == 2 { 3 } else { 6 };
    let zeros = ev.iter().filter(|&&l| l.abs() < 1e-10 * lmax).count();
    assert_eq!(zeros, rigid, "{kind:?} eigenvalues {ev:?}");
    assert!(
        ev[0] > -1e-10 * lmax,
        "{kind:?}: negative eigenvalue {}",
        ev[0]
    );
    assert!(
        ev[rigid] > 1e-4 * lmax,
        "{kind:?}: smallest deformation mode {:e}",
        ev[rigid] / lmax
    );
    println!(
        "{kind:?}: {n} x {n}, {zeros} zero eigenvalues (|l| < 1e-10 lmax), smallest nonzero / largest = {:.3e}",
        ev[rigid] / lmax
    );
}

#[test]
fn tri6_stiffness() {
    check(CellKind::Tri6);
}

#[test]
fn tet10_stiffness() {
    check(CellKind::Tet10);
}

#[test]
fn p1_stiffness() {
    check(CellKind::Tri3);
    check(CellKind::Tet4);
}
