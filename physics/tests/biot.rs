//! Biot poroelasticity assembly: the coupled u-p Jacobian is the derivative of the
//! residual (all terms, theta = 1 and 1/2, tri6 and tet10), rate terms need a time level,
//! and the boundary, point-source and post-processing pieces give what they should.
#![allow(clippy::needless_range_loop)]

mod common;

use common::{boundary_facets, cube, hash01, square, vertex_numbering, Mesh};
use porofrac_physics::assembly::{
    assemble_boundary_residual, assemble_jacobian, assemble_residual, AssemblyError, ByNode,
    DenseMatrix, FacetSet, Field, Interleaved, TimeLevel, TimeStep, VolumeTerm,
};
use porofrac_physics::fe::{locate_point, CellKind};
use porofrac_physics::materials::{
    Biot, Elastic, Permeability, Poroelastic, PoroelasticParameters,
};
use porofrac_physics::terms::{
    cell_darcy_velocity, cell_poroelastic_stress, point_source_residual, BiotCoupling, BodyForce,
    Darcy, Elasticity, FluidFlux, FluidSource, Storage, StrainRate,
};

const GRAVITY: [f64; 3] = [0.0, -9.81, 0.0];

/// Two materials, alternating by cell; the second anisotropic and given by K_s.
fn material(cell: usize) -> Poroelastic {
    let p = if cell & 1 == 0 {
        PoroelasticParameters {
            drained: Elastic::from_young_poisson(10e9, 0.25).unwrap(),
            biot: Biot::Coefficient(0.8),
            fluid_modulus: 2.2e9,
            porosity: 0.2,
            permeability: Permeability::Isotropic(1e-13),
            viscosity: 1e-3,
            solid_density: 2650.0,
            fluid_density: 1000.0,
        }
    } else {
        PoroelasticParameters {
            drained: Elastic::from_shear_poisson(2e9, 0.3).unwrap(),
            biot: Biot::GrainModulus(40e9),
            fluid_modulus: 2.0e9,
            porosity: 0.1,
            permeability: Permeability::Tensor([
                [3e-13, 1e-13, 5e-14],
                [1e-13, 2e-13, -4e-14],
                [5e-14, -4e-14, 1e-13],
            ]),
            viscosity: 2e-3,
            solid_density: 2500.0,
            fluid_density: 1050.0,
        }
    };
    Poroelastic::new(p).unwrap()
}

/// u interleaved on all nodes (DOFs 0..dim nn), p on the vertices after it.
struct Layout {
    dim: usize,
    nu: usize,
    vmap: Vec<usize>,
    n: usize,
}

impl Layout {
    fn new(mesh: &Mesh) -> Layout {
        let dim = mesh.kind.dim();
        let nu = dim * mesh.coords.len();
        let (vmap, nv) = vertex_numbering(mesh);
        Layout {
            dim,
            nu,
            vmap,
            n: nu + nv,
        }
    }
    fn p_dof(&self, node: usize) -> usize {
        self.nu + self.vmap[node]
    }
}

