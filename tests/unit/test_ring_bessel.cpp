// Tests of the ring-kernel Bessel factors (src/kernel/ring_bessel.*):
// Petschek & Libersky (1993) eqs. (12)-(16) and the derivative identities
// (19)-(23), checked against Boost.Math, the Hankel expansion, direct
// theta-quadrature of the ring integrals, and finite differences.
#include <catch2/catch.hpp>

#include "kernel/ring_bessel.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <vector>

#include <boost/math/special_functions/bessel.hpp>

using namespace csph::kernel;

namespace {

constexpr double kPi = 3.141592653589793238462643383279502884;

std::array<double, 4> orders(const ScaledBessel &s)
{
  return {s.i0e, s.i1e, s.i2e, s.i3e};
}

double relative_error(double approx, double exact)
{
  return std::fabs(approx - exact) / std::fabs(exact);
}

// Mean over theta in [0, 2 pi) of f by the trapezoid rule, i.e.
// (1/2pi) Int f dtheta. For a smooth periodic f this converges
// geometrically; the integrands here, e^{xi (cos - 1)} times trig
// polynomials, need N >> sqrt(xi): 4096 points leave aliasing terms of order
// e^{-N^2/(2 xi)} (negligible at xi = 3000). The nodes run over
// [-pi, pi), so that those near theta = 0, where the integrand peaks, are
// not degraded by the rounding of 2 pi. The sum is kept in long double and
// the mean of |f| is returned too, to scale the round-off allowance.
struct Quadrature {
  double mean, mean_abs;
};

Quadrature theta_average(const std::function<double(double)> &f)
{
  constexpr int kPoints = 4096;
  long double sum = 0, sum_abs = 0;
  for (int k = -kPoints / 2; k < kPoints / 2; ++k) {
    const double v = f(2 * kPi * k / kPoints);
    sum += v;
    sum_abs += std::fabs(v);
  }
  return {double(sum / kPoints), double(sum_abs / kPoints)};
}

// First derivative by a 4th-order finite-difference stencil: centred, or
// forward where the centred one would step below lower_limit (r = 0).
double derivative(const std::function<double(double)> &f, double x,
                  double step, double lower_limit)
{
  if (x - 2 * step >= lower_limit)
    return (f(x - 2 * step) - 8 * f(x - step) + 8 * f(x + step) -
            f(x + 2 * step)) /
           (12 * step);
  return (-25 * f(x) + 48 * f(x + step) - 36 * f(x + 2 * step) +
          16 * f(x + 3 * step) - 3 * f(x + 4 * step)) /
         (12 * step);
}

// Hankel coefficients c_k(n) = (-1)^k prod_{m=1..k} (4n^2 - (2m-1)^2)/(k! 8^k),
// written out independently of the implementation's recurrence.
double hankel_coefficient(int n, int k)
{
  double c = 1;
  for (int m = 1; m <= k; ++m)
    c *= -(4.0 * n * n - (2.0 * m - 1) * (2.0 * m - 1)) / (8.0 * m);
  return c;
}

} // namespace

