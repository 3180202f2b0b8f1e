// A z-periodic slab of tori is an infinitely long cylinder: its rates are
// the 1D cylindrical code's, shell by shell. The 1D kernel is the RZ ring
// kernel integrated over z (physics/geometry.hpp), and on a periodic lattice
// of spacing dz the sum over the tori of a shell is that integral up to the
// aliasing term 2 exp(-pi^2 h^2 / dz^2) (Poisson summation of the Gaussian;
// 7e-18 at 2 particles per h) -- and up to the kernel cutoff, which cuts the
// RZ sum at a distance sqrt(dr^2 + dz^2) but the 1D one at |dr|: exp(-c^2)
// of the z sum is missing, 1.2e-4 at the default c = 3. With c = 6 that is
// 2e-16, below round-off, and the identity is exact to round-off; at c = 3
// it holds to the cutoff's 1e-3 of the largest rate (both checked). Inviscid: the viscosity's
// ring-averaged |x|^2 sees the z separations, so it is no 1D quantity.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>

#include "physics/sph_model.hpp"
#include "scene/scene.hpp"
#include "test_support.hpp"

using namespace csph;

namespace {

struct Lattice {
  StateLayout layout;
  PhysicsOptions opt;
  std::vector<Material> materials{test::ideal_gas()};
  InitialParticles init;
};

constexpr double kH = 1.0, kPph = 2.0, kR = 20.0, kL = 8.0; // slab length 8h: 16 spacings, > 2 cutoffs of 3h

// Shells r in [0, R] (cyl1d), or a slab r in [0, R] x z in [0, L), periodic in z (rz).
Lattice make_lattice(Geometry g, double cutoff)
{
  Lattice b;
  b.layout = StateLayout::make(g, true, false);
  b.opt.geometry = g;
  b.opt.h = kH;
  b.opt.cutoff = cutoff;
  b.opt.alpha = b.opt.beta = 0.0;
  Body body;
  body.shape = "rectangle";
  body.material = "gas";
  body.particles_per_h = kPph;
  body.lo = g == Geometry::rz ? std::vector<double>{0.0, 0.0} : std::vector<double>{0.0};
  body.hi = g == Geometry::rz ? std::vector<double>{kR, kL} : std::vector<double>{kR};
  if (g == Geometry::rz) {
    b.opt.periodic_z = true;
    b.opt.periodic_zmin = 0.0;
    b.opt.periodic_zmax = kL;
  }
  b.init = make_particles({body}, b.layout, kH, {"gas"}, b.opt);
  return b;
}

// A state that varies from shell to shell and not within one: radial
// velocity, density and energy as smooth functions of the shell's radius,
// which is moved off the lattice by a shell-dependent amount.
void shell_state(const Lattice &b, std::vector<double> &u)
{
  const StateLayout &L = b.layout;
  for (int i = 0; i < b.init.constants.size(); ++i) {
    double *ui = &u[size_t(L.nfields) * i];
    const double r0 = ui[L.pos];
    ui[L.pos] = r0 + 0.1 * std::sin(1.3 * r0);
    ui[L.vel] = -0.4 + 0.3 * std::sin(0.7 * r0);
    if (L.dim == 2) ui[L.vel + 1] = 0.0;
    ui[L.rho] = 1.0 + 0.3 * std::cos(0.5 * r0);
    ui[L.e] = 1.0 + 0.5 * std::sin(0.9 * r0);
  }
}

struct Worst {
  double rho = 0, v_r = 0, v_z = 0, e = 0; // largest difference relative to the largest 1D rate of each
  int compared = 0;
};

// Every torus of the slab against the shell at its lattice radius, for
// shells further than a cutoff from the outer surface (the axis is no
// surface: both codes image through it alike).
Worst compare(double cutoff)
{
  Lattice one = make_lattice(Geometry::cyl1d, cutoff), two = make_lattice(Geometry::rz, cutoff);
  std::vector<double> u1 = one.init.state, u2 = two.init.state;
  std::map<long, int> shell; // lattice radius in units of dx/2 -> 1D particle
  const double dx = kH / kPph;
  for (int i = 0; i < one.init.constants.size(); ++i)
    shell[std::lround(2 * u1[size_t(one.layout.nfields) * i] / dx)] = i;
  std::vector<int> partner(two.init.constants.size());
  for (int i = 0; i < two.init.constants.size(); ++i) {
    const auto it = shell.find(std::lround(2 * u2[size_t(two.layout.nfields) * i] / dx));
    REQUIRE(it != shell.end());
    partner[i] = it->second;
  }
  shell_state(one, u1);
  shell_state(two, u2);
  std::vector<double> f1(u1.size()), f2(u2.size());
  SphModel m1(one.opt, one.layout, one.materials, one.init.constants);
  SphModel m2(two.opt, two.layout, two.materials, two.init.constants);
  m1.rhs(u1.data(), f1.data());
  m2.rhs(u2.data(), f2.data());
  const StateLayout &A = one.layout, &B = two.layout;
  double scale[3] = {0, 0, 0}; // rho, v_r, e
  for (int i = 0; i < one.init.constants.size(); ++i) {
    const double *fi = &f1[size_t(A.nfields) * i];
    scale[0] = std::max(scale[0], std::abs(fi[A.rho]));
    scale[1] = std::max(scale[1], std::abs(fi[A.vel]));
    scale[2] = std::max(scale[2], std::abs(fi[A.e]));
  }
  Worst w;
  for (int i = 0; i < two.init.constants.size(); ++i) {
    const double *ui = &u2[size_t(B.nfields) * i];
    if (ui[B.pos] > kR - cutoff * kH - 1.0) continue;
    const double *fi = &f2[size_t(B.nfields) * i], *gi = &f1[size_t(A.nfields) * partner[i]];
    w.rho = std::max(w.rho, std::abs(fi[B.rho] - gi[A.rho]) / scale[0]);
    w.v_r = std::max(w.v_r, std::abs(fi[B.vel] - gi[A.vel]) / scale[1]);
    w.v_z = std::max(w.v_z, std::abs(fi[B.vel + 1]) / scale[1]);
    w.e = std::max(w.e, std::abs(fi[B.e] - gi[A.e]) / scale[2]);
    ++w.compared;
  }
  return w;
}

} // namespace

