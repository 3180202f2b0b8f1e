// Collective HDF5 writing without PETSc's viewer (whose flush after every
// dataset is an fsync: 20-30 ms a snapshot), with every failure agreed
// between the ranks (io/io_error.hpp) so that all give up at the same call.
//
// Each rank writes its block of the natural order: rows [start, start +
// count) of datasets of `total` rows.
#pragma once
#include <string>

#include <hdf5.h>
#include <petscsys.h>

#include "io/io_error.hpp"

namespace csph {

struct ParallelFile {
  MPI_Comm comm = MPI_COMM_NULL;
  hid_t file = -1, group = -1;
  hsize_t total = 0, start = 0, count = 0;
  IoStatus status; // the first failure, agreed
};

// Opens (create: truncates or creates) `path` on every rank of comm, and
// sets this rank's block of `nlocal` rows. A failure is left in f->status.
PetscErrorCode open_parallel_file(MPI_Comm comm, const std::string &path, bool create, PetscInt nlocal, ParallelFile *f);

// Opens group `name` (a path from the root), creating it (and its parents)
// when it does not exist.
PetscErrorCode open_parallel_group(ParallelFile *f, const std::string &name);

// A dataset of `total` x cols rows in the open group (1-D when cols == 0),
// each rank its block (collective MPI-IO). Does nothing after a failure.
PetscErrorCode write_parallel_dataset(ParallelFile *f, const char *name, hid_t type, const void *values, int cols = 0);

// A scalar attribute of the open group, the same value on every rank;
// strings are null-terminated fixed-length, as PETSc's viewer writes them.
void write_parallel_attribute(ParallelFile *f, const char *name, hid_t type, const void *value);
void write_parallel_attribute(ParallelFile *f, const char *name, const std::string &value);

// Closes the group and the file (after a failure: whatever the library left
// open too); a failure to close is added to f->status, agreed, and f->file
// stays set while HDF5 still holds the file open (a full disk: it could not
// write the metadata), so that the caller can free space and close again.
PetscErrorCode close_parallel_file(ParallelFile *f);

} // namespace csph
