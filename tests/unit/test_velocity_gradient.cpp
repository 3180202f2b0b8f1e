// The dissipation switches (issue 11): the velocity-gradient pass and the
// pair functions of the switched viscosity (physics/pair_terms.hpp,
// physics/velocity_gradient.hpp).
//   - the gradient is exact (round-off) for a velocity field linear in the
//     coordinates on a disordered lattice, free surfaces and the axis included;
//   - the ring average of x_ij . A . x_ij (projected_gradient) against direct
//     quadrature over the partner's ring;
//   - the slope limiters' values, lane-wise the same for two pairs at once;
//   - homologous compression, v = -s x: the limited viscosity vanishes for
//     every pair (the reconstructed velocities agree at the midpoints), the
//     paper's does not;
//   - the Balsara factor: ~1 in compression, ~0 in shear;
//   - momentum and energy are conserved to round-off with every switch on;
//   - the force sweep on the partners and kernels the gradient pass kept (all
//     of them, or as many as the budget allows) gives the same bits as one
//     searching and evaluating them itself, on 1 and 3 threads.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <random>

#include <omp.h>

#include "kernel/ring_bessel.hpp"
#include "physics/sph_model.hpp"
#include "physics/velocity_gradient.hpp"
#include "test_support.hpp"

using namespace csph;
using test::Block;
using test::make_block;

namespace {

std::vector<double> jittered(const Block &b, unsigned seed, double jitter)
{
  std::vector<double> u = b.init.state;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const StateLayout &L = b.layout;
  for (int i = 0; i < b.init.constants.size(); ++i) {
    double *ui = &u[size_t(L.nfields) * i];
    for (int d = 0; d < L.dim; ++d) ui[L.pos + d] += jitter * U(rng);
    if (is_cylindrical(L.geometry)) ui[L.pos] = std::abs(ui[L.pos]);
  }
  return u;
}

// Sets v = v0 + A x (A[a*D + c]) for every particle.
void set_linear_velocity(const Block &b, std::vector<double> &u, const double *v0, const double *A)
{
  const StateLayout &L = b.layout;
  const int D = L.dim;
  for (int i = 0; i < b.init.constants.size(); ++i) {
    double *ui = &u[size_t(L.nfields) * i];
    for (int a = 0; a < D; ++a) {
      ui[L.vel + a] = v0[a];
      for (int c = 0; c < D; ++c) ui[L.vel + a] += A[a * D + c] * ui[L.pos + c];
    }
  }
}

} // namespace

TEST_CASE("the velocity gradient is exact for a linear velocity field, near the axis too", "[switches][gradient]")
{
  const double A[9] = {0.3, -0.7, 0.2, 0.5, -0.4, 0.9, -0.6, 0.1, 0.8};
  const double v0[3] = {0.25, -0.35, 0.15};
  for (Geometry g : {Geometry::rz, Geometry::cyl1d, Geometry::planar2d, Geometry::cart3d}) {
    const bool cart3 = g == Geometry::cart3d;
    Block b = make_block(g, 1.0, 1.5, cart3 ? 3.0 : 8.0, cart3 ? 3.0 : 5.0);
    b.opt.av_balsara = true;
    std::vector<double> u = jittered(b, 5, 0.15);
    const int D = b.layout.dim;
    double Ad[9];
    for (int a = 0; a < D; ++a)
      for (int c = 0; c < D; ++c) Ad[a * D + c] = A[a * 3 + c];
    set_linear_velocity(b, u, v0, Ad);
    SphModel model(b.opt, b.layout, b.materials, b.init.constants);
    model.bin(u.data());
    model.equation_of_state();
    model.velocity_gradient();
    const Particles &P = model.particles();
    const int w = model.width(SphModel::Field::velocity_gradient);
    REQUIRE(w == D * D + (is_cylindrical(g) ? 1 : 0));
    double worst_axis = 0.0, worst_far = 0.0; // r < 2h, r >= 2h (rings)
    for (int k = 0; k < P.ntot; ++k) {
      if (P.ghost[k]) continue;
      const double *gk = &P.grad[size_t(w) * k];
      const double *ui = &u[size_t(b.layout.nfields) * P.ext[k]];
      double err = 0.0;
      for (int e = 0; e < D * D; ++e) err = std::max(err, std::abs(gk[e] - Ad[e]));
      if (is_cylindrical(g)) err = std::max(err, std::abs(gk[D * D] - ui[b.layout.vel] / ui[b.layout.pos]));
      double &worst = P.x[0][k] < 2.0 && is_cylindrical(g) ? worst_axis : worst_far;
      worst = std::max(worst, err);
    }
    INFO("geometry " << geometry_name(g) << ": worst error r < 2h " << worst_axis << ", elsewhere " << worst_far);
    CHECK(worst_far < 1e-11);
    CHECK(worst_axis < 1e-11);
  }
}