TEST_CASE("scaled_bessel_exact matches Boost.Math on [0, 700]", "[kernel]")
{
  std::vector<double> xs = {0.0, 1e-300, 1e-100, 1e-10, 1e-6, 1e-3, 0.1,
                            0.5, 1.0, 2.0, 7.75, 10.0, 699.0, 700.0};
  // The crossover from Boost.Math to the Hankel series (x = 25) and around.
  for (double x : {20.0, 24.0, 24.9, 24.99, 25.0, 25.01, 25.1, 26.0, 30.0}) {
    xs.push_back(x);
    xs.push_back(std::nextafter(x, 0.0));
    xs.push_back(std::nextafter(x, 1e9));
  }
  for (int i = 0; i <= 400; ++i) // log-spaced 1e-10 .. 700
    xs.push_back(1e-10 * std::pow(7e12, i / 400.0));
  for (int i = 0; i <= 1400; ++i) // linear, step 0.5
    xs.push_back(0.5 * i + 0.123);

  // Boost's double result times exp(-x) carries a few ulp (largest deviation
  // seen: 3.5e-16); tolerance 4e-15 relative, with an absolute floor only for
  // the exact zeros at x = 0.
  constexpr double kRelTol = 4e-15;
  std::array<double, 4> worst{};
  std::array<double, 4> worst_x{};
  double worst_ratio3 = 0;
  for (double x : xs) {
    const auto got = orders(scaled_bessel_exact(x));
    for (int n = 0; n < 4; ++n) {
      const double ref = boost::math::cyl_bessel_i(n, x) * std::exp(-x);
      const double err = std::fabs(got[n] - ref) / (std::fabs(ref) + 1e-300);
      if (err > worst[n]) {
        worst[n] = err;
        worst_x[n] = x;
      }
    }
    if (x > 0) {
      const double ref3 =
          boost::math::cyl_bessel_i(3, x) / boost::math::cyl_bessel_i(0, x);
      if (ref3 > 1e-300)
        worst_ratio3 =
            std::max(worst_ratio3, relative_error(ratio_i3_i0_exact(x), ref3));
    }
  }
  for (int n = 0; n < 4; ++n) {
    CAPTURE(n, worst_x[n]);
    CHECK(worst[n] <= kRelTol);
  }
  CHECK(worst_ratio3 <= kRelTol);

  // Spot values of the near-axis series: I2(x) ~ x^2/8, I3(x) ~ x^3/48.
  const ScaledBessel tiny = scaled_bessel_exact(1e-10);
  CHECK(relative_error(tiny.i2e, 1.25e-21 * (1 - 1e-10)) <= 4e-15);
  CHECK(relative_error(tiny.i3e, 1e-30 / 48 * (1 - 1e-10)) <= 4e-15);
}

TEST_CASE("scaled Bessel functions and ratios follow the Hankel expansion "
          "beyond 700",
          "[kernel]")
{
  for (double x : {1e3, 1e5, 1e8, 1e300}) {
    CAPTURE(x);
    const auto got = orders(scaled_bessel_exact(x));
    // I_n^e(x) sqrt(2 pi x) = sum_{k<=3} c_k(n) x^-k + remainder ~ c_4 x^-4.
    for (int n = 0; n < 4; ++n) {
      CAPTURE(n);
      double series = 0;
      for (int k = 3; k >= 0; --k)
        series = series / x + hankel_coefficient(n, k);
      const double remainder = std::fabs(hankel_coefficient(n, 4)) / std::pow(x, 4);
      CHECK(std::fabs(got[n] * std::sqrt(2 * kPi * x) - series) <=
            2 * remainder + 1e-15);
    }

    // I1/I0 = 1 - 1/(2x) - 1/(8x^2) - 1/(8x^3) + O(x^-4).
    const RingFactors f = ring_factors_exact(x);
    const double ratio_2 = 1 - 1 / (2 * x) - 1 / (8 * x * x);
    CHECK(std::fabs(got[1] / got[0] - ratio_2) <= 0.25 / (x * x * x) + 4e-16);
    CHECK(std::fabs((1 - f.q1) - ratio_2) <= 0.25 / (x * x * x) + 4e-16);
    // q1 = 1/(2x) + 1/(8x^2) + O(x^-3), relative remainder 1/(4x^2): at
    // 1e8 and 1e300 this demands full precision of the tiny difference.
    const double q1_2 = 1 / (2 * x) + 1 / (8 * x * x);
    CHECK(relative_error(f.q1, q1_2) <= 0.5 / (x * x) + 4e-16);
    // b = I1/(x I0), the same expansion divided by x.
    CHECK(relative_error(f.b, ratio_2 / x) <= 0.25 / (x * x * x) + 4e-16);
    CHECK(relative_error(f.i0e, got[0]) <= 4e-16);
    // I3/I0 = 1 - 9/(2x) + 63/(8x^2) + O(x^-3) (the x^-3 term is ~4/x^3).
    CHECK(std::fabs(ratio_i3_i0_exact(x) - (1 - 4.5 / x + 7.875 / (x * x))) <=
          8 / (x * x * x) + 4e-16);
  }
}

