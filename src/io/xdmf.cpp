#include "io/xdmf.hpp"

#include <cstdio>
#include <fstream>

#include <petscis.h>
#include <petscvec.h>
#include <petscviewerhdf5.h>

namespace csph {

namespace {
// Writes `values` (this rank's n x bs block, row-major) as the dataset
// `name` of global shape N x bs in the viewer's current group.
PetscErrorCode write_block(PetscViewer viewer, MPI_Comm comm, const char *name, const std::vector<double> &values, PetscInt bs)
{
  PetscFunctionBeginUser;
  Vec v;
  PetscCall(VecCreate(comm, &v));
  PetscCall(VecSetSizes(v, (PetscInt)values.size(), PETSC_DETERMINE));
  PetscCall(VecSetBlockSize(v, bs));
  PetscCall(VecSetType(v, VECMPI));
  PetscScalar *a;
  PetscCall(VecGetArray(v, &a));
  for (std::size_t i = 0; i < values.size(); ++i) a[i] = values[i];
  PetscCall(VecRestoreArray(v, &a));
  PetscCall(PetscObjectSetName((PetscObject)v, name));
  PetscCall(VecView(v, viewer));
  PetscCall(VecDestroy(&v));
  PetscFunctionReturn(0);
}

// The n x 3 block of a state vector quantity starting at `offset` (the
// position or the velocity), its missing components zero.
std::vector<double> padded_vectors(const StateLayout &L, const NaturalSlice &slice, int offset)
{
  const int n = slice.part->count;
  std::vector<double> out(std::size_t(3) * n, 0.0);
  for (int i = 0; i < n; ++i)
    for (int d = 0; d < L.dim; ++d) out[std::size_t(3) * i + d] = slice.u[std::size_t(L.nfields) * i + offset + d];
  return out;
}

// The deviatoric stress as an XDMF Tensor6 in the component order ParaView
// gives 6-component arrays (XX, YY, ZZ, XY, YZ, XZ; the Xdmf3 reader passes
// them through unchanged) with x = r, y = z, z = theta: s_tt = -(s_rr +
// s_zz) (the deviator is traceless); the r-theta and z-theta components
// vanish by axisymmetry.
std::vector<double> stress_tensor6(const StateLayout &L, const NaturalSlice &slice)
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

std::string connectivity_name(PetscInt n) { return "polyvertex_" + std::to_string(n); }

// 0 .. N-1 as the dataset /xdmf/polyvertex_N (N x 1, as PETSc writes an
// index set: N cells of one node): Polyvertex cell k is particle k. Shared
// by all snapshots of N particles, written once per file.
PetscErrorCode write_connectivity(PetscViewer viewer, MPI_Comm comm, const Partition &part)
{
  PetscFunctionBeginUser;
  const std::string name = connectivity_name(part.total);
  PetscBool has = PETSC_FALSE;
  PetscCall(PetscViewerHDF5HasDataset(viewer, ("/xdmf/" + name).c_str(), &has));
  if (has) PetscFunctionReturn(0);
  std::vector<PetscInt> k(part.count);
  for (int i = 0; i < part.count; ++i) k[i] = part.first + i;
  IS general;
  PetscCall(ISCreateGeneral(comm, part.count, k.data(), PETSC_COPY_VALUES, &general));
  PetscCall(PetscObjectSetName((PetscObject)general, name.c_str()));
  PetscCall(PetscViewerHDF5PushGroup(viewer, "/xdmf"));
  PetscCall(ISView(general, viewer));
  PetscCall(PetscViewerHDF5PopGroup(viewer));
  PetscCall(ISDestroy(&general));
  PetscFunctionReturn(0);
}
} // namespace

PetscErrorCode write_xdmf_arrays(PetscViewer viewer, MPI_Comm comm, const StateLayout &L, const NaturalSlice &slice)
{
  PetscFunctionBeginUser;
  PetscCall(write_block(viewer, comm, "points", padded_vectors(L, slice, L.pos), 3));
  PetscCall(write_block(viewer, comm, "velocity", padded_vectors(L, slice, L.vel), 3));
  if (L.strength) PetscCall(write_block(viewer, comm, "deviatoric_stress", stress_tensor6(L, slice), 6));
  PetscCall(write_connectivity(viewer, comm, *slice.part));
  PetscFunctionReturn(0);
}

namespace {
// The .xmf's name beside the .h5 file, and the .h5's name relative to the
// .xmf's folder (the same folder, so its bare name: the pair can be moved).
void index_names(const std::string &h5_path, std::string *xmf, std::string *h5_name)
{
  const auto dot = h5_path.rfind(".h5");
  *xmf = (dot != std::string::npos ? h5_path.substr(0, dot) : h5_path) + ".xmf";
  const auto slash = h5_path.find_last_of('/');
  *h5_name = slash == std::string::npos ? h5_path : h5_path.substr(slash + 1);
}

// An HDF5 data item: `dims` ("N" or "N 3"), number type, bytes per value.
std::string data_item(const std::string &dims, const char *type, std::size_t precision, const std::string &where)
{
  return "<DataItem Dimensions=\"" + dims + "\" NumberType=\"" + type + "\" Precision=\"" + std::to_string(precision) +
         "\" Format=\"HDF\">" + where + "</DataItem>";
}

void write_grid(std::ostream &f, const std::string &h5_name, const XdmfStep &e, const XdmfFields &fields)
{
  char group[64], time[32];
  std::snprintf(group, sizeof group, "/snapshots/%08d/", (int)e.step);
  std::snprintf(time, sizeof time, "%.17g", e.t);
  const std::string n = std::to_string(e.n), in = h5_name + ":" + group;
  auto attribute = [&](const std::string &name, const char *kind, const std::string &item) {
    f << "    <Attribute Name=\"" << name << "\" AttributeType=\"" << kind << "\" Center=\"Node\">\n     " << item
      << "\n    </Attribute>\n";
  };
  f << "   <Grid Name=\"step" << e.step << "\" GridType=\"Uniform\">\n"
    << "    <Time Value=\"" << time << "\"/>\n"
    << "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n << "\" NodesPerElement=\"1\">\n     "
    << data_item(n + " 1", "Int", sizeof(PetscInt), h5_name + ":/xdmf/" + connectivity_name(e.n)) << "\n    </Topology>\n"
    << "    <Geometry GeometryType=\"XYZ\">\n     " << data_item(n + " 3", "Float", 8, in + "points")
    << "\n    </Geometry>\n";
  attribute("velocity", "Vector", data_item(n + " 3", "Float", 8, in + "velocity"));
  if (fields.stress) attribute("deviatoric_stress", "Tensor6", data_item(n + " 6", "Float", 8, in + "deviatoric_stress"));
  for (const std::string &name : fields.scalars) attribute(name, "Scalar", data_item(n, "Float", 8, in + name));
  for (const char *name : {"material", "id"}) attribute(name, "Scalar", data_item(n, "Int", sizeof(int), in + name));
  f << "   </Grid>\n";
}
} // namespace

PetscErrorCode write_xdmf_index(MPI_Comm comm, const std::string &h5_path, const std::vector<XdmfStep> &steps,
                                const XdmfFields &fields)
{
  PetscFunctionBeginUser;
  PetscMPIInt rank;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  if (rank != 0) PetscFunctionReturn(0);
  std::string xmf, h5_name;
  index_names(h5_path, &xmf, &h5_name);
  std::ofstream f(xmf);
  f << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
    << "  <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const XdmfStep &e : steps) write_grid(f, h5_name, e, fields);
  f << "  </Grid>\n </Domain>\n</Xdmf>\n";
  PetscFunctionReturn(0);
}

} // namespace csph
