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


def write_synthetic(path, geometry, h, snapshots, scene, material_names, options=None, fixed_strings=False):
    """Writes a csph-schema HDF5 file without running csph (the python tools'
    tests build the fields they check against): root attributes as csph
    writes them, one /snapshots/NNNNNNNN group per (step, time, arrays) of
    `snapshots`, in the order given.  material_names: a list (joined with
    commas) or the attribute's text; fixed_strings: fixed-length (numpy
    bytes) string attributes instead of variable-length ones, as some HDF5
    writers store them."""
    import h5py
    import numpy as np

    def text(s):
        return np.bytes_(s) if fixed_strings else s
    if not isinstance(material_names, str):
        material_names = ",".join(material_names)
    with h5py.File(path, "w") as f:
        f.attrs["geometry"] = text(geometry)
        f.attrs["h"] = float(h)
        f.attrs["units"] = text("cm, g, us (pressure Mbar)")
        f.attrs["scene"] = text(scene)
        f.attrs["options"] = text(options if options is not None else f"-csph_scene {scene} -csph_h {h}")
        f.attrs["material_names"] = text(material_names)
        grp = f.create_group("snapshots")
        for step, time, arrays in snapshots:
            g = grp.create_group(f"{step:08d}")
            g.attrs["time"] = float(time)
            g.attrs["step"] = int(step)
            for name, values in arrays.items():
                g.create_dataset(name, data=values)


def png_stats(path):
    """What a PNG shows: (fraction of pixels that are not the background,
    number of distinct colours among them, the RGB image as floats).  The
    background is the colour of the corner pixel."""
    import matplotlib.image
    import numpy as np
    img = matplotlib.image.imread(path)[..., :3]
    background = np.all(np.abs(img - img[0, 0]) < 0.03, axis=-1)
    colours = len(np.unique((img[~background] * 255).astype(np.uint8).reshape(-1, 3), axis=0))
    return 1.0 - background.mean(), colours, img


def png_not_blank(path, min_drawn=0.02, min_colours=20):
    """(ok, description): the file is a PNG with at least `min_drawn` of its
    pixels drawn in at least `min_colours` colours (a colour map in use)."""
    import os
    if not os.path.isfile(path):
        return False, "%s: not written" % path
    with open(path, "rb") as f:
        if f.read(8) != b"\x89PNG\r\n\x1a\n":
            return False, "%s: not a PNG" % path
    drawn, colours, img = png_stats(path)
    return (drawn >= min_drawn and colours >= min_colours,
            "%s: %dx%d, %.1f%% drawn, %d colours" % (os.path.basename(path), img.shape[1], img.shape[0], 100 * drawn, colours))


PYTHON_TOOLS = os.path.join(SOURCE, "python")


def run_tool(args, timeout=120):
    """Runs python/NAME.py ARGS as a program (its shebang and execute bit,
    not through sys.executable); returns the CompletedProcess."""
    env = dict(os.environ, MPLBACKEND="Agg")
    return subprocess.run([os.path.join(PYTHON_TOOLS, args[0])] + [str(a) for a in args[1:]], capture_output=True,
                          text=True, timeout=timeout, env=env)


def free_surface(args, name, env=None):
    """The one-dimensional version of a Cu-Al run: csph with `args` (the scene's
    options file and any others) and then options/impact-cu-al-wide.opts, into
    WORK/NAME.h5; returns python/free_surface_metrics.py's figures (a dict:
    u_fs_km_s, rear_row and second_row with peak_km_s, peak_over_u_fs, ...)."""
    import json
    out, js = os.path.join(WORK, name + ".h5"), os.path.join(WORK, name + ".json")
    run(list(args) + ["-options_file", options("impact-cu-al-wide"), "-csph_output", out], env=env, timeout=300)
    p = run_tool(["free_surface_metrics.py", out, "--out", js])
    if p.returncode != 0:
        raise RuntimeError("free_surface_metrics.py failed (%d): %s" % (p.returncode, p.stderr[-2000:]))
    with open(js) as f:
        return json.load(f)


def one_line_error(p):
    """(ok, stderr): a refusal as the tools must give it: exit status 2, one
    line on stderr, no traceback."""
    err = p.stderr.strip()
    return p.returncode == 2 and len(err.splitlines()) == 1 and "Traceback" not in err, err
