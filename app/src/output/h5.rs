//! Thin helpers over PETSc's HDF5 viewer ([`petsc::Viewer`]) for parallel files written
//! row-block by row-block.
//!
//! Every function here is collective over `PETSC_COMM_WORLD`: all ranks call it with the same
//! group, name and number of components. Each rank passes its own rows; PETSc places them after
//! the rows of the lower ranks (the writer checks beforehand that this is where they belong)
//! and writes them with collective MPI-IO transfers.

use petsc::Viewer;

/// Runs `f` with `group` (absolute path) as the viewer's current group, which PETSc creates when
/// something is written into it (or reads from it). The group is popped again even if `f` fails.
pub(crate) fn in_group<T>(
    viewer: &mut Viewer,
    group: &str,
    f: impl FnOnce(&mut Viewer) -> petsc::Result<T>,
) -> petsc::Result<T> {
    viewer.push_group(group)?;
    let done = f(viewer);
    let popped = viewer.pop_group();
    popped.and(done)
}

/// Writes dataset `<group>/<name>` of `f64` rows of `ncomp` components (1-D when `ncomp == 1`,
/// else `n_global x ncomp`); `rows` holds this rank's rows, row-major.
pub(crate) fn write_rows(
    viewer: &mut Viewer,
    group: &str,
    name: &str,
    ncomp: usize,
    rows: &[f64],
) -> petsc::Result<()> {
    in_group(viewer, group, |v| v.write_rows(name, ncomp, rows))
}

/// Writes dataset `<group>/<name>` of integer rows (`n_global x ncomp`, PETSc's 32-bit
/// `PetscInt`); `rows` holds this rank's rows, row-major.
pub(crate) fn write_index_rows(
    viewer: &mut Viewer,
    group: &str,
    name: &str,
    ncomp: usize,
    rows: &[usize],
) -> petsc::Result<()> {
    in_group(viewer, group, |v| v.write_index_rows(name, ncomp, rows))
}
