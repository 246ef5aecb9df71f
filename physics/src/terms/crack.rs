//! Crack terms on the interface elements ([`crate::assembly::InterfaceTerm`]): the cohesive law
//! of [`crate::kernels::cohesive`] with its history, the fluid pressure on the lips (prescribed,
//! or the pore-pressure field), and the crack-channel storage and cubic-law flow of
//! [`crate::kernels::crack_flow`] on the shared pressure field.

use crate::assembly::{InterfaceJacobian, InterfacePoint, InterfaceResidual, InterfaceTerm};
use crate::kernels::cohesive::{response, CohesiveHistory};
use crate::kernels::{crack_flow, crack_heat};
use crate::materials::{CohesiveLaw, FluidLaw};

/// An interface term that differs by material: each interface element takes the term of its
/// material (the bulk material on its '+' side), e.g. the contact penalty of its own Young's
/// modulus or the fluid of its own pores.
pub struct ByFace<'a, T> {
    /// The term of each material.
    pub terms: Vec<T>,
    /// The material of each interface element (an index into `terms`).
    pub material: &'a [usize],
}

impl<T> ByFace<'_, T> {
    /// The term of interface element `face`.
    pub fn of(&self, face: usize) -> &T {
        &self.terms[self.material[face]]
    }
}

impl<T: InterfaceTerm> InterfaceTerm for ByFace<'_, T> {
    fn residual(&self, p: &InterfacePoint, r: &mut InterfaceResidual) {
        self.of(p.face).residual(p, r)
    }
    fn jacobian(&self, p: &InterfacePoint, j: &mut InterfaceJacobian) {
        self.of(p.face).jacobian(p, j)
    }
}

/// The cohesive traction (and contact with friction when the lips close) of `law`, from the
/// history of the last accepted step at each interface point (`history[face * n_points + q]`).
pub struct CohesiveTraction<'a> {
    law: &'a CohesiveLaw,
    history: &'a [CohesiveHistory],
}

impl<'a> CohesiveTraction<'a> {
    /// The term; `history` holds one entry per quadrature point of every interface element.
    pub fn new(law: &'a CohesiveLaw, history: &'a [CohesiveHistory]) -> Self {
        CohesiveTraction { law, history }
    }

    fn at(&self, p: &InterfacePoint) -> crate::kernels::cohesive::CohesiveResponse {
        let h = &self.history[p.face * p.n_points + p.q];
        response(self.law, p.now.jump, h)
    }
}

impl InterfaceTerm for CohesiveTraction<'_> {
    fn residual(&self, p: &InterfacePoint, r: &mut InterfaceResidual) {
        for (r, t) in r.traction.iter_mut().zip(self.at(p).traction) {
            *r += t;
        }
    }
    fn jacobian(&self, p: &InterfacePoint, j: &mut InterfaceJacobian) {
        let k = self.at(p).tangent;
        for (row, k) in j.traction_jump.iter_mut().zip(k) {
            for (j, k) in row.iter_mut().zip(k) {
                *j += k;
            }
        }
    }
}

/// Viscous regularization of the cohesive law (Gao and Bower 2004): a traction
/// eta (delta - delta_n)/dt (Pa) resisting the rate of every component of the local jump, with
/// eta = zeta sigma_t/d_c for a regularization time zeta (s). Its tangent eta/dt outweighs the
/// softening's -sigma_t/d_c once dt < zeta, so that a step cut short enough converges where the
/// softening would snap a point open; at a jump rate v it adds zeta (v/d_c) sigma_t, negligible
/// when the jump changes slowly against d_c/zeta. Adds nothing in a stationary assembly.
#[derive(Copy, Clone, Debug)]
pub struct CohesiveViscosity {
    /// eta (Pa s/m).
    pub eta: f64,
}

impl InterfaceTerm for CohesiveViscosity {
    fn residual(&self, p: &InterfacePoint, r: &mut InterfaceResidual) {
        if let Some((prev, step)) = p.previous {
            for i in 0..3 {
                r.traction[i] += self.eta * (p.now.jump[i] - prev.jump[i]) / step.dt();
            }
        }
    }
    fn jacobian(&self, p: &InterfacePoint, j: &mut InterfaceJacobian) {
        if let Some((_, step)) = p.previous {
            for i in 0..3 {
                j.traction_jump[i][i] += self.eta / step.dt();
            }
        }
    }
}

