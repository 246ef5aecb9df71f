//! Generates raw PETSc bindings with bindgen.
//!
//! PETSc's pkg-config file (`PETSc.pc`, Debian's PETSc 3.18) does not carry the MPI include path, so the
//! OpenMPI one (`ompi-c`) is added. MPI types are not generated here: they are blocklisted and taken
//! from `mpi-sys` (see `src/lib.rs`), so an rsmpi communicator passes straight into PETSc.
//!
//! `petscviewerhdf5.h` includes `hdf5.h`, so the include path of the parallel HDF5 PETSc is built
//! with (`hdf5-openmpi`) is added too, and that library is linked for the one HDF5 function bound
//! directly (`H5get_libversion`); it is the same shared library PETSc itself loads.

use std::env;
use std::path::PathBuf;

fn main() {
    println!("cargo:rerun-if-changed=wrapper.h");
    println!("cargo:rerun-if-changed=build.rs");

    let petsc = pkg_config::Config::new()
        .atleast_version("3.18")
        .probe("PETSc")
        .expect("pkg-config could not find PETSc (Debian: apt-get install petsc-dev)");
    // Only the include path is needed from ompi-c; linking MPI is mpi-sys's business.
    let ompi = pkg_config::Config::new()
        .cargo_metadata(false)
        .probe("ompi-c")
        .expect("pkg-config could not find ompi-c (Debian: apt-get install libopenmpi-dev)");
    // Never the serial libhdf5: PETSc is linked with the OpenMPI build.
    let hdf5 = pkg_config::Config::new().probe("hdf5-openmpi").expect(
        "pkg-config could not find hdf5-openmpi (Debian: apt-get install libhdf5-openmpi-dev)",
    );

    let mut builder = bindgen::Builder::default()
        .header("wrapper.h")
        .parse_callbacks(Box::new(bindgen::CargoCallbacks::new()))
        // PETSc error codes and option constants are `#define`d ints; PetscErrorCode is `int`.
        .default_macro_constant_type(bindgen::MacroTypeVariation::Signed)
        // `typedef enum { PETSC_FALSE, PETSC_TRUE } PetscBool` -> `PETSC_FALSE`, not `PetscBool_PETSC_FALSE`.
        .prepend_enum_name(false)
        // Header comments are PETSc man-page markup, not Rust docs (and would become doctests).
        .generate_comments(false)
        .derive_default(true)
        .layout_tests(false);

    for prefix in [
        "Petsc", "PETSC", "Vec", "VEC", "Mat", "MAT", "KSP", "PC", "SNES", "IS", "DM", "SF", "AO",
        "TS",
    ] {
        let pattern = format!("{prefix}.*");
        builder = builder
            .allowlist_function(&pattern)
            .allowlist_type(&pattern)
            .allowlist_var(&pattern);
    }
    for name in [
        "INSERT_VALUES",
        "ADD_VALUES",
        "SCATTER_FORWARD",
        "SCATTER_REVERSE",
        "NORM_.*",
        "MAT_.*",
        "DIFFERENT_NONZERO_PATTERN",
        "SAME_NONZERO_PATTERN",
        "SUBSET_NONZERO_PATTERN",
        "UNKNOWN_NONZERO_PATTERN",
        "InsertMode",
        "ScatterMode",
        "NormType",
        "MatStructure",
        "MatAssemblyType",
        "MatOption",
        "MatInfoType",
        "MatInfo",
        "MatNullSpace",
        "MatReuse",
        "PCSide",
        "CopyMode",
        "ISColoringType",
        "ISGlobalToLocalMappingMode",
        "ISLocalToGlobalMapping",
        "InsertMode",
    ] {
        builder = builder.allowlist_type(name).allowlist_var(name);
    }
    // PETSc's HDF5 viewer (PetscViewerHDF5*, PetscFileMode and its FILE_MODE_* constants) matches
    // the prefixes above; bindgen brings HDF5's `hid_t` in as a dependency. The only HDF5 function
    // bound is the version of the library PETSc writes with (`porofrac info`).
    builder = builder.allowlist_function("H5get_libversion");
    // MPI types come from mpi-sys: blocking them here makes the generated code refer to
    // `MPI_Comm` etc. by name, and `src/lib.rs` brings mpi-sys's definitions into scope.
    builder = builder
        .blocklist_type("MPI_.*")
        .blocklist_type("ompi_.*")
        .blocklist_item("MPI_.*")
        .blocklist_item("ompi_.*")
        .blocklist_function("MPI_.*");

    for path in petsc
        .include_paths
        .iter()
        .chain(ompi.include_paths.iter())
        .chain(hdf5.include_paths.iter())
    {
        builder = builder.clang_arg(format!("-I{}", path.display()));
    }
    for (name, value) in &petsc.defines {
        let arg = match value {
            Some(v) => format!("-D{name}={v}"),
            None => format!("-D{name}"),
        };
        builder = builder.clang_arg(arg);
    }

    let bindings = builder
        .generate()
        .expect("bindgen failed on wrapper.h (is libclang installed? Debian: libclang-dev)");
    let out = PathBuf::from(env::var("OUT_DIR").expect("cargo sets OUT_DIR")).join("bindings.rs");
    bindings
        .write_to_file(&out)
        .expect("could not write bindings.rs");
}
