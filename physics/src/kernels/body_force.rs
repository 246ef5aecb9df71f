//! Body force in the momentum balance: f0 = -rho g (gravity) or f0 = -f for a given
//! force density f (N/m^3). The load does not depend on the displacement, so g0 = 0.

use super::Vector;

/// f0 = -rho g, for density `rho` (kg/m^3) and gravity `g` (m/s^2): N/m^3.
pub fn f0_gravity(rho: f64, g: &Vector) -> Vector {
    [-rho * g[0], -rho * g[1], -rho * g[2]]
}

/// f0 = -f for a force density `f` (N/m^3).
pub fn f0_force(f: &Vector) -> Vector {
    [-f[0], -f[1], -f[2]]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn signs_and_values() {
        // Gravity along -y on rock of 2500 kg/m^3: the residual term is +rho |g| in y.
        let f = f0_gravity(2500.0, &[0.0, -9.81, 0.0]);
        assert_eq!(f, [-0.0, 2500.0 * 9.81, -0.0]);
        assert_eq!(f0_force(&[1.0, -2.0, 3.0]), [-1.0, 2.0, -3.0]);
        // Same load either way.
        let g = [0.1, -9.8, 0.3];
        let rho = 2000.0;
        assert_eq!(
            f0_gravity(rho, &g),
            f0_force(&[rho * g[0], rho * g[1], rho * g[2]])
        );
    }
}
