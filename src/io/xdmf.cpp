#include "io/xdmf.hpp"

#include <cstdio>

namespace csph {

std::vector<double> xdmf_vectors(const StateLayout &L, const NaturalSlice &slice, int offset)
{
  const int n = slice.part->count;
  std::vector<double> out(std::size_t(3) * n, 0.0);
  for (int i = 0; i < n; ++i)
    for (int d = 0; d < L.dim; ++d) out[std::size_t(3) * i + d] = slice.u[std::size_t(L.nfields) * i + offset + d];
  return out;
}

// The component order ParaView gives 6-component arrays (XX, YY, ZZ, XY,
// YZ, XZ; the Xdmf3 reader passes them through unchanged) with x = r,
// y = z, z = theta: s_tt = -(s_rr + s_zz) (the deviator is traceless); the
// r-theta and z-theta components vanish by axisymmetry.
std::vector<double> xdmf_stress6(const StateLayout &L, const NaturalSlice &slice)
{
  const int n = slice.part->count;
  std::vector<double> out(std::size_t(6) * n, 0.0);
  for (int i = 0; i < n; ++i) {
    const double *p = slice.u + std::size_t(L.nfields) * i;
    double *s = &out[std::size_t(6) * i];
    s[0] = p[L.s_rr];
    s[1] = p[L.s_zz];
    s[2] = -(p[L.s_rr] + p[L.s_zz]);
    s[3] = p[L.s_rz];
  }
  return out;
}

std::string xdmf_connectivity_path(PetscInt n) { return "/xdmf/polyvertex_" + std::to_string(n); }

void xdmf_index_names(const std::string &h5_path, std::string *xmf, std::string *h5_name)
{
  const auto dot = h5_path.rfind(".h5");
  *xmf = (dot != std::string::npos ? h5_path.substr(0, dot) : h5_path) + ".xmf";
  const auto slash = h5_path.find_last_of('/');
  *h5_name = slash == std::string::npos ? h5_path : h5_path.substr(slash + 1);
}

namespace {
// An HDF5 data item: `dims` ("N" or "N 3"), number type, bytes per value.
std::string data_item(const std::string &dims, const char *type, std::size_t precision, const std::string &where)
{
  return "<DataItem Dimensions=\"" + dims + "\" NumberType=\"" + type + "\" Precision=\"" + std::to_string(precision) +
         "\" Format=\"HDF\">" + where + "</DataItem>";
}
} // namespace

std::string xdmf_grid(const std::string &h5_name, const XdmfStep &e, const XdmfFields &fields)
{
  char group[64], time[32];
  std::snprintf(group, sizeof group, "/snapshots/%08d/", (int)e.step);
  std::snprintf(time, sizeof time, "%.17g", e.t);
  const std::string n = std::to_string(e.n), in = h5_name + ":" + group;
  std::string f;
  auto attribute = [&](const std::string &name, const char *kind, const std::string &item) {
    f += "    <Attribute Name=\"" + name + "\" AttributeType=\"" + kind + "\" Center=\"Node\">\n     " + item +
         "\n    </Attribute>\n";
  };
  f += "   <Grid Name=\"step" + std::to_string(e.step) + "\" GridType=\"Uniform\">\n";
  f += "    <Time Value=\"" + std::string(time) + "\"/>\n";
  f += "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" + n + "\" NodesPerElement=\"1\">\n     " +
       data_item(n + " 1", "Int", sizeof(int), h5_name + ":" + xdmf_connectivity_path(e.n)) + "\n    </Topology>\n";
  f += "    <Geometry GeometryType=\"XYZ\">\n     " + data_item(n + " 3", "Float", 8, in + "points") + "\n    </Geometry>\n";
  attribute("velocity", "Vector", data_item(n + " 3", "Float", 8, in + "velocity"));
  if (fields.stress) attribute("deviatoric_stress", "Tensor6", data_item(n + " 6", "Float", 8, in + "deviatoric_stress"));
  for (const std::string &name : fields.scalars) attribute(name, "Scalar", data_item(n, "Float", 8, in + name));
  for (const char *name : {"material", "id"}) attribute(name, "Scalar", data_item(n, "Int", sizeof(int), in + name));
  f += "   </Grid>\n";
  return f;
}

std::string xdmf_index(const std::string &grids)
{
  return "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
         "  <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n" +
         grids + "  </Grid>\n </Domain>\n</Xdmf>\n";
}

} // namespace csph
