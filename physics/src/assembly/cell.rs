//! Per-cell evaluation shared by the volume loops and post-processing: tabulation caches
//! per shape, DOF gathering and field values at quadrature points. Buffers are reused
//! from cell to cell.

use super::{Basis, CellSet, DofValues, Field, FieldPoint, Point};
use crate::fe::{FeError, FieldTabulation, Shape, Tabulation};

pub(crate) struct ShapeCache {
    pub tab: Tabulation,
    pub ftabs: Vec<FieldTabulation>,
}

pub(crate) struct CellEval<'a> {
    set: CellSet<'a>,
    fields: &'a [Field<'a>],
    caches: [Option<ShapeCache>; 6],
    current: usize,
    pub dofs: Vec<Vec<usize>>,
    pub vals: Vec<Vec<f64>>,
    pub fp: Vec<FieldPoint>,
}

impl<'a> CellEval<'a> {
    pub fn new(set: CellSet<'a>, fields: &'a [Field<'a>]) -> Self {
        CellEval {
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

    /// Tabulate `cell`, gather its DOFs and their values.
    pub fn load<V: DofValues + ?Sized>(
        &mut self,
        cell: usize,
        degree: &dyn Fn(Shape) -> usize,
        state: &V,
    ) -> Result<(), FeError> {
        let shape = self.set.topology.shape(cell);
        let nodes = self.set.topology.nodes(cell);
        let si = shape.index();
        if self.caches[si].is_none() {
            let tab = Tabulation::new(shape, degree(shape))?;
            let ftabs = self
                .fields
                .iter()
                .map(|f| FieldTabulation::new(f.basis.shape_on(shape), &tab))
                .collect::<Result<Vec<_>, _>>()?;
            self.caches[si] = Some(ShapeCache { tab, ftabs });
        }
        self.current = si;
        let cache = self.caches[si].as_mut().expect("cache just filled");
        cache.tab.reinit_gather(cell, nodes, self.set.coords)?;
        for (f, field) in self.fields.iter().enumerate() {
            cache.ftabs[f].update(&cache.tab);
            let fnodes = match field.basis {
                Basis::Geometry => nodes,
                Basis::Vertices => &nodes[..shape.num_vertices()],
            };
            let n = fnodes.len() * field.ncomp;
            let dofs = &mut self.dofs[f];
            dofs.clear();
            dofs.resize(n, 0);
            field.dofs.cell_dofs(cell, fnodes, field.ncomp, dofs);
            let vals = &mut self.vals[f];
            vals.clear();
            vals.resize(n, 0.0);
            state.gather(dofs, vals);
        }
        Ok(())
    }

    pub fn cache(&self) -> &ShapeCache {
        self.caches[self.current].as_ref().expect("load() first")
    }

    pub fn tab(&self) -> &Tabulation {
        &self.cache().tab
    }

    pub fn ftab(&self, f: usize) -> &FieldTabulation {
        &self.cache().ftabs[f]
    }

    /// Evaluate all fields at quadrature point `q` into `fp`.
    pub fn eval_point(&mut self, q: usize) {
        let cache = self.caches[self.current].as_ref().expect("load() first");
        let dim = cache.tab.dim();
        for (f, fp) in self.fp.iter_mut().enumerate() {
            let ft = &cache.ftabs[f];
            eval_field(fp, dim, ft.values(q), ft.grads(q), &self.vals[f]);
        }
    }

    /// The point `q` after [`CellEval::eval_point`].
    pub fn point(&self, q: usize) -> Point<'_> {
        let tab = self.tab();
        Point {
            dim: tab.dim(),
            x: tab.x(q),
            fields: &self.fp,
        }
    }
}

/// Value and gradient of a field with node-major coefficients `u` at one point.
pub(crate) fn eval_field(fp: &mut FieldPoint, dim: usize, n: &[f64], g: &[[f64; 3]], u: &[f64]) {
    let nc = fp.ncomp;
    fp.value = [0.0; 3];
    fp.grad = [[0.0; 3]; 3];
    for (a, &na) in n.iter().enumerate() {
        for c in 0..nc {
            let ua = u[a * nc + c];
            fp.value[c] += na * ua;
            for d in 0..dim {
                fp.grad[c][d] += ua * g[a][d];
            }
        }
    }
}
