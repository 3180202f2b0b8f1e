// The options of a run, read as PETSc's tutorials do (ProcessOptions): the
// defaults are the members' initialisers, then one PetscOptionsBegin block
// per concern -- the scene and its bodies, the physics, the time stepping,
// the output -- and the material table. Every block is read before any value
// is validated, so that a misspelt option is reported as unknown instead of
// as the missing value it leaves behind.
#include "app/config.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <dirent.h>
#include <fstream>
#include <sstream>

#include "app/files.hpp"
#include "app/materials.hpp"
#include "app/option_readers.hpp"
#include "app/scheme.hpp"
#include "errors.hpp"

#ifndef CSPH_OPTIONS_DIR
#define CSPH_OPTIONS_DIR "options"
#endif

namespace csph {

namespace {

// Choices as given, before validation turns them into the physics options.
struct Choices {
  std::string geometry = "rz", density_mode = "continuity", bessel = "table", axis = "reflect";
  std::string kernel = "gaussian";
  PetscBool cutoff_set = PETSC_FALSE;
  std::string scheme = "limited";       // -csph_scheme (app/scheme.hpp)
  std::string av_sound, av_limiter;     // "": the scheme's
  PetscBool alpha_set = PETSC_FALSE, beta_set = PETSC_FALSE, g1_set = PETSC_FALSE, g2_set = PETSC_FALSE,
            cfl_density_set = PETSC_FALSE;
  double gamma = 5.0 / 3.0;
  std::vector<double> periodic;
  double mirror = 0.0;
  PetscBool mirror_set = PETSC_FALSE, no_hoop = PETSC_FALSE;
  PetscInt nbodies = 1, threads = 0;
  PetscBool av_balsara = PETSC_FALSE;
  std::string av_alpha_mode = "fixed";
  PetscBool av_alpha_min_set = PETSC_FALSE, av_alpha_max_set = PETSC_FALSE, av_decay_set = PETSC_FALSE;
  std::string materials_file = std::string(CSPH_OPTIONS_DIR) + "/materials.opts";
  std::string h_mode = "fixed";
  PetscInt h_iterations = 50;
};

// --- The scene and its bodies -------------------------------------------------------------

PetscErrorCode read_scene(MPI_Comm comm, RunConfig *cfg, Choices *c)
{
  PetscFunctionBeginUser;
  PetscOptionsBegin(comm, NULL, "csph scene (units: cm, g, us; pressure Mbar)", "csph");
  PetscCall(string_option(PetscOptionsObject, "-csph_scene", "Name of the scene (a label written to the output)", &cfg->scene));
  PetscCall(string_option(PetscOptionsObject, "-csph_geometry", "Geometry: cyl1d (1D cylindrical shells), rz (2D axisymmetric tori), planar2d, cart3d", &c->geometry));
  PetscCall(int_option(PetscOptionsObject, "-csph_bodies", "Number of bodies (each described by -csph_bodyK_* options, K = 0, 1, ...)", &c->nbodies));
  PetscCall(string_option(PetscOptionsObject, "-csph_scheme", "The scheme's defaults: limited (the limited viscosity, alpha 1, beta 2, heat flux g1 0.1, g2 2, density step 0.07) or paper1993 (eq. 39 with alpha = beta = 2.5 for a gas and 1, 2 with strength, no heat flux, density step 0.1); each option below still overrides", &c->scheme));
  PetscCall(string_option(PetscOptionsObject, "-csph_materials_file", "Options file defining the materials (-csph_material_NAME_*)", &c->materials_file));
  PetscOptionsEnd();
  require_choice("-csph_scheme", c->scheme, scheme_names());
  require(c->nbodies >= 1 && c->nbodies <= 64, "-csph_bodies", "between 1 and 64", c->nbodies);
  PetscFunctionReturn(0);
}

PetscErrorCode read_body(MPI_Comm comm, int k, bool help, Body *B)
{
  PetscFunctionBeginUser;
  const std::string p = "-csph_body" + std::to_string(k) + "_";
  const std::string title = help && k == 0 ? "csph body 0 (body K: -csph_bodyK_*, K < -csph_bodies)" : "csph body " + std::to_string(k);
  PetscOptionsBegin(comm, NULL, title.c_str(), "csph");
  PetscCall(string_option(PetscOptionsObject, p + "shape", "sphere (half-disk in rz; with _inner_radius a shell) or rectangle (an r-z rectangle / box)", &B->shape));
  PetscCall(real_array_option(PetscOptionsObject, p + "center", "Sphere centre, one value per dimension (rz: 0,Z) (cm)", &B->center));
  PetscCall(real_option(PetscOptionsObject, p + "radius", "Sphere radius (cm; required for a sphere)", &B->radius));
  PetscCall(real_option(PetscOptionsObject, p + "inner_radius", "Inner radius of a spherical shell (cm)", &B->inner_radius));
  PetscCall(real_array_option(PetscOptionsObject, p + "lo", "Rectangle lower corner (rz: R0,Z0) (cm)", &B->lo));
  PetscCall(real_array_option(PetscOptionsObject, p + "hi", "Rectangle upper corner (rz: R1,Z1) (cm)", &B->hi));
  PetscCall(real_option(PetscOptionsObject, p + "particles_per_h", "Particles per smoothing length (lattice spacing h/VALUE)", &B->particles_per_h));
  PetscCall(real_option(PetscOptionsObject, p + "density", "Initial density (g/cm^3)", &B->density));
  PetscCall(real_option(PetscOptionsObject, p + "energy", "Initial specific internal energy (cm^2/us^2)", &B->energy));
  PetscCall(string_option(PetscOptionsObject, p + "material", "Material name (gas, or one of -csph_materials_file)", &B->material));
  PetscCall(string_option(PetscOptionsObject, p + "velocity_mode", "uniform (-_velocity), spherical or cylindrical (inward at -_speed)", &B->velocity_mode));
  PetscCall(real_option(PetscOptionsObject, p + "speed", "Inward speed for spherical/cylindrical velocity (cm/us)", &B->speed));
  PetscCall(real_array_option(PetscOptionsObject, p + "velocity", "Uniform velocity, one value per dimension (cm/us)", &B->velocity));
  PetscCall(string_option(PetscOptionsObject, p + "axis_lattice", "paper (rings at (k+1/2) dx) or quiet (the first rings placed so that a uniform state is a discrete equilibrium; rz/cyl1d bodies touching the axis)", &B->axis_lattice));
  PetscCall(string_option(PetscOptionsObject, p + "grading", "Lattice grading: none (one spacing h/particles_per_h) or box (a rectangle fine in _grading_box, _grading_ratio times coarser elsewhere; h stays one, so the coarse region has particles_per_h/ratio per h: keep that >= 1; fine 2 per h, coarse 1 is the least, and the jump then reflects ~4% of a sharp elastic pulse, 3 per h / 1.5 under 2%)", &B->grading));
  PetscCall(real_array_option(PetscOptionsObject, p + "grading_box", "The fine region of _grading box: min,max per dimension (rz: rmin,rmax,zmin,zmax; cm), inside the body; its edges are moved outward to the coarse lattice's lines (coarse cells are ratio x ratio blocks of fine cells from the body's lower corner)", &B->grading_box));
  PetscInt ratio = B->grading_ratio;
  PetscCall(int_option(PetscOptionsObject, p + "grading_ratio", "_grading box: coarse spacing / fine spacing, an integer from 1 to 16 (masses follow the cells' volumes; where the body's size is not whole coarse cells the cells at its upper faces stay fine)", &ratio));
  B->grading_ratio = ratio;
  PetscOptionsEnd();
  PetscFunctionReturn(0);
}

void validate_body(int k, const Body &B, const PhysicsOptions &ph, const std::string &geometry)
{
  const std::string p = "-csph_body" + std::to_string(k) + "_";
  require_choice(p + "shape", B.shape, {"sphere", "rectangle"});
  require_choice(p + "velocity_mode", B.velocity_mode, {"uniform", "spherical", "cylindrical"});
  require_choice(p + "axis_lattice", B.axis_lattice, {"paper", "quiet"});
  require_choice(p + "grading", B.grading, {"none", "box"});
  require(B.grading_ratio >= 1 && B.grading_ratio <= 16, p + "grading_ratio", "an integer from 1 to 16", double(B.grading_ratio));
  if (B.grading == "box" && B.grading_box.empty())
    throw UserError(p + "grading box: needs " + p + "grading_box (the fine region: min,max per dimension, cm)");
  if (B.grading == "none" && !B.grading_box.empty())
    throw UserError(p + "grading_box: needs " + p + "grading box (the grading is none; to run a graded scene ungraded keep the box and give " + p + "grading_ratio 1)");
  require(B.particles_per_h > 0 && std::isfinite(B.particles_per_h), p + "particles_per_h", "a positive number", B.particles_per_h);
  require(B.density > 0 && std::isfinite(B.density), p + "density", "finite and > 0", B.density);
  require(B.energy >= 0 && std::isfinite(B.energy), p + "energy", "finite and >= 0", B.energy);
  require(std::isfinite(B.speed), p + "speed", "a finite number", B.speed);
  for (const auto &a : {std::make_pair("center", &B.center), std::make_pair("lo", &B.lo), std::make_pair("hi", &B.hi), std::make_pair("velocity", &B.velocity),
                       std::make_pair("grading_box", &B.grading_box)})
    for (double x : *a.second) require(std::isfinite(x), p + a.first, "finite numbers", x);
  if (B.shape == "sphere") {
    require(B.radius > 0 && std::isfinite(B.radius), p + "radius", "finite and > 0 for a sphere", B.radius);
    require(B.inner_radius >= 0 && B.inner_radius < B.radius, p + "inner_radius", "in [0, radius)", B.inner_radius);
  }
  if (!B.velocity.empty() && B.velocity.size() != size_t(dimension(ph.geometry)))
    throw UserError(p + "velocity: needs " + std::to_string(dimension(ph.geometry)) + " comma-separated values for geometry " + geometry);
}

// A -csph_ option that no block read is misspelt, belongs to a body beyond
// -csph_bodies, or is meant for another version: refused, all of them in one
// line. Material options are checked by their keys (a scene may define
// materials it does not use).
PetscErrorCode check_unknown_options(PetscInt nbodies)
{
  PetscFunctionBeginUser;
  PetscCall(check_material_keys(NULL, ""));
  std::vector<std::string> left;
  PetscCall(unread_options(NULL, &left));
  std::vector<std::string> unknown;
  std::string surplus;
  for (const std::string &name : left) {
    if (name.rfind("csph_", 0) != 0 || name.rfind("csph_material_", 0) == 0) continue;
    int body = -1;
    if (std::sscanf(name.c_str(), "csph_body%d_", &body) == 1 && body >= nbodies) {
      if (surplus.empty()) surplus = "-" + name + ": there is no body " + std::to_string(body) + " (-csph_bodies is " + std::to_string(nbodies) + ")";
    } else {
      unknown.push_back("-" + name);
    }
  }
  if (!unknown.empty())
    throw UserError(join(unknown) + ": unknown option" + (unknown.size() > 1 ? "s" : "") + " (-help lists the options)");
  if (!surplus.empty()) throw UserError(surplus);
  PetscFunctionReturn(0);
}

// --- Physics ----------------------------------------------------------------------------------

PetscErrorCode read_physics(MPI_Comm comm, PhysicsOptions *ph, Choices *c)
{
  PetscFunctionBeginUser;
  PetscOptionsBegin(comm, NULL, "csph physics", "csph");
  PetscCall(real_option(PetscOptionsObject, "-csph_h", "Smoothing length h of the Gaussian kernel exp(-q^2) (cm)", &ph->h));
  PetscCall(real_option(PetscOptionsObject, "-csph_cutoff", "Kernel cutoff radius in units of h (default 3; wendland-c4: its support radius, default 2)", &ph->cutoff, &c->cutoff_set));
  PetscCall(string_option(PetscOptionsObject, "-csph_kernel", "Kernel: gaussian (the paper's) or wendland-c4 (compact, support -csph_cutoff * h; rz, planar2d, cart3d)", &c->kernel));
  PetscCall(real_option(PetscOptionsObject, "-csph_alpha", "Artificial viscosity, linear coefficient alpha (default: the scheme's)", &ph->alpha, &c->alpha_set));
  PetscCall(real_option(PetscOptionsObject, "-csph_beta", "Artificial viscosity, quadratic coefficient beta (default: the scheme's)", &ph->beta, &c->beta_set));
  PetscCall(real_option(PetscOptionsObject, "-csph_eta", "Artificial viscosity softening eta (mu = h U.x/(x^2 + eta^2 h^2))", &ph->eta));
  PetscCall(real_option(PetscOptionsObject, "-csph_g1", "Artificial heat flux, linear coefficient g1 (eq. 40; default: the scheme's)", &ph->g1, &c->g1_set));
  PetscCall(real_option(PetscOptionsObject, "-csph_g2", "Artificial heat flux, quadratic coefficient g2 (eq. 40; default: the scheme's)", &ph->g2, &c->g2_set));
  PetscCall(string_option(PetscOptionsObject, "-csph_av_sound", "Sound speed of the viscosity and heat flux in a solid: longitudinal (sqrt(c^2 + 4 mu/(3 rho)), the paper's) or bulk (c of the EOS); the Courant condition keeps the longitudinal (default: the scheme's)", &c->av_sound));
  PetscCall(real_option(PetscOptionsObject, "-csph_gamma", "Ratio of specific heats of the built-in ideal gas 'gas'", &c->gamma));
  PetscCall(string_option(PetscOptionsObject, "-csph_density", "Density: continuity (evolved, default) or summation (sum_j m_j W_ij)", &c->density_mode));
  PetscCall(string_option(PetscOptionsObject, "-csph_bessel", "Bessel functions of the ring kernel: table (fast) or exact (Boost.Math)", &c->bessel));
  PetscCall(string_option(PetscOptionsObject, "-csph_axis", "The symmetry axis: reflect (a ring reaching r < 0 re-emerges at |r|), absorb (it re-emerges at |r| at rest, its radial kinetic energy turned into internal energy) or stop (r < 0 stops the run; with -csph_cfl_axis)", &c->axis));
  PetscCall(bool_option(PetscOptionsObject, "-csph_no_hoop", "Leave out the i = j hoop self-force of eqs. (24)-(25) (for demonstration only)", &c->no_hoop));
  PetscCall(real_option(PetscOptionsObject, "-csph_mirror_z", "Mirror plane at z = VALUE (rz, cart3d; default: none)", &c->mirror, &c->mirror_set));
  PetscCall(real_array_option(PetscOptionsObject, "-csph_periodic_z", "Periodic in z over ZMIN,ZMAX (rz, cart3d)", &c->periodic));
  PetscCall(string_option(PetscOptionsObject, "-csph_av_limiter", "Limited viscosity: none (eq. 39), vanleer or minmod (velocities reconstructed to the pair midpoint with each particle's gradient; default: the scheme's)", &c->av_limiter));
  PetscCall(bool_option(PetscOptionsObject, "-csph_av_balsara", "Balsara shear limiter on the viscosity: Pi times the pair's mean |div v| / (|div v| + |curl v| + 1e-4 c/h)", &c->av_balsara));
  PetscCall(string_option(PetscOptionsObject, "-csph_av_alpha_mode", "Viscosity alpha: fixed (-csph_alpha, -csph_beta, eq. 39) or morris-monaghan (each particle's alpha evolved: d alpha/dt = -(alpha - alpha_min) ell c/h + max(-div v, 0)(alpha_max - alpha); a pair uses the mean alpha and beta times it / alpha_max)", &c->av_alpha_mode));
  PetscCall(real_option(PetscOptionsObject, "-csph_av_alpha_min", "morris-monaghan: the floor alpha decays to (default 0.1)", &ph->av_alpha_min, &c->av_alpha_min_set));
  PetscCall(real_option(PetscOptionsObject, "-csph_av_alpha_max", "morris-monaghan: the ceiling the compression drives alpha to, and its initial value (default -csph_alpha)", &ph->av_alpha_max, &c->av_alpha_max_set));
  PetscCall(real_option(PetscOptionsObject, "-csph_av_decay", "morris-monaghan: ell of the decay time tau = h/(ell c) (default 0.2)", &ph->av_decay, &c->av_decay_set));
  PetscOptionsEnd();
  PetscFunctionReturn(0);
}

void validate_physics(PhysicsOptions &ph, const Choices &c)
{
  require_choice("-csph_geometry", c.geometry, {"cyl1d", "rz", "planar2d", "cart3d"});
  parse_geometry(c.geometry, &ph.geometry);
  require(ph.h > 0 && std::isfinite(ph.h), "-csph_h", "a positive number", ph.h);
  require_choice("-csph_kernel", c.kernel, {"gaussian", "wendland-c4"});
  ph.compact_kernel = c.kernel == "wendland-c4";
  if (ph.compact_kernel && !c.cutoff_set) ph.cutoff = 2.0;
  if (ph.compact_kernel && ph.geometry == Geometry::cyl1d)
    throw UserError("-csph_kernel wendland-c4: not available for -csph_geometry cyl1d (use gaussian)");
  require(ph.cutoff >= 1.0 && ph.cutoff <= 10.0, "-csph_cutoff", "between 1 and 10 (in units of h)", ph.cutoff);
  require(ph.alpha >= 0 && std::isfinite(ph.alpha), "-csph_alpha", "finite and >= 0", ph.alpha);
  require(ph.beta >= 0 && std::isfinite(ph.beta), "-csph_beta", "finite and >= 0", ph.beta);
  require(ph.eta > 0 && std::isfinite(ph.eta), "-csph_eta", "finite and > 0", ph.eta);
  require(ph.g1 >= 0 && std::isfinite(ph.g1), "-csph_g1", "finite and >= 0", ph.g1);
  require(ph.g2 >= 0 && std::isfinite(ph.g2), "-csph_g2", "finite and >= 0", ph.g2);
  require(c.gamma > 1.0 && std::isfinite(c.gamma), "-csph_gamma", "> 1", c.gamma);
  require_choice("-csph_density", c.density_mode, {"continuity", "summation"});
  require_choice("-csph_bessel", c.bessel, {"table", "exact"});
  ph.exact_bessel = c.bessel == "exact";
  ph.hoop_self_force = !c.no_hoop;
  require_choice("-csph_axis", c.axis, {"reflect", "absorb", "stop"});
  if (!c.av_sound.empty()) require_choice("-csph_av_sound", c.av_sound, {"longitudinal", "bulk"});
  if (!c.av_limiter.empty()) require_choice("-csph_av_limiter", c.av_limiter, {"none", "vanleer", "minmod"});
  ph.av_balsara = c.av_balsara;
  require_choice("-csph_av_alpha_mode", c.av_alpha_mode, {"fixed", "morris-monaghan"});
  ph.av_alpha_mode = c.av_alpha_mode == "morris-monaghan" ? PhysicsOptions::AlphaMode::morris_monaghan
                                                          : PhysicsOptions::AlphaMode::fixed;
  ph.axis_reflect = c.axis == "reflect" || c.axis == "absorb";
  ph.axis_absorb = c.axis == "absorb";
  const bool z_images = ph.geometry == Geometry::rz || ph.geometry == Geometry::cart3d;
  if (c.mirror_set) {
    require(std::isfinite(c.mirror), "-csph_mirror_z", "a finite number", c.mirror);
    if (!z_images) throw UserError("-csph_mirror_z: only for geometries rz and cart3d (got " + c.geometry + ")");
    ph.mirror_z = true;
    ph.mirror_z0 = c.mirror;
  }
  if (!c.periodic.empty()) {
    const std::vector<double> &P = c.periodic;
    if (P.size() != 2 || !(P[1] > P[0]) || !std::isfinite(P[0]) || !std::isfinite(P[1]))
      throw UserError("-csph_periodic_z: needs ZMIN,ZMAX with ZMAX > ZMIN (finite)");
    if (!z_images) throw UserError("-csph_periodic_z: only for geometries rz and cart3d (got " + c.geometry + ")");
    if (ph.mirror_z) throw UserError("-csph_periodic_z: cannot be combined with -csph_mirror_z");
    ph.periodic_z = true;
    ph.periodic_zmin = P[0];
    ph.periodic_zmax = P[1];
    if (P[1] - P[0] < 2.0 * ph.cutoff * ph.h)
      throw UserError("-csph_periodic_z: the period must be at least two kernel cutoffs (2 * cutoff * h)");
  }
}

// The time-dependent viscosity's numbers, once alpha is known (given, or the scheme's: apply_scheme).
void validate_alpha_mode(PhysicsOptions &ph, const Choices &c)
{
  if (!ph.av_alpha_evolved()) {
    for (const auto &[name, set] : {std::pair{"-csph_av_alpha_min", c.av_alpha_min_set}, {"-csph_av_alpha_max", c.av_alpha_max_set},
                                    {"-csph_av_decay", c.av_decay_set}})
      if (set) throw UserError(std::string(name) + ": only with -csph_av_alpha_mode morris-monaghan (the alpha is fixed: -csph_alpha)");
  } else {
    if (!c.av_alpha_max_set) ph.av_alpha_max = ph.alpha;
    require(ph.av_alpha_max > 0 && std::isfinite(ph.av_alpha_max), "-csph_av_alpha_max", "finite and > 0 (default: the run's alpha, -csph_alpha or the scheme's)", ph.av_alpha_max);
    require(ph.av_alpha_min >= 0 && std::isfinite(ph.av_alpha_min), "-csph_av_alpha_min", "finite and >= 0", ph.av_alpha_min);
    std::ostringstream max;
    max << ph.av_alpha_max << (c.av_alpha_max_set ? "" : ", its default: the run's alpha");
    require(ph.av_alpha_min <= ph.av_alpha_max, "-csph_av_alpha_min", "<= -csph_av_alpha_max (" + max.str() + ")", ph.av_alpha_min);
    require(ph.av_decay > 0 && std::isfinite(ph.av_decay), "-csph_av_decay", "finite and > 0", ph.av_decay);
  }
}

// The scheme's defaults (app/scheme.hpp) for the options not given, once it is known whether a
// material has strength (the paper's alpha and beta differ between its gas and its solids).
void apply_scheme(PhysicsOptions &ph, StepControl &sc, Choices &c, bool strength)
{
  const SchemeDefaults S = scheme_defaults(c.scheme, strength);
  if (!c.alpha_set) ph.alpha = S.alpha;
  if (!c.beta_set) ph.beta = S.beta;
  if (!c.g1_set) ph.g1 = S.g1;
  if (!c.g2_set) ph.g2 = S.g2;
  if (!c.cfl_density_set) sc.courant_density = S.cfl_density;
  if (c.av_limiter.empty()) c.av_limiter = S.av_limiter;
  if (c.av_sound.empty()) c.av_sound = S.av_sound;
  ph.av_limiter = c.av_limiter == "vanleer" ? PhysicsOptions::Limiter::vanleer
                  : c.av_limiter == "minmod" ? PhysicsOptions::Limiter::minmod : PhysicsOptions::Limiter::none;
  ph.av_bulk_sound = c.av_sound == "bulk";
}

// --- Fragmentation: artificial stress and tensile damage (RZ solids) ---------------------------

struct Fragmentation {
  PetscBool damage = PETSC_FALSE;
  double spacing = 0.0; // 0: from the bodies
};

PetscErrorCode read_fragmentation(MPI_Comm comm, PhysicsOptions *ph, Fragmentation *fr)
{
  PetscFunctionBeginUser;
  PetscOptionsBegin(comm, NULL, "csph fragmentation (rz solids; docs/derivations.md, docs/constitutive.md)", "csph");
  PetscCall(real_option(PetscOptionsObject, "-csph_artificial_stress", "Monaghan's artificial stress eps against the tensile instability (0: off; Gray et al. 2001: 0.3)", &ph->artificial_stress));
  PetscCall(real_option(PetscOptionsObject, "-csph_artificial_stress_n", "Exponent n of f_ij^n = (W_ij / W(Delta p))^n", &ph->artificial_stress_n));
  PetscCall(real_option(PetscOptionsObject, "-csph_artificial_stress_spacing", "Delta p, the initial particle spacing (cm; 0: the smallest lattice spacing h/particles_per_h of the bodies)", &fr->spacing));
  PetscCall(bool_option(PetscOptionsObject, "-csph_damage", "Tensile damage D (grows while the largest principal stress reaches the material's spall strength; removes tension and deviator)", &fr->damage));
  PetscCall(real_option(PetscOptionsObject, "-csph_damage_cg", "Crack speed over the longitudinal sound speed (damage)", &ph->damage_cg));
  PetscCall(real_option(PetscOptionsObject, "-csph_damage_ns", "Smoothing lengths a crack crosses to fail a particle (damage)", &ph->damage_ns));
  PetscCall(real_option(PetscOptionsObject, "-csph_damage_length", "The distance a crack crosses to fail a particle (cm; damage; 0: -csph_damage_ns times h, so the failure time follows h; > 0: the same at every h)", &ph->damage_length));
  PetscOptionsEnd();
  PetscFunctionReturn(0);
}

// --- Adaptive smoothing length (physics/adaptive_h.hpp) -------------------------------------

PetscErrorCode read_adaptive_h(MPI_Comm comm, PhysicsOptions *ph, Choices *c)
{
  PetscFunctionBeginUser;
  PetscOptionsBegin(comm, NULL, "csph smoothing length", "csph");
  PetscCall(string_option(PetscOptionsObject, "-csph_h_mode", "fixed (one h, -csph_h) or adaptive (h_i = h_factor (m_i/(2 pi r_i rho_i))^(1/2) in rz, h_factor m_i/(2 pi r_i rho_i) in cyl1d, h_factor (m_i/rho_i)^(1/d) else; grad-h terms; needs -csph_density summation)", &c->h_mode));
  PetscCall(real_option(PetscOptionsObject, "-csph_h_factor", "Adaptive h: smoothing lengths per particle spacing eta_h (a lattice of -csph_bodyK_particles_per_h P keeps h = -csph_h with eta_h = P)", &ph->h_factor));
  PetscCall(real_option(PetscOptionsObject, "-csph_h_min", "Adaptive h: smallest h (cm; default -csph_h / 20)", &ph->h_min));
  PetscCall(real_option(PetscOptionsObject, "-csph_h_max", "Adaptive h: largest h (cm; default 5 -csph_h; the cells of the neighbour search are cutoff * h_max)", &ph->h_max));
  PetscCall(real_option(PetscOptionsObject, "-csph_h_tolerance", "Adaptive h: Newton iterations of h_i and rho_i stop when every |dh_i|/h_i is below this", &ph->h_tolerance));
  PetscCall(int_option(PetscOptionsObject, "-csph_h_iterations", "Adaptive h: Newton iterations per right-hand side at most", &c->h_iterations));
  PetscOptionsEnd();
  PetscFunctionReturn(0);
}

void validate_fragmentation(PhysicsOptions &ph, const Fragmentation &fr, const std::vector<Body> &bodies, bool strength)
{
  require(ph.artificial_stress >= 0 && ph.artificial_stress <= 1, "-csph_artificial_stress", "between 0 and 1", ph.artificial_stress);
  require(ph.artificial_stress_n >= 1 && ph.artificial_stress_n <= 16, "-csph_artificial_stress_n", "between 1 and 16", ph.artificial_stress_n);
  require(fr.spacing >= 0 && std::isfinite(fr.spacing), "-csph_artificial_stress_spacing", "finite and >= 0 (cm)", fr.spacing);
  require(ph.damage_cg > 0 && ph.damage_cg <= 1, "-csph_damage_cg", "in (0, 1]", ph.damage_cg);
  require(ph.damage_ns > 0 && std::isfinite(ph.damage_ns), "-csph_damage_ns", "finite and > 0", ph.damage_ns);
  require(ph.damage_length >= 0 && std::isfinite(ph.damage_length), "-csph_damage_length", "finite and >= 0 (cm; 0: -csph_damage_ns times h)", ph.damage_length);
  if ((ph.artificial_stress > 0 || fr.damage) && !strength)
    throw UserError(std::string(fr.damage ? "-csph_damage" : "-csph_artificial_stress") + ": needs a material with strength (rz)");
  ph.damage = fr.damage;
  double dp = fr.spacing;
  if (dp == 0)
    for (const Body &B : bodies) dp = dp == 0 ? ph.h / B.particles_per_h : std::min(dp, ph.h / B.particles_per_h);
  ph.artificial_stress_dp = dp;
}

void validate_adaptive_h(MPI_Comm comm, PhysicsOptions &ph, const Choices &c, bool strength)
{
  require_choice("-csph_h_mode", c.h_mode, {"fixed", "adaptive"});
  ph.adaptive_h = c.h_mode == "adaptive";
  if (!ph.adaptive_h) return;
  if (ph.h_min == 0.0) ph.h_min = ph.h / 20.0;
  if (ph.h_max == 0.0) ph.h_max = 5.0 * ph.h;
  require(ph.h_factor > 0 && std::isfinite(ph.h_factor), "-csph_h_factor", "a positive number", ph.h_factor);
  require(ph.h_min > 0 && std::isfinite(ph.h_min), "-csph_h_min", "a positive number (cm)", ph.h_min);
  require(ph.h_max >= ph.h_min && std::isfinite(ph.h_max), "-csph_h_max", "finite and >= -csph_h_min (cm)", ph.h_max);
  require(ph.h_tolerance > 0 && ph.h_tolerance < 0.1, "-csph_h_tolerance", "in (0, 0.1)", ph.h_tolerance);
  require(c.h_iterations >= 1 && c.h_iterations <= 1000, "-csph_h_iterations", "between 1 and 1000", c.h_iterations);
  ph.h_iterations = (int)c.h_iterations;
  if (c.density_mode != "summation") throw UserError("-csph_h_mode adaptive: needs -csph_density summation (h follows the summation density)");
  if (strength) throw UserError("-csph_h_mode adaptive: gas scenes only (a body has a material with strength)");
  if (ph.compact_kernel) throw UserError("-csph_h_mode adaptive: needs -csph_kernel gaussian (the grad-h terms use its analytic dW/dh)");
  if (ph.av_switches())
    throw UserError("-csph_h_mode adaptive: the dissipation switches (-csph_av_limiter " + c.av_limiter +
                    ", -csph_av_balsara) need -csph_h_mode fixed (-csph_scheme limited's limiter: add -csph_av_limiter none)");
  if (ph.av_alpha_evolved()) throw UserError("-csph_h_mode adaptive: -csph_av_alpha_mode morris-monaghan needs -csph_h_mode fixed");
  PetscMPIInt size = 1;
  MPI_Comm_size(comm, &size);
  if (size > 1) throw UserError("-csph_h_mode adaptive: runs on 1 MPI rank only (use -csph_threads N)");
  if (ph.periodic_z && ph.periodic_zmax - ph.periodic_zmin < 2.0 * ph.reach())
    throw UserError("-csph_periodic_z: with -csph_h_mode adaptive the period must be at least 2 * cutoff * -csph_h_max");
}

// --- Time stepping and the CFL conditions -----------------------------------------------------

PetscErrorCode read_stepping(MPI_Comm comm, StepControl *sc, Choices *c)
{
  PetscFunctionBeginUser;
  PetscOptionsBegin(comm, NULL, "csph time step control (the scheme: -ts_type, below)", "csph");
  PetscCall(real_option(PetscOptionsObject, "-csph_cfl", "Courant number: dt <= CFL * min h/(c + 0.6(alpha c + beta max mu)); 0 = no CFL control (fixed -ts_dt)", &sc->courant));
  PetscCall(real_option(PetscOptionsObject, "-csph_cfl_force", "Force condition: dt <= VALUE * min sqrt(h/|a|)", &sc->courant_force));
  PetscCall(real_option(PetscOptionsObject, "-csph_cfl_density", "Density condition (continuity density): dt <= VALUE * min rho/|drho/dt| (default: the scheme's)", &sc->courant_density, &c->cfl_density_set));
  PetscCall(real_option(PetscOptionsObject, "-csph_cfl_axis", "Axis condition (with -csph_axis stop): dt <= VALUE * min r/|v_r| over v_r < 0", &sc->courant_axis));
  PetscCall(real_option(PetscOptionsObject, "-csph_dt_min", "Stop (writing the last good state) when the step falls below this (us)", &sc->dt_min));
  PetscCall(real_option(PetscOptionsObject, "-csph_dt_max", "Largest time step (us)", &sc->dt_max));
  PetscOptionsEnd();
  PetscFunctionReturn(0);
}

void validate_stepping(const StepControl &sc)
{
  require(sc.courant >= 0 && sc.courant <= 2, "-csph_cfl", "between 0 and 2", sc.courant);
  require(sc.courant_force > 0, "-csph_cfl_force", "> 0", sc.courant_force);
  require(sc.courant_axis > 0, "-csph_cfl_axis", "> 0", sc.courant_axis);
  require(sc.courant_density > 0, "-csph_cfl_density", "> 0", sc.courant_density);
  require(sc.dt_min >= 0 && std::isfinite(sc.dt_min), "-csph_dt_min", "finite and >= 0", sc.dt_min);
  require(sc.dt_max > 0, "-csph_dt_max", "> 0", sc.dt_max);
  require(sc.dt_max >= sc.dt_min, "-csph_dt_max", ">= -csph_dt_min", sc.dt_max);
}

// --- Output, checkpoints, feedback ------------------------------------------------------------

PetscErrorCode read_output(MPI_Comm comm, OutputControl *out, Choices *c)
{
  PetscFunctionBeginUser;
  PetscOptionsBegin(comm, NULL, "csph output, checkpoints and restarts", "csph");
  PetscCall(string_option(PetscOptionsObject, "-csph_output", "HDF5 output file (snapshots; an .xmf for ParaView is written beside it)", &out->output));
  PetscCall(real_option(PetscOptionsObject, "-csph_snapshot_dt", "Simulated time between snapshots (us); 0 = initial and final only", &out->snapshot_dt));
  PetscCall(string_option(PetscOptionsObject, "-csph_checkpoint", "Checkpoint file (written atomically every -csph_checkpoint_dt, at the end and on SIGTERM/SIGINT; default: none)", &out->checkpoint));
  PetscCall(real_option(PetscOptionsObject, "-csph_checkpoint_dt", "Simulated time between checkpoints (us); 0 = at the end only", &out->checkpoint_dt));
  PetscCall(int_option(PetscOptionsObject, "-csph_checkpoint_keep", "Checkpoints kept: FILE (newest), FILE.1, ..., FILE.(N-1)", &out->checkpoint_keep));
  PetscCall(string_option(PetscOptionsObject, "-csph_restart", "Continue from this checkpoint (its options are used unless given again; default: none)", &out->restart));
  PetscCall(int_option(PetscOptionsObject, "-csph_threads", "OpenMP threads (0: OMP_NUM_THREADS or all cores)", &c->threads));
  PetscOptionsEnd();
  PetscOptionsBegin(comm, NULL, "csph feedback and monitors (a monitor takes a PETSc viewer, e.g. -csph_monitor_step ascii:steps.txt; it prints every -ts_monitor_frequency steps)", "csph");
  PetscCall(real_option(PetscOptionsObject, "-csph_progress_interval", "Wall seconds between progress lines (step, t, dt and what bounds it, % done, wall, ETA, particle-steps/s; also at each checkpoint); 0: none", &out->progress_interval));
  PetscBool flag;
  PetscCall(PetscOptionsName("-csph_monitor_progress", "The progress line at every step", "csph", &flag));
  PetscCall(PetscOptionsName("-csph_monitor_step", "Each step against its CFL limit and the binding condition (courant, force, axis, density)", "csph", &flag));
  PetscCall(PetscOptionsName("-csph_monitor_conservation", "Totals: mass, axial momentum, kinetic + internal energy, relative changes", "csph", &flag));
  PetscCall(string_option(PetscOptionsObject, "-csph_unused_options", "An option no one read (misspelt, e.g. -ts_tpye): error (stop at start-up) or warn", &out->unused_options));
  PetscCall(PetscOptionsName("-csph_traceback", "On an error, PETSc's full trace instead of one line", "csph", &flag));
  PetscCall(PetscOptionsName("-csph_hdf5_errors", "On an I/O failure, HDF5's own error stack too (off: one line naming the file and the reason)", "csph", &flag));
  PetscBool memory_check = PETSC_TRUE;
  PetscCall(PetscOptionsBool("-csph_memory_check", "Refuse a run whose estimated peak memory exceeds what is available (physical memory, ulimit -v / -d)", "csph", memory_check, &memory_check, NULL));
  PetscOptionsEnd();
  PetscFunctionReturn(0);
}

void validate_output(RunConfig *cfg, const Choices &c)
{
  OutputControl &out = cfg->out;
  require(out.snapshot_dt >= 0, "-csph_snapshot_dt", ">= 0", out.snapshot_dt);
  require(out.checkpoint_dt >= 0, "-csph_checkpoint_dt", ">= 0", out.checkpoint_dt);
  // Steps land on the output times: an interval below the smallest step stops the run.
  require(out.snapshot_dt == 0 || out.snapshot_dt >= 2 * cfg->step.dt_min, "-csph_snapshot_dt", "0 or at least 2 * -csph_dt_min", out.snapshot_dt);
  require(out.checkpoint_dt == 0 || out.checkpoint_dt >= 2 * cfg->step.dt_min, "-csph_checkpoint_dt", "0 or at least 2 * -csph_dt_min", out.checkpoint_dt);
  require(out.checkpoint_keep >= 1 && out.checkpoint_keep <= 100, "-csph_checkpoint_keep", "between 1 and 100", out.checkpoint_keep);
  require(out.progress_interval >= 0 && std::isfinite(out.progress_interval), "-csph_progress_interval", "finite and >= 0 (seconds)", out.progress_interval);
  require_choice("-csph_unused_options", out.unused_options, {"error", "warn"});
  require(c.threads >= 0 && c.threads <= 4096, "-csph_threads", "between 0 and 4096", c.threads);
  cfg->threads = c.threads;
  if (out.output.empty()) throw UserError("-csph_output: needs a file name");
  // Outputs must not overwrite an input or each other (a restart may go on
  // checkpointing to the file it started from).
  if (!out.checkpoint.empty() && same_file(out.checkpoint, out.output))
    throw UserError("-csph_checkpoint: must differ from -csph_output (both '" + out.output + "')");
  if (!out.restart.empty() && same_file(out.restart, out.output))
    throw UserError("-csph_output: must differ from -csph_restart (both '" + out.output + "'): the output would overwrite the checkpoint");
  if (!out.checkpoint.empty() && is_directory(out.checkpoint))
    throw UserError("-csph_checkpoint: '" + out.checkpoint + "' is a directory");
}

// --- Materials ----------------------------------------------------------------------------------

// The material table: the distinct materials of the bodies, in order of
// first use. A body more than 2% from its material's reference density is
// warned about (such a run tends to die later with a negative internal
// energy; at rest with e = 0 it is not in equilibrium).
PetscErrorCode read_material_table(MPI_Comm comm, RunConfig *cfg, const Choices &c)
{
  PetscFunctionBeginUser;
  PetscOptions file_options = NULL;
  bool need_file = false;
  for (const Body &B : cfg->bodies) need_file |= B.material != "gas";
  if (need_file) {
    std::ifstream probe(c.materials_file);
    if (!probe || is_directory(c.materials_file)) throw UserError("-csph_materials_file: cannot read '" + c.materials_file + "'");
    if (same_file(c.materials_file, cfg->out.output))
      throw UserError("-csph_output: must differ from -csph_materials_file (both '" + c.materials_file + "')");
    PetscCall(PetscOptionsCreate(&file_options));
    PetscCall(PetscOptionsInsertFile(comm, file_options, c.materials_file.c_str(), PETSC_TRUE));
  }
  cfg->materials.clear();
  std::vector<double> rho0;
  for (size_t k = 0; k < cfg->bodies.size(); ++k) {
    const Body &B = cfg->bodies[k];
    size_t index = 0;
    while (index < cfg->materials.size() && cfg->materials[index].name != B.material) ++index;
    if (index == cfg->materials.size()) {
      Material m;
      double r0 = 0.0;
      PetscCall(read_material(file_options, B.material, "-csph_body" + std::to_string(k) + "_material", c.gamma, &m, &r0));
      cfg->materials.push_back(m);
      rho0.push_back(r0);
    }
    if (rho0[index] > 0 && std::abs(B.density / rho0[index] - 1.0) > 0.02)
      PetscCall(PetscFPrintf(comm, PETSC_STDERR,
                             "csph: warning: -csph_body%d_density %g differs from the reference density rho0 = %g of its material %s by %.1f%% "
                             "(a state far from it may fail, e.g. with a negative internal energy)\n",
                             (int)k, B.density, rho0[index], B.material.c_str(), 100.0 * std::abs(B.density / rho0[index] - 1.0)));
  }
  if (file_options) {
    PetscCall(check_material_keys(file_options, " in " + c.materials_file));
    PetscCall(PetscOptionsDestroy(&file_options));
  }
  PetscFunctionReturn(0);
}

} // namespace

std::vector<std::string> RunConfig::material_names() const
{
  std::vector<std::string> names;
  for (const auto &m : materials) names.push_back(m.name);
  return names;
}

std::vector<std::string> known_scenes()
{
  std::vector<std::string> scenes;
  if (DIR *d = opendir(CSPH_OPTIONS_DIR)) {
    while (const dirent *e = readdir(d)) {
      const std::string f = e->d_name;
      if (f.size() > 5 && f.compare(f.size() - 5, 5, ".opts") == 0 && f != "materials.opts") scenes.push_back(f.substr(0, f.size() - 5));
    }
    closedir(d);
  }
  std::sort(scenes.begin(), scenes.end());
  return scenes;
}

std::string RunConfig::material_parameters() const
{
  std::string text;
  auto put = [&text](const char *key, double v) { // the shortest text that reads back as v
    char buf[64];
    const auto end = std::to_chars(buf, buf + sizeof buf, v).ptr;
    text += std::string(" ") + key + "=" + std::string(buf, end);
  };
  for (const Material &m : materials) {
    text += m.name + ": eos=" + (m.eos == EosKind::ideal_gas ? "ideal_gas" : "mie_gruneisen");
    if (m.eos == EosKind::ideal_gas) put("gamma", m.gas.gamma);
    else {
      put("rho0", m.mg.rho0);
      put("c0", m.mg.c0);
      put("s", m.mg.s);
      put("gamma0", m.mg.gamma0);
    }
    put("shear_modulus", m.shear_modulus);
    put("yield", m.yield);
    put("spall", m.spall_pressure);
    if (m.flow.varies()) { // a flow stress model (epp, the default, adds nothing)
      const physics::FlowStress &f = m.flow;
      const bool jc = f.model == physics::StrengthModel::johnson_cook;
      text += jc ? " strength=johnson-cook" : " strength=steinberg-guinan";
      put("heat_capacity", f.heat_capacity);
      put("room_temperature", f.T_room);
      if (jc)
        for (auto [k, v] : {std::pair{"jc_A", f.jc.A}, {"jc_B", f.jc.B}, {"jc_n", f.jc.n}, {"jc_C", f.jc.C}, {"jc_m", f.jc.m},
                            {"jc_eps_dot0", f.jc.eps_dot0}, {"jc_T_melt", f.jc.T_melt}})
          put(k, v);
      else
        for (auto [k, v] : {std::pair{"sg_Y0", f.sg.Y0}, {"sg_Ymax", f.sg.Ymax}, {"sg_beta", f.sg.beta}, {"sg_n", f.sg.n},
                            {"sg_eps_i", f.sg.eps_i}, {"sg_pressure_coeff", f.sg.A}, {"sg_temperature_coeff", f.sg.B}, {"sg_T_melt0", f.sg.T_melt0},
                            {"sg_melt_a", f.sg.a}, {"sg_melt_gamma0", f.sg.gamma0}})
          put(k, v);
    }
    text += "\n";
  }
  return text;
}

PetscErrorCode validate_ts_options()
{
  PetscFunctionBeginUser;
  char buf[256];
  PetscBool set;
  PetscCall(PetscOptionsGetString(NULL, NULL, "-ts_type", buf, sizeof buf, &set));
  if (set) require_choice("-ts_type", buf, {"euler", "rk", "ssp"});
  PetscCall(PetscOptionsGetString(NULL, NULL, "-ts_rk_type", buf, sizeof buf, &set));
  if (set) require_choice("-ts_rk_type", buf, {"1fe", "2a", "2b", "3", "3bs", "4", "5f", "5dp", "5bs", "6vr", "7vr", "8vr"});
  PetscCall(PetscOptionsGetString(NULL, NULL, "-ts_ssp_type", buf, sizeof buf, &set));
  if (set) require_choice("-ts_ssp_type", buf, {"rks2", "rks3", "rk104"});
  PetscCall(PetscOptionsGetString(NULL, NULL, "-ts_adapt_type", buf, sizeof buf, &set));
  if (set) require_choice("-ts_adapt_type", buf, {"none", "basic"});
  for (const char *opt : {"-ts_max_time", "-ts_dt", "-ts_rtol", "-ts_atol"}) PetscCall(check_number(NULL, opt, Number::real));
  PetscCall(check_number(NULL, "-ts_max_steps", Number::integer));
  PetscReal v;
  PetscCall(PetscOptionsGetReal(NULL, NULL, "-ts_max_time", &v, &set));
  if (set) require(v >= 0 && std::isfinite(v), "-ts_max_time", "a number >= 0", v);
  PetscCall(PetscOptionsGetReal(NULL, NULL, "-ts_dt", &v, &set));
  if (set) require(v > 0 && std::isfinite(v), "-ts_dt", "a positive number", v);
  PetscFunctionReturn(0);
}

PetscErrorCode read_config(MPI_Comm comm, RunConfig *cfg)
{
  PetscFunctionBeginUser;
  PetscBool help = PETSC_FALSE;
  PetscCall(PetscOptionsHasHelp(NULL, &help));
  cfg->help = help;
  Choices c;
  // Every block first (with -help: each is listed), ...
  PetscCall(read_scene(comm, cfg, &c));
  cfg->bodies.assign(c.nbodies, Body{});
  for (PetscInt k = 0; k < c.nbodies; ++k) PetscCall(read_body(comm, (int)k, help, &cfg->bodies[k]));
  PetscCall(read_physics(comm, &cfg->physics, &c));
  Fragmentation frag;
  PetscCall(read_fragmentation(comm, &cfg->physics, &frag));
  PetscCall(read_adaptive_h(comm, &cfg->physics, &c));
  PetscCall(read_stepping(comm, &cfg->step, &c));
  PetscCall(read_output(comm, &cfg->out, &c));
  if (help) {
    PetscCall(material_help(comm, c.materials_file));
    PetscFunctionReturn(0);
  }
  // ... then the names, then the values.
  PetscCall(check_unknown_options(c.nbodies));
  validate_physics(cfg->physics, c);
  validate_stepping(cfg->step);
  validate_output(cfg, c);
  for (PetscInt k = 0; k < c.nbodies; ++k) validate_body((int)k, cfg->bodies[k], cfg->physics, c.geometry);
  PetscCall(read_material_table(comm, cfg, c));

  bool strength = false;
  for (const Material &m : cfg->materials) strength |= m.has_strength();
  for (const Material &m : cfg->materials)
    if (m.flow.varies() && c.density_mode != "continuity")
      throw UserError("-csph_material_" + m.name + "_strength: johnson-cook and steinberg-guinan need -csph_density continuity");
  if (strength && cfg->physics.geometry != Geometry::rz)
    throw UserError("-csph_geometry: material strength is implemented for rz only (got " + c.geometry + ")");
  apply_scheme(cfg->physics, cfg->step, c, strength);
  validate_alpha_mode(cfg->physics, c);
  validate_fragmentation(cfg->physics, frag, cfg->bodies, strength);
  validate_adaptive_h(comm, cfg->physics, c, strength);
  cfg->layout = StateLayout::make(cfg->physics.geometry, c.density_mode == "continuity", strength, cfg->physics.damage,
                                  cfg->physics.adaptive_h, cfg->physics.av_alpha_evolved());

  // The options of this run, as text for the output file.
  char *all = NULL;
  PetscCall(PetscOptionsGetAll(NULL, &all));
  cfg->options_text = all ? all : "";
  PetscBool scheme_given = PETSC_FALSE;
  PetscCall(PetscOptionsHasName(NULL, NULL, "-csph_scheme", &scheme_given));
  if (!scheme_given) cfg->options_text += " -csph_scheme " + c.scheme; // the file says which defaults it ran with
  PetscCall(PetscFree(all));
  PetscFunctionReturn(0);
}

} // namespace csph
