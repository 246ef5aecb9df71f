//! The pore fluid's viscosity and density as functions of temperature (DESIGN.md s.3): optional
//! tables, piecewise linear between their points and held at the end values beyond them.
//!
//! The viscosity scales every mobility, k/mu_w(T) in the rock and w^3/(12 mu_w(T)) in a crack
//! channel. The density enters the buoyancy of the Darcy flux, rho_w(T) g, only (the
//! Boussinesq approximation: the mass balance is volumetric, and the heat capacity rho_w c_w
//! keeps the reference density).

use super::MaterialError;

/// A property v(T) through the points (T_i, v_i): piecewise linear, constant beyond the first
/// and last points.
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    points: Vec<(f64, f64)>,
}

impl Table {
    /// The table through `points` (T in K, value in the property's unit): at least two points,
    /// temperatures strictly increasing, values positive and finite. `name` names the property
    /// in the error.
    pub fn new(name: &'static str, points: Vec<(f64, f64)>) -> Result<Table, MaterialError> {
        let bad = |reason: String| MaterialError::Table { name, reason };
        if points.len() < 2 {
            return Err(bad(format!(
                "needs at least 2 points, got {}",
                points.len()
            )));
        }
        for (i, &(t, v)) in points.iter().enumerate() {
            if !(t.is_finite() && v.is_finite() && v > 0.0) {
                return Err(bad(format!(
                    "point {}: ({t} K, {v}) must be finite with a positive value",
                    i + 1
                )));
            }
            if i > 0 && t <= points[i - 1].0 {
                return Err(bad(format!(
                    "the temperatures must increase: point {} ({t} K) is not above point {} ({} K)",
                    i + 1,
                    i,
                    points[i - 1].0
                )));
            }
        }
        Ok(Table { points })
    }

    /// The value at `t` (K) and its derivative (per K; zero beyond the ends, one-sided on the
    /// upper segment at an interior point).
    pub fn eval(&self, t: f64) -> (f64, f64) {
        let p = &self.points;
        let (first, last) = (p[0], p[p.len() - 1]);
        if t <= first.0 {
            return (first.1, 0.0);
        }
        if t >= last.0 {
            return (last.1, 0.0);
        }
        // The segment [T_i, T_{i+1}) holding t.
        let i = p.partition_point(|&(ti, _)| ti <= t) - 1;
        let ((t0, v0), (t1, v1)) = (p[i], p[i + 1]);
        let slope = (v1 - v0) / (t1 - t0);
        (v0 + slope * (t - t0), slope)
    }
}

/// The pore fluid at one temperature: the factor on a mobility mu_ref / mu_w(T) and the density,
/// with their temperature derivatives.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct FluidState {
    /// mu_ref / mu_w(T) (-): multiplies the reference mobility.
    pub mobility_scale: f64,
    /// d mobility_scale / dT (1/K).
    pub d_mobility_scale: f64,
    /// rho_w(T) (kg/m^3).
    pub density: f64,
    /// d rho_w / dT (kg/(m^3 K)).
    pub d_density: f64,
}

/// The fluid at (cell, temperature (K)) of a model whose materials have [`FluidLaw`]s.
pub type FluidAt<'a> = &'a dyn Fn(usize, f64) -> FluidState;

/// The fluid's viscosity and density laws: each a [`Table`] or the constant reference value.
#[derive(Clone, Debug, PartialEq)]
pub struct FluidLaw {
    viscosity_ref: f64,
    density_ref: f64,
    viscosity: Option<Table>,
    density: Option<Table>,
}

impl FluidLaw {
    /// The law with reference viscosity `viscosity_ref` (Pa s: the one the mobilities were built
    /// with), reference density `density_ref` (kg/m^3) and the optional tables mu_w(T) (Pa s)
    /// and rho_w(T) (kg/m^3).
    pub fn new(
        viscosity_ref: f64,
        density_ref: f64,
        viscosity: Option<Table>,
        density: Option<Table>,
    ) -> FluidLaw {
        FluidLaw {
            viscosity_ref,
            density_ref,
            viscosity,
            density,
        }
    }

