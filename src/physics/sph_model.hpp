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
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>
#include <limits>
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

  // A part of a distributed evaluation (MPI ranks; integrate/distribution.hpp).
  // A rank calls rhs() with the particles of its share and their halo: rows
  // of the whole state in increasing state index, with their constants
  // (set_constants). The Domain places them in the whole: the frame is the
  // box of every particle and image of the whole state (so that the cells
  // and the sorted order are the whole's), and the share is the particles
  // whose row along the slowest cell axis (CellGrid::Rows) lies in
  // [row(share_begin), row(share_end)). rhs() then writes the rates of the
  // share's particles only (computed()), bit for bit those the whole-state
  // evaluation gives them -- provided every particle within a cutoff of
  // the share, or with an image within a cutoff of it, is among those
  // given (halo_parts() says which). Without a domain: the whole state.
  struct Domain {
    CellGrid::Frame frame;
    double share_begin = -std::numeric_limits<double>::infinity();
    double share_end = std::numeric_limits<double>::infinity();
  };
  void set_domain(const Domain &d);
  void clear_domain() { has_domain_ = false; }
  // With summation density a part computes the densities of its share;
  // complete() must fill in those of the other particles given (in the
  // order given), from the parts that computed them.
  class DensityCompletion {
  public:
    virtual ~DensityCompletion() = default;
    virtual void complete(double *rho) = 0;
  };
  void set_density_completion(DensityCompletion *c) { completion_ = c; }
  // The axes of the cell order, fastest first (fixed for a run: the order
  // of the sums depends on it). Unless set, the first rhs() chooses them
  // from its state: the state's own lattice axes from 65,536 particles on.
  void set_cell_axes(const int *axes);
  void choose_cell_axes(const double *u, int n);
  const int *cell_axes() const { return axes_; }
  // The box (per coordinate axis) of the particles u[0..n) and their images.
  void point_bounds(const double *u, int n, double *lo, double *hi) const;
  // The rows (of the domain's frame) of particle i of u[0..n) and of its
  // images: emit(i, row), a particle's rows in increasing order.
  template <class F> void for_each_row(const double *u, int n, F emit) const;
  CellGrid::Rows rows() const { return rows_; }
  // For parts whose shares are [bounds[q], bounds[q + 1]) (q < parts,
  // bounds increasing from -inf to +inf) in the current domain's frame: the
  // parts that need particle i of u[0..n) -- its share's, and those within
  // `extra` rows more than a cutoff of it or of one of its images -- as
  // parts[offset[i] .. offset[i + 1]), increasing. extra >= 0 rows of skin
  // keep the lists valid while the particles move less than that.
  void halo_parts(const double *u, int n, const std::vector<double> &bounds, int extra, std::vector<int> &offset,
                  std::vector<int> &parts) const;
  // The part whose share holds particle i of u: part[i].
  // row (optional): the particle's own row.
  void share_parts(const double *u, int n, const std::vector<double> &bounds, std::vector<int> &part,
                   std::vector<double> *row = nullptr) const;
  // Wall time of the last rhs()'s force sweep (this share).
  double sweep_seconds() const { return sweep_seconds_; }
  // Input indices (the order given to rhs()) of the particles whose rates
  // the last rhs() wrote, in increasing order: its share (without a domain:
  // every particle).
  const std::vector<int> &computed() const { return computed_; }
  // The estimated sweep work of the share's particles of the last rhs()
  // added to cost[(row(x) - row0) / rows_per_bin] (rows outside [row0, row0 + cost.size())
  // to the nearest end): for placing the shares' boundaries.
  // Rows are taken rows_per_bin to an entry of cost.
  void add_row_costs(double row0, double rows_per_bin, std::vector<double> &cost) const;
  bool cell_axes_chosen() const { return axes_chosen_; }

  // Of the last rhs(): the limits on the time step over the particles it
  // computed, and the derived fields of every particle given (input order).
  const StepLimits &step_limits() const { return limits_; }
  const std::vector<double> &density() const { return rho_out_; }
  const std::vector<double> &pressure() const { return p_out_; }
  const std::vector<double> &sound_speed() const { return c_out_; }
  long pair_count() const { return pair_count_; } // pairs closer than the cutoff (owned-owned and owned-ghost) of this share

  // Apply the yield condition to the state after a step (radial return);
  // returns the number of particles returned to the yield surface. The
  // state u of n particles of materials material[0..n) (default: the
  // model's own particles).
  int return_to_yield(double *u, int n, const int *material) const;
  int return_to_yield(double *u) const { return return_to_yield(u, n_, constants_.material.data()); }
  // Folds particles with r < 0 back to r > 0 (r, v_r, s_rz change sign);
  // returns how many were folded. Cylindrical geometries with axis_reflect.
  int fold_axis(double *u, int n) const;
  int fold_axis(double *u) const { return fold_axis(u, n_); }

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
  // Particle row ui's position as the sweep sees it (axis-folded, periodic-
  // wrapped); returns -1 when the state has r < 0 (seen mirrored), else 1.
  signed char position_of(const double *ui, double *x) const;
  // The images of a particle at (folded, wrapped) axial coordinate z:
  // emit(mirror, shift, z of the image), in the order make_ghosts makes them.
  template <class F> void for_each_image(double z, F emit) const;
  void make_ghosts();
  void sort_particles(const double *u);
  void setup_blocks();
  long straddle_cost(int s) const;
  void split_balanced(int k0, int k1, int nb, std::vector<int> &begin) const;
  std::vector<double> bound_rows(const std::vector<double> &bounds) const; // rows_ of each boundary
  void equation_of_state();

  PhysicsOptions opt_;
  StateLayout layout_;
  std::vector<Material> materials_;
  ParticleConstants constants_;
  int n_ = 0;       // owned particles
  int ntot_ = 0;    // owned + ghosts
  bool strength_ = false;
  double norm_ = 1.0; // kernel normalisation for the geometry

  // Input order: the particles given (state order), then the ghosts.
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
  std::vector<int> share_begin_;  // the sweep's blocks of sorted particles: this process's share
  bool has_domain_ = false;       // set_domain
  Domain domain_;
  CellGrid::Rows rows_;           // of the domain's frame
  DensityCompletion *completion_ = nullptr;
  std::vector<double> rho_given_; // scratch of the density completion
  int axes_[3] = {0, 1, 2};
  bool axes_chosen_ = false;
  double sweep_seconds_ = 0.0;
  std::vector<int> computed_;     // input indices of the share's particles, increasing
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

