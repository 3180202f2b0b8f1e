#include "integrate/interrupt.hpp"

#include <csignal>

namespace csph::interrupt {

namespace {

volatile std::sig_atomic_t g_caught = 0;

extern "C" void on_signal(int signal)
{
  if (g_caught) { // the second: do what the signal does
    std::signal(signal, SIG_DFL);
    std::raise(signal);
    return;
  }
  g_caught = signal;
}

} // namespace

void install()
{
  // After PetscInitialize, whose own handler would print a trace and abort.
  struct sigaction sa = {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGINT, &sa, nullptr);
}

int caught() { return g_caught; }

const char *name(int signal) { return signal == SIGTERM ? "SIGTERM" : signal == SIGINT ? "SIGINT" : "a signal"; }

} // namespace csph::interrupt
