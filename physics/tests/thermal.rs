//! Heat transport and the thermal couplings: the coupled (u, p, T) Jacobian of every volume
//! term (SUPG included, at element Peclet numbers from about 1 to 100) is the derivative of the
//! residual on tri6 and tet10 at theta = 1 and 1/2, the convective boundary term's too, and
//! the post-processing gives the heat flux and thermal stress of a linear temperature.
#![allow(clippy::needless_range_loop)]

mod common;

use common::{boundary_facets, cube, hash01, square, vertex_numbering, Mesh};
use porofrac_physics::assembly::{
    assemble_boundary_jacobian, assemble_boundary_residual, assemble_jacobian, assemble_residual,
    BoundaryTerm, ByNode, DenseMatrix, FacetSet, Field, Interleaved, TimeLevel, TimeStep,
    VolumeTerm,
};
use porofrac_physics::fe::CellKind;
use porofrac_physics::materials::{
    isotropic_tensor, Biot, Elastic, FluidLaw, Permeability, Poroelastic, PoroelasticParameters,
    Table, Thermal, ThermalParameters,
};
use porofrac_physics::terms::{
    cell_heat_flux, cell_thermal_stress, BiotCoupling, Convection, Darcy, Elasticity,
    HeatAdvection, HeatConduction, HeatSource, HeatStorage, Storage, StrainRate, Supg,
    ThermalPressurization, ThermalStrain,
};

const GRAVITY: [f64; 3] = [0.0, -9.81, 0.0];
const T0: f64 = 293.15;

fn poro(cell: usize) -> Poroelastic {
    let permeability = if cell & 1 == 0 {
        Permeability::Isotropic(1e-13)
    } else {
        Permeability::Tensor([
            [3e-14, 1e-14, 5e-15],
            [1e-14, 2e-14, -4e-15],
            [5e-15, -4e-15, 1e-14],
        ])
    };
    Poroelastic::new(PoroelasticParameters {
        drained: Elastic::from_young_poisson(10e9, 0.25).unwrap(),
        biot: Biot::Coefficient(0.8),
        fluid_modulus: 2.2e9,
        porosity: 0.2,
        permeability,
        viscosity: 1e-3,
        solid_density: 2650.0,
        fluid_density: 1000.0,
    })
    .unwrap()
}

/// Two thermal materials alternating by cell, the second anisotropic.
fn thermal(cell: usize) -> Thermal {
    let conductivity = if cell & 1 == 0 {
        isotropic_tensor(2.5)
    } else {
        [[3.0, 0.4, 0.1], [0.4, 2.0, -0.2], [0.1, -0.2, 1.5]]
    };
    let p = ThermalParameters {
        conductivity,
        solid_specific_heat: 800.0,
        fluid_specific_heat: 4200.0,
        solid_expansion: 3e-5,
        fluid_expansion: 3e-4,
    };
    Thermal::new(p, &poro(cell)).unwrap()
}

/// u interleaved on all nodes, then p and T on the vertices.
struct Layout {
    dim: usize,
    nu: usize,
    nv: usize,
    vmap: Vec<usize>,
}

impl Layout {
    fn new(mesh: &Mesh) -> Layout {
        let dim = mesh.kind.dim();
        let (vmap, nv) = vertex_numbering(mesh);
        Layout {
            dim,
            nu: dim * mesh.coords.len(),
            nv,
            vmap,
        }
    }
    fn n(&self) -> usize {
        self.nu + 2 * self.nv
    }
    fn block(&self, i: usize) -> usize {
        if i < self.nu {
            0
        } else if i < self.nu + self.nv {
            1
        } else {
            2
        }
    }
}

