#include "physics/sph_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <omp.h>

#include "kernel/ring_bessel.hpp"
#include "physics/artificial_stress.hpp"
#include "physics/damage.hpp"
#include "physics/geometry.hpp"
#include "physics/interactions.hpp"
#include "physics/strength.hpp"
#include "physics/velocity_gradient.hpp"

// Against the original pair list (std::sort of the cells, binary searches,
// a stored kernel per pair, forces gathered per particle with every pair
// computed twice) the results differ by rounding only: the sums run in
// another order, exp differs from glibc's in the last bit for 10% of the
// arguments, and Pi/rhobar terms are regrouped.

namespace csph {

namespace {
// From this many particles on, the cell order follows the state's axis
// order (cell_axes): beyond the caches, gathering the state and writing
// the rates in an unrelated order costs a cache miss per particle.
constexpr int kStateOrderAxes = 1 << 16;
} // namespace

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

SphModel::SphModel(const PhysicsOptions &opt, const StateLayout &layout, std::vector<Material> materials,
                   ParticleConstants constants)
    : opt_(opt), layout_(layout), bc_(Boundaries::of(opt)), materials_(std::move(materials))
{
  norm_ = kernel_normalisation(opt_.geometry, opt_.h);
  search_radius_ = opt_.cutoff_radius();
  for (const Material &m : materials_) flow_varies_ |= m.has_strength() && m.flow.varies();
  set_constants(std::move(constants));
}

void SphModel::set_constants(ParticleConstants c)
{
  constants_ = std::move(c);
  n_ = constants_.size();
}

kernel::PairKernel SphModel::pair_kernel() const
{
  kernel::PairKernel k{norm_, 1.0 / (opt_.h * opt_.h),
                       is_cylindrical(opt_.geometry) && !opt_.compact_kernel ? &kernel::ring_table() : nullptr,
                       opt_.exact_bessel};
  if (opt_.compact_kernel) { // -csph_kernel wendland-c4
    k.compact_on = true;
    k.compact = kernel::CompactKernel::make(is_cylindrical(opt_.geometry), layout_.dim, opt_.h, opt_.cutoff_radius());
  }
  return k;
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
  rows_ = CellGrid::rows(layout_.dim, opt_.cutoff_radius(), axes_, domain_.frame);
}

// The share's range of the sorted order (all, or the domain's rows: a
// contiguous range), the sweep planned over it, and its particles.
void SphModel::plan_share()
{
  const int ntot = P_.ntot;
  int s0 = 0, s1 = ntot;
  if (has_domain_) {
    const std::vector<double> &xs = P_.x[axes_[layout_.dim - 1]];
    auto first_row = [&](double row) {
      int lo = 0, hi = ntot;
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
  sweep_.plan(grid_, s0, s1, omp_get_max_threads());
  // The share's particles in input order (the whole state: 0, 1, ..., n - 1).
  std::vector<char> &in_share = share_mark_;
  in_share.assign(n_, 0);
  for (int k = sweep_.begin(); k < sweep_.end(); ++k)
    if (!P_.ghost[k]) in_share[P_.ext[k]] = 1;
  computed_.clear();
  for (int i = 0; i < n_; ++i)
    if (in_share[i]) computed_.push_back(i);
}

// Pass 1: the particles and their images in the cell order, the sweep planned.
void SphModel::bin(const double *u)
{
  if (!axes_chosen_) choose_cell_axes(u, n_);
  Timed timer(profiler_, Phase::neighbour_search);
  pair_cache_.replay = false; // new positions: the kept kernels are not theirs
  P_.load_positions(u, n_, layout_, bc_);
  P_.make_images(bc_);
  const int dim = layout_.dim;
  const double *xs[3] = {P_.xin[0].data(), dim > 1 ? P_.xin[1].data() : nullptr, dim > 2 ? P_.xin[2].data() : nullptr};
  grid_.bin(dim, P_.ntot, xs, search_radius_, 2, axes_, has_domain_ ? &domain_.frame : nullptr);
  P_.gather(u, layout_, constants_, grid_.order());
  plan_share();
  for (auto *a : {&rho_out_, &p_out_, &c_out_, &P_.max_mu, &P_.accel}) a->resize(n_);
  if (flow_varies_) eps_dot_out_.assign(n_, 0.0);
}

// Pass 2: summation density of the share, eq. (12).
void SphModel::sum_density()
{
  Timed timer(profiler_, Phase::pair_kernel);
  dispatch(opt_.geometry, [&](auto geo) {
    DensityBody<decltype(geo)> body;
    kernel::PairKernel k = pair_kernel();
    k.density = true; // the compact kernel's W_c (the Gaussian's is the same either way)
    body.bind_base(P_, k);
    body.rho = P_.rho.data();
    pair_count_ = sweep(body);
  });
  if (!has_domain_) density_to_ghosts(); // every particle is in the share
}

void SphModel::share_densities(std::vector<double> &rho) const { share_field(Field::density, rho); }

void SphModel::complete_density(const double *rho) { complete_field(Field::density, rho); }

double *SphModel::field_data(Field f, int *width)
{
  *width = f == Field::density ? 1 : this->width(f);
  return f == Field::density ? P_.rho.data() : P_.grad.data();
}

void SphModel::share_field(Field f, std::vector<double> &values) const
{
  int w = 0;
  const double *a = const_cast<SphModel *>(this)->field_data(f, &w);
  values.assign(std::size_t(n_) * w, 0.0);
  for (const int i : computed_)
    std::copy(a + std::size_t(w) * P_.sorted[i], a + std::size_t(w) * (P_.sorted[i] + 1), values.data() + std::size_t(w) * i);
}

void SphModel::complete_field(Field f, const double *values)
{
  Timed timer(profiler_, f == Field::density ? Phase::pair_kernel : Phase::velocity_gradient);
  int w = 0;
  double *a = field_data(f, &w);
  const int k0 = sweep_.begin(), k1 = sweep_.end();
  for (int k = 0; k < P_.ntot; ++k)
    if (!P_.ghost[k] && (k < k0 || k >= k1))
      std::copy(values + std::size_t(w) * P_.ext[k], values + std::size_t(w) * (P_.ext[k] + 1), a + std::size_t(w) * k);
  if (f == Field::density) density_to_ghosts();
  else gradient_to_ghosts();
}

void SphModel::density_to_ghosts()
{
  for (int k = 0; k < P_.ntot; ++k)
    if (P_.ghost[k]) P_.rho[k] = P_.rho[P_.sorted[P_.ghost_source[P_.ext[k] - n_]]];
}

// Pass 3: pressure, sound speed and sigma/rho^2 (sigma = P I - S,
// compression positive, as in eq. 1) of every particle and ghost. For
// solids the signal speed is the longitudinal one, sqrt(c^2 + 4 mu / (3 rho)).
void SphModel::equation_of_state()
{
  Timed timer(profiler_, Phase::eos);
  const int ntot = P_.ntot;
  const bool strength = layout_.strength, damage = layout_.damage, art = opt_.artificial_stress > 0.0;
  const bool bulk_sound = opt_.av_bulk_sound && strength;
  if (bulk_sound) c_long_.resize(ntot);
  Particles &P = P_;
  if (art)
    for (auto *a : {&P.as_rr, &P.as_zz, &P.as_rz, &P.as_tt}) a->resize(ntot);
  const physics::DamageModel dm{opt_.damage_cg, opt_.damage_ns, opt_.damage_length};
#pragma omp parallel for schedule(static) if (ntot > kParallelThresholdLinear)
  for (int i = 0; i < ntot; ++i) {
    const Material &mat = materials_[P.mat[i]];
    const physics::EosState st = mat.pressure(P.rho[i], P.e[i]);
    P.p[i] = st.p;
    double c2 = st.c * st.c;
    if (mat.has_strength()) c2 += 4.0 * mat.shear_modulus_at(st.p, P.rho[i], P.e[i]) / (3.0 * P.rho[i]);
    P.c[i] = std::sqrt(c2);
    if (bulk_sound) { // the viscosity's and heat flux's cbar: the bulk speed; the Courant condition's: c_long_
      c_long_[i] = P.c[i];
      P.c[i] = st.c;
    }
    const double inv_rho2 = 1.0 / (P.rho[i] * P.rho[i]);
    P.vol[i] = P.m[i] / P.rho[i];
    if (strength) {
      double p = st.p;
      physics::Deviator S{P.s_rr[i], P.s_zz[i], P.s_rz[i]};
      if (damage) { // the rate from the undamaged stress, then the stress carried (physics/damage.hpp)
        const double sigma1 = physics::max_principal_stress(p, S);
        P.dmg_rate[i] = physics::damage_rate(sigma1, -mat.spall_pressure, mat.longitudinal_speed_at_rest(), opt_.h,
                                             P.dmg[i], dm);
        const double D = physics::damage_of(P.dmg[i]);
        P.dmg_keep[i] = physics::density_rate_kept(D, p);
        const physics::DamagedStress ds = physics::damaged_stress(p, S, D);
        p = P.p[i] = ds.p;
        S = ds.S;
      }
      const double s_tt = -(S.rr + S.zz);
      P.sig_rr[i] = (p - S.rr) * inv_rho2;
      P.sig_zz[i] = (p - S.zz) * inv_rho2;
      P.sig_rz[i] = -S.rz * inv_rho2;
      P.sig_tt[i] = (p - s_tt) * inv_rho2;
      if (art) {
        const pair::ArtificialStress R =
            physics::artificial_stress(P.sig_rr[i], P.sig_zz[i], P.sig_rz[i], P.sig_tt[i], opt_.artificial_stress);
        P.as_rr[i] = R.rr;
        P.as_zz[i] = R.zz;
        P.as_rz[i] = R.rz;
        P.as_tt[i] = R.tt;
      }
    } else {
      P.sig_rr[i] = (st.p - 0.0) * inv_rho2;
    }
  }
  for (int k = 0; k < ntot; ++k) // the derived fields of every particle, in state order
    if (!P.ghost[k]) {
      const int i = P.ext[k];
      rho_out_[i] = P.rho[k];
      p_out_[i] = P.p[k];
      c_out_[i] = bulk_sound ? c_long_[k] : P.c[k];
    }
}

// Pass 4: the force sweep (eqs. 24-40 for every pair of the share), then
// the rates in state order.
void SphModel::forces(double *f)
{
  Timed timer(profiler_, Phase::forces);
  const double start = omp_get_wtime();
  const int nf = layout_.nfields, ntot = P_.ntot;
  P_.rates.resize(std::size_t(nf) * ntot);
  P_.accel_k.resize(ntot);
  P_.max_mu_k.resize(ntot);
  RateRows out;
  out.f = P_.rates.data();
  out.layout = &layout_;
  out.sign = P_.sign.data();
  out.ghost = P_.ghost.data();
  out.max_mu = P_.max_mu_k.data();
  out.accel = P_.accel_k.data();
  if (flow_varies_) {
    eps_dot_k_.assign(ntot, 0.0);
    out.eps_dot = eps_dot_k_.data();
  }
  const pair::Coefficients co = pair::Coefficients::of(opt_);
  if (opt_.adaptive_h) adaptive_forces(out);
  else if (opt_.av_switches()) pair_count_ = switched_force_sweep(*this, co, out); // physics/velocity_gradient.cpp
  else dispatch(opt_.geometry, layout_.strength, opt_.heat_flux(), [&](auto geo, auto strength, auto heat) {
    dispatch_flag(opt_.av_alpha_evolved(), [&](auto evolved) { // -csph_av_alpha_mode morris-monaghan
      constexpr bool H = decltype(heat)::value, E = decltype(evolved)::value;
      if constexpr (decltype(strength)::value) {
        auto run = [&](auto body) {
          body.bind(P_, pair_kernel(), co, out, materials_);
          pair_count_ = sweep(body);
        };
        if (opt_.artificial_stress > 0.0) run(SolidBody<H, false, true, E>{});
        else run(SolidBody<H, false, false, E>{});
      } else {
        GasBody<decltype(geo), H, false, E> body;
        body.bind(P_, pair_kernel(), co, out);
        pair_count_ = sweep(body);
      }
    });
  });
  // The rates in state order, in one pass after the sweep (so that threads
  // never write to the same cache lines of f).
  const int k0 = sweep_.begin(), k1 = sweep_.end();
#pragma omp parallel for schedule(static) if (k1 - k0 > kParallelThresholdLinear)
  for (int k = k0; k < k1; ++k) {
    if (P_.ghost[k]) continue;
    const int i = P_.ext[k];
    std::copy(P_.rates.data() + std::size_t(nf) * k, P_.rates.data() + std::size_t(nf) * (k + 1),
              f + std::size_t(nf) * i);
    P_.accel[i] = P_.accel_k[k];
    P_.max_mu[i] = P_.max_mu_k[k];
    if (flow_varies_) eps_dot_out_[i] = eps_dot_k_[k];
  }
  sweep_seconds_ = omp_get_wtime() - start;
}

// Pass 5: the limits on the time step over the share, in state order.
void SphModel::limit_steps(const double *u)
{
  Timed timer(profiler_, Phase::step_limits);
  StepLimits L;
  L.courant = L.force = L.axis = std::numeric_limits<double>::infinity();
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
    const double h = opt_.adaptive_h ? h_out_[i] : opt_.h; // each particle's own h
    const double ci = c_out_[i];
    const double signal = ci + 0.6 * (opt_.alpha_bound() * ci + opt_.beta * P_.max_mu[i]); // alpha_ij, beta_ij <= these
    if (signal > 0) lower(h / signal, i, L.courant, L.courant_particle);
    if (P_.accel[i] > 0) lower(std::sqrt(h / P_.accel[i]), i, L.force, L.force_particle);
    if (axis_limit) {
      const double vr = P_.sign_in[i] * u[std::size_t(nf) * i + layout_.vel];
      if (vr < 0) lower(P_.xin[0][i] / -vr, i, L.axis, L.axis_particle);
    }
  }
  limits_ = L;
}

void SphModel::rhs(const double *u, double *f)
{
  if (has_domain_ && !layout_.continuity_density)
    throw std::logic_error("SphModel::rhs: summation density on a domain needs the other parts' densities: run the "
                           "passes with complete_density() between sum_density() and equation_of_state()");
  if (opt_.adaptive_h) solve_h(u); // bin and summation density with each particle's h
  else {
    bin(u);
    if (!layout_.continuity_density) sum_density();
  }
  equation_of_state();
  if (needs_velocity_gradient()) velocity_gradient();
  forces(f);
  limit_steps(u);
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
      if (opt_.axis_absorb) { // -csph_axis absorb: stopped, energy kept (e += v_r^2 / 2)
        ui[layout_.e] += 0.5 * ui[layout_.vel] * ui[layout_.vel];
        ui[layout_.vel] = 0.0;
      } else {
        ui[layout_.vel] = -ui[layout_.vel];
      }
      if (layout_.strength) ui[layout_.s_rz] = -ui[layout_.s_rz];
      ++folded;
    }
  }
  return folded;
}

