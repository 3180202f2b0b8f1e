#!/usr/bin/python3
# labels: integration;extremes
# timeout: 600
"""Stability at the extremes of the physics and the resolution.

- A 20 km/s copper-on-aluminium impact (reduced resolution) runs to its end
  with mass exact and energy within 7e-4 (a detector stopping it fails).
- h large against the body: the spherical Noh with a handful of tori
  (h = 40, radius 100) and the 1D Noh with 5 shells run and stay sane.
- Every detector stops the run with its message and the last good state:
  dt collapse (-csph_dt_min), a ring reaching the axis (-csph_axis stop),
  and a scheme far beyond its stability limit (Euler at Courant 2).
"""
import os

import h5py
import numpy as np

import csph_run
import csph_h5

C = csph_run.Checks("extremes")


def totals(path):
    run = csph_h5.open_run(path)
    a, b = run.snapshot(0), run.snapshot("last")
    def energy(s):
        v2 = sum(s[k] ** 2 for k in s if k.startswith("v_"))
        return (s["mass"] * (s["e"] + 0.5 * v2)).sum()
    return a, b, energy(a), energy(b)


# 20 km/s impact: the scene's options (the paper's viscosity with damage) and csph's default
# scheme (the limited viscosity, no heat flux with strength; README, "The default scheme").
for tag, extra in [("", []), ("_limited", ["-csph_scheme", "limited"])]:
    out = os.path.join(csph_run.WORK, "extreme_20kms%s.h5" % tag)
    code, stdout, stderr, wall = csph_run.run(["-options_file", csph_run.options("impact-cu-al"), "-csph_h", 0.064,
                                               "-csph_body0_velocity", "0,-2.0", "-ts_max_time", 2.0,
                                               "-csph_output", out] + extra, check=False)
    # It must finish: a detector stopping it (exit 3) is a failure too, since
    # the run is stable at this resolution (it ran to t = 2 in every measurement).
    # Energy: measured 6.6e-5 of the total (2026-12-16; the time integration's
    # error); bound 7e-4, 10x (it was 1%).
    ok = code == 0
    if ok:
        a, b, e0, e1 = totals(out)
        finite = all(np.all(np.isfinite(b[k])) for k in b if isinstance(b[k], np.ndarray))
        ok = finite and b["time"] == 2.0 and a["mass"].sum() == b["mass"].sum() and abs(e1 - e0) < 7e-4 * e0
        what = "ran to t = %g: finite, mass exact, energy change %.2e (%.1f s)" % (b["time"], (e1 - e0) / e0, wall)
    else:
        what = "did not finish (exit %d): %s" % (code, stderr.strip().splitlines()[-1] if stderr.strip() else "")
    C.check(ok, "20 km/s impact%s %s" % (" (-csph_scheme limited)" if tag else "", what))

# a handful of particles, in the default scheme and in the paper's. Energy: the paper's scheme
# changes it by 2.4e-4 over rz_h40's 20 steps; the default's (limited) viscosity is smaller, so
# are its signal speed and the Courant condition's bound on the step: 1.0e-3 over 32 steps, and
# 3.4e-4 at half the step (2026-12-20): the time integration's error, as the check at half the
# step shows. Bounds: 1e-3 (paper), 2e-3 and a ratio > 2 at half the step (default).
HALF = ["-csph_cfl", 0.15, "-csph_cfl_force", 0.125, "-csph_cfl_density", 0.035]
for tag, args, nu in [("rz_h40", ["-options_file", csph_run.options("noh-spherical-rz"), "-csph_h", 40], 3),
                      ("1d_5shells", ["-options_file", csph_run.options("noh-cylindrical-1d"), "-csph_h", 40], 2)]:
    for scheme, bound in [("paper1993", 1e-3), ("limited", 2e-3), ("limited_half", None)]:
        out = os.path.join(csph_run.WORK, "extreme_%s_%s.h5" % (tag, scheme))
        extra = ["-csph_scheme", scheme.split("_")[0]] + (HALF if scheme.endswith("half") else [])
        code, stdout, stderr, wall = csph_run.run(args + extra + ["-csph_output", out], check=False)
        if code != 0:
            C.check(False, "%s, %s failed: %s" % (tag, scheme, stderr.strip()))
            continue
        a, b, e0, e1 = totals(out)
        change = abs(e1 - e0) / e0
        if bound is None:
            C.check(change < 0.5 * full, "%s, %s: energy change %.1e, %.1fx less than at the full step (> 2x)"
                    % (tag, scheme, change, full / max(change, 1e-300)))
            continue
        full = change
        ok = b["time"] == 60.0 and np.all(np.isfinite(b["rho"])) and np.all(b["rho"] > 0) and change < bound
        C.check(ok, "%s, %s: %d particles to t = 60, density %.3g..%.3g, energy change %.1e (< %g)"
                % (tag, scheme, b["rho"].size, b["rho"].min(), b["rho"].max(), (e1 - e0) / e0, bound))

# detectors
cases = [
    ("dt collapse", ["-options_file", csph_run.options("noh-cylindrical-1d"), "-csph_dt_min", 1], "-csph_dt_min"),
    ("axis", ["-options_file", csph_run.options("noh-cylindrical-1d"), "-csph_h", 0.5, "-csph_axis", "stop",
              "-ts_max_time", 5], "reaches the axis"),
    ("euler at Courant 2", ["-options_file", csph_run.options("noh-cylindrical-1d"), "-ts_type", "euler",
                            "-csph_cfl", 2.0, "-csph_cfl_force", 2.0, "-csph_cfl_density", 10], "at particle id"),
]
for tag, args, expect in cases:
    out = os.path.join(csph_run.WORK, "extreme_detector.h5")
    code, stdout, stderr, wall = csph_run.run(args + ["-csph_output", out], check=False)
    last = stderr.strip().splitlines()[-1] if stderr.strip() else ""
    note = ""
    if os.path.exists(out):
        with h5py.File(out, "r") as f:
            g = f["snapshots"][sorted(f["snapshots"])[-1]]
            note = g.attrs.get("note", b"")
            note = note.decode() if isinstance(note, bytes) else str(note)
    C.check(code == 3 and last.startswith("csph: stopped:") and expect in last and " t = " in last
            and "last good state" in note,
            "%s: exit %d, %s" % (tag, code, last))
C.finish()
