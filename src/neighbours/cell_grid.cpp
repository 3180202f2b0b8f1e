#include "neighbours/cell_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <utility>

namespace csph {

namespace {
constexpr int kBitsPerDim = 21;                                         // sparse keys: 3 x 21 bits
constexpr std::int64_t kMaxCells = (std::int64_t(1) << kBitsPerDim) - 4; // cells per axis, padding included
// A dense grid is used while it has at most this many cells per point (+ a
// constant): its memory then stays a few bytes per particle.
constexpr std::int64_t kDenseCellsPerPoint = 2;
constexpr std::int64_t kDenseCellsConstant = 4096;
} // namespace

int CellGrid::cells_per_cutoff(int dim, const double *lo, const double *hi, double cutoff, int sub)
{
  // A box too wide for the keys of cutoff / sub cells (over 1e6 cutoffs)
  // takes cells of a whole cutoff (up to 2e6 cutoffs).
  for (int d = 0; d < dim; ++d)
    if ((hi[d] - lo[d]) / cutoff * sub >= double(kMaxCells - 1 - 2 * sub)) sub = 1;
  return sub;
}

CellGrid::Rows CellGrid::rows(int dim, double cutoff, const int *axes, const Frame &frame, int sub)
{
  double lo[3], hi[3];
  for (int d = 0; d < dim; ++d) {
    lo[d] = frame.lo[axes ? axes[d] : d];
    hi[d] = frame.hi[axes ? axes[d] : d];
  }
  Rows r;
  r.sub = cells_per_cutoff(dim, lo, hi, cutoff, sub);
  r.lo = lo[dim - 1];
  r.inv = 1.0 / cell_side(cutoff, r.sub);
  return r;
}

void CellGrid::bin(int dim, int n, const double *const *xin, double cutoff, int sub, const int *axes, const Frame *frame)
{
  if (dim < 1 || dim > 3) throw std::invalid_argument("CellGrid: dim must be 1, 2 or 3");
  if (sub < 1 || sub > kMaxSub) throw std::invalid_argument("CellGrid: sub must be 1 or 2");
  dim_ = dim;
  n_ = n;
  // Cell axis d is coordinate axes[d] (the stencil is symmetric: only the
  // order of the cells changes).
  const double *x[3] = {nullptr, nullptr, nullptr};
  for (int d = 0; d < dim; ++d) {
    const int a = axes ? axes[d] : d;
    if (a < 0 || a >= dim) throw std::invalid_argument("CellGrid: bad axis order");
    x[d] = xin[a];
  }

  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  for (int d = 0; d < dim && frame; ++d) {
    lo[d] = frame->lo[axes ? axes[d] : d];
    hi[d] = frame->hi[axes ? axes[d] : d];
  }
  for (int d = 0; d < dim && !frame; ++d) {
    double l = n ? x[d][0] : 0.0, h = l;
    const double *xd = x[d];
#pragma omp parallel for reduction(min : l) reduction(max : h) schedule(static) if (n > kParallelThresholdLinear)
    for (int i = 0; i < n; ++i) {
      l = std::min(l, xd[i]);
      h = std::max(h, xd[i]);
    }
    lo[d] = l;
    hi[d] = h;
  }
  sub = cells_per_cutoff(dim, lo, hi, cutoff, sub);
  sub_ = sub;
  const int m = sub;
  nrows_ = dim == 1 ? 0 : (dim == 2 ? m : 2 * m * (m + 1));
  stride_ = 1 + 2 * nrows_;
  const double inv = 1.0 / cell_side(cutoff, m);
  std::int64_t nc[3] = {1, 1, 1}, first[3] = {0, 0, 0};
  for (int d = 0; d < dim; ++d) {
    // (min/max skip NaNs: the coordinates themselves are checked below.)
    if (!std::isfinite(lo[d]) || !std::isfinite(hi[d]) || !((hi[d] - lo[d]) * inv < double(kMaxCells - 1 - 2 * m)))
      throw std::runtime_error("neighbour search: particle positions are not finite or span more than 2e6 kernel cutoffs");
    nc[d] = static_cast<std::int64_t>((hi[d] - lo[d]) * inv) + 1 + 2 * m; // cells m .. nc-1-m used, m of padding each side
  }
  // Cell coordinates of the frame; the grid spans the occupied ones.
  std::vector<std::int64_t> &cell = cell_xyz_;
  cell.resize(std::size_t(dim) * n);
  bool finite = true;
#pragma omp parallel for schedule(static) reduction(&& : finite) if (n > kParallelThresholdLinear)
  for (int i = 0; i < n; ++i) {
    for (int d = 0; d < dim; ++d) {
      const double s = (x[d][i] - lo[d]) * inv;
      if (!(s >= 0.0 && s < double(nc[d] - 2 * m))) { // NaN fails
        finite = false;
        continue;
      }
      cell[std::size_t(dim) * i + d] = static_cast<std::int64_t>(s);
    }
  }
  if (!finite)
    throw std::runtime_error("neighbour search: particle positions are not finite or span more than 2e6 kernel cutoffs");
  if (frame) { // a part of the frame's points: the cells they occupy, plus padding
    for (int d = 0; d < dim; ++d) {
      std::int64_t cmin = n ? cell[d] : 0, cmax = cmin;
      for (int i = 1; i < n; ++i) {
        cmin = std::min(cmin, cell[std::size_t(dim) * i + d]);
        cmax = std::max(cmax, cell[std::size_t(dim) * i + d]);
      }
      first[d] = cmin;
      nc[d] = cmax - cmin + 1 + 2 * m;
    }
  }
  double total_d = 1.0;
  for (int d = 0; d < dim; ++d) total_d *= double(nc[d]);
  dense_ = total_d <= double(kDenseCellsPerPoint) * n + double(kDenseCellsConstant);
  const std::int64_t str[3] = {1, nc[0], nc[0] * nc[1]};
  key_.resize(n);
#pragma omp parallel for schedule(static) if (n > kParallelThresholdLinear)
  for (int i = 0; i < n; ++i) {
    std::int64_t key = 0;
    for (int d = 0; d < dim; ++d) {
      const std::int64_t c = m + cell[std::size_t(dim) * i + d] - first[d];
      key += dense_ ? c * str[d] : (c << (kBitsPerDim * d));
    }
    key_[i] = key;
  }

  sort_by_cell(total_d);
  index_stencils(str);
}

// Sorts the points by cell key, ties by input index (a counting sort on a
// dense grid).
void CellGrid::sort_by_cell(double total_d)
{
  const int n = n_;
  order_.resize(n);
  if (dense_) {
    ncells_ = static_cast<long>(total_d);
    cell_start_.assign(ncells_ + 1, 0);
    for (int i = 0; i < n; ++i) ++cell_start_[key_[i] + 1];
    for (long c = 0; c < ncells_; ++c) cell_start_[c + 1] += cell_start_[c];
    for (int i = 0; i < n; ++i) order_[cell_start_[key_[i]]++] = i; // stable: i ascending
    // cell_start_[c] is now the end of cell c: shift back by one.
    for (long c = ncells_; c > 0; --c) cell_start_[c] = cell_start_[c - 1];
    cell_start_[0] = 0;
  } else {
    std::iota(order_.begin(), order_.end(), 0);
    std::sort(order_.begin(), order_.end(),
              [&](int a, int b) { return key_[a] < key_[b] || (key_[a] == key_[b] && a < b); });
  }
}

// The occupied cells and, per occupied cell, the index ranges of its
// forward and backward half stencils.
void CellGrid::index_stencils(const std::int64_t *str)
{
  const int n = n_, dim = dim_, m = sub_;
  // Occupied cells.
  cell_of_.resize(n);
  occ_key_.clear();
  occ_begin_.clear();
  for (int k = 0; k < n; ++k) {
    const std::int64_t key = key_[order_[k]];
    if (occ_key_.empty() || occ_key_.back() != key) {
      occ_key_.push_back(key);
      occ_begin_.push_back(k);
    }
    cell_of_[k] = static_cast<int>(occ_key_.size()) - 1;
  }
  occ_begin_.push_back(n);
  const int nocc = static_cast<int>(occ_key_.size());
  if (!dense_) ncells_ = nocc;

  // First sorted index with a cell key >= K (K in the key space of this grid).
  auto start = [&](std::int64_t K) -> int {
    if (dense_) return cell_start_[K];
    return occ_begin_[std::lower_bound(occ_key_.begin(), occ_key_.end(), K) - occ_key_.begin()];
  };
  // Row offsets of the half stencil, in increasing order of key: 2D rows
  // dz = 1..m; 3D rows (dy = 1..m, dz = 0), then (dy = -m..m, dz = 1..m).
  const std::int64_t s1 = dense_ ? str[1] : (std::int64_t(1) << kBitsPerDim);
  const std::int64_t s2 = dense_ ? str[2] : (std::int64_t(1) << (2 * kBitsPerDim));
  std::int64_t fwd_off[2 * kMaxSub * (kMaxSub + 1)], bwd_off[2 * kMaxSub * (kMaxSub + 1)];
  {
    int r = 0;
    if (dim == 2)
      for (int dz = 1; dz <= m; ++dz) fwd_off[r++] = dz * s1;
    if (dim == 3) {
      for (int dy = 1; dy <= m; ++dy) fwd_off[r++] = dy * s1;
      for (int dz = 1; dz <= m; ++dz)
        for (int dy = -m; dy <= m; ++dy) fwd_off[r++] = dz * s2 + dy * s1;
    }
    for (int q = 0; q < r; ++q) bwd_off[r - 1 - q] = -fwd_off[q];
  }
  fwd_.resize(std::size_t(stride_) * nocc);
  bwd_.resize(std::size_t(stride_) * nocc);
#pragma omp parallel for schedule(static) if (nocc > kParallelThresholdLinear)
  for (int c = 0; c < nocc; ++c) {
    const std::int64_t K = occ_key_[c];
    int *f = &fwd_[std::size_t(stride_) * c];
    int *b = &bwd_[std::size_t(stride_) * c];
    f[0] = start(K + m + 1); // end of the m-th next cell in the row
    b[0] = start(K - m);     // start of the m-th previous cell in the row
    for (int r = 0; r < nrows_; ++r) {
      f[1 + 2 * r] = start(K + fwd_off[r] - m);
      f[2 + 2 * r] = start(K + fwd_off[r] + m + 1);
      b[1 + 2 * r] = start(K + bwd_off[r] - m);
      b[2 + 2 * r] = start(K + bwd_off[r] + m + 1);
    }
  }
}

std::size_t CellGrid::memory_bytes() const
{
  return sizeof(int) * (order_.capacity() + cell_of_.capacity() + fwd_.capacity() + bwd_.capacity() +
                        cell_start_.capacity() + occ_begin_.capacity()) +
         sizeof(std::int64_t) * (key_.capacity() + cell_xyz_.capacity() + occ_key_.capacity());
}

void NeighbourSearch::build(int dim, int n_owned, int n_total, const double *x, double cutoff, PairList &pairs)
{
  std::vector<double> soa(std::size_t(dim) * n_total);
  const double *xs[3] = {nullptr, nullptr, nullptr};
  for (int d = 0; d < dim; ++d) {
    for (int i = 0; i < n_total; ++i) soa[std::size_t(d) * n_total + i] = x[dim * i + d];
    xs[d] = soa.data() + std::size_t(d) * n_total;
  }
  grid_.bin(dim, n_total, xs, cutoff);
  const std::vector<int> &order = grid_.order();
  const double rc2 = cutoff * cutoff;

  // All pairs closer than the cutoff with an owned member, as (lower input
  // index, higher), then sorted: the list does not depend on the grid.
  std::vector<std::pair<int, int>> found;
  std::vector<double> xk(dim);
  for (int k = 0; k < n_total; ++k) {
    int b[CellGrid::kMaxRanges], e[CellGrid::kMaxRanges];
    const int nr = grid_.forward_ranges(k, b, e);
    const int a = order[k];
    for (int r = 0; r < nr; ++r)
      for (int s = b[r]; s < e[r]; ++s) {
        const int j = order[s];
        double r2 = 0.0;
        for (int d = 0; d < dim; ++d) {
          const double dx = x[dim * a + d] - x[dim * j + d];
          r2 += dx * dx;
        }
        if (!(r2 < rc2)) continue;
        const int lo = std::min(a, j), hi = std::max(a, j);
        if (lo < n_owned) found.emplace_back(lo, hi);
      }
  }
  std::sort(found.begin(), found.end());

  const int np = static_cast<int>(found.size());
  pairs.n_owned = n_owned;
  pairs.first_begin.assign(n_owned + 1, 0);
  pairs.partner.resize(np);
  pairs.first_of.resize(np);
  for (int k = 0; k < np; ++k) {
    pairs.first_of[k] = found[k].first;
    pairs.partner[k] = found[k].second;
    ++pairs.first_begin[found[k].first + 1];
  }
  for (int i = 0; i < n_owned; ++i) pairs.first_begin[i + 1] += pairs.first_begin[i];

  // Transposed index (counting sort by the second partner; stable, so pairs
  // appear in increasing pair index for each particle).
  pairs.second_begin.assign(n_owned + 1, 0);
  for (int k = 0; k < np; ++k) {
    const int j = pairs.partner[k];
    if (j < n_owned) ++pairs.second_begin[j + 1];
  }
  for (int i = 0; i < n_owned; ++i) pairs.second_begin[i + 1] += pairs.second_begin[i];
  pairs.second_pair.resize(pairs.second_begin[n_owned]);
  std::vector<int> fill(pairs.second_begin.begin(), pairs.second_begin.end() - 1);
  for (int k = 0; k < np; ++k) {
    const int j = pairs.partner[k];
    if (j < n_owned) pairs.second_pair[fill[j]++] = k;
  }
}

} // namespace csph