TEST_CASE("Bessel functions and the ring integrals (13)-(16) match "
          "theta quadrature",
          "[kernel]")
{
  // W / G = e^{-xi} e^{xi cos theta} = e^{xi (cos theta - 1)} (eq. 11), so
  // W_c / G = i0e (eq. 12) and dW/dtheta = -xi sin(theta) W. The exponent is
  // evaluated as -2 xi sin^2(theta/2): cos(theta) - 1 would cancel near
  // theta = 0, where the integrand is concentrated for large xi.
  auto exponent = [](double xi, double t) {
    const double s = std::sin(t / 2);
    return -2 * xi * s * s;
  };
  for (double xi : {0.0, 1e-6, 0.1, 1.0, 5.0, 30.0, 200.0, 3000.0}) {
    CAPTURE(xi);
    auto w = [&](double t) { return std::exp(exponent(xi, t)); };
    auto dw_dtheta = [xi, &w](double t) { return -xi * std::sin(t) * w(t); };
    // The analytic dW/dtheta (and its sign, which fixes those of (15)-(16))
    // against a finite difference of W.
    for (double t : {0.3, 1.7, 4.0}) {
      const double step = 1e-4 / std::sqrt(1 + xi);
      const double fd = derivative(w, t, step, -10.0);
      // 4th-order truncation is negligible; round-off ~ eps W / step.
      CHECK(std::fabs(fd - dw_dtheta(t)) <=
            1e-8 * std::fabs(dw_dtheta(t)) + 2e-15 * w(t) / step);
    }

    const auto bessel = orders(scaled_bessel_exact(xi));
    const RingFactors f = ring_factors_exact(xi);
    const double i3_over_i0 = ratio_i3_i0_exact(xi);
    // Allowance: 4e-15 relative, plus round-off of the sum (~2 ulp of the
    // mean |integrand|) and of the terms that cancel in the exact expression,
    // if any. The largest deviation seen is 1/3 of this.
    auto close = [](const Quadrature &q, double exact, double cancelling = 0) {
      return std::fabs(q.mean - exact) <=
             4e-15 * std::fabs(exact) + 4e-16 * (q.mean_abs + cancelling);
    };

    // I_n^e(xi) = (1/2pi) Int e^{xi(cos t - 1)} cos(n t) dt. For n >= 1
    // expm1 replaces exp (the mean of cos(n t) is zero), so that the small
    // values near the axis (I3^e(1e-6) ~ 2e-20) keep some relative accuracy.
    for (int n = 0; n < 4; ++n) {
      CAPTURE(n);
      const Quadrature q = theta_average([&](double t) {
        const double y = exponent(xi, t);
        return (n == 0 ? std::exp(y) : std::expm1(y)) * std::cos(n * t);
      });
      CHECK(close(q, bessel[n]));
    }

    // (13): (1/2pi) Int W cos = W_c I1/I0.
    CHECK(close(theta_average([&](double t) { return w(t) * std::cos(t); }),
                f.i0e * (1 - f.q1)));
    // (14): (1/2pi) Int W cos^2 = W_c (I0 + I2)/(2 I0) = W_c (1 - b).
    CHECK(close(theta_average([&](double t) {
                  return w(t) * std::cos(t) * std::cos(t);
                }),
                f.i0e * (1 - f.b)));
    // (14) once more with I2 itself, closing the loop b = (I0 - I2)/(2 I0).
    CHECK(close(theta_average([&](double t) {
                  return w(t) * std::cos(t) * std::cos(t);
                }),
                (bessel[0] + bessel[2]) / 2));
    // (15): (1/2pi) Int dW/dtheta sin = -xi W_c (I0 - I2)/(2 I0) = -xi W_c b.
    CHECK(close(theta_average([&](double t) {
                  return dw_dtheta(t) * std::sin(t);
                }),
                -xi * f.i0e * f.b));
    // (16): (1/2pi) Int dW/dtheta sin cos = -xi W_c (I1 - I3)/(4 I0).
    CHECK(close(theta_average([&](double t) {
                  return dw_dtheta(t) * std::sin(t) * std::cos(t);
                }),
                -xi * f.i0e * ((1 - f.q1) - i3_over_i0) / 4,
                xi * f.i0e * ((1 - f.q1) + i3_over_i0) / 4));
  }
}