/// Central-difference columns of R against the assembled J, block by block: for each
/// (row field, column field) block the largest |J - FD| must be below `1e-8` times the
/// largest |J| of that block.
///
/// Tolerance: R is linear, so the central difference has no truncation error; its
/// rounding error is ~ eps |R_i| / h. With h = 1e-6 m on u (|R_u| ~ 1e7 N, J_uu ~ 1e9 N/m)
/// and h = 1e3 Pa on p (|R_p| ~ 1e-3 m^3/s, J_pp ~ 1e-12 m^3/(Pa s), J_up ~ 0.1 m^2) the
/// relative rounding error of every block is <= 1e-11: 1e-8 leaves a margin of 1e3, and a
/// wrong coupling (a missing factor theta, dt or b) is an O(1) relative error.
fn check_coupled_jacobian(mesh: &Mesh, theta: f64) {
    let lay = Layout::new(mesh);
    let (dim, n) = (lay.dim, lay.n);
    let ids = mesh.cell_ids();
    let set = mesh.cell_set(&ids);
    let pdofs = ByNode(|node: usize, _c: usize| lay.p_dof(node));
    let fields = [
        Field::vector(dim, &Interleaved),
        Field::vertex_scalar(&pdofs),
    ];
    let elastic = Elasticity::new(|c| material(c).drained());
    let coupling = BiotCoupling::new(material);
    let weight = BodyForce::gravity(|c| material(c).bulk_density(), GRAVITY);
    let storage = Storage::new(material);
    let strain_rate = StrainRate::new(material);
    let darcy = Darcy::new(material, GRAVITY);
    let source = FluidSource::new(|_c, x: &[f64; 3]| 1e-6 * (1.0 + x[0] - 0.5 * x[1]));
    let terms: [&dyn VolumeTerm; 7] = [
        &elastic,
        &coupling,
        &weight,
        &storage,
        &strain_rate,
        &darcy,
        &source,
    ];
    // States at t_{n+1} and t_n: u ~ 1e-3 m, p ~ 1e6 Pa.
    let scale = |i: usize| if i < lay.nu { 1e-3 } else { 1e6 };
    let x: Vec<f64> = (0..n).map(|i| scale(i) * hash01(i)).collect();
    let x_n: Vec<f64> = (0..n).map(|i| scale(i) * hash01(i + 7919)).collect();
    let time = TimeLevel::new(&x_n, TimeStep::new(0.37, theta).unwrap());
    let residual = |state: &Vec<f64>| {
        let mut r = vec![0.0; n];
        assemble_residual(&set, &fields, state, Some(time), &terms, &mut r).unwrap();
        r
    };
    let mut j = DenseMatrix::zeros(n, n);
    assemble_jacobian(&set, &fields, &x, Some(time), &terms, &mut j).unwrap();
    // [row block][col block]: (max |J - FD|, max |J|).
    let mut stats = [[(0.0f64, 0.0f64); 2]; 2];
    let block = |i: usize| usize::from(i >= lay.nu);
    for col in 0..n {
        let h = if col < lay.nu { 1e-6 } else { 1e3 };
        let (mut xp, mut xm) = (x.clone(), x.clone());
        xp[col] += h;
        xm[col] -= h;
        let (rp, rm) = (residual(&xp), residual(&xm));
        for row in 0..n {
            let fd = (rp[row] - rm[row]) / (2.0 * h);
            let s = &mut stats[block(row)][block(col)];
            s.0 = s.0.max((fd - j.get(row, col)).abs());
            s.1 = s.1.max(j.get(row, col).abs());
        }
    }
    let names = ["u", "p"];
    for a in 0..2 {
        for b in 0..2 {
            let (err, big) = stats[a][b];
            eprintln!(
                "{:?} theta {theta}: block ({}, {}) max |J| = {big:.3e}, max |J - FD| / max |J| = {:.2e}",
                mesh.kind,
                names[a],
                names[b],
                err / big
            );
            assert!(big > 0.0, "block ({a}, {b}) is empty");
            assert!(err <= 1e-8 * big, "block ({a}, {b}): {err:e} vs {big:e}");
        }
    }
}

#[test]
fn coupled_jacobian_matches_finite_differences_tri6() {
    let mesh = square(2, CellKind::Tri6, true);
    for theta in [1.0, 0.5] {
        check_coupled_jacobian(&mesh, theta);
    }
}

#[test]
fn coupled_jacobian_matches_finite_differences_tet10() {
    let mesh = cube(1, CellKind::Tet10, true);
    for theta in [1.0, 0.5] {
        check_coupled_jacobian(&mesh, theta);
    }
}

