#!/usr/bin/python3
# labels: integration;noh;restart;mpi
# timeout: 600
"""The time-dependent viscosity (-csph_av_alpha_mode morris-monaghan; Morris
& Monaghan 1997, docs/derivations.md "Time-dependent viscosity") in whole
runs. Units: cm, g, microseconds; Mbar.

1D cylindrical Noh at h = 1 to t = 60 on the paper's scheme
(-csph_scheme paper1993: alpha_max = its alpha 2.5,
alpha_min 0.1, ell 0.2): alpha is near alpha_max at the shock and near
alpha_min deep in the post-shock plateau; in the cold inflow ahead of the
shock it stays near alpha_max, as the equation says it must there: the
converging flow is a source (-div v = 1/r > 0) and the gas is cold (c of
a few 0.01 cm/us), so tau = h/(ell c) is longer than the run. Energy is
conserved (drift < 1e-4); the answer differs from the paper scheme's and
its L1 error is not larger; the snapshot has the field alpha, the
checkpoint's layout carries it, and a restart from t = 30 ends bitwise
where the uninterrupted run does. The reduced spherical Noh in RZ with
morris-monaghan, minmod and Balsara (h = 1.4, to t = 3), and the reduced
Cu-Al impact (strength, csph's default scheme: the limited viscosity) with
morris-monaghan, give the one-rank answer bit for bit on 2 ranks (and the RZ
Noh on 2 threads).
"""
import os

import h5py
import numpy as np

import csph_h5
import csph_run
import noh_metrics

C = csph_run.Checks("av_alpha")
W = os.path.join(csph_run.WORK, "av_alpha")
os.makedirs(W, exist_ok=True)
for f in os.listdir(W):
    os.remove(os.path.join(W, f))


def path(name):
    return os.path.join(W, name)


MM = ["-csph_av_alpha_mode", "morris-monaghan"]
ALPHA_MAX, ALPHA_MIN, H = 2.5, 0.1, 1.0
# On the paper's scheme (alpha = beta = 2.5, eq. 39, no heat flux): alpha_max = 2.5.
NOH1D = ["-options_file", csph_run.options("noh-cylindrical-1d"), "-csph_scheme", "paper1993", "-csph_h", H, "-csph_threads", 1,
         "-csph_progress_interval", 0, "-csph_snapshot_dt", 30, "-csph_checkpoint_dt", 30]

csph_run.run(NOH1D + ["-csph_output", path("paper.h5")])
csph_run.run(NOH1D + MM + ["-csph_output", path("full.h5"), "-csph_checkpoint", path("full_ck.h5")])
paper = noh_metrics.noh_metrics(path("paper.h5"))
mm = noh_metrics.noh_metrics(path("full.h5"))
print("paper: plateau %.3f L1 %.4f; morris-monaghan: plateau %.3f L1 %.4f drift %.2e"
      % (paper["plateau"]["mean"], paper["l1"]["rel"], mm["plateau"]["mean"], mm["l1"]["rel"], mm["energy"]["rel_change"]))
C.check(abs(mm["energy"]["rel_change"]) < 1e-4, "energy drift %.2e < 1e-4" % mm["energy"]["rel_change"])
same, n, _ = csph_run.same_snapshots(path("paper.h5"), path("full.h5"))
C.check(not same, "the answer differs from the paper scheme's")
C.check(mm["l1"]["rel"] <= paper["l1"]["rel"], "L1 %.4f not above the paper's %.4f" % (mm["l1"]["rel"], paper["l1"]["rel"]))

snap = csph_h5.open_run(path("full.h5")).snapshot("last")
r, alpha, c = np.abs(snap["r"]), snap["alpha"], snap["c"]
shock = mm["shock_radius_measured"]


def mean_in(a, b, field=alpha):
    sel = (r >= a) & (r < b)
    return field[sel].mean(), int(sel.sum())


at_shock, n_shock = mean_in(shock - H, shock + H)
plateau, n_plateau = mean_in(3.0, 10.0)
inflow, n_inflow = mean_in(25.0, 38.0)
inflow_c, _ = mean_in(25.0, 38.0, c)
print("shock at r = %.2f: mean alpha %.3f at the shock (%d shells), %.3f on r in [3, 10] (%d), %.3f on r in [25, 38] (%d, "
      "c %.3f)" % (shock, at_shock, n_shock, plateau, n_plateau, inflow, n_inflow, inflow_c))
