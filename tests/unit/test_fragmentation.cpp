// Fragmentation: Monaghan's artificial stress (physics/artificial_stress.hpp,
// pair_terms.hpp) and tensile damage (physics/damage.*).
//  - R in principal axes, rotated back; zero in compression; f^n = 1 at the
//    initial spacing;
//  - a stretched elastic cylinder (periodic in z, uniform tension) clumps
//    without the artificial stress and does not with it;
//  - damage grows only in tension, never decreases, stays <= 1, and scales
//    the stress as documented;
//  - axial momentum and energy balance with both on.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>

#include "kernel/pair_kernel.hpp"
#include "physics/artificial_stress.hpp"
#include "physics/damage.hpp"
#include "physics/sph_model.hpp"
#include "test_support.hpp"

using namespace csph;
using test::Block;
using test::make_block;

TEST_CASE("artificial stress: -eps sigma'/rho^2 on the tensile principal stresses, rotated back", "[fragmentation]")
{
  const double eps = 0.3, th = 0.4, c = std::cos(th), s = std::sin(th);
  // s (compression positive) with principal values -2 (tension) along (c, s) and +1 along (-s, c); s_tt tensile.
  const double l1 = -2.0, l2 = 1.0;
  const double srr = l1 * c * c + l2 * s * s, szz = l1 * s * s + l2 * c * c, srz = (l1 - l2) * c * s;
  const pair::ArtificialStress R = physics::artificial_stress(srr, szz, srz, -0.5, eps);
  CHECK(R.rr == Approx(-eps * l1 * c * c).margin(1e-14));
  CHECK(R.zz == Approx(-eps * l1 * s * s).margin(1e-14));
  CHECK(R.rz == Approx(-eps * l1 * c * s).margin(1e-14));
  CHECK(R.tt == Approx(0.15));
  // Pure compression: no artificial stress.
  const pair::ArtificialStress Z = physics::artificial_stress(1.0, 2.0, 0.3, 0.5, eps);
  CHECK((Z.rr == 0.0 && Z.zz == 0.0 && Z.rz == 0.0 && Z.tt == 0.0));
  // Both tensile: R = -eps s.
  const pair::ArtificialStress T = physics::artificial_stress(-1.0, -2.0, 0.3, -0.5, eps);
  CHECK(T.rr == Approx(0.3).margin(1e-14));
  CHECK(T.zz == Approx(0.6).margin(1e-14));
  CHECK(T.rz == Approx(-0.09).margin(1e-14));
  // f^n: 1 at the initial spacing, exp(n dp^2/h^2) at the same place.
  PhysicsOptions o;
  o.h = 2.0;
  o.artificial_stress_n = 4;
  o.artificial_stress_dp = 1.2;
  const pair::Coefficients K = pair::Coefficients::of(o);
  CHECK(pair::artificial_stress_factor(1.44, K) == Approx(1.0));
  CHECK(pair::artificial_stress_factor(0.0, K) == Approx(std::exp(4 * 1.44 / 4.0)));
}

namespace {
// A copper cylinder r < 6h, periodic in z over 8h, h = 0.1 cm, stretched:
// density rho0 / stretch (no spall limit, elastic), positions jittered by
// 0.05 dp; 1.2 particles per h (dp = 0.83 h, beyond the Gaussian's
// inflexion at h / sqrt(2), where tension is unstable: Swegle et al. 1995).
// Heun steps of 0.02 us to t_end; returns the smallest nearest-neighbour
// distance / dp in the meridional plane (the median in *median).
double stretched_cylinder_spacing(double eps, double stretch, double t_end, double *median)
{
  const double h = 0.1, pph = 1.2, dp = h / pph, Z = 4 * h;
  Block b = make_block(Geometry::rz, h, pph, 6 * h, Z, true, true);
  b.materials[0].yield = 10.0; // elastic
  b.opt.periodic_z = true;
  b.opt.periodic_zmin = -Z;
  b.opt.periodic_zmax = Z;
  b.opt.artificial_stress = eps;
  b.opt.artificial_stress_dp = dp;
  const StateLayout &L = b.layout;
  const int n = b.init.constants.size(), nf = L.nfields;
  std::vector<double> u = b.init.state;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int i = 0; i < n; ++i) {
    double *ui = &u[size_t(nf) * i];
    ui[L.pos] = std::abs(ui[L.pos] + 0.05 * dp * U(rng));
    ui[L.pos + 1] += 0.05 * dp * U(rng);
    ui[L.rho] = 8.93 / stretch;
    ui[L.e] = 0.0;
  }
  SphModel model(b.opt, L, b.materials, b.init.constants);
  std::vector<double> f1(u.size()), f2(u.size()), u1(u.size());
  const double dt = 0.02;
  for (double t = 0; t < t_end - 1e-9; t += dt) {
    model.rhs(u.data(), f1.data());
    for (size_t k = 0; k < u.size(); ++k) u1[k] = u[k] + dt * f1[k];
    model.rhs(u1.data(), f2.data());
    for (size_t k = 0; k < u.size(); ++k) u[k] += 0.5 * dt * (f1[k] + f2[k]);
    model.fold_axis(u.data());
    for (int i = 0; i < n; ++i) { // wrap z into the period
      double &z = u[size_t(nf) * i + L.pos + 1];
      z = z < -Z ? z + 2 * Z : (z >= Z ? z - 2 * Z : z);
    }
  }
  std::vector<double> nn(n, 1e300);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (j != i) {
        const double dr = u[size_t(nf) * i] - u[size_t(nf) * j];
        double dz = std::abs(u[size_t(nf) * i + 1] - u[size_t(nf) * j + 1]);
        dz = std::min(dz, 2 * Z - dz);
        nn[i] = std::min(nn[i], std::sqrt(dr * dr + dz * dz) / dp);
      }
  std::sort(nn.begin(), nn.end());
  if (median) *median = nn[n / 2];
  return nn[0];
}
} // namespace

