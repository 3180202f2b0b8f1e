// exp(x) for the Gaussian kernel, two arguments at a time (SSE2).
//
// Cody-Waite reduction x = n ln2 + r, |r| <= ln2/2, the Taylor series of e^r
// to degree 13 (the terms of degree >= 4, below 6e-4, by Estrin's scheme for
// a short dependency chain; the last four by Horner's, so the rounding stays
// that of Horner's rule), scaled by 2^n. Within 1 ulp of the correctly
// rounded value (glibc's exp is within 0.5; 10% of the results differ from
// it in the last bit); 0 below x = -708 (where e^x is subnormal). Plain IEEE
// operations without branches: the scalar use (lane 0) gives the same bits
// as the batched one, which the pair sweep relies on (a pair computed from
// either side, or in a batch, has one kernel value).
#pragma once
#include <emmintrin.h>

namespace csph::kernel {

inline __m128d exp2_kernel(__m128d x)
{
  const __m128d lo = _mm_set1_pd(-708.0);
  const __m128d xc = _mm_max_pd(x, lo);
  const __m128d shift = _mm_set1_pd(6755399441055744.0); // 1.5 * 2^52: rounds to an integer
  const __m128d t = _mm_add_pd(_mm_mul_pd(xc, _mm_set1_pd(1.4426950408889634)), shift);
  const __m128d n = _mm_sub_pd(t, shift);
  const __m128d r = _mm_sub_pd(_mm_sub_pd(xc, _mm_mul_pd(n, _mm_set1_pd(6.93147180369123816490e-01))),
                               _mm_mul_pd(n, _mm_set1_pd(1.90821492927058770002e-10))); // fdlibm ln2 hi, lo
  static constexpr double c[14] = {1.0,
                                   1.0,
                                   0.5,
                                   1.0 / 6.0,
                                   1.0 / 24.0,
                                   1.0 / 120.0,
                                   1.0 / 720.0,
                                   1.0 / 5040.0,
                                   1.0 / 40320.0,
                                   1.0 / 362880.0,
                                   1.0 / 3628800.0,
                                   1.0 / 39916800.0,
                                   1.0 / 479001600.0,
                                   1.0 / 6227020800.0};
  auto C = [](int k) { return _mm_set1_pd(c[k]); };
  auto lin = [&](int k) { return _mm_add_pd(C(k), _mm_mul_pd(C(k + 1), r)); }; // c_k + c_{k+1} r
  const __m128d r2 = _mm_mul_pd(r, r), r4 = _mm_mul_pd(r2, r2);
  const __m128d q0 = _mm_add_pd(lin(4), _mm_mul_pd(lin(6), r2));
  const __m128d q1 = _mm_add_pd(lin(8), _mm_mul_pd(lin(10), r2));
  const __m128d w = _mm_add_pd(q0, _mm_mul_pd(_mm_add_pd(q1, _mm_mul_pd(lin(12), r4)), r4)); // sum_{k>=4} c_k r^(k-4)
  __m128d p = _mm_add_pd(C(3), _mm_mul_pd(w, r));
  for (int k = 2; k >= 0; --k) p = _mm_add_pd(C(k), _mm_mul_pd(p, r));
  // 2^n from the low bits of t (n + 1023 into the exponent field).
  const __m128i bits = _mm_slli_epi64(_mm_add_epi64(_mm_castpd_si128(t), _mm_set1_epi64x(1023)), 52);
  const __m128d y = _mm_mul_pd(p, _mm_castsi128_pd(bits));
  return _mm_and_pd(y, _mm_cmpge_pd(x, lo));
}

inline double exp_kernel(double x) { return _mm_cvtsd_f64(exp2_kernel(_mm_set1_pd(x))); }

} // namespace csph::kernel