TEST_CASE("the ring average of x_ij . A . x_ij matches quadrature over the partner's ring", "[switches][pair]")
{
  const double h = 1.0;
  const double gA[5] = {0.3, -0.7, 0.5, -0.4, 1.3}; // dv_r/dr, dv_r/dz, dv_z/dr, dv_z/dz, v_r/r
  for (const double ri : {0.2, 0.9, 3.0, 20.0})
    for (const double rj : {0.4, 1.1, 3.5}) {
      const double dx[2] = {ri - rj, 0.37};
      const double xi = 2.0 * ri * rj / (h * h);
      const kernel::RingFactors f = kernel::ring_factors_exact(xi);
      const double dA = ri - rj * (1.0 - f.q1);
      const double Q = pair::projected_gradient<true, 2>(gA, gA[4], dx, dA, ri, rj, f.q1, f.b);
      // Direct: the 3D gradient at i (x = r, y = hoop, z), x_ij over j's ring
      // weighted by exp(2 r_i r_j cos(theta) / h^2).
      const int n = 4096;
      double num = 0.0, den = 0.0;
      for (int t = 0; t < n; ++t) {
        const double th = 2.0 * M_PI * (t + 0.5) / n;
        const double x = ri - rj * std::cos(th), y = -rj * std::sin(th), z = dx[1];
        const double q = gA[0] * x * x + gA[4] * y * y + (gA[1] + gA[2]) * x * z + gA[3] * z * z;
        const double wgt = std::exp(xi * (std::cos(th) - 1.0));
        num += wgt * q;
        den += wgt;
      }
      INFO("r_i " << ri << " r_j " << rj);
      CHECK(Q == Approx(num / den).epsilon(1e-9).margin(1e-12));
    }
}

TEST_CASE("slope limiters: values, symmetry, and two pairs at once", "[switches][pair]")
{
  using L = PhysicsOptions::Limiter;
  CHECK(pair::slope_limiter(2.0, 2.0, L::vanleer) == 1.0);
  CHECK(pair::slope_limiter(2.0, 2.0, L::minmod) == 1.0);
  CHECK(pair::slope_limiter(1.0, -3.0, L::vanleer) == 0.0);
  CHECK(pair::slope_limiter(1.0, -3.0, L::minmod) == 0.0);
  CHECK(pair::slope_limiter(1.0, 2.0, L::minmod) == Approx(0.5));
  CHECK(pair::slope_limiter(1.0, 2.0, L::vanleer) == Approx(2.0 / 3.0));
  CHECK(pair::slope_limiter(2.0, 1.0, L::vanleer) == pair::slope_limiter(1.0, 2.0, L::vanleer));
  CHECK(pair::slope_limiter(0.0, 0.0, L::vanleer) == 0.0);
  const pair::v2d a{1.0, -0.5}, c{2.0, -0.25};
  for (L kind : {L::vanleer, L::minmod}) {
    const pair::v2d r = pair::slope_limiter(a, c, kind);
    CHECK(r[0] == pair::slope_limiter(1.0, 2.0, kind));
    CHECK(r[1] == pair::slope_limiter(-0.5, -0.25, kind));
    const pair::v2d d = pair::limited_dot(pair::v2d{-1.0, -2.0}, a, c, kind);
    CHECK(d[0] == pair::limited_dot(-1.0, 1.0, 2.0, kind));
    CHECK(d[1] == pair::limited_dot(-2.0, -0.5, -0.25, kind));
  }
}

