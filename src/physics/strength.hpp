// Material strength: deviatoric stress with Hooke's law and the Jaumann rate,
// elastic-perfectly-plastic von Mises flow (rate form and radial return), and
// the spall (tension) limiter. Axisymmetric RZ components.
//
// Units: stresses, shear modulus and yield strength in Mbar; strain rates and
// spin in 1/us; plastic strain dimensionless.
//
// Sign conventions (docs/constitutive.md): S is the
// deviatoric stress in the usual tension-positive sense; the SPH momentum
// equation (paper eq. 1) uses sigma = P I - S (compression positive). The
// RZ components are rr, zz, rz and the hoop component theta-theta; S is
// traceless, S_tt = -(S_rr + S_zz), and S_rt = S_zt = 0 by axisymmetry
// (no swirl). Only S_rr, S_zz, S_rz are state variables.
//
// Tensor contraction in RZ (the full 3x3 tensor, hoop term and both
// off-diagonal rz/zr entries included):
//   A:B = A_rr B_rr + A_zz B_zz + A_tt B_tt + 2 A_rz B_rz.
//   J2 = (1/2) S:S,  von Mises stress q = sqrt(3 J2).
//
// Jaumann rate (derivation). Velocity gradient L_ij = dU_i/dx_j; strain rate
// D = (L + L^T)/2 (StrainRate, eqs. 33-36 of the paper), spin
// W = (L - L^T)/2, whose only RZ component is
//   W_rz = omega_rz = (1/2)(dU_r/dz - dU_z/dr),  W_zr = -omega_rz
// (W_rt = W_zt = 0 without swirl: the hoop direction does not rotate).
// For a rigid rotation x = R(t) X, L = dR/dt R^T = W, and a stress carried
// with the body is S(t) = R S0 R^T, so
//   dS/dt = dR/dt S0 R^T + R S0 dR^T/dt = W S - S W   (W^T = -W).
// Hooke's law holds in the co-rotating frame, hence
//   dS/dt = 2 mu (D - (1/3) tr(D) I) + W S - S W.
// In the rz block, with S = [[a, b], [b, c]] (a = S_rr, b = S_rz, c = S_zz)
// and W = [[0, w], [-w, 0]]:
//   W S = [[ w b,  w c], [-w a, -w b]],  S W = [[-w b,  w a], [-w c,  w b]],
//   W S - S W = [[2 w b, w (c - a)], [w (c - a), -2 w b]],
// i.e.  dS_rr += +2 w S_rz,  dS_zz += -2 w S_rz,  dS_rz += w (S_zz - S_rr),
// and dS_tt gets no rotation term (consistent with S_tt = -(S_rr + S_zz)).
// For constant w the solution is S(t) = R S0 R^T with
// R = exp(W t) = [[cos wt, sin wt], [-sin wt, cos wt]] (checked by a test).
// The rotation terms are orthogonal to S (S:(W S - S W) = 0), so they leave
// J2 unchanged.
//
// Plasticity, elastic-perfectly plastic von Mises, yield strength Y (Y0 of
// Table I): the yield surface is q = sqrt(3 J2) = Y, i.e. S:S = (2/3) Y^2.
//  - Rate form (for the explicit ODE integrator): at yield and loading
//    (S:D' > 0, D' = deviatoric part of D), the plastic strain rate is
//      Dp = lambda S, lambda = (S:D')/(S:S)        (normality, consistency)
//    and the stress rate is
//      dS/dt = 2 mu (D' - Dp) + W S - S W,
//    which gives d(J2)/dt = S:dS/dt = 2 mu (S:D' - S:D') = 0.
//    Equivalent plastic strain eps_p = int sqrt((2/3) Dp:Dp) dt, so
//      deps_p/dt = sqrt(2/3) lambda |S| = sqrt(2/3) (S:D') / sqrt(S:S)
//    (= (S:D')/Y on the yield surface; the plastic power is
//    S:Dp = S:D' = Y deps_p/dt).
//  - Radial return (after each step, to remove drift off the surface): if
//    q > Y, S <- (Y/q) S; the equivalent plastic strain increment is
//    (q - Y)/(3 mu) (|dS| = sqrt(2/3)(q - Y) = 2 mu |dEp|, and
//    sqrt(2/3)|dEp| = (q - Y)/(3 mu)).
// Plastic work needs no separate term: the energy equation's stress power
// (1/rho) S:D already contains S:Dp.
//
// Everything here is a pure function: no PETSc, no I/O, no exceptions.
#pragma once

#include <cmath>

