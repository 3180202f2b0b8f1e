// The interactions the pair sweep runs (neighbours/pair_sweep.hpp): summation
// density, a gas, a solid. Each is a "body": it loads the two particles of a
// pair from the arrays it is handed (internal order), calls the pair terms
// (physics/pair_terms.hpp) and accumulates the sums of each side in the
// sweep's fixed order. The equations are in pair_terms.hpp; here only how
// they are summed.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <type_traits>
#include <vector>

#include "kernel/pair_kernel.hpp"
#include "neighbours/pair_sweep.hpp"
#include "physics/damage.hpp"
#include "physics/geometry.hpp"
#include "physics/layout.hpp"
#include "physics/material.hpp"
#include "physics/pair_terms.hpp"
#include "physics/particles.hpp"
#include "physics/strength.hpp"
#include "physics/viscosity_alpha.hpp"

namespace csph {

// Particle data common to the bodies (internal order).
template <class Geo> struct BodyBase {
  static constexpr int kDim = Geo::dim;
  static constexpr bool kRing = Geo::ring;
  const double *x[3] = {nullptr, nullptr, nullptr};
  const double *v[3] = {nullptr, nullptr, nullptr};
  const double *m = nullptr;
  kernel::PairKernel kern{};
  const double *grad = nullptr, *bal = nullptr; // switched bodies: velocity gradients, Balsara factors
  const double *alpha = nullptr;                // bodies with an evolved alpha: each particle's alpha_i
  // The positions, velocities and masses of the particles P (internal order).
  void bind_base(const Particles &P, const kernel::PairKernel &k)
  {
    for (int d = 0; d < kDim; ++d) {
      x[d] = P.x[d].data();
      v[d] = P.v[d].data();
    }
    m = P.m.data();
    kern = k;
  }
  // The dissipation switches' inputs (velocity_gradient.hpp), for the switched bodies.
  void bind_switches(const Particles &P)
  {
    grad = P.grad.data();
    bal = P.balsara.data();
  }
  // Each particle's evolved viscosity alpha_i (physics/viscosity_alpha.hpp), for the bodies with Evolved.
  void bind_alpha(const Particles &P) { alpha = P.alpha.data(); }
  inline void kernel(double q2, int i, int j, double &W, double &q1, double &b) const
  {
    kern.template operator()<kRing>(q2, i, j, x[0], W, q1, b);
  }
  // A sweep's kernels kept for the next sweep of the same plan and positions
  // (the velocity-gradient pass records them, the force sweep replays them).
  PairCache *cache = nullptr;
  // The kernels W, q1, b of k's partners js[0..n): evaluated into the
  // scratch buffers (and with a recording cache kept in it, while its
  // budget lasts), or read back from a replaying cache (the same bits;
  // evaluated where the recording stopped).
  struct Kernels {
    const double *w, *q1, *b;
  };
  inline Kernels kernels(int k, const int *js, const double *q2s, int n, SweepScratch &s) const
  {
    double *w = s.w.data(), *q1 = s.q1.data(), *b = s.b.data();
    const std::size_t at = s.cursor, len = 3 * std::size_t(n);
    if (cache) {
      s.cursor += len;
      if (cache->replay)
        if (const double *c = cache->find(s.block, at, len)) return {c, c + n, c + 2 * n};
    }
    kern.template batch<kRing>(n, q2s, k, x[0], js, w, q1, b, s.xi.data(), s.i0e.data());
    if (cache && !cache->replay) cache->append(s.block, {w, q1, b}, std::size_t(n)); // recording (while the budget lasts)
    return {w, q1, b};
  }
};

// Summation density, eq. (12): rho_i = sum_j m_j W_c(ij), the self term included.
template <class Geo> struct DensityBody : BodyBase<Geo> {
  using B = BodyBase<Geo>;
  static constexpr int kStride = 1;
  double *rho = nullptr;
  inline void init(int k, double *a) const
  {
    double W, q1, b;
    B::kernel(0.0, k, k, W, q1, b);
    a[0] = B::m[k] * W;
  }
  inline void seconds(int k, const int *fs, const double *q2s, int n, SweepScratch &s, double *a) const
  {
    const double *W = B::kernels(k, fs, q2s, n, s).w; // xi = 2 r_k r_f / h^2: the same bits as 2 r_f r_k / h^2
    double sum = a[0];
    for (int t = 0; t < n; ++t) sum += B::m[fs[t]] * W[t];
    a[0] = sum;
  }
  inline void first(int k, const int *js, const double *q2s, int n, int split, SweepScratch &s, double *acc) const
  {
    const double *W = B::kernels(k, js, q2s, n, s).w;
    const double *m = B::m;
    const double mk = m[k];
    double sum = acc[k];
    for (int t = 0; t < split; ++t) {
      sum += m[js[t]] * W[t];
      acc[js[t]] += mk * W[t];
    }
    for (int t = split; t < n; ++t) sum += m[js[t]] * W[t];
    acc[k] = sum;
  }
  inline void finish(int k, const double *a) const { rho[k] = a[0]; }
};

// Where the finished rates go: rows of nfields in internal order (each
// block of the sweep writes its own contiguous rows; the force pass puts
// them in state order afterwards).
struct RateRows {
  double *f = nullptr;
  const StateLayout *layout = nullptr;
  const signed char *sign = nullptr, *ghost = nullptr;
  double *max_mu = nullptr, *accel = nullptr;
  double *eps_dot = nullptr; // the equivalent strain rate of a flow stress model's particles (else untouched); may be null

