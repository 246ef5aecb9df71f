//! PDE terms: the pointwise [`crate::kernels`] bound to materials and loads, as
//! [`crate::assembly::VolumeTerm`] / [`crate::assembly::BoundaryTerm`] for the assembly
//! loops, plus the matching post-processing.
//!
//! Default quadrature degrees are exact on straight-sided cells: elasticity
//! 2 (order - 1) (at least 1), body force `order` for constant and 2 order for
//! position-dependent densities, facet loads 2 order. Every term has
//! `with_quadrature_degree` to override, and `on_field` to choose its displacement field.
//!
//! # Quasi-static Biot poroelasticity (Taylor-Hood: u P2, p P1 on the vertices)
//!
//! With fields `[u, p]` = `[Field::vector(dim, ..), Field::vertex_scalar(..)]` (the
//! poroelastic terms default to u = 0, p = 1; `on_fields(u, p)` changes that) and
//! `mat(cell) -> Poroelastic`:
//! - momentum (test u, N): [`Elasticity`] on `mat(c).drained()` (effective stress),
//!   [`BiotCoupling`] (-b p I), [`BodyForce::gravity`] with `mat(c).bulk_density()`,
//!   [`InitialStress`] (the in-situ state, so that the model starts in equilibrium);
//!   boundary [`Traction`] / [`Pressure`] (total traction). Enforced at t_{n+1}.
//! - fluid mass (test p, m^3/s): [`Storage`] ((p - p_n)/(M dt)), [`StrainRate`]
//!   (b (div u - div u_n)/dt), [`Darcy`] (theta-weighted flux), [`FluidSource`] (-Q);
//!   boundary [`FluidFlux`] (outward qbar); point sources by [`point_source_residual`].
//!
//! - preconditioning matrix only (test p): [`FixedStress`] (b^2/(K_dr dt), assembled as a
//!   vector: the lumped diagonal the driver adds to the p-p block), for the Schur-complement
//!   preconditioner of the `fieldsplit` preset.
//!
//! # Heat (T P1 on the vertices, field 2 by default)
//!
//! With fields `[u, p, T]` and `thermal(cell) -> Thermal` (the heat terms default to
//! u = 0, p = 1, T = 2; `on_fields(u, p, t)` changes that):
//! - energy (test T, W): [`HeatStorage`] (C (T - T_n)/dt), [`HeatConduction`]
//!   (theta-weighted lambda grad T), [`HeatAdvection`] (rho_w c_w q . grad T, coupling to p),
//!   [`Supg`] (the streamline-upwind stabilisation), [`HeatSource`] (-s); boundary
//!   [`HeatFlux`] (prescribed outward flux) and [`Convection`] (h (T - T_inf)); point
//!   sources by [`point_source_residual`] with the power.
//! - momentum: [`ThermalStrain`] (-K alpha_s (T - T0) I); fluid mass: [`ThermalPressurization`]
//!   (-beta_T (T - T_n)/dt).
//! - post-processing: [`cell_heat_flux`], [`cell_thermal_stress`].
//!
//! # Cracks (interface elements)
//!
//! [`CohesiveTraction`] (the cohesive law with its per-point history, contact and friction) and
//! its optional [`CohesiveViscosity`] (viscous regularization), [`LipPressure`] (a prescribed
//! fluid pressure pushing the lips apart) or [`FluidOnLips`] (the pore-pressure field pushing
//! them), and the crack channel's [`ChannelStorage`],
//! [`ChannelFlow`] (cubic law), [`CarterLeakOff`] and [`ChannelHeat`], for
//! [`crate::assembly::assemble_interface_residual`] / `assemble_interface_jacobian`.
//!
//! [`Storage`] and [`StrainRate`] need a [`crate::assembly::TimeLevel`] (state at t_n,
//! dt, theta) in `assemble_residual` / `assemble_jacobian`. The Biot system alone (no cracks,
//! no heat) is linear: one Newton step from any guess solves it. The Jacobian is not symmetric
//! as written (g2_up = -b I, g1_pu = (b/dt) I); multiplying the p rows by -dt symmetrises it.

mod biot_coupling;
mod body_force;
mod crack;
mod darcy;
mod elasticity;
mod fixed_stress;
mod fluid_flux;
mod fluid_source;
mod heat_advection;
mod heat_conduction;
mod heat_flux;
mod heat_source;
mod heat_storage;
mod initial_stress;
mod poroelastic_post;
mod storage;
mod strain_rate;
mod supg;
mod thermal_post;
mod thermal_pressurization;
mod thermal_strain;
mod traction;

