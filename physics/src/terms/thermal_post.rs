//! Post-processing of a temperature field: cell-averaged conductive heat flux and the
//! isotropic thermal stress.

use crate::assembly::{cell_averages, CellSet, DofValues, Field, PostError};
use crate::fe::CellKind;
use crate::kernels::{heat_conduction, thermal_strain};
use crate::materials::Thermal;

/// Cell averages of the conductive heat flux -lambda grad T (W/m^2) of `fields[t_field]` at
/// `state`. One vector per cell of `set.cells` (zero beyond the dimension).
pub fn cell_heat_flux<V, M>(
    set: &CellSet<'_>,
    fields: &[Field<'_>],
    t_field: usize,
    state: &V,
    material: M,
) -> Result<Vec<[f64; 3]>, PostError>
where
    V: DofValues + ?Sized,
    M: Fn(usize) -> Thermal,
{
    cell_averages::<3, _, _>(set, fields, state, &|k: CellKind| k.order(), |cell, p| {
        heat_conduction::heat_flux(
            p.dim,
            material(cell).conductivity(),
            &p.fields[t_field].grad[0],
        )
    })
}

/// Cell averages of the thermal part of the effective (and total) stress,
/// -K alpha_s (T - T0) (Pa, on the diagonal), of `fields[t_field]` at `state` with the
/// stress-free temperature `t0` (K). One value per cell of `set.cells`.
pub fn cell_thermal_stress<V, M>(
    set: &CellSet<'_>,
    fields: &[Field<'_>],
    t_field: usize,
    state: &V,
    material: M,
    t0: f64,
) -> Result<Vec<f64>, PostError>
where
    V: DofValues + ?Sized,
    M: Fn(usize) -> Thermal,
{
    let avg = cell_averages::<1, _, _>(set, fields, state, &|k: CellKind| k.order(), |cell, p| {
        let k_alpha = material(cell).stress_coefficient();
        [thermal_strain::f1_u(p.dim, k_alpha, p.fields[t_field].value[0], t0)[0][0]]
    })?;
    Ok(avg.into_iter().map(|v| v[0]).collect())
}
