#include "integrate/progress.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>

namespace csph {

namespace {

double now()
{
  using clock = std::chrono::steady_clock;
  return std::chrono::duration<double>(clock::now().time_since_epoch()).count();
}

// 42 s, 3 min 05 s, 2 h 10 min.
std::string duration(double s)
{
  char buf[64];
  if (!std::isfinite(s) || s < 0) return "?";
  if (s < 60) std::snprintf(buf, sizeof buf, "%.0f s", s);
  else if (s < 3600) std::snprintf(buf, sizeof buf, "%d min %02d s", int(s / 60), int(std::fmod(s, 60)));
  else std::snprintf(buf, sizeof buf, "%d h %02d min", int(s / 3600), int(std::fmod(s, 3600) / 60));
  return buf;
}

constexpr double kWindow = 60.0; // wall seconds of the recent past the ETA uses

} // namespace

void Progress::start(double t0, PetscInt step0, double t_final, long particles)
{
  first_ = last_ = {now(), t0, step0};
  recent_.assign(1, first_);
  t_final_ = t_final;
  particles_ = particles;
  printed_ = first_.wall;
}

void Progress::record(PetscInt step, double t)
{
  last_ = {now(), t, step};
  if (last_.wall - recent_.back().wall >= 1.0) recent_.push_back(last_);
  while (recent_.size() > 2 && last_.wall - recent_[1].wall >= kWindow) recent_.pop_front();
}

std::string Progress::line(double dt, const char *bound) const
{
  const Sample &old = recent_.front();
  const double wall = last_.wall - old.wall, simulated = last_.t - old.t;
  const double eta = simulated > 0 ? (t_final_ - last_.t) * wall / simulated : NAN;
  const double rate = wall > 0 ? double(particles_) * double(last_.step - old.step) / wall : 0.0;
  char buf[320], step[64] = "-";
  if (dt > 0) std::snprintf(step, sizeof step, "%.3e", dt);
  std::snprintf(buf, sizeof buf, "csph: step %d  t %.6g (%.1f%%)  dt %s (%s)  wall %s  ETA %s  %.3g particle-steps/s", (int)last_.step,
                last_.t, t_final_ > 0 ? 100.0 * last_.t / t_final_ : 100.0, step, bound, duration(elapsed()).c_str(),
                last_.t >= t_final_ ? "0 s" : duration(eta).c_str(), rate);
  return buf;
}

double Progress::since_printed() const { return now() - printed_; }
void Progress::mark_printed() { printed_ = now(); }
double Progress::elapsed() const { return now() - first_.wall; }

double Progress::mean_rate() const
{
  const double wall = now() - first_.wall;
  return wall > 0 ? double(particles_) * double(last_.step - first_.step) / wall : 0.0;
}

} // namespace csph