/// A fluid pressure on both lips, t_n = -p (Pa): prescribed by `pressure(x)`.
pub struct LipPressure<F> {
    pressure: F,
}

impl<F: Fn(&[f64; 3]) -> f64> LipPressure<F> {
    /// The prescribed pressure (Pa) at x (m).
    pub fn prescribed(pressure: F) -> Self {
        LipPressure { pressure }
    }
}

impl<F: Fn(&[f64; 3]) -> f64> InterfaceTerm for LipPressure<F> {
    fn residual(&self, p: &InterfacePoint, r: &mut InterfaceResidual) {
        r.traction[0] -= (self.pressure)(&p.x);
    }
    fn jacobian(&self, _p: &InterfacePoint, _j: &mut InterfaceJacobian) {}
}

/// The pore-pressure field pushing on both lips: t_n = -p (Pa), the crack fluid being the same
/// continuous pressure as the matrix's.
#[derive(Copy, Clone, Debug, Default)]
pub struct FluidOnLips;

impl InterfaceTerm for FluidOnLips {
    fn residual(&self, p: &InterfacePoint, r: &mut InterfaceResidual) {
        r.traction[0] -= p.now.pressure;
    }
    fn jacobian(&self, _p: &InterfacePoint, j: &mut InterfaceJacobian) {
        j.traction_p[0] -= 1.0;
    }
}

/// Fluid stored in the crack channel (m/s per unit crack area): the opening rate and the fluid
/// compressibility, (w - w_n)/dt + (w/K_w)(p - p_n)/dt ([`crate::kernels::crack_flow`]). Needs
/// the state at t_n (a transient assembly); adds nothing in a stationary one.
#[derive(Copy, Clone, Debug)]
pub struct ChannelStorage {
    /// Fluid bulk modulus K_w (Pa).
    pub fluid_modulus: f64,
}

impl InterfaceTerm for ChannelStorage {
    fn residual(&self, p: &InterfacePoint, r: &mut InterfaceResidual) {
        if let Some((prev, step)) = p.previous {
            let (now, dt) = (p.now, step.dt());
            r.f0 += crack_flow::f0_storage(
                now.opening(),
                prev.opening(),
                now.pressure,
                prev.pressure,
                self.fluid_modulus,
                dt,
            );
        }
    }
    fn jacobian(&self, p: &InterfacePoint, j: &mut InterfaceJacobian) {
        if let Some((prev, step)) = p.previous {
            let (now, dt, k) = (p.now, step.dt(), self.fluid_modulus);
            j.f0_jump[0] +=
                crack_flow::f0_storage_dw(now.opening(), now.pressure, prev.pressure, k, dt);
            j.f0_p += crack_flow::f0_storage_dp(now.opening(), k, dt);
        }
    }
}

/// Carter leak-off from the wetted crack faces (m/s per unit crack area, both faces): the volume
/// [`crack_flow::carter_volume`] lost over the step [t_n, t_{n+1}] = [`t - dt`, `t`] divided by
/// dt, from the time `exposed[face]` (s) each interface element was split, times the wetted
/// fraction min(max(w, 0)/w_wet, 1): a shut, dry face leaks nothing (were it to, the fluid it
/// loses would have to be sucked in through a closed channel). Adds nothing in a stationary
/// assembly.
#[derive(Copy, Clone, Debug)]
pub struct CarterLeakOff<'a> {
    /// Leak-off coefficient C_L (m/s^(1/2)).
    pub coefficient: f64,
    /// The opening from which a face counts as wetted (m), > 0.
    pub wet_opening: f64,
    /// The station t_{n+1} (s).
    pub t: f64,
    /// The time each interface element was split (s), by element.
    pub exposed: &'a [f64],
}

impl CarterLeakOff<'_> {
    /// The leak-off rate of a fully wetted face at `p` (m/s) and the step, if transient.
    fn rate(&self, p: &InterfacePoint) -> Option<f64> {
        p.previous.map(|(_, step)| {
            let dt = step.dt();
            let t0 = self.exposed[p.face];
            crack_flow::carter_volume(self.coefficient, self.t - dt, self.t, t0) / dt
        })
    }
}

