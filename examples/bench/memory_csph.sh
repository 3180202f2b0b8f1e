#!/bin/bash
# Peak memory of the real program per particle: a uniform RZ block of
# N x N tori (1 per h, h = 1; N = 1000 by default: 1e6 particles) run for 2
# time steps, peak RSS from /usr/bin/time (with CSPH_BENCH_RANKS=R > 1 the
# run is on R MPI ranks and the figure is the largest rank's: every rank
# holds its slab and halo, see README "Threads, MPI ranks, clusters").
#
#   memory_csph.sh CSPH_BINARY OUTPUT_DIR [N]
set -u
BIN=${1:?usage: memory_csph.sh CSPH_BINARY OUTPUT_DIR [N]}
OUT=${2:?usage: memory_csph.sh CSPH_BINARY OUTPUT_DIR [N]}
N=${3:-1000}
mkdir -p "$OUT"
REPORT="$OUT/memory_csph.txt"
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-PASSIVE} OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
log="$OUT/memory_csph.log"
RANKS=${CSPH_BENCH_RANKS:-1}
launcher=""
[ "$RANKS" -gt 1 ] && launcher="mpiexec -n $RANKS"
/usr/bin/time -f "%e %M" -o "$OUT/memory_csph.time" $launcher "$BIN" -csph_scene uniform-block -csph_geometry rz -csph_h 1 \
  -csph_gamma 1.6666666666666667 -csph_bodies 1 -csph_body0_shape rectangle -csph_body0_lo 0,0 \
  -csph_body0_hi "$N,$N" -csph_body0_particles_per_h 1 -csph_body0_density 1 -csph_body0_energy 1 \
  -ts_max_steps 2 -ts_max_time 1e6 -csph_threads "${CSPH_BENCH_THREADS:-1}" -csph_output "$OUT/memory_csph.h5" \
  -log_view > "$log" 2>&1
status=$?
read -r wall rss_kb < "$OUT/memory_csph.time"
n=$(sed -n 's/.* \([0-9]*\) particles,.*/\1/p' "$log" | head -1)
{
  echo "# peak memory of csph: uniform RZ block ${N} x ${N} (1 per h), 2 steps, $RANKS rank(s) (largest rank), exit status $status"
  awk -v kb="$rss_kb" -v n="$n" -v w="$wall" 'BEGIN {
    printf "particles              %10d\n", n
    printf "peak RSS               %10.1f MB\n", kb * 1024 / 1e6
    printf "peak RSS per particle  %10.0f bytes (target <= 2048)\n", kb * 1024 / n
    printf "wall time              %10.1f s\n", w }'
} > "$REPORT"
rm -f "$OUT/memory_csph.h5" "$OUT/memory_csph.xmf"
cat "$REPORT"
echo "(written to $REPORT)"
