#!/usr/bin/python3
# labels: integration;python
# timeout: 300
"""Self-contained test of python/impact_metrics.py and python/impact_plot.py.

Builds synthetic csph HDF5 files in the output schema (rz geometry, cm, g,
us) and checks that the metrics recover what was built into them:

* rod-w-steel-like: a steel half-space z < 0 (r < 2.4 cm, 6.4 cm deep) on a
  square lattice of spacing 0.04 cm (h = 0.08, two particles per h), with a
  cylindrical hole of radius 0.6 cm dug out on the axis whose depth grows
  linearly to 4.6 cm over five snapshots (t = 0 ... 50 us), tungsten
  particles lining the hole wall and floor plus a dense tungsten rod residue
  at the bottom, a few stray fast steel particles inside the hole, and a
  crater lip of steel 0.2 cm high on 0.6 < r < 0.88 cm;
* impact-cu-al-like: an aluminium plate (lattice 0.02 cm, 14 rows, i.e.
  2.8 mm thick) and a copper disk at t = 0; at t = 6.4 us a plate with a
  hole of radius 0.9 cm (and a few stray aluminium particles in it), an
  aluminium debris cylinder r < 1.5 cm, -3.0 < z < -0.4 cm with ballistic
  v_z = z / t, and a copper remnant r < 0.8 cm, -2.0 < z < -1.6 cm.

Then runs the CLI of both scripts and checks the PNGs exist and are > 10 kB.
No csph binary is needed.

Run from the source root:  /usr/bin/python3 tests/integration/test_impact_tools.py
Plots go to $CSPH_WORK/impact_tools if CSPH_WORK is set, else a temp dir.
"""

import json
import math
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

import csph_run  # noqa: E402
import impact_metrics  # noqa: E402

RHO = {"steel": 7.89, "tungsten": 19.23, "copper": 8.93, "aluminum": 2.71}

# Rod scene.
ROD_DX, ROD_H = 0.04, 0.08
HOLE_R, HOLE_DEPTH = 0.6, 4.6          # cm
LIP_H, LIP_R = (0.2, (0.6, 0.88))      # cm
ROD_TIMES = [0.0, 12.5, 25.0, 37.5, 50.0]

# Debris scene.
CU_DX, CU_H = 0.02, 0.036              # 1.8 particles per h
PLATE_T, PLATE_R = 0.287, 3.0
DISK_R, DISK_T, V0 = 0.559, 0.345, 0.555
DEB_T = 6.4
PLATE_HOLE_R = 0.9
DEB_DX = 0.05
DEB_R, DEB_Z = 1.5, (-3.0, -0.4)
REM_R, REM_Z = 0.8, (-2.0, -1.6)


# --------------------------------------------------------------------------
# Synthetic files
# --------------------------------------------------------------------------

def lattice(r_max, z_top, z_bot, dx, r_min=0.0):
    """Particle centres (r, z) = ((i+1/2) dx, z_top - (j+1/2) dx) inside the box."""
    r = (np.arange(int(round(r_max / dx)) + 1) + 0.5) * dx
    r = r[(r > r_min) & (r < r_max)]
    z = z_top - (np.arange(int(round((z_top - z_bot) / dx)) + 1) + 0.5) * dx
    z = z[z > z_bot]
    rr, zz = np.meshgrid(r, z, indexing="ij")
    return rr.ravel(), zz.ravel()


class Particles:
    """Accumulates particles of several materials for one snapshot."""

    def __init__(self, names):
        self.names = names
        self.cols = {k: [] for k in ("r", "z", "v_r", "v_z", "rho", "mass", "material")}

    def add(self, name, r, z, dx, v_z=0.0, v_r=0.0):
        r, z = np.asarray(r, float), np.asarray(z, float)
        n = r.size
        rho = RHO[name]
        self.cols["r"].append(r)
        self.cols["z"].append(z)
        self.cols["v_r"].append(np.broadcast_to(np.asarray(v_r, float), (n,)).copy())
        self.cols["v_z"].append(np.broadcast_to(np.asarray(v_z, float), (n,)).copy())
        self.cols["rho"].append(np.full(n, rho))
        self.cols["mass"].append(rho * 2.0 * np.pi * r * dx * dx)   # whole torus
        self.cols["material"].append(np.full(n, self.names.index(name), dtype=np.int32))

    def arrays(self, strength=True):
        out = {k: np.concatenate(v) for k, v in self.cols.items()}
        n = out["r"].size
        out["material"] = out["material"].astype(np.int32)
        out["id"] = np.arange(n, dtype=np.int64)
        out["e"] = np.zeros(n)
        out["p"] = np.zeros(n)
        out["c"] = np.full(n, 0.45)
        if strength:
            for k in ("s_rr", "s_zz", "s_rz", "s_tt", "eps_p"):
                out[k] = np.zeros(n)
        return out


