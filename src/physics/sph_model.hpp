// The SPH right-hand side: du/dt for the packed particle state.
//
// Implements Petschek & Libersky (1993), "Cylindrical SPH" (the equations,
// one function each, in physics/pair_terms.hpp; the ring kernel in
// kernel/pair_kernel.hpp), and for comparison the same physics with the
// Cartesian Gaussian in 2D and 3D. This code knows nothing of PETSc: it maps
// one array to another.
//
// One evaluation is a list of named passes (rhs() runs them in order; a
// distributed evaluation, integrate/distribution.cpp, runs them itself with
// the halo exchanges between them):
//   1. bin              positions, mirror/periodic images, cell order, the
//                       share's blocks of the pair sweep         (Phase::neighbour_search)
//   2. sum_density      summation density, eq. (12), of the share (Phase::pair_kernel)
//      complete_density the other particles' densities, handed in, and the ghosts'
//   3. equation_of_state pressure, sound speed, sigma / rho^2      (Phase::eos)
//      velocity_gradient each particle's velocity gradient, only with the dissipation
//                       switches (physics/velocity_gradient.hpp)  (Phase::velocity_gradient)
//   4. forces           the pair sweep: momentum, energy, strain rates, viscosity,
//                       heat flux, and the rates in state order   (Phase::forces)
//   5. limit_steps      the stable-step ingredients of the share     (Phase::step_limits)
#pragma once
#include <cstddef>
#include <limits>
#include <memory>
#include <vector>

#include "kernel/pair_kernel.hpp"
#include "neighbours/cell_grid.hpp"
#include "neighbours/pair_sweep.hpp"
#include "physics/images.hpp"
#include "physics/layout.hpp"
#include "physics/material.hpp"
#include "physics/options.hpp"
#include "physics/particles.hpp"

namespace csph {

struct AdaptiveH; // physics/adaptive_h.hpp
struct RateRows;  // physics/interactions.hpp

// Stable-step ingredients of the last right-hand side evaluation.
struct StepLimits {
  double courant = 0.0; // min_i h / (c_i + 0.6 (alpha c_i + beta max_j |mu_ij|))
  double force = 0.0;   // min_i sqrt(h / |a_i|)
  double axis = 0.0;    // min over v_r < 0 of r_i / |v_r| (cylindrical geometries)
  int courant_particle = -1, force_particle = -1, axis_particle = -1;
};

// Phases of a right-hand side evaluation, timed by whoever sets a Profiler
// (the TS glue maps them to PETSc log events, so -log_view shows them):
//   neighbour_search: the bin pass (loading the state, ghosts, binning into
//     the cell grid, gathering the fields in cell order, planning the sweep;
//     the pairs themselves are found in the sweeps below);
//   pair_kernel: with summation density, the density sweep (search + kernel
//     + sums); empty with continuity density;
//   eos: equation of state;
//   velocity_gradient: with the dissipation switches, the velocity-gradient
//     pass (its own sweep: search, kernel, moments; the kernels kept for the
//     force sweep) and the ghosts' gradients and Balsara factors;
//   forces: the force sweep (search, kernel and interaction of every pair
//     in one pass: no pair list is stored; with the switches the kernels of
//     the velocity-gradient pass) and the rates in state order;
//   step_limits: the stable-step ingredients.
enum class Phase { neighbour_search, pair_kernel, eos, velocity_gradient, forces, step_limits, count };

class Profiler {
public:
  virtual ~Profiler() = default;
  virtual void begin(Phase) = 0;
  virtual void end(Phase) = 0;
};

class SphModel {
public:
  SphModel(const PhysicsOptions &opt, const StateLayout &layout, std::vector<Material> materials,
           ParticleConstants constants);

  int size() const { return n_; }
  const StateLayout &layout() const { return layout_; }
  const PhysicsOptions &options() const { return opt_; }
  const Boundaries &boundaries() const { return bc_; }
  const ParticleConstants &constants() const { return constants_; }
  const std::vector<Material> &materials() const { return materials_; }
  void set_constants(ParticleConstants c); // after a particle reordering or a restart
  void set_profiler(Profiler *p) { profiler_ = p; }

  // f = du/dt at state u; both are size() * layout().nfields long. The
  // passes below, in order (summation density needs no completion here:
  // without a domain every particle is computed).
  void rhs(const double *u, double *f);

