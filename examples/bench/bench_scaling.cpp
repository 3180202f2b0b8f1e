// Scaling: time per particle per right-hand side evaluation for a uniform
// RZ block (square lattice, 1 particle per h, cutoff 3h, random velocities)
// from 1e3 to 1e6 particles. The time per particle-step of the default
// time scheme (RK2: two evaluations per step) is twice the per-evaluation
// number. CPU time of the process, best of the evaluations at each size
// (robust on a loaded machine when single-threaded), and wall time.
//
//   bench_scaling [--sizes 1000,3000,...,1000000] [--pph 1] [--threads 1]
//                 [--budget 6] [--rounds 3] [--aspect 1] [--out FILE]
// --budget: seconds of evaluations per size (at least one per round),
// --rounds: passes over all sizes (the best evaluation of each size counts).
#include <memory>

#include "bench_common.hpp"

int main(int argc, char **argv)
{
  bench::Args args(argc, argv);
  const std::string sizes_arg = args.get("--sizes", "1000,3000,10000,30000,100000,300000,1000000");
  const double pph = args.num("--pph", 1.0);
  const int threads = int(args.num("--threads", 1));
  const double budget = args.num("--budget", 6.0);
  const std::string out = args.get("--out", "bench/scaling.txt");
  omp_set_num_threads(threads);
  std::vector<long> sizes;
  {
    std::stringstream ss(sizes_arg);
    std::string item;
    while (std::getline(ss, item, ',')) sizes.push_back(std::atol(item.c_str()));
  }
  const int rounds = int(args.num("--rounds", 3));
  bench::Report rep(out);
  rep.line("# scaling: uniform RZ block (r in [0, L], z in [0, L]), %.3g particles per h, cutoff 3h, %d thread(s)",
           pph, threads);
  rep.line("# per right-hand side evaluation; a particle-step (RK2) is two evaluations; best over %d rounds", rounds);
  rep.line("# interleaving the sizes (a shared machine's load drifts)");
  rep.line("%9s %8s %6s %12s %12s %12s", "particles", "pairs/p", "evals", "ns/particle", "ns/pair", "wall ns/p");
  struct Size {
    bench::Block b;
    std::unique_ptr<csph::SphModel> model;
    std::vector<double> f;
    int evals = 0;
    double best = 1e300, best_wall = 1e300, first = 0;
  };
  std::vector<Size> runs;
  for (long n : sizes) {
    Size z;
    const double aspect = args.num("--aspect", 1.0); // block height / width
    z.b = aspect == 1.0 ? bench::make_square(csph::Geometry::rz, n, pph)
                        : bench::make_block(csph::Geometry::rz, std::sqrt(n / aspect) / pph,
                                            std::sqrt(n * aspect) / pph, pph);
    z.model = std::make_unique<csph::SphModel>(z.b.opt, z.b.layout, z.b.materials, z.b.init.constants);
    z.f.resize(z.b.u.size());
    const double t0 = bench::cpu();
    z.model->rhs(z.b.u.data(), z.f.data()); // warm-up (allocations)
    z.first = bench::cpu() - t0;
    runs.push_back(std::move(z));
  }
  for (int round = 0; round < rounds; ++round)
    for (Size &z : runs) {
      const int evals = std::max(1, std::min(100, int(budget / rounds / std::max(z.first, 1e-6))));
      for (int e = 0; e < evals; ++e) {
        const double c0 = bench::cpu(), w0 = bench::wall();
        z.model->rhs(z.b.u.data(), z.f.data());
        z.best = std::min(z.best, bench::cpu() - c0);
        z.best_wall = std::min(z.best_wall, bench::wall() - w0);
      }
      z.evals += evals;
    }
  double ref = 0.0;
  std::vector<std::pair<long, double>> results;
  for (const Size &z : runs) {
    const double np = double(z.b.n());
    const double per = z.best / np * 1e9;
    if (z.b.n() >= 9000 && ref == 0.0) ref = per;
    results.emplace_back(z.b.n(), per);
    rep.line("%9d %8.2f %6d %12.1f %12.2f %12.1f", z.b.n(), double(z.model->pair_count()) / np, z.evals, per,
             z.best / double(z.model->pair_count()) * 1e9, z.best_wall / np * 1e9);
  }
  if (ref > 0.0) {
    double lo = 1e300, hi = 0.0;
    for (const auto &r : results)
      if (r.first >= 10000) {
        lo = std::min(lo, r.second / ref);
        hi = std::max(hi, r.second / ref);
      }
    rep.line("time per particle relative to ~1e4 particles, over 1e4 .. %ld: %.3f .. %.3f (target within 0.75 .. 1.25)",
             results.back().first, lo, hi);
  }
  return 0;
}
