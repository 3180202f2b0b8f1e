// A material: an equation of state and, for solids, elastic-plastic strength.
// Units: cm, g, us; pressure, moduli and yield stress in Mbar.
#pragma once

#include <cmath>
#include <string>

#include "physics/eos.hpp"
#include "physics/flow_stress.hpp"

namespace csph {

enum class EosKind { ideal_gas, mie_gruneisen };

struct Material {
  std::string name;
  EosKind eos = EosKind::ideal_gas;
  physics::IdealGas gas{5.0 / 3.0};
  physics::MieGruneisen mg{1.0, 0.0, 0.0, 0.0};
  double shear_modulus = 0.0;  // mu (Mbar); 0: no strength (a fluid)
  double yield = 0.0;          // von Mises yield stress Y0 (Mbar)
  double spall_pressure = 0.0; // most negative pressure carried (Mbar, <= 0); 0: no limit
  physics::FlowStress flow;    // the yield model: epp (Table I: yield, shear_modulus), Johnson-Cook, Steinberg-Guinan

  bool has_strength() const { return shear_modulus > 0.0; }
  // The longitudinal sound speed of the material at rest, sqrt(c0^2 + 4 G0 / (3 rho0))
  // (cm/us; Mie-Grueneisen solids, else 0): the scale of damage's crack speed
  // (physics/damage.hpp), a material constant as in Benz & Asphaug (1995).
  double longitudinal_speed_at_rest() const
  {
    if (eos != EosKind::mie_gruneisen) return 0.0;
    return std::sqrt(mg.c0 * mg.c0 + 4.0 * shear_modulus / (3.0 * mg.rho0));
  }
  double reference_density() const { return eos == EosKind::mie_gruneisen ? mg.rho0 : 0.0; }
  // The shear modulus at pressure p, density rho, energy e: G(P, T) of
  // Steinberg-Guinan, else the constant shear_modulus.
  double shear_modulus_at(double p, double rho, double e) const
  {
    if (flow.model != physics::StrengthModel::steinberg_guinan) return shear_modulus;
    return shear_modulus * physics::steinberg_guinan_factor(flow.sg, p, rho / mg.rho0, physics::temperature(flow, e));
  }

  physics::EosState pressure(double rho, double e) const
  {
    physics::EosState s = eos == EosKind::ideal_gas ? physics::evaluate(gas, rho, e)
                                                    : physics::evaluate(mg, rho, e);
    // Tension beyond the spall strength is not carried. Where the cap holds,
    // the pressure no longer responds to the density (dP/drho = 0), so the
    // linear tension branch's sound speed c0 rho0/rho, which grows without
    // bound in expanding debris and would only shrink the time step, gives
    // way to the Mie-Grueneisen sound-speed floor.
    if (spall_pressure < 0.0 && s.p < spall_pressure) {
      s.p = spall_pressure;
      if (eos == EosKind::mie_gruneisen) s.c = physics::kMieGruneisenMinSoundSpeedFraction * mg.c0;
    }
    return s;
  }
};

} // namespace csph
