#include "io/checkpoint.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>

#include <unistd.h>

#include <petscis.h>
#include <petscvec.h>
#include <petscviewerhdf5.h>

#include "errors.hpp"
#include "io/io_error.hpp"
#include "io/parallel_hdf5.hpp"

namespace csph {

std::uint64_t state_hash(const double *u, std::size_t n, std::uint64_t hash)
{
  const unsigned char *bytes = reinterpret_cast<const unsigned char *>(u);
  for (std::size_t k = 0; k < n * sizeof(double); ++k) {
    hash ^= bytes[k];
    hash *= 1099511628211ULL;
  }
  return hash;
}

std::string state_checksum(const double *u, std::size_t n)
{
  const std::uint64_t hash = state_hash(u, n);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%016llx", (unsigned long long)hash);
  return buf;
}

namespace {

PetscErrorCode read_doubles(PetscViewer viewer, MPI_Comm comm, const char *name, std::vector<double> *out)
{
  PetscFunctionBeginUser;
  Vec x;
  PetscCall(VecCreate(comm, &x));
  PetscCall(PetscObjectSetName((PetscObject)x, name));
  PetscCall(VecLoad(x, viewer));
  PetscInt n;
  PetscCall(VecGetLocalSize(x, &n));
  const PetscScalar *a;
  PetscCall(VecGetArrayRead(x, &a));
  out->assign(a, a + n);
  PetscCall(VecRestoreArrayRead(x, &a));
  PetscCall(VecDestroy(&x));
  PetscFunctionReturn(0);
}

PetscErrorCode read_ints(PetscViewer viewer, MPI_Comm comm, const char *name, std::vector<int> *out)
{
  PetscFunctionBeginUser;
  IS is;
  PetscCall(ISCreate(comm, &is));
  PetscCall(PetscObjectSetName((PetscObject)is, name));
  PetscCall(ISLoad(is, viewer));
  PetscInt n;
  const PetscInt *a;
  PetscCall(ISGetLocalSize(is, &n));
  PetscCall(ISGetIndices(is, &a));
  out->assign(a, a + n);
  PetscCall(ISRestoreIndices(is, &a));
  PetscCall(ISDestroy(&is));
  PetscFunctionReturn(0);
}

std::string read_string_attribute(PetscViewer viewer, const char *name, PetscErrorCode *err)
{
  char *value = nullptr;
  *err = PetscViewerHDF5ReadAttribute(viewer, "/checkpoint", name, PETSC_STRING, NULL, &value);
  std::string s = value ? value : "";
  PetscFree(value);
  return s;
}

bool has_hdf5_signature(const std::string &path)
{
  std::ifstream f(path, std::ios::binary);
  char magic[8] = {};
  f.read(magic, 8);
  return f.gcount() == 8 && std::memcmp(magic, "\x89HDF\r\n\x1a\n", 8) == 0;
}

// Keeps the last keep checkpoints: path.(k-1) -> path.k, ..., path -> path.1
// (each a rename: every file stays whole).
void rotate(const std::string &path, int keep)
{
  auto name = [&](int k) { return k == 0 ? path : path + "." + std::to_string(k); };
  for (int k = keep - 1; k >= 1; --k) {
    std::ifstream probe(name(k - 1));
    if (probe) std::rename(name(k - 1).c_str(), name(k).c_str());
  }
}

// The checkpoint's datasets and attributes, in the open /checkpoint group;
// the same datasets VecView and ISView would write (what read_checkpoint
// loads): state N x nfields, mass N, material and id N x 1.
PetscErrorCode write_checkpoint_contents(ParallelFile *f, const SphModel &model, const NaturalSlice &slice,
                                         const std::string &scene, const std::string &options, double t, PetscInt step, double dt,
                                         const char *sum)
{
  PetscFunctionBeginUser;
  const StateLayout &L = model.layout();
  PetscCall(write_parallel_dataset(f, "state", H5T_NATIVE_DOUBLE, slice.u, L.nfields));
  PetscCall(write_parallel_dataset(f, "mass", H5T_NATIVE_DOUBLE, slice.mass));
  PetscCall(write_parallel_dataset(f, "material", H5T_NATIVE_INT, slice.material, 1));
  PetscCall(write_parallel_dataset(f, "id", H5T_NATIVE_INT, slice.id, 1));
  std::string axes;
  for (int d = 0; d < L.dim; ++d) axes += (d ? "," : "") + std::to_string(model.cell_axes()[d]);
  const int stepno = (int)step, ntotal = slice.part->total;
  write_parallel_attribute(f, "layout", L.signature());
  write_parallel_attribute(f, "scene", scene);
  write_parallel_attribute(f, "time", H5T_NATIVE_DOUBLE, &t);
  write_parallel_attribute(f, "dt", H5T_NATIVE_DOUBLE, &dt);
  write_parallel_attribute(f, "step", H5T_NATIVE_INT, &stepno);
  write_parallel_attribute(f, "n_particles", H5T_NATIVE_INT, &ntotal);
  write_parallel_attribute(f, "checksum", std::string(sum));
  write_parallel_attribute(f, "cell_axes", axes);
  write_parallel_attribute(f, "options", options);
  PetscCall(agree_failure(f->comm, &f->status));
  // On disk before the rename makes it the checkpoint (one fsync).
  if (!f->status.failed) f->status.note(H5Fflush(f->file, H5F_SCOPE_GLOBAL) >= 0);
  PetscCall(agree_failure(f->comm, &f->status));
  PetscFunctionReturn(0);
}

// A failed checkpoint write: the temporary file is emptied first (on a full
// disk HDF5 cannot close a file it cannot flush, and an unclosed file
// crashes the HDF5 library at exit), then closed and removed.
PetscErrorCode discard_checkpoint(ParallelFile *f, const std::string &tmp)
{
  PetscFunctionBeginUser;
  PetscMPIInt rank;
  PetscCallMPI(MPI_Comm_rank(f->comm, &rank));
  const bool emptied = rank == 0 && truncate(tmp.c_str(), 0) == 0; // fails when it was never created
  (void)emptied;
  PetscCallMPI(MPI_Barrier(f->comm));
  PetscCall(close_parallel_file(f));
  PetscCallMPI(MPI_Barrier(f->comm));
  if (rank == 0) std::remove(tmp.c_str());
  PetscFunctionReturn(0);
}

} // namespace

std::string read_checkpoint_options(const std::string &path)
{
  if (!has_hdf5_signature(path)) return "";
  PetscViewer viewer;
  if (PetscViewerHDF5Open(PETSC_COMM_SELF, path.c_str(), FILE_MODE_READ, &viewer)) return "";
  PetscBool has = PETSC_FALSE;
  PetscErrorCode err = PetscViewerHDF5HasAttribute(viewer, "/checkpoint", "options", &has);
  std::string text = !err && has ? read_string_attribute(viewer, "options", &err) : "";
  PetscViewerDestroy(&viewer);
  return err ? "" : text;
}

PetscErrorCode write_checkpoint(MPI_Comm comm, const std::string &path, const SphModel &model, const NaturalSlice &slice,
                                const std::string &scene, const std::string &options, int keep, double t, PetscInt step, double dt)
{
  PetscFunctionBeginUser;
  const StateLayout &L = model.layout();
  const Partition &part = *slice.part;
  const PetscInt n = part.count; // this rank's block
  // The checksum of the whole state: the hash runs through the blocks in
  // rank order (rank q continues rank q - 1's), ending on the last rank.
  PetscMPIInt rank, size;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCallMPI(MPI_Comm_size(comm, &size));
  unsigned long long hash = 1469598103934665603ULL;
  if (rank > 0) PetscCallMPI(MPI_Recv(&hash, 1, MPI_UNSIGNED_LONG_LONG, rank - 1, 0, comm, MPI_STATUS_IGNORE));
  hash = state_hash(slice.u, std::size_t(n) * L.nfields, hash);
  if (rank + 1 < size) PetscCallMPI(MPI_Send(&hash, 1, MPI_UNSIGNED_LONG_LONG, rank + 1, 0, comm));
  PetscCallMPI(MPI_Bcast(&hash, 1, MPI_UNSIGNED_LONG_LONG, size - 1, comm));
  char sum[32];
  std::snprintf(sum, sizeof sum, "%016llx", hash);
  const std::string tmp = path + ".tmp";
  ParallelFile f;
  PetscCall(open_parallel_file(comm, tmp, true, n, &f));
  PetscCall(open_parallel_group(&f, "/checkpoint"));
  PetscCall(write_checkpoint_contents(&f, model, slice, scene, options, t, step, dt, sum));
  if (!f.status.failed) PetscCall(close_parallel_file(&f));
  if (f.status.failed) {
    const std::string reason = io_reason(f.status.err, tmp); // before discarding frees the space
    PetscCall(discard_checkpoint(&f, tmp));
    throw IoError("writing checkpoint '" + tmp + "' (step " + std::to_string(step) + "): " + reason +
                  "; the half-written file was removed, the previous checkpoint '" + path + "' is intact");
  }
  if (rank == 0) rotate(path, keep);
  IoStatus status;
  errno = 0;
  status.note(rank != 0 || std::rename(tmp.c_str(), path.c_str()) == 0);
  PetscCall(agree_failure(comm, &status));
  if (status.failed) {
    if (rank == 0) std::remove(tmp.c_str());
    throw IoError("renaming checkpoint '" + tmp + "' to '" + path + "': " + io_reason(status.err, path) +
                  "; the previous checkpoint is intact");
  }
  PetscCall(warn_if_checkpoint_will_not_fit(comm, path, (long)part.total, L.nfields));
  PetscFunctionReturn(0);
}

PetscErrorCode warn_if_checkpoint_will_not_fit(MPI_Comm comm, const std::string &path, long n_particles, int nfields)
{
  PetscFunctionBeginUser;
  PetscMPIInt rank;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  if (rank != 0) PetscFunctionReturn(0);
  // state, mass, material, id, and HDF5's headers
  const double needed = double(n_particles) * (8.0 * nfields + 16.0) + 8e3, free = free_bytes(path);
  if (free >= 0 && free < needed)
    PetscCall(PetscFPrintf(PETSC_COMM_SELF, PETSC_STDERR,
                           "csph: warning: the next checkpoint '%s' needs about %.1f MB, its file system has %.1f MB free: "
                           "it will fail unless space is freed\n",
                           path.c_str(), needed / 1e6, free / 1e6));
  PetscFunctionReturn(0);
}

PetscErrorCode read_checkpoint(MPI_Comm comm, const std::string &path, const std::string &expected_layout,
                               const std::string &expected_scene, Checkpoint *ck)
{
  PetscFunctionBeginUser;
  const std::string what = "-csph_restart: '" + path + "'";
  {
    std::ifstream probe(path);
    if (!probe) throw UserError(what + ": cannot read the file");
  }
  if (!has_hdf5_signature(path)) throw UserError(what + ": not an HDF5 file (truncated or corrupt checkpoint)");
  PetscViewer viewer;
  PetscErrorCode err = PetscViewerHDF5Open(comm, path.c_str(), FILE_MODE_READ, &viewer);
  if (err) throw UserError(what + ": HDF5 cannot open it (truncated or corrupt checkpoint)");
  try {
    PetscBool snapshots = PETSC_FALSE;
    PetscCall(PetscViewerHDF5HasGroup(viewer, "/snapshots", &snapshots));
    if (snapshots)
      throw UserError(what + ": an output file, not a checkpoint: its snapshots lack what a bitwise continuation needs (the step size, "
                             "the order of the sums, a fresh start of the step); restart from the -csph_checkpoint file of that run");
    ck->layout = read_string_attribute(viewer, "layout", &err);
    if (err) throw UserError(what + ": not a csph checkpoint (no /checkpoint layout attribute)");
    ck->scene = read_string_attribute(viewer, "scene", &err);
    if (ck->layout != expected_layout)
      throw UserError(what + ": written with state layout " + ck->layout + ", this run has " + expected_layout);
    if (ck->scene != expected_scene)
      throw UserError(what + ": written for scene '" + ck->scene + "', this run is scene '" + expected_scene + "'");
    const std::string expected_sum = read_string_attribute(viewer, "checksum", &err);
    PetscReal t = 0, dt = 0;
    PetscInt step = 0;
    err = PetscViewerHDF5ReadAttribute(viewer, "/checkpoint", "time", PETSC_REAL, NULL, &t);
    if (!err) err = PetscViewerHDF5ReadAttribute(viewer, "/checkpoint", "dt", PETSC_REAL, NULL, &dt);
    if (!err) err = PetscViewerHDF5ReadAttribute(viewer, "/checkpoint", "step", PETSC_INT, NULL, &step);
    if (err) throw UserError(what + ": time, dt or step attribute missing or unreadable");
    ck->time = t;
    ck->dt = dt;
    ck->step = step;
    PetscBool has_axes = PETSC_FALSE;
    PetscCall(PetscViewerHDF5HasAttribute(viewer, "/checkpoint", "cell_axes", &has_axes));
    if (has_axes) {
      const std::string axes = read_string_attribute(viewer, "cell_axes", &err);
      int a[3] = {-1, -1, -1};
      if (err || std::sscanf(axes.c_str(), "%d,%d,%d", &a[0], &a[1], &a[2]) < 1)
        throw UserError(what + ": unreadable cell_axes attribute (corrupt checkpoint)");
      std::copy(a, a + 3, ck->cell_axes);
    }
    PetscCall(PetscViewerHDF5PushGroup(viewer, "/checkpoint"));
    err = read_doubles(viewer, comm, "state", &ck->state);
    if (!err) err = read_doubles(viewer, comm, "mass", &ck->constants.mass);
    if (!err) err = read_ints(viewer, comm, "material", &ck->constants.material);
    if (!err) err = read_ints(viewer, comm, "id", &ck->constants.id);
    if (err) throw UserError(what + ": a dataset is missing or unreadable (truncated or corrupt checkpoint)");
    PetscCall(PetscViewerHDF5PopGroup(viewer));
    const std::size_t n = ck->constants.mass.size();
    if (ck->state.size() != n * (std::count(expected_layout.begin(), expected_layout.end(), ',') + 1) ||
        ck->constants.material.size() != n || ck->constants.id.size() != n)
      throw UserError(what + ": dataset sizes disagree (corrupt checkpoint)");
    if (state_checksum(ck->state.data(), ck->state.size()) != expected_sum)
      throw UserError(what + ": the state does not match its checksum (corrupt checkpoint)");
  } catch (...) {
    PetscViewerDestroy(&viewer);
    throw;
  }
  PetscCall(PetscViewerDestroy(&viewer));
  PetscFunctionReturn(0);
}

} // namespace csph
