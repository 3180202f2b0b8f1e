#include "io/parallel_hdf5.hpp"

#include <cerrno>

namespace csph {

PetscErrorCode open_parallel_file(MPI_Comm comm, const std::string &path, bool create, PetscInt nlocal, ParallelFile *f)
{
  PetscFunctionBeginUser;
  f->comm = comm;
  long long local = nlocal, offset = 0, total = 0;
  PetscCallMPI(MPI_Exscan(&local, &offset, 1, MPI_LONG_LONG, MPI_SUM, comm));
  PetscCallMPI(MPI_Allreduce(&local, &total, 1, MPI_LONG_LONG, MPI_SUM, comm));
  PetscMPIInt rank;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  if (rank == 0) offset = 0;
  f->total = (hsize_t)total;
  f->start = (hsize_t)offset;
  f->count = (hsize_t)local;
  errno = 0;
  hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  H5Pset_fapl_mpio(fapl, comm, MPI_INFO_NULL);
  f->file = create ? H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl) : H5Fopen(path.c_str(), H5F_ACC_RDWR, fapl);
  H5Pclose(fapl);
  f->status.note(f->file >= 0);
  PetscCall(agree_failure(comm, &f->status));
  PetscFunctionReturn(0);
}

PetscErrorCode open_parallel_group(ParallelFile *f, const std::string &name)
{
  PetscFunctionBeginUser;
  if (f->status.failed) PetscFunctionReturn(0);
  // H5Lexists fails (rather than says no) when a parent is missing: test each.
  bool exists = true;
  for (std::size_t slash = name.find('/', 1); exists; slash = name.find('/', slash + 1)) {
    exists = H5Lexists(f->file, name.substr(0, slash).c_str(), H5P_DEFAULT) > 0;
    if (slash == std::string::npos) break;
  }
  if (exists) {
    f->group = H5Gopen2(f->file, name.c_str(), H5P_DEFAULT);
  } else {
    hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
    H5Pset_create_intermediate_group(lcpl, 1);
    f->group = H5Gcreate2(f->file, name.c_str(), lcpl, H5P_DEFAULT, H5P_DEFAULT);
    H5Pclose(lcpl);
  }
  f->status.note(f->group >= 0);
  PetscCall(agree_failure(f->comm, &f->status));
  PetscFunctionReturn(0);
}

// The creation and the write are agreed separately: a rank whose creation
// failed must not leave the others waiting in the collective write.
PetscErrorCode write_parallel_dataset(ParallelFile *f, const char *name, hid_t type, const void *values, int cols)
{
  PetscFunctionBeginUser;
  if (f->status.failed) PetscFunctionReturn(0);
  const int rank = cols > 0 ? 2 : 1;
  const hsize_t dims[2] = {f->total, (hsize_t)cols}, start[2] = {f->start, 0}, count[2] = {f->count, (hsize_t)cols};
  if (H5Lexists(f->group, name, H5P_DEFAULT) > 0) H5Ldelete(f->group, name, H5P_DEFAULT); // a step written again
  hid_t filespace = H5Screate_simple(rank, dims, NULL);
  hid_t dset = H5Dcreate2(f->group, name, type, filespace, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  f->status.note(dset >= 0);
  PetscCall(agree_failure(f->comm, &f->status));
  if (!f->status.failed) {
    H5Sselect_hyperslab(filespace, H5S_SELECT_SET, start, NULL, count, NULL);
    hid_t memspace = H5Screate_simple(rank, count, NULL);
    // Independent MPI-IO: each rank writes its contiguous block on its own.
    // A collective transfer is no faster for one contiguous block a rank,
    // and a rank whose write fails returns from it in the middle of the
    // collective calls inside, leaving the others waiting there for ever.
    f->status.note(H5Dwrite(dset, type, memspace, filespace, H5P_DEFAULT, values) >= 0);
    H5Sclose(memspace);
  }
  if (dset >= 0) f->status.note(H5Dclose(dset) >= 0);
  H5Sclose(filespace);
  PetscCall(agree_failure(f->comm, &f->status));
  PetscFunctionReturn(0);
}

void write_parallel_attribute(ParallelFile *f, const char *name, hid_t type, const void *value)
{
  if (f->status.failed) return;
  hid_t space = H5Screate(H5S_SCALAR);
  if (H5Aexists(f->group, name) > 0) H5Adelete(f->group, name);
  hid_t attr = H5Acreate2(f->group, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  f->status.note(attr >= 0 && H5Awrite(attr, type, value) >= 0);
  if (attr >= 0) H5Aclose(attr);
  H5Sclose(space);
}

void write_parallel_attribute(ParallelFile *f, const char *name, const std::string &value)
{
  hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, value.size() + 1);
  write_parallel_attribute(f, name, type, value.c_str());
  H5Tclose(type);
}

PetscErrorCode close_parallel_file(ParallelFile *f)
{
  PetscFunctionBeginUser;
  PetscCall(agree_failure(f->comm, &f->status)); // the attributes' failures
  if (f->group >= 0) f->status.note(H5Gclose(f->group) >= 0);
  f->group = -1;
  if (f->file >= 0) {
    const bool closed = close_hdf5_file(f->file);
    f->status.note(closed);
    if (closed || H5Iis_valid(f->file) <= 0) f->file = -1; // else still open: the caller may free space and retry
  }
  PetscCall(agree_failure(f->comm, &f->status));
  PetscFunctionReturn(0);
}

} // namespace csph
