#include "integrate/integrator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

#include <petscsf.h>

#include "errors.hpp"
#include "integrate/interrupt.hpp"
#include "io/checkpoint.hpp"
#include "physics/diagnostics.hpp"

namespace csph {

namespace {

Integrator *integrator_of(TS ts)
{
  void *ctx = nullptr;
  TSGetApplicationContext(ts, &ctx);
  return static_cast<Integrator *>(ctx);
}

// The first multiple k * every beyond t (a time within rounding of a
// multiple counts as reached).
double next_multiple(double t, double every)
{
  return (std::floor(t / every * (1 + 1e-12) + 1e-12) + 1.0) * every;
}

// -csph_monitor_progress: the progress line at every step (every
// -ts_monitor_frequency steps).
PetscErrorCode progress_monitor(TS ts, PetscInt step, PetscReal t, Vec, PetscViewerAndFormat *vf)
{
  PetscFunctionBeginUser;
  Integrator *I = integrator_of(ts);
  if (!I->monitor_due(0, step)) PetscFunctionReturn(0);
  PetscCall(I->print_progress(vf->viewer, step, t));
  PetscFunctionReturn(0);
}

// -csph_monitor_conservation: total mass, axial momentum, kinetic + internal
// energy and their change since the first call.
PetscErrorCode conservation_monitor(TS ts, PetscInt step, PetscReal t, Vec U, PetscViewerAndFormat *vf)
{
  PetscFunctionBeginUser;
  Integrator *I = integrator_of(ts);
  if (!I->monitor_due(2, step)) PetscFunctionReturn(0);
  Totals T;
  PetscCall(I->totals(U, &T)); // the sums in one order on any number of ranks
  const Totals &T0 = I->first_totals(T);
  const double E0 = T0.energy();
  // Axial momentum relative to the momentum scale sqrt(2 M K) of the run.
  const double p_scale = std::sqrt(2.0 * T0.mass * std::max(T0.kinetic, 1e-300));
  PetscCall(PetscViewerASCIIPrintf(vf->viewer,
                                   "step %6d t %-12.6g mass %.12e (rel %+.2e)  p_axial %+.6e (rel %+.2e)  E %.12e = K %.6e + U %.6e (rel %+.2e)\n",
                                   (int)step, (double)t, T.mass, (T.mass - T0.mass) / T0.mass, T.axial_momentum,
                                   (T.axial_momentum - T0.axial_momentum) / p_scale, T.energy(), T.kinetic, T.internal,
                                   E0 != 0 ? (T.energy() - E0) / std::abs(E0) : 0.0));
  PetscFunctionReturn(0);
}

// -csph_monitor_step: the step just taken against the stable step computed
// for it, and which limit bound it.
PetscErrorCode step_monitor(TS ts, PetscInt step, PetscReal t, Vec, PetscViewerAndFormat *vf)
{
  PetscFunctionBeginUser;
  Integrator *I = integrator_of(ts);
  if (!I->monitor_due(1, step)) PetscFunctionReturn(0);
  const Integrator::StepRecord &rec = I->last_step_record();
  if (step > 0 && rec.step == step - 1)
    PetscCall(PetscViewerASCIIPrintf(vf->viewer, "step %6d t %-14.8g dt %-12.6e cfl_limit %-12.6e %s (%s, particle id %d)\n",
                                     (int)step, (double)t, (double)(t - rec.t), rec.stable,
                                     t - rec.t <= rec.stable * (1 + 1e-12) ? "ok" : "EXCEEDS", rec.binding, rec.particle_id));
  PetscFunctionReturn(0);
}

} // namespace

PetscEventProfiler::PetscEventProfiler()
{
  PetscClassId id;
  PetscClassIdRegister("csph", &id);
  PetscLogEventRegister("NeighbourSearch", id, &events_[int(Phase::neighbour_search)]);
  PetscLogEventRegister("PairKernel", id, &events_[int(Phase::pair_kernel)]);
  PetscLogEventRegister("EOSStrength", id, &events_[int(Phase::eos)]);
  PetscLogEventRegister("VelocityGradient", id, &events_[int(Phase::velocity_gradient)]);
  PetscLogEventRegister("ForcesRates", id, &events_[int(Phase::forces)]);
  PetscLogEventRegister("StepLimits", id, &events_[int(Phase::step_limits)]);
}

Integrator::~Integrator()
{
  if (ts_) TSDestroy(&ts_);
  if (U_) VecDestroy(&U_);
}

PetscErrorCode Integrator::totals(Vec U, Totals *out)
{
  PetscFunctionBeginUser;
  const double *u;
  PetscCall(VecGetArrayRead(U, &u));
  PetscCall(dist_.totals(u, out));
  PetscCall(VecRestoreArrayRead(U, &u));
  PetscFunctionReturn(0);
}

PetscErrorCode Integrator::evaluate(const double *u, double *f)
{
  PetscFunctionBeginUser;
  int same = cache_valid_ && std::memcmp(u, cache_u_.data(), nlocal_ * sizeof(double)) == 0;
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &same, 1, MPI_INT, MPI_LAND, comm_)); // the same decision everywhere
  if (same) {
    std::memcpy(f, cache_f_.data(), nlocal_ * sizeof(double));
    PetscFunctionReturn(0);
  }
  PetscCall(PetscLogEventBegin(rhs_event_, 0, 0, 0, 0));
  PetscCall(dist_.evaluate(u, f));
  PetscCall(PetscLogEventEnd(rhs_event_, 0, 0, 0, 0));
  ++rhs_evaluations_;
  cache_u_.assign(u, u + nlocal_);
  cache_f_.assign(f, f + nlocal_);
  cache_limits_[0] = dist_.courant();
  cache_limits_[1] = dist_.force();
  cache_limits_[2] = dist_.axis();
  cache_valid_ = true;
  PetscFunctionReturn(0);
}

