#!/bin/bash
# The start-up memory estimate (src/app/memory_estimate.hpp) against the peak
# RSS measured by /usr/bin/time -v: an RZ hydro block (6 fields, 1 per h) and
# the aluminium elastic wave (strength, 10 fields, 2 per h), each at two
# sizes, on 1 rank, and the hydro block on 2 ranks (largest rank).
#
#   memory_estimate.sh CSPH_BINARY OUTPUT_DIR
set -u
BIN=${1:?usage: memory_estimate.sh CSPH_BINARY OUTPUT_DIR}
OUT=${2:?usage: memory_estimate.sh CSPH_BINARY OUTPUT_DIR}
SRC=$(cd "$(dirname "$0")/../.." && pwd)
mkdir -p "$OUT"
export OMP_NUM_THREADS=1 OMP_WAIT_POLICY=PASSIVE OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
REPORT="$OUT/memory_estimate.txt"
block() {
  echo -csph_scene uniform-block -csph_geometry rz -csph_h 1 -csph_gamma 1.6666666666666667 -csph_bodies 1 \
    -csph_body0_shape rectangle -csph_body0_lo 0,0 -csph_body0_hi "$1,$1" -csph_body0_particles_per_h 1 \
    -csph_body0_density 1 -csph_body0_energy 1
}
measure() { # label ranks args...
  local label=$1 ranks=$2
  shift 2
  local launcher=""
  [ "$ranks" -gt 1 ] && launcher="mpiexec -n $ranks"
  /usr/bin/time -v -o "$OUT/time.txt" $launcher "$BIN" "$@" -ts_max_steps 2 -ts_max_time 1e6 -csph_output "$OUT/m.h5" \
    > "$OUT/m.log" 2>&1
  local n est rss
  n=$(sed -n 's/.* \([0-9]*\) particles,.*/\1/p' "$OUT/m.log" | head -1)
  est=$(sed -n 's/^csph: memory: about \([0-9.]*\) \([GM]\)B.*/\1 \2/p' "$OUT/m.log" | awk '{print $1 * ($2 == "G" ? 1000 : 1)}')
  rss=$(sed -n 's/.*Maximum resident set size (kbytes): //p' "$OUT/time.txt")
  awk -v l="$label" -v r="$ranks" -v n="$n" -v e="$est" -v k="$rss" \
    'BEGIN { m = k * 1024 / 1e6; printf "%-34s %d rank  %8d particles  estimate %7.0f MB  peak RSS %7.0f MB  (%+.0f%%)\n", l, r, n, e, m, 100 * (e - m) / m }'
}
{
  echo "# start-up memory estimate against the measured peak RSS (/usr/bin/time -v), 2 steps, 1 thread"
  measure "rz hydro block 400 x 400, rk 2a" 1 $(block 400)
  measure "rz hydro block 800 x 800, rk 2a" 1 $(block 800)
  measure "rz hydro block 800 x 800, rk 4" 1 $(block 800) -ts_rk_type 4
  measure "elastic wave h 0.0125 (strength)" 1 -options_file "$SRC/options/elastic-wave-al.opts" -csph_h 0.0125
  measure "elastic wave h 0.00625 (strength)" 1 -options_file "$SRC/options/elastic-wave-al.opts" -csph_h 0.00625
  measure "rz hydro block 800 x 800, rk 2a" 2 $(block 800)
} | tee "$REPORT"
rm -f "$OUT/m.h5" "$OUT/m.xmf" "$OUT/time.txt" "$OUT/m.log"
echo "(written to $REPORT)"
