//! Neumann loads on boundary facets: f0 = -t for a traction vector t (Pa), and the normal
//! pressure t = -p n (p > 0 pushes against the surface, along -n for the outward n).
//! Dead loads (the normal is the reference one), so g0 = 0.

use super::Vector;

/// f0 = -t for the traction `t` (Pa).
pub fn f0(t: &Vector) -> Vector {
    [-t[0], -t[1], -t[2]]
}

/// f0 = -t = p n for the pressure `p` (Pa) on a facet with unit outward normal `n`.
pub fn f0_pressure(p: f64, n: &Vector) -> Vector {
    [p * n[0], p * n[1], p * n[2]]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pressure_is_a_compressive_normal_traction() {
        let n = [0.6, 0.8, 0.0];
        let p = 2e6;
        // t = -p n.
        let t = [-p * n[0], -p * n[1], -p * n[2]];
        assert_eq!(f0_pressure(p, &n), f0(&t));
        // The residual term v . f0 integrates the load with a minus sign: the load
        // points into the body.
        let f = f0_pressure(p, &n);
        assert!(f[0] * n[0] + f[1] * n[1] > 0.0);
        assert_eq!(f0(&[1.0, 2.0, 3.0]), [-1.0, -2.0, -3.0]);
    }
}
