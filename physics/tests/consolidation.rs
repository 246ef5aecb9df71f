//! One-dimensional consolidation of a confined column (Terzaghi; VERIFICATION.md) with the
//! Taylor-Hood u-p terms on a strip of tri6 cells: undrained and drained limits and the
//! series solution, backward Euler and Crank-Nicolson. The linear systems are solved by a
//! dense LU inside the test.
#![allow(clippy::needless_range_loop)]

mod common;

use common::{boundary_facets, rectangle, vertex_numbering, Facets, Lu, Mesh};
use porofrac_physics::assembly::{
    assemble_boundary_residual, assemble_jacobian, assemble_residual, ByNode, DenseMatrix,
    FacetSet, Field, Interleaved, TimeLevel, TimeStep, VolumeTerm,
};
use porofrac_physics::fe::CellKind;
use porofrac_physics::materials::{
    Biot, Elastic, Permeability, Poroelastic, PoroelasticParameters,
};
use porofrac_physics::terms::{
    BiotCoupling, Darcy, Elasticity, FluidSource, Storage, StrainRate, Traction,
};
use std::f64::consts::PI;

/// Column height (m) and top load (Pa, compressive).
const H: f64 = 10.0;
const SIGMA0: f64 = 1e6;

fn soil() -> Poroelastic {
    Poroelastic::new(PoroelasticParameters {
        drained: Elastic::from_young_poisson(1e8, 0.25).unwrap(),
        biot: Biot::Coefficient(1.0),
        fluid_modulus: 2.2e9,
        porosity: 0.3,
        permeability: Permeability::Isotropic(1e-14),
        viscosity: 1e-3,
        solid_density: 2650.0,
        fluid_density: 1000.0,
    })
    .unwrap()
}

/// p0 = b M sigma0 / (K + 4G/3 + b^2 M) from the formula of VERIFICATION.md, computed here
/// from the moduli independently of [`Poroelastic::loading_efficiency_1d`].
fn p0(m: &Poroelastic) -> f64 {
    let (k, g) = (m.drained().bulk_modulus(), m.drained().mu());
    let inv_m = (m.biot() - m.porosity()) / m.grain_modulus() + m.porosity() / m.fluid_modulus();
    let mm = 1.0 / inv_m;
    m.biot() * mm * SIGMA0 / (k + 4.0 * g / 3.0 + m.biot().powi(2) * mm)
}

/// Terzaghi's series at depth z below the drained top and T_v = c_v t / H^2.
fn series_pressure(p0: f64, z: f64, tv: f64) -> f64 {
    (0..4000)
        .map(|m| {
            let k = (2 * m + 1) as f64;
            4.0 * p0 / PI / k * (k * PI * z / (2.0 * H)).sin() * (-k * k * PI * PI * tv / 4.0).exp()
        })
        .sum()
}

/// s(t) = s_inf - (s_inf - s_0) sum 8/((2m+1)^2 pi^2) exp(-(2m+1)^2 pi^2 T_v / 4).
fn series_settlement(m: &Poroelastic, tv: f64) -> f64 {
    let (s0, sinf) = settlement_limits(m);
    let sum: f64 = (0..4000)
        .map(|i| {
            let k = (2 * i + 1) as f64;
            8.0 / (k * k * PI * PI) * (-k * k * PI * PI * tv / 4.0).exp()
        })
        .sum();
    sinf - (sinf - s0) * sum
}

/// (s_0, s_inf) = sigma0 H / (K_u + 4G/3), sigma0 H / (K + 4G/3).
fn settlement_limits(m: &Poroelastic) -> (f64, f64) {
    let g = m.drained().mu();
    let ku = m.drained().bulk_modulus() + m.biot().powi(2) / m.inverse_biot_modulus();
    (
        SIGMA0 * H / (ku + 4.0 * g / 3.0),
        SIGMA0 * H / (m.drained().bulk_modulus() + 4.0 * g / 3.0),
    )
}

/// A strip of `ny` square tri6 cells of width H / ny: u_x = 0 on the sides, u = 0 at the
/// base, the load -sigma0 on the top, p = 0 on the top if `drained_top`.
struct Column {
    mesh: Mesh,
    vmap: Vec<usize>,
    nu: usize,
    n: usize,
    top: Facets,
    fixed: Vec<bool>,
    mat: Poroelastic,
    /// All vertices by depth z = H - y: (z, node).
    profile: Vec<(f64, usize)>,
    top_vertices: Vec<usize>,
}

