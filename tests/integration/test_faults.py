#!/usr/bin/python3
# labels: integration;faults
# timeout: 300
"""Fault injection: a full disk, a vanished or replaced output, too little
memory, a rank killed, a kill during a checkpoint write.

Every case prints its transcript (command, message, exit status, restart
check) and asserts: the exit status, the one-line message, that nothing
already written is lost (earlier snapshots readable with h5py, the previous
checkpoint whole) and that a restart from the checkpoint left behind ends
bitwise where the uninterrupted run does. A case that cannot run here (not
root, no tmpfs, no mpiexec, no prlimit) prints SKIP and why.

The scene: the reduced copper-on-aluminium impact (943 particles), snapshots
every 0.05 us, checkpoints every 0.1 us, to t = 1 us.
"""
import os
import re
import shutil
import signal
import subprocess
import tempfile
import time

import h5py
import numpy as np

import csph_run

C = csph_run.Checks("faults")
W = os.path.join(csph_run.WORK, "faults")
shutil.rmtree(W, ignore_errors=True)
os.makedirs(W)
SCENE = ["-options_file", csph_run.options("impact-cu-al"), "-csph_h", 0.064, "-csph_snapshot_dt", 0.05,
         "-csph_checkpoint_dt", 0.1, "-ts_max_time", 1.0]
ENV = dict(os.environ, OMP_NUM_THREADS="1", OMP_WAIT_POLICY="PASSIVE", OMPI_ALLOW_RUN_AS_ROOT="1",
           OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
IS_ROOT = os.geteuid() == 0


def path(*names):
    return os.path.join(W, *names)


def command(args, ranks=1):
    return csph_run.mpiexec(ranks) + [csph_run.BIN] + [str(a) for a in args]


def transcript(name, cmd, p_or_status, stderr):
    status = p_or_status
    print("---- %s\n$ %s" % (name, " ".join(os.path.relpath(c) if c.startswith("/") and os.path.exists(c) else c
                                         for c in map(str, cmd))))
    for line in stderr.strip().splitlines():
        print("  " + line)
    print("  [exit status %s]" % status)


def csph_lines(stderr):
    return [l for l in stderr.splitlines() if l.startswith("csph:")]


def run(name, args, ranks=1, timeout=120, prefix=()):
    cmd = list(prefix) + command(args, ranks)
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, env=ENV)
    transcript(name, cmd, p.returncode, p.stderr)
    return p


def snapshots_readable(h5):
    """Every snapshot of the file with every dataset read back: (count, last
    time, last snapshot's datasets); (0, -1, []) when the file cannot be
    read or a snapshot is incomplete (no time attribute, a dataset missing
    or unreadable)."""
    try:
        with h5py.File(h5, "r") as f:
            keys = sorted(f["snapshots"])
            first = sorted(f["snapshots"][keys[0]])
            for k in keys:
                g = f["snapshots"][k]
                if sorted(g) != first or "time" not in g.attrs:
                    print("  snapshot %s is incomplete: %s" % (k, sorted(g)))
                    return 0, -1.0, []
                for d in g:
                    g[d][()]
            return len(keys), float(f["snapshots"][keys[-1]].attrs["time"]), sorted(f["snapshots"][keys[-1]])
    except (OSError, KeyError, IndexError) as e:
        print("  %s: unreadable (%s)" % (h5, e))
        return 0, -1.0, []


def final_snapshot(h5):
    with h5py.File(h5, "r") as f:
        k = sorted(f["snapshots"])[-1]
        g = f["snapshots"][k]
        return k, {d: g[d][()] for d in g}, float(g.attrs["time"])


