static const char help[] =
  "csph: cylindrical (axisymmetric) smoothed particle hydrodynamics with material strength,\n"
  "after Petschek & Libersky, J. Comput. Phys. 109 (1993). Units: cm, g, microseconds;\n"
  "pressure in Mbar. A scene is a set of options, usually from a file:\n"
  "  csph -options_file options/noh-spherical-rz.opts [-csph_h 0.7] [-ts_type ssp] ...\n"
  "The time scheme is PETSc's (-ts_type euler|rk|ssp, -ts_rk_type, -ts_ssp_type); the step\n"
  "is set by the CFL control (-csph_cfl) and optionally by error control (-ts_adapt_type basic).\n"
  "Monitors: -ts_monitor, -csph_monitor_progress, -csph_monitor_conservation.\n"
  "Parallel: -csph_threads N (OpenMP) and/or mpiexec -n R csph ...; the answer is the same\n"
  "bit for bit on any number of threads and ranks, and a checkpoint restarts on any.\n\n";

#include <cerrno>
#include <cstdio>
#include <fstream>
#include <new>
#include <sstream>
#include <string>
#include <vector>

#include <sys/stat.h>
#include <unistd.h>

#include <omp.h>
#include <hdf5.h>
#include <petscts.h>

#include "app/config.hpp"
#include "app/errors.hpp"
#include "app/memory_estimate.hpp"
#include "integrate/integrator.hpp"
#include "io/checkpoint.hpp"
#include "io/io_error.hpp"
#include "kernel/ring_bessel.hpp"
#include "physics/sph_model.hpp"
#include "scene/scene.hpp"

