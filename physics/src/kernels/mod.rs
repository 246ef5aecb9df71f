//! Pointwise kernels in the PyLith `fekernels` style: pure functions of the field value
//! and gradient, the coordinates and the material at one quadrature point, one file per
//! PDE term.
//!
//! The weak form of a field with test function v is
//! `R = int( v . f0 + grad v : f1 ) + int_Gamma( v . f0_boundary )`, and the Jacobian
//! blocks are `g0 = df0/du`, `g1 = df0/d(grad u)`, `g2 = df1/du`, `g3 = df1/d(grad u)`.
//! Arrays are fixed 3-sized; in 2D only the leading 2 x 2 entries are used.
//!
//! Poroelasticity (u, p): the momentum balance has [`elasticity`] (effective stress),
//! [`biot_coupling`] (-b p I) and [`body_force`]; the fluid mass balance (1/s per unit
//! volume) has [`storage`], [`strain_rate`], [`darcy`], [`fluid_source`] and, on
//! boundaries, [`fluid_flux`].
//!
//! Heat (T, with the couplings of DESIGN.md s.3): the energy balance (W/m^3) has
//! [`heat_storage`], [`heat_conduction`], [`heat_advection`] (by the Darcy flux),
//! [`heat_source`], the [`supg`] stabilisation and, on boundaries, [`heat_flux`]
//! (prescribed and convective); the momentum balance gets [`thermal_strain`], the fluid
//! mass balance [`thermal_pressurization`].
//!
//! Crack (zero-thickness interface elements): [`cohesive`] (cohesive law, contact and
//! friction in the interface's local frame), [`crack_flow`] (cubic-law channel flow,
//! storage and Carter leak-off per unit crack area) and [`crack_heat`] (heat stored in and
//! advected by the channel's fluid, its thermal expansion).
//!
//! Index conventions (c, e: test and trial components; d, f: test and trial derivative
//! directions): `f1[c][d]`, `g1[c][e][f]`, `g2[c][e][d]`, `g3[c][e][d][f]`.

pub mod biot_coupling;
pub mod body_force;
pub mod cohesive;
pub mod crack_flow;
pub mod crack_heat;
pub mod darcy;
pub mod elasticity;
pub mod fixed_stress;
pub mod fluid_flux;
pub mod fluid_source;
pub mod heat_advection;
pub mod heat_conduction;
pub mod heat_flux;
pub mod heat_source;
pub mod heat_storage;
pub mod initial_stress;
pub mod storage;
pub mod strain_rate;
pub mod supg;
pub mod thermal_pressurization;
pub mod thermal_strain;
pub mod traction;

/// A 3-vector.
pub type Vector = [f64; 3];
/// A 3 x 3 tensor, `t[i][j]`.
pub type Tensor = [[f64; 3]; 3];
/// A fourth-order tensor `g3[c][e][d][f]`.
pub type Tangent = [[[[f64; 3]; 3]; 3]; 3];