    /// Whether either property depends on temperature.
    pub fn depends_on_temperature(&self) -> bool {
        self.viscosity.is_some() || self.density.is_some()
    }

    /// The fluid at temperature `t` (K).
    pub fn at(&self, t: f64) -> FluidState {
        let (mobility_scale, d_mobility_scale) = match &self.viscosity {
            // s = mu_ref / mu(T), ds/dT = -s mu'(T) / mu(T).
            Some(table) => {
                let (mu, dmu) = table.eval(t);
                let s = self.viscosity_ref / mu;
                (s, -s * dmu / mu)
            }
            None => (1.0, 0.0),
        };
        let (density, d_density) = match &self.density {
            Some(table) => table.eval(t),
            None => (self.density_ref, 0.0),
        };
        FluidState {
            mobility_scale,
            d_mobility_scale,
            density,
            d_density,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Water's viscosity (Pa s) at 20, 60 and 120 degC.
    fn water() -> Table {
        Table::new(
            "viscosity",
            vec![(293.15, 1.002e-3), (333.15, 0.467e-3), (393.15, 0.232e-3)],
        )
        .unwrap()
    }

    #[test]
    fn table_interpolates_linearly_and_holds_the_ends() {
        let t = water();
        // The points themselves, exactly.
        assert_eq!(t.eval(293.15), (1.002e-3, 0.0));
        assert_eq!(t.eval(393.15), (0.232e-3, 0.0));
        // Mid-segment: the mean, with the segment's slope (rounding only: 1e-15 relative).
        let (v, d) = t.eval(313.15);
        assert!((v - 0.7345e-3).abs() < 1e-15, "{v}");
        assert!((d + 0.535e-3 / 40.0).abs() < 1e-18, "{d}");
        let (v, d) = t.eval(333.15);
        assert!((v - 0.467e-3).abs() < 1e-18 && (d + 0.235e-3 / 60.0).abs() < 1e-18);
        // Beyond the ends: constant.
        assert_eq!(t.eval(250.0), (1.002e-3, 0.0));
        assert_eq!(t.eval(500.0), (0.232e-3, 0.0));
    }

    #[test]
    fn table_rejects_bad_points() {
        let e = |p: Vec<(f64, f64)>| Table::new("viscosity", p).unwrap_err().to_string();
        assert!(e(vec![(300.0, 1e-3)]).contains("at least 2 points"));
        assert!(e(vec![(300.0, 1e-3), (300.0, 2e-3)]).contains("must increase"));
        assert!(e(vec![(300.0, 1e-3), (310.0, 0.0)]).contains("positive"));
        assert!(e(vec![(300.0, 1e-3), (f64::NAN, 1e-3)]).contains("finite"));
    }

    #[test]
    fn law_scales_the_mobility_and_differentiates() {
        let law = FluidLaw::new(0.232e-3, 1000.0, Some(water()), None);
        let s = law.at(393.15);
        assert_eq!(
            (s.mobility_scale, s.density, s.d_density),
            (1.0, 1000.0, 0.0)
        );
        // At 20 degC water is 4.3 times as viscous as at 120 degC.
        assert!((law.at(293.15).mobility_scale - 0.232 / 1.002).abs() < 1e-15);
        // d s/dT against central differences inside a segment (s is smooth there: the error is
        // h^2 s''' ~ 1e-4 relative at h = 0.01 K; 1e-6 is ample).
        let (t, h) = (350.0, 0.01);
        let fd = (law.at(t + h).mobility_scale - law.at(t - h).mobility_scale) / (2.0 * h);
        let ds = law.at(t).d_mobility_scale;
        assert!((fd - ds).abs() < 1e-6 * ds.abs(), "{fd} vs {ds}");
        let constant = FluidLaw::new(1e-3, 998.0, None, None);
        assert!(!constant.depends_on_temperature());
        assert_eq!(
            constant.at(400.0),
            FluidState {
                mobility_scale: 1.0,
                d_mobility_scale: 0.0,
                density: 998.0,
                d_density: 0.0
            }
        );
    }
}
