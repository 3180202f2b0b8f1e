// The SPH right-hand side: du/dt for the packed particle state.
//
// Implements Petschek & Libersky (1993), "Cylindrical SPH":
//   momentum  eqs. (24), (25)  (the i = j term is the hoop self-force),
//   energy    eq.  (32),
//   strain rates eqs. (33)-(36) and the ring-integrated spin (docs/derivations.md),
//   artificial viscosity with the ring-averaged dot product eq. (39),
//   artificial heat flux eq. (40),
// and, for comparison, the same physics with the Cartesian Gaussian in 2D and
// 3D. This code knows nothing of PETSc: it maps one array to another.
#pragma once
#include <cstddef>
#include <vector>

#include "neighbours/pair_list.hpp"
#include "physics/layout.hpp"
#include "physics/material.hpp"

namespace csph {

struct PhysicsOptions {
  Geometry geometry = Geometry::rz;
  double h = 1.0;           // smoothing length (cm)
  double cutoff = 3.0;      // kernel cutoff radius in units of h
  double alpha = 1.0;       // artificial viscosity, linear term
  double beta = 2.0;        // artificial viscosity, quadratic term
  double eta = 0.1;         // viscosity softening: mu_ij = h U.x / (|x|^2 + eta^2 h^2)
  double g1 = 0.0, g2 = 0.0; // artificial heat flux, linear and quadratic coefficients
  bool hoop_self_force = true; // the i = j term of eqs. (24)-(25); off only to show it matters
  bool exact_bessel = false;   // Boost.Math Bessel functions instead of the table
  bool mirror_z = false;       // mirror plane z = mirror_z0 (RZ, 3D)
  double mirror_z0 = 0.0;
  // The axis (cylindrical geometries). A ring at r < 0 is the same ring as at
  // |r| moving the other way, so the equations are extended oddly through
  // the axis and the state folded back after each step (reflect, default);
  // or a particle reaching r < 0 stops the run (stop).
  bool axis_reflect = true;
  bool periodic_z = false;     // periodic in z over [periodic_zmin, periodic_zmax) (RZ, 3D)
  double periodic_zmin = 0.0, periodic_zmax = 0.0;
};

// Per-particle constants that live outside the state Vec.
struct ParticleConstants {
  std::vector<double> mass;  // torus mass (rz), mass per unit length (cyl1d), per unit depth (planar2d), mass (cart3d)
  std::vector<int> material; // index into the material table
  std::vector<int> id;       // permanent particle number
  int size() const { return static_cast<int>(mass.size()); }
};

// Stable-step ingredients of the last right-hand side evaluation.
struct StepLimits {
  double courant = 0.0; // min_i h / (c_i + 0.6 (alpha c_i + beta max_j |mu_ij|))
  double force = 0.0;   // min_i sqrt(h / |a_i|)
  double axis = 0.0;    // min over v_r < 0 of r_i / |v_r| (cylindrical geometries)
  int courant_particle = -1, force_particle = -1, axis_particle = -1;
};

// Phases of a right-hand side evaluation, timed by whoever sets a Profiler
// (the TS glue maps them to PETSc log events, so -log_view shows them):
//   neighbour_search: loading the state, ghosts, binning into the cell grid
//     and gathering the fields in cell order (the pairs themselves are found
//     in the sweeps below);
//   pair_kernel: with summation density, the density sweep (search + kernel
//     + sums); empty with continuity density;
//   eos: equation of state;
//   forces: the force sweep (search, kernel and interaction of every pair
//     in one pass: no pair list is stored) and the step limits.
enum class Phase { neighbour_search, pair_kernel, eos, forces, count };

class Profiler {
public:
  virtual ~Profiler() = default;
  virtual void begin(Phase) = 0;
  virtual void end(Phase) = 0;
};

// Per-thread buffers of the pair sweep: one particle's partners and kernels.
struct SweepScratch {
  std::vector<int> j;
  std::vector<double> q2, w, q1, b, xi, i0e, cand;
};

class SphModel {
public:
  SphModel(const PhysicsOptions &opt, const StateLayout &layout, std::vector<Material> materials,
           ParticleConstants constants);

  int size() const { return n_; }
  const StateLayout &layout() const { return layout_; }
  const PhysicsOptions &options() const { return opt_; }
  const ParticleConstants &constants() const { return constants_; }
  const std::vector<Material> &materials() const { return materials_; }
  void set_constants(ParticleConstants c); // after a particle reordering or a restart
  void set_profiler(Profiler *p) { profiler_ = p; }

  // f = du/dt at state u; both are n * layout().nfields long.
  void rhs(const double *u, double *f);

  // Division of the work over processes (MPI ranks; replicated data): every
  // process holds the whole state and calls rhs() with it, and the pair
  // sweep of process `part` of `parts` covers only its share -- one of
  // `parts` contiguous ranges of the cell order with about the same number
  // of candidate pairs, a spatial domain -- writing the rates (and taking
  // the step limits) of the particles in it only. The rates of a particle
  // are bitwise the same whichever process computes them. Default 0 of 1.
  void set_partition(int part, int parts);
  // The fraction of the estimated work each share gets (default equal; the
  // TS glue corrects it from the measured sweep times, so that the ranks
  // finish together). Any fractions give the same rates, bit for bit.
  void set_share_fractions(const std::vector<double> &fractions);
  const std::vector<double> &share_fractions() const { return share_fractions_; }
  // Wall time of the last rhs()'s force sweep (this share).
  double sweep_seconds() const { return sweep_seconds_; }
  // State indices of the particles whose rates the last rhs() wrote (its
  // share; every particle when parts = 1), in increasing order.
  const std::vector<int> &computed() const { return computed_; }