#[test]
fn rate_terms_need_a_time_level_and_stationary_darcy_is_steady_flow() {
    let mesh = square(2, CellKind::Tri6, true);
    let lay = Layout::new(&mesh);
    let ids = mesh.cell_ids();
    let set = mesh.cell_set(&ids);
    let pdofs = ByNode(|node: usize, _c: usize| lay.p_dof(node));
    let fields = [Field::vector(2, &Interleaved), Field::vertex_scalar(&pdofs)];
    let x = vec![0.0; lay.n];
    let mut r = vec![0.0; lay.n];
    let storage = Storage::new(material);
    let err = assemble_residual(&set, &fields, &x, None, &[&storage], &mut r).unwrap_err();
    assert!(
        matches!(&err, AssemblyError::Setup(m) if m.contains("TimeLevel")),
        "{err}"
    );
    let mut j = DenseMatrix::zeros(lay.n, lay.n);
    let rate = StrainRate::new(material);
    assert!(assemble_jacobian(&set, &fields, &x, None, &[&rate], &mut j).is_err());

    // Hydrostatic pressure p = rho_w |g| (1 - y) on a uniform-fluid-density mesh: the
    // stationary Darcy residual vanishes at every pressure DOF (no flow), whatever the
    // anisotropic permeability.
    let same_fluid = |c: usize| {
        let mut p = *material(c).parameters();
        p.fluid_density = 1000.0;
        Poroelastic::new(p).unwrap()
    };
    let darcy = Darcy::new(same_fluid, GRAVITY);
    let mut x = vec![0.0; lay.n];
    for (node, xy) in mesh.coords.iter().enumerate() {
        if lay.vmap[node] != usize::MAX {
            x[lay.p_dof(node)] = 1000.0 * 9.81 * (1.0 - xy[1]);
        }
    }
    assemble_residual(&set, &fields, &x, None, &[&darcy], &mut r).unwrap();
    let worst = r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    // Scale: one row of the flux term, mobility * |grad p| * cell size ~ 3e-10 * 1e4 * 0.5.
    assert!(
        worst < 1e-12 * 3e-10 * 1e4,
        "hydrostatic residual {worst:e}"
    );
    // And no velocity, to rounding against the scale mobility * rho_w |g| = 3e-6 m/s.
    let q = cell_darcy_velocity(&set, &fields, 1, &x, same_fluid, GRAVITY, None).unwrap();
    assert!(q.iter().flatten().all(|v| v.abs() < 1e-12 * 3e-6), "{q:?}");
}

#[test]
fn fluid_flux_and_point_source_loads() {
    // qbar on the whole boundary of the unit square: the p rows receive int_Gamma N_a qbar,
    // qbar L/2 per vertex of each straight facet, summing to qbar * perimeter; no u row
    // receives anything.
    let mesh = square(3, CellKind::Tri6, false);
    let lay = Layout::new(&mesh);
    let pdofs = ByNode(|node: usize, _c: usize| lay.p_dof(node));
    let fields = [Field::vector(2, &Interleaved), Field::vertex_scalar(&pdofs)];
    let facets = boundary_facets(&mesh);
    let fids = facets.ids();
    let fset = FacetSet {
        coords: &mesh.coords,
        topology: &facets,
        facets: &fids,
    };
    let qbar = 2.5e-7;
    let flux = FluidFlux::new(|_f, _x: &[f64; 3]| qbar);
    let mut r = vec![0.0; lay.n];
    assemble_boundary_residual(&fset, &fields, &vec![0.0; lay.n], &[&flux], &mut r).unwrap();
    assert!(r[..lay.nu].iter().all(|&v| v == 0.0));
    let total: f64 = r[lay.nu..].iter().sum();
    assert!((total - 4.0 * qbar).abs() < 1e-14 * qbar, "{total}");
    let h = 1.0 / 3.0;
    for (node, xy) in mesh.coords.iter().enumerate() {
        if lay.vmap[node] == usize::MAX || !mesh.on_boundary[node] {
            continue;
        }
        let corner = (xy[0] == 0.0 || xy[0] == 1.0) && (xy[1] == 0.0 || xy[1] == 1.0);
        // A corner bounds two facets, each giving qbar h/2; an edge vertex too.
        let expect = qbar * h;
        let got = r[lay.p_dof(node)];
        assert!(
            (got - expect).abs() < 1e-14 * qbar,
            "node {node} {corner}: {got}"
        );
    }

    // Point source in a cell: loads -V N_a summing to -V, and the P1 values reproduce
    // the point.
    let x_s = [0.4, 0.45, 0.0];
    let cell_nodes =
        |c: usize| -> Vec<[f64; 3]> { mesh.cell(c).iter().map(|&n| mesh.coords[n]).collect() };
    let found: Vec<usize> = (0..mesh.num_cells())
        .filter(|&c| locate_point(CellKind::Tri6, &cell_nodes(c), &x_s, 1e-10).is_some())
        .collect();
    assert_eq!(
        found.len(),
        1,
        "the point lies in exactly one cell: {found:?}"
    );
    let nodes = cell_nodes(found[0]);
    let at = locate_point(CellKind::Tri6, &nodes, &x_s, 1e-10).unwrap();
    let load = point_source_residual(1e-3, &at);
    assert_eq!(load.len(), 3);
    assert!((load.iter().sum::<f64>() + 1e-3).abs() < 1e-15);
    for k in 0..2 {
        let x: f64 = (0..3).map(|a| at.vertex_values()[a] * nodes[a][k]).sum();
        assert!((x - x_s[k]).abs() < 1e-14);
    }
}

