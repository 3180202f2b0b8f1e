#!/usr/bin/python3
# labels: integration;python
# timeout: 300
"""Self-contained test of the python/ post-processing tools.

Builds synthetic csph HDF5 files that follow the output schema -- a cyl1d run
whose final density is the exact cylindrical Noh profile at t=60 on shells of
spacing 0.25, an rz run holding the exact spherical profile on a 0.7 grid,
and deliberately wrong variants -- then checks the reader (csph_h5), the
exact solution (noh_exact), the metrics (noh_metrics, as functions and CLI)
and every plot_noh.py command.  No csph binary is needed.

Run from the source root:  /usr/bin/python3 tests/integration/test_python_tools.py
Plots go to $CSPH_WORK/python_tools if CSPH_WORK is set, else a temp dir.
"""

import json
import os
import subprocess
import sys
import tempfile
import traceback

PYTHON_DIR = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                           "..", "..", "python"))
sys.path.insert(0, PYTHON_DIR)

import h5py  # noqa: E402
import numpy as np  # noqa: E402

import csph_h5  # noqa: E402
import csph_run  # noqa: E402
import noh_exact  # noqa: E402
import noh_metrics  # noqa: E402

T_FINAL = 60.0
GAMMA = 5.0 / 3.0
CYL_DR = 0.25          # shell spacing, cm (two particles per h)
CYL_H = 0.5
RZ_DX = 0.7            # grid spacing, cm (one particle per h)
RZ_H = 0.7
R_OUT = 40.0           # outer radius at t=60 of a cloud of initial radius 100


# --------------------------------------------------------------------------
# Synthetic files
# --------------------------------------------------------------------------

def write_run(path, geometry, h, snapshots, scene="noh", fixed_strings=False):
    """A csph-schema HDF5 file; snapshots is a list of (step, time, arrays)."""
    csph_run.write_synthetic(path, geometry, h, snapshots, scene, "ideal_gas, dummy",
                             options=f"-scene {scene} -h {h}", fixed_strings=fixed_strings)


def noh_state(R, t, nu, mass, unit_vectors, vel_names):
    """Exact Noh fields at radii R; velocity split along unit_vectors."""
    rho = noh_exact.density(R, t, nu, GAMMA)
    e = noh_exact.energy(R, t, nu, GAMMA)
    p = noh_exact.pressure(R, t, nu, GAMMA)
    vR = noh_exact.velocity(R, t, nu, GAMMA)
    out = {"rho": rho, "e": e, "p": p, "c": np.sqrt(GAMMA * p / rho),
           "mass": mass, "material": np.zeros(len(R), dtype=np.int32),
           "id": np.arange(len(R), dtype=np.int64)}
    for name, unit in zip(vel_names, unit_vectors):
        out[name] = vR * unit
    return out


def initial_radius(R, t, nu):
    """Exact Lagrangian map back to t=0 for the Noh flow: pre-shock particles
    moved inwards by u0 t; shocked ones were compressed by (rho_post/rho0)^(1/nu)."""
    rs = noh_exact.shock_radius(t, nu, GAMMA)
    ratio = (noh_exact.postshock_density(nu, GAMMA)) ** (1.0 / nu)
    return np.where(R < rs, ratio * R, R + t)


def cyl1d_file(path, t_profile=T_FINAL, rho_factor=1.0, e_factor=1.0):
    """cyl1d run: exact nu=2 profile at t_profile stored as time T_FINAL."""
    r = np.arange(0.5 * CYL_DR, R_OUT, CYL_DR)
    rho = noh_exact.density(r, t_profile, 2, GAMMA)
    mass = rho * 2.0 * np.pi * r * CYL_DR        # per unit length
    final = noh_state(r, t_profile, 2, mass, [np.ones_like(r)], ["v_r"])
    final["r"] = r
    final["rho"] = final["rho"] * rho_factor
    final["e"] = final["e"] * e_factor
    r0 = initial_radius(r, t_profile, 2)
    init = noh_state(r0, 0.0, 2, mass, [np.ones_like(r)], ["v_r"])
    init["r"] = r0
    write_run(path, "cyl1d", CYL_H, [(0, 0.0, init), (2400, T_FINAL, final)])


