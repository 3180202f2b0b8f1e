#include "io/io_error.hpp"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <vector>

#include <sys/stat.h>
#include <sys/statvfs.h>

namespace csph {

namespace {
std::string directory_of(const std::string &path)
{
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}
} // namespace

PetscErrorCode agree_failure(MPI_Comm comm, IoStatus *status)
{
  PetscFunctionBeginUser;
  int mine[2] = {status->failed ? 1 : 0, status->err}, all[2];
  PetscCallMPI(MPI_Allreduce(mine, all, 2, MPI_INT, MPI_MAX, comm));
  status->failed = all[0] != 0;
  status->err = all[1];
  PetscFunctionReturn(0);
}

std::string io_reason(int err, const std::string &path)
{
  const std::string dir = directory_of(path);
  struct stat st;
  if (stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) return "its directory '" + dir + "' no longer exists";
  if (err != 0) return std::strerror(err);
  struct statvfs vfs;
  if (statvfs(dir.c_str(), &vfs) == 0) {
    if (vfs.f_flag & ST_RDONLY) return std::strerror(EROFS);
    if (vfs.f_bavail == 0) return std::strerror(ENOSPC);
  }
  return "the HDF5 library failed without a system error (-csph_hdf5_errors shows its error stack)";
}

FileIdentity file_identity(const std::string &path)
{
  struct stat st;
  FileIdentity id;
  if (stat(path.c_str(), &st) == 0) {
    id.dev = st.st_dev;
    id.ino = st.st_ino;
  }
  return id;
}

off_t file_size(const std::string &path)
{
  struct stat st;
  return stat(path.c_str(), &st) == 0 ? st.st_size : 0;
}

bool close_hdf5_file(hid_t file)
{
  if (file < 0 || H5Iis_valid(file) <= 0) return true;
  const unsigned kinds = H5F_OBJ_DATASET | H5F_OBJ_GROUP | H5F_OBJ_DATATYPE | H5F_OBJ_ATTR | H5F_OBJ_LOCAL;
  const ssize_t n = H5Fget_obj_count(file, kinds);
  if (n > 0) {
    std::vector<hid_t> ids(n);
    const ssize_t got = H5Fget_obj_ids(file, kinds, (size_t)n, ids.data());
    for (ssize_t k = 0; k < got; ++k) {
      if (H5Iget_type(ids[k]) == H5I_ATTR) H5Aclose(ids[k]);
      else if (H5Iget_type(ids[k]) == H5I_DATATYPE) H5Tclose(ids[k]);
      else H5Oclose(ids[k]);
    }
  }
  return H5Fclose(file) >= 0;
}

bool hdf5_file_left_open() { return H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_FILE) > 0; }

void prefer_romio() { setenv("OMPI_MCA_io", "romio321", 0); }

double free_bytes(const std::string &path)
{
  struct statvfs vfs;
  if (statvfs(directory_of(path).c_str(), &vfs) != 0 || vfs.f_frsize == 0) return -1.0;
  return double(vfs.f_bavail) * double(vfs.f_frsize);
}

} // namespace csph
