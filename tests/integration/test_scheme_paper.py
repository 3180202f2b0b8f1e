#!/usr/bin/python3
# labels: integration;noh
# timeout: 300
"""The paper's 1993 scheme as one option set (options/scheme-paper1993.opts)
computes what csph computed for it at 299fb7e, whatever the defaults become.

The reference outputs (tests/reference/paper1993/, written at 299fb7e; their
commands in its README.md) are compared snapshot by snapshot: the same
snapshots at the same steps and times, every physics dataset equal to a
relative 1e-12 of its scale (the files come from another build: they differ
from a build of 299fb7e on this machine by up to 9.4e-14, libm/Boost round-off
in the ring table). Then each scene with the scheme file must be bitwise what
it is with -csph_scheme paper1993 alone (the paper's defaults are that
option's; the file spells out the rest; plus the scene-level choices the
file resets, damage and the kernel), and the run without the file must
record the scheme it used: csph's default (limited), or the scene's own (the
Cu-Al scene's paper viscosity with damage and the Wendland C4 kernel). Units:
cm, g, microseconds; Mbar.
"""
import os

import h5py
import numpy as np

import csph_run

C = csph_run.Checks("scheme_paper")
REF = os.path.join(csph_run.SOURCE, "tests", "reference", "paper1993")
SCHEME = csph_run.options("scheme-paper1993")
CASES = {
    "noh-cylindrical-1d-h1": ["-options_file", csph_run.options("noh-cylindrical-1d"), "-csph_h", 1],
    "noh-spherical-rz-h2.8-t20": ["-options_file", csph_run.options("noh-spherical-rz"), "-csph_h", 2.8,
                                  "-ts_max_time", 20],
    "impact-cu-al-h0.064-t1": ["-options_file", csph_run.options("impact-cu-al"), "-csph_h", 0.064, "-ts_max_time", 1],
}
PHYSICS = ("r", "z", "v_r", "v_z", "rho", "e", "p", "c", "s_rr", "s_zz", "s_rz", "eps_p", "mass")


def compare(ref, new):
    """(same snapshot steps and times, worst relative difference, where)."""
    worst, where = 0.0, ""
    with h5py.File(ref, "r") as a, h5py.File(new, "r") as b:
        A, B = a["snapshots"], b["snapshots"]
        if sorted(A) != sorted(B):
            return False, float("inf"), "snapshots %s vs %s" % (sorted(A), sorted(B))
        for s in A:
            if A[s].attrs["step"] != B[s].attrs["step"] or A[s].attrs["time"] != B[s].attrs["time"]:
                return False, float("inf"), "snapshot %s step/time" % s
            for k in PHYSICS:
                if k not in A[s]:
                    continue
                x, y = A[s][k][()], B[s][k][()]
                scale = max(np.abs(x).max(), 1e-300)
                d = np.abs(x - y).max() / scale
                if d > worst:
                    worst, where = d, "%s/%s" % (s, k)
    return True, worst, where


for name, args in CASES.items():
    ref = os.path.join(REF, name + ".h5")
    with_scheme = os.path.join(csph_run.WORK, "scheme_paper_%s.h5" % name)
    paper = os.path.join(csph_run.WORK, "scheme_option_%s.h5" % name)
    default = os.path.join(csph_run.WORK, "scheme_default_%s.h5" % name)
    common = args + ["-csph_threads", 1, "-csph_progress_interval", 0]
    csph_run.run(common + ["-options_file", SCHEME, "-csph_output", with_scheme])
    # The scene-level choices the file also resets (the impact scenes' damage, the Cu-Al scene's
    # kernel; no-ops for the Noh scenes): -csph_scheme sets the scheme's defaults, a scene's
    # explicit option wins.
    csph_run.run(common + ["-csph_scheme", "paper1993", "-csph_damage", "false", "-csph_kernel", "gaussian",
                           "-csph_cutoff", 3, "-csph_output", paper])
    csph_run.run(common + ["-ts_max_steps", 20, "-csph_output", default])
    same_steps, worst, where = compare(ref, with_scheme)
    C.check(same_steps, "%s: the scheme file gives the reference's snapshots, steps and times" % name)
    C.check(worst <= 1e-12, "%s: every dataset within 1e-12 of the 299fb7e reference (worst %.2g at %s)"
            % (name, worst, where))
    same, n, diff = csph_run.same_snapshots(with_scheme, paper)
    C.check(same and n > 0, "%s: with the scheme file bitwise -csph_scheme paper1993's run (%d datasets%s)"
            % (name, n, "" if same else "; differ: " + diff))
    # The scheme the run used is in its file: csph's default (limited), or the scene's own choice
    # (the Cu-Al scene selects the paper's viscosity with damage, options/impact-cu-al.opts).
    expected = "paper1993" if name.startswith("impact-cu-al") else "limited"
    with h5py.File(default, "r") as f:
        opts = f.attrs["options"].decode() if isinstance(f.attrs["options"], bytes) else str(f.attrs["options"])
        C.check("-csph_scheme " + expected in opts, "%s: the default run's file says -csph_scheme %s" % (name, expected))

# The comparison can fail: one scheme option changed after the file moves the answer off the reference.
moved = os.path.join(csph_run.WORK, "scheme_paper_moved.h5")
csph_run.run(CASES["noh-cylindrical-1d-h1"] + ["-options_file", SCHEME, "-csph_eta", 0.1000001, "-csph_threads", 1,
                                               "-csph_progress_interval", 0, "-csph_output", moved])
_, worst, _ = compare(os.path.join(REF, "noh-cylindrical-1d-h1.h5"), moved)
C.check(worst > 1e-9, "eta changed by 1e-6 relative moves the answer off the reference (%.2g)" % worst)
C.finish()