TEST_CASE("a z-periodic RZ slab has the 1D cylindrical code's rates, shell by shell (inviscid)", "[sph][geometry]")
{
  // Cutoff 6h: exact to round-off. Measured (2026-12-16, 416 tori): 4.5e-15
  // (drho/dt), 7.6e-15 (dv_r/dt), 6.1e-15 (de/dt), 2.5e-15 (dv_z/dt, which
  // is 0 exactly in the continuum) of the largest 1D rate; bound 8e-14,
  // ~10x the largest.
  const Worst exact = compare(6.0);
  WARN("periodic RZ vs 1D, cutoff 6h, " << exact.compared << " tori: max relative difference of drho/dt " << exact.rho
                                        << ", dv_r/dt " << exact.v_r << ", de/dt " << exact.e << "; |dv_z/dt| "
                                        << exact.v_z);
  CHECK(exact.compared > 400);
  CHECK(exact.rho < 8e-14);
  CHECK(exact.v_r < 8e-14);
  CHECK(exact.e < 8e-14);
  CHECK(exact.v_z < 8e-14);
  // The default cutoff 3h: the RZ sum misses exp(-9) = 1.2e-4 of the z
  // integral of the pairs near |dr| = 3h, the 1D one nothing. Measured:
  // 4.3e-4, 1.2e-3, 5.8e-4 (dv_z/dt 1e-15); bound 1e-2.
  const Worst cut = compare(3.0);
  WARN("periodic RZ vs 1D, cutoff 3h: " << cut.rho << ", " << cut.v_r << ", " << cut.e << "; " << cut.v_z);
  CHECK(std::max({cut.rho, cut.v_r, cut.e}) < 1e-2);
  CHECK(cut.v_z < 8e-14);
}
