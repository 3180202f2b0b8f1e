#!/usr/bin/python3
# labels: integration;strength;impact
# timeout: 900
"""The reduced-resolution impact runs (the same options files, coarser h):
copper disk on aluminium to 6.4 us (h = 0.064) and tungsten rod into steel
to 20 us (h = 0.141). No NaN, total mass exact, axial momentum conserved to
round-off (relative to the run's momentum scale), kinetic + internal energy
(plastic work included) within ~10x what the code achieves, and the
figures of python/impact_metrics.py: the copper's leading edge within 10%
of the impedance-match estimate below (an independent estimate: the
Hugoniots of Table I and the release isentrope, no SPH), the other figures
as regression guards (10% of the values this code gave on 2026-12-16, the
rod's on 2026-12-20 with the default scheme, -csph_scheme limited; the
cloud's radius on 2026-12-24 with the scene's paper viscosity, damage and
Wendland C4 kernel (17.50 mm with the Gaussian); no
independent estimate is made of them). The paper's scheme gave the rod
19.54 mm deep with a 9.65 mm hole at 20 us; test_scheme_paper holds that
scheme to its reference outputs.

The aluminium's leading edge, the bumper's rear row, is checked in one
dimension first: the same scene 15 mm wide (options/impact-cu-al-wide.opts,
python/free_surface_metrics.py, examples/bench/free_surface.sh). There the plate's second row must leave
within 10% of the impedance match's u_fs. The rear row leaves faster: SPH's
free-surface kick, whose size is set by the kernel's support in particle
spacings and does not shrink with h (docs/bench/impact_scheme/README.md, "The
free-surface kick" and "2026-12-24, night"): 1.07-1.09 u_fs at h = 0.16-0.64 mm
with the scene's Wendland C4 kernel (support 2 h), 1.14-1.18 with the
Gaussian (3 h); it is bounded here as a regression guard that the Gaussian
fails. With damage the rear row fails in tension and keeps that speed, so
the cloud's aluminium edge is checked against the one-dimensional rear row
(within 10%: nothing in the axisymmetric cloud may speed it up further, e.g.
an axis jet) and, issue 12's target, against u_fs (within 10%: 1.05 at this
h, 1.07 at full resolution; the Gaussian kernel gave 1.10 and 1.15).
"""
import json
import os
import re
import subprocess

import numpy as np

import csph_run
import csph_h5

# Impedance match for the copper-on-aluminium impact (V = 0.555 cm/us, Table I
# Mie-Gruneisen Hugoniots of options/materials.opts, Us = c0 + s up):
#   rho_Al (c_Al + s_Al u) u = rho_Cu (c_Cu + s_Cu (V - u)) (V - u)
# gives u = 0.3712 cm/us at the interface, P = 1.093 Mbar, a shock in the
# aluminium at Us = 1.087 cm/us, which reaches the bumper's rear face
# (2.87 mm) at t_b = 0.264 us. The rear face then leaves at u plus the
# release from P to 0 along the aluminium's isentrope (de = P/rho^2 drho
# from the Hugoniot state, du = c/rho drho: the Riemann invariant), 0.7646
# cm/us (the doubling rule 2u would give 0.742); the leading debris is that
# face, in free flight: z = -0.287 - 0.7646 (t - t_b) = -49.8 mm at 6.4 us.
# The copper's front face moves at u until the release from the bumper's
# rear face has come back to the interface (through 1.89 mm of shocked
# aluminium at its sound speed, ~0.2 us later: t_r ~ 0.46 us), then at u
# plus the copper's own release from P, 0.562 cm/us:
# z = -(u t_r + 0.562 (t - t_r)) = -35.1 mm. Planar (1D) estimates: the
# centre of the cloud is planar until the lateral release from the disk's
# edge (5.6 mm) arrives, after the shock has crossed the bumper. Measured
# (2026-12-16): at h = 0.064 -48.4 mm, 7.13 km/s (aluminium) and -32.6 mm
# (copper); the full resolution (README) -51.6 mm, 7.9 km/s and -35.2 mm.
MIE_GRUNEISEN = {"aluminum": (2.71, 0.53, 1.5, 1.7), "copper": (8.93, 0.39, 1.5, 2.0)}  # rho0, c0, s, gamma0


