static const char help[] =
  "csph: cylindrical (axisymmetric) smoothed particle hydrodynamics with material strength,\n"
  "after Petschek & Libersky, J. Comput. Phys. 109 (1993). Units: cm, g, microseconds;\n"
  "pressure in Mbar. A scene is a set of options, usually from a file:\n"
  "  csph -options_file options/noh-spherical-rz.opts [-csph_h 0.7] [-ts_type ssp] ...\n"
  "The time scheme is PETSc's (-ts_type euler|rk|ssp, -ts_rk_type, -ts_ssp_type); the step\n"
  "is set by the CFL control (-csph_cfl) and optionally by error control (-ts_adapt_type basic).\n"
  "Feedback: a progress line every -csph_progress_interval s (default 10); monitors -ts_monitor,\n"
  "-csph_monitor_progress, -csph_monitor_step, -csph_monitor_conservation (every -ts_monitor_frequency steps).\n"
  "Exit status: 0 done, 2 bad input, 3 stopped by a detector, 128 + signal after SIGTERM/SIGINT\n"
  "(143, 130; the checkpoint of the last step written), 1 other errors.\n"
  "Parallel: -csph_threads N (OpenMP) and/or mpiexec -n R csph ...; the answer is the same\n"
  "bit for bit on any number of threads and ranks, and a checkpoint restarts on any.\n\n";

#include <cerrno>
#include <cstdio>
#include <cstring>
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
#include "app/files.hpp"
#include "app/options_files.hpp"
#include "app/run_options.hpp"
#include "errors.hpp"
#include "integrate/interrupt.hpp"
#include "app/version.hpp"
#include "app/memory_estimate.hpp"
#include "integrate/integrator.hpp"
#include "io/checkpoint.hpp"
#include "io/io_error.hpp"
#include "kernel/compact_ring.hpp"
#include "kernel/ring_bessel.hpp"
#include "physics/sph_model.hpp"
#include "scene/scene.hpp"

