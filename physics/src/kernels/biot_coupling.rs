//! Biot coupling in the momentum balance: the pore pressure carries part of the total
//! stress, sigma = C : eps - b (p - p_ref) I (p_ref = 0 here), so the u equation gets
//! f1_u = -b p I (Pa) on top of the effective stress of [`super::elasticity`], and the
//! Jacobian block (u, p) g2_up = d f1_u / d p = -b I (-).

/// f1_u = -b p I on the `dim` x `dim` block (Pa), for Biot coefficient `b` (-) and pore
/// pressure `p` (Pa).
pub fn f1_u(dim: usize, b: f64, p: f64) -> super::Tensor {
    let mut f = [[0.0; 3]; 3];
    for i in 0..dim {
        f[i][i] = -b * p;
    }
    f
}

/// `g2[c][e][d] = d f1_u[c][d] / d p[e]` = -b delta_cd for the single pressure component
/// e = 0 (-).
pub fn g2_up(dim: usize, b: f64) -> [[[f64; 3]; 3]; 3] {
    let mut g = [[[0.0; 3]; 3]; 3];
    for c in 0..dim {
        g[c][0][c] = -b;
    }
    g
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn g2_is_the_derivative_of_f1() {
        // f1 is linear in p: the central difference is exact up to rounding,
        // ~ eps |f1| / h = 1e-16 * 1e7 / 1e3 = 1e-12, against |g2| = b ~ 1:
        // a tolerance of 1e-9 leaves a margin of 1e3.
        let (b, p, h) = (0.8, 1.3e7, 1e3);
        for dim in [2, 3] {
            let g = g2_up(dim, b);
            let (fp, fm) = (f1_u(dim, b, p + h), f1_u(dim, b, p - h));
            for c in 0..3 {
                for d in 0..3 {
                    let fd = (fp[c][d] - fm[c][d]) / (2.0 * h);
                    assert!((fd - g[c][0][d]).abs() < 1e-9, "dim {dim} [{c}][{d}]");
                    for e in 1..3 {
                        assert_eq!(g[c][e][d], 0.0);
                    }
                }
            }
        }
        // Compressive pore pressure reduces the (tension-positive) total stress.
        assert_eq!(f1_u(2, 1.0, 2.0)[0][0], -2.0);
        assert_eq!(f1_u(2, 1.0, 2.0)[2][2], 0.0);
    }
}
