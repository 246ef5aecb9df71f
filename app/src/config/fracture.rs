//! `[fracture]`: the cracks a case starts with, where cracks may grow, the cohesive law, contact
//! and a prescribed fluid pressure on the lips (DESIGN.md s.3 and s.7).

use super::doc::{Doc, InputError, Loc, QuantityList};
use super::physics::Model;
use super::units::{self, Quantity};
use serde::Deserialize;
use toml::Spanned;

/// `[fracture]`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawFracture {
    /// Facet groups split at the start: pre-existing cracks and notches.
    cracks: Option<Spanned<Vec<Spanned<String>>>>,
    /// Facet groups a crack may grow along (default: every interior facet).
    paths: Option<Spanned<Vec<Spanned<String>>>>,
    /// Facet groups where a new crack may nucleate away from the existing ones (default: none).
    nucleation: Option<Spanned<Vec<Spanned<String>>>>,
    /// sigma_t, Pa, > 0.
    tensile_strength: Spanned<Quantity>,
    /// G_f, J/m^2, > 0.
    fracture_energy: Spanned<Quantity>,
    /// G_II, J/m^2, > 0 (default G_f).
    shear_fracture_energy: Option<Spanned<Quantity>>,
    /// beta, >= 0 (default 1).
    mixed_mode_weight: Option<Spanned<Quantity>>,
    /// Normal penalty of closed lips, Pa/m, > 0 (default: 100 E / h, see [`Fracture`]).
    contact_stiffness: Option<Spanned<Quantity>>,
    /// Coulomb friction coefficient of closed lips, >= 0 (default 0.6).
    friction: Option<Spanned<Quantity>>,
    /// A uniform fluid pressure prescribed on the lips of every crack, Pa (model elasticity).
    lip_pressure: Option<Spanned<Quantity>>,
    /// Carter leak-off coefficient C_L, m/s^(1/2), >= 0 (default 0; model biot).
    leakoff_coefficient: Option<Spanned<Quantity>>,
    /// Residual hydraulic aperture w_r of the crack channel, m, > 0 (default 1e-3 d_c; model
    /// biot).
    residual_aperture: Option<Spanned<Quantity>>,
    /// The time zeta of the cohesive law's viscous regularization, s, >= 0 (default 0; model
    /// biot).
    viscous_regularization: Option<Spanned<Quantity>>,
    /// Most split-and-re-solve rounds in one time station, >= 1 (default 100; model biot).
    max_resolves: Option<Spanned<i64>>,
    /// The crack mouth, m: where history.csv reads the mouth pressure and opening (model biot;
    /// default: the injection point, if any).
    mouth: Option<QuantityList>,
}

/// `[fracture]`, resolved (SI units).
#[derive(Debug, Clone, PartialEq)]
pub struct Fracture {
    /// Facet groups split at the start, with the location of each name.
    pub cracks: Vec<(String, Loc)>,
    /// Facet groups cracks may grow along; empty: every interior facet.
    pub paths: Vec<(String, Loc)>,
    /// Facet groups of interior facets where a crack nucleates: an unsplit facet with no vertex
    /// on a crack splits when the normal effective stress across it reaches sigma_t (the most
    /// loaded one per re-solve). Empty: cracks only grow from their tips.
    pub nucleation: Vec<(String, Loc)>,
    /// Tensile strength sigma_t, Pa.
    pub tensile_strength: f64,
    /// Fracture energy G_f, J/m^2 (mode I).
    pub fracture_energy: f64,
    /// Mode II fracture energy G_II, J/m^2; `None`: G_f (the plain Camacho-Ortiz law).
    pub shear_fracture_energy: Option<f64>,
    /// Mixed-mode weight beta (-).
    pub mixed_mode_weight: f64,
    /// Normal contact penalty, Pa/m; `None`: 100 E / h with the material's Young's modulus E and
    /// the shortest cell edge h, stiff against the cells around the crack yet well conditioned.
    pub contact_stiffness: Option<f64>,
    /// Coulomb friction coefficient (-).
    pub friction: f64,
    /// A uniform fluid pressure on the lips, Pa.
    pub lip_pressure: Option<f64>,
    /// Carter leak-off coefficient C_L, m/s^(1/2): each crack face, while open (wetted), loses
    /// 2 C_L / sqrt(t - t0) (m/s, both faces together) from the time t0 it was split (0 for the
    /// starting cracks); 0: none. For impermeable-matrix models (DESIGN.md s.3).
    pub leakoff_coefficient: f64,
    /// Residual hydraulic aperture w_r, m: the cubic-law conductivity of the crack channel is
    /// max(w, w_r)^3 / (12 mu_w), so closed and freshly split faces conduct; it is also the
    /// opening at which a face counts as wetted for the leak-off. `None`: 1e-3 d_c, with the
    /// cohesive law's critical opening d_c = 2 G_f / sigma_t.
    pub residual_aperture: Option<f64>,
    /// The time zeta (s) of the viscous regularization of the cohesive law (Gao and Bower 2004):
    /// a traction zeta (sigma_t/d_c) d(delta)/dt resisting the rate of the jump delta; 0: none.
    /// A step shorter than zeta converges through the softening where a point would snap open.
    pub viscous_regularization: f64,
    /// The most split-and-re-solve rounds in one time station (model biot), >= 1: a station
    /// whose tips still violate the criterion after this many re-solves goes on with a warning
    /// (default 100).
    pub max_resolves: usize,
    /// The crack mouth (m, z = 0 in 2D), if given: history.csv's mouth_pressure and
    /// mouth_opening are read there.
    pub mouth: Option<([f64; 3], Loc)>,
    /// Location of the `[fracture]` header.
    pub loc: Loc,
}