def restart_matches(name, checkpoint, reference, scene=SCENE):
    """Restarts from (a copy of) the checkpoint on one rank to the end and
    compares the final snapshot's datasets with the uninterrupted run's."""
    d = path(name + "_restart")
    os.makedirs(d, exist_ok=True)
    ck = os.path.join(d, "restart_from.h5")
    try:
        shutil.copy(checkpoint, ck)
        with h5py.File(ck, "r") as f:
            step = int(f["checkpoint"].attrs["step"])
    except (OSError, KeyError) as e:
        C.check(False, "%s: the checkpoint %s is readable (%s)" % (name, checkpoint, e))
        return
    p = run(name + ": restart", scene + ["-csph_restart", ck, "-csph_output", os.path.join(d, "out.h5"),
                                         "-csph_checkpoint", os.path.join(d, "ck.h5")])
    if p.returncode != 0:
        C.check(False, "%s: the restart from step %d ran" % (name, step))
        return
    ka, a, ta = final_snapshot(reference)
    kb, b, tb = final_snapshot(os.path.join(d, "out.h5"))
    same = ka == kb and ta == tb and sorted(a) == sorted(b) and all(a[k].tobytes() == b[k].tobytes() for k in a)
    print("  restart check: from step %d, final snapshot %s t = %g: %d datasets %s" %
          (step, kb, tb, len(b), "bitwise equal" if same else "DIFFER"))
    C.check(same, "%s: the restart from the checkpoint (step %d) ends bitwise where the uninterrupted run does" % (name, step))


class Tmpfs:
    """A small tmpfs at a fresh directory (root only), unmounted at exit."""

    def __init__(self, name, size):
        self.dir = path(name)
        os.makedirs(self.dir)
        self.ok = False
        if not IS_ROOT:
            self.why = "not root (mounting a tmpfs needs root)"
            return
        p = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=" + size, "tmpfs", self.dir], capture_output=True, text=True)
        self.ok = p.returncode == 0
        self.why = "mount -t tmpfs failed: " + p.stderr.strip()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        if self.ok:
            subprocess.run(["umount", self.dir])


def skip(name, why):
    print("SKIP  %s: %s" % (name, why), flush=True)


# ---- the uninterrupted run (the restarts' reference)
t0 = time.time()
REF = path("reference.h5")
p = run("uninterrupted run", SCENE + ["-csph_output", REF, "-csph_checkpoint", path("reference_ck.h5")])
C.check(p.returncode == 0, "the uninterrupted run finished")
ONE_LINE = r"^csph: error: [^\n]+$"


def one_error_line(name, stderr, pattern):
    lines = csph_lines(stderr)
    ok = len(lines) == 1 and re.search(pattern, lines[0]) is not None and "HDF5-DIAG" not in stderr \
        and "Segmentation" not in stderr and "mca_fbtl" not in stderr
    C.check(ok, "%s: one line on the terminal matching '%s'" % (name, pattern))


# ---- 1. the disk fills during a snapshot (no checkpoints: the snapshot is what fails)
name = "tmpfs full during a snapshot"
with Tmpfs("full_snapshot", "1000k") as fs:
    if not fs.ok:
        skip(name, fs.why)
    else:
        out = os.path.join(fs.dir, "out.h5")
        args = SCENE + ["-csph_output", out]  # no -csph_checkpoint: the snapshot is what fails
        p = run(name, args)
        C.check(p.returncode == 4, "%s: exit status 4 (got %d)" % (name, p.returncode))
        one_error_line(name, p.stderr, r"writing snapshot step \d+ \(t = [\d.]+\) to '.*out\.h5': No space left on device; "
                                       r"the half-written snapshot was removed")
        failed_t = float(re.search(r"\(t = ([\d.]+)\)", p.stderr).group(1)) if "(t = " in p.stderr else -1
        n, last_t, fields = snapshots_readable(out)
        print("  output after the failure: %d snapshots, all readable, the last at t = %g" % (n, last_t))
        C.check(n > 1 and last_t < failed_t and "rho" in fields and "id" in fields,
                "%s: the %d earlier snapshots are readable with every dataset, the failed one (t = %g) is gone"
                % (name, n, failed_t))
        if n > 0:
            with h5py.File(REF, "r") as f, h5py.File(out, "r") as g:
                k = sorted(g["snapshots"])[-1]
                C.check(all(f["snapshots"][k][d][()].tobytes() == g["snapshots"][k][d][()].tobytes()
                            for d in f["snapshots"][k]), "%s: the last snapshot kept equals the uninterrupted run's bitwise" % name)

