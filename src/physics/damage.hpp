// Tensile damage: a scalar D in [0, 1] per particle that grows only in
// tension, never heals, and takes away the tension the material carries.
//
// The model (docs/constitutive.md, "Tensile damage"): the simpler criterion
// of the Grady-Kipp / Benz & Asphaug (1995, Icarus 107) family, without the
// Weibull flaw distribution. The state carries delta = D^(1/3) (the crack
// radius over the particle's size), which grows at the crack speed
//   d delta / dt = c_g / L,   c_g = cg_fraction * c_l,   L = n_s h (or a fixed length),
// while the largest principal stress (tension positive) of the undamaged
// stress sigma = -P I + S is at least the material's spall strength
// sigma_s = -spall_pressure (> 0), and delta < 1; otherwise 0. c_l is the
// material's longitudinal sound speed at rest sqrt(c0^2 + 4 G0 / (3 rho0))
// (Benz & Asphaug: c_g = 0.4 c_l, a material constant; not the particle's
// current c, which the spall cap lowers to a time-step floor and which the
// viscosity's -csph_av_sound option changes). L is the distance a crack
// crosses to fail a particle: n_s h by default, so the failure time L / c_g
// shrinks with h; a fixed length (cm, -csph_damage_length) makes it a
// material time, the same at every h.
// A material without a spall strength (spall_pressure = 0) never fails.
// The stress the particle carries is
//   S -> (1 - D) S,   P -> (1 - D) P where P < 0 (compression is kept),
// with D = min(delta, 1)^3; the stored S evolves undamaged (the damaged
// stress is what the momentum and energy equations see).
// Monotone and tension-only by construction: the rate is >= 0, and it is 0
// wherever every principal stress is <= 0 (compression), since sigma_s > 0.
// After each step delta is clamped to [0, 1] (clamp_damage).
//
// Units: stresses Mbar, speeds cm/us, h cm, rates 1/us. Pure functions: no
// PETSc, no I/O.
#pragma once

#include "physics/strength.hpp"

namespace csph::physics {

struct DamageModel {
  double cg_fraction = 0.4; // crack speed over the longitudinal sound speed
  double ns = 1.0;          // smoothing lengths a crack crosses
  double length = 0.0;      // cm: the distance a crack crosses, if > 0 (then ns is not used)
};

// The largest principal stress (Mbar, tension positive) of sigma = -p I + S
// in RZ: the larger eigenvalue of the r-z block and sigma_tt = -p + S_tt
// (theta is a principal direction by axisymmetry).
double max_principal_stress(double p, const Deviator &S);

// d delta / dt (1/us), delta = D^(1/3): c_g / L (L = m.length if > 0, else
// n_s h) while sigma1 >= spall_strength > 0 and delta < 1, else 0. c_long:
// the material's longitudinal sound speed at rest (Material::longitudinal_speed_at_rest).
double damage_rate(double sigma1, double spall_strength, double c_long, double h, double delta,
                   const DamageModel &m);

// D = min(max(delta, 0), 1)^3.
double damage_of(double delta);

// delta clamped to [0, 1] (after a step); NaN is passed through.
double clamp_damage(double delta);

// The stress a particle of damage D carries: (1 - D) S, and (1 - D) p for p < 0.
struct DamagedStress {
  double p;
  Deviator S;
};
DamagedStress damaged_stress(double p, const Deviator &S, double D);

// The continuity density rate of a damaged particle: where its matrix is in
// tension (p < 0) and it expands (drho < 0), only the undamaged fraction
// stretches the matrix, the rest opens the cracks (distension), so
// drho -> (1 - D) drho; compression, and expansion under p >= 0 (closed
// cracks), are kept. Without this a failed particle, free of tension,
// follows its separating neighbours' mass-weighted velocity divergence down
// to rho -> 0 (docs/constitutive.md, "Tensile damage").
// keep = density_rate_kept(D, p) per particle (p the undamaged pressure), then
// damaged_density_rate(drho, keep) = keep drho for drho < 0, else drho.
inline double density_rate_kept(double D, double p) { return p < 0.0 ? 1.0 - D : 1.0; }
inline double damaged_density_rate(double drho, double keep) { return drho < 0.0 ? keep * drho : drho; }

} // namespace csph::physics
