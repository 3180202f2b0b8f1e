// Ring-integrated Gaussian kernel: the Bessel-function factors of
// Petschek & Libersky (1993), eqs. (12)-(16) and (19)-(23).
//
// Averaging the 3D Gaussian exp(-|x_i - x_j|^2/h^2) over the ring of torus j
// gives G * e^{-xi} I0(xi), G = exp(-((r_i-r_j)^2 + (z_i-z_j)^2)/h^2),
// xi = 2 r_i r_j / h^2 (eq. 12). The momentum, energy and strain-rate
// equations need, besides I0, the ratios I1/I0, I2/I0 (and I3/I0 for the
// derivative identities). They are carried here in forms that keep their
// precision at both ends: on the axis (xi = 0) and far from it (xi -> 1e8 and
// beyond, where I0 itself overflows a double near xi ~ 713).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <type_traits>
#if defined(__SSE4_1__)
#include <smmintrin.h>
#endif

namespace csph::kernel {

// Exponentially scaled modified Bessel functions I_n^e(x) = e^{-x} I_n(x).
struct ScaledBessel {
  double i0e, i1e, i2e, i3e;
};

// Reference evaluation, relative error ~1e-16 (one rounding of a long double
// result) for 0 <= x <= 1e300: power series for x < 1 (so I2, I3 are exact to
// the last bit near the axis; no recurrence anywhere), Boost.Math times e^{-x}
// up to the crossover x = 25, the Hankel asymptotic series above it.
ScaledBessel scaled_bessel_exact(double x);

// What the SPH pair loop needs of xi = 2 r_i r_j / h^2.
struct RingFactors {
  double i0e; // e^{-xi} I0(xi): W_c = norm * G * i0e
  double q1;  // 1 - I1/I0, accurate also where it is tiny (xi large)
  double b;   // (I0 - I2)/(2 I0) = I1/(xi I0): the ring average of sin^2(theta)
              // weighted by the kernel; -> 1/2 on the axis, ~1/xi far from it
};

// Reference ring factors, same evaluation as scaled_bessel_exact (slow:
// ~0.3 us, long double Boost.Math inside); q1 from the difference of the
// Hankel coefficients for xi >= 25, b from the series of I1/xi near 0.
RingFactors ring_factors_exact(double xi);

// I3/I0, needed only by the identities (15)-(16), (23); not on the hot path.
double ratio_i3_i0_exact(double xi);

// Fast ring factors: piecewise polynomial (Chebyshev-interpolated) tables on
// [0, xi_asymptotic) and a truncated Hankel series beyond. Built once (~30 ms,
// mostly the error measurement); thread-safe to read. operator() is inline
// (below): it sits in the SPH pair loop.
class RingTable {
public:
  RingTable();
  RingFactors operator()(double xi) const;
  // The same for xi[0..n), into i0e[], q1[], b[]: bit for bit what
  // operator() gives for each xi (the same operations, two at a time in SSE
  // registers where both lie in the same region).
  void evaluate(int n, const double *xi, double *i0e, double *q1, double *b) const;
  // Largest relative error against ring_factors_exact, measured at build
  // time over a dense sample of [0, 1e8] and decades up to 1e300 (csph
  // prints it at start-up).
  double measured_max_relative_error() const { return max_rel_error_; }

private:
  // Table region. With u = xi + 1, every octave [2^e, 2^(e+1)) of u is cut
  // into 2^kSplitBits equal intervals, so an interval's width is 1/64 of its
  // distance from xi = -1: fine near the axis (q1 and b have poles at the
  // zeros of I0, xi = +-2.405i, +-5.520i, ...), coarse far from it where the
  // factors vary like powers of xi. The interval index is read off the
  // exponent and leading mantissa bits of u, without a search. Degree 6 on
  // 640 intervals (118 KB) gives ~4e-16 (degree 8 on 160 intervals gave
  // 1.2e-15 and costs 16% more per evaluation in the SPH pair loop, where
  // the evaluation is latency-bound); see measured_max_relative_error().
  static constexpr int kSplitBits = 6;
  static constexpr int kOctaves = 10; // table for u < 2^10, i.e. xi < 1023
  static constexpr int kIntervals = kOctaves << kSplitBits;
  static constexpr int kDegree = 6; // polynomial degree per interval (even)
  static constexpr double kUAsymptotic = double(1 << kOctaves);
  // Hankel region xi >= 1023: sqrt(xi) i0e and xi q1 as polynomials in 1/xi.
  static constexpr int kHankelTerms = 7;

