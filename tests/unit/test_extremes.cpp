// The edges of the kernel and the physics: a torus exactly on the axis, tori
// at r/h = 1e5 (xi ~ 2e10), and a gas compressed a hundredfold.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "physics/sph_model.hpp"
#include "scene/scene.hpp"
#include "test_support.hpp"

using namespace csph;
using test::ideal_gas;

namespace {

InitialParticles lattice(Geometry g, double h, double pph, std::vector<double> lo, std::vector<double> hi,
                         const StateLayout &L, const PhysicsOptions &opt)
{
  Body b;
  b.shape = "rectangle";
  b.lo = lo;
  b.hi = hi;
  b.particles_per_h = pph;
  b.energy = 1.0;
  b.density = 1.0;
  (void)g;
  return make_particles({b}, L, h, {"gas"}, opt);
}

} // namespace

TEST_CASE("a torus exactly on the axis feels no radial force and a finite axial one", "[sph][extremes]")
{
  const double h = 1.0;
  const StateLayout L = StateLayout::make(Geometry::rz, true, false);
  PhysicsOptions opt;
  opt.geometry = Geometry::rz;
  opt.h = h;
  InitialParticles p = lattice(Geometry::rz, h, 2.0, {0.0, -6.0}, {10.0, 6.0}, L, opt);
  // A probe on the axis inside the block (a ring of zero radius is a point:
  // give it the mass of its neighbours' cells, so it also acts on them), and
  // a velocity field that is smooth through the axis.
  std::vector<double> u = p.state;
  std::vector<double> probe(L.nfields, 0.0);
  probe[L.pos] = 0.0;
  probe[L.pos + 1] = 0.1;
  probe[L.vel + 1] = 0.2;
  probe[L.rho] = 1.0;
  probe[L.e] = 1.0;
  u.insert(u.end(), probe.begin(), probe.end());
  p.constants.mass.push_back(0.01);
  p.constants.material.push_back(0);
  p.constants.id.push_back(p.constants.size());
  for (int i = 0; i + 1 < p.constants.size(); ++i) u[size_t(L.nfields) * i + L.vel + 1] = 0.2; // uniform axial flow
  SphModel model(opt, L, {ideal_gas()}, p.constants);
  std::vector<double> f(u.size());
  model.rhs(u.data(), f.data());
  const double *fp = &f[f.size() - L.nfields];
  for (int k = 0; k < L.nfields; ++k) CHECK(std::isfinite(fp[k]));
  CHECK(fp[L.vel] == 0.0);                                  // a_r on the axis: zero by symmetry, exactly
  CHECK(std::abs(fp[L.vel + 1]) < 0.05 * (2.0 / 3.0) / h); // uniform pressure: a_z at the lattice error
  CHECK(fp[L.pos] == 0.0);                                  // dr/dt = v_r = 0
  CHECK(std::abs(fp[L.rho]) < 1e-12);                       // uniform translation: no compression
}