def rz_file(path, rho_factor=1.0):
    """rz run: exact nu=3 profile at T_FINAL on a square (r, z) grid."""
    n = int(R_OUT / RZ_DX) + 1
    rr, zz = np.meshgrid((np.arange(n) + 0.5) * RZ_DX,
                         (np.arange(-n, n) + 0.5) * RZ_DX, indexing="ij")
    keep = np.hypot(rr, zz) <= R_OUT
    r, z = rr[keep], zz[keep]
    R = np.hypot(r, z)
    rho = noh_exact.density(R, T_FINAL, 3, GAMMA)
    mass = rho * 2.0 * np.pi * r * RZ_DX * RZ_DX   # whole torus
    final = noh_state(R, T_FINAL, 3, mass, [r / R, z / R], ["v_r", "v_z"])
    final.update(r=r, z=z)
    final["rho"] = final["rho"] * rho_factor
    # The N x 3 arrays csph writes for ParaView (plotted as their norm).
    final["velocity"] = np.column_stack([final["v_r"], final["v_z"], np.zeros_like(r)])
    scale = initial_radius(R, T_FINAL, 3) / R
    init = noh_state(R * scale, 0.0, 3, mass, [r / R, z / R], ["v_r", "v_z"])
    init.update(r=r * scale, z=z * scale)
    # Snapshots written out of order on purpose: the reader must sort them.
    write_run(path, "rz", RZ_H, [(1500, T_FINAL, final), (0, 0.0, init),
                                 (700, 28.0, init)], fixed_strings=True)


# --------------------------------------------------------------------------
# Tests
# --------------------------------------------------------------------------

class Context:
    """Paths shared by the tests."""

    def __init__(self, workdir):
        self.dir = workdir
        self.cyl = os.path.join(workdir, "cyl1d_exact.h5")
        self.cyl_low = os.path.join(workdir, "cyl1d_low.h5")
        self.cyl_late = os.path.join(workdir, "cyl1d_late_shock.h5")
        self.rz = os.path.join(workdir, "rz_exact.h5")
        self.rz_low = os.path.join(workdir, "rz_low.h5")
        cyl1d_file(self.cyl)
        cyl1d_file(self.cyl_low, rho_factor=0.9, e_factor=1.1)
        cyl1d_file(self.cyl_late, t_profile=66.0)
        rz_file(self.rz)
        rz_file(self.rz_low, rho_factor=0.9)


def close(a, b, tol, what):
    assert abs(a - b) <= tol, f"{what}: got {a!r}, expected {b!r} +- {tol}"


def test_exact_solution(ctx):
    for nu, post, pre in ((1, 4.0, 1.0), (2, 16.0, 4.0), (3, 64.0, 16.0)):
        close(noh_exact.postshock_density(nu), post, 1e-12, f"post-shock rho nu={nu}")
        close(float(noh_exact.shock_radius(60.0, nu)), 20.0, 1e-12, "shock radius")
        close(float(noh_exact.density(20.0 + 1e-9, 60.0, nu)), pre, 1e-6,
              f"pre-shock rho at shock nu={nu}")
        close(float(noh_exact.density(5.0, 60.0, nu)), post, 1e-12, "plateau rho")
        close(float(noh_exact.pressure(5.0, 60.0, nu)), post / 3.0, 1e-12,
              "post-shock pressure (gamma-1) rho e")
        close(float(noh_exact.energy(5.0, 60.0, nu)), 0.5, 0, "post-shock e")
        close(float(noh_exact.velocity(25.0, 60.0, nu)), -1.0, 0, "inflow velocity")
        close(float(noh_exact.pressure(25.0, 60.0, nu)), 0.0, 0, "pre-shock p")
    r = np.linspace(0.0, 50.0, 11)
    for f in (noh_exact.density, noh_exact.pressure, noh_exact.velocity,
              noh_exact.energy):
        assert f(r, 60.0, 2).shape == r.shape, f"{f.__name__} not vectorised"
    close(float(noh_exact.density(30.0, 0.0, 3)), 1.0, 1e-12, "t=0 density")