namespace {

// The same existing file (by device and inode), or the same name.
bool same_file(const std::string &a, const std::string &b)
{
  struct stat sa, sb;
  if (stat(a.c_str(), &sa) == 0 && stat(b.c_str(), &sb) == 0) return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
  return a == b;
}

// The options files of the run (no output may overwrite one).
std::vector<std::string> options_files;

// Options files are read by PetscInitialize, which would fail with a
// multi-line trace: check them first, and those they include
// ("-options_file NAME" lines), with a one-line message.
bool options_file_readable(const std::string &path, const std::string &included_from, int depth)
{
  struct stat st;
  std::ifstream f(path);
  const bool directory = stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
  if (!f || directory) {
    std::fprintf(stderr, "csph: error: -options_file: cannot read '%s'%s%s%s\n", path.c_str(), directory ? " (a directory)" : "",
                 included_from.empty() ? "" : ", included from ", included_from.c_str());
    return false;
  }
  options_files.push_back(path);
  std::string line;
  while (depth < 8 && std::getline(f, line)) {
    std::istringstream words(line.substr(0, line.find_first_of("#!%")));
    std::string word, name;
    if (!(words >> word) || word != "-options_file") continue;
    if (!(words >> name)) {
      std::fprintf(stderr, "csph: error: -options_file: needs a file name (in '%s')\n", path.c_str());
      return false;
    }
    if (!options_file_readable(name, path, depth + 1)) return false;
  }
  return true;
}

bool options_files_readable(int argc, char **argv)
{
  for (int k = 1; k < argc; ++k) {
    if (std::string(argv[k]) == "-options_file") {
      if (k + 1 >= argc) {
        std::fprintf(stderr, "csph: error: -options_file: needs a file name\n");
        return false;
      }
      if (!options_file_readable(argv[k + 1], "", 0)) return false;
    }
  }
  return true;
}

// A -csph_ option that nothing read is misspelt (or meant for another
// version). Not checked: material options (a scene may define materials it
// does not use) and those of bodies beyond -csph_bodies.
PetscErrorCode check_unused_options(const csph::RunConfig &cfg)
{
  PetscFunctionBeginUser;
  PetscInt n = 0;
  char **names = NULL, **values = NULL;
  PetscCall(PetscOptionsLeftGet(NULL, &n, &names, &values));
  std::string unused;
  for (PetscInt i = 0; i < n && unused.empty(); ++i) {
    std::string name = names[i];
    if (!name.empty() && name[0] == '-') name.erase(0, 1);
    int body = -1;
    if (name.rfind("csph_", 0) != 0 || name.rfind("csph_material_", 0) == 0) continue;
    if (std::sscanf(name.c_str(), "csph_body%d_", &body) == 1 && body >= (int)cfg.bodies.size()) continue;
    unused = name;
  }
  PetscCall(PetscOptionsLeftRestore(NULL, &n, &names, &values));
  if (!unused.empty()) throw csph::UserError("-" + unused + ": unknown option (-help lists the options)");
  PetscFunctionReturn(0);
}

// The start-up estimate, for the out-of-memory message.
csph::MemoryEstimate memory_estimate;

std::string out_of_memory()
{
  std::string s = "out of memory while " + csph::activity();
  if (memory_estimate.peak > 0)
    s += " (estimated peak " + csph::format_bytes(memory_estimate.peak) + " per rank, " +
         csph::format_bytes(memory_estimate.available) + " available: " + memory_estimate.limit + ")";
  return s;
}

// An allocation failed, on this rank (the others may be waiting for it in a
// collective call): on one rank the message and exit status 5; on several
// the rank says it itself and aborts the job with status 5.
int report_out_of_memory()
{
  PetscMPIInt size = 1, rank = 0;
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  if (size == 1) {
    PetscFPrintf(PETSC_COMM_WORLD, PETSC_STDERR, "csph: error: %s\n", out_of_memory().c_str());
    return 5;
  }
  std::fprintf(stderr, "csph: error: %s on rank %d\n", out_of_memory().c_str(), (int)rank);
  std::fflush(stderr);
  MPI_Abort(PETSC_COMM_WORLD, 5);
  return 5;
}

PetscErrorCode run_csph(MPI_Comm comm)
{
  PetscFunctionBeginUser;
  csph::RunConfig cfg;
  PetscCall(csph::read_config(comm, &cfg));
  PetscCall(csph::validate_ts_options());
  if (cfg.threads > 0) omp_set_num_threads(cfg.threads);
  if (!cfg.physics.exact_bessel && csph::is_cylindrical(cfg.physics.geometry)) (void)csph::kernel::ring_table();

  // The initial state: the scene's lattice, or a checkpoint's state.
  csph::InitialParticles init;
  csph::Checkpoint ck;
  const bool restart = !cfg.out.restart.empty();
  csph::set_activity(restart ? "reading the checkpoint" : "creating the particles");
  if (restart) {
    // Every rank reads the whole checkpoint and keeps its share (setup):
    // any number of ranks restarts from a checkpoint written on any number.
    PetscCall(csph::read_checkpoint(PETSC_COMM_SELF, cfg.out.restart, cfg.layout.signature(), cfg.scene, &ck));
    init.constants = ck.constants;
    init.state = ck.state;
  } else {
    init = csph::make_particles(cfg.bodies, cfg.layout, cfg.physics.h, cfg.material_names(), cfg.physics);
  }
  // Known before it is needed: refused here, before the model and the TS allocate.
  PetscCall(csph::estimate_memory(comm, (long)init.constants.mass.size(), cfg.layout.nfields, omp_get_max_threads(),
                                  &memory_estimate));
  PetscCall(csph::check_memory(memory_estimate));
  csph::set_activity("setting up the model and the time integrator");
  csph::SphModel model(cfg.physics, cfg.layout, cfg.materials, init.constants);
  if (restart && ck.cell_axes[0] >= 0) model.set_cell_axes(ck.cell_axes); // the order of the sums continues

  PetscBool help = PETSC_FALSE;
  PetscCall(PetscOptionsHasHelp(NULL, &help));
  csph::Integrator integrator(cfg, model);
  PetscCall(integrator.setup(comm, init.state, restart ? ck.time : 0.0, restart ? ck.step : 0, restart ? ck.dt : 0.0));
  const PetscInt restart_step = restart ? ck.step : 0;
  init = csph::InitialParticles(); // each rank keeps only its share from here on
  ck = csph::Checkpoint();
  if (help) PetscFunctionReturn(0);
  PetscCall(check_unused_options(cfg));
  for (const std::string &f : options_files) {
    if (same_file(f, cfg.out.output)) throw csph::UserError("-csph_output: would overwrite the options file '" + f + "'");
    if (!cfg.out.checkpoint.empty() && same_file(f, cfg.out.checkpoint))
      throw csph::UserError("-csph_checkpoint: would overwrite the options file '" + f + "'");
  }
  if (!cfg.out.checkpoint.empty()) {
    const std::string tmp = cfg.out.checkpoint + ".tmp";
    std::ofstream probe(tmp);
    if (!probe) throw csph::UserError("-csph_checkpoint: cannot write '" + tmp + "'");
    probe.close();
    std::remove(tmp.c_str());
    PetscCall(csph::warn_if_checkpoint_will_not_fit(comm, cfg.out.checkpoint, integrator.total_particles(), cfg.layout.nfields));
  }

  {
    // Fail early, before any computing, if the output cannot be written.
    std::ofstream probe(cfg.out.output, std::ios::app);
    if (!probe) throw csph::UserError("-csph_output: cannot write '" + cfg.out.output + "'");
    probe.close();
    if (restart && std::ifstream(cfg.out.output).peek() == std::ifstream::traits_type::eof())
      std::remove(cfg.out.output.c_str()); // created empty by the probe: let reopen() create it properly
  }
  std::string names;
  for (const auto &m : cfg.materials) names += (names.empty() ? "" : ",") + m.name;
  const csph::OutputAttributes attrs{cfg.scene, cfg.options_text, names};
  errno = 0;
  csph::IoStatus opened;
  opened.note((restart ? integrator.writer().reopen(comm, cfg.out.output, model, attrs, restart_step)
                       : integrator.writer().create(comm, cfg.out.output, model, attrs)) == 0);
  PetscCall(csph::agree_failure(comm, &opened));
  if (opened.failed) {
    const std::string reason = csph::io_reason(opened.err, cfg.out.output);
    PetscMPIInt rank;
    PetscCallMPI(MPI_Comm_rank(comm, &rank));
    if (!restart && rank == 0) std::remove(cfg.out.output.c_str()); // this run's, half-created
    throw csph::IoError(std::string(restart ? "reopening" : "creating") + " the output '" + cfg.out.output + "': " + reason +
                        (restart ? "; it holds the snapshots written before" : "; removed"));
  }

  PetscMPIInt ranks;
  PetscCallMPI(MPI_Comm_size(comm, &ranks));
  PetscCall(PetscPrintf(comm,
                        "csph: scene %s, geometry %s, %d particles, %d fields per particle (%s), h = %g, %d rank%s x %d "
                        "thread%s\n",
                        cfg.scene.c_str(), csph::geometry_name(cfg.physics.geometry), integrator.total_particles(), cfg.layout.nfields,
                        cfg.layout.signature().c_str(), cfg.physics.h, (int)ranks, ranks > 1 ? "s" : "",
                        omp_get_max_threads(), omp_get_max_threads() > 1 ? "s" : ""));
  if (csph::is_cylindrical(cfg.physics.geometry)) {
    if (cfg.physics.exact_bessel)
      PetscCall(PetscPrintf(comm, "csph: ring kernel Bessel factors: exact (Boost.Math, -csph_bessel exact)\n"));
    else
      PetscCall(PetscPrintf(comm, "csph: ring kernel Bessel factors: table, max relative error %.2g against the exact ones\n",
                            csph::kernel::ring_table().measured_max_relative_error()));
  }
  PetscCall(PetscPrintf(comm, "csph: memory: about %s per rank estimated (%.0f bytes per particle on one rank), %s available (%s)\n",
                        csph::format_bytes(memory_estimate.peak).c_str(), memory_estimate.per_particle,
                        csph::format_bytes(memory_estimate.available).c_str(), memory_estimate.limit.c_str()));
  csph::set_activity("time stepping");
  const double t0 = MPI_Wtime();
  PetscCall(integrator.run());
  const double wall = MPI_Wtime() - t0;
  PetscInt steps;
  PetscReal t;
  PetscCall(TSGetStepNumber(integrator.ts(), &steps));
  PetscCall(TSGetTime(integrator.ts(), &t));
  PetscCall(PetscPrintf(comm, "csph: done: t = %g after %d steps, %ld rhs evaluations, %.2f s wall, %.3g particle-steps/s; output %s\n",
                        (double)t, (int)steps, integrator.rhs_evaluations(), wall,
                        wall > 0 ? double(integrator.total_particles()) * steps / wall : 0.0, cfg.out.output.c_str()));
  if (ranks > 1) {
    std::string held;
    PetscCall(integrator.distribution().summary(&held));
    PetscCall(PetscPrintf(comm, "csph: %s; %ld migrations between the ranks\n", held.c_str(),
                          integrator.distribution().migrations()));
  }
  PetscFunctionReturn(0);
}

} // namespace

