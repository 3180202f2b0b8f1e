#include "physics/sph_model.hpp"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <type_traits>

#include <emmintrin.h>
#include <omp.h>

#include "kernel/ring_bessel.hpp"
#include "physics/strength.hpp"

// How a right-hand side is evaluated (the physics is documented above
// GasBody below and in sph_model.hpp):
//
// 1. load_state / make_ghosts: positions of the owned particles (folded
//    through the axis, wrapped into the period) and of their mirror and
//    periodic images, in input order (state order, then ghosts).
// 2. sort_particles: a cell grid of cells of half the cutoff (O(N)
//    counting sort, pair_list.hpp) orders owned particles and ghosts by
//    cell; every per-particle field is gathered from the state into that
//    internal order (structure of arrays). The order is a function of the
//    state alone: a restarted run, or one on any number of threads, sees
//    the same. The integrator's state order and the constants are never
//    changed: the permutation is applied here and undone when writing f.
// 3. The pair sweep visits each pair {i, j} closer than the cutoff once,
//    under its lower internal index i (first), finding the partners j > i
//    of i in the few contiguous index ranges of its forward half stencil
//    (distances of all candidates vectorised, then the partners picked).
//    The kernel of all of i's partners is evaluated in one batch (a
//    branch-free SSE exp for the Gaussian, the ring table two lanes at a
//    time) and the symmetric parts of the interaction (viscosity,
//    velocity-gradient brackets) are computed once per pair, two pairs at
//    a time, and added to both particles' sums (a scatter). No pair list
//    is stored. Each particle's sums are accumulated in one fixed order --
//    its self term, then its pairs as second partner by increasing first
//    index, then its pairs as first in two lanes (even and odd partners)
//    added at the end -- so the result is bitwise the same whatever the
//    blocking and the number of threads: threads take contiguous blocks of
//    the internal order; a pair whose partner lies in a later block is
//    computed by both blocks, each adding only its own side (the later
//    block first, before its own pairs, in the same order and with the
//    same operations), so blocks never write each other's sums.
// 4. The sums of a particle are complete once the sweep has passed it:
//    its rates are written right away, in internal order (each block to its
//    own rows), and put in state order in one pass after the sweep.
//
// Against the original pair list (std::sort of the cells, binary searches,
// a stored kernel per pair, forces gathered per particle with every pair
// computed twice) the results differ by rounding only: the sums run in
// another order, exp differs from glibc's in the last bit for 10% of the
// arguments, and Pi/rhobar terms are regrouped.

