//! `[solver]`: the solver preset and the `[solver.petsc]` options.

use super::doc::{biot_only, Doc, InputError, Loc};
use super::physics::Model;
use serde::de::{self, Deserializer, MapAccess, Visitor};
use serde::Deserialize;
use std::fmt;
use toml::Spanned;

/// Solver presets.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Preset {
    /// CG + GAMG with the rigid-body near-null space.
    Gamg,
    /// MUMPS LU.
    Direct,
    /// FGMRES + PCFIELDSPLIT on the fields u and p (model biot).
    Fieldsplit,
}

impl Preset {
    /// The `preset` string of the case file.
    pub fn as_str(&self) -> &'static str {
        match self {
            Preset::Gamg => "gamg",
            Preset::Direct => "direct",
            Preset::Fieldsplit => "fieldsplit",
        }
    }
}

/// One `[solver.petsc]` entry.
#[derive(Debug, Clone, PartialEq)]
pub struct PetscOption {
    /// Option name without the leading dash (`ksp_rtol`).
    pub name: String,
    /// The value; `None` for a flag (`""` or `true`).
    pub value: Option<String>,
    pub loc: Loc,
}

/// `[solver]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Solver {
    /// Default: `Gamg` for elasticity, `Fieldsplit` for biot.
    pub preset: Preset,
    /// `[solver.petsc]` in file order; `false` entries are dropped.
    pub petsc: Vec<PetscOption>,
    /// `max_cuts` (model biot, fixed steps): how many times a step whose Newton solve failed
    /// may be halved below the station's step before the run stops (exit code 3); each
    /// accepted sub-step doubles it back. >= 0 (0: the first failure stops the run), default 8.
    pub max_cuts: usize,
    /// `relaxation_steps` (model biot with `[fracture]`): the most pseudo-time steps of the
    /// station relaxation, the last resort after Newton failed with every line search. >= 1,
    /// default 200.
    pub relaxation_steps: usize,
}

/// The default of `[solver] max_cuts`.
const DEFAULT_MAX_CUTS: usize = 8;
/// The default of `[solver] relaxation_steps`.
const DEFAULT_RELAXATION_STEPS: usize = 200;

impl Solver {
    /// `[solver.petsc]` as (`-name`, value) pairs WITH the leading dash, ready for
    /// PetscOptionsSetValue; `None` for flags.
    pub fn petsc_options(&self) -> Vec<(String, Option<String>)> {
        self.petsc
            .iter()
            .map(|o| (format!("-{}", o.name), o.value.clone()))
            .collect()
    }
}

/// `[solver]`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawSolver {
    /// `"gamg"` (CG + GAMG with rigid-body near-null space, default for elasticity), `"direct"`
    /// (MUMPS) or `"fieldsplit"` (biot: FGMRES + PCFIELDSPLIT on u and p, default for biot).
    pub(super) preset: Option<Spanned<String>>,
    /// `[solver.petsc]`: PETSc options without the leading dash; string, number or bool values
    /// (`""` or `true`: a flag; `false`: omitted).
    pub(super) petsc: Option<PetscTable>,
    /// biot, fixed steps: halvings of a failed step before the run stops, >= 0 (default 8).
    pub(super) max_cuts: Option<Spanned<i64>>,
    /// biot with `[fracture]`: most pseudo-time steps of the station relaxation, >= 1
    /// (default 200).
    pub(super) relaxation_steps: Option<Spanned<i64>>,
}

/// A `[solver.petsc]` value.
pub(super) enum PetscValue {
    Str(String),
    Int(i64),
    Float(f64),
    Bool(bool),
}

impl<'de> Deserialize<'de> for PetscValue {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<PetscValue, D::Error> {
        struct V;
        impl Visitor<'_> for V {
            type Value = PetscValue;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a string, number or boolean")
            }
            fn visit_bool<E: de::Error>(self, v: bool) -> Result<PetscValue, E> {
                Ok(PetscValue::Bool(v))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<PetscValue, E> {
                Ok(PetscValue::Int(v))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<PetscValue, E> {
                i64::try_from(v)
                    .map(PetscValue::Int)
                    .map_err(|_| E::custom("integer out of range"))
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<PetscValue, E> {
                Ok(PetscValue::Float(v))
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<PetscValue, E> {
                Ok(PetscValue::Str(v.to_string()))
            }
        }
        d.deserialize_any(V)
    }
}

/// `[solver.petsc]` with key spans.
pub(super) struct PetscTable(Vec<(Spanned<String>, Spanned<PetscValue>)>);

impl<'de> Deserialize<'de> for PetscTable {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<PetscTable, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = PetscTable;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a table of PETSc options")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<PetscTable, A::Error> {
                let mut out = Vec::new();
                while let Some(k) = map.next_key::<Spanned<String>>()? {
                    let v = map.next_value::<Spanned<PetscValue>>()?;
                    out.push((k, v));
                }
                out.sort_by_key(|(k, _)| k.span().start);
                Ok(PetscTable(out))
            }
        }
        d.deserialize_map(V)
    }
}

