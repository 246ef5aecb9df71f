//! Cohesive law of a zero-thickness interface element at one quadrature point, in the
//! interface's local frame (DESIGN.md section 3): extrinsic Camacho-Ortiz mixed-mode
//! linear softening with a stiff initial branch, penalty contact and Coulomb friction
//! with return mapping. The parameters are [`CohesiveLaw`].
//!
//! # Conventions (the assembly relies on them)
//!
//! - Local jump `delta = [w, s1, s2]` (m): w = `[[u]] . n` the opening (positive when the
//!   lips separate), s = (s1, s2) = (`[[u]] . t1`, `[[u]] . t2`) the slip vector in the
//!   crack plane (s2 = 0 in 2D), with the jump `[[u]] = u+ - u-` and n pointing from the
//!   '-' lip to the '+' lip.
//! - Traction `t = [t_n, t_s1, t_s2]` (Pa) is the cohesive traction RESISTING the jump: an
//!   opening w > 0 gives t_n >= 0 (tension), a slip s gives t_s along s. The assembly
//!   adds +t on the '+' lip and -t on the '-' lip to the internal force (residual
//!   R = internal - external); the fluid pressure is a separate term.
//! - `tangent[i][j] = d t_i / d delta_j` (Pa/m) enters the Jacobian with a plus sign. It
//!   is symmetric positive (semi)definite on the initial, unloading and contact-stick
//!   branches, symmetric indefinite on the softening branch, zero once separated, and
//!   not symmetric on the friction-slip branch (non-associated Coulomb friction).
//! - History ([`CohesiveHistory`]) is read, never written: [`response`] returns the
//!   updated history, which the caller stores only when the step is accepted.
//!
//! # Branches
//!
//! With sigma_t, G_f, G_II, beta, d_c = 2 G_f / sigma_t, d0, k_n, k_s, mu_f, c_f of
//! [`CohesiveLaw`], the envelope T(d) = sigma_t (1 - d/d_c) (0 for d >= d_c) and
//! d_max from the history:
//!
//! - Open lips (w >= 0), effective opening d = sqrt(beta^2 |s|^2 + w^2), mixity
//!   m = beta^2 |s|^2 / d^2 (0 at delta = 0), and the opening that counts on the mode I
//!   envelope, d' = gamma(m) d with gamma = G_f / (G_f + (G_II - G_f) m)
//!   ([`CohesiveLaw::mode_factor`]; gamma = 1 when G_II = G_f): a separation at a fixed m ends
//!   at d = d_c / gamma and works G_f / gamma.
//!   - [`CohesiveBranch::Separated`]: d_max >= d_c, or d' >= d_c: t = 0, tangent 0.
//!   - [`CohesiveBranch::Loading`]: d_max <= d' < d_c: t = (T(d')/d) [w, beta^2 s], with
//!     the exact tangent (T(d')/d) diag(1, beta^2, beta^2) + g0 (d(T(d')/d)/d delta)^T,
//!     g0 = [w, beta^2 s]: symmetric when G_II = G_f, not otherwise.
//!   - [`CohesiveBranch::Unloading`] (d' < d_max, damaged) and [`CohesiveBranch::Initial`]
//!     (d' < d_max = d0, intact: the stiff first-loading branch that regularises the
//!     extrinsic law): the secant to the origin in d' with the damage frozen,
//!     t = k gamma [w, beta^2 s], k = T(d_max)/d_max, with the tangent
//!     k gamma diag(1, beta^2, beta^2) plus k g0 (d gamma/d delta)^T. Bounded as delta -> 0,
//!     and delta = 0 is regular (t = 0, the mode I secant).
//!
//!   The updated history has d_max = max(d_max, d') and d_max_shear grown by m times the
//!   growth of min(d_max, d_c) (for [`CohesiveLaw::dissipated`]). The plastic slip (a vector in the
//!   crack plane) is RESET to the current slip s while the lips are open: separated lips
//!   carry no stick-spring memory, so when they touch again they stick where they touch
//!   (keeping the old value would load the stick spring with all the slip made while open
//!   and put the closing lips straight onto the friction limit).
//! - Closed lips (w < 0; contact replaces the cohesive normal secant): t_n = k_n w
//!   (< 0, compression). The shear traction is the bond's plus friction,
//!   t_s = t_s^b + t_s^f:
//!   - the bond as if the lips were at w = 0: t_s^b and its tangent are those of the open
//!     law at [0, s] (so the effective opening is beta |s|; 0 once separated), and the
//!     history takes its d_max: slip under compression damages the bond as it does at
//!     w = 0, and nothing jumps at closure;
//!   - Coulomb friction on the trial t_s* = k_s (s - s_p) with the limit
//!     F = mu_f |t_n| + c_f (1 - D), D the damage of the updated history (the cohesion of
//!     a natural fracture degrades as the bond softens):
//!     - [`CohesiveBranch::Stick`]: |t_s*| <= F: t_s^f = t_s*, d t_s^f/ds = k_s I.
//!     - [`CohesiveBranch::Slip`]: |t_s*| > F: the radial return t_s^f = F m along
//!       m = t_s*/|t_s*|, updated plastic slip s_p = s - t_s^f / k_s,
//!       d t_s^f/dw = -mu_f k_n m (d|t_n|/dw = -k_n for w < 0) and
//!       d t_s^f/ds = (F/|t_s*|) k_s (I - m m^T): no stiffness along m, and none at all in
//!       2D, where m = +-1.
//!
//! Both tractions are continuous through w = 0 when c_f = 0 (the hydraulic-fracture case):
//! t_n is 0 from both sides, and F = 0 at w = 0, so t_s is the bond's on both sides. The
//! normal stiffness jumps from the open branch's to k_n (a kink, not a jump; continuous
//! for an intact interface when k_n = [`CohesiveLaw::initial_stiffness`]). A cohesion
//! c_f > 0 makes t_s jump by up to c_f (1 - D) at closure. A residual that jumps where the
//! lips touch would stall Newton for lips held near w = 0 (by fluid suction ahead of a
//! viscous tip, for one).
//!
//! Damage (-): D = (d_max - d0)/(d_c - d0) clamped to [0, 1], of the updated history
//! ([`CohesiveLaw::damage`]).
//!
//! The law is isotropic in the crack plane: rotating s (and s_p) about n rotates t_s and
//! leaves t_n, d_max and the branch unchanged. In 2D (s2 = 0) every s2 component of the
//! response is 0, and the s1 arithmetic is that of a scalar slip.

use crate::materials::CohesiveLaw;

