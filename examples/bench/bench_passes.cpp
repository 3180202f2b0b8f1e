// The passes of one right-hand side on a saved state, for four schemes in one
// process: the paper's (alpha = beta = 2.5), the heat flux alone (alpha 1,
// beta 2, g1 0.1, g2 2), the limited viscosity without and with that heat flux
// (the default scheme, -csph_scheme limited, on a gas). ns per pair (the force sweep's pairs) of
// bin + equation of state, the velocity-gradient pass and the force sweep
// (+ step limits), each the least thread CPU time over the rounds, the
// schemes taking turns in every round (so that other work on a shared
// machine enters every scheme alike); 1 thread.
//
//   bench_passes FILE.h5 [--snapshot NAME] [--rounds 10] [--gamma 1.6666666666666667] [--out FILE]
//
// Only SphModel's public passes: the same source builds against an older
// tree, for before/after comparisons (docs/bench/limiter_cost.txt).
#include <ctime>
#include <memory>

#include "bench_common.hpp"
#include "snapshot_state.hpp"

namespace {
double thread_cpu()
{
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}
} // namespace

int main(int argc, char **argv)
{
  if (argc < 2) {
    std::cerr << "usage: bench_passes FILE.h5 [--snapshot NAME] [--rounds 10] [--out FILE]\n";
    return 2;
  }
  bench::Args args(argc - 1, argv + 1);
  const int rounds = int(args.num("--rounds", 10));
  const std::string out = args.get("--out", "bench/passes.txt");
  bench::SnapshotState snap;
  try {
    snap = bench::read_snapshot(argv[1], args.get("--snapshot", ""));
  } catch (const std::exception &e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
  omp_set_num_threads(1);
  struct Scheme {
    const char *name;
    double alpha, beta, g1, g2;
    bool limited;
  };
  const std::vector<Scheme> schemes = {{"paper", 2.5, 2.5, 0.0, 0.0, false},
                                       {"heat", 1.0, 2.0, 0.1, 2.0, false},
                                       {"limited-noheat", 1.0, 2.0, 0.0, 0.0, true},
                                       {"limited", 1.0, 2.0, 0.1, 2.0, true}};
  csph::Material gas = bench::gas();
  gas.gas.gamma = args.num("--gamma", 5.0 / 3.0);
  std::vector<std::unique_ptr<csph::SphModel>> models;
  std::vector<double> f(snap.u.size());
  for (const Scheme &s : schemes) {
    csph::PhysicsOptions opt;
    opt.geometry = csph::Geometry::rz;
    opt.h = snap.h;
    opt.alpha = s.alpha;
    opt.beta = s.beta;
    opt.g1 = s.g1;
    opt.g2 = s.g2;
    if (s.limited) opt.av_limiter = csph::PhysicsOptions::Limiter::vanleer;
    models.emplace_back(new csph::SphModel(opt, snap.layout, {gas}, snap.constants));
    models.back()->rhs(snap.u.data(), f.data()); // warm
  }
  const double inf = 1e300;
  std::vector<double> t_bin(schemes.size(), inf), t_grad(schemes.size(), inf), t_forces(schemes.size(), inf),
      t_rhs(schemes.size(), inf);
  for (int r = 0; r < rounds; ++r)
    for (std::size_t q = 0; q < schemes.size(); ++q) {
      csph::SphModel &m = *models[q];
      const double t0 = thread_cpu();
      m.bin(snap.u.data());
      m.equation_of_state();
      const double t1 = thread_cpu();
      if (m.needs_velocity_gradient()) m.velocity_gradient();
      const double t2 = thread_cpu();
      m.forces(f.data());
      m.limit_steps(snap.u.data());
      const double t3 = thread_cpu();
      t_bin[q] = std::min(t_bin[q], t1 - t0);
      t_grad[q] = std::min(t_grad[q], t2 - t1);
      t_forces[q] = std::min(t_forces[q], t3 - t2);
      t_rhs[q] = std::min(t_rhs[q], t3 - t0);
    }
  const long pairs = models[0]->pair_count();
  const double ns = 1e9 / double(pairs);
  bench::Report rep(out);
  rep.line("# %s, snapshot %s: %d particles, h = %g, %ld pairs (%.1f per particle); 1 thread, ns per pair, least "
           "thread CPU time of %d rounds",
           argv[1], snap.name.c_str(), snap.n(), snap.h, pairs, double(pairs) / snap.n(), rounds);
  rep.line("%-15s %9s %9s %9s %9s", "scheme", "bin+eos", "gradient", "forces", "rhs");
  for (std::size_t q = 0; q < schemes.size(); ++q)
    rep.line("%-15s %9.2f %9.2f %9.2f %9.2f", schemes[q].name, t_bin[q] * ns, t_grad[q] * ns, t_forces[q] * ns,
             t_rhs[q] * ns);
  return 0;
}
