//! Fixed-stress preconditioning term of the fluid mass balance: the pressure mass matrix
//! weighted by b^2 / (K_dr dt) (lumped, see [`crate::terms::FixedStress`]), added to the p-p
//! block of the preconditioning matrix only, never to the Jacobian. With it the p-p block
//! approximates the Schur complement S = A_pp - A_pu A_uu^-1 A_up of the u-p system, because
//! the skeleton's volumetric response to a pressure change is about b dp / K_dr (the
//! fixed-stress split; Kim, Tchelepi and Juanes 2011; Mikelic and Wheeler 2013). Block
//! preconditioners built on it have Krylov iteration counts independent of the mesh size and
//! of dt (Adler et al. 2017, SIAM J. Sci. Comput. 39(3) S1-S22; White, Castelletto and
//! Tchelepi 2016), unlike `selfp`, whose A_pu diag(A_uu)^-1 A_up degrades as h^2 under
//! refinement.
//!
//! The weight b^2 / (K_dr dt) (1/(Pa s)), the g0_pp of the consistent term, with
//! K_dr = lambda + 2 G / dim the drained bulk modulus of the dimension (Pa).

/// K_dr = lambda + 2 G / dim (Pa), for Lame's `lambda` and shear modulus `g` (Pa).
pub fn drained_modulus(dim: usize, lambda: f64, g: f64) -> f64 {
    lambda + 2.0 * g / dim as f64
}

/// g0_pp = b^2 / (K_dr dt) (1/(Pa s)) for Biot coefficient `b` (-), `k_dr` (Pa), `dt` (s).
pub fn g0_pp(b: f64, k_dr: f64, dt: f64) -> f64 {
    b * b / (k_dr * dt)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_dimensional_confined_column_gets_the_exact_schur_complement() {
        // A confined 1D column: du/dx = b p / (lambda + 2 G), so the skeleton's volume change
        // per unit pressure is b / (lambda + 2 G) = b / K_dr with dim = 1 (exact Schur
        // complement); in 3D K_dr is the bulk modulus lambda + 2 G / 3.
        let (lambda, g) = (4e6, 4e6);
        assert_eq!(drained_modulus(1, lambda, g), lambda + 2.0 * g);
        assert!((drained_modulus(3, lambda, g) - (lambda + 2.0 * g / 3.0)).abs() < 1e-9);
        let k = drained_modulus(2, lambda, g);
        // Relative to the value: both sides are the same few roundings of b^2 / (K_dr dt).
        assert!((g0_pp(0.8, k, 0.5) * k * 0.5 / 0.64 - 1.0).abs() < 1e-15);
    }
}
