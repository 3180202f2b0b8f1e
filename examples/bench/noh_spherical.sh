#!/bin/bash
# Spherical Noh implosion (options/noh-spherical-rz.opts) on 1 and on 2
# threads: wall time, steps, particle-steps per second, the speed-up, and
# the -log_view profile (events NeighbourSearch, PairKernel, EOSStrength,
# ForcesRates, RHSEval) of each run. Also the CPU time and the CPU share
# the run got ((user + sys) / wall / threads: below 1 means the machine
# was busy with other work, which bounds any speed-up).
#
#   noh_spherical.sh CSPH_BINARY OUTPUT_DIR [h] [t_end]
# Default h = 1.4 to t = 60 (~1 minute per run on 1 thread); the paper's
# finer run h = 0.7 to t = 60 with CSPH_BENCH_FULL=1 (or give h and t_end).
# CSPH_BENCH_THREADS="1 2" chooses the thread counts.
set -u
BIN=${1:?usage: noh_spherical.sh CSPH_BINARY OUTPUT_DIR [h] [t_end]}
OUT=${2:?usage: noh_spherical.sh CSPH_BINARY OUTPUT_DIR [h] [t_end]}
SRC=$(cd "$(dirname "$0")/../.." && pwd)
if [ "${CSPH_BENCH_FULL:-0}" = 1 ]; then H_DEFAULT=0.7; else H_DEFAULT=1.4; fi
H=${3:-$H_DEFAULT}
TEND=${4:-60}
THREADS=${CSPH_BENCH_THREADS:-"1 2"}
mkdir -p "$OUT"
REPORT="$OUT/noh_spherical.txt"
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-PASSIVE} OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
{
  echo "# spherical Noh, options/noh-spherical-rz.opts, h = $H, t = 0 .. $TEND, OMP_WAIT_POLICY=$OMP_WAIT_POLICY"
  echo "# $(date -u +%Y-%m-%dT%H:%M:%SZ) $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg)"
  printf "%-8s %9s %7s %9s %9s %14s %9s %9s\n" threads particles steps wall_s cpu_s particle-steps/s cpu_share speedup
} > "$REPORT"
first_wall=""
for t in $THREADS; do
  log="$OUT/noh_spherical_h${H}_t${t}.log"
  tfile="$OUT/noh_spherical_h${H}_t${t}.time"
  /usr/bin/time -f "%e %U %S %M" -o "$tfile" "$BIN" -options_file "$SRC/options/noh-spherical-rz.opts" -csph_h "$H" \
    -ts_max_time "$TEND" -csph_threads "$t" -csph_output "$OUT/noh_spherical_h${H}_t${t}.h5" -log_view > "$log" 2>&1
  status=$?
  read -r wall user sys rss < "$tfile"
  n=$(sed -n 's/.* \([0-9]*\) particles,.*/\1/p' "$log" | head -1)
  steps=$(awk '$1 == "TSStep" {print $2}' "$log" | head -1)
  share=$(awk -v u="$user" -v s="$sys" -v w="$wall" -v t="$t" 'BEGIN {printf "%.2f", (u + s) / w / t}')
  rate=$(awk -v n="$n" -v s="$steps" -v w="$wall" 'BEGIN {printf "%.4g", n * s / w}')
  [ -z "$first_wall" ] && first_wall=$wall
  speedup=$(awk -v a="$first_wall" -v b="$wall" 'BEGIN {printf "%.2f", a / b}')
  cpu=$(awk -v u="$user" -v s="$sys" 'BEGIN {printf "%.1f", u + s}')
  printf "%-8s %9s %7s %9s %9s %14s %9s %9s%s\n" "$t" "$n" "$steps" "$wall" "$cpu" "$rate" "$share" "$speedup" \
    "$([ $status = 0 ] || echo "  (exit status $status)")" >> "$REPORT"
  {
    echo "#   $t thread(s): -log_view events (count, max time s, % of total)"
    awk '$1 ~ /^(NeighbourSearch|PairKernel|EOSStrength|ForcesRates|RHSEval|TSStep)$/ {printf "#     %-16s %7s %10s %4s%%\n", $1, $2, $4, $11}' "$log"
  } >> "$REPORT.events"
done
cat "$REPORT.events" >> "$REPORT" && rm -f "$REPORT.events"
cat "$REPORT"
echo "(written to $REPORT)"
