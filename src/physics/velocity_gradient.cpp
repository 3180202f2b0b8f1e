// The velocity-gradient pass and the force sweep with the dissipation
// switches (issue 11): SphModel's passes that exist only when a scene
// selects a switch (the default's force sweep is in sph_model.cpp).
#include "physics/velocity_gradient.hpp"

#include <algorithm>
#include <vector>

#include <omp.h>

#include "physics/geometry.hpp"
#include "physics/sph_model.hpp"

namespace csph {

int SphModel::width(Field f) const
{
  if (f == Field::density) return 1;
  return dispatch(opt_.geometry, [](auto geo) { return GradientLayout<decltype(geo)>::kWidth; });
}

// The velocity gradient of the share's particles (one pair sweep); without a
// domain every particle's, and the ghosts' and Balsara factors with it.
void SphModel::velocity_gradient()
{
  if (profiler_) profiler_->begin(Phase::velocity_gradient);
  P_.grad.assign(std::size_t(width(Field::velocity_gradient)) * P_.ntot, 0.0);
  P_.balsara.assign(P_.ntot, 1.0);
  dispatch(opt_.geometry, [&](auto geo) {
    GradientBody<decltype(geo)> body;
    body.bind_base(P_, pair_kernel());
    body.vol = P_.vol.data();
    body.ghost = P_.ghost.data();
    body.grad = P_.grad.data();
    // The partners and kernels kept for the force sweep (kept_kernels): of
    // kKeptPairsPerParticle pairs per particle of the share, shared out among
    // the blocks in proportion to their estimated work.
    const std::vector<int> &bl = sweep_.blocks();
    const double pairs = double(kKeptPairsPerParticle) * (bl.back() - bl.front());
    const double work = std::max(1.0, sweep_.cost(bl.front(), bl.back()));
    std::vector<std::size_t> budget(bl.size() - 1);
    for (std::size_t b = 0; b < budget.size(); ++b)
      budget[b] = static_cast<std::size_t>(pairs * (sweep_.cost(bl[b], bl[b + 1]) / work));
    pair_cache_.start(bl, budget);
    sweep(body, &pair_cache_);
    pair_cache_.replay = true;
  });
  if (!has_domain_) gradient_to_ghosts(); // every particle is in the share
  if (profiler_) profiler_->end(Phase::velocity_gradient);
}

// Ghosts take their source's gradient (a mirror image mirrored); then every
// particle's Balsara factor (c from the EOS pass).
void SphModel::gradient_to_ghosts()
{
  dispatch(opt_.geometry, [&](auto geo) {
    using L = GradientLayout<decltype(geo)>;
    constexpr int w = L::kWidth;
    double *g = P_.grad.data();
    for (int k = 0; k < P_.ntot; ++k)
      if (P_.ghost[k]) {
        const int gi = P_.ext[k] - n_;
        const int src = P_.sorted[P_.ghost_source[gi]];
        std::copy(g + std::size_t(w) * src, g + std::size_t(w) * (src + 1), g + std::size_t(w) * k);
        if (P_.ghost_mirror[gi]) L::mirror(g + std::size_t(w) * k);
      }
    if (opt_.av_balsara)
      for (int k = 0; k < P_.ntot; ++k) {
        const double *gk = g + std::size_t(w) * k;
        P_.balsara[k] = pair::balsara_factor(L::divergence(gk), L::curl(gk), P_.c[k], opt_.h);
      }
  });
}

long switched_force_sweep(SphModel &model, const pair::Coefficients &co, const RateRows &out)
{
  const PhysicsOptions &opt = model.options();
  return dispatch(opt.geometry, model.layout().strength, opt.heat_flux(), [&](auto geo, auto strength, auto heat) {
    return dispatch_flag(opt.av_alpha_evolved(), [&](auto evolved) { // -csph_av_alpha_mode morris-monaghan
      constexpr bool H = decltype(heat)::value, E = decltype(evolved)::value;
      if constexpr (decltype(strength)::value) {
        auto run = [&](auto body) {
          body.bind(model.particles(), model.pair_kernel(), co, out, model.materials());
          return model.sweep(body, model.kept_kernels()); // the velocity-gradient pass's partners and kernels
        };
        if (opt.artificial_stress > 0.0) return run(SolidBody<H, true, true, E>{});
        return run(SolidBody<H, true, false, E>{});
      } else {
        GasBody<decltype(geo), H, true, E> body;
        body.bind(model.particles(), model.pair_kernel(), co, out);
        return model.sweep(body, model.kept_kernels()); // the velocity-gradient pass's partners and kernels
      }
    });
  });
}

} // namespace csph
