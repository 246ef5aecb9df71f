//! In-situ stress in the momentum balance. With the in-situ total stress sigma_0 (Pa) in
//! equilibrium at the initial pore pressure p_0 (Pa), the total stress is
//! sigma = sigma_0 + C : eps(u) - b (p - p_0) I, so the u equation gets, besides the effective
//! stress of [`super::elasticity`] and the -b p I of [`super::biot_coupling`], the constant
//! f1_u = sigma_0 + b p_0 I (the in-situ effective stress). At u = 0, p = p_0 the total stress is
//! sigma_0: a model in equilibrium with its in-situ state starts with zero displacement. It does
//! not depend on the unknowns (no Jacobian).

/// f1_u = sigma_0 + b p_0 I on the `dim` x `dim` block (Pa), for the in-situ total stress
/// `sigma0` (Pa, tension positive), Biot coefficient `b` (-) and initial pore pressure `p0` (Pa).
pub fn f1_u(dim: usize, sigma0: &super::Tensor, b: f64, p0: f64) -> super::Tensor {
    let mut f = [[0.0; 3]; 3];
    for i in 0..dim {
        for j in 0..dim {
            f[i][j] = sigma0[i][j];
        }
        f[i][i] += b * p0;
    }
    f
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn initial_state_carries_the_in_situ_total_stress() {
        // With u = 0 the total stress is f1 (in-situ effective) - b p0 I (the Biot term at p = p0).
        let s0 = [[-3e6, 1e5, 0.0], [1e5, -7e6, 0.0], [0.0, 0.0, -4e6]];
        let (b, p0) = (0.8, 2e6);
        for dim in [2, 3] {
            let f = f1_u(dim, &s0, b, p0);
            for i in 0..dim {
                for j in 0..dim {
                    let total = f[i][j] - if i == j { b * p0 } else { 0.0 };
                    assert_eq!(total, s0[i][j]);
                }
            }
        }
    }
}