TEST_CASE("a stretched elastic cylinder clumps without the artificial stress, not with it", "[fragmentation]")
{
  double med0, med1;
  // Measured: the closest pair at 0.51 dp without, 0.61 dp with (medians
  // 0.85, 0.84): the artificial stress keeps the clumps apart, modestly
  // (docs/derivations.md, "Artificial stress").
  const double without = stretched_cylinder_spacing(0.0, 1.2, 10.0, &med0);
  const double with = stretched_cylinder_spacing(0.3, 1.2, 10.0, &med1);
  INFO("min nearest-neighbour distance / dp: without " << without << " (median " << med0 << "), with " << with
                                                       << " (median " << med1 << ")");
  CHECK(without < 0.55);
  CHECK(with > 0.58);
  CHECK(with - without > 0.07);
}

TEST_CASE("damage grows only in tension, at c_g / (n_s h), and scales the stress as documented", "[fragmentation]")
{
  const physics::DamageModel m{0.4, 1.0};
  // Rate: c_g / (n_s h) at or beyond the spall strength, else 0; 0 once failed.
  CHECK(physics::damage_rate(0.02, 0.01, 0.5, 0.1, 0.0, m) == Approx(0.4 * 0.5 / 0.1));
  CHECK(physics::damage_rate(0.0099, 0.01, 0.5, 0.1, 0.3, m) == 0.0);
  CHECK(physics::damage_rate(0.02, 0.01, 0.5, 0.1, 1.0, m) == 0.0);
  CHECK(physics::damage_rate(0.02, 0.0, 0.5, 0.1, 0.0, m) == 0.0); // no spall strength: never fails
  // A fixed length L (-csph_damage_length): c_g / L at every h, n_s unused.
  const physics::DamageModel fixed{0.4, 3.0, 0.05};
  for (const double h : {0.025, 0.1, 0.4}) CHECK(physics::damage_rate(0.02, 0.01, 0.5, h, 0.0, fixed) == Approx(0.4 * 0.5 / 0.05));
  // Compression (every principal stress <= 0) never grows damage, whatever the deviator.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  int tensile = 0;
  for (int k = 0; k < 20000; ++k) {
    const double p = 0.05 * U(rng);
    const physics::Deviator S{0.03 * U(rng), 0.03 * U(rng), 0.03 * U(rng)};
    const double s1 = physics::max_principal_stress(p, S);
    // sigma1 against the principal stresses of the 3x3 tensor (Eigen).
    Eigen::Matrix3d sig;
    sig << -p + S.rr, S.rz, 0, S.rz, -p + S.zz, 0, 0, 0, -p + S.tt();
    const double ref = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(sig).eigenvalues().maxCoeff();
    REQUIRE(s1 == Approx(ref).margin(1e-15));
    const double rate = physics::damage_rate(s1, 0.01, 0.5, 0.1, 0.5, m);
    REQUIRE(rate >= 0.0);
    if (ref <= 0.0) REQUIRE(rate == 0.0);
    tensile += rate > 0;
  }
  CHECK(tensile > 1000);
  // Stress carried: (1 - D) S, (1 - D) p for p < 0, p for p >= 0.
  const physics::Deviator S{0.01, -0.004, 0.002};
  const physics::DamagedStress t = physics::damaged_stress(-0.02, S, 0.25);
  CHECK(t.p == Approx(-0.015));
  CHECK(t.S.rr == Approx(0.0075));
  CHECK(t.S.zz == Approx(-0.003));
  CHECK(t.S.rz == Approx(0.0015));
  CHECK(physics::damaged_stress(0.02, S, 0.25).p == 0.02);
  CHECK(physics::damage_of(0.5) == 0.125);
  CHECK(physics::damage_of(1.2) == 1.0);
  CHECK(physics::clamp_damage(1.2) == 1.0);
  CHECK(physics::clamp_damage(-0.1) == 0.0);
}

