#!/bin/bash
# Accuracy/cost study of csph's time integrators on the 1D cylindrical Noh
# implosion (python/study.py, the "reduced" matrix: 57 runs, about 3 min on one
# core): 6 schemes x 4 Courant numbers x h = 1, 0.5, kernel cutoff 2/3/4,
# exact Bessel functions, error control, 1 and 3 particles per h.
#
#   bash examples/study_reduced.sh [DIR] [extra study.py options, e.g. --matrix full]
#
# DIR defaults to build/study. Writes DIR/study.csv (append-safe: run it again
# to resume an interrupted study), DIR/runs/*.h5, DIR/l1_vs_wall.png,
# DIR/l1_vs_work.png, DIR/l1_vs_cfl.png and DIR/pareto.csv; prints the CSV path and the Pareto
# front (wall time vs L1 density error). The binary is $CSPH_BIN, else
# build/csph (built by examples/setup.sh if missing). See docs/study.md.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-build/study}
[ $# -gt 0 ] && shift
source examples/csph_binary.sh
/usr/bin/python3 python/study.py --matrix reduced --out "$out" --bin "$bin" --threads 1 "$@"
echo "study_reduced: CSV $out/study.csv"
echo "study_reduced: plots $out/l1_vs_wall.png $out/l1_vs_work.png $out/l1_vs_cfl.png"
echo "study_reduced: Pareto front ($out/pareto.csv):"
/usr/bin/python3 - "$out/pareto.csv" <<'PY'
import csv, sys
for r in csv.DictReader(open(sys.argv[1])):
    print("  %-6s %-9s C=%-5s h=%-5s %s/h cutoff %-4s %-5s adapt %-5s wall %7s s  L1_rel %.4f" % (
        r["scene"], r["scheme"], r["cfl"], r["h"], r["ppp"], r["cutoff"], r["bessel"], r["adapt"],
        r["wall_s"], float(r["l1_rel"])))
PY