#[test]
fn stress_and_velocity_post_processing() {
    // u = E x (uniform strain), p = p_a + g . x (linear): effective stress C : E,
    // total C : E - b p I with the cell mean of p, velocity -(k/mu)(grad p - rho_w g); with an
    // in-situ state (sigma_0 linear in y, p_0), sigma_0 + b p_0 I is added to both stresses
    // (sigma_0 at the centroid: the cell mean of a linear field).
    let sigma0 = |y: f64| {
        [
            [-3e6, 1e5, 0.0],
            [1e5, -7e6 + 2e4 * y, 0.0],
            [0.0, 0.0, -4e6],
        ]
    };
    let p0 = 5e5;
    let in_situ = |_: usize, x: &[f64; 3]| (sigma0(x[1]), p0);
    for (mesh, with_in_situ) in [
        (square(2, CellKind::Tri6, true), false),
        (square(2, CellKind::Tri6, true), true),
        (cube(1, CellKind::Tet10, true), true),
    ] {
        let lay = Layout::new(&mesh);
        let dim = lay.dim;
        let ids = mesh.cell_ids();
        let set = mesh.cell_set(&ids);
        let pdofs = ByNode(|node: usize, _c: usize| lay.p_dof(node));
        let fields = [
            Field::vector(dim, &Interleaved),
            Field::vertex_scalar(&pdofs),
        ];
        let strain = [
            [1e-4, 3e-5, -2e-5],
            [3e-5, -2e-4, 1e-5],
            [-2e-5, 1e-5, 5e-5],
        ];
        let grad_p = [2e4, -1e4, 3e3];
        let mut x = vec![0.0; lay.n];
        for (node, xy) in mesh.coords.iter().enumerate() {
            for i in 0..dim {
                x[node * dim + i] = (0..dim).map(|j| strain[i][j] * xy[j]).sum();
            }
            if lay.vmap[node] != usize::MAX {
                x[lay.p_dof(node)] = 1e6 + (0..dim).map(|j| grad_p[j] * xy[j]).sum::<f64>();
            }
        }
        let state = with_in_situ.then_some(in_situ);
        let s = cell_poroelastic_stress(&set, &fields, 0, 1, &x, material, state).unwrap();
        let q = cell_darcy_velocity(&set, &fields, 1, &x, material, GRAVITY, None).unwrap();
        for (k, &c) in ids.iter().enumerate() {
            let m = material(c);
            let (l, mu) = (m.drained().lambda(), m.drained().mu());
            let tr: f64 = (0..dim).map(|i| strain[i][i]).sum();
            let nv = mesh.kind.n_vertices();
            let centroid: Vec<f64> = (0..dim)
                .map(|j| {
                    mesh.cell(c)[..nv]
                        .iter()
                        .map(|&n| mesh.coords[n][j])
                        .sum::<f64>()
                        / nv as f64
                })
                .collect();
            let p_mean = 1e6 + (0..dim).map(|j| grad_p[j] * centroid[j]).sum::<f64>();
            assert!((s[k].pressure - p_mean).abs() < 1e-9 * 1e6);
            for i in 0..3 {
                for j in 0..3 {
                    let e = if i < dim && j < dim {
                        strain[i][j]
                    } else {
                        0.0
                    };
                    let mut eff = 2.0 * mu * e + if i == j { l * tr } else { 0.0 };
                    if with_in_situ {
                        eff += sigma0(centroid[1])[i][j] + if i == j { m.biot() * p0 } else { 0.0 };
                    }
                    let tot = eff - if i == j { m.biot() * p_mean } else { 0.0 };
                    assert!((s[k].effective[i][j] - eff).abs() < 1e-9 * 1e6, "{i}{j}");
                    assert!((s[k].total[i][j] - tot).abs() < 1e-9 * 1e6, "{i}{j}");
                }
            }
            // Velocity to rounding: the P1 gradient of p ~ 1e6 Pa varying by ~1e4 Pa over
            // a cell loses ~2 digits and then the quadrature sums (observed ~1e-12 of the
            // scale |k/mu| |grad p| ~ 1e-8 m/s): 1e-10 of the scale.
            let mob = m.mobility();
            for i in 0..dim {
                let v: f64 = -(0..dim)
                    .map(|j| mob[i][j] * (grad_p[j] - m.fluid_density() * GRAVITY[j]))
                    .sum::<f64>();
                assert!((q[k][i] - v).abs() < 1e-10 * 1e-8, "{} vs {v}", q[k][i]);
            }
        }
    }
}