PetscErrorCode Integrator::rhs_function(TS ts, PetscReal, Vec U, Vec F, void *)
{
  PetscFunctionBeginUser;
  Integrator *I = integrator_of(ts);
  const double *u;
  double *f;
  PetscCall(VecGetArrayRead(U, &u));
  PetscCall(VecGetArray(F, &f));
  try {
    PetscCall(I->evaluate(u, f));
  } catch (const std::exception &e) {
    PetscCall(VecRestoreArrayRead(U, &u));
    PetscCall(VecRestoreArray(F, &f));
    PetscReal t;
    PetscInt step;
    PetscCall(TSGetTime(ts, &t));
    PetscCall(TSGetStepNumber(ts, &step));
    PetscCall(I->stop(std::string("right-hand side failed: ") + e.what(), step, t));
  }
  PetscCall(VecRestoreArrayRead(U, &u));
  PetscCall(VecRestoreArray(F, &f));
  PetscFunctionReturn(0);
}

// Writes the last good state and fails with the message (TSSolve returns).
PetscErrorCode Integrator::stop(const std::string &why, PetscInt step, double t)
{
  PetscFunctionBeginUser;
  (void)step;
  (void)t;
  stop_reason_ = why;
  if (!good_u_.empty()) {
    scratch_f_.resize(nlocal_);
    try {
      cache_valid_ = false;
      PetscCall(dist_.evaluate(good_u_.data(), scratch_f_.data())); // the derived fields of the good state
    } catch (const std::exception &) {
    }
    PetscCall(write_snapshot(good_u_.data(), good_step_, good_t_, "last good state; run stopped: " + why));
  }
  SETERRQ(comm_, PETSC_ERR_USER, "%s", why.c_str());
}

double Integrator::next_event_time(double) const
{
  double next = t_final_;
  if (cfg_.out.snapshot_dt > 0) next = std::min(next, next_snapshot_);
  if (!cfg_.out.checkpoint.empty() && cfg_.out.checkpoint_dt > 0) next = std::min(next, next_checkpoint_);
  return next;
}

