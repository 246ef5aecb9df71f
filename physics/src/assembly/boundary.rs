//! Boundary terms (facet loads) and the facet loops.

use super::cell::eval_field;
use super::{
    check_fields, AssemblyError, Basis, DofValues, FacetSet, Field, FieldPoint, MatrixSink,
    VectorSink,
};
use crate::fe::{FacetTabulation, Shape};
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

/// A boundary term contributing `int_Gamma v . f0` to the equation of one test field.
pub trait BoundaryTerm {
    /// Index of the test field. Default 0.
    fn test_field(&self) -> usize {
        0
    }
    /// Quadrature degree on facets of `shape`; a call uses the largest over its terms.
    fn quadrature_degree(&self, shape: Shape) -> usize;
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

struct FacetEval<'a> {
    set: FacetSet<'a>,
    fields: &'a [Field<'a>],
    caches: [Option<FacetTabulation>; 6],
    current: usize,
    dofs: Vec<Vec<usize>>,
    vals: Vec<Vec<f64>>,
    fp: Vec<FieldPoint>,
}

impl<'a> FacetEval<'a> {
    fn new(set: FacetSet<'a>, fields: &'a [Field<'a>]) -> Self {
        FacetEval {
            set,
            fields,
            caches: Default::default(),
            current: 0,
            dofs: vec![Vec::new(); fields.len()],
            vals: vec![Vec::new(); fields.len()],
            fp: fields
                .iter()
                .map(|f| FieldPoint {
                    ncomp: f.ncomp,
                    ..FieldPoint::default()
                })
                .collect(),
        }
    }

    fn load<V: DofValues + ?Sized>(
        &mut self,
        facet: usize,
        degree: &dyn Fn(Shape) -> usize,
        state: &V,
    ) -> Result<(), crate::fe::FeError> {
        let topo = self.set.topology;
        let shape = topo.shape(facet);
        let nodes = topo.nodes(facet);
        let si = shape.index();
        if self.caches[si].is_none() {
            self.caches[si] = Some(FacetTabulation::new(shape, degree(shape))?);
        }
        self.current = si;
        let tab = self.caches[si].as_mut().expect("cache just filled");
        tab.reinit_gather(facet, nodes, self.set.coords)?;
        if let Some(inside) = topo.inside_point(facet) {
            tab.orient_outward(inside);
        }
        for (f, field) in self.fields.iter().enumerate() {
            let fnodes = match field.basis {
                Basis::Geometry => nodes,
                Basis::Vertices => &nodes[..shape.num_vertices()],
            };
            let n = fnodes.len() * field.ncomp;
            self.dofs[f].clear();
            self.dofs[f].resize(n, 0);
            field
                .dofs
                .cell_dofs(facet, fnodes, field.ncomp, &mut self.dofs[f]);
            self.vals[f].clear();
            self.vals[f].resize(n, 0.0);
            state.gather(&self.dofs[f], &mut self.vals[f]);
        }
        Ok(())
    }

    fn tab(&self) -> &FacetTabulation {
        self.caches[self.current].as_ref().expect("load() first")
    }

    fn values(&self, f: usize, q: usize) -> &[f64] {
        let t = self.tab();
        match self.fields[f].basis {
            Basis::Geometry => t.values(q),
            Basis::Vertices => t.vertex_values(q),
        }
    }

    fn eval_point(&mut self, q: usize) {
        let tab = self.caches[self.current].as_ref().expect("load() first");
        for (f, fp) in self.fp.iter_mut().enumerate() {
            let n = match self.fields[f].basis {
                Basis::Geometry => tab.values(q),
                Basis::Vertices => tab.vertex_values(q),
            };
            eval_field(fp, 0, n, &[], &self.vals[f]);
        }
    }

    fn point(&self, q: usize) -> FacetPoint<'_> {
        let t = self.tab();
        FacetPoint {
            dim: t.space_dim(),
            x: t.x(q),
            normal: t.normal(q),
            fields: &self.fp,
        }
    }
}

