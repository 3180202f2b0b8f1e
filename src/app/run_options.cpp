#include "app/run_options.hpp"

#include <cstdlib>
#include <utility>
#include <vector>

#include "app/config.hpp"
#include "app/option_readers.hpp"
#include "app/options_files.hpp"
#include "errors.hpp"

namespace csph {

namespace {

bool starts_with_any(const std::string &name, const std::vector<const char *> &prefixes)
{
  for (const char *p : prefixes)
    if (name.rfind(p, 0) == 0) return true;
  return false;
}

// Read by PETSc after the set-up (at the end of TSSolve or in PetscFinalize)
// or by the MPI / debugging machinery: not known to be unused at start-up.
bool read_later(const std::string &name)
{
  return starts_with_any(name, {"-log", "-options_", "-malloc", "-memory_view", "-objects_dump", "-get_total_flops", "-ts_view",
                                "-ts_adapt_view", "-ts_trajectory", "-vec_view", "-viewer_", "-draw_", "-info", "-history",
                                "-citations", "-saws", "-on_error", "-checkstack", "-fp_trap", "-no_signal_handler",
                                "-skip_petscrc", "-help", "-version", "-mpi_", "-start_in_debugger", "-debugger", "-stop_for_debugger"});
}

// Options of how a run is carried out and written, not of what it computes.
bool run_control(const std::string &name)
{
  return name == "-csph_output" || name == "-csph_checkpoint" || name == "-csph_checkpoint_keep" || name == "-csph_restart" ||
         name == "-csph_threads" || name == "-csph_progress_interval" || name == "-csph_traceback" || name == "-csph_unused_options" ||
         name == "-csph_memory_check" || name == "-csph_hdf5_errors" ||
         name == "-ts_max_time" || name == "-ts_max_steps" || name == "-csph_materials_file" ||
         starts_with_any(name, {"-csph_monitor", "-ts_monitor", "-help"}) || read_later(name);
}

// The (name, value) pairs of PetscOptionsGetAll's text; value "" for a flag.
std::vector<std::pair<std::string, std::string>> parse_options(const std::string &text)
{
  std::vector<std::pair<std::string, std::string>> out;
  for (const std::string &w : option_words(text)) {
    if (is_option_key(w)) out.emplace_back(w, "");
    else if (!out.empty() && out.back().second.empty()) out.back().second = w;
  }
  return out;
}

bool same_value(const std::string &a, const std::string &b)
{
  if (a == b) return true;
  char *ea = nullptr, *eb = nullptr;
  const double x = std::strtod(a.c_str(), &ea), y = std::strtod(b.c_str(), &eb);
  return !a.empty() && !b.empty() && *ea == '\0' && *eb == '\0' && x == y;
}

} // namespace

PetscErrorCode require_scene()
{
  PetscFunctionBeginUser;
  PetscBool given = PETSC_FALSE;
  for (const char *opt : {"-csph_scene", "-csph_restart", "-csph_bodies", "-csph_body0_shape", "-csph_body0_radius", "-csph_body0_lo"}) {
    PetscBool set = PETSC_FALSE;
    PetscCall(PetscOptionsHasName(NULL, NULL, opt, &set));
    given = PetscBool(given || set);
  }
  if (!given) throw UserError("no scene given: use -options_file options/SCENE.opts (scenes: " + join(known_scenes()) + "; -help lists the options)");
  PetscFunctionReturn(0);
}

PetscErrorCode check_unused_options(MPI_Comm comm, const std::string &mode)
{
  PetscFunctionBeginUser;
  std::vector<std::string> left;
  PetscCall(unread_options(NULL, &left));
  std::vector<std::string> unused;
  for (const std::string &n : left)
    if (!read_later("-" + n)) unused.push_back("-" + n);
  if (unused.empty()) PetscFunctionReturn(0);
  const std::string what = join(unused) + ": no one used " + (unused.size() > 1 ? "these options" : "this option") +
                           " (misspelt, or not for this scheme? -help lists the options";
  if (mode == "warn") PetscCall(PetscFPrintf(comm, PETSC_STDERR, "csph: warning: %s)\n", what.c_str()));
  else throw UserError(what + "; -csph_unused_options warn runs anyway)");
  PetscFunctionReturn(0);
}

PetscErrorCode restore_options(const std::string &checkpoint, const std::string &stored, std::vector<std::string> *warnings, int *restored)
{
  PetscFunctionBeginUser;
  *restored = 0;
  if (stored.empty()) PetscFunctionReturn(0); // a checkpoint without options (or unreadable: read_checkpoint says why)
  const std::vector<std::pair<std::string, std::string>> before = parse_options(stored);
  for (const auto &[name, value] : before) { // another scene's checkpoint: read_checkpoint refuses it
    char scene[PETSC_MAX_PATH_LEN] = "";
    PetscBool set = PETSC_FALSE;
    if (name == "-csph_scene") PetscCall(PetscOptionsGetString(NULL, NULL, "-csph_scene", scene, sizeof scene, &set));
    if (set && value != scene) PetscFunctionReturn(0);
  }
  for (const auto &[name, value] : before) {
    if (name == "-csph_restart" || name == "-options_file" || starts_with_any(name, {"-help"})) continue;
    char buf[PETSC_MAX_PATH_LEN] = "";
    PetscBool set = PETSC_FALSE;
    PetscCall(PetscOptionsGetString(NULL, NULL, name.c_str(), buf, sizeof buf, &set));
    if (!set) {
      PetscCall(PetscOptionsSetValue(NULL, name.c_str(), value.empty() ? NULL : value.c_str()));
      ++*restored;
    } else if (!run_control(name) && !same_value(buf, value)) {
      warnings->push_back(name + " " + buf + " differs from the " + name + " " + (value.empty() ? "(flag)" : value) + " of the run that wrote " +
                          checkpoint + ": the continuation is not that run");
    }
  }
  // A physics option given now that the checkpoint's run left at its default.
  char *all = NULL;
  PetscCall(PetscOptionsGetAll(NULL, &all));
  for (const auto &[name, value] : parse_options(all ? all : "")) {
    bool known = false;
    for (const auto &b : before) known |= b.first == name;
    if (!known && !run_control(name) && name != "-options_file" && (name.rfind("-csph_", 0) == 0 || name.rfind("-ts_", 0) == 0))
      warnings->push_back(name + " " + value + " was not set in the run that wrote " + checkpoint +
                          " (its default applied): the continuation is not that run");
  }
  PetscCall(PetscFree(all));
  PetscFunctionReturn(0);
}

} // namespace csph
