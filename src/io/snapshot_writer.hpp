// HDF5 output of snapshots (schema in README.md) and the XDMF index beside it
// so ParaView opens the particles with their fields.
//
//   /                      attributes geometry, h, units, scene, options, material_names,
//                          materials (the parameters used), csph_version
//   /snapshots/NNNNNNNN    attributes time, step; 1-D datasets of length N:
//                          coordinates and velocities (r, z, v_r, v_z in rz), rho, e, p, c,
//                          mass, material, id; strength scenes add s_rr, s_zz, s_rz, s_tt, eps_p;
//                          N x 3 points and velocity, N x 6 deviatoric_stress for ParaView (io/xdmf.hpp)
//   /                      at the end of a run: wall_time_s, steps, end_time
#pragma once
#include <string>
#include <vector>

#include <petscsys.h>

#include "app/partition.hpp"
#include "io/io_error.hpp"
#include "io/xdmf.hpp"
#include "physics/sph_model.hpp"

namespace csph {

struct ParallelFile;

struct OutputAttributes {
  std::string scene, options, material_names;
  std::string materials; // the material parameters used, one material a line
  std::string version;   // csph's (app/version.hpp)
};

class SnapshotWriter {
public:
  // Creates (truncates) the file and writes the root attributes.
  PetscErrorCode create(MPI_Comm comm, const std::string &path, const SphModel &model, const OutputAttributes &attrs);
  // A restarted run at `step`: appends to an existing output file of the same
  // geometry, dropping its snapshots after `step` (they are recomputed);
  // creates the file if there is none.
  PetscErrorCode reopen(MPI_Comm comm, const std::string &path, const SphModel &model, const OutputAttributes &attrs,
                        PetscInt step);
  // One snapshot: each rank writes its block of the natural order
  // (collectively), state, derived fields and constants from `slice`. An
  // optional note is written as the group attribute "note" (e.g. why the
  // run stopped).
  PetscErrorCode write(const SphModel &model, const NaturalSlice &slice, PetscInt step, double t,
                       const std::string &note = "");
  PetscInt last_step() const { return last_step_; }
  const std::string &path() const { return path_; }

  // The end of a run (or of its restarted part): root attributes wall_time_s
  // (the time integration's wall time), steps (the step count reached, from
  // t = 0 across restarts) and end_time.
  PetscErrorCode write_run_summary(double wall_seconds, PetscInt steps, double t);

private:
  void attach(MPI_Comm comm, const std::string &path, const SphModel &model);
  PetscErrorCode write_xdmf() const;
  // The file of one snapshot: opened (checked to be this run's file) with
  // the snapshot's group, and closed; on a failure the half-written group
  // is removed and IoError thrown (on every rank alike).
  PetscErrorCode open_snapshot(PetscInt step, double t, int nlocal, ParallelFile *o) const;
  PetscErrorCode close_snapshot(ParallelFile *o, PetscInt step, double t);
  std::string describe(PetscInt step, double t) const;
  // Writes the index text `text` to xmf: the part that changed since the last.
  void update_index(const std::string &text, const std::string &xmf) const;
  PetscErrorCode check_index();
  PetscErrorCode release_snapshot_space() const;
  FileIdentity identity_;              // the output file as this run last closed it
  off_t closed_size_ = 0;              // and its size then
  mutable IoStatus index_status_;      // rank 0's index write
  mutable std::string index_text_;     // and the text it wrote last
  MPI_Comm comm_ = MPI_COMM_NULL;
  std::string path_;
  PetscErrorCode write_xdmf_arrays(ParallelFile *o, const StateLayout &L, const NaturalSlice &slice) const;
  std::vector<XdmfStep> written_;
  XdmfFields fields_;             // what the XDMF index shows of each snapshot
  mutable std::string grids_;     // the index's grids of written_[0 .. grids_done_)
  mutable std::size_t grids_done_ = 0;
  Geometry geometry_ = Geometry::rz;
  PetscInt last_step_ = -1;
};

} // namespace csph
