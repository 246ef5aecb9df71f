//! Linear isotropic elasticity: f1 = Cauchy stress sigma(grad u) (Pa),
//! g3 = elasticity tangent C (Pa). 2D is plane strain (eps_zz = 0, eps_xz = eps_yz = 0);
//! the out-of-plane stress sigma_zz = lambda tr(eps) is returned by [`stress`] for output.

use super::{Tangent, Tensor};
use crate::materials::Elastic;

/// Small strain eps = (grad u + grad u^T)/2 (-), `grad_u[i][j] = du_i/dx_j`.
/// In 2D only the in-plane block is used (plane strain: the rest is zero).
pub fn strain(dim: usize, grad_u: &Tensor) -> Tensor {
    let mut e = [[0.0; 3]; 3];
    for i in 0..dim {
        for j in 0..dim {
            e[i][j] = 0.5 * (grad_u[i][j] + grad_u[j][i]);
        }
    }
    e
}

/// Full 3 x 3 Cauchy stress sigma = lambda tr(eps) I + 2 mu eps (Pa). In 2D (plane
/// strain) this includes sigma_zz = lambda (eps_xx + eps_yy).
pub fn stress(dim: usize, mat: &Elastic, grad_u: &Tensor) -> Tensor {
    let e = strain(dim, grad_u);
    let tr = e[0][0] + e[1][1] + e[2][2];
    let (l, m) = (mat.lambda(), mat.mu());
    let mut s = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            s[i][j] = 2.0 * m * e[i][j];
        }
        s[i][i] += l * tr;
    }
    s
}

/// Residual kernel f1 = sigma(grad u) restricted to the `dim` x `dim` block (Pa).
pub fn f1(dim: usize, mat: &Elastic, grad_u: &Tensor) -> Tensor {
    let mut s = stress(dim, mat, grad_u);
    for i in 0..3 {
        for j in 0..3 {
            if i >= dim || j >= dim {
                s[i][j] = 0.0;
            }
        }
    }
    s
}

/// Jacobian kernel `g3[c][e][d][f] = d f1[c][d] / d grad_u[e][f]`
/// = lambda delta_cd delta_ef + mu (delta_ce delta_df + delta_cf delta_de) (Pa),
/// on the `dim` block.
pub fn g3(dim: usize, mat: &Elastic) -> Tangent {
    let (l, m) = (mat.lambda(), mat.mu());
    let d = |a: usize, b: usize| if a == b { 1.0 } else { 0.0 };
    let mut g = [[[[0.0; 3]; 3]; 3]; 3];
    for c in 0..dim {
        for e in 0..dim {
            for dd in 0..dim {
                for f in 0..dim {
                    g[c][e][dd][f] =
                        l * d(c, dd) * d(e, f) + m * (d(c, e) * d(dd, f) + d(c, f) * d(dd, e));
                }
            }
        }
    }
    g
}

