//! Boundary terms (facet loads) and the facet loops.

use super::driver::{element_loop, Plan};
use super::eval::FacetEval;
use super::{AssemblyError, DofValues, FacetSet, Field, FieldPoint, MatrixSink, VectorSink};
use crate::fe::CellKind;
use crate::kernels::{Tensor, Vector};

/// Everything a boundary kernel sees at one facet quadrature point.
#[derive(Copy, Clone, Debug)]
pub struct FacetPoint<'a> {
    /// Spatial dimension (2 for line facets, 3 for triangles).
    pub dim: usize,
    /// Coordinates (m).
    pub x: [f64; 3],
    /// Unit normal, outward when the facet set orients it (see [`super::FacetTopology`]).
    pub normal: [f64; 3],
    /// Field values (gradients are not evaluated on facets and are zero).
    pub fields: &'a [FieldPoint],
}

/// A plane `normal . x = offset` across which a boundary term's f0 has a kink (water up to
/// its level): the facets it crosses are integrated on each side of it, so that the rule stays
/// as exact as on a smooth load ([`crate::fe::QuadratureRule::split`]; the cut is exact on lines,
/// curved or not, and on flat triangles).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Kink {
    /// The plane's normal (any length, not zero).
    pub normal: [f64; 3],
    /// `normal . x` on the plane (m times |normal|).
    pub offset: f64,
}

impl Kink {
    /// The signed distance of `x` (m) from the plane, times |normal|.
    pub fn side(&self, x: &[f64; 3]) -> f64 {
        let n = &self.normal;
        n[0] * x[0] + n[1] * x[1] + n[2] * x[2] - self.offset
    }
}

/// A boundary term contributing `int_Gamma v . f0` to the equation of one test field.
pub trait BoundaryTerm {
    /// Index of the test field. Default 0.
    fn test_field(&self) -> usize {
        0
    }
    /// Quadrature degree on facets of `kind`; a call uses the largest over its terms.
    fn quadrature_degree(&self, kind: CellKind) -> usize;
    /// The plane across which f0 has a kink, if any. Default none. A call uses the first
    /// its terms give.
    fn kink(&self) -> Option<Kink> {
        None
    }
    /// Add f0 at point `p` of `facet`.
    fn residual(&self, facet: usize, p: &FacetPoint<'_>, f0: &mut Vector);
    /// True if f0 depends on the value of trial field `trial` (g0). Default false.
    fn couples(&self, trial: usize) -> bool {
        let _ = trial;
        false
    }
    /// Add `g0[c][e] = d f0[c] / d u_trial[e]`.
    fn jacobian(&self, facet: usize, trial: usize, p: &FacetPoint<'_>, g0: &mut Tensor) {
        let _ = (facet, trial, p, g0);
    }
}

/// Add `int_Gamma v . f0` of `terms` over the facets of `set` into `sink`.
pub fn assemble_boundary_residual<V, S>(
    set: &FacetSet<'_>,
    fields: &[Field<'_>],
    state: &V,
    terms: &[&dyn BoundaryTerm],
    sink: &mut S,
) -> Result<(), AssemblyError<S::Error>>
where
    V: DofValues + ?Sized,
    S: VectorSink + ?Sized,
{
    let plan = Plan::residual("boundary", fields, terms)?;
    let at_point = |facet: usize, q: usize, ev: &FacetEval<'_>, k: usize, out: &mut [f64]| {
        let b = &plan.blocks[k];
        let p = ev.point(q);
        let mut f0 = [0.0; 3];
        for t in &b.terms {
            t.residual(facet, &p, &mut f0);
        }
        let jxw = ev.tab().jxw(q);
        let n = ev.values(b.test, q);
        let nc = fields[b.test].ncomp;
        for a in 0..n.len() {
            for c in 0..nc {
                out[a * nc + c] += jxw * n[a] * f0[c];
            }
        }
    };
    let mut ev = FacetEval::new(*set, fields, terms.iter().find_map(|t| t.kink()));
    element_loop(&mut ev, set.facets, state, &plan, at_point, |rows, _, v| {
        sink.add(rows, v)
    })
}

/// Add the Jacobian (g0 blocks) of `terms` over the facets of `set` into `sink`.
pub fn assemble_boundary_jacobian<V, S>(
    set: &FacetSet<'_>,
    fields: &[Field<'_>],
    state: &V,
    terms: &[&dyn BoundaryTerm],
    sink: &mut S,
) -> Result<(), AssemblyError<S::Error>>
where
    V: DofValues + ?Sized,
    S: MatrixSink + ?Sized,
{
    let plan = Plan::jacobian("boundary", fields, terms, |t, j| t.couples(j))?;
    if plan.blocks.is_empty() {
        return Ok(());
    }
    let at_point = |facet: usize, q: usize, ev: &FacetEval<'_>, k: usize, ke: &mut [f64]| {
        let b = &plan.blocks[k];
        let (i, j) = (b.test, b.trial.expect("Jacobian blocks have a trial field"));
        let p = ev.point(q);
        let mut g0 = [[0.0; 3]; 3];
        for t in &b.terms {
            t.jacobian(facet, j, &p, &mut g0);
        }
        let jxw = ev.tab().jxw(q);
        let (na, nb) = (ev.values(i, q), ev.values(j, q));
        let (nci, ncj) = (fields[i].ncomp, fields[j].ncomp);
        let ncols = nb.len() * ncj;
        for a in 0..na.len() {
            for c in 0..nci {
                for b in 0..nb.len() {
                    for e in 0..ncj {
                        ke[(a * nci + c) * ncols + b * ncj + e] += jxw * na[a] * g0[c][e] * nb[b];
                    }
                }
            }
        }
    };
    let mut ev = FacetEval::new(*set, fields, terms.iter().find_map(|t| t.kink()));
    element_loop(
        &mut ev,
        set.facets,
        state,
        &plan,
        at_point,
        |rows, cols, v| sink.add(rows, cols, v),
    )
}
