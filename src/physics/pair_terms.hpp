// The pair terms of Petschek & Libersky (1993), one function per term.
//
// Notation (RZ; 1D cylindrical drops z; Cartesian geometries have q1 = b = 0
// and no hoop terms). For the pair (i, j) with the ring kernel W = W_c(ij)
// and its ratios q1 = 1 - I1/I0, b = I1/(xi I0) (kernel/pair_kernel.hpp,
// eqs. 12-23), R1 = I1/I0 = 1 - q1:
//   dr = r_i - r_j, dz = z_i - z_j,
//   d_i = (r_i - r_j R1, dz)   with grad_i W_c = -(2/h^2) d_i W_c   (eqs. 19-20),
//   d_j = (r_j - r_i R1, -dz)  with grad_j W_c = -(2/h^2) d_j W_c.
// sigma / rho^2 is written s (compression positive: s = (P I - S) / rho^2).
//
// Momentum, eqs. (24)-(25):
//   a_r += (2/h^2) m_j W [ (s_i^rr + s_j^rr + Pi) d_i^r + (s_i^rz + s_j^rz R1) dz + r_i b (s_j^tt - s_j^rr) ]
//   a_z += (2/h^2) m_j W [ s_i^rz d_i^r - s_j^rz d_j^r + (s_i^zz + s_j^zz + Pi) dz ]
//   (eq. 24's j-terms r_i (I0+I2)/(2I0) - r_j I1/I0 = d_i^r - r_i b and r_i (I0-I2)/(2I0) = r_i b);
//   the j = i term is the hoop self-force (the ring's pull on itself).
// Velocity-gradient brackets, eqs. (32)-(36):
//   B_rr = U_i^r d_i^r + U_j^r (d_j^r - r_j b),   B_zz = (U_i^z - U_j^z) dz,   B_tt = r_j b U_j^r,
//   B_rz = dz (U_i^r - U_j^r R1) + (U_i^z - U_j^z) d_i^r,
//   B_w  = dz (U_i^r - U_j^r R1) - (U_i^z - U_j^z) d_i^r   (the spin, docs/derivations.md).
// Energy, eq. (32): de_i = -(s_i^rr D_rr + s_i^zz D_zz + s_i^tt D_tt + 2 s_i^rz D_rz) with
//   D_aa = (2/h^2) sum_j m_j W B_aa, D_rz = (1/h^2) sum_j m_j W B_rz; continuity
//   drho_i = -(D_rr + D_zz + D_tt), the exact time derivative of summation density.
//   Strain rates (33)-(36) are the same sums with m_j / rho_j.
// Viscosity, eq. (39): <U_ij.x_ij> = dr dU_r + dz dU_z + (r_i U_j^r + U_i^r r_j) q1,
//   <|x_ij|^2> = dr^2 + dz^2 + 2 r_i r_j q1, mu = h <U.x> / (<|x|^2> + eta^2 h^2) for <U.x> < 0,
//   Pi = (-alpha cbar mu + beta mu^2) / rhobar, entering like s_i + s_j, and with half of
//   (U_i.d_i + U_j.d_j) in the energy, so that the pair conserves energy. With the
//   time-dependent viscosity alpha, beta are the pair's alpha_ij, beta_ij (viscosity_coefficients).
// Heat flux, eq. (40): de_i += -(4/h^2) m_j kappa_ij (e_i - e_j) W / rhobar, kappa_ij = h (g1 cbar + g2 |mu_ij|).
//
// Every function here is pure and works on one pair (V = double) or on two
// at once (V = v2d: lane-wise IEEE arithmetic, the same bits as the scalar
// operations), so the sweep may batch pairs without changing a result.
// <U.x>, <|x|^2>, mu, Pi and U_i.d_i + U_j.d_j are symmetric in i, j; the
// side of j is the side of i with i and j exchanged (dr, dz -> -dr, -dz,
// d_i <-> d_j), so one function computes both sides.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstring>

