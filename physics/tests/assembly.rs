//! Assembly mechanics: the Jacobian is the derivative of the residual (single field and
//! a Taylor-Hood u P2 + p P1 pair), sink errors pass through, bad cells are named.
#![allow(clippy::needless_range_loop)]

mod common;

use common::{cube, hash01, square};
use porofrac_physics::assembly::{
    assemble_jacobian, assemble_residual, AssemblyError, ByNode, CellSet, Couplings, DenseMatrix,
    Field, Interleaved, MatrixSink, Point, PointJacobian, PointResidual, VolumeTerm,
};
use porofrac_physics::fe::{CellKind, FeError};
use porofrac_physics::materials::Elastic;
use porofrac_physics::terms::{BodyForce, Elasticity};

fn mat(cell: usize) -> Elastic {
    // Two materials, alternating by cell.
    if cell & 1 == 0 {
        Elastic::from_young_poisson(10e9, 0.25).unwrap()
    } else {
        Elastic::from_young_poisson(3e9, 0.35).unwrap()
    }
}

/// J v against R(u + v) - R(u) (exact for linear terms up to rounding).
fn check_jv(set: &CellSet<'_>, fields: &[Field<'_>], terms: &[&dyn VolumeTerm], n: usize) {
    let u: Vec<f64> = (0..n).map(|i| 1e-3 * hash01(i)).collect();
    let v: Vec<f64> = (0..n).map(|i| 1e-4 * hash01(i + 7919)).collect();
    let uv: Vec<f64> = u.iter().zip(&v).map(|(a, b)| a + b).collect();
    let (mut r0, mut r1) = (vec![0.0; n], vec![0.0; n]);
    assemble_residual(set, fields, &u, None, terms, &mut r0).unwrap();
    assemble_residual(set, fields, &uv, None, terms, &mut r1).unwrap();
    let mut j = DenseMatrix::zeros(n, n);
    assemble_jacobian(set, fields, &u, None, terms, &mut j).unwrap();
    let jv: Vec<f64> = (0..n)
        .map(|i| (0..n).map(|k| j.get(i, k) * v[k]).sum())
        .collect();
    let scale = jv.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    assert!(scale > 0.0);
    for i in 0..n {
        assert!(
            (r1[i] - r0[i] - jv[i]).abs() < 1e-9 * scale,
            "dof {i}: {} vs {}",
            r1[i] - r0[i],
            jv[i]
        );
    }
}

#[test]
fn jacobian_is_derivative_of_residual() {
    let mesh = cube(1, CellKind::Tet10, true);
    let ids = mesh.cell_ids();
    let set = mesh.cell_set(&ids);
    let fields = [Field::vector(3, &Interleaved)];
    let elastic = Elasticity::new(mat);
    let body = BodyForce::gravity(|_| 2000.0, [0.0, 0.0, -9.81]);
    check_jv(&set, &fields, &[&elastic, &body], 3 * mesh.coords.len());
}

/// A Biot-like toy pair on fields (u, p): u gets f1 = sigma(u) - b p I, p gets
/// f0 = p / M + b div u and f1 = k grad p.
struct ToyBiot {
    b: f64,
    inv_m: f64,
    k: f64,
}

impl VolumeTerm for ToyBiot {
    fn test_field(&self) -> usize {
        1
    }
    fn quadrature_degree(&self, kind: CellKind) -> usize {
        2 * kind.order()
    }
    fn residual(&self, _cell: usize, p: &Point<'_>, r: &mut PointResidual) {
        let (u, pr) = (&p.fields[0], &p.fields[1]);
        let div: f64 = (0..p.dim).map(|i| u.grad[i][i]).sum();
        r.f0[0] += self.inv_m * pr.value[0] + self.b * div;
        for d in 0..p.dim {
            r.f1[0][d] += self.k * pr.grad[0][d];
        }
    }
    fn couplings(&self, trial: usize) -> Couplings {
        if trial == 0 {
            Couplings {
                g1: true,
                ..Couplings::NONE
            }
        } else {
            Couplings {
                g0: true,
                g3: true,
                ..Couplings::NONE
            }
        }
    }
    fn jacobian(&self, _cell: usize, trial: usize, p: &Point<'_>, j: &mut PointJacobian) {
        if trial == 0 {
            for e in 0..p.dim {
                j.g1[0][e][e] += self.b;
            }
        } else {
            j.g0[0][0] += self.inv_m;
            for d in 0..p.dim {
                j.g3[0][0][d][d] += self.k;
            }
        }
    }
}

/// The u-equation coupling -b p I of the toy pair.
struct ToyCoupling {
    b: f64,
}

