#!/usr/bin/python3
"""Largest stable Courant number of each explicit time integrator of csph on
the Noh implosions.

Usage::

    stability.py --out DIR [--bin CSPH] [--schemes euler,rk-2a,...]
                 [--scenes noh1d,nohrz] [--force default,off] [--t-end 20]
                 [--resolution 0.02] [--no-scan-above] [--md FILE.md]

For every scene, scheme and force-condition setting it

1. runs the reference at Courant number 0.1 (``-csph_cfl 0.1``);
2. brackets the limit between 0.05 and 2.0 (``--c-max``): probes the grid
   0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.8, 1.0, 1.2, 1.4, 1.7, 2.0 upwards
   until the first run that is not stable;
3. bisects between the last stable and the first unstable grid point until
   they are at most ``--resolution`` (0.02) apart; the limit reported is the
   largest Courant number found stable;
4. (unless ``--no-scan-above``) probes the rest of the grid above the
   limit, so a stability region that is not an interval (e.g. a run saved by
   the force condition at large Courant numbers) is seen.

"Stable" means: the run ends with exit status 0 AND is sane -- its plateau
density (noh_metrics' plateau window scaled to the final time, i.e. [5, 18]
t/60 for nu=2 and [8, 18] t/60 for nu=3) is within 30% of the reference's and
|total energy drift| < 5%.  A run that is not stable should have been stopped
by csph's detectors (exit 3 and a ``csph: stopped:`` line on stderr).  A
*defect* is recorded when a run crashes (signal or another exit status),
exits 3 without the message, or exits 0 with a state that is garbage
(non-finite or non-positive density, negative energy, a final time short of
``--t-end``, or |energy drift| > 50%).

Scenes: ``noh1d`` = options/noh-cylindrical-1d.opts at ``-csph_h 1``;
``nohrz`` = options/noh-spherical-rz.opts at ``-csph_h 4``; both to t = 20.
``--force default`` keeps csph's force condition (``-csph_cfl_force 0.25``,
dt <= 0.25 sqrt(h/|a|)), which caps the step independently of the Courant
number; ``--force off`` sets ``-csph_cfl_force 1e6`` so that only the Courant
condition limits dt.

Writes ``DIR/stability_runs.csv`` (every probe: the columns of study.py plus
``force``, ``defect`` and the final density/energy extremes; probes already
there are reused, so an interrupted study resumes; the verdict is recomputed
from them), ``DIR/stability.csv`` (one row per scene/scheme/force) and
``DIR/stability.md`` (a markdown table, also printed).  "effective C" is
0.1 x steps(C = 0.1) / steps(C) of the largest stable run: the Courant number
its steps really had (less than C where the force condition bound dt).
"""

import argparse
import csv
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

import numpy as np  # noqa: E402

import csph_h5  # noqa: E402
import noh_metrics  # noqa: E402
import study  # noqa: E402

SCHEMES = ["euler", "rk-2a", "rk-3", "rk-3bs", "rk-4", "rk-5dp", "ssp-rks2", "ssp-rks3", "ssp-rk104"]
SCENE_H = {"noh1d": 1.0, "nohrz": 4.0}
FORCE = {"default": [], "off": ["-csph_cfl_force", "1e6"]}
GRID = [0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.8, 1.0, 1.2, 1.4, 1.7, 2.0]
#: csph refuses -csph_cfl above 2, so the search ends there.
C_MAX = 2.0
C_REF = 0.1
PLATEAU_TOL = 0.30
ENERGY_TOL = 0.05

PROBE_COLUMNS = study.COLUMNS + ["force", "defect", "rho_min", "rho_max", "e_min"]
SUMMARY_COLUMNS = ["scene", "h", "scheme", "force", "rhs_per_step", "plateau_ref", "c_stable",
                   "c_unstable", "limit", "c_effective", "limit_per_rhs", "failure", "stable_above", "defects",
                   "undetected", "first_unstable_command", "probes"]
#: An exit-0 run is "garbage" (an instability the detectors missed) when its
#: plateau is off by more than this or its plateau window is empty.
GARBAGE_PLATEAU = 0.5


def plateau_window(nu, t_end):
    a, b = noh_metrics.DEFAULT_WINDOWS[nu]["plateau"]
    return (a * t_end / 60.0, b * t_end / 60.0)