pub(super) const PRESETS: [&str; 3] = ["gamg", "direct", "fieldsplit"];

impl Doc<'_> {
    /// `[solver]` of a case of `model`; `adaptive`: `[time] adapt = true`; `cracks`: the case
    /// has `[fracture]`.
    pub(super) fn solver(
        &self,
        raw: Option<RawSolver>,
        model: Model,
        (adaptive, cracks): (bool, bool),
    ) -> Result<Solver, InputError> {
        let (preset, table, max_cuts, relaxation_steps) = match raw {
            Some(s) => (s.preset, s.petsc, s.max_cuts, s.relaxation_steps),
            None => (None, None, None, None),
        };
        let max_cuts = match &max_cuts {
            None => DEFAULT_MAX_CUTS,
            Some(n) => {
                const KEY: &str = "[solver] max_cuts";
                if model != Model::Biot {
                    return Err(self.err(
                        &n.span(),
                        KEY,
                        biot_only("max_cuts (halvings of a failed time step) is a key", model),
                    ));
                }
                if adaptive {
                    return Err(self.err(
                        &n.span(),
                        KEY,
                        "max_cuts applies to fixed steps: with [time] adapt = true the step \
                         controller cuts a failed step (by [time] cut, down to dt_min)",
                    ));
                }
                self.count(n, KEY, 0, "halvings")?
            }
        };
        let relaxation_steps = match &relaxation_steps {
            None => DEFAULT_RELAXATION_STEPS,
            Some(n) => {
                const KEY: &str = "[solver] relaxation_steps";
                if model != Model::Biot {
                    return Err(self.err(
                        &n.span(),
                        KEY,
                        biot_only(
                            "relaxation_steps (of the pseudo-time station relaxation) is a key",
                            model,
                        ),
                    ));
                }
                if !cracks {
                    return Err(self.err(
                        &n.span(),
                        KEY,
                        "relaxation_steps applies to cases with [fracture] (the station \
                         relaxation is the last resort of a crack station whose Newton solve \
                         failed)",
                    ));
                }
                self.count(n, KEY, 1, "pseudo-time steps")?
            }
        };
        let preset = match &preset {
            Some(p) => match self.choice(p, "[solver] preset", "preset", &PRESETS)? {
                0 => Preset::Gamg,
                1 => Preset::Direct,
                _ if model != Model::Biot => {
                    return Err(self.err(
                        &p.span(),
                        "[solver] preset",
                        biot_only(
                            "preset \"fieldsplit\" splits the fields u and p; it is a preset",
                            model,
                        ),
                    ))
                }
                _ => Preset::Fieldsplit,
            },
            None if model == Model::Biot => Preset::Fieldsplit,
            None => Preset::Gamg,
        };
        let mut petsc = Vec::new();
        for (k, v) in table.map(|t| t.0).unwrap_or_default() {
            let name = k.get_ref();
            let key = format!("[solver.petsc] {name}");
            if let Some(stripped) = name.strip_prefix('-') {
                return Err(self.err(
                    &k.span(),
                    &key,
                    format!(
                        "write PETSc option names without the leading dash: {}",
                        stripped.trim_start_matches('-')
                    ),
                ));
            }
            if name.is_empty() || !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
                return Err(self.err(
                    &k.span(),
                    &key,
                    "expected a PETSc option name of letters, digits and '_' (such as ksp_rtol)",
                ));
            }
            let value = match v.get_ref() {
                PetscValue::Bool(false) => continue,
                PetscValue::Bool(true) => None,
                PetscValue::Str(s) if s.is_empty() => None,
                PetscValue::Str(s) => Some(s.clone()),
                PetscValue::Int(i) => Some(i.to_string()),
                PetscValue::Float(f) => Some(format!("{f:?}")),
            };
            petsc.push(PetscOption {
                name: name.clone(),
                value,
                loc: self.loc(&v.span(), &key),
            });
        }
        Ok(Solver {
            preset,
            petsc,
            max_cuts,
            relaxation_steps,
        })
    }
}
