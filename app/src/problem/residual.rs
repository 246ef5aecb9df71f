//! The discrete problem of one time station as SNES sees it (DESIGN.md s.4): the residual
//! R(x; x_n) assembled from the station's volume, interface and boundary terms and its point
//! sources; constrained rows read x_i - g_i (their columns eliminated in the Jacobian so du = 0
//! there); the fluid mass-balance rows scaled by `p_scale`; and for a pseudo-time step the shift
//! c |diag J| (x - x_ref).

use super::loads::StationLoads;
use super::sources::PointSource;
use super::system::facet_set;
use crate::discretization::MeshEntities;
use crate::state::{CooSink, LocalValues, MatSink, VecSink};
use petsc::{InsertMode, Matrix, Vector};
use porofrac_mesh::Mesh;
use porofrac_physics::assembly::{
    assemble_boundary_jacobian, assemble_boundary_residual, assemble_interface_jacobian,
    assemble_interface_residual, assemble_jacobian, assemble_residual, CellSet, Field,
    InterfaceFields, InterfaceSet, InterfaceTerm, MatrixSink, TimeLevel, VolumeTerm,
};
use porofrac_physics::terms::point_source_residual;
use std::ops::Range;

/// A PETSc or assembly error as the SNES callbacks report it.
fn text(e: &dyn std::fmt::Display) -> String {
    e.to_string()
}

/// The pseudo-time shift of a relaxation step: c |diag J| (owned entries, and as a vector for
/// the Jacobian's diagonal) and the reference iterate x_ref (owned entries).
pub struct Shift {
    pub diagonal: Vec<f64>,
    pub x_ref: Vec<f64>,
    pub vector: Vector,
}

/// Everything the residual and the Jacobian of one station read.
pub struct Discrete<'a> {
    pub mesh: &'a Mesh,
    pub set: CellSet<'a>,
    pub fields: &'a [Field<'a>],
    pub facets: &'a MeshEntities<'a>,
    pub lips: InterfaceSet<'a>,
    pub lip_fields: InterfaceFields<'a>,
    pub interface_terms: &'a [&'a dyn InterfaceTerm],
    pub step_terms: &'a [&'a dyn VolumeTerm],
    pub jacobian_terms: &'a [&'a dyn VolumeTerm],
    pub loads: &'a StationLoads<'a>,
    /// This rank's point sources of fluid and heat with the DOFs of their cell, and their factor
    /// at t_{n+theta}.
    pub points: Vec<(&'a PointSource, &'a [usize])>,
    pub t_theta: f64,
    pub ghosts: &'a [usize],
    pub time: TimeLevel<'a>,
    /// The constrained rows and their values at the station.
    pub fixed: &'a [usize],
    pub fixed_values: &'a [f64],
    /// This rank's rows and its fluid mass-balance rows (global numbers).
    pub owned: Range<usize>,
    pub p_rows: Range<usize>,
    pub p_scale: f64,
    /// 1 on every row but the mass-balance ones (p_scale), if p_scale is not 1.
    pub row_scale: Option<Vector>,
    pub shift: Option<Shift>,
    /// Whether the Jacobian is assembled in COO form (MatSetValuesCOO: no search for each
    /// value's place, at the price of keeping the row and column of every element-matrix value):
    /// for problems that assemble it in every Newton iteration (see `nonlinear::solve_step`).
    pub coo: bool,
    /// The station (s), for the fault-injection hook, and this rank.
    pub t: f64,
    pub rank: usize,
}

