// The state of one snapshot of a csph HDF5 output (RZ gas with continuity
// density: r, z, v_r, v_z, rho, e and the masses), for the benchmarks that
// measure a saved state (bench_snapshot, bench_passes).
#pragma once
#include <stdexcept>
#include <string>
#include <vector>

#include <hdf5.h>

#include "physics/layout.hpp"
#include "physics/particles.hpp"

namespace bench {

struct SnapshotState {
  std::string name; // the snapshot's
  double h = 1.0;   // the file's
  csph::StateLayout layout = csph::StateLayout::make(csph::Geometry::rz, true, false);
  csph::ParticleConstants constants; // masses, one material, ids 0..n-1
  std::vector<double> u;             // the packed state
  int n() const { return constants.size(); }
};

namespace detail {
inline std::vector<double> read_doubles(hid_t group, const char *name)
{
  const hid_t d = H5Dopen2(group, name, H5P_DEFAULT);
  if (d < 0) throw std::runtime_error(std::string("no dataset ") + name);
  const hid_t space = H5Dget_space(d);
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  std::vector<double> v(static_cast<size_t>(n));
  H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Sclose(space);
  H5Dclose(d);
  return v;
}
inline herr_t last_name(hid_t, const char *name, const H5L_info_t *, void *out)
{
  std::string &s = *static_cast<std::string *>(out);
  if (s.empty() || std::string(name) > s) s = name;
  return 0;
}
} // namespace detail

// Snapshot `name` of the file at path (empty: the last one); throws if it cannot be read.
inline SnapshotState read_snapshot(const std::string &path, std::string name)
{
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file < 0) throw std::runtime_error("cannot open " + path);
  SnapshotState s;
  {
    const hid_t a = H5Aopen(file, "h", H5P_DEFAULT);
    H5Aread(a, H5T_NATIVE_DOUBLE, &s.h);
    H5Aclose(a);
  }
  const hid_t snaps = H5Gopen2(file, "snapshots", H5P_DEFAULT);
  if (name.empty()) H5Literate(snaps, H5_INDEX_NAME, H5_ITER_INC, nullptr, detail::last_name, &name);
  s.name = name;
  const hid_t g = H5Gopen2(snaps, name.c_str(), H5P_DEFAULT);
  using detail::read_doubles;
  const std::vector<double> r = read_doubles(g, "r"), z = read_doubles(g, "z"), vr = read_doubles(g, "v_r"),
                            vz = read_doubles(g, "v_z"), rho = read_doubles(g, "rho"), e = read_doubles(g, "e");
  s.constants.mass = read_doubles(g, "mass");
  H5Gclose(g);
  H5Gclose(snaps);
  H5Fclose(file);
  const int n = static_cast<int>(r.size());
  s.constants.material.assign(n, 0);
  for (int i = 0; i < n; ++i) s.constants.id.push_back(i);
  const csph::StateLayout &L = s.layout;
  s.u.assign(size_t(L.nfields) * n, 0.0);
  for (int i = 0; i < n; ++i) {
    double *ui = &s.u[size_t(L.nfields) * i];
    ui[L.pos] = r[i];
    ui[L.pos + 1] = z[i];
    ui[L.vel] = vr[i];
    ui[L.vel + 1] = vz[i];
    ui[L.rho] = rho[i];
    ui[L.e] = e[i];
  }
  return s;
}

} // namespace bench