TEST_CASE("derivative identities (19)-(23) match finite differences",
          "[kernel]")
{
  struct Pair {
    double ri, rj, dz, h; // dz = z_i - z_j
  };
  const double h = 0.37;
  const std::vector<Pair> pairs = {
      {0.0, 0.7 * h, 0.3 * h, h},               // i on the axis
      {1e-3 * h, 0.5 * h, -0.2 * h, h},         // i next to the axis
      {0.8 * h, 0.0, 0.1 * h, h},               // j on the axis
      {1.3 * h, 0.9 * h, 0.4 * h, h},           // xi ~ 2
      {12.0 * h, 13.0 * h, -0.5 * h, h},        // xi ~ 300
      {1000.0 * h, 1000.7 * h, 0.2 * h, h},     // far out, xi ~ 2e6
      {1000.0 * h, 1000.0 * h, 0.0, h},         // self term at r/h = 1e3
      {2.5e-3, 2.7e-3, 1e-3, 2e-3},             // another h
  };
  for (const Pair &p : pairs) {
    CAPTURE(p.ri, p.rj, p.dz, p.h);
    const double h2 = p.h * p.h;
    // W_c(r_i, z_i) = exp(-((r_i-r_j)^2 + dz^2)/h^2) I0^e(2 r_i r_j/h^2)
    // (eq. 12, normalisation dropped) and the products of (21)-(23).
    auto kernel = [&](double ri, double dz, int which) {
      const RingFactors f = ring_factors_exact(2 * ri * p.rj / h2);
      const double wc =
          std::exp(-((ri - p.rj) * (ri - p.rj) + dz * dz) / h2) * f.i0e;
      if (which == 0)
        return wc;
      if (which == 1)
        return wc * (1 - f.q1);   // (I1/I0) W_c
      return wc * (1 - 2 * f.b);  // (I2/I0) W_c, I2/I0 = 1 - 2b
    };
    const RingFactors f = ring_factors_exact(2 * p.ri * p.rj / h2);
    const double wc = kernel(p.ri, p.dz, 0);
    const double i1 = 1 - f.q1;     // I1/I0
    const double i2 = 1 - 2 * f.b;  // I2/I0
    const double i3 = ratio_i3_i0_exact(2 * p.ri * p.rj / h2);

    const double rhs_r[3] = {
        -2 / h2 * (p.ri - p.rj * i1) * wc,                    // (19)
        -2 / h2 * (p.ri * i1 - 0.5 * p.rj * (1 + i2)) * wc,   // (21)
        -2 / h2 * (p.ri * i2 - p.rj * (i1 + i3) / 2) * wc,    // (23)
    };
    const double rhs_z[3] = {
        -2 / h2 * p.dz * wc,       // (20)
        -2 / h2 * p.dz * i1 * wc,  // (22)
        -2 / h2 * p.dz * i2 * wc,  // same form for I2/I0
    };
    const double step = 1e-3 * p.h;
    // 4th-order FD error ~1e-12 W_c/h; allow 1e-9 relative plus 1e-11 W_c/h
    // (needed where a derivative vanishes, e.g. d/dz at dz = 0).
    const double floor = 1e-11 * wc / p.h;
    for (int which = 0; which < 3; ++which) {
      CAPTURE(which);
      const double fd_r = derivative(
          [&](double ri) { return kernel(ri, p.dz, which); }, p.ri, step, 0.0);
      const double fd_z = derivative(
          [&](double dz) { return kernel(p.ri, dz, which); }, p.dz, step,
          -1e300);
      CHECK(std::fabs(fd_r - rhs_r[which]) <= 1e-9 * std::fabs(rhs_r[which]) + floor);
      CHECK(std::fabs(fd_z - rhs_z[which]) <= 1e-9 * std::fabs(rhs_z[which]) + floor);
    }
  }
}

