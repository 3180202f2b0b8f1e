// Peak memory per particle: a uniform RZ block of ~1e6 particles (1 per h),
// the model and the buffers the time integration keeps (state, rate, the
// integrator's caches and the RK2 stage vectors, each one state long), three
// right-hand side evaluations; the peak RSS of the process (getrusage) per
// particle, and the model's own buffers. The real program at this size:
// examples/bench/memory_csph.sh.
//
//   bench_memory [--n 1000000] [--pph 1] [--vectors 10] [--out FILE]
#include "bench_common.hpp"
#include "sweep_probes.hpp"

int main(int argc, char **argv)
{
  bench::Args args(argc, argv);
  const long n = long(args.num("--n", 1e6));
  const double pph = args.num("--pph", 1.0);
  const int vectors = int(args.num("--vectors", 10));
  const std::string out = args.get("--out", "bench/memory.txt");
  omp_set_num_threads(int(args.num("--threads", 1)));
  const double rss0 = bench::current_rss();
  bench::Block b = bench::make_square(csph::Geometry::rz, n, pph);
  const double np = double(b.n());
  // State-length buffers of the integration: u, f, and the integrator's and
  // PETSc's (RK2: solution, 2 stages, 2 stage rates, work; cached u and f,
  // last good state, scratch rate).
  std::vector<std::vector<double>> state(vectors, b.u);
  csph::SphModel model(b.opt, b.layout, b.materials, b.init.constants);
  std::vector<double> f(b.u.size());
  double best = 1e300;
  for (int e = 0; e < 3; ++e) {
    const double c0 = bench::cpu();
    model.rhs(b.u.data(), f.data());
    best = std::min(best, bench::cpu() - c0);
  }
  const double peak = bench::peak_rss();
  bench::Report rep(out);
  rep.line("# memory: uniform RZ block, %d particles, %.3g per h, %d fields per particle, %d state-length buffers",
           b.n(), pph, b.layout.nfields, vectors + 2);
  rep.line("pairs per particle            %10.2f", double(model.pair_count()) / np);
  rep.line("peak RSS                      %10.1f MB", peak / 1e6);
  rep.line("peak RSS per particle         %10.0f bytes (target <= 2048)", peak / np);
  rep.line("  of which before the block   %10.0f bytes", rss0 / np);
  rep.line("  state-length buffers        %10.0f bytes", (vectors + 2) * double(b.layout.nfields) * 8.0);
  rep.line("  scene set-up, constants      %10.0f bytes", double(b.layout.nfields) * 8.0 + 8.0 + 2 * 16.0);
  rep.line("  SphModel buffers            %10.0f bytes", double(bench::model_bytes(model)) / np);
  rep.line("rhs CPU time                  %10.3f s (%.0f ns per particle)", best, best / np * 1e9);
  return 0;
}
