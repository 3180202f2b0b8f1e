// Whole-state diagnostics that need the layout but not the equations:
// conserved totals and the bad-state detectors.
#pragma once
#include <string>

#include "physics/layout.hpp"
#include "physics/sph_model.hpp"

namespace csph {

struct Totals {
  double mass = 0.0;
  double axial_momentum = 0.0; // along z (rz, cart3d) or the last coordinate
  double kinetic = 0.0, internal = 0.0;
  double energy() const { return kinetic + internal; }
};

// Sums over particles (torus masses in rz: the 3D totals).
Totals conserved_totals(const StateLayout &layout, const ParticleConstants &c, const double *u, int n);

// The first bad particle of the state, if any: not finite, rho <= 0,
// e < 0 beyond round-off (1e-12 of the largest e + v^2/2),
// or (cylindrical geometries, when axis_crossing_is_bad) r < 0. Returns an empty string when the state
// is good, else a message naming the detector, the particle (id and
// position) and the time.
// energy_scale >= 0: the largest e + v^2/2 of the whole state, when u is a
// part of it (else of u); index (optional): the bad particle's, or -1.
std::string find_bad_state(const StateLayout &layout, const ParticleConstants &c, const double *u, int n, double t,
                           bool axis_crossing_is_bad, double energy_scale = -1.0, int *index = nullptr);
// The largest finite |e| + v^2/2 of u (the scale of the energy detector).
double energy_scale(const StateLayout &layout, const double *u, int n);

} // namespace csph