int main(int argc, char **argv)
{
  if (!options_files_readable(argc, argv)) return 2;
  csph::prefer_romio();
  PetscErrorCode ierr = PetscInitialize(&argc, &argv, NULL, help);
  if (ierr) return 1;
  PetscBool traceback = PETSC_FALSE, hdf5_errors = PETSC_FALSE;
  PetscOptionsGetBool(NULL, NULL, "-csph_traceback", &traceback, NULL);
  PetscOptionsGetBool(NULL, NULL, "-csph_hdf5_errors", &hdf5_errors, NULL);
  if (!traceback) PetscPushErrorHandler(PetscReturnErrorHandler, NULL);
  if (!traceback && !hdf5_errors)
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL); // HDF5's own error stacks: our message says it in one line
  int status = 0;
  try {
    ierr = run_csph(PETSC_COMM_WORLD);
    if (ierr == PETSC_ERR_MEM) {
      status = report_out_of_memory();
    } else if (ierr) {
      const char *text = nullptr;
      char *specific = nullptr;
      PetscErrorMessage(ierr, &text, &specific);
      PetscFPrintf(PETSC_COMM_WORLD, PETSC_STDERR, "csph: error: %s%s%s\n", specific && *specific ? specific : "",
                   specific && *specific ? " " : "", text ? text : "");
      status = 1;
    }
  } catch (const csph::UserError &e) {
    PetscFPrintf(PETSC_COMM_WORLD, PETSC_STDERR, "csph: error: %s\n", e.what());
    status = 2;
  } catch (const csph::RunStopped &e) {
    PetscFPrintf(PETSC_COMM_WORLD, PETSC_STDERR, "csph: stopped: %s (last good state written)\n", e.what());
    status = 3;
  } catch (const csph::IoError &e) {
    PetscFPrintf(PETSC_COMM_WORLD, PETSC_STDERR, "csph: error: %s\n", e.what());
    status = 4;
  } catch (const csph::MemoryError &e) {
    PetscFPrintf(PETSC_COMM_WORLD, PETSC_STDERR, "csph: error: %s\n", e.what());
    status = 5;
  } catch (const std::bad_alloc &) {
    status = report_out_of_memory();
  } catch (const std::exception &e) {
    PetscFPrintf(PETSC_COMM_WORLD, PETSC_STDERR, "csph: error: %s\n", e.what());
    status = 1;
  }
  if (status != 0 && csph::hdf5_file_left_open()) { // see hdf5_file_left_open: the message is out, the files written are whole
    std::fflush(stdout);
    std::fflush(stderr);
    _exit(status);
  }
  PetscFinalize();
  return status;
}
