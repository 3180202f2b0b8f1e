#!/bin/bash
# Mutation testing: does the suite catch small, plausible physics bugs?
#
#   tests/mutation/run.sh [--full] [PATCH ...]
#
# Plants each bug (tests/mutation/patches/*.patch, or the patches named) in a
# scratch checkout of the committed tree (a git worktree, kept between runs
# so that rebuilds are incremental), rebuilds csph and the unit tests, runs
# the unit tests and then -- unless a unit test already failed, or with
# --full -- the integration tests, and reports for each bug which tests
# caught it, or that it SURVIVED. Not part of CI (a run of the 21 patches
# takes ~15 minutes on 2 cores with the unit tests catching most; --full
# runs the whole suite for every patch). Exit status 1 when a bug survives.
#
# Environment: CSPH_MUTATION_DIR (scratch checkout, default /tmp/csph-mutation),
# JOBS (parallel build and test jobs, default 2).
set -uo pipefail
cd "$(dirname "$0")/../.."
root=$(pwd)
full=0
patches=()
for a in "$@"; do
  case $a in
    --full) full=1 ;;
    -h|--help) sed -n '2,18p' "$0"; exit 0 ;;
    *) patches+=("$(realpath "$a")") ;;
  esac
done
[ ${#patches[@]} -eq 0 ] && patches=("$root"/tests/mutation/patches/*.patch)
dir=${CSPH_MUTATION_DIR:-/tmp/csph-mutation}
jobs=${JOBS:-2}
py=/usr/bin/python3
head=$(git rev-parse HEAD)
if [ ! -e "$dir/.git" ]; then
  git worktree add --detach "$dir" "$head" >/dev/null || { echo "mutation: cannot make the scratch checkout $dir" >&2; exit 2; }
fi
git -C "$dir" checkout -q --detach "$head" && git -C "$dir" reset -q --hard "$head" || exit 2
cmake -S "$dir" -B "$dir/build" -DCMAKE_BUILD_TYPE=Release >/dev/null || exit 2
report="$root/build/mutation-report.txt"
mkdir -p "$(dirname "$report")"
echo "# mutation report, $(date -u +%F), commit $(git rev-parse --short HEAD), $( [ $full = 1 ] && echo 'whole suite per bug' || echo 'unit tests, then integration tests if none failed')" | tee "$report"
survived=0
for p in "${patches[@]}"; do
  name=$(basename "$p" .patch)
  what=$(head -1 "$p" | sed 's/^# //')
  git -C "$dir" reset -q --hard "$head"
  if ! git -C "$dir" apply "$p" 2>/dev/null; then
    echo "$name: DOES NOT APPLY to this commit ($what)" | tee -a "$report"
    survived=1
    continue
  fi
  if ! cmake --build "$dir/build" -j"$jobs" --target csph csph_tests >"$dir/build.log" 2>&1; then
    echo "$name: DOES NOT BUILD ($what); see $dir/build.log" | tee -a "$report"
    survived=1
    continue
  fi
  caught=""
  # Unit tests: the names of the failing test cases (JUnit XML from Catch2).
  timeout 600 "$dir/build/tests/csph_tests" -r junit -o "$dir/unit.xml" >/dev/null 2>&1
  unit=$($py - "$dir/unit.xml" <<'PY'
import sys, xml.etree.ElementTree as ET
try:
    t = ET.parse(sys.argv[1])
except Exception:
    print("csph_tests (crashed or timed out)"); sys.exit()
names = sorted({c.get("name") for c in t.iter("testcase") if c.find("failure") is not None or c.find("error") is not None})
print("; ".join("unit: " + n for n in names))
PY
)
  caught=$unit
  if [ -z "$caught" ] || [ $full = 1 ]; then
    out=$(cd "$dir/build" && timeout 1800 ctest -LE 'bench|unit' -j"$jobs" 2>&1)
    integ=$(echo "$out" | sed -n 's/^ *[0-9]* - \([A-Za-z0-9_]*\) (\(.*\))$/\1 (\2)/p' | paste -sd ';' | sed 's/;/; /g')
    [ -n "$integ" ] && caught="${caught:+$caught; }integration: $integ"
  fi
  if [ -n "$caught" ]; then
    echo "$name: CAUGHT ($what) by $caught" | tee -a "$report"
  else
    echo "$name: SURVIVED ($what)" | tee -a "$report"
    survived=1
  fi
done
git -C "$dir" reset -q --hard "$head"
echo "report: $report"
exit $survived