int SphModel::clamp_damage(double *u, int n) const
{
  if (!layout_.damage) return 0;
  const int nf = layout_.nfields;
  int changed = 0;
  for (int i = 0; i < n; ++i) {
    double &d = u[std::size_t(nf) * i + layout_.dmg];
    const double c = physics::clamp_damage(d);
    if (c != d) {
      d = c;
      ++changed;
    }
  }
  return changed;
}

int SphModel::return_to_yield(double *u, int n, const int *material, const double *strain_rate) const
{
  if (!layout_.strength) return 0;
  const int nf = layout_.nfields;
  int returned = 0;
#pragma omp parallel for schedule(static) reduction(+ : returned) if (n > kParallelThresholdLinear)
  for (int i = 0; i < n; ++i) {
    const Material &mat = materials_[material[i]];
    if (!mat.has_strength()) continue;
    double *ui = u + std::size_t(nf) * i;
    physics::Deviator S{ui[layout_.s_rr], ui[layout_.s_zz], ui[layout_.s_rz]};
    double deps = 0.0;
    bool moved;
    if (mat.flow.varies()) { // the flow stress at the state (continuity density: rho in the state)
      const double rho = ui[layout_.rho], e = ui[layout_.e];
      const physics::FlowPoint x{ui[layout_.eps_p], strain_rate ? strain_rate[i] : 0.0, e, mat.pressure(rho, e).p,
                                 rho / mat.reference_density()};
      moved = physics::return_to_flow_surface(S, mat.flow, mat.shear_modulus, mat.yield, x, &deps);
    } else {
      moved = physics::radial_return(S, mat.yield, &deps, mat.shear_modulus);
    }
    if (moved) {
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
