#!/bin/bash
# bitwise_set.sh CSPH_BINARY OUTDIR: the scenes and configurations a change that must not
# change the physics is checked on (12 scenes of the paper's scheme and 7 with the dissipation
# switches (the default scheme), x {1 thread, 2 threads, 2 ranks}; ~2-10 min; NAMES="a b" runs some).
# Run it with the previous binary and the new one, then
#   examples/bench/compare_h5.py OUTDIR_OLD OUTDIR_NEW
# Run from the repository root. Units: cm, g, us (the scenes are options/*.opts).
set -u
BIN=$1; OUT=$2; mkdir -p "$OUT"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
declare -A S
PAPER="-csph_scheme paper1993"
NODMG="-csph_damage false" # after an impact scene: its damage off, as in the paper's option set
S[noh1d]="$PAPER -options_file options/noh-cylindrical-1d.opts -csph_h 1"
S[noh1d_sum_heat]="$PAPER -options_file options/noh-cylindrical-1d.opts -csph_h 1 -csph_density summation -csph_g1 0.1 -csph_g2 0.5 -ts_max_time 30"
S[nohrz]="$PAPER -options_file options/noh-spherical-rz.opts -csph_h 2.8 -ts_max_time 20"
S[nohrz_sum_heat]="$PAPER -options_file options/noh-spherical-rz.opts -csph_h 2.8 -ts_max_time 10 -csph_density summation -csph_g1 0.1 -csph_g2 0.5"
S[nohrz_exact]="$PAPER -options_file options/noh-spherical-rz.opts -csph_h 2.8 -ts_max_time 5 -csph_bessel exact -ts_type rk -ts_rk_type 5dp"
S[cylper]="$PAPER -options_file options/noh-cylindrical-rz-periodic.opts -ts_max_time 3"
S[impact]="$PAPER -options_file options/impact-cu-al.opts -csph_h 0.064 -ts_max_time 1 $NODMG"
S[impact_heat]="$PAPER -options_file options/impact-cu-al.opts -csph_h 0.08 -ts_max_time 0.5 -csph_g1 0.1 -csph_g2 0.3 $NODMG"
S[rod]="$PAPER -options_file options/rod-w-steel.opts -csph_h 0.25 -ts_max_time 3 $NODMG"
S[planar]="$PAPER -options_file options/noh-cylindrical-1d.opts -csph_h 4 -csph_geometry planar2d -csph_body0_center 0,0 -ts_max_time 20"
S[cart3d]="$PAPER -options_file options/noh-spherical-rz.opts -csph_h 8 -csph_geometry cart3d -csph_body0_center 0,0,0 -ts_max_time 10"
S[elastic]="$PAPER -options_file options/elastic-wave-al.opts"
# The dissipation switches (the limited scheme, minmod, Balsara; the Balsara factor in a solid).
LIM="" # the default scheme (limited)
S[noh1d_lim]="-options_file options/noh-cylindrical-1d.opts $LIM -csph_h 1"
S[nohrz_lim]="-options_file options/noh-spherical-rz.opts $LIM -csph_h 2.8 -ts_max_time 20"
S[nohrz_minmod_bals]="$PAPER -options_file options/noh-spherical-rz.opts -csph_h 2.8 -ts_max_time 10 -csph_av_limiter minmod -csph_av_balsara 1"
S[cylper_lim]="-options_file options/noh-cylindrical-rz-periodic.opts $LIM -ts_max_time 3"
S[planar_lim]="-options_file options/noh-cylindrical-1d.opts $LIM -csph_h 4 -csph_geometry planar2d -csph_body0_center 0,0 -ts_max_time 20"
S[cart3d_lim]="-options_file options/noh-spherical-rz.opts $LIM -csph_h 8 -csph_geometry cart3d -csph_body0_center 0,0,0 -ts_max_time 10"
S[nohrz_mm]="-options_file options/noh-spherical-rz.opts -csph_h 2.8 -ts_max_time 20 -csph_av_alpha_mode morris-monaghan"
S[impact_lim]="-options_file options/impact-cu-al.opts -csph_scheme limited -csph_h 0.064 -ts_max_time 1" # the scene has the paper viscosity
S[impact_bals]="$PAPER -options_file options/impact-cu-al.opts -csph_h 0.064 -ts_max_time 1 -csph_av_balsara 1 $NODMG"
names=${NAMES:-"${!S[@]}"}
for name in $names; do
  for cfg in t1 t2 r2; do
    case $cfg in
      t1) pre=""; post="-csph_threads 1";;
      t2) pre=""; post="-csph_threads 2";;
      r2) pre="mpiexec -n 2"; post="-csph_threads 1";;
    esac
    start=$(date +%s.%N)
    $pre $BIN ${S[$name]} $post -csph_output "$OUT/$name-$cfg.h5" > "$OUT/$name-$cfg.log" 2>&1
    rc=$?
    echo "$name $cfg rc=$rc $(echo "$(date +%s.%N) - $start" | bc) s" | tee -a "$OUT/times.txt"
  done
done