impl InterfaceTerm for CarterLeakOff<'_> {
    fn residual(&self, p: &InterfacePoint, r: &mut InterfaceResidual) {
        if let Some(rate) = self.rate(p) {
            r.f0 += rate * (p.now.opening() / self.wet_opening).clamp(0.0, 1.0);
        }
    }
    fn jacobian(&self, p: &InterfacePoint, j: &mut InterfaceJacobian) {
        if let Some(rate) = self.rate(p) {
            let w = p.now.opening();
            if w > 0.0 && w < self.wet_opening {
                j.f0_jump[0] += rate / self.wet_opening;
            }
        }
    }
}

/// Flow along the crack channel by the cubic law (m^2/s): f1 = C(w) (theta grad_s p + (1 - theta)
/// grad_s p_n), C = max(w, w_min)^3/(12 mu_w) at t_{n+1} ([`crate::kernels::crack_flow`]), the
/// same conductivity along every direction of the crack plane. With a fluid law,
/// mu_w = mu_w(T) at the channel's temperature at t_{n+1}.
#[derive(Copy, Clone, Debug)]
pub struct ChannelFlow<'a> {
    /// Fluid viscosity mu_w (Pa s): the reference one of `fluid`, if given.
    pub viscosity: f64,
    /// Smallest aperture the channel conducts with (m), so that closed and fresh interface
    /// elements stay conductive.
    pub min_aperture: f64,
    /// mu_w(T), if the viscosity depends on temperature (needs a temperature field).
    pub fluid: Option<&'a FluidLaw>,
}

impl ChannelFlow<'_> {
    fn theta_and_previous(p: &InterfacePoint) -> (f64, [f64; 2]) {
        match p.previous {
            Some((prev, step)) => (step.theta(), prev.grad_p),
            None => (1.0, p.now.grad_p),
        }
    }

    /// The channel flux f1 = -Q (m^2/s) of the conductivity `c` (m^3/(Pa s)) at `p`.
    fn f1(c: f64, p: &InterfacePoint) -> [f64; 2] {
        let (theta, dp_n) = Self::theta_and_previous(p);
        let dp = p.now.grad_p;
        [0, 1].map(|i| crack_flow::f1(c, theta, dp[i], dp_n[i]))
    }

    /// The viscosity at `p` (Pa s) and d ln C / dT = -d ln mu_w / dT (1/K) of the
    /// conductivity C ~ 1/mu_w.
    fn viscosity(&self, p: &InterfacePoint) -> (f64, f64) {
        match self.fluid {
            None => (self.viscosity, 0.0),
            Some(law) => {
                let s = law.at(p.now.temperature);
                (
                    self.viscosity / s.mobility_scale,
                    s.d_mobility_scale / s.mobility_scale,
                )
            }
        }
    }
}

impl InterfaceTerm for ChannelFlow<'_> {
    fn residual(&self, p: &InterfacePoint, r: &mut InterfaceResidual) {
        let (mu, _) = self.viscosity(p);
        let c = crack_flow::conductivity(p.now.opening(), mu, self.min_aperture);
        for (r, f1) in r.f1.iter_mut().zip(Self::f1(c, p)) {
            *r += f1;
        }
    }
    fn jacobian(&self, p: &InterfacePoint, j: &mut InterfaceJacobian) {
        let (theta, _) = Self::theta_and_previous(p);
        let w = p.now.opening();
        let (mu, dlnc_dt) = self.viscosity(p);
        let c = crack_flow::conductivity(w, mu, self.min_aperture);
        let dc = crack_flow::conductivity_dw(w, mu, self.min_aperture);
        let (f1, df1_dw) = (Self::f1(c, p), Self::f1(dc, p));
        for i in 0..2 {
            j.f1_grad[i][i] += crack_flow::f1_dgrad(c, theta);
            j.f1_jump[i][0] += df1_dw[i];
            j.f1_t[i] += f1[i] * dlnc_dt;
        }
    }
}