/// Central differences of R against the assembled J, block by block (rows and columns u, p,
/// T): the largest |J - FD| of each block must be below `tol[row block]` times its largest
/// |J|.
///
/// Tolerances: the u and p rows are linear in the state, so their central differences have
/// rounding error only, ~ eps |R| / h <= 1e-10 relative (steps 1e-6 m, 1e2 Pa, 1e-2 K):
/// 1e-8. The T rows are bilinear in (grad p, grad T), and SUPG's weight beta(|a|) is
/// nonlinear in grad p: there the central difference has a truncation error of order
/// (h / scale)^2 = (1e2 Pa / 1e6 Pa)^2 = 1e-8 relative (measured: 2e-8 to 4e-8 on the (T, p)
/// block, 1e-12 on (T, T)): 1e-6 leaves a margin of 25, while a missing or wrong coupling is
/// an O(1) error.
///
/// With a fluid law (`fluid`: mu_w(T), rho_w(T)) the p rows depend on T through
/// mu_ref / mu_w(T), which is not polynomial: the truncation error is of order
/// (h / (mu / mu'))^2 = (1e-2 K / 40 K)^2 ~ 1e-7 relative, so the p rows get 1e-6 too.
fn check_thm_jacobian(mesh: &Mesh, theta: f64, fluid: Option<&FluidLaw>) {
    let lay = Layout::new(mesh);
    let (dim, n) = (lay.dim, lay.n());
    let ids = mesh.cell_ids();
    let set = mesh.cell_set(&ids);
    let pdofs = ByNode(|node: usize, _c: usize| lay.nu + lay.vmap[node]);
    let tdofs = ByNode(|node: usize, _c: usize| lay.nu + lay.nv + lay.vmap[node]);
    let fields = [
        Field::vector(dim, &Interleaved),
        Field::vertex_scalar(&pdofs),
        Field::vertex_scalar(&tdofs),
    ];
    let source = |_c: usize, x: &[f64; 3]| 5e3 * (1.0 + x[0] - 0.5 * x[1]);
    let elastic = Elasticity::new(|c| poro(c).drained());
    let coupling = BiotCoupling::new(poro);
    let storage = Storage::new(poro);
    let strain_rate = StrainRate::new(poro);
    let heat_storage = HeatStorage::new(thermal);
    let conduction = HeatConduction::new(thermal);
    let size = |c: usize| 0.3 + 0.1 * (c % 3) as f64;
    // The terms the fluid law changes, without and with it.
    let (darcy, advection, supg) = (
        Darcy::new(poro, GRAVITY),
        HeatAdvection::new(thermal, GRAVITY),
        Supg::new(thermal, size, source, GRAVITY),
    );
    let law = |_c: usize, t: f64| fluid.expect("with a fluid law").at(t);
    let (darcy_t, advection_t, supg_t) = (
        Darcy::new(poro, GRAVITY).with_fluid(2, law),
        HeatAdvection::new(thermal, GRAVITY).with_fluid(law),
        Supg::new(thermal, size, source, GRAVITY).with_fluid(law),
    );
    let (darcy, advection, supg): (&dyn VolumeTerm, &dyn VolumeTerm, &dyn VolumeTerm) = match fluid
    {
        None => (&darcy, &advection, &supg),
        Some(_) => (&darcy_t, &advection_t, &supg_t),
    };
    let heat_source = HeatSource::new(source);
    let thermal_strain = ThermalStrain::new(thermal, T0);
    let pressurization = ThermalPressurization::new(thermal);
    let terms: [&dyn VolumeTerm; 12] = [
        &elastic,
        &coupling,
        &storage,
        &strain_rate,
        darcy,
        &heat_storage,
        &conduction,
        advection,
        supg,
        &heat_source,
        &thermal_strain,
        &pressurization,
    ];
    // u ~ 1e-3 m, p ~ 1e6 Pa (Darcy flux ~ 1e-4 m/s, element Peclet ~ 1 to 100), T ~ T0 + 10 K.
    let state = |i: usize, salt: usize| match lay.block(i) {
        0 => 1e-3 * hash01(i + salt),
        1 => 1e6 * hash01(i + salt),
        _ => T0 + 10.0 * hash01(i + salt),
    };
    let x: Vec<f64> = (0..n).map(|i| state(i, 0)).collect();
    let x_n: Vec<f64> = (0..n).map(|i| state(i, 7919)).collect();
    let time = TimeLevel::new(&x_n, TimeStep::new(0.37, theta).unwrap());
    let residual = |s: &Vec<f64>| {
        let mut r = vec![0.0; n];
        assemble_residual(&set, &fields, s, Some(time), &terms, &mut r).unwrap();
        r
    };
    let mut j = DenseMatrix::zeros(n, n);
    assemble_jacobian(&set, &fields, &x, Some(time), &terms, &mut j).unwrap();
    let mut stats = [[(0.0f64, 0.0f64); 3]; 3];
    for col in 0..n {
        let h = [1e-6, 1e2, 1e-2][lay.block(col)];
        let (mut xp, mut xm) = (x.clone(), x.clone());
        xp[col] += h;
        xm[col] -= h;
        let (rp, rm) = (residual(&xp), residual(&xm));
        for row in 0..n {
            let fd = (rp[row] - rm[row]) / (2.0 * h);
            let s = &mut stats[lay.block(row)][lay.block(col)];
            s.0 = s.0.max((fd - j.get(row, col)).abs());
            s.1 = s.1.max(j.get(row, col).abs());
        }
    }
    let names = ["u", "p", "T"];
    let tol = [1e-8, if fluid.is_some() { 1e-6 } else { 1e-8 }, 1e-6];
    for a in 0..3 {
        for b in 0..3 {
            let (err, big) = stats[a][b];
            eprintln!(
                "{:?} theta {theta}: block ({}, {}) max |J| = {big:.3e}, max |J - FD| / max |J| = {:.2e}",
                mesh.kind,
                names[a],
                names[b],
                err / big.max(f64::MIN_POSITIVE)
            );
            // (u, u), (u, p), (u, T), (p, *), (T, p), (T, T) couple; (T, u) does not.
            if (a, b) == (2, 0) {
                assert_eq!(big, 0.0, "the energy balance does not depend on u");
                continue;
            }
            assert!(big > 0.0, "block ({a}, {b}) is empty");
            assert!(err <= tol[a] * big, "block ({a}, {b}): {err:e} vs {big:e}");
        }
    }
}

