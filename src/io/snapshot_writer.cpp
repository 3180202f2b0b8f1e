#include "io/snapshot_writer.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>

#include <petscvec.h>
#include <petscviewerhdf5.h>

namespace csph {

namespace {
// Writes one 1-D double dataset named `name` in the current group.
PetscErrorCode write_field(PetscViewer viewer, Vec work, const char *name, const double *values)
{
  PetscFunctionBeginUser;
  PetscScalar *a;
  PetscInt n;
  PetscCall(VecGetLocalSize(work, &n));
  PetscCall(VecGetArray(work, &a));
  for (PetscInt i = 0; i < n; ++i) a[i] = values[i];
  PetscCall(VecRestoreArray(work, &a));
  PetscCall(PetscObjectSetName((PetscObject)work, name));
  PetscCall(VecView(work, viewer));
  PetscFunctionReturn(0);
}

// Writes a 1-D integer dataset of the global length in the current group;
// each rank writes its own contiguous slice.
PetscErrorCode write_ints(PetscViewer viewer, MPI_Comm comm, const char *name, const int *values, int nlocal)
{
  PetscFunctionBeginUser;
  hid_t file, group;
  PetscCall(PetscViewerHDF5OpenGroup(viewer, NULL, &file, &group));
  long long local = nlocal, offset = 0, total = 0;
  PetscCallMPI(MPI_Exscan(&local, &offset, 1, MPI_LONG_LONG, MPI_SUM, comm));
  PetscCallMPI(MPI_Allreduce(&local, &total, 1, MPI_LONG_LONG, MPI_SUM, comm));
  PetscMPIInt rank;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  if (rank == 0) offset = 0;
  const hsize_t dims = (hsize_t)total, start = (hsize_t)offset, count = (hsize_t)local;
  if (H5Lexists(group, name, H5P_DEFAULT) > 0) H5Ldelete(group, name, H5P_DEFAULT);
  hid_t filespace = H5Screate_simple(1, &dims, NULL);
  hid_t dset = H5Dcreate2(group, name, H5T_NATIVE_INT, filespace, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (dset < 0) SETERRQ(comm, PETSC_ERR_FILE_WRITE, "cannot create dataset %s", name);
  H5Sselect_hyperslab(filespace, H5S_SELECT_SET, &start, NULL, &count, NULL);
  hid_t memspace = H5Screate_simple(1, &count, NULL);
  hid_t transfer = H5Pcreate(H5P_DATASET_XFER); // collective MPI-IO: every rank takes part
  H5Pset_dxpl_mpio(transfer, H5FD_MPIO_COLLECTIVE);
  herr_t status = H5Dwrite(dset, H5T_NATIVE_INT, memspace, filespace, transfer, values);
  H5Pclose(transfer);
  H5Sclose(memspace);
  H5Sclose(filespace);
  H5Dclose(dset);
  H5Gclose(group);
  if (status < 0) SETERRQ(comm, PETSC_ERR_FILE_WRITE, "cannot write dataset %s", name);
  PetscFunctionReturn(0);
}

std::string group_name(PetscInt step)
{
  char buf[64];
  std::snprintf(buf, sizeof buf, "/snapshots/%08d", (int)step);
  return buf;
}
} // namespace

void SnapshotWriter::attach(MPI_Comm comm, const std::string &path, const SphModel &model)
{
  comm_ = comm;
  path_ = path;
  geometry_ = model.layout().geometry;
  written_.clear();
  fields_ = XdmfFields();
}

PetscErrorCode SnapshotWriter::create(MPI_Comm comm, const std::string &path, const SphModel &model, const OutputAttributes &attrs)
{
  PetscFunctionBeginUser;
  attach(comm, path, model);
  PetscViewer viewer;
  PetscCall(PetscViewerHDF5Open(comm, path.c_str(), FILE_MODE_WRITE, &viewer));
  const double h = model.options().h;
  PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "geometry", PETSC_STRING, geometry_name(geometry_)));
  PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "h", PETSC_REAL, &h));
  PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "units", PETSC_STRING, "cm, g, us (pressure Mbar)"));
  PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "scene", PETSC_STRING, attrs.scene.c_str()));
  PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "options", PETSC_STRING, attrs.options.c_str()));
  PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "material_names", PETSC_STRING, attrs.material_names.c_str()));
  PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "materials", PETSC_STRING, attrs.materials.c_str()));
  PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "csph_version", PETSC_STRING, attrs.version.c_str()));
  PetscCall(PetscViewerDestroy(&viewer));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapshotWriter::reopen(MPI_Comm comm, const std::string &path, const SphModel &model,
                                      const OutputAttributes &attrs, PetscInt step)
{
  PetscFunctionBeginUser;
  {
    std::ifstream probe(path);
    if (!probe) {
      PetscCall(create(comm, path, model, attrs));
      PetscFunctionReturn(0);
    }
  }
  attach(comm, path, model);
  PetscViewer viewer;
  PetscCall(PetscViewerHDF5Open(comm, path.c_str(), FILE_MODE_APPEND, &viewer));
  hid_t file;
  PetscCall(PetscViewerHDF5GetFileId(viewer, &file));
  if (H5Lexists(file, "/snapshots", H5P_DEFAULT) > 0) {
    hid_t group = H5Gopen2(file, "/snapshots", H5P_DEFAULT);
    H5G_info_t info;
    H5Gget_info(group, &info);
    std::vector<std::string> names;
    for (hsize_t k = 0; k < info.nlinks; ++k) {
      char name[64];
      H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, k, name, sizeof name, H5P_DEFAULT);
      names.push_back(name);
    }
    for (const std::string &name : names) {
      const PetscInt s = std::atoi(name.c_str());
      if (s > step) {
        H5Ldelete(group, name.c_str(), H5P_DEFAULT);
        continue;
      }
      double t = 0.0;
      hid_t g = H5Gopen2(group, name.c_str(), H5P_DEFAULT);
      hid_t a = H5Aopen(g, "time", H5P_DEFAULT);
      H5Aread(a, H5T_NATIVE_DOUBLE, &t);
      H5Aclose(a);
      hid_t d = H5Dopen2(g, "rho", H5P_DEFAULT);
      hid_t space = H5Dget_space(d);
      hsize_t n = 0;
      H5Sget_simple_extent_dims(space, &n, NULL);
      H5Sclose(space);
      H5Dclose(d);
      H5Gclose(g);
      written_.push_back({s, t, (PetscInt)n});
      last_step_ = std::max(last_step_, s);
    }
    H5Gclose(group);
  }
  PetscCall(PetscViewerDestroy(&viewer));
  last_step_ = step; // the restart state itself is the checkpoint's, not rewritten
  PetscFunctionReturn(0);
}