def write_run(path, h, names, scene, snapshots):
    """csph-schema HDF5 file (rz); snapshots is a list of (step, time, arrays)."""
    csph_run.write_synthetic(path, "rz", h, snapshots, scene, names)


def hole_depth(t):
    return HOLE_DEPTH * t / ROD_TIMES[-1]


def rod_snapshot(t, names):
    """Steel block with the hole of depth hole_depth(t), tungsten lining, lip."""
    P = Particles(names)
    D = hole_depth(t)
    r, z = lattice(2.4, 0.0, -6.4, ROD_DX)
    hole = (r < HOLE_R) & (z > -D)
    P.add("steel", r[~hole], z[~hole], ROD_DX)
    if D > 0:
        # Tungsten plated on the wall (the lattice row just inside r = 0.6)
        # and on the floor (the row just above z = -D), plus a dense rod
        # residue r < 0.14 cm, 1 cm long, on the floor.
        wall = hole & (r > HOLE_R - ROD_DX)
        floor = hole & (z < -D + ROD_DX) & ~wall
        residue = hole & (r < 0.14) & (z >= -D + ROD_DX) & (z < -D + 1.0)
        w = wall | floor | residue
        P.add("tungsten", r[w], z[w], ROD_DX, v_z=-0.1)
        # Stray fast steel ejecta inside the hole near the axis.
        rs = np.array([0.05, 0.1, 0.15, 0.3])
        zs = -D * np.array([0.2, 0.4, 0.6, 0.5])
        P.add("steel", rs, zs, ROD_DX, v_z=0.3)
        # Lip growing linearly to LIP_H.
        lip_h = LIP_H * t / ROD_TIMES[-1]
        lr, lz = lattice(LIP_R[1], lip_h, 0.0, ROD_DX, r_min=LIP_R[0])
        P.add("steel", lr, lz, ROD_DX, v_z=0.01)
    else:
        rr, zz = lattice(0.14, 2.912, 0.0, ROD_DX)
        P.add("tungsten", rr, zz, ROD_DX, v_z=-0.358)
    return P.arrays()


def rod_file(path, names=("tungsten", "steel")):
    names = list(names)
    snaps = [(i * 300, t, rod_snapshot(t, names)) for i, t in enumerate(ROD_TIMES)]
    write_run(path, ROD_H, names, "rod-w-steel", snaps)


def debris_file(path, names=("copper", "aluminum")):
    names = list(names)
    P0 = Particles(names)
    r, z = lattice(PLATE_R, 0.0, -PLATE_T, CU_DX)
    P0.add("aluminum", r, z, CU_DX)
    r, z = lattice(DISK_R, DISK_T, 0.0, CU_DX)
    P0.add("copper", r, z, CU_DX, v_z=-V0)

    P1 = Particles(names)
    r, z = lattice(PLATE_R, 0.0, -PLATE_T, CU_DX, r_min=PLATE_HOLE_R)
    P1.add("aluminum", r, z, CU_DX, v_r=0.01)
    # Stray aluminium in the hole, inside the original plate position.
    rs = np.array([0.3, 0.4, 0.5, 0.6, 0.7])
    P1.add("aluminum", rs, np.full(5, -0.1), CU_DX, v_z=-0.2)
    r, z = lattice(DEB_R, DEB_Z[1], DEB_Z[0], DEB_DX)
    P1.add("aluminum", r, z, DEB_DX, v_z=z / DEB_T, v_r=r / DEB_T)
    r, z = lattice(REM_R, REM_Z[1], REM_Z[0], CU_DX)
    P1.add("copper", r, z, CU_DX, v_z=-0.3)
    write_run(path, CU_H, names, "impact-cu-al",
              [(0, 0.0, P0.arrays()), (1175, DEB_T, P1.arrays())])


def true_surface(D, dx=ROD_DX):
    """Where the discrete steel column below a hole of nominal depth D ends:
    half a spacing above the highest remaining lattice row (cm, positive)."""
    z = -(np.arange(int(6.4 / dx) + 1) + 0.5) * dx
    return -(z[z <= -D].max() + 0.5 * dx)


