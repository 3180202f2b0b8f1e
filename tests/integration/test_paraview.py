#!/usr/bin/python3
# labels: integration;paraview
# timeout: 1500
"""ParaView itself opens csph's output: Debian's pvpython (ParaView 5.11)
on a virtual X display (Xvfb) reads a reduced 1D Noh (cyl1d), RZ Noh and copper-aluminium
impact output with OpenDataFile (the default reader, Xdmf3ReaderS):
every particle at every time step, the arrays (scalars, velocity as a
3-vector, the deviatoric stress as a 6-component tensor in the impact,
material and id as integers) with the values of the HDF5 file; the legacy
XDMF reader and Xdmf3ReaderT read the same; a copy of an .xmf/.h5 pair in
another folder opens from a third working directory (the .xmf names the
.h5 relative to its own folder); and a rendered PNG of the RZ density is not
blank (many colours, both ends of the colour map).  (What the HDF5 file
and the .xmf hold without ParaView: test_output_files.py.)

ParaView is heavy (143 Debian packages, ~800 MB installed, ~3 min): it is not
in examples/setup.sh.  When pvpython or Xvfb is missing, this test
installs them (apt-get install --no-install-recommends paraview
python3-paraview xvfb xauth) if it runs as root and apt can; set
CSPH_PARAVIEW_INSTALL=0 to forbid that.  Otherwise it prints a SKIP line
saying why and exits 77 (ctest reports the test as skipped).
"""
import contextlib
import json
import os
import shutil
import subprocess
import sys
import time

import numpy as np

import csph_run

PACKAGES = ["paraview", "python3-paraview", "xvfb", "xauth"]
HERE = os.path.dirname(os.path.abspath(__file__))
SKIP = 77
#: The reduced runs: options file and options (a few seconds in all).
REDUCED = {
    "noh1d": ["noh-cylindrical-1d", "-csph_h", 2.0, "-ts_max_time", 10, "-csph_snapshot_dt", 5],
    "nohrz": ["noh-spherical-rz", "-csph_h", 5.6, "-ts_max_time", 20, "-csph_snapshot_dt", 10],
    "impact": ["impact-cu-al", "-csph_h", 0.128, "-ts_max_time", 2, "-csph_snapshot_dt", 1],
}


def have_paraview():
    return shutil.which("pvpython") is not None and shutil.which("Xvfb") is not None


def install_paraview():
    """Installs ParaView with apt; returns None, or why it could not."""
    if os.environ.get("CSPH_PARAVIEW_INSTALL", "1") == "0":
        return "CSPH_PARAVIEW_INSTALL=0 forbids installing it"
    if os.geteuid() != 0:
        return "not root, so it cannot be installed here"
    if shutil.which("apt-get") is None:
        return "no apt-get to install it with"
    print("pvpython or Xvfb missing: installing %s (~800 MB, a few minutes)" % " ".join(PACKAGES), flush=True)
    env = dict(os.environ, DEBIAN_FRONTEND="noninteractive")
    cmd = ["apt-get", "-o", "DPkg::Lock::Timeout=900", "install", "-y", "--no-install-recommends"] + PACKAGES
    t0 = time.time()
    p = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=1300)
    if p.returncode != 0:  # a fresh machine may not have the package lists yet
        subprocess.run(["apt-get", "-o", "DPkg::Lock::Timeout=900", "update"], capture_output=True, env=env, timeout=600)
        p = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=1300)
    if p.returncode != 0 or not have_paraview():
        last = (p.stderr.strip().splitlines() or ["?"])[-1]
        return "apt-get install %s failed: %s" % (" ".join(PACKAGES), last)
    print("installed %s in %.0f s" % (" ".join(PACKAGES), time.time() - t0), flush=True)
    return None


def ensure_paraview():
    if have_paraview():
        return
    why = install_paraview()
    if why:
        print("SKIP test_paraview: ParaView (pvpython, Xvfb) is not installed and %s; "
              "install it with: apt-get install -y --no-install-recommends %s" % (why, " ".join(PACKAGES)))
        sys.exit(SKIP)


