// I/O failures of a run (a full disk, an I/O error, a vanished directory, a
// file replaced under the run, a read-only file system): reported as one line
// "csph: error: OPERATION 'FILE': REASON ...", exit status 4 (README, "Exit
// status"). Whatever was half written is removed first; what was written
// before stays whole (earlier snapshots, the previous checkpoint).
//
// Collective writes fail on one rank or on all: every failure is agreed
// between the ranks (agree_failure) before anyone acts on it, so every rank
// throws the same IoError and none is left waiting in a collective call.
#pragma once
#include <cerrno>
#include <stdexcept>
#include <string>

#include <sys/types.h>

#include <hdf5.h>
#include <petscsys.h>

namespace csph {

class IoError : public std::runtime_error {
public:
  explicit IoError(const std::string &what) : std::runtime_error(what) {}
};

// A failure seen on this rank: the errno of the failing call (0 when the
// library did not set one).
struct IoStatus {
  bool failed = false;
  int err = 0;
  // Records the first failure: `ok` false with the errno of that moment.
  void note(bool ok)
  {
    if (!ok && !failed) {
      failed = true;
      err = errno;
    }
  }
};

// Combines the ranks' statuses (collective): failed on every rank when it
// failed on any, with the largest errno seen.
PetscErrorCode agree_failure(MPI_Comm comm, IoStatus *status);

// The system's reason for a failure on `path`: strerror(err), or when the
// library left no errno, what the file system says now (the directory gone,
// no space left, mounted read-only), or that the HDF5 library failed.
std::string io_reason(int err, const std::string &path);

// The identity of an existing file (device, inode); {0, 0} when there is none.
struct FileIdentity {
  dev_t dev = 0;
  ino_t ino = 0;
  bool operator==(const FileIdentity &o) const { return dev == o.dev && ino == o.ino; }
};
FileIdentity file_identity(const std::string &path);
// The size of an existing file, or 0.
off_t file_size(const std::string &path);

// Closes an HDF5 file after a failure: first every object of it a failed
// library call left open (with the MPI-IO driver the file stays open while
// any is, and an open file crashes the HDF5 library at exit), then the file.
// False when the file could not be closed.
bool close_hdf5_file(hid_t file);

// True when an HDF5 file is still open: only after a failure HDF5 could not
// close it from (a full disk: it cannot write the file's metadata). The
// HDF5 library would crash closing it again in MPI_Finalize, so the caller
// exits without finalizing.
bool hdf5_file_left_open();

// Before MPI_Init: Open MPI's MPI-IO is ROMIO unless the user chose
// (OMPI_MCA_io). Its default, ompio, prints a line of its own for every
// failed write and leaves errno to chance; ROMIO keeps errno and reports
// the system's error through its MPI error class.
void prefer_romio();

// Free bytes for an unprivileged writer in the directory of `path`, or -1
// when the file system does not say.
double free_bytes(const std::string &path);

} // namespace csph