def test_reader_cyl1d(ctx):
    run = csph_h5.open_run(ctx.cyl)
    assert run.geometry == "cyl1d", run.geometry
    close(run.h, CYL_H, 0, "h")
    assert run.material_names == ["ideal_gas", "dummy"], run.material_names
    assert run.attrs["scene"] == "noh" and "Mbar" in run.attrs["units"], run.attrs
    assert run.snapshots() == [(0, 0.0), (2400, T_FINAL)], run.snapshots()
    last = run.snapshot("last")
    assert last.time == T_FINAL and last["time"] == T_FINAL, last.time
    assert last.step == 2400 and last["step"] == 2400, last.step
    assert run.snapshot(0).time == 0.0 and run.snapshot(-1).step == 2400
    assert last.n == 160 and "rho" in last.fields and "time" not in last.fields
    r = csph_h5.radius(last, run.geometry, "cylindrical")
    assert np.array_equal(r, last["r"]), "cyl1d radius must be r"
    vr = csph_h5.radial_velocity(last, run.geometry, "cylindrical")
    assert np.array_equal(vr, last["v_r"]), "cyl1d radial velocity must be v_r"
    try:
        csph_h5.radius(last, run.geometry, "spherical")
    except ValueError:
        pass
    else:
        raise AssertionError("spherical radius of cyl1d should raise")


def test_reader_rz(ctx):
    run = csph_h5.open_run(ctx.rz)   # fixed-length string attributes
    assert run.geometry == "rz" and run.scene == "noh", (run.geometry, run.scene)
    assert run.snapshots() == [(0, 0.0), (700, 28.0), (1500, T_FINAL)], run.snapshots()
    snap = run.snapshot("last")
    R = csph_h5.radius(snap, "rz", "spherical")
    assert np.allclose(R, np.hypot(snap["r"], snap["z"])), "rz spherical radius"
    assert np.array_equal(csph_h5.radius(snap, "rz", "cylindrical"), snap["r"])
    vR = csph_h5.radial_velocity(snap, "rz", "spherical")
    assert np.allclose(vR, noh_exact.velocity(R, T_FINAL, 3)), "rz radial velocity"


def test_radius_planar_cart(ctx):
    x, y, z = np.array([3.0, 0.0, 0.0]), np.array([4.0, 0.0, 2.0]), np.array([12.0, 0.0, 0.0])
    vx, vy, vz = np.array([-3.0, 1.0, 0.0]), np.array([-4.0, 1.0, -2.0]), np.array([1.0, 0.0, 5.0])
    snap = csph_h5.Snapshot({"x": x, "y": y, "z": z, "v_x": vx, "v_y": vy, "v_z": vz},
                            1.0, 1)
    assert np.allclose(csph_h5.radius(snap, "planar2d", "cylindrical"), [5, 0, 2])
    assert np.allclose(csph_h5.radius(snap, "cart3d", "cylindrical"), [5, 0, 2])
    assert np.allclose(csph_h5.radius(snap, "cart3d", "spherical"), [13, 0, 2])
    assert np.allclose(csph_h5.radial_velocity(snap, "planar2d", "cylindrical"),
                       [-5, 0, -2]), "planar2d v.xhat (0 at the origin)"
    assert np.allclose(csph_h5.radial_velocity(snap, "cart3d", "spherical"),
                       [(-9 - 16 + 12) / 13, 0, -2])
    assert np.allclose(csph_h5.speed_squared(snap, "cart3d"), [26, 2, 29])


