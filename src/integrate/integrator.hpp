// Time-integration glue: the packed state Vec, the explicit TS with the SPH
// right-hand side, the CFL step control, the bad-state detectors and the
// monitors. It calls the model through SphModel::rhs and knows nothing of
// the equations.
//
// Step control (the default, -ts_adapt_type none): before every step the
// right-hand side is evaluated at the current state (the first stage of
// every explicit scheme then reuses it, so this costs nothing) and
//   dt = min(-csph_cfl * courant limit, -csph_cfl_force * force limit,
//            -csph_cfl_axis * axis limit, -csph_dt_max),
// shortened to land exactly on the next snapshot, checkpoint and final time.
// With -ts_adapt_type basic (embedded RK pairs) the error-based proposal is
// used but never above the CFL limit. PETSc's -ts_adapt_type cfl is broken
// in PETSc 3.18 (see docs) and refused.
//
// On R MPI ranks (integrate/distribution.hpp, README "Threads, MPI ranks,
// clusters"): the Vec holds each rank's particles -- those of its spatial
// share -- and the Distribution evaluates the right-hand side with halo
// exchange and returns the rates to the owners. Everything the glue decides
// from the state (step limits, detectors, the axis fold, radial return) is
// decided per particle or combined exactly (MPI_MINLOC), so every rank
// decides the same and the answer is bitwise the one-rank answer. When the
// particles have drifted out of their shares (or the ranks' sweeps take
// unequal times) TSSolve is left between two steps, the particles migrate,
// and the Vec and the TS are made anew at the same time, step and dt.
#pragma once
#include <string>
#include <vector>

#include <petscts.h>

#include "app/config.hpp"
#include "app/partition.hpp"
#include "integrate/distribution.hpp"
#include "integrate/progress.hpp"
#include "io/snapshot_writer.hpp"
#include "physics/diagnostics.hpp"
#include "physics/sph_model.hpp"

namespace csph {

// PETSc log events for the model's phases (-log_view lists them).
class PetscEventProfiler : public Profiler {
public:
  PetscEventProfiler();
  void begin(Phase p) override { PetscLogEventBegin(events_[int(p)], 0, 0, 0, 0); }
  void end(Phase p) override { PetscLogEventEnd(events_[int(p)], 0, 0, 0, 0); }

private:
  PetscLogEvent events_[int(Phase::count)];
};

class Integrator {
public:
  Integrator(const RunConfig &cfg, SphModel &model) : cfg_(cfg), model_(model) {}
  ~Integrator();

  // Creates the Vec and the TS from the initial state (or a checkpoint's):
  // every rank passes the whole state and the model's constants are the
  // whole state's; each rank keeps its share. dt0 > 0: the first step (a
  // restart continues with the step it had).
  PetscErrorCode setup(MPI_Comm comm, const std::vector<double> &state, double t0, PetscInt step0, double dt0 = 0.0);
  // Runs to the final time. Throws RunStopped when a detector stopped the run
  // (after writing the last good state), Interrupted after SIGTERM / SIGINT
  // (after writing the output and the checkpoint of the last step).
  PetscErrorCode run();

  TS ts() const { return ts_; }
  Vec state() const { return U_; }
  SnapshotWriter &writer() { return writer_; }
  const Distribution &distribution() const { return dist_; }
  int total_particles() const { return dist_.total(); }
  // The conserved totals of Vec U, summed in state order (collective).
  PetscErrorCode totals(Vec U, Totals *out);

private:
  static PetscErrorCode rhs_function(TS ts, PetscReal t, Vec U, Vec F, void *ctx);
  static PetscErrorCode pre_step(TS ts);
  static PetscErrorCode post_step(TS ts);
  // Snapshots every -csph_snapshot_dt, checkpoints every -csph_checkpoint_dt.
  static PetscErrorCode output_monitor(TS ts, PetscInt step, PetscReal t, Vec U, void *ctx);
  // The Vec of the owned particles' state and the TS over it.
  PetscErrorCode create_ts(const std::vector<double> &owned_state, double t, PetscInt step, double dt);
  PetscErrorCode write_checkpoint_now(const double *u, PetscInt step, double t);

  // f = rhs(u) on this rank's particles, reusing the last evaluation when the
  // state is bitwise the same on every rank.
  PetscErrorCode evaluate(const double *u, double *f);
  // u: this rank's particles, evaluated (derived fields current).
  PetscErrorCode write_snapshot(const double *u, PetscInt step, double t, const std::string &note = "");
  PetscErrorCode stop(const std::string &why, PetscInt step, double t);
  double next_event_time(double t) const;

  const RunConfig &cfg_;
  SphModel &model_;
  MPI_Comm comm_ = MPI_COMM_NULL;
  TS ts_ = nullptr;
  Vec U_ = nullptr;
  SnapshotWriter writer_;
  Distribution dist_;
  std::size_t nlocal_ = 0; // doubles of this rank's slice of the state
  // One cached evaluation: the state, the rates and the step limits.
  std::vector<double> cache_u_, cache_f_, scratch_f_;
  bool cache_valid_ = false;
  RankedMin cache_limits_[3];
  // The state at the start of the current step: the last good state.
  std::vector<double> good_u_;
  std::vector<double> ratio_; // scratch of the density limit
  double good_t_ = 0.0;
  PetscInt good_step_ = 0;
  double next_snapshot_ = 0.0, next_checkpoint_ = 0.0, t_final_ = 0.0;
  PetscInt last_checkpoint_step_ = -1;
  bool adaptive_ = false;
  bool migrate_pending_ = false;
  std::string stop_reason_;
  int interrupted_ = 0; // the signal that ends the run after this step
  long rhs_evaluations_ = 0;
  Progress progress_;
  PetscInt monitor_every_ = 1; // -ts_monitor_frequency, for csph's monitors too

  bool have_first_totals_ = false;
  Totals first_totals_;

public:
  // The stable step computed before the last step (for -csph_monitor_step).
  struct StepRecord {
    PetscInt step = -1;
    double t = 0.0, stable = 0.0;
    const char *binding = "";
    int particle_id = -1;
    const char *bound = ""; // what set the step: a limit above, -csph_dt_max, an output time, ...
  };
  const StepRecord &last_step_record() const { return record_; }
  // A monitor called again for a step it has shown (TSSolve resumed after a
  // migration) shows nothing: true the first time for (monitor, step).
  bool first_call(int monitor, PetscInt step)
  {
    if (monitored_[monitor] == step) return false;
    monitored_[monitor] = step;
    return true;
  }
  // first_call, and a step to show under -ts_monitor_frequency.
  bool monitor_due(int monitor, PetscInt step) { return first_call(monitor, step) && (monitor_every_ <= 1 || step % monitor_every_ == 0); }
  const Progress &progress() const { return progress_; }
  // The progress line of the step just taken (viewer NULL: stdout).
  PetscErrorCode print_progress(PetscViewer viewer, PetscInt step, double t);

private:
  StepRecord record_;
  PetscInt monitored_[4] = {-1, -1, -1, -1}; // progress, step, conservation, the output monitor's line
  PetscEventProfiler profiler_;
  PetscLogEvent rhs_event_ = 0, output_event_ = 0;

public:
  long rhs_evaluations() const { return rhs_evaluations_; }
  // The totals at the first call (the reference of the conservation monitor).
  const Totals &first_totals(const Totals &now)
  {
    if (!have_first_totals_) {
      first_totals_ = now;
      have_first_totals_ = true;
    }
    return first_totals_;
  }
};

} // namespace csph
