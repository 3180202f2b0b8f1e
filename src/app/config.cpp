#include "app/config.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <sys/stat.h>

#include "app/errors.hpp"

#ifndef CSPH_OPTIONS_DIR
#define CSPH_OPTIONS_DIR "options"
#endif

namespace csph {

namespace {

std::string join(const std::vector<std::string> &v, const char *sep = ", ")
{
  std::string s;
  for (size_t k = 0; k < v.size(); ++k) s += (k ? sep : "") + v[k];
  return s;
}

void require(bool ok, const std::string &option, const std::string &allowed, double got)
{
  if (!ok) {
    std::ostringstream s;
    s << option << ": must be " << allowed << " (got " << got << ")";
    throw UserError(s.str());
  }
}

void require_choice(const std::string &option, const std::string &value, const std::vector<std::string> &allowed)
{
  if (std::find(allowed.begin(), allowed.end(), value) == allowed.end())
    throw UserError(option + ": unknown value '" + value + "' (allowed: " + join(allowed) + ")");
}

bool is_directory(const std::string &path)
{
  struct stat st;
  return stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

// The same existing file (by device and inode), or the same name.
bool same_file(const std::string &a, const std::string &b)
{
  struct stat sa, sb;
  if (stat(a.c_str(), &sa) == 0 && stat(b.c_str(), &sb) == 0) return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
  return a == b;
}

// PETSc's message for a malformed number does not name the option, and it
// takes an option given without a value as not given: check the text of a
// numeric option first (each comma-separated item of an array).
enum class Number { real, integer, real_array };

PetscErrorCode check_number(PetscOptions db, const std::string &opt, Number kind)
{
  PetscFunctionBeginUser;
  char buf[PETSC_MAX_PATH_LEN] = "";
  PetscBool set = PETSC_FALSE;
  PetscCall(PetscOptionsGetString(db, NULL, opt.c_str(), buf, sizeof buf, &set));
  if (!set) PetscFunctionReturn(0);
  const std::string text = buf;
  if (text.empty()) throw UserError(opt + ": needs a value");
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = kind == Number::real_array ? text.find(',', start) : std::string::npos;
    const std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    char *end = nullptr;
    bool range = true;
    if (kind == Number::integer) {
      const long long v = std::strtoll(item.c_str(), &end, 10);
      range = v >= PETSC_MIN_INT && v <= PETSC_MAX_INT;
    } else {
      (void)std::strtod(item.c_str(), &end);
    }
    const bool keyword = item.rfind("PETSC_", 0) == 0; // PETSC_DEFAULT, PETSC_INFINITY, ...
    if (!keyword && (item.empty() || *end != '\0' || !range))
      throw UserError(opt + ": " + (kind == Number::integer ? "not an integer" : kind == Number::real ? "not a number" : "not a comma-separated list of numbers") +
                      " (got '" + text + "')");
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  PetscFunctionReturn(0);
}

PetscErrorCode real_option(PetscOptionItems *PetscOptionsObject, const std::string &opt, const char *help, double *value, PetscBool *set = NULL)
{
  PetscFunctionBeginUser;
  PetscCall(check_number(NULL, opt, Number::real));
  PetscReal v = *value;
  PetscCall(PetscOptionsReal(opt.c_str(), help, "csph", v, &v, set));
  *value = v;
  PetscFunctionReturn(0);
}

PetscErrorCode int_option(PetscOptionItems *PetscOptionsObject, const std::string &opt, const char *help, PetscInt *value)
{
  PetscFunctionBeginUser;
  PetscCall(check_number(NULL, opt, Number::integer));
  PetscCall(PetscOptionsInt(opt.c_str(), help, "csph", *value, value, NULL));
  PetscFunctionReturn(0);
}

PetscErrorCode bool_option(PetscOptionItems *PetscOptionsObject, const std::string &opt, const char *help, PetscBool *value)
{
  PetscFunctionBeginUser;
  char buf[64] = "";
  PetscBool set = PETSC_FALSE;
  PetscCall(PetscOptionsGetString(NULL, NULL, opt.c_str(), buf, sizeof buf, &set));
  if (set && *buf) {
    std::string v = buf;
    for (char &c : v) c = (char)std::tolower((unsigned char)c);
    require_choice(opt, v, {"true", "false", "yes", "no", "on", "off", "1", "0"});
  }
  PetscCall(PetscOptionsBool(opt.c_str(), help, "csph", *value, value, NULL));
  PetscFunctionReturn(0);
}

// A material option: the command line / scene first, then the materials file.
PetscErrorCode material_real(PetscOptions file, const std::string &name, const char *key, double *value, PetscBool *found)
{
  PetscFunctionBeginUser;
  const std::string opt = "-csph_material_" + name + "_" + key;
  PetscReal v = *value;
  PetscCall(check_number(NULL, opt, Number::real));
  PetscCall(PetscOptionsGetReal(NULL, NULL, opt.c_str(), &v, found));
  if (!*found && file) PetscCall(check_number(file, opt, Number::real));
  if (!*found && file) PetscCall(PetscOptionsGetReal(file, NULL, opt.c_str(), &v, found));
  *value = v;
  PetscFunctionReturn(0);
}

PetscErrorCode material_string(PetscOptions file, const std::string &name, const char *key, std::string *value, PetscBool *found)
{
  PetscFunctionBeginUser;
  const std::string opt = "-csph_material_" + name + "_" + key;
  char buf[PETSC_MAX_PATH_LEN] = "";
  PetscCall(PetscOptionsGetString(NULL, NULL, opt.c_str(), buf, sizeof buf, found));
  if (!*found && file) PetscCall(PetscOptionsGetString(file, NULL, opt.c_str(), buf, sizeof buf, found));
  if (*found) *value = buf;
  PetscFunctionReturn(0);
}

// used_by: the body option that names the material (for the messages).
PetscErrorCode read_material(PetscOptions file, const std::string &name, const std::string &used_by, double gas_gamma, Material *m)
{
  PetscFunctionBeginUser;
  m->name = name;
  if (name == "gas") { // the built-in ideal gas, gamma from -csph_gamma
    m->eos = EosKind::ideal_gas;
    m->gas.gamma = gas_gamma;
    PetscFunctionReturn(0);
  }
  std::string eos;
  PetscBool found;
  PetscCall(material_string(file, name, "eos", &eos, &found));
  if (!found)
    throw UserError(used_by + ": unknown material '" + name + "' (no -csph_material_" + name +
                    "_eos; the built-in materials are gas and those of -csph_materials_file, e.g. copper, aluminum, tungsten, steel)");
  require_choice("-csph_material_" + name + "_eos", eos, {"ideal_gas", "mie_gruneisen"});
  if (eos == "ideal_gas") {
    m->eos = EosKind::ideal_gas;
    m->gas.gamma = gas_gamma;
    PetscCall(material_real(file, name, "gamma", &m->gas.gamma, &found));
    require(m->gas.gamma > 1.0 && std::isfinite(m->gas.gamma), "-csph_material_" + name + "_gamma", "finite and > 1", m->gas.gamma);
  } else {
    m->eos = EosKind::mie_gruneisen;
    const char *keys[] = {"rho0", "c0", "s", "gamma0"};
    double *vals[] = {&m->mg.rho0, &m->mg.c0, &m->mg.s, &m->mg.gamma0};
    for (int k = 0; k < 4; ++k) {
      PetscCall(material_real(file, name, keys[k], vals[k], &found));
      if (!found) throw UserError("-csph_material_" + name + "_" + keys[k] + ": missing for the Mie-Gruneisen material '" + name + "'");
    }
    require(m->mg.rho0 > 0 && std::isfinite(m->mg.rho0), "-csph_material_" + name + "_rho0", "finite and > 0", m->mg.rho0);
    require(m->mg.c0 > 0 && std::isfinite(m->mg.c0), "-csph_material_" + name + "_c0", "finite and > 0", m->mg.c0);
    require(std::isfinite(m->mg.s), "-csph_material_" + name + "_s", "a finite number", m->mg.s);
    require(std::isfinite(m->mg.gamma0), "-csph_material_" + name + "_gamma0", "a finite number", m->mg.gamma0);
  }
  PetscCall(material_real(file, name, "shear_modulus", &m->shear_modulus, &found));
  PetscCall(material_real(file, name, "yield", &m->yield, &found));
  PetscCall(material_real(file, name, "spall", &m->spall_pressure, &found));
  require(m->shear_modulus >= 0 && std::isfinite(m->shear_modulus), "-csph_material_" + name + "_shear_modulus", "finite and >= 0", m->shear_modulus);
  require(m->yield >= 0 && std::isfinite(m->yield), "-csph_material_" + name + "_yield", "finite and >= 0", m->yield);
  require(m->spall_pressure <= 0, "-csph_material_" + name + "_spall", "<= 0 (a tension limit)", m->spall_pressure);
  PetscFunctionReturn(0);
}

// Reads up to 8 values (PETSc drops those beyond the buffer silently): the
// callers check the count.
PetscErrorCode read_real_array(PetscOptionItems *PetscOptionsObject, const char *opt, const char *help, std::vector<double> *v)
{
  PetscFunctionBeginUser;
  PetscReal buf[8];
  PetscInt n = 8;
  PetscBool set = PETSC_FALSE;
  PetscCall(check_number(NULL, opt, Number::real_array));
  PetscCall(PetscOptionsRealArray(opt, help, "csph", buf, &n, &set));
  if (set) v->assign(buf, buf + n);
  PetscFunctionReturn(0);
}

} // namespace

std::vector<std::string> RunConfig::material_names() const
{
  std::vector<std::string> names;
  for (const auto &m : materials) names.push_back(m.name);
  return names;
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
  PhysicsOptions &ph = cfg->physics;
  char buf[PETSC_MAX_PATH_LEN];
  PetscBool set;
  std::string geometry = "rz", density_mode = "continuity", bessel = "table", axis = "reflect";
  double gamma = 5.0 / 3.0;
  std::vector<double> periodic;
  double mirror = 0.0;
  PetscBool mirror_set = PETSC_FALSE, no_hoop = PETSC_FALSE;
  PetscInt nbodies = 1, threads = 0;
  std::string materials_file = std::string(CSPH_OPTIONS_DIR) + "/materials.opts";

  PetscOptionsBegin(comm, NULL, "csph: cylindrical SPH with strength (units: cm, g, us; pressure Mbar)", "csph");
  PetscCall(PetscOptionsString("-csph_scene", "Name of the scene (a label written to the output)", "csph", cfg->scene.c_str(), buf, sizeof buf, &set));
  if (set) cfg->scene = buf;
  PetscCall(PetscOptionsString("-csph_geometry", "Geometry: cyl1d (1D cylindrical shells), rz (2D axisymmetric tori), planar2d, cart3d", "csph", geometry.c_str(), buf, sizeof buf, &set));
  if (set) geometry = buf;
  PetscCall(real_option(PetscOptionsObject, "-csph_h", "Smoothing length h of the Gaussian kernel exp(-q^2) (cm)", &ph.h));
  PetscCall(real_option(PetscOptionsObject, "-csph_cutoff", "Kernel cutoff radius in units of h", &ph.cutoff));
  PetscCall(real_option(PetscOptionsObject, "-csph_alpha", "Artificial viscosity, linear coefficient alpha", &ph.alpha));
  PetscCall(real_option(PetscOptionsObject, "-csph_beta", "Artificial viscosity, quadratic coefficient beta", &ph.beta));
  PetscCall(real_option(PetscOptionsObject, "-csph_eta", "Artificial viscosity softening eta (mu = h U.x/(x^2 + eta^2 h^2))", &ph.eta));
  PetscCall(real_option(PetscOptionsObject, "-csph_g1", "Artificial heat flux, linear coefficient g1 (eq. 40)", &ph.g1));
  PetscCall(real_option(PetscOptionsObject, "-csph_g2", "Artificial heat flux, quadratic coefficient g2 (eq. 40)", &ph.g2));
  PetscCall(real_option(PetscOptionsObject, "-csph_gamma", "Ratio of specific heats of the built-in ideal gas 'gas'", &gamma));
  PetscCall(PetscOptionsString("-csph_density", "Density: continuity (evolved, default) or summation (sum_j m_j W_ij)", "csph", density_mode.c_str(), buf, sizeof buf, &set));
  if (set) density_mode = buf;
  PetscCall(PetscOptionsString("-csph_bessel", "Bessel functions of the ring kernel: table (fast) or exact (Boost.Math)", "csph", bessel.c_str(), buf, sizeof buf, &set));
  if (set) bessel = buf;
  PetscCall(PetscOptionsString("-csph_axis", "The symmetry axis: reflect (a ring reaching r < 0 re-emerges at |r|) or stop (r < 0 stops the run; with -csph_cfl_axis)", "csph", axis.c_str(), buf, sizeof buf, &set));
  if (set) axis = buf;
  PetscCall(bool_option(PetscOptionsObject, "-csph_no_hoop", "Leave out the i = j hoop self-force of eqs. (24)-(25) (for demonstration only)", &no_hoop));
  PetscCall(real_option(PetscOptionsObject, "-csph_mirror_z", "Mirror plane at z = VALUE (rz, cart3d)", &mirror, &mirror_set));
  PetscCall(read_real_array(PetscOptionsObject, "-csph_periodic_z", "Periodic in z over ZMIN,ZMAX (rz, cart3d)", &periodic));
  PetscCall(real_option(PetscOptionsObject, "-csph_cfl", "Courant number: dt <= CFL * min h/(c + 0.6(alpha c + beta max mu)); 0 = no CFL control (fixed -ts_dt)", &cfg->step.courant));
  PetscCall(real_option(PetscOptionsObject, "-csph_cfl_force", "Force condition: dt <= VALUE * min sqrt(h/|a|)", &cfg->step.courant_force));
  PetscCall(real_option(PetscOptionsObject, "-csph_cfl_density", "Density condition (continuity density): dt <= VALUE * min rho/|drho/dt|", &cfg->step.courant_density));
  PetscCall(real_option(PetscOptionsObject, "-csph_cfl_axis", "Axis condition (with -csph_axis stop): dt <= VALUE * min r/|v_r| over v_r < 0", &cfg->step.courant_axis));
  PetscCall(real_option(PetscOptionsObject, "-csph_dt_min", "Stop (writing the last good state) when the step falls below this (us)", &cfg->step.dt_min));
  PetscCall(real_option(PetscOptionsObject, "-csph_dt_max", "Largest time step (us)", &cfg->step.dt_max));
  PetscCall(PetscOptionsString("-csph_output", "HDF5 output file (snapshots; an .xmf for ParaView is written beside it)", "csph", cfg->out.output.c_str(), buf, sizeof buf, &set));
  if (set) cfg->out.output = buf;
  PetscCall(real_option(PetscOptionsObject, "-csph_snapshot_dt", "Simulated time between snapshots (us); 0 = initial and final only", &cfg->out.snapshot_dt));
  PetscCall(PetscOptionsString("-csph_checkpoint", "Checkpoint file (written atomically every -csph_checkpoint_dt and at the end)", "csph", "", buf, sizeof buf, &set));
  if (set) cfg->out.checkpoint = buf;
  PetscCall(real_option(PetscOptionsObject, "-csph_checkpoint_dt", "Simulated time between checkpoints (us)", &cfg->out.checkpoint_dt));
  PetscCall(PetscOptionsString("-csph_restart", "Continue from this checkpoint file", "csph", "", buf, sizeof buf, &set));
  if (set) cfg->out.restart = buf;
  PetscCall(PetscOptionsString("-csph_materials_file", "Options file defining the materials (-csph_material_NAME_*)", "csph", materials_file.c_str(), buf, sizeof buf, &set));
  if (set) materials_file = buf;
  PetscCall(int_option(PetscOptionsObject, "-csph_threads", "OpenMP threads (0: OMP_NUM_THREADS or all cores)", &threads));
  PetscCall(int_option(PetscOptionsObject, "-csph_bodies", "Number of bodies (each described by -csph_bodyK_* options)", &nbodies));
  PetscOptionsEnd();

  // Validation of the scalar options.
  require_choice("-csph_geometry", geometry, {"cyl1d", "rz", "planar2d", "cart3d"});
  parse_geometry(geometry, &ph.geometry);
  require(ph.h > 0 && std::isfinite(ph.h), "-csph_h", "a positive number", ph.h);
  require(ph.cutoff >= 1.0 && ph.cutoff <= 10.0, "-csph_cutoff", "between 1 and 10 (in units of h)", ph.cutoff);
  require(ph.alpha >= 0 && std::isfinite(ph.alpha), "-csph_alpha", "finite and >= 0", ph.alpha);
  require(ph.beta >= 0 && std::isfinite(ph.beta), "-csph_beta", "finite and >= 0", ph.beta);
  require(ph.eta > 0 && std::isfinite(ph.eta), "-csph_eta", "finite and > 0", ph.eta);
  require(ph.g1 >= 0 && std::isfinite(ph.g1), "-csph_g1", "finite and >= 0", ph.g1);
  require(ph.g2 >= 0 && std::isfinite(ph.g2), "-csph_g2", "finite and >= 0", ph.g2);
  require(gamma > 1.0 && std::isfinite(gamma), "-csph_gamma", "> 1", gamma);
  require_choice("-csph_density", density_mode, {"continuity", "summation"});
  require_choice("-csph_bessel", bessel, {"table", "exact"});
  ph.exact_bessel = bessel == "exact";
  ph.hoop_self_force = !no_hoop;
  require_choice("-csph_axis", axis, {"reflect", "stop"});
  ph.axis_reflect = axis == "reflect";
  require(cfg->step.courant >= 0 && cfg->step.courant <= 2, "-csph_cfl", "between 0 and 2", cfg->step.courant);
  require(cfg->step.courant_force > 0, "-csph_cfl_force", "> 0", cfg->step.courant_force);
  require(cfg->step.courant_axis > 0, "-csph_cfl_axis", "> 0", cfg->step.courant_axis);
  require(cfg->step.courant_density > 0, "-csph_cfl_density", "> 0", cfg->step.courant_density);
  require(cfg->step.dt_min >= 0 && std::isfinite(cfg->step.dt_min), "-csph_dt_min", "finite and >= 0", cfg->step.dt_min);
  require(cfg->step.dt_max > 0, "-csph_dt_max", "> 0", cfg->step.dt_max);
  require(cfg->step.dt_max >= cfg->step.dt_min, "-csph_dt_max", ">= -csph_dt_min", cfg->step.dt_max);
  require(cfg->out.snapshot_dt >= 0, "-csph_snapshot_dt", ">= 0", cfg->out.snapshot_dt);
  require(cfg->out.checkpoint_dt >= 0, "-csph_checkpoint_dt", ">= 0", cfg->out.checkpoint_dt);
  // Steps land on the output times: an interval below the smallest step stops the run.
  require(cfg->out.snapshot_dt == 0 || cfg->out.snapshot_dt >= 2 * cfg->step.dt_min, "-csph_snapshot_dt", "0 or at least 2 * -csph_dt_min", cfg->out.snapshot_dt);
  require(cfg->out.checkpoint_dt == 0 || cfg->out.checkpoint_dt >= 2 * cfg->step.dt_min, "-csph_checkpoint_dt", "0 or at least 2 * -csph_dt_min", cfg->out.checkpoint_dt);
  require(threads >= 0 && threads <= 4096, "-csph_threads", "between 0 and 4096", threads);
  require(nbodies >= 1 && nbodies <= 64, "-csph_bodies", "between 1 and 64", nbodies);
  if (cfg->out.output.empty()) throw UserError("-csph_output: needs a file name");
  // Outputs must not overwrite an input or each other (a restart may go on
  // checkpointing to the file it started from).
  if (!cfg->out.checkpoint.empty() && same_file(cfg->out.checkpoint, cfg->out.output))
    throw UserError("-csph_checkpoint: must differ from -csph_output (both '" + cfg->out.output + "')");
  if (!cfg->out.restart.empty() && same_file(cfg->out.restart, cfg->out.output))
    throw UserError("-csph_output: must differ from -csph_restart (both '" + cfg->out.output + "'): the output would overwrite the checkpoint");
  if (!cfg->out.checkpoint.empty() && is_directory(cfg->out.checkpoint))
    throw UserError("-csph_checkpoint: '" + cfg->out.checkpoint + "' is a directory");
  cfg->threads = threads;
  if (mirror_set) {
    require(std::isfinite(mirror), "-csph_mirror_z", "a finite number", mirror);
    if (ph.geometry != Geometry::rz && ph.geometry != Geometry::cart3d)
      throw UserError("-csph_mirror_z: only for geometries rz and cart3d (got " + geometry + ")");
    ph.mirror_z = true;
    ph.mirror_z0 = mirror;
  }
  if (!periodic.empty()) {
    if (periodic.size() != 2 || !(periodic[1] > periodic[0]) || !std::isfinite(periodic[0]) || !std::isfinite(periodic[1]))
      throw UserError("-csph_periodic_z: needs ZMIN,ZMAX with ZMAX > ZMIN (finite)");
    if (ph.geometry != Geometry::rz && ph.geometry != Geometry::cart3d)
      throw UserError("-csph_periodic_z: only for geometries rz and cart3d (got " + geometry + ")");
    if (ph.mirror_z) throw UserError("-csph_periodic_z: cannot be combined with -csph_mirror_z");
    ph.periodic_z = true;
    ph.periodic_zmin = periodic[0];
    ph.periodic_zmax = periodic[1];
    if (periodic[1] - periodic[0] < 2.0 * ph.cutoff * ph.h)
      throw UserError("-csph_periodic_z: the period must be at least two kernel cutoffs (2 * cutoff * h)");
  }

  // Bodies.
  cfg->bodies.assign(nbodies, Body{});
  for (PetscInt k = 0; k < nbodies; ++k) {
    Body &B = cfg->bodies[k];
    const std::string p = "-csph_body" + std::to_string(k) + "_";
    const std::string title = "csph body " + std::to_string(k);
    PetscOptionsBegin(comm, NULL, title.c_str(), "csph");
    PetscCall(PetscOptionsString((p + "shape").c_str(), "sphere (half-disk in rz; with _inner_radius a shell) or rectangle (an r-z rectangle / box)", "csph", B.shape.c_str(), buf, sizeof buf, &set));
    if (set) B.shape = buf;
    PetscCall(read_real_array(PetscOptionsObject, (p + "center").c_str(), "Sphere centre, one value per dimension (rz: 0,Z) (cm)", &B.center));
    PetscCall(real_option(PetscOptionsObject, (p + "radius").c_str(), "Sphere radius (cm)", &B.radius));
    PetscCall(real_option(PetscOptionsObject, (p + "inner_radius").c_str(), "Inner radius of a spherical shell (cm)", &B.inner_radius));
    PetscCall(read_real_array(PetscOptionsObject, (p + "lo").c_str(), "Rectangle lower corner (rz: R0,Z0) (cm)", &B.lo));
    PetscCall(read_real_array(PetscOptionsObject, (p + "hi").c_str(), "Rectangle upper corner (rz: R1,Z1) (cm)", &B.hi));
    PetscCall(real_option(PetscOptionsObject, (p + "particles_per_h").c_str(), "Particles per smoothing length (lattice spacing h/VALUE)", &B.particles_per_h));
    PetscCall(real_option(PetscOptionsObject, (p + "density").c_str(), "Initial density (g/cm^3)", &B.density));
    PetscCall(real_option(PetscOptionsObject, (p + "energy").c_str(), "Initial specific internal energy (cm^2/us^2)", &B.energy));
    PetscCall(PetscOptionsString((p + "material").c_str(), "Material name (gas, or one of -csph_materials_file)", "csph", B.material.c_str(), buf, sizeof buf, &set));
    if (set) B.material = buf;
    PetscCall(PetscOptionsString((p + "velocity_mode").c_str(), "uniform (-_velocity), spherical or cylindrical (inward at -_speed)", "csph", B.velocity_mode.c_str(), buf, sizeof buf, &set));
    if (set) B.velocity_mode = buf;
    PetscCall(real_option(PetscOptionsObject, (p + "speed").c_str(), "Inward speed for spherical/cylindrical velocity (cm/us)", &B.speed));
    PetscCall(read_real_array(PetscOptionsObject, (p + "velocity").c_str(), "Uniform velocity, one value per dimension (cm/us)", &B.velocity));
    PetscOptionsEnd();
    require_choice(p + "shape", B.shape, {"sphere", "rectangle"});
    require_choice(p + "velocity_mode", B.velocity_mode, {"uniform", "spherical", "cylindrical"});
    require(B.particles_per_h > 0 && std::isfinite(B.particles_per_h), p + "particles_per_h", "a positive number", B.particles_per_h);
    require(B.density > 0 && std::isfinite(B.density), p + "density", "finite and > 0", B.density);
    require(B.energy >= 0 && std::isfinite(B.energy), p + "energy", "finite and >= 0", B.energy);
    require(std::isfinite(B.speed), p + "speed", "a finite number", B.speed);
    for (const auto &a : {std::make_pair("center", &B.center), std::make_pair("lo", &B.lo), std::make_pair("hi", &B.hi), std::make_pair("velocity", &B.velocity)})
      for (double x : *a.second) require(std::isfinite(x), p + a.first, "finite numbers", x);
    if (B.shape == "sphere") {
      require(B.radius > 0 && std::isfinite(B.radius), p + "radius", "finite and > 0 for a sphere", B.radius);
      require(B.inner_radius >= 0 && B.inner_radius < B.radius, p + "inner_radius", "in [0, radius)", B.inner_radius);
    }
    if (!B.velocity.empty() && B.velocity.size() != size_t(dimension(ph.geometry)))
      throw UserError(p + "velocity: needs " + std::to_string(dimension(ph.geometry)) + " comma-separated values for geometry " + geometry);
  }

  // The material table: the distinct materials of the bodies, in order of
  // first use.
  PetscOptions file_options = NULL;
  bool need_file = false;
  for (const Body &B : cfg->bodies) need_file |= B.material != "gas";
  if (need_file) {
    std::ifstream probe(materials_file);
    if (!probe || is_directory(materials_file)) throw UserError("-csph_materials_file: cannot read '" + materials_file + "'");
    if (same_file(materials_file, cfg->out.output))
      throw UserError("-csph_output: must differ from -csph_materials_file (both '" + materials_file + "')");
    PetscCall(PetscOptionsCreate(&file_options));
    PetscCall(PetscOptionsInsertFile(comm, file_options, materials_file.c_str(), PETSC_TRUE));
  }
  cfg->materials.clear();
  for (PetscInt k = 0; k < nbodies; ++k) {
    const Body &B = cfg->bodies[k];
    bool known = false;
    for (const Material &m : cfg->materials) known |= m.name == B.material;
    if (known) continue;
    Material m;
    PetscCall(read_material(file_options, B.material, "-csph_body" + std::to_string(k) + "_material", gamma, &m));
    cfg->materials.push_back(m);
  }
  if (file_options) PetscCall(PetscOptionsDestroy(&file_options));

  bool strength = false;
  for (const Material &m : cfg->materials) strength |= m.has_strength();
  if (strength && ph.geometry != Geometry::rz)
    throw UserError("-csph_geometry: material strength is implemented for rz only (got " + geometry + ")");
  cfg->layout = StateLayout::make(ph.geometry, density_mode == "continuity", strength);

  // The options of this run, as text for the output file.
  char *all = NULL;
  PetscCall(PetscOptionsGetAll(NULL, &all));
  cfg->options_text = all ? all : "";
  PetscCall(PetscFree(all));
  PetscFunctionReturn(0);
}

} // namespace csph