  struct Interval {
    double lower;     // left end in xi
    double inv_width; // s = (xi - lower) * inv_width in [0, 1)
    // Monomial coefficients in s, [power][factor], factor = i0e, q1, b.
    double coeff[kDegree + 1][3];
  };
  Interval intervals_[kIntervals];
  double hankel_i0e_[kHankelTerms]; // sqrt(xi) i0e = sum_k c_k xi^-k
  double hankel_q1_[kHankelTerms];  // xi q1 = sum_k c_k xi^-k
  double max_rel_error_ = 0.0;

  void build();
  double measure_error() const;
};

// The table shared by every RHS evaluation (built on first use).
const RingTable &ring_table();

// ---------------------------------------------------------------------------
// Hot path: one interval lookup and a polynomial evaluation of the three
// factors in lock-step (table region), or one division, one sqrt and two short Horner
// sums (Hankel region). Branches: the region test only. xi must be >= 0
// (a negative xi, e.g. from round-off at r = 0, is treated as the axis).
inline RingFactors RingTable::operator()(double xi) const
{
  xi = std::max(xi, 0.0); // branch-free (maxsd); a NaN stays NaN
  const double u = xi + 1.0;
  if (u < kUAsymptotic) {
    std::uint64_t bits;
    std::memcpy(&bits, &u, sizeof bits);
    constexpr int kShift = 52 - kSplitBits; // keep exponent + kSplitBits bits
    constexpr std::uint64_t kOneBits = 0x3FF0000000000000ull; // bits of 1.0
    const Interval &iv =
        intervals_[(bits >> kShift) - (kOneBits >> kShift)];
    const double s = (xi - iv.lower) * iv.inv_width;
    // p(s) = E(s^2) + s O(s^2): two Horner chains of half the length (the
    // evaluation is latency-bound), each run for the three factors at once.
    static_assert(kDegree % 2 == 0, "the even/odd split assumes an even degree");
    const double y = s * s;
    double even[3], odd[3];
    for (int f = 0; f < 3; ++f) {
      even[f] = iv.coeff[kDegree][f];
      odd[f] = iv.coeff[kDegree - 1][f];
    }
    for (int k = kDegree - 2; k >= 2; k -= 2)
      for (int f = 0; f < 3; ++f) {
        even[f] = even[f] * y + iv.coeff[k][f];
        odd[f] = odd[f] * y + iv.coeff[k - 1][f];
      }
    double p[3];
    for (int f = 0; f < 3; ++f)
      p[f] = (even[f] * y + iv.coeff[0][f]) + s * odd[f];
    return {p[0], p[1], p[2]};
  }
  const double t = 1.0 / xi;
  double a = hankel_i0e_[kHankelTerms - 1];
  double q = hankel_q1_[kHankelTerms - 1];
  for (int k = kHankelTerms - 2; k >= 0; --k) {
    a = a * t + hankel_i0e_[k];
    q = q * t + hankel_q1_[k];
  }
  const double q1 = q * t;
  // b = I1/(xi I0) = (1 - q1)/xi: no cancellation, 1 - q1 is near 1 here.
  return {a * std::sqrt(t), q1, (1.0 - q1) * t};
}

inline void RingTable::evaluate(int n, const double *xi, double *i0e, double *q1, double *b) const
{
  int t = 0;
#if defined(__SSE4_1__)
  // Lane-wise the same IEEE operations in the same order as operator()
  // (no contraction into FMA on the target, x86-64-v2): the same bits.
  // G groups of two lanes advance together (the Horner chains are long:
  // interleaving them hides their latency).
  const __m128d zero = _mm_setzero_pd(), one = _mm_set1_pd(1.0), limit = _mm_set1_pd(kUAsymptotic);
  constexpr int kShift = 52 - kSplitBits;
  constexpr std::uint64_t kOneBits = 0x3FF0000000000000ull;
  auto pair = [](const double &a, const double &c) { return _mm_loadh_pd(_mm_load_sd(&a), &c); };
  auto table = [&](auto G, const __m128d *x, int at) {
    constexpr int g = decltype(G)::value;
    const Interval *ia[g], *ib[g];
    __m128d s[g], y[g], even[g][3], odd[g][3];
    for (int q = 0; q < g; ++q) {
      const __m128i bits = _mm_castpd_si128(_mm_add_pd(x[q], one));
      ia[q] = &intervals_[(std::uint64_t(_mm_cvtsi128_si64(bits)) >> kShift) - (kOneBits >> kShift)];
      ib[q] = &intervals_[(std::uint64_t(_mm_extract_epi64(bits, 1)) >> kShift) - (kOneBits >> kShift)];
      s[q] = _mm_mul_pd(_mm_sub_pd(x[q], pair(ia[q]->lower, ib[q]->lower)), pair(ia[q]->inv_width, ib[q]->inv_width));
      y[q] = _mm_mul_pd(s[q], s[q]);
      for (int f = 0; f < 3; ++f) {
        even[q][f] = pair(ia[q]->coeff[kDegree][f], ib[q]->coeff[kDegree][f]);
        odd[q][f] = pair(ia[q]->coeff[kDegree - 1][f], ib[q]->coeff[kDegree - 1][f]);
      }
    }
    for (int k = kDegree - 2; k >= 2; k -= 2)
      for (int q = 0; q < g; ++q)
        for (int f = 0; f < 3; ++f) {
          even[q][f] = _mm_add_pd(_mm_mul_pd(even[q][f], y[q]), pair(ia[q]->coeff[k][f], ib[q]->coeff[k][f]));
          odd[q][f] = _mm_add_pd(_mm_mul_pd(odd[q][f], y[q]), pair(ia[q]->coeff[k - 1][f], ib[q]->coeff[k - 1][f]));
        }
    for (int q = 0; q < g; ++q) {
      double *out[3] = {i0e, q1, b};
      for (int f = 0; f < 3; ++f)
        _mm_storeu_pd(out[f] + at + 2 * q,
                      _mm_add_pd(_mm_add_pd(_mm_mul_pd(even[q][f], y[q]), pair(ia[q]->coeff[0][f], ib[q]->coeff[0][f])),
                                 _mm_mul_pd(s[q], odd[q][f])));
    }
  };
  auto hankel = [&](auto G, const __m128d *x, int at) {
    constexpr int g = decltype(G)::value;
    __m128d r[g], a[g], q[g];
    for (int u = 0; u < g; ++u) {
      r[u] = _mm_div_pd(one, x[u]);
      a[u] = _mm_set1_pd(hankel_i0e_[kHankelTerms - 1]);
      q[u] = _mm_set1_pd(hankel_q1_[kHankelTerms - 1]);
    }
    for (int k = kHankelTerms - 2; k >= 0; --k)
      for (int u = 0; u < g; ++u) {
        a[u] = _mm_add_pd(_mm_mul_pd(a[u], r[u]), _mm_set1_pd(hankel_i0e_[k]));
        q[u] = _mm_add_pd(_mm_mul_pd(q[u], r[u]), _mm_set1_pd(hankel_q1_[k]));
      }
    for (int u = 0; u < g; ++u) {
      const __m128d qq = _mm_mul_pd(q[u], r[u]);
      _mm_storeu_pd(i0e + at + 2 * u, _mm_mul_pd(a[u], _mm_sqrt_pd(r[u])));
      _mm_storeu_pd(q1 + at + 2 * u, qq);
      _mm_storeu_pd(b + at + 2 * u, _mm_mul_pd(_mm_sub_pd(one, qq), r[u]));
    }
  };
  auto scalar = [&](int l) {
    const RingFactors f = (*this)(xi[l]);
    i0e[l] = f.i0e;
    q1[l] = f.q1;
    b[l] = f.b;
  };
  using One = std::integral_constant<int, 1>;
  using Two = std::integral_constant<int, 2>;
  for (; t + 3 < n; t += 4) {
    __m128d x[2];
    int region[2];
    for (int q = 0; q < 2; ++q) {
      x[q] = _mm_max_pd(zero, _mm_loadu_pd(xi + t + 2 * q)); // = std::max(xi, 0.0), NaN kept
      region[q] = _mm_movemask_pd(_mm_cmplt_pd(_mm_add_pd(x[q], one), limit)); // 3: both in the table
    }
    if (region[0] == 3 && region[1] == 3) {
      table(Two{}, x, t);
    } else if (region[0] == 0 && region[1] == 0) {
      hankel(Two{}, x, t);
    } else {
      for (int q = 0; q < 2; ++q) {
        if (region[q] == 3) table(One{}, &x[q], t + 2 * q);
        else if (region[q] == 0) hankel(One{}, &x[q], t + 2 * q);
        else {
          scalar(t + 2 * q);
          scalar(t + 2 * q + 1);
        }
      }
    }
  }
  for (; t + 1 < n; t += 2) {
    const __m128d x = _mm_max_pd(zero, _mm_loadu_pd(xi + t));
    const int region = _mm_movemask_pd(_mm_cmplt_pd(_mm_add_pd(x, one), limit));
    if (region == 3) table(One{}, &x, t);
    else if (region == 0) hankel(One{}, &x, t);
    else {
      scalar(t);
      scalar(t + 1);
    }
  }
#endif
  for (; t < n; ++t) {
    const RingFactors f = (*this)(xi[t]);
    i0e[t] = f.i0e;
    q1[t] = f.q1;
    b[t] = f.b;
  }
}

} // namespace csph::kernel