fn check_terms<E>(terms: &[&dyn BoundaryTerm], nfields: usize) -> Result<(), AssemblyError<E>> {
    for (k, t) in terms.iter().enumerate() {
        if t.test_field() >= nfields {
            return Err(AssemblyError::Setup(format!(
                "boundary term {k} tests field {} but only {nfields} fields were given",
                t.test_field()
            )));
        }
    }
    Ok(())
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
    check_fields(fields)?;
    check_terms(terms, fields.len())?;
    let by_field: Vec<Vec<&dyn BoundaryTerm>> = (0..fields.len())
        .map(|i| {
            terms
                .iter()
                .copied()
                .filter(|t| t.test_field() == i)
                .collect()
        })
        .collect();
    let active: Vec<usize> = (0..fields.len())
        .filter(|&i| !by_field[i].is_empty())
        .collect();
    let degree = |s: Shape| {
        terms
            .iter()
            .map(|t| t.quadrature_degree(s))
            .max()
            .unwrap_or(1)
    };
    let mut ev = FacetEval::new(*set, fields);
    let mut re: Vec<Vec<f64>> = vec![Vec::new(); fields.len()];
    for &facet in set.facets {
        ev.load(facet, &degree, state)?;
        for &i in &active {
            re[i].clear();
            re[i].resize(ev.dofs[i].len(), 0.0);
        }
        for q in 0..ev.tab().num_points() {
            ev.eval_point(q);
            let p = ev.point(q);
            let jxw = ev.tab().jxw(q);
            for &i in &active {
                let mut f0 = [0.0; 3];
                for t in &by_field[i] {
                    t.residual(facet, &p, &mut f0);
                }
                let n = ev.values(i, q);
                let nc = fields[i].ncomp;
                for a in 0..n.len() {
                    for c in 0..nc {
                        re[i][a * nc + c] += jxw * n[a] * f0[c];
                    }
                }
            }
        }
        for &i in &active {
            sink.add(&ev.dofs[i], &re[i]).map_err(AssemblyError::Sink)?;
        }
    }
    Ok(())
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
    check_fields(fields)?;
    check_terms(terms, fields.len())?;
    let mut blocks: Vec<(usize, usize, Vec<&dyn BoundaryTerm>)> = Vec::new();
    for i in 0..fields.len() {
        for j in 0..fields.len() {
            let ts: Vec<&dyn BoundaryTerm> = terms
                .iter()
                .copied()
                .filter(|t| t.test_field() == i && t.couples(j))
                .collect();
            if !ts.is_empty() {
                blocks.push((i, j, ts));
            }
        }
    }
    if blocks.is_empty() {
        return Ok(());
    }
    let degree = |s: Shape| {
        terms
            .iter()
            .map(|t| t.quadrature_degree(s))
            .max()
            .unwrap_or(1)
    };
    let mut ev = FacetEval::new(*set, fields);
    let mut ke: Vec<Vec<f64>> = vec![Vec::new(); blocks.len()];
    for &facet in set.facets {
        ev.load(facet, &degree, state)?;
        for (k, (i, j, _)) in blocks.iter().enumerate() {
            ke[k].clear();
            ke[k].resize(ev.dofs[*i].len() * ev.dofs[*j].len(), 0.0);
        }
        for q in 0..ev.tab().num_points() {
            ev.eval_point(q);
            let p = ev.point(q);
            let jxw = ev.tab().jxw(q);
            for (k, (i, j, ts)) in blocks.iter().enumerate() {
                let mut g0 = [[0.0; 3]; 3];
                for t in ts {
                    t.jacobian(facet, *j, &p, &mut g0);
                }
                let (na, nb) = (ev.values(*i, q), ev.values(*j, q));
                let (nci, ncj) = (fields[*i].ncomp, fields[*j].ncomp);
                let ncols = nb.len() * ncj;
                for a in 0..na.len() {
                    for c in 0..nci {
                        for b in 0..nb.len() {
                            for e in 0..ncj {
                                ke[k][(a * nci + c) * ncols + b * ncj + e] +=
                                    jxw * na[a] * g0[c][e] * nb[b];
                            }
                        }
                    }
                }
            }
        }
        for (k, (i, j, _)) in blocks.iter().enumerate() {
            sink.add(&ev.dofs[*i], &ev.dofs[*j], &ke[k])
                .map_err(AssemblyError::Sink)?;
        }
    }
    Ok(())
}
