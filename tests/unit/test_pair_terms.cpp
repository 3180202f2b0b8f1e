// One pair, one particle: the pair terms of physics/pair_terms.hpp as the
// sweep bodies (physics/interactions.hpp) sum them, checked on their own.
//   - the force of a pair is antisymmetric (every component in Cartesian
//     geometries; the axial one in RZ, where the radial part carries the
//     hoop terms) and the pair conserves energy, viscosity and heat flux
//     included, gas and solid;
//   - the viscous heating is split equally between the two sides;
//   - the self term (j = i) of a lone ring is the hoop self-force of eqs.
//     (24)-(25), and its continuity rate is the time derivative of the
//     ring's own summation density (finite differences of the exact
//     Bessel functions).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>

#include "kernel/ring_bessel.hpp"
#include "physics/geometry.hpp"
#include "physics/interactions.hpp"

using namespace csph;

namespace {

PhysicsOptions options(Geometry g, double h)
{
  PhysicsOptions o;
  o.geometry = g;
  o.h = h;
  o.alpha = 1.5;
  o.beta = 2.5;
  o.g1 = 0.3;
  o.g2 = 0.7;
  return o;
}

kernel::PairKernel kernel_of(const PhysicsOptions &o)
{
  return kernel::PairKernel{kernel_normalisation(o.geometry, o.h), 1.0 / (o.h * o.h),
                            is_cylindrical(o.geometry) ? &kernel::ring_table() : nullptr, false};
}

// Two gas particles approaching each other (so that mu < 0 and the
// viscosity acts), with different energies (so that heat flows).
template <class Geo> struct GasPair {
  using Body = GasBody<Geo, true>;
  using P = typename Body::template P<double>;
  using T = typename Body::template Terms<double>;
  P I{}, J{};
  T ti{}, tj{};
  double q2 = 0.0;
  GasPair(const PhysicsOptions &o, std::mt19937 &rng)
  {
    std::uniform_real_distribution<double> U(-1.0, 1.0);
    const double h = o.h;
    for (int d = 0; d < Geo::dim; ++d) {
      I.x[d] = (Geo::ring && d == 0 ? 2.0 : 0.0) * h + 0.3 * h * U(rng);
      J.x[d] = I.x[d] + 0.8 * h * U(rng);
      I.v[d] = 0.2 * U(rng);
      J.v[d] = 0.2 * U(rng);
      q2 += (I.x[d] - J.x[d]) * (I.x[d] - J.x[d]);
    }
    for (int d = 0; d < Geo::dim; ++d) { // make them approach: U_ij . x_ij < 0
      I.v[d] -= 0.5 * (I.x[d] - J.x[d]);
      J.v[d] += 0.5 * (I.x[d] - J.x[d]);
    }
    I.m = 1.3, J.m = 0.7;
    I.rho = 1.1, J.rho = 0.9;
    I.c = 0.8, J.c = 1.2;
    I.sig = 0.4 / (I.rho * I.rho), J.sig = 0.6 / (J.rho * J.rho);
    I.e = 1.5, J.e = 0.5;
    const double r[2] = {I.x[0], J.x[0]};
    double W, q1, b;
    kernel_of(o).template operator()<Geo::ring>(q2, 0, 1, r, W, q1, b);
    Body::template terms<double, true, true>(I, J, q2, W, q1, pair::Coefficients::of(o), ti, tj);
    if (!(ti.negmu > 0.0)) { // receding in the ring average (the axis term): reverse the motion
      for (int d = 0; d < Geo::dim; ++d) I.v[d] = -I.v[d], J.v[d] = -J.v[d];
      Body::template terms<double, true, true>(I, J, q2, W, q1, pair::Coefficients::of(o), ti, tj);
    }
  }
  // What the pair adds to m (v.a + de/dt) of one side (de as the body's finish writes it).
  static double power(const P &A, const T &t, double two_h2)
  {
    double va = 0.0;
    for (int d = 0; d < Geo::dim; ++d) va += A.v[d] * t.acc[d];
    return A.m * (va - A.sig * two_h2 * t.dsum - t.visc - t.heat);
  }
};

template <class Geo> void check_gas_pair(std::mt19937 &rng)
{
  const PhysicsOptions o = options(Geo::kind, 0.5);
  const double two_h2 = 2.0 / (o.h * o.h);
  for (int trial = 0; trial < 20; ++trial) {
    const GasPair<Geo> p(o, rng);
    INFO(geometry_name(Geo::kind) << " trial " << trial);
    REQUIRE(p.ti.negmu > 0.0); // the viscosity acts
    // Momentum: m_i a_i = -m_j a_j (axial only in the ring geometries).
    for (int d = Geo::ring ? 1 : 0; d < Geo::dim; ++d) {
      const double fi = p.I.m * p.ti.acc[d], fj = p.J.m * p.tj.acc[d];
      CHECK(std::abs(fi + fj) <= 1e-14 * std::abs(fi));
      CHECK(fi != 0.0);
    }
    // The viscous heating and the heat flux: equal and opposite shares.
    CHECK(std::abs(p.I.m * p.ti.visc - p.J.m * p.tj.visc) <= 1e-14 * std::abs(p.I.m * p.ti.visc));
    CHECK(p.ti.visc != 0.0);
    CHECK(std::abs(p.I.m * p.ti.heat + p.J.m * p.tj.heat) <= 1e-14 * std::abs(p.I.m * p.ti.heat));
    CHECK(p.ti.heat > 0.0); // heat leaves the hotter particle i: de_i = ... - heat
    // Energy: kinetic + internal of the pair unchanged.
    const double Pi = GasPair<Geo>::power(p.I, p.ti, two_h2), Pj = GasPair<Geo>::power(p.J, p.tj, two_h2);
    CHECK(std::abs(Pi + Pj) <= 1e-13 * (std::abs(Pi) + std::abs(Pj) + std::abs(p.I.m * p.ti.visc)));
  }
}

} // namespace

