#!/usr/bin/python3
# labels: integration;threads
# timeout: 600
"""Threads: a whole run on 2 threads (-csph_threads 2) writes every dataset
of every snapshot bit for bit as the run on 1 thread (README: "the answer
is the same bit for bit on any number of threads"; the unit test
test_threads compares single right-hand sides, this one whole runs, the
time integration, the post-step updates and the output included).

The pair sweep goes parallel only above 4,096 particles (with images;
kParallelThreshold in neighbours/cell_grid.hpp) in blocks of at least
1,024 (kMinBlock in neighbours/pair_sweep.cpp), so the scenes are sized to
give 2 threads 4 blocks: the spherical Noh in RZ at h = 1.4 (8,009 tori,
mirror ghosts at z = 0; continuity and summation density) and the
copper-on-aluminium impact at h = 0.028 (about 5,000 tori, two materials,
strength, radial return).
"""
import os

import csph_h5
import csph_run

C = csph_run.Checks("threads_run")
W = os.path.join(csph_run.WORK, "threads_run")
os.makedirs(W, exist_ok=True)
SCENES = [
    ("noh-spherical-rz", ["-options_file", csph_run.options("noh-spherical-rz"), "-csph_h", 1.4, "-ts_max_time", 6,
                          "-csph_snapshot_dt", 2]),
    ("noh-spherical-rz-summation", ["-options_file", csph_run.options("noh-spherical-rz"), "-csph_h", 1.4,
                                    "-ts_max_time", 4, "-csph_snapshot_dt", 2, "-csph_density", "summation"]),
    ("impact-cu-al", ["-options_file", csph_run.options("impact-cu-al"), "-csph_h", 0.028, "-ts_max_time", 0.4,
                      "-csph_snapshot_dt", 0.2]),
]
for name, args in SCENES:
    files, walls = [], []
    for threads in (1, 2):
        out = os.path.join(W, "%s_%d.h5" % (name, threads))
        _, stdout, _, wall = csph_run.run(args + ["-csph_threads", threads, "-csph_output", out])
        files.append(out)
        walls.append(wall)
    n = csph_h5.open_run(files[0]).snapshot("last")["rho"].size
    ok, count, diff = csph_run.same_snapshots(*files)
    C.check(n > 4 * 1024 and ok and count > 0,
            "%s (%d particles): 2 threads vs 1: %d datasets of %d snapshots bitwise identical%s (%.1f s vs %.1f s)"
            % (name, n, count, len(csph_run.snapshot_datasets(files[0])), "" if ok else ", differing: " + diff,
               walls[1], walls[0]))
C.finish()
