//! `[[interface]]`: facet groups with a cohesive law of their own (a dam-foundation joint, a
//! natural fracture), intact or open at the start; `[fracture]`'s law holds everywhere else
//! (DESIGN.md s.3).

use super::doc::{Doc, InputError, Loc};
use super::fracture::Fracture;
use super::units::{self, Dimension, Quantity};
use serde::Deserialize;
use toml::Spanned;

/// `[[interface]]`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawInterface {
    /// The facet group (interior facets).
    group: Spanned<String>,
    /// "intact" (default), "open" or "weak": see [`InterfaceStart`].
    state: Option<Spanned<String>>,
    /// sigma_t, Pa, > 0 (default [fracture]'s).
    tensile_strength: Option<Spanned<Quantity>>,
    /// G_f, J/m^2, > 0 (default [fracture]'s).
    fracture_energy: Option<Spanned<Quantity>>,
    /// G_II, J/m^2, > 0 (default [fracture]'s if it gives one, else this table's G_f).
    shear_fracture_energy: Option<Spanned<Quantity>>,
    /// beta, >= 0 (default [fracture]'s).
    mixed_mode_weight: Option<Spanned<Quantity>>,
    /// Coulomb friction coefficient of the closed state, >= 0 (default [fracture]'s).
    friction: Option<Spanned<Quantity>>,
    /// Cohesion of the closed state, Pa, >= 0 (default 0).
    cohesion: Option<Spanned<Quantity>>,
    /// Residual hydraulic aperture w_r, m, > 0 (default 1e-3 d_c of this law).
    residual_aperture: Option<Spanned<Quantity>>,
    /// The viscous regularization's time zeta, s, >= 0 (default [fracture]'s).
    viscous_regularization: Option<Spanned<Quantity>>,
}

/// How an interface starts (`state`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InterfaceStart {
    /// `"intact"` (the default): interface elements from the start, bonded: the law's stiff
    /// first branch carries the traction until it reaches the strength, then the law softens
    /// (an intrinsic cohesive zone, the usual model of a dam-foundation joint).
    Intact,
    /// `"open"`: interface elements from the start, separated: no tension, contact and friction
    /// (with the cohesion lost) when closed.
    Open,
    /// `"weak"`: no interface elements until the growth criterion splits a facet at the
    /// interface's own strength (a weak plane a crack may run along or nucleate on).
    Weak,
}

/// `[[interface]]`, resolved (SI units); the keys it does not give are `[fracture]`'s.
#[derive(Debug, Clone, PartialEq)]
pub struct Interface {
    /// The facet group and the location of its name.
    pub group: String,
    pub loc: Loc,
    /// How it starts.
    pub start: InterfaceStart,
    /// Its cohesive law.
    pub law: CohesiveProperties,
}

/// The properties of a cohesive law as a case gives them (SI units).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CohesiveProperties {
    /// Tensile strength sigma_t, Pa: the cohesive peak and the criterion's threshold.
    pub tensile_strength: f64,
    /// Fracture energy G_f, J/m^2 (mode I).
    pub fracture_energy: f64,
    /// Mode II fracture energy G_II, J/m^2 (the shear strength is beta sigma_t); `None`: G_f.
    pub shear_fracture_energy: Option<f64>,
    /// Mixed-mode weight beta (-).
    pub mixed_mode_weight: f64,
    /// Coulomb friction coefficient of closed lips (-).
    pub friction: f64,
    /// Cohesion of closed lips, Pa, degraded with the damage.
    pub cohesion: f64,
    /// Residual hydraulic aperture w_r, m; `None`: 1e-3 d_c of this law.
    pub residual_aperture: Option<f64>,
    /// The time zeta (s) of the viscous regularization ([`Fracture::viscous_regularization`]).
    pub viscous_regularization: f64,
}

impl CohesiveProperties {
    /// `[fracture]`'s law (no cohesion).
    pub fn of_fracture(f: &Fracture) -> Self {
        CohesiveProperties {
            tensile_strength: f.tensile_strength,
            fracture_energy: f.fracture_energy,
            shear_fracture_energy: f.shear_fracture_energy,
            mixed_mode_weight: f.mixed_mode_weight,
            friction: f.friction,
            cohesion: 0.0,
            residual_aperture: f.residual_aperture,
            viscous_regularization: f.viscous_regularization,
        }
    }
}

