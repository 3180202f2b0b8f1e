// Every -csph_ option of a run, read from the PETSc options database (command
// line and -options_file scenes), validated, with -help text.
#pragma once
#include <limits>
#include <string>
#include <vector>

#include <petscsys.h>

#include "physics/material.hpp"
#include "physics/sph_model.hpp"
#include "scene/scene.hpp"

namespace csph {

struct StepControl {
  double courant = 0.3;       // -csph_cfl: dt <= courant * min h / signal speed; 0 disables CFL control
  double courant_force = 0.25; // -csph_cfl_force: dt <= courant_force * min sqrt(h / |a|)
  double courant_axis = 0.5;  // -csph_cfl_axis: dt <= courant_axis * min r / |v_r| (v_r < 0)
  double courant_density = 0.1; // -csph_cfl_density: dt <= courant_density * min rho / |drho/dt|
  double dt_min = 1e-9;       // -csph_dt_min: stop when the stable step falls below
  double dt_max = std::numeric_limits<double>::infinity(); // -csph_dt_max
};

struct OutputControl {
  std::string output = "csph.h5"; // -csph_output
  double snapshot_dt = 0.0;       // -csph_snapshot_dt: 0 = initial and final state only
  std::string checkpoint;         // -csph_checkpoint
  double checkpoint_dt = 0.0;     // -csph_checkpoint_dt
  std::string restart;            // -csph_restart
  PetscInt checkpoint_keep = 1;   // -csph_checkpoint_keep: checkpoints kept (FILE, FILE.1, ...)
  double progress_interval = 10;  // -csph_progress_interval: wall seconds between progress lines; 0: none
  std::string unused_options = "error"; // -csph_unused_options error | warn
};

struct RunConfig {
  std::string scene = "unnamed";
  PhysicsOptions physics;
  StateLayout layout;
  std::vector<Body> bodies;
  std::vector<Material> materials; // the table; bodies refer to it by name
  StepControl step;
  OutputControl out;
  int threads = 0;                 // -csph_threads (0: all cores / OMP_NUM_THREADS)
  std::string options_text;        // the options of this run, for the output file
  bool help = false;               // -help: the blocks were listed, nothing validated
  std::vector<std::string> material_names() const;
  // The parameters of every material of the table, one line each:
  // "NAME: eos=KIND KEY=VALUE ..." with the -csph_material_NAME_KEY keys
  // (gas: gamma from -csph_gamma), units cm, g, us, Mbar.
  std::string material_parameters() const;
};

// Reads and validates every option; throws UserError naming the offending
// option and what is allowed. Every -csph_ option is read first and an
// unknown one (a misspelt name, a body beyond -csph_bodies, a material key
// that does not exist) is refused before any value is validated. With
// -help the options are listed with their defaults and nothing is validated
// (cfg->help set).
PetscErrorCode read_config(MPI_Comm comm, RunConfig *cfg);

// The scenes of the options folder, for the message of a run without one.
std::vector<std::string> known_scenes();

// Checks the -ts_type family before TSSetFromOptions sees it (explicit
// schemes that carry the whole state only); throws UserError.
PetscErrorCode validate_ts_options();

} // namespace csph