# --------------------------------------------------------------------------
# Checks
# --------------------------------------------------------------------------

def test_roles(C):
    mr = impact_metrics.material_roles
    C.check(mr(["copper", "aluminum"]) == (1, [0]), "material_roles: default target is the last")
    C.check(mr(["copper", "aluminum"], "Aluminium") == (1, [0]),
            "material_roles: 'Aluminium' matches 'aluminum'")
    C.check(mr(["steel", "tungsten"], "steel") == (0, [1]), "material_roles: --target steel first")
    try:
        mr(["tungsten", "steel"], "lead")
        ok = False
    except ValueError:
        ok = True
    C.check(ok, "material_roles: unknown target raises ValueError")


def test_penetration(C, work):
    path = os.path.join(work, "rod_synthetic.h5")
    rod_file(path)
    m = impact_metrics.penetration_metrics(path)
    ref = m["reference"]
    C.check(ref["target"] == "steel" and ref["projectile"] == ["tungsten"],
            f"penetration: target {ref['target']}, projectile {ref['projectile']}")
    C.near(ref["spacing_mm"], ROD_DX * 10, 1e-6, "penetration: lattice spacing (mm)")
    C.near(ref["z_front_mm"], 0.0, 1e-9, "penetration: front face z (mm)")
    C.near(ref["rho_ref"], RHO["steel"], 1e-9, "penetration: reference density")
    C.check(len(m["depth_mm"]) == len(ROD_TIMES), f"penetration: {len(m['depth_mm'])} depths")
    for t, d in zip(m["time_us"], m["depth_mm"]):
        C.near(d, hole_depth(t) * 10, ROD_DX * 10, f"penetration: depth at t = {t:g} us (mm)")
        C.near(d, true_surface(hole_depth(t)) * 10 if t > 0 else 0.0, 0.25 * ROD_DX * 10,
               f"penetration: depth at t = {t:g} us vs the discrete surface (mm)")
    C.near(m["final"]["depth_mm"], 46.0, ROD_DX * 10, "penetration: final depth (mm)")
    C.near(m["rate_km_s"][-1], HOLE_DEPTH * 10 / ROD_TIMES[-1], 0.02,
           "penetration: final rate d(depth)/dt (km/s)")
    C.near(m["bottom_vz_km_s"][-1], 0.0, 1e-9, "penetration: crater floor at rest (km/s)")
    hole = m["hole"]
    dep = np.array(hole["depth_mm"])
    dia = np.array(hole["diameter_mm"])
    mid = (dep > 0.1 * 46) & (dep < 0.9 * 46)
    worst = float(np.max(np.abs(dia[mid] - 12.0))) if mid.any() else math.nan
    C.check(mid.sum() >= 40 and worst <= 2 * ROD_DX * 10,
            f"penetration: hole diameter 12 mm over {int(mid.sum())} slabs, worst error {worst:.3f} mm")
    C.near(hole["mean_diameter_mm"], 12.0, ROD_DX * 10, "penetration: mean hole diameter (mm)")
    C.near(hole["mouth_diameter_mm"], 12.0, 2 * ROD_DX * 10, "penetration: mouth diameter (mm)")
    C.near(m["lip"]["height_mm"], LIP_H * 10, ROD_DX * 10, "penetration: lip height (mm)")
    C.check(LIP_R[0] * 10 < m["lip"]["radius_mm"] < LIP_R[1] * 10,
            f"penetration: lip radius {m['lip']['radius_mm']:.2f} mm within the lip")
    C.near(m["projectile_zmax_mm"][0], 2.912 * 10, ROD_DX * 10,
           "penetration: initial rod tail z (mm)")

    mv = impact_metrics.penetration_metrics(path, weighting="volume", axis_h=2.0)
    C.near(mv["final"]["depth_mm"], 46.0, ROD_DX * 10,
           "penetration: final depth, annulus-volume weighting, r < 2h (mm)")
    C.near(mv["hole"]["mean_diameter_mm"], 12.0, ROD_DX * 10,
           "penetration: mean hole diameter, annulus-volume weighting (mm)")

    # Same file with the materials listed the other way round.
    path2 = os.path.join(work, "rod_synthetic_swapped.h5")
    rod_file(path2, names=("steel", "tungsten"))
    m2 = impact_metrics.penetration_metrics(path2, target="steel")
    C.near(m2["final"]["depth_mm"], m["final"]["depth_mm"], 1e-9,
           "penetration: --target steel with swapped material order gives the same depth")
    return path