def state_check(path):
    """(rho_min, rho_max, e_min, all_finite) of the last snapshot of a file."""
    snap = csph_h5.open_run(path).snapshot("last")
    finite = all(np.all(np.isfinite(np.asarray(snap[k], dtype=float)))
                 for k in snap.fields if k not in ("material", "id"))
    rho = np.asarray(snap["rho"], dtype=float)
    e = np.asarray(snap["e"], dtype=float)
    return float(np.nanmin(rho)), float(np.nanmax(rho)), float(np.nanmin(e)), finite


class Prober:
    """Runs (or recalls) probes of one output directory."""

    def __init__(self, outdir, binary, t_end, threads=1, timeout=1800.0, log=print):
        self.outdir = outdir
        self.binary = binary
        self.t_end = t_end
        self.threads = threads
        self.timeout = timeout
        self.log = log
        os.makedirs(outdir, exist_ok=True)
        self.path = os.path.join(outdir, "stability_runs.csv")
        study.repair_csv(self.path)
        self.rows = {r["key"]: r for r in study.read_csv(self.path)}
        new = not os.path.exists(self.path) or os.path.getsize(self.path) == 0
        if not new:
            with open(self.path, newline="") as f:
                if next(csv.reader(f), []) != PROBE_COLUMNS:
                    raise SystemExit(f"{self.path}: columns differ; use another --out")
        self.f = open(self.path, "a", newline="")
        self.w = csv.DictWriter(self.f, fieldnames=PROBE_COLUMNS)
        if new:
            self.w.writeheader()
            self.f.flush()

    def close(self):
        self.f.close()

    def run(self, scene, scheme, force, cfl):
        spec = study.normalise({"scene": scene, "scheme": scheme, "cfl": round(cfl, 6),
                                "h": SCENE_H[scene], "t_end": self.t_end, "extra": FORCE[force]})
        key = study.run_key(spec)
        if key in self.rows:
            return self.rows[key]
        nu = study.SCENES[scene]["nu"]
        row = study.execute(spec, self.binary, os.path.join(self.outdir), self.threads,
                            self.timeout, plateau=plateau_window(nu, self.t_end))
        row["force"] = force
        row["defect"] = ""
        out = os.path.join(self.outdir, "runs", key + ".h5")
        if row["status"] in ("ok", "stopped") and os.path.exists(out):
            try:
                rmin, rmax, emin, finite = state_check(out)
                row.update({"rho_min": rmin, "rho_max": rmax, "e_min": emin})
            except Exception as exc:
                finite = False
                row["message"] += f" (output unreadable: {exc!r})"
        else:
            finite = row["status"] == "ok"
        if row["status"] == "ok":
            drift = float(row["energy_drift"])
            garbage = []
            if not finite:
                garbage.append("non-finite state")
            if isinstance(row.get("rho_min"), float) and row["rho_min"] <= 0:
                garbage.append("rho <= 0")
            if isinstance(row.get("e_min"), float) and row["e_min"] < 0:
                garbage.append("e < 0")
            if abs(float(row["time_reached"]) - self.t_end) > 1e-6 * self.t_end:
                garbage.append("final time %s" % row["time_reached"])
            if not abs(drift) <= 0.5:
                garbage.append("energy drift %.3g" % drift)
            if garbage:
                row["defect"] = "exit 0 with garbage: " + ", ".join(garbage)
        elif row["status"] == "stopped":
            if "csph: stopped:" not in row["message"]:
                row["defect"] = "exit 3 without a 'csph: stopped:' message"
        elif row["status"] in ("signal", "error"):
            row["defect"] = "%s: %s" % (row["status"], row["message"])
        self.w.writerow({c: study._fmt(row.get(c, "")) for c in PROBE_COLUMNS})
        self.f.flush()
        # keep the row as the CSV would give it back (strings), for uniformity
        row = {c: str(study._fmt(row.get(c, ""))) for c in PROBE_COLUMNS}
        self.rows[key] = row
        return row


def judge(row, ref_plateau):
    """(stable, reason) of a probe against the reference plateau."""
    if row["status"] != "ok":
        return False, ("%s: %s" % (row["status"], row["message"])).strip()
    plateau = float(row["plateau"]) if row["plateau"] not in ("", "nan") else math.nan
    drift = float(row["energy_drift"]) if row["energy_drift"] not in ("", "nan") else math.nan
    dev = plateau / ref_plateau - 1.0
    if not plateau == plateau:
        return False, "insane (exit 0): no particle left in the plateau window (hole at the centre)"
    if not abs(dev) <= PLATEAU_TOL:
        return False, "insane (exit 0): plateau %.3g vs %.3g (%+.0f%%)" % (plateau, ref_plateau, 100 * dev)
    if not abs(drift) <= ENERGY_TOL:
        return False, "insane (exit 0): energy drift %+.1f%%" % (100 * drift)
    return True, "ok: plateau %+.0f%%, energy drift %+.2f%%" % (100 * dev, 100 * drift)