impl Column {
    fn new(ny: usize, drained_top: bool) -> Column {
        let mesh = rectangle(1, ny, H / ny as f64, H, CellKind::Tri6);
        let (vmap, nv) = vertex_numbering(&mesh);
        let nu = 2 * mesh.coords.len();
        let n = nu + nv;
        let width = H / ny as f64;
        let all = boundary_facets(&mesh);
        let nf = all.kind.n_nodes();
        let mut top = Facets {
            kind: all.kind,
            nodes: Vec::new(),
            inside: Vec::new(),
        };
        for f in 0..all.inside.len() {
            let nodes = &all.nodes[f * nf..(f + 1) * nf];
            if nodes.iter().all(|&v| (mesh.coords[v][1] - H).abs() < 1e-12) {
                top.nodes.extend_from_slice(nodes);
                top.inside.push(all.inside[f]);
            }
        }
        assert_eq!(top.inside.len(), 1);
        let mut fixed = vec![false; n];
        let mut profile = Vec::new();
        let mut top_vertices = Vec::new();
        for (node, x) in mesh.coords.iter().enumerate() {
            let side = x[0].abs() < 1e-12 || (x[0] - width).abs() < 1e-12;
            let base = x[1].abs() < 1e-12;
            let at_top = (x[1] - H).abs() < 1e-12;
            fixed[2 * node] = side || base;
            fixed[2 * node + 1] = base;
            if vmap[node] != usize::MAX {
                fixed[nu + vmap[node]] = drained_top && at_top;
                profile.push((H - x[1], node));
                if at_top {
                    top_vertices.push(node);
                }
            }
        }
        profile.sort_by(|a, b| a.0.partial_cmp(&b.0).unwrap());
        Column {
            mesh,
            vmap,
            nu,
            n,
            top,
            fixed,
            mat: soil(),
            profile,
            top_vertices,
        }
    }

    fn p_dof(&self, node: usize) -> usize {
        self.nu + self.vmap[node]
    }