namespace {
// A copper block with damage: density scaled by `squeeze` (> 1 compression, < 1 tension).
struct DamageRun {
  Block b;
  std::vector<double> u;
};
DamageRun damage_block(double squeeze)
{
  DamageRun r{make_block(Geometry::rz, 1.0, 1.5, 4.0, 3.0, true, true, true), {}};
  r.b.materials[0].spall_pressure = -0.012;
  r.b.opt.damage = true;
  r.u = r.b.init.state;
  const StateLayout &L = r.b.layout;
  for (int i = 0; i < r.b.init.constants.size(); ++i) r.u[size_t(L.nfields) * i + L.rho] = squeeze * 8.93;
  return r;
}
} // namespace

// The model's damage rate is 0.4 c_l / h with c_l the material's longitudinal
// sound speed at rest sqrt(c0^2 + 4 G0 / (3 rho0)), whatever the viscosity's
// sound speed (-csph_av_sound bulk, the default scheme's, or longitudinal) and
// although the spall cap lowers the particle's own c to a time-step floor (a
// rate from the capped bulk c, 0.039 cm/us, was 12x too slow in copper; from
// the capped longitudinal c, 0.265 cm/us, 1.8x).
TEST_CASE("damage rate in a block in tension: 0.4 c_l / h, c_l the material's longitudinal speed at rest, whatever the viscosity's sound speed", "[fragmentation]")
{
  for (const bool bulk : {false, true})
  for (const double length : {0.0, 0.05}) { // 0: n_s h (h = 1 here); 0.05 cm: -csph_damage_length
    DamageRun r = damage_block(0.95);
    r.b.opt.av_bulk_sound = bulk;
    r.b.opt.damage_length = length;
    const StateLayout &L = r.b.layout;
    const int n = r.b.init.constants.size(), nf = L.nfields;
    for (int i = 0; i < n; ++i) r.u[size_t(nf) * i + L.e] = 0.0; // cold: the 5 % stretch is tension
    SphModel model(r.b.opt, L, r.b.materials, r.b.init.constants);
    std::vector<double> f(r.u.size());
    model.rhs(r.u.data(), f.data());
    const Material &cu = r.b.materials[0];
    int checked = 0;
    for (int i = 0; i < n; ++i) {
      const double *ui = &r.u[size_t(nf) * i];
      const physics::EosState st = cu.pressure(ui[L.rho], ui[L.e]);
      const double s1 = physics::max_principal_stress(st.p, {ui[L.s_rr], ui[L.s_zz], ui[L.s_rz]});
      if (!(s1 >= 0.012)) continue;
      const double c_l = std::sqrt(0.39 * 0.39 + 4.0 * 0.46 / (3.0 * 8.93)); // Table I copper: c0, G0, rho0
      INFO("bulk sound " << bulk << ", length " << length << ", particle " << i);
      REQUIRE(f[size_t(nf) * i + L.dmg] == Approx(0.4 * c_l / (length > 0 ? length : r.b.opt.h)).epsilon(1e-12));
      ++checked;
    }
    CHECK(checked == n); // 5 % stretched: every particle at the spall strength
  }
}