def find_limit(prober, scene, scheme, force, resolution=0.02, scan_above=True, c_max=2.0):
    """Bracket and bisect the largest stable Courant number in [0.05, c_max];
    returns (summary dict, probes)."""
    grid = [c for c in GRID if c <= min(c_max, C_MAX) + 1e-9]
    probes = []

    def probe(c):
        row = prober.run(scene, scheme, force, c)
        ok, why = judge(row, ref_plateau) if ref_plateau is not None else (row["status"] == "ok", "")
        probes.append((c, ok, why, row))
        prober.log("stability: %-6s %-9s force %-7s C=%-6g %-8s %s%s" % (
            scene, scheme, force, c, "STABLE" if ok else "unstable", why[:110],
            ("  DEFECT: " + row["defect"]) if row.get("defect") else ""))
        return ok, why, row

    ref_plateau = None
    ref = prober.run(scene, scheme, force, C_REF)
    summary = {"scene": scene, "h": SCENE_H[scene], "scheme": scheme, "force": force}
    steps = float(ref["steps"]) if ref["steps"] else math.nan
    rhs = float(ref["rhs"]) if ref["rhs"] else math.nan
    summary["rhs_per_step"] = "%.2f" % ((rhs - 1) / steps) if steps == steps else ""
    if ref["status"] != "ok":
        summary.update({"plateau_ref": "", "c_stable": "", "c_unstable": C_REF, "limit": "< %g" % C_REF,
                        "failure": "reference at C=%g failed: %s" % (C_REF, ref["message"]),
                        "limit_per_rhs": "", "stable_above": "", "defects": ref.get("defect", ""),
                        "undetected": "", "first_unstable_command": ref["command"], "probes": 1})
        return summary, [(C_REF, False, "reference failed", ref)]
    ref_plateau = float(ref["plateau"])
    summary["plateau_ref"] = "%.3f" % ref_plateau

    lo, hi, fail = None, None, ""
    for c in grid:
        ok, why, row = probe(c)
        if ok:
            lo = c
        else:
            hi, fail = c, why
            break
    if lo is not None and hi is not None:
        while hi - lo > resolution + 1e-9:
            mid = round(0.5 * (lo + hi), 4)
            ok, why, row = probe(mid)
            if ok:
                lo = mid
            else:
                hi, fail = mid, why
    above = []
    if scan_above and hi is not None:
        for c in grid:
            if c > hi + 1e-9:
                ok, why, row = probe(c)
                if ok:
                    above.append(c)
    summary["c_stable"] = "" if lo is None else lo
    summary["c_unstable"] = "" if hi is None else hi
    if lo is None:
        summary["limit"] = "< %g" % grid[0]
    elif hi is None:
        summary["limit"] = ">= %g" % grid[-1]
    else:
        summary["limit"] = "%g" % lo
    rps = float(summary["rhs_per_step"]) if summary["rhs_per_step"] else math.nan
    summary["limit_per_rhs"] = (("%.3f" % (lo / rps)) if lo is not None and rps == rps else "")
    if summary["limit_per_rhs"] and hi is None:
        summary["limit_per_rhs"] = ">= " + summary["limit_per_rhs"]
    summary["failure"] = fail
    # The Courant number the steps actually had: C_REF * steps(C_REF) / steps(C);
    # below C where the force condition (or landing on t_end) shortened steps.
    summary["c_effective"] = ""
    if lo is not None:
        top = [r for c, ok, _, r in probes if ok and abs(c - lo) < 1e-9]
        if top and top[0]["steps"] and ref["steps"]:
            summary["c_effective"] = "%.3g" % (C_REF * float(ref["steps"]) / float(top[0]["steps"]))
    summary["stable_above"] = " ".join("%g" % c for c in above)
    defects = sorted({"C=%g: %s" % (c, r["defect"]) for c, _, _, r in probes if r.get("defect")})
    if ref.get("defect"):
        defects.insert(0, "C=%g: %s" % (C_REF, ref["defect"]))
    summary["defects"] = "; ".join(defects)
    garbage = []
    for c, ok, why, r in probes:
        if ok or r["status"] != "ok":
            continue
        p = float(r["plateau"]) if r["plateau"] not in ("", "nan") else math.nan
        if not p == p or abs(p / ref_plateau - 1.0) > GARBAGE_PLATEAU:
            garbage.append(c)
    summary["undetected"] = " ".join("%g" % c for c in sorted(set(garbage)))
    first_bad = [r for c, ok, _, r in probes if not ok and hi is not None and abs(c - hi) < 1e-9]
    summary["first_unstable_command"] = first_bad[0]["command"] if first_bad else ""
    summary["probes"] = len({r["key"] for _, _, _, r in probes} | {ref["key"]})
    return summary, probes


