#!/usr/bin/python3
# labels: integration;mpi
# timeout: 900
"""MPI: `mpiexec -n 2` (and 3) gives the one-rank answer bit for bit.

The state is distributed by spatial domain (integrate/distribution.hpp):
each rank holds its slab and a halo, and particles migrate between the
ranks as they move (checked from the run's summary line). Scenes with
every kind of particle the model has: the reduced spherical Noh in RZ
(mirror ghosts at z = 0), the same with summation density (the halo's
densities come from the ranks that computed them), the periodic RZ
cylinder (periodic ghosts), the reduced copper-on-aluminium impact (two
materials, strength, radial return) and the 1D Noh. For each, every
dataset of every snapshot written on 2 ranks (and, for the summation Noh
and the impact, 3 ranks: an odd split) equals the one-rank file byte for
byte (the time schemes across ranks: test_mpi_schemes). Checkpoints
written on 1 and 2 ranks are the same (datasets and checksum), and a restart on the other rank count ends bitwise where
the uninterrupted one-rank run does. The detectors stop a 2-rank run with
the one-rank message, exit 3 and the last good state; bad input on 2
ranks is one line, exit 2.
"""
import os
import re

import h5py

import csph_run

C = csph_run.Checks("mpi")
W = os.path.join(csph_run.WORK, "mpi")
os.makedirs(W, exist_ok=True)


def path(name):
    return os.path.join(W, name)


same_files = csph_run.same_snapshots


SCENES = [
    ("noh-spherical-rz", ["-options_file", csph_run.options("noh-spherical-rz"), "-csph_h", 2.8, "-ts_max_time", 20,
                          "-csph_snapshot_dt", 10], (2,)),
    # Summation density: the halo's densities come from the ranks that computed them.
    ("noh-spherical-rz-summation", ["-options_file", csph_run.options("noh-spherical-rz"), "-csph_h", 2.8,
                                    "-ts_max_time", 20, "-csph_snapshot_dt", 10, "-csph_density", "summation"], (2, 3)),
    ("noh-cylindrical-rz-periodic", ["-options_file", csph_run.options("noh-cylindrical-rz-periodic"),
                                     "-csph_body0_hi", "40,8", "-ts_max_time", 10, "-csph_snapshot_dt", 5], (2,)),
    ("impact-cu-al", ["-options_file", csph_run.options("impact-cu-al"), "-csph_h", 0.064, "-ts_max_time", 1,
                      "-csph_snapshot_dt", 0.5], (2, 3)),
    ("noh-cylindrical-1d", ["-options_file", csph_run.options("noh-cylindrical-1d"), "-ts_max_time", 30,
                            "-csph_snapshot_dt", 10], (2,)),
]
for name, args, rank_counts in SCENES:
    one = path(name + "_1.h5")
    code, out1, _, wall1 = csph_run.run(args + ["-csph_output", one])
    for ranks in rank_counts:
        many = path("%s_%d.h5" % (name, ranks))
        code, out, err, wall = csph_run.run(args + ["-csph_output", many], ranks=ranks, check=False)
        if code != 0:
            C.check(False, "%s on %d ranks failed (%d): %s" % (name, ranks, code, err.strip()[-300:]))
            continue
        ok, n, diff = same_files(one, many)
        # Distributed memory: a rank holds its share and a halo, not the
        # whole state (the reduced scenes other than the spherical Noh are
        # only a few cutoffs long, or periodic over 8 cm: a halo covers
        # them), and the particles migrate between the ranks.
        line = [l for l in out.splitlines() if "migrations between the ranks" in l]
        m = re.search(r"held \(share \+ halo\) (\d+)\.\.(\d+) of (\d+) particles per rank; (\d+) migrations",
                      line[-1]) if line else None
        # (Replicated data would hold N on every rank: min + max = 2 N.
        # Which rank holds more depends on the measured sweep times.)
        C.check(m is not None and int(m.group(4)) > 0
                and (not name.startswith("noh-spherical-rz")
                     or (int(m.group(2)) < int(m.group(3)) and int(m.group(1)) + int(m.group(2)) < 1.5 * int(m.group(3)))),
                "%s on %d ranks: %s" % (name, ranks, line[-1].strip() if line else "no summary line"))
        done1 = [l for l in out1.splitlines() if "done:" in l][-1].split(",")[0]
        C.check(ok and n > 0, "%s: %d ranks vs 1: %d datasets bitwise identical%s (%s; %.1f s vs %.1f s)"
                % (name, ranks, n, "" if ok else ", differing: " + diff, done1, wall, wall1))