def check_exact_metrics(path, nu, plateau, h):
    m = noh_metrics.noh_metrics(path, nu=nu)
    close(m["plateau"]["mean"], plateau, 1e-6, f"plateau nu={nu}")
    assert m["plateau"]["n"] > 10, m["plateau"]
    close(m["shock_radius"], 20.0, h, f"shock position nu={nu} (one bin)")
    close(m["shock_radius_measured"], 20.0, h, f"measured-threshold shock nu={nu}")
    close(m["preshock"]["max"], 0.0, 1e-9, f"pre-shock deviation nu={nu}")
    assert m["preshock"]["n"] > 10, m["preshock"]
    close(m["l1"]["abs"], 0.0, 1e-9, f"L1 nu={nu}")
    close(m["energy"]["rel_change"], 0.0, 1e-9, f"energy change nu={nu}")
    assert m["energy"]["first"] > 0, m["energy"]
    return m


def test_metrics_cyl1d_exact(ctx):
    m = check_exact_metrics(ctx.cyl, 2, 16.0, CYL_H)
    assert m["windows"]["plateau"] == [5.0, 18.0] and m["windows"]["l1"] == [2.0, 60.0]
    close(m["exact"]["shock_threshold"], 10.0, 1e-9, "nu=2 shock threshold")
    # Energy per unit length: 0.5 u0^2 per unit mass everywhere.
    mass = csph_h5.open_run(ctx.cyl).snapshot("last")["mass"].sum()
    close(m["energy"]["last"], 0.5 * mass, 1e-9 * mass, "cyl1d energy")


def test_metrics_rz_exact(ctx):
    m = check_exact_metrics(ctx.rz, 3, 64.0, RZ_H)
    assert m["windows"]["plateau"] == [8.0, 18.0], m["windows"]
    close(m["exact"]["shock_threshold"], 40.0, 1e-9, "nu=3 shock threshold")
    assert m["nu"] == 3 and noh_metrics.noh_metrics(ctx.rz)["nu"] == 3, "default nu"


def test_metrics_detect_low_density(ctx):
    for path, nu, post in ((ctx.cyl_low, 2, 16.0), (ctx.rz_low, 3, 64.0)):
        m = noh_metrics.noh_metrics(path, nu=nu)
        close(m["plateau"]["mean"], 0.9 * post, 1e-6, f"low plateau nu={nu}")
        assert abs(m["plateau"]["mean"] - post) > 0.05 * post, "plateau error undetected"
        close(m["preshock"]["max"], 0.1, 1e-9, f"low pre-shock deviation nu={nu}")
        close(m["l1"]["rel"], 0.1, 1e-9, f"low L1 relative nu={nu}")
        assert m["l1"]["abs"] > 0.3, m["l1"]
    m = noh_metrics.noh_metrics(ctx.cyl_low, nu=2)
    assert m["energy"]["rel_change"] > 0.01, f"energy gain undetected: {m['energy']}"


def test_metrics_detect_shock_offset(ctx):
    m = noh_metrics.noh_metrics(ctx.cyl_late, nu=2)
    close(m["shock_radius"], 22.0, CYL_H, "displaced shock")
    assert m["preshock"]["max"] > 0.01, m["preshock"]
    # Custom windows and bin width are honoured.
    m = noh_metrics.noh_metrics(ctx.cyl, nu=2, plateau=(1, 10), l1=(30, 35),
                                preshock=(30, 35), bin_width=1.0)
    assert m["windows"] == {"plateau": [1.0, 10.0], "preshock": [30.0, 35.0],
                            "l1": [30.0, 35.0]}, m["windows"]
    assert m["bin_width"] == 1.0 and m["l1"]["n"] == 20, m["l1"]
    close(m["shock_radius"], 20.0, 1.0, "shock with 1 cm bins")


def _env():
    env = dict(os.environ, MPLBACKEND="Agg")
    env["PYTHONPATH"] = PYTHON_DIR + os.pathsep + env.get("PYTHONPATH", "")
    return env


