//! Volume terms and the cell loops for residual vectors and Jacobian matrices.

use super::driver::{element_loop, Plan};
use super::eval::CellEval;
use super::{
    AssemblyError, CellSet, DofValues, Field, MatrixSink, TimeLevel, TimeStep, VectorSink,
};
use crate::fe::{CellKind, MAX_NODES};
use crate::kernels::{Tangent, Tensor, Vector};

/// A field's value and gradient at a quadrature point.
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub struct FieldPoint {
    /// Number of components.
    pub ncomp: usize,
    /// Value `u[c]` (components `0..ncomp`).
    pub value: Vector,
    /// Gradient `grad[c][d] = du_c/dx_d` (1/m times the field's unit).
    pub grad: Tensor,
}

/// Everything a volume kernel sees at one quadrature point.
#[derive(Copy, Clone, Debug)]
pub struct Point<'a> {
    /// Spatial dimension (2 or 3).
    pub dim: usize,
    /// Coordinates (m).
    pub x: [f64; 3],
    /// All fields, in the order given to the assembly call.
    pub fields: &'a [FieldPoint],
    /// The same fields in the state at t_n of a transient assembly (see [`TimeLevel`]);
    /// empty in a stationary one.
    pub previous: &'a [FieldPoint],
    /// dt and theta of a transient assembly; `None` in a stationary one.
    pub step: Option<TimeStep>,
}

/// Pointwise residual of the test field: terms add to `f0[c]` and `f1[c][d]`.
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub struct PointResidual {
    /// Coefficient of the test function value.
    pub f0: Vector,
    /// Coefficient of the test function gradient.
    pub f1: Tensor,
}

/// Pointwise Jacobian block (test field, trial field): terms add to it.
/// `g0[c][e]`, `g1[c][e][f]`, `g2[c][e][d]`, `g3[c][e][d][f]` with c, e the test and
/// trial components and d, f the test and trial derivative directions.
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub struct PointJacobian {
    /// `d f0[c] / d u[e]`.
    pub g0: Tensor,
    /// `d f0[c] / d grad u[e][f]`.
    pub g1: [[[f64; 3]; 3]; 3],
    /// `d f1[c][d] / d u[e]`.
    pub g2: [[[f64; 3]; 3]; 3],
    /// `d f1[c][d] / d grad u[e][f]`.
    pub g3: Tangent,
}

/// Which of g0..g3 a term fills for a trial field.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub struct Couplings {
    /// Uses g0.
    pub g0: bool,
    /// Uses g1.
    pub g1: bool,
    /// Uses g2.
    pub g2: bool,
    /// Uses g3.
    pub g3: bool,
}

impl Couplings {
    /// No dependence on the trial field.
    pub const NONE: Couplings = Couplings {
        g0: false,
        g1: false,
        g2: false,
        g3: false,
    };
    /// Only g3 (e.g. elasticity).
    pub const G3: Couplings = Couplings {
        g3: true,
        ..Couplings::NONE
    };
    /// Only g0 (e.g. storage / mass terms).
    pub const G0: Couplings = Couplings {
        g0: true,
        ..Couplings::NONE
    };
    /// True if any block is used.
    pub fn any(self) -> bool {
        self.g0 || self.g1 || self.g2 || self.g3
    }
    /// Union.
    pub fn or(self, o: Couplings) -> Couplings {
        Couplings {
            g0: self.g0 || o.g0,
            g1: self.g1 || o.g1,
            g2: self.g2 || o.g2,
            g3: self.g3 || o.g3,
        }
    }
}