/// von Mises equivalent stress sqrt(3 J2) of a full 3 x 3 stress (Pa).
pub fn von_mises(s: &Tensor) -> f64 {
    let d = (s[0][0] - s[1][1]).powi(2) + (s[1][1] - s[2][2]).powi(2) + (s[2][2] - s[0][0]).powi(2);
    let sh = s[0][1] * s[0][1] + s[1][2] * s[1][2] + s[0][2] * s[0][2];
    (0.5 * d + 3.0 * sh).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mat() -> Elastic {
        Elastic::from_young_poisson(30e9, 0.2).unwrap()
    }

    const GRAD: Tensor = [
        [1.0e-3, 2.0e-4, -3.0e-4],
        [-1.0e-4, -5.0e-4, 4.0e-4],
        [2.5e-4, 1.5e-4, 7.0e-4],
    ];

    #[test]
    fn g3_is_the_derivative_of_f1() {
        // f1 is linear in grad u, so the central difference has no truncation error; its
        // rounding error is ~ eps |f1| / h = 1e-16 * 3e7 / 1e-6 ~ 3e-3 Pa against
        // entries of g3 of order 1e10 Pa: a relative tolerance of 1e-9 (of the largest
        // entry) leaves a margin of 1e3.
        let m = mat();
        let h = 1e-6;
        for dim in [2, 3] {
            let g = g3(dim, &m);
            let scale = m.lambda() + 2.0 * m.mu();
            for e in 0..3 {
                for f in 0..3 {
                    let (mut p, mut q) = (GRAD, GRAD);
                    p[e][f] += h;
                    q[e][f] -= h;
                    let (fp, fm) = (f1(dim, &m, &p), f1(dim, &m, &q));
                    for c in 0..3 {
                        for d in 0..3 {
                            let fd = (fp[c][d] - fm[c][d]) / (2.0 * h);
                            assert!(
                                (fd - g[c][e][d][f]).abs() <= 1e-9 * scale,
                                "dim {dim} g3[{c}][{e}][{d}][{f}]"
                            );
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn tangent_symmetries() {
        for dim in [2, 3] {
            let g = g3(dim, &mat());
            for c in 0..3 {
                for e in 0..3 {
                    for d in 0..3 {
                        for f in 0..3 {
                            let v = g[c][e][d][f];
                            assert_eq!(v, g[e][c][f][d], "major symmetry"); // (c,d) <-> (e,f)
                            assert_eq!(v, g[d][e][c][f], "minor symmetry in (c,d)");
                            assert_eq!(v, g[c][f][d][e], "minor symmetry in (e,f)");
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn uniaxial_strain_closed_form() {
        // eps_xx = e, all else 0: sigma_xx = (lambda + 2mu) e = E(1-nu)/((1+nu)(1-2nu)) e,
        // sigma_yy = sigma_zz = lambda e; the same in plane strain (sigma_zz out of plane).
        let m = mat();
        let (e_mod, nu) = (m.young(), m.poisson());
        let e = 1e-4;
        let mut g = [[0.0; 3]; 3];
        g[0][0] = e;
        for dim in [2, 3] {
            let s = stress(dim, &m, &g);
            let p_mod = e_mod * (1.0 - nu) / ((1.0 + nu) * (1.0 - 2.0 * nu));
            assert!((s[0][0] - p_mod * e).abs() < 1e-9 * p_mod * e);
            assert!((s[1][1] - m.lambda() * e).abs() < 1e-6);
            assert!((s[2][2] - m.lambda() * e).abs() < 1e-6);
            assert_eq!(s[0][1], 0.0);
            let f = f1(dim, &m, &g);
            assert_eq!(f[2][2], if dim == 2 { 0.0 } else { s[2][2] });
        }
        // Pure shear gamma: sigma_xy = mu gamma; von Mises = sqrt(3) mu gamma.
        let mut g = [[0.0; 3]; 3];
        g[0][1] = 2e-4;
        let s = stress(3, &m, &g);
        assert!((s[0][1] - m.mu() * 2e-4).abs() < 1e-6);
        assert!((s[1][0] - s[0][1]).abs() < 1e-9);
        assert!((von_mises(&s) - 3f64.sqrt() * m.mu() * 2e-4).abs() < 1e-3);
        // Rigid rotation (skew grad u) gives no stress.
        let mut g = [[0.0; 3]; 3];
        g[0][1] = 1e-3;
        g[1][0] = -1e-3;
        assert!(stress(2, &m, &g).iter().flatten().all(|v| v.abs() < 1e-9));
        // Uniaxial stress: von Mises equals |sigma_xx|.
        let s = [[5e6, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]];
        assert!((von_mises(&s) - 5e6).abs() < 1e-6);
    }

    #[test]
    fn plane_strain_ignores_out_of_plane_gradients() {
        let m = mat();
        let s = stress(2, &m, &GRAD);
        let mut g2 = GRAD;
        for k in 0..3 {
            g2[2][k] = 0.0;
            g2[k][2] = 0.0;
        }
        let e = strain(2, &g2);
        let tr = e[0][0] + e[1][1];
        assert_eq!(s, stress(2, &m, &g2));
        assert!((s[2][2] - m.lambda() * tr).abs() < 1e-6);
        assert_eq!(s[0][2], 0.0);
    }
}