#include "physics/options.hpp"
#include "physics/viscosity_alpha.hpp"

namespace csph::pair {

// Two doubles in an SSE register (GCC vector extension).
typedef double v2d __attribute__((vector_size(16)));
template <class V> inline V vmin(V a, V b) { return b < a ? b : a; } // std::min(a, b), lane-wise
template <class V> inline V vmax(V a, V b) { return a < b ? b : a; } // std::max(a, b), lane-wise

// The constants of the pair terms.
struct Coefficients {
  double h, two_h2, one_h2, half_two_h2, alpha, beta, eta2h2, g1, g2;
  bool hoop; // the hoop self-force (the i = j term of eqs. 24-25)
  PhysicsOptions::Limiter limiter = PhysicsOptions::Limiter::none; // limited viscosity (switched bodies only)
  bool balsara = false;                                            // Balsara factor on Pi (switched bodies only)
  double as_n = 4.0, as_dp2 = 0.0; // artificial stress: exponent n, (initial spacing)^2
  // Time-dependent viscosity (bodies with an evolved alpha only): the alpha equation's
  // constants and beta / alpha_max, the factor of beta_ij = beta alpha_ij / alpha_max.
  physics::AlphaModel alpha_model{};
  double beta_per_alpha_max = 0.0;
  static Coefficients of(const PhysicsOptions &o)
  {
    const double h = o.h;
    Coefficients K{h,       2.0 / (h * h), 1.0 / (h * h), 0.5 * (2.0 / (h * h)), o.alpha, o.beta,
                   o.eta * o.eta * h * h, o.g1, o.g2, o.hoop_self_force};
    K.limiter = o.av_limiter;
    K.balsara = o.av_balsara;
    K.as_n = o.artificial_stress_n;
    K.as_dp2 = o.artificial_stress_dp * o.artificial_stress_dp;
    K.alpha_model = physics::AlphaModel{o.av_alpha_min, o.av_alpha_max, o.av_decay};
    K.beta_per_alpha_max = o.av_alpha_max > 0.0 ? o.beta / o.av_alpha_max : 0.0;
    return K;
  }
  // The same constants at another smoothing length (adaptive h: a pair's h_ij).
  Coefficients at(double hh) const
  {
    const double e2 = eta2h2 / (h * h);
    Coefficients K = *this;
    K.h = hh;
    K.two_h2 = 2.0 / (hh * hh);
    K.one_h2 = 1.0 / (hh * hh);
    K.half_two_h2 = 0.5 * (2.0 / (hh * hh));
    K.eta2h2 = e2 * hh * hh;
    return K;
  }
};

// The ring averages of a pair (eqs. 19-20, 39), for D coordinates.
template <class V, int D> struct PairGeometry {
  V dx[D]; // x_i - x_j
  V di0;   // d_i^r = r_i - r_j R1 (Cartesian: x_i - x_j)
  V dj0;   // d_j^r = r_j - r_i R1
  V dot;   // <U_ij . x_ij>
  V dist2; // <|x_ij|^2>
  V Udd;   // U_i.d_i + U_j.d_j
};
template <bool Ring, int D, class V>
inline __attribute__((always_inline)) PairGeometry<V, D> pair_geometry(const V *xi, const V *xj, const V *vi,
                                                                       const V *vj, V q2, V q1)
{
  PairGeometry<V, D> g;
  for (int d = 0; d < D; ++d) g.dx[d] = xi[d] - xj[d];
  g.dot = g.dx[0] * (vi[0] - vj[0]);
  for (int d = 1; d < D; ++d) g.dot += g.dx[d] * (vi[d] - vj[d]);
  const V ri = xi[0], rj = xj[0];
  g.di0 = g.dx[0];
  g.dj0 = -g.dx[0];
  g.dist2 = q2;
  if constexpr (Ring) {
    g.di0 += rj * q1;                       // eq. (19): r_i - r_j I1/I0
    g.dj0 += ri * q1;                       // eq. (20)
    g.dot += (ri * vj[0] + vi[0] * rj) * q1; // eq. (39): <U_ij . x_ij>
    g.dist2 += 2.0 * ri * rj * q1;          // eq. (39): <|x_ij|^2>
  }
  g.Udd = vi[0] * g.di0 + vj[0] * g.dj0; // U_i.d_i + U_j.d_j (eq. 32)
  for (int d = 1; d < D; ++d) g.Udd += vi[d] * g.dx[d] + vj[d] * -g.dx[d];
  return g;
}

// The coefficients alpha, beta of a pair's viscosity (eq. 39): the scene's
// (Evolved = false, the paper's), or with each particle's evolved alpha_i
// (Morris & Monaghan 1997; physics/viscosity_alpha.hpp) the pair's
//   alpha_ij = (alpha_i + alpha_j) / 2,   beta_ij = beta alpha_ij / alpha_max,
// symmetric in i, j, so the pair stays antisymmetric and conserves momentum
// and energy as before; beta_ij is beta where alpha_ij = alpha_max.
template <class V> struct ViscosityCoefficients {
  V alpha, beta;
};
template <bool Evolved, class V>
inline __attribute__((always_inline)) ViscosityCoefficients<V> viscosity_coefficients(V alpha_i, V alpha_j,
                                                                                      const Coefficients &K)
{
  if constexpr (Evolved) {
    const V a = 0.5 * (alpha_i + alpha_j); // alpha_ij = (alpha_i + alpha_j) / 2
    return {a, K.beta_per_alpha_max * a};  // beta_ij = beta alpha_ij / alpha_max
  } else {
    (void)alpha_i, (void)alpha_j;
    return {V{} + K.alpha, V{} + K.beta};
  }
}

// Artificial viscosity, eq. (39): mu_ij and Pi_ij (with cbar, rhobar, which
// the heat flux shares) for the pair's coefficients ab. mu = h min(<U.x>, 0) / (...):
// Pi = 0 for receding pairs without a branch.
template <class V> struct Viscosity {
  V mu, Pi, cbar, rhobar;
};
template <class V>
inline __attribute__((always_inline)) Viscosity<V> artificial_viscosity(V dot, V dist2, V ci, V cj, V rhoi, V rhoj,
                                                                        const ViscosityCoefficients<V> &ab,
                                                                        const Coefficients &K)
{
  Viscosity<V> q;
  q.mu = K.h * vmin(dot, V{}) / (dist2 + K.eta2h2);                     // eq. (39): mu_ij
  q.cbar = 0.5 * (ci + cj);
  q.rhobar = 0.5 * (rhoi + rhoj);
  q.Pi = (-ab.alpha * q.cbar * q.mu + ab.beta * q.mu * q.mu) / q.rhobar; // eq. (39): Pi_ij
  return q;
}

// --- Dissipation switches (issue 11; docs/derivations.md, "Switched viscosity") ---
// They use each particle's velocity gradient A = grad v (A[a*D + c] = dv_a/dx_c
// in the particle's own frame, x = r for rings) and, for rings, its hoop rate
// H = v_r / r, from the gradient pass (physics/velocity_gradient.hpp).

// The velocity-gradient moments of side A of a pair with partner Q (weight
// w = m_Q W / rho_Q; the self term adds nothing). With Delta = x_Q - x_A, the
// ring averages over Q's ring of the kernel-gradient directions (eqs. 19-20):
//   E = <x_Q(theta) - x_A> = (-d_A^r, Delta_1, ...),
//   P = <cos(theta) (x_Q(theta) - x_A)>_x, R1 <..>_z = (d_Q^r - r_Q b, R1 Delta_1, ...)
// (the radial velocity of Q's ring seen along A's radial direction):
//   G[a][c] += w (v_Q - v_A)_a P^a_c,  M[a][c'][c] += w Delta_c' P^a_c
// with P^0 = P (rings) and P^a = E otherwise (every component in Cartesian
// geometries, where E = P = Delta). A linear field v_Q = v_A + A Delta then
// gives G[a] = M[a]^T A_a exactly, for any set of partners: the gradient is
// the solution of M[a]^T A_a = G[a] (velocity_gradient_solve). Rings store M
// for the radial component and the axial ones (two matrices), Cartesian one.
// dst[c] += a * x[c], c < n: two lanes at a time (each lane the scalar
// operation: the same bits as the scalar loop).
template <int n> inline void add_scaled(double *__restrict dst, double a, const double *__restrict x)
{
  int c = 0;
  for (; c + 1 < n; c += 2) {
    v2d d, v;
    std::memcpy(&d, dst + c, sizeof d);
    std::memcpy(&v, x + c, sizeof v);
    d += a * v;
    std::memcpy(dst + c, &d, sizeof d);
  }
  if constexpr (n % 2 == 1) dst[n - 1] += a * x[n - 1];
}
template <bool Ring, int D> struct GradientMoments {
  static constexpr int kMatrices = Ring && D > 1 ? 2 : 1;
  static constexpr int kSize = D * D + kMatrices * D * D; // G, then the matrices
};
template <bool Ring, int D>
inline void velocity_gradient_moments(const double *xA, const double *xQ, const double *vA, const double *vQ,
                                      double dA, double dQ, double q1, double b, double w, double *__restrict s)
{
  double Delta[D], E[D], P[D];
  for (int c = 0; c < D; ++c) Delta[c] = E[c] = P[c] = xQ[c] - xA[c];
  if constexpr (Ring) {
    const double R1 = 1.0 - q1;
    E[0] = -dA;                                             // <x_Q - x_A>_r (eq. 19)
    P[0] = dQ - xQ[0] * b;                                  // <cos theta (x_Q - x_A)_x> (eq. 20's d_Q, minus r_Q b)
    for (int c = 1; c < D; ++c) P[c] = R1 * Delta[c];       // <cos theta> (z_Q - z_A)
  }
  double *G = s, *M0 = s + D * D, *M1 = s + (GradientMoments<Ring, D>::kMatrices == 2 ? 2 * D * D : D * D);
  for (int a = 0; a < D; ++a) add_scaled<D>(G + a * D, w * (vQ[a] - vA[a]), a == 0 ? P : E); // G[a][c] += dv_a P^a_c
  for (int c1 = 0; c1 < D; ++c1) {
    const double wd = w * Delta[c1];
    add_scaled<D>(M0 + c1 * D, wd, P); // M[0][c1][c] += w Delta_c1 P_c
    if constexpr (GradientMoments<Ring, D>::kMatrices == 2) add_scaled<D>(M1 + c1 * D, wd, E);
  }
}

// The ring average of x_ij . A_A . x_ij for side A of a pair (x_ij = x_A - x_Q
// over Q's ring, A's gradient in A's frame; dx = x_A - x_Q, dA = d_A^r): the
// change of v_A . x_ij from A to the pair's far end. With <(r_A - r_Q cos)^2>
// = dr^2 + 2 r_A r_Q q1 - r_Q^2 b and <(r_Q sin)^2> = r_Q^2 b, the hoop rate H
// takes the ring part of <U.x> (eq. 39's (r_i U_j^r + U_i^r r_j) q1).
template <bool Ring, int D, class V>
inline __attribute__((always_inline)) V projected_gradient(const V *gA, V HA, const V *dx, V dA, V rA, V rQ, V q1, V b)
{
  V rad2 = dx[0] * dx[0];
  if constexpr (Ring) rad2 += 2.0 * rA * rQ * q1 - rQ * rQ * b;
  V Q = gA[0] * rad2;
  if constexpr (Ring) Q += HA * rQ * rQ * b;
  for (int c = 1; c < D; ++c) {
    Q += (gA[c] + gA[c * D]) * dx[c] * dA;
    for (int e = 1; e < D; ++e) Q += gA[c * D + e] * dx[c] * dx[e];
  }
  return Q;
}

// The slope limiter of the pair, symmetric in i, j: phi(min(Qi/Qj, Qj/Qi))
// with van Leer phi(r) = (r + |r|) / (1 + |r|) or minmod phi(r) = max(0, min(1, r)).
template <class V> inline __attribute__((always_inline)) V slope_limiter(V Qi, V Qj, PhysicsOptions::Limiter kind)
{
  const V tiny = V{} + 1e-30;
  auto safe = [&](V a) { return a < 0.0 ? -vmax(-a, tiny) : vmax(a, tiny); }; // sgn(a) max(|a|, 1e-30)
  const V r = vmin(Qi / safe(Qj), Qj / safe(Qi));
  const V ar = vmax(r, -r);
  if (kind == PhysicsOptions::Limiter::minmod) return vmax(V{}, vmin(r, V{} + 1.0));
  return (r + ar) / (1.0 + ar);
}

// Limited viscosity (after Spheral's LimitedMonaghanGingoldViscosity): each
// velocity extrapolated halfway along the pair with its own gradient and the
// limiter, v_i* = v_i - phi A_i x_ij / 2, v_j* = v_j + phi A_j x_ij / 2, so
// <U*.x> = <U.x> - phi (Q_i + Q_j) / 2: the mu_ij of eq. (39) then uses
// <U*.x>. Symmetric in i, j (the pair stays antisymmetric).
template <class V> inline __attribute__((always_inline)) V limited_dot(V dot, V Qi, V Qj, PhysicsOptions::Limiter kind)
{
  const V d0 = vmin(dot, V{});                            // eq. (39) acts on approaching pairs only
  const V c = 0.5 * slope_limiter(Qi, Qj, kind) * (Qi + Qj); // the reconstruction's share of <U.x>
  return d0 - vmin(V{}, vmax(d0, c));                     // <U*.x> in [<U.x>, 0]: never more than eq. (39)
}

// The Balsara shear limiter of a particle: |div v| / (|div v| + |curl v| + 1e-4 c / h);
// a pair's Pi is multiplied by the mean of its two particles' factors.
inline double balsara_factor(double div, double curl, double c, double h)
{
  return std::abs(div) / (std::abs(div) + std::abs(curl) + 1e-4 * c / h);
}

// The <U.x> the switched viscosity uses: with a limiter the limited <U*.x>
// (limited_dot of the pair's projected gradients), else eq. (39)'s g.dot.
// gI, gJ: the particles' gradients (then, for rings, the hoop rate).
template <bool Ring, int D, class V>
inline __attribute__((always_inline)) V switched_dot(const PairGeometry<V, D> &g, const V *gI, const V *gJ, V rI, V rJ,
                                                     V q1, V b, const Coefficients &K)
{
  if (K.limiter == PhysicsOptions::Limiter::none) return g.dot;
  V mdx[D]; // x_j - x_i
  for (int d = 0; d < D; ++d) mdx[d] = -g.dx[d];
  V HI{}, HJ{};
  if constexpr (Ring) HI = gI[D * D], HJ = gJ[D * D];
  const V Qi = projected_gradient<Ring, D>(gI, HI, g.dx, g.di0, rI, rJ, q1, b);
  const V Qj = projected_gradient<Ring, D>(gJ, HJ, mdx, g.dj0, rJ, rI, q1, b);
  return limited_dot(g.dot, Qi, Qj, K.limiter);
}

// The viscosity of eq. (39) with the switches of K: mu_ij from the pair's
// switched_dot and Pi times the pair's Balsara factor (fI + fJ) / 2; ab: the
// pair's coefficients (viscosity_coefficients).
template <class V>
inline __attribute__((always_inline)) Viscosity<V> switched_viscosity(V dot, V dist2, V fI, V fJ, V ci, V cj, V rhoi,
                                                                      V rhoj, const ViscosityCoefficients<V> &ab,
                                                                      const Coefficients &K)
{
  Viscosity<V> q = artificial_viscosity(dot, dist2, ci, cj, rhoi, rhoj, ab, K);
  if (K.balsara) q.Pi *= 0.5 * (fI + fJ); // Balsara: the pair's mean factor
  return q;
}

// The viscous heating of a pair, half of Pi (U_i.d_i + U_j.d_j) (2/h^2) to
// each side (eqs. 32, 39): PU, of which a side gets m_partner W PU.
template <class V> inline V viscous_heating(V Pi, V Udd, const Coefficients &K) { return K.half_two_h2 * Pi * Udd; }

// Artificial heat flux, eq. (40): the factor hq of the pair, of which side i
// gets de_i -= m_j hq (e_i - e_j).
template <class V> inline V heat_flux_factor(V W, const Viscosity<V> &q, const Coefficients &K)
{
  const V kappa = K.h * (K.g1 * q.cbar + K.g2 * -q.mu); // kappa_ij = h (g1 cbar + g2 |mu_ij|)
  return 2.0 * K.two_h2 * W * kappa / q.rhobar;         // eq. (40): (4/h^2) kappa W / rhobar
}
template <class V> inline V heat_conduction(V m_partner, V hq, V de) { return m_partner * hq * de; }

// Momentum of a gas, eqs. (24)-(25) with s = P / rho^2 (no deviator):
// (s_i + s_j + Pi) (2/h^2) m_j W d_i, the factor before d_i.
template <class V> inline V gas_momentum_factor(V mW, V sij, const Coefficients &K) { return K.two_h2 * mW * sij; }

// Momentum with the whole stress tensor, eqs. (24)-(25): one side A of a pair
// with partner Q (dA = d_A^r, dQ = d_Q^r, dz = z_A - z_Q), the hoop term
// r_A b (s_Q^tt - s_Q^rr) included. Adds to a_r, a_z.
struct Stress {
  double r, srr, szz, srz, stt; // r and sigma / rho^2
};
inline void solid_momentum(const Stress &A, const Stress &Q, double mW, double dA, double dQ, double dz, double b,
                           double R1, double Pi, const Coefficients &K, double &ar, double &az)
{
  const double cw = K.two_h2 * mW;
  ar += cw * ((A.srr + Q.srr + Pi) * dA + (A.srz + Q.srz * R1) * dz + A.r * b * (Q.stt - Q.srr)); // eq. (24)
  az += cw * (A.srz * dA - Q.srz * dQ + (A.szz + Q.szz + Pi) * dz);                             // eq. (25)
}

// Artificial stress (Monaghan 2000, J. Comput. Phys. 159; Gray, Monaghan &
// Swift 2001, Comput. Methods Appl. Mech. Eng. 190), against the tensile instability: each
// particle's R (sigma / rho^2's convention: compression positive; physics/
// artificial_stress.hpp) enters the pair like s, as (R_A + R_Q) f^n added
// to s_A + s_Q in eqs. (24)-(25), with f = W_c(ij) / W_c(Delta p): the ring
// kernel at the pair's own radii (the same xi, so the Bessel factor
// e^{-xi} I0(xi) cancels) and meridional distance Delta p, the initial
// spacing (docs/derivations.md, "Artificial stress"):
//   f^n = exp(-n (|x_ij|^2 - Delta p^2) / h^2),  |x_ij|^2 = dr^2 + dz^2 (q2).
// Symmetric in i, j; not for the ring's self term (a ring does not clump
// with itself).
struct ArtificialStress {
  double rr, zz, rz, tt; // R / 1 (already over rho^2), compression positive
};
inline double artificial_stress_factor(double q2, const Coefficients &K)
{
  return std::exp(-K.as_n * (q2 - K.as_dp2) * K.one_h2); // f_ij^n = (W_ij / W(Delta p))^n
}
// Momentum with the artificial stress: solid_momentum with s_A + f^n R_A,
// s_Q + f^n R_Q (the pair's structure, hence its momentum balance, unchanged).
inline void solid_momentum(const Stress &A, const Stress &Q, const ArtificialStress &RA, const ArtificialStress &RQ,
                           double fn, double mW, double dA, double dQ, double dz, double b, double R1, double Pi,
                           const Coefficients &K, double &ar, double &az)
{
  const Stress A2{A.r, A.srr + fn * RA.rr, A.szz + fn * RA.zz, A.srz + fn * RA.rz, A.stt + fn * RA.tt};
  const Stress Q2{Q.r, Q.srr + fn * RQ.rr, Q.szz + fn * RQ.zz, Q.srz + fn * RQ.rz, Q.stt + fn * RQ.tt};
  solid_momentum(A2, Q2, mW, dA, dQ, dz, b, R1, Pi, K, ar, az); // eqs. (24)-(25) with s + f^n R
}

// The velocity-gradient brackets of side A (eqs. 32-36), partner Q with
// radius rQ and radial velocity vrQ; B_zz = (U_A^z - U_Q^z) dz is the pair's.
struct Brackets {
  double rr, tt, rz, w;
};
inline Brackets velocity_brackets(double vrA, double rQ, double vrQ, double dA, double dQ, double dz, double dvz,
                                  double b, double R1)
{
  Brackets B;
  B.rr = vrA * dA + vrQ * (dQ - rQ * b); // eqs. (32), (33): B_rr
  B.tt = rQ * b * vrQ;                   // eqs. (32), (35): B_tt (the hoop strain rate)
  const double t = dz * (vrA - vrQ * R1), w = dvz * dA;
  B.rz = t + w; // eqs. (32), (36): B_rz
  B.w = t - w;  // the spin (docs/derivations.md)
  return B;
}

// Energy of a gas particle, eq. (32): de = -s D + viscous heating + heat flux,
// with D = (2/h^2) sum m_j W (U_i.d_i + U_j.d_j) the velocity divergence.
inline double gas_energy_rate(double s, double D, double visc, double heat) { return -s * D + visc + heat; }

// Energy with the whole stress tensor, eq. (32).
inline double solid_energy_rate(const Stress &s, double D_rr, double D_zz, double D_tt, double D_rz, double visc,
                                double heat)
{
  return -(s.srr * D_rr + s.szz * D_zz + s.stt * D_tt + 2.0 * s.srz * D_rz) + visc + heat;
}

// --- Adaptive smoothing length: the grad-h terms (docs/derivations.md, "Adaptive smoothing length") ---
// h-derivative of the Gaussian ring kernel W_c = N h^-DN exp(-(dr^2 + dz^2)/h^2) e^{-xi} I0(xi),
// xi = 2 r_i r_j / h^2 (DN = 3 in rz and cart3d, 2 in cyl1d and planar2d): with d/dxi (ln I0 - xi)
// = I1/I0 - 1 = -q1, dW/dh = (W/h) (2 <|x_ij|^2> / h^2 - DN), <|x_ij|^2> = dr^2 + dz^2 + 2 r_i r_j q1.
inline double kernel_dh(double W, double dist2, double inv_h, double inv_h2, double DN)
{
  return W * inv_h * (2.0 * dist2 * inv_h2 - DN); // (G.2)
}
// Omega_i = 1 - (dh_i/drho_i) sum_j m_j dW(ij; h_i)/dh, with h = eta (m/(c r^a rho))^(1/nd):
// dh/drho = -h/(nd rho). Kept in [0.2, 5] (conservation does not depend on it).
inline double grad_h_omega(double h, double zeta, double rho, double nd)
{
  return std::min(5.0, std::max(0.2, 1.0 + h * zeta / (nd * rho))); // (G.3)
}
// The ring's h depends on r_i at fixed rho_i (dh/dr = -h/(nd r)): the radial term
// -(P/(Omega rho^2)) zeta dh/dr of a_i^r, of which this is the factor zeta h / (nd r) (G.6).
inline double grad_h_radius_term(double zeta, double h, double r, double nd) { return zeta * h / (nd * r); }

} // namespace csph::pair
