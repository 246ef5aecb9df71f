//! Heat transport in a saturated porous medium and its couplings (DESIGN.md section 3):
//! conductivity, heat capacities, thermal expansion of grains and fluid, with the derived
//! coefficients of the energy balance, the thermal stress and the thermal pressurization.

use super::{MaterialError, Poroelastic};
use crate::kernels::Tensor;

/// Input of [`Thermal::new`], in SI units.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct ThermalParameters {
    /// Thermal conductivity lambda of the saturated medium (W/(m K)): symmetric positive
    /// definite; a tensor whose third row and column are zero is a plane (2D) tensor.
    pub conductivity: Tensor,
    /// Specific heat of the grains c_s (J/(kg K)), >= 0.
    pub solid_specific_heat: f64,
    /// Specific heat of the pore fluid c_w (J/(kg K)), >= 0.
    pub fluid_specific_heat: f64,
    /// Volumetric thermal expansion coefficient of the grains (skeleton) alpha_s (1/K).
    pub solid_expansion: f64,
    /// Volumetric thermal expansion coefficient of the fluid alpha_w (1/K).
    pub fluid_expansion: f64,
}

/// A validated thermal material on its poroelastic skeleton, with the derived quantities:
/// - effective heat capacity C = (1 - n) rho_s c_s + n rho_w c_w (J/(m^3 K));
/// - fluid heat capacity rho_w c_w (J/(m^3 K)), which advects heat with the Darcy flux;
/// - thermal stress coefficient K alpha_s (Pa/K): the effective stress is
///   C : (eps - alpha_s/3 (T - T0) I) = C : eps - K alpha_s (T - T0) I for the drained bulk
///   modulus K (plane strain included: eps_zz = 0 is the total strain);
/// - thermal pressurization coefficient beta_T = (b - n) alpha_s + n alpha_w (1/K), the
///   fluid volume per unit volume and kelvin that heating releases at fixed pressure and
///   strain.
///
/// It keeps the mobility k/mu_w and fluid density of the skeleton, for the Darcy flux that
/// advects heat.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Thermal {
    params: ThermalParameters,
    mean_conductivity: f64,
    heat_capacity: f64,
    fluid_heat_capacity: f64,
    stress_coefficient: f64,
    pressurization: f64,
    mobility: Tensor,
    fluid_density: f64,
}

impl Thermal {
    /// Validate `p` on the skeleton `poro` and derive the coefficients. Errors name the
    /// quantity and its value: a conductivity not positive definite, a negative specific
    /// heat, an effective heat capacity not positive, a non-finite expansion coefficient.
    pub fn new(p: ThermalParameters, poro: &Poroelastic) -> Result<Thermal, MaterialError> {
        let mean_conductivity =
            super::spd_mean(&p.conductivity).map_err(MaterialError::Conductivity)?;
        for (name, value) in [
            ("solid specific heat c_s", p.solid_specific_heat),
            ("fluid specific heat c_w", p.fluid_specific_heat),
        ] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(MaterialError::SpecificHeat { name, value });
            }
        }
        for (name, value) in [
            ("solid thermal expansion alpha_s", p.solid_expansion),
            ("fluid thermal expansion alpha_w", p.fluid_expansion),
        ] {
            if !value.is_finite() {
                return Err(MaterialError::ThermalExpansion { name, value });
            }
        }
        let (n, b) = (poro.porosity(), poro.biot());
        let fluid_heat_capacity = poro.fluid_density() * p.fluid_specific_heat;
        let heat_capacity =
            (1.0 - n) * poro.solid_density() * p.solid_specific_heat + n * fluid_heat_capacity;
        if !(heat_capacity.is_finite() && heat_capacity > 0.0) {
            return Err(MaterialError::HeatCapacity(heat_capacity));
        }
        Ok(Thermal {
            params: p,
            mean_conductivity,
            heat_capacity,
            fluid_heat_capacity,
            stress_coefficient: poro.drained_bulk_modulus() * p.solid_expansion,
            pressurization: (b - n) * p.solid_expansion + n * p.fluid_expansion,
            mobility: *poro.mobility(),
            fluid_density: poro.fluid_density(),
        })
    }

    /// The parameters it was built from.
    pub fn parameters(&self) -> &ThermalParameters {
        &self.params
    }
    /// Conductivity tensor lambda (W/(m K)).
    pub fn conductivity(&self) -> &Tensor {
        &self.params.conductivity
    }
    /// Mean principal conductivity (W/(m K)): the element Peclet number uses it.
    pub fn mean_conductivity(&self) -> f64 {
        self.mean_conductivity
    }
    /// Effective heat capacity (1 - n) rho_s c_s + n rho_w c_w (J/(m^3 K)).
    pub fn heat_capacity(&self) -> f64 {
        self.heat_capacity
    }
    /// Volumetric heat capacity of the fluid rho_w c_w (J/(m^3 K)).
    pub fn fluid_heat_capacity(&self) -> f64 {
        self.fluid_heat_capacity
    }
    /// Thermal diffusivity lambda / C (m^2/s), with the mean conductivity.
    pub fn diffusivity(&self) -> f64 {
        self.mean_conductivity / self.heat_capacity
    }
    /// K alpha_s (Pa/K): the effective stress drops by K alpha_s (T - T0) I.
    pub fn stress_coefficient(&self) -> f64 {
        self.stress_coefficient
    }
    /// beta_T = (b - n) alpha_s + n alpha_w (1/K).
    pub fn pressurization(&self) -> f64 {
        self.pressurization
    }
    /// Volumetric thermal expansion of the fluid alpha_w (1/K) (the crack channel's fluid).
    pub fn fluid_expansion(&self) -> f64 {
        self.params.fluid_expansion
    }
    /// Mobility k/mu_w of the skeleton (m^2/(Pa s)).
    pub fn mobility(&self) -> &Tensor {
        &self.mobility
    }
    /// Fluid density rho_w (kg/m^3).
    pub fn fluid_density(&self) -> f64 {
        self.fluid_density
    }

    /// The parameters and derived quantities with units, one line, for the run log.
    pub fn describe(&self) -> String {
        let p = &self.params;
        format!(
            "thermal: lambda = {:.4e} W/(m K) (mean), c_s = {:.4e} J/(kg K), c_w = {:.4e} J/(kg K), \
             alpha_s = {:.4e} 1/K, alpha_w = {:.4e} 1/K; derived: C = {:.4e} J/(m^3 K), \
             rho_w c_w = {:.4e} J/(m^3 K), diffusivity = {:.4e} m^2/s, K alpha_s = {:.4e} Pa/K, \
             beta_T = {:.4e} 1/K",
            self.mean_conductivity,
            p.solid_specific_heat,
            p.fluid_specific_heat,
            p.solid_expansion,
            p.fluid_expansion,
            self.heat_capacity,
            self.fluid_heat_capacity,
            self.diffusivity(),
            self.stress_coefficient,
            self.pressurization
        )
    }
}

