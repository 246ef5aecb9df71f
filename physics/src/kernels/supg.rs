//! Streamline-upwind Petrov-Galerkin (SUPG) stabilisation of the advected heat (Brooks &
//! Hughes 1982): the test function w of the energy balance gains tau v . grad w along the
//! fluid's heat velocity v = a / C (a = rho_w c_w q, W/(m^2 K)), weighting the strong
//! residual R = C (T - T_n)/dt + a . grad T_theta - s (W/m^3; conduction drops out on the
//! linear temperature basis). Written as a gradient term,
//! f1_T = beta(|a|) a R (W/m^2) with beta = h xi(Pe) / (2 |a|) (m^3 K/W), the element Peclet
//! number Pe = |a| h / (2 lambda) and the optimal upwind function xi(Pe) = coth Pe - 1/Pe
//! (nodally exact for 1D steady advection-diffusion). xi is about Pe/3 below Pe = 1, where
//! the stabilisation is negligible, and tends to 1 as advection dominates. As |a| -> 0,
//! beta -> h^2 / (12 lambda) and f1_T -> 0.
//!
//! beta depends on a, so the tangent w.r.t. a is
//! d f1[d] / d a[e] = beta'(|a|) a[e]/|a| a[d] R + beta delta_de R + beta a[d] grad T_theta[e].

use super::Vector;

/// g(Pe) = xi(Pe) / Pe and g'(Pe) / Pe, with series below Pe = 0.05 (where
/// coth Pe - 1/Pe loses digits to cancellation) and coth = 1 beyond Pe = 20.
fn upwind(pe: f64) -> (f64, f64) {
    if pe < 0.05 {
        let p2 = pe * pe;
        // xi = Pe/3 - Pe^3/45 + 2 Pe^5/945 - ...
        (
            1.0 / 3.0 - p2 / 45.0 + 2.0 * p2 * p2 / 945.0,
            -2.0 / 45.0 + 8.0 * p2 / 945.0,
        )
    } else {
        let (coth, csch2) = if pe > 20.0 {
            (1.0, 0.0)
        } else {
            let s = pe.sinh();
            (pe.cosh() / s, 1.0 / (s * s))
        };
        let xi = coth - 1.0 / pe;
        let dxi = -csch2 + 1.0 / (pe * pe);
        let g = xi / pe;
        (g, (dxi * pe - xi) / (pe * pe * pe))
    }
}

/// beta (m^3 K/W) and beta'(s)/s (m^5 K^2/W^2 ... per unit |a|^2) at s = |a|, for the cell size
/// `h` (m) and conductivity `lambda` (W/(m K)).
fn weight(h: f64, lambda: f64, s: f64) -> (f64, f64) {
    let c = h / (2.0 * lambda);
    let (g, dg_over_pe) = upwind(s * c);
    // beta = h/(2 s) Pe g(Pe) = h c g / 2 ... with Pe = s c: beta = (h c / 2) g(Pe);
    // beta'(s) = (h c / 2) g'(Pe) c, so beta'(s)/s = (h c / 2) c^2 g'(Pe)/Pe.
    let k = 0.5 * h * c;
    (k * g, k * c * c * dg_over_pe)
}

/// The element Peclet number |a| h / (2 lambda) (-).
pub fn peclet(dim: usize, h: f64, lambda: f64, a: &Vector) -> f64 {
    norm(dim, a) * h / (2.0 * lambda)
}

fn norm(dim: usize, a: &Vector) -> f64 {
    (0..dim).map(|d| a[d] * a[d]).sum::<f64>().sqrt()
}

/// The strong residual R = r0 + a . grad T_theta (W/m^3), with r0 = C (T - T_n)/dt - s.
pub fn strong_residual(dim: usize, r0: f64, a: &Vector, grad_t_theta: &Vector) -> f64 {
    r0 + (0..dim).map(|d| a[d] * grad_t_theta[d]).sum::<f64>()
}

/// The stabilisation at one point of a cell of size `h` (m) with conductivity `lambda`
/// (W/(m K)), advective coefficient `a` (W/(m^2 K)), r0 = C (T - T_n)/dt - s (W/m^3) and the
/// theta-weighted temperature gradient (K/m).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Supg {
    /// f1_T = beta a R (W/m^2).
    pub f1: Vector,
    /// beta a (m): d f1 / d r0, per unit of r0.
    pub df1_dr0: Vector,
    /// `[d][e]`: d f1[d] / d a[e] (K/m ... per W/(m^2 K)), R's own dependence on a included.
    pub df1_da: [[f64; 3]; 3],
}