# ---- 2. the disk fills during a checkpoint (1 and 2 ranks)
checkpoint_fill_size = None
for ranks in (1, 2):
    name = "tmpfs full during a checkpoint, %d rank%s" % (ranks, "s" if ranks > 1 else "")
    if ranks > 1 and not shutil.which(os.environ.get("MPIEXEC", "mpiexec")):
        skip(name, "no mpiexec")
        continue
    # Snapshots and checkpoints share the tmpfs; which write finds it full depends on the files'
    # sizes (they change with what a snapshot holds), so the size is searched for: the first of
    # 1000k, 1100k, ... at which a checkpoint is the write that fails on one rank (each trial is
    # a full-disk run of its own; 1200k with the ParaView arrays of 2026-12), used on 2 ranks too.
    if ranks > 1 and checkpoint_fill_size is None:
        C.check(False, "%s: no tmpfs size found on one rank to run it with" % name)
        continue
    sizes = ["%dk" % k for k in range(1000, 2500, 100)] if ranks == 1 else [checkpoint_fill_size]
    found, mounted = False, True
    for size in sizes:
        with Tmpfs("full_checkpoint_%d_%s" % (ranks, size), size) as fs:
            if not fs.ok:
                mounted, why = False, fs.why
                break
            out, ck = os.path.join(fs.dir, "out.h5"), os.path.join(fs.dir, "ck.h5")
            t = time.time()
            p = run(name, SCENE + ["-csph_output", out, "-csph_checkpoint", ck], ranks=ranks, timeout=60)
            elapsed = time.time() - t
            if ranks > 1 or "writing checkpoint" in p.stderr:
                found, checkpoint_fill_size = True, size
                no_tmp_left = not os.path.exists(ck + ".tmp")
                n, last_t, _ = snapshots_readable(out)
                ck_kept = path("full_checkpoint_%d_ck.h5" % ranks)
                if os.path.exists(ck):
                    shutil.copy(ck, ck_kept)
                break
    if not mounted:
        skip(name, why)
        continue
    C.check(found, "%s: a tmpfs size (1000k .. 2400k) at which a checkpoint is the write that finds the disk full" % name)
    if not found:
        continue
    C.check(p.returncode == 4, "%s: exit status 4 (got %d) after %.1f s, no rank left hanging" % (name, p.returncode, elapsed))
    one_error_line(name, p.stderr, r"writing checkpoint '.*ck\.h5\.tmp' \(step \d+\): No space left on device; "
                                   r"the half-written file was removed, the previous checkpoint '.*ck\.h5' is intact")
    C.check(no_tmp_left, "%s: no half-written checkpoint left" % name)
    print("  output after the failure (tmpfs %s): %d snapshots, all readable, the last at t = %g" % (checkpoint_fill_size, n, last_t))
    C.check(n > 1, "%s: the %d snapshots written are readable" % (name, n))
    restart_matches("full_checkpoint_%d" % ranks, ck_kept, REF)

# ---- 2b. the free-space warning: a checkpoint that will not fit is announced
# (at start-up and after each checkpoint) before its write fails
name = "free-space warning before a checkpoint"
with Tmpfs("no_room", "100k") as fs:
    if not fs.ok:
        skip(name, fs.why)
    else:
        p = run(name, SCENE + ["-csph_output", path("no_room.h5"), "-csph_checkpoint", os.path.join(fs.dir, "ck.h5")])
        lines = csph_lines(p.stderr)  # the first checkpoint fits, the second does not: warned after the first
        C.check(len(lines) == 2 and re.match(r"csph: warning: the next checkpoint '.*ck\.h5' needs about [\d.]+ MB, its file "
                                             r"system has [\d.]+ MB free", lines[0]) is not None,
                "%s: one warning line, after the first checkpoint, before the write that fails" % name)
        C.check(p.returncode == 4 and "No space left on device" in lines[-1],
                "%s: the write then fails with exit status 4 (got %d)" % (name, p.returncode))

# ---- 3. the output's directory removed mid-run; the output file replaced
# mid-run; the output's file system remounted read-only mid-run


def run_and_act(name, out, ck, act):
    """Runs the scene, acts on the output once the first checkpoint is
    written, and waits for the run to end: (command, status, stderr)."""
    cmd = command(SCENE + ["-csph_output", out, "-csph_checkpoint", ck])
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, env=ENV)
    deadline = time.time() + 30
    while not os.path.exists(ck) and proc.poll() is None and time.time() < deadline:
        time.sleep(0.002)
    act()
    try:
        _, err = proc.communicate(timeout=60)
    except subprocess.TimeoutExpired:
        proc.kill()
        _, err = proc.communicate()
    transcript(name + " (after the first checkpoint)", cmd, proc.returncode, err)
    return proc.returncode, err


