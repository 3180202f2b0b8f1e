// The stable-step ingredients of an evaluation (SphModel::limit_steps)
// against a brute-force evaluation of their definitions over all pairs:
//   courant = min_i h / (c_i + 0.6 (alpha c_i + beta max_j |mu_ij|)),
//   force   = min_i sqrt(h / |a_i|),
// with mu_ij = h min(U_ij . x_ij, 0) / (|x_ij|^2 + eta^2 h^2) (planar 2D:
// no ring terms) over the partners closer than the cutoff.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>

#include "physics/sph_model.hpp"
#include "test_support.hpp"

using namespace csph;

TEST_CASE("step limits are the Courant and force conditions of their definitions, at the particle that binds",
          "[sph][step]")
{
  test::Block b = test::make_block(Geometry::planar2d, 1.0, 2.0, 5.0, 5.0);
  b.opt.alpha = 1.5;
  b.opt.beta = 2.5;
  const StateLayout &L = b.layout;
  const int n = b.init.constants.size();
  std::vector<double> u = b.init.state, f(u.size());
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int i = 0; i < n; ++i) { // a compression with a random part, and uneven energies (c varies)
    double *ui = &u[size_t(L.nfields) * i];
    for (int d = 0; d < 2; ++d) ui[L.vel + d] = -0.2 * ui[L.pos + d] + 0.05 * U(rng);
    ui[L.e] = 1.0 + 0.5 * U(rng);
  }
  SphModel model(b.opt, b.layout, b.materials, b.init.constants);
  model.rhs(u.data(), f.data());
  const double h = b.opt.h, rc = b.opt.cutoff * h;
  double courant = std::numeric_limits<double>::infinity(), force = courant;
  int at_c = -1, at_f = -1;
  for (int i = 0; i < n; ++i) {
    const double *ui = &u[size_t(L.nfields) * i];
    double max_mu = 0.0;
    for (int j = 0; j < n; ++j) {
      if (j == i) continue;
      const double *uj = &u[size_t(L.nfields) * j];
      double dot = 0.0, q2 = 0.0;
      for (int d = 0; d < 2; ++d) {
        const double dx = ui[L.pos + d] - uj[L.pos + d];
        dot += dx * (ui[L.vel + d] - uj[L.vel + d]);
        q2 += dx * dx;
      }
      if (q2 >= rc * rc) continue;
      max_mu = std::max(max_mu, -h * std::min(dot, 0.0) / (q2 + b.opt.eta * b.opt.eta * h * h));
    }
    const double c = model.sound_speed()[i];
    const double dt_c = h / (c + 0.6 * (b.opt.alpha * c + b.opt.beta * max_mu));
    const double a = std::hypot(f[size_t(L.nfields) * i + L.vel], f[size_t(L.nfields) * i + L.vel + 1]);
    if (dt_c < courant) courant = dt_c, at_c = i;
    if (a > 0 && std::sqrt(h / a) < force) force = std::sqrt(h / a), at_f = i;
  }
  const StepLimits &S = model.step_limits();
  // The same formulas with the same operands, summed in another order: a few ulp.
  CHECK(S.courant == Approx(courant).epsilon(1e-13));
  CHECK(S.force == Approx(force).epsilon(1e-13));
  CHECK(S.courant_particle == at_c);
  CHECK(S.force_particle == at_f);
}

TEST_CASE("a solid's signal speed is the longitudinal one, sqrt(c_bulk^2 + 4 mu / (3 rho))", "[sph][step][strength]")
{
  // Copper (Table I) at rho0 and e = 0: the bulk sound speed is c0, so
  // c = sqrt(c0^2 + 4 mu / (3 rho0)) = 0.4951 cm/us, what the viscosity and
  // the Courant condition use (physics/sph_model.cpp, equation_of_state).
  test::Block b = test::make_block(Geometry::rz, 1.0, 2.0, 3.0, 3.0, true, true);
  const StateLayout &L = b.layout;
  std::vector<double> u = b.init.state, f(u.size());
  for (int i = 0; i < b.init.constants.size(); ++i) u[size_t(L.nfields) * i + L.e] = 0.0;
  SphModel model(b.opt, b.layout, b.materials, b.init.constants);
  model.rhs(u.data(), f.data());
  const Material &cu = b.materials[0];
  const double want = std::sqrt(cu.mg.c0 * cu.mg.c0 + 4.0 * cu.shear_modulus / (3.0 * cu.mg.rho0));
  for (int i = 0; i < b.init.constants.size(); ++i) CHECK(model.sound_speed()[i] == Approx(want).epsilon(1e-14));
}