    /// With the fields, the cells and the terms, run `f`.
    fn with_terms<T>(
        &self,
        f: impl FnOnce(&[Field<'_>], &porofrac_physics::assembly::CellSet<'_>, &[&dyn VolumeTerm]) -> T,
    ) -> T {
        let mat = self.mat;
        let material = move |_c: usize| mat;
        let pdofs = ByNode(|node: usize, _c: usize| self.p_dof(node));
        let fields = [Field::vector(2, &Interleaved), Field::vertex_scalar(&pdofs)];
        let ids = self.mesh.cell_ids();
        let set = self.mesh.cell_set(&ids);
        let elastic = Elasticity::new(move |_c| mat.drained());
        let coupling = BiotCoupling::new(material);
        let storage = Storage::new(material);
        let strain_rate = StrainRate::new(material);
        let darcy = Darcy::new(material, [0.0; 3]);
        let source = FluidSource::new(|_c, _x: &[f64; 3]| 0.0);
        let terms: [&dyn VolumeTerm; 6] =
            [&elastic, &coupling, &storage, &strain_rate, &darcy, &source];
        f(&fields, &set, &terms)
    }

    /// The Jacobian for `step` with the constrained rows and columns replaced by the
    /// identity, factored.
    fn factor(&self, step: TimeStep) -> Lu {
        let zero = vec![0.0; self.n];
        let mut j = DenseMatrix::zeros(self.n, self.n);
        self.with_terms(|fields, set, terms| {
            let time = TimeLevel::new(&zero, step);
            assemble_jacobian(set, fields, &zero, Some(time), terms, &mut j).unwrap();
        });
        for i in 0..self.n {
            if self.fixed[i] {
                for k in 0..self.n {
                    j.data[i * self.n + k] = 0.0;
                    j.data[k * self.n + i] = 0.0;
                }
                j.data[i * self.n + i] = 1.0;
            }
        }
        Lu::new(j.data, self.n)
    }

    /// One Newton step (exact: the problem is linear) from the guess x_n: the state at
    /// t_{n+1}.
    fn step(&self, x_n: &[f64], step: TimeStep, lu: &Lu) -> Vec<f64> {
        let prev = x_n.to_vec();
        let mut r = vec![0.0; self.n];
        self.with_terms(|fields, set, terms| {
            let time = TimeLevel::new(&prev, step);
            assemble_residual(set, fields, &prev, Some(time), terms, &mut r).unwrap();
            let ids = self.top.ids();
            let fset = FacetSet {
                coords: &self.mesh.coords,
                topology: &self.top,
                facets: &ids,
            };
            let load = Traction::new(|_f, _x: &[f64; 3]| [0.0, -SIGMA0, 0.0]);
            assemble_boundary_residual(&fset, fields, &prev, &[&load], &mut r).unwrap();
        });
        let rhs: Vec<f64> = (0..self.n)
            .map(|i| if self.fixed[i] { 0.0 } else { -r[i] })
            .collect();
        let dx = lu.solve(&rhs);
        prev.iter().zip(&dx).map(|(a, b)| a + b).collect()
    }

    /// (depth, p) at all vertices, top to base.
    fn pressures(&self, x: &[f64]) -> Vec<(f64, f64)> {
        self.profile
            .iter()
            .map(|&(z, node)| (z, x[self.p_dof(node)]))
            .collect()
    }

    /// Largest difference between the two sides of the strip at equal depth (the 1D
    /// solution has none; the diagonals of the triangulation break the symmetry at the
    /// level of the discretisation error), relative to `scale`.
    fn asymmetry(&self, x: &[f64], scale: f64) -> f64 {
        let p = self.pressures(x);
        p.windows(2)
            .filter(|w| (w[0].0 - w[1].0).abs() < 1e-12)
            .fold(0.0f64, |m, w| m.max((w[0].1 - w[1].1).abs() / scale))
    }

    /// True if p does not decrease with depth: every vertex is at least as high as every
    /// shallower one, to `tol` (Pa).
    fn monotone(&self, x: &[f64], tol: f64) -> bool {
        let p = self.pressures(x);
        let mut shallower_max = f64::MIN;
        let mut i = 0;
        while i < p.len() {
            let mut j = i;
            while j < p.len() && (p[j].0 - p[i].0).abs() < 1e-12 {
                j += 1;
            }
            let level = &p[i..j];
            if level.iter().any(|v| v.1 < shallower_max - tol) {
                return false;
            }
            shallower_max = level.iter().fold(shallower_max, |m, v| m.max(v.1));
            i = j;
        }
        true
    }

    /// Settlement -u_y at the top (m), mean over the top vertices.
    fn settlement(&self, x: &[f64]) -> f64 {
        let s: f64 = self.top_vertices.iter().map(|&v| -x[2 * v + 1]).sum();
        s / self.top_vertices.len() as f64
    }

    /// dt (s) for a step of `dtv` in T_v = c_v t / H^2.
    fn dt(&self, dtv: f64) -> f64 {
        dtv * H * H / self.mat.consolidation_coefficient()
    }
}

#[test]
fn undrained_limit_gives_the_terzaghi_initial_pressure() {
    let col = Column::new(20, false);
    eprint!("{}", col.mat.describe());
    let p0 = p0(&col.mat);
    assert!((p0 / SIGMA0 - col.mat.loading_efficiency_1d()).abs() < 1e-14);
    // Loading step with c_v dt / H^2 = 1e-10 and no drainage yet (t = 0+).
    let step = TimeStep::backward_euler(col.dt(1e-10)).unwrap();
    let x = col.step(&vec![0.0; col.n], step, &col.factor(step));
    let p = col.pressures(&x);
    let worst = p
        .iter()
        .fold(0.0f64, |m, &(_, v)| m.max((v - p0).abs() / p0));
    let spread = p.iter().map(|v| v.1).fold(f64::MIN, f64::max)
        - p.iter().map(|v| v.1).fold(f64::MAX, f64::min);
    let (s0, _) = settlement_limits(&col.mat);
    let s_err = (col.settlement(&x) - s0).abs() / s0;
    eprintln!(
        "undrained: p0 = {p0:.6e} Pa, max |p - p0| / p0 = {worst:.2e}, spread / p0 = {:.2e}, \
         settlement {:.6e} m vs s_0 = {s0:.6e} m (rel {s_err:.1e})",
        spread / p0,
        col.settlement(&x)
    );
    assert!(worst < 1e-6, "max |p - p0| / p0 = {worst:e}");
    assert!(spread < 1e-6 * p0, "oscillation {spread:e} Pa");
    assert!(col.asymmetry(&x, p0) < 1e-9);
    assert!(s_err < 1e-6, "settlement error {s_err:e}");
}

#[test]
fn drained_top_at_tiny_dt_is_p0_below_an_unresolved_boundary_layer() {
    // With the top drained in the very first step and c_v dt << h^2, the layer where p
    // drops from p0 to 0 (width sqrt(c_v dt)) is far thinner than a cell. Darcy flow is
    // then negligible and the mass balance is a consistent (L2-type) projection of the
    // undrained state with p = 0 imposed on the top vertices, which overshoots next to the
    // top and decays with depth (in 1D by -(2 - sqrt 3) per vertex). Taylor-Hood is
    // inf-sup stable (no undrained locking) but not monotone in this limit (Rodrigo et al.
    // 2016): below the layer p = p0 to 1e-6, near the top it is not (the next test gives
    // the step from which the first step is monotone).
    let ny = 30;
    let col = Column::new(ny, true);
    let p0 = p0(&col.mat);
    let step = TimeStep::backward_euler(col.dt(1e-12)).unwrap();
    let x = col.step(&vec![0.0; col.n], step, &col.factor(step));
    let h = H / ny as f64;
    let (mut worst_deep, mut overshoot) = (0.0f64, 0.0f64);
    for &(z, p) in &col.pressures(&x) {
        overshoot = overshoot.max(p / p0 - 1.0);
        if z >= 12.0 * h - 1e-9 {
            worst_deep = worst_deep.max((p - p0).abs() / p0);
        }
    }
    eprintln!(
        "drained top, c_v dt / h^2 = {:.1e}: max |p - p0| / p0 at depth >= 12 h: \
         {worst_deep:.1e}; largest overshoot near the top max(p)/p0 - 1 = {overshoot:.3}",
        1e-12 * (ny * ny) as f64
    );
    assert!(worst_deep < 1e-6, "{worst_deep:e}");
    assert!(!col.monotone(&x, 1e-9 * p0));
}

#[test]
fn first_step_is_monotone_once_the_layer_is_resolved() {
    // Scan c_v dt / h^2 (h: the cell height; square cells split in two tri6): the first
    // (loading) step with a drained top is monotone in depth with no value above p0 from
    // 0.6 on, and overshoots below 0.5.
    let ny = 20;
    let col = Column::new(ny, true);
    let p0 = p0(&col.mat);
    let mut report = Vec::new();
    for ratio in [0.01, 0.1, 0.3, 0.4, 0.5, 0.6, 1.0, 3.0, 30.0] {
        let step = TimeStep::backward_euler(col.dt(ratio / (ny * ny) as f64)).unwrap();
        let x = col.step(&vec![0.0; col.n], step, &col.factor(step));
        let p = col.pressures(&x);
        let overshoot = p.iter().fold(0.0f64, |m, v| m.max(v.1 / p0 - 1.0));
        let monotone = col.monotone(&x, 1e-12 * p0);
        report.push((ratio, overshoot, monotone));
        eprintln!("first step c_v dt / h^2 = {ratio}: max(p)/p0 - 1 = {overshoot:.2e}, monotone {monotone}");
    }
    for &(ratio, overshoot, monotone) in &report {
        if ratio >= 0.6 {
            assert!(monotone && overshoot <= 1e-12, "ratio {ratio}: {overshoot}");
        } else if ratio < 0.5 {
            assert!(!monotone, "ratio {ratio}");
        }
    }
}

#[test]
fn drained_limit_p_vanishes_and_settlement_is_sigma0_h_over_constrained_modulus() {
    let col = Column::new(20, true);
    let p0 = p0(&col.mat);
    let (_, s_inf) = settlement_limits(&col.mat);
    // One backward-Euler step with c_v dt / H^2 = 1e8.
    let step = TimeStep::backward_euler(col.dt(1e8)).unwrap();
    let x = col.step(&vec![0.0; col.n], step, &col.factor(step));
    let pmax = col
        .pressures(&x)
        .iter()
        .fold(0.0f64, |m, v| m.max(v.1.abs()));
    let s_err = (col.settlement(&x) - s_inf).abs() / s_inf;
    eprintln!(
        "drained, one step T_v = 1e8: max |p| / p0 = {:.1e}, settlement rel error {s_err:.1e}",
        pmax / p0
    );
    assert!(pmax < 1e-6 * p0 && s_err < 1e-6);

    // Many steps: 40 steps growing geometrically from T_v = 1e-3 to T_v = 10.
    let mut x = vec![0.0; col.n];
    let (mut t, mut dtv) = (0.0f64, 1e-3f64);
    let mut steps = 0;
    while t < 10.0 - 1e-12 {
        let d = dtv.min(10.0 - t);
        let s = TimeStep::backward_euler(col.dt(d)).unwrap();
        x = col.step(&x, s, &col.factor(s));
        t += d;
        dtv *= 1.3;
        steps += 1;
    }
    let pmax = col
        .pressures(&x)
        .iter()
        .fold(0.0f64, |m, v| m.max(v.1.abs()));
    let s_err = (col.settlement(&x) - s_inf).abs() / s_inf;
    eprintln!("drained, {steps} steps to T_v = 10: max |p| / p0 = {:.1e}, settlement rel error {s_err:.1e}", pmax / p0);
    assert!(pmax < 1e-3 * p0 && s_err < 1e-3);
}

/// March to the listed T_v with steps of `dtv` and weight `theta`; at each, the largest
/// |p - series| / p0 over the vertices and the settlement error relative to s_inf - s_0;
/// also the largest |p| / p0 seen at any step.
fn terzaghi(ny: usize, dtv: f64, theta: f64, times: &[f64]) -> (Vec<(f64, f64, f64)>, f64) {
    let col = Column::new(ny, true);
    let p0 = p0(&col.mat);
    let (s0, s_inf) = settlement_limits(&col.mat);
    let step = TimeStep::new(col.dt(dtv), theta).unwrap();
    let lu = col.factor(step);
    let mut x = vec![0.0; col.n];
    let mut out = Vec::new();
    let mut pmax = 0.0f64;
    let mut k = 0usize;
    for &tv in times {
        while ((k as f64) * dtv) < tv - 1e-9 * dtv {
            x = col.step(&x, step, &lu);
            k += 1;
            pmax = pmax.max(
                col.pressures(&x)
                    .iter()
                    .fold(0.0f64, |m, v| m.max(v.1.abs()))
                    / p0,
            );
        }
        let t = k as f64 * dtv;
        let perr = col.pressures(&x).iter().fold(0.0f64, |m, &(z, p)| {
            m.max((p - series_pressure(p0, z, t)).abs() / p0)
        });
        let serr = (col.settlement(&x) - series_settlement(&col.mat, t)).abs() / (s_inf - s0);
        let asym = col.asymmetry(&x, p0);
        eprintln!("  T_v = {t:.3}: left/right difference {asym:.1e} p0");
        out.push((t, perr, serr));
    }
    (out, pmax)
}

#[test]
fn terzaghi_matches_the_series_backward_euler_and_crank_nicolson() {
    // 40 cells over H, steps of T_v = 1e-3 (c_v dt / h^2 = 1.6) to T_v = 0.1.
    let times = [0.01, 0.1];
    for theta in [1.0, 0.5] {
        let (res, pmax) = terzaghi(40, 1e-3, theta, &times);
        for &(t, perr, serr) in &res {
            eprintln!(
                "Terzaghi theta {theta}: T_v = {t:.3}: max |p - p_series| / p0 = {perr:.2e}, \
                 settlement error / (s_inf - s_0) = {serr:.2e}"
            );
        }
        eprintln!("Terzaghi theta {theta}: max |p| / p0 over all steps = {pmax:.6}");
        let (_, perr, serr) = res[1];
        assert!(
            perr < 0.02,
            "theta {theta}: pressure error {perr} at T_v = 0.1"
        );
        assert!(
            serr < 0.02,
            "theta {theta}: settlement error {serr} at T_v = 0.1"
        );
        // Stable: bounded by the undrained value (no growth, no overshoot beyond 1 %).
        assert!(pmax < 1.01, "theta {theta}: max |p| / p0 = {pmax}");
    }
    // Large steps (c_v dt / h^2 = 80): Crank-Nicolson is not L-stable, so the stiff modes
    // of the step load alternate in sign from step to step, but they do not grow.
    for theta in [1.0, 0.5] {
        let (res, pmax) = terzaghi(40, 0.05, theta, &[0.1, 0.5, 1.0]);
        for &(t, perr, serr) in &res {
            eprintln!(
                "Terzaghi theta {theta}, dT_v = 0.05: T_v = {t:.2}: max |p - p_series| / p0 = \
                 {perr:.2e}, settlement error / (s_inf - s_0) = {serr:.2e}"
            );
        }
        eprintln!("Terzaghi theta {theta}, dT_v = 0.05: max |p| / p0 over all steps = {pmax:.6}");
        assert!(pmax < 1.01, "theta {theta}: max |p| / p0 = {pmax}");
    }
}
