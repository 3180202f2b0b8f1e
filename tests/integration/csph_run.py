"""Shared helpers of the integration tests: run the csph binary, check, report.

Each test script is one ctest entry; it prints one line per check and a
final 'N passed, M failed' line, and exits non-zero when any check failed.
Environment (set by ctest): CSPH_BIN, CSPH_SOURCE, CSPH_WORK.
"""
import contextlib
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time

SOURCE = os.environ.get("CSPH_SOURCE", os.path.normpath(os.path.join(os.path.dirname(__file__), "..", "..")))
sys.path.insert(0, os.path.join(SOURCE, "python"))
BIN = os.environ.get("CSPH_BIN", os.path.join(SOURCE, "build", "csph"))
WORK = os.environ.get("CSPH_WORK", os.path.join(SOURCE, "build", "test-output"))
os.makedirs(WORK, exist_ok=True)


def options(scene):
    return os.path.join(SOURCE, "options", scene + ".opts")


def mpiexec(ranks):
    """The launcher prefix for `ranks` MPI ranks (Open MPI; allowed as root,
    more ranks than cores allowed), or [] for one rank without mpiexec."""
    if ranks == 1:
        return []
    return [os.environ.get("MPIEXEC", "mpiexec"), "--oversubscribe", "-n", str(ranks)]


def singleton_mpi_env(session_dir=None):
    """Open MPI settings for a one-rank run without mpiexec: its singleton
    start-up otherwise spawns a daemon (0.5-1 s a run; most of a short run's
    wall time) and hwloc probes for X displays. Isolated singletons all have
    job 0, so they share one session directory under /tmp, which each
    removes at its end: concurrent runs (ctest -j, other worktrees) then
    fail in MPI_Init ("Local abort before MPI_INIT completed") or print mmap
    errors of the shared file pointer component sm, which keeps a file there,
    and H5Fcreate can fail. So each run gets its own session_dir (run()
    makes one), and sm is left out. Ignored by other MPI implementations;
    the caller's environment overrides them."""
    env = {"OMPI_MCA_ess_singleton_isolated": "1", "OMPI_MCA_btl": "self", "OMPI_MCA_pml": "ob1",
           "OMPI_MCA_sharedfp": "^sm", "HWLOC_COMPONENTS": "-gl"}
    if session_dir:
        env["OMPI_MCA_orte_tmpdir_base"] = session_dir
    return env


def run(args, timeout=600, check=True, env=None, ranks=1):
    """Runs csph with the given arguments (on `ranks` MPI ranks through
    mpiexec when ranks > 1); returns (returncode, stdout, stderr, seconds)."""
    e = dict(os.environ)
    e.setdefault("OMP_NUM_THREADS", "1")
    e.setdefault("OMP_WAIT_POLICY", "PASSIVE")
    session = tempfile.mkdtemp(prefix="csph_ompi_") if ranks == 1 else None
    if ranks == 1:
        for k, v in singleton_mpi_env(session).items():
            e.setdefault(k, v)
    if ranks > 1:
        e.setdefault("OMPI_ALLOW_RUN_AS_ROOT", "1")
        e.setdefault("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
    if env:
        e.update(env)
    t0 = time.time()
    try:
        p = subprocess.run(mpiexec(ranks) + [BIN] + [str(a) for a in args], capture_output=True, text=True,
                           timeout=timeout, env=e)
    finally:
        if session:
            shutil.rmtree(session, ignore_errors=True)
    dt = time.time() - t0
    if check and p.returncode != 0:
        raise RuntimeError("csph failed (%d): %s\n%s" % (p.returncode, " ".join(map(str, args)), p.stderr[-2000:]))
    return p.returncode, p.stdout, p.stderr, dt


@contextlib.contextmanager
def work_dir(name):
    """A directory for a test's files: $CSPH_WORK/name when CSPH_WORK is set
    (ctest sets it, so the files stay for inspection), else a temporary one."""
    work = os.environ.get("CSPH_WORK")
    if work:
        path = os.path.join(work, name)
        os.makedirs(path, exist_ok=True)
        yield path
    else:
        with tempfile.TemporaryDirectory(prefix="csph_%s_" % name) as path:
            yield path


def snapshot_datasets(path):
    """{snapshot: {dataset: bytes, "attrs": the snapshot's attributes}} of a csph output file."""
    import h5py
    out = {}
    with h5py.File(path, "r") as f:
        for s, g in f["snapshots"].items():
            out[s] = {k: g[k][()].tobytes() for k in g}
            out[s]["attrs"] = repr(sorted((k, repr(v)) for k, v in g.attrs.items()))
    return out


def same_snapshots(a, b):
    """Compares every dataset (and the attributes) of every snapshot of two
    output files byte for byte: (all equal, number compared, what differs)."""
    A, B = snapshot_datasets(a), snapshot_datasets(b)
    if sorted(A) != sorted(B):
        return False, 0, "snapshots %s vs %s" % (sorted(A), sorted(B))
    n, diff = 0, []
    for s in A:
        for k in A[s]:
            n += 1
            if A[s][k] != B[s].get(k):
                diff.append("%s/%s" % (s, k))
    return not diff, n, ", ".join(diff[:5])


class Checks:
    def __init__(self, name=""):
        self.name = name
        self.passed = 0
        self.failed = 0

    def check(self, ok, what):
        print(("ok    " if ok else "FAIL  ") + what, flush=True)
        if ok:
            self.passed += 1
        else:
            self.failed += 1

    def near(self, value, expected, tol, what):
        ok = value is not None and math.isfinite(value) and abs(value - expected) <= tol
        self.check(ok, "%s: %s (expected %.4g +- %.3g)" % (what, value if value is None else round(value, 4), expected, tol))

    def finish(self):
        print("%d passed, %d failed" % (self.passed, self.failed))
        sys.exit(0 if self.failed == 0 and self.passed > 0 else 1)