def mie_gruneisen(m, rho, e):
    """(P, c) of src/physics/eos.hpp (Gamma rho = Gamma0 rho0; linear branch with E_H = 0 in tension)."""
    rho0, c0, s, g0 = m
    eta = 1 - rho0 / rho
    if eta > 0:
        d = 1 - s * eta
        p_h, k = rho0 * c0 ** 2 * eta / d ** 2, c0 ** 2 * (1 + (s - g0) * eta) / d ** 3
        e_h = 0.5 * p_h * eta / rho0
    else:
        p_h, e_h, k = rho0 * c0 ** 2 * eta, 0.0, c0 ** 2
    p = p_h + g0 * rho0 * (e - e_h)
    return p, np.sqrt(max((1 - eta) ** 2 * (k + g0 * p / rho0), 0.0))


def release_velocity(m, u):
    """The velocity gained releasing from the Hugoniot state of particle
    velocity jump u to P = 0 along the isentrope (midpoint steps in rho)."""
    rho0, c0, s, _ = m
    rho, e, du = rho0 * (c0 + s * u) / (c0 + s * u - u), 0.5 * u * u, 0.0
    step = -1e-5 * rho
    while mie_gruneisen(m, rho, e)[0] > 0:
        p, _ = mie_gruneisen(m, rho, e)
        mid = rho + 0.5 * step
        pm, cm = mie_gruneisen(m, mid, e + 0.5 * step * p / rho ** 2)
        e += step * pm / mid ** 2
        du -= step * cm / mid
        rho += step
    return du


def impedance_match_edges(t, V=0.555, bumper=0.287):
    """(aluminium leading z, its velocity, copper leading z) in mm and km/s at t (us)."""
    al, cu = MIE_GRUNEISEN["aluminum"], MIE_GRUNEISEN["copper"]
    hugoniot = lambda m, u: m[0] * (m[1] + m[2] * u) * u
    lo, hi = 0.0, V
    for _ in range(100):  # bisection for the interface velocity
        u = 0.5 * (lo + hi)
        lo, hi = (lo, u) if hugoniot(al, u) > hugoniot(cu, V - u) else (u, hi)
    us = al[1] + al[2] * u
    t_b = bumper / us
    u_al = u + release_velocity(al, u)
    rho_h = al[0] * us / (us - u)
    t_r = t_b + bumper * al[0] / rho_h / mie_gruneisen(al, rho_h, 0.5 * u * u)[1]
    u_cu = u + release_velocity(cu, V - u)
    return 10 * (-bumper - u_al * (t - t_b)), 10 * u_al, 10 * -(u * t_r + u_cu * (t - t_r))


def bracket(value, centre, what, kind):
    C.check(abs(value - centre) <= 0.1 * abs(centre), "%s %.2f within 10%% of %.2f (%s)" % (what, value, centre, kind))