PetscErrorCode Integrator::pre_step(TS ts)
{
  PetscFunctionBeginUser;
  Integrator *I = integrator_of(ts);
  Vec U;
  PetscReal t, dt;
  PetscInt step;
  PetscCall(TSGetSolution(ts, &U));
  PetscCall(TSGetTime(ts, &t));
  PetscCall(TSGetTimeStep(ts, &dt));
  PetscCall(TSGetStepNumber(ts, &step));
  const double *u;
  PetscCall(VecGetArrayRead(U, &u));
  I->good_u_.assign(u, u + I->nlocal_);
  I->good_t_ = t;
  I->good_step_ = step;
  I->scratch_f_.resize(I->nlocal_);
  std::string failure;
  try {
    PetscCall(I->evaluate(u, I->scratch_f_.data()));
  } catch (const std::exception &e) {
    failure = e.what();
  }
  PetscCall(VecRestoreArrayRead(U, &u));
  if (!failure.empty()) PetscCall(I->stop("right-hand side failed: " + failure, step, t));
  if (I->model_.layout().h >= 0 && failure.empty()) { // adaptive h (1 rank): the step starts from the converged h_i
    double *w;
    PetscCall(VecGetArray(U, &w));
    const std::vector<double> &h = I->model_.smoothing_length();
    const std::size_t nf = I->model_.layout().nfields, off = I->model_.layout().h;
    for (std::size_t i = 0; i < h.size(); ++i) w[nf * i + off] = I->cache_u_[nf * i + off] = h[i];
    PetscCall(VecRestoreArray(U, &w));
  }

  const StepControl &sc = I->cfg_.step;
  if (sc.courant > 0) {
    const RankedMin *L = I->cache_limits_;
    // The relative density change of a step, rho / |drho/dt| (continuity
    // density): keeps a particle that flies off its neighbours from
    // overshooting to rho <= 0 within one explicit step.
    RankedMin density = {std::numeric_limits<double>::infinity(), -1, -1};
    const StateLayout &SL = I->model_.layout();
    const int n = I->dist_.owned();
    std::vector<double> &ratio = I->ratio_;
    ratio.assign(n, std::numeric_limits<double>::infinity());
    if (SL.rho >= 0) {
      for (int i = 0; i < n; ++i) { // this rank's particles
        const double rho = I->good_u_[std::size_t(SL.nfields) * i + SL.rho];
        const double rate = std::abs(I->cache_f_[std::size_t(SL.nfields) * i + SL.rho]);
        if (rate * ratio[i] > rho) ratio[i] = rho / rate;
      }
    }
    PetscCall(I->dist_.min_over_owned(I->ratio_, &density)); // collective: every rank calls it
    const double limits[4] = {sc.courant * L[0].value, sc.courant_force * L[1].value, sc.courant_axis * L[2].value,
                              sc.courant_density * density.value};
    const int which = int(std::min_element(limits, limits + 4) - limits);
    const double stable = limits[which]; // the same on every rank
    const RankedMin *bound[4] = {&L[0], &L[1], &L[2], &density};
    static const char *names[4] = {"courant", "force", "axis", "density"};
    I->record_ = {step, t, stable, names[which], bound[which]->id, names[which]};
    double next = I->adaptive_ ? std::min<double>(dt, stable) : stable;
    if (next < stable) I->record_.bound = "error control";
    if (sc.dt_max < next) I->record_.bound = "-csph_dt_max";
    next = std::min(next, sc.dt_max);
    // Land on the next output / final time without leaving a sliver of a step.
    const double event = I->next_event_time(t);
    if (t + next >= event * (1 - 1e-14)) {
      next = event - t; // and exactly: t + next must not fall short of the event by rounding
      while (t + next < event) next = std::nextafter(next, std::numeric_limits<double>::infinity());
      I->record_.bound = "landing on an output time";
    } else if (t + 2.0 * next > event) {
      next = 0.5 * (event - t);
      I->record_.bound = "landing on an output time";
    }
    if (!(next >= sc.dt_min)) {
      std::ostringstream s;
      if (which == 2) { // the axis limit: a ring is about to reach the axis
        double rv[2] = {0.0, 0.0}; // its r and v_r, from the rank that owns it
        const std::vector<int> &own = I->dist_.owned_index();
        const auto at = std::lower_bound(own.begin(), own.end(), L[2].index);
        if (at != own.end() && *at == L[2].index) {
          const double *u = I->good_u_.data() + std::size_t(SL.nfields) * (at - own.begin());
          rv[0] = u[SL.pos];
          rv[1] = u[SL.vel];
        }
        PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, rv, 2, MPI_DOUBLE, MPI_SUM, I->comm_));
        s << "particle id " << L[2].id << " reaches the axis (r = " << rv[0] << ", v_r = " << rv[1] << ") at t = " << t
          << " with -csph_axis stop: dt = " << next << " < -csph_dt_min " << sc.dt_min;
      } else {
        s << "time step collapsed: dt = " << next << " < -csph_dt_min " << sc.dt_min << " at t = " << t << " (step " << step
          << "; " << names[which] << " limit binding; courant limit " << L[0].value << " at particle id " << L[0].id
          << ", force limit " << L[1].value << " at particle id " << L[1].id << ", density limit " << density.value
          << " at particle id " << density.id << ")";
      }
      PetscCall(I->stop(s.str(), step, t));
    }
    PetscCall(TSSetTimeStep(ts, next));
  }
  PetscFunctionReturn(0);
}

