//! Post-processing of a poroelastic state: cell-averaged Darcy velocity, effective and
//! total stress.

use super::darcy::PointFluid;
use super::Elasticity;
use crate::assembly::{cell_averages, CellSet, DofValues, Field, PostError};
use crate::fe::CellKind;
use crate::kernels::{darcy, elasticity, Tensor};
use crate::materials::{Elastic, FluidAt, Poroelastic};

/// Cell-averaged stresses of a poroelastic state (Pa, full 3 x 3; sigma_zz of plane strain
/// included), the in-situ state included.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct PoroelasticStress {
    /// Effective (Biot) stress sigma_0 + b p_0 I + C : eps(u) on the drained moduli.
    pub effective: Tensor,
    /// Total stress sigma_0 + C : eps(u) - b (p - p_0) I.
    pub total: Tensor,
    /// Mean pore pressure p over the cell.
    pub pressure: f64,
}

fn to_tensor(v: &[f64]) -> Tensor {
    [[v[0], v[1], v[2]], [v[3], v[4], v[5]], [v[6], v[7], v[8]]]
}

/// Cell averages of the effective and total stress of the displacement `fields[u_field]`
/// and pressure `fields[p_field]` at `state`, JxW-weighted over the quadrature points of
/// degree [`Elasticity::default_degree`], on the in-situ state `in_situ(cell, x) -> (sigma_0,
/// p_0)` of [`super::InitialStress`] (total stress and pore pressure, Pa; `None`: none). One
/// entry per cell of `set.cells`.
pub fn cell_poroelastic_stress<V, M, S>(
    set: &CellSet<'_>,
    fields: &[Field<'_>],
    u_field: usize,
    p_field: usize,
    state: &V,
    material: M,
    in_situ: Option<S>,
) -> Result<Vec<PoroelasticStress>, PostError>
where
    V: DofValues + ?Sized,
    M: Fn(usize) -> Poroelastic,
    S: Fn(usize, &[f64; 3]) -> (Tensor, f64),
{
    let degree = |k: CellKind| Elasticity::<fn(usize) -> Elastic>::default_degree(k);
    let avg = cell_averages::<19, _, _>(set, fields, state, &degree, |cell, p| {
        let m = material(cell);
        let s = elasticity::stress(p.dim, &m.drained(), &p.fields[u_field].grad);
        let (s0, p0) = in_situ
            .as_ref()
            .map_or(([[0.0; 3]; 3], 0.0), |f| f(cell, &p.x));
        let pr = p.fields[p_field].value[0];
        let mut v = [0.0; 19];
        for i in 0..3 {
            for j in 0..3 {
                let on_diagonal = if i == j { m.biot() } else { 0.0 };
                v[3 * i + j] = s0[i][j] + on_diagonal * p0 + s[i][j];
                v[9 + 3 * i + j] = v[3 * i + j] - on_diagonal * pr;
            }
        }
        v[18] = pr;
        v
    })?;
    Ok(avg
        .into_iter()
        .map(|v| PoroelasticStress {
            effective: to_tensor(&v[..9]),
            total: to_tensor(&v[9..18]),
            pressure: v[18],
        })
        .collect())
}

/// Cell averages of the Darcy velocity q = -(k/mu_w)(grad p - rho_w g) (m/s) of the
/// pressure `fields[p_field]` at `state`, with gravity `gravity` (m/s^2). One vector per
/// cell of `set.cells` (zero beyond the dimension). With `fluid` = (temperature field,
/// law(cell, T)), mu_w and rho_w follow the temperature as in [`super::Darcy::with_fluid`].
pub fn cell_darcy_velocity<V, M>(
    set: &CellSet<'_>,
    fields: &[Field<'_>],
    p_field: usize,
    state: &V,
    material: M,
    gravity: [f64; 3],
    fluid: Option<(usize, FluidAt<'_>)>,
) -> Result<Vec<[f64; 3]>, PostError>
where
    V: DofValues + ?Sized,
    M: Fn(usize) -> Poroelastic,
{
    cell_averages::<3, _, _>(set, fields, state, &|k: CellKind| k.order(), |cell, p| {
        let m = material(cell);
        let at = fluid.map(|(t, law)| law(cell, p.fields[t].value[0]));
        let f = PointFluid::new(m.mobility(), m.fluid_density(), at);
        darcy::velocity(
            p.dim,
            &f.mobility,
            &p.fields[p_field].grad[0],
            f.density,
            &gravity,
        )
    })
}
