// The peak memory of a run, estimated at start-up from the particle count
// and the state layout, against the memory available; a run that would not
// fit is refused before it allocates (exit status 5, README "Exit status";
// -csph_memory_check no runs it anyway).
//
// The model (bytes, per rank), fitted to peak RSS measured with /usr/bin/time
// (docs/bench/memory_estimate.txt):
//   base + N * (per_particle)                             on one rank,
//   base + N * (whole + halo * per_particle / R)          on R > 1 ranks,
//   per_particle = fixed + 8 * nfields * (buffers + ts_vectors) + 8 * ghosts * optional
// with base the program's own 50 MB, `buffers` the state-length buffers of
// the glue and the model, `ts_vectors` those of the time scheme (2 s + 1 for
// an s-stage RK), `whole` what every rank holds of the whole state at set-up
// and `halo` the slab's share grown by its halo and the distribution's
// buffers. `optional` counts the per-particle doubles of the arrays only the
// options beyond the paper allocate (velocity gradients and the partner
// lists and kernels the velocity-gradient pass keeps for the force sweep,
// SphModel::kKeptPairsPerParticle; artificial stress, damage, adaptive h), with `ghosts` = 1.2 for the images
// and halo that hold them too; the compact kernel's table adds its 3.6 MB to
// base. Not in the fit (estimated from the arrays' sizes).
#pragma once
#include <string>

#include <petscsys.h>

namespace csph {

struct MemoryEstimate {
  double per_particle = 0.0; // bytes, one rank
  double peak = 0.0;         // bytes, the largest rank
  double available = 0.0;    // bytes a rank may use (the lowest limit)
  std::string limit;         // which limit that is
};

// Collective. n_particles: the whole run's; nfields: of the layout; the
// time scheme from the options (-ts_type, -ts_rk_type; default rk 2a).
// optional: per-particle doubles of the optional arrays (optional_doubles);
// extra_bytes: fixed extra memory (the compact kernel's table).
PetscErrorCode estimate_memory(MPI_Comm comm, long n_particles, int nfields, int threads, MemoryEstimate *e,
                               double optional = 0.0, double extra_bytes = 0.0);

// Throws MemoryError unless the estimate fits (or -csph_memory_check no).
PetscErrorCode check_memory(const MemoryEstimate &e);

// "1.24 GB"
std::string format_bytes(double bytes);

// What the run does now, for the "out of memory while ..." message.
void set_activity(const std::string &what);
const std::string &activity();

} // namespace csph
