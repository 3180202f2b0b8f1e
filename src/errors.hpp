// Errors a user can cause (bad options, unreadable files): reported as one
// line "csph: error: ..." naming the option and what is allowed, exit status 2.
#pragma once
#include <stdexcept>
#include <string>

namespace csph {

class UserError : public std::runtime_error {
public:
  explicit UserError(const std::string &what) : std::runtime_error(what) {}
};

// A run stopped by a detector (bad state, dt collapse): the message says what
// happened, where and when; the last good state has been written. Exit status 3.
class RunStopped : public std::runtime_error {
public:
  explicit RunStopped(const std::string &what) : std::runtime_error(what) {}
};

// A run ended by SIGTERM / SIGINT after the step in progress (the
// checkpoint and the output of that step written). Exit status 128 + signal.
class Interrupted : public std::runtime_error {
public:
  Interrupted(const std::string &what, int signal) : std::runtime_error(what), signal(signal) {}
  int signal;
};

// Not enough memory: refused at start-up from the estimate, or an
// allocation failed later. Exit status 5.
class MemoryError : public std::runtime_error {
public:
  explicit MemoryError(const std::string &what) : std::runtime_error(what) {}
};

} // namespace csph
