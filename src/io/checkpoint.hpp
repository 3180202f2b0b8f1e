// Checkpoints: everything a run needs to continue bit for bit.
//
// Contents (HDF5 through PETSc's viewer, so it is written collectively):
//   /checkpoint          attributes layout (e.g. "rz:r,z,v_r,v_z,rho,e"), scene, time,
//                        step, dt, n_particles, checksum (FNV-1a of the state bytes),
//                        options (the run's options, PetscOptionsGetAll: a restart uses them)
//   /checkpoint/state    the packed state, N x nfields
//   /checkpoint/mass     per-particle constants; material and id as integers
// Written atomically: to FILE.tmp, closed, then renamed over FILE, so the
// previous checkpoint stays whole until the new one is complete; with keep
// N > 1 the previous ones move to FILE.1 ... FILE.(N-1) first. Read back
// only after the HDF5 signature, the layout, the scene and the checksum
// match; otherwise refused with a one-line UserError.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <petscsys.h>

#include "app/partition.hpp"
#include "physics/sph_model.hpp"

namespace csph {

struct Checkpoint {
  std::string layout, scene;
  double time = 0.0, dt = 0.0;
  PetscInt step = 0;
  ParticleConstants constants;
  std::vector<double> state;
  int cell_axes[3] = {-1, -1, -1}; // -1: not recorded (the model chooses)
};

// Writes the state (each rank its block of the natural order, collectively)
// to path.tmp, then renames it to path: the previous checkpoint stays whole
// until the new one is. The checksum is of the whole state in state order
// (chained from rank to rank), so a checkpoint is the same file whatever the
// number of ranks that wrote it. cell_axes: the model's (the order of the
// sums; a restart keeps it).
// keep: checkpoints kept (path, path.1, ..., path.(keep-1), newest first).
PetscErrorCode write_checkpoint(MPI_Comm comm, const std::string &path, const SphModel &model, const NaturalSlice &slice,
                                const std::string &scene, const std::string &options, int keep, double t, PetscInt step, double dt);

// The options attribute of a checkpoint ("" if it has none or cannot be
// read: read_checkpoint says what is wrong with it).
std::string read_checkpoint_options(const std::string &path);

// Warns (one line, rank 0) when the file system of `path` has less free
// space than a checkpoint of n_particles x nfields needs (where it reports
// its free space): before the first checkpoint and after each, so the user
// can act before the next write fails. Collective.
PetscErrorCode warn_if_checkpoint_will_not_fit(MPI_Comm comm, const std::string &path, long n_particles, int nfields);

// Reads and verifies a checkpoint; throws UserError naming -csph_restart on
// anything wrong (missing, not HDF5, truncated, wrong layout or scene, bad checksum).
// With comm = PETSC_COMM_SELF each rank reads the whole state (any number of
// ranks may restart from any checkpoint).
PetscErrorCode read_checkpoint(MPI_Comm comm, const std::string &path, const std::string &expected_layout,
                               const std::string &expected_scene, Checkpoint *ck);

// FNV-1a over the bytes of the state (what the checksum attribute holds, in
// hex); state_hash continues a hash over more bytes (chaining ranks' blocks).
std::string state_checksum(const double *u, std::size_t n);
std::uint64_t state_hash(const double *u, std::size_t n, std::uint64_t hash = 1469598103934665603ULL);

} // namespace csph
