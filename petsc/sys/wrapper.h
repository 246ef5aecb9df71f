/* Headers bound by petsc-sys (bindgen). petscsnes.h pulls in KSP, PC, Mat, Vec, IS, DM and petscsys. */
#include <petscsys.h>
#include <petscsnes.h>
#include <petscksp.h>
#include <petscdm.h>
/* PETSc's HDF5 viewer; includes hdf5.h (the OpenMPI build PETSc is linked with). */
#include <petscviewerhdf5.h>