// The boundaries (parts + 1 slow-axis coordinates, -inf .. +inf) of slabs
// of whole rows holding the given fractions of the weight, where
// weight[b] is that of rows [b * rows_per_bin, (b + 1) * rows_per_bin) of
// `rows` (e.g. SphModel::add_row_costs): each boundary at the row edge
// nearest its target.
std::vector<double> slab_bounds(const CellGrid::Rows &rows, const std::vector<double> &weight, double rows_per_bin,
                                const std::vector<double> &fractions);

template <class F> void SphModel::for_each_image(double z, F emit) const
{
  const double rc = opt_.cutoff * opt_.h;
  if (opt_.mirror_z && std::abs(z - opt_.mirror_z0) < rc) emit(1, 0.0, 2.0 * opt_.mirror_z0 - z);
  if (opt_.periodic_z) {
    const double L = opt_.periodic_zmax - opt_.periodic_zmin;
    if (z - opt_.periodic_zmin < rc) emit(0, L, z + L);
    if (opt_.periodic_zmax - z < rc) emit(0, -L, z - L);
  }
}

template <class F> void SphModel::for_each_row(const double *u, int n, F emit) const
{
  const int dim = layout_.dim, nf = layout_.nfields, slow = axes_[dim - 1];
  for (int i = 0; i < n; ++i) {
    double x[3];
    position_of(u + std::size_t(nf) * i, x);
    const double own = rows_(x[slow]);
    if (slow != dim - 1 || !(opt_.mirror_z || opt_.periodic_z)) { // images share the row
      emit(i, own);
      continue;
    }
    double r[4] = {own};
    int nr = 1;
    for_each_image(x[slow], [&](int, double, double z) { r[nr++] = rows_(z); });
    for (int a = 1; a < nr; ++a) // insertion sort of at most 3 images
      for (int b = a; b > 0 && r[b] < r[b - 1]; --b) std::swap(r[b], r[b - 1]);
    for (int k = 0; k < nr; ++k)
      if (k == 0 || r[k] != r[k - 1]) emit(i, r[k]);
  }
}

} // namespace csph