namespace csph::physics {

// Deviatoric stress, tension positive, Mbar. S_tt is derived (traceless).
struct Deviator {
  double rr, zz, rz;
  double tt() const { return -(rr + zz); }
};

// Strain rate tensor D, extension positive, 1/us. rz is the tensor
// component (1/2)(dU_r/dz + dU_z/dr) (not the engineering shear rate).
struct StrainRate {
  double rr, zz, tt, rz;
};

// Result of deviatoric_rate: dS/dt (Mbar/us) and d(eps_p)/dt (1/us).
struct StressRate {
  Deviator dS;
  double deps_p;
};

// tr(D) = D_rr + D_zz + D_tt (1/us): the volumetric strain rate.
inline double trace(const StrainRate &d) { return d.rr + d.zz + d.tt; }

// Deviatoric part D' = D - (1/3) tr(D) I.
inline StrainRate deviatoric_part(const StrainRate &d)
{
  const double m = trace(d) / 3.0;
  return {d.rr - m, d.zz - m, d.tt - m, d.rz};
}

// S:D = S_rr D_rr + S_zz D_zz + S_tt D_tt + 2 S_rz D_rz (Mbar/us). Equal to
// S:D' because S is traceless.
inline double contract(const Deviator &s, const StrainRate &d)
{
  return s.rr * d.rr + s.zz * d.zz + s.tt() * d.tt + 2.0 * s.rz * d.rz;
}

// A:B for two deviators (hoop term included).
inline double contract(const Deviator &a, const Deviator &b)
{
  return a.rr * b.rr + a.zz * b.zz + a.tt() * b.tt() + 2.0 * a.rz * b.rz;
}

// J2 = (1/2)(S_rr^2 + S_zz^2 + S_tt^2 + 2 S_rz^2)  (Mbar^2).
inline double j2(const Deviator &s)
{
  const double tt = s.tt();
  return 0.5 * (s.rr * s.rr + s.zz * s.zz + tt * tt + 2.0 * s.rz * s.rz);
}

// von Mises equivalent stress q = sqrt(3 J2) (Mbar). For a uniaxial stress
// sigma along one axis (deviator (2/3, -1/3, -1/3) sigma) q = |sigma|.
inline double von_mises(const Deviator &s) { return std::sqrt(3.0 * j2(s)); }

// Relative tolerance below the yield surface at which deviatoric_rate treats
// a state as "at yield" (so that round-off after a radial return does not
// switch plastic flow off).
inline constexpr double kYieldSurfaceTolerance = 1e-12;

// dS/dt and d(eps_p)/dt for elastic-perfectly-plastic von Mises flow with
// the Jaumann rate (see the derivation above):
//   elastic (q < Y (1 - 1e-12), or S:D' <= 0 = neutral/unloading):
//     dS = 2 mu D' + (W S - S W),                 deps_p = 0;
//   plastic (q >= Y (1 - 1e-12) and S:D' > 0):
//     dS = 2 mu (D' - (S:D')/(S:S) S) + (W S - S W),
//     deps_p = sqrt(2/3) (S:D') / sqrt(S:S).
// S (Mbar), eps = D (1/us), omega_rz = (1/2)(dU_r/dz - dU_z/dr) (1/us),
// mu shear modulus (Mbar), yield Y (Mbar). yield <= 0 means no strength
// (fluid): the rate is zero (S is expected to be zero; radial_return sets it).
inline StressRate deviatoric_rate(const Deviator &S, const StrainRate &eps,
                                  double omega_rz, double mu, double yield)
{
  if (!(yield > 0.0))
    return {{0.0, 0.0, 0.0}, 0.0};
  StrainRate d = deviatoric_part(eps);
  double deps_p = 0.0;
  const double ss = contract(S, S);
  const double sd = contract(S, d);
  const double ylim = yield * (1.0 - kYieldSurfaceTolerance);
  // q >= ylim  <=>  (3/2) S:S >= ylim^2 (both sides >= 0)
  if (sd > 0.0 && ss > 0.0 && 1.5 * ss >= ylim * ylim) {
    const double lambda = sd / ss;
    d.rr -= lambda * S.rr;
    d.zz -= lambda * S.zz;
    d.rz -= lambda * S.rz;
    // (d.tt is not needed: dS_tt = -(dS_rr + dS_zz))
    deps_p = std::sqrt(2.0 / 3.0) * sd / std::sqrt(ss);
  }
  const double rot_rr = 2.0 * omega_rz * S.rz;
  StressRate r;
  r.dS.rr = 2.0 * mu * d.rr + rot_rr;
  r.dS.zz = 2.0 * mu * d.zz - rot_rr;
  r.dS.rz = 2.0 * mu * d.rz + omega_rz * (S.zz - S.rr);
  r.deps_p = deps_p;
  return r;
}

// Radial return onto the von Mises surface, applied after each time step.
// If q = von_mises(S) > yield > 0: S <- (yield/q) S, and
// *deps_p_increment = (q - yield)/(3 mu) (0 if mu <= 0); returns true.
// If q <= yield: S is left untouched (bitwise), *deps_p_increment = 0,
// returns false.
// If yield <= 0 ("no strength"): S is set to 0, *deps_p_increment = 0 (no
// plastic strain is booked for a fluid); returns true iff S was nonzero.
// deps_p_increment may be nullptr.
bool radial_return(Deviator &S, double yield, double *deps_p_increment, double mu);

// Spall (tension cutoff): the pressure carried is max(p, p_spall_min), with
// p compression positive and p_spall_min <= 0 the (negative) spall strength,
// Mbar. Tension beyond the spall strength is not carried: the material is
// treated as fractured for that evaluation (no damage memory is kept). A NaN
// p is passed through.
inline double spall_limited_pressure(double p, double p_spall_min)
{
  return p < p_spall_min ? p_spall_min : p;
}

}  // namespace csph::physics
