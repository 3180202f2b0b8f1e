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
//   /xdmf/polyvertex_N                     N x 1  0 .. N-1 (one shared by every snapshot)
#pragma once
#include <string>
#include <vector>

#include <petscviewer.h>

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

// Writes the snapshot's multi-component arrays into the viewer's current
// group (collectively; each rank its block of the natural order) and the
// shared connectivity if the file has none of this length yet.
PetscErrorCode write_xdmf_arrays(PetscViewer viewer, MPI_Comm comm, const StateLayout &L, const NaturalSlice &slice);

// The .xmf beside `h5_path` (its .h5 replaced by .xmf): every snapshot of
// `steps`, the arrays of `fields`, material and id as integers.  Rank 0
// writes it.
PetscErrorCode write_xdmf_index(MPI_Comm comm, const std::string &h5_path, const std::vector<XdmfStep> &steps,
                                const XdmfFields &fields);

} // namespace csph