# Checkpoints across rank counts.
scene = ["-options_file", csph_run.options("impact-cu-al"), "-csph_h", 0.064, "-csph_snapshot_dt", 0.5]
reference = path("impact-cu-al_1.h5")  # the uninterrupted one-rank run to t = 1
for ranks_write, ranks_read in [(2, 1), (1, 2)]:
    ck = path("ck_%d.h5" % ranks_write)
    out = path("restart_%dto%d.h5" % (ranks_write, ranks_read))
    csph_run.run(scene + ["-ts_max_time", 0.5, "-csph_output", out, "-csph_checkpoint", ck], ranks=ranks_write)
    csph_run.run(scene + ["-ts_max_time", 1, "-csph_output", out, "-csph_restart", ck], ranks=ranks_read)
    ok, n, diff = same_files(reference, out)
    C.check(ok, "checkpoint written on %d ranks, restarted on %d: %d datasets bitwise the uninterrupted run's%s"
            % (ranks_write, ranks_read, n, "" if ok else ", differing: " + diff))
with h5py.File(path("ck_1.h5"), "r") as a, h5py.File(path("ck_2.h5"), "r") as b:
    ga, gb = a["checkpoint"], b["checkpoint"]
    same = sorted(ga) == sorted(gb) and all(ga[k][()].tobytes() == gb[k][()].tobytes() for k in ga)
    sums = (ga.attrs["checksum"], gb.attrs["checksum"])
    C.check(same and sums[0] == sums[1], "checkpoints of 1 and 2 ranks: datasets %s, checksums %s / %s"
            % ("identical" if same else "DIFFER", sums[0], sums[1]))

# Detectors and bad input on 2 ranks.
detectors = [
    ("dt collapse", ["-csph_dt_min", 1]),
    ("axis", ["-csph_h", 0.5, "-csph_axis", "stop", "-ts_max_time", 5]),
    ("euler at Courant 2", ["-ts_type", "euler", "-csph_cfl", 2.0, "-csph_cfl_force", 2.0, "-csph_cfl_density", 10]),
]
for tag, extra in detectors:
    args = ["-options_file", csph_run.options("noh-cylindrical-1d")] + extra
    results = []
    for ranks in (1, 2):
        out = path("detector_%d.h5" % ranks)
        code, _, err, _ = csph_run.run(args + ["-csph_output", out], ranks=ranks, check=False)
        lines = [l for l in err.splitlines() if l.startswith("csph:")]
        results.append((code, lines[-1] if lines else "", out))
    ok, n, diff = same_files(results[0][2], results[1][2])
    C.check(results[1][0] == 3 and results[0][1] == results[1][1] and results[1][1].startswith("csph: stopped:") and ok,
            "%s on 2 ranks: exit %d, the one-rank message, last good state bitwise (%s)"
            % (tag, results[1][0], results[1][1][:110]))
code, _, err, _ = csph_run.run(["-options_file", csph_run.options("noh-cylindrical-1d"), "-csph_h", -1,
                                "-csph_output", path("bad.h5")], ranks=2, check=False)
lines = [l for l in err.splitlines() if l.startswith("csph:")]
C.check(code == 2 and len(lines) == 1 and "-csph_h" in lines[0],
        "bad input on 2 ranks: exit %d, %d line(s): %s" % (code, len(lines), lines[0] if lines else err[-200:]))
C.finish()