PetscErrorCode SnapshotWriter::write(const SphModel &model, const NaturalSlice &slice, PetscInt step, double t,
                                     const std::string &note)
{
  PetscFunctionBeginUser;
  const StateLayout &L = model.layout();
  const Partition &part = *slice.part;
  const int n = part.count, nf = L.nfields; // this rank's block
  const double *u = slice.u;
  PetscViewer viewer;
  PetscCall(PetscViewerHDF5Open(comm_, path_.c_str(), FILE_MODE_APPEND, &viewer));
  const std::string group = group_name(step);
  PetscCall(PetscViewerHDF5PushGroup(viewer, group.c_str()));
  Vec work;
  PetscCall(VecCreateMPI(comm_, n, PETSC_DETERMINE, &work));
  std::vector<double> column(n);
  auto state_field = [&](int offset) {
    for (int i = 0; i < n; ++i) column[i] = u[std::size_t(nf) * i + offset];
    return column.data();
  };
  std::vector<std::string> &scalars = fields_.scalars;
  scalars.clear();
  fields_.stress = L.strength;
  const auto coords = coordinate_names(L.geometry);
  for (int d = 0; d < L.dim; ++d) {
    PetscCall(write_field(viewer, work, coords[d].c_str(), state_field(L.pos + d)));
    scalars.push_back(coords[d]);
  }
  for (int d = 0; d < L.dim; ++d) {
    const std::string name = "v_" + coords[d];
    PetscCall(write_field(viewer, work, name.c_str(), state_field(L.vel + d)));
    scalars.push_back(name);
  }
  PetscCall(write_field(viewer, work, "rho", slice.rho));
  PetscCall(write_field(viewer, work, "e", state_field(L.e)));
  PetscCall(write_field(viewer, work, "p", slice.p));
  PetscCall(write_field(viewer, work, "c", slice.c));
  PetscCall(write_field(viewer, work, "mass", slice.mass));
  for (const char *f : {"rho", "e", "p", "c", "mass"}) scalars.push_back(f);
  if (L.strength) {
    PetscCall(write_field(viewer, work, "s_rr", state_field(L.s_rr)));
    PetscCall(write_field(viewer, work, "s_zz", state_field(L.s_zz)));
    PetscCall(write_field(viewer, work, "s_rz", state_field(L.s_rz)));
    for (int i = 0; i < n; ++i) column[i] = -(u[std::size_t(nf) * i + L.s_rr] + u[std::size_t(nf) * i + L.s_zz]);
    PetscCall(write_field(viewer, work, "s_tt", column.data()));
    PetscCall(write_field(viewer, work, "eps_p", state_field(L.eps_p)));
    for (const char *f : {"s_rr", "s_zz", "s_rz", "s_tt", "eps_p"}) scalars.push_back(f);
  }
  PetscCall(VecDestroy(&work));
  PetscCall(write_ints(viewer, comm_, "material", slice.material, n));
  PetscCall(write_ints(viewer, comm_, "id", slice.id, n));
  PetscCall(write_xdmf_arrays(viewer, comm_, L, slice));
  const PetscReal time = t;
  const PetscInt stepno = step;
  PetscCall(PetscViewerHDF5WriteAttribute(viewer, NULL, "time", PETSC_REAL, &time));
  PetscCall(PetscViewerHDF5WriteAttribute(viewer, NULL, "step", PETSC_INT, &stepno));
  if (!note.empty()) PetscCall(PetscViewerHDF5WriteAttribute(viewer, NULL, "note", PETSC_STRING, note.c_str()));
  PetscCall(PetscViewerHDF5PopGroup(viewer));
  PetscCall(PetscViewerDestroy(&viewer));
  const PetscInt ntotal = part.total;
  written_.push_back({step, t, ntotal});
  last_step_ = step;
  PetscCall(write_xdmf());
  PetscFunctionReturn(0);
}

PetscErrorCode SnapshotWriter::write_xdmf() const
{
  PetscFunctionBeginUser;
  PetscCall(write_xdmf_index(comm_, path_, written_, fields_));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapshotWriter::write_run_summary(double wall_seconds, PetscInt steps, double t)
{
  PetscFunctionBeginUser;
  PetscViewer viewer;
  PetscCall(PetscViewerHDF5Open(comm_, path_.c_str(), FILE_MODE_APPEND, &viewer));
  const PetscReal wall = wall_seconds, end = t;
  PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "wall_time_s", PETSC_REAL, &wall));
  PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "steps", PETSC_INT, &steps));
  PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "end_time", PETSC_REAL, &end));
  PetscCall(PetscViewerDestroy(&viewer));
  PetscFunctionReturn(0);
}

} // namespace csph