  // The rates common to every body for sorted particle k: dx/dt = v and
  // dv/dt = a (back in the state's frame: odd in r), |a| and max |mu|.
  // Returns where k's rates go, nullptr for a ghost.
  template <int D> double *motion(int k, const double *const *v, const double *a, double max_abs_mu) const
  {
    if (ghost[k]) return nullptr;
    const StateLayout &L = *layout;
    double *fi = f + std::size_t(L.nfields) * k;
    double a2 = 0.0;
    for (int d = 0; d < D; ++d) {
      fi[L.pos + d] = v[d][k];
      fi[L.vel + d] = a[d];
      a2 += a[d] * a[d];
    }
    fi[L.pos] *= sign[k];
    fi[L.vel] *= sign[k];
    accel[k] = std::sqrt(a2);
    max_mu[k] = max_abs_mu;
    return fi;
  }
};

// A gas (no deviatoric stress): sums a[0..dim) acceleration, a[3] = sum m_j W
// (U_i.d_i + U_j.d_j), a[4] viscous heating, a[5] heat flux, a[6] max |mu|.
// The pair terms are computed from copies of both particles' data, for one
// pair (V = double) or two (V = v2d, partners t and t+1 of a particle): the
// same operations lane by lane. A particle's own sums over its forward
// partners accumulate in two lanes (even and odd partners) added at the
// end: a fixed order, whatever the blocking.
// Switched: the viscosity with the dissipation switches (velocity gradients
// and Balsara factors from the gradient pass, pair::switched_viscosity). The
// switched <U.x> of a particle's partners (pair::switched_dot: the gradients'
// projections and the limiter, a chain of divisions) is computed first, in
// a loop of its own whose pairs are independent, into SweepScratch::u; the
// pair loop then reads it (the same values as computed in place).
// Evolved: each particle's own alpha_i (Morris & Monaghan 1997), the pair's
// alpha_ij and beta_ij (pair::viscosity_coefficients), and d alpha_i / dt
// from the continuity sum (physics/viscosity_alpha.hpp).
template <class Geo, bool Heat, bool Switched = false, bool Evolved = false> struct GasBody : BodyBase<Geo> {
  using B = BodyBase<Geo>;
  using v2d = pair::v2d;
  static constexpr int D = B::kDim;
  static constexpr bool kRing = B::kRing;
  static constexpr int kStride = 8;
  static constexpr int kD = 3, kVisc = 4, kHeat = 5, kMu = 6;
  static constexpr int kGrad = D * D + (kRing ? 1 : 0); // the gradient's width (Switched)
  const double *c = nullptr, *rho = nullptr, *e = nullptr, *sig = nullptr;
  pair::Coefficients k_{};
  RateRows out{};

  void bind(const Particles &Pa, const kernel::PairKernel &kern, const pair::Coefficients &K, const RateRows &rows)
  {
    B::bind_base(Pa, kern);
    c = Pa.c.data();
    rho = Pa.rho.data();
    e = Pa.e.data();
    sig = Pa.sig_rr.data();
    if constexpr (Switched) B::bind_switches(Pa);
    if constexpr (Evolved) B::bind_alpha(Pa);
    k_ = K;
    out = rows;
  }

  template <class V> struct P { // one particle (or two)
    V x[D], v[D], m, c, rho, sig, e;
    V f; // Switched: Balsara factor
    V a; // Evolved: alpha_i
  };
  template <class V> struct PG { // what the switched <U.x> needs of one particle (or two)
    V x[D], v[D], g[kGrad];
  };
  // What a pair adds to one side's sums: += acc[d], dsum; -= visc, heat; max= negmu.
  template <class V> struct Terms {
    V acc[D], dsum, visc, heat, negmu;
  };
  // The positions and velocities of particle i (of i and j in two lanes; of
  // a in both lanes) into q.x, q.v: what P and PG share.
  template <class Q> inline void load_xv(Q &q, int i) const
  {
    for (int d = 0; d < D; ++d) {
      q.x[d] = B::x[d][i];
      q.v[d] = B::v[d][i];
    }
  }
  template <class Q> inline void load_xv2(Q &q, int i, int j) const
  {
    for (int d = 0; d < D; ++d) {
      q.x[d] = v2d{B::x[d][i], B::x[d][j]};
      q.v[d] = v2d{B::v[d][i], B::v[d][j]};
    }
  }
  template <class Q, class A> static inline void splat_xv(Q &q, const A &a)
  {
    for (int d = 0; d < D; ++d) {
      q.x[d] = v2d{a.x[d], a.x[d]};
      q.v[d] = v2d{a.v[d], a.v[d]};
    }
  }
  inline P<double> load(int i) const
  {
    P<double> q;
    load_xv(q, i);
    q.m = B::m[i];
    q.c = c[i];
    q.rho = rho[i];
    q.sig = sig[i];
    q.e = Heat ? e[i] : 0.0;
    if constexpr (Switched) q.f = B::bal[i];
    q.a = Evolved ? B::alpha[i] : 0.0;
    return q;
  }
  inline P<v2d> load2(int i, int j) const
  {
    P<v2d> q;
    load_xv2(q, i, j);
    q.m = v2d{B::m[i], B::m[j]};
    q.c = v2d{c[i], c[j]};
    q.rho = v2d{rho[i], rho[j]};
    q.sig = v2d{sig[i], sig[j]};
    q.e = Heat ? v2d{e[i], e[j]} : v2d{};
    if constexpr (Switched) q.f = v2d{B::bal[i], B::bal[j]};
    q.a = Evolved ? v2d{B::alpha[i], B::alpha[j]} : v2d{};
    return q;
  }
  static inline P<v2d> splat(const P<double> &a)
  {
    P<v2d> q;
    splat_xv(q, a);
    q.m = v2d{a.m, a.m};
    q.c = v2d{a.c, a.c};
    q.rho = v2d{a.rho, a.rho};
    q.sig = v2d{a.sig, a.sig};
    q.e = v2d{a.e, a.e};
    if constexpr (Switched) q.f = v2d{a.f, a.f};
    q.a = v2d{a.a, a.a};
    return q;
  }
  inline PG<double> load_g(int i) const
  {
    PG<double> q;
    load_xv(q, i);
    for (int u = 0; u < kGrad; ++u) q.g[u] = B::grad[std::size_t(kGrad) * i + u];
    return q;
  }
  inline PG<v2d> load_g2(int i, int j) const
  {
    PG<v2d> q;
    load_xv2(q, i, j);
    for (int u = 0; u < kGrad; ++u) q.g[u] = v2d{B::grad[std::size_t(kGrad) * i + u], B::grad[std::size_t(kGrad) * j + u]};
    return q;
  }
  static inline PG<v2d> splat_g(const PG<double> &a)
  {
    PG<v2d> q;
    splat_xv(q, a);
    for (int u = 0; u < kGrad; ++u) q.g[u] = v2d{a.g[u], a.g[u]};
    return q;
  }

  // The switched <U.x> of pair (I, J), I the first (pair::switched_dot).
  template <class V>
  static inline __attribute__((always_inline)) V switched_dot(const PG<V> &I, const PG<V> &J, V q2, V q1, V b,
                                                              const pair::Coefficients &K)
  {
    const pair::PairGeometry<V, D> g = pair::pair_geometry<kRing, D>(I.x, J.x, I.v, J.v, q2, q1);
    return pair::switched_dot<kRing, D>(g, I.g, J.g, I.x[0], J.x[0], q1, b, K);
  }
  // The switched <U.x> of k's pairs with ps[0..n) into u: pairs (k, p) when
  // KFirst, else (p, k) (the orientation of the pair's own sweep).
  template <bool KFirst>
  inline void switched_dots(int k, const int *ps, const double *q2s, int n, const typename B::Kernels &kn,
                            double *__restrict u) const
  {
    const pair::Coefficients K = k_;
    const PG<double> A1 = load_g(k);
    const PG<v2d> A = splat_g(A1);
    int t = 0;
    for (; t + 1 < n; t += 2) {
      const PG<v2d> Q = load_g2(ps[t], ps[t + 1]);
      const v2d q2{q2s[t], q2s[t + 1]}, q1{kn.q1[t], kn.q1[t + 1]}, b{kn.b[t], kn.b[t + 1]};
      const v2d r = KFirst ? switched_dot(A, Q, q2, q1, b, K) : switched_dot(Q, A, q2, q1, b, K);
      u[t] = r[0];
      u[t + 1] = r[1];
    }
    if (t < n) {
      const PG<double> Q = load_g(ps[t]);
      u[t] = KFirst ? switched_dot(A1, Q, q2s[t], kn.q1[t], kn.b[t], K) : switched_dot(Q, A1, q2s[t], kn.q1[t], kn.b[t], K);
    }
  }

  // One particle's side of a pair with partner Q: d^r = dA (d_i^r or d_j^r),
  // the other coordinates' differences dx (own minus partner's), de likewise.
  template <class V>
  static inline __attribute__((always_inline)) void side(const P<V> &Q, V W, V Udd, V PU, V mu, V sij, V dA,
                                                         const V *dx, V hq, V de, const pair::Coefficients &K,
                                                         Terms<V> &t)
  {
    const V mW = Q.m * W;
    t.dsum = mW * Udd;
    t.visc = mW * PU;
    t.negmu = -mu;
    const V cf = pair::gas_momentum_factor(mW, sij, K); // eqs. (24)-(25)
    t.acc[0] = cf * dA;
    for (int d = 1; d < D; ++d) t.acc[d] = cf * dx[d];
    t.heat = Heat ? pair::heat_conduction(Q.m, hq, de) : V{}; // eq. (40)
  }
  // Pair (i, j), i the first: the terms of i's side (ti) and of j's side (tj).
  // (udot: the pair's switched <U.x>, used by the switched viscosity with a limiter only.)
  template <class V, bool SideI, bool SideJ>
  static inline __attribute__((always_inline)) void terms(const P<V> &I, const P<V> &J, V q2, V W, V q1,
                                                          const pair::Coefficients &K, Terms<V> &ti, Terms<V> &tj,
                                                          V udot = V{})
  {
    const pair::PairGeometry<V, D> g = pair::pair_geometry<kRing, D>(I.x, J.x, I.v, J.v, q2, q1);
    const pair::ViscosityCoefficients<V> ab = pair::viscosity_coefficients<Evolved>(I.a, J.a, K);
    pair::Viscosity<V> q;
    if constexpr (Switched) // (without a limiter only the Balsara factor: eq. 39's <U.x>)
      q = pair::switched_viscosity(K.limiter != PhysicsOptions::Limiter::none ? udot : g.dot, g.dist2, I.f, J.f, I.c,
                                   J.c, I.rho, J.rho, ab, K);
    else q = pair::artificial_viscosity(g.dot, g.dist2, I.c, J.c, I.rho, J.rho, ab, K);
    const V PU = pair::viscous_heating(q.Pi, g.Udd, K);
    const V sij = I.sig + J.sig + q.Pi;
    V hq{}, de{};
    if constexpr (Heat) {
      hq = pair::heat_flux_factor(W, q, K);
      de = I.e - J.e;
    }
    if constexpr (SideI) side(J, W, g.Udd, PU, q.mu, sij, g.di0, g.dx, hq, de, K, ti);
    if constexpr (SideJ) {
      V mdx[D]; // x_j - x_i
      for (int d = 0; d < D; ++d) mdx[d] = -g.dx[d];
      side(I, W, g.Udd, PU, q.mu, sij, g.dj0, mdx, hq, -de, K, tj);
    }
  }
  // Adds one side's terms (lane l of V) to sums a; with_acc: the acceleration too.
  template <class V> static inline void add(double *__restrict a, const Terms<V> &t, int l, bool with_acc)
  {
    auto lane = [l](const V &v) -> double {
      if constexpr (std::is_same<V, double>::value) {
        (void)l;
        return v;
      } else {
        return v[l];
      }
    };
    a[kD] += lane(t.dsum);
    a[kVisc] -= lane(t.visc);
    a[kMu] = std::max(a[kMu], lane(t.negmu));
    if (with_acc)
      for (int d = 0; d < D; ++d) a[d] += lane(t.acc[d]);
    if constexpr (Heat) a[kHeat] -= lane(t.heat);
  }
  // The same into two-lane sums.
  static inline void add2(v2d *a, const Terms<v2d> &t)
  {
    a[kD] += t.dsum;
    a[kVisc] -= t.visc;
    a[kMu] = pair::vmax(a[kMu], t.negmu);
    for (int d = 0; d < D; ++d) a[d] += t.acc[d];
    if constexpr (Heat) a[kHeat] -= t.heat;
  }

  // The self term (j = i) of a ring: the hoop self-force of eqs. (24)-(25).
  inline void init(int k, double *a) const
  {
    for (int q = 0; q < kStride; ++q) a[q] = 0.0;
    if constexpr (kRing) {
      double W, q1, b;
      B::kernel(0.0, k, k, W, q1, b);
      const P<double> I = load(k);
      double udot = 0.0;
      if constexpr (Switched) {
        const PG<double> G = load_g(k);
        udot = switched_dot(G, G, 0.0, q1, b, k_);
      }
      Terms<double> ti, tj;
      terms<double, true, false>(I, I, 0.0, W, q1, k_, ti, tj, udot);
      add(a, ti, 0, k_.hoop);
    }
  }
  // k's side of pairs (f, k): the same operations as in f's sweep, so the same bits.
  inline void seconds(int k, const int *fs, const double *q2s, int n, SweepScratch &s, double *a) const
  {
    const typename B::Kernels kn = B::kernels(k, fs, q2s, n, s);
    const double *__restrict W = kn.w;
    const double *__restrict Q = kn.q1;
    const pair::Coefficients K = k_;
    const double *__restrict U = s.u.data();
    if constexpr (Switched)
      if (K.limiter != PhysicsOptions::Limiter::none) switched_dots<false>(k, fs, q2s, n, kn, s.u.data());
    const P<double> J = load(k);
    double ak[kStride];
    for (int q = 0; q < kStride; ++q) ak[q] = a[q];
    for (int t = 0; t < n; ++t) {
      const P<double> I = load(fs[t]);
      Terms<double> ti, tj;
      terms<double, false, true>(I, J, q2s[t], W[t], Q[t], K, ti, tj, Switched ? U[t] : 0.0);
      add(ak, tj, 0, true);
    }
    for (int q = 0; q < kStride; ++q) a[q] = ak[q];
  }
  inline void first(int k, const int *js, const double *q2s, int n, int split, SweepScratch &s, double *acc) const
  {
    const typename B::Kernels kn = B::kernels(k, js, q2s, n, s);
    const double *__restrict W = kn.w;
    const double *__restrict Q = kn.q1;
    const pair::Coefficients K = k_;
    const double *__restrict U = s.u.data();
    if constexpr (Switched)
      if (K.limiter != PhysicsOptions::Limiter::none) switched_dots<true>(k, js, q2s, n, kn, s.u.data());
    const P<double> I1 = load(k);
    const P<v2d> I = splat(I1);
    double *ak = acc + std::size_t(kStride) * k;
    v2d a2[kStride];
    for (int q = 0; q < kStride; ++q) a2[q] = v2d{ak[q], q == kMu ? ak[q] : 0.0};
    int t = 0;
    for (; t + 1 < n; t += 2) {
      const int j0 = js[t], j1 = js[t + 1];
      const P<v2d> J = load2(j0, j1);
      Terms<v2d> ti, tj;
      terms<v2d, true, true>(I, J, v2d{q2s[t], q2s[t + 1]}, v2d{W[t], W[t + 1]}, v2d{Q[t], Q[t + 1]}, K, ti, tj,
                             Switched ? v2d{U[t], U[t + 1]} : v2d{});
      add2(a2, ti);
      if (t < split) add(acc + std::size_t(kStride) * j0, tj, 0, true);
      if (t + 1 < split) add(acc + std::size_t(kStride) * j1, tj, 1, true);
    }
    double tail[kStride];
    for (int q = 0; q < kStride; ++q) tail[q] = a2[q][0];
    if (t < n) {
      const int j = js[t];
      const P<double> J = load(j);
      Terms<double> ti, tj;
      terms<double, true, true>(I1, J, q2s[t], W[t], Q[t], K, ti, tj, Switched ? U[t] : 0.0);
      add(tail, ti, 0, true);
      if (t < split) add(acc + std::size_t(kStride) * j, tj, 0, true);
    }
    for (int q = 0; q < kStride; ++q) ak[q] = q == kMu ? std::max(tail[q], a2[q][1]) : tail[q] + a2[q][1];
  }
  inline void finish(int k, const double *a) const
  {
    double *fi = out.template motion<D>(k, B::v, a, a[kMu]);
    if (!fi) return;
    const StateLayout &L = *out.layout;
    const double Dsum = k_.two_h2 * a[kD]; // the velocity divergence (eq. 32)
    if (L.rho >= 0) fi[L.rho] = -Dsum;     // continuity
    fi[L.e] = pair::gas_energy_rate(sig[k], Dsum, a[kVisc], a[kHeat]); // eq. (32)
    if constexpr (Evolved) // div v_i = -(drho_i/dt) / rho_i
      fi[L.alpha] = physics::alpha_rate(B::alpha[k], Dsum / rho[k], c[k], k_.h, k_.alpha_model);
  }
};

// A solid (RZ with deviatoric stress): sums a[0..2) acceleration, a[2..6)
// D_rr, D_zz, D_tt, D_rz (weight m_j), a[6..11) E_rr, E_zz, E_tt, E_rz, spin
// (weight m_j / rho_j), a[11] viscous heating, a[12] heat flux, a[13] max |mu|.
// Switched, Evolved: as for GasBody. Art: Monaghan's artificial stress in the momentum (pair_terms.hpp).
template <bool Heat, bool Switched = false, bool Art = false, bool Evolved = false>
struct SolidBody : BodyBase<GeometryPolicy<Geometry::rz>> {
  using B = BodyBase<GeometryPolicy<Geometry::rz>>;
  static constexpr int kStride = 16;
  static constexpr int kDrr = 2, kDzz = 3, kDtt = 4, kDrz = 5, kErr = 6, kEzz = 7, kEtt = 8, kErz = 9, kOm = 10,
                       kVisc = 11, kHeat = 12, kMu = 13;
  const double *c = nullptr, *rho = nullptr, *e = nullptr, *vol = nullptr;
  const double *srr = nullptr, *szz = nullptr, *srz = nullptr, *stt = nullptr; // sigma / rho^2
  const double *s_rr = nullptr, *s_zz = nullptr, *s_rz = nullptr;             // deviator
  const double *Rrr = nullptr, *Rzz = nullptr, *Rrz = nullptr, *Rtt = nullptr; // artificial stress (Art)
  const double *dmg_keep = nullptr, *dmg_rate = nullptr;                     // damage (layout.dmg >= 0)
  const double *p = nullptr, *eps_p = nullptr;                                // for a flow stress model
  const int *mat = nullptr;
  const std::vector<Material> *materials = nullptr;
  pair::Coefficients k_{};
  RateRows out{};

