// The geometry of a decomposition into slabs: which rank a particle belongs
// to, which ranks need it (its slab's, and those within a cutoff of it or
// of one of its images), and where the slab boundaries go.
//
// The slabs are whole rows of the cell grid's slowest axis (CellGrid::Rows
// of a frame: the box of every particle and image of the whole state), so
// that a slab is a contiguous range of the whole's sorted order and the
// model's sums over a slab run in the one-rank order (bitwise the one-rank
// rates, physics/sph_model.hpp, Domain). Nothing here knows PETSc or MPI:
// integrate/distribution.cpp combines these answers over the ranks.
#pragma once
#include <vector>

#include "neighbours/cell_grid.hpp"
#include "physics/images.hpp"
#include "physics/layout.hpp"

namespace csph {

class SphModel;

class Slabs {
public:
  Slabs() = default;
  Slabs(const StateLayout &layout, const Boundaries &bc) : layout_(layout), bc_(bc) {}

  // The frame and the cell axes (fastest first) the rows are taken from.
  void set_frame(const CellGrid::Frame &frame, const int *axes);
  const CellGrid::Frame &frame() const { return frame_; }
  const CellGrid::Rows &rows() const { return rows_; }
  int slow_axis() const { return axes_[layout_.dim - 1]; }

  // The box (per coordinate axis) of the particles u[0..n) and their images.
  void point_bounds(const double *u, int n, double *lo, double *hi) const;
  // The rows of particle i of u[0..n) and of its images: emit(i, row), a
  // particle's rows in increasing order.
  template <class F> void for_each_row(const double *u, int n, F emit) const;
  // For parts whose shares are [bounds[q], bounds[q + 1]) (q < parts,
  // bounds increasing from -inf to +inf): the parts that need particle i of
  // u[0..n) -- its share's, and those within `extra` rows more than a cutoff
  // of it or of one of its images -- as parts[offset[i] .. offset[i + 1]),
  // increasing. extra >= 0 rows of skin keep the lists valid while the
  // particles move less than that.
  void halo_parts(const double *u, int n, const std::vector<double> &bounds, int extra, std::vector<int> &offset,
                  std::vector<int> &parts) const;
  // The part whose share holds particle i of u: part[i]; row (optional):
  // the particle's own row.
  void share_parts(const double *u, int n, const std::vector<double> &bounds, std::vector<int> &part,
                   std::vector<double> *row = nullptr) const;

private:
  std::vector<double> bound_rows(const std::vector<double> &bounds) const; // the row of each boundary

  StateLayout layout_;
  Boundaries bc_;
  CellGrid::Frame frame_;
  CellGrid::Rows rows_;
  int axes_[3] = {0, 1, 2};
};

// The boundaries (parts + 1 slow-axis coordinates, -inf .. +inf) of slabs
// of whole rows holding the given fractions of the weight, where
// weight[b] is that of rows [b * rows_per_bin, (b + 1) * rows_per_bin) of
// `rows` (e.g. add_row_costs): each boundary at the row edge nearest its
// target.
std::vector<double> slab_bounds(const CellGrid::Rows &rows, const std::vector<double> &weight, double rows_per_bin,
                                const std::vector<double> &fractions);

// The estimated sweep work of the share's particles of the model's last
// evaluation added to cost[(row(x) - row0) / rows_per_bin] (rows outside
// [row0, row0 + cost.size()) to the nearest end): for placing the shares'
// boundaries.
void add_row_costs(const SphModel &model, const CellGrid::Rows &rows, double row0, double rows_per_bin,
                   std::vector<double> &cost);

template <class F> void Slabs::for_each_row(const double *u, int n, F emit) const
{
  const int dim = layout_.dim, nf = layout_.nfields, slow = slow_axis();
  for (int i = 0; i < n; ++i) {
    double x[3];
    bc_.position_of(u + std::size_t(nf) * i + layout_.pos, x);
    const double own = rows_(x[slow]);
    if (slow != dim - 1 || !bc_.has_images()) { // images share the row
      emit(i, own);
      continue;
    }
    double r[4] = {own};
    int nr = 1;
    bc_.for_each_image(x[slow], [&](int, double, double z) { r[nr++] = rows_(z); });
    for (int a = 1; a < nr; ++a) // insertion sort of at most 3 images
      for (int b = a; b > 0 && r[b] < r[b - 1]; --b) std::swap(r[b], r[b - 1]);
    for (int k = 0; k < nr; ++k)
      if (k == 0 || r[k] != r[k - 1]) emit(i, r[k]);
  }
}

} // namespace csph
