#!/bin/bash
# free_surface.sh CSPH_BINARY OUTDIR [H ...]: the bumper's free-surface velocity in one dimension.
# The Cu-Al scene (options/impact-cu-al.opts) with both bodies 15 mm wide (options/impact-cu-al-wide.opts), so that the edge
# rarefactions reach the axis long after the shock has crossed the 2.87 mm plate: near the axis the
# flow is one-dimensional and the plate's rear face must leave at the impedance match's u_fs
# (7.65 km/s, docs/impact_estimates.md). For each h (default 0.064 0.032 0.016 cm) and option set
# (the scene's: the paper's viscosity with damage and the Wendland C4 kernel; the same with the
# Gaussian kernel; the limited viscosity, csph's default, without damage, Gaussian; the paper's option
# set, no damage) it writes OUTDIR/NAME_H.h5 and prints python/free_surface_metrics.py's rear- and
# second-row peak speeds. ~3 min at the three h on 1 core.
# Run from the repository root. Units: cm, g, us, Mbar.
set -eu
BIN=$1; OUT=$2; shift 2
HS=${*:-0.064 0.032 0.016}
mkdir -p "$OUT"
GAUSS="-csph_kernel gaussian -csph_cutoff 3"
declare -A SET=([scene]="" [gaussian]="$GAUSS" [limited]="-csph_scheme limited -csph_damage false $GAUSS"
                [paper]="-options_file options/scheme-paper1993.opts")
for H in $HS; do
  for NAME in scene gaussian limited paper; do
    F=$OUT/${NAME}_$H.h5
    "$BIN" -options_file options/impact-cu-al.opts ${SET[$NAME]} -options_file options/impact-cu-al-wide.opts -csph_h "$H" -csph_threads 1 \
      -csph_progress_interval 0 -csph_output "$F" > "$OUT/${NAME}_$H.log"
    echo "== $NAME, h = $H cm"
    /usr/bin/python3 python/free_surface_metrics.py "$F" --out "${F%.h5}.json" | tail -2
  done
done