TEST_CASE("far from the axis (r/h = 1e5) the ring kernel becomes the planar 2D kernel", "[sph][extremes][kernel]")
{
  // The same disordered block of gas at r ~ 1e5 h in RZ and, shifted to the
  // origin, in planar2d: accelerations and rates agree to O(h/r).
  const double h = 1.0, R0 = 1e5;
  const StateLayout Lrz = StateLayout::make(Geometry::rz, true, false);
  const StateLayout Lpl = StateLayout::make(Geometry::planar2d, true, false);
  PhysicsOptions orz, opl;
  orz.geometry = Geometry::rz;
  opl.geometry = Geometry::planar2d;
  orz.h = opl.h = h;
  // Inviscid: the ring-averaged viscosity sees the ring's spread,
  // <|x_ij|^2> = dr^2 + dz^2 + 2 r_i r_j q1 -> dr^2 + dz^2 + h^2/2 far from
  // the axis, which the planar pair does not have (docs/derivations.md).
  orz.alpha = opl.alpha = orz.beta = opl.beta = 0.0;
  orz.g1 = opl.g1 = 0.3;
  InitialParticles rz = lattice(Geometry::rz, h, 1.5, {R0, -5.0}, {R0 + 10.0, 5.0}, Lrz, orz);
  InitialParticles pl = lattice(Geometry::planar2d, h, 1.5, {0.0, -5.0}, {10.0, 5.0}, Lpl, opl);
  REQUIRE(rz.constants.size() == pl.constants.size());
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const int n = rz.constants.size();
  for (int i = 0; i < n; ++i) {
    double *a = &rz.state[size_t(Lrz.nfields) * i];
    double *b = &pl.state[size_t(Lpl.nfields) * i];
    const double dx = 0.2 * U(rng), dz = 0.2 * U(rng), vx = 0.3 * U(rng), vz = 0.3 * U(rng), e = 1 + 0.5 * U(rng);
    a[0] += dx;
    b[0] += dx;
    a[1] += dz;
    b[1] += dz;
    a[2] = b[2] = vx;
    a[3] = b[3] = vz;
    a[5] = b[5] = e;
    // The torus mass 2 pi r dx^2 rho over the ring length 2 pi r is the planar mass per unit depth.
    pl.constants.mass[i] = rz.constants.mass[i] / (2.0 * M_PI * (rz.state[size_t(Lrz.nfields) * i] - dx));
  }
  SphModel mrz(orz, Lrz, {ideal_gas()}, rz.constants), mpl(opl, Lpl, {ideal_gas()}, pl.constants);
  std::vector<double> frz(rz.state.size()), fpl(pl.state.size());
  mrz.rhs(rz.state.data(), frz.data());
  mpl.rhs(pl.state.data(), fpl.data());
  double worst = 0.0, scale = 0.0;
  for (int i = 0; i < n; ++i)
    for (int k = 2; k < 6; ++k) { // a_r, a_z, drho/dt, de/dt
      const double a = frz[size_t(Lrz.nfields) * i + k], b = fpl[size_t(Lpl.nfields) * i + k];
      REQUIRE(std::isfinite(a));
      worst = std::max(worst, std::abs(a - b));
      scale = std::max(scale, std::abs(b));
    }
  WARN("r/h = 1e5: max |RZ - planar| / max |planar| over a, drho/dt, de/dt = " << worst / scale);
  CHECK(worst < 1e-4 * scale);
}

TEST_CASE("a gas compressed a hundredfold: density 100 and no interior force at uniform pressure", "[sph][extremes]")
{
  // The paper's one particle per h compressed 10x in r and z: 10 per h, density 100.
  const double h = 1.0;
  PhysicsOptions opt;
  opt.geometry = Geometry::rz;
  opt.h = h;
  double worst_rho = 0.0, worst_a = 0.0;
  const double P = (2.0 / 3.0) * 100.0; // e = 1
  for (bool continuity : {false, true}) {
    const StateLayout L = StateLayout::make(Geometry::rz, continuity, false);
    InitialParticles p = lattice(Geometry::rz, h, 10.0, {3.0, -3.5}, {10.0, 3.5}, L, opt);
    for (double &m : p.constants.mass) m *= 100.0;
    for (int i = 0; continuity && i < p.constants.size(); ++i) p.state[size_t(L.nfields) * i + L.rho] = 100.0;
    SphModel model(opt, L, {ideal_gas()}, p.constants);
    std::vector<double> f(p.state.size());
    model.rhs(p.state.data(), f.data());
    for (int i = 0; i < p.constants.size(); ++i) {
      const double *ui = &p.state[size_t(L.nfields) * i];
      if (ui[0] < 6.0 || ui[0] > 7.0 || std::abs(ui[1]) > 0.5) continue; // 3h from every surface
      if (!continuity) worst_rho = std::max(worst_rho, std::abs(model.density()[i] / 100.0 - 1.0));
      else worst_a = std::max(worst_a, std::hypot(f[size_t(L.nfields) * i + L.vel], f[size_t(L.nfields) * i + L.vel + 1]));
    }
  }
  WARN("compressed 100x: summation density error " << worst_rho << ", interior |a| / (P/(rho h)) = " << worst_a / (P / (100.0 * h)));
  CHECK(worst_rho < 1e-3);
  CHECK(worst_a / (P / (100.0 * h)) < 2e-3);
}