  void bind(const Particles &Pa, const kernel::PairKernel &kern, const pair::Coefficients &K, const RateRows &rows,
            const std::vector<Material> &mats)
  {
    bind_base(Pa, kern);
    c = Pa.c.data();
    rho = Pa.rho.data();
    e = Pa.e.data();
    vol = Pa.vol.data();
    srr = Pa.sig_rr.data();
    szz = Pa.sig_zz.data();
    srz = Pa.sig_rz.data();
    stt = Pa.sig_tt.data();
    s_rr = Pa.s_rr.data();
    s_zz = Pa.s_zz.data();
    s_rz = Pa.s_rz.data();
    p = Pa.p.data();
    eps_p = Pa.eps_p.data();
    mat = Pa.mat.data();
    if constexpr (Switched) bind_switches(Pa);
    if constexpr (Evolved) bind_alpha(Pa);
    if constexpr (Art) {
      Rrr = Pa.as_rr.data();
      Rzz = Pa.as_zz.data();
      Rrz = Pa.as_rz.data();
      Rtt = Pa.as_tt.data();
    }
    dmg_keep = Pa.dmg_keep.data();
    dmg_rate = Pa.dmg_rate.data();
    materials = &mats;
    k_ = K;
    out = rows;
  }

  struct P {
    double x[2], v[2], m, c, rho, vol, e;
    pair::Stress s;
    double g[Switched ? 5 : 1], f; // Switched: velocity gradient, Balsara factor
    pair::ArtificialStress R;      // Art only
    double a;                      // Evolved: alpha_i
  };
  inline P load(int i) const
  {
    P q{{x[0][i], x[1][i]}, {v[0][i], v[1][i]}, m[i], c[i], rho[i], vol[i], Heat ? e[i] : 0.0,
        pair::Stress{x[0][i], srr[i], szz[i], srz[i], stt[i]}, {}, 1.0, pair::ArtificialStress{},
        Evolved ? alpha[i] : 0.0};
    if constexpr (Switched) {
      for (int u = 0; u < 5; ++u) q.g[u] = grad[std::size_t(5) * i + u];
      q.f = bal[i];
    }
    if constexpr (Art) q.R = pair::ArtificialStress{Rrr[i], Rzz[i], Rrz[i], Rtt[i]};
    return q;
  }

