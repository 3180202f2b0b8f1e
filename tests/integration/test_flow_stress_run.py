#!/usr/bin/python3
# labels: integration;strength
# timeout: 300
"""The rod (options/rod-w-steel.opts) at a coarse h = 0.25 cm to 6 us with
Johnson-Cook (options/rod-johnson-cook.opts, the rod's option set) and with
Steinberg-Guinan on both materials
(-csph_material_NAME_strength, options/materials.opts): runs to the end with
every field finite and plastic flow; the output names the model; every
particle's von Mises stress within the model's flow stress at its own eps_p
(an upper bound: the rate factor at 1e9/s and no thermal softening for JC,
the cap Ymax times the largest pressure factor for SG); the deviators differ
from Table I's epp run (the option acts); the JC run on 2 ranks is the same
bit for bit as on 1 (the strain rates reach the radial return of the owner).
"""
import os

import numpy as np

import csph_run
import csph_h5

C = csph_run.Checks("flow_stress_run")
ROD = ["-options_file", csph_run.options("rod-w-steel"), "-csph_h", 0.25, "-ts_max_time", 6, "-csph_snapshot_dt", 3]
JC = {"tungsten": (1.51e-2, 1.77e-3, 0.12, 0.016), "steel": (7.92e-3, 5.10e-3, 0.26, 0.014)}  # A, B, n, C (materials.opts)
SG = {"tungsten": (2.2e-2, 4.0e-2, 24, 0.19, 0.938, 1.38e-4, 1.29e-6),  # Y0, Ymax, beta, n, A, B, c_v
      "steel": (3.4e-3, 2.5e-2, 43, 0.35, 2.6, 4.5e-4, 4.77e-6)}


def von_mises(s):
    tt = -(s["s_rr"] + s["s_zz"])
    return np.sqrt(1.5 * (s["s_rr"] ** 2 + s["s_zz"] ** 2 + tt ** 2 + 2 * s["s_rz"] ** 2))


def run(tag, model, ranks=1):
    out = os.path.join(csph_run.WORK, "flow_stress_%s.h5" % tag)
    if model == "johnson-cook":  # the rod's Johnson-Cook option set, as a user gives it
        extra = ["-options_file", csph_run.options("rod-johnson-cook")]
    else:
        extra = [] if model == "epp" else ["-csph_material_tungsten_strength", model, "-csph_material_steel_strength", model]
    csph_run.run(ROD + extra + ["-csph_output", out, "-csph_threads", 1], ranks=ranks, timeout=250)
    return out


epp = csph_h5.open_run(run("epp", "epp")).snapshot("last")
paths = {}
for model in ("johnson-cook", "steinberg-guinan"):
    path = paths[model] = run(model, model)
    r = csph_h5.open_run(path)
    b = r.snapshot("last")
    fields = [k for k in b if isinstance(b[k], np.ndarray)]
    C.check(abs(b["time"] - 6) < 1e-9 and all(np.all(np.isfinite(b[k])) for k in fields),
            "%s: ran to t = 6 with every field finite" % model)
    C.check(b["eps_p"].max() > 0.1, "%s: plastic flow (max eps_p %.2f)" % (model, b["eps_p"].max()))
    C.check(str(r.attrs["materials"]).count("strength=" + model) == 2,
            "%s: the output's materials attribute names the model twice" % model)
    # Every model key of the materials file read back as written (PETSc's option names are case-insensitive:
    # no two keys may differ only in case).
    fileval = {}
    for line in open(csph_run.options("materials")):
        w = line.split()
        if len(w) == 2 and w[0].startswith("-csph_material_"):
            fileval[w[0][len("-csph_material_"):]] = w[1]
    read = {}
    for line in str(r.attrs["materials"]).splitlines():
        name, rest = line.split(":", 1)
        for kv in rest.split():
            k, v = kv.split("=")
            if k.startswith(("jc_", "sg_")) or k in ("heat_capacity", "room_temperature"):
                read[name + "_" + k] = v
    bad = [k for k in read if k not in fileval or float(read[k]) != float(fileval[k])]
    C.check(len(read) >= 16 and not bad, "%s: %d model parameters in the output equal to options/materials.opts (differ: %s)"
            % (model, len(read), bad or "none"))
    names = list(r.material_names)
    q = von_mises(b)
    worst = 0.0
    for k, name in enumerate(names):
        sel = b["material"] == k
        eps = np.maximum(b["eps_p"][sel], 0.0)
        if model == "johnson-cook":
            A, B, n, Cr = JC[name]
            bound = (A + B * eps ** n) * (1 + Cr * np.log(1e9))
        else:
            Y0, Ymax, beta, n, Ap, Bt, cv = SG[name]
            eta = b["rho"][sel] / (19.23 if name == "tungsten" else 7.89)
            T = 298 + b["e"][sel] / cv  # e < 0 (below the reference energy) is below room temperature
            factor = np.maximum(1 + Ap * b["p"][sel] / np.cbrt(eta) - Bt * (T - 300), 0.0)
            bound = np.minimum(Y0 * (1 + beta * eps) ** n, Ymax) * factor  # (no melt: an upper bound)
        worst = max(worst, float(np.max(q[sel] - bound * (1 + 1e-6))))
    C.check(worst <= 1e-12, "%s: every von Mises stress within the flow stress at its eps_p (max excess %.2e Mbar)"
            % (model, worst))
    C.check(np.max(np.abs(b["s_zz"] - epp["s_zz"])) > 1e-4, "%s: the deviators differ from Table I's epp run" % model)

two = run("jc_r2", "johnson-cook", ranks=2)
same, n, diff = csph_run.same_snapshots(paths["johnson-cook"], two)
C.check(same, "johnson-cook: 2 ranks bitwise equal to 1 rank (%d datasets; differ: %s)" % (n, diff or "none"))
C.finish()
