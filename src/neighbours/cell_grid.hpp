// Neighbour search on a cell grid of cell size = the kernel cutoff radius.
//
// CellGrid bins points into cells in O(N) (a counting sort into a dense grid;
// when the bounding box is so large that a dense grid would cost more memory
// than the particles -- a debris particle far away -- a sorted list of the
// occupied cells instead, same order). Points are sorted by cell (row-major,
// axis 0 fastest) and, within a cell, by input index: a function of the
// positions only, whatever the history, the thread count or the path taken.
//
// Cells are 1/m of the cutoff (m = 2 by default: the stencil of
// (2m+1)^dim cells then covers 2.0 times the area of the cutoff circle's
// half in 2D instead of 2.9 with m = 1, so fewer distance tests). In the
// sorted order the cells of one row of the stencil are contiguous, so the
// candidates of point k with a larger sorted index (its "forward" half
// stencil) are a few contiguous index ranges: the rest of its own cell and
// the next m cells of the row, then whole rows above it (1D: one range, 2D:
// 1 + m, 3D: 1 + 2m(m+1)). The "backward" ranges are their mirror image.
// PairSweep (pair_sweep.hpp) walks the forward ranges to find every pair once.
//
// NeighbourSearch::build keeps the original interface (an explicit half pair
// list in compressed-row form, pairs under their lower input index with the
// partners in increasing order); the scene set-up uses it for its overlap check.
#pragma once
#include <cmath>
#include <cstdint>
#include <vector>

namespace csph {

// Loops over fewer items than this run on one thread: a parallel region costs
// more than it saves, and on a loaded machine a descheduled thread stalls
// every barrier.
constexpr long kParallelThreshold = 4096;
// The same for loops doing a few nanoseconds of work per item (copies,
// binning, the equation of state): serial below this, so that a right-hand
// side has one parallel region (the pair sweep) up to ~1e5 particles.
constexpr long kParallelThresholdLinear = 1L << 17;

class CellGrid {
public:
  static constexpr int kMaxSub = 2;
  static constexpr int kMaxRanges = 1 + 2 * kMaxSub * (kMaxSub + 1); // 3D: own row + 2m(m+1) rows

  // Bins n points with coordinates x[d][i] (d < dim) into cells of side
  // >= cutoff / sub (a hair larger, so that two points closer than the
  // cutoff are never more than sub cells apart whatever the rounding);
  // sub = 1 or 2 (1 when the box is wider than 1e6 cutoffs). Throws on
  // non-finite coordinates or a box wider than ~2e6 cutoffs.
  // axes (optional): the order of the axes in the cell order, fastest
  // first (default 0, 1, 2).
  // frame (optional): the box [lo, hi] (per coordinate axis) of a larger
  // set of points of which these are a part -- a rank's particles and
  // halo of the whole -- so that the cells, the cell size and hence the
  // sorted order of these points are those they have when the whole set
  // is binned (the grid itself spans only the cells these occupy).
  struct Frame {
    double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  };
  void bin(int dim, int n, const double *const *x, double cutoff, int sub = 2, const int *axes = nullptr,
           const Frame *frame = nullptr);
  // Cells a hair larger than cutoff / sub: two points closer than the
  // cutoff are never sub + 1 cells apart through the rounding of (x - lo) / side.
  static double cell_side(double cutoff, int sub) { return cutoff / sub * (1.0 + 1e-9); }
  // sub, or 1 when the box [lo, hi] (cell axes) is too wide for sub cells per cutoff.
  static int cells_per_cutoff(int dim, const double *lo, const double *hi, double cutoff, int sub);
  // The rows of the slowest cell axis that bin() makes of a frame: the
  // points of row(x) < row(y) come before those of row(y) in the sorted
  // order, and points closer than the cutoff are at most `sub` rows apart.
  struct Rows {
    double lo = 0.0, inv = 1.0;
    int sub = 2;
    double operator()(double x) const { return std::floor((x - lo) * inv); } // -inf, +inf pass through
  };
  static Rows rows(int dim, double cutoff, const int *axes, const Frame &frame, int sub = 2);

