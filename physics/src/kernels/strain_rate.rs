//! Rate of volumetric strain in the fluid mass balance: the fluid volume expelled by the
//! compacting skeleton, f0_p = b (div u - div u_n) / dt (1/s), with u_n the displacement
//! at t_n; g1_pu = d f0_p / d grad u = (b / dt) I (1/s).

use super::Tensor;

/// div u = tr(grad u) over the first `dim` directions (-).
pub fn divergence(dim: usize, grad_u: &Tensor) -> f64 {
    (0..dim).map(|i| grad_u[i][i]).sum()
}

/// f0_p = b (div u - div u_n) / dt (1/s), for Biot coefficient `b`, displacement
/// gradients `grad_u`, `grad_u_n` (-) and step `dt` (s).
pub fn f0_p(dim: usize, b: f64, grad_u: &Tensor, grad_u_n: &Tensor, dt: f64) -> f64 {
    b * (divergence(dim, grad_u) - divergence(dim, grad_u_n)) / dt
}

/// `g1[c][e][f] = d f0_p / d grad_u[e][f]` for the single test component c = 0:
/// (b / dt) delta_ef (1/s).
pub fn g1_pu(dim: usize, b: f64, dt: f64) -> [[[f64; 3]; 3]; 3] {
    let mut g = [[[0.0; 3]; 3]; 3];
    for e in 0..dim {
        g[0][e][e] = b / dt;
    }
    g
}

#[cfg(test)]
mod tests {
    use super::*;

    const GRAD: Tensor = [
        [1.0e-3, 2.0e-4, -3.0e-4],
        [-1.0e-4, -5.0e-4, 4.0e-4],
        [2.5e-4, 1.5e-4, 7.0e-4],
    ];

    #[test]
    fn g1_is_the_derivative_of_f0() {
        // Linear in grad u: rounding only, ~ eps |f0| / h = 1e-16 * 1e-2 / 1e-7 ~ 1e-11
        // against g1 = b / dt = 8: tolerance 1e-8 of g1 leaves a margin of 1e3.
        let (b, dt, h) = (0.8, 0.1, 1e-7);
        let grad_n = [[2e-4, 0.0, 0.0], [0.0, 1e-4, 0.0], [0.0, 0.0, -3e-4]];
        for dim in [2, 3] {
            let g = g1_pu(dim, b, dt);
            for e in 0..3 {
                for f in 0..3 {
                    let (mut p, mut m) = (GRAD, GRAD);
                    p[e][f] += h;
                    m[e][f] -= h;
                    let fd =
                        (f0_p(dim, b, &p, &grad_n, dt) - f0_p(dim, b, &m, &grad_n, dt)) / (2.0 * h);
                    assert!(
                        (fd - g[0][e][f]).abs() < 1e-8 * b / dt,
                        "dim {dim} [{e}][{f}]"
                    );
                }
            }
            // Compaction (div u decreasing) gives a negative source of stored fluid
            // volume, i.e. expels fluid.
            assert!(f0_p(dim, b, &grad_n, &GRAD, dt) < 0.0);
        }
        assert!((divergence(2, &GRAD) - 5e-4).abs() < 1e-18);
        assert!((divergence(3, &GRAD) - 1.2e-3).abs() < 1e-18);
    }
}