PetscErrorCode Integrator::post_step(TS ts)
{
  PetscFunctionBeginUser;
  Integrator *I = integrator_of(ts);
  Vec U;
  PetscReal t;
  PetscInt step;
  PetscCall(TSGetSolution(ts, &U));
  PetscCall(TSGetTime(ts, &t));
  PetscCall(TSGetStepNumber(ts, &step));
  // A step that ends within rounding of the final time ends the run there
  // (PETSc's last-step clipping can leave t one ulp short).
  if (t != I->t_final_ && std::abs(t - I->t_final_) <= 1e-12 * std::abs(I->t_final_)) {
    t = I->t_final_;
    PetscCall(TSSetTime(ts, t));
  }
  // The checks and the updates are per particle, on each rank's own; the
  // first bad particle and the counts are combined over the ranks.
  double *u;
  PetscCall(VecGetArray(U, &u));
  const Distribution &D = I->dist_;
  std::string bad;
  PetscCall(D.find_bad(u, t, !I->model_.options().axis_reflect, &bad));
  int returned = 0; // particles whose state the step's end changed
  if (bad.empty())
    returned = I->model_.fold_axis(u, D.owned()) +
               I->model_.return_to_yield(u, D.owned(), D.owned_constants().material.data(), D.strain_rate()) +
               I->model_.clamp_damage(u, D.owned());
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &returned, 1, MPI_INT, MPI_SUM, I->comm_));
  bool migrate = false;
  if (bad.empty()) PetscCall(I->dist_.migration_due(u, &migrate));
  PetscCall(VecRestoreArray(U, &u));
  if (!bad.empty()) PetscCall(I->stop(bad, step, t));
  if (returned) PetscCall(TSRestartStep(ts)); // the state changed: no first-same-as-last reuse
  // SIGTERM / SIGINT: end the run after this step, on every rank together.
  int signal = interrupt::caught();
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &signal, 1, MPI_INT, MPI_MAX, I->comm_));
  TSConvergedReason reason;
  PetscCall(TSGetConvergedReason(ts, &reason));
  if (signal && reason == TS_CONVERGED_ITERATING) {
    I->interrupted_ = signal;
    PetscCall(TSSetConvergedReason(ts, TS_CONVERGED_USER));
    PetscFunctionReturn(0);
  }
  if (migrate && reason == TS_CONVERGED_ITERATING && t < I->t_final_) {
    I->migrate_pending_ = true; // TSSolve returns after this step; run() migrates and resumes
    PetscCall(TSSetConvergedReason(ts, TS_CONVERGED_USER));
  }
  PetscFunctionReturn(0);
}