/// History of one interface quadrature point (stored by the caller, updated only on an
/// accepted step).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct CohesiveHistory {
    /// Largest effective opening reached d_max (m); d0 for an intact point
    /// ([`CohesiveLaw::fresh_history`]). Fully separated when d_max >= d_c
    /// ([`CohesiveLaw::is_separated`]). Values below d0 (or NaN) are read as d0.
    pub d_max: f64,
    /// Plastic slip s_p (m): the slip (along t1, t2) at which the contact stick spring is
    /// unstressed.
    pub slip_plastic: [f64; 2],
    /// The part of d_max (up to d_c) grown in shear, the integral of the mixity m over
    /// d d_max (m): what the dissipated energy needs when G_II differs from G_f (0 otherwise
    /// unused).
    pub d_max_shear: f64,
}

/// Which branch of the law [`response`] used.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum CohesiveBranch {
    /// Open, intact, below d0: stiff secant of the first loading.
    Initial,
    /// Open, on the softening envelope (d >= d_max): damage grows.
    Loading,
    /// Open, below d_max after some softening: secant to the origin.
    Unloading,
    /// Open, fully separated (d_max >= d_c or d >= d_c): no traction.
    Separated,
    /// Closed, penalty contact, sticking.
    Stick,
    /// Closed, penalty contact, sliding at the friction limit.
    Slip,
}

/// What [`response`] returns.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct CohesiveResponse {
    /// Traction resisting the jump [t_n, t_s1, t_s2] (Pa).
    pub traction: [f64; 3],
    /// Consistent tangent `tangent[i][j] = d traction[i] / d delta[j]` (Pa/m).
    pub tangent: [[f64; 3]; 3],
    /// Updated history, to be stored if (and only if) the step is accepted.
    pub history: CohesiveHistory,
    /// Damage D (-) of the updated history, 0 intact .. 1 fully separated.
    pub damage: f64,
    /// The branch used.
    pub branch: CohesiveBranch,
}

/// The cohesive traction, its tangent and the updated history for the jump
/// `delta = [w, s1, s2]` (m) and the committed history `history`. Pure: see the module
/// documentation for the branches and conventions.
pub fn response(law: &CohesiveLaw, delta: [f64; 3], history: &CohesiveHistory) -> CohesiveResponse {
    let [w, s1, s2] = delta;
    let s = [s1, s2];
    // A history below d0 (or NaN) is read as intact.
    let d_max = history.d_max.max(law.initial_opening());
    if w < 0.0 {
        contact(
            law,
            w,
            s,
            (d_max, history.d_max_shear),
            history.slip_plastic,
        )
    } else {
        open(law, w, s, (d_max, history.d_max_shear))
    }
}

/// |s| (m) of a slip in the crack plane (exactly |s1| when s2 = 0).
fn norm(s: [f64; 2]) -> f64 {
    s[0].hypot(s[1])
}

/// Open lips (w >= 0), from the history's (d_max, d_max_shear).
fn open(
    law: &CohesiveLaw,
    w: f64,
    s: [f64; 2],
    (d_max, d_max_shear): (f64, f64),
) -> CohesiveResponse {
    let beta = law.mixed_mode_weight();
    let beta2 = beta * beta;
    let (sigma_t, d_c) = (law.tensile_strength(), law.critical_opening());
    // hypot: no overflow for large finite jumps.
    let d = (beta * norm(s)).hypot(w);
    let g0 = [w, beta2 * s[0], beta2 * s[1]];
    // the mixity m and d gamma / d delta = gamma'(m) dm/d delta, with
    // dm/d delta = 2 (beta^2 [0, s] - m g0) / d^2 (0 at delta = 0)
    let (m, dm) = if d > 0.0 {
        let m = (beta * norm(s) / d).powi(2);
        let dm = [0, 1, 2].map(|i| 2.0 * ((if i > 0 { g0[i] } else { 0.0 }) - m * g0[i]) / (d * d));
        (m, dm)
    } else {
        (0.0, [0.0; 3])
    };
    let (gamma, dg) = law.mode_factor(m);
    let dgamma = dm.map(|x| dg * x);
    let dh = gamma * d;
    let grown = dh.min(d_c) - d_max.min(d_c);
    let history = CohesiveHistory {
        d_max: d_max.max(dh),
        slip_plastic: s,
        d_max_shear: d_max_shear + m * grown.max(0.0),
    };
    let damage = law.damage(&history);
    let done = |traction, tangent, branch| CohesiveResponse {
        traction,
        tangent,
        history,
        damage,
        branch,
    };
    // t = f g0 and its tangent f diag(1, beta^2, beta^2) + g0 df^T with
    // df = -c g0 + e: the part in c computed once per pair, exactly symmetric
    let secant = |f: f64, c: f64, e: [f64; 3]| {
        let diagonal = [f, f * beta2, f * beta2];
        let mut tangent = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..=i {
                let sym = -c * g0[i] * g0[j];
                tangent[i][j] = sym + g0[i] * e[j];
                tangent[j][i] = sym + g0[j] * e[i];
            }
            tangent[i][i] += diagonal[i];
        }
        (g0.map(|g| f * g), tangent)
    };
    if d_max >= d_c || dh >= d_c {
        done([0.0; 3], [[0.0; 3]; 3], CohesiveBranch::Separated)
    } else if dh >= d_max {
        // d' >= d_max >= d0 > 0: f = T(gamma d)/d = sigma_t (1/d - gamma/d_c)
        let f = sigma_t * (1.0 / d - gamma / d_c);
        let c = sigma_t / (d * d * d);
        let (traction, tangent) = secant(f, c, dgamma.map(|x| -sigma_t * x / d_c));
        done(traction, tangent, CohesiveBranch::Loading)
    } else {
        let k = law.envelope(d_max) / d_max;
        let branch = if d_max > law.initial_opening() {
            CohesiveBranch::Unloading
        } else {
            CohesiveBranch::Initial
        };
        let (traction, tangent) = secant(k * gamma, 0.0, dgamma.map(|x| k * x));
        done(traction, tangent, branch)
    }
}

