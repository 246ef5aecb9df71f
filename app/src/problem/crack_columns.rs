//! The crack columns of history.csv: the pressure at the injection point or the mouth, the crack
//! length (split tips) and the open length of each wing (where the opening reaches the critical
//! opening), the mouth opening, and the splits and re-solves of the step; with intact interfaces,
//! their cracked and separated lengths. Both lengths are reported because a
//! cohesive crack has two: the split length is the cohesive-zone tip (what an LEFM vertex's
//! half-length compares with, DESIGN.md s.8), the open length trails it by the process zone.

use super::fields::visit_lips;
use super::model::Model;
use super::observers::{Accepted, Column, Observer};
use super::system::System;
use super::P;
use crate::fracture::distance;
use crate::history::Cell;
use crate::parallel::Fatal;
use crate::state::LocalValues;
use mpi::collective::SystemOperation;
use mpi::topology::SimpleCommunicator;
use mpi::traits::*;
use porofrac_physics::assembly::DofValues;
use std::collections::BTreeMap;

/// The crack columns of a run with cracks.
pub struct CrackColumns {
    /// The crack's mouth (m), if it has one, with the name of its pressure column: where the
    /// fluid enters (`injection_pressure`) or `[fracture] mouth` (`mouth_pressure`); the
    /// pressure and the opening are read there.
    pub mouth: Option<([f64; 3], &'static str)>,
    /// The number of tips the run started with (a column each).
    pub tips: usize,
}

impl Observer for CrackColumns {
    fn columns(&self) -> Vec<Column> {
        let mut columns = Vec::new();
        if let Some((_, name)) = self.mouth {
            columns.push(Column::new(name, "Pa"));
        }
        columns.push(Column::new("crack_length", "m"));
        columns.extend((0..self.tips).map(|k| Column::new(format!("crack_length_{k}"), "m")));
        columns.extend((0..self.tips).map(|k| Column::new(format!("open_length_{k}"), "m")));
        if self.mouth.is_some() {
            columns.push(Column::new("mouth_opening", "m"));
        }
        columns.extend([Column::new("splits", "-"), Column::new("resolves", "-")]);
        columns
    }
    fn observe(&mut self, s: &Accepted<'_, '_>) -> Result<Vec<Cell>, Fatal> {
        let at = self.mouth.map(|m| m.0);
        let mut row = crack_columns(s.world, s.model, s.sys, s.state, at, s.tips)?;
        row.extend([s.splits as f64, s.resolves as f64]);
        Ok(row.into_iter().map(Cell::Number).collect())
    }
}

/// The history.csv crack columns of a step: injection pressure (Pa, at the first point source, a
/// crack node) if any, total crack length (m, one lip), the distance from the injection point (or
/// the origin) to each tip (m), the open length of each wing (m, [`open_lengths`]), the opening at
/// the injection point (m) if any. Collective.
fn crack_columns(
    world: &SimpleCommunicator,
    model: &Model<'_>,
    sys: &System,
    state: &LocalValues,
    injection_at: Option<[f64; 3]>,
    tips: &[usize],
) -> Result<Vec<f64>, Fatal> {
    let (mesh, dofs, rank) = (&sys.disc.mesh, &sys.disc.dofs, sys.disc.rank);
    let mut out = Vec::new();
    let h = 1e-9 * model.h_min;
    let near = |x: [f64; 3], y: [f64; 3]| (0..3).all(|d| (x[d] - y[d]).abs() <= h);
    if let Some(xi) = injection_at {
        // the vertex there (check_injection made sure there is one); its owner reads p
        let mut local = 0.0;
        if let Some(v) = (0..mesh.coords.len()).find(|&n| {
            mesh.parent(n) == n && dofs.dof(P, n, 0).is_some() && near(mesh.coords[n], xi)
        }) {
            if dofs.node_owner(v) == rank {
                local = state.value(dofs.dof(P, v, 0).expect("a vertex"));
            }
        }
        let mut p = 0.0;
        world.all_reduce_into(&local, &mut p, SystemOperation::sum());
        out.push(p);
    }
    let length: f64 = (0..mesh.crack_faces().len())
        .map(|f| {
            let n: Vec<usize> = mesh.lip_nodes(f, 0).collect();
            distance(&mesh.coords[n[0]], &mesh.coords[n[1]])
        })
        // from +0: an empty f64 sum is -0
        .fold(0.0, |a, b| a + b);
    out.push(length);
    let origin = injection_at.unwrap_or([0.0; 3]);
    for &tip in tips {
        out.push(distance(&mesh.coords[tip], &origin));
    }
    // One pass over the lip points: per face (distance from the origin, opening, nearest tip),
    // and the opening at the injection point.
    let mut faces: BTreeMap<usize, Vec<(f64, f64, usize)>> = BTreeMap::new();
    let mut mouth = 0.0f64;
    visit_lips(sys, model.dim, state, None, |p| {
        let nearest = (0..tips.len())
            .min_by(|&a, &b| {
                let d = |k: usize| distance(&p.x, &mesh.coords[tips[k]]);
                d(a).total_cmp(&d(b))
            })
            .unwrap_or(0);
        faces
            .entry(p.face)
            .or_default()
            .push((distance(&p.x, &origin), p.now.opening(), nearest));
        if injection_at.is_some_and(|xi| near(p.x, xi)) {
            mouth = mouth.max(p.now.opening());
        }
    })?;
    let d_c = model
        .cracks
        .map_or(f64::INFINITY, |c| c.materials[0].law.critical_opening());
    let local = open_lengths(d_c, faces, tips.len());
    let mut open = vec![0.0f64; tips.len()];
    world.all_reduce_into(&local[..], &mut open[..], SystemOperation::max());
    out.extend(open);
    if injection_at.is_some() {
        let mut w = 0.0;
        world.all_reduce_into(&mouth, &mut w, SystemOperation::max());
        out.push(w);
    }
    Ok(out)
}

/// The open length of each of `n_tips` wings (m) on this rank's lip points `faces` (per face:
/// distance from the origin, opening, nearest tip): the largest distance of a point whose
/// opening reaches the critical opening `d_c` of the cohesive law (the traction-free,
/// fluid-loaded part of the crack; the cohesive zone ahead, and faces split but held shut, do
/// not count), linearly interpolated between the points of a face. This is the length that
/// compares with LEFM solutions (KGD), whose crack carries no traction. 0 for a tip with no such
/// point.
fn open_lengths(
    d_c: f64,
    mut faces: BTreeMap<usize, Vec<(f64, f64, usize)>>,
    n_tips: usize,
) -> Vec<f64> {
    let mut length = vec![0.0f64; n_tips];
    for points in faces.values_mut() {
        points.sort_by(|a, b| a.0.total_cmp(&b.0));
        for (i, &(r, w, k)) in points.iter().enumerate() {
            if w < d_c || k >= n_tips {
                continue;
            }
            // where the opening falls below d_c on the way to the next point, if it does
            let end = match points.get(i + 1) {
                Some(&(r1, w1, _)) if w1 < d_c => r + (r1 - r) * (w - d_c) / (w - w1),
                _ => r,
            };
            length[k] = length[k].max(end);
        }
    }
    length
}

/// With intact interfaces (elements from the start, bonded), the lengths that say how far their
/// cracks have come, since the split length is the whole interface from the start: the cracked
/// length, where the cohesive law has softened (the effective opening past the stiff first
/// branch, the cohesive crack's tip), and the separated length, where it is traction-free (the
/// opening past the critical opening). Each face counts its length times the fraction of its
/// points that qualify (m, summed over the faces, one lip). And the energy the cohesive laws of
/// the intact interfaces have dissipated since the start ([`CohesiveLaw::dissipated`] over
/// their points, as assembled; J/m, per unit thickness): what compares with G_f times their
/// separated length.
///
/// [`CohesiveLaw::dissipated`]: porofrac_physics::materials::CohesiveLaw::dissipated
pub struct CohesiveLengths;

impl Observer for CohesiveLengths {
    fn columns(&self) -> Vec<Column> {
        vec![
            Column::new("cracked_length", "m"),
            Column::new("separated_length", "m"),
            Column::new("dissipated_energy", "J/m"),
        ]
    }
    fn observe(&mut self, s: &Accepted<'_, '_>) -> Result<Vec<Cell>, Fatal> {
        let cm = s.model.cracks.expect("a run with cracks");
        let mesh = &s.sys.disc.mesh;
        let mut local = [0.0f64; 3];
        visit_lips(s.sys, s.model.dim, s.state, None, |p| {
            let k = p.face * p.n_points + p.q;
            let material = s.faces.material[p.face];
            let law = &cm.materials[material].law;
            let h = crate::fracture::Law::advance(law, p.now.jump, &s.faces.history[k]);
            if cm.bonded[material] {
                local[2] += p.jxw * law.dissipated(&h);
            }
            let n: Vec<usize> = mesh.lip_nodes(p.face, 0).collect();
            let share = distance(&mesh.coords[n[0]], &mesh.coords[n[1]]) / p.n_points as f64;
            if h.d_max > law.initial_opening() {
                local[0] += share;
            }
            if law.is_separated(&h) {
                local[1] += share;
            }
        })?;
        let mut total = [0.0f64; 3];
        s.world
            .all_reduce_into(&local[..], &mut total[..], SystemOperation::sum());
        Ok(total.map(Cell::Number).to_vec())
    }
}
