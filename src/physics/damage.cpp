// Tensile damage (physics/damage.hpp).
#include "physics/damage.hpp"

#include <cmath>

namespace csph::physics {

double max_principal_stress(double p, const Deviator &S)
{
  const double a = -p + S.rr, c = -p + S.zz, b = S.rz; // the r-z block of sigma = -p I + S
  const double mean = 0.5 * (a + c), half = 0.5 * (a - c);
  const double s1 = mean + std::sqrt(half * half + b * b); // its larger eigenvalue
  const double stt = -p + S.tt();
  return s1 > stt ? s1 : stt;
}

double damage_rate(double sigma1, double spall_strength, double c_long, double h, double delta,
                   const DamageModel &m)
{
  if (!(spall_strength > 0.0) || !(sigma1 >= spall_strength) || !(delta < 1.0)) return 0.0;
  const double L = m.length > 0.0 ? m.length : m.ns * h; // the distance a crack crosses
  return m.cg_fraction * c_long / L;                       // d D^(1/3) / dt = c_g / L
}

double damage_of(double delta)
{
  const double d = delta < 0.0 ? 0.0 : (delta > 1.0 ? 1.0 : delta);
  return d * d * d;
}

double clamp_damage(double delta) { return delta < 0.0 ? 0.0 : (delta > 1.0 ? 1.0 : delta); }

DamagedStress damaged_stress(double p, const Deviator &S, double D)
{
  const double k = 1.0 - D;
  return {p < 0.0 ? k * p : p, {k * S.rr, k * S.zz, k * S.rz}};
}

} // namespace csph::physics
