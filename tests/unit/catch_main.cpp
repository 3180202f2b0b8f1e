// Catch2 main for the unit tests. PETSc is initialised once so that tests of
// the TS glue and I/O can create PETSc objects; pure-maths tests ignore it.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <petscsys.h>
#include <string>

namespace {
// Each test case is its own process (catch_discover_tests), and Open MPI's
// singleton start-up in PetscInitialize spawns a daemon each time: without
// it the unit tests take 25 s instead of 40 s on the shared 2-core machine.
// The settings are those of tests/integration/csph_run.py:singleton_mpi_env
// (which says why each), with a session directory of this process's own
// (isolated singletons would share one); the environment overrides them,
// and other MPI implementations ignore them. Returns the directory made.
std::string without_singleton_daemon()
{
  const char *settings[][2] = {{"OMPI_MCA_ess_singleton_isolated", "1"}, {"OMPI_MCA_btl", "self"},
                               {"OMPI_MCA_pml", "ob1"}, {"OMPI_MCA_sharedfp", "^sm"},
                               {"HWLOC_COMPONENTS", "-gl"}};
  for (const auto &s : settings) setenv(s[0], s[1], 0);
  std::string dir = (std::filesystem::temp_directory_path() / "csph_unit_XXXXXX").string();
  if (!mkdtemp(dir.data())) return "";
  setenv("OMPI_MCA_orte_tmpdir_base", dir.c_str(), 0);
  return dir;
}
} // namespace

int main(int argc, char **argv)
{
  const std::string session = without_singleton_daemon();
  // Catch2 owns the command line; PETSc gets none of it (options come from
  // each test through PetscOptionsSetValue where needed).
  int petsc_argc = 1;
  PetscCall(PetscInitialize(&petsc_argc, &argv, nullptr, nullptr));
  const int result = Catch::Session().run(argc, argv);
  PetscCall(PetscFinalize());
  std::error_code ignored;
  if (!session.empty()) std::filesystem::remove_all(session, ignored);
  return result;
}
