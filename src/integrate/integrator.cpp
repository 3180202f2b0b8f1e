#include "integrate/integrator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

#include <petscsf.h>

#include "app/errors.hpp"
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

double wall_seconds()
{
  using clock = std::chrono::steady_clock;
  static const clock::time_point start = clock::now();
  return std::chrono::duration<double>(clock::now() - start).count();
}

// -csph_monitor_progress: step, t, dt, percent of the final time, elapsed, ETA.
PetscErrorCode progress_monitor(TS ts, PetscInt step, PetscReal t, Vec, PetscViewerAndFormat *vf)
{
  PetscFunctionBeginUser;
  PetscReal dt, tmax;
  PetscCall(TSGetTimeStep(ts, &dt));
  PetscCall(TSGetMaxTime(ts, &tmax));
  const double elapsed = wall_seconds();
  const double frac = tmax > 0 ? t / tmax : 0.0;
  const double eta = frac > 0 ? elapsed * (1.0 - frac) / frac : 0.0;
  PetscCall(PetscViewerASCIIPrintf(vf->viewer, "step %6d  t %-12.6g dt %-11.4e %5.1f%%  elapsed %8.1f s  ETA %8.1f s\n",
                                   (int)step, (double)t, (double)dt, 100.0 * frac, elapsed, eta));
  PetscFunctionReturn(0);
}

// -csph_monitor_conservation: total mass, axial momentum, kinetic + internal
// energy and their change since the first call.
PetscErrorCode conservation_monitor(TS ts, PetscInt step, PetscReal t, Vec U, PetscViewerAndFormat *vf)
{
  PetscFunctionBeginUser;
  Integrator *I = integrator_of(ts);
  const SphModel &model = I->model();
  const double *u;
  PetscCall(I->gather_state(U, &u)); // the sums in one order on any number of ranks
  const Totals T = conserved_totals(model.layout(), model.constants(), u, model.size());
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
  PetscLogEventRegister("ForcesRates", id, &events_[int(Phase::forces)]);
}

Integrator::~Integrator()
{
  if (ts_) TSDestroy(&ts_);
  if (U_) VecDestroy(&U_);
  if (work_) VecDestroy(&work_);
  if (all_) VecDestroy(&all_);
  if (gather_) VecScatterDestroy(&gather_);
  if (rates_sf_) PetscSFDestroy(&rates_sf_);
  if (particle_type_ != MPI_DATATYPE_NULL) MPI_Type_free(&particle_type_);
}