impl Discrete<'_> {
    /// R(x) without the constrained rows replaced: on the momentum rows, internal minus external
    /// forces (what the reaction probes sum).
    pub fn unconstrained(&self, xk: &Vector, f: &mut Vector) -> Result<(), String> {
        let state = LocalValues::new(xk, self.ghosts).map_err(|x| text(&x))?;
        f.zero().map_err(|x| text(&x))?;
        let tl = Some(self.time);
        let mut result = assemble_residual(
            &self.set,
            self.fields,
            &state,
            tl,
            self.step_terms,
            &mut VecSink(f),
        )
        .map_err(|x| text(&x));
        if result.is_ok() && !self.interface_terms.is_empty() {
            result = assemble_interface_residual(
                &self.lips,
                self.lip_fields,
                &state,
                tl,
                self.interface_terms,
                &mut VecSink(f),
            )
            .map_err(|x| text(&x));
        }
        for (mine, term) in &self.loads.boundary {
            if result.is_ok() {
                result = assemble_boundary_residual(
                    &facet_set(self.mesh, self.facets, mine),
                    self.fields,
                    &state,
                    &[term.as_ref()],
                    &mut VecSink(f),
                )
                .map_err(|x| text(&x));
            }
        }
        for (s, dofs) in &self.points {
            let vals = point_source_residual(s.rate * s.function.eval(self.t_theta), &s.located);
            f.set_values(dofs, &vals, InsertMode::Add)
                .map_err(|x| text(&x))?;
        }
        for (heat, td) in &self.loads.injected {
            f.set_values(td, &heat.residual(td, &state), InsertMode::Add)
                .map_err(|x| text(&x))?;
        }
        // Assembly is collective: every rank gets here, even after a local failure.
        f.assemble().map_err(|x| text(&x))?;
        result
    }

    /// The residual SNES solves: the unconstrained one with the mass-balance rows scaled, the
    /// pseudo-time shift added and the constrained rows x_i - g_i.
    pub fn residual(&self, xk: &Vector, f: &mut Vector) -> Result<(), String> {
        self.unconstrained(xk, f)?;
        let start = self.owned.start;
        let xa = xk.with_array(|a| a.to_vec()).map_err(|x| text(&x))?;
        let p = self.p_rows.start - start..self.p_rows.end - start;
        f.with_array_mut(|fa| {
            if self.p_scale != 1.0 {
                for v in &mut fa[p] {
                    *v *= self.p_scale;
                }
            }
            if let Some(s) = &self.shift {
                for (i, v) in fa.iter_mut().enumerate() {
                    *v += s.diagonal[i] * (xa[i] - s.x_ref[i]);
                }
            }
            for (&d, &gv) in self.fixed.iter().zip(self.fixed_values) {
                fa[d - start] = xa[d - start] - gv;
            }
            if self.rank == 0 && !fa.is_empty() && crate::faults::nan_residual(self.t) {
                fa[0] = f64::NAN;
            }
        })
        .map_err(|x| text(&x))
    }

    /// The Jacobian with the constraints imposed symmetrically (and the mass-balance rows
    /// scaled by p_scale, then the pseudo-time shift).
    pub fn matrix(&self, xk: &Vector, a: &mut Matrix) -> Result<(), String> {
        let state = LocalValues::new(xk, self.ghosts).map_err(|x| text(&x))?;
        match self.coo {
            true => self.assemble_coo(&state, a)?,
            false => {
                a.zero_entries().map_err(|x| text(&x))?;
                let result = self.add_jacobian(&state, &mut MatSink::new(a));
                // Assembly is collective: every rank gets here, even after a local failure.
                a.assemble().map_err(|x| text(&x))?;
                result?;
            }
        }
        if let Some(l) = &self.row_scale {
            a.scale_rows(l).map_err(|x| text(&x))?;
        }
        if let Some(s) = &self.shift {
            a.add_to_diagonal(&s.vector).map_err(|x| text(&x))?;
        }
        a.zero_rows_columns(self.fixed, 1.0, None, None)
            .map_err(|x| text(&x))
    }

    /// The element matrices of the Jacobian (volume, boundary, injected heat, interface) into
    /// `sink`, always in the same order for the same system.
    fn add_jacobian<S: MatrixSink<Error = petsc::Error>>(
        &self,
        state: &LocalValues,
        sink: &mut S,
    ) -> Result<(), String> {
        let tl = Some(self.time);
        assemble_jacobian(&self.set, self.fields, state, tl, self.jacobian_terms, sink)
            .map_err(|x| text(&x))?;
        for (mine, term) in &self.loads.boundary {
            let facets = facet_set(self.mesh, self.facets, mine);
            assemble_boundary_jacobian(&facets, self.fields, state, &[term.as_ref()], sink)
                .map_err(|x| text(&x))?;
        }
        for (heat, td) in &self.loads.injected {
            sink.add(td, td, &heat.jacobian()).map_err(|x| text(&x))?;
        }
        if !self.interface_terms.is_empty() {
            assemble_interface_jacobian(
                &self.lips,
                self.lip_fields,
                state,
                tl,
                self.interface_terms,
                sink,
            )
            .map_err(|x| text(&x))?;
        }
        Ok(())
    }

    /// The Jacobian assembled in COO form ([`Discrete::coo`]): the values of every element
    /// matrix in order, set at once (MatSetValuesCOO); the pattern set again
    /// (MatSetPreallocationCOO) when the blocks are not those of the last assembly on some rank.
    /// Collective, also after a local failure (then the values are padded to the layout).
    fn assemble_coo(&self, state: &LocalValues, a: &mut Matrix) -> Result<(), String> {
        let mut sink = CooSink::new(a.coo_layout());
        let result = self.add_jacobian(state, &mut sink);
        let (mut vals, fresh) = sink.finish();
        let have = a.coo_layout().is_some();
        // A failed rank's partial blocks replace the layout only if there is none yet.
        let mine = fresh.is_some() && (result.is_ok() || !have);
        let pe = |x: petsc::Error| text(&x);
        if petsc::any_rank(mine).map_err(pe)? {
            // This rank's new pairs, or (another rank's blocks changed) its layout again.
            let (rows, cols) = match (mine, fresh, a.coo_layout()) {
                (true, Some(f), _) => f,
                (_, _, layout) => {
                    layout.map_or_else(Default::default, |(r, c)| (r.to_vec(), c.to_vec()))
                }
            };
            a.set_preallocation_coo(rows, cols).map_err(pe)?;
        }
        if result.is_err() {
            vals.resize(a.coo_layout().map_or(0, |(r, _)| r.len()), 0.0);
        }
        a.set_values_coo(&vals).map_err(pe)?;
        result
    }
}
