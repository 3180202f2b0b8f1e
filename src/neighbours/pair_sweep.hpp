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
#include <cstring>
#include <initializer_list>
#include <memory>
#include <vector>

#include <emmintrin.h>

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
  std::size_t cursor = 0, list_cursor = 0;
};

// What one sweep found and computed, kept for a later sweep of the same
// plan and positions (which visits the same pairs, block by block, in the
// same order): per block, the partner lists the sweep found (PairSweep::run
// with the cache: the later sweep reads them instead of searching) and the
// runs of values a body appended (read back in the same order; what they
// hold is the body's business). The sweep sets SweepScratch::block and resets
// its cursors at each block's start. Each block keeps at most its budget
// (start()): from the first list or run beyond it on, none of its later ones
// are kept, and the later sweep finds them missing (nullptr) and searches or
// evaluates them itself.
struct PairCache {
  // A block's kept values or lists: grown within its budget; from the first
  // run beyond the budget on, nothing more is kept.
  template <class T> struct Kept {
    std::unique_ptr<T[]> data; // uninitialised beyond size
    std::size_t size = 0, capacity = 0, budget = 0;
    bool full = false;
    void reset(std::size_t b)
    {
      size = 0;
      full = false;
      budget = b;
    }
    // Room for n more (where they go), or nullptr.
    T *grow(std::size_t n)
    {
      if (full || size + n > budget) {
        full = true;
        return nullptr;
      }
      if (size + n > capacity) {
        const std::size_t cap = std::min(budget, std::max({2 * capacity, size + n, std::size_t(4096)}));
        std::unique_ptr<T[]> d(new T[cap]);
        std::copy(data.get(), data.get() + size, d.get());
        data = std::move(d);
        capacity = cap;
      }
      T *at = data.get() + size;
      size += n;
      return at;
    }
  };
  struct Block {
    Kept<double> values; // the body's runs
    Kept<int> lists;     // per particle: n, then its n partners
  };
  std::vector<Block> blocks;
  bool replay = false;
  // Empties it for recording a sweep whose block b, of particles
  // [bounds[b], bounds[b + 1]), keeps the lists and three values each of at
  // most pairs[b] pairs; keeps the memory.
  void start(const std::vector<int> &bounds, const std::vector<std::size_t> &pairs)
  {
    blocks.resize(pairs.size());
    for (std::size_t b = 0; b < pairs.size(); ++b) {
      blocks[b].values.reset(3 * pairs[b]);
      blocks[b].lists.reset(pairs[b] + 2 * std::size_t(bounds[b + 1] - bounds[b])); // two lists per particle at most
    }
    replay = false;
  }
  // Recording: the runs src[0..m) of n values each as block b's next run
  // (false, and none kept, once the budget is spent).
  bool append(int b, std::initializer_list<const double *> src, std::size_t n)
  {
    double *at = blocks[b].values.grow(src.size() * n);
    if (!at) return false;
    for (const double *v : src) {
      stream(at, v, n);
      at += n;
    }
    return true;
  }
  // Replaying: the n values of block b's run that started at `at`, or nullptr if it was not kept.
  const double *find(int b, std::size_t at, std::size_t n) const
  {
    const Kept<double> &k = blocks[b].values;
    return at + n <= k.size ? k.data.get() + at : nullptr;
  }
  // Recording: the next partner list of block b, js[0..n) (while the budget lasts).
  void append_list(int b, int n, const int *js)
  {
    if (int *at = blocks[b].lists.grow(1 + std::size_t(n))) {
      stream(at, &n, 1);
      stream(at + 1, js, n);
    }
  }
  // Replaying: block b's list that started at `at` (its length, then its partners), or nullptr.
  const int *find_list(int b, std::size_t at) const
  {
    const Kept<int> &k = blocks[b].lists;
    return at < k.size ? k.data.get() + at : nullptr;
  }
  // After a block's recording: its streamed stores ordered before what follows
  // (the other threads read them after the sweep's barrier).
  static void flush() { _mm_sfence(); }
  std::size_t memory_bytes() const
  {
    std::size_t n = 0;
    for (const Block &b : blocks) n += b.values.capacity * sizeof(double) + b.lists.capacity * sizeof(int);
    return n;
  }

private:
  // Non-temporal stores (SSE2): what is kept is read once, by the next sweep,
  // after about as much other data has passed through the caches; storing it
  // past them saves reading each line before writing it (2.7 ns of the
  // gradient pass's 28 per pair at the spherical Noh's h = 0.7, t = 60).
  static void stream(double *dst, const double *src, std::size_t n)
  {
    for (std::size_t t = 0; t < n; ++t) {
      long long v;
      std::memcpy(&v, src + t, sizeof v);
      _mm_stream_si64(reinterpret_cast<long long *>(dst + t), v);
    }
  }
  static void stream(int *dst, const int *src, std::size_t n)
  {
    for (std::size_t t = 0; t < n; ++t) _mm_stream_si32(dst + t, src[t]);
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
  // ghost flags, cutoff radius rc. Returns the number of pairs visited. With
  // a cache: recording, the partner lists found are kept in it; replaying,
  // they are read from it (where kept) instead of searched.
  template <class Body> long run(Body &body, const CellGrid &grid, const double *const *x, const signed char *ghost,
                                 double rc, PairCache *cache = nullptr);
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
  template <int Dim> static void partner_distances(const View<Dim> &w, int k, bool forward, const int *js, int n,
                                                   SweepScratch &s);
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

// The squared distances of k's partners js[0..n) into s.q2, as
// forward_partners (forward) or backward_partners compute them: the same bits.
template <int Dim>
void PairSweep::partner_distances(const View<Dim> &w, int k, bool forward, const int *js, int n, SweepScratch &s)
{
  const double *const *x = w.x;
  double *q2s = s.q2.data();
  for (int t = 0; t < n; ++t) {
    const int j = js[t];
    const double dx0 = forward ? x[0][k] - x[0][j] : x[0][j] - x[0][k];
    double q2 = dx0 * dx0;
    for (int d = 1; d < Dim; ++d) {
      const double dx = forward ? x[d][k] - x[d][j] : x[d][j] - x[d][k];
      q2 += dx * dx;
    }
    q2s[t] = q2;
  }
}

template <class Body>
long PairSweep::run(Body &body, const CellGrid &grid, const double *const *x, const signed char *ghost, double rc,
                    PairCache *cache)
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
    s.cursor = s.list_cursor = 0;
    // k's forward (or backward) partners: searched, or read from the cache.
    auto partners = [&](int k, bool forward, const int *&js) -> int {
      if (cache && cache->replay)
        if (const int *list = cache->find_list(blk, s.list_cursor)) {
          const int n = list[0];
          s.list_cursor += 1 + std::size_t(n);
          js = list + 1;
          partner_distances<Dim>(w, k, forward, js, n, s);
          return n;
        }
      const int n = forward ? forward_partners<Dim>(w, k, s) : backward_partners<Dim>(w, k, k0, s);
      js = s.j.data();
      if (cache && !cache->replay) cache->append_list(blk, n, js);
      return n;
    };
    double *acc = acc_.data();
    for (int k = k0; k < k1; ++k) body.init(k, acc + std::size_t(S) * k);
    if (k0 > 0) {
      // Pairs (f, k) with f in an earlier block: k's side, in order of f.
      for (int k = k0; k < k1; ++k) {
        const int *fs;
        const int n = partners(k, false, fs);
        if (n > 0) body.seconds(k, fs, s.q2.data(), n, s, acc + std::size_t(S) * k);
      }
    }
    for (int k = k0; k < k1; ++k) {
      const int *js;
      const int n = partners(k, true, js);
      const int split = static_cast<int>(std::lower_bound(js, js + n, k1) - js);
      body.first(k, js, s.q2.data(), n, split, s, acc);
      body.finish(k, acc + std::size_t(S) * k);
      npairs += n;
    }
    if (cache && !cache->replay) cache->flush();
  }
  return npairs;
}

} // namespace csph
