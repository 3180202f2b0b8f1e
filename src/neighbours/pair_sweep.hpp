// The pair sweep: every pair {i, j} closer than the cutoff, once, in a fixed order.
//
// It knows no physics. It is handed the positions and ghost flags of the
// particles in the cell grid's sorted (internal) order and an interaction
// (a "body", physics/interactions.hpp), and calls the body for each particle
// and its partners:
//
// - each pair is visited once, under its lower internal index i (first):
//   the partners j > i of i are found in the few contiguous index ranges of
//   its forward half stencil (CellGrid::forward_ranges; distances of all
//   candidates vectorised, then the partners picked);
// - threads take contiguous blocks of the internal order with about equal
//   work; a pair whose partner lies in a later block is computed by both
//   blocks, each adding only its own side (the later block first, before its
//   own pairs, in the same order and with the same operations), so blocks
//   never write each other's sums;
// - each particle's sums are therefore accumulated in one fixed order -- its
//   self term, then its pairs as second partner by increasing first index,
//   then its pairs as first -- whatever the blocking: the result is bitwise
//   the same on any number of threads, and on any number of ranks when each
//   rank sweeps its slab of the whole's sorted order.
//
// A body provides
//   kStride, kDim: doubles of sums per particle, space dimension;
//   init(k, a): the self term of k into its sums a;
//   seconds(k, fs, q2s, n, s, a): pairs (fs[t], k), fs[t] < k, added to k's
//     sums a only (the same bits as k's side in the sweep of fs[t]);
//   first(k, js, q2s, n, split, s, acc): the pairs of k with its forward
//     partners js[0..n), added to k's sums and, for the first `split`
//     (partners in the block), to theirs;
//   finish(k, a): k's sums are complete.
// Ghosts (mirror and periodic images) are swept like particles, but a pair
// of two ghosts is never visited.
#pragma once
#include <algorithm>
#include <cstddef>
#include <memory>
#include <vector>

#include <omp.h>

#include "neighbours/cell_grid.hpp"

namespace csph {

// Per-thread buffers of the sweep: one particle's partners and their kernels,
// a value per partner for the body's own use (u); the block being swept and
// a position in it (for a PairCache).
struct SweepScratch {
  std::vector<int> j;
  std::vector<double> q2, w, q1, b, xi, i0e, cand, u;
  int block = 0;
  std::size_t cursor = 0;
};

// Values a body computed for the pairs of one sweep, kept for a later sweep
// of the same plan and positions (which visits the same pairs, block by
// block, in the same order): per block, the runs a body appended, read back
// in the same order. The sweep sets SweepScratch::block and resets its
// cursor at each block's start; what the runs hold is the body's business.
// Each block keeps at most its budget of values (start()): from the first
// run beyond it on, none of its later runs are kept, and the later sweep
// finds them missing (find() = nullptr).
struct PairCache {
  struct Block {
    std::unique_ptr<double[]> data; // uninitialised beyond size
    std::size_t size = 0, capacity = 0, budget = 0;
    bool full = false;
  };
  std::vector<Block> blocks;
  bool replay = false;
  // Empties it for recording a sweep whose block b keeps at most budget[b]
  // values; keeps the memory.
  void start(const std::vector<std::size_t> &budget)
  {
    blocks.resize(budget.size());
    for (std::size_t b = 0; b < budget.size(); ++b) {
      blocks[b].size = 0;
      blocks[b].full = false;
      blocks[b].budget = budget[b];
    }
    replay = false;
  }
  // Recording: room for the n values of the next run of block b (where they
  // go), or nullptr when the block's budget is spent (from then on).
  double *append(int b, std::size_t n)
  {
    Block &k = blocks[b];
    if (k.full || k.size + n > k.budget) {
      k.full = true;
      return nullptr;
    }
    if (k.size + n > k.capacity) {
      const std::size_t cap = std::min(k.budget, std::max({2 * k.capacity, k.size + n, std::size_t(4096)}));
      std::unique_ptr<double[]> d(new double[cap]);
      std::copy(k.data.get(), k.data.get() + k.size, d.get());
      k.data = std::move(d);
      k.capacity = cap;
    }
    double *at = k.data.get() + k.size;
    k.size += n;
    return at;
  }
  // Replaying: the n values of block b's run that started at `at`, or nullptr if it was not kept.
  const double *find(int b, std::size_t at, std::size_t n) const
  {
    const Block &k = blocks[b];
    return at + n <= k.size ? k.data.get() + at : nullptr;
  }
  std::size_t memory_bytes() const
  {
    std::size_t n = 0;
    for (const Block &b : blocks) n += b.capacity * sizeof(double);
    return n;
  }
};

class PairSweep {
public:
  // Plans the sweep of the sorted particles [s0, s1) of grid (the share:
  // all of them, or a rank's rows) on nthreads threads: contiguous blocks
  // of about the same number of candidate partners. Also the largest
  // candidate count, for the per-thread buffers.
  void plan(const CellGrid &grid, int s0, int s1, int nthreads);
  // Block boundaries: blocks()[0] = s0 < ... < blocks().back() = s1.
  const std::vector<int> &blocks() const { return blocks_; }
  int begin() const { return blocks_.front(); }
  int end() const { return blocks_.back(); }
  // The estimated work of sorted particle k (candidates + a constant), and of k0 <= k < k1.
  double cost(int k) const { return double(cost_[k + 1] - cost_[k]); }
  double cost(int k0, int k1) const { return double(cost_[k1] - cost_[k0]); }