impl VolumeTerm for ToyCoupling {
    fn quadrature_degree(&self, kind: CellKind) -> usize {
        2 * kind.order()
    }
    fn residual(&self, _cell: usize, p: &Point<'_>, r: &mut PointResidual) {
        for i in 0..p.dim {
            r.f1[i][i] -= self.b * p.fields[1].value[0];
        }
    }
    fn couplings(&self, trial: usize) -> Couplings {
        if trial == 1 {
            Couplings {
                g2: true,
                ..Couplings::NONE
            }
        } else {
            Couplings::NONE
        }
    }
    fn jacobian(&self, _cell: usize, trial: usize, p: &Point<'_>, j: &mut PointJacobian) {
        if trial == 1 {
            for i in 0..p.dim {
                j.g2[i][0][i] -= self.b;
            }
        }
    }
}

#[test]
fn taylor_hood_pair_blocks() {
    for mesh in [
        square(2, CellKind::Tri6, true),
        cube(1, CellKind::Tet10, true),
    ] {
        let dim = mesh.kind.dim();
        let nn = mesh.coords.len();
        let ids = mesh.cell_ids();
        let set = mesh.cell_set(&ids);
        // u: DOFs 0..dim*nn interleaved; p: DOF dim*nn + node (mid-edge nodes unused).
        let pdofs = ByNode(move |node: usize, _c: usize| dim * nn + node);
        let fields = [
            Field::vector(dim, &Interleaved),
            Field::vertex_scalar(&pdofs),
        ];
        let elastic = Elasticity::new(mat);
        let coupling = ToyCoupling { b: 0.8 };
        let flow = ToyBiot {
            b: 0.8,
            inv_m: 1e-9,
            k: 1e-3,
        };
        check_jv(&set, &fields, &[&elastic, &coupling, &flow], (dim + 1) * nn);

        // Element blocks have the P1 size for p: record what the sink receives.
        struct Shapes(Vec<(usize, usize)>);
        impl MatrixSink for Shapes {
            type Error = ();
            fn add(&mut self, rows: &[usize], cols: &[usize], vals: &[f64]) -> Result<(), ()> {
                assert_eq!(vals.len(), rows.len() * cols.len());
                self.0.push((rows.len(), cols.len()));
                Ok(())
            }
        }
        let mut s = Shapes(Vec::new());
        assemble_jacobian(
            &set,
            &fields,
            &vec![0.0; (dim + 1) * nn],
            None,
            &[&elastic, &coupling, &flow],
            &mut s,
        )
        .unwrap();
        let (nu, np) = (mesh.kind.n_nodes() * dim, dim + 1);
        let mut kinds = s.0.clone();
        kinds.sort_unstable();
        kinds.dedup();
        let mut expect = vec![(nu, nu), (nu, np), (np, nu), (np, np)];
        expect.sort_unstable();
        assert_eq!(kinds, expect);
        assert_eq!(s.0.len(), 4 * ids.len());
    }
}

#[test]
fn sink_errors_and_bad_cells_are_reported() {
    let mesh = square(2, CellKind::Tri3, false);
    let ids = mesh.cell_ids();
    let set = mesh.cell_set(&ids);
    let fields = [Field::vector(2, &Interleaved)];
    let elastic = Elasticity::new(mat);
    let u = vec![0.0; 2 * mesh.coords.len()];

    struct Failing;
    impl MatrixSink for Failing {
        type Error = String;
        fn add(&mut self, rows: &[usize], _c: &[usize], _v: &[f64]) -> Result<(), String> {
            Err(format!("PETSc error 63 at row {}", rows[0]))
        }
    }
    match assemble_jacobian(&set, &fields, &u, None, &[&elastic], &mut Failing) {
        Err(AssemblyError::Sink(msg)) => assert!(msg.contains("PETSc error 63")),
        other => panic!("{other:?}"),
    }

    // Cell 5 inverted.
    let mut bad = square(2, CellKind::Tri3, false);
    bad.cells.swap(5 * 3 + 1, 5 * 3 + 2);
    let set_bad = bad.cell_set(&ids);
    let mut r = vec![0.0; u.len()];
    let err = assemble_residual(&set_bad, &fields, &u, None, &[&elastic], &mut r).unwrap_err();
    assert!(
        matches!(
            err,
            AssemblyError::Fe(FeError::NonPositiveJacobian { cell: 5, .. })
        ),
        "{err:?}"
    );
    assert!(err.to_string().contains("cell 5"), "{err}");

    // A term testing a field that was not given.
    let wrong = Elasticity::new(mat).on_field(1);
    let err = assemble_residual(&set, &fields, &u, None, &[&wrong], &mut r).unwrap_err();
    assert!(matches!(err, AssemblyError::Setup(_)), "{err:?}");
}