pub use biot_coupling::BiotCoupling;
pub use body_force::BodyForce;
pub use crack::{
    ByFace, CarterLeakOff, ChannelFlow, ChannelHeat, ChannelStorage, CohesiveTraction,
    CohesiveViscosity, FluidOnLips, LipPressure,
};
pub use darcy::Darcy;
pub use elasticity::{cell_stress, Elasticity};
pub use fixed_stress::FixedStress;
pub use fluid_flux::FluidFlux;
pub use fluid_source::{point_source_residual, FluidSource};
pub use heat_advection::HeatAdvection;
pub use heat_conduction::HeatConduction;
pub use heat_flux::{Convection, HeatFlux};
pub use heat_source::HeatSource;
pub use heat_storage::HeatStorage;
pub use initial_stress::InitialStress;
pub use poroelastic_post::{cell_darcy_velocity, cell_poroelastic_stress, PoroelasticStress};
pub use storage::Storage;
pub use strain_rate::StrainRate;
pub use supg::Supg;
pub use thermal_post::{cell_heat_flux, cell_thermal_stress};
pub use thermal_pressurization::ThermalPressurization;
pub use thermal_strain::ThermalStrain;
pub use traction::{Pressure, Traction};

/// The fluid-law type of a term whose fluid does not depend on temperature (the default; see
/// [`Darcy::with_fluid`]).
pub type NoFluidLaw = fn(usize, f64) -> crate::materials::FluidState;

/// What every term is told besides its physics: the displacement field it tests (and, for
/// Jacobians, depends on) and an optional quadrature degree override.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
struct TermSetup {
    field: usize,
    degree: Option<usize>,
}

impl TermSetup {
    /// The quadrature degree: the override if any, else `default`.
    fn degree(&self, default: usize) -> usize {
        self.degree.unwrap_or(default)
    }
}

/// The builder methods of the terms, each of which has a member `setup: TermSetup`.
macro_rules! setup_builders {
    ($($term:ident),+) => {$(
        impl<F> $term<F> {
            /// Use field `field` as the displacement (the term's test field).
            pub fn on_field(mut self, field: usize) -> Self {
                self.setup.field = field;
                self
            }
            /// Override the quadrature degree.
            pub fn with_quadrature_degree(mut self, degree: usize) -> Self {
                self.setup.degree = Some(degree);
                self
            }
        }
    )+};
}

setup_builders!(BodyForce, Elasticity, Pressure, Traction);

/// The fields of a poroelastic term, displacement `u` and pressure `p` (default 0 and 1),
/// and an optional quadrature degree override.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
struct PoroSetup {
    u: usize,
    p: usize,
    degree: Option<usize>,
}

impl Default for PoroSetup {
    fn default() -> Self {
        PoroSetup {
            u: 0,
            p: 1,
            degree: None,
        }
    }
}

impl PoroSetup {
    /// The quadrature degree: the override if any, else `default`.
    fn degree(&self, default: usize) -> usize {
        self.degree.unwrap_or(default)
    }
}

/// The builder methods of the poroelastic terms, each of which has `setup: PoroSetup`.
macro_rules! poro_builders {
    ($($term:ident<$($g:ident),+>),+) => {$(
        impl<$($g),+> $term<$($g),+> {
            /// Use fields `u` (displacement) and `p` (pore pressure) of the assembly call.
            pub fn on_fields(mut self, u: usize, p: usize) -> Self {
                self.setup.u = u;
                self.setup.p = p;
                self
            }
            /// Override the quadrature degree.
            pub fn with_quadrature_degree(mut self, degree: usize) -> Self {
                self.setup.degree = Some(degree);
                self
            }
        }
    )+};
}

poro_builders!(
    BiotCoupling<F>,
    Darcy<F, L>,
    FixedStress<F>,
    FluidFlux<F>,
    FluidSource<F>,
    Storage<F>,
    StrainRate<F>
);

/// The fields of a heat or thermal-coupling term, displacement `u`, pressure `p` and
/// temperature `t` (default 0, 1 and 2), and an optional quadrature degree override.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
struct ThmSetup {
    u: usize,
    p: usize,
    t: usize,
    degree: Option<usize>,
}

impl Default for ThmSetup {
    fn default() -> Self {
        ThmSetup {
            u: 0,
            p: 1,
            t: 2,
            degree: None,
        }
    }
}

impl ThmSetup {
    /// The quadrature degree: the override if any, else `default`.
    fn degree(&self, default: usize) -> usize {
        self.degree.unwrap_or(default)
    }
}

/// The builder methods of the heat terms, each of which has `setup: ThmSetup`.
macro_rules! thm_builders {
    ($($term:ident<$($g:ident),+>),+) => {$(
        impl<$($g),+> $term<$($g),+> {
            /// Use fields `u`, `p` and `t` (temperature) of the assembly call.
            pub fn on_fields(mut self, u: usize, p: usize, t: usize) -> Self {
                self.setup = ThmSetup { u, p, t, ..self.setup };
                self
            }
            /// Override the quadrature degree.
            pub fn with_quadrature_degree(mut self, degree: usize) -> Self {
                self.setup.degree = Some(degree);
                self
            }
        }
    )+};
}

thm_builders!(
    HeatAdvection<M, L>,
    HeatConduction<M>,
    HeatFlux<F>,
    HeatSource<F>,
    HeatStorage<M>,
    Supg<M, H, S, L>,
    ThermalPressurization<M>,
    ThermalStrain<M>
);