C = csph_run.Checks("impact_reduced")
# Bounds on the conservation monitors, ~10x the measured (2026-12-16):
# axial momentum 1.1e-15 / 2.3e-16 of its scale (round-off), kinetic +
# internal energy 5.9e-5 / 8.1e-6 (the time integration's error).
for scene, h, tend, target, kind, p_bound, E_bound in [
        ("impact-cu-al", 0.064, 6.4, "aluminum", "debris", 1e-14, 6e-4),
        ("rod-w-steel", 0.141, 20.0, "steel", "penetration", 3e-15, 8e-5)]:
    out = os.path.join(csph_run.WORK, "reduced_%s.h5" % scene)
    mon = os.path.join(csph_run.WORK, "reduced_%s.conservation" % scene)
    _, stdout, _, wall = csph_run.run(["-options_file", csph_run.options(scene), "-csph_h", h, "-ts_max_time", tend,
                                       "-csph_output", out, "-csph_monitor_conservation", "ascii:" + mon],
                                      env={"OMP_NUM_THREADS": "2"}, timeout=800)
    print(stdout.strip().splitlines()[-1])
    run = csph_h5.open_run(out)
    a, b = run.snapshot(0), run.snapshot("last")
    fields = [k for k in b if isinstance(b[k], np.ndarray)]
    C.check(all(np.all(np.isfinite(b[k])) for k in fields) and abs(b["time"] - tend) < 1e-9,
            "%s: ran to t = %g with every field finite (%d particles, %.0f s)" % (scene, b["time"], b["rho"].size, wall))
    C.check(a["mass"].sum() == b["mass"].sum(), "%s: total mass exact" % scene)
    rows = [l for l in open(mon) if l.startswith("step")]
    rel_p = max(abs(float(re.search(r"p_axial \S+ \(rel (\S+)\)", l).group(1))) for l in rows)
    rel_E = max(abs(float(re.search(r"\(rel (\S+)\)\s*$", l).group(1))) for l in rows)
    C.check(rel_p < p_bound, "%s: axial momentum change at most %.1e of the momentum scale over %d steps (< %g)"
            % (scene, rel_p, len(rows), p_bound))
    C.check(rel_E < E_bound, "%s: kinetic + internal energy change at most %.1e (< %g; time-integration error)"
            % (scene, rel_E, E_bound))
    C.check(b["eps_p"].max() > 0.1, "%s: plastic flow happened (max eps_p %.2f)" % (scene, b["eps_p"].max()))
    js = os.path.join(csph_run.WORK, "reduced_%s.json" % scene)
    subprocess.run(["/usr/bin/python3", os.path.join(csph_run.SOURCE, "python", "impact_metrics.py"), out, "--kind", kind,
                    "--target", target, "--out", js], check=True, capture_output=True)
    m = json.load(open(js))
    if kind == "debris":
        lead = m["cloud"]["leading_z_mm"]
        C.check(lead < -20.0, "%s: debris cloud leading edge at %.1f mm, %.2f km/s" % (scene, lead, m["cloud"]["leading_vz_km_s"]))
        z_al, v_al, z_cu = impedance_match_edges(tend)
        # The same options in one dimension (options/impact-cu-al-wide.opts), rows near the axis.
        fs = csph_run.free_surface(["-options_file", csph_run.options(scene), "-csph_h", h], "reduced_free_surface",
                                   env={"OMP_NUM_THREADS": "2"})
        C.check(abs(fs["u_fs_km_s"] - v_al) < 1e-3 * v_al, "free_surface_metrics' u_fs %.3f km/s is this test's %.3f"
                % (fs["u_fs_km_s"], v_al))
        bracket(fs["second_row"]["peak_km_s"], v_al, "1-D plate: second row's peak speed (km/s)", "impedance match")
        kick = fs["rear_row"]["peak_over_u_fs"]
        C.check(1.0 < kick < 1.15, "1-D plate: rear row's peak %.2f km/s = %.3f u_fs, the free-surface kick "
                "(1.085 on 2026-12-24, 1.176 with the Gaussian kernel; regression guard: between 1 and 1.15)"
                % (fs["rear_row"]["peak_km_s"], kick))
        v_1d = fs["rear_row"]["peak_km_s"]
        # the impedance match's free flight of the rear face, at the 1-D rear row's speed instead of u_fs
        bracket(lead, -2.87 + (z_al + 2.87) * v_1d / v_al, "debris leading edge (mm)", "the 1-D rear row in free flight")
        bracket(-m["cloud"]["leading_vz_km_s"], v_1d, "its velocity (km/s)", "the 1-D rear row")
        bracket(-m["cloud"]["leading_vz_km_s"], v_al, "aluminium edge's velocity (km/s)", "impedance match, issue 12")
        bracket(m["by_material"]["copper"]["leading_z_mm"], z_cu, "copper leading edge (mm)", "impedance match")
        bracket(m["cloud"]["max_radius_mm"], 16.22, "cloud radius (mm)", "regression guard")
        bracket(m["hole_diameter_mm"], 20.35, "bumper hole diameter (mm)", "regression guard")
    else:
        C.check(m["final"]["depth_mm"] > 10.0, "%s: crater depth %.1f mm at %g us" % (scene, m["final"]["depth_mm"], tend))
        bracket(m["final"]["depth_mm"], 23.00, "crater depth (mm)", "regression guard")
        bracket(m["hole"]["mean_diameter_mm"], 11.22, "hole mean diameter (mm)", "regression guard")
C.finish()
