//! Per-entity evaluation shared by the assembly loops and post-processing: tabulations
//! cached per kind, DOF gathering and field values at quadrature points, for cells
//! ([`CellEval`]) and facets ([`FacetEval`]). Buffers are reused from entity to entity.

use super::{
    Basis, CellSet, DofValues, FacetPoint, FacetSet, Field, FieldPoint, Kink, Point, TimeLevel,
};
use crate::fe::{
    shape_values, CellKind, FacetTabulation, FeError, FieldTabulation, Tabulation, MAX_NODES,
};

/// What the element loop (see [`super::driver`]) needs of an evaluator.
pub(crate) trait EntityEval {
    /// Tabulate entity `e` with the quadrature degree `degree(kind)`, gather its DOFs
    /// and their values at `state`.
    fn load<V: DofValues + ?Sized>(
        &mut self,
        e: usize,
        degree: &dyn Fn(CellKind) -> usize,
        state: &V,
    ) -> Result<(), FeError>;
    /// Quadrature points of the entity last loaded.
    fn num_points(&self) -> usize;
    /// Evaluate all fields at quadrature point `q`.
    fn eval_point(&mut self, q: usize);
    /// DOFs of field `f` on the entity last loaded.
    fn dofs(&self, f: usize) -> &[usize];
}

/// One tabulation per kind, built when the first entity of that kind is loaded.
struct KindCache<T> {
    slots: [Option<T>; CellKind::ALL.len()],
    current: CellKind,
}

impl<T> KindCache<T> {
    fn new() -> Self {
        KindCache {
            slots: Default::default(),
            current: CellKind::Point1,
        }
    }

    /// Make `kind` current, building its entry with `init` if needed.
    fn select(
        &mut self,
        kind: CellKind,
        init: impl FnOnce() -> Result<T, FeError>,
    ) -> Result<&mut T, FeError> {
        let slot = &mut self.slots[kind as usize];
        if slot.is_none() {
            *slot = Some(init()?);
        }
        self.current = kind;
        Ok(slot.as_mut().expect("slot just filled"))
    }

    /// The current entry.
    fn get(&self) -> &T {
        self.slots[self.current as usize]
            .as_ref()
            .expect("load() first")
    }
}

/// The fields on the entity last loaded: their DOFs, the DOF values and the values (and
/// gradients) at the current point.
pub(crate) struct Gathered {
    pub dofs: Vec<Vec<usize>>,
    pub vals: Vec<Vec<f64>>,
    pub fp: Vec<FieldPoint>,
    /// DOF values and fields at the point in the state at t_n (transient cell loops only;
    /// empty otherwise).
    pub prev_vals: Vec<Vec<f64>>,
    pub prev_fp: Vec<FieldPoint>,
}

impl Gathered {
    fn new(fields: &[Field<'_>], with_previous: bool) -> Self {
        let fp: Vec<FieldPoint> = fields
            .iter()
            .map(|f| FieldPoint {
                ncomp: f.ncomp,
                ..FieldPoint::default()
            })
            .collect();
        let (prev_vals, prev_fp) = if with_previous {
            (vec![Vec::new(); fields.len()], fp.clone())
        } else {
            (Vec::new(), Vec::new())
        };
        Gathered {
            dofs: vec![Vec::new(); fields.len()],
            vals: vec![Vec::new(); fields.len()],
            fp,
            prev_vals,
            prev_fp,
        }
    }

    /// Values of the DOFs gathered last in the state `previous` (at t_n).
    fn gather_previous(&mut self, previous: &dyn DofValues) {
        for (dofs, vals) in self.dofs.iter().zip(self.prev_vals.iter_mut()) {
            vals.clear();
            vals.resize(dofs.len(), 0.0);
            previous.gather(dofs, vals);
        }
    }

    /// DOFs and values of every field on `entity` of `kind` with nodes `nodes`.
    fn gather<V: DofValues + ?Sized>(
        &mut self,
        fields: &[Field<'_>],
        entity: usize,
        kind: CellKind,
        nodes: &[usize],
        state: &V,
    ) {
        for (f, field) in fields.iter().enumerate() {
            let fnodes = match field.basis {
                Basis::Geometry => nodes,
                Basis::Vertices => &nodes[..kind.n_vertices()],
            };
            let n = fnodes.len() * field.ncomp;
            let dofs = &mut self.dofs[f];
            dofs.clear();
            dofs.resize(n, 0);
            field.dofs.cell_dofs(entity, fnodes, field.ncomp, dofs);
            let vals = &mut self.vals[f];
            vals.clear();
            vals.resize(n, 0.0);
            state.gather(dofs, vals);
        }
    }
}

/// Geometry tabulation of a cell kind and the fields' bases on it.
struct CellTabs {
    tab: Tabulation,
    ftabs: Vec<FieldTabulation>,
}

/// Evaluates fields on the cells of a [`CellSet`].
pub(crate) struct CellEval<'a> {
    set: CellSet<'a>,
    fields: &'a [Field<'a>],
    tabs: KindCache<CellTabs>,
    pub g: Gathered,
    time: Option<TimeLevel<'a>>,
}