PetscErrorCode Integrator::gather(const double *u)
{
  PetscFunctionBeginUser;
  PetscCall(PetscLogEventBegin(gather_event_, 0, 0, 0, 0));
  PetscCall(VecPlaceArray(work_, u));
  PetscCall(VecScatterBegin(gather_, work_, all_, INSERT_VALUES, SCATTER_FORWARD));
  PetscCall(VecScatterEnd(gather_, work_, all_, INSERT_VALUES, SCATTER_FORWARD));
  PetscCall(VecResetArray(work_));
  const double *a;
  PetscCall(VecGetArrayRead(all_, &a));
  full_u_.assign(a, a + full_u_.size());
  PetscCall(VecRestoreArrayRead(all_, &a));
  PetscCall(PetscLogEventEnd(gather_event_, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

PetscErrorCode Integrator::gather_state(Vec U, const double **full)
{
  PetscFunctionBeginUser;
  const double *u;
  PetscCall(VecGetArrayRead(U, &u));
  PetscCall(gather(u));
  PetscCall(VecRestoreArrayRead(U, &u));
  *full = full_u_.data();
  PetscFunctionReturn(0);
}

PetscErrorCode Integrator::collect_rates(double *f)
{
  PetscFunctionBeginUser;
  // Leaves: the particles this rank computed, in full_f_; roots: this
  // rank's slice. Every particle is computed by exactly one rank.
  PetscCall(PetscLogEventBegin(rates_event_, 0, 0, 0, 0));
  const std::vector<int> &mine = model_.computed();
  int changed = !rates_sf_ || mine != rates_sf_particles_;
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &changed, 1, MPI_INT, MPI_LOR, comm_)); // the SF is built collectively
  if (changed) {
    PetscCall(PetscLogEventBegin(graph_event_, 0, 0, 0, 0));
    if (rates_sf_) PetscCall(PetscSFDestroy(&rates_sf_));
    rates_sf_particles_ = mine;
    std::vector<PetscInt> leaves(mine.begin(), mine.end());
    std::vector<PetscSFNode> roots(mine.size());
    for (std::size_t k = 0; k < mine.size(); ++k) {
      const int owner = part_.owner(mine[k]);
      roots[k].rank = owner;
      roots[k].index = mine[k] - part_.begin[owner];
    }
    PetscCall(PetscSFCreate(comm_, &rates_sf_));
    PetscCall(PetscSFSetGraph(rates_sf_, (PetscInt)part_.count, (PetscInt)leaves.size(), leaves.data(),
                              PETSC_COPY_VALUES, roots.data(), PETSC_COPY_VALUES));
    PetscCall(PetscSFSetUp(rates_sf_));
    PetscCall(PetscLogEventEnd(graph_event_, 0, 0, 0, 0));
  }
  PetscCall(PetscSFReduceBegin(rates_sf_, particle_type_, full_f_.data(), f, MPI_REPLACE));
  PetscCall(PetscSFReduceEnd(rates_sf_, particle_type_, full_f_.data(), f, MPI_REPLACE));
  PetscCall(PetscLogEventEnd(rates_event_, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

// The ranks' shares of the next sweep from the measured times of this one:
// a rank that took longer than the mean gets less (f_q *= sqrt(mean / t_q),
// damped against the noise of a shared machine, kept within [1/2, 2] of an
// equal share). Every rank computes the same fractions from the same
// gathered times. The shares never change the answer, only who computes it.
PetscErrorCode Integrator::rebalance()
{
  PetscFunctionBeginUser;
  PetscMPIInt size;
  PetscCallMPI(MPI_Comm_size(comm_, &size));
  if (size == 1) PetscFunctionReturn(0);
  std::vector<double> seconds(size);
  const double mine = model_.sweep_seconds();
  PetscCallMPI(MPI_Allgather(&mine, 1, MPI_DOUBLE, seconds.data(), 1, MPI_DOUBLE, comm_));
  double mean = 0.0;
  for (double t : seconds) mean += t / size;
  if (!(mean > 0)) PetscFunctionReturn(0);
  std::vector<double> f = model_.share_fractions();
  double sum = 0.0;
  for (int q = 0; q < size; ++q) {
    f[q] *= std::sqrt(mean / std::max(seconds[q], 1e-3 * mean));
    f[q] = std::min(2.0 / size, std::max(0.5 / size, f[q]));
    sum += f[q];
  }
  for (double &x : f) x /= sum;
  model_.set_share_fractions(f);
  PetscFunctionReturn(0);
}

PetscErrorCode Integrator::evaluate(const double *u, double *f)
{
  PetscFunctionBeginUser;
  PetscCall(gather(u));
  // Every rank holds the same whole state: the same decision everywhere.
  if (cache_valid_ && std::memcmp(full_u_.data(), cache_u_.data(), full_u_.size() * sizeof(double)) == 0) {
    std::memcpy(f, cache_f_.data(), nlocal_ * sizeof(double));
    PetscFunctionReturn(0);
  }
  PetscCall(PetscLogEventBegin(rhs_event_, 0, 0, 0, 0));
  model_.rhs(full_u_.data(), full_f_.data());
  PetscCall(collect_rates(f));
  // The step limits over all ranks: the smallest, at the lowest state index
  // among equals (as on one rank).
  const StepLimits &L = model_.step_limits();
  struct {
    double value;
    int index;
  } lim[3] = {{L.courant, L.courant_particle}, {L.force, L.force_particle}, {L.axis, L.axis_particle}};
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, lim, 3, MPI_DOUBLE_INT, MPI_MINLOC, comm_));
  PetscCall(rebalance());
  PetscCall(PetscLogEventEnd(rhs_event_, 0, 0, 0, 0));
  ++rhs_evaluations_;
  cache_u_ = full_u_;
  cache_f_.assign(f, f + nlocal_);
  cache_limits_ = {lim[0].value, lim[1].value, lim[2].value, lim[0].index, lim[1].index, lim[2].index};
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
    PetscCall(gather(good_u_.data()));
    try {
      model_.rhs(full_u_.data(), full_f_.data()); // the derived fields of the good state
    } catch (const std::exception &) {
    }
    PetscCall(write_snapshot(full_u_.data(), good_step_, good_t_, "last good state; run stopped: " + why));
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

  const StepControl &sc = I->cfg_.step;
  if (sc.courant > 0) {
    const StepLimits &L = I->cache_limits_;
    // The relative density change of a step, rho / |drho/dt| (continuity
    // density): keeps a particle that flies off its neighbours from
    // overshooting to rho <= 0 within one explicit step.
    struct {
      double value;
      int index;
    } density = {std::numeric_limits<double>::infinity(), -1};
    const StateLayout &SL = I->model_.layout();
    if (SL.rho >= 0) {
      for (int i = 0; i < I->part_.count; ++i) { // this rank's slice
        const double rho = I->good_u_[std::size_t(SL.nfields) * i + SL.rho];
        const double rate = std::abs(I->cache_f_[std::size_t(SL.nfields) * i + SL.rho]);
        if (rate * density.value > rho) {
          density.value = rho / rate;
          density.index = I->part_.first + i;
        }
      }
    }
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &density, 1, MPI_DOUBLE_INT, MPI_MINLOC, I->comm_));
    const double density_limit = density.value;
    const int density_particle = density.index;
    const double limits[4] = {sc.courant * L.courant, sc.courant_force * L.force, sc.courant_axis * L.axis,
                              sc.courant_density * density_limit};
    const int which = int(std::min_element(limits, limits + 4) - limits);
    const double stable = limits[which]; // the same on every rank
    const int particle[4] = {L.courant_particle, L.force_particle, L.axis_particle, density_particle};
    static const char *names[4] = {"courant", "force", "axis", "density"};
    I->record_ = {step, t, stable, names[which],
                  particle[which] >= 0 ? I->model_.constants().id[particle[which]] : -1};
    double next = I->adaptive_ ? std::min<double>(dt, stable) : stable;
    next = std::min(next, sc.dt_max);
    // Land on the next output / final time without leaving a sliver of a step.
    const double event = I->next_event_time(t);
    if (t + next >= event * (1 - 1e-14)) {
      next = event - t; // and exactly: t + next must not fall short of the event by rounding
      while (t + next < event) next = std::nextafter(next, std::numeric_limits<double>::infinity());
    } else if (t + 2.0 * next > event) {
      next = 0.5 * (event - t);
    }
    if (!(next >= sc.dt_min)) {
      std::ostringstream s;
      const auto id_of = [&](int index) { return index >= 0 ? I->model_.constants().id[index] : -1; };
      if (which == 2) { // the axis limit: a ring is about to reach the axis
        const int i = L.axis_particle;
        const double *u = I->cache_u_.data() + std::size_t(I->model_.layout().nfields) * i; // the whole state
        s << "particle id " << id_of(i) << " reaches the axis (r = " << u[I->model_.layout().pos]
          << ", v_r = " << u[I->model_.layout().vel] << ") at t = " << t
          << " with -csph_axis stop: dt = " << next << " < -csph_dt_min " << sc.dt_min;
      } else {
        s << "time step collapsed: dt = " << next << " < -csph_dt_min " << sc.dt_min << " at t = " << t << " (step " << step
          << "; " << names[which] << " limit binding; courant limit " << L.courant << " at particle id "
          << id_of(L.courant_particle) << ", force limit " << L.force << " at particle id " << id_of(L.force_particle)
          << ", density limit " << density_limit << " at particle id " << id_of(density_particle) << ")";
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
  // On the whole state, the same on every rank (the checks and the updates
  // are per particle: each rank then keeps its slice).
  double *u;
  PetscCall(VecGetArray(U, &u));
  PetscCall(I->gather(u));
  double *full = I->full_u_.data();
  const std::string bad = find_bad_state(I->model_.layout(), I->model_.constants(), full, I->model_.size(), t,
                                         !I->model_.options().axis_reflect);
  int returned = 0; // particles whose state the step's end changed
  if (bad.empty()) returned = I->model_.fold_axis(full) + I->model_.return_to_yield(full);
  if (returned)
    std::copy(full + std::size_t(I->part_.first) * I->model_.layout().nfields,
              full + std::size_t(I->part_.first + I->part_.count) * I->model_.layout().nfields, u);
  PetscCall(VecRestoreArray(U, &u));
  if (!bad.empty()) PetscCall(I->stop(bad, step, t));
  if (returned) PetscCall(TSRestartStep(ts)); // the state changed: no first-same-as-last reuse
  PetscFunctionReturn(0);
}

PetscErrorCode Integrator::write_snapshot(const double *u_full, PetscInt step, double t, const std::string &note)
{
  PetscFunctionBeginUser;
  PetscCall(PetscLogEventBegin(output_event_, 0, 0, 0, 0));
  PetscCall(writer_.write(model_, part_, u_full, step, t, note));
  PetscCall(PetscLogEventEnd(output_event_, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

PetscErrorCode Integrator::write_checkpoint_now(const double *u_full, PetscInt step, double t)
{
  PetscFunctionBeginUser;
  PetscReal dt;
  PetscCall(TSGetTimeStep(ts_, &dt));
  PetscCall(PetscLogEventBegin(output_event_, 0, 0, 0, 0));
  PetscCall(write_checkpoint(comm_, cfg_.out.checkpoint, model_, part_, cfg_.scene, u_full, t, step, dt));
  PetscCall(PetscLogEventEnd(output_event_, 0, 0, 0, 0));
  last_checkpoint_step_ = step;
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
    PetscCall(I->evaluate(u, I->scratch_f_.data())); // derived fields of this state; gathers it
    PetscCall(I->write_snapshot(I->full_u_.data(), step, t));
    PetscCall(VecRestoreArrayRead(U, &u));
    if (dt_snap > 0) I->next_snapshot_ = next_multiple(t, dt_snap);
  }
  if (ck_due) {
    const double *u;
    PetscCall(I->gather_state(U, &u));
    PetscCall(I->write_checkpoint_now(u, step, t));
    I->next_checkpoint_ = next_multiple(t, dt_ck);
    // A restarted run starts this step afresh; so does the uninterrupted one.
    PetscCall(TSRestartStep(ts));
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
    PetscCall(PetscLogEventRegister("RHSEval", id, &rhs_event_));
    PetscCall(PetscLogEventRegister("Output", id, &output_event_));
    PetscCall(PetscLogEventRegister("StateGather", id, &gather_event_));
    PetscCall(PetscLogEventRegister("RatesExchange", id, &rates_event_));
    PetscCall(PetscLogEventRegister("RatesGraph", id, &graph_event_));
  }
  model_.set_profiler(&profiler_);
  const int nf = model_.layout().nfields;
  // Every rank has the whole initial state; it keeps its slice in the Vec.
  PetscCall(Partition::make(comm, model_.size(), &part_));
  {
    PetscMPIInt rank, size;
    PetscCallMPI(MPI_Comm_rank(comm, &rank));
    PetscCallMPI(MPI_Comm_size(comm, &size));
    model_.set_partition(rank, size);
  }
  nlocal_ = std::size_t(part_.count) * nf;
  PetscCallMPI(MPI_Type_contiguous(nf, MPIU_SCALAR, &particle_type_));
  PetscCallMPI(MPI_Type_commit(&particle_type_));
  full_u_.resize(state.size());
  full_f_.resize(state.size());
  PetscCall(VecCreate(comm, &U_));
  PetscCall(VecSetSizes(U_, (PetscInt)nlocal_, PETSC_DETERMINE));
  PetscCall(VecSetBlockSize(U_, nf));
  PetscCall(VecSetFromOptions(U_));
  PetscCall(PetscObjectSetName((PetscObject)U_, "state"));
  {
    double *u;
    PetscCall(VecGetArray(U_, &u));
    std::copy(state.begin() + std::size_t(part_.first) * nf, state.begin() + std::size_t(part_.first) * nf + nlocal_, u);
    PetscCall(VecRestoreArray(U_, &u));
  }
  PetscCall(VecScatterCreateToAll(U_, &gather_, &all_));
  PetscCall(VecCreateMPIWithArray(comm, nf, (PetscInt)nlocal_, PETSC_DETERMINE, NULL, &work_));

  PetscCall(TSCreate(comm, &ts_));
  PetscCall(TSSetApplicationContext(ts_, this));
  PetscCall(TSSetProblemType(ts_, TS_NONLINEAR));
  PetscCall(TSSetType(ts_, TSRK));
  PetscCall(TSRKSetType(ts_, TSRK2A));
  PetscCall(TSSetRHSFunction(ts_, NULL, rhs_function, this));
  PetscCall(TSSetTime(ts_, t0));
  PetscCall(TSSetStepNumber(ts_, step0));
  PetscCall(TSSetTimeStep(ts_, dt0 > 0 ? dt0 : 1e-3));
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
  PetscReal tmax;
  PetscCall(TSGetMaxTime(ts_, &tmax));
  t_final_ = tmax;
  next_snapshot_ = cfg_.out.snapshot_dt > 0 ? next_multiple(t0, cfg_.out.snapshot_dt) : tmax;
  next_checkpoint_ = cfg_.out.checkpoint_dt > 0 ? next_multiple(t0, cfg_.out.checkpoint_dt) : tmax;
  if (dt0 > 0) PetscCall(TSSetTimeStep(ts_, dt0)); // TSSetFromOptions may have set -ts_dt

  // Monitors: our own by option (listed in -help), snapshots always.
  PetscCall(TSMonitorSet(ts_, output_monitor, this, NULL));
  PetscCall(TSMonitorSetFromOptions(ts_, "-csph_monitor_progress", "Progress: step, t, dt, percent done, elapsed, ETA", "csph", progress_monitor, NULL));
  PetscCall(TSMonitorSetFromOptions(ts_, "-csph_monitor_step", "Each step against its CFL limit and the binding condition", "csph", step_monitor, NULL));
  PetscCall(TSMonitorSetFromOptions(ts_, "-csph_monitor_conservation", "Totals: mass, axial momentum, kinetic + internal energy, relative changes", "csph", conservation_monitor, NULL));
  PetscFunctionReturn(0);
}

PetscErrorCode Integrator::run()
{
  PetscFunctionBeginUser;
  wall_seconds();
  PetscErrorCode ierr = TSSolve(ts_, U_);
  if (ierr) {
    if (!stop_reason_.empty()) throw RunStopped(stop_reason_);
    PetscCall(ierr);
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
      PetscCall(write_snapshot(full_u_.data(), step, t));
    }
    PetscCall(VecRestoreArrayRead(U_, &u));
    if (!cfg_.out.checkpoint.empty() && last_checkpoint_step_ != step) {
      const double *full;
      PetscCall(gather_state(U_, &full));
      PetscCall(write_checkpoint_now(full, step, t));
    }
  }
  if (reason < 0) {
    std::ostringstream s;
    s << "time integration failed: " << TSConvergedReasons[reason] << " at t = " << t << " (step " << step << ")";
    throw RunStopped(s.str());
  }
  PetscFunctionReturn(0);
}

} // namespace csph