  // One particle's side of a pair: particle A's sums a from partner Q, with
  // d_A^r = dA, d_Q^r = dQ, dz = z_A - z_Q, dvz = v_A^z - v_Q^z, de = e_A - e_Q
  // (the pair is symmetric under A <-> Q with dz, dvz, de changing sign, so
  // the two sides are this one function).
  static inline __attribute__((always_inline)) void side(const P &A, const P &Q, double dA, double dQ, double dz,
                                                         double dvz, double de, double W, double b, double R1,
                                                         double B_zz, double PU, double Pi, double mu, double hq,
                                                         double fn, bool force, const pair::Coefficients &K,
                                                         double *__restrict a)
  {
    const double mW = Q.m * W, VW = W * Q.vol;
    const pair::Brackets Bk = pair::velocity_brackets(A.v[0], Q.x[0], Q.v[0], dA, dQ, dz, dvz, b, R1);
    a[kDrr] += mW * Bk.rr;
    a[kDzz] += mW * B_zz;
    a[kDtt] += mW * Bk.tt;
    a[kDrz] += mW * Bk.rz;
    a[kErr] += VW * Bk.rr;
    a[kEzz] += VW * B_zz;
    a[kEtt] += VW * Bk.tt;
    a[kErz] += VW * Bk.rz;
    a[kOm] += VW * Bk.w;
    a[kVisc] -= mW * PU;
    a[kMu] = std::max(a[kMu], -mu);
    if constexpr (Heat) a[kHeat] -= pair::heat_conduction(Q.m, hq, de); // eq. (40)
    if (force) {
      if constexpr (Art) pair::solid_momentum(A.s, Q.s, A.R, Q.R, fn, mW, dA, dQ, dz, b, R1, Pi, K, a[0], a[1]);
      else pair::solid_momentum(A.s, Q.s, mW, dA, dQ, dz, b, R1, Pi, K, a[0], a[1]); // eqs. (24)-(25)
    }
  }

