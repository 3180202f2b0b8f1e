#!/bin/bash
# Largest stable Courant number of each explicit scheme (euler, rk 2a/3/3bs/4/5dp,
# ssp rks2/rks3/rk104) on the 1D cylindrical Noh (h = 1) and the RZ spherical
# Noh (h = 4), both to t = 20, with csph's force condition on (default) and
# off (python/stability.py: bracket on a grid from 0.05, then bisect to 0.02).
# About 10-15 min on one core (csph refuses -csph_cfl above 2, the end of the search).
#
#   bash examples/stability.sh [DIR] [extra stability.py options]
#
# DIR defaults to build/stability. Writes DIR/stability_runs.csv (every
# probe; resumable), DIR/stability.csv and DIR/stability.md (the table of
# docs/study.md). The binary is $CSPH_BIN, else build/csph.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-build/stability}
[ $# -gt 0 ] && shift
source examples/csph_binary.sh
/usr/bin/python3 python/stability.py --out "$out" --bin "$bin" "$@"
echo "stability: table $out/stability.md, every probe in $out/stability_runs.csv"
