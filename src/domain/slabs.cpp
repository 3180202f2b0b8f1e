#include "domain/slabs.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "physics/sph_model.hpp"

namespace csph {

namespace {
// The first part q whose boundary row row[q + 1] lies beyond r (row: the
// rows of the parts' boundaries, -inf .. +inf).
int first_part_above(const std::vector<double> &row, double r)
{
  return int(std::upper_bound(row.begin() + 1, row.end() - 1, r) - row.begin()) - 1;
}
} // namespace

void Slabs::set_frame(const CellGrid::Frame &frame, const int *axes)
{
  frame_ = frame;
  for (int d = 0; d < 3; ++d) axes_[d] = axes[d];
  rows_ = CellGrid::rows(layout_.dim, bc_.reach, axes_, frame_);
}

void Slabs::point_bounds(const double *u, int n, double *lo, double *hi) const
{
  const int dim = layout_.dim, nf = layout_.nfields;
  for (int d = 0; d < dim; ++d) {
    lo[d] = std::numeric_limits<double>::infinity();
    hi[d] = -std::numeric_limits<double>::infinity();
  }
  for (int i = 0; i < n; ++i) {
    double x[3];
    bc_.position_of(u + std::size_t(nf) * i + layout_.pos, x);
    for (int d = 0; d < dim; ++d) {
      lo[d] = std::min(lo[d], x[d]);
      hi[d] = std::max(hi[d], x[d]);
    }
    bc_.for_each_image(x[dim - 1], [&](int, double, double z) {
      lo[dim - 1] = std::min(lo[dim - 1], z);
      hi[dim - 1] = std::max(hi[dim - 1], z);
    });
  }
}

std::vector<double> Slabs::bound_rows(const std::vector<double> &bounds) const
{
  std::vector<double> row(bounds.size());
  for (std::size_t q = 0; q < bounds.size(); ++q) row[q] = rows_(bounds[q]);
  return row;
}

void Slabs::halo_parts(const double *u, int n, const std::vector<double> &bounds, int extra, std::vector<int> &offset,
                       std::vector<int> &parts) const
{
  const int nparts = int(bounds.size()) - 1;
  const std::vector<double> row = bound_rows(bounds);
  const double margin = rows_.sub + extra; // points closer than the cutoff are at most sub rows apart
  offset.assign(n + 1, 0);
  parts.clear();
  int last_i = -1;
  for_each_row(u, n, [&](int i, double r) {
    if (i != last_i) {
      for (int k = last_i + 1; k <= i; ++k) offset[k] = int(parts.size());
      last_i = i;
    }
    // Parts q with row[q] - margin <= r < row[q + 1] + margin: a range.
    int q = first_part_above(row, r - margin);
    for (; q < nparts && row[q] - margin <= r; ++q) {
      bool seen = false;
      for (int t = offset[i]; t < int(parts.size()); ++t) seen |= parts[t] == q;
      if (!seen) parts.push_back(q);
    }
    std::sort(parts.begin() + offset[i], parts.end());
  });
  for (int k = last_i + 1; k <= n; ++k) offset[k] = int(parts.size());
}

void Slabs::share_parts(const double *u, int n, const std::vector<double> &bounds, std::vector<int> &part,
                        std::vector<double> *own_row) const
{
  if (own_row) own_row->resize(n);
  const int nf = layout_.nfields, slow = slow_axis();
  const std::vector<double> row = bound_rows(bounds);
  part.resize(n);
  for (int i = 0; i < n; ++i) {
    double x[3];
    bc_.position_of(u + std::size_t(nf) * i + layout_.pos, x);
    const double r = rows_(x[slow]);
    part[i] = first_part_above(row, r);
    if (own_row) (*own_row)[i] = r;
  }
}

std::vector<double> slab_bounds(const CellGrid::Rows &rows, const std::vector<double> &weight, double per_bin,
                                const std::vector<double> &fractions)
{
  const int parts = int(fractions.size());
  std::vector<double> bounds(parts + 1, std::numeric_limits<double>::infinity());
  bounds[0] = -bounds[0];
  double total = 0.0;
  for (double w : weight) total += w;
  std::size_t b = 0;
  double below = 0.0, target = 0.0; // the weight of the bins before b
  for (int q = 1; q < parts; ++q) {
    target += fractions[q - 1] * total;
    while (b < weight.size() && below + weight[b] <= target) below += weight[b++];
    // Bin b straddles the target: the boundary at its start or its end, whichever is nearer.
    std::size_t at = b;
    if (b < weight.size() && target - below > below + weight[b] - target) at = b + 1;
    // The middle of the row: rows(bound) is that row whatever the rounding.
    bounds[q] = std::max(bounds[q - 1], rows.lo + (double(at) * per_bin + 0.5) / rows.inv);
  }
  return bounds;
}

void add_row_costs(const SphModel &model, const CellGrid::Rows &rows, double row0, double rows_per_bin,
                   std::vector<double> &cost)
{
  if (cost.empty()) return;
  const Particles &P = model.particles();
  const PairSweep &plan = model.sweep_plan();
  const int slow = model.cell_axes()[model.layout().dim - 1];
  const double last = double(cost.size() - 1);
  for (int k = plan.begin(); k < plan.end(); ++k) {
    if (P.ghost[k]) continue;
    const double r = std::min(last, std::max(0.0, std::floor((rows(P.x[slow][k]) - row0) / rows_per_bin)));
    cost[std::size_t(r)] += plan.cost(k);
  }
}

} // namespace csph