  template <bool AddI, bool AddJ, bool Self>
  static inline __attribute__((always_inline)) void interact(const P &I, const P &J, double q2, double W, double q1,
                                                             double b, const pair::Coefficients &K,
                                                             double *__restrict ai, double *__restrict aj)
  {
    const pair::PairGeometry<double, 2> g = pair::pair_geometry<true, 2>(I.x, J.x, I.v, J.v, q2, q1);
    const pair::ViscosityCoefficients<double> ab = pair::viscosity_coefficients<Evolved>(I.a, J.a, K);
    pair::Viscosity<double> q;
    if constexpr (Switched)
      q = pair::switched_viscosity(pair::switched_dot<true, 2>(g, I.g, J.g, I.x[0], J.x[0], q1, b, K), g.dist2, I.f,
                                   J.f, I.c, J.c, I.rho, J.rho, ab, K);
    else
      q = pair::artificial_viscosity(g.dot, g.dist2, I.c, J.c, I.rho, J.rho, ab, K);
    const double PU = pair::viscous_heating(q.Pi, g.Udd, K);
    const double R1 = 1.0 - q1;
    const double dz = g.dx[1], dvz = I.v[1] - J.v[1];
    const double B_zz = dvz * dz; // eqs. (32), (34)
    double hq = 0.0, de = 0.0;
    if constexpr (Heat) {
      hq = pair::heat_flux_factor(W, q, K);
      de = I.e - J.e;
    }
    double fn = 0.0; // the artificial stress's f_ij^n (none on the ring's self term)
    if constexpr (Art && !Self) fn = pair::artificial_stress_factor(q2, K);
    if constexpr (AddI)
      side(I, J, g.di0, g.dj0, dz, dvz, de, W, b, R1, B_zz, PU, q.Pi, q.mu, hq, fn, !Self || K.hoop, K, ai);
    if constexpr (AddJ) side(J, I, g.dj0, g.di0, -dz, -dvz, -de, W, b, R1, B_zz, PU, q.Pi, q.mu, hq, fn, true, K, aj);
  }

