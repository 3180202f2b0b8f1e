#include "physics/diagnostics.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace csph {

Totals conserved_totals(const StateLayout &L, const ParticleConstants &c, const double *u, int n)
{
  Totals T;
  const int ax = L.dim - 1;
  for (int i = 0; i < n; ++i) {
    const double *ui = u + std::size_t(L.nfields) * i;
    const double m = c.mass[i];
    double v2 = 0.0;
    for (int d = 0; d < L.dim; ++d) v2 += ui[L.vel + d] * ui[L.vel + d];
    T.mass += m;
    T.axial_momentum += m * ui[L.vel + ax];
    T.kinetic += 0.5 * m * v2;
    T.internal += m * ui[L.e];
  }
  return T;
}

double energy_scale(const StateLayout &L, const double *u, int n)
{
  double scale = 0.0;
  for (int i = 0; i < n; ++i) {
    const double *ui = u + std::size_t(L.nfields) * i;
    double v2 = 0.0;
    for (int d = 0; d < L.dim; ++d) v2 += ui[L.vel + d] * ui[L.vel + d];
    if (std::isfinite(ui[L.e]) && std::isfinite(v2)) scale = std::max(scale, std::abs(ui[L.e]) + 0.5 * v2);
  }
  return scale;
}

std::string find_bad_state(const StateLayout &L, const ParticleConstants &c, const double *u, int n, double t,
                           bool axis_crossing_is_bad, double scale, int *index)
{
  const auto names = L.field_names();
  // Negative energy beyond round-off: relative to the largest specific
  // energy (internal + kinetic) in the state.
  if (index) *index = -1;
  if (scale < 0) scale = energy_scale(L, u, n);
  const double e_floor = -1e-12 * scale;
  for (int i = 0; i < n; ++i) {
    const double *ui = u + std::size_t(L.nfields) * i;
    std::string what;
    for (int f = 0; f < L.nfields && what.empty(); ++f)
      if (!std::isfinite(ui[f])) what = "non-finite " + names[f];
    if (what.empty() && L.rho >= 0 && !(ui[L.rho] > 0.0)) what = "non-positive density";
    if (what.empty() && ui[L.e] < e_floor) what = "negative internal energy";
    if (what.empty() && axis_crossing_is_bad && is_cylindrical(L.geometry) && ui[L.pos] < 0.0) what = "particle crossed the axis (r < 0)";
    if (!what.empty()) {
      if (index) *index = i;
      std::ostringstream s;
      s.precision(6);
      s << what << " at particle id " << c.id[i] << " (";
      for (int d = 0; d < L.dim; ++d) s << (d ? ", " : "") << names[L.pos + d] << " = " << ui[L.pos + d];
      if (L.rho >= 0) s << ", rho = " << ui[L.rho];
      s << ", e = " << ui[L.e] << ") at t = " << t;
      return s.str();
    }
  }
  return "";
}

} // namespace csph