/// Closed lips (w < 0): penalty contact, the bond's shear resistance and Coulomb friction.
fn contact(
    law: &CohesiveLaw,
    w: f64,
    s: [f64; 2],
    d_max: (f64, f64),
    slip_plastic: [f64; 2],
) -> CohesiveResponse {
    let (k_n, k_s, mu_f) = (law.normal_penalty(), law.shear_penalty(), law.friction());
    // The bond as at w = 0: its shear traction, tangent and (shear) damage, so that t_s and the
    // history are continuous through closure. It is 0 once the bond is separated.
    let bond = open(law, 0.0, s, d_max);
    let mut history = CohesiveHistory {
        slip_plastic,
        ..bond.history
    };
    let damage = law.damage(&history);
    let t_n = k_n * w;
    // |t_n| = -t_n for w < 0.
    let limit = -mu_f * t_n + law.cohesion() * (1.0 - damage);
    let trial = [0, 1].map(|i| k_s * (s[i] - slip_plastic[i]));
    let magnitude = norm(trial);
    // d t_s^f / d[w, s1, s2], by shear component
    let (friction, d_fric, branch) = if magnitude <= limit {
        let d_fric = [[0.0, k_s, 0.0], [0.0, 0.0, k_s]];
        (trial, d_fric, CohesiveBranch::Stick)
    } else {
        // the radial return onto the limit, along m = t_s*/|t_s*| (|t_s*| > F >= 0)
        let m = trial.map(|t| t / magnitude);
        let t_s = m.map(|m| m * limit);
        history.slip_plastic = [0, 1].map(|i| s[i] - t_s[i] / k_s);
        let k = limit / magnitude * k_s;
        let d_fric = [0, 1].map(|i| {
            let mut row = [-mu_f * k_n * m[i], 0.0, 0.0];
            for j in 0..2 {
                let delta = if i == j { 1.0 } else { 0.0 };
                row[1 + j] = k * (delta - m[i] * m[j]);
            }
            row
        });
        (t_s, d_fric, CohesiveBranch::Slip)
    };
    let mut tangent = [[k_n, 0.0, 0.0], [0.0; 3], [0.0; 3]];
    for i in 0..2 {
        for j in 0..3 {
            tangent[1 + i][j] = bond.tangent[1 + i][j] + d_fric[i][j];
        }
    }
    CohesiveResponse {
        traction: [
            t_n,
            bond.traction[1] + friction[0],
            bond.traction[2] + friction[1],
        ],
        tangent,
        history,
        damage,
        branch,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::materials::CohesiveParameters;

    // sigma_t = 1 MPa, G_f = 100 J/m^2: d_c = 2e-4 m, d0 = 2e-7 m, T(d0)/d0 ~ 5e12 Pa/m.
    fn params() -> CohesiveParameters {
        CohesiveParameters {
            tensile_strength: 1e6,
            fracture_energy: 100.0,
            shear_fracture_energy: 100.0,
            mixed_mode_weight: 0.8,
            initial_opening: None,
            normal_penalty: 5e12,
            shear_penalty: 2e12,
            friction: 0.6,
            cohesion: 1e5,
        }
    }

    fn law() -> CohesiveLaw {
        CohesiveLaw::new(params()).unwrap()
    }

    fn hist(d_max: f64, slip_plastic: f64) -> CohesiveHistory {
        CohesiveHistory {
            d_max,
            slip_plastic: [slip_plastic, 0.0],
            d_max_shear: 0.0,
        }
    }

    /// A jump [w, s] of 2D, in the crack plane's first direction.
    fn d3(delta: [f64; 2]) -> [f64; 3] {
        [delta[0], delta[1], 0.0]
    }

    /// The response to the 2D jump `delta`.
    fn resp(law: &CohesiveLaw, delta: [f64; 2], h: &CohesiveHistory) -> CohesiveResponse {
        response(law, d3(delta), h)
    }

    /// Central differences of the traction in delta with the history fixed.
    fn fd_tangent(
        law: &CohesiveLaw,
        delta: [f64; 3],
        h0: &CohesiveHistory,
        h: f64,
    ) -> [[f64; 3]; 3] {
        let mut k = [[0.0; 3]; 3];
        for j in 0..3 {
            let (mut a, mut b) = (delta, delta);
            a[j] += h;
            b[j] -= h;
            let (ta, tb) = (response(law, a, h0).traction, response(law, b, h0).traction);
            for i in 0..3 {
                k[i][j] = (ta[i] - tb[i]) / (2.0 * h);
            }
        }
        k
    }

    /// Check the tangent against central differences in all three jump components (also
    /// out of the plane of a 2D jump): the branch must be `branch` at delta and at the
    /// perturbed points, and |fd - K| <= tol * scale entrywise.
    fn check_tangent(
        law: &CohesiveLaw,
        delta: [f64; 3],
        h0: &CohesiveHistory,
        h: f64,
        branch: CohesiveBranch,
        tol: f64,
        scale: f64,
    ) {
        let r = response(law, delta, h0);
        assert_eq!(r.branch, branch, "at {delta:?}");
        for j in 0..3 {
            for sgn in [-1.0, 1.0] {
                let mut p = delta;
                p[j] += sgn * h;
                assert_eq!(response(law, p, h0).branch, branch, "perturbed {p:?}");
            }
        }
        let fd = fd_tangent(law, delta, h0, h);
        for i in 0..3 {
            for j in 0..3 {
                assert!(
                    (fd[i][j] - r.tangent[i][j]).abs() <= tol * scale,
                    "{branch:?} at {delta:?}: tangent[{i}][{j}] = {:e}, fd {:e}",
                    r.tangent[i][j],
                    fd[i][j]
                );
            }
        }
    }

    fn max_abs(k: &[[f64; 3]; 3]) -> f64 {
        k.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()))
    }

    #[test]
    fn tangent_softening_branch_mixed_mode() {
        // The loading branch is smooth (C-infinity in delta). With h = 1e-6 d, the
        // truncation error of the central difference is ~ (h/d)^2 = 1e-12 relative to
        // the tangent scale sigma_t/d; rounding is ~ eps |t| / h = 2e-16 * 1e6 / 1e-10
        // ~ 2 Pa/m against entries ~ sigma_t/d = 1e10 Pa/m (2e-10 relative). A tolerance
        // of 1e-7 of the largest entry leaves a margin of ~ 500.
        let law = law();
        let beta = law.mixed_mode_weight();
        for d in [5e-7, 1e-5, 1e-4, 1.9e-4] {
            for phi in [0.0f64, 0.3, 0.8, 1.2, -0.5, -1.3] {
                let delta = [d * phi.cos(), d * phi.sin() / beta];
                let h0 = law.fresh_history();
                let k = resp(&law, delta, &h0).tangent;
                check_tangent(
                    &law,
                    d3(delta),
                    &h0,
                    1e-6 * d,
                    CohesiveBranch::Loading,
                    1e-7,
                    max_abs(&k),
                );
                // Also from a damaged history below d.
                let h1 = hist(0.5 * d, 0.0);
                check_tangent(
                    &law,
                    d3(delta),
                    &h1,
                    1e-6 * d,
                    CohesiveBranch::Loading,
                    1e-7,
                    max_abs(&k),
                );
                // Softening: symmetric and not positive definite (the determinant or a
                // diagonal entry is negative).
                assert_eq!(k[0][1], k[1][0]);
                let det = k[0][0] * k[1][1] - k[0][1] * k[1][0];
                assert!(det < 0.0 || k[0][0] < 0.0 || k[1][1] < 0.0, "{k:?}");
            }
        }
    }

    #[test]
    fn tangent_secant_branches() {
        // Secant branches are linear in delta: central differences are exact up to
        // rounding ~ eps |t| / h; with h = 1e-6 |delta| this is ~ 2e-10 of the secant
        // stiffness k = |t| / |delta|: tolerance 1e-8 of k.
        let law = law();
        let beta = law.mixed_mode_weight();
        // Initial stiff branch: d < d0 with a fresh history.
        let d0 = law.initial_opening();
        for phi in [0.0f64, 0.4, -1.0] {
            let d = 0.5 * d0;
            let delta = [d * phi.cos(), d * phi.sin() / beta];
            let h0 = law.fresh_history();
            let k = law.initial_stiffness();
            check_tangent(
                &law,
                d3(delta),
                &h0,
                1e-6 * d,
                CohesiveBranch::Initial,
                1e-8,
                k,
            );
            let r = resp(&law, delta, &h0);
            let ks = beta * beta * k;
            assert_eq!(r.tangent, [[k, 0.0, 0.0], [0.0, ks, 0.0], [0.0, 0.0, ks]]);
            assert_eq!(r.history.d_max, d0);
            assert_eq!(r.damage, 0.0);
        }
        // Unloading: d < d_max, d_max in (d0, d_c).
        let h1 = hist(1e-4, 0.0);
        let k = law.envelope(1e-4) / 1e-4;
        for phi in [0.0f64, 0.7, -0.2] {
            let d = 4e-5;
            let delta = [d * phi.cos(), d * phi.sin() / beta];
            check_tangent(
                &law,
                d3(delta),
                &h1,
                1e-6 * d,
                CohesiveBranch::Unloading,
                1e-8,
                k,
            );
            let r = resp(&law, delta, &h1);
            assert_eq!(r.history, hist(1e-4, delta[1]));
            assert!(r.tangent[0][0] > 0.0 && r.tangent[1][1] > 0.0 && r.tangent[0][1] == 0.0);
        }
    }

    /// The work of the traction along the jumps `path` (m), the history moved on at each
    /// jump as an accepted state would (trapezoids), and the history at the end.
    fn work_along(
        law: &CohesiveLaw,
        path: &[[f64; 3]],
        mut h: CohesiveHistory,
    ) -> (f64, CohesiveHistory) {
        let mut work = 0.0;
        let mut last = response(law, path[0], &h);
        for pair in path.windows(2) {
            let r = response(law, pair[1], &h);
            for i in 0..3 {
                work += 0.5 * (last.traction[i] + r.traction[i]) * (pair[1][i] - pair[0][i]);
            }
            h = r.history;
            last = r;
        }
        (work, h)
    }

    /// `n` equal steps from `a` to `b` (m), both included.
    fn segment(a: [f64; 3], b: [f64; 3], n: usize) -> Vec<[f64; 3]> {
        (0..=n)
            .map(|k| {
                let t = k as f64 / n as f64;
                [0, 1, 2].map(|i| a[i] + t * (b[i] - a[i]))
            })
            .collect()
    }

    #[test]
    fn a_mode_ii_energy_of_its_own_sets_the_work_of_separation_at_every_mixity() {
        // Requirement (interfaces with mode I and mode II fracture energies): with G_II = 4 G_f
        // and 0.3 G_f,
        // - the tangent is the derivative of the traction on every open branch at every mixity,
        //   also with a 3D slip (central differences; the mixity makes the secant branches
        //   nonlinear: tolerance 1e-7 of the largest entry, as for the softening branch);
        // - a separation at a fixed mixity m works (G_f + (G_II - G_f) m) less the corner the
        //   stiff first branch cuts off, (1 + (G_II/G_f - 1) m) times the mode I separation work
        //   (trapezoids of 2e4 steps: 1e-4 at the kinks), and the history's dissipated energy is
        //   that work (1e-9: the same sum in closed form);
        // - a path that opens in mode I to half of d_c, closes, and separates in pure shear works
        //   the mode I energy of the first half and the mode II energy of the rest, which the
        //   dissipated energy reports (1e-3).
        for ratio in [4.0, 0.3] {
            let law = CohesiveLaw::new(CohesiveParameters {
                shear_fracture_energy: ratio * 100.0,
                ..params()
            })
            .unwrap();
            let (beta, d0, d_c) = (
                law.mixed_mode_weight(),
                law.initial_opening(),
                law.critical_opening(),
            );
            for (phi, psi) in [
                (0.0f64, 0.0f64),
                (0.3, 0.0),
                (0.8, 0.0),
                (1.2, 0.0),
                (-0.5, 0.0),
                (1.5, 0.0),
                (0.7, 1.1),
            ] {
                let m = phi.sin().powi(2);
                let (gamma, _) = law.mode_factor(m);
                let dir = [
                    phi.cos(),
                    phi.sin() * psi.cos() / beta,
                    phi.sin() * psi.sin() / beta,
                ];
                let at = |d: f64| dir.map(|x| x * d);
                for (dh, h0, branch) in [
                    (1e-5, law.fresh_history(), CohesiveBranch::Loading),
                    (1.9e-4, hist(5e-5, 0.0), CohesiveBranch::Loading),
                    (4e-5, hist(1e-4, 0.0), CohesiveBranch::Unloading),
                    (0.5 * d0, law.fresh_history(), CohesiveBranch::Initial),
                ] {
                    let delta = at(dh / gamma);
                    let k = response(&law, delta, &h0).tangent;
                    let h = 1e-6 * dh / gamma;
                    check_tangent(&law, delta, &h0, h, branch, 1e-7, max_abs(&k));
                }
            }
            let mode_one = law.separation_work();
            for (m, dir) in [
                (0.0, [1.0, 0.0, 0.0]),
                (0.5, [1.0, 1.0 / beta, 0.0]),
                (1.0, [0.0, 1.0 / beta, 0.0]),
            ] {
                let (gamma, _) = law.mode_factor(m);
                let d_end = 1.1 * d_c / gamma;
                let norm =
                    (dir[0] * dir[0] + beta * beta * (dir[1] * dir[1] + dir[2] * dir[2])).sqrt();
                let end = dir.map(|x| x * d_end / norm);
                let (work, h) =
                    work_along(&law, &segment([0.0; 3], end, 20_000), law.fresh_history());
                let want = mode_one * (1.0 + (ratio - 1.0) * m);
                assert!(
                    ((work - want) / want).abs() < 1e-4,
                    "G_II/G_f {ratio}, m {m}: work {work} against {want} J/m^2"
                );
                assert!(law.is_separated(&h));
                let dissipated = law.dissipated(&h);
                assert!(
                    ((dissipated - want) / want).abs() < 1e-9,
                    "G_II/G_f {ratio}, m {m}: dissipated {dissipated} against {want} J/m^2"
                );
            }
            let half = [0.5 * d_c, 0.0, 0.0];
            let mut path = segment([0.0; 3], half, 20_000);
            path.extend(segment(half, [0.0; 3], 20_000));
            path.extend(segment(
                [0.0; 3],
                [0.0, 1.1 * ratio * d_c / beta, 0.0],
                40_000,
            ));
            let (work, h) = work_along(&law, &path, law.fresh_history());
            let sigma_t = law.tensile_strength();
            let want = 0.5 * sigma_t * (0.5 * d_c - d0) + ratio * 0.5 * sigma_t * 0.5 * d_c;
            assert!(
                ((work - want) / want).abs() < 1e-3,
                "G_II/G_f {ratio}: work {work} against {want} J/m^2"
            );
            let dissipated = law.dissipated(&h);
            assert!(
                ((dissipated - want) / want).abs() < 1e-3,
                "G_II/G_f {ratio}: dissipated {dissipated} against {want} J/m^2"
            );
        }
    }

    #[test]
    fn tangent_separated_branch() {
        // t = 0 identically: the differences are exactly 0 (tolerance 0).
        let law = law();
        for (delta, h0) in [
            ([3e-4, 1e-5], law.fresh_history()), // loading past d_c
            ([1e-6, -2e-6], hist(2.5e-4, 0.0)),  // broken, small reopening
            ([0.0, 1e-3], hist(2e-4, 0.0)),      // exactly d_c reached before
        ] {
            let r = resp(&law, delta, &h0);
            assert_eq!(r.traction, [0.0; 3]);
            assert_eq!(r.damage, 1.0);
            assert!(law.is_separated(&r.history));
            if delta[0] > 0.0 {
                check_tangent(
                    &law,
                    d3(delta),
                    &h0,
                    1e-9,
                    CohesiveBranch::Separated,
                    0.0,
                    1.0,
                );
            }
        }
    }

    #[test]
    fn tangent_contact_stick_and_slip() {
        // Both contact branches are affine in the plane of a 2D jump (the damage is frozen):
        // central differences exact up to rounding ~ eps |t| / h = 2e-16 * 1e6 / 1e-10 = 2 Pa/m
        // against k_n = 5e12 Pa/m: tolerance 1e-9 of k_n. Out of that plane (along s2) the
        // radial return of the slip branch curves: truncation ~ (k_s h / |t_s*|)^2 of
        // F k_s / |t_s*| <= (2e12 * 1e-10 / 1e6)^2 * 6e11 = 2.4e4 Pa/m for the smallest trial
        // |t_s*| = 1e6 Pa below: tolerance 1e-8 of k_n (5e4 Pa/m) on that branch.
        const SLIP_TOL: f64 = 1e-8;
        // Friction alone: a separated bond (no bond shear, D = 1 so no cohesion).
        let law = law();
        let k_n = law.normal_penalty();
        let h0 = hist(law.critical_opening(), 0.0);
        // w = -1e-7: |t_n| = 5e5 Pa, F = 0.6 * 5e5 = 3e5 Pa; stick below
        // |s - s_p| = F / k_s = 1.5e-7 m.
        for s in [0.0, 1e-7, -1.2e-7] {
            check_tangent(
                &law,
                d3([-1e-7, s]),
                &h0,
                1e-10,
                CohesiveBranch::Stick,
                1e-9,
                k_n,
            );
            let r = resp(&law, [-1e-7, s], &h0);
            assert!((r.traction[0] + 5e5).abs() < 1e-9);
            assert!((r.traction[1] - 2e12 * s).abs() < 1e-9);
            let k_s = law.shear_penalty();
            assert_eq!(
                r.tangent,
                [[k_n, 0.0, 0.0], [0.0, k_s, 0.0], [0.0, 0.0, k_s]]
            );
            assert_eq!(r.history, h0);
        }
        for s in [5e-7, -5e-7, 1e-3] {
            check_tangent(
                &law,
                d3([-1e-7, s]),
                &h0,
                1e-10,
                CohesiveBranch::Slip,
                SLIP_TOL,
                k_n,
            );
            let r = resp(&law, [-1e-7, s], &h0);
            // d t_s / dw = -mu_f k_n sign(t_s*): more compression (w down), more friction.
            assert_eq!(r.tangent[1][0], -0.6 * k_n * s.signum());
            assert_eq!(r.tangent[1][1], 0.0);
        }
        // With a plastic slip and damage in the history.
        let h1 = hist(1e-4, 3e-7);
        check_tangent(
            &law,
            d3([-2e-7, 4e-7]),
            &h1,
            1e-10,
            CohesiveBranch::Stick,
            1e-9,
            k_n,
        );
        check_tangent(
            &law,
            d3([-2e-7, 1e-6]),
            &h1,
            1e-10,
            CohesiveBranch::Slip,
            SLIP_TOL,
            k_n,
        );
        check_tangent(
            &law,
            d3([-2e-7, -1e-6]),
            &h1,
            1e-10,
            CohesiveBranch::Slip,
            SLIP_TOL,
            k_n,
        );
    }

    /// Work of the proportional path delta = lambda dir up to the effective opening
    /// `d_end`, accepting every step (trapezoid rule on a grid through d0 and d_c: exact
    /// for the piecewise-linear traction).
    fn proportional_work(law: &CohesiveLaw, dir: [f64; 2], d_end: f64) -> f64 {
        let beta = law.mixed_mode_weight();
        let d_dir = (beta * dir[1]).hypot(dir[0]);
        let (l0, lc) = (
            law.initial_opening() / d_dir,
            law.critical_opening() / d_dir,
        );
        let mut grid: Vec<f64> = (0..=10).map(|i| l0 * i as f64 / 10.0).collect();
        grid.extend((1..=2000).map(|i| l0 + (lc - l0) * i as f64 / 2000.0));
        let l_end = d_end / d_dir;
        if l_end > lc {
            grid.extend((1..=100).map(|i| lc + (l_end - lc) * i as f64 / 100.0));
        }
        let mut h = law.fresh_history();
        let (mut work, mut t_prev, mut l_prev) = (0.0, [0.0; 3], 0.0);
        for &l in &grid {
            let r = resp(law, [l * dir[0], l * dir[1]], &h);
            if l > lc {
                assert_eq!(r.traction, [0.0; 3]);
                assert_eq!(r.branch, CohesiveBranch::Separated);
            }
            h = r.history;
            let dl = l - l_prev;
            let t_mean = [
                0.5 * (t_prev[0] + r.traction[0]),
                0.5 * (t_prev[1] + r.traction[1]),
            ];
            work += (t_mean[0] * dir[0] + t_mean[1] * dir[1]) * dl;
            (t_prev, l_prev) = (r.traction, l);
        }
        work
    }

    #[test]
    fn separation_work_is_the_fracture_energy_less_the_regularisation_triangle() {
        // Monotonic opening from 0 to d_c: secant triangle 0..d0 up to T(d0) plus the
        // envelope d0..d_c: W = d_c T(d0)/2 = G_f - sigma_t d0 / 2 (the secant cuts the
        // triangle sigma_t d0 / 2 off the envelope extended to d = 0).
        let law = law();
        let expected = law.fracture_energy() - 0.5 * law.tensile_strength() * law.initial_opening();
        assert!((law.separation_work() - expected).abs() < 1e-12 * expected);
        let w = proportional_work(&law, [1.0, 0.0], law.critical_opening());
        assert!((w - expected).abs() < 1e-6 * expected, "{w} vs {expected}");
        // Past d_c nothing more is dissipated.
        let w = proportional_work(&law, [1.0, 0.0], 1.5 * law.critical_opening());
        assert!((w - expected).abs() < 1e-6 * expected, "{w} vs {expected}");
        // Any proportional mixed-mode path: t . d delta = T(d) dd, the same work.
        for dir in [[1.0, 1.0], [0.3, -1.0], [1e-3, 1.0]] {
            let w = proportional_work(&law, dir, law.critical_opening());
            assert!(
                (w - expected).abs() < 1e-6 * expected,
                "{dir:?}: {w} vs {expected}"
            );
        }
        // Pure shear at w = 0 exactly (the open branch): also G_f - sigma_t d0 / 2.
        let w = proportional_work(&law, [0.0, 1.0], law.critical_opening());
        assert!((w - expected).abs() < 1e-6 * expected, "{w} vs {expected}");
    }

    #[test]
    fn unloading_goes_to_the_origin_and_reloading_rejoins_the_envelope() {
        let law = law();
        let beta2 = law.mixed_mode_weight().powi(2);
        let dir = [0.8, 0.5];
        let d_dir = (0.8f64 * 0.8 + beta2 * 0.25).sqrt();
        // Load to d = 1e-4.
        let l_max = 1e-4 / d_dir;
        let at = |l: f64| [l * dir[0], l * dir[1]];
        let r = resp(&law, at(l_max), &law.fresh_history());
        assert_eq!(r.branch, CohesiveBranch::Loading);
        let h = r.history;
        assert!((h.d_max - 1e-4).abs() < 1e-18);
        let t_max = r.traction;
        // Envelope: |(t_n, t_s / beta)| = T(d).
        let t_eff = t_max[0].hypot(t_max[1] / law.mixed_mode_weight());
        assert!((t_eff - law.envelope(1e-4)).abs() < 1e-9 * t_eff);
        // Unload: t proportional to delta with d_max frozen, down to 0 at the origin.
        for frac in [0.9, 0.5, 0.1, 1e-6, 0.0] {
            let r = resp(&law, at(frac * l_max), &h);
            assert_eq!(r.branch, CohesiveBranch::Unloading);
            assert_eq!(r.history.d_max, h.d_max);
            for i in 0..2 {
                assert!((r.traction[i] - frac * t_max[i]).abs() <= 1e-9 * t_max[0].abs());
            }
            assert!(r
                .traction
                .iter()
                .chain(r.tangent.iter().flatten())
                .all(|v| v.is_finite()));
        }
        assert_eq!(resp(&law, [0.0, 0.0], &h).traction, [0.0; 3]);
        assert_eq!(
            resp(&law, [0.0, 0.0], &law.fresh_history()).traction,
            [0.0; 3]
        );
        // Accept an unloaded state, then reload: the secant, reaching the envelope at
        // d_max (both branches agree there), then the envelope with d_max growing.
        let h_unloaded = resp(&law, at(0.2 * l_max), &h).history;
        assert_eq!(h_unloaded.d_max, h.d_max);
        let below = resp(&law, at(l_max * (1.0 - 1e-9)), &h_unloaded);
        assert_eq!(below.branch, CohesiveBranch::Unloading);
        let on = resp(&law, at(l_max), &h_unloaded);
        assert_eq!(on.branch, CohesiveBranch::Loading);
        for i in 0..2 {
            assert!((below.traction[i] - t_max[i]).abs() < 1e-8 * t_max[0]);
            assert!((on.traction[i] - t_max[i]).abs() < 1e-9 * t_max[0]);
        }
        let beyond = resp(&law, at(1.2 * l_max), &on.history);
        assert_eq!(beyond.branch, CohesiveBranch::Loading);
        let t_eff = beyond.traction[0].hypot(beyond.traction[1] / law.mixed_mode_weight());
        assert!((t_eff - law.envelope(1.2e-4)).abs() < 1e-9 * t_eff);
        assert!((beyond.history.d_max - 1.2e-4).abs() < 1e-18);
        assert!(beyond.damage > on.damage && on.damage > 0.0);
    }

    #[test]
    fn history_is_returned_not_mutated() {
        let law = law();
        let h = law.fresh_history();
        let copy = h;
        let r1 = resp(&law, [1e-5, 2e-6], &h);
        let r2 = resp(&law, [1e-5, 2e-6], &h);
        assert_eq!(h, copy);
        assert_eq!(r1, r2, "pure: same input, same output");
        assert!(r1.history.d_max > h.d_max);
        // A state that has not been accepted leaves no trace: the same trial from the
        // committed history gives the same answer after another trial.
        let _ = resp(&law, [1.5e-4, 0.0], &h);
        assert_eq!(resp(&law, [1e-5, 2e-6], &h), r1);
        // A history below d0 (or NaN) reads as intact.
        for d in [0.0, -1.0, f64::NAN] {
            let r = resp(&law, [1e-8, 0.0], &hist(d, 0.0));
            assert_eq!(r.branch, CohesiveBranch::Initial);
            assert_eq!(r.history.d_max, law.initial_opening());
        }
    }

    #[test]
    fn beta_zero_is_pure_normal() {
        let mut p = params();
        p.mixed_mode_weight = 0.0;
        let law0 = CohesiveLaw::new(p).unwrap();
        let h = law0.fresh_history();
        for (w, s) in [(1e-5, 3e-5), (1e-7, -1e-4), (1.5e-4, 1.0)] {
            let a = resp(&law0, [w, s], &h);
            let b = resp(&law0, [w, 0.0], &h);
            assert_eq!(a.traction[1], 0.0);
            assert_eq!(a.traction[0], b.traction[0]);
            assert_eq!(a.tangent[0][0], b.tangent[0][0]);
            assert_eq!(
                [a.tangent[0][1], a.tangent[1][0], a.tangent[1][1]],
                [0.0; 3]
            );
            assert_eq!(a.history.d_max, b.history.d_max);
        }
        // The mode-I law: t_n = T(w) on loading.
        let r = resp(&law0, [1e-4, 5e-5], &h);
        assert!((r.traction[0] - law0.envelope(1e-4)).abs() < 1e-9);
        // Contact still has friction.
        let r = resp(&law0, [-1e-7, 1e-3], &h);
        assert_eq!(r.branch, CohesiveBranch::Slip);
    }

    #[test]
    fn friction_stick_slip_and_plastic_slip_accumulation() {
        let mut p = params();
        p.cohesion = 0.0;
        let law = CohesiveLaw::new(p).unwrap();
        let (k_n, k_s) = (law.normal_penalty(), law.shear_penalty());
        let w = -2e-7;
        let t_n = k_n * w; // -1e6 Pa
        let limit = 0.6 * t_n.abs(); // 6e5 Pa: stick up to |s - s_p| = 3e-7 m

        // Friction alone: a separated bond.
        let h0 = hist(law.critical_opening(), 0.0);
        // Stick below the limit.
        let r = resp(&law, [w, 2.9e-7], &h0);
        assert_eq!(r.branch, CohesiveBranch::Stick);
        assert!((r.traction[1] - k_s * 2.9e-7).abs() < 1e-6);
        assert!(r.traction[1] < limit);
        assert_eq!(r.traction[0], t_n);
        // Slip beyond: t_s = mu_f |t_n|.
        let r1 = resp(&law, [w, 5e-7], &h0);
        assert_eq!(r1.branch, CohesiveBranch::Slip);
        assert!((r1.traction[1] - limit).abs() < 1e-6);
        let sp1 = 5e-7 - limit / k_s; // 2e-7
        assert!((r1.history.slip_plastic[0] - sp1).abs() < 1e-20);
        // Second call from the accepted history: more slip accumulates.
        let r2 = resp(&law, [w, 9e-7], &r1.history);
        assert_eq!(r2.branch, CohesiveBranch::Slip);
        assert!((r2.traction[1] - limit).abs() < 1e-6);
        let sp2 = 9e-7 - limit / k_s; // 6e-7
        assert!((r2.history.slip_plastic[0] - sp2).abs() < 1e-20);
        // Reversal: elastic unloading (stick) first ...
        let r3 = resp(&law, [w, 8e-7], &r2.history);
        assert_eq!(r3.branch, CohesiveBranch::Stick);
        assert!((r3.traction[1] - k_s * (8e-7 - sp2)).abs() < 1e-6);
        assert_eq!(r3.history.slip_plastic, r2.history.slip_plastic);
        // ... then reverse slip at -mu_f |t_n|, the plastic slip decreasing.
        let r4 = resp(&law, [w, 0.0], &r3.history);
        assert_eq!(r4.branch, CohesiveBranch::Slip);
        assert!((r4.traction[1] + limit).abs() < 1e-6);
        assert!((r4.history.slip_plastic[0] - limit / k_s).abs() < 1e-20);
        // Frictionless contact slips at zero traction.
        let mut p = params();
        p.friction = 0.0;
        p.cohesion = 0.0;
        let law0 = CohesiveLaw::new(p).unwrap();
        let r = resp(&law0, [w, 1e-6], &h0);
        assert_eq!(r.branch, CohesiveBranch::Slip);
        assert_eq!(r.traction[1], 0.0);
        assert_eq!(r.tangent, [[k_n, 0.0, 0.0], [0.0; 3], [0.0; 3]]);
        // Cohesion adds to the limit and degrades with the damage; the bond's own shear
        // traction (at a slip below d_max / beta it unloads along its secant) adds to it.
        let lc = CohesiveLaw::new(params()).unwrap();
        let (c, limit_fric) = (lc.cohesion(), 0.6 * t_n.abs());
        let damaged = hist(0.5 * (lc.initial_opening() + lc.critical_opening()), 0.0);
        let s = 5e-7;
        let bond = resp(&lc, [0.0, s], &damaged).traction[1];
        let r = resp(&lc, [w, s], &damaged);
        assert_eq!(r.branch, CohesiveBranch::Slip);
        assert!((r.damage - 0.5).abs() < 1e-12);
        assert!((r.traction[1] - (bond + limit_fric + 0.5 * c)).abs() < 1e-6);
        let r = resp(&lc, [w, 1e-3], &hist(1.0, 0.0));
        assert!((r.traction[1] - limit_fric).abs() < 1e-6);
    }

    #[test]
    fn opening_resets_the_plastic_slip_and_normal_traction_is_continuous_at_closure() {
        let law = law();
        let h = hist(law.initial_opening(), 1e-6);
        let r = resp(&law, [1e-8, 1e-7], &h);
        assert_eq!(r.branch, CohesiveBranch::Initial);
        assert_eq!(r.history.slip_plastic, [1e-7, 0.0]);
        // Closing at the same slip: friction sticks unstressed; the shear traction is the
        // bond's, as just before closing.
        let c = resp(&law, [-1e-9, 1e-7], &r.history);
        assert_eq!(c.branch, CohesiveBranch::Stick);
        let bond = resp(&law, [0.0, 1e-7], &r.history).traction[1];
        assert!(bond > 0.0);
        assert_eq!(c.traction[1], bond);
        // t_n -> 0 from both sides of w = 0.
        let eps = 1e-15;
        let (a, b) = (resp(&law, [eps, 0.0], &h), resp(&law, [-eps, 0.0], &h));
        assert!(a.traction[0] > 0.0 && b.traction[0] < 0.0);
        assert!(a.traction[0] < 1e-2 && b.traction[0].abs() < 1e-2);
        assert_eq!(resp(&law, [0.0, 0.0], &h).traction[0], 0.0);
    }

    #[test]
    fn shear_traction_and_history_are_continuous_through_closure() {
        // Frictional contact without cohesion (the hydraulic-fracture case): intact, softening
        // and separated bonds under a slip, closing through w = 0. The jump of t_s across
        // +-eps is its slope (<= ~1e13 Pa/m) times 2 eps = 2e-15 m: ~ 0.02 Pa against
        // tractions ~ 1e5 to 1e6 Pa; 1 Pa is the bound.
        let mut p = params();
        p.cohesion = 0.0;
        let law = CohesiveLaw::new(p).unwrap();
        let eps = 1e-15;
        for (h, s) in [
            (law.fresh_history(), 1e-7),
            (law.fresh_history(), 5e-5),
            (hist(1e-4, 2e-5), 3e-5),
            (hist(1e-4, 2e-5), -8e-5),
            (hist(law.critical_opening(), 1e-6), 4e-6),
        ] {
            let (a, b) = (resp(&law, [eps, s], &h), resp(&law, [-eps, s], &h));
            assert!(
                (a.traction[1] - b.traction[1]).abs() < 1.0,
                "t_s jumps at closure from {:e} to {:e} Pa (history {h:?}, slip {s:e})",
                a.traction[1],
                b.traction[1]
            );
            assert!((a.traction[0] - b.traction[0]).abs() < 1.0);
            assert_eq!(a.history.d_max, b.history.d_max, "{h:?}, slip {s:e}");
            // slip under compression damages the bond as at w = 0
            let c = resp(&law, [-1e-7, s], &h);
            assert_eq!(c.history.d_max, a.history.d_max);
        }
        // The bond + stick tangent checked against differences (the bond on its linear
        // initial branch, friction sticking: affine, tolerance as in the contact test).
        let h0 = law.fresh_history();
        check_tangent(
            &law,
            d3([-1e-7, 5e-11]),
            &h0,
            1e-11,
            CohesiveBranch::Stick,
            1e-9,
            law.normal_penalty(),
        );
    }

    /// The jump [w, s] with its slip turned by `phi` about n, s = |s| (cos phi, sin phi).
    fn turned(delta: [f64; 2], phi: f64) -> [f64; 3] {
        [delta[0], delta[1] * phi.cos(), delta[1] * phi.sin()]
    }

    /// Requirement (3D cracks): the law is isotropic in the crack plane. A slip turned about
    /// the normal turns the shear traction and the plastic slip with it and leaves the normal
    /// traction, d_max, the damage and the branch as they are, on every branch. Turning costs
    /// a few roundings of cos/sin and of |s| = hypot(s1, s2): 1e-12 of each scale.
    #[test]
    fn the_law_is_isotropic_in_the_crack_plane() {
        let law = law();
        let damaged = hist(1e-4, 0.0);
        let cases = [
            ([1e-7, 5e-8], law.fresh_history(), CohesiveBranch::Initial),
            ([2e-5, 3e-5], law.fresh_history(), CohesiveBranch::Loading),
            ([1e-5, 2e-5], damaged, CohesiveBranch::Unloading),
            ([3e-4, 1e-5], law.fresh_history(), CohesiveBranch::Separated),
            ([-1e-7, 1e-7], hist(1e-4, 0.2e-7), CohesiveBranch::Stick),
            ([-1e-7, 1e-6], hist(1e-4, 0.3e-6), CohesiveBranch::Slip),
        ];
        for (delta, h, branch) in cases {
            let flat = resp(&law, delta, &h);
            assert_eq!(flat.branch, branch, "{delta:?}");
            assert_eq!(
                flat.traction[2], 0.0,
                "a 2D jump has no out-of-plane traction"
            );
            for phi in [0.3f64, 2.0, -2.5] {
                // the history's plastic slip along the jump's slip, turned with it
                let sp = h.slip_plastic[0];
                let ht = CohesiveHistory {
                    d_max: h.d_max,
                    slip_plastic: [sp * phi.cos(), sp * phi.sin()],
                    d_max_shear: 0.0,
                };
                let r = response(&law, turned(delta, phi), &ht);
                assert_eq!(r.branch, branch, "{delta:?} turned by {phi}");
                let scale = flat.traction[0].abs().max(flat.traction[1].abs()).max(1.0);
                let close = |a: f64, b: f64, scale: f64| (a - b).abs() <= 1e-12 * scale;
                assert!(close(r.traction[0], flat.traction[0], scale), "{r:?}");
                let ts = flat.traction[1];
                assert!(close(r.traction[1], ts * phi.cos(), scale), "{r:?}");
                assert!(close(r.traction[2], ts * phi.sin(), scale), "{r:?}");
                assert!(close(
                    r.history.d_max,
                    flat.history.d_max,
                    flat.history.d_max
                ));
                assert!(close(r.damage, flat.damage, 1.0));
                let sp = flat.history.slip_plastic[0];
                let sp_t = [sp * phi.cos(), sp * phi.sin()];
                for i in 0..2 {
                    assert!(
                        close(r.history.slip_plastic[i], sp_t[i], delta[1].abs()),
                        "{r:?}"
                    );
                }
            }
        }
    }

    /// The tangent of jumps with both slip components against central differences, on the
    /// smooth branches (tolerances and their reasons as in the 2D tests above).
    #[test]
    fn tangent_of_slips_out_of_the_first_direction() {
        let law = law();
        let k_n = law.normal_penalty();
        // softening, from a fresh and a damaged history
        for h0 in [law.fresh_history(), hist(2e-5, 0.0)] {
            let delta = turned([3e-5, 4e-5], 0.7);
            let k = response(&law, delta, &h0).tangent;
            check_tangent(
                &law,
                delta,
                &h0,
                1e-11,
                CohesiveBranch::Loading,
                1e-7,
                max_abs(&k),
            );
        }
        // friction alone (a separated bond), sticking and slipping, and slipping with a
        // plastic slip off the current slip's direction
        let h0 = hist(law.critical_opening(), 0.0);
        let stick = turned([-1e-7, 1e-7], -1.1);
        check_tangent(&law, stick, &h0, 1e-10, CohesiveBranch::Stick, 1e-9, k_n);
        let slip = turned([-1e-7, 8e-7], 2.3);
        check_tangent(&law, slip, &h0, 1e-10, CohesiveBranch::Slip, 1e-8, k_n);
        let h1 = CohesiveHistory {
            d_max: law.critical_opening(),
            slip_plastic: [1e-7, -2e-7],
            d_max_shear: 0.0,
        };
        check_tangent(&law, slip, &h1, 1e-10, CohesiveBranch::Slip, 1e-8, k_n);
        // the slip branch's traction lies on the limit, along the trial's direction: the
        // radial return (roundings only: 1e-12 of the scales)
        let r = response(&law, slip, &h1);
        let limit = 0.6 * k_n * 1e-7;
        assert!((r.traction[1].hypot(r.traction[2]) - limit).abs() < 1e-12 * limit);
        let trial = [slip[1] - 1e-7, slip[2] + 2e-7];
        let size = limit * trial[0].hypot(trial[1]);
        assert!((r.traction[1] * trial[1] - r.traction[2] * trial[0]).abs() < 1e-12 * size);
        assert!(r.traction[1] * trial[0] + r.traction[2] * trial[1] > 0.0);
    }

    #[test]
    fn no_panic_on_extreme_finite_input() {
        let law = law();
        for delta in [
            [f64::MAX, f64::MAX],
            [-f64::MAX, f64::MAX],
            [1e-300, -1e-300],
            [0.0, f64::MIN],
        ] {
            for h in [
                law.fresh_history(),
                hist(f64::MAX, -f64::MAX),
                hist(0.0, 0.0),
            ] {
                let r = resp(&law, delta, &h);
                assert!((0.0..=1.0).contains(&r.damage));
                if delta[0] >= 0.0 {
                    assert!(r.traction.iter().all(|v| v.is_finite()), "{delta:?} {h:?}");
                }
            }
        }
    }
}