TEST_CASE("a gas pair: antisymmetric force, equal viscous heating, opposite heat flux, energy conserved",
          "[sph][pair]")
{
  std::mt19937 rng(7);
  check_gas_pair<Rz>(rng);
  check_gas_pair<Cyl1d>(rng);
  check_gas_pair<Planar2d>(rng);
  check_gas_pair<Cart3d>(rng);
}

TEST_CASE("a solid pair: antisymmetric axial force and energy conserved with the whole stress tensor", "[sph][pair][strength]")
{
  using Body = SolidBody<true>;
  const PhysicsOptions o = options(Geometry::rz, 0.5);
  const pair::Coefficients K = pair::Coefficients::of(o);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    INFO("trial " << trial);
    Body::P I{}, J{};
    I.x[0] = 1.0 + 0.3 * U(rng), I.x[1] = 0.2 * U(rng);
    J.x[0] = I.x[0] + 0.4 * U(rng), J.x[1] = I.x[1] + 0.4 * U(rng);
    for (int d = 0; d < 2; ++d) {
      I.v[d] = 0.1 * U(rng) - 0.5 * (I.x[d] - J.x[d]);
      J.v[d] = 0.1 * U(rng) + 0.5 * (I.x[d] - J.x[d]);
    }
    I.m = 1.3, J.m = 0.7, I.rho = 8.9, J.rho = 9.0, I.c = 0.45, J.c = 0.5, I.e = 0.02, J.e = 0.01;
    I.vol = I.m / I.rho, J.vol = J.m / J.rho;
    auto stress = [&](Body::P &A) { // sigma / rho^2 with a deviator of 10% of the pressure
      const double p = 0.1, srr = 0.01 * U(rng), szz = 0.01 * U(rng), srz = 0.01 * U(rng), stt = -(srr + szz);
      const double ir2 = 1.0 / (A.rho * A.rho);
      A.s = pair::Stress{A.x[0], (p - srr) * ir2, (p - szz) * ir2, -srz * ir2, (p - stt) * ir2};
    };
    stress(I);
    stress(J);
    const double q2 = (I.x[0] - J.x[0]) * (I.x[0] - J.x[0]) + (I.x[1] - J.x[1]) * (I.x[1] - J.x[1]);
    const double r[2] = {I.x[0], J.x[0]};
    double W, q1, b;
    kernel_of(o).operator()<true>(q2, 0, 1, r, W, q1, b);
    double ai[Body::kStride] = {}, aj[Body::kStride] = {};
    Body::interact<true, true, false>(I, J, q2, W, q1, b, K, ai, aj);
    if (!(ai[Body::kMu] > 0.0)) { // receding in the ring average: reverse the motion
      for (int d = 0; d < 2; ++d) I.v[d] = -I.v[d], J.v[d] = -J.v[d];
      std::fill(ai, ai + Body::kStride, 0.0);
      std::fill(aj, aj + Body::kStride, 0.0);
      Body::interact<true, true, false>(I, J, q2, W, q1, b, K, ai, aj);
    }
    REQUIRE(ai[Body::kMu] > 0.0);
    CHECK(std::abs(I.m * ai[1] + J.m * aj[1]) <= 1e-14 * std::abs(I.m * ai[1]));
    // m (v.a + de/dt) summed over the pair, de as SolidBody::finish writes it.
    auto power = [&](const Body::P &A, const double *a) {
      const double D_rr = K.two_h2 * a[Body::kDrr], D_zz = K.two_h2 * a[Body::kDzz], D_tt = K.two_h2 * a[Body::kDtt],
                   D_rz = K.one_h2 * a[Body::kDrz];
      const double de = pair::solid_energy_rate(A.s, D_rr, D_zz, D_tt, D_rz, a[Body::kVisc], a[Body::kHeat]);
      return A.m * (A.v[0] * a[0] + A.v[1] * a[1] + de);
    };
    const double Pi = power(I, ai), Pj = power(J, aj);
    CHECK(std::abs(Pi + Pj) <= 1e-13 * (std::abs(Pi) + std::abs(Pj)));
  }
}