  // The passes, for a caller that exchanges data between them.
  void bin(const double *u);
  void sum_density();
  // After sum_density on a domain: the densities of every particle given,
  // in input order -- the share's are this process's, the others' from
  // the processes that computed them (a halo exchange).
  void share_densities(std::vector<double> &rho) const; // the share's entries (computed()) set
  void complete_density(const double *rho);
  void equation_of_state();
  // After equation_of_state, with the dissipation switches (and on a domain
  // with complete_field(Field::velocity_gradient, ...) after it).
  bool needs_velocity_gradient() const { return opt_.av_switches(); }
  void velocity_gradient();
  // The partner lists and pair kernels the velocity-gradient pass kept for
  // the force sweep of the same evaluation (the same plan and positions,
  // hence the same pairs in the same order): nullptr unless the last
  // velocity_gradient() was after the last bin().
  PairCache *kept_kernels() { return pair_cache_.replay ? &pair_cache_ : nullptr; }
  // It keeps the partners and W, q1, b of up to this many pairs per particle
  // on average (beyond, the force sweep searches and evaluates them again):
  // at most (3 * 8 + 4) * kKeptPairsPerParticle + 8 bytes per particle swept
  // (the start-up memory estimate counts them). The spherical Noh reaches
  // 143 pairs per particle at t = 60 (12 at t = 0).
  static constexpr int kKeptPairsPerParticle = 128;
  std::size_t kept_kernels_bytes() const { return pair_cache_.memory_bytes(); }
  void forces(double *f);
  // A per-particle field the passes compute for the share and a domain
  // completes from the other processes (share_densities / complete_density
  // are its density case): width() doubles per particle, input order.
  enum class Field { density, velocity_gradient };
  int width(Field f) const;
  void share_field(Field f, std::vector<double> &values) const; // the share's entries (computed()) set
  void complete_field(Field f, const double *values);
  void limit_steps(const double *u);

  // A part of a distributed evaluation (MPI ranks; domain/slabs.hpp and
  // integrate/distribution.hpp). A rank evaluates the particles of its
  // share and their halo: rows of the whole state in increasing state
  // index, with their constants (set_constants). The Domain places them in
  // the whole: the frame is the box of every particle and image of the
  // whole state (so that the cells and the sorted order are the whole's),
  // and the share is the particles whose row along the slowest cell axis
  // (CellGrid::Rows) lies in [row(share_begin), row(share_end)). The
  // passes then compute the share's particles only (computed()), bit for
  // bit as the whole-state evaluation does -- provided every particle
  // within a cutoff of the share, or with an image within a cutoff of it,
  // is among those given (Slabs::halo_parts says which). Without a domain:
  // the whole state.
  struct Domain {
    CellGrid::Frame frame;
    double share_begin = -std::numeric_limits<double>::infinity();
    double share_end = std::numeric_limits<double>::infinity();
  };
  void set_domain(const Domain &d);
  void clear_domain() { has_domain_ = false; }
  bool has_domain() const { return has_domain_; }
  // The axes of the cell order, fastest first (fixed for a run: the order
  // of the sums depends on it). Unless set, the first bin() chooses them
  // from its state: the state's own lattice axes from 65,536 particles on.
  void set_cell_axes(const int *axes);
  void choose_cell_axes(const double *u, int n);
  const int *cell_axes() const { return axes_; }
  bool cell_axes_chosen() const { return axes_chosen_; }

  // Of the last evaluation: input indices (the order given) of the
  // particles whose rates it wrote, increasing (its share; without a
  // domain every particle); the limits on the time step over them; the
  // derived fields of every particle given (input order); the wall time of
  // the force sweep; the pairs closer than the cutoff visited by it.
  const std::vector<int> &computed() const { return computed_; }
  const StepLimits &step_limits() const { return limits_; }
  const std::vector<double> &density() const { return rho_out_; }
  const std::vector<double> &pressure() const { return p_out_; }
  const std::vector<double> &sound_speed() const { return c_out_; } // longitudinal in a solid (the Courant condition's)
  // The equivalent strain rate sqrt(2/3 D':D') (1/us) of the particles of a
  // flow stress model (Johnson-Cook, Steinberg-Guinan; 0 for the others);
  // empty when no material has one.
  const std::vector<double> &strain_rate() const { return eps_dot_out_; }
  bool has_flow_stress_model() const { return flow_varies_; }
  double sweep_seconds() const { return sweep_seconds_; }
  long pair_count() const { return pair_count_; }
  // Adaptive h (-csph_h_mode adaptive), of the last evaluation: every particle's converged h
  // (input order; empty with a fixed h), Omega_i, the Newton iterations and whether they converged.
  const std::vector<double> &smoothing_length() const { return h_out_; }
  std::vector<double> grad_h_omega() const;
  int h_iterations() const { return h_iterations_; }
  bool h_converged() const { return h_converged_; }

