// Equations of state: ideal gas (Noh problem) and Mie-Grueneisen with a
// linear Us-up Hugoniot (metals of Petschek & Libersky 1993, Table I).
//
// Units: density g/cm^3, specific internal energy cm^2/us^2 (= Mbar cm^3/g),
// pressure Mbar (compression positive), sound speed cm/us.
//
// The paper defers the EOS to its companion "HSLH" (Libersky et al., JCP 109,
// 67 (1993)); the forms below are the standard ones of that family of codes
// (docs/constitutive.md). Everything here is a pure
// function: no PETSc, no I/O, no global state, no exceptions. Failure is
// reported through EosState::status; the values returned with a non-ok status
// are still finite so that a caller can finish the current evaluation and
// stop the run cleanly with a message.
#pragma once

#include <cmath>

namespace csph::physics {

enum class EosStatus : int {
  ok = 0,
  // Mie-Grueneisen only: the density is at or beyond the cap
  // eta_cap = kMieGruneisenMaxSEta / s (just short of the pole eta = 1/s of
  // the linear Us-up Hugoniot). p and c are those of the capped density,
  // rho_cap = rho0 / (1 - eta_cap); the caller is expected to stop the run.
  compression_limit = 1,
  // rho <= 0, or rho or e not finite. p = c = 0 is returned.
  invalid_state = 2,
};

// Human-readable name of a status, for the caller's error message.
const char *to_string(EosStatus status);

struct EosState {
  double p;  // pressure, Mbar (compression positive)
  double c;  // adiabatic sound speed, cm/us (>= 0)
  EosStatus status;
};

// ---------------------------------------------------------------------------
// Ideal gas
//   P = (gamma - 1) rho e
//   c = sqrt(gamma P / rho) = sqrt(gamma (gamma - 1) e)   for e > 0,
//   c = 0                                                  for e <= 0.
// For e < 0 the (negative) pressure is returned as is, with c = 0; whether a
// negative energy is an error is the caller's decision.
struct IdealGas {
  double gamma;  // ratio of specific heats (5/3 for the Noh problem)
};

inline EosState evaluate(const IdealGas &g, double rho, double e)
{
  if (!(rho > 0.0) || !std::isfinite(rho) || !std::isfinite(e))
    return {0.0, 0.0, EosStatus::invalid_state};
  const double p = (g.gamma - 1.0) * rho * e;
  const double c = e > 0.0 ? std::sqrt(g.gamma * (g.gamma - 1.0) * e) : 0.0;
  return {p, c, EosStatus::ok};
}

// ---------------------------------------------------------------------------
// Mie-Grueneisen with a linear shock-velocity / particle-velocity Hugoniot
// Us = c0 + s up (HSLH; Table I of Petschek & Libersky gives rho0, C = c0, S
// = s and Gamma = gamma0).
//
// Compression eta = 1 - rho0/rho (> 0 in compression).
//
// Reference curve (the principal Hugoniot from rho0, e = 0, P = 0):
//   eta > 0 :  P_H = rho0 c0^2 eta / (1 - s eta)^2
//              E_H = P_H eta / (2 rho0)           (Rankine-Hugoniot energy)
//   eta <= 0:  P_H = rho0 c0^2 eta                 (linear acoustic branch)
//              E_H = 0
// Choice for tension: the acoustic branch with E_H = 0 is the usual hydrocode
// choice (HSLH, AUTODYN, CTH "Mie-Grueneisen" option). It joins the
// compression branch with continuous P_H, dP_H/deta (= rho0 c0^2 on both
// sides) and E_H, dE_H/deta (= 0 on both sides), so P and c are continuous
// across eta = 0; only second derivatives jump.
//
// Off the Hugoniot (Grueneisen form with Gamma rho = Gamma0 rho0 constant):
//   P = P_H + gamma0 rho0 (e - E_H)
// Choice: Gamma rho = const is the thermodynamically consistent "Gamma/V =
// const" closure (dP/de|_rho is density independent), rather than Gamma =
// Gamma0 at every density, which is equally common; the difference is
// O(eta) in the thermal pressure only.
//
// Sound speed (adiabatic): c^2 = dP/drho|_s = dP/drho|_e + (P/rho^2) dP/de|_rho.
// With x = 1 - eta = rho0/rho, d(eta)/d(rho) = rho0/rho^2 = x^2/rho0,
//   eta > 0 : dP_H/deta = rho0 c0^2 (1 + s eta) / (1 - s eta)^3,
//             dE_H/deta = c0^2 eta / (1 - s eta)^3,
//             dP/drho|_e = x^2 c0^2 (1 + (s - gamma0) eta) / (1 - s eta)^3
//   eta <= 0: dP/drho|_e = x^2 c0^2
//   dP/de|_rho = gamma0 rho0, so (P/rho^2) dP/de = x^2 gamma0 P / rho0, and
//   c^2 = x^2 [ K(eta) + gamma0 P / rho0 ],
//   K = c0^2 (1 + (s - gamma0) eta)/(1 - s eta)^3 (eta > 0), c0^2 (eta <= 0).
// At (rho0, e = 0): c = c0 exactly.
//
// Sound-speed floor: c^2 >= (kMieGruneisenMinSoundSpeedFraction c0)^2.
// The isentropic c^2 above goes to zero and then negative only in deep
// tension with little energy (at e = 0 where 1 + gamma0 eta <= 0, i.e.
// rho <= rho0 / (1 + 1/gamma0) ~ 0.6-0.67 rho0 for Table I). The linear
// tension branch was never fitted there, and a material that far in tension
// has long spalled: the spall limiter (strength.hpp) caps the tension at
// |P| <= ~0.01-0.03 Mbar, reached at |eta| <~ 0.02 for e = 0. The floor is
// therefore a numerical safeguard for the CFL time step and the linear
// artificial-viscosity term, which both need c > 0 and finite, for the
// expanding debris of spalled material. 0.1 c0 is far below any physical
// wave speed of the material, so the floor never shortens the time step,
// and it is inactive wherever the isentropic formula holds (the unit tests
// check the unfloored formula against a finite-difference isentrope).
//
// Compression cap: the linear Us-up Hugoniot has a pole at eta = 1/s
// (rho = rho0 s/(s - 1)). For eta >= eta_cap = kMieGruneisenMaxSEta / s the
// state is evaluated at eta_cap (P and c are continuous there, finite and
// positive) and status = compression_limit is returned. At s eta = 0.95,
// P_H = 400 rho0 c0^2 eta (~ 340 Mbar for copper), two orders of magnitude
// beyond any pressure of the paper's impacts (<~ 2 Mbar, s eta <~ 0.6), so a
// particle reaching it signals a numerical failure, not physics. For s <= 0
// there is no pole and no cap.
struct MieGruneisen {
  double rho0;    // reference density, g/cm^3
  double c0;      // bulk sound speed, Us-up intercept C, cm/us
  double s;       // Us-up slope S (dimensionless)
  double gamma0;  // Grueneisen coefficient at rho0 (dimensionless)
};

inline constexpr double kMieGruneisenMaxSEta = 0.95;
inline constexpr double kMieGruneisenMinSoundSpeedFraction = 0.1;

// Density at which compression_limit starts: rho0 / (1 - 0.95/s) (infinity
// for s <= 0.95, where the cap lies beyond eta = 1).
double compression_limit_density(const MieGruneisen &m);

// Parameter sanity (rho0 > 0, c0 > 0, s >= 0, gamma0 >= 0, all finite).
// Returns nullptr when valid, else a static message naming the fault.
const char *validate(const MieGruneisen &m);

inline EosState evaluate(const MieGruneisen &m, double rho, double e)
{
  if (!(rho > 0.0) || !std::isfinite(rho) || !std::isfinite(e))
    return {0.0, 0.0, EosStatus::invalid_state};
  double eta = 1.0 - m.rho0 / rho;
  EosStatus status = EosStatus::ok;
  if (m.s > 0.0) {
    const double eta_cap = kMieGruneisenMaxSEta / m.s;
    if (eta >= eta_cap) {
      eta = eta_cap;
      status = EosStatus::compression_limit;
    }
  }
  const double c02 = m.c0 * m.c0;
  double p_h, e_h, k;
  if (eta > 0.0) {
    const double d = 1.0 - m.s * eta;
    const double d2 = d * d;
    p_h = m.rho0 * c02 * eta / d2;
    e_h = 0.5 * p_h * eta / m.rho0;
    k = c02 * (1.0 + (m.s - m.gamma0) * eta) / (d2 * d);
  } else {
    p_h = m.rho0 * c02 * eta;
    e_h = 0.0;
    k = c02;
  }
  const double p = p_h + m.gamma0 * m.rho0 * (e - e_h);
  const double x = 1.0 - eta;  // rho0 / rho (at the capped density)
  const double c2 = x * x * (k + m.gamma0 * p / m.rho0);
  const double fl = kMieGruneisenMinSoundSpeedFraction * m.c0;
  const double c2_floor = fl * fl;
  return {p, std::sqrt(c2 > c2_floor ? c2 : c2_floor), status};
}

}  // namespace csph::physics
