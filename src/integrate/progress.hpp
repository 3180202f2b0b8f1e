// The progress line of a run: step, t, dt and what bounds it, % of the final
// time, wall time, an ETA and particle-steps/s. The ETA and the rate come
// from the recent past (the last minute of wall time), not from the start:
// the cost of a unit of simulated time changes as the run goes (a shock
// forms, the step shrinks), and a linear guess from t was off by 5x at 53%.
// Everything counts from the start of this process, so after a restart
// from the restart.
#pragma once
#include <deque>
#include <string>

#include <petscsys.h>

namespace csph {

class Progress {
public:
  // t0, step0: where this process starts (0 or the restart's); particles: total.
  void start(double t0, PetscInt step0, double t_final, long particles);
  // Records the state after a step (cheap; call every step).
  void record(PetscInt step, double t);
  // The line for the last recorded step; dt: the step just taken, bound:
  // what limited it.
  std::string line(double dt, const char *bound) const;
  // Wall seconds since the last line() was printed (mark_printed()).
  double since_printed() const;
  void mark_printed();
  double elapsed() const;
  // particle-steps/s over the whole of this process's run.
  double mean_rate() const;

private:
  struct Sample {
    double wall, t;
    PetscInt step;
  };
  std::deque<Sample> recent_; // the last ~minute, thinned to one sample per second
  Sample first_{0, 0, 0}, last_{0, 0, 0};
  double t_final_ = 0.0, printed_ = 0.0;
  long particles_ = 0;
};

} // namespace csph
