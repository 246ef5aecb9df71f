//! Quasi-static linear elasticity: `int grad v : sigma(u)`, materials per cell.

use super::TermSetup;
use crate::assembly::{
    cell_averages, CellSet, Couplings, DofValues, Field, Point, PointJacobian, PointResidual,
    PostError, VolumeTerm,
};
use crate::fe::CellKind;
use crate::kernels::{elasticity, Tensor};
use crate::materials::Elastic;

/// The stress divergence term of the momentum balance, f1 = sigma(grad u), g3 = C.
/// `material(cell)` gives the cell's material (e.g. by its physical group); 2D is plane
/// strain.
pub struct Elasticity<M> {
    material: M,
    pub(super) setup: TermSetup,
}

impl<M: Fn(usize) -> Elastic> Elasticity<M> {
    /// Elasticity on displacement field 0.
    pub fn new(material: M) -> Self {
        Elasticity {
            material,
            setup: TermSetup::default(),
        }
    }
    /// Default degree on `kind`: 2 (order - 1), at least 1 (exact stiffness on
    /// straight-sided cells).
    pub fn default_degree(kind: CellKind) -> usize {
        (2 * (kind.order() - 1)).max(1)
    }
}

impl<M: Fn(usize) -> Elastic> VolumeTerm for Elasticity<M> {
    fn test_field(&self) -> usize {
        self.setup.field
    }
    fn quadrature_degree(&self, kind: CellKind) -> usize {
        self.setup.degree(Self::default_degree(kind))
    }
    fn residual(&self, cell: usize, p: &Point<'_>, r: &mut PointResidual) {
        let grad = &p.fields[self.setup.field].grad;
        let s = elasticity::f1(p.dim, &(self.material)(cell), grad);
        for i in 0..p.dim {
            for j in 0..p.dim {
                r.f1[i][j] += s[i][j];
            }
        }
    }
    fn couplings(&self, trial: usize) -> Couplings {
        if trial == self.setup.field {
            Couplings::G3
        } else {
            Couplings::NONE
        }
    }
    fn jacobian(&self, cell: usize, trial: usize, p: &Point<'_>, j: &mut PointJacobian) {
        if trial != self.setup.field {
            return;
        }
        let g = elasticity::g3(p.dim, &(self.material)(cell));
        for c in 0..p.dim {
            for e in 0..p.dim {
                for d in 0..p.dim {
                    for f in 0..p.dim {
                        j.g3[c][e][d][f] += g[c][e][d][f];
                    }
                }
            }
        }
    }
}

/// Cell-averaged Cauchy stress (Pa), full 3 x 3 (with sigma_zz of plane strain), of the
/// displacement `fields[u_field]` at `state`: the JxW-weighted mean over the cell's
/// quadrature points of degree [`Elasticity::default_degree`]. One tensor per cell of
/// `set.cells`. Von Mises: [`crate::kernels::elasticity::von_mises`].
pub fn cell_stress<V, M>(
    set: &CellSet<'_>,
    fields: &[Field<'_>],
    u_field: usize,
    state: &V,
    material: M,
) -> Result<Vec<Tensor>, PostError>
where
    V: DofValues + ?Sized,
    M: Fn(usize) -> Elastic,
{
    let degree = |k: CellKind| Elasticity::<M>::default_degree(k);
    let avg = cell_averages::<9, _, _>(set, fields, state, &degree, |cell, p| {
        let s = elasticity::stress(p.dim, &material(cell), &p.fields[u_field].grad);
        let mut v = [0.0; 9];
        for i in 0..3 {
            for j in 0..3 {
                v[3 * i + j] = s[i][j];
            }
        }
        v
    })?;
    Ok(avg
        .into_iter()
        .map(|v| [[v[0], v[1], v[2]], [v[3], v[4], v[5]], [v[6], v[7], v[8]]])
        .collect())
}