/// An isotropic tensor v I (e.g. a conductivity lambda I, W/(m K)).
pub fn isotropic_tensor(v: f64) -> Tensor {
    [[v, 0.0, 0.0], [0.0, v, 0.0], [0.0, 0.0, v]]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::materials::{Biot, Elastic, Permeability, PoroelasticParameters};

    fn skeleton() -> Poroelastic {
        Poroelastic::new(PoroelasticParameters {
            drained: Elastic::from_young_poisson(10e9, 0.25).unwrap(),
            biot: Biot::Coefficient(0.8),
            fluid_modulus: 2.2e9,
            porosity: 0.2,
            permeability: Permeability::Isotropic(1e-15),
            viscosity: 1e-3,
            solid_density: 2650.0,
            fluid_density: 1000.0,
        })
        .unwrap()
    }

    fn params() -> ThermalParameters {
        ThermalParameters {
            conductivity: isotropic_tensor(2.5),
            solid_specific_heat: 800.0,
            fluid_specific_heat: 4200.0,
            solid_expansion: 3e-5,
            fluid_expansion: 3e-4,
        }
    }

    #[test]
    fn derived_quantities() {
        let t = Thermal::new(params(), &skeleton()).unwrap();
        // C = 0.8 * 2650 * 800 + 0.2 * 1000 * 4200 = 1.696e6 + 8.4e5.
        assert!((t.heat_capacity() - 2.536e6).abs() < 1e-6);
        assert_eq!(t.fluid_heat_capacity(), 4.2e6);
        // K = 10e9 / 1.5; K alpha_s = 2e5 Pa/K.
        assert!((t.stress_coefficient() - 2e5).abs() < 1e-8);
        // beta_T = 0.6 * 3e-5 + 0.2 * 3e-4 = 7.8e-5.
        assert!((t.pressurization() - 7.8e-5).abs() < 1e-18);
        assert!((t.diffusivity() - 2.5 / 2.536e6).abs() < 1e-20);
        assert!(t.describe().contains("beta_T = 7.8000e-5 1/K"));
    }

    #[test]
    fn rejects_bad_values_naming_them() {
        let msg = |p: ThermalParameters| Thermal::new(p, &skeleton()).unwrap_err().to_string();
        let mut p = params();
        p.conductivity = isotropic_tensor(-1.0);
        assert!(msg(p).contains("thermal conductivity"), "{}", msg(p));
        let mut p = params();
        p.solid_specific_heat = -800.0;
        assert!(msg(p).contains("solid specific heat c_s"), "{}", msg(p));
        let mut p = params();
        p.solid_specific_heat = 0.0;
        p.fluid_specific_heat = 0.0;
        assert!(msg(p).contains("effective heat capacity"), "{}", msg(p));
        let mut p = params();
        p.fluid_expansion = f64::NAN;
        assert!(msg(p).contains("fluid thermal expansion"), "{}", msg(p));
        // Negative expansion (water below 4 degC) is valid.
        let mut p = params();
        p.fluid_expansion = -6e-5;
        assert!(Thermal::new(p, &skeleton()).is_ok());
    }
}
