// Right-hand side cost on a state read from a csph HDF5 output (RZ gas
// with continuity density, e.g. the spherical Noh at t = 60, whose
// compressed core holds most of the pairs): ns per pair of the sweep's
// parts (search, kernel, interaction) and of the whole evaluation, pairs
// per particle, on 1 thread and on --threads; and the balance of the MPI
// ranks' slabs (integrate/distribution.hpp) for --parts ranks: each one's
// particles held (share + halo), pairs and right-hand side CPU time,
// measured one after the other in this one process (so that other work on
// the machine does not enter the ratio).
//
//   bench_snapshot FILE.h5 [--snapshot NAME] [--alpha 2.5] [--beta 2.5]
//                  [--gamma 1.6666666666666667] [--g1 0] [--g2 0] [--av-limiter none|vanleer|minmod]
//                  [--repeats 5] [--threads 2] [--parts 2] [--out FILE]
// Without --snapshot: the last one. h and the geometry (rz) come from the file.
// With a limiter the `gradient` column is the velocity-gradient pass (its
// own sweep: search, kernel and moments), included in `rhs`, not in `sweep`.
#include "bench_common.hpp"
#include "snapshot_state.hpp"
#include "sweep_probes.hpp"
#include "domain/slabs.hpp"

int main(int argc, char **argv)
{
  if (argc < 2) {
    std::cerr << "usage: bench_snapshot FILE.h5 [--snapshot NAME] [--threads 2] [--repeats 5] [--out FILE]\n";
    return 2;
  }
  bench::Args args(argc - 1, argv + 1);
  const std::string path = argv[1];
  const int repeats = int(args.num("--repeats", 5));
  const int threads = int(args.num("--threads", 2));
  const std::string out = args.get("--out", "bench/snapshot.txt");

  bench::SnapshotState snap;
  try {
    snap = bench::read_snapshot(path, args.get("--snapshot", ""));
  } catch (const std::exception &e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
  const std::string &name = snap.name;
  const double h = snap.h;
  const int n = snap.n();
  const csph::StateLayout L = snap.layout;
  csph::PhysicsOptions opt;
  opt.geometry = csph::Geometry::rz;
  opt.h = h;
  opt.alpha = args.num("--alpha", 2.5);
  opt.beta = args.num("--beta", 2.5);
  opt.g1 = args.num("--g1", 0.0);
  opt.g2 = args.num("--g2", 0.0);
  const std::string limiter = args.get("--av-limiter", "none");
  opt.av_limiter = limiter == "vanleer"  ? csph::PhysicsOptions::Limiter::vanleer
                   : limiter == "minmod" ? csph::PhysicsOptions::Limiter::minmod
                                         : csph::PhysicsOptions::Limiter::none;
  csph::Material gas = bench::gas();
  gas.gas.gamma = args.num("--gamma", 5.0 / 3.0);
  const csph::ParticleConstants &c = snap.constants;
  std::vector<double> u = snap.u, f(u.size());
  bench::Report rep(out);
  rep.line("# %s, snapshot %s: %d particles, h = %g, RZ gas, alpha %g beta %g g1 %g g2 %g limiter %s, best of %d",
           path.c_str(), name.c_str(), n, h, opt.alpha, opt.beta, opt.g1, opt.g2, limiter.c_str(), repeats);
  rep.line("%-8s %10s %8s %8s %8s %8s %8s %8s %8s %10s", "threads", "pairs", "pairs/p", "search", "kernel", "interact",
           "sweep", "gradient", "rhs", "rhs_wall");
  for (int t : {1, threads}) {
    omp_set_num_threads(t);
    csph::SphModel model(opt, L, {gas}, c);
    model.rhs(u.data(), f.data());
    double best = 1e300, best_wall = 1e300;
    for (int k = 0; k < repeats; ++k) {
      const double c0 = bench::cpu(), w0 = bench::wall();
      model.rhs(u.data(), f.data());
      best = std::min(best, bench::cpu() - c0);
      best_wall = std::min(best_wall, bench::wall() - w0);
    }
    const bench::SweepCost s = bench::measure_sweep(model, repeats);
    const double ns = 1e9 / double(s.pairs);
    rep.line("%-8d %10ld %8.2f %8.2f %8.2f %8.2f %8.2f %8.2f %8.2f %10.2f  (ns per pair; CPU time, rhs_wall: wall)",
             t, s.pairs, double(s.pairs) / n, s.search * ns, (s.kernel - s.search) * ns, (s.full - s.kernel) * ns,
             s.full * ns, s.gradient * ns, best * ns, best_wall * ns);
    if (t == threads) break;
  }
  // The slabs of R ranks as the distribution places them (equal work per
  // slab from the rows' pair work), each rank's share + halo evaluated on
  // its own, one after the other (so that other work on the machine does
  // not enter the ratio).
  const int parts = int(args.num("--parts", 2));
  omp_set_num_threads(1);
  csph::SphModel whole(opt, L, {gas}, c);
  csph::SphModel::Domain frame;
  csph::Slabs slabs(L, whole.boundaries());
  slabs.point_bounds(u.data(), n, frame.frame.lo, frame.frame.hi);
  whole.choose_cell_axes(u.data(), n);
  slabs.set_frame(frame.frame, whole.cell_axes());
  whole.set_domain(frame); // the whole as one share of its own frame
  whole.rhs(u.data(), f.data());
  std::vector<double> work(std::size_t(slabs.rows()(frame.frame.hi[slabs.slow_axis()]) + 1), 0.0);
  csph::add_row_costs(whole, slabs.rows(), 0.0, 1.0, work);
  const std::vector<double> bounds = csph::slab_bounds(slabs.rows(), work, 1.0, std::vector<double>(parts, 1.0 / parts));
  std::vector<int> offset, need;
  slabs.halo_parts(u.data(), n, bounds, 0, offset, need);
  rep.line("# slabs of %d ranks (1 thread): particles held (share + halo), computed, pairs, rhs CPU time; best of %d", parts, repeats);
  rep.line("%-8s %10s %10s %10s %10s", "slab", "held", "computed", "pairs", "rhs_s");
  double slowest = 0.0, total = 0.0;
  for (int part = 0; part < parts; ++part) {
    csph::ParticleConstants pc;
    std::vector<double> up;
    for (int i = 0; i < n; ++i)
      if (std::find(need.begin() + offset[i], need.begin() + offset[i + 1], part) != need.begin() + offset[i + 1]) {
        pc.mass.push_back(c.mass[i]);
        pc.material.push_back(c.material[i]);
        pc.id.push_back(c.id[i]);
        up.insert(up.end(), u.begin() + std::size_t(L.nfields) * i, u.begin() + std::size_t(L.nfields) * (i + 1));
      }
    const std::size_t held = pc.mass.size();
    csph::SphModel model(opt, L, {gas}, std::move(pc));
    model.set_cell_axes(whole.cell_axes());
    csph::SphModel::Domain d = frame;
    d.share_begin = bounds[part];
    d.share_end = bounds[part + 1];
    model.set_domain(d);
    std::vector<double> fp(up.size());
    model.rhs(up.data(), fp.data());
    double best = 1e300;
    for (int k = 0; k < repeats; ++k) {
      const double c0 = bench::cpu();
      model.rhs(up.data(), fp.data());
      best = std::min(best, bench::cpu() - c0);
    }
    slowest = std::max(slowest, best);
    total += best;
    rep.line("%-8d %10zu %10zu %10ld %10.4f", part, held, model.computed().size(), model.pair_count(), best);
  }
  rep.line("# imbalance: slowest share / mean = %.3f", slowest / (total / parts));
  return 0;
}
