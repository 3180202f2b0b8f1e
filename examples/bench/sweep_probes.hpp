// Benchmark probes of the pair sweep: the cost of its parts on the state of
// the model's last evaluation, and the bytes the model holds.
//
// Three sweeps of the same share, with the model's own plan and kernel:
// distance tests only (SearchBody), search + ring kernel (the density
// interaction), and the full force pass; with the dissipation switches
// also the velocity-gradient pass (its own sweep). Seconds per sweep, best of
// `repeats`, in CPU time of the process (robust on a loaded machine when
// single-threaded) and in wall time; and the pair count.
#pragma once
#include <algorithm>
#include <chrono>
#include <cstddef>
#include <ctime>
#include <limits>
#include <vector>

#include "physics/geometry.hpp"
#include "physics/interactions.hpp"
#include "physics/sph_model.hpp"

namespace bench {

// Only the distance tests: sums the squared distances so that nothing is optimised away.
template <class Geo> struct SearchBody : csph::BodyBase<Geo> {
  static constexpr int kStride = 1;
  inline void init(int, double *a) const { a[0] = 0.0; }
  inline void seconds(int, const int *, const double *q2s, int n, csph::SweepScratch &, double *a) const
  {
    for (int t = 0; t < n; ++t) a[0] += q2s[t];
  }
  inline void first(int k, const int *, const double *q2s, int n, int, csph::SweepScratch &, double *acc) const
  {
    double s = acc[k];
    for (int t = 0; t < n; ++t) s += q2s[t];
    acc[k] = s;
  }
  inline void finish(int, const double *) const {}
};

struct SweepCost {
  double search = 0, kernel = 0, full = 0, gradient = 0;                     // CPU time
  double search_wall = 0, kernel_wall = 0, full_wall = 0, gradient_wall = 0; // wall time
  long pairs = 0;
};

// Call model.rhs() first: the probes sweep its last state.
inline SweepCost measure_sweep(csph::SphModel &model, int repeats)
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
  const csph::Particles &P = model.particles();
  csph::dispatch(model.options().geometry, [&](auto geo) {
    using Geo = decltype(geo);
    SearchBody<Geo> search;
    search.bind_base(P, model.pair_kernel());
    cost.search = best(cost.search_wall, [&] { cost.pairs = model.sweep(search); });
    csph::DensityBody<Geo> dens;
    dens.bind_base(P, model.pair_kernel());
    std::vector<double> rho(P.ntot);
    dens.rho = rho.data();
    cost.kernel = best(cost.kernel_wall, [&] { model.sweep(dens); });
  });
  std::vector<double> f(std::size_t(model.layout().nfields) * model.size());
  if (model.needs_velocity_gradient()) cost.gradient = best(cost.gradient_wall, [&] { model.velocity_gradient(); });
  cost.full = best(cost.full_wall, [&] { model.forces(f.data()); });
  return cost;
}

// Bytes held by the model's buffers: its particles, cell grid, sweep plan and kept kernels.
inline std::size_t model_bytes(const csph::SphModel &model)
{
  return model.particles().memory_bytes() + model.grid().memory_bytes() + model.sweep_plan().memory_bytes() +
         model.kept_kernels_bytes();
}

} // namespace bench
