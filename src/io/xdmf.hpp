// What ParaView needs beside the snapshots: the multi-component arrays of a
// snapshot (points, velocity, deviatoric stress) and the XDMF 3 index that
// every ParaView reader accepts (Xdmf3ReaderS, the default, and the legacy
// XDMF reader): an N x 3 geometry, a Polyvertex topology with its
// connectivity, node attributes naming HDF5 datasets by a path relative to
// the .xmf's own folder, in a temporal collection.
//
//   /snapshots/NNNNNNNN/points             N x 3  positions, padded with zeros:
//                                                  (r, z, 0) rz, (r, 0, 0) cyl1d,
//                                                  (x, y, 0) planar2d, (x, y, z) cart3d
//   /snapshots/NNNNNNNN/velocity           N x 3  the velocity, padded the same way
//   /snapshots/NNNNNNNN/deviatoric_stress  N x 6  strength scenes: (s_rr, s_zz, s_tt, s_rz, 0, 0),
//                                                  ParaView's Tensor6 order (XX, YY, ZZ, XY,
//                                                  YZ, XZ) with x = r, y = z, z = theta
//   /xdmf/polyvertex_N                     N x 1  0 .. N-1 (int; one shared by every snapshot)
//
// Only the data and the text: io/snapshot_writer.cpp writes them.
#pragma once
#include <string>
#include <vector>

#include <petscsys.h>

#include "app/partition.hpp"
#include "physics/layout.hpp"

namespace csph {

// One snapshot in the index.
struct XdmfStep {
  PetscInt step;
  double t;
  PetscInt n;
};

// What the index shows of every snapshot: the 1-D fields (scalars), and
// whether the stress tensor is there.
struct XdmfFields {
  std::vector<std::string> scalars;
  bool stress = false;
};

// This rank's block (n x 3, row-major) of the state's positions or
// velocities (offset L.pos or L.vel), the missing components zero.
std::vector<double> xdmf_vectors(const StateLayout &L, const NaturalSlice &slice, int offset);
// This rank's block (n x 6) of the deviatoric stress as a Tensor6.
std::vector<double> xdmf_stress6(const StateLayout &L, const NaturalSlice &slice);
// The connectivity dataset of N particles, a path from the root.
std::string xdmf_connectivity_path(PetscInt n);

// The .xmf beside `h5_path` (its .h5 replaced by .xmf), and the .h5's name
// relative to the .xmf's folder (the same folder: its bare name).
void xdmf_index_names(const std::string &h5_path, std::string *xmf, std::string *h5_name);
// One snapshot's grid of the index, and the whole index around the grids.
std::string xdmf_grid(const std::string &h5_name, const XdmfStep &e, const XdmfFields &fields);
std::string xdmf_index(const std::string &grids);

} // namespace csph