/// A volume PDE term contributing to the equation of one test field: it binds pointwise
/// kernels to materials and loads. Several terms of one assembly call share the cell
/// loop; their contributions add.
pub trait VolumeTerm {
    /// Index (into the fields of the assembly call) of the test field. Default 0.
    fn test_field(&self) -> usize {
        0
    }
    /// Quadrature degree wanted on cells of `kind`; a call uses the largest over its
    /// terms.
    fn quadrature_degree(&self, kind: CellKind) -> usize;
    /// Add this term's f0 / f1 at point `p` of `cell`.
    fn residual(&self, cell: usize, p: &Point<'_>, r: &mut PointResidual);
    /// Which Jacobian kernels depend on trial field `trial`. Default none.
    fn couplings(&self, trial: usize) -> Couplings {
        let _ = trial;
        Couplings::NONE
    }
    /// Add this term's g0..g3 for trial field `trial` at point `p` of `cell`.
    fn jacobian(&self, cell: usize, trial: usize, p: &Point<'_>, j: &mut PointJacobian) {
        let _ = (cell, trial, p, j);
    }
    /// True if the term is a rate that needs the state at t_n and dt ([`Point::previous`]
    /// and [`Point::step`]); assembling it without a [`TimeLevel`] is a set-up error.
    /// Default false.
    fn needs_time_level(&self) -> bool {
        false
    }
}

/// `Err(Setup)` if a term needs a time level and none was given.
fn check_time_level<E>(
    terms: &[&dyn VolumeTerm],
    time: Option<TimeLevel<'_>>,
) -> Result<(), AssemblyError<E>> {
    if time.is_some() {
        return Ok(());
    }
    match terms.iter().position(|t| t.needs_time_level()) {
        Some(k) => Err(AssemblyError::Setup(format!(
            "volume term {k} is a rate term that needs the previous state, dt and theta \
             (a TimeLevel), but the assembly is stationary"
        ))),
        None => Ok(()),
    }
}

/// Add the residual of `terms` over the cells of `set` into `sink`, evaluating `fields`
/// at `state` (t_{n+1} in a transient problem). `time` is the previous state, dt and theta
/// of a transient assembly, `None` for a stationary one. Each cell adds one block per test
/// field, with that field's DOFs.
pub fn assemble_residual<V, S>(
    set: &CellSet<'_>,
    fields: &[Field<'_>],
    state: &V,
    time: Option<TimeLevel<'_>>,
    terms: &[&dyn VolumeTerm],
    sink: &mut S,
) -> Result<(), AssemblyError<S::Error>>
where
    V: DofValues + ?Sized,
    S: VectorSink + ?Sized,
{
    let plan = Plan::residual("volume", fields, terms)?;
    check_time_level(terms, time)?;
    let at_point = |cell: usize, q: usize, ev: &CellEval<'_>, k: usize, out: &mut [f64]| {
        let b = &plan.blocks[k];
        let p = ev.point(q);
        let mut r = PointResidual::default();
        for t in &b.terms {
            t.residual(cell, &p, &mut r);
        }
        let jxw = ev.tab().jxw(q);
        let ft = ev.ftab(b.test);
        let (n, g) = (ft.values(q), ft.grads(q));
        let nc = fields[b.test].ncomp;
        for a in 0..n.len() {
            for c in 0..nc {
                let mut v = n[a] * r.f0[c];
                for d in 0..p.dim {
                    v += g[a][d] * r.f1[c][d];
                }
                out[a * nc + c] += jxw * v;
            }
        }
    };
    let mut ev = CellEval::with_time(*set, fields, time);
    element_loop(&mut ev, set.cells, state, &plan, at_point, |rows, _, v| {
        sink.add(rows, v)
    })
}

/// Add the Jacobian dR/du_{n+1} of `terms` over the cells of `set` into `sink`,
/// linearised at `state`, with `time` as for [`assemble_residual`] (the state at t_n is
/// data: it has no Jacobian). Each cell adds one block per coupled (test field, trial
/// field) pair, with rows the test field's DOFs and columns the trial field's.
pub fn assemble_jacobian<V, S>(
    set: &CellSet<'_>,
    fields: &[Field<'_>],
    state: &V,
    time: Option<TimeLevel<'_>>,
    terms: &[&dyn VolumeTerm],
    sink: &mut S,
) -> Result<(), AssemblyError<S::Error>>
where
    V: DofValues + ?Sized,
    S: MatrixSink + ?Sized,
{
    let plan = Plan::jacobian("volume", fields, terms, |t, j| t.couplings(j).any())?;
    check_time_level(terms, time)?;
    // (trial field, union of the couplings of the block's terms) per block.
    let blocks: Vec<(usize, Couplings)> = plan
        .blocks
        .iter()
        .map(|b| {
            let j = b.trial.expect("Jacobian blocks have a trial field");
            let cp = b
                .terms
                .iter()
                .fold(Couplings::NONE, |c, t| c.or(t.couplings(j)));
            (j, cp)
        })
        .collect();
    let at_point = |cell: usize, q: usize, ev: &CellEval<'_>, k: usize, ke: &mut [f64]| {
        let (i, (j, cp)) = (plan.blocks[k].test, blocks[k]);
        let p = ev.point(q);
        let mut pj = PointJacobian::default();
        for t in &plan.blocks[k].terms {
            t.jacobian(cell, j, &p, &mut pj);
        }
        let (fi, fj) = (ev.ftab(i), ev.ftab(j));
        let test = (fi.values(q), fi.grads(q), fields[i].ncomp);
        let trial = (fj.values(q), fj.grads(q), fields[j].ncomp);
        add_block(ke, ev.tab().jxw(q), p.dim, &pj, cp, test, trial);
    };
    let mut ev = CellEval::with_time(*set, fields, time);
    element_loop(
        &mut ev,
        set.cells,
        state,
        &plan,
        at_point,
        |rows, cols, v| sink.add(rows, cols, v),
    )
}

type Basis<'b> = (&'b [f64], &'b [[f64; 3]], usize);

/// ke[(a nci + c), (b ncj + e)] += jxw (N_a g0 N_b + N_a g1 dN_b + dN_a g2 N_b + dN_a g3 dN_b),
/// contracting the trial side first (per point O(nb nc^2 dim^2 + na nb nc^2 dim)).
fn add_block(
    ke: &mut [f64],
    jxw: f64,
    dim: usize,
    pj: &PointJacobian,
    cp: Couplings,
    (na, ga, nci): Basis<'_>,
    (nb, gb, ncj): Basis<'_>,
) {
    let ncols = nb.len() * ncj;
    if cp.g0 || cp.g1 {
        // t[b][c][e]: coefficient of N_a.
        let mut t = [[[0.0; 3]; 3]; MAX_NODES];
        for b in 0..nb.len() {
            for c in 0..nci {
                for e in 0..ncj {
                    let mut v = 0.0;
                    if cp.g0 {
                        v += pj.g0[c][e] * nb[b];
                    }
                    if cp.g1 {
                        for f in 0..dim {
                            v += pj.g1[c][e][f] * gb[b][f];
                        }
                    }
                    t[b][c][e] = v;
                }
            }
        }
        for a in 0..na.len() {
            let s = jxw * na[a];
            for c in 0..nci {
                let row = &mut ke[(a * nci + c) * ncols..(a * nci + c + 1) * ncols];
                for b in 0..nb.len() {
                    for e in 0..ncj {
                        row[b * ncj + e] += s * t[b][c][e];
                    }
                }
            }
        }
    }
    if cp.g2 || cp.g3 {
        // w[b][c][e][d]: coefficient of dN_a/dx_d.
        let mut w = [[[[0.0; 3]; 3]; 3]; MAX_NODES];
        for b in 0..nb.len() {
            for c in 0..nci {
                for e in 0..ncj {
                    for d in 0..dim {
                        let mut v = 0.0;
                        if cp.g2 {
                            v += pj.g2[c][e][d] * nb[b];
                        }
                        if cp.g3 {
                            let g3 = &pj.g3[c][e][d];
                            for f in 0..dim {
                                v += g3[f] * gb[b][f];
                            }
                        }
                        w[b][c][e][d] = jxw * v;
                    }
                }
            }
        }
        for a in 0..na.len() {
            let gaa = ga[a];
            for c in 0..nci {
                let row = &mut ke[(a * nci + c) * ncols..(a * nci + c + 1) * ncols];
                for b in 0..nb.len() {
                    for e in 0..ncj {
                        let wb = &w[b][c][e];
                        let mut v = 0.0;
                        for d in 0..dim {
                            v += gaa[d] * wb[d];
                        }
                        row[b * ncj + e] += v;
                    }
                }
            }
        }
    }
}