def _run(args):
    proc = subprocess.run([sys.executable] + args, capture_output=True, text=True,
                          env=_env(), timeout=90)
    assert proc.returncode == 0, f"{args} failed ({proc.returncode}):\n{proc.stderr}"
    return proc


def test_metrics_cli(ctx):
    proc = _run([os.path.join(PYTHON_DIR, "noh_metrics.py"), ctx.cyl_low, "--nu", "2",
                 "--plateau", "6", "17", "--preshock", "25", "60"])
    out = json.loads(proc.stdout)
    ref = noh_metrics.noh_metrics(ctx.cyl_low, nu=2, plateau=(6, 17))
    close(out["plateau"]["mean"], ref["plateau"]["mean"], 1e-12, "CLI plateau")
    close(out["shock_radius"], ref["shock_radius"], 1e-12, "CLI shock")
    assert out["windows"]["plateau"] == [6.0, 17.0], out["windows"]
    proc = _run(["-c", "import noh_metrics, noh_exact, csph_h5, plot_noh"])
    assert proc.stdout == "" and proc.stderr == "", "imports must have no side effects"


def _check_png(path, min_colours=5):
    ok, what = csph_run.png_not_blank(path, min_colours=min_colours)
    assert ok, f"blank or missing plot: {what}"
    size = os.path.getsize(path)
    assert size > 10_000, f"{path} too small ({size} bytes)"


def test_help_every_script(ctx):
    scripts = sorted(f for f in os.listdir(PYTHON_DIR) if f.endswith(".py"))
    assert "csph_h5.py" in scripts and len(scripts) >= 10, scripts
    for name in scripts:
        path = os.path.join(PYTHON_DIR, name)
        with open(path) as f:
            first = f.readline().rstrip("\n")
        assert first == "#!/usr/bin/python3", f"{name}: first line {first!r}"
        assert os.access(path, os.X_OK), f"{name}: not executable"
        p = csph_run.run_tool([name, "--help"])
        assert p.returncode == 0 and "usage" in p.stdout.lower() and not p.stderr, \
            f"{name} --help: exit {p.returncode}\n{p.stdout[-300:]}{p.stderr[-1500:]}"
        print(f"     {name} --help: {p.stdout.strip().splitlines()[0]}")


def test_bad_files(ctx):
    missing = os.path.join(ctx.dir, "no_such_file.h5")
    text = os.path.join(ctx.dir, "not_hdf5.h5")
    with open(text, "w") as f:
        f.write("not an HDF5 file\n")
    other = os.path.join(ctx.dir, "other_hdf5.h5")
    with h5py.File(other, "w") as f:
        f.create_dataset("x", data=np.arange(3))
    png = os.path.join(ctx.dir, "bad.png")
    commands = [["csph_h5.py", "info", "{}"], ["csph_h5.py", "plot", "{}", "rho"], ["noh_metrics.py", "{}"],
                ["plot_noh.py", "profile", png, "{}"], ["plot_noh.py", "fig2b", png, "{}"],
                ["impact_metrics.py", "{}", "--kind", "debris"], ["impact_plot.py", png, "{}"]]
    for bad, says in ((missing, "no such file"), (text, "not an HDF5 file"), (other, "not a csph output")):
        # every tool on the missing file; three (each its own reading path) on the others
        for cmd in commands if bad == missing else [commands[0], commands[2], commands[6]]:
            p = csph_run.run_tool([a.replace("{}", bad) for a in cmd])
            ok, err = csph_run.one_line_error(p)
            assert ok and says in err and bad in err, f"{cmd[0]} on {bad}: exit {p.returncode}, stderr:\n{p.stderr}"
        print(f"     {os.path.basename(bad)}: {err}")
    for cmd, says in ((["csph_h5.py", "plot", ctx.cyl, "rho", "--snapshot", "5"], "no snapshot 5"),
                      (["noh_metrics.py", ctx.cyl, "--snapshot", "-3"], "no snapshot -3"),
                      (["plot_noh.py", "fig2a", png, ctx.cyl, missing], "no such file"),
                      (["csph_h5.py", "plot", ctx.cyl, "nope"], "no field 'nope'"),
                      (["csph_h5.py", "plot", ctx.cyl, "rho", "--snapshot", "x"], "snapshot 'x'")):
        p = csph_run.run_tool(cmd)
        ok, err = csph_run.one_line_error(p)
        assert ok and says in err, f"{cmd}: exit {p.returncode}, stderr:\n{p.stderr}"
        print(f"     {' '.join(os.path.basename(a) for a in cmd)}: {err}")
    assert not os.path.exists(png), "a refused command wrote its PNG"


