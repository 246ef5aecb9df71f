//! Post-processing integrals over cells: cell averages of pointwise quantities and L2
//! error sums (local to the rank; the app reduces them over ranks).

use super::eval::{CellEval, EntityEval};
use super::{check_fields, AssemblyError, CellSet, DofValues, Field, Point};
use crate::fe::CellKind;
use std::convert::Infallible;

/// Error of the post-processing loops (geometry or set-up; there is no sink).
pub type PostError = AssemblyError<Infallible>;

/// Volume average over each cell of `set` of a pointwise quantity `f(cell, point)`:
/// `int_cell f / |cell|`, by the quadrature of degree `degree(kind)` (the JxW-weighted
/// mean over the cell's quadrature points). One entry per cell, in `set.cells` order.
pub fn cell_averages<const N: usize, V, F>(
    set: &CellSet<'_>,
    fields: &[Field<'_>],
    state: &V,
    degree: &dyn Fn(CellKind) -> usize,
    mut f: F,
) -> Result<Vec<[f64; N]>, PostError>
where
    V: DofValues + ?Sized,
    F: FnMut(usize, &Point<'_>) -> [f64; N],
{
    check_fields(fields)?;
    let mut ev = CellEval::new(*set, fields);
    let mut out = Vec::with_capacity(set.cells.len());
    for &cell in set.cells {
        ev.load(cell, degree, state)?;
        let mut acc = [0.0; N];
        let mut vol = 0.0;
        for q in 0..ev.num_points() {
            ev.eval_point(q);
            let jxw = ev.tab().jxw(q);
            let v = f(cell, &ev.point(q));
            for k in 0..N {
                acc[k] += jxw * v[k];
            }
            vol += jxw;
        }
        for a in acc.iter_mut() {
            *a /= vol;
        }
        out.push(acc);
    }
    Ok(out)
}

/// Quadrature degree of the error integrals: 2 order + 2 (P1: 4, P2: 6), above the
/// assembly degrees.
pub fn error_quadrature_degree(kind: CellKind) -> usize {
    2 * kind.order() + 2
}

/// Local sums of L2 error integrals (in the field's unit squared times m^dim). Add them
/// over ranks (e.g. `MPI_Allreduce` of [`L2Sums::to_array`]) before taking ratios.
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub struct L2Sums {
    /// int |u_h - u|^2.
    pub error_sq: f64,
    /// int |u|^2.
    pub exact_sq: f64,
    /// int (s(u_h) - s(u))^2 for the scalar projection s.
    pub scalar_error_sq: f64,
    /// int s(u)^2.
    pub scalar_exact_sq: f64,
}

impl L2Sums {
    /// ||u_h - u|| / ||u|| (after the reduction).
    pub fn relative(&self) -> f64 {
        (self.error_sq / self.exact_sq).sqrt()
    }
    /// ||s(u_h) - s(u)|| / ||s(u)||.
    pub fn scalar_relative(&self) -> f64 {
        (self.scalar_error_sq / self.scalar_exact_sq).sqrt()
    }
    /// The four sums, for a reduction.
    pub fn to_array(&self) -> [f64; 4] {
        [
            self.error_sq,
            self.exact_sq,
            self.scalar_error_sq,
            self.scalar_exact_sq,
        ]
    }
    /// From reduced sums.
    pub fn from_array(a: [f64; 4]) -> L2Sums {
        L2Sums {
            error_sq: a[0],
            exact_sq: a[1],
            scalar_error_sq: a[2],
            scalar_exact_sq: a[3],
        }
    }
}

impl std::ops::Add for L2Sums {
    type Output = L2Sums;
    fn add(self, o: L2Sums) -> L2Sums {
        L2Sums {
            error_sq: self.error_sq + o.error_sq,
            exact_sq: self.exact_sq + o.exact_sq,
            scalar_error_sq: self.scalar_error_sq + o.scalar_error_sq,
            scalar_exact_sq: self.scalar_exact_sq + o.scalar_exact_sq,
        }
    }
}

/// Radial component in the xy plane, (u_x x + u_y y) / sqrt(x^2 + y^2) (0 on the axis):
/// a scalar projection for [`l2_error`] in cylinder problems.
pub fn radial_xy(x: &[f64; 3], u: &[f64; 3]) -> f64 {
    let r = (x[0] * x[0] + x[1] * x[1]).sqrt();
    if r == 0.0 {
        0.0
    } else {
        (u[0] * x[0] + u[1] * x[1]) / r
    }
}

/// L2 error sums of the field `field` (components `0..ncomp`) at `state` against the
/// exact solution `exact(x)`, and of the scalar projection `scalar(x, u)` (e.g.
/// [`radial_xy`]), over the cells of `set`, integrated with
/// [`error_quadrature_degree`].
pub fn l2_error<V, U, P>(
    set: &CellSet<'_>,
    field: &Field<'_>,
    state: &V,
    exact: U,
    scalar: P,
) -> Result<L2Sums, PostError>
where
    V: DofValues + ?Sized,
    U: Fn(&[f64; 3]) -> [f64; 3],
    P: Fn(&[f64; 3], &[f64; 3]) -> f64,
{
    let fields = std::slice::from_ref(field);
    check_fields(fields)?;
    let nc = field.ncomp;
    let mut ev = CellEval::new(*set, fields);
    let mut sums = L2Sums::default();
    for &cell in set.cells {
        ev.load(cell, &error_quadrature_degree, state)?;
        for q in 0..ev.num_points() {
            ev.eval_point(q);
            let jxw = ev.tab().jxw(q);
            let x = ev.tab().x(q);
            let mut uh = [0.0; 3];
            uh[..nc].copy_from_slice(&ev.g.fp[0].value[..nc]);
            let mut u = exact(&x);
            for c in u.iter_mut().skip(nc) {
                *c = 0.0;
            }
            let mut e2 = 0.0;
            let mut u2 = 0.0;
            for c in 0..nc {
                e2 += (uh[c] - u[c]).powi(2);
                u2 += u[c] * u[c];
            }
            let (sh, s) = (scalar(&x, &uh), scalar(&x, &u));
            sums.error_sq += jxw * e2;
            sums.exact_sq += jxw * u2;
            sums.scalar_error_sq += jxw * (sh - s).powi(2);
            sums.scalar_exact_sq += jxw * s * s;
        }
    }
    Ok(sums)
}
