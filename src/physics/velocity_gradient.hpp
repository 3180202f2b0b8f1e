// The velocity-gradient pass (issue 11): each particle's velocity gradient,
// for the dissipation switches (pair_terms.hpp, "Dissipation switches").
//
// One pair sweep (GradientBody) sums the moments of velocity_gradient_moments
// (the ring averages of the kernel-gradient directions of eqs. 19-20, weight
// m_j W / rho_j); each particle's gradient is then the solution of the small
// linear systems of velocity_gradient_solve: exact (to round-off) for a
// velocity field linear in the particle's coordinates -- in RZ v_r and v_z
// linear in (r, z) -- for any neighbour set whose moment matrices are
// invertible, near the axis too (tests/unit/test_velocity_gradient.cpp).
//
// Per particle, kWidth numbers: A[a * D + c] = dv_a/dx_c (x = (r, z) in RZ,
// r in 1D cylindrical, the Cartesian axes otherwise), then for rings the
// hoop rate v_r / r (the particle's own, exact; dv_r/dr at r = 0).
// div v = trace A (+ v_r / r); curl v: RZ the azimuthal vorticity
// dv_r/dz - dv_z/dr, planar 2D dv_y/dx - dv_x/dy, 3D |curl v|, 1D 0.
#pragma once
#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "physics/interactions.hpp"

namespace csph {

template <class Geo> struct GradientLayout {
  static constexpr int D = Geo::dim;
  static constexpr bool kRing = Geo::ring;
  static constexpr int kWidth = D * D + (kRing ? 1 : 0);
  static constexpr int kHoop = D * D; // rings only
  static double divergence(const double *g)
  {
    double d = 0.0;
    for (int a = 0; a < D; ++a) d += g[a * D + a];
    if constexpr (kRing) d += g[kHoop];
    return d;
  }
  static double curl(const double *g)
  {
    if constexpr (D == 2) return g[1] - g[2]; // RZ: dv_r/dz - dv_z/dr; planar: -(dv_y/dx - dv_x/dy)
    if constexpr (D == 3) return std::hypot(g[7] - g[5], g[2] - g[6], g[3] - g[1]);
    return 0.0;
  }
  // The gradient seen by a mirror image through a plane normal to the last
  // axis: the entries with exactly one index on that axis change sign.
  static void mirror(double *g)
  {
    for (int a = 0; a < D; ++a)
      for (int c = 0; c < D; ++c)
        if ((a == D - 1) != (c == D - 1)) g[a * D + c] = -g[a * D + c];
  }
};

// The gradient of a particle from its moments s (GradientMoments layout):
// component a solves M[a]^T A_a = G[a]; where a moment matrix is singular (an
// isolated particle, a line of particles) the isotropic normalisation
// G[a] / (trace M / D) instead (0 without neighbours). vr, r: the particle's
// radial velocity and radius (the hoop rate of rings).
template <class Geo> inline void velocity_gradient_solve(const double *s, double vr, double r, double *out)
{
  using L = GradientLayout<Geo>;
  constexpr int D = L::D;
  using Mom = pair::GradientMoments<L::kRing, D>;
  using Mat = Eigen::Matrix<double, D, D>;
  using Vec = Eigen::Matrix<double, D, 1>;
  for (int a = 0; a < D; ++a) {
    const double *Ms = s + D * D + (Mom::kMatrices == 2 && a > 0 ? D * D : 0);
    Mat M;
    Vec G;
    for (int c = 0; c < D; ++c) {
      G(c) = s[a * D + c];
      for (int c1 = 0; c1 < D; ++c1) M(c1, c) = Ms[c1 * D + c];
    }
    const double tr = M.trace() / D;
    const double det = M.determinant();
    Vec A;
    if (std::isfinite(det) && std::abs(det) > 1e-10 * std::pow(std::abs(tr), D)) A = M.transpose().inverse() * G;
    else if (tr != 0.0) A = G / tr;
    else A.setZero();
    for (int c = 0; c < D; ++c) out[a * D + c] = A(c);
  }
  if constexpr (L::kRing) out[L::kHoop] = r > 0.0 ? vr / r : out[0];
}

// The sweep body of the gradient pass: sums the moments of every particle of
// the share, then solves for its gradient (ghosts: their sources' gradient,
// SphModel::velocity_gradient).
template <class Geo> struct GradientBody : BodyBase<Geo> {
  using B = BodyBase<Geo>;
  static constexpr int D = Geo::dim;
  static constexpr bool kRing = Geo::ring;
  static constexpr int kStride = pair::GradientMoments<kRing, D>::kSize;
  const double *vol = nullptr;
  const signed char *ghost = nullptr;
  double *grad = nullptr; // kWidth per sorted particle

  // Side A (sorted a) from partner Q (sorted q): kernel W, q1, b.
  inline void side(int a, int q, double W, double q1, double b, double *__restrict s) const
  {
    double xa[D], xq[D], va[D], vq[D];
    for (int d = 0; d < D; ++d) {
      xa[d] = B::x[d][a];
      xq[d] = B::x[d][q];
      va[d] = B::v[d][a];
      vq[d] = B::v[d][q];
    }
    const double R1 = 1.0 - q1;
    const double dA = kRing ? xa[0] - xq[0] * R1 : xa[0] - xq[0]; // d_A^r (eq. 19)
    const double dQ = kRing ? xq[0] - xa[0] * R1 : xq[0] - xa[0]; // d_Q^r (eq. 20)
    pair::velocity_gradient_moments<kRing, D>(xa, xq, va, vq, dA, dQ, q1, b, vol[q] * W, s);
  }
  inline void init(int, double *a) const
  {
    for (int q = 0; q < kStride; ++q) a[q] = 0.0; // the self term adds nothing
  }
  inline void seconds(int k, const int *fs, const double *q2s, int n, SweepScratch &s, double *a) const
  {
    const typename B::Kernels kn = B::kernels(k, fs, q2s, n, s);
    double ak[kStride]; // k's sums, local
    std::copy(a, a + kStride, ak);
    for (int t = 0; t < n; ++t) side(k, fs[t], kn.w[t], kn.q1[t], kn.b[t], ak);
    std::copy(ak, ak + kStride, a);
  }
  inline void first(int k, const int *js, const double *q2s, int n, int split, SweepScratch &s, double *acc) const
  {
    const typename B::Kernels kn = B::kernels(k, js, q2s, n, s);
    double ak[kStride]; // k's sums, local (the partners' are others)
    std::copy(acc + std::size_t(kStride) * k, acc + std::size_t(kStride) * (k + 1), ak);
    for (int t = 0; t < n; ++t) {
      side(k, js[t], kn.w[t], kn.q1[t], kn.b[t], ak);
      if (t < split) side(js[t], k, kn.w[t], kn.q1[t], kn.b[t], acc + std::size_t(kStride) * js[t]);
    }
    std::copy(ak, ak + kStride, acc + std::size_t(kStride) * k);
  }
  inline void finish(int k, const double *a) const
  {
    if (ghost[k]) return;
    velocity_gradient_solve<Geo>(a, B::v[0][k], B::x[0][k], grad + std::size_t(GradientLayout<Geo>::kWidth) * k);
  }
};

} // namespace csph

namespace csph {
class SphModel;
// The force sweep with the dissipation switches (GasBody / SolidBody with
// Switched = true) of model's last bin(); returns the pairs visited.
long switched_force_sweep(SphModel &model, const pair::Coefficients &co, const RateRows &out);
} // namespace csph