def test_debris(C, work):
    path = os.path.join(work, "debris_synthetic.h5")
    debris_file(path)
    m = impact_metrics.debris_metrics(path)
    ref = m["reference"]
    C.check(ref["target"] == "aluminum" and ref["projectile"] == ["copper"],
            f"debris: target {ref['target']}, projectile {ref['projectile']}")
    C.near(ref["thickness_mm"], PLATE_T * 10, CU_DX * 10, "debris: plate thickness (mm)")
    z_rear = ref["z_rear_mm"]
    cl = m["cloud"]
    lead = (DEB_Z[0] + 0.5 * DEB_DX) * 10            # lowest debris row
    C.near(cl["leading_z_mm"], DEB_Z[0] * 10, DEB_DX * 10, "debris: leading edge z (mm)")
    C.near(cl["leading_vz_km_s"], lead / DEB_T, 0.01 * abs(lead / DEB_T),
           "debris: leading-edge v_z (km/s)")
    C.near(cl["length_mm"], z_rear - DEB_Z[0] * 10, DEB_DX * 10, "debris: axial extent (mm)")
    C.near(cl["max_radius_mm"], DEB_R * 10, DEB_DX * 10, "debris: max cloud radius (mm)")
    cu = m["by_material"]["copper"]
    C.near(cu["leading_z_mm"], REM_Z[0] * 10, CU_DX * 10, "debris: copper leading edge z (mm)")
    C.near(m["hole_radius_mm"], PLATE_HOLE_R * 10, CU_DX * 10, "debris: plate hole radius (mm)")
    C.check(m["hole_min_target_r_mm"] < m["hole_radius_mm"],
            f"debris: raw smallest target r {m['hole_min_target_r_mm']:.2f} mm is fooled by strays, "
            "density edge is not")
    p = m["projectile"]
    C.near(p["length_mm"], (REM_Z[1] - REM_Z[0]) * 10, CU_DX * 10, "debris: copper remnant length (mm)")
    C.near(p["r_max_mm"], REM_R * 10, CU_DX * 10, "debris: copper remnant radius (mm)")
    C.near(p["mean_vz_km_s"], -3.0, 1e-9, "debris: copper remnant v_z (km/s)")
    C.near(m["projectile_initial"]["r_max_mm"], DISK_R * 10, CU_DX * 10,
           "debris: initial disk radius (mm)")
    return path


def _run(args):
    p = subprocess.run([sys.executable] + args, capture_output=True, text=True, timeout=100)
    if p.returncode != 0:
        raise RuntimeError(f"{' '.join(args)} failed ({p.returncode}):\n{p.stderr[-2000:]}")
    return p.stdout


def _png(C, path, what, min_colours=5):
    size = os.path.getsize(path) if os.path.exists(path) else 0
    ok, seen = csph_run.png_not_blank(path, min_colours=min_colours)
    C.check(size > 10_000 and ok, f"plot {what}: {size} bytes, {seen}")


def gas_file(path):
    """A small rz ideal-gas file (a Noh-like run), for the refusals."""
    r, z = lattice(1.0, 1.0, -1.0, 0.1)
    n = r.size
    arrays = {"r": r, "z": z, "v_r": -r, "v_z": -z, "rho": np.ones(n), "e": np.zeros(n), "p": np.zeros(n),
              "c": np.zeros(n), "mass": r * 0.01, "material": np.zeros(n, np.int32), "id": np.arange(n)}
    csph_run.write_synthetic(path, "rz", 0.1, [(0, 0.0, arrays)], "noh-spherical-rz", ["gas"])
    return path


def test_refusals(C, work, rod, debris):
    """A Noh tool on an impact file, an impact tool on a gas file: one line, exit 2."""
    gas = gas_file(os.path.join(work, "gas_rz.h5"))
    png = os.path.join(work, "refused.png")
    for cmd, says in ((["plot_noh.py", "profile", png, debris], "not a Noh implosion"),
                      (["plot_noh.py", "fig2b", png, rod], "not a Noh implosion"),
                      (["noh_metrics.py", rod], "not a Noh implosion"),
                      (["impact_metrics.py", gas, "--kind", "penetration"], "not an impact run"),
                      (["impact_plot.py", png, gas], "not an impact run"),
                      (["impact_plot.py", png, debris, "--field", "nope"], "no field 'nope'"),
                      (["impact_plot.py", png, debris, "--snapshot", "7"], "no snapshot 7")):
        p = csph_run.run_tool(cmd)
        ok, err = csph_run.one_line_error(p)
        C.check(ok and says in err and not os.path.exists(png),
                f"refused: {cmd[0]} {' '.join(os.path.basename(a) for a in cmd[1:])}: exit {p.returncode}: {err[-300:]}")