def test_csph_h5_cli(ctx):
    p = csph_run.run_tool(["csph_h5.py", "info", ctx.rz])
    assert p.returncode == 0, p.stderr
    for want in ("geometry rz", "3 snapshots", "material_names", "scene", "rho ", "v_z ", "1500"):
        assert want in p.stdout, f"info lacks {want!r}:\n{p.stdout}"
    for path, args in ((ctx.rz, ["rho"]), (ctx.rz, ["v_z", "--snapshot", "0"]), (ctx.cyl, ["e", "--snapshot", "first"]),
                       (ctx.rz, ["velocity"])):
        out = os.path.join(ctx.dir, f"field_{os.path.basename(path)}_{args[0]}.png")
        if os.path.exists(out):
            os.remove(out)
        p = csph_run.run_tool(["csph_h5.py", "plot", path] + args + ["-o", out])
        assert p.returncode == 0 and p.stdout.strip() == out, f"plot {args}: {p.stderr}"
        _check_png(out, min_colours=50)  # a colour map over the particles
        print(f"     {csph_run.png_not_blank(out)[1]}")
    default = os.path.splitext(ctx.cyl)[0] + "_rho_00002400.png"
    if os.path.exists(default):
        os.remove(default)
    p = csph_run.run_tool(["csph_h5.py", "plot", ctx.cyl, "rho"])
    assert p.returncode == 0 and os.path.exists(default), f"default output name: {p.stdout} {p.stderr}"


def test_plots(ctx):
    plot = os.path.join(PYTHON_DIR, "plot_noh.py")
    jobs = {
        "fig2a.png": ["fig2a", ctx.cyl, ctx.cyl_low, ctx.cyl_late],
        "fig2b.png": ["fig2b", ctx.rz, ctx.rz_low],
        "profile_cyl1d.png": ["profile", ctx.cyl, "--nu", "2"],
        "profile_rz.png": ["profile", ctx.rz_low],
    }
    for name, args in jobs.items():
        out = os.path.join(ctx.dir, name)
        if os.path.exists(out):
            os.remove(out)
        _run([plot, args[0], out] + args[1:])
        _check_png(out)


TESTS = [test_exact_solution, test_reader_cyl1d, test_reader_rz,
         test_radius_planar_cart, test_metrics_cyl1d_exact, test_metrics_rz_exact,
         test_metrics_detect_low_density, test_metrics_detect_shock_offset,
         test_metrics_cli, test_plots, test_help_every_script, test_bad_files, test_csph_h5_cli]


def run_all(workdir):
    ctx = Context(workdir)
    passed = failed = 0
    for test in TESTS:
        try:
            test(ctx)
        except Exception:  # report every failure, keep going
            failed += 1
            print(f"FAIL {test.__name__}")
            traceback.print_exc(file=sys.stdout)
        else:
            passed += 1
            print(f"ok   {test.__name__}")
    print(f"{passed} passed, {failed} failed")
    return 1 if failed else 0


def main():
    with csph_run.work_dir("python_tools") as workdir:
        return run_all(workdir)


if __name__ == "__main__":
    sys.exit(main())
