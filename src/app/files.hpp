// File-name questions the option checks ask before anything is written.
#pragma once
#include <string>

#include <sys/stat.h>

namespace csph {

inline bool is_directory(const std::string &path)
{
  struct stat st;
  return stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

// The same existing file (by device and inode), or the same name.
inline bool same_file(const std::string &a, const std::string &b)
{
  struct stat sa, sb;
  if (stat(a.c_str(), &sa) == 0 && stat(b.c_str(), &sb) == 0) return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
  return a == b;
}

} // namespace csph