def test_cli(C, work, rod, debris):
    metrics = os.path.join(PYTHON_DIR, "impact_metrics.py")
    plot = os.path.join(PYTHON_DIR, "impact_plot.py")
    out = _run([metrics, rod, "--kind", "penetration", "--target", "steel"])
    jpath = os.path.splitext(rod)[0] + ".json"
    cpath = os.path.splitext(rod)[0] + ".csv"
    C.check(os.path.exists(jpath) and os.path.exists(cpath), "cli penetration: default JSON and CSV written")
    with open(jpath) as f:
        m = json.load(f)
    C.check(json.loads(out)["final"] == m["final"], "cli penetration: printed JSON = written JSON")
    with open(cpath) as f:
        lines = f.read().split()
    C.check(lines[0] == "time_us,depth_mm" and len(lines) == len(ROD_TIMES) + 1,
            f"cli penetration: CSV header and {len(lines) - 1} rows")
    C.near(float(lines[-1].split(",")[1]), 46.0, ROD_DX * 10, "cli penetration: CSV final depth (mm)")
    dj = os.path.join(work, "debris_metrics.json")
    _run([metrics, debris, "--kind", "debris", "--out", dj])
    with open(dj) as f:
        d = json.load(f)
    C.near(d["hole_radius_mm"], PLATE_HOLE_R * 10, CU_DX * 10, "cli debris: --out JSON hole radius (mm)")

    jobs = [
        ("rod particles, final", [os.path.join(work, "rod_final.png"), rod,
                                  "--xlim", "-30", "30", "--ylim", "-64", "5"]),
        ("rod particles, first", [os.path.join(work, "rod_first.png"), rod, "--snapshot", "0",
                                  "--title", "synthetic rod, t=0"]),
        ("debris particles", [os.path.join(work, "debris_final.png"), debris]),
        ("debris particles, horizontal", ["particles", os.path.join(work, "debris_horizontal.png"),
                                          debris, "--horizontal", "--xlim", "-5", "35",
                                          "--ylim", "-25", "25"]),
        ("depth vs time", ["depth", os.path.join(work, "rod_depth.png"), jpath]),
        ("debris coloured by rho", [os.path.join(work, "debris_rho.png"), debris, "--field", "rho"]),
        ("rod coloured by v_z", [os.path.join(work, "rod_vz.png"), rod, "--field", "v_z", "--snapshot", "2"]),
        ("rod coloured by eps_p", [os.path.join(work, "rod_eps_p.png"), rod, "--field", "eps_p"]),
    ]
    for what, args in jobs:
        png = args[1] if args[0] in ("depth", "particles") else args[0]
        if os.path.exists(png):
            os.remove(png)
        _run([plot] + args)
        _png(C, png, what, min_colours=20 if "--field" in args else 5)
    png = os.path.join(work, "debris_field_v_z.png")
    p = csph_run.run_tool(["csph_h5.py", "plot", debris, "v_z", "-o", png])
    C.check(p.returncode == 0, "csph_h5.py plot debris v_z: exit %d %s" % (p.returncode, p.stderr[-300:]))
    _png(C, png, "csph_h5.py plot of v_z", min_colours=20)


def run_all(work):
    C = csph_run.Checks("impact_tools")
    rod = debris = None
    for name, func in (("roles", lambda: test_roles(C)),
                       ("penetration", lambda: test_penetration(C, work)),
                       ("debris", lambda: test_debris(C, work))):
        try:
            value = func()
            if name == "penetration":
                rod = value
            elif name == "debris":
                debris = value
        except Exception:
            C.check(False, f"{name}: exception")
            traceback.print_exc(file=sys.stdout)
    try:
        if rod is None or debris is None:
            raise RuntimeError("synthetic files missing")
        test_cli(C, work, rod, debris)
        test_refusals(C, work, rod, debris)
    except Exception:
        C.check(False, "cli: exception")
        traceback.print_exc(file=sys.stdout)
    print(f"{C.passed} passed, {C.failed} failed")
    return 1 if C.failed or not C.passed else 0


def main():
    with csph_run.work_dir("impact_tools") as workdir:
        return run_all(workdir)


if __name__ == "__main__":
    sys.exit(main())