/// Heat stored in and advected by the channel's fluid (W/m^2 per unit crack area), with the
/// channel flux of [`ChannelFlow`] ([`crate::kernels::crack_heat`]); and the fluid's thermal
/// expansion in the channel mass balance. Needs the state at t_n (adds nothing in a stationary
/// assembly) and a temperature field in the interface assembly.
#[derive(Copy, Clone, Debug)]
pub struct ChannelHeat<'a> {
    /// Fluid heat capacity rho_w c_w (J/(m^3 K)).
    pub fluid_heat_capacity: f64,
    /// Volumetric thermal expansion of the fluid alpha_w (1/K).
    pub fluid_expansion: f64,
    /// The channel's flow law.
    pub flow: ChannelFlow<'a>,
}

impl ChannelHeat<'_> {
    /// The channel flux Q (m^2/s) and the theta-weighted grad_s T (K/m) at `p`, with the state
    /// at t_n and the step.
    fn flux_and_gradient(&self, p: &InterfacePoint) -> Option<([f64; 2], [f64; 2])> {
        let (prev, step) = p.previous?;
        let theta = step.theta();
        let (mu, _) = self.flow.viscosity(p);
        let c = crack_flow::conductivity(p.now.opening(), mu, self.flow.min_aperture);
        let flux = ChannelFlow::f1(c, p).map(|f| -f);
        let (g, g_n) = (p.now.grad_t, prev.grad_t);
        Some((flux, [0, 1].map(|i| theta * g[i] + (1.0 - theta) * g_n[i])))
    }

    /// The fluid's thermal expansion in the channel mass balance at `p` (m/s, the f0 it adds;
    /// zero in a stationary assembly).
    pub fn expansion(&self, p: &InterfacePoint) -> f64 {
        match (p.previous, self.flux_and_gradient(p)) {
            (Some((prev, step)), Some((flux, grad_t))) => crack_heat::f0_expansion(
                self.fluid_expansion,
                p.now.opening(),
                p.now.temperature,
                prev.temperature,
                step.dt(),
                flux,
                grad_t,
            ),
            _ => 0.0,
        }
    }
}