def markdown(summaries):
    lines = ["| scene | scheme | force cond. | RHS/step | plateau at C=0.1 | largest stable C | "
             "its effective C | first unstable C | stable C per RHS | how the first unstable run ended | "
             "stable again above |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for s in summaries:
        lines.append("| %s (h=%g) | %s | %s | %s | %s | **%s** | %s | %s | %s | %s | %s |" % (
            s["scene"], s["h"], s["scheme"], s["force"], s["rhs_per_step"], s["plateau_ref"],
            s["limit"], s["c_effective"], s["c_unstable"], s["limit_per_rhs"],
            s["failure"].replace("|", "/")[:160], s["stable_above"] or "-"))
    defects = [s for s in summaries if s["defects"]]
    lines.append("")
    if defects:
        lines.append("Defects (crash, signal, exit 3 without a message, or exit 0 with a "
                     "non-finite/non-positive state or |energy drift| > 50%):")
        for s in defects:
            lines.append("* %s %s force %s: %s" % (s["scene"], s["scheme"], s["force"], s["defects"]))
    else:
        lines.append("Defects (crash, signal, exit 3 without a message, or exit 0 with a "
                     "non-finite/non-positive state or |energy drift| > 50%): none.")
    undetected = [s for s in summaries if s["undetected"]]
    if undetected:
        lines.append("")
        lines.append("Exit 0 with a wrong answer (plateau off by more than %d%% or its window emptied; "
                     "not caught by the detectors), Courant numbers:" % int(100 * GARBAGE_PLATEAU))
        for s in undetected:
            lines.append("* %s %s force %s: C = %s" % (s["scene"], s["scheme"], s["force"], s["undetected"]))
    return "\n".join(lines) + "\n"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", required=True)
    ap.add_argument("--bin", default=study.default_binary())
    ap.add_argument("--schemes", default=",".join(SCHEMES))
    ap.add_argument("--scenes", default="noh1d,nohrz")
    ap.add_argument("--force", default="default,off", help="default, off or both (comma separated)")
    ap.add_argument("--t-end", type=float, default=20.0)
    ap.add_argument("--resolution", type=float, default=0.02)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--timeout", type=float, default=1800.0)
    ap.add_argument("--no-scan-above", action="store_true")
    ap.add_argument("--c-max", type=float, default=2.0,
                    help="upper end of the search (default and largest: 2, csph's own limit)")
    ap.add_argument("--md", help="also write the markdown table here")
    args = ap.parse_args(argv)
    if not os.access(args.bin, os.X_OK):
        print(f"stability: no csph binary at {args.bin} (set --bin or CSPH_BIN)", file=sys.stderr)
        return 2
    prober = Prober(args.out, args.bin, args.t_end, args.threads, args.timeout)
    summaries = []
    try:
        for scene in args.scenes.split(","):
            for force in args.force.split(","):
                for scheme in args.schemes.split(","):
                    s, _ = find_limit(prober, scene, scheme, force, args.resolution,
                                      not args.no_scan_above, args.c_max)
                    summaries.append(s)
                    print("stability: %s %s force %s: largest stable C = %s (first unstable %s: %s)%s" % (
                        scene, scheme, force, s["limit"], s["c_unstable"], s["failure"][:90],
                        ("; stable again at " + s["stable_above"]) if s["stable_above"] else ""),
                        flush=True)
    finally:
        prober.close()
    with open(os.path.join(args.out, "stability.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=SUMMARY_COLUMNS)
        w.writeheader()
        for s in summaries:
            w.writerow(s)
    md = markdown(summaries)
    for path in [os.path.join(args.out, "stability.md")] + ([args.md] if args.md else []):
        with open(path, "w") as f:
            f.write(md)
    print(md)
    print("stability: %s, %s" % (os.path.join(args.out, "stability.csv"),
                                 os.path.join(args.out, "stability.md")))
    return 0


if __name__ == "__main__":
    sys.exit(csph_h5.cli(main))