#[test]
fn thm_jacobian_matches_finite_differences_tri6() {
    let mesh = square(2, CellKind::Tri6, true);
    for theta in [1.0, 0.5] {
        check_thm_jacobian(&mesh, theta, None);
    }
}

/// Water-like tables over the test's temperatures (T0 to T0 + 10 K, inside one segment of
/// each: no kink under the finite differences): the viscosity falls 2.5 times over 40 K and
/// the density by 12 kg/m^3.
fn water() -> FluidLaw {
    let mu = Table::new("viscosity", vec![(280.0, 1.5e-3), (320.0, 0.6e-3)]).unwrap();
    let rho = Table::new("density", vec![(280.0, 1002.0), (320.0, 990.0)]).unwrap();
    FluidLaw::new(1e-3, 1000.0, Some(mu), Some(rho))
}

#[test]
fn thm_jacobian_with_fluid_tables_matches_finite_differences() {
    let law = water();
    for theta in [1.0, 0.5] {
        check_thm_jacobian(&square(2, CellKind::Tri6, true), theta, Some(&law));
        check_thm_jacobian(&cube(1, CellKind::Tet10, true), theta, Some(&law));
    }
}

#[test]
fn thm_jacobian_matches_finite_differences_tet10() {
    let mesh = cube(1, CellKind::Tet10, true);
    for theta in [1.0, 0.5] {
        check_thm_jacobian(&mesh, theta, None);
    }
}