TEST_CASE("RingTable reproduces ring_factors_exact on [0, 1e8] and at 1e12, "
          "1e300",
          "[kernel]")
{
  const RingTable &table = ring_table();
  CHECK(&table == &ring_table()); // one shared instance

  std::vector<double> xs;
  for (int i = 0; i <= 1100 * 64; ++i) // linear, step 1/64, past the switch
    xs.push_back(i / 64.0 + 1e-3);     // to the Hankel series at 1023
  for (int i = 0; i <= 20000; ++i)     // log-spaced 1e-12 .. 1e8
    xs.push_back(1e-12 * std::pow(1e20, i / 20000.0));
  for (int e = 0; e <= 10; ++e) // dyadic points of xi + 1, both sides
    for (int j = 0; j < 64; ++j) {
      const double x = std::ldexp(1.0 + j / 64.0, e) - 1.0;
      xs.push_back(x);
      xs.push_back(std::nextafter(x, 0.0));
      xs.push_back(std::nextafter(x, 1e9));
    }
  for (double x : {1022.5, 1023.0, 1023.5, 1024.0, 1e8, 1e12, 1e300})
    xs.push_back(x);

  // Achieved (degree 6 on 640 intervals): 3.9e-16 (q1 near xi = 7.3, i0e
  // at 7852), 2.6e-16 (b); bound = 5 x that.
  constexpr double kBound = 2e-15;
  std::array<double, 3> worst{};
  std::array<double, 3> worst_x{};
  for (double x : xs) {
    const RingFactors fast = table(x);
    const RingFactors ref = ring_factors_exact(x);
    const std::array<double, 3> err = {relative_error(fast.i0e, ref.i0e),
                                       relative_error(fast.q1, ref.q1),
                                       relative_error(fast.b, ref.b)};
    for (int f = 0; f < 3; ++f)
      if (!(err[f] <= worst[f])) { // also catches a NaN
        worst[f] = err[f];
        worst_x[f] = x;
      }
  }
  const char *names[3] = {"i0e", "q1", "b"};
  for (int f = 0; f < 3; ++f) {
    INFO(names[f] << ": max relative error " << worst[f] << " at xi = " << worst_x[f]);
    CHECK(worst[f] <= kBound);
  }

  // The figure measured at construction is of the same size.
  const double measured = table.measured_max_relative_error();
  const double sampled = *std::max_element(worst.begin(), worst.end());
  CAPTURE(measured, sampled);
  CHECK(measured > 0);
  CHECK(measured <= kBound);
  CHECK(measured <= 2 * sampled);
  CHECK(sampled <= 2 * measured);

  // The far end of the double range stays finite and positive.
  const RingFactors top = table(std::numeric_limits<double>::max());
  CHECK(std::isfinite(top.i0e));
  CHECK(top.i0e > 0);
  CHECK(top.q1 >= 0);
  CHECK(top.b >= 0);
}

TEST_CASE("ring factors take their axis limits at xi = 0", "[kernel]")
{
  // On the axis I0 = 1, I1 = I2 = I3 = 0 and I1/(xi I0) -> 1/2.
  const RingFactors exact = ring_factors_exact(0.0);
  CHECK(exact.i0e == 1.0);
  CHECK(exact.q1 == 1.0);
  CHECK(exact.b == 0.5);
  const RingFactors fast = ring_table()(0.0);
  CHECK(fast.i0e == 1.0);
  CHECK(fast.q1 == 1.0);
  CHECK(fast.b == 0.5);
  const ScaledBessel bessel = scaled_bessel_exact(0.0);
  CHECK(bessel.i0e == 1.0);
  CHECK(bessel.i1e == 0.0);
  CHECK(bessel.i2e == 0.0);
  CHECK(bessel.i3e == 0.0);
  CHECK(ratio_i3_i0_exact(0.0) == 0.0);

  // Just off the axis (and at the smallest subnormal): finite and equal to
  // the limits to 1e-15.
  for (double xi : {1e-300, std::numeric_limits<double>::denorm_min()}) {
    CAPTURE(xi);
    for (const RingFactors &f : {ring_factors_exact(xi), ring_table()(xi)}) {
      CHECK(std::isfinite(f.i0e));
      CHECK(std::isfinite(f.q1));
      CHECK(std::isfinite(f.b));
      CHECK(std::fabs(f.i0e - 1.0) <= 1e-15);
      CHECK(std::fabs(f.q1 - 1.0) <= 1e-15);
      CHECK(std::fabs(f.b - 0.5) <= 1e-15);
    }
  }

  // A slightly negative xi (round-off at r = 0) is read as the axis.
  const RingFactors negative = ring_table()(-1e-18);
  CHECK(negative.i0e == 1.0);
  CHECK(negative.q1 == 1.0);
  CHECK(negative.b == 0.5);
}