  // Apply the yield condition to the state after a step (radial return);
  // returns the number of particles returned to the yield surface. The
  // state u of n particles of materials material[0..n) (default: the
  // model's own particles).
  // With a flow stress model (Johnson-Cook, Steinberg-Guinan) the return
  // is onto its hardening surface at the state's eps_p, e, rho (pressure by
  // the EOS) and the strain rate strain_rate[i] of the particle's last
  // evaluation (nullptr: 0).
  int return_to_yield(double *u, int n, const int *material, const double *strain_rate = nullptr) const;
  int return_to_yield(double *u) const { return return_to_yield(u, n_, constants_.material.data()); }
  // Clamps damage_cbrt to [0, 1] after a step (physics/damage.hpp); returns
  // how many particles it changed. 0 without damage in the layout.
  int clamp_damage(double *u, int n) const;
  // Folds particles with r < 0 back to r > 0 (r, v_r, s_rz change sign);
  // returns how many were folded. Cylindrical geometries with axis_reflect.
  int fold_axis(double *u, int n) const;
  int fold_axis(double *u) const { return fold_axis(u, n_); }

  // For the domain decomposition and the benchmarks: the last bin()'s
  // particles, grid and sweep plan, the pair kernel, and a sweep of the
  // share with any body (the benchmarks' probes, examples/bench/).
  const Particles &particles() const { return P_; }
  const CellGrid &grid() const { return grid_; }
  const PairSweep &sweep_plan() const { return sweep_; }
  kernel::PairKernel pair_kernel() const;
  // With a cache: the sweep's partner lists and the body's kernels recorded
  // or replayed (PairSweep::run, BodyBase::kernels).
  template <class Body> long sweep(Body &body, PairCache *cache = nullptr)
  {
    body.cache = cache;
    const double *x[3] = {P_.x[0].data(), P_.x[1].data(), P_.x[2].data()};
    return sweep_.run(body, grid_, x, P_.ghost.data(), search_radius_, cache);
  }

private:
  void plan_share();
  void density_to_ghosts();
  void gradient_to_ghosts(); // and the Balsara factors of every particle
  double *field_data(Field f, int *width);
  // Adaptive h (physics/sph_model_adaptive.cpp): bin + h_i and rho_i by Newton iterations
  // of the density sweep; the force sweep with the grad-h terms.
  void solve_h(const double *u);
  void adaptive_forces(const RateRows &out);
  void load_h();

  PhysicsOptions opt_;
  StateLayout layout_;
  Boundaries bc_;
  std::vector<Material> materials_;
  ParticleConstants constants_;
  int n_ = 0; // particles given
  double norm_ = 1.0; // kernel normalisation for the geometry
  double search_radius_ = 0.0; // of the cell grid and the sweep: cutoff * h (adaptive: cutoff * the largest h)
  std::shared_ptr<AdaptiveH> ah_; // adaptive h only
  std::vector<double> h_out_, h_cut_, h_new_; // h_i and hr_i (input order), the Newton step (internal)
  int h_iterations_ = 0;
  bool h_converged_ = true;

  Particles P_;     // of the last bin()
  CellGrid grid_;
  PairSweep sweep_; // planned over the share
  PairCache pair_cache_; // the velocity-gradient pass's kernels (kept_kernels)
  bool has_domain_ = false;
  Domain domain_;
  CellGrid::Rows rows_; // of the domain's frame
  int axes_[3] = {0, 1, 2};
  bool axes_chosen_ = false;
  std::vector<int> computed_;    // input indices of the share's particles, increasing
  std::vector<char> share_mark_; // scratch of plan_share

  // State order, of the last evaluation.
  std::vector<double> rho_out_, p_out_, c_out_;
  bool flow_varies_ = false;                   // some material has a flow stress model
  std::vector<double> eps_dot_k_, eps_dot_out_; // its strain rates: internal, input order
  std::vector<double> c_long_;                  // -csph_av_sound bulk: the longitudinal speeds (internal order)
  double sweep_seconds_ = 0.0;
  long pair_count_ = 0;
  StepLimits limits_;
  Profiler *profiler_ = nullptr;
  struct Timed; // RAII phase timer
};

} // namespace csph
