#!/usr/bin/python3
"""The plate's free-surface velocity of a flyer-plate run against the impedance match.

Usage::

    free_surface_metrics.py RUN.h5 [--rmax R] [--out JSON]

RUN.h5 is a flyer-plate run made wide (options/impact-cu-al.opts, then
options/impact-cu-al-wide.opts: both bodies 15 mm wide, so that the edge
rarefactions reach the axis long after the shock has crossed the plate; see
examples/bench/free_surface.sh). Near the axis (r < R, default 0.3 cm) the
flow is one-dimensional until then, and the plate's rear (free) face must
leave at the impedance match's u_fs (docs/impact_estimates.md; 7.65 km/s for
Table I copper on aluminium at 5.55 km/s).

Reported, from the snapshots (their spacing sets the time resolution):
  - the rear row (the target's last lattice row, r < R): its mean -v_z at
    each snapshot, the largest and when, and the largest over the ratio
    u_fs (isentropic release);
  - the second row likewise.
The rear row running ahead of u_fs is SPH's free-surface kick; its size is
set by the kernel's support in particle spacings and does not shrink with h
(docs/bench/impact_scheme/README.md, "2026-12-24, night").
Units: cm, us in the file; km/s and mm printed.
"""
import argparse
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import csph_h5  # noqa: E402
import impact_estimates  # noqa: E402


def rows(s0, rmax):
    """(ids of the rear row, ids of the second row) of the target (the body at
    rest) within r < rmax at t = 0: its two lowest lattice rows."""
    z, r = s0["z"], s0["r"]
    still = (np.abs(s0["v_z"]) < 1e-12) & (r < rmax)
    zs = np.unique(np.round(z[still], 9))
    if len(zs) < 2:
        raise SystemExit(f"fewer than two target rows with r < {rmax} cm")
    pick = lambda zr: s0["id"][still & (np.abs(z - zr) < 1e-7)]
    return pick(zs[0]), pick(zs[1])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run")
    ap.add_argument("--rmax", type=float, default=0.3, help="rows within this radius (cm)")
    ap.add_argument("--out", help="write the figures as JSON here")
    a = ap.parse_args()
    run = csph_h5.open_run(a.run)
    rear, second = rows(run.snapshot(0), a.rmax)
    opts, mats = impact_estimates.scene_setup(a.run)
    target = impact_estimates.projectile_and_target(opts)[1]["material"]
    est = impact_estimates.cloud_estimate(opts, mats)
    u_fs = est["u_fs_isentrope_km_s"]
    series = []
    for k in range(len(run.snapshots())):
        s = run.snapshot(k)
        i1, i2 = np.isin(s["id"], rear), np.isin(s["id"], second)
        series.append((float(s["time"]), float(-10.0 * s["v_z"][i1].mean()), float(-10.0 * s["v_z"][i2].mean())))
    t, v1, v2 = (np.array(c) for c in zip(*series))
    k1, k2 = int(np.argmax(v1)), int(np.argmax(v2))
    out = {"run": a.run, "h": run.h, "rmax_cm": a.rmax, "u_fs_km_s": u_fs,
           "rear_row": {"particles": int(len(rear)), "peak_km_s": v1[k1], "peak_t_us": t[k1],
                        "peak_over_u_fs": v1[k1] / u_fs, "final_km_s": v1[-1]},
           "second_row": {"particles": int(len(second)), "peak_km_s": v2[k2], "peak_t_us": t[k2],
                          "peak_over_u_fs": v2[k2] / u_fs, "final_km_s": v2[-1]},
           "series": [{"t_us": a_, "rear_km_s": b_, "second_km_s": c_} for a_, b_, c_ in series]}
    print(f"{os.path.basename(a.run)}: h = {out['h']:g} cm, {target} rows within r < {a.rmax:g} cm")
    print(f"  impedance match u_fs {u_fs:.3f} km/s (isentropic release)")
    for name in ("rear_row", "second_row"):
        o = out[name]
        print(f"  {name.replace('_', ' ')} ({o['particles']} tori): peak {o['peak_km_s']:.3f} km/s at "
              f"{o['peak_t_us']:.2f} us = {o['peak_over_u_fs']:.3f} u_fs; at the end {o['final_km_s']:.3f} km/s")
    if a.out:
        with open(a.out, "w") as f:
            json.dump(out, f, indent=1)


if __name__ == "__main__":
    main()