TEST_CASE("the limited <U*.x> never exceeds eq. (39)'s: it lies in [<U.x>, 0] for any gradients", "[switches][pair]")
{
  // The failure this guards against: an ill-conditioned moment matrix (the rod, two rings
  // across its radius) gives a gradient 1e10 too large; reconstructed with it, the approaching
  // pair's <U*.x> was -1e6 for <U.x> = -1 and the rod's axis column ran away at step 2.
  using L = PhysicsOptions::Limiter;
  for (L kind : {L::vanleer, L::minmod}) {
    CHECK(pair::limited_dot(-1.0, 1e6, 1e6, kind) == -1.0);  // gradients say "expanding": eq. (39) as is
    CHECK(pair::limited_dot(-1.0, -1e6, -1e6, kind) == 0.0); // gradients say "compressing hard": no viscosity
    CHECK(pair::limited_dot(-1.0, -1.0, -1.0, kind) == 0.0); // a linear field: none
    CHECK(pair::limited_dot(-1.0, -0.5, -0.5, kind) == -0.5);
    CHECK(pair::limited_dot(2.0, -1.0, -1.0, kind) == 0.0); // a receding pair: none, whatever the gradients
    CHECK(pair::limited_dot(2.0, 5.0, 5.0, kind) == 0.0);
    for (double dot : {-3.0, -0.1, 0.0, 0.7})
      for (double Qi : {-1e8, -2.0, -0.3, 0.0, 0.4, 3.0, 1e8})
        for (double Qj : {-1e8, -1.0, 0.0, 0.2, 5.0, 1e8}) {
          const double d = pair::limited_dot(dot, Qi, Qj, kind);
          INFO("dot " << dot << " Qi " << Qi << " Qj " << Qj << " -> " << d);
          CHECK(d <= 0.0);
          CHECK(d >= std::min(dot, 0.0));
          CHECK(d == pair::limited_dot(dot, Qj, Qi, kind)); // symmetric in i, j
        }
  }
}

TEST_CASE("homologous compression: the limited viscosity vanishes, the paper's does not", "[switches][sph]")
{
  for (Geometry g : {Geometry::rz, Geometry::cyl1d, Geometry::planar2d}) {
    for (const auto limiter : {PhysicsOptions::Limiter::none, PhysicsOptions::Limiter::vanleer,
                               PhysicsOptions::Limiter::minmod}) {
      Block b = make_block(g, 1.0, 1.5, 8.0, 5.0);
      b.opt.av_limiter = limiter;
      std::vector<double> u = jittered(b, 3, 0.15), f(u.size());
      const double A[4] = {-0.1, 0.0, 0.0, -0.1}, v0[2] = {0.0, 0.0}; // v = -0.1 x
      set_linear_velocity(b, u, v0, A);
      SphModel model(b.opt, b.layout, b.materials, b.init.constants);
      model.rhs(u.data(), f.data());
      double most = 0.0;
      for (double m : model.particles().max_mu) most = std::max(most, m);
      INFO("geometry " << geometry_name(g) << " limiter " << int(limiter) << ": max |mu| " << most);
      if (limiter == PhysicsOptions::Limiter::none) CHECK(most > 1e-3);
      else CHECK(most < 1e-14);
    }
  }
}

TEST_CASE("the Balsara factor is ~1 in compression and ~0 in shear", "[switches][pair]")
{
  CHECK(pair::balsara_factor(-1.0, 0.0, 1.0, 1.0) == Approx(1.0).epsilon(1e-3));
  CHECK(pair::balsara_factor(0.0, 1.0, 1.0, 1.0) == 0.0);
  CHECK(pair::balsara_factor(-1.0, 1.0, 1.0, 1.0) == Approx(0.5).epsilon(1e-3));
  // RZ: div v = dv_r/dr + v_r/r + dv_z/dz, curl = dv_r/dz - dv_z/dr.
  const double g[5] = {-1.0, 2.0, -3.0, -0.5, -0.25};
  CHECK(GradientLayout<Rz>::divergence(g) == -1.75);
  CHECK(GradientLayout<Rz>::curl(g) == 5.0);
}

