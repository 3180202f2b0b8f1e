# Sourced by the study scripts (run from the repository root): sets $bin to
# the csph binary -- $CSPH_BIN, else build/csph, built by examples/setup.sh
# if it is missing -- and lets mpiexec run as root.
bin=${CSPH_BIN:-build/csph}
if [ ! -x "$bin" ]; then
  bash examples/setup.sh
  bin=build/csph
fi
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