#[test]
fn convection_jacobian_and_post_processing() {
    let mesh = square(3, CellKind::Tri6, true);
    let lay = Layout::new(&mesh);
    let (dim, n) = (lay.dim, lay.n());
    let pdofs = ByNode(|node: usize, _c: usize| lay.nu + lay.vmap[node]);
    let tdofs = ByNode(|node: usize, _c: usize| lay.nu + lay.nv + lay.vmap[node]);
    let fields = [
        Field::vector(dim, &Interleaved),
        Field::vertex_scalar(&pdofs),
        Field::vertex_scalar(&tdofs),
    ];
    // T = T0 + 30 x - 20 y on the vertices (linear: exact in P1).
    let mut x = vec![0.0; n];
    for (node, c) in mesh.coords.iter().enumerate() {
        if lay.vmap[node] != usize::MAX {
            x[lay.nu + lay.nv + lay.vmap[node]] = T0 + 30.0 * c[0] - 20.0 * c[1];
        }
    }
    // Convection on the boundary of the unit square: the total h (T - T_inf) over the
    // perimeter is h int (T0 + 30 x - 20 y - T_inf) = h (4 (T0 - T_inf) + 30 * 2 - 20 * 2)
    // (x integrates to 2 over the perimeter, y too): exact for the linear T up to rounding.
    let facets = boundary_facets(&mesh);
    let fids = facets.ids();
    let fset = FacetSet {
        coords: &mesh.coords,
        topology: &facets,
        facets: &fids,
    };
    let (h, t_inf) = (15.0, 280.0);
    let conv = Convection::new(h, t_inf);
    let terms: [&dyn BoundaryTerm; 1] = [&conv];
    let mut r = vec![0.0; n];
    assemble_boundary_residual(&fset, &fields, &x, &terms, &mut r).unwrap();
    let total: f64 = r.iter().sum();
    let expect = h * (4.0 * (T0 - t_inf) + 60.0 - 40.0);
    assert!(
        (total - expect).abs() < 1e-9 * expect,
        "{total} vs {expect}"
    );
    // Its Jacobian is the derivative (linear: exact differences up to rounding).
    let mut j = DenseMatrix::zeros(n, n);
    assemble_boundary_jacobian(&fset, &fields, &x, &terms, &mut j).unwrap();
    let col = lay.nu + lay.nv + lay.vmap[0];
    let mut xp = x.clone();
    xp[col] += 1.0;
    let mut rp = vec![0.0; n];
    assemble_boundary_residual(&fset, &fields, &xp, &terms, &mut rp).unwrap();
    for row in 0..n {
        assert!((rp[row] - r[row] - j.get(row, col)).abs() < 1e-9 * h);
    }
    // Post-processing: heat flux -lambda grad T and thermal stress -K alpha_s (T - T0).
    let ids = mesh.cell_ids();
    let set = mesh.cell_set(&ids);
    let q = cell_heat_flux(&set, &fields, 2, &x, thermal).unwrap();
    let s = cell_thermal_stress(&set, &fields, 2, &x, thermal, T0).unwrap();
    for (k, &c) in ids.iter().enumerate() {
        let l = *thermal(c).conductivity();
        let g = [30.0, -20.0];
        for d in 0..2 {
            let e = -(l[d][0] * g[0] + l[d][1] * g[1]);
            assert!((q[k][d] - e).abs() < 1e-9 * 100.0, "cell {c}: {:?}", q[k]);
        }
        // The cell mean of T is T at the centroid (P1).
        let v = mesh.cell(c);
        let centroid: Vec<f64> = (0..2)
            .map(|d| (0..3).map(|a| mesh.coords[v[a]][d]).sum::<f64>() / 3.0)
            .collect();
        let tm = 30.0 * centroid[0] - 20.0 * centroid[1];
        let e = -thermal(c).stress_coefficient() * tm;
        assert!(
            (s[k] - e).abs() < 1e-9 * e.abs().max(1.0),
            "cell {c}: {} vs {e}",
            s[k]
        );
    }
}
