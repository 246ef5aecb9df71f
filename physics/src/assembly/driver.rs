//! The element loop shared by the residual and Jacobian assembly of volume and boundary
//! terms: set-up checks, grouping of the terms into element blocks, and the per-entity
//! load / per-point evaluation / scatter scaffolding. The physics of each loop is the
//! closure it hands to [`element_loop`].

use super::eval::EntityEval;
use super::{check_fields, AssemblyError, BoundaryTerm, DofValues, Field, VolumeTerm};
use crate::fe::CellKind;

/// What the loops use of a volume or boundary term.
pub(crate) trait Term {
    /// The test field.
    fn test(&self) -> usize;
    /// Quadrature degree wanted on entities of `kind`.
    fn degree(&self, kind: CellKind) -> usize;
}

impl Term for dyn VolumeTerm + '_ {
    fn test(&self) -> usize {
        self.test_field()
    }
    fn degree(&self, kind: CellKind) -> usize {
        self.quadrature_degree(kind)
    }
}

impl Term for dyn BoundaryTerm + '_ {
    fn test(&self) -> usize {
        self.test_field()
    }
    fn degree(&self, kind: CellKind) -> usize {
        self.quadrature_degree(kind)
    }
}

/// The terms of one element block: those testing field `test` and, in a Jacobian,
/// depending on field `trial`.
pub(crate) struct Block<'t, T: ?Sized> {
    pub test: usize,
    /// `None` in a residual (the block is a vector).
    pub trial: Option<usize>,
    pub terms: Vec<&'t T>,
}

/// The terms of one assembly call grouped into element blocks, in field order.
pub(crate) struct Plan<'t, T: ?Sized> {
    terms: &'t [&'t T],
    pub blocks: Vec<Block<'t, T>>,
}

impl<'t, T: Term + ?Sized> Plan<'t, T> {
    /// One vector block per test field that has terms. `what` names the kind of term in
    /// set-up errors.
    pub fn residual<E>(
        what: &str,
        fields: &[Field<'_>],
        terms: &'t [&'t T],
    ) -> Result<Self, AssemblyError<E>> {
        check(what, fields, terms)?;
        let blocks = (0..fields.len())
            .filter_map(|i| block(terms, i, None, |_| true))
            .collect();
        Ok(Plan { terms, blocks })
    }

    /// One matrix block per (test, trial) pair with a term for which `couples(term,
    /// trial)`.
    pub fn jacobian<E>(
        what: &str,
        fields: &[Field<'_>],
        terms: &'t [&'t T],
        couples: impl Fn(&T, usize) -> bool,
    ) -> Result<Self, AssemblyError<E>> {
        check(what, fields, terms)?;
        let n = fields.len();
        let blocks = (0..n)
            .flat_map(|i| (0..n).map(move |j| (i, j)))
            .filter_map(|(i, j)| block(terms, i, Some(j), |t| couples(t, j)))
            .collect();
        Ok(Plan { terms, blocks })
    }

    /// The quadrature degree on `kind`: the largest over all the terms (1 if none).
    pub fn degree(&self, kind: CellKind) -> usize {
        self.terms.iter().map(|t| t.degree(kind)).max().unwrap_or(1)
    }
}

fn check<T: Term + ?Sized, E>(
    what: &str,
    fields: &[Field<'_>],
    terms: &[&T],
) -> Result<(), AssemblyError<E>> {
    check_fields(fields)?;
    let n = fields.len();
    match terms.iter().position(|t| t.test() >= n) {
        Some(k) => Err(AssemblyError::Setup(format!(
            "{what} term {k} tests field {} but only {n} fields were given",
            terms[k].test()
        ))),
        None => Ok(()),
    }
}

fn block<'t, T: Term + ?Sized>(
    terms: &[&'t T],
    test: usize,
    trial: Option<usize>,
    keep: impl Fn(&T) -> bool,
) -> Option<Block<'t, T>> {
    let terms: Vec<&T> = terms
        .iter()
        .copied()
        .filter(|t| t.test() == test && keep(t))
        .collect();
    (!terms.is_empty()).then_some(Block { test, trial, terms })
}

/// The element loop: for each entity of `entities`, load it into `ev` at `state`, zero
/// one element buffer per block of `plan` (the test field's DOFs by the trial field's,
/// or by one for a vector), evaluate the fields at each quadrature point `q` and call
/// `at_point(entity, q, ev, k, buffer_k)` for each block `k`, then hand each buffer to
/// `add(rows, cols, buffer)` with the test and trial DOFs (`cols` empty for vectors).
pub(crate) fn element_loop<Ev, V, T, E>(
    ev: &mut Ev,
    entities: &[usize],
    state: &V,
    plan: &Plan<'_, T>,
    mut at_point: impl FnMut(usize, usize, &Ev, usize, &mut [f64]),
    mut add: impl FnMut(&[usize], &[usize], &[f64]) -> Result<(), E>,
) -> Result<(), AssemblyError<E>>
where
    Ev: EntityEval,
    V: DofValues + ?Sized,
    T: Term + ?Sized,
{
    let degree = |kind: CellKind| plan.degree(kind);
    let cols = |ev: &Ev, b: &Block<'_, T>| -> usize { b.trial.map_or(1, |j| ev.dofs(j).len()) };
    let mut bufs: Vec<Vec<f64>> = vec![Vec::new(); plan.blocks.len()];
    for &e in entities {
        ev.load(e, &degree, state)?;
        for (buf, b) in bufs.iter_mut().zip(&plan.blocks) {
            buf.clear();
            buf.resize(ev.dofs(b.test).len() * cols(ev, b), 0.0);
        }
        for q in 0..ev.num_points() {
            ev.eval_point(q);
            for (k, buf) in bufs.iter_mut().enumerate() {
                at_point(e, q, ev, k, buf);
            }
        }
        for (buf, b) in bufs.iter().zip(&plan.blocks) {
            let cols = b.trial.map_or(&[][..], |j| ev.dofs(j));
            add(ev.dofs(b.test), cols, buf).map_err(AssemblyError::Sink)?;
        }
    }
    Ok(())
}