namespace csph {

namespace {
constexpr double kPi = 3.14159265358979323846;
// Blocks of the sweep per thread (dynamic scheduling: a thread that is
// descheduled on a loaded machine leaves its blocks to the others).
constexpr int kBlocksPerThread = 2;
constexpr int kMinBlock = 1024; // particles per block at least
// From this many particles on, the cell order follows the state's axis
// order (cell_axes): beyond the caches, gathering the state and writing
// the rates in an unrelated order costs a cache miss per particle.
constexpr int kStateOrderAxes = 1 << 16;

// Kernel normalisation. The 3D Gaussian exp(-|x|^2/h^2)/(pi^{3/2} h^3) has
// unit integral; a torus of mass m_j spread evenly over its ring gives
// rho_i = sum_j m_j W_c (eq. 12) with this same constant. For infinitely long
// shells (cyl1d) the z integral adds sqrt(pi) h: 1/(pi h^2) per unit length.
double kernel_normalisation(Geometry g, double h)
{
  switch (g) {
  case Geometry::rz:
  case Geometry::cart3d: return 1.0 / (std::pow(kPi, 1.5) * h * h * h);
  case Geometry::cyl1d:
  case Geometry::planar2d: return 1.0 / (kPi * h * h);
  }
  return 0.0;
}

// exp(x) of the Gaussian, two at a time: Cody-Waite reduction x = n ln2 + r,
// |r| <= ln2/2, the Taylor series of e^r to degree 13 (the terms of degree
// >= 4, below 6e-4, by Estrin's scheme for a short dependency chain; the
// last four by Horner's, so the rounding stays that of Horner's rule),
// scaled by 2^n. Within 1 ulp of the correctly rounded value (glibc's exp is
// within 0.5; 10% of the results differ from it in the last bit); 0 below
// x = -708 (where e^x is subnormal). Plain IEEE operations without
// branches: the scalar use (lane 0) gives the same bits as the batched one.
inline __m128d exp2_kernel(__m128d x)
{
  const __m128d lo = _mm_set1_pd(-708.0);
  const __m128d xc = _mm_max_pd(x, lo);
  const __m128d shift = _mm_set1_pd(6755399441055744.0); // 1.5 * 2^52: rounds to an integer
  const __m128d t = _mm_add_pd(_mm_mul_pd(xc, _mm_set1_pd(1.4426950408889634)), shift);
  const __m128d n = _mm_sub_pd(t, shift);
  const __m128d r = _mm_sub_pd(_mm_sub_pd(xc, _mm_mul_pd(n, _mm_set1_pd(6.93147180369123816490e-01))),
                               _mm_mul_pd(n, _mm_set1_pd(1.90821492927058770002e-10))); // fdlibm ln2 hi, lo
  static constexpr double c[14] = {1.0,
                                   1.0,
                                   0.5,
                                   1.0 / 6.0,
                                   1.0 / 24.0,
                                   1.0 / 120.0,
                                   1.0 / 720.0,
                                   1.0 / 5040.0,
                                   1.0 / 40320.0,
                                   1.0 / 362880.0,
                                   1.0 / 3628800.0,
                                   1.0 / 39916800.0,
                                   1.0 / 479001600.0,
                                   1.0 / 6227020800.0};
  auto C = [](int k) { return _mm_set1_pd(c[k]); };
  auto lin = [&](int k) { return _mm_add_pd(C(k), _mm_mul_pd(C(k + 1), r)); }; // c_k + c_{k+1} r
  const __m128d r2 = _mm_mul_pd(r, r), r4 = _mm_mul_pd(r2, r2);
  const __m128d q0 = _mm_add_pd(lin(4), _mm_mul_pd(lin(6), r2));
  const __m128d q1 = _mm_add_pd(lin(8), _mm_mul_pd(lin(10), r2));
  const __m128d w = _mm_add_pd(q0, _mm_mul_pd(_mm_add_pd(q1, _mm_mul_pd(lin(12), r4)), r4)); // sum_{k>=4} c_k r^(k-4)
  __m128d p = _mm_add_pd(C(3), _mm_mul_pd(w, r));
  for (int k = 2; k >= 0; --k) p = _mm_add_pd(C(k), _mm_mul_pd(p, r));
  // 2^n from the low bits of t (n + 1023 into the exponent field).
  const __m128i bits = _mm_slli_epi64(_mm_add_epi64(_mm_castpd_si128(t), _mm_set1_epi64x(1023)), 52);
  const __m128d y = _mm_mul_pd(p, _mm_castsi128_pd(bits));
  return _mm_and_pd(y, _mm_cmpge_pd(x, lo));
}
inline double exp_kernel(double x) { return _mm_cvtsd_f64(exp2_kernel(_mm_set1_pd(x))); }

// The ring kernel of a pair (it is symmetric in i, j):
// W_c = norm * exp(-((r_i-r_j)^2 + (z_i-z_j)^2)/h^2) * e^{-xi} I0(xi), eq. (12),
// with xi = 2 r_i r_j / h^2, and the ratios q1 = 1 - I1/I0, b = I1/(xi I0).
// Cartesian geometries: W = norm * exp(-|x_i - x_j|^2/h^2), q1 = b = 0.
// One pair (operator()) or all partners of a particle (batch): the same bits.
struct Kernel {
  double norm, inv_h2;
  const kernel::RingTable *table;
  bool exact;
  template <bool Cyl>
  inline void operator()(double q2, int i, int j, const double *r, double &W, double &q1, double &b) const
  {
    const double w = norm * exp_kernel(-q2 * inv_h2);
    if constexpr (Cyl) {
      const double xi = 2.0 * r[i] * r[j] * inv_h2;
      const kernel::RingFactors f = exact ? kernel::ring_factors_exact(xi) : (*table)(xi);
      W = w * f.i0e;
      q1 = f.q1;
      b = f.b;
    } else {
      (void)i;
      (void)j;
      (void)r;
      W = w;
      q1 = 0.0;
      b = 0.0;
    }
  }
  // Pairs (k, js[u]), u < n, with squared distances q2[u]; r = all r.
  // The same bits as operator() for each pair (xi = 2 r_k r_j / h^2 is
  // symmetric bit for bit: 2 r_k r_j = 2 (r_k r_j) exactly).
  template <bool Cyl>
  inline void batch(int n, const double *q2, int k, const double *r, const int *js, double *W, double *Q, double *B,
                    double *xi, double *i0e) const
  {
    const __m128d vnorm = _mm_set1_pd(norm), vinv = _mm_set1_pd(inv_h2);
    const __m128d sign = _mm_set1_pd(-0.0);
    int u = 0;
    for (; u + 1 < n; u += 2)
      _mm_storeu_pd(W + u, _mm_mul_pd(vnorm, exp2_kernel(_mm_mul_pd(_mm_xor_pd(_mm_loadu_pd(q2 + u), sign), vinv))));
    for (; u < n; ++u) W[u] = norm * exp_kernel(-q2[u] * inv_h2);
    if constexpr (Cyl) {
      const double rk = r[k];
      for (int v = 0; v < n; ++v) xi[v] = 2.0 * rk * r[js[v]] * inv_h2;
      if (exact) {
        for (int v = 0; v < n; ++v) {
          const kernel::RingFactors f = kernel::ring_factors_exact(xi[v]);
          i0e[v] = f.i0e;
          Q[v] = f.q1;
          B[v] = f.b;
        }
      } else {
        table->evaluate(n, xi, i0e, Q, B);
      }
      for (int v = 0; v < n; ++v) W[v] *= i0e[v];
    } else {
      (void)k;
      (void)r;
      (void)js;
      (void)xi;
      (void)i0e;
      for (int v = 0; v < n; ++v) Q[v] = B[v] = 0.0;
    }
  }
};

Kernel make_kernel(const PhysicsOptions &opt, double norm)
{
  return Kernel{norm, 1.0 / (opt.h * opt.h), is_cylindrical(opt.geometry) ? &kernel::ring_table() : nullptr,
                opt.exact_bessel};
}

} // namespace

SphModel::SphModel(const PhysicsOptions &opt, const StateLayout &layout, std::vector<Material> materials,
                   ParticleConstants constants)
    : opt_(opt), layout_(layout), materials_(std::move(materials))
{
  strength_ = layout_.strength;
  norm_ = kernel_normalisation(opt_.geometry, opt_.h);
  set_constants(std::move(constants));
}

void SphModel::set_constants(ParticleConstants c)
{
  constants_ = std::move(c);
  n_ = constants_.size();
}

// Positions in input order; a ring at r < 0 (within a step, before the fold)
// is the ring at |r| moving the other way: r, v_r and s_rz are odd under the
// reflection (applied to v_r, s_rz when the fields are sorted).
signed char SphModel::position_of(const double *ui, double *x) const
{
  const int dim = layout_.dim;
  for (int d = 0; d < dim; ++d) x[d] = ui[layout_.pos + d];
  if (opt_.periodic_z) { // wrap the axial coordinate into the period
    const double L = opt_.periodic_zmax - opt_.periodic_zmin;
    double &z = x[dim - 1];
    z = opt_.periodic_zmin + (z - opt_.periodic_zmin) - L * std::floor((z - opt_.periodic_zmin) / L);
  }
  if (is_cylindrical(opt_.geometry) && x[0] < 0.0) {
    x[0] = -x[0];
    return -1;
  }
  return 1;
}

void SphModel::load_state(const double *u)
{
  const int dim = layout_.dim, nf = layout_.nfields;
  for (int d = 0; d < dim; ++d) xin_[d].resize(n_);
  sign_in_.resize(n_);
#pragma omp parallel for schedule(static) if (n_ > kParallelThresholdLinear)
  for (int i = 0; i < n_; ++i) {
    double x[3];
    sign_in_[i] = position_of(u + std::size_t(nf) * i, x);
    for (int d = 0; d < dim; ++d) xin_[d][i] = x[d];
  }
}

void SphModel::point_bounds(const double *u, int n, double *lo, double *hi) const
{
  const int dim = layout_.dim, nf = layout_.nfields;
  for (int d = 0; d < dim; ++d) {
    lo[d] = std::numeric_limits<double>::infinity();
    hi[d] = -std::numeric_limits<double>::infinity();
  }
  for (int i = 0; i < n; ++i) {
    double x[3];
    position_of(u + std::size_t(nf) * i, x);
    for (int d = 0; d < dim; ++d) {
      lo[d] = std::min(lo[d], x[d]);
      hi[d] = std::max(hi[d], x[d]);
    }
    for_each_image(x[dim - 1], [&](int, double, double z) {
      lo[dim - 1] = std::min(lo[dim - 1], z);
      hi[dim - 1] = std::max(hi[dim - 1], z);
    });
  }
}

// Mirror and periodic images of the particles within a cutoff of a boundary
// (the axial coordinate only): positions now, the other fields when sorted.
void SphModel::make_ghosts()
{
  const int dim = layout_.dim;
  const int ax = dim - 1;
  ghost_source_.clear();
  ghost_mirror_.clear();
  ghost_shift_.clear();
  std::vector<double> zg; // the ghosts' axial coordinates
  if (opt_.mirror_z || opt_.periodic_z) {
    const std::vector<double> &z = xin_[ax];
    for (int i = 0; i < n_; ++i)
      for_each_image(z[i], [&](int mirror, double shift, double zi) {
        ghost_source_.push_back(i);
        ghost_mirror_.push_back(static_cast<signed char>(mirror));
        ghost_shift_.push_back(shift);
        zg.push_back(zi);
      });
  }
  const int ng = static_cast<int>(ghost_source_.size());
  ntot_ = n_ + ng;
  for (int d = 0; d < dim; ++d) xin_[d].resize(ntot_);
  for (int g = 0; g < ng; ++g) {
    const int s = ghost_source_[g], t = n_ + g;
    for (int d = 0; d < dim; ++d) xin_[d][t] = xin_[d][s];
    xin_[ax][t] = zg[g];
  }
}

// The order of the axes in the cell order for large particle counts: the
// state's own (fastest first), so that gathering the state in cell order
// and writing the rates back read and write memory nearly in sequence (a
// lattice scene lists its particles along one axis, then the next). From
// the steps between consecutive particles of the state: the axis with the
// largest median |step| first (the median is 0 along axes the state walks
// slowly), ties by the mean. Chosen once, from the initial state (and kept
// in checkpoints): the order of the sums depends on it. Small counts
// keep r (axis 0) fastest: their data stay in cache anyway, and blocks of
// the cell order then cut the (r, z) half-plane across the shorter extent
// of a body centred on the axis.
void SphModel::choose_cell_axes(const double *u, int n)
{
  const int dim = layout_.dim, nf = layout_.nfields;
  int axes[3] = {0, 1, 2};
  const int m = std::min(n - 1, 4096);
  if (n >= kStateOrderAxes && dim > 1 && m >= 16) {
    double median[3] = {0, 0, 0}, mean[3] = {0, 0, 0};
    std::vector<double> step(m);
    for (int d = 0; d < dim; ++d) {
      for (int i = 0; i < m; ++i) {
        step[i] = std::abs(u[std::size_t(nf) * (i + 1) + layout_.pos + d] - u[std::size_t(nf) * i + layout_.pos + d]);
        mean[d] += step[i];
      }
      std::nth_element(step.begin(), step.begin() + m / 2, step.end());
      median[d] = step[m / 2];
    }
    std::stable_sort(axes, axes + dim, [&](int a, int b) {
      return median[a] > median[b] || (median[a] == median[b] && mean[a] > mean[b]);
    });
  }
  set_cell_axes(axes);
}

void SphModel::set_cell_axes(const int *axes)
{
  const int dim = layout_.dim;
  bool seen[3] = {false, false, false};
  for (int d = 0; d < dim; ++d) {
    if (axes[d] < 0 || axes[d] >= dim || seen[axes[d]]) throw std::invalid_argument("SphModel::set_cell_axes: not a permutation of the axes");
    seen[axes[d]] = true;
  }
  for (int d = 0; d < 3; ++d) axes_[d] = d < dim ? axes[d] : d;
  axes_chosen_ = true;
  if (has_domain_) set_domain(domain_); // the rows follow the axes
}

void SphModel::set_domain(const Domain &d)
{
  domain_ = d;
  has_domain_ = true;
  rows_ = CellGrid::rows(layout_.dim, opt_.cutoff * opt_.h, axes_, domain_.frame);
}

namespace {
// The first part q whose boundary row row[q + 1] lies beyond r (row: the
// rows of the parts' boundaries, -inf .. +inf).
int first_part_above(const std::vector<double> &row, double r)
{
  return int(std::upper_bound(row.begin() + 1, row.end() - 1, r) - row.begin()) - 1;
}
} // namespace

std::vector<double> SphModel::bound_rows(const std::vector<double> &bounds) const
{
  std::vector<double> row(bounds.size());
  for (std::size_t q = 0; q < bounds.size(); ++q) row[q] = rows_(bounds[q]);
  return row;
}

void SphModel::halo_parts(const double *u, int n, const std::vector<double> &bounds, int extra,
                          std::vector<int> &offset, std::vector<int> &parts) const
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

void SphModel::share_parts(const double *u, int n, const std::vector<double> &bounds, std::vector<int> &part,
                           std::vector<double> *own_row) const
{
  if (own_row) own_row->resize(n);
  const int nf = layout_.nfields, slow = axes_[layout_.dim - 1];
  const std::vector<double> row = bound_rows(bounds);
  part.resize(n);
  for (int i = 0; i < n; ++i) {
    double x[3];
    position_of(u + std::size_t(nf) * i, x);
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

void SphModel::add_row_costs(double row0, double rows_per_bin, std::vector<double> &cost) const
{
  if (cost.empty()) return;
  const int slow = axes_[layout_.dim - 1];
  const int k0 = share_begin_.front(), k1 = share_begin_.back();
  const double last = double(cost.size() - 1);
  for (int k = k0; k < k1; ++k) {
    if (ghost_[k]) continue;
    const double r = std::min(last, std::max(0.0, std::floor((rows_(x_[slow][k]) - row0) / rows_per_bin)));
    cost[std::size_t(r)] += double(block_cost_[k + 1] - block_cost_[k]);
  }
}

// Bins owned particles and ghosts, and gathers every field into the
// internal order.
void SphModel::sort_particles(const double *u)
{
  const int dim = layout_.dim, nf = layout_.nfields, ax = dim - 1;
  const double *xs[3] = {xin_[0].data(), dim > 1 ? xin_[1].data() : nullptr, dim > 2 ? xin_[2].data() : nullptr};
  grid_.bin(dim, ntot_, xs, opt_.cutoff * opt_.h, 2, axes_, has_domain_ ? &domain_.frame : nullptr);
  const std::vector<int> &order = grid_.order();
  ext_.assign(order.begin(), order.end());
  sorted_.resize(ntot_);
  for (int d = 0; d < dim; ++d) {
    x_[d].resize(ntot_);
    v_[d].resize(ntot_);
  }
  for (auto *a : {&rho_, &e_, &m_, &p_, &c_, &vol_, &sig_rr_})
    a->resize(ntot_);
  if (strength_)
    for (auto *a : {&s_rr_, &s_zz_, &s_rz_, &sig_zz_, &sig_rz_, &sig_tt_}) a->resize(ntot_);
  mat_.resize(ntot_);
  sign_.resize(ntot_);
  ghost_.resize(ntot_);
#pragma omp parallel for schedule(static) if (ntot_ > kParallelThresholdLinear)
  for (int k = 0; k < ntot_; ++k) {
    const int src = order[k];
    sorted_[src] = k;
    const bool ghost = src >= n_;
    const int g = src - n_;
    const int i = ghost ? ghost_source_[g] : src; // the owned particle whose state this is
    const double *ui = u + std::size_t(nf) * i;
    const double sign = sign_in_[i];
    for (int d = 0; d < dim; ++d) {
      x_[d][k] = xin_[d][src];
      v_[d][k] = ui[layout_.vel + d];
    }
    v_[0][k] *= sign;
    rho_[k] = layout_.rho >= 0 ? ui[layout_.rho] : 0.0;
    e_[k] = ui[layout_.e];
    m_[k] = constants_.mass[i];
    mat_[k] = constants_.material[i];
    double srz = 0.0;
    if (strength_) {
      s_rr_[k] = ui[layout_.s_rr];
      s_zz_[k] = ui[layout_.s_zz];
      srz = sign * ui[layout_.s_rz];
    }
    if (ghost && ghost_mirror_[g]) {
      v_[ax][k] = -v_[ax][k];
      srz = -srz;
    }
    if (strength_) s_rz_[k] = srz;
    sign_[k] = ghost ? 1 : sign_in_[i];
    ghost_[k] = ghost;
  }
}

// The extra work of a block starting at sorted index s > 0: its particles'
// pairs with partners before s (the "seconds" of the sweep), counted as
// candidates like the forward ones. The particles from s on whose backward
// stencil reaches below s: a strip about a cutoff wide.
long SphModel::straddle_cost(int s) const
{
  long extra = 0;
  for (int k = s; k < ntot_; ++k) {
    int b[CellGrid::kMaxRanges], e[CellGrid::kMaxRanges];
    const int nr = grid_.backward_ranges(k, b, e);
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

// Splits [k0, k1) into nb contiguous ranges of about equal work (block_cost_:
// the forward candidates and per-particle work, plus each range's
// straddle_cost at its start, re-estimated twice as the boundaries move);
// appends the boundaries after k0 and k1 to begin (which holds k0).
void SphModel::split_balanced(int k0, int k1, int nb, std::vector<int> &begin) const
{
  const std::vector<long> &cost = block_cost_;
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
    for (int q = 0; q < nb; ++q) extra[q] = at[q] > 0 && at[q] < at[q + 1] ? straddle_cost(at[q]) : 0;
  }
  begin.insert(begin.end(), at.begin() + 1, at.end());
}

// Blocks of the sweep: contiguous ranges of the internal order with about
// the same number of candidate partners, for the threads, over the share
// (all the particles, or the domain's rows: set_domain). Also the largest
// candidate count (forward or backward), for the per-thread buffers, and
// the particles computed.
void SphModel::setup_blocks()
{
  const int nthreads = omp_get_max_threads();
  const bool parallel = ntot_ > kParallelThreshold && nthreads > 1;
  auto thread_blocks = [&](int count) {
    return parallel ? std::max(1, std::min(kBlocksPerThread * nthreads, count / kMinBlock)) : 1;
  };
  std::vector<long> &cost = block_cost_;
  cost.resize(ntot_ + 1);
  cost[0] = 0;
  int most = 0;
  for (int k = 0; k < ntot_; ++k) {
    int b[CellGrid::kMaxRanges], e[CellGrid::kMaxRanges];
    const int nr = grid_.forward_ranges(k, b, e);
    int cand = 0, back = 0;
    for (int r = 0; r < nr; ++r) cand += std::max(0, e[r] - b[r]);
    const int nrb = grid_.backward_ranges(k, b, e);
    for (int r = 0; r < nrb; ++r) back += std::max(0, e[r] - b[r]);
    most = std::max(most, std::max(cand, back));
    cost[k + 1] = cost[k] + cand + 8; // + per-particle work
  }
  max_candidates_ = most;
  int s0 = 0, s1 = ntot_; // the share: all, or the rows of the domain's (a contiguous range of the sorted order)
  if (has_domain_) {
    const std::vector<double> &xs = x_[axes_[layout_.dim - 1]];
    auto first_row = [&](double row) {
      int lo = 0, hi = ntot_;
      while (lo < hi) {
        const int mid = lo + (hi - lo) / 2;
        if (rows_(xs[mid]) < row) lo = mid + 1;
        else hi = mid;
      }
      return lo;
    };
    s0 = first_row(rows_(domain_.share_begin));
    s1 = std::max(s0, first_row(rows_(domain_.share_end)));
  }
  share_begin_.assign(1, s0);
  split_balanced(s0, s1, thread_blocks(s1 - s0), share_begin_);
  // The share's particles in input order (the whole state: 0, 1, ..., n - 1).
  std::vector<char> &in_share = share_mark_;
  in_share.assign(n_, 0);
  for (int k = share_begin_.front(); k < share_begin_.back(); ++k)
    if (!ghost_[k]) in_share[ext_[k]] = 1;
  computed_.clear();
  for (int i = 0; i < n_; ++i)
    if (in_share[i]) computed_.push_back(i);
  scratch_.resize(nthreads);
}


// Forward partners of sorted particle k (internal index j > k, closer than
// the cutoff, not both ghosts) in increasing order, with their squared
// distances |x_k - x_j|^2; returns their number.
template <int Dim> int SphModel::forward_partners(int k, SweepScratch &s) const
{
  int b[CellGrid::kMaxRanges], e[CellGrid::kMaxRanges];
  const int nr = grid_.forward_ranges(k, b, e);
  const double rc = opt_.cutoff * opt_.h, rc2 = rc * rc;
  double xk[Dim];
  const double *xd[Dim];
  for (int d = 0; d < Dim; ++d) {
    xk[d] = x_[d][k];
    xd[d] = x_[d].data();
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
  const signed char *ghost = ghost_.data();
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
template <int Dim> int SphModel::backward_partners(int k, int k0, SweepScratch &s) const
{
  int b[CellGrid::kMaxRanges], e[CellGrid::kMaxRanges];
  const int nr = grid_.backward_ranges(k, b, e);
  const double rc = opt_.cutoff * opt_.h, rc2 = rc * rc;
  int *js = s.j.data();
  double *q2s = s.q2.data();
  const bool gk = ghost_[k];
  int n = 0;
  for (int r = 0; r < nr; ++r) {
    const int end = std::min(e[r], k0);
    for (int f = b[r]; f < end; ++f) {
      const double dx0 = x_[0][f] - x_[0][k];
      double q2 = dx0 * dx0;
      for (int d = 1; d < Dim; ++d) {
        const double dx = x_[d][f] - x_[d][k];
        q2 += dx * dx;
      }
      js[n] = f;
      q2s[n] = q2;
      n += q2 < rc2 && !(gk && ghost_[f]);
    }
  }
  return n;
}

// The sweep over all pairs (see the top of the file). Body provides
//   kStride, kDim: doubles of sums per particle, space dimension;
//   init(k, a): the self term of k into its sums a;
//   seconds(k, fs, q2s, n, s, a): pairs (fs[t], k), fs[t] < k, added to k's
//     sums a only (the same bits as k's side in the sweep of fs[t]);
//   first(k, js, q2s, n, split, s, acc): the pairs of k with its forward
//     partners js[0..n), added to k's sums and, for the first `split`
//     (partners in the block), to theirs;
//   finish(k, a): k's sums are complete.
template <class Body> long SphModel::sweep(Body &body, const std::vector<int> &blocks)
{
  constexpr int S = Body::kStride;
  constexpr int Dim = Body::kDim;
  acc_.resize(std::size_t(S) * ntot_);
  const int nb = static_cast<int>(blocks.size()) - 1;
  long npairs = 0;
#pragma omp parallel for schedule(dynamic, 1) reduction(+ : npairs) if (nb > 1)
  for (int blk = 0; blk < nb; ++blk) {
    SweepScratch &s = scratch_[omp_get_thread_num()];
    if (static_cast<int>(s.j.size()) < max_candidates_ + 1) {
      for (auto *a : {&s.q2, &s.w, &s.q1, &s.b, &s.xi, &s.i0e, &s.cand}) a->resize(max_candidates_ + 1);
      s.j.resize(max_candidates_ + 1);
    }
    const int k0 = blocks[blk], k1 = blocks[blk + 1];
    double *acc = acc_.data();
    for (int k = k0; k < k1; ++k) body.init(k, acc + std::size_t(S) * k);
    if (k0 > 0) {
      // Pairs (f, k) with f in an earlier block: k's side, in order of f.
      for (int k = k0; k < k1; ++k) {
        const int n = backward_partners<Dim>(k, k0, s);
        if (n > 0) body.seconds(k, s.j.data(), s.q2.data(), n, s, acc + std::size_t(S) * k);
      }
    }
    for (int k = k0; k < k1; ++k) {
      const int n = forward_partners<Dim>(k, s);
      const int split = static_cast<int>(std::lower_bound(s.j.data(), s.j.data() + n, k1) - s.j.data());
      body.first(k, s.j.data(), s.q2.data(), n, split, s, acc);
      body.finish(k, acc + std::size_t(S) * k);
      npairs += n;
    }
  }
  return npairs;
}

// ---------------------------------------------------------------------------
// Bodies of the sweep.

namespace {

// Particle data common to the bodies (internal order).
template <Geometry G> struct BodyBase {
  static constexpr int kDim = dimension(G);
  static constexpr bool kCyl = is_cylindrical(G);
  const double *x[3] = {nullptr, nullptr, nullptr};
  const double *v[3] = {nullptr, nullptr, nullptr};
  const double *m = nullptr;
  Kernel kern{};
  inline void kernel(double q2, int i, int j, double &W, double &q1, double &b) const
  {
    kern.template operator()<kCyl>(q2, i, j, x[0], W, q1, b);
  }
  // The ring kernels of k's partners js into the scratch buffers.
  inline void kernels(int k, const int *js, const double *q2s, int n, SweepScratch &s) const
  {
    kern.template batch<kCyl>(n, q2s, k, x[0], js, s.w.data(), s.q1.data(), s.b.data(), s.xi.data(), s.i0e.data());
  }
};

// Only the distance tests (for the benchmark).
template <Geometry G> struct SearchBody : BodyBase<G> {
  static constexpr int kStride = 1;
  double sum = 0.0;
  inline void init(int, double *a) const { a[0] = 0.0; }
  inline void seconds(int, const int *, const double *q2s, int n, SweepScratch &, double *a) const
  {
    for (int t = 0; t < n; ++t) a[0] += q2s[t];
  }
  inline void first(int k, const int *, const double *q2s, int n, int, SweepScratch &, double *acc) const
  {
    double s = acc[k];
    for (int t = 0; t < n; ++t) s += q2s[t];
    acc[k] = s;
  }
  inline void finish(int, const double *) const {}
};

// Summation density: rho_i = sum_j m_j W_c(ij), the self term included.
template <Geometry G> struct DensityBody : BodyBase<G> {
  using B = BodyBase<G>;
  static constexpr int kStride = 1;
  double *rho = nullptr;
  inline void init(int k, double *a) const
  {
    double W, q1, b;
    B::kernel(0.0, k, k, W, q1, b);
    a[0] = B::m[k] * W;
  }
  inline void seconds(int k, const int *fs, const double *q2s, int n, SweepScratch &s, double *a) const
  {
    B::kernels(k, fs, q2s, n, s); // xi = 2 r_k r_f / h^2: the same bits as 2 r_f r_k / h^2
    const double *W = s.w.data();
    double sum = a[0];
    for (int t = 0; t < n; ++t) sum += B::m[fs[t]] * W[t];
    a[0] = sum;
  }
  inline void first(int k, const int *js, const double *q2s, int n, int split, SweepScratch &s, double *acc) const
  {
    B::kernels(k, js, q2s, n, s);
    const double *W = s.w.data();
    const double *m = B::m;
    const double mk = m[k];
    double sum = acc[k];
    for (int t = 0; t < split; ++t) {
      sum += m[js[t]] * W[t];
      acc[js[t]] += mk * W[t];
    }
    for (int t = split; t < n; ++t) sum += m[js[t]] * W[t];
    acc[k] = sum;
  }
  inline void finish(int k, const double *a) const { rho[k] = a[0]; }
};

// Where the finished rates go: rows of nfields in internal order (each
// block of the sweep writes its own contiguous rows; SphModel::forces puts
// them in state order afterwards).
struct Output {
  double *f = nullptr;
  const StateLayout *layout = nullptr;
  const signed char *sign = nullptr, *ghost = nullptr;
  double *max_mu = nullptr, *accel = nullptr;

  // The rates common to every body for sorted particle k: dx/dt = v and
  // dv/dt = a (back in the state's frame: odd in r), |a| and max |mu|.
  // Returns where k's rates go, nullptr for a ghost.
  template <int D> double *motion(int k, const double *const *v, const double *a, double max_abs_mu) const
  {
    if (ghost[k]) return nullptr;
    const StateLayout &L = *layout;
    double *fi = f + std::size_t(L.nfields) * k;
    double a2 = 0.0;
    for (int d = 0; d < D; ++d) {
      fi[L.pos + d] = v[d][k];
      fi[L.vel + d] = a[d];
      a2 += a[d] * a[d];
    }
    fi[L.pos] *= sign[k];
    fi[L.vel] *= sign[k];
    accel[k] = std::sqrt(a2);
    max_mu[k] = max_abs_mu;
    return fi;
  }
};

// Viscosity, heat-flux and step-limit parameters.
struct Coefficients {
  double h, two_h2, one_h2, half_two_h2, alpha, beta, eta2h2, g1, g2;
  bool hoop;
};

// For every owned particle i, the sum over its neighbours j (and over j = i,
// the ring's interaction with itself) of the pair terms.
//
// Notation (RZ; 1D drops z; Cartesian has q1 = b = 0):
//   dr = r_i - r_j, dz = z_i - z_j, R1 = I1/I0 = 1 - q1, b = I1/(xi I0) = (I0 - I2)/(2 I0),
//   d_i = (r_i - r_j R1, dz)  with grad_i W_c = -(2/h^2) d_i W_c    (eqs. 19-20),
//   d_j = (r_j - r_i R1, -dz) with grad_j W_c = -(2/h^2) d_j W_c.
// Momentum, eq. (24)-(25), sigma/rho^2 written s:
//   a_r += (2/h^2) m_j W [ (s_i^rr + s_j^rr + Pi) d_i^r + (s_i^rz + s_j^rz R1) dz + r_i b (s_j^tt - s_j^rr) ]
//   a_z += (2/h^2) m_j W [ s_i^rz d_i^r - s_j^rz d_j^r + (s_i^zz + s_j^zz + Pi) dz ]
// (eq. 24's j-terms r_i (I0+I2)/(2I0) - r_j I1/I0 = d_i^r - r_i b and r_i (I0-I2)/(2I0) = r_i b).
// Velocity-gradient brackets, eqs. (32)-(36):
//   B_rr = U_i^r d_i^r + U_j^r (d_j^r - r_j b),   B_zz = (U_i^z - U_j^z) dz,   B_tt = r_j b U_j^r,
//   B_rz = dz (U_i^r - U_j^r R1) + (U_i^z - U_j^z) d_i^r,
//   B_w  = dz (U_i^r - U_j^r R1) - (U_i^z - U_j^z) d_i^r   (the spin, docs/derivations.md).
// Energy, eq. (32): de_i = -(s_i^rr D_rr + s_i^zz D_zz + s_i^tt D_tt + 2 s_i^rz D_rz) with
// D_aa = (2/h^2) sum m_j W B_aa, D_rz = (1/h^2) sum m_j W B_rz; continuity
// drho_i = -(D_rr + D_zz + D_tt), the exact time derivative of summation density.
// Strain rates (33)-(36) are the same sums with m_j / rho_j.
// Viscosity (eq. 39): <U_ij.x_ij> = dr dU_r + dz dU_z + (r_i U_j^r + U_i^r r_j) q1,
// <|x_ij|^2> = dr^2 + dz^2 + 2 r_i r_j q1; mu = h <U.x> / (<|x|^2> + eta^2 h^2) for <U.x> < 0,
// Pi = (-alpha cbar mu + beta mu^2) / rhobar, entering like s_i + s_j and with half
// of (U_i.d_i + U_j.d_j) in the energy, so the pair conserves energy.
// Heat flux, eq. (40): de_i += -(4/h^2) m_j kappa_ij (e_i - e_j) W / rhobar,
// kappa_ij = h (g1 cbar + g2 |mu_ij|).
//
// The sweep computes the pair once: <U.x>, <|x|^2>, mu, Pi and U_i.d_i +
// U_j.d_j are symmetric in i, j; the side of j is the side of i with i and j
// exchanged (dr, dz -> -dr, -dz, d_i <-> d_j). mu is h min(<U.x>, 0) / (...):
// Pi = 0 for <U.x> >= 0 without a branch.

// Two doubles in an SSE register (GCC vector extension: lane-wise IEEE
// arithmetic, the same bits as the scalar operations).
typedef double v2d __attribute__((vector_size(16)));
template <class V> inline V vmin(V a, V b) { return b < a ? b : a; } // std::min(a, b), lane-wise
template <class V> inline V vmax(V a, V b) { return a < b ? b : a; } // std::max(a, b), lane-wise

// Gas (no deviatoric stress): sums a[0..dim) acceleration, a[3] = sum m_j W
// (U_i.d_i + U_j.d_j), a[4] viscous heating, a[5] heat flux, a[6] max |mu|.
// The pair terms are computed from copies of both particles' data, for one
// pair (V = double) or two (V = v2d, partners t and t+1 of a particle): the
// same operations lane by lane. A particle's own sums over its forward
// partners accumulate in two lanes (even and odd partners) added at the
// end: a fixed order, whatever the blocking.
template <Geometry G, bool Heat> struct GasBody : BodyBase<G> {
  using B = BodyBase<G>;
  static constexpr int D = B::kDim;
  static constexpr bool kCyl = B::kCyl;
  static constexpr int kStride = 8;
  static constexpr int kD = 3, kVisc = 4, kHeat = 5, kMu = 6;
  const double *c = nullptr, *rho = nullptr, *e = nullptr, *sig = nullptr, *p = nullptr;
  Coefficients k_{};
  Output out{};

  template <class V> struct P { // one particle (or two)
    V x[D], v[D], m, c, rho, sig, e;
  };
  // What a pair adds to one side's sums: += acc[d], dsum; -= visc, heat; max= negmu.
  template <class V> struct Terms {
    V acc[D], dsum, visc, heat, negmu;
  };
  inline P<double> load(int i) const
  {
    P<double> q;
    for (int d = 0; d < D; ++d) {
      q.x[d] = B::x[d][i];
      q.v[d] = B::v[d][i];
    }
    q.m = B::m[i];
    q.c = c[i];
    q.rho = rho[i];
    q.sig = sig[i];
    q.e = Heat ? e[i] : 0.0;
    return q;
  }
  inline P<v2d> load2(int i, int j) const
  {
    P<v2d> q;
    for (int d = 0; d < D; ++d) {
      q.x[d] = v2d{B::x[d][i], B::x[d][j]};
      q.v[d] = v2d{B::v[d][i], B::v[d][j]};
    }
    q.m = v2d{B::m[i], B::m[j]};
    q.c = v2d{c[i], c[j]};
    q.rho = v2d{rho[i], rho[j]};
    q.sig = v2d{sig[i], sig[j]};
    q.e = Heat ? v2d{e[i], e[j]} : v2d{};
    return q;
  }
  static inline P<v2d> splat(const P<double> &a)
  {
    P<v2d> q;
    for (int d = 0; d < D; ++d) {
      q.x[d] = v2d{a.x[d], a.x[d]};
      q.v[d] = v2d{a.v[d], a.v[d]};
    }
    q.m = v2d{a.m, a.m};
    q.c = v2d{a.c, a.c};
    q.rho = v2d{a.rho, a.rho};
    q.sig = v2d{a.sig, a.sig};
    q.e = v2d{a.e, a.e};
    return q;
  }

  // One particle's side of a pair with partner Q: d^r = dA (d_i^r or d_j^r),
  // the other coordinates' differences dx (own minus partner's), de likewise
  // (the pair is symmetric under i <-> j with dx, de changing sign, so the
  // two sides are this one function).
  template <class V>
  static inline __attribute__((always_inline)) void side(const P<V> &Q, V W, V Udd, V PU, V mu, V sij, V dA,
                                                         const V *dx, V hq, V de, const Coefficients &K, Terms<V> &t)
  {
    const V mW = Q.m * W;
    t.dsum = mW * Udd;
    t.visc = mW * PU;
    t.negmu = -mu;
    const V cf = K.two_h2 * mW * sij; // eqs. (24)-(25): (sigma_i/rho_i^2 + sigma_j/rho_j^2 + Pi) grad W
    t.acc[0] = cf * dA;
    for (int d = 1; d < D; ++d) t.acc[d] = cf * dx[d];
    t.heat = Heat ? Q.m * hq * de : V{};
  }
  // Pair (i, j), i the first: the terms of i's side (ti) and of j's side (tj).
  template <class V, bool SideI, bool SideJ>
  static inline __attribute__((always_inline)) void terms(const P<V> &I, const P<V> &J, V q2, V W, V q1,
                                                          const Coefficients &K, Terms<V> &ti, Terms<V> &tj)
  {
    const V zero = V{};
    V dx[D];
    for (int d = 0; d < D; ++d) dx[d] = I.x[d] - J.x[d];
    V dot = dx[0] * (I.v[0] - J.v[0]);
    for (int d = 1; d < D; ++d) dot += dx[d] * (I.v[d] - J.v[d]);
    const V ri = I.x[0], rj = J.x[0], vri = I.v[0], vrj = J.v[0];
    V di0 = dx[0], dj0 = -dx[0], dist2 = q2;
    if constexpr (kCyl) {
      di0 += rj * q1;
      dj0 += ri * q1;
      dot += (ri * vrj + vri * rj) * q1;
      dist2 += 2.0 * ri * rj * q1;
    }
    const V mu = K.h * vmin(dot, zero) / (dist2 + K.eta2h2);
    const V cbar = 0.5 * (I.c + J.c);
    const V rhobar = 0.5 * (I.rho + J.rho);
    const V Pi = (-K.alpha * cbar * mu + K.beta * mu * mu) / rhobar;
    V Udd = vri * di0 + vrj * dj0; // U_i.d_i + U_j.d_j
    for (int d = 1; d < D; ++d) Udd += I.v[d] * dx[d] + J.v[d] * -dx[d];
    const V PU = K.half_two_h2 * Pi * Udd;
    const V sij = I.sig + J.sig + Pi;
    V hq = zero, de = zero;
    if constexpr (Heat) {
      const V kappa = K.h * (K.g1 * cbar + K.g2 * -mu);
      hq = 2.0 * K.two_h2 * W * kappa / rhobar;
      de = I.e - J.e;
    }
    if constexpr (SideI) side(J, W, Udd, PU, mu, sij, di0, dx, hq, de, K, ti);
    if constexpr (SideJ) {
      V mdx[D]; // x_j - x_i
      for (int d = 0; d < D; ++d) mdx[d] = -dx[d];
      side(I, W, Udd, PU, mu, sij, dj0, mdx, hq, -de, K, tj);
    }
  }
  // Adds one side's terms (lane l of V) to sums a; with_acc: the acceleration too.
  template <class V> static inline void add(double *__restrict a, const Terms<V> &t, int l, bool with_acc)
  {
    auto lane = [l](const V &v) -> double {
      if constexpr (std::is_same<V, double>::value) {
        (void)l;
        return v;
      } else {
        return v[l];
      }
    };
    a[kD] += lane(t.dsum);
    a[kVisc] -= lane(t.visc);
    a[kMu] = std::max(a[kMu], lane(t.negmu));
    if (with_acc)
      for (int d = 0; d < D; ++d) a[d] += lane(t.acc[d]);
    if constexpr (Heat) a[kHeat] -= lane(t.heat);
  }
  // The same into two-lane sums.
  static inline void add2(v2d *a, const Terms<v2d> &t)
  {
    a[kD] += t.dsum;
    a[kVisc] -= t.visc;
    a[kMu] = vmax(a[kMu], t.negmu);
    for (int d = 0; d < D; ++d) a[d] += t.acc[d];
    if constexpr (Heat) a[kHeat] -= t.heat;
  }

  inline void init(int k, double *a) const
  {
    for (int q = 0; q < kStride; ++q) a[q] = 0.0;
    if constexpr (kCyl) {
      double W, q1, b;
      B::kernel(0.0, k, k, W, q1, b);
      const P<double> I = load(k);
      Terms<double> ti, tj;
      terms<double, true, false>(I, I, 0.0, W, q1, k_, ti, tj);
      add(a, ti, 0, k_.hoop);
    }
  }
  // k's side of pairs (f, k): the same operations as in f's sweep, so the same bits.
  inline void seconds(int k, const int *fs, const double *q2s, int n, SweepScratch &s, double *a) const
  {
    B::kernels(k, fs, q2s, n, s);
    const double *__restrict W = s.w.data();
    const double *__restrict Q = s.q1.data();
    const Coefficients K = k_;
    const P<double> J = load(k);
    double ak[kStride];
    for (int q = 0; q < kStride; ++q) ak[q] = a[q];
    for (int t = 0; t < n; ++t) {
      const P<double> I = load(fs[t]);
      Terms<double> ti, tj;
      terms<double, false, true>(I, J, q2s[t], W[t], Q[t], K, ti, tj);
      add(ak, tj, 0, true);
    }
    for (int q = 0; q < kStride; ++q) a[q] = ak[q];
  }
  inline void first(int k, const int *js, const double *q2s, int n, int split, SweepScratch &s, double *acc) const
  {
    B::kernels(k, js, q2s, n, s);
    const double *__restrict W = s.w.data();
    const double *__restrict Q = s.q1.data();
    const Coefficients K = k_;
    const P<double> I1 = load(k);
    const P<v2d> I = splat(I1);
    double *ak = acc + std::size_t(kStride) * k;
    v2d a2[kStride];
    for (int q = 0; q < kStride; ++q) a2[q] = v2d{ak[q], q == kMu ? ak[q] : 0.0};
    int t = 0;
    for (; t + 1 < n; t += 2) {
      const int j0 = js[t], j1 = js[t + 1];
      const P<v2d> J = load2(j0, j1);
      Terms<v2d> ti, tj;
      terms<v2d, true, true>(I, J, v2d{q2s[t], q2s[t + 1]}, v2d{W[t], W[t + 1]}, v2d{Q[t], Q[t + 1]}, K, ti, tj);
      add2(a2, ti);
      if (t < split) add(acc + std::size_t(kStride) * j0, tj, 0, true);
      if (t + 1 < split) add(acc + std::size_t(kStride) * j1, tj, 1, true);
    }
    double tail[kStride];
    for (int q = 0; q < kStride; ++q) tail[q] = a2[q][0];
    if (t < n) {
      const int j = js[t];
      const P<double> J = load(j);
      Terms<double> ti, tj;
      terms<double, true, true>(I1, J, q2s[t], W[t], Q[t], K, ti, tj);
      add(tail, ti, 0, true);
      if (t < split) add(acc + std::size_t(kStride) * j, tj, 0, true);
    }
    for (int q = 0; q < kStride; ++q) ak[q] = q == kMu ? std::max(tail[q], a2[q][1]) : tail[q] + a2[q][1];
  }
  inline void finish(int k, const double *a) const
  {
    double *fi = out.template motion<D>(k, B::v, a, a[kMu]);
    if (!fi) return;
    const StateLayout &L = *out.layout;
    const double Dsum = k_.two_h2 * a[kD];
    if (L.rho >= 0) fi[L.rho] = -Dsum;
    fi[L.e] = -sig[k] * Dsum + a[kVisc] + a[kHeat];
  }
};

// Solid (RZ with deviatoric stress): sums a[0..2) acceleration, a[2..6)
// D_rr, D_zz, D_tt, D_rz (weight m_j), a[6..11) E_rr, E_zz, E_tt, E_rz, spin
// (weight m_j / rho_j), a[11] viscous heating, a[12] heat flux, a[13] max |mu|.
template <bool Heat> struct SolidBody : BodyBase<Geometry::rz> {
  using B = BodyBase<Geometry::rz>;
  static constexpr int kStride = 16;
  static constexpr int kDrr = 2, kDzz = 3, kDtt = 4, kDrz = 5, kErr = 6, kEzz = 7, kEtt = 8, kErz = 9, kOm = 10,
                       kVisc = 11, kHeat = 12, kMu = 13;
  const double *c = nullptr, *rho = nullptr, *e = nullptr, *vol = nullptr, *p = nullptr;
  const double *srr = nullptr, *szz = nullptr, *srz = nullptr, *stt = nullptr; // sigma / rho^2
  const double *s_rr = nullptr, *s_zz = nullptr, *s_rz = nullptr;             // deviator
  const int *mat = nullptr;
  const std::vector<Material> *materials = nullptr;
  Coefficients k_{};
  Output out{};

  struct P {
    double r, z, vr, vz, m, c, rho, vol, e, srr, szz, srz, stt;
  };
  inline P load(int i) const
  {
    return P{x[0][i], x[1][i], v[0][i], v[1][i], m[i], c[i], rho[i], vol[i], Heat ? e[i] : 0.0,
             srr[i],  szz[i],  srz[i],  stt[i]};
  }

  // One particle's side of a pair: particle A's sums a from partner Q, with
  // d_A^r = dA, d_Q^r = dQ, dz = z_A - z_Q, dvz = v_A^z - v_Q^z, de = e_A - e_Q
  // (the notation above GasBody; the pair is symmetric under A <-> Q with
  // dz, dvz, de changing sign, so the two sides are this one function).
  static inline __attribute__((always_inline)) void side(const P &A, const P &Q, double dA, double dQ, double dz,
                                                         double dvz, double de, double W, double b, double R1,
                                                         double B_zz, double PU, double Pi, double mu, double hq,
                                                         bool force, const Coefficients &K, double *__restrict a)
  {
    const double mW = Q.m * W, VW = W * Q.vol;
    const double B_rr = A.vr * dA + Q.vr * (dQ - Q.r * b);
    const double B_tt = Q.r * b * Q.vr;
    const double t = dz * (A.vr - Q.vr * R1), w = dvz * dA;
    const double B_rz = t + w, B_w = t - w;
    a[kDrr] += mW * B_rr;
    a[kDzz] += mW * B_zz;
    a[kDtt] += mW * B_tt;
    a[kDrz] += mW * B_rz;
    a[kErr] += VW * B_rr;
    a[kEzz] += VW * B_zz;
    a[kEtt] += VW * B_tt;
    a[kErz] += VW * B_rz;
    a[kOm] += VW * B_w;
    a[kVisc] -= mW * PU;
    a[kMu] = std::max(a[kMu], -mu);
    if constexpr (Heat) a[kHeat] -= Q.m * hq * de;
    if (force) { // eqs. (24)-(25) with sigma/rho^2
      const double cw = K.two_h2 * mW;
      a[0] += cw * ((A.srr + Q.srr + Pi) * dA + (A.srz + Q.srz * R1) * dz + A.r * b * (Q.stt - Q.srr));
      a[1] += cw * (A.srz * dA - Q.srz * dQ + (A.szz + Q.szz + Pi) * dz);
    }
  }

  template <bool AddI, bool AddJ, bool Self>
  static inline __attribute__((always_inline)) void interact(const P &I, const P &J, double q2, double W, double q1,
                                                             double b, const Coefficients &K, double *__restrict ai,
                                                             double *__restrict aj)
  {
    const double ri = I.r, rj = J.r, vri = I.vr, vrj = J.vr, vzi = I.vz, vzj = J.vz;
    const double dr = ri - rj, dz = I.z - J.z;
    double dot = dr * (vri - vrj);
    dot += dz * (vzi - vzj);
    const double di0 = dr + rj * q1, dj0 = -dr + ri * q1;
    dot += (ri * vrj + vri * rj) * q1;
    const double dist2 = q2 + 2.0 * ri * rj * q1;
    const double mu = K.h * std::min(dot, 0.0) / (dist2 + K.eta2h2);
    const double cbar = 0.5 * (I.c + J.c);
    const double rhobar = 0.5 * (I.rho + J.rho);
    const double Pi = (-K.alpha * cbar * mu + K.beta * mu * mu) / rhobar;
    double Udd = vri * di0 + vrj * dj0;
    Udd += vzi * dz + vzj * -dz;
    const double PU = K.half_two_h2 * Pi * Udd;
    const double R1 = 1.0 - q1;
    const double dvz = vzi - vzj;
    const double B_zz = dvz * dz;
    double hq = 0.0, de = 0.0;
    if constexpr (Heat) {
      const double kappa = K.h * (K.g1 * cbar + K.g2 * -mu);
      hq = 2.0 * K.two_h2 * W * kappa / rhobar;
      de = I.e - J.e;
    }
    if constexpr (AddI) side(I, J, di0, dj0, dz, dvz, de, W, b, R1, B_zz, PU, Pi, mu, hq, !Self || K.hoop, K, ai);
    if constexpr (AddJ) side(J, I, dj0, di0, -dz, -dvz, -de, W, b, R1, B_zz, PU, Pi, mu, hq, true, K, aj);
  }

  inline void init(int k, double *a) const
  {
    for (int q = 0; q < kStride; ++q) a[q] = 0.0;
    double W, q1, b;
    kernel(0.0, k, k, W, q1, b);
    const P I = load(k);
    interact<true, false, true>(I, I, 0.0, W, q1, b, k_, a, nullptr);
  }
  inline void seconds(int k, const int *fs, const double *q2s, int n, SweepScratch &s, double *a) const
  {
    kernels(k, fs, q2s, n, s);
    const double *__restrict W = s.w.data();
    const double *__restrict Q = s.q1.data();
    const double *__restrict Bf = s.b.data();
    const Coefficients K = k_;
    const P J = load(k);
    double ak[kStride];
    for (int q = 0; q < kStride; ++q) ak[q] = a[q];
    for (int t = 0; t < n; ++t) {
      const P I = load(fs[t]);
      interact<false, true, false>(I, J, q2s[t], W[t], Q[t], Bf[t], K, nullptr, ak);
    }
    for (int q = 0; q < kStride; ++q) a[q] = ak[q];
  }
  inline void first(int k, const int *js, const double *q2s, int n, int split, SweepScratch &s, double *acc) const
  {
    kernels(k, js, q2s, n, s);
    const double *__restrict W = s.w.data();
    const double *__restrict Q = s.q1.data();
    const double *__restrict Bf = s.b.data();
    const Coefficients K = k_;
    const P I = load(k);
    double ak[kStride];
    for (int q = 0; q < kStride; ++q) ak[q] = acc[std::size_t(kStride) * k + q];
    for (int t = 0; t < split; ++t) {
      const int j = js[t];
      const P J = load(j);
      interact<true, true, false>(I, J, q2s[t], W[t], Q[t], Bf[t], K, ak, acc + std::size_t(kStride) * j);
    }
    for (int t = split; t < n; ++t) {
      const P J = load(js[t]);
      interact<true, false, false>(I, J, q2s[t], W[t], Q[t], Bf[t], K, ak, nullptr);
    }
    for (int q = 0; q < kStride; ++q) acc[std::size_t(kStride) * k + q] = ak[q];
  }
  inline void finish(int k, const double *a) const
  {
    double *fi = out.motion<2>(k, v, a, a[kMu]);
    if (!fi) return;
    const StateLayout &L = *out.layout;
    const double sign = out.sign[k];
    const double two_h2 = k_.two_h2, one_h2 = k_.one_h2;
    const double D_rr = two_h2 * a[kDrr], D_zz = two_h2 * a[kDzz], D_tt = two_h2 * a[kDtt], D_rz = one_h2 * a[kDrz];
    if (L.rho >= 0) fi[L.rho] = -(D_rr + D_zz + D_tt);
    fi[L.e] = -(srr[k] * D_rr + szz[k] * D_zz + stt[k] * D_tt + 2.0 * srz[k] * D_rz) + a[kVisc] + a[kHeat];
    const Material &mt = (*materials)[mat[k]];
    if (mt.has_strength()) {
      const physics::StrainRate eps{two_h2 * a[kErr], two_h2 * a[kEzz], two_h2 * a[kEtt], one_h2 * a[kErz]};
      const physics::Deviator S{s_rr[k], s_zz[k], s_rz[k]};
      const physics::StressRate sr =
          physics::deviatoric_rate(S, eps, one_h2 * a[kOm], mt.shear_modulus, mt.yield);
      fi[L.s_rr] = sr.dS.rr;
      fi[L.s_zz] = sr.dS.zz;
      fi[L.s_rz] = sign * sr.dS.rz;
      fi[L.eps_p] = sr.deps_p;
    } else {
      fi[L.s_rr] = fi[L.s_zz] = fi[L.s_rz] = fi[L.eps_p] = 0.0;
    }
  }
};

} // namespace

// Pressure, sound speed and sigma/rho^2 (sigma = P I - S, compression
// positive, as in eq. 1). For solids the signal speed is the longitudinal
// one, sqrt(c^2 + 4 mu / (3 rho)).
void SphModel::equation_of_state()
{
#pragma omp parallel for schedule(static) if (ntot_ > kParallelThresholdLinear)
  for (int i = 0; i < ntot_; ++i) {
    const Material &mat = materials_[mat_[i]];
    const physics::EosState st = mat.pressure(rho_[i], e_[i]);
    p_[i] = st.p;
    double c2 = st.c * st.c;
    if (mat.has_strength()) c2 += 4.0 * mat.shear_modulus / (3.0 * rho_[i]);
    c_[i] = std::sqrt(c2);
    const double inv_rho2 = 1.0 / (rho_[i] * rho_[i]);
    vol_[i] = m_[i] / rho_[i];
    if (strength_) {
      const double s_tt = -(s_rr_[i] + s_zz_[i]);
      sig_rr_[i] = (st.p - s_rr_[i]) * inv_rho2;
      sig_zz_[i] = (st.p - s_zz_[i]) * inv_rho2;
      sig_rz_[i] = -s_rz_[i] * inv_rho2;
      sig_tt_[i] = (st.p - s_tt) * inv_rho2;
    } else {
      sig_rr_[i] = (st.p - 0.0) * inv_rho2;
    }
  }
}

struct SphModel::Timed {
  Timed(Profiler *p, Phase ph) : p_(p), ph_(ph)
  {
    if (p_) p_->begin(ph_);
  }
  ~Timed()
  {
    if (p_) p_->end(ph_);
  }
  Profiler *p_;
  Phase ph_;
};

namespace {
template <Geometry G> void fill_base(BodyBase<G> &B, const std::vector<double> *x, const std::vector<double> *v,
                                     const std::vector<double> &m, const Kernel &kern)
{
  for (int d = 0; d < dimension(G); ++d) {
    B.x[d] = x[d].data();
    B.v[d] = v[d].data();
  }
  B.m = m.data();
  B.kern = kern;
}
} // namespace

template <Geometry G> void SphModel::density_sweep()
{
  DensityBody<G> body;
  const Kernel kern = make_kernel(opt_, norm_);
  fill_base(body, x_, v_, m_, kern);
  body.rho = rho_.data();
  pair_count_ = sweep(body, share_begin_);
  if (has_domain_) { // the others' densities from the parts that computed them
    if (!completion_) throw std::logic_error("SphModel: summation density on a domain needs a DensityCompletion");
    rho_given_.assign(n_, 0.0);
    for (const int i : computed_) rho_given_[i] = rho_[sorted_[i]];
    completion_->complete(rho_given_.data());
    const int k0 = share_begin_.front(), k1 = share_begin_.back();
    for (int k = 0; k < ntot_; ++k)
      if (!ghost_[k] && (k < k0 || k >= k1)) rho_[k] = rho_given_[ext_[k]];
  }
  for (int k = 0; k < ntot_; ++k)
    if (ghost_[k]) rho_[k] = rho_[sorted_[ghost_source_[ext_[k] - n_]]];
}

template <Geometry G, bool Strength, bool Heat> void SphModel::forces(double *f)
{
  const double h = opt_.h;
  const Coefficients co{h,          2.0 / (h * h), 1.0 / (h * h), 0.5 * (2.0 / (h * h)), opt_.alpha, opt_.beta,
                        opt_.eta * opt_.eta * h * h, opt_.g1,       opt_.g2,               opt_.hoop_self_force};
  const Kernel kern = make_kernel(opt_, norm_);
  const int nf = layout_.nfields;
  rates_.resize(std::size_t(nf) * ntot_);
  accel_k_.resize(ntot_);
  max_mu_k_.resize(ntot_);
  Output out;
  out.f = rates_.data();
  out.layout = &layout_;
  out.sign = sign_.data();
  out.ghost = ghost_.data();
  out.max_mu = max_mu_k_.data();
  out.accel = accel_k_.data();
  if constexpr (Strength) {
    SolidBody<Heat> body;
    fill_base(body, x_, v_, m_, kern);
    body.c = c_.data();
    body.rho = rho_.data();
    body.e = e_.data();
    body.vol = vol_.data();
    body.p = p_.data();
    body.srr = sig_rr_.data();
    body.szz = sig_zz_.data();
    body.srz = sig_rz_.data();
    body.stt = sig_tt_.data();
    body.s_rr = s_rr_.data();
    body.s_zz = s_zz_.data();
    body.s_rz = s_rz_.data();
    body.mat = mat_.data();
    body.materials = &materials_;
    body.k_ = co;
    body.out = out;
    pair_count_ = sweep(body, share_begin_);
  } else {
    GasBody<G, Heat> body;
    fill_base(body, x_, v_, m_, kern);
    body.c = c_.data();
    body.rho = rho_.data();
    body.e = e_.data();
    body.sig = sig_rr_.data();
    body.p = p_.data();
    body.k_ = co;
    body.out = out;
    pair_count_ = sweep(body, share_begin_);
  }
  // The rates in state order, in one pass after the sweep (so that threads
  // never write to the same cache lines of f).
  const int k0 = share_begin_.front(), k1 = share_begin_.back();
#pragma omp parallel for schedule(static) if (k1 - k0 > kParallelThresholdLinear)
  for (int k = k0; k < k1; ++k) {
    if (ghost_[k]) continue;
    const int i = ext_[k];
    std::copy(rates_.data() + std::size_t(nf) * k, rates_.data() + std::size_t(nf) * (k + 1), f + std::size_t(nf) * i);
    accel_[i] = accel_k_[k];
    max_mu_[i] = max_mu_k_[k];
  }
}

void SphModel::rhs(const double *u, double *f)
{
  ntot_ = n_;
  if (!axes_chosen_) choose_cell_axes(u, n_);
  {
    Timed timer(profiler_, Phase::neighbour_search);
    load_state(u);
    make_ghosts();
    sort_particles(u);
    setup_blocks();
  }
  for (auto *a : {&rho_out_, &p_out_, &c_out_, &max_mu_, &accel_}) a->resize(n_);
  const bool heat = opt_.g1 > 0 || opt_.g2 > 0;
  {
    Timed timer(profiler_, Phase::pair_kernel);
    if (!layout_.continuity_density) {
      switch (opt_.geometry) {
      case Geometry::cyl1d: density_sweep<Geometry::cyl1d>(); break;
      case Geometry::rz: density_sweep<Geometry::rz>(); break;
      case Geometry::planar2d: density_sweep<Geometry::planar2d>(); break;
      case Geometry::cart3d: density_sweep<Geometry::cart3d>(); break;
      }
    }
  }
  {
    Timed timer(profiler_, Phase::eos);
    equation_of_state();
    for (int k = 0; k < ntot_; ++k) // the derived fields of every particle, in state order
      if (!ghost_[k]) {
        const int i = ext_[k];
        rho_out_[i] = rho_[k];
        p_out_[i] = p_[k];
        c_out_[i] = c_[k];
      }
  }
  Timed timer(profiler_, Phase::forces);
  const double sweep_start = omp_get_wtime();
  switch (opt_.geometry) {
  case Geometry::cyl1d:
    if (heat) forces<Geometry::cyl1d, false, true>(f);
    else forces<Geometry::cyl1d, false, false>(f);
    break;
  case Geometry::rz:
    if (strength_) {
      if (heat) forces<Geometry::rz, true, true>(f);
      else forces<Geometry::rz, true, false>(f);
    } else {
      if (heat) forces<Geometry::rz, false, true>(f);
      else forces<Geometry::rz, false, false>(f);
    }
    break;
  case Geometry::planar2d:
    if (heat) forces<Geometry::planar2d, false, true>(f);
    else forces<Geometry::planar2d, false, false>(f);
    break;
  case Geometry::cart3d:
    if (heat) forces<Geometry::cart3d, false, true>(f);
    else forces<Geometry::cart3d, false, false>(f);
    break;
  }
  sweep_seconds_ = omp_get_wtime() - sweep_start;
  // Step limits, in state order.
  StepLimits L;
  L.courant = L.force = L.axis = std::numeric_limits<double>::infinity();
  const double h = opt_.h;
  const int nf = layout_.nfields;
  const bool axis_limit = is_cylindrical(opt_.geometry) && !opt_.axis_reflect;
  // The smallest of each, at the lowest state index where several are equal
  // (so that the processes' shares combine to the one-process answer).
  auto lower = [](double value, int i, double &best, int &at) {
    if (value < best || (value == best && i < at)) {
      best = value;
      at = i;
    }
  };
  for (const int i : computed_) {
    const double ci = c_out_[i];
    const double signal = ci + 0.6 * (opt_.alpha * ci + opt_.beta * max_mu_[i]);
    if (signal > 0) lower(h / signal, i, L.courant, L.courant_particle);
    if (accel_[i] > 0) lower(std::sqrt(h / accel_[i]), i, L.force, L.force_particle);
    if (axis_limit) {
      const double vr = sign_in_[i] * u[std::size_t(nf) * i + layout_.vel];
      if (vr < 0) lower(xin_[0][i] / -vr, i, L.axis, L.axis_particle);
    }
  }
  limits_ = L;
}

SphModel::SweepCost SphModel::measure_sweep(int repeats)
{
  SweepCost cost;
  using clock = std::chrono::steady_clock;
  auto cpu_now = [] {
    timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
  };
  auto best = [&](double &wall, auto &&run) {
    double t = std::numeric_limits<double>::infinity();
    wall = t;
    for (int r = 0; r < std::max(1, repeats); ++r) {
      const auto w0 = clock::now();
      const double c0 = cpu_now();
      run();
      t = std::min(t, cpu_now() - c0);
      wall = std::min(wall, std::chrono::duration<double>(clock::now() - w0).count());
    }
    return t;
  };
  std::vector<double> rho_keep = rho_, f(std::size_t(layout_.nfields) * n_);
  const Kernel kern = make_kernel(opt_, norm_);
  auto measure = [&](auto geometry) {
    constexpr Geometry G = decltype(geometry)::value;
    SearchBody<G> search;
    fill_base(search, x_, v_, m_, kern);
    cost.search = best(cost.search_wall, [&] { cost.pairs = sweep(search, share_begin_); });
    DensityBody<G> dens;
    fill_base(dens, x_, v_, m_, kern);
    std::vector<double> rho(ntot_);
    dens.rho = rho.data();
    cost.kernel = best(cost.kernel_wall, [&] { sweep(dens, share_begin_); });
  };
  switch (opt_.geometry) {
  case Geometry::cyl1d: measure(std::integral_constant<Geometry, Geometry::cyl1d>{}); break;
  case Geometry::rz: measure(std::integral_constant<Geometry, Geometry::rz>{}); break;
  case Geometry::planar2d: measure(std::integral_constant<Geometry, Geometry::planar2d>{}); break;
  case Geometry::cart3d: measure(std::integral_constant<Geometry, Geometry::cart3d>{}); break;
  }
  const bool heat = opt_.g1 > 0 || opt_.g2 > 0;
  cost.full = best(cost.full_wall, [&] {
    switch (opt_.geometry) {
    case Geometry::cyl1d:
      if (heat) forces<Geometry::cyl1d, false, true>(f.data());
      else forces<Geometry::cyl1d, false, false>(f.data());
      break;
    case Geometry::rz:
      if (strength_) {
        if (heat) forces<Geometry::rz, true, true>(f.data());
        else forces<Geometry::rz, true, false>(f.data());
      } else {
        if (heat) forces<Geometry::rz, false, true>(f.data());
        else forces<Geometry::rz, false, false>(f.data());
      }
      break;
    case Geometry::planar2d:
      if (heat) forces<Geometry::planar2d, false, true>(f.data());
      else forces<Geometry::planar2d, false, false>(f.data());
      break;
    case Geometry::cart3d:
      if (heat) forces<Geometry::cart3d, false, true>(f.data());
      else forces<Geometry::cart3d, false, false>(f.data());
      break;
    }
  });
  rho_ = rho_keep;
  return cost;
}

std::size_t SphModel::memory_bytes() const
{
  std::size_t b = grid_.memory_bytes();
  auto add = [&](const auto &v) { b += v.capacity() * sizeof(v[0]); };
  for (int d = 0; d < 3; ++d) {
    add(xin_[d]);
    add(x_[d]);
    add(v_[d]);
  }
  for (const auto *a : {&rho_, &e_, &m_, &p_, &c_, &vol_, &s_rr_, &s_zz_, &s_rz_, &sig_rr_, &sig_zz_, &sig_rz_,
                        &sig_tt_, &acc_, &rho_out_, &p_out_, &c_out_, &max_mu_, &accel_, &ghost_shift_, &rates_,
                        &accel_k_, &max_mu_k_})
    add(*a);
  add(sign_in_);
  add(sign_);
  add(ghost_);
  add(ghost_mirror_);
  add(ghost_source_);
  add(ext_);
  add(sorted_);
  add(mat_);
  for (const auto &s : scratch_) {
    add(s.j);
    add(s.q2);
    add(s.w);
    add(s.q1);
    add(s.b);
    add(s.xi);
    add(s.i0e);
    add(s.cand);
  }
  return b;
}

int SphModel::fold_axis(double *u, int n) const
{
  if (!is_cylindrical(opt_.geometry) || !opt_.axis_reflect) return 0;
  const int nf = layout_.nfields;
  int folded = 0;
  for (int i = 0; i < n; ++i) {
    double *ui = u + std::size_t(nf) * i;
    if (ui[layout_.pos] < 0.0) {
      ui[layout_.pos] = -ui[layout_.pos];
      ui[layout_.vel] = -ui[layout_.vel];
      if (strength_) ui[layout_.s_rz] = -ui[layout_.s_rz];
      ++folded;
    }
  }
  return folded;
}

int SphModel::return_to_yield(double *u, int n, const int *material) const
{
  if (!strength_) return 0;
  const int nf = layout_.nfields;
  int returned = 0;
#pragma omp parallel for schedule(static) reduction(+ : returned) if (n > kParallelThresholdLinear)
  for (int i = 0; i < n; ++i) {
    const Material &mat = materials_[material[i]];
    if (!mat.has_strength()) continue;
    double *ui = u + std::size_t(nf) * i;
    physics::Deviator S{ui[layout_.s_rr], ui[layout_.s_zz], ui[layout_.s_rz]};
    double deps = 0.0;
    if (physics::radial_return(S, mat.yield, &deps, mat.shear_modulus)) {
      ui[layout_.s_rr] = S.rr;
      ui[layout_.s_zz] = S.zz;
      ui[layout_.s_rz] = S.rz;
      ui[layout_.eps_p] += deps;
      ++returned;
    }
  }
  return returned;
}

} // namespace csph
