// Shared helpers of the benchmarks (examples/bench): a uniform lattice block
// in a chosen geometry with a disordered velocity field, wall / CPU clocks,
// peak RSS, and writing the results both to stdout and to a file.
#pragma once
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <sys/resource.h>
#include <sys/stat.h>
#include <omp.h>

#include "physics/layout.hpp"
#include "physics/material.hpp"
#include "physics/sph_model.hpp"
#include "scene/scene.hpp"

namespace bench {

inline double wall()
{
  using clock = std::chrono::steady_clock;
  return std::chrono::duration<double>(clock::now().time_since_epoch()).count();
}

// CPU time of the process (all threads), seconds.
inline double cpu()
{
  rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_utime.tv_sec + 1e-6 * ru.ru_utime.tv_usec + ru.ru_stime.tv_sec + 1e-6 * ru.ru_stime.tv_usec;
}

// Peak resident set size of the process, bytes.
inline double peak_rss()
{
  rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  return 1024.0 * double(ru.ru_maxrss);
}

// Current resident set size, bytes (from /proc/self/statm).
inline double current_rss()
{
  std::ifstream f("/proc/self/statm");
  long pages = 0, resident = 0;
  f >> pages >> resident;
  return double(resident) * 4096.0;
}

struct Args {
  std::vector<std::string> a;
  Args(int argc, char **argv) : a(argv + 1, argv + argc) {}
  std::string get(const std::string &key, const std::string &def) const
  {
    for (size_t i = 0; i + 1 < a.size(); ++i)
      if (a[i] == key) return a[i + 1];
    return def;
  }
  double num(const std::string &key, double def) const { return std::atof(get(key, std::to_string(def)).c_str()); }
  bool flag(const std::string &key) const { return std::find(a.begin(), a.end(), key) != a.end(); }
};

inline csph::Material gas()
{
  csph::Material m;
  m.name = "gas";
  m.eos = csph::EosKind::ideal_gas;
  m.gas.gamma = 5.0 / 3.0;
  return m;
}

struct Block {
  csph::StateLayout layout;
  csph::PhysicsOptions opt;
  std::vector<csph::Material> materials;
  csph::InitialParticles init;
  std::vector<double> u;
  int n() const { return init.constants.size(); }
};

// A rectangle of lattice particles, [r0, r0 + width] x [0, height] (in RZ:
// tori; planar2d: the same points as a 2D Cartesian lattice), h = 1, pph
// particles per h, gamma = 5/3 gas at unit density and energy; velocities
// random (seeded) of size `speed`, so that about half the pairs approach
// (the viscosity is active for them). Alpha = beta = 2.5 as in the Noh runs.
inline Block make_block(csph::Geometry g, double width, double height, double pph, double r0 = 0.0,
                        double speed = 0.3, unsigned seed = 1)
{
  Block b;
  b.layout = csph::StateLayout::make(g, true, false);
  b.opt.geometry = g;
  b.opt.h = 1.0;
  b.opt.alpha = 2.5;
  b.opt.beta = 2.5;
  b.materials = {gas()};
  csph::Body body;
  body.shape = "rectangle";
  body.material = "gas";
  body.particles_per_h = pph;
  body.density = 1.0;
  body.energy = 1.0;
  body.lo = {r0, 0.0};
  body.hi = {r0 + width, height};
  b.init = csph::make_particles({body}, b.layout, b.opt.h, {"gas"}, b.opt);
  b.u = b.init.state;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const csph::StateLayout &L = b.layout;
  for (int i = 0; i < b.n(); ++i)
    for (int d = 0; d < L.dim; ++d) b.u[size_t(L.nfields) * i + L.vel + d] = speed * U(rng);
  return b;
}

// A square block of about n particles (pph per h, h = 1).
inline Block make_square(csph::Geometry g, long n, double pph, double r0 = 0.0)
{
  const double side = std::sqrt(double(n)) / pph;
  return make_block(g, side, side, pph, r0);
}

// Results: printed and appended to a file (created with its directory).
class Report {
public:
  explicit Report(const std::string &path) : path_(path) {}
  template <class... T> void line(const char *fmt, T... v)
  {
    char buf[1024];
    std::snprintf(buf, sizeof buf, fmt, v...);
    std::cout << buf << "\n" << std::flush;
    text_ << buf << "\n";
  }
  ~Report()
  {
    const auto slash = path_.rfind('/');
    if (slash != std::string::npos) {
      std::string dir = path_.substr(0, slash);
      std::string cmd = "mkdir -p '" + dir + "'";
      if (std::system(cmd.c_str()) != 0) std::cerr << "cannot create " << dir << "\n";
    }
    std::ofstream f(path_);
    f << text_.str();
    std::cout << "(written to " << path_ << ")\n";
  }

private:
  std::string path_;
  std::ostringstream text_;
};

} // namespace bench