  // Sweeps the planned share with body: positions x[d][k] (d < Body::kDim),
  // ghost flags, cutoff radius rc. Returns the number of pairs visited.
  template <class Body> long run(Body &body, const CellGrid &grid, const double *const *x, const signed char *ghost,
                                 double rc);
  std::size_t memory_bytes() const;

private:
  template <int Dim> struct View {
    const CellGrid &grid;
    const double *const *x;
    const signed char *ghost;
    double rc2;
  };
  template <int Dim> static int forward_partners(const View<Dim> &w, int k, SweepScratch &s);
  template <int Dim> static int backward_partners(const View<Dim> &w, int k, int k0, SweepScratch &s);
  long straddle_cost(const CellGrid &grid, int s) const;
  void split_balanced(const CellGrid &grid, int k0, int k1, int nb, std::vector<int> &begin) const;

  std::vector<int> blocks_{0, 0};
  std::vector<long> cost_;  // prefix sums of the per-particle work
  int max_candidates_ = 0;  // most candidates (forward or backward) of any particle
  std::vector<double> acc_; // the bodies' sums, kStride per sorted particle
  std::vector<SweepScratch> scratch_;
};

// Forward partners of sorted particle k (internal index j > k, closer than
// the cutoff, not both ghosts) in increasing order, with their squared
// distances |x_k - x_j|^2; returns their number.
template <int Dim> int PairSweep::forward_partners(const View<Dim> &w, int k, SweepScratch &s)
{
  int b[CellGrid::kMaxRanges], e[CellGrid::kMaxRanges];
  const int nr = w.grid.forward_ranges(k, b, e);
  const double rc2 = w.rc2;
  double xk[Dim];
  const double *xd[Dim];
  for (int d = 0; d < Dim; ++d) {
    xk[d] = w.x[d][k];
    xd[d] = w.x[d];
  }
  // Squared distances of all candidates (contiguous ranges: vectorised),
  // then the partners among them.
  double *cand = s.cand.data();
  int c = 0;
  for (int r = 0; r < nr; ++r) {
    const int len = e[r] - b[r];
    const int j0 = b[r];
    for (int t = 0; t < len; ++t) {
      const double dx0 = xk[0] - xd[0][j0 + t];
      double q2 = dx0 * dx0;
      for (int d = 1; d < Dim; ++d) {
        const double dx = xk[d] - xd[d][j0 + t];
        q2 += dx * dx;
      }
      cand[c + t] = q2;
    }
    c += len > 0 ? len : 0;
  }
  int *js = s.j.data();
  double *q2s = s.q2.data();
  const signed char *ghost = w.ghost;
  int n = 0;
  c = 0;
  if (!ghost[k]) {
    for (int r = 0; r < nr; ++r)
      for (int j = b[r]; j < e[r]; ++j) {
        const double q2 = cand[c++];
        js[n] = j;
        q2s[n] = q2;
        n += q2 < rc2;
      }
  } else {
    for (int r = 0; r < nr; ++r)
      for (int j = b[r]; j < e[r]; ++j) {
        const double q2 = cand[c++];
        js[n] = j;
        q2s[n] = q2;
        n += (q2 < rc2) & !ghost[j];
      }
  }
  return n;
}

// Backward partners f < k0 of sorted particle k (closer than the cutoff, not
// both ghosts) in increasing order, with |x_f - x_k|^2; returns their number.
template <int Dim> int PairSweep::backward_partners(const View<Dim> &w, int k, int k0, SweepScratch &s)
{
  int b[CellGrid::kMaxRanges], e[CellGrid::kMaxRanges];
  const int nr = w.grid.backward_ranges(k, b, e);
  const double rc2 = w.rc2;
  const double *const *x = w.x;
  int *js = s.j.data();
  double *q2s = s.q2.data();
  const bool gk = w.ghost[k];
  int n = 0;
  for (int r = 0; r < nr; ++r) {
    const int end = std::min(e[r], k0);
    for (int f = b[r]; f < end; ++f) {
      const double dx0 = x[0][f] - x[0][k];
      double q2 = dx0 * dx0;
      for (int d = 1; d < Dim; ++d) {
        const double dx = x[d][f] - x[d][k];
        q2 += dx * dx;
      }
      js[n] = f;
      q2s[n] = q2;
      n += q2 < rc2 && !(gk && w.ghost[f]);
    }
  }
  return n;
}

template <class Body>
long PairSweep::run(Body &body, const CellGrid &grid, const double *const *x, const signed char *ghost, double rc)
{
  constexpr int S = Body::kStride;
  constexpr int Dim = Body::kDim;
  const View<Dim> w{grid, x, ghost, rc * rc};
  acc_.resize(std::size_t(S) * grid.size());
  if (scratch_.size() < std::size_t(omp_get_max_threads())) scratch_.resize(omp_get_max_threads());
  const int nb = static_cast<int>(blocks_.size()) - 1;
  long npairs = 0;
#pragma omp parallel for schedule(dynamic, 1) reduction(+ : npairs) if (nb > 1)
  for (int blk = 0; blk < nb; ++blk) {
    SweepScratch &s = scratch_[omp_get_thread_num()];
    if (static_cast<int>(s.j.size()) < max_candidates_ + 1) {
      for (auto *a : {&s.q2, &s.w, &s.q1, &s.b, &s.xi, &s.i0e, &s.cand, &s.u}) a->resize(max_candidates_ + 1);
      s.j.resize(max_candidates_ + 1);
    }
    const int k0 = blocks_[blk], k1 = blocks_[blk + 1];
    s.block = blk;
    s.cursor = 0;
    double *acc = acc_.data();
    for (int k = k0; k < k1; ++k) body.init(k, acc + std::size_t(S) * k);
    if (k0 > 0) {
      // Pairs (f, k) with f in an earlier block: k's side, in order of f.
      for (int k = k0; k < k1; ++k) {
        const int n = backward_partners<Dim>(w, k, k0, s);
        if (n > 0) body.seconds(k, s.j.data(), s.q2.data(), n, s, acc + std::size_t(S) * k);
      }
    }
    for (int k = k0; k < k1; ++k) {
      const int n = forward_partners<Dim>(w, k, s);
      const int split = static_cast<int>(std::lower_bound(s.j.data(), s.j.data() + n, k1) - s.j.data());
      body.first(k, s.j.data(), s.q2.data(), n, split, s, acc);
      body.finish(k, acc + std::size_t(S) * k);
      npairs += n;
    }
  }
  return npairs;
}

} // namespace csph
