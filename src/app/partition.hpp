// The natural order of the particles: rank p holds the block [first,
// first + count) of state indices for output (snapshots and checkpoints are
// written in state order, the same file whatever the number of ranks). The
// time integrator's own distribution is by spatial domain instead
// (integrate/distribution.hpp).
#pragma once
#include <vector>

#include <petscsys.h>

namespace csph {

struct Partition {
  int first = 0, count = 0, total = 0; // this rank's particles, of total
  std::vector<int> begin;               // rank q holds [begin[q], begin[q + 1])
  int owner(int i) const;               // the rank holding particle i
  static PetscErrorCode make(MPI_Comm comm, int total, Partition *p);
};

// This rank's block of the natural order, as written out.
struct NaturalSlice {
  const Partition *part = nullptr;
  const double *u = nullptr;                           // count x nfields: the state
  const double *rho = nullptr, *p = nullptr, *c = nullptr; // derived fields (snapshots)
  const double *mass = nullptr;
  const int *material = nullptr, *id = nullptr;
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