@contextlib.contextmanager
def virtual_display():
    """An Xvfb server of its own for pvpython (Debian's ParaView renders
    through X only); yields its DISPLAY.  Started directly rather than by
    xvfb-run, whose X authority set-up failed now and then on a loaded
    machine ("bad X server connection")."""
    read, write = os.pipe()
    server = subprocess.Popen(["Xvfb", "-displayfd", str(write), "-screen", "0", "1280x1024x24", "-nolisten", "tcp"],
                              pass_fds=(write,), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    os.close(write)
    with os.fdopen(read) as f:
        number = f.readline().strip()  # written once the server accepts connections
    try:
        if not number:
            raise RuntimeError("Xvfb did not start: %s" % server.stderr.read().decode()[-500:])
        yield ":" + number
    finally:
        server.terminate()
        server.wait(timeout=30)


def h5_snapshots(path):
    import h5py
    with h5py.File(path, "r") as f:
        snaps = [(float(g.attrs["time"]), name) for name, g in f["snapshots"].items()]
    return sorted(snaps)


def h5_last(path):
    import h5py
    with h5py.File(path, "r") as f:
        name = h5_snapshots(path)[-1][1]
        g = f["snapshots"][name]
        return {k: g[k][()] for k in g}, {k: f["xdmf"][k][()] for k in f["xdmf"]}


def make_runs(work):
    """The three reduced runs; {label: h5 path}."""
    opts = csph_run.options
    out = {}
    for label, args in REDUCED.items():
        out[label] = os.path.join(work, label + ".h5")
        csph_run.run(["-options_file", opts(args[0])] + args[1:] + ["-csph_output", out[label]], timeout=300)
    return out


def run_probe(C, xmfs, render, png, cwd):
    out_json = os.path.join(os.path.dirname(png), "paraview_probe.json")
    for old in (out_json, png):
        if os.path.exists(old):
            os.remove(old)
    cmd = ["pvpython", os.path.join(HERE, "paraview_probe.py"), out_json] + xmfs + ["--render", render, png]
    t0 = time.time()
    # A display that drops pvpython's connection ("bad X server connection", seen
    # now and then on a loaded machine) is the X server's failure, not csph's or
    # ParaView's reading: a fresh server, at most five times (three were not
    # enough once, on 2 cores shared by the suite and two benchmark ranks), a
    # second apart; every check below still holds the probe's one successful run.
    for attempt in range(5):
        if attempt:
            time.sleep(1.0)
        with virtual_display() as display:
            p = subprocess.run(cmd, capture_output=True, text=True, timeout=600, cwd=cwd,
                               env=dict(os.environ, DISPLAY=display))
        if p.returncode == 0 or "bad X server connection" not in p.stderr:
            break
        print("    pvpython lost its X display %s (attempt %d): a new Xvfb" % (display, attempt + 1), flush=True)
    if p.returncode != 0:  # what ParaView said (its stack traces left out)
        with open(os.path.join(os.path.dirname(png), "paraview_probe.stderr"), "w") as f:
            f.write(p.stderr)
        said = [l for l in p.stderr.splitlines() if l.strip() and "0x" not in l][:40]
        print("\n".join("    pvpython: " + l for l in said))
    C.check(p.returncode == 0 and os.path.exists(out_json),
            "pvpython ran the probe (%.1f s, exit %d)" % (time.time() - t0, p.returncode))
    if not os.path.exists(out_json):
        C.finish()
    with open(out_json) as f:
        return json.load(f)


def check_file(C, label, xmf, h5, seen, stem):
    snaps = h5_snapshots(h5)
    last, _ = h5_last(h5)
    n = len(last["rho"])
    strength = "s_rr" in last
    r = seen[xmf]
    C.check(r["reader"] == "Xdmf3ReaderS", "%s: OpenDataFile chose %s (the default XDMF 3 reader)" % (label, r["reader"]))
    C.check(r["times"] == [t for t, _ in snaps], "%s: time steps %s (the file's)" % (label, r["times"]))
    want = {"velocity": [3, "double"], "rho": [1, "double"], "p": [1, "double"], "e": [1, "double"],
            "material": [1, "int"], "id": [1, "int"]}
    if strength:
        want.update({"deviatoric_stress": [6, "double"], "eps_p": [1, "double"]})
    for step in r["steps"]:
        arrays = step["arrays"]
        ok = step["points"] == n and step["cells"] == n and all(arrays.get(k) == v for k, v in want.items())
        C.check(ok, "%s t = %g: %d points, %d cells of N = %d; arrays %s" % (
            label, step["time"], step["points"], step["cells"], n,
            ", ".join("%s(%d %s)" % (k, v[0], v[1]) for k, v in sorted(arrays.items()))))
    got = lambda name: np.load("%s.%s.npy" % (stem, name))  # noqa: E731
    C.check(np.array_equal(got("points"), last["points"]), "%s: ParaView's points are the file's (last step)" % label)
    same = all(np.array_equal(got(k), last[k]) for k in ("rho", "id", "material", "velocity"))
    if strength:
        same = same and np.array_equal(got("deviatoric_stress"), last["deviatoric_stress"])
    C.check(same, "%s: rho, id, material, velocity%s equal the file's" % (label, ", stress" if strength else ""))
    C.check(r.get("cell_points") == [0, n - 1], "%s: cell k is particle k (first, last: %s)" % (label, r.get("cell_points")))
    if strength:
        C.check(r["stress_components"] == ["XX", "YY", "ZZ", "XY", "YZ", "XZ"],
                "%s: ParaView names the stress components %s (so XX = s_rr, YY = s_zz, ZZ = s_tt, XY = s_rz)"
                % (label, r["stress_components"]))
    for other in ("XDMFReader", "Xdmf3ReaderT"):
        o = r[other]
        C.check(o["points"] == n and o["times"] == len(snaps) and set(want) <= set(o["arrays"]),
                "%s: %s reads %d points, %d time steps" % (label, other, o["points"], o["times"]))


def check_png(C, png):
    ok, seen = csph_run.png_not_blank(png, min_drawn=0.02, min_colours=50)
    if not os.path.exists(png):
        C.check(False, seen)
        return
    _, _, img = csph_run.png_stats(png)
    red = np.sum((img[..., 0] > 0.6) & (img[..., 2] < 0.35))
    blue = np.sum((img[..., 2] > 0.6) & (img[..., 0] < 0.35))
    C.check(ok and red > 100 and blue > 100,
            "density PNG not blank: %s, %d red and %d blue pixels (both ends of rho): %s" % (seen, red, blue, png))


def main():
    ensure_paraview()
    C = csph_run.Checks("paraview")
    with csph_run.work_dir("paraview") as work:
        files = make_runs(work)
        # A copy of the pair in another folder, opened from a third one.
        moved = os.path.join(work, "moved")
        os.makedirs(moved, exist_ok=True)
        for ext in (".h5", ".xmf"):
            shutil.copy(files["noh1d"][:-3] + ext, os.path.join(moved, "noh1d_copy" + ext))
        with open(os.path.join(moved, "noh1d_copy.xmf")) as f:
            text = f.read()
        with open(os.path.join(moved, "noh1d_copy.xmf"), "w") as f:
            f.write(text.replace("noh1d.h5:", "noh1d_copy.h5:"))
        labels = {"noh1d": files["noh1d"], "nohrz": files["nohrz"], "impact": files["impact"],
                  "noh1d moved": os.path.join(moved, "noh1d_copy.h5")}
        xmfs = {label: h5[:-3] + ".xmf" for label, h5 in labels.items()}
        png = os.path.join(work, "paraview-noh-rz-density.png")
        seen = run_probe(C, list(xmfs.values()), xmfs["nohrz"], png, cwd="/")
        for label, h5 in labels.items():
            stem = os.path.join(work, os.path.splitext(os.path.basename(h5))[0])
            check_file(C, label, xmfs[label], h5, seen, stem)
        check_png(C, png)
    C.finish()


if __name__ == "__main__":
    main()