impl Doc<'_> {
    /// `[fracture]` of a case of `model`.
    pub(super) fn fracture(
        &self,
        raw: Spanned<RawFracture>,
        model: Model,
    ) -> Result<Fracture, InputError> {
        let loc = self.loc(&raw.span(), "[fracture]");
        let f = raw.into_inner();
        let groups = |list: &Option<Spanned<Vec<Spanned<String>>>>, key: &str| {
            let mut out = Vec::new();
            for g in list.iter().flat_map(|l| l.get_ref()) {
                let name = g.get_ref().trim();
                if name.is_empty() {
                    return Err(self.err(&g.span(), key, "expected a facet group name"));
                }
                out.push((name.to_string(), self.loc(&g.span(), key)));
            }
            Ok(out)
        };
        let at_least = |q: &Option<Spanned<Quantity>>, dim, key: &str, default: f64| match q {
            None => Ok(default),
            Some(q) => {
                let v = self.quantity(q, dim, key)?;
                if v >= 0.0 {
                    Ok(v)
                } else {
                    Err(self.err(
                        &q.span(),
                        key,
                        format!("expected a number >= 0, got {}", self.lit(&q.span())),
                    ))
                }
            }
        };
        Ok(Fracture {
            cracks: groups(&f.cracks, "[fracture] cracks")?,
            paths: groups(&f.paths, "[fracture] paths")?,
            nucleation: groups(&f.nucleation, "[fracture] nucleation")?,
            tensile_strength: self.positive(
                &f.tensile_strength,
                units::STRESS,
                "[fracture] tensile_strength",
            )?,
            fracture_energy: self.positive(
                &f.fracture_energy,
                units::FRACTURE_ENERGY,
                "[fracture] fracture_energy",
            )?,
            shear_fracture_energy: f
                .shear_fracture_energy
                .as_ref()
                .map(|q| {
                    self.positive(
                        q,
                        units::FRACTURE_ENERGY,
                        "[fracture] shear_fracture_energy",
                    )
                })
                .transpose()?,
            mixed_mode_weight: at_least(
                &f.mixed_mode_weight,
                units::DIMENSIONLESS,
                "[fracture] mixed_mode_weight",
                1.0,
            )?,
            contact_stiffness: f
                .contact_stiffness
                .as_ref()
                .map(|q| self.positive(q, units::FORCE_DENSITY, "[fracture] contact_stiffness"))
                .transpose()?,
            friction: at_least(
                &f.friction,
                units::DIMENSIONLESS,
                "[fracture] friction",
                0.6,
            )?,
            lip_pressure: f
                .lip_pressure
                .as_ref()
                .map(|q| self.quantity(q, units::PRESSURE, "[fracture] lip_pressure"))
                .transpose()?,
            leakoff_coefficient: at_least(
                &f.leakoff_coefficient,
                units::LEAKOFF_COEFFICIENT,
                "[fracture] leakoff_coefficient",
                0.0,
            )?,
            residual_aperture: f
                .residual_aperture
                .as_ref()
                .map(|q| self.positive(q, units::LENGTH, "[fracture] residual_aperture"))
                .transpose()?,
            viscous_regularization: match &f.viscous_regularization {
                Some(z) if model != Model::Biot => {
                    return Err(self.err(
                        &z.span(),
                        "[fracture] viscous_regularization",
                        "it resists the rate of the opening, and only model = \"biot\" steps \
                         in time: viscous_regularization is for model = \"biot\"",
                    ))
                }
                z => at_least(z, units::TIME, "[fracture] viscous_regularization", 0.0)?,
            },
            max_resolves: match &f.max_resolves {
                None => 100,
                Some(n) if model != Model::Biot => {
                    return Err(self.err(
                        &n.span(),
                        "[fracture] max_resolves",
                        "cracks grow only under model = \"biot\" (elasticity solves once with \
                         the cracks it starts with): max_resolves is for model = \"biot\"",
                    ))
                }
                Some(n) => self.count(n, "[fracture] max_resolves", 1, "re-solves")?,
            },
            mouth: match &f.mouth {
                Some(m) if model != Model::Biot => return Err(self.err(
                    &m.span(),
                    "[fracture] mouth",
                    "the mouth pressure and opening are history.csv columns of model = \"biot\"",
                )),
                Some(m) => Some((
                    self.point(m, "[fracture] mouth")?.0,
                    self.loc(&m.span(), "[fracture] mouth"),
                )),
                None => None,
            },
            loc,
        })
    }
}