impl<'a> CellEval<'a> {
    /// A stationary evaluator (no previous state).
    pub fn new(set: CellSet<'a>, fields: &'a [Field<'a>]) -> Self {
        CellEval::with_time(set, fields, None)
    }

    /// An evaluator that also evaluates the fields in `time.previous` when given.
    pub fn with_time(
        set: CellSet<'a>,
        fields: &'a [Field<'a>],
        time: Option<TimeLevel<'a>>,
    ) -> Self {
        CellEval {
            set,
            fields,
            tabs: KindCache::new(),
            g: Gathered::new(fields, time.is_some()),
            time,
        }
    }

    pub fn tab(&self) -> &Tabulation {
        &self.tabs.get().tab
    }

    pub fn ftab(&self, f: usize) -> &FieldTabulation {
        &self.tabs.get().ftabs[f]
    }

    /// The point `q` after [`EntityEval::eval_point`].
    pub fn point(&self, q: usize) -> Point<'_> {
        let tab = self.tab();
        Point {
            dim: tab.dim(),
            x: tab.x(q),
            fields: &self.g.fp,
            previous: &self.g.prev_fp,
            step: self.time.map(|t| t.step),
        }
    }
}

impl EntityEval for CellEval<'_> {
    fn load<V: DofValues + ?Sized>(
        &mut self,
        cell: usize,
        degree: &dyn Fn(CellKind) -> usize,
        state: &V,
    ) -> Result<(), FeError> {
        let kind = self.set.topology.kind(cell);
        let nodes = self.set.topology.nodes(cell);
        let fields = self.fields;
        let tabs = self.tabs.select(kind, || {
            let tab = Tabulation::new(kind, degree(kind))?;
            let ftabs = fields
                .iter()
                .map(|f| FieldTabulation::new(f.basis.kind_on(kind), &tab))
                .collect::<Result<Vec<_>, _>>()?;
            Ok(CellTabs { tab, ftabs })
        })?;
        tabs.tab.reinit_gather(cell, nodes, self.set.coords)?;
        for ft in &mut tabs.ftabs {
            ft.update(&tabs.tab);
        }
        self.g.gather(fields, cell, kind, nodes, state);
        if let Some(t) = self.time {
            self.g.gather_previous(t.previous);
        }
        Ok(())
    }

    fn num_points(&self) -> usize {
        self.tab().num_points()
    }

    fn eval_point(&mut self, q: usize) {
        let tabs = self.tabs.get();
        let dim = tabs.tab.dim();
        for (f, fp) in self.g.fp.iter_mut().enumerate() {
            let ft = &tabs.ftabs[f];
            eval_field(fp, dim, ft.values(q), ft.grads(q), &self.g.vals[f]);
        }
        for (f, fp) in self.g.prev_fp.iter_mut().enumerate() {
            let ft = &tabs.ftabs[f];
            eval_field(fp, dim, ft.values(q), ft.grads(q), &self.g.prev_vals[f]);
        }
    }

    fn dofs(&self, f: usize) -> &[usize] {
        &self.g.dofs[f]
    }
}