  // Of the last rhs(): the limits on the time step over the particles it
  // computed, and the derived fields of every particle (state order).
  const StepLimits &step_limits() const { return limits_; }
  const std::vector<double> &density() const { return rho_out_; }
  const std::vector<double> &pressure() const { return p_out_; }
  const std::vector<double> &sound_speed() const { return c_out_; }
  long pair_count() const { return pair_count_; } // pairs closer than the cutoff (owned-owned and owned-ghost) of this share

  // Apply the yield condition to the state after a step (radial return);
  // returns the number of particles returned to the yield surface.
  int return_to_yield(double *u) const;
  // Folds particles with r < 0 back to r > 0 (r, v_r, s_rz change sign);
  // returns how many were folded. Cylindrical geometries with axis_reflect.
  int fold_axis(double *u) const;

  // For benchmarks: the cost of the parts of the pair sweep of the last
  // rhs() state (call rhs() first): the sweep doing only the neighbour
  // search (distance tests), search + ring kernel, and the full sweep.
  // Seconds per sweep, best of `repeats`, in CPU time of the process
  // (robust on a loaded machine when single-threaded) and in wall time;
  // and the pair count.
  struct SweepCost {
    double search = 0, kernel = 0, full = 0;                // CPU time
    double search_wall = 0, kernel_wall = 0, full_wall = 0; // wall time
    long pairs = 0;
  };
  SweepCost measure_sweep(int repeats);
  // Bytes held by the model's buffers (for the memory benchmark).
  std::size_t memory_bytes() const;

private:
  template <class Body> long sweep(Body &body, const std::vector<int> &blocks);
  template <int Dim> int forward_partners(int k, SweepScratch &s) const;
  template <int Dim> int backward_partners(int k, int k0, SweepScratch &s) const;
  template <Geometry G, bool Strength, bool Heat> void forces(double *f);
  template <Geometry G> void density_sweep();
  void load_state(const double *u);
  void make_ghosts();
  void sort_particles(const double *u);
  void cell_axes(int *axes) const;
  void setup_blocks();
  long straddle_cost(int s) const;
  void split_balanced(int k0, int k1, int nb, std::vector<int> &begin,
                      const std::vector<double> *fractions = nullptr) const;
  void equation_of_state();

  PhysicsOptions opt_;
  StateLayout layout_;
  std::vector<Material> materials_;
  ParticleConstants constants_;
  int n_ = 0;       // owned particles
  int ntot_ = 0;    // owned + ghosts
  bool strength_ = false;
  double norm_ = 1.0; // kernel normalisation for the geometry

  // Input order: the owned particles in state order, then the ghosts.
  std::vector<double> xin_[3];            // positions (axis-folded, periodic-wrapped)
  std::vector<signed char> sign_in_;      // -1: the state has r < 0, seen here mirrored
  std::vector<int> ghost_source_;         // for ghost g: owned particle it images
  std::vector<signed char> ghost_mirror_; // 1: mirror image (v_z, s_rz flip sign)
  std::vector<double> ghost_shift_;       // periodic images: the axial shift

  // Internal (sorted) order: particles and ghosts by cell of the grid, so
  // that neighbours are near in memory and the pair sweep finds them in a
  // few contiguous index ranges. Rebuilt from the state by every rhs().
  CellGrid grid_;
  std::vector<int> ext_;    // sorted k -> input index (owned: state index; ghost g: n + g)
  std::vector<int> sorted_; // input index -> sorted k
  std::vector<double> x_[3], v_[3];
  std::vector<double> rho_, e_, m_, p_, c_, vol_;
  std::vector<double> s_rr_, s_zz_, s_rz_; // deviatoric stress (tension positive)
  std::vector<int> mat_;
  std::vector<signed char> sign_, ghost_;
  // Stress over density squared, compression positive: sigma/rho^2 (eq. 24).
  std::vector<double> sig_rr_, sig_zz_, sig_rz_, sig_tt_;
  std::vector<double> acc_;       // per sorted particle: the sums of the sweep
  std::vector<double> rates_, accel_k_, max_mu_k_; // the sweep's results in internal order
  std::vector<int> block_begin_;  // the sweep's blocks of sorted particles (all of them)
  std::vector<int> share_begin_;  // the blocks of this process's share
  int part_ = 0, parts_ = 1;      // set_partition
  std::vector<double> share_fractions_{1.0};
  double sweep_seconds_ = 0.0;
  std::vector<int> computed_;     // state indices of the share's particles, increasing
  std::vector<char> share_mark_;  // scratch of setup_blocks
  std::vector<long> block_cost_;  // scratch of setup_blocks
  int max_candidates_ = 0;        // most forward candidates of any particle
  std::vector<SweepScratch> scratch_;

  // State order, of the last rhs().
  std::vector<double> rho_out_, p_out_, c_out_;
  std::vector<double> max_mu_, accel_;      // for the step limits
  long pair_count_ = 0;
  StepLimits limits_;
  Profiler *profiler_ = nullptr;
  struct Timed; // RAII phase timer
};

} // namespace csph
