//! Cohesive laws as the crack driver sees them. A [`Law`] owns the history variables of its
//! interface points: their value on a fresh face and on a pre-existing (separated) crack, how
//! they move on with an accepted state, when a point counts as separated, and how a checkpoint
//! stores them. The traction-separation response itself is a pointwise kernel of the physics
//! crate (`kernels::cohesive`). [`CrackState`] holds the history of every interface point and
//! the time each face was split.

use crate::parallel::{all_gather_f64, Fatal};
use mpi::topology::SimpleCommunicator;
use porofrac_physics::kernels::cohesive::{response, CohesiveHistory};
use porofrac_physics::materials::CohesiveLaw;

/// A cohesive law's history variables per interface point.
pub trait Law {
    /// The history of a point on a face just split.
    fn fresh(&self) -> CohesiveHistory;
    /// The history of a point of a pre-existing crack: fully separated, no cohesive traction.
    fn separated(&self) -> CohesiveHistory;
    /// Whether a point with history `h` is separated.
    fn is_separated(&self, h: &CohesiveHistory) -> bool;
    /// The history moved on to the local jump `[opening, slip_1, slip_2]` (m) of an accepted
    /// state.
    fn advance(&self, jump: [f64; 3], h: &CohesiveHistory) -> CohesiveHistory;
    /// The checkpoint arrays of `history` (one value per point each), by name, for a crack
    /// with `slips` slip components (1 in 2D, 2 in 3D).
    fn save(&self, history: &[CohesiveHistory], slips: usize) -> Vec<(&'static str, Vec<f64>)>;
    /// The names of the arrays [`Law::save`] writes.
    fn saved_names(&self, slips: usize) -> Vec<&'static str>;
    /// The history from the checkpoint arrays `arrays`, in the order of [`Law::saved_names`].
    fn load(&self, arrays: &[Vec<f64>], slips: usize) -> Vec<CohesiveHistory>;
}

/// The checkpoint names of the plastic slip's components (a 2D checkpoint has the first).
const SLIP_PLASTIC: [&str; 2] = ["slip_plastic", "slip_plastic_2"];

/// The checkpoint name of the part of d_max grown in shear (a law with G_II != G_f has it).
const D_MAX_SHEAR: &str = "d_max_shear";

/// The linear-softening Camacho-Ortiz law: the largest effective opening d_max (m), the
/// plastic slip of the frictional contact (m) and, with a mode II energy of its own, the part of
/// d_max grown in shear (m).
impl Law for CohesiveLaw {
    fn fresh(&self) -> CohesiveHistory {
        self.fresh_history()
    }
    fn separated(&self) -> CohesiveHistory {
        CohesiveHistory {
            d_max: self.critical_opening(),
            slip_plastic: [0.0; 2],
            d_max_shear: 0.0,
        }
    }
    fn is_separated(&self, h: &CohesiveHistory) -> bool {
        CohesiveLaw::is_separated(self, h)
    }
    fn advance(&self, jump: [f64; 3], h: &CohesiveHistory) -> CohesiveHistory {
        response(self, jump, h).history
    }
    fn save(&self, history: &[CohesiveHistory], slips: usize) -> Vec<(&'static str, Vec<f64>)> {
        let mut arrays = vec![("d_max", history.iter().map(|h| h.d_max).collect())];
        for (i, name) in SLIP_PLASTIC.iter().enumerate().take(slips) {
            arrays.push((name, history.iter().map(|h| h.slip_plastic[i]).collect()));
        }
        if self.has_shear_energy() {
            arrays.push((D_MAX_SHEAR, history.iter().map(|h| h.d_max_shear).collect()));
        }
        arrays
    }
    fn saved_names(&self, slips: usize) -> Vec<&'static str> {
        let mut names = vec!["d_max"];
        names.extend(&SLIP_PLASTIC[..slips]);
        if self.has_shear_energy() {
            names.push(D_MAX_SHEAR);
        }
        names
    }
    fn load(&self, arrays: &[Vec<f64>], slips: usize) -> Vec<CohesiveHistory> {
        (0..arrays[0].len())
            .map(|k| CohesiveHistory {
                d_max: arrays[0][k],
                slip_plastic: std::array::from_fn(
                    |i| if i < slips { arrays[1 + i][k] } else { 0.0 },
                ),
                d_max_shear: arrays.get(1 + slips).map_or(0.0, |a| a[k]),
            })
            .collect()
    }
}

/// The state of the interface: the cohesive history of every interface point (face by face,
/// `points` per face) at the last accepted station, the time each face was split (s: 0 for the
/// starting cracks, t_n for those split in the step [t_n, t_{n+1}]), and each face's material
/// (an index into the laws the methods take: the law of the bulk material on the face's '+'
/// side).
pub struct CrackState {
    pub history: Vec<CohesiveHistory>,
    pub exposed: Vec<f64>,
    pub material: Vec<usize>,
    points: usize,
    /// Slip components of a jump: the space dimension less 1.
    slips: usize,
}

