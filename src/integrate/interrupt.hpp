// SIGTERM and SIGINT (a batch system's time limit, Ctrl-C) end a run between
// two steps: the handler only notes the signal; the integrator sees it after
// the step, writes the checkpoint and the output of the last completed step
// and the run exits with 128 + the signal number (143, 130), as a shell
// reports a process ended by it. A second signal ends the process at once.
#pragma once

namespace csph::interrupt {

void install();
// The signal this process caught (0: none).
int caught();
const char *name(int signal);

} // namespace csph::interrupt