name = "output file system remounted read-only mid-run"
with Tmpfs("readonly", "20m") as fs:
    if not fs.ok:
        skip(name, fs.why)
    else:
        out, ck = os.path.join(fs.dir, "out.h5"), path("readonly_ck.h5")
        def remount_read_only():
            # EBUSY while csph holds a file open for writing (during a snapshot): retry
            for _ in range(2000):
                if subprocess.run(["mount", "-o", "remount,ro", fs.dir], capture_output=True).returncode == 0:
                    return
                time.sleep(0.001)
            print("  could not remount %s read-only" % fs.dir)
        status, err = run_and_act(name, out, ck, remount_read_only)
        C.check(status == 4, "%s: exit status 4 (got %d)" % (name, status))
        one_error_line(name, err, r"opening '.*out\.h5' to write snapshot step \d+ \(t = [\d.]+\): Read-only file system")
        n, last_t, _ = snapshots_readable(out)
        print("  output after the failure: %d snapshots, all readable, the last at t = %g" % (n, last_t))
        C.check(n >= 1, "%s: the %d snapshots written are readable" % (name, n))
        restart_matches("readonly", ck, REF)
for name, act, pattern in [
        ("output directory removed mid-run", lambda d, out: shutil.rmtree(d),
         r"writing snapshot step \d+ \(t = [\d.]+\) to '.*out\.h5': the file was removed under the run "
         r"\(its directory '.*' no longer exists\)"),
        ("output file replaced mid-run", lambda d, out: (shutil.copy(REF, out + ".other"), os.rename(out + ".other", out)),
         r"writing snapshot step \d+ \(t = [\d.]+\) to '.*out\.h5': the file was replaced under the run")]:
    tag = name.split()[2]
    d = path("vanish_" + tag)
    os.makedirs(d)
    out, ck = os.path.join(d, "out.h5"), path("vanish_%s_ck.h5" % tag)
    status, err = run_and_act(name, out, ck, lambda: act(d, out))
    C.check(status == 4, "%s: exit status 4 (got %d)" % (name, status))
    one_error_line(name, err, pattern)
    restart_matches("vanish_" + tag, ck, REF)

# ---- 4. too little memory: refused at start-up; an allocation failing later
name = "ulimit -v too small"
if not shutil.which("prlimit"):
    skip(name, "no prlimit (util-linux)")
else:
    # The case scaled down 4x: the rod at -csph_h 0.016 (445,000 tori,
    # about 0.8 GB with the paper's scheme, 2.7 GB estimated with the default's
    # kept pairs) under a 1 GB address-space limit.
    rod = ["-options_file", csph_run.options("rod-w-steel"), "-csph_h", 0.016, "-csph_output", path("rod.h5")]
    limit = ["prlimit", "--as=1000000000"]
    t = time.time()
    p = run(name + ": refused at start-up", rod, prefix=limit)
    C.check(p.returncode == 5 and time.time() - t < 30, "%s: refused with exit status 5 (got %d) in %.1f s"
            % (name, p.returncode, time.time() - t))
    one_error_line(name, p.stderr, r"not enough memory: the run needs about [\d.]+ [MG]B per rank \(estimated\), "
                                   r"the address-space limit \(ulimit -v\) .* allows \d+ MB")
    C.check(not os.path.exists(path("rod.h5")), "%s: refused before writing anything" % name)
    p = run(name + ": -csph_memory_check no", rod + ["-csph_memory_check", "no", "-ts_max_steps", 1],
            prefix=["prlimit", "--as=600000000"])
    C.check(p.returncode == 5, "%s, check overridden: exit status 5 (got %d)" % (name, p.returncode))
    one_error_line(name + ", check overridden", p.stderr, r"out of memory while [a-z ]+ \(estimated peak")

# ---- 5. a rank killed with SIGKILL in a 2-rank run
name = "rank killed (SIGKILL) in a 2-rank run"
if not shutil.which(os.environ.get("MPIEXEC", "mpiexec")):
    skip(name, "no mpiexec")