impl InterfaceTerm for ChannelHeat<'_> {
    fn residual(&self, p: &InterfacePoint, r: &mut InterfaceResidual) {
        let (Some((prev, step)), Some((flux, grad_t))) = (p.previous, self.flux_and_gradient(p))
        else {
            return;
        };
        let (rc, t, t_n) = (
            self.fluid_heat_capacity,
            p.now.temperature,
            prev.temperature,
        );
        r.heat += crack_heat::f0_storage(rc, prev.opening(), t, t_n, step.dt())
            + crack_heat::f0_advection(rc, flux, grad_t);
        r.f0 += self.expansion(p);
    }
    fn jacobian(&self, p: &InterfacePoint, j: &mut InterfaceJacobian) {
        let Some((prev, step)) = p.previous else {
            return;
        };
        let Some((flux, grad_t)) = self.flux_and_gradient(p) else {
            return;
        };
        let (now, dt, theta) = (p.now, step.dt(), step.theta());
        let (rc, aw) = (self.fluid_heat_capacity, self.fluid_expansion);
        let ((mu, dlnc_dt), w_min, w) = (
            self.flow.viscosity(p),
            self.flow.min_aperture,
            now.opening(),
        );
        let c = crack_flow::conductivity(w, mu, w_min);
        let dc = crack_flow::conductivity_dw(w, mu, w_min);
        let dflux_dw = ChannelFlow::f1(dc, p).map(|f| -f);
        let rate = (now.temperature - prev.temperature) / dt;
        let wet = if w > 0.0 { 1.0 } else { 0.0 };
        // Q . grad_s T with Q's derivative `dq` (per component) in place of Q
        let along = |dq: [f64; 2]| dq[0] * grad_t[0] + dq[1] * grad_t[1];
        j.heat_jump[0] += along(dflux_dw.map(|q| rc * q));
        j.heat_t += rc * prev.opening().max(0.0) / dt + along(flux.map(|q| rc * q * dlnc_dt));
        j.f0_jump[0] += -aw * (wet * rate + along(dflux_dw));
        j.f0_t += -aw * (w.max(0.0) / dt + along(flux.map(|q| q * dlnc_dt)));
        for i in 0..2 {
            j.heat_t_grad[i] += rc * flux[i] * theta;
            j.heat_p_grad[i] += -rc * crack_flow::f1_dgrad(c, theta) * grad_t[i];
            // the expansion -alpha_w (w_+ (T - T_n)/dt + Q . grad_s T), Q = Q(w, grad_s p, T)
            j.f0_t_grad[i] += -aw * flux[i] * theta;
            j.f0_p_grad[i] += aw * crack_flow::f1_dgrad(c, theta) * grad_t[i];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::assembly::{
        assemble_interface_jacobian, assemble_interface_residual, CellDofs, DenseMatrix, Field,
        InterfaceFields, InterfaceQuadrature, InterfaceSet, Interleaved, TimeLevel, TimeStep,
    };
    use crate::fe::CellKind;
    use crate::materials::{CohesiveLaw, CohesiveParameters, Table};

    /// The vertex scalar of lip vertex n at DOF `first + n` (p: 12, T: 14).
    struct VDofs(usize);
    impl CellDofs for VDofs {
        fn cell_dofs(&self, _e: usize, nodes: &[usize], _nc: usize, dofs: &mut [usize]) {
            for (d, &n) in dofs.iter_mut().zip(nodes) {
                *d = self.0 + n;
            }
        }
    }

    /// The cohesive law of the tests: sigma_t 1 MPa, G_f 100 J/m^2 (d_c = 2e-4 m), beta 0.8,
    /// frictional contact without cohesion.
    fn test_law() -> CohesiveLaw {
        CohesiveLaw::new(CohesiveParameters {
            tensile_strength: 1e6,
            fracture_energy: 100.0,
            shear_fracture_energy: 100.0,
            mixed_mode_weight: 0.8,
            initial_opening: None,
            normal_penalty: 1e13,
            shear_penalty: 1e13,
            friction: 0.6,
            cohesion: 0.0,
        })
        .unwrap()
    }

    /// Every crack term: `law` from `history`, its viscous regularization (eta = 3e11 Pa s/m),
    /// the lip pressure, the channel's storage and cubic-law flow (1 mPa s, or the viscosity of
    /// `fluid`), Carter leak-off wetted from w = 5e-5 m on a face split at 0.5 s (the station at
    /// 1 s), and the channel's heat.
    struct AllTerms<'a> {
        cohesive: CohesiveTraction<'a>,
        viscous: CohesiveViscosity,
        storage: ChannelStorage,
        flow: ChannelFlow<'a>,
        leakoff: CarterLeakOff<'a>,
        heat: ChannelHeat<'a>,
    }

    impl<'a> AllTerms<'a> {
        fn new(
            law: &'a CohesiveLaw,
            history: &'a [CohesiveHistory],
            fluid: Option<&'a FluidLaw>,
        ) -> Self {
            let flow = ChannelFlow {
                viscosity: 1e-3,
                min_aperture: 1e-6,
                fluid,
            };
            AllTerms {
                cohesive: CohesiveTraction::new(law, history),
                viscous: CohesiveViscosity { eta: 3e11 },
                storage: ChannelStorage { fluid_modulus: 2e9 },
                flow,
                leakoff: CarterLeakOff {
                    coefficient: 1e-5,
                    wet_opening: 5e-5,
                    t: 1.0,
                    exposed: &[0.5],
                },
                heat: ChannelHeat {
                    fluid_heat_capacity: 4.2e6,
                    fluid_expansion: 2.1e-4,
                    flow,
                },
            }
        }

        fn list(&self) -> [&dyn InterfaceTerm; 7] {
            let s = self;
            [
                &s.cohesive,
                &s.viscous,
                &FluidOnLips,
                &s.storage,
                &s.flow,
                &s.leakoff,
                &s.heat,
            ]
        }
    }

    /// The crack terms together (cohesive softening and its viscous regularization, fluid on the
    /// lips, storage, cubic-law flow, Carter leak-off partly wetted, the channel's heat) on one
    /// tilted line3 element, with u, p and T: the assembled Jacobian is the derivative of the
    /// assembled residual.
    #[test]
    fn crack_terms_jacobian_matches_finite_differences() {
        check_crack_terms_jacobian(None);
    }

    /// The same with the viscosity falling linearly from 1.8 mPa s at 270 K to 0.2 mPa s at
    /// 400 K (one segment: the lip temperatures of 310 to 335 K stay clear of a kink).
    #[test]
    fn crack_terms_jacobian_with_viscosity_table_matches_finite_differences() {
        let table = Table::new("viscosity", vec![(270.0, 1.8e-3), (400.0, 0.2e-3)]).unwrap();
        check_crack_terms_jacobian(Some(&FluidLaw::new(1e-3, 1000.0, Some(table), None)));
    }

    /// Requirement (3D cracks): the crack terms are written for jumps with two slip
    /// components and gradients with two components along the crack plane. At one point with
    /// all of them non-zero (cohesive softening, Carter leak-off partly wetted, the viscosity of
    /// a table, Crank-Nicolson), every derivative the terms report is the derivative of the
    /// residual they add, and the ones they do not report are 0: central differences, steps
    /// and tolerance as in the assembled test above.
    #[test]
    fn crack_terms_are_written_for_three_dimensional_jumps() {
        use crate::assembly::{InterfacePoint, InterfaceState};
        let law = test_law();
        let table = Table::new("viscosity", vec![(270.0, 1.8e-3), (400.0, 0.2e-3)]).unwrap();
        let fluid = FluidLaw::new(1e-3, 1000.0, Some(table), None);
        let history = [law.fresh_history()];
        let all = AllTerms::new(&law, &history, Some(&fluid));
        let terms = all.list();
        // x = [jump (3), p, grad_p (2), T, grad_T (2)]
        let state = |x: &[f64; 9]| InterfaceState {
            jump: [x[0], x[1], x[2]],
            pressure: x[3],
            grad_p: [x[4], x[5]],
            temperature: x[6],
            grad_t: [x[7], x[8]],
        };
        let previous = state(&[3e-5, 0.5e-5, -1e-5, 1e6, 1e5, 2e5, 335.0, 10.0, 5.0]);
        let point = |x: &[f64; 9]| InterfacePoint {
            face: 0,
            q: 0,
            n_points: 1,
            x: [0.0; 3],
            jxw: 1.0,
            frame: [[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
            now: state(x),
            previous: Some((previous, TimeStep::new(0.1, 0.5).unwrap())),
        };
        // r = [traction (3), f0, f1 (2), heat]
        let residual = |x: &[f64; 9]| {
            let mut r = InterfaceResidual::default();
            for t in &terms {
                t.residual(&point(x), &mut r);
            }
            let [t0, t1, t2] = r.traction;
            [t0, t1, t2, r.f0, r.f1[0], r.f1[1], r.heat]
        };
        let x = [4e-5, 1e-5, -2e-5, 2e6, 3e5, -4e5, 330.0, 50.0, -20.0];
        let mut j = InterfaceJacobian::default();
        for t in &terms {
            t.jacobian(&point(&x), &mut j);
        }
        let mut k = [[0.0; 9]; 7];
        for i in 0..3 {
            k[i][..3].copy_from_slice(&j.traction_jump[i]);
            k[i][3] = j.traction_p[i];
        }
        k[3][..3].copy_from_slice(&j.f0_jump);
        (k[3][3], k[3][6]) = (j.f0_p, j.f0_t);
        k[3][4..6].copy_from_slice(&j.f0_p_grad);
        k[3][7..].copy_from_slice(&j.f0_t_grad);
        for i in 0..2 {
            k[4 + i][..3].copy_from_slice(&j.f1_jump[i]);
            k[4 + i][4..6].copy_from_slice(&j.f1_grad[i]);
            k[4 + i][6] = j.f1_t[i];
        }
        k[6][..3].copy_from_slice(&j.heat_jump);
        k[6][4..6].copy_from_slice(&j.heat_p_grad);
        k[6][6] = j.heat_t;
        k[6][7..].copy_from_slice(&j.heat_t_grad);
        let steps = [1e-10, 1e-10, 1e-10, 1.0, 1.0, 1.0, 1e-3, 1e-3, 1e-3];
        for (col, h) in steps.into_iter().enumerate() {
            let (mut xp, mut xm) = (x, x);
            xp[col] += h;
            xm[col] -= h;
            let (rp, rm) = (residual(&xp), residual(&xm));
            for row in 0..7 {
                let fd = (rp[row] - rm[row]) / (2.0 * h);
                // each row's largest entry scaled to the step of its column
                let scale = (0..9)
                    .map(|c| (k[row][c] * steps[c]).abs())
                    .fold(0.0, f64::max)
                    / h;
                assert!(
                    (fd - k[row][col]).abs() <= 1e-6 * scale,
                    "row {row} col {col}: fd {fd:e} analytic {:e}",
                    k[row][col]
                );
            }
        }
    }

    fn check_crack_terms_jacobian(fluid: Option<&FluidLaw>) {
        let (a, b, m) = ([0.1, 0.2, 0.0], [0.7, 0.5, 0.0], [0.4, 0.35, 0.0]);
        let coords = vec![a, b, m, a, b, m];
        let law = test_law();
        let history = vec![law.fresh_history(); 3];
        let all = AllTerms::new(&law, &history, fluid);
        let terms = all.list();
        // openings of 2e-5 .. 6e-5 m (softening branch: d_c = 2e-4 m), along the normal: the
        // points at 2e-5 and 4e-5 m on the leak-off's wetting ramp, the one at 6e-5 m not
        let l = (0.45f64).sqrt();
        let n = [-0.3 / l, 0.6 / l];
        const N: usize = 16;
        let mut state = vec![0.0; N];
        for (k, w) in [2e-5, 6e-5, 4e-5].iter().enumerate() {
            state[2 * k] = w * n[0] + 1e-6;
            state[2 * k + 1] = w * n[1];
        }
        state[12] = 2e6;
        state[13] = 1.5e6;
        state[14] = 330.0;
        state[15] = 310.0;
        let mut prev = vec![0.0; N];
        prev[12] = 1e6;
        prev[13] = 1e6;
        prev[14] = 335.0;
        prev[15] = 320.0;
        let tl = || {
            Some(TimeLevel::new(
                &prev,
                TimeStep::backward_euler(0.1).unwrap(),
            ))
        };
        let set = InterfaceSet {
            coords: &coords,
            kind: CellKind::Line3,
            plus: &[0, 1, 2],
            minus: &[3, 4, 5],
            faces: &[0],
            quadrature: InterfaceQuadrature::NewtonCotes,
        };
        let (pdofs, tdofs) = (VDofs(12), VDofs(14));
        let fields = InterfaceFields {
            u: Field::vector(2, &Interleaved),
            p: Some(Field::vertex_scalar(&pdofs)),
            t: Some(Field::vertex_scalar(&tdofs)),
        };
        let r = |x: &Vec<f64>| {
            let mut r = vec![0.0; N];
            assemble_interface_residual(&set, fields, x, tl(), &terms, &mut r).unwrap();
            r
        };
        let mut k = DenseMatrix::zeros(N, N);
        assemble_interface_jacobian(&set, fields, &state, tl(), &terms, &mut k).unwrap();
        for col in 0..N {
            // steps small against the openings (1e-10 m of >= 2e-5 m: no branch change), the
            // pressures (1 Pa of 1e6 Pa) and temperatures (1e-3 K); central differences of
            // smooth branches leave truncation ~ h^2 |R'''| far below 1e-6 of each row's
            // largest entry
            let h = match col {
                0..12 => 1e-10,
                12 | 13 => 1.0,
                _ => 1e-3,
            };
            let (mut xp, mut xm) = (state.clone(), state.clone());
            xp[col] += h;
            xm[col] -= h;
            let (rp, rm) = (r(&xp), r(&xm));
            for row in 0..N {
                let fd = (rp[row] - rm[row]) / (2.0 * h);
                let scale = (0..N).map(|c| k.get(row, c).abs()).fold(0.0, f64::max);
                assert!(
                    (fd - k.get(row, col)).abs() <= 1e-6 * scale,
                    "row {row} col {col}: fd {fd:e} analytic {:e}",
                    k.get(row, col)
                );
            }
        }
    }
}