impl Supg {
    /// Evaluates f1 and its derivatives.
    pub fn new(
        dim: usize,
        h: f64,
        lambda: f64,
        a: &Vector,
        r0: f64,
        grad_t_theta: &Vector,
    ) -> Supg {
        let s = norm(dim, a);
        let (beta, dbeta_over_s) = weight(h, lambda, s);
        let r = strong_residual(dim, r0, a, grad_t_theta);
        let (mut f1, mut df1_dr0, mut df1_da) = ([0.0; 3], [0.0; 3], [[0.0; 3]; 3]);
        for d in 0..dim {
            f1[d] = beta * a[d] * r;
            df1_dr0[d] = beta * a[d];
            for e in 0..dim {
                let delta = if d == e { 1.0 } else { 0.0 };
                df1_da[d][e] = dbeta_over_s * a[e] * a[d] * r
                    + beta * delta * r
                    + beta * a[d] * grad_t_theta[e];
            }
        }
        Supg {
            f1,
            df1_dr0,
            df1_da,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn upwind_function_is_smooth_and_bounded() {
        // xi(Pe) = Pe g(Pe): continuous across the series switch at 0.05 and the cut at 20,
        // about Pe/3 for small Pe, tending to 1.
        for pe in [0.049999f64, 0.050001, 19.99999, 20.00001] {
            let exact = if pe > 1.0 {
                1.0 / pe.tanh() - 1.0 / pe
            } else {
                pe / 3.0 - pe.powi(3) / 45.0
            };
            assert!((pe * upwind(pe).0 - exact).abs() < 1e-9, "Pe {pe}");
        }
        assert!((50.0 * upwind(50.0).0 - 0.98).abs() < 1e-12);
        // g'(Pe)/Pe against central differences of g (smooth: h^2 error ~ 1e-10).
        for pe in [0.01f64, 0.04, 0.06, 0.5, 3.0, 15.0] {
            let h = 1e-5;
            let fd = (upwind(pe + h).0 - upwind(pe - h).0) / (2.0 * h) / pe;
            let an = upwind(pe).1;
            assert!(
                (fd - an).abs() < 1e-6 * an.abs().max(1e-3),
                "Pe {pe}: {fd} vs {an}"
            );
        }
    }

    #[test]
    fn df1_da_is_the_derivative_of_f1() {
        // Central differences with a step of 1e-6 |a|: truncation ~ (step / |a|)^2 |f1| ~ 1e-12
        // relative, rounding ~ eps / 1e-6 ~ 1e-10: tolerance 1e-7 of the largest entry.
        let (h, lambda, gt) = (0.1, 2.0, [3.0, -1.0, 0.0]);
        for a in [[400.0, 150.0, 0.0], [2.0, -1.0, 0.0], [1e4, 3e3, 0.0]] {
            let r0 = 500.0;
            let s = Supg::new(2, h, lambda, &a, r0, &gt);
            let scale = s
                .df1_da
                .iter()
                .flatten()
                .fold(0.0f64, |m, v| m.max(v.abs()));
            for e in 0..2 {
                let step = 1e-6 * norm(2, &a);
                let (mut ap, mut am) = (a, a);
                ap[e] += step;
                am[e] -= step;
                let (fp, fm) = (
                    Supg::new(2, h, lambda, &ap, r0, &gt).f1,
                    Supg::new(2, h, lambda, &am, r0, &gt).f1,
                );
                for d in 0..2 {
                    let fd = (fp[d] - fm[d]) / (2.0 * step);
                    assert!(
                        (fd - s.df1_da[d][e]).abs() < 1e-7 * scale,
                        "a {a:?} [{d}][{e}]: {fd} vs {}",
                        s.df1_da[d][e]
                    );
                }
            }
            // Linear in r0.
            let s2 = Supg::new(2, h, lambda, &a, r0 + 1.0, &gt);
            for d in 0..2 {
                assert!((s2.f1[d] - s.f1[d] - s.df1_dr0[d]).abs() < 1e-9 * s.f1[d].abs().max(1.0));
            }
        }
        // No flow, no stabilisation.
        assert_eq!(Supg::new(2, h, lambda, &[0.0; 3], 1e3, &gt).f1, [0.0; 3]);
    }

    #[test]
    fn strongly_advective_weight_is_half_the_cell_over_the_speed() {
        // Pe = 1e3: xi = 1 - 1e-3, tau = h xi / (2 |v|), beta = tau / C, so beta |a| = h xi / 2.
        let (h, lambda) = (0.1, 1.0);
        let a = [2e4, 0.0, 0.0];
        assert!((peclet(2, h, lambda, &a) - 1e3).abs() < 1e-9);
        let s = Supg::new(2, h, lambda, &a, 1.0, &[0.0; 3]);
        assert!((s.f1[0] - 0.5 * h * (1.0 - 1e-3)).abs() < 1e-12);
    }
}