TEST_CASE("the self term of a lone ring is the hoop self-force, and its continuity rate is d(m W_ii)/dt", "[sph][pair]")
{
  const double h = 0.5, m = 2.0, rho = 1.2, p = 0.7, vr = 0.3;
  PhysicsOptions o = options(Geometry::rz, h);
  o.g1 = o.g2 = 0.0;
  for (double r : {0.05, 0.3, 1.0, 4.0}) {
    INFO("r = " << r);
    // The ring's own kernel from the exact Bessel functions (Boost.Math).
    auto W_self = [&](double rr) {
      return kernel_normalisation(Geometry::rz, h) * kernel::ring_factors_exact(2.0 * rr * rr / (h * h)).i0e;
    };
    const double q1 = kernel::ring_factors_exact(2.0 * r * r / (h * h)).q1;
    GasBody<Rz, false> body;
    const double x0[1] = {r}, x1[1] = {0.0}, v0[1] = {vr}, v1[1] = {0.0}, mm[1] = {m}, cc[1] = {1.0}, rr[1] = {rho},
                 ee[1] = {1.0}, ss[1] = {p / (rho * rho)};
    body.x[0] = x0, body.x[1] = x1, body.v[0] = v0, body.v[1] = v1, body.m = mm;
    body.kern = kernel_of(o);
    body.c = cc, body.rho = rr, body.e = ee, body.sig = ss;
    body.k_ = pair::Coefficients::of(o);
    double a[GasBody<Rz, false>::kStride];
    body.init(0, a);
    // Eqs. (24)-(25) with j = i: a_r = (2/h^2) m W_ii (2 P/rho^2) r (1 - I1/I0), outward; a_z = 0.
    const double hoop = 2.0 / (h * h) * m * W_self(r) * 2.0 * p / (rho * rho) * r * q1;
    CHECK(a[0] == Approx(hoop).epsilon(1e-13));
    CHECK(a[0] > 0.0);
    CHECK(a[1] == 0.0);
    // drho/dt = -(2/h^2) a[kD] must be d(m W_ii(r))/dt = m W_ii'(r) v_r (central differences).
    const double dr = 1e-5 * std::max(r, h);
    const double rate = m * (W_self(r + dr) - W_self(r - dr)) / (2.0 * dr) * vr;
    CHECK(-2.0 / (h * h) * a[GasBody<Rz, false>::kD] == Approx(rate).epsilon(1e-8));
    // Without the hoop self-force the ring's own force is gone (the rest stays).
    body.k_.hoop = false;
    double b[GasBody<Rz, false>::kStride];
    body.init(0, b);
    CHECK(b[0] == 0.0);
    CHECK(b[GasBody<Rz, false>::kD] == a[GasBody<Rz, false>::kD]);
  }
}
