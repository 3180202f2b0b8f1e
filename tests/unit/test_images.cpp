// Mirror images against the problem they stand for: a gas block below a
// mirror plane z = 0, with its images, must get the rates that the same
// block gets when its mirror image is present as real particles (the
// symmetric problem: z -> -z, v_z -> -v_z). The block moves into the plane,
// so the wall compresses and decelerates it; the sums run in another order,
// so the two agree to round-off, not bitwise.
#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <random>
#include <utility>

#include "physics/sph_model.hpp"
#include "test_support.hpp"

using namespace csph;

TEST_CASE("a mirror plane gives the rates of the mirror-symmetric problem with real particles", "[sph][images]")
{
  const double h = 1.0, R = 8.0, Z = 6.0;
  for (Geometry g : {Geometry::rz, Geometry::planar2d}) {
    INFO(geometry_name(g));
    auto block = [&](double zlo, double zhi, bool mirror) {
      test::Block b;
      b.layout = StateLayout::make(g, true, false);
      b.opt.geometry = g;
      b.opt.h = h;
      b.opt.mirror_z = mirror;
      b.materials = {test::ideal_gas()};
      Body body;
      body.shape = "rectangle";
      body.material = "gas";
      body.particles_per_h = 2.0;
      body.energy = 1.0;
      body.lo = {g == Geometry::rz ? 0.0 : -R, zlo};
      body.hi = {R, zhi};
      b.init = make_particles({body}, b.layout, h, {"gas"}, b.opt);
      return b;
    };
    const test::Block half = block(-Z, 0.0, true), whole = block(-Z, Z, false);
    const StateLayout &L = half.layout;
    // A velocity field moving into the plane, odd in z for v_z, even for v_r.
    auto velocity = [](double r, double z, double &vr, double &vz) {
      const double s = z < 0 ? 1.0 : -1.0, a = std::abs(z);
      vr = 0.05 * std::sin(0.7 * r) * std::cos(0.3 * a);
      vz = s * (0.3 + 0.1 * std::sin(0.5 * r + 0.2 * a));
    };
    auto state = [&](const test::Block &b) {
      std::vector<double> u = b.init.state;
      for (int i = 0; i < b.init.constants.size(); ++i) {
        double *ui = &u[size_t(L.nfields) * i];
        velocity(ui[L.pos], ui[L.pos + 1], ui[L.vel], ui[L.vel + 1]);
        ui[L.rho] *= 1.0 + 0.02 * std::cos(ui[L.pos] + std::abs(ui[L.pos + 1]));
      }
      return u;
    };
    const std::vector<double> uh = state(half), uw = state(whole);
    std::vector<double> fh(uh.size()), fw(uw.size());
    SphModel mh(half.opt, half.layout, half.materials, half.init.constants);
    SphModel mw(whole.opt, whole.layout, whole.materials, whole.init.constants);
    mh.rhs(uh.data(), fh.data());
    mw.rhs(uw.data(), fw.data());
    std::map<std::pair<long, long>, int> at; // the whole block's particles by lattice position
    for (int i = 0; i < whole.init.constants.size(); ++i)
      at[{std::lround(4 * uw[size_t(L.nfields) * i + L.pos]), std::lround(4 * uw[size_t(L.nfields) * i + L.pos + 1])}] = i;
    double worst = 0.0, scale = 0.0, wall_drho = 0.0;
    for (int i = 0; i < half.init.constants.size(); ++i) {
      const double *ui = &uh[size_t(L.nfields) * i];
      const int j = at.at({std::lround(4 * ui[L.pos]), std::lround(4 * ui[L.pos + 1])});
      for (int q = 0; q < L.nfields; ++q) {
        worst = std::max(worst, std::abs(fh[size_t(L.nfields) * i + q] - fw[size_t(L.nfields) * j + q]));
        scale = std::max(scale, std::abs(fw[size_t(L.nfields) * j + q]));
      }
      if (ui[L.pos + 1] > -h && std::abs(ui[L.pos]) < R - 3 * h) wall_drho = std::max(wall_drho, fh[size_t(L.nfields) * i + L.rho]);
    }
    WARN(geometry_name(g) << ": mirror against explicit images, worst |df| / max |f| = " << worst / scale
                          << "; largest drho/dt next to the wall " << wall_drho);
    CHECK(worst <= 5e-15 * scale); // the same pairs summed in another order: measured 2.5e-16 (rz), 3.8e-16 (planar2d)
    // The wall compresses the gas that runs into it: measured 0.43 (rz), 0.44 (planar2d) on the
    // first rows, ~ rho |U_i - U_image| / h; with the image's v_z not reversed it would be ~ 0.
    CHECK(wall_drho > 0.2);
  }
}
