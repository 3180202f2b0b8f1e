// What the right-hand side is told: the physics options and the per-particle
// constants that live outside the state Vec.
#pragma once
#include <vector>

#include "physics/layout.hpp"

namespace csph {

struct PhysicsOptions {
  Geometry geometry = Geometry::rz;
  double h = 1.0;           // smoothing length (cm)
  double cutoff = 3.0;      // kernel cutoff radius in units of h
  double alpha = 1.0;       // artificial viscosity, linear term
  double beta = 2.0;        // artificial viscosity, quadratic term
  double eta = 0.1;         // viscosity softening: mu_ij = h U.x / (|x|^2 + eta^2 h^2)
  double g1 = 0.0, g2 = 0.0; // artificial heat flux, linear and quadratic coefficients
  // The sound speed cbar of the viscosity and the heat flux (eqs. 39-40) of a
  // solid: longitudinal sqrt(c^2 + 4 mu / (3 rho)) (false, the paper's) or
  // the EOS's bulk c (true). The Courant condition keeps the longitudinal one.
  bool av_bulk_sound = false;
  bool hoop_self_force = true; // the i = j term of eqs. (24)-(25); off only to show it matters
  bool exact_bessel = false;   // Boost.Math Bessel functions instead of the table
  bool compact_kernel = false; // -csph_kernel wendland-c4: support radius cutoff * h (kernel/compact_ring.hpp)
  bool mirror_z = false;       // mirror plane z = mirror_z0 (RZ, 3D)
  double mirror_z0 = 0.0;
  // The axis (cylindrical geometries). A ring at r < 0 is the same ring as at
  // |r| moving the other way, so the equations are extended oddly through
  // the axis and the state folded back after each step (reflect, default);
  // or a particle reaching r < 0 stops the run (stop).
  bool axis_reflect = true;
  // With axis_reflect: a ring that crossed the axis in a step is folded back
  // with no radial velocity, its radial kinetic energy made internal energy
  // (-csph_axis absorb: the axis stops what reaches it, as a plane of symmetry).
  bool axis_absorb = false;
  bool periodic_z = false;     // periodic in z over [periodic_zmin, periodic_zmax) (RZ, 3D)
  double periodic_zmin = 0.0, periodic_zmax = 0.0;
  // Dissipation switches (issue 11; defaults: off, the paper's eq. 39). They
  // need each particle's velocity gradient (an extra pair sweep).
  enum class Limiter { none, vanleer, minmod };
  Limiter av_limiter = Limiter::none; // reconstructed-velocity (limited) viscosity
  bool av_balsara = false;            // Balsara shear limiter on Pi
  bool av_switches() const { return av_limiter != Limiter::none || av_balsara; }
  // Time-dependent viscosity (Morris & Monaghan 1997, J. Comput. Phys. 136, 41; -csph_av_alpha_mode;
  // default fixed: eq. 39 with the scene's alpha and beta). morris-monaghan: each particle's alpha_i is
  // evolved in the state (physics/viscosity_alpha.hpp, docs/derivations.md "Time-dependent viscosity"),
  // a pair's viscosity uses alpha_ij = (alpha_i + alpha_j) / 2 and beta_ij = beta alpha_ij / alpha_max.
  enum class AlphaMode { fixed, morris_monaghan };
  AlphaMode av_alpha_mode = AlphaMode::fixed;
  double av_alpha_min = 0.1;  // the floor alpha decays to
  double av_alpha_max = 1.0;  // the ceiling the source drives alpha to (set from alpha by the options)
  double av_decay = 0.2;      // ell: the decay time tau_i = h / (ell c_i)
  bool av_alpha_evolved() const { return av_alpha_mode == AlphaMode::morris_monaghan; }
  // The largest alpha a pair can see (the Courant condition's): alpha, or alpha_max when evolved.
  double alpha_bound() const { return av_alpha_evolved() ? av_alpha_max : alpha; }
  // Fragmentation (RZ solids; docs/derivations.md "Artificial stress", docs/constitutive.md "Tensile damage").
  double artificial_stress = 0.0;    // eps of Monaghan's artificial stress; 0: off (the paper's scheme)
  double artificial_stress_n = 4.0;  // exponent n of f_ij^n
  double artificial_stress_dp = 0.0; // Delta p, the initial particle spacing (cm); set from the bodies
  bool damage = false;               // tensile damage D (state field damage_cbrt = D^(1/3))
  double damage_cg = 0.4;            // crack speed / longitudinal sound speed
  double damage_ns = 1.0;            // smoothing lengths a crack crosses to fail a particle
  double damage_length = 0.0;        // cm: a fixed distance a crack crosses (0: damage_ns * h)
  // Adaptive smoothing length (-csph_h_mode adaptive; physics/adaptive_h.hpp,
  // docs/derivations.md "Adaptive smoothing length"): h_i follows the summation
  // density, h_i = h_factor (m_i / (c r_i^a rho_i))^(1/nd), within [h_min, h_max].
  bool adaptive_h = false;
  double h_factor = 1.0;          // eta_h: smoothing lengths per particle spacing
  double h_min = 0.0, h_max = 0.0; // bounds (cm), set by the options (default h/20, 5 h)
  double h_tolerance = 1e-6;      // |dh| / h of the last Newton step
  int h_iterations = 50;          // Newton iterations per evaluation at most

  double cutoff_radius() const { return cutoff * h; }
  // The largest distance at which two particles interact: cutoff * h, or cutoff * h_max (adaptive).
  double reach() const { return adaptive_h ? cutoff * h_max : cutoff_radius(); }
  bool heat_flux() const { return g1 > 0 || g2 > 0; }
};

// Per-particle constants that live outside the state Vec.
struct ParticleConstants {
  std::vector<double> mass;  // torus mass (rz), mass per unit length (cyl1d), per unit depth (planar2d), mass (cart3d)
  std::vector<int> material; // index into the material table
  std::vector<int> id;       // permanent particle number
  int size() const { return static_cast<int>(mass.size()); }
};

} // namespace csph