C.check(np.all((alpha >= ALPHA_MIN) & (alpha <= ALPHA_MAX)), "alpha in [alpha_min, alpha_max] everywhere (%.3f .. %.3f)"
        % (alpha.min(), alpha.max()))
C.check(at_shock > 0.7 * ALPHA_MAX, "near alpha_max at the shock: %.3f > 0.7 * %.1f" % (at_shock, ALPHA_MAX))
C.check(plateau < ALPHA_MIN + 0.1 * (ALPHA_MAX - ALPHA_MIN),
        "near alpha_min deep in the post-shock plateau: %.3f < alpha_min + 10%% of the range" % plateau)
C.check(inflow > 0.85 * ALPHA_MAX and inflow_c < 0.05,
        "the cold inflow (c %.3f < 0.05) keeps alpha near alpha_max (%.3f): its compression is a source, its decay time "
        "h/(ell c) > 100 us" % (inflow_c, inflow))

# The field in the files: the snapshot's alpha, the checkpoint's layout; a bitwise restart.
with h5py.File(path("full_ck.h5"), "r") as f:
    layout = f["checkpoint"].attrs["layout"]
    layout = layout.decode() if isinstance(layout, bytes) else str(layout)
C.check(layout.endswith(",alpha"), "the checkpoint's layout carries alpha (%s)" % layout)
csph_run.run(NOH1D + MM + ["-ts_max_time", 30, "-csph_output", path("split.h5"), "-csph_checkpoint", path("mid_ck.h5")])
csph_run.run(NOH1D + MM + ["-csph_output", path("split.h5"), "-csph_checkpoint", path("end_ck.h5"),
                           "-csph_restart", path("mid_ck.h5")])
with h5py.File(path("full_ck.h5"), "r") as f, h5py.File(path("end_ck.h5"), "r") as g:
    a, b = f["checkpoint"], g["checkpoint"]
    C.check(a.attrs["step"] == b.attrs["step"] and a["state"][()].tobytes() == b["state"][()].tobytes(),
            "restart from t = 30: the final state (alpha included) bitwise the uninterrupted run's, step %d" % a.attrs["step"])
with h5py.File(path("full.h5"), "r") as f, h5py.File(path("split.h5"), "r") as g:
    last, last_split = sorted(f["snapshots"])[-1], sorted(g["snapshots"])[-1]
    C.check(last == last_split and
            f["snapshots"][last]["alpha"][()].tobytes() == g["snapshots"][last_split]["alpha"][()].tobytes(),
            "the restarted run's final snapshot (step %s) alpha bitwise the uninterrupted run's (step %s)" % (last_split, last))

# Ranks and threads, bit for bit: RZ Noh with the switched bodies, the impact with strength.
for name, args, threads in [
        # 8,009 tori: above the threaded sweep's threshold (4,096), 4 blocks on 2 threads
        ("rz", ["-options_file", csph_run.options("noh-spherical-rz"), "-csph_scheme", "paper1993", "-csph_h", 1.4,
                "-ts_max_time", 3, "-csph_snapshot_dt", 1.5, "-csph_av_limiter", "minmod", "-csph_av_balsara"], True),
        # csph's default scheme (limited: the van Leer limiter, bulk sound speed) on a solid
        ("impact", ["-options_file", csph_run.options("impact-cu-al"), "-csph_scheme", "limited", "-csph_h", 0.064,
                    "-ts_max_time", 1, "-csph_snapshot_dt", 0.5], False)]:
    one = path(name + "_1.h5")
    csph_run.run(args + MM + ["-csph_output", one, "-csph_threads", 1])
    code, _, err, _ = csph_run.run(args + MM + ["-csph_output", path(name + "_r2.h5"), "-csph_threads", 1], ranks=2,
                                   check=False)
    C.check(code == 0, "%s on 2 ranks runs (exit %d) %s" % (name, code, err.strip()[-200:]))
    if code == 0:
        same, n, what = csph_run.same_snapshots(one, path(name + "_r2.h5"))
        C.check(same and n > 0, "%s with morris-monaghan: 2 ranks = 1 rank bit for bit (%d datasets) %s" % (name, n, what))
    if threads:
        csph_run.run(args + MM + ["-csph_output", path(name + "_t2.h5"), "-csph_threads", 2])
        same, n, what = csph_run.same_snapshots(one, path(name + "_t2.h5"))
        C.check(same and n > 0, "%s with morris-monaghan: 2 threads = 1 thread bit for bit (%d datasets) %s" % (name, n, what))
C.finish()
