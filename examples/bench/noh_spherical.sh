#!/bin/bash
# Spherical Noh implosion (options/noh-spherical-rz.opts) on 1 rank x 1
# thread, 1 rank x 2 threads and 2 MPI ranks x 1 thread: wall time, steps,
# particle-steps per second, the speed-up over the first configuration,
# and the -log_view profile (events NeighbourSearch, PairKernel,
# EOSStrength, VelocityGradient, ForcesRates, HaloExchange, HaloGraph, RatesExchange, Migration,
# RHSEval) of each
# run. Also the CPU time and the CPU share the run got ((user + sys) / wall
# / cores used: below 1 means the machine was busy with other work, which
# bounds any speed-up). The runs' outputs are compared: every configuration
# must write the same bits as the first (column "same").
#
#   noh_spherical.sh CSPH_BINARY OUTPUT_DIR [h] [t_end]
# Default h = 1.4 to t = 60 (~20 s per run on 1 thread); the paper's finer
# run h = 0.7 to t = 60 with CSPH_BENCH_FULL=1 (or give h and t_end).
# CSPH_BENCH_CONFIGS="1x1 1x2 2x1" chooses the ranks x threads; CSPH_BENCH_OPTS adds options
# (e.g. "-csph_scheme paper1993": the paper's scheme; the default is the limited one).
set -u
BIN=${1:?usage: noh_spherical.sh CSPH_BINARY OUTPUT_DIR [h] [t_end]}
OUT=${2:?usage: noh_spherical.sh CSPH_BINARY OUTPUT_DIR [h] [t_end]}
SRC=$(cd "$(dirname "$0")/../.." && pwd)
if [ "${CSPH_BENCH_FULL:-0}" = 1 ]; then H_DEFAULT=0.7; else H_DEFAULT=1.4; fi
H=${3:-$H_DEFAULT}
TEND=${4:-60}
CONFIGS=${CSPH_BENCH_CONFIGS:-"1x1 1x2 2x1"}
mkdir -p "$OUT"
REPORT="$OUT/noh_spherical.txt"
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-PASSIVE} OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
{
  echo "# spherical Noh, options/noh-spherical-rz.opts ${CSPH_BENCH_OPTS:-}, h = $H, t = 0 .. $TEND, OMP_WAIT_POLICY=$OMP_WAIT_POLICY"
  echo "# $(date -u +%Y-%m-%dT%H:%M:%SZ) $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg)"
  printf "%-13s %9s %7s %9s %9s %14s %9s %9s %5s\n" ranks_threads particles steps wall_s cpu_s particle-steps/s cpu_share speedup same
} > "$REPORT"
first_wall=""
first_out=""
for cfg in $CONFIGS; do
  r=${cfg%x*}
  t=${cfg#*x}
  tag="h${H}_${r}x${t}"
  log="$OUT/noh_spherical_$tag.log"
  tfile="$OUT/noh_spherical_$tag.time"
  out="$OUT/noh_spherical_$tag.h5"
  launcher=""
  [ "$r" -gt 1 ] && launcher="mpiexec -n $r"
  /usr/bin/time -f "%e %U %S %M" -o "$tfile" $launcher "$BIN" -options_file "$SRC/options/noh-spherical-rz.opts" \
    ${CSPH_BENCH_OPTS:-} -csph_h "$H" -ts_max_time "$TEND" -csph_threads "$t" -csph_output "$out" -log_view > "$log" 2>&1
  status=$?
  read -r wall user sys rss < "$tfile"
  n=$(sed -n 's/.* \([0-9]*\) particles,.*/\1/p' "$log" | head -1)
  steps=$(awk '$1 == "TSStep" {print $2}' "$log" | head -1)
  share=$(awk -v u="$user" -v s="$sys" -v w="$wall" -v c="$((r * t))" 'BEGIN {printf "%.2f", (u + s) / w / c}')
  rate=$(awk -v n="$n" -v s="$steps" -v w="$wall" 'BEGIN {printf "%.4g", n * s / w}')
  same="-"
  if [ -z "$first_wall" ]; then
    first_wall=$wall
    first_out=$out
  else
    same=$(/usr/bin/python3 - "$first_out" "$out" <<'PY'
import sys, h5py
a, b = (h5py.File(p, "r")["snapshots"] for p in sys.argv[1:3])
same = sorted(a) == sorted(b) and all(a[s][k][()].tobytes() == b[s][k][()].tobytes() for s in a for k in a[s])
print("yes" if same else "NO")
PY
)
  fi
  speedup=$(awk -v a="$first_wall" -v b="$wall" 'BEGIN {printf "%.2f", a / b}')
  cpu=$(awk -v u="$user" -v s="$sys" 'BEGIN {printf "%.1f", u + s}')
  printf "%-13s %9s %7s %9s %9s %14s %9s %9s %5s%s\n" "$cfg" "$n" "$steps" "$wall" "$cpu" "$rate" "$share" "$speedup" \
    "$same" "$([ $status = 0 ] || echo "  (exit status $status)")" >> "$REPORT"
  {
    echo "#   $r rank(s) x $t thread(s): -log_view events (count, max time s over ranks, max/min ratio, % of total)"
    awk '$1 ~ /^(NeighbourSearch|PairKernel|EOSStrength|VelocityGradient|ForcesRates|HaloExchange|HaloGraph|RatesExchange|Migration|RHSEval|TSStep)$/ {printf "#     %-16s %7s %10s %5s %4s%%\n", $1, $2, $4, $5, $11}' "$log"
  } >> "$REPORT.events"
done
cat "$REPORT.events" >> "$REPORT" && rm -f "$REPORT.events"
cat "$REPORT"
echo "(written to $REPORT)"
