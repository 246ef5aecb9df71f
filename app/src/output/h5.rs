//! Thin helpers over `hdf5-metno` for parallel (MPI-IO) files written row-block by row-block.
//!
//! Every function here is collective over the communicator the file was opened with: dataset
//! and group creation are HDF5 metadata operations that all ranks must perform with identical
//! arguments. The data itself goes through a hyperslab selection of each rank's own rows.

use ::hdf5::types::H5Type;
use ::hdf5::{Dataset, File, Group};
use mpi::raw::AsRaw;
use mpi::topology::SimpleCommunicator;
use ndarray::{s, ArrayView1, ArrayView2};
use std::path::Path;

/// Creates (truncates) `path` with the MPI-IO driver on `comm`, with collective metadata
/// reads and writes.
pub(crate) fn create_file(comm: &SimpleCommunicator, path: &Path) -> ::hdf5::Result<File> {
    File::with_options()
        .with_fapl(|p| {
            p.mpio(comm.as_raw(), None)
                .all_coll_metadata_ops(true)
                .coll_metadata_write(true)
        })
        .create(path)
}

/// Creates the dataset `name` in `group` with `n_global` rows of `ncomp` components (1-D when
/// `ncomp == 1`), then writes this rank's `rows` (row-major, `rows.len() / ncomp` rows) at row
/// `offset`. Storage is contiguous and never pre-filled, since every row gets written.
pub(crate) fn write_rows<T: H5Type>(
    group: &Group,
    name: &str,
    n_global: usize,
    ncomp: usize,
    offset: usize,
    rows: &[T],
) -> ::hdf5::Result<Dataset> {
    let n_owned = rows.len() / ncomp;
    let builder = group
        .new_dataset::<T>()
        .fill_time(::hdf5::plist::dataset_create::FillTime::Never);
    if ncomp == 1 {
        let ds = builder.shape([n_global]).create(name)?;
        ds.write_slice(ArrayView1::from(rows), s![offset..offset + n_owned])?;
        Ok(ds)
    } else {
        let ds = builder.shape([n_global, ncomp]).create(name)?;
        let view = ArrayView2::from_shape((n_owned, ncomp), rows)
            .map_err(|e| ::hdf5::Error::from(format!("bad row block: {e}")))?;
        ds.write_slice(view, s![offset..offset + n_owned, ..])?;
        Ok(ds)
    }
}

/// Writes the scalar `f64` attribute `name` on `group` (collective, same value on every rank).
pub(crate) fn write_f64_attr(group: &Group, name: &str, value: f64) -> ::hdf5::Result<()> {
    group.new_attr::<f64>().create(name)?.write_scalar(&value)
}