  int size() const { return n_; }
  int dim() const { return dim_; }
  int sub() const { return sub_; } // cells per cutoff of the last bin()
  // order()[k]: input index of the k-th point in sorted (cell) order.
  const std::vector<int> &order() const { return order_; }
  bool dense() const { return dense_; }
  long cells() const { return ncells_; } // dense: grid cells; sparse: occupied cells

  // Candidate partners j > k (sorted indices) of sorted point k: returns the
  // number of ranges [b[r], e[r]), in increasing order of index, disjoint.
  int forward_ranges(int k, int *b, int *e) const
  {
    const int *c = &fwd_[std::size_t(stride_) * cell_of_[k]];
    b[0] = k + 1;
    e[0] = c[0];
    for (int r = 0; r < nrows_; ++r) {
      b[r + 1] = c[1 + 2 * r];
      e[r + 1] = c[2 + 2 * r];
    }
    return nrows_ + 1;
  }
  // Candidate partners j < k: the mirror image of forward_ranges, also in
  // increasing order of index.
  int backward_ranges(int k, int *b, int *e) const
  {
    const int *c = &bwd_[std::size_t(stride_) * cell_of_[k]];
    for (int r = 0; r < nrows_; ++r) {
      b[r] = c[1 + 2 * r];
      e[r] = c[2 + 2 * r];
    }
    b[nrows_] = c[0];
    e[nrows_] = k;
    return nrows_ + 1;
  }
  std::size_t memory_bytes() const;

private:
  void sort_by_cell(double total_cells);
  void index_stencils(const std::int64_t *strides);

  int dim_ = 0, n_ = 0;
  int sub_ = 2;    // cells per cutoff
  int nrows_ = 0;  // rows of the half stencil besides the own row: 0, m, 2m(m+1) in 1D, 2D, 3D
  int stride_ = 1; // ints per occupied cell in fwd_ / bwd_: 1 + 2 nrows
  bool dense_ = true;
  long ncells_ = 0;
  std::vector<int> order_;   // sorted k -> input index
  std::vector<int> cell_of_; // sorted k -> occupied cell number
  std::vector<int> fwd_;     // per occupied cell: own-row end, then [b, e) per row
  std::vector<int> bwd_;     // per occupied cell: own-row begin, then [b, e) per row
  // Scratch.
  std::vector<std::int64_t> cell_xyz_; // per input point: its cell coordinates in the frame
  std::vector<std::int64_t> key_;      // per input point: dense cell index, or packed cell coordinates
  std::vector<int> cell_start_;     // dense: first sorted index of every grid cell (ncells + 1)
  std::vector<std::int64_t> occ_key_; // key of every occupied cell
  std::vector<int> occ_begin_;      // first sorted index of every occupied cell (+ end)
};

struct PairList {
  int n_owned = 0;
  std::vector<int> first_begin;  // size n_owned + 1: pairs with first = i are [first_begin[i], first_begin[i+1])
  std::vector<int> partner;      // the second particle of each pair
  std::vector<int> first_of;     // the first particle of each pair
  std::vector<int> second_begin; // size n_owned + 1: into second_pair
  std::vector<int> second_pair;  // pair indices where the owned particle is the second partner
  long npairs() const { return static_cast<long>(partner.size()); }
};

class NeighbourSearch {
public:
  // x: n_total points, coordinates interleaved (x[dim*i + d]); cutoff > 0.
  // Builds the pair list of all pairs (i < j, i owned) with |x_i - x_j| < cutoff,
  // partners of each i in increasing order.
  void build(int dim, int n_owned, int n_total, const double *x, double cutoff, PairList &pairs);

private:
  CellGrid grid_;
};

} // namespace csph
