#!/usr/bin/python3
# labels: integration;strength;impact
# timeout: 300
"""The debris cloud with the fragmentation options (-csph_artificial_stress
0.3 -csph_damage) against the paper's scheme, Cu on Al at h = 0.064 to
6.4 us: the particle-thin shells and clumps of the tensile instability
(python/fragment_metrics.py: nearest-neighbour distances of the debris
against the lattice spacing) go away, damage stays in [0, 1] and never
decreases, axial momentum is conserved to round-off. The aluminium's
leading edge: without damage within 10% of the impedance-match estimate of
test_impact_reduced.py (7.65 km/s); with damage within 10% of the bumper's
rear row in one dimension with the same options (the scene 15 mm wide,
options/impact-cu-al-wide.opts, python/free_surface_metrics.py). That row leaves faster than the impedance
match (SPH's free-surface kick, docs/bench/impact_scheme/README.md), and
damage lets it keep that speed, so the edge is 1.11 of the estimate with the
Gaussian kernel of the paper's option set (the Cu-Al scene's Wendland C4 kernel
halves the kick: test_impact_reduced.py).
Measured (2026-12-16): paper scheme nn median 0.23 dp, 83% of the debris
closer than 0.5 dp, 40% on particle-thin sheets; with both options 1.66 dp,
8%, 15%; aluminium leading edge 7.14 / 8.39 km/s. 2026-12-24, with
damage's crack speed from the material's longitudinal sound speed at rest
(it was from the particle's capped one): 8.49 km/s, the 1-D rear row 8.99.
"""
import json
import os
import re
import subprocess
import sys

import numpy as np

import csph_run
import csph_h5

sys.path.insert(0, os.path.join(csph_run.SOURCE, "python"))
import fragment_metrics  # noqa: E402

C = csph_run.Checks("fragmentation")
V_AL = 7.646  # km/s, impedance match (test_impact_reduced.py)
res = {}
# Both on the paper's scheme (its option set). With csph's default (limited) viscosity the
# same options leave 29% of the debris closer than 0.5 dp (2026-12-20): less dissipation, more clumping.
# The scene's own damage is reset by the scheme file (options/scheme-paper1993.opts).
PAPER = ["-options_file", csph_run.options("scheme-paper1993")]
for name, extra in [("paper", PAPER),
                    ("fragment", PAPER + ["-csph_artificial_stress", 0.3, "-csph_damage"])]:
    out = os.path.join(csph_run.WORK, "fragmentation_%s.h5" % name)
    mon = os.path.join(csph_run.WORK, "fragmentation_%s.conservation" % name)
    _, stdout, _, wall = csph_run.run(["-options_file", csph_run.options("impact-cu-al"), "-csph_h", 0.064,
                                       "-csph_output", out, "-csph_monitor_conservation", "ascii:" + mon] + extra,
                                      env={"OMP_NUM_THREADS": "2"})
    print(stdout.strip().splitlines()[-1])
    m = fragment_metrics.metrics(out)
    js = os.path.join(csph_run.WORK, "fragmentation_%s.json" % name)
    subprocess.run(["/usr/bin/python3", os.path.join(csph_run.SOURCE, "python", "impact_metrics.py"), out,
                    "--kind", "debris", "--out", js], check=True, capture_output=True)
    m["v_al"] = -json.load(open(js))["by_material"]["aluminum"]["leading_vz_km_s"]
    rows = [l for l in open(mon) if l.startswith("step")]
    m["rel_p"] = max(abs(float(re.search(r"p_axial \S+ \(rel (\S+)\)", l).group(1))) for l in rows)
    print(name, json.dumps(m))
    res[name] = (m, csph_h5.open_run(out))

p, f = res["paper"][0], res["fragment"][0]
C.check(p["clumped"] > 0.5 and p["nn_median"] < 0.5,
        "paper scheme: debris clumped (%.0f%% closer than 0.5 dp, median nn %.2f dp)" % (100 * p["clumped"], p["nn_median"]))
C.check(f["clumped"] < 0.2 and f["nn_median"] > 1.0,
        "fragmentation options: no clumps (%.0f%% closer than 0.5 dp, median nn %.2f dp)" % (100 * f["clumped"], f["nn_median"]))
C.check(f["thin"] < 0.6 * p["thin"], "particle-thin sheets %.0f%% of the debris, against %.0f%%" % (100 * f["thin"], 100 * p["thin"]))
C.check(abs(p["v_al"] - V_AL) <= 0.1 * V_AL,
        "paper: aluminium leading edge %.2f km/s within 10%% of %.2f (impedance match)" % (p["v_al"], V_AL))
# The fragmentation options in one dimension (options/impact-cu-al-wide.opts): the rear row's peak speed.
v_1d = csph_run.free_surface(["-options_file", csph_run.options("impact-cu-al"), "-csph_h", 0.064] + PAPER
                             + ["-csph_artificial_stress", 0.3, "-csph_damage"], "fragmentation_free_surface",
                             env={"OMP_NUM_THREADS": "2"})["rear_row"]["peak_km_s"]
C.check(abs(f["v_al"] - v_1d) <= 0.1 * v_1d,
        "fragment: aluminium leading edge %.2f km/s within 10%% of the 1-D rear row's %.2f (%.3f of the impedance "
        "match; issue 12's 1.10 with these options' Gaussian kernel: %s)"
        % (f["v_al"], v_1d, f["v_al"] / V_AL, "met" if f["v_al"] <= 1.1 * V_AL else "not met"))
C.check(f["rel_p"] < 1e-14, "fragmentation options: axial momentum change %.1e of its scale (round-off)" % f["rel_p"])
run = res["fragment"][1]
prev, ok, top = None, True, 0.0
for k, _ in enumerate(run.snapshots()):
    s = run.snapshot(k)
    d = s["damage"][np.argsort(s["id"])]
    ok &= bool(np.all((d >= 0) & (d <= 1)))
    if prev is not None:
        ok &= bool(np.all(d >= prev))
    prev, top = d, max(top, d.max())
C.check(ok and top == 1.0, "damage in [0, 1], never decreasing from snapshot to snapshot, some particles failed")
C.finish()