TEST_CASE("momentum and energy are conserved to round-off with the switches on", "[switches][conservation]")
{
  struct Case {
    Geometry g;
    bool strength;
    PhysicsOptions::Limiter limiter;
    bool balsara;
  };
  using L = PhysicsOptions::Limiter;
  for (const Case c : {Case{Geometry::rz, false, L::vanleer, true}, Case{Geometry::rz, false, L::minmod, false},
                       Case{Geometry::cyl1d, false, L::vanleer, true}, Case{Geometry::planar2d, false, L::minmod, true},
                       Case{Geometry::cart3d, false, L::vanleer, true}, Case{Geometry::rz, true, L::vanleer, true}}) {
    const bool cart3 = c.g == Geometry::cart3d;
    Block b = make_block(c.g, 1.0, 1.5, cart3 ? 3.0 : 8.0, cart3 ? 3.0 : 5.0, true, c.strength);
    b.opt.alpha = 1.0;
    b.opt.beta = 2.0;
    b.opt.g1 = 0.5;
    b.opt.g2 = 1.0;
    b.opt.av_limiter = c.limiter;
    b.opt.av_balsara = c.balsara;
    // Disordered, with a converging flow (so that many pairs approach) and noise.
    std::vector<double> u = jittered(b, 7, 0.2), f(u.size());
    std::mt19937 rng(9);
    std::uniform_real_distribution<double> U(-1.0, 1.0);
    const StateLayout &Ly = b.layout;
    const int n = b.init.constants.size();
    for (int i = 0; i < n; ++i) {
      double *ui = &u[size_t(Ly.nfields) * i];
      for (int d = 0; d < Ly.dim; ++d) ui[Ly.vel + d] = -0.1 * ui[Ly.pos + d] + 0.1 * U(rng);
      ui[Ly.e] = 1.0 + 0.5 * U(rng);
    }
    SphModel model(b.opt, b.layout, b.materials, b.init.constants);
    model.rhs(u.data(), f.data());
    const test::Balance B = test::balance(Ly, b.init.constants.mass, u.data(), f.data());
    // The switches act: some pair's viscosity differs from the paper's.
    PhysicsOptions paper = b.opt;
    paper.av_limiter = L::none;
    paper.av_balsara = false;
    SphModel reference(paper, b.layout, b.materials, b.init.constants);
    std::vector<double> f0(u.size());
    reference.rhs(u.data(), f0.data());
    double differ = 0.0;
    for (size_t q = 0; q < f.size(); ++q) differ = std::max(differ, std::abs(f[q] - f0[q]));
    INFO("geometry " << geometry_name(c.g) << " strength " << c.strength);
    CHECK(differ > 1e-6);
    if (c.g != Geometry::cyl1d) CHECK(std::abs(B.momentum) < 1e-13 * B.momentum_scale);
    CHECK(std::abs(B.power) < 1e-12 * B.power_scale);
  }
}

TEST_CASE("the kept partners and kernels give the force sweep the bits of finding them again", "[switches][cache]")
{
  const int saved = omp_get_max_threads();
  // 1.5 per h: ~35 pairs per particle, every kernel kept; 4 per h: ~250, the
  // budget (SphModel::kKeptPairsPerParticle) runs out and the rest are evaluated again.
  for (const double pph : {1.5, 4.0})
    for (const Geometry g : {Geometry::rz, Geometry::planar2d}) {
      Block b = make_block(g, 1.0, pph, 64.0 / pph, 48.0 / pph, true); // 6,144 (rz) or 12,288 particles: 6 blocks on 3 threads
      b.opt.alpha = 1.0;
      b.opt.beta = 2.0;
      b.opt.g1 = 0.1;
      b.opt.g2 = 2.0;
      b.opt.av_limiter = PhysicsOptions::Limiter::vanleer;
      b.opt.av_balsara = true;
      std::vector<double> u = jittered(b, 11, 0.2 / pph);
      std::mt19937 rng(3);
      std::uniform_real_distribution<double> U(-1.0, 1.0);
      const StateLayout &Ly = b.layout;
      for (int i = 0; i < b.init.constants.size(); ++i) {
        double *ui = &u[size_t(Ly.nfields) * i];
        for (int d = 0; d < Ly.dim; ++d) ui[Ly.vel + d] = -0.1 * ui[Ly.pos + d] + 0.1 * U(rng);
      }
      std::vector<double> first;
      for (const int threads : {1, 3}) {
        omp_set_num_threads(threads);
        INFO(geometry_name(g) << ", " << pph << " per h, " << threads << " thread(s)");
        SphModel model(b.opt, b.layout, b.materials, b.init.constants);
        std::vector<double> kept(u.size()), again(u.size());
        model.rhs(u.data(), kept.data()); // the force sweep on the gradient pass's kernels
        REQUIRE(model.kept_kernels() != nullptr);
        if (threads > 1) CHECK(model.sweep_plan().blocks().size() > 3); // several blocks, each with its budget
        const double bytes = double(model.kept_kernels_bytes()), pairs = double(model.pair_count());
        const double budget = (28.0 * SphModel::kKeptPairsPerParticle + 8.0) * model.particles().ntot;
        CHECK(bytes <= budget);
        if (pph < 2.0) CHECK(bytes >= 28.0 * pairs); // all kept
        else CHECK(bytes < 28.0 * pairs);            // some
        model.bin(u.data()); // the same state binned again: nothing kept, the gradients are the last pass's
        CHECK(model.kept_kernels() == nullptr);
        model.equation_of_state();
        model.forces(again.data());
        CHECK(std::memcmp(kept.data(), again.data(), sizeof(double) * kept.size()) == 0);
        if (first.empty()) first = kept;
        else CHECK(std::memcmp(first.data(), kept.data(), sizeof(double) * kept.size()) == 0);
      }
    }
  omp_set_num_threads(saved);
}
