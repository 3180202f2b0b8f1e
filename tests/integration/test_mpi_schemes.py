#!/usr/bin/python3
# labels: integration;mpi
# timeout: 600
"""MPI and the time schemes (beside test_mpi, so that ctest -j runs them
side by side): the reduced spherical Noh in RZ on 2 ranks against 1 rank
with the FSAL schemes rk 3bs and 5dp under the fixed CFL step, every
dataset of every snapshot byte for byte (README: "the fixed CFL step of
the default is bitwise, FSAL schemes such as 3bs and 5dp included"); and
with error-controlled steps (-ts_adapt_type basic, 5dp) the same steps and
an answer within 1e-14 relative (not bitwise: PETSc's error norm sums over
the ranks).
"""
import os
import re

import h5py
import numpy as np

import csph_run

C = csph_run.Checks("mpi_schemes")
W = os.path.join(csph_run.WORK, "mpi_schemes")
os.makedirs(W, exist_ok=True)


def path(name):
    return os.path.join(W, name)


# FSAL schemes: the first stage of a step is the last of the one before
# (taken from the cache of the last evaluation).
for k in ("3bs", "5dp"):
    args = ["-options_file", csph_run.options("noh-spherical-rz"), "-csph_h", 2.8, "-ts_max_time", 10,
            "-csph_snapshot_dt", 5, "-ts_rk_type", k]
    files = [path("rk%s_%d.h5" % (k, ranks)) for ranks in (1, 2)]
    for ranks, out in zip((1, 2), files):
        _, stdout, _, _ = csph_run.run(args + ["-csph_output", out], ranks=ranks)
    # distributed, not replicated: each rank holds less than the whole
    held = re.search(r"held \(share \+ halo\) (\d+)\.\.(\d+) of (\d+) particles", stdout)
    ok, n, diff = csph_run.same_snapshots(*files)
    C.check(ok and n > 0 and held is not None and int(held.group(2)) < int(held.group(3)),
            "rk %s, fixed CFL step: 2 ranks (%s) vs 1: %d datasets bitwise identical%s"
            % (k, held.group(0) if held else "no summary line", n, "" if ok else ", differing: " + diff))


# Error-controlled steps (-ts_adapt_type basic): PETSc sums the error norm
# over the ranks, in another order on each rank count, so the step sizes and
# the answer agree to round-off only. README: 1e-14 relative after 128
# steps of the reduced Noh with 5dp. Measured (2026-12-16): the same 129
# steps to t = 20, largest difference of any field of any snapshot 2.4e-15
# of that field's largest magnitude (9e-15 after 415 steps to t = 60: the
# round-off differences grow with the steps). Bound: the README's 1e-14
# (4x the measured; an order, not bitwise, is the claim).
def relative_difference(a, b):
    """(same snapshots, largest |a - b| / max |a| over the floating-point datasets of every snapshot)."""
    with h5py.File(a, "r") as fa, h5py.File(b, "r") as fb:
        sa, sb = fa["snapshots"], fb["snapshots"]
        if sorted(sa) != sorted(sb):
            return False, float("inf")
        worst = 0.0
        for s in sa:
            for k in sa[s]:
                x, y = sa[s][k][()], sb[s][k][()]
                if x.dtype.kind == "f":
                    worst = max(worst, float(np.abs(x - y).max() / max(np.abs(x).max(), 1e-300)))
        return True, worst


adaptive = ["-options_file", csph_run.options("noh-spherical-rz"), "-csph_h", 2.8, "-ts_max_time", 20,
            "-csph_snapshot_dt", 10, "-ts_rk_type", "5dp", "-ts_adapt_type", "basic"]
steps = []
for ranks in (1, 2):
    _, out, _, _ = csph_run.run(adaptive + ["-csph_output", path("adaptive_%d.h5" % ranks)], ranks=ranks)
    steps.append(re.search(r"after (\d+) steps", out).group(1))
same_steps, rel = relative_difference(path("adaptive_1.h5"), path("adaptive_2.h5"))
C.check(same_steps and steps[0] == steps[1] and rel < 1e-14,
        "adaptive 5dp (-ts_adapt_type basic), 2 ranks vs 1: %s vs %s steps, snapshots at the same steps: %s, "
        "largest relative difference %.2e (< 1e-14)" % (steps[0], steps[1], same_steps, rel))

C.finish()
