#!/usr/bin/python3
# labels: integration;strength
# timeout: 600
"""An elastic compressive wave travels at sqrt((K + 4 mu/3)/rho) within 1.5%.

options/elastic-wave-al.opts: a flyer plate hits a plate of Table I aluminium
at 0.05 km/s (elastic). Near the axis (r < 0.5 cm, before the lateral
release from r = 2 cm arrives) the wave is in uniaxial strain. The front is
where the target particle velocity reaches half its plateau; its depth is
fitted against time over the snapshots, and the slope is the wave speed.
The test also checks that the wave is not the bulk (strengthless) one
and that it stays elastic (no plastic strain).
"""
import os

import numpy as np

import csph_run
import csph_h5

C = csph_run.Checks("elastic_wave")
out = os.path.join(csph_run.WORK, "elastic_wave.h5")
_, stdout, _, wall = csph_run.run(["-options_file", csph_run.options("elastic-wave-al"), "-csph_output", out],
                                  env={"OMP_NUM_THREADS": "2"})
print(stdout.strip().splitlines()[-1])
rho0, C0, mu = 2.71, 0.53, 0.25
K = rho0 * C0 ** 2
c_L = np.sqrt((K + 4 * mu / 3) / rho0)
run = csph_h5.open_run(out)
u_flyer = 0.005
times, fronts = [], []
for k, (step, t) in enumerate(run.snapshots()):
    if t < 0.4 or t > 2.4:
        continue
    s = run.snapshot(k)
    sel = (s["r"] < 0.5) & (s["z"] < -0.1)  # the target (the flyer stays above z = 0)
    z, vz = s["z"][sel], -s["v_z"][sel]
    order = np.argsort(-z)  # from the impact face down
    z, vz = z[order], vz[order]
    half = 0.5 * (u_flyer / 2)  # symmetric impact: particle velocity u/2 behind the front
    idx = np.where(vz >= half)[0]
    if idx.size == 0:
        continue
    # deepest position reached by the half-amplitude level, interpolated between bins
    bins = np.arange(0.0, -2.0, -0.025)
    depth_v = np.array([vz[(z <= b) & (z > b - 0.025)].mean() if np.any((z <= b) & (z > b - 0.025)) else np.nan
                        for b in bins])
    ok = np.where(depth_v >= half)[0]
    if ok.size == 0:
        continue
    j = ok.max()
    if j + 1 >= bins.size or np.isnan(depth_v[j + 1]):
        continue
    zc = bins - 0.0125
    frac = (depth_v[j] - half) / (depth_v[j] - depth_v[j + 1])
    times.append(t)
    fronts.append(-(zc[j] + frac * (zc[j + 1] - zc[j])))
times, fronts = np.array(times), np.array(fronts)
C.check(len(times) >= 8, "wave front found in %d snapshots" % len(times))
speed, offset = np.polyfit(times, fronts, 1)
print("front depth (cm) vs t (us):", ", ".join("%.2f:%.3f" % tf for tf in zip(times, fronts)))
# Measured -0.26% (2026-12-16). Bound 1.5% (the figure, ~6x the
# measured rather than 10x), set by what the test must tell apart: a shear
# modulus wrong by 20% moves c_L by 3% (4 mu/3 is 30% of K + 4 mu/3, and
# c_L goes as its square root), the bulk wave is 17% slower; reading the
# front from 0.025 cm bins over 2 cm of travel costs ~0.5%.
C.check(abs(speed / c_L - 1) < 0.015, "wave speed %.4f cm/us vs sqrt((K + 4mu/3)/rho) = %.4f (%.2f%%)"
        % (speed, c_L, 100 * (speed / c_L - 1)))
c_bulk = np.sqrt(K / rho0)
C.check(abs(speed - c_bulk) > 0.1 * c_bulk, "and it is not the bulk speed %.4f (strength is active)" % c_bulk)
s = run.snapshot("last")
C.check(np.all(np.isfinite(s["s_zz"])) and s["eps_p"].max() == 0.0, "elastic throughout: max eps_p = %g" % s["eps_p"].max())
C.finish()