/// Evaluates field values (no gradients) on the facets of a [`FacetSet`], with the
/// normals oriented by [`super::FacetTopology::inside_point`]; the facets that `kink` crosses
/// get a composite rule of their own.
pub(crate) struct FacetEval<'a> {
    set: FacetSet<'a>,
    fields: &'a [Field<'a>],
    tabs: KindCache<FacetTabulation>,
    g: Gathered,
    kink: Option<Kink>,
    /// The tabulation of the facet last loaded if the kink crosses it.
    cut: Option<FacetTabulation>,
}

impl<'a> FacetEval<'a> {
    pub fn new(set: FacetSet<'a>, fields: &'a [Field<'a>], kink: Option<Kink>) -> Self {
        FacetEval {
            set,
            fields,
            tabs: KindCache::new(),
            g: Gathered::new(fields, false),
            kink,
            cut: None,
        }
    }

    pub fn tab(&self) -> &FacetTabulation {
        self.cut.as_ref().unwrap_or_else(|| self.tabs.get())
    }

    /// Basis values of field `f` at point `q`.
    pub fn values(&self, f: usize, q: usize) -> &[f64] {
        facet_values(self.tab(), self.fields[f].basis, q)
    }

    /// The point `q` after [`EntityEval::eval_point`].
    pub fn point(&self, q: usize) -> FacetPoint<'_> {
        let t = self.tab();
        FacetPoint {
            dim: t.space_dim(),
            x: t.x(q),
            normal: t.normal(q),
            fields: &self.g.fp,
        }
    }
}

fn facet_values(tab: &FacetTabulation, basis: Basis, q: usize) -> &[f64] {
    match basis {
        Basis::Geometry => tab.values(q),
        Basis::Vertices => tab.vertex_values(q),
    }
}

impl EntityEval for FacetEval<'_> {
    fn load<V: DofValues + ?Sized>(
        &mut self,
        facet: usize,
        degree: &dyn Fn(CellKind) -> usize,
        state: &V,
    ) -> Result<(), FeError> {
        let topo = self.set.topology;
        let kind = topo.kind(facet);
        let nodes = topo.nodes(facet);
        let tab = self
            .tabs
            .select(kind, || FacetTabulation::new(kind, degree(kind)))?;
        self.cut = self.kink.and_then(|k| {
            let phi: Vec<f64> = nodes.iter().map(|&n| k.side(&self.set.coords[n])).collect();
            let rule = tab.rule().split(&phi[..kind.n_vertices()], |xi| {
                let mut n = [0.0; MAX_NODES];
                shape_values(kind, xi, &mut n[..phi.len()]);
                n.iter().zip(&phi).map(|(n, f)| n * f).sum()
            })?;
            Some(FacetTabulation::with_rule(kind, rule))
        });
        let tab = self.cut.as_mut().unwrap_or(tab);
        tab.reinit_gather(facet, nodes, self.set.coords)?;
        if let Some(inside) = topo.inside_point(facet) {
            tab.orient_outward(inside);
        }
        self.g.gather(self.fields, facet, kind, nodes, state);
        Ok(())
    }

    fn num_points(&self) -> usize {
        self.tab().num_points()
    }

    fn eval_point(&mut self, q: usize) {
        let tab = self.cut.as_ref().unwrap_or_else(|| self.tabs.get());
        for (f, fp) in self.g.fp.iter_mut().enumerate() {
            let n = facet_values(tab, self.fields[f].basis, q);
            eval_field(fp, 0, n, &[], &self.g.vals[f]);
        }
    }

    fn dofs(&self, f: usize) -> &[usize] {
        &self.g.dofs[f]
    }
}

/// Value and gradient of a field with node-major coefficients `u` at one point.
fn eval_field(fp: &mut FieldPoint, dim: usize, n: &[f64], g: &[[f64; 3]], u: &[f64]) {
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