PetscErrorCode Integrator::write_snapshot(const double *u, PetscInt step, double t, const std::string &note)
{
  PetscFunctionBeginUser;
  PetscCall(PetscLogEventBegin(output_event_, 0, 0, 0, 0));
  NaturalSlice slice;
  PetscCall(dist_.to_natural(u, true, &slice));
  PetscCall(writer_.write(model_, slice, step, t, note));
  PetscCall(PetscLogEventEnd(output_event_, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

PetscErrorCode Integrator::write_checkpoint_now(const double *u, PetscInt step, double t)
{
  PetscFunctionBeginUser;
  PetscReal dt;
  PetscCall(TSGetTimeStep(ts_, &dt));
  PetscCall(PetscLogEventBegin(output_event_, 0, 0, 0, 0));
  NaturalSlice slice;
  PetscCall(dist_.to_natural(u, false, &slice));
  PetscCall(write_checkpoint(comm_, cfg_.out.checkpoint, model_, slice, cfg_.scene, cfg_.options_text, (int)cfg_.out.checkpoint_keep, t,
                             step, dt));
  PetscCall(PetscLogEventEnd(output_event_, 0, 0, 0, 0));
  last_checkpoint_step_ = step;
  PetscCall(PetscPrintf(comm_, "csph: checkpoint written: %s (t = %g, step %d)\n", cfg_.out.checkpoint.c_str(), t, (int)step));
  PetscFunctionReturn(0);
}

PetscErrorCode Integrator::print_progress(PetscViewer viewer, PetscInt step, double t)
{
  PetscFunctionBeginUser;
  progress_.record(step, t);
  const bool taken = step > 0 && record_.step == step - 1; // the step just taken, and what bounded it
  const char *bound = !taken ? "no step yet" : cfg_.step.courant == 0 ? "fixed -ts_dt" : record_.bound;
  const std::string line = progress_.line(taken ? t - record_.t : 0.0, bound) + "\n";
  if (viewer) PetscCall(PetscViewerASCIIPrintf(viewer, "%s", line.c_str()));
  else PetscCall(PetscPrintf(comm_, "%s", line.c_str()));
  progress_.mark_printed();
  PetscFunctionReturn(0);
}

PetscErrorCode Integrator::output_monitor(TS ts, PetscInt step, PetscReal t, Vec U, void *)
{
  PetscFunctionBeginUser;
  Integrator *I = integrator_of(ts);
  const double dt_snap = I->cfg_.out.snapshot_dt, dt_ck = I->cfg_.out.checkpoint_dt;
  const bool first = I->writer_.last_step() < 0;
  const bool snap_due = dt_snap > 0 && t >= I->next_snapshot_ * (1 - 1e-12);
  const bool ck_due = !I->cfg_.out.checkpoint.empty() && dt_ck > 0 && t >= I->next_checkpoint_ * (1 - 1e-12);
  if (first || snap_due) {
    const double *u;
    PetscCall(VecGetArrayRead(U, &u));
    I->scratch_f_.resize(I->nlocal_);
    PetscCall(I->evaluate(u, I->scratch_f_.data())); // the derived fields of this state
    PetscCall(I->write_snapshot(u, step, t));
    PetscCall(VecRestoreArrayRead(U, &u));
    if (dt_snap > 0) I->next_snapshot_ = next_multiple(t, dt_snap);
  }
  if (ck_due) {
    const double *u;
    PetscCall(VecGetArrayRead(U, &u));
    PetscCall(I->write_checkpoint_now(u, step, t));
    PetscCall(VecRestoreArrayRead(U, &u));
    I->next_checkpoint_ = next_multiple(t, dt_ck);
    // A restarted run starts this step afresh; so does the uninterrupted one.
    PetscCall(TSRestartStep(ts));
  }
  // The progress line: every -csph_progress_interval wall seconds, at each
  // checkpoint and at a snapshot (at most one a second, however many).
  if (I->first_call(3, step)) {
    I->progress_.record(step, t);
    const double every = I->cfg_.out.progress_interval, since = I->progress_.since_printed();
    if (every > 0 && step > 0 && (ck_due || since >= every || (snap_due && since >= std::min(1.0, every))))
      PetscCall(I->print_progress(NULL, step, t));
  }
  PetscFunctionReturn(0);
}

PetscErrorCode Integrator::setup(MPI_Comm comm, const std::vector<double> &state, double t0, PetscInt step0, double dt0)
{
  PetscFunctionBeginUser;
  comm_ = comm;
  {
    PetscClassId id;
    PetscCall(PetscClassIdRegister("csph", &id));
    PetscLogEvent halo, graph, rates, migrate;
    PetscCall(PetscLogEventRegister("RHSEval", id, &rhs_event_));
    PetscCall(PetscLogEventRegister("Output", id, &output_event_));
    PetscCall(PetscLogEventRegister("HaloExchange", id, &halo));
    PetscCall(PetscLogEventRegister("HaloGraph", id, &graph));
    PetscCall(PetscLogEventRegister("RatesExchange", id, &rates));
    PetscCall(PetscLogEventRegister("Migration", id, &migrate));
    dist_.set_events(halo, graph, rates, migrate);
  }
  model_.set_profiler(&profiler_);
  // Every rank has the whole initial state; it keeps its share.
  PetscCall(dist_.setup(comm, model_, state, model_.constants()));
  PetscCall(create_ts(dist_.owned_state(), t0, step0, dt0 > 0 ? dt0 : 1e-3));
  dist_.drop_owned_state();
  if (dt0 > 0) PetscCall(TSSetTimeStep(ts_, dt0)); // TSSetFromOptions may have set -ts_dt
  PetscReal tmax;
  PetscCall(TSGetMaxTime(ts_, &tmax));
  t_final_ = tmax;
  next_snapshot_ = cfg_.out.snapshot_dt > 0 ? next_multiple(t0, cfg_.out.snapshot_dt) : tmax;
  next_checkpoint_ = cfg_.out.checkpoint_dt > 0 ? next_multiple(t0, cfg_.out.checkpoint_dt) : tmax;
  PetscBool set = PETSC_FALSE;
  PetscCall(PetscOptionsGetInt(NULL, NULL, "-ts_monitor_frequency", &monitor_every_, &set));
  progress_.start(t0, step0, tmax, dist_.total());
  PetscFunctionReturn(0);
}

PetscErrorCode Integrator::create_ts(const std::vector<double> &owned_state, double t, PetscInt step, double dt)
{
  PetscFunctionBeginUser;
  if (ts_) PetscCall(TSDestroy(&ts_));
  if (U_) PetscCall(VecDestroy(&U_));
  const int nf = model_.layout().nfields;
  nlocal_ = owned_state.size();
  PetscCall(VecCreate(comm_, &U_));
  PetscCall(VecSetSizes(U_, (PetscInt)nlocal_, PETSC_DETERMINE));
  PetscCall(VecSetBlockSize(U_, nf));
  PetscCall(VecSetFromOptions(U_));
  PetscCall(PetscObjectSetName((PetscObject)U_, "state"));
  {
    double *u;
    PetscCall(VecGetArray(U_, &u));
    std::copy(owned_state.begin(), owned_state.end(), u);
    PetscCall(VecRestoreArray(U_, &u));
  }
  cache_valid_ = false;

  PetscCall(TSCreate(comm_, &ts_));
  PetscCall(TSSetApplicationContext(ts_, this));
  PetscCall(TSSetProblemType(ts_, TS_NONLINEAR));
  PetscCall(TSSetType(ts_, TSRK));
  PetscCall(TSRKSetType(ts_, TSRK2A));
  PetscCall(TSSetRHSFunction(ts_, NULL, rhs_function, this));
  PetscCall(TSSetTime(ts_, t));
  PetscCall(TSSetStepNumber(ts_, step));
  PetscCall(TSSetTimeStep(ts_, dt));
  PetscCall(TSSetMaxTime(ts_, 1.0));
  PetscCall(TSSetMaxSteps(ts_, PETSC_MAX_INT - 1));
  PetscCall(TSSetExactFinalTime(ts_, TS_EXACTFINALTIME_MATCHSTEP));
  TSAdapt adapt;
  PetscCall(TSGetAdapt(ts_, &adapt));
  PetscCall(TSAdaptSetType(adapt, TSADAPTNONE));
  PetscCall(TSSetPreStep(ts_, pre_step));
  PetscCall(TSSetPostStep(ts_, post_step));
  PetscCall(TSSetFromOptions(ts_));
  PetscCall(TSGetAdapt(ts_, &adapt));
  PetscBool is_none;
  PetscCall(PetscObjectTypeCompare((PetscObject)adapt, TSADAPTNONE, &is_none));
  adaptive_ = !is_none;
  PetscCall(TSSetSolution(ts_, U_));

  // Monitors: our own by option (listed in -help), snapshots always.
  PetscCall(TSMonitorSet(ts_, output_monitor, this, NULL));
  PetscCall(TSMonitorSetFromOptions(ts_, "-csph_monitor_progress", "The progress line at every step", "csph", progress_monitor, NULL));
  PetscCall(TSMonitorSetFromOptions(ts_, "-csph_monitor_step", "Each step against its CFL limit and the binding condition", "csph", step_monitor, NULL));
  PetscCall(TSMonitorSetFromOptions(ts_, "-csph_monitor_conservation", "Totals: mass, axial momentum, kinetic + internal energy, relative changes", "csph", conservation_monitor, NULL));
  PetscFunctionReturn(0);
}

PetscErrorCode Integrator::run()
{
  PetscFunctionBeginUser;
  for (;;) {
    PetscErrorCode ierr = TSSolve(ts_, U_);
    if (ierr) {
      if (!stop_reason_.empty()) throw RunStopped(stop_reason_);
      PetscCall(ierr);
    }
    if (!migrate_pending_ || interrupted_) break;
    // Between two steps: the particles move to the owners of their shares,
    // and the integration resumes on the new Vec at the same t, step and dt.
    migrate_pending_ = false;
    PetscReal t, dt;
    PetscInt step;
    PetscCall(TSGetTime(ts_, &t));
    PetscCall(TSGetTimeStep(ts_, &dt));
    PetscCall(TSGetStepNumber(ts_, &step));
    const double *u;
    PetscCall(VecGetArrayRead(U_, &u));
    PetscCall(dist_.migrate(u));
    PetscCall(VecRestoreArrayRead(U_, &u));
    PetscCall(create_ts(dist_.owned_state(), t, step, dt));
    dist_.drop_owned_state();
    PetscCall(TSSetTimeStep(ts_, dt));
  }
  TSConvergedReason reason;
  PetscCall(TSGetConvergedReason(ts_, &reason));
  PetscReal t;
  PetscInt step;
  PetscCall(TSGetTime(ts_, &t));
  PetscCall(TSGetStepNumber(ts_, &step));
  {
    const double *u;
    PetscCall(VecGetArrayRead(U_, &u));
    if (writer_.last_step() != step) { // the final state is always written
      scratch_f_.resize(nlocal_);
      PetscCall(evaluate(u, scratch_f_.data()));
      PetscCall(write_snapshot(u, step, t));
    }
    if (!cfg_.out.checkpoint.empty() && last_checkpoint_step_ != step) PetscCall(write_checkpoint_now(u, step, t));
    PetscCall(VecRestoreArrayRead(U_, &u));
  }
  if (reason < 0) {
    std::ostringstream s;
    s << "time integration failed: " << TSConvergedReasons[reason] << " at t = " << t << " (step " << step << ")";
    throw RunStopped(s.str());
  }
  if (interrupted_) {
    std::ostringstream s;
    s << interrupt::name(interrupted_) << " at t = " << t << " (step " << step << "): the output " << cfg_.out.output << " holds this step; ";
    if (cfg_.out.checkpoint.empty()) s << "no -csph_checkpoint, so it cannot be continued";
    else s << "checkpoint " << cfg_.out.checkpoint << " written; continue with: csph -csph_restart " << cfg_.out.checkpoint;
    throw Interrupted(s.str(), interrupted_);
  }
  PetscFunctionReturn(0);
}

} // namespace csph