  // The self term (j = i): the hoop self-force and the ring's own strain rates.
  inline void init(int k, double *a) const
  {
    for (int q = 0; q < kStride; ++q) a[q] = 0.0;
    double W, q1, b;
    kernel(0.0, k, k, W, q1, b);
    const P I = load(k);
    interact<true, false, true>(I, I, 0.0, W, q1, b, k_, a, nullptr);
  }
  inline void seconds(int k, const int *fs, const double *q2s, int n, SweepScratch &s, double *a) const
  {
    const Kernels kn = kernels(k, fs, q2s, n, s);
    const double *__restrict W = kn.w;
    const double *__restrict Q = kn.q1;
    const double *__restrict Bf = kn.b;
    const pair::Coefficients K = k_;
    const P J = load(k);
    double ak[kStride];
    for (int q = 0; q < kStride; ++q) ak[q] = a[q];
    for (int t = 0; t < n; ++t) {
      const P I = load(fs[t]);
      interact<false, true, false>(I, J, q2s[t], W[t], Q[t], Bf[t], K, nullptr, ak);
    }
    for (int q = 0; q < kStride; ++q) a[q] = ak[q];
  }
  inline void first(int k, const int *js, const double *q2s, int n, int split, SweepScratch &s, double *acc) const
  {
    const Kernels kn = kernels(k, js, q2s, n, s);
    const double *__restrict W = kn.w;
    const double *__restrict Q = kn.q1;
    const double *__restrict Bf = kn.b;
    const pair::Coefficients K = k_;
    const P I = load(k);
    double ak[kStride];
    for (int q = 0; q < kStride; ++q) ak[q] = acc[std::size_t(kStride) * k + q];
    for (int t = 0; t < split; ++t) {
      const int j = js[t];
      const P J = load(j);
      interact<true, true, false>(I, J, q2s[t], W[t], Q[t], Bf[t], K, ak, acc + std::size_t(kStride) * j);
    }
    for (int t = split; t < n; ++t) {
      const P J = load(js[t]);
      interact<true, false, false>(I, J, q2s[t], W[t], Q[t], Bf[t], K, ak, nullptr);
    }
    for (int q = 0; q < kStride; ++q) acc[std::size_t(kStride) * k + q] = ak[q];
  }
  inline void finish(int k, const double *a) const
  {
    double *fi = out.motion<2>(k, v, a, a[kMu]);
    if (!fi) return;
    const StateLayout &L = *out.layout;
    const double sign = out.sign[k];
    const double two_h2 = k_.two_h2, one_h2 = k_.one_h2;
    const double D_rr = two_h2 * a[kDrr], D_zz = two_h2 * a[kDzz], D_tt = two_h2 * a[kDtt], D_rz = one_h2 * a[kDrz];
    if (L.rho >= 0) fi[L.rho] = -(D_rr + D_zz + D_tt); // continuity
    if constexpr (Evolved) // div v_i = -(drho_i/dt) / rho_i, before damage's correction of drho
      fi[L.alpha] = physics::alpha_rate(alpha[k], (D_rr + D_zz + D_tt) / rho[k], c[k], k_.h, k_.alpha_model);
    const pair::Stress s{x[0][k], srr[k], szz[k], srz[k], stt[k]};
    fi[L.e] = pair::solid_energy_rate(s, D_rr, D_zz, D_tt, D_rz, a[kVisc], a[kHeat]); // eq. (32)
    const Material &mt = (*materials)[mat[k]];
    if (mt.has_strength()) { // eqs. (33)-(36) and the Jaumann rate
      const physics::StrainRate eps{two_h2 * a[kErr], two_h2 * a[kEzz], two_h2 * a[kEtt], one_h2 * a[kErz]};
      const physics::Deviator S{s_rr[k], s_zz[k], s_rz[k]};
      double G = mt.shear_modulus, Y = mt.yield;
      if (mt.flow.varies()) { // Johnson-Cook, Steinberg-Guinan (physics/flow_stress.hpp)
        const double rate = physics::equivalent_rate(eps);
        const physics::FlowResult fr =
            physics::flow_stress(mt.flow, G, Y, {eps_p[k], rate, e[k], p[k], rho[k] / mt.reference_density()});
        G = fr.shear_modulus, Y = fr.yield;
        if (out.eps_dot) out.eps_dot[k] = rate;
      }
      const physics::StressRate sr = physics::deviatoric_rate(S, eps, one_h2 * a[kOm], G, Y);
      fi[L.s_rr] = sr.dS.rr;
      fi[L.s_zz] = sr.dS.zz;
      fi[L.s_rz] = sign * sr.dS.rz;
      fi[L.eps_p] = sr.deps_p;
    } else {
      fi[L.s_rr] = fi[L.s_zz] = fi[L.s_rz] = fi[L.eps_p] = 0.0;
    }
    if (L.dmg >= 0) { // physics/damage.hpp (the rate from equation_of_state)
      fi[L.dmg] = dmg_rate[k];
      if (L.rho >= 0) fi[L.rho] = physics::damaged_density_rate(fi[L.rho], dmg_keep[k]);
    }
  }
};

} // namespace csph