namespace {

// The options files of the run (no output may overwrite one).
std::vector<std::string> options_files;

// -help: every csph option with its default (read_config lists them), then
// the PETSc TS options csph takes. PETSc's own TS listing is not shown: it
// comes with ~400 lines of SNES/KSP/PC options, which do not apply to the
// explicit schemes, and an uninitialised default (-ts_time_span).
PetscErrorCode help_only(MPI_Comm comm)
{
  PetscFunctionBeginUser;
  PetscOptionsBegin(comm, NULL, "csph time scheme: the PETSc TS options csph takes (explicit schemes only; the SNES, KSP and PC options do not apply)", "TS");
  char buf[64];
  PetscReal x;
  PetscInt k;
  PetscBool flag;
  PetscCall(PetscOptionsString("-ts_type", "Scheme: euler, rk or ssp", "TSSetType", "rk", buf, sizeof buf, NULL));
  PetscCall(PetscOptionsString("-ts_rk_type", "RK scheme: 1fe 2a 2b 3 3bs 4 5f 5dp 5bs 6vr 7vr 8vr", "TSRKSetType", "2a", buf, sizeof buf, NULL));
  PetscCall(PetscOptionsString("-ts_ssp_type", "SSP scheme: rks2 rks3 rk104", "TSSSPSetType", "rks2", buf, sizeof buf, NULL));
  PetscCall(PetscOptionsString("-ts_adapt_type", "Step control: none (the CFL step) or basic (error control under the CFL limit)", "TSAdaptSetType", "none", buf, sizeof buf, NULL));
  PetscCall(PetscOptionsReal("-ts_rtol", "Relative tolerance of the error control", "TSSetTolerances", 1e-4, &x, NULL));
  PetscCall(PetscOptionsReal("-ts_atol", "Absolute tolerance of the error control", "TSSetTolerances", 1e-4, &x, NULL));
  PetscCall(PetscOptionsReal("-ts_max_time", "Final time (us)", "TSSetMaxTime", 1.0, &x, NULL));
  PetscCall(PetscOptionsReal("-ts_dt", "First step / the fixed step with -csph_cfl 0 (us)", "TSSetTimeStep", 1e-3, &x, NULL));
  PetscCall(PetscOptionsInt("-ts_max_steps", "Largest number of steps", "TSSetMaxSteps", PETSC_MAX_INT - 1, &k, NULL));
  PetscCall(PetscOptionsName("-ts_monitor", "PETSc's line per step (step, dt, t)", "TSMonitorSet", &flag));
  PetscCall(PetscOptionsInt("-ts_monitor_frequency", "Steps between monitor lines (also for the -csph_monitor_* monitors)", "TSMonitorSet", 1, &k, NULL));
  PetscOptionsEnd();
  PetscFunctionReturn(0);
}

// A restart takes the options of the run that wrote the checkpoint.
PetscErrorCode restore_run_options(std::vector<std::string> *warnings, int *restored)
{
  PetscFunctionBeginUser;
  char path[PETSC_MAX_PATH_LEN] = "";
  PetscBool set = PETSC_FALSE;
  PetscCall(PetscOptionsGetString(NULL, NULL, "-csph_restart", path, sizeof path, &set));
  if (set && *path) PetscCall(csph::restore_options(path, csph::read_checkpoint_options(path), warnings, restored));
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

// Before any computing: the outputs must be writable and must not overwrite an options file.
PetscErrorCode check_outputs_writable(MPI_Comm comm, const csph::RunConfig &cfg, csph::Integrator &integrator, bool restart)
{
  PetscFunctionBeginUser;
  for (const std::string &f : options_files) {
    if (csph::same_file(f, cfg.out.output)) throw csph::UserError("-csph_output: would overwrite the options file '" + f + "'");
    if (!cfg.out.checkpoint.empty() && csph::same_file(f, cfg.out.checkpoint))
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
  PetscFunctionReturn(0);
}

// The output file: created, or reopened to continue a restarted run's; a failure is an I/O failure.
PetscErrorCode open_output(MPI_Comm comm, const csph::RunConfig &cfg, const csph::SphModel &model,
                           csph::Integrator &integrator, bool restart, PetscInt restart_step)
{
  PetscFunctionBeginUser;
  std::string names;
  for (const auto &m : cfg.materials) names += (names.empty() ? "" : ",") + m.name;
  const csph::OutputAttributes attrs{cfg.scene, cfg.options_text, names, cfg.material_parameters(), csph::csph_version()};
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

  PetscFunctionReturn(0);
}

// The run's header lines.
PetscErrorCode print_header(MPI_Comm comm, const csph::RunConfig &cfg, csph::Integrator &integrator)
{
  PetscFunctionBeginUser;
  PetscMPIInt ranks;
  PetscCallMPI(MPI_Comm_size(comm, &ranks));
  PetscCall(PetscPrintf(comm,
                        "csph: scene %s, geometry %s, %d particles, %d fields per particle (%s), h = %g, %d rank%s x %d "
                        "thread%s\n",
                        cfg.scene.c_str(), csph::geometry_name(cfg.physics.geometry), integrator.total_particles(), cfg.layout.nfields,
                        cfg.layout.signature().c_str(), cfg.physics.h, (int)ranks, ranks > 1 ? "s" : "",
                        omp_get_max_threads(), omp_get_max_threads() > 1 ? "s" : ""));
  if (cfg.physics.compact_kernel && csph::is_cylindrical(cfg.physics.geometry))
    PetscCall(PetscPrintf(comm, "csph: kernel wendland-c4, support %g h; ring table (%.1f MB), max relative error %.2g against quadrature\n",
                          cfg.physics.cutoff, csph::kernel::compact_ring_table().bytes() / 1e6,
                          csph::kernel::compact_ring_table().measured_max_relative_error()));
  else if (cfg.physics.compact_kernel)
    PetscCall(PetscPrintf(comm, "csph: kernel wendland-c4, support %g h\n", cfg.physics.cutoff));
  else if (csph::is_cylindrical(cfg.physics.geometry)) {
    if (cfg.physics.exact_bessel)
      PetscCall(PetscPrintf(comm, "csph: ring kernel Bessel factors: exact (Boost.Math, -csph_bessel exact)\n"));
    else
      PetscCall(PetscPrintf(comm, "csph: ring kernel Bessel factors: table, max relative error %.2g against the exact ones\n",
                            csph::kernel::ring_table().measured_max_relative_error()));
  }
  PetscCall(PetscPrintf(comm, "csph: memory: about %s per rank estimated (%.0f bytes per particle on one rank), %s available (%s)\n",
                        csph::format_bytes(memory_estimate.peak).c_str(), memory_estimate.per_particle,
                        csph::format_bytes(memory_estimate.available).c_str(), memory_estimate.limit.c_str()));
  PetscFunctionReturn(0);
}

PetscErrorCode run_csph(MPI_Comm comm)
{
  PetscFunctionBeginUser;
  PetscBool help = PETSC_FALSE;
  PetscCall(PetscOptionsHasHelp(NULL, &help));
  if (!help) PetscCall(csph::require_scene());
  std::vector<std::string> restart_warnings;
  int restored = 0;
  if (!help) PetscCall(restore_run_options(&restart_warnings, &restored));
  csph::RunConfig cfg;
  PetscCall(csph::read_config(comm, &cfg));
  if (help) PetscFunctionReturn(help_only(comm));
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
    for (const std::string &w : restart_warnings) PetscCall(PetscFPrintf(comm, PETSC_STDERR, "csph: warning: %s\n", w.c_str()));
  } else {
    init = csph::make_particles(cfg.bodies, cfg.layout, cfg.physics.h, cfg.material_names(), cfg.physics);
  }
  // Known before it is needed: refused here, before the model and the TS allocate.
  {
    const csph::PhysicsOptions &ph = cfg.physics;
    const int d = csph::dimension(ph.geometry);
    double optional = 0.0; // doubles per particle of the arrays only the options beyond the paper allocate
    if (ph.av_switches()) optional += d * d + 1 + 1;  // velocity gradient (+ hoop rate), Balsara factor
    if (ph.av_switches()) optional += 3.5 * csph::SphModel::kKeptPairsPerParticle + 1; // the partners and kernels kept for the force sweep
    if (ph.artificial_stress > 0) optional += 4;      // R_rr, R_zz, R_rz, R_tt
    if (ph.damage) optional += 3;                     // D, its rate, 1 - D
    if (ph.adaptive_h) optional += 10;                // h, 1/h, 1/h^2, norm, cutoff, zeta, Omega, P/(Omega rho^2), Newton step, hr
    if (ph.av_alpha_evolved()) optional += 1;         // alpha_i in cell order
    const double table = ph.compact_kernel ? 3.6e6 : 0.0; // the compact ring kernel's table
    PetscCall(csph::estimate_memory(comm, (long)init.constants.mass.size(), cfg.layout.nfields, omp_get_max_threads(),
                                    &memory_estimate, optional, table));
  }
  PetscCall(csph::check_memory(memory_estimate));
  csph::set_activity("setting up the model and the time integrator");
  csph::SphModel model(cfg.physics, cfg.layout, cfg.materials, init.constants);
  if (restart && ck.cell_axes[0] >= 0) model.set_cell_axes(ck.cell_axes); // the order of the sums continues

  csph::Integrator integrator(cfg, model);
  PetscCall(integrator.setup(comm, init.state, restart ? ck.time : 0.0, restart ? ck.step : 0, restart ? ck.dt : 0.0));
  const PetscInt restart_step = restart ? ck.step : 0;
  const double restart_time = restart ? ck.time : 0.0;
  init = csph::InitialParticles(); // each rank keeps only its share from here on
  ck = csph::Checkpoint();
  PetscCall(csph::check_unused_options(comm, cfg.out.unused_options));
  PetscCall(check_outputs_writable(comm, cfg, integrator, restart));
  PetscCall(open_output(comm, cfg, model, integrator, restart, restart_step));
  PetscCall(print_header(comm, cfg, integrator));
  csph::set_activity("time stepping");
  if (restart)
    PetscCall(PetscPrintf(comm, "csph: restart from %s at t = %g, step %d (%d options from the checkpoint)\n", cfg.out.restart.c_str(),
                          restart_time, (int)restart_step, restored));
  csph::interrupt::install();
  PetscCall(integrator.run());
  PetscInt steps;
  PetscReal t;
  PetscCall(TSGetStepNumber(integrator.ts(), &steps));
  PetscCall(TSGetTime(integrator.ts(), &t));
  PetscCall(integrator.writer().write_run_summary(integrator.progress().elapsed(), steps, t));
  // The wall time and the rate of this process (after a restart: since the restart).
  std::string since;
  if (restart) since = " (restarted at step " + std::to_string(restart_step) + ": " + std::to_string(steps - restart_step) + " steps in this run)";
  PetscCall(PetscPrintf(comm, "csph: done: t = %g after %d steps, %ld rhs evaluations, %.2f s wall, %.3g particle-steps/s; output %s%s\n",
                        (double)t, (int)steps, integrator.rhs_evaluations(), integrator.progress().elapsed(),
                        integrator.progress().mean_rate(), cfg.out.output.c_str(), since.c_str()));
  PetscMPIInt ranks;
  PetscCallMPI(MPI_Comm_size(comm, &ranks));
  if (ranks > 1) {
    std::string held;
    PetscCall(integrator.distribution().summary(&held));
    PetscCall(PetscPrintf(comm, "csph: %s; %ld migrations between the ranks\n", held.c_str(),
                          integrator.distribution().migrations()));
  }
  PetscFunctionReturn(0);
}

// PETSc's own allocations: an error that starts in its allocator is out of
// memory, whatever code it carries (PETSc 3.18's PetscMallocAlign returns
// errno's ERANGE, 34, not PETSC_ERR_MEM, when posix_memalign fails).
bool petsc_allocation_failed = false;
PetscErrorCode return_error_handler(MPI_Comm comm, int line, const char *fun, const char *file, PetscErrorCode n,
                                    PetscErrorType p, const char *mess, void *ctx)
{
  if (p == PETSC_ERROR_INITIAL && (n == PETSC_ERR_MEM || (fun && (std::strncmp(fun, "PetscMalloc", 11) == 0 ||
                                                                  std::strncmp(fun, "PetscTrMalloc", 13) == 0 ||
                                                                  std::strncmp(fun, "PetscRealloc", 12) == 0))))
    petsc_allocation_failed = true;
  return PetscReturnErrorHandler(comm, line, fun, file, n, p, mess, ctx);
}

} // namespace

int main(int argc, char **argv)
{
  if (!csph::check_options_files(argc, argv, &options_files)) return 2;
  csph::prefer_romio();
  PetscErrorCode ierr = PetscInitialize(&argc, &argv, NULL, help);
  if (ierr) return 1;
  PetscBool traceback = PETSC_FALSE, hdf5_errors = PETSC_FALSE;
  PetscOptionsGetBool(NULL, NULL, "-csph_traceback", &traceback, NULL);
  PetscOptionsGetBool(NULL, NULL, "-csph_hdf5_errors", &hdf5_errors, NULL);
  if (!traceback) PetscPushErrorHandler(return_error_handler, NULL);
  if (!traceback && !hdf5_errors)
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL); // HDF5's own error stacks: our message says it in one line
  int status = 0;
  try {
    ierr = run_csph(PETSC_COMM_WORLD);
    if (ierr == PETSC_ERR_MEM || petsc_allocation_failed) {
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
  } catch (const csph::Interrupted &e) {
    PetscFPrintf(PETSC_COMM_WORLD, PETSC_STDERR, "csph: interrupted: %s\n", e.what());
    status = 128 + e.signal;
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