TEST_CASE("damage in a block: only where the largest principal stress reaches the spall strength, monotone, <= 1; the pressure carried", "[fragmentation]")
{
  for (const double squeeze : {1.05, 0.95}) {
    DamageRun r = damage_block(squeeze);
    const StateLayout &L = r.b.layout;
    REQUIRE(L.dmg >= 0);
    const int n = r.b.init.constants.size(), nf = L.nfields;
    SphModel model(r.b.opt, L, r.b.materials, r.b.init.constants);
    std::vector<double> f(r.u.size()), prev(n, 0.0);
    const double dt = 0.05;
    int grew = 0;
    for (int step = 0; step < 200; ++step) {
      model.rhs(r.u.data(), f.data());
      if (step == 0) { // the pressure carried: undamaged at D = 0; in compression no damage rate
        if (squeeze > 1)
          for (int i = 0; i < n; ++i) REQUIRE(f[size_t(nf) * i + L.dmg] == 0.0);
        for (int i = 0; i < n; ++i)
          REQUIRE(model.pressure()[i] == r.b.materials[0].pressure(squeeze * 8.93, r.u[size_t(nf) * i + L.e]).p);
      }
      std::vector<double> sigma1(n);
      for (int i = 0; i < n; ++i) { // the largest principal stress at the start of the step (forward Euler)
        const double *ui = &r.u[size_t(nf) * i];
        const double p = r.b.materials[0].pressure(ui[L.rho], ui[L.e]).p;
        sigma1[i] = physics::max_principal_stress(p, {ui[L.s_rr], ui[L.s_zz], ui[L.s_rz]});
      }
      for (size_t k = 0; k < r.u.size(); ++k) r.u[k] += dt * f[k];
      model.fold_axis(r.u.data());
      model.return_to_yield(r.u.data());
      model.clamp_damage(r.u.data(), n);
      for (int i = 0; i < n; ++i) {
        const double d = r.u[size_t(nf) * i + L.dmg];
        REQUIRE(d >= prev[i]);
        REQUIRE(d <= 1.0);
        if (d > prev[i]) REQUIRE(sigma1[i] >= 0.012); // grows only at the spall strength in tension
        if (d > prev[i]) ++grew;
        prev[i] = d;
      }
    }
    const double most = *std::max_element(prev.begin(), prev.end());
    INFO("density x" << squeeze);
    CHECK(grew > 0); // released at the free surfaces, the compressed block spalls later too
    if (squeeze < 1) {
      CHECK(most == 1.0); // 0.4 c_l / h ~ 0.2 / us: failed within 3 us
      // A failed particle in tension carries no pressure and no deviator.
      model.rhs(r.u.data(), f.data());
      int failed_tension = 0;
      for (int i = 0; i < n; ++i)
        if (r.u[size_t(nf) * i + L.dmg] == 1.0) {
          const double p = model.pressure()[i];
          if (r.b.materials[0].pressure(model.density()[i], r.u[size_t(nf) * i + L.e]).p < 0) {
            CHECK(p == 0.0);
            ++failed_tension;
          }
        }
      CHECK(failed_tension > 0);
    }
  }
}

// The artificial stress is a momentum term only (its work is not booked in
// e, as in Gray et al. 2001), so energy is checked with damage alone.
TEST_CASE("axial momentum balances with the artificial stress and damage on, energy with damage", "[fragmentation][conservation]")
{
  Block b = make_block(Geometry::rz, 1.0, 1.5, 6.0, 4.0, true, true, true);
  b.materials[0].spall_pressure = -0.012;
  b.opt.artificial_stress = 0.3;
  b.opt.artificial_stress_dp = 1.0 / 1.5;
  b.opt.damage = true;
  const StateLayout &L = b.layout;
  int tensile = 0;
  std::vector<double> u = test::disordered_state(
      b.init.state, L, 0.1, 11, [&](double *ui, std::mt19937 &rng, std::uniform_real_distribution<double> &U) {
        ui[L.rho] = 8.93 * (1.0 + 0.05 * U(rng)); // tension and compression
        ui[L.s_rr] = 0.01 * U(rng);
        ui[L.s_zz] = 0.01 * U(rng);
        ui[L.s_rz] = 0.01 * U(rng);
        ui[L.e] = 1e-3 * (1.0 + U(rng));
        ui[L.dmg] = 0.5 * (1.0 + U(rng));
        tensile += ui[L.rho] < 8.93;
      });
  std::vector<double> f(u.size());
  REQUIRE(tensile > 10);
  SphModel model(b.opt, L, b.materials, b.init.constants);
  model.rhs(u.data(), f.data());
  const test::Balance with = test::balance(L, b.init.constants.mass, u.data(), f.data());
  CHECK(std::abs(with.momentum) < 1e-13 * with.momentum_scale);
  // The artificial stress changes the force: the test sees it.
  PhysicsOptions off = b.opt;
  off.artificial_stress = 0.0;
  SphModel plain(off, L, b.materials, b.init.constants);
  std::vector<double> g(u.size());
  plain.rhs(u.data(), g.data());
  double diff = 0;
  for (size_t k = 0; k < u.size(); ++k) diff = std::max(diff, std::abs(f[k] - g[k]));
  CHECK(diff > 1e-6);
  const test::Balance without = test::balance(L, b.init.constants.mass, u.data(), g.data());
  CHECK(std::abs(without.power) < 1e-12 * without.power_scale);
}
