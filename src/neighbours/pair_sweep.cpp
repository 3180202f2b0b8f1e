#include "neighbours/pair_sweep.hpp"

namespace csph {

namespace {
// Blocks of the sweep per thread (dynamic scheduling: a thread that is
// descheduled on a loaded machine leaves its blocks to the others).
constexpr int kBlocksPerThread = 2;
constexpr int kMinBlock = 1024; // particles per block at least
} // namespace

// The extra work of a block starting at sorted index s > 0: its particles'
// pairs with partners before s (the "seconds" of the sweep), counted as
// candidates like the forward ones. The particles from s on whose backward
// stencil reaches below s: a strip about a cutoff wide.
long PairSweep::straddle_cost(const CellGrid &grid, int s) const
{
  long extra = 0;
  for (int k = s; k < grid.size(); ++k) {
    int b[CellGrid::kMaxRanges], e[CellGrid::kMaxRanges];
    const int nr = grid.backward_ranges(k, b, e);
    bool reaches = false;
    for (int r = 0; r < nr; ++r)
      if (e[r] > b[r] && b[r] < s) {
        extra += std::min(e[r], s) - b[r];
        reaches = true;
      }
    if (!reaches) break; // the stencils of later cells start later still
  }
  return extra;
}

// Splits [k0, k1) into nb contiguous ranges of about equal work (cost_:
// the forward candidates and per-particle work, plus each range's
// straddle_cost at its start, re-estimated twice as the boundaries move);
// appends the boundaries after k0 and k1 to begin (which holds k0).
void PairSweep::split_balanced(const CellGrid &grid, int k0, int k1, int nb, std::vector<int> &begin) const
{
  const std::vector<long> &cost = cost_;
  std::vector<int> at(nb + 1, k0);
  at[nb] = k1;
  std::vector<long> extra(nb, 0);
  for (int pass = 0; pass < 3; ++pass) {
    long total = cost[k1] - cost[k0];
    for (int q = 0; q < nb; ++q) total += extra[q];
    long before = 0;     // the extra work of the ranges before q
    double share = 0.0;  // the fraction of the work before q
    for (int q = 1; q < nb; ++q) {
      before += extra[q - 1];
      share += 1.0 / nb;
      const long target = cost[k0] + static_cast<long>(double(total) * share) - before;
      const int b = static_cast<int>(std::lower_bound(cost.begin() + k0, cost.begin() + k1, target) - cost.begin());
      at[q] = std::min(k1, std::max(b, at[q - 1]));
    }
    if (pass == 2) break;
    for (int q = 0; q < nb; ++q) extra[q] = at[q] > 0 && at[q] < at[q + 1] ? straddle_cost(grid, at[q]) : 0;
  }
  begin.insert(begin.end(), at.begin() + 1, at.end());
}

void PairSweep::plan(const CellGrid &grid, int s0, int s1, int nthreads)
{
  const int ntot = grid.size();
  const bool parallel = ntot > kParallelThreshold && nthreads > 1;
  auto thread_blocks = [&](int count) {
    return parallel ? std::max(1, std::min(kBlocksPerThread * nthreads, count / kMinBlock)) : 1;
  };
  std::vector<long> &cost = cost_;
  cost.resize(ntot + 1);
  cost[0] = 0;
  int most = 0;
  for (int k = 0; k < ntot; ++k) {
    int b[CellGrid::kMaxRanges], e[CellGrid::kMaxRanges];
    const int nr = grid.forward_ranges(k, b, e);
    int cand = 0, back = 0;
    for (int r = 0; r < nr; ++r) cand += std::max(0, e[r] - b[r]);
    const int nrb = grid.backward_ranges(k, b, e);
    for (int r = 0; r < nrb; ++r) back += std::max(0, e[r] - b[r]);
    most = std::max(most, std::max(cand, back));
    cost[k + 1] = cost[k] + cand + 8; // + per-particle work
  }
  max_candidates_ = most;
  blocks_.assign(1, s0);
  split_balanced(grid, s0, s1, thread_blocks(s1 - s0), blocks_);
  scratch_.resize(nthreads);
}

std::size_t PairSweep::memory_bytes() const
{
  std::size_t b = 0;
  auto add = [&](const auto &v) { b += v.capacity() * sizeof(v[0]); };
  add(blocks_);
  add(cost_);
  add(acc_);
  for (const SweepScratch &s : scratch_) {
    add(s.j);
    for (const auto *a : {&s.q2, &s.w, &s.q1, &s.b, &s.xi, &s.i0e, &s.cand, &s.u}) add(*a);
  }
  return b;
}

} // namespace csph
