// HDF5 output of snapshots (schema in README.md) and the XDMF index beside it
// so ParaView opens the particles with their fields.
//
//   /                      attributes geometry, h, units, scene, options, material_names
//   /snapshots/NNNNNNNN    attributes time, step; 1-D datasets of length N:
//                          coordinates and velocities (r, z, v_r, v_z in rz), rho, e, p, c,
//                          mass, material, id; strength scenes add s_rr, s_zz, s_rz, s_tt, eps_p
#pragma once
#include <string>
#include <vector>

#include <petscsys.h>

#include "app/partition.hpp"
#include "io/io_error.hpp"
#include "physics/sph_model.hpp"

namespace csph {

struct ParallelFile;

struct OutputAttributes {
  std::string scene, options, material_names;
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
  struct Entry {
    PetscInt step;
    double t;
    PetscInt n;
  };
  std::vector<Entry> written_;
  std::vector<std::string> fields_;
  Geometry geometry_ = Geometry::rz;
  PetscInt last_step_ = -1;
};

} // namespace csph