else:
    out, ck = path("killed_rank.h5"), path("killed_rank_ck.h5")
    cmd = command(SCENE + ["-csph_output", out, "-csph_checkpoint", ck], ranks=2)
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, env=ENV)
    deadline = time.time() + 30
    while not os.path.exists(ck) and proc.poll() is None and time.time() < deadline:
        time.sleep(0.002)
    children = open("/proc/%d/task/%d/children" % (proc.pid, proc.pid)).read().split() if proc.poll() is None else []
    binary = os.path.realpath(csph_run.BIN)
    victims = [int(c) for c in children if os.path.realpath("/proc/%s/exe" % c) == binary]
    t = time.time()
    if victims:
        os.kill(victims[-1], signal.SIGKILL)
    try:
        _, err = proc.communicate(timeout=30)
        ended = True
    except subprocess.TimeoutExpired:
        proc.kill()
        _, err = proc.communicate()
        ended = False
    transcript(name + " (rank pid %s killed after the first checkpoint)" % (victims[-1] if victims else "?"), cmd,
               proc.returncode, "\n".join(err.strip().splitlines()[:6]))
    C.check(bool(victims), "%s: a rank was killed mid-run" % name)
    C.check(ended and proc.returncode != 0, "%s: the job ended (exit status %s) %.1f s after the kill"
            % (name, proc.returncode, time.time() - t))
    restart_matches("killed_rank", ck, REF)

# ---- 6. SIGKILL and SIGTERM during a checkpoint write
# Checkpoints every step of a larger impact: most of the wall time is spent
# writing them, so a signal sent at a random moment lands in a write; the
# case retries until the kill leaves a half-written ck.h5.tmp (the proof that
# it was mid-write). With the signal handling of SIGTERM (a checkpoint of the
# last completed step, exit non-zero) the checkpoint is whole as well.
BIG = ["-options_file", csph_run.options("impact-cu-al"), "-csph_h", 0.032, "-csph_snapshot_dt", 0.5,
       "-csph_checkpoint_dt", 0.002, "-ts_max_time", 0.08]
big_ref = path("big_reference.h5")
p = run("uninterrupted run, checkpoints every step", BIG + ["-csph_output", big_ref, "-csph_checkpoint",
                                                            path("big_reference_ck.h5")])
for sig in (signal.SIGKILL, signal.SIGTERM):
    name = "%s during a checkpoint write" % sig.name
    out, ck = path("sig_%s.h5" % sig.name), path("sig_%s_ck.h5" % sig.name)
    mid_write = False
    for attempt in range(8):
        for f in (out, ck, ck + ".tmp"):
            if os.path.exists(f):
                os.remove(f)
        cmd = command(BIG + ["-csph_output", out, "-csph_checkpoint", ck])
        proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, env=ENV)
        deadline = time.time() + 30
        while not os.path.exists(ck) and proc.poll() is None and time.time() < deadline:
            time.sleep(0.001)
        while not os.path.exists(ck + ".tmp") and proc.poll() is None and time.time() < deadline:
            pass
        proc.send_signal(sig)
        _, err = proc.communicate(timeout=60)
        mid_write = os.path.exists(ck + ".tmp") or sig == signal.SIGTERM
        if mid_write:
            break
    transcript(name + " (attempt %d)" % (attempt + 1), cmd, proc.returncode, err)
    C.check(proc.returncode != 0, "%s: the run ended with a non-zero status (%d)" % (name, proc.returncode))
    if sig == signal.SIGKILL:
        C.check(mid_write, "%s: the kill landed in a checkpoint write (ck.h5.tmp left half-written)" % name)
    try:
        with h5py.File(ck, "r") as f:
            g = f["checkpoint"]
            whole = g["state"].shape[0] == g.attrs["n_particles"]
    except (OSError, KeyError) as e:
        print("  %s: unreadable (%s)" % (ck, e))
        whole = False
    C.check(whole, "%s: the checkpoint file is whole" % name)
    restart_matches("sig_" + sig.name, ck, big_ref, BIG)

print("fault suite: %.1f s" % (time.time() - t0))
C.finish()