impl Doc<'_> {
    /// The `[[interface]]` tables, on the `[fracture]` law `fracture` (required with any).
    pub(super) fn interfaces(
        &self,
        raw: Vec<Spanned<RawInterface>>,
        fracture: Option<&Fracture>,
    ) -> Result<Vec<Interface>, InputError> {
        let mut out: Vec<Interface> = Vec::new();
        for table in raw {
            let header = table.span();
            let Some(f) = fracture else {
                return Err(self.err(
                    &header,
                    "[[interface]]",
                    "an interface is a place cracks open: it needs [fracture] (whose cohesive law \
                     holds everywhere else and gives the keys an interface leaves out)",
                ));
            };
            let i = table.into_inner();
            const GROUP: &str = "[[interface]] group";
            let group = self.non_empty(&i.group, GROUP)?;
            let loc = self.loc(&i.group.span(), GROUP);
            if let Some(other) = out.iter().find(|o| o.group == group) {
                return Err(self.err(
                    &i.group.span(),
                    GROUP,
                    format!(
                        "group \"{group}\" has an [[interface]] table already (line {}): one \
                         table per group",
                        other.loc.line
                    ),
                ));
            }
            // the key's value in `dim`, `default` when absent; > 0 if `positive`, else >= 0
            let or = |q: &Option<Spanned<Quantity>>,
                      (key, dim): (&str, Dimension),
                      default: f64,
                      positive: bool| {
                let Some(q) = q else { return Ok(default) };
                let key = format!("[[interface]] {key}");
                if positive {
                    return self.positive(q, dim, &key);
                }
                let v = self.quantity(q, dim, &key)?;
                if v >= 0.0 {
                    Ok(v)
                } else {
                    Err(self.err(
                        &q.span(),
                        &key,
                        format!("expected a number >= 0, got {}", self.lit(&q.span())),
                    ))
                }
            };
            let start = match &i.state {
                None => InterfaceStart::Intact,
                Some(s) => match s.get_ref().as_str() {
                    "intact" => InterfaceStart::Intact,
                    "open" => InterfaceStart::Open,
                    "weak" => InterfaceStart::Weak,
                    other => {
                        return Err(self.err(
                            &s.span(),
                            "[[interface]] state",
                            format!("expected \"intact\", \"open\" or \"weak\", got \"{other}\""),
                        ))
                    }
                },
            };
            out.push(Interface {
                group,
                loc,
                start,
                law: CohesiveProperties {
                    tensile_strength: or(
                        &i.tensile_strength,
                        ("tensile_strength", units::STRESS),
                        f.tensile_strength,
                        true,
                    )?,
                    fracture_energy: or(
                        &i.fracture_energy,
                        ("fracture_energy", units::FRACTURE_ENERGY),
                        f.fracture_energy,
                        true,
                    )?,
                    shear_fracture_energy: match &i.shear_fracture_energy {
                        Some(q) => Some(self.positive(
                            q,
                            units::FRACTURE_ENERGY,
                            "[[interface]] shear_fracture_energy",
                        )?),
                        None => f.shear_fracture_energy,
                    },
                    mixed_mode_weight: or(
                        &i.mixed_mode_weight,
                        ("mixed_mode_weight", units::DIMENSIONLESS),
                        f.mixed_mode_weight,
                        false,
                    )?,
                    friction: or(
                        &i.friction,
                        ("friction", units::DIMENSIONLESS),
                        f.friction,
                        false,
                    )?,
                    cohesion: or(&i.cohesion, ("cohesion", units::STRESS), 0.0, false)?,
                    residual_aperture: i
                        .residual_aperture
                        .as_ref()
                        .map(|q| self.positive(q, units::LENGTH, "[[interface]] residual_aperture"))
                        .transpose()?,
                    viscous_regularization: or(
                        &i.viscous_regularization,
                        ("viscous_regularization", units::TIME),
                        f.viscous_regularization,
                        false,
                    )?,
                },
            });
        }
        Ok(out)
    }
}