impl CrackState {
    /// The state of the faces a `dim`-dimensional body starts with, face f of material
    /// `material[f]` with the law `laws[material[f]]`, with `points` points each: fresh (bonded)
    /// where `bonded(material)` (an intact interface), else separated (a pre-existing crack).
    pub fn new(
        laws: &[&dyn Law],
        (material, bonded): (Vec<usize>, &dyn Fn(usize) -> bool),
        points: usize,
        dim: usize,
    ) -> CrackState {
        let start = |m: usize| match bonded(m) {
            true => laws[m].fresh(),
            false => laws[m].separated(),
        };
        let history = (material.iter())
            .flat_map(|&m| std::iter::repeat_n(start(m), points))
            .collect();
        CrackState {
            history,
            exposed: vec![0.0; material.len()],
            material,
            points,
            slips: dim - 1,
        }
    }

    /// Grows the state to the faces of `material` (the faces it has, then the new ones), the
    /// new ones fresh and split at `t` (s).
    pub fn grow(&mut self, laws: &[&dyn Law], material: Vec<usize>, t: f64) {
        for &m in &material[self.material.len()..] {
            let fresh = laws[m].fresh();
            self.history.extend(std::iter::repeat_n(fresh, self.points));
        }
        self.exposed.resize(material.len(), t);
        self.material = material;
    }

    /// Moves the history of the points `accepted` (index, local jump (m)) on to the accepted
    /// state, each with its face's law. Each rank moves its own faces' points.
    pub fn advance(&mut self, laws: &[&dyn Law], accepted: &[(usize, [f64; 3])]) {
        for &(k, jump) in accepted {
            let law = laws[self.material[k / self.points]];
            self.history[k] = law.advance(jump, &self.history[k]);
        }
    }

    /// The checkpoint arrays of the state, the same on every rank: each face's history from the
    /// rank that owns it (`owned`: this rank's faces; the others' copies are not kept up to date
    /// here), and the split times. `law` is any of the case's laws: a law's type decides how
    /// its history is stored, not its parameters. Collective.
    pub fn save(
        &self,
        world: &SimpleCommunicator,
        law: &dyn Law,
        owned: &[usize],
    ) -> Vec<(&'static str, Vec<f64>)> {
        // (point index, value per array) of this rank's points, gathered from every rank
        let names = law.saved_names(self.slips);
        let mut mine = Vec::with_capacity(owned.len() * self.points * (names.len() + 1));
        let arrays = law.save(&self.history, self.slips);
        for &f in owned {
            for k in f * self.points..(f + 1) * self.points {
                mine.push(k as f64);
                mine.extend(arrays.iter().map(|(_, a)| a[k]));
            }
        }
        let all = all_gather_f64(world, &mine);
        let mut merged: Vec<Vec<f64>> = arrays.into_iter().map(|(_, a)| a).collect();
        for row in all.chunks_exact(names.len() + 1) {
            let k = row[0] as usize;
            for (a, &v) in merged.iter_mut().zip(&row[1..]) {
                a[k] = v;
            }
        }
        let mut out: Vec<(&'static str, Vec<f64>)> = names.into_iter().zip(merged).collect();
        out.push(("exposed", self.exposed.clone()));
        out
    }

    /// The names of the arrays [`CrackState::save`] writes.
    pub fn saved_names(&self, law: &dyn Law) -> Vec<&'static str> {
        let mut names = law.saved_names(self.slips);
        names.push("exposed");
        names
    }

    /// Takes the state back from the checkpoint arrays `arrays` (in the order of
    /// [`CrackState::saved_names`]).
    pub fn load(&mut self, law: &dyn Law, arrays: &[Vec<f64>]) -> Result<(), Fatal> {
        let (exposed, history) = arrays.split_last().expect("the split times");
        self.history = law.load(history, self.slips);
        self.exposed = exposed.clone();
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Requirement (restart): a checkpoint keeps every plastic slip component of the crack's
    /// dimension bit for bit, and a 2D checkpoint has the arrays it always had (d_max and
    /// slip_plastic), so that older checkpoints restart; a law with a mode II energy of its own
    /// also keeps the part of d_max grown in shear.
    #[test]
    fn the_history_round_trips_through_the_checkpoint_arrays_in_2d_and_3d() {
        let law = super::super::test_law(1e13, 0.6);
        let shear = CohesiveLaw::new(porofrac_physics::materials::CohesiveParameters {
            shear_fracture_energy: 300.0,
            ..*law.parameters()
        })
        .unwrap();
        let history = [
            CohesiveHistory {
                d_max: 3e-5,
                slip_plastic: [1e-7, -2e-7],
                d_max_shear: 1e-5,
            },
            law.separated(),
        ];
        assert_eq!(law.saved_names(1), ["d_max", "slip_plastic"]);
        assert_eq!(
            law.saved_names(2),
            ["d_max", "slip_plastic", "slip_plastic_2"]
        );
        assert_eq!(
            shear.saved_names(1),
            ["d_max", "slip_plastic", "d_max_shear"]
        );
        for (law, with_shear) in [(&law, false), (&shear, true)] {
            for slips in [1, 2] {
                let saved = law.save(&history, slips);
                let names: Vec<_> = saved.iter().map(|(n, _)| *n).collect();
                assert_eq!(names, law.saved_names(slips));
                let arrays: Vec<Vec<f64>> = saved.into_iter().map(|(_, a)| a).collect();
                let back = law.load(&arrays, slips);
                for (b, h) in back.iter().zip(&history) {
                    assert_eq!(b.d_max, h.d_max);
                    assert_eq!(b.slip_plastic[..slips], h.slip_plastic[..slips]);
                    let shear = if with_shear { h.d_max_shear } else { 0.0 };
                    assert_eq!(b.d_max_shear, shear);
                }
            }
        }
    }
}
