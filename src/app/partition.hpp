// How the particles are divided over the MPI ranks (replicated data; see
// README "Running on several ranks"). Every rank holds the whole state; rank
// p owns the particles [first, first + count) of the state Vec -- a
// contiguous block of the scene's lattice order -- for the time integrator's
// vector operations, the post-step updates and the HDF5 slices it writes;
// the pair sweep is divided by space instead (SphModel::set_partition).
#pragma once
#include <vector>

#include <petscsys.h>

namespace csph {

struct Partition {
  int first = 0, count = 0, total = 0; // this rank's particles, of total
  std::vector<int> begin;               // rank q owns [begin[q], begin[q + 1])
  int owner(int i) const;               // the rank owning particle i
  static PetscErrorCode make(MPI_Comm comm, int total, Partition *p);
};

inline int Partition::owner(int i) const
{
  int lo = 0, hi = int(begin.size()) - 2; // begin has ranks + 1 entries
  while (lo < hi) {
    const int mid = (lo + hi + 1) / 2;
    if (begin[mid] <= i) lo = mid;
    else hi = mid - 1;
  }
  return lo;
}

inline PetscErrorCode Partition::make(MPI_Comm comm, int total, Partition *p)
{
  PetscFunctionBeginUser;
  PetscMPIInt rank, size;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCallMPI(MPI_Comm_size(comm, &size));
  p->total = total;
  p->begin.assign(size + 1, 0);
  for (int q = 0; q < size; ++q) p->begin[q + 1] = p->begin[q] + total / size + (q < total % size ? 1 : 0);
  p->first = p->begin[rank];
  p->count = p->begin[rank + 1] - p->first;
  PetscFunctionReturn(0);
}

} // namespace csph
